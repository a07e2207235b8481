#!/usr/bin/env bash
# The figures of issue 8's other targets, from `kappa bench --stages` (docs/BENCHMARKS.md):
# ns per pixel-light per core at 64 lights with AVX2, triangles per second on the geometry-bound
# scene, shaded lanes per lit pixel, and the speed-up of two threads over one.
#
# usage: benches/targets.sh            (run from anywhere; builds kappa in release first)
# Environment: FRAMES (default 11), CARGO_TARGET_DIR honoured.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
FRAMES="${FRAMES:-11}"
cargo build --release --bin kappa >&2
kappa="${CARGO_TARGET_DIR:-$root/target}/release/kappa"
[ -f assets/bench/generated/sphere-1m.glb ] || cargo run --release --example bench_meshes >&2

# The value of a `stage NAME` or `count NAME` line, or the `ms_per_frame` figure.
field() { awk -v k="$2" '$0 ~ "^" k " " { v = $NF } END { print v }' <<<"$1"; }

echo "| figure | value | target |"
echo "|---|---:|---:|"
for simd in avx2 avx512; do
  out="$(KAPPA_SIMD=$simd RAYON_NUM_THREADS=2 "$kappa" bench assets/bench/phong-sphere-3k-64pt.toml --frames "$FRAMES" --backend cpu --stages)"
  shading="$(field "$out" "stage shading \\(cpu\\)")"
  ms="$(field "$out" ms_per_frame)"
  pl="$(field "$out" "count pixel_lights")"
  awk -v s="$shading" -v m="$ms" -v p="$pl" -v l="$simd" 'BEGIN {
    printf "| 64 lights, %s: ns per pixel-light per core, shading stage | %.2f | ≤ 1.3 (avx2) |\n", l, s * 1e6 / p
    printf "| 64 lights, %s: ns per pixel-light per core, whole frame (%.1f ms, 2 threads) | %.2f | |\n", l, m, m * 2e6 / p }'
done
out="$(RAYON_NUM_THREADS=2 "$kappa" bench assets/bench/geometry-sphere-1m.toml --frames "$FRAMES" --backend cpu --stages)"
ms="$(field "$out" ms_per_frame)"
awk -v m="$ms" 'BEGIN { printf "| geometry-bound, 1M triangles at 320x240: M triangles/s (%.1f ms) | %.1f | ≥ 60 |\n", m, 1e3 / m }'
for s in phong-sphere-3k-1pt phong-sphere-3k-8pt phong-sphere-3k-64pt phong-bunny-70k-8pt phong-mixed-lights phong-heavy-tile-64pt; do
  one="$(RAYON_NUM_THREADS=1 "$kappa" bench "assets/bench/$s.toml" --frames "$FRAMES" --backend cpu --stages)"
  two="$(RAYON_NUM_THREADS=2 "$kappa" bench "assets/bench/$s.toml" --frames "$FRAMES" --backend cpu --stages)"
  awk -v s="$s" -v lanes="$(field "$two" "count lanes_shaded")" -v lit="$(field "$two" "count pixels_lit")" \
      -v t1="$(field "$one" ms_per_frame)" -v t2="$(field "$two" ms_per_frame)" 'BEGIN {
    printf "| %s: shaded lanes per lit pixel | %.3f | ≤ 1.15 |\n", s, lanes / lit
    printf "| %s: 2 threads over 1 (%.1f ms / %.1f ms) | %.2f | ≥ 1.8 |\n", s, t1, t2, t1 / t2 }'
done
