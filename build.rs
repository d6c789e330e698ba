//! Build script: writes both model descriptions (FMI 2.0 and FMI 3.0) and the documentation
//! page from the variable table, hands the GUID and the instantiation token to the crate,
//! and packages target/fmu/SteeringSystem.fmu (FMI 2.0, Model Exchange and Co-Simulation)
//! and target/fmu/SteeringSystem-fmi3.fmu (FMI 3.0, the same) around the same binaries:
//! the one cdylib exports the fmi2* and the fmi3* functions. The same binaries, renamed,
//! make a third archive, target/fmu/SingleTrackCar.fmu (FMI 2.0 Co-Simulation), with the
//! car's model description and page from its own table (modelDescription/car.rs) and its
//! own GUID: the library tells the two models apart by the GUID at fmi2Instantiate.
//! Around the two FMI 2.0 archives it writes target/fmu/SteeringCar.ssp, the closed loop as
//! an SSP with the presets as parameter sets (modelDescription/ssp.rs), and those parameter
//! sets again as target/fmu/presets/<name>.ssv.
//!
//! Packaging needs the crate's own cdylib, which does not exist yet while this script runs.
//! So the script builds it once more in a nested `cargo build --release --lib` with a target
//! directory of its own (target/fmu-build), then zips it. The nested build runs this script
//! too; the environment variable STEERING_FMU_NESTED stops it from recursing. Each library
//! is built once and zipped into both archives, under FMI 2.0's and FMI 3.0's folder names.
//! A third nested build, of the crate's program src/bin/documentation_figures (in the same
//! target directory, so only its link is new), draws the page's figures from the physics
//! core; modelDescription/figures.rs runs it and the page inlines them.
//!
//! On a Linux host a second nested build cross-compiles the cdylib for Windows
//! (x86_64-pc-windows-gnu with mingw-w64, same target directory), so the .fmu carries
//! binaries/win64/SteeringSystem.dll beside binaries/linux64/SteeringSystem.so. Without the
//! cross toolchain the build fails and says to run scripts/setup.sh.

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
#[path = "modelDescription/structure.rs"]
mod structure;
#[path = "modelDescription/xml.rs"]
mod xml;
#[path = "modelDescription/xml3.rs"]
mod xml3;
#[path = "modelDescription/documentation.rs"]
mod documentation;
#[path = "modelDescription/figures.rs"]
mod figures;
#[path = "modelDescription/presets.rs"]
mod presets;
// The car's table takes its parameters' names and defaults from the car core's list.
#[path = "src/vehicle/parameters.rs"]
#[allow(dead_code)]
mod car_parameters;
#[path = "modelDescription/car.rs"]
mod car;
#[path = "modelDescription/car_xml.rs"]
mod car_xml;
#[path = "modelDescription/car_documentation.rs"]
mod car_documentation;
// SteeringCar.ssp: both FMUs connected, with the presets as parameter sets.
#[path = "modelDescription/ssp.rs"]
mod ssp;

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
    for path in ["build.rs", "modelDescription", "src", "resources", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={path}");
    }
    println!("cargo:rerun-if-env-changed={NESTED}");
    // The benchmark interposes malloc to count the FMU's allocations: its symbols must be
    // visible to the dynamically loaded FMU.
    println!("cargo:rustc-link-arg-benches=-Wl,--export-dynamic");
    let version = env::var("CARGO_PKG_VERSION").unwrap();
    // Each model description's token fingerprints that document (with the placeholder in
    // its place), so it changes exactly when that interface does.
    let draft = xml::model_description(GUID_PLACEHOLDER, &version).expect("write modelDescription.xml");
    let guid = guid_of(&draft);
    let model_description = draft.replace(GUID_PLACEHOLDER, &guid);
    let draft3 = xml3::model_description(GUID_PLACEHOLDER, &version).expect("write the FMI 3.0 modelDescription.xml");
    let token = guid_of(&draft3);
    let model_description3 = draft3.replace(GUID_PLACEHOLDER, &token);
    let car_draft = car_xml::model_description(GUID_PLACEHOLDER, &version).expect("write the car's modelDescription.xml");
    let car_guid = guid_of(&car_draft);
    let car_model_description = car_draft.replace(GUID_PLACEHOLDER, &car_guid);
    let car_documentation = car_documentation::index_html(&car_guid, &version);

    let out_dir = PathBuf::from(env::var("OUT_DIR").unwrap());
    fs::write(out_dir.join("guid.txt"), &guid).unwrap();
    fs::write(out_dir.join("car_guid.txt"), &car_guid).unwrap();
    fs::write(out_dir.join("instantiation_token.txt"), &token).unwrap();
    fs::write(out_dir.join("modelDescription.xml"), &model_description).unwrap();
    fs::write(out_dir.join("modelDescription-fmi3.xml"), &model_description3).unwrap();
    fs::write(out_dir.join(format!("modelDescription-{}.xml", car::MODEL_NAME)), &car_model_description).unwrap();

    if env::var_os(NESTED).is_some() {
        return;
    }
    let manifest_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    let target_dir = env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| manifest_dir.join("target"));
    let fmu_build = target_dir.join("fmu-build");
    // (platform, library): each built once, packaged twice.
    let libraries: Vec<(Platform, PathBuf)> = platforms()
        .into_iter()
        .map(|p| {
            let library = build_cdylib(&manifest_dir, &fmu_build, &p);
            (p, library)
        })
        .collect();
    // The page's figures come from the crate's own program, built beside the host library.
    let figures = figures::draw(nested_build(&manifest_dir, &fmu_build), &fmu_build);
    let documentation = documentation::index_html(&guid, &token, &version, &figures);
    let binaries = |folder: fn(&Platform) -> &'static str, model: &str| -> Vec<(String, PathBuf)> {
        libraries.iter().map(|(p, library)| (format!("binaries/{}/{model}{}", folder(p), p.suffix), library.clone())).collect()
    };
    let fmu_dir = target_dir.join("fmu");
    fs::create_dir_all(&fmu_dir).unwrap();
    fs::write(fmu_dir.join("modelDescription.xml"), &model_description).unwrap();
    fs::write(fmu_dir.join("modelDescription-fmi3.xml"), &model_description3).unwrap();
    fs::write(fmu_dir.join("index.html"), &documentation).unwrap();
    fs::write(fmu_dir.join("presets.json"), presets::presets_json()).unwrap();
    fs::write(fmu_dir.join(format!("modelDescription-{}.xml", car::MODEL_NAME)), &car_model_description).unwrap();
    fs::write(fmu_dir.join(format!("index-{}.html", car::MODEL_NAME)), &car_documentation).unwrap();
    // The steering's resources: the presets, and the files of the repository's resources
    // folder (the presets' boost maps), each as (path in the archive, content).
    let mut presets = vec![("resources/presets.json".to_string(), presets::presets_json().into_bytes())];
    for (name, path) in resource_files(&manifest_dir.join("resources")) {
        let content = fs::read(&path).unwrap_or_else(|e| panic!("while packaging the FMU: reading {}: {e}", path.display()));
        presets.push((name, content));
    }
    for (fmu, model_description, documentation, resources, binaries) in [
        (
            fmu_dir.join(format!("{}.fmu", variables::MODEL_NAME)),
            &model_description,
            &documentation,
            &presets[..],
            binaries(|p| p.fmi2_dir, variables::MODEL_NAME),
        ),
        (
            fmu_dir.join(format!("{}-fmi3.fmu", variables::MODEL_NAME)),
            &model_description3,
            &documentation,
            &presets[..],
            binaries(|p| p.fmi3_dir, variables::MODEL_NAME),
        ),
        (
            fmu_dir.join(format!("{}.fmu", car::MODEL_NAME)),
            &car_model_description,
            &car_documentation,
            &[][..],
            binaries(|p| p.fmi2_dir, car::MODEL_NAME),
        ),
    ] {
        package(&fmu, model_description, documentation, resources, &binaries);
        println!("cargo:warning=packaged {}", fmu.display());
    }
    package_ssp(&fmu_dir);
}

