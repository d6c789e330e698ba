//! The ratio law of steer-by-wire (DESIGN.md section 11): the mean road-wheel angle
//! command from the steering-wheel angle and the vehicle speed, now that no shaft fixes it.
//!
//! The ratio `i` is the steering-wheel angle over the mean road-wheel angle
//! `delta_m = (delta_L + delta_R) / 2`, as the mechanical system's overall ratio is. Four
//! families (`sbw.ratioLaw`), each read at the speed's magnitude:
//!
//! ```text
//! 0 constant          delta = theta / i,  i = sbw.ratio
//! 1 speed-dependent   delta = theta / i(V),
//!                     i(V) = i_lo + (i_hi - i_lo) h(u),  h(u) = u^2 (3 - 2 u),
//!                     u = (V - V_lo) / (V_hi - V_lo) held to [0, 1]
//! 2 yaw-rate gain     delta = theta / i(V),
//!                     i(V) = V / (K_r (L + K_us V^2))  held to [i_min, i_max]
//! 3 map               delta = sign(theta) map(|theta|, V), bilinear, held at its ends
//! ```
//!
//! Law 1's blend is the cubic smoothstep of the *ratio* in speed: `h(0) = 0`, `h(1) = 1` and
//! `h'` zero at both ends, so `i(V)` and `di/dV` are continuous (C1) at `V_lo` and `V_hi`,
//! and `i` moves monotonically from `i_lo` to `i_hi` between them. Blending the ratio rather
//! than its inverse keeps the ratio, which is what the driver reads, on the straight cubic.
//!
//! Law 2 makes the single track's steady yaw-rate gain per steering-wheel angle constant:
//! the steady yaw rate at mean road-wheel angle `delta` is `r = V delta / (L + K_us V^2)`
//! (`delta = L / R + K_us a_y`, `a_y = V r`, `R = V / r`), so `r / theta = K_r` asks for the
//! ratio above. It vanishes at standstill (any wheel angle is reached with no hand angle)
//! and, for an understeering car, peaks at the characteristic speed `sqrt(L / K_us)` and
//! falls again above it; the clamp keeps it between `sbw.ratioMin` (the quickest the rack's
//! travel allows at parking) and `sbw.ratioMax`. Where a clamp holds, the gain is not
//! `K_r`: [`RatioLaw::report`] says below which speed (and above which, if any), as text
//! for the host's log, not a refusal.
//!
//! Law 3's map (`sbw.ratioTable`, a CSV text like the boost map's, read by the same
//! `Grid`): first row vehicle speeds (m/s), first column steering-wheel angles (rad, from
//! 0 up), cells the mean road-wheel angle (rad) there:
//!
//! ```text
//! theta/V, 0,     20,    40
//! 0,       0,     0,     0
//! 1,       0.105, 0.067, 0.067
//! 6,       0.63,  0.40,  0.40
//! ```
//!
//! Bilinear, odd in the angle, held beyond the table's ends (beyond the last angle the
//! command stops growing: put full lock inside the table). A map must start at 0 at angle 0
//! and rise strictly with the angle at every speed, or the command would stall or reverse.
//!
//! Everything evaluated inside the equations ([`RatioLaw::road_wheel_angle`],
//! [`RatioLaw::slope`], [`RatioLaw::full_lock_steering_wheel_angle`]) is generic over
//! [`Real`], so dual numbers carry exact derivatives in the angle and in the speed.
//!
//! Defaults (the integrator's parameter table takes them from [`RatioLawParameters::DEFAULT`]):
//!
//! | name | unit | default | meaning, and why this value |
//! |---|---|---|---|
//! | `sbw.ratioLaw` | - | 0 | 0 constant, 1 speed-dependent, 2 constant yaw-rate gain, 3 map |
//! | `sbw.ratio` | 1 | 15 | law 0's ratio: the manual system's kinematic on-centre ratio (14.85 with the default joints, docs/integration.md) |
//! | `sbw.ratioLow` | 1 | 9.5 | law 1's ratio up to `sbw.speedLow`: full lock (36.4 deg mean at the default 75 mm of rack) at 346 deg, within one turn each way (lock to lock 1.9 turns against the manual system's 3) |
//! | `sbw.ratioHigh` | 1 | 15 | law 1's ratio from `sbw.speedHigh`: the manual system's on-centre ratio at motorway speed |
//! | `sbw.speedLow` | m/s | 5 | law 1: parking and manoeuvring (18 km/h) take the quick ratio |
//! | `sbw.speedHigh` | m/s | 25 | law 1: from 90 km/h the manual ratio |
//! | `sbw.yawRateGain` | 1/s | 0.33 | law 2's `K_r`: the harness car's steady yaw rate per steering-wheel angle at 100 km/h with the manual ratio 15 (ratio 15.2 there, 10.6 at 40 km/h, 14.9 at 120 km/h) |
//! | `sbw.wheelbase` | m | 2.72 | law 2's `L`: the harness car's |
//! | `sbw.understeerGradient` | rad/(m/s2) | 3.671e-3 | law 2's `K_us`: the harness car's `m / L (b / C_f - a / C_r)` (2.06 deg/g) |
//! | `sbw.ratioMin` | 1 | 9.5 | law 2's quickest ratio: as `sbw.ratioLow`, what one turn to full lock allows (holds below 34.5 km/h by default) |
//! | `sbw.ratioMax` | 1 | 20 | law 2's slowest ratio: above the manual one, never reached by default (the law peaks at 15.2) |
//! | `sbw.ratioTable` | - | "" | law 3's CSV map |

