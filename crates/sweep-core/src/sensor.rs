//! The proximity-sensor model a robot publishes ([`SensorLayout`]: where each sensor sits,
//! where it points, how far it sees, and which ones watch ahead, to each side and
//! behind) and the ambient-level learner every reader of raw counts shares
//! ([`Ambient`]).
//!
//! A robot defines its layout once ([`Robot::sensor_layout`](crate::Robot::sensor_layout));
//! behaviours and coverage strategies find it in their percepts and never assume a
//! sensor count or an index.

use crate::error::Error;
use crate::math::{Point2, Real, wrap_angle};
use serde::{Deserialize, Serialize};
use std::borrow::Borrow;

/// Side sensors pointing less than this far from straight ahead (in radians, 50°) also
/// watch ahead ([`SensorLayout::ahead`]): a Khepera II's 45° sensors (34°, −36°), not
/// its side ones (63°, −69°), which see walls the robot is merely passing.
pub const AHEAD_HALF_WIDTH: Real = 50.0 * std::f64::consts::PI / 180.0;

/// One proximity sensor (robot frame: x forward, y left).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Sensor {
    /// Where the sensor sits (robot frame, in meters).
    pub position: Point2,
    /// Where it points (robot frame, in radians, 0 ahead, counter-clockwise positive).
    pub bearing: Real,
    /// The farthest it sees (in meters, from the sensor).
    pub range: Real,
}

impl Sensor {
    /// A sensor at `position` pointing at `bearing` and seeing `range` meters.
    #[must_use]
    pub const fn new(position: Point2, bearing: Real, range: Real) -> Self {
        Self {
            position,
            bearing,
            range,
        }
    }

    /// How far to the left of the robot's axis the sensor looks: the lateral (y)
    /// coordinate of the end of its range (in meters; negative on the right).
    #[must_use]
    pub fn lateral(&self) -> Real {
        self.position.y + self.range * self.bearing.sin()
    }
}

/// A side of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The left (counter-clockwise of ahead).
    Left,
    /// The right.
    Right,
}

impl Side {
    /// +1 for left, −1 for right: the sign of a turn toward this side.
    #[must_use]
    pub const fn sign(self) -> Real {
        match self {
            Self::Left => 1.0,
            Self::Right => -1.0,
        }
    }

    /// The other side.
    #[must_use]
    pub const fn opposite(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }
}

/// A robot's proximity sensors, in index order (the order of its readings), and which
/// ones watch straight ahead, to the left, to the right and behind.
///
/// Every query returns sensor indices in increasing order. Indices past the end of a
/// reading are read as nothing seen, so a layout never makes a reader panic.
///
/// # Examples
///
/// ```
/// use sweep_core::sensor::{Sensor, SensorLayout, Side};
/// use sweep_core::Point2;
///
/// // Five sensors on a 0.1 m disc, at 90°, 45°, 0°, −45°, −90°, seeing 0.15 m.
/// let sensors = [90.0f64, 45.0, 0.0, -45.0, -90.0].map(|d| {
///     let b = d.to_radians();
///     Sensor::new(Point2::new(0.1 * b.cos(), 0.1 * b.sin()), b, 0.15)
/// });
/// let layout = SensorLayout::from_sensors(sensors.to_vec()).unwrap();
/// assert_eq!((layout.front(), layout.left(), layout.right()), (&[2][..], &[0, 1][..], &[3, 4][..]));
/// assert_eq!(layout.ahead().collect::<Vec<_>>(), [1, 2, 3]);
/// assert_eq!(layout.side_sensor(Side::Right), Some(4));
/// assert_eq!(layout.diagonal(Side::Left), Some(1));
/// assert_eq!(layout.half(Side::Left).collect::<Vec<_>>(), [0, 1]);
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(try_from = "LayoutFields", into = "LayoutFields")]
#[non_exhaustive]
pub struct SensorLayout {
    sensors: Vec<Sensor>,
    front: Vec<usize>,
    left: Vec<usize>,
    right: Vec<usize>,
    rear: Vec<usize>,
    /// The groups' derived sets as bit masks, for up to [`MASK_SENSORS`] sensors (the
    /// iterators below are asked for every step): `None` for more sensors.
    masks: Option<Masks>,
}

