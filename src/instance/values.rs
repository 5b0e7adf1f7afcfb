//! Get and set through the variable table: every reference found in the table, every value
//! checked against it, and a set all or nothing.

use super::Instance;
use crate::instance::modes::Mode;
use crate::instance::refusal::{CallResult, Refusal};
use crate::interface::variables::{self, Causality, VarType, Variability, Variable, vr};
use crate::model::Output;

/// A parameter's value against the table: finite, and within its min and max where it has
/// them. Inputs are not checked here: a NaN OP is refused by the sample that would use it.
fn check_range(var: &'static Variable, value: f64) -> CallResult<()> {
    if var.causality != Causality::Parameter {
        return Ok(());
    }
    let below = var.min.is_some_and(|min| value < min);
    let above = var.max.is_some_and(|max| value > max);
    if value.is_finite() && !below && !above {
        return Ok(());
    }
    Err(Refusal::OutOfRange { var, value })
}

impl Instance {
    /// Finds a variable and checks that it may be set now.
    #[inline]
    fn settable(&self, vr: u32, var_type: VarType) -> CallResult<&'static Variable> {
        let Some(var) = variables::find(vr, var_type) else {
            return Err(Refusal::UnknownReference { vr, var_type });
        };
        match (var.causality, var.variability) {
            (Causality::Output, _) => Err(Refusal::OutputSet { var }),
            (Causality::Parameter, Variability::Fixed)
                if !matches!(
                    self.state.mode,
                    Mode::Instantiated | Mode::InitializationMode
                ) =>
            {
                Err(Refusal::FixedAfterInitialisation {
                    var,
                    state: self.state.mode,
                })
            }
            _ => Ok(var),
        }
    }

    #[inline]
    fn lengths_match(vrs: usize, values: usize) -> CallResult<()> {
        if vrs == values {
            Ok(())
        } else {
            Err(Refusal::Lengths { vrs, values })
        }
    }

    /// Where each settable Real lives: one match serves the check and the assignment, so a
    /// settable variable of the table without storage is refused, never silently ignored.
    #[inline]
    pub(super) fn real_slot(&mut self, vr: u32) -> Option<&mut f64> {
        match vr {
            vr::OP => Some(&mut self.state.op),
            vr::FS => Some(&mut self.state.fs),
            vr::FD => Some(&mut self.state.fd),
            vr::TS => Some(&mut self.state.ts),
            _ => None,
        }
    }

    pub(super) fn integer_slot(&mut self, vr: u32) -> Option<&mut i32> {
        match vr {
            vr::MODEL => Some(&mut self.state.model),
            _ => None,
        }
    }

    /// Sets Reals; all or nothing: every entry is checked before any is stored.
    #[inline]
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> CallResult<()> {
        Self::lengths_match(vrs.len(), values.len())?;
        // One value, the usual call, is checked and stored in one pass.
        if let (&[vr], &[value]) = (vrs, values) {
            *self.real_to_set(vr, value)? = value;
            return Ok(());
        }
        self.set_several_reals(vrs, values)
    }

    #[inline(never)]
    fn set_several_reals(&mut self, vrs: &[u32], values: &[f64]) -> CallResult<()> {
        for (&vr, &value) in vrs.iter().zip(values) {
            self.real_to_set(vr, value)?;
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            *self.real_to_set(vr, value)? = value;
        }
        Ok(())
    }

    /// Where a Real goes, once the variable may be set now and the value fits it.
    #[inline]
    fn real_to_set(&mut self, vr: u32, value: f64) -> CallResult<&mut f64> {
        let var = self.settable(vr, VarType::Real)?;
        check_range(var, value)?;
        self.real_slot(vr).ok_or(Refusal::Unsettable { var })
    }

    /// Input derivatives: the first derivative of OP at the current time, which the
    /// next step uses to extrapolate OP to its sample instants (Ts > 0). All or nothing.
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> CallResult<()> {
        Self::lengths_match(vrs.len(), values.len())?;
        Self::lengths_match(vrs.len(), orders.len())?;
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            if vr != vr::OP {
                return Err(Refusal::DerivativeNotOfOp { vr });
            }
            if order != 1 {
                return Err(Refusal::DerivativeOrder { order });
            }
            if !value.is_finite() {
                return Err(Refusal::DerivativeNotFinite { value });
            }
        }
        if let Some(&value) = values.last() {
            self.state.op_slope = value;
        }
        Ok(())
    }

    pub fn set_integers(&mut self, vrs: &[u32], values: &[i32]) -> CallResult<()> {
        Self::lengths_match(vrs.len(), values.len())?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let var = self.settable(vr, VarType::Integer)?;
            check_range(var, f64::from(value))?;
            if self.integer_slot(vr).is_none() {
                return Err(Refusal::Unsettable { var });
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            if let Some(slot) = self.integer_slot(vr) {
                *slot = value;
            }
        }
        Ok(())
    }

    pub fn set_booleans(&mut self, vrs: &[u32], values: &[bool]) -> CallResult<()> {
        Self::lengths_match(vrs.len(), values.len())?;
        // No Boolean is settable: this names the variable or reports the unknown reference.
        match vrs.first() {
            Some(&vr) => Err(Refusal::Unsettable {
                var: self.settable(vr, VarType::Boolean)?,
            }),
            None => Ok(()),
        }
    }

    /// The outputs now: at rest during initialisation, else the last sample's result.
    #[inline]
    fn output(&self) -> Output {
        match &self.state.running {
            Some(running) => running.output(),
            None => Output {
                mv: self.state.op.clamp(0.0, 100.0),
                stuck: true,
            },
        }
    }

    /// The value of each Real of the table; `None` is an unknown reference (a table entry
    /// missing here is refused, and a test reads every entry).
    #[inline]
    pub(super) fn real(&self, vr: u32) -> Option<f64> {
        match vr {
            vr::OP => Some(self.state.op),
            vr::MV => Some(self.output().mv),
            vr::FS => Some(self.state.fs),
            vr::FD => Some(self.state.fd),
            vr::TS => Some(self.state.ts),
            _ => None,
        }
    }

    pub(super) fn integer(&self, vr: u32) -> Option<i32> {
        match vr {
            vr::MODEL => Some(self.state.model),
            _ => None,
        }
    }

    pub(super) fn boolean(&self, vr: u32) -> Option<bool> {
        match vr {
            vr::STUCK => Some(self.output().stuck),
            _ => None,
        }
    }

    /// Reads `values` through `read`, the one accessor of the type (a unit test checks that it
    /// knows every variable of the table). On an unknown reference the call fails; the values
    /// before it may have been written, which a failed get allows.
    #[inline]
    fn get<T>(
        vrs: &[u32],
        values: &mut [T],
        var_type: VarType,
        read: impl Fn(u32) -> Option<T>,
    ) -> CallResult<()> {
        Self::lengths_match(vrs.len(), values.len())?;
        let read_one = |vr: u32, value: &mut T| match read(vr) {
            Some(v) => {
                *value = v;
                Ok(())
            }
            None => Err(Refusal::UnknownReference { vr, var_type }),
        };
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            read_one(vr, value)?;
        }
        Ok(())
    }

    #[inline]
    pub fn get_reals(&self, vrs: &[u32], values: &mut [f64]) -> CallResult<()> {
        Self::get(vrs, values, VarType::Real, |vr| self.real(vr))
    }

    /// [`Self::get_reals`] where time, the independent variable FMI 3.0 declares, is a Real too.
    #[inline]
    pub fn get_reals_and_time(&self, vrs: &[u32], values: &mut [f64]) -> CallResult<()> {
        Self::get(vrs, values, VarType::Real, |vr| {
            if vr == vr::TIME {
                Some(self.state.time)
            } else {
                self.real(vr)
            }
        })
    }

    pub fn get_integers(&self, vrs: &[u32], values: &mut [i32]) -> CallResult<()> {
        Self::get(vrs, values, VarType::Integer, |vr| self.integer(vr))
    }

    pub fn get_booleans(&self, vrs: &[u32], values: &mut [bool]) -> CallResult<()> {
        Self::get(vrs, values, VarType::Boolean, |vr| self.boolean(vr))
    }
}
