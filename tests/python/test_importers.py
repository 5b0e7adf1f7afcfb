"""The packaged FMU in four independent importers (fmpy, libcosim, Ecos, the rust-fmi crate):
on the dynamic and baseline ISA tests, with each model chosen through `model`, every importer
gives the same MV, and that MV is the plain-Python reference of SPEC section 2."""

import numpy as np
import pytest

from isa import reference, suite
from isa.importers import IMPORTERS

TOL = 1e-9
CASES = [(test, valve) for test in ("dynamic", "baseline") for valve in suite.VALVES]


@pytest.mark.parametrize("importer", sorted(IMPORTERS))
@pytest.mark.parametrize("model", sorted(suite.MODELS), ids=lambda m: suite.MODELS[m])
def test_importer_gives_the_reference_mv(fmu, importer, model):
    for test, valve in CASES:
        _, op = suite.TESTS[test]()
        # mv[k] answers op[k]; the reference's element 0 is the rest before the first sample.
        expected = np.array(reference.MODELS[model](np.r_[op[:1], op], valve.fs, valve.fd))[1:]
        mv = IMPORTERS[importer](op, valve.fs, valve.fd, model, fmu=fmu)
        assert len(mv) == len(expected), f"{test}/{valve.name}: {len(mv)} samples"
        worst = np.max(np.abs(mv - expected))
        assert worst < TOL, f"{test}/{valve.name}: max |MV - reference| = {worst}"


def test_the_valve_does_something_in_every_importer(fmu):
    # Guards the comparison above against a trivially equal result (e.g. MV stuck at the start).
    _, op = suite.TESTS["dynamic"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    for name, steps in IMPORTERS.items():
        mv = steps(op, valve.fs, valve.fd, 1, fmu=fmu)
        assert mv.max() - mv.min() > 50.0, name
