//! The tick of a running operator and the watch on its progress: coverage, the way
//! left, a door held.

use super::{Executor, ExecutorParams, Failure, Observation, Status, Step};
use rand_core::RngCore;
use sweep_core::sensor::SensorLayout;
use sweep_core::{
    Arbiter, Behaviour, BehaviourPercept, Goal, Operator, Point2, Real, Vector2, VelocitySetPoint,
};

impl Executor {
    /// The tick of a running operator, with the sensors read through `layout`.
    pub(super) fn decide(
        &mut self,
        operator: Operator,
        obs: &Observation<'_>,
        layout: &SensorLayout,
        rng: &mut dyn RngCore,
    ) -> Step {
        let stop = |status| Step {
            set_point: VelocitySetPoint::STOP,
            status,
            winner: None,
        };
        self.ambient.update(obs.proximity);
        self.watch_coverage(obs, layout);
        if let Some(status) = self.judge(obs, layout) {
            self.status = status;
            self.last_command = VelocitySetPoint::STOP;
            return stop(status);
        }
        let kind = operator.kind();
        let percept = BehaviourPercept {
            proximity: obs.proximity,
            layout,
            pose: obs.pose,
            bumped: obs.bumped,
            bump_bearing: obs.bump_bearing.filter(|b| b.is_finite()),
            time: obs.time,
            dt: obs.dt,
            goal: &self.goal,
            radius: self.params.radius,
            max_speed: self.params.max_speed,
            last_command: self.last_command,
        };
        for (slot, opinion) in self.slots.iter_mut().zip(self.opinions.iter_mut()) {
            *opinion = if slot.role.is_active_for(kind) {
                slot.behaviour.opinion(&percept, rng)
            } else {
                None
            };
        }
        let decision = self.arbiter.arbitrate(&self.opinions);
        let v = decision.set_point;
        let set_point = if v.linear.is_finite() && v.angular.is_finite() {
            let (m, w) = (self.params.max_speed, self.params.max_turn_rate);
            VelocitySetPoint::new(v.linear.clamp(-m, m), v.angular.clamp(-w, w))
        } else {
            VelocitySetPoint::STOP
        };
        self.last_command = set_point;
        Step {
            set_point,
            status: self.status,
            winner: decision
                .winner
                .and_then(|i| self.slots.get(i))
                .map(|s| s.role),
        }
    }

    /// Updates the coverage grid of a Clean.
    fn watch_coverage(&mut self, obs: &Observation<'_>, layout: &SensorLayout) {
        let Some(estimate) = &mut self.estimate else {
            return;
        };
        let p = &self.params;
        let here = obs.pose.position();
        estimate.sweep(self.last_pose.unwrap_or(here), here);
        self.last_pose = Some(here);
        let r = p.radius;
        for (i, sensor) in layout.sensors().iter().enumerate() {
            let bearing = sensor.bearing;
            if self.ambient.level(obs.proximity, i) >= p.occupied_level {
                let local = Point2::new(
                    (r + p.occupied_range) * bearing.cos(),
                    (r + p.occupied_range) * bearing.sin(),
                );
                estimate.mark_occupied(obs.pose.transform_point(&local));
            }
        }
        if obs.bumped {
            let b = obs.bump_bearing.filter(|b| b.is_finite()).unwrap_or(0.0);
            let d = r + 0.5 * p.coverage_cell_radii * r;
            estimate.mark_occupied(
                obs.pose
                    .transform_point(&Point2::new(d * b.cos(), d * b.sin())),
            );
        }
        if obs.time - self.last_check >= p.coverage_period {
            self.last_check = obs.time;
            self.coverage = estimate.coverage(here);
        }
    }

