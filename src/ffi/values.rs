//! Get and set calls of any count, for both FMI versions: the counts and arrays checked, then
//! the instance's accessor, on the one guarded path.

use fmi_sys::fmi2::{fmi2Component, fmi2Status, fmi2Status_fmi2OK};

use crate::ffi::calls::Function;
use crate::ffi::guard::{guarded, slice, slice_mut};
use crate::instance::Instance;
use crate::instance::refusal::{CallResult, Refusal};

/// The C arguments of a get or set: `nvr` references at `vr`, `values` at `value` (FMI 3.0
/// passes the count of values; FMI 2.0's is `nvr`), and how a message names the arrays.
pub struct Arrays<V> {
    pub vr: *const u32,
    pub nvr: usize,
    pub value: V,
    pub values: usize,
    pub null: &'static str,
}

impl<V> Arrays<V> {
    fn counts_agree(&self) -> CallResult<()> {
        if self.values == self.nvr {
            Ok(())
        } else {
            Err(Refusal::ValueCount {
                vrs: self.nvr,
                values: self.values,
            })
        }
    }
}

/// A get: `read` fills the values of the references.
pub fn get<T>(
    c: fmi2Component,
    function: &'static Function,
    arrays: Arrays<*mut T>,
    read: impl FnOnce(&Instance, &[u32], &mut [T]) -> CallResult<()>,
) -> fmi2Status {
    guarded(c, function, |component| {
        arrays.counts_agree()?;
        // SAFETY: the master passes arrays of nvr elements (or NULL, refused here).
        let (Some(vrs), Some(out)) = (unsafe { slice(arrays.vr, arrays.nvr) }, unsafe {
            slice_mut(arrays.value, arrays.nvr)
        }) else {
            return Err(Refusal::NullArgument { what: arrays.null });
        };
        read(&component.instance, vrs, out)?;
        Ok(fmi2Status_fmi2OK)
    })
}

/// A set: `write` takes the values of the references (all or nothing).
pub fn set<T>(
    c: fmi2Component,
    function: &'static Function,
    arrays: Arrays<*const T>,
    write: impl FnOnce(&mut Instance, &[u32], &[T]) -> CallResult<()>,
) -> fmi2Status {
    guarded(c, function, |component| {
        arrays.counts_agree()?;
        // SAFETY: the master passes arrays of nvr elements (or NULL, refused here).
        let (Some(vrs), Some(input)) = (unsafe { slice(arrays.vr, arrays.nvr) }, unsafe {
            slice(arrays.value, arrays.nvr)
        }) else {
            return Err(Refusal::NullArgument { what: arrays.null });
        };
        write(&mut component.instance, vrs, input)?;
        Ok(fmi2Status_fmi2OK)
    })
}
