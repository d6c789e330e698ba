//! The single-track car's parameters, their defaults (the harness car's, DESIGN.md section
//! 4, and its low-speed moments off, as in the harness's `Vehicle()`) and the rule each one
//! obeys.
//!
//! Plain data with no imports: build.rs includes this file for the car's variable table
//! (modelDescription/car.rs), which takes names and start values from here, as the
//! steering's table does from `model::params`. Messages name a parameter by its interface
//! name (`vehicle.mass`, ...), the name a user typed.

/// Every parameter of the car, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameters {
    /// Forward speed `V`, constant over a step, m/s; 0 stands the car still.
    pub forward_speed: f64,
    /// Mass `m`, kg.
    pub mass: f64,
    /// Yaw moment of inertia `I_z`, kg.m2.
    pub yaw_inertia: f64,
    /// Distance `a` from the centre of gravity to the front axle, m.
    pub front_axle_distance: f64,
    /// Distance `b` from the centre of gravity to the rear axle, m.
    pub rear_axle_distance: f64,
    /// Cornering stiffness `C_f` of the front axle (both wheels together), N/rad.
    pub front_cornering_stiffness: f64,
    /// Cornering stiffness `C_r` of the rear axle, N/rad.
    pub rear_cornering_stiffness: f64,
    /// Pneumatic trail `t_p` of a front tyre, m.
    pub pneumatic_trail: f64,
    /// Caster (mechanical) trail `t_m` of a front wheel, m: where the kingpin axis meets the
    /// ground ahead of the contact point; the tyre force's lever and the weight's moment's.
    pub caster_trail: f64,
    /// Kingpin inclination `sigma`, rad: the kingpin axis leans inward by it (front view).
    /// With the caster angle also 0, no weight's moment.
    pub kingpin_inclination: f64,
    /// Caster angle `tau`, rad: the kingpin axis leans rearward by it (side view).
    pub caster_angle: f64,
    /// Scrub radius `r_s`, m, positive when the kingpin axis meets the ground inboard of the
    /// contact point.
    pub scrub_radius: f64,
    /// Loaded radius `R_w` of the front wheels, m.
    pub wheel_radius: f64,
    /// Friction coefficient `mu` of the tyre on the road in the bore torque, 1; 0 switches
    /// the bore torque off.
    pub bore_friction: f64,
    /// Radius `R_p` of the circular contact patch of the same area, m.
    pub contact_patch_radius: f64,
    /// Torsional stiffness `k_b` of a front tyre's contact patch against the road, N.m/rad.
    pub bore_stiffness: f64,
    /// Distance rolled `L_b` over which a front tyre's patch loses its twist, m.
    pub bore_relaxation_length: f64,
}

/// Names a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterId {
    ForwardSpeed,
    Mass,
    YawInertia,
    FrontAxleDistance,
    RearAxleDistance,
    FrontCorneringStiffness,
    RearCorneringStiffness,
    PneumaticTrail,
    CasterTrail,
    KingpinInclination,
    CasterAngle,
    ScrubRadius,
    WheelRadius,
    BoreFriction,
    ContactPatchRadius,
    BoreStiffness,
    BoreRelaxationLength,
}

/// Largest kingpin inclination or caster angle accepted, rad (45 deg, the harness's
/// `MAX_AXIS_ANGLE`): at 45 deg of inclination a wheel's spin axis could turn vertical.
pub const MAX_AXIS_ANGLE: f64 = std::f64::consts::FRAC_PI_4;

/// Kingpin inclination of [`Parameters::with_low_speed_moments`], deg (research/steering-models.md
/// section 5: 10 to 15 deg).
pub const TYPICAL_KINGPIN_INCLINATION_DEG: f64 = 12.0;

/// Tyre-road friction coefficient of [`Parameters::with_low_speed_moments`] (dry asphalt).
pub const TYPICAL_BORE_FRICTION: f64 = 1.0;

