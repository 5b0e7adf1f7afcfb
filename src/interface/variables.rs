//! The table of the FMU's variables: the single source of truth for value references, names,
//! types and start values. `modelDescription.xml` is written from it, the instance reads its
//! defaults from it, and a test checks the generated XML against it.

use crate::model::{MODEL_CHOICES, ModelKind};

pub const MODEL_NAME: &str = "StictionValve";
pub const MODEL_IDENTIFIER: &str = "StictionValve";
pub const FMI_VERSION: &str = "2.0";

/// Value references, one number space for all types.
pub mod vr {
    pub const OP: u32 = 1;
    pub const MV: u32 = 2;
    pub const STUCK: u32 = 3;
    pub const FS: u32 = 4;
    pub const FD: u32 = 5;
    pub const MODEL: u32 = 6;
    pub const TS: u32 = 7;
    /// FMI 3.0 only: the independent variable, time.
    pub const TIME: u32 = 0;
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
    /// The independent variable, time: FMI 3.0 declares it, FMI 2.0 leaves it implicit.
    Independent,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Input => "input",
            Self::Output => "output",
            Self::Parameter => "parameter",
            Self::Independent => "independent",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Continuous,
    Discrete,
    Fixed,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Continuous => "continuous",
            Self::Discrete => "discrete",
            Self::Fixed => "fixed",
        }
    }
}

/// A start value, typed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub description: &'static str,
    pub unit: Option<&'static str>,
    pub start: Option<Start>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: what the value depends on during initialisation (none while stepping).
    pub initial_depends_on: &'static [u32],
}

impl Variable {
    pub fn is_output(&self) -> bool {
        self.causality == Causality::Output
    }
}

pub const PERCENT: &str = "%";
pub const SECOND: &str = "s";

pub const DEFAULT_FS: f64 = 32.22;
pub const DEFAULT_FD: f64 = 26.72;
pub const DEFAULT_MODEL: i32 = 1;
pub const DEFAULT_OP: f64 = 0.0;
/// The valve's sample period by default (SPEC section 1): results do not depend on the
/// master's step, and Model Exchange works with the defaults.
pub const DEFAULT_TS: f64 = 0.01;

/// In `<ModelVariables>` order; `index` in `<ModelStructure>` is the 1-based position here.
pub const VARIABLES: &[Variable] = &[
    Variable {
        name: "OP",
        vr: vr::OP,
        var_type: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        description: "Controller output: the commanded stem position",
        unit: Some(PERCENT),
        start: Some(Start::Real(DEFAULT_OP)),
        min: None,
        max: None,
        initial_depends_on: &[],
    },
    Variable {
        name: "MV",
        vr: vr::MV,
        var_type: VarType::Real,
        causality: Causality::Output,
        // Piecewise constant: it changes only at the valve's samples.
        variability: Variability::Discrete,
        description: "Actual stem position",
        unit: Some(PERCENT),
        start: None,
        min: None,
        max: None,
        // At rest after initialisation MV = clamp(OP); while stepping MV has no feedthrough.
        initial_depends_on: &[vr::OP],
    },
    Variable {
        name: "stuck",
        vr: vr::STUCK,
        var_type: VarType::Boolean,
        causality: Causality::Output,
        variability: Variability::Discrete,
        description: "True while the valve is sticking",
        unit: None,
        start: None,
        min: None,
        max: None,
        initial_depends_on: &[],
    },
    Variable {
        name: "fs",
        vr: vr::FS,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        description: "Static friction band (S + J)/2: S deadband plus stickband, J slip jump",
        unit: Some(PERCENT),
        start: Some(Start::Real(DEFAULT_FS)),
        min: Some(0.0),
        max: None,
        initial_depends_on: &[],
    },
    Variable {
        name: "fd",
        vr: vr::FD,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        description: "Dynamic friction band: (S - J)/2; |fd| <= fs, fd < 0 when J > S",
        unit: Some(PERCENT),
        start: Some(Start::Real(DEFAULT_FD)),
        min: None,
        max: None,
        initial_depends_on: &[],
    },
    Variable {
        name: "model",
        vr: vr::MODEL,
        var_type: VarType::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        description: MODEL_CHOICES,
        unit: None,
        start: Some(Start::Integer(DEFAULT_MODEL)),
        min: Some(1.0),
        // Codes 1..N (checked in the model table's tests).
        max: Some(ModelKind::ALL.len() as f64),
        initial_depends_on: &[],
    },
    Variable {
        name: "Ts",
        vr: vr::TS,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        description: "Sample period of the valve: it samples OP at the multiples of Ts (Model Exchange: time events; Co-Simulation: OP held, or in FMI 2.0 extrapolated with its input derivative), so MV does not depend on the master's step; 0 samples once per communication step (Co-Simulation only)",
        unit: Some(SECOND),
        start: Some(Start::Real(DEFAULT_TS)),
        min: Some(0.0),
        max: None,
        initial_depends_on: &[],
    },
];

