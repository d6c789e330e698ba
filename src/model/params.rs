//! The steering system's parameters, their defaults (DESIGN.md section 3) and the rule each
//! one obeys. [`super::SteeringSystem::build`] checks a set of them together.
//!
//! Errors name the parameter by its interface name (`cardan.bendAngle1`, ...), the name a
//! user typed, and give the value and the rule it broke.


/// One degree in rad, as `f64::to_radians` computes it.
const DEGREE: f64 = std::f64::consts::PI / 180.0;

/// Declares every parameter once: its field, its identifier, its interface name, its
/// default and its rule. From that one list come the [`Parameters`] struct, its defaults,
/// the [`ParameterId`] enum with names and rules, and exhaustive access by identifier; the
/// variable table (modelDescription/variables.rs) takes names, start values and minima
/// from here, so a new parameter is one line here and one row there.
///
/// The list is in segments of plain parameters, each followed by a motor if one sits there:
/// `motor <field>: <MotorId>;` puts a whole [`MotorParameters`] (the one definition of a
/// motor's parameters, `motor_parameters!`) at that place, named with that motor's prefix
/// (`motor.`, `rackMotor.`), as [`ParameterId::Motor`].
macro_rules! parameters {
    ($( { $( $(#[doc = $doc:literal])* $field:ident: $id:ident = ($name:literal, $default:expr, $rule:ident), )* }
        $( motor $motor_field:ident: $motor:ident; )? )*) => {
        /// Every physical parameter, SI units.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Parameters {
            $( $( $(#[doc = $doc])* pub $field: f64, )* $( pub $motor_field: MotorParameters, )? )*
        }

        /// Names a parameter.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum ParameterId {
            $( $( $id, )* )*
            /// A parameter of one of the motors.
            Motor(MotorId, MotorParameter),
        }

        impl ParameterId {
            /// Every parameter, in declaration order (a motor's where it is declared).
            pub const ALL: &'static [ParameterId] = &{
                const COUNT: usize = 0 $( $( + { let _ = ParameterId::$id; 1 } )* $( + { let _ = MotorId::$motor; MotorParameter::ALL.len() } )? )*;
                let mut all = [ParameterId::Motor(MotorId::Hand, MotorParameter::Inertia); COUNT];
                let mut n = 0;
                $(
                    $( all[n] = ParameterId::$id; n += 1; )*
                    $(
                        let mut k = 0;
                        while k < MotorParameter::ALL.len() {
                            all[n] = ParameterId::Motor(MotorId::$motor, MotorParameter::ALL[k]);
                            n += 1;
                            k += 1;
                        }
                    )?
                )*
                assert!(n == COUNT);
                all
            };

            /// The interface name (`cardan.bendAngle1`, ...), the name a user types.
            pub const fn name(self) -> &'static str {
                match self { $( $( ParameterId::$id => $name, )* )* ParameterId::Motor(motor, m) => m.name(motor) }
            }

            /// The rule its value must obey.
            pub const fn rule(self) -> Rule {
                match self { $( $( ParameterId::$id => Rule::$rule, )* )* ParameterId::Motor(_, m) => m.rule() }
            }

            /// Its default (the study's manual steering system).
            pub const fn default_value(self) -> f64 {
                Parameters::DEFAULT.get(self)
            }
        }

        impl Parameters {
            /// The defaults (DESIGN.md section 3).
            pub const DEFAULT: Parameters = Parameters { $( $( $field: $default, )* $( $motor_field: MotorParameters::DEFAULT, )? )* };

            /// The value of parameter `id`.
            pub const fn get(&self, id: ParameterId) -> f64 {
                match id { $( $( ParameterId::$id => self.$field, )* )* ParameterId::Motor(motor, m) => self.motor_parameters(motor).get(m) }
            }

            /// The field of parameter `id`.
            pub fn field_mut(&mut self, id: ParameterId) -> &mut f64 {
                match id {
                    $( $( ParameterId::$id => &mut self.$field, )* )*
                    ParameterId::Motor(motor, m) => match motor { $( $( MotorId::$motor => self.$motor_field.field_mut(m), )? )* },
                }
            }

            /// The parameters of motor `motor`.
            pub const fn motor_parameters(&self, motor: MotorId) -> &MotorParameters {
                match motor { $( $( MotorId::$motor => &self.$motor_field, )? )* }
            }
        }
    };
}

/// The motors of the steering system (DESIGN.md sections 9 and 11), each with the whole set
/// of [`MotorParameters`] under its prefix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorId {
    /// `motor.*`: the assist motor, in steer-by-wire the hand-wheel motor on the lower column.
    Hand,
    /// `rackMotor.*`: the road-wheel actuator of steer-by-wire, at the rack (its reduction
    /// per pinion-equivalent angle `s / r_p`).
    Rack,
}

/// Declares a motor's parameters once, with the name after the prefix, the default and the
/// rule: the [`MotorParameters`] struct and the [`MotorParameter`] enum, named under each
/// [`MotorId`]'s prefix.
macro_rules! motor_parameters {
    ($( $(#[doc = $doc:literal])* $field:ident: $id:ident = ($suffix:literal, $default:expr, $rule:ident), )*) => {
        /// The parameters of one motor and its gear (DESIGN.md 9), SI units at the rotor unless
        /// they say "at the driven shaft".
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct MotorParameters {
            $( $(#[doc = $doc])* pub $field: f64, )*
        }

        /// Names one parameter of a motor.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum MotorParameter {
            $( $id, )*
        }

        impl MotorParameter {
            /// Every parameter of a motor, in declaration order.
            pub const ALL: &'static [MotorParameter] = &[$(MotorParameter::$id),*];

            /// The interface name under `motor`'s prefix (`motor.inertia`, `rackMotor.inertia`).
            pub const fn name(self, motor: MotorId) -> &'static str {
                match motor {
                    MotorId::Hand => match self { $( MotorParameter::$id => concat!("motor.", $suffix), )* },
                    MotorId::Rack => match self { $( MotorParameter::$id => concat!("rackMotor.", $suffix), )* },
                }
            }

            /// The rule its value must obey.
            pub const fn rule(self) -> Rule {
                match self { $( MotorParameter::$id => Rule::$rule, )* }
            }
        }

        impl MotorParameters {
            /// The defaults (DESIGN.md 9): one set serves every motor and location.
            pub const DEFAULT: MotorParameters = MotorParameters { $( $field: $default, )* };

            /// The value of parameter `id`.
            pub const fn get(&self, id: MotorParameter) -> f64 {
                match id { $( MotorParameter::$id => self.$field, )* }
            }

            /// The field of parameter `id`.
            pub fn field_mut(&mut self, id: MotorParameter) -> &mut f64 {
                match id { $( MotorParameter::$id => &mut self.$field, )* }
            }
        }
    };
}

motor_parameters! {
    /// Rotor inertia `J_m`, kg.m2 (seen at the shaft it drives as `N^2 J_m`).
    inertia: Inertia = ("inertia", 4.5e-4, NonNegative),
    /// Rotor damping `c_m`, N.m.s/rad (seen as `N^2 c_m`).
    damping: Damping = ("damping", 3.3e-3, NonNegative),
    /// Reduction `N` of the motor's gear: motor angle per angle of the shaft it drives (at
    /// the rack per pinion-equivalent angle `s / r_p`).
    reduction: Reduction = ("reduction", 22.0, Positive),
    /// Stiffness of the motor's gear at the driven shaft, N.m/rad; 0 is a rigid gear (the
    /// rotor turns with the shaft).
    gear_stiffness: GearStiffness = ("gearStiffness", 0.0, NonNegative),
    /// Free play of the motor's gear at the driven shaft (with a compliant gear), rad.
    gear_lash: GearLash = ("gearLash", 0.0, NonNegative),
    /// Friction `T_0` of the motor's gear without load, at the driven shaft, N.m.
    gear_friction: GearFriction = ("gearFriction", 0.0, NonNegative),
    /// Forward efficiency `eta` of the motor's gear: its friction grows by `(1 - eta) |N T_m|`
    /// with the torque it carries.
    gear_efficiency: GearEfficiency = ("gearEfficiency", 1.0, Efficiency),
    /// Peak torque of the motor (its current limit), N.m.
    peak_torque: PeakTorque = ("peakTorque", 5.0, Positive),
    /// Rotor speed up to which the peak torque is available, rad/s.
    corner_speed: CornerSpeed = ("cornerSpeed", 150.0, NonNegative),
    /// Rotor speed at which the supply leaves no torque, rad/s (above the corner speed).
    no_load_speed: NoLoadSpeed = ("noLoadSpeed", 400.0, Positive),
    /// Torque constant `k_t` of the motor, N.m/A.
    torque_constant: TorqueConstant = ("torqueConstant", 0.06, Positive),
}

parameters! {
    {
        /// Bend angle `beta1` between input and intermediate shaft, rad.
        bend_angle_1: BendAngle1 = ("cardan.bendAngle1", 20.0 * DEGREE, BendAngle),
        /// Bend angle `beta2` between intermediate and output shaft, rad.
        bend_angle_2: BendAngle2 = ("cardan.bendAngle2", 30.0 * DEGREE, BendAngle),
        /// Phase angle `alpha` between the two yokes on the intermediate shaft, rad.
        phase_angle: PhaseAngle = ("cardan.phaseAngle", 0.0, Finite),
        /// Plane angle `psi` between the two bend planes, rad.
        plane_angle: PlaneAngle = ("cardan.planeAngle", 0.0, Finite),
        /// Initial angle `theta0` of the input yoke from bend plane 1 at straight ahead, rad.
        initial_angle: InitialAngle = ("cardan.initialAngle", 60.0 * DEGREE, Finite),
        /// Steering-wheel (and input shaft) inertia `J_sw`, kg.m2.
        steering_wheel_inertia: SteeringWheelInertia = ("steeringWheel.inertia", 0.04, Positive),
        /// Steering-wheel damping to ground `c_sw`, N.m.s/rad.
        steering_wheel_damping: SteeringWheelDamping = ("steeringWheel.damping", 0.3, NonNegative),
        /// Pinion pitch radius `r_p`, m.
        pinion_radius: PinionRadius = ("gear.pinionRadius", 0.00875, Positive),
        /// Steering-gear torsional stiffness `k_g`, N.m/rad.
        gear_stiffness: GearStiffness = ("gear.stiffness", 115.0, Positive),
        /// Steering-gear torsional damping `c_g`, N.m.s/rad.
        gear_damping: GearDamping = ("gear.damping", 0.5, NonNegative),
        /// Rack mass `m_r`, kg.
        rack_mass: RackMass = ("rack.mass", 3.0, Positive),
        /// Rack damping to ground `c_r`, N.s/m.
        rack_damping: RackDamping = ("rack.damping", 2000.0, NonNegative),
        /// Rack travel to either end stop `s_max`, m.
        travel_limit: TravelLimit = ("rack.travelLimit", 0.075, Positive),
        /// Stiffness of the rack end stops, N/m.
        stop_stiffness: StopStiffness = ("rack.stopStiffness", 5.0e6, Positive),
        /// Damping of the rack end stops (fully engaged 0.5 mm into the stop), N.s/m.
        stop_damping: StopDamping = ("rack.stopDamping", 5.0e3, NonNegative),
        /// Inertia of one wheel about its kingpin `J_kp`, kg.m2.
        kingpin_inertia: KingpinInertia = ("wheel.kingpinInertia", 0.3, NonNegative),
        /// Kingpin distance `n`, m.
        kingpin_distance: KingpinDistance = ("linkage.kingpinDistance", 1.40, Positive),
        /// Rack length between the inner ball joints `p`, m.
        rack_length: RackLength = ("linkage.rackLength", 0.72, Positive),
        /// Rack offset behind the kingpin line `d`, m.
        rack_offset: RackOffset = ("linkage.rackOffset", 0.14, Finite),
        /// Knuckle-arm length `q`, m.
        arm_length: ArmLength = ("linkage.armLength", 0.14, Positive),
        /// Tie-rod length `j`, m.
        tie_rod_length: TieRodLength = ("linkage.tieRodLength", 0.305, Positive),
        /// Where the power assist acts (DESIGN.md 5): 0 none (manual steering, rigid column),
        /// 1 column, 2 pinion, 3 rack. An Integer variable of the interface.
        assist_type: AssistType = ("assist.type", 0.0, AssistType),
        /// Assist gain at standstill `G_0`: assist torque per N.m of torsion-bar torque.
        assist_gain: AssistGain = ("assist.gain", 3.0, NonNegative),
        /// Speed `V_ref` at which the gain has halved and active damping and return are fully
        /// on, m/s.
        assist_reference_speed: AssistReferenceSpeed = ("assist.referenceSpeed", 15.0, Positive),
        /// Torsion-bar torque below which there is no assist `T_0`, N.m.
        assist_deadband: AssistDeadband = ("assist.deadband", 0.2, NonNegative),
        /// Limit of the total assist torque `T_max`, N.m.
        assist_max_torque: AssistMaxTorque = ("assist.maxTorque", 60.0, NonNegative),
        /// Time constant `tau_a` of the assist's first-order lag, s (0: no lag).
        assist_time_constant: AssistTimeConstant = ("assist.timeConstant", 0.005, NonNegative),
        /// Active damping `c_a` of the lower column, N.m.s/rad (scheduled with speed).
        assist_active_damping: AssistActiveDamping = ("assist.activeDamping", 0.0, NonNegative),
        /// Active return `k_a` of the lower column toward centre, N.m/rad (scheduled with speed).
        assist_active_return: AssistActiveReturn = ("assist.activeReturn", 0.0, NonNegative),
        /// Torsion-bar stiffness `k_tb` between steering wheel and lower column, N.m/rad.
        torsion_bar_stiffness: TorsionBarStiffness = ("torsionBar.stiffness", 115.0, Positive),
        /// Torsion-bar damping `c_tb`, N.m.s/rad: the bar's own material damping. The torque
        /// sensor does not see it (it measures the twist); the controller's stabilising term is
        /// its torque-derivative compensation, `assist.torqueDerivativeTime` (DESIGN.md 9).
        torsion_bar_damping: TorsionBarDamping = ("torsionBar.damping", 0.05, NonNegative),
        /// Inertia `J_c` of the lower column itself, kg.m2 (the assist motor's rotor is a part of
        /// its own, `motor.inertia`, seen through `motor.reduction`).
        column_inertia: ColumnInertia = ("column.inertia", 0.03, Positive),
        /// Damping `c_c` of the lower column to ground, N.m.s/rad.
        column_damping: ColumnDamping = ("column.damping", 0.05, NonNegative),
        /// Column friction level (sliding torque), N.m: on the lower column with assist, on the
        /// steering wheel without.
        column_friction_torque: ColumnFrictionTorque = ("column.frictionTorque", 0.0, NonNegative),
        /// Presliding (bristle) stiffness of the column friction, N.m/rad.
        column_friction_stiffness: ColumnFrictionStiffness = ("column.frictionStiffness", 2000.0, Positive),
        /// Rack friction level (sliding force), N.
        rack_friction_force: RackFrictionForce = ("rack.frictionForce", 0.0, NonNegative),
        /// Presliding (bristle) stiffness of the rack friction, N/m.
        rack_friction_stiffness: RackFrictionStiffness = ("rack.frictionStiffness", 2.0e6, Positive),
        /// Pinion radius `r_1` beyond the end of the variable-ratio blend, m; 0 = the same as
        /// gear.pinionRadius (a constant ratio).
        pinion_radius_end: PinionRadiusEnd = ("gear.pinionRadiusEnd", 0.0, NonNegative),
        /// Rack travel `s_1` where the ratio blend starts, m.
        variable_ratio_start: VariableRatioStart = ("gear.variableRatioStart", 0.02, NonNegative),
        /// Rack travel `s_2` where the ratio blend ends, m.
        variable_ratio_end: VariableRatioEnd = ("gear.variableRatioEnd", 0.05, Positive),
        /// Frequency `f` of the critically damped second-order filter the steering wheel follows
        /// the angle input through when the host integrates the model (Model Exchange, angle
        /// input: there are no input derivatives), Hz: `w = 2 pi f`, `theta_sw'' = w^2 (u -
        /// theta_sw) - 2 w omega_sw`. Co-Simulation does not use it.
        angle_filter_frequency: AngleFilterFrequency = ("driver.angleFilterFrequency", 200.0, Positive),
        /// How the angle input runs inside a Co-Simulation step for which the host gave no input
        /// derivatives (DESIGN.md 3.1): 1 ramps from where the steering wheel is to the value
        /// set, over the step (a host that sends values only gets the rate it cannot send, one
        /// step late), 0 holds the value set (a zero-order hold). An Integer variable of the
        /// interface; the physics does not read it.
        angle_interpolation: AngleInterpolation = ("driver.angleInterpolation", 1.0, Switch),
    }
    motor motor: Hand;
    {
        /// Time constant of the torque sensor's first-order filter, s (0: none).
        sensor_time_constant: SensorTimeConstant = ("torqueSensor.timeConstant", 0.0, NonNegative),
        /// Torque-derivative compensation `tau_d` of the assist controller, s: the law boosts
        /// the sensor's torque plus `k_tb tau_d` times the twist's rate.
        assist_torque_derivative_time: AssistTorqueDerivativeTime = ("assist.torqueDerivativeTime", 0.0, NonNegative),
        /// Twist of the torsion bar at which it meets its stop, rad.
        torsion_bar_max_twist: TorsionBarMaxTwist = ("torsionBar.maxTwist", 0.1, NonNegative),
        /// Stiffness of the torsion bar's stop beyond `torsionBar.maxTwist`, N.m/rad.
        torsion_bar_stop_stiffness: TorsionBarStopStiffness = ("torsionBar.stopStiffness", 1.0e4, NonNegative),
        /// Total free play between the Cardan joints' output and the pinion (the joints'
        /// clearance and the mesh's backlash, lumped), rad: a dead zone in the gear spring.
        gear_lash: GearLash = ("gear.lash", 0.0, NonNegative),
        /// The steering system's architecture (DESIGN.md 11): 0 mechanical (the shaft and the
        /// Cardan joints from the steering wheel to the rack), 1 steer-by-wire (the column cut:
        /// a ratio law, the rack motor and a clutch back to the joints). An Integer variable.
        architecture: Architecture = ("steering.architecture", 0.0, Architecture),
        /// Steer-by-wire: which ratio law makes the road-wheel command, 0 constant, 1
        /// speed-dependent, 2 constant yaw-rate gain, 3 a map. An Integer variable.
        ratio_law: RatioLaw = ("sbw.ratioLaw", 0.0, RatioLaw),
        /// Steer-by-wire: the constant ratio (law 0), steering-wheel angle over mean road-wheel
        /// angle.
        ratio: Ratio = ("sbw.ratio", 15.0, Positive),
        /// Steer-by-wire, law 1: the ratio up to `sbw.speedLow`.
        ratio_low: RatioLow = ("sbw.ratioLow", 9.5, Positive),
        /// Steer-by-wire, law 1: the ratio from `sbw.speedHigh`.
        ratio_high: RatioHigh = ("sbw.ratioHigh", 15.0, Positive),
        /// Steer-by-wire, law 1: the speed up to which the low ratio holds, m/s.
        speed_low: SpeedLow = ("sbw.speedLow", 5.0, NonNegative),
        /// Steer-by-wire, law 1: the speed from which the high ratio holds, m/s.
        speed_high: SpeedHigh = ("sbw.speedHigh", 25.0, Positive),
        /// Steer-by-wire, law 2: the steady yaw-rate gain `K_r` to steering-wheel angle, 1/s.
        yaw_rate_gain: YawRateGain = ("sbw.yawRateGain", 0.33, Positive),
        /// Steer-by-wire, law 2: the wheelbase `L` of the single track, m.
        wheelbase: Wheelbase = ("sbw.wheelbase", 2.72, Positive),
        /// Steer-by-wire, law 2: the understeer gradient `K_us`, rad per m/s2.
        understeer_gradient: UndersteerGradient = ("sbw.understeerGradient", 3.671e-3, NonNegative),
        /// Steer-by-wire, law 2: the smallest ratio the law may reach.
        ratio_min: RatioMin = ("sbw.ratioMin", 9.5, Positive),
        /// Steer-by-wire, law 2: the largest ratio the law may reach.
        ratio_max: RatioMax = ("sbw.ratioMax", 20.0, Positive),
        /// Steer-by-wire: 0 the ratio law makes the road-wheel command, 1 the input
        /// `sbw.roadWheelAngleExternal` does. An Integer variable.
        command_source: CommandSource = ("sbw.commandSource", 0.0, Switch),
        /// Steer-by-wire: the rack position loop's bandwidth (its natural frequency), Hz.
        rack_bandwidth: RackBandwidth = ("sbw.rackBandwidth", 8.0, Positive),
        /// Steer-by-wire: the rack position loop's damping ratio.
        rack_damping_ratio: RackDampingRatio = ("sbw.rackDampingRatio", 0.8, Positive),
        /// Steer-by-wire: the feel's gain `G_f` on the rack force the rack motor sees through the
        /// law's gear, before the boost's schedule: 1 is the manual system's torque.
        feel_gain: FeelGain = ("sbw.feelGain", 1.0, NonNegative),
        /// Steer-by-wire: the feel's damping of the steering wheel's speed, N.m.s/rad.
        feel_damping: FeelDamping = ("sbw.feelDamping", 0.1, NonNegative),
        /// Steer-by-wire: the feel's friction level (event-free), N.m.
        feel_friction: FeelFriction = ("sbw.feelFriction", 0.5, NonNegative),
        /// Steer-by-wire: the feel's centring stiffness, N.m/rad.
        feel_stiffness: FeelStiffness = ("sbw.feelStiffness", 1.0, NonNegative),
        /// Steer-by-wire: the virtual end stop's stiffness beyond the steering-wheel angle where
        /// the ratio law reaches full rack travel, N.m/rad.
        end_stop_stiffness: EndStopStiffness = ("sbw.endStopStiffness", 300.0, NonNegative),
        /// Steer-by-wire: 0 the feel law drives the hand-wheel motor, 1 the input
        /// `sbw.feelTorqueExternal` does. An Integer variable.
        feel_source: FeelSource = ("sbw.feelSource", 0.0, Switch),
    }
    motor rack_motor: Rack;
    {
        /// Steer-by-wire: the feel's boost `B`, scheduled as section 5's assist gain:
        /// `g(V) = G_f / (1 + B / (1 + |V| / V_f))`, light at parking, heavier with speed.
        feel_boost: FeelBoost = ("sbw.feelBoost", 3.0, NonNegative),
        /// Steer-by-wire: the feel's reference speed `V_f`, m/s.
        feel_reference_speed: FeelReferenceSpeed = ("sbw.feelReferenceSpeed", 15.0, Positive),
        /// Steer-by-wire: the presliding (bristle) stiffness of the feel's friction, N.m/rad.
        feel_friction_stiffness: FeelFrictionStiffness = ("sbw.feelFrictionStiffness", 2000.0, Positive),
        /// Steer-by-wire: the feel's active return, N.m/rad, scheduled as the assist's:
        /// `-min(1, |V| / V_f) k_r theta`, off at standstill.
        feel_active_return: FeelActiveReturn = ("sbw.feelActiveReturn", 0.0, NonNegative),
        /// Steer-by-wire: the feel's damping of the torsion bar's twist rate, N.m.s/rad: the
        /// hand-wheel motor adds `c_tw (omega_sw - omega_c)` at the lower column (the torque
        /// sensor's rate), zero at rest and in a common rotation of wheel and column.
        feel_twist_damping: FeelTwistDamping = ("sbw.feelTwistDamping", 0.0, NonNegative),
    }
}

/// Pairs of parameters whose first must stay below its second (lower, upper): a set that
/// breaks one is refused naming the parameter it set.
pub const ORDERED_PAIRS: &[(ParameterId, ParameterId)] = &[
    (ParameterId::Motor(MotorId::Hand, MotorParameter::CornerSpeed), ParameterId::Motor(MotorId::Hand, MotorParameter::NoLoadSpeed)),
    (ParameterId::Motor(MotorId::Rack, MotorParameter::CornerSpeed), ParameterId::Motor(MotorId::Rack, MotorParameter::NoLoadSpeed)),
];

impl Default for Parameters {
    fn default() -> Self {
        Parameters::DEFAULT
    }
}

/// A parameter set that cannot describe a steering system, with the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    pub message: String,
    /// The one parameter at fault, when one alone is (a rule broken, a stiffness too high
    /// to integrate); None when the fault lies in several together (a linkage that cannot
    /// close, a ratio blend that ends before it starts).
    pub culprit: Option<ParameterId>,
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
    /// One of 0, 1, 2, 3 (none, column, pinion, rack).
    AssistType,
    /// 0 (off) or 1 (on).
    Switch,
    /// An efficiency: in (0, 1].
    Efficiency,
    /// 0 (mechanical) or 1 (steer-by-wire).
    Architecture,
    /// One of 0, 1, 2, 3 (constant, speed-dependent, constant yaw-rate gain, map).
    RatioLaw,
}

impl Rule {
    /// The largest value allowed, where the rule has one (the `max` attribute).
    pub const fn max(self) -> Option<f64> {
        match self {
            Rule::AssistType | Rule::RatioLaw => Some(3.0),
            Rule::Switch | Rule::Efficiency | Rule::Architecture => Some(1.0),
            Rule::Finite | Rule::Positive | Rule::NonNegative | Rule::BendAngle => None,
        }
    }

    /// The smallest value allowed, where the rule has one that is allowed itself (the
    /// `min` attribute of modelDescription.xml).
    pub const fn min(self) -> Option<f64> {
        match self {
            Rule::NonNegative | Rule::AssistType | Rule::Switch | Rule::Architecture | Rule::RatioLaw => Some(0.0),
            Rule::Finite | Rule::Positive | Rule::BendAngle | Rule::Efficiency => None,
        }
    }

    /// Checks `value` of the parameter called `name` against the rule.
    pub fn check(self, name: &str, value: f64) -> Result<(), ParameterError> {
        let fail = |why: &str| Err(ParameterError { message: format!("{name} = {value} is refused: {why}"), culprit: None });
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
            Rule::AssistType if !(value.fract() == 0.0 && (0.0..=3.0).contains(&value)) => {
                fail("the assist acts nowhere (0), on the column (1), on the pinion (2) or on the rack (3)")
            }
            Rule::Switch if !(value == 0.0 || value == 1.0) => fail("it is 0 (off) or 1 (on)"),
            Rule::Architecture if !(value == 0.0 || value == 1.0) => fail("the steering is mechanical (0) or steer-by-wire (1)"),
            Rule::RatioLaw if !(value.fract() == 0.0 && (0.0..=3.0).contains(&value)) => {
                fail("the ratio law is constant (0), speed-dependent (1), of constant yaw-rate gain (2) or a map (3)")
            }
            Rule::Efficiency if !(value > 0.0 && value <= 1.0) => fail("an efficiency lies in (0, 1]"),
            _ => Ok(()),
        }
    }
}

impl Parameters {
    /// Checks every parameter against its rule, and the [`ORDERED_PAIRS`].
    pub fn check_each(&self) -> Result<(), ParameterError> {
        ParameterId::ALL.iter().try_for_each(|&id| {
            id.rule().check(id.name(), self.get(id)).map_err(|e| ParameterError { culprit: Some(id), ..e })
        })?;
        // Which of a pair is at fault is the host's to say (check_order_of); here, neither.
        ORDERED_PAIRS
            .iter()
            .try_for_each(|&(low, high)| self.check_order(low, high, high).map_err(|e| ParameterError { culprit: None, ..e }))
    }

    /// Checks that `low` stays below `high`, blaming `culprit` (the one of them a host has
    /// just set) when it does not.
    pub fn check_order(&self, low: ParameterId, high: ParameterId, culprit: ParameterId) -> Result<(), ParameterError> {
        if self.get(low) < self.get(high) {
            return Ok(());
        }
        let (other, relation) = if culprit == low { (high, "below") } else { (low, "above") };
        Err(ParameterError {
            message: format!(
                "{} = {} is refused: it must lie {relation} {} = {}",
                culprit.name(),
                self.get(culprit),
                other.name(),
                self.get(other)
            ),
            culprit: Some(culprit),
        })
    }

    /// The [`ORDERED_PAIRS`] check for a set of `changed`: the pair it breaks, blaming it.
    pub fn check_order_of(&self, changed: ParameterId) -> Result<(), ParameterError> {
        ORDERED_PAIRS
            .iter()
            .filter(|&&(low, high)| changed == low || changed == high)
            .try_for_each(|&(low, high)| self.check_order(low, high, changed))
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
        assert!(Parameters::default().check_each().is_ok());
        let mut p = Parameters::default();
        *p.field_mut(ParameterId::RackMass) = -1.0;
        assert_eq!(p.rack_mass, -1.0);
        assert!(p.check_each().unwrap_err().message.contains("rack.mass = -1 is refused"));
    }
}
