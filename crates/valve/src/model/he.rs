//! He, Wang, Pottmann, Qin (J. Process Control 2007): a two-layer model with one state, the
//! residual u_r. As published it has no input saturation, so MV can leave 0-100 %; it also
//! restarts after every J of a slow ramp, which draws a staircase.

use super::{
    Friction, Output, StictionModel, clamp_travel, flag_word, sgn, word_finite, word_flag,
};

#[derive(Clone, Debug, PartialEq)]
pub struct He {
    u_prev: f64,
    x: f64,
    /// The residual command the friction is holding back.
    u_r: f64,
    stuck: bool,
}

impl StictionModel for He {
    const WORDS: usize = 4;

    fn at_rest(op: f64) -> Self {
        Self {
            u_prev: op,
            x: clamp_travel(op),
            u_r: 0.0,
            stuck: true,
        }
    }

    #[inline]
    fn sample(&mut self, friction: &Friction, op: f64) -> Output {
        let cum = self.u_r + (op - self.u_prev);
        self.stuck = cum.abs() <= friction.fs();
        if self.stuck {
            self.u_r = cum;
        } else {
            let s = sgn(cum);
            self.x = op - s * friction.fd();
            self.u_r = s * friction.fd();
        }
        self.u_prev = op;
        self.output()
    }

    fn output(&self) -> Output {
        Output {
            mv: self.x,
            stuck: self.stuck,
        }
    }

    fn save(&self, words: &mut Vec<f64>) {
        words.extend([self.u_prev, self.x, self.u_r, flag_word(self.stuck)]);
    }

    fn restore(words: &[f64]) -> Option<Self> {
        match *words {
            [u_prev, x, u_r, stuck] => Some(Self {
                u_prev: word_finite(u_prev)?,
                x: word_finite(x)?,
                u_r: word_finite(u_r)?,
                stuck: word_flag(stuck)?,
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
    fn slow_ramp_draws_a_staircase() {
        // fs = 4, fd = 3 (J = 1), OP ramps 0.5 per sample: the first break-away needs 4.5,
        // then each restart needs J = 1 more than fd, i.e. every third sample, by 1.5.
        let mut ops = vec![50.0];
        ops.extend(ramp(50.0, 57.5, 15));
        let mvs = run::<He>(4.0, 3.0, &ops);
        let expected = [
            50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 51.5, 51.5, 51.5, 53.0, 53.0, 53.0,
            54.5,
        ];
        assert_close(&mvs, &expected);
    }

    #[test]
    fn has_no_input_saturation() {
        assert_close(&run::<He>(0.0, 0.0, &[90.0, 120.0, -10.0]), &[120.0, -10.0]);
    }

    #[test]
    fn sudden_reversal_within_fs_holds() {
        // Li 2015 Fig. 5 with fs = 30, fd = 15: the residual 15 - 40 = -25 is within fs.
        let mut ops = vec![0.0];
        ops.extend(ramp(0.0, 40.0, 200));
        ops.extend([0.0; 10]);
        // On the ramp it broke away once, at pent-up 30 (+0.2 at most), to 15 (or 15.2) and
        // needed another J = 15 to restart, more than the ramp had left.
        let mvs = run::<He>(30.0, 15.0, &ops);
        let top = mvs[199];
        assert!(
            (15.0 - 1e-9..=15.2 + 1e-9).contains(&top),
            "MV at the top {top}"
        );
        assert!(mvs[200..].iter().all(|&x| x == top));
        let mut valve = He::at_rest(0.0);
        valve.sample(&Friction::new(30.0, 15.0).unwrap(), 31.0);
        round_trip(&valve);
    }
}
