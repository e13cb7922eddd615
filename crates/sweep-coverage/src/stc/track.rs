//! Running [`SpiralStc`]'s plan: the state of a run, pure pursuit along the route on the
//! localiser's estimate, marking sub-cells covered or blocked, replanning around
//! obstacles the map does not hold, and the hand-over when nothing reachable is left.

use super::plan::bfs;
use super::{AfterCoverage, SpiralStc};
use crate::random_walk::{RandomWalk, RandomWalkParams};
use rand::RngCore;
use std::collections::VecDeque;
use sweep_core::math::wrap_angle;
use sweep_core::{
    Ambient, CoveragePercept, CoverageStrategy, Point2, Pose, Real, SensorLayout, Vector2,
    VelocitySetPoint,
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Mode {
    Track,
    BackOff { from: Point2, until: Real },
}

/// The state of one run.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Run {
    pub(super) started: bool,
    pub(super) covered: Vec<bool>,
    pub(super) blocked: Vec<bool>,
    pub(super) unreachable: Vec<bool>,
    pub(super) queued: Vec<bool>,
    pub(super) covered_count: usize,
    pub(super) blocked_count: usize,
    pub(super) unreachable_count: usize,
    pub(super) route: VecDeque<usize>,
    pub(super) prev: Point2,
    pub(super) at: Option<usize>,
    pub(super) cursor: usize,
    pub(super) mode: Mode,
    pub(super) turning: bool,
    pub(super) since: Real,
    pub(super) done: bool,
    pub(super) ambient: Ambient,
    pub(super) fallback: Option<RandomWalk>,
}

impl Run {
    pub(super) fn new(cells: usize, max_ambient: u16) -> Self {
        Self {
            started: false,
            covered: vec![false; cells],
            blocked: vec![false; cells],
            unreachable: vec![false; cells],
            queued: vec![false; cells],
            covered_count: 0,
            blocked_count: 0,
            unreachable_count: 0,
            route: VecDeque::new(),
            prev: Point2::origin(),
            at: None,
            cursor: 0,
            mode: Mode::Track,
            turning: false,
            since: 0.0,
            done: false,
            ambient: Ambient::new(max_ambient),
            fallback: None,
        }
    }
}

impl SpiralStc {
    pub(super) fn centre(&self, k: usize) -> Point2 {
        self.plan.lattice.centre(k)
    }

    pub(super) fn mark_covered(&mut self, k: usize) {
        if !self.run.covered[k] {
            self.run.covered[k] = true;
            if self.plan.planned[k] {
                self.run.covered_count += 1;
            }
        }
    }

    /// Counts `k`, the route's front, as reached at `at` at `time`: off the route, covered,
    /// the cell the robot is at and the point the next leg starts from.
    fn reach_front(&mut self, k: usize, at: Point2, time: Real) {
        self.run.route.pop_front();
        self.run.queued[k] = false;
        self.mark_covered(k);
        self.run.at = Some(k);
        self.run.prev = at;
        self.run.since = time;
    }

    /// Blocks `k`; returns whether it was new.
    pub(super) fn block(&mut self, k: usize) -> bool {
        if self.run.blocked[k] {
            return false;
        }
        self.run.blocked[k] = true;
        self.run.blocked_count += 1;
        true
    }

    /// Blocks every sub-cell whose grown body would hold `p`; returns how many were new.
    pub(super) fn block_around(&mut self, p: Point2) -> usize {
        let reach = self.plan.radius + self.params.clearance + self.params.block_margin;
        let l = self.plan.lattice;
        let span_x = (reach / l.pitch.x.max(1e-9)).ceil() as usize + 1;
        let span_y = (reach / l.pitch.y.max(1e-9)).ceil() as usize + 1;
        let (ci, cj) = l.coords(l.nearest(p));
        let mut new = 0;
        for j in cj.saturating_sub(span_y)..=(cj + span_y).min(l.ny - 1) {
            for i in ci.saturating_sub(span_x)..=(ci + span_x).min(l.nx - 1) {
                let k = l.index(i, j);
                if (l.centre(k) - p).norm() <= reach && self.block(k) {
                    new += 1;
                }
            }
        }
        new
    }

