//! Reads the generated modelDescription.xml back and checks it against the compiled table.

mod common;

use common::xml::{all, elements};
use stiction_valve::interface::description::fmi2::model_description_xml;
use stiction_valve::interface::variables::{
    self, Causality, LOG_CATEGORIES, Start, VARIABLES, VarType,
};

const GENERATED_AT: &str = "2026-12-13T21:30:00Z";

#[test]
fn variables_match_the_table() {
    let xml = model_description_xml(GENERATED_AT).expect("XML is written");
    let els = elements(&xml);
    let root = all(&els, "fmiModelDescription");
    assert_eq!(root.len(), 1);
    assert_eq!(root[0].get("guid"), Some(variables::guid()));
    assert_eq!(root[0].get("fmiVersion"), Some("2.0"));
    assert_eq!(root[0].get("modelName"), Some("StictionValve"));
    let cs = all(&els, "fmiModelDescription/CoSimulation");
    assert_eq!(cs[0].get("modelIdentifier"), Some("StictionValve"));
    assert_eq!(root[0].get("generationDateAndTime"), Some(GENERATED_AT));
    assert_eq!(root[0].get("license"), Some("MIT OR Apache-2.0"));
    for attribute in ["author", "copyright", "generationTool"] {
        assert!(
            root[0].get(attribute).is_some_and(|a| !a.is_empty()),
            "{attribute} is missing"
        );
    }

    let scalars = all(&els, "fmiModelDescription/ModelVariables/ScalarVariable");
    assert_eq!(scalars.len(), VARIABLES.len());
    for (xml_var, var) in scalars.iter().zip(VARIABLES) {
        assert_eq!(xml_var.get("name"), Some(var.name));
        assert_eq!(
            xml_var.get("valueReference"),
            Some(var.vr.to_string().as_str())
        );
        assert_eq!(xml_var.get("causality"), Some(var.causality.as_str()));
        assert_eq!(xml_var.get("variability"), Some(var.variability.as_str()));
    }
    let typed = |ty: &str| {
        all(
            &els,
            &format!("fmiModelDescription/ModelVariables/ScalarVariable/{ty}"),
        )
    };
    let (reals, integers, booleans) = (typed("Real"), typed("Integer"), typed("Boolean"));
    let count = |t: VarType| VARIABLES.iter().filter(|v| v.var_type == t).count();
    assert_eq!(reals.len(), count(VarType::Real));
    assert_eq!(integers.len(), count(VarType::Integer));
    assert_eq!(booleans.len(), count(VarType::Boolean));
    for (attrs, var) in reals
        .iter()
        .zip(VARIABLES.iter().filter(|v| v.var_type == VarType::Real))
    {
        assert_eq!(attrs.get("unit"), var.unit);
        let start = attrs
            .get("start")
            .map(|s| s.parse::<f64>().expect("number"));
        assert_eq!(start.map(Start::Real), var.start, "{} start", var.name);
    }
    assert_eq!(integers[0].get("start"), Some("1"));
    assert_eq!(integers[0].get("min"), Some("1"));
    assert_eq!(integers[0].get("max"), Some("5"));
}

#[test]
fn structure_units_and_categories_are_consistent() {
    let xml = model_description_xml(GENERATED_AT).expect("XML is written");
    let els = elements(&xml);
    let outputs: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    for section in ["Outputs", "InitialUnknowns"] {
        let unknowns = all(
            &els,
            &format!("fmiModelDescription/ModelStructure/{section}/Unknown"),
        );
        let indices: Vec<usize> = unknowns
            .iter()
            .map(|u| u.get("index").expect("index").parse().expect("number"))
            .collect();
        assert_eq!(indices, outputs, "{section}");
        if section == "Outputs" {
            // No direct feedthrough: a loop through the valve is never algebraic.
            assert!(unknowns.iter().all(|u| u.get("dependencies") == Some("")));
        }
    }
    let units: Vec<&str> = all(&els, "fmiModelDescription/UnitDefinitions/Unit")
        .iter()
        .filter_map(|u| u.get("name"))
        .collect();
    for var in VARIABLES {
        if let Some(unit) = var.unit {
            assert!(
                units.contains(&unit),
                "unit {unit} of {} is defined",
                var.name
            );
        }
    }
    // Each unit relates to SI: the second is s = 1, percent of travel a factor of 0.01.
    let base: Vec<(Option<&str>, Option<&str>)> =
        all(&els, "fmiModelDescription/UnitDefinitions/Unit/BaseUnit")
            .iter()
            .map(|b| (b.get("s"), b.get("factor")))
            .collect();
    let expected: Vec<(Option<&str>, Option<&str>)> = units
        .iter()
        .map(|&u| match u {
            "s" => (Some("1"), None),
            "%" => (None, Some("0.01")),
            other => panic!("unit {other} has no base unit in the test"),
        })
        .collect();
    assert_eq!(base, expected);
    let categories: Vec<&str> = all(&els, "fmiModelDescription/LogCategories/Category")
        .iter()
        .filter_map(|c| c.get("name"))
        .collect();
    let declared: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
    assert_eq!(categories, declared);
    let experiment = all(&els, "fmiModelDescription/DefaultExperiment");
    assert_eq!(experiment[0].get("stopTime"), Some("10"));
    assert_eq!(experiment[0].get("stepSize"), Some("0.01"));
}