/// A [`SensorLayout`] as it is written and read (read through [`SensorLayout::new`],
/// which checks it).
#[derive(Serialize, Deserialize)]
struct LayoutFields {
    sensors: Vec<Sensor>,
    front: Vec<usize>,
    left: Vec<usize>,
    right: Vec<usize>,
    rear: Vec<usize>,
}

impl TryFrom<LayoutFields> for SensorLayout {
    type Error = Error;

    fn try_from(f: LayoutFields) -> Result<Self, Error> {
        Self::new(f.sensors, f.front, f.left, f.right, f.rear)
    }
}

impl From<SensorLayout> for LayoutFields {
    fn from(l: SensorLayout) -> Self {
        Self {
            sensors: l.sensors,
            front: l.front,
            left: l.left,
            right: l.right,
            rear: l.rear,
        }
    }
}

/// The most sensors whose groups [`Masks`] holds.
const MASK_SENSORS: usize = 64;

/// Bit i of each mask is set when sensor i belongs to the set: [`SensorLayout::forward`],
/// [`SensorLayout::ahead`], [`SensorLayout::half`] of each side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Masks {
    forward: u64,
    ahead: u64,
    left_half: u64,
    right_half: u64,
}

/// The layout of a robot without proximity sensors.
static EMPTY: SensorLayout = SensorLayout {
    sensors: Vec::new(),
    front: Vec::new(),
    left: Vec::new(),
    right: Vec::new(),
    rear: Vec::new(),
    masks: Some(Masks {
        forward: 0,
        ahead: 0,
        left_half: 0,
        right_half: 0,
    }),
};

/// Bearings within this of straight ahead (in radians, 20°) make a front sensor in
/// [`SensorLayout::from_sensors`].
const FRONT_HALF_WIDTH: Real = 20.0 * std::f64::consts::PI / 180.0;
/// Bearings beyond this (in radians, 135°) make a rear sensor.
const REAR_FROM: Real = 135.0 * std::f64::consts::PI / 180.0;

