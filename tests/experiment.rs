//! The `experiment` example's grid, shards and merge: running a spec in shards and
//! merging the shards' lines gives what running it whole gives. The example's modules
//! are included by path, so the test calls them directly.

#![allow(dead_code, reason = "the included modules hold what the example uses")]

#[macro_use]
#[path = "../examples/cli/common.rs"]
mod common;
#[path = "../examples/experiment/merge.rs"]
mod merge;
#[path = "../examples/experiment/plot.rs"]
mod plot;
#[path = "../examples/experiment/run.rs"]
mod run;
#[path = "../examples/experiment/spec.rs"]
mod spec;

use run::RunLine;
use spec::{Shard, Spec, SpecError};
use std::path::{Path, PathBuf};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data")
}

/// Two planners × two seeds in the two-room world, two minutes each.
fn tiny() -> Spec {
    let text = r#"{
        "worlds": [{ "kind": "world", "path": "two_rooms.json", "name": "two rooms" }],
        "strategies": ["random"],
        "planners": ["one_step", "greedy"],
        "seeds": { "first": 5, "count": 2 },
        "mission": { "max_seconds": 120, "sample_every": 15 }
    }"#;
    Spec::from_json(text, Path::new("tiny.json")).unwrap()
}

/// The shard's lines as the example writes them.
fn run_shard(spec: &Spec, worlds: &[run::Loaded], shard: Shard) -> String {
    let mut out = String::new();
    for id in spec.runs(shard) {
        let line = run::run_one(spec, &worlds[id.world], id).unwrap();
        out.push_str(&serde_json::to_string(&line).unwrap());
        out.push('\n');
    }
    out
}

fn without_wall_time(mut lines: Vec<RunLine>) -> Vec<RunLine> {
    for l in &mut lines {
        l.wall_s = 0.0;
    }
    lines
}

