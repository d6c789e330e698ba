//! The charts of the documentation page, their values from the physics core itself: each
//! parameter set is built by `SteeringSystem::build`, as the FMU builds it, and each curve
//! is what that system's own parts compute (the Cardan joints' ratio, the wheel angles the
//! outputs report, the assist law's demand). Nothing of the physics is written again here.

use std::sync::Arc;

use steering_fmu::model::assist::AssistInputs;
use steering_fmu::model::boost_map::BoostMap;
use steering_fmu::model::{ParameterId, Parameters, SteeringSystem};
use steering_fmu::vehicle;

use super::plot::{Axis, Corner, Figure, Plot, Reference, Series};
use super::presets::Preset;
use super::svg::Stroke;

/// Colours that stay apart for readers with the common colour-vision deficiencies (Okabe
/// and Ito), in the order the curves use them.
const COLOURS: [&str; 4] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7"];
const REFERENCE: Stroke = Stroke::dashed("#666", 1.2, "6 4");

/// The vehicle speeds of the assist curves, km/h.
pub const ASSIST_SPEEDS_KMH: [f64; 4] = [0.0, 20.0, 60.0, 100.0];

fn build(parameters: &Parameters, what: &str) -> SteeringSystem {
    SteeringSystem::build(parameters).unwrap_or_else(|e| panic!("while drawing the documentation's figures: {what}: {}", e.message))
}

/// The boost map `file` (relative to the .fmu's resources folder, as a preset names it),
/// read from the crate's resources/ as the packaging copies it.
fn boost_map(file: &str) -> BoostMap {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources").join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("while drawing the documentation's figures: {}: {e}", path.display()));
    BoostMap::parse(&text).unwrap_or_else(|e| panic!("while drawing the documentation's figures: {}: {}", path.display(), e.message))
}

/// The parameters a preset sets, over the defaults.
pub fn preset_parameters(preset: &Preset) -> Parameters {
    let mut p = Parameters::DEFAULT;
    for (name, value) in preset.values() {
        let id = ParameterId::ALL
            .iter()
            .find(|id| id.name() == name)
            .unwrap_or_else(|| panic!("while drawing the documentation's figures: preset {} sets {name}, which is no parameter of the core", preset.name));
        *p.field_mut(*id) = value;
    }
    p
}

/// `values` from `range.0` to `range.1` in `count` equal steps.
fn grid(range: (f64, f64), count: usize) -> impl Iterator<Item = f64> {
    (0..=count).map(move |k| range.0 + (range.1 - range.0) * k as f64 / count as f64)
}

fn low_high(series: &[Series]) -> (f64, f64) {
    series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y), hi.max(y)))
}

/// The shaft ratio `i_u` over one turn of the steering wheel for the defaults, and with the
/// yokes 90 deg out of phase for contrast.
pub fn shaft_ratio() -> String {
    let defaults = Parameters::DEFAULT;
    let out_of_phase = Parameters { phase_angle: 90f64.to_radians(), ..defaults };
    let series: Vec<Series> = [(defaults, "alpha = 0 deg (default)"), (out_of_phase, "alpha = 90 deg")]
        .iter()
        .zip(COLOURS)
        .map(|((p, name), colour)| {
            let joints = *build(p, name).cardan();
            let points: Vec<(f64, f64)> = grid((-180.0, 180.0), 720).map(|deg: f64| (deg, joints.kinematics(deg.to_radians()).ratio)).collect();
            let (lo, hi) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
            Series { name: format!("{name}: {lo:.3} to {hi:.3}"), points, stroke: Stroke::solid(colour, 2.0) }
        })
        .collect();
    let (lo, hi) = low_high(&series);
    let deg = |x: f64| x.to_degrees().round();
    Figure {
        title: "Shaft ratio of the Cardan joints over one turn of the steering wheel".into(),
        subtitle: format!(
            "beta1 = {} deg, beta2 = {} deg, theta0 = {} deg, psi = {} deg (the defaults); period 180 deg",
            deg(defaults.bend_angle_1),
            deg(defaults.bend_angle_2),
            deg(defaults.initial_angle),
            deg(defaults.plane_angle)
        ),
        panels: vec![Plot {
            title: String::new(),
            x: Axis::stepped("steering-wheel angle theta_sw (deg), positive = steer left", -180.0, 180.0, 45.0),
            y: Axis::fitted("shaft ratio i_u = d theta_o / d theta_sw (1)", lo.min(1.0), hi.max(1.0) + 0.25 * (hi - lo), 6.0),
            series,
            references: vec![Reference { vertical: false, at: 1.0, label: "i_u = 1 (homokinetic)".into(), stroke: REFERENCE }],
            legend: Corner::TopRight,
            size: (760.0, 340.0),
        }],
        columns: 1,
    }
    .to_svg()
}

