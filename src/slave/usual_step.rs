//! The usual step on a path of its own: the one the hot entry points take, with no call in it.
//! What does not depend on the step's arguments (the call sequence, event logging, input
//! derivatives, the sample period) is settled once, by the last call that went the full way,
//! and the usual step checks the rest with the same functions as [`Slave::do_step`]. It only
//! declines what it does not do; the tests below hold it to doing exactly what `do_step` does,
//! and hold every call that may follow the settling to keeping what was settled.

use super::Slave;
use crate::state_machine::{Call, Interface};

/// What every step until the next full call may take as given. A cache, not state: copies and
/// comparisons of the slave ignore it, and a restored or new slave has it unsettled.
#[derive(Clone, Copy, Debug, Default)]
#[repr(u8)]
pub enum UsualStep {
    /// Nothing is settled: the step goes the full way.
    #[default]
    Unsettled,
    /// A step is allowed now, no event is logged, no input derivative is set, and Ts = 0:
    /// the step samples the OP set for it.
    Held,
    /// As `Held`, but Ts > 0 and the sample cache is for Ts and continues from the FMU's time.
    Sampled,
}

impl PartialEq for UsualStep {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Slave {
    /// Settles what the usual step may take as given until the next call that is not a usual
    /// one (the FMI layer calls this at the end of every call that goes the full way). The calls
    /// that may come in between, usual steps and sets and gets of any value, keep it true: none
    /// can change the call sequence's state but to StepComplete, a parameter, or the input
    /// derivatives (tested below).
    /// `logging_events` is asked last: most calls that get here are of Model Exchange or
    /// before initialisation, and end at the first test.
    #[inline(always)]
    pub(crate) fn settle_usual_step(&mut self, logging_events: impl FnOnce() -> bool) {
        // A Model Exchange instance has no step: it is never settled, and its calls (five
        // an event) pay one compare here.
        if self.interface != Interface::CoSimulation {
            return;
        }
        self.usual = if self.require(Call::DoStep).is_err()
            || self.op_slope != 0.0
            || self.running.is_none()
            || logging_events()
        {
            UsualStep::Unsettled
        } else if self.ts > 0.0 {
            self.samples.keep_for(self.ts);
            // Until the next full call, only usual steps move the time, and each moves the
            // cache with it: the usual step need not compare where the cache continues from.
            if self.samples.continues_from(self.time) {
                UsualStep::Sampled
            } else {
                UsualStep::Unsettled
            }
        } else {
            UsualStep::Held
        };
    }

    /// [`Self::do_step`] when it is the usual step, without events to tell, once settled
    /// ([`Self::settle_usual_step`]): Ts = 0, or a step that goes on from the last one and holds
    /// at most one instant (the sample cache's quick answer). True when done, exactly as
    /// `do_step` would have done it; false when it declines, having changed nothing (but the
    /// cache, which answers the same either way), and `do_step` must be asked, which refuses or
    /// does it. Nothing here makes a call, so the entry point that runs it needs no frame.
    #[inline(always)]
    pub(crate) fn usual_step(&mut self, t: f64, h: f64) -> bool {
        // The step's one sample (its time; OP is held, no derivative is set), if it has one.
        let sample = if matches!(self.usual, UsualStep::Sampled) {
            if self.check_step_arguments(t, h).is_err() {
                return false;
            }
            // Settled: the cache continues from the FMU's time, which t matches.
            match self.samples.going_on_from_last_end(t + h) {
                Some(instant) => instant.map(|n| n as f64 * self.ts),
                None => return false,
            }
        } else if matches!(self.usual, UsualStep::Held) {
            if self.check_step_arguments(t, h).is_err() {
                return false;
            }
            Some(t)
        } else {
            return false;
        };
        let Some(running) = self.running.as_mut() else {
            // Settled slaves run (this only keeps the step safe): the sample falls through.
            std::hint::cold_path();
            return false;
        };
        if let Some(time) = sample {
            running.sample_at(time, self.op, &mut |_| {});
        }
        // `end_step`, but for the input derivative: none is set (settled).
        self.time = t + h;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::SampleCache;
    use crate::state_machine::MachineState;
    use crate::variables::vr;
    use crate::variables::{VARIABLES, VarType};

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
                // From a t a rounding error before the FMU's time, a step that ends before it.
                1e-14,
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
        slave.usual = UsualStep::Unsettled;
        format!("{slave:?}")
    }

    #[test]
    fn the_usual_step_does_what_do_step_does_or_declines_having_changed_nothing() {
        let (mut done, mut declined) = (0, 0);
        for mut slave in slaves() {
            slave.settle_usual_step(|| false);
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
        slave.settle_usual_step(|| false);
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

    /// What settling finds, comparable (the type's own comparison ignores it, as a cache).
    fn settled(slave: &mut Slave, logging_events: bool) -> u8 {
        slave.settle_usual_step(|| logging_events);
        slave.usual as u8
    }

    #[test]
    fn a_slave_that_logs_events_or_may_not_step_or_extrapolates_has_nothing_settled() {
        let mut kinds = [0; 3];
        for mut slave in slaves() {
            assert_eq!(settled(&mut slave, true), UsualStep::Unsettled as u8);
            let kind = settled(&mut slave, false);
            kinds[kind as usize] += 1;
            let expected = if slave.require(Call::DoStep).is_err()
                || slave.op_slope != 0.0
                || slave.running.is_none()
            {
                UsualStep::Unsettled
            } else if slave.ts > 0.0 {
                slave.samples.keep_for(slave.ts);
                if slave.samples.continues_from(slave.time) {
                    UsualStep::Sampled
                } else {
                    UsualStep::Unsettled
                }
            } else {
                UsualStep::Held
            };
            assert_eq!(kind, expected as u8, "{slave:?}");
            for (t, h) in steps(slave.time()) {
                if kind == UsualStep::Unsettled as u8 {
                    assert!(
                        !slave.clone().usual_step(t, h),
                        "{t} {h}: unsettled, but done"
                    );
                }
            }
        }
        assert!(kinds.iter().all(|&k| k > 10), "{kinds:?}");
    }

    /// The calls a master may make between two full calls (usual steps, sets and gets of one
    /// value of any variable, good or bad) keep what was settled true.
    #[test]
    fn what_is_settled_stays_true_until_the_next_full_call() {
        let values = [0.0, 55.0, -1.0, 0.02, f64::NAN, f64::INFINITY];
        let mut checked = 0;
        for mut slave in slaves() {
            let kind = settled(&mut slave, false);
            if kind == UsualStep::Unsettled as u8 {
                continue;
            }
            let mut after_calls = Vec::new();
            for (t, h) in steps(slave.time()) {
                let mut stepped = slave.clone();
                if stepped.usual_step(t, h) {
                    after_calls.push(stepped);
                }
            }
            for var in VARIABLES {
                for &value in &values {
                    let mut set = slave.clone();
                    let done = match var.var_type {
                        VarType::Real => set.set_reals(&[var.vr], &[value]).is_ok(),
                        VarType::Integer => set.set_integers(&[var.vr], &[value as i32]).is_ok(),
                        VarType::Boolean => set.set_booleans(&[var.vr], &[value > 0.0]).is_ok(),
                    };
                    if done {
                        after_calls.push(set);
                    }
                }
            }
            for mut after in after_calls {
                assert_eq!(settled(&mut after, false), kind, "{after:?}");
                checked += 1;
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}
