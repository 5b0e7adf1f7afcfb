"""The two engines a sweep simulates a loop with; both return the same trace.

- `native`: the whole loop in the Rust core (`stiction_valve::closed_loop`), one call a loop.
- `fmu`: the packaged FMU itself through fmpy, one doStep a sample, with the controller and the
  process here in Python: the same formulas in the same order as the Rust loop (its module
  documents them), so the two agree bit for bit when the FMU's valve does.

A trace is a dict of numpy arrays: op, pv, mv (float64) and stuck (bool).
"""

import math
import shutil
import tempfile

import numpy as np

from .. import MODELS
from .._native import simulate_loop
from .distribution import TS

ENGINES = ("native", "fmu")


def native(spec, drive):
    pole, gain, offset = spec.difference_equation()
    kc, ki = spec.controller()
    op, pv, mv, stuck = simulate_loop(
        drive.sp, drive.load, drive.noise, model=spec.model, fs=spec.fs, fd=spec.fd, pole=pole,
        gain=gain, offset=offset, delay=spec.dead_time, kc=kc, ki=ki, op0=spec.op0,
        y0=spec.pv0)
    return {"op": op, "pv": pv, "mv": mv, "stuck": stuck}


class FmuValve:
    """One instance of the FMU (FMI 2.0 Co-Simulation, fmpy), reset for each loop: a worker
    extracts and instantiates it once and reuses it for every loop it runs."""

    def __init__(self, fmu_path):
        from ..extras import require

        require("fmu", "the sweep's FMU engine (--engine fmu)")
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        description = read_model_description(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in description.modelVariables}
        self._directory = tempfile.mkdtemp(prefix="stictionvalve-fmu-")
        extract(str(fmu_path), unzipdir=self._directory)
        self.slave = FMU2Slave(guid=description.guid, unzipDirectory=self._directory,
                               modelIdentifier=description.coSimulation.modelIdentifier,
                               instanceName="sweep-valve")
        self.slave.instantiate()
        self._fresh = True

    def start(self, spec):
        """The valve at rest at OP0 with the loop's model and friction, one sample per Ts."""
        if not self._fresh:
            self.slave.reset()
        self._fresh = False
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        vr = self.vr
        self.slave.setReal([vr["fs"], vr["fd"], vr["Ts"], vr["OP"]],
                           [spec.fs, spec.fd, TS, spec.op0])
        self.slave.setInteger([vr["model"]], [MODELS.index(spec.model) + 1])
        self.slave.exitInitializationMode()

    def run(self, spec, drive):
        from fmpy.fmi2 import fmi2Boolean, fmi2Real, fmi2True, fmi2ValueReference

        self.start(spec)
        # The master's calls with arrays made once (fmpy's setReal and getReal make new ctypes
        # arrays on every call); fmpy still checks every status and raises on an error.
        slave, component = self.slave, self.slave.component
        set_real, do_step = slave.fmi2SetReal, slave.fmi2DoStep
        get_real, get_boolean = slave.fmi2GetReal, slave.fmi2GetBoolean
        vr_op, vr_mv, vr_stuck = ((fmi2ValueReference * 1)(self.vr[name])
                                  for name in ("OP", "MV", "stuck"))
        op_value, mv_value, stuck_value = (fmi2Real * 1)(), (fmi2Real * 1)(), (fmi2Boolean * 1)()
        pole, gain, offset = spec.difference_equation()
        kc, ki = spec.controller()
        sp, load, noise = drive.sp.tolist(), drive.load.tolist(), drive.noise.tolist()
        delay, n = spec.dead_time, len(sp)
        ops, pvs, mvs, stucks, inputs = [], [], [], [], []
        integral, y = spec.op0, spec.pv0
        for k in range(n):
            pv = y + noise[k]
            if not math.isfinite(pv):
                raise ValueError(f"the loop diverged: PV is not finite at sample {k}")
            error = sp[k] - pv
            raw = kc * error + integral
            if 0.0 < raw < 100.0:
                integral += ki * error
            op = min(max(raw, 0.0), 100.0)
            op_value[0] = op
            set_real(component, vr_op, 1, op_value)
            do_step(component, k * TS, TS, fmi2True)
            get_real(component, vr_mv, 1, mv_value)
            get_boolean(component, vr_stuck, 1, stuck_value)
            mv = mv_value[0]
            inputs.append(mv + load[k])
            delayed = inputs[k - delay] if k >= delay else spec.op0
            y = pole * y + gain * delayed + offset
            ops.append(op)
            pvs.append(pv)
            mvs.append(mv)
            stucks.append(stuck_value[0] != 0)
        slave.terminate()
        return {"op": np.array(ops), "pv": np.array(pvs), "mv": np.array(mvs),
                "stuck": np.array(stucks, dtype=bool)}

    def close(self):
        self.slave.freeInstance()
        shutil.rmtree(self._directory, ignore_errors=True)


_fmu_valves = {}


def fmu(spec, drive, fmu_path):
    """The loop through the FMU at `fmu_path`, on this process's instance of it."""
    key = str(fmu_path)
    if key not in _fmu_valves:
        _fmu_valves[key] = FmuValve(fmu_path)
    try:
        return _fmu_valves[key].run(spec, drive)
    except Exception:
        # An instance a loop failed in is not trusted with the next one.
        _fmu_valves.pop(key).close()
        raise


def simulate(engine, spec, drive, fmu_path=None):
    if engine == "native":
        return native(spec, drive)
    if engine == "fmu":
        if fmu_path is None:
            raise ValueError("the fmu engine needs the FMU's path")
        return fmu(spec, drive, fmu_path)
    raise ValueError(f"engine {engine!r} is not an engine: {', '.join(ENGINES)}")
