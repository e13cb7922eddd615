//! The plan behind the time-aware step game ([`crate::TimeStep`]): the dirty goals shared
//! out greedily between the working robots, then improved by local search — with travel
//! times looked up in the world's cached shortest paths only where the plan needs them,
//! and the local search's moves priced by their insertion and removal deltas before any
//! route is walked.
//!
//! Every finishing time this module compares is summed in the order of a walk along the
//! route (`t += travel + clean`, job after job), so the plan is the same, bit for bit,
//! as a plan that walks every trial route from its start; the deltas and bounds only
//! skip trials that cannot win. The bounds rest on the triangle inequality, which
//! shortest-path costs obey.

use crate::candidates::{self, Near};
use crate::soonest::Soonest;
use crate::time_cost::TimeCost;
use crate::travel_memo::TravelMemo;
use std::cell::Cell;
use sweep_core::{NodeId, Real, SectorId, Topology};

/// The relative margin by which a choice must beat an earlier one (ties go to the
/// first): far above rounding, far below any real difference in seconds.
pub(crate) const TIE: Real = 1e-9;

/// What `x` must beat, by [`TIE`], to count as better than `x`.
pub(crate) fn beaten(x: Real) -> Real {
    x - TIE * x.abs().min(1e12)
}

/// The relative slack of the local search's bounds: far above the rounding of a sum of
/// times along a route, far below [`TIE`]'s margin in effect.
const SLACK: Real = 1e-9;

/// Where and when a working robot is free to start its route.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Start {
    /// When it is free (in seconds from now).
    pub(crate) free: Real,
    /// Where it is then.
    pub(crate) node: NodeId,
    /// The sector behind, for a robot in a door (see [`Legs::leaving_node`]).
    pub(crate) back: Option<SectorId>,
    /// The goal (index) the robot is given first, before the greedy shares the rest:
    /// the dirty goal it stands in, when [`crate::Claims`] says it claims it.
    pub(crate) claim: Option<usize>,
}

/// A goal's travel times from every sector: the world's own row of path costs
/// ([`Topology::shortest_path_row`], divided by the travel speed as it is read), or a
/// [`TravelMemo`] row of times (NaN where not looked up yet).
#[derive(Clone, Copy)]
pub(crate) enum Kept<'a> {
    /// The world's path costs from the goal, by dense node index.
    Paths(&'a [Real]),
    /// The memo's travel times, by sector index.
    Memo(&'a [Cell<Real>]),
}

/// Travel times (in seconds) to the step's goals, from the world's shortest paths: its
/// own rows where it lends them, else kept in a [`TravelMemo`]'s rows where it has them.
pub(crate) struct Legs<'a> {
    world: &'a dyn Topology,
    cost: &'a TimeCost,
    goals: &'a [SectorId],
    /// `rows[g]`: the row of goal g, if the world lends it or the memo keeps it.
    rows: Vec<Option<Kept<'a>>>,
    /// Whether every edge of the graph goes both ways with the same weight.
    symmetric: bool,
    /// The world's sector count: the length of a memo row.
    sectors: usize,
}

impl<'a> Legs<'a> {
    /// Travel times to `goals` in `world` at `cost`'s travel speed, from the world's
    /// rows where it lends them, else kept in `memo`'s rows (readied for this world,
    /// speed and goals by [`TravelMemo::prepare`]).
    pub(crate) fn new(
        world: &'a dyn Topology,
        cost: &'a TimeCost,
        goals: &'a [SectorId],
        memo: Option<&'a TravelMemo>,
    ) -> Self {
        let nodes = world.node_count();
        let rows = goals
            .iter()
            .map(|&g| {
                world
                    .shortest_path_row(NodeId::Sector(g))
                    .filter(|row| row.len() == nodes)
                    .map(Kept::Paths)
                    .or_else(|| memo.and_then(|m| m.row(g)).map(Kept::Memo))
            })
            .collect();
        Self {
            world,
            cost,
            goals,
            rows,
            symmetric: memo.is_some_and(TravelMemo::symmetric),
            sectors: world.sector_count(),
        }
    }

