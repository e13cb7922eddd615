//! Where a sector is cut: strips across its long axis, of equal area (its rectangle's,
//! or its cells' when the world gives them; then each strip's connected pieces, the
//! small ones merged, see [`super::parts`]).

use super::SplitParams;
use super::parts::{Labels, PartCells};
use sweep_core::{CellMask, Point2, Real, Rect, SectorAttributes};

/// The axis a sector is cut along: strips follow one another along it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Axis {
    /// Strips side by side in x (cuts are vertical lines x = const).
    X,
    /// Strips one above the other in y (cuts are horizontal lines y = const).
    Y,
}

impl Axis {
    /// The long axis of `rect` (y for a square).
    pub(super) fn long_of(rect: &Rect) -> Self {
        if rect.width() > rect.height() {
            Self::X
        } else {
            Self::Y
        }
    }

    /// The coordinate of `p` along the axis.
    pub(super) fn of(self, p: Point2) -> Real {
        match self {
            Self::X => p.x,
            Self::Y => p.y,
        }
    }

    /// The coordinate of `p` across the axis.
    fn other(self, p: Point2) -> Real {
        match self {
            Self::X => p.y,
            Self::Y => p.x,
        }
    }

    /// `rect`'s extent along the axis.
    fn extent(self, rect: &Rect) -> (Real, Real) {
        match self {
            Self::X => (rect.min.x, rect.max.x),
            Self::Y => (rect.min.y, rect.max.y),
        }
    }

    /// `rect` cut to `[lo, hi]` along the axis.
    fn strip(self, rect: &Rect, lo: Real, hi: Real) -> Rect {
        match self {
            Self::X => Rect {
                min: Point2::new(lo, rect.min.y),
                max: Point2::new(hi, rect.max.y),
            },
            Self::Y => Rect {
                min: Point2::new(rect.min.x, lo),
                max: Point2::new(rect.max.x, hi),
            },
        }
    }
}

/// One part of a cut sector.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Piece {
    pub(super) attributes: SectorAttributes,
    pub(super) cells: Option<CellMask>,
}

/// How one sector is cut: the axis and, for a sector without cells, the interior cut
/// coordinates of its strips (ascending; empty when the sector stays whole or is cut by
/// its cells, whose pieces carry their cells), its pieces (one, itself, when whole) and
/// which pieces touch (index pairs, the smaller first, ascending).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Cut {
    pub(super) axis: Axis,
    pub(super) cuts: Vec<Real>,
    pub(super) pieces: Vec<Piece>,
    pub(super) links: Vec<(usize, usize)>,
}

impl Cut {
    /// Which piece holds `p`: without cells, piece i spans `[cut_{i-1}, cut_i)` along
    /// the axis, the first from −∞, the last to +∞; with cells, the piece whose cells
    /// hold `p`, else the one with an inside cell nearest `p`.
    pub(super) fn piece_holding(&self, p: Point2) -> usize {
        let with_cells = || {
            self.pieces
                .iter()
                .enumerate()
                .filter_map(|(k, piece)| Some((k, piece.cells.as_ref()?)))
        };
        if let Some((k, _)) = with_cells().find(|(_, cells)| cells.contains(p)) {
            return k;
        }
        with_cells()
            .filter_map(|(k, cells)| cells.nearest_inside(p).map(|q| ((q - p).norm(), k)))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map_or_else(
                || self.cuts.partition_point(|&c| c <= self.axis.of(p)),
                |(_, k)| k,
            )
    }
}

/// How many parts of `area` (m²) spread over `length` (m) along the axis `params` allow.
fn part_count(params: &SplitParams, area: Real, length: Real) -> usize {
    if area.is_nan() || area <= params.max_area {
        return 1;
    }
    let by_area = (area / params.max_area).ceil();
    let by_width = (length / params.min_width).floor();
    by_area.min(by_width).min(super::MAX_PARTS as Real).max(1.0) as usize
}

/// Cuts a sector of `attributes` (and `cells`, when the world gives them) as `params`
/// say.
pub(super) fn cut(
    params: &SplitParams,
    attributes: SectorAttributes,
    cells: Option<CellMask>,
) -> Cut {
    let rect = attributes.rect;
    let axis = Axis::long_of(&rect);
    let (lo, hi) = axis.extent(&rect);
    let area = cells.as_ref().map_or_else(|| rect.area(), CellMask::area);
    // A corridor (narrower on average than `corridor_width`) stays whole: robots pass
    // through it, and a chain of parts would make every passage a chain of `GoTo`s,
    // each stopping at a part's centre.
    let corridor = area / (hi - lo) < params.corridor_width;
    let k = if corridor {
        1
    } else {
        part_count(params, area, hi - lo)
    };
    let whole = |cells| Cut {
        axis,
        cuts: Vec::new(),
        pieces: vec![Piece { attributes, cells }],
        links: Vec::new(),
    };
    if k < 2 {
        return whole(cells);
    }
    match cells {
        None => {
            let step = (hi - lo) / k as Real;
            let cuts: Vec<Real> = (1..k).map(|i| lo + i as Real * step).collect();
            let pieces = bounds(lo, hi, &cuts)
                .map(|(a, b)| {
                    let strip = axis.strip(&rect, a, b);
                    Piece {
                        attributes: SectorAttributes {
                            rect: strip,
                            centre: strip.centre(),
                            ..attributes
                        },
                        cells: None,
                    }
                })
                .collect();
            let links = (1..k).map(|i| (i - 1, i)).collect();
            Cut {
                axis,
                cuts,
                pieces,
                links,
            }
        }
        Some(mask) => {
            cut_cells(params, attributes, &mask, axis, k).unwrap_or_else(|| whole(Some(mask)))
        }
    }
}

