//! The bodies that FMI 2.0 and FMI 3.0 share word for word (the mode changes, the master's
//! time, the absent continuous states): each version's entry point passes its own row of its
//! own table, so neither calls the other's exports.

use fmi_sys::fmi2::{fmi2Component, fmi2Status};

use crate::ffi::calls::Function;
use crate::ffi::guard::guard;

/// Checks every parameter and puts the valve at rest; logs the initialised valve when the
/// master asked for events.
pub fn exit_initialization_mode(c: fmi2Component, function: &'static Function) -> fmi2Status {
    guard(c, function, |component| {
        let result = component.instance.exit_initialization_mode();
        if result.is_ok()
            && component.logger.events_enabled()
            && let Some(running) = component.instance.running()
        {
            component.logger.event(&format!(
                "initialised: model {}, fs = {}, fd = {}, Ts = {} s, valve at rest at MV = {}",
                running.valve().kind().name(),
                running.friction.fs(),
                running.friction.fd(),
                component.instance.ts(),
                running.output().mv
            ));
        }
        component.status(result)
    })
}

pub fn terminate(c: fmi2Component, function: &'static Function) -> fmi2Status {
    guard(c, function, |component| {
        component.instance.terminate();
        component.status(Ok(()))
    })
}

pub fn reset(c: fmi2Component, function: &'static Function) -> fmi2Status {
    guard(c, function, |component| {
        component.instance.reset();
        component.status(Ok(()))
    })
}

pub fn enter_event_mode(c: fmi2Component, function: &'static Function) -> fmi2Status {
    guard(c, function, |component| {
        component.instance.enter_event_mode();
        component.status(Ok(()))
    })
}

pub fn enter_continuous_time_mode(c: fmi2Component, function: &'static Function) -> fmi2Status {
    guard(c, function, |component| {
        component.instance.enter_continuous_time_mode();
        component.status(Ok(()))
    })
}

pub fn set_time(c: fmi2Component, function: &'static Function, time: f64) -> fmi2Status {
    guard(c, function, |component| {
        let result = component.instance.set_time(time);
        component.status(result)
    })
}

/// The Model Exchange functions on continuous states and event indicators, of which the valve
/// has none: only zero elements, and the array is never touched.
pub fn no_continuous_states(c: fmi2Component, function: &'static Function, n: usize) -> fmi2Status {
    guard(c, function, |component| {
        let result = component.instance.no_continuous_states(n);
        component.status(result)
    })
}

/// Generates an entry point of [`no_continuous_states`] for a version's C types.
macro_rules! no_states {
    ($name:ident, $function:expr, $pointer:ty) => {
        /// # Safety
        /// `c` is NULL or an instance of this FMU; the array is not touched.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: ::fmi_sys::fmi2::fmi2Component,
            _values: $pointer,
            n: usize,
        ) -> ::fmi_sys::fmi2::fmi2Status {
            $crate::ffi::lifecycle::no_continuous_states(c, &$function, n)
        }
    };
}
pub(crate) use no_states;
