//! The steering system's parameters, their defaults (DESIGN.md section 3) and the rule each
//! one obeys. [`super::SteeringSystem::build`] checks a set of them together.
//!
//! Errors name the parameter by its interface name (`cardan.bendAngle1`, ...), the name a
//! user typed, and give the value and the rule it broke.


/// Every physical parameter, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    /// Bend angle `beta1` between input and intermediate shaft, rad.
    pub bend_angle_1: f64,
    /// Bend angle `beta2` between intermediate and output shaft, rad.
    pub bend_angle_2: f64,
    /// Phase angle `alpha` between the two yokes on the intermediate shaft, rad.
    pub phase_angle: f64,
    /// Plane angle `psi` between the two bend planes, rad.
    pub plane_angle: f64,
    /// Initial angle `theta0` of the input yoke from bend plane 1 at straight ahead, rad.
    pub initial_angle: f64,
    /// Steering-wheel (and input shaft) inertia `J_sw`, kg.m2.
    pub steering_wheel_inertia: f64,
    /// Steering-wheel damping to ground `c_sw`, N.m.s/rad.
    pub steering_wheel_damping: f64,
    /// Pinion pitch radius `r_p`, m.
    pub pinion_radius: f64,
    /// Steering-gear torsional stiffness `k_g`, N.m/rad.
    pub gear_stiffness: f64,
    /// Steering-gear torsional damping `c_g`, N.m.s/rad.
    pub gear_damping: f64,
    /// Rack mass `m_r`, kg.
    pub rack_mass: f64,
    /// Rack damping to ground `c_r`, N.s/m.
    pub rack_damping: f64,
    /// Rack travel to either end stop `s_max`, m.
    pub travel_limit: f64,
    /// Stiffness of the rack end stops, N/m.
    pub stop_stiffness: f64,
    /// Damping of the rack end stops (fully engaged 0.5 mm into the stop), N.s/m.
    pub stop_damping: f64,
    /// Inertia of one wheel about its kingpin `J_kp`, kg.m2.
    pub kingpin_inertia: f64,
    /// Kingpin distance `n`, m.
    pub kingpin_distance: f64,
    /// Rack length between the inner ball joints `p`, m.
    pub rack_length: f64,
    /// Rack offset behind the kingpin line `d`, m.
    pub rack_offset: f64,
    /// Knuckle-arm length `q`, m.
    pub arm_length: f64,
    /// Tie-rod length `j`, m.
    pub tie_rod_length: f64,
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters {
            bend_angle_1: 20f64.to_radians(),
            bend_angle_2: 30f64.to_radians(),
            phase_angle: 0.0,
            plane_angle: 0.0,
            initial_angle: 60f64.to_radians(),
            steering_wheel_inertia: 0.04,
            steering_wheel_damping: 0.3,
            pinion_radius: 0.00875,
            gear_stiffness: 115.0,
            gear_damping: 0.5,
            rack_mass: 3.0,
            rack_damping: 2000.0,
            travel_limit: 0.075,
            stop_stiffness: 5.0e6,
            stop_damping: 5.0e3,
            kingpin_inertia: 0.3,
            kingpin_distance: 1.40,
            rack_length: 0.72,
            rack_offset: 0.14,
            arm_length: 0.14,
            tie_rod_length: 0.305,
        }
    }
}

/// A parameter set that cannot describe a steering system, with the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    pub message: String,
}

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParameterError {}

/// The rule a single parameter must obey.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Any finite value.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite and >= 0.
    NonNegative,
    /// Finite with |value| < 90 deg.
    BendAngle,
}

impl Rule {
    /// Checks `value` of the parameter called `name` against the rule.
    pub fn check(self, name: &str, value: f64) -> Result<(), ParameterError> {
        let fail = |why: &str| Err(ParameterError { message: format!("{name} = {value} is refused: {why}") });
        if !value.is_finite() {
            return fail("it must be a finite number");
        }
        match self {
            Rule::Finite => Ok(()),
            Rule::Positive if value <= 0.0 => fail("it must be greater than zero"),
            Rule::NonNegative if value < 0.0 => fail("it must not be negative"),
            Rule::BendAngle if value.abs() >= std::f64::consts::FRAC_PI_2 => {
                fail("a Cardan joint bend angle must be below 90 deg, where the joint locks")
            }
            _ => Ok(()),
        }
    }
}

impl Parameters {
    /// Every parameter with its interface name, value and rule.
    pub fn checked_fields(&self) -> [(&'static str, f64, Rule); 21] {
        [
            ("cardan.bendAngle1", self.bend_angle_1, Rule::BendAngle),
            ("cardan.bendAngle2", self.bend_angle_2, Rule::BendAngle),
            ("cardan.phaseAngle", self.phase_angle, Rule::Finite),
            ("cardan.planeAngle", self.plane_angle, Rule::Finite),
            ("cardan.initialAngle", self.initial_angle, Rule::Finite),
            ("steeringWheel.inertia", self.steering_wheel_inertia, Rule::Positive),
            ("steeringWheel.damping", self.steering_wheel_damping, Rule::NonNegative),
            ("gear.pinionRadius", self.pinion_radius, Rule::Positive),
            ("gear.stiffness", self.gear_stiffness, Rule::Positive),
            ("gear.damping", self.gear_damping, Rule::NonNegative),
            ("rack.mass", self.rack_mass, Rule::Positive),
            ("rack.damping", self.rack_damping, Rule::NonNegative),
            ("rack.travelLimit", self.travel_limit, Rule::Positive),
            ("rack.stopStiffness", self.stop_stiffness, Rule::Positive),
            ("rack.stopDamping", self.stop_damping, Rule::NonNegative),
            ("wheel.kingpinInertia", self.kingpin_inertia, Rule::NonNegative),
            ("linkage.kingpinDistance", self.kingpin_distance, Rule::Positive),
            ("linkage.rackLength", self.rack_length, Rule::Positive),
            ("linkage.rackOffset", self.rack_offset, Rule::Finite),
            ("linkage.armLength", self.arm_length, Rule::Positive),
            ("linkage.tieRodLength", self.tie_rod_length, Rule::Positive),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_refuse_what_they_name() {
        assert!(Rule::Positive.check("rack.mass", 0.0).unwrap_err().message.contains("rack.mass = 0 is refused"));
        assert!(Rule::NonNegative.check("rack.damping", -1.0).is_err());
        assert!(Rule::NonNegative.check("rack.damping", 0.0).is_ok());
        assert!(Rule::BendAngle.check("cardan.bendAngle1", std::f64::consts::FRAC_PI_2).is_err());
        assert!(Rule::Finite.check("cardan.phaseAngle", f64::NAN).is_err());
        assert_eq!(Parameters::default().checked_fields().len(), 21);
    }
}