use std::sync::Arc;

use crate::model::boost_map::{refused, segment, Grid, Layout, MapError, SpeedCell};
use crate::model::scalar::Real;

/// Why a set of ratio-law parameters was refused: the variable at fault and a sentence
/// naming it with its value.
#[derive(Debug, Clone, PartialEq)]
pub struct LawError {
    pub variable: &'static str,
    pub message: String,
}

impl std::fmt::Display for LawError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for LawError {}

/// `Err` naming `variable` at `value` and why it is refused.
pub(crate) fn refuse<T>(variable: &'static str, value: f64, why: &str) -> Result<T, LawError> {
    Err(LawError { variable, message: format!("{variable} = {value} is refused: {why}") })
}

/// Checks that `value` of `variable` is a finite number (and above zero when `positive`).
pub(crate) fn finite(variable: &'static str, value: f64, positive: bool) -> Result<(), LawError> {
    if !value.is_finite() {
        return refuse(variable, value, "it must be a finite number");
    }
    if positive && value <= 0.0 {
        return refuse(variable, value, "it must be greater than zero");
    }
    Ok(())
}

/// The ratio law's parameters as the interface names them (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioLawParameters {
    /// `sbw.ratioLaw`: 0, 1, 2 or 3 (an Integer variable, here as a number).
    pub law: f64,
    /// `sbw.ratio`, law 0.
    pub ratio: f64,
    /// `sbw.ratioLow`, `sbw.ratioHigh`, `sbw.speedLow` (m/s), `sbw.speedHigh` (m/s), law 1.
    pub ratio_low: f64,
    pub ratio_high: f64,
    pub speed_low: f64,
    pub speed_high: f64,
    /// `sbw.yawRateGain` K_r (1/s), `sbw.wheelbase` L (m), `sbw.understeerGradient` K_us
    /// (rad per m/s2), `sbw.ratioMin`, `sbw.ratioMax`, law 2.
    pub yaw_rate_gain: f64,
    pub wheelbase: f64,
    pub understeer_gradient: f64,
    pub ratio_min: f64,
    pub ratio_max: f64,
}

impl RatioLawParameters {
    /// The defaults of the module's table.
    pub const DEFAULT: RatioLawParameters = RatioLawParameters {
        law: 0.0,
        ratio: 15.0,
        ratio_low: 9.5,
        ratio_high: 15.0,
        speed_low: 5.0,
        speed_high: 25.0,
        yaw_rate_gain: 0.33,
        wheelbase: 2.72,
        understeer_gradient: 3.671e-3,
        ratio_min: 9.5,
        ratio_max: 20.0,
    };
}

impl Default for RatioLawParameters {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A checked ratio law.
#[derive(Debug, Clone, PartialEq)]
pub enum RatioLaw {
    /// Law 0: one ratio at every speed.
    Constant { ratio: f64 },
    /// Law 1: `low` up to `speed_low`, `high` from `speed_high`, the smoothstep between
    /// (`inverse_span` is `1 / (speed_high - speed_low)`).
    SpeedDependent { low: f64, high: f64, speed_low: f64, speed_high: f64, inverse_span: f64 },
    /// Law 2: the ratio of constant steady yaw-rate gain `gain` (1/s) for a single track of
    /// wheelbase `wheelbase` and understeer gradient `understeer`, held to `[min, max]`.
    YawRateGain { gain: f64, wheelbase: f64, understeer: f64, min: f64, max: f64 },
    /// Law 3: a map over steering-wheel angle and speed (shared by every copy of the system).
    Map(Arc<RatioMap>),
}

/// A ratio law at one vehicle speed ([`RatioLaw::at_speed`]): the speed, and for laws 0 to 2
/// the ratio `i(V)` and its inverse, which hold at every angle (zeros for a map, which reads
/// the speed where it is asked).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawAtSpeed<T = f64> {
    speed: T,
    ratio: T,
    slope: T,
}

