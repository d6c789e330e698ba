//! The kinematics tables: the position-only kinematics tabulated for stepping (the Cardan
//! joints' output over the steering-wheel angle; the rack equation's terms and the wheel
//! angles over the rack position), the cells and tolerances they are fitted to, and the
//! shelves that share them between systems with the same kinematics. The system fits and
//! reads them in kinematics.rs.

use std::sync::Arc;

use crate::model::cardan::{CardanTable, DoubleCardan};
use crate::model::linkage::TieRodLinkage;
use crate::model::tabulated::{Shelf, Table};

/// The position-only kinematics tabulated for stepping (`SteeringSystem::tabulated`),
/// each None where it could not be tabulated. Shared between copies of the system and
/// between systems with the same kinematics ([`Shelf`]).
#[derive(Clone)]
pub(super) struct KinematicTables {
    /// The Cardan joints' output angle and ratio at a steering-wheel angle.
    pub(super) cardan: Arc<Option<CardanTable>>,
    /// What depends on the rack position.
    pub(super) rack: Arc<RackTables>,
    /// Steer-by-wire's command path: the rack position at a mean road-wheel angle and
    /// `ds / d delta_m` there (the inverse of the mean wheel angle over the travel), for
    /// steer-by-wire only.
    pub(super) command: Option<Arc<Option<Table<2>>>>,
}

/// The tables of the rack position, each None where it could not be tabulated.
pub(super) struct RackTables {
    /// `RackTerms`, in the order of `RackTerms::to_array`.
    pub(super) terms: Option<Table<4>>,
    /// The wheel angles (left, right).
    pub(super) wheels: Option<Table<2>>,
}

/// The tables, if built: equal whenever the parameters are (they are a function of them).
/// One reference count for both, so a copy of the system (a saved FMU state) counts once.
#[derive(Clone, Default)]
pub(super) struct Tables(pub(super) Option<Arc<KinematicTables>>);

/// What the rack table is a function of: the linkage, the rack mass and the kingpin
/// inertia.
#[derive(Clone, Copy, PartialEq)]
pub(super) struct RackKey(pub(super) TieRodLinkage, pub(super) f64, pub(super) f64);

/// The tables built last, shared by every system with the same kinematics (a sweep over
/// the joints' angles keeps its rack table; a change of a damping or an assist gain, or a
/// new instance of the same car, builds none).
pub(super) static CARDAN_TABLES: Shelf<DoubleCardan, Option<CardanTable>> = Shelf::new();
pub(super) static RACK_TABLES: Shelf<RackKey, RackTables> = Shelf::new();
pub(super) static COMMAND_TABLES: Shelf<TieRodLinkage, Option<Table<2>>> = Shelf::new();

/// Drops the tables kept for systems yet to be built (those of live systems stay with
/// them): for a library about to be unloaded, which would otherwise leave them behind.
pub fn release_kept_tables() {
    CARDAN_TABLES.clear();
    RACK_TABLES.clear();
    COMMAND_TABLES.clear();
}

impl PartialEq for Tables {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Tables {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            None => f.write_str("exact"),
            Some(t) => write!(f, "tabulated (cardan: {}, rack: {}, wheels: {})", t.cardan.is_some(), t.rack.terms.is_some(), t.rack.wheels.is_some()),
        }
    }
}

/// The coarse cells of the rack table, m, centred on straight ahead, and how many times each
/// may be halved where it misses its tolerance (to 31 um; the linkage's rates need it
/// near the ends of the travel, where the triangles approach the toggle).
pub(super) const RACK_TABLE_CELL: f64 = 4.0e-3;
pub(super) const RACK_TABLE_DEPTH: u32 = 7;
/// How far beyond the travel limit the rack table reaches, m: an end stop is entered by
/// millimetres at most, and beyond the table the terms are computed in full.
pub(super) const RACK_TABLE_MARGIN: f64 = 5.0e-3;
/// What the rack table may differ from the exact terms by, relative to each term's largest
/// magnitude over the travel, in the order of `RackTerms::to_array`. The inertia's slope
/// `M'/2` comes from the linkage's second derivatives, whose own rounding near the ends
/// of the travel is some 2e-14 of their scale; it enters the rack equation times
/// `s_dot^2`.
pub(super) const RACK_TABLE_TOLERANCE: [f64; 4] = [2e-14, 2e-14, 2e-14, 5e-14];
/// What the wheel-angle table may differ from the exact angles by, rad.
pub(super) const WHEEL_ANGLE_TOLERANCE: f64 = 1e-14;
/// The coarse cells of the command table, rad of mean road-wheel angle (about the rack
/// table's 4 mm on centre), and how often each may be halved.
pub(super) const COMMAND_TABLE_CELL: f64 = 0.03;
pub(super) const COMMAND_TABLE_DEPTH: u32 = 7;
/// What the command table may differ from the linkage's exact inverse by: the rack position
/// to 1e-15 m (what the wheel-angle table's 1e-14 rad is worth in rack travel, at the
/// linkage's 7 to 10 rad/m), `ds / d delta_m` to 2e-14 of its largest magnitude.
pub(super) const COMMAND_TABLE_TOLERANCE: [f64; 2] = [1e-15, 2e-14];
