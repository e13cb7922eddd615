//! Rectangular arenas with square blocks, and the paper's Table 2 arenas (§5.2) made of
//! them: what the coverage example, its pins and the coverage tests all run in.

use crate::error::Error;
use crate::spec::{DEFAULT_WALL_REFLECTIVITY, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
use crate::world::World;
use rand::Rng;
use sweep_core::{Geometry, Point2, Pose};

/// A square block of furniture `side` meters wide centred at `(x, y)` (in meters), of
/// `reflectivity`, with the id `block {index}`.
///
/// # Examples
///
/// ```
/// use sweep_world::ShapeSpec;
/// let b = sweep_world::arena::block(0, (0.5, 0.25), 0.1, 0.9);
/// assert_eq!(b.id, "block 0");
/// assert!(matches!(b.shape, ShapeSpec::Rectangle { top_left: [0.45, _], .. }));
/// ```
#[must_use]
pub fn block(index: usize, (x, y): (f64, f64), side: f64, reflectivity: f64) -> FurnitureSpec {
    FurnitureSpec {
        id: format!("block {index}"),
        shape: ShapeSpec::Rectangle {
            top_left: [x - side / 2.0, y + side / 2.0],
            bottom_right: [x + side / 2.0, y - side / 2.0],
        },
        reflectivity,
    }
}

/// The spec of a world named `name` of one sector `sector`, `width` × `height` meters
/// with its lower-left corner at the origin, walls of reflectivity 0.9, and `furniture`.
#[must_use]
pub fn arena_spec(
    name: String,
    sector: &str,
    width: f64,
    height: f64,
    furniture: Vec<FurnitureSpec>,
) -> WorldSpec {
    WorldSpec {
        name,
        wall_reflectivity: DEFAULT_WALL_REFLECTIVITY,
        sectors: vec![SectorSpec {
            id: sector.to_owned(),
            top_left: [0.0, height],
            bottom_right: [width, 0.0],
            centre: None,
            cluttering: 0.0,
        }],
        doors: Vec::new(),
        links: Vec::new(),
        furniture,
        goals: None,
        starts: Vec::new(),
    }
}

/// One of the paper's Table 2 arenas.
#[derive(Debug, Clone)]
pub struct Table2Arena {
    /// Its row name, e.g. "800x500 one obstacle 100 cm2".
    pub name: &'static str,
    /// The arena: one sector `arena`, the blocks of reflectivity 0.9.
    pub world: World,
    /// The area the paper's Table 2 reports covered in 60 s (in cm²): the random walk,
    /// then the hybrid spiral.
    pub paper_cm2: [f64; 2],
}

/// The paper's four Table 2 arenas: 400 × 500 mm and 800 × 500 mm empty, 800 × 500 mm
/// with one 10 × 10 cm block right of centre, and with five 5.48 × 5.48 cm blocks (30 cm²
/// each, 150 cm² in all) spread over it. The block positions are ours: the paper does
/// not give them.
///
/// # Errors
///
/// None in practice (the arenas are valid); [`Error`] if one did not validate.
///
/// # Examples
///
/// ```
/// let arenas = sweep_world::arena::table2_arenas().unwrap();
/// assert_eq!(arenas.len(), 4);
/// assert_eq!(arenas[3].world.furniture().len(), 5);
/// ```
pub fn table2_arenas() -> Result<Vec<Table2Arena>, Error> {
    let s5 = 30f64.sqrt() / 100.0;
    let five = [
        (0.2, 0.15),
        (0.2, 0.35),
        (0.4, 0.25),
        (0.6, 0.15),
        (0.6, 0.35),
    ];
    let rows: [(&'static str, f64, Vec<FurnitureSpec>, [f64; 2]); 4] = [
        ("400x500 empty", 0.4, Vec::new(), [1114.0, 1430.0]),
        ("800x500 empty", 0.8, Vec::new(), [1850.0, 2034.0]),
        (
            "800x500 one obstacle 100 cm2",
            0.8,
            vec![block(0, (0.58, 0.25), 0.1, 0.9)],
            [1532.0, 1296.0],
        ),
        (
            "800x500 five obstacles 150 cm2",
            0.8,
            five.iter()
                .enumerate()
                .map(|(i, &c)| block(i, c, s5, 0.9))
                .collect(),
            [870.0, 540.0],
        ),
    ];
    rows.into_iter()
        .map(|(name, width, furniture, paper_cm2)| {
            let spec = arena_spec(String::new(), "arena", width, 0.5, furniture);
            Ok(Table2Arena {
                name,
                world: World::from_spec(&spec)?,
                paper_cm2,
            })
        })
        .collect()
}

/// How many positions [`random_start`] draws before it gives up.
pub const RANDOM_START_DRAWS: usize = 1_000_000;

/// A random start pose for a body of `radius` meters in `world`: positions drawn
/// uniformly inside its bounds, `radius` from their edges, until one is `clearance`
/// meters clear of every surface, then a heading drawn uniformly from [−π, π) — as
/// `coverage_table2 --starts random` draws them. `None` after [`RANDOM_START_DRAWS`]
/// positions none of which was free.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::Geometry;
/// let arena = &sweep_world::arena::table2_arenas().unwrap()[0].world;
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let p = sweep_world::arena::random_start(arena, 0.035, 0.005, &mut rng).unwrap();
/// assert!(arena.disc_is_free(p.position(), 0.04));
/// ```
pub fn random_start<G, R>(world: &G, radius: f64, clearance: f64, rng: &mut R) -> Option<Pose>
where
    G: Geometry + ?Sized,
    R: Rng + ?Sized,
{
    let b = world.bounds();
    let (x, y) = (
        b.min.x + radius..b.max.x - radius,
        b.min.y + radius..b.max.y - radius,
    );
    if x.is_empty() || y.is_empty() {
        return None;
    }
    for _ in 0..RANDOM_START_DRAWS {
        let p = Point2::new(rng.random_range(x.clone()), rng.random_range(y.clone()));
        if world.disc_is_free(p, radius + clearance) {
            let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            return Some(Pose::new(p.x, p.y, heading));
        }
    }
    None
}
