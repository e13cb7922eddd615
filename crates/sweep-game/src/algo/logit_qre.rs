//! N-player mixed equilibria by tracing the logit quantal-response branch.

use crate::algo::pure_nash::PureNash;
use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

use super::linalg::solve;
use super::nplayer::Tables;
use super::regret::max_regret;

/// Approximate Nash equilibria of N-player games by following the principal branch of
/// logit quantal-response equilibria (McKelvey–Palfrey; the method of Gambit's
/// `logit`), from the uniform profile at λ = 0 towards λ → ∞, where it converges to a
/// Nash equilibrium.
///
/// With costs rescaled into `[0, 1]`, a logit QRE at precision λ satisfies
/// `σ_i(a) ∝ exp(−λ · E[c_i(a, σ_{-i})])`. The branch is traced in the log-probabilities
/// and λ by pseudo-arclength continuation (Euler predictor, Newton corrector with
/// adaptive step), which follows it through turning points. The run stops as soon as the
/// regret of the current profile, measured on the original game, is at most
/// `tolerance × (max cost − min cost)`; it reports that ε-equilibrium with its measured
/// regret ([`Equilibrium::Mixed`]) and [`Termination::Complete`].
///
/// Only near the end of the branch — once the traced profile's regret is at most
/// `polish_from` (10⁻⁴) of the cost range — is the profile "polished" by Newton's method on the equilibrium
/// equations restricted to its support, and the polished point is accepted only if it
/// lies within `on_branch` (10⁻²; max-norm on probabilities) of the traced profile;
/// it is returned only once the trace has gone on to ten times that precision λ and
/// come at least twice as close to it — the branch converges there — and dropped if the
/// trace moves away beyond `on_branch` (branches pass near equilibria at turning points
/// and leave again). Otherwise tracing goes on to the tolerance (an earlier,
/// unchecked polish could jump to another equilibrium than the branch's, as on Gambit's
/// `g3.nfg` and `perfect3.nfg`). Where the step size collapses — below
/// `1e-12 × (1 + |z|)`, where a step no longer moves the point in floating point — at a
/// regret above 10⁻⁴ of the range, the trace has left the branch (a long step across a
/// fold landed on another sheet of it), and the branch is traced again from the start
/// with a careful step control: a step whose tangent turns by more than about 10°, or
/// whose first Newton correction is longer than 0.3 times the step, is taken again with
/// half the step (docs/validation.md: this ends 5 of the 6 stalls over 2,000 seeded
/// random games of 3–4 players). If λ passes `max_lambda` or the (last) trace stalls,
/// its end is polished; where that fails because Newton's system is singular — the
/// branch ends on a segment of equilibria, as where integer costs tie — the limit the
/// branch approaches is extrapolated from the end and the trace's point a decade of λ
/// before it (`σ(λ) ≈ σ* + c/λ`) and polished by Gauss–Newton with minimum-norm steps
/// (the pseudo-inverse: it moves across the segment, not along it), accepted only if
/// it lies within `on_branch` of the end and the end is at most half as far from it as
/// that earlier point. If that fails too
/// the pure equilibrium nearest the end is reported instead when the game has one (found
/// by [`PureNash`] within the limits; it is exact, and off the branch unless the end is
/// that pure profile). Otherwise, or when
/// a limit is hit, the last profile is still reported with its (larger) regret, and the
/// termination says why
/// ([`Termination::Stalled`], [`Termination::IterationLimit`], [`Termination::TimeLimit`]).
/// An iteration is one continuation step.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::LogitQre;
/// // Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// // Equilibria: (0,0,0), (1,1,1), and P(action 0) = (1/4, 1/4, 3/4).
/// let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2])?, |i, p| {
///     let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
///     f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
/// })?;
/// let s = LogitQre::default().solve(&g, &Limits::default())?;
/// let Equilibrium::Mixed { profile, regret } = &s.equilibria[0] else { unreachable!() };
/// assert!(s.is_complete() && *regret <= 1e-9 * 1.5);
/// let known = [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [0.25, 0.25, 0.75]];
/// let first: Vec<f64> = (0..3).map(|i| profile.strategy(i)[0]).collect();
/// assert!(known.iter().any(|k| k.iter().zip(&first).all(|(a, b)| (a - b).abs() < 1e-6)));
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Each Newton step builds a Jacobian in O(P · n²) for P profiles and n players and
/// solves a d × d system, `d = Σ k_i`, in O(d³); the number of steps is typically tens to a
/// few hundreds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogitQre {
    /// Target regret, relative to the game's cost range (default 1e-9).
    pub tolerance: f64,
    /// Give up beyond this precision λ (on costs rescaled into `[0, 1]`; default 1e10).
    pub max_lambda: f64,
    /// Try the polish only once the traced regret is at most this fraction of the cost
    /// range (default 1e-4; 0 never polishes: a pure trace).
    pub polish_from: f64,
    /// Accept a polished point only within this distance (max-norm on probabilities)
    /// of the traced profile (default 1e-2).
    pub on_branch: f64,
    /// When the trace stalls, report the game's pure equilibrium nearest the stalled
    /// profile (if it has one) instead of that profile (default true; it is off the
    /// branch unless the trace ended at it).
    pub pure_fallback: bool,
}

