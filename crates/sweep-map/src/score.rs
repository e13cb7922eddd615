//! Scoring a segmentation against a ground truth as Bormann et al. (ICRA 2016) do
//! (ipa_room_segmentation's `computePrecisionRecall`).

use crate::error::Error;
use std::collections::BTreeMap as HashMap;

/// Recall and precision of a segmentation, each in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct Score {
    /// Mean over ground-truth rooms of (largest overlap with one segment ÷ room area).
    pub recall: f64,
    /// Mean over segments of (largest overlap with one room ÷ segment area).
    pub precision: f64,
    /// Ground-truth rooms counted (more than 100 pixels).
    pub rooms: usize,
    /// Segments counted (more than 100 pixels).
    pub segments: usize,
}

/// Regions of more than this many pixels are scored.
pub const MIN_REGION_PIXELS: usize = 100;

/// Rooms of a ground-truth image as ipa draws them: 8-connected components of pixels
/// brighter than 250, numbered from 1 (0 elsewhere), in image order.
#[must_use]
pub fn ground_truth_rooms(grey: &[u8], width: usize, height: usize) -> Vec<u16> {
    let mask: Vec<bool> = grey.iter().map(|&g| g > 250).collect();
    let (labels, _) = crate::segment::components(&mask, width, height, true);
    labels
        .iter()
        .map(|&l| l.min(u32::from(u16::MAX)) as u16)
        .collect()
}

/// Scores `segmentation` against `truth` (both label images of `width × height` in
/// image order, 0 = no room): rooms and segments of at most [`MIN_REGION_PIXELS`]
/// pixels are dropped, then recall and precision are means of best overlaps.
///
/// # Errors
///
/// [`Error::SizeMismatch`] when an image does not have `width × height` pixels.
///
/// # Examples
///
/// ```
/// use sweep_map::score;
/// // Two 20 x 20 rooms side by side; a segmentation that splits only the first in two.
/// let (w, h) = (40, 20);
/// let truth: Vec<u16> = (0..w * h).map(|i| if i % w < 20 { 1 } else { 2 }).collect();
/// let seg: Vec<u16> = (0..w * h).map(|i| match i % w { x if x < 10 => 1, x if x < 20 => 3, _ => 2 }).collect();
/// let s = score(&seg, &truth, w, h).unwrap();
/// assert_eq!(s.recall, 0.75);
/// assert_eq!(s.precision, 1.0);
/// ```
pub fn score(
    segmentation: &[u16],
    truth: &[u16],
    width: usize,
    height: usize,
) -> Result<Score, Error> {
    for (what, img) in [("segmentation", segmentation), ("ground truth", truth)] {
        if img.len() != width * height {
            return Err(Error::SizeMismatch {
                what: what.into(),
                got: (img.len(), 1),
                expected: (width, height),
            });
        }
    }
    let mut seg_area: HashMap<u16, usize> = HashMap::new();
    let mut gt_area: HashMap<u16, usize> = HashMap::new();
    let mut overlap: HashMap<(u16, u16), usize> = HashMap::new();
    for (&s, &g) in segmentation.iter().zip(truth) {
        if s != 0 {
            *seg_area.entry(s).or_default() += 1;
        }
        if g != 0 {
            *gt_area.entry(g).or_default() += 1;
        }
        if s != 0 && g != 0 {
            *overlap.entry((s, g)).or_default() += 1;
        }
    }
    seg_area.retain(|_, a| *a > MIN_REGION_PIXELS);
    gt_area.retain(|_, a| *a > MIN_REGION_PIXELS);
    let mut best_for_gt: HashMap<u16, usize> = HashMap::new();
    let mut best_for_seg: HashMap<u16, usize> = HashMap::new();
    for (&(s, g), &n) in &overlap {
        if seg_area.contains_key(&s) && gt_area.contains_key(&g) {
            let b = best_for_gt.entry(g).or_default();
            *b = (*b).max(n);
            let b = best_for_seg.entry(s).or_default();
            *b = (*b).max(n);
        }
    }
    let mean = |areas: &HashMap<u16, usize>, best: &HashMap<u16, usize>| {
        if areas.is_empty() {
            return 0.0;
        }
        areas
            .iter()
            .map(|(k, &a)| best.get(k).copied().unwrap_or(0) as f64 / a as f64)
            .sum::<f64>()
            / areas.len() as f64
    };
    Ok(Score {
        recall: mean(&gt_area, &best_for_gt),
        precision: mean(&seg_area, &best_for_seg),
        rooms: gt_area.len(),
        segments: seg_area.len(),
    })
}
