#!/usr/bin/env bash
# Build the separate Blender venv used by the `blender`-marked real-client test (tests/usd/test_blender_import.py).
# bpy pins numpy<2 and needs one exact Python minor, so it never goes into the project's main venv.
# bpy 5.1+ wheels need Python 3.13; on Python 3.11 the newest is 5.0.1 (the version usd-dcc.md was verified with).
# Usage: bash tests/usd/make_blender_venv.sh [VENV_DIR]   (default: .venv-blender at the repo root)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
venv="${1:-$here/.venv-blender}"
py="${BLENDER_PYTHON:-python3.11}"
case "$("$py" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')" in
  3.11) spec="${BPY_SPEC:-bpy==5.0.1}" ;;
  3.13) spec="${BPY_SPEC:-bpy==5.2.3}" ;;
  *) echo "make_blender_venv: $py is not Python 3.11 or 3.13 (bpy wheels exist only for those); set BLENDER_PYTHON" >&2; exit 2 ;;
esac
"$py" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet "$spec" "numpy<2"
"$venv/bin/python" -c "import bpy; print('bpy', bpy.app.version_string)"
