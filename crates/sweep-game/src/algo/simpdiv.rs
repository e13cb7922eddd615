//! N-player mixed equilibria by simplicial subdivision with restarts on ever finer grids
//! (the method of Gambit's `simpdiv`, after van der Laan and Talman).

use std::cell::RefCell;

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Run, Solution, Termination};

use super::expect::Scratch;
use super::nplayer::{OnTables, Tables, finish_with, tables_solver};

/// One mixed equilibrium of an N-player game by a variable-dimension simplicial
/// algorithm on the product of the players' simplices, restarted on a grid twice as fine
/// each time, from the best point the previous grid found.
///
/// **The path.** On a grid of mesh `1/m` (every probability a multiple of `1/m`) and from
/// a grid point `v`, player `j`'s strategy `h` has the direction `q(j,h)` that moves
/// `1/m` of probability from `h` to `h + 1` (cyclically). For a set `T` of directions
/// (never all of one player's), the region `A(T)` is the set of profiles
/// `v + Σ_{(j,h)∈T} λ_jh q(j,h)`, `λ ≥ 0`, that are profiles; it is triangulated by the
/// Freudenthal simplices of the grid in `λ`, so that the faces `λ_jh = 0` and the faces
/// `x_jh = 0` of the product of simplices are unions of faces of the triangulation.
/// Every grid point gets an integer label `(j, h)`: `j` is the player of largest total
/// gain `Σ_h max(0, c_j(σ) − c_j(h, σ_{-j}))` (Nash's map), `h` the strategy of highest
/// expected cost among those it plays. A `|T|`-simplex of
/// `A(T)` is *complete* when its labels include `T`; complete simplices form a path that
/// starts at `{v}` (`T = ∅`), goes up a dimension when a vertex brings a label not in
/// `T` (the direction joins `T`), down when it reaches a face `λ_jh = 0` (the direction
/// leaves `T`), and pivots (replaces the vertex whose label another vertex repeats)
/// otherwise. A vertex labelled `(j, h)` plays `h`, so the path never leaves the
/// product of simplices, and it cannot cycle (its first simplex has one neighbour and
/// every other two); it ends when a label completes one player's set of strategies.
/// Each of that player's strategies is then played, and the costliest of those it plays,
/// at some vertex of one small simplex: its strategies' costs agree to within the
/// grid's resolution, so its gain — the largest of all players' at those grid points —
/// vanishes to within it: the grid points are ε-equilibria with ε of order `1/m`. (The
/// label "the played strategy Nash's map lowers the most", used before, gives only
/// ε of order `m^-1/2`: a strategy of small probability can keep a large gain.)
///
/// **Restarts.** The first grid has mesh 1/2 and starts at every player's first
/// strategy; each next grid halves the mesh and starts at the vertex of least regret of
/// the last simplex. The run stops as soon as a grid point's regret is at most
/// `tolerance × (max cost − min cost)`. With `polish` (the default), after each grid
/// the best point and that vertex are also "polished" — Newton's method on the
/// indifference equations of the support, then, failing that, the point with the
/// strategies of at most 1, 2, 4, 8 or 16 grid units dropped (the path leaves a few
/// units on strategies that are not best replies, and where a player is indifferent at
/// the others' pure strategies Newton's system is singular) — and the first candidate
/// whose measured regret meets the tolerance is returned; without it the grid is
/// refined until a grid point does. The run ends with
/// [`Termination::Stalled`] (reporting its best point with its regret) when the mesh
/// would pass `2^-max_doublings`, and with [`Termination::IterationLimit`] /
/// [`Termination::TimeLimit`] when a budget of [`Limits`](crate::solver::Limits) runs
/// out. An iteration is one vertex of the path (one pivot).
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::{SimplicialSubdivision, max_regret};
/// // Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2])?, |i, p| {
///     let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
///     f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
/// })?;
/// let s = SimplicialSubdivision::default().solve(&g, &Limits::default())?;
/// assert!(s.is_complete());
/// assert!(max_regret(&g, &s.mixed()[0], &Limits::default())? <= 1e-9 * 1.5);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Each vertex of the path costs one evaluation of all expected costs, O(P · n) for P
/// profiles and n players. A path on a grid of mesh `1/m` may visit a number of
/// simplices exponential in the dimension `Σ (k_i − 1)`; after a restart near an
/// equilibrium it is typically short.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SimplicialSubdivision {
    /// Target regret, relative to the game's cost range (default 1e-9).
    pub tolerance: f64,
    /// Polish each grid's best point by Newton's method on its support (default true).
    pub polish: bool,
    /// The finest grid has mesh `2^-max_doublings` (default 40).
    pub max_doublings: u32,
}

