"""Run by the fresh venv's Python, outside the repository, on the installed x86_64 wheel: the
three lines a new user tries (simulate, detect, the FMU through fmpy), their results printed
as JSON for tests/python/test_wheels.py to check against the plain-Python reference."""

import json
import sys

import fmpy
import numpy as np

import stictionvalve

FS, FD, STEP = 4.0, 3.0, 0.01
t = np.arange(0, 201) * STEP
op = 50 + 8 * np.sin(2 * np.pi * t / 1.0)

mv, stuck = stictionvalve.simulate(op, fs=FS, fd=FD, model="revised", ts=STEP)

signal = np.array(list(zip(t, op)), dtype=[("time", float), ("OP", float)])
fmu_mv = {}
for version in (2, 3):
    result = fmpy.simulate_fmu(stictionvalve.fmu_path(fmi_version=version), start_time=0.0,
                               stop_time=float(t[-1]), output_interval=STEP, input=signal,
                               start_values={"fs": FS, "fd": FD}, output=["MV"])
    fmu_mv[version] = result["MV"].tolist()

# A record a historian could give: OP and PV of a loop whose valve sticks (PV lags MV).
rng = np.random.default_rng(3)
n = 751
record_op = 50 + np.cumsum(rng.normal(0, 0.3, n))
record_mv, _ = stictionvalve.simulate(record_op, fs=3.0, fd=2.0, ts=10.0)
record_pv = np.convolve(record_mv, np.ones(5) / 5, mode="same") + rng.normal(0, 0.05, n)
found = stictionvalve.detect(record_op, record_pv, ts=10.0)

json.dump({"op": op.tolist(), "mv": mv.tolist(), "stuck": stuck.tolist(),
           "fmu_mv": fmu_mv, "detect": found.as_dict(),
           "module": stictionvalve.__file__}, sys.stdout)
