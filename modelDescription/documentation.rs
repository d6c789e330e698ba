// Writes documentation/index.html of the FMU from the variable table, with the figures the
// crate's own program draws from the physics core (figures.rs) inlined as SVG where the text
// needs them, and holds what the car's page (car_documentation.rs) shares with it: the page,
// the cells of the variable table, the lists of capabilities and log categories. Used by
// build.rs.

use quick_xml::escape::escape;

use super::presets::PRESETS;
use super::variables::*;

pub fn unit_cell(unit: &str, display_unit: Option<&str>) -> String {
    match (unit, display_unit) {
        ("", _) => "-".into(),
        (u, Some(d)) => format!("{u} (shown in {d})"),
        (u, None) => u.into(),
    }
}

pub fn start_cell(start: Option<f64>, unit: &str, kind: Kind) -> String {
    match (start, unit, kind) {
        (None, _, _) => "calculated".into(),
        (Some(x), _, Kind::Integer) => format!("{}", x as i64),
        (Some(x), "rad", _) => format!("{x:.6} ({:.3} deg)", x.to_degrees()),
        (Some(x), _, _) => format!("{x}"),
    }
}

fn dependency_cell(v: &Variable) -> String {
    match v.causality {
        Causality::Output if v.depends_on.is_empty() => "state only".into(),
        Causality::Output | Causality::CalculatedParameter | Causality::Local => {
            v.depends_on.iter().map(|d| d.spec().name).collect::<Vec<_>>().join(", ")
        }
        _ => String::new(),
    }
}

const EQUATIONS: &str = r#"
<h2>Sign conventions</h2>
<p>SI units throughout (rad, m, N, N.m, s); angles are shown in degrees by tools that honour
display units. Vehicle axes follow ISO 8855 (x forward, y left, z up). A positive
steering-wheel angle, shaft angle, wheel angle and rack position all mean <em>steer left</em>.
A kingpin moment is positive when it tends to steer its wheel left, so a tyre's self-aligning
moment arrives negative in a left turn.</p>

<h2>The chain</h2>
<p>steering wheel &rarr; input shaft &rarr; Cardan joint 1 &rarr; intermediate shaft &rarr;
Cardan joint 2 &rarr; output shaft (pinion) &rarr; gear compliance &rarr; rack &rarr; tie rods
&rarr; knuckle arms &rarr; wheels.</p>
<!-- figure chain -->

<h3>Universal gearing (exact)</h3>
<pre>
theta        = theta_sw + theta0                 input-yoke angle
tan(phi)     = tan(theta) / cos(beta1)           intermediate shaft
x            = phi + (alpha - psi)               second yoke, relative phase delta = alpha - psi
tan(theta3)  = cos(beta2) tan(x)                 output shaft
theta_o      = theta3(theta_sw + theta0) - theta3(theta0)
i_u          = d theta_o / d theta_sw
             = cos(beta1) cos(beta2) / ((1 - sin^2(beta1) cos^2(theta)) (1 - sin^2(beta2) sin^2(x)))
</pre>
<p>All angles are taken on their continuous branches. The ratio repeats every 180 deg in the
steering-wheel angle, the phase angle and the initial angle; with equal bend angles and zero
relative phase the joint pair is homokinetic (i_u = 1).</p>
<!-- figure shaft-ratio -->

<h3>Rack and pinion with compliance</h3>
<pre>
s   = r_p theta_p                                  rack travel, C-factor 2 pi r_p
T_g = k_g (theta_o - s/r_p) + c_g (i_u omega_sw - s_dot/r_p)
</pre>

<h3>Tie-rod linkage (exact planar geometry)</h3>
<p>Top view, origin midway between the kingpins at (0, &plusmn;n/2); rack joints at
(-d, &plusmn;p/2 - s); knuckle arms of length q, tie rods of length j. Each wheel angle is the
rotation of its arm that keeps the tie rod at length j (law of cosines in the triangle kingpin,
arm tip, rack joint), on the branch with delta(0) = 0. The base angle gamma0 follows from the
geometry. Parameters that cannot close the trapezoid, or that bring tie rod and arm within
10 deg of collinear anywhere in &plusmn;s_max, are refused. Kingpin moments reach the rack by
virtual work: F_ext = M_L delta_L'(s) + M_R delta_R'(s).</p>
<!-- figure wheel-angles -->

