//! FMI 3.0 getters and setters. The valve's variables are Float64 (OP, MV, fs, fd, Ts, and
//! time), Int32 (model) and Boolean (stuck), all scalars: `nValues` must equal
//! `nValueReferences`. The other types have no variables, so only an empty call succeeds.

use fmi_sys::fmi3::{
    fmi3Binary, fmi3Boolean, fmi3Clock, fmi3Float32, fmi3Float64, fmi3Instance, fmi3Int8,
    fmi3Int16, fmi3Int32, fmi3Int64, fmi3Status, fmi3Status_fmi3OK, fmi3String, fmi3UInt8,
    fmi3UInt16, fmi3UInt32, fmi3UInt64, fmi3ValueReference,
};

use super::calls;
use crate::ffi::guard::outside_the_table;
use crate::ffi::values::{self, Arrays};
use crate::instance::Instance;
use crate::instance::refusal::{CallResult, Refusal};
use crate::interface::variables::vr;

/// The FMI 3.0 Float64 setter: the Reals, and time, which is not settable. Time is not in the
/// instance's setters, so setting it is refused there as an unknown reference; only then is the
/// refusal told more exactly (on the failing path alone, so a good call pays nothing for it).
fn set_float64s(instance: &mut Instance, vrs: &[u32], values: &[f64]) -> CallResult<()> {
    instance
        .set_reals(vrs, values)
        .map_err(|refusal| match refusal {
            Refusal::UnknownReference { vr: vr::TIME, .. } => Refusal::IndependentSet,
            other => other,
        })
}

/// The FMI 3.0 get (`*mut`) or set (`*const`) entry point of one type: the arrays as the C
/// call gives them, then the instance's accessor.
macro_rules! values_entry {
    ($name:ident, $direction:ident, $values:ty, $call:expr, $access:expr) => {
        /// # Safety
        /// Arrays of the given lengths, or NULL when they are 0.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            values: $values,
            n_values: usize,
        ) -> fmi3Status {
            let arrays = Arrays {
                vr: value_references,
                nvr: n_value_references,
                value: values,
                values: n_values,
                null: "valueReferences or values",
            };
            values::$direction(instance, $call, arrays, $access)
        }
    };
}

values_entry!(
    fmi3GetFloat64,
    get,
    *mut fmi3Float64,
    &calls::GET_FLOAT64,
    Instance::get_reals_and_time
);
values_entry!(
    fmi3SetFloat64,
    set,
    *const fmi3Float64,
    &calls::SET_FLOAT64,
    set_float64s
);
values_entry!(
    fmi3GetInt32,
    get,
    *mut fmi3Int32,
    &calls::GET_INT32,
    Instance::get_integers
);
values_entry!(
    fmi3SetInt32,
    set,
    *const fmi3Int32,
    &calls::SET_INT32,
    Instance::set_integers
);
values_entry!(
    fmi3GetBoolean,
    get,
    *mut fmi3Boolean,
    &calls::GET_BOOLEAN,
    Instance::get_booleans
);
values_entry!(
    fmi3SetBoolean,
    set,
    *const fmi3Boolean,
    &calls::SET_BOOLEAN,
    Instance::set_booleans
);

fn no_variables(
    instance: fmi3Instance,
    function: &'static str,
    type_name: &'static str,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
) -> fmi3Status {
    outside_the_table(instance, function, |_| {
        if n_value_references == 0 {
            return Ok(fmi3Status_fmi3OK);
        }
        // SAFETY: the master passes an array of n_value_references >= 1 elements, or NULL.
        match unsafe { value_references.as_ref() } {
            Some(&vr) => Err(Refusal::NoVariablesOfType { vr, type_name }),
            None => Err(Refusal::NullArgument {
                what: "valueReferences",
            }),
        }
    })
}

/// Generates the get and set of a type the valve has no variables of.
macro_rules! none_of_type {
    ($get:ident, $set:ident, $c_type:ty, $type_name:literal) => {
        /// # Safety
        /// `instance` is NULL or an instance of this FMU; the values are not touched.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            _values: *mut $c_type,
            _n_values: usize,
        ) -> fmi3Status {
            no_variables(
                instance,
                stringify!($get),
                $type_name,
                value_references,
                n_value_references,
            )
        }

        /// # Safety
        /// `instance` is NULL or an instance of this FMU; the values are not touched.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            _values: *const $c_type,
            _n_values: usize,
        ) -> fmi3Status {
            no_variables(
                instance,
                stringify!($set),
                $type_name,
                value_references,
                n_value_references,
            )
        }
    };
}

none_of_type!(fmi3GetFloat32, fmi3SetFloat32, fmi3Float32, "Float32");
none_of_type!(fmi3GetInt8, fmi3SetInt8, fmi3Int8, "Int8");
none_of_type!(fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8, "UInt8");
none_of_type!(fmi3GetInt16, fmi3SetInt16, fmi3Int16, "Int16");
none_of_type!(fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16, "UInt16");
none_of_type!(fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32, "UInt32");
none_of_type!(fmi3GetInt64, fmi3SetInt64, fmi3Int64, "Int64");
none_of_type!(fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64, "UInt64");
none_of_type!(fmi3GetString, fmi3SetString, fmi3String, "String");

/// # Safety
/// `instance` is NULL or an instance of this FMU; the arrays are not touched.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    no_variables(
        instance,
        "fmi3GetBinary",
        "Binary",
        value_references,
        n_value_references,
    )
}

/// # Safety
/// `instance` is NULL or an instance of this FMU; the arrays are not touched.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    no_variables(
        instance,
        "fmi3SetBinary",
        "Binary",
        value_references,
        n_value_references,
    )
}

/// # Safety
/// `instance` is NULL or an instance of this FMU; the values are not touched.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    no_variables(
        instance,
        "fmi3GetClock",
        "Clock",
        value_references,
        n_value_references,
    )
}

/// # Safety
/// `instance` is NULL or an instance of this FMU; the values are not touched.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    no_variables(
        instance,
        "fmi3SetClock",
        "Clock",
        value_references,
        n_value_references,
    )
}
