//! `documentation/index.html`, one page per FMI version: what the block is, its variables
//! (from the table, with the version's type names; FMI 3.0's `time`), its models with their
//! references, the archive's binary folders (from the platform table) and a phase plot of the
//! stiction signature (inline SVG).

use crate::platforms::PLATFORMS;
use stiction_valve::interface::variables::{Start, VARIABLES, VarType};
use stiction_valve::model::ModelKind;

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn phase_svg(points: &[(f64, f64)]) -> String {
    let (w, h, m) = (360.0, 360.0, 40.0);
    let px = |op: f64| m + op / 100.0 * (w - 2.0 * m);
    let py = |mv: f64| h - m - mv / 100.0 * (h - 2.0 * m);
    let path: Vec<String> = points
        .iter()
        .map(|&(op, mv)| format!("{:.1},{:.1}", px(op), py(mv)))
        .collect();
    let mut svg = format!(
        "<svg xmlns='http://www.w3.org/2000/svg' width='{w}' height='{h}' font-family='sans-serif' font-size='12'>\
         <rect x='{m}' y='{m}' width='{}' height='{}' fill='none' stroke='#444'/>\
         <line x1='{}' y1='{}' x2='{}' y2='{}' stroke='#aaa' stroke-dasharray='4 3'/>\
         <polyline fill='none' stroke='#1f77b4' stroke-width='2' points='{}'/>",
        w - 2.0 * m,
        h - 2.0 * m,
        px(0.0),
        py(0.0),
        px(100.0),
        py(100.0),
        path.join(" ")
    );
    for tick in [0.0, 50.0, 100.0] {
        svg.push_str(&format!(
            "<text x='{:.1}' y='{:.1}' text-anchor='middle'>{tick}</text><text x='{:.1}' y='{:.1}' text-anchor='end'>{tick}</text>",
            px(tick),
            h - m + 16.0,
            m - 6.0,
            py(tick) + 4.0
        ));
    }
    svg.push_str(&format!(
        "<text x='{:.1}' y='{:.1}' text-anchor='middle'>OP (%)</text>\
         <text x='12' y='{:.1}' transform='rotate(-90 12 {:.1})' text-anchor='middle'>MV (%)</text></svg>",
        w / 2.0,
        h - 6.0,
        h / 2.0,
        h / 2.0
    ));
    svg
}

/// The FMI version a page is for.
#[derive(Clone, Copy, PartialEq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    fn type_name(self, var_type: VarType) -> &'static str {
        match (self, var_type) {
            (Self::Fmi2, VarType::Real) => "Real",
            (Self::Fmi2, VarType::Integer) => "Integer",
            (Self::Fmi3, VarType::Real) => "Float64",
            (Self::Fmi3, VarType::Integer) => "Int32",
            (_, VarType::Boolean) => "Boolean",
        }
    }
}

