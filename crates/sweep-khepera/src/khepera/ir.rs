//! The IR proximity sensors: the response tables and the sensing of the robot's
//! surroundings.

use super::Khepera;
use super::lanes::{Cast, MAX_FAST_RAYS, MAX_FAST_SENSORS, ray_sums};
use crate::ziggurat::standard_normal;
use sweep_core::local::Primitive;
use sweep_core::{Point2, RayHit, Real, Rect, Vector2};

/// A patch within the sensors' reach in this step, moved into the robot frame (x
/// forward, y left, origin at the centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct NearPatch {
    pub(super) shape: NearShape,
    /// 1 / (floor + (1 − floor) ρ): the reflectivity rule's distance factor.
    pub(super) inv_f: Real,
}

/// A [`NearPatch`]'s shape, robot frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum NearShape {
    /// A segment of positive length from `a` to `b`: its unit normal `n` and unit
    /// direction `t` (`b − a` over its length `len`), and the offsets `na` = n·a and
    /// `ta` = t·a of its line.
    Line {
        a: Point2,
        b: Point2,
        n: Vector2,
        t: Vector2,
        len: Real,
        na: Real,
        ta: Real,
    },
    /// A circle, or a segment of no length, with its bounding box.
    Other {
        primitive: Primitive,
        lo: Point2,
        hi: Point2,
    },
}

impl NearShape {
    /// The shape of `primitive` (robot frame).
    #[allow(clippy::inline_always, reason = "once a patch a step, measured")]
    #[inline(always)]
    pub(super) fn new(primitive: Primitive) -> Self {
        match primitive {
            Primitive::Segment { a, b } => {
                let e = b - a;
                let len = e.norm();
                if len > 0.0 {
                    let t = e / len;
                    let n = Vector2::new(-t.y, t.x);
                    Self::Line {
                        a,
                        b,
                        n,
                        t,
                        len,
                        na: a.coords.dot(&n),
                        ta: a.coords.dot(&t),
                    }
                } else {
                    Self::Other {
                        primitive,
                        lo: a,
                        hi: a,
                    }
                }
            }
            Primitive::Circle { centre, radius } => {
                let r = Vector2::repeat(radius);
                Self::Other {
                    primitive,
                    lo: centre - r,
                    hi: centre + r,
                }
            }
        }
    }
}

/// An [`IrResponse::Table`](crate::IrResponse::Table) prepared for evaluation: each
/// segment's slope, so a reading costs no division, and a bucket index into the rows.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Table {
    /// Rows (distance, value, slope to the next row; the last row's slope is the taper
    /// to 0 at the range), after a flat row 1 m before the first (the first row's value
    /// applies below it) and before a sentinel row at distance +∞.
    rows: Vec<(Real, Real, Real)>,
    /// The range.
    range: Real,
    /// [`BUCKETS`] / range: a distance's bucket is ⌊distance × scale⌋.
    scale: Real,
    /// For each bucket j, the last row whose own bucket is below j (0 if none): every
    /// distance of bucket j lies beyond it, and below every row of a later bucket.
    buckets: [u8; BUCKETS],
    /// Whether no bucket holds two rows: then the row that applies is the bucket's row
    /// or the next one, with no walk.
    pub(super) sparse: bool,
}

impl Table {
    pub(super) fn new(rows: &[(Real, Real)], range: Real) -> Self {
        let mut out = Vec::with_capacity(rows.len() + 2);
        if let Some(&(d0, v0)) = rows.first() {
            out.push((d0 - 1.0, v0, 0.0));
        }
        for (i, &(d, v)) in rows.iter().enumerate() {
            let slope = match rows.get(i + 1) {
                Some(&(dn, vn)) => (vn - v) / (dn - d),
                None if range > d => -v / (range - d),
                None => 0.0,
            };
            out.push((d, v, slope));
        }
        let scale = BUCKETS as Real / range;
        let bucket_of = |d: Real| (d * scale) as u32 as usize;
        let mut buckets = [0u8; BUCKETS];
        let mut small = u8::try_from(out.len()).is_ok();
        for (j, b) in buckets.iter_mut().enumerate() {
            let k = out.iter().rposition(|r| bucket_of(r.0) < j).unwrap_or(0);
            small &= u8::try_from(k).is_ok();
            *b = k as u8;
        }
        // (a distance's bucket is clamped to the last one, so rows are too)
        let clamped = |d: Real| bucket_of(d).min(BUCKETS - 1);
        let sparse = small && out.windows(2).all(|w| clamped(w[0].0) != clamped(w[1].0));
        if out.is_empty() {
            out.push((0.0, 0.0, 0.0)); // no rows (refused by validation): reads 0
        }
        out.push((Real::INFINITY, 0.0, 0.0));
        Self {
            rows: out,
            range,
            scale,
            buckets,
            sparse,
        }
    }

