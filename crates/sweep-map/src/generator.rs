//! A floor-plan generator: random offices rendered to occupancy grids together with
//! their ground-truth room labels, so segmentation can be tested without real maps.
//!
//! An office is a corridor with a row of rooms above it and one below, each room with a
//! door to the corridor and some with a second door to the room beside them; walls
//! have random thickness, doors random widths. The furnished variant adds desks and
//! cabinets (some against walls); scan noise roughens wall faces and sprinkles specks;
//! everything outside the building is unknown.

use crate::error::Error;
use crate::grid::{Cell, OccupancyGrid};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::{Point2, Real};

/// A generated office.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FloorPlan {
    /// The map without furniture.
    pub plain: OccupancyGrid,
    /// The same map with furniture drawn in.
    pub furnished: OccupancyGrid,
    /// Ground truth, image order: 0 outside rooms, k for room k (1 = the corridor);
    /// a doorway's cells belong to the room, not the corridor.
    pub labels: Vec<u16>,
    /// The number of rooms (corridor included).
    pub room_count: usize,
    /// Door centres (in meters) and widths (in meters).
    pub doors: Vec<(Point2, Real)>,
}

/// Parameters of the generator; every random choice comes from the seed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FloorPlanGenerator {
    /// The seed: same seed, same plan, bit for bit.
    pub seed: u64,
    /// Meters per cell (default 0.05).
    pub resolution: Real,
    /// Rooms in each of the two rows (default 3 to 6, drawn per row).
    pub rooms_per_row: (usize, usize),
    /// Scan noise: the probability (per wall-face cell) of a bump or dent, and specks
    /// per square meter of free space (default 0.05).
    pub noise: Real,
    /// Pieces of furniture per room in the furnished map (default 1 to 4).
    pub furniture_per_room: (usize, usize),
}