/// The `[a, b]` spans of the pieces between `lo`, the cuts and `hi`.
fn bounds(lo: Real, hi: Real, cuts: &[Real]) -> impl Iterator<Item = (Real, Real)> + '_ {
    let starts = std::iter::once(lo).chain(cuts.iter().copied());
    let ends = cuts.iter().copied().chain(std::iter::once(hi));
    starts.zip(ends)
}

/// Cuts the cells of `mask` into `k` (or fewer) runs of whole lines across `axis`, of
/// about equal cell counts, each at least `params.min_width` long; `None` when fewer
/// than two runs are left.
fn cut_cells(
    params: &SplitParams,
    attributes: SectorAttributes,
    mask: &CellMask,
    axis: Axis,
    k: usize,
) -> Option<Cut> {
    let (nx, ny) = mask.size();
    let cell = mask.cell();
    let lines = if axis == Axis::X { nx } else { ny };
    let count = |line: usize| match axis {
        Axis::X => (0..ny).filter(|&j| mask.cell_inside(line, j)).count(),
        Axis::Y => (0..nx).filter(|&i| mask.cell_inside(i, line)).count(),
    };
    let per_line: Vec<usize> = (0..lines).map(count).collect();
    let total: usize = per_line.iter().sum();
    let min_lines = (params.min_width / cell).ceil().max(1.0) as usize;
    for parts in (2..=k).rev() {
        // the first line at which the running count reaches i / parts of the total
        let mut breaks = Vec::with_capacity(parts - 1);
        let mut running = 0usize;
        let mut next = 1usize;
        for (line, &c) in per_line.iter().enumerate() {
            if next < parts && running * parts >= next * total && running > 0 {
                breaks.push(line);
                next += 1;
            }
            running += c;
        }
        let edges: Vec<usize> = std::iter::once(0)
            .chain(breaks.iter().copied())
            .chain(std::iter::once(lines))
            .collect();
        let runs_ok = breaks.len() == parts - 1
            && edges
                .windows(2)
                .all(|w| w[1] - w[0] >= min_lines && per_line[w[0]..w[1]].iter().any(|&c| c > 0));
        if !runs_ok {
            continue;
        }
        if let Some(cut) = connected_pieces(params, attributes, mask, axis, &edges) {
            return Some(cut);
        }
    }
    None
}

/// The pieces of the strips between `edges` (line indices across `axis`): each strip's
/// 4-connected pieces, those under a quarter of `params.max_area` merged into the
/// neighbour they share most border with (and more while there are more than
/// [`super::MAX_PARTS`]), ordered along the axis; `None` when one piece is left or
/// they do not all join.
fn connected_pieces(
    params: &SplitParams,
    attributes: SectorAttributes,
    mask: &CellMask,
    axis: Axis,
    edges: &[usize],
) -> Option<Cut> {
    let strip_of_line = |line: usize| edges.partition_point(|&e| e <= line);
    let mut labels = Labels::pieces_of_strips(
        mask,
        |i, j| match axis {
            Axis::X => strip_of_line(i),
            Axis::Y => strip_of_line(j),
        },
        params.neck_width / mask.cell(),
    );
    let cell_area = mask.cell() * mask.cell();
    let small = (0.25 * params.max_area / cell_area).ceil() as usize;
    labels.merge_small(small, super::MAX_PARTS);
    if labels.count() < 2 {
        return None;
    }
    let mut parts: Vec<(usize, PartCells)> =
        labels.part_cells(mask)?.into_iter().enumerate().collect();
    parts.sort_by(|(a, pa), (b, pb)| {
        let key = |p: &PartCells| (axis.of(p.centroid), axis.other(p.centroid));
        let (ka, kb) = (key(pa), key(pb));
        ka.0.total_cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(a.cmp(b))
    });
    let mut order = vec![0; parts.len()];
    for (rank, (label, _)) in parts.iter().enumerate() {
        order[*label] = rank;
    }
    let mut links: Vec<(usize, usize)> = labels
        .borders()
        .keys()
        .map(|&(a, b)| {
            let (x, y) = (order[a as usize], order[b as usize]);
            (x.min(y), x.max(y))
        })
        .collect();
    // (renumbering the parts does not change whether their links join them all)
    if !labels.connected(&links) {
        return None;
    }
    links.sort_unstable();
    let pieces = parts
        .into_iter()
        .map(|(_, part)| {
            let centre = part
                .mask
                .nearest_inside(part.centroid)
                .unwrap_or(part.centroid);
            Piece {
                attributes: SectorAttributes {
                    rect: part.rect,
                    centre,
                    ..attributes
                },
                cells: Some(part.mask),
            }
        })
        .collect();
    Some(Cut {
        axis,
        cuts: Vec::new(),
        pieces,
        links,
    })
}
