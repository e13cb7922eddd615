//! Pictures of coverage: a heat map of how many times each cell was passed over, a
//! trajectory on top of it, and a plot of covered area over time for several runs.

use crate::coverage::{CoverageRun, CoverageSample};
use core::fmt::Write as _;
use sweep_core::{Point2, Real, Rect};
use sweep_coverage::CoverageGrid;
use sweep_world::{SvgCanvas, SvgOptions, World};

/// The most blocks a heat map draws along one side: finer grids are drawn in blocks of
/// several cells (each block showing the most-passed cell in it), so a picture of a
/// large office stays a few megabytes.
pub const MAX_HEAT_BLOCKS: usize = 240;

/// Colours for curves and trajectories (Tableau 10).
pub const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// The colour of a cell passed over `passes` times: pale yellow for once to dark red
/// for `max` times or more.
fn heat_colour(passes: u32, max: u32) -> String {
    let t = if max <= 1 {
        1.0
    } else {
        (Real::from(passes.saturating_sub(1)) / Real::from(max - 1)).clamp(0.0, 1.0)
    };
    // yellow (255, 237, 160) → orange (253, 141, 60) → dark red (128, 0, 38)
    let (a, b, u) = if t < 0.5 {
        ([255.0, 237.0, 160.0], [253.0, 141.0, 60.0], t * 2.0)
    } else {
        ([253.0, 141.0, 60.0], [128.0, 0.0, 38.0], t * 2.0 - 1.0)
    };
    let c = |k: usize| (a[k] + (b[k] - a[k]) * u) as u8;
    format!("#{:02x}{:02x}{:02x}", c(0), c(1), c(2))
}

/// Draws each robot's path through `frames` (robot i in `PALETTE[i]`, lines `width`
/// pixels wide), its body of `radius` hollow where it started and filled where it ended.
///
/// # Examples
///
/// ```
/// use sweep_core::Pose;
/// use sweep_sim::animation::AnimationFrame;
/// use sweep_sim::picture::draw_trails;
/// use sweep_world::{SvgCanvas, SvgOptions, World};
///
/// let office = World::paper_office();
/// let frames: Vec<AnimationFrame> = (0..3)
///     .map(|k| AnimationFrame {
///         time: f64::from(k),
///         poses: vec![Pose::new(1.0 + f64::from(k), 5.0, 0.0)],
///         labels: vec![String::new()],
///     })
///     .collect();
/// let mut canvas = SvgCanvas::new(office.bounds(), SvgOptions::default());
/// draw_trails(&mut canvas, &frames, 1, 0.17, 1.5);
/// assert!(canvas.finish().contains("<polyline"));
/// ```
pub fn draw_trails(
    canvas: &mut SvgCanvas,
    frames: &[crate::animation::AnimationFrame],
    robots: usize,
    radius: Real,
    width: Real,
) {
    for i in 0..robots {
        let path: Vec<Point2> = frames
            .iter()
            .filter_map(|f| f.poses.get(i).map(sweep_core::Pose::position))
            .collect();
        let colour = PALETTE[i % PALETTE.len()];
        canvas.polyline(&path, colour, width);
        if let Some(p) = path.first() {
            canvas.circle(*p, radius, "none", colour);
        }
        if let Some(p) = path.last() {
            canvas.circle(*p, radius, colour, colour);
        }
    }
}

