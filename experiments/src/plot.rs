//! Small SVG line charts, written by hand so plots need no font or system library.

use std::fmt::Write;

/// One line of a chart.
pub struct Series<'a> {
    /// Legend text.
    pub name: &'a str,
    /// CSS colour.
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

const W: f64 = 900.0;
const PANEL_H: f64 = 260.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 170.0;
const TOP: f64 = 30.0;
const BOTTOM: f64 = 40.0;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A tick label without floating-point residue (0.30000000000000004 → 0.3).
fn label(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// "Nice" tick values covering [lo, hi].
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let mut v = Vec::new();
    let mut t = (lo / step).ceil() * step;
    while t <= hi + 1e-9 * span {
        v.push(if t.abs() < 1e-12 * span { 0.0 } else { t });
        t += step;
    }
    v
}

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

/// An SVG document of `height` with a white background and `title` on top.
fn open_document(height: f64, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" viewBox="0 0 {W} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="18" font-size="15" text-anchor="middle">{}</text>"#,
        W / 2.0,
        escape(title)
    );
    s
}

/// Horizontal grid lines with their labels at `ticks`, across a plot `pw` wide.
fn y_grid(s: &mut String, ticks: Vec<f64>, py: impl Fn(f64) -> f64, pw: f64) {
    for t in ticks {
        let y = py(t);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#ddd"/>"##,
            LEFT + pw
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            LEFT - 5.0,
            y + 4.0,
            label(t)
        );
    }
}

/// Stacked panels sharing the x axis (`x_label` with unit), as one SVG document.
pub fn svg(title: &str, x_label: &str, panels: &[Panel<'_>]) -> String {
    let height = TOP + panels.len() as f64 * (PANEL_H + BOTTOM) + 10.0;
    let mut s = open_document(height, title);
    let (x0, x1) = range(
        panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
    );
    let pw = W - LEFT - RIGHT;
    for (k, panel) in panels.iter().enumerate() {
        let top = TOP + k as f64 * (PANEL_H + BOTTOM) + 10.0;
        let (y0, y1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let px = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
        let py = |y: f64| top + PANEL_H - (y - y0) / (y1 - y0) * PANEL_H;
        let _ = writeln!(
            s,
            r##"<rect x="{LEFT}" y="{top}" width="{pw}" height="{PANEL_H}" fill="none" stroke="#444"/>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" font-size="13">{}</text>"#,
            LEFT,
            top - 4.0,
            escape(panel.title)
        );
        y_grid(&mut s, ticks(y0, y1), py, pw);
        for t in ticks(x0, x1) {
            let x = px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{}" stroke="#eee"/>"##,
                top + PANEL_H
            );
            let _ = writeln!(
                s,
                r#"<text x="{x:.1}" y="{}" text-anchor="middle">{}</text>"#,
                top + PANEL_H + 15.0,
                label(t)
            );
        }
        let _ = writeln!(
            s,
            r#"<text transform="translate({},{}) rotate(-90)" text-anchor="middle">{}</text>"#,
            18.0,
            top + PANEL_H / 2.0,
            escape(panel.y_label)
        );
        for (j, series) in panel.series.iter().enumerate() {
            let mut d = String::new();
            let mut pen_down = false;
            for &(x, y) in &series.points {
                if x.is_finite() && y.is_finite() {
                    let _ = write!(
                        d,
                        "{}{:.1},{:.1} ",
                        if pen_down { "L" } else { "M" },
                        px(x),
                        py(y)
                    );
                    pen_down = true;
                } else {
                    pen_down = false;
                }
            }
            let _ = writeln!(
                s,
                r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.5"/>"#,
                series.color
            );
            let ly = top + 15.0 + 18.0 * j as f64;
            let lx = LEFT + pw + 12.0;
            let _ = writeln!(
                s,
                r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{}" stroke-width="2"/>"#,
                lx + 20.0,
                series.color
            );
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{}">{}</text>"#,
                lx + 26.0,
                ly + 4.0,
                escape(series.name)
            );
        }
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        LEFT + pw / 2.0,
        height - 8.0,
        escape(x_label)
    );
    s.push_str("</svg>\n");
    s
}

