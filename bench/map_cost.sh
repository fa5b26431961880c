#!/usr/bin/env bash
# What the stability map costs beside the first-crossing search it replaced
# (issue 19: the three Fig. 6 boundaries with maps at most 2x the search's
# time). Runs the tuned, alternately mistuned and damped Fig. 6 rotors with
# [flutter_boundary] method = "map" and "first_crossing" alternately in one
# run (the order swapped every round), one thread each, and prints per rotor
# and in total the CPU seconds (user + sys, median of the rounds), the
# eigen-analyses (samples, from results.json) and the ratio map/first_crossing.
#
#   bench/map_cost.sh [rounds]        (default 3; ASTROMIC=path/to/astromic)
#
# Not part of ctest: one round takes a few minutes of CPU.
set -euo pipefail
cd "$(dirname "$0")/.."
astromic=${ASTROMIC:-build/bin/astromic}
rounds=${1:-3}
[ -x "$astromic" ] || { echo "map_cost: $astromic not built (run scripts/build)" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "map_cost: rounds must be a positive integer, got '$rounds'" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/map_cost.XXXXXX")
trap 'rm -rf "$work"' EXIT
rotors=(tuned alternate_mistuned tuned_damped)
methods=(map first_crossing)
echo "astromic: $astromic; $rounds round(s); load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((round = 1; round <= rounds; ++round)); do
  order=("${methods[@]}")
  ((round % 2 == 0)) && order=(first_crossing map)
  for rotor in "${rotors[@]}"; do
    for method in "${order[@]}"; do
      out="$work/$rotor.$method.$round"
      if ! /usr/bin/time -f "%U %S %e" -o "$out.time" "$astromic" run \
          "configs/nasa_fan/flutter_boundary_$rotor.toml" -o "$out" --force --set threads=1 \
          --set flutter_boundary.method="$method" > "$out.log" 2>&1; then
        echo "map_cost: $rotor with method $method failed:" >&2
        tail -5 "$out.log" >&2
        exit 1
      fi
      samples=$(python3 -c 'import json, sys
print(sum(l["evaluations"] for l in json.load(open(sys.argv[1]))["stability_lines"]))' \
        "$out/results.json")
      read -r user sys wall < "$out.time"
      echo "$rotor $method $round $user $sys $wall $samples" >> "$work/table"
      printf '  round %d %-20s %-15s CPU %7.2f s  wall %7.2f s  samples %5d\n' "$round" "$rotor" \
        "$method" "$(awk "BEGIN { print $user + $sys }")" "$wall" "$samples"
    done
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$work/table" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
cpu, samples = {}, {}
for rotor, method, _, user, sys_s, _, n in rows:
    cpu.setdefault((rotor, method), []).append(float(user) + float(sys_s))
    samples[(rotor, method)] = int(n)
rotors = list(dict.fromkeys(r[0] for r in rows))
print()
print("| rotor | map CPU s | map samples | first_crossing CPU s | first_crossing samples | CPU ratio | sample ratio |")
print("|---|---|---|---|---|---|---|")
tot = {"map": 0.0, "first_crossing": 0.0}
tot_n = {"map": 0, "first_crossing": 0}
for r in rotors:
    m, f = statistics.median(cpu[(r, "map")]), statistics.median(cpu[(r, "first_crossing")])
    nm, nf = samples[(r, "map")], samples[(r, "first_crossing")]
    tot["map"] += m; tot["first_crossing"] += f
    tot_n["map"] += nm; tot_n["first_crossing"] += nf
    print(f"| {r} | {m:.2f} | {nm} | {f:.2f} | {nf} | {m / f:.2f} | {nm / nf:.2f} |")
print(f"| all three | {tot['map']:.2f} | {tot_n['map']} | {tot['first_crossing']:.2f} | "
      f"{tot_n['first_crossing']} | {tot['map'] / tot['first_crossing']:.2f} | "
      f"{tot_n['map'] / tot_n['first_crossing']:.2f} |")
print("(CPU: median over the rounds of user + sys, one thread; target: map/first_crossing <= 2)")
PY
