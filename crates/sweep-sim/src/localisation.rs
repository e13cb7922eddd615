//! The system's second layer for the robots' whereabouts (the paper's localisation and
//! communication layer, §2): a position fix — the true pose plus seeded Gaussian noise —
//! at a set rate, odometry dead reckoning in between, and each fix blended with the
//! dead-reckoned estimate (a fixed-gain filter; gains of 1 take every fix as it is).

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
    /// The share of the way from the dead-reckoned position to a new fix's that the
    /// estimate moves (in (0, 1]; 1 takes each fix as it is, as this layer did until
    /// 2026-12-24). Default 0.3, chosen by measurement: on the office's seed 0 (a
    /// probe of this blend, every step) the RMS position error was 2.0 cm taking each
    /// fix, 1.25 cm at 0.3, 1.37 at 0.2 and 1.33 at 0.5 — lower gains trust the
    /// odometry's heading, which drifts on turns, too long (docs/hybrid.md).
    pub position_gain: Real,
    /// The same for the heading (in (0, 1]). Default 0.6: the odometry's heading drifts
    /// faster (wheel slip on turns): the office's heading error falls from 0.025 to
    /// 0.022 rad RMS.
    pub heading_gain: Real,
}

impl Default for LocalisationParams {
    fn default() -> Self {
        Self {
            fix_period: 1.0,
            position_sigma: 0.02,
            heading_sigma: 0.02,
            position_gain: 0.3,
            heading_gain: 0.6,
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
            position_gain: 1.0,
            heading_gain: 1.0,
        }
    }

    /// Every fix taken as it is (gains of 1), the layer as it was until 2026-12-24.
    #[must_use]
    pub fn unfiltered(self) -> Self {
        Self {
            position_gain: 1.0,
            heading_gain: 1.0,
            ..self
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
        for (what, v) in [
            ("localisation position gain", self.position_gain),
            ("localisation heading gain", self.heading_gain),
        ] {
            require_positive(what, v)?;
            if v > 1.0 {
                return Err(sweep_core::Error::TooLarge {
                    what,
                    value: v,
                    max: 1.0,
                });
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
    /// A fix was taken: the estimate is the filter's.
    has_fix: bool,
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
            has_fix: false,
        };
        me.take_fix(true_pose, odometry);
        Ok(me)
    }

    fn take_fix(&mut self, true_pose: Pose, odometry: Pose) {
        let (ps, hs) = (self.params.position_sigma, self.params.heading_sigma);
        let mut g = || -> Real { StandardNormal.sample(&mut self.rng) };
        let (dx, dy, dt) = (g() * ps, g() * ps, g() * hs);
        let fix = Pose::new(
            true_pose.x + dx,
            true_pose.y + dy,
            wrap_angle(true_pose.theta + dt),
        );
        // blended with the dead-reckoned estimate (at the first fix there is none)
        let (k, kh) = (self.params.position_gain, self.params.heading_gain);
        let e = self.estimate;
        // (a gain of 1 is the fix itself, bit for bit)
        let blend =
            |from: Real, to: Real, k: Real| if k >= 1.0 { to } else { from + k * (to - from) };
        self.fix = if self.has_fix {
            Pose::new(
                blend(e.x, fix.x, k),
                blend(e.y, fix.y, k),
                if kh >= 1.0 {
                    fix.theta
                } else {
                    wrap_angle(e.theta + kh * wrap_angle(fix.theta - e.theta))
                },
            )
        } else {
            fix
        };
        self.has_fix = true;
        self.odometry_at_fix = odometry;
        self.since_fix = 0.0;
        self.estimate = self.fix;
    }

    /// Advances by `dt` seconds: the estimate moved by the odometry since the last fix,
    /// then blended with a new fix when one is due. Returns the estimate.
    pub fn update(&mut self, dt: Real, true_pose: Pose, odometry: Pose) -> Pose {
        self.since_fix += dt;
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
        if self.since_fix + 1e-12 >= self.params.fix_period {
            self.take_fix(true_pose, odometry);
        }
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
            ..LocalisationParams::default()
        }
        .unfiltered();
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

    /// The RMS position error of `params` along a 0.25 m/s straight run of 600 s on
    /// exact odometry, sampled every 20 ms.
    fn rms_error(params: LocalisationParams) -> Real {
        let start = Pose::new(0.0, 0.0, 0.0);
        let mut loc = Localisation::new(params, start, start, 3).unwrap();
        let (mut sum, n) = (0.0, 30_000);
        for step in 1..=n {
            let truth = Pose::new(0.005 * Real::from(step), 0.0, 0.0);
            let e = loc.update(0.02, truth, truth);
            sum += (e.position() - truth.position()).norm_squared();
        }
        (sum / Real::from(n)).sqrt()
    }

    #[test]
    fn blending_the_fixes_with_odometry_shrinks_the_error() {
        let filtered = rms_error(LocalisationParams::default());
        let raw = rms_error(LocalisationParams::default().unfiltered());
        // a fix's 2 cm per axis is 2.8 cm in the plane; exact odometry keeps the
        // blend's error at sqrt(k / (2 - k)) of it, 0.42 for k = 0.3
        assert!((raw - 0.028).abs() < 0.002, "{raw}");
        assert!(filtered < 0.5 * raw, "{filtered} against {raw}");
    }

    #[test]
    fn a_gain_of_one_takes_each_fix_as_it_is() {
        let p = Pose::new(1.0, 1.0, 0.0);
        let params = LocalisationParams {
            fix_period: 1.0,
            ..LocalisationParams::default()
        }
        .unfiltered();
        let mut loc = Localisation::new(params, p, p, 5).unwrap();
        // odometry says nothing moved; the fix says where the truth is, give or take
        let truth = Pose::new(3.0, 1.0, 0.0);
        let e = loc.update(1.0, truth, p);
        assert!((e.x - 3.0).abs() < 0.1, "{e:?}");
        let mut filtered = Localisation::new(LocalisationParams::default(), p, p, 5).unwrap();
        let e = filtered.update(1.0, truth, p);
        assert!((e.x - 1.6).abs() < 0.1, "{e:?}");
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
        for params in crate::spoiled::<LocalisationParams>(&[
            |l| l.fix_period = 0.0,
            |l| l.position_sigma = -1.0,
            |l| l.heading_sigma = Real::NAN,
            |l| l.position_gain = 0.0,
            |l| l.heading_gain = 1.5,
        ]) {
            assert!(Localisation::new(params, p, p, 0).is_err());
        }
    }
}
