//! A composite in the manner of commercial vacuum robots: spiral, then wall following,
//! then bouncing, over and over, each phase a strategy of its own behind the trait.

use crate::error::{Error, check, non_negative, positive};
use crate::motion::{Explored, ambient};
use crate::random_walk::{RandomWalk, RandomWalkParams};
use crate::spiral::{HybridSpiral, HybridSpiralParams};
use crate::wall_follow::{WallFollow, WallFollowParams};
use rand::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::{Ambient, CoveragePercept, CoverageStrategy, Real, VelocitySetPoint};

/// The parameters of [`Composite`]'s default cycle; `docs/coverage.md` justifies the
/// defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CompositeParams {
    /// The longest spiral phase (in seconds). Default 15: a spiral from the room's
    /// middle reaches the walls of the Table 2 arenas well within it.
    pub spiral_time: Real,
    /// Length of the wall-following phase (in seconds). Default 20: about one lap
    /// round an 800 × 500 mm arena at 80 mm/s (edge cleaning).
    pub wall_time: Real,
    /// Length of the bouncing (random-walk) phase (in seconds). Default 15: it crosses
    /// the middle the spiral and the wall follower leave.
    pub bounce_time: Real,
    /// The spiral phase ends at the first obstacle: a sensor watching ahead (a Khepera's
    /// 1–4) reading more than this above its ambient level, or a bump (counts). Default
    /// 250, as the spiral's own obstacle threshold, so the wall follower starts at that
    /// obstacle.
    pub obstacle_threshold: u16,
    /// The composite keeps a coarse grid, on the odometry, of the cells of this side the
    /// robot has been in (in meters). Default 0.03, as the strategies' own.
    pub breakout_cell: Real,
    /// Having entered no new cell for this long, whatever the phase, the composite moves on
    /// to the next phase (in seconds; 0 = never). Default 5, as the wall follower's and the
    /// boustrophedon's breakout: a phase going round in circles (a wall follower round a
    /// pocket between furniture and a wall, a spiral held there) gives way to the next,
    /// whose different rules take the robot elsewhere.
    pub breakout_time: Real,
    /// The spiral phase's parameters (its own breakout is off by default).
    pub spiral: HybridSpiralParams,
    /// The wall-following phase's parameters (offset laps off: the phase is short; its
    /// own breakout off: the composite's covers it).
    pub wall: WallFollowParams,
    /// The bouncing phase's parameters.
    pub bounce: RandomWalkParams,
}

impl Default for CompositeParams {
    fn default() -> Self {
        Self {
            spiral_time: 15.0,
            wall_time: 20.0,
            bounce_time: 15.0,
            obstacle_threshold: 250,
            breakout_cell: 0.03,
            breakout_time: 5.0,
            spiral: HybridSpiralParams::default(),
            wall: WallFollowParams {
                offset_laps: 0,
                breakout_time: 0.0,
                ..WallFollowParams::default()
            },
            bounce: RandomWalkParams::default(),
        }
    }
}

impl CompositeParams {
    /// Checks every parameter, the phases' too.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            positive: spiral_time, wall_time, bounce_time, breakout_cell;
            non_negative: breakout_time;
        );
        self.spiral.validate()?;
        self.wall.validate()?;
        self.bounce.validate()
    }
}

/// One phase of a [`Composite`]: a strategy, how long it runs, and whether it ends at
/// the first obstacle.
pub struct CompositePhase {
    /// The strategy driving the robot in this phase.
    pub strategy: Box<dyn CoverageStrategy + Send>,
    /// The longest the phase lasts (in seconds).
    pub seconds: Real,
    /// Whether the phase also ends when an obstacle is sensed ahead or bumped.
    pub ends_at_obstacle: bool,
}

impl std::fmt::Debug for CompositePhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompositePhase")
            .field("strategy", &self.strategy.name())
            .field("seconds", &self.seconds)
            .field("ends_at_obstacle", &self.ends_at_obstacle)
            .finish()
    }
}

