"""astromic: flutter of mistuned turbomachinery blade rows, from Python.

The package drives the same C++ code as the ``astromic`` command::

    import astromic
    study = astromic.load("configs/nasa_fan/tuned_design_point.toml",
                          overrides={"operating_point.rotor_speed_rad_s": 420.0})
    results = study.run()                 # or study.run("results/dp", force=True)
    ev = results["eigenvalues"]           # numpy structured array, CSV column names
    print(ev["mu_bar"].max(), results.json["least_stable"])

    c = astromic.coefficients("smith_subsonic", mach=0.5, reduced_frequency=0.5,
                              gap_chord=1.0, stagger_deg=30.0,
                              ibpa_deg=numpy.arange(0, 360, 5), pivot=0.0)
    c.loads.shape                         # (72, 2, 2): [[l_hh, l_ha], [l_ah, l_aa]]

Errors are exceptions: ConfigError (with file, line, column, key),
ConvergenceError, DomainError, PluginError, ResultsDestinationError and its
ResultsExistError; all derive
from astromic.Error. Units are SI, as in configs; angles in degrees where the
name says ``_deg``. Conventions: docs/theory/aero-conventions.md and
docs/theory/eigenproblem.md.
"""

import csv as _csv
import json as _json
import math as _math
import os as _os
import tempfile as _tempfile
from pathlib import Path as _Path

import numpy as _np

from . import _paths
from ._errors import (ConfigError, ConvergenceError, DomainError, Error, PluginError,
                      ResultsDestinationError, ResultsExistError)


def _add_plugin_folder():
    # Plugins are found through ASTROMIC_PLUGIN_PATH (after any folder the
    # user put there) because the interpreter, not astromic, is the running
    # executable the loader would otherwise search beside.
    folder = _paths.PLUGIN_DIR
    parts = [p for p in _os.environ.get("ASTROMIC_PLUGIN_PATH", "").split(":") if p]
    if folder not in parts:
        parts.append(folder)
        _os.environ["ASTROMIC_PLUGIN_PATH"] = ":".join(parts)


_add_plugin_folder()

from . import _astromic  # noqa: E402  (needs the plugin path first)

_astromic._set_error_types(ConfigError, ConvergenceError, DomainError, PluginError,
                           ResultsExistError, ResultsDestinationError)

__version__ = _astromic.__version__
git_commit = _astromic.git_commit
sdk_abi_version = _astromic.sdk_abi_version

__all__ = [
    "load", "loads", "Study", "Results", "coefficients", "Coefficients", "plugins", "describe",
    "Error", "ConfigError", "ConvergenceError", "DomainError", "PluginError",
    "ResultsExistError", "ResultsDestinationError", "__version__",
]


def plugins(kind=None):
    """The plugins found: a list of dicts (name, kind, version, description, file).

    ``kind``: None, or one of "structural_model", "aero_model",
    "mistuning_pattern", "solver".
    """
    return _astromic.plugins(kind)


def describe(name):
    """A plugin's descriptor and parameter table (as ``astromic describe``)."""
    return _astromic.describe(name)


def _toml_value(value, key):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not _math.isfinite(value):
            raise ConfigError(f"{key}: {value} is not a finite number",
                              [{"file": "overrides", "line": 0, "column": 0, "key": key,
                                "message": f"{value} is not a finite number"}])
        return repr(value)
    if isinstance(value, (str, _os.PathLike)):
        return _json.dumps(str(value))
    if isinstance(value, _np.generic):
        return _toml_value(value.item(), key)
    if isinstance(value, (list, tuple, _np.ndarray)):
        return "[" + ", ".join(_toml_value(v, key) for v in list(value)) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v, key + '.' + k)}"
                                for k, v in value.items()) + " }"
    raise TypeError(f"override {key}: cannot express a {type(value).__name__} in TOML")


def _override_lines(overrides):
    if not overrides:
        return []
    if not isinstance(overrides, dict):
        raise TypeError("overrides must be a dict {dotted.key: value}")
    return [f"{key}={_toml_value(value, key)}" for key, value in overrides.items()]


def _threads_value(threads):
    if threads is None:
        return 0
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads must be a positive integer or None, got {threads!r}")
    return threads


def load(path, overrides=None, threads=None):
    """Loads and validates a config file; returns a :class:`Study`.

    ``overrides`` is a dict of dotted keys to values, as ``--set`` on the
    command line (``{"operating_point.rotor_speed_rad_s": 420.0}``).
    Raises ConfigError (every issue, with file, line, column, key).
    """
    path = _Path(path)
    core = _astromic.load(str(path), _override_lines(overrides), _threads_value(threads))
    return Study(core, source=str(path))


def loads(text, overrides=None, threads=None, name="<string>"):
    """As :func:`load`, from TOML text (``include`` paths are relative to the
    working directory)."""
    core = _astromic.loads(text, name, _override_lines(overrides), _threads_value(threads))
    return Study(core, source=name)


class Study:
    """A validated config with its plugins created (``astromic.load``)."""

    def __init__(self, core, source):
        self._core = core
        self._source = source

    @property
    def name(self):
        return self._core.name

    @property
    def analysis(self):
        return self._core.analysis

    @property
    def threads(self):
        return self._core.threads

    @property
    def plugins(self):
        """The plugins the config selected, with the config section of each."""
        return self._core.plugins

    def resolved_toml(self):
        """Every value with its default filled in (config.resolved.toml)."""
        return self._core.resolved_toml()

    def check(self):
        """The config was validated when it was loaded; returns what
        ``astromic check`` prints, as a dict."""
        return {"name": self.name, "analysis": self.analysis, "plugins": self.plugins}

    def run(self, output=None, force=False, progress=False):
        """Runs the analysis; returns :class:`Results`.

        ``output``: the results folder to write (as ``astromic run -o``), or
        None to keep the results in memory only. ``force`` replaces an
        existing results folder. Raises ConvergenceError when the analysis
        does not converge, ConfigError for values found invalid while
        running, ResultsExistError when ``output`` exists without ``force``.
        """
        command = f"python: astromic.load({self._source!r}).run({str(output)!r})"
        if output is not None:
            folder = _Path(output)
            self._core.run(str(folder), bool(force), bool(progress), command)
            return Results.read(folder, keep=True)
        with _tempfile.TemporaryDirectory(prefix="astromic-") as tmp:
            folder = _Path(tmp) / "results"
            self._core.run(str(folder), False, bool(progress), command)
            return Results.read(folder, keep=False)

    def __repr__(self):
        return f"<astromic.Study {self.name!r} analysis={self.analysis!r}>"


