//! The examples' command lines: every one answers `--help`, refuses an unknown flag
//! with exit code 2, and keeps the flags scripts use. The `Args` structs live in
//! `examples/cli/` and are included here by path, so no example is built or run.

#![allow(dead_code, reason = "the included modules hold what the examples use")]

#[macro_use]
#[path = "../examples/cli/common.rs"]
mod common;
#[path = "../examples/cli/coverage_table2.rs"]
mod coverage_table2;
#[path = "../examples/cli/custom_robot.rs"]
mod custom_robot;
#[path = "../examples/cli/experiment.rs"]
mod experiment;
#[path = "../examples/cli/khepera.rs"]
mod khepera;
#[path = "../examples/cli/office.rs"]
mod office;
#[path = "../examples/cli/office_sim.rs"]
mod office_sim;
#[path = "../examples/cli/plan_scaling.rs"]
mod plan_scaling;
#[path = "../examples/cli/pure_scaling.rs"]
mod pure_scaling;
#[path = "../examples/cli/sim_speed.rs"]
mod sim_speed;
#[path = "../examples/cli/world_check.rs"]
mod world_check;
// the experiment's `--shard K/N` parser
#[path = "../examples/experiment/spec.rs"]
mod spec;

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};
use std::io::BufRead as _;
use std::process::{Command, Stdio};

/// `--help` prints help (exit 0) naming every `flags`; an unknown flag exits 2.
fn check<P: Parser + CommandFactory + core::fmt::Debug>(name: &str, flags: &[&str]) {
    P::command().debug_assert();
    let help = P::try_parse_from([name, "--help"]).unwrap_err();
    assert_eq!(help.kind(), ErrorKind::DisplayHelp, "{name}");
    assert_eq!(help.exit_code(), 0);
    let text = help.to_string();
    for flag in flags {
        assert!(text.contains(flag), "{name} --help lacks {flag}:\n{text}");
    }
    let bad = P::try_parse_from([name, "--no-such-flag"]).unwrap_err();
    assert_eq!(bad.kind(), ErrorKind::UnknownArgument, "{name}");
    assert_eq!(bad.exit_code(), 2);
    assert!(bad.to_string().contains("Usage:"), "{name}");
}

#[test]
fn every_example_answers_help_and_refuses_unknown_flags() {
    check::<coverage_table2::Args>(
        "coverage_table2",
        &[
            "--runs",
            "--seconds",
            "--json",
            "--pictures",
            "--starts",
            "--svg",
        ],
    );
    check::<custom_robot::Args>("custom_robot", &["--seed"]);
    check::<experiment::Args>("experiment", &["run", "merge"]);
    for (sub, flags) in [
        (
            "run",
            &["SPEC.json", "--shard", "--out", "--quiet", "--count"][..],
        ),
        ("merge", &["SHARDS", "--dir", "--json"][..]),
    ] {
        let help = experiment::Args::try_parse_from(["experiment", sub, "--help"]).unwrap_err();
        assert_eq!(help.kind(), ErrorKind::DisplayHelp);
        for flag in flags {
            assert!(
                help.to_string().contains(flag),
                "experiment {sub} lacks {flag}"
            );
        }
    }
    check::<khepera::Args>("khepera", &[]);
    check::<office::Args>("office", &["--seed", "--json", "--weights"]);
    check::<office_sim::Cli>(
        "office_sim",
        &[
            "--seed",
            "--json",
            "--khepera",
            "--close",
            "--break",
            "--strategy",
            "--planner",
            "--clean-factor",
            "--perfect-localisation",
            "--max-seconds",
            "--split-area",
            "--no-split",
            "--no-files",
            "--generate",
            "--robots",
            "--map",
            "--start",
        ],
    );
    check::<plan_scaling::Args>("plan_scaling", &["--json"]);
    check::<pure_scaling::Args>("pure_scaling", &["PLAYERS ACTIONS"]);
    check::<sim_speed::Args>("sim_speed", &["--robots", "--seconds", "--seed", "--json"]);
    check::<world_check::Args>("world_check", &["FILE.json", "--deny-warnings"]);
}

