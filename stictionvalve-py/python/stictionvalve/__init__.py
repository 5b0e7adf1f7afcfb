"""StictionValve's sticky-valve models on numpy arrays: the same Rust models the FMU runs.

    mv, stuck = stictionvalve.simulate(op, fs=4.0, fd=3.0, model="revised", ts=0.01)

mv[k] and stuck[k] answer op[k]: the valve rests at op[0], then samples each OP in turn, as
the FMU does with one sample per step (Ts = h). Bad input (NaN in op, fs < 0, |fd| > fs, an
unknown model, an empty array) raises a ValueError that names it.

    fit = stictionvalve.fit_valve(op, mv, model="revised")   # fit.fs, fit.fd, fit.loss

fs and fd from an OP-MV record by least squares on MV (`fit.py`); `compare_models` fits every
model and says which the record cannot tell apart.

    found = stictionvalve.detect(op, pv, ts=10.0)            # found.stiction, .score, .S, .J

whether a plant record's valve sticks, how much, and how sure (`detection`, SPEC section 9).

    path = stictionvalve.fmu_path(fmi_version=2)             # the FMU a wheel carries
"""

import numpy as np

from ._native import model_names
from ._native import simulate as _simulate
from .fmus import fmu_path

MODELS = tuple(model_names())
# The process types fit_loop and detect read a record as.
PROCESSES = ("self-regulating", "integrating")


def checked_process(process, error=ValueError):
    """`process` when it is one of PROCESSES or None, else `error` naming them."""
    if process not in (None, *PROCESSES):
        raise error(f"process = {process!r} must be one of {', '.join(PROCESSES)} or None")
    return process

# The fits and detect need the [fit] extra (scipy): imported when first used, so that
# `simulate` needs numpy alone.
_LAZY = {"ValveFit": "fit", "compare_models": "fit", "fit_valve": "fit", "LoopFit": "loop",
         "fit_loop": "loop", "Detection": "detection", "detect": "detection"}


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module 'stictionvalve' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    globals()[name] = value
    return value


__all__ = ["MODELS", "PROCESSES", "Detection", "LoopFit", "ValveFit", "compare_models", "detect",
           "fit_loop", "fit_valve", "fmu_path", "simulate"]


def simulate(op, fs, fd, model="revised", ts=0.01):
    """(mv, stuck) as numpy arrays (float64, bool) for the OP record `op` (% of travel)."""
    array = np.asarray(op, dtype=np.float64)
    if array.ndim != 1:
        raise ValueError(f"op must be one-dimensional, not of shape {array.shape}")
    return _simulate(array, float(fs), float(fd), str(model), float(ts))
