//! Tables of smooth functions of one variable: piecewise polynomials on cells of graded
//! width, each the Chebyshev interpolant of the function on its cell, verified against the
//! function when the table is built.
//!
//! Why: the position-only kinematics (the Cardan joints' correction and ratio at a
//! steering-wheel angle, the linkage's rates and the rack's inertia at a rack position)
//! cost a `sin_cos`, square roots and divisions per evaluation, and RK4 evaluates them four
//! times per internal step, each waiting on the last. On a cell narrow enough that the
//! function is nearly a polynomial there, a polynomial of degree [`DEGREE`] gives the same
//! values to far below their rounding in the equations (the tolerance each table is built
//! to), with multiplications and additions only.
//!
//! How the tolerance is kept: on each cell the function is sampled at the `DEGREE + 1`
//! Chebyshev points, whose interpolant converges geometrically for a function analytic
//! near the cell. A cell is accepted when its interpolant meets the tolerance at its centre
//! and its edges, where the first terms it leaves out (`T_8` and `T_9` of the Chebyshev
//! series) are largest, and its last Chebyshev coefficient, which bounds what the next
//! degrees would add, is below it too. A cell that misses is split in halves, and so on
//! down to a finest width (and at most [`MAX_CELLS`] cells), so the cells are narrow only
//! where the function needs it (the linkage near the ends of the travel); a cell that still
//! misses, or where the function is not finite, is left out, and the caller evaluates the
//! function itself there. Tables are built from the values
//! of the function alone, so they are refreshed by building them again whenever what the
//! function depends on changes (the steering system builds its tables from its
//! parameters).
//!
//! Each cell's polynomial is centred on the cell (`v = 0` at its centre) and its constant
//! term is the function's value there, exactly: a table centred on a point where the
//! function is zero (straight ahead) gives exactly zero there.

use std::sync::{Arc, Mutex, OnceLock, PoisonError, TryLockError};

/// Degree of the polynomial on each cell.
pub const DEGREE: usize = 7;
const COEFFICIENTS: usize = DEGREE + 1;

/// The polynomials of `K` functions on one cell, in the local variable `v` in [-1/2, 1/2]:
/// `cell[m][i]` multiplies `v^m` in function `i` (power by power, so that the `K`
/// functions are evaluated side by side, two to an SSE2 instruction).
type Cell<const K: usize> = [[f64; K]; COEFFICIENTS];

/// `K` functions of one variable `x` tabulated in cells of graded width. The cells are
/// those of a coarse grid of width `w` centred on `origin + k w`, split where a cell
/// misses its tolerance, down to a finest width `w / 2^depth`; a fine grid of that width
/// maps each point to its cell in one step. A periodic table repeats every `period`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table<const K: usize> {
    origin: f64,
    /// Fine cells per unit of `x`: fine cell `j` spans `t = (x - origin) * fine_per_unit`
    /// in `[j, j + 1)`.
    fine_per_unit: f64,
    /// The fine cell of `map[0]`.
    first: i64,
    /// All ones, or (periodic) the number of fine cells per period less one, a power of
    /// two less one: a fine index modulo the period is a mask, negative ones too.
    mask: usize,
    /// The cell of each fine cell; [`LEFT_OUT`] where the tolerance could not be met.
    map: Vec<u32>,
    cells: Vec<Placed<K>>,
}

/// A cell's polynomials and where it lies on the fine grid.
#[derive(Debug, Clone, PartialEq)]
struct Placed<const K: usize> {
    /// Its first fine cell, as an index of the map.
    first: usize,
    /// Half its width and the inverse of its width, in fine cells.
    half_width: f64,
    inverse_width: f64,
    polynomials: Cell<K>,
}

const LEFT_OUT: u32 = u32::MAX;

/// Adding this rounds a number of magnitude below 2^51 to an integer (in the current
/// rounding mode, to nearest) and leaves that integer in the low bits of the sum.
const ROUND: f64 = 6755399441055744.0; // 1.5 * 2^52
/// Beyond this many fine cells from the origin the rounding would not be exact.
const FARTHEST_CELL: f64 = 1125899906842624.0; // 2^50

