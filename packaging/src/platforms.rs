//! The one table of platforms the FMU carries binaries for (SPEC section 5): the folder in
//! `binaries/`, the Rust targets, the file names, the minimum OS. The packager writes it to
//! `target/fmu/platforms.json`, which the tests, the importer drivers and the report read, so
//! nothing else names a folder or a library suffix.

use serde::Serialize;

/// How a slice is compiled and linked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Linker {
    /// `cargo zigbuild`: zig links against an old glibc or the macOS SDK stubs.
    Zig,
    /// `cargo rustc` with MinGW-w64's gcc (through `packaging/link/`).
    MinGw,
}

/// One Rust target whose library goes into a platform folder.
#[derive(Debug, Serialize)]
pub struct Slice {
    pub triple: &'static str,
    /// The FMI 3.0 platform tuple: FMI 3.0 has a folder per architecture, so each slice of a
    /// universal FMI 2.0 binary goes into its own folder there.
    pub fmi3_folder: &'static str,
    /// A folder of the FMI 2.0 archive for this slice alone, beside the platform's own: FMI
    /// 2.0.4 reads `darwin64` as 64-bit x86 and names `aarch64-darwin` for Apple silicon, so
    /// the arm64 slice goes there too (the universal file stays in `darwin64`).
    pub fmi2_folder: Option<&'static str>,
    /// The oldest glibc the library may need (Linux): cargo zigbuild links against it.
    pub glibc_floor: Option<&'static str>,
    pub linker: Linker,
    /// `MACOSX_DEPLOYMENT_TARGET` for Apple targets.
    pub macos_deployment_target: Option<&'static str>,
}

#[derive(Debug, Serialize)]
pub struct Platform {
    /// The FMI 2.0 folder in `binaries/`.
    pub folder: &'static str,
    /// The library's name in the FMU: `<modelIdentifier>.<suffix>`.
    pub suffix: &'static str,
    /// What cargo names the cdylib it builds for these targets.
    pub cargo_output: &'static str,
    /// One slice, or several joined into one universal file (macOS).
    pub slices: &'static [Slice],
    pub minimum_os: &'static str,
    /// What the test command does with this binary here.
    pub tested_here: &'static str,
    /// The C compiler (and flags) for the test master of this platform; empty where the
    /// binary cannot run here.
    pub test_master_cc: &'static [&'static str],
    /// What runs the test master here: nothing (natively), Wine or qemu-user.
    pub test_runner: &'static [&'static str],
}

pub const PLATFORMS: &[Platform] = &[
    Platform {
        folder: "linux64",
        suffix: "so",
        cargo_output: "libstiction_valve.so",
        slices: &[Slice {
            triple: "x86_64-unknown-linux-gnu",
            fmi3_folder: "x86_64-linux",
            fmi2_folder: None,
            glibc_floor: Some("2.17"),
            linker: Linker::Zig,
            macos_deployment_target: None,
        }],
        minimum_os: "glibc 2.17",
        tested_here: "natively: fmpy, libcosim, Ecos, rust-fmi and the C test master",
        test_master_cc: &["gcc"],
        test_runner: &[],
    },
    Platform {
        folder: "win64",
        suffix: "dll",
        cargo_output: "stiction_valve.dll",
        slices: &[Slice {
            triple: "x86_64-pc-windows-gnu",
            fmi3_folder: "x86_64-windows",
            fmi2_folder: None,
            glibc_floor: None,
            linker: Linker::MinGw,
            macos_deployment_target: None,
        }],
        minimum_os: "Windows 10",
        tested_here: "under Wine: the C test master",
        test_master_cc: &["x86_64-w64-mingw32-gcc"],
        test_runner: &["wine"],
    },
    Platform {
        folder: "darwin64",
        suffix: "dylib",
        cargo_output: "libstiction_valve.dylib",
        slices: &[
            Slice {
                triple: "x86_64-apple-darwin",
                fmi3_folder: "x86_64-darwin",
                fmi2_folder: None,
                glibc_floor: None,
                linker: Linker::Zig,
                macos_deployment_target: Some("10.12"),
            },
            Slice {
                triple: "aarch64-apple-darwin",
                fmi3_folder: "aarch64-darwin",
                fmi2_folder: Some("aarch64-darwin"),
                glibc_floor: None,
                linker: Linker::Zig,
                macos_deployment_target: Some("11.0"),
            },
        ],
        minimum_os: "macOS 10.12 (x86_64), macOS 11 (arm64)",
        tested_here: "inspected only: exports, slices, minimum macOS, arm64 signature",
        test_master_cc: &[],
        test_runner: &[],
    },
    Platform {
        folder: "aarch64-linux",
        suffix: "so",
        cargo_output: "libstiction_valve.so",
        slices: &[Slice {
            triple: "aarch64-unknown-linux-gnu",
            fmi3_folder: "aarch64-linux",
            fmi2_folder: None,
            glibc_floor: Some("2.17"),
            linker: Linker::Zig,
            macos_deployment_target: None,
        }],
        minimum_os: "glibc 2.17",
        tested_here: "under qemu-user: the C test master",
        // gcc fuses a*b+c into one rounding on aarch64 unless told not to; Rust never does.
        test_master_cc: &["aarch64-linux-gnu-gcc", "-ffp-contract=off"],
        test_runner: &["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu"],
    },
];

