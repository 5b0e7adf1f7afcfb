#!/usr/bin/env bash
# Installs everything the project needs on a fresh machine of the project's kind:
# libclang-dev (fmi-sys runs bindgen at build time), libtbb12 (ecospy's native library needs it)
# and a Python venv with pinned packages.
# Safe to run again: each step is skipped when it is already done.
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
# Read the cache once: `ldconfig -p | grep -q` fails under pipefail when grep stops early.
libraries=$(ldconfig -p 2>/dev/null || true)
grep -q 'libclang\(-[0-9.]*\)\?\.so' <<<"$libraries" || missing+=(libclang-dev)
grep -q 'libtbb\.so\.12' <<<"$libraries" || missing+=(libtbb12)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]} (apt)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  python3 -m venv .venv
fi
if ! cmp -s requirements.txt .venv/.requirements.installed; then
  echo "setup: installing Python requirements"
  .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt
  cp requirements.txt .venv/.requirements.installed
fi
