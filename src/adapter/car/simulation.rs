//! One car instance's simulation as FMI sees it: the car, its wheel-angle inputs and their
//! rates for the next step, its state (the lateral motion and the bore patches), time and
//! call state, in one plain `Copy` struct, so a saved FMU state is a copy of it. No C types
//! here.
//!
//! The bore patches follow the wheels however a host moves them: a step carries them along
//! each wheel's line over the step while the car rolls `V h` (the harness's map), and a wheel
//! angle set between steps moves them at once, without rolling, from where the last step left
//! the wheel (so a host without input derivatives, whose wheels jump at each communication
//! point, twists them too: at standstill exactly as much as one that sends the rates, at speed
//! half a step later; only the last value set at a point counts). Before initialisation ends the patches sit untwisted under the wheels.

use crate::adapter::simulation::{experiment, step_end, StepRefusal};
use crate::adapter::state_machine::ModelState;
use crate::vehicle::{Discretisation, Outputs, Patches, SingleTrack, State, StepError, WheelAngles};

/// The order-1 input derivatives of the wheel angles (fmi2SetRealInputDerivatives), valid
/// for the next step only, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelRates {
    pub left: Option<f64>,
    pub right: Option<f64>,
}

/// The step maps of the last two step sizes, kept while the car stays the same: libcosim's
/// steps, whole nanoseconds turned into seconds, alternate between two neighbouring doubles
/// (13 distinct sizes in 10,000 steps of 1 ms, but 6,300 changes), and one map alone would be
/// made again at most steps. Derived from the car, so they never make two simulations differ.
#[derive(Debug, Clone, Copy, Default)]
struct Remembered([Option<Discretisation>; 2]);

impl Remembered {
    /// The map of `car` over `step_size`: one of the two kept, or a new one, which replaces
    /// the one used less recently.
    fn map(&mut self, car: &SingleTrack, step_size: f64) -> Result<Discretisation, StepError> {
        match self.0 {
            [Some(map), _] if map.is_for(car, step_size) => Ok(map),
            [first, Some(map)] if map.is_for(car, step_size) => {
                self.0 = [Some(map), first];
                Ok(map)
            }
            [first, _] => {
                let map = Discretisation::new(car, step_size)?;
                self.0 = [Some(map), first];
                Ok(map)
            }
        }
    }
}

impl PartialEq for Remembered {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarSimulation {
    pub model_state: ModelState,
    /// The car of the parameters set, every one checked.
    pub car: SingleTrack,
    /// The wheel angles at the current time: as set, or where the last step's line ended.
    pub wheels: WheelAngles,
    pub rates: WheelRates,
    pub state: State,
    /// The bore patches' deflections and the wheel angles they belong to.
    pub patches: Patches,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// True after a discarded step: the slave cannot go on (fmi2Terminated status).
    pub wants_to_terminate: bool,
    map: Remembered,
}

impl Default for CarSimulation {
    /// Just instantiated: the harness car with the wheels straight, at rest in its body frame.
    fn default() -> Self {
        CarSimulation {
            model_state: ModelState::Instantiated,
            car: SingleTrack::default(),
            wheels: WheelAngles::default(),
            rates: WheelRates::default(),
            state: State::REST,
            patches: Patches::default(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            wants_to_terminate: false,
            map: Remembered::default(),
        }
    }
}

impl CarSimulation {
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), String> {
        (self.start_time, self.stop_time, self.time) = experiment(start_time, stop_time)?;
        Ok(())
    }

    /// Ends initialisation: straight running (no lateral velocity, no yaw), the bore patches
    /// untwisted under the wheels, at the start time.
    pub fn exit_initialization(&mut self) {
        self.state = State::REST;
        self.patches = Patches::untwisted(self.wheels);
        self.time = self.start_time;
    }

    /// The bore patches under the wheels as they are now: carried from where the last step
    /// left the wheels to the angles set since, without rolling.
    #[inline]
    pub fn patches_now(&self) -> Patches {
        self.patches.carried(self.car.bore_patch(), self.wheels, 0.0)
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        self.car.outputs(&self.state, self.wheels, &self.patches_now())
    }