<h3>Dynamics</h3>
<pre>
M(s)  = m_r + J_kp (delta_L'(s)^2 + delta_R'(s)^2)
J_sw omega_sw_dot = T_d - c_sw omega_sw - i_u T_g
M(s) s_ddot + M'(s) s_dot^2 / 2 = T_g / r_p - c_r s_dot + F_ext + F_stop(s, s_dot)
</pre>
<p>F_stop is a spring-damper acting only beyond |s| &gt; s_max (rack.stopStiffness,
rack.stopDamping, the damping ramped in over the first 0.5 mm). With dampings and inputs at zero
the energy J_sw omega_sw^2/2 + M s_dot^2/2 + k_g (theta_o - s/r_p)^2/2 is conserved
(output system.energy).</p>

<h3>Driver modes</h3>
<ul>
<li><b>driver.mode = 1, angle input.</b> The steering wheel follows driver.steeringWheelAngle.
A value set before fmi2DoStep(t, h) is the angle at t and holds over the step (zero-order
hold): a step in the command is a step, the end of a ramp is its end, and nothing reported
runs past what was commanded. With fmi2SetRealInputDerivatives (orders 1 and 2, valid for the
next step only) the angle follows that polynomial over the step exactly; a host that knows its
command's rate should send it. Between a step and the next setting of the angle the outputs
show the steering wheel where the step left it. Torque and kingpin-moment inputs take a first
derivative too, and hold without one. steeringWheel.torque is the torque the driver applies,
positive twisting to the left (the reaction felt in the hands is its opposite):
T_sw = J_sw alpha_sw + c_sw omega_sw + i_u T_g.</li>
<li><b>driver.mode = 2, torque input.</b> driver.steeringWheelTorque acts on the steering wheel,
whose angle and speed are states; 0 N.m is hands off.</li>
<li>The mode may change at any communication point; switching from angle to torque continues
from the current angle and speed without a jump (steer release).</li>
</ul>
<p>At initialisation the steering wheel stands at driver.steeringWheelAngle and the rack in
static equilibrium under the kingpin moments. Kinematic ratios are outputs: shaft ratio i_u,
linkage ratio d delta_m/ds and overall ratio i = 1/(i_u r_p d delta_m/ds). The integrator is
the classical fourth-order Runge-Kutta method with internal steps of at most 1 ms, shortened
for stiff parameter sets; communication steps of any length are split into equal internal
steps.</p>

