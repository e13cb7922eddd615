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

/// Fixed priority with turns on the spot passed down: as [`FixedPriority`], except when
/// the winning behaviour stands still to turn and the next behaviour below it that
/// speaks also stands still to turn — then that behaviour's turn is taken, and it is
/// reported the winner. Forward and backward motion are always the winner's.
///
/// A round body turning on the spot reaches no new ground, so the choice of side is
/// safe to leave to the behaviour that knows where it is going. Under [`FixedPriority`]
/// the executor's emergency stop turns away from the side that reads more: at a lane's
/// end by a wall, or in a corner, that is often the other way from the turn the
/// coverage strategy is making, and the two take turns — the stop turns until the
/// front is clear, the strategy turns back until the stop fires again. The escape's
/// random turn gives way the same way to a strategy that is turning toward its plan.
/// In the office under fixed priority the lanes asked for a turn on the spot on a fifth
/// of their `Clean`s' ticks (docs/experiments.md, 2026-12-24).
///
/// # Examples
///
/// ```
/// use sweep_behaviour::TurnThroughPriority;
/// use sweep_core::{Arbiter, VelocitySetPoint};
/// let stop_turning_right = VelocitySetPoint::new(0.0, -1.5);
/// let turn_left = VelocitySetPoint::new(0.0, 2.0);
/// let go = VelocitySetPoint::new(0.2, 0.0);
/// let mut arbiter = TurnThroughPriority;
/// // the stop's turn gives way to the strategy's turn on the spot…
/// let d = arbiter.arbitrate(&[Some(stop_turning_right), None, Some(turn_left)]);
/// assert_eq!((d.set_point, d.winner), (turn_left, Some(2)));
/// // …but never to forward motion
/// let d = arbiter.arbitrate(&[Some(stop_turning_right), None, Some(go)]);
/// assert_eq!((d.set_point, d.winner), (stop_turning_right, Some(0)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TurnThroughPriority;

impl Arbiter for TurnThroughPriority {
    fn name(&self) -> &'static str {
        "fixed priority, turns through"
    }

    fn arbitrate(&mut self, opinions: &[Option<VelocitySetPoint>]) -> Decision {
        let decision = FixedPriority.arbitrate(opinions);
        let turns_on_the_spot = |v: &VelocitySetPoint| v.linear == 0.0 && v.angular != 0.0;
        let Some(winner) = decision.winner else {
            return decision;
        };
        if !turns_on_the_spot(&decision.set_point) {
            return decision;
        }
        let next = opinions
            .iter()
            .enumerate()
            .skip(winner + 1)
            .find_map(|(i, o)| o.map(|v| (i, v)));
        match next {
            Some((i, v)) if turns_on_the_spot(&v) => Decision {
                set_point: v,
                winner: Some(i),
            },
            _ => decision,
        }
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

    /// Opinions of which about half turn on the spot.
    fn opinion_or_turn() -> impl Strategy<Value = Option<VelocitySetPoint>> {
        proptest::option::of(prop_oneof![
            (-1.0f64..1.0, -3.0f64..3.0).prop_map(|(v, w)| VelocitySetPoint::new(v, w)),
            (-3.0f64..3.0).prop_map(|w| VelocitySetPoint::new(0.0, w)),
        ])
    }

    proptest! {
        #![proptest_config(ProptestConfig { rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]

        #[test]
        fn turn_through_never_moves_more_than_fixed_priority(
            opinions in proptest::collection::vec(opinion_or_turn(), 0..8)
        ) {
            let fixed = FixedPriority.arbitrate(&opinions);
            let d = TurnThroughPriority.arbitrate(&opinions);
            // the same forward motion, always: only the side of a turn on the spot moves
            prop_assert_eq!(d.set_point.linear, fixed.set_point.linear);
            let fixed_turns = fixed.set_point.linear == 0.0 && fixed.set_point.angular != 0.0;
            if fixed_turns && d.winner != fixed.winner {
                // given away to the next behaviour that speaks, which turns on the spot
                let (w, i) = (fixed.winner.unwrap(), d.winner.unwrap());
                prop_assert!(i > w && opinions[w + 1..i].iter().all(Option::is_none));
                prop_assert_eq!(Some(d.set_point), opinions[i]);
                prop_assert!(d.set_point.angular != 0.0);
            } else {
                prop_assert_eq!(d, fixed);
            }
        }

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
