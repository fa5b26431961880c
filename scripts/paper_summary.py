#!/usr/bin/env python3
"""Writes results/nasa_fan/summary.md: each finding of Kaza & Kielb (1988),
as listed in the seed notes, beside the number astromic computed and whether
the finding holds. Standard library only."""
import json
import math
import os
import sys

out, elapsed = sys.argv[1], sys.argv[2]
jobs = int(sys.argv[3]) if len(sys.argv) > 3 else 1


def load(run):
    path = os.path.join(out, "runs", run, "results.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def verdict(ok):
    return "holds" if ok else "**does not hold**"


rows = []
campbell = load("campbell")
if campbell:
    speeds = campbell["campbell"]["rotor_speed_rad_s"]
    parts = []
    for mode in campbell["campbell"]["modes"]:
        parts.append("%s %.1f -> %.1f Hz" % (mode["label"], mode["frequency_hz"][0], mode["frequency_hz"][-1]))
    rows.append(("Fig. 3: Campbell diagram, first and second bending and first torsion",
                 "0 to %.0f rad/s: " % speeds[-1] + "; ".join(parts), "reproduced (figure)"))

tuned = load("tuned_design_point")
mistuned = load("alternate_mistuned_design_point")
if tuned:
    unstable = [e for e in tuned["eigenvalues"] if e["mu_bar"] > 0]
    phases = sorted(set(round(e["ibpa_deg"], 2) for e in unstable))
    forward = all(0 < p < 180 for p in phases) and phases
    torsion = all(e["family"] == "torsion" for e in tuned["eigenvalues"])
    rows.append(("Tuned cascade unstable over a range of forward-travelling-wave phase angles (Figs. 4, 5)",
                 "%d of %d torsional modes unstable, at IBPA %s deg; max mu = %.3g" % (
                     len(unstable), len(tuned["eigenvalues"]),
                     ", ".join("%g" % p for p in phases) or "none",
                     max(e["mu_bar"] for e in tuned["eigenvalues"])),
                 verdict(bool(unstable) and bool(forward))))
    rows.append(("The unstable modes are predominantly torsional", "families of modes of interest: all torsion"
                 if torsion else "mixed families", verdict(torsion)))
comparison = load("beam_vs_typical_section")
if comparison:
    # The analysis' own metric (results.json "metric"): the rms distance over
    # the beam's unstable phases; the all-phase rms is reported beside it.
    metric = comparison["metric"]["name"]
    fmt = lambda v: "%.3g" % v if isinstance(v, (int, float)) else "n/a"
    table = ", ".join("eta %.2f: %s" % (s["span_station"], fmt(s[metric])) for s in comparison["sections"])
    best = comparison["best_span_station"]
    text = "%s: best eta = %s (%s; %s)" % (metric, "n/a" if best is None else "%.2f" % best,
                                          fmt(comparison["best_" + metric]), table)
    best_all = comparison.get("best_span_station_all_phases")
    if best_all is not None:
        text += "; all phases (rms_distance): best eta = %.2f (%s)" % (
            best_all, fmt(comparison["best_rms_distance_all_phases"]))
    if comparison.get("unconverged_count"):
        text += "; %d mode(s) did not converge" % comparison["unconverged_count"]
    holds = best is not None and 0.6 <= best <= 0.8
    rows.append(("Fig. 4: typical section at about 7/10 span correlates best with the beam",
                 text, verdict(holds)))
if mistuned and tuned:
    freqs = sorted(e["frequency_hz"] for e in mistuned["eigenvalues"])
    half = len(freqs) // 2
    low, high = freqs[:half], freqs[half:]
    mean_low, mean_high = sum(low) / len(low), sum(high) / len(high)
    gap = high[0] - low[-1]
    spread = 200 * (mean_high - mean_low) / (mean_high + mean_low)
    rows.append(("Fig. 5: mistuned torsional eigenvalues split into a high and a low frequency family",
                 "low family %.1f-%.1f Hz, high family %.1f-%.1f Hz (gap %.1f Hz)" % (low[0], low[-1], high[0], high[-1], gap),
                 verdict(gap > 0)))
    max_mu = max(e["mu_bar"] for e in mistuned["eigenvalues"])
    rows.append(("Alternate mistuning (GJ +-10 %) makes the design point stable",
                 "max mu = %.3g (tuned: %.3g)" % (max_mu, max(e["mu_bar"] for e in tuned["eigenvalues"])),
                 verdict(max_mu <= 0)))
    rows.append(("Torsional frequency spread about 7 %", "%.1f %% between the two families' mean frequencies" % spread,
                 verdict(5 <= spread <= 9)))
    low_family = [e for e in mistuned["eigenvalues"] if e["frequency_hz"] <= low[-1]]
    even_dominant = 0
    for e in low_family:
        p = e["blade_participation"]
        odd = sum(p[0::2]) / len(p[0::2])  # blades 1, 3, ... (counted from 1)
        even = sum(p[1::2]) / len(p[1::2])
        even_dominant += even > odd
    rows.append(("Low-frequency family lives on the even (GJ -10 %) blades",
                 "%d of %d low-family modes have larger even-blade participation" % (even_dominant, len(low_family)),
                 verdict(even_dominant == len(low_family))))

bt, bm, bd = load("flutter_boundary_tuned"), load("flutter_boundary_alternate_mistuned"), load("flutter_boundary_tuned_damped")


def monotone(points):
    pts = sorted(points, key=lambda p: p["axial_mach"])
    return all(b["rotor_speed_rad_s"] < a["rotor_speed_rad_s"] for a, b in zip(pts, pts[1:]))


def speed_at(points, mach):
    pts = sorted(points, key=lambda p: p["axial_mach"])
    for a, b in zip(pts, pts[1:]):
        if a["axial_mach"] <= mach <= b["axial_mach"]:
            t = (mach - a["axial_mach"]) / (b["axial_mach"] - a["axial_mach"])
            return a["rotor_speed_rad_s"] + t * (b["rotor_speed_rad_s"] - a["rotor_speed_rad_s"])
    return float("nan")


if bt and bt["boundary"]:
    tips = [p["tip_relative_mach"] for p in bt["boundary"]]
    rows.append(("Fig. 6: axial Mach at flutter decreases monotonically with rotor speed (tuned)",
                 "%d boundary points" % len(bt["boundary"]), verdict(monotone(bt["boundary"]))))
    design_speed = 4267 * 2 * math.pi / 60
    flutter_speed = speed_at(bt["boundary"], 0.55)
    rows.append(("Tuned design point (4267 rpm, M_ax 0.55) lies well inside the unstable region",
                 "tuned boundary at M_ax 0.55: %.0f rpm" % (flutter_speed * 60 / 2 / math.pi),
                 verdict(flutter_speed < design_speed)))
    switches = [p for p in bt["boundary"] if p.get("crossing") == "switch"]
    why = ""
    if switches:
        why = "; %d of %d sustained-boundary points are set where the transonic rule switches a strip (%s)" % (
            len(switches), len(bt["boundary"]),
            " / ".join(sorted({p.get("detail", "").split(";")[0] for p in switches})))
    rows.append(("Tip relative Mach along the tuned boundary about 1.15",
                 "%.2f to %.2f (mean %.2f)%s" % (min(tips), max(tips), sum(tips) / len(tips), why),
                 verdict(abs(sum(tips) / len(tips) - 1.15) < 0.1)))
if bm and bm["boundary"]:
    tips = [p["tip_relative_mach"] for p in bm["boundary"]]
    rows.append(("Tip relative Mach along the mistuned boundary about 1.53",
                 "%.2f to %.2f (mean %.2f)" % (min(tips), max(tips), sum(tips) / len(tips)),
                 verdict(abs(sum(tips) / len(tips) - 1.53) < 0.1)))
    if bt and bt["boundary"]:
        right = all(speed_at(bm["boundary"], p["axial_mach"]) > p["rotor_speed_rad_s"]
                    for p in bt["boundary"] if not math.isnan(speed_at(bm["boundary"], p["axial_mach"])))
        rows.append(("Mistuned boundary lies to the right (more stable) of the tuned one",
                 "at every axial Mach number of both" if right else "not at every axial Mach number",
                 verdict(right)))
    even = 0
    for p in bm["boundary"]:
        part = p["blade_participation"]
        even += sum(part[1::2]) > sum(part[0::2])
    rows.append(("Mistuned boundary's critical mode concentrated on the even (low-frequency) blades",
                 "%d of %d boundary points" % (even, len(bm["boundary"])), verdict(even == len(bm["boundary"]))))


def onsets(run):
    """Per axial Mach: the start of the first sustained interval entered by a
    smooth root (kind onset), from the stability map."""
    out = {}
    for line in run.get("stability_lines", []):
        for iv in line["unstable_intervals"]:
            if iv["sustained"] and iv["kind"] == "onset":
                out[round(line["axial_mach"], 6)] = iv["start"]
                break
    return out


def first_any(run):
    return {round(p["axial_mach"], 6): (p["first_unstable"], p["first_unstable_kind"]) for p in run["boundary"]}


if bd and bd["boundary"]:
    low = sorted((p for p in bd["boundary"] if 0.35 - 1e-9 <= p["axial_mach"] <= 0.45 + 1e-9),
                 key=lambda p: p["axial_mach"])
    text = ", ".join("M %.2f: %.1f rad/s (%s)" % (p["axial_mach"], p["rotor_speed_rad_s"], p["crossing"]) for p in low)
    rows.append(("Damped rotor: sustained boundary monotonic over axial Mach 0.35-0.45 (issue 19)",
                 text or "no boundary points there", verdict(len(low) >= 2 and monotone(low))))
if bd and bt and bd["boundary"] and bt["boundary"]:
    tuned = {round(p["axial_mach"], 6): p for p in bt["boundary"]}
    damped = {round(p["axial_mach"], 6): p for p in bd["boundary"]}
    common = sorted(set(tuned) & set(damped))
    shifts = [(m, damped[m]["rotor_speed_rad_s"] - tuned[m]["rotor_speed_rad_s"],
               tuned[m]["crossing"], damped[m]["crossing"]) for m in common]
    rows.append(("Torsional damping ratio 0.002 is significantly stabilizing",
                 "sustained boundary to sustained boundary (tuned kind -> damped kind): %s rad/s" % (
                     ", ".join("M %.2f %+.1f (%s -> %s)" % s for s in shifts) or "none"),
                 verdict(bool(shifts) and min(s[1] for s in shifts) > 0)))
# Transonic treatment as a modelling choice (issue 19 item 4): the tuned
# boundary with the blended rule against the switch.
bb = load("flutter_boundary_tuned_blended")
if bt and bb and bt["boundary"] and bb["boundary"]:
    switch = {round(p["axial_mach"], 6): p for p in bt["boundary"]}
    blend = {round(p["axial_mach"], 6): p for p in bb["boundary"]}
    common = sorted(set(switch) & set(blend))
    moves = [blend[m]["rotor_speed_rad_s"] - switch[m]["rotor_speed_rad_s"] for m in common]
    rows.append(("Tuned boundary: transonic_treatment \"blend\" against \"switch\" (a modelling choice, not the paper's)",
                 "%s rad/s (blend minus switch; %d of %d blend points are smooth onsets)" % (
                     ", ".join("M %.2f %+.1f" % (m, d) for m, d in zip(common, moves)) or "no common points",
                     sum(blend[m]["crossing"] == "onset" for m in common), len(common)),
                 "moves %.1f to %.1f rad/s" % (min(moves), max(moves)) if moves else "-"))
for run, label in ((bt, "tuned"), (bm, "alternate mistuned"), (bd, "tuned damped")):
    if run and run["boundary"]:
        early = [p for p in run["boundary"] if p["first_unstable"] < p["rotor_speed_rad_s"] - 1e-9]
        if early:
            rows.append(("Instabilities before the sustained boundary (%s; not the paper's)" % label,
                         "; ".join("M %.2f: %s at %.1f rad/s (width %.3g)" % (
                             p["axial_mach"], p["first_unstable_kind"], p["first_unstable"], p["first_unstable_width"])
                                   for p in early), "reported (stability map)"))

# Converged beam basis beside the paper's 2-2-2 (issue 19 item 5).
converged_rows = []
basis = None
for run in ("campbell", "tuned_design_point", "alternate_mistuned_design_point",
            "flutter_boundary_tuned", "flutter_boundary_alternate_mistuned"):
    a, b = load(run), load(run + "_converged")
    if not a or not b:
        continue
    if run == "campbell":
        # Paired by label: the bases order the modes differently (2F of
        # 2-2-2 lies above 1T).
        by_label = {m["label"]: m for m in b["campbell"]["modes"]}
        for ma in a["campbell"]["modes"]:
            mb = by_label.get(ma["label"])
            converged_rows.append(("Campbell %s at 0 / %.0f rad/s (Hz)" % (ma["label"], a["campbell"]["rotor_speed_rad_s"][-1]),
                                   "%.1f / %.1f" % (ma["frequency_hz"][0], ma["frequency_hz"][-1]),
                                   "%.1f / %.1f" % (mb["frequency_hz"][0], mb["frequency_hz"][-1]) if mb
                                   else "not among the first modes"))
    elif "design_point" in run:
        def dp(r):
            ev = r["eigenvalues"]
            unstable = [e for e in ev if e["mu_bar"] > 0]
            return "max mu %.3g, %d unstable" % (max(e["mu_bar"] for e in ev), len(unstable))
        converged_rows.append(("%s: least stable mu" % run.replace("_", " "), dp(a), dp(b)))
    else:
        ba = {round(p["axial_mach"], 6): p for p in a["boundary"]}
        bb = {round(p["axial_mach"], 6): p for p in b["boundary"]}
        for m in sorted(set(ba) | set(bb)):
            fmt = lambda p: "%.1f rad/s (%s)" % (p["rotor_speed_rad_s"], p["crossing"]) if p else "none"
            converged_rows.append(("%s: sustained boundary at M %.2f" % (run.replace("flutter_boundary_", "").replace("_", " "), m),
                                   fmt(ba.get(m)), fmt(bb.get(m))))

# Wall and CPU seconds of each run, as scripts/reproduce-paper measured them.
costs = []
if os.path.exists(os.path.join(out, "run_costs.tsv")):
    with open(os.path.join(out, "run_costs.tsv")) as f:
        next(f)
        for line in f:
            name, threads, wall, cpu = line.split("\t")
            costs.append((name, threads, float(wall), float(cpu)))

with open(os.path.join(out, "summary.md"), "w") as f:
    f.write("# Reproduction of Kaza & Kielb (1988)\n\n")
    f.write("Generated by `scripts/reproduce-paper` in %s s on this machine. "
            "Figures: `fig3_campbell.png`, `fig4_beam_vs_typical_section.png`, "
            "`fig5_tuned_vs_mistuned.png`, `fig6_flutter_boundaries.png` (and SVG); every run's "
            "tables, plots and manifest are in `runs/`.\n\n" % elapsed)
    f.write("| paper's finding | astromic | verdict |\n|---|---|---|\n")
    for finding, ours, ok in rows:
        f.write("| %s | %s | %s |\n" % (finding, ours, ok))
    if converged_rows:
        f.write("\n## Converged beam basis beside the paper's 2-2-2\n\n")
        f.write("The same runs with the beam basis of `scripts/reproduce-paper` (CONVERGED_BASIS, "
                "chosen by the convergence study in `docs/validation.md`); runs in `runs/*_converged`.\n\n")
        f.write("| quantity | 2-2-2 (paper) | converged basis |\n|---|---|---|\n")
        for q, a, b in converged_rows:
            f.write("| %s | %s | %s |\n" % (q, a, b))
    if costs:
        f.write("\n## Cost of each run\n\n")
        f.write("%s; CPU is user + system time of the run (all its threads).\n\n" % (
            "%d runs at a time, one thread each, longest first" % jobs if jobs > 1
            else "one run at a time, each with all cores"))
        f.write("| run | threads | wall s | CPU s |\n|---|---|---|---|\n")
        for name, threads, wall, cpu in costs:
            f.write("| %s | %s | %.1f | %.1f |\n" % (name, threads, wall, cpu))
        f.write("| all runs | | %s (elapsed, with the figures) | %.1f |\n" % (
            elapsed, sum(c[3] for c in costs)))
    f.write("\nThe reasons for disagreements, where known, are in `docs/validation.md`.\n")
print(open(os.path.join(out, "summary.md")).read())
