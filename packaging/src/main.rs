//! `cargo run --release -p packaging`: builds the FMU library in release mode, writes
//! `modelDescription.xml` from the variable table, and zips `target/fmu/StictionValve.fmu`
//! with the library, `documentation/index.html` and the `model.png` icon.

mod documentation;
mod icon;
mod phase_loop;

use std::error::Error;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use stiction_valve::description::model_description_xml;
use stiction_valve::variables::{MODEL_IDENTIFIER, guid};
use zip::write::SimpleFileOptions;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn build_library(root: &Path) -> Result<(), Box<dyn Error>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--lib", "-p", "stiction_valve"])
        .status()?;
    if !status.success() {
        return Err(format!("cargo build of the FMU library failed: {status}").into());
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let root = workspace_root();
    let target = target_dir(&root);
    build_library(&root)?;
    let library = fs::read(target.join("release/libstiction_valve.so"))?;
    let xml = model_description_xml()?;

    let fmu_dir = target.join("fmu");
    fs::create_dir_all(&fmu_dir)?;
    let fmu_path = fmu_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let mut zip = zip::ZipWriter::new(fs::File::create(&fmu_path)?);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    zip.start_file(
        format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
        options.unix_permissions(0o755),
    )?;
    zip.write_all(&library)?;
    let points = phase_loop::nominal_loop();
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(documentation::index_html(&points, guid()).as_bytes())?;
    zip.start_file("model.png", options)?;
    zip.write_all(&icon::model_png(&points)?)?;
    zip.finish()?;
    fs::write(fmu_dir.join("modelDescription.xml"), &xml)?;
    println!("wrote {}", fmu_path.display());
    Ok(())
}
