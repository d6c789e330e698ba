//! The continuous states of the steering system as hosts that integrate it see them, the
//! friction's anchors that go with them, and the seeds of a directional derivative: plain
//! data shared by the equations of motion (dynamics/) and their continuous-time form
//! (continuous.rs).

/// The number of continuous states, fixed whatever the parameters are.
pub const CONTINUOUS_STATES: usize = 15;

/// The continuous state `x = [theta_sw, omega_sw, theta_c, omega_c, s, s_dot, T_a, theta_m,
/// omega_m, T_s, theta_r, omega_r, e_i]` (rad, rad/s, rad, rad/s, m, m/s, N.m, rad, rad/s,
/// N.m, rad, rad/s, m.s, m, m/s): steering wheel, lower column, rack, the assist's (in steer-by-wire
/// the hand-wheel motor's) lagged torque, that motor's rotor, the torque sensor's filtered
/// torque, then, appended for steer-by-wire, the rack motor's rotor and the rack loop's
/// states (the integral of its error, its reference model's position and velocity).
pub type ContinuousState = [f64; CONTINUOUS_STATES];

/// Where each quantity sits in the state vectors: the continuous states first (in the order
/// of [`ContinuousState`]), then, in the full state of the equations, the friction bristles.
pub mod slot {
    pub const WHEEL_ANGLE: usize = 0;
    pub const WHEEL_SPEED: usize = 1;
    pub const COLUMN_ANGLE: usize = 2;
    pub const COLUMN_SPEED: usize = 3;
    pub const RACK_POSITION: usize = 4;
    pub const RACK_VELOCITY: usize = 5;
    /// The assist's demand after its lag, at the shaft it acts on, N.m.
    pub const ASSIST: usize = 6;
    /// The assist motor's rotor angle and speed, rad and rad/s at the rotor.
    pub const MOTOR_ANGLE: usize = 7;
    pub const MOTOR_SPEED: usize = 8;
    /// The torque sensor's filtered torque, N.m.
    pub const SENSOR: usize = 9;
    /// Steer-by-wire: the rack motor's rotor angle and speed (rad and rad/s at the rotor).
    pub const RACK_MOTOR_ANGLE: usize = 10;
    pub const RACK_MOTOR_SPEED: usize = 11;
    /// Steer-by-wire: the rack position loop's integral of its error, m.s, and its
    /// reference model's position (m) and velocity (m/s).
    pub const RACK_LOOP: usize = 12;
    pub const RACK_REFERENCE_POSITION: usize = 13;
    pub const RACK_REFERENCE_VELOCITY: usize = 14;
    /// The presliding deflections of the column friction (rad), the rack friction (m), the
    /// motor gear's friction (rad at the driven shaft), the rack motor gear's (rad at the
    /// pinion-equivalent angle) and steer-by-wire's feel friction (rad at the lower column).
    pub const COLUMN_BRISTLE: usize = 15;
    pub const RACK_BRISTLE: usize = 16;
    pub const GEAR_BRISTLE: usize = 17;
    pub const RACK_GEAR_BRISTLE: usize = 18;
    pub const FEEL_BRISTLE: usize = 19;
    /// The length of the full state.
    pub const FULL: usize = 20;
}

/// Where the rack position `s` sits in [`ContinuousState`].
pub const RACK_POSITION: usize = slot::RACK_POSITION;

/// The interface names of the variables that are the states, in the order of
/// [`ContinuousState`].
pub const STATE_NAMES: [&str; CONTINUOUS_STATES] = [
    "steeringWheel.angle",
    "steeringWheel.speed",
    "column.angle",
    "column.speed",
    "rack.position",
    "rack.velocity",
    "assist.laggedTorque",
    "motor.angle",
    "motor.speed",
    "torqueSensor.laggedTorque",
    "rackMotor.angle",
    "rackMotor.speed",
    "sbw.rackLoopIntegral",
    "sbw.rackReferencePosition",
    "sbw.rackReferenceVelocity",
];

/// Steer-by-wire's clutch back to the Cardan joints, and what its last change left: a
/// discrete state, changed only at communication points and events (DESIGN.md 11).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Clutch {
    /// True while the lower column drives the joints (the mechanical system with column
    /// assist); false in steer-by-wire.
    pub closed: bool,
    /// The joints' offset taken at closure: the column angle less the joints' input angle
    /// there, rad. Closed, the joints turn with `theta_c - offset`.
    pub offset: f64,
    /// The ratio law's steering-wheel angle re-based at opening, rad: open, the law reads
    /// `theta_sw - rebase`, so that its command is where the wheels were when it opened.
    pub rebase: f64,
}

/// The friction anchors: each bristle's deflection with the column angle (rad) or rack
/// position (m) where it was taken. Without assist the column angle is the steering wheel's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Anchors {
    /// Lower-column angle at the anchor, rad.
    pub column_angle: f64,
    /// Column bristle deflection at the anchor, rad.
    pub column_bristle: f64,
    /// Rack position at the anchor, m.
    pub rack_position: f64,
    /// Rack bristle deflection at the anchor, m.
    pub rack_bristle: f64,
    /// The motor gear's angle at the anchor (at the driven shaft: the driven shaft's with a
    /// rigid gear, the rotor's over the reduction with a compliant one), rad.
    pub gear_angle: f64,
    /// The motor gear's bristle deflection at the anchor, rad.
    pub gear_bristle: f64,
    /// The rack motor gear's angle at the anchor (pinion-equivalent), rad, and its bristle.
    pub rack_gear_angle: f64,
    pub rack_gear_bristle: f64,
    /// The lower column's angle at the feel friction's anchor (where the hand-wheel motor
    /// acts), rad, and its bristle.
    pub feel_angle: f64,
    pub feel_bristle: f64,
    /// The clutch and its offsets: discrete, as the anchors moved only at events.
    pub clutch: Clutch,
}

/// The seeds of a directional derivative: a direction in the knowns (the states and the
/// inputs). Each field is the change of that known per unit of the direction's parameter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Direction {
    /// Along the continuous states, in the order of [`ContinuousState`].
    pub state: ContinuousState,
    /// Along the steering-wheel angle input, rad (angle input).
    pub steering_wheel_angle: f64,
    /// Along the driver's torque input, N.m (torque input).
    pub steering_wheel_torque: f64,
    /// Along the left kingpin moment, N.m.
    pub moment_left: f64,
    /// Along the right kingpin moment, N.m.
    pub moment_right: f64,
    /// Along the vehicle speed, m/s.
    pub vehicle_speed: f64,
    /// Along a host's own assist torque, N.m.
    pub external_assist: f64,
    /// Along a host's road-wheel angle command, rad (steer-by-wire).
    pub road_wheel_angle_external: f64,
    /// Along a host's feel torque, N.m (steer-by-wire).
    pub feel_torque_external: f64,
}
