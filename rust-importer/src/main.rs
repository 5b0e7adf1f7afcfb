//! `rust-importer FMU FS FD MODEL < ops`: reads one OP per line, drives the FMU through the
//! `fmi` crate (instantiate, set parameters and the first OP, initialise, then per OP:
//! set OP, doStep(k h, h), get MV) and prints one MV per line.

use std::error::Error;
use std::io::{BufRead, Write};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::import;

const STEP: f64 = 0.01;
const VR_OP: u32 = 1;
const VR_MV: u32 = 2;
const VR_FS: u32 = 4;
const VR_FD: u32 = 5;
const VR_MODEL: u32 = 6;

fn arg<T: std::str::FromStr>(args: &[String], i: usize, what: &str) -> Result<T, Box<dyn Error>> {
    args.get(i)
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| format!("argument {i} ({what}) is missing or not a number").into())
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: rust-importer FMU FS FD MODEL < ops")?;
    let fs: f64 = arg(&args, 2, "fs")?;
    let fd: f64 = arg(&args, 3, "fd")?;
    let model: i32 = arg(&args, 4, "model")?;
    let ops = std::io::stdin()
        .lock()
        .lines()
        .map(|line| Ok(line?.trim().parse::<f64>()?))
        .collect::<Result<Vec<f64>, Box<dyn Error>>>()?;
    let first = *ops.first().ok_or("no OP values on standard input")?;

    let fmu: Fmi2Import = import::from_path(path)?;
    let mut valve = fmu.instantiate_cs("valve", false, false)?;
    valve.setup_experiment(None, 0.0, None)?;
    valve.enter_initialization_mode()?;
    valve.set_real(&[VR_FS, VR_FD, VR_OP], &[fs, fd, first])?;
    valve.set_integer(&[VR_MODEL], &[model])?;
    valve.exit_initialization_mode()?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut mv = [0.0];
    for (k, op) in ops.iter().enumerate() {
        valve.set_real(&[VR_OP], &[*op])?;
        valve.do_step(k as f64 * STEP, STEP, true)?;
        valve.get_real(&[VR_MV], &mut mv)?;
        writeln!(out, "{:?}", mv[0])?;
    }
    valve.terminate()?;
    Ok(())
}
