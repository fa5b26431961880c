#!/usr/bin/env bash
# Compares the smith_subsonic core of this tree with another version of it
# (for instance 1.2.0) on the same random cases, bit for bit: every
# coefficient, error estimate and status must be identical, and both
# versions must fail on the same cases. Also prints both versions' CPU time
# over all cases.
#
#   tests/aero_smith/compare_versions.sh OLD_TREE [COUNT] [SEED]
#
# OLD_TREE holds the other version's plugins/ and sdk/, e.g.
#   mkdir /tmp/smith_old && git archive 707e82d plugins sdk | tar -x -C /tmp/smith_old
# Both cores are compiled here with the plugin's flags (-O3,
# -fcx-limited-range, -ffp-contract=off) into /tmp/astromic_smith_compare.
# ASTROMIC_SIMD=avx2|baseline runs both on another instruction set.
set -euo pipefail
old_tree=$(cd "$1" && pwd)
count=${2:-400}
seed=${3:-7}
new_tree=$(cd "$(dirname "$0")/../.." && pwd)
work=/tmp/astromic_smith_compare
mkdir -p "$work"
build() {  # tree output
  local tree=$1 out=$2 sources=() includes=()
  for f in "$tree"/plugins/smith_subsonic/*.cpp; do
    case $(basename "$f") in smith_plugin.cpp | smith_export.cpp) ;; *) sources+=("$f") ;; esac
  done
  if [ -d "$tree/plugins/numerics" ]; then  # 1.3.0 on: the shared numerics
    sources+=("$tree"/plugins/numerics/*.cpp)
    includes+=(-I"$tree/plugins/numerics/include")
  fi
  g++ -std=c++20 -O3 -DNDEBUG -fcx-limited-range -ffp-contract=off \
    -I"$tree/plugins/smith_subsonic" "${includes[@]}" -I"$new_tree/tests" -I"$tree/sdk/include" \
    -isystem /usr/include/eigen3 "$new_tree/tests/aero_smith/compare_versions.cpp" \
    "${sources[@]}" "$tree/sdk/src/errors.cpp" -o "$out"
}
build "$old_tree" "$work/old" &
build "$new_tree" "$work/new"
wait
"$work/old" "$count" "$seed" >"$work/old.txt"
"$work/new" "$count" "$seed" >"$work/new.txt"
cases=$((count))
failing_old=$(grep -c '| error' "$work/old.txt" || true)
differ=$(diff <(head -n "$cases" "$work/old.txt") <(head -n "$cases" "$work/new.txt") | grep -c '^>' || true)
echo "compared $cases cases bit for bit: $differ differ ($failing_old fail in the old version)"
echo "cpu seconds: old $(tail -1 "$work/old.txt" | cut -d' ' -f2) new $(tail -1 "$work/new.txt" | cut -d' ' -f2)"
[ "$differ" -eq 0 ]
