use super::*;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use sweep_core::Vector2;
use sweep_world::{OfficeGenerator, World};

fn office() -> SplitSectors<World> {
    SplitSectors::new(World::paper_office(), SplitParams::default()).unwrap()
}

/// Every property the adapter promises, checked on `split` of `world`.
fn check_split(world: &World, split: &SplitSectors<World>) {
    let parts = split.sector_count();
    // ids are dense and every part belongs to exactly one sector, in sector order
    let mut seen = 0;
    for s in world.sector_ids() {
        let ids: Vec<SectorId> = split.parts_of(s).collect();
        assert!(!ids.is_empty());
        for (k, p) in ids.iter().enumerate() {
            assert_eq!(p.index(), seen + k, "dense ids");
            assert_eq!(split.sector_of(*p), Some(s));
        }
        seen += ids.len();
        // the parts' areas add up to the sector's, each inside the sector's rectangle
        let whole = world.sector(s).unwrap();
        let area: Real = ids
            .iter()
            .map(|&p| split.sector(p).unwrap().rect.area())
            .sum();
        assert!((area - whole.rect.area()).abs() < 1e-9 * whole.rect.area().max(1.0));
        for &p in &ids {
            let a = split.sector(p).unwrap();
            assert!(whole.rect.contains(&a.rect.min) && whole.rect.contains(&a.rect.max));
            assert!(a.rect.contains(&a.centre));
            assert_eq!(a.cluttering, whole.cluttering);
            assert_eq!(
                split.sector_at(a.centre),
                Some(p),
                "{:?}",
                split.name(p.into())
            );
            // strips of a rectangle are equal
            let share = whole.rect.area() / ids.len() as Real;
            assert!((a.rect.area() - share).abs() < 1e-9 * share.max(1.0));
        }
        // the parts are joined among themselves, in a chain
        for w in ids.windows(2) {
            assert!(split.edge_weight(w[0].into(), w[1].into()).is_some());
        }
        if ids.len() > 1 {
            let path = split
                .shortest_path(ids[0].into(), ids[ids.len() - 1].into())
                .unwrap();
            assert!(
                path.iter()
                    .all(|n| n.sector().is_some_and(|p| ids.contains(&p)))
            );
        }
    }
    assert_eq!(seen, parts);
    // names are unique and found
    for p in split.sector_ids() {
        let name = split.name(p.into()).unwrap();
        assert_eq!(split.find(name), Some(NodeId::Sector(p)), "{name}");
    }
    // every door joins exactly one part on each side, and its edges go to those parts
    assert_eq!(split.door_count(), world.door_count());
    for d in world.door_ids() {
        let (inner, outer) = (world.door(d).unwrap(), split.door(d).unwrap());
        for side in 0..2 {
            assert_eq!(
                split.sector_of(outer.sectors[side]),
                Some(inner.sectors[side])
            );
        }
        assert_eq!(split.name(d.into()), world.name(d.into()));
        let ends: Vec<NodeId> = split.neighbours(d.into()).iter().map(|n| n.node).collect();
        let inner_ends = world.neighbours(d.into()).len();
        assert_eq!(ends.len(), inner_ends);
        for e in ends {
            assert!(outer.sectors.iter().any(|&s| NodeId::Sector(s) == e));
        }
    }
    // what the world joins, the split joins
    for a in world.sector_ids() {
        for b in world.sector_ids() {
            let reach = world.shortest_path_cost(a.into(), b.into()).is_some();
            let (pa, pb) = (
                split.parts_of(a).next().unwrap(),
                split.parts_of(b).next().unwrap(),
            );
            assert_eq!(
                split.shortest_path_cost(pa.into(), pb.into()).is_some(),
                reach
            );
        }
    }
    // goals are the parts of the goals
    let goals: Vec<SectorId> = world
        .goals()
        .iter()
        .flat_map(|&g| split.parts_of(g))
        .collect();
    assert_eq!(split.goals(), goals.as_slice());
}

