//! The two-layer binary-tree model (Chen, Tan, Huang, Ind. Eng. Chem. Res. 2008): the model the
//! 2015 paper revises. A slipping valve keeps slipping whenever the pent-up command exceeds
//! |fd|, so a sudden reversal between fd and fs makes it slip backwards. Kept as published.

use super::{
    Friction, Output, StictionModel, clamp_travel, flag_word, sgn, word_finite, word_flag,
};

#[derive(Clone, Debug, PartialEq)]
pub struct TwoLayer {
    u_prev: f64,
    x: f64,
    cum_u: f64,
    slipping: bool,
}

impl StictionModel for TwoLayer {
    const WORDS: usize = 4;

    fn at_rest(op: f64) -> Self {
        let u = clamp_travel(op);
        Self {
            u_prev: u,
            x: u,
            cum_u: 0.0,
            slipping: false,
        }
    }

    #[inline]
    fn sample(&mut self, friction: &Friction, op: f64) -> Output {
        let (fs, fd) = (friction.fs(), friction.fd());
        let u = clamp_travel(op);
        self.cum_u += u - self.u_prev;
        if self.slipping {
            if self.cum_u.abs() > fd.abs() {
                let s = sgn(self.cum_u);
                self.x = u - s * fd.abs();
                self.cum_u = s * fd.abs();
            } else {
                self.slipping = false;
            }
        } else if self.cum_u.abs() > fs {
            let s = sgn(self.cum_u);
            self.x = u - s * fd;
            self.cum_u = s * fd;
            self.slipping = true;
        }
        self.x = clamp_travel(self.x);
        self.u_prev = u;
        self.output()
    }

    fn output(&self) -> Output {
        Output {
            mv: self.x,
            stuck: !self.slipping,
        }
    }

    fn save(&self, words: &mut Vec<f64>) {
        words.extend([self.u_prev, self.x, self.cum_u, flag_word(self.slipping)]);
    }

    fn restore(words: &[f64]) -> Option<Self> {
        match *words {
            [u_prev, x, cum_u, slipping] => Some(Self {
                u_prev: word_finite(u_prev)?,
                x: word_finite(x)?,
                cum_u: word_finite(cum_u)?,
                slipping: word_flag(slipping)?,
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
    fn breaks_away_and_sticks_on_pause_like_the_revised_model() {
        // fs = 4, fd = 3, by hand: break-away at pent-up 5, follow 3 behind, stick on pause.
        let ops = [50.0, 54.0, 55.0, 56.0, 56.0, 57.0, 58.0];
        let expected = [50.0, 52.0, 53.0, 53.0, 53.0, 55.0];
        assert_close(&run::<TwoLayer>(4.0, 3.0, &ops), &expected);
    }

    #[test]
    fn sudden_reversal_between_fd_and_fs_slips_backwards() {
        // Li 2015 Fig. 5: fs = 30, fd = 15; ramp 0 -> 40, then OP drops to 0 at once.
        // Pent-up 15 - 40 = -25: beyond |fd| (so it slips back to 0 + 15) though within fs.
        let mut ops = vec![0.0];
        ops.extend(ramp(0.0, 40.0, 200));
        ops.extend([0.0; 10]);
        let mvs = run::<TwoLayer>(30.0, 15.0, &ops);
        assert!((mvs[199] - 25.0).abs() < 1e-9);
        assert!((mvs[200] - 15.0).abs() < 1e-9, "slips back: {}", mvs[200]);
        assert!(mvs[201..].iter().all(|&x| (x - 15.0).abs() < 1e-9));
        let mut valve = TwoLayer::at_rest(0.0);
        valve.sample(&Friction::new(30.0, 15.0).unwrap(), 31.0);
        round_trip(&valve);
    }
}
