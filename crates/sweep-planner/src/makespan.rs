//! An exact min-makespan baseline: the best split of the dirty sectors between the robots,
//! and the best order of each robot's share, given the sectors' expected cleaning times
//! and the travel times between them — what no planner of the same times can beat.

use crate::error::Error;
use crate::time_cost::TimeCost;
use serde::{Deserialize, Serialize};
use sweep_core::{MissionState, NodeId, Real, SectorId, Topology};

/// The most jobs [`min_makespan`] takes (2^16 subsets per robot).
pub const MAX_JOBS: usize = 16;

/// The most robots [`min_makespan`] takes.
pub const MAX_ROBOTS: usize = 64;

/// A min-makespan instance: jobs with a duration, robots with a travel time to each job,
/// and travel times between jobs (in seconds; infinity where no path is).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MakespanInstance {
    /// `clean[j]`: the duration of job j.
    pub clean: Vec<Real>,
    /// `start[r][j]`: robot r's travel time from its start to job j.
    pub start: Vec<Vec<Real>>,
    /// `travel[i][j]`: the travel time from job i to job j.
    pub travel: Vec<Vec<Real>>,
}

/// The optimal plan of a [`MakespanInstance`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MakespanPlan {
    /// The least makespan: the latest robot's travel and cleaning time (in seconds).
    pub makespan: Real,
    /// `routes[r]`: the jobs robot r does, in order.
    pub routes: Vec<Vec<usize>>,
    /// `finish[r]`: when robot r is done (in seconds; 0 for a robot with no job).
    pub finish: Vec<Real>,
}

impl MakespanInstance {
    /// The instance of a mission: one job per dirty goal of `state` some robot can reach
    /// (their sectors are returned beside it), robots where `state` has them (only the
    /// active ones count), times from `cost` and the world's shortest paths.
    #[must_use]
    pub fn from_mission(
        world: &(impl Topology + ?Sized),
        state: &MissionState,
        cost: &TimeCost,
    ) -> (Self, Vec<SectorId>) {
        let path = |a: NodeId, b: NodeId| {
            world
                .shortest_path_cost(a, b)
                .map_or(Real::INFINITY, |p| cost.travel_time(p))
        };
        let robots: Vec<NodeId> = state
            .robots
            .iter()
            .filter(|r| r.active)
            .map(|r| r.node)
            .collect();
        let jobs: Vec<SectorId> = state
            .uncleaned_goals()
            .filter(|&g| robots.iter().any(|&r| path(r, g.into()).is_finite()))
            .collect();
        let instance = Self {
            clean: jobs
                .iter()
                .map(|&g| cost.clean_time(world, g).unwrap_or(0.0))
                .collect(),
            start: robots
                .iter()
                .map(|&r| jobs.iter().map(|&g| path(r, g.into())).collect())
                .collect(),
            travel: jobs
                .iter()
                .map(|&a| jobs.iter().map(|&b| path(a.into(), b.into())).collect())
                .collect(),
        };
        (instance, jobs)
    }

    /// Checks the sizes agree and every time is ≥ 0 (durations finite, travel times
    /// possibly infinite), with at most [`MAX_JOBS`] jobs and [`MAX_ROBOTS`] robots.
    ///
    /// # Errors
    ///
    /// [`Error::SizeMismatch`] for a row of the wrong length, [`Error::InvalidParameter`]
    /// for a bad time, [`Error::BudgetExceeded`] past the limits.
    pub fn validate(&self) -> Result<(), Error> {
        let m = self.clean.len();
        if m > MAX_JOBS {
            return Err(Error::BudgetExceeded {
                what: "min-makespan jobs",
                limit: MAX_JOBS,
            });
        }
        if self.start.len() > MAX_ROBOTS {
            return Err(Error::BudgetExceeded {
                what: "min-makespan robots",
                limit: MAX_ROBOTS,
            });
        }
        if self.travel.len() != m {
            return Err(Error::SizeMismatch {
                what: "travel",
                expected: m,
                got: self.travel.len(),
            });
        }
        for (what, rows) in [("start", &self.start), ("travel", &self.travel)] {
            for row in rows {
                if row.len() != m {
                    return Err(Error::SizeMismatch {
                        what,
                        expected: m,
                        got: row.len(),
                    });
                }
                if let Some(&t) = row.iter().find(|t| t.is_nan() || **t < 0.0) {
                    return Err(Error::InvalidParameter {
                        name: what,
                        value: t,
                        reason: "a travel time must be >= 0",
                    });
                }
            }
        }
        if let Some(&t) = self.clean.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
            return Err(Error::InvalidParameter {
                name: "clean",
                value: t,
                reason: "a job's duration must be finite and >= 0",
            });
        }
        Ok(())
    }
}

