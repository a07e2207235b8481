#!/usr/bin/env bash
# Runs each fuzz target for a bounded time over its committed corpus (fuzz/corpus/TARGET, read
# only: new inputs go to a scratch folder), and prints the executions and any crash.
#
# usage: fuzz/run.sh [SECONDS_PER_TARGET] [TARGET ...]   (default 60 s, every target)
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
set -euo pipefail
cd "$(dirname "$0")"
secs="${1:-60}"
shift || true
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(scene_file gltf raster)
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for t in "${targets[@]}"; do
  mkdir -p "$scratch/$t"
  echo "fuzz: $t for ${secs}s"
  # -rss_limit_mb bounds memory (a loader that allocates per its input's claims fails here),
  # -timeout flags any input taking over 10 s.
  status=0
  cargo +nightly fuzz run "$t" "$scratch/$t" "corpus/$t" -- \
    -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 >"$scratch/$t.log" 2>&1 || status=$?
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|SUMMARY|INFO: seed corpus)|panicked|ERROR" "$scratch/$t.log" || true
  if [ "$status" -ne 0 ]; then
    tail -40 "$scratch/$t.log" >&2
    echo "fuzz: $t failed (exit $status; a crashing input is in fuzz/artifacts/$t)" >&2
    exit 1
  fi
done
echo "fuzz: ok"
