//! The floor of the C API benchmark: a minimal revised model behind three `extern "C"`
//! functions with the signatures of fmi2SetReal, fmi2DoStep and fmi2GetReal, built as its own
//! shared library and called through function pointers exactly as the FMU is. It checks
//! nothing: whatever the FMU costs beyond it is what the FMU's safety and generality cost.
//! `checked` is the same valve with the checks the FMU keeps, and nothing else.
#![allow(unsafe_code)]

mod checked;

use std::ffi::c_void;

struct MinimalValve {
    fs: f64,
    fd: f64,
    op: f64,
    u_prev: f64,
    x: f64,
    cum_u: f64,
    d_prev: f64,
    slipping: bool,
}

impl MinimalValve {
    fn at_rest(fs: f64, fd: f64, op: f64) -> Self {
        let u = op.clamp(0.0, 100.0);
        Self {
            fs,
            fd,
            op,
            u_prev: u,
            x: u,
            cum_u: 0.0,
            d_prev: 0.0,
            slipping: false,
        }
    }

    fn sample(&mut self) {
        let u = self.op.clamp(0.0, 100.0);
        let du = u - self.u_prev;
        let d = if du > 0.0 {
            1.0
        } else if du < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.cum_u += du;
        if self.slipping && d * self.d_prev > 0.0 {
            self.x = u - d * self.fd;
            self.cum_u = d * self.fd;
        } else if self.cum_u.abs() > self.fs {
            let s = self.cum_u.signum();
            self.x = u - s * self.fd;
            self.cum_u = s * self.fd;
            self.slipping = true;
        } else {
            self.slipping = false;
        }
        self.x = self.x.clamp(0.0, 100.0);
        self.u_prev = u;
        self.d_prev = d;
    }
}

/// A valve at rest at `op`.
#[unsafe(no_mangle)]
pub extern "C" fn floor_new(fs: f64, fd: f64, op: f64) -> *mut c_void {
    Box::into_raw(Box::new(MinimalValve::at_rest(fs, fd, op))) as *mut c_void
}

/// # Safety
/// `c` from [`floor_new`], not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn floor_free(c: *mut c_void) {
    // SAFETY: as promised.
    drop(unsafe { Box::from_raw(c as *mut MinimalValve) });
}

/// # Safety
/// `c` from [`floor_new`]; `value` points to one f64.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn floor_set_real(
    c: *mut c_void,
    _vr: *const u32,
    _nvr: usize,
    value: *const f64,
) -> i32 {
    // SAFETY: as promised.
    unsafe { (*(c as *mut MinimalValve)).op = *value };
    0
}

/// # Safety
/// `c` from [`floor_new`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn floor_do_step(c: *mut c_void, _t: f64, _h: f64, _no_prior: i32) -> i32 {
    // SAFETY: as promised.
    unsafe { (*(c as *mut MinimalValve)).sample() };
    0
}

/// # Safety
/// `c` from [`floor_new`]; `value` points to room for one f64.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn floor_get_real(
    c: *mut c_void,
    _vr: *const u32,
    _nvr: usize,
    value: *mut f64,
) -> i32 {
    // SAFETY: as promised.
    unsafe { *value = (*(c as *mut MinimalValve)).x };
    0
}
