#!/usr/bin/env bash
# sphflume set-up and entry point. Installs what it needs (gfortran, a virtualenv
# with the Python dependencies, the compiled core), then:
#   ./quickstart.sh run    runs the main job and writes runs/*.h5 plus plots
#   ./quickstart.sh test   runs the test suite
# Safe to rerun: each step is skipped or repeated harmlessly.
set -euo pipefail
cd "$(dirname "$0")"

mode="${1:-run}"
case "$mode" in run|test|setup) ;; *) echo "usage: $0 [run|test|setup]" >&2; exit 2 ;; esac

PY=${PYTHON:-python3}
missing=()
command -v gfortran >/dev/null 2>&1 || missing+=(gfortran)
command -v cc >/dev/null 2>&1 || missing+=(gcc)
command -v pkg-config >/dev/null 2>&1 || missing+=(pkg-config)
# HDF5's Fortran library and modules, for the standalone solver sphflume-solve
ls /usr/include/hdf5/serial/hdf5.mod >/dev/null 2>&1 || missing+=(libhdf5-dev)
"$PY" -c 'import venv, ensurepip' >/dev/null 2>&1 || missing+=(python3-venv)
"$PY" -c 'import sysconfig, os, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
  || missing+=(python3-dev)
if ((${#missing[@]})); then
  echo "installing system packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
VPY=.venv/bin/python
# build tools first: the editable install builds without isolation (and rebuilds on import)
$VPY -m pip install -q --disable-pip-version-check "meson-python>=0.15" "meson>=1.4" ninja "numpy>=1.26"
$VPY -m pip install -q --disable-pip-version-check --no-build-isolation -e ".[test]"

case "$mode" in
  setup)
    echo "sphflume is installed in .venv (activate with: source .venv/bin/activate)" ;;
  test)
    # one worker process per core, one OpenMP thread each (two processes use two cores better
    # than two threads in one: the thread speed-up is 1.2-1.7x on 2 cores); a test file's tests
    # stay on one worker, so its shared runs are made once
    export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
    exec $VPY -m pytest -q --durations=15 -n auto --dist loadfile ;;
  run)
    mkdir -p runs
    # The main job: the paper's pile-supported floating breakwater at the coarse default resolution
    # (with --companion: the same flume without the box too, for the wave that reaches it)
    exec .venv/bin/sphflume run cases/floating_breakwater.toml -o runs/floating_breakwater.h5 --overwrite --companion --plot ;;
esac