/// The rule a parameter's value obeys, beside being a finite number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Any finite value: a trail or a scrub radius is a length on either side (a pneumatic
    /// trail turns negative at large slip angles).
    Finite,
    /// Above zero: a mass, an inertia, a distance, a stiffness, a radius.
    Positive,
    /// Zero or above: a speed (0 at standstill), a friction coefficient (0 is none).
    NonNegative,
    /// Within +-[`MAX_AXIS_ANGLE`], the ends excluded: an angle of the kingpin axis.
    AxisAngle,
}

impl ParameterId {
    /// Every parameter, in the order of the variable table.
    pub const ALL: [ParameterId; 17] = [
        ParameterId::ForwardSpeed,
        ParameterId::Mass,
        ParameterId::YawInertia,
        ParameterId::FrontAxleDistance,
        ParameterId::RearAxleDistance,
        ParameterId::FrontCorneringStiffness,
        ParameterId::RearCorneringStiffness,
        ParameterId::PneumaticTrail,
        ParameterId::CasterTrail,
        ParameterId::KingpinInclination,
        ParameterId::CasterAngle,
        ParameterId::ScrubRadius,
        ParameterId::WheelRadius,
        ParameterId::BoreFriction,
        ParameterId::ContactPatchRadius,
        ParameterId::BoreStiffness,
        ParameterId::BoreRelaxationLength,
    ];

    /// The interface name, and the rule its value obeys.
    pub const fn spec(self) -> (&'static str, Rule) {
        match self {
            ParameterId::ForwardSpeed => ("vehicle.forwardSpeed", Rule::NonNegative),
            ParameterId::Mass => ("vehicle.mass", Rule::Positive),
            ParameterId::YawInertia => ("vehicle.yawInertia", Rule::Positive),
            ParameterId::FrontAxleDistance => ("vehicle.frontAxleDistance", Rule::Positive),
            ParameterId::RearAxleDistance => ("vehicle.rearAxleDistance", Rule::Positive),
            ParameterId::FrontCorneringStiffness => ("vehicle.frontCorneringStiffness", Rule::Positive),
            ParameterId::RearCorneringStiffness => ("vehicle.rearCorneringStiffness", Rule::Positive),
            ParameterId::PneumaticTrail => ("vehicle.pneumaticTrail", Rule::Finite),
            ParameterId::CasterTrail => ("vehicle.casterTrail", Rule::Finite),
            ParameterId::KingpinInclination => ("vehicle.kingpinInclination", Rule::AxisAngle),
            ParameterId::CasterAngle => ("vehicle.casterAngle", Rule::AxisAngle),
            ParameterId::ScrubRadius => ("vehicle.scrubRadius", Rule::Finite),
            ParameterId::WheelRadius => ("vehicle.wheelRadius", Rule::Positive),
            ParameterId::BoreFriction => ("vehicle.boreFriction", Rule::NonNegative),
            ParameterId::ContactPatchRadius => ("vehicle.contactPatchRadius", Rule::Positive),
            ParameterId::BoreStiffness => ("vehicle.boreStiffness", Rule::Positive),
            ParameterId::BoreRelaxationLength => ("vehicle.boreRelaxationLength", Rule::Positive),
        }
    }

    /// The interface name (`vehicle.mass`, ...).
    pub const fn name(self) -> &'static str {
        self.spec().0
    }

    /// Its default, the harness car's.
    pub const fn default_value(self) -> f64 {
        Parameters::DEFAULT.get(self)
    }

    /// Why `value` is refused for this parameter, if it is.
    pub fn refusal(self, value: f64) -> Option<&'static str> {
        match self.spec().1 {
            _ if !value.is_finite() => Some("it must be a finite number"),
            Rule::Positive if value <= 0.0 => Some("it must be greater than zero"),
            Rule::NonNegative if value < 0.0 => Some("it must be 0 or greater"),
            Rule::AxisAngle if value.abs() >= MAX_AXIS_ANGLE => Some("it must lie within +-0.7854 rad (45 deg)"),
            Rule::Positive | Rule::NonNegative | Rule::AxisAngle | Rule::Finite => None,
        }
    }
}

