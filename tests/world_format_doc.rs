//! The complete example of docs/world-format.md is a valid world and means what the
//! document says.

use sweep::prelude::*;
use sweep::world::World;

fn doc_example() -> String {
    let doc = include_str!("../docs/world-format.md");
    let start = doc.find("```json").expect("the doc has a json block") + "```json".len();
    let end = start + doc[start..].find("```").expect("the block ends");
    doc[start..end].to_owned()
}

#[test]
fn the_documented_example_is_a_valid_world() {
    let world = World::from_json(&doc_example()).unwrap();
    assert_eq!((world.sector_count(), world.door_count()), (4, 3));
    assert_eq!(world.links().len(), 1);
    assert_eq!(world.furniture().len(), 3);
    assert_eq!(world.starts().len(), 2);
    // B's explicit centre is used; A's defaults to the rectangle's.
    assert_eq!(world.sectors()[1].centre, Point2::new(6.0, 5.5));
    assert_eq!(world.sectors()[0].centre, Point2::new(2.0, 5.0));
    // The almost-closed door between the rooms makes A -> B go round by the corridor.
    let path = world
        .shortest_path(world.find("A").unwrap(), world.find("B").unwrap())
        .unwrap();
    assert!(path.contains(&world.find("C1").unwrap()));
}
