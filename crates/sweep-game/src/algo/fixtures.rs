//! Games shared by the solvers' unit tests.

use crate::game::DenseGame;

/// Matching pennies (costs): its one equilibrium is both players mixing half and half.
pub(crate) fn matching_pennies() -> DenseGame {
    DenseGame::from_bimatrix(
        &[vec![-1.0, 1.0], vec![1.0, -1.0]],
        &[vec![1.0, -1.0], vec![-1.0, 1.0]],
    )
    .unwrap()
}

/// The prisoner's dilemma (costs, in years): its one equilibrium is (defect, defect).
pub(crate) fn prisoners_dilemma() -> DenseGame {
    DenseGame::from_bimatrix(
        &[vec![1.0, 3.0], vec![0.0, 2.0]],
        &[vec![1.0, 0.0], vec![3.0, 2.0]],
    )
    .unwrap()
}
