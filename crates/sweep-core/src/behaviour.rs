//! The behaviour and arbiter traits of the behaviour-based executor (paper §2, fig. 1):
//! behaviours turn a percept (proximity readings, the pose estimate, the current
//! operator's goal) into a velocity set-point or abstain, and an arbiter makes one
//! set-point of their opinions.
//!
//! `sweep-behaviour` holds the six behaviours of the paper, the fixed-priority arbiter and
//! the executor that maps operators to behaviours; this module holds only the vocabulary,
//! so that a user can write a behaviour or an arbiter depending on `sweep-core` alone.
//! [`ConstantBehaviour`] is the test double.

use crate::error::{Error, require_finite, require_positive};
use crate::math::{Point2, Pose, Real};
use crate::motion::VelocitySetPoint;
use crate::robot::ContactEvent;
use crate::sensor::SensorLayout;
use crate::shape::{Circle, Rect};
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use std::ops::DerefMut;

/// The geometric goal of the current operator, resolved from the map (world frame, in
/// meters). It is what the behaviours steer toward; the executor decides when it is met.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Goal {
    /// Stand still (the paper's `Wait()`).
    Stop,
    /// Pass the waypoints in order and end within `tolerance` meters of the last one
    /// (`FindDoor(D)`: the last one lies inside D's circle).
    Reach {
        /// The points to pass, the goal last (at least one).
        waypoints: Vec<Point2>,
        /// How close to the last waypoint counts as there (in meters, > 0).
        tolerance: Real,
    },
    /// Go through a door-object: from the approach point `from` on the near side, along
    /// the door's axis, through its circle, to `to` well inside the next sector
    /// (`TraverseDoor(D, S)`).
    PassDoor {
        /// The door's circle, centred on the wall.
        door: Circle,
        /// The approach point, on the door's axis on the near side.
        from: Point2,
        /// The far point, on the door's axis inside the next sector.
        to: Point2,
        /// How close to `to` counts as through (in meters, > 0).
        tolerance: Real,
    },
    /// Pass the waypoints and end anywhere inside `region` (`GoTo(S1, S2)`: the region
    /// around S2's centre).
    ReachRegion {
        /// The region to end in.
        region: Rect,
        /// The points to pass, the last one inside `region` (at least one).
        waypoints: Vec<Point2>,
    },
    /// Cover the region (`Clean(S)`: S's rectangle, or S's cells in it when the sector
    /// is not a rectangle); its boundary is a virtual wall.
    Cover {
        /// The region to cover.
        region: Rect,
        /// The cells of `region` that are the sector's floor, when not all of it is
        /// ([`Topology::sector_cells`](crate::Topology::sector_cells)); the edge of these
        /// cells is a virtual wall too.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cells: Option<std::sync::Arc<crate::mask::CellMask>>,
    },
}

impl Goal {
    /// A [`Goal::Cover`] of the whole of `region`.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{Goal, Point2, Rect};
    /// let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
    /// assert_eq!(Goal::cover(room), Goal::Cover { region: room, cells: None });
    /// ```
    #[must_use]
    pub fn cover(region: Rect) -> Self {
        Self::Cover {
            region,
            cells: None,
        }
    }

    /// The point the robot is finally heading for: the last waypoint, the far point of a
    /// door, the centre of a region to cover; `None` for [`Goal::Stop`].
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{Goal, Point2};
    /// let g = Goal::Reach { waypoints: vec![Point2::new(1.0, 0.0), Point2::new(2.0, 0.0)], tolerance: 0.1 };
    /// assert_eq!(g.final_point(), Some(Point2::new(2.0, 0.0)));
    /// assert_eq!(Goal::Stop.final_point(), None);
    /// ```
    #[must_use]
    pub fn final_point(&self) -> Option<Point2> {
        match self {
            Self::Stop => None,
            Self::Reach { waypoints, .. } | Self::ReachRegion { waypoints, .. } => {
                waypoints.last().copied()
            }
            Self::PassDoor { to, .. } => Some(*to),
            Self::Cover { region, .. } => Some(region.centre()),
        }
    }