/// `floor(t)` and `t - floor(t)` (in [0, 1]; at an integer `t` either neighbour), for
/// `|t|` below [`FARTHEST_CELL`]: rounding by the magic constant, two additions and no
/// conversion or libm call.
#[inline]
fn split_floor(t: f64) -> (i64, f64) {
    let shifted = (t - 0.5) + ROUND;
    let j = shifted.to_bits() as i64 - ROUND.to_bits() as i64;
    (j, t - j as f64)
}

/// The Chebyshev points of the first kind on [-1/2, 1/2] and the transform from the values
/// there to the interpolant's Chebyshev coefficients in `u = 2 v`: computed once.
struct Chebyshev {
    nodes: [f64; COEFFICIENTS],
    transform: [[f64; COEFFICIENTS]; COEFFICIENTS],
}

fn chebyshev() -> &'static Chebyshev {
    static CHEBYSHEV: OnceLock<Chebyshev> = OnceLock::new();
    CHEBYSHEV.get_or_init(|| {
        let n = COEFFICIENTS as f64;
        let angle = |m: usize, j: usize| std::f64::consts::PI * m as f64 * (j as f64 + 0.5) / n;
        Chebyshev {
            nodes: std::array::from_fn(|j| 0.5 * angle(1, j).cos()),
            transform: std::array::from_fn(|m| std::array::from_fn(|j| angle(m, j).cos() * if m == 0 { 1.0 } else { 2.0 } / n)),
        }
    })
}

/// The interpolant through `values` at the Chebyshev points, as Chebyshev coefficients.
fn chebyshev_coefficients(values: &[f64; COEFFICIENTS]) -> [f64; COEFFICIENTS] {
    chebyshev().transform.map(|row| row.iter().zip(values).map(|(t, f)| t * f).sum())
}

/// The Chebyshev series `sum c_m T_m(u)` as a polynomial in `v = u / 2`.
fn monomial_in_v(c: &[f64; COEFFICIENTS]) -> [f64; COEFFICIENTS] {
    // Monomial coefficients of T_m(u) by T_{m+1} = 2 u T_m - T_{m-1}.
    let mut previous = [0.0; COEFFICIENTS];
    let mut current = [0.0; COEFFICIENTS];
    previous[0] = 1.0; // T_0
    current[1] = 1.0; // T_1
    let mut in_u = [0.0; COEFFICIENTS];
    in_u[0] += c[0];
    in_u[1] += c[1];
    for &c_m in &c[2..] {
        let mut next = [0.0; COEFFICIENTS];
        for p in 0..COEFFICIENTS {
            next[p] = if p > 0 { 2.0 * current[p - 1] } else { 0.0 } - previous[p];
        }
        for p in 0..COEFFICIENTS {
            in_u[p] += c_m * next[p];
        }
        previous = current;
        current = next;
    }
    // u^p = 2^p v^p.
    std::array::from_fn(|p| in_u[p] * f64::from(1u32 << p))
}

/// `sum a_m[i] v^m` for each of the `K` functions by Estrin's scheme: the same products as
/// Horner's but in a shallower tree, so the evaluation waits on three multiply-adds
/// instead of seven.
#[inline(always)]
fn polynomials<const K: usize>(a: &Cell<K>, v: f64) -> [f64; K] {
    let v2 = v * v;
    let v4 = v2 * v2;
    std::array::from_fn(|i| {
        let low = (a[0][i] + a[1][i] * v) + (a[2][i] + a[3][i] * v) * v2;
        let high = (a[4][i] + a[5][i] * v) + (a[6][i] + a[7][i] * v) * v2;
        low + high * v4
    })
}

/// One function's polynomial `sum a_m v^m` ([`polynomials`] of it alone).
fn polynomial(a: &[f64; COEFFICIENTS], v: f64) -> f64 {
    polynomials(&a.map(|c| [c]), v)[0]
}

