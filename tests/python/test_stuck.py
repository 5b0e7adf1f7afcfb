"""`stuck` and MV of all five models against sequences derived by hand, against the
transcriptions (isa/reference.py) and against the stem-force derivation (isa/stem_force.py),
and the break-away tie of Li 2015 Fig. 5 through the FMU."""

import numpy as np
import pytest
import stictionvalve

from isa import reference, stem_force, suite
from isa.simulate import run

T, F = True, False
# fs = 4, fd = 3 (S = 7, J = 1). OP holds at 50 once, rises to 55 (pent-up 5 > 4: break-away
# to 52), creeps to 56 (MV 53), holds, falls to 48 (pent-up -5: break-away to 51), creeps to 47
# (MV 50), then jumps back to 54: a pent-up command of exactly +4 = fs (a tie: no break-away
# for the models with a kinetic state that stops on a reversal; twoLayer, still slipping,
# needs only |fd| = 3 and slips), and 55 breaks away. He has no kinetic state: at 56 its
# pent-up command is 4 (a tie, it stops) and it creeps no further; at 48 it is -4 (a tie),
# so it needs 47 to move.
HAND_OP = [50, 50, 52, 55, 56, 56, 54, 50, 48, 47, 54, 55]
HAND = {
    # model: (MV, stuck), element n the answer to OP n as the package's simulate gives it.
    "revised": ([50, 50, 50, 52, 53, 53, 53, 53, 51, 50, 50, 52],
                [T, T, T, F, F, T, T, T, F, F, T, F]),
    "twoLayer": ([50, 50, 50, 52, 53, 53, 53, 53, 51, 50, 51, 52],
                 [T, T, T, F, F, T, T, T, F, F, F, F]),
    "he": ([50, 50, 50, 52, 52, 52, 52, 52, 52, 50, 50, 52],
           [T, T, T, F, T, T, T, T, T, F, T, F]),
    "kano": ([50, 50, 50, 52, 53, 53, 53, 53, 51, 50, 50, 52],
             [T, T, T, F, F, T, T, T, F, F, T, F]),
    # Choudhury's published flag I starts false: a held start reads "not stuck" until the
    # command first moves (at rest before any sample the FMU reports stuck, as for every model).
    "choudhury": ([50, 50, 50, 52, 53, 53, 53, 53, 51, 50, 50, 52],
                  [F, F, T, F, F, T, T, T, F, F, T, F]),
}
# The ties, same valve: break-away to 52, creep to 53, hold (stuck at x_ss = 56), then push on
# the way it went: 56.5 (pent-up 3.5), 57 (pent-up exactly fs = 4, or J = 1 beyond the stick
# point: a tie, no move), 57.5 (beyond: slips to 54.5). He stops at 56 (pent-up 4, a tie),
# slips at 56.5 (4.5) and at 57.5 is at its tie again (4).
TIE_OP = [50, 50, 55, 56, 56, 56.5, 57, 57.5]
TIES = {
    "revised": ([50, 50, 52, 53, 53, 53, 53, 54.5], [T, T, F, F, T, T, T, F]),
    "twoLayer": ([50, 50, 52, 53, 53, 53, 53, 54.5], [T, T, F, F, T, T, T, F]),
    "he": ([50, 50, 52, 52, 52, 53.5, 53.5, 53.5], [T, T, F, T, T, F, T, T]),
    "kano": ([50, 50, 52, 53, 53, 53, 53, 54.5], [T, T, F, F, T, T, T, F]),
    "choudhury": ([50, 50, 52, 53, 53, 53, 53, 54.5], [F, F, F, F, T, T, T, F]),
}
CASES = [(name, "reversals", HAND_OP, HAND[name]) for name in HAND] + [
    (name, "ties", TIE_OP, TIES[name]) for name in TIES]
CODE = {name: code for code, name in reference.NAMES.items()}


@pytest.mark.parametrize("name,case,op,expected", CASES,
                         ids=[f"{name}-{case}" for name, case, _, _ in CASES])
def test_hand_derived_mv_and_stuck(name, case, op, expected):
    mv, stuck = stictionvalve.simulate(op, 4.0, 3.0, model=name)
    hand_mv, hand_stuck = expected
    assert mv.tolist() == hand_mv
    assert stuck.tolist() == hand_stuck
    # Both Python derivations start from the rest (element 0) and answer OP 1, 2, ...
    for derivation in (reference.TRACES[CODE[name]], stem_force.MODELS[CODE[name]]):
        ref_mv, ref_stuck = derivation(op, 4.0, 3.0)
        assert ref_mv[1:] == hand_mv[1:] and ref_stuck[1:] == hand_stuck[1:], derivation


def random_command(rng, samples):
    """Holds, creeps and jumps, partly beyond the travel."""
    steps = rng.choice([0.0, 0.2, 1.0, 5.0], samples) * rng.normal(0.0, 1.0, samples)
    return list(np.clip(50.0 + np.cumsum(steps), -20.0, 120.0))


@pytest.mark.parametrize("name", list(HAND))
def test_random_commands_agree_everywhere(name):
    code = CODE[name]
    rng = np.random.default_rng(2500 + code)
    stuck_samples = slipping_samples = 0
    for _ in range(200):
        fs = rng.uniform(0.0, 10.0)
        fd = rng.choice([0.0, fs, rng.uniform(0.0, fs)])
        op = random_command(rng, 80)
        mv, stuck = stictionvalve.simulate(op, fs, fd, model=name)
        ref_mv, ref_stuck = reference.TRACES[code](op, fs, fd)
        phys_mv, phys_stuck = stem_force.MODELS[code](op, fs, fd)
        assert np.max(np.abs(mv[1:] - ref_mv[1:])) < 1e-9
        assert stuck[1:].tolist() == ref_stuck[1:]
        assert np.max(np.abs(np.array(phys_mv) - ref_mv)) < 1e-9
        assert phys_stuck == ref_stuck
        stuck_samples += int(stuck.sum())
        slipping_samples += int((~stuck).sum())
    assert min(stuck_samples, slipping_samples) > 1000, "the commands both stick and slip"


@pytest.mark.parametrize("code", sorted(suite.MODELS))
def test_fig5_break_away_is_strictly_beyond_fs(fmu, code):
    # OP = 20 t on a 0.01 s grid, fs = 30: at t = 1.50 s the pent-up command is exactly
    # 30 = fs (exact in floating point), which does not break away; at 1.51 s it is 30.2 > fs
    # and every model jumps to 30.2 - fd = 15.2. fmpy's row k + 1 answers OP(k h).
    valve = suite.REVERSAL_VALVE
    t, op = suite.reversal()
    result = run(t, op, valve.fs, valve.fd, model=code)
    tie, beyond = 150, 151
    assert op[tie] == 30.0 and op[beyond] == pytest.approx(30.2)
    assert np.all(result["MV"][: tie + 2] == 0.0) and result["stuck"][tie + 1]
    assert result["MV"][beyond + 1] == pytest.approx(15.2) and not result["stuck"][beyond + 1]