impl RatioLaw {
    /// The law `parameters.law` names, its parameters checked (only those it uses, and
    /// `sbw.ratioTable`'s map for law 3), or why it cannot work, naming the variable.
    pub fn new(parameters: &RatioLawParameters, map: Option<Arc<RatioMap>>) -> Result<RatioLaw, LawError> {
        let p = parameters;
        finite("sbw.ratioLaw", p.law, false)?;
        let law = if p.law.fract() == 0.0 && (0.0..=3.0).contains(&p.law) { p.law as u8 } else { u8::MAX };
        match law {
            0 => {
                finite("sbw.ratio", p.ratio, true)?;
                Ok(RatioLaw::Constant { ratio: p.ratio })
            }
            1 => {
                finite("sbw.ratioLow", p.ratio_low, true)?;
                finite("sbw.ratioHigh", p.ratio_high, true)?;
                finite("sbw.speedLow", p.speed_low, false)?;
                finite("sbw.speedHigh", p.speed_high, false)?;
                if p.speed_low < 0.0 {
                    return refuse("sbw.speedLow", p.speed_low, "a speed must not be negative (the law reads the speed's magnitude)");
                }
                if p.speed_high <= p.speed_low {
                    return refuse("sbw.speedHigh", p.speed_high, &format!("it must lie above sbw.speedLow = {} (the blend runs from the low speed up)", p.speed_low));
                }
                Ok(RatioLaw::SpeedDependent {
                    low: p.ratio_low,
                    high: p.ratio_high,
                    speed_low: p.speed_low,
                    speed_high: p.speed_high,
                    inverse_span: 1.0 / (p.speed_high - p.speed_low),
                })
            }
            2 => {
                finite("sbw.yawRateGain", p.yaw_rate_gain, true)?;
                finite("sbw.wheelbase", p.wheelbase, true)?;
                finite("sbw.understeerGradient", p.understeer_gradient, false)?;
                finite("sbw.ratioMin", p.ratio_min, true)?;
                finite("sbw.ratioMax", p.ratio_max, true)?;
                if p.understeer_gradient < 0.0 {
                    return refuse(
                        "sbw.understeerGradient",
                        p.understeer_gradient,
                        "an oversteering single track's yaw-rate gain has a pole at its critical speed, where no ratio keeps it constant; give 0 or more",
                    );
                }
                if p.ratio_min > p.ratio_max {
                    return refuse("sbw.ratioMin", p.ratio_min, &format!("it must not lie above sbw.ratioMax = {}", p.ratio_max));
                }
                Ok(RatioLaw::YawRateGain { gain: p.yaw_rate_gain, wheelbase: p.wheelbase, understeer: p.understeer_gradient, min: p.ratio_min, max: p.ratio_max })
            }
            3 => match map {
                Some(map) => Ok(RatioLaw::Map(map)),
                // The fault is the missing map, not the law: before initialisation ends the
                // host may still be about to set sbw.ratioTable (the order of sets does not
                // matter), so the refusal names the table as its variable.
                None => Err(LawError {
                    variable: "sbw.ratioTable",
                    message: format!("sbw.ratioLaw = {} is refused: law 3 reads its map from sbw.ratioTable, which names no table", p.law),
                }),
            },
            _ => refuse("sbw.ratioLaw", p.law, "the law is 0 (constant), 1 (speed-dependent), 2 (constant yaw-rate gain) or 3 (a map)"),
        }
    }

    /// The ratio of laws 0 to 2 at speed `V` (its magnitude), which holds at every angle;
    /// None for a map.
    #[inline]
    fn ratio_of_speed<T: Real>(&self, speed: T) -> Option<T> {
        let v = speed.abs();
        match *self {
            RatioLaw::Constant { ratio } => Some(T::from(ratio)),
            RatioLaw::SpeedDependent { low, high, speed_low, inverse_span, .. } => {
                let u = ((v - speed_low) * inverse_span).clamp_to(0.0, 1.0);
                // h(u) = u^2 (3 - 2 u), written -2 u + 3 as elsewhere.
                let h = u * u * (u * -2.0 + 3.0);
                Some(h * (high - low) + low)
            }
            RatioLaw::YawRateGain { gain, wheelbase, understeer, min, max } => {
                Some((v / ((v * v * understeer + wheelbase) * gain)).clamp_to(min, max))
            }
            RatioLaw::Map(_) => None,
        }
    }

    /// The law at vehicle speed `V`: what of it depends on the speed alone, for
    /// [`Self::road_wheel_angle_at`], [`Self::slope_at`] and [`Self::full_lock_at`] (the
    /// stepping takes it once where the speed holds over an internal step).
    #[inline]
    pub fn at_speed<T: Real>(&self, speed: T) -> LawAtSpeed<T> {
        match self.ratio_of_speed(speed) {
            Some(ratio) => LawAtSpeed { speed, ratio, slope: T::from(1.0) / ratio },
            None => LawAtSpeed { speed, ratio: T::from(0.0), slope: T::from(0.0) },
        }
    }

    /// The mean road-wheel angle command (rad, positive = left) at steering-wheel angle
    /// `theta` (rad) and vehicle speed `V` (m/s): odd in `theta`, even in `V`.
    #[inline]
    pub fn road_wheel_angle<T: Real>(&self, steering_wheel_angle: T, speed: T) -> T {
        self.road_wheel_angle_at(steering_wheel_angle, &self.at_speed(speed))
    }

    /// [`Self::road_wheel_angle`] with the law at its speed `at`.
    #[inline(always)]
    pub fn road_wheel_angle_at<T: Real>(&self, steering_wheel_angle: T, at: &LawAtSpeed<T>) -> T {
        match self {
            RatioLaw::Map(map) => map.road_wheel_angle(steering_wheel_angle.abs(), at.speed) * steering_wheel_angle.signum(),
            // theta / i(V), as theta times 1 / i(V): a division sat at the head of each
            // stage's chain (command, rack loop, feel).
            _ => steering_wheel_angle * at.slope,
        }
    }

    /// The law's local gear `d delta / d theta` (rad per rad) at `theta` and `V`: `1 / i(V)`
    /// for laws 0 to 2, the map's slope along the angle (zero beyond its last angle, where it
    /// is held). Even in `theta`.
    #[inline]
    pub fn slope<T: Real>(&self, steering_wheel_angle: T, speed: T) -> T {
        self.slope_at(steering_wheel_angle, &self.at_speed(speed))
    }

    /// [`Self::slope`] with the law at its speed `at`.
    #[inline(always)]
    pub fn slope_at<T: Real>(&self, steering_wheel_angle: T, at: &LawAtSpeed<T>) -> T {
        match self {
            RatioLaw::Map(map) => map.slope(steering_wheel_angle.abs(), at.speed),
            _ => at.slope,
        }
    }