impl FloorPlanGenerator {
    /// A generator with default parameters.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self {
            seed,
            resolution: 0.05,
            rooms_per_row: (3, 6),
            noise: 0.05,
            furniture_per_room: (1, 4),
        }
    }

    /// Renders one office.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a resolution outside [0.01, 0.2] m, an empty or
    /// reversed range, more than 50 rooms a row, or noise outside [0, 1].
    pub fn generate(&self) -> Result<FloorPlan, Error> {
        self.check()?;
        let res = self.resolution;
        let (rlo, rhi) = self.rooms_per_row;
        let (flo, fhi) = self.furniture_per_room;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let px = |m: Real| (m / res).round().max(1.0) as i64;
        let margin = px(0.5);
        let wall = px(rng.random_range(0.1..0.25)).max(2);
        let corridor = px(rng.random_range(1.4..2.4));
        let row_rooms = |rng: &mut ChaCha8Rng| {
            let k = rng.random_range(rlo..=rhi);
            let depth = px(rng.random_range(3.0..6.0));
            let widths: Vec<i64> = (0..k).map(|_| px(rng.random_range(2.5..6.0))).collect();
            (widths, depth)
        };
        let (top, top_depth) = row_rooms(&mut rng);
        let (bottom, bottom_depth) = row_rooms(&mut rng);
        let span = |ws: &[i64]| ws.iter().sum::<i64>() + wall * (ws.len() as i64 + 1);
        let length = span(&top).max(span(&bottom));
        let width = (length + 2 * margin) as usize;
        let height = (top_depth + bottom_depth + corridor + 4 * wall + 2 * margin) as usize;
        let mut canvas = Canvas {
            cells: vec![Cell::Unknown; width * height],
            labels: vec![0u16; width * height],
            width,
            height,
        };
        // The building's footprint is wall; rooms and the corridor are carved out.
        let (bx0, by0) = (margin, margin);
        let by1 = height as i64 - margin;
        canvas.fill((bx0, by0, bx0 + length, by1), Cell::Occupied, 0);
        let cy0 = by0 + wall + top_depth + wall;
        let cy1 = cy0 + corridor;
        canvas.fill((bx0 + wall, cy0, bx0 + length - wall, cy1), Cell::Free, 1);
        let mut next_label = 2u16;
        let mut doors = Vec::new();
        let mut rooms: Vec<(i64, i64, i64, i64)> = Vec::new();
        for (row, widths, depth) in [(0, &top, top_depth), (1, &bottom, bottom_depth)] {
            let (ry0, ry1) = if row == 0 {
                (cy0 - wall - depth, cy0 - wall)
            } else {
                (cy1 + wall, cy1 + wall + depth)
            };
            let mut x = bx0 + wall;
            let mut previous: Option<(i64, u16)> = None;
            for &rw in widths {
                let label = next_label;
                next_label += 1;
                canvas.fill((x, ry0, x + rw, ry1), Cell::Free, label);
                rooms.push((x, ry0, x + rw, ry1));
                // The door to the corridor, in the wall between them.
                let dw = px(rng.random_range(0.8..1.1)).min(rw - 2);
                let dx = rng.random_range(x + 1..=(x + rw - dw - 1).max(x + 1));
                let (wy0, wy1) = if row == 0 { (ry1, cy0) } else { (cy1, ry0) };
                canvas.fill((dx, wy0, dx + dw, wy1), Cell::Free, label);
                doors.push((
                    pixel_point(
                        dx as Real + 0.5 * dw as Real,
                        0.5 * (wy0 + wy1) as Real,
                        height,
                        res,
                    ),
                    dw as Real * res,
                ));
                // Sometimes a door to the previous room of the row.
                if let Some((px0, _)) = previous
                    && rng.random_bool(0.3)
                {
                    let dh = px(rng.random_range(0.8..1.0)).min(depth - 2);
                    let dy = rng.random_range(ry0 + 1..=(ry1 - dh - 1).max(ry0 + 1));
                    canvas.fill((x - wall, dy, x, dy + dh), Cell::Free, label);
                    doors.push((
                        pixel_point(
                            (x - wall) as Real + 0.5 * wall as Real,
                            dy as Real + 0.5 * dh as Real,
                            height,
                            res,
                        ),
                        dh as Real * res,
                    ));
                    let _ = px0;
                }
                previous = Some((x, label));
                x += rw + wall;
            }
        }
        let Canvas { cells, labels, .. } = canvas;
        let plain_cells = cells.clone();
        let mut plain =
            OccupancyGrid::from_cells(width, height, res, Point2::origin(), plain_cells)?;
        // Furniture: rectangles inside rooms, clear of the doors.
        let mut furnished_cells = cells;
        let room_size = Size { width, height, res };
        furnish(
            &mut rng,
            &mut furnished_cells,
            &rooms,
            &doors,
            room_size,
            (flo, fhi),
        );
        let mut furnished =
            OccupancyGrid::from_cells(width, height, res, Point2::origin(), furnished_cells)?;
        // Scan noise on both maps (the same walls, the same specks).
        let noise_seed: u64 = rng.random();
        for grid in [&mut plain, &mut furnished] {
            add_noise(grid, self.noise, noise_seed);
        }
        Ok(FloorPlan {
            plain,
            furnished,
            labels,
            room_count: usize::from(next_label - 1),
            doors,
        })
    }

    /// The first parameter out of its range, if any.
    fn check(&self) -> Result<(), Error> {
        let res = self.resolution;
        if !(0.01..=0.2).contains(&res) {
            return Err(Error::parameter(
                "resolution",
                format!("must be in [0.01, 0.2], got {res}"),
            ));
        }
        let (rlo, rhi) = self.rooms_per_row;
        if rlo == 0 || rlo > rhi || rhi > 50 {
            return Err(Error::parameter(
                "rooms_per_row",
                format!("must be 1 <= lo <= hi <= 50, got {rlo}..{rhi}"),
            ));
        }
        let (flo, fhi) = self.furniture_per_room;
        if flo > fhi || fhi > 20 {
            return Err(Error::parameter(
                "furniture_per_room",
                format!("must be lo <= hi <= 20, got {flo}..{fhi}"),
            ));
        }
        if !(0.0..=1.0).contains(&self.noise) {
            return Err(Error::parameter(
                "noise",
                format!("must be in [0, 1], got {}", self.noise),
            ));
        }
        Ok(())
    }
}

/// The grid being drawn: its cells and room labels.
struct Canvas {
    cells: Vec<Cell>,
    labels: Vec<u16>,
    width: usize,
    height: usize,
}

impl Canvas {
    /// Sets the cells of the rectangle `x0..x1` × `y0..y1` (clipped to the grid) to `c`
    /// with label `l`.
    fn fill(&mut self, (x0, y0, x1, y1): (i64, i64, i64, i64), c: Cell, l: u16) {
        for y in y0.max(0)..y1.min(self.height as i64) {
            for x in x0.max(0)..x1.min(self.width as i64) {
                let i = y as usize * self.width + x as usize;
                self.cells[i] = c;
                self.labels[i] = l;
            }
        }
    }
}

/// A grid's size in cells and its resolution (in meters a cell).
#[derive(Clone, Copy)]
struct Size {
    width: usize,
    height: usize,
    res: Real,
}

