//! Systematic lanes over a known region: boustrophedon lanes planned on a grid of the
//! region's cells and followed on the pose estimate, replanned around the obstacles
//! the sensors and bumps find, then the gaps the footprint left.

mod map;

use crate::error::{Error, check, fraction, positive};
use crate::random_walk::{RandomWalk, RandomWalkParams};
use map::{Cell, RegionMap};
use rand::RngCore;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use sweep_core::math::wrap_angle;
use sweep_core::sensor::Ambient;
use sweep_core::{
    CoveragePercept, CoverageRegion, CoverageStrategy, Point2, Real, Vector2, VelocitySetPoint,
};

/// How fast the robot slows for the end of its plan (in m/s²): from 0.25 m/s in the
/// last 4 cm.
const APPROACH_DECELERATION: Real = 0.5;

/// The parameters of [`Lanes`]; `docs/coverage.md` justifies the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct LanesParams {
    /// Forward speed along lanes and paths (in m/s). Default 0.25: the vacuum's
    /// cleaning speed.
    pub speed: Real,
    /// Lanes lie this share of the body's diameter closer than the diameter (fraction
    /// in [0, 0.9]). Default 0.1: 34 mm of overlap for the vacuum, which the pose
    /// estimate's 2 cm error and the lanes' wobble leave unswept otherwise.
    pub overlap: Real,
    /// The grid's cell, in body radii. Default 0.25 (42.5 mm for the vacuum).
    pub cell_radii: Real,
    /// The robot's centre keeps this many body radii beyond one radius from known walls
    /// and obstacles at a lane's cells. Default 0.1: close enough that the strip
    /// along a wall is swept, far enough that the estimate's error rarely bumps.
    pub clearance_radii: Real,
    /// A sensor that reads this many counts above its ambient level sees an obstacle
    /// (those pointing ahead, and every other one that sees no farther than the body's
    /// radius: those on the sides map a piece of furniture's sides as the robot passes
    /// them). Default 250: a few centimetres from a white surface.
    pub obstacle_level: u16,
    /// The obstacle is marked this far beyond the body's rim along the sensor's axis (in
    /// body radii), in that cell and the cell to either side across the axis: the
    /// marks of neighbouring lanes then close up along a piece of furniture's front,
    /// where single cells left holes a plan slipped through to the floor the map
    /// still counted behind it. Default 0.1.
    pub obstacle_range_radii: Real,
    /// Turning rate gain on the heading error (in rad/s per radian). Default 5: the
    /// turn at a lane's end runs at the full `turn_rate` to within 0.4 rad, and the
    /// robot holds its lane more tightly (3 took the office 4–7 % longer, seeds
    /// 0–79, `docs/experiments.md`).
    pub heading_gain: Real,
    /// Largest turning rate (in rad/s). Default 2.
    pub turn_rate: Real,
    /// A heading error above this turns in place (in radians). Default 0.6.
    pub turn_in_place: Real,
    /// No progress toward the waypoint for this long gives the target up for now (in
    /// seconds). Default 4.
    pub stall_time: Real,
    /// After a bump the robot backs off for this long (in seconds). Default 0.4.
    pub back_off_time: Real,
    /// The strategy says it is finished only once its footprint swept this share of
    /// the cells it can reach as its map knows them: within its radius of a cell its
    /// centre may stand at (fraction). Short of it — the way to the rest was
    /// not found — it walks as the paper's random walk does, planning again every
    /// `retry_time`, until the executor's estimate or budget ends the `Clean`.
    /// Default 0.9.
    pub finish_share: Real,
    /// See `finish_share` (in seconds). Default 15.
    pub retry_time: Real,
    /// Walking short of `finish_share`, the strategy says it is finished once its
    /// plans of the gaps have raised the swept share by less than one percentage point
    /// over this long (in seconds): what its map still counts as reachable is then most
    /// likely not (the inside or the back of furniture it never saw the sides of).
    /// Default 120.
    pub stale_walk_time: Real,
    /// A robot that stays this long within one body radius of a point while it plans
    /// (in seconds) gives up every target within two radii of it and of the target it
    /// was heading for: a way it cannot find (a gap narrower than the body, the inside
    /// of furniture the sensors saw only the front of) costs this long, not four tries
    /// of every target behind it. Default 12.
    pub struggle_time: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
    /// A robot that plans [`THRASH_PLANS`] times or more over this long (in seconds)
    /// while its footprint sweeps less new floor than half its own area gives up every
    /// target within two radii of it and of the target it was heading for: it is
    /// feeling its way round furniture whose inside the map still counts as floor (a
    /// printer's back, a table's far side), each new mark closing the way the last
    /// plan took. Default 8 (a lane sweeps that much floor in under a second).
    #[serde(default = "default_thrash_time")]
    pub thrash_time: Real,
    /// When the lanes and the gaps have run out with less than `revisit_below` of what
    /// the footprint can reach swept (the share `finish_share` counts), the targets
    /// given up so far (tried four times, or near where the robot struggled or
    /// thrashed) are planned again from where the robot now is, at most this many
    /// times a region; the squeezes closed stay closed. A target given up from one side
    /// of a piece of furniture is often reached from the other. Default 1: on the ten
    /// furnished maps, seeds 1–5, 49 of 50 runs leave every reachable room ≥ 90 %
    /// against 39 with 0 (`docs/maps.md`, twelfth session); 0 gives up for good.
    #[serde(default = "default_revisit_rounds")]
    pub revisit_rounds: u32,
    /// See `revisit_rounds` (fraction). Default 0.95.
    #[serde(default = "default_revisit_below")]
    pub revisit_below: Real,
}

