//! The car the steering system is driven by, as a physics core of its own: the harness's
//! 2-DOF single-track car, packaged as the second FMU of the build (SingleTrackCar.fmu),
//! with the harness car's low-speed steering moments (the weight's aligning moment, the
//! tyres' bore torque). Plain Rust, no FFI and no FMI types, and nothing of the steering
//! core: the adapter's `car` module makes an FMU of it.

pub mod bore_patch;
pub mod discretisation;
pub mod parameters;
pub mod single_track;
pub mod weight_moment;

pub use bore_patch::BorePatch;
pub use discretisation::{Discretisation, StepError, MAX_SCALED_STEP};
pub use parameters::{ParameterId, Parameters};
pub use single_track::{Outputs, Patches, SingleTrack, State, TyreForces, WheelAngles};
pub use weight_moment::WeightMoment;
