//! A steering system as an FMI 2.0 Co-Simulation unit.
//!
//! [`model`] holds the physics (Cardan joints, gear, linkage, dynamics, integrator) with no
//! knowledge of FMI; `fmi2` is the thin adapter that exports the C functions of the standard
//! and maps value references onto the model through the one variable table.

pub mod model;

mod fmi2;