impl SensorLayout {
    /// No sensors (a static layout, the default of
    /// [`Robot::sensor_layout`](crate::Robot::sensor_layout)).
    #[must_use]
    pub fn empty() -> &'static Self {
        &EMPTY
    }

    /// `sensors` with the index groups given: `front` watch straight ahead, `left` and
    /// `right` to each side (side and diagonal sensors), `rear` behind.
    ///
    /// # Errors
    ///
    /// As [`SensorLayout::validate`].
    pub fn new(
        sensors: Vec<Sensor>,
        front: Vec<usize>,
        left: Vec<usize>,
        right: Vec<usize>,
        rear: Vec<usize>,
    ) -> Result<Self, Error> {
        let mut layout = Self {
            sensors,
            front,
            left,
            right,
            rear,
            masks: None,
        };
        for g in [
            &mut layout.front,
            &mut layout.left,
            &mut layout.right,
            &mut layout.rear,
        ] {
            g.sort_unstable();
            g.dedup();
        }
        layout.validate()?;
        if layout.len() <= MASK_SENSORS {
            let mask = |set: &mut dyn Iterator<Item = usize>| set.fold(0u64, |m, i| m | 1 << i);
            let masks = Masks {
                forward: mask(&mut layout.forward_by_search()),
                ahead: mask(&mut layout.ahead_by_search()),
                left_half: mask(&mut layout.half_by_search(Side::Left)),
                right_half: mask(&mut layout.half_by_search(Side::Right)),
            };
            layout.masks = Some(masks);
        }
        Ok(layout)
    }

    /// `sensors` grouped by bearing: within 20° of ahead front, beyond 135° rear, the
    /// others left (positive bearing) or right.
    ///
    /// # Errors
    ///
    /// As [`SensorLayout::validate`].
    pub fn from_sensors(sensors: Vec<Sensor>) -> Result<Self, Error> {
        let (mut front, mut left, mut right, mut rear) = (vec![], vec![], vec![], vec![]);
        for (i, s) in sensors.iter().enumerate() {
            let b = wrap_angle(s.bearing);
            let group = if b.abs() <= FRONT_HALF_WIDTH {
                &mut front
            } else if b.abs() > REAR_FROM {
                &mut rear
            } else if b > 0.0 {
                &mut left
            } else {
                &mut right
            };
            group.push(i);
        }
        Self::new(sensors, front, left, right, rear)
    }

    /// Checks every number (finite positions and bearings, positive finite ranges) and
    /// that every index of a group names a sensor.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidSensor`] naming the first bad sensor or index.
    pub fn validate(&self) -> Result<(), Error> {
        for (index, s) in self.sensors.iter().enumerate() {
            let bad = |what| Err(Error::InvalidSensor { index, what });
            if !(s.position.x.is_finite() && s.position.y.is_finite()) {
                return bad("position must be finite");
            }
            if !s.bearing.is_finite() {
                return bad("bearing must be finite");
            }
            if !(s.range.is_finite() && s.range > 0.0) {
                return bad("range must be positive and finite");
            }
        }
        let n = self.sensors.len();
        let groups = [&self.front, &self.left, &self.right, &self.rear];
        if let Some(&index) = groups.into_iter().flatten().find(|&&i| i >= n) {
            return Err(Error::InvalidSensor {
                index,
                what: "a group names a sensor the layout does not have",
            });
        }
        Ok(())
    }

    /// The sensors, in index order.
    #[must_use]
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// How many sensors.
    #[must_use]
    pub fn len(&self) -> usize {
        self.sensors.len()
    }

    /// Whether there are no sensors.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.sensors.is_empty()
    }

    /// Sensor `i`'s bearing (robot frame, in radians), `None` past the end.
    #[must_use]
    pub fn bearing(&self, i: usize) -> Option<Real> {
        self.sensors.get(i).map(|s| s.bearing)
    }

    /// The sensors that watch straight ahead.
    #[must_use]
    pub fn front(&self) -> &[usize] {
        &self.front
    }

    /// The sensors on the left (side and diagonal).
    #[must_use]
    pub fn left(&self) -> &[usize] {
        &self.left
    }

    /// The sensors on the right (side and diagonal).
    #[must_use]
    pub fn right(&self) -> &[usize] {
        &self.right
    }

    /// The sensors that watch behind.
    #[must_use]
    pub fn rear(&self) -> &[usize] {
        &self.rear
    }

    /// The sensors of `side` ([`SensorLayout::left`] or [`SensorLayout::right`]).
    #[must_use]
    pub fn side(&self, side: Side) -> &[usize] {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// Whether sensor `i` watches ahead or to a side (not behind).
    fn is_forward(&self, i: usize) -> bool {
        self.front.contains(&i) || self.left.contains(&i) || self.right.contains(&i)
    }

    /// The sensors of a set: those of bit mask `pick(masks)` when the layout has masks,
    /// else those `search` accepts.
    fn members<'a>(
        &'a self,
        pick: impl Fn(&Masks) -> u64 + 'a,
        search: impl Fn(usize) -> bool + 'a,
    ) -> impl Iterator<Item = usize> + 'a {
        let mask = self.masks.as_ref().map(pick);
        (0..self.len()).filter(move |&i| match mask {
            Some(m) => m >> i & 1 != 0,
            None => search(i),
        })
    }

    /// The sensors that see what the robot is about to meet: the front ones and the
    /// side ones pointing within [`AHEAD_HALF_WIDTH`] of ahead.
    pub fn ahead(&self) -> impl Iterator<Item = usize> + '_ {
        self.members(|m| m.ahead, |i| self.is_ahead(i))
    }

    /// [`SensorLayout::ahead`] by searching the groups.
    fn ahead_by_search(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.is_ahead(i))
    }

    /// Whether sensor `i` is one of [`SensorLayout::ahead`].
    fn is_ahead(&self, i: usize) -> bool {
        self.front.contains(&i)
            || ((self.left.contains(&i) || self.right.contains(&i))
                && wrap_angle(self.sensors[i].bearing).abs() < AHEAD_HALF_WIDTH)
    }

    /// The front, left and right sensors (all but the rear ones).
    pub fn forward(&self) -> impl Iterator<Item = usize> + '_ {
        self.members(|m| m.forward, |i| self.is_forward(i))
    }

    /// [`SensorLayout::forward`] by searching the groups.
    fn forward_by_search(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.is_forward(i))
    }

    /// The side sensors pointing within [`AHEAD_HALF_WIDTH`] of ahead (the diagonal
    /// ones, on both sides).
    pub fn diagonals(&self) -> impl Iterator<Item = usize> + '_ {
        self.ahead().filter(|i| !self.front.contains(i))
    }

    /// The forward sensors ([`SensorLayout::forward`]) that look to `side` of the
    /// robot's axis ([`Sensor::lateral`]): for a Khepera II's left, 0, 1 and the left
    /// one of the two front sensors.
    pub fn half(&self, side: Side) -> impl Iterator<Item = usize> + '_ {
        let pick = move |m: &Masks| match side {
            Side::Left => m.left_half,
            Side::Right => m.right_half,
        };
        self.members(pick, move |i| self.is_half(side, i))
    }

    /// [`SensorLayout::half`] by searching the groups.
    fn half_by_search(&self, side: Side) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(move |&i| self.is_half(side, i))
    }

    /// Whether sensor `i` is one of [`SensorLayout::half`] of `side`.
    fn is_half(&self, side: Side, i: usize) -> bool {
        self.is_forward(i) && self.sensors[i].lateral() * side.sign() > 0.0
    }

    /// The sensor of `among` pointing nearest `bearing` (the first of equals).
    #[must_use]
    pub fn nearest(&self, bearing: Real, among: &[usize]) -> Option<usize> {
        among
            .iter()
            .copied()
            .filter(|&i| i < self.len())
            .min_by(|&a, &b| {
                let d = |i: usize| wrap_angle(self.sensors[i].bearing - bearing).abs();
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            })
    }

    /// The side sensor of `side`: the one of that side's group pointing nearest ±90°.
    #[must_use]
    pub fn side_sensor(&self, side: Side) -> Option<usize> {
        self.nearest(side.sign() * std::f64::consts::FRAC_PI_2, self.side(side))
    }

    /// The diagonal sensor of `side`: the one of that side's group pointing nearest
    /// ±45°.
    #[must_use]
    pub fn diagonal(&self, side: Side) -> Option<usize> {
        self.nearest(side.sign() * std::f64::consts::FRAC_PI_4, self.side(side))
    }

    /// The sensors pointing within `half_width` radians of `bearing` (robot frame).
    pub fn within(&self, bearing: Real, half_width: Real) -> impl Iterator<Item = usize> + '_ {
        (0..self.len())
            .filter(move |&i| wrap_angle(self.sensors[i].bearing - bearing).abs() <= half_width)
    }

    /// How far from the robot's centre the sensors reach (in meters): the largest
    /// distance of a sensor plus its range; 0 without sensors.
    #[must_use]
    pub fn reach(&self) -> Real {
        self.sensors
            .iter()
            .map(|s| s.position.coords.norm() + s.range)
            .fold(0.0, Real::max)
    }
}