/// The outer wheel's angle of Ackermann's ideal (all four wheels about one centre on the rear
/// axle's line) for the inner wheel's angle `inner` (rad, either sign): `cot(delta_o) =
/// cot(delta_i) + n / L`, kingpin distance `n` over wheelbase `L`.
fn ackermann_outer(inner: f64, track_over_wheelbase: f64) -> f64 {
    let t = inner.abs().tan();
    (t / (1.0 + track_over_wheelbase * t)).atan() * inner.signum()
}

/// Left and right wheel angles over the rack travel for the defaults, with the outer wheel
/// of Ackermann's ideal for the car of SingleTrackCar.fmu (its wheelbase).
pub fn wheel_angles() -> String {
    let p = Parameters::DEFAULT;
    let system = build(&p, "the defaults");
    let car = vehicle::Parameters::DEFAULT;
    let wheelbase = car.front_axle_distance + car.rear_axle_distance;
    let travel = p.travel_limit;
    let steps = (2000.0 * travel).round() as usize;
    let rack: Vec<f64> = grid((-travel, travel), steps).collect();
    let angles: Vec<(f64, f64)> = rack.iter().map(|s| system.wheel_angles(*s)).collect();
    let mm = |s: f64| s * 1e3;
    let series_of = |name: &str, stroke: Stroke, angle: &dyn Fn(&(f64, f64), f64) -> f64| Series {
        name: name.into(),
        points: rack.iter().zip(&angles).map(|(s, a)| (mm(*s), angle(a, *s).to_degrees())).collect(),
        stroke,
    };
    let angles_panel = vec![
        series_of("delta_L, left wheel", Stroke::solid(COLOURS[0], 2.0), &|a, _| a.0),
        series_of("delta_R, right wheel", Stroke::solid(COLOURS[1], 2.0), &|a, _| a.1),
    ];
    // The inner wheel is the left one in a left turn (s > 0), the right one in a right turn;
    // Ackermann's outer wheel for it, and the difference inner minus outer either way.
    let ratio = p.kingpin_distance / wheelbase;
    let difference_panel = vec![
        series_of("the linkage", Stroke::solid(COLOURS[2], 2.0), &|a, _| a.0 - a.1),
        series_of(&format!("Ackermann's ideal for the inner wheel (L = {wheelbase:.2} m)"), REFERENCE, &|a, s| {
            if s >= 0.0 { a.0 - ackermann_outer(a.0, ratio) } else { ackermann_outer(a.1, ratio) - a.1 }
        }),
    ];
    let reach = mm(travel);
    let x = Axis::fitted("rack position s (mm), positive = steer left", -reach, reach, 6.0);
    let (lo, hi) = low_high(&angles_panel);
    let (_, most) = low_high(&difference_panel);
    Figure {
        title: "Wheel angles of the tie-rod linkage over the rack travel".into(),
        subtitle: format!(
            "n = {} m, p = {} m, d = {} m, q = {} m, j = {} m (the defaults); gamma0 = {:.2} deg",
            p.kingpin_distance,
            p.rack_length,
            p.rack_offset,
            p.arm_length,
            p.tie_rod_length,
            system.linkage().base_angle().to_degrees()
        ),
        panels: vec![
            Plot {
                title: String::new(),
                x: x.clone(),
                y: Axis::fitted("wheel angle (deg), positive = steer left", lo, hi, 8.0),
                series: angles_panel,
                references: vec![],
                legend: Corner::TopLeft,
                size: (760.0, 330.0),
            },
            Plot {
                title: "Toe-out in the turn: inner minus outer wheel angle, delta_L - delta_R".into(),
                x,
                y: Axis::fitted("delta_L - delta_R (deg)", 0.0, most * 1.3, 5.0),
                series: difference_panel,
                references: vec![],
                legend: Corner::TopRight,
                size: (760.0, 330.0),
            },
        ],
        columns: 1,
    }
    .to_svg()
}

