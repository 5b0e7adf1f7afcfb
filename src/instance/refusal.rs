//! Why the core refused a call, as a small `Copy` value: the hot entry points only build one
//! (a few register moves) and the message is written out of line, in `Display`, when the FMI
//! layer logs it. Each message names the variable or argument and the reason; the FMI layer
//! adds the function's name. Nothing was changed by a refused call.

use std::fmt;

use crate::instance::modes::{Interface, Mode};
use crate::instance::sampling::MAX_VARYING_SAMPLES_PER_STEP;
use crate::interface::variables::{VarType, Variable, vr};
use crate::model::{FrictionError, ModelKind};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Refusal {
    /// A function of the other interface (ME on a CS instance or the reverse).
    OtherInterface {
        call: Interface,
        instance: Interface,
    },
    /// Named in the words of the called function's FMI version.
    OutOfSequence {
        state: &'static str,
    },
    StartTime {
        start: f64,
    },
    StopTime {
        stop: f64,
        start: f64,
    },
    Friction(FrictionError),
    UnknownModel {
        code: i32,
    },
    RestingOpNotFinite {
        op: f64,
    },
    ModelExchangeWithoutTs {
        ts: f64,
    },
    UnknownReference {
        vr: u32,
        var_type: VarType,
    },
    OutputSet {
        var: &'static Variable,
    },
    FixedAfterInitialisation {
        var: &'static Variable,
        state: Mode,
    },
    OutOfRange {
        var: &'static Variable,
        value: f64,
    },
    Unsettable {
        var: &'static Variable,
    },
    Lengths {
        vrs: usize,
        values: usize,
    },
    DerivativeNotOfOp {
        vr: u32,
    },
    DerivativeOrder {
        order: i32,
    },
    DerivativeNotFinite {
        value: f64,
    },
    StepSize {
        h: f64,
    },
    OffTime {
        t: f64,
        time: f64,
    },
    StepEndNotFinite {
        t: f64,
        h: f64,
    },
    PastStopTime {
        end: f64,
        stop: f64,
    },
    OpNotFinite {
        op: f64,
        t: f64,
    },
    StepTooFarForInstants {
        t: f64,
        end: f64,
        ts: f64,
    },
    TimeTooFarForInstants {
        t: f64,
        ts: f64,
    },
    ExtrapolationNotFinite {
        op: f64,
        slope: f64,
        h: f64,
    },
    TooManyVaryingSamples {
        h: f64,
        samples: i64,
        ts: f64,
    },
    NotInitialised,
    StateOfOtherInterface {
        saved: Interface,
        instance: Interface,
    },
    TimeBeforeLastEvent {
        time: f64,
        last: f64,
    },
    ContinuousStates {
        n: usize,
    },
    /// FMI 3.0: time is set by the calls that advance it, never by a setter.
    IndependentSet,
    /// FMI 3.0: a type of which the valve has no variables.
    NoVariablesOfType {
        vr: u32,
        type_name: &'static str,
    },
    /// An FMI 3.0 array call whose nValues does not match its value references (all the
    /// valve's variables are scalars).
    ValueCount {
        vrs: usize,
        values: usize,
    },
    /// A pointer argument the call needs is NULL.
    NullArgument {
        what: &'static str,
    },
}

pub type CallResult<T> = Result<T, Refusal>;

