//! `cargo run --release -p packaging`: builds the FMU library for every platform of
//! [`platforms::PLATFORMS`] (or those `STICTION_PLATFORMS` names: `host`, or folder names
//! separated by commas), writes `modelDescription.xml` from the variable table, and zips
//! `target/fmu/StictionValve.fmu` with the libraries, `documentation/index.html`, the licence
//! texts in `documentation/licenses/`, the icon (`model.png`; FMI 3.0:
//! `terminalsAndIcons/icon.png`) and the FMI-LS-REF reference experiment
//! (`extra/org.fmi-standard.fmi-ls-ref/`). It also writes `target/fmu/platforms.json`, the
//! table the tests read.
//!
//! `-- --panic-probe` instead builds, for every platform that runs here, a test library with
//! the `panic-probe` feature into `target/panic-probe/<folder>/` (never into an FMU).

mod compile;
mod documentation;
mod generated_at;
mod icon;
mod macho;
mod phase_loop;
mod platforms;
mod reference_results;
mod terminals;

use std::error::Error;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use stiction_valve::interface::description::fmi2::model_description_xml;
use stiction_valve::interface::description::fmi3;
use stiction_valve::interface::exported_functions::{
    FMI2_FUNCTIONS, FMI3_FUNCTIONS, fmi_functions,
};
use stiction_valve::interface::variables::{MODEL_IDENTIFIER, guid};
use zip::write::SimpleFileOptions;

use compile::Toolchain;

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

/// The test libraries whose fmi2GetStatus panics, for the platforms that run here.
fn panic_probes(root: &Path, target: &Path) -> Result<(), Box<dyn Error>> {
    let probes = target.join("panic-probe");
    fs::create_dir_all(&probes)?;
    let toolchain = Toolchain {
        root: root.to_path_buf(),
        // Apart from the shipped builds, so that no probe can end up in an FMU.
        target_dir: probes.clone(),
        features: Some("panic-probe"),
    };
    for platform in platforms::PLATFORMS
        .iter()
        .filter(|p| !p.test_master_cc.is_empty())
    {
        let library = toolchain.library(platform)?;
        let folder = probes.join(platform.folder);
        fs::create_dir_all(&folder)?;
        fs::write(
            folder.join(format!("{MODEL_IDENTIFIER}.{}", platform.suffix)),
            library.joined,
        )?;
    }
    println!(
        "wrote the panic-probe test libraries to {}",
        probes.display()
    );
    Ok(())
}

/// The licence texts of `license="MIT OR Apache-2.0"`, from the repository's root.
const LICENSES: [(&str, &str); 2] = [
    ("LICENSE-MIT.txt", include_str!("../../LICENSE-MIT")),
    ("LICENSE-APACHE.txt", include_str!("../../LICENSE-APACHE")),
];