    /// The waypoints of a [`Goal::Reach`] or [`Goal::ReachRegion`]; empty otherwise.
    #[must_use]
    pub fn waypoints(&self) -> &[Point2] {
        match self {
            Self::Reach { waypoints, .. } | Self::ReachRegion { waypoints, .. } => waypoints,
            _ => &[],
        }
    }

    /// Checks every number: finite coordinates, positive tolerances, at least one
    /// waypoint, a valid region.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] or [`Error::NonPositive`] naming the first bad number (an
    /// empty waypoint list is reported as a non-positive waypoint count).
    pub fn validate(&self) -> Result<(), Error> {
        let point = |what: &'static str, p: &Point2| -> Result<(), Error> {
            require_finite(what, p.x)?;
            require_finite(what, p.y).map(|_| ())
        };
        let waypoints = |w: &[Point2]| -> Result<(), Error> {
            if w.is_empty() {
                return Err(Error::NonPositive {
                    what: "waypoint count",
                    value: 0.0,
                });
            }
            w.iter().try_for_each(|p| point("waypoint", p))
        };
        match self {
            Self::Stop => Ok(()),
            Self::Reach {
                waypoints: w,
                tolerance,
            } => {
                waypoints(w)?;
                require_positive("goal tolerance", *tolerance).map(|_| ())
            }
            Self::PassDoor {
                door,
                from,
                to,
                tolerance,
            } => {
                Circle::new(door.centre, door.radius)?;
                point("door approach point", from)?;
                point("door far point", to)?;
                require_positive("door approach-to-far distance", (to - from).norm())?;
                require_positive("goal tolerance", *tolerance).map(|_| ())
            }
            Self::ReachRegion {
                region,
                waypoints: w,
            } => {
                Rect::new(region.min, region.max)?;
                waypoints(w)
            }
            Self::Cover { region, .. } => Rect::new(region.min, region.max).map(|_| ()),
        }
    }
}

/// What a behaviour perceives at one control tick.
///
/// Frames: `pose` is the pose estimate in the world frame (from the localisation layer,
/// or odometry); every bearing is in the robot frame (radians, 0 straight ahead,
/// counter-clockwise positive).
#[derive(Debug, Clone, Copy)]
pub struct BehaviourPercept<'a> {
    /// The proximity readings, one per sensor (raw counts, higher is closer), in the
    /// order of `layout`.
    pub proximity: &'a [u16],
    /// Where the sensors are and which ones watch where (the robot's
    /// [`Robot::sensor_layout`](crate::Robot::sensor_layout), or an override).
    pub layout: &'a SensorLayout,
    /// The pose estimate (world frame, meters and radians).
    pub pose: Pose,
    /// Whether the body bumped into something during the last step.
    pub bumped: bool,
    /// Where the bump was, as a bearing in the robot frame (in radians), when known.
    pub bump_bearing: Option<Real>,
    /// Time since an arbitrary origin (in seconds), increasing.
    pub time: Real,
    /// The control period (in seconds, > 0).
    pub dt: Real,
    /// The current operator's goal.
    pub goal: &'a Goal,
    /// The robot's body radius (in meters).
    pub radius: Real,
    /// The robot's top linear speed (in m/s).
    pub max_speed: Real,
    /// The set-point the robot was given at the previous tick (an efference copy: what
    /// the robot is trying to do).
    pub last_command: VelocitySetPoint,
}

impl<'a> BehaviourPercept<'a> {
    /// The coverage strategy's view of this percept (the pose estimate as its odometry).
    #[must_use]
    pub fn coverage_percept(&self) -> crate::coverage::CoveragePercept<'a> {
        crate::coverage::CoveragePercept {
            proximity: self.proximity,
            layout: self.layout,
            odometry: self.pose,
            bumped: self.bumped,
            time: self.time,
            dt: self.dt,
        }
    }

    /// Whether every number a behaviour relies on is usable: a finite pose, time and
    /// speeds, a positive `dt`, radius and top speed.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.pose.is_finite()
            && self.time.is_finite()
            && self.dt.is_finite()
            && self.dt > 0.0
            && self.radius.is_finite()
            && self.radius > 0.0
            && self.max_speed.is_finite()
            && self.max_speed > 0.0
            && self.bump_bearing.is_none_or(Real::is_finite)
    }
}