/// Each sensor's ambient (background) level, learnt as the smallest reading it has
/// given but never above a cap: real IR sensors read 20–150 counts with nothing in
/// sight, different for every unit, so thresholds count above this level; and a robot
/// started beside a wall must not learn the wall as its background.
///
/// # Examples
///
/// ```
/// use sweep_core::sensor::Ambient;
/// let mut a = Ambient::new(160);
/// a.update(&[90, 400]);
/// a.update(&[80, 420]);
/// assert_eq!(a.level(&[300, 420], 0), 220);
/// assert_eq!(a.level(&[300, 420], 1), 260); // capped at 160
/// assert_eq!(a.level(&[300, 420], 7), 0); // no such sensor
/// assert!(a.sees(&[300, 420], &[0, 1], 250));
/// assert_eq!(a.levels(), &[80, 160]);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ambient {
    levels: Vec<u16>,
    cap: u16,
}

impl Ambient {
    /// An empty estimate whose levels never exceed `cap` counts.
    #[must_use]
    pub fn new(cap: u16) -> Self {
        Self {
            levels: Vec::new(),
            cap,
        }
    }

    /// Takes in one set of readings; a new sensor count (another robot) starts over.
    /// Allocates only then.
    pub fn update(&mut self, readings: &[u16]) {
        if self.levels.len() != readings.len() {
            self.levels.clear();
            self.levels
                .extend(readings.iter().map(|&v| v.min(self.cap)));
        }
        for (a, &v) in self.levels.iter_mut().zip(readings) {
            *a = (*a).min(v);
        }
    }

