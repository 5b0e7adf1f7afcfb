//! The usual step on a path of its own: the one the hot entry points take, with no call in it.
//! It shares every check with [`Slave::do_step`] and only declines what it does not do; the
//! test below holds it to doing exactly what `do_step` does.

use super::Slave;

impl Slave {
    /// [`Self::do_step`] when it is the usual step, without events to tell: Ts = 0, or a step
    /// that goes on from the last one and holds at most one instant (the sample cache's quick
    /// answer). True when done, exactly as `do_step` would have done it; false when it
    /// declines, having changed nothing (but the cache, which answers the same either way), and
    /// `do_step` must be asked, which refuses or does it. Nothing here makes a call, so the
    /// entry point that runs it needs no frame.
    #[inline(always)]
    pub fn usual_step(&mut self, t: f64, h: f64) -> bool {
        if self.check_step(t, h).is_err() {
            return false;
        }
        // The step's one sample (its time and OP), if it has one. Ts = 0 apart: through
        // `Instants::at` the compiler computes both of its cases (measured: 11 instructions).
        let sample = if self.ts > 0.0 {
            match self.samples.going_on(t, t + h, self.ts) {
                Some(instant) => instant.map(|n| self.instants(t, n..n + 1).at(n)),
                None => return false,
            }
        } else {
            Some((t, self.op))
        };
        if self
            .check_extrapolation(h, i64::from(sample.is_some()))
            .is_err()
        {
            return false;
        }
        let Some(running) = self.running.as_mut() else {
            return false;
        };
        if let Some((time, u)) = sample {
            running.sample_at(time, u, &mut |_| {});
        }
        self.end_step(t + h);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleCache;
    use crate::state_machine::MachineState;
    use crate::variables::vr;

    /// Slaves in every state a step can meet, with and without a stop time, at each sample
    /// period, with a held or extrapolated (or overflowing) OP, a NaN OP, every model, and a
    /// sample cache that continues from the last step or does not.
    fn slaves() -> Vec<Slave> {
        let mut slaves = vec![Slave::new()];
        let mut initialising = Slave::new();
        initialising.setup_experiment(0.0, None).unwrap();
        initialising.enter_initialization_mode().unwrap();
        slaves.push(initialising);
        for model in 1..=5 {
            for ts in [0.0, 0.01, 0.3] {
                for stop in [None, Some(0.05)] {
                    let mut slave = Slave::new();
                    slave.setup_experiment(0.0, stop).unwrap();
                    slave.enter_initialization_mode().unwrap();
                    slave.set_integers(&[vr::MODEL], &[model]).unwrap();
                    slave.set_reals(&[vr::TS, vr::OP], &[ts, 40.0]).unwrap();
                    slave.exit_initialization_mode().unwrap();
                    // Up to two steps of 0.01, or one that ends just outside the tolerance
                    // before the instant 0.01 (the next step, from within the tolerance of
                    // that instant, holds it).
                    for steps in [vec![], vec![0.01], vec![0.01, 0.01], vec![0.01 - 1.5e-9]] {
                        let mut stepped = slave.clone();
                        for (k, h) in steps.into_iter().enumerate() {
                            let op = [80.0, 10.0][k];
                            stepped.set_reals(&[vr::OP], &[op]).unwrap();
                            stepped.do_step(stepped.time(), h, |_| {}).unwrap();
                        }
                        for slope in [0.0, 2.0, 1e308] {
                            let mut varying = stepped.clone();
                            if slope != 0.0 {
                                varying
                                    .set_input_derivatives(&[vr::OP], &[1], &[slope])
                                    .unwrap();
                            }
                            slaves.push(varying);
                        }
                        let mut nan = stepped.clone();
                        nan.set_reals(&[vr::OP], &[f64::NAN]).unwrap();
                        slaves.push(nan);
                    }
                }
            }
        }
        let mut terminated = slaves[4].clone();
        terminated.terminate().unwrap();
        let mut failed = slaves[4].clone();
        failed.set_error();
        let mut fatal = slaves[4].clone();
        fatal.set_fatal();
        slaves.extend([terminated, failed, fatal]);
        slaves
    }

    /// Steps from the slave's time: on time, a rounding error off, far off, of every size,
    /// and bad ones.
    fn steps(time: f64) -> Vec<(f64, f64)> {
        let mut steps = Vec::new();
        for t in [
            time,
            time + 1e-13,
            time - 1e-13,
            time + 0.9e-9,
            time + 1.0,
            f64::NAN,
            f64::INFINITY,
        ] {
            for h in [
                0.01,
                0.005,
                0.0099999,
                0.02,
                0.3,
                1.0,
                0.0,
                -0.01,
                f64::NAN,
                f64::INFINITY,
                1e308,
            ] {
                steps.push((t, h));
            }
        }
        steps
    }

    /// The slave as a comparable text: NaN equal to NaN, and the sample cache (which is not
    /// state: any cache gives the same answers) left out.
    fn seen(slave: &Slave) -> String {
        let mut slave = slave.clone();
        slave.samples = SampleCache::default();
        format!("{slave:?}")
    }

    #[test]
    fn the_usual_step_does_what_do_step_does_or_declines_having_changed_nothing() {
        let (mut done, mut declined) = (0, 0);
        for slave in slaves() {
            for (t, h) in steps(slave.time()) {
                let mut usual = slave.clone();
                let mut full = slave.clone();
                let full_result = full.do_step(t, h, |_| {}).map_err(|r| r.to_string());
                if usual.usual_step(t, h) {
                    done += 1;
                    assert!(
                        full_result.is_ok(),
                        "{t} {h}: done, but do_step says {full_result:?}"
                    );
                    assert_eq!(seen(&usual), seen(&full), "{t} {h}: not what do_step does");
                } else {
                    declined += 1;
                    assert_eq!(
                        seen(&usual),
                        seen(&slave),
                        "{t} {h}: declined, but changed the slave"
                    );
                    // What the entry point does next: the step in full, as if never tried.
                    let after = usual.do_step(t, h, |_| {}).map_err(|r| r.to_string());
                    assert_eq!(after, full_result, "{t} {h}");
                    assert_eq!(seen(&usual), seen(&full), "{t} {h}");
                }
            }
        }
        // Both ways are taken, and the usual one often.
        assert!(
            done > 1000 && declined > 1000,
            "done {done}, declined {declined}"
        );
    }

    #[test]
    fn a_run_of_usual_steps_takes_the_usual_path_every_time() {
        let mut slave = Slave::new();
        slave.setup_experiment(0.0, None).unwrap();
        slave.enter_initialization_mode().unwrap();
        slave.set_reals(&[vr::TS], &[0.01]).unwrap();
        slave.exit_initialization_mode().unwrap();
        let mut reference = slave.clone();
        // The first step finds the instants afresh (the cache knows none yet).
        slave.do_step(0.0, 0.01, |_| {}).unwrap();
        reference.do_step(0.0, 0.01, |_| {}).unwrap();
        let mut t = 0.01;
        for k in 0..1000 {
            let op = 50.0 + 20.0 * (k as f64 * 0.05).sin();
            slave.set_reals(&[vr::OP], &[op]).unwrap();
            reference.set_reals(&[vr::OP], &[op]).unwrap();
            // Half a period at a time, added up; then whole ones at t = 2.51 + k·h, as masters
            // that do not add up their steps have it: zero or one sample a step, and a start
            // a rounding error away from the last end.
            let h = if k < 500 { 0.005 } else { 0.01 };
            if k >= 500 {
                t = 2.51 + (k - 500) as f64 * h;
            }
            assert!(slave.usual_step(t, h), "step {k} at {t} declined");
            reference.do_step(t, h, |_| {}).unwrap();
            assert_eq!(seen(&slave), seen(&reference), "step {k}");
            t += h;
        }
        assert_eq!(slave.state, MachineState::StepComplete);
    }
}
