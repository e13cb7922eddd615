//! Cross-crate tests of the world model: the paper's office, geometry queries against
//! analytic answers, one test per validation fault, and properties of generated offices.

mod common;

use approx::assert_relative_eq;
use proptest::prelude::*;
use sweep::prelude::*;
use sweep::world::{Error, OfficeGenerator, World, WorldSpec};

fn office_spec() -> WorldSpec {
    World::paper_office().to_spec()
}

// ---------------------------------------------------------------- the paper's office

#[test]
fn paper_office_has_the_papers_shape() {
    let office = World::paper_office();
    assert_eq!(office.sector_count(), 12);
    assert_eq!(office.door_count(), 13);
    let b = office.bounds();
    assert_eq!((b.min.x, b.min.y, b.max.x, b.max.y), (0.0, 0.0, 15.0, 10.0));
    assert_eq!(office.goals().len(), 12);
    let starts: Vec<&str> = office
        .starts()
        .iter()
        .map(|s| office.sectors()[s.index()].name.as_str())
        .collect();
    assert_eq!(starts, ["S4", "S9", "S2"]);
    for name in [
        "D1,2_1", "D1,2_2", "D2,3", "D3,4", "D3,6", "D1,8", "D4,5", "D8,9", "D9,10", "D10,11",
        "D11,12", "D7,10", "D5,12",
    ] {
        assert!(office.door_id(name).is_some(), "door {name} missing");
    }
}

#[test]
fn every_sector_of_the_office_is_reachable_from_every_start() {
    let office = World::paper_office();
    for &start in office.starts() {
        for s in office.sector_ids() {
            assert!(office.shortest_path_cost(start.into(), s.into()).is_some());
        }
    }
}

#[test]
fn the_almost_closed_door_weighs_far_more_than_an_ordinary_one() {
    let office = World::paper_office();
    let s3 = office.find("S3").unwrap();
    let heavy = office
        .edge_weight(s3, office.find("D3,6").unwrap())
        .unwrap();
    let ordinary = office
        .edge_weight(s3, office.find("D3,4").unwrap())
        .unwrap();
    assert!(heavy > 25.0 * ordinary, "{heavy} vs {ordinary}");
    // And the planner would go round it: S3 -> S6 does not use D3,6.
    let path = office
        .shortest_path(s3, office.find("S6").unwrap())
        .unwrap();
    assert!(!path.contains(&office.find("D3,6").unwrap()));
}

#[test]
fn shipped_json_is_the_embedded_office() {
    let text = include_str!("../examples/data/paper_office.json");
    assert_eq!(World::from_json(text).unwrap(), World::paper_office());
}

#[test]
#[ignore = "writes examples/data/paper_office.json; run by hand after changing the office"]
fn write_paper_office_json() {
    World::paper_office()
        .save(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/data/paper_office.json"
        ))
        .unwrap();
}

#[test]
fn closing_a_door_changes_paths_and_blocks_the_opening() {
    let mut office = World::paper_office();
    let d78 = office.door_id("D7,10").unwrap();
    let s7 = office.find("S7").unwrap();
    let s10 = office.find("S10").unwrap();
    let before = office.shortest_path_cost(s7, s10).unwrap();
    let door = office.door(d78).unwrap();
    // Open: a ray across the opening passes into S10.
    let across = office.cast_ray(
        door.circle.centre + Vector2::new(0.0, 0.5),
        -Vector2::y(),
        1.0,
    );
    assert!(across.is_none());
    office.set_door_state(d78, DoorState::Closed).unwrap();
    assert!(office.edge_weight(s7, d78.into()).is_none());
    let after = office.shortest_path_cost(s7, s10).unwrap();
    assert!(after > before);
    let hit = office
        .cast_ray(
            door.circle.centre + Vector2::new(0.0, 0.5),
            -Vector2::y(),
            1.0,
        )
        .unwrap();
    assert_eq!(hit.surface, Surface::ClosedDoor(d78));
    assert_relative_eq!(hit.distance, 0.5, epsilon = 1e-9);
    office.set_door_state(d78, DoorState::Unknown).unwrap();
    assert_relative_eq!(office.shortest_path_cost(s7, s10).unwrap(), before);
}

