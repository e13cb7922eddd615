//! An HTML page that animates a run: one self-contained file (inline SVG and a little
//! JavaScript, no network), with play/pause, a time slider, a speed choice, each robot's
//! trail, and the operator each robot is executing.

use crate::picture::{PALETTE, draw_heat_map, escape};
use core::fmt::Write as _;
use serde::{Deserialize, Serialize};
use sweep_core::{Pose, Real};
use sweep_coverage::CoverageGrid;
use sweep_world::{SvgCanvas, SvgOptions, World};

/// Where every robot is at one moment, and what it is doing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnimationFrame {
    /// Simulated time (in seconds).
    pub time: Real,
    /// The true pose of each robot.
    pub poses: Vec<Pose>,
    /// What each robot is doing (e.g. the operator in the paper's notation, "broken").
    pub labels: Vec<String>,
}

/// The most frames a page holds: longer runs are thinned evenly, so a page stays a few
/// megabytes at most.
pub const MAX_FRAMES: usize = 20_000;

/// The page: the world drawn with `options`, the final coverage heat map of `heat` (if
/// given) as a layer that can be hidden, and robots of `radii` moving through `frames`.
///
/// # Examples
///
/// ```
/// use sweep_core::Pose;
/// use sweep_sim::animation::{AnimationFrame, animation_html};
/// use sweep_world::{SvgOptions, World};
///
/// let office = World::paper_office();
/// let frames: Vec<AnimationFrame> = (0..10)
///     .map(|k| AnimationFrame {
///         time: f64::from(k),
///         poses: vec![Pose::new(1.0 + 0.1 * f64::from(k), 5.0, 0.0)],
///         labels: vec!["GT(S8, S7)".into()],
///     })
///     .collect();
/// let html = animation_html(&office, "a robot in the corridor", &[0.17], &frames, &SvgOptions::default(), None);
/// assert!(html.starts_with("<!DOCTYPE html>") && html.contains("GT(S8, S7)"));
/// assert!(!html.contains("http://") || html.contains("http://www.w3.org/2000/svg")); // no network
/// ```
#[must_use]
pub fn animation_html(
    world: &World,
    title: &str,
    radii: &[Real],
    frames: &[AnimationFrame],
    options: &SvgOptions,
    heat: Option<&CoverageGrid>,
) -> String {
    let floor = Floor {
        bounds: world.bounds(),
        draw: &|canvas| canvas.draw_world(world),
    };
    animation_html_over(&floor, title, radii, frames, options, heat)
}

/// The floor an animation plays over, for any world: the rectangle the picture spans
/// and how to draw the floor on a canvas of that rectangle (walls, doors, furniture).
///
/// # Examples
///
/// ```
/// use sweep_core::{Point2, Rect};
/// use sweep_sim::animation::{Floor, animation_html_over};
/// use sweep_world::SvgOptions;
///
/// // A 4 × 3 m room drawn as one grey rectangle.
/// let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(4.0, 3.0)).unwrap();
/// let floor = Floor { bounds, draw: &|canvas| canvas.rect(&bounds, "#ddd", 1.0) };
/// let html = animation_html_over(&floor, "an empty room", &[], &[], &SvgOptions::default(), None);
/// assert!(html.contains("#ddd"));
/// ```
pub struct Floor<'a> {
    /// The rectangle the picture spans (in meters).
    pub bounds: sweep_core::Rect,
    /// Draws the floor on a canvas of `bounds`.
    pub draw: &'a dyn Fn(&mut SvgCanvas),
}

impl core::fmt::Debug for Floor<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Floor")
            .field("bounds", &self.bounds)
            .finish_non_exhaustive()
    }
}

