//! A whole OP record through one of the models, as the FMU would sample it one value per
//! sample period: the valve rests at the first OP, then samples each OP in turn. Used by the
//! Python package (`stictionvalve.simulate`); the same models as the FMU, no copy of them.

use std::fmt;

use crate::model::{Friction, FrictionError, ModelKind, Valve};

/// Why a record cannot be simulated: each names what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum BatchError {
    Empty,
    OpNotFinite { index: usize, op: f64 },
    Friction(FrictionError),
    UnknownModel(String),
    SamplePeriod(f64),
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => f.write_str("op is empty: there is nothing to simulate"),
            Self::OpNotFinite { index, op } => {
                write!(f, "op[{index}] = {op} is not a finite number")
            }
            Self::Friction(e) => write!(f, "invalid fs/fd: {e}"),
            Self::UnknownModel(name) => write!(
                f,
                "model {name:?} is not a model: {}",
                ModelKind::ALL
                    .iter()
                    .map(|k| format!("{:?}", k.name()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Self::SamplePeriod(ts) => write!(f, "ts = {ts} must be a finite number > 0"),
        }
    }
}

impl std::error::Error for BatchError {}

/// The valve's stem position and stuck flag after each sample of `ops` (sample k answers
/// ops[k]; the valve starts at rest at ops[0], so sample 0 finds it there). `ts` is the
/// record's sample period: checked, but a sampled model does not depend on it.
pub fn simulate(
    ops: &[f64],
    fs: f64,
    fd: f64,
    model: &str,
    ts: f64,
) -> Result<(Vec<f64>, Vec<bool>), BatchError> {
    let kind = ModelKind::from_name(model).ok_or_else(|| BatchError::UnknownModel(model.into()))?;
    let friction = Friction::new(fs, fd).map_err(BatchError::Friction)?;
    if !(ts.is_finite() && ts > 0.0) {
        return Err(BatchError::SamplePeriod(ts));
    }
    let first = *ops.first().ok_or(BatchError::Empty)?;
    if let Some((index, &op)) = ops.iter().enumerate().find(|(_, op)| !op.is_finite()) {
        return Err(BatchError::OpNotFinite { index, op });
    }
    let mut valve = Valve::at_rest(kind, first);
    let (mut mv, mut stuck) = (Vec::with_capacity(ops.len()), Vec::with_capacity(ops.len()));
    valve.run(&friction, ops, &mut mv, &mut stuck);
    Ok((mv, stuck))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_samples_each_op_from_rest_at_the_first() {
        // fs = 4, fd = 3 (hand-derived in model::revised's tests): pent-up 5 breaks away.
        let (mv, stuck) = simulate(
            &[50.0, 51.0, 52.0, 53.0, 54.0, 55.0],
            4.0,
            3.0,
            "revised",
            0.01,
        )
        .expect("a valid record");
        assert_eq!(mv, [50.0, 50.0, 50.0, 50.0, 50.0, 52.0]);
        assert_eq!(stuck, [true, true, true, true, true, false]);
    }

    #[test]
    fn bad_records_are_refused_by_name() {
        let message = |r: Result<_, BatchError>| r.expect_err("refused").to_string();
        assert!(message(simulate(&[], 4.0, 3.0, "revised", 0.01)).contains("empty"));
        assert!(
            message(simulate(&[1.0, f64::NAN], 4.0, 3.0, "revised", 0.01)).contains("op[1] = NaN")
        );
        assert!(message(simulate(&[1.0], -1.0, 0.0, "revised", 0.01)).contains("fs = -1"));
        assert!(
            message(simulate(&[1.0], 1.0, 2.0, "revised", 0.01))
                .contains("|fd| = 2 exceeds fs = 1")
        );
        assert!(
            message(simulate(&[1.0], 4.0, 3.0, "sticky", 0.01))
                .contains("\"sticky\" is not a model")
        );
        assert!(message(simulate(&[1.0], 4.0, 3.0, "revised", 0.0)).contains("ts = 0"));
    }
}
