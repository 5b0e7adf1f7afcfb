#!/usr/bin/env bash
# An aarch64 CPython 3.11 from Debian's own arm64 packages, unpacked (not installed) into
# target/arm64-python/root, with the aarch64 C library of gcc-aarch64-linux-gnu beside it:
# qemu-user runs it (QEMU_LD_PREFIX=root), so the aarch64 wheel is run here, not only
# inspected (tests/python/test_wheels.py). Called by scripts/setup.sh --for-tests.
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/arm64-python
[[ -x $out/root/usr/bin/python3.11 ]] && exit 0
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "setup: adding Debian's arm64 architecture (for the aarch64 Python's packages)"
  dpkg --add-architecture arm64
  apt-get update -qq
fi
rm -rf "$out"
mkdir -p "$out/debs" "$out/root/lib"
chmod 777 "$out/debs"  # apt downloads as its own user
(cd "$out/debs" && apt-get download -qq python3.11-minimal:arm64 libpython3.11-minimal:arm64 \
  libpython3.11-stdlib:arm64 libexpat1:arm64 zlib1g:arm64 libffi8:arm64)
for deb in "$out"/debs/*.deb; do dpkg -x "$deb" "$out/root"; done
mkdir -p "$out/root/usr/lib/aarch64-linux-gnu"
for lib in /usr/aarch64-linux-gnu/lib/*.so*; do
  ln -sf "$lib" "$out/root/usr/lib/aarch64-linux-gnu/$(basename "$lib")"
done
ln -sf /usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1 "$out/root/lib/ld-linux-aarch64.so.1"
echo "setup: aarch64 Python in $out/root ($(QEMU_LD_PREFIX="$PWD/$out/root" \
  qemu-aarch64 "$out/root/usr/bin/python3.11" -c 'import platform; print(platform.machine())'))"