/// One binary of the .fmu.
struct Platform {
    /// Its folder under binaries/ in an FMI 2.0 .fmu.
    fmi2_dir: &'static str,
    /// Its folder in an FMI 3.0 .fmu.
    fmi3_dir: &'static str,
    /// The Rust target to cross-build for; None builds for the host.
    target: Option<&'static str>,
    /// Prefix and suffix of the library's file name.
    prefix: &'static str,
    suffix: &'static str,
}

const WIN64: &str = "x86_64-pc-windows-gnu";
/// The mingw-w64 C compiler: the linker of the win64 build, and the source of the include
/// folder bindgen needs (mm_malloc.h).
const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

/// The host's binary, and on a Linux host the win64 binary too.
fn platforms() -> Vec<Platform> {
    let (fmi2_dir, fmi3_dir) = if cfg!(target_os = "windows") {
        ("win64", "x86_64-windows")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "x86_64-darwin")
    } else {
        ("linux64", "x86_64-linux")
    };
    let mut list =
        vec![Platform { fmi2_dir, fmi3_dir, target: None, prefix: env::consts::DLL_PREFIX, suffix: env::consts::DLL_SUFFIX }];
    if cfg!(target_os = "linux") {
        list.push(Platform { fmi2_dir: "win64", fmi3_dir: "x86_64-windows", target: Some(WIN64), prefix: "", suffix: ".dll" });
    }
    list
}

