//! Checks a world file: prints a one-line summary of a valid world and exits 0, or the
//! validation error (naming the offending object) and exits 1. Never panics, whatever
//! the file holds.
//!
//! Run with `cargo run --example world_check -- examples/data/paper_office.json`.

use std::process::ExitCode;
use sweep::prelude::*;
use sweep::world::World;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: world_check FILE.json");
        return ExitCode::from(2);
    };
    match World::load(&path) {
        Ok(world) => {
            let b = world.bounds();
            println!(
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
            ExitCode::SUCCESS
        }
        Err(e) => {
            println!("{path}: invalid: {e}");
            ExitCode::FAILURE
        }
    }
}
