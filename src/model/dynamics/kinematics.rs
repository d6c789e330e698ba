//! The position-only kinematics the system steps and reports with (the Cardan joints'
//! output, the rack equation's position-only terms, the wheel angles): from the tables of
//! tables.rs where they have a cell, computed in full elsewhere; and
//! [`SteeringSystem::tabulated`], which fits those tables to the exact kinematics.

use std::sync::Arc;

use crate::model::cardan::CardanKinematics;
use crate::model::tabulated::Table;

use super::rack::RackTerms;
use super::system::SteeringSystem;
use super::tables::{
    KinematicTables, RackKey, RackTables, Tables, CARDAN_TABLES, COMMAND_TABLES, COMMAND_TABLE_CELL, COMMAND_TABLE_DEPTH,
    COMMAND_TABLE_TOLERANCE, RACK_TABLES, RACK_TABLE_CELL, RACK_TABLE_DEPTH, RACK_TABLE_MARGIN, RACK_TABLE_TOLERANCE,
    WHEEL_ANGLE_TOLERANCE,
};

impl SteeringSystem {
    /// The system with its position-only kinematics tabulated
    /// ([`crate::model::tabulated`]): the Cardan joints' output angle and ratio over half a
    /// turn, the rack equation's [`RackTerms`] and the wheel angles over the travel. Stepping
    /// then evaluates polynomials instead of `sin_cos`, square roots and divisions, and gives
    /// the exact kinematics' results to within the tables' tolerances (1e-14 to 5e-14 of
    /// each term's scale); where a table has no cell (joints bent too far to tabulate, the
    /// rack beyond the travel) the terms are computed in full. Building the tables takes
    /// about a millisecond, so [`Self::build`], which checks parameters, leaves them out,
    /// and they are kept on a [`Shelf`](crate::model::tabulated::Shelf) for the next system
    /// with the same kinematics.
    pub fn tabulated(mut self) -> Self {
        let cardan = CARDAN_TABLES.get_or_build(self.cardan, || self.cardan.tabulate());
        let p = &self.parameters;
        let rack = RACK_TABLES.get_or_build(RackKey(self.linkage, self.rack_mass, p.kingpin_inertia), || self.rack_tables());
        let command = self.by_wire.is_some().then(|| COMMAND_TABLES.get_or_build(self.linkage, || self.command_table()));
        self.tables = Tables(Some(Arc::new(KinematicTables { cardan, rack, command })));
        self
    }

    /// Steer-by-wire's command table: over the linkage's range of mean wheel angles, the
    /// rack position there (its exact inverse, Newton on the tie-rod geometry) and
    /// `ds / d delta_m`, to [`COMMAND_TABLE_TOLERANCE`]. Cells across the ends of the range,
    /// where the inverse holds the rack at its travel, miss and are left out (the command is
    /// solved for there).
    fn command_table(&self) -> Option<Table<2>> {
        let linkage = &self.linkage;
        let (low, high) = linkage.mean_angle_range();
        let inverse = |mean_angle: f64| {
            if !(mean_angle > low && mean_angle < high) {
                return [f64::NAN; 2];
            }
            let s: f64 = linkage.rack_position_for_mean_angle(mean_angle);
            [s, 1.0 / linkage.rates(s).ratio()]
        };
        let scale = (0..=100).map(|k| inverse(low + (high - low) * (0.005 + 0.99 * k as f64 / 100.0))[1].abs()).fold(0.0, f64::max);
        let tolerance = [COMMAND_TABLE_TOLERANCE[0], (COMMAND_TABLE_TOLERANCE[1] * scale).max(f64::MIN_POSITIVE)];
        Table::fit(0.0, (low, high), COMMAND_TABLE_CELL, COMMAND_TABLE_DEPTH, inverse, tolerance)
    }

