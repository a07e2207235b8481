#!/usr/bin/env bash
# The speed comparison of kappa's CPU backend with Mesa's llvmpipe (docs/BENCHMARKS.md).
#
# usage: benches/compare.sh [SCENE.toml ...]     (default: every assets/bench/*.toml)
#
# For each scene, back to back: `kappa bench SCENE --frames $FRAMES --backend $BACKEND --stages`, then
# the peer `benches/peers/mesa_gl.py SCENE --frames $FRAMES`; then prints a Markdown table of the
# medians, their ratio and the peak memory of each process. Builds kappa in release first and
# generates the benchmark meshes when they are missing, so it runs from a fresh checkout (the peer
# needs libosmesa6, PyOpenGL, numpy and pillow: benches/peers/README.md).
#
# Environment:
#   BACKEND  kappa's backend: cpu (raster-cpu, the default) or wgpu (render-wgpu; on a machine
#            without a GPU that is lavapipe, llvmpipe's Vulkan driver, so both sides run llvmpipe)
#   THREADS  threads of both renderers (RAYON_NUM_THREADS and LP_NUM_THREADS; default: every core)
#   FRAMES   timed frames per run (default 11; each renderer also draws 3 warm-up frames)
#   OUT      where images and logs go (default: target/bench-compare under the repository, or
#            target/bench-compare-wgpu for BACKEND=wgpu)
#   PYTHON   the Python 3.11+ interpreter (default: python3)
#   CARGO_TARGET_DIR is honoured.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
THREADS="${THREADS:-$(nproc 2>/dev/null || echo 1)}"
FRAMES="${FRAMES:-11}"
BACKEND="${BACKEND:-cpu}"
case "$BACKEND" in
    cpu) stages=(--stages) ;;
    wgpu) stages=() ;;
    *) echo "compare.sh: BACKEND must be cpu or wgpu, not '$BACKEND'" >&2; exit 2 ;;
esac
if [ "$BACKEND" = cpu ]; then suffix=""; else suffix="-$BACKEND"; fi
OUT="${OUT:-$root/target/bench-compare$suffix}"
PYTHON="${PYTHON:-python3}"
export RAYON_NUM_THREADS="$THREADS" LP_NUM_THREADS="$THREADS"
mkdir -p "$OUT"

echo "building kappa (release) ..." >&2
features=()
[ "$BACKEND" = wgpu ] && features=(--features wgpu)
cargo build --release --bin kappa "${features[@]}" >&2
# A private copy: a concurrent build in the same target directory cannot swap it mid-run.
target="${CARGO_TARGET_DIR:-$root/target}"
kappa="$OUT/kappa"
cp "$target/release/kappa" "$kappa"

if [ "$#" -gt 0 ]; then scenes=("$@"); else scenes=(assets/bench/*.toml); fi

# Generate the meshes any scene needs and lacks.
missing=0
for s in "${scenes[@]}"; do
    dir="$(dirname "$s")"
    while IFS= read -r mesh; do
        [ -e "$dir/$mesh" ] || missing=1
    done < <(sed -n 's/^mesh *= *"\(.*\)".*/\1/p' "$s")
done
if [ "$missing" = 1 ]; then
    echo "generating the benchmark meshes (cargo run --release --example bench_meshes) ..." >&2
    cargo run --release --example bench_meshes >&2
fi

# The last value of `KEY VALUE` lines in a log, or "n/a".
value() { awk -v k="$1" '$1 == k { v = $2 } END { print (v == "" ? "n/a" : v) }' "$2"; }

load_before="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
rows=()
notes=()
for s in "${scenes[@]}"; do
    name="$(basename "$s" .toml)"
    echo "== $name" >&2
    klog="$OUT/$name.kappa.log"
    plog="$OUT/$name.peer.log"
    if ! "$kappa" bench "$s" --frames "$FRAMES" --backend "$BACKEND" "${stages[@]}" >"$klog" 2>&1; then
        notes+=("$name: kappa failed: $(tail -n 1 "$klog")")
    fi
    if ! "$PYTHON" benches/peers/mesa_gl.py "$s" "$OUT/$name.peer.png" --frames "$FRAMES" >"$plog" 2>&1; then
        notes+=("$name: peer: $(tail -n 1 "$plog")")
    fi
    # The same frame from kappa, to check that the two drew the same picture.
    diff="n/a"
    if "$kappa" render "$s" -o "$OUT/$name.kappa.png" --backend "$BACKEND" >/dev/null 2>&1 && [ -e "$OUT/$name.peer.png" ]; then
        diff="$("$PYTHON" - "$OUT/$name.kappa.png" "$OUT/$name.peer.png" <<'EOF' 2>/dev/null || echo n/a
import sys
import numpy as np
from PIL import Image
a, b = (np.asarray(Image.open(p).convert("RGB"), np.int16) for p in sys.argv[1:3])
d = np.abs(a - b).max(axis=2) if a.shape == b.shape else None
print("n/a" if d is None else f"{d.max()} / {100 * (d > 2).mean():.2f}%")
EOF
)"
    fi
    k="$(value ms_per_frame "$klog")"
    p="$(value ms_per_frame "$plog")"
    ratio="n/a"
    if [ "$k" != n/a ] && [ "$p" != n/a ]; then ratio="$(awk -v k="$k" -v p="$p" 'BEGIN { printf "%.2f", k / p }')"; fi
    rows+=("| $name | $k | $p | $ratio | $(value peak_rss_mb "$klog") | $(value peak_rss_mb "$plog") | $diff |")
    grep -E '^(stage|count) ' "$klog" | sed "s/^/$name: /" >"$OUT/$name.stages" || true
done

echo
echo "kappa $(git rev-parse --short HEAD 2>/dev/null || echo '?'), $(grep -h -m1 '^backend:' "$OUT"/*.kappa.log 2>/dev/null | head -n 1 | sed 's/^backend: //')"
echo "peer: $(grep -h -m1 '^peer:' "$OUT"/*.peer.log 2>/dev/null | head -n 1 | sed 's/^peer: //; s/, fixed-function.*//; s/, generated GLSL.*//')"
echo "cpu: $(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1), $(nproc 2>/dev/null) cores, threads $THREADS, $FRAMES timed frames (median)"
echo "load average (1, 5, 15 min) before: $load_before, after: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
echo
echo "| workload | kappa ms | llvmpipe ms | ratio | kappa peak MB | peer peak MB | image Δ max / % px > 2 |"
echo "|---|---:|---:|---:|---:|---:|---:|"
printf '%s\n' "${rows[@]}"
if [ "${#notes[@]}" -gt 0 ]; then
    echo
    printf -- '- %s\n' "${notes[@]}"
fi
echo
echo "logs, images and per-stage times: $OUT"
