//! The experiments' figures, drawn with plotters: each one as SVG (its text
//! stays text, so a test or a reader can search it) and as PNG (for a
//! README), the PNG's text in a bundled font (DejaVu Sans, `assets/`) so no
//! system font is looked for.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::{FontStyle, FontTransform, register_font};
use std::sync::OnceLock;

/// One line of a chart.
pub struct Series<'a> {
    /// Legend text.
    pub name: &'a str,
    /// Colour as CSS hex (`#1f77b4`, `#c33`) or one of a few names (`red`,
    /// `blue`, `green`, `black`, `gray`); anything else draws black.
    pub color: &'a str,
    /// Points (x, y); non-finite points break the line.
    pub points: Vec<(f64, f64)>,
}

/// One panel: axes, labels and lines.
pub struct Panel<'a> {
    /// Title above the panel.
    pub title: &'a str,
    /// Y-axis label with unit.
    pub y_label: &'a str,
    /// The lines.
    pub series: Vec<Series<'a>>,
}

/// One group of a bar chart: a category label and one value per series.
pub struct BarGroup<'a> {
    /// Category label under the bars (an object name).
    pub label: &'a str,
    /// One value per series, in the order of the chart's series; NaN draws no bar.
    pub values: Vec<f64>,
}

/// Why a figure could not be drawn or encoded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// plotters failed to draw (a font it could not lay out text with).
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    /// The PNG encoder failed.
    #[error("cannot encode the figure as PNG: {0}")]
    Png(String),
}

fn draw_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Figure width, px.
const WIDTH: u32 = 900;
/// Height of one panel of a line chart, px.
const PANEL_HEIGHT: u32 = 300;
/// The bundled font's family name.
const FONT: &str = "sans-serif";

/// Register the bundled font once; plotters lays out SVG text with it too.
fn font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(
            FONT,
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw("the bundled font is not a font".into()))
    }
}

/// A CSS colour: `#rgb`, `#rrggbb` or a few names; black otherwise.
fn color(css: &str) -> RGBColor {
    let hex = |s: &str| u8::from_str_radix(s, 16).ok();
    let parsed = match css.strip_prefix('#') {
        Some(h) if h.len() == 6 => hex(&h[0..2]).zip(hex(&h[2..4])).zip(hex(&h[4..6])),
        Some(h) if h.len() == 3 && h.is_ascii() => {
            let d = |i: usize| hex(&h[i..i + 1]).map(|v| v * 17);
            d(0).zip(d(1)).zip(d(2))
        }
        _ => None,
    };
    if let Some(((r, g), b)) = parsed {
        return RGBColor(r, g, b);
    }
    match css {
        "red" => RGBColor(214, 39, 40),
        "blue" => RGBColor(31, 119, 180),
        "green" => RGBColor(44, 160, 44),
        "gray" | "grey" => RGBColor(127, 127, 127),
        _ => BLACK,
    }
}