    /// Whether every edge of the graph goes both ways with the same weight (known from
    /// the memo; `false` without one), so that travel times are symmetric but for
    /// rounding.
    pub(crate) fn symmetric(&self) -> bool {
        self.symmetric
    }

    /// From `node` to goal `g`, p_min(g, node) over the travel speed (infinity when no
    /// path joins them); from a door no path leaves (it was found closed), from the
    /// sector behind it, `back`. Not the quicker of the two: a robot in a door is in
    /// neither sector, and counting it in both would let waiting there look better than
    /// stepping through.
    #[inline]
    pub(crate) fn leaving_node(&self, node: NodeId, back: Option<SectorId>, g: usize) -> Real {
        match node {
            NodeId::Sector(s) => self.leaving_sector(s, g),
            NodeId::Door(_) => self.look_up(node, back, g),
        }
    }

    /// From sector `s` to goal `g`: from the goal's row, looked up first if need be.
    #[inline]
    fn leaving_sector(&self, s: SectorId, g: usize) -> Real {
        match self.rows[g] {
            Some(row) if s.index() < self.sectors => self.kept(row, s.index(), g),
            _ => self.look_up(NodeId::Sector(s), None, g),
        }
    }

    /// The row of goal `g`, if the world lends it or the memo keeps it, for
    /// [`Legs::kept`].
    pub(crate) fn kept_row(&self, g: usize) -> Option<Kept<'a>> {
        self.rows[g]
    }

    /// From the sector with index `s` (< the sector count) to goal `g`, in the goal's
    /// `row` (from [`Legs::kept_row`]): [`Legs::leaving_node`] without the checks.
    #[inline]
    pub(crate) fn kept(&self, row: Kept, s: usize, g: usize) -> Real {
        match row {
            Kept::Paths(costs) => self.cost.travel_time(costs[s]),
            Kept::Memo(times) => {
                let time = times[s].get();
                if time.is_nan() {
                    let time = self.look_up(NodeId::Sector(SectorId(s as u32)), None, g);
                    times[s].set(time);
                    return time;
                }
                time
            }
        }
    }

    /// [`Legs::leaving_node`] from the world's shortest paths (its lent row of goal
    /// `g`, if any: the same costs).
    #[cold]
    #[inline(never)]
    fn look_up(&self, node: NodeId, back: Option<SectorId>, g: usize) -> Real {
        let path = |to: NodeId| match self.rows[g] {
            Some(Kept::Paths(costs)) => costs
                .get(to.dense_index(self.sectors))
                .copied()
                .filter(|_| self.world.contains(to))
                .unwrap_or(Real::INFINITY),
            _ => self
                .world
                .shortest_path_cost(NodeId::Sector(self.goals[g]), to)
                .unwrap_or(Real::INFINITY),
        };
        let mut best = path(node);
        if let (NodeId::Door(_), Some(b), false) = (node, back, best.is_finite()) {
            best = path(NodeId::Sector(b));
        }
        self.cost.travel_time(best)
    }

    /// From goal `a` to goal `g`.
    #[inline]
    pub(crate) fn between(&self, a: usize, g: usize) -> Real {
        self.leaving_sector(self.goals[a], g)
    }

    /// From `start` to goal `g`.
    pub(crate) fn leaving_start(&self, start: &Start, g: usize) -> Real {
        self.leaving_node(start.node, start.back, g)
    }
}

/// A route's times: the travel into each job and when each job is done, summed along
/// the route.
#[derive(Debug, Clone, Default)]
struct Timeline {
    /// `legs[i]`: the travel time into job i (from the start or job i − 1).
    legs: Vec<Real>,
    /// `done[i]`: when job i is done.
    done: Vec<Real>,
    /// `sectors[i]`: job i's sector (its index).
    sectors: Vec<usize>,
}

impl Timeline {
    /// The times of `route` from `start`.
    fn walk(&mut self, legs: &Legs, clean: &[Real], start: &Start, route: &[usize]) {
        self.legs.clear();
        self.done.clear();
        self.sectors.clear();
        self.sectors
            .extend(route.iter().map(|&g| legs.goals[g].index()));
        let mut t = start.free;
        for (i, &g) in route.iter().enumerate() {
            let leg = match i {
                0 => legs.leaving_start(start, g),
                _ => legs.between(route[i - 1], g),
            };
            t += leg + clean[g];
            self.legs.push(leg);
            self.done.push(t);
        }
    }

