//! The paper's office (fig. 8 reconstructed from Table 1): prints its sectors and doors
//! with their attributes, the adjacency of the topological graph, and the shortest-path
//! costs from the team's start sectors S4, S9 and S2 to every sector; writes
//! `office.svg`.
//!
//! Run with `cargo run --release --example office`.

use sweep::prelude::*;
use sweep::world::World;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let office = World::paper_office();
    let bounds = office.bounds();
    println!(
        "{}: {:.2} x {:.2} m, {} sectors, {} doors, {} corridor links, {} pieces of furniture\n",
        office.world_name(),
        bounds.width(),
        bounds.height(),
        office.sector_count(),
        office.door_count(),
        office.links().len(),
        office.furniture().len()
    );

    println!("Sectors");
    println!(
        "  {:<5} {:>16} {:>16} {:>14} {:>6}",
        "id", "top-left", "bottom-right", "centre", "c"
    );
    for s in office.sectors() {
        let (tl, br) = (s.rect.top_left(), s.rect.bottom_right());
        println!(
            "  {:<5} ({:>6.2}, {:>5.2}) ({:>6.2}, {:>5.2}) ({:>5.2}, {:>5.2}) {:>6.2}",
            s.name, tl.x, tl.y, br.x, br.y, s.centre.x, s.centre.y, s.cluttering
        );
    }

    println!("\nDoors");
    println!(
        "  {:<7} {:<10} {:>14} {:>6} {:>6}",
        "id", "joins", "centre", "r", "o"
    );
    for d in office.doors() {
        let [a, b] = d.sectors;
        let joins = format!(
            "{}-{}",
            office.sectors()[a.index()].name,
            office.sectors()[b.index()].name
        );
        println!(
            "  {:<7} {:<10} ({:>5.2}, {:>5.2}) {:>6.2} {:>6.2}",
            d.name,
            joins,
            d.circle.centre.x,
            d.circle.centre.y,
            d.circle.radius,
            d.open_probability
        );
    }

    println!("\nAdjacency (usable edges and their weights)");
    for node in office
        .sector_ids()
        .map(NodeId::Sector)
        .chain(office.door_ids().map(NodeId::Door))
    {
        let name = office.name(node).unwrap_or("?");
        let list: Vec<String> = office
            .neighbours(node)
            .iter()
            .map(|n| format!("{} {:.2}", office.name(n.node).unwrap_or("?"), n.weight))
            .collect();
        println!("  {name:<7} -> {}", list.join(", "));
    }

    println!("\nShortest-path cost p_min from the start sectors");
    let starts = ["S4", "S9", "S2"];
    print!("  {:<5}", "to");
    for s in starts {
        print!(" {s:>8}");
    }
    println!();
    for target in office.sector_ids() {
        print!("  {:<5}", office.sectors()[target.index()].name);
        for s in starts {
            let from = office.find(s).ok_or("start sector missing")?;
            match office.shortest_path_cost(from, NodeId::Sector(target)) {
                Some(c) => print!(" {c:>8.2}"),
                None => print!(" {:>8}", "-"),
            }
        }
        println!();
    }
    let s4 = office.find("S4").ok_or("S4 missing")?;
    let s9 = office.find("S9").ok_or("S9 missing")?;
    let path: Vec<&str> = office
        .shortest_path(s4, s9)
        .unwrap_or_default()
        .into_iter()
        .map(|n| office.name(n).unwrap_or("?"))
        .collect();
    println!("\nA cheapest path S4 -> S9: {}", path.join(" -> "));

    std::fs::write("office.svg", office.to_svg())?;
    println!("wrote office.svg");
    Ok(())
}