#[test]
fn the_flags_scripts_use_still_parse() {
    let a = sim_speed::Args::try_parse_from([
        "sim_speed",
        "--robots",
        "1000",
        "--seconds",
        "10",
        "--json",
        "--seed",
        "3",
    ])
    .unwrap();
    assert_eq!((a.robots, a.seconds, a.seed, a.json), (1000, 10.0, 3, true));
    let a = coverage_table2::Args::try_parse_from([
        "coverage_table2",
        "--runs",
        "5",
        "--seconds",
        "2",
        "--pictures",
        "none",
        "--starts",
        "random",
        "--json",
    ])
    .unwrap();
    assert_eq!((a.runs, a.seconds, a.json), (5, 2.0, true));
    assert_eq!(a.pictures_dir(), None);
    assert_eq!(a.starts, coverage_table2::Starts::Random);
    let a = office_sim::Cli::try_parse_from([
        "office_sim",
        "--close",
        "D2,3@120",
        "--break",
        "1@60",
        "--break",
        "0@0",
        "--strategy",
        "spiral",
        "--no-files",
        "--max-seconds",
        "500",
    ])
    .unwrap();
    assert_eq!(a.closes, vec![("D2,3".to_owned(), 120.0)]);
    assert_eq!(a.breaks, vec![(1, 60.0), (0, 0.0)]);
    assert_eq!(a.strategy.map(common::Strategy::name), Some("spiral"));
    assert!(a.no_files && !a.json);
    // the strategy is systematic lanes unless named; --paper is the paper's random walk
    // and the paper's planner
    let a = office_sim::Cli::try_parse_from(["office_sim", "--paper"]).unwrap();
    assert!(a.paper && a.strategy.is_none() && a.planner.is_none());
    for clash in [
        ["--strategy", "lanes"],
        ["--planner", "time"],
        ["--split-area", "8"],
    ] {
        let e = office_sim::Cli::try_parse_from(["o", "--paper", clash[0], clash[1]]).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::ArgumentConflict);
    }
    let a = office_sim::Cli::try_parse_from(["o", "--planner", "paper", "--clean-factor", "2"])
        .unwrap();
    assert_eq!(
        (a.planner.map(office_sim::PlannerKind::name), a.clean_factor),
        (Some("paper"), Some(2.0))
    );
    assert!(office_sim::Cli::try_parse_from(["o", "--planner", "greedy"]).is_err());
    // sectors are split above an area in m² (0: not split); --no-split turns it off
    let a = office_sim::Cli::try_parse_from(["o", "--split-area", "7.5"]).unwrap();
    assert_eq!((a.split_area, a.no_split), (Some(7.5), false));
    let a = office_sim::Cli::try_parse_from(["o", "--split-area", "0"]).unwrap();
    assert_eq!(a.split_area, Some(0.0));
    let a = office_sim::Cli::try_parse_from(["o", "--no-split"]).unwrap();
    assert!(a.no_split && a.split_area.is_none());
    for bad in [
        "--split-area=-1",
        "--split-area=NaN",
        "--split-area=inf",
        "--split-area=lots",
    ] {
        let e = office_sim::Cli::try_parse_from(["o", bad]).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::ValueValidation, "{bad}");
    }
    let e = office_sim::Cli::try_parse_from(["o", "--split-area", "8", "--no-split"]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::ArgumentConflict);
    let a = pure_scaling::Args::try_parse_from(["pure_scaling", "3", "5", "6", "5"]).unwrap();
    assert_eq!(a.pairs().unwrap(), vec![(3, 5), (6, 5)]);
    let a = experiment::Args::try_parse_from([
        "experiment",
        "run",
        "s.json",
        "--shard",
        "3/8",
        "--out",
        "o.jsonl",
        "--quiet",
    ])
    .unwrap();
    match a.command {
        experiment::Command::Run {
            shard, out, quiet, ..
        } => {
            assert_eq!(shard, Some(spec::Shard { k: 3, n: 8 }));
            assert!(quiet);
            assert_eq!(out, Some(std::path::PathBuf::from("o.jsonl")));
        }
        experiment::Command::Merge { .. } => panic!("not merge"),
    }
    let a = world_check::Args::try_parse_from(["world_check", "w.json"]).unwrap();
    assert_eq!(a.file, std::path::PathBuf::from("w.json"));
}

