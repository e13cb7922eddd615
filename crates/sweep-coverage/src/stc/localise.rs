//! Odometry corrected by the IR readings against the map: a three-state extended
//! Kalman filter whose measurement model predicts each sensor's reading from the map's
//! surfaces with the sensors' calibration.

use super::SpiralStcParams;
use sweep_core::math::wrap_angle;
use sweep_core::nalgebra::{Matrix3, RowVector3, Vector3};
use sweep_core::{Ambient, Patch, Point2, Pose, Real, Sensor, SensorLayout, Vector2};

/// The sensor model: how a reading depends on distance (where each sensor sits, points
/// and how far it sees come from the robot's layout).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SensorModel {
    table: [[Real; 2]; 9],
    fan: [(Real, Real, Real); 3],
    floor: Real,
}

impl SensorModel {
    pub(super) fn new(p: &SpiralStcParams) -> Self {
        let h = p.ir_half_aperture;
        // Three rays at −h, 0, +h, weighted by a Gaussian of σ = h, as the Khepera's
        // fan; (angle, cos, weight).
        let w = (-0.5f64).exp();
        let total = 1.0 + 2.0 * w;
        Self {
            table: p.ir_table,
            fan: [
                (-h, h.cos(), w / total),
                (0.0, 1.0, 1.0 / total),
                (h, h.cos(), w / total),
            ],
            floor: p.reflectivity_floor,
        }
    }

    /// Counts above background for a white surface `d` meters from a sensor seeing
    /// `range` meters.
    fn response(&self, d: Real, range: Real) -> Real {
        if d >= range {
            return 0.0;
        }
        let t = &self.table;
        if d <= t[0][0] {
            return t[0][1];
        }
        for w in t.windows(2) {
            let ([da, va], [db, vb]) = (w[0], w[1]);
            if d <= db {
                return va + (vb - va) * (d - da) / (db - da).max(1e-12);
            }
        }
        let [dl, vl] = t[t.len() - 1];
        if range > dl {
            vl * (range - d) / (range - dl)
        } else {
            0.0
        }
    }

    /// Where `sensor` sits and where its fan's rays point at heading `theta`: the
    /// heading's sine and cosine and the rays' unit directions, computed once and
    /// shared by the predictions at poses of that heading (the same values as
    /// computing them for each).
    pub(super) fn aim(&self, theta: Real, sensor: &Sensor) -> Aim {
        self.aim_with(theta, theta.sin_cos(), sensor)
    }

    /// [`SensorModel::aim`] with the heading's sine and cosine (`theta.sin_cos()`) given.
    fn aim_with(&self, theta: Real, sin_cos: (Real, Real), sensor: &Sensor) -> Aim {
        let dirs = self.fan.map(|(a, _, _)| {
            let angle = theta + sensor.bearing + a;
            Vector2::new(angle.cos(), angle.sin())
        });
        Aim { sin_cos, dirs }
    }

    /// Where `sensor` sits at `pose` (world frame), `sin_cos` being `pose.theta`'s:
    /// [`Pose::transform_point`] with the sine and cosine given.
    fn origin(pose: &Pose, (s, c): (Real, Real), sensor: &Sensor) -> Point2 {
        let local = sensor.position;
        Point2::new(
            pose.x + c * local.x - s * local.y,
            pose.y + s * local.x + c * local.y,
        )
    }

    /// The reading of `sensor` (counts above background) at `pose` among `patches`,
    /// `aim` being [`SensorModel::aim`] of `pose.theta`.
    pub(super) fn predict_aimed(
        &self,
        pose: &Pose,
        aim: &Aim,
        sensor: &Sensor,
        patches: &[Patch],
    ) -> Real {
        let origin = Self::origin(pose, aim.sin_cos, sensor);
        let mut value = 0.0;
        for (&(_, cos, weight), &dir) in self.fan.iter().zip(&aim.dirs) {
            let mut best: Option<(Real, Real)> = None;
            for patch in patches {
                let max = best.map_or(sensor.range, |b| b.0);
                if let Some(t) = patch.ray_distance(origin, dir, max) {
                    if best.is_none_or(|b| t < b.0) {
                        best = Some((t, patch.reflectivity));
                    }
                }
            }
            if let Some((t, rho)) = best {
                let f = self.floor + (1.0 - self.floor) * rho.clamp(0.0, 1.0);
                value += weight * self.response(t * cos / f, sensor.range);
            }
        }
        value
    }
}