/// The platform of the machine the packager runs on (for a quick local build).
impl Platform {
    /// The FMI 2.0 archive's folders for this platform: its own (the joined file, `None`), then
    /// each slice FMI 2.0.4 names a folder for (`Some` of the slice's index).
    pub fn fmi2_folders(&self) -> impl Iterator<Item = (&'static str, Option<usize>)> + '_ {
        let alone = self.slices.iter().enumerate();
        std::iter::once((self.folder, None))
            .chain(alone.filter_map(|(i, s)| s.fmi2_folder.map(|folder| (folder, Some(i)))))
    }
}

pub fn host() -> Option<&'static Platform> {
    let triple = match (std::env::consts::ARCH, std::env::consts::OS) {
        ("x86_64", "linux") => "x86_64-unknown-linux-gnu",
        ("aarch64", "linux") => "aarch64-unknown-linux-gnu",
        ("x86_64", "windows") => "x86_64-pc-windows-gnu",
        (_, "macos") => "aarch64-apple-darwin",
        _ => return None,
    };
    PLATFORMS
        .iter()
        .find(|p| p.slices.iter().any(|s| s.triple == triple))
}

/// The platforms to package: all, or those `STICTION_PLATFORMS` names (folder names separated
/// by commas, or `host`).
pub fn selected(request: Option<&str>) -> Result<Vec<&'static Platform>, String> {
    let Some(request) = request
        .map(str::trim)
        .filter(|r| !r.is_empty() && *r != "all")
    else {
        return Ok(PLATFORMS.iter().collect());
    };
    request
        .split(',')
        .map(str::trim)
        .map(|name| {
            if name == "host" {
                return host().ok_or_else(|| "this machine is none of the FMU's platforms".into());
            }
            PLATFORMS.iter().find(|p| p.folder == name).ok_or_else(|| {
                let known: Vec<&str> = PLATFORMS.iter().map(|p| p.folder).collect();
                format!("unknown platform {name:?} in STICTION_PLATFORMS; known: {known:?} or host")
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_folder_is_named_once_and_selectable() {
        for platform in PLATFORMS {
            let picked = selected(Some(platform.folder)).unwrap();
            assert_eq!(picked.len(), 1);
            assert_eq!(picked[0].folder, platform.folder);
        }
        assert_eq!(selected(None).unwrap().len(), PLATFORMS.len());
        assert_eq!(selected(Some("all")).unwrap().len(), PLATFORMS.len());
        assert!(selected(Some("linux64,beos")).is_err());
    }
}
