//! Kano, Maruta, Kugemoto, Shimizu (IFAC DYCOPS 2004), in its S and J form: the valve
//! remembers the input `us` where it stopped, needs J beyond it to go on the same way and S to
//! reverse. Input clamped to the travel.

use super::{
    Friction, Output, StictionModel, clamp_travel, flag_word, sgn, word_direction, word_finite,
    word_flag,
};

#[derive(Clone, Debug, PartialEq)]
pub struct Kano {
    u_prev: f64,
    x: f64,
    /// The input at which the valve last stopped.
    us: f64,
    /// Direction of the last motion, 0 until the first.
    d: f64,
    du_old: f64,
    stopped: bool,
}

impl StictionModel for Kano {
    const WORDS: usize = 6;

    fn at_rest(op: f64) -> Self {
        let u = clamp_travel(op);
        Self {
            u_prev: u,
            x: u,
            us: u,
            d: 0.0,
            du_old: 0.0,
            stopped: true,
        }
    }

    #[inline]
    fn sample(&mut self, friction: &Friction, op: f64) -> Output {
        let fd = friction.fd();
        let u = clamp_travel(op);
        let du = u - self.u_prev;
        if du * self.du_old <= 0.0 && !self.stopped {
            self.us = self.u_prev;
            self.stopped = true;
        }
        let pushed = u - self.us;
        if !self.stopped {
            self.x = u - self.d * fd;
        } else if self.d == 0.0 && pushed.abs() > friction.fs() {
            self.d = sgn(pushed);
            self.move_to(u, fd);
        } else if self.d != 0.0 && -self.d * pushed > friction.stickband() {
            self.d = -self.d;
            self.move_to(u, fd);
        } else if self.d != 0.0 && self.d * pushed > friction.slip_jump() {
            self.move_to(u, fd);
        }
        self.x = clamp_travel(self.x);
        self.du_old = du;
        self.u_prev = u;
        self.output()
    }

    fn output(&self) -> Output {
        Output {
            mv: self.x,
            stuck: self.stopped,
        }
    }

    fn save(&self, words: &mut Vec<f64>) {
        words.extend([
            self.u_prev,
            self.x,
            self.us,
            self.d,
            self.du_old,
            flag_word(self.stopped),
        ]);
    }

    fn restore(words: &[f64]) -> Option<Self> {
        match *words {
            [u_prev, x, us, d, du_old, stopped] => Some(Self {
                u_prev: word_finite(u_prev)?,
                x: word_finite(x)?,
                us: word_finite(us)?,
                d: word_direction(d)?,
                du_old: word_finite(du_old)?,
                stopped: word_flag(stopped)?,
            }),
            _ => None,
        }
    }
}

impl Kano {
    fn move_to(&mut self, u: f64, fd: f64) {
        self.x = u - self.d * fd;
        self.stopped = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::{assert_close, ramp, round_trip, run};

    #[test]
    fn needs_j_to_restart_and_s_to_reverse() {
        // fs = 4, fd = 3: J = 1, S = 7. By hand: break-away at 55 (5 > fs), stop at 56,
        // restart at 58 (2 > J beyond 56, not 57), stop at 58, reverse at 50 (8 > S).
        let ops = [50.0, 55.0, 56.0, 56.0, 57.0, 58.0, 57.0, 51.0, 50.0, 49.0];
        let expected = [52.0, 53.0, 53.0, 53.0, 55.0, 55.0, 55.0, 53.0, 52.0];
        let mvs = run::<Kano>(4.0, 3.0, &ops);
        assert_close(&mvs, &expected);
    }

    #[test]
    fn sudden_reversal_within_s_holds() {
        // Li 2015 Fig. 5, fs = 30, fd = 15 (S = 45): the drop of 40 from the top is within S.
        let mut ops = vec![0.0];
        ops.extend(ramp(0.0, 40.0, 200));
        ops.extend([0.0; 10]);
        let mvs = run::<Kano>(30.0, 15.0, &ops);
        assert!((mvs[199] - 25.0).abs() < 1e-9);
        assert!(mvs[200..].iter().all(|&x| (x - 25.0).abs() < 1e-9));
        let friction = Friction::new(30.0, 15.0).unwrap();
        let mut valve = Kano::at_rest(0.0);
        assert!(valve.output().stuck);
        assert!(!valve.sample(&friction, 31.0).stuck);
        round_trip(&valve);
    }
}
