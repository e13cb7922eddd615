//! The paper's scenario (§5.1): three robots starting in S4, S9 and S2 of the paper's
//! office (fig. 8), every sector to clean, the start sectors counted as cleaned
//! (`M_V = X_init`). Prints the office, then the operator sequence of the one-step Nash
//! planner in the notation of the paper's Table 1, the same run for the receding-horizon,
//! optimal and greedy planners, and a comparison table; writes `office.svg`.
//!
//! Doors are drawn open or closed from their probabilities with `--seed` (default 1);
//! every planner meets the same doors.
//!
//! `--weights paper` gives the one-step and receding-horizon planners the paper's own
//! cost weights (`CostWeights::paper()`) instead of ours.
//!
//! Run with `cargo run --release --example office [-- --seed S] [--json] [--weights
//! ours|paper]`; `--help` lists the flags.

#[path = "cli/office.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use std::process::ExitCode;
use sweep::core::{MissionState, NodeId, Planner, Topology};
use sweep::planner::{
    CostWeights, DoorTruth, Greedy, MissionConfig, MissionReport, OneStepNash, Optimal, PaperCost,
    RecedingHorizon, run_mission,
};
use sweep::world::World;

/// The paper's Table 1 takes 12 steps: 12 rows, numbered 1 to 11 with the number 3
/// printed twice.
const PAPER_STEPS: usize = 12;

fn print_world(office: &World) {
    let b = office.bounds();
    outln!(
        "{}: {:.2} x {:.2} m, {} sectors, {} doors, {} corridor links, {} pieces of furniture\n",
        office.world_name(),
        b.width(),
        b.height(),
        office.sector_count(),
        office.door_count(),
        office.links().len(),
        office.furniture().len()
    );
    outln!("Sectors                top-left      bottom-right         c");
    for s in office.sectors() {
        let (tl, br) = (s.rect.top_left(), s.rect.bottom_right());
        outln!(
            "  {:<5} ({:>6.2}, {:>5.2}) ({:>6.2}, {:>5.2})  {:>6.2}",
            s.name,
            tl.x,
            tl.y,
            br.x,
            br.y,
            s.cluttering
        );
    }
    outln!("\nDoors    joins         centre        r      o   adjacency weights");
    for d in office.doors() {
        let [a, c] = d.sectors;
        let (na, nc) = (
            &office.sectors()[a.index()].name,
            &office.sectors()[c.index()].name,
        );
        let node = office
            .find(&d.name)
            .unwrap_or(NodeId::Door(sweep::core::DoorId(0)));
        let w: Vec<String> = office
            .neighbours(node)
            .iter()
            .map(|n| format!("{} {:.2}", office.name(n.node).unwrap_or("?"), n.weight))
            .collect();
        outln!(
            "  {:<7} {:<4}-{:<4} ({:>5.2}, {:>5.2}) {:>5.2} {:>6.2}   {}",
            d.name,
            na,
            nc,
            d.circle.centre.x,
            d.circle.centre.y,
            d.circle.radius,
            d.open_probability,
            w.join(", ")
        );
    }
    outln!("\nShortest-path cost p_min from the start sectors");
    let starts = ["S4", "S9", "S2"];
    outln!("  to          S4       S9       S2");
    for target in office.sector_ids() {
        out!("  {:<5}", office.sectors()[target.index()].name);
        for s in starts {
            let cost = office
                .find(s)
                .and_then(|from| office.shortest_path_cost(from, NodeId::Sector(target)));
            match cost {
                Some(c) => out!(" {c:>8.2}"),
                None => out!(" {:>8}", "-"),
            }
        }
        outln!();
    }
}

fn print_table(office: &World, report: &MissionReport) {
    outln!(
        "\n{} — {:?} in {} steps",
        report.planner,
        report.outcome,
        report.steps
    );
    outln!(
        "  {:>2}  {:<16} {:<16} {:<16}",
        "n",
        "Robot 1",
        "Robot 2",
        "Robot 3"
    );
    for row in &report.trace {
        out!("  {:>2} ", row.step);
        for r in &row.robots {
            let mark = if r.failed { " (closed)" } else { "" };
            out!(" {:<16}", format!("{}{mark}", r.notation));
        }
        outln!();
    }
    let _ = office;
}