#[test]
fn the_office_rooms_are_halved() {
    let world = World::paper_office();
    let split = office();
    check_split(&world, &split);
    assert_eq!(split.sector_count(), 20);
    let s1 = |i| split.find(&format!("S1.{i}")).unwrap().sector().unwrap();
    assert_eq!(split.sector(s1(1)).unwrap().rect.max.y, 8.0);
    assert_eq!(split.sector(s1(2)).unwrap().rect.min.y, 8.0);
    assert!(split.find("S8").is_some() && split.find("S8.1").is_none());
    // D1,8 (y = 6) joins the lower half of S1, D1,2_2 (y = 9) the upper
    let door = |name: &str| {
        split
            .door(split.find(name).unwrap().door().unwrap())
            .unwrap()
    };
    assert!(door("D1,8").sectors.contains(&s1(1)));
    assert!(door("D1,2_2").sectors.contains(&s1(2)));
    // a door on a cut (D2,3 at y = 8) joins the part above it, as sector_at says
    let d23 = door("D2,3");
    let s2_2 = split.find("S2.2").unwrap().sector().unwrap();
    assert!(d23.sectors.contains(&s2_2));
    assert_eq!(
        split.sector_at(d23.circle.centre - Vector2::x() * 0.1),
        Some(s2_2)
    );
    // the halves are joined by a GoTo edge of distance × (1 + c)
    let c = world.sector(SectorId(0)).unwrap().cluttering;
    let w = split.edge_weight(s1(1).into(), s1(2).into()).unwrap();
    assert!((w - 2.0 * (1.0 + c)).abs() < 1e-12);
}

#[test]
fn a_huge_threshold_changes_nothing() {
    let world = World::paper_office();
    let split = SplitSectors::new(world.clone(), SplitParams::new(1e9).unwrap()).unwrap();
    check_split(&world, &split);
    assert_eq!(split.sector_count(), world.sector_count());
    for a in (0..world.node_count()).map(|i| NodeId::from_dense_index(i, 12)) {
        assert_eq!(split.name(a), world.name(a));
        let mut n1 = split.neighbours(a).to_vec();
        let mut n2 = world.neighbours(a).to_vec();
        let key = |n: &Neighbour| n.node.dense_index(12);
        n1.sort_by_key(key);
        n2.sort_by_key(key);
        assert_eq!(n1, n2);
        for b in (0..world.node_count()).map(|i| NodeId::from_dense_index(i, 12)) {
            let (x, y) = (
                split.shortest_path_cost(a, b),
                world.shortest_path_cost(a, b),
            );
            assert_eq!(x.is_some(), y.is_some());
            assert!((x.unwrap_or(0.0) - y.unwrap_or(0.0)).abs() < 1e-9);
        }
    }
}

#[test]
fn smaller_parts_and_narrow_limits() {
    let world = World::paper_office();
    // 15 m² rooms in three, corridor parts (7.5 m², 3.75 m long) in two
    let split = SplitSectors::new(world.clone(), SplitParams::new(5.0).unwrap()).unwrap();
    check_split(&world, &split);
    assert_eq!(split.sector_count(), 8 * 3 + 4 * 2);
    // no part may be under 1.5 m along its cut: rooms (4 m) in two, corridors (3.75 m) in two
    let narrow = SplitParams::new(2.0).unwrap().with_min_width(1.5).unwrap();
    let split = SplitSectors::new(world.clone(), narrow).unwrap();
    check_split(&world, &split);
    assert_eq!(split.sector_count(), 8 * 2 + 4 * 2);
}

#[test]
fn bad_params_are_errors() {
    for v in [0.0, -1.0, Real::NAN, Real::INFINITY] {
        assert!(matches!(
            SplitParams::new(v),
            Err(Error::SplitParameter {
                name: "max_area",
                ..
            })
        ));
        assert!(matches!(
            SplitParams::default().with_min_width(v),
            Err(Error::SplitParameter {
                name: "min_width",
                ..
            })
        ));
    }
    let params = SplitParams {
        min_width: Real::NAN,
        ..SplitParams::default()
    };
    assert!(SplitSectors::new(World::paper_office(), params).is_err());
}

#[test]
fn a_closed_door_is_followed() {
    let mut split = office();
    let d = split.find("D1,8").unwrap();
    let s1 = split.find("S1.1").unwrap();
    let before = split.edge_weight(s1, d);
    assert!(before.is_some());
    let s8 = split.find("S8").unwrap();
    let way = split.shortest_path_cost(s1, s8).unwrap();
    assert!(split.observe_door(d.door().unwrap(), DoorState::Closed));
    assert_eq!(split.edge_weight(s1, d), None);
    assert!(split.shortest_path_cost(s1, s8).unwrap() > way);
    assert!(split.inner().door(d.door().unwrap()).unwrap().state == DoorState::Closed);
    assert!(!split.observe_door(DoorId(99), DoorState::Closed));
}

