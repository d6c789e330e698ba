//! The figures of the documentation page inside the built SteeringSystem.fmu: the page has
//! each of them in its place, each is a well-formed SVG document, and what they plot is the
//! model's, checked against an independent truth computed here from DESIGN.md's closed forms
//! (never from the drawing code, nor from the core's kinematics):
//! - the shaft ratio against `i_u = c1 c2 / ((1 - s1^2 cos^2 theta)(1 - s2^2 sin^2 x))`;
//! - the wheel angles by closing each tie rod at its length `j` with the arms turned by the
//!   plotted angles, and Ackermann's reference by `cot(delta_o) = cot(delta_i) + n / L`;
//! - each preset's assist curves against its boost map, read here from the archive's
//!   resources/ and interpolated bilinearly by hand, limited to `T_max` (and against the law
//!   `G_0 / (1 + V / V_ref) max(0, T - T_0)` for a preset without a map).
//!
//! Each chart's curves sit in a group that gives its axes' data range and pixels
//! (`data-x-axis="min max left right"`, `data-y-axis="min max bottom top"`); a curve's
//! points are read back through them, to about 1e-4 of an axis.

use std::collections::BTreeMap;
use std::io::Read;

use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};

use steering_fmu::model::{ParameterId, Parameters};

mod common;

#[path = "../modelDescription/presets.rs"]
mod presets;

/// The figures the page must show, by the ids of their `<figure>` elements.
const FIGURES: [&str; 4] = ["chain", "shaft-ratio", "wheel-angles", "assist"];

/// One curve read back: its name and its points in data units.
#[derive(Debug)]
struct Curve {
    name: String,
    points: Vec<(f64, f64)>,
}

/// One chart: its heading and its curves.
#[derive(Debug)]
struct Chart {
    title: String,
    curves: Vec<Curve>,
}

/// An SVG document read with a strict XML parser: its root, its texts and its charts.
#[derive(Debug)]
struct Svg {
    root: BTreeMap<String, String>,
    texts: Vec<String>,
    charts: Vec<Chart>,
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|n| n.parse().unwrap_or_else(|_| panic!("not a number: {n}"))).collect()
}

/// Reads an SVG document: every element closed by its own name, every attribute well
/// formed, every entity one of XML's own; fails otherwise.
fn parse_svg(text: &str) -> Svg {
    let mut reader = Reader::from_str(text);
    let mut open: Vec<String> = Vec::new();
    let mut svg = Svg { root: BTreeMap::new(), texts: Vec::new(), charts: Vec::new() };
    // The chart being read: its depth, its mapping (x0, x1, left, right, y0, y1, bottom, top).
    let mut chart: Option<(usize, [f64; 8])> = None;
    // The text being read, its entities resolved.
    let mut text = String::new();
    loop {
        let event = reader.read_event().unwrap_or_else(|e| panic!("not well-formed XML at {}: {e}", reader.buffer_position()));
        if matches!(event, Event::Start(_) | Event::End(_) | Event::Empty(_)) && !text.trim().is_empty() {
            svg.texts.push(std::mem::take(&mut text).trim().to_string());
        }
        let (element, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                let name = e.name().as_ref().to_string();
                assert_eq!(open.pop().as_deref(), Some(name.as_str()), "</{name}> closes what it did not open");
                if chart.is_some_and(|(depth, _)| depth == open.len()) {
                    chart = None;
                }
                continue;
            }
            Event::Text(t) => {
                text.push_str(&t.xml_content(XmlVersion::default()));
                continue;
            }
            Event::GeneralRef(r) => {
                let name = r.clone().into_inner();
                let entities = [("amp", '&'), ("lt", '<'), ("gt", '>'), ("quot", '"'), ("apos", '\'')];
                let (_, c) = entities.iter().find(|(e, _)| *e == name.as_ref()).unwrap_or_else(|| panic!("&{name}; is no XML entity"));
                text.push(*c);
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = element.name().as_ref().to_string();
        let attributes: BTreeMap<String, String> = element
            .attributes()
            .map(|a| {
                let a = a.expect("a well-formed attribute");
                (a.key.as_ref().to_string(), a.normalized_value(XmlVersion::default()).unwrap().into_owned())
            })
            .collect();
        if open.is_empty() {
            assert_eq!(name, "svg", "the root element");
            svg.root = attributes.clone();
        }
        if let (Some(x), Some(y)) = (attributes.get("data-x-axis"), attributes.get("data-y-axis")) {
            let (x, y) = (numbers(x), numbers(y));
            chart = Some((open.len(), [x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]]));
            svg.charts.push(Chart { title: attributes["data-title"].clone(), curves: Vec::new() });
        }
        if let (Some((_, m)), Some(series)) = (chart, attributes.get("data-series")) {
            let points = attributes["points"]
                .split_whitespace()
                .map(|pair| {
                    let (px, py) = pair.split_once(',').expect("x,y");
                    let (px, py): (f64, f64) = (px.parse().unwrap(), py.parse().unwrap());
                    (m[0] + (px - m[2]) / (m[3] - m[2]) * (m[1] - m[0]), m[4] + (py - m[6]) / (m[7] - m[6]) * (m[5] - m[4]))
                })
                .collect();
            svg.charts.last_mut().unwrap().curves.push(Curve { name: series.clone(), points });
        }
        if !empty {
            open.push(name);
        }
    }
    assert!(open.is_empty(), "elements left open: {open:?}");
    svg
}