<h3>Steering feel: torsion bar, power assist, friction, variable ratio</h3>
<p>With assist.type 1 (column, above the Cardan joints, so the joints' ratio shapes the assist),
2 (pinion) or 3 (rack, as the pinion-equivalent torque) the steering wheel and the lower column
are two bodies joined by the torsion bar, and the lower column is the Cardan chain's input:</p>
<pre>
T_tb = k_tb (theta_sw - theta_c) + c_tb (omega_sw - omega_c)
J_sw omega_sw_dot = T_d - c_sw omega_sw - T_tb
J_c omega_c_dot  = T_tb - c_c omega_c - T_fc + T_a,col - i_u (T_g - T_a,pin)
M s_ddot + M' s_dot^2/2 = q(s) (T_g + T_a,rack) - c_r s_dot - F_fr + F_ext + F_stop
T_a* = sign(T_tb) min(T_max, G(V) max(0, |T_tb| - T_0)) + T_ext - c_a s(V) omega_c - k_a s(V) theta_c
       (limited to +-T_max),  G(V) = G_0 / (1 + V/V_ref),  s(V) = min(1, V/V_ref),
tau_a T_a_dot = T_a* - T_a
</pre>
<!-- figure assist -->
<p>At steady state the driver holds T_tb = i_u T_g / (1 + G) with column assist and
i_u T_g / (1 + G i_u) with pinion or rack assist. Without assist the column is rigid and the
column friction acts on the steering wheel. Friction at column and rack is elasto-plastic (a
presliding bristle, elastic up to 0.7 of the friction level, then dz/dx = 1 - |z|/z_ss toward
sliding at it, applied in closed form over each internal step: no events, no chatter at any
step, no creep below breakaway, never putting energy in; system.energy includes the bristles).
The variable-ratio rack has the pinion angle per metre q(s) = 1/r_0 within +-s_1, 1/r_1 beyond
+-s_2 and a quintic blend between, so the pinion angle theta_p(s), its integral, is an exact
polynomial; T_g = k_g (theta_o - theta_p(s)) + c_g (omega_o - q(s) s_dot). The torsion bar's
damping is its own material's (0.05 N.m.s/rad by default): with the assist's lag the boosted
torsion bar G k_tb acts as a negative damping G k_tb tau_a on the column, which the
controller's torque-derivative term (assist.torqueDerivativeTime) outweighs, as on a car; the
presets use 15 to 20 ms.</p>

<h3>Boost map</h3>
<p>The String parameter <code>assist.boostTable</code> (fixed; "" = the law above) names a CSV
file, absolute or relative to the .fmu's resources folder (<code>boost/column-eps.csv</code>
and the other presets' maps ship there). First row the vehicle speeds in m/s (its first cell a
label or empty), first column the torsion-bar torques in N.m from 0 up, cells the assist torque
in N.m at the shaft where the assist acts; lines starting with # are comments. The boost is
then B(|T_tb|, |V|) from the map: bilinear, odd in torque, held beyond the table's ends. It
replaces assist.gain, assist.deadband and the reference speed's role in the gain; the limit
assist.maxTorque, the lag, active damping and active return stay, the latter two still
scheduled by s(V) with assist.referenceSpeed. The file is read when the parameter is set; one
that cannot be a map (missing or unreadable, a cell that is not a finite number, speeds or
torques not increasing, torques not starting at 0, fewer than 2 of either, an assist other
than 0 at zero torque or falling as the torque rises) is refused at
fmi2ExitInitializationMode / fmi3ExitInitializationMode with an error naming the file, the
row and the column. Saved FMU states carry the map itself, so they restore without the
file.</p>

<h3>Steer-by-wire</h3>
<p><code>steering.architecture</code> 1 (fixed; 0, the default, is everything above) cuts the
column below the torsion bar. The driver turns the steering wheel and the lower column against
the hand-wheel motor (<code>motor.*</code> on the column), which makes the feel; a second motor
of the same kind at the rack (<code>rackMotor.*</code>) steers the wheels to the mean road-wheel
angle that a ratio law makes of the steering-wheel angle and the vehicle speed, through the
linkage's exact inverse to a rack position, held by a rack position loop placed from
<code>sbw.rackBandwidth</code> (Hz) and <code>sbw.rackDampingRatio</code>. A command the rack motor
cannot follow shows as <code>sbw.trackingError</code>. <code>sbw.ratioLaw</code>:</p>
<pre>
0 constant          delta* = theta / sbw.ratio
1 speed-dependent   delta* = theta / i(V), i from sbw.ratioLow (up to sbw.speedLow) to
                    sbw.ratioHigh (from sbw.speedHigh), i_lo + (i_hi - i_lo) u^2 (3 - 2u) between
2 yaw-rate gain     delta* = theta / i(V), i = V / (K_r (L + K_us V^2)) held to [sbw.ratioMin, sbw.ratioMax]
                    (K_r sbw.yawRateGain, L sbw.wheelbase, K_us sbw.understeerGradient)