/// A sensor's aim at one heading ([`SensorModel::aim`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Aim {
    /// The heading's sine and cosine.
    sin_cos: (Real, Real),
    /// The fan's ray directions (world frame).
    dirs: [Vector2; 3],
}

/// The pose estimate and its covariance.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Localiser {
    patches: Vec<Patch>,
    near: Vec<Patch>,
    model: SensorModel,
    estimate: Pose,
    covariance: Matrix3<Real>,
    last_odometry: Option<Pose>,
    odometry_noise: Real,
    wheel_base: Real,
    noise_counts: Real,
    noise_relative: Real,
    ambient_bias: Real,
    min_signal: Real,
    enabled: bool,
}

impl Localiser {
    /// A localiser starting at `start`; without `patches` it only integrates odometry.
    pub(super) fn new(p: &SpiralStcParams, patches: Vec<Patch>, start: Pose) -> Self {
        Self {
            enabled: p.localise && !patches.is_empty(),
            patches,
            near: Vec::new(),
            model: SensorModel::new(p),
            estimate: start,
            covariance: Matrix3::from_diagonal(&Vector3::new(1e-6, 1e-6, 1e-4)),
            last_odometry: None,
            odometry_noise: p.odometry_noise,
            wheel_base: p.wheel_base,
            noise_counts: p.reading_noise,
            noise_relative: p.reading_relative_noise,
            ambient_bias: p.ambient_bias,
            min_signal: p.min_signal,
        }
    }

    /// Forgets the run: back to `start`.
    pub(super) fn reset(&mut self, start: Pose) {
        self.estimate = start;
        self.covariance = Matrix3::from_diagonal(&Vector3::new(1e-6, 1e-6, 1e-4));
        self.last_odometry = None;
    }

    /// The current estimate.
    pub(super) fn estimate(&self) -> Pose {
        self.estimate
    }

    /// Moves the estimate by the odometry's motion since the last tick, then corrects
    /// it with the readings (each above its ambient level, from `ambient`).
    pub(super) fn update(
        &mut self,
        odometry: Pose,
        proximity: &[u16],
        layout: &SensorLayout,
        ambient: &Ambient,
    ) {
        let Some(last) = self.last_odometry.replace(odometry) else {
            return;
        };
        // The motion in the robot frame of the last tick.
        let (s, c) = last.theta.sin_cos();
        let (dx, dy) = (odometry.x - last.x, odometry.y - last.y);
        let forward = c * dx + s * dy;
        let left = -s * dx + c * dy;
        let turn = wrap_angle(odometry.theta - last.theta);
        let e = self.estimate;
        let (se, ce) = e.theta.sin_cos();
        self.estimate = Pose::new(
            e.x + ce * forward - se * left,
            e.y + se * forward + ce * left,
            wrap_angle(e.theta + turn),
        );
        let f = Matrix3::new(
            1.0,
            0.0,
            -se * forward - ce * left,
            0.0,
            1.0,
            ce * forward - se * left,
            0.0,
            0.0,
            1.0,
        );
        let half = 0.5 * turn * self.wheel_base;
        let k2 = self.odometry_noise * self.odometry_noise;
        let (vl, vr) = (k2 * (forward - half).abs(), k2 * (forward + half).abs());
        let var_forward = 0.25 * (vl + vr);
        let var_turn = (vl + vr) / (self.wheel_base * self.wheel_base);
        let h = Vector2::new(ce, se);
        let q = Matrix3::new(
            var_forward * h.x * h.x + 1e-10,
            var_forward * h.x * h.y,
            0.0,
            var_forward * h.x * h.y,
            var_forward * h.y * h.y + 1e-10,
            0.0,
            0.0,
            0.0,
            var_turn + 1e-9,
        );
        self.covariance = f * self.covariance * f.transpose() + q;
        if !self.enabled {
            return;
        }
        self.correct(proximity, layout, ambient);
    }