    /// As [`IrResponse::value`](crate::IrResponse::value).
    #[allow(clippy::inline_always, reason = "in the ray loop, measured")]
    #[inline(always)]
    pub(super) fn value(&self, distance: Real) -> Real {
        if distance >= self.range {
            return 0.0;
        }
        // The last row below `distance` (the flat row 0, which also serves distances
        // below it): its bucket's row is below it (the bucket of a distance is
        // monotone in it); walk forward over the rows of its own bucket (at most one
        // when sparse); the sentinel row stops the walk.
        let j = ((distance * self.scale) as u32 as usize).min(BUCKETS - 1);
        let mut k = usize::from(self.buckets[j]);
        if self.sparse {
            if self.rows.get(k + 1).is_some_and(|r| r.0 < distance) {
                k += 1;
            }
        } else {
            while self.rows.get(k + 1).is_some_and(|r| r.0 < distance) {
                k += 1;
            }
        }
        let (d, v, slope) = self.rows[k];
        (v + slope * (distance - d)).max(0.0)
    }
}

/// An [`IrResponse`](crate::IrResponse) prepared for evaluation.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Response {
    /// A table.
    Table(Table),
    /// Enki's closed form (m (c − x0²), x0, c) and the range.
    Enki(Real, Real, Real, Real),
}

impl Response {
    pub(super) fn new(response: &crate::IrResponse, range: Real) -> Self {
        match response {
            crate::IrResponse::Table(rows) => Self::Table(Table::new(rows, range)),
            crate::IrResponse::Enki { m, x0, c } => Self::Enki(m * (c - x0 * x0), *x0, *c, range),
        }
    }

    /// As [`IrResponse::value`](crate::IrResponse::value).
    #[allow(clippy::inline_always, reason = "in the ray loop, measured")]
    #[inline(always)]
    pub(super) fn value(&self, distance: Real) -> Real {
        match self {
            Self::Table(t) => t.value(distance),
            &Self::Enki(k, x0, c, range) => enki(k, x0, c, range, distance),
        }
    }
}

/// Enki's closed form, prepared as in [`Response::Enki`].
#[allow(clippy::inline_always, reason = "in the ray loop, measured")]
#[inline(always)]
fn enki(k: Real, x0: Real, c: Real, range: Real, distance: Real) -> Real {
    if distance >= range {
        return 0.0;
    }
    let x = distance.max(0.0);
    k / (x * x - 2.0 * x0 * x + c)
}

/// Buckets of the prepared response table's index.
const BUCKETS: usize = 64;

/// One ray of a sensor's fan, in the robot frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RayProfile {
    /// Unit direction in the robot frame.
    pub(super) dir: Vector2,
    /// Cosine of the angle to the sensor's axis.
    pub(super) cos: Real,
    /// Weight in the sensor's reading (the fan's weights sum to 1).
    pub(super) weight: Real,
}

impl Khepera {
    /// New readings from ray casts through `cast` (origin, unit direction, max
    /// distance): the generic path, for worlds that cannot list their surfaces.
    pub(super) fn sense_with(
        &mut self,
        mut cast: impl FnMut(Point2, Vector2, Real) -> Option<RayHit>,
    ) {
        let per = self.params.ir.rays as usize;
        let (s, c) = self.heading;
        let (px, py) = (self.pose.x, self.pose.y);
        let mut values = Vec::with_capacity(self.readings.len());
        for (p, fan) in self.sensors.iter().zip(self.rays.chunks_exact(per)) {
            let range = self.params.ir.range;
            let origin = Point2::new(px + c * p.x - s * p.y, py + s * p.x + c * p.y);
            let mut value = 0.0;
            for ray in fan {
                let dir =
                    Vector2::new(c * ray.dir.x - s * ray.dir.y, s * ray.dir.x + c * ray.dir.y);
                if let Some(hit) = cast(origin, dir, range) {
                    value += ray.weight * self.ray_value(hit.distance, ray.cos, hit.reflectivity);
                }
            }
            values.push(value);
        }
        self.finish(&values);
    }

    /// The response to one ray's hit at `distance` meters on a surface of
    /// `reflectivity`, `cos` being the cosine of the ray's angle to the sensor axis.
    #[inline]
    fn ray_value(&self, distance: Real, cos: Real, reflectivity: Real) -> Real {
        let floor = self.params.ir.reflectivity_floor;
        let f = floor + (1.0 - floor) * reflectivity.clamp(0.0, 1.0);
        self.response.value(distance * cos / f)
    }

