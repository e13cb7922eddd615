//! The paper's office with its rooms split in halves (`SplitSectors`): the whole hybrid
//! system (time-aware planner, lanes for `Clean`, three vacuums) completes, every half
//! is covered, and robots move between the halves of a room with `GoTo`.

use sweep::core::{CoverageStrategy, Operator, Topology};
use sweep::coverage::{Lanes, LanesParams};
use sweep::planner::{TimeAware, TimeCost};
use sweep::sim::hybrid::{HybridConfig, Outcome, run_hybrid_split};
use sweep::sim::mission::{LANES_CLEAN_FACTOR, paper_office_starts};
use sweep::sim::{SplitParams, SplitSectors};
use sweep::world::World;

fn lanes(_: usize) -> Box<dyn CoverageStrategy> {
    Box::new(Lanes::new(LanesParams::at_speed(0.25)).expect("valid lanes"))
}

#[test]
fn the_split_office_is_cleaned_part_by_part() {
    let world = World::paper_office();
    let split = SplitSectors::new(world.clone(), SplitParams::default()).expect("a split");
    assert_eq!(split.sector_count(), 20);
    let config = HybridConfig {
        seed: 1,
        cleaning_speed: Some(0.25),
        frame_every: 0.0,
        ..HybridConfig::default()
    };
    let starts = paper_office_starts(&world, config.robot.radius).expect("free starts");
    let mut cost = TimeCost::new(2.0 * config.robot.radius, 0.25, 0.25).expect("rates");
    cost.clean_factor = LANES_CLEAN_FACTOR;
    let mut planner = TimeAware::new(cost);
    let report =
        run_hybrid_split(&split, &mut planner, &starts, &lanes, &[], &config).expect("a run");
    assert!(
        report.completed,
        "not completed in {} s",
        report.sim_seconds
    );
    assert_eq!(report.sectors.len(), 20);
    for s in report.sectors.iter().filter(|s| s.reachable) {
        assert!(s.cleaned, "{} not cleaned", s.id);
        assert!(
            s.coverage >= 0.9,
            "{} covered {:.1} %",
            s.id,
            100.0 * s.coverage
        );
    }
    // the halves of one room are joined by GoTo, and every GoTo between them arrives
    let halves =
        |a, b| split.sector_of(a).is_some() && split.sector_of(a) == split.sector_of(b) && a != b;
    let goes: Vec<_> = report
        .operators
        .iter()
        .filter(|o| matches!(o.operator, Operator::GoTo(a, b) if halves(a, b)))
        .collect();
    assert!(!goes.is_empty(), "no GoTo between the halves of a room");
    assert!(
        goes.iter().all(|o| o.outcome == Outcome::Succeeded),
        "a GoTo between halves failed"
    );
}
