#!/usr/bin/env bash
# One-command set-up for a fresh machine (Debian + Python 3.11, no ROS install needed):
#   ./bootstrap.sh main   install everything into .venv, run the main job (default config)
#   ./bootstrap.sh test   install everything into .venv, lint (ruff check .), run the test suite
# Extra arguments go to the job (e.g. ./bootstrap.sh test -k modes).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
root=$PWD
venv=${ROTOR_RIG_VENV:-$root/.venv}
python=${PYTHON:-python3}
job=${1:-}
[ $# -gt 0 ] && shift
case "$job" in main|test) ;; *) echo "usage: $0 main|test [args]" >&2; exit 2 ;; esac

if ! "$python" -c 'import sys; assert sys.version_info[:2] == (3, 11)' 2>/dev/null; then
  echo "bootstrap: needs Python 3.11 as '$python' (set PYTHON=...)" >&2; exit 2
fi
if [ ! -x "$venv/bin/python" ]; then
  if ! "$python" -c 'import ensurepip, venv' 2>/dev/null; then
    # Debian splits venv/ensurepip out of the interpreter package.
    if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
      apt-get update -qq && apt-get install -y -qq python3-venv >/dev/null
    else
      echo "bootstrap: Python's venv module is missing: apt-get install python3-venv" >&2; exit 2
    fi
  fi
  "$python" -m venv "$venv"
fi
stamp="$venv/.rotor_rig-requirements"
if ! cmp -s <(cat requirements.txt requirements-lock.txt setup.py setup.cfg) "$stamp" 2>/dev/null; then
  "$venv/bin/python" -m pip install --disable-pip-version-check -q \
    -r requirements.txt -c requirements-lock.txt
  # the package itself, editable: the console scripts (rotor-rig, sim, …) land in .venv/bin
  "$venv/bin/python" -m pip install --disable-pip-version-check -q --no-deps --no-build-isolation -e .
  cat requirements.txt requirements-lock.txt setup.py setup.cfg > "$stamp"
fi
touch "$venv/COLCON_IGNORE"   # a workspace build must not crawl the venv's share/ folders

# ROS 2 from wheels: the ament index lives in the venv prefix (docs/ros2.md §2).
export AMENT_PREFIX_PATH="$venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export PATH="$venv/bin:$PATH"
# the engine's kernels into numba's cache (a minute or two once after an install, then a no-op):
# the first rig starts in seconds
"$venv/bin/rotor-rig" compile
case "$job" in
  main) exec "$venv/bin/rotor-rig" run --config config/paper.yaml "$@" ;;
  # one BLAS thread per process: the suite's workers share the cores (test/conftest.py)
  test) "$venv/bin/ruff" check --no-cache . && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 \
          exec "$venv/bin/python" -m pytest "$@" ;;
esac
