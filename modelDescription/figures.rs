// The documentation page's figures, drawn by the crate's own program
// (src/bin/documentation_figures) so that every curve is the physics core's own numbers:
// build.rs builds it in the nested target directory, beside the FMU's library (the crate is
// already compiled there, so this costs a link), runs it, and hands the SVG documents it
// prints to documentation.rs, which inlines them. Used by build.rs.

use std::path::Path;
use std::process::Command;

/// The program's name, and the line that opens each figure in what it prints.
const PROGRAM: &str = "documentation_figures";
const MARKER: &str = "<!-- figure ";

/// The figures as (name, SVG document), in the order the program prints them. `nested` is
/// a `cargo build` of this crate in `target_dir` (see build.rs).
pub fn draw(mut nested: Command, target_dir: &Path) -> Vec<(String, String)> {
    let status = nested
        .args(["--bin", PROGRAM])
        .status()
        .unwrap_or_else(|e| panic!("while drawing the documentation's figures: could not run the nested `cargo build --bin {PROGRAM}`: {e}"));
    assert!(status.success(), "while drawing the documentation's figures: the nested `cargo build --bin {PROGRAM}` failed");
    let program = target_dir.join("release").join(format!("{PROGRAM}{}", std::env::consts::EXE_SUFFIX));
    let output = Command::new(&program)
        .output()
        .unwrap_or_else(|e| panic!("while drawing the documentation's figures: could not run {}: {e}", program.display()));
    assert!(
        output.status.success(),
        "while drawing the documentation's figures: {} failed: {}",
        program.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8(output.stdout).expect("the figures are UTF-8");
    text.split(MARKER)
        .skip(1)
        .map(|figure| {
            let (name, svg) = figure.split_once(" -->\n").expect("a figure's marker line");
            (name.to_string(), svg.to_string())
        })
        .collect()
}
