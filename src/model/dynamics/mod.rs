//! The equations of motion of the steering system (DESIGN.md sections 2.4 and 5) and what
//! it reports at a communication point.
//!
//! The manual system (no assist, no friction) has two inertias joined by the gear
//! compliance: the steering wheel (with the input shaft) and the rack, which carries the
//! wheels about their kingpins through the linkage, so its generalised inertia
//! `M(s) = m_r + J_kp (delta_L'^2 + delta_R'^2)` depends on position:
//!
//! ```text
//! J_sw omega_sw_dot = T_d - c_sw omega_sw - T_fc - i_u T_g
//! M(s) s_ddot + M'(s) s_dot^2 / 2 = q(s) T_g - c_r s_dot - F_fr + F_ext + F_stop(s, s_dot)
//! ```
//!
//! With power assist the steering wheel and the lower column are two bodies joined by the
//! torsion bar, and the lower column is the Cardan chain's input shaft:
//!
//! ```text
//! T_tb = k_tb (theta_sw - theta_c) + c_tb (omega_sw - omega_c)
//! J_sw omega_sw_dot = T_d - c_sw omega_sw - T_tb
//! J_c omega_c_dot  = T_tb - c_c omega_c - T_fc + T_a,col - i_u (T_g - T_a,pin)
//! M s_ddot + M' s_dot^2/2 = q(s) (T_g + T_a,rack) - c_r s_dot - F_fr + F_ext + F_stop
//! ```
//!
//! In angle input the steering wheel follows a prescribed path. The manual system without
//! friction is integrated on its own small state (the rack alone in angle input, four
//! states in torque input): the study's system at the cost it always had. Everything else
//! is integrated on the full state of nine.
//!
//! The equations at one instant ([`SteeringSystem::balance`]) and what is reported
//! ([`SteeringSystem::outputs`]) are generic over the scalar
//! ([`Real`](super::scalar::Real)): in `f64` they are the simulation, in dual numbers their
//! exact directional derivatives (see [`super::continuous`]).
//!
//! Each part has a room of its own:
//! - `system.rs`: the system's parts, its build (the checks of the parameters together) and
//!   the internal step its fastest mode allows;
//! - `tables.rs`: the kinematics tables, their tolerances and their shelves;
//!   `kinematics.rs`: the kinematics the system steps and reports with, from the tables or
//!   in full;
//! - `rack.rs`: the rack's equation, its end stops and its generalised inertia;
//! - `column.rs`: the column's balance, rigid or on the torsion bar with the assist, and the
//!   full equations at one instant;
//! - `inputs.rs`: what the driver and the car do; `state.rs`: the state stepped on;
//! - `stepping.rs`: the two stepping paths and their substeps;
//! - `energy.rs`: the energy; `rest.rs`: the rest state;
//! - `report.rs`: what is reported, and its directional derivatives;
//! - `actuator.rs`: a motor at the shaft it drives (the assist's, and steer-by-wire's two);
//! - `by_wire_parts.rs`: steer-by-wire's parts and their build; `by_wire.rs`: its drive
//!   train with the column cut, the feel, the clutch;
//!   `by_wire_command.rs`: its command path (the law through the linkage's inverse to a
//!   rack position) and the inverses it needs.

mod actuator;
mod by_wire;
mod by_wire_command;
mod by_wire_parts;
mod column;
mod energy;
mod inputs;
mod kinematics;
mod rack;
mod report;
mod rest;
mod state;
mod stepping;
mod system;
mod tables;

pub use inputs::{Drive, Loads};
pub use state::State;
pub use stepping::{StepError, MAX_SUBSTEPS};
pub use system::{SteeringSystem, MAX_INTERNAL_STEP, MIN_INTERNAL_STEP};
pub use tables::release_kept_tables;
pub(super) use column::Bristles;
pub(super) use inputs::{LoadValues, WheelMotion};
pub(super) use state::Full;

#[cfg(test)]
mod testing;