    /// Steer-by-wire's rack position at mean road-wheel angle `mean_angle` and `ds / d
    /// delta_m` there, from the command table; None where it has no cell (or no table).
    #[inline]
    pub(super) fn command_at(&self, mean_angle: f64) -> Option<[f64; 2]> {
        self.tables.0.as_ref()?.command.as_ref()?.as_ref().as_ref()?.at(mean_angle)
    }

    /// [`RackTerms`] and the wheel angles over the travel and [`RACK_TABLE_MARGIN`] beyond:
    /// each term to its [`RACK_TABLE_TOLERANCE`] of its largest magnitude over the travel,
    /// the wheel angles to [`WHEEL_ANGLE_TOLERANCE`].
    fn rack_tables(&self) -> RackTables {
        let travel = self.parameters.travel_limit;
        let terms = |s: f64| self.rack_terms(s).to_array();
        let scale = self.across_travel().map(terms).fold([0.0f64; 4], |scale, at| std::array::from_fn(|i| scale[i].max(at[i].abs())));
        let tolerance = std::array::from_fn(|i| (RACK_TABLE_TOLERANCE[i] * scale[i]).max(f64::MIN_POSITIVE));
        let reach = travel + RACK_TABLE_MARGIN;
        let wheels = |s: f64| {
            let k = self.linkage.kinematics(s);
            [k.left.angle, k.right.angle]
        };
        RackTables {
            terms: Table::fit(0.0, (-reach, reach), RACK_TABLE_CELL, RACK_TABLE_DEPTH, terms, tolerance),
            wheels: Table::fit(0.0, (-reach, reach), RACK_TABLE_CELL, RACK_TABLE_DEPTH, wheels, [WHEEL_ANGLE_TOLERANCE; 2]),
        }
    }

    /// Both wheel angles at rack position `s` (left, right), rad, as every output of the
    /// simulation reports them: from the table, or in full. Exactly zero at straight ahead.
    #[inline]
    pub fn wheel_angles(&self, rack_position: f64) -> (f64, f64) {
        match self.tables.0.as_ref().and_then(|t| t.rack.wheels.as_ref()?.at(rack_position)) {
            Some([left, right]) => (left, right),
            None => {
                let k = self.linkage.kinematics(rack_position);
                (k.left.angle, k.right.angle)
            }
        }
    }

    /// Whether [`Self::tabulated`] made this system's tables.
    pub fn is_tabulated(&self) -> bool {
        self.tables.0.is_some()
    }

    /// The Cardan joints' output angle and ratio at `theta_sw` for stepping: from the
    /// table, or in full.
    #[inline(always)]
    pub(super) fn shaft_at(&self, steering_wheel_angle: f64) -> CardanKinematics {
        self.tables
            .0
            .as_ref()
            .and_then(|t| t.cardan.as_ref().as_ref()?.at(steering_wheel_angle))
            .unwrap_or_else(|| self.cardan.drive_kinematics(steering_wheel_angle))
    }

    /// The rack equation's position-only terms at `s` for stepping: from the table, or in
    /// full.
    #[inline]
    pub(super) fn rack_terms_at(&self, rack_position: f64) -> RackTerms {
        match self.tables.0.as_ref().and_then(|t| t.rack.terms.as_ref()?.at(rack_position)) {
            Some(terms) => RackTerms::from_array(terms),
            None => self.rack_terms(rack_position),
        }
    }
}

