//! Reads the generated FMI 3.0 modelDescription.xml back and checks it against the compiled
//! table: the same variables, names, value references and token as the FMI 2.0 one, typed the
//! FMI 3.0 way, plus time as the one independent variable.

mod common;

use common::xml::{Element, all, elements};
use stiction_valve::interface::description::fmi3::model_description_xml;
use stiction_valve::interface::variables::{
    self, Causality, LOG_CATEGORIES, Start, VARIABLES, VarType,
};

const GENERATED_AT: &str = "2026-12-13T21:30:00Z";

/// The `<ModelVariables>` children in order, each with its element name (the type).
fn model_variables(els: &[(String, Element)]) -> Vec<&Element> {
    els.iter()
        .filter(|(p, _)| {
            p.strip_prefix("fmiModelDescription/ModelVariables/")
                .is_some_and(|rest| !rest.contains('/'))
        })
        .map(|(_, e)| e)
        .collect()
}

#[test]
fn the_fmi3_variables_are_the_table_plus_time() {
    let xml = model_description_xml(GENERATED_AT).expect("XML is written");
    let els = elements(&xml);
    let root = all(&els, "fmiModelDescription");
    assert_eq!(root.len(), 1);
    assert_eq!(root[0].get("fmiVersion"), Some("3.0"));
    assert_eq!(root[0].get("instantiationToken"), Some(variables::guid()));
    assert_eq!(root[0].get("guid"), None, "FMI 3.0 has no guid attribute");
    assert_eq!(root[0].get("generationDateAndTime"), Some(GENERATED_AT));
    for interface in ["ModelExchange", "CoSimulation"] {
        let e = all(&els, &format!("fmiModelDescription/{interface}"));
        assert_eq!(e.len(), 1, "{interface}");
        assert_eq!(e[0].get("modelIdentifier"), Some("StictionValve"));
        assert_eq!(e[0].get("canGetAndSetFMUState"), Some("true"));
        assert_eq!(e[0].get("canSerializeFMUState"), Some("true"));
    }
    let cs = all(&els, "fmiModelDescription/CoSimulation");
    assert_eq!(cs[0].get("hasEventMode"), Some("false"));
    assert_eq!(cs[0].get("providesIntermediateUpdate"), Some("false"));

    let units_of_types: std::collections::HashMap<&str, &str> =
        all(&els, "fmiModelDescription/TypeDefinitions/Float64Type")
            .iter()
            .map(|t| (t.get("name").expect("name"), t.get("unit").expect("unit")))
            .collect();
    let vars = model_variables(&els);
    assert_eq!(vars.len(), VARIABLES.len() + 1);
    let time = vars[0];
    assert_eq!(time.name, "Float64");
    assert_eq!(time.get("name"), Some("time"));
    assert_eq!(time.get("valueReference"), Some("0"));
    assert_eq!(time.get("causality"), Some("independent"));
    assert_eq!(
        time.get("start"),
        None,
        "the independent variable has no start"
    );
    let independents = vars
        .iter()
        .filter(|v| v.get("causality") == Some("independent"))
        .count();
    assert_eq!(independents, 1, "exactly one independent variable");
    for (xml_var, var) in vars[1..].iter().zip(VARIABLES) {
        let element = match var.var_type {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
        };
        assert_eq!(xml_var.name, element, "{}", var.name);
        assert_eq!(xml_var.get("name"), Some(var.name));
        assert_eq!(
            xml_var.get("valueReference"),
            Some(var.vr.to_string().as_str())
        );
        assert_eq!(xml_var.get("causality"), Some(var.causality.as_str()));
        assert_eq!(xml_var.get("variability"), Some(var.variability.as_str()));
        // The unit through the declared type (FMI 3.0's TypeDefinitions).
        let unit = xml_var.get("declaredType").map(|t| units_of_types[t]);
        assert_eq!(unit, var.unit, "{} unit", var.name);
        let start = xml_var.get("start").map(|s| match var.var_type {
            VarType::Integer => Start::Integer(s.parse().expect("integer start")),
            _ => Start::Real(s.parse().expect("number start")),
        });
        assert_eq!(start, var.start, "{} start", var.name);
    }
}

#[test]
fn the_fmi3_structure_refers_to_value_references() {
    let xml = model_description_xml(GENERATED_AT).expect("XML is written");
    let els = elements(&xml);
    let outputs: Vec<&variables::Variable> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    for section in ["Output", "InitialUnknown"] {
        let unknowns = all(
            &els,
            &format!("fmiModelDescription/ModelStructure/{section}"),
        );
        assert_eq!(unknowns.len(), outputs.len(), "{section}");
        for (unknown, var) in unknowns.iter().zip(&outputs) {
            assert_eq!(
                unknown.get("valueReference"),
                Some(var.vr.to_string().as_str())
            );
            let expected = if section == "Output" {
                // No direct feedthrough while running.
                String::new()
            } else {
                var.initial_depends_on
                    .iter()
                    .map(u32::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            assert_eq!(unknown.get("dependencies"), Some(expected.as_str()));
        }
    }
    let categories: Vec<&str> = all(&els, "fmiModelDescription/LogCategories/Category")
        .iter()
        .filter_map(|c| c.get("name"))
        .collect();
    let declared: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
    assert_eq!(categories, declared);
    // The FMI 2.0 order of elements the FMI 3.0 schema keeps.
    let order: Vec<&str> = els
        .iter()
        .filter(|(p, _)| p.matches('/').count() == 1)
        .map(|(_, e)| e.name.as_str())
        .collect();
    assert_eq!(
        order,
        [
            "ModelExchange",
            "CoSimulation",
            "UnitDefinitions",
            "TypeDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure"
        ]
    );
}
