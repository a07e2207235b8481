#!/usr/bin/env bash
# Cost follows use: each scene of assets/bench/cost/ against its trimmed twin, on each backend,
# back to back (assets/bench/README.md, "Cost follows use").
#
# usage: benches/cost.sh [SCENE.toml ...]   (default: every assets/bench/cost/*.toml with a twin)
#
# For each pair and backend, ROUNDS rounds of `kappa bench SCENE --frames FRAMES` then
# `kappa bench TWIN --frames FRAMES`, alternating, so that both see the same machine; the ratio
# printed is the median over the rounds of (scene median / twin median). The target is ≤ 1.1.
#
# Environment:
#   BACKENDS  the backends to measure (default: "cpu wgpu"; wgpu needs the `wgpu` feature's
#             build, which this script makes, and a device: lavapipe on a machine without a GPU)
#   THREADS   RAYON_NUM_THREADS and LP_NUM_THREADS (default: every core)
#   FRAMES    timed frames per run (default 11)
#   ROUNDS    alternating rounds per pair and backend (default 5)
#   CARGO_TARGET_DIR is honoured.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
THREADS="${THREADS:-$(nproc 2>/dev/null || echo 1)}"
FRAMES="${FRAMES:-11}"
ROUNDS="${ROUNDS:-5}"
BACKENDS="${BACKENDS:-cpu wgpu}"
export RAYON_NUM_THREADS="$THREADS" LP_NUM_THREADS="$THREADS"

echo "building kappa (release, cpu and wgpu) ..." >&2
cargo build --release --bin kappa --features wgpu >&2
target="${CARGO_TARGET_DIR:-$root/target}"
kappa="$(mktemp -d)/kappa"
cp "$target/release/kappa" "$kappa"
[ -e assets/bench/generated/sphere-3k.glb ] || cargo run --release --example bench_meshes >&2

if [ "$#" -gt 0 ]; then scenes=("$@"); else
    scenes=()
    for s in assets/bench/cost/*.toml; do
        case "$s" in *-twin.toml) ;; *) [ -e "${s%.toml}-twin.toml" ] && scenes+=("$s") ;; esac
    done
fi

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "n/a"; else print v[int((NR + 1) / 2)] }'; }
ms() { "$kappa" bench "$1" --frames "$FRAMES" --backend "$2" 2>&1 | awk '$1 == "ms_per_frame" { v = $2 } END { print (v == "" ? "n/a" : v) }'; }

echo "kappa $(git rev-parse --short HEAD 2>/dev/null || echo '?'), threads $THREADS, $FRAMES frames a run, $ROUNDS rounds"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
echo
echo "| scene | backend | scene ms | twin ms | ratio (median of rounds) | ≤ 1.1 |"
echo "|---|---|---:|---:|---:|---|"
for s in "${scenes[@]}"; do
    twin="${s%.toml}-twin.toml"
    for b in $BACKENDS; do
        a_all=(); t_all=(); r_all=()
        for _ in $(seq "$ROUNDS"); do
            a="$(ms "$s" "$b")"; t="$(ms "$twin" "$b")"
            [ "$a" = n/a ] || [ "$t" = n/a ] && continue
            a_all+=("$a"); t_all+=("$t")
            r_all+=("$(awk -v a="$a" -v t="$t" 'BEGIN { printf "%.3f", a / t }')")
        done
        am="$(printf '%s\n' "${a_all[@]}" | median)"
        tm="$(printf '%s\n' "${t_all[@]}" | median)"
        rm_="$(printf '%s\n' "${r_all[@]}" | median)"
        ok="$(awk -v r="$rm_" 'BEGIN { print (r != "n/a" && r <= 1.1) ? "yes" : "no" }')"
        echo "| $(basename "$s" .toml) | $b | $am | $tm | $rm_ | $ok |"
    done
done
echo
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo n/a)"
