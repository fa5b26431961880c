#!/usr/bin/env bash
# Installs the build into a scratch prefix and imports the installed package
# with PYTHONPATH at the installed site directory only: the install rules,
# the package's plugin folder (relative to the package) and the module agree.
set -euo pipefail
build=$1 prefix=$2 python=$3
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
package=$(find "$prefix" -path '*-packages/astromic/__init__.py' -printf '%h\n' | head -n 1)
[ -n "$package" ] || { echo "installed package not found under $prefix"; exit 1; }
cd /
env -u ASTROMIC_PLUGIN_PATH PYTHONPATH="$(dirname "$package")" "$python" - "$prefix" <<'PY'
import os, sys
import astromic
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(astromic.__file__).startswith(prefix), astromic.__file__
found = astromic.plugins()
names = {p["name"] for p in found}
assert {"beam_galerkin", "smith_subsonic", "adamczyk_goldstein"} <= names, names
assert all(os.path.realpath(p["file"]).startswith(prefix) for p in found), found
print("installed astromic", astromic.__version__, "with", len(found), "plugins from", prefix)
PY
