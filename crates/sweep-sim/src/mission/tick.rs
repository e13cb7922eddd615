//! One step of the mission: due events → plan (when a robot finished or failed) →
//! execute (executor → arbiter → set-point) → drive (robot → sensors) → cover.

use super::{
    CLEAN_PROGRESS_SHARE, MAX_FAILURES_SINCE_SUCCESS, Member, Mission, MissionEvent, Outcome,
    StepEvent, Task,
};
use crate::animation::AnimationFrame;
use crate::error::Error;
use sweep_behaviour::{CoverageEstimate, Failure, Observation, Status, resolve_goal};
use sweep_core::{
    Commitment, DoorId, DoorObservation, DoorState, Geometry, Goal, MissionState, NodeId, Operator,
    Planner, Real, Robot, RobotNode, SectorId, Topology, VelocitySetPoint,
};

impl<W, R, P> Mission<W, R, P>
where
    W: Topology + Geometry + DoorObservation + Clone,
    R: Robot,
    P: Planner,
{
    /// Advances the mission by one step and returns what happened in it. A finished
    /// mission does nothing and returns nothing.
    ///
    /// # Errors
    ///
    /// [`Error::Planner`] when the planner fails (the error keeps the planner's own as
    /// its source); [`Error::Behaviour`] for an operator the executor cannot carry out
    /// (a goal outside the map); [`Error::Core`] from the robot; [`Error::World`] or
    /// [`Error::NoSuchTarget`] from a furniture move.
    pub fn step(&mut self) -> Result<Vec<StepEvent>, Error> {
        let mut events = Vec::new();
        if self.clock.finished {
            return Ok(events);
        }
        if self.clock.step >= self.clock.steps {
            self.finish(&mut events);
            return Ok(events);
        }
        let step = self.clock.step;
        let dt = self.config.dt;
        let time = step as Real * dt;
        self.apply_due_events(time, &mut events)?;
        let round_due = self
            .clock
            .last_round
            .is_none_or(|last| step >= last + self.clock.round_steps);
        if self.need_plan && round_due {
            self.need_plan = false;
            self.clock.last_round = Some(step);
            if self.nothing_left_to_do()
                && !self.retry_given_up_doors()
                && !self.retry_given_up_rooms()
            {
                self.clock.time = time;
                self.finish(&mut events);
                return Ok(events);
            }
            self.plan_round(time, &mut events)?;
        }
        let all_waiting = self.execute(time, &mut events)?;
        if !self.need_plan && self.yield_ended(time) {
            self.need_plan = true;
        }
        if all_waiting && !self.need_plan && step % self.clock.idle_replan_steps == 0 {
            // Everyone waits and nobody will finish anything: ask again now and then
            // (a robot broke down, a door was found closed…), and stop when nothing is
            // left to do.
            self.need_plan = true;
        }
        self.drive()?;
        if self.clock.frame_steps > 0 && step % self.clock.frame_steps == 0 {
            self.record_frame(time);
        }
        self.clock.step += 1;
        self.clock.time = time + dt;
        if self.clock.step >= self.clock.steps {
            self.finish(&mut events);
        }
        Ok(events)
    }

    fn finish(&mut self, events: &mut Vec<StepEvent>) {
        if !self.clock.finished {
            self.clock.finished = true;
            events.push(StepEvent::Finished {
                completed: self.report_completed(),
            });
        }
    }

    /// Whether the mission counts as completed now (see [`super::MissionReport`]).
    pub(super) fn report_completed(&self) -> bool {
        let working = self.members.iter().any(|m| !m.broken);
        let all_cleaned = self.state.uncleaned_goals().next().is_none();
        (working || all_cleaned) && self.nothing_left_to_do()
    }

    /// Applies the scheduled events that are due and can happen now; one that cannot
    /// (a robot in the way) waits, and later events wait behind it.
    fn apply_due_events(&mut self, time: Real, events: &mut Vec<StepEvent>) -> Result<(), Error> {
        while let Some(e) = self.pending.last() {
            if e.at() > time {
                break;
            }
            let applied = match e {
                MissionEvent::DoorCloses { door, .. } => self.close_door(*door),
                MissionEvent::FurnitureMoves { furniture, to, .. } => {
                    let bounds = to.bounding_rect();
                    let blocked = self.physics.bodies.iter().any(|b| {
                        b.centre.x + b.radius >= bounds.min.x
                            && b.centre.x - b.radius <= bounds.max.x
                            && b.centre.y + b.radius >= bounds.min.y
                            && b.centre.y - b.radius <= bounds.max.y
                    });
                    if blocked {
                        false
                    } else if let Some(mover) = self.move_furniture {
                        (mover.apply)(&mut self.floor, *furniture, to)?;
                        self.physics.forget_world();
                        true
                    } else {
                        return Err(Error::NoSuchTarget {
                            kind: "furniture mover",
                            index: furniture.index(),
                        });
                    }
                }
                MissionEvent::RobotBreaksDown { robot, .. } => {
                    let robot = *robot;
                    if self.stop_robot(robot) {
                        events.push(StepEvent::RobotFailed { robot });
                    }
                    true
                }
            };
            if !applied {
                break; // try again next step; later events wait behind it
            }
            let Some(e) = self.pending.pop() else { break };
            self.log.events.push((time, e.clone()));
            events.push(StepEvent::Applied(e));
        }
        Ok(())
    }

    /// Whether nothing is left to do: every goal a working robot can reach is cleaned and
    /// no working robot is cleaning. Robots still travelling do not hold the mission up:
    /// a trip can no longer change what is clean or what can be reached (two robots that
    /// kept each other out of a doorway with every room clean used to run to the time
    /// limit).
    fn nothing_left_to_do(&self) -> bool {
        !self.cleaning() && self.unreachable_goals().len() == self.state.uncleaned_goals().count()
    }

    /// Whether a working robot is carrying out a `Clean`.
    fn cleaning(&self) -> bool {
        self.members.iter().any(|m| {
            !m.broken
                && m.task
                    .is_some_and(|t| matches!(t.operator, Operator::Clean(_)))
        })
    }

    /// One planning round: robots that wait (or have nothing to do) get new operators;
    /// busy ones are planned as if at their operator's destination, but keep it.
    pub(super) fn plan_round(
        &mut self,
        time: Real,
        events: &mut Vec<StepEvent>,
    ) -> Result<(), Error> {
        self.log.rounds += 1;
        let round = self.log.rounds;
        let mut planning = self.state.clone();
        for m in &mut self.members {
            if m.yielding.is_some_and(|(_, until)| time >= until) {
                m.yielding = None;
            }
        }
        for (i, m) in self.members.iter().enumerate() {
            let idle = !m.broken && m.task.is_none_or(|t| matches!(t.operator, Operator::Wait));
            planning.robots[i] = if idle {
                m.node
            } else if let Some(t) = &m.task {
                if let Operator::Clean(s) = t.operator {
                    planning.cleaned[s.index()] = true;
                }
                RobotNode {
                    node: t.operator.destination(m.node.node),
                    came_from: m.node.node.sector(),
                    active: false,
                }
            } else {
                RobotNode {
                    active: false,
                    ..m.node
                }
            };
        }
        let mut commitments: Vec<Option<Commitment>> = self
            .members
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let busy = !m.broken && !planning.robots[i].active;
                m.task
                    .filter(|_| busy)
                    .map(|t| Commitment::new(t.operator, m.node.node, time - t.start))
            })
            .collect();
        let mut ops = self.plan_ops(&planning, &commitments)?;
        // A robot that keeps away from a door it turned back at waits instead of the
        // operator through it: plan the others again knowing it waits, or the door
        // goes to nobody (the plan sent the others elsewhere, often the one already at
        // the door back the way it came).
        let mut held = vec![false; self.members.len()];
        for (i, m) in self.members.iter().enumerate() {
            let op = ops.get(i).copied().unwrap_or(Operator::Wait);
            if planning.robots[i].active && yields_from(m.yielding, op) {
                held[i] = true;
                planning.robots[i].active = false;
                commitments[i] = Some(Commitment::new(Operator::Wait, m.node.node, 0.0));
            }
        }
        if held.contains(&true) {
            ops = self.plan_ops(&planning, &commitments)?;
        }
        for (i, m) in self.members.iter_mut().enumerate() {
            if !planning.robots[i].active && !held[i] {
                continue;
            }
            let op = match ops.get(i).copied() {
                Some(op) if !held[i] && !yields_from(m.yielding, op) => op,
                _ => Operator::Wait,
            };
            if let Some(old) = m.task.take() {
                // a Wait ends with the new round
                self.log
                    .record(i, old, time, Outcome::Replanned, 1.5 * self.config.dt);
                events.push(StepEvent::OperatorEnded {
                    robot: i,
                    operator: old.operator,
                    outcome: Outcome::Replanned,
                });
            }
            let estimate = m.localisation.estimate();
            let goal = resolve_goal(&self.map, op, &estimate, m.robot.radius())?;
            m.executor.start_at(op, goal, &estimate, time)?;
            m.swept_at_start = m
                .executor
                .coverage_estimate()
                .map_or(0, CoverageEstimate::covered_cells);
            m.report.operators += 1;
            m.task = Some(Task {
                operator: op,
                round,
                start: time,
            });
            events.push(StepEvent::OperatorStarted {
                robot: i,
                operator: op,
                round,
            });
        }
        Ok(())
    }

    /// Every robot decides on what it sensed at the end of the last step and is given
    /// its set-point. Returns whether every working robot waits.
    fn execute(&mut self, time: Real, events: &mut Vec<StepEvent>) -> Result<bool, Error> {
        let dt = self.config.dt;
        let mut all_waiting = true;
        for i in 0..self.members.len() {
            let m = &mut self.members[i];
            let pose = m.robot.pose();
            let estimate = m.localisation.update(dt, pose, m.robot.odometry());
            let mut v = VelocitySetPoint::default();
            if !m.broken {
                let waiting = m.task.is_none_or(|t| matches!(t.operator, Operator::Wait));
                match m.task.map(|t| t.operator) {
                    None | Some(Operator::Wait) => m.report.idle_s += dt,
                    Some(Operator::Clean(_)) => m.report.cleaning_s += dt,
                    Some(_) => m.report.travel_s += dt,
                }
                if !waiting {
                    all_waiting = false;
                }
                let contacts = m.robot.contacts();
                let observation = Observation {
                    proximity: m.robot.proximity(),
                    layout: m.robot.sensor_layout(),
                    pose: estimate,
                    bumped: !contacts.is_empty(),
                    bump_bearing: sweep_core::behaviour::bump_bearing(contacts, &estimate),
                    time,
                    dt,
                };
                let out = m.executor.step(&observation, &mut m.rng)?;
                v = out.set_point;
                match out.status {
                    Status::Running | Status::Idle => {}
                    Status::Succeeded => self.succeeded(i, time, events),
                    Status::Failed(failure) => self.failed(i, failure, time, events),
                }
            }
            self.members[i].robot.set_velocity(v)?;
        }
        Ok(all_waiting)
    }

    /// Robot `i`'s operator succeeded: the map and the mission state follow.
    pub(super) fn succeeded(&mut self, i: usize, time: Real, events: &mut Vec<StepEvent>) {
        let m = &mut self.members[i];
        let Some(task) = m.task.take() else { return };
        m.failures_in_row = 0;
        m.failures_since_success = 0;
        if let Operator::TraverseDoor(d, s) = task.operator {
            let passes_door = m.node.came_from != Some(s);
            if !passes_door {
                self.yield_if_faced(i, d, time);
            }
            if passes_door
                && self
                    .map
                    .door(d)
                    .is_some_and(|a| a.state == DoorState::Unknown)
            {
                self.map.observe_door(d, DoorState::Open);
            }
        }
        if let Operator::Clean(s) = task.operator {
            self.mark_cleaned(s, i, time, events);
        }
        let m = &mut self.members[i];
        m.node = advance_node(m.node, task.operator);
        self.end_task(i, task, time, Outcome::Succeeded, events);
        self.need_plan = true;
    }

    /// Sector `s` is done, by robot `i` at `time`: when it was not yet counted cleaned
    /// (the first time, or again after [`Mission::retry_given_up_rooms`]), the mission
    /// state counts it cleaned, the report keeps who and when, and a
    /// [`StepEvent::SectorCleaned`] goes out.
    fn mark_cleaned(&mut self, s: SectorId, i: usize, time: Real, events: &mut Vec<StepEvent>) {
        if !self.state.cleaned[s.index()] {
            self.state.cleaned[s.index()] = true;
            self.cleaned_by[s.index()] = Some((i, time));
            events.push(StepEvent::SectorCleaned {
                sector: s,
                robot: i,
            });
        }
    }

    /// Robot `i`'s operator failed. A traversal that failed with the robot already
    /// beyond the door, in the target sector (two robots holding each other off the
    /// same goal point), or a `GoTo` that failed in its target sector, has done what it
    /// was for: the robot is there. Otherwise a
    /// closed door goes on the map; after `give_up_after` failures in a row the target
    /// is given up (a door taken as closed, a sector as cleaned as far as it goes — tried
    /// again when nothing else is left, [`super::MissionConfig::room_retries`] — the
    /// edge a `GoTo` drives taken out of the map where the map keeps such observations:
    /// [`DoorObservation::observe_link`]) or, where there is nothing to plan around (a
    /// `GoTo` on a map that keeps none, the way back through the door the robot stands
    /// in), the robot is taken out of the mission — as it is after
    /// [`MAX_FAILURES_SINCE_SUCCESS`] failures with no success between, so no failure
    /// loops forever. A `Clean` that swept [`CLEAN_PROGRESS_SHARE`] of its room's floor
    /// before it failed counts toward neither: the estimate a `Clean` of the same room
    /// goes on from fills up, so such tries are finite too.
    pub(super) fn failed(
        &mut self,
        i: usize,
        failure: Failure,
        time: Real,
        events: &mut Vec<StepEvent>,
    ) {
        if self.traversed_anyway(i, failure) {
            self.succeeded(i, time, events);
            return;
        }
        let give_up_after = self.config.give_up_after;
        let m = &mut self.members[i];
        let Some(task) = m.task.take() else { return };
        m.report.failures += 1;
        if matches!(task.operator, Operator::Clean(_)) && clean_progressed(m) {
            // a try that swept a good part of the room is no failure to give it up on
            m.failures_in_row = 0;
            m.failures_since_success = 0;
        } else {
            m.failures_in_row += 1;
            m.failures_since_success += 1;
        }
        let give_up = m.failures_in_row >= give_up_after;
        let going_back = |s: SectorId| m.node.came_from == Some(s);
        let mut closed = None;
        let mut link = None;
        let mut cleaned = None;
        let mut take_out = m.failures_since_success >= MAX_FAILURES_SINCE_SUCCESS;
        match (task.operator, failure) {
            (Operator::TraverseDoor(d, s), Failure::DoorClosed) if !going_back(s) => {
                closed = Some(d);
            }
            (Operator::FindDoor(d), Failure::DoorClosed) => closed = Some(d),
            (Operator::TraverseDoor(_, s), _) if give_up && going_back(s) => take_out = true,
            (Operator::FindDoor(d) | Operator::TraverseDoor(d, _), _) if give_up => {
                // a door that cannot be passed counts as closed
                closed = Some(d);
                m.failures_in_row = 0;
            }
            (Operator::Clean(s), _) if give_up => {
                // cleaned as far as it goes
                cleaned = Some(s);
                m.failures_in_row = 0;
            }
            (Operator::GoTo(from, to), _) if give_up => link = Some((from, to)),
            (_, _) if give_up => take_out = true,
            _ => {}
        }
        if let Some(s) = cleaned {
            if !self.state.cleaned[s.index()] && !self.given_up_rooms.contains(&s) {
                self.given_up_rooms.push(s);
            }
            self.mark_cleaned(s, i, time, events);
        }
        if let Some((from, to)) = link {
            if self.map.observe_link(from, to, false) {
                // another robot may have given the same edge up while this one drove it
                if !self.given_up_links.contains(&(from, to)) {
                    self.given_up_links.push((from, to));
                }
                self.members[i].failures_in_row = 0;
                events.push(StepEvent::LinkGivenUp { robot: i, from, to });
            } else {
                take_out = true;
            }
        }
        let m = &mut self.members[i];
        if take_out {
            m.broken = true;
            m.report.broken = true;
            m.node.active = false;
            events.push(StepEvent::RobotFailed { robot: i });
        }
        if let Some(door) = closed {
            let seen_closed = failure == Failure::DoorClosed;
            let listed = self.given_up_doors.iter().position(|&d| d == door);
            match (seen_closed, listed) {
                (true, Some(k)) => {
                    self.given_up_doors.swap_remove(k);
                }
                (false, None) => self.given_up_doors.push(door),
                _ => {}
            }
            self.map.observe_door(door, DoorState::Closed);
            events.push(StepEvent::DoorFoundClosed { robot: i, door });
        }
        self.end_task(i, task, time, failure.into(), events);
        self.need_plan = true;
    }

    /// When nothing else is left to do, makes the doors given up on (taken as closed on
    /// failures, not seen closed) unknown again and puts the given-up `GoTo` edges back,
    /// if a round of retries is left and a goal behind one of them is still dirty;
    /// returns whether it did.
    pub(super) fn retry_given_up_doors(&mut self) -> bool {
        if self.door_retries_left == 0
            || (self.given_up_doors.is_empty() && self.given_up_links.is_empty())
        {
            return false;
        }
        let before = self.unreachable_goals().len();
        self.set_given_up(true);
        if self.unreachable_goals().len() >= before {
            self.set_given_up(false);
            return false;
        }
        self.door_retries_left -= 1;
        self.given_up_doors.clear();
        self.given_up_links.clear();
        for m in &mut self.members {
            m.failures_in_row = 0;
        }
        true
    }

    /// When nothing else is left to do (and no door is tried again), makes the rooms
    /// counted cleaned only because their `Clean`s kept failing dirty again, if a round
    /// of room retries is left; returns whether it did. Each robot's failures in a row
    /// start again from zero, so each room gets `give_up_after` more tries.
    pub(super) fn retry_given_up_rooms(&mut self) -> bool {
        if self.room_retries_left == 0 || self.given_up_rooms.is_empty() {
            return false;
        }
        self.room_retries_left -= 1;
        for s in std::mem::take(&mut self.given_up_rooms) {
            self.state.cleaned[s.index()] = false;
            self.cleaned_by[s.index()] = None;
        }
        for m in &mut self.members {
            m.failures_in_row = 0;
        }
        true
    }

    /// Makes the given-up doors unknown and the given-up edges drivable (`retry`), or
    /// the doors closed and the edges not drivable again.
    fn set_given_up(&mut self, retry: bool) {
        let door_state = if retry {
            DoorState::Unknown
        } else {
            DoorState::Closed
        };
        for &door in &self.given_up_doors {
            self.map.observe_door(door, door_state);
        }
        for &(from, to) in &self.given_up_links {
            self.map.observe_link(from, to, retry);
        }
    }

    /// Whether a robot that waits while it yields at a door may go again.
    pub(super) fn yield_ended(&self, time: Real) -> bool {
        self.members.iter().any(|m| {
            m.yielding.is_some_and(|(_, until)| time >= until)
                && m.task.is_none_or(|t| matches!(t.operator, Operator::Wait))
        })
    }

    /// The planner's operators for `planning` with `commitments`.
    fn plan_ops(
        &mut self,
        planning: &MissionState,
        commitments: &[Option<Commitment>],
    ) -> Result<Vec<Operator>, Error> {
        self.planner
            .plan_committed(&self.map, planning, commitments)
            .map_err(|e| Error::Planner {
                planner: self.planner.name().to_owned(),
                source: std::sync::Arc::new(e),
            })
    }

    /// Robot `i` turned back at door `d` (a `TraverseDoor` into the sector it came to
    /// the door from): if another working robot stands near the door, `i` keeps away
    /// from it for [`super::TURN_BACK_YIELD_S`].
    fn yield_if_faced(&mut self, i: usize, d: DoorId, time: Real) {
        let Some(door) = self.map.door(d) else { return };
        let faced = self.members.iter().enumerate().any(|(k, o)| {
            k != i
                && !o.broken
                && (o.localisation.estimate().position() - door.circle.centre).norm()
                    <= super::TURN_BACK_NEAR_M
        });
        if faced {
            self.members[i].yielding = Some((d, time + super::TURN_BACK_YIELD_S));
        }
    }

    /// Whether robot `i`'s failed operator has done what it was for anyway: a
    /// `TraverseDoor(D, S)` (not held by a closed door) whose robot stands, by its own
    /// estimate, in `S` and clear of `D`'s circle — through the door already; or a
    /// `GoTo(_, S)` whose robot stands in `S` — there, if held off the goal region round
    /// `S`'s centre (furniture the map does not know can stand on it, as on the centre of
    /// a part of a split room).
    fn traversed_anyway(&self, i: usize, failure: Failure) -> bool {
        let m = &self.members[i];
        let here = m.localisation.estimate().position();
        if let Some(Operator::GoTo(_, s)) = m.task.map(|t| t.operator) {
            return self.map.sector_at(here) == Some(s);
        }
        let Some(Operator::TraverseDoor(d, s)) = m.task.map(|t| t.operator) else {
            return false;
        };
        if failure == Failure::DoorClosed {
            return false;
        }
        let Some(door) = self.map.door(d) else {
            return false;
        };
        self.map.sector_at(here) == Some(s)
            && (here - door.circle.centre).norm() > door.circle.radius + m.robot.radius()
    }

    fn end_task(
        &mut self,
        robot: usize,
        task: Task,
        time: Real,
        outcome: Outcome,
        events: &mut Vec<StepEvent>,
    ) {
        self.log
            .record(robot, task, time, outcome, 1.5 * self.config.dt);
        events.push(StepEvent::OperatorEnded {
            robot,
            operator: task.operator,
            outcome,
        });
    }

    /// Every robot moves for one step against the floor and the other robots, then
    /// senses; working robots sweep the coverage grid and use energy.
    fn drive(&mut self) -> Result<(), Error> {
        let dt = self.config.dt;
        for i in 0..self.members.len() {
            let m: &mut Member<R> = &mut self.members[i];
            let before = m.robot.pose().position();
            if m.broken {
                m.robot.set_velocity(VelocitySetPoint::default())?;
            }
            m.robot.advance(dt, &self.physics.scene(&self.floor, i))?;
            let after = m.robot.pose().position();
            self.physics.bodies[i].centre = after;
            self.physics.grid.update(i, after);
            let moved = (after - before).norm();
            m.report.distance_m += moved;
            if !m.broken {
                self.coverage.sweep_by(i, before, after);
                let p = &self.config.power;
                m.report.energy_j += (p.base_w + p.suction_w + p.drive_w_per_m_s * moved / dt) * dt;
            }
        }
        Ok(())
    }

    fn record_frame(&mut self, time: Real) {
        let cap = (self.config.max_frame_poses / self.members.len().max(1)).max(2);
        if self.log.frames.len() >= cap {
            // every other frame, and half as often from now on
            let mut k = 0;
            self.log.frames.retain(|_| {
                k += 1;
                k % 2 == 1
            });
            self.clock.frame_steps = self.clock.frame_steps.saturating_mul(2);
            if self.clock.step % self.clock.frame_steps != 0 {
                return;
            }
        }
        let map = &self.map;
        self.log.frames.push(AnimationFrame {
            time,
            poses: self.members.iter().map(|m| m.robot.pose()).collect(),
            labels: self
                .members
                .iter()
                .map(|m| {
                    if m.broken {
                        "broken down".to_owned()
                    } else {
                        m.task.as_ref().map_or_else(
                            || "idle".to_owned(),
                            |t| t.operator.notation(map).to_string(),
                        )
                    }
                })
                .collect(),
        });
    }
}

