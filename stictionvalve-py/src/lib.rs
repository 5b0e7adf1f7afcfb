//! `stictionvalve._native`: the FMU's valve models on numpy arrays. Thin: it converts arrays
//! and errors; the simulation is `valve::batch` (a valve on an OP record) and
//! `valve::closed_loop` (a valve in a PI loop), the models the FMU runs.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// MV and stuck, one element per sample.
type Trace<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<bool>>);

/// OP, PV, MV and stuck, one element per sample.
type LoopTrace<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
);

/// MV and stuck after each sample of `op` (the valve at rest at op[0] first), with the named
/// model; a ValueError that names what is wrong otherwise.
#[pyfunction]
#[pyo3(signature = (op, fs, fd, model = "revised", ts = 0.01))]
fn simulate<'py>(
    py: Python<'py>,
    op: PyReadonlyArray1<'py, f64>,
    fs: f64,
    fd: f64,
    model: &str,
    ts: f64,
) -> PyResult<Trace<'py>> {
    let ops = contiguous(&op);
    let (mv, stuck) = py
        .detach(|| valve::batch::simulate(&ops, fs, fd, model, ts))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((mv.into_pyarray(py), stuck.into_pyarray(py)))
}

/// The array's values in one slice: a strided view is copied once, a contiguous array is read
/// in place.
fn contiguous<'a>(array: &'a PyReadonlyArray1<'_, f64>) -> std::borrow::Cow<'a, [f64]> {
    let view = array.as_array();
    match array.as_slice() {
        Ok(slice) => std::borrow::Cow::Borrowed(slice),
        Err(_) => std::borrow::Cow::Owned(view.to_vec()),
    }
}

/// OP, PV, MV and stuck of a PI loop around the named valve (`valve::closed_loop`:
/// the formulas are there; `lag` is the measurement's lag pole, 0 for none); a ValueError that
/// names what is wrong otherwise.
#[pyfunction]
#[pyo3(signature = (sp, load, noise, *, model, fs, fd, pole, gain, offset, delay, kc, ki, op0, y0,
                    lag=0.0))]
#[allow(clippy::too_many_arguments)] // keyword-only in Python: each is named at the call
fn simulate_loop<'py>(
    py: Python<'py>,
    sp: PyReadonlyArray1<'py, f64>,
    load: PyReadonlyArray1<'py, f64>,
    noise: PyReadonlyArray1<'py, f64>,
    model: &str,
    fs: f64,
    fd: f64,
    pole: f64,
    gain: f64,
    offset: f64,
    delay: usize,
    kc: f64,
    ki: f64,
    op0: f64,
    y0: f64,
    lag: f64,
) -> PyResult<LoopTrace<'py>> {
    use valve::closed_loop::{Controller, Drive, Process, Start, simulate};
    let (sp, load, noise) = (contiguous(&sp), contiguous(&load), contiguous(&noise));
    let drive = Drive {
        sp: &sp,
        load: &load,
        noise: &noise,
    };
    let process = Process {
        pole,
        gain,
        offset,
        delay,
        lag,
    };
    let controller = Controller { kc, ki };
    let start = Start { op: op0, y: y0 };
    let trace = py
        .detach(|| simulate(model, (fs, fd), process, controller, start, drive))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((
        trace.op.into_pyarray(py),
        trace.pv.into_pyarray(py),
        trace.mv.into_pyarray(py),
        trace.stuck.into_pyarray(py),
    ))
}

/// The model names, in the order of the FMU's `model` codes 1, 2, ...
#[pyfunction]
fn model_names() -> Vec<&'static str> {
    valve::model::ModelKind::ALL
        .iter()
        .map(|k| k.name())
        .collect()
}

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(simulate, module)?)?;
    module.add_function(wrap_pyfunction!(model_names, module)?)?;
    module.add_function(wrap_pyfunction!(simulate_loop, module)?)?;
    Ok(())
}