def _column(values):
    present = [v for v in values if v != ""]
    if present and all(v in ("true", "false") for v in present):
        return _np.array([v == "true" for v in values], dtype=bool)
    try:
        return _np.array([float(v) if v != "" else _np.nan for v in values], dtype=float)
    except ValueError:
        return _np.array(values, dtype=str)


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(_csv.reader(row for row in f if not row.startswith("#")))
    if not rows:
        return _np.zeros(0)
    header, body = rows[0], rows[1:]
    columns = [_column([r[i] if i < len(r) else "" for r in body]) for i in range(len(header))]
    dtype = [(name, col.dtype) for name, col in zip(header, columns)]
    table = _np.empty(len(body), dtype=dtype)
    for name, col in zip(header, columns):
        table[name] = col
    return table


class Results:
    """What a run wrote: ``json`` (results.json as a dict), ``manifest``,
    ``tables`` (every CSV as a numpy structured array whose field names are
    the CSV's column names, units in the names), ``output`` (the folder, or
    None when the run was kept in memory) and ``files``."""

    def __init__(self, json, manifest, tables, output, files):
        self.json = json
        self.manifest = manifest
        self.tables = tables
        self.output = output
        self.files = files

    @classmethod
    def read(cls, folder, keep):
        folder = _Path(folder)
        with open(folder / "results.json", encoding="utf-8") as f:
            json = _json.load(f)
        with open(folder / "manifest.json", encoding="utf-8") as f:
            manifest = _json.load(f)
        tables = {p.stem: _read_csv(p) for p in sorted(folder.glob("*.csv"))}
        files = sorted(p.name for p in folder.iterdir())
        return cls(json, manifest, tables, folder if keep else None, files)

    def __getitem__(self, table):
        return self.tables[table]

    def __contains__(self, table):
        return table in self.tables

    def __repr__(self):
        where = str(self.output) if self.output else "in memory"
        return f"<astromic.Results {self.json.get('analysis')!r} ({where}); tables {sorted(self.tables)}>"


class Coefficients:
    """Cascade aero coefficients of :func:`coefficients`, broadcast shape ``S``.

    ``loads[..., 2, 2]`` = [[l_hh, l_ha], [l_ah, l_aa]] (Kaza & Kielb eq. 8
    normalisation, e^{+i omega t}); ``l_hh`` ... ``l_aa`` are views of it;
    ``error_estimate``, ``resonance_margin`` (float, shape S), ``status``
    (str: ok, near_resonance, resonant, or error) and ``message``.
    """

    def __init__(self, loads, error_estimate, resonance_margin, status, message):
        self.loads = loads
        self.error_estimate = error_estimate
        self.resonance_margin = resonance_margin
        self.status = status
        self.message = message

    l_hh = property(lambda self: self.loads[..., 0, 0])
    l_ha = property(lambda self: self.loads[..., 0, 1])
    l_ah = property(lambda self: self.loads[..., 1, 0])
    l_aa = property(lambda self: self.loads[..., 1, 1])

    def __repr__(self):
        return f"<astromic.Coefficients shape={self.loads.shape[:-2]}>"


def coefficients(aero, mach, reduced_frequency, gap_chord, stagger_deg, ibpa_deg, pivot=0.0,
                 threads=None, errors="raise", **params):
    """Cascade coefficients of an aero plugin, broadcast over every argument.

    ``mach`` (chordwise), ``reduced_frequency`` (omega b / U, b semichord),
    ``gap_chord`` (s/c), ``stagger_deg``, ``ibpa_deg`` (forward travelling
    wave for 0 < ibpa < 180), ``pivot`` (semichords aft of mid-chord) are
    scalars or arrays that numpy broadcasts together; ``params`` are the
    plugin's parameters (``astromic.describe(aero)``). Cases run on
    ``threads`` threads (default: all cores) without the GIL.
    ``errors="raise"`` raises DomainError / ConvergenceError for the first
    failing case; ``errors="nan"`` returns NaN with status "error" instead.
    """
    if errors not in ("raise", "nan"):
        raise ValueError("errors must be 'raise' or 'nan'")
    arrays = _np.broadcast_arrays(*[_np.asarray(a, dtype=float) for a in
                                    (mach, reduced_frequency, gap_chord, stagger_deg, ibpa_deg,
                                     pivot)])
    shape = arrays[0].shape
    flat = [_np.ascontiguousarray(a.reshape(-1)) for a in arrays]
    lines = "".join(f"{key} = {_toml_value(value, key)}\n" for key, value in params.items())
    workers = _threads_value(threads) or (_os.cpu_count() or 1)
    loads, estimate, margin, status, message = _astromic.coefficients(
        aero, *flat, lines, workers, errors == "raise")
    return Coefficients(loads.reshape(shape + (2, 2)), estimate.reshape(shape),
                        margin.reshape(shape), _np.array(status, dtype=str).reshape(shape),
                        _np.array(message, dtype=object).reshape(shape))