// ------------------------------------------------------------------------ geometry

#[test]
fn a_ray_hits_a_known_wall_at_the_analytic_distance() {
    let office = World::paper_office();
    // From (1, 4.5) in corridor part S8, 30 degrees above -x: the west wall x = 0 is
    // 1 / cos 30° away, at y = 4.5 + tan 30° (inside the corridor, y < 6).
    let angle = std::f64::consts::PI - std::f64::consts::FRAC_PI_6;
    let hit = office
        .cast_ray(
            Point2::new(1.0, 4.5),
            Vector2::new(angle.cos(), angle.sin()),
            10.0,
        )
        .unwrap();
    assert_eq!(hit.surface, Surface::Wall);
    assert_relative_eq!(
        hit.distance,
        1.0 / (std::f64::consts::FRAC_PI_6).cos(),
        epsilon = 1e-9
    );
    assert_relative_eq!(hit.point.x, 0.0, epsilon = 1e-9);
    assert_relative_eq!(
        hit.point.y,
        4.5 + (std::f64::consts::FRAC_PI_6).tan(),
        epsilon = 1e-9
    );
    assert_relative_eq!(hit.normal.x, 1.0, epsilon = 1e-9);
    assert_relative_eq!(hit.reflectivity, office.wall_reflectivity());
    // Out of range: nothing.
    assert!(
        office
            .cast_ray(Point2::new(2.0, 5.0), -Vector2::x(), 1.9)
            .is_none()
    );
}

#[test]
fn rays_see_furniture_with_its_reflectivity() {
    let office = World::paper_office();
    let cabinet = office.furniture_id("black cabinet S10").unwrap();
    // The cabinet spans x in [4.0, 5.2], y in [0.3, 0.9]; look down at it from y = 2.
    let hit = office
        .cast_ray(Point2::new(4.6, 2.0), -Vector2::y(), 5.0)
        .unwrap();
    assert_eq!(hit.surface, Surface::Furniture(cabinet));
    assert_relative_eq!(hit.distance, 1.1, epsilon = 1e-9);
    assert_relative_eq!(hit.reflectivity, 0.05);
}

#[test]
fn rays_pass_through_open_doors_and_corridor_joins() {
    let office = World::paper_office();
    // Along the corridor from x = 0.5 to the east wall: the joins S8|S7|S6|S5 are open.
    let hit = office
        .cast_ray(Point2::new(0.5, 4.5), Vector2::x(), 100.0)
        .unwrap();
    assert_relative_eq!(hit.point.x, 15.0, epsilon = 1e-9);
    // Up through D1,8 (centre x = 1.875 on y = 6) into S1, to the desk's underside
    // (y = 8.9).
    let hit = office
        .cast_ray(Point2::new(1.875, 5.0), Vector2::y(), 100.0)
        .unwrap();
    assert_relative_eq!(hit.point.y, 8.9, epsilon = 1e-9);
}

#[test]
fn a_disc_overlapping_a_wall_is_never_free() {
    let office = World::paper_office();
    let radius = 0.17;
    for k in 0..200 {
        // Centres within a radius of the wall x = 11.25 between S11 and S12 (y in
        // [0, 4]), away from door D11,12 (y in [1.55, 2.45]) and from furniture.
        let y = 0.2 + 0.006 * f64::from(k);
        if (1.3..=2.7).contains(&y) {
            continue;
        }
        let x = 11.25 - radius + 2.0 * radius * (f64::from(k % 17) + 0.5) / 17.0;
        let contact = office.disc_contact(Point2::new(x, y), radius);
        assert!(contact.is_some(), "disc at ({x}, {y}) reported free");
        assert!(!office.disc_is_free(Point2::new(x, y), radius));
        let c = contact.unwrap();
        assert_relative_eq!(c.depth, radius - (x - 11.25).abs(), epsilon = 1e-9);
    }
    // A disc in the middle of a room is free.
    assert!(office.disc_is_free(Point2::new(2.0, 2.0), radius));
}

