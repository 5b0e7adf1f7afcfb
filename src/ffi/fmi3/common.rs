//! The FMI 3.0 functions common to both interfaces: instantiation, logging, the modes, and the
//! FMU state (shared with FMI 2.0, whose C types are the same pointers).

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi3::{
    fmi3Boolean, fmi3Byte, fmi3FMUState, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment,
    fmi3IntermediateUpdateCallback, fmi3LogMessageCallback, fmi3Status, fmi3Status_fmi3OK,
    fmi3String, fmi3ValueReference,
};

use super::calls;
use crate::ffi::fmu_states as states;
use crate::ffi::guard::{Component, guard, slice};
use crate::ffi::lifecycle;
use crate::ffi::logger::{Callback, Logger};
use crate::instance::Instance;
use crate::instance::modes::Interface;
use crate::instance::refusal::Refusal;
use crate::interface::variables;

/// A C string argument as text; `None` for NULL.
///
/// # Safety
/// A non-null `s` must be NUL-terminated.
unsafe fn text(s: fmi3String) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated as the FMI standard requires.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// What both instantiate functions check: a name, the token; the instance or NULL (after a
/// message to the master's logger, when it gave one).
///
/// # Safety
/// Strings NULL or NUL-terminated; `log_message` NULL or a valid callback.
unsafe fn instantiate(
    interface: Interface,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    refusal: Option<&'static str>,
) -> fmi3Instance {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NULL or NUL-terminated strings.
        let (name, token) = unsafe { (text(instance_name), text(instantiation_token)) };
        let logger = Logger::new(
            Callback::Fmi3 {
                logger: log_message,
                environment,
            },
            logging_on,
        );
        let refuse = |message: String| {
            logger.error(&format!("{}: {message}", calls::INSTANTIATE.name));
            if let Some(outbox) = logger.outbox() {
                outbox.deliver();
            }
            std::ptr::null_mut()
        };
        if name.as_deref().is_none_or(str::is_empty) {
            return refuse("instanceName is NULL or empty".into());
        }
        if let Some(why) = refusal {
            return refuse(why.into());
        }
        let expected = variables::guid();
        match token {
            Some(t) if t == expected => Component::into_raw(
                Instance::for_interface(interface),
                logger,
                &calls::INSTANTIATE,
            ),
            Some(t) => refuse(format!(
                "instantiationToken {t} does not match this FMU's {expected}: the \
                 modelDescription.xml is not this binary's"
            )),
            None => refuse("instantiationToken is NULL".into()),
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// Arguments as the FMI 3.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: as the master passes them.
    unsafe {
        instantiate(
            Interface::ModelExchange,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
            None,
        )
    }
}

/// # Safety
/// Arguments as the FMI 3.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // The valve never returns early and has nothing to say between its sample instants.
    let refusal = if event_mode_used {
        Some(
            "eventModeUsed is true, but this FMU has no Co-Simulation Event Mode (hasEventMode = false)",
        )
    } else if n_required_intermediate_variables > 0 {
        Some(
            "requiredIntermediateVariables is not empty, but this FMU provides no intermediate \
             update (providesIntermediateUpdate = false)",
        )
    } else {
        None
    };
    // SAFETY: as the master passes them.
    unsafe {
        instantiate(
            Interface::CoSimulation,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
            refusal,
        )
    }
}

/// Scheduled Execution is not an interface of this FMU: NULL, and a message when there is a
/// logger to take it.
///
/// # Safety
/// Arguments as the FMI 3.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi_sys::fmi3::fmi3ClockUpdateCallback,
    _lock_preemption: fmi_sys::fmi3::fmi3LockPreemptionCallback,
    _unlock_preemption: fmi_sys::fmi3::fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    // SAFETY: as the master passes them.
    unsafe {
        instantiate(
            Interface::CoSimulation,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
            Some(
                "Scheduled Execution is not an interface of this FMU (Co-Simulation and Model Exchange are)",
            ),
        )
    }
}

/// # Safety
/// `instance` is NULL or an instance from an fmi3Instantiate function, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: NULL or an instance of this FMU.
    if unsafe { Component::from_raw(instance) }.is_some() {
        // SAFETY: checked live above; the master does not use it after this call.
        let _ = catch_unwind(|| unsafe { Component::free(instance) });
    }
}

/// # Safety
/// Arguments as the FMI 3.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    guard(instance, &calls::SET_DEBUG_LOGGING, |component| {
        // SAFETY: an array of n_categories strings, or NULL.
        let Some(raw) = (unsafe { slice(categories, n_categories) }) else {
            return component.refused(Refusal::NullArgument { what: "categories" });
        };
        // SAFETY: each entry is NULL or NUL-terminated.
        let names: Option<Vec<String>> = raw.iter().map(|&s| unsafe { text(s) }).collect();
        let Some(names) = names else {
            return component.refused(Refusal::NullArgument {
                what: "a category name",
            });
        };
        match component.logger.set_categories(logging_on, &names) {
            Ok(()) => fmi3Status_fmi3OK,
            Err(e) => component.fail(&e),
        }
    })
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    guard(instance, &calls::ENTER_INITIALIZATION_MODE, |component| {
        let stop = stop_time_defined.then_some(stop_time);
        let result = component
            .instance
            .enter_initialization_mode_at(start_time, stop);
        component.status(result)
    })
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    lifecycle::exit_initialization_mode(instance, &calls::EXIT_INITIALIZATION_MODE)
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    lifecycle::enter_event_mode(instance, &calls::ENTER_EVENT_MODE)
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    lifecycle::terminate(instance, &calls::TERMINATE)
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    lifecycle::reset(instance, &calls::RESET)
}

/// # Safety
/// `state` points to the master's `fmi3FMUState` variable (NULL or a state of this instance).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as promised by the master.
    unsafe { states::get(instance, &calls::GET_FMU_STATE, state) }
}

/// # Safety
/// `state` is NULL or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as promised by the master.
    unsafe { states::set(instance, &calls::SET_FMU_STATE, state) }
}

/// # Safety
/// `state` points to the master's `fmi3FMUState` variable (NULL or a state of this instance).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as promised by the master.
    unsafe { states::free(instance, &calls::FREE_FMU_STATE, state) }
}

/// # Safety
/// `state` is a state of this FMU; `size` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: as promised by the master.
    unsafe { states::serialized_size(instance, &calls::SERIALIZED_FMU_STATE_SIZE, state, size) }
}

/// # Safety
/// `state` is a state of this FMU; `bytes` has room for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: as promised by the master.
    unsafe { states::serialize(instance, &calls::SERIALIZE_FMU_STATE, state, bytes, size) }
}

/// # Safety
/// `bytes` holds `size` readable bytes; `state` points to the master's `fmi3FMUState` variable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as promised by the master.
    unsafe { states::deserialize(instance, &calls::DESERIALIZE_FMU_STATE, bytes, size, state) }
}
