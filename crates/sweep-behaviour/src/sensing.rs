//! Reading proximity sensors: where they point, and their ambient (background) level.

use crate::error::{Error, check};
use serde::{Deserialize, Serialize};
use sweep_core::Real;

/// Where a robot's proximity sensors point and which ones watch ahead and to each side.
///
/// Indices past the end of a reading are ignored (read as 0), so a layout never makes a
/// behaviour panic on a robot with fewer sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorLayout {
    /// Each sensor's pointing direction (robot frame, in radians, 0 ahead,
    /// counter-clockwise positive), in index order.
    pub bearings: Vec<Real>,
    /// The sensors that watch straight ahead.
    pub front: Vec<usize>,
    /// The sensors on the left (side and diagonal).
    pub left: Vec<usize>,
    /// The sensors on the right (side and diagonal).
    pub right: Vec<usize>,
}

impl Default for SensorLayout {
    fn default() -> Self {
        Self::khepera_ii()
    }
}

impl SensorLayout {
    /// The Khepera II's 8 sensors (and the vacuum preset's, on the same bearings):
    /// pointing 63°, 34°, 0°, 0°, −36°, −69°, 180°, 180°; front 2 and 3, left 0 and 1,
    /// right 4 and 5.
    #[must_use]
    pub fn khepera_ii() -> Self {
        Self {
            bearings: [63.0f64, 34.0, 0.0, 0.0, -36.0, -69.0, 180.0, 180.0]
                .iter()
                .map(|d| d.to_radians())
                .collect(),
            front: vec![2, 3],
            left: vec![0, 1],
            right: vec![4, 5],
        }
    }

    /// Checks that every bearing is finite and every index names a bearing.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        for &b in &self.bearings {
            check("sensor bearing", b, true, "must be finite")?;
        }
        let n = self.bearings.len();
        for &i in self.front.iter().chain(&self.left).chain(&self.right) {
            check(
                "sensor index",
                i as f64,
                i < n,
                "must name a sensor of the layout",
            )?;
        }
        Ok(())
    }
}

/// The ambient (background) level of each sensor, learnt as the smallest reading it has
/// given, but never above a cap: a real IR sensor reads 20–150 counts with nothing near,
/// and a robot that starts beside a wall must not learn the wall as background.
///
/// # Examples
///
/// ```
/// use sweep_behaviour::Ambient;
/// let mut a = Ambient::new(160);
/// a.update(&[90, 400]);
/// a.update(&[80, 420]);
/// assert_eq!(a.level(&[300, 420], 0), 220);
/// assert_eq!(a.level(&[300, 420], 1), 260); // capped at 160
/// assert_eq!(a.level(&[300, 420], 7), 0); // no such sensor
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ambient {
    floor: Vec<u16>,
    cap: u16,
}

impl Ambient {
    /// An empty estimate capped at `cap` counts.
    #[must_use]
    pub fn new(cap: u16) -> Self {
        Self {
            floor: Vec::new(),
            cap,
        }
    }

    /// Takes in one set of readings (allocates only when the sensor count grows).
    pub fn update(&mut self, readings: &[u16]) {
        if self.floor.len() < readings.len() {
            self.floor.resize(readings.len(), self.cap);
        }
        for (f, &r) in self.floor.iter_mut().zip(readings) {
            *f = (*f).min(r);
        }
    }

    /// Forgets what was learnt.
    pub fn clear(&mut self) {
        self.floor.clear();
    }

    /// Sensor `i`'s reading above its ambient level (0 for an unknown sensor).
    #[must_use]
    pub fn level(&self, readings: &[u16], i: usize) -> u16 {
        let Some(&r) = readings.get(i) else {
            return 0;
        };
        let floor = self.floor.get(i).copied().unwrap_or(self.cap);
        r.saturating_sub(floor)
    }

    /// The largest level among the sensors `indices`.
    #[must_use]
    pub fn max_level(&self, readings: &[u16], indices: &[usize]) -> u16 {
        indices
            .iter()
            .map(|&i| self.level(readings, i))
            .max()
            .unwrap_or(0)
    }

    /// The sum of the levels of the sensors `indices`.
    #[must_use]
    pub fn sum_level(&self, readings: &[u16], indices: &[usize]) -> u32 {
        indices
            .iter()
            .map(|&i| u32::from(self.level(readings, i)))
            .sum()
    }

    /// The largest level among the sensors of `layout` that point within `half_width`
    /// radians of `bearing` (robot frame).
    #[must_use]
    pub fn level_toward(
        &self,
        readings: &[u16],
        layout: &SensorLayout,
        bearing: Real,
        half_width: Real,
    ) -> u16 {
        layout
            .bearings
            .iter()
            .enumerate()
            .filter(|(_, b)| sweep_core::math::wrap_angle(**b - bearing).abs() <= half_width)
            .map(|(i, _)| self.level(readings, i))
            .max()
            .unwrap_or(0)
    }
}

/// 1 when `level` is at most `slow`, falling linearly to `floor` at `stop` and beyond:
/// the fraction of its cruise speed a behaviour keeps with an obstacle that close.
pub(crate) fn clearance_factor(level: u16, slow: u16, stop: u16, floor: Real) -> Real {
    if level <= slow || stop <= slow {
        return if level >= stop && stop <= slow {
            floor
        } else {
            1.0
        };
    }
    let t = (Real::from(level - slow) / Real::from(stop - slow)).min(1.0);
    1.0 - t * (1.0 - floor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_falls_linearly() {
        assert_eq!(clearance_factor(50, 100, 300, 0.25), 1.0);
        assert_eq!(clearance_factor(300, 100, 300, 0.25), 0.25);
        assert_eq!(clearance_factor(900, 100, 300, 0.25), 0.25);
        assert!((clearance_factor(200, 100, 300, 0.25) - 0.625).abs() < 1e-12);
    }

    #[test]
    fn khepera_layout_is_valid_and_bad_indices_are_errors() {
        assert!(SensorLayout::khepera_ii().validate().is_ok());
        let bad = SensorLayout {
            front: vec![9],
            ..SensorLayout::khepera_ii()
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn level_toward_picks_the_sensors_in_the_cone() {
        let layout = SensorLayout::khepera_ii();
        let mut a = Ambient::new(0);
        a.update(&[0; 8]);
        let r = [500, 0, 0, 0, 0, 0, 0, 300];
        assert_eq!(a.level_toward(&r, &layout, 1.2, 0.3), 500);
        assert_eq!(a.level_toward(&r, &layout, 0.0, 0.3), 0);
        assert_eq!(a.level_toward(&r, &layout, 3.1, 0.3), 300);
    }
}
