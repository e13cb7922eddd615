use super::*;
use crate::topology::DoorState;
use crate::{Circle, Point2, Rect};
use proptest::prelude::*;

#[derive(Debug, Clone, PartialEq)]
struct Room {
    name: String,
    rect: Rect,
    centre: Point2,
    cluttering: Real,
}

#[derive(Debug, Clone, PartialEq)]
struct Door {
    name: String,
    circle: Circle,
    open_probability: Real,
    state: DoorState,
    sectors: [SectorId; 2],
}

crate::topology_records!(sector: Room, door: Door);

/// Room i is the unit square [i, i + 1] × [0, 1] with its centre at height `y`.
fn room(i: usize, y: Real, cluttering: Real) -> Room {
    let x = i as Real;
    Room {
        name: format!("S{}", i + 1),
        rect: Rect::new(Point2::new(x, 0.0), Point2::new(x + 1.0, 1.0)).unwrap(),
        centre: Point2::new(x + 0.5, y),
        cluttering,
    }
}

fn door(a: usize, b: usize, at: Point2, open_probability: Real, state: DoorState) -> Door {
    Door {
        name: format!("D{},{}", a + 1, b + 1),
        circle: Circle::new(at, 0.1).unwrap(),
        open_probability,
        state,
        sectors: [SectorId(a as u32), SectorId(b as u32)],
    }
}

type Layer = TopologicalLayer<Room, Door>;

/// S1 – D1,2 – S2 – D2,3 – S3, S3 == S4 (a link), and a dear door D1,3 straight from S1
/// to S3.
fn corridor() -> Layer {
    let rooms = (0..4).map(|i| room(i, 0.5, 0.0)).collect();
    let doors = vec![
        door(0, 1, Point2::new(1.0, 0.5), 1.0, DoorState::Unknown),
        door(1, 2, Point2::new(2.0, 0.5), 1.0, DoorState::Unknown),
        door(0, 2, Point2::new(1.5, 1.0), 0.1, DoorState::Unknown),
    ];
    Layer::new(
        rooms,
        doors,
        vec![[SectorId(2), SectorId(3)]],
        &DistanceWeight,
    )
    .unwrap()
}

fn sector(i: u32) -> NodeId {
    NodeId::Sector(SectorId(i))
}

fn door_node(i: u32) -> NodeId {
    NodeId::Door(DoorId(i))
}

#[test]
fn costs_paths_and_names_of_a_corridor() {
    let layer = corridor();
    assert_eq!((layer.sector_count(), layer.door_count()), (4, 3));
    assert_eq!(layer.edge_count(), 7);
    assert_eq!(layer.find("D2,3"), Some(door_node(1)));
    assert_eq!(layer.find("S4"), Some(sector(3)));
    assert_eq!(layer.find("S5"), None);
    assert_eq!(layer.name(door_node(2)), Some("D1,3"));
    assert_eq!(layer.name(door_node(3)), None);
    // 0.5 m to each door, 1 m between linked centres
    assert_eq!(layer.shortest_path_cost(sector(0), sector(3)), Some(3.0));
    assert_eq!(
        layer.shortest_path(sector(0), sector(3)).unwrap(),
        vec![
            sector(0),
            door_node(0),
            sector(1),
            door_node(1),
            sector(2),
            sector(3)
        ]
    );
    assert_eq!(layer.shortest_path_cost(sector(2), sector(2)), Some(0.0));
    assert_eq!(
        layer.shortest_path(door_node(1), door_node(1)).unwrap(),
        vec![door_node(1)]
    );
    assert_eq!(layer.shortest_path_cost(sector(0), sector(9)), None);
    assert!(layer.neighbours(door_node(7)).is_empty());
    let row = layer.shortest_path_row(sector(0)).unwrap();
    assert_eq!(row.len(), 7);
    assert_eq!(row[3], 3.0);
    // rows from S3, D2,3 and S1 were asked for
    assert_eq!(layer.cached_path_sources(), 3);
    // each door's edges (its sectors in order), then the link
    let edges: Vec<(NodeId, NodeId)> = layer.edges().map(|(a, b, _)| (a, b)).collect();
    assert_eq!(
        edges,
        vec![
            (sector(0), door_node(0)),
            (sector(1), door_node(0)),
            (sector(1), door_node(1)),
            (sector(2), door_node(1)),
            (sector(0), door_node(2)),
            (sector(2), door_node(2)),
            (sector(2), sector(3)),
        ]
    );
    // the neighbours in the order the edges were listed
    let at_s3: Vec<NodeId> = layer.neighbours(sector(2)).iter().map(|n| n.node).collect();
    assert_eq!(at_s3, vec![door_node(1), door_node(2), sector(3)]);
    assert!(layer.compute_all_shortest_paths() > 0);
    assert_eq!(layer.cached_path_sources(), 7);
}