pub fn index_html(points: &[(f64, f64)], guid: &str, version: Version) -> String {
    let mut rows = String::new();
    if version == Version::Fmi3 {
        rows.push_str(
            "<tr><td><code>time</code></td><td>independent</td><td>Float64</td><td>s</td>\
             <td></td><td>the independent variable (value reference 0)</td></tr>\n",
        );
    }
    for v in VARIABLES {
        let start = match v.start {
            Some(Start::Real(x)) => format!("{x}"),
            Some(Start::Integer(n)) => format!("{n}"),
            None => String::new(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.causality.as_str(),
            version.type_name(v.var_type),
            v.unit.unwrap_or(""),
            start,
            escape(v.description)
        ));
    }
    // The folders this version's archive has: FMI 2.0's one per platform (macOS: the universal
    // file), FMI 3.0's one per platform tuple.
    let platforms: String = match version {
        Version::Fmi2 => PLATFORMS
            .iter()
            .flat_map(|p| {
                p.fmi2_folders().map(move |(folder, slice)| {
                    let built_for = match slice {
                        None => p
                            .slices
                            .iter()
                            .map(|s| s.triple)
                            .collect::<Vec<_>>()
                            .join(" + "),
                        Some(i) => format!("{} (the same slice alone)", p.slices[i].triple),
                    };
                    format!(
                        "<tr><td><code>binaries/{folder}</code></td><td>{built_for}</td>\
                         <td>{}</td></tr>\n",
                        p.minimum_os
                    )
                })
            })
            .collect(),
        Version::Fmi3 => PLATFORMS
            .iter()
            .flat_map(|p| p.slices.iter().map(move |s| (p, s)))
            .map(|(p, s)| {
                format!(
                    "<tr><td><code>binaries/{}</code></td><td>{}</td><td>{}</td></tr>\n",
                    s.fmi3_folder, s.triple, p.minimum_os
                )
            })
            .collect(),
    };
    let (title, token) = match version {
        Version::Fmi2 => ("FMI 2.0", "GUID"),
        Version::Fmi3 => ("FMI 3.0", "instantiation token"),
    };
    let mut models = String::new();
    for kind in ModelKind::ALL {
        models.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td></tr>\n",
            kind.code(),
            kind.name(),
            escape(kind.reference()),
            escape(kind.note())
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>StictionValve</title>\
<style>body{{font-family:sans-serif;max-width:900px;margin:auto;padding:1em}}table{{border-collapse:collapse}}\
td,th{{border:1px solid #bbb;padding:4px 8px;vertical-align:top}}</style></head><body>\n\
<h1>StictionValve ({title})</h1>\n\
<p>A sticky control valve as an {title} block, Co-Simulation and Model Exchange in one binary \
(the project publishes an FMI 2.0 and an FMI 3.0 FMU with the same binaries and the same valve). \
Put it between a controller and a process: the controller output <code>OP</code> goes in, the \
stem position <code>MV</code> comes out, lagging, sticking and jumping as a valve with stiction \
does.</p>\n\
<p><b>Timing.</b> The valve samples OP at the multiples of its sample period <code>Ts</code> \
(default 0.01 s) and holds MV and <code>stuck</code> in between. In Co-Simulation \
<code>fmi2DoStep(t, h)</code> takes the samples in (t, t + h], OP held at its value for t or \
extrapolated with the derivative given by <code>fmi2SetRealInputDerivatives</code> (order 1), \
so MV does not depend on the master's step; a step coarser than Ts holds OP over several \
samples. <code>Ts</code> = 0 samples once per communication step (Co-Simulation only). In \
Model Exchange each sample is a time event (<code>nextEventTime</code>), where the valve \
samples the OP set for that instant; there are no continuous states and no event indicators. \
MV has no direct feedthrough from OP, so a loop through the valve is never algebraic. \
<b>FMI 3.0</b> works the same way (<code>fmi3DoStep</code>, time events through \
<code>fmi3UpdateDiscreteStates</code>); it declares <code>time</code> as the independent \
variable (value reference 0) and, having no input derivatives in Co-Simulation, holds OP over \
each step. After \
initialisation the valve rests at the initial OP (MV = clamp(OP, 0, 100), stuck); the first \
sample is at the first n&middot;Ts after the start time.</p>\n\
<p><b>Parameters.</b> fs is the static friction band, fd the dynamic band: with the stickband \
plus deadband S and the slip jump J, fs = (S + J)/2 and fd = (S - J)/2. A valid valve has \
fs &gt;= 0 and |fd| &lt;= fs (fd &lt; 0 when J &gt; S). fs = fd = 0 is an ideal valve.</p>\n\
<h2>Variables</h2>\n<table><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>meaning</th></tr>\n{rows}</table>\n\
<h2>Models</h2>\n<table><tr><th>model</th><th>name</th><th>reference</th><th>behaviour</th></tr>\n{models}</table>\n\
<h2>Platforms</h2>\n<table><tr><th>folder</th><th>built for</th><th>minimum OS</th></tr>\n{platforms}</table>\n\
<h2>The stiction signature</h2>\n<p>OP-MV phase plot of the revised model, nominal valve \
(fs = 32.22 %, fd = 26.72 %), OP = 50 + 45 sin(2&pi;t/4 s) sampled every 0.01 s. The dashed line is \
an ideal valve.</p>\n{}\n\
<h2>Reference results</h2>\n<p>The ISA-75.25.01 dynamic test with its stimuli and reference MV, for any \
importer to re-run (FMI-LS-REF, <code>extra/org.fmi-standard.fmi-ls-ref/</code>): see \
<a href=\"fmi-ls-ref.txt\">fmi-ls-ref.txt</a>.</p>\n<p><small>{token} {guid}</small></p>\n</body></html>\n",
        phase_svg(points)
    )
}
