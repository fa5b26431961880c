"""The Python API: configs, runs, coefficients and errors.

The references are independent of astromic's C++ code where physics is
involved: Theodorsen's function from Bessel functions evaluated here by their
integral representations (Abramowitz & Stegun 9.1.21 and 9.1.22), and the
CLI's own output for the same config where the API must agree with it byte
for byte.
"""

import json
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import astromic

SOURCE = Path(os.environ["ASTROMIC_SOURCE_DIR"])
CLI = os.environ["ASTROMIC_CLI"]
FAN = SOURCE / "configs" / "nasa_fan"


def bessel_j_y(n, x):
    """J_n(x) and Y_n(x), integer n >= 0, x > 0 (A&S 9.1.21, 9.1.22)."""
    tau = np.linspace(0.0, np.pi, 20001)
    j = np.trapz(np.cos(n * tau - x * np.sin(tau)), tau) / np.pi
    t = np.linspace(0.0, 12.0, 240001)
    y = (np.trapz(np.sin(x * np.sin(tau) - n * tau), tau) / np.pi
         - np.trapz((np.exp(n * t) + (-1) ** n * np.exp(-n * t)) * np.exp(-x * np.sinh(t)), t)
         / np.pi)
    return j, y


def theodorsen_loads(k, a):
    """[[l_hh, l_ha], [l_ah, l_aa]] of an isolated incompressible flat plate
    (docs/theory/aero-conventions.md sec. 5; Theodorsen 1935)."""
    j0, y0 = bessel_j_y(0, k)
    j1, y1 = bessel_j_y(1, k)
    h0, h1 = j0 - 1j * y0, j1 - 1j * y1  # Hankel functions of the second kind
    c = h1 / (h1 + 1j * h0)
    l_h = 1 - 2j * c / k
    l_a = 0.5 - 1j * (1 + 2 * c) / k - 2 * c / k**2
    m_h, m_a = 0.5, 3.0 / 8.0 - 1j / k
    s = 0.5 + a
    return np.array([[l_h, l_a - s * l_h],
                     [m_h - s * l_h, m_a - s * (l_a + m_h) + s * s * l_h]])


def test_bessel_reference_is_right():
    # Tabulated values (A&S Table 9.1): J0(1) = 0.7651976866, Y1(2) = -0.1070324315.
    assert abs(bessel_j_y(0, 1.0)[0] - 0.7651976866) < 1e-8
    assert abs(bessel_j_y(1, 2.0)[1] + 0.1070324315) < 1e-7


def test_version_and_plugins():
    assert astromic.__version__.count(".") == 2
    names = {p["name"] for p in astromic.plugins()}
    assert {"beam_galerkin", "smith_subsonic", "adamczyk_goldstein", "theodorsen"} <= names
    aero = astromic.plugins("aero_model")
    assert aero and all(p["kind"] == "aero_model" for p in aero)
    with pytest.raises(ValueError):
        astromic.plugins("aero")
    d = astromic.describe("smith_subsonic")
    assert d["kind"] == "aero_model" and any(p["name"] == "tolerance" for p in d["parameters"])
    with pytest.raises(astromic.PluginError, match="smith_subsonic"):
        astromic.describe("smith_subsonc")


@pytest.mark.parametrize("k", [0.2, 0.8])
def test_theodorsen_plugin_against_bessel_functions(k):
    pivot = np.array([-0.5, 0.0, 0.3])
    c = astromic.coefficients("theodorsen", mach=0.0, reduced_frequency=k, gap_chord=1.0,
                              stagger_deg=0.0, ibpa_deg=0.0, pivot=pivot)
    assert c.loads.shape == (3, 2, 2)
    for i, a in enumerate(pivot):
        ref = theodorsen_loads(k, a)
        assert np.max(np.abs(c.loads[i] - ref)) < 1e-7 * np.max(np.abs(ref))
    assert np.array_equal(c.l_ha, c.loads[:, 0, 1])
    assert list(c.status) == ["ok"] * 3


def test_smith_isolated_limit_and_broadcasting():
    # Large gap, M = 0: Smith's cascade tends to Theodorsen's airfoil as
    # (c/s)^2; Richardson extrapolation of s/c = 30 and 60 (as the C++ test).
    k, sigma = 0.5, np.array([[57.3], [-143.2]])
    gaps = np.array([30.0, 60.0])
    c = astromic.coefficients("smith_subsonic", 0.0, k, gaps, 0.0, sigma, 0.0)
    assert c.loads.shape == (2, 2, 2, 2) and c.error_estimate.shape == (2, 2)
    limit = (4.0 * c.loads[:, 1] - c.loads[:, 0]) / 3.0
    ref = theodorsen_loads(k, 0.0)
    assert np.max(np.abs(limit - ref)) < 1e-4 * np.max(np.abs(ref))


