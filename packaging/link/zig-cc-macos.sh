#!/bin/sh
# The linker of the wheels' macOS slices (scripts/wheels.sh): cargo-zigbuild's zig cc with the
# deployment target in the zig target, as the FMU's slices are linked. maturin's own zig
# wrapper passes a target without a version, and zig then writes its default minimum (13.0)
# whatever MACOSX_DEPLOYMENT_TARGET says. The slice is told by the output path's triple.
set -eu
case "$*" in
  *aarch64-apple-darwin*) target=aarch64-macos.11.0-none ;;
  *) target=x86_64-macos.10.12-none ;;
esac
exec cargo-zigbuild zig cc -- -g -fno-sanitize=all -target "$target" "$@"