#[test]
fn a_swept_disc_stops_at_the_wall() {
    let office = World::paper_office();
    let hit = office
        .cast_disc(DiscCast {
            centre: Point2::new(2.0, 2.0),
            radius: 0.17,
            direction: -Vector2::x(),
            max_distance: 10.0,
        })
        .unwrap();
    assert_relative_eq!(hit.distance, 2.0 - 0.17, epsilon = 1e-6);
    assert_eq!(hit.surface, Surface::Wall);
    assert_relative_eq!(hit.normal.x, 1.0, epsilon = 1e-6);
    // Moving away from a touching wall is free; moving into it stops at once.
    let touching = Point2::new(0.17, 2.0);
    assert!(
        office
            .cast_disc(DiscCast {
                centre: touching,
                radius: 0.17,
                direction: Vector2::x(),
                max_distance: 0.5
            })
            .is_none()
    );
    let into = office
        .cast_disc(DiscCast {
            centre: touching,
            radius: 0.17,
            direction: -Vector2::x(),
            max_distance: 0.5,
        })
        .unwrap();
    assert!(into.distance.abs() < 1e-9);
}

#[test]
fn non_finite_queries_are_none_not_panics() {
    let office = World::paper_office();
    assert!(
        office
            .cast_ray(Point2::new(f64::NAN, 1.0), Vector2::x(), 1.0)
            .is_none()
    );
    assert!(
        office
            .cast_ray(Point2::new(1.0, 1.0), Vector2::zeros(), 1.0)
            .is_none()
    );
    assert!(
        office
            .disc_contact(Point2::new(1.0, 1.0), f64::INFINITY)
            .is_none()
    );
    assert!(
        office
            .cast_disc(DiscCast {
                centre: Point2::new(1.0, 1.0),
                radius: 0.1,
                direction: Vector2::x(),
                max_distance: f64::NAN
            })
            .is_none()
    );
    assert!(office.sector_at(Point2::new(f64::NAN, 0.0)).is_none());
}

#[test]
fn sector_at_finds_the_containing_sector() {
    let office = World::paper_office();
    assert_eq!(
        office.sector_at(Point2::new(13.0, 1.0)),
        office.sector_id("S12")
    );
    assert_eq!(
        office.sector_at(Point2::new(8.0, 5.0)),
        office.sector_id("S6")
    );
    assert_eq!(office.sector_at(Point2::new(16.0, 5.0)), None);
}

// ---------------------------------------------------------------------- validation

fn fails(spec: &WorldSpec) -> Error {
    World::from_spec(spec).expect_err("the spec should be refused")
}

#[test]
fn duplicate_ids_are_named() {
    let mut spec = office_spec();
    spec.doors[3].id = "S5".into();
    assert_eq!(fails(&spec), Error::DuplicateId { id: "S5".into() });
}

#[test]
fn dangling_ids_are_named() {
    let mut spec = office_spec();
    spec.doors[2].sectors[1] = "S99".into();
    assert!(
        matches!(fails(&spec), Error::UnknownId { object, id, .. } if object == "D2,3" && id == "S99")
    );
    let mut spec = office_spec();
    spec.links[1][0] = "nowhere".into();
    assert!(
        matches!(fails(&spec), Error::UnknownId { object, id, .. } if object == "links[1]" && id == "nowhere")
    );
    let mut spec = office_spec();
    spec.goals = Some(vec!["S1".into(), "S13".into()]);
    assert!(matches!(fails(&spec), Error::UnknownId { id, .. } if id == "S13"));
}