/// The page in the built archive, and its figures by id, each parsed.
fn figures() -> (String, BTreeMap<String, Svg>) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(common::fmu_path()).unwrap()).unwrap();
    let mut page = String::new();
    zip.by_name("documentation/index.html").unwrap().read_to_string(&mut page).unwrap();
    let mut found = BTreeMap::new();
    for part in page.split("<figure id=\"figure-").skip(1) {
        let (id, rest) = part.split_once('"').unwrap();
        let figure = &rest[..rest.find("</figure>").expect("a closed figure")];
        let start = figure.find("<svg").unwrap_or_else(|| panic!("figure {id} has no SVG"));
        let end = figure.rfind("</svg>").expect("a closed svg") + "</svg>".len();
        assert_eq!(figure.matches("<svg").count(), 1, "figure {id}: one SVG");
        assert!(figure[end..].contains("<figcaption>"), "figure {id} has a caption");
        found.insert(id.to_string(), parse_svg(&figure[start..end]));
    }
    (page, found)
}

fn curve<'a>(chart: &'a Chart, starts: &str) -> &'a Curve {
    chart.curves.iter().find(|c| c.name.starts_with(starts)).unwrap_or_else(|| panic!("no curve {starts} in {:?}", chart.title))
}

#[test]
fn the_page_shows_every_figure_as_well_formed_svg_with_a_title_and_words() {
    let (page, figures) = figures();
    assert_eq!(figures.keys().map(String::as_str).collect::<Vec<_>>(), { let mut f = FIGURES.to_vec(); f.sort(); f });
    // Each in its section: the chain's, the joints', the linkage's, the assist's.
    let at = |needle: &str| page.find(needle).unwrap_or_else(|| panic!("{needle}"));
    assert!(at("<h2>The chain</h2>") < at("figure-chain") && at("figure-chain") < at("<h3>Universal gearing"));
    assert!(at("<h3>Universal gearing") < at("figure-shaft-ratio") && at("figure-shaft-ratio") < at("<h3>Rack and pinion"));
    assert!(at("<h3>Tie-rod linkage") < at("figure-wheel-angles") && at("figure-wheel-angles") < at("<h3>Dynamics"));
    assert!(at("<h3>Steering feel") < at("figure-assist") && at("figure-assist") < at("<h3>Refused calls"));
    for (id, svg) in &figures {
        assert_eq!(svg.root.get("xmlns").map(String::as_str), Some("http://www.w3.org/2000/svg"), "{id}");
        assert!(svg.root.contains_key("viewBox") && svg.root.contains_key("width"), "{id}");
        assert!(svg.texts.len() > 10, "{id}: labelled");
    }
    // The diagram names the chain's parts by the symbols of the equations.
    let words = figures["chain"].texts.join(" ");
    for symbol in ["theta_sw", "k_tb", "T_tb", "theta_c", "beta1", "alpha", "beta2", "theta_o", "i_u", "k_g", "r_p", "s > 0", "q", "j", "delta_L", "delta_R", "gamma0", "N"] {
        assert!(words.contains(symbol), "the chain diagram names {symbol}: {words}");
    }
    // Axes with units, and a legend entry per curve.
    for id in ["shaft-ratio", "wheel-angles", "assist"] {
        let words = figures[id].texts.join(" ");
        assert!(words.contains("(deg)") || words.contains("(N.m)"), "{id}: units on the axes");
        for chart in &figures[id].charts {
            for c in &chart.curves {
                assert!(figures[id].texts.contains(&c.name), "{id}: a legend entry {}", c.name);
            }
        }
    }
}

