//! A segmented map as a world: the grid's geometry, sectors from the rooms, doors from
//! the passages between them, the sector–door graph and its shortest paths.

use crate::doors::{self, FoundDoor};
use crate::error::Error;
use crate::geometry::SolidCells;
use crate::grid::{Cell, OccupancyGrid, clearance_of};
use crate::segment::{Segmentation, components};
use sweep_core::{
    Circle, DistanceWeight, DoorId, DoorObservation, DoorState, Point2, Real, Rect, SectorId,
    Surface, TopologicalLayer, Vector2,
};

const NO_DOOR: u32 = u32::MAX;

/// A sector of a segmented map: one room of the segmentation.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MapSector {
    /// "S1", "S2", … (label k is "Sk", sector id k − 1).
    pub name: String,
    /// The bounding box of the room's cells (in meters).
    pub rect: Rect,
    /// The room's most open point: its cell farthest from any obstacle (in meters).
    pub centre: Point2,
    /// Cluttering c: cells of the obstacles that stand inside the room (touching no
    /// other room and not the map's border), over the room's cells plus those.
    pub cluttering: Real,
    /// Free area (in m²).
    pub area: Real,
}

/// A door of a segmented map: a stretch of border between two rooms.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MapDoor {
    /// "Da,b" (with "_1", "_2", … when two rooms share several doors).
    pub name: String,
    /// The paper's door circle: centred on the border, radius half the width.
    pub circle: Circle,
    /// The width of the passage (in meters).
    pub width: Real,
    /// The two sectors it joins.
    pub sectors: [SectorId; 2],
    /// Prior probability of being open (default 1).
    pub open_probability: Real,
    /// What has been observed.
    pub state: DoorState,
    cells: Vec<usize>,
}

impl MapDoor {
    /// The doorway cells (image indices) that become solid when the door is closed.
    #[must_use]
    pub fn cells(&self) -> &[usize] {
        &self.cells
    }
}

// Their names and attributes, as sweep-core's topological layer reads them.
sweep_core::topology_records!(sector: MapSector, door: MapDoor);

/// A segmented occupancy grid: a world with [`Topology`](sweep_core::Topology),
/// [`Geometry`](sweep_core::Geometry) and
/// [`DoorObservation`].
///
/// Edge weights follow DESIGN.md's rule: the distance between the sector's centre and
/// the door's centre × (1 + c of the sector) ÷ the door's effective open probability;
/// an edge at a closed door is absent, and its doorway cells are solid to the geometry
/// (surface [`Surface::ClosedDoor`]). Sectors, doors, the weighted graph and its
/// shortest paths are sweep-core's [`TopologicalLayer`], as for `sweep-world`'s `World`:
/// one Dijkstra row per source node on first use, brought up to date when a door is
/// observed.
#[derive(Clone)]
pub struct SegmentedMap {
    grid: OccupancyGrid,
    labels: Vec<u16>,
    /// The rooms, the doors between them, their edges (DESIGN.md's distance rule) and
    /// the cached shortest paths.
    topology: TopologicalLayer<MapSector, MapDoor>,
    door_of_cell: Vec<u32>,
    clearance: Vec<f32>,
    /// Each sector's cells, made on first use: the labels do not change, and a mission
    /// asks for a sector's cells at every operator that starts in it (each second of a
    /// robot's `Wait`).
    sector_masks: Vec<std::sync::OnceLock<Option<sweep_core::CellMask>>>,
}

impl core::fmt::Debug for SegmentedMap {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SegmentedMap")
            .field("width", &self.grid.width())
            .field("height", &self.grid.height())
            .field("resolution", &self.grid.resolution())
            .field("sectors", &self.sectors())
            .field("doors", &self.doors())
            .finish_non_exhaustive()
    }
}

impl SegmentedMap {
    /// The world of `grid` segmented by `segmentation`.
    ///
    /// # Errors
    ///
    /// [`Error::SizeMismatch`] when the segmentation does not have the grid's size,
    /// [`Error::NotEnoughSpace`] when it has no room.
    pub fn new(grid: OccupancyGrid, segmentation: &Segmentation) -> Result<Self, Error> {
        Self::from_labels(grid, &segmentation.labels)
    }

