//! What acts on the steering from outside: the driver ([`Drive`]) and the car ([`Loads`])
//! over a communication step; and at one instant, in the scalar of the evaluation, how the
//! steering wheel moves ([`WheelMotion`]) and what the loads are ([`LoadValues`]).

use crate::model::scalar::Real;
use crate::model::states::Direction;

/// What acts on the steering from the car over a communication step: the kingpin moments
/// from the tyres, N.m, positive when they steer that wheel left, with their rates (N.m/s)
/// for the moments' course within the step; and what the assist reads: the vehicle speed and
/// a host's own assist torque, with their rates (m/s2, N.m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    pub left: f64,
    pub right: f64,
    pub left_rate: f64,
    pub right_rate: f64,
    /// Vehicle speed `V`, m/s.
    pub vehicle_speed: f64,
    /// A host's own assist torque `T_ext`, N.m.
    pub external_assist: f64,
    pub vehicle_speed_rate: f64,
    pub external_assist_rate: f64,
    /// Steer-by-wire: the clutch back to the joints, closed (discrete: it changes only at a
    /// step's start).
    pub clutch: bool,
    /// Steer-by-wire: a host's mean road-wheel angle command (rad) and feel torque (N.m),
    /// with their rates.
    pub road_wheel_angle_external: f64,
    pub feel_torque_external: f64,
    pub road_wheel_angle_external_rate: f64,
    pub feel_torque_external_rate: f64,
}

impl Loads {
    /// Constant moments.
    pub fn new(left: f64, right: f64) -> Self {
        Loads { left, right, ..Default::default() }
    }

    /// The moments `t` seconds after the start of the step.
    #[inline]
    pub(super) fn at(&self, t: f64) -> (f64, f64) {
        (self.left + self.left_rate * t, self.right + self.right_rate * t)
    }

    /// Every load `t` seconds after the start of the step.
    #[inline]
    pub(super) fn values_at(&self, t: f64) -> LoadValues<f64> {
        let (left, right) = self.at(t);
        LoadValues {
            left,
            right,
            vehicle_speed: self.vehicle_speed + self.vehicle_speed_rate * t,
            external: self.external_assist + self.external_assist_rate * t,
            road_wheel_angle_external: self.road_wheel_angle_external + self.road_wheel_angle_external_rate * t,
            feel_torque_external: self.feel_torque_external + self.feel_torque_external_rate * t,
        }
    }

    /// True when any load has a rate (else every load holds over the step). A NaN rate
    /// counts as one.
    #[inline]
    pub(super) fn have_rates(&self) -> bool {
        [
            self.left_rate,
            self.right_rate,
            self.vehicle_speed_rate,
            self.external_assist_rate,
            self.road_wheel_angle_external_rate,
            self.feel_torque_external_rate,
        ]
        .iter()
        .any(|&rate| rate != 0.0)
    }
}

/// What the driver does over one communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// Angle input: the steering wheel follows `theta(tau) = angle + speed tau +
    /// acceleration tau^2 / 2`, `tau` counted from the start of the step.
    Angle { angle: f64, speed: f64, acceleration: f64 },
    /// Torque input: the driver applies `torque + rate tau` (N.m) to the wheel; zero is
    /// hands off.
    Torque { torque: f64, rate: f64 },
}

impl Drive {
    /// True when what the driver applies changes over the step: a torque with a rate (a
    /// prescribed path's acceleration is one value over the step). A NaN rate counts as one.
    #[inline]
    pub(super) fn has_rate(&self) -> bool {
        matches!(*self, Drive::Torque { rate, .. } if rate != 0.0)
    }
}

/// How the steering wheel moves where outputs are taken.
#[derive(Clone, Copy)]
pub(in crate::model) enum WheelMotion<T> {
    /// Prescribed (angle input), with its acceleration `alpha_sw`, rad/s^2.
    Prescribed { acceleration: T },
    /// Driven by the driver's torque on the rim (torque input), N.m.
    Driven { torque: T },
}

/// The loads at one instant as scalars: kingpin moments (N.m), vehicle speed (m/s) and a
/// host's assist torque (N.m).
#[derive(Clone, Copy)]
pub(in crate::model) struct LoadValues<T> {
    pub(super) left: T,
    pub(super) right: T,
    pub(super) vehicle_speed: T,
    pub(super) external: T,
    pub(super) road_wheel_angle_external: T,
    pub(super) feel_torque_external: T,
}

impl<T: Real> LoadValues<T> {
    /// `loads` (their rates aside) with the derivative seeds of `direction` where `lift` puts
    /// them (`f64`: none).
    pub(in crate::model) fn of(loads: &Loads, direction: &Direction, lift: impl Fn(f64, f64) -> T) -> Self {
        LoadValues {
            left: lift(loads.left, direction.moment_left),
            right: lift(loads.right, direction.moment_right),
            vehicle_speed: lift(loads.vehicle_speed, direction.vehicle_speed),
            external: lift(loads.external_assist, direction.external_assist),
            road_wheel_angle_external: lift(loads.road_wheel_angle_external, direction.road_wheel_angle_external),
            feel_torque_external: lift(loads.feel_torque_external, direction.feel_torque_external),
        }
    }
}
