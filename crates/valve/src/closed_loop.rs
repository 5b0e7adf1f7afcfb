//! A sticky valve in a closed loop, one sample per period: a PI controller, one of the valve
//! models, and a first-order (or integrating) process with dead time, measured through an
//! optional first-order lag. The engine behind the
//! Python package's labelled datasets (`stictionvalve sweep`); its arithmetic is written out
//! step by step so that a driver of the FMU (the sweep's `--engine fmu`) can repeat it exactly.
//!
//! At sample k, with PV_k = z_k + noise_k measured:
//!   e_k  = SP_k - PV_k,  raw = kc * e_k + I_k,
//!   I_k+1 = I_k + ki * e_k while 0 < raw < 100 (conditional integration: no wind-up),
//!   OP_k = raw limited to 0..100,  MV_k = the valve's sample of OP_k,
//!   u_k  = MV_k + load_k (the load enters at the process input, in % of travel),
//!   y_k+1 = pole * y_k + gain * u_(k-delay) + offset,   u before sample 0 = OP at rest,
//!   z_k+1 = lag * z_k + (1 - lag) * y_k+1,   z_0 = y_0 (lag 0: z = y).
//! A first-order process has pole = exp(-Ts/tau), gain = K (1 - pole), offset 0; an integrating
//! one pole = 1, gain = k' Ts, offset = -k' Ts u_balance. The lag, exp(-Ts/tau_m), is a
//! transmitter's damping or a second capacity: plant loops are seldom first order, and their
//! PV is rounder than a first-order process makes it. The valve rests at the starting OP.

use std::fmt;

use crate::model::{Friction, FrictionError, ModelKind, Valve};

/// The process as a difference equation (see the module's formulas).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Process {
    pub pole: f64,
    pub gain: f64,
    pub offset: f64,
    /// Dead time in samples.
    pub delay: usize,
    /// The measurement's lag pole z (0 <= lag < 1; 0 for none): see the module's formulas.
    pub lag: f64,
}

/// The PI controller: proportional gain and the integral gain per sample (kc Ts / Ti).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    pub kc: f64,
    pub ki: f64,
}

/// Where the loop starts: the OP the valve rests at (also the integral's start) and the
/// process output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    pub op: f64,
    pub y: f64,
}

/// The loop's signals after each sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    pub op: Vec<f64>,
    pub pv: Vec<f64>,
    pub mv: Vec<f64>,
    pub stuck: Vec<bool>,
}

/// Why a loop cannot be simulated: each names what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum LoopError {
    Empty,
    LengthMismatch {
        sp: usize,
        load: usize,
        noise: usize,
    },
    NotFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    Parameter {
        what: &'static str,
        value: f64,
    },
    Friction(FrictionError),
    UnknownModel(String),
    Diverged {
        index: usize,
    },
}

impl fmt::Display for LoopError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => {
                f.write_str("the set-point record is empty: there is nothing to simulate")
            }
            Self::LengthMismatch { sp, load, noise } => write!(
                f,
                "sp, load and noise must have one value per sample: {sp}, {load} and {noise} values"
            ),
            Self::NotFinite { what, index, value } => {
                write!(f, "{what}[{index}] = {value} is not a finite number")
            }
            Self::Parameter { what, value } => write!(f, "{what} = {value} is not usable"),
            Self::Friction(e) => write!(f, "invalid fs/fd: {e}"),
            Self::UnknownModel(name) => write!(f, "model {name:?} is not a model"),
            Self::Diverged { index } => write!(
                f,
                "the loop diverged: PV is not finite at sample {index} (an unstable controller?)"
            ),
        }
    }
}

impl std::error::Error for LoopError {}

/// The per-sample signals the loop is driven with.
#[derive(Clone, Copy, Debug)]
pub struct Drive<'a> {
    pub sp: &'a [f64],
    pub load: &'a [f64],
    pub noise: &'a [f64],
}

impl Drive<'_> {
    fn check(&self) -> Result<usize, LoopError> {
        let n = self.sp.len();
        if n == 0 {
            return Err(LoopError::Empty);
        }
        if self.load.len() != n || self.noise.len() != n {
            return Err(LoopError::LengthMismatch {
                sp: n,
                load: self.load.len(),
                noise: self.noise.len(),
            });
        }
        for (what, values) in [("sp", self.sp), ("load", self.load), ("noise", self.noise)] {
            if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(LoopError::NotFinite { what, index, value });
            }
        }
        Ok(n)
    }
}

fn finite(what: &'static str, value: f64) -> Result<(), LoopError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(LoopError::Parameter { what, value })
    }
}

