//! The methods by name: Gambit's command-line names (`enumpure`, `lcp`, `logit`, …) and
//! this crate's own, each a [`Solver`] of [`DenseGame`]s.

use crate::game::DenseGame;
use crate::solver::Solver;

use super::{
    CorrelatedLp, EnumPoly, GlobalNewton, IteratedPolymatrix, LemkeHowson, Liapunov, LogitQre,
    PureNash, SimplicialSubdivision, SupportEnumeration, TeamOptimum, VertexEnumeration, ZeroSumLp,
};

/// Gambit's method names (its command-line tools `gambit-NAME`) and `ce`, in the order
/// `solve_nfg --method all` runs them.
pub const GAMBIT_METHODS: &[&str] = &[
    "enumpure",
    "enummixed",
    "lcp",
    "lp",
    "simpdiv",
    "gnm",
    "ipa",
    "liap",
    "logit",
    "enumpoly",
    "ce",
];

/// This crate's own method names.
pub const OWN_METHODS: &[&str] = &["pure", "team", "mixed"];

/// Whether `name` is one of [`GAMBIT_METHODS`] or [`OWN_METHODS`] (implemented in this
/// version or not: see [`solver_by_name`]).
#[must_use]
pub fn is_method_name(name: &str) -> bool {
    GAMBIT_METHODS.contains(&name) || OWN_METHODS.contains(&name)
}

/// The solver of a method name, as Gambit names its command-line tools
/// (`gambit-enumpure` → `"enumpure"`), or one of this crate's names (`"pure"`,
/// `"team"`, `"mixed"` = support enumeration); `None` for an unknown name or a method
/// this version does not implement (see [`is_method_name`]).
///
/// | name | solver | players |
/// |---|---|---|
/// | `enumpure`, `pure` | [`PureNash`] | any |
/// | `enummixed` | [`VertexEnumeration`] | 2 |
/// | `lcp` | [`LemkeHowson::all`] | 2 |
/// | `liap` | [`Liapunov`] | any |
/// | `lp` | [`ZeroSumLp`] | 2, constant-sum |
/// | `ce` | [`CorrelatedLp`] (welfare) | any |
/// | `logit` | [`LogitQre`] | any |
/// | `simpdiv` | [`SimplicialSubdivision`] | any |
/// | `ipa` | [`IteratedPolymatrix`] | any |
/// | `gnm` | [`GlobalNewton`] | any |
/// | `enumpoly` | [`EnumPoly`] | any (small games) |
/// | `team` | [`TeamOptimum`] | any |
/// | `mixed` | [`SupportEnumeration`] | 2 |
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::solver_by_name;
/// let pd = DenseGame::from_bimatrix(
///     &[vec![1.0, 3.0], vec![0.0, 2.0]],
///     &[vec![1.0, 0.0], vec![3.0, 2.0]],
/// )?;
/// let enumpure = solver_by_name("enumpure").expect("a known method");
/// assert_eq!(enumpure.solve(&pd, &Limits::default())?.pure(), vec![vec![1, 1]]);
/// assert!(solver_by_name("no-such-method").is_none());
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[must_use]
pub fn solver_by_name(name: &str) -> Option<Box<dyn Solver<DenseGame>>> {
    Some(match name {
        "enumpure" | "pure" => Box::new(PureNash),
        "enummixed" => Box::new(VertexEnumeration),
        "lcp" => Box::new(LemkeHowson::all()),
        "logit" => Box::new(LogitQre::default()),
        "liap" => Box::new(Liapunov::default()),
        "simpdiv" => Box::new(SimplicialSubdivision::default()),
        "ipa" => Box::new(IteratedPolymatrix::default()),
        "gnm" => Box::new(GlobalNewton::default()),
        "enumpoly" => Box::new(EnumPoly::default()),
        "lp" => Box::new(ZeroSumLp),
        "ce" => Box::new(CorrelatedLp::default()),
        "team" => Box::new(TeamOptimum),
        "mixed" => Box::new(SupportEnumeration),
        _ => return None,
    })
}