/// Time, the independent variable. FMI 3.0 requires exactly one and it is read like any
/// variable there; FMI 2.0 has no such variable, so it stays out of the table the FMI 2.0
/// description and value references are made from (their indices are published).
pub const INDEPENDENT: Variable = Variable {
    name: "time",
    vr: vr::TIME,
    var_type: VarType::Real,
    causality: Causality::Independent,
    variability: Variability::Continuous,
    description: "Simulation time",
    unit: Some(SECOND),
    start: None,
    min: None,
    max: None,
    initial_depends_on: &[],
};

/// The units the table uses, each once, in order of first use.
/// Each unit's relation to SI, as `<BaseUnit>` declares it: the exponent of the second, and
/// the factor to the base unit. `%` is percent of the valve's travel: dimensionless, and
/// 1 % is 0.01 of the travel (factor 0.01, no exponent), so a tool that converts to SI reads
/// a fraction of the travel.
pub struct BaseUnit {
    pub s: Option<i32>,
    pub factor: Option<f64>,
}

/// The base unit of every unit the table uses (a test checks that none is missing).
pub fn base_unit(unit: &str) -> Option<BaseUnit> {
    match unit {
        "s" => Some(BaseUnit {
            s: Some(1),
            factor: None,
        }),
        "%" => Some(BaseUnit {
            s: None,
            factor: Some(0.01),
        }),
        _ => None,
    }
}

pub fn units() -> Vec<&'static str> {
    let mut units: Vec<&'static str> = Vec::new();
    for unit in VARIABLES.iter().filter_map(|v| v.unit) {
        if !units.contains(&unit) {
            units.push(unit);
        }
    }
    units
}

/// The variable with this value reference and type, if any.
pub fn find(vr: u32, var_type: VarType) -> Option<&'static Variable> {
    // Value references are 1, 2, ... in table order (a test checks), so this is a lookup:
    // masters call it for every value they set or get.
    let index = usize::try_from(vr).ok()?.checked_sub(1)?;
    VARIABLES
        .get(index)
        .filter(|v| v.vr == vr && v.var_type == var_type)
}

/// The 1-based `<ModelVariables>` index of a value reference.
pub fn index_of(vr: u32) -> Option<usize> {
    VARIABLES.iter().position(|v| v.vr == vr).map(|i| i + 1)
}

/// Log categories the FMU declares; `fmi2SetDebugLogging` switches them.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Valve events: break-away, sticking, initialisation",
    ),
    (
        "logStatusWarning",
        "Calls that return Warning (fmi2Warning, fmi3Warning)",
    ),
    (
        "logStatusError",
        "Calls that return Error (fmi2Error, fmi3Error)",
    ),
    (
        "logStatusFatal",
        "Calls that return Fatal (fmi2Fatal, fmi3Fatal)",
    ),
];

/// The GUID: a digest of everything a master depends on (identity, variables, categories), so
/// it changes exactly when the interface does. Computed once, since fmi2Instantiate compares
/// with it, and kept in a fixed array: a heap block held by a static would be lost each time a
/// master unloads the library.
pub fn guid() -> &'static str {
    static GUID: std::sync::OnceLock<[u8; GUID_LEN]> = std::sync::OnceLock::new();
    let text = GUID.get_or_init(|| {
        let mut bytes = [b'0'; GUID_LEN];
        bytes.copy_from_slice(compute_guid().as_bytes());
        bytes
    });
    // Braces, hex digits and dashes: always ASCII.
    std::str::from_utf8(text).unwrap_or_default()
}

/// "{8-4-4-4-12}" hex digits.
const GUID_LEN: usize = 38;

fn compute_guid() -> String {
    let mut text = format!("{FMI_VERSION}|{MODEL_NAME}|{MODEL_IDENTIFIER}");
    for v in VARIABLES {
        text.push_str(&format!(
            "|{}:{}:{:?}:{}:{}:{:?}:{:?}:{:?}:{:?}",
            v.name,
            v.vr,
            v.var_type,
            v.causality.as_str(),
            v.variability.as_str(),
            v.unit,
            v.start,
            v.min,
            v.max
        ));
    }
    for (name, _) in LOG_CATEGORIES {
        text.push('|');
        text.push_str(name);
    }
    let digest = fnv1a_128(text.as_bytes());
    let hex = format!("{digest:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// FNV-1a, 128-bit: a stable, dependency-free digest (not for security).
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes.iter().fold(OFFSET, |hash, &b| {
        (hash ^ u128::from(b)).wrapping_mul(PRIME)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_unique() {
        for (i, a) in VARIABLES.iter().enumerate() {
            for b in &VARIABLES[i + 1..] {
                assert_ne!(a.vr, b.vr, "{} and {}", a.name, b.name);
                assert_ne!(a.name, b.name);
            }
        }
    }

    #[test]
    fn value_references_count_from_one_in_table_order() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i + 1, "{}", v.name);
        }
    }

    #[test]
    fn guid_is_stable_and_shaped() {
        let g = guid();
        assert_eq!(g, guid());
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
    }

    #[test]
    fn lookups() {
        assert_eq!(find(vr::MV, VarType::Real).map(|v| v.name), Some("MV"));
        assert!(find(vr::MV, VarType::Integer).is_none());
        assert_eq!(index_of(vr::OP), Some(1));
    }
}
