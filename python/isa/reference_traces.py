"""The plain-Python reference's traces for a Rust test (crates/valve/tests/reference_models.rs).

One line a trace: `model fs fd n op... mv... stuck...`, floats as IEEE-754 bits in hex, stuck
as 0/1; element n answers OP n, element 0 is the rest. The 80 ISA traces, then random commands
(holds, creeps and jumps, partly beyond the travel) and commands full of exact ties for each
model, from a fixed seed.
"""

import struct
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from isa import reference, suite  # noqa: E402
from isa.simulate import sampled_inputs  # noqa: E402

RANDOM_PER_MODEL = 300
# Commands on a 0.5 % grid with whole-number fs and fd: pent-up commands equal to fs, J or fd
# exactly (ties, where "> fs" and ">= fs" part) happen all the time.
TIED_PER_MODEL = 100


def bits(x):
    return struct.pack(">d", float(x)).hex()


def traces():
    for model in suite.MODELS:
        for test, valve in [*suite.cases(), ("reversal", suite.REVERSAL_VALVE)]:
            _, op = suite.reversal() if test == "reversal" else suite.TESTS[test]()
            yield model, valve.fs, valve.fd, list(sampled_inputs(op))
    rng = np.random.default_rng(2026)
    for model in suite.MODELS:
        for _ in range(RANDOM_PER_MODEL):
            fs = rng.uniform(0.0, 10.0)
            fd = rng.choice([0.0, fs, -rng.uniform(0.0, fs), rng.uniform(0.0, fs)])
            steps = rng.choice([0.0, 0.2, 1.0, 5.0], 80) * rng.normal(0.0, 1.0, 80)
            yield model, fs, fd, list(np.clip(50.0 + np.cumsum(steps), -20.0, 120.0))
        for _ in range(TIED_PER_MODEL):
            fs = float(rng.integers(0, 7))
            fd = float(rng.integers(-fs, fs + 1))
            steps = 0.5 * rng.integers(-4, 5, 80) * (rng.random(80) < 0.7)
            yield model, fs, fd, list(np.clip(50.0 + np.cumsum(steps), -20.0, 120.0))


def main():
    out = sys.stdout
    for model, fs, fd, ops in traces():
        mv, stuck = reference.TRACES[model](ops, fs, fd)
        out.write(" ".join([str(model), bits(fs), bits(fd), str(len(ops)), *map(bits, ops),
                            *map(bits, mv), *("1" if s else "0" for s in stuck)]) + "\n")


if __name__ == "__main__":
    main()
