//! The exact greedy's choice of robot for a goal ([`crate::time_plan`]) with the robots
//! taken soonest free first, so that a robot free too late to matter is not looked at:
//! the same robot, bit for bit, as the scan of every robot in index order
//! ([`Fleet::best`]), with fewer travel times read.
//!
//! **Why it is the same robot.** [`Fleet::best`] scans the robots in index order and
//! keeps the first that beats the best so far by more than [`TIE`] (it must arrive
//! before `beaten(best)`). Let m be the least arrival time of any robot and B a bound
//! above it (below). Leave out every robot free at B or later (it arrives at B or
//! later: travel times are ≥ 0) and scan the rest in index order. While the two scans
//! hold the same best they decide alike. They part only when the full scan takes a
//! robot left out, whose arrival is ≥ B, while the best of both was above it; from then
//! on both bests are ≥ some L (at first B), and a robot either scan takes is one both
//! take (they converge) unless it arrives at or above `beaten(L)`, which lowers L to
//! `beaten(L)` — at most once per robot. When the robot arriving at m comes, m is below
//! `beaten` applied N + 1 times to B, so both take it (or hold it already) and
//! converge; after it no robot left out can beat the best (≤ m < B). With
//! `beaten(x) ≥ x (1 − 1.000001e-9)` for x ≥ 0, B = 1.001 m + 10⁻⁶ s does this for up
//! to [`MOST_ROBOTS`] robots: B (1 − 1.000001e-9)^(N+1) ≥ 1.0008 m + 0.99 × 10⁻⁶ > m.
//!
//! The proof needs only that every robot left out arrives at B or later. So once the
//! robots free before the bound are looked at (the least of their arrivals is m: the
//! others arrive later than the bound), those of them that arrive at B or later are
//! left out as well, and the index-order scan runs over the rest only — at building
//! scale usually one robot, where it ran over every robot's slot.

use crate::time_plan::{Fleet, Legs, Start, TIE, beaten};
use sweep_core::Real;

/// The most robots the bound of the module's docs is proven for; with more, every
/// robot is scanned.
const MOST_ROBOTS: usize = 100_000;

/// The bound B above the least arrival time m (see the module's docs).
fn bound(m: Real) -> Real {
    m + m * 1e-3 + 1e-6
}

/// The robots in order of the time they are free (ties: the lower index), kept up to
/// date as the greedy gives them goals.
pub(crate) struct Soonest {
    /// (free time, robot), soonest first.
    order: Vec<(Real, usize)>,
    /// Scratch: (robot, arrival time) of the robots looked at for one goal.
    seen: Vec<(usize, Real)>,
}

/// The order of [`Soonest::order`].
fn sooner(a: &(Real, usize), b: &(Real, usize)) -> core::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
}

impl Soonest {
    /// The order of `fleet`'s `robots` robots, or `None` where the bound does not hold:
    /// a free time or a cleaning time that is negative or not finite, or more than
    /// [`MOST_ROBOTS`] robots.
    pub(crate) fn new(fleet: &Fleet, robots: usize, clean: &[Real]) -> Option<Self> {
        let fits = |x: Real| x.is_finite() && x >= 0.0;
        if robots > MOST_ROBOTS
            || !clean.iter().all(|&c| fits(c))
            || !(0..robots).all(|r| fits(fleet.free(r)))
        {
            return None;
        }
        let mut order: Vec<(Real, usize)> = (0..robots).map(|r| (fleet.free(r), r)).collect();
        order.sort_unstable_by(sooner);
        Some(Self {
            order,
            seen: Vec::with_capacity(robots),
        })
    }

    /// [`Fleet::best`] of every robot for goal `g`: the same answer, reading the travel
    /// times of the robots free before the bound only.
    ///
    /// # Complexity
    ///
    /// O(k + j log j): k travel times read for the k robots free before the bound, j of
    /// them arriving before it.
    pub(crate) fn best(
        &mut self,
        fleet: &Fleet,
        legs: &Legs,
        starts: &[Start],
        g: usize,
    ) -> Option<(Real, usize)> {
        let row = legs.kept_row(g);
        // the least arrival time so far; a robot free at its bound or later arrives
        // later than the bound, and so do all after it
        let mut least = Real::INFINITY;
        self.seen.clear();
        for &(f, r) in &self.order {
            if f >= bound(least) {
                break;
            }
            let t = f + fleet.leg(legs, starts, row, r, g);
            if t < least {
                least = t;
            }
            self.seen.push((r, t));
        }
        // The scan of `Fleet::best` over the robots that arrive before the bound, in
        // index order: `least` is now m (the robot arriving at m was looked at), so
        // the robots looked at that arrive at B or later may be left out as well —
        // usually all but one.
        let b = bound(least);
        self.seen.retain(|&(_, t)| t < b);
        if self.seen.len() > 1 {
            self.seen.sort_unstable_by_key(|&(r, _)| r);
        }
        let mut best: Option<(Real, usize)> = None;
        let mut bar = Real::INFINITY;
        for &(r, t) in &self.seen {
            if t.is_finite() && t < bar {
                best = Some((t, r));
                bar = beaten(t);
            }
        }
        best
    }

