#!/usr/bin/env bash
# Compares the adamczyk_goldstein core of this tree with another version of
# it (for instance the current main) on the same random cases, case by case:
# the largest coefficient difference must stay below FRACTION of the other
# version's error estimate (and of this version's), and both must fail on
# the same cases. Also prints both versions' CPU time over all cases.
#
#   tests/aero_ag/compare_versions.sh OLD_TREE [COUNT] [SEED] [FRACTION]
#
# OLD_TREE holds the other version's plugins/adamczyk_goldstein, plugins/numerics
# and sdk, e.g.
#   mkdir /tmp/ag_main && git archive main plugins/adamczyk_goldstein plugins/numerics sdk |
#     tar -x -C /tmp/ag_main
# Both cores are compiled here with the plugin's flags (-O3,
# -fcx-limited-range, -ffp-contract=off, -fno-math-errno) into /tmp/astromic_ag_compare.
set -euo pipefail
old_tree=$(cd "$1" && pwd)
count=${2:-300}
seed=${3:-7}
fraction=${4:-0.1}
new_tree=$(cd "$(dirname "$0")/../.." && pwd)
work=/tmp/astromic_ag_compare
mkdir -p "$work"
build() {  # tree output
  local tree=$1 out=$2 sources=()
  for f in "$tree"/plugins/adamczyk_goldstein/*.cpp; do
    case $(basename "$f") in ag_plugin.cpp | ag_export.cpp) ;; *) sources+=("$f") ;; esac
  done
  # Versions from 1.5.0 on take their dense kernels from plugins/numerics.
  if grep -q astromic_numerics "$tree/plugins/adamczyk_goldstein/CMakeLists.txt"; then
    sources+=("$tree"/plugins/numerics/*.cpp)
  fi
  g++ -std=c++20 -O3 -DNDEBUG -fcx-limited-range -ffp-contract=off -fno-math-errno \
    -I"$tree/plugins/adamczyk_goldstein" -I"$tree/plugins/numerics/include" \
    -I"$tree/sdk/include" -isystem /usr/include/eigen3 \
    "$new_tree/tests/aero_ag/compare_versions.cpp" "${sources[@]}" "$tree/sdk/src/errors.cpp" \
    -o "$out"
}
build "$old_tree" "$work/old" &
build "$new_tree" "$work/new"
wait
"$work/old" "$count" "$seed" >"$work/old.txt"
"$work/new" "$count" "$seed" >"$work/new.txt"
/usr/bin/python3 - "$work/old.txt" "$work/new.txt" "$fraction" <<'EOF'
import sys
old = open(sys.argv[1]).read().splitlines()
new = open(sys.argv[2]).read().splitlines()
fraction = float(sys.argv[3])
bad = 0
worst = (0.0, None)
worst_new = 0.0
compared = 0
for a, b in zip(old[:-1], new[:-1]):
    ha, ra = a.split("|", 1)
    hb, rb = b.split("|", 1)
    assert ha == hb, (ha, hb)
    fa, fb = ra.split(), rb.split()
    if fa[0] == "error" or fb[0] == "error":
        if (fa[0] == "error") != (fb[0] == "error"):
            bad += 1
            print("differs in failing:", ha, "|", ra.strip(), "||", rb.strip())
        continue
    la = [float(x) for x in fa[:8]]
    lb = [float(x) for x in fb[:8]]
    ea, eb = float(fa[9]), float(fb[9])
    diff = max(abs(complex(la[2*j], la[2*j+1]) - complex(lb[2*j], lb[2*j+1])) for j in range(4))
    compared += 1
    ratio = diff / ea if ea > 0 else (0.0 if diff == 0 else float("inf"))
    ratio_new = diff / eb if eb > 0 else (0.0 if diff == 0 else float("inf"))
    worst_new = max(worst_new, ratio_new)
    if ratio > worst[0]:
        worst = (ratio, ha.strip())
    if ratio > fraction or ratio_new > fraction or fa[10] != fb[10]:
        bad += 1
        print("differs:", ha.strip(), "diff", diff, "estimates", ea, eb, "status", fa[10], fb[10])
print(f"compared {compared} cases ({len(old) - 1 - compared} failing in both);"
      f" largest difference / old estimate {worst[0]:.3g} (case {worst[1]}),"
      f" / new estimate {worst_new:.3g}")
print("cpu seconds: old", old[-1].split()[1], "new", new[-1].split()[1])
sys.exit(1 if bad else 0)
EOF