    /// Forgets what was learnt.
    pub fn clear(&mut self) {
        self.levels.clear();
    }

    /// The levels learnt so far, one per sensor (empty before the first update).
    #[must_use]
    pub fn levels(&self) -> &[u16] {
        &self.levels
    }

    /// Sensor `i`'s reading above its ambient level (0 for a sensor not read or not
    /// learnt yet).
    #[must_use]
    pub fn level(&self, readings: &[u16], i: usize) -> u16 {
        match (readings.get(i), self.levels.get(i)) {
            (Some(&v), Some(&a)) => v.saturating_sub(a),
            _ => 0,
        }
    }

    /// The largest level among `sensors` (0 for none).
    #[must_use]
    pub fn max_level<I>(&self, readings: &[u16], sensors: I) -> u16
    where
        I: IntoIterator,
        I::Item: Borrow<usize>,
    {
        self.levels_of(readings, sensors).max().unwrap_or(0)
    }

    /// The sum of the levels of `sensors`.
    #[must_use]
    pub fn sum_level<I>(&self, readings: &[u16], sensors: I) -> u32
    where
        I: IntoIterator,
        I::Item: Borrow<usize>,
    {
        self.levels_of(readings, sensors).map(u32::from).sum()
    }

    /// Whether any of `sensors` reads more than `margin` above its level.
    #[must_use]
    pub fn sees<I>(&self, readings: &[u16], sensors: I, margin: u16) -> bool
    where
        I: IntoIterator,
        I::Item: Borrow<usize>,
    {
        self.levels_of(readings, sensors).any(|l| l > margin)
    }

    /// The levels of `sensors`, in their order: what the queries above fold.
    fn levels_of<'a, I>(&'a self, readings: &'a [u16], sensors: I) -> impl Iterator<Item = u16> + 'a
    where
        I: IntoIterator,
        I::IntoIter: 'a,
        I::Item: Borrow<usize>,
    {
        sensors
            .into_iter()
            .map(move |i| self.level(readings, *i.borrow()))
    }