/// How many plans, with less new floor swept than half the footprint's area, make a
/// robot that is thrashing (see [`LanesParams::thrash_time`]).
pub const THRASH_PLANS: u32 = 4;

/// [`LanesParams::thrash_time`]'s default, for parameters written before it existed.
fn default_thrash_time() -> Real {
    LanesParams::default().thrash_time
}

/// [`LanesParams::revisit_rounds`]'s default, for parameters written before it existed.
fn default_revisit_rounds() -> u32 {
    LanesParams::default().revisit_rounds
}

/// [`LanesParams::revisit_below`]'s default, for parameters written before it existed.
fn default_revisit_below() -> Real {
    LanesParams::default().revisit_below
}

impl Default for LanesParams {
    fn default() -> Self {
        Self {
            speed: 0.25,
            overlap: 0.1,
            cell_radii: 0.25,
            clearance_radii: 0.1,
            obstacle_level: 250,
            obstacle_range_radii: 0.1,
            heading_gain: 5.0,
            turn_rate: 2.0,
            turn_in_place: 0.6,
            stall_time: 4.0,
            back_off_time: 0.4,
            finish_share: 0.9,
            retry_time: 15.0,
            stale_walk_time: 120.0,
            struggle_time: 12.0,
            ambient_cap: 160,
            thrash_time: 8.0,
            revisit_rounds: 1,
            revisit_below: 0.95,
        }
    }
}

impl LanesParams {
    /// The defaults at `speed` m/s.
    #[must_use]
    pub fn at_speed(speed: Real) -> Self {
        Self {
            speed,
            ..Self::default()
        }
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        positive("speed", self.speed)?;
        fraction("overlap", self.overlap)?;
        check("overlap", self.overlap, self.overlap <= 0.9, "at most 0.9")?;
        positive("cell_radii", self.cell_radii)?;
        check(
            "cell_radii",
            self.cell_radii,
            self.cell_radii <= 1.0,
            "at most 1: cells larger than the body miss obstacles",
        )?;
        check(
            "clearance_radii",
            self.clearance_radii,
            self.clearance_radii.is_finite() && (0.0..=2.0).contains(&self.clearance_radii),
            "in [0, 2]",
        )?;
        check(
            "obstacle_range_radii",
            self.obstacle_range_radii,
            self.obstacle_range_radii.is_finite()
                && (0.0..=2.0).contains(&self.obstacle_range_radii),
            "in [0, 2]",
        )?;
        sweep_core::check_fields!(self;
            positive: heading_gain, turn_rate, turn_in_place, stall_time, back_off_time;
            fraction: finish_share, revisit_below;
            positive: retry_time, stale_walk_time, struggle_time, thrash_time;
        );
        Ok(())
    }
}

/// What the strategy is heading for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// The lanes, nearest first.
    Lanes,
    /// The gaps the lanes left (around obstacles, in corners).
    Gaps,
    /// Nothing reachable is left.
    Done,
}

/// Systematic coverage of a known region: the region's cells
/// ([`CoverageStrategy::begin`]) are laid with boustrophedon lanes along its longer
/// side, at most one body diameter apart less [`LanesParams::overlap`] and as few as
/// that allows; the robot drives the nearest lane still to do (by a shortest path
/// through the cells it knows are free) to its end, then the next, on the pose
/// estimate it is given. The proximity sensors and the bumps mark obstacles the map
/// does not have (furniture): a lane ends before them and the paths go around. When
/// no lane is left it visits the gaps the footprint left, then says it is
/// [finished](CoverageStrategy::finished) — once it has
/// swept [`LanesParams::finish_share`] of what it can reach; short of that it walks as
/// the paper's random walk does and plans again now and then. Without a region (no
/// `begin`) it stands still.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::{CoveragePercept, CoverageRegion, CoverageStrategy, Point2, Pose, Rect};
/// use sweep_coverage::Lanes;
///
/// // A 2 x 1.5 m room, a 0.17 m robot on perfect odometry, nothing in the way.
/// let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.5)).unwrap();
/// let mut lanes = Lanes::default();
/// lanes.begin(&CoverageRegion::new(room, None, 0.17, 0.3));
/// let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let (mut pose, dt) = (Pose::new(0.3, 0.3, 0.0), 0.02);
/// let mut steps = 0;
/// while !lanes.finished() && steps < 20_000 {
///     let p = CoveragePercept { proximity: &[0; 8], layout: &layout, odometry: pose, bumped: false, time: f64::from(steps) * dt, dt };
///     let v = lanes.command(&p, &mut rng);
///     pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * dt).advanced(v.linear * dt, 0.0);
///     steps += 1;
/// }
/// assert!(lanes.finished());
/// assert!(lanes.swept_share() > 0.9, "{}", lanes.swept_share());
/// ```
#[derive(Debug, Clone)]
pub struct Lanes {
    params: LanesParams,
    map: Option<RegionMap>,
    radius: Real,
    phase: Phase,
    /// Waypoints to the target, then along its lane.
    plan: VecDeque<Point2>,
    /// Where the leg to the next waypoint began.
    leg_start: Point2,
    target: Option<Cell>,
    /// The closest the robot came to the waypoint, and when.
    best: (Real, Real),
    /// When the plan is given up for now (its target costs a try): the robot pushed
    /// against something it cannot mark (wedged by a corner), wobbling closer and back.
    deadline: Real,
    /// Back off until this time (after a bump).
    back_off_until: Real,
    last_visit: Option<Point2>,
    ambient: Ambient,
    runs: u64,
    /// The walk when the plans found no way to what is left.
    walk: RandomWalk,
    /// When the walk began (it plans again `retry_time` after).
    walking_since: Option<Real>,
    /// The share of what the footprint can reach that it swept, when the plans ran
    /// out.
    done_share: Real,
    /// Since when (and from what `done_share`) the walks and gap plans have not raised
    /// the swept share by a percentage point; `Some(_)` only while short of
    /// `finish_share`.
    stale_since: Option<(Real, Real)>,
    /// The walks found nothing new for `stale_walk_time`.
    stale: bool,
    /// How often the targets given up were planned again (`revisit_rounds`).
    revisits: u32,
    /// Where the robot was when it last moved a body radius away from the point
    /// before, and when.
    anchor: Option<(Point2, Real)>,
    /// Where and when the last bump the wall explained began.
    wall_bump: Option<(Point2, Real)>,
    /// Since when, from how many swept cells and with how many plans since, the
    /// footprint has swept less than half its area of new floor.
    progress: Option<(Real, usize, u32)>,
}