/// The least time robot `r` needs to do exactly the jobs of each subset, and the last job
/// of a best order (Held–Karp over open paths from the robot's start).
fn robot_tables(instance: &MakespanInstance, r: usize) -> Vec<(Real, Vec<usize>)> {
    let m = instance.clean.len();
    let full = 1usize << m;
    // path[mask * m + j]: least time to do `mask`, ending with j ∈ mask.
    let mut path = vec![Real::INFINITY; full * m];
    let mut prev = vec![usize::MAX; full * m];
    for j in 0..m {
        path[(1 << j) * m + j] = instance.start[r][j] + instance.clean[j];
    }
    for mask in 1..full {
        for j in (0..m).filter(|j| mask & (1 << j) != 0) {
            let here = path[mask * m + j];
            if !here.is_finite() {
                continue;
            }
            for k in (0..m).filter(|k| mask & (1 << k) == 0) {
                let next = mask | (1 << k);
                let t = here + instance.travel[j][k] + instance.clean[k];
                if t < path[next * m + k] {
                    path[next * m + k] = t;
                    prev[next * m + k] = j;
                }
            }
        }
    }
    (0..full)
        .map(|mask| {
            if mask == 0 {
                return (0.0, Vec::new());
            }
            let mut best = (Real::INFINITY, usize::MAX);
            for j in (0..m).filter(|j| mask & (1 << j) != 0) {
                if path[mask * m + j] < best.0 {
                    best = (path[mask * m + j], j);
                }
            }
            let mut order = Vec::new();
            let (mut at, mut left) = (best.1, mask);
            while at != usize::MAX && left != 0 {
                order.push(at);
                let before = prev[left * m + at];
                left &= !(1 << at);
                at = before;
            }
            order.reverse();
            (best.0, order)
        })
        .collect()
}

/// The exact min-makespan plan: every job done by one robot, each robot's jobs in the
/// order that finishes them soonest, the latest robot as early as possible. Travel after
/// a robot's last job does not count.
///
/// Dynamic programming over subsets: per robot, Held–Karp over its open paths; then the
/// robots one at a time, the best split of each subset between the robots so far and the
/// next one.
///
/// # Errors
///
/// As [`MakespanInstance::validate`]; [`Error::Unreachable`] naming a job no robot can
/// reach.
///
/// # Complexity
///
/// O(N 2^m m² + N 3^m) time and O(N 2^m m) space for N robots and m jobs.
///
/// # Examples
///
/// ```
/// use sweep_planner::{MakespanInstance, min_makespan};
///
/// // Two robots, three jobs of 4, 3 and 2 s, no travel: {4} and {3, 2} finish at 5 s.
/// let instance = MakespanInstance {
///     clean: vec![4.0, 3.0, 2.0],
///     start: vec![vec![0.0; 3]; 2],
///     travel: vec![vec![0.0; 3]; 3],
/// };
/// let plan = min_makespan(&instance)?;
/// assert_eq!(plan.makespan, 5.0);
/// # Ok::<(), sweep_planner::Error>(())
/// ```
pub fn min_makespan(instance: &MakespanInstance) -> Result<MakespanPlan, Error> {
    instance.validate()?;
    let m = instance.clean.len();
    let n = instance.start.len();
    if let Some(job) = (0..m).find(|&j| instance.start.iter().all(|row| !row[j].is_finite())) {
        return Err(Error::Unreachable { job });
    }
    let full = (1usize << m) - 1;
    if n == 0 {
        return if m == 0 {
            Ok(MakespanPlan {
                makespan: 0.0,
                routes: Vec::new(),
                finish: Vec::new(),
            })
        } else {
            Err(Error::Unreachable { job: 0 })
        };
    }
    let tables: Vec<Vec<(Real, Vec<usize>)>> = (0..n).map(|r| robot_tables(instance, r)).collect();
    // best[mask]: the least makespan of robots 0..=k doing `mask`; split[k][mask]: the
    // jobs robot k takes of it.
    let mut best: Vec<Real> = tables[0].iter().map(|(t, _)| *t).collect();
    let mut split: Vec<Vec<usize>> = vec![(0..=full).collect()];
    for table in &tables[1..] {
        let mut next = vec![Real::INFINITY; full + 1];
        let mut take = vec![0usize; full + 1];
        for mask in 0..=full {
            // every sub ⊆ mask for the new robot, the rest for the robots before
            let mut sub = mask;
            loop {
                let t = best[mask & !sub].max(table[sub].0);
                if t < next[mask] {
                    next[mask] = t;
                    take[mask] = sub;
                }
                if sub == 0 {
                    break;
                }
                sub = (sub - 1) & mask;
            }
        }
        best = next;
        split.push(take);
    }
    let makespan = best[full];
    if !makespan.is_finite() {
        return Err(Error::Infeasible);
    }
    let mut routes = vec![Vec::new(); n];
    let mut finish = vec![0.0; n];
    let mut mask = full;
    for r in (0..n).rev() {
        let sub = split[r][mask];
        routes[r].clone_from(&tables[r][sub].1);
        finish[r] = tables[r][sub].0;
        mask &= !sub;
    }
    Ok(MakespanPlan {
        makespan,
        routes,
        finish,
    })
}
