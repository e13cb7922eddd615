//! Regression tests for hostile or careless world files: each was accepted, hung or gave
//! a misleading answer before.

use sweep_world::spec::{DoorSpec, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
use sweep_world::{Error, World};

fn sector(id: &str, top_left: [f64; 2], bottom_right: [f64; 2]) -> SectorSpec {
    SectorSpec {
        id: id.to_owned(),
        top_left,
        bottom_right,
        centre: None,
        cluttering: 0.0,
    }
}

fn door(id: &str, a: &str, b: &str, centre: [f64; 2], radius: f64) -> DoorSpec {
    DoorSpec {
        id: id.to_owned(),
        sectors: [a.to_owned(), b.to_owned()],
        centre,
        radius,
        open_probability: 1.0,
        state: sweep_core::DoorState::Unknown,
    }
}

fn spec(sectors: Vec<SectorSpec>) -> WorldSpec {
    WorldSpec {
        name: String::new(),
        wall_reflectivity: 0.9,
        sectors,
        doors: Vec::new(),
        links: Vec::new(),
        furniture: Vec::new(),
        goals: None,
        starts: Vec::new(),
    }
}

/// Two 4 × 4 m rooms side by side with a door at (4, 2).
fn two_rooms() -> WorldSpec {
    let mut s = spec(vec![
        sector("A", [0.0, 4.0], [4.0, 0.0]),
        sector("B", [4.0, 4.0], [8.0, 0.0]),
    ]);
    s.doors.push(door("D", "A", "B", [4.0, 2.0], 0.4));
    s
}

/// `n` sectors of 1 × 1 m stacked in one column, each linked to the next.
fn column(n: usize) -> WorldSpec {
    let mut s = spec(
        (0..n)
            .map(|i| {
                let y = i as f64;
                sector(&format!("S{i}"), [0.0, y + 1.0], [1.0, y])
            })
            .collect(),
    );
    s.links = (1..n)
        .map(|i| [format!("S{}", i - 1), format!("S{i}")])
        .collect();
    s
}

#[test]
fn a_column_of_100_000_sectors_validates() {
    // was quadratic (every sector shares x = 0): 60k sectors took 8.8 s
    let w = World::from_spec(&column(100_000)).unwrap();
    assert_eq!(w.sectors().len(), 100_000);
}

#[test]
fn overlaps_in_a_column_are_still_found() {
    let mut s = column(1_000);
    s.sectors[500].bottom_right[1] -= 0.5; // S500 reaches half into S499
    assert_eq!(
        World::from_spec(&s).unwrap_err(),
        Error::OverlappingSectors {
            a: "S499".into(),
            b: "S500".into()
        }
    );
    // a sector lying wholly inside a larger one, with others beside
    let mut s = spec(vec![
        sector("big", [0.0, 10.0], [10.0, 0.0]),
        sector("left", [-5.0, 10.0], [0.0, 0.0]),
        sector("inner", [3.0, 6.0], [4.0, 5.0]),
    ]);
    s.links = vec![["big".into(), "left".into()]];
    s.goals = Some(vec!["big".into()]);
    assert!(matches!(
        World::from_spec(&s),
        Err(Error::OverlappingSectors { .. })
    ));
}

#[test]
fn slivers_and_specks_are_refused_by_name() {
    // 5e-8 m wide, inside another sector: below the overlap tolerance
    let mut s = spec(vec![
        sector("room", [0.0, 4.0], [4.0, 0.0]),
        sector("sliver", [1.0, 3.0], [1.0 + 5e-8, 1.0]),
    ]);
    s.goals = Some(vec!["room".into()]);
    let e = World::from_spec(&s).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidNumber { object, field: "width", .. } if object == "sliver"),
        "{e}"
    );
    let s = spec(vec![sector("speck", [0.0, 1e-300], [1e-300, 0.0])]);
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::InvalidNumber { object, .. } if object == "speck"
    ));
    let mut s = two_rooms();
    s.doors[0].radius = 1e-9;
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::InvalidNumber { object, field: "radius", .. } if object == "D"
    ));
    let mut s = two_rooms();
    s.furniture.push(FurnitureSpec {
        id: "needle".into(),
        shape: ShapeSpec::ConvexPolygon {
            points: vec![[1.0, 1.0], [3.0, 1.0], [3.0, 1.0 + 1e-8]],
        },
        reflectivity: 0.5,
    });
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::InvalidNumber { object, .. } if object == "needle"
    ));
}