impl Default for SimplicialSubdivision {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            polish: true,
            max_doublings: 40,
        }
    }
}

impl SimplicialSubdivision {
    /// The method refining its grid only (no polish), to `tolerance`.
    #[must_use]
    pub fn grid_only(tolerance: f64) -> Self {
        Self {
            tolerance,
            polish: false,
            ..Self::default()
        }
    }
}

/// A grid point: integer counts (each player's sum to the mesh `m`), its label (a flat
/// strategy index) and its regret (on the rescaled costs).
#[derive(Clone)]
struct Vertex {
    counts: Vec<i64>,
    label: usize,
    regret: f64,
}

/// The grid, the labelling and the triangulation's moves on one mesh.
struct Grid<'t> {
    t: &'t Tables,
    m: i64,
    /// the player of each flat strategy index
    player: Vec<usize>,
    /// `next[f]`: the flat index of the same player's next strategy (cyclically)
    next: Vec<usize>,
    /// reused buffers of [`Grid::vertex`]: the profile, the expected costs, scratch
    scratch: RefCell<(Vec<Vec<f64>>, Vec<f64>, Scratch)>,
}

impl<'t> Grid<'t> {
    fn new(t: &'t Tables, m: i64) -> Self {
        let actions = t.space.actions();
        let mut player = Vec::with_capacity(t.d);
        let mut next = Vec::with_capacity(t.d);
        for (j, &k) in actions.iter().enumerate() {
            for h in 0..k {
                player.push(j);
                next.push(t.offsets[j] + (h + 1) % k);
            }
        }
        let sigma = actions.iter().map(|&k| vec![0.0; k]).collect();
        Self {
            t,
            m,
            player,
            next,
            scratch: RefCell::new((sigma, Vec::new(), Scratch::default())),
        }
    }

    fn profile(&self, counts: &[i64]) -> Vec<Vec<f64>> {
        let m = self.m as f64;
        (0..self.t.n)
            .map(|j| {
                let o = self.t.offsets[j];
                let k = self.t.space.actions()[j];
                counts[o..o + k].iter().map(|&c| c as f64 / m).collect()
            })
            .collect()
    }

    /// The labelled vertex at `counts`.
    fn vertex(&self, counts: Vec<i64>) -> Vertex {
        let m = self.m as f64;
        let mut scratch = self.scratch.borrow_mut();
        let (sigma, e, w) = &mut *scratch;
        for (j, row) in sigma.iter_mut().enumerate() {
            let o = self.t.offsets[j];
            for (x, &c) in row.iter_mut().zip(&counts[o..]) {
                *x = c as f64 / m;
            }
        }
        self.t.action_costs_into(sigma, e, w);
        // the gain of strategy h of player j: max(0, c_j(σ) − c_j(h, σ_{-j}))
        let gains = |j: usize| {
            let o = self.t.offsets[j];
            let c = &e[o..o + sigma[j].len()];
            let mine: f64 = c.iter().zip(&sigma[j]).map(|(a, b)| a * b).sum();
            c.iter().map(move |&ch| (mine - ch).max(0.0))
        };
        let mut best_player = 0;
        let mut best_gain = f64::NEG_INFINITY;
        let mut regret = 0.0_f64;
        for j in 0..self.t.n {
            let (total, top) = gains(j).fold((0.0, 0.0_f64), |(t, m), g| (t + g, m.max(g)));
            regret = regret.max(top);
            if total > best_gain {
                (best_player, best_gain) = (j, total);
            }
        }
        let j = best_player;
        let o = self.t.offsets[j];
        // the label: the played strategy of that player that costs the most
        let mut label = o;
        let mut highest = f64::NEG_INFINITY;
        for (h, &ch) in e[o..o + sigma[j].len()].iter().enumerate() {
            if counts[o + h] > 0 && ch > highest {
                (label, highest) = (o + h, ch);
            }
        }
        Vertex {
            counts,
            label,
            regret,
        }
    }