/// Simulates the loop over `drive` (one sample per element) with the named valve model.
pub fn simulate(
    model: &str,
    friction: (f64, f64),
    process: Process,
    controller: Controller,
    start: Start,
    drive: Drive<'_>,
) -> Result<Trace, LoopError> {
    let kind = ModelKind::from_name(model).ok_or_else(|| LoopError::UnknownModel(model.into()))?;
    let friction = Friction::new(friction.0, friction.1).map_err(LoopError::Friction)?;
    for (what, value) in [
        ("pole", process.pole),
        ("gain", process.gain),
        ("offset", process.offset),
        ("kc", controller.kc),
        ("ki", controller.ki),
        ("y0", start.y),
    ] {
        finite(what, value)?;
    }
    if !(0.0..=100.0).contains(&start.op) {
        return Err(LoopError::Parameter {
            what: "op0",
            value: start.op,
        });
    }
    if !(0.0..1.0).contains(&process.lag) {
        return Err(LoopError::Parameter {
            what: "lag",
            value: process.lag,
        });
    }
    let n = drive.check()?;
    if process.delay >= n {
        return Err(LoopError::Parameter {
            what: "delay",
            value: process.delay as f64,
        });
    }
    run(kind, friction, process, controller, start, drive, n)
}

fn run(
    kind: ModelKind,
    friction: Friction,
    process: Process,
    controller: Controller,
    start: Start,
    drive: Drive<'_>,
    n: usize,
) -> Result<Trace, LoopError> {
    let mut valve = Valve::at_rest(kind, start.op);
    let mut trace = Trace {
        op: Vec::with_capacity(n),
        pv: Vec::with_capacity(n),
        mv: Vec::with_capacity(n),
        stuck: Vec::with_capacity(n),
    };
    // u_k for every k so far: the delayed input is u[k - delay], OP at rest before sample 0.
    let mut inputs = Vec::with_capacity(n);
    let (mut integral, mut y, mut measured) = (start.op, start.y, start.y);
    for k in 0..n {
        let pv = measured + drive.noise[k];
        if !pv.is_finite() {
            return Err(LoopError::Diverged { index: k });
        }
        let error = drive.sp[k] - pv;
        let raw = controller.kc * error + integral;
        if raw > 0.0 && raw < 100.0 {
            integral += controller.ki * error;
        }
        let op = raw.clamp(0.0, 100.0);
        let out = valve.sample(&friction, op);
        inputs.push(out.mv + drive.load[k]);
        let delayed = if k >= process.delay {
            inputs[k - process.delay]
        } else {
            start.op
        };
        y = process.pole * y + process.gain * delayed + process.offset;
        measured = process.lag * measured + (1.0 - process.lag) * y;
        trace.op.push(op);
        trace.pv.push(pv);
        trace.mv.push(out.mv);
        trace.stuck.push(out.stuck);
    }
    Ok(trace)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive<'a>(sp: &'a [f64], zeros: &'a [f64]) -> Drive<'a> {
        Drive {
            sp,
            load: zeros,
            noise: zeros,
        }
    }

    const NO_PROCESS: Process = Process {
        pole: 0.0,
        gain: 1.0,
        offset: 0.0,
        delay: 0,
        lag: 0.0,
    };

    #[test]
    fn an_ideal_valve_on_a_static_process_follows_the_pi_law_by_hand() {
        // y_k+1 = u_k, kc = 0.5, ki = 0.25, SP 10, start OP 0, y 0, no friction.
        let sp = [10.0; 3];
        let zeros = [0.0; 3];
        let trace = simulate(
            "revised",
            (0.0, 0.0),
            NO_PROCESS,
            Controller { kc: 0.5, ki: 0.25 },
            Start { op: 0.0, y: 0.0 },
            drive(&sp, &zeros),
        )
        .unwrap();
        // k=0: e=10, raw=5, I=2.5, OP=5 -> y=5; k=1: e=5, raw=5, I=3.75 -> y=5;
        // k=2: e=5, raw=6.25, I=5.
        assert_eq!(trace.pv, [0.0, 5.0, 5.0]);
        assert_eq!(trace.op, [5.0, 5.0, 6.25]);
        assert_eq!(trace.mv, trace.op);
    }

    #[test]
    fn a_saturated_controller_stops_integrating_and_the_delay_holds_the_rest_op() {
        let sp = [1000.0; 3];
        let zeros = [0.0; 3];
        let process = Process {
            delay: 2,
            ..NO_PROCESS
        };
        let trace = simulate(
            "revised",
            (0.0, 0.0),
            process,
            Controller { kc: 1.0, ki: 1.0 },
            Start { op: 40.0, y: 0.0 },
            drive(&sp, &zeros),
        )
        .unwrap();
        // raw = 1000 + 40 > 100 every sample: OP 100, the integral stays 40; PV sees OP at
        // rest (40) for the first two samples' inputs.
        assert_eq!(trace.op, [100.0; 3]);
        assert_eq!(trace.pv, [0.0, 40.0, 40.0]);
    }

    #[test]
    fn the_measurement_lag_filters_what_the_controller_sees_by_hand() {
        // y_k+1 = u_k, lag 0.5: z_k+1 = (z_k + y_k+1) / 2; kc = 0.5, ki = 0, SP 8, start OP 0.
        let sp = [8.0; 3];
        let zeros = [0.0; 3];
        let process = Process {
            lag: 0.5,
            ..NO_PROCESS
        };
        let trace = simulate(
            "revised",
            (0.0, 0.0),
            process,
            Controller { kc: 0.5, ki: 0.0 },
            Start { op: 0.0, y: 0.0 },
            drive(&sp, &zeros),
        )
        .unwrap();
        // k=0: PV 0, OP 4, y=4, z=2; k=1: PV 2, OP 3, y=3, z=2.5; k=2: PV 2.5, OP 2.75.
        assert_eq!(trace.pv, [0.0, 2.0, 2.5]);
        assert_eq!(trace.op, [4.0, 3.0, 2.75]);
    }

    #[test]
    fn a_sticky_valve_holds_until_the_op_moves_past_its_band() {
        // fs = fd = 2 (S = 4, J = 0): the revised valve stays at rest until |OP - MV| > S.
        let sp = [1.0; 3];
        let zeros = [0.0; 3];
        let trace = simulate(
            "revised",
            (2.0, 2.0),
            Process {
                pole: 1.0,
                gain: 0.0,
                offset: 0.0,
                delay: 0,
                lag: 0.0,
            },
            Controller { kc: 1.0, ki: 0.0 },
            Start { op: 50.0, y: 0.0 },
            drive(&sp, &zeros),
        )
        .unwrap();
        assert_eq!(trace.op, [51.0; 3]);
        assert_eq!(trace.mv, [50.0; 3]);
        assert_eq!(trace.stuck, [true; 3]);
    }

    #[test]
    fn bad_drives_and_parameters_are_named() {
        let sp = [1.0, f64::NAN];
        let zeros = [0.0; 2];
        let pi = Controller { kc: 1.0, ki: 0.1 };
        let start = Start { op: 50.0, y: 0.0 };
        let err = |model: &str, f: (f64, f64), p: Process, s: Start, d: Drive<'_>| {
            simulate(model, f, p, pi, s, d).unwrap_err().to_string()
        };
        assert!(
            err("revised", (1.0, 0.5), NO_PROCESS, start, drive(&sp, &zeros)).contains("sp[1]")
        );
        assert!(
            err("nope", (1.0, 0.5), NO_PROCESS, start, drive(&sp, &zeros)).contains("\"nope\"")
        );
        assert!(err("he", (1.0, 2.0), NO_PROCESS, start, drive(&sp, &zeros)).contains("fd"));
        let short = [0.0; 1];
        let mismatch = Drive {
            sp: &zeros,
            load: &short,
            noise: &zeros,
        };
        assert!(
            err("kano", (1.0, 0.5), NO_PROCESS, start, mismatch).contains("one value per sample")
        );
        let bad_start = Start { op: 101.0, y: 0.0 };
        assert!(
            err(
                "kano",
                (1.0, 0.5),
                NO_PROCESS,
                bad_start,
                drive(&zeros, &zeros)
            )
            .contains("op0")
        );
        for lag in [-0.1, 1.0, f64::NAN] {
            let lagged = Process { lag, ..NO_PROCESS };
            assert!(
                err("revised", (0.0, 0.0), lagged, start, drive(&zeros, &zeros)).contains("lag")
            );
        }
        let unstable = Process {
            pole: 1e300,
            ..NO_PROCESS
        };
        let sp = [1.0; 4];
        let zeros = [0.0; 4];
        // Not refused up front (the pole is finite): y_1 ~ 50, y_2 ~ 5e301, y_3 = inf.
        assert_eq!(
            err("revised", (0.0, 0.0), unstable, start, drive(&sp, &zeros)),
            LoopError::Diverged { index: 3 }.to_string()
        );
        assert_eq!(
            err("revised", (0.0, 0.0), NO_PROCESS, start, drive(&[], &[])),
            LoopError::Empty.to_string()
        );
    }
}
