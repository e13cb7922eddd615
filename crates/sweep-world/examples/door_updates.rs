//! The cached shortest-path rows of a generated office brought up to date through a
//! seeded run of door observations, as a large mission makes them: every sector's row
//! computed first (every sector a goal), then doors seen open (five in six) or closed,
//! in a seeded order, with every row read again after each `read_every` observations.
//! Prints the CPU-bound time of the updates per kind of observation.
//!
//! `cargo run --release -p sweep-world --example door_updates -- 6000 300 1 1`
//! (sectors, observations, seed, read every).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use sweep_core::{DoorId, DoorState, NodeId, SectorId, Topology};
use sweep_world::OfficeGenerator;

fn main() {
    let arg = |i: usize, default: u64| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(default)
    };
    let (sectors, changes, seed, read_every) = (
        arg(1, 6000) as usize,
        arg(2, 300) as usize,
        arg(3, 1),
        arg(4, 1) as usize,
    );
    let mut world = OfficeGenerator::new(sectors, seed)
        .generate()
        .expect("an office");
    let read_all = |world: &sweep_world::World| {
        let mut sum = 0.0;
        for s in 0..world.sector_count() {
            let row = world
                .shortest_path_row(NodeId::Sector(SectorId(s as u32)))
                .expect("a row");
            sum += row[0].min(1e9);
        }
        sum
    };
    let start = Instant::now();
    let mut check = read_all(&world);
    println!(
        "{} sectors, {} doors: every sector's row in {:.3} s",
        world.sector_count(),
        world.door_count(),
        start.elapsed().as_secs_f64()
    );
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut open, mut closed, mut reads) = ((0, 0.0), (0, 0.0), 0.0);
    for k in 0..changes {
        let door = DoorId(rng.random_range(0..world.door_count()) as u32);
        let state = if rng.random_range(0..6) == 0 {
            DoorState::Closed
        } else {
            DoorState::Open
        };
        let t = Instant::now();
        world.set_door_state(door, state).expect("a door");
        let dt = t.elapsed().as_secs_f64();
        let tally = if state == DoorState::Closed {
            &mut closed
        } else {
            &mut open
        };
        tally.0 += 1;
        tally.1 += dt;
        if read_every > 0 && (k + 1) % read_every == 0 {
            let t = Instant::now();
            check += read_all(&world);
            reads += t.elapsed().as_secs_f64();
        }
    }
    let ms = |(n, s): (usize, f64)| if n == 0 { 0.0 } else { 1e3 * s / n as f64 };
    println!(
        "seen open: {} in {:.3} s ({:.2} ms each); seen closed: {} in {:.3} s ({:.2} ms each); reads {:.3} s; total {:.3} s (check {check:.3})",
        open.0,
        open.1,
        ms(open),
        closed.0,
        closed.1,
        ms(closed),
        reads,
        open.1 + closed.1 + reads,
    );
}