    /// [`Fleet::assign`], keeping the order: robot `r` is free later.
    pub(crate) fn assign(
        &mut self,
        fleet: &mut Fleet,
        legs: &Legs,
        clean: &[Real],
        g: usize,
        (t, r): (Real, usize),
    ) {
        let old = (fleet.free(r), r);
        fleet.assign(legs, clean, g, (t, r));
        if let Ok(i) = self.order.binary_search_by(|e| sooner(e, &old)) {
            self.order.remove(i);
        }
        let new = (fleet.free(r), r);
        let at = self
            .order
            .binary_search_by(|e| sooner(e, &new))
            .unwrap_or_else(|i| i);
        self.order.insert(at, new);
    }
}

/// `TIE` is what the module's bound is worked out for.
const _: () = assert!(TIE <= 1e-9);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time_cost::TimeCost;
    use crate::time_plan::greedy_order;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use sweep_core::{NodeId, SectorId, Topology};
    use sweep_world::OfficeGenerator;

    /// The greedy of `time_plan` with and without the order, goal by goal: the same
    /// robot and time for every goal, on random fleets with exact and near ties.
    #[test]
    fn same_choice_as_the_scan_of_every_robot() {
        let world = OfficeGenerator::new(60, 3).generate().unwrap();
        let cost = TimeCost::default();
        let goals: Vec<SectorId> = world.sector_ids().filter(|s| s.index() % 3 != 1).collect();
        let clean: Vec<Real> = goals
            .iter()
            .map(|&g| cost.clean_time(&world, g).unwrap_or(0.0))
            .collect();
        let legs = Legs::new(&world, &cost, &goals, None);
        let mut rng = ChaCha8Rng::seed_from_u64(18);
        let mut chosen = 0;
        for case in 0..200 {
            let robots = rng.random_range(1..40);
            let base: Real = rng.random_range(0.0..300.0);
            let starts: Vec<Start> = (0..robots)
                .map(|_| {
                    // a few places and free times, so that arrivals tie exactly, or
                    // within TIE, or just outside it
                    let node = NodeId::Sector(SectorId(rng.random_range(0..4) * 7));
                    let free = match rng.random_range(0..4) {
                        0 => 0.0,
                        1 => base,
                        2 => base * (1.0 + rng.random_range(-2.0..2.0) * TIE),
                        _ => rng.random_range(0.0..600.0),
                    };
                    Start {
                        free,
                        node,
                        back: None,
                        claim: None,
                    }
                })
                .collect();
            let (mut plain, mut fast) = (Fleet::new(&starts), Fleet::new(&starts));
            let mut soonest = Soonest::new(&fast, robots, &clean).unwrap();
            for g in greedy_order(&clean) {
                let want = plain.best(&legs, &starts, g, 0..robots);
                let got = soonest.best(&fast, &legs, &starts, g);
                assert_eq!(
                    want.map(|(t, r)| (t.to_bits(), r)),
                    got.map(|(t, r)| (t.to_bits(), r)),
                    "case {case}, goal {g}"
                );
                if let Some(best) = want {
                    plain.assign(&legs, &clean, g, best);
                    soonest.assign(&mut fast, &legs, &clean, g, best);
                    chosen += 1;
                }
            }
            assert_eq!(plain.into_routes(), fast.into_routes());
        }
        assert!(chosen > 1_000, "{chosen} choices compared");
    }

    /// No order where the bound is not proven: a negative or infinite free time.
    #[test]
    fn refused_for_free_times_outside_the_proof() {
        let start = |free| Start {
            free,
            node: NodeId::Sector(SectorId(0)),
            back: None,
            claim: None,
        };
        for free in [-1.0, Real::INFINITY, Real::NAN] {
            let fleet = Fleet::new(&[start(0.0), start(free)]);
            assert!(Soonest::new(&fleet, 2, &[1.0]).is_none());
        }
        let fleet = Fleet::new(&[start(0.0)]);
        assert!(Soonest::new(&fleet, 1, &[1.0]).is_some());
        assert!(Soonest::new(&fleet, 1, &[-1.0]).is_none());
    }
}