/// One FMU archive: the model description, the binaries at their paths, the documentation and
/// the icon; every entry carries the commit's time, so the same commit gives the same archive.
fn write_fmu(
    path: &Path,
    xml: &str,
    binaries: &[(String, &[u8])],
    generated: &generated_at::UtcTime,
    points: &[(f64, f64)],
    version: documentation::Version,
) -> Result<(), Box<dyn Error>> {
    let icon_path = match version {
        documentation::Version::Fmi2 => "model.png",
        documentation::Version::Fmi3 => "terminalsAndIcons/icon.png",
    };
    let mut zip = zip::ZipWriter::new(fs::File::create(path)?);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(generated.zip_date_time()?)
        .unix_permissions(0o644);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    for (name, library) in binaries {
        zip.start_file(name.as_str(), options.unix_permissions(0o755))?;
        zip.write_all(library)?;
    }
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(documentation::index_html(points, guid(), version).as_bytes())?;
    // license="MIT OR Apache-2.0": the texts where the standard recommends them.
    for (name, text) in LICENSES {
        zip.start_file(format!("documentation/licenses/{name}"), options)?;
        zip.write_all(text.as_bytes())?;
    }
    zip.start_file(icon_path, options)?;
    zip.write_all(&icon::model_png(points)?)?;
    if version == documentation::Version::Fmi3 {
        zip.start_file(terminals::PATH, options)?;
        zip.write_all(terminals::terminals_xml().as_bytes())?;
    }
    // FMI-LS-REF: the reference experiment, its parameters, stimuli and results.
    for (name, text) in reference_results::files()? {
        zip.start_file(name, options)?;
        zip.write_all(text.as_bytes())?;
    }
    zip.finish()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let root = workspace_root();
    let target = target_dir(&root);
    fs::create_dir_all(&target)?;
    if std::env::args().any(|a| a == "--panic-probe") {
        return panic_probes(&root, &target);
    }
    let request = std::env::var("STICTION_PLATFORMS").ok();
    let selected = platforms::selected(request.as_deref())?;
    let toolchain = Toolchain {
        root: root.clone(),
        target_dir: target.clone(),
        features: None,
    };

    let started = Instant::now();
    let mut libraries = Vec::new();
    for platform in &selected {
        libraries.push((platform, toolchain.library(platform)?));
    }
    let build_seconds = started.elapsed().as_secs_f64();

    let generated = generated_at::commit_time(&root);
    let fmu_dir = target.join("fmu");
    fs::create_dir_all(fmu_dir.join("fmi3"))?;
    let points = phase_loop::nominal_loop();
    // FMI 2.0: one folder per platform (macOS: the universal file), and the slices FMI 2.0.4
    // names a folder for (Apple silicon's `aarch64-darwin`).
    let xml = model_description_xml(&generated.xml_date_time())?;
    let fmi2_binaries = libraries
        .iter()
        .flat_map(|(platform, library)| {
            platform.fmi2_folders().map(|(folder, slice)| {
                let bytes = slice.map_or(&library.joined, |i| &library.slices[i]);
                let path = format!("binaries/{folder}/{MODEL_IDENTIFIER}.{}", platform.suffix);
                (path, bytes.as_slice())
            })
        })
        .collect::<Vec<_>>();
    let fmu_path = fmu_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    // Each version its own documentation page and its icon where it puts it (FMI 2.0 at the
    // root, FMI 3.0 in terminalsAndIcons/).
    write_fmu(
        &fmu_path,
        &xml,
        &fmi2_binaries,
        &generated,
        &points,
        documentation::Version::Fmi2,
    )?;
    fs::write(fmu_dir.join("modelDescription.xml"), &xml)?;
    // FMI 3.0: the same binaries, one folder per architecture (platform tuple).
    let xml3 = fmi3::model_description_xml(&generated.xml_date_time())?;
    let fmi3_binaries = libraries
        .iter()
        .flat_map(|(platform, library)| {
            platform
                .slices
                .iter()
                .zip(&library.slices)
                .map(|(slice, bytes)| {
                    let path = format!(
                        "binaries/{}/{MODEL_IDENTIFIER}.{}",
                        slice.fmi3_folder, platform.suffix
                    );
                    (path, bytes.as_slice())
                })
        })
        .collect::<Vec<_>>();
    let fmu3_path = fmu_dir.join("fmi3").join(format!("{MODEL_IDENTIFIER}.fmu"));
    write_fmu(
        &fmu3_path,
        &xml3,
        &fmi3_binaries,
        &generated,
        &points,
        documentation::Version::Fmi3,
    )?;
    fs::write(fmu_dir.join("fmi3").join("modelDescription.xml"), &xml3)?;
    let table = serde_json::json!({
        "model_identifier": MODEL_IDENTIFIER,
        "packaged": selected.iter().map(|p| p.folder).collect::<Vec<_>>(),
        "platforms": platforms::PLATFORMS,
        "exports": fmi_functions().collect::<Vec<_>>(),
        "exports_fmi2": FMI2_FUNCTIONS.as_slice(),
        "exports_fmi3": FMI3_FUNCTIONS.as_slice(),
        "build_seconds": build_seconds,
    });
    fs::write(
        fmu_dir.join("platforms.json"),
        serde_json::to_string_pretty(&table)?,
    )?;
    for path in [&fmu_path, &fmu3_path] {
        let size = fs::metadata(path)?.len();
        println!(
            "wrote {} ({} platforms, {:.1} MB, libraries built in {build_seconds:.0} s)",
            path.display(),
            selected.len(),
            size as f64 / 1e6
        );
    }
    Ok(())
}
