//! Sample instants of the sampled-data valve. With a sample period Ts > 0 the valve samples OP
//! at the instants n·Ts; a communication step (t, t + h] holds those that fall inside it, so
//! the result does not depend on how the master cuts time into steps.

use std::ops::Range;

/// How close to an instant counts as on it: the FMU's own time tolerance, but never more than a
/// small part of Ts (a master's t drifts by rounding as it adds up its steps).
fn tolerance(t: f64, ts: f64) -> f64 {
    tolerance_within(t, tolerance_of_period(ts))
}

/// The part of Ts that [`tolerance`] never exceeds.
fn tolerance_of_period(ts: f64) -> f64 {
    1e-3 * ts
}

/// [`tolerance`] given [`tolerance_of_period`], which the cache keeps.
fn tolerance_within(t: f64, of_ts: f64) -> f64 {
    (1e-9 * t.abs().max(1.0)).min(of_ts)
}

/// The largest n with n·Ts <= t (within the tolerance); `None` when it would be more than
/// [`MAX_SAMPLE_INDEX`] (or t is not finite): instants that far out are not exact floats. The
/// estimate multiplies by 1/Ts; the correction below makes the result exact either way.
fn last_at_or_before(t: f64, ts: f64, inverse_ts: f64) -> Option<i64> {
    let limit = t + tolerance(t, ts);
    let quotient = limit * inverse_ts;
    // One compare refuses NaN, infinities and indices beyond exact floats.
    let exact = quotient.abs() <= MAX_SAMPLE_INDEX;
    if !exact {
        return None;
    }
    // The float quotient can be off by one either way (and truncation rounds negative
    // quotients up): settle it against the instants.
    let mut n = quotient as i64;
    while (n as f64) * ts > limit {
        n -= 1;
    }
    while ((n + 1) as f64) * ts <= limit {
        n += 1;
    }
    Some(n)
}

/// Within this the neighbouring instants are far inside [`MAX_SAMPLE_INDEX`], so the quick
/// answer can never accept what `last_at_or_before` would refuse.
const FAST_COUNT_LIMIT: i64 = (MAX_SAMPLE_INDEX as i64) / 2;

/// Sample indices beyond this are not exact in a float (2^52), so instants would blur.
pub const MAX_SAMPLE_INDEX: f64 = 4_503_599_627_370_496.0;

/// Most samples one step may compute while OP varies (about a second of work); a held OP
/// reaches a fixed point and costs nothing however long the step.
pub const MAX_VARYING_SAMPLES_PER_STEP: i64 = 100_000_000;

/// The sample indices n with t < n·Ts <= t + h; `None` when t or t + h lies more than
/// [`MAX_SAMPLE_INDEX`] sample periods from 0.
pub fn samples_in(t: f64, h: f64, ts: f64) -> Option<Range<i64>> {
    SampleCache::default().samples(t, t + h, ts)
}

/// What the last step or event left for the next one: 1/Ts, the time it sampled up to, the
/// first sample index after that time, and the instants at and after that index: the likely
/// answer for the next step, which starts where the last one ended. A cache, not state: it
/// depends on nothing but Ts and that time, and every answer is checked against them (or
/// computed afresh); the instance keeps it beside its state, so saved states never hold it.
#[derive(Clone, Copy, Debug)]
pub struct SampleCache {
    ts: f64,
    inverse_ts: f64,
    /// [`tolerance_of_period`] of Ts.
    of_ts: f64,
    next: i64,
    /// The time `next` is the first index after; NaN (which equals no time) when there is
    /// none, or `next` is too far out for the quick answer.
    continues_from: f64,
    /// `next as f64 * ts` and `(next + 1) as f64 * ts`, the expressions the general answer
    /// compares with.
    at_next: f64,
    at_following: f64,
}

impl Default for SampleCache {
    fn default() -> Self {
        Self::for_period(0.0)
    }
}

impl SampleCache {
    fn for_period(ts: f64) -> Self {
        let mut cache = SampleCache {
            ts,
            inverse_ts: 1.0 / ts,
            of_ts: tolerance_of_period(ts),
            next: 0,
            continues_from: f64::NAN,
            at_next: f64::NAN,
            at_following: f64::NAN,
        };
        cache.go_on_from(0, f64::NAN);
        cache
    }