    /// When the route is done (its start's free time for an empty route).
    fn finish(&self, start: &Start) -> Real {
        self.done.last().copied().unwrap_or(start.free)
    }

    /// When the job before position `q` is done, or the start's free time.
    fn before(&self, start: &Start, q: usize) -> Real {
        q.checked_sub(1).map_or(start.free, |i| self.done[i])
    }
}

/// The greedy plan from `starts`, improved by local search: the jobs (goal indices) of
/// every working robot in order (see [`crate::TimeStep`]); with `near`, each narrowed to
/// its candidates ([`crate::Candidates`]).
pub(crate) fn plan(
    legs: &Legs,
    clean: &[Real],
    starts: &[Start],
    near: Option<&Near>,
) -> Vec<Vec<usize>> {
    let mut routes = match near {
        Some(near) => candidates::greedy(legs, clean, starts, near),
        None => greedy(legs, clean, starts),
    };
    improve(legs, clean, starts, near, &mut routes);
    routes
}

/// The greedy's order of the goals: largest cleaning time first (ties: the lower index).
pub(crate) fn greedy_order(clean: &[Real]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..clean.len()).collect();
    order.sort_by(|&a, &b| clean[b].total_cmp(&clean[a]).then(a.cmp(&b)));
    order
}

/// The greedy's state: every robot's route so far, its free time, and its last job with
/// that job's sector (None: still at its start).
pub(crate) struct Fleet {
    routes: Vec<Vec<usize>>,
    free: Vec<Real>,
    last: Vec<Option<(usize, usize)>>,
}

impl Fleet {
    /// Every robot at its start, free when the start says.
    pub(crate) fn new(starts: &[Start]) -> Self {
        Self {
            routes: vec![Vec::new(); starts.len()],
            free: starts.iter().map(|s| s.free).collect(),
            last: vec![None; starts.len()],
        }
    }

    /// Gives every robot with a claim its claimed goal first (the first claim of a goal
    /// wins), and says which goals are taken so.
    pub(crate) fn claim(&mut self, legs: &Legs, clean: &[Real], starts: &[Start]) -> Vec<bool> {
        let mut taken = vec![false; clean.len()];
        for (r, start) in starts.iter().enumerate() {
            if let Some(g) = start.claim.filter(|&g| g < taken.len() && !taken[g]) {
                let t = start.free + legs.leaving_start(start, g);
                if t.is_finite() {
                    taken[g] = true;
                    self.assign(legs, clean, g, (t, r));
                }
            }
        }
        taken
    }

    /// Robot r's route so far.
    pub(crate) fn routes_of(&self, r: usize) -> &[usize] {
        &self.routes[r]
    }

    /// Robot r's free time.
    pub(crate) fn free(&self, r: usize) -> Real {
        self.free[r]
    }

    /// Of `robots` (in the order given), the one that would finish goal `g` soonest
    /// after the jobs it already has, and when it would reach it: the first that beats
    /// every earlier one by more than [`TIE`]; `None` if none can reach it.
    #[inline]
    pub(crate) fn best(
        &self,
        legs: &Legs,
        starts: &[Start],
        g: usize,
        robots: impl Iterator<Item = usize>,
    ) -> Option<(Real, usize)> {
        let row = legs.kept_row(g);
        let mut best: Option<(Real, usize)> = None;
        // what a robot must beat: everything at first, then the best by more than
        // rounding (a later robot must be better by more than [`TIE`])
        let mut bar = Real::INFINITY;
        for r in robots {
            let f = self.free[r];
            // travel ≥ 0: a robot free no sooner than the bar cannot beat it
            if f >= bar {
                continue;
            }
            let t = f + self.leg(legs, starts, row, r, g);
            if t.is_finite() && t < bar {
                best = Some((t, r));
                bar = beaten(t);
            }
        }
        best
    }

