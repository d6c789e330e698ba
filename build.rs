//! Build script: writes modelDescription.xml and the documentation page from the variable
//! table, hands the GUID to the crate, and packages target/fmu/SteeringSystem.fmu.
//!
//! Packaging needs the crate's own cdylib, which does not exist yet while this script runs.
//! So the script builds it once more in a nested `cargo build --release --lib` with a target
//! directory of its own (target/fmu-build), then zips it. The nested build runs this script
//! too; the environment variable STEERING_FMU_NESTED stops it from recursing.

use std::env;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

// The variable table takes parameter names, defaults and rules from the physics core's
// parameter list, and output identifiers from its output list: both are plain data.
#[path = "src/model/params.rs"]
#[allow(dead_code)]
mod params;
#[path = "src/model/outputs.rs"]
#[allow(dead_code)]
mod outputs;
#[path = "modelDescription/variables.rs"]
mod variables;
#[path = "modelDescription/xml.rs"]
mod xml;
#[path = "modelDescription/documentation.rs"]
mod documentation;
#[path = "modelDescription/presets.rs"]
mod presets;

const NESTED: &str = "STEERING_FMU_NESTED";
const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// 128-bit FNV-1a: a stable fingerprint of the model description, so the GUID changes
/// exactly when the interface does.
fn fingerprint(bytes: &[u8]) -> u128 {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for &b in bytes {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    h
}

fn guid_of(text: &str) -> String {
    let h = fingerprint(text.as_bytes());
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

fn main() {
    for path in ["build.rs", "modelDescription", "src", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={path}");
    }
    println!("cargo:rerun-if-env-changed={NESTED}");
    // The benchmark interposes malloc to count the FMU's allocations: its symbols must be
    // visible to the dynamically loaded FMU.
    println!("cargo:rustc-link-arg-benches=-Wl,--export-dynamic");
    let version = env::var("CARGO_PKG_VERSION").unwrap();
    let draft = xml::model_description(GUID_PLACEHOLDER, &version).expect("write modelDescription.xml");
    let guid = guid_of(&draft);
    let model_description = draft.replace(GUID_PLACEHOLDER, &guid);
    let documentation = documentation::index_html(&guid, &version);

    let out_dir = PathBuf::from(env::var("OUT_DIR").unwrap());
    fs::write(out_dir.join("guid.txt"), &guid).unwrap();
    fs::write(out_dir.join("modelDescription.xml"), &model_description).unwrap();

    if env::var_os(NESTED).is_some() {
        return;
    }
    let manifest_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    let target_dir = env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| manifest_dir.join("target"));
    let library = build_cdylib(&manifest_dir, &target_dir.join("fmu-build"));
    let fmu_dir = target_dir.join("fmu");
    fs::create_dir_all(&fmu_dir).unwrap();
    fs::write(fmu_dir.join("modelDescription.xml"), &model_description).unwrap();
    fs::write(fmu_dir.join("index.html"), &documentation).unwrap();
    fs::write(fmu_dir.join("presets.json"), presets::presets_json()).unwrap();
    let fmu = fmu_dir.join(format!("{}.fmu", variables::MODEL_NAME));
    package(&fmu, &model_description, &documentation, &library);
    println!("cargo:warning=packaged {}", fmu.display());
}

/// Builds the release cdylib in its own target directory and returns the path of the .so.
fn build_cdylib(manifest_dir: &Path, target_dir: &Path) -> PathBuf {
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "--offline", "--manifest-path"])
        .arg(manifest_dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(target_dir)
        .env(NESTED, "1")
        // Settings cargo gives this build script that must not leak into the nested build.
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET")
        .status()
        .expect("while packaging the FMU: could not run the nested cargo build");
    assert!(status.success(), "while packaging the FMU: the nested `cargo build --release --lib` failed");
    let name = format!("{}steering_fmu{}", env::consts::DLL_PREFIX, env::consts::DLL_SUFFIX);
    target_dir.join("release").join(name)
}

fn package(fmu: &Path, model_description: &str, documentation: &str, library: &Path) {
    let binary = fs::read(library).unwrap_or_else(|e| panic!("while packaging the FMU: reading {}: {e}", library.display()));
    let platform = if cfg!(target_os = "windows") { "win64" } else if cfg!(target_os = "macos") { "darwin64" } else { "linux64" };
    let so = format!("binaries/{platform}/{}{}", variables::MODEL_NAME, env::consts::DLL_SUFFIX);
    // Write beside the target, then rename: a reader never sees half an archive.
    let partial = fmu.with_extension("fmu.partial");
    let file = fs::File::create(&partial).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, data) in [
        ("modelDescription.xml", model_description.as_bytes()),
        ("documentation/index.html", documentation.as_bytes()),
        ("resources/presets.json", presets::presets_json().as_bytes()),
        (so.as_str(), binary.as_slice()),
    ] {
        zip.start_file(name, options).unwrap();
        zip.write_all(data).unwrap();
    }
    zip.finish().unwrap();
    fs::rename(&partial, fmu).unwrap();
}