#[test]
fn a_door_between_non_adjacent_sectors_is_refused() {
    let mut spec = office_spec();
    let d = spec.doors.iter_mut().find(|d| d.id == "D2,3").unwrap();
    d.sectors = ["S2".into(), "S4".into()];
    assert_eq!(
        fails(&spec),
        Error::DoorNotOnSharedWall {
            door: "D2,3".into(),
            a: "S2".into(),
            b: "S4".into()
        }
    );
}

#[test]
fn a_door_off_its_wall_is_refused() {
    let mut spec = office_spec();
    let d = spec.doors.iter_mut().find(|d| d.id == "D9,10").unwrap();
    d.centre[0] += 0.3;
    assert!(matches!(fails(&spec), Error::DoorNotOnSharedWall { door, .. } if door == "D9,10"));
    // An opening that runs past the end of the shared wall.
    let mut spec = office_spec();
    let d = spec.doors.iter_mut().find(|d| d.id == "D9,10").unwrap();
    d.centre[1] = 3.8;
    assert!(matches!(fails(&spec), Error::DoorNotOnSharedWall { door, .. } if door == "D9,10"));
}

#[test]
fn door_door_edges_are_refused() {
    let mut spec = office_spec();
    spec.links.push(["D1,8".into(), "D8,9".into()]);
    assert!(
        matches!(fails(&spec), Error::DoorDoorEdge { door, other, .. } if door == "D1,8" && other == "D8,9")
    );
    let mut spec = office_spec();
    spec.doors[0].sectors[1] = "D2,3".into();
    assert!(
        matches!(fails(&spec), Error::DoorDoorEdge { door, other, .. } if door == "D1,2_1" && other == "D2,3")
    );
    let mut spec = office_spec();
    spec.links.push(["S3".into(), "D2,3".into()]);
    assert!(matches!(fails(&spec), Error::LinkToDoor { door, .. } if door == "D2,3"));
}

#[test]
fn probabilities_outside_the_unit_interval_are_refused() {
    for value in [-0.1, 1.5, f64::NAN] {
        let mut spec = office_spec();
        spec.doors[4].open_probability = value;
        assert!(
            matches!(fails(&spec), Error::ProbabilityOutOfRange { door, .. } if door == "D3,6"),
            "{value}"
        );
    }
}

#[test]
fn nan_infinite_and_negative_sizes_are_refused() {
    type Mutation = Box<dyn Fn(&mut WorldSpec)>;
    let cases: Vec<(Mutation, &str)> = vec![
        (Box::new(|s| s.sectors[0].top_left[0] = f64::NAN), "S1"),
        (
            Box::new(|s| s.sectors[1].bottom_right[1] = f64::INFINITY),
            "S2",
        ),
        (
            Box::new(|s| s.sectors[2].bottom_right[0] = s.sectors[2].top_left[0] - 1.0),
            "S3",
        ),
        (Box::new(|s| s.sectors[3].cluttering = -0.5), "S4"),
        (Box::new(|s| s.doors[0].radius = -0.45), "D1,2_1"),
        (Box::new(|s| s.doors[1].radius = f64::NAN), "D1,2_2"),
        (Box::new(|s| s.sectors[5].top_left[1] = 1e300), "S6"),
    ];
    for (mutate, object_name) in cases {
        let mut spec = office_spec();
        mutate(&mut spec);
        match fails(&spec) {
            Error::InvalidNumber { object, .. } => assert_eq!(object, object_name),
            other => panic!("expected InvalidNumber for {object_name}, got {other}"),
        }
    }
}

#[test]
fn overlapping_sectors_are_refused() {
    let mut spec = office_spec();
    // S2 grows into S3.
    spec.sectors[1].bottom_right[0] = 8.0;
    assert_eq!(
        fails(&spec),
        Error::OverlappingSectors {
            a: "S2".into(),
            b: "S3".into()
        }
    );
}

