//! Get and set calls of one value, the call masters make every step, on a body of their own:
//! the same checks and the same slave accessor as any other count, but with the several-values
//! path out of line, called with the C arguments as they came, so that the one-value call keeps
//! to a small frame with no saved registers (measured with callgrind: fmi2SetReal 72 -> 55
//! instructions, fmi2GetReal 44 -> 37; with its arguments in registers 55 -> 52 and 37 -> 34).

use fmi_sys::fmi2::{fmi2Component, fmi2Status};

use super::component::{Component, HotBody, hot_path_else};
use crate::refusal::{Refusal, ValveResult};
use crate::slave::Slave;
use crate::state_machine::Call;

/// A getter of one value: `vr` and `value` point to one element each (checked for NULL);
/// `values` is the count the master gave for `value` (FMI 3.0 passes it; FMI 2.0's is 1).
/// `usual` reads the outputs masters read every step, or `None` for any other reference,
/// which `get` then reads out of line.
#[derive(Clone, Copy)]
pub struct GetOne<T: Copy, F: Copy, U: Copy> {
    pub vr: *const u32,
    pub value: *mut T,
    pub values: usize,
    pub null: &'static str,
    pub get: F,
    pub usual: U,
}

impl<T, F, U> HotBody for GetOne<T, F, U>
where
    T: Copy,
    F: Copy + Fn(&Slave, &[u32], &mut [T]) -> ValveResult<()>,
    U: Copy + Fn(&Slave, u32) -> Option<T>,
{
    /// The usual output with one compare of its reference: the full read's match is a jump
    /// table, which the compiler folds any compare put before it into (measured: 33 -> 27
    /// instructions for fmi2GetReal of MV).
    #[inline(always)]
    fn run_usual(self, slave: &mut Slave) -> bool {
        if self.values != 1 || self.vr.is_null() || self.value.is_null() {
            return false;
        }
        // SAFETY: non-null, and the master passes arrays of one element.
        let vr = unsafe { *self.vr };
        let Some(value) = (self.usual)(slave, vr) else {
            return false;
        };
        // SAFETY: non-null and writable, as the master passes it.
        unsafe { *self.value = value };
        true
    }

    #[inline(always)]
    fn run(self, component: &mut Component) -> ValveResult<()> {
        if self.values != 1 {
            return Err(Refusal::ValueCount {
                vrs: 1,
                values: self.values,
            });
        }
        if self.vr.is_null() || self.value.is_null() {
            return Err(Refusal::NullArgument { what: self.null });
        }
        // SAFETY: non-null, and the master passes arrays of one element.
        let (vrs, out) = unsafe {
            (
                std::slice::from_raw_parts(self.vr, 1),
                std::slice::from_raw_parts_mut(self.value, 1),
            )
        };
        (self.get)(&component.slave, vrs, out)
    }
}

/// A setter of one value, as [`GetOne`]; `usual` sets the input masters set every step (or
/// declines, and `set` runs out of line). Its checks are [`GetOne`]'s written out again: a
/// shared helper measured an instruction more on fmi2SetReal (two on fmi3GetFloat64's path).
#[derive(Clone, Copy)]
pub struct SetOne<T: Copy, F: Copy, U: Copy> {
    pub vr: *const u32,
    pub value: *const T,
    pub values: usize,
    pub null: &'static str,
    pub set: F,
    pub usual: U,
}

impl<T, F, U> HotBody for SetOne<T, F, U>
where
    T: Copy,
    F: Copy + Fn(&mut Slave, &[u32], &[T]) -> ValveResult<()>,
    U: Copy + Fn(&mut Slave, u32, T) -> bool,
{
    #[inline(always)]
    fn run_usual(self, slave: &mut Slave) -> bool {
        if self.values != 1 || self.vr.is_null() || self.value.is_null() {
            return false;
        }
        // SAFETY: non-null, and the master passes arrays of one element.
        let (vr, value) = unsafe { (*self.vr, *self.value) };
        (self.usual)(slave, vr, value)
    }

    #[inline(always)]
    fn run(self, component: &mut Component) -> ValveResult<()> {
        if self.values != 1 {
            return Err(Refusal::ValueCount {
                vrs: 1,
                values: self.values,
            });
        }
        if self.vr.is_null() || self.value.is_null() {
            return Err(Refusal::NullArgument { what: self.null });
        }
        // SAFETY: non-null, and the master passes arrays of one element.
        let (vrs, input) = unsafe {
            (
                std::slice::from_raw_parts(self.vr, 1),
                std::slice::from_raw_parts(self.value, 1),
            )
        };
        (self.set)(&mut component.slave, vrs, input)
    }
}

/// `one` when the call has one value reference, else `several`: each way out of line is a C
/// function that takes the C arguments as they came (in registers), so that it is reached by a
/// jump and the one-value path stores nothing for it (`one_in_full` runs `one` in full).
#[inline(always)]
pub fn one_or_several(
    c: fmi2Component,
    call: Call,
    references: usize,
    one: impl HotBody,
    several: impl FnOnce() -> fmi2Status,
    one_in_full: impl FnOnce() -> fmi2Status,
) -> fmi2Status {
    if references != 1 {
        return several();
    }
    hot_path_else(c, call, one, one_in_full)
}

/// A get and a set of one type, from an FMI version's entry-point macro `$entry` (which writes
/// the C signature and runs `Several` for several values): the get with `GetOne` on a `*mut`
/// array and the slave's getter, the set with `SetOne` on a `*const` array and its setter.
macro_rules! get_set_pair {
    ($entry:ident, $get:ident, $set:ident, $c_type:ty, $get_call:expr, $set_call:expr,
     $slave_get:path, $slave_set:path, $usual_get:expr, $usual_set:expr) => {
        $entry!(
            $get,
            *mut $c_type,
            $get_call,
            GetOne,
            get,
            $slave_get,
            $usual_get
        );
        $entry!(
            $set,
            *const $c_type,
            $set_call,
            SetOne,
            set,
            $slave_set,
            $usual_set
        );
    };
}
pub(crate) use get_set_pair;
