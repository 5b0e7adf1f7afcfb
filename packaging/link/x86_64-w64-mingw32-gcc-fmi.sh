#!/bin/sh
# The linker of x86_64-pc-windows-gnu for the FMU: MinGW's gcc, with rustc's export list (a .def
# file, which names every `#[no_mangle]` item of every dependency) cut down to the FMI
# functions. A second .def file can only add exports, and the FMU must export nothing else.
set -eu
out_dir=$(mktemp -d)
trap 'rm -rf "$out_dir"' EXIT
n=0
for arg in "$@"; do
  case "$arg" in
    -Wl,*.def)
      n=$((n + 1))
      filtered="$out_dir/exports$n.def"
      # Keep the header lines (LIBRARY, EXPORTS) and the names (quoted or not) fmi2*, fmi3*.
      grep -E '^[[:space:]]*(LIBRARY|EXPORTS|"?fmi[23][A-Z])' "${arg#-Wl,}" > "$filtered"
      set -- "$@" "-Wl,$filtered"
      ;;
    *) set -- "$@" "$arg" ;;
  esac
  shift
done
x86_64-w64-mingw32-gcc "$@"