    /// Records `next` as the first index after `time`, where the last step ended.
    fn go_on_from(&mut self, next: i64, time: f64) {
        self.next = next;
        if (-FAST_COUNT_LIMIT..FAST_COUNT_LIMIT).contains(&next) {
            self.continues_from = time;
            self.at_next = next as f64 * self.ts;
            self.at_following = (next + 1) as f64 * self.ts;
        } else {
            self.continues_from = f64::NAN;
        }
    }

    /// The sample indices n with from < n·Ts <= to (within the tolerance); `None` beyond
    /// [`MAX_SAMPLE_INDEX`].
    #[inline]
    pub fn samples(&mut self, from: f64, to: f64, ts: f64) -> Option<Range<i64>> {
        match self.going_on(from, to, ts) {
            Some(Some(n)) => Some(n..n + 1),
            Some(None) => Some(self.next..self.next),
            None => self.counted_afresh(from, to, ts),
        }
    }

    /// [`Self::samples`] for any other step (a jump, several instants, another Ts).
    #[inline(never)]
    fn counted_afresh(&mut self, from: f64, to: f64, ts: f64) -> Option<Range<i64>> {
        if self.ts != ts {
            *self = SampleCache::for_period(ts);
        }
        let first = last_at_or_before(from, ts, self.inverse_ts)? + 1;
        let last = last_at_or_before(to, ts, self.inverse_ts)?;
        if last < first {
            // An empty range from later to earlier (no step has it): no quick answer after it.
            self.go_on_from(first, f64::NAN);
            return Some(first..first);
        }
        self.go_on_from(last + 1, to);
        Some(first..last + 1)
    }

    /// [`Self::samples`] for a step that starts exactly where the last one ended, in the same
    /// period, and reaches at most one instant further: `Some` of the index of the instant it
    /// holds, if any; `None` for any other step (nothing changes then). Exact: the step's
    /// first instant is the last one's `next`, and these compares of its end (with its
    /// tolerance) with the instants are the ones that settle the general answer.
    #[inline]
    fn going_on(&mut self, from: f64, to: f64, ts: f64) -> Option<Option<i64>> {
        if self.ts != ts || from != self.continues_from {
            return None;
        }
        let limit = to + tolerance_within(to, self.of_ts);
        if limit < self.at_next {
            // Going on from `to` keeps `next` only for a step that ends after it starts (the
            // general answer settles one that goes back).
            if to < self.continues_from {
                return None;
            }
            self.continues_from = to;
            return Some(None);
        }
        // Beyond 2^51 instants the general answer counts it, and leaves no quick one.
        if limit < self.at_following && self.next + 1 < FAST_COUNT_LIMIT {
            // The instants around the next index are known but one.
            let next = self.next;
            self.next = next + 1;
            self.continues_from = to;
            self.at_next = self.at_following;
            self.at_following = (next + 2) as f64 * self.ts;
            return Some(Some(next));
        }
        None
    }