    /// fmi2DoStep from `communication_point` over `step_size`: the exact step with each wheel
    /// angle on its line (held without a rate), the bore patches carried along the lines
    /// while the car rolls `V h`, after which the wheels stand where the lines end and the
    /// rates are spent. A refused step changes nothing.
    pub fn do_step(&mut self, communication_point: f64, step_size: f64) -> Result<(), StepRefusal> {
        let end = step_end(self.time, self.stop_time, communication_point, step_size)?;
        let map = match self.map.map(&self.car, step_size) {
            Ok(map) => map,
            Err(e) => return Err(self.refused_step(e, communication_point, step_size)),
        };
        let (left, right) = (self.rates.left.unwrap_or(0.0), self.rates.right.unwrap_or(0.0));
        let next = map.step(&self.state, self.wheels.mean(), 0.5 * (left + right));
        let wheels = WheelAngles { left: self.wheels.left + left * step_size, right: self.wheels.right + right * step_size };
        let rolled = self.car.parameters().forward_speed * step_size;
        let patches = self.patches_now().carried(self.car.bore_patch(), wheels, rolled);
        if !(next.is_finite() && wheels.left.is_finite() && wheels.right.is_finite() && patches.is_finite()) {
            return Err(self.refused_step(StepError::NonFinite, communication_point, step_size));
        }
        self.state = next;
        self.wheels = wheels;
        self.patches = patches;
        self.rates = WheelRates::default();
        self.time = end;
        Ok(())
    }

