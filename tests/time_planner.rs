//! The mission's default planner, the time-aware one, runs the paper's office to the end:
//! every reachable sector cleaned and covered, with the door draw of a seed.

use sweep::core::Planner;
use sweep::sim::mission::MissionBuilder;

#[test]
fn the_time_aware_planner_completes_the_office() {
    let mission = MissionBuilder::paper_office()
        .expect("the office")
        .seed(1)
        .build()
        .expect("a valid mission");
    assert_eq!(mission.planner().name(), "time-aware one-step");
    let report = mission.run().expect("a run");
    assert!(
        report.completed,
        "not completed in {} s",
        report.sim_seconds
    );
    for s in report.sectors.iter().filter(|s| s.reachable) {
        assert!(s.cleaned, "{} not cleaned", s.id);
        assert!(s.coverage >= 0.9, "{} covered {:.2}", s.id, s.coverage);
    }
    // Nobody is left idle for long: the work is shared out.
    for (i, r) in report.robots.iter().enumerate() {
        assert!(
            r.idle_s <= 0.25 * report.sim_seconds,
            "robot {i} idle {:.0} of {:.0} s",
            r.idle_s,
            report.sim_seconds
        );
    }
}
