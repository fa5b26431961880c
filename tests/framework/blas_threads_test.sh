#!/usr/bin/env bash
# No BLAS worker threads in an astromic process: a one-thread stability run
# must stay at one thread (OpenBLAS starts a worker per core when it is
# loaded unless the program stops them). Usage: blas_threads_test.sh ASTROMIC SOURCE_DIR WORK_DIR
set -euo pipefail
astromic=$1 source_dir=$2 work=$3
if [ "$(nproc)" -lt 2 ]; then
  echo "one core: OpenBLAS starts no worker, nothing to check"; exit 77
fi
rm -rf "$work" && mkdir -p "$work" && cd "$work"
"$astromic" run "$source_dir/configs/nasa_fan/tuned_design_point.toml" -o out --threads 1 \
  > run.log 2>&1 &
pid=$!
most=0
samples=0
while [ -d "/proc/$pid/task" ]; do
  n=$(ls "/proc/$pid/task" 2> /dev/null | wc -l) || n=0
  [ "$n" -gt "$most" ] && most=$n
  samples=$((samples + 1))
  sleep 0.02
done
wait "$pid" || { cat run.log; echo "FAIL: the run itself failed"; exit 1; }
echo "polled $samples times; most threads seen: $most"
if [ "$most" -ne 1 ]; then
  echo "FAIL: a --threads 1 run had $most threads (BLAS workers?)"; exit 1
fi
