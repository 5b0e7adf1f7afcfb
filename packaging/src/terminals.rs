//! The FMI 3.0 archive's `terminalsAndIcons/terminalsAndIcons.xml`: the icon's coordinate
//! system, and a terminal for each input and output of the variable table (the valve's command
//! in, its stem position and stuck flag out), so that a tool can offer them as connectors
//! with their descriptions. fmpy's schema (fmi3TerminalsAndIcons.xsd) checks it in the tests.

use std::fmt::Write;

use stiction_valve::interface::variables::{Causality, VARIABLES};

pub const PATH: &str = "terminalsAndIcons/terminalsAndIcons.xml";

fn escaped(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub fn terminals_xml() -> String {
    let mut xml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  \
         <GraphicalRepresentation>\n    <CoordinateSystem x1=\"-100\" y1=\"-100\" x2=\"100\" \
         y2=\"100\" suggestedScalingFactorTo_mm=\"0.1\"/>\n    <Icon x1=\"-100\" y1=\"-100\" \
         x2=\"100\" y2=\"100\"/>\n  </GraphicalRepresentation>\n  <Terminals>\n",
    );
    let connectors = VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Output));
    for v in connectors {
        let _ = writeln!(
            xml,
            "    <Terminal name=\"{0}\" matchingRule=\"plug\" description=\"{1}\">\n      \
             <TerminalMemberVariable variableName=\"{0}\" memberName=\"{0}\" \
             variableKind=\"signal\"/>\n    </Terminal>",
            v.name,
            escaped(v.description)
        );
    }
    xml.push_str("  </Terminals>\n</fmiTerminalsAndIcons>\n");
    xml
}
