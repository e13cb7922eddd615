//! Voronoi segmentation: the free space's generalised Voronoi diagram (the cells whose
//! two nearest obstacle points lie on opposite sides), cut at its narrow points
//! ("critical points") by a line to each of the two nearest obstacle points; the pieces
//! are rooms, and pieces too small to be rooms merge into a neighbour.

use super::common::{components, finish, for_neighbours};
use super::{Crop, RoomParams, Segmentation, Segmenter, cell_area};
use crate::distance::{NO_SITE, squared_edt_to_walls};
use crate::error::Error;
use crate::grid::OccupancyGrid;

/// Voronoi-graph room segmentation (the survey's most precise method, our own
/// implementation of its idea).
///
/// A cell is on the Voronoi graph when a 4-neighbour's nearest obstacle point is far
/// from its own and the two lie on opposite sides (seen from the cell, at least 120°
/// apart). A graph cell is critical when the passage there is at most
/// [`RoomParams::max_door_width`] wide, no graph cell within
/// [`VoronoiSegmenter::critical_spacing`] is narrower, and the free space is clearly
/// wider on both sides of the cut (by [`VoronoiSegmenter::widening`]).
///
/// # Examples
///
/// ```
/// use sweep_map::{FloorPlanGenerator, Segmenter, VoronoiSegmenter};
/// let plan = FloorPlanGenerator::new(3).generate().unwrap();
/// let seg = VoronoiSegmenter::default().segment(&plan.plain).unwrap();
/// assert!(seg.room_count >= 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct VoronoiSegmenter {
    /// Room limits.
    pub params: RoomParams,
    /// Critical points closer than this (in meters) are one: the narrowest wins.
    pub critical_spacing: f64,
    /// How much wider (in meters, half-width) the free space must be on both sides of a
    /// critical point's cut.
    pub widening: f64,
}

impl Default for VoronoiSegmenter {
    fn default() -> Self {
        Self {
            params: RoomParams::new(1.5, 150.0, 1.3),
            critical_spacing: 0.8,
            widening: 0.2,
        }
    }
}

impl VoronoiSegmenter {
    /// A segmenter with these limits and the default critical-point rules.
    #[must_use]
    pub fn new(params: RoomParams) -> Self {
        Self {
            params,
            ..Self::default()
        }
    }
}

/// The largest distance value within `radius` cells of (x, y) (a square window).
fn window_max(d: &[f32], w: usize, h: usize, x: f64, y: f64, radius: f64) -> f64 {
    let (x0, x1) = (
        (x - radius).floor().max(0.0) as usize,
        ((x + radius).ceil() as usize).min(w - 1),
    );
    let (y0, y1) = (
        (y - radius).floor().max(0.0) as usize,
        ((y + radius).ceil() as usize).min(h - 1),
    );
    if x < -radius || y < -radius || x0 > x1 || y0 > y1 {
        return 0.0;
    }
    let mut m: f64 = 0.0;
    for yy in y0..=y1 {
        for xx in x0..=x1 {
            m = m.max(f64::from(d[yy * w + xx]));
        }
    }
    m
}

/// Draws a 4-connected line from `a` to `b` (cell coordinates) into `cut`, over free
/// cells only.
fn draw_cut(cut: &mut [bool], free: &[bool], w: usize, a: (i64, i64), b: (i64, i64)) {
    let (mut x, mut y) = a;
    let (dx, dy) = ((b.0 - a.0).abs(), (b.1 - a.1).abs());
    let (sx, sy) = ((b.0 - a.0).signum(), (b.1 - a.1).signum());
    let mut err = dx - dy;
    for _ in 0..=(dx + dy) {
        let i = y as usize * w + x as usize;
        if free[i] {
            cut[i] = true;
        }
        if (x, y) == b {
            break;
        }
        // 4-connected: step in one axis at a time.
        if 2 * err > -dy && (2 * err >= dx || dx > dy) {
            err -= dy;
            x += sx;
        } else {
            err += dx;
            y += sy;
        }
    }
}

