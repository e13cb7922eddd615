//! Door detection from a segmentation: every stretch of border between two rooms is a
//! door (a passage between two sectors), with its centre, width and doorway cells.

use crate::segment::components;
use std::collections::BTreeMap;

/// A door found between two rooms (labels `rooms[0] < rooms[1]`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FoundDoor {
    pub(crate) rooms: [u16; 2],
    /// Cells of room `rooms[0]` that touch room `rooms[1]` (image indices): closing
    /// the door makes them solid.
    pub(crate) cells: Vec<usize>,
    /// The cell nearest the middle of the stretch (image index).
    pub(crate) centre: usize,
    /// Length of the stretch (in cells).
    pub(crate) width_cells: f64,
}

/// The doors of a label image (image order, 0 = no room).
pub(crate) fn detect(labels: &[u16], width: usize, height: usize) -> Vec<FoundDoor> {
    let mut sides: BTreeMap<(u16, u16), Vec<usize>> = BTreeMap::new();
    for (i, &a) in labels.iter().enumerate() {
        if a == 0 {
            continue;
        }
        let (x, y) = (i % width, i / width);
        let mut near = [0u16; 4];
        if x > 0 {
            near[0] = labels[i - 1];
        }
        if x + 1 < width {
            near[1] = labels[i + 1];
        }
        if y > 0 {
            near[2] = labels[i - width];
        }
        if y + 1 < height {
            near[3] = labels[i + width];
        }
        let mut pushed: Vec<u16> = Vec::new();
        for b in near {
            if b > a && !pushed.contains(&b) {
                sides.entry((a, b)).or_default().push(i);
                pushed.push(b);
            }
        }
    }
    let mut doors = Vec::new();
    let mut mask = vec![false; labels.len()];
    for ((a, b), cells) in sides {
        for &i in &cells {
            mask[i] = true;
        }
        // Stretches: 8-connected runs of border cells (computed on a bounding window).
        let (x0, y0, x1, y1) = cell_bounds(&cells, width);
        let (ww, wh) = (x1 - x0 + 1, y1 - y0 + 1);
        let local: Vec<bool> = (0..ww * wh)
            .map(|k| mask[(y0 + k / ww) * width + x0 + k % ww])
            .collect();
        let (comp, sizes) = components(&local, ww, wh, true);
        let mut groups: Vec<Vec<usize>> = vec![Vec::new(); sizes.len()];
        for (k, &c) in comp.iter().enumerate() {
            if c != 0 {
                groups[c as usize].push((y0 + k / ww) * width + x0 + k % ww);
            }
        }
        for &i in &cells {
            mask[i] = false;
        }
        for group in groups.into_iter().filter(|g| !g.is_empty()) {
            let n = group.len() as f64;
            let (mx, my) = group.iter().fold((0.0, 0.0), |(sx, sy), &i| {
                (sx + (i % width) as f64, sy + (i / width) as f64)
            });
            let (mx, my) = (mx / n, my / n);
            let centre = *group
                .iter()
                .min_by(|&&p, &&q| {
                    let dp = ((p % width) as f64 - mx).powi(2) + ((p / width) as f64 - my).powi(2);
                    let dq = ((q % width) as f64 - mx).powi(2) + ((q / width) as f64 - my).powi(2);
                    dp.total_cmp(&dq).then(p.cmp(&q))
                })
                .unwrap_or(&group[0]);
            // Width: the largest distance between two cells of the stretch, plus one.
            let (gx0, gy0, gx1, gy1) = cell_bounds(&group, width);
            let width_cells =
                (((gx1 - gx0) as f64).powi(2) + ((gy1 - gy0) as f64).powi(2)).sqrt() + 1.0;
            doors.push(FoundDoor {
                rooms: [a, b],
                cells: group,
                centre,
                width_cells,
            });
        }
    }
    doors
}

/// The smallest and largest column and row `(x0, y0, x1, y1)` of cells given by image
/// index in a grid `width` cells wide.
fn cell_bounds(cells: &[usize], width: usize) -> (usize, usize, usize, usize) {
    cells
        .iter()
        .fold((usize::MAX, usize::MAX, 0, 0), |(x0, y0, x1, y1), &i| {
            (
                x0.min(i % width),
                y0.min(i / width),
                x1.max(i % width),
                y1.max(i / width),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_rooms_with_two_doors() {
        // 1 1 | 2 2 with the border open at rows 0-1 and row 4.
        let (w, h) = (4, 5);
        let mut labels = vec![0u16; w * h];
        for y in 0..h {
            for x in 0..w {
                let open = y <= 1 || y == 4;
                labels[y * w + x] = match x {
                    0 => 1,
                    1 if open => 1,
                    2 if open => 2,
                    3 => 2,
                    _ => 0,
                };
            }
        }
        let doors = detect(&labels, w, h);
        assert_eq!(doors.len(), 2);
        assert_eq!(doors[0].rooms, [1, 2]);
        assert_eq!(doors[0].cells, vec![1, 5]);
        assert_eq!(doors[0].width_cells, 2.0);
        assert_eq!(doors[1].cells, vec![17]);
    }
}