    /// The ratio `theta / delta` at `theta` and `V` (the `sbw.ratio` output): at `theta = 0`
    /// its limit, the on-centre ratio `1 / slope`.
    pub fn ratio_at(&self, steering_wheel_angle: f64, speed: f64) -> f64 {
        if steering_wheel_angle == 0.0 {
            1.0 / self.slope(0.0, speed)
        } else {
            steering_wheel_angle / self.road_wheel_angle(steering_wheel_angle, speed)
        }
    }

    /// The steering-wheel angle (rad, at or above 0) where the law's command reaches the mean
    /// road-wheel angle `max_road_wheel_angle` (the linkage's full travel) at speed `V`: where
    /// the virtual end stop begins. With a map that never reaches it, its last angle (beyond
    /// which the command is held).
    #[inline]
    pub fn full_lock_steering_wheel_angle<T: Real>(&self, speed: T, max_road_wheel_angle: f64) -> T {
        self.full_lock_at(&self.at_speed(speed), max_road_wheel_angle)
    }

    /// [`Self::full_lock_steering_wheel_angle`] with the law at its speed `at`.
    #[inline]
    pub fn full_lock_at<T: Real>(&self, at: &LawAtSpeed<T>, max_road_wheel_angle: f64) -> T {
        match self {
            RatioLaw::Map(map) => map.full_lock(at.speed, max_road_wheel_angle),
            _ => at.ratio * max_road_wheel_angle,
        }
    }

    /// Law 2: the speeds at which its clamps hold (so the steady yaw-rate gain is not `K_r`).
    /// None for the other laws.
    pub fn clamped_speeds(&self) -> Option<ClampedSpeeds> {
        let RatioLaw::YawRateGain { gain, wheelbase, understeer, min, max } = *self else {
            return None;
        };
        // i(V) = c  <=>  c K_r K_us V^2 - V + c K_r L = 0; i rises to its peak at the
        // characteristic speed sqrt(L / K_us) (none without understeer) and falls beyond it.
        let crossings = |c: f64| -> Option<(f64, f64)> {
            let a = c * gain * understeer;
            let b = c * gain * wheelbase;
            if a == 0.0 {
                return Some((b, f64::INFINITY));
            }
            let discriminant = 1.0 - 4.0 * a * b;
            if discriminant < 0.0 {
                return None;
            }
            // The smaller root without cancellation, the larger from their product b / a.
            let lower = 2.0 * b / (1.0 + discriminant.sqrt());
            Some((lower, b / (a * lower)))
        };
        let (min_below, min_above) = match crossings(min) {
            Some((low, high)) => (low, high.is_finite().then_some(high)),
            None => (f64::INFINITY, None),
        };
        let max_between = crossings(max).filter(|&(low, high)| high > low);
        Some(ClampedSpeeds { min_below, min_above, max_between })
    }

    /// Law 2's report of where its gain is not reached, as a sentence for the host's log;
    /// None when the law reaches `K_r` at every speed from 0 (never: at standstill it would
    /// need a zero ratio), and for the other laws.
    pub fn report(&self) -> Option<String> {
        let RatioLaw::YawRateGain { gain, min, max, .. } = *self else {
            return None;
        };
        let clamps = self.clamped_speeds()?;
        let kmh = |v: f64| v * 3.6;
        if !clamps.min_below.is_finite() {
            return Some(format!(
                "sbw.yawRateGain = {gain} 1/s is reached at no speed: the ratio it asks for stays below sbw.ratioMin = {min} everywhere, so the law holds sbw.ratioMin (the rack's travel gives no quicker ratio)"
            ));
        }
        let mut text = format!(
            "sbw.yawRateGain = {gain} 1/s is not reached below {:.3} m/s ({:.1} km/h): the ratio it asks for falls under sbw.ratioMin = {min} there (the rack's travel gives no quicker ratio), so the steady yaw-rate gain is lower",
            clamps.min_below,
            kmh(clamps.min_below)
        );
        if let Some(above) = clamps.min_above {
            text += &format!("; nor above {above:.3} m/s ({:.1} km/h), where the understeering car would need a ratio under sbw.ratioMin again", kmh(above));
        }
        match clamps.max_between {
            Some((low, high)) if high.is_finite() => {
                text += &format!(
                    "; between {low:.3} and {high:.3} m/s ({:.1} to {:.1} km/h) sbw.ratioMax = {max} holds and the gain is higher",
                    kmh(low),
                    kmh(high)
                );
            }
            Some((low, _)) => text += &format!("; above {low:.3} m/s ({:.1} km/h) sbw.ratioMax = {max} holds and the gain is higher", kmh(low)),
            None => {}
        }
        Some(text)
    }
}

/// Where law 2's clamps hold (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClampedSpeeds {
    /// `sbw.ratioMin` holds below this speed (infinite: at every speed).
    pub min_below: f64,
    /// ... and again above this one (an understeering car's ratio falls past its
    /// characteristic speed).
    pub min_above: Option<f64>,
    /// `sbw.ratioMax` holds between these speeds (the second infinite without understeer).
    pub max_between: Option<(f64, f64)>,
}

