//! The revised binary-tree data-driven model (Li, Chen, Teo, Tan, Lee, Ind. Eng. Chem. Res.
//! 2015): the headline model. It breaks away once the pent-up command exceeds fs, then follows
//! OP fd behind, and sticks as soon as OP stops or reverses, unless the reversal at once
//! exceeds fs.

use super::{
    Friction, Output, StictionModel, clamp_travel, flag_word, sgn, word_direction, word_finite,
    word_flag,
};

#[derive(Clone, Debug, PartialEq)]
pub struct Revised {
    u_prev: f64,
    x: f64,
    /// Pent-up command since the valve last moved (u - x(k-1) when x is not clamped).
    cum_u: f64,
    d_prev: f64,
    slipping: bool,
}

impl StictionModel for Revised {
    const WORDS: usize = 5;

    fn at_rest(op: f64) -> Self {
        let u = clamp_travel(op);
        Self {
            u_prev: u,
            x: u,
            cum_u: 0.0,
            d_prev: 0.0,
            slipping: false,
        }
    }

    #[inline]
    fn sample(&mut self, friction: &Friction, op: f64) -> Output {
        let (fs, fd) = (friction.fs(), friction.fd());
        let u = clamp_travel(op);
        let du = u - self.u_prev;
        let d = sgn(du);
        self.cum_u += du;
        if self.slipping && d * self.d_prev > 0.0 {
            self.x = u - d * fd;
            self.cum_u = d * fd;
        } else if self.cum_u.abs() > fs {
            let s = sgn(self.cum_u);
            self.x = u - s * fd;
            self.cum_u = s * fd;
            self.slipping = true;
        } else {
            self.slipping = false;
        }
        self.x = clamp_travel(self.x);
        self.u_prev = u;
        self.d_prev = d;
        self.output()
    }

    fn output(&self) -> Output {
        Output {
            mv: self.x,
            stuck: !self.slipping,
        }
    }

    fn save(&self, words: &mut Vec<f64>) {
        words.extend([
            self.u_prev,
            self.x,
            self.cum_u,
            self.d_prev,
            flag_word(self.slipping),
        ]);
    }

    fn restore(words: &[f64]) -> Option<Self> {
        match *words {
            [u_prev, x, cum_u, d_prev, slipping] => Some(Self {
                u_prev: word_finite(u_prev)?,
                x: word_finite(x)?,
                cum_u: word_finite(cum_u)?,
                d_prev: word_direction(d_prev)?,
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

    // fs = 4, fd = 3: S = 7, J = 1. Expected MVs derived by hand from SPEC section 2.
    const FS: f64 = 4.0;
    const FD: f64 = 3.0;

    #[test]
    fn breaks_away_past_fs_jumps_and_follows_fd_behind() {
        let ops = [50.0, 51.0, 52.0, 53.0, 54.0, 55.0, 56.0, 57.0];
        // Pent-up 4 is not beyond fs; 5 is: MV jumps to 55 - 3 and then follows 3 behind.
        let expected = [50.0, 50.0, 50.0, 50.0, 52.0, 53.0, 54.0];
        assert_close(&run::<Revised>(FS, FD, &ops), &expected);
    }

    #[test]
    fn sticks_on_pause_and_needs_j_more_to_go_on() {
        let ops = [50.0, 55.0, 56.0, 56.0, 57.0, 58.0, 59.0];
        // OP pauses at 56: MV sticks 3 behind; pent-up 4 (57) is not past fs, 5 (58) is.
        let expected = [52.0, 53.0, 53.0, 53.0, 55.0, 56.0];
        assert_close(&run::<Revised>(FS, FD, &ops), &expected);
    }

    #[test]
    fn small_reversal_sticks_until_s_is_overcome() {
        let ops = [50.0, 55.0, 56.0, 55.0, 54.0, 53.0, 52.0, 51.0, 50.0];
        // Reversing from 56 (MV 53): stuck until OP has come back more than S = 7, at 48 < 49.
        let expected = [52.0, 53.0, 53.0, 53.0, 53.0, 53.0, 53.0, 53.0];
        assert_close(&run::<Revised>(FS, FD, &ops), &expected);
        let mut more = ops.to_vec();
        more.push(48.0);
        let mvs = run::<Revised>(FS, FD, &more);
        assert_close(&mvs[8..], &[51.0]);
    }

    #[test]
    fn reversal_larger_than_fs_slips_back_at_once() {
        let ops = [50.0, 55.0, 56.0, 48.0, 47.0];
        // Pent-up 3 - 8 = -5 exceeds fs at once: MV = 48 + 3, then follows down.
        let expected = [52.0, 53.0, 51.0, 50.0];
        assert_close(&run::<Revised>(FS, FD, &ops), &expected);
    }

    #[test]
    fn li_2015_fig5_sudden_reversal_holds() {
        // fs = 30, fd = 15; OP ramps 0 -> 40 in 200 samples, then drops to 0 and holds.
        let mut ops = vec![0.0];
        ops.extend(ramp(0.0, 40.0, 200));
        ops.extend([0.0; 10]);
        let mvs = run::<Revised>(30.0, 15.0, &ops);
        assert!((mvs[199] - 25.0).abs() < 1e-9, "MV at the top {}", mvs[199]);
        assert!(mvs[200..].iter().all(|&x| (x - 25.0).abs() < 1e-9));
    }

    #[test]
    fn input_and_position_are_clamped_to_travel() {
        let ops = [95.0, 120.0, 130.0, -10.0];
        // OP 120 is taken as 100: pent-up 5 > 4, MV 97; then no change; -10 is 0: slips to 3.
        let expected = [97.0, 97.0, 3.0];
        assert_close(&run::<Revised>(FS, FD, &ops), &expected);
        // The overshoot case (fd < 0) would put MV past the end stop.
        assert_close(
            &run::<Revised>(2.0, -1.0, &[98.0, 100.0, 100.0]),
            &[98.0, 98.0],
        );
        assert_close(&run::<Revised>(2.0, -1.0, &[97.0, 100.0]), &[100.0]);
    }

    #[test]
    fn vendor_valve_is_a_pure_deadband() {
        // fs = fd = 1: J = 0, S = 2. Follows a ramp 1 behind; a reversal needs more than 2.
        let ops = [50.0, 50.5, 51.0, 51.5, 52.0, 52.5, 52.0, 51.5, 51.0, 50.0];
        let expected = [50.0, 50.0, 50.5, 51.0, 51.5, 51.5, 51.5, 51.5, 51.0];
        assert_close(&run::<Revised>(1.0, 1.0, &ops), &expected);
    }

    #[test]
    fn frictionless_valve_is_a_straight_wire() {
        let ops = [10.0, 20.0, 20.0, 15.0, 15.0, 30.0, 140.0, -5.0];
        let expected = [20.0, 20.0, 15.0, 15.0, 30.0, 100.0, 0.0];
        assert_close(&run::<Revised>(0.0, 0.0, &ops), &expected);
    }

    #[test]
    fn reports_stuck_while_sticking() {
        let friction = Friction::new(FS, FD).unwrap();
        let mut valve = Revised::at_rest(50.0);
        assert!(valve.output().stuck);
        assert!(valve.sample(&friction, 52.0).stuck);
        assert!(!valve.sample(&friction, 55.0).stuck);
        assert!(!valve.sample(&friction, 56.0).stuck);
        assert!(valve.sample(&friction, 56.0).stuck);
        round_trip(&valve);
    }
}
