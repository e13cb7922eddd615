//! The Khepera II robot: exact differential-drive motion with contact, wheel encoders
//! and odometry, and the IR proximity sensors.

use crate::error::Error;
use crate::params::{Background, KheperaParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use sweep_core::error::require_positive;
use sweep_core::local::{LocalGeometry, Patch, Primitive};
use sweep_core::robot::{ContactEvent, Robot, arc_step};
use sweep_core::{Geometry, Point2, Pose, RayHit, Real, Rect, Vector2, WheelSpeeds};

/// How far the body stays back from a surface it stops at (in meters), so rounding
/// never leaves it inside.
const SKIN: Real = 1e-9;

/// At most this many slides along surfaces in one step.
const MAX_SLIDES: usize = 3;

/// A patch within the sensors' reach in this step, with its bounding box and, for a
/// segment, its line (a point and the unit normal).
#[derive(Debug, Clone, Copy, PartialEq)]
struct NearPatch {
    patch: Patch,
    /// 1 / (floor + (1 − floor) ρ): the reflectivity rule's distance factor.
    inv_f: Real,
    lo: Point2,
    hi: Point2,
    line: Option<(Point2, Vector2)>,
}

/// An [`IrResponse`](crate::IrResponse) prepared for evaluation: a table with each
/// segment's slope, so a reading costs no division.
#[derive(Debug, Clone, PartialEq)]
enum Response {
    /// Rows (distance, value, slope to the next row; the last row's slope is the
    /// taper to 0 at the range), the range, and a bucket index: for bucket j of width
    /// range / [`BUCKETS`], the last row whose distance is below j × width.
    Table(Vec<(Real, Real, Real)>, Real, Vec<u16>),
    /// Enki's closed form (m (c − x0²), x0, c) and the range.
    Enki(Real, Real, Real, Real),
}

impl Response {
    fn new(response: &crate::IrResponse, range: Real) -> Self {
        match response {
            crate::IrResponse::Table(rows) => {
                let mut out = Vec::with_capacity(rows.len());
                for (i, &(d, v)) in rows.iter().enumerate() {
                    let slope = match rows.get(i + 1) {
                        Some(&(dn, vn)) => (vn - v) / (dn - d),
                        None if range > d => -v / (range - d),
                        None => 0.0,
                    };
                    out.push((d, v, slope));
                }
                let width = range / BUCKETS as Real;
                let buckets = (0..BUCKETS)
                    .map(|j| {
                        let at = j as Real * width;
                        out.iter().rposition(|r| r.0 < at).unwrap_or(0) as u16
                    })
                    .collect();
                Self::Table(out, range, buckets)
            }
            crate::IrResponse::Enki { m, x0, c } => Self::Enki(m * (c - x0 * x0), *x0, *c, range),
        }
    }

    /// As [`IrResponse::value`](crate::IrResponse::value).
    #[inline]
    fn value(&self, distance: Real) -> Real {
        match self {
            Self::Table(rows, range, buckets) => {
                if distance >= *range {
                    return 0.0;
                }
                let Some(&(d0, v0, _)) = rows.first() else {
                    return 0.0;
                };
                if distance <= d0 {
                    return v0;
                }
                // the last row below `distance`: start at its bucket's, walk forward
                let j = ((distance * (BUCKETS as Real / range)) as usize).min(BUCKETS - 1);
                let mut k = buckets.get(j).map_or(0, |&k| usize::from(k));
                while k + 1 < rows.len() && rows[k + 1].0 < distance {
                    k += 1;
                }
                let row = rows[k];
                (row.1 + row.2 * (distance - row.0)).max(0.0)
            }
            Self::Enki(k, x0, c, range) => {
                if distance >= *range {
                    return 0.0;
                }
                let x = distance.max(0.0);
                k / (x * x - 2.0 * x0 * x + c)
            }
        }
    }
}

/// Buckets of the prepared response table's index.
const BUCKETS: usize = 64;

/// The fast sensing path handles up to this many sensors.
const MAX_FAST_SENSORS: usize = 16;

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
    odometry: Pose,
    /// Commanded speeds after quantisation and limits (m/s).
    command: WheelSpeeds,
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
    /// Each sensor's axis (unit, robot frame).
    axes: Vec<Vector2>,
    /// cos and sin of the fan's half aperture.
    cos_half: Real,
    sin_half: Real,
    /// The largest speed in whole units (quantisation).
    max_units: Real,
    /// The response, prepared.
    response: Response,
    rng: ChaCha8Rng,
    local: LocalGeometry,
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
        let axes = ir
            .mounts
            .iter()
            .map(|m| Vector2::new(m.angle.cos(), m.angle.sin()))
            .collect();
        let (sin_half, cos_half) = ir.half_aperture.sin_cos();
        let max_units = if params.speed_unit > 0.0 {
            (params.max_speed / params.speed_unit + 1e-9).floor()
        } else {
            0.0
        };
        let response = Response::new(&ir.response, ir.range);
        let mut k = Self {
            response,
            axes,
            cos_half,
            sin_half,
            max_units,
            readings: vec![0; ir.mounts.len()],
            background,
            pose,
            odometry: pose,
            command: WheelSpeeds::default(),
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
        self.rng.sample(StandardNormal)
    }

    /// Moves the disc from the current position by `chord`, stopping at contacts and
    /// sliding along what it meets; records the contacts.
    fn move_disc<G: Geometry + ?Sized>(&mut self, geo: &G, chord: Vector2) -> Point2 {
        let r = self.params.radius;
        let start = self.pose.position();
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
            self.contacts.push(ContactEvent {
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

    /// New readings from ray casts through `cast` (origin, unit direction, max
    /// distance): the generic path, for worlds that cannot list their surfaces.
    fn sense_with(&mut self, mut cast: impl FnMut(Point2, Vector2, Real) -> Option<RayHit>) {
        let per = self.params.ir.rays as usize;
        let (s, c) = self.pose.theta.sin_cos();
        for i in 0..self.readings.len() {
            let ir = &self.params.ir;
            let origin = self.pose.transform_point(&ir.mounts[i].position);
            let mut value = 0.0;
            for ray in &self.rays[i * per..(i + 1) * per] {
                let dir =
                    Vector2::new(c * ray.dir.x - s * ray.dir.y, s * ray.dir.x + c * ray.dir.y);
                if let Some(hit) = cast(origin, dir, ir.range) {
                    value += ray.weight * self.ray_value(hit.distance, ray.cos, hit.reflectivity);
                }
            }
            self.finish_reading(i, value);
        }
    }

    /// The response to one ray's hit at `distance` meters on a surface of
    /// `reflectivity`, `cos` being the cosine of the ray's angle to the sensor axis.
    #[inline]
    fn ray_value(&self, distance: Real, cos: Real, reflectivity: Real) -> Real {
        let floor = self.params.ir.reflectivity_floor;
        let f = floor + (1.0 - floor) * reflectivity.clamp(0.0, 1.0);
        self.response.value(distance * cos / f)
    }

    /// Adds background and noise to sensor `i`'s value, saturates and stores it.
    #[inline]
    fn finish_reading(&mut self, i: usize, value: Real) {
        let ir = &self.params.ir;
        let (nc, nr) = (ir.noise_counts, ir.noise_relative);
        let mut reading = self.background[i] + value;
        if nc > 0.0 || nr > 0.0 {
            let sigma = if nr > 0.0 {
                (nc * nc + (nr * value) * (nr * value)).sqrt()
            } else {
                nc
            };
            let g: Real = self.rng.sample(StandardNormal);
            reading += g * sigma;
        }
        // round half up of a value clamped to [0, saturation]
        self.readings[i] = (reading.clamp(0.0, f64::from(ir.saturation)) + 0.5) as u16;
    }

    /// Senses through a local patch set: each sensor ray-casts only the patches that
    /// its fan can reach (within range of its bounding box, and for a segment, with
    /// its line in front of the fan within range).
    fn sense_local(&mut self, local: &LocalGeometry) {
        let patches = local.patches();
        let centre = self.pose.position();
        let reach2 = self.sensor_reach * self.sensor_reach;
        let near = &mut self.near;
        near.clear();
        for p in patches {
            if p.bounding_distance_squared(centre) > reach2 {
                continue;
            }
            let b = p.bounding_rect();
            let line = match p.primitive {
                Primitive::Segment { a, b } => {
                    let e = b - a;
                    let len = e.norm();
                    (len > 0.0).then(|| (a, Vector2::new(-e.y, e.x) / len))
                }
                Primitive::Circle { .. } => None,
            };
            let floor = self.params.ir.reflectivity_floor;
            near.push(NearPatch {
                inv_f: 1.0 / (floor + (1.0 - floor) * p.reflectivity.clamp(0.0, 1.0)),
                patch: *p,
                lo: b.min,
                hi: b.max,
                line,
            });
        }
        let n = self.readings.len();
        if near.is_empty() {
            for i in 0..n {
                self.finish_reading(i, 0.0);
            }
            return;
        }
        let ir = &self.params.ir;
        let per = ir.rays as usize;
        let range = ir.range;
        let range2 = range * range;
        let (ch, sh) = (self.cos_half, self.sin_half);
        let (s, c) = self.pose.theta.sin_cos();
        let (px, py) = (self.pose.x, self.pose.y);
        let mut values = [0.0; MAX_FAST_SENSORS];
        let mut mine = [0u8; 16];
        for (i, (mount, (a, fan))) in ir
            .mounts
            .iter()
            .zip(self.axes.iter().zip(self.rays.chunks_exact(per)))
            .enumerate()
            .take(MAX_FAST_SENSORS)
        {
            let p = mount.position;
            let origin = Point2::new(px + c * p.x - s * p.y, py + s * p.x + c * p.y);
            let axis = Vector2::new(c * a.x - s * a.y, s * a.x + c * a.y);
            let mut count = 0;
            for (k, np) in near.iter().enumerate().take(mine.len()) {
                let dx = (np.lo.x - origin.x).max(origin.x - np.hi.x).max(0.0);
                let dy = (np.lo.y - origin.y).max(origin.y - np.hi.y).max(0.0);
                if dx * dx + dy * dy > range2 {
                    continue;
                }
                if let Some((point, normal)) = np.line {
                    let h = (origin - point).dot(&normal);
                    let n = if h < 0.0 { -normal } else { normal };
                    let cos_phi = -axis.dot(&n);
                    let best = if cos_phi >= ch {
                        1.0
                    } else {
                        cos_phi * ch + axis.perp(&n).abs() * sh
                    };
                    if best <= 0.0 || h.abs() > range * best + 1e-12 {
                        continue;
                    }
                }
                mine[count] = k as u8;
                count += 1;
            }
            if count == 0 {
                continue;
            }
            let mut value = 0.0;
            for ray in fan {
                let dir =
                    Vector2::new(c * ray.dir.x - s * ray.dir.y, s * ray.dir.x + c * ray.dir.y);
                let mut best = range;
                let mut seen: Option<Real> = None;
                for &k in &mine[..count] {
                    let np = &near[k as usize];
                    if let Some(t) = np.patch.ray_distance(origin, dir, best) {
                        if seen.is_none() || t < best {
                            best = t;
                            seen = Some(np.inv_f);
                        }
                    }
                }
                if let Some(inv_f) = seen {
                    value += ray.weight * self.response.value(best * ray.cos * inv_f);
                }
            }
            values[i] = value;
        }
        let fits = n <= MAX_FAST_SENSORS && near.len() <= mine.len();
        if fits {
            for (i, &v) in values.iter().enumerate().take(n) {
                self.finish_reading(i, v);
            }
        } else {
            // more sensors or nearby patches than the fixed buffers hold: the general path
            self.sense_with(|o, d, m| local.cast_ray_among(None, o, d, m));
        }
    }

    fn square(&self, half: Real) -> Rect {
        let c = self.pose.position();
        Rect {
            min: Point2::new(c.x - half, c.y - half),
            max: Point2::new(c.x + half, c.y + half),
        }
    }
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
        self.odometry = pose;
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
        self.command = WheelSpeeds::new(self.quantise(speeds.left), self.quantise(speeds.right));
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
            wheel.left *= self.rng.random_range(1.0 - a..1.0 + a);
            wheel.right *= self.rng.random_range(1.0 - a..1.0 + a);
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
        let (mut end, chord) = arc_step(&self.pose, gl, gr, b);
        end.theta = wrap(end.theta);
        // One query for the surfaces near the robot covers the motion and the sensing.
        let reach = self.sensor_reach.max(self.params.radius) + gl.abs().max(gr.abs()) + 1e-6;
        let region = self.square(reach);
        let mut local = std::mem::take(&mut self.local);
        local.reset(region);
        if world.surfaces_in(&region, local.patches_mut()) {
            let at = self.move_disc(&local, chord);
            self.pose = Pose::new(at.x, at.y, end.theta);
            self.sense_local(&local);
        } else {
            let at = self.move_disc(world, chord);
            self.pose = Pose::new(at.x, at.y, end.theta);
            self.sense_with(|o, d, m| world.cast_ray(o, d, m));
        }
        self.local = local;
        // Odometry integrates whole pulses.
        let counted = [floor(self.travel[0] + 1e-6), floor(self.travel[1] + 1e-6)];
        let delta = [counted[0] - self.pulses[0], counted[1] - self.pulses[1]];
        self.pulses = counted;
        if delta != [0, 0] {
            let (odo, _) = arc_step(
                &self.odometry,
                delta[0] as Real * pulse,
                delta[1] as Real * pulse,
                b,
            );
            self.odometry = Pose::new(odo.x, odo.y, wrap(odo.theta));
        }
        Ok(())
    }

    fn sense(&mut self, world: &dyn Geometry) {
        let region = self.square(self.sensor_reach + 1e-6);
        let mut local = std::mem::take(&mut self.local);
        local.reset(region);
        if world.surfaces_in(&region, local.patches_mut()) {
            self.sense_local(&local);
        } else {
            self.sense_with(|o, d, m| world.cast_ray(o, d, m));
        }
        self.local = local;
    }

    fn proximity(&self) -> &[u16] {
        &self.readings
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
        for response in [
            crate::IrResponse::k_team(),
            crate::IrResponse::webots(),
            crate::IrResponse::enki(),
        ] {
            let fast = Response::new(&response, 0.12);
            for i in 0..1400 {
                let d = f64::from(i) * 1e-4;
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