/// One group of a bar chart: a category label and one value per series.
pub struct BarGroup<'a> {
    /// Category label under the bars (an object name).
    pub label: &'a str,
    /// One value per series, in the order of the chart's series; NaN draws no bar.
    pub values: Vec<f64>,
}

/// A grouped bar chart (`series`: legend name and colour per bar of a group) with
/// the y axis from 0, as one SVG document.
pub fn bars(
    title: &str,
    y_label: &str,
    series: &[(&str, &str)],
    groups: &[BarGroup<'_>],
) -> String {
    let height = TOP + PANEL_H + 150.0;
    let pw = W - LEFT - RIGHT;
    let top = TOP + 10.0;
    let hi = groups
        .iter()
        .flat_map(|g| g.values.iter().copied())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let hi = if hi > 0.0 { hi * 1.05 } else { 1.0 };
    let py = |y: f64| top + PANEL_H - y / hi * PANEL_H;
    let mut s = open_document(height, title);
    let _ = writeln!(
        s,
        r##"<rect x="{LEFT}" y="{top}" width="{pw}" height="{PANEL_H}" fill="none" stroke="#444"/>"##
    );
    y_grid(&mut s, ticks(0.0, hi), py, pw);
    let _ = writeln!(
        s,
        r#"<text transform="translate({},{}) rotate(-90)" text-anchor="middle">{}</text>"#,
        18.0,
        top + PANEL_H / 2.0,
        escape(y_label)
    );
    let slot = pw / groups.len().max(1) as f64;
    let bar_w = 0.8 * slot / series.len().max(1) as f64;
    for (k, group) in groups.iter().enumerate() {
        let x0 = LEFT + k as f64 * slot + 0.1 * slot;
        for (j, v) in group.values.iter().enumerate() {
            let Some((_, color)) = series.get(j) else {
                continue;
            };
            if v.is_finite() {
                let y = py(v.max(0.0));
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.1}" y="{y:.1}" width="{bar_w:.1}" height="{:.1}" fill="{color}"/>"#,
                    x0 + j as f64 * bar_w,
                    top + PANEL_H - y
                );
            }
        }
        let cx = LEFT + (k as f64 + 0.5) * slot;
        let ly = top + PANEL_H + 12.0;
        let _ = writeln!(
            s,
            r#"<text transform="translate({cx:.1},{ly:.1}) rotate(40)" text-anchor="start">{}</text>"#,
            escape(group.label)
        );
    }
    for (j, (name, color)) in series.iter().enumerate() {
        let ly = top + 15.0 + 18.0 * j as f64;
        let lx = LEFT + pw + 12.0;
        let _ = writeln!(
            s,
            r#"<rect x="{lx}" y="{}" width="20" height="10" fill="{color}"/>"#,
            ly - 5.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}">{}</text>"#,
            lx + 26.0,
            ly + 4.0,
            escape(name)
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round() {
        assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(ticks(0.05, 0.95).first(), Some(&0.2));
    }

    #[test]
    fn labels_carry_no_float_residue() {
        assert_eq!(label(0.1 + 0.2), "0.3");
        assert_eq!(label(-0.0), "0");
        assert_eq!(label(20.0), "20");
        assert_eq!(label(-0.05), "-0.05");
    }

    #[test]
    fn svg_has_every_series() {
        let doc = svg(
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
                        color: "blue",
                        points: vec![(0.0, f64::NAN), (1.0, 3.0)],
                    },
                ],
            }],
        );
        assert!(doc.starts_with("<svg") && doc.trim_end().ends_with("</svg>"));
        assert_eq!(doc.matches("<path").count(), 2);
        assert!(doc.contains("a&lt;b"));
    }

    #[test]
    fn bars_draw_one_rect_per_finite_value() {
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
        let doc = bars("t", "mm", &[("a", "#111"), ("b", "#222")], &groups);
        // Background, three bars, two legend swatches.
        assert_eq!(doc.matches("<rect").count(), 1 + 1 + 3 + 2, "{doc}");
        assert!(doc.contains(">cup<") && doc.contains(">can<"));
    }
}