/// Draws `grid`'s pass counts on `canvas`: unswept floor stays as the canvas has it,
/// swept cells from pale yellow (once) to dark red (`max_passes` or more; `None` = the
/// 90th percentile of the drawn blocks, so a few hot spots do not wash out the rest).
/// Fine grids are drawn in blocks of several cells, each showing the mean pass count of
/// its swept cells. Returns the count the darkest colour stands for.
pub fn draw_heat_map(canvas: &mut SvgCanvas, grid: &CoverageGrid, max_passes: Option<u32>) -> u32 {
    let counts = grid.pass_counts();
    let (columns, rows) = (grid.columns(), grid.rows());
    let block = columns.max(rows).div_ceil(MAX_HEAT_BLOCKS).max(1);
    let cell = grid.cell();
    let origin = grid.bounds().min;
    // (row, column, mean passes) of every block with a swept cell
    let mut blocks = Vec::new();
    for r in (0..rows).step_by(block) {
        for c in (0..columns).step_by(block) {
            let (mut sum, mut n) = (0u64, 0u64);
            for rr in r..(r + block).min(rows) {
                for cc in c..(c + block).min(columns) {
                    let v = counts[rr * columns + cc];
                    if v > 0 {
                        sum += u64::from(v);
                        n += 1;
                    }
                }
            }
            if n > 0 {
                blocks.push((r, c, (sum as Real / n as Real).round().max(1.0) as u32));
            }
        }
    }
    let max = max_passes
        .unwrap_or_else(|| {
            let mut v: Vec<u32> = blocks.iter().map(|b| b.2).collect();
            v.sort_unstable();
            v.get((v.len() * 9 / 10).min(v.len().saturating_sub(1)))
                .copied()
                .unwrap_or(1)
        })
        .max(1);
    canvas.raw(r#"<g shape-rendering="crispEdges">"#);
    for (r, c, passes) in blocks {
        let min = Point2::new(origin.x + c as Real * cell, origin.y + r as Real * cell);
        let size = block as Real * cell;
        let rect = Rect {
            min,
            max: Point2::new(min.x + size, min.y + size),
        };
        canvas.rect(&rect, &heat_colour(passes, max), 0.85);
    }
    canvas.raw("</g>");
    max
}

impl CoverageRun {
    /// An SVG picture of the run over `world`: the coverage heat map (how many times
    /// each cell was passed over), the true trajectory, its start (hollow disc) and end
    /// (filled disc), and a caption with the figures.
    #[must_use]
    pub fn to_svg(&self, world: &World, options: SvgOptions) -> String {
        let mut canvas = SvgCanvas::new(world.bounds(), options);
        canvas.draw_world(world);
        let max = draw_heat_map(&mut canvas, &self.grid, None);
        let scale = canvas.scale();
        let path: Vec<Point2> = self.path.iter().map(sweep_core::Pose::position).collect();
        canvas.polyline(&path, "#1f3a93", (0.0015 * scale).max(0.6));
        let radius = 0.5 * self.grid.width();
        if let Some(start) = path.first() {
            canvas.circle(*start, radius, "none", "#1f3a93");
        }
        if let Some(end) = path.last() {
            canvas.circle(*end, radius, "#1f3a93", "#1f3a93");
        }
        let b = world.bounds();
        let m = &self.metrics;
        canvas.text(
            Point2::new(b.centre().x, b.max.y + 8.0 / scale),
            &format!(
                "{}: {:.0} cm² ({:.0} %), η {:.2}, ρ {:.2}; darkest = {max}+ passes",
                self.strategy,
                m.covered_area * 1e4,
                m.coverage * 100.0,
                m.efficiency,
                m.redundancy
            ),
            11.0,
            "#222",
        );
        canvas.finish()
    }
}

/// An SVG plot of covered area (cm²) against time (s) for several runs, one curve each,
/// with a dashed line at the free area and a legend.
///
/// # Examples
///
/// ```
/// use sweep_sim::coverage::CoverageSample;
/// use sweep_sim::picture::coverage_plot_svg;
///
/// let s = |t: f64, a: f64| CoverageSample { time: t, covered_area: a };
/// let curves = vec![("spiral".to_string(), vec![s(0.0, 0.0), s(60.0, 0.15)])];
/// let svg = coverage_plot_svg("400 × 500 mm", &curves, 0.2);
/// assert!(svg.contains("spiral") && svg.contains("<polyline"));
/// ```
#[must_use]
pub fn coverage_plot_svg(
    title: &str,
    curves: &[(String, Vec<CoverageSample>)],
    free_area: Real,
) -> String {
    let (w, h) = (640.0, 400.0);
    let (left, right, top, bottom) = (64.0, 170.0, 36.0, 48.0);
    let t_max = curves
        .iter()
        .flat_map(|(_, s)| s.iter().map(|p| p.time))
        .fold(0.0, Real::max)
        .max(1e-9);
    let a_max = curves
        .iter()
        .flat_map(|(_, s)| s.iter().map(|p| p.covered_area))
        .fold(free_area, Real::max)
        .max(1e-12)
        * 1e4
        * 1.05;
    let x = |t: Real| left + (w - left - right) * t / t_max;
    let y = |a: Real| h - bottom - (h - top - bottom) * (a * 1e4) / a_max;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r##"<rect width="{w}" height="{h}" fill="#ffffff"/>"##);
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="20" font-size="14" text-anchor="middle">{}</text>"#,
        0.5 * (left + w - right),
        escape(title)
    );
    // axes and ticks
    let _ = writeln!(
        svg,
        r##"<path d="M{left},{top} V{:.1} H{:.1}" fill="none" stroke="#333"/>"##,
        h - bottom,
        w - right
    );
    for k in 0..=5 {
        let t = t_max * Real::from(k) / 5.0;
        let a = a_max * Real::from(k) / 5.0 / 1e4;
        let _ = writeln!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle">{t:.0}</text><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{:.0}</text><line x1="{left}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#ddd"/>"##,
            x(t),
            h - bottom + 16.0,
            left - 6.0,
            y(a) + 4.0,
            a * 1e4,
            w - right,
            y(a),
            y(a)
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">time (s)</text><text x="16" y="{:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 16 {:.1})">covered (cm²)</text>"#,
        0.5 * (left + w - right),
        h - 10.0,
        0.5 * (top + h - bottom),
        0.5 * (top + h - bottom)
    );
    let _ = writeln!(
        svg,
        r##"<line x1="{left}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#555" stroke-dasharray="5 4"/><text x="{:.1}" y="{:.1}" font-size="11">free area {:.0} cm²</text>"##,
        w - right,
        y(free_area),
        y(free_area),
        w - right + 6.0,
        y(free_area) + 4.0,
        free_area * 1e4
    );
    for (i, (name, samples)) in curves.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let mut points = String::new();
        for s in samples {
            let _ = write!(points, "{:.1},{:.1} ", x(s.time), y(s.covered_area));
        }
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
            points.trim_end()
        );
        let ly = top + 18.0 * i as Real + 48.0;
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" x2="{:.1}" y1="{ly:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="3"/><text x="{:.1}" y="{:.1}" font-size="12">{}</text>"#,
            w - right + 6.0,
            w - right + 26.0,
            w - right + 30.0,
            ly + 4.0,
            escape(name)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// `text` with the characters XML gives a meaning escaped (for SVG and HTML text).
pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coverage::{CoverageRunConfig, run_coverage};
    use sweep_core::Pose;
    use sweep_coverage::HybridSpiral;
    use sweep_khepera::KheperaParams;

    #[test]
    fn heat_colours_run_from_yellow_to_dark_red() {
        assert_eq!(heat_colour(1, 8), "#ffeda0");
        assert_eq!(heat_colour(8, 8), "#800026");
        assert_eq!(heat_colour(100, 8), "#800026");
    }

    #[test]
    fn a_run_draws_a_heat_map_and_its_path() {
        let world = crate::arena(0.4, 0.5, Vec::new()).unwrap();
        let config = CoverageRunConfig {
            seconds: 10.0,
            seed: 2,
            ..Default::default()
        };
        let run = run_coverage(
            &world,
            KheperaParams::khepera_ii(),
            Pose::new(0.2, 0.25, 0.0),
            &mut HybridSpiral::default(),
            &config,
        )
        .unwrap();
        let svg = run.to_svg(
            &world,
            SvgOptions {
                scale: 1000.0,
                ..Default::default()
            },
        );
        assert!(
            svg.matches("<rect").count() > 100,
            "a heat map of many cells"
        );
        assert!(svg.contains("<polyline") && svg.contains("cm²"));
    }
}
