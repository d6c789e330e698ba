//! The boost map (DESIGN.md section 9, "Boost map"): the assist torque as a table over the
//! torsion-bar torque and the vehicle speed, from the text of a CSV file to a checked map,
//! and its bilinear lookup.
//!
//! The text is comma-separated; blank lines and lines starting with `#` are skipped. Its
//! first row holds the vehicle speeds (m/s; the first cell is a label or empty, and is
//! ignored), the first column of the rows below it the torsion-bar torques (N.m, from 0
//! up), and the cells the assist torque at the shaft where the assist acts (N.m):
//!
//! ```text
//! T_tb/V, 0,  10,  30
//! 0,      0,  0,   0
//! 2,      6,  3.6, 2
//! 20,     60, 36,  20
//! ```
//!
//! The lookup is bilinear in (`|T_tb|`, `|V|`) and held beyond the table's ends in both
//! directions; the assist law makes it odd in the torque. It is generic over the scalar, so
//! dual numbers carry its exact derivatives (at a breakpoint, the one of the segment the
//! value's direction leads into). Nothing here reads files or knows FMI: the adapter reads
//! the file and hands its text to [`BoostMap::parse`]. The reading of a table over speed
//! (`Grid`) and the lookup's segments are shared with steer-by-wire's ratio map.

use super::scalar::Real;

/// A checked boost map: speeds and torques increasing, at least two of each, the torques
/// from 0, every cell finite, 0 at zero torque and never falling as the torque rises.
#[derive(Debug, Clone, PartialEq)]
pub struct BoostMap {
    /// Vehicle speeds, m/s, from 0 up.
    speeds: Vec<f64>,
    /// Torsion-bar torques, N.m, from 0 up.
    torques: Vec<f64>,
    /// Assist torques, N.m, row by row: `cells[i * speeds.len() + j]` at `torques[i]`, `speeds[j]`.
    cells: Vec<f64>,
    /// Where to start looking for a torque's segment (derived from `torques`).
    torque_grid: TorqueGrid,
    /// Each cell's bilinear patch (derived from `cells`): `patches[i * (speeds.len() - 1) + j]`
    /// between `torques[i..=i + 1]` and `speeds[j..=j + 1]`, the assist
    /// `a + b u + (c + d u) w` at fractions `u` along the torque and `w` along the speed, its
    /// four numbers together for one lookup at every evaluation.
    patches: Vec<[f64; 4]>,
}

/// The bilinear patches of `cells` (row by row over `rows` torques and `n` speeds): for the
/// corners `c00` (torque i, speed j), `c10` (torque i + 1), `c01` (speed j + 1) and `c11`,
/// `[c00, c10 - c00, c01 - c00, c11 - c10 - c01 + c00]`.
fn patches(cells: &[f64], rows: usize, n: usize) -> Vec<[f64; 4]> {
    let cell = |i: usize, j: usize| cells[i * n + j];
    (0..rows - 1)
        .flat_map(|i| (0..n - 1).map(move |j| (i, j)))
        .map(|(i, j)| {
            let (c00, c10, c01, c11) = (cell(i, j), cell(i + 1, j), cell(i, j + 1), cell(i + 1, j + 1));
            [c00, c10 - c00, c01 - c00, c11 - c10 - c01 + c00]
        })
        .collect()
}

/// A uniform grid over the torques, about as fine as their closest pair, that puts the
/// search for a torque's segment next to it: `start[k]` is the segment of the torque `k /
/// per_unit`, from which the segment of any torque in grid cell `k` is a comparison or two
/// away (the assist's lookup runs at every evaluation of the equations, a binary search
/// over the breakpoints took a fifth of it).
#[derive(Debug, Clone, PartialEq)]
struct TorqueGrid {
    per_unit: f64,
    start: Vec<usize>,
    /// `1 / (torques[i + 1] - torques[i])`, for the fraction within segment `i`.
    inverse_widths: Vec<f64>,
}

/// The most cells a [`TorqueGrid`] has (a map with a very close pair of torques gets a
/// coarser grid and walks a little further from its start).
const MOST_GRID_CELLS: usize = 1024;

