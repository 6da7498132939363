#!/usr/bin/env bash
# Makes .venv hold exactly tests/requirements.txt (the pinned fmpy, libcosimpy, ecospy, ...).
# Used by the test suite and by the packaging binary before it runs the closed-loop demo.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV=.venv
REQUIREMENTS=tests/requirements.txt
STAMP=$VENV/.requirements.sha256

# libcosimpy ships cp311 wheels only, so prefer Python 3.11.
pick_python() {
  command -v python3.11 || command -v python3
}

# The stamp records the requirements (with studies/pyproject.toml, the pinned dependencies of
# the `-e ./studies` line) and the interpreter the venv was built from.
requirements_stamp() {
  { sha256sum "$REQUIREMENTS" studies/pyproject.toml; "$VENV/bin/python" --version; } | sha256sum | cut -d' ' -f1
}

ensure_venv() {
  if ! "$VENV/bin/python" -c 'import sys' >/dev/null 2>&1; then
    local python
    python=$(pick_python)
    if ! "$python" -c 'import ensurepip, venv' >/dev/null 2>&1 && [[ $(id -u) -eq 0 ]]; then
      apt-get update -qq && apt-get install -y -qq python3-venv >/dev/null
    fi
    rm -rf "$VENV"
    "$python" -m venv "$VENV"
  fi
  if [[ ! -f $STAMP || $(cat "$STAMP") != "$(requirements_stamp)" ]]; then
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$REQUIREMENTS"
    requirements_stamp >"$STAMP"
  fi
}

ensure_venv
