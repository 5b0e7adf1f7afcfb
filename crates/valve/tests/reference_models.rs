//! The Rust models against the plain-Python reference (python/isa/reference.py, written apart
//! from this code): the 80 ISA traces, 1,500 random commands and 500 full of exact ties (a
//! pent-up command equal to fs, J or fd), MV and stuck at every sample.
//! Rust's own unit tests hold hand-derived sequences; this is what `scripts/mutants.sh` relies
//! on to see a changed model. The reference runs in the project's venv (`STICTION_PYTHON`
//! overrides the interpreter).

use std::path::PathBuf;
use std::process::Command;

use valve::batch::simulate;
use valve::model::ModelKind;

fn from_bits(word: &str) -> f64 {
    f64::from_bits(u64::from_str_radix(word, 16).expect("a reference float in hex"))
}

fn reference_lines() -> String {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let python = std::env::var_os("STICTION_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv/bin/python"));
    let output = Command::new(&python)
        .arg(root.join("python/isa/reference_traces.py"))
        .output()
        .unwrap_or_else(|e| panic!("{}: {e} (run scripts/setup.sh)", python.display()));
    assert!(
        output.status.success(),
        "reference failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).expect("the reference writes ASCII")
}

#[test]
fn every_model_gives_the_references_mv_and_stuck() {
    let lines = reference_lines();
    let mut traces = 0;
    for line in lines.lines() {
        let words: Vec<&str> = line.split(' ').collect();
        let code: i32 = words[0].parse().expect("a model code");
        let kind = ModelKind::from_code(code).expect("a known model");
        let (fs, fd) = (from_bits(words[1]), from_bits(words[2]));
        let n: usize = words[3].parse().expect("a length");
        let ops: Vec<f64> = words[4..4 + n].iter().map(|w| from_bits(w)).collect();
        let expected_mv: Vec<f64> = words[4 + n..4 + 2 * n]
            .iter()
            .map(|w| from_bits(w))
            .collect();
        let expected_stuck: Vec<bool> = words[4 + 2 * n..].iter().map(|w| *w == "1").collect();
        assert_eq!(expected_stuck.len(), n);
        let (mv, stuck) = simulate(&ops, fs, fd, kind.name(), 0.01).expect("a valid record");
        // The reference's element 0 is the rest; simulate's sample k answers ops[k] (k >= 1 alike).
        for k in 1..n {
            assert!(
                (mv[k] - expected_mv[k]).abs() < 1e-9 && stuck[k] == expected_stuck[k],
                "{} fs {fs} fd {fd}, sample {k}: MV {} stuck {} (reference {} {})",
                kind.name(),
                mv[k],
                stuck[k],
                expected_mv[k],
                expected_stuck[k]
            );
        }
        traces += 1;
    }
    assert_eq!(traces, 80 + 5 * (300 + 100), "every trace was read");
}