/// Phases run one after the other, round and round: by default a spiral until the first
/// obstacle (at most `spiral_time`), wall following for `wall_time`, bouncing for
/// `bounce_time`, as commercial vacuum robots do (spiral, edge cleaning, bounce).
///
/// Each phase is any [`CoverageStrategy`], driven through the trait. Having entered no
/// new cell of a coarse grid on the odometry for [`CompositeParams::breakout_time`],
/// whatever the phase, the composite moves on to the next phase. A phase starts
/// fresh: its strategy is reset and then shown the ambient readings the composite has
/// learnt, so that it does not take a wall it is started beside for background.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::{CoveragePercept, CoverageStrategy, Pose};
/// use sweep_coverage::Composite;
///
/// let mut vacuum = Composite::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let clear = [0u16; 8];
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = CoveragePercept { proximity: &clear, layout: &layout, odometry: Pose::default(), bumped: false, time: 0.0, dt: 0.01 };
/// let v = vacuum.command(&p, &mut rng);
/// assert!(v.linear > 0.0 && v.angular < 0.0); // it starts with a clockwise spiral
/// assert_eq!(vacuum.phase(), 0);
/// ```
#[derive(Debug)]
pub struct Composite {
    phases: Vec<CompositePhase>,
    obstacle_threshold: u16,
    baseline: Ambient,
    current: usize,
    /// When the current phase started (in seconds), `None` before the first tick.
    started: Option<Real>,
    /// The breakout's cell (in meters) and patience (in seconds; 0 = never).
    breakout_cell: Real,
    breakout_time: Real,
    /// Where the robot has been, over all phases.
    explored: Explored,
}

impl Default for Composite {
    fn default() -> Self {
        Self::from_valid(&CompositeParams::default())
    }
}

impl Composite {
    /// The spiral, wall-follow, bounce cycle with `params`.
    ///
    /// # Errors
    ///
    /// As [`CompositeParams::validate`].
    pub fn new(params: CompositeParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self::from_valid(&params))
    }

    fn from_valid(p: &CompositeParams) -> Self {
        let phases = vec![
            CompositePhase {
                strategy: Box::new(HybridSpiral::new(p.spiral).unwrap_or_default()),
                seconds: p.spiral_time,
                ends_at_obstacle: true,
            },
            CompositePhase {
                strategy: Box::new(WallFollow::new(p.wall).unwrap_or_default()),
                seconds: p.wall_time,
                ends_at_obstacle: false,
            },
            CompositePhase {
                strategy: Box::new(RandomWalk::new(p.bounce).unwrap_or_default()),
                seconds: p.bounce_time,
                ends_at_obstacle: false,
            },
        ];
        Self {
            phases,
            obstacle_threshold: p.obstacle_threshold,
            baseline: ambient(),
            current: 0,
            started: None,
            breakout_cell: p.breakout_cell,
            breakout_time: p.breakout_time,
            explored: Explored::default(),
        }
    }

    /// Any cycle of phases; an obstacle is a reading of a sensor watching ahead (a
    /// Khepera's 1–4) more than `obstacle_threshold` counts above ambient, or a bump. The
    /// breakout has [`CompositeParams`]' defaults; [`Composite::with_breakout`] changes it.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for no phases or a phase length that is not
    /// positive.
    pub fn from_phases(
        phases: Vec<CompositePhase>,
        obstacle_threshold: u16,
    ) -> Result<Self, Error> {
        check(
            "phases",
            phases.len() as f64,
            !phases.is_empty(),
            "at least one is needed",
        )?;
        let defaults = CompositeParams::default();
        for phase in &phases {
            positive("phase seconds", phase.seconds)?;
        }
        Ok(Self {
            phases,
            obstacle_threshold,
            baseline: ambient(),
            current: 0,
            started: None,
            breakout_cell: defaults.breakout_cell,
            breakout_time: defaults.breakout_time,
            explored: Explored::default(),
        })
    }

    /// The same composite with another breakout: after `seconds` (0 = never) without
    /// entering a new cell of side `cell` (in meters) on the odometry, it moves on to
    /// the next phase.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a cell that is not positive or a negative time.
    pub fn with_breakout(mut self, cell: Real, seconds: Real) -> Result<Self, Error> {
        positive("breakout_cell", cell)?;
        non_negative("breakout_time", seconds)?;
        self.breakout_cell = cell;
        self.breakout_time = seconds;
        Ok(self)
    }

    /// The index of the phase running now.
    #[must_use]
    pub fn phase(&self) -> usize {
        self.current
    }

    /// The phases.
    #[must_use]
    pub fn phases(&self) -> &[CompositePhase] {
        &self.phases
    }

    /// Starts phase `index` at `time`: resets its strategy and shows it the ambient
    /// readings.
    fn enter(&mut self, index: usize, percept: &CoveragePercept<'_>, rng: &mut dyn RngCore) {
        self.current = index;
        self.started = Some(percept.time);
        let ambient = self.baseline.levels().to_vec();
        let strategy = &mut self.phases[index].strategy;
        strategy.reset();
        let primer = CoveragePercept {
            proximity: &ambient,
            bumped: false,
            ..*percept
        };
        let _ = strategy.command(&primer, rng);
    }
}