    /// `counts` moved one step along direction `f` (or back, with `sign = -1`).
    fn step(&self, counts: &[i64], f: usize, sign: i64) -> Vec<i64> {
        let mut c = counts.to_vec();
        c[f] -= sign;
        c[self.next[f]] += sign;
        c
    }
}

/// How a path on one grid ended: the vertex of least regret it met, the vertex of least
/// regret of its last simplex (the next grid's start), and the budget that ran out, if
/// one did.
struct PathEnd {
    best: Vertex,
    end: Vertex,
    limit: Option<Termination>,
}

/// The complete simplex of the path: directions `T` (`in_t`), Freudenthal base `a` and
/// order `pi` (flat direction indices), vertices `y^0 … y^t`.
struct Simplex {
    in_t: Vec<bool>,
    per_player: Vec<usize>,
    a: Vec<i64>,
    pi: Vec<usize>,
    verts: Vec<Vertex>,
}

/// What a move produced: the index of a new vertex, or a step down a dimension.
enum Moved {
    New(usize),
    Down,
}

impl Simplex {
    /// Drops vertex `r` and replaces it by its Freudenthal neighbour, or steps down a
    /// dimension when the facet left lies on a face `λ_p = 0`.
    fn drop_vertex(&mut self, grid: &Grid<'_>, r: usize) -> Moved {
        let t = self.pi.len();
        if r == 0 {
            let p = self.pi[0];
            let new = grid.vertex(grid.step(&self.verts[t].counts, p, 1));
            self.a[p] += 1;
            self.pi.rotate_left(1);
            self.verts.remove(0);
            self.verts.push(new);
            Moved::New(t)
        } else if r == t {
            let p = self.pi[t - 1];
            if self.a[p] == 0 {
                self.verts.pop();
                self.pi.pop();
                self.in_t[p] = false;
                self.per_player[grid.player[p]] -= 1;
                return Moved::Down;
            }
            let new = grid.vertex(grid.step(&self.verts[0].counts, p, -1));
            self.a[p] -= 1;
            self.pi.rotate_right(1);
            self.verts.pop();
            self.verts.insert(0, new);
            Moved::New(0)
        } else {
            let p = self.pi[r];
            self.verts[r] = grid.vertex(grid.step(&self.verts[r - 1].counts, p, 1));
            self.pi.swap(r - 1, r);
            Moved::New(r)
        }
    }

    /// Adds direction `l` to `T` and the vertex `y^t + q(l)`; returns its index.
    fn go_up(&mut self, grid: &Grid<'_>, l: usize) -> usize {
        let last = self.verts.len() - 1;
        let new = grid.vertex(grid.step(&self.verts[last].counts, l, 1));
        self.in_t[l] = true;
        self.per_player[grid.player[l]] += 1;
        self.a[l] = 0;
        self.pi.push(l);
        self.verts.push(new);
        last + 1
    }

    /// The end of the path at this simplex.
    fn end(&self, best: Vertex) -> PathEnd {
        let end = self
            .verts
            .iter()
            .min_by(|a, b| a.regret.total_cmp(&b.regret))
            .unwrap_or(&best)
            .clone();
        PathEnd {
            best,
            end,
            limit: None,
        }
    }

    /// The index of the vertex other than `not` labelled `label`.
    fn other_with(&self, label: usize, not: usize) -> Option<usize> {
        (0..self.verts.len()).find(|&i| i != not && self.verts[i].label == label)
    }
}