impl Default for LogitQre {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_lambda: 1e10,
            polish_from: 1e-4,
            on_branch: 1e-2,
            pure_fallback: true,
        }
    }
}

/// The logit branch of a game: its tables, and the homotopy `H(log σ, λ) = 0`.
struct Branch {
    t: Tables,
}

impl std::ops::Deref for Branch {
    type Target = Tables;
    fn deref(&self) -> &Tables {
        &self.t
    }
}

impl Branch {
    fn sigma(&self, z: &[f64]) -> Vec<Vec<f64>> {
        (0..self.n)
            .map(|i| {
                let k = self.space.actions()[i];
                (0..k).map(|a| z[self.offsets[i] + a].exp()).collect()
            })
            .collect()
    }

    /// H(z) (length d) and its Jacobian (d × (d + 1), row-major) at z = (log σ, λ).
    fn eval(&self, z: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (n, d) = (self.n, self.d);
        let actions = self.space.actions();
        let lambda = z[d];
        let sigma = self.sigma(z);
        let (e, m) = self.expectations(&sigma);
        let mut h = vec![0.0; d];
        let w = d + 1;
        let mut jac = vec![0.0; d * w];
        for i in 0..n {
            let o = self.offsets[i];
            let k = actions[i];
            h[o] = sigma[i].iter().sum::<f64>() - 1.0;
            for a in 0..k {
                jac[o * w + o + a] = sigma[i][a];
            }
            for a in 1..k {
                let r = o + a;
                h[r] = z[o + a] - z[o] + lambda * (e[i][a] - e[i][0]);
                jac[r * w + o + a] = 1.0;
                jac[r * w + o] = -1.0;
                jac[r * w + d] = e[i][a] - e[i][0];
                for j in (0..n).filter(|&j| j != i) {
                    let kj = actions[j];
                    for b in 0..kj {
                        let diff = m[i][j][a * kj + b] - m[i][j][b];
                        jac[r * w + self.offsets[j] + b] = lambda * sigma[j][b] * diff;
                    }
                }
            }
        }
        (h, jac)
    }

    /// The unit tangent where the Jacobian is `jac`: the solution of `[J; t] x = e_last`
    /// (`e_last` the last unit vector), normalised; `None` if the system is singular.
    fn unit_tangent(&self, jac: &[f64], t: &[f64], e_last: &[f64]) -> Option<Vec<f64>> {
        let mut tan = self.augmented(jac, t, e_last)?;
        let s = norm(&tan);
        for x in &mut tan {
            *x /= s;
        }
        Some(tan)
    }

    /// Solves [J; t] x = rhs for the (d + 1)-square augmented system.
    fn augmented(&self, jac: &[f64], t: &[f64], rhs: &[f64]) -> Option<Vec<f64>> {
        let w = self.d + 1;
        let mut a = Vec::with_capacity(w * w);
        a.extend_from_slice(jac);
        a.extend_from_slice(t);
        let mut b = rhs.to_vec();
        solve(&mut a, &mut b, w)?;
        Some(b)
    }