impl TorqueGrid {
    fn of(torques: &[f64]) -> Self {
        let last = torques.len() - 1;
        let closest = torques.windows(2).map(|pair| pair[1] - pair[0]).fold(f64::INFINITY, f64::min);
        let cells = (torques[last] / closest).ceil().clamp(1.0, MOST_GRID_CELLS as f64);
        let per_unit = cells / torques[last];
        let start = (0..=cells as usize)
            .map(|k| {
                let x = k as f64 / per_unit;
                torques.partition_point(|&b| b <= x).saturating_sub(1).min(last - 1)
            })
            .collect();
        let inverse_widths = torques.windows(2).map(|pair| 1.0 / (pair[1] - pair[0])).collect();
        TorqueGrid { per_unit, start, inverse_widths }
    }
}

/// Why a text is not a boost map, and where: the row and the column as a spreadsheet shows
/// them (counted from 1, every line of the text counted), when one line or cell is at fault.
#[derive(Debug, Clone, PartialEq)]
pub struct MapError {
    pub row: Option<usize>,
    pub column: Option<usize>,
    pub message: String,
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.row, self.column) {
            (Some(row), Some(column)) => write!(f, "row {row}, column {column}: {}", self.message),
            (Some(row), None) => write!(f, "row {row}: {}", self.message),
            _ => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for MapError {}

pub(crate) fn refused<T>(row: Option<usize>, column: Option<usize>, message: String) -> Result<T, MapError> {
    Err(MapError { row, column, message })
}

/// Where a speed falls in a map: the segment between `speeds[index]` and
/// `speeds[index + 1]`, and the weight of the second (0 to 1; held at the ends).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedCell<T = f64> {
    pub index: usize,
    pub weight: T,
}

impl<T: Real> SpeedCell<T> {
    /// The first segment's start: what a law without a map carries.
    pub fn first() -> Self {
        SpeedCell { index: 0, weight: T::from(0.0) }
    }
}

/// One line of the text: its row number and its cells, trimmed.
struct Line<'a> {
    row: usize,
    cells: Vec<&'a str>,
}

/// The cell at `row`, `column` as a finite number.
fn number(cell: &str, row: usize, column: usize, what: &str) -> Result<f64, MapError> {
    match cell.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => refused(Some(row), Some(column), format!("the {what} {x} is not finite")),
        Err(_) if cell.is_empty() => refused(Some(row), Some(column), format!("the {what} is empty, not a number")),
        Err(_) => refused(Some(row), Some(column), format!("the {what} \"{cell}\" is not a number")),
    }
}

/// Checks that `values` (the numbers of one header row or column, each with its row and
/// column) start at 0 or above (`from_zero`: at 0 exactly), increase strictly and are at
/// least two.
fn breakpoints(values: &[(f64, usize, usize)], what: &str, unit: &str, from_zero: bool, whole: Option<usize>) -> Result<(), MapError> {
    if values.len() < 2 {
        return refused(whole, None, format!("the table has {} {what}(s); a map needs at least 2", values.len()));
    }
    let (first, row, column) = values[0];
    if from_zero && first != 0.0 {
        return refused(Some(row), Some(column), format!("the first {what} is {first} {unit}: the {what}s must start at 0"));
    }
    if first < 0.0 {
        return refused(
            Some(row),
            Some(column),
            format!("the {what} {first} {unit} is below 0: the map is read at the speed's magnitude, from 0 up"),
        );
    }
    for pair in values.windows(2) {
        let ((before, ..), (x, row, column)) = (pair[0], pair[1]);
        if !(x > before) {
            return refused(Some(row), Some(column), format!("the {what} {x} {unit} does not increase from {before} {unit}: the {what}s must increase"));
        }
    }
    Ok(())
}

/// What the rows and the cells of a table over speed hold, for its messages: the
/// quantity of the first column with its unit, the quantity of the cells, and how a
/// complete row reads ("a torque and an assist").
pub(crate) struct Layout {
    pub row: &'static str,
    pub row_unit: &'static str,
    pub cell: &'static str,
    pub complete_row: &'static str,
}

/// A table over vehicle speed as the text gives it, its breakpoints checked (speeds from 0
/// up or above, the first column from 0, both increasing, at least two of each) and every
/// cell a finite number; what the cells must obey is the caller's to check.
pub(crate) struct Grid {
    pub speeds: Vec<f64>,
    /// The first column's breakpoints.
    pub rows: Vec<f64>,
    /// Row by row: `cells[i * speeds.len() + j]` at `rows[i]`, `speeds[j]`.
    pub cells: Vec<f64>,
    /// The text's row of each breakpoint of the first column, for the messages.
    pub text_rows: Vec<usize>,
}

