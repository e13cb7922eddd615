//! A seeded generator of random offices: bands of rooms either side of corridors, doors
//! with random open probabilities, and furniture.

use crate::error::Error;
use crate::spec::{DoorSpec, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
use crate::world::World;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::DoorState;

/// The largest office [`OfficeGenerator`] builds.
pub const MAX_SECTORS: usize = 100_000;

/// Parameters of a random office. The same parameters and seed give the same office,
/// bit for bit.
///
/// The office is a stack of *bands* from y = 0 upward; each band is a row of rooms, a
/// corridor cut into parts (one per column, joined by sector–sector links) and another
/// row of rooms. Every room has a door to the corridor part beside it; the top rooms of
/// a band open onto the bottom rooms of the next one through at least one door, so the
/// whole office is connected; neighbouring rooms get a door between them by chance,
/// some of them almost surely closed. The last band is cut short so that the office has
/// exactly [`OfficeGenerator::sectors`] sectors.
///
/// # Examples
///
/// ```
/// use sweep_core::Topology;
/// use sweep_world::OfficeGenerator;
///
/// let office = OfficeGenerator::new(100, 7).generate().unwrap();
/// assert_eq!(office.sector_count(), 100);
/// let again = OfficeGenerator::new(100, 7).generate().unwrap();
/// assert_eq!(office, again);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct OfficeGenerator {
    /// The number of sectors, 1..=[`MAX_SECTORS`].
    pub sectors: usize,
    /// The seed of the ChaCha8 generator.
    pub seed: u64,
    /// The range of room widths, one per column (in meters).
    pub room_width: (f64, f64),
    /// The range of room depths, one per row of rooms (in meters).
    pub room_depth: (f64, f64),
    /// The width of the corridors (in meters).
    pub corridor_width: f64,
    /// The radius of every door circle (in meters).
    pub door_radius: f64,
    /// The range of open probabilities of the doors onto corridors.
    pub open_probability: (f64, f64),
    /// The chance that two neighbouring rooms have a door between them.
    pub room_door_chance: f64,
    /// The chance that a door between rooms is almost surely closed (o = 0.02).
    pub closed_door_chance: f64,
    /// The largest number of pieces of furniture in a room.
    pub max_furniture_per_room: usize,
    /// How many start sectors to draw for a team (distinct, at most the sector count).
    pub robots: usize,
}

impl OfficeGenerator {
    /// An office of `sectors` sectors from `seed`, with the default parameters.
    #[must_use]
    pub fn new(sectors: usize, seed: u64) -> Self {
        Self {
            sectors,
            seed,
            room_width: (3.0, 5.0),
            room_depth: (3.0, 5.0),
            corridor_width: 2.0,
            door_radius: 0.45,
            open_probability: (0.5, 1.0),
            room_door_chance: 0.3,
            closed_door_chance: 0.2,
            max_furniture_per_room: 3,
            robots: 3,
        }
    }

    /// Builds the office.
    ///
    /// # Errors
    ///
    /// [`Error::TooLarge`] for more than [`MAX_SECTORS`] sectors (or none), and
    /// [`Error::InvalidNumber`] for parameters that cannot make a valid office (sizes
    /// too small for the doors, probabilities outside [0, 1]).
    pub fn generate(&self) -> Result<World, Error> {
        World::from_spec(&self.spec()?)
    }