    /// The world of `grid` with room labels (image order, 0 = no room; they are
    /// renumbered 1..=k by first cell). Labels on cells that are not free are ignored.
    ///
    /// # Errors
    ///
    /// As [`SegmentedMap::new`].
    pub fn from_labels(grid: OccupancyGrid, labels: &[u16]) -> Result<Self, Error> {
        let (w, h) = (grid.width(), grid.height());
        if labels.len() != w * h {
            return Err(Error::SizeMismatch {
                what: "labels".into(),
                got: (labels.len(), 1),
                expected: (w, h),
            });
        }
        let free = grid.free_mask();
        let masked: Vec<u16> = labels
            .iter()
            .zip(&free)
            .map(|(&l, &f)| if f { l } else { 0 })
            .collect();
        let seg = Segmentation::from_labels(w, h, masked)?;
        if seg.room_count == 0 {
            return Err(Error::NotEnoughSpace("the segmentation has no room".into()));
        }
        let labels = seg.labels;
        let res = grid.resolution();
        let found: Vec<FoundDoor> = doors::detect(&labels, w, h);
        let mut door_of_cell = vec![NO_DOOR; w * h];
        let mut solid_if_closed: Vec<bool> =
            grid.cells().iter().map(|&c| c != Cell::Free).collect();
        for (d, door) in found.iter().enumerate() {
            for &i in &door.cells {
                door_of_cell[i] = d as u32;
                solid_if_closed[i] = true;
            }
        }
        let clearance = clearance_of(&solid_if_closed, w, h);
        let sectors = sectors_of(&grid, &labels, seg.room_count);
        let mut names_used: std::collections::BTreeMap<(u16, u16), usize> =
            std::collections::BTreeMap::new();
        for d in &found {
            *names_used.entry((d.rooms[0], d.rooms[1])).or_default() += 1;
        }
        let mut numbering: std::collections::BTreeMap<(u16, u16), usize> =
            std::collections::BTreeMap::new();
        let doors: Vec<MapDoor> = found
            .into_iter()
            .map(|d| {
                let key = (d.rooms[0], d.rooms[1]);
                let k = numbering.entry(key).or_default();
                *k += 1;
                let base = format!("D{},{}", key.0, key.1);
                let name = if names_used[&key] > 1 {
                    format!("{base}_{k}")
                } else {
                    base
                };
                let width = d.width_cells * res;
                MapDoor {
                    name,
                    circle: Circle {
                        centre: grid.cell_centre(d.centre % w, d.centre / w),
                        radius: 0.5 * width,
                    },
                    width,
                    sectors: [
                        SectorId(u32::from(key.0) - 1),
                        SectorId(u32::from(key.1) - 1),
                    ],
                    open_probability: 1.0,
                    state: DoorState::Unknown,
                    cells: d.cells,
                }
            })
            .collect();
        let topology = TopologicalLayer::new(sectors, doors, Vec::new(), &DistanceWeight)
            .map_err(|source| Error::Topology { source })?;
        let sector_masks = (0..topology.sectors().len())
            .map(|_| std::sync::OnceLock::new())
            .collect();
        Ok(Self {
            grid,
            labels,
            topology,
            door_of_cell,
            clearance,
            sector_masks,
        })
    }

    /// Segments `grid` with `segmenter` and builds its world.
    ///
    /// # Errors
    ///
    /// What the segmenter reports, and as [`SegmentedMap::new`].
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_map::{FloorPlanGenerator, SegmentedMap, VoronoiSegmenter};
    /// use sweep_core::Topology;
    /// let plan = FloorPlanGenerator::new(1).generate().unwrap();
    /// let map = SegmentedMap::segment(plan.plain, &VoronoiSegmenter::default()).unwrap();
    /// assert!(map.sector_count() > 1);
    /// ```
    pub fn segment(grid: OccupancyGrid, segmenter: &impl crate::Segmenter) -> Result<Self, Error> {
        let seg = segmenter.segment(&grid)?;
        Self::new(grid, &seg)
    }

    /// The underlying grid.
    #[must_use]
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// Room labels in image order (0 = no room, k = sector k − 1).
    #[must_use]
    pub fn labels(&self) -> &[u16] {
        &self.labels
    }

