//! Shared by the tests that call the built FMU's C interfaces, FMI 2.0 and FMI 3.0 of the
//! same binary: the .fmu unpacked and its .so opened with libloading, a per-instance log
//! that both standards' logger callbacks write into, an [`Instance`] that frees itself,
//! and [`Standard`], the one driver over both standards' C calls, so that a check written
//! against it runs for both.
//!
//! Per standard: [`fmi2`] (its functions typed by the header, `fmi_sys::fmi2::fmi2XxxTYPE`,
//! its variadic logger, the unpacked [`Fmu`] with the variables) and [`fmi3`] (its functions,
//! its logger, [`fmi3::Fmu3`]). Both standards' call-state tables are in [`table`].
//!
//! [`featured`] is the featured instance, every feature on (also read by the benches, the
//! example, the Python tests and tests/win64/run.sh); [`Variant`] names the instances a
//! whole-FMU property is checked for, and `Instance::initialise_as` starts one.
//!
//! The FMI 2.0 logger relies on the C calling convention of variadic calls on Linux x86_64
//! (System V) and aarch64; the tests that use this module build only there.

#![allow(dead_code)]

pub mod featured;
pub mod fmi2;
pub mod fmi3;
pub mod jacobian;
pub mod rng;
pub mod standard;
pub mod table;

use std::ffi::{c_char, CStr};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub use fmi2::*;
#[allow(unused_imports)]
pub use standard::*;
#[allow(unused_imports)]
pub use table::{Allow, State};

/// A status of either standard: their numbers agree (OK 0, Warning 1, Discard 2, Error 3,
/// Fatal 4), and fmi_sys types both as `u32`.
pub type Status = u32;
pub const OK: Status = fmi_sys::fmi2::fmi2Status_fmi2OK;
pub const DISCARD: Status = fmi_sys::fmi2::fmi2Status_fmi2Discard;
pub const ERROR: Status = fmi_sys::fmi2::fmi2Status_fmi2Error;
const _: () = assert!(OK == fmi_sys::fmi3::fmi3Status_fmi3OK && DISCARD == fmi_sys::fmi3::fmi3Status_fmi3Discard);
const _: () = assert!(ERROR == fmi_sys::fmi3::fmi3Status_fmi3Error);

/// The master's communication step, s.
pub const H: f64 = 1e-3;

/// The number of continuous states the FMU declares (Model Exchange), whatever its
/// parameters: the steering wheel, the column, the rack, the assist's lag, the motor's
/// rotor and the torque sensor's filter, then steer-by-wire's rack motor's rotor and rack
/// loop (tests/model_description.rs pins their names).
pub const NX: usize = 15;

/// The packaged FMU. build.rs writes it to `<target dir>/fmu/SteeringSystem.fmu` whenever
/// this test binary is built; the target dir is `CARGO_TARGET_DIR` (relative paths taken
/// from the manifest directory, as build.rs does) or `<manifest>/target`.
pub fn fmu_path() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .or_else(|| option_env!("CARGO_TARGET_DIR").map(PathBuf::from));
    let path = match target_dir {
        Some(dir) => manifest.join(dir).join("fmu").join("SteeringSystem.fmu"),
        None => PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/target/fmu/SteeringSystem.fmu")),
    };
    assert!(path.is_file(), "{} is missing: build.rs should have packaged it", path.display());
    path
}

// ---------------------------------------------------------------------------------------
// The log
// ---------------------------------------------------------------------------------------

/// One call of a logger callback.
#[derive(Debug, Clone)]
#[allow(dead_code)] // every field shows in assertion messages
pub struct Message {
    /// The instance name FMI 2.0's logger is given (FMI 3.0's is given none: empty).
    pub instance: String,
    pub status: Status,
    pub category: String,
    /// FMI 2.0's printf format (FMI 3.0's logger takes the text as it is: None).
    pub format: Option<String>,
    pub text: String,
}

/// What an instance's environment pointer points to.
#[derive(Default)]
pub struct Log {
    pub messages: Mutex<Vec<Message>>,
    /// Calls of FMI 3.0's intermediate-update callback (the FMU must never make one).
    pub intermediate_updates: Mutex<usize>,
}

impl Log {
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }

    fn push(&self, message: Message) {
        self.messages.lock().unwrap().push(message);
    }
}

/// # Safety
/// `p` must be null or a NUL-terminated string.
pub unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<null>".into()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The table of a standard's exported functions, each typed by the header, its loader,
/// and the list of what each does: `exports!(Api, "doc", fmi2Xxx: fmi2XxxTYPE => Op, ...)`
/// makes `Api` and `Api::CALLS` (see [`Standard::CALLS`]).
macro_rules! exports {
    ($api:ident, $doc:literal, $($name:ident: $ty:ident => $op:ident),* $(,)?) => {
        #[doc = $doc]
        #[allow(non_snake_case)]
        pub struct $api { $(pub $name: $ty,)* }

        impl $api {
            /// Every function with the op it performs, in the order of the header.
            pub const CALLS: &'static [(&'static str, Op)] = &[$((stringify!($name), Op::$op),)*];

            /// # Safety
            /// `library` must export the functions with the header's signatures.
            pub unsafe fn load(library: &libloading::Library) -> $api {
                $api { $($name: {
                    let symbol = unsafe { library.get::<$ty>(concat!(stringify!($name), "\0").as_bytes()) }
                        .unwrap_or_else(|e| panic!("{} is not exported: {e}", stringify!($name)));
                    assert!(symbol.is_some(), "{} is null", stringify!($name));
                    *symbol
                },)* }
            }
        }
    };
}
pub(crate) use exports;

/// A number from the environment (the fuzzers' FUZZ_CALLS, FUZZ_SEED, FREE_CYCLES), or the
/// default.
pub fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

pub fn deg(x: f64) -> f64 {
    x.to_radians()
}