/// Follows the path of complete simplices on `grid` from `start` until it ends, a vertex
/// has regret at most `target`, or a budget runs out.
fn follow(grid: &Grid<'_>, start: Vec<i64>, target: f64, run: &mut Run<'_>) -> PathEnd {
    let actions = grid.t.space.actions();
    let first = grid.vertex(start);
    let mut best = first.clone();
    let mut s = Simplex {
        in_t: vec![false; grid.t.d],
        per_player: vec![0; grid.t.n],
        a: vec![0; grid.t.d],
        pi: Vec::new(),
        verts: vec![first],
    };
    let mut newest = 0;
    loop {
        let v = &s.verts[newest];
        if v.regret < best.regret {
            best = v.clone();
        }
        if best.regret <= target || run.check_time().is_some() {
            let limit = run.check_time().filter(|_| best.regret > target);
            let end = best.clone();
            return PathEnd { best, end, limit };
        }
        if let Some(term) = run.tick(1) {
            let end = best.clone();
            return PathEnd {
                best,
                end,
                limit: Some(term),
            };
        }
        let l = v.label;
        let mut drop = if s.in_t[l] {
            // the other vertex with this label (there is one: the facet had all of T)
            s.other_with(l, newest)
        } else {
            let j = grid.player[l];
            if s.per_player[j] + 1 == actions[j] {
                return s.end(best);
            }
            newest = s.go_up(grid, l);
            continue;
        };
        // pivot; after a step down, drop the vertex with the label that left T
        loop {
            // (defensive: a consistent labelling never leaves these empty)
            let Some(r) = drop.filter(|_| !s.pi.is_empty()) else {
                return s.end(best);
            };
            match s.drop_vertex(grid, r) {
                Moved::New(i) => {
                    newest = i;
                    break;
                }
                Moved::Down => {
                    drop = left_label(&s);
                }
            }
        }
    }
}

/// After a step down, the vertex whose label is not in `T` (the direction that left).
fn left_label(s: &Simplex) -> Option<usize> {
    s.verts.iter().position(|v| !s.in_t[v.label])
}

/// The first candidate made from the grid point `counts` whose regret (on the rescaled
/// costs) is at most `target`, with that regret: the point polished by Newton's method
/// ([`Tables::polish`]), then the point with every strategy of at most 1, 2, 4, 8 or 16
/// grid units dropped (and the rest renormalised). The path leaves a few units on
/// strategies that are not best replies, which costs regret of order `1/m` on every
/// grid; where the equilibrium is not regular (a player indifferent at the others' pure
/// strategies, common in games with integer costs) Newton's method cannot remove them,
/// as its system is singular, but dropping them gives the equilibrium exactly.
fn polished(grid: &Grid<'_>, counts: &[i64], target: f64) -> Option<(f64, MixedProfile)> {
    let t = grid.t;
    let scored = |p: MixedProfile| (t.regret(p.probabilities()), p);
    let start = MixedProfile::from_raw(grid.profile(counts));
    if let Some(hit) = t
        .polish_scored(&start)
        .map(|(p, r)| (r, p))
        .filter(|(r, _)| *r <= target)
    {
        return Some(hit);
    }
    let mut last: Option<Vec<i64>> = None;
    for units in [1, 2, 4, 8, 16] {
        let mut kept = counts.to_vec();
        for (j, &o) in t.offsets.iter().enumerate() {
            let row = &mut kept[o..o + t.space.actions()[j]];
            if row.iter().any(|&c| c > units) {
                row.iter_mut().filter(|c| **c <= units).for_each(|c| *c = 0);
            }
        }
        if kept == counts || last.as_ref() == Some(&kept) {
            continue;
        }
        let rows = (0..t.n).map(|j| {
            let row = &kept[t.offsets[j]..t.offsets[j] + t.space.actions()[j]];
            let total: i64 = row.iter().sum();
            row.iter().map(|&c| c as f64 / total as f64).collect()
        });
        let hit = scored(MixedProfile::from_raw(rows.collect()));
        if hit.0 <= target {
            return Some(hit);
        }
        last = Some(kept);
    }
    None
}

tables_solver!(SimplicialSubdivision, "simpdiv");

