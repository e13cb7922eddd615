//! Probing a small box that neither vanishes nor resolves: Levenberg–Marquardt to a
//! root near it, and at a singular root a step along the null direction projected back,
//! which tells a positive-dimensional solution set from an isolated singular root.

use super::super::linalg::solve_signed_rel;
use super::{RESIDUAL, Region, System, W_MIN};

/// What probing a small box found: Levenberg–Marquardt from its centre and, at a root
/// where the Jacobian is singular, a step along its null direction projected back.
pub(super) enum Probe {
    /// No root near the box, or a regular one.
    Nothing,
    /// A root with a singular Jacobian that the step does not leave.
    Singular(Vec<f64>),
    /// A root from which the step reaches other roots: a positive-dimensional set.
    Continuum(Vec<f64>),
}

impl System {
    /// Levenberg–Marquardt from `y`: a root (residual ≤ [`RESIDUAL`]), or `None`.
    fn least_squares(&self, mut y: Vec<f64>) -> Option<Vec<f64>> {
        let m = self.m;
        let (mut best, mut stale) = (f64::INFINITY, 0);
        for _ in 0..80 {
            let f = self.residual(&y);
            let size = f.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            if size <= RESIDUAL {
                return Some(y);
            }
            // a run of 6 steps without halving the residual: no root near
            if size < 0.5 * best {
                (best, stale) = (size, 0);
            } else {
                stale += 1;
                if stale >= 6 {
                    return None;
                }
            }
            let j = self.jacobian(&y);
            let (mut a, mut g) = normal_equations(&j, &f, m);
            // damping μ = |f| (Fan and Yuan's choice: the iteration converges
            // quadratically to a solution set even where it is not isolated, with steps
            // of the order of the distance to it)
            let diag = (0..m).map(|i| a[i * m + i]).fold(0.0, f64::max);
            let mu = f.iter().map(|v| v * v).sum::<f64>().sqrt() + 1e-12 * (1.0 + diag);
            for i in 0..m {
                a[i * m + i] += mu;
            }
            solve_signed_rel(&mut a, &mut g, m, 1e-300)?;
            for (v, d) in y.iter_mut().zip(&g) {
                *v -= d;
            }
            if y.iter().any(|v| !v.is_finite() || v.abs() > 3.0) {
                return None;
            }
        }
        None
    }

    /// The unit direction `v` minimising `|J v|` at `y` (inverse iteration on `JᵀJ`),
    /// `|J v|` and the Frobenius norm of `J`.
    fn null_direction(&self, y: &[f64]) -> (Vec<f64>, f64, f64) {
        let m = self.m;
        let j = self.jacobian(y);
        let (ata, _) = normal_equations(&j, &vec![0.0; m], m);
        let norm = j.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut v: Vec<f64> = (0..m).map(|i| 1.0 + 0.1 * i as f64).collect();
        for _ in 0..8 {
            let mut a = ata.clone();
            for i in 0..m {
                a[i * m + i] += 1e-14 * (1.0 + norm * norm);
            }
            if solve_signed_rel(&mut a, &mut v, m, 1e-300).is_none() {
                break;
            }
            let len = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(len.is_finite() && len > 0.0) {
                break;
            }
            for x in &mut v {
                *x /= len;
            }
        }
        let jv = (0..m)
            .map(|r| (0..m).map(|c| j[r * m + c] * v[c]).sum::<f64>().powi(2))
            .sum::<f64>()
            .sqrt();
        (v, jv, norm)
    }

    /// Probes the small box `r` for a singular root and, at one, for a continuum.
    pub(super) fn probe(&self, r: &Region) -> Probe {
        let w = r.width();
        let Some(z) = self.least_squares(r.mid()) else {
            return Probe::Nothing;
        };
        if !r.inflate(w).contains(&z, 0.0) {
            return Probe::Nothing;
        }
        let (v, jv, norm) = self.null_direction(&z);
        if jv > 1e-7 * norm.max(1e-300) {
            return Probe::Nothing;
        }
        let h = w.max(16.0 * W_MIN);
        for sign in [1.0, -1.0] {
            let start: Vec<f64> = z.iter().zip(&v).map(|(a, b)| a + sign * h * b).collect();
            if let Some(z1) = self.least_squares(start) {
                let d = z1
                    .iter()
                    .zip(&z)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                if d >= 0.25 * h {
                    return Probe::Continuum(z);
                }
            }
        }
        Probe::Singular(z)
    }
}

/// `(JᵀJ, Jᵀf)` for an `m × m` row-major `J`.
fn normal_equations(j: &[f64], f: &[f64], m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut a = vec![0.0; m * m];
    let mut g = vec![0.0; m];
    for r in 0..m {
        let row = &j[r * m..(r + 1) * m];
        for c in 0..m {
            g[c] += row[c] * f[r];
            for d in 0..m {
                a[c * m + d] += row[c] * row[d];
            }
        }
    }
    (a, g)
}
