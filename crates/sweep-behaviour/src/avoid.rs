//! Priority 1: avoid collision (emergency stop).

use crate::error::Error;
use crate::motion::Drive;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::{Ambient, SensorLayout};
use sweep_core::{Behaviour, BehaviourPercept, Real, VelocitySetPoint};

/// The parameters of [`AvoidCollision`]; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AvoidCollisionParams {
    /// A front or diagonal sensor this far above its ambient level (counts) stops all
    /// forward motion. Default 350: about 25 mm from a white surface on the Khepera II's
    /// K-Team calibration, closer than every other behaviour lets the robot come.
    pub stop_level: u16,
    /// After a bump, back away this many body radii. Default 0.3.
    pub back_off_radii: Real,
    /// Backing-off speed as a fraction of the top speed. Default 0.3.
    pub back_off_fraction: Real,
    /// Turning rate away from the obstacle (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160 (real offsets are
    /// 20–150).
    pub ambient_cap: u16,
}

impl Default for AvoidCollisionParams {
    fn default() -> Self {
        Self {
            stop_level: 350,
            back_off_radii: 0.3,
            back_off_fraction: 0.3,
            turn_rate: 1.5,
            ambient_cap: 160,
        }
    }
}

impl AvoidCollisionParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            positive: back_off_radii;
            fraction: back_off_fraction;
            positive: turn_rate;
        );
        Ok(())
    }
}

/// Avoid collision, the highest priority: on a bump, back away from it while turning
/// away; with an obstacle very close ahead, stop and turn away from the side that reads
/// more. Silent otherwise. On an unusable percept (NaN pose, bad time step) it asks to
/// stop.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::AvoidCollision;
/// use sweep_core::{Behaviour, BehaviourPercept, Goal, Pose, VelocitySetPoint};
/// let mut avoid = AvoidCollision::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = |proximity| BehaviourPercept {
///     proximity, layout: &layout, pose: Pose::default(), bumped: false, bump_bearing: None, time: 0.0,
///     dt: 0.02, goal: &Goal::Stop, radius: 0.17, max_speed: 0.3,
///     last_command: VelocitySetPoint::STOP,
/// };
/// assert_eq!(avoid.opinion(&p(&[50; 8]), &mut rng), None); // nothing near
/// let wall_ahead = [50, 300, 700, 700, 50, 50, 50, 50];
/// let v = avoid.opinion(&p(&wall_ahead), &mut rng).unwrap();
/// assert_eq!(v.linear, 0.0);
/// assert!(v.angular < 0.0); // the left reads more: turn right
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AvoidCollision {
    params: AvoidCollisionParams,
    ambient: Ambient,
    backing: Option<Drive>,
}

validated_constructors!(AvoidCollision, AvoidCollisionParams);

impl AvoidCollision {
    fn with(params: AvoidCollisionParams) -> Self {
        Self {
            ambient: Ambient::new(params.ambient_cap),
            params,
            backing: None,
        }
    }

    fn turn_away(&self, proximity: &[u16], layout: &SensorLayout) -> Real {
        let l = self.ambient.sum_level(proximity, layout.left());
        let r = self.ambient.sum_level(proximity, layout.right());
        if l > r { -1.0 } else { 1.0 }
    }
}

impl Behaviour for AvoidCollision {
    fn name(&self) -> &'static str {
        "avoid collision"
    }

    fn reset(&mut self) {
        self.backing = None;
    }

    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        _rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        if !percept.is_valid() {
            self.backing = None;
            return Some(VelocitySetPoint::STOP);
        }
        self.ambient.update(percept.proximity);
        let p = &self.params;
        if percept.bumped {
            let bearing = percept.bump_bearing.unwrap_or(0.0);
            let ahead = bearing.abs() < std::f64::consts::FRAC_PI_2;
            let speed = p.back_off_fraction * percept.max_speed * if ahead { -1.0 } else { 1.0 };
            // Turn the front away from the bump: a bump on the left turns right.
            let away = if bearing > 0.0 { -1.0 } else { 1.0 };
            let angular = if ahead { 0.5 * away * p.turn_rate } else { 0.0 };
            self.backing = Some(Drive::new(
                p.back_off_radii * percept.radius,
                speed,
                angular,
                &percept.pose,
            ));
        }
        if let Some(drive) = &mut self.backing {
            if let Some(v) = drive.step(&percept.pose, percept.dt) {
                return Some(v);
            }
            self.backing = None;
        }
        let front = self
            .ambient
            .max_level(percept.proximity, percept.layout.ahead());
        if front >= p.stop_level {
            return Some(VelocitySetPoint::new(
                0.0,
                self.turn_away(percept.proximity, percept.layout) * p.turn_rate,
            ));
        }
        None
    }
}

impl AvoidCollision {
    /// Whether the behaviour is in the middle of backing away from a bump.
    #[must_use]
    pub fn is_backing_off(&self) -> bool {
        self.backing.is_some()
    }
}