    fn check(&self) -> Result<(), Error> {
        if self.sectors == 0 || self.sectors > MAX_SECTORS {
            return Err(Error::TooLarge {
                what: "sectors of a generated office",
                requested: self.sectors,
                limit: MAX_SECTORS,
            });
        }
        let bad = |field, value, reason| {
            Err(Error::InvalidNumber {
                object: "office generator".to_owned(),
                field,
                value,
                reason,
            })
        };
        let r = self.door_radius;
        if !(r.is_finite() && r > 0.0) {
            return bad("door_radius", r, "must be positive");
        }
        let min_size = 4.0 * r + 1.0;
        for (field, (lo, hi)) in [
            ("room_width", self.room_width),
            ("room_depth", self.room_depth),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo >= min_size && hi >= lo && hi < 1000.0) {
                return bad(
                    field,
                    lo,
                    "must be a range from 4 door radii + 1 m up to 1000 m",
                );
            }
        }
        if !(self.corridor_width.is_finite()
            && self.corridor_width >= min_size.min(2.0 * r + 0.5)
            && self.corridor_width < 1000.0)
        {
            return bad(
                "corridor_width",
                self.corridor_width,
                "too narrow for a door",
            );
        }
        let (lo, hi) = self.open_probability;
        if !(lo > 0.0 && hi <= 1.0 && lo <= hi) {
            return bad("open_probability", lo, "must be a range inside (0, 1]");
        }
        for (field, p) in [
            ("room_door_chance", self.room_door_chance),
            ("closed_door_chance", self.closed_door_chance),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return bad(field, p, "must be in [0, 1]");
            }
        }
        if self.max_furniture_per_room > 16 {
            return Err(Error::TooLarge {
                what: "furniture per room",
                requested: self.max_furniture_per_room,
                limit: 16,
            });
        }
        Ok(())
    }

    /// The description of the office, before validation.
    ///
    /// # Errors
    ///
    /// As [`OfficeGenerator::generate`].
    pub fn spec(&self) -> Result<WorldSpec, Error> {
        self.check()?;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let n = self.sectors;
        let columns = ((n as f64 / 3.0).sqrt().ceil() as usize).max(1);
        let mut xs = vec![0.0];
        for _ in 0..columns {
            let w = rng.random_range(self.room_width.0..=self.room_width.1);
            xs.push(xs[xs.len() - 1] + w);
        }
        let mut b = Builder {
            generator: self,
            xs,
            sectors: Vec::with_capacity(n),
            doors: Vec::new(),
            links: Vec::new(),
            furniture: Vec::new(),
        };
        let mut y = 0.0;
        let mut previous_top: Vec<usize> = Vec::new();
        let mut left = n;
        while left > 0 {
            let k = left.min(3 * columns);
            left -= k;
            let parts = k.div_ceil(3);
            let rooms = k - parts;
            let below = rooms.min(parts);
            let above = rooms - below;
            let depth_below = rng.random_range(self.room_depth.0..=self.room_depth.1);
            let depth_above = rng.random_range(self.room_depth.0..=self.room_depth.1);
            let corridor_low = if below > 0 { y + depth_below } else { y };
            let corridor_high = corridor_low + self.corridor_width;
            let bottom: Vec<usize> = (0..below)
                .map(|c| b.sector(c, y, corridor_low, &mut rng, true))
                .collect();
            let corridor: Vec<usize> = (0..parts)
                .map(|c| b.sector(c, corridor_low, corridor_high, &mut rng, false))
                .collect();
            let top: Vec<usize> = (0..above)
                .map(|c| {
                    b.sector(
                        c,
                        corridor_high,
                        corridor_high + depth_above,
                        &mut rng,
                        true,
                    )
                })
                .collect();
            for pair in corridor.windows(2) {
                b.links.push([b.name(pair[0]), b.name(pair[1])]);
            }
            for (c, &room) in bottom.iter().enumerate() {
                b.horizontal_door(room, corridor[c], c, corridor_low, &mut rng, false);
            }
            for (c, &room) in top.iter().enumerate() {
                b.horizontal_door(corridor[c], room, c, corridor_high, &mut rng, false);
            }
            for row in [&bottom, &top] {
                for c in 1..row.len() {
                    if rng.random_bool(self.room_door_chance) {
                        b.vertical_door(row[c - 1], row[c], c, &mut rng);
                    }
                }
            }
            // Join this band to the one below: always at column 0, by chance elsewhere.
            let lowest: &[usize] = if bottom.is_empty() {
                &corridor
            } else {
                &bottom
            };
            for (c, (&under, &over)) in previous_top.iter().zip(lowest).enumerate() {
                if c == 0 || rng.random_bool(self.room_door_chance) {
                    b.horizontal_door(under, over, c, y, &mut rng, c != 0);
                }
            }
            y = if above > 0 {
                corridor_high + depth_above
            } else {
                corridor_high
            };
            previous_top = if top.is_empty() { corridor } else { top };
        }
        let robots = self.robots.min(n);
        let mut starts: Vec<usize> = Vec::with_capacity(robots);
        while starts.len() < robots {
            let s = rng.random_range(0..n);
            if !starts.contains(&s) {
                starts.push(s);
            }
        }
        let starts = starts.into_iter().map(|s| b.name(s)).collect();
        Ok(WorldSpec {
            name: format!("random office ({n} sectors, seed {})", self.seed),
            wall_reflectivity: crate::spec::DEFAULT_WALL_REFLECTIVITY,
            sectors: b.sectors,
            doors: b.doors,
            links: b.links,
            furniture: b.furniture,
            goals: None,
            starts,
        })
    }
}

struct Builder<'a> {
    generator: &'a OfficeGenerator,
    xs: Vec<f64>,
    sectors: Vec<SectorSpec>,
    doors: Vec<DoorSpec>,
    links: Vec<[String; 2]>,
    furniture: Vec<FurnitureSpec>,
}