    fn correct(&mut self, proximity: &[u16], layout: &SensorLayout, ambient: &Ambient) {
        let reach = layout.reach() + 0.02;
        let at = self.estimate.position();
        self.near.clear();
        self.near.extend(
            self.patches
                .iter()
                .filter(|p| p.bounding_distance_squared(at) <= reach * reach),
        );
        if self.near.is_empty() {
            return;
        }
        let near = std::mem::take(&mut self.near);
        // the estimate's heading (bits) and its sine and cosine, while it holds
        let mut heading: Option<(u64, (Real, Real))> = None;
        for (i, sensor) in layout.sensors().iter().enumerate().take(proximity.len()) {
            // A saturated reading says only "very close".
            if proximity[i] >= 1015 {
                continue;
            }
            let measured = (Real::from(ambient.level(proximity, i)) - self.ambient_bias).max(0.0);
            let x = self.estimate;
            let sin_cos = match heading {
                Some((bits, sc)) if bits == x.theta.to_bits() => sc,
                _ => {
                    let sc = x.theta.sin_cos();
                    heading = Some((x.theta.to_bits(), sc));
                    sc
                }
            };
            // A weak reading of a sensor no patch lies within range of (a margin far
            // above rounding added) is not used: every ray misses, so the prediction
            // is 0 and both are below the least signal; its aim is not needed.
            if measured < self.min_signal {
                let o = SensorModel::origin(&x, sin_cos, sensor);
                let reach = sensor.range + 1e-6;
                if !near
                    .iter()
                    .any(|p| p.bounding_distance_squared(o) <= reach * reach)
                {
                    continue;
                }
            }
            // the first three poses share the heading, so its aim
            let aim = self.model.aim_with(x.theta, sin_cos, sensor);
            let predicted = self.model.predict_aimed(&x, &aim, sensor, &near);
            if measured.max(predicted) < self.min_signal {
                continue;
            }
            let (dp, da) = (1e-3, 1e-2);
            let turned = Pose::new(x.x, x.y, x.theta + da);
            let turned_aim = self.model.aim(turned.theta, sensor);
            let at = |pose: Pose, aim: &Aim| self.model.predict_aimed(&pose, aim, sensor, &near);
            let gx = (at(Pose::new(x.x + dp, x.y, x.theta), &aim) - predicted) / dp;
            let gy = (at(Pose::new(x.x, x.y + dp, x.theta), &aim) - predicted) / dp;
            let gt = (at(turned, &turned_aim) - predicted) / da;
            let hm = RowVector3::new(gx, gy, gt);
            let sigma = self.noise_counts + self.noise_relative * measured.max(predicted);
            let s = (hm * self.covariance * hm.transpose())[(0, 0)] + sigma * sigma;
            let residual = measured - predicted;
            // Gate: what the map cannot explain (an unmapped object) is not used.
            if s.is_nan() || s <= 0.0 || residual * residual > 9.0 * s {
                continue;
            }
            let k = self.covariance * hm.transpose() / s;
            let mut step = k * residual;
            // Never jump: at most 5 mm and 3° per reading.
            let shift = step.x.hypot(step.y);
            if shift > 0.005 {
                step.x *= 0.005 / shift;
                step.y *= 0.005 / shift;
            }
            step.z = step.z.clamp(-0.05, 0.05);
            self.estimate = Pose::new(x.x + step.x, x.y + step.y, wrap_angle(x.theta + step.z));
            self.covariance = (Matrix3::identity() - k * hm) * self.covariance;
            // Keep it symmetric.
            self.covariance = 0.5 * (self.covariance + self.covariance.transpose());
        }
        self.near = near;
    }
}