/// The bearing (robot frame, in radians) of the deepest of `contacts` as seen from the
/// body at `pose`, the pose the contacts were measured against (the true pose in a
/// simulation: a bump switch knows where on the body it was pressed, not where the
/// robot is); `None` without contacts.
///
/// # Examples
///
/// ```
/// use sweep_core::behaviour::bump_bearing;
/// use sweep_core::{ContactEvent, Point2, Pose, Surface, Vector2};
/// let hit = ContactEvent { point: Point2::new(0.0, 1.0), normal: -Vector2::y(), surface: Surface::Wall };
/// let b = bump_bearing(&[hit], &Pose::new(0.0, 0.0, 0.0)).unwrap();
/// assert!((b - std::f64::consts::FRAC_PI_2).abs() < 1e-12); // on the left
/// ```
#[must_use]
pub fn bump_bearing(contacts: &[ContactEvent], pose: &Pose) -> Option<Real> {
    let c = contacts.first()?;
    // The contact point is on the body's rim; the normal points from the obstacle to the
    // centre, so −normal is the direction of the obstacle.
    let d = if c.normal.norm_squared() > 0.0 {
        -c.normal
    } else {
        c.point - pose.position()
    };
    let world = d.y.atan2(d.x);
    let b = crate::math::wrap_angle(world - pose.theta);
    b.is_finite().then_some(b)
}

/// A behaviour: a percept in, a velocity set-point or no opinion out, every tick.
///
/// Randomness must come only from the `rng` handed in, so that a seeded run is
/// reproducible bit for bit. A behaviour must not panic on any percept; on one that is
/// not [valid](BehaviourPercept::is_valid) it should abstain or ask to stop.
pub trait Behaviour {
    /// A short name for traces and tables ("avoid collision", "go to point", …).
    fn name(&self) -> &str;

    /// Forgets all state: the next tick starts a new operator.
    fn reset(&mut self);

    /// The set-point this behaviour asks for, or `None` for no opinion.
    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint>;

    /// Whether this behaviour has done all it can for the current goal (a covering
    /// behaviour whose strategy has covered everything it can reach): an executor may
    /// end the operator as done. Default `false`.
    fn finished(&self) -> bool {
        false
    }

    /// Whether this behaviour still has work it planned for the current goal (a
    /// covering behaviour whose strategy has lanes left to drive): an executor told to
    /// may wait for it before it ends the operator on its own estimate. Default `false`.
    fn work_planned(&self) -> bool {
        false
    }
}

/// Any pointer to a behaviour is one (`Box<dyn Behaviour>`, `&mut B`, …), as `rand_core`
/// forwards `RngCore` through `DerefMut`.
impl<P> Behaviour for P
where
    P: DerefMut,
    P::Target: Behaviour,
{
    fn name(&self) -> &str {
        (**self).name()
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        (**self).opinion(percept, rng)
    }
    fn finished(&self) -> bool {
        (**self).finished()
    }
    fn work_planned(&self) -> bool {
        (**self).work_planned()
    }
}

/// What an arbiter decided: one set-point, and which behaviour it came from.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Decision {
    /// The set-point for the motion controller (stop when nobody spoke).
    pub set_point: VelocitySetPoint,
    /// The index (in the opinions' priority order) of the behaviour that won, or that
    /// weighed most in a fused command; `None` when no behaviour had an opinion.
    pub winner: Option<usize>,
}

/// An arbiter: the behaviours' opinions in, one set-point out.
pub trait Arbiter {
    /// A short name ("fixed priority", "weighted fusion", …).
    fn name(&self) -> &str;