3 map               delta* = sign(theta) map(|theta|, V) from sbw.ratioTable
</pre>
<p>The String parameter <code>sbw.ratioTable</code> (fixed) names law 3's CSV exactly as
<code>assist.boostTable</code> does (absolute or in the resources folder, read when set, checked when
initialisation ends, carried in saved states): first row the vehicle speeds in m/s, first column
the steering-wheel angles in rad from 0, cells the mean road-wheel angle in rad, 0 at angle 0
and rising strictly with the angle at every speed (a map that is not is refused naming the
file, the row and the column); bilinear, held beyond its ends. The .fmu ships
<code>ratio/variable-rack.csv</code>, a variable-ratio rack (12 to 8 at standstill, 15 from
25 m/s). <code>sbw.commandSource</code> 1 takes the command from the input
<code>sbw.roadWheelAngleExternal</code> instead. The feel: the rack force the road-wheel motor
sees, scaled by <code>sbw.feelGain</code> (speed-scheduled), with damping, event-free friction,
centring, an active return and a virtual end stop where the law reaches full travel
(<code>sbw.feel*</code>, <code>sbw.endStopStiffness</code>); <code>sbw.feelSource</code> 1 takes
<code>sbw.feelTorqueExternal</code> instead. The input <code>sbw.clutch</code> 1 joins the lower column
back to the Cardan joints without a jump (the joints take the offset the law built up) and the
hand-wheel motor assists as column EPS; 0 cuts it again. The presets sbw-constant, sbw-speed and
sbw-yaw-gain set it all up.</p>

<h3>Refused calls</h3>
<p>A NaN, infinite or out-of-range value in fmi2SetReal, fmi2SetInteger or
fmi2SetRealInputDerivatives returns fmi2Discard and changes nothing: the host goes on. A
discarded fmi2DoStep (the rack driven out of the linkage's reach; the message names the input,
the rack position it needs and the travel there is) keeps the last good state; restore a saved
state (fmi2GetFMUstate before risky steps) or reset to go on. Wrong call sequences, null
pointers and unknown value references return fmi2Error; only fmi2SetFMUstate or fmi2Reset lead
out.</p>

<h2>Documentation</h2>
<p>The full specification (docs/model.md), the integration guide for vehicle models
(docs/integration.md: kingpin moments, typical magnitudes, input timing, the communication step
a closed loop needs, recovery) and a runnable example (examples/step_and_release.py) are in the
FMU's source repository.</p>
"#;

/// What each figure shows, under it, by the name the figures program gives it; each goes
/// where `<!-- figure NAME -->` stands in [`EQUATIONS`].
const CAPTIONS: &[(&str, &str)] = &[
    (
        "chain",
        "The chain with the symbols of the equations. Above, the column in side view (not to scale): with assist \
         (assist.type 1 to 3) the torsion bar joins the steering wheel to the lower column, its sensor feeds the assist \
         controller, and the motor drives through its reduction N at the column, the pinion or the rack; without assist \
         the column is rigid. Below, the rack and the tie-rod linkage in top view, to scale for the defaults, with the \
         model's base angle and, in grey, its wheel angles with the rack moved to steer left.",
    ),
    (
        "shaft-ratio",
        "The shaft ratio i_u of the model's Cardan joints over one turn of the steering wheel: for the defaults, and \
         with the yokes 90 deg out of phase, which adds the two joints' fluctuations instead of cancelling part of them.",
    ),
    (
        "wheel-angles",
        "Left and right wheel angles of the model's linkage over the whole rack travel (top) and their difference \
         (bottom), beside Ackermann's ideal: the outer wheel for a turn centre on the rear axle's line, \
         cot(delta_o) = cot(delta_i) + n/L, with the wheelbase L of SingleTrackCar.fmu.",
    ),
    (
        "assist",
        "The assist torque each preset's law asks for (T_a*, before the lag tau_a and the motor's limits) over the \
         torque the controller reads, at 0, 20, 60 and 100 km/h: the model's own lookup of the boost map the preset ships \
         (resources/boost/, its assist.boostTable) with the preset's limit. The boost is odd in the torque; the torsion bar meets its stop where the dashed line stands.",
    ),
];

