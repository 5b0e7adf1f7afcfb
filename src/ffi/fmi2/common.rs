//! The 34 functions of the FMI 2.0 common and Co-Simulation API.

use std::ffi::{CStr, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2Status_fmi2OK, fmi2String, fmi2Type, fmi2Type_fmi2CoSimulation,
    fmi2Type_fmi2ModelExchange, fmi2ValueReference,
};

use super::calls;
use crate::ffi::fmu_states as states;
use crate::ffi::guard::{Component, guard, null_argument, slice};
use crate::ffi::lifecycle;
use crate::ffi::logger::{Callback, Logger, c_string};
use crate::ffi::values::{self, Arrays};
use crate::instance::Instance;
use crate::instance::modes::Interface;
use crate::instance::refusal::CallResult;
use crate::interface::variables::{self, FMI_VERSION};

/// A C string argument as text; `None` for NULL.
///
/// # Safety
/// A non-null `s` must be NUL-terminated.
unsafe fn text(s: fmi2String) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated as the FMI standard requires.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    const _: () = assert!(FMI_VERSION.len() == 3);
    c"2.0".as_ptr()
}

/// # Safety
/// Arguments as the FMI 2.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    _fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master passes NULL or a valid callback struct.
        let functions = unsafe { functions.as_ref() };
        // SAFETY: NULL or NUL-terminated strings.
        let (name, guid) = unsafe { (text(instance_name), text(fmu_guid)) };
        let name_text = name.clone().unwrap_or_else(|| "StictionValve".into());
        let logger = Logger::new(
            Callback::Fmi2 {
                logger: functions.and_then(|f| f.logger),
                environment: functions.map_or(std::ptr::null_mut(), |f| f.componentEnvironment),
                instance_name: c_string(&name_text),
            },
            logging_on != 0,
        );
        let refuse = |message: String| {
            logger.error(&format!("{}: {message}", calls::INSTANTIATE.name));
            if let Some(outbox) = logger.outbox() {
                outbox.deliver();
            }
            std::ptr::null_mut()
        };
        if functions.is_none() {
            return std::ptr::null_mut();
        }
        if name.as_deref().is_none_or(str::is_empty) {
            return refuse("instanceName is NULL or empty".into());
        }
        let interface = match fmu_type {
            t if t == fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            t if t == fmi2Type_fmi2ModelExchange => Interface::ModelExchange,
            other => {
                return refuse(format!(
                    "fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ));
            }
        };
        let expected = variables::guid();
        match guid {
            Some(g) if g == expected => Component::into_raw(
                Instance::for_interface(interface),
                logger,
                &calls::INSTANTIATE,
            ),
            Some(g) => refuse(format!(
                "GUID {g} does not match this FMU's {expected}: the modelDescription.xml is not this binary's"
            )),
            None => refuse("fmuGUID is NULL".into()),
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or an instance from fmi2Instantiate that is not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: NULL or an instance of this FMU.
    if unsafe { Component::from_raw(c) }.is_some() {
        // SAFETY: checked live above; the master does not use it after this call.
        let _ = catch_unwind(|| unsafe { Component::free(c) });
    }
}

/// # Safety
/// Arguments as the FMI 2.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    guard(c, &calls::SET_DEBUG_LOGGING, |component| {
        // SAFETY: an array of n_categories strings, or NULL.
        let Some(raw) = (unsafe { slice(categories, n_categories) }) else {
            return null_argument(component, "categories");
        };
        // SAFETY: each entry is NULL or NUL-terminated.
        let names: Option<Vec<String>> = raw.iter().map(|&s| unsafe { text(s) }).collect();
        let Some(names) = names else {
            return null_argument(component, "a category name");
        };
        match component.logger.set_categories(logging_on != 0, &names) {
            Ok(()) => fmi2Status_fmi2OK,
            Err(e) => component.fail(&e),
        }
    })
}

/// # Safety
/// Arguments as the FMI 2.0 standard defines them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    guard(c, &calls::SETUP_EXPERIMENT, |component| {
        let stop = (stop_time_defined != 0).then_some(stop_time);
        let result = component.instance.setup_experiment(start_time, stop);
        component.status(result)
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    guard(c, &calls::ENTER_INITIALIZATION_MODE, |component| {
        let result = component.instance.enter_initialization_mode();
        component.status(result)
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    lifecycle::exit_initialization_mode(c, &calls::EXIT_INITIALIZATION_MODE)
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    lifecycle::terminate(c, &calls::TERMINATE)
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    lifecycle::reset(c, &calls::RESET)
}

/// The FMI 2.0 get (`*mut`) or set (`*const`) entry point of one type: the arrays as the C
/// call gives them (no copy: masters make these calls every step), then the instance's accessor.
macro_rules! values_entry {
    ($name:ident, $direction:ident, $values:ty, $call:expr, $access:expr) => {
        /// # Safety
        /// Arrays of `nvr` elements, or NULL when `nvr` is 0.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: $values,
        ) -> fmi2Status {
            let arrays = Arrays {
                vr,
                nvr,
                value,
                values: nvr,
                null: "vr or value",
            };
            values::$direction(c, $call, arrays, $access)
        }
    };
}