#[test]
fn the_coordinate_range_is_what_the_docs_say() {
    // a sector 2e6 m wide, its corners at the range's ends, is fine
    let s = spec(vec![sector("huge", [-1e6, 1.0], [1e6, 0.0])]);
    let w = World::from_spec(&s).unwrap();
    assert_eq!(w.bounds().width(), 2e6);
    let s = spec(vec![sector("far", [0.0, 1.0], [1.5e6, 0.0])]);
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::InvalidNumber {
            field: "bottom_right x",
            ..
        }
    ));
}

#[test]
fn weights_that_would_overflow_are_refused() {
    let mut s = two_rooms();
    s.sectors[0].cluttering = 1e308;
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::InvalidNumber { object, field: "cluttering", .. } if object == "A"
    ));
    let mut s = two_rooms();
    s.doors[0].open_probability = 5e-324;
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::ProbabilityOutOfRange { door, .. } if door == "D"
    ));
    // the largest values allowed give finite weights: every goal is reached
    let mut s = two_rooms();
    s.sectors[0].cluttering = sweep_world::validate::MAX_CLUTTERING;
    s.doors[0].open_probability = sweep_world::validate::MIN_OPEN_PROBABILITY;
    let mut w = World::from_spec(&s).unwrap();
    let d = w.door_id("D").unwrap();
    assert!(w.set_door_open_probability(d, 1e-300).is_err());
    assert!(w.set_door_open_probability(d, 0.0).is_ok());
}

#[test]
fn blank_ids_empty_and_duplicate_goals_are_refused() {
    let mut s = two_rooms();
    s.sectors[1].id = " \t".into();
    s.doors[0].sectors[1] = " \t".into();
    assert_eq!(
        World::from_spec(&s).unwrap_err(),
        Error::EmptyId {
            kind: "sector",
            index: 1
        }
    );
    let mut s = two_rooms();
    s.goals = Some(Vec::new());
    assert_eq!(World::from_spec(&s).unwrap_err(), Error::NoGoals);
    let mut s = two_rooms();
    s.goals = Some(vec!["A".into(), "A".into(), "A".into()]);
    assert_eq!(
        World::from_spec(&s).unwrap_err(),
        Error::DuplicateGoal { goal: "A".into() }
    );
}

#[test]
fn identical_or_overlapping_doors_are_refused() {
    let mut s = two_rooms();
    s.doors.push(door("D again", "B", "A", [4.0, 2.0], 0.4));
    assert_eq!(
        World::from_spec(&s).unwrap_err(),
        Error::OverlappingDoors {
            a: "D".into(),
            b: "D again".into()
        }
    );
    // a small door inside a wide one, listed first
    let mut s = two_rooms();
    s.doors[0].radius = 1.5;
    s.doors.insert(0, door("small", "A", "B", [4.0, 1.0], 0.1));
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::OverlappingDoors { .. }
    ));
    // two doors side by side, touching: fine
    let mut s = two_rooms();
    s.doors.push(door("D2", "A", "B", [4.0, 2.8], 0.4));
    assert!(World::from_spec(&s).is_ok());
}

#[test]
fn many_pieces_across_many_sectors_are_refused_not_slow() {
    // 5,000 sectors in a column and 2,001 tall, thin pieces each across all of them:
    // checking them would cost 10 million sector overlaps and grows quadratically
    let mut s = column(5_000);
    s.furniture = (0..2_001)
        .map(|i| FurnitureSpec {
            id: format!("pole {i}"),
            shape: ShapeSpec::Rectangle {
                top_left: [f64::from(i) * 4e-4, 5_000.0],
                bottom_right: [f64::from(i) * 4e-4 + 2e-4, 0.0],
            },
            reflectivity: 0.5,
        })
        .collect();
    assert!(matches!(
        World::from_spec(&s).unwrap_err(),
        Error::TooLarge {
            limit: 10_000_000,
            ..
        }
    ));
    // a few such pieces are fine
    s.furniture.truncate(3);
    assert!(World::from_spec(&s).is_ok());
}