    /// Success, failure, or `None` to go on.
    fn judge(&mut self, obs: &Observation<'_>, layout: &SensorLayout) -> Option<Status> {
        let p = &self.params;
        let here = obs.pose.position();
        let elapsed = obs.time - self.started;
        if matches!(self.goal, Goal::Stop) {
            return (elapsed >= self.budget).then_some(Status::Succeeded);
        }
        let way_step = p.progress_radii * p.radius;
        let wp_tol = p.waypoint_radii * p.radius;
        let (done, remaining, step) = match &self.goal {
            Goal::Stop => unreachable!("handled above"),
            Goal::Reach {
                waypoints,
                tolerance,
            } => {
                let last = waypoints.len() - 1;
                let done = (waypoints[last] - here).norm() <= *tolerance;
                (
                    done,
                    remaining_way(&mut self.next_waypoint, wp_tol, waypoints, here),
                    way_step,
                )
            }
            Goal::ReachRegion { region, waypoints } => (
                region.contains(&here),
                remaining_way(&mut self.next_waypoint, wp_tol, waypoints, here),
                way_step,
            ),
            Goal::PassDoor { to, tolerance, .. } => {
                let d = (to - here).norm();
                (d <= *tolerance, d, way_step)
            }
            Goal::Cover { .. } => {
                // Progress on a Clean is moving: the strategy decides where.
                let anchor = *self.anchor.get_or_insert(here);
                let moved = (here - anchor).norm();
                if moved >= way_step {
                    self.anchor = Some(here);
                }
                // Done at the coverage target (unless told to wait for the work the
                // covering strategy still has planned), or when the covering strategy
                // has covered all it can reach (a systematic one knows; a reactive one
                // never says so).
                let finished = self.slots.iter().any(|s| s.behaviour.finished());
                let waits = p.wait_for_planned_work
                    && self.slots.iter().any(|s| s.behaviour.work_planned());
                (
                    (self.coverage >= p.coverage_target && !waits) || finished,
                    -moved,
                    way_step,
                )
            }
        };
        if done {
            return Some(Status::Succeeded);
        }
        if elapsed >= self.budget {
            return Some(Status::Failed(Failure::Timeout));
        }
        let front = self.ambient.max_level(obs.proximity, layout.front());
        if door_held(&mut self.door_held_since, p, front, &self.goal, obs) {
            return Some(Status::Failed(Failure::DoorClosed));
        }
        if matches!(self.goal, Goal::Cover { .. }) {
            if remaining <= -step {
                self.last_progress = obs.time;
            }
        } else if remaining <= self.best - step || !self.best.is_finite() {
            self.best = remaining;
            self.last_progress = obs.time;
        }
        if obs.time - self.last_progress > p.stuck_time {
            return Some(Status::Failed(Failure::Stuck));
        }
        None
    }
}

/// The length of the way left along `waypoints` from `here`, passing the waypoints
/// within `tolerance` (`next` is the one being headed for).
fn remaining_way(next: &mut usize, tolerance: Real, waypoints: &[Point2], here: Point2) -> Real {
    let last = waypoints.len() - 1;
    while *next < last && (waypoints[*next] - here).norm() <= tolerance {
        *next += 1;
    }
    let k = (*next).min(last);
    let rest: Real = waypoints[k..]
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .sum();
    (waypoints[k] - here).norm() + rest
}

/// Whether the robot has been held at the door of a pass-door goal for long enough.
fn door_held(
    held_since: &mut Option<Real>,
    p: &ExecutorParams,
    front: u16,
    goal: &Goal,
    obs: &Observation<'_>,
) -> bool {
    let Goal::PassDoor { door, from, to, .. } = goal else {
        return false;
    };
    let axis = to - from;
    let n = axis / axis.norm();
    let rel = obs.pose.position() - door.centre;
    let s = rel.dot(&n);
    let lateral = rel.dot(&Vector2::new(-n.y, n.x));
    let facing = obs.pose.heading().dot(&n) >= std::f64::consts::FRAC_1_SQRT_2;
    let at_door = s < 0.0 && s > -(p.radius + p.door_probe) && lateral.abs() < door.radius;
    let bumped_ahead = obs.bumped
        && obs
            .bump_bearing
            .is_none_or(|b| b.abs() < std::f64::consts::FRAC_PI_3);
    if at_door && facing && (front >= p.door_blocked_level || bumped_ahead) {
        let since = *held_since.get_or_insert(obs.time);
        obs.time - since >= p.door_closed_time
    } else {
        *held_since = None;
        false
    }
}
