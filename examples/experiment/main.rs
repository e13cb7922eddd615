//! Experiments that outgrow one machine: a grid of missions (worlds × coverage
//! strategies × planners × seeds, with shared mission options) read from a JSON spec,
//! one JSON line per run, run a shard at a time so a scheduler can spread the shards
//! over many machines; then a merge of the shards' lines into tables with 95 %
//! confidence intervals and SVG plots.
//!
//! ```text
//! cargo run --release --example experiment -- run examples/data/experiment_small.json \
//!     [--shard K/N] [--out FILE] [--quiet] [--count]
//! cargo run --release --example experiment -- merge SHARD... [--dir DIR] [--json]
//! ```
//!
//! Runs are numbered from 0, the seed varying fastest, then the planner, the strategy
//! and the world; `--shard K/N` runs those whose number % N == K − 1 (K from 1 to N, as
//! a Slurm array's task id). A run's line depends only on the spec and its number (its
//! seed), never on the shard or the machine, except for `wall_s`. `merge` reads any
//! shards in any order, refuses a run that appears twice, and prints the Markdown table
//! (`--json`: the summary as JSON); `--dir` also writes `summary.md`, `summary.json`,
//! one `coverage_WORLD.svg` per world and `makespan.svg`. docs/experiments.md has the
//! spec's fields and the Slurm and GNU parallel recipes.

#[path = "../cli/experiment.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "../cli/common.rs"]
mod common;
mod merge;
mod plot;
mod run;
mod spec;

use rayon::prelude::*;
use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

/// Runs the shard's runs of the spec at `path`, writing one line per run to `out`
/// (stdout when `None`), in run order.
fn run_spec(
    path: &Path,
    shard: spec::Shard,
    out: Option<&Path>,
    quiet: bool,
    count: bool,
) -> Result<(), String> {
    let spec = spec::Spec::load(path).map_err(|e| e.to_string())?;
    let total = spec.run_count().unwrap_or(0);
    let mine: Vec<spec::RunId> = spec.runs(shard).collect();
    if count {
        outln!(
            "{total} runs in the spec, {} in shard {}/{}",
            mine.len(),
            shard.k,
            shard.n
        );
        return Ok(());
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let worlds = spec
        .worlds
        .iter()
        .enumerate()
        .map(|(i, w)| run::load_world(w, i, dir))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let mut file = match out {
        Some(p) => Some(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?,
        )),
        None => None,
    };
    let bar = common::progress(mine.len() as u64, quiet, "runs");
    // a few runs per thread at a time: lines come out in order and as they finish
    let chunk = 4 * rayon::current_num_threads().max(1);
    for ids in mine.chunks(chunk) {
        let lines: Vec<Result<String, String>> = ids
            .par_iter()
            .map(|&id| {
                let line = run::run_one(&spec, &worlds[id.world], id)?;
                bar.inc(1);
                serde_json::to_string(&line).map_err(|e| e.to_string())
            })
            .collect();
        for line in lines {
            let line = line?;
            match &mut file {
                Some(f) => writeln!(f, "{line}").map_err(|e| e.to_string())?,
                None => outln!("{line}"),
            }
        }
        if let Some(f) = &mut file {
            f.flush().map_err(|e| e.to_string())?;
        }
    }
    bar.finish_and_clear();
    Ok(())
}

/// Merges the shards and prints or writes the summary.
fn merge_shards(
    shards: &[std::path::PathBuf],
    dir: Option<&Path>,
    json: bool,
) -> Result<(), String> {
    let lines = merge::read_lines(shards).map_err(|e| e.to_string())?;
    let summary = merge::summarise(&lines).map_err(|e| e.to_string())?;
    if json {
        outln!(
            "{}",
            serde_json::to_string(&summary).map_err(|e| e.to_string())?
        );
    } else {
        out!("{}", merge::markdown(&summary));
    }
    if let Some(dir) = dir {
        let files = merge::write_all(dir, &summary)?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = <cli::Args as clap::Parser>::parse();
    let result = match &args.command {
        cli::Command::Run {
            spec,
            shard,
            out,
            quiet,
            count,
        } => run_spec(
            spec,
            shard.unwrap_or(spec::Shard::ALL),
            out.as_deref(),
            *quiet,
            *count,
        ),
        cli::Command::Merge { shards, dir, json } => merge_shards(shards, dir.as_deref(), *json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("experiment: {e}");
            ExitCode::FAILURE
        }
    }
}