    fn profile(&self, z: &[f64]) -> MixedProfile {
        let probs = self
            .sigma(z)
            .into_iter()
            .map(|row| {
                let s: f64 = row.iter().sum();
                row.into_iter().map(|p| p / s).collect()
            })
            .collect();
        MixedProfile::from_raw(probs)
    }
}

/// The polished equilibrium of the traced profile `traced` (of measured regret
/// `regret`), if the trace is near its end (relative regret ≤ `polish_from`) and the
/// polished point lies within `on_branch` of it; `None` otherwise, so the trace goes on
/// rather than jump to another equilibrium.
fn polish_on_branch(
    q: &LogitQre,
    br: &Branch,
    traced: &MixedProfile,
    regret: f64,
) -> Option<MixedProfile> {
    if regret > q.polish_from * br.range || q.polish_from <= 0.0 {
        return None;
    }
    br.polish(traced)
        .filter(|p| p.distance(traced) <= q.on_branch)
}

/// The end `z` of a stalled trace polished with minimum-norm Gauss–Newton steps
/// ([`Tables::polish_scored_min_norm`](super::nplayer::Tables)), if the trace is near
/// its end (relative regret ≤ `polish_from`) and the branch converges there. Where the
/// equilibria form a segment (tied costs), Newton's system is singular at every point of
/// it and the trace stalls short of the tolerance. Along the branch the profile
/// approaches its limit as `σ(λ) ≈ σ* + c / λ`; so the polish starts from the
/// extrapolation `σ* ≈ (λ σ(λ) − λ_m σ(λ_m)) / (λ − λ_m)` from `mark`, the trace's point
/// `z_m` a decade of λ or more before its end (Richardson's), and its minimum-norm steps
/// move across the solution set only. The polished point is accepted if it lies within
/// `on_branch` of the traced end and the end is at most half as far from it as the mark
/// (the branch approaches the point, rather than passing near it). `None` otherwise.
fn converged_end(
    q: &LogitQre,
    br: &Branch,
    z: &[f64],
    mark: Option<&[f64]>,
) -> Option<MixedProfile> {
    let traced = br.profile(z);
    if br.regret(traced.probabilities()) > q.polish_from || q.polish_from <= 0.0 {
        return None;
    }
    let earlier = br.profile(mark?);
    let (lambda, lambda_m) = (z[br.d], mark?[br.d]);
    let w = lambda_m / (lambda - lambda_m);
    let start = traced
        .probabilities()
        .iter()
        .zip(earlier.probabilities())
        .map(|(now, then)| {
            let row: Vec<f64> = now
                .iter()
                .zip(then)
                .map(|(a, b)| (a + w * (a - b)).max(0.0))
                .collect();
            let sum: f64 = row.iter().sum();
            row.into_iter().map(|p| p / sum).collect()
        })
        .collect();
    let (p, _) = br.polish_scored_min_norm(&MixedProfile::from_raw(start))?;
    let dist = p.distance(&traced);
    (dist <= q.on_branch && dist <= 0.5 * p.distance(&earlier)).then_some(p)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl<G: Game + ?Sized> Solver<G> for LogitQre {
    fn name(&self) -> &'static str {
        "logit-qre"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let br = Branch {
            t: Tables::new(game, limits)?,
        };
        let mut run = Run::new(limits, on_equilibrium);
        let mut z = vec![0.0; br.d + 1];
        for i in 0..br.n {
            let k = br.space.actions()[i];
            for a in 0..k {
                z[br.offsets[i] + a] = -(k as f64).ln();
            }
        }
        let at = Traced {
            q: self,
            br: &br,
            game,
            limits,
        };
        if max_regret(game, &br.profile(&z), limits)? <= self.tolerance * br.range {
            let t = at.report(&mut run, &z, Termination::Complete, &Marks::default())?;
            return Ok(run.finish(t));
        }
        // a trace that stalls far from any equilibrium (it has left the branch) is
        // traced again from the start with the careful step control; the end of the
        // last trace is reported
        let (mut end, mut marks) = (z.clone(), Marks::default());
        for control in [Control::USUAL, Control::CAREFUL] {
            match at.trace(&mut run, &z, control)? {
                TraceEnd::Reported(t) => return Ok(run.finish(t)),
                TraceEnd::Stalled(e, m) => {
                    let far = br.regret(br.profile(&e).probabilities()) > LEFT_THE_BRANCH;
                    (end, marks) = (e, m);
                    if !far {
                        break;
                    }
                }
            }
        }
        let t = at.report(&mut run, &end, Termination::Stalled, &marks)?;
        Ok(run.finish(t))
    }
}