    /// The sectors.
    #[must_use]
    pub fn sectors(&self) -> &[MapSector] {
        self.topology.sectors()
    }

    /// The doors.
    #[must_use]
    pub fn doors(&self) -> &[MapDoor] {
        self.topology.doors()
    }

    /// The topological layer: sectors, doors, the weighted graph and its cached
    /// shortest paths.
    #[must_use]
    pub fn topological_layer(&self) -> &TopologicalLayer<MapSector, MapDoor> {
        &self.topology
    }

    /// The sector whose room holds `p` (a label lookup, O(1)); `None` outside every room.
    #[must_use]
    pub fn sector_at(&self, p: Point2) -> Option<SectorId> {
        let (col, row) = self.grid.cell_at(p)?;
        let l = self.labels[row * self.grid.width() + col];
        (l != 0).then(|| SectorId(u32::from(l) - 1))
    }

    /// The cells of sector `id`'s room (its label) in its bounding box, at the grid's
    /// resolution; `None` for an unknown sector.
    #[must_use]
    pub fn sector_cells(&self, id: SectorId) -> Option<sweep_core::CellMask> {
        self.sector_masks
            .get(id.index())?
            .get_or_init(|| self.make_sector_cells(id))
            .clone()
    }

    /// [`sector_cells`](Self::sector_cells), made from the labels.
    fn make_sector_cells(&self, id: SectorId) -> Option<sweep_core::CellMask> {
        let sector = self.sectors().get(id.index())?;
        let res = self.grid.resolution();
        let label = u16::try_from(id.index() + 1).ok()?;
        let nx = (sector.rect.width() / res).round().max(1.0) as usize;
        let ny = (sector.rect.height() / res).round().max(1.0) as usize;
        let mut inside = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let centre = sweep_core::cell_centre(sector.rect.min, res, i, j);
                let here = self.grid.cell_at(centre);
                inside.push(
                    here.is_some_and(|(col, row)| {
                        self.labels[row * self.grid.width() + col] == label
                    }),
                );
            }
        }
        sweep_core::CellMask::new(sector.rect.min, res, nx, ny, inside).ok()
    }

    /// Sets a door's prior probability of being open; `false` for an unknown door or a
    /// probability outside [0, 1]. Weights and paths are brought up to date.
    pub fn set_open_probability(&mut self, door: DoorId, probability: Real) -> bool {
        if door.index() >= self.doors().len() || !(0.0..=1.0).contains(&probability) {
            return false;
        }
        self.topology
            .change_door(door, |d| d.open_probability = probability, &DistanceWeight)
            .is_ok()
    }
}

/// Sectors from labels: bounding boxes, most open cells, clutter.
fn sectors_of(grid: &OccupancyGrid, labels: &[u16], rooms: usize) -> Vec<MapSector> {
    let (w, h) = (grid.width(), grid.height());
    let res = grid.resolution();
    let clearance = grid.clearance();
    let mut bbox = vec![(usize::MAX, usize::MAX, 0usize, 0usize); rooms + 1];
    let mut best = vec![(f32::NEG_INFINITY, 0usize); rooms + 1];
    let mut cells = vec![0usize; rooms + 1];
    for (i, &l) in labels.iter().enumerate() {
        if l == 0 {
            continue;
        }
        let l = usize::from(l);
        let (x, y) = (i % w, i / w);
        let b = &mut bbox[l];
        *b = (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y));
        cells[l] += 1;
        if clearance[i] > best[l].0 {
            best[l] = (clearance[i], i);
        }
    }
    // Obstacles standing inside one room: occupied components touching only that room.
    let occupied: Vec<bool> = grid.cells().iter().map(|&c| c == Cell::Occupied).collect();
    let (blob, sizes) = components(&occupied, w, h, true);
    let mut owner = vec![0u32; sizes.len()]; // 0 unseen, room+1, or u32::MAX for many/border
    for (i, &b) in blob.iter().enumerate() {
        if b == 0 {
            continue;
        }
        let (x, y) = (i % w, i / w);
        let b = b as usize;
        if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
            owner[b] = u32::MAX;
            continue;
        }
        for j in [i - 1, i + 1, i - w, i + w] {
            let c = grid.cells()[j];
            if c == Cell::Unknown {
                owner[b] = u32::MAX;
            }
            let l = u32::from(labels[j]);
            if l != 0 && owner[b] != u32::MAX {
                owner[b] = if owner[b] == 0 || owner[b] == l {
                    l
                } else {
                    u32::MAX
                };
            }
        }
    }
    let mut clutter = vec![0usize; rooms + 1];
    for (b, &o) in owner.iter().enumerate().skip(1) {
        if o != 0 && o != u32::MAX {
            clutter[o as usize] += sizes[b];
        }
    }
    (1..=rooms)
        .map(|l| {
            let (x0, y0, x1, y1) = bbox[l];
            let min = grid.cell_centre(x0, y1) - Vector2::repeat(0.5 * res);
            let max = grid.cell_centre(x1, y0) + Vector2::repeat(0.5 * res);
            let c = best[l].1;
            MapSector {
                name: format!("S{l}"),
                rect: Rect { min, max },
                centre: grid.cell_centre(c % w, c / w),
                cluttering: clutter[l] as Real / (cells[l] + clutter[l]).max(1) as Real,
                area: cells[l] as Real * res * res,
            }
        })
        .collect()
}