#[test]
fn a_link_observed_not_drivable_leaves_the_graph_until_observed_drivable() {
    let mut split = office();
    let a = split.find("S1.1").unwrap().sector().unwrap();
    let b = split.find("S1.2").unwrap().sector().unwrap();
    let weight = split.edge_weight(a.into(), b.into()).unwrap();
    let way = split.shortest_path_cost(a.into(), b.into()).unwrap();
    assert!(
        split.observe_link(b, a, false),
        "either order names the edge"
    );
    assert_eq!(split.edge_weight(a.into(), b.into()), None);
    assert_eq!(split.edge_weight(b.into(), a.into()), None);
    let detour = split.shortest_path_cost(a.into(), b.into());
    assert!(detour.is_none_or(|d| d > way), "{detour:?} against {way}");
    assert!(
        split.observe_link(a, b, false),
        "already blocked: still known"
    );
    // a door seen closed rebuilds the graph: the blocked edge stays out
    let door = split.find("D1,8").unwrap().door().unwrap();
    assert!(split.observe_door(door, DoorState::Closed));
    assert_eq!(split.edge_weight(a.into(), b.into()), None);
    assert!(split.observe_link(a, b, true));
    assert_eq!(split.edge_weight(a.into(), b.into()), Some(weight));
    // no edge between these two, and no such sector
    let s8 = split.find("S8").unwrap().sector().unwrap();
    assert!(!split.observe_link(a, s8, false));
    assert!(!split.observe_link(a, SectorId(999), false));
    assert_eq!(split.edge_weight(a.into(), b.into()), Some(weight));
}

/// Rooms of cells: the world's sectors with only the cells `(i, j)` of `nx × ny` for
/// which the function says so floor.
#[derive(Debug, Clone)]
struct Shaped(World, fn(usize, usize, usize, usize) -> bool);

/// Every room with its top-right quarter not floor.
#[allow(non_snake_case)]
fn Notched(world: World) -> Shaped {
    Shaped(world, |i, j, nx, ny| !(i >= nx / 2 && j >= ny / 2))
}

impl Topology for Shaped {
    fn sector_count(&self) -> usize {
        self.0.sector_count()
    }
    fn door_count(&self) -> usize {
        self.0.door_count()
    }
    fn name(&self, node: NodeId) -> Option<&str> {
        self.0.name(node)
    }
    fn sector(&self, id: SectorId) -> Option<SectorAttributes> {
        self.0.sector(id)
    }
    fn door(&self, id: DoorId) -> Option<DoorAttributes> {
        self.0.door(id)
    }
    fn neighbours(&self, node: NodeId) -> &[Neighbour] {
        self.0.neighbours(node)
    }
    fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
        self.0.shortest_path_cost(from, to)
    }
    fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
        self.0.shortest_path(from, to)
    }
    fn sector_cells(&self, id: SectorId) -> Option<CellMask> {
        let r = self.0.sector(id)?.rect;
        let cell = 0.25;
        let (nx, ny) = (
            (r.width() / cell).round() as usize,
            (r.height() / cell).round() as usize,
        );
        let inside = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| (self.1)(i, j, nx, ny))
            .collect();
        CellMask::new(r.min, cell, nx, ny, inside).ok()
    }
}

#[test]
fn cells_are_cut_into_equal_counts() {
    let split = SplitSectors::new(
        Notched(World::paper_office()),
        SplitParams::new(4.0).unwrap(),
    )
    .unwrap();
    // S1: 3.75 × 4 m, 15 × 16 cells of 0.25 m, 176 inside (11 m²): three parts
    let parts: Vec<SectorId> = split.parts_of(SectorId(0)).collect();
    assert_eq!(parts.len(), 3);
    let whole = Notched(World::paper_office())
        .sector_cells(SectorId(0))
        .unwrap();
    let counts: Vec<usize> = parts
        .iter()
        .map(|&p| split.sector_cells(p).unwrap().inside_count())
        .collect();
    assert_eq!(counts.iter().sum::<usize>(), whole.inside_count());
    assert!(counts.iter().all(|&c| c.abs_diff(60) <= 15), "{counts:?}");
    for &p in &parts {
        let cells = split.sector_cells(p).unwrap();
        let rect = split.sector(p).unwrap().rect;
        let centre = split.sector(p).unwrap().centre;
        assert!(cells.contains(centre));
        assert_eq!(split.sector_at(centre), Some(p));
        // every cell inside the part's mask lies in the part's strip
        let (nx, ny) = cells.size();
        for j in 0..ny {
            for i in 0..nx {
                if cells.cell_inside(i, j) {
                    let b = cells.bounds().min;
                    let c = Point2::new(
                        b.x + (i as Real + 0.5) * 0.25,
                        b.y + (j as Real + 0.5) * 0.25,
                    );
                    assert!(rect.contains(&c) && whole.contains(c));
                }
            }
        }
    }
}