/// A trace that stalls at a regret above this fraction of the cost range has left the
/// branch (it ends near an equilibrium otherwise) and is traced again carefully.
const LEFT_THE_BRANCH: f64 = 1e-4;

/// The step control of a trace.
#[derive(Debug, Clone, Copy)]
struct Control {
    /// A step whose new tangent makes an angle with the last one whose cosine is below
    /// this is taken again with half the step.
    min_turn_cos: f64,
    /// A corrector whose first Newton correction is longer than this times the step
    /// length is abandoned and the step halved (the predicted point was too far from the
    /// branch: the corrector could land on another sheet of it).
    first_correction: f64,
}

impl Control {
    /// The usual control: no limit on the turn, a first correction up to half the step
    /// (at least ½).
    const USUAL: Self = Self {
        min_turn_cos: -1.0,
        first_correction: f64::INFINITY,
    };
    /// After a stall: turns of at most about 10° per step, a first correction of at most
    /// 0.3 times the step (the distance-to-curve rule of Allgower and Georg).
    const CAREFUL: Self = Self {
        min_turn_cos: 0.985,
        first_correction: 0.3,
    };
}

/// How one trace of the branch ended.
enum TraceEnd {
    /// It reported its answer (an equilibrium, or its last point when a limit ran out)
    /// and ended with this termination.
    Reported(Termination),
    /// It stalled at this point, without reporting: the step collapsed or the tangent
    /// could not be computed. With it, the trace's [`Marks`].
    Stalled(Vec<f64>, Marks),
}

/// Points of a trace kept to tell where it converges: the first point at λ ≥ 1, then
/// each first point at 10 times the λ of the last kept (one a decade of λ, so a handful).
#[derive(Debug, Clone, Default)]
struct Marks(Vec<Vec<f64>>);

impl Marks {
    /// Keeps `z` if its λ is a decade above the last kept point's (or ≥ 1, the first).
    fn note(&mut self, z: &[f64]) {
        let lambda = z[z.len() - 1];
        let next = self.0.last().map_or(1.0, |m| 10.0 * m[m.len() - 1]);
        if lambda >= next {
            self.0.push(z.to_vec());
        }
    }

    /// The last kept point whose λ is at most a tenth of `z`'s.
    fn decade_before(&self, z: &[f64]) -> Option<&[f64]> {
        let lambda = z[z.len() - 1];
        self.0
            .iter()
            .rev()
            .find(|m| m[m.len() - 1] <= 0.1 * lambda)
            .map(Vec::as_slice)
    }
}

/// A game's branch traced by a [`LogitQre`].
struct Traced<'a, G: ?Sized> {
    q: &'a LogitQre,
    br: &'a Branch,
    game: &'a G,
    limits: &'a Limits,
}