    /// The first instant after the time the last [`Self::samples`] ended at (Model Exchange's
    /// next time event).
    pub fn next_instant(&self) -> f64 {
        self.next as f64 * self.ts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cache_gives_what_samples_in_gives_over_drifting_uneven_steps() {
        let mut cache = SampleCache::default();
        let (mut t, ts) = (0.0, 0.01);
        for k in 0..20_000 {
            let h = [0.001, 0.03, 0.05, 0.02, 0.01, 0.0049][k % 6];
            assert_eq!(
                cache.samples(t, t + h, ts),
                samples_in(t, h, ts),
                "step {k} at t = {t}"
            );
            t += h;
        }
        // A jump elsewhere (a restored state) is recomputed, not continued.
        assert_eq!(cache.samples(0.5, 0.52, ts), samples_in(0.5, 0.02, ts));
        assert_eq!(cache.samples(0.0, 0.01, 0.02), samples_in(0.0, 0.01, 0.02));
    }

    /// The indices n with from < n·Ts <= to, by looking at every index near them.
    fn by_inspection(from: f64, to: f64, ts: f64) -> Vec<i64> {
        let on_or_before = |t: f64, n: i64| n as f64 * ts <= t + tolerance(t, ts);
        let around = (from / ts) as i64 - 3..=(to / ts) as i64 + 3;
        around
            .filter(|&n| !on_or_before(from, n) && on_or_before(to, n))
            .collect()
    }

    #[test]
    fn the_cache_finds_the_instants_inspection_finds_whether_steps_go_on_or_jump() {
        let mut cache = SampleCache::default();
        let (mut t, ts) = (0.0, 0.01);
        for k in 0..30_000 {
            let h = [
                0.01,
                0.01,
                0.001,
                0.0099999,
                0.01 - 1.5e-9,
                0.03,
                0.005,
                0.005,
            ][k % 8];
            // Some steps start a rounding error, a tolerance or a jump away from the last end.
            let from = match k % 7 {
                3 => t + 1e-15,
                // Within the tolerance of an instant the last step ended just short of.
                4 => t + 0.9e-9,
                5 => t - 1e-15,
                6 if k % 700 == 6 => t + 0.013,
                _ => t,
            };
            let expected = by_inspection(from, from + h, ts);
            let found: Vec<i64> = cache.samples(from, from + h, ts).expect("near").collect();
            assert_eq!(found, expected, "step {k} from {from} by {h}");
            t = from + h;
        }
    }

    #[test]
    fn the_next_event_is_the_next_instant() {
        let next_after = |t: f64| {
            let mut cache = SampleCache::default();
            cache.samples(0.0, t, 0.01).expect("exact instants");
            cache.next_instant()
        };
        assert_eq!(next_after(0.0), 0.01);
        assert_eq!(next_after(0.01), 0.02);
        // A time a rounding error short of an instant counts as on it.
        assert_eq!(next_after(0.1 + 0.2 - 0.3 + 0.03 - 1e-15), 0.04);
        assert_eq!(next_after(0.005), 0.01);
    }

    #[test]
    fn a_step_holds_the_instants_after_its_start_up_to_its_end() {
        assert_eq!(samples_in(0.0, 0.01, 0.01), Some(1..2));
        assert_eq!(samples_in(0.0, 0.1, 0.01), Some(1..11));
        assert_eq!(
            samples_in(0.0, 0.005, 0.01),
            Some(1..1),
            "no instant in (0, 0.005]"
        );
        assert_eq!(samples_in(0.005, 0.005, 0.01), Some(1..2));
        assert_eq!(
            samples_in(0.0, 0.025, 0.01),
            Some(1..3),
            "a step that is not a multiple"
        );
        assert_eq!(samples_in(0.025, 0.01, 0.01), Some(3..4));
    }

    #[test]
    fn rounding_in_the_masters_time_does_not_move_an_instant() {
        // 0.1 added up ten times is 0.9999999999999999, 0.3 / 0.1 is 2.9999999999999996.
        let t: f64 = (0..10).map(|_| 0.1).sum();
        assert_eq!(samples_in(t, 0.1, 0.1), Some(11..12));
        assert_eq!(samples_in(0.0, 0.3, 0.1), Some(1..4));
        assert_eq!(samples_in(0.3, 0.1, 0.1), Some(4..5));
        let mut t = 0.0;
        let mut taken = 0;
        for _ in 0..1000 {
            taken += samples_in(t, 0.001, 0.01).map_or(0, Iterator::count);
            t += 0.001;
        }
        assert_eq!(taken, 100, "one sample every ten steps of a thousandth");
    }

    /// A master's t may be up to the time tolerance before the FMU's time, so a tiny step can
    /// end before the time the last one ended at. The quick answer declines it (going on from
    /// its end would keep an index the end is not after), and the general one has it hold
    /// nothing and counts the step after it afresh.
    #[test]
    fn a_step_that_ends_before_the_last_one_ended_is_counted_afresh() {
        let (ts, from) = (0.01, 0.1);
        let mut cache = SampleCache::default();
        assert_eq!(cache.samples(0.0, from, ts), Some(1..11));
        let to = from - 1e-13;
        assert_eq!(cache.going_on(from, to, ts), None, "declined");
        assert_eq!(cache.samples(from, to, ts), Some(11..11), "holds nothing");
        assert_eq!(cache.going_on(to, 0.11, ts), None, "not continued");
        assert_eq!(cache.samples(to, 0.11, ts), Some(11..12));
        assert_eq!(cache.going_on(0.11, 0.12, ts), Some(Some(12)));
    }

    #[test]
    fn an_hour_is_counted_not_walked() {
        assert_eq!(
            samples_in(0.0, 3600.0, 0.01).map(Iterator::count),
            Some(360_000)
        );
    }

    #[test]
    fn instants_beyond_exact_floats_are_refused() {
        assert_eq!(samples_in(0.0, 1e300, 1.0), None);
        assert_eq!(samples_in(0.0, 1e20, 0.01), None);
        assert_eq!(samples_in(-1e300, 1.0, 1.0), None);
        assert!(samples_in(0.0, 1e12, 1.0).is_some());
    }
}
