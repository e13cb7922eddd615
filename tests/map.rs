//! Cross-crate tests of sweep-map: the paper's office rasterised and segmented, the ROS
//! files written and read back, segmentation quality on generated offices, the
//! segmented map as a world (doors that close), and the loader on arbitrary bytes.

mod common;

use proptest::prelude::*;
use std::path::Path;
use sweep::map::ros::{LoadOptions, decode_grey, parse_metadata};
use sweep::map::{
    Cell, FloorPlanGenerator, OccupancyGrid, SegmentedMap, Segmenter, VoronoiSegmenter,
    free_start_poses, load_ros_map, rasterise, save_ros_map, score, segmenter_by_name,
};
use sweep::prelude::*;
use sweep::world::World;

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sweep-map-test-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn paper_grid() -> OccupancyGrid {
    let office = World::paper_office();
    rasterise(&office, Geometry::bounds(&office), 0.05).unwrap()
}

#[test]
fn paper_office_rasterised_keeps_its_walls() {
    let office = World::paper_office();
    let grid = paper_grid();
    assert_eq!((grid.width(), grid.height()), (300, 200));
    // Rays from open points agree with the rectangle world to within a cell.
    for (k, &(x, y)) in [(7.5, 5.0), (2.0, 8.0), (12.0, 2.0), (5.6, 4.9)]
        .iter()
        .enumerate()
    {
        for a in 0..16 {
            let angle = f64::from(a) * std::f64::consts::PI / 8.0 + 0.01 * k as f64;
            let d = Vector2::new(angle.cos(), angle.sin());
            let o = Point2::new(x, y);
            let exact = office.cast_ray(o, d, 30.0).map(|h| h.distance);
            let grid_hit = grid.cast_ray(o, d, 30.0).map(|h| h.distance);
            let (Some(e), Some(g)) = (exact, grid_hit) else {
                panic!("ray from {o:?} at {angle}: {exact:?} vs {grid_hit:?}")
            };
            // The grid's walls are one cell thick on each side of the true wall: the
            // grid's hit comes first, within a cell's diagonal of a true surface.
            assert!(
                g <= e + 1e-9,
                "ray from {o:?} at {angle}: world {e}, grid {g}"
            );
            let p = o + d * g;
            assert!(
                office
                    .disc_contact(p, 0.05 * 2.0_f64.sqrt() + 1e-9)
                    .is_some(),
                "grid hit {p:?} is far from any wall"
            );
        }
    }
}