    /// Adds background and noise to each sensor's value (`values`, in sensor order),
    /// saturates and stores the readings.
    #[allow(clippy::inline_always, reason = "once a step, measured")]
    #[inline(always)]
    fn finish(&mut self, values: &[Real]) {
        let ir = &self.params.ir;
        let (nc, nr) = (ir.noise_counts, ir.noise_relative);
        // round half up of a value clamped to [0, saturation]: r + ½ capped at
        // saturation + ½, then truncated (the conversion saturates below at 0, and
        // takes NaN to 0)
        let top = f64::from(ir.saturation) + 0.5;
        let round = |r: Real| {
            let v = r + 0.5;
            (if v > top { top } else { v }) as u16
        };
        let readings = self.readings.iter_mut().zip(&self.background).zip(values);
        if nr > 0.0 {
            for ((reading, &b), &value) in readings {
                let sigma = (nc * nc + (nr * value) * (nr * value)).sqrt();
                *reading = round(b + value + standard_normal(&mut self.rng) * sigma);
            }
        } else if nc > 0.0 {
            for ((reading, &b), &value) in readings {
                *reading = round(b + value + standard_normal(&mut self.rng) * nc);
            }
        } else {
            for ((reading, &b), &value) in readings {
                *reading = round(b + value);
            }
        }
    }

    /// Senses through the local patch set (`self.local`), in the robot frame: the
    /// patches within the sensors' reach are moved into it once, so the sensors'
    /// positions and rays are constants, and each ray is cast against each patch that
    /// its sensor can reach ([`ray_sums`]).
    pub(super) fn sense_local(&mut self) {
        let n = self.readings.len();
        let per = self.params.ir.rays as usize;
        if n > MAX_FAST_SENSORS || per > MAX_FAST_RAYS {
            // more sensors or rays than the fixed buffers hold: the general path
            let local = std::mem::take(&mut self.local);
            self.sense_with(|o, d, m| local.cast_ray_among(None, o, d, m));
            self.local = local;
            return;
        }
        let (px, py) = (self.pose.x, self.pose.y);
        let centre = Point2::new(px, py);
        let reach2 = self.sensor_reach * self.sensor_reach;
        let (s, c) = self.heading;
        // world frame to robot frame
        let to_robot = |p: Point2| {
            let (dx, dy) = (p.x - px, p.y - py);
            Point2::new(c * dx + s * dy, c * dy - s * dx)
        };
        let floor = self.params.ir.reflectivity_floor;
        let near = &mut self.near;
        near.clear();
        // the last reflectivity's factor (bits, factor): patches mostly share one
        let mut last_inv: Option<(u64, Real)> = None;
        for p in self.local.patches() {
            if p.bounding_distance_squared(centre) > reach2 {
                continue;
            }
            let bits = p.reflectivity.to_bits();
            let inv_f = match last_inv {
                Some((b, inv)) if b == bits => inv,
                _ => {
                    let inv = 1.0 / (floor + (1.0 - floor) * p.reflectivity.clamp(0.0, 1.0));
                    last_inv = Some((bits, inv));
                    inv
                }
            };
            let shape = NearShape::new(match p.primitive {
                Primitive::Segment { a, b } => Primitive::Segment {
                    a: to_robot(a),
                    b: to_robot(b),
                },
                Primitive::Circle { centre, radius } => Primitive::Circle {
                    centre: to_robot(centre),
                    radius,
                },
            });
            near.push(NearPatch { shape, inv_f });
        }
        let mut values = [0.0; MAX_FAST_SENSORS];
        let values = &mut values[..n];
        if !near.is_empty() {
            let range = self.params.ir.range;
            let cast = Cast {
                near: &self.near,
                lanes: &self.lanes,
                rays: &self.rays,
                range,
                response: &self.response,
            };
            match per {
                1 => ray_sums::<1>(&cast, values),
                2 => ray_sums::<2>(&cast, values),
                3 => ray_sums::<3>(&cast, values),
                4 => ray_sums::<4>(&cast, values),
                5 => ray_sums::<5>(&cast, values),
                6 => ray_sums::<6>(&cast, values),
                7 => ray_sums::<7>(&cast, values),
                _ => ray_sums::<MAX_FAST_RAYS>(&cast, values),
            }
        }
        self.finish(values);
    }

    pub(super) fn square(&self, half: Real) -> Rect {
        let c = self.pose.position();
        Rect {
            min: Point2::new(c.x - half, c.y - half),
            max: Point2::new(c.x + half, c.y + half),
        }
    }
}
