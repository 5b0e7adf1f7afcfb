#!/usr/bin/env bash
# Installs everything the project needs on a fresh machine of the project's kind:
# - Debian packages: libclang-dev (fmi-sys runs bindgen at build time), libtbb12 (ecospy's
#   native library), and for the other platforms MinGW-w64 and aarch64 gcc (linkers and the C
#   test master), qemu-user and Wine (to run those binaries here), llvm (llvm-lipo, llvm-objdump);
# - the Rust targets of the platform table, and a pinned cargo-zigbuild (zig itself comes from
#   the pinned PyPI package ziglang in the venv);
# - a Python venv with the pinned requirements.txt;
# - with --for-tests, also rcodesign (the apple-codesign crate), the second verifier of the
#   macOS binary's ad-hoc signature, and Chromium with its driver (Debian's chromium and
#   chromium-driver), the browser the documentation site's test opens it in, and an aarch64
#   Python from Debian's arm64 packages (scripts/arm64-python.sh) for qemu to run a wheel in.
# Safe to run again: each step is skipped when it is already done.
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
# Read the cache once: `ldconfig -p | grep -q` fails under pipefail when grep stops early.
libraries=$(ldconfig -p 2>/dev/null || true)
grep -q 'libclang\(-[0-9.]*\)\?\.so' <<<"$libraries" || missing+=(libclang-dev)
grep -q 'libtbb\.so\.12' <<<"$libraries" || missing+=(libtbb12)
command -v x86_64-w64-mingw32-gcc >/dev/null || missing+=(gcc-mingw-w64-x86-64)
command -v aarch64-linux-gnu-gcc >/dev/null || missing+=(gcc-aarch64-linux-gnu)
command -v qemu-aarch64 >/dev/null || missing+=(qemu-user)
command -v wine >/dev/null || missing+=(wine wine64)
compgen -G '/usr/bin/llvm-lipo*' >/dev/null || missing+=(llvm)
if [ "${1:-}" = "--for-tests" ]; then
  # The documentation site's test opens it in a real browser.
  command -v chromium >/dev/null || missing+=(chromium)
  command -v chromedriver >/dev/null || missing+=(chromium-driver)
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]} (apt)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi

targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin)
installed_targets=$(rustup target list --installed)
for target in "${targets[@]}"; do
  grep -qx "$target" <<<"$installed_targets" || rustup target add "$target"
done

zigbuild_version=0.24.1
if [ "$(cargo-zigbuild --version 2>/dev/null || true)" != "cargo-zigbuild $zigbuild_version" ]; then
  echo "setup: installing cargo-zigbuild $zigbuild_version"
  cargo install --locked --quiet cargo-zigbuild --version "$zigbuild_version"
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

# The project's Python package, from its Rust crate (maturin from the pinned requirements; no
# build isolation, so nothing is fetched behind the pins). Cargo rebuilds only what changed.
echo "setup: building the stictionvalve Python package"
PATH="$PWD/.venv/bin:$PATH" .venv/bin/python -m pip install -q --disable-pip-version-check \
  --no-build-isolation --no-deps --force-reinstall ./stictionvalve-py

if [ "${1:-}" = "--for-tests" ]; then
  # An aarch64 Python (Debian's arm64 packages, unpacked) for qemu to run the aarch64 wheel.
  bash scripts/arm64-python.sh
  codesign_version=0.29.0
  if [ "$(rcodesign --version 2>/dev/null || true)" != "apple-codesign $codesign_version" ]; then
    echo "setup: installing rcodesign $codesign_version (apple-codesign; a few minutes)"
    cargo install --locked --quiet apple-codesign --version "$codesign_version"
  fi
fi
