//! Distance transforms of a grid: the exact Euclidean one (Felzenszwalb and
//! Huttenlocher's lower envelope of parabolas, with the nearest site of every cell) and
//! the chessboard one (how many 3 × 3 erosions a cell survives).

/// No site: the marker for "no nearest site" in a feature map.
pub(crate) const NO_SITE: u32 = u32::MAX;

/// [`squared_edt`] to the nearest cell that is not `free`: how far each cell of a map
/// lies from the walls, the relief the segmenters read their rooms from.
pub(crate) fn squared_edt_to_walls(
    free: &[bool],
    width: usize,
    height: usize,
    features: bool,
) -> (Vec<f32>, Vec<u32>) {
    let walls: Vec<bool> = free.iter().map(|f| !f).collect();
    squared_edt(&walls, width, height, features)
}

/// Squared Euclidean distance (in cells², between cell centres; exact below 4,096 cells) from every cell to the
/// nearest `site` cell, in image order, and, when `features` is set, the index of that
/// nearest site ([`NO_SITE`] when there is none; the distances are then infinite).
///
/// # Complexity
///
/// O(width × height).
pub(crate) fn squared_edt(
    sites: &[bool],
    width: usize,
    height: usize,
    features: bool,
) -> (Vec<f32>, Vec<u32>) {
    let n = width * height;
    // Column pass, row by row (cache friendly): the nearest site row in each column,
    // first from above, then corrected from below.
    let mut nearest_row = vec![NO_SITE; n];
    let mut last = vec![NO_SITE; width];
    for y in 0..height {
        let row = &mut nearest_row[y * width..(y + 1) * width];
        for (slot, &site) in last.iter_mut().zip(&sites[y * width..(y + 1) * width]) {
            if site {
                *slot = y as u32;
            }
        }
        row.copy_from_slice(&last);
    }
    last.fill(NO_SITE);
    for y in (0..height).rev() {
        let yy = y as u32;
        let row = y * width..(y + 1) * width;
        for ((slot, &site), above) in last
            .iter_mut()
            .zip(&sites[row.clone()])
            .zip(&mut nearest_row[row])
        {
            if site {
                *slot = yy;
            }
            let below = *slot;
            if below != NO_SITE && (*above == NO_SITE || below - yy < yy - *above) {
                *above = below;
            }
        }
    }
    // Row pass: lower envelope of the parabolas (x - x')² + dy(x')².
    let mut d2 = vec![f32::INFINITY; n];
    let mut feature = if features {
        vec![NO_SITE; n]
    } else {
        Vec::new()
    };
    let mut f = vec![f64::INFINITY; width];
    let mut v: Vec<usize> = Vec::with_capacity(width);
    let mut z: Vec<f64> = Vec::with_capacity(width + 1);
    for y in 0..height {
        let row = y * width;
        for (x, fx) in f.iter_mut().enumerate() {
            let r = nearest_row[row + x];
            *fx = if r == NO_SITE {
                f64::INFINITY
            } else {
                let dy = f64::from(r) - (y as f64);
                dy * dy
            };
        }
        v.clear();
        z.clear();
        for q in 0..width {
            if !f[q].is_finite() {
                continue;
            }
            let fq = f[q] + (q * q) as f64;
            loop {
                let Some(&p) = v.last() else {
                    v.push(q);
                    z.push(f64::NEG_INFINITY);
                    break;
                };
                let s = (fq - (f[p] + (p * p) as f64)) / (2.0 * (q - p) as f64);
                if s <= z[z.len() - 1] {
                    v.pop();
                    z.pop();
                } else {
                    v.push(q);
                    z.push(s);
                    break;
                }
            }
        }
        if v.is_empty() {
            continue;
        }
        let mut k = 0;
        for x in 0..width {
            while k + 1 < v.len() && z[k + 1] < x as f64 {
                k += 1;
            }
            let p = v[k];
            let dx = x as f64 - p as f64;
            // Whole numbers below 2^24 (distances under 4,096 cells) are exact in f32.
            d2[row + x] = (dx * dx + f[p]) as f32;
            if features {
                feature[row + x] = nearest_row[row + p] * width as u32 + p as u32;
            }
        }
    }
    (d2, feature)
}

/// Chessboard distance (in cells) from every cell to the nearest non-`free` cell or the
/// outside of the grid: a free cell survives `d − 1` erosions by a 3 × 3 square.
pub(crate) fn chessboard(free: &[bool], width: usize, height: usize) -> Vec<u32> {
    let n = width * height;
    let mut d = vec![0u32; n];
    let big = u32::MAX / 2;
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            if !free[i] {
                continue;
            }
            let mut m = big;
            if x == 0 || y == 0 || x + 1 == width {
                m = 0;
            } else {
                m = m.min(d[i - 1]).min(d[i - width]).min(d[i - width - 1]);
                m = m.min(d[i - width + 1]);
            }
            d[i] = m + 1;
        }
    }
    for y in (0..height).rev() {
        for x in (0..width).rev() {
            let i = y * width + x;
            if !free[i] {
                continue;
            }
            let mut m = d[i] - 1;
            if x == 0 || y + 1 == height || x + 1 == width {
                m = 0;
            } else {
                m = m.min(d[i + 1]).min(d[i + width]).min(d[i + width + 1]);
                m = m.min(d[i + width - 1]);
            }
            d[i] = d[i].min(m + 1);
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edt_matches_brute_force() {
        let (w, h) = (9, 7);
        let sites: Vec<bool> = (0..w * h).map(|i| i % 11 == 3 || i == 40).collect();
        let (d2, feat) = squared_edt(&sites, w, h, true);
        for i in 0..w * h {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let best = (0..w * h)
                .filter(|&j| sites[j])
                .map(|j| {
                    let (sx, sy) = ((j % w) as f64, (j / w) as f64);
                    (sx - x).powi(2) + (sy - y).powi(2)
                })
                .fold(f64::INFINITY, f64::min);
            assert_eq!(f64::from(d2[i]), best, "cell {i}");
            let f = feat[i] as usize;
            assert!(sites[f]);
            let (sx, sy) = ((f % w) as f64, (f / w) as f64);
            assert_eq!((sx - x).powi(2) + (sy - y).powi(2), best);
        }
    }

    #[test]
    fn edt_without_sites_is_infinite() {
        let (d2, feat) = squared_edt(&[false; 6], 3, 2, true);
        assert!(d2.iter().all(|d| d.is_infinite()));
        assert!(feat.iter().all(|&f| f == NO_SITE));
    }

    #[test]
    fn chessboard_counts_erosions() {
        // A 7 x 7 free square bordered by the grid edge: the centre is 4 from outside.
        let free = vec![true; 49];
        let d = chessboard(&free, 7, 7);
        assert_eq!(d[3 * 7 + 3], 4);
        assert_eq!(d[0], 1);
        assert_eq!(d[7 + 1], 2);
    }
}
