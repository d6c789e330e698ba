//! Draws the figures of the FMU's documentation page from the physics core itself, as SVG:
//! the chain as a diagram, the Cardan joints' shaft ratio over a turn of the steering wheel,
//! the linkage's wheel angles over the rack travel, and each preset's assist curve.
//!
//! build.rs builds and runs this program after the FMU's library (the same crate, so the
//! curves are the core's own numbers) and inlines what it prints into
//! documentation/index.html. It prints each figure as a line `<!-- figure NAME -->`
//! followed by the SVG document; the names are `chain`, `shaft-ratio`, `wheel-angles` and
//! `assist` (a panel per preset with assist).
//!
//! ```sh
//! cargo run --release --bin documentation_figures > figures.txt
//! ```

mod chain;
mod charts;
mod plot;
#[path = "../../../modelDescription/presets.rs"]
mod presets;
mod svg;

/// The marker line that opens each figure in the output.
const MARKER: &str = "<!-- figure ";

fn main() {
    let figures = [
        ("chain", chain::chain()),
        ("shaft-ratio", charts::shaft_ratio()),
        ("wheel-angles", charts::wheel_angles()),
        ("assist", charts::assist(presets::PRESETS)),
    ];
    let mut out = String::new();
    for (name, svg) in figures {
        out.push_str(&format!("{MARKER}{name} -->\n{svg}"));
    }
    print!("{out}");
}