/// A checked ratio map: speeds and steering-wheel angles increasing, at least two of each,
/// the angles from 0, every cell finite, 0 at angle 0 and rising strictly with the angle.
#[derive(Debug, Clone, PartialEq)]
pub struct RatioMap {
    /// Vehicle speeds, m/s, from 0 up.
    speeds: Vec<f64>,
    /// Steering-wheel angles, rad, from 0 up.
    angles: Vec<f64>,
    /// Mean road-wheel angles, rad, row by row: `cells[i * speeds.len() + j]` at
    /// `angles[i]`, `speeds[j]`.
    cells: Vec<f64>,
}

/// The ratio map's layout: steering-wheel angles down the first column, road-wheel angles
/// in the cells.
const RATIO_LAYOUT: Layout = Layout {
    row: "steering-wheel angle",
    row_unit: "rad",
    cell: "road-wheel angle",
    complete_row: "a steering-wheel angle and a road-wheel angle",
};

impl RatioMap {
    /// The map a CSV text describes (see the module's documentation), or why it is none,
    /// naming the row and the column (the adapter adds the file's name).
    pub fn parse(text: &str) -> Result<RatioMap, MapError> {
        let grid = Grid::parse(text, &RATIO_LAYOUT)?;
        let map = RatioMap { speeds: grid.speeds, angles: grid.rows, cells: grid.cells };
        map.check_cells(&grid.text_rows)?;
        Ok(map)
    }

    /// The map as a CSV text that [`Self::parse`] reads back into the same map, bit for bit
    /// (every number in its shortest form that reads back exactly).
    pub fn to_csv(&self) -> String {
        Grid::to_csv("theta/V", &self.speeds, &self.angles, &self.cells)
    }