    /// The largest level among the sensors of `layout` pointing within `half_width`
    /// radians of `bearing` (robot frame).
    #[must_use]
    pub fn level_toward(
        &self,
        readings: &[u16],
        layout: &SensorLayout,
        bearing: Real,
        half_width: Real,
    ) -> u16 {
        self.max_level(readings, layout.within(bearing, half_width))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(n: usize) -> SensorLayout {
        let sensors = (0..n)
            .map(|k| {
                let b = std::f64::consts::TAU * k as Real / n as Real;
                Sensor::new(Point2::new(0.1 * b.cos(), 0.1 * b.sin()), b, 0.1)
            })
            .collect();
        SensorLayout::from_sensors(sensors).unwrap()
    }

    #[test]
    fn the_masks_give_the_sets_the_groups_give() {
        for n in [0, 1, 5, 8, 12, 64, 65, 100] {
            let l = ring(n);
            assert_eq!(l.masks.is_some(), n <= MASK_SENSORS, "{n}");
            let v = |it: &mut dyn Iterator<Item = usize>| it.collect::<Vec<_>>();
            assert_eq!(v(&mut l.forward()), v(&mut l.forward_by_search()), "{n}");
            assert_eq!(v(&mut l.ahead()), v(&mut l.ahead_by_search()), "{n}");
            for side in [Side::Left, Side::Right] {
                assert_eq!(v(&mut l.half(side)), v(&mut l.half_by_search(side)), "{n}");
            }
            if n == 12 {
                assert_eq!(v(&mut l.forward()), [0, 1, 2, 3, 4, 8, 9, 10, 11]);
                assert_eq!(v(&mut l.ahead()), [0, 1, 11]);
                assert_eq!(v(&mut l.half(Side::Left)), [1, 2, 3, 4]);
            }
            // written and read back through the checks, masks and all
            let json = serde_json::to_string(&l).unwrap();
            assert!(!json.contains("masks"));
            let back: SensorLayout = serde_json::from_str(&json).unwrap();
            assert_eq!(back, l);
        }
        // a group naming a sensor that is not there is refused on reading
        let bad = r#"{"sensors":[],"front":[3],"left":[],"right":[],"rear":[]}"#;
        assert!(serde_json::from_str::<SensorLayout>(bad).is_err());
        assert_eq!(SensorLayout::empty().forward().count(), 0);
    }

    #[test]
    fn a_ring_is_grouped_by_bearing() {
        let l = ring(12); // every 30°
        assert_eq!(l.front(), &[0]);
        assert_eq!(l.left(), &[1, 2, 3, 4]);
        assert_eq!(l.right(), &[8, 9, 10, 11]);
        assert_eq!(l.rear(), &[5, 6, 7]);
        assert_eq!(l.ahead().collect::<Vec<_>>(), [0, 1, 11]);
        assert_eq!(l.side_sensor(Side::Left), Some(3));
        assert_eq!(l.side_sensor(Side::Right), Some(9));
        // 30° and 60° are as near 45°: the first
        assert_eq!(l.diagonal(Side::Left), Some(1));
        assert_eq!(l.half(Side::Right).collect::<Vec<_>>(), [8, 9, 10, 11]);
        assert!((l.reach() - 0.2).abs() < 1e-12);
        assert!(SensorLayout::empty().is_empty());
        assert_eq!(SensorLayout::empty().ahead().count(), 0);
    }

    #[test]
    fn bad_sensors_and_indices_are_named() {
        let s = Sensor::new(Point2::origin(), 0.0, 0.1);
        let bad = SensorLayout::new(vec![s], vec![0, 3], vec![], vec![], vec![]);
        assert_eq!(
            bad,
            Err(Error::InvalidSensor {
                index: 3,
                what: "a group names a sensor the layout does not have"
            })
        );
        let nan = Sensor::new(Point2::origin(), Real::NAN, 0.1);
        assert!(matches!(
            SensorLayout::from_sensors(vec![s, nan]),
            Err(Error::InvalidSensor { index: 1, .. })
        ));
        let blind = Sensor::new(Point2::origin(), 0.0, 0.0);
        assert!(SensorLayout::from_sensors(vec![blind]).is_err());
    }

    #[test]
    fn the_ambient_level_is_the_smallest_reading_but_never_above_the_cap() {
        let mut a = Ambient::new(150);
        // Started beside a wall on the right: sensors 4 and 5 see it from the first tick.
        a.update(&[60, 40, 30, 30, 290, 900, 50, 70]);
        a.update(&[55, 45, 35, 25, 300, 880, 45, 75]);
        assert_eq!(a.levels(), &[55, 40, 30, 25, 150, 150, 45, 70]);
        let r = [55, 40, 30, 25, 290, 900, 45, 70];
        assert_eq!(a.level(&r, 5), 750);
        assert!(a.sees(&r, [5], 600) && !a.sees(&r, [5], 750));
        assert_eq!(a.max_level(&r, [4, 5]), 750);
        assert_eq!(a.sum_level(&r, [4, 5]), 890);
        // Another robot: starts over.
        a.update(&[10, 10]);
        assert_eq!(a.levels(), &[10, 10]);
        a.clear();
        assert_eq!(a.level(&r, 0), 0);
    }
}
