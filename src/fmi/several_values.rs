//! Get and set calls of any number of values: the body both FMI versions run for them (out of
//! line: masters mostly pass one value, which `one_value` serves).

use super::component::{OnSlave, arrays, arrays_mut};
use crate::refusal::{Refusal, ValveResult};
use crate::slave::Slave;

/// A get (`value: *mut T`, `access` the slave's getter) or a set (`*const T`, its setter) of
/// `nvr` values: `values` is the count the master gave for `value` (FMI 3.0 passes it; FMI
/// 2.0's is `nvr`), `null` names the arguments in the message for a NULL array.
#[derive(Clone, Copy)]
pub struct Several<V: Copy, F: Copy> {
    pub vr: *const u32,
    pub nvr: usize,
    pub value: V,
    pub values: usize,
    pub null: &'static str,
    pub access: F,
}

impl<T, F> OnSlave for Several<*mut T, F>
where
    T: Copy,
    F: Copy + Fn(&Slave, &[u32], &mut [T]) -> ValveResult<()>,
{
    #[inline(always)]
    fn on(self, slave: &mut Slave) -> ValveResult<()> {
        as_many_values_as_references(self.nvr, self.values)?;
        // SAFETY: the master passes arrays of nvr elements.
        let Some((vrs, out)) = (unsafe { arrays_mut(self.vr, self.value, self.nvr) }) else {
            return Err(Refusal::NullArgument { what: self.null });
        };
        (self.access)(slave, vrs, out)
    }
}

impl<T, F> OnSlave for Several<*const T, F>
where
    T: Copy,
    F: Copy + Fn(&mut Slave, &[u32], &[T]) -> ValveResult<()>,
{
    #[inline(always)]
    fn on(self, slave: &mut Slave) -> ValveResult<()> {
        as_many_values_as_references(self.nvr, self.values)?;
        // SAFETY: the master passes arrays of nvr elements.
        let Some((vrs, input)) = (unsafe { arrays(self.vr, self.value, self.nvr) }) else {
            return Err(Refusal::NullArgument { what: self.null });
        };
        (self.access)(slave, vrs, input)
    }
}

/// FMI 3.0 passes the count of values beside the count of references: they must agree.
#[inline(always)]
fn as_many_values_as_references(references: usize, values: usize) -> ValveResult<()> {
    if values != references {
        return Err(Refusal::ValueCount {
            vrs: references,
            values,
        });
    }
    Ok(())
}