#[test]
fn sharded_and_merged_equals_unsharded() {
    let spec = tiny();
    let worlds: Vec<run::Loaded> = spec
        .worlds
        .iter()
        .enumerate()
        .map(|(i, w)| run::load_world(w, i, &data()).unwrap())
        .collect();
    let dir = std::env::temp_dir().join(format!("sweep-experiment-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let whole = dir.join("whole.jsonl");
    std::fs::write(&whole, run_shard(&spec, &worlds, Shard::ALL)).unwrap();
    // three shards for four runs; read back in another order
    let mut shards = Vec::new();
    for k in [3, 1, 2] {
        let path = dir.join(format!("shard{k}.jsonl"));
        std::fs::write(&path, run_shard(&spec, &worlds, Shard { k, n: 3 })).unwrap();
        shards.push(path);
    }
    let a = merge::read_lines(&[whole]).unwrap();
    let b = merge::read_lines(&shards).unwrap();
    assert_eq!(a.len(), 4);
    assert_eq!(
        a.iter().map(|l| l.index).collect::<Vec<_>>(),
        vec![0, 1, 2, 3]
    );
    assert_eq!(without_wall_time(a.clone()), without_wall_time(b.clone()));
    let (sa, sb) = (merge::summarise(&a).unwrap(), merge::summarise(&b).unwrap());
    assert_eq!(sa, sb);
    assert_eq!(merge::markdown(&sa), merge::markdown(&sb));
    assert_eq!(merge::coverage_plots(&sa), merge::coverage_plots(&sb));
    assert_eq!(merge::makespan_plot(&sa), merge::makespan_plot(&sb));
    // the summary is of these runs: two configurations of two seeds, sampled from 0
    assert_eq!(sa.runs, 4);
    assert_eq!(sa.configs.len(), 2);
    for c in &sa.configs {
        assert_eq!(c.n, 2);
        assert_eq!(c.coverage_curve.mean[0], 0.0);
        assert!(c.coverage_curve.mean.len() <= 120 / 15 + 1);
        assert!(c.coverage.mean > 0.0 && c.coverage.mean <= 1.0);
    }
    assert!(sa.configs[0].coverage_curve.mean.last() > Some(&0.05));
    // a shard merged twice is refused, naming the run
    let twice = merge::read_lines(&[shards[0].clone(), shards[0].clone()]).unwrap_err();
    assert!(
        matches!(twice, merge::MergeError::Duplicate { .. }),
        "{twice}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shards_partition_the_runs() {
    let spec = tiny();
    for n in 1..=6 {
        let mut seen: Vec<u64> = (1..=n)
            .flat_map(|k| spec.runs(Shard { k, n }).map(|r| r.index))
            .collect();
        seen.sort_unstable();
        assert_eq!(seen, vec![0, 1, 2, 3], "N = {n}");
    }
    // the seed varies fastest, then the planner
    let ids: Vec<_> = spec
        .runs(Shard::ALL)
        .map(|r| (r.planner.name(), r.seed))
        .collect();
    assert_eq!(
        ids,
        vec![
            ("one_step", 5),
            ("one_step", 6),
            ("greedy", 5),
            ("greedy", 6)
        ]
    );
    for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/2"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
}

#[test]
fn spec_errors_name_the_field() {
    let field = |text: &str| match Spec::from_json(text, Path::new("s.json")) {
        Err(SpecError::Field { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    let base = |worlds: &str, mission: &str| {
        format!(
            r#"{{"worlds": [{worlds}], "strategies": ["random"], "planners": ["greedy"],
                "seeds": {{"count": 3}}, "mission": {{{mission}}}}}"#
        )
    };
    let office = r#"{"kind": "office"}"#;
    assert_eq!(field(&base(r#"{"kind": "map"}"#, "")), "worlds[0].path");
    assert_eq!(
        field(&base(r#"{"kind": "generated", "sectors": 0}"#, "")),
        "worlds[0].sectors"
    );
    assert_eq!(
        field(&base(&format!("{office}, {office}"), "")),
        "worlds[1].name"
    );
    assert_eq!(
        field(&base(office, r#""max_seconds": -1"#)),
        "mission.max_seconds"
    );
    assert_eq!(
        field(&base(office, r#""max_seconds": 1e6, "sample_every": 1"#)),
        "mission.sample_every"
    );
    assert_eq!(field(&base(office, r#""robots": 0"#)), "mission.robots");
    assert_eq!(field(&base("", "")), "worlds");
    let parse = Spec::from_json(&base(office, r#""robot": "tank""#), Path::new("s.json"));
    let message = parse.unwrap_err().to_string();
    assert!(
        message.contains("s.json") && message.contains("tank"),
        "{message}"
    );
    // a missing world file names the field and the file
    let spec = Spec::from_json(
        &base(r#"{"kind": "world", "path": "no_such.json"}"#, ""),
        Path::new("s.json"),
    )
    .unwrap();
    let e = run::load_world(&spec.worlds[0], 0, &data()).unwrap_err();
    assert!(e.to_string().contains("worlds[0].path") && e.to_string().contains("no_such.json"));
}

#[test]
fn every_kind_of_world_runs() {
    // a ROS map_server map written from the library's floor-plan generator
    let dir = std::env::temp_dir().join(format!("sweep-experiment-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = sweep::map::FloorPlanGenerator::new(7).generate().unwrap();
    sweep::map::save_ros_map(&plan.plain, dir.join("plan.yaml")).unwrap();
    let text = r#"{
        "worlds": [
            { "kind": "map", "path": "plan.yaml", "segmenter": "voronoi" },
            { "kind": "generated", "sectors": 4, "seed": 2 },
            { "kind": "office" }
        ],
        "strategies": ["random"],
        "planners": ["greedy"],
        "seeds": { "count": 1 },
        "mission": { "max_seconds": 20, "sample_every": 10, "robots": 2 }
    }"#;
    let spec = Spec::from_json(text, &dir.join("spec.json")).unwrap();
    let names: Vec<String> = spec.worlds.iter().map(spec::WorldEntry::label).collect();
    assert_eq!(names, ["plan", "generated 4 sectors, seed 2", "office"]);
    for id in spec.runs(Shard::ALL) {
        let world = run::load_world(&spec.worlds[id.world], id.world, &dir).unwrap();
        let line = run::run_one(&spec, &world, id).unwrap();
        assert_eq!(line.world, names[id.world]);
        assert_eq!(line.robots, 2);
        assert!(
            !line.completed && line.makespan_s.is_none(),
            "20 s is too short"
        );
        assert_eq!(line.sim_seconds, 20.0);
        assert_eq!(line.coverage_samples.len(), 3, "at 0, 10 and 20 s");
        assert_eq!(line.coverage_samples[2], line.coverage);
        assert!(
            line.coverage > 0.0,
            "{}: the robots swept nothing",
            line.world
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
