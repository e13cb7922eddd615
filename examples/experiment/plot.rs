//! Two small SVG charts, written by hand (no plotting crate: two chart types of a few
//! dozen elements each do not need one): curves with 95 % confidence bands, and means
//! with 95 % confidence intervals as dots and whiskers, one row per configuration.

use core::fmt::Write as _;
use sweep::sim::picture::PALETTE;

/// One curve: its mean and its band, sampled at `x`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Band {
    /// The legend's text.
    pub(crate) name: String,
    /// The abscissae.
    pub(crate) x: Vec<f64>,
    /// The mean at each x.
    pub(crate) mean: Vec<f64>,
    /// The band's lower edge at each x.
    pub(crate) lo: Vec<f64>,
    /// The band's upper edge at each x.
    pub(crate) hi: Vec<f64>,
}

/// One row of an interval chart.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Interval {
    /// Rows of one group are drawn together under its heading.
    pub(crate) group: String,
    /// The row's label.
    pub(crate) label: String,
    /// The mean (the dot).
    pub(crate) mean: f64,
    /// The interval (the whisker).
    pub(crate) lo: f64,
    /// See `lo`.
    pub(crate) hi: f64,
    /// A value to compare with (a hollow diamond), e.g. the paper's.
    pub(crate) reference: Option<f64>,
}

/// A step of 1, 2 or 5 × 10^k giving about `ticks` ticks over `span`.
fn nice_step(span: f64, ticks: f64) -> f64 {
    let raw = (span / ticks).max(1e-12);
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|m| m * magnitude >= raw)
        .unwrap_or(10.0);
    step * magnitude
}

/// The ticks from 0 (or below) to `max` and the decimals their labels need.
fn ticks(min: f64, max: f64) -> (Vec<f64>, usize) {
    let step = nice_step(max - min, 5.0);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let first = (min / step).floor() as i64;
    let last = (max / step).ceil() as i64;
    ((first..=last).map(|k| k as f64 * step).collect(), decimals)
}

/// Escapes text for SVG.
pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Curves with shaded 95 % bands, a legend right of the plot. The y axis runs from 0
/// to `y_max` (or the highest band edge).
pub(crate) fn band_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    bands: &[Band],
    y_max: Option<f64>,
) -> String {
    let (w, h) = (720.0, 400.0);
    let (left, right, top, bottom) = (60.0, 210.0, 34.0, 46.0);
    let finite = |v: &f64| v.is_finite();
    let x_max = bands
        .iter()
        .flat_map(|b| b.x.iter().copied().filter(finite))
        .fold(0.0, f64::max)
        .max(1e-9);
    let y_top = y_max.unwrap_or_else(|| {
        bands
            .iter()
            .flat_map(|b| b.hi.iter().copied().filter(finite))
            .fold(0.0, f64::max)
            .max(1e-9)
    });
    let (x_ticks, x_dec) = ticks(0.0, x_max);
    let (y_ticks, y_dec) = ticks(0.0, y_top);
    let x_end = x_ticks.last().copied().unwrap_or(x_max).max(1e-9);
    let y_end = y_ticks.last().copied().unwrap_or(y_top).max(1e-9);
    let px = |x: f64| left + (w - left - right) * x / x_end;
    let py = |y: f64| h - bottom - (h - top - bottom) * y.clamp(0.0, y_end) / y_end;
    let mut svg = header(w, h, title, 0.5 * w);
    x_grid(&mut svg, &x_ticks, x_dec, px, (top, h - bottom));
    for &t in &y_ticks {
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" x2="{:.1}" y1="{y:.1}" y2="{y:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{t:.y_dec$}</text>"##,
            w - right,
            left - 5.0,
            py(t) + 4.0,
            y = py(t),
        );
    }
    axes(
        &mut svg,
        (w, h),
        (left, right, top, bottom),
        x_label,
        y_label,
    );
    for (i, band) in bands.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let n = band.x.len().min(band.lo.len()).min(band.hi.len());
        let mut edge = String::new();
        for k in 0..n {
            let _ = write!(edge, "{:.1},{:.1} ", px(band.x[k]), py(band.hi[k]));
        }
        for k in (0..n).rev() {
            let _ = write!(edge, "{:.1},{:.1} ", px(band.x[k]), py(band.lo[k]));
        }
        let _ = writeln!(
            svg,
            r#"<polygon points="{}" fill="{colour}" fill-opacity="0.18" stroke="none"/>"#,
            edge.trim_end()
        );
        let mut mean = String::new();
        for (x, y) in band.x.iter().zip(&band.mean) {
            let _ = write!(mean, "{:.1},{:.1} ", px(*x), py(*y));
        }
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.8"/>"#,
            mean.trim_end()
        );
        let ly = top + 10.0 + 18.0 * i as f64;
        let _ = writeln!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="22" height="10" fill="{colour}" fill-opacity="0.18"/><line x1="{:.1}" x2="{:.1}" y1="{ly:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="11">{}</text>"#,
            w - right + 10.0,
            ly - 5.0,
            w - right + 10.0,
            w - right + 32.0,
            w - right + 38.0,
            ly + 4.0,
            escape(&band.name)
        );
    }
    let _ = writeln!(
        svg,
        r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="#555">lines: mean; bands: 95 % CI</text>"##,
        w - right + 10.0,
        h - bottom
    );
    svg.push_str("</svg>\n");
    svg
}

