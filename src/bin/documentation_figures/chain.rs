//! The chain as a diagram, labelled with the symbols of the page's equations: above, the
//! column in side view (steering wheel, torsion bar and torque sensor, lower column, the two
//! Cardan joints with their bends, the output shaft with the gear compliance, the pinion)
//! and the assist (controller, and the motor with its reduction at the column, the pinion or
//! the rack); below, the rack and the tie-rod linkage in top view, to scale for the
//! defaults, straight ahead and (grey) at a rack position steered left, its wheel angles
//! the core's.

use steering_fmu::model::{Parameters, SteeringSystem};

use super::svg::{px, Anchor, Canvas, Font, Stroke};

type Point = (f64, f64);

const SHAFT: Stroke = Stroke::solid("#333", 4.0);
const PART: Stroke = Stroke::solid("#333", 1.5);
const THIN: Stroke = Stroke::solid("#555", 1.0);
const GUIDE: Stroke = Stroke::dashed("#777", 1.0, "4 3");
const SIGNAL: Stroke = Stroke::dashed("#009E73", 1.3, "5 3");
const MOTOR: Stroke = Stroke::solid("#0072B2", 1.5);
const MOTOR_FILL: &str = "#dcebf7";
const GHOST: Stroke = Stroke::solid("#bbb", 1.5);
const LABEL: Font = Font::new(12.0, Anchor::Start);
const SMALL: Font = Font::new(10.5, Anchor::Start).colour("#444");
const SYMBOL: Font = Font::new(12.0, Anchor::Start).bold();

/// The rack position of the grey, steered drawing, m.
const STEERED: f64 = 0.05;
/// Pixels per metre of the top view.
const SCALE: f64 = 300.0;
/// The top view's centre (between the kingpins) on the canvas, px.
const CENTRE: Point = (450.0, 470.0);

fn along((x, y): Point, angle_deg: f64, length: f64) -> Point {
    let (s, c) = angle_deg.to_radians().sin_cos();
    (x + c * length, y + s * length)
}

/// A spring's zigzag from `a` to `b`: straight ends and `teeth` teeth of `amplitude` (px).
fn zigzag(a: Point, b: Point, teeth: usize, amplitude: f64) -> String {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length = dx.hypot(dy);
    let (ux, uy) = (dx / length, dy / length);
    let mut d = format!("M{},{}", px(a.0), px(a.1));
    let lead = 0.15 * length;
    let pitch = (length - 2.0 * lead) / (2 * teeth) as f64;
    for k in 0..=2 * teeth {
        let t = lead + k as f64 * pitch;
        let side = if k == 0 || k == 2 * teeth { 0.0 } else if k % 2 == 1 { amplitude } else { -amplitude };
        d.push_str(&format!(" L{},{}", px(a.0 + ux * t - uy * side), px(a.1 + uy * t + ux * side)));
    }
    d.push_str(&format!(" L{},{}", px(b.0), px(b.1)));
    d
}

/// An arc about `centre` from `from` to `to` (deg, clockwise on screen).
fn arc(centre: Point, radius: f64, from: f64, to: f64) -> String {
    let (a, b) = (along(centre, from, radius), along(centre, to, radius));
    let sweep = if to > from { 1 } else { 0 };
    format!("M{},{} A{r},{r} 0 0 {sweep} {},{}", px(a.0), px(a.1), px(b.0), px(b.1), r = px(radius))
}

/// A filled arrowhead at `tip` pointing along `angle_deg`.
fn arrowhead(c: &mut Canvas, tip: Point, angle_deg: f64, colour: &'static str) {
    let (l, r) = (along(tip, angle_deg + 155.0, 8.0), along(tip, angle_deg - 155.0, 8.0));
    c.path(&format!("M{},{} L{},{} L{},{} Z", px(tip.0), px(tip.1), px(l.0), px(l.1), px(r.0), px(r.1)), Stroke::solid(colour, 1.0), colour);
}