impl Grid {
    /// A grid as the CSV text [`Self::parse`] reads back bit for bit: `corner` and the speeds,
    /// then each row's value and its cells (every number in its shortest form that reads back
    /// exactly).
    pub fn to_csv(corner: &str, speeds: &[f64], rows: &[f64], cells: &[f64]) -> String {
        let line = |first: String, values: &[f64]| {
            std::iter::once(first).chain(values.iter().map(|x| format!("{x:?}"))).collect::<Vec<_>>().join(",") + "\n"
        };
        let n = speeds.len();
        let mut text = line(corner.into(), speeds);
        for (i, row) in rows.iter().enumerate() {
            text += &line(format!("{row:?}"), &cells[i * n..(i + 1) * n]);
        }
        text
    }

    /// The grid a CSV text describes (see the module's documentation), or why it is none,
    /// naming the row and the column.
    pub fn parse(text: &str, layout: &Layout) -> Result<Grid, MapError> {
        let mut lines = text.lines().enumerate().filter_map(|(i, line)| {
            let line = line.trim();
            (!line.is_empty() && !line.starts_with('#')).then(|| Line { row: i + 1, cells: line.split(',').map(str::trim).collect() })
        });
        let Some(header) = lines.next() else {
            return refused(None, None, "the table is empty: its first row must hold the vehicle speeds".into());
        };
        let speeds = header.cells[1..]
            .iter()
            .enumerate()
            .map(|(k, cell)| Ok((number(cell, header.row, k + 2, "vehicle speed")?, header.row, k + 2)))
            .collect::<Result<Vec<_>, MapError>>()?;
        breakpoints(&speeds, "vehicle speed", "m/s", false, Some(header.row))?;
        let mut rows = Vec::new();
        let mut cells = Vec::new();
        let mut text_rows = Vec::new();
        for line in lines {
            if line.cells.len() != header.cells.len() {
                return refused(
                    Some(line.row),
                    None,
                    format!(
                        "it has {} cells, the first row (row {}) {}: every row has {} at each speed",
                        line.cells.len(),
                        header.row,
                        header.cells.len(),
                        layout.complete_row
                    ),
                );
            }
            rows.push((number(line.cells[0], line.row, 1, layout.row)?, line.row, 1));
            for (k, cell) in line.cells[1..].iter().enumerate() {
                cells.push(number(cell, line.row, k + 2, layout.cell)?);
            }
            text_rows.push(line.row);
        }
        breakpoints(&rows, layout.row, layout.row_unit, true, None)?;
        Ok(Grid { speeds: speeds.iter().map(|s| s.0).collect(), rows: rows.iter().map(|t| t.0).collect(), cells, text_rows })
    }
}

/// The boost map's layout: torsion-bar torques down the first column, assist torques in the
/// cells.
const BOOST_LAYOUT: Layout = Layout { row: "torque", row_unit: "N.m", cell: "assist torque", complete_row: "a torque and an assist" };

impl BoostMap {
    /// The map a CSV text describes (see the module's documentation), or why it is none,
    /// naming the row and the column.
    pub fn parse(text: &str) -> Result<BoostMap, MapError> {
        let grid = Grid::parse(text, &BOOST_LAYOUT)?;
        let patches = patches(&grid.cells, grid.rows.len(), grid.speeds.len());
        let map = BoostMap { speeds: grid.speeds, torque_grid: TorqueGrid::of(&grid.rows), torques: grid.rows, cells: grid.cells, patches };
        map.check_cells(&grid.text_rows)?;
        Ok(map)
    }

