//! A steering system as an FMI 2.0 Co-Simulation unit.
//!
//! [`model`] holds the physics (Cardan joints, gear, linkage, dynamics, integrator) with no
//! knowledge of FMI. `adapter` is what every FMI interface shares (instances, the state
//! tables, value references through the one variable table, saved states, logging), and
//! `fmi2` exports the C functions of the standard over it.

pub mod model;

mod adapter;
mod fmi2;
