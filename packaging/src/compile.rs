//! Builds the FMU library for one platform of the table: each slice with cargo zigbuild or
//! MinGW, macOS slices narrowed to the FMI exports and joined into one universal file.

use std::error::Error;
use std::ffi::OsString;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use stiction_valve::interface::exported_functions::fmi_functions;

use crate::macho;
use crate::platforms::{Linker, Platform, Slice};

pub struct Toolchain {
    pub root: PathBuf,
    pub target_dir: PathBuf,
    /// Cargo features of the library (only test builds have any: `panic-probe`).
    pub features: Option<&'static str>,
}

impl Toolchain {
    /// The venv's bin directory first on PATH: zig comes from the pinned `ziglang` package,
    /// which cargo-zigbuild finds as `python3 -m ziglang`.
    fn path_with_venv(&self) -> OsString {
        let venv = self.root.join(".venv/bin");
        let mut paths = vec![venv];
        if let Some(path) = std::env::var_os("PATH") {
            paths.extend(std::env::split_paths(&path));
        }
        std::env::join_paths(paths).unwrap_or_default()
    }

    /// `program` (cargo, or cargo-zigbuild, which takes cargo's subcommands) set up to build.
    fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut command = Command::new(program);
        // zig reports its own include paths relative to the working directory when they lie
        // below it (the venv is inside the workspace), and bindgen, run from fmi-sys's
        // directory, then cannot find them: work from the target directory instead.
        command.current_dir(&self.target_dir);
        command.env("PATH", self.path_with_venv());
        command
    }

    fn build_slice(&self, slice: &Slice) -> Result<(), Box<dyn Error>> {
        let manifest = self.root.join("Cargo.toml");
        let mut command = match slice.linker {
            Linker::Zig => {
                let mut command = self.command("cargo-zigbuild");
                // zigbuild's `<triple>.<glibc>` target links against that glibc's symbols.
                let target = match slice.glibc_floor {
                    Some(glibc) => format!("{}.{glibc}", slice.triple),
                    None => slice.triple.to_string(),
                };
                command.args(["rustc", "--target", &target]);
                command
            }
            Linker::MinGw => {
                let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
                let mut command = self.command(cargo);
                command.args(["rustc", "--target", slice.triple]);
                let key = slice.triple.replace('-', "_");
                command.env(
                    format!("CARGO_TARGET_{}_LINKER", key.to_uppercase()),
                    self.root
                        .join("packaging/link/x86_64-w64-mingw32-gcc-fmi.sh"),
                );
                // Debian's libclang finds MinGW's headers but not its own mm_malloc.h.
                command.env(
                    format!("BINDGEN_EXTRA_CLANG_ARGS_{key}"),
                    format!("-resource-dir={}", clang_resource_dir()?),
                );
                command
            }
        };
        if let Some(version) = slice.macos_deployment_target {
            command.env("MACOSX_DEPLOYMENT_TARGET", version);
        }
        // Only the cdylib: built beside an rlib, every Rust symbol would stay global, and
        // zig's Mach-O linker does not narrow them.
        command.args([
            "--release",
            "--lib",
            "-p",
            "stiction_valve",
            "--crate-type",
            "cdylib",
        ]);
        if let Some(features) = self.features {
            command.args(["--features", features]);
        }
        command.arg("--target-dir").arg(&self.target_dir);
        command.arg("--manifest-path").arg(&manifest);
        println!("packaging: building {} ({:?})", slice.triple, slice.linker);
        let status = command.status()?;
        if !status.success() {
            return Err(format!(
                "building the FMU library for {} failed: {status}",
                slice.triple
            )
            .into());
        }
        Ok(())
    }

    fn built(&self, slice: &Slice, platform: &Platform) -> PathBuf {
        self.target_dir
            .join(slice.triple)
            .join("release")
            .join(platform.cargo_output)
    }

    /// The platform's library: the FMI 2.0 file (slices joined into one universal file on
    /// macOS) and each slice alone (FMI 3.0 has a folder per architecture).
    pub fn library(&self, platform: &Platform) -> Result<Library, Box<dyn Error>> {
        let mut slices = Vec::new();
        for slice in platform.slices {
            self.build_slice(slice)?;
            let mut bytes = fs::read(self.built(slice, platform))?;
            if slice.macos_deployment_target.is_some() {
                let exports: Vec<&str> = fmi_functions().collect();
                macho::restrict_exports(&mut bytes, &exports)
                    .map_err(|e| format!("{}: {e}", slice.triple))?;
            }
            slices.push(bytes);
        }
        let joined = match slices.as_slice() {
            [one] => one.clone(),
            _ => universal(&self.target_dir, platform, &slices)?,
        };
        Ok(Library { joined, slices })
    }
}

/// A platform's built library.
pub struct Library {
    /// What goes into the FMI 2.0 folder.
    pub joined: Vec<u8>,
    /// Each slice's own file, in the order of the platform's slices.
    pub slices: Vec<Vec<u8>>,
}

/// The resource directory of the libclang bindgen loads (Debian: /usr/lib/clang/<version>).
fn clang_resource_dir() -> Result<String, Box<dyn Error>> {
    let mut versions: Vec<PathBuf> = fs::read_dir("/usr/lib/clang")
        .map_err(|e| format!("/usr/lib/clang: {e} (is libclang-dev installed?)"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    versions.sort();
    versions
        .pop()
        .map(|p| p.display().to_string())
        .ok_or_else(|| "no clang resource directory in /usr/lib/clang".into())
}

/// `llvm-lipo` under its Debian name (`llvm-lipo-14`) or plain.
fn lipo() -> Result<PathBuf, Box<dyn Error>> {
    let mut found: Vec<PathBuf> = fs::read_dir("/usr/bin")?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n == "llvm-lipo" || n.starts_with("llvm-lipo-"))
        })
        .collect();
    found.sort();
    found
        .pop()
        .ok_or_else(|| "llvm-lipo is missing (Debian package llvm)".into())
}

/// Joins the slices with llvm-lipo, which keeps each slice's signature intact.
fn universal(
    target_dir: &Path,
    platform: &Platform,
    slices: &[Vec<u8>],
) -> Result<Vec<u8>, Box<dyn Error>> {
    let work = target_dir.join("fmu-slices").join(platform.folder);
    fs::create_dir_all(&work)?;
    let mut command = Command::new(lipo()?);
    command.arg("-create");
    for (slice, bytes) in platform.slices.iter().zip(slices) {
        let path = work.join(format!("{}.{}", slice.triple, platform.suffix));
        fs::write(&path, bytes)?;
        command.arg(path);
    }
    let output = work.join(format!("universal.{}", platform.suffix));
    let status = command.arg("-output").arg(&output).status()?;
    if !status.success() {
        return Err(format!("llvm-lipo failed for {}: {status}", platform.folder).into());
    }
    Ok(fs::read(output)?)
}
