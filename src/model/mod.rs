//! The physics core: plain Rust, no FFI and no FMI types. One module per physical part,
//! in the order the torque flows from the steering wheel to the wheels.

pub mod assist;
pub mod boost_map;
pub mod cardan;
pub mod contact;
pub mod continuous;
pub mod dynamics;
pub mod friction;
pub mod gear;
pub mod integrator;
pub mod linkage;
pub mod motor;
pub mod outputs;
pub mod params;
pub mod scalar;
pub mod states;
pub mod steer_by_wire;
pub mod tabulated;

pub use boost_map::{BoostMap, MapError};
pub use continuous::Steer;
pub use states::{Anchors, Clutch, ContinuousState, Direction, CONTINUOUS_STATES, RACK_POSITION, STATE_NAMES};
pub use dynamics::{release_kept_tables, Drive, Loads, State, StepError, SteeringSystem};
pub use outputs::{OutputId, Outputs};
pub use params::{ParameterError, ParameterId, Parameters};