#[test]
fn furniture_outside_every_sector_is_refused() {
    let mut spec = office_spec();
    spec.furniture[0].shape = sweep::world::ShapeSpec::Circle {
        centre: [-1.0, 5.0],
        radius: 0.3,
    };
    assert_eq!(
        fails(&spec),
        Error::FurnitureOutsideSectors {
            furniture: "desk S1".into()
        }
    );
    // Partly outside.
    let mut spec = office_spec();
    spec.furniture[0].shape = sweep::world::ShapeSpec::Rectangle {
        top_left: [14.5, 3.0],
        bottom_right: [15.5, 2.0],
    };
    assert_eq!(
        fails(&spec),
        Error::FurnitureOutsideSectors {
            furniture: "desk S1".into()
        }
    );
}

#[test]
fn non_convex_polygons_are_refused() {
    let mut spec = office_spec();
    spec.furniture[5].shape = sweep::world::ShapeSpec::ConvexPolygon {
        points: vec![[8.0, 3.0], [9.0, 3.0], [8.5, 3.2], [9.0, 3.5], [8.0, 3.5]],
    };
    assert_eq!(
        fails(&spec),
        Error::NonConvexPolygon {
            furniture: "printer S11".into()
        }
    );
}

#[test]
fn reflectivity_outside_the_unit_interval_is_refused() {
    let mut spec = office_spec();
    spec.furniture[2].reflectivity = 1.2;
    assert!(
        matches!(fails(&spec), Error::ReflectivityOutOfRange { object, .. } if object == "bookcase S3")
    );
}

#[test]
fn unreachable_goal_sectors_are_refused() {
    let mut spec = office_spec();
    // S11's only doors are D10,11 and D11,12: close both for good.
    for d in spec
        .doors
        .iter_mut()
        .filter(|d| d.id == "D10,11" || d.id == "D11,12")
    {
        d.open_probability = 0.0;
    }
    assert_eq!(fails(&spec), Error::UnreachableGoal { goal: "S11".into() });
    // Not a goal: then it is fine.
    spec.goals = Some(
        spec.sectors
            .iter()
            .map(|s| s.id.clone())
            .filter(|s| s != "S11")
            .collect(),
    );
    assert!(World::from_spec(&spec).is_ok());
}

#[test]
fn links_between_non_adjacent_sectors_are_refused() {
    let mut spec = office_spec();
    spec.links.push(["S8".into(), "S6".into()]);
    assert!(matches!(fails(&spec), Error::LinkNotAdjacent { a, b, .. } if a == "S8" && b == "S6"));
}