sweep_core::validated_constructors!(Lanes, LanesParams, Error);

impl Lanes {
    fn with(params: LanesParams) -> Self {
        Self {
            params,
            map: None,
            radius: 0.0,
            phase: Phase::Lanes,
            plan: VecDeque::new(),
            leg_start: Point2::origin(),
            target: None,
            best: (Real::INFINITY, 0.0),
            deadline: Real::INFINITY,
            back_off_until: Real::NEG_INFINITY,
            last_visit: None,
            ambient: Ambient::new(params.ambient_cap),
            runs: 0,
            walk: RandomWalk::new(RandomWalkParams {
                speed: params.speed,
                ..RandomWalkParams::default()
            })
            .unwrap_or_default(),
            walking_since: None,
            done_share: 0.0,
            stale_since: None,
            stale: false,
            revisits: 0,
            anchor: None,
            wall_bump: None,
            progress: None,
        }
    }

    /// How many lane runs and gap visits the robot has planned since `begin`.
    #[must_use]
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// The share of the region's free cells its footprint swept, as it knows it (1
    /// without a region).
    #[must_use]
    pub fn swept_share(&self) -> Real {
        self.map.as_ref().map_or(1.0, RegionMap::swept_share)
    }

    /// Marks what the sensors and a bump found. Returns whether an obstacle is new.
    fn sense(&mut self, percept: &CoveragePercept<'_>) -> bool {
        let Some(map) = self.map.as_mut() else {
            return false;
        };
        let p = &self.params;
        let pose = percept.odometry;
        let mut new = false;
        let reach = self.radius * (1.0 + p.obstacle_range_radii);
        for (i, sensor) in percept.layout.sensors().iter().enumerate() {
            // a sensor not pointing ahead marks only when it sees no farther than the
            // body's radius: a reading from one that sees farther says too little of
            // where its obstacle is for a mark (the side ones would seal off floor)
            if sensor.range > self.radius && !percept.layout.ahead().any(|j| j == i) {
                continue;
            }
            if self.ambient.level(percept.proximity, i) < p.obstacle_level {
                continue;
            }
            let bearing = sensor.bearing;
            let at =
                pose.transform_point(&Point2::new(reach * bearing.cos(), reach * bearing.sin()));
            // the surface runs across the sensor's axis: a cell to either side closes
            // the holes between the marks of neighbouring readings
            let across =
                pose.transform_vector(&Vector2::new(-bearing.sin(), bearing.cos())) * map.cell();
            for q in [at, at + across, at - across] {
                if !map.near_boundary(q) {
                    new |= map.mark_obstacle(q);
                }
            }
        }
        if percept.bumped {
            let at = pose.transform_point(&Point2::new(reach, 0.0));
            // With its rim within two cells of a known wall, the wall explains the bump
            // (the estimate is a few centimetres off on a lane along the wall; marking
            // the point ahead would cut the lane in two, clearing the plan would send
            // the robot round the mark) — once, and briefly: a second bump within a
            // radius of the first, or a contact that outlasts two back-offs, is
            // something there. A bump lasts while the robot backs off: one bump, one
            // decision.
            let here = pose.position();
            let by_wall = match self.wall_bump {
                Some((_, since)) if percept.time < self.back_off_until => {
                    percept.time - since <= 2.0 * p.back_off_time
                }
                last => {
                    let again = last.is_some_and(|(b, _)| (b - here).norm() < self.radius);
                    !again && map.wall_distance(here) < self.radius + 2.0 * map.cell()
                }
            };
            if !by_wall {
                self.wall_bump = None;
            } else if self.wall_bump.is_none() || percept.time >= self.back_off_until {
                self.wall_bump = Some((here, percept.time));
            }
            if !by_wall && !map.near_boundary(at) {
                new |= map.mark_obstacle(at);
            }
            self.back_off_until = percept.time + p.back_off_time;
            // a bump at the waypoint (a lane's end against the wall) reaches it; one on
            // the way replans around what was found, unless the wall explains it
            let cell = map.cell();
            match self.plan.front() {
                Some(&next) if (next - here).norm() <= 3.0 * cell => {
                    self.plan.pop_front();
                    self.leg_start = next;
                    if self.plan.is_empty() {
                        self.target_reached();
                    }
                }
                _ if by_wall => {}
                _ => self.plan.clear(),
            }
        }
        new
    }