def test_coefficients_errors():
    with pytest.raises(astromic.DomainError, match="mach"):
        astromic.coefficients("smith_subsonic", 6.0, 0.5, 1.0, 30.0, 10.0)
    c = astromic.coefficients("smith_subsonic", [0.5, 6.0], 0.5, 1.0, 30.0, 10.0, errors="nan")
    assert list(c.status) == ["ok", "error"] and np.isnan(c.loads[1]).all()
    assert "mach" in c.message[1]
    with pytest.raises(astromic.ConfigError) as e:
        astromic.coefficients("smith_subsonic", 0.5, 0.5, 1.0, 30.0, 10.0, tolerance=-1.0)
    assert e.value.key == "tolerance"
    with pytest.raises(astromic.PluginError):
        astromic.coefficients("no_such_plugin", 0.5, 0.5, 1.0, 30.0, 10.0)


def test_coefficients_release_the_gil():
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.0005)

    worker = threading.Thread(target=count)
    worker.start()
    try:
        before = ticks[0]
        sigma = np.linspace(1.0, 359.0, 400)
        astromic.coefficients("smith_subsonic", 0.7, np.array([[0.3], [0.9]]), 0.9, 45.0, sigma,
                              threads=1)
        during = ticks[0] - before
    finally:
        stop.set()
        worker.join()
    # With the GIL held the counter could move only at the call's two ends.
    assert during >= 6


def test_design_point_matches_the_cli(tmp_path):
    config = FAN / "tuned_design_point.toml"
    cli_out = tmp_path / "cli"
    subprocess.run([CLI, "run", str(config), "-o", str(cli_out), "--threads", "2"], check=True,
                   capture_output=True)
    study = astromic.load(config, threads=2)
    assert study.analysis == "stability" and study.name == "tuned_design_point"
    assert {p["section"] for p in study.plugins} >= {"structure", "aero.subsonic", "solver"}
    api_out = tmp_path / "api"
    study.run(api_out)
    for name in ["results.json", "eigenvalues.csv", "config.resolved.toml"]:
        assert (api_out / name).read_bytes() == (cli_out / name).read_bytes(), name
    res = study.run()
    assert res.output is None
    assert res.json == json.loads((cli_out / "results.json").read_text())
    ev = res["eigenvalues"]
    cli_rows = (cli_out / "eigenvalues.csv").read_text().splitlines()
    assert len(ev) == len(cli_rows) - 1
    assert ev.dtype.names[:3] == ("mode", "mu_bar", "nu_bar")
    assert ev["converged"].dtype == bool and ev["family"].dtype.kind == "U"
    # The paper: the tuned design point is unstable (a forward travelling wave).
    assert ev["mu_bar"].max() > 0


def test_run_to_a_folder_and_overrides(tmp_path):
    out = tmp_path / "dp"
    study = astromic.load(FAN / "tuned_design_point.toml",
                          overrides={"operating_point.rotor_speed_rad_s": 300.0,
                                     "stability.families": ["torsion"]})
    res = study.run(out)
    assert res.output == out and (out / "manifest.json").exists()
    assert "rotor_speed_rad_s = 300.0" in (out / "config.resolved.toml").read_text()
    with pytest.raises(astromic.ResultsExistError):
        study.run(out)
    study.run(out, force=True)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(astromic.ResultsDestinationError):
        study.run(mine, force=True)
    assert (mine / "notes.txt").read_text() == "keep me"


def test_config_errors_carry_the_location(tmp_path):
    bad = tmp_path / "bad.toml"
    text = (FAN / "campbell.toml").read_text().replace("points = 61", "pionts = 61")
    text = text.replace('include = "blade.toml"', f'include = "{FAN / "blade.toml"}"')
    bad.write_text(text)
    with pytest.raises(astromic.ConfigError) as e:
        astromic.load(bad)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("pionts"))
    assert e.value.file.endswith("bad.toml") and e.value.line == line and e.value.column == 1
    assert e.value.key == "campbell.pionts"
    with pytest.raises(astromic.ConfigError):
        astromic.loads("name = 'x'\nanalysis = 'campbell'\n[campbell]\npoints = 'many'\n")
    with pytest.raises(ValueError):
        astromic.load(FAN / "campbell.toml", threads=0)


def test_campbell_from_text():
    text = (FAN / "campbell.toml").read_text().replace('include = "blade.toml"',
                                                      f'include = "{FAN / "blade.toml"}"')
    res = astromic.loads(text, overrides={"campbell.points": 5}).run()
    campbell = res["campbell"]
    speeds = np.unique(campbell["rotor_speed_rad_s"])
    assert len(speeds) == 5 and speeds[0] == 0.0 and speeds[-1] == 600.0
    # Centrifugal stiffening: every mode's frequency rises with rotor speed.
    for mode in np.unique(campbell["mode_id"]):
        f = campbell["frequency_hz"][campbell["mode_id"] == mode]
        assert np.all(np.diff(f) > 0), mode