    /// One decision from `opinions`, given in priority order (highest first; index `i`
    /// is the behaviour of priority rank `i`, `None` where it has no opinion).
    fn arbitrate(&mut self, opinions: &[Option<VelocitySetPoint>]) -> Decision;
}

/// Any pointer to an arbiter is one (`Box<dyn Arbiter>`, `&mut A`, …).
impl<P> Arbiter for P
where
    P: DerefMut,
    P::Target: Arbiter,
{
    fn name(&self) -> &str {
        (**self).name()
    }
    fn arbitrate(&mut self, opinions: &[Option<VelocitySetPoint>]) -> Decision {
        (**self).arbitrate(opinions)
    }
}

/// A test double: a behaviour that always gives the same opinion.
///
/// # Examples
///
/// ```
/// use rand_core::RngCore;
/// use sweep_core::behaviour::{Behaviour, BehaviourPercept, ConstantBehaviour, Goal};
/// use sweep_core::{Pose, VelocitySetPoint};
/// # struct Zero;
/// # impl RngCore for Zero {
/// #     fn next_u32(&mut self) -> u32 { 0 }
/// #     fn next_u64(&mut self) -> u64 { 0 }
/// #     fn fill_bytes(&mut self, d: &mut [u8]) { d.fill(0) }
/// # }
/// let mut b = ConstantBehaviour::new("cruise", Some(VelocitySetPoint::new(0.1, 0.0)));
/// let p = BehaviourPercept {
///     proximity: &[], layout: sweep_core::SensorLayout::empty(), pose: Pose::default(), bumped: false, bump_bearing: None, time: 0.0,
///     dt: 0.01, goal: &Goal::Stop, radius: 0.035, max_speed: 0.1,
///     last_command: VelocitySetPoint::STOP,
/// };
/// assert_eq!(b.opinion(&p, &mut Zero), Some(VelocitySetPoint::new(0.1, 0.0)));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantBehaviour {
    name: String,
    opinion: Option<VelocitySetPoint>,
}

impl ConstantBehaviour {
    /// A behaviour called `name` that always says `opinion`.
    #[must_use]
    pub fn new(name: impl Into<String>, opinion: Option<VelocitySetPoint>) -> Self {
        Self {
            name: name.into(),
            opinion,
        }
    }
}

impl Behaviour for ConstantBehaviour {
    fn name(&self) -> &str {
        &self.name
    }
    fn reset(&mut self) {}
    fn opinion(
        &mut self,
        _percept: &BehaviourPercept<'_>,
        _rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        self.opinion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_validation_names_bad_numbers() {
        assert!(Goal::Stop.validate().is_ok());
        let bad = Goal::Reach {
            waypoints: vec![Point2::new(Real::NAN, 0.0)],
            tolerance: 0.1,
        };
        assert!(bad.validate().is_err());
        let empty = Goal::Reach {
            waypoints: vec![],
            tolerance: 0.1,
        };
        assert!(empty.validate().is_err());
        let door = Goal::PassDoor {
            door: Circle {
                centre: Point2::origin(),
                radius: 0.45,
            },
            from: Point2::new(0.0, -0.3),
            to: Point2::new(0.0, 0.8),
            tolerance: 0.1,
        };
        assert!(door.validate().is_ok());
        let json = serde_json::to_string(&door).unwrap();
        let back: Goal = serde_json::from_str(&json).unwrap();
        assert_eq!(back, door);
    }

    #[test]
    fn bump_bearing_is_in_the_robot_frame() {
        let hit = ContactEvent {
            point: Point2::new(1.0, 0.0),
            normal: -crate::math::Vector2::x(),
            surface: crate::geometry::Surface::Wall,
        };
        // Facing +y, an obstacle at +x is on the right.
        let b = bump_bearing(&[hit], &Pose::new(0.0, 0.0, std::f64::consts::FRAC_PI_2)).unwrap();
        assert!((b + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(bump_bearing(&[], &Pose::default()).is_none());
    }
}
