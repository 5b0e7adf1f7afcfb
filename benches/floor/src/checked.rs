//! The checked floor: the floor's valve behind the same three signatures with the checks that
//! issue 11 asks the FMU to keep, and nothing else, written as plainly as they can be. It is not
//! an FMU (one model, one instance kind, no log, no messages: a refusal is fmi2Error), only the
//! least a checked sample can cost, so the benchmark can say how much of the FMU's cost beyond
//! the floor is the checks and how much is the rest.
//!
//! Checked on every call: the instance pointer and its magic, the call's allowed state, the
//! value-reference and value pointers, nValues == 1, the reference itself. On a step: h > 0,
//! t equal to the last step's end (else a cold tolerance), a finite end within the stop time,
//! a finite OP; with Ts > 0, the step's instants n Ts in (t, t + h] within a tolerance of the
//! end, one of them the usual case (a step of several instants or none is refused here, where
//! the FMU takes them). Every refusal changes nothing.
#![allow(unsafe_code)]

use std::ffi::c_void;

use crate::MinimalValve;

const MAGIC: u64 = u64::from_le_bytes(*b"STIC\0\0\0\0");
const OP: u32 = 1;
const MV: u32 = 2;
const ERROR: i32 = 3;
/// The states a set, a get and a step are allowed in (as small numbers: a range compare each).
const STEP_COMPLETE: u8 = 3;
const LAST_SETTABLE: u8 = 4;
const FIRST_GETTABLE: u8 = 1;
const LAST_GETTABLE: u8 = 6;

/// The magic first, so that it is read before anything else of a pointer that may not be one.
#[repr(C)]
struct CheckedValve {
    magic: u64,
    state: u8,
    valve: MinimalValve,
    /// Where the last step ended.
    time: f64,
    /// The stop time with its tolerance (f64::MAX: none).
    latest_end: f64,
    ts: f64,
    /// The next sample instant's index and time, n Ts.
    next: u64,
    at_next: f64,
    /// Ts's part of the time tolerance (f64::MAX at Ts = 0).
    cap: f64,
}

/// The FMU's time tolerance: relative to the larger of |x| and 1, at most a part of Ts.
#[inline(always)]
fn tolerance(x: f64, cap: f64) -> f64 {
    // Plain compares, as the FMU has them (min/max would handle NaN, which cannot come here).
    let magnitude = x.abs();
    let own = 1e-9 * if magnitude > 1.0 { magnitude } else { 1.0 };
    if own < cap { own } else { cap }
}

/// Out of line and opaque: were its value known, LLVM would load it on entry to every call.
#[cold]
#[inline(never)]
fn refused() -> i32 {
    std::hint::black_box(ERROR)
}

impl CheckedValve {
    #[inline(always)]
    fn step(&mut self, t: f64, h: f64) -> i32 {
        // Each test is true only for a number that passes, so NaN fails every one.
        let on_time = t == self.time || {
            // A master that passes t = k h, not the sum of its steps, may be a rounding off.
            std::hint::cold_path();
            (t - self.time).abs() <= tolerance(self.time, self.cap)
        };
        let end = t + h;
        // latest_end is finite, so an infinite end fails too.
        let admitted = self.state == STEP_COMPLETE
            && h > 0.0
            && on_time
            && end <= self.latest_end
            && self.valve.op * 0.0 <= 0.0;
        if !admitted {
            return refused();
        }
        if self.ts > 0.0 {
            // end is finite here: plain compares.
            let limit = end + tolerance(end, self.cap);
            if limit < self.at_next || limit >= self.at_next + self.ts {
                return refused();
            }
            self.next += 1;
            self.at_next = self.next as f64 * self.ts;
        }
        self.valve.sample();
        self.time = end;
        0
    }
}

/// A running valve at rest at `op`, sample period `ts` (0: every step samples), no stop time.
#[unsafe(no_mangle)]
pub extern "C" fn checked_floor_new(fs: f64, fd: f64, op: f64, ts: f64) -> *mut c_void {
    Box::into_raw(Box::new(CheckedValve {
        magic: MAGIC,
        state: STEP_COMPLETE,
        valve: MinimalValve::at_rest(fs, fd, op),
        time: 0.0,
        latest_end: f64::MAX,
        ts,
        next: 1,
        at_next: ts,
        cap: if ts > 0.0 { ts * 1e-3 } else { f64::MAX },
    })) as *mut c_void
}

/// The instance behind `c`, if it is one.
///
/// # Safety
/// `c` is NULL or points to readable memory of at least 8 bytes.
#[inline(always)]
unsafe fn instance<'a>(c: *mut c_void) -> Option<&'a mut CheckedValve> {
    // SAFETY: as promised; the magic is checked before anything else is read.
    unsafe {
        if c.is_null() || *(c as *const u64) != MAGIC {
            return None;
        }
        Some(&mut *(c as *mut CheckedValve))
    }
}

