//! Checks a world file: prints a one-line summary of a valid world and exits 0, or the
//! validation error (naming the offending object) and exits 1. Never panics, whatever
//! the file holds. A valid world's warnings (`World::lint`: furniture blocking a door
//! or filling a goal sector, goals only blocked doors lead to) follow the summary, one
//! `warning:` line each; `--deny-warnings` makes them exit 1 too.
//!
//! Run with `cargo run --example world_check -- examples/data/paper_office.json`;
//! `--help` lists the flags.

#[path = "cli/world_check.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use clap::Parser;
use std::process::ExitCode;
use sweep::prelude::*;
use sweep::world::World;

fn main() -> ExitCode {
    let args = cli::Args::parse();
    let path = args.file.display();
    match World::load(&args.file) {
        Ok(world) => {
            let b = world.bounds();
            outln!(
                "{path}: ok: {:?}, {} sectors, {} doors, {} links, {} furniture, {} goals, {:.2} x {:.2} m",
                world.world_name(),
                world.sector_count(),
                world.door_count(),
                world.links().len(),
                world.furniture().len(),
                world.goals().len(),
                b.width(),
                b.height()
            );
            let warnings = world.lint();
            for w in &warnings {
                outln!("{path}: warning: {w}");
            }
            if args.deny_warnings && !warnings.is_empty() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(e) => {
            outln!("{path}: invalid: {e}");
            ExitCode::FAILURE
        }
    }
}