/// Means with 95 % CIs, one row per entry (grouped under headings), on a shared x axis
/// from 0; references as hollow diamonds, explained by `reference_label`.
pub(crate) fn interval_chart(
    title: &str,
    x_label: &str,
    rows: &[Interval],
    reference_label: Option<&str>,
) -> String {
    let row_h = 16.0;
    let mut groups = 0usize;
    for (i, r) in rows.iter().enumerate() {
        if i == 0 || rows[i - 1].group != r.group {
            groups += 1;
        }
    }
    let (left, right, top, bottom) = (190.0, 24.0, 40.0, 52.0);
    let w = 720.0;
    let h = top + bottom + row_h * (rows.len() + groups) as f64;
    let finite = |v: &f64| v.is_finite();
    let x_max = rows
        .iter()
        .flat_map(|r| [r.hi, r.mean, r.reference.unwrap_or(0.0)])
        .filter(finite)
        .fold(0.0, f64::max)
        .max(1e-9);
    let (x_ticks, x_dec) = ticks(0.0, x_max);
    let x_end = x_ticks.last().copied().unwrap_or(x_max).max(1e-9);
    let px = |x: f64| left + (w - left - right) * x.clamp(0.0, x_end) / x_end;
    let mut svg = header(w, h, title, 0.5 * w);
    x_grid(&mut svg, &x_ticks, x_dec, px, (top, h - bottom));
    axes(&mut svg, (w, h), (left, right, top, bottom), x_label, "");
    let mut y = top;
    let mut colour_of: Vec<&str> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if i == 0 || rows[i - 1].group != r.group {
            y += row_h;
            let _ = writeln!(
                svg,
                r#"<text x="8" y="{:.1}" font-size="12" font-weight="bold">{}</text>"#,
                y - 3.0,
                escape(&r.group)
            );
        }
        let k = colour_of
            .iter()
            .position(|l| *l == r.label)
            .unwrap_or_else(|| {
                colour_of.push(&r.label);
                colour_of.len() - 1
            });
        let colour = PALETTE[k % PALETTE.len()];
        let cy = y + 0.5 * row_h;
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text><line x1="{:.1}" x2="{:.1}" y1="{cy:.1}" y2="{cy:.1}" stroke="{colour}" stroke-width="2"/><circle cx="{:.1}" cy="{cy:.1}" r="3.5" fill="{colour}"/>"#,
            left - 6.0,
            cy + 4.0,
            escape(&r.label),
            px(r.lo),
            px(r.hi),
            px(r.mean),
        );
        if let Some(v) = r.reference.filter(finite) {
            let (x, d) = (px(v), 4.5);
            let _ = writeln!(
                svg,
                r##"<path d="M{x:.1},{:.1} L{:.1},{cy:.1} L{x:.1},{:.1} L{:.1},{cy:.1} Z" fill="none" stroke="#222"/>"##,
                cy - d,
                x + d,
                cy + d,
                x - d,
            );
        }
        y += row_h;
    }
    let note = reference_label.map_or_else(String::new, |l| format!("; ◇ {}", escape(l)));
    let _ = writeln!(
        svg,
        r##"<text x="{left}" y="{:.1}" font-size="10" fill="#555">dot: mean; whisker: 95 % CI{note}</text>"##,
        h - 8.0
    );
    svg.push_str("</svg>\n");
    svg
}

/// Vertical grid lines at `ticks` from `top` to `base` (the x axis), labelled below it.
fn x_grid(
    svg: &mut String,
    ticks: &[f64],
    decimals: usize,
    px: impl Fn(f64) -> f64,
    (top, base): (f64, f64),
) {
    for &t in ticks {
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" x2="{x:.1}" y1="{top}" y2="{base:.1}" stroke="#eee"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{t:.decimals$}</text>"##,
            base + 15.0,
            x = px(t),
        );
    }
}

/// The opening tag, a white background and the title.
fn header(w: f64, h: f64, title: &str, title_x: f64) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h:.0}" viewBox="0 0 {w} {h:.0}" font-family="sans-serif"><rect width="{w}" height="{h:.0}" fill="#fff"/>"##
    );
    let _ = writeln!(
        svg,
        r#"<text x="{title_x:.1}" y="20" font-size="14" text-anchor="middle">{}</text>"#,
        escape(title)
    );
    svg
}

/// The axes and their labels.
fn axes(
    svg: &mut String,
    (w, h): (f64, f64),
    (left, right, top, bottom): (f64, f64, f64, f64),
    x_label: &str,
    y_label: &str,
) {
    let _ = writeln!(
        svg,
        r##"<path d="M{left},{top} V{:.1} H{:.1}" fill="none" stroke="#333"/><text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"##,
        h - bottom,
        w - right,
        left + 0.5 * (w - left - right),
        h - bottom + 32.0,
        escape(x_label)
    );
    if !y_label.is_empty() {
        let cy = top + 0.5 * (h - top - bottom);
        let _ = writeln!(
            svg,
            r#"<text x="16" y="{cy:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 16 {cy:.1})">{}</text>"#,
            escape(y_label)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_covering_the_range() {
        let (t, d) = ticks(0.0, 0.93);
        assert_eq!(d, 1);
        assert_eq!(t.first().copied(), Some(0.0));
        assert!(t.last().copied().unwrap() >= 0.93);
        let (t, d) = ticks(0.0, 3720.0);
        assert_eq!((t[1], d), (1000.0, 0));
    }
}
