//! Choudhury, Jain, Shah (Control Eng. Practice 2008, the revision of their 2005 model), in its
//! S and J form: the stick point x_ss decides whether a stuck valve needs J (pushing on the way
//! it went) or fs (pushing the other way) to slip. Input clamped to the travel.

use super::{
    Friction, Output, StictionModel, clamp_travel, flag_word, sgn, word_direction, word_finite,
    word_flag,
};

#[derive(Clone, Debug, PartialEq)]
pub struct Choudhury {
    u_prev: f64,
    x: f64,
    /// The input where the valve last stuck.
    x_ss: f64,
    v_old: f64,
    /// The published stuck flag I: false at the start, as published.
    i: bool,
    /// What `stuck` reports: true at rest before the first sample, then I.
    reported_stuck: bool,
}

impl StictionModel for Choudhury {
    const WORDS: usize = 6;

    fn at_rest(op: f64) -> Self {
        let u = clamp_travel(op);
        Self {
            u_prev: u,
            x: u,
            x_ss: u,
            v_old: 0.0,
            i: false,
            reported_stuck: true,
        }
    }

    #[inline]
    fn sample(&mut self, friction: &Friction, op: f64) -> Output {
        let fd = friction.fd();
        let u = clamp_travel(op);
        let v = sgn(u - self.u_prev);
        if v == self.v_old {
            if self.i {
                let slip = if sgn(u - self.x_ss) * sgn(self.x_ss - self.x) == 1.0 {
                    (u - self.x_ss).abs() > friction.slip_jump()
                } else {
                    (u - self.x).abs() > friction.fs()
                };
                if slip && v != 0.0 {
                    self.x = u - v * fd;
                    self.i = false;
                }
            } else {
                self.x = u - v * fd;
            }
        } else {
            if !self.i {
                self.x_ss = self.u_prev;
            }
            if v == 0.0 {
                self.i = true;
            } else if (u - self.x).abs() > friction.fs() {
                self.x = u - v * fd;
                self.i = false;
            } else {
                self.i = true;
            }
        }
        self.x = clamp_travel(self.x);
        self.v_old = v;
        self.u_prev = u;
        self.reported_stuck = self.i;
        self.output()
    }

    fn output(&self) -> Output {
        Output {
            mv: self.x,
            stuck: self.reported_stuck,
        }
    }

    fn save(&self, words: &mut Vec<f64>) {
        words.extend([
            self.u_prev,
            self.x,
            self.x_ss,
            self.v_old,
            flag_word(self.i),
            flag_word(self.reported_stuck),
        ]);
    }

    fn restore(words: &[f64]) -> Option<Self> {
        match *words {
            [u_prev, x, x_ss, v_old, i, reported_stuck] => Some(Self {
                u_prev: word_finite(u_prev)?,
                x: word_finite(x)?,
                x_ss: word_finite(x_ss)?,
                v_old: word_direction(v_old)?,
                i: word_flag(i)?,
                reported_stuck: word_flag(reported_stuck)?,
            }),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::{assert_close, ramp, round_trip, run};

    #[test]
    fn stick_point_decides_between_j_and_fs() {
        // fs = 4, fd = 3: J = 1. By hand: break-away at 55, stuck at x_ss = 56 (MV 53); going
        // on the same way needs |u - x_ss| > J (58, not 57); the other way |u - x| > fs (50).
        let ops = [50.0, 55.0, 56.0, 56.0, 57.0, 58.0, 57.0, 51.0, 50.0, 49.0];
        let expected = [52.0, 53.0, 53.0, 53.0, 55.0, 55.0, 55.0, 53.0, 52.0];
        assert_close(&run::<Choudhury>(4.0, 3.0, &ops), &expected);
    }

    #[test]
    fn sudden_reversal_within_fs_of_the_stem_holds() {
        // Li 2015 Fig. 5, fs = 30, fd = 15: after the drop |u - x| = 25 is within fs.
        let mut ops = vec![0.0];
        ops.extend(ramp(0.0, 40.0, 200));
        ops.extend([0.0; 10]);
        let mvs = run::<Choudhury>(30.0, 15.0, &ops);
        assert!((mvs[199] - 25.0).abs() < 1e-9);
        assert!(mvs[200..].iter().all(|&x| (x - 25.0).abs() < 1e-9));
        let friction = Friction::new(30.0, 15.0).unwrap();
        let mut valve = Choudhury::at_rest(0.0);
        assert!(valve.output().stuck, "at rest reports stuck");
        assert!(valve.sample(&friction, 1.0).stuck);
        round_trip(&valve);
    }
}
