//! Scalar and vector aliases, and the planar pose.
//!
//! World coordinates are in meters, x to the right, y up, angles in radians
//! counter-clockwise from +x. Robot-local frames have x forward and y to the left.

use serde::{Deserialize, Serialize};

pub use crate::trig::sin_cos;

/// The scalar type of every quantity in `sweep`.
pub type Real = f64;
/// A point in the plane (in meters).
pub type Point2 = nalgebra::Point2<Real>;
/// A vector in the plane (in meters, or meters per second for velocities).
pub type Vector2 = nalgebra::Vector2<Real>;
/// A rigid transform of the plane, as parry and nalgebra use it.
pub type Isometry2 = nalgebra::Isometry2<Real>;

/// The planar pose of a robot: position (in meters) and heading (in radians,
/// counter-clockwise from +x).
///
/// # Examples
///
/// ```
/// use sweep_core::Pose;
/// let p = Pose::new(0.0, 0.0, 0.0).advanced(2.0, 0.0);
/// assert_eq!((p.x, p.y), (2.0, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position along x (in meters).
    pub x: Real,
    /// Position along y (in meters).
    pub y: Real,
    /// Heading (in radians), counter-clockwise from +x.
    pub theta: Real,
}

impl Pose {
    /// A pose at `(x, y)` with heading `theta` (in radians).
    #[must_use]
    pub const fn new(x: Real, y: Real, theta: Real) -> Self {
        Self { x, y, theta }
    }

    /// The position as a point.
    #[must_use]
    pub fn position(&self) -> Point2 {
        Point2::new(self.x, self.y)
    }

    /// The unit vector the robot faces.
    #[must_use]
    pub fn heading(&self) -> Vector2 {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(c, s)
    }

    /// The pose as an isometry (robot-local frame to world frame).
    #[must_use]
    pub fn to_isometry(&self) -> Isometry2 {
        Isometry2::new(Vector2::new(self.x, self.y), self.theta)
    }

    /// The pose of an isometry.
    #[must_use]
    pub fn from_isometry(iso: &Isometry2) -> Self {
        Self::new(
            iso.translation.vector.x,
            iso.translation.vector.y,
            iso.rotation.angle(),
        )
    }

    /// Maps a point from the robot-local frame (x forward, y left) to the world frame.
    #[must_use]
    pub fn transform_point(&self, local: &Point2) -> Point2 {
        let (s, c) = self.theta.sin_cos();
        Point2::new(
            self.x + c * local.x - s * local.y,
            self.y + s * local.x + c * local.y,
        )
    }

    /// Maps a direction from the robot-local frame to the world frame.
    #[must_use]
    pub fn transform_vector(&self, local: &Vector2) -> Vector2 {
        let (s, c) = self.theta.sin_cos();
        Vector2::new(c * local.x - s * local.y, s * local.x + c * local.y)
    }

    /// The pose moved `forward` meters along its heading and `left` meters to its left,
    /// heading unchanged.
    #[must_use]
    pub fn advanced(&self, forward: Real, left: Real) -> Self {
        let p = self.transform_point(&Point2::new(forward, left));
        Self::new(p.x, p.y, self.theta)
    }

    /// The heading wrapped into (−π, π].
    #[must_use]
    pub fn normalized(&self) -> Self {
        Self::new(self.x, self.y, wrap_angle(self.theta))
    }

    /// Whether all three components are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// Wraps an angle (in radians) into (−π, π].
///
/// # Examples
///
/// ```
/// use sweep_core::math::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
/// assert!((wrap_angle(-PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn wrap_angle(angle: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    // `rem_euclid(TAU)` without its `fmod` call for the angles within one turn of 0
    // (−2π itself excluded: its `fmod` is −0), where `fmod` returns the angle itself:
    // the same value, bit for bit
    let a = if (0.0..TAU).contains(&angle) {
        angle
    } else if angle > -TAU && angle < 0.0 {
        angle + TAU
    } else {
        angle.rem_euclid(TAU)
    };
    if a > PI { a - TAU } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn isometry_round_trip() {
        let p = Pose::new(1.5, -2.0, 0.7);
        let q = Pose::from_isometry(&p.to_isometry());
        assert_relative_eq!(p.x, q.x);
        assert_relative_eq!(p.y, q.y);
        assert_relative_eq!(p.theta, q.theta, epsilon = 1e-12);
    }

    #[test]
    fn transform_matches_isometry() {
        let p = Pose::new(0.3, 0.4, 2.1);
        let local = Point2::new(0.2, -0.1);
        let a = p.transform_point(&local);
        let b = p.to_isometry() * local;
        assert_relative_eq!(a.x, b.x, epsilon = 1e-12);
        assert_relative_eq!(a.y, b.y, epsilon = 1e-12);
    }

    #[test]
    fn wrap_is_rem_euclid_bit_for_bit() {
        use std::f64::consts::{PI, TAU};
        let reference = |x: Real| {
            let a = x.rem_euclid(TAU);
            if a > PI { a - TAU } else { a }
        };
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut special = vec![0.0, -0.0, PI, -PI, TAU, -TAU, 1e-300, -1e-300, 7.0, -7.0];
        for k in -3..=3 {
            let t = Real::from(k) * TAU;
            special.extend([t, t + 1e-15, t - 1e-15, t + PI, t - PI]);
        }
        for v in special {
            for v in [
                v,
                f64::from_bits(v.to_bits() + 1),
                f64::from_bits(v.to_bits().wrapping_sub(1)),
            ] {
                assert_eq!(wrap_angle(v).to_bits(), reference(v).to_bits(), "{v:e}");
            }
        }
        for _ in 0..400_000 {
            // xorshift: angles of ±20 rad, and of every size
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = (x as Real / u64::MAX as Real - 0.5) * 40.0;
            let w = f64::from_bits(x);
            for v in [v, w] {
                assert_eq!(wrap_angle(v).to_bits(), reference(v).to_bits(), "{v:e}");
            }
        }
        assert!(wrap_angle(Real::NAN).is_nan());
    }

    #[test]
    fn wrap_is_in_range() {
        for k in -20..20 {
            let a = wrap_angle(f64::from(k) * 0.9);
            assert!(a > -std::f64::consts::PI - 1e-12 && a <= std::f64::consts::PI);
        }
    }
}