/// How one cell was fitted: its polynomials, or not (missing its tolerance, or where the
/// function is not finite).
enum CellFit<const K: usize> {
    Met(Cell<K>),
    Missed,
}

/// One cell of `K` functions centred on `centre` with width `width`, checked at the cell's
/// centre and edges against `tolerance` (per function, absolute), and by its last
/// coefficient, which says whether the degree resolves the function there.
fn fit_cell<const K: usize>(centre: f64, width: f64, f: &impl Fn(f64) -> [f64; K], tolerance: &[f64; K]) -> CellFit<K> {
    let samples: [[f64; K]; COEFFICIENTS] = chebyshev().nodes.map(|v| f(centre + v * width));
    let checks = [0.0, -0.5, 0.5].map(|v| (v, f(centre + v * width)));
    let mut cell = [[0.0; K]; COEFFICIENTS];
    for i in 0..K {
        let c = chebyshev_coefficients(&std::array::from_fn(|j| samples[j][i]));
        let a = monomial_in_v(&c);
        if !(a.iter().chain(checks.iter().map(|(_, exact)| &exact[i])).all(|x| x.is_finite())) {
            return CellFit::Missed;
        }
        let error = checks.iter().map(|(v, exact)| (polynomial(&a, *v) - exact[i]).abs()).fold(c[DEGREE].abs(), f64::max);
        if !(error <= tolerance[i]) {
            return CellFit::Missed;
        }
        for (m, coefficient) in a.into_iter().enumerate() {
            cell[m][i] = coefficient;
        }
        // The value at the centre exactly (it moves the interpolant by less than the
        // tolerance checked there).
        cell[0][i] = checks[0].1[i];
    }
    CellFit::Met(cell)
}

/// The most cells a table may have (a table of four functions then takes about 270 kB).
pub const MAX_CELLS: usize = 1024;

/// Builds the cells of a [`Table`] by splitting the coarse ones.
struct Builder<'a, const K: usize, F> {
    table: Table<K>,
    fine_width: f64,
    f: &'a F,
    tolerance: &'a [f64; K],
}

impl<const K: usize, F: Fn(f64) -> [f64; K]> Builder<'_, K, F> {
    fn map_index(&self, j: i64) -> usize {
        (j.wrapping_sub(self.table.first) as usize) & self.table.mask
    }

    /// The cell of fine cells `lo .. lo + n`, split in halves while it misses (in a
    /// quarter, a centred half and a quarter when it is centred on the origin, so that
    /// the origin stays a cell's centre), down to one fine cell.
    fn place(&mut self, lo: i64, n: i64) {
        let centred = lo + n / 2 == 0;
        let centre = self.table.origin + (lo as f64 + 0.5 * n as f64) * self.fine_width;
        match fit_cell(centre, n as f64 * self.fine_width, self.f, self.tolerance) {
            CellFit::Met(polynomials) => {
                let id = self.table.cells.len() as u32;
                let first = self.map_index(lo);
                self.table.cells.push(Placed { first, half_width: 0.5 * n as f64, inverse_width: 1.0 / n as f64, polynomials });
                for j in lo..lo + n {
                    let index = self.map_index(j);
                    self.table.map[index] = id;
                }
            }
            CellFit::Missed if self.table.cells.len() < MAX_CELLS && n >= if centred { 4 } else { 2 } => {
                if centred {
                    self.place(lo, n / 4);
                    self.place(lo + n / 4, n / 2);
                    self.place(lo + 3 * n / 4, n / 4);
                } else {
                    self.place(lo, n / 2);
                    self.place(lo + n / 2, n / 2);
                }
            }
            CellFit::Missed => {}
        }
    }
}

