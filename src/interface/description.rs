//! What both versions' `modelDescription.xml` share (provenance, variable headers, units, log
//! categories, the default experiment); [`fmi2`] and [`fmi3`] write the rest.

pub mod fmi2;
pub mod fmi3;

use serde::Serialize;

use crate::interface::variables::{self, LOG_CATEGORIES, Start, VarType, Variable};

/// The default experiment: the ISA dynamic test's length, on the ISA communication grid.
pub const DEFAULT_STOP_TIME: f64 = 10.0;
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

/// Who made the FMU, when and how: the root attributes both versions' descriptions carry.
#[derive(Serialize)]
struct Provenance {
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@copyright")]
    copyright: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@generationDateAndTime")]
    generation_date_and_time: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
}

fn provenance(generated_at: &str) -> Provenance {
    Provenance {
        description: DESCRIPTION,
        author: AUTHOR,
        version: env!("CARGO_PKG_VERSION"),
        copyright: COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        generation_tool: format!("stiction_valve {}", env!("CARGO_PKG_VERSION")),
        generation_date_and_time: generated_at.to_string(),
        variable_naming_convention: "flat",
    }
}

/// What every variable element of either version begins with: name, value reference,
/// description, causality, variability.
#[derive(Serialize)]
struct VariableHeader {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
}

fn variable_header(v: &Variable) -> VariableHeader {
    VariableHeader {
        name: v.name,
        value_reference: v.vr,
        description: v.description,
        causality: v.causality.as_str(),
        variability: v.variability.as_str(),
    }
}

/// A variable's start, min and max as the XML writes them (integers without a point).
#[derive(Serialize)]
struct ValueAttributes {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

fn value_attributes(v: &Variable) -> ValueAttributes {
    let bound = |b: Option<f64>| match v.var_type {
        VarType::Integer => b.map(|x| format!("{}", x as i64)),
        _ => b.map(|x| format!("{x}")),
    };
    ValueAttributes {
        start: v.start.map(|s| match s {
            Start::Real(x) => format!("{x}"),
            Start::Integer(n) => format!("{n}"),
        }),
        min: bound(v.min),
        max: bound(v.max),
    }
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base_unit: BaseUnit,
}

/// The unit's relation to SI (the same element in FMI 2.0 and FMI 3.0).
#[derive(Serialize)]
struct BaseUnit {
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    s: Option<i32>,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    factor: Option<f64>,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

/// The parts both versions' descriptions share: units, log categories, default experiment.
fn unit_definitions() -> UnitDefinitions {
    UnitDefinitions {
        units: variables::units()
            .into_iter()
            .map(|name| {
                // Every unit of the table has a base unit (a test reads them back).
                let base = variables::base_unit(name).unwrap_or(variables::BaseUnit {
                    s: None,
                    factor: None,
                });
                Unit {
                    name,
                    base_unit: BaseUnit {
                        s: base.s,
                        factor: base.factor,
                    },
                }
            })
            .collect(),
    }
}

fn log_categories() -> LogCategories {
    LogCategories {
        categories: LOG_CATEGORIES
            .iter()
            .map(|&(name, description)| Category { name, description })
            .collect(),
    }
}

fn default_experiment() -> DefaultExperiment {
    DefaultExperiment {
        start_time: 0.0,
        stop_time: DEFAULT_STOP_TIME,
        step_size: DEFAULT_STEP_SIZE,
    }
}

pub const DESCRIPTION: &str = "A sticky control valve: OP (controller output) in, MV (stem \
                                position) out, with the revised binary-tree stiction model (Li \
                                et al. 2015) or an older published model";
pub const AUTHOR: &str = "The StictionValve developers";
pub const COPYRIGHT: &str = "Copyright (c) 2026 The StictionValve developers";
