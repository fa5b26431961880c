#!/usr/bin/env bash
# Two MPI ranks against one process: results.json and every CSV byte for
# byte the same (mistuning statistics, Campbell diagram, flutter boundary), the manifest
# recording the rank count; a failing work unit fails the whole run with
# exit 1 naming the unit, and leaves no results folder.
# Usage: mpi_byte_identical.sh ASTROMIC_CLI SOURCE_DIR WORK_DIR WITH_MPI
set -euo pipefail
cli=$1 src=$2 work=$3 with_mpi=$4
if [ "$with_mpi" != "ON" ]; then
  echo "SKIP: astromic was built without MPI (install libopenmpi-dev, reconfigure)"
  exit 77
fi
if ! command -v mpirun > /dev/null; then
  echo "SKIP: no mpirun on PATH (install openmpi-bin)"
  exit 77
fi
mpirun=(mpirun --allow-run-as-root --oversubscribe -n 2)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
stats=$src/configs/nasa_fan/random_mistuning_statistics.toml
small=(--threads 1 --set mistuning_statistics.samples=2 --set mistuning_statistics.aero_table=false
       --set "mistuning_statistics.spreads=[0.0, 0.03]")
"$cli" run "$stats" -o serial "${small[@]}" > /dev/null
"${mpirun[@]}" "$cli" run "$stats" -o ranks "${small[@]}" > /dev/null
for f in results.json samples.csv statistics.csv; do
  cmp serial/$f ranks/$f
done
grep -q '"mpi_ranks": 2' ranks/manifest.json
grep -q '"mpi_ranks": 1' serial/manifest.json

campbell=$src/configs/nasa_fan/campbell.toml
"$cli" run "$campbell" -o campbell_serial > /dev/null
"${mpirun[@]}" "$cli" run "$campbell" -o campbell_ranks > /dev/null
for f in results.json campbell.csv; do
  cmp campbell_serial/$f campbell_ranks/$f
done

# Flutter boundary: one Mach line per work unit (two lines, a short speed
# range around the tuned switch, so the case stays small).
boundary=$src/configs/nasa_fan/flutter_boundary_tuned.toml
lines=(--threads 1 --set "flutter_boundary.axial_mach=[0.5, 0.6]"
       --set flutter_boundary.rotor_speed_min_rad_s=320 --set flutter_boundary.rotor_speed_max_rad_s=370)
"$cli" run "$boundary" -o boundary_serial "${lines[@]}" > /dev/null
"${mpirun[@]}" "$cli" run "$boundary" -o boundary_ranks "${lines[@]}" > /dev/null
for f in results.json boundary.csv unstable_intervals.csv vg.csv; do
  cmp boundary_serial/$f boundary_ranks/$f
done
grep -q '"mpi_ranks": 2' boundary_ranks/manifest.json

# sigma = 50 %: a GJ factor <= 0 (z < -2) in about half the samples (not in 0-3).
set +e
"${mpirun[@]}" "$cli" run "$stats" -o failed --threads 1 --set mistuning_statistics.samples=12 \
  --set "mistuning_statistics.spreads=[0.5]" --set 'mistuning_statistics.intentional=["tuned"]' \
  --set mistuning_statistics.aero_table=false \
  > failed.out 2> failed.err
code=$?
set -e
if [ "$code" -ne 1 ]; then
  echo "a failing work unit must fail the run with exit 1, got $code"
  cat failed.err
  exit 1
fi
grep -q "work unit [0-9]* (operating point 0, pattern tuned, spread 0.5, sample" failed.err || {
  echo "the message must name the work unit:"
  cat failed.err
  exit 1
}
if [ -e failed ]; then
  echo "a failed run must leave no results folder"
  exit 1
fi
echo "2 ranks: byte-identical results; failing unit reported"
