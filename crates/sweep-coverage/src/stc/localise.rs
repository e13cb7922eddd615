//! Odometry corrected by the IR readings against the map: a three-state extended
//! Kalman filter whose measurement model predicts each sensor's reading from the map's
//! surfaces with the sensors' calibration.

use super::SpiralStcParams;
use sweep_core::math::wrap_angle;
use sweep_core::nalgebra::{Matrix3, RowVector3, Vector3};
use sweep_core::{Patch, Point2, Pose, Real, Vector2};

/// Each sensor's ambient level: the smallest reading it has given, capped at what a
/// sensor's background can be, so a start beside a wall does not hide the wall.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Ambient {
    levels: Vec<u16>,
}

impl Ambient {
    pub(super) fn update(&mut self, proximity: &[u16], cap: u16) {
        if self.levels.len() != proximity.len() {
            self.levels = proximity.iter().map(|&v| v.min(cap)).collect();
        }
        for (a, &v) in self.levels.iter_mut().zip(proximity) {
            *a = (*a).min(v);
        }
    }

    /// The reading of sensor `i` above its ambient level (0 for a missing sensor).
    pub(super) fn above(&self, proximity: &[u16], i: usize) -> u16 {
        match (proximity.get(i), self.levels.get(i)) {
            (Some(&v), Some(&a)) => v.saturating_sub(a),
            _ => 0,
        }
    }

    /// Whether any of `sensors` reads more than `margin` above ambient.
    pub(super) fn sees(&self, proximity: &[u16], sensors: &[usize], margin: u16) -> bool {
        sensors.iter().any(|&i| self.above(proximity, i) > margin)
    }
}

/// The sensor model: where the sensors are and how a reading depends on distance.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SensorModel {
    positions: [[Real; 2]; 8],
    bearings: [Real; 8],
    table: [[Real; 2]; 9],
    range: Real,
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
            positions: p.sensor_positions,
            bearings: p.sensor_bearings,
            table: p.ir_table,
            range: p.ir_range,
            fan: [
                (-h, h.cos(), w / total),
                (0.0, 1.0, 1.0 / total),
                (h, h.cos(), w / total),
            ],
            floor: p.reflectivity_floor,
        }
    }

    /// Counts above background for a white surface `d` meters from the sensor.
    fn response(&self, d: Real) -> Real {
        if d >= self.range {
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
        if self.range > dl {
            vl * (self.range - d) / (self.range - dl)
        } else {
            0.0
        }
    }

    /// The reading of sensor `i` (counts above background) at `pose` among `patches`.
    pub(super) fn predict(&self, pose: &Pose, i: usize, patches: &[Patch]) -> Real {
        let [x, y] = self.positions[i];
        let origin = pose.transform_point(&Point2::new(x, y));
        let mut value = 0.0;
        for &(a, cos, weight) in &self.fan {
            let angle = pose.theta + self.bearings[i] + a;
            let dir = Vector2::new(angle.cos(), angle.sin());
            let mut best: Option<(Real, Real)> = None;
            for patch in patches {
                let max = best.map_or(self.range, |b| b.0);
                if let Some(t) = patch.ray_distance(origin, dir, max) {
                    if best.is_none_or(|b| t < b.0) {
                        best = Some((t, patch.reflectivity));
                    }
                }
            }
            if let Some((t, rho)) = best {
                let f = self.floor + (1.0 - self.floor) * rho.clamp(0.0, 1.0);
                value += weight * self.response(t * cos / f);
            }
        }
        value
    }

    /// How far from the robot's centre the sensors reach (in meters).
    fn reach(&self) -> Real {
        self.positions
            .iter()
            .map(|[x, y]| x.hypot(*y))
            .fold(0.0, Real::max)
            + self.range
    }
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
    pub(super) fn update(&mut self, odometry: Pose, proximity: &[u16], ambient: &Ambient) {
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
        self.correct(proximity, ambient);
    }

    fn correct(&mut self, proximity: &[u16], ambient: &Ambient) {
        let reach = self.model.reach() + 0.02;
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
        for i in 0..proximity.len().min(8) {
            // A saturated reading says only "very close".
            if proximity[i] >= 1015 {
                continue;
            }
            let measured = (Real::from(ambient.above(proximity, i)) - self.ambient_bias).max(0.0);
            let x = self.estimate;
            let predicted = self.model.predict(&x, i, &near);
            if measured.max(predicted) < self.min_signal {
                continue;
            }
            let (dp, da) = (1e-3, 1e-2);
            let gx = (self
                .model
                .predict(&Pose::new(x.x + dp, x.y, x.theta), i, &near)
                - predicted)
                / dp;
            let gy = (self
                .model
                .predict(&Pose::new(x.x, x.y + dp, x.theta), i, &near)
                - predicted)
                / dp;
            let gt = (self
                .model
                .predict(&Pose::new(x.x, x.y, x.theta + da), i, &near)
                - predicted)
                / da;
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