/// # Safety
/// `c` NULL or from [`checked_floor_new`]; `vr` and `value` NULL or nvr long.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn checked_floor_set_real(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
) -> i32 {
    // SAFETY: as promised.
    unsafe {
        match instance(c) {
            Some(v)
                if nvr == 1
                    && v.state <= LAST_SETTABLE
                    && !vr.is_null()
                    && !value.is_null()
                    && *vr == OP =>
            {
                v.valve.op = *value;
                0
            }
            _ => refused(),
        }
    }
}

/// # Safety
/// `c` NULL or from [`checked_floor_new`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn checked_floor_do_step(c: *mut c_void, t: f64, h: f64, _: i32) -> i32 {
    // SAFETY: as promised.
    match unsafe { instance(c) } {
        Some(v) => v.step(t, h),
        None => refused(),
    }
}

/// # Safety
/// `c` NULL or from [`checked_floor_new`]; `vr` and `value` NULL or nvr long.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn checked_floor_get_real(
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
) -> i32 {
    // SAFETY: as promised.
    unsafe {
        match instance(c) {
            Some(v)
                if nvr == 1
                    && v.state.wrapping_sub(FIRST_GETTABLE) <= LAST_GETTABLE - FIRST_GETTABLE
                    && !vr.is_null()
                    && !value.is_null()
                    && *vr == MV =>
            {
                *value = v.valve.x;
                0
            }
            _ => refused(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: i32 = 0;

    fn set(c: *mut c_void, vr: u32, nvr: usize, op: f64) -> i32 {
        // SAFETY: vr and op are one value each; nvr is what is tested.
        unsafe { checked_floor_set_real(c, &vr, nvr, &op) }
    }

    fn get(c: *mut c_void, vr: u32) -> (i32, f64) {
        let mut mv = f64::NAN;
        // SAFETY: one reference, room for one value.
        let status = unsafe { checked_floor_get_real(c, &vr, 1, &mut mv) };
        (status, mv)
    }

    fn step(c: *mut c_void, t: f64, h: f64) -> i32 {
        // SAFETY: c is NULL, not an instance, or one.
        unsafe { checked_floor_do_step(c, t, h, 1) }
    }

    /// The checked floor samples as the floor does, so their timings compare like with like.
    #[test]
    fn it_samples_as_the_floor_does() {
        for ts in [0.0, 0.01] {
            let c = checked_floor_new(4.0, 3.0, 50.0, ts);
            let mut floor = MinimalValve::at_rest(4.0, 3.0, 50.0);
            let mut t = 0.0;
            for k in 0..500 {
                let op = 50.0 + 40.0 * (k as f64 / 50.0).sin();
                assert_eq!(set(c, OP, 1, op), OK);
                assert_eq!(step(c, t, 0.01), OK, "step {k} at Ts = {ts}");
                t += 0.01;
                floor.op = op;
                floor.sample();
                assert_eq!(get(c, MV), (OK, floor.x));
            }
        }
    }

    /// Every check refuses, and a refused call changes nothing.
    #[test]
    fn it_refuses_what_the_fmu_refuses() {
        let c = checked_floor_new(4.0, 3.0, 50.0, 0.01);
        let mut not_an_instance = [0u64; 16];
        let stranger = not_an_instance.as_mut_ptr() as *mut c_void;
        assert_eq!(set(std::ptr::null_mut(), OP, 1, 60.0), ERROR);
        assert_eq!(set(stranger, OP, 1, 60.0), ERROR);
        assert_eq!(set(c, MV, 1, 60.0), ERROR);
        assert_eq!(set(c, OP, 2, 60.0), ERROR);
        // SAFETY: NULL arrays, which it must refuse.
        unsafe {
            assert_eq!(checked_floor_set_real(c, std::ptr::null(), 1, &60.0), ERROR);
            assert_eq!(
                checked_floor_get_real(c, &MV, 1, std::ptr::null_mut()),
                ERROR
            );
        }
        assert_eq!(get(stranger, MV).0, ERROR);
        assert_eq!(get(c, OP).0, ERROR);
        for (t, h) in [
            (0.0, 0.0),
            (0.0, -0.01),
            (0.0, f64::NAN),
            (0.5, 0.01),
            (f64::NAN, 0.01),
        ] {
            assert_eq!(step(c, t, h), ERROR, "t = {t}, h = {h}");
        }
        assert_eq!(step(c, 0.0, f64::INFINITY), ERROR);
        // Several instants, or none, in one step: not the usual one.
        assert_eq!(step(c, 0.0, 0.02), ERROR);
        assert_eq!(step(c, 0.0, 0.005), ERROR);
        assert_eq!(step(stranger, 0.0, 0.01), ERROR);
        assert_eq!(set(c, OP, 1, f64::NAN), OK);
        assert_eq!(step(c, 0.0, 0.01), ERROR);
        // Nothing moved: the valve is at rest at 50 % and at t = 0, a rounding error accepted.
        assert_eq!(get(c, MV), (OK, 50.0));
        assert_eq!(set(c, OP, 1, 60.0), OK);
        assert_eq!(step(c, 1e-12, 0.01), OK);
        assert_eq!(get(c, MV), (OK, 57.0));
    }
}
