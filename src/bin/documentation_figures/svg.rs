//! A small SVG writer: a canvas that collects elements as text, and the few shapes the
//! figures draw (lines, polylines, paths, rectangles, circles, text). Plain string building:
//! the documentation page inlines what it writes, so it must be well-formed XML and must
//! not lean on anything a tool's HTML viewer might lack (no scripts, no CSS classes, no
//! external fonts, no ids that two figures on one page could share).

use std::fmt::Write;

/// A coordinate or length in pixels, written with two decimals (enough for a test to read
/// the data back to 1e-4 of an axis).
pub fn px(x: f64) -> String {
    let text = format!("{x:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.into() }
}

/// `text` with the five XML special characters escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// How a line is drawn: colour, width (px) and dash pattern (None: solid).
#[derive(Debug, Clone, Copy)]
pub struct Stroke {
    pub colour: &'static str,
    pub width: f64,
    pub dash: Option<&'static str>,
}

impl Stroke {
    pub const fn solid(colour: &'static str, width: f64) -> Self {
        Stroke { colour, width, dash: None }
    }

    pub const fn dashed(colour: &'static str, width: f64, dash: &'static str) -> Self {
        Stroke { colour, width, dash: Some(dash) }
    }

    fn attributes(&self) -> String {
        let dash = self.dash.map_or(String::new(), |d| format!(" stroke-dasharray=\"{d}\""));
        format!("stroke=\"{}\" stroke-width=\"{}\"{dash}", self.colour, px(self.width))
    }
}

/// Where a text's anchor point sits along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// How a text is set: size (px), anchor, weight, colour, and a rotation about its anchor
/// point (deg, clockwise on screen).
#[derive(Debug, Clone, Copy)]
pub struct Font {
    pub size: f64,
    pub anchor: Anchor,
    pub bold: bool,
    pub colour: &'static str,
    pub rotate: f64,
}

impl Font {
    pub const fn new(size: f64, anchor: Anchor) -> Self {
        Font { size, anchor, bold: false, colour: "#222", rotate: 0.0 }
    }

    pub const fn bold(self) -> Self {
        Font { bold: true, ..self }
    }

    pub const fn colour(self, colour: &'static str) -> Self {
        Font { colour, ..self }
    }

    pub const fn rotated(self, rotate: f64) -> Self {
        Font { rotate, ..self }
    }
}

/// An SVG document being written: its size and the elements so far.
pub struct Canvas {
    width: f64,
    height: f64,
    body: String,
}

impl Canvas {
    pub fn new(width: f64, height: f64) -> Self {
        Canvas { width, height, body: String::new() }
    }

    /// Appends raw markup (an element the helpers below do not cover, or a group's tags).
    pub fn raw(&mut self, markup: &str) {
        self.body.push_str(markup);
        self.body.push('\n');
    }

    pub fn line(&mut self, (x1, y1): (f64, f64), (x2, y2): (f64, f64), stroke: Stroke) {
        let _ = writeln!(self.body, "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>", px(x1), px(y1), px(x2), px(y2), stroke.attributes());
    }

    /// An open polyline through `points`; `attributes` are added as they are (data for
    /// readers of the figure, say).
    pub fn polyline(&mut self, points: &[(f64, f64)], stroke: Stroke, attributes: &str) {
        let points: Vec<String> = points.iter().map(|(x, y)| format!("{},{}", px(*x), px(*y))).collect();
        let _ = writeln!(
            self.body,
            "<polyline points=\"{}\" fill=\"none\" {} stroke-linejoin=\"round\"{attributes}/>",
            points.join(" "),
            stroke.attributes()
        );
    }

    /// A path from its `d` attribute, filled with `fill` ("none" for an outline).
    pub fn path(&mut self, d: &str, stroke: Stroke, fill: &str) {
        let _ = writeln!(self.body, "<path d=\"{d}\" fill=\"{fill}\" {}/>", stroke.attributes());
    }

    pub fn rect(&mut self, (x, y): (f64, f64), (w, h): (f64, f64), stroke: Stroke, fill: &str) {
        let _ = writeln!(self.body, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" {}/>", px(x), px(y), px(w), px(h), stroke.attributes());
    }

    pub fn circle(&mut self, (x, y): (f64, f64), r: f64, stroke: Stroke, fill: &str) {
        let _ = writeln!(self.body, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{fill}\" {}/>", px(x), px(y), px(r), stroke.attributes());
    }

    /// One line of text at `(x, y)` (its baseline).
    pub fn text(&mut self, (x, y): (f64, f64), text: &str, font: Font) {
        let anchor = match font.anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let weight = if font.bold { " font-weight=\"bold\"" } else { "" };
        let rotate = if font.rotate != 0.0 { format!(" transform=\"rotate({} {} {})\"", px(font.rotate), px(x), px(y)) } else { String::new() };
        let _ = writeln!(
            self.body,
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\"{weight}{rotate}>{}</text>",
            px(x),
            px(y),
            px(font.size),
            font.colour,
            escape(text)
        );
    }

    /// The document: `title` is its accessible name (and a tooltip), `attributes` go on the
    /// root element. It scales down to the width it is given and keeps its proportions.
    pub fn finish(self, title: &str, attributes: &str) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" role=\"img\" \
             font-family=\"Helvetica, Arial, sans-serif\" style=\"max-width:100%;height:auto\"{attributes}>\n<title>{}</title>\n\
             <rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{}</svg>\n",
            escape(title),
            self.body,
            w = px(self.width),
            h = px(self.height),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_never_negative_zero() {
        assert_eq!(px(12.0), "12");
        assert_eq!(px(12.5), "12.5");
        assert_eq!(px(-0.001), "0");
        assert_eq!(px(1.23456), "1.23");
    }

    #[test]
    fn text_is_escaped() {
        let mut canvas = Canvas::new(10.0, 10.0);
        canvas.text((0.0, 0.0), "a < b & \"c\"", Font::new(10.0, Anchor::Start));
        let svg = canvas.finish("T & <t>", "");
        assert!(svg.contains("a &lt; b &amp; &quot;c&quot;") && svg.contains("<title>T &amp; &lt;t&gt;</title>"));
    }
}