impl CoverageStrategy for Composite {
    fn name(&self) -> &'static str {
        "composite"
    }

    fn reset(&mut self) {
        self.baseline.clear();
        self.current = 0;
        self.started = None;
        self.explored = Explored::default();
        for phase in &mut self.phases {
            phase.strategy.reset();
        }
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        self.baseline.update(percept.proximity);
        let stalled = self.explored.stalled(
            &percept.odometry,
            self.breakout_cell,
            self.breakout_time,
            percept.time,
        );
        let Some(started) = self.started else {
            self.enter(0, percept, rng);
            return self.phases[0].strategy.command(percept, rng);
        };
        let phase = &self.phases[self.current];
        let obstacle = percept.bumped
            || self.baseline.sees(
                percept.proximity,
                percept.layout.ahead(),
                self.obstacle_threshold,
            );
        if stalled
            || percept.time - started >= phase.seconds
            || (phase.ends_at_obstacle && obstacle)
        {
            let next = (self.current + 1) % self.phases.len();
            self.enter(next, percept, rng);
        }
        self.phases[self.current].strategy.command(percept, rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use sweep_core::Pose;

    use crate::motion::spoiled;

    fn percept(proximity: &[u16], time: Real) -> CoveragePercept<'_> {
        CoveragePercept {
            proximity,
            layout: crate::motion::khepera(),
            odometry: Pose::default(),
            bumped: false,
            time,
            dt: 0.01,
        }
    }

    #[test]
    fn the_spiral_ends_at_an_obstacle_and_the_others_by_time() {
        // The odometry stands still here, so the breakout is off.
        let mut c = Composite::default().with_breakout(0.05, 0.0).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [50u16; 8];
        let ahead = [100, 330, 650, 650, 320, 100, 50, 50];
        c.command(&percept(&clear, 0.0), &mut rng);
        c.command(&percept(&clear, 1.0), &mut rng);
        assert_eq!(c.phase(), 0);
        // A wall ahead: wall following, which turns away from it at once (it was
        // shown 50 counts as ambient, so it sees the wall).
        let v = c.command(&percept(&ahead, 2.0), &mut rng);
        assert_eq!(c.phase(), 1);
        assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
        c.command(&percept(&clear, 21.9), &mut rng);
        assert_eq!(c.phase(), 1);
        c.command(&percept(&clear, 22.0), &mut rng);
        assert_eq!(c.phase(), 2);
        c.command(&percept(&clear, 37.0), &mut rng);
        assert_eq!(c.phase(), 0, "round again");
        // Without an obstacle the spiral ends after 15 s.
        c.command(&percept(&clear, 52.0), &mut rng);
        assert_eq!(c.phase(), 1);
    }

    #[test]
    fn no_new_ground_for_the_patience_moves_on_to_the_next_phase() {
        // The odometry stands still (a robot held in a pocket): after 5 s the phase
        // gives way, long before the wall phase's 20 s are up.
        let mut c = Composite::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [50u16; 8];
        let ahead = [100, 330, 650, 650, 320, 100, 50, 50];
        c.command(&percept(&clear, 0.0), &mut rng);
        c.command(&percept(&ahead, 0.5), &mut rng);
        assert_eq!(c.phase(), 1);
        let mut t = 0.5;
        while c.phase() == 1 {
            t += 0.01;
            c.command(&percept(&clear, t), &mut rng);
            assert!(t < 10.0, "still in the wall phase");
        }
        assert_eq!(c.phase(), 2);
        assert!((4.9..5.1).contains(&t), "{t}");
        // Turned off, the phase runs its time.
        let mut c = Composite::default().with_breakout(0.05, 0.0).unwrap();
        c.command(&percept(&clear, 0.0), &mut rng);
        c.command(&percept(&ahead, 0.5), &mut rng);
        c.command(&percept(&clear, 20.0), &mut rng);
        assert_eq!(c.phase(), 1);
        assert!(Composite::default().with_breakout(-1.0, 5.0).is_err());
    }

    #[test]
    fn any_strategies_can_be_phases() {
        let phases = vec![
            CompositePhase {
                strategy: Box::new(RandomWalk::default()),
                seconds: 1.0,
                ends_at_obstacle: false,
            },
            CompositePhase {
                strategy: Box::new(WallFollow::default()),
                seconds: 1.0,
                ends_at_obstacle: false,
            },
        ];
        let mut c = Composite::from_phases(phases, 250).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        for k in 0..350 {
            c.command(&percept(&clear, f64::from(k) * 0.01), &mut rng);
        }
        assert_eq!(c.phase(), 1); // 0–1 s walk, 1–2 s follow, 2–3 s walk, 3–3.5 s follow
        assert_eq!(c.phases()[1].strategy.name(), "wall follow");
        assert!(Composite::from_phases(Vec::new(), 250).is_err());
    }

    #[test]
    fn bad_parameters_are_refused() {
        for p in spoiled::<CompositeParams>(&[|p| p.wall_time = 0.0, |p| p.spiral.speed = -1.0]) {
            assert!(matches!(Composite::new(p), Err(Error::InvalidParameter(_))));
        }
    }
}
