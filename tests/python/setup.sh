#!/usr/bin/env bash
# The Python tests' environment (tests/python/run.sh): installs python3-venv and python3-pip
# when missing (as root or through sudo), creates a fresh virtual environment under the target
# directory and installs maturin, pytest, numpy, PanelAero and pyNastran from the package
# registry. tests/run.sh starts it in the background while cargo compiles (the installs wait on
# the network, the build on the CPU) and then runs tests/python/run.sh with
# FREEPLAY_PYTHON_ENV_READY=1; run alone, tests/python/run.sh calls it first.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}

if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq python3-venv python3-pip >/dev/null
fi

venv=$CARGO_TARGET_DIR/python-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
# panelaero: the reference of crates/python/tests/test_dlm_panelaero.py; pyNastran (with
# scipy): the third-party op4 writer and reader of crates/python/tests/test_op4_pynastran.py.
"$venv/bin/python" -m pip install --quiet "maturin>=1.9.4,<2" pytest numpy panelaero "pyNastran==1.4.1"
