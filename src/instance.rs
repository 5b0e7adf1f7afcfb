//! The valve instance in safe Rust, for either interface and any FMI version: parameters, the
//! call sequence, the samples of a Co-Simulation step or of a Model Exchange time event. Its
//! refusals name the variable and the reason; the FMI layer adds the function's name and only
//! translates pointers to and from it.

use crate::instance::modes::{Interface, Mode};
use crate::instance::sampling::SampleCache;
use crate::interface::variables::{
    self, Causality, DEFAULT_FD, DEFAULT_FS, DEFAULT_MODEL, DEFAULT_OP, DEFAULT_TS, VarType,
    Variability, Variable, vr,
};
use crate::model::{Friction, ModelKind, Output, Valve};

mod model_exchange;
pub mod modes;
pub mod refusal;
pub mod sampling;
pub mod saved_state;
mod stop_time;

pub(crate) use stop_time::StopTime;

pub use model_exchange::EventInfo;

use crate::instance::refusal::{CallResult, Refusal};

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

/// The valve once initialised: validated friction, the chosen model's state, and that state's
/// output (kept beside it, so that reading MV or stuck asks nothing of the model).
#[derive(Clone, Debug, PartialEq)]
pub struct InitialisedValve {
    pub friction: Friction,
    valve: Valve,
    output: Output,
}

impl InitialisedValve {
    pub fn new(friction: Friction, valve: Valve) -> Self {
        let output = valve.output();
        Self {
            friction,
            valve,
            output,
        }
    }

    pub fn valve(&self) -> &Valve {
        &self.valve
    }

    pub fn output(&self) -> Output {
        self.output
    }

    /// One sample of OP = `u` at `time`; a break-away or sticking is reported to `on_event`.
    #[inline]
    fn sample_at(&mut self, time: f64, u: f64, on_event: &mut impl FnMut(StepEvent)) {
        let before = self.output;
        self.output = self.valve.sample(&self.friction, u);
        if before.stuck != self.output.stuck {
            on_event(StepEvent::Changed {
                time,
                before,
                after: self.output,
            });
        }
    }
}

/// What happened inside a step, for event logging.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepEvent {
    /// The valve broke away or stuck at the sample for `time`.
    Changed {
        time: f64,
        before: Output,
        after: Output,
    },
    /// OP was held and the sample at `time` left the valve as it was, so the `skipped` samples
    /// after it in this step would too: they were not computed.
    FixedPoint { time: f64, skipped: i64 },
}

/// The sample instants n·Ts of one step or event, and the OP to sample at each: `op` at time
/// `t`, extrapolated with `slope` (Ts = 0: one sample of `op`).
struct Instants {
    samples: std::ops::Range<i64>,
    ts: f64,
    t: f64,
    op: f64,
    slope: f64,
}

impl Instants {
    /// The time of sample `n` and the OP it samples (Ts = 0: the one sample, at t).
    #[inline]
    fn at(&self, n: i64) -> (f64, f64) {
        if self.ts == 0.0 {
            return (self.t, self.op);
        }
        let time = n as f64 * self.ts;
        if self.slope == 0.0 {
            // Held: the OP itself (as the usual step takes it), not OP + 0.
            return (time, self.op);
        }
        (time, self.op + self.slope * (time - self.t))
    }

    #[inline]
    fn sample(self, running: &mut InitialisedValve, on_event: &mut impl FnMut(StepEvent)) {
        // Once per step at its start (Ts = 0), or the one instant a step of Ts holds: no
        // fixed point to look for.
        let single = if self.ts == 0.0 {
            Some(self.at(0))
        } else if self.samples.end - self.samples.start == 1 {
            Some(self.at(self.samples.start))
        } else {
            None
        };
        if let Some((time, u)) = single {
            running.sample_at(time, u, on_event);
            return;
        }
        let end = self.samples.end;
        for n in self.samples.clone() {
            let (time, u) = self.at(n);
            // Only worth knowing when samples are left in this step to skip.
            let held = self.slope == 0.0 && n + 1 < end;
            let previous = held.then(|| running.valve.clone());
            running.sample_at(time, u, on_event);
            // The same input into the same state gives the same state: nothing more to do.
            if previous.as_ref() == Some(&running.valve) {
                on_event(StepEvent::FixedPoint {
                    time,
                    skipped: end - n - 1,
                });
                break;
            }
        }
    }
}

