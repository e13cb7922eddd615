//! Exact rational re-solution of two-player equilibria.

use num_rational::BigRational;
use proptest::prelude::*;
use sweep_game::algo::{VertexEnumeration, exact_bimatrix, format_rational};
use sweep_game::prelude::*;
#[allow(
    dead_code,
    reason = "the shared strategies; this file uses some of them"
)]
#[path = "common/strategies.rs"]
mod strategies;
use strategies::arb_integer_bimatrix;

fn to_f64(q: &BigRational) -> f64 {
    format_rational(q).split_once('/').map_or_else(
        || format_rational(q).parse().unwrap(),
        |(p, d)| p.parse::<f64>().unwrap() / d.parse::<f64>().unwrap(),
    )
}

proptest! {
    #![proptest_config(strategies::proptest_config(64))]

    #[test]
    fn exact_equilibria_match_the_floating_point_ones(g in arb_integer_bimatrix(-1000..1000)) {
        let l = Limits::default();
        for p in VertexEnumeration.solve(&g, &l).unwrap().mixed() {
            let Some(q) = exact_bimatrix(&g, &p, &l).unwrap() else { continue };
            for (row, prow) in q.iter().zip(p.probabilities()) {
                let sum: BigRational = row.iter().sum();
                prop_assert_eq!(format_rational(&sum), "1");
                for (a, b) in row.iter().zip(prow) {
                    prop_assert!((to_f64(a) - b).abs() < 1e-9);
                }
            }
        }
    }
}

#[test]
fn a_non_equilibrium_has_no_exact_counterpart() {
    let pennies = DenseGame::from_bimatrix(
        &[vec![-1.0, 1.0], vec![1.0, -1.0]],
        &[vec![1.0, -1.0], vec![-1.0, 1.0]],
    )
    .unwrap();
    let wrong = MixedProfile::pure(&pennies, &[0, 0]).unwrap();
    assert!(
        exact_bimatrix(&pennies, &wrong, &Limits::default())
            .unwrap()
            .is_none()
    );
    let half = MixedProfile::new(&pennies, vec![vec![0.5, 0.5]; 2]).unwrap();
    let q = exact_bimatrix(&pennies, &half, &Limits::default())
        .unwrap()
        .unwrap();
    assert_eq!(
        q.iter().flatten().map(format_rational).collect::<Vec<_>>(),
        ["1/2", "1/2", "1/2", "1/2"]
    );
}