/// Furniture, `lo..=hi` rectangles a room of `rooms`, drawn into `cells`: inside the
/// room, some against a wall, none within a metre of a door.
fn furnish(
    rng: &mut ChaCha8Rng,
    furnished_cells: &mut [Cell],
    rooms: &[(i64, i64, i64, i64)],
    doors: &[(Point2, Real)],
    size: Size,
    (flo, fhi): (usize, usize),
) {
    let Size { width, height, res } = size;
    let px = |m: Real| (m / res).round().max(1.0) as i64;
    for &(x0, y0, x1, y1) in rooms {
        let count = rng.random_range(flo..=fhi);
        for _ in 0..count {
            let fw = px(rng.random_range(0.4..1.6));
            let fh = px(rng.random_range(0.4..0.8));
            let (fw, fh) = if rng.random_bool(0.5) {
                (fw, fh)
            } else {
                (fh, fw)
            };
            if fw + 2 >= x1 - x0 || fh + 2 >= y1 - y0 {
                continue;
            }
            let against_wall = rng.random_bool(0.5);
            let fx = rng.random_range(x0..=x1 - fw);
            let fy = if against_wall {
                if rng.random_bool(0.5) { y0 } else { y1 - fh }
            } else {
                rng.random_range(y0..=y1 - fh)
            };
            // Keep a metre around every door free.
            let clear = px(1.0);
            let blocks_door = doors.iter().any(|(c, _)| {
                let (cx, cy) = ((c.x / res) as i64, height as i64 - (c.y / res) as i64);
                cx + clear > fx && cx - clear < fx + fw && cy + clear > fy && cy - clear < fy + fh
            });
            if !blocks_door {
                for y in fy..fy + fh {
                    for x in fx..fx + fw {
                        furnished_cells[y as usize * width + x as usize] = Cell::Occupied;
                    }
                }
            }
        }
    }
}

fn pixel_point(x: Real, y: Real, height: usize, res: Real) -> Point2 {
    Point2::new(x * res, (height as Real - y) * res)
}

/// Bumps and dents on wall faces (probability `p` per face cell) and free-space specks
/// (`p` per square meter); the same seed gives the same noise.
fn add_noise(grid: &mut OccupancyGrid, p: Real, seed: u64) {
    if p <= 0.0 {
        return;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (w, h) = (grid.width(), grid.height());
    let snapshot: Vec<Cell> = grid.cells().to_vec();
    for row in 1..h - 1 {
        for col in 1..w - 1 {
            let i = row * w + col;
            let here = snapshot[i];
            let face = [i - 1, i + 1, i - w, i + w]
                .iter()
                .any(|&j| (snapshot[j] == Cell::Free) != (here == Cell::Free));
            if face && here != Cell::Unknown && rng.random_bool(p) {
                let flip = if here == Cell::Free {
                    Cell::Occupied
                } else {
                    Cell::Free
                };
                // A dent never opens a wall to the unknown outside.
                let touches_unknown = [i - 1, i + 1, i - w, i + w]
                    .iter()
                    .any(|&j| snapshot[j] == Cell::Unknown);
                if !(flip == Cell::Free && touches_unknown) {
                    grid.set(col, row, flip);
                }
            }
        }
    }
    let free_area = grid.free_count() as Real * grid.resolution().powi(2);
    let specks = (free_area * p).round() as usize;
    for _ in 0..specks {
        let (col, row) = (rng.random_range(0..w), rng.random_range(0..h));
        if grid.is_free(col, row) {
            grid.set(col, row, Cell::Occupied);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_plan() {
        let a = FloorPlanGenerator::new(11).generate().unwrap();
        let b = FloorPlanGenerator::new(11).generate().unwrap();
        assert_eq!(a, b);
        let c = FloorPlanGenerator::new(12).generate().unwrap();
        assert_ne!(a.plain, c.plain);
    }

    #[test]
    fn labels_cover_the_rooms_and_doors_connect_them() {
        let plan = FloorPlanGenerator::new(5).generate().unwrap();
        let g = &plan.plain;
        assert_eq!(plan.labels.len(), g.width() * g.height());
        // Every label 1..=k is used, and free cells mostly carry a label.
        for k in 1..=plan.room_count as u16 {
            assert!(plan.labels.contains(&k), "room {k}");
        }
        let free = g.free_mask();
        let labelled_free = free
            .iter()
            .zip(&plan.labels)
            .filter(|(f, l)| **f && **l != 0)
            .count();
        assert!(labelled_free as f64 > 0.95 * g.free_count() as f64);
        // The doors join everything into one free component (4-connected).
        let (_, sizes) = crate::segment::components(&free, g.width(), g.height(), false);
        let biggest = sizes.iter().max().copied().unwrap_or(0);
        assert!(biggest as f64 > 0.97 * g.free_count() as f64);
        assert!(plan.doors.len() >= plan.room_count - 1);
        assert!(plan.furnished.free_count() < g.free_count());
    }

    #[test]
    fn bad_parameters_are_refused() {
        let mut g = FloorPlanGenerator::new(1);
        g.rooms_per_row = (4, 2);
        assert!(g.generate().is_err());
        let mut g = FloorPlanGenerator::new(1);
        g.resolution = 0.0;
        assert!(g.generate().is_err());
    }
}