fn summary(report: &MissionReport) -> serde_json::Value {
    serde_json::json!({
        "planner": report.planner,
        "outcome": report.outcome,
        "steps": report.steps,
        "energy": report.energy,
        "idle_robot_steps": report.idle_robot_steps,
        "failures": report.failures,
        "unreachable": report.unreachable,
        "operators": report.trace.iter().map(|r| r.robots.iter().map(|x| x.notation.clone()).collect::<Vec<_>>()).collect::<Vec<_>>(),
    })
}

fn main() -> ExitCode {
    let args = <cli::Args as clap::Parser>::parse();
    let office = World::paper_office();
    let doors = DoorTruth::sample(&office, args.seed);
    let state = MissionState::new(office.sector_count(), office.goals(), office.starts(), true);
    let weights = match args.weights {
        cli::Weights::Ours => CostWeights::default(),
        cli::Weights::Paper => CostWeights::paper(),
    };
    let cost = PaperCost::new(weights).expect("valid weights");
    let config = MissionConfig {
        cost,
        ..MissionConfig::default()
    };
    let mut receding = RecedingHorizon::new(1);
    receding.base = OneStepNash::new(cost);
    let mut planners: Vec<(&str, Box<dyn Planner<Error = sweep::planner::Error>>)> = vec![
        ("one_step", Box::new(OneStepNash::new(cost))),
        ("receding", Box::new(receding)),
        ("optimal", Box::new(Optimal::default())),
        ("greedy", Box::new(Greedy)),
    ];
    let mut reports = Vec::new();
    for (key, planner) in &mut planners {
        let mut world = office.clone();
        match run_mission(&mut world, planner, state.clone(), &doors, &config) {
            Ok(r) => reports.push((*key, r)),
            Err(e) => {
                eprintln!("{key}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let steps = |k: &str| {
        reports
            .iter()
            .find(|(key, _)| *key == k)
            .map_or(0, |(_, r)| r.steps)
    };
    if args.json {
        let mut out = serde_json::Map::new();
        out.insert("seed".into(), args.seed.into());
        out.insert("paper_steps".into(), PAPER_STEPS.into());
        out.insert(
            "closed_doors".into(),
            office
                .doors()
                .iter()
                .zip(&doors.open)
                .filter(|(_, open)| !**open)
                .map(|(d, _)| d.name.clone())
                .collect::<Vec<_>>()
                .into(),
        );
        for (key, r) in &reports {
            out.insert((*key).to_owned(), summary(r));
        }
        outln!("{}", serde_json::Value::Object(out));
        return ExitCode::SUCCESS;
    }
    print_world(&office);
    let closed: Vec<&str> = office
        .doors()
        .iter()
        .zip(&doors.open)
        .filter(|(_, open)| !**open)
        .map(|(d, _)| d.name.as_str())
        .collect();
    outln!(
        "\nDoors drawn with seed {}: closed {}",
        args.seed,
        if closed.is_empty() {
            "none".to_owned()
        } else {
            closed.join(", ")
        }
    );
    for (_, r) in &reports {
        print_table(&office, r);
    }
    outln!(
        "\n  {:<46} {:>6} {:>9} {:>6} {:>9}",
        "planner",
        "steps",
        "energy",
        "idle",
        "failures"
    );
    for (_, r) in &reports {
        outln!(
            "  {:<46} {:>6} {:>9.2} {:>6} {:>9}",
            r.planner,
            r.steps,
            r.energy,
            r.idle_robot_steps,
            r.failures
        );
    }
    match std::fs::write("office.svg", office.to_svg()) {
        Ok(()) => outln!("\nwrote office.svg"),
        Err(e) => eprintln!("cannot write office.svg: {e}"),
    }
    outln!(
        "one-step: {} steps; optimal: {} steps; paper: {PAPER_STEPS} steps",
        steps("one_step"),
        steps("optimal")
    );
    ExitCode::SUCCESS
}