impl<G: Game + ?Sized> Traced<'_, G> {
    /// Reports the better of the traced profile at `z` and its polished version (or,
    /// when a stalled trace ends far from any equilibrium, the nearest pure
    /// equilibrium); the termination. A stalled trace's end that Newton's polish does
    /// not bring to the tolerance is polished with minimum-norm steps
    /// ([`converged_end`]), checked against the trace's `marks`.
    fn report(
        &self,
        run: &mut Run<'_>,
        z: &[f64],
        t: Termination,
        marks: &Marks,
    ) -> Result<Termination, Error> {
        let (q, br, game, limits) = (self.q, self.br, self.game, self.limits);
        let target = q.tolerance * br.range;
        let mut profile = br.profile(z);
        let mut regret = max_regret(game, &profile, limits)?;
        if let Some(p) = polish_on_branch(q, br, &profile, regret) {
            let r = max_regret(game, &p, limits)?;
            if r < regret {
                (profile, regret) = (p, r);
            }
        }
        if regret > target && t == Termination::Stalled {
            if let Some(p) = converged_end(q, br, z, marks.decade_before(z)) {
                let r = max_regret(game, &p, limits)?;
                if r < regret {
                    (profile, regret) = (p, r);
                }
            }
        }
        // A stalled trace falls back to a pure equilibrium (exact) where one exists:
        // the one nearest the trace's end (on the branch when the end is pure).
        if regret > target && t == Termination::Stalled && q.pure_fallback {
            if let Ok(pure) = PureNash.solve(game, limits) {
                let mut nearest: Option<(f64, MixedProfile)> = None;
                for p in pure.pure() {
                    let candidate = MixedProfile::pure(game, &p)?;
                    let dist = candidate.distance(&profile);
                    if nearest.as_ref().is_none_or(|(d, _)| dist < *d) {
                        nearest = Some((dist, candidate));
                    }
                }
                if let Some((_, candidate)) = nearest {
                    profile = candidate;
                    regret = max_regret(game, &profile, limits)?;
                }
            }
        }
        let t = if regret <= target {
            Termination::Complete
        } else {
            t
        };
        Ok(run
            .report(Equilibrium::Mixed { profile, regret })
            .unwrap_or(t))
    }

    /// Traces the branch from `start` (the centroid at λ = 0) with the step control
    /// `control`, until an equilibrium is reported, a limit runs out (its last point is
    /// reported) or the trace stalls.
    fn trace(&self, run: &mut Run<'_>, start: &[f64], control: Control) -> Result<TraceEnd, Error> {
        let (q, br, game, limits) = (self.q, self.br, self.game, self.limits);
        let (n, d) = (br.n, br.d);
        let target = q.tolerance * br.range;
        let mut z = start.to_vec();
        let mut last_support: Vec<Vec<usize>> = Vec::new();
        let mut last_polish = f64::INFINITY;
        let mut candidate: Option<(MixedProfile, f64, f64, f64)> = None;
        // initial tangent: [J; e_λ] t = e_last, oriented towards increasing λ
        let mut e_last = vec![0.0; d + 1];
        e_last[d] = 1.0;
        let (_, jac) = br.eval(&z);
        let Some(mut tan) = br.unit_tangent(&jac, &e_last, &e_last) else {
            return Ok(TraceEnd::Stalled(z, Marks::default()));
        };
        let mut marks = Marks::default();
        let mut h = 0.03;
        loop {
            if let Some(t) = run.tick(1) {
                return Ok(TraceEnd::Reported(self.report(run, &z, t, &marks)?));
            }
            let Some((znew, iters)) = predict_correct(br, &z, &tan, &mut h, control) else {
                return Ok(TraceEnd::Stalled(z, marks));
            };
            let (_, jac) = br.eval(&znew);
            let Some(newtan) = br.unit_tangent(&jac, &tan, &e_last) else {
                return Ok(TraceEnd::Stalled(znew, marks));
            };
            let turn: f64 = tan.iter().zip(&newtan).map(|(a, b)| a * b).sum();
            if turn < control.min_turn_cos {
                // the tangent turned too far within the step: take it again, shorter
                h /= 2.0;
                continue;
            }
            z = znew;
            tan = newtan;
            marks.note(&z);
            if iters <= 3 {
                h *= 2.0;
            }
            let current = br.profile(&z);
            let regret = max_regret(game, &current, limits)?;
            // Near the end of the branch, polish; the polished point becomes a candidate,
            // accepted once the trace has gone on to 10x the precision λ and come at least
            // twice as close to it (so the branch does converge there, rather than pass
            // near it and turn away), dropped if the trace moves off beyond `on_branch`.
            if let Some((p, r, lambda0, d0)) = candidate.take() {
                let dist = p.distance(&current);
                if dist > q.on_branch {
                    // the branch turned away: the point was not its end
                } else if z[d] >= 10.0 * lambda0 && dist <= 0.5 * d0 + 1e-12 {
                    let t = run
                        .report(Equilibrium::Mixed {
                            profile: p,
                            regret: r,
                        })
                        .unwrap_or(Termination::Complete);
                    return Ok(TraceEnd::Reported(t));
                } else {
                    candidate = Some((p, r, lambda0, d0));
                }
            }
            let support: Vec<Vec<usize>> = (0..n).map(|i| current.support(i, 1e-5)).collect();
            if candidate.is_none() && (support != last_support || regret <= 1e-2 * last_polish) {
                last_support = support;
                last_polish = regret;
                if let Some(p) = polish_on_branch(q, br, &current, regret) {
                    let r = max_regret(game, &p, limits)?;
                    if r <= target {
                        let dist = p.distance(&current);
                        candidate = Some((p, r, z[d], dist));
                    }
                }
            }
            if z[d] > q.max_lambda {
                // the end of the branch, short of the tolerance: not traced again
                let t = self.report(run, &z, Termination::Stalled, &marks)?;
                return Ok(TraceEnd::Reported(t));
            }
        }
    }
}

