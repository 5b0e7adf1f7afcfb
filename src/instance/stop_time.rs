//! The experiment's stop time, with the latest step end it admits worked out once.

use super::time_tolerance;

/// The stop time the master gave, if any, and the latest end a step may have: the stop time
/// within the time tolerance, or the largest float when there is none. So one compare of a
/// step's end refuses an end past the stop time, an infinite end and a NaN one alike (the
/// refusal then says which), and no step works out the stop time's tolerance again.
#[derive(Clone, Copy, Debug)]
pub struct StopTime {
    stop: Option<f64>,
    latest_end: f64,
}

impl PartialEq for StopTime {
    /// The latest end follows from the stop time.
    fn eq(&self, other: &Self) -> bool {
        self.stop == other.stop
    }
}

impl StopTime {
    /// `stop` is finite (the experiment and the saved state are checked for that).
    pub fn new(stop: Option<f64>) -> Self {
        let latest_end = match stop {
            // At most the largest float: near it the tolerance overflows, and an infinite
            // end must still be refused.
            Some(stop) => (stop + time_tolerance(stop)).min(f64::MAX),
            None => f64::MAX,
        };
        Self { stop, latest_end }
    }

    pub fn get(&self) -> Option<f64> {
        self.stop
    }

    /// A finite end no later than the stop time (within its tolerance); false for NaN.
    pub fn admits(&self, end: f64) -> bool {
        end <= self.latest_end
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_end_is_admitted_up_to_the_stop_time_within_its_tolerance_and_never_if_not_finite() {
        let stop = StopTime::new(Some(10.0));
        assert!(stop.admits(10.0));
        assert!(stop.admits(10.0 + 0.9e-8));
        assert!(!stop.admits(10.0 + 1.1e-8));
        assert!(stop.admits(-1e300));
        for bad in [f64::INFINITY, f64::NAN, f64::NEG_INFINITY.abs()] {
            assert!(!stop.admits(bad));
        }
        let none = StopTime::new(None);
        assert!(none.admits(f64::MAX));
        assert!(!none.admits(f64::INFINITY) && !none.admits(f64::NAN));
        // Near the largest float the tolerance overflows: infinity is still refused.
        let far = StopTime::new(Some(f64::MAX));
        assert!(far.admits(f64::MAX) && !far.admits(f64::INFINITY));
        // Below 1 the tolerance is absolute: 1e-9.
        let early = StopTime::new(Some(0.5));
        assert!(early.admits(0.5 + 0.9e-9) && !early.admits(0.5 + 1.1e-9));
    }
}