/// Most samples one step may compute while OP varies (about a second of work); a held OP
/// reaches a fixed point and costs nothing however long the step.
pub const MAX_VARYING_SAMPLES_PER_STEP: i64 = 100_000_000;

/// Everything an FMU state holds; `Instance` is exactly this plus nothing, so a snapshot is a clone.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    pub(crate) state: Mode,
    pub(crate) fs: f64,
    pub(crate) fd: f64,
    pub(crate) model: i32,
    pub(crate) op: f64,
    /// dOP/dt as the master gave it (input derivatives), for the next step only.
    pub(crate) op_slope: f64,
    pub(crate) ts: f64,
    pub(crate) time: f64,
    pub(crate) stop_time: StopTime,
    pub(crate) running: Option<InitialisedValve>,
    pub(crate) interface: Interface,
    /// Model Exchange: the sample instants up to this time have been taken.
    pub(crate) sampled_until: f64,
    /// Where the next step's samples start (a cache: not saved, not compared).
    pub(crate) samples: SampleCache,
}

impl Default for Instance {
    fn default() -> Self {
        Self::new()
    }
}

/// Relative tolerance for matching the master's communication point to the FMU's time.
const TIME_TOLERANCE: f64 = 1e-9;

fn time_tolerance(t: f64) -> f64 {
    TIME_TOLERANCE * t.abs().max(1.0)
}

impl Instance {
    pub fn new() -> Self {
        Self::for_interface(Interface::CoSimulation)
    }