fn missing_toolchain(what: &str) -> ! {
    panic!(
        "while packaging the FMU: the win64 binary (target {WIN64}) needs {what}. \
         Run scripts/setup.sh, which installs Rust's {WIN64} target, mingw-w64 and wine."
    )
}

/// The environment the cross build needs, checked before cargo starts: Rust's standard
/// library for the target, the mingw-w64 linker, and bindgen's extra include folder.
fn cross_env(target: &str) -> Vec<(String, String)> {
    let rustc = env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let libdir = Command::new(&rustc).args(["--print", "target-libdir", "--target", target]).output().ok();
    let libdir = libdir.filter(|o| o.status.success()).map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let has_std = libdir.and_then(|d| fs::read_dir(d).ok()).is_some_and(|mut entries| {
        entries.any(|e| e.is_ok_and(|e| e.file_name().to_string_lossy().starts_with("libstd-")))
    });
    if !has_std {
        missing_toolchain(&format!("Rust's standard library for {target} (`rustup target add {target}`)"));
    }
    let include = Command::new(MINGW_GCC).arg("-print-file-name=include").output();
    let include = match include {
        Ok(o) if o.status.success() => PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()),
        _ => missing_toolchain(&format!("the mingw-w64 C compiler `{MINGW_GCC}`, not found on PATH")),
    };
    if !include.join("mm_malloc.h").is_file() {
        missing_toolchain(&format!("mingw-w64's GCC include folder, which `{MINGW_GCC} -print-file-name=include` did not find"));
    }
    let var = |prefix: &str| format!("{prefix}_{}", target.replace('-', "_"));
    let mut vars = Vec::new();
    for (name, value) in [
        (var("BINDGEN_EXTRA_CLANG_ARGS"), format!("-I{}", include.display())),
        (var("CARGO_TARGET").to_uppercase() + "_LINKER", MINGW_GCC.to_string()),
    ] {
        // A setting of the caller's own wins.
        if env::var_os(&name).is_none() {
            vars.push((name, value));
        }
    }
    vars
}

/// Downloads the crates only the cross target needs (windows-link and the like), which the
/// outer build did not fetch, so that the nested build can stay `--offline`. A no-op once
/// they are in cargo's cache; `--locked`: Cargo.lock is never changed.
fn fetch(manifest_dir: &Path, target: &str) {
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["fetch", "--locked", "--target", target, "--manifest-path"])
        .arg(manifest_dir.join("Cargo.toml"))
        .status()
        .unwrap_or_else(|e| panic!("while packaging the FMU: could not run `cargo fetch --target {target}`: {e}"));
    assert!(status.success(), "while packaging the FMU: `cargo fetch --locked --target {target}` failed (offline? run it once with network)");
}