/// The node a robot is in after `operator` succeeded (the paper's eq. 5), with where it
/// came from when it stands in a door.
pub(super) fn advance_node(node: RobotNode, operator: Operator) -> RobotNode {
    match operator {
        Operator::FindDoor(d) => RobotNode {
            node: NodeId::Door(d),
            came_from: node.node.sector(),
            active: node.active,
        },
        Operator::TraverseDoor(_, s) | Operator::GoTo(_, s) => RobotNode {
            node: NodeId::Sector(s),
            came_from: None,
            active: node.active,
        },
        Operator::Wait | Operator::Clean(_) => node,
    }
}

/// Whether `op` goes through the door a robot keeps away from (`yielding`: the door and
/// until when).
fn yields_from(yielding: Option<(DoorId, Real)>, op: Operator) -> bool {
    matches!(
        (yielding, op),
        (Some((door, _)), Operator::FindDoor(d) | Operator::TraverseDoor(d, _)) if d == door
    )
}

/// Whether robot `m`'s `Clean` swept at least [`CLEAN_PROGRESS_SHARE`] of its room's
/// floor (its own cells' area) since it started.
fn clean_progressed<R>(m: &Member<R>) -> bool {
    let (Goal::Cover { region, cells }, Some(e)) =
        (m.executor.goal(), m.executor.coverage_estimate())
    else {
        return false;
    };
    let floor = cells.as_ref().map_or(region.area(), |c| c.area());
    let cell_area = e.region().area() / e.cell_count().max(1) as Real;
    let swept = e.covered_cells().saturating_sub(m.swept_at_start) as Real * cell_area;
    swept >= CLEAN_PROGRESS_SHARE * floor
}