/// `principal + k pi` closest to `reference`.
fn unwrap(reference: f64, principal: f64) -> f64 {
    principal + std::f64::consts::PI * ((reference - principal) / std::f64::consts::PI).round()
}

/// DESIGN.md 2.1's shaft ratio at steering-wheel angle `theta_sw` (rad).
fn shaft_ratio(theta_sw: f64, p: &Parameters) -> f64 {
    let (b1, b2) = (p.bend_angle_1, p.bend_angle_2);
    let theta = theta_sw + p.initial_angle;
    let x = unwrap(theta, (theta.tan() / b1.cos()).atan()) + p.phase_angle - p.plane_angle;
    b1.cos() * b2.cos() / ((1.0 - (b1.sin() * theta.cos()).powi(2)) * (1.0 - (b2.sin() * x.sin()).powi(2)))
}

#[test]
fn the_shaft_ratio_is_the_closed_form_over_a_turn() {
    let (_, figures) = figures();
    let chart = &figures["shaft-ratio"].charts[0];
    for (name, phase) in [("alpha = 0 deg", 0.0), ("alpha = 90 deg", 90.0)] {
        let p = Parameters { phase_angle: f64::to_radians(phase), ..Parameters::DEFAULT };
        let c = curve(chart, name);
        assert!(c.points.len() >= 361, "{name}: {} points", c.points.len());
        assert!((c.points[0].0 + 180.0).abs() < 0.01 && (c.points.last().unwrap().0 - 180.0).abs() < 0.01, "{name}: one turn");
        let mut largest: f64 = 0.0;
        for &(deg, ratio) in &c.points {
            largest = largest.max((ratio - shaft_ratio(deg.to_radians(), &p)).abs());
        }
        assert!(largest < 2e-4, "{name}: the plotted ratio is off the closed form by {largest}");
        // Its extremes are the closed form's over the turn.
        let exact: Vec<f64> = (0..36_000).map(|k| shaft_ratio((k as f64 / 100.0).to_radians(), &p)).collect();
        let plotted_high = c.points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let plotted_low = c.points.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!((plotted_high - exact.iter().cloned().fold(f64::MIN, f64::max)).abs() < 3e-4, "{name}: the maximum");
        assert!((plotted_low - exact.iter().cloned().fold(f64::MAX, f64::min)).abs() < 3e-4, "{name}: the minimum");
    }
}

/// DESIGN.md 2.3's trapezoid: the base angle by bisection of its closure at straight ahead,
/// and the tie rod's length with the arm of `side` (+1 left) turned by `delta` and the rack
/// at `s`.
struct Trapezoid {
    p: Parameters,
    gamma0: f64,
}

