//! Minimal SVG line charts (no dependencies): linear or logarithmic axes, several named series, a legend.
use std::fmt::Write;

/// One named polyline.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Dashed line (e.g. a reference curve).
    pub dashed: bool,
}

/// A chart with one x and one y axis.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title above the plot area.
    pub title: String,
    /// x-axis label (with units).
    pub x_label: String,
    /// y-axis label (with units).
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Equal scales on both axes (for shapes).
    pub equal_aspect: bool,
    /// The curves.
    pub series: Vec<Series>,
}

const COLORS: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"];

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-300);
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| span / s <= 6.0).unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * step && out.len() < 20 {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

impl Chart {
    /// Render as a standalone SVG document (width × height pixels).
    pub fn to_svg(&self, width: f64, height: f64) -> String {
        let (ml, mr, mt, mb) = (70.0, 20.0, 40.0, 55.0);
        let tx = |v: f64, log: bool| if log { v.log10() } else { v };
        let pts = || {
            self.series.iter().flat_map(|s| s.points.iter()).filter(|(x, y)| {
                x.is_finite() && y.is_finite() && (!self.log_x || *x > 0.0) && (!self.log_y || *y > 0.0)
            })
        };
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in pts() {
            let (x, y) = (tx(x, self.log_x), tx(y, self.log_y));
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if x0 > x1 {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if x1 - x0 < 1e-12 {
            x1 = x0 + 1.0;
        }
        if y1 - y0 < 1e-12 {
            y1 = y0 + 1.0;
        }
        let pad = 0.04;
        let (dx, dy) = (x1 - x0, y1 - y0);
        (x0, x1, y0, y1) = (x0 - pad * dx, x1 + pad * dx, y0 - pad * dy, y1 + pad * dy);
        let (pw, ph) = (width - ml - mr, height - mt - mb);
        let (mut sx, mut sy) = (pw / (x1 - x0), ph / (y1 - y0));
        if self.equal_aspect {
            // Same scale on both axes: widen the range of the axis that has room, about its centre.
            if sx < sy {
                let (c, h) = (0.5 * (y0 + y1), 0.5 * ph / sx);
                (y0, y1, sy) = (c - h, c + h, sx);
            } else {
                let (c, h) = (0.5 * (x0 + x1), 0.5 * pw / sy);
                (x0, x1, sx) = (c - h, c + h, sy);
            }
        }
        let px = |x: f64| ml + (tx(x, self.log_x) - x0) * sx;
        let py = |y: f64| mt + ph - (tx(y, self.log_y) - y0) * sy;
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">
<rect width="100%" height="100%" fill="white"/>
<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>
<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>
"#,
            ml + pw / 2.0,
            esc(&self.title)
        );
        let axis_ticks = |lo: f64, hi: f64, log: bool| -> Vec<(f64, String)> {
            if log {
                // decades and their 2× and 5× marks, labelled with their values
                ((lo.floor() as i32)..=(hi.ceil() as i32))
                    .flat_map(|e| [1.0, 2.0, 5.0].map(|k| k * 10f64.powi(e)))
                    .filter(|v| v.log10() >= lo && v.log10() <= hi)
                    .map(|v| (v, format!("{v}")))
                    .collect()
            } else {
                nice_ticks(lo, hi).into_iter().map(|t| (t, format!("{t}"))).collect()
            }
        };
        for (t, label) in axis_ticks(x0, x1, self.log_x) {
            let x = px(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#ccc"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{label}</text>"##,
                mt,
                mt + ph,
                mt + ph + 16.0
            );
        }
        for (t, label) in axis_ticks(y0, y1, self.log_y) {
            let y = py(t);
            if y < mt - 0.5 || y > mt + ph + 0.5 {
                continue;
            }
            let _ = writeln!(
                s,
                r##"<line x1="{ml}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ccc"/><text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"##,
                ml + pw,
                ml - 6.0,
                y + 4.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>
<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
            ml + pw / 2.0,
            height - 12.0,
            esc(&self.x_label),
            mt + ph / 2.0,
            mt + ph / 2.0,
            esc(&self.y_label)
        );
        // legend box and entries, drawn after all curves so that they stay readable, in the corner of the plot
        // that the curves cross least (each segment sampled at 16 points)
        let (lw, lh) = (244.0, 16.0 * self.series.len() as f64 + 6.0);
        let corners = [
            (ml + pw - 256.0, mt + 6.0),
            (ml + 12.0, mt + 6.0),
            (ml + pw - 256.0, mt + ph - lh - 6.0),
            (ml + 12.0, mt + ph - lh - 6.0),
        ];
        let samples: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|ser| {
                let v: Vec<(f64, f64)> = ser
                    .points
                    .iter()
                    .filter(|(x, y)| {
                        x.is_finite()
                            && y.is_finite()
                            && (!self.log_x || *x > 0.0)
                            && (!self.log_y || *y > 0.0)
                    })
                    .map(|&(x, y)| (px(x), py(y)))
                    .collect();
                let segs: Vec<(f64, f64)> = v
                    .windows(2)
                    .flat_map(|w| {
                        (0..16).map(move |k| {
                            let t = k as f64 / 16.0;
                            (w[0].0 + t * (w[1].0 - w[0].0), w[0].1 + t * (w[1].1 - w[0].1))
                        })
                    })
                    .collect();
                segs.into_iter().chain(v.last().copied())
            })
            .collect();
        let crossings = |(cx, cy): (f64, f64)| {
            samples.iter().filter(|(x, y)| *x >= cx && *x <= cx + lw && *y >= cy && *y <= cy + lh).count()
        };
        let (lx, ly0) = corners.iter().copied().min_by_key(|&c| crossings(c)).unwrap_or(corners[0]);
        let mut legend = String::new();
        let _ = writeln!(
            legend,
            r##"<rect x="{lx:.1}" y="{ly0:.1}" width="{lw}" height="{lh:.1}" fill="white" fill-opacity="0.85" stroke="#999"/>"##,
        );
        for (i, ser) in self.series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let mut path = String::new();
            for &(x, y) in &ser.points {
                if !(x.is_finite() && y.is_finite()) || (self.log_x && x <= 0.0) || (self.log_y && y <= 0.0) {
                    continue;
                }
                let _ = write!(path, "{:.2},{:.2} ", px(x), py(y));
            }
            let dash = if ser.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let _ = writeln!(
                s,
                r#"<polyline class="series" data-name="{}" fill="none" stroke="{color}" stroke-width="1.6"{dash} points="{}"/>"#,
                esc(&ser.name),
                path.trim_end()
            );
            let ly = ly0 + 10.0 + 16.0 * i as f64;
            let _ = writeln!(
                legend,
                r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{color}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{}</text>"#,
                lx + 6.0,
                lx + 28.0,
                lx + 34.0,
                ly + 4.0,
                esc(&ser.name)
            );
        }
        s.push_str(&legend);
        s.push_str("</svg>\n");
        s
    }
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_avoids_the_curves() {
        // a curve through the top-right corner only (rising steeply at the right end): the legend goes to the
        // top-left corner, the first free one in the order top-right, top-left, bottom-right, bottom-left
        let chart = Chart {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: false,
            log_y: false,
            equal_aspect: false,
            series: vec![Series {
                name: "a".into(),
                points: vec![(0.0, 0.0), (9.0, 0.0), (10.0, 10.0)],
                dashed: false,
            }],
        };
        let svg = chart.to_svg(600.0, 400.0);
        let rect = svg.lines().find(|l| l.contains("fill-opacity=\"0.85\"")).expect("legend box");
        assert!(rect.contains("x=\"82.0\""), "{rect}");
    }
}