impl SolidCells for SegmentedMap {
    fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    #[inline]
    fn surface(&self, index: usize) -> Option<Surface> {
        if self.grid.cells()[index] != Cell::Free {
            return Some(Surface::Wall);
        }
        let d = self.door_of_cell[index];
        (d != NO_DOOR && self.doors()[d as usize].state == DoorState::Closed)
            .then_some(Surface::ClosedDoor(DoorId(d)))
    }

    fn clearance(&self) -> &[f32] {
        &self.clearance
    }
}

// `Geometry for SegmentedMap` is the grid's, with closed doors solid: `geometry.rs`
// implements it for every `SolidCells`.

sweep_core::forward_topology!(impl[] SegmentedMap => |m| &m.topology; {
    /// The label under `p` (O(1)); the default would test the rooms' bounding boxes,
    /// which overlap for rooms that are not rectangles.
    fn sector_at(&self, p: Point2) -> Option<SectorId> {
        SegmentedMap::sector_at(self, p)
    }

    /// The room's own cells in its bounding box, at the grid's resolution: its bounding
    /// box also holds parts of the corridor and of its neighbours.
    fn sector_cells(&self, id: SectorId) -> Option<sweep_core::CellMask> {
        SegmentedMap::sector_cells(self, id)
    }
});

impl DoorObservation for SegmentedMap {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        let Some(d) = self.doors().get(door.index()) else {
            return false;
        };
        d.state == state
            || self
                .topology
                .change_door(door, |d| d.state = state, &DistanceWeight)
                .is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FloorPlanGenerator, VoronoiSegmenter};

    #[test]
    fn a_sectors_cells_made_once_are_the_cells_its_label_gives() {
        let plan = FloorPlanGenerator::new(3).generate().unwrap();
        let map = SegmentedMap::segment(plan.plain, &VoronoiSegmenter::default()).unwrap();
        assert!(map.sectors().len() > 1);
        for s in 0..map.sectors().len() {
            let id = SectorId(u32::try_from(s).unwrap());
            let cells = map.sector_cells(id).expect("a room's cells");
            // asked again, and of a clone: the same mask, as the labels make it
            assert_eq!(map.sector_cells(id), Some(cells.clone()));
            assert_eq!(map.clone().sector_cells(id), Some(cells.clone()));
            assert_eq!(map.make_sector_cells(id), Some(cells.clone()));
            assert!(cells.inside_count() > 0);
            let (origin, res) = (cells.bounds().min, cells.cell());
            let (columns, rows) = cells.size();
            for j in 0..rows {
                for i in 0..columns {
                    let centre = sweep_core::cell_centre(origin, res, i, j);
                    assert_eq!(cells.cell_inside(i, j), map.sector_at(centre) == Some(id));
                }
            }
        }
        let unknown = SectorId(u32::try_from(map.sectors().len()).unwrap());
        assert!(map.sector_cells(unknown).is_none());
    }
}