impl Trapezoid {
    fn new(p: Parameters) -> Self {
        let mut t = Trapezoid { p, gamma0: 0.0 };
        let (mut low, mut high) = (1e-6, std::f64::consts::FRAC_PI_2);
        let residual = |t: &mut Trapezoid, g: f64| {
            t.gamma0 = g;
            t.tie_rod(1.0, 0.0, 0.0) - t.p.tie_rod_length
        };
        assert!(residual(&mut t, low) * residual(&mut t, high) < 0.0, "the trapezoid closes");
        for _ in 0..100 {
            let middle = 0.5 * (low + high);
            if residual(&mut t, middle) * residual(&mut t, low) > 0.0 {
                low = middle;
            } else {
                high = middle;
            }
        }
        t.gamma0 = 0.5 * (low + high);
        t
    }

    fn tie_rod(&self, side: f64, delta: f64, s: f64) -> f64 {
        let (n, q) = (self.p.kingpin_distance, self.p.arm_length);
        let (ax, ay) = (-q * self.gamma0.sin(), -side * q * self.gamma0.cos());
        let (sin, cos) = delta.sin_cos();
        let tip = (cos * ax - sin * ay, side * n / 2.0 + sin * ax + cos * ay);
        let joint = (-self.p.rack_offset, side * self.p.rack_length / 2.0 - s);
        (tip.0 - joint.0).hypot(tip.1 - joint.1)
    }
}

#[test]
fn the_wheel_angles_close_the_tie_rods_over_the_travel() {
    let (_, figures) = figures();
    let svg = &figures["wheel-angles"];
    let p = Parameters::DEFAULT;
    let trapezoid = Trapezoid::new(p);
    let (angles, difference) = (&svg.charts[0], &svg.charts[1]);
    let (left, right) = (curve(angles, "delta_L"), curve(angles, "delta_R"));
    assert_eq!(left.points.len(), right.points.len());
    assert!(left.points.len() > 100);
    let travel_mm = p.travel_limit * 1e3;
    assert!((left.points[0].0 + travel_mm).abs() < 0.01 && (left.points.last().unwrap().0 - travel_mm).abs() < 0.01, "the whole travel");
    let car = steering_fmu::vehicle::Parameters::DEFAULT;
    let ratio = p.kingpin_distance / (car.front_axle_distance + car.rear_axle_distance);
    let ackermann = |inner: f64| (1.0 / (1.0 / inner.abs().tan() + ratio)).atan() * inner.signum();
    let (linkage, ideal) = (curve(difference, "the linkage"), curve(difference, "Ackermann"));
    let mut largest: f64 = 0.0;
    for (k, (&(s_mm, delta_l), &(_, delta_r))) in left.points.iter().zip(&right.points).enumerate() {
        let s = s_mm * 1e-3;
        for (side, delta) in [(1.0, delta_l), (-1.0, delta_r)] {
            largest = largest.max((trapezoid.tie_rod(side, delta.to_radians(), s) - p.tie_rod_length).abs());
        }
        if s_mm.abs() < 1e-6 {
            assert!(delta_l.abs() < 0.01 && delta_r.abs() < 0.01, "straight ahead at s = 0");
        }
        // The inner wheel turns more: the left one in a left turn.
        assert!((delta_l.abs() - delta_r.abs()) * s >= -1e-6, "at {s_mm} mm: {delta_l}, {delta_r}");
        assert!((linkage.points[k].1 - (delta_l - delta_r)).abs() < 0.01, "the difference at {s_mm} mm");
        let inner = if s >= 0.0 { delta_l } else { delta_r };
        let outer = ackermann(inner.to_radians()).to_degrees();
        let ideal_difference = if s >= 0.0 { inner - outer } else { outer - inner };
        assert!((ideal.points[k].1 - ideal_difference).abs() < 0.01, "Ackermann at {s_mm} mm: {} vs {ideal_difference}", ideal.points[k].1);
    }
    assert!(largest < 5e-5, "the plotted angles leave the tie rods off their length by {largest} m");
}