#[test]
fn paper_office_segments_into_its_rooms_and_doors() {
    let office = World::paper_office();
    let grid = paper_grid();
    let seg = VoronoiSegmenter::default().segment(&grid).unwrap();
    let map = SegmentedMap::new(grid, &seg).unwrap();
    // Eight rooms and the corridor (its four parts are joined without walls).
    assert_eq!(map.sector_count(), 9);
    assert_eq!(map.door_count(), 13);
    // Every room of the paper's office is one sector, and the corridor parts are one.
    let of = |name: &str| {
        let s = office.find(name).and_then(NodeId::sector).unwrap();
        map.sector_at(office.sector(s).unwrap().centre).unwrap()
    };
    let rooms: Vec<SectorId> = ["S1", "S2", "S3", "S4", "S9", "S10", "S11", "S12", "S5"]
        .iter()
        .map(|n| of(n))
        .collect();
    let mut distinct = rooms.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), 9);
    assert_eq!(of("S5"), of("S8"));
    // Each door of the paper is found near its true place, about 0.9 m wide.
    for d in office.door_ids() {
        let truth = office.door(d).unwrap().circle;
        let nearest = map
            .doors()
            .iter()
            .map(|m| {
                (
                    sweep::core::nalgebra::distance(&m.circle.centre, &truth.centre),
                    m.width,
                )
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        assert!(
            nearest.0 < 0.2,
            "door {:?} at {:?}: nearest found {nearest:?}",
            office.name(NodeId::Door(d)),
            truth.centre
        );
        assert!((nearest.1 - 0.9).abs() <= 0.11, "door width {}", nearest.1);
    }
}

#[test]
fn ros_map_round_trip_with_unknown_cells_and_origin() {
    let dir = temp_dir("ros");
    let plan = FloorPlanGenerator::new(4).generate().unwrap();
    let yaml = dir.join("office.yaml");
    save_ros_map(&plan.furnished, &yaml).unwrap();
    assert!(dir.join("office.pgm").is_file());
    let back = load_ros_map(&yaml).unwrap();
    assert_eq!(back, plan.furnished);
    assert!(back.cells().contains(&Cell::Unknown));
    // A PNG named by a hand-written YAML, negated, with an origin.
    let img = image::GrayImage::from_raw(3, 2, vec![0, 255, 128, 255, 0, 0]).unwrap();
    img.save(dir.join("tiny.png")).unwrap();
    std::fs::write(dir.join("tiny.yaml"), "image: tiny.png\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n").unwrap();
    let g = load_ros_map(dir.join("tiny.yaml")).unwrap();
    assert_eq!(
        g.cells(),
        &[
            Cell::Free,
            Cell::Occupied,
            Cell::Unknown,
            Cell::Occupied,
            Cell::Free,
            Cell::Free
        ]
    );
    assert_eq!(g.origin(), Point2::new(-1.0, 2.0));
    assert_eq!(g.cell_at(Point2::new(-0.9, 2.1)), Some((0, 1)));
    assert_eq!(g.cell_at(Point2::new(-0.9, 2.9)), Some((0, 0)));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn segmentation_quality_on_generated_offices() {
    for method in ["voronoi", "morphological", "distance", "watershed"] {
        let segmenter = segmenter_by_name(method).unwrap();
        let (mut r, mut p, mut rf, mut pf) = (0.0, 0.0, 0.0, 0.0);
        let seeds = 1..=6u64;
        let n = seeds.clone().count() as f64;
        for seed in seeds {
            let plan = FloorPlanGenerator::new(seed).generate().unwrap();
            let (w, h) = (plan.plain.width(), plan.plain.height());
            let s = score(
                &segmenter.segment(&plan.plain).unwrap().labels,
                &plan.labels,
                w,
                h,
            )
            .unwrap();
            let f = score(
                &segmenter.segment(&plan.furnished).unwrap().labels,
                &plan.labels,
                w,
                h,
            )
            .unwrap();
            r += s.recall / n;
            p += s.precision / n;
            rf += f.recall / n;
            pf += f.precision / n;
        }
        println!("{method}: plain {r:.3} / {p:.3}, furnished {rf:.3} / {pf:.3}");
        if method == "voronoi" {
            assert!(
                r > 0.95 && p > 0.95,
                "{method} plain: recall {r}, precision {p}"
            );
            assert!(
                rf > 0.87 && pf > 0.94,
                "{method} furnished: recall {rf}, precision {pf}"
            );
        } else {
            assert!(
                r > 0.8 && p > 0.8,
                "{method} plain: recall {r}, precision {p}"
            );
        }
    }
}

#[test]
fn segmented_map_is_a_world_whose_doors_close() {
    let plan = FloorPlanGenerator::new(9).generate().unwrap();
    let seg = VoronoiSegmenter::default().segment(&plan.plain).unwrap();
    let mut map = SegmentedMap::new(plan.plain.clone(), &seg).unwrap();
    assert!(map.sector_count() >= 5 && map.door_count() >= map.sector_count() - 1);
    // Topology: symmetric usable edges, sector-door only, path costs add up.
    for node in (0..map.node_count()).map(|i| NodeId::from_dense_index(i, map.sector_count())) {
        for nb in map.neighbours(node) {
            assert_ne!(node.is_sector(), nb.node.is_sector());
            assert_eq!(map.edge_weight(nb.node, node), Some(nb.weight));
        }
    }
    let (a, b) = (
        NodeId::Sector(SectorId(0)),
        NodeId::Sector(SectorId(map.sector_count() as u32 - 1)),
    );
    let path = map.shortest_path(a, b).unwrap();
    let sum: f64 = path
        .windows(2)
        .map(|w| map.edge_weight(w[0], w[1]).unwrap())
        .sum();
    approx::assert_relative_eq!(sum, map.shortest_path_cost(a, b).unwrap(), epsilon = 1e-9);
    for s in map.sector_ids() {
        let attrs = map.sector(s).unwrap();
        assert_eq!(map.sector_at(attrs.centre), Some(s));
        assert!(attrs.rect.contains(&attrs.centre) && attrs.cluttering >= 0.0);
    }
    // Close one door: its passage is blocked to a disc and its edges are gone.
    let d = DoorId(0);
    let door = map.door(d).unwrap();
    let [s0, s1] = door.sectors;
    let from = map.sector(s0).unwrap().centre;
    let before = map.shortest_path_cost(NodeId::Sector(s0), NodeId::Door(d));
    assert!(before.is_some());
    assert!(map.observe_door(d, DoorState::Closed));
    assert!(map.neighbours(NodeId::Door(d)).is_empty());
    assert_eq!(
        map.shortest_path_cost(NodeId::Sector(s0), NodeId::Door(d)),
        None
    );
    let c = door.circle.centre;
    assert!(!map.disc_is_free(c, 0.03));
    let contact = map.disc_contact(c, 0.03).unwrap();
    assert_eq!(contact.surface, Surface::ClosedDoor(d));
    // Opening it again restores the passage.
    assert!(map.observe_door(d, DoorState::Open));
    assert!(map.disc_is_free(c, 0.03) || plan.plain.disc_contact(c, 0.03).is_some());
    assert!(
        map.shortest_path_cost(NodeId::Sector(s1), NodeId::Sector(s0))
            .is_some()
    );
    let _ = from;
    assert!(!map.observe_door(DoorId(10_000), DoorState::Closed));
    // Start poses for a team.
    let poses = free_start_poses(map.grid(), &map, 3, 0.035, 1).unwrap();
    assert_eq!(
        poses,
        free_start_poses(map.grid(), &map, 3, 0.035, 1).unwrap()
    );
    for (i, p) in poses.iter().enumerate() {
        assert!(map.disc_is_free(p.position(), 0.035));
        for q in &poses[i + 1..] {
            assert!(sweep::core::nalgebra::distance(&p.position(), &q.position()) > 0.07);
        }
    }
}

#[test]
fn world_file_round_trip() {
    let dir = temp_dir("world");
    let plan = FloorPlanGenerator::new(6).generate().unwrap();
    save_ros_map(&plan.plain, dir.join("m.yaml")).unwrap();
    let seg = VoronoiSegmenter::default().segment(&plan.plain).unwrap();
    sweep::map::write_label_image(dir.join("labels.png"), &seg.labels, seg.width, seg.height)
        .unwrap();
    let map = SegmentedMap::new(plan.plain.clone(), &seg).unwrap();
    let file = sweep::map::world_file::WorldFile::describe(
        &map,
        Path::new("m.yaml"),
        Path::new("labels.png"),
        "voronoi",
    );
    file.save(dir.join("world.json")).unwrap();
    let back = sweep::map::world_file::WorldFile::load(dir.join("world.json")).unwrap();
    assert_eq!(back.labels(), map.labels());
    assert_eq!(back.sectors(), map.sectors());
    assert_eq!(back.doors(), map.doors());
    std::fs::remove_dir_all(&dir).unwrap();
}

proptest! {
    #![proptest_config(common::proptest_config(256))]

    #[test]
    fn loader_never_panics_on_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_metadata(&text, Path::new("fuzz.yaml"));
        let _ = decode_grey(&bytes, Path::new("fuzz.img"), &LoadOptions::default().with_max_pixels(1 << 16));
        // Valid headers with garbage bodies, too.
        for header in [&b"P5\n3 3\n255\n"[..], &b"\x89PNG\r\n\x1a\n"[..]] {
            let mut v = header.to_vec();
            v.extend_from_slice(&bytes);
            let _ = decode_grey(&v, Path::new("fuzz.img"), &LoadOptions::default().with_max_pixels(1 << 16));
        }
    }

    #[test]
    fn yaml_fields_fuzzed_never_panic(
        res in prop_oneof![Just("0.05".to_owned()), Just("-1".to_owned()), Just("nan".to_owned()), "[a-z0-9.\\[\\], -]{0,12}"],
        occ in "[0-9.\\-]{0,5}",
        free in "[0-9.\\-]{0,5}",
    ) {
        let text = format!("image: m.pgm\nresolution: {res}\noccupied_thresh: {occ}\nfree_thresh: {free}\n");
        if let Ok(m) = parse_metadata(&text, Path::new("f.yaml")) {
            prop_assert!(m.resolution > 0.0 && m.free_thresh < m.occupied_thresh);
        }
    }

    #[test]
    fn disc_contact_agrees_with_the_cells(
        cells in proptest::collection::vec(prop_oneof![4 => Just(Cell::Free), 1 => Just(Cell::Occupied)], 64),
        x in 0.0..0.8f64, y in 0.0..0.8f64, r in 0.01..0.2f64, angle in 0.0..std::f64::consts::TAU,
    ) {
        let grid = OccupancyGrid::from_cells(8, 8, 0.1, Point2::origin(), cells).unwrap();
        let p = Point2::new(x, y);
        // Brute force: any solid cell (or the outside) within r of p?
        let mut touching = x < r || y < r || 0.8 - x < r || 0.8 - y < r;
        for row in 0..8 {
            for col in 0..8 {
                if !grid.is_free(col, row) {
                    let (x0, y0) = (col as f64 * 0.1, (7 - row) as f64 * 0.1);
                    let q = Point2::new(x.clamp(x0, x0 + 0.1), y.clamp(y0, y0 + 0.1));
                    touching |= sweep::core::nalgebra::distance(&p, &q) <= r;
                }
            }
        }
        prop_assert_eq!(!grid.disc_is_free(p, r), touching);
        // A disc sweep never ends inside an obstacle.
        if !touching {
            let dir = Vector2::new(angle.cos(), angle.sin());
            let hit = grid.cast_disc(DiscCast { centre: p, radius: r, direction: dir, max_distance: 1.0 });
            let travel = hit.map_or(1.0, |h| h.distance);
            let end = p + dir * (travel - 1e-9).max(0.0);
            prop_assert!(grid.disc_contact(end, r).is_none_or(|c| c.depth < 1e-6), "{hit:?}");
            // And a hit is a touch: a little farther the disc overlaps something.
            if let Some(h) = hit {
                prop_assert!(!grid.disc_is_free(p + dir * (h.distance + 1e-6), r));
            }
        }
    }
}