/// A dimension line from `a` to `b` with arrowheads and a label at its middle.
fn dimension(c: &mut Canvas, a: Point, b: Point, label: &str, offset: Point) {
    c.line(a, b, THIN);
    let angle = (b.1 - a.1).atan2(b.0 - a.0).to_degrees();
    arrowhead(c, b, angle, "#555");
    arrowhead(c, a, angle + 180.0, "#555");
    c.text(((a.0 + b.0) / 2.0 + offset.0, (a.1 + b.1) / 2.0 + offset.1), label, SYMBOL.colour("#333"));
}

/// A Cardan joint: its spider as a cross in a ring.
fn cardan_joint(c: &mut Canvas, at: Point) {
    c.circle(at, 9.0, PART, "white");
    for angle in [45.0, 135.0] {
        c.line(along(at, angle, 7.0), along(at, angle + 180.0, 7.0), PART);
    }
}

/// A motor with its reduction gear meshing on a shaft at `mesh`; the box hangs at `offset`
/// from it, its caption at `caption_at` from the box's centre (anchored at its start).
/// Returns the box's centre.
fn motor(c: &mut Canvas, mesh: Point, offset: Point, caption: &str, caption_at: Point) -> Point {
    let length = offset.0.hypot(offset.1);
    let gear = (mesh.0 + offset.0 / length * 8.0, mesh.1 + offset.1 / length * 8.0);
    let centre = (mesh.0 + offset.0, mesh.1 + offset.1);
    c.line(gear, centre, MOTOR);
    c.circle(gear, 6.0, MOTOR, MOTOR_FILL);
    c.rect((centre.0 - 30.0, centre.1 - 14.0), (60.0, 28.0), MOTOR, MOTOR_FILL);
    let font = Font::new(11.0, Anchor::Middle).colour("#0b3d66");
    c.text((centre.0, centre.1 - 1.0), "motor J_m", font);
    c.text((centre.0, centre.1 + 11.0), "T_m, N", font);
    c.text((centre.0 + caption_at.0, centre.1 + caption_at.1), caption, Font { anchor: Anchor::Start, size: 10.5, ..font });
    centre
}

/// The top view's canvas point of a point `(x, y)` of the vehicle (m; x forward, y left):
/// forward is up, left is left.
fn top_view((x, y): Point) -> Point {
    (CENTRE.0 - y * SCALE, CENTRE.1 - x * SCALE)
}

/// Rotates `p` about `centre` by `angle` (rad, counter-clockwise seen from above).
fn rotate(p: Point, centre: Point, angle: f64) -> Point {
    let (s, c) = angle.sin_cos();
    let (dx, dy) = (p.0 - centre.0, p.1 - centre.1);
    (centre.0 + c * dx - s * dy, centre.1 + s * dx + c * dy)
}