#[test]
fn a_door_seen_closed_and_open_again() {
    let mut layer = corridor();
    let (s1, s3) = (sector(0), sector(2));
    let _ = layer.compute_all_shortest_paths();
    layer
        .change_door(DoorId(1), |d| d.state = DoorState::Closed, &DistanceWeight)
        .unwrap();
    assert_eq!(layer.edge_weight(sector(1), door_node(1)), None);
    // now through the dear door: (√1.25 + √1.25) m ÷ 0.1
    let dear = layer.shortest_path_cost(s1, s3).unwrap();
    assert!((dear - 20.0 * 1.25_f64.sqrt()).abs() < 1e-9, "{dear}");
    assert_eq!(
        layer.shortest_path(s1, s3).unwrap(),
        vec![s1, door_node(2), s3]
    );
    layer
        .change_door(DoorId(1), |d| d.state = DoorState::Open, &DistanceWeight)
        .unwrap();
    assert_eq!(layer.shortest_path_cost(s1, s3), Some(2.0));
    let fresh = corridor();
    for from in 0..7 {
        let from = NodeId::from_dense_index(from, 4);
        assert_eq!(layer.shortest_path_row(from), fresh.shortest_path_row(from));
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut layer = corridor();
    let unknown = layer.change_door(DoorId(3), |_| {}, &DistanceWeight);
    assert!(matches!(
        unknown,
        Err(Error::UnknownObject {
            kind: "door",
            index: 3,
            ..
        })
    ));
    let moved = layer.change_door(DoorId(0), |d| d.sectors[1] = SectorId(9), &DistanceWeight);
    assert!(matches!(
        moved,
        Err(Error::UnknownObject {
            kind: "sector",
            index: 9,
            ..
        })
    ));
    // the edges are those of before
    assert_eq!(layer.shortest_path_cost(sector(0), sector(3)), Some(3.0));
    let rooms = vec![room(0, 0.5, 0.0)];
    let dangling = vec![door(0, 1, Point2::new(1.0, 0.5), 1.0, DoorState::Unknown)];
    assert!(matches!(
        Layer::new(rooms, dangling, Vec::new(), &DistanceWeight),
        Err(Error::UnknownObject {
            kind: "sector",
            index: 1,
            ..
        })
    ));
    let link = vec![[SectorId(0), SectorId(4)]];
    assert!(Layer::new(vec![room(0, 0.5, 0.0)], Vec::new(), link, &DistanceWeight).is_err());
}

/// A rule that prices the first door's edges NaN: refused, the layer unchanged.
struct NanAtFirstDoor;

impl EdgeWeight<Room, Door> for NanAtFirstDoor {
    fn sector_door(&self, sector: &Room, door: &Door) -> Real {
        if door.name == "D1,2" {
            Real::NAN
        } else {
            DistanceWeight.sector_door(sector, door)
        }
    }

    fn sector_sector(&self, a: &Room, b: &Room) -> Real {
        EdgeWeight::<Room, Door>::sector_sector(&DistanceWeight, a, b)
    }
}

#[test]
fn a_nan_weight_is_refused() {
    let mut layer = corridor();
    let e = layer.reweigh(&NanAtFirstDoor).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidWeight { edge, weight } if *edge == [sector(0), door_node(0)] && weight.is_nan()),
        "{e:?}"
    );
    assert_eq!(layer.shortest_path_cost(sector(0), sector(3)), Some(3.0));
    let rooms = (0..2).map(|i| room(i, 0.5, 0.0)).collect();
    let doors = vec![door(0, 1, Point2::new(1.0, 0.5), 1.0, DoorState::Unknown)];
    assert!(Layer::new(rooms, doors, Vec::new(), &NanAtFirstDoor).is_err());
}

/// The least costs from `source` by Bellman–Ford over the layer's own edges: the least
/// left-to-right sum over all paths, which a Dijkstra gives bit for bit.
fn bellman_ford(layer: &Layer, source: usize) -> Vec<Real> {
    let s = layer.sector_count();
    let n = layer.node_count();
    let mut cost = vec![Real::INFINITY; n];
    cost[source] = 0.0;
    for _ in 0..n {
        for u in 0..n {
            for nb in layer.neighbours(NodeId::from_dense_index(u, s)) {
                let v = nb.node.dense_index(s);
                cost[v] = cost[v].min(cost[u] + nb.weight);
            }
        }
    }
    cost
}

/// A door change: which door, and its new state or open probability.
#[derive(Debug, Clone)]
enum Change {
    State(usize, DoorState),
    Probability(usize, Real),
}

fn state() -> impl Strategy<Value = DoorState> {
    prop_oneof![
        Just(DoorState::Unknown),
        Just(DoorState::Open),
        Just(DoorState::Closed)
    ]
}

