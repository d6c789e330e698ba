// Writes documentation/index.html of SingleTrackCar.fmu from its variable table (car.rs),
// with the steering page's helpers (documentation.rs). Used by build.rs.

use quick_xml::escape::escape;

use super::car::*;
use super::documentation::{categories, items, page, start_cell, unit_cell, variable_row, yes_no, VARIABLE_TABLE_HEADER};
use super::variables::{Causality, Kind};

const EQUATIONS: &str = r#"
<h2>Sign conventions</h2>
<p>SI units throughout (rad, m, N, N.m, s); angles are shown in degrees by tools that honour
display units. Vehicle axes follow ISO 8855 (x forward, y left, z up): a positive wheel angle,
lateral velocity, yaw rate, lateral acceleration and sideslip angle all mean <em>to the left</em>.
A kingpin moment is positive when it tends to steer its wheel left, so the tyres' aligning
moments arrive negative in a left turn, as the steering FMU expects them.</p>

<h2>Equations</h2>
<p>The 2-DOF single-track car of the steering study at a constant forward speed V: lateral
velocity v_y and yaw rate r are its states, the front wheels each have their own steer angle
and linear tyre (the axle's cornering stiffness split half per wheel), the rear axle one.</p>
<pre>
F_y,i = (C_f / 2) (delta_i - (v_y + a r) / V)    front tyre i = left, right
F_yr  = C_r (-(v_y - b r) / V)                    rear axle
m (v_y_dot + V r) = F_yf + F_yr                   lateral balance, F_yf = F_y,L + F_y,R
I_z r_dot         = a F_yf - b F_yr               yaw balance
a_y   = v_y_dot + V r = (F_yf + F_yr) / m         vehicle.lateralAcceleration
M_i   = -F_y,i (t_p + t_m) + M_weight,i - k_b z_i   kingpin.momentLeft, kingpin.momentRight
beta  = atan2(v_y, V)                             vehicle.sideslipAngle
</pre>
<p>The last two terms of M_i are the low-speed moments below, both off by default.</p>
<p>The car moves with the mean wheel angle delta_m = (delta_L + delta_R) / 2 only; each kingpin
moment sees its own wheel. Its steady state at a held delta_m is the textbook one:
a_y = delta_m / (L / V^2 + K_us), K_us = (m / L) (b / C_f - a / C_r), r = a_y / V, with
L = a + b. With the defaults K_us = 3.67e-3 rad/(m/s2): the car understeers and is stable at
every speed.</p>

<h2>Low-speed moments: the weight's aligning moment and the bore torque</h2>
<p>Parking and low-speed returning need two moments the linear tyre does not have; they are the
harness car's (harness/README.md, "The car at low speed"), the same construction, parameters,
defaults and signs, and are reported apart as kingpin.weightMoment* and kingpin.boreMoment*.
F_z = m g b / (2 L) is the static load of a front wheel (g = 9.80665 m/s2).</p>
<p><b>The weight's aligning moment.</b> The kingpin axis leans inward by the kingpin inclination
sigma and rearward by the caster angle tau and meets the ground the scrub radius r_s inboard of
and the caster trail t_m ahead of the contact point. The wheel is a disc of radius R_w; turned by
delta about the axis (left wheel, ISO axes, origin at the axis's foot):</p>
<pre>
k  = (-tan tau, -tan sigma, 1) / sqrt(1 + tan^2 tau + tan^2 sigma)   kingpin axis
c  = (-t_m, r_s, R_w)                                                 wheel centre
c' = R(k, delta) c,  n' = R(k, delta) (0, 1, 0)                       Rodrigues' rotation
z(delta) = c'_z - R_w sqrt(1 - n'_z^2)                                height of the lowest point
M_weight = F_z dz/d delta                                             kingpin.weightMomentLeft
</pre>
<p>exact at any angle (where the wheel would sink below the ground the body is lifted); the right
wheel is the mirror image. Small angles without caster or trail give the textbook
M = -F_z d sin(sigma) sin(delta), d = (r_s + R_w tan sigma) cos sigma. Caster with trail gives
each wheel a toe-in moment, equal and opposite on the two wheels. Off when sigma = tau = 0 (the
default); both must lie within +-45 deg.</p>
<p><b>The bore torque.</b> Each front tyre's contact patch is an elasto-plastic bristle in the
wheel's steer angle (the steering FMU's friction law), torsional stiffness k_b, deflection z
(tyre.boreDeflection*), moment -k_b z, sliding level M_bore = (2/3) mu F_z R_p (a circular patch
of radius R_p in pure spin). As the wheel turns by d delta and rolls dx = V dt the tread carries
the twist away over the relaxation length L_b:</p>
<pre>
dz = s d delta - z dx / L_b
s  = 1 below the breakaway deflection 0.7 z_ss or moving back, 1 - |z| / z_ss beyond it;  z_ss = M_bore / k_b
</pre>
<p>Over a step the deflections follow the exact flow of that law for the wheel's straight line
and the distance rolled V h (piecewise linear in z, solved region by region): no event, nothing
switching, no chatter at any step, passive (the power taken exceeds the stored energy's rate by
k_b z omega (1 - s) + k_b z^2 V / L_b, never negative). At parking steer rates it holds the level
at standstill, a tenth of it from about 3 km/h and almost nothing at 100 km/h. A wheel angle set
between steps twists the patches at once, without rolling, from where the last step left the
wheel, so a host without input derivatives twists them too: at standstill exactly as much as
one that sends the rates, at speed with the lag of a held input (a share V h / (2 L_b) of the
twist, 1.8 % at 3 m/s with 1 ms steps); only the last value set at a communication point
counts. The patches start untwisted under the
wheels at initialisation. Off when mu = 0 (the default); typical values: mu = 1.0 (dry asphalt),
R_p = 85 mm, k_b = 2500 N.m/rad, L_b = 85 mm, so M_bore = 298 N.m per wheel.</p>