    /// Counts a plan toward thrashing: gives up the targets within two radii of `here`
    /// and of the last target once [`THRASH_PLANS`] plans over `thrash_time` swept
    /// less than half the footprint's area of new floor.
    fn check_thrash(&mut self, here: Point2, time: Real) {
        let Some(map) = self.map.as_mut() else {
            return;
        };
        let swept = map.swept_cells();
        let cell = map.cell();
        // a gap's visit sweeps a sliver: any new floor is progress there
        let progress = if self.phase == Phase::Lanes {
            (0.5 * std::f64::consts::PI * self.radius * self.radius / (cell * cell)).max(1.0)
                as usize
        } else {
            1
        };
        match &mut self.progress {
            Some((since, from, plans)) if swept < *from + progress => {
                *plans += 1;
                if *plans >= THRASH_PLANS && time - *since >= self.params.thrash_time {
                    let r = 2.0 * self.radius;
                    map.abandon_near(here, r);
                    map.close_squeeze();
                    if let Some(t) = self.target {
                        let at = map.centre(t);
                        map.abandon_near(at, r);
                    }
                    self.progress = Some((time, swept, 0));
                }
            }
            // new floor: this plan starts the count afresh
            Some(_) => self.progress = Some((time, swept, 0)),
            None => self.progress = Some((time, swept, 1)),
        }
    }

    /// Plans the way to the nearest target; moves to the next phase when there is none.
    fn replan(&mut self, here: Point2, time: Real) {
        // with nothing left to plan (walking on) a call is a tick, not a plan
        if self.phase != Phase::Done {
            self.check_thrash(here, time);
        }
        let Some(map) = self.map.as_mut() else {
            return;
        };
        self.plan.clear();
        self.target = None;
        self.leg_start = here;
        while self.phase != Phase::Done {
            let from = map.cell_at(here);
            let gaps = self.phase == Phase::Gaps;
            let Some((target, path)) = map.nearest_target(from, gaps) else {
                if !gaps {
                    self.phase = Phase::Gaps;
                    continue;
                }
                let share = map.reachable_swept_share();
                // lanes and gaps ran out short: what was given up is tried once more
                if self.revisits < self.params.revisit_rounds
                    && share < self.params.revisit_below
                    && map.try_given_up_again()
                {
                    self.revisits += 1;
                    self.phase = Phase::Lanes;
                    continue;
                }
                self.phase = Phase::Done;
                self.done_share = share;
                continue;
            };
            // the path's corners: where its direction changes, dropping a corner when the
            // straight line past it stays in passable cells
            let mut corners: Vec<Point2> = Vec::new();
            for w in path.windows(3) {
                let (a, b, c) = (map.centre(w[0]), map.centre(w[1]), map.centre(w[2]));
                let turn = (b - a).perp(&(c - b)).abs() > 1e-9 || (b - a).dot(&(c - b)) < 0.0;
                if turn {
                    corners.push(b);
                }
            }
            let mut anchor = here;
            for (idx, &corner) in corners.iter().enumerate() {
                let after = corners.get(idx + 1).copied().unwrap_or(map.centre(target));
                if !map.line_passable(anchor, after) {
                    self.plan.push_back(corner);
                    anchor = corner;
                }
            }
            self.plan.push_back(if gaps {
                map.centre(target)
            } else {
                map.goal_point(target)
            });
            if !gaps && map.is_lane(target) {
                let end = map.run_end(target);
                if end != target {
                    self.plan.push_back(map.run_end_point(target, end));
                }
            }
            // every plan to a target is one of its tries: the plans are finite
            map.failed(target);
            self.target = Some(target);
            self.runs += 1;
            break;
        }
        self.best = (Real::INFINITY, time);
        // the whole plan has twice its driving time and a few seconds for its turns
        let mut length = 0.0;
        let mut at = here;
        for &p in &self.plan {
            length += (p - at).norm();
            at = p;
        }
        self.deadline = time + 2.0 * length / self.params.speed + 2.0 * self.params.stall_time;
    }

    /// The plan's end is reached (or as near as the wall or a bump let it come): a
    /// gap's footprint is swept as the map says it would be from there (the robot is
    /// within a cell or two of it).
    fn target_reached(&mut self) {
        if let (Some(map), Some(t), Phase::Gaps) = (self.map.as_mut(), self.target, self.phase) {
            map.visit(map.centre(t));
        }
    }

    /// Whether the robot at `here` has reached waypoint `next` of its leg: within half
    /// a cell; or past the line through it across the leg, within three cells (the
    /// estimate jumps by centimetres at each fix: going back for them wastes seconds);
    /// or within 1.5 cells with something right ahead (`blocked`: the wall at a lane's
    /// end, which the emergency stop keeps it from).
    fn reached(&self, next: Point2, here: Point2, blocked: bool) -> bool {
        let cell = self.map.as_ref().map_or(0.0, RegionMap::cell);
        let d = (next - here).norm();
        let leg = next - self.leg_start;
        let passed = leg.norm() > 0.0 && (next - here).dot(&leg) <= 0.0;
        d <= 0.5 * cell || (passed && d <= 3.0 * cell) || (blocked && d <= 1.5 * cell)
    }