impl<const K: usize> Table<K> {
    /// `f` on `[low, high]`, in coarse cells of width `width` centred on `origin + k w`,
    /// each split down to `width / 2^depth` where it misses `tolerance` (per function,
    /// absolute); cells that miss at the finest width, or where `f` is not finite, are left
    /// out. None when not one cell is kept. `depth` is at least 1 (the fine grid then has a
    /// boundary at the centre of each coarse cell).
    pub fn fit(origin: f64, (low, high): (f64, f64), width: f64, depth: u32, f: impl Fn(f64) -> [f64; K], tolerance: [f64; K]) -> Option<Self> {
        assert!(depth >= 1, "a table has at least two fine cells per coarse cell");
        let n = 1i64 << depth;
        let coarse = |x: f64| split_floor((x - origin) / width + 0.5).0;
        let (first, last) = (coarse(low), coarse(high));
        let fine = usize::try_from(last - first + 1).ok()?.checked_mul(n as usize)?;
        if !(fine > 0 && fine <= MAX_CELLS << depth) {
            return None;
        }
        let table = Table { origin, fine_per_unit: n as f64 / width, first: first * n - n / 2, mask: usize::MAX, map: vec![LEFT_OUT; fine], cells: Vec::new() };
        Self::build(table, width, depth, (first..=last).map(|k| k * n - n / 2), f, tolerance)
    }

    /// `f` of period `period`, in `cells` coarse cells (a power of two) the first centred on
    /// `origin`, split as [`Self::fit`] does.
    pub fn fit_periodic(origin: f64, period: f64, cells: usize, depth: u32, f: impl Fn(f64) -> [f64; K], tolerance: [f64; K]) -> Option<Self> {
        assert!(cells.is_power_of_two() && cells <= MAX_CELLS && depth >= 1, "a periodic table has a power of two of cells");
        let n = 1i64 << depth;
        let fine = cells << depth;
        let table = Table { origin, fine_per_unit: fine as f64 / period, first: 0, mask: fine - 1, map: vec![LEFT_OUT; fine], cells: Vec::new() };
        Self::build(table, period / cells as f64, depth, (0..cells as i64).map(|k| k * n - n / 2), f, tolerance)
    }

    fn build(table: Table<K>, width: f64, depth: u32, coarse: impl Iterator<Item = i64>, f: impl Fn(f64) -> [f64; K], tolerance: [f64; K]) -> Option<Self> {
        let mut builder = Builder { table, fine_width: width / (1u64 << depth) as f64, f: &f, tolerance: &tolerance };
        for lo in coarse {
            builder.place(lo, 1 << depth);
        }
        let table = builder.table;
        (!table.cells.is_empty()).then_some(table)
    }

    /// The `K` functions at `x`, or None outside the table or in a cell left out.
    #[inline(always)]
    pub fn at(&self, x: f64) -> Option<[f64; K]> {
        let t = (x - self.origin) * self.fine_per_unit;
        if !(t.abs() < FARTHEST_CELL) {
            return None; // also a NaN
        }
        let (j, fraction) = split_floor(t);
        let index = (j.wrapping_sub(self.first) as usize) & self.mask;
        let cell = self.cells.get(*self.map.get(index)? as usize)?;
        // The place in the cell, v in [-1/2, 1/2]: exactly 0 at the origin.
        // (Through i64, which converts in one instruction where usize takes five: the same
        // value, a count of fine cells far below 2^53.)
        let within = ((index.wrapping_sub(cell.first) & self.mask) as i64) as f64;
        let v = (fraction + (within - cell.half_width)) * cell.inverse_width;
        Some(polynomials(&cell.polynomials, v))
    }

    /// The number of cells, and the fraction of the fine grid left out.
    pub fn size(&self) -> (usize, f64) {
        (self.cells.len(), self.map.iter().filter(|&&id| id == LEFT_OUT).count() as f64 / self.map.len() as f64)
    }

    /// The width of the narrowest and of the widest cell.
    pub fn widths(&self) -> (f64, f64) {
        let fine = 1.0 / self.fine_per_unit;
        self.cells.iter().map(|c| 2.0 * c.half_width * fine).fold((f64::INFINITY, 0.0), |(a, b), w| (a.min(w), b.max(w)))
    }
}

/// The last few values built from their keys, kept to be handed out again: for tables,
/// which are a function of what they are built from and too dear to build per use.
/// Shared between threads; a value is built outside the lock.
pub struct Shelf<Key, Value> {
    entries: Mutex<Vec<(Key, Arc<Value>)>>,
}

