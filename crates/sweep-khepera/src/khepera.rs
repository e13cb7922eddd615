//! The Khepera II robot: exact differential-drive motion with contact, wheel encoders
//! and odometry, and the IR proximity sensors.

use crate::error::Error;
use crate::params::{Background, KheperaParams};
use crate::ziggurat::standard_normal;
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::error::require_positive;
use sweep_core::local::{LocalGeometry, Primitive};
use sweep_core::math::sin_cos;
use sweep_core::robot::{ContactEvent, Robot, arc_step_from};
use sweep_core::{Geometry, Point2, Pose, RayHit, Real, Rect, SensorLayout, Vector2, WheelSpeeds};

/// How far the body stays back from a surface it stops at (in meters), so rounding
/// never leaves it inside.
const SKIN: Real = 1e-9;

/// How much farther than the body's radius plus its motion (in meters) every surface
/// must be for a step to skip the sweep (covers rounding).
const SWEEP_CLEARANCE: Real = 1e-9;

/// At most this many slides along surfaces in one step.
const MAX_SLIDES: usize = 3;

/// A patch within the sensors' reach in this step, moved into the robot frame (x
/// forward, y left, origin at the centre).
#[derive(Debug, Clone, Copy, PartialEq)]
struct NearPatch {
    shape: NearShape,
    /// 1 / (floor + (1 − floor) ρ): the reflectivity rule's distance factor.
    inv_f: Real,
}