#[test]
fn malformed_json_reports_line_and_column() {
    let text = "{\n  \"sectors\": [\n    {\"id\": \"S1\", \"top_left\": [0, 1], \"bottom_right\": [1, oops]}\n  ]\n}";
    match World::from_json(text) {
        Err(Error::Parse { line, column, .. }) => assert_eq!((line, column), (3, 58)),
        other => panic!("expected a parse error, got {other:?}"),
    }
    assert!(matches!(
        World::from_json(r#"{"sectors": [], "typo": 1}"#),
        Err(Error::Parse { .. })
    ));
    assert_eq!(
        World::from_json(r#"{"sectors": []}"#),
        Err(Error::NoSectors)
    );
}

// ------------------------------------------------------------------------ properties

/// Dijkstra's answers against petgraph's Floyd–Warshall on the world's own graph.
fn floyd_warshall_agrees(world: &World) {
    let fw = petgraph::algo::floyd_warshall(world.graph(), |e| *e.weight()).unwrap();
    let n = world.sector_count();
    for ((a, b), cost) in fw {
        let (na, nb) = (
            NodeId::from_dense_index(a.index(), n),
            NodeId::from_dense_index(b.index(), n),
        );
        match world.shortest_path_cost(na, nb) {
            Some(c) => assert_relative_eq!(c, cost, epsilon = 1e-9, max_relative = 1e-12),
            // petgraph marks "no path" with f64::MAX.
            None => assert!(
                cost >= f64::MAX / 2.0,
                "{na} -> {nb}: FW {cost}, Dijkstra none"
            ),
        }
    }
}

/// The JSON pointer paths of every number in `v`.
fn numbers(v: &serde_json::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        serde_json::Value::Number(_) => out.push(path.clone()),
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(i.to_string());
                numbers(x, path, out);
                path.pop();
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                path.push(k.clone());
                numbers(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

proptest! {
    #![proptest_config(common::proptest_config(24))]

    #[test]
    fn generated_offices_validate_and_are_connected(sectors in 1usize..200, seed in any::<u64>()) {
        let world = OfficeGenerator::new(sectors, seed).generate().unwrap();
        prop_assert_eq!(world.sector_count(), sectors);
        let first = NodeId::Sector(SectorId(0));
        for s in world.sector_ids() {
            prop_assert!(world.shortest_path_cost(first, s.into()).is_some(), "{} unreachable", s);
        }
        prop_assert_eq!(&OfficeGenerator::new(sectors, seed).generate().unwrap(), &world);
    }

    #[test]
    fn shortest_paths_are_symmetric_metric_and_match_floyd_warshall(sectors in 1usize..40, seed in any::<u64>()) {
        let world = OfficeGenerator::new(sectors, seed).generate().unwrap();
        floyd_warshall_agrees(&world);
        let nodes: Vec<NodeId> = world.sector_ids().map(NodeId::Sector).chain(world.door_ids().map(NodeId::Door)).collect();
        for &a in &nodes {
            for &b in &nodes {
                let ab = world.shortest_path_cost(a, b);
                let ba = world.shortest_path_cost(b, a);
                match (ab, ba) {
                    (Some(x), Some(y)) => prop_assert!((x - y).abs() <= 1e-9 * x.max(1.0)),
                    (x, y) => prop_assert_eq!(x, y),
                }
                let Some(ab) = ab else { continue };
                // The path's edges add up to its cost.
                let path = world.shortest_path(a, b).unwrap();
                let along: f64 = path.windows(2).map(|w| world.edge_weight(w[0], w[1]).unwrap()).sum();
                prop_assert!((along - ab).abs() <= 1e-9 * ab.max(1.0));
                for &c in nodes.iter().step_by(3) {
                    if let (Some(ac), Some(cb)) = (world.shortest_path_cost(a, c), world.shortest_path_cost(c, b)) {
                        prop_assert!(ab <= ac + cb + 1e-9);
                    }
                }
            }
        }
    }

    #[test]
    fn save_then_load_is_the_identity(sectors in 1usize..120, seed in any::<u64>()) {
        let world = OfficeGenerator::new(sectors, seed).generate().unwrap();
        let text = world.to_json();
        let again = World::from_json(&text).unwrap();
        prop_assert_eq!(&again, &world);
        prop_assert_eq!(again.to_json(), text);
    }

    #[test]
    fn mutated_json_is_ok_or_err_never_a_panic(
        seed in any::<u64>(),
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
    ) {
        let text = OfficeGenerator::new(15, seed).generate().unwrap().to_json();
        let mut bytes = text.into_bytes();
        for (at, byte) in flips {
            let i = at.index(bytes.len());
            bytes[i] = byte;
        }
        let text = String::from_utf8_lossy(&bytes);
        let _ = World::from_json(&text);
    }

    #[test]
    fn replaced_numbers_and_removed_fields_are_ok_or_err(
        seed in any::<u64>(),
        which in any::<prop::sample::Index>(),
        replacement in prop::sample::select(vec!["NaN", "-1", "-1e308", "1e308", "1e999", "0", "\"x\"", "null", "-0.0", "4e6"]),
        remove in any::<bool>(),
    ) {
        let world = OfficeGenerator::new(15, seed).generate().unwrap();
        let mut value: serde_json::Value = serde_json::from_str(&world.to_json()).unwrap();
        // Collect every number's location, pick one, replace it (or drop its field).
        let mut all = Vec::new();
        numbers(&value, &mut Vec::new(), &mut all);
        let path = which.get(&all).clone();
        let pointer = format!("/{}", path.join("/"));
        let text = if remove && path.len() >= 2 {
            let parent = format!("/{}", path[..path.len() - 1].join("/"));
            if let Some(serde_json::Value::Object(o)) = value.pointer_mut(&parent) {
                o.remove(&path[path.len() - 1]);
            }
            value.to_string()
        } else {
            let marker = "\"__REPLACE__\"";
            *value.pointer_mut(&pointer).unwrap() = serde_json::Value::String("__REPLACE__".into());
            value.to_string().replacen(marker, replacement, 1)
        };
        let _ = World::from_json(&text);
    }
}

#[test]
fn ten_thousand_sector_offices_generate() {
    let world = OfficeGenerator::new(10_000, 3).generate().unwrap();
    assert_eq!(world.sector_count(), 10_000);
    let far = NodeId::Sector(SectorId(9_999));
    assert!(
        world
            .shortest_path_cost(NodeId::Sector(SectorId(0)), far)
            .is_some()
    );
}

#[test]
fn generator_refuses_what_it_cannot_build() {
    assert!(matches!(
        OfficeGenerator::new(0, 1).generate(),
        Err(Error::TooLarge { .. })
    ));
    assert!(matches!(
        OfficeGenerator::new(100_001, 1).generate(),
        Err(Error::TooLarge { .. })
    ));
    let mut g = OfficeGenerator::new(10, 1);
    g.door_radius = f64::NAN;
    assert!(matches!(g.generate(), Err(Error::InvalidNumber { .. })));
}

#[test]
fn observed_doors_update_paths_as_a_fresh_build_would() {
    let mut world = OfficeGenerator::new(60, 11).generate().unwrap();
    for (k, d) in world.door_ids().collect::<Vec<_>>().into_iter().enumerate() {
        let state = match k % 3 {
            0 => DoorState::Open,
            1 => DoorState::Closed,
            _ => continue,
        };
        world.set_door_state(d, state).unwrap();
    }
    world.set_door_open_probability(DoorId(2), 0.37).unwrap();
    // Closed doors may cut goals off: let the fresh build's goals be the starts.
    let mut spec = world.to_spec();
    spec.goals = Some(spec.starts.clone());
    let fresh = World::from_spec(&spec).unwrap();
    assert_eq!(world.doors(), fresh.doors());
    floyd_warshall_agrees(&world);
    let nodes: Vec<NodeId> = world
        .sector_ids()
        .map(NodeId::Sector)
        .chain(world.door_ids().map(NodeId::Door))
        .collect();
    for &a in &nodes {
        assert_eq!(world.neighbours(a), fresh.neighbours(a));
        for &b in &nodes {
            assert_eq!(
                world.shortest_path_cost(a, b),
                fresh.shortest_path_cost(a, b)
            );
        }
    }
}

/// `Geometry::occupied` through the obstacle index answers as testing every piece.
#[test]
fn occupied_agrees_with_every_piece_of_furniture() {
    use rand::{Rng, SeedableRng};
    for seed in 0..4 {
        let world = OfficeGenerator::new(40, seed).generate().unwrap();
        let b = sweep::core::Geometry::bounds(&world);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut inside = 0;
        for _ in 0..20_000 {
            let p = Point2::new(
                rng.random_range(b.min.x..b.max.x),
                rng.random_range(b.min.y..b.max.y),
            );
            let slow = world.furniture().iter().any(|f| f.shape.contains(p));
            assert_eq!(sweep::core::Geometry::occupied(&world, p), slow, "{p:?}");
            inside += usize::from(slow);
        }
        assert!(inside > 0, "the test must hit some furniture");
    }
}