    /// The travel time of robot `r` to goal `g` from where its route so far leaves it
    /// (`row`: the goal's [`Legs::kept_row`]).
    #[allow(
        clippy::inline_always,
        reason = "the greedy's inner loop calls it once per robot; not inlined across modules otherwise"
    )]
    #[inline(always)]
    pub(crate) fn leg(
        &self,
        legs: &Legs,
        starts: &[Start],
        row: Option<Kept>,
        r: usize,
        g: usize,
    ) -> Real {
        match (self.last[r], row) {
            (Some((_, s)), Some(row)) => legs.kept(row, s, g),
            (Some((j, _)), None) => legs.between(j, g),
            (None, _) => legs.leaving_start(&starts[r], g),
        }
    }

    /// Gives goal `g` to robot `r`, which reaches it at `t`.
    pub(crate) fn assign(&mut self, legs: &Legs, clean: &[Real], g: usize, (t, r): (Real, usize)) {
        self.routes[r].push(g);
        self.free[r] = t + clean[g];
        self.last[r] = Some((g, legs.goals[g].index()));
    }

    /// The routes.
    pub(crate) fn into_routes(self) -> Vec<Vec<usize>> {
        self.routes
    }
}

/// Largest job first, each to the robot that would finish it soonest after the jobs it
/// already has (ties: the first robot); the robots looked at soonest free first
/// ([`Soonest`]: the same choices).
fn greedy(legs: &Legs, clean: &[Real], starts: &[Start]) -> Vec<Vec<usize>> {
    let mut fleet = Fleet::new(starts);
    let taken = fleet.claim(legs, clean, starts);
    let mut soonest = Soonest::new(&fleet, starts.len(), clean);
    for g in greedy_order(clean).into_iter().filter(|&g| !taken[g]) {
        match &mut soonest {
            Some(order) => {
                if let Some(best) = order.best(&fleet, legs, starts, g) {
                    order.assign(&mut fleet, legs, clean, g, best);
                }
            }
            None => {
                if let Some(best) = fleet.best(legs, starts, g, 0..starts.len()) {
                    fleet.assign(legs, clean, g, best);
                }
            }
        }
    }
    fleet.into_routes()
}

/// The best move of one local-search round so far: (resulting latest of the two robots,
/// the critical robot's job position, robot, insertion point).
type Move = (Real, usize, usize, usize);

/// Local search on the plan: moves a job of the latest robot into another robot's route
/// (anywhere in it) while that makes the latest finish sooner; at most 64 moves.
///
/// A trial's finishing times are bounded before they are summed: the critical robot's
/// time without the job (exact, O(L)) against what the trial must beat; the other
/// robot's at least its finish plus the job's cleaning time (the triangle inequality);
/// then each insertion delta (two look-ups). Only trials within [`SLACK`] of winning are
/// walked. With `near`, a job is tried only in its candidates' routes
/// ([`crate::Candidates`]).
fn improve(
    legs: &Legs,
    clean: &[Real],
    starts: &[Start],
    near: Option<&Near>,
    routes: &mut [Vec<usize>],
) {
    let n = routes.len();
    let mut search = Search {
        legs,
        clean,
        starts,
        times: vec![Timeline::default(); n],
        finish: vec![0.0; n],
        near: near.map(|near| {
            let mut owner = vec![None; clean.len()];
            for (r, route) in routes.iter().enumerate() {
                for &g in route {
                    owner[g] = Some(r as u32);
                }
            }
            (near, owner)
        }),
    };
    for r in 0..n {
        search.rewalk(routes, r);
    }
    for _ in 0..64 {
        let Some((_, p, r, q, crit)) = search.round(routes) else {
            return;
        };
        let job = routes[crit].remove(p);
        routes[r].insert(q, job);
        if let Some((_, owner)) = &mut search.near {
            owner[job] = Some(r as u32);
        }
        search.rewalk(routes, crit);
        search.rewalk(routes, r);
    }
}

/// The local search's state between rounds.
struct Search<'a> {
    legs: &'a Legs<'a>,
    clean: &'a [Real],
    starts: &'a [Start],
    /// Every route's times, and when it is done.
    times: Vec<Timeline>,
    finish: Vec<Real>,
    /// When narrowed: the candidates, and the robot of every goal.
    near: Option<(&'a Near, Vec<Option<u32>>)>,
}