    /// Why the step was not taken: one too long for the exact map (an error), or one whose
    /// motion would overflow (a discard; the slave cannot go on).
    #[cold]
    #[inline(never)]
    fn refused_step(&mut self, e: StepError, communication_point: f64, step_size: f64) -> StepRefusal {
        match e {
            StepError::TooLong { .. } => StepRefusal::Invalid(format!("communicationStepSize = {step_size} is refused: {e}")),
            StepError::NonFinite => {
                self.wants_to_terminate = true;
                StepRefusal::Discarded(format!(
                    "step from t = {communication_point} s over {step_size} s discarded: {e} (vehicle.forwardSpeed = {} m/s, \
                     understeer gradient {:.4e} rad/(m/s2), wheel.angleLeft = {} rad, wheel.angleRight = {} rad); the state \
                     is kept",
                    self.car.parameters().forward_speed,
                    self.car.understeer_gradient(),
                    self.wheels.left,
                    self.wheels.right
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::Parameters;

    /// The harness's `LOW_SPEED_CAR` at `speed` (m/s).
    fn low_speed(speed: f64) -> SingleTrack {
        SingleTrack::new(Parameters { forward_speed: speed, ..Parameters::DEFAULT.with_low_speed_moments() }).unwrap()
    }

    #[test]
    fn the_patch_is_the_steerings_friction_law() {
        assert_eq!(crate::vehicle::bore_patch::BREAKAWAY_FRACTION, crate::model::friction::BREAKAWAY_FRACTION);
    }

    #[test]
    fn the_patches_follow_the_wheels_with_rates_and_without() {
        // With rates the step carries them along the lines while rolling; without, a value set
        // at the next point twists them at once, from where the step left the wheel.
        for speed in [0.0, 3.0] {
            let car = low_speed(speed);
            let patch = *car.bore_patch().unwrap();
            let (mut with_rates, mut values_only) = (CarSimulation { car, ..initialised() }, CarSimulation { car, ..initialised() });
            let (mut z, mut angle, mut largest) = (0.0, 0.0, 0.0f64);
            for k in 1..=200 {
                let next = 0.3 * (k as f64 * 0.01).sin();
                with_rates.rates.left = Some((next - angle) / 1e-3);
                let t = with_rates.time;
                with_rates.do_step(t, 1e-3).unwrap();
                values_only.do_step(t, 1e-3).unwrap();
                values_only.wheels.left = next;
                // The harness's own loop: the turn over the step and the distance rolled.
                z = patch.deflect(z, next - angle, speed * 1e-3);
                angle = next;
                largest = largest.max(z.abs());
                let (a, b) = (with_rates.outputs(), values_only.outputs());
                assert!((a.bore_deflection_left - z).abs() < 1e-15, "{speed} m/s, step {k}: {} against {z}", a.bore_deflection_left);
                if speed == 0.0 {
                    assert_eq!(b.bore_deflection_left, z, "values only at standstill: the same map, bit for bit");
                } else {
                    // Held over the step, the wheel turns at its end: the patch lags by half a
                    // step, a share V h / (2 L_b) of its twist (1.8 % at 3 m/s and 1 ms).
                    let lag = speed * 1e-3 / 0.085;
                    assert!((b.bore_deflection_left - z).abs() < lag * z.abs().max(1e-3), "{} against {z}", b.bore_deflection_left);
                }
            }
            // A real twist: the level at standstill, k_b omega L_b / V (a tenth of it) at 3 m/s.
            assert!(largest > if speed == 0.0 { 0.9 * patch.steady() } else { 0.08 * patch.steady() }, "{largest}");
            // Only the last value set at a point counts.
            let mut twice = values_only;
            twice.wheels.left = 0.9;
            twice.wheels.left = values_only.wheels.left;
            assert_eq!(twice.outputs(), values_only.outputs());
        }
    }

    #[test]
    fn at_standstill_a_step_keeps_the_car_at_rest() {
        let mut sim = CarSimulation { car: low_speed(0.0), ..initialised() };
        sim.wheels = WheelAngles { left: 0.2, right: 0.18 };
        sim.rates = WheelRates { left: Some(1.0), right: Some(0.9) };
        sim.do_step(0.0, 0.05).unwrap();
        assert_eq!(sim.state, State::REST);
        let out = sim.outputs();
        assert_eq!((out.lateral_acceleration, out.yaw_rate, out.sideslip_angle), (0.0, 0.0, 0.0));
        assert!(out.bore_moment_left < -0.9 * sim.car.bore_patch().unwrap().level(), "turned 0.25 rad against the patch: {out:?}");
    }

    fn initialised() -> CarSimulation {
        let mut sim = CarSimulation::default();
        sim.exit_initialization();
        sim
    }

    #[test]
    fn a_step_follows_the_rates_and_leaves_the_wheels_at_the_lines_end() {
        let mut sim = initialised();
        sim.wheels = WheelAngles { left: 0.02, right: 0.01 };
        sim.rates = WheelRates { left: Some(0.3), right: None };
        sim.do_step(0.0, 0.01).unwrap();
        assert_eq!(sim.wheels, WheelAngles { left: 0.02 + 0.3 * 0.01, right: 0.01 });
        assert_eq!(sim.rates, WheelRates::default());
        let expected = Discretisation::new(&SingleTrack::default(), 0.01).unwrap().step(&State::REST, 0.015, 0.15);
        assert_eq!(sim.state, expected);
        assert_eq!(sim.time, 0.01);
    }

    #[test]
    fn the_map_is_remade_when_the_step_or_the_car_changes() {
        let mut sim = initialised();
        sim.wheels = WheelAngles { left: 0.02, right: 0.02 };
        let mut reference = sim;
        for (k, h) in [1e-3, 1e-3, 5e-3, 5e-3, 1e-3].into_iter().enumerate() {
            if k == 3 {
                let faster = Parameters { forward_speed: 30.0, ..*sim.car.parameters() };
                sim.car = SingleTrack::new(faster).unwrap();
                reference.car = sim.car;
            }
            let t = sim.time;
            sim.do_step(t, h).unwrap();
            reference.state = Discretisation::new(&reference.car, h).unwrap().step(&reference.state, 0.02, 0.0);
            assert_eq!(sim.state, reference.state, "step {k}");
        }
    }

    #[test]
    fn alternating_step_sizes_are_both_kept() {
        let mut kept = Remembered::default();
        let car = SingleTrack::default();
        let (a, b) = (0.001000000000000334, 0.0009999999999994458);
        let first = kept.map(&car, a).unwrap();
        let second = kept.map(&car, b).unwrap();
        assert_eq!(kept.0, [Some(second), Some(first)]);
        assert_eq!(kept.map(&car, a).unwrap(), first);
        assert_eq!(kept.0, [Some(first), Some(second)], "the map just used comes first");
        let faster = SingleTrack::new(Parameters { forward_speed: 30.0, ..Parameters::DEFAULT }).unwrap();
        let third = kept.map(&faster, a).unwrap();
        assert!(third.is_for(&faster, a) && kept.0 == [Some(third), Some(first)]);
    }

    #[test]
    fn refused_steps_change_nothing() {
        let mut sim = initialised();
        sim.wheels = WheelAngles { left: 0.01, right: 0.01 };
        let before = sim;
        assert!(matches!(sim.do_step(0.0, 1e9), Err(StepRefusal::Invalid(m)) if m.contains("communicationStepSize = 1000000000 is refused")));
        assert!(matches!(sim.do_step(0.5, 1e-3), Err(StepRefusal::Invalid(_))));
        assert!(matches!(sim.do_step(0.0, f64::NAN), Err(StepRefusal::Invalid(_))));
        assert_eq!(sim, before);
        let unstable = Parameters { forward_speed: 80.0, rear_cornering_stiffness: 20e3, ..Parameters::DEFAULT };
        sim.car = SingleTrack::new(unstable).unwrap();
        let before = sim;
        assert!(matches!(sim.do_step(0.0, 5000.0), Err(StepRefusal::Discarded(m)) if m.contains("overflows")));
        assert!(sim.wants_to_terminate);
        assert_eq!(CarSimulation { wants_to_terminate: false, ..sim }, before);
    }
}
