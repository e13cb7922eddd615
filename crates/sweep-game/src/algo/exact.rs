//! Exact rational equilibria of two-player games: a floating-point equilibrium's
//! supports, re-solved and verified in arbitrary-precision fractions.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::Limits;

/// An exact mixed profile: one list of fractions per player.
pub type ExactProfile = Vec<Vec<BigRational>>;

/// Solves `m x = b` (`rows × cols`, rows ≥ cols) exactly; `None` unless the solution
/// exists and is unique.
fn solve_exact(mut m: Vec<Vec<BigRational>>, cols: usize) -> Option<Vec<BigRational>> {
    let rows = m.len();
    let mut r = 0;
    for c in 0..cols {
        let piv = (r..rows).find(|&i| !m[i][c].is_zero())?;
        m.swap(r, piv);
        let p = m[r][c].clone();
        for v in &mut m[r] {
            *v /= &p;
        }
        let pivot_row = m[r].clone();
        for (i, row) in m.iter_mut().enumerate() {
            if i != r && !row[c].is_zero() {
                let f = row[c].clone();
                for (v, pv) in row.iter_mut().zip(&pivot_row).skip(c) {
                    *v -= &f * pv;
                }
            }
        }
        r += 1;
    }
    // consistency of the remaining rows
    if m[r..].iter().any(|row| !row[cols].is_zero()) {
        return None;
    }
    Some((0..cols).map(|c| m[c][cols].clone()).collect())
}

/// The mix over `other` that makes the chooser among `own` indifferent (cost
/// `cost(own, other)`), exactly, with its common cost; `None` if not unique.
fn mix(
    own: &[usize],
    other: &[usize],
    cost: &dyn Fn(usize, usize) -> BigRational,
) -> Option<(Vec<BigRational>, BigRational)> {
    let k = other.len();
    let mut m = Vec::with_capacity(own.len() + 1);
    for &i in own {
        let mut row: Vec<BigRational> = other.iter().map(|&j| cost(i, j)).collect();
        row.push(-BigRational::one());
        row.push(BigRational::zero());
        m.push(row);
    }
    let mut sum = vec![BigRational::one(); k];
    sum.push(BigRational::zero());
    sum.push(BigRational::one());
    m.push(sum);
    let mut x = solve_exact(m, k + 1)?;
    let v = x.pop()?;
    Some((x, v))
}

/// The exact equilibrium on the supports of a two-player floating-point equilibrium
/// `approx` (probabilities above 1e-9): the indifference equations of both supports are
/// solved in fractions (costs converted exactly from their `f64` values, so integer and
/// binary-fraction payoffs are exact) and the result is verified exactly — probabilities
/// ≥ 0 and no pure deviation cheaper. `None` if the supports' equations have no unique
/// solution (some degenerate games) or it is not an equilibrium.
///
/// # Errors
///
/// [`Error::NotTwoPlayer`], [`Error::TooManyProfiles`] or [`Error::NonFiniteCost`].
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::{exact_bimatrix, format_rational, VertexEnumeration};
/// let g = DenseGame::from_bimatrix(
///     &[vec![-2.0, 0.0], vec![0.0, -1.0]],
///     &[vec![-1.0, 0.0], vec![0.0, -2.0]],
/// )?;
/// let mixed = VertexEnumeration.solve(&g, &Limits::default())?.mixed();
/// let exact = exact_bimatrix(&g, &mixed[1], &Limits::default())?.expect("exact");
/// let row: Vec<String> = exact[0].iter().map(format_rational).collect();
/// assert_eq!(row, ["2/3", "1/3"]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
pub fn exact_bimatrix<G: Game + ?Sized>(
    game: &G,
    approx: &MixedProfile,
    limits: &Limits,
) -> Result<Option<ExactProfile>, Error> {
    if game.num_players() != 2 {
        return Err(Error::NotTwoPlayer {
            players: game.num_players(),
        });
    }
    let space = game.profile_space(limits.max_profiles)?;
    let (n, m) = (space.actions()[0], space.actions()[1]);
    let to_q = |c: &[f64]| -> Vec<BigRational> {
        c.iter()
            .map(|&v| {
                BigRational::from_float(v)
                    .unwrap_or_else(|| BigRational::from_integer(BigInt::zero()))
            })
            .collect()
    };
    let a = to_q(&game.player_costs(0, &space)?);
    let b = to_q(&game.player_costs(1, &space)?);
    let rows = approx.support(0, 1e-9);
    let cols = approx.support(1, 1e-9);
    let Some((y, v)) = mix(&rows, &cols, &|i, j| a[i * m + j].clone()) else {
        return Ok(None);
    };
    let Some((x, u)) = mix(&cols, &rows, &|j, i| b[i * m + j].clone()) else {
        return Ok(None);
    };
    if x.iter().chain(&y).any(Signed::is_negative) {
        return Ok(None);
    }
    let mut px = vec![BigRational::zero(); n];
    let mut py = vec![BigRational::zero(); m];
    for (&i, xi) in rows.iter().zip(x) {
        px[i] = xi;
    }
    for (&j, yj) in cols.iter().zip(y) {
        py[j] = yj;
    }
    for i in 0..n {
        let c: BigRational = (0..m).map(|j| &a[i * m + j] * &py[j]).sum();
        if c < v {
            return Ok(None);
        }
    }
    for j in 0..m {
        let c: BigRational = (0..n).map(|i| &b[i * m + j] * &px[i]).sum();
        if c < u {
            return Ok(None);
        }
    }
    Ok(Some(vec![px, py]))
}

/// A fraction as Gambit prints it: `p/q` in lowest terms, or `p` for an integer.
#[must_use]
pub fn format_rational(q: &BigRational) -> String {
    if q.is_integer() {
        q.numer().to_string()
    } else {
        format!("{}/{}", q.numer(), q.denom())
    }
}