impl Search<'_> {
    /// Walks robot r's route afresh after a change.
    fn rewalk(&mut self, routes: &[Vec<usize>], r: usize) {
        let start = &self.starts[r];
        self.times[r].walk(self.legs, self.clean, start, &routes[r]);
        self.finish[r] = self.times[r].finish(start);
    }

    /// The best move of a round, with the critical robot: the first trial, in the order
    /// (job position, robot, insertion point), that beats the latest and every earlier
    /// trial by more than [`TIE`].
    fn round(&self, routes: &[Vec<usize>]) -> Option<(Real, usize, usize, usize, usize)> {
        let n = routes.len();
        let (crit, &latest) = self
            .finish
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))?;
        let mut best = Best {
            latest,
            mv: None,
            bar: beaten(latest),
        };
        let by_finish = self
            .near
            .as_ref()
            .map(|(near, _)| self.done_soonest(near.soonest()));
        let mut pool = Vec::new();
        for p in 0..routes[crit].len() {
            let job = routes[crit][p];
            // a claimed first job stays with its claimant
            if p == 0 && self.starts[crit].claim == Some(job) {
                continue;
            }
            let (start, timeline) = (&self.starts[crit], &self.times[crit]);
            let crit_after = without(self.legs, self.clean, start, &routes[crit], timeline, p);
            if crit_after >= best.bar {
                continue;
            }
            if let (Some((near, owner)), Some(soonest)) = (&self.near, &by_finish) {
                candidates::search_pool(near, owner, soonest, (job, crit), &mut pool);
            } else {
                pool.clear();
                pool.extend((0..n).filter(|&r| r != crit));
            }
            for &r in &pool {
                // insertion costs at least the job's cleaning time
                if (self.finish[r] + self.clean[job]) * (1.0 - SLACK) >= best.bar {
                    continue;
                }
                let trial = Trial {
                    crit_after,
                    p,
                    job,
                    r,
                };
                self.insertions(&routes[r], &trial, &mut best);
            }
        }
        best.mv.map(|(worst, p, r, q)| (worst, p, r, q, crit))
    }

    /// The `count` robots done soonest (ties: the lower index), soonest first.
    fn done_soonest(&self, count: usize) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.finish.len()).collect();
        let by_finish =
            |a: &usize, b: &usize| self.finish[*a].total_cmp(&self.finish[*b]).then(a.cmp(b));
        if count < order.len() {
            order.select_nth_unstable_by(count, by_finish);
            order.truncate(count);
        }
        order.sort_unstable_by(by_finish);
        order
    }

    /// Tries `trial.job` at every position of robot `trial.r`'s `route`, updating `best`.
    ///
    /// In a graph whose edges go both ways with the same weight the travel out of the
    /// job to the next one is, but for rounding, the travel from that one into the job,
    /// which the next position looks up anyway: the estimate takes it, and only a trial
    /// that may win looks the travel out up.
    fn insertions(&self, route: &[usize], trial: &Trial, best: &mut Best) {
        let (legs, clean, job) = (self.legs, self.clean, trial.job);
        let (start, timeline) = (&self.starts[trial.r], &self.times[trial.r]);
        let finish = self.finish[trial.r];
        let mut into = legs.leaving_start(start, job);
        // nothing goes before a claimed first job
        let first = usize::from(start.claim.is_some_and(|c| route.first() == Some(&c)));
        if let (true, Some(row)) = (legs.symmetric(), legs.kept_row(job)) {
            // the estimate, finish + clean + into + out − leg, against the bar: only the
            // detour into + out − leg is summed per position
            let room = |best: &Best| best.bar / (1.0 - SLACK) - finish - clean[job];
            let mut left = room(best);
            for q in 0..=route.len() {
                let next_into = timeline.sectors.get(q).map(|&s| legs.kept(row, s, job));
                let detour = next_into.map_or(into, |out| into + out - timeline.legs[q]);
                // NaN compares false: a NaN estimate rules nothing out
                if q >= first && (detour < left || detour.is_nan()) {
                    let out = route.get(q).map(|&next| legs.between(job, next));
                    let r_after = with(clean, start, route, timeline, (q, job), (into, out));
                    best.offer(trial.crit_after.max(r_after), (trial.p, trial.r, q));
                    left = room(best);
                }
                if let Some(next) = next_into {
                    into = next;
                }
            }
            return;
        }
        for q in 0..=route.len() {
            // the travel into the job from the job at q, for position q + 1
            let next_into = route.get(q).map(|&next| legs.between(next, job));
            let out_of = |next: usize| legs.between(job, next);
            let rough_out = if legs.symmetric() {
                next_into
            } else {
                route.get(q).map(|&next| out_of(next))
            };
            let delta = rough_out.map_or(into + clean[job], |out| {
                into + clean[job] + out - timeline.legs[q]
            });
            // NaN compares false: a NaN estimate rules nothing out
            if q >= first && (finish + delta) * (1.0 - SLACK) < best.bar {
                let out = if legs.symmetric() {
                    route.get(q).map(|&next| out_of(next))
                } else {
                    rough_out
                };
                let r_after = with(clean, start, route, timeline, (q, job), (into, out));
                best.offer(trial.crit_after.max(r_after), (trial.p, trial.r, q));
            }
            if let Some(next) = next_into {
                into = next;
            }
        }
    }
}

