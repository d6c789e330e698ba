//! Line charts on the SVG writer: a figure with a title and a subtitle holds one or more
//! panels, each with two axes with labels (units in them), ticks and a light grid, curves
//! with a legend, and reference lines with labels.
//!
//! Each chart carries its heading and its axes' mapping as data on the group of its curves
//! (`data-title`, `data-x-axis="min max left right"`, `data-y-axis="min max bottom top"`, the
//! data range and the pixels it spans), and each curve its name (`data-series`), so that a test can
//! read the plotted values back from the pixels and compare them with an independent truth.

use super::svg::{escape, px, Anchor, Canvas, Font, Stroke};

/// One axis: its label (with the unit), its range and where its ticks are.
#[derive(Debug, Clone)]
pub struct Axis {
    pub label: String,
    pub min: f64,
    pub max: f64,
    pub ticks: Vec<f64>,
}

/// A step of 1, 2, 2.5 or 5 times a power of ten near `span / count`.
fn nice_step(span: f64, count: f64) -> f64 {
    let raw = span / count;
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0].into_iter().map(|m| m * power).find(|s| *s >= raw).unwrap_or(10.0 * power)
}

impl Axis {
    /// An axis over `min..max` with ticks every `step` from `min`.
    pub fn stepped(label: &str, min: f64, max: f64, step: f64) -> Self {
        let count = ((max - min) / step + 1e-9).floor() as i64;
        let ticks = (0..=count).map(|k| min + k as f64 * step).collect();
        Axis { label: label.into(), min, max, ticks }
    }

    /// An axis that holds `low..high`, widened to whole ticks of a round step (about
    /// `count` of them).
    pub fn fitted(label: &str, low: f64, high: f64, count: f64) -> Self {
        let (low, high) = if high > low { (low, high) } else { (low - 1.0, high + 1.0) };
        let step = nice_step(high - low, count);
        let (min, max) = ((low / step + 1e-9).floor() * step, (high / step - 1e-9).ceil() * step);
        Self::stepped(label, min, max, step)
    }

    /// The decimals that write every tick exactly.
    fn decimals(&self) -> usize {
        (0..6).find(|&d| self.ticks.iter().all(|t| ((t * 10f64.powi(d as i32)).round() - t * 10f64.powi(d as i32)).abs() < 1e-6)).unwrap_or(6)
    }

    fn tick_label(&self, value: f64, decimals: usize) -> String {
        let text = format!("{value:.decimals$}");
        // A minus sign, not a hyphen; no "-0".
        if value.abs() < 1e-12 * (self.max - self.min).abs() { format!("{:.decimals$}", 0.0) } else { text.replace('-', "\u{2212}") }
    }
}

/// A curve: its legend entry and its points in data units.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub stroke: Stroke,
}

/// A horizontal (at a y value) or vertical (at an x value) line across the chart, labelled.
#[derive(Debug, Clone)]
pub struct Reference {
    pub vertical: bool,
    pub at: f64,
    pub label: String,
    pub stroke: Stroke,
}

/// The upper corner the legend sits in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Corner {
    TopLeft,
    TopRight,
}

/// One chart: a panel of a [`Figure`], with its own heading ("" for none).
#[derive(Debug, Clone)]
pub struct Plot {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub references: Vec<Reference>,
    pub legend: Corner,
    pub size: (f64, f64),
}

/// A figure: a title and a subtitle over panels laid out in rows of `columns`, each panel
/// the size of the first.
#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub subtitle: String,
    pub panels: Vec<Plot>,
    pub columns: usize,
}

const HEADER: f64 = 46.0;
const MARGIN_LEFT: f64 = 66.0;
const MARGIN_RIGHT: f64 = 18.0;
const MARGIN_BOTTOM: f64 = 50.0;
const GRID: Stroke = Stroke::solid("#e4e4e4", 1.0);
const FRAME: Stroke = Stroke::solid("#444", 1.0);
/// About the width of one character of 12-px text, px: to size the legend's box.
const CHAR_WIDTH: f64 = 6.4;

impl Plot {
    /// The chart's drawing area: left, top, right, bottom, px.
    fn area(&self) -> (f64, f64, f64, f64) {
        let top = if self.title.is_empty() { 10.0 } else { 30.0 };
        (MARGIN_LEFT, top, self.size.0 - MARGIN_RIGHT, self.size.1 - MARGIN_BOTTOM)
    }

