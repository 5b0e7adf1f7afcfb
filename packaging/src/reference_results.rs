//! FMI-LS-REF reference results (the layered standard's draft 1.0.0-alpha.1,
//! `extra/org.fmi-standard.fmi-ls-ref/`): the ISA-75.25.01 dynamic test as one documented
//! experiment, with its stimuli (OP), its parameters (an SSV parameter set: the nominal
//! valve) and its reference results (MV, stuck), so that any importer can re-run it and
//! compare. The results are the valve crate's (the same models as the FMU); the tests check
//! them against the plain-Python reference models and re-run the experiment in fmpy.

use std::fmt::Write;

use stiction_valve::batch;
use stiction_valve::interface::description::{DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME};

/// The folder the layered standard gives its files in the archive.
pub const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";
/// The ISA nominal valve (SPEC section 3, Table 1 of Li 2015), % of travel, and the model.
const FS: f64 = 32.22;
const FD: f64 = 26.72;
const MODEL: (i32, &str) = (1, "revised");

/// OP of the ISA dynamic test: 0 to 100 % in 4 s, held 1 s, back to 0 in 4 s, held 1 s.
fn dynamic_op(t: f64) -> f64 {
    match t {
        t if t <= 4.0 => 25.0 * t,
        t if t <= 5.0 => 100.0,
        t if t <= 9.0 => 100.0 - 25.0 * (t - 5.0),
        _ => 0.0,
    }
}

/// The communication grid of the default experiment: n·h, as importers step.
fn grid() -> Vec<f64> {
    let n = (DEFAULT_STOP_TIME / DEFAULT_STEP_SIZE).round() as usize;
    (0..=n).map(|k| k as f64 * DEFAULT_STEP_SIZE).collect()
}

const MANIFEST: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences
  xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
  fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
  fmi-ls:fmi-ls-version="1.0.0-alpha.1"
  fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">
  <Related type="application/x-ma-hs-experiments" source="isa-dynamic.xml" role="experiment/smoke-test" description="The ISA-75.25.01 dynamic test on the nominal valve, with its reference MV and stuck"/>
  <Related type="application/x-ssp-parameter-set" source="isa-nominal.ssv" role="parameter" description="The ISA nominal valve: fs = 32.22 %, fd = 26.72 %, the revised model"/>
  <Related type="text/csv" source="isa-dynamic-in.csv" role="testcase" description="Stimuli of the ISA dynamic test: OP on the communication grid"/>
  <Related type="text/csv" source="isa-dynamic-ref.csv" role="result" description="Reference results of the ISA dynamic test: MV and stuck at each communication point"/>
  <Related type="text/plain" source="../../documentation/fmi-ls-ref.txt" role="document" description="What the experiment is and how to compare"/>
</fmiReferences>
"#;

fn experiments() -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<Experiments name="StictionValve smoke tests" description="The ISA-75.25.01 dynamic test, which every importer can re-run on the FMU alone">
  <Experiment name="isa-dynamic" description="OP 0 to 100 % in 4 s, held 1 s, back to 0 in 4 s, held 1 s; nominal valve, revised model, Ts = 0.01 s" startTime="0.0" stopTime="{DEFAULT_STOP_TIME:?}" stepSize="{DEFAULT_STEP_SIZE:?}">
    <Parameters source="isa-nominal.ssv"/>
    <Stimuli source="isa-dynamic-in.csv"/>
    <References source="isa-dynamic-ref.csv"/>
  </Experiment>
</Experiments>
"#
    )
}

fn parameters() -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="ISA nominal valve">
  <ssv:Parameters>
    <ssv:Parameter name="fs"><ssv:Real value="{FS:?}" unit="%"/></ssv:Parameter>
    <ssv:Parameter name="fd"><ssv:Real value="{FD:?}" unit="%"/></ssv:Parameter>
    <ssv:Parameter name="model"><ssv:Integer value="{}"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#,
        MODEL.0
    )
}

const DOCUMENTATION: &str = "\
StictionValve: reference results (FMI-LS-REF, extra/org.fmi-standard.fmi-ls-ref/)

One experiment, isa-dynamic.xml: the ISA-75.25.01 dynamic test on the nominal valve.
- Parameters (isa-nominal.ssv): fs = 32.22 %, fd = 26.72 %, model = 1 (revised); Ts keeps
  its start value, 0.01 s.
- Stimuli (isa-dynamic-in.csv): OP at t = 0, 0.01, ... 10 s, 0 to 100 % in 4 s, held 1 s,
  back to 0 in 4 s, held 1 s. Set OP to the row's value at each communication point.
- Reference results (isa-dynamic-ref.csv): MV (%) and stuck (0 or 1) at each communication
  point, Co-Simulation with the step size 0.01 s. Row 0 is the valve at rest at OP(0); row k
  is the sample of OP at t(k-1), taken at t(k) = k Ts.

The valve is a sampled-data block with no solver inside: any importer should give these MV
values exactly (the project's tests re-run the experiment in fmpy and compare to the last
bit, and check the results against a plain-Python transcription of the published model).
";

/// The layered standard's files: (path in the archive, contents).
pub fn files() -> Result<Vec<(String, String)>, String> {
    let t = grid();
    let op: Vec<f64> = t.iter().map(|&t| dynamic_op(t)).collect();
    // Row k answers OP(t(k-1)): the rest at OP(0), then one sample per step.
    let sampled: Vec<f64> = op
        .iter()
        .take(1)
        .chain(&op[..op.len() - 1])
        .copied()
        .collect();
    let (mv, stuck) = batch::simulate(&sampled, FS, FD, MODEL.1, DEFAULT_STEP_SIZE)
        .map_err(|e| format!("the reference experiment: {e}"))?;
    let mut stimuli = String::from("time,OP\n");
    let mut results = String::from("time,MV,stuck\n");
    for k in 0..t.len() {
        let _ = writeln!(stimuli, "{:?},{:?}", t[k], op[k]);
        let _ = writeln!(results, "{:?},{:?},{}", t[k], mv[k], u8::from(stuck[k]));
    }
    Ok(vec![
        (
            format!("{FOLDER}/fmi-ls-manifest.xml"),
            MANIFEST.to_string(),
        ),
        (format!("{FOLDER}/isa-dynamic.xml"), experiments()),
        (format!("{FOLDER}/isa-nominal.ssv"), parameters()),
        (format!("{FOLDER}/isa-dynamic-in.csv"), stimuli),
        (format!("{FOLDER}/isa-dynamic-ref.csv"), results),
        (
            "documentation/fmi-ls-ref.txt".to_string(),
            DOCUMENTATION.to_string(),
        ),
    ])
}
