#!/usr/bin/env bash
# same_results.sh ASTROMIC CONFIG WORKDIR [run options...]
# Runs CONFIG with 1, 3 and 5 threads and with ASTROMIC_SIMD=avx2 and
# =baseline (1 thread), and fails unless every results.json is byte for byte
# the same as the first.
set -euo pipefail
astromic=$1
config=$2
work=$3
shift 3
rm -rf "$work"
mkdir -p "$work"
run() {  # run NAME THREADS [ENV...]
  local name=$1 threads=$2
  shift 2
  env "$@" "$astromic" run "$config" -o "$work/$name" --threads "$threads" "${extra[@]}" \
    >"$work/$name.log" 2>&1 || {
    echo "run $name failed:"
    cat "$work/$name.log"
    exit 1
  }
}
extra=("$@")
run threads1 1
status=0
for variant in "threads3 3" "threads5 5" "avx2 1 ASTROMIC_SIMD=avx2" "baseline 1 ASTROMIC_SIMD=baseline"; do
  # shellcheck disable=SC2086
  run $variant
  name=${variant%% *}
  if cmp -s "$work/threads1/results.json" "$work/$name/results.json"; then
    echo "$name: results.json identical to 1 thread"
  else
    echo "$name: results.json differs from 1 thread:"
    diff "$work/threads1/results.json" "$work/$name/results.json" | head -20
    status=1
  fi
done
exit $status