/// [lo, hi] of the finite values, padded by 5 %; (0, 1) without any, ±0.5
/// around a single value.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// The runs of finite points of a line (a non-finite point ends a run).
fn runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            if let Some(run) = out.last_mut() {
                run.push((x, y));
            }
        } else if out.last().is_some_and(|r| !r.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

#[derive(Debug, Clone, PartialEq)]
struct Line {
    name: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
struct LinePanel {
    title: String,
    y_label: String,
    lines: Vec<Line>,
}

#[derive(Debug, Clone, PartialEq)]
enum Chart {
    Lines {
        x_label: String,
        panels: Vec<LinePanel>,
    },
    Bars {
        y_label: String,
        series: Vec<(String, RGBColor)>,
        groups: Vec<(String, Vec<f64>)>,
    },
}

/// A figure, drawn on demand as SVG or PNG (the same drawing).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    title: String,
    chart: Chart,
}

/// Stacked panels sharing the x axis (`x_label` with unit).
pub fn lines(title: &str, x_label: &str, panels: &[Panel<'_>]) -> Figure {
    Figure {
        title: title.into(),
        chart: Chart::Lines {
            x_label: x_label.into(),
            panels: panels
                .iter()
                .map(|p| LinePanel {
                    title: p.title.into(),
                    y_label: p.y_label.into(),
                    lines: p
                        .series
                        .iter()
                        .map(|s| Line {
                            name: s.name.into(),
                            color: color(s.color),
                            points: s.points.clone(),
                        })
                        .collect(),
                })
                .collect(),
        },
    }
}

/// A grouped bar chart (`series`: legend name and colour of each bar of a
/// group) with the y axis from 0.
pub fn bars(
    title: &str,
    y_label: &str,
    series: &[(&str, &str)],
    groups: &[BarGroup<'_>],
) -> Figure {
    Figure {
        title: title.into(),
        chart: Chart::Bars {
            y_label: y_label.into(),
            series: series
                .iter()
                .map(|(n, c)| ((*n).to_string(), color(c)))
                .collect(),
            groups: groups
                .iter()
                .map(|g| (g.label.to_string(), g.values.clone()))
                .collect(),
        },
    }
}

impl Figure {
    /// Width and height, px.
    pub fn size(&self) -> (u32, u32) {
        match &self.chart {
            Chart::Lines { panels, .. } => (WIDTH, 40 + PANEL_HEIGHT * panels.len().max(1) as u32),
            Chart::Bars { .. } => (WIDTH, 470),
        }
    }

    /// The figure as an SVG document.
    pub fn svg(&self) -> Result<String, PlotError> {
        font()?;
        let mut doc = String::new();
        {
            let root = SVGBackend::with_string(&mut doc, self.size()).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(draw_error)?;
        }
        Ok(doc)
    }

    /// The figure as a PNG file's bytes (8-bit RGB).
    pub fn png(&self) -> Result<Vec<u8>, PlotError> {
        font()?;
        let (w, h) = self.size();
        let mut rgb = vec![0u8; 3 * w as usize * h as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(draw_error)?;
        }
        let mut out = Vec::new();
        let png_error = |e: png::EncodingError| PlotError::Png(e.to_string());
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(&rgb).map_err(png_error)?;
        writer.finish().map_err(png_error)?;
        Ok(out)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let area = root.titled(&self.title, (FONT, 18)).map_err(draw_error)?;
        match &self.chart {
            Chart::Lines { x_label, panels } => draw_lines(&area, x_label, panels),
            Chart::Bars {
                y_label,
                series,
                groups,
            } => draw_bars(&area, y_label, series, groups),
        }
    }
}

/// The chart's legend, top right on a translucent white box.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT, 12))
        .draw()
        .map_err(draw_error)
}

fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x_label: &str,
    panels: &[LinePanel],
) -> Result<(), PlotError> {
    let (x0, x1) = range(
        panels
            .iter()
            .flat_map(|p| p.lines.iter().flat_map(|l| l.points.iter().map(|p| p.0))),
    );
    let areas = area.split_evenly((panels.len().max(1), 1));
    for (k, (panel, part)) in panels.iter().zip(&areas).enumerate() {
        let (y0, y1) = range(
            panel
                .lines
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1)),
        );
        let mut chart = ChartBuilder::on(part)
            .caption(&panel.title, (FONT, 14))
            .margin(8)
            .x_label_area_size(if k + 1 == panels.len() { 40 } else { 25 })
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_error)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(&panel.y_label)
            .label_style((FONT, 12))
            .light_line_style(RGBColor(238, 238, 238));
        if k + 1 == panels.len() {
            mesh.x_desc(x_label);
        }
        mesh.draw().map_err(draw_error)?;
        for line in &panel.lines {
            let c = line.color;
            let style = ShapeStyle::from(c).stroke_width(2);
            let mut labelled = false;
            for run in runs(&line.points) {
                let drawn = chart
                    .draw_series(LineSeries::new(run, style))
                    .map_err(draw_error)?;
                if !labelled {
                    drawn.label(&line.name).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
                    labelled = true;
                }
            }
            if !labelled {
                // A line with no finite point still names itself.
                chart
                    .draw_series(LineSeries::new(Vec::new(), style))
                    .map_err(draw_error)?
                    .label(&line.name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
        }
        if !panel.lines.is_empty() {
            legend(&mut chart)?;
        }
    }
    Ok(())
}

fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    y_label: &str,
    series: &[(String, RGBColor)],
    groups: &[(String, Vec<f64>)],
) -> Result<(), PlotError> {
    let hi = groups
        .iter()
        .flat_map(|g| g.1.iter().copied())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let hi = if hi > 0.0 { hi * 1.05 } else { 1.0 };
    let n = groups.len().max(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(130)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..n, 0.0..hi)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(y_label)
        .label_style((FONT, 12))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(draw_error)?;
    let width = 0.8 / series.len().max(1) as f64;
    for (j, (name, c)) in series.iter().enumerate() {
        let c = *c;
        let rects = groups
            .iter()
            .enumerate()
            .filter_map(move |(k, (_, values))| {
                let v = values.get(j).copied().filter(|v| v.is_finite())?;
                let left = k as f64 + 0.1 + j as f64 * width;
                Some(Rectangle::new(
                    [(left, 0.0), (left + width, v.max(0.0))],
                    c.filled(),
                ))
            });
        chart
            .draw_series(rects)
            .map_err(draw_error)?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], c.filled()));
    }
    legend(&mut chart)?;
    // Category names under their groups, turned to read downwards.
    let style = TextStyle::from((FONT, 12).into_font()).transform(FontTransform::Rotate90);
    for (k, (label, _)) in groups.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(k as f64 + 0.5, 0.0));
        area.draw(&Text::new(label.clone(), (px - 6, py + 8), style.clone()))
            .map_err(draw_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether the SVG has a text element reading `text` (plotters writes
    /// an element's text on its own line).
    fn has_text(doc: &str, text: &str) -> bool {
        doc.contains(&format!(">\n{text}\n</text>"))
    }

    fn two_lines() -> Figure {
        lines(
            "t",
            "time [s]",
            &[Panel {
                title: "p",
                y_label: "force [N]",
                series: vec![
                    Series {
                        name: "a<b",
                        color: "red",
                        points: vec![(0.0, 1.0), (1.0, 2.0)],
                    },
                    Series {
                        name: "c",
                        color: "#36c",
                        points: vec![(0.0, f64::NAN), (0.5, 3.0), (1.0, 3.0)],
                    },
                ],
            }],
        )
    }

    #[test]
    fn colours_parse_from_css() {
        assert_eq!(color("#1f77b4"), RGBColor(31, 119, 180));
        assert_eq!(color("#c33"), RGBColor(204, 51, 51));
        assert_eq!(color("red"), RGBColor(214, 39, 40));
        assert_eq!(color("#zzz"), BLACK);
    }

    #[test]
    fn a_non_finite_point_breaks_a_line() {
        let r = runs(&[(0.0, 1.0), (1.0, f64::NAN), (2.0, 2.0), (3.0, 3.0)]);
        assert_eq!(r, vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
        assert!(runs(&[(0.0, f64::NAN)]).is_empty());
    }

    #[test]
    fn the_svg_names_every_series_and_keeps_text_as_text() {
        let doc = two_lines().svg().unwrap();
        assert!(
            doc.starts_with("<svg") && doc.trim_end().ends_with("</svg>"),
            "{doc}"
        );
        // Each series' line and legend swatch.
        assert!(doc.matches("<polyline").count() >= 4, "{doc}");
        for text in ["a&lt;b", "c", "force [N]", "time [s]", "p"] {
            assert!(has_text(&doc, text), "no text {text}: {doc}");
        }
    }

    #[test]
    fn the_png_is_a_png_of_the_figures_size() {
        let fig = two_lines();
        let png = fig.png().unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(&png));
        let reader = decoder.read_info().unwrap();
        let info = reader.info();
        assert_eq!((info.width, info.height), fig.size());
    }

    #[test]
    fn bars_draw_one_rect_per_finite_value_and_name_their_groups() {
        let groups = [
            BarGroup {
                label: "cup",
                values: vec![2.0, 1.0],
            },
            BarGroup {
                label: "can",
                values: vec![4.0, f64::NAN],
            },
        ];
        let fig = bars("t", "mm", &[("a", "#111111"), ("b", "#222222")], &groups);
        let doc = fig.svg().unwrap();
        // Three bars, two legend swatches, in the series' colours.
        let filled =
            doc.matches(r##"fill="#111111""##).count() + doc.matches(r##"fill="#222222""##).count();
        assert_eq!(filled, 3 + 2, "{doc}");
        assert!(has_text(&doc, "cup") && has_text(&doc, "can") && has_text(&doc, "mm"));
        assert!(fig.png().is_ok());
    }
}