/// A [`NearPatch`]'s shape, robot frame.
#[derive(Debug, Clone, Copy, PartialEq)]
enum NearShape {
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

/// An [`IrResponse::Table`](crate::IrResponse::Table) prepared for evaluation: each
/// segment's slope, so a reading costs no division, and a bucket index into the rows.
#[derive(Debug, Clone, PartialEq)]
struct Table {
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
    sparse: bool,
}

impl Table {
    fn new(rows: &[(Real, Real)], range: Real) -> Self {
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
    fn value(&self, distance: Real) -> Real {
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
enum Response {
    /// A table.
    Table(Table),
    /// Enki's closed form (m (c − x0²), x0, c) and the range.
    Enki(Real, Real, Real, Real),
}

impl Response {
    fn new(response: &crate::IrResponse, range: Real) -> Self {
        match response {
            crate::IrResponse::Table(rows) => Self::Table(Table::new(rows, range)),
            crate::IrResponse::Enki { m, x0, c } => Self::Enki(m * (c - x0 * x0), *x0, *c, range),
        }
    }

    /// As [`IrResponse::value`](crate::IrResponse::value).
    #[allow(clippy::inline_always, reason = "in the ray loop, measured")]
    #[inline(always)]
    fn value(&self, distance: Real) -> Real {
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

/// A sensor–segment pair is skipped when no ray meets the line within range by this
/// factor of margin (the per-ray tests then decide exactly).
const REACH_SLACK: Real = 1.0 - 1e-9;

/// Buckets of the prepared response table's index.
const BUCKETS: usize = 64;

/// The fast sensing path handles up to this many sensors.
const MAX_FAST_SENSORS: usize = 16;

/// The fast sensing path handles up to this many rays per sensor.
const MAX_FAST_RAYS: usize = 8;

/// Each sensor's response before background and noise, into `out`: for each ray of its
/// fan (`N` rays a sensor, robot frame), the nearest hit among `near` within `range`
/// through `response` at the hit's distance × the ray's cosine to the axis × the patch's
/// reflectivity factor, weighted.
///
/// A segment is cast against as a line. A sensor at signed distance h from it skips it
/// when farther than `range`, when its rays all head away from the line or reach it
/// only beyond `range`, or when it lies beyond the segment's ends by more than `range`
/// (no ray can reach it then). A ray with g = ray · normal meets the line at t = −h / g
/// when h g ≤ 0, inside the segment when the hit's coordinate along it is within its
/// length, and counts when t is not beyond the nearest hit so far.
fn ray_sums<const N: usize>(
    near: &[NearPatch],
    sensors: &[Point2],
    rays: &[RayProfile],
    range: Real,
    response: &Response,
    out: &mut [Real],
) {
    let range2 = range * range;
    for ((&o, fan), out) in sensors.iter().zip(rays.chunks_exact(N)).zip(out) {
        let Ok(fan) = <&[RayProfile; N]>::try_from(fan) else {
            continue; // (chunks_exact gives N)
        };
        let mut best = [range; N];
        let mut inv = [0.0; N];
        for np in near {
            match np.shape {
                NearShape::Line {
                    a,
                    b,
                    n,
                    t,
                    len,
                    na,
                    ta,
                } => {
                    let h = o.x * n.x + o.y * n.y - na;
                    if h.abs() > range {
                        continue;
                    }
                    // g of each ray; a ray meets the line within range only if
                    // −h g ≥ h² / range (h g ≤ 0 and |h| ≤ range |g|)
                    let g: [Real; N] = std::array::from_fn(|j| fan[j].dir.dot(&n));
                    let toward = g.iter().fold(Real::NEG_INFINITY, |m, &g| m.max(-h * g));
                    if toward * range < h * h * REACH_SLACK {
                        continue;
                    }
                    let u = o.x * t.x + o.y * t.y - ta;
                    if u < -range || u > len + range {
                        continue;
                    }
                    for j in 0..N {
                        let (d, g) = (fan[j].dir, g[j]);
                        if h * g > 0.0 {
                            continue; // heading away from the line
                        }
                        if g == 0.0 {
                            // along the line: the general routine settles it
                            if let Some(tt) = along_line(a, b, o, d, best[j]) {
                                best[j] = tt;
                                inv[j] = np.inv_f;
                            }
                            continue;
                        }
                        if h.abs() > best[j] * g.abs() {
                            continue; // meets the line beyond the nearest hit so far
                        }
                        let tt = -h / g;
                        let along = u + tt * (d.x * t.x + d.y * t.y);
                        if along < 0.0 || along > len {
                            continue;
                        }
                        if tt < best[j] {
                            best[j] = tt;
                        }
                        inv[j] = np.inv_f;
                    }
                }
                NearShape::Other { primitive, lo, hi } => {
                    let dx = (lo.x - o.x).max(o.x - hi.x).max(0.0);
                    let dy = (lo.y - o.y).max(o.y - hi.y).max(0.0);
                    if dx * dx + dy * dy > range2 {
                        continue;
                    }
                    for j in 0..N {
                        if let Some(tt) = primitive.ray_distance(o, fan[j].dir, best[j]) {
                            best[j] = tt;
                            inv[j] = np.inv_f;
                        }
                    }
                }
            }
        }
        let mut sum = 0.0;
        for j in 0..N {
            if inv[j] > 0.0 {
                sum += fan[j].weight * response.value(best[j] * fan[j].cos * inv[j]);
            }
        }
        *out = sum;
    }
}

/// A ray parallel to the segment `a`–`b` (rare: left out of the hot loop).
#[cold]
#[inline(never)]
fn along_line(a: Point2, b: Point2, o: Point2, d: Vector2, max: Real) -> Option<Real> {
    Primitive::Segment { a, b }.ray_distance(o, d, max)
}

/// One ray of a sensor's fan, in the robot frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RayProfile {
    /// Unit direction in the robot frame.
    dir: Vector2,
    /// Cosine of the angle to the sensor's axis.
    cos: Real,
    /// Weight in the sensor's reading (the fan's weights sum to 1).
    weight: Real,
}

/// A Khepera II (or any robot of [`KheperaParams`]): a disc on a differential drive with
/// encoders and IR proximity sensors. Implements [`Robot`].
///
/// Every random process (motor noise, slip, IR noise, background offsets) draws from the
/// robot's own ChaCha8 RNG, seeded at construction: the same seed and commands give the
/// same run, bit for bit.
///
/// # Examples
///
/// ```
/// use sweep_core::{OpenSpace, Pose, Robot, WheelSpeeds};
/// use sweep_khepera::{Khepera, KheperaParams};
///
/// let params = KheperaParams::khepera_ii().noise_free();
/// let mut k = Khepera::new(params, Pose::default(), 7).unwrap();
/// k.set_wheel_speeds(WheelSpeeds::new(0.083, 0.083)).unwrap(); // rounds to 10 units
/// for _ in 0..100 {
///     k.advance(0.01, &OpenSpace).unwrap();
/// }
/// assert!((k.pose().x - 0.08).abs() < 1e-12); // 1 s at 80 mm/s
/// assert_eq!(k.encoder_pulses(), [1000, 1000]); // 0.08 mm each
/// assert_eq!(k.proximity(), &[0; 8]); // nothing near
/// ```
#[derive(Debug, Clone)]
pub struct Khepera {
    params: KheperaParams,
    pose: Pose,
    /// sin and cos of `pose.theta` ([`sin_cos`]).
    heading: (Real, Real),
    odometry: Pose,
    /// sin and cos of `odometry.theta` ([`sin_cos`]).
    odometry_heading: (Real, Real),
    /// Commanded speeds after quantisation and limits (m/s).
    command: WheelSpeeds,
    /// The speeds last given to `set_wheel_speeds`, of which `command` is the
    /// quantisation (NaN before the first command).
    requested: WheelSpeeds,
    /// Speeds after the acceleration limit, before noise (m/s).
    speed: WheelSpeeds,
    /// Speeds of the last step, with motor noise (m/s).
    last_speed: WheelSpeeds,
    /// Wheel travel counted by the encoders (in pulses, fractional).
    travel: [Real; 2],
    pulses: [i64; 2],
    readings: Vec<u16>,
    background: Vec<Real>,
    contacts: Vec<ContactEvent>,
    rays: Vec<RayProfile>,
    /// How far from the centre any sensor ray reaches (in meters).
    sensor_reach: Real,
    /// Each sensor's position, robot frame.
    sensors: Vec<Point2>,
    /// The sensors as published ([`Robot::sensor_layout`]).
    layout: SensorLayout,
    /// The largest speed in whole units (quantisation).
    max_units: Real,
    /// The response, prepared.
    response: Response,
    rng: ChaCha8Rng,
    local: LocalGeometry,
    /// The patches within the sensors' reach (robot frame).
    near: Vec<NearPatch>,
}

impl Khepera {
    /// A robot of `params` at `pose`, its RNG seeded with `seed`.
    ///
    /// # Errors
    ///
    /// The first bad parameter ([`KheperaParams::validate`]), or a non-finite pose.
    pub fn new(params: KheperaParams, pose: Pose, seed: u64) -> Result<Self, Error> {
        Self::with_rng(params, pose, ChaCha8Rng::seed_from_u64(seed))
    }

    /// A robot of `params` at `pose` drawing its noise from `rng` (for example a
    /// ChaCha8 stream per robot of one simulation seed).
    ///
    /// # Errors
    ///
    /// As [`Khepera::new`].
    pub fn with_rng(params: KheperaParams, pose: Pose, mut rng: ChaCha8Rng) -> Result<Self, Error> {
        params.validate()?;
        check_pose(pose)?;
        let ir = &params.ir;
        let n = ir.rays as usize;
        let mut fan = Vec::with_capacity(n);
        let sigma = ir.half_aperture.max(1e-12);
        for i in 0..n {
            let a = if n == 1 {
                0.0
            } else {
                ir.half_aperture * (2.0 * i as Real / (n - 1) as Real - 1.0)
            };
            fan.push((a, (-0.5 * (a / sigma) * (a / sigma)).exp()));
        }
        let total: Real = fan.iter().map(|f| f.1).sum();
        let mut rays = Vec::with_capacity(n * ir.mounts.len());
        let mut sensor_reach: Real = 0.0;
        for m in &ir.mounts {
            sensor_reach = sensor_reach.max(m.position.coords.norm() + ir.range);
            for &(a, w) in &fan {
                let (s, c) = (m.angle + a).sin_cos();
                rays.push(RayProfile {
                    dir: Vector2::new(c, s),
                    cos: a.cos(),
                    weight: w / total,
                });
            }
        }
        let background = match &ir.background {
            Background::Fixed(v) => v.clone(),
            Background::Uniform { min, max } => (0..ir.mounts.len())
                .map(|_| {
                    if max > min {
                        rng.random_range(*min..=*max)
                    } else {
                        *min
                    }
                })
                .collect(),
        };
        let sensors = ir.mounts.iter().map(|m| m.position).collect();
        let layout = ir.layout()?;
        let max_units = if params.speed_unit > 0.0 {
            (params.max_speed / params.speed_unit + 1e-9).floor()
        } else {
            0.0
        };
        let response = Response::new(&ir.response, ir.range);
        let mut k = Self {
            response,
            sensors,
            layout,
            max_units,
            readings: vec![0; ir.mounts.len()],
            background,
            pose,
            heading: sin_cos(pose.theta),
            odometry: pose,
            odometry_heading: sin_cos(pose.theta),
            command: WheelSpeeds::default(),
            requested: WheelSpeeds::new(Real::NAN, Real::NAN),
            speed: WheelSpeeds::default(),
            last_speed: WheelSpeeds::default(),
            travel: [0.0; 2],
            pulses: [0; 2],
            contacts: Vec::new(),
            rays,
            sensor_reach,
            rng,
            local: LocalGeometry::default(),
            near: Vec::new(),
            params,
        };
        k.readings = k.background.iter().map(|&b| k.clamp_reading(b)).collect();
        Ok(k)
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &KheperaParams {
        &self.params
    }

    /// The encoder counts of the left and right wheels since construction (pulses of
    /// [`KheperaParams::encoder_pulse`]).
    #[must_use]
    pub fn encoder_pulses(&self) -> [i64; 2] {
        self.pulses
    }

    /// Each sensor's background offset (in counts).
    #[must_use]
    pub fn background(&self) -> &[Real] {
        &self.background
    }

    /// Sets each sensor's background offset (in counts), e.g. to match a real unit.
    ///
    /// # Errors
    ///
    /// [`Error::BackgroundCount`] for a wrong length, [`Error::OutOfRange`] for an offset
    /// outside [0, saturation].
    pub fn set_background(&mut self, offsets: &[Real]) -> Result<(), Error> {
        if offsets.len() != self.readings.len() {
            return Err(Error::BackgroundCount {
                got: offsets.len(),
                expected: self.readings.len(),
            });
        }
        let max = f64::from(self.params.ir.saturation);
        for &b in offsets {
            if !(0.0..=max).contains(&b) {
                return Err(Error::OutOfRange {
                    what: "IR background",
                    value: b,
                    min: 0.0,
                    max,
                });
            }
        }
        self.background = offsets.to_vec();
        Ok(())
    }

    /// How far from the centre the sensors see (in meters): the farthest sensor's
    /// distance from the centre plus the range.
    #[must_use]
    pub fn sensor_reach(&self) -> Real {
        self.sensor_reach
    }

    fn quantise(&self, v: Real) -> Real {
        let p = &self.params;
        let v = v.clamp(-p.max_speed, p.max_speed);
        if p.speed_unit > 0.0 {
            // round half away from zero, by truncation (no libm call)
            let u = v / p.speed_unit;
            let units = ((u.abs() + 0.5) as i64) as Real;
            units.min(self.max_units).copysign(u) * p.speed_unit
        } else {
            v
        }
    }

    fn clamp_reading(&self, value: Real) -> u16 {
        (value.clamp(0.0, f64::from(self.params.ir.saturation)) + 0.5) as u16
    }

    fn gaussian(&mut self) -> Real {
        standard_normal(&mut self.rng)
    }

    /// A sample of U[low, high) from the robot's RNG, as `rng.random_range(low..high)`
    /// draws it.
    #[inline]
    fn uniform(&mut self, low: Real, high: Real) -> Real {
        let bits = self.rng.next_u64();
        // 52 random bits as a float in [1, 2), minus 1: [0, 1)
        let u = Real::from_bits((bits >> 12) | (1023 << 52)) - 1.0;
        u * (high - low) + low
    }

    /// Moves the disc from the current position by `chord`, stopping at contacts and
    /// sliding along what it meets; records the contacts.
    fn move_disc<G: Geometry + ?Sized>(&mut self, geo: &G, chord: Vector2) -> Point2 {
        let (r, start) = (self.params.radius, self.pose.position());
        sweep_disc(geo, r, start, chord, &mut self.contacts)
    }

    /// New readings from ray casts through `cast` (origin, unit direction, max
    /// distance): the generic path, for worlds that cannot list their surfaces.
    fn sense_with(&mut self, mut cast: impl FnMut(Point2, Vector2, Real) -> Option<RayHit>) {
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
    fn sense_local(&mut self) {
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
        for p in self.local.patches() {
            if p.bounding_distance_squared(centre) > reach2 {
                continue;
            }
            let inv_f = 1.0 / (floor + (1.0 - floor) * p.reflectivity.clamp(0.0, 1.0));
            let shape = match p.primitive {
                Primitive::Segment { a, b } => {
                    let (a, b) = (to_robot(a), to_robot(b));
                    let e = b - a;
                    let len = e.norm();
                    if len > 0.0 {
                        let t = e / len;
                        let n = Vector2::new(-t.y, t.x);
                        NearShape::Line {
                            a,
                            b,
                            n,
                            t,
                            len,
                            na: a.coords.dot(&n),
                            ta: a.coords.dot(&t),
                        }
                    } else {
                        NearShape::Other {
                            primitive: Primitive::Segment { a, b },
                            lo: a,
                            hi: a,
                        }
                    }
                }
                Primitive::Circle { centre, radius } => {
                    let q = to_robot(centre);
                    let r = Vector2::repeat(radius);
                    NearShape::Other {
                        primitive: Primitive::Circle { centre: q, radius },
                        lo: q - r,
                        hi: q + r,
                    }
                }
            };
            near.push(NearPatch { shape, inv_f });
        }
        let mut values = [0.0; MAX_FAST_SENSORS];
        let values = &mut values[..n];
        if !near.is_empty() {
            let range = self.params.ir.range;
            let (near, sensors, rays, r) = (&self.near, &self.sensors, &self.rays, &self.response);
            match per {
                1 => ray_sums::<1>(near, sensors, rays, range, r, values),
                2 => ray_sums::<2>(near, sensors, rays, range, r, values),
                3 => ray_sums::<3>(near, sensors, rays, range, r, values),
                4 => ray_sums::<4>(near, sensors, rays, range, r, values),
                5 => ray_sums::<5>(near, sensors, rays, range, r, values),
                6 => ray_sums::<6>(near, sensors, rays, range, r, values),
                7 => ray_sums::<7>(near, sensors, rays, range, r, values),
                _ => ray_sums::<MAX_FAST_RAYS>(near, sensors, rays, range, r, values),
            }
        }
        self.finish(values);
    }

    fn square(&self, half: Real) -> Rect {
        let c = self.pose.position();
        Rect {
            min: Point2::new(c.x - half, c.y - half),
            max: Point2::new(c.x + half, c.y + half),
        }
    }
}

/// Moves a disc of radius `r` from `start` by `chord` through `geo`, stopping at contacts
/// and sliding along what it meets; records the contacts in `contacts`.
fn sweep_disc<G: Geometry + ?Sized>(
    geo: &G,
    r: Real,
    start: Point2,
    chord: Vector2,
    contacts: &mut Vec<ContactEvent>,
) -> Point2 {
    let mut pos = start;
    let mut rem = chord;
    let mut touched = false;
    for _ in 0..MAX_SLIDES {
        let len = rem.norm();
        if len <= 0.0 {
            break;
        }
        let Some(hit) = geo.cast_disc(pos, r, rem, len) else {
            pos += rem;
            break;
        };
        touched = true;
        let dir = rem / len;
        let t = (hit.distance - SKIN).max(0.0).min(len);
        pos += dir * t;
        let mut normal = hit.normal;
        if hit.distance <= 1e-6 {
            // Already touching: a contact query gives the surface's normal more
            // reliably than a sweep of length ~0 does.
            if let Some(c) = geo.disc_contact(pos, r + 1e-6) {
                if c.normal.dot(&dir) < 0.0 {
                    normal = c.normal;
                }
            }
        }
        contacts.push(ContactEvent {
            point: pos - normal * r,
            normal,
            surface: hit.surface,
        });
        let left = dir * (len - t);
        let into = left.dot(&normal);
        rem = if into < 0.0 {
            left - normal * into
        } else {
            left
        };
    }
    // A step that met something ends where the body is free, or does not move.
    if touched && geo.disc_contact(pos, r).is_some_and(|c| c.depth > SKIN) {
        return start;
    }
    pos
}

/// The heading kept in [−π, π] (small headings keep sin and cos fast and exact).
fn wrap(theta: Real) -> Real {
    use std::f64::consts::PI;
    if (-PI..=PI).contains(&theta) {
        theta
    } else {
        sweep_core::math::wrap_angle(theta)
    }
}

/// ⌊x⌋ for |x| < 2⁶³, without a libm call.
fn floor(x: Real) -> i64 {
    let t = x as i64;
    if (t as Real) > x { t - 1 } else { t }
}

fn check_pose(pose: Pose) -> Result<(), sweep_core::Error> {
    sweep_core::error::require_finite("pose x", pose.x)?;
    sweep_core::error::require_finite("pose y", pose.y)?;
    sweep_core::error::require_finite("pose theta", pose.theta)?;
    Ok(())
}

impl Robot for Khepera {
    fn pose(&self) -> Pose {
        self.pose
    }

    fn set_pose(&mut self, pose: Pose) -> Result<(), sweep_core::Error> {
        check_pose(pose)?;
        self.pose = pose;
        self.heading = sin_cos(pose.theta);
        self.odometry = pose;
        self.odometry_heading = self.heading;
        Ok(())
    }

    fn radius(&self) -> Real {
        self.params.radius
    }

    fn wheel_base(&self) -> Real {
        self.params.wheel_base
    }

    fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), sweep_core::Error> {
        for v in [speeds.left, speeds.right] {
            if v.is_nan() {
                return Err(sweep_core::Error::NonFinite {
                    what: "wheel speed",
                    value: v,
                });
            }
        }
        // the same request (bit for bit) quantises to the same command
        if speeds.left.to_bits() == self.requested.left.to_bits()
            && speeds.right.to_bits() == self.requested.right.to_bits()
        {
            return Ok(());
        }
        self.command = WheelSpeeds::new(self.quantise(speeds.left), self.quantise(speeds.right));
        self.requested = speeds;
        Ok(())
    }

    fn commanded_wheel_speeds(&self) -> WheelSpeeds {
        self.command
    }

    fn wheel_speeds(&self) -> WheelSpeeds {
        self.last_speed
    }

    fn advance(&mut self, dt: Real, world: &dyn Geometry) -> Result<(), sweep_core::Error> {
        require_positive("time step", dt)?;
        self.contacts.clear();
        let p = &self.params;
        // Acceleration limit (zero-order hold), then motor noise.
        if p.acceleration > 0.0 {
            let dv = p.acceleration * dt;
            self.speed.left += (self.command.left - self.speed.left).clamp(-dv, dv);
            self.speed.right += (self.command.right - self.speed.right).clamp(-dv, dv);
        } else {
            self.speed = self.command;
        }
        let mut wheel = self.speed;
        if p.motor_noise > 0.0 && (wheel.left != 0.0 || wheel.right != 0.0) {
            let a = p.motor_noise;
            wheel.left *= self.uniform(1.0 - a, 1.0 + a);
            wheel.right *= self.uniform(1.0 - a, 1.0 + a);
        }
        self.last_speed = wheel;
        // Encoders count the wheels' rotation.
        let (dl, dr) = (wheel.left * dt, wheel.right * dt);
        let pulse = self.params.encoder_pulse;
        self.travel[0] += dl / pulse;
        self.travel[1] += dr / pulse;
        // The ground sees the rotation plus slip.
        let (mut gl, mut gr) = (dl, dr);
        let slip = self.params.slip;
        if slip > 0.0 {
            gl += slip * dl.abs().sqrt() * self.gaussian();
            gr += slip * dr.abs().sqrt() * self.gaussian();
        }
        let b = self.params.wheel_base;
        let (mut end, chord) = arc_step_from(&self.pose, self.heading, gl, gr, b);
        end.theta = wrap(end.theta);
        let heading = if end.theta.to_bits() == self.pose.theta.to_bits() {
            self.heading
        } else {
            sin_cos(end.theta)
        };
        // One query for the surfaces near the robot covers the motion and the sensing.
        let reach = self.sensor_reach.max(self.params.radius) + gl.abs().max(gr.abs()) + 1e-6;
        let region = self.square(reach);
        self.local.reset(region);
        if world.surfaces_in(&region, self.local.patches_mut()) {
            let (r, start) = (self.params.radius, self.pose.position());
            let clear = r + chord.norm() + SWEEP_CLEARANCE;
            let at = if self.local.all_farther_than(start, clear) {
                // nothing within reach of the swept body: it moves freely, as a sweep
                // that meets nothing moves it
                start + chord
            } else {
                sweep_disc(&self.local, r, start, chord, &mut self.contacts)
            };
            self.pose = Pose::new(at.x, at.y, end.theta);
            self.heading = heading;
            self.sense_local();
        } else {
            let at = self.move_disc(world, chord);
            self.pose = Pose::new(at.x, at.y, end.theta);
            self.heading = heading;
            self.sense_with(|o, d, m| world.cast_ray(o, d, m));
        }
        // Odometry integrates whole pulses.
        let counted = [floor(self.travel[0] + 1e-6), floor(self.travel[1] + 1e-6)];
        let delta = [counted[0] - self.pulses[0], counted[1] - self.pulses[1]];
        self.pulses = counted;
        if delta != [0, 0] {
            let (odo, _) = arc_step_from(
                &self.odometry,
                self.odometry_heading,
                delta[0] as Real * pulse,
                delta[1] as Real * pulse,
                b,
            );
            let theta = wrap(odo.theta);
            if theta.to_bits() != self.odometry.theta.to_bits() {
                self.odometry_heading = sin_cos(theta);
            }
            self.odometry = Pose::new(odo.x, odo.y, theta);
        }
        Ok(())
    }

    fn sense(&mut self, world: &dyn Geometry) {
        let region = self.square(self.sensor_reach + 1e-6);
        self.local.reset(region);
        if world.surfaces_in(&region, self.local.patches_mut()) {
            self.sense_local();
        } else {
            self.sense_with(|o, d, m| world.cast_ray(o, d, m));
        }
    }

    fn proximity(&self) -> &[u16] {
        &self.readings
    }

    fn sensor_layout(&self) -> &SensorLayout {
        &self.layout
    }

    fn odometry(&self) -> Pose {
        self.odometry
    }

    fn contacts(&self) -> &[ContactEvent] {
        &self.contacts
    }

    fn max_wheel_speed(&self) -> Real {
        self.params.max_speed
    }

    fn reflectivity(&self) -> Real {
        self.params.body_reflectivity
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sweep_core::OpenSpace;
    use sweep_core::Surface;
    use sweep_core::local::Patch;

    fn wall_at(x: Real, reflectivity: Real) -> LocalGeometry {
        let region = Rect::new(Point2::new(-10.0, -10.0), Point2::new(10.0, 10.0)).unwrap();
        LocalGeometry::new(
            region,
            vec![Patch {
                primitive: Primitive::Segment {
                    a: Point2::new(x, -5.0),
                    b: Point2::new(x, 5.0),
                },
                reflectivity,
                surface: Surface::Wall,
            }],
        )
    }

    #[test]
    fn prepared_response_matches_the_parameters() {
        // a dense table: several rows a bucket, looked up by walking
        let dense = (1..100)
            .map(|i| (f64::from(i) * 1e-3, 1000.0 / f64::from(i)))
            .collect();
        for response in [
            crate::IrResponse::k_team(),
            crate::IrResponse::webots(),
            crate::IrResponse::enki(),
            crate::IrResponse::Table(dense),
        ] {
            let fast = Response::new(&response, 0.12);
            if let (crate::IrResponse::Table(rows), Response::Table(t)) = (&response, &fast) {
                // one bucket is 1.875 mm: only the dense table needs the walk
                assert_eq!(t.sparse, rows.len() < 20);
            }
            for i in 0..14_000 {
                let d = f64::from(i) * 1e-5;
                let (a, b) = (response.value(d, 0.12), fast.value(d));
                assert!((a - b).abs() < 1e-9, "{response:?} at {d}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn speeds_are_quantised_and_limited() {
        let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 1).unwrap();
        k.set_wheel_speeds(WheelSpeeds::new(0.0831, -0.0121))
            .unwrap();
        let c = k.commanded_wheel_speeds();
        assert!((c.left - 0.080).abs() < 1e-12 && (c.right + 0.016).abs() < 1e-12);
        k.set_wheel_speeds(WheelSpeeds::new(Real::INFINITY, -5.0))
            .unwrap();
        let c = k.commanded_wheel_speeds();
        assert!((c.left - 1.016).abs() < 1e-12 && (c.right + 1.016).abs() < 1e-12);
        assert!(
            k.set_wheel_speeds(WheelSpeeds::new(Real::NAN, 0.0))
                .is_err()
        );
        assert!(k.advance(0.0, &OpenSpace).is_err());
        assert!(k.advance(Real::NAN, &OpenSpace).is_err());
        // a repeated request keeps its command; NaN is refused even as a first request
        for _ in 0..2 {
            k.set_wheel_speeds(WheelSpeeds::new(0.0831, -0.0121))
                .unwrap();
            let c = k.commanded_wheel_speeds();
            assert!((c.left - 0.080).abs() < 1e-12 && (c.right + 0.016).abs() < 1e-12);
        }
        let mut fresh = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 1).unwrap();
        let nan = WheelSpeeds::new(Real::NAN, Real::NAN);
        assert!(fresh.set_wheel_speeds(nan).is_err());
    }

    #[test]
    fn noise_draws_as_rand_does() {
        // the motor noise as `random_range`, the slip and IR noise as `StandardNormal`
        let rng = ChaCha8Rng::seed_from_u64(4);
        let params = KheperaParams::khepera_ii().noise_free();
        let mut k = Khepera::with_rng(params, Pose::default(), rng.clone()).unwrap();
        let mut rng = rng;
        for _ in 0..10_000 {
            let (a, b): (Real, Real) = (k.uniform(0.95, 1.05), rng.random_range(0.95..1.05));
            assert_eq!(a.to_bits(), b.to_bits());
            let g: Real = rng.sample(rand_distr::StandardNormal);
            assert_eq!(k.gaussian().to_bits(), g.to_bits());
        }
    }

    #[test]
    fn acceleration_ramps_the_speed() {
        let params = KheperaParams {
            acceleration: 0.2,
            ..KheperaParams::khepera_ii().noise_free()
        };
        let mut k = Khepera::new(params, Pose::default(), 1).unwrap();
        k.set_wheel_speeds(WheelSpeeds::new(0.08, 0.08)).unwrap();
        k.advance(0.1, &OpenSpace).unwrap();
        assert!((k.wheel_speeds().left - 0.02).abs() < 1e-12);
        for _ in 0..10 {
            k.advance(0.1, &OpenSpace).unwrap();
        }
        assert!((k.wheel_speeds().left - 0.08).abs() < 1e-12);
    }

    #[test]
    fn motor_noise_is_seeded_and_bounded() {
        let run = |seed| {
            let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), seed).unwrap();
            k.set_wheel_speeds(WheelSpeeds::new(0.08, 0.08)).unwrap();
            k.advance(0.01, &OpenSpace).unwrap();
            k.wheel_speeds()
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
        let w = run(5);
        assert!(w.left >= 0.08 * 0.95 && w.left <= 0.08 * 1.05);
    }

    #[test]
    fn stops_at_a_wall_and_reports_a_bump() {
        let world = wall_at(0.2, 0.9);
        let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 2).unwrap();
        k.set_wheel_speeds(WheelSpeeds::new(1.0, 1.0)).unwrap();
        let mut bumps = 0;
        for _ in 0..50 {
            k.advance(0.05, &world).unwrap();
            bumps += k.contacts().len();
            assert!(k.pose().x <= 0.2 - 0.035);
        }
        assert!(bumps > 0);
        assert!(k.pose().x > 0.2 - 0.035 - 1e-6);
        // Front sensors saturate-ish against the wall: far above the rear ones.
        let r = k.proximity();
        assert!(r[2] > 800 && r[3] > 800 && r[6] < 300);
    }

    #[test]
    fn slower_path_agrees_with_the_fast_path() {
        /// The same patches, but without the fast path.
        struct Slow(LocalGeometry);
        impl Geometry for Slow {
            fn cast_ray(&self, o: Point2, d: Vector2, m: Real) -> Option<RayHit> {
                self.0.cast_ray(o, d, m)
            }
            fn disc_contact(&self, c: Point2, r: Real) -> Option<sweep_core::DiscContact> {
                self.0.disc_contact(c, r)
            }
            fn cast_disc(
                &self,
                c: Point2,
                r: Real,
                d: Vector2,
                m: Real,
            ) -> Option<sweep_core::DiscCastHit> {
                self.0.cast_disc(c, r, d, m)
            }
            fn bounds(&self) -> Rect {
                self.0.bounds()
            }
        }
        let fast = wall_at(0.15, 0.5);
        let slow = Slow(fast.clone());
        let mut a = Khepera::new(KheperaParams::khepera_ii(), Pose::new(0.0, 0.0, 0.3), 9).unwrap();
        let mut b = a.clone();
        for k in [&mut a, &mut b] {
            k.set_wheel_speeds(WheelSpeeds::new(0.3, 0.25)).unwrap();
        }
        for _ in 0..100 {
            a.advance(0.02, &fast).unwrap();
            b.advance(0.02, &slow).unwrap();
            assert_eq!(a.pose(), b.pose());
            assert_eq!(a.proximity(), b.proximity());
        }
    }
}