impl SimplicialSubdivision {
    /// Solves the game of `c`, as [`Solver::solve_with`](crate::solver::Solver::solve_with).
    fn on_tables<G: Game + ?Sized>(&self, c: OnTables<'_, '_, G>) -> Result<Solution, Error> {
        let (game, t, mut run, limits) = c.into_parts();
        let target = self.tolerance;
        let mut m: i64 = 2;
        let mut counts = vec![0; t.d];
        for &o in &t.offsets {
            counts[o] = m;
        }
        let mut best: Option<(f64, MixedProfile)> = None;
        let mut termination = Termination::Stalled;
        for _ in 0..=self.max_doublings.min(60) {
            let grid = Grid::new(&t, m);
            let PathEnd {
                best: met,
                end,
                limit,
            } = follow(&grid, counts, target, &mut run);
            if best.as_ref().is_none_or(|(r, _)| met.regret < *r) {
                let point = MixedProfile::from_raw(grid.profile(&met.counts));
                best = Some((met.regret, point));
            }
            if met.regret <= target {
                termination = Termination::Complete;
                break;
            }
            if self.polish
                && let Some((r, p)) = [&end, &met]
                    .iter()
                    .find_map(|v| polished(&grid, &v.counts, target))
            {
                best = Some((r, p));
                termination = Termination::Complete;
                break;
            }
            if let Some(term) = limit {
                termination = term;
                break;
            }
            m *= 2;
            counts = end.counts.iter().map(|c| 2 * c).collect();
        }
        finish_with(run, game, best.map(|(_, p)| p), limits, termination)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::nplayer::fixtures::{assert_cyclic_pennies_solved, cyclic_pennies};
    use crate::game::DenseGame;
    use crate::solver::{Equilibrium, Limits, Solver};
    use crate::space::ProfileSpace;

    /// Cyclic pennies where player 0 pays 2 for a mismatch on action 0: the unique
    /// equilibrium has player 1 play action 0 with probability 2/3, not a grid point.
    fn weighted_pennies() -> DenseGame {
        DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| {
            let same = p[i] == p[(i + 1) % 3];
            let win = if i == 2 { !same } else { same };
            match (win, i, p[0]) {
                (true, ..) => 0.0,
                (false, 0, 0) => 2.0,
                _ => 1.0,
            }
        })
        .unwrap()
    }

    #[test]
    fn finds_the_unique_mixed_equilibrium_with_and_without_polish() {
        let g = cyclic_pennies();
        for solver in [
            SimplicialSubdivision::default(),
            SimplicialSubdivision::grid_only(1e-7),
        ] {
            let s = solver.solve(&g, &Limits::default()).unwrap();
            assert_cyclic_pennies_solved(&s);
        }
    }

    #[test]
    fn the_grid_alone_reaches_the_tolerance_by_refinement() {
        let g = weighted_pennies();
        let s = SimplicialSubdivision::grid_only(1e-8)
            .solve(&g, &Limits::default())
            .unwrap();
        let Equilibrium::Mixed { regret, profile } = &s.equilibria[0] else {
            panic!("mixed")
        };
        assert!(s.is_complete() && *regret <= 1e-8 * 2.0, "{s:?}");
        assert!(
            (profile.strategy(1)[0] - 2.0 / 3.0).abs() < 1e-5,
            "{profile:?}"
        );
        assert!(
            s.iterations > 20,
            "refined over several grids: {}",
            s.iterations
        );
    }

    #[test]
    fn a_pure_equilibrium_at_the_start_ends_at_once() {
        // everyone pays 0 on action 0: the start (every first strategy) is an equilibrium
        let g = DenseGame::from_fn(ProfileSpace::new(&[3, 2, 4]).unwrap(), |i, p| {
            f64::from(u8::from(p[i] != 0))
        })
        .unwrap();
        let s = SimplicialSubdivision::default()
            .solve(&g, &Limits::default())
            .unwrap();
        assert!(s.is_complete());
        assert_eq!(s.mixed()[0].as_pure(1e-12), Some(vec![0, 0, 0]));
    }

    #[test]
    fn stops_on_its_iteration_budget_and_is_deterministic() {
        let g = cyclic_pennies();
        let limits = Limits::default().with_max_iterations(3);
        let a = SimplicialSubdivision::grid_only(1e-9)
            .solve(&g, &limits)
            .unwrap();
        assert_eq!(a.termination, Termination::IterationLimit);
        assert_eq!(a.equilibria.len(), 1, "the best point so far is reported");
        let b = SimplicialSubdivision::grid_only(1e-9)
            .solve(&g, &limits)
            .unwrap();
        assert_eq!(
            a,
            Solution {
                elapsed: a.elapsed,
                ..b
            }
        );
    }

    #[test]
    fn the_finest_grid_bounds_the_refinement() {
        let g = weighted_pennies();
        let solver = SimplicialSubdivision {
            max_doublings: 2,
            ..SimplicialSubdivision::grid_only(1e-12)
        };
        let s = solver.solve(&g, &Limits::default()).unwrap();
        assert_eq!(s.termination, Termination::Stalled);
    }
}