/// How many values a [`Shelf`] keeps.
const SHELF_ENTRIES: usize = 8;

impl<Key: PartialEq, Value> Shelf<Key, Value> {
    pub const fn new() -> Self {
        Shelf { entries: Mutex::new(Vec::new()) }
    }

    /// Drops every value kept (those still in use live on with their users). Never waits:
    /// while another thread holds the shelf it is left as it is (at process exit that
    /// thread may never let go).
    pub fn clear(&self) {
        let entries = match self.entries.try_lock() {
            Ok(entries) => Some(entries),
            Err(TryLockError::Poisoned(poisoned)) => Some(poisoned.into_inner()),
            Err(TryLockError::WouldBlock) => None,
        };
        if let Some(mut entries) = entries {
            *entries = Vec::new();
        }
    }

    /// The value kept for `key`, or the one `build` makes (then kept, the oldest dropped).
    pub fn get_or_build(&self, key: Key, build: impl FnOnce() -> Value) -> Arc<Value> {
        // The entries are valid whatever a panicking holder did, so a poisoned lock is used.
        let lock = || self.entries.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, value)) = lock().iter().find(|(k, _)| *k == key) {
            return Arc::clone(value);
        }
        let value = Arc::new(build());
        let mut entries = lock();
        entries.insert(0, (key, Arc::clone(&value)));
        entries.truncate(SHELF_ENTRIES);
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The largest error of `table` against `f` at `n` points across `[low, high]`, off the
    /// nodes and the checked points.
    fn worst<const K: usize>(table: &Table<K>, f: impl Fn(f64) -> [f64; K], low: f64, high: f64, n: usize) -> [f64; K] {
        let mut worst = [0.0f64; K];
        for j in 0..n {
            let x = low + (high - low) * (j as f64 + 0.37) / n as f64;
            let (got, exact) = (table.at(x).expect("inside the table"), f(x));
            for i in 0..K {
                worst[i] = worst[i].max((got[i] - exact[i]).abs());
            }
        }
        worst
    }

    #[test]
    fn a_smooth_function_is_met_to_its_tolerance_between_the_checked_points() {
        let f = |x: f64| [x.sin(), (0.3 * x).exp()];
        let table = Table::fit(0.0, (-2.0, 3.0), 0.5, 6, f, [1e-14, 1e-14]).expect("converges");
        let err = worst(&table, f, -2.0, 3.0, 20_011);
        assert!(err[0] <= 1e-14 && err[1] <= 1e-14, "errors {err:?}, {:?} cells", table.size());
        assert_eq!(table.size().1, 0.0);
    }

    #[test]
    fn the_error_falls_with_the_eighth_power_of_the_width_and_a_tighter_tolerance_splits_cells() {
        // Interpolation error of degree 7 scales as width^8: halving the cells divides it by
        // about 256.
        let f = |x: f64| [(2.0 * x).sin()];
        let wide = Table::fit(0.0, (0.0, 1.0), 0.4, 1, f, [1.0]).unwrap();
        let narrow = Table::fit(0.0, (0.0, 1.0), 0.2, 1, f, [1.0]).unwrap();
        let ratio = worst(&wide, f, 0.0, 1.0, 5001)[0] / worst(&narrow, f, 0.0, 1.0, 5001)[0];
        assert!((150.0..400.0).contains(&ratio), "error ratio {ratio}");
        let tight = Table::fit(0.0, (0.0, 1.0), 0.4, 4, f, [1e-14]).unwrap();
        assert!(tight.widths().1 < 0.4 && tight.size().1 == 0.0);
    }

    #[test]
    fn the_value_at_the_origin_and_at_a_cell_centre_is_the_function_s_exactly() {
        let f = |x: f64| [x.sin() + 0.1 * x * x + 0.3];
        for (depth, tolerance) in [(1, 1.0), (5, 1e-14)] {
            let table = Table::fit(0.0, (-1.0, 1.0), 0.5, depth, f, [tolerance]).unwrap();
            assert_eq!(table.at(0.0).unwrap()[0], f(0.0)[0], "depth {depth}");
        }
        let table = Table::fit(0.0, (-1.0, 1.0), 0.25, 1, f, [1.0]).unwrap();
        assert_eq!(table.at(0.75).unwrap()[0], f(0.75)[0]);
    }

    #[test]
    fn near_a_singularity_cells_are_split_and_next_to_it_left_out() {
        // 1 / (x - 1.002) cannot be met next to x = 1.002 even in the finest cells: those are
        // left out, the others kept, and far from it the cells stay wide.
        let f = |x: f64| [1.0 / (x - 1.002)];
        let table = Table::fit(0.0, (0.0, 1.0), 0.25, 6, f, [1e-14]).unwrap();
        let (cells, left_out) = table.size();
        let (narrowest, widest) = table.widths();
        assert!(left_out > 0.0 && left_out < 0.3 && cells < 200, "{cells} cells, {left_out} of the range left out");
        assert!(narrowest <= 0.25 / 32.0 && widest >= 8.0 * narrowest, "widths {narrowest} to {widest}");
        assert!(table.at(1.0).is_none());
        assert!(table.at(0.1).is_some());
        assert!(table.at(-1.0).is_none() && table.at(2.0).is_none() && table.at(f64::NAN).is_none() && table.at(f64::INFINITY).is_none());
        let err = worst(&table, f, 0.0, 0.5, 10_007);
        assert!(err[0] <= 1e-14 * 1000.0, "error {err:?}");
    }

    #[test]
    fn beyond_where_the_function_exists_the_cells_are_left_out() {
        let f = |x: f64| [(1.1 - x).sqrt()];
        let table = Table::fit(0.0, (0.0, 1.2), 1.0 / 16.0, 6, f, [1e-14]).unwrap();
        assert!(table.at(1.15).is_none() && table.at(1.05).is_some());
        assert!(worst(&table, f, 0.0, 1.05, 10_007)[0] <= 1e-14);
    }

    #[test]
    fn a_periodic_table_repeats_over_many_periods_both_ways() {
        let f = |x: f64| [(2.0 * x).sin() * 0.2, 1.0 + 0.1 * (2.0 * x).cos()];
        let table = Table::fit_periodic(0.3, PI, 16, 4, f, [1e-14, 1e-14]).unwrap();
        let err = worst(&table, f, -40.0, 40.0, 100_003);
        // Far from the origin the reduction to one period rounds by |x| 1e-16.
        assert!(err[0] <= 1e-14 && err[1] <= 1e-14, "errors {err:?}");
        assert_eq!(table.at(0.3).unwrap()[0], f(0.3)[0]);
    }

    #[test]
    fn chebyshev_to_monomials_reproduces_the_polynomial() {
        // c = T_7 alone: 64 u^7 - 112 u^5 + 56 u^3 - 7 u, with u = 2 v.
        let mut c = [0.0; COEFFICIENTS];
        c[7] = 1.0;
        let a = monomial_in_v(&c);
        for v in [-0.5, -0.2, 0.1, 0.45] {
            let u: f64 = 2.0 * v;
            let t7 = 64.0 * u.powi(7) - 112.0 * u.powi(5) + 56.0 * u.powi(3) - 7.0 * u;
            assert!((polynomial(&a, v) - t7).abs() < 1e-13);
        }
    }

    #[test]
    fn a_shelf_hands_out_what_it_built_for_the_same_key() {
        let shelf: Shelf<u32, f64> = Shelf::new();
        let a = shelf.get_or_build(1, || 1.5);
        let b = shelf.get_or_build(1, || unreachable!("kept"));
        assert!(Arc::ptr_eq(&a, &b));
        for k in 2..20 {
            shelf.get_or_build(k, || k as f64);
        }
        assert_eq!(*shelf.get_or_build(1, || 2.5), 2.5, "the oldest is dropped");
        shelf.clear();
        assert_eq!(*shelf.get_or_build(1, || 3.5), 3.5, "cleared");
        assert_eq!(*a, 1.5, "a value in use lives on");
    }
}