/// The tabulated kinematics ([`SteeringSystem::tabulated`]) against the exact ones they
/// stand for: the rack terms point by point, and whole runs stepped both ways.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Drive, Loads, Parameters};

    fn parameters(f: impl FnOnce(&mut Parameters)) -> Parameters {
        let mut p = Parameters::default();
        f(&mut p);
        p
    }

    /// The manual default, a longer arm on a shorter tie rod with no kingpin inertia (the
    /// rack mass alone), and every feature on.
    fn cases() -> Vec<(&'static str, Parameters)> {
        vec![
            ("manual default", Parameters::default()),
            ("other linkage", parameters(|p| {
                p.arm_length = 0.16;
                p.tie_rod_length = 0.28;
                p.kingpin_inertia = 0.0;
                p.bend_angle_1 = 35f64.to_radians();
            })),
            ("featured", parameters(|p| {
                p.assist_type = 1.0;
                p.column_friction_torque = 0.5;
                p.rack_friction_force = 250.0;
                p.assist_active_damping = 0.3;
                p.pinion_radius_end = 0.0065;
                p.variable_ratio_start = 0.02;
                p.variable_ratio_end = 0.05;
            })),
        ]
    }

    /// Steer-by-wire's command table against the linkage's own forward kinematics: the rack
    /// position it gives for a mean wheel angle puts the wheels back at that angle (to the
    /// forward map's rounding), and its `ds / d delta_m` is the inverse of the linkage's rate
    /// there, at a thousand angles across the range; only a sliver at the ends of the range
    /// is left to the solver.
    #[test]
    fn the_command_table_inverts_the_linkage() {
        let system = SteeringSystem::build(&parameters(|p| p.architecture = 1.0)).unwrap().tabulated();
        let linkage = system.linkage();
        let (low, high) = linkage.mean_angle_range();
        let mut covered = 0;
        for k in 0..=1000 {
            let angle = low + (high - low) * k as f64 / 1000.0;
            let Some([s, per_angle]) = system.command_at(angle) else { continue };
            covered += 1;
            let forward = linkage.kinematics(s);
            assert!((forward.mean_angle() - angle).abs() < 2e-14, "{angle} rad: the rack at {s} m gives {}", forward.mean_angle());
            let rate = linkage.rates(s).ratio();
            assert!((per_angle * rate - 1.0).abs() < 1e-12, "{angle} rad: ds/d delta {per_angle} against 1 / {rate}");
        }
        assert!(covered >= 990, "the table covers {covered} of 1001 angles");
        // The mechanical system has none.
        assert!(SteeringSystem::build(&Parameters::default()).unwrap().tabulated().command_at(0.1).is_none());
    }

    #[test]
    fn the_rack_tables_are_the_exact_terms_and_wheel_angles_to_their_tolerance_over_the_travel() {
        for (name, p) in cases() {
            let system = SteeringSystem::build(&p).unwrap().tabulated();
            let table = system.tables.0.as_ref().unwrap().rack.terms.as_ref().expect("a rack table");
            let travel = p.travel_limit;
            assert!((0..=1000).all(|k| table.at(travel * (k as f64 / 500.0 - 1.0)).is_some()), "{name}: a cell within the travel left out");
            let n = 50_000;
            let exact: Vec<[f64; 4]> = (0..n).map(|k| system.rack_terms(-travel + 2.0 * travel * (k as f64 + 0.291) / n as f64).to_array()).collect();
            let scale: [f64; 4] = std::array::from_fn(|i| exact.iter().map(|t| t[i].abs()).fold(0.0, f64::max));
            let mut worst = [0.0f64; 4];
            for (k, exact) in exact.iter().enumerate() {
                let tabled = system.rack_terms_at(-travel + 2.0 * travel * (k as f64 + 0.291) / n as f64).to_array();
                for i in 0..4 {
                    worst[i] = worst[i].max((tabled[i] - exact[i]).abs() / scale[i].max(f64::MIN_POSITIVE));
                }
            }
            assert!(worst.iter().all(|&e| e <= 1e-13), "{name}: relative errors {worst:?} in {} cells", table.size().0);
            // The wheel angles: to rounding of the exact ones, and exactly zero at straight ahead.
            let worst_angle = (0..n)
                .map(|k| {
                    let s = -travel + 2.0 * travel * (k as f64 + 0.291) / n as f64;
                    let (exact, tabled) = (system.linkage.kinematics(s), system.wheel_angles(s));
                    (tabled.0 - exact.left.angle).abs().max((tabled.1 - exact.right.angle).abs())
                })
                .fold(0.0, f64::max);
            assert!(worst_angle <= 1e-14, "{name}: wheel angles off by {worst_angle:e} rad");
            assert_eq!(system.wheel_angles(0.0), (0.0, 0.0));
            // Beyond the table the terms are the exact ones.
            let beyond = travel + RACK_TABLE_MARGIN + 0.001;
            assert_eq!(system.rack_terms_at(beyond).to_array().map(f64::to_bits), system.rack_terms(beyond).to_array().map(f64::to_bits));
        }
    }

    /// Steps `system` over a 20 s swept sine (angle input) or a torque sweep with the
    /// wheels' kingpin moments fed back, returning the largest wheel angles reached.
    fn run(system: &SteeringSystem, torque_input: bool) -> Vec<(f64, f64)> {
        let h = 1e-3;
        let mut state = system.rest_state(0.0, &Loads::default()).unwrap();
        (0..20_000)
            .map(|k| {
                let t = k as f64 * h;
                let phase = std::f64::consts::TAU * (0.2 * t + 0.09 * t * t);
                let rate = std::f64::consts::TAU * (0.2 + 0.18 * t);
                let drive = if torque_input {
                    Drive::Torque { torque: 4.0 * phase.sin(), rate: 4.0 * phase.cos() * rate }
                } else {
                    Drive::Angle { angle: 1.5 * phase.sin(), speed: 1.5 * phase.cos() * rate, acceleration: 0.0 }
                };
                let wheels = system.linkage.kinematics(state.rack_position);
                let moments = Loads::new(-300.0 * wheels.left.angle, -300.0 * wheels.right.angle);
                state = system.step(&state, drive, &moments, h).unwrap();
                let wheels = system.linkage.kinematics(state.rack_position);
                (wheels.left.angle, wheels.right.angle)
            })
            .collect()
    }

    #[test]
    fn stepping_on_the_tables_follows_the_exact_kinematics_to_rounding() {
        for (name, p) in cases() {
            let exact = SteeringSystem::build(&p).unwrap();
            let tabled = exact.clone().tabulated();
            for torque_input in [false, true] {
                let (a, b) = (run(&exact, torque_input), run(&tabled, torque_input));
                let worst = a.iter().zip(&b).map(|(a, b)| (a.0 - b.0).abs().max((a.1 - b.1).abs())).fold(0.0, f64::max);
                let reached = a.iter().map(|a| a.0.abs()).fold(0.0, f64::max);
                assert!(reached > 0.05, "{name}: the run steers ({reached} rad)");
                assert!(worst <= 1e-12, "{name}, torque input {torque_input}: wheel angles differ by {worst:e} rad");
            }
        }
    }

    #[test]
    fn tables_are_shared_while_the_kinematics_stay_and_rebuilt_when_they_change() {
        // (Cardan table shared, rack table shared) after one parameter change.
        let shared = |p: Parameters| {
            let before = SteeringSystem::build(&Parameters::default()).unwrap().tabulated();
            let after = SteeringSystem::build(&p).unwrap().tabulated();
            let (b, a) = (before.tables.0.as_deref().unwrap().clone(), after.tables.0.as_deref().unwrap().clone());
            (Arc::ptr_eq(&b.cardan, &a.cardan), Arc::ptr_eq(&b.rack, &a.rack))
        };
        assert_eq!(shared(parameters(|p| p.gear_damping *= 2.0)), (true, true));
        assert_eq!(shared(parameters(|p| p.assist_gain = 3.0)), (true, true));
        assert_eq!(shared(parameters(|p| p.rack_mass *= 2.0)), (true, false));
        assert_eq!(shared(parameters(|p| p.kingpin_inertia *= 2.0)), (true, false));
        assert_eq!(shared(parameters(|p| p.tie_rod_length += 0.001)), (true, false));
        assert_eq!(shared(parameters(|p| p.phase_angle += 0.1)), (false, true));
    }
}
