"""All five models on the 15 ISA cases and the Fig. 5 reversal (80 traces), through fmpy,
each against its own plain-Python transcription of SPEC section 2 and against the stem-force
derivation (isa/stem_force.py), MV and stuck."""

import numpy as np
import pytest

from isa import reference, stem_force, suite
from isa.simulate import run, sampled_inputs

TOL = 1e-9

TRACES = [
    (model, test, valve) for model in suite.MODELS for test, valve in suite.cases()
] + [(model, "reversal", suite.REVERSAL_VALVE) for model in suite.MODELS]


def signal(test):
    return suite.reversal() if test == "reversal" else suite.TESTS[test]()


@pytest.mark.parametrize(
    "model,test,valve",
    TRACES,
    ids=[f"{suite.MODELS[m]}-{t}-{v.name}" for m, t, v in TRACES],
)
def test_model_matches_its_reference(fmu, model, test, valve):
    t, op = signal(test)
    result = run(t, op, valve.fs, valve.fd, model=model)
    inputs = sampled_inputs(op)
    for derivation in (reference.TRACES[model], stem_force.MODELS[model]):
        mv, stuck = derivation(inputs, valve.fs, valve.fd)
        worst = np.max(np.abs(result["MV"] - np.array(mv)))
        assert worst < TOL, f"{derivation.__module__}: max |MV - expected| = {worst}"
        wrong = np.nonzero(result["stuck"] != np.array(stuck))[0]
        assert len(wrong) == 0, f"{derivation.__module__}: stuck differs at rows {wrong[:5]}"


def test_fig5_reversal_separates_revised_from_two_layer(fmu):
    valve = suite.REVERSAL_VALVE
    t, op = suite.reversal()
    after = t > 2.0 + 1.5 * suite.STEP
    revised = run(t, op, valve.fs, valve.fd, model=1)["MV"]
    two_layer = run(t, op, valve.fs, valve.fd, model=2)["MV"]
    # Both sit 15 below OP = 40 at the top; after the drop the revised model holds at 25,
    # the two-layer model slips back to 0 + 15.
    assert np.allclose(revised[after], 25.0)
    assert np.allclose(two_layer[after], 15.0)


def test_he_has_no_input_saturation(fmu):
    # responseTime, rough valve: He's residual grows with the unclamped OP 138.8 > 50 + fs.
    valve = suite.VALVE_BY_NAME["rough"]
    t, op = suite.response_time()
    mv = run(t, op, valve.fs, valve.fd, model=3)["MV"]
    assert mv.max() == pytest.approx(138.8 - valve.fd)