    fn to_px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (left, top, right, bottom) = self.area();
        (
            left + (x - self.x.min) / (self.x.max - self.x.min) * (right - left),
            bottom - (y - self.y.min) / (self.y.max - self.y.min) * (bottom - top),
        )
    }

    /// Draws the chart on `c` with its top left corner at the origin.
    fn draw(&self, c: &mut Canvas) {
        let (left, top, right, bottom) = self.area();
        if !self.title.is_empty() {
            c.text(((left + right) / 2.0, 18.0), &self.title, Font::new(13.0, Anchor::Middle).bold());
        }
        self.axes(c);
        for r in &self.references {
            let (a, b) = if r.vertical {
                (self.to_px((r.at, self.y.min)), self.to_px((r.at, self.y.max)))
            } else {
                (self.to_px((self.x.min, r.at)), self.to_px((self.x.max, r.at)))
            };
            c.line(a, b, r.stroke);
            let (position, font) = if r.vertical {
                ((b.0 - 6.0, b.1 + 4.0), Font::new(11.0, Anchor::End).colour("#444").rotated(-90.0))
            } else {
                ((a.0 + 6.0, a.1 - 4.0), Font::new(11.0, Anchor::Start).colour("#444"))
            };
            c.text(position, &r.label, font);
        }
        c.raw(&format!(
            "<g data-title=\"{}\" data-x-axis=\"{:?} {:?} {} {}\" data-y-axis=\"{:?} {:?} {} {}\">",
            escape(&self.title),
            self.x.min,
            self.x.max,
            px(left),
            px(right),
            self.y.min,
            self.y.max,
            px(bottom),
            px(top)
        ));
        for s in &self.series {
            let points: Vec<(f64, f64)> = s.points.iter().map(|p| self.to_px(*p)).collect();
            c.polyline(&points, s.stroke, &format!(" data-series=\"{}\"", escape(&s.name)));
        }
        c.raw("</g>");
        c.rect((left, top), (right - left, bottom - top), FRAME, "none");
        self.legend(c);
    }

    /// Grid, ticks, tick labels and axis labels.
    fn axes(&self, c: &mut Canvas) {
        let (left, top, right, bottom) = self.area();
        let decimals = self.x.decimals();
        for &t in &self.x.ticks {
            let (x, _) = self.to_px((t, self.y.min));
            c.line((x, top), (x, bottom), GRID);
            c.line((x, bottom), (x, bottom + 5.0), FRAME);
            c.text((x, bottom + 18.0), &self.x.tick_label(t, decimals), Font::new(12.0, Anchor::Middle));
        }
        let decimals = self.y.decimals();
        for &t in &self.y.ticks {
            let (_, y) = self.to_px((self.x.min, t));
            c.line((left, y), (right, y), GRID);
            c.line((left - 5.0, y), (left, y), FRAME);
            c.text((left - 8.0, y + 4.0), &self.y.tick_label(t, decimals), Font::new(12.0, Anchor::End));
        }
        c.text(((left + right) / 2.0, self.size.1 - 10.0), &self.x.label, Font::new(13.0, Anchor::Middle));
        c.text((17.0, (top + bottom) / 2.0), &self.y.label, Font::new(13.0, Anchor::Middle).rotated(-90.0));
    }

    /// The legend: a line sample and the name of each curve, in a box in its corner.
    fn legend(&self, c: &mut Canvas) {
        if self.series.is_empty() {
            return;
        }
        let (left, top, right, _) = self.area();
        let row = 18.0;
        let width = 44.0 + CHAR_WIDTH * self.series.iter().map(|s| s.name.chars().count()).max().unwrap_or(0) as f64;
        let height = 8.0 + row * self.series.len() as f64;
        let x = match self.legend {
            Corner::TopLeft => left + 8.0,
            Corner::TopRight => right - 8.0 - width,
        };
        let y = top + 8.0;
        c.raw(&format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#999\" stroke-width=\"1\"/>",
            px(x),
            px(y),
            px(width),
            px(height)
        ));
        for (k, s) in self.series.iter().enumerate() {
            let y = y + 4.0 + row * (k as f64 + 0.5);
            c.line((x + 8.0, y), (x + 34.0, y), s.stroke);
            c.text((x + 40.0, y + 4.0), &s.name, Font::new(12.0, Anchor::Start));
        }
    }
}

impl Figure {
    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = self.panels.first().map_or((400.0, 0.0), |p| p.size);
        let rows = self.panels.len().div_ceil(self.columns);
        let width = w * self.columns.min(self.panels.len()) as f64;
        let mut c = Canvas::new(width, HEADER + h * rows as f64);
        c.text((width / 2.0, 20.0), &self.title, Font::new(15.0, Anchor::Middle).bold());
        c.text((width / 2.0, 38.0), &self.subtitle, Font::new(12.0, Anchor::Middle).colour("#444"));
        for (k, panel) in self.panels.iter().enumerate() {
            let (x, y) = (w * (k % self.columns) as f64, HEADER + h * (k / self.columns) as f64);
            c.raw(&format!("<g transform=\"translate({} {})\">", px(x), px(y)));
            panel.draw(&mut c);
            c.raw("</g>");
        }
        c.finish(&format!("{}: {}", self.title, self.subtitle), "")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_axes_hold_the_data_on_round_ticks() {
        let a = Axis::fitted("", 0.787, 1.27, 5.0);
        assert!(a.min <= 0.787 && a.max >= 1.27, "{a:?}");
        assert_eq!(a.ticks.first(), Some(&a.min));
        assert!((a.ticks.last().unwrap() - a.max).abs() < 1e-12);
        let step = a.ticks[1] - a.ticks[0];
        assert!([0.1, 0.2, 0.25].iter().any(|s| (step - s).abs() < 1e-12), "{step}");
        assert_eq!(a.tick_label(-0.5, a.decimals()), "\u{2212}0.5");
    }

    #[test]
    fn pixels_map_back_to_the_data() {
        let plot = Plot {
            title: "t".into(),
            x: Axis::stepped("x", -180.0, 180.0, 45.0),
            y: Axis::stepped("y", 0.0, 2.0, 0.5),
            series: vec![],
            references: vec![],
            legend: Corner::TopLeft,
            size: (600.0, 300.0),
        };
        let (left, top, right, bottom) = plot.area();
        assert_eq!(plot.to_px((-180.0, 0.0)), (left, bottom));
        assert_eq!(plot.to_px((180.0, 2.0)), (right, top));
    }
}
