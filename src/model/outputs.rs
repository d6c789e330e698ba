//! What the model reports at a communication point, declared once: the [`Outputs`] struct
//! and the [`OutputId`] enum that names each of its quantities come from one list, so the
//! variable table (modelDescription/variables.rs) maps an output variable to its quantity
//! by identifier and the compiler checks that every quantity has a value.
//!
//! Plain data with no imports: build.rs includes this file too.

macro_rules! outputs {
    ($( $(#[doc = $doc:literal])* $field:ident: $id:ident, )*) => {
        /// Everything the model reports at a communication point, SI units.
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct Outputs {
            $( $(#[doc = $doc])* pub $field: f64, )*
        }

        /// Names one quantity of [`Outputs`].
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum OutputId {
            $( $id, )*
        }

        impl Outputs {
            /// The quantity `id`.
            pub const fn get(&self, id: OutputId) -> f64 {
                match id { $(OutputId::$id => self.$field,)* }
            }

            /// True when every quantity is a finite number.
            pub fn is_finite(&self) -> bool {
                true $(&& self.$field.is_finite())*
            }
        }
    };
}

outputs! {
    /// Left wheel angle `delta_L`, rad, positive = steer left.
    wheel_angle_left: WheelAngleLeft,
    /// Right wheel angle `delta_R`, rad.
    wheel_angle_right: WheelAngleRight,
    /// Mean wheel angle `delta_m = (delta_L + delta_R) / 2`, rad.
    wheel_angle_mean: WheelAngleMean,
    /// Steering-wheel angle `theta_sw`, rad.
    steering_wheel_angle: SteeringWheelAngle,
    /// Steering-wheel speed `omega_sw`, rad/s.
    steering_wheel_speed: SteeringWheelSpeed,
    /// Torque the driver applies to the steering wheel, N.m, positive twisting left (the
    /// reaction felt in the hands is its opposite): in angle input what it takes to follow
    /// the path, in torque input the input.
    steering_wheel_torque: SteeringWheelTorque,
    /// Intermediate-shaft angle `phi`, rad.
    intermediate_angle: IntermediateAngle,
    /// Output-shaft angle from straight ahead `theta_o`, rad.
    output_angle: OutputAngle,
    /// Pinion angle `s / r_p`, rad.
    pinion_angle: PinionAngle,
    /// Gear torque `T_g`, N.m.
    pinion_torque: PinionTorque,
    /// Rack position `s`, m.
    rack_position: RackPosition,
    /// Rack velocity `s_dot`, m/s.
    rack_velocity: RackVelocity,
    /// Rack force of the kingpin moments, `F_ext`, N.
    rack_force: RackForce,
    /// Force of the end stops on the rack, N.
    stop_force: StopForce,
    /// Shaft ratio `i_u`.
    shaft_ratio: ShaftRatio,
    /// Linkage ratio `d delta_m / ds`, rad/m.
    linkage_ratio: LinkageRatio,
    /// Overall ratio `i = d theta_sw / d delta_m`.
    overall_ratio: OverallRatio,
    /// Local pinion radius `ds / d theta_p = 1 / q(s)`, m/rad.
    gear_ratio: GearRatio,
    /// Torsion-bar torque `T_tb` with assist; without, the torque the rigid column carries
    /// into the Cardan joints, `i_u T_g`, N.m.
    torsion_bar_torque: TorsionBarTorque,
    /// Assist torque `T_a` where it acts (pinion-equivalent for rack assist), N.m.
    assist_torque: AssistTorque,
    /// Lower-column angle `theta_c` (the steering-wheel angle without assist), rad.
    column_angle: ColumnAngle,
    /// Column friction torque `T_fc`, N.m.
    column_friction_torque: ColumnFrictionTorque,
    /// Rack friction force `F_fr`, N.
    rack_friction_force: RackFrictionForce,
    /// Kinetic plus elastic energy, with the friction bristles' (DESIGN.md 2.4 and 5), J.
    energy: Energy,
    /// The assist motor's rotor angle, rad (0 without assist).
    motor_angle: MotorAngle,
    /// The assist motor's rotor speed, rad/s.
    motor_speed: MotorSpeed,
    /// The torque the assist motor delivers `T_m`, N.m at the rotor.
    motor_torque: MotorTorque,
    /// The assist motor's current `T_m / k_t`, A.
    motor_current: MotorCurrent,
    /// The torque sensor's reading `k_tb (theta_sw - theta_c)` (through its filter), N.m.
    sensor_torque: SensorTorque,
    /// The motor gear's friction at the driven shaft, N.m, opposing its turning when positive.
    gear_friction_torque: GearFrictionTorque,
    /// Steer-by-wire: the mean road-wheel angle the ratio law (or the host) commands, rad.
    road_wheel_angle_command: RoadWheelAngleCommand,
    /// Steer-by-wire: the rack position of that command through the linkage's inverse, m.
    rack_position_command: RackPositionCommand,
    /// Steer-by-wire: the rack force the rack motor sees, its torque through its reduction
    /// less its own inertia's share, N.
    rack_force_estimate: RackForceEstimate,
    /// Steer-by-wire: steering-wheel angle over mean road-wheel angle (the law's ratio).
    by_wire_ratio: ByWireRatio,
    /// Steer-by-wire: commanded less actual rack position, m.
    tracking_error: TrackingError,
    /// The rack motor's rotor angle, rad (0 without one).
    rack_motor_angle: RackMotorAngle,
    /// The rack motor's rotor speed, rad/s.
    rack_motor_speed: RackMotorSpeed,
    /// The torque the rack motor delivers, N.m at the rotor.
    rack_motor_torque: RackMotorTorque,
    /// The rack motor's current, A.
    rack_motor_current: RackMotorCurrent,
    /// Steer-by-wire: the torque the hand-wheel motor is asked for at the column (the feel
    /// law's, or the host's), N.m.
    feel_torque: FeelTorque,
    /// Steer-by-wire with the clutch closed: the joints' offset, column angle less the
    /// joints' input angle, rad.
    clutch_offset: ClutchOffset,
}
