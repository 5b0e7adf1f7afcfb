"""The Python package `stictionvalve` (SPEC section 8): `simulate` runs the FMU's own Rust
models on numpy arrays. On the 80 ISA traces (5 models x 15 cases + the Fig. 5 reversal) it
gives the packaged FMU's MV and stuck bit for bit, and the plain-Python reference's MV; bad
input raises a ValueError that names it."""

import numpy as np
import pytest
import stictionvalve

from isa import reference, suite
from isa.simulate import run

TOL = 1e-9
TRACES = [(model, test, valve) for model in suite.MODELS for test, valve in suite.cases()] + [
    (model, "reversal", suite.REVERSAL_VALVE) for model in suite.MODELS]
IDS = [f"{suite.MODELS[m]}-{t}-{v.name}" for m, t, v in TRACES]


def signal(test):
    return suite.reversal() if test == "reversal" else suite.TESTS[test]()


def test_the_models_are_the_fmus():
    assert stictionvalve.MODELS == tuple(suite.MODELS[code] for code in sorted(suite.MODELS))


@pytest.mark.parametrize("model,test,valve", TRACES, ids=IDS)
def test_simulate_is_the_fmu_bit_for_bit_and_the_reference(fmu, model, test, valve):
    t, op = signal(test)
    mv, stuck = stictionvalve.simulate(op, valve.fs, valve.fd, model=suite.MODELS[model])
    assert mv.dtype == np.float64 and stuck.dtype == np.bool_ and len(mv) == len(op)
    # fmpy's row k + 1 is the FMU's answer to OP k (Ts = h = 0.01 s, one sample per step).
    result = run(t, op, valve.fs, valve.fd, model=model)
    assert np.array_equal(result["MV"][1:], mv[:-1])
    assert np.array_equal(result["stuck"][1:], stuck[:-1])
    # The reference's element n is the answer to OP n (element 0: the rest at OP 0).
    expected = np.array(reference.MODELS[model](op, valve.fs, valve.fd))
    assert np.max(np.abs(mv[1:] - expected[1:])) < TOL


def test_any_array_like_and_strided_views_work():
    op = np.linspace(40.0, 60.0, 201)
    mv, _ = stictionvalve.simulate(op, 4.0, 3.0)
    assert np.array_equal(stictionvalve.simulate(list(op), 4.0, 3.0)[0], mv)
    strided = np.repeat(op, 2)[::2]
    assert not strided.flags["C_CONTIGUOUS"], "a strided view, not a copy"
    assert np.array_equal(stictionvalve.simulate(strided, 4.0, 3.0)[0], mv)
    assert np.ptp(mv) > 10, "the valve moves"


@pytest.mark.parametrize("op,fs,fd,model,message", [
    ([50.0, float("nan")], 4.0, 3.0, "revised", r"op\[1\] = NaN is not a finite number"),
    ([50.0, float("inf")], 4.0, 3.0, "revised", r"op\[1\] = inf"),
    ([50.0], -1.0, 0.0, "revised", r"fs = -1 is negative"),
    ([50.0], 1.0, 2.0, "revised", r"\|fd\| = 2 exceeds fs = 1"),
    ([50.0], float("nan"), 0.0, "revised", r"must both be finite"),
    ([50.0], 4.0, 3.0, "sticky", r'model "sticky" is not a model: "revised", "twoLayer"'),
    ([], 4.0, 3.0, "revised", r"op is empty"),
    ([[50.0, 51.0]], 4.0, 3.0, "revised", r"one-dimensional"),
])
def test_bad_input_raises_a_value_error_that_names_it(op, fs, fd, model, message):
    with pytest.raises(ValueError, match=message):
        stictionvalve.simulate(op, fs, fd, model=model)


def test_a_bad_sample_period_is_refused():
    with pytest.raises(ValueError, match="ts = 0 must be a finite number > 0"):
        stictionvalve.simulate([50.0, 51.0], 4.0, 3.0, ts=0.0)


def test_the_package_is_built_from_the_valve_crate_alone():
    # No FMI in the Python package: no fmi-sys, so no bindgen and no libclang to build it.
    import subprocess
    from pathlib import Path

    tree = subprocess.run(["cargo", "tree", "-p", "stictionvalve-py", "-e", "normal",
                           "--prefix", "none"], capture_output=True, text=True, check=True,
                          cwd=Path(__file__).resolve().parents[2]).stdout
    crates = {line.split()[0] for line in tree.splitlines() if line.strip()}
    assert "valve" in crates and "stiction_valve" not in crates
    assert not crates & {"fmi-sys", "bindgen", "clang-sys"}, crates


def test_fmu_path_names_the_packaged_fmu_or_says_where_to_get_one():
    with pytest.raises(ValueError, match="fmi_version must be 2 or 3"):
        stictionvalve.fmu_path(fmi_version=4)
    for version in (2, 3):
        # A source install carries no FMUs (a wheel does: test_wheels.py); either way the
        # answer is an existing archive or an error that says how to get one.
        try:
            path = stictionvalve.fmu_path(fmi_version=version)
        except FileNotFoundError as missing:
            assert "scripts/wheels.sh" in str(missing) and "packaging" in str(missing)
        else:
            assert path.endswith(f"fmi{version}/StictionValve.fmu")
