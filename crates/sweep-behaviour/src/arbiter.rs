//! The arbiters: the paper's fixed-priority arbiter, and a weighted fusion of the
//! opinions to show how one arbiter is swapped for another.

use crate::error::{Error, check, positive};
use sweep_core::{Arbiter, Decision, Real, VelocitySetPoint};

/// The paper's arbiter: the highest-priority behaviour with an opinion wins, every
/// time; with no opinion at all the robot stops.
///
/// # Examples
///
/// ```
/// use sweep_behaviour::FixedPriority;
/// use sweep_core::{Arbiter, VelocitySetPoint};
/// let go = VelocitySetPoint::new(0.1, 0.0);
/// let turn = VelocitySetPoint::new(0.0, 1.0);
/// let d = FixedPriority.arbitrate(&[None, Some(turn), Some(go)]);
/// assert_eq!((d.set_point, d.winner), (turn, Some(1)));
/// assert_eq!(FixedPriority.arbitrate(&[None, None]).set_point, VelocitySetPoint::STOP);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FixedPriority;

impl Arbiter for FixedPriority {
    fn name(&self) -> &'static str {
        "fixed priority"
    }

    fn arbitrate(&mut self, opinions: &[Option<VelocitySetPoint>]) -> Decision {
        opinions
            .iter()
            .enumerate()
            .find_map(|(i, o)| {
                o.map(|set_point| Decision {
                    set_point,
                    winner: Some(i),
                })
            })
            .unwrap_or_default()
    }
}

/// Command fusion: the weighted mean of the opinions given, weight `weights[i]` for the
/// behaviour of priority rank `i` (the last weight for ranks beyond the list). The
/// winner reported is the speaking behaviour of largest weight (the highest-priority one
/// among equals).
///
/// Fusion blends, so it can steer between two obstacles where fixed priority would pick
/// one; it can also average "turn left" and "turn right" into "straight on", which is why
/// the paper's executor uses fixed priority. Large weight ratios (the default halves the
/// weight at each rank) keep safety behaviours dominant.
///
/// # Examples
///
/// ```
/// use sweep_behaviour::WeightedFusion;
/// use sweep_core::{Arbiter, VelocitySetPoint};
/// let mut fuse = WeightedFusion::new(vec![3.0, 1.0]).unwrap();
/// let d = fuse.arbitrate(&[Some(VelocitySetPoint::new(0.0, 1.0)), Some(VelocitySetPoint::new(0.4, 0.0))]);
/// assert!((d.set_point.linear - 0.1).abs() < 1e-12 && (d.set_point.angular - 0.75).abs() < 1e-12);
/// assert_eq!(d.winner, Some(0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedFusion {
    weights: Vec<Real>,
}

impl Default for WeightedFusion {
    /// Weights 32, 16, 8, 4, 2, 1 for the six ranks.
    fn default() -> Self {
        Self {
            weights: vec![32.0, 16.0, 8.0, 4.0, 2.0, 1.0],
        }
    }
}

impl WeightedFusion {
    /// A fusion with one weight per priority rank.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for an empty list or a weight that is not finite and
    /// positive.
    pub fn new(weights: Vec<Real>) -> Result<Self, Error> {
        check(
            "fusion weight count",
            weights.len() as Real,
            !weights.is_empty(),
            "at least one weight",
        )?;
        for &w in &weights {
            positive("fusion weight", w)?;
        }
        Ok(Self { weights })
    }

    /// The weights, by priority rank.
    #[must_use]
    pub fn weights(&self) -> &[Real] {
        &self.weights
    }
}

impl Arbiter for WeightedFusion {
    fn name(&self) -> &'static str {
        "weighted fusion"
    }

    fn arbitrate(&mut self, opinions: &[Option<VelocitySetPoint>]) -> Decision {
        let last = self.weights.last().copied().unwrap_or(1.0);
        let (mut v, mut w, mut total) = (0.0, 0.0, 0.0);
        let mut winner: Option<(usize, Real)> = None;
        for (i, o) in opinions.iter().enumerate() {
            let Some(o) = o else { continue };
            let k = self.weights.get(i).copied().unwrap_or(last);
            v += k * o.linear;
            w += k * o.angular;
            total += k;
            if winner.is_none_or(|(_, best)| k > best) {
                winner = Some((i, k));
            }
        }
        if total <= 0.0 {
            return Decision::default();
        }
        Decision {
            set_point: VelocitySetPoint::new(v / total, w / total),
            winner: winner.map(|(i, _)| i),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn opinion() -> impl Strategy<Value = Option<VelocitySetPoint>> {
        proptest::option::of(
            (-1.0f64..1.0, -3.0f64..3.0).prop_map(|(v, w)| VelocitySetPoint::new(v, w)),
        )
    }

    proptest! {
        #[test]
        fn fixed_priority_returns_the_highest_priority_opinion(
            opinions in proptest::collection::vec(opinion(), 0..12)
        ) {
            let d = FixedPriority.arbitrate(&opinions);
            if let Some(i) = opinions.iter().position(Option::is_some) {
                prop_assert_eq!(d.winner, Some(i));
                prop_assert_eq!(Some(d.set_point), opinions[i]);
            } else {
                prop_assert_eq!(d.winner, None);
                prop_assert_eq!(d.set_point, VelocitySetPoint::STOP);
            }
        }

        #[test]
        fn fusion_stays_within_the_opinions(
            opinions in proptest::collection::vec(opinion(), 0..12)
        ) {
            let d = WeightedFusion::default().arbitrate(&opinions);
            let given: Vec<_> = opinions.iter().flatten().collect();
            if given.is_empty() {
                prop_assert_eq!(d.winner, None);
            } else {
                let lo = given.iter().map(|o| o.linear).fold(f64::INFINITY, f64::min);
                let hi = given.iter().map(|o| o.linear).fold(f64::NEG_INFINITY, f64::max);
                prop_assert!(d.set_point.linear >= lo - 1e-12 && d.set_point.linear <= hi + 1e-12);
                prop_assert_eq!(d.winner, opinions.iter().position(Option::is_some));
            }
        }
    }

    #[test]
    fn bad_weights_are_errors() {
        assert!(WeightedFusion::new(vec![]).is_err());
        assert!(WeightedFusion::new(vec![1.0, f64::NAN]).is_err());
        assert!(WeightedFusion::new(vec![1.0, -1.0]).is_err());
    }
}