/// One predictor–corrector step along the branch from `z` with unit tangent `tan`: a
/// step of `h` along the tangent, then up to 8 Newton corrections on the augmented
/// system, halving `h` until they converge (within `control`'s bound on the first
/// correction). Returns the new point and the corrections it took, or `None` once `h`
/// falls below `1e-12 × (1 + |z|)` (the trace stalls).
fn predict_correct(
    br: &Branch,
    z: &[f64],
    tan: &[f64],
    h: &mut f64,
    control: Control,
) -> Option<(Vec<f64>, usize)> {
    // a step below this no longer moves z in floating point (λ and the log-probabilities
    // grow without bound along the branch): the trace would repeat the same point forever
    let smallest = 1e-12 * (1.0 + norm(z));
    loop {
        if *h < smallest {
            return None;
        }
        let zp: Vec<f64> = z.iter().zip(tan).map(|(a, b)| a + *h * b).collect();
        let mut zc = zp.clone();
        for it in 0..8 {
            let (hv, jac) = br.eval(&zc);
            let along: f64 = tan
                .iter()
                .zip(zc.iter().zip(&zp))
                .map(|(t, (a, b))| t * (a - b))
                .sum();
            let mut rhs: Vec<f64> = hv.iter().map(|x| -x).collect();
            rhs.push(-along);
            let Some(delta) = br.augmented(&jac, tan, &rhs) else {
                break;
            };
            let step = norm(&delta);
            if delta.iter().any(|x| !x.is_finite())
                || step > 0.5 * h.max(1.0)
                || (it == 0 && step > control.first_correction * *h)
            {
                break;
            }
            zc.iter_mut().zip(&delta).for_each(|(a, b)| *a += b);
            if step <= 1e-10 * (1.0 + norm(&zc)) {
                return Some((zc, it + 1));
            }
        }
        *h /= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::fixtures::{matching_pennies, prisoners_dilemma};

    #[test]
    fn matching_pennies_converges_to_half_half() {
        let g = matching_pennies();
        let s = LogitQre::default().solve(&g, &Limits::default()).unwrap();
        assert!(s.is_complete(), "{s:?}");
        let p = s.mixed()[0].clone();
        assert!((p.strategy(0)[0] - 0.5).abs() < 1e-6 && (p.strategy(1)[0] - 0.5).abs() < 1e-6);
    }

    #[test]
    fn reports_when_it_runs_out_of_iterations() {
        // prisoner's dilemma: the uniform start is far from the pure equilibrium, and the
        // full-support indifference system is singular, so nothing can be polished
        let g = prisoners_dilemma();
        let s = LogitQre::default()
            .solve(&g, &Limits::default().with_max_iterations(1))
            .unwrap();
        assert_eq!(s.termination, Termination::IterationLimit);
        let Equilibrium::Mixed { regret, .. } = s.equilibria[0] else {
            panic!("mixed")
        };
        assert!(regret > 1e-9);
    }
}