fn probability() -> impl Strategy<Value = Real> {
    prop_oneof![Just(0.0), Just(1.0), 0.01..1.0]
}

/// Sectors (centre heights and clutter), doors (two distinct sectors, a point on the
/// unit square's boundary, o, state), links, then door changes with rows read between
/// them.
#[allow(clippy::type_complexity, reason = "a test strategy's tuple")]
fn world() -> impl Strategy<
    Value = (
        Vec<(Real, Real)>,
        Vec<(usize, usize, Real, Real, DoorState)>,
        Vec<(usize, usize)>,
        Vec<(Change, Vec<usize>)>,
    ),
> {
    (2usize..8).prop_flat_map(|n| {
        let rooms = prop::collection::vec((0.1..0.9, 0.0..2.0), n);
        let doors = prop::collection::vec((0..n, 1..n, 0.0..1.0, probability(), state()), 0..12);
        let links = prop::collection::vec((0..n, 1..n), 0..3);
        let change = prop_oneof![
            (0usize..12, state()).prop_map(|(d, s)| Change::State(d, s)),
            (0usize..12, probability()).prop_map(|(d, p)| Change::Probability(d, p)),
        ];
        let changes =
            prop::collection::vec((change, prop::collection::vec(0usize..20, 0..4)), 0..10);
        (rooms, doors, links, changes)
    })
}

proptest! {
    /// After any door changes, the rows a layer kept up to date are a fresh layer's bit
    /// for bit, its paths are a fresh layer's, each path's weights add up to its cost
    /// exactly, and the costs are the least over all paths (Bellman–Ford).
    #[test]
    fn kept_rows_are_fresh_rows((rooms, doors, links, changes) in world()) {
        let n = rooms.len();
        let rooms: Vec<Room> = rooms
            .iter()
            .enumerate()
            .map(|(i, &(y, c))| room(i, y, c))
            .collect();
        let doors: Vec<Door> = doors
            .iter()
            .map(|&(a, k, t, o, s)| {
                let b = (a + k) % n;
                let (lo, hi) = (a.min(b), a.max(b));
                // on the shared edge x = lo + 1 when neighbours, else anywhere on top
                let at = Point2::new(lo as Real + 1.0, t);
                door(lo, hi, if hi == lo + 1 { at } else { Point2::new(lo as Real + t, 1.0) }, o, s)
            })
            .collect();
        let links: Vec<[SectorId; 2]> = links
            .iter()
            .map(|&(a, k)| [SectorId(a as u32), SectorId(((a + k) % n) as u32)])
            .collect();
        let mut layer = Layer::new(rooms, doors, links, &DistanceWeight).unwrap();
        let nodes = layer.node_count();
        for (change, reads) in changes {
            for r in reads {
                let _ = layer.shortest_path_row(NodeId::from_dense_index(r % nodes, n));
            }
            match change {
                Change::State(d, s) => {
                    let r = layer.change_door(DoorId(d as u32), |x| x.state = s, &DistanceWeight);
                    prop_assert_eq!(r.is_ok(), d < layer.door_count());
                }
                Change::Probability(d, p) => {
                    let r = layer.change_door(DoorId(d as u32), |x| x.open_probability = p, &DistanceWeight);
                    prop_assert_eq!(r.is_ok(), d < layer.door_count());
                }
            }
            let fresh = Layer::new(
                layer.sectors().to_vec(),
                layer.doors().to_vec(),
                layer.links().to_vec(),
                &DistanceWeight,
            )
            .unwrap();
            for i in 0..nodes {
                let from = NodeId::from_dense_index(i, n);
                let kept: Vec<u64> = layer.shortest_path_row(from).unwrap().iter().map(|c| c.to_bits()).collect();
                let new: Vec<u64> = fresh.shortest_path_row(from).unwrap().iter().map(|c| c.to_bits()).collect();
                prop_assert_eq!(&kept, &new);
                let least: Vec<u64> = bellman_ford(&fresh, i).iter().map(|c| c.to_bits()).collect();
                prop_assert_eq!(&kept, &least);
                for j in 0..nodes {
                    let to = NodeId::from_dense_index(j, n);
                    let path = layer.shortest_path(from, to);
                    prop_assert_eq!(&path, &fresh.shortest_path(from, to));
                    let Some(path) = path else {
                        prop_assert!(layer.shortest_path_cost(from, to).is_none());
                        continue;
                    };
                    let sum = path
                        .windows(2)
                        .map(|w| layer.edge_weight(w[0], w[1]).unwrap())
                        .fold(0.0, |a, w| a + w);
                    prop_assert_eq!(Some(sum), layer.shortest_path_cost(from, to));
                }
            }
        }
    }
}