impl Segmenter for VoronoiSegmenter {
    fn name(&self) -> &'static str {
        "voronoi"
    }

    fn segment(&self, grid: &OccupancyGrid) -> Result<Segmentation, Error> {
        self.params.check()?;
        let (crop, free) = Crop::of(grid);
        let (w, h) = (crop.width, crop.height);
        let res = grid.resolution();
        let (d2, feat) = squared_edt_to_walls(&free, w, h, true);
        let d: Vec<f32> = d2.iter().map(|v| v.sqrt()).collect();
        let pos = |i: u32| ((i as usize % w) as f64, (i as usize / w) as f64);
        let max_half = 0.5 * self.params.max_door_width / res;
        // Candidates: Voronoi cells narrow enough to be a door, with their second basis.
        let mut candidates: Vec<(usize, u32)> = Vec::new();
        for i in 0..free.len() {
            if !free[i] || d[i] < 1.5 || f64::from(d[i]) > max_half + 0.5 || feat[i] == NO_SITE {
                continue;
            }
            // Quick test: a 4-neighbour's nearest obstacle is at least d away from ours.
            let (fx, fy) = pos(feat[i]);
            let mut far = false;
            for j in [i.wrapping_sub(1), i + 1, i.wrapping_sub(w), i + w] {
                if let Some(&f) = feat.get(j)
                    && f != NO_SITE
                    && f != feat[i]
                {
                    let (gx, gy) = pos(f);
                    far |= (gx - fx).powi(2) + (gy - fy).powi(2) >= f64::from(d2[i]);
                }
            }
            if !far {
                continue;
            }
            let (px, py) = ((i % w) as f64, (i / w) as f64);
            let (ax, ay) = (fx - px, fy - py);
            let mut best: Option<(f64, u32)> = None;
            for_neighbours(i, w, h, true, |j| {
                let f = feat[j];
                if !free[j] || f == NO_SITE || f == feat[i] {
                    return;
                }
                let (gx, gy) = pos(f);
                let (bx, by) = (gx - px, gy - py);
                let cos =
                    (ax * bx + ay * by) / ((ax * ax + ay * ay).sqrt() * (bx * bx + by * by).sqrt());
                if cos < -0.5 && best.is_none_or(|(c, _)| cos < c) {
                    best = Some((cos, f));
                }
            });
            if let Some((_, f)) = best {
                candidates.push((i, f));
            }
        }
        // Narrowest first; a candidate survives when no narrower one is near and the
        // space widens on both sides of its cut.
        candidates.sort_by(|a, b| d[a.0].total_cmp(&d[b.0]).then(a.0.cmp(&b.0)));
        let spacing = self.critical_spacing / res;
        let widen = self.widening / res;
        let mut accepted: Vec<usize> = Vec::new();
        let mut cut = vec![false; free.len()];
        let bucket = spacing.max(1.0);
        let mut buckets: std::collections::HashMap<(i64, i64), Vec<usize>> =
            std::collections::HashMap::new();
        for &(i, f2) in &candidates {
            let (px, py) = ((i % w) as f64, (i / w) as f64);
            let key = ((px / bucket) as i64, (py / bucket) as i64);
            let near = (-1..=1).any(|bx| {
                (-1..=1).any(|by| {
                    buckets.get(&(key.0 + bx, key.1 + by)).is_some_and(|v| {
                        v.iter().any(|&k| {
                            let (kx, ky) = ((k % w) as f64, (k / w) as f64);
                            (kx - px).powi(2) + (ky - py).powi(2) < spacing * spacing
                        })
                    })
                })
            });
            if near {
                continue;
            }
            // The passage runs across the cut line feat -> f2.
            let (ax, ay) = pos(feat[i]);
            let (bx, by) = pos(f2);
            let (cx, cy) = (bx - ax, by - ay);
            let len = (cx * cx + cy * cy).sqrt().max(1e-9);
            let (nx, ny) = (-cy / len, cx / len);
            let reach = (2.0 * f64::from(d[i])).max(0.5 / res);
            let look = |s: f64| {
                window_max(
                    &d,
                    w,
                    h,
                    px + nx * reach * s,
                    py + ny * reach * s,
                    0.5 * reach,
                )
            };
            let need = f64::from(d[i]) + widen;
            if look(1.0) < need || look(-1.0) < need {
                continue;
            }
            accepted.push(i);
            buckets.entry(key).or_default().push(i);
            let p = (px as i64, py as i64);
            draw_cut(&mut cut, &free, w, p, (ax as i64, ay as i64));
            draw_cut(&mut cut, &free, w, p, (bx as i64, by as i64));
        }
        let pieces: Vec<bool> = free.iter().zip(&cut).map(|(&f, &c)| f && !c).collect();
        let (labels, _) = components(&pieces, w, h, true);
        let a = cell_area(grid);
        let min_cells = (self.params.min_room_area / a).ceil() as usize;
        Ok(crop.expand(&finish(labels, &free, w, h, min_cells)))
    }
}