    /// Checks the cells: 0 at zero torque (the map is odd in torque: anything else would be
    /// a jump there), never falling as the torque rises. `rows` are the text's rows of the
    /// torques, for the messages.
    fn check_cells(&self, rows: &[usize]) -> Result<(), MapError> {
        for (j, &speed) in self.speeds.iter().enumerate() {
            let column = Some(j + 2);
            let at_zero = self.cell(0, j);
            if at_zero != 0.0 {
                return refused(
                    Some(rows[0]),
                    column,
                    format!("the assist at zero torque is {at_zero} N.m at {speed} m/s: it must be 0 (the map is odd in torque, anything else jumps at zero)"),
                );
            }
            for i in 1..self.torques.len() {
                let (before, now) = (self.cell(i - 1, j), self.cell(i, j));
                if now < before {
                    return refused(
                        Some(rows[i]),
                        column,
                        format!(
                            "the assist falls from {before} N.m to {now} N.m as the torque rises from {} N.m to {} N.m at {speed} m/s: it must not fall as the torque rises",
                            self.torques[i - 1],
                            self.torques[i]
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

    /// The torsion-bar torques, N.m.
    pub fn torques(&self) -> &[f64] {
        &self.torques
    }

    /// The assist torque at `torques[i]` and `speeds[j]`, N.m.
    #[inline]
    pub fn cell(&self, i: usize, j: usize) -> f64 {
        self.cells[i * self.speeds.len() + j]
    }

    /// Where the speed `V` (m/s, its magnitude is used) falls between the map's speeds.
    #[inline]
    pub fn at_speed<T: Real>(&self, vehicle_speed: T) -> SpeedCell<T> {
        let (index, weight) = segment(&self.speeds, vehicle_speed.abs());
        SpeedCell { index, weight }
    }

    /// The assist torque at torsion-bar torque `torque` (N.m, at or above 0) and speed
    /// `at`: bilinear in the cell, held beyond the table's ends, N.m.
    #[inline]
    pub fn assist<T: Real>(&self, torque: T, at: &SpeedCell<T>) -> T {
        let (i, u) = self.torque_segment(torque);
        let [a, b, c, d] = self.patches[i * (self.speeds.len() - 1) + at.index];
        u * b + a + (u * d + c) * at.weight
    }

    /// [`segment`] of `torque` among the torques, from its place on the grid: the same
    /// segment and fraction, without the binary search.
    #[inline]
    fn torque_segment<T: Real>(&self, torque: T) -> (usize, T) {
        let (t, last) = (&self.torques, self.torques.len() - 1);
        if torque.no_more_than(T::from(t[0])) {
            return (0, T::from(0.0));
        }
        if T::from(t[last]).no_more_than(torque) {
            return (last - 1, T::from(1.0));
        }
        // Strictly inside: the last breakpoint at or below the torque (as `segment` finds it),
        // from the grid's guess either way (a NaN stays in the first segment, as there).
        let x = torque.re();
        let mut i = self.torque_grid.start[((x * self.torque_grid.per_unit) as u32 as usize).min(self.torque_grid.start.len() - 1)];
        while i > 0 && t[i] > x {
            i -= 1;
        }
        while i + 1 < last && t[i + 1] <= x {
            i += 1;
        }
        (i, (torque - t[i]) * self.torque_grid.inverse_widths[i])
    }

    /// The steepest rise of the assist with the torque anywhere in the map (N.m per N.m):
    /// the boost gain that stiffens the torsion bar most, for the step size.
    pub fn steepest_gain(&self) -> f64 {
        let n = self.speeds.len();
        let mut steepest: f64 = 0.0;
        for i in 1..self.torques.len() {
            for j in 0..n {
                steepest = steepest.max((self.cell(i, j) - self.cell(i - 1, j)) / (self.torques[i] - self.torques[i - 1]));
            }
        }
        steepest
    }

    /// The map as a CSV text that [`Self::parse`] reads back into the same map, bit for bit
    /// (every number in its shortest form that reads back exactly).
    pub fn to_csv(&self) -> String {
        Grid::to_csv("T_tb/V", &self.speeds, &self.torques, &self.cells)
    }
}

/// Where `x` falls between `breakpoints` (increasing, at least two): the segment's index
/// and the fraction along it, held at the ends (fraction 0 before the first breakpoint, 1
/// after the last, constants: no derivative there). A tie with a breakpoint takes the
/// segment the value's direction leads into.
#[inline]
pub(crate) fn segment<T: Real>(breakpoints: &[f64], x: T) -> (usize, T) {
    let last = breakpoints.len() - 1;
    if x.no_more_than(T::from(breakpoints[0])) {
        return (0, T::from(0.0));
    }
    if T::from(breakpoints[last]).no_more_than(x) {
        return (last - 1, T::from(1.0));
    }
    let i = breakpoints.partition_point(|&b| b <= x.re()).saturating_sub(1).min(last - 1);
    (i, (x - breakpoints[i]) / (breakpoints[i + 1] - breakpoints[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scalar::Dual64;

    const MAP: &str = "\
# a small map
T_tb/V, 0, 10, 30
0, 0, 0, 0
2, 6, 3.6, 2

20, 60, 36, 20
";

    fn refusal(text: &str) -> MapError {
        BoostMap::parse(text).unwrap_err()
    }

    #[test]
    fn reads_the_layout_skipping_comments_and_blank_lines() {
        let map = BoostMap::parse(MAP).unwrap();
        assert_eq!(map.speeds(), [0.0, 10.0, 30.0]);
        assert_eq!(map.torques(), [0.0, 2.0, 20.0]);
        assert_eq!(map.cell(1, 1), 3.6);
        assert_eq!(map.cell(2, 2), 20.0);
        assert_eq!(map.steepest_gain(), 3.0);
        // Windows line ends and an empty label read the same.
        assert_eq!(BoostMap::parse(&MAP.replace('\n', "\r\n").replace("T_tb/V", "")).unwrap(), map);
    }

    #[test]
    fn bilinear_between_breakpoints_as_computed_by_hand() {
        let map = BoostMap::parse(MAP).unwrap();
        // T = 11 N.m is halfway from 2 to 20; V = 15 m/s a quarter of the way from 10 to 30.
        // At 10 m/s: 3.6 + 0.5 (36 - 3.6) = 19.8; at 30 m/s: 2 + 0.5 (20 - 2) = 11;
        // between: 19.8 + 0.25 (11 - 19.8) = 17.6.
        let value = map.assist(11.0, &map.at_speed(15.0));
        assert!((value - 17.6).abs() < 1e-12, "{value}");
        // T = 1 N.m, V = 5 m/s: at 0 m/s 3, at 10 m/s 1.8, halfway 2.4.
        assert!((map.assist(1.0, &map.at_speed(5.0)) - 2.4).abs() < 1e-12);
        // The speed's magnitude: -15 m/s is 15 m/s.
        assert_eq!(map.assist(11.0, &map.at_speed(-15.0)), value);
    }

    #[test]
    fn held_beyond_the_ends_in_both_directions() {
        let map = BoostMap::parse(MAP).unwrap();
        assert_eq!(map.assist(50.0, &map.at_speed(0.0)), 60.0, "beyond the last torque");
        assert_eq!(map.assist(2.0, &map.at_speed(100.0)), 2.0, "beyond the last speed");
        assert_eq!(map.assist(1e9, &map.at_speed(1e9)), 20.0, "beyond both");
        assert_eq!(map.assist(11.0, &map.at_speed(30.0)), map.assist(11.0, &map.at_speed(31.0)));
        // Held: no derivative beyond the ends, the segment's own inside.
        let dual = |x: f64| Dual64::new(x, 1.0);
        assert_eq!(map.assist(dual(30.0), &map.at_speed(Dual64::from(0.0))).eps, 0.0);
        assert_eq!(map.assist(Dual64::from(1.0), &map.at_speed(dual(40.0))).eps, 0.0);
        let inside = map.assist(dual(1.0), &map.at_speed(Dual64::from(0.0)));
        assert!((inside.eps - 3.0).abs() < 1e-12, "the slope of the first segment: {}", inside.eps);
        let along_speed = map.assist(Dual64::from(2.0), &map.at_speed(dual(20.0)));
        assert!((along_speed.eps - (2.0 - 3.6) / 20.0).abs() < 1e-15, "{}", along_speed.eps);
    }

    /// The grid finds the segment `segment` finds, and the same fraction within rounding (the
    /// grid multiplies by the segment's inverse width where `segment` divides by the width):
    /// at every breakpoint, next to it either way and between, in the featured preset's map
    /// and in one with a very close pair of torques (a coarse grid), dual numbers too.
    #[test]
    fn the_grid_finds_the_segments_the_search_does() {
        let column_eps = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/resources/boost/column-eps.csv")).unwrap();
        let close = "v,0,10\n0,0,0\n1e-9,1,1\n0.3,2,2\n7,3,3\n7.000000001,4,4\n1000,5,5\n";
        for text in [MAP, &column_eps[..], close] {
            let map = BoostMap::parse(text).unwrap();
            let mut xs = vec![f64::NAN, -1.0, 0.0, 1e300];
            for &b in map.torques() {
                // The neighbours of a breakpoint (all are at or above 0).
                let (up, down) = (f64::from_bits(b.to_bits() + 1), f64::from_bits(b.to_bits().saturating_sub(1)));
                xs.extend([b, up, down, b * 1.001, b * 0.999, b + 1e-3]);
            }
            for w in map.torques().windows(2) {
                xs.extend((1..20).map(|k| w[0] + (w[1] - w[0]) * k as f64 / 20.0));
            }
            for x in xs {
                let (i, u) = map.torque_segment(x);
                let (j, v) = segment(map.torques(), x);
                let near = |a: f64, b: f64| a == b || (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs());
                assert!(i == j && (near(u, v) || u.is_nan() && v.is_nan()), "{x:e}: ({i}, {u:e}) vs ({j}, {v:e})");
                let (i, u) = map.torque_segment(Dual64::new(x, -1.0));
                let (j, v) = segment(map.torques(), Dual64::new(x, -1.0));
                assert!(i == j && (near(u.re, v.re) || u.re.is_nan() && v.re.is_nan()) && near(u.eps, v.eps), "{x:e} dual");
            }
        }
    }

    #[test]
    fn the_csv_reads_back_bit_for_bit() {
        let map = BoostMap::parse("x,0,0.1,1e300\n0,0,0,0\n1e-7,0.3,1e-300,5\n3,0.30000000000000004,1,5\n").unwrap();
        assert_eq!(BoostMap::parse(&map.to_csv()).unwrap(), map);
    }

    #[test]
    fn refusals_name_row_column_and_cause() {
        let cases: [(&str, (Option<usize>, Option<usize>), &str); 14] = [
            ("", (None, None), "empty"),
            ("v,0\n0,0\n1,1\n", (Some(1), None), "1 vehicle speed(s); a map needs at least 2"),
            ("v,0,10\n0,0,0\n", (None, None), "1 torque(s); a map needs at least 2"),
            ("v,0,ten\n0,0,0\n1,1,1\n", (Some(1), Some(3)), "\"ten\" is not a number"),
            ("v,0,10\n0,0,0\n1,1,x1\n", (Some(3), Some(3)), "\"x1\" is not a number"),
            ("v,0,10\n0,0,0\n1,,1\n", (Some(3), Some(2)), "empty"),
            ("v,0,10\n0,0,0\n1,1,inf\n", (Some(3), Some(3)), "not finite"),
            ("v,0,NaN\n0,0,0\n1,1,1\n", (Some(1), Some(3)), "not finite"),
            ("v,0,10,10\n0,0,0,0\n1,1,1,1\n", (Some(1), Some(4)), "vehicle speed 10 m/s does not increase from 10 m/s"),
            ("v,-5,10\n0,0,0\n1,1,1\n", (Some(1), Some(2)), "below 0"),
            ("v,0,10\n0.5,0,0\n1,1,1\n", (Some(2), Some(1)), "the first torque is 0.5 N.m: the torques must start at 0"),
            ("v,0,10\n0,0,0\n2,1,1\n\n# c\n1,2,2\n", (Some(6), Some(1)), "torque 1 N.m does not increase from 2 N.m"),
            ("v,0,10\n0,0,0\n2,4,1\n4,5,0.5\n", (Some(4), Some(3)), "falls from 1 N.m to 0.5 N.m as the torque rises from 2 N.m to 4 N.m at 10 m/s"),
            ("v,0,10\n0,0,0.5\n2,4,1\n", (Some(2), Some(3)), "at zero torque is 0.5 N.m"),
        ];
        for (text, (row, column), needle) in cases {
            let e = refusal(text);
            assert_eq!((e.row, e.column), (row, column), "{text:?}: {e}");
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
        let ragged = refusal("v,0,10\n0,0,0\n1,1\n");
        assert_eq!(ragged.to_string(), "row 3: it has 2 cells, the first row (row 1) 3: every row has a torque and an assist at each speed");
        assert!(refusal("v,0,1\n0,0,0\n1,1,zz\n").to_string().starts_with("row 3, column 3: "));
    }
}
