#!/usr/bin/env bash
# The Python package's wheels for every desk, into target/wheels/: abi3 (CPython 3.9 and
# later), one per platform, each carrying the two FMUs (stictionvalve.fmu_path()).
#   manylinux2014 (glibc 2.17) x86_64 and aarch64, through zig;
#   macOS universal2 (x86_64 10.12, arm64 11.0), through cargo-zigbuild's zig;
#   Windows x86_64, through MinGW (pyo3 makes python3.dll's import library; naming Python 3.9
#   keeps maturin from adding a free-threaded build, which abi3 cannot serve).
# The FMUs come from the packager: built here first unless target/fmu already has them.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/.venv/bin:$PATH"

# Every platform's binary in the FMUs a wheel carries: a host-only packaging is redone.
every_platform() {
  python3 -c 'import json, sys; t = json.load(open("target/fmu/platforms.json"))
sys.exit(len(t["packaged"]) != len(t["platforms"]))' 2>/dev/null
}
if [[ ! -f target/fmu/StictionValve.fmu || ! -f target/fmu/fmi3/StictionValve.fmu ]] \
    || ! every_platform; then
  cargo run --release -p packaging
fi
fmus=stictionvalve-py/python/stictionvalve/fmus
rm -rf "$fmus"
mkdir -p "$fmus/fmi2" "$fmus/fmi3"
cp target/fmu/StictionValve.fmu "$fmus/fmi2/"
cp target/fmu/fmi3/StictionValve.fmu "$fmus/fmi3/"

out=target/wheels
rm -rf "$out"
build() {
  local started=$SECONDS
  echo "wheels: building $1"
  maturin build --quiet --release --manifest-path stictionvalve-py/Cargo.toml \
    --out "$out" "${@:2}"
  echo "wheels: $1 took $((SECONDS - started)) s"
}
build "manylinux2014 x86_64" --target x86_64-unknown-linux-gnu --zig --compatibility manylinux2014
build "manylinux2014 aarch64" --target aarch64-unknown-linux-gnu --zig --compatibility manylinux2014
# Linked by cargo-zigbuild's zig with the deployment target in the zig target (maturin's zig
# would write macOS 13.0 as the minimum): packaging/link/zig-cc-macos.sh.
macos_linker="$PWD/packaging/link/zig-cc-macos.sh"
CARGO_ZIGBUILD_ZIG_COMMAND="$PWD/.venv/bin/python3" CARGO_ZIGBUILD_ZIG_COMMAND_ARGS="-m ziglang" \
  CARGO_TARGET_X86_64_APPLE_DARWIN_LINKER="$macos_linker" \
  CARGO_TARGET_AARCH64_APPLE_DARWIN_LINKER="$macos_linker" MACOSX_DEPLOYMENT_TARGET=10.12 \
  build "macOS universal2" --target universal2-apple-darwin
CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
  build "Windows x86_64" --target x86_64-pc-windows-gnu --interpreter python3.9
ls -l "$out"