impl Parameters {
    /// The harness car (harness/src/steering_harness/vehicle.py, `Vehicle()`) at 100 km/h:
    /// the low-speed moments off (kingpin inclination and caster angle 0, bore friction 0),
    /// their other parameters at the harness's values.
    pub const DEFAULT: Parameters = Parameters {
        forward_speed: 100.0 / 3.6,
        mass: 1920.25,
        yaw_inertia: 3000.0,
        front_axle_distance: 1.20,
        rear_axle_distance: 1.52,
        front_cornering_stiffness: 100.0e3,
        rear_cornering_stiffness: 120.0e3,
        pneumatic_trail: 0.025,
        caster_trail: 0.020,
        kingpin_inclination: 0.0,
        caster_angle: 0.0,
        scrub_radius: 0.005,
        wheel_radius: 0.31,
        bore_friction: 0.0,
        contact_patch_radius: 0.085,
        bore_stiffness: 2500.0,
        bore_relaxation_length: 0.085,
    };

    /// This car with the weight's moment and the bore torque on at their typical values, as the
    /// harness's `Vehicle.with_low_speed_moments` (its `LOW_SPEED_CAR` from the default car):
    /// kingpin inclination 12 deg, caster angle `atan(t_m / R_w)` (the axis through the wheel
    /// centre in side view), bore friction 1.0 (dry asphalt); the rest as it is.
    pub fn with_low_speed_moments(self) -> Parameters {
        Parameters {
            kingpin_inclination: TYPICAL_KINGPIN_INCLINATION_DEG.to_radians(),
            caster_angle: (self.caster_trail / self.wheel_radius).atan(),
            bore_friction: TYPICAL_BORE_FRICTION,
            ..self
        }
    }

    /// The value of parameter `id`.
    pub const fn get(&self, id: ParameterId) -> f64 {
        match id {
            ParameterId::ForwardSpeed => self.forward_speed,
            ParameterId::Mass => self.mass,
            ParameterId::YawInertia => self.yaw_inertia,
            ParameterId::FrontAxleDistance => self.front_axle_distance,
            ParameterId::RearAxleDistance => self.rear_axle_distance,
            ParameterId::FrontCorneringStiffness => self.front_cornering_stiffness,
            ParameterId::RearCorneringStiffness => self.rear_cornering_stiffness,
            ParameterId::PneumaticTrail => self.pneumatic_trail,
            ParameterId::CasterTrail => self.caster_trail,
            ParameterId::KingpinInclination => self.kingpin_inclination,
            ParameterId::CasterAngle => self.caster_angle,
            ParameterId::ScrubRadius => self.scrub_radius,
            ParameterId::WheelRadius => self.wheel_radius,
            ParameterId::BoreFriction => self.bore_friction,
            ParameterId::ContactPatchRadius => self.contact_patch_radius,
            ParameterId::BoreStiffness => self.bore_stiffness,
            ParameterId::BoreRelaxationLength => self.bore_relaxation_length,
        }
    }

    /// The field of parameter `id`.
    pub fn field_mut(&mut self, id: ParameterId) -> &mut f64 {
        match id {
            ParameterId::ForwardSpeed => &mut self.forward_speed,
            ParameterId::Mass => &mut self.mass,
            ParameterId::YawInertia => &mut self.yaw_inertia,
            ParameterId::FrontAxleDistance => &mut self.front_axle_distance,
            ParameterId::RearAxleDistance => &mut self.rear_axle_distance,
            ParameterId::FrontCorneringStiffness => &mut self.front_cornering_stiffness,
            ParameterId::RearCorneringStiffness => &mut self.rear_cornering_stiffness,
            ParameterId::PneumaticTrail => &mut self.pneumatic_trail,
            ParameterId::CasterTrail => &mut self.caster_trail,
            ParameterId::KingpinInclination => &mut self.kingpin_inclination,
            ParameterId::CasterAngle => &mut self.caster_angle,
            ParameterId::ScrubRadius => &mut self.scrub_radius,
            ParameterId::WheelRadius => &mut self.wheel_radius,
            ParameterId::BoreFriction => &mut self.bore_friction,
            ParameterId::ContactPatchRadius => &mut self.contact_patch_radius,
            ParameterId::BoreStiffness => &mut self.bore_stiffness,
            ParameterId::BoreRelaxationLength => &mut self.bore_relaxation_length,
        }
    }
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters::DEFAULT
    }
}