/// One job of the critical robot tried in another robot's route.
struct Trial {
    /// The critical robot's finish without the job.
    crit_after: Real,
    /// The job's position in its route, and the job.
    p: usize,
    job: usize,
    /// The robot it is tried in.
    r: usize,
}

/// The best move of a round so far, and what a trial must beat to replace it.
struct Best {
    /// The critical robot's finish now.
    latest: Real,
    mv: Option<Move>,
    /// The latest finish and the best trial's, each less [`TIE`]'s margin.
    bar: Real,
}

impl Best {
    /// A trial whose latest robot finishes at `worst`: the best move if it beats the
    /// latest finish and the best so far, each by more than [`TIE`].
    fn offer(&mut self, worst: Real, (p, r, q): (usize, usize, usize)) {
        let beats_best = self.mv.is_none_or(|(b, ..)| worst < beaten(b));
        if worst < beaten(self.latest) && beats_best {
            self.mv = Some((worst, p, r, q));
            self.bar = beaten(self.latest).min(beaten(worst));
        }
    }
}

/// When the robot at `start` finishes `route` without its job at position `p`, summed
/// along the route.
fn without(
    legs: &Legs,
    clean: &[Real],
    start: &Start,
    route: &[usize],
    timeline: &Timeline,
    p: usize,
) -> Real {
    let mut t = timeline.before(start, p);
    for i in p + 1..route.len() {
        let leg = match (i == p + 1, p) {
            (true, 0) => legs.leaving_start(start, route[i]),
            (true, _) => legs.between(route[p - 1], route[i]),
            (false, _) => timeline.legs[i],
        };
        t += leg + clean[route[i]];
    }
    t
}

/// When the robot at `start` finishes `route` with `job` inserted at position `q`,
/// summed along the route, given the travel `into` the job and `out` of it to the job
/// that was at `q` (none at the end).
fn with(
    clean: &[Real],
    start: &Start,
    route: &[usize],
    timeline: &Timeline,
    (q, job): (usize, usize),
    (into, out): (Real, Option<Real>),
) -> Real {
    let mut t = timeline.before(start, q);
    t += into + clean[job];
    if let Some(out) = out {
        t += out + clean[route[q]];
        for i in q + 1..route.len() {
            t += timeline.legs[i] + clean[route[i]];
        }
    }
    t
}

/// Per route, the time from reaching its first job to finishing it (its cleaning times
/// and the travel between them; 0 for an empty route), summed along the route.
pub(crate) fn tails(legs: &Legs, clean: &[Real], routes: &[Vec<usize>]) -> Vec<Real> {
    routes
        .iter()
        .map(|route| {
            // from the first job's own sector: no travel to it
            route.first().map_or(0.0, |&first| {
                let (mut t, mut from) = (0.0, first);
                for &g in route {
                    t += legs.between(from, g) + clean[g];
                    from = g;
                }
                t
            })
        })
        .collect()
}