<h2>Standstill</h2>
<p>vehicle.forwardSpeed = 0 stands the car still: no slip, no tyre force, v_y = r = 0,
vehicle.lateralAcceleration and vehicle.sideslipAngle 0, vehicle.speed 0 to the steering FMU;
only the weight's moment and the bore torque act (a parking manoeuvre). The car may be set to 0
before initialisation ends, or tuned to 0 while it is at rest (v_y = r = 0 exactly); tuning it to
0 while it still moves sideways or yaws is refused (the single-track car has no motion at
standstill to carry v_y and r into). From standstill any speed may be tuned: the car starts in
straight running.</p>

<h2>Integration and inputs inside a step</h2>
<p>At a constant speed the car is linear and time-invariant, x_dot = A x + B delta_m with
x = (v_y, r), so each communication step is solved exactly with the matrix exponential,
x(t+h) = Phi x(t) + Gamma_held delta_m(t) + Gamma_ramp (rate h): no integration error at any
step size. A wheel angle set before fmi2DoStep(t, h) is its value at t and holds over the step;
with fmi2SetRealInputDerivatives (order 1, valid for the next step only) it follows that
straight line over the step exactly (a first-order hold), and the step ends with the wheel
angles where the line ends. The map is computed once per step size and parameter set; steps
of any size may follow each other. Tuning vehicle.forwardSpeed, a cornering stiffness or a
trail between steps keeps v_y and r (and the bore patches) as they are.</p>
<p>At initialisation the car is in straight running, v_y = 0 and r = 0 (at rest in its body
frame); the outputs at the start time come from that state and the wheel angles set.</p>

<h2>Refused calls</h2>
<p>A NaN or infinite input, parameter or input derivative, a mass, yaw inertia, axle distance,
cornering stiffness, wheel radius, contact patch radius, bore stiffness or relaxation length at
or below zero, a forward speed or bore friction below zero, a kingpin inclination or caster
angle at or beyond +-45 deg, and a forward speed of 0 while the car moves are refused with
fmi2Discard, naming the variable and the value, and change nothing (a refused batch changes none
of its values); any finite trail or scrub radius is allowed (a pneumatic trail turns negative at
large slip). An input derivative of
an order other than 1 is refused the same way. Wrong call sequences, null pointers, unknown
value references, a fixed parameter after initialisation and a step too long for the exact map
(about 12000 s at 100 km/h with the defaults) return fmi2Error, after which only fmi2Reset or fmi2SetFMUstate lead
out. A step whose motion would overflow (an unstable, oversteering car above its critical speed
over a long step) is discarded and keeps the last state. Model Exchange is refused at
fmi2Instantiate: this FMU is Co-Simulation only.</p>

<h2>With the steering FMU</h2>
<p>Connect by name: the steering FMU's outputs wheel.angleLeft and wheel.angleRight to this
FMU's inputs; this FMU's outputs kingpin.momentLeft, kingpin.momentRight and vehicle.speed to the
steering FMU's inputs of the same names. The kingpin moments and the lateral acceleration depend
directly on the wheel angles, so a co-simulation loop delays one of the two directions by a
step, as any master does with such a loop; the study's 1 ms step keeps that far below the
car's own dynamics.</p>
"#;

/// The page, with `guid` the model description's.
pub fn index_html(guid: &str, version: &str) -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        let dependencies = match v.causality {
            Causality::Output if v.depends_on.is_empty() => "state only".to_string(),
            Causality::Output => v.depends_on.iter().map(|d| d.spec().name).collect::<Vec<_>>().join(", "),
            _ => String::new(),
        };
        rows.push_str(&variable_row(
            v.var as u32,
            v.name,
            v.causality,
            v.variability,
            unit_cell(v.unit, v.display_unit),
            start_cell(v.start, v.unit, Kind::Real),
            v.description,
            dependencies,
        ));
    }
    let c = &CAPABILITIES;
    let capabilities = items(&[
        ("Co-Simulation: variable communication step sizes", yes_no(c.can_handle_variable_communication_step_size).to_string()),
        ("Co-Simulation: input derivatives (fmi2SetRealInputDerivatives, order 1)", yes_no(c.can_interpolate_inputs).to_string()),
        ("Co-Simulation: output derivatives, highest order", c.max_output_derivative_order.to_string()),
        ("get, set and free the FMU state", yes_no(c.can_get_and_set_fmu_state).to_string()),
        ("serialize the FMU state (versioned, checked format)", yes_no(c.can_serialize_fmu_state).to_string()),
        ("directional derivatives", yes_no(c.provides_directional_derivative).to_string()),
        ("Model Exchange", "no".to_string()),
    ]);
    let body = format!(
        r#"<h1>{name}</h1>
<p>{description}. Version {version}. FMI 2.0 Co-Simulation, GUID <code>{guid}</code>; the same
binaries as SteeringSystem.fmu (one library serves both models and tells them apart by the
GUID at fmi2Instantiate).</p>
{EQUATIONS}
<h2>Variables</h2>
<p>Value reference, name, causality, variability, unit, start value, description and, for
outputs, the inputs the value depends on directly at a communication point (the
ModelStructure's dependencies; every output also shows the car's state).</p>
{VARIABLE_TABLE_HEADER}
{rows}</table>
"#,
        name = MODEL_NAME,
        description = escape(MODEL_DESCRIPTION),
    );
    page(&format!("{MODEL_NAME} - FMI 2.0 Co-Simulation"), &body, &capabilities, &categories(LOG_CATEGORIES))
}
