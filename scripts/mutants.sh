#!/usr/bin/env bash
# Mutation testing, not part of CI (it takes hours on two cores): cargo-mutants changes the
# models, the sampling and the instance one small edit at a time and runs the Rust tests that
# should notice: the unit tests, crates/valve/tests/reference_models.rs (every model against the
# plain-Python reference on the ISA suite and random commands) and tests/sample_period.rs (the
# instance's sampling through its safe API). The C-API tests load the cdylib, which cargo-mutants' test
# runs do not rebuild, so they are not used here: a survivor in the instance may still be seen
# by them or by the Python tests. A mutant that survives is an edit these tests do not see. Reports go to target/mutants/<scope>/mutants.out/ (missed.txt, caught.txt).
#
#   bash scripts/mutants.sh            # all three scopes
#   bash scripts/mutants.sh model      # one of: model, sampling, instance
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python ] || bash scripts/setup.sh --for-tests
command -v cargo-mutants >/dev/null || cargo install --locked cargo-mutants@27.1.0
export STICTION_PYTHON="$PWD/.venv/bin/python"

declare -A FILES=(
  [model]="crates/valve/src/model/*.rs"
  [sampling]="src/instance/sampling.rs"
  [instance]="src/instance.rs src/instance/*.rs"
)
scopes=("$@")
[ ${#scopes[@]} -gt 0 ] || scopes=(model sampling instance)
for scope in "${scopes[@]}"; do
  [ -n "${FILES[$scope]:-}" ] || { echo "mutants.sh: unknown scope $scope" >&2; exit 2; }
  globs=()
  for f in ${FILES[$scope]}; do globs+=(-f "$f"); done
  mkdir -p "target/mutants/$scope"
  echo "== $scope: $(cargo mutants --list --workspace "${globs[@]}" | wc -l) mutants"
  # Exit 2 (mutants missed) and 3 (some timed out) are results: report and go on.
  # The models are the valve crate's (its unit tests and tests/reference_models.rs); the
  # sampling and the instance are the FMU crate's (its unit tests and tests/sample_period.rs).
  if [ "$scope" = model ]; then tests=(--lib --test reference_models); else
    tests=(--lib --test sample_period); fi
  status=0
  cargo mutants --workspace "${globs[@]}" --output "target/mutants/$scope" --jobs "${MUTANT_JOBS:-1}" \
    -- "${tests[@]}" || status=$?
  case $status in 0 | 2 | 3) ;; *) exit "$status" ;; esac
  echo "missed in $scope: $(wc -l < "target/mutants/$scope/mutants.out/missed.txt")"
done