    /// Nothing planned is left: stand still when finished, else walk (the paper's random
    /// walk) and plan the gaps again every `retry_time`.
    fn walk_on(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        if self.finished() {
            return VelocitySetPoint::STOP;
        }
        let (t0, share0) = *self
            .stale_since
            .get_or_insert((percept.time, self.done_share));
        if self.done_share >= share0 + 0.01 {
            self.stale_since = Some((percept.time, self.done_share));
        } else if percept.time - t0 >= self.params.stale_walk_time {
            self.stale = true;
            return VelocitySetPoint::STOP;
        }
        let since = *self.walking_since.get_or_insert(percept.time);
        if percept.time - since >= self.params.retry_time {
            self.walking_since = None;
            self.phase = Phase::Gaps;
        }
        self.walk.command(percept, rng)
    }

    /// Gives up the targets near `here` and near the target when the robot has stayed
    /// within a body radius of one point for `struggle_time`.
    fn check_struggle(&mut self, here: Point2, time: Real) {
        match self.anchor {
            Some((at, since)) if (here - at).norm() <= self.radius => {
                if time - since >= self.params.struggle_time {
                    if let Some(map) = self.map.as_mut() {
                        map.abandon_near(here, 2.0 * self.radius);
                        map.close_squeeze();
                        if let Some(t) = self.target {
                            let at = map.centre(t);
                            map.abandon_near(at, 2.0 * self.radius);
                        }
                    }
                    self.plan.clear();
                    self.anchor = Some((here, time));
                }
            }
            _ => self.anchor = Some((here, time)),
        }
    }

    /// Steers toward `to` from the percept's pose.
    fn steer(&self, percept: &CoveragePercept<'_>, to: Point2) -> VelocitySetPoint {
        let p = &self.params;
        let pose = percept.odometry;
        let d = to - pose.position();
        let error = wrap_angle(d.y.atan2(d.x) - pose.theta);
        let angular = (p.heading_gain * error).clamp(-p.turn_rate, p.turn_rate);
        if error.abs() > p.turn_in_place {
            return VelocitySetPoint::new(0.0, angular);
        }
        // slow for the last centimetres to the plan's end (a lane's end at a wall)
        let speed = if self.plan.len() == 1 {
            p.speed
                .min(0.05 + (2.0 * APPROACH_DECELERATION * d.norm()).sqrt())
        } else {
            p.speed
        };
        VelocitySetPoint::new(speed * error.cos(), angular)
    }
}