/// Where an assist type acts, for a title.
fn location(assist_type: f64) -> &'static str {
    match assist_type as i64 {
        1 => "on the column",
        2 => "on the pinion",
        _ => "on the rack",
    }
}

/// The assist torque each preset's law asks for over the torque its controller reads, at
/// the speeds of [`ASSIST_SPEEDS_KMH`], a panel per preset with assist: its boost map where
/// it names one (every shipped EPS preset does), else the formula.
pub fn assist(presets: &[Preset]) -> String {
    let mut panels = Vec::new();
    for preset in presets {
        let p = preset_parameters(preset);
        let system = match preset.map {
            Some(file) => SteeringSystem::build_with_map(&p, Some(Arc::new(boost_map(file)))).unwrap_or_else(|e| panic!("while drawing the documentation's figures: {}: {}", preset.name, e.message)),
            None => build(&p, preset.name),
        };
        let Some(law) = system.assist() else { continue };
        // The torque sensor reads the twist; the bar meets its stop at maxTwist.
        let reach = p.torsion_bar_stiffness * p.torsion_bar_max_twist;
        let x = Axis::fitted("torque the controller reads, T_tb (N.m)", 0.0, reach * 1.05, 5.0);
        let series: Vec<Series> = ASSIST_SPEEDS_KMH
            .iter()
            .zip(COLOURS)
            .map(|(kmh, colour)| {
                let points = grid((x.min, x.max), 250)
                    .map(|t| (t, law.demand(&AssistInputs { torsion_bar_torque: t, vehicle_speed: kmh / 3.6, ..Default::default() })))
                    .collect();
                Series { name: format!("V = {kmh} km/h"), points, stroke: Stroke::solid(colour, 2.0) }
            })
            .collect();
        let (_, hi) = low_high(&series);
        panels.push(Plot {
            title: format!("{}: {}, T_max = {} N.m", preset.name, location(p.assist_type), p.assist_max_torque),
            x,
            y: Axis::fitted("assist torque T_a* (N.m)", 0.0, hi, 6.0),
            series,
            references: vec![Reference { vertical: true, at: reach, label: "torsion-bar stop".into(), stroke: REFERENCE }],
            legend: Corner::TopLeft,
            size: (380.0, 330.0),
        });
    }
    Figure {
        title: "Assist torque of each preset over the torque its controller reads".into(),
        subtitle: "The demand T_a* of each preset's boost map (resources/boost/) at four vehicle speeds V, with theta_c = omega_c = 0 (no active damping or return) and T_ext = 0".into(),
        columns: panels.len().max(1),
        panels,
    }
    .to_svg()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ackermann_turns_the_outer_wheel_less() {
        let outer = ackermann_outer(30f64.to_radians(), 0.5);
        assert!(outer > 0.0 && outer < 30f64.to_radians());
        assert_eq!(ackermann_outer(-0.3, 0.5), -ackermann_outer(0.3, 0.5));
        // cot(outer) - cot(inner) = n / L
        assert!((1.0 / outer.tan() - 1.0 / 30f64.to_radians().tan() - 0.5).abs() < 1e-12);
    }
}