/// The column in side view, not to scale, down to the pinion on the rack at `rack_top`.
fn column(c: &mut Canvas, rack_top: f64) {
    // The shafts: each bend turns the next one further down.
    let wheel_centre = (70.0, 100.0);
    let (input, intermediate, output) = (20.0, 40.0, 70.0);
    let joint_1 = along(wheel_centre, input, 300.0);
    let joint_2 = along(joint_1, intermediate, 120.0);
    let pinion = along(joint_2, output, (rack_top - 14.0 - joint_2.1) / output.to_radians().sin());
    let bar = (along(wheel_centre, input, 45.0), along(wheel_centre, input, 110.0));
    c.line(wheel_centre, bar.0, SHAFT);
    c.path(&zigzag(bar.0, bar.1, 4, 7.0), PART, "none");
    c.line(bar.1, joint_1, SHAFT);
    c.line(joint_1, joint_2, SHAFT);
    let spring = (along(joint_2, output, 120.0), along(joint_2, output, 175.0));
    c.line(joint_2, spring.0, SHAFT);
    c.path(&zigzag(spring.0, spring.1, 4, 7.0), PART, "none");
    c.line(spring.1, pinion, SHAFT);

    // The steering wheel, edge on.
    c.line(along(wheel_centre, input - 90.0, 46.0), along(wheel_centre, input + 90.0, 46.0), Stroke::solid("#333", 8.0));
    c.text((18.0, 22.0), "steering wheel", LABEL.bold());
    c.text((18.0, 37.0), "J_sw, c_sw; theta_sw, omega_sw, T_d", LABEL);

    // Torsion bar and torque sensor.
    let sensor = along(wheel_centre, input, 77.0);
    c.rect((sensor.0 - 24.0, sensor.1 - 40.0), (48.0, 18.0), PART, "#f3f3f3");
    c.line((sensor.0, sensor.1 - 22.0), (sensor.0, sensor.1 - 9.0), THIN);
    c.text((sensor.0, sensor.1 - 27.0), "sensor", Font::new(10.5, Anchor::Middle));
    c.text((18.0, 172.0), "torsion bar k_tb, c_tb: T_tb", LABEL);
    c.text((18.0, 186.0), "(assist.type 1 to 3;", SMALL);
    c.text((18.0, 199.0), "rigid without assist)", SMALL);

    // Lower column = input shaft (its label along it), and the two joints.
    let (sin, cos) = input.to_radians().sin_cos();
    for (distance, below, text, font) in [(140.0, 19.0, "lower column = input shaft", LABEL), (140.0, 33.0, "J_c, c_c, T_fc; theta_c, omega_c", SMALL)] {
        let at = along(wheel_centre, input, distance);
        c.text((at.0 - sin * below, at.1 + cos * below), text, font.rotated(input));
    }
    for (joint, before, after, name, bend, at) in [
        (joint_1, input, intermediate, "Cardan joint 1", "beta1", (-40.0, -16.0)),
        (joint_2, intermediate, output, "Cardan joint 2", "beta2", (16.0, 4.0)),
    ] {
        c.line(joint, along(joint, before, 62.0), GUIDE);
        c.path(&arc(joint, 48.0, before, after), THIN, "none");
        c.text(along(joint, (before + after) / 2.0, 60.0), bend, SYMBOL);
        cardan_joint(c, joint);
        c.text((joint.0 + at.0, joint.1 + at.1), name, LABEL.bold());
    }
    c.text((410.0, 190.0), "intermediate shaft phi", LABEL);
    c.text((410.0, 204.0), "yokes at phase alpha, planes at psi,", SMALL);
    c.text((410.0, 217.0), "input yoke at theta0 straight ahead", SMALL);
    let shaft = along(joint_2, output, 60.0);
    c.text((shaft.0 - 14.0, shaft.1 + 4.0), "output shaft theta_o, i_u", Font::new(12.0, Anchor::End));
    c.text((spring.1.0 + 16.0, spring.1.1 - 30.0), "gear compliance", LABEL);
    c.text((spring.1.0 + 16.0, spring.1.1 - 16.0), "k_g, c_g: T_g", SYMBOL);
    c.circle(pinion, 14.0, PART, "#f3f3f3");
    c.text((pinion.0 - 20.0, pinion.1 - 2.0), "pinion r_p", Font::new(12.0, Anchor::End));

    // The assist: the controller reads the sensor and drives one motor, where assist.type puts it.
    let controller = (360.0, 14.0);
    c.rect(controller, (220.0, 40.0), Stroke::solid("#009E73", 1.5), "#e6f5ef");
    c.text((controller.0 + 110.0, controller.1 + 16.0), "assist controller", Font::new(12.0, Anchor::Middle).bold());
    c.text((controller.0 + 110.0, controller.1 + 32.0), "T_a*(T_tb, V) + T_ext, lag tau_a: T_a", Font::new(11.0, Anchor::Middle));
    c.line((sensor.0 + 24.0, sensor.1 - 31.0), (controller.0, controller.1 + 12.0), SIGNAL);
    let column_motor = motor(c, along(wheel_centre, input, 205.0), (0.0, -62.0), "at the column (1)", (34.0, 4.0));
    let pinion_motor = motor(c, along(joint_2, output, 85.0), (92.0, -10.0), "at the pinion (2)", (-30.0, 27.0));
    let rack_motor = motor(c, (370.0, rack_top), (0.0, -52.0), "at the rack (3)", (-30.0, -19.0));
    let corner = (controller.0 + 220.0, controller.1 + 20.0);
    c.polyline(&[(controller.0 + 20.0, controller.1 + 40.0), (controller.0 + 20.0, 66.0), (column_motor.0, 66.0), (column_motor.0, column_motor.1 - 14.0)], SIGNAL, "");
    c.polyline(&[corner, (610.0, corner.1), (610.0, pinion_motor.1), (pinion_motor.0 + 30.0, pinion_motor.1)], SIGNAL, "");
    c.polyline(&[(610.0, pinion_motor.1), (610.0, rack_motor.1 - 4.0), (rack_motor.0 + 30.0, rack_motor.1 - 4.0)], SIGNAL, "");
    c.text((corner.0 + 6.0, corner.1 - 6.0), "T_m = T_a / N to the motor", SMALL.colour("#00694c"));
}

