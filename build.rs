//! Restricts the cdylib's exports to the FMI functions of `src/interface/exported_functions.rs`: rustc
//! exports every `#[no_mangle]` item of every dependency (fmi-sys has a `callback_log`), and
//! zig's Mach-O linker ignores rustc's own export list. Windows is handled by the packager's
//! linker wrapper (`packaging/link/`), since a PE `.def` list cannot be narrowed by a second one.

use std::env;
use std::fs;
use std::path::PathBuf;

include!("src/interface/exported_functions.rs");

/// `#[no_mangle]` items of dependencies that rustc would export: fmi-sys's logger helper.
const HIDDEN_DEPENDENCY_SYMBOLS: [&str; 1] = ["callback_log"];

fn main() {
    println!("cargo:rerun-if-changed=src/interface/exported_functions.rs");
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let target_os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    match target_os.as_str() {
        "linux" => {
            // rustc passes its own version script, naming every `#[no_mangle]` item global;
            // GNU ld merges ours with it (an explicit `local` name beats rustc's global), zig's
            // linker keeps only the last one given (ours). Both end with the FMI functions alone.
            let globals: String = fmi_functions().map(|f| format!("{f}; ")).collect();
            let hidden: String = HIDDEN_DEPENDENCY_SYMBOLS
                .iter()
                .map(|s| format!("{s}; "))
                .collect();
            let path = out.join("exports.map");
            fs::write(
                &path,
                format!("{{ global: {globals}local: {hidden}*; }};\n"),
            )
            .expect("write the version script");
            println!(
                "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
                path.display()
            );
        }
        "macos" => {
            let symbols: String = fmi_functions().map(|f| format!("_{f}\n")).collect();
            let path = out.join("exports.txt");
            fs::write(&path, symbols).expect("write the exported symbols list");
            println!(
                "cargo:rustc-cdylib-link-arg=-Wl,-exported_symbols_list,{}",
                path.display()
            );
            // The install name, else the build directory's path is stamped into the binary.
            println!("cargo:rustc-cdylib-link-arg=-Wl,-install_name,@rpath/StictionValve.dylib");
        }
        _ => {}
    }
}
