//! The FMI 3.0 functions of features the valve does not have (clocks, configuration mode,
//! dependencies at run time, derivatives, Scheduled Execution, CS Event Mode's discrete-state
//! evaluation): each returns fmi3Error with a message that names it and says why.

use fmi_sys::fmi3::{
    fmi3DependencyKind, fmi3Float64, fmi3Instance, fmi3IntervalQualifier, fmi3Status, fmi3UInt64,
    fmi3ValueReference,
};

use crate::ffi::guard::unsupported_call;

const NO_CLOCKS: &str = "StictionValve has no clocks (its samples are time events)";

/// Generates an unsupported function with the given arguments.
macro_rules! unsupported {
    ($name:ident ( $($arg:ident : $t:ty),* ), $why:expr) => {
        /// # Safety
        /// `instance` is NULL or an instance of this FMU; nothing else is read.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            $(let _ = $arg;)*
            unsupported_call(instance, stringify!($name), $why)
        }
    };
}

unsupported!(
    fmi3GetNumberOfVariableDependencies(
        _value_reference: fmi3ValueReference,
        _n_dependencies: *mut usize
    ),
    "providesPerElementDependencies is false: the dependencies are those in the modelDescription"
);
unsupported!(
    fmi3GetVariableDependencies(
        _dependent: fmi3ValueReference,
        _element_indices_of_dependent: *mut usize,
        _independents: *mut fmi3ValueReference,
        _element_indices_of_independents: *mut usize,
        _dependency_kinds: *mut fmi3DependencyKind,
        _n_dependencies: usize
    ),
    "providesPerElementDependencies is false: the dependencies are those in the modelDescription"
);
unsupported!(
    fmi3GetDirectionalDerivative(
        _unknowns: *const fmi3ValueReference,
        _n_unknowns: usize,
        _knowns: *const fmi3ValueReference,
        _n_knowns: usize,
        _seed: *const fmi3Float64,
        _n_seed: usize,
        _sensitivity: *mut fmi3Float64,
        _n_sensitivity: usize
    ),
    "providesDirectionalDerivatives is false (MV has no feedthrough)"
);
unsupported!(
    fmi3GetAdjointDerivative(
        _unknowns: *const fmi3ValueReference,
        _n_unknowns: usize,
        _knowns: *const fmi3ValueReference,
        _n_knowns: usize,
        _seed: *const fmi3Float64,
        _n_seed: usize,
        _sensitivity: *mut fmi3Float64,
        _n_sensitivity: usize
    ),
    "providesAdjointDerivatives is false (MV has no feedthrough)"
);
unsupported!(
    fmi3EnterConfigurationMode(),
    "StictionValve has no structural parameters"
);
unsupported!(
    fmi3ExitConfigurationMode(),
    "StictionValve has no structural parameters"
);
unsupported!(
    fmi3GetIntervalDecimal(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _intervals: *mut fmi3Float64,
        _qualifiers: *mut fmi3IntervalQualifier
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3GetIntervalFraction(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _counters: *mut fmi3UInt64,
        _resolutions: *mut fmi3UInt64,
        _qualifiers: *mut fmi3IntervalQualifier
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3GetShiftDecimal(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _shifts: *mut fmi3Float64
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3GetShiftFraction(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _counters: *mut fmi3UInt64,
        _resolutions: *mut fmi3UInt64
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3SetIntervalDecimal(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _intervals: *const fmi3Float64
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3SetIntervalFraction(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _counters: *const fmi3UInt64,
        _resolutions: *const fmi3UInt64
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3SetShiftDecimal(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _shifts: *const fmi3Float64
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3SetShiftFraction(
        _value_references: *const fmi3ValueReference,
        _n_value_references: usize,
        _counters: *const fmi3UInt64,
        _resolutions: *const fmi3UInt64
    ),
    NO_CLOCKS
);
unsupported!(
    fmi3EvaluateDiscreteStates(),
    "providesEvaluateDiscreteStates is false (no Co-Simulation Event Mode)"
);
unsupported!(
    fmi3ActivateModelPartition(
        _clock_reference: fmi3ValueReference,
        _activation_time: fmi3Float64
    ),
    "Scheduled Execution is not an interface of this FMU"
);