/// The values a preset sets, over the defaults.
fn preset_parameters(preset: &presets::Preset) -> Parameters {
    let mut p = Parameters::DEFAULT;
    for (name, value) in preset.values() {
        let id = ParameterId::ALL.iter().find(|id| id.name() == name).unwrap_or_else(|| panic!("{name}"));
        *p.field_mut(*id) = value;
    }
    p
}

/// A boost map as the test reads it from the archive: (speeds, torques, cells by torque row).
struct Map {
    speeds: Vec<f64>,
    torques: Vec<f64>,
    cells: Vec<Vec<f64>>,
}

fn read_map(file: &str) -> Map {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(common::fmu_path()).unwrap()).unwrap();
    let mut text = String::new();
    zip.by_name(&format!("resources/{file}")).unwrap_or_else(|_| panic!("resources/{file} in the archive")).read_to_string(&mut text).unwrap();
    let mut rows = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')).map(|l| l.split(',').map(str::trim).collect::<Vec<_>>());
    let speeds = rows.next().unwrap()[1..].iter().map(|c| c.parse().unwrap()).collect();
    let (mut torques, mut cells) = (Vec::new(), Vec::new());
    for row in rows {
        torques.push(row[0].parse().unwrap());
        cells.push(row[1..].iter().map(|c| c.parse().unwrap()).collect());
    }
    Map { speeds, torques, cells }
}

/// Index of the segment of `points` that holds `x`, and the fraction along it, held at the ends.
fn along(points: &[f64], x: f64) -> (usize, f64) {
    if x <= points[0] {
        return (0, 0.0);
    }
    let last = points.len() - 1;
    if x >= points[last] {
        return (last - 1, 1.0);
    }
    let i = points.iter().rposition(|&p| p <= x).unwrap().min(last - 1);
    (i, (x - points[i]) / (points[i + 1] - points[i]))
}

impl Map {
    fn at(&self, torque: f64, speed: f64) -> f64 {
        let (i, u) = along(&self.torques, torque);
        let (j, w) = along(&self.speeds, speed);
        let c = &self.cells;
        (1.0 - u) * ((1.0 - w) * c[i][j] + w * c[i][j + 1]) + u * ((1.0 - w) * c[i + 1][j] + w * c[i + 1][j + 1])
    }
}

#[test]
fn each_presets_assist_curve_is_its_boost() {
    let (_, figures) = figures();
    let charts = &figures["assist"].charts;
    let with_assist: Vec<&presets::Preset> = presets::PRESETS.iter().filter(|p| preset_parameters(p).assist_type != 0.0).collect();
    assert_eq!(charts.len(), with_assist.len(), "a chart per preset with assist");
    for preset in with_assist {
        let p = preset_parameters(preset);
        let map = preset.map.map(read_map);
        let chart = charts.iter().find(|c| c.title.starts_with(&format!("{}:", preset.name))).unwrap_or_else(|| panic!("no chart for {}", preset.name));
        for kmh in [0.0, 20.0, 60.0, 100.0] {
            let c = curve(chart, &format!("V = {kmh} km/h"));
            let gain = p.assist_gain / (1.0 + kmh / 3.6 / p.assist_reference_speed);
            let mut largest: f64 = 0.0;
            for &(torque, assist) in &c.points {
                let boost = match &map {
                    Some(map) => map.at(torque, kmh / 3.6),
                    None => gain * (torque - p.assist_deadband).max(0.0),
                };
                largest = largest.max((assist - boost.min(p.assist_max_torque)).abs());
            }
            let reach = c.points.last().unwrap().0;
            assert!(reach >= p.torsion_bar_stiffness * p.torsion_bar_max_twist, "{}: up to the torsion bar's stop", preset.name);
            // About 1e-4 of the axis, which spans the curves' highest value.
            let high = c.points.iter().map(|p| p.1).fold(0.0, f64::max);
            assert!(largest < 2e-3 * high.max(1.0), "{} at {kmh} km/h: off its boost by {largest} N.m", preset.name);
        }
    }
}