impl CoverageStrategy for Lanes {
    fn name(&self) -> &'static str {
        "lanes"
    }

    /// Forgets the plan; what the map learnt of a region stays for a `begin` of the
    /// same region (a `Clean` tried again goes on where it was).
    fn reset(&mut self) {
        self.plan.clear();
        self.target = None;
        self.back_off_until = Real::NEG_INFINITY;
        self.last_visit = None;
        self.ambient.clear();
        self.walk.reset();
        self.walking_since = None;
        self.stale_since = None;
        self.stale = false;
        self.anchor = None;
        self.wall_bump = None;
        self.progress = None;
        if self.phase == Phase::Done {
            self.phase = Phase::Gaps;
        }
    }

    fn begin(&mut self, region: &CoverageRegion<'_>) {
        let p = self.params;
        let r = region.radius;
        if !(r.is_finite() && r > 0.0) {
            self.map = None;
            return;
        }
        self.reset();
        if self.map.as_ref().is_some_and(|m| m.is_for(region)) && self.radius == r {
            return;
        }
        self.radius = r;
        let spacing = 2.0 * r * (1.0 - p.overlap);
        let clear = r * (1.0 + p.clearance_radii);
        let pass = r * (1.0 + 0.25 * p.clearance_radii);
        self.map = Some(RegionMap::new(
            region,
            p.cell_radii * r,
            spacing,
            clear,
            pass,
        ));
        self.phase = Phase::Lanes;
        self.runs = 0;
        self.revisits = 0;
    }

    /// Lanes are left to drive (the gaps are not counted: they are the map's guesses).
    fn work_planned(&self) -> bool {
        self.map.is_some() && self.phase == Phase::Lanes
    }

    fn finished(&self) -> bool {
        self.map.is_some()
            && self.phase == Phase::Done
            && (self.done_share >= self.params.finish_share || self.stale)
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        if self.map.is_none() || !percept.odometry.is_finite() {
            return VelocitySetPoint::STOP;
        }
        let here = percept.odometry.position();
        let cell = self.map.as_ref().map_or(0.0, RegionMap::cell);
        if self
            .last_visit
            .is_none_or(|v| (v - here).norm() >= 0.5 * cell)
        {
            if let Some(map) = self.map.as_mut() {
                map.visit(here);
            }
            self.last_visit = Some(here);
        }
        let new_obstacle = self.sense(percept);
        self.ambient.update(percept.proximity);
        if percept.time < self.back_off_until {
            return VelocitySetPoint::new(-0.5 * self.params.speed, 0.0);
        }
        if new_obstacle
            && let (Some(map), Some(&next)) = (self.map.as_ref(), self.plan.front())
            && (!map.line_passable(here, next) || self.target.is_some_and(|t| !map.is_passable(t)))
        {
            self.plan.clear();
        }
        // the waypoints reached this tick
        let blocked = percept
            .layout
            .front()
            .iter()
            .any(|&i| self.ambient.level(percept.proximity, i) >= self.params.obstacle_level);
        while let Some(&next) = self.plan.front() {
            if !self.reached(next, here, blocked) {
                break;
            }
            self.plan.pop_front();
            self.leg_start = next;
            self.best = (Real::INFINITY, percept.time);
            if self.plan.is_empty() {
                self.target_reached();
            }
        }
        self.check_struggle(here, percept.time);
        if self.plan.is_empty() {
            self.replan(here, percept.time);
        }
        let Some(&next) = self.plan.front() else {
            return self.walk_on(percept, rng);
        };
        self.walking_since = None;
        let d = (next - here).norm();
        if d < self.best.0 - cell {
            self.best = (d, percept.time);
        } else if percept.time - self.best.1 > self.params.stall_time
            || percept.time > self.deadline
        {
            if let (Some(map), Some(t)) = (self.map.as_mut(), self.target) {
                map.failed(t);
                map.close_squeeze();
            }
            self.plan.clear();
            return VelocitySetPoint::STOP;
        }
        self.steer(percept, next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CoverageGrid;
    use rand::SeedableRng;
    use sweep_core::{CellMask, Pose, Rect};

    const R: Real = 0.17;
    const DT: Real = 0.02;

    /// Drives `lanes` on perfect odometry in `room` (free where `free` says) from
    /// `start` with `table` (a disc) in the way: a sensor reads 900 when the disc is
    /// within 2 cm of the rim along its axis, a bump when the body would overlap it.
    /// Returns the seconds taken and the true coverage of the free floor (5 mm cells).
    fn drive(
        lanes: &mut Lanes,
        room: Rect,
        free: impl Fn(Point2) -> bool,
        start: Pose,
        table: Option<(Point2, Real)>,
    ) -> (Real, Real) {
        let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let off_table = |p: Point2| table.is_none_or(|(c, cr)| (p - c).norm() > cr);
        let mut grid =
            CoverageGrid::new(room, 0.005, 2.0 * R, |p| free(p) && off_table(p)).unwrap();
        let mut pose = start;
        let mut steps = 0u32;
        let mut bumped = false;

        while !lanes.finished() && steps < 500_000 {
            let mut readings = [0u16; 8];
            if let Some((c, cr)) = table {
                for (i, s) in layout.sensors().iter().enumerate() {
                    let dir = pose.transform_vector(&sweep_core::Vector2::new(
                        s.bearing.cos(),
                        s.bearing.sin(),
                    ));
                    let to = c - (pose.position() + dir * R);
                    let along = to.dot(&dir);
                    if along > 0.0 && (to - dir * along).norm() < cr && along - cr < 0.02 {
                        readings[i] = 900;
                    }
                }
            }
            let p = CoveragePercept {
                proximity: &readings,
                layout: &layout,
                odometry: pose,
                bumped,
                time: f64::from(steps) * DT,
                dt: DT,
            };
            let v = lanes.command(&p, &mut rng);
            let next =
                Pose::new(pose.x, pose.y, pose.theta + v.angular * DT).advanced(v.linear * DT, 0.0);
            let hits_table = table.is_some_and(|(c, cr)| (next.position() - c).norm() < R + cr);
            let inside = room.contains(&next.position()) && free(next.position());
            bumped = hits_table || !inside;
            if !bumped {
                grid.sweep(pose.position(), next.position());
                pose = next;
            }
            steps += 1;
        }
        (f64::from(steps) * DT, grid.coverage())
    }

    #[test]
    fn targets_given_up_are_planned_again_once_when_the_rest_is_done_short() {
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
        let corner = Point2::new(2.6, 1.6);
        let run = |rounds: u32| {
            let mut lanes = Lanes::new(LanesParams {
                revisit_rounds: rounds,
                ..LanesParams::default()
            })
            .unwrap();
            lanes.begin(&CoverageRegion::new(room, None, R, 0.3));
            // as if the robot had struggled there: every target within 0.6 m given up
            lanes.map.as_mut().unwrap().abandon_near(corner, 0.6);
            let (seconds, coverage) =
                drive(&mut lanes, room, |_| true, Pose::new(0.2, 0.2, 1.0), None);
            assert!(lanes.finished(), "{rounds} rounds: {seconds} s");
            let swept = lanes.map.as_ref().unwrap().swept_at(corner);
            (coverage, swept, lanes.revisits)
        };
        let (without, swept_without, none) = run(0);
        let (with, swept_with, once) = run(1);
        assert_eq!((none, once), (0, 1));
        assert!(!swept_without && swept_with);
        assert!(without < 0.93 && with > 0.94, "{without} -> {with}");
    }

    #[test]
    fn an_empty_room_is_swept_in_lanes_and_finished() {
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
        let mut lanes = Lanes::default();
        lanes.begin(&CoverageRegion::new(room, None, R, 0.3));
        let (seconds, coverage) = drive(&mut lanes, room, |_| true, Pose::new(0.2, 0.2, 1.0), None);
        assert!(lanes.finished(), "{seconds} s");
        // 6 m² at 0.34 m × 0.25 m/s is 71 s: the bound
        assert!(coverage > 0.94, "{coverage}");
        assert!(seconds < 125.0, "{seconds} s");
        assert!(lanes.runs() >= 6, "{}", lanes.runs());
    }

    #[test]
    fn a_bump_by_a_known_wall_marks_nothing_once() {
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
        let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut lanes = Lanes::default();
        lanes.begin(&CoverageRegion::new(room, None, R, 0.3));
        let mut tick = |lanes: &mut Lanes, at: Pose, bumped: bool, time: Real| {
            let p = CoveragePercept {
                proximity: &[0; 8],
                layout: &layout,
                odometry: at,
                bumped,
                time,
                dt: DT,
            };
            lanes.command(&p, &mut rng)
        };
        let marked = |lanes: &Lanes, p: Point2| lanes.map.as_ref().unwrap().obstacle_at(p);
        // on the top lane, 19 cm from the wall the map knows, heading along it
        let by_wall = Pose::new(1.5, 1.81, 0.0);
        let ahead = Point2::new(1.5 + 1.1 * R, 1.81);
        tick(&mut lanes, by_wall, false, 0.0);
        assert!(!lanes.plan.is_empty());
        let v = tick(&mut lanes, by_wall, true, 1.0);
        assert!(v.linear < 0.0, "it backs off");
        assert!(!marked(&lanes, ahead), "the wall explains the first bump");
        assert!(!lanes.plan.is_empty(), "and the plan goes on");
        // the contact goes on while it backs off: still the wall's, for two back-offs
        tick(&mut lanes, by_wall, true, 1.2);
        assert!(!marked(&lanes, ahead));
        // a second bump there, after the back-off: something is there
        tick(&mut lanes, by_wall, false, 1.5);
        tick(&mut lanes, by_wall, true, 2.0);
        assert!(marked(&lanes, ahead), "the second bump is marked");
        // in the open a bump is marked at once
        let open = Pose::new(1.5, 1.0, 0.0);
        tick(&mut lanes, open, true, 3.0);
        assert!(marked(&lanes, Point2::new(1.5 + 1.1 * R, 1.0)));
    }

    #[test]
    fn an_empty_corridor_part_is_swept_in_under_1_6_times_its_bound() {
        // a 3.75 x 2 m part of the office's corridor from beside its first lane: 88 s
        // is the bound (area / width / speed); seven lanes of 3.4 m at 0.25 m/s are
        // 95 s, the shifts and turns between them and the gaps at the end walls the rest
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.75, 2.0)).unwrap();
        let mut lanes = Lanes::default();
        lanes.begin(&CoverageRegion::new(room, None, R, 0.3));
        let (seconds, coverage) = drive(&mut lanes, room, |_| true, Pose::new(0.3, 0.3, 0.0), None);
        assert!(lanes.finished(), "{seconds} s");
        assert!(coverage > 0.95, "{coverage}");
        assert!(seconds < 140.0, "{seconds} s");
    }

    #[test]
    fn furniture_the_map_lacks_is_found_and_gone_around() {
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
        let mut lanes = Lanes::default();
        lanes.begin(&CoverageRegion::new(room, None, R, 0.3));
        let table = (Point2::new(1.5, 1.0), 0.3);
        let (seconds, coverage) = drive(
            &mut lanes,
            room,
            |_| true,
            Pose::new(0.2, 0.2, 0.0),
            Some(table),
        );
        assert!(lanes.finished(), "{seconds} s");
        assert!(coverage > 0.9, "{coverage}");
        assert!(seconds < 250.0, "{seconds} s");
    }

    #[test]
    fn a_strip_narrower_than_the_body_costs_seconds_not_minutes() {
        // a table 0.12 m from the wall the map does not know: the lane cells in the
        // strip behind it look reachable until the robot struggles at its mouth (the
        // thrash rule off: it would give them up first)
        a_rule_shortens_the_strip(LanesParams::default().struggle_time, 1e9);
    }

    #[test]
    fn feeling_round_a_table_the_map_does_not_know_is_given_up_after_seconds() {
        // the same table: plan after plan round its back through cells the map counts
        // as floor, each closed by a new mark, sweeping nothing new (the struggle rule
        // off: it would end them too)
        a_rule_shortens_the_strip(1e9, LanesParams::default().thrash_time);
    }

    /// Sweeps a 3 x 2 m room with a round table 0.12 m from a wall the map does not
    /// know, with the struggle and thrash rules at these times, and asserts it
    /// finishes above 90 % sooner than with both rules off.
    fn a_rule_shortens_the_strip(struggle_time: Real, thrash_time: Real) {
        let run = |struggle_time, thrash_time| {
            let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
            let table = (Point2::new(1.5, 0.42), 0.3);
            let mut lanes = Lanes::new(LanesParams {
                struggle_time,
                thrash_time,
                ..LanesParams::default()
            })
            .unwrap();
            lanes.begin(&CoverageRegion::new(room, None, R, 0.3));
            let start = Pose::new(0.2, 1.8, 0.0);
            let out = drive(&mut lanes, room, |_| true, start, Some(table));
            (lanes.finished(), out)
        };
        let (finished, (seconds, coverage)) = run(struggle_time, thrash_time);
        let (_, (without, _)) = run(1e9, 1e9);
        eprintln!("{seconds} s at {coverage}; without the rules {without} s");
        assert!(finished, "{seconds} s");
        assert!(coverage > 0.9, "{coverage}");
        assert!(
            seconds < without,
            "{seconds} s, without the rules {without} s"
        );
    }

    #[test]
    fn an_l_shaped_room_of_cells_is_swept_inside_its_cells() {
        let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        let cells = CellMask::new(
            Point2::new(0.0, 0.0),
            1.0,
            2,
            2,
            vec![true, true, true, false],
        )
        .unwrap();
        let mut lanes = Lanes::default();
        lanes.begin(&CoverageRegion::new(bounds, Some(&cells), R, 0.3));
        let (seconds, coverage) = drive(
            &mut lanes,
            bounds,
            |p| cells.contains(p),
            Pose::new(0.3, 0.3, 0.0),
            None,
        );
        assert!(lanes.finished(), "{seconds} s");
        assert!(coverage > 0.93, "{coverage}");
        assert!(seconds < 100.0, "{seconds} s");
    }

    /// Two 1 m rooms joined by a 10 cm slot (the robot, 0.34 m, never gets through),
    /// 600 s of `Lanes` with `params` from the left one: whether it ended finished, when
    /// it first said so, and how many of the last 10,000 steps it moved.
    fn beyond_a_slot(params: LanesParams) -> (bool, Option<Real>, u32) {
        let (lanes, finished_at, moving) = lanes_beyond_a_slot(params);
        (lanes.finished(), finished_at, moving)
    }

    /// [`beyond_a_slot`]'s run, returning the strategy itself.
    fn lanes_beyond_a_slot(params: LanesParams) -> (Lanes, Option<Real>, u32) {
        let (cols, rows) = (21usize, 10usize);
        let inside: Vec<bool> = (0..rows)
            .flat_map(|j| (0..cols).map(move |i| i != 10 || j == 5))
            .collect();
        let cells = CellMask::new(Point2::new(0.0, 0.0), 0.1, cols, rows, inside).unwrap();
        let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.1, 1.0)).unwrap();
        let mut lanes = Lanes::new(params).unwrap();
        lanes.begin(&CoverageRegion::new(bounds, Some(&cells), R, 0.3));
        let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut pose = Pose::new(0.3, 0.3, 0.0);
        let (mut moving, mut finished_at) = (0, None);
        for step in 0..30_000u32 {
            let time = f64::from(step) * DT;
            let p = CoveragePercept {
                proximity: &[0; 8],
                layout: &layout,
                odometry: pose,
                bumped: false,
                time,
                dt: DT,
            };
            let v = lanes.command(&p, &mut rng);
            let next =
                Pose::new(pose.x, pose.y, pose.theta + v.angular * DT).advanced(v.linear * DT, 0.0);
            if cells.contains(next.position()) && next.x < 0.95 {
                pose = next;
            }
            if step > 20_000 && v != VelocitySetPoint::STOP {
                moving += 1;
            }
            if lanes.finished() && finished_at.is_none() {
                finished_at = Some(time);
            }
        }
        (lanes, finished_at, moving)
    }

    #[test]
    fn a_part_it_cannot_reach_keeps_it_walking_until_its_walks_go_stale() {
        // Half the room is left: it walks and plans the gaps again for
        // `stale_walk_time`, then says it is finished (and stands still).
        let (finished, at, moving) = beyond_a_slot(LanesParams::default());
        assert!(finished, "the walks found nothing new");
        let at = at.unwrap();
        let stale = LanesParams::default().stale_walk_time;
        assert!((stale..stale + 100.0).contains(&at), "finished at {at} s");
        assert_eq!(moving, 0, "standing still once finished");
        // Never stale: it keeps walking, and the executor's estimate or budget decides.
        let never = LanesParams {
            stale_walk_time: 1e9,
            ..LanesParams::default()
        };
        let (finished, _, moving) = beyond_a_slot(never);
        assert!(!finished, "half the room is left");
        assert!(moving > 5_000, "it keeps walking: {moving} steps of 10,000");
    }

    #[test]
    fn walking_on_counts_its_retries_as_plans_not_its_ticks() {
        // 600 s beyond a slot, never stale: after the lanes it walks, planning the
        // gaps again every `retry_time`. The thrash rule counts those plans; counting
        // the walk's ticks (each calls for a plan and finds nothing to plan) gave up
        // the targets round the robot every few seconds of walking.
        let never = LanesParams {
            stale_walk_time: 1e9,
            ..LanesParams::default()
        };
        let (lanes, _, _) = lanes_beyond_a_slot(never);
        assert_eq!(lanes.phase, Phase::Done);
        let (_, _, plans) = lanes.progress.expect("it planned");
        assert!(
            plans < THRASH_PLANS,
            "{plans} plans since the last new floor"
        );
    }

    #[test]
    fn without_a_region_it_stands_still_and_is_not_finished() {
        let mut lanes = Lanes::default();
        let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let p = CoveragePercept {
            proximity: &[0; 8],
            layout: &layout,
            odometry: Pose::default(),
            bumped: false,
            time: 0.0,
            dt: DT,
        };
        assert_eq!(lanes.command(&p, &mut rng), VelocitySetPoint::STOP);
        assert!(!lanes.finished());
    }

    #[test]
    fn bad_parameters_are_refused() {
        let bad = LanesParams {
            overlap: 0.95,
            ..LanesParams::default()
        };
        assert!(Lanes::new(bad).is_err());
        assert!(Lanes::new(LanesParams::at_speed(-1.0)).is_err());
        assert!(Lanes::new(LanesParams::default()).is_ok());
    }
}
