//! Where a sector is cut: strips across its long axis, of equal area (its rectangle's,
//! or its cells' when the world gives them).

use super::SplitParams;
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

/// How one sector is cut: the axis and the interior cut coordinates (ascending; empty
/// when the sector stays whole), and its pieces (one, itself, when whole).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Cut {
    pub(super) axis: Axis,
    pub(super) cuts: Vec<Real>,
    pub(super) pieces: Vec<Piece>,
}

impl Cut {
    /// Which piece holds coordinate `t` along the axis: piece i spans
    /// `[cut_{i-1}, cut_i)`, the first from −∞, the last to +∞.
    pub(super) fn piece_at(&self, t: Real) -> usize {
        self.cuts.partition_point(|&c| c <= t)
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
    let k = part_count(params, area, hi - lo);
    let whole = |cells| Cut {
        axis,
        cuts: Vec::new(),
        pieces: vec![Piece { attributes, cells }],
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
            Cut { axis, cuts, pieces }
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
    let rect = attributes.rect;
    let (lo, hi) = axis.extent(&rect);
    let origin = axis.of(mask.bounds().min);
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
        let cuts: Vec<Real> = breaks
            .iter()
            .map(|&b| (origin + b as Real * cell).clamp(lo, hi))
            .collect();
        if cuts.windows(2).any(|w| w[1] <= w[0]) || cuts.iter().any(|&c| c <= lo || c >= hi) {
            continue;
        }
        let mut pieces = Vec::with_capacity(parts);
        for (w, (a, b)) in edges.windows(2).zip(bounds(lo, hi, &cuts)) {
            let sub = lines_of(mask, axis, w[0], w[1])?;
            let strip = axis.strip(&rect, a, b);
            let centre = sub
                .nearest_inside(strip.centre())
                .unwrap_or_else(|| strip.centre());
            pieces.push(Piece {
                attributes: SectorAttributes {
                    rect: strip,
                    centre,
                    ..attributes
                },
                cells: Some(sub),
            });
        }
        return Some(Cut { axis, cuts, pieces });
    }
    None
}

/// The lines `[from, to)` of `mask` across `axis`, as a mask of their own.
fn lines_of(mask: &CellMask, axis: Axis, from: usize, to: usize) -> Option<CellMask> {
    let (nx, ny) = mask.size();
    let cell = mask.cell();
    let min = mask.bounds().min;
    match axis {
        Axis::Y => {
            let inside = (from..to)
                .flat_map(|j| (0..nx).map(move |i| (i, j)))
                .map(|(i, j)| mask.cell_inside(i, j))
                .collect();
            CellMask::new(
                Point2::new(min.x, min.y + from as Real * cell),
                cell,
                nx,
                to - from,
                inside,
            )
            .ok()
        }
        Axis::X => {
            let inside = (0..ny)
                .flat_map(|j| (from..to).map(move |i| (i, j)))
                .map(|(i, j)| mask.cell_inside(i, j))
                .collect();
            CellMask::new(
                Point2::new(min.x + from as Real * cell, min.y),
                cell,
                to - from,
                ny,
                inside,
            )
            .ok()
        }
    }
}
