//! The system's second layer for the robots' whereabouts (the paper's localisation and
//! communication layer, §2): a position fix — the true pose plus seeded Gaussian noise —
//! at a set rate, and odometry dead reckoning from the last fix in between.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use sweep_core::error::{require_finite, require_positive};
use sweep_core::math::wrap_angle;
use sweep_core::{Pose, Real};

/// How often and how well the localisation layer fixes a robot's pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LocalisationParams {
    /// Seconds between fixes (> 0). Default 1: an overhead camera or beacon system at
    /// 1 Hz; between fixes the robot's own odometry carries the estimate.
    pub fix_period: Real,
    /// Standard deviation of a fix's position error per axis (in meters, ≥ 0).
    /// Default 0.02.
    pub position_sigma: Real,
    /// Standard deviation of a fix's heading error (in radians, ≥ 0). Default 0.02.
    pub heading_sigma: Real,
}

impl Default for LocalisationParams {
    fn default() -> Self {
        Self {
            fix_period: 1.0,
            position_sigma: 0.02,
            heading_sigma: 0.02,
        }
    }
}

impl LocalisationParams {
    /// Exact fixes at every step: the estimate is the true pose.
    #[must_use]
    pub fn perfect() -> Self {
        Self {
            fix_period: Real::MIN_POSITIVE,
            position_sigma: 0.0,
            heading_sigma: 0.0,
        }
    }

    /// Checks every number.
    ///
    /// # Errors
    ///
    /// [`sweep_core::Error`] naming the first bad one.
    pub fn validate(&self) -> Result<(), sweep_core::Error> {
        require_positive("localisation fix period", self.fix_period)?;
        for (what, v) in [
            ("localisation position sigma", self.position_sigma),
            ("localisation heading sigma", self.heading_sigma),
        ] {
            require_finite(what, v)?;
            if v < 0.0 {
                return Err(sweep_core::Error::NonPositive { what, value: v });
            }
        }
        Ok(())
    }
}

/// One robot's pose estimate.
///
/// # Examples
///
/// ```
/// use sweep_core::Pose;
/// use sweep_sim::localisation::{Localisation, LocalisationParams};
///
/// let start = Pose::new(1.0, 2.0, 0.0);
/// let mut loc = Localisation::new(LocalisationParams::default(), start, start, 7).unwrap();
/// // Odometry says 0.1 m ahead; no fix is due yet, so the estimate follows odometry.
/// let e = loc.update(0.1, Pose::new(1.1, 2.0, 0.0), Pose::new(1.1, 2.0, 0.0));
/// assert!((e.x - 1.1).abs() < 0.1);
/// ```
#[derive(Debug, Clone)]
pub struct Localisation {
    params: LocalisationParams,
    rng: ChaCha8Rng,
    fix: Pose,
    odometry_at_fix: Pose,
    since_fix: Real,
    estimate: Pose,
}

impl Localisation {
    /// A layer that starts with a fix of `true_pose` (odometry reading `odometry`), its
    /// noise from a ChaCha8 stream of `seed`.
    ///
    /// # Errors
    ///
    /// As [`LocalisationParams::validate`].
    pub fn new(
        params: LocalisationParams,
        true_pose: Pose,
        odometry: Pose,
        seed: u64,
    ) -> Result<Self, sweep_core::Error> {
        params.validate()?;
        let mut me = Self {
            params,
            rng: ChaCha8Rng::seed_from_u64(seed),
            fix: true_pose,
            odometry_at_fix: odometry,
            since_fix: 0.0,
            estimate: true_pose,
        };
        me.take_fix(true_pose, odometry);
        Ok(me)
    }

    fn take_fix(&mut self, true_pose: Pose, odometry: Pose) {
        let (ps, hs) = (self.params.position_sigma, self.params.heading_sigma);
        let mut g = || -> Real { StandardNormal.sample(&mut self.rng) };
        let (dx, dy, dt) = (g() * ps, g() * ps, g() * hs);
        self.fix = Pose::new(
            true_pose.x + dx,
            true_pose.y + dy,
            wrap_angle(true_pose.theta + dt),
        );
        self.odometry_at_fix = odometry;
        self.since_fix = 0.0;
        self.estimate = self.fix;
    }

    /// Advances by `dt` seconds: a new fix when one is due, else the last fix moved by
    /// the odometry since then. Returns the estimate.
    pub fn update(&mut self, dt: Real, true_pose: Pose, odometry: Pose) -> Pose {
        self.since_fix += dt;
        if self.since_fix + 1e-12 >= self.params.fix_period {
            self.take_fix(true_pose, odometry);
            return self.estimate;
        }
        // The odometry's motion since the fix, in the odometry frame of the fix …
        let o = self.odometry_at_fix;
        let (s, c) = o.theta.sin_cos();
        let (wx, wy) = (odometry.x - o.x, odometry.y - o.y);
        let (lx, ly) = (c * wx + s * wy, -s * wx + c * wy);
        // … applied to the fix.
        let f = self.fix;
        let (s, c) = f.theta.sin_cos();
        self.estimate = Pose::new(
            f.x + c * lx - s * ly,
            f.y + s * lx + c * ly,
            wrap_angle(f.theta + (odometry.theta - o.theta)),
        );
        self.estimate
    }

    /// The current estimate.
    #[must_use]
    pub fn estimate(&self) -> Pose {
        self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perfect_fixes_give_the_true_pose() {
        let p = Pose::new(1.0, 1.0, 0.5);
        let mut loc = Localisation::new(LocalisationParams::perfect(), p, p, 1).unwrap();
        let q = Pose::new(1.3, 0.9, 0.7);
        assert_eq!(loc.update(0.01, q, Pose::new(9.0, 9.0, 0.0)), q);
    }

    #[test]
    fn between_fixes_odometry_moves_the_fix() {
        let params = LocalisationParams {
            fix_period: 10.0,
            position_sigma: 0.0,
            heading_sigma: 0.0,
        };
        // The odometry frame is rotated and shifted against the world's.
        let truth = Pose::new(2.0, 3.0, std::f64::consts::FRAC_PI_2);
        let odo = Pose::new(0.0, 0.0, 0.0);
        let mut loc = Localisation::new(params, truth, odo, 1).unwrap();
        // Odometry: 1 m straight ahead (along its x); in the world that is along +y.
        let e = loc.update(1.0, truth, Pose::new(1.0, 0.0, 0.0));
        assert!(
            (e.x - 2.0).abs() < 1e-12 && (e.y - 4.0).abs() < 1e-12,
            "{e:?}"
        );
        // At the fix the estimate jumps to the truth again.
        let e = loc.update(9.0, Pose::new(5.0, 5.0, 0.0), Pose::new(1.0, 0.0, 0.0));
        assert_eq!(e, Pose::new(5.0, 5.0, 0.0));
    }

    #[test]
    fn fixes_are_noisy_by_seed() {
        let p = Pose::new(1.0, 1.0, 0.0);
        let params = LocalisationParams::default();
        let a = Localisation::new(params, p, p, 1).unwrap().estimate();
        let b = Localisation::new(params, p, p, 1).unwrap().estimate();
        let c = Localisation::new(params, p, p, 2).unwrap().estimate();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!((a.x - 1.0).abs() < 0.1);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let p = Pose::default();
        for params in [
            LocalisationParams {
                fix_period: 0.0,
                ..Default::default()
            },
            LocalisationParams {
                position_sigma: -1.0,
                ..Default::default()
            },
            LocalisationParams {
                heading_sigma: Real::NAN,
                ..Default::default()
            },
        ] {
            assert!(Localisation::new(params, p, p, 0).is_err());
        }
    }
}
