//! The paper's office (its fig. 8), reconstructed from Table 1: 15 × 10 m, 12 sectors,
//! 13 doors, a team of three starting in S4, S9 and S2.

use crate::spec::{DoorSpec, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
use crate::world::World;
use sweep_core::DoorState;

/// Column edges of the office (in meters): four columns 3.75 m wide.
const COLUMNS: [f64; 5] = [0.0, 3.75, 7.5, 11.25, 15.0];

fn sector(id: &str, column: usize, y_low: f64, y_high: f64, cluttering: f64) -> SectorSpec {
    SectorSpec {
        id: id.to_owned(),
        top_left: [COLUMNS[column], y_high],
        bottom_right: [COLUMNS[column + 1], y_low],
        centre: None,
        cluttering,
    }
}

fn door(id: &str, a: &str, b: &str, centre: [f64; 2], open_probability: f64) -> DoorSpec {
    DoorSpec {
        id: id.to_owned(),
        sectors: [a.to_owned(), b.to_owned()],
        centre,
        radius: 0.45,
        open_probability,
        state: DoorState::Unknown,
    }
}

fn rectangle(
    id: &str,
    top_left: [f64; 2],
    bottom_right: [f64; 2],
    reflectivity: f64,
) -> FurnitureSpec {
    FurnitureSpec {
        id: id.to_owned(),
        shape: ShapeSpec::Rectangle {
            top_left,
            bottom_right,
        },
        reflectivity,
    }
}

/// The description of the paper's office; see [`World::paper_office`].
#[must_use]
pub(crate) fn paper_office_spec() -> WorldSpec {
    // Rooms above the corridor (y in [6, 10]) S1..S4 left to right, the corridor
    // (y in [4, 6]) S8 | S7 | S6 | S5, rooms below (y in [0, 4]) S9..S12.
    let sectors = vec![
        sector("S1", 0, 6.0, 10.0, 0.3),
        sector("S2", 1, 6.0, 10.0, 0.4),
        sector("S3", 2, 6.0, 10.0, 0.2),
        sector("S4", 3, 6.0, 10.0, 0.3),
        sector("S5", 3, 4.0, 6.0, 0.0),
        sector("S6", 2, 4.0, 6.0, 0.0),
        sector("S7", 1, 4.0, 6.0, 0.1),
        sector("S8", 0, 4.0, 6.0, 0.0),
        sector("S9", 0, 0.0, 4.0, 0.2),
        sector("S10", 1, 0.0, 4.0, 0.5),
        sector("S11", 2, 0.0, 4.0, 0.3),
        sector("S12", 3, 0.0, 4.0, 0.2),
    ];
    // The paper names eight of its thirteen doors: D3,4, D9,10, D1,2_1, D2,3, D10,11,
    // D1,8 and D11,12 in Table 1, D3,6 in its text. The other five (D1,2_2, D4,5, D8,9,
    // D7,10, D5,12) are our reconstruction (fig. 8 is not in our text copy of the
    // paper). Every door's position and opening probability is ours too; the paper
    // gives only that D3,6 is "almost for sure closed".
    let doors = vec![
        door("D1,2_1", "S1", "S2", [3.75, 7.0], 0.9),
        // Ours (the paper's "_1" implies a second door between S1 and S2).
        door("D1,2_2", "S1", "S2", [3.75, 9.0], 0.8),
        door("D2,3", "S2", "S3", [7.5, 8.0], 0.9),
        door("D3,4", "S3", "S4", [11.25, 8.0], 0.95),
        // Almost surely closed: the reason robot 1 cleans only S3 and S2 in Table 1.
        door("D3,6", "S3", "S6", [9.375, 6.0], 0.02),
        door("D1,8", "S1", "S8", [1.875, 6.0], 0.95),
        // Ours.
        door("D4,5", "S4", "S5", [13.125, 6.0], 0.9),
        // Ours.
        door("D8,9", "S8", "S9", [1.875, 4.0], 0.95),
        door("D9,10", "S9", "S10", [3.75, 2.0], 0.9),
        door("D10,11", "S10", "S11", [7.5, 2.0], 0.9),
        door("D11,12", "S11", "S12", [11.25, 2.0], 0.9),
        // Ours.
        door("D7,10", "S7", "S10", [5.625, 4.0], 0.85),
        // Ours.
        door("D5,12", "S5", "S12", [13.125, 4.0], 0.9),
    ];
    let links = [("S8", "S7"), ("S7", "S6"), ("S6", "S5")]
        .iter()
        .map(|(a, b)| [(*a).to_owned(), (*b).to_owned()])
        .collect();
    let furniture = vec![
        rectangle("desk S1", [0.3, 9.7], [1.9, 8.9], 0.8),
        rectangle("desk S2", [5.4, 9.7], [7.2, 9.0], 0.8),
        rectangle("bookcase S3", [7.8, 9.8], [10.8, 9.4], 0.6),
        FurnitureSpec {
            id: "table S4".to_owned(),
            shape: ShapeSpec::Circle {
                centre: [12.4, 9.1],
                radius: 0.5,
            },
            reflectivity: 0.7,
        },
        // A black cabinet: nearly invisible to IR sensors.
        rectangle("black cabinet S10", [4.0, 0.9], [5.2, 0.3], 0.05),
        FurnitureSpec {
            id: "printer S11".to_owned(),
            shape: ShapeSpec::ConvexPolygon {
                points: vec![[8.0, 3.6], [8.0, 2.9], [8.8, 2.9], [9.1, 3.3], [8.8, 3.6]],
            },
            reflectivity: 0.9,
        },
        rectangle("plant S7", [6.9, 5.9], [7.3, 5.5], 0.3),
        rectangle("desk S12", [13.5, 1.5], [14.7, 0.3], 0.8),
    ];
    WorldSpec {
        name: "paper office (fig. 8)".to_owned(),
        wall_reflectivity: crate::spec::DEFAULT_WALL_REFLECTIVITY,
        sectors,
        doors,
        links,
        furniture,
        goals: None,
        starts: vec!["S4".to_owned(), "S9".to_owned(), "S2".to_owned()],
    }
}

impl World {
    /// The paper's office (fig. 8, reconstructed from Table 1): 15 × 10 m, 12 sectors,
    /// 13 doors; the corridor y ∈ [4, 6] split into S8 | S7 | S6 | S5 at x = 3.75, 7.5,
    /// 11.25; rooms S1..S4 above and S9..S12 below in the same columns; D3,6 almost
    /// surely closed (o = 0.02); a few pieces of furniture (one of them black); the team
    /// starts in S4, S9 and S2; every sector is a goal. Eight doors are the paper's (named
    /// in its Table 1 and text); five — `D1,2_2`, `D4,5`, `D8,9`, `D7,10` and `D5,12` — are our
    /// reconstruction, and every door's position and opening probability is ours.
    ///
    /// # Panics
    ///
    /// Never: the description is fixed and covered by the tests.
    #[must_use]
    pub fn paper_office() -> World {
        World::from_spec(&paper_office_spec()).expect("the paper's office is a valid world")
    }
}