#[test]
fn hostile_values_are_refused_with_exit_code_2() {
    let refused = |e: clap::Error| {
        assert_eq!(e.exit_code(), 2, "{e}");
        e.kind()
    };
    // beyond the limits that once panicked or asked for terabytes
    for robots in ["18446744073709551615", "0", "1000001", "-1"] {
        let e = sim_speed::Args::try_parse_from(["sim_speed", "--robots", robots]).unwrap_err();
        refused(e);
    }
    for runs in ["18446744073709551615", "100000000000", "1", "10001"] {
        let e = coverage_table2::Args::try_parse_from(["c", "--runs", runs]).unwrap_err();
        refused(e);
    }
    for seconds in ["nan", "inf", "0", "-1", "3601"] {
        let e = coverage_table2::Args::try_parse_from(["c", "--seconds", seconds]).unwrap_err();
        refused(e);
    }
    let e = office_sim::Cli::try_parse_from(["o", "--break", "x@1"]).unwrap_err();
    refused(e);
    let e = office_sim::Cli::try_parse_from(["o", "--close", "D@-1"]).unwrap_err();
    refused(e);
    let e = office_sim::Cli::try_parse_from(["o", "--strategy", "teleport"]).unwrap_err();
    refused(e);
    for seconds in ["0", "1e300", "nan"] {
        let e = office_sim::Cli::try_parse_from(["o", "--max-seconds", seconds]).unwrap_err();
        refused(e);
    }
    for pose in ["1,2", "1,2,3,4", "1,x,0", "1,2,nan", "inf,2,0"] {
        let e =
            office_sim::Cli::try_parse_from(["o", "--map", "m.yaml", "--start", pose]).unwrap_err();
        refused(e);
    }
    // a start pose is for a map
    let e = office_sim::Cli::try_parse_from(["o", "--start", "1,2,0"]).unwrap_err();
    assert_eq!(refused(e), ErrorKind::MissingRequiredArgument);
    let a = office_sim::Cli::try_parse_from([
        "o",
        "--map",
        "m.yaml",
        "--start",
        "1,2,0",
        "--start",
        " 3.5,4,1.5",
    ])
    .unwrap();
    assert_eq!(a.starts.len(), 2);
    assert_eq!(
        (a.starts[1].x, a.starts[1].y, a.starts[1].theta),
        (3.5, 4.0, 1.5)
    );
    // an extra argument, a missing file
    let e = world_check::Args::try_parse_from(["w", "a.json", "extra"]).unwrap_err();
    assert_eq!(refused(e), ErrorKind::UnknownArgument);
    let e = world_check::Args::try_parse_from(["w"]).unwrap_err();
    assert_eq!(refused(e), ErrorKind::MissingRequiredArgument);
    let e = plan_scaling::Args::try_parse_from(["p", "--help-me"]).unwrap_err();
    refused(e);
    let e = pure_scaling::Args::try_parse_from(["p", "0", "5"]).unwrap_err();
    refused(e);
    let a = pure_scaling::Args::try_parse_from(["p", "3", "5", "6"]).unwrap();
    assert!(a.pairs().is_err());
    let e = khepera::Args::try_parse_from(["k", "anything"]).unwrap_err();
    refused(e);
    for shard in ["0/2", "3/2", "1/0", "2", "x/y"] {
        let e =
            experiment::Args::try_parse_from(["e", "run", "s.json", "--shard", shard]).unwrap_err();
        refused(e);
    }
    let e = experiment::Args::try_parse_from(["e", "merge"]).unwrap_err();
    assert_eq!(refused(e), ErrorKind::MissingRequiredArgument);
}

/// The child half of `a_closed_stdout_ends_the_printing_quietly`, run by it in a process
/// of its own (this test binary again): prints with `outln!` until its stdout is closed.
/// Run alone (without the variable) it does nothing.
#[test]
fn broken_pipe_child() {
    if std::env::var_os("SWEEP_BROKEN_PIPE_CHILD").is_none() {
        return;
    }
    for i in 0..10_000_000u32 {
        outln!("line {i}");
    }
    // not reached: the parent closes the pipe long before, and `outln!` exits with 0
    std::process::exit(3);
}

#[test]
fn a_closed_stdout_ends_the_printing_quietly() {
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "broken_pipe_child",
            "--nocapture",
            "--test-threads",
            "1",
        ])
        .env("SWEEP_BROKEN_PIPE_CHILD", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    // the harness's own lines first, then the child's
    while !line.contains("line 1") {
        line.clear();
        assert!(
            reader.read_line(&mut line).unwrap() > 0,
            "the child stopped"
        );
    }
    drop(reader); // `| head -2`
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A built example (`cargo test` builds them; `cargo test --test cli` alone does not)
/// whose stdout is closed before it prints exits 0, without a panic.
#[test]
fn a_built_example_exits_quietly_into_a_closed_pipe() {
    let Some(dir) = std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.parent()?.join("examples")))
    else {
        return;
    };
    let exe = dir.join(format!("world_check{}", std::env::consts::EXE_SUFFIX));
    if !exe.exists() {
        eprintln!(
            "skipped: {} is not built (cargo build --examples)",
            exe.display()
        );
        return;
    }
    let world = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/data/paper_office.json"
    );
    let mut child = Command::new(&exe)
        .arg(world)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // closed before the first line
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