/// As [`animation_html`], over any floor: a segmented map, your own world.
#[must_use]
pub fn animation_html_over(
    floor: &Floor<'_>,
    title: &str,
    radii: &[Real],
    frames: &[AnimationFrame],
    options: &SvgOptions,
    heat: Option<&CoverageGrid>,
) -> String {
    let mut canvas = SvgCanvas::new(floor.bounds, options.clone());
    (floor.draw)(&mut canvas);
    let background = canvas.finish();
    let mut heat_layer = SvgCanvas::new(floor.bounds, options.clone());
    if let Some(grid) = heat {
        draw_heat_map(&mut heat_layer, grid, None);
    }
    let heat_svg = heat_layer.finish();
    let to_px = SvgCanvas::new(floor.bounds, options.clone());
    let scale = to_px.scale();
    // Thin long runs evenly.
    let stride = frames.len().div_ceil(MAX_FRAMES).max(1);
    let kept: Vec<&AnimationFrame> = frames.iter().step_by(stride).collect();
    // Intern labels.
    let mut labels: Vec<String> = Vec::new();
    let mut label_index = std::collections::HashMap::new();
    let mut data = String::from("[");
    for (k, f) in kept.iter().enumerate() {
        if k > 0 {
            data.push(',');
        }
        let _ = write!(data, "[{:.3}", f.time);
        for (i, p) in f.poses.iter().enumerate() {
            let (x, y) = to_px.to_pixels(p.position());
            let label = f.labels.get(i).map_or("", String::as_str);
            let next = label_index.len();
            let li = *label_index.entry(label.to_owned()).or_insert_with(|| {
                labels.push(label.to_owned());
                next
            });
            let _ = write!(data, ",{x:.1},{y:.1},{:.3},{li}", -p.theta);
        }
        data.push(']');
    }
    data.push(']');
    let labels_json = serde_json::to_string(&labels).unwrap_or_else(|_| "[]".into());
    let radii_px: Vec<String> = radii.iter().map(|r| format!("{:.2}", r * scale)).collect();
    let colours: Vec<String> = (0..radii.len())
        .map(|i| format!("\"{}\"", PALETTE[i % PALETTE.len()]))
        .collect();
    let (w, h) = to_px.size();
    let end = kept.last().map_or(0.0, |f| f.time);
    let title = escape(title);
    format!(
        r##"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 12px; background: #fafafa; color: #222; }}
#stage {{ position: relative; width: {w:.0}px; height: {h:.0}px; }}
#stage > svg {{ position: absolute; left: 0; top: 0; }}
#controls {{ margin: 8px 0; display: flex; gap: 10px; align-items: center; }}
#slider {{ width: 420px; }}
#status {{ font-family: monospace; white-space: pre; }}
</style></head>
<body>
<h3>{title}</h3>
<div id="controls">
<button id="play">pause</button>
<input id="slider" type="range" min="0" max="{end:.3}" step="0.01" value="0">
<label>speed <select id="speed"><option>10</option><option selected>50</option><option>200</option><option>1000</option></select>×</label>
<label><input id="heat" type="checkbox" checked> coverage (end of run)</label>
<span id="clock">t = 0.0 s</span>
</div>
<div id="stage">
{background}
<div id="heatlayer" style="position:absolute;left:0;top:0;opacity:0.55">{heat_svg}</div>
<svg id="robots" xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.2} {h:.2}"></svg>
</div>
<div id="status"></div>
<script>
"use strict";
const FRAMES = {data};
const LABELS = {labels_json};
const RADII = [{radii}];
const COLOURS = [{colours}];
const N = RADII.length;
const NS = "http://www.w3.org/2000/svg";
const layer = document.getElementById("robots");
const trails = [], bodies = [], noses = [];
for (let i = 0; i < N; i++) {{
  const trail = document.createElementNS(NS, "polyline");
  trail.setAttribute("fill", "none"); trail.setAttribute("stroke", COLOURS[i]);
  trail.setAttribute("stroke-width", "1.5"); trail.setAttribute("opacity", "0.7");
  layer.appendChild(trail); trails.push(trail);
  const body = document.createElementNS(NS, "circle");
  body.setAttribute("r", RADII[i]); body.setAttribute("fill", COLOURS[i]);
  body.setAttribute("fill-opacity", "0.8"); body.setAttribute("stroke", "#000");
  layer.appendChild(body); bodies.push(body);
  const nose = document.createElementNS(NS, "line");
  nose.setAttribute("stroke", "#fff"); nose.setAttribute("stroke-width", "2");
  layer.appendChild(nose); noses.push(nose);
}}
function frameAt(t) {{
  let lo = 0, hi = FRAMES.length - 1;
  while (lo < hi) {{ const mid = (lo + hi + 1) >> 1; if (FRAMES[mid][0] <= t) lo = mid; else hi = mid - 1; }}
  return lo;
}}
function draw(t) {{
  if (FRAMES.length === 0) return;
  const k = frameAt(t), f = FRAMES[k];
  let status = "";
  for (let i = 0; i < N; i++) {{
    const x = f[1 + 4 * i], y = f[2 + 4 * i], a = f[3 + 4 * i], label = LABELS[f[4 + 4 * i]];
    bodies[i].setAttribute("cx", x); bodies[i].setAttribute("cy", y);
    noses[i].setAttribute("x1", x); noses[i].setAttribute("y1", y);
    noses[i].setAttribute("x2", x + RADII[i] * Math.cos(a)); noses[i].setAttribute("y2", y + RADII[i] * Math.sin(a));
    const pts = [];
    for (let j = Math.max(0, k - 4000); j <= k; j++) pts.push(FRAMES[j][1 + 4 * i] + "," + FRAMES[j][2 + 4 * i]);
    trails[i].setAttribute("points", pts.join(" "));
    status += "robot " + (i + 1) + ": " + label + "\n";
  }}
  document.getElementById("clock").textContent = "t = " + f[0].toFixed(1) + " s";
  document.getElementById("status").textContent = status;
  document.body.dataset.frame = String(k);
}}
let t = 0, playing = true, last = null;
const slider = document.getElementById("slider"), speed = document.getElementById("speed");
document.getElementById("play").onclick = () => {{ playing = !playing; document.getElementById("play").textContent = playing ? "pause" : "play"; last = null; }};
slider.oninput = () => {{ t = parseFloat(slider.value); draw(t); }};
document.getElementById("heat").onchange = (e) => {{ document.getElementById("heatlayer").style.display = e.target.checked ? "" : "none"; }};
// A timer rather than requestAnimationFrame: it also runs in a headless browser's
// virtual time, and 30 updates a second are plenty for a plan view.
function tick() {{
  const now = performance.now();
  if (playing && last !== null) {{
    t += (now - last) / 1000 * parseFloat(speed.value);
    if (t > {end:.3}) t = 0;
    slider.value = t;
    draw(t);
  }}
  last = now;
}}
draw(0);
setInterval(tick, 33);
</script>
</body></html>
"##,
        radii = radii_px.join(","),
        colours = colours.join(","),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(n: usize) -> Vec<AnimationFrame> {
        (0..n)
            .map(|k| AnimationFrame {
                time: k as Real * 0.1,
                poses: vec![Pose::new(1.0, 5.0, 0.0), Pose::new(2.0, 5.0, 1.0)],
                labels: vec![
                    "W".into(),
                    if k < n / 2 {
                        "CL(S1)".into()
                    } else {
                        "broken".into()
                    },
                ],
            })
            .collect()
    }

    #[test]
    fn labels_are_interned_and_long_runs_thinned() {
        let office = World::paper_office();
        let html = animation_html(
            &office,
            "t",
            &[0.17, 0.17],
            &frames(50_000),
            &SvgOptions::default(),
            None,
        );
        assert_eq!(html.matches("CL(S1)").count(), 1);
        let data = html
            .split("const FRAMES = ")
            .nth(1)
            .unwrap()
            .split(";\n")
            .next()
            .unwrap();
        let parsed: Vec<Vec<f64>> = serde_json::from_str(data).unwrap();
        assert!(parsed.len() <= MAX_FRAMES && parsed.len() >= MAX_FRAMES / 2);
        assert_eq!(parsed[0].len(), 1 + 4 * 2);
    }

    #[test]
    fn titles_are_escaped() {
        let office = World::paper_office();
        let html = animation_html(&office, "<b>&", &[0.17], &[], &SvgOptions::default(), None);
        assert!(html.contains("&lt;b&gt;&amp;") && !html.contains("<b>&"));
    }
}