    pub fn for_interface(interface: Interface) -> Self {
        Self {
            state: Mode::Instantiated,
            fs: DEFAULT_FS,
            fd: DEFAULT_FD,
            model: DEFAULT_MODEL,
            op: DEFAULT_OP,
            op_slope: 0.0,
            ts: DEFAULT_TS,
            time: 0.0,
            stop_time: StopTime::new(None),
            running: None,
            interface,
            sampled_until: 0.0,
            samples: SampleCache::default(),
        }
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    pub fn mode(&self) -> Mode {
        self.state
    }

    /// The sample period Ts in seconds (0: one sample per step).
    pub fn ts(&self) -> f64 {
        self.ts
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn running(&self) -> Option<&InitialisedValve> {
        self.running.as_ref()
    }

    /// Marks the instance as unusable after an internal failure.
    pub fn set_fatal(&mut self) {
        self.state = Mode::Fatal;
    }

    /// After a refused call: everything else is kept as it was, for diagnosis and for a
    /// restored FMU state or a reset to go on from.
    pub fn set_error(&mut self) {
        if self.state != Mode::Fatal {
            self.state = Mode::Error;
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult<()> {
        self.set_experiment(start_time, stop_time)
    }

    fn set_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult<()> {
        if !start_time.is_finite() {
            return Err(Refusal::StartTime { start: start_time });
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(Refusal::StopTime {
                stop,
                start: start_time,
            });
        }
        self.time = start_time;
        self.sampled_until = start_time;
        self.stop_time = StopTime::new(stop_time);
        Ok(())
    }

    /// The experiment and Initialization Mode in one call, as FMI 3.0 has it.
    pub fn enter_initialization_mode_at(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult<()> {
        self.set_experiment(start_time, stop_time)?;
        self.state = Mode::InitializationMode;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult<()> {
        self.state = Mode::InitializationMode;
        Ok(())
    }

    /// Checks every parameter and puts the valve at rest at the initial OP.
    pub fn exit_initialization_mode(&mut self) -> CallResult<()> {
        let friction = Friction::new(self.fs, self.fd).map_err(Refusal::Friction)?;
        let Some(kind) = ModelKind::from_code(self.model) else {
            return Err(Refusal::UnknownModel { code: self.model });
        };
        if !self.op.is_finite() {
            return Err(Refusal::RestingOpNotFinite { op: self.op });
        }
        if self.interface == Interface::ModelExchange && self.ts <= 0.0 {
            return Err(Refusal::ModelExchangeWithoutTs { ts: self.ts });
        }
        self.running = Some(InitialisedValve::new(
            friction,
            Valve::at_rest(kind, self.op),
        ));
        self.sampled_until = self.time;
        self.state = match self.interface {
            Interface::CoSimulation => Mode::StepComplete,
            Interface::ModelExchange => Mode::EventMode,
        };
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.state = Mode::Terminated;
    }

    /// Back to the state right after instantiation, with the default parameters.
    pub fn reset(&mut self) {
        *self = Self::for_interface(self.interface);
    }

    /// Finds a variable and checks that it may be set now.
    #[inline]
    fn settable(&self, vr: u32, var_type: VarType) -> CallResult<&'static Variable> {
        let Some(var) = variables::find(vr, var_type) else {
            return Err(Refusal::UnknownReference { vr, var_type });
        };
        match (var.causality, var.variability) {
            (Causality::Output, _) => Err(Refusal::OutputSet { var }),
            (Causality::Parameter, Variability::Fixed)
                if !matches!(self.state, Mode::Instantiated | Mode::InitializationMode) =>
            {
                Err(Refusal::FixedAfterInitialisation {
                    var,
                    state: self.state,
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
    fn real_slot(&mut self, vr: u32) -> Option<&mut f64> {
        match vr {
            vr::OP => Some(&mut self.op),
            vr::FS => Some(&mut self.fs),
            vr::FD => Some(&mut self.fd),
            vr::TS => Some(&mut self.ts),
            _ => None,
        }
    }

    fn integer_slot(&mut self, vr: u32) -> Option<&mut i32> {
        match vr {
            vr::MODEL => Some(&mut self.model),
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
            self.op_slope = value;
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
        match &self.running {
            Some(running) => running.output(),
            None => Output {
                mv: self.op.clamp(0.0, 100.0),
                stuck: true,
            },
        }
    }

    /// The value of each Real of the table; `None` is an unknown reference (a table entry
    /// missing here is refused, and a test reads every entry).
    #[inline]
    fn real(&self, vr: u32) -> Option<f64> {
        match vr {
            vr::OP => Some(self.op),
            vr::MV => Some(self.output().mv),
            vr::FS => Some(self.fs),
            vr::FD => Some(self.fd),
            vr::TS => Some(self.ts),
            _ => None,
        }
    }

    fn integer(&self, vr: u32) -> Option<i32> {
        match vr {
            vr::MODEL => Some(self.model),
            _ => None,
        }
    }

    fn boolean(&self, vr: u32) -> Option<bool> {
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
                Some(self.time)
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

    /// The step (t, t + h]. With Ts = 0 it samples the OP that was set for `t`; with Ts > 0 it
    /// takes the samples at the multiples of Ts in (t, t + h] (from the FMU's time, which t
    /// matches within the time tolerance), OP held at its value for `t` or
    /// extrapolated with the input derivative. From then on MV and stuck report the last sample.
    /// `on_event` hears of break-aways, sticking and skipped fixed-point samples.
    #[inline]
    pub fn do_step(
        &mut self,
        t: f64,
        h: f64,
        mut on_event: impl FnMut(StepEvent),
    ) -> CallResult<()> {
        self.check_step(t, h)?;
        let samples = if self.ts > 0.0 {
            // From the FMU's own time, which t matches: a step takes the instants the last
            // one left, so none is lost or taken twice when the master's t is a rounding
            // error off.
            match self.samples.samples(self.time, t + h, self.ts) {
                Some(samples) => samples,
                None => {
                    return Err(Refusal::StepTooFarForInstants {
                        t,
                        end: t + h,
                        ts: self.ts,
                    });
                }
            }
        } else {
            0..1
        };
        self.check_extrapolation(h, samples.end - samples.start)?;
        let instants = self.instants(t, samples);
        let Some(running) = self.running.as_mut() else {
            return Err(Refusal::NotInitialised);
        };
        instants.sample(running, &mut on_event);
        self.end_step(t + h);
        Ok(())
    }

    /// The checks of a step before its samples are known (see [`Self::do_step`]).
    #[inline]
    fn check_step(&self, t: f64, h: f64) -> CallResult<()> {
        self.check_step_arguments(t, h)
    }

    /// The checks of a step that depend on its arguments (see [`Self::check_step`]).
    #[inline]
    fn check_step_arguments(&self, t: f64, h: f64) -> CallResult<()> {
        self.check_step_timing(t, h)?;
        self.check_step_end(t, h)?;
        self.check_op(t)
    }

    /// A step of h > 0 from the FMU's time (see [`Self::check_step`]).
    #[inline]
    fn check_step_timing(&self, t: f64, h: f64) -> CallResult<()> {
        // A NaN h or t fails both tests.
        let positive = h > 0.0;
        if !positive {
            return Err(Refusal::StepSize { h });
        }
        let on_time = (t - self.time).abs() <= time_tolerance(self.time);
        if !on_time {
            return Err(Refusal::OffTime { t, time: self.time });
        }
        Ok(())
    }

    /// A finite end no later than the stop time, once [`Self::check_step_timing`] has passed,
    /// by one compare ([`StopTime::admits`]). Without a stop time nothing else bounds the end:
    /// an infinite time would make every later communication point match.
    #[inline]
    fn check_step_end(&self, t: f64, h: f64) -> CallResult<()> {
        let end = t + h;
        if !self.stop_time.admits(end) {
            return Err(match self.stop_time.get() {
                Some(stop) if end < f64::INFINITY => Refusal::PastStopTime { end, stop },
                // t is finite (it matches the FMU's time) and h > 0, so the end is +inf.
                _ if h.is_finite() => Refusal::StepEndNotFinite { t, h },
                _ => Refusal::StepSize { h },
            });
        }
        Ok(())
    }

    /// A finite OP for the step from t (see [`Self::check_step`]).
    #[inline]
    fn check_op(&self, t: f64) -> CallResult<()> {
        if !self.op.is_finite() {
            return Err(Refusal::OpNotFinite { op: self.op, t });
        }
        Ok(())
    }

    /// The checks of an extrapolated OP (an input derivative with Ts > 0) over `samples`
    /// samples of a step of `h`.
    #[inline]
    fn check_extrapolation(&self, h: f64, samples: i64) -> CallResult<()> {
        let (op, slope, ts) = (self.op, self.op_slope, self.ts);
        if slope != 0.0 && ts > 0.0 {
            if !(op + slope * h).is_finite() {
                return Err(Refusal::ExtrapolationNotFinite { op, slope, h });
            }
            if samples > MAX_VARYING_SAMPLES_PER_STEP {
                return Err(Refusal::TooManyVaryingSamples { h, samples, ts });
            }
        }
        Ok(())
    }

    /// The instants `samples` of a step from `t`, with the OP each samples.
    #[inline]
    fn instants(&self, t: f64, samples: std::ops::Range<i64>) -> Instants {
        Instants {
            samples,
            ts: self.ts,
            t,
            op: self.op,
            slope: self.op_slope,
        }
    }

    /// A step's end: the new time, and the input derivative used up. `sampled_until` is left
    /// to Model Exchange: a step's instants are counted by the sample cache.
    #[inline]
    fn end_step(&mut self, end: f64) {
        self.time = end;
        self.op_slope = 0.0;
    }

    /// Copies everything an FMU state must hold.
    pub fn snapshot(&self) -> Instance {
        self.clone()
    }

    /// Puts a snapshot back; the machine state comes with it. A state of the other interface
    /// is refused: its machine states mean nothing here.
    pub fn restore(&mut self, snapshot: &Instance) -> CallResult<()> {
        if snapshot.interface != self.interface {
            return Err(Refusal::StateOfOtherInterface {
                saved: snapshot.interface,
                instance: self.interface,
            });
        }
        *self = snapshot.clone();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variable_of_the_table_is_read_and_every_settable_one_stored() {
        let mut instance = initialised(40.0);
        for var in variables::VARIABLES {
            let readable = match var.var_type {
                VarType::Real => instance.real(var.vr).is_some(),
                VarType::Integer => instance.integer(var.vr).is_some(),
                VarType::Boolean => instance.boolean(var.vr).is_some(),
            };
            assert!(readable, "{} has no getter", var.name);
            if var.causality != Causality::Output {
                let stored = match var.var_type {
                    VarType::Real => instance.real_slot(var.vr).is_some(),
                    VarType::Integer => instance.integer_slot(var.vr).is_some(),
                    VarType::Boolean => false,
                };
                assert!(stored, "{} can be set but has no storage", var.name);
            }
        }
    }

    #[test]
    fn the_real_inputs_take_any_value_whenever_a_set_is_allowed() {
        // A step refuses a non-finite OP; the set itself does not.
        for vr in 0..=variables::VARIABLES.len() as u32 + 2 {
            let input = variables::find(vr, VarType::Real)
                .is_some_and(|var| var.causality == Causality::Input);
            if input {
                let mut instance = initialised(40.0);
                for value in [0.0, -5.0, 1e300, f64::NAN, f64::INFINITY] {
                    assert!(
                        instance.set_reals(&[vr], &[value]).is_ok(),
                        "vr {vr} = {value}"
                    );
                }
            }
        }
    }

    #[test]
    fn parameter_ranges_come_from_the_table() {
        let mut instance = Instance::new();
        let err = instance
            .set_reals(&[vr::TS], &[-0.5])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("Ts = -0.5 is invalid") && err.contains(">= 0"),
            "{err}"
        );
        let err = instance
            .set_integers(&[vr::MODEL], &[6])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(">= 1 and <= 5") && err.contains("5 choudhury"),
            "{err}"
        );
        assert!(instance.set_integers(&[vr::MODEL], &[5]).is_ok());
        assert!(
            instance.set_reals(&[vr::FD], &[f64::NAN]).is_err(),
            "finite parameters"
        );
        assert!(
            instance.set_reals(&[vr::OP], &[f64::NAN]).is_ok(),
            "inputs: refused at the sample"
        );
    }

    fn initialised(op: f64) -> Instance {
        let mut instance = Instance::new();
        instance.setup_experiment(0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.set_reals(&[vr::OP], &[op]).unwrap();
        instance.exit_initialization_mode().unwrap();
        instance
    }

    fn mv(instance: &Instance) -> f64 {
        let mut out = [0.0];
        instance.get_reals(&[vr::MV], &mut out).unwrap();
        out[0]
    }

    #[test]
    fn rests_at_initial_op_and_samples_op_of_t() {
        let mut instance = initialised(120.0);
        assert_eq!(mv(&instance), 100.0);
        instance.set_reals(&[vr::OP], &[50.0]).unwrap();
        instance.do_step(0.0, 0.01, |_| {}).unwrap();
        // 100 -> 50 is a pent-up 50 > fs = 32.22: slips to 50 + fd.
        assert!((mv(&instance) - (50.0 + DEFAULT_FD)).abs() < 1e-12);
        assert!((instance.time() - 0.01).abs() < 1e-15);
    }

    #[test]
    fn bad_calls_are_refused_and_change_nothing() {
        let mut instance = initialised(10.0);
        let before = instance.clone();
        assert!(
            instance.set_reals(&[vr::FS], &[1.0]).is_err(),
            "fixed after init"
        );
        assert!(instance.set_reals(&[vr::MV], &[1.0]).is_err(), "output");
        assert!(instance.set_reals(&[99], &[1.0]).is_err(), "unknown");
        assert!(
            instance.set_reals(&[vr::OP, vr::FS], &[5.0, 1.0]).is_err(),
            "all or nothing"
        );
        assert!(instance.do_step(0.0, 0.0, |_| {}).is_err());
        assert!(instance.do_step(0.0, f64::NAN, |_| {}).is_err());
        assert!(instance.do_step(1.0, 0.01, |_| {}).is_err(), "wrong time");
        assert_eq!(instance, before);
        instance.set_reals(&[vr::OP], &[f64::NAN]).unwrap();
        // NaN != NaN, so compare the printed state.
        let with_nan = format!("{instance:?}");
        let message = instance.do_step(0.0, 0.01, |_| {}).unwrap_err().to_string();
        assert!(message.contains("OP = NaN"), "{message}");
        assert_eq!(format!("{instance:?}"), with_nan);
    }

    #[test]
    fn parameters_are_checked() {
        let mut instance = Instance::new();
        assert!(instance.set_reals(&[vr::FS], &[-1.0]).is_err());
        assert!(instance.set_reals(&[vr::FD], &[f64::INFINITY]).is_err());
        assert!(instance.set_integers(&[vr::MODEL], &[6]).is_err());
        instance.set_reals(&[vr::FS, vr::FD], &[1.0, 2.0]).unwrap();
        instance.enter_initialization_mode().unwrap();
        let message = instance.exit_initialization_mode().unwrap_err().to_string();
        assert!(message.contains("exceeds fs"), "{message}");
        assert_eq!(instance.mode(), Mode::InitializationMode);
        instance.set_reals(&[vr::FD], &[0.5]).unwrap();
        instance.exit_initialization_mode().unwrap();
    }

    #[test]
    fn stop_time_is_enforced() {
        let mut instance = Instance::new();
        instance.setup_experiment(0.0, Some(0.02)).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.exit_initialization_mode().unwrap();
        instance.do_step(0.0, 0.01, |_| {}).unwrap();
        instance.do_step(0.01, 0.01, |_| {}).unwrap();
        assert!(instance.do_step(0.02, 0.01, |_| {}).is_err());
    }
}
