//! The stiction signature to draw: the revised model's OP-MV loop on a slow sine.

use stiction_valve::model::{Friction, ModelKind, Valve};

/// (OP, MV) pairs of a nominal valve (fs = 32.22, fd = 26.72) under OP = 50 + 45 sin: the
/// second period only, once the loop has left its rest position.
pub fn nominal_loop() -> Vec<(f64, f64)> {
    let friction = Friction::new(32.22, 26.72).unwrap_or_else(|_| unreachable!("valid constants"));
    let op = |k: usize| 50.0 + 45.0 * (2.0 * std::f64::consts::PI * k as f64 / 400.0).sin();
    let mut valve = Valve::at_rest(ModelKind::Revised, op(0));
    let samples: Vec<(f64, f64)> = (1..=800)
        .map(|k| {
            let u = op(k);
            (u, valve.sample(&friction, u).mv)
        })
        .collect();
    samples[399..].to_vec()
}