#[test]
fn a_strip_across_both_arms_of_a_u_is_two_parts() {
    // Every room a U opening upward: the bottom third and the outer thirds' columns
    // (S1: 3.75 × 4 m, 15 × 16 cells of 0.25 m). Cut across y into strips, the upper
    // strips hold both arms, which do not join inside the strip.
    let u = |i: usize, j: usize, nx: usize, ny: usize| j < ny / 3 || i < nx / 3 || i >= nx - nx / 3;
    let world = Shaped(World::paper_office(), u);
    let split = SplitSectors::new(world.clone(), SplitParams::new(3.0).unwrap()).unwrap();
    let parts: Vec<SectorId> = split.parts_of(SectorId(0)).collect();
    assert!(parts.len() >= 3, "{parts:?}");
    let total: usize = parts
        .iter()
        .map(|&p| split.sector_cells(p).unwrap().inside_count())
        .sum();
    assert_eq!(
        total,
        world.sector_cells(SectorId(0)).unwrap().inside_count()
    );
    for &p in &parts {
        // each part's cells are one piece: its centre reaches every cell of it
        let cells = split.sector_cells(p).unwrap();
        let centre = split.sector(p).unwrap().centre;
        assert!(cells.contains(centre));
        let (nx, ny) = cells.size();
        let b = cells.bounds().min;
        for j in 0..ny {
            for i in 0..nx {
                if cells.cell_inside(i, j) {
                    let c = Point2::new(
                        b.x + (i as Real + 0.5) * 0.25,
                        b.y + (j as Real + 0.5) * 0.25,
                    );
                    assert!(cells.path(centre, c, 0.0).is_some(), "{c} cut off in {p:?}");
                }
            }
        }
        // and every part reaches the others through the parts' edges
        for &q in &parts {
            assert!(split.shortest_path_cost(p.into(), q.into()).is_some());
        }
    }
    // the arms are parts of their own: some two parts lie side by side across x
    let rects: Vec<Rect> = parts
        .iter()
        .map(|&p| split.sector(p).unwrap().rect)
        .collect();
    assert!(
        rects
            .iter()
            .any(|a| rects.iter().any(|b| a.max.x <= b.min.x + 1e-9))
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        rng_seed: RngSeed::Fixed(14),
        ..ProptestConfig::default()
    })]

    /// On random offices of the generator, every promise of the adapter holds.
    #[test]
    fn random_offices_split_soundly(sectors in 1usize..40, seed in 0u64..1000, area in 2.0..30.0f64) {
        let world = OfficeGenerator::new(sectors, seed).generate().unwrap();
        let split = SplitSectors::new(world.clone(), SplitParams::new(area).unwrap()).unwrap();
        check_split(&world, &split);
    }
}

#[test]
fn corridors_stay_whole() {
    let world = World::paper_office();
    // the office's corridor parts are 2 m wide: split at the default, whole above it
    let params = SplitParams::new(5.0).unwrap();
    assert_eq!(params.corridor_width, 2.0);
    let wide = params.with_corridor_width(2.5).unwrap();
    let split = SplitSectors::new(world.clone(), wide).unwrap();
    check_split(&world, &split);
    assert_eq!(split.sector_count(), 8 * 3 + 4);
    assert!(matches!(
        params.with_corridor_width(-0.5),
        Err(Error::SplitParameter {
            name: "corridor_width",
            ..
        })
    ));
    // parameters written before the field existed still read
    let old: SplitParams = serde_json::from_str(r#"{"max_area": 5.0, "min_width": 1.0}"#).unwrap();
    assert_eq!(old, params);
}