/// The rack and the tie-rod linkage in top view, to scale: straight ahead, and in grey at
/// [`STEERED`] of rack travel with the core's wheel angles.
fn linkage(c: &mut Canvas, p: &Parameters, system: &SteeringSystem) {
    let (n, rack, d, q) = (p.kingpin_distance, p.rack_length, p.rack_offset, p.arm_length);
    let gamma = system.linkage().base_angle();
    let (left, right) = system.wheel_angles(STEERED);
    for (steer, stroke, shift) in [(Some((left, right)), GHOST, STEERED), (None, PART, 0.0)] {
        for (side, angle) in [(1.0, steer.map(|a| a.0)), (-1.0, steer.map(|a| a.1))] {
            let kingpin = top_view((0.0, side * n / 2.0));
            // Arm from the kingpin toward the rack side, gamma0 from the axle line (DESIGN.md 2.3).
            let tip = top_view((-d.signum() * q * gamma.sin(), side * (n / 2.0 - q * gamma.cos())));
            let joint = top_view((-d, side * rack / 2.0 - shift));
            let turn = angle.unwrap_or(0.0);
            let tip = rotate(tip, kingpin, -turn);
            let wheel = [(-0.1, -0.31), (0.1, -0.31), (0.1, 0.31), (-0.1, 0.31)]
                .map(|(dy, dx)| rotate((kingpin.0 - dy * SCALE * side - 0.04 * SCALE * side, kingpin.1 - dx * SCALE), kingpin, -turn));
            let outline: Vec<String> = wheel.iter().map(|(x, y)| format!("{},{}", px(*x), px(*y))).collect();
            let fill = if angle.is_some() { "none" } else { "#d9d9d9" };
            c.path(&format!("M{} Z", outline.join(" L")), stroke, fill);
            c.line(kingpin, tip, Stroke { width: stroke.width + 1.5, ..stroke });
            c.line(tip, joint, stroke);
            c.circle(tip, 3.0, stroke, "white");
            c.circle(joint, 3.5, stroke, "white");
            c.circle(kingpin, 4.0, stroke, if angle.is_some() { "white" } else { "#333" });
        }
        let ends = (top_view((-d, rack / 2.0 - shift)), top_view((-d, -rack / 2.0 - shift)));
        c.rect((ends.0 .0 + 4.0, ends.0 .1 - 5.0), (ends.1 .0 - ends.0 .0 - 8.0, 10.0), stroke, if steer.is_some() { "none" } else { "#eee" });
    }
    let (kl, kr) = (top_view((0.0, n / 2.0)), top_view((0.0, -n / 2.0)));
    c.line(kl, kr, GUIDE);
    dimension(c, (kl.0, kl.1 + 118.0), (kr.0, kr.1 + 118.0), "n", (-4.0, -6.0));
    let (jl, jr) = (top_view((-d, rack / 2.0)), top_view((-d, -rack / 2.0)));
    dimension(c, (jl.0, jl.1 + 46.0), (jr.0, jr.1 + 46.0), "p", (60.0, -5.0));
    c.line(jl, (jl.0, jl.1 + 52.0), GUIDE);
    c.line(jr, (jr.0, jr.1 + 52.0), GUIDE);
    dimension(c, (kl.0 + 80.0, kl.1), (kl.0 + 80.0, jl.1), "d", (6.0, 5.0));
    c.path(&arc(kl, 26.0, 0.0, gamma.to_degrees()), THIN, "none");
    c.text((kl.0 + 20.0, kl.1 + 32.0), "gamma0", SYMBOL);
    let tip = top_view((-d.signum() * q * gamma.sin(), -(n / 2.0 - q * gamma.cos())));
    let arm_middle = ((tip.0 + kr.0) / 2.0, (tip.1 + kr.1) / 2.0);
    c.line((arm_middle.0 + 4.0, arm_middle.1), (kr.0 + 52.0, arm_middle.1), THIN);
    c.text((kr.0 + 56.0, arm_middle.1 + 4.0), "knuckle arm q", LABEL);
    c.text(((tip.0 + jr.0) / 2.0 - 20.0, jr.1 - 10.0), "tie rod j", LABEL);
    c.text((kr.0 + 56.0, kr.1 - 56.0), "right wheel", LABEL.bold());
    c.text((kr.0 + 56.0, kr.1 - 42.0), "delta_R, M_R", SYMBOL);
    c.text((kr.0 + 56.0, kr.1 - 28.0), "J_kp about the kingpin", SMALL);
    c.text((kl.0 - 64.0, kl.1 - 56.0), "left wheel", Font::new(12.0, Anchor::End).bold());
    c.text((kl.0 - 64.0, kl.1 - 42.0), "delta_L, M_L", Font::new(12.0, Anchor::End).bold());
    c.text((kl.0 - 64.0, kl.1 - 28.0), "kingpin moment M_L", Font::new(10.5, Anchor::End).colour("#444"));
    // The rack and its travel.
    c.text((jl.0 + 8.0, jl.1 + 22.0), "rack m_r, c_r", LABEL);
    let arrow = ((jl.0 + 92.0, jl.1 + 18.0), (jl.0 + 122.0, jl.1 + 18.0));
    c.line(arrow.0, arrow.1, PART);
    arrowhead(c, arrow.1, 0.0, "#333");
    c.text((arrow.1 .0 + 6.0, arrow.1 .1 + 4.0), "s > 0: steer left", SYMBOL);
    c.text((jl.0 + 8.0, jl.1 + 36.0), "end stops at s = +-s_max", SMALL);
    // Axes of the top view: x forward, y left.
    let origin = (76.0, 600.0);
    for (end, angle, label, at) in [((origin.0, origin.1 - 32.0), -90.0, "x", (4.0, 4.0)), ((origin.0 - 32.0, origin.1), 180.0, "y", (-2.0, -6.0))] {
        c.line(origin, end, PART);
        arrowhead(c, end, angle, "#333");
        c.text((end.0 + at.0, end.1 + at.1), label, SYMBOL);
    }
    c.text(
        (origin.0 + 30.0, origin.1 + 22.0),
        &format!(
            "Top view, to scale for the defaults (origin midway between the kingpins); grey: the rack at s = {:.0} mm, delta_L = {:.1} deg, delta_R = {:.1} deg.",
            STEERED * 1e3,
            left.to_degrees(),
            right.to_degrees()
        ),
        SMALL,
    );
}

/// The diagram of the chain.
pub fn chain() -> String {
    let p = Parameters::DEFAULT;
    let system = SteeringSystem::build(&p).expect("the defaults build");
    let mut c = Canvas::new(900.0, 636.0);
    linkage(&mut c, &p, &system);
    column(&mut c, top_view((-p.rack_offset, 0.0)).1 - 5.0);
    c.text((890.0, 20.0), "column: side view, not to scale", Font::new(10.5, Anchor::End).colour("#444"));
    c.finish("The steering chain from the steering wheel to the wheels, with the symbols of the equations", "")
}