    /// Drops the route and plans afresh from where the robot is.
    pub(super) fn replan(&mut self, pos: Point2) {
        for k in self.run.route.drain(..) {
            self.run.queued[k] = false;
        }
        self.run.cursor = 0;
        let origin = if let Some(k) = self.run.at {
            k
        } else {
            // Not yet at the start sub-cell: head for the nearest unblocked one.
            let mut best: Option<(Real, usize)> = None;
            for k in 0..self.plan.free.len() {
                if self.plan.planned[k] && !self.run.blocked[k] {
                    let d = (self.centre(k) - pos).norm();
                    if best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, k));
                    }
                }
            }
            let Some((_, k)) = best else {
                self.run.done = true;
                return;
            };
            self.run.route.push_back(k);
            self.run.queued[k] = true;
            k
        };
        let parent = bfs(&self.plan, &self.run.blocked, origin, None);
        for (k, &up) in parent.iter().enumerate() {
            if self.plan.planned[k]
                && up == usize::MAX
                && !self.run.blocked[k]
                && !self.run.covered[k]
                && !self.run.unreachable[k]
            {
                self.run.unreachable[k] = true;
                self.run.unreachable_count += 1;
            }
        }
        self.run.prev = pos;
        self.run.since = f64::NAN;
        self.run.turning = false;
    }

    /// Keeps at least two waypoints queued when the plan has them.
    pub(super) fn refill(&mut self) {
        while self.run.route.len() < 2 {
            let ((Some(&from), _) | (None, Some(from))) = (self.run.route.back(), self.run.at)
            else {
                return;
            };
            let target = loop {
                let Some(&k) = self.plan.order.get(self.run.cursor) else {
                    return;
                };
                self.run.cursor += 1;
                let r = &self.run;
                if !(r.covered[k] || r.blocked[k] || r.unreachable[k] || r.queued[k]) {
                    break k;
                }
            };
            if self.plan.open(from, target) {
                self.run.route.push_back(target);
                self.run.queued[target] = true;
                continue;
            }
            let parent = bfs(&self.plan, &self.run.blocked, from, Some(target));
            if parent[target] == usize::MAX {
                self.run.unreachable[target] = true;
                self.run.unreachable_count += 1;
                continue;
            }
            let mut path = vec![target];
            let mut k = target;
            while parent[k] != k {
                k = parent[k];
                if k != from {
                    path.push(k);
                }
            }
            for &k in path.iter().rev() {
                self.run.route.push_back(k);
                self.run.queued[k] = true;
            }
        }
    }

    /// The pure-pursuit target: `look_ahead` along the route beyond the robot's
    /// projection on the current segment, and the segment parameter of that projection.
    pub(super) fn carrot(&self, pos: Point2) -> (Point2, Real) {
        let Some(&first) = self.run.route.front() else {
            return (pos, 1.0);
        };
        let (a, b) = (self.run.prev, self.centre(first));
        let ab = b - a;
        let len = ab.norm();
        let t = if len > 1e-12 {
            ((pos - a).dot(&ab) / (len * len)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let mut at = a + ab * t;
        let mut left = self.params.look_ahead;
        let mut seg_end = b;
        let mut rest = self.run.route.iter().skip(1);
        loop {
            let d = (seg_end - at).norm();
            if d >= left {
                return (at + (seg_end - at) * (left / d), t);
            }
            left -= d;
            let before = seg_end - at;
            at = seg_end;
            match rest.next() {
                // Not around a turn of more than a right angle: there the robot has to
                // stop and turn anyway, and a carrot folded back onto it has no
                // direction.
                Some(&k) if (self.centre(k) - at).dot(&before) >= -1e-12 => {
                    seg_end = self.centre(k);
                }
                _ => return (at, t),
            }
        }
    }

    /// Whether a front sensor sees something ahead the map does not explain; returns
    /// the estimated obstacle point.
    pub(super) fn unexpected_obstacle(
        &self,
        proximity: &[u16],
        layout: &SensorLayout,
        pose: &Pose,
    ) -> Option<Point2> {
        let p = &self.params;
        let r = self.plan.radius;
        let pos = pose.position();
        for s in layout.ahead() {
            if !self.run.ambient.sees(proximity, [s], p.obstacle_threshold) {
                continue;
            }
            let bearing = layout.bearing(s).unwrap_or(0.0);
            let step = 0.5 * self.plan.raster.res;
            let explained = [-0.26, 0.0, 0.26].iter().any(|da| {
                let dir = Vector2::new(
                    (pose.theta + bearing + da).cos(),
                    (pose.theta + bearing + da).sin(),
                );
                let mut d = r;
                while d <= r + p.expected_range + 1e-12 {
                    if self.plan.raster.occupied(pos + dir * d) {
                        return true;
                    }
                    d += step;
                }
                false
            });
            if explained {
                continue;
            }
            let dir = Vector2::new((pose.theta + bearing).cos(), (pose.theta + bearing).sin());
            let obstacle = pos + dir * (r + p.obstacle_distance);
            // Only what lies on the way ahead matters.
            let reach = r + p.clearance + p.block_margin;
            let mut a = pos;
            for &k in self.run.route.iter().take(2) {
                let b = self.centre(k);
                if segment_distance(obstacle, a, b) <= reach {
                    return Some(obstacle);
                }
                a = b;
            }
        }
        None
    }

    pub(super) fn finished(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        self.run.done = true;
        match self.params.after {
            AfterCoverage::Stop => VelocitySetPoint::STOP,
            AfterCoverage::RandomWalk => {
                let speed = self.params.speed;
                let walk = self.run.fallback.get_or_insert_with(|| {
                    RandomWalk::new(RandomWalkParams {
                        speed,
                        ..RandomWalkParams::default()
                    })
                    .unwrap_or_default()
                });
                walk.command(percept, rng)
            }
        }
    }
}

pub(super) fn segment_distance(p: Point2, a: Point2, b: Point2) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

impl CoverageStrategy for SpiralStc {
    fn name(&self) -> &'static str {
        "spiral-STC"
    }

    fn reset(&mut self) {
        self.run = Run::new(self.plan.free.len(), self.params.max_ambient);
        self.localiser.reset(self.start);
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let odometry = percept.odometry;
        if !odometry.is_finite() || !percept.dt.is_finite() || !percept.time.is_finite() {
            return VelocitySetPoint::STOP;
        }
        let p = self.params;
        self.run.ambient.update(percept.proximity);
        if !self.run.started {
            // The odometry frame is the map's: start the estimate at its first pose.
            self.localiser.reset(odometry);
        }
        self.localiser.update(
            odometry,
            percept.proximity,
            percept.layout,
            &self.run.ambient,
        );
        let pose = self.localiser.estimate();
        let pos = pose.position();
        if !self.run.started {
            self.run.started = true;
            self.run.prev = pos;
            let first = self.plan.order[0];
            self.run.route.push_back(first);
            self.run.queued[first] = true;
            self.run.since = percept.time;
        }
        if self.run.done {
            return self.finished(percept, rng);
        }
        if let Mode::BackOff { from, until } = self.run.mode {
            if (pos - from).norm() < p.back_off && percept.time < until {
                return VelocitySetPoint::new(-0.5 * p.speed, 0.0);
            }
            self.run.mode = Mode::Track;
            self.replan(pos);
        }
        if percept.bumped {
            let ahead = pos + pose.heading() * (self.plan.radius + 0.005);
            if self.block_around(ahead) == 0 {
                if let Some(&k) = self.run.route.front() {
                    self.block(k);
                }
            }
            self.run.mode = Mode::BackOff {
                from: pos,
                until: percept.time + 2.0 * p.back_off / p.speed + 0.5,
            };
            return VelocitySetPoint::new(-0.5 * p.speed, 0.0);
        }
        if self.run.since.is_nan() {
            self.run.since = percept.time;
        }
        // Waypoints reached.
        loop {
            self.refill();
            let Some(&k) = self.run.route.front() else {
                break;
            };
            let c = self.centre(k);
            let (_, t) = self.carrot(pos);
            let ab = c - self.run.prev;
            let lateral = if ab.norm() > 1e-12 {
                (ab.x * (pos.y - self.run.prev.y) - ab.y * (pos.x - self.run.prev.x)).abs()
                    / ab.norm()
            } else {
                (pos - c).norm()
            };
            let half = 0.5 * self.plan.lattice.pitch.x.min(self.plan.lattice.pitch.y);
            if (pos - c).norm() <= p.reach_tolerance || (t >= 1.0 && lateral <= half) {
                self.reach_front(k, c, percept.time);
            } else {
                break;
            }
        }
        let Some(&target) = self.run.route.front() else {
            return self.finished(percept, rng);
        };
        if percept.time - self.run.since > p.waypoint_timeout {
            self.block(target);
            self.replan(pos);
            return VelocitySetPoint::STOP;
        }
        let (carrot, _) = self.carrot(pos);
        let to = carrot - pos;
        let dist = to.norm();
        let alpha = if dist > 1e-9 {
            wrap_angle(to.y.atan2(to.x) - pose.theta)
        } else {
            0.0
        };
        self.run.turning = if self.run.turning {
            alpha.abs() > p.align_tolerance.max(p.turn_rate * percept.dt)
        } else {
            alpha.abs() > p.turn_in_place_angle
        };
        if self.run.turning {
            return VelocitySetPoint::new(0.0, p.turn_rate.copysign(alpha));
        }
        // About to drive: first the guard, then what the map does not explain.
        if self
            .run
            .ambient
            .sees(percept.proximity, percept.layout.front(), p.guard_threshold)
        {
            let c = self.centre(target);
            if (pos - c).norm() <= 0.5 * self.plan.lattice.pitch.x.min(self.plan.lattice.pitch.y) {
                // As close as it gets: count it as reached.
                self.reach_front(target, pos, percept.time);
            } else {
                self.block(target);
                self.replan(pos);
            }
            return VelocitySetPoint::STOP;
        }
        if let Some(obstacle) = self.unexpected_obstacle(percept.proximity, percept.layout, &pose) {
            if self.block_around(obstacle) == 0 {
                self.block(target);
            }
            self.replan(pos);
            return VelocitySetPoint::STOP;
        }
        let v = p.speed;
        let limit = 2.0 * p.turn_rate.max(v / (0.5 * self.plan.radius));
        let omega = if dist > 1e-9 {
            (2.0 * v * alpha.sin() / dist).clamp(-limit, limit)
        } else {
            0.0
        };
        VelocitySetPoint::new(v, omega)
    }
}
