//! A steering system as an FMI 2.0 and FMI 3.0 unit.
//!
//! [`model`] holds the physics (Cardan joints, gear, linkage, dynamics, integrator) with no
//! knowledge of FMI. `adapter` is what every FMI interface shares (instances, the state
//! tables, value references through the one variable table, saved states, logging), and
//! `fmi2` and `fmi3` export the C functions of the two standards over it, from one library.

pub mod model;

mod adapter;
mod fmi2;
mod fmi3;