impl fmt::Display for Refusal {
    #[cold]
    #[inline(never)]
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::OtherInterface { call, instance } => write!(
                f,
                "a {call} function, but this instance was instantiated for {instance}"
            ),
            Self::OutOfSequence { state } => {
                write!(f, "not allowed in state {state} (illegal call sequence)")
            }
            Self::StartTime { start } => write!(f, "startTime = {start} is not finite"),
            Self::StopTime { stop, start } => write!(
                f,
                "stopTime = {stop} must be finite and >= startTime = {start}"
            ),
            Self::Friction(e) => write!(f, "invalid fs/fd: {e}"),
            Self::UnknownModel { code } => {
                write!(f, "model = {code} is not a model: {}", ModelKind::listing())
            }
            Self::RestingOpNotFinite { op } => {
                write!(f, "OP = {op} is not finite; the valve cannot rest there")
            }
            Self::ModelExchangeWithoutTs { ts } => write!(
                f,
                "Ts = {ts} has no meaning in Model Exchange (there are no communication steps \
                 to sample at): set Ts > 0, the valve's sample period"
            ),
            Self::UnknownReference { vr, var_type } => {
                write!(f, "unknown value reference {vr} for type {var_type:?}")
            }
            Self::OutputSet { var } => write!(f, "{} is an output and cannot be set", var.name),
            Self::FixedAfterInitialisation { var, state } => write!(
                f,
                "{} is a fixed parameter and cannot be set after initialisation (state {state})",
                var.name
            ),
            Self::OutOfRange { var, value } => out_of_range(f, var, value),
            Self::Unsettable { var } => write!(f, "{} cannot be set", var.name),
            Self::Lengths { vrs, values } => {
                write!(f, "{vrs} value references but {values} values")
            }
            Self::DerivativeNotOfOp { vr } => {
                write!(f, "value reference {vr} is not OP (1), the only input")
            }
            Self::DerivativeOrder { order } => write!(
                f,
                "derivative order {order} of OP is not supported (only 1)"
            ),
            Self::DerivativeNotFinite { value } => {
                write!(f, "dOP/dt = {value} is not a finite number")
            }
            Self::StepSize { h } => {
                write!(f, "communicationStepSize = {h} must be a finite number > 0")
            }
            Self::OffTime { t, time } => write!(
                f,
                "currentCommunicationPoint = {t} does not match the FMU's time {time}"
            ),
            Self::StepEndNotFinite { t, h } => {
                write!(f, "the step's end t + h = {t} + {h} is not a finite time")
            }
            Self::PastStopTime { end, stop } => write!(
                f,
                "the step to {end} passes the stop time {stop} of the experiment"
            ),
            Self::OpNotFinite { op, t } => write!(
                f,
                "OP = {op} at t = {t} is not finite; the valve state is unchanged"
            ),
            Self::StepTooFarForInstants { t, end, ts } => write!(
                f,
                "the step ({t}, {end}] lies too many sample periods Ts = {ts} from 0 for exact \
                 sample instants"
            ),
            Self::TimeTooFarForInstants { t, ts } => write!(
                f,
                "t = {t} lies too many sample periods Ts = {ts} from 0 for exact sample instants"
            ),
            Self::ExtrapolationNotFinite { op, slope, h } => write!(
                f,
                "OP = {op} extrapolated with dOP/dt = {slope} over h = {h} is not finite"
            ),
            Self::TooManyVaryingSamples { h, samples, ts } => write!(
                f,
                "h = {h} holds {samples} samples of Ts = {ts} with OP varying, more than \
                 {MAX_VARYING_SAMPLES_PER_STEP}; split the step"
            ),
            Self::NotInitialised => f.write_str("the valve was not initialised"),
            Self::StateOfOtherInterface { saved, instance } => write!(
                f,
                "the state was saved by a {saved} instance; this one is {instance}"
            ),
            Self::TimeBeforeLastEvent { time, last } => write!(
                f,
                "time = {time} must be finite and not before the last event at {last}"
            ),
            Self::ContinuousStates { n } => write!(
                f,
                "{n} elements asked for, but StictionValve has no continuous states and no \
                 event indicators"
            ),
            Self::IndependentSet => f.write_str(
                "time (value reference 0) is the independent variable: \
                 fmi3EnterInitializationMode, fmi3DoStep and fmi3SetTime set it",
            ),
            Self::NoVariablesOfType { vr, type_name } => write!(
                f,
                "unknown value reference {vr}: StictionValve has no {type_name} variables"
            ),
            Self::ValueCount { vrs, values } => write!(
                f,
                "nValues = {values}, but {vrs} value references of scalar variables need {vrs}"
            ),
            Self::NullArgument { what } => write!(f, "{what} is a NULL pointer"),
        }
    }
}

/// A parameter outside its table range: the bounds it must keep, and for the model code the
/// list of models.
fn out_of_range(f: &mut fmt::Formatter<'_>, var: &Variable, value: f64) -> fmt::Result {
    write!(
        f,
        "{} = {value} is invalid: it must be a finite number",
        var.name
    )?;
    if let Some(min) = var.min {
        write!(f, " >= {min}")?;
    }
    if let Some(max) = var.max {
        write!(f, " and <= {max}")?;
    }
    if var.vr == vr::MODEL {
        write!(f, " ({})", ModelKind::listing())?;
    }
    Ok(())
}