values_entry!(
    fmi2GetReal,
    get,
    *mut fmi2Real,
    &calls::GET_REAL,
    Instance::get_reals
);
values_entry!(
    fmi2SetReal,
    set,
    *const fmi2Real,
    &calls::SET_REAL,
    Instance::set_reals
);
values_entry!(
    fmi2GetInteger,
    get,
    *mut fmi2Integer,
    &calls::GET_INTEGER,
    Instance::get_integers
);
values_entry!(
    fmi2SetInteger,
    set,
    *const fmi2Integer,
    &calls::SET_INTEGER,
    Instance::set_integers
);
values_entry!(
    fmi2GetBoolean,
    get,
    *mut fmi2Boolean,
    &calls::GET_BOOLEAN,
    get_c_booleans
);
values_entry!(
    fmi2SetBoolean,
    set,
    *const fmi2Boolean,
    &calls::SET_BOOLEAN,
    set_c_booleans
);

/// fmi2Boolean is a C int; the instance speaks `bool`. Outputs are written only on success.
fn get_c_booleans(instance: &Instance, vrs: &[u32], out: &mut [fmi2Boolean]) -> CallResult<()> {
    let mut values = vec![false; out.len()];
    instance.get_booleans(vrs, &mut values)?;
    for (o, v) in out.iter_mut().zip(values) {
        *o = c_int::from(v);
    }
    Ok(())
}

fn set_c_booleans(instance: &mut Instance, vrs: &[u32], input: &[fmi2Boolean]) -> CallResult<()> {
    let values: Vec<bool> = input.iter().map(|&v| v != 0).collect();
    instance.set_booleans(vrs, &values)
}

/// The FMU has no String variables: only an empty request succeeds.
fn no_strings(component: &mut Component, vr: *const fmi2ValueReference, nvr: usize) -> fmi2Status {
    if nvr == 0 {
        return fmi2Status_fmi2OK;
    }
    let first = if vr.is_null() {
        "NULL".to_string()
    } else {
        // SAFETY: non-null, an array of nvr >= 1 elements.
        unsafe { *vr }.to_string()
    };
    component.fail(&format!(
        "unknown value reference {first}: StictionValve has no String variables"
    ))
}

/// # Safety
/// Arrays of `nvr` elements, or NULL when `nvr` is 0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    guard(c, &calls::GET_STRING, |component| {
        no_strings(component, vr, nvr)
    })
}

/// # Safety
/// Arrays of `nvr` elements, or NULL when `nvr` is 0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    guard(c, &calls::SET_STRING, |component| {
        no_strings(component, vr, nvr)
    })
}

/// # Safety
/// `state` points to the master's `fmi2FMUstate` variable (NULL or a state of this instance).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: as promised by the master.
    unsafe { states::get(c, &calls::GET_FMU_STATE, state) }
}

/// # Safety
/// `state` is NULL or a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: as promised by the master.
    unsafe { states::set(c, &calls::SET_FMU_STATE, state) }
}

/// # Safety
/// `state` points to the master's `fmi2FMUstate` variable (NULL or a state of this instance).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: as promised by the master.
    unsafe { states::free(c, &calls::FREE_FMU_STATE, state) }
}

/// # Safety
/// `state` is a state of this FMU; `size` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: as promised by the master.
    unsafe { states::serialized_size(c, &calls::SERIALIZED_FMU_STATE_SIZE, state, size) }
}

/// # Safety
/// `state` is a state of this FMU; `bytes` has room for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: as promised by the master.
    unsafe { states::serialize(c, &calls::SERIALIZE_FMU_STATE, state, bytes.cast(), size) }
}

/// # Safety
/// `bytes` holds `size` readable bytes; `state` points to the master's `fmi2FMUstate` variable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: as promised by the master.
    unsafe { states::deserialize(c, &calls::DESERIALIZE_FMU_STATE, bytes.cast(), size, state) }
}

pub(super) fn unsupported(component: &mut Component, why: &str) -> fmi2Status {
    component.fail(&format!("not supported: {why}"))
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    guard(c, &calls::GET_DIRECTIONAL_DERIVATIVE, |component| {
        unsupported(
            component,
            "providesDirectionalDerivative is false (MV has no feedthrough)",
        )
    })
}