impl Builder<'_> {
    fn name(&self, sector: usize) -> String {
        self.sectors[sector].id.clone()
    }

    fn sector(
        &mut self,
        column: usize,
        y_low: f64,
        y_high: f64,
        rng: &mut ChaCha8Rng,
        room: bool,
    ) -> usize {
        let (x_low, x_high) = (self.xs[column], self.xs[column + 1]);
        let index = self.sectors.len();
        let cluttering = if room {
            rng.random_range(0.0..0.6)
        } else {
            rng.random_range(0.0..0.1)
        };
        self.sectors.push(SectorSpec {
            id: format!("S{}", index + 1),
            top_left: [x_low, y_high],
            bottom_right: [x_high, y_low],
            centre: None,
            cluttering,
        });
        if room {
            let pieces = rng.random_range(0..=self.generator.max_furniture_per_room);
            for k in 0..pieces {
                self.piece(index, k, [x_low, y_low, x_high, y_high], rng);
            }
        }
        index
    }

    /// A piece of furniture well inside the room, clear of the door circles.
    fn piece(&mut self, room: usize, k: usize, [x0, y0, x1, y1]: [f64; 4], rng: &mut ChaCha8Rng) {
        let margin = 2.0 * self.generator.door_radius + 0.2;
        let (ix0, iy0, ix1, iy1) = (x0 + margin, y0 + margin, x1 - margin, y1 - margin);
        let size = (ix1 - ix0).min(iy1 - iy0).min(1.5);
        if size < 0.2 {
            return;
        }
        let id = format!("{}/{k}", self.sectors[room].id);
        let reflectivity = rng.random_range(0.0..=1.0);
        let shape = match rng.random_range(0..3) {
            0 => {
                let w = rng.random_range(0.1 * size..=size);
                let h = rng.random_range(0.1 * size..=size);
                let x = rng.random_range(ix0..=ix1 - w);
                let y = rng.random_range(iy0..=iy1 - h);
                ShapeSpec::Rectangle {
                    top_left: [x, y + h],
                    bottom_right: [x + w, y],
                }
            }
            1 => {
                let r = rng.random_range(0.05 * size..=0.5 * size);
                ShapeSpec::Circle {
                    centre: [
                        rng.random_range(ix0 + r..=ix1 - r),
                        rng.random_range(iy0 + r..=iy1 - r),
                    ],
                    radius: r,
                }
            }
            _ => {
                // Points on a circle at sorted angles make a convex polygon.
                let r = rng.random_range(0.1 * size..=0.5 * size);
                let cx = rng.random_range(ix0 + r..=ix1 - r);
                let cy = rng.random_range(iy0 + r..=iy1 - r);
                let count = rng.random_range(3..=7);
                let mut angles: Vec<f64> = (0..count)
                    .map(|i| {
                        let slot = std::f64::consts::TAU / f64::from(count);
                        slot * (f64::from(i) + rng.random_range(0.1..0.9))
                    })
                    .collect();
                angles.sort_by(f64::total_cmp);
                ShapeSpec::ConvexPolygon {
                    points: angles
                        .iter()
                        .map(|a| [cx + r * a.cos(), cy + r * a.sin()])
                        .collect(),
                }
            }
        };
        self.furniture.push(FurnitureSpec {
            id,
            shape,
            reflectivity,
        });
    }

    fn open_probability(&self, rng: &mut ChaCha8Rng, may_be_closed: bool) -> f64 {
        let g = self.generator;
        if may_be_closed && rng.random_bool(g.closed_door_chance) {
            0.02
        } else {
            rng.random_range(g.open_probability.0..=g.open_probability.1)
        }
    }

    fn door_name(a: usize, b: usize) -> String {
        format!("D{},{}", a + 1, b + 1)
    }

    /// A door on the horizontal wall y between `lower` and `upper`, inside column `column`.
    fn horizontal_door(
        &mut self,
        lower: usize,
        upper: usize,
        column: usize,
        y: f64,
        rng: &mut ChaCha8Rng,
        may_be_closed: bool,
    ) {
        let r = self.generator.door_radius;
        let (x0, x1) = (self.xs[column] + 2.0 * r, self.xs[column + 1] - 2.0 * r);
        let x = rng.random_range(x0..=x1);
        let open_probability = self.open_probability(rng, may_be_closed);
        self.doors.push(DoorSpec {
            id: Self::door_name(lower, upper),
            sectors: [self.name(lower), self.name(upper)],
            centre: [x, y],
            radius: r,
            open_probability,
            state: DoorState::Unknown,
        });
    }

    /// A door on the vertical wall between neighbouring rooms `left` and `right`.
    fn vertical_door(&mut self, left: usize, right: usize, column: usize, rng: &mut ChaCha8Rng) {
        let r = self.generator.door_radius;
        let a = &self.sectors[left];
        let (y0, y1) = (a.bottom_right[1] + 2.0 * r, a.top_left[1] - 2.0 * r);
        let y = rng.random_range(y0..=y1);
        let open_probability = self.open_probability(rng, true);
        self.doors.push(DoorSpec {
            id: Self::door_name(left, right),
            sectors: [self.name(left), self.name(right)],
            centre: [self.xs[column], y],
            radius: r,
            open_probability,
            state: DoorState::Unknown,
        });
    }
}