    /// Checks the cells: 0 at angle 0 (the map is odd: anything else jumps there), rising
    /// strictly with the angle at every speed.
    fn check_cells(&self, rows: &[usize]) -> Result<(), MapError> {
        for (j, &speed) in self.speeds.iter().enumerate() {
            let column = Some(j + 2);
            let at_zero = self.cell(0, j);
            if at_zero != 0.0 {
                return refused(
                    Some(rows[0]),
                    column,
                    format!("the road-wheel angle at zero steering-wheel angle is {at_zero} rad at {speed} m/s: it must be 0 (the map is odd in the angle, anything else jumps at zero)"),
                );
            }
            for (i, &row) in rows.iter().enumerate().skip(1) {
                let (before, now) = (self.cell(i - 1, j), self.cell(i, j));
                // Every cell is finite (the grid checked it).
                if now <= before {
                    return refused(
                        Some(row),
                        column,
                        format!(
                            "the road-wheel angle goes from {before} rad to {now} rad as the steering-wheel angle rises from {} rad to {} rad at {speed} m/s: it must rise strictly with the angle (the map is not monotone in angle)",
                            self.angles[i - 1],
                            self.angles[i]
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// The vehicle speeds, m/s.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// The steering-wheel angles, rad.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// The mean road-wheel angle at `angles[i]` and `speeds[j]`, rad.
    #[inline]
    pub fn cell(&self, i: usize, j: usize) -> f64 {
        self.cells[i * self.speeds.len() + j]
    }

    /// Where the speed `V` (its magnitude) falls between the map's speeds.
    #[inline]
    fn at_speed<T: Real>(&self, speed: T) -> SpeedCell<T> {
        let (index, weight) = segment(&self.speeds, speed.abs());
        SpeedCell { index, weight }
    }

    /// Row `i` of the map at the speed `at`, linear between its two speeds.
    #[inline]
    fn row_at<T: Real>(&self, i: usize, at: &SpeedCell<T>) -> T {
        (T::from(1.0) - at.weight) * self.cell(i, at.index) + at.weight * self.cell(i, at.index + 1)
    }

    /// The road-wheel angle at steering-wheel angle `theta` (at or above 0) and speed `V`:
    /// bilinear, held beyond the ends.
    #[inline]
    pub fn road_wheel_angle<T: Real>(&self, steering_wheel_angle: T, speed: T) -> T {
        let at = self.at_speed(speed);
        let (i, u) = segment(&self.angles, steering_wheel_angle);
        (T::from(1.0) - u) * self.row_at(i, &at) + u * self.row_at(i + 1, &at)
    }

    /// `d delta / d theta` at `theta` (at or above 0) and `V`: the slope of the angle's segment,
    /// zero beyond the last angle (held), the first segment's at 0.
    #[inline]
    pub fn slope<T: Real>(&self, steering_wheel_angle: T, speed: T) -> T {
        let last = self.angles.len() - 1;
        if T::from(self.angles[last]).no_more_than(steering_wheel_angle) {
            return T::from(0.0);
        }
        let at = self.at_speed(speed);
        let (i, _) = segment(&self.angles, steering_wheel_angle);
        (self.row_at(i + 1, &at) - self.row_at(i, &at)) * (1.0 / (self.angles[i + 1] - self.angles[i]))
    }

    /// The steering-wheel angle where the map reaches `road_wheel_angle` at `V`: the inverse
    /// along the angle of its (strictly rising, piecewise linear) row; its last angle when the
    /// map stays below it.
    #[inline]
    pub fn full_lock<T: Real>(&self, speed: T, road_wheel_angle: f64) -> T {
        let at = self.at_speed(speed);
        let mut before = self.row_at(0, &at);
        for i in 0..self.angles.len() - 1 {
            let next = self.row_at(i + 1, &at);
            if road_wheel_angle <= next.re() {
                return (T::from(road_wheel_angle) - before) / (next - before) * (self.angles[i + 1] - self.angles[i]) + self.angles[i];
            }
            before = next;
        }
        T::from(self.angles[self.angles.len() - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scalar::{dual, Dual64};

    fn law(parameters: RatioLawParameters) -> RatioLaw {
        RatioLaw::new(&parameters, None).unwrap()
    }

    fn with_law(n: f64) -> RatioLawParameters {
        RatioLawParameters { law: n, ..RatioLawParameters::DEFAULT }
    }

    #[test]
    fn law_0_is_one_ratio_at_every_angle_and_speed() {
        let l = law(with_law(0.0));
        for theta in [-7.0, -0.3, 0.0, 1e-9, 2.5] {
            for v in [0.0, 10.0, -30.0, 80.0] {
                assert_eq!(l.road_wheel_angle(theta, v), theta / 15.0);
                assert_eq!(l.ratio_at(theta, v), if theta == 0.0 { 15.0 } else { theta / (theta / 15.0) });
            }
        }
        assert!((l.full_lock_steering_wheel_angle(12.0, 0.6) - 9.0).abs() < 1e-15);
    }

    #[test]
    fn law_1_holds_its_ends_and_blends_by_the_smoothstep_between() {
        let l = law(with_law(1.0));
        for v in [0.0, 2.0, 5.0, -4.0] {
            assert_eq!(l.ratio_at(0.7, v), 0.7 / (0.7 / 9.5), "the low ratio at {v} m/s");
        }
        for v in [25.0, 40.0, -60.0] {
            assert!((l.ratio_at(0.7, v) - 15.0).abs() < 1e-14, "the high ratio at {v} m/s");
        }
        // Halfway in speed the smoothstep is halfway; at a quarter, h = 1/16 (3 - 1/2) = 5/32.
        assert!((l.ratio_at(0.0, 15.0) - 12.25).abs() < 1e-14);
        assert!((l.ratio_at(0.0, 10.0) - (9.5 + 5.5 * 5.0 / 32.0)).abs() < 1e-14);
        // C1: the slope of the ratio in speed (its dual derivative) is zero at both ends, from
        // either side, and the derivative matches a central difference inside.
        let ratio = |v: Dual64| Dual64::from(1.0) / l.slope(Dual64::from(0.3), v);
        for v in [5.0, 25.0] {
            for side in [-1.0, 1.0] {
                assert!(ratio(dual(v, side)).eps.abs() < 1e-12, "at {v} m/s from {side}");
            }
        }
        let h = 1e-6;
        let difference = (l.ratio_at(0.0, 12.0 + h) - l.ratio_at(0.0, 12.0 - h)) / (2.0 * h);
        assert!((ratio(dual(12.0, 1.0)).eps - difference).abs() < 1e-7);
        // The derivative of u^2 (3 - 2u) is 6 u (1 - u) / (V_hi - V_lo) (i_hi - i_lo).
        assert!((ratio(dual(15.0, 1.0)).eps - 6.0 * 0.25 / 20.0 * 5.5).abs() < 1e-14);
    }

    /// The steady state of a linear single track: yaw rate per mean road-wheel angle.
    fn single_track_gain(v: f64, wheelbase: f64, understeer: f64) -> f64 {
        v / (wheelbase + understeer * v * v)
    }

    #[test]
    fn law_2_gives_the_single_track_its_yaw_rate_gain_where_its_clamps_let_it() {
        let p = with_law(2.0);
        let l = law(p);
        for kmh in [40.0, 80.0, 100.0, 120.0, 200.0] {
            let v = kmh / 3.6;
            let delta = l.road_wheel_angle(1.0, v);
            let gain = single_track_gain(v, p.wheelbase, p.understeer_gradient) * delta;
            assert!((gain - p.yaw_rate_gain).abs() < 1e-14, "{kmh} km/h: yaw rate per steering-wheel radian {gain}");
        }
        let clamps = l.clamped_speeds().unwrap();
        // 0.33 * 9.5 * (3.671e-3 V^2 + 2.72) = V at the crossing: solved by hand, 9.584 m/s.
        assert!((clamps.min_below - 9.584).abs() < 1e-3, "{clamps:?}");
        assert!(clamps.max_between.is_none(), "the law peaks at 15.2 < 20");
        let above = clamps.min_above.unwrap();
        for v in [0.0, 3.0, 0.999 * clamps.min_below, 1.001 * above] {
            assert_eq!(l.ratio_at(0.4, v), 0.4 / (0.4 / 9.5), "clamped to sbw.ratioMin at {v} m/s");
        }
        let inside = 1.001 * clamps.min_below;
        assert!(l.ratio_at(0.0, inside) > 9.5);
        let report = l.report().unwrap();
        assert!(report.contains("below 9.584 m/s (34.5 km/h)") && report.contains("sbw.ratioMin = 9.5"), "{report}");
        // A narrow band: sbw.ratioMax holds between its crossings, the report says so.
        let narrow = law(RatioLawParameters { ratio_max: 14.0, ..p });
        let (low, high) = narrow.clamped_speeds().unwrap().max_between.unwrap();
        assert!((narrow.ratio_at(0.0, 0.5 * (low + high)) - 14.0).abs() < 1e-15);
        assert!((narrow.ratio_at(0.0, low * 0.999) - 14.0) < 0.0 && (narrow.ratio_at(0.0, high * 1.001) - 14.0) < 0.0);
        assert!(narrow.report().unwrap().contains("sbw.ratioMax = 14 holds"));
        // A gain no speed reaches.
        let never = law(RatioLawParameters { yaw_rate_gain: 3.0, ..p });
        assert!(never.report().unwrap().contains("reached at no speed"));
        assert_eq!(never.ratio_at(0.0, 27.0), 9.5);
        // Neutral steer: the ratio grows linearly with speed, V / (K_r L), min binds below K_r L i_min.
        let neutral = law(RatioLawParameters { understeer_gradient: 0.0, ..p });
        let c = neutral.clamped_speeds().unwrap();
        assert!((c.min_below - 0.33 * 2.72 * 9.5).abs() < 1e-12 && c.min_above.is_none());
        assert!((c.max_between.unwrap().0 - 0.33 * 2.72 * 20.0).abs() < 1e-12);
        assert!(law(with_law(1.0)).report().is_none());
    }

    #[test]
    fn the_full_lock_angle_is_where_the_command_reaches_full_travel() {
        for n in [0.0, 1.0, 2.0] {
            let l = law(with_law(n));
            for v in [0.0, 7.0, 15.0, 30.0] {
                let theta = l.full_lock_steering_wheel_angle(v, 0.586);
                assert!((l.road_wheel_angle(theta, v) - 0.586).abs() < 1e-15, "law {n} at {v} m/s");
            }
        }
        // Law 1 at parking: within one turn each way to full lock (36.4 deg with the default
        // linkage).
        let parking = law(with_law(1.0)).full_lock_steering_wheel_angle(0.0, 36.4f64.to_radians());
        assert!(parking.to_degrees() < 360.0 && parking.to_degrees() > 330.0, "{}", parking.to_degrees());
    }

    #[test]
    fn refusals_name_the_variable() {
        let p = RatioLawParameters::DEFAULT;
        let cases: [(RatioLawParameters, &str, &str); 12] = [
            (RatioLawParameters { ratio: 0.0, ..p }, "sbw.ratio", "greater than zero"),
            (RatioLawParameters { ratio: -2.0, ..p }, "sbw.ratio", "greater than zero"),
            (RatioLawParameters { law: 1.0, ratio_low: 0.0, ..p }, "sbw.ratioLow", "greater than zero"),
            (RatioLawParameters { law: 1.0, ratio_high: f64::NAN, ..p }, "sbw.ratioHigh", "finite"),
            (RatioLawParameters { law: 1.0, speed_low: 25.0, ..p }, "sbw.speedHigh", "above sbw.speedLow = 25"),
            (RatioLawParameters { law: 1.0, speed_low: -1.0, ..p }, "sbw.speedLow", "negative"),
            (RatioLawParameters { law: 1.0, speed_high: f64::INFINITY, ..p }, "sbw.speedHigh", "finite"),
            (RatioLawParameters { law: 2.0, ratio_min: 21.0, ..p }, "sbw.ratioMin", "sbw.ratioMax = 20"),
            (RatioLawParameters { law: 2.0, ratio_min: 0.0, ..p }, "sbw.ratioMin", "greater than zero"),
            (RatioLawParameters { law: 2.0, yaw_rate_gain: 0.0, ..p }, "sbw.yawRateGain", "greater than zero"),
            (RatioLawParameters { law: 2.0, understeer_gradient: -1e-3, ..p }, "sbw.understeerGradient", "oversteering"),
            (RatioLawParameters { law: 4.0, ..p }, "sbw.ratioLaw", "0 (constant)"),
        ];
        for (parameters, variable, needle) in cases {
            let e = RatioLaw::new(&parameters, None).unwrap_err();
            assert_eq!(e.variable, variable, "{e}");
            assert!(e.message.starts_with(variable) && e.message.contains(needle), "{e}");
        }
        // Law 3 without a map: the table is at fault (it may yet be set), the law is named.
        let e = RatioLaw::new(&RatioLawParameters { law: 3.0, ..p }, None).unwrap_err();
        assert_eq!(e.variable, "sbw.ratioTable", "{e}");
        assert!(e.message.starts_with("sbw.ratioLaw = 3 is refused") && e.message.contains("sbw.ratioTable, which names no table"), "{e}");
        // A law ignores what the others use.
        assert!(RatioLaw::new(&RatioLawParameters { ratio_low: -1.0, ratio_min: -1.0, ..p }, None).is_ok());
    }

    const MAP: &str = "\
# road-wheel angle (rad) over steering-wheel angle (rad) and speed (m/s)
theta/V, 0, 20, 40
0, 0, 0, 0
1, 0.105, 0.0667, 0.0667
6, 0.63, 0.40, 0.40
";

    fn map_law(text: &str) -> RatioLaw {
        let map = Arc::new(RatioMap::parse(text).unwrap());
        RatioLaw::new(&with_law(3.0), Some(map)).unwrap()
    }

    #[test]
    fn a_map_is_bilinear_odd_in_the_angle_and_held_at_its_ends() {
        let l = map_law(MAP);
        // theta = 3.5 rad, halfway from 1 to 6; V = 5 m/s, a quarter of the way from 0 to 20:
        // at 0 m/s 0.105 + 0.5 (0.63 - 0.105) = 0.3675, at 20 m/s 0.0667 + 0.5 (0.4 - 0.0667)
        // = 0.23335; 0.3675 + 0.25 (0.23335 - 0.3675) = 0.3339625.
        assert!((l.road_wheel_angle(3.5, 5.0) - 0.3339625).abs() < 1e-15);
        assert_eq!(l.road_wheel_angle(-3.5, 5.0), -l.road_wheel_angle(3.5, 5.0), "odd in the angle");
        assert_eq!(l.road_wheel_angle(3.5, -5.0), l.road_wheel_angle(3.5, 5.0), "the speed's magnitude");
        assert_eq!(l.road_wheel_angle(9.0, 0.0), 0.63, "held beyond the last angle");
        assert_eq!(l.road_wheel_angle(3.5, 90.0), l.road_wheel_angle(3.5, 40.0), "held beyond the last speed");
        // On centre, the ratio's limit is the first segment's: 1 / 0.105 at standstill.
        assert!((l.ratio_at(0.0, 0.0) - 1.0 / 0.105).abs() < 1e-12);
        assert!((l.ratio_at(0.5, 0.0) - 1.0 / 0.105).abs() < 1e-12);
        // The slope along the angle, exact in dual numbers, and zero where held.
        assert!((l.slope(3.0, 0.0) - (0.63 - 0.105) / 5.0).abs() < 1e-15);
        let d = l.road_wheel_angle(dual(3.0, 1.0), Dual64::from(10.0));
        assert!((d.eps - l.slope(3.0, 10.0)).abs() < 1e-15);
        assert_eq!(l.road_wheel_angle(dual(-0.0, -1.0), Dual64::from(0.0)).eps, -0.105, "odd: leaving zero toward the left or right, the same slope");
        assert_eq!(l.slope(7.0, 0.0), 0.0);
        // Full lock inside the map: the angle where the row reaches it, and the command there.
        for v in [0.0, 10.0, 30.0] {
            let theta = l.full_lock_steering_wheel_angle(v, 0.3);
            assert!((l.road_wheel_angle(theta, v) - 0.3).abs() < 1e-15, "{v} m/s");
        }
        assert_eq!(l.full_lock_steering_wheel_angle(40.0, 0.5), 6.0, "never reached: the map's last angle");
    }

    /// Law 1 as a map at `speeds`: between its speeds the map is linear in speed where the
    /// law's smoothstep is not, so only at the map's speeds do they agree.
    fn law_1_as_map(speeds: &[f64], angles: &[f64]) -> String {
        let l = law(with_law(1.0));
        let mut text = format!("theta/V,{}\n", speeds.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(","));
        for &a in angles {
            text += &format!("{a:?},{}\n", speeds.iter().map(|&v| format!("{:?}", l.road_wheel_angle(a, v))).collect::<Vec<_>>().join(","));
        }
        text
    }

    #[test]
    fn a_map_equal_to_law_1_reproduces_it_at_its_speeds() {
        let speeds = [0.0, 5.0, 8.0, 12.5, 15.0, 20.0, 25.0, 35.0];
        let angles = [0.0, 0.4, 1.5, 3.0, 6.0, 9.0];
        let (l, m) = (law(with_law(1.0)), map_law(&law_1_as_map(&speeds, &angles)));
        for &v in speeds.iter().chain(&[-12.5, 50.0]) {
            for k in -899..=899 {
                let theta = k as f64 * 0.01 + 0.0013;
                let (a, b) = (l.road_wheel_angle(theta, v), m.road_wheel_angle(theta, v));
                assert!((a - b).abs() < 1e-12, "{theta} rad at {v} m/s: law {a}, map {b}");
            }
            assert!((l.ratio_at(0.0, v) - m.ratio_at(0.0, v)).abs() < 1e-12);
        }
    }

    /// A map's text, the row and column its refusal names, and a phrase of its message.
    type MapCase = (&'static str, (Option<usize>, Option<usize>), &'static str);

    #[test]
    fn map_refusals_name_row_column_and_cause() {
        let cases: [MapCase; 6] = [
            ("v,0,10\n0,0,0\n1,0.1,0.1\n2,0.2,0.1\n", (Some(4), Some(3)), "not monotone in angle"),
            ("v,0,10\n0,0,0\n1,0.1,0.1\n2,0.05,0.2\n", (Some(4), Some(2)), "from 0.1 rad to 0.05 rad"),
            ("v,0,10\n0,0,0.01\n1,0.1,0.1\n", (Some(2), Some(3)), "at zero steering-wheel angle is 0.01 rad"),
            ("v,0,10\n0.5,0,0\n1,0.1,0.1\n", (Some(2), Some(1)), "the first steering-wheel angle is 0.5 rad"),
            ("v,0,10\n0,0,0\n1,0.1,x\n", (Some(3), Some(3)), "the road-wheel angle \"x\" is not a number"),
            ("v,10,5\n0,0,0\n1,0.1,0.1\n", (Some(1), Some(3)), "vehicle speed 5 m/s does not increase"),
        ];
        for (text, (row, column), needle) in cases {
            let e = RatioMap::parse(text).unwrap_err();
            assert_eq!((e.row, e.column), (row, column), "{text:?}: {e}");
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
        let ragged = RatioMap::parse("v,0,10\n0,0,0\n1,1\n").unwrap_err();
        assert!(ragged.to_string().ends_with("every row has a steering-wheel angle and a road-wheel angle at each speed"), "{ragged}");
    }
}