/// `text` with each figure of [`CAPTIONS`] in its place, as inline SVG with its caption.
/// Every figure must have a place and every place a figure.
fn with_figures(text: &str, figures: &[(String, String)]) -> String {
    assert_eq!(figures.len(), CAPTIONS.len(), "the page places the figures {CAPTIONS:?}");
    let mut out = text.to_string();
    for (name, caption) in CAPTIONS {
        let place = format!("<!-- figure {name} -->");
        assert!(out.contains(&place), "the page has no place for the figure {name}");
        let svg = figures.iter().find(|(n, _)| n == name).map(|(_, svg)| svg).unwrap_or_else(|| panic!("no figure {name} was drawn"));
        out = out.replace(&place, &format!("<figure id=\"figure-{name}\">\n{svg}<figcaption>{}</figcaption></figure>", escape(*caption)));
    }
    out
}

/// One table: a row per parameter named by any preset, a column per preset, the defaults
/// where a preset leaves a value as it is.
fn presets_table() -> String {
    let mut names: Vec<&str> = Vec::new();
    for preset in PRESETS {
        for (name, _) in preset.values() {
            if !names.contains(&name) {
                names.push(name);
            }
        }
    }
    let mut html = String::from("<table><tr><th>variable</th>");
    for preset in PRESETS {
        html.push_str(&format!("<th title=\"{}\">{}</th>", escape(preset.description), preset.name));
    }
    html.push_str("</tr>\n");
    for name in names {
        let default = VARIABLES.iter().find(|v| v.name == name).and_then(|v| v.start).unwrap_or(f64::NAN);
        html.push_str(&format!("<tr><td><code>{name}</code></td>"));
        for preset in PRESETS {
            let value = preset.values().iter().find(|(n, _)| *n == name).map(|(_, v)| *v).unwrap_or(default);
            html.push_str(&format!("<td>{value}</td>"));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("<tr><td><code>assist.boostTable</code> (the map it runs, shipped in the .fmu)</td>");
    for preset in PRESETS {
        html.push_str(&format!("<td>{}</td>", preset.map.map_or("-".to_string(), |m| format!("<code>{m}</code>"))));
    }
    html.push_str("</tr>\n</table>\n<ul>");
    for preset in PRESETS {
        html.push_str(&format!("<li><b>{}</b>: {}</li>", preset.name, escape(preset.description)));
    }
    html.push_str("</ul>");
    html
}

/// The continuous states of Model Exchange in state-vector order, each with its derivative.
fn states_list() -> String {
    STATES
        .iter()
        .zip(DERIVATIVES)
        .enumerate()
        .map(|(i, (s, d))| {
            let (s, d) = (s.spec(), d.spec());
            format!(
                "<li>{i}: <code>{}</code> ({}, VR {}), derivative <code>{}</code> ({}, VR {})</li>",
                escape(s.name),
                s.unit,
                s.var as u32,
                escape(d.name),
                d.unit,
                d.var as u32
            )
        })
        .collect()
}

pub fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// `(what, value)` pairs as list items.
pub fn items(list: &[(&str, String)]) -> String {
    list.iter().map(|(what, value)| format!("<li>{what}: {value}</li>")).collect()
}

/// Log categories as list items.
pub fn categories(list: &[(&str, &str)]) -> String {
    list.iter().map(|(n, d)| format!("<li><code>{n}</code>: {}</li>", escape(*d))).collect()
}

/// One row of a variable table: value reference, name, causality, variability, unit, start,
/// description and direct dependencies.
#[allow(clippy::too_many_arguments)]
pub fn variable_row(
    vr: u32,
    name: &str,
    causality: Causality,
    variability: Variability,
    unit: String,
    start: String,
    description: &str,
    dependencies: String,
) -> String {
    format!(
        "<tr><td>{vr}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        escape(name),
        format!("{causality:?}").to_lowercase(),
        format!("{variability:?}").to_lowercase(),
        escape(&unit),
        escape(&start),
        escape(description),
        escape(&dependencies),
    )
}

/// The header of a variable table, the same columns as [`variable_row`].
pub const VARIABLE_TABLE_HEADER: &str =
    "<table><tr><th>VR</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th><th>direct dependencies</th></tr>";

/// A whole page titled `title`: `body`, then the lists of capabilities and log categories.
pub fn page(title: &str, body: &str, capabilities: &str, categories: &str) -> String {
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;max-width:72em;margin:2em auto;line-height:1.4}}
table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:0.2em 0.5em;vertical-align:top}}
pre{{background:#f4f4f4;padding:0.6em}}figure{{margin:1.2em 0}}
figcaption{{font-size:0.92em;color:#333;max-width:60em;margin-top:0.3em}}</style></head><body>
{body}<h2>Capabilities</h2>
<ul>{capabilities}</ul>
<h2>Log categories</h2>
<ul>{categories}</ul>
</body></html>
"#
    )
}

fn capabilities() -> String {
    let c = &CAPABILITIES;
    items(&[
        ("Model Exchange: fmi2CompletedIntegratorStep / fmi3CompletedIntegratorStep needed after each step", yes_no(c.needs_completed_integrator_step).to_string()),
        ("Co-Simulation: variable communication step sizes", yes_no(c.can_handle_variable_communication_step_size).to_string()),
        ("Co-Simulation: input derivatives (FMI 2.0 fmi2SetRealInputDerivatives; FMI 3.0 has no such function)", yes_no(c.can_interpolate_inputs).to_string()),
        ("Co-Simulation: output derivatives, highest order", c.max_output_derivative_order.to_string()),
        ("get, set and free the FMU state", yes_no(c.can_get_and_set_fmu_state).to_string()),
        ("serialize the FMU state (versioned, checked format)", yes_no(c.can_serialize_fmu_state).to_string()),
        ("directional derivatives (Model Exchange and Co-Simulation)", yes_no(c.provides_directional_derivative).to_string()),
    ])
}

/// The page, the same in both .fmu files: `guid` is the FMI 2.0 model description's,
/// `token` the FMI 3.0 one's instantiationToken, `figures` the (name, SVG) pairs that
/// figures.rs drew.
pub fn index_html(guid: &str, token: &str, version: &str, figures: &[(String, String)]) -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        rows.push_str(&variable_row(
            v.var as u32,
            v.name,
            v.causality,
            v.variability,
            unit_cell(v.unit, v.display_unit),
            v.start_string().map_or_else(|| start_cell(v.start, v.unit, v.kind), |text| format!("\"{text}\" (String)")),
            v.description,
            dependency_cell(v),
        ));
    }
    let body = format!(
        r#"<h1>{name}</h1>
<p>{description}. Version {version}. Two archives with the same binaries and variables:
<code>{name}.fmu</code>, FMI 2.0 Model Exchange and Co-Simulation, GUID <code>{guid}</code>;
<code>{name}-fmi3.fmu</code>, FMI 3.0 Model Exchange and Co-Simulation, instantiationToken
<code>{token}</code>.</p>
{equations}
<h2>Variables</h2>
<p>Value reference (the same in FMI 2.0 and FMI 3.0), name, causality, variability, unit,
start value, description and the direct dependencies: for outputs the inputs the value
depends on directly at a communication point (in the ModelStructure every output also
depends on the continuous states, an output that is a state on itself), for state
derivatives the states and inputs, for the calculated parameter its parameters. FMI 3.0
also declares the independent variable <code>time</code> (unit s) with value reference
{time_vr}, outside the table so that its rows keep theirs.</p>
{table_header}
{rows}</table>
<h2>Model Exchange: continuous states</h2>
<p>The state vector of fmi2GetContinuousStates / fmi3GetContinuousStates and its
derivatives, in order; the states are calculated at initialisation (the model starts at
rest).</p>
<ul>{states}</ul>
<h2>Presets</h2>
<p>Parameter sets to set in one call (also in <code>resources/presets.json</code> inside the
.fmu; the manoeuvre harness takes them with <code>--preset NAME</code>). Values in SI units.</p>
{presets}
"#,
        name = MODEL_NAME,
        description = escape(MODEL_DESCRIPTION),
        equations = with_figures(EQUATIONS, figures),
        time_vr = TIME_VALUE_REFERENCE,
        table_header = VARIABLE_TABLE_HEADER,
        states = states_list(),
        presets = presets_table(),
    );
    let title = format!("{MODEL_NAME} - FMI 2.0 and 3.0, Model Exchange and Co-Simulation");
    page(&title, &body, &capabilities(), &categories(LOG_CATEGORIES))
}
