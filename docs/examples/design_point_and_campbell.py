"""Runs the NASA fan's tuned design point and its Campbell diagram through
the Python API and plots both with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/design_point_and_campbell.py OUTDIR
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import astromic  # noqa: E402

configs = Path(__file__).resolve().parents[2] / "configs" / "nasa_fan"
out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python_example")
out.mkdir(parents=True, exist_ok=True)

# Stability at the design point: eigenvalues mu_bar + i nu_bar, flutter when mu_bar > 0.
design = astromic.load(configs / "tuned_design_point.toml").run()
ev = design["eigenvalues"]
least = design.json["least_stable"]
print(f"design point: least stable mode at IBPA {least['ibpa_deg']:.1f} deg, "
      f"mu_bar = {least['mu_bar']:.3e} ({'stable' if design.json['stable'] else 'flutter'})")

# Campbell diagram, finer than the config's default.
campbell = astromic.load(configs / "campbell.toml", overrides={"campbell.points": 31}).run()
cd = campbell["campbell"]

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
forward = ev["ibpa_deg"] <= 180.0
points = ax1.scatter(ev["mu_bar"][forward], ev["nu_bar"][forward], c=ev["ibpa_deg"][forward],
                     marker="o", label="forward travelling waves", cmap="viridis", vmin=0,
                     vmax=360)
ax1.scatter(ev["mu_bar"][~forward], ev["nu_bar"][~forward], c=ev["ibpa_deg"][~forward],
            marker="x", label="backward travelling waves", cmap="viridis", vmin=0, vmax=360)
fig.colorbar(points, ax=ax1, label="interblade phase angle (deg)")
ax1.axvline(0.0, color="k", lw=0.8)
ax1.set_xlabel(r"$\bar\mu$ (real part; flutter when > 0)")
ax1.set_ylabel(r"$\bar\nu$ (frequency / $\omega_0$)")
ax1.set_title("Tuned design point, torsion modes")
ax1.legend(fontsize=8)

for mode in np.unique(cd["mode_id"]):
    rows = cd["mode_id"] == mode
    ax2.plot(cd["rotor_speed_rpm"][rows], cd["frequency_hz"][rows], lw=2,
             label=cd["label"][rows][0])
rpm = np.linspace(0.0, cd["rotor_speed_rpm"].max(), 2)
for order in range(1, 9):
    ax2.plot(rpm, order * rpm / 60.0, color="0.7", lw=0.8)
ax2.set_ylim(0, 1.1 * cd["frequency_hz"].max())
ax2.set_xlabel("rotor speed (rpm)")
ax2.set_ylabel("frequency (Hz)")
ax2.set_title("Campbell diagram (engine orders 1-8 in grey)")
ax2.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "design_point_and_campbell.png", dpi=120)
fig.savefig(out / "design_point_and_campbell.svg")
print("plots written to", out)
