//! The Khepera II robot: exact differential-drive motion with contact, wheel encoders
//! and odometry, and the IR proximity sensors.

//!
//! [`Khepera`] and its [`Robot`] implementation are here; the IR sensing is in `ir`
//! and the motion through contact in `contact`.

mod contact;
mod ir;
mod lanes;
#[cfg(test)]
mod tests;

use crate::error::Error;
use crate::params::{Background, KheperaParams};
use crate::ziggurat::standard_normal;
use contact::{SWEEP_CLEARANCE, sweep_disc};
use ir::{NearPatch, RayProfile, Response};
use lanes::Lanes;
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::error::require_positive;
use sweep_core::local::LocalGeometry;
use sweep_core::math::sin_cos;
use sweep_core::robot::{ContactEvent, Robot, arc_step_from};
use sweep_core::{Geometry, Point2, Pose, Real, SensorLayout, Vector2, WheelSpeeds};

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
    /// The sensors and their rays as lanes, for the fast sensing path (boxed: 2.3 KB,
    /// of which a step reads a few cache lines, kept out of the robot's own lines).
    lanes: Box<Lanes>,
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
        let sensors: Vec<Point2> = ir.mounts.iter().map(|m| m.position).collect();
        let lanes = Box::new(Lanes::new(&sensors, &rays, n));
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
            lanes,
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