/// A nested `cargo build --release` of this crate in `target_dir` (what to build is the
/// caller's to add), with STEERING_FMU_NESTED set so that this script does not recurse, and
/// with the feature that builds the figures program, so that the library's build is the one
/// the program links.
fn nested_build(manifest_dir: &Path, target_dir: &Path) -> Command {
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .args(["build", "--release", "--offline", "--features", "documentation-figures", "--manifest-path"])
        .arg(manifest_dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(target_dir)
        .env(NESTED, "1")
        // Settings cargo gives this build script that must not leak into the nested build.
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET");
    command
}

/// Builds the release cdylib for one platform in its own target directory and returns
/// the path of the library.
fn build_cdylib(manifest_dir: &Path, target_dir: &Path, platform: &Platform) -> PathBuf {
    let mut command = nested_build(manifest_dir, target_dir);
    command.arg("--lib");
    let mut out_dir = target_dir.to_path_buf();
    if let Some(target) = platform.target {
        let env = cross_env(target);
        fetch(manifest_dir, target);
        command.args(["--target", target]).envs(env);
        out_dir.push(target);
    }
    let what = format!("`cargo build --release --lib{}`", platform.target.map_or(String::new(), |t| format!(" --target {t}")));
    let status = command.status().unwrap_or_else(|e| panic!("while packaging the FMU: could not run the nested {what}: {e}"));
    assert!(status.success(), "while packaging the FMU: the nested {what} failed");
    out_dir.join("release").join(format!("{}steering_fmu{}", platform.prefix, platform.suffix))
}

/// The files of the repository's resources folder (the presets' boost maps), each as (path
/// in the archive, file to read), in a fixed order.
fn resource_files(folder: &Path) -> Vec<(String, PathBuf)> {
    fn walk(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) {
        let mut entries: Vec<PathBuf> = fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("while packaging the FMU: reading {}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            let name = format!("{prefix}/{}", path.file_name().unwrap().to_string_lossy());
            if path.is_dir() {
                walk(&path, &name, out);
            } else {
                out.push((name, path));
            }
        }
    }
    let mut files = Vec::new();
    walk(folder, "resources", &mut files);
    files
}

/// Writes one .fmu (FMI 2.0 or 3.0: the same layout but for the binaries' folder names):
/// the model description, the documentation page, the resources given as (path in the
/// archive, content) and the binaries, given as (path in the archive, file to read).
fn package(fmu: &Path, model_description: &str, documentation: &str, resources: &[(String, Vec<u8>)], binaries: &[(String, PathBuf)]) {
    let mut entries = vec![
        ("modelDescription.xml".to_string(), model_description.as_bytes().to_vec()),
        ("documentation/index.html".to_string(), documentation.as_bytes().to_vec()),
    ];
    entries.extend(resources.iter().cloned());
    for (name, library) in binaries {
        let binary = fs::read(library).unwrap_or_else(|e| panic!("while packaging the FMU: reading {}: {e}", library.display()));
        entries.push((name.clone(), binary));
    }
    write_zip(fmu, &entries);
}

/// Writes a zip archive of (path in the archive, content), deflated, with fixed times so that
/// the same content gives the same bytes.
fn write_zip(archive: &Path, entries: &[(String, Vec<u8>)]) {
    // Write beside the target, then rename: a reader never sees half an archive.
    let mut partial = archive.as_os_str().to_owned();
    partial.push(".partial");
    let file = fs::File::create(&partial).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, data) in entries {
        zip.start_file(name.as_str(), options).unwrap();
        zip.write_all(data).unwrap();
    }
    zip.finish().unwrap();
    fs::rename(&partial, archive).unwrap();
}

/// Writes target/fmu/SteeringCar.ssp around the two FMI 2.0 archives just packaged, and each
/// preset's parameter set beside presets.json as target/fmu/presets/<name>.ssv (the same
/// files as in the archive).
fn package_ssp(fmu_dir: &Path) {
    let documents = ssp::documents().expect("write the SSP's documents");
    let presets_dir = fmu_dir.join("presets");
    fs::create_dir_all(&presets_dir).unwrap();
    let mut entries: Vec<(String, Vec<u8>)> = documents.into_iter().map(|(name, text)| (name, text.into_bytes())).collect();
    for (name, content) in &entries {
        if let Some(file) = name.strip_prefix(ssp::PRESETS_DIR) {
            fs::write(presets_dir.join(file), content).unwrap();
        }
    }
    for (name, fmu) in [(ssp::STEERING_FMU, variables::MODEL_NAME), (ssp::CAR_FMU, car::MODEL_NAME)] {
        let path = fmu_dir.join(format!("{fmu}.fmu"));
        let bytes = fs::read(&path).unwrap_or_else(|e| panic!("while packaging {}: reading {}: {e}", ssp::ARCHIVE, path.display()));
        entries.push((name.to_string(), bytes));
    }
    let archive = fmu_dir.join(ssp::ARCHIVE);
    write_zip(&archive, &entries);
    println!("cargo:warning=packaged {}", archive.display());
}
