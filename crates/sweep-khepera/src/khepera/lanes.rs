//! The IR ray casts of one step, patch by patch with the sensors side by side.
//!
//! The sensors' positions and their rays' directions are constants of the robot frame,
//! kept as lanes ([`Lanes`]: one array per coordinate, sensor i's ray j at j·n + i). A
//! segment's tests are then the same few products for every sensor, computed for all
//! of them at once in plain loops the compiler turns into vector instructions; only the
//! sensors that pass them cast their rays one by one. Each ray still meets the patches
//! in their order, through the same operations as one sensor at a time: the same
//! readings, bit for bit.

use super::ir::{NearPatch, NearShape, RayProfile, Response};
use sweep_core::local::Primitive;
use sweep_core::{Point2, Real, Vector2};

/// A sensor–segment pair is skipped when no ray meets the line within range by this
/// factor of margin (the per-ray tests then decide exactly).
const REACH_SLACK: Real = 1.0 - 1e-9;

/// The fast sensing path handles up to this many sensors.
pub(super) const MAX_FAST_SENSORS: usize = 16;

/// The fast sensing path handles up to this many rays per sensor.
pub(super) const MAX_FAST_RAYS: usize = 8;

/// The sensors' positions and rays (robot frame) as lanes, for [`ray_sums`]: sensor i
/// in lane i, the lanes past the sensors 0.
///
/// Rows start on 64-byte cache lines, so the first 8 lanes of a row are one line.
#[derive(Debug, Clone, PartialEq)]
#[repr(C, align(64))]
pub(super) struct Lanes {
    /// Each sensor's position, x and y.
    ox: [Real; MAX_FAST_SENSORS],
    oy: [Real; MAX_FAST_SENSORS],
    /// Ray j of each sensor: its direction, x and y.
    dx: [[Real; MAX_FAST_SENSORS]; MAX_FAST_RAYS],
    dy: [[Real; MAX_FAST_SENSORS]; MAX_FAST_RAYS],
    /// The sensors.
    n: usize,
}

impl Lanes {
    /// The lanes of `sensors` and their fans (`rays`, `per` a sensor, sensor by sensor),
    /// of at most [`MAX_FAST_SENSORS`] sensors and [`MAX_FAST_RAYS`] rays each (the
    /// others are left out).
    pub(super) fn new(sensors: &[Point2], rays: &[RayProfile], per: usize) -> Self {
        let mut lanes = Self {
            n: sensors.len().min(MAX_FAST_SENSORS),
            ox: [0.0; MAX_FAST_SENSORS],
            oy: [0.0; MAX_FAST_SENSORS],
            dx: [[0.0; MAX_FAST_SENSORS]; MAX_FAST_RAYS],
            dy: [[0.0; MAX_FAST_SENSORS]; MAX_FAST_RAYS],
        };
        for (i, (p, fan)) in sensors
            .iter()
            .zip(rays.chunks_exact(per.max(1)))
            .enumerate()
        {
            if i >= MAX_FAST_SENSORS {
                break;
            }
            (lanes.ox[i], lanes.oy[i]) = (p.x, p.y);
            for (j, ray) in fan.iter().enumerate().take(MAX_FAST_RAYS) {
                (lanes.dx[j][i], lanes.dy[j][i]) = (ray.dir.x, ray.dir.y);
            }
        }
        lanes
    }
}

/// `a`'s first `L` entries as an array.
fn first<const L: usize>(a: &[Real; MAX_FAST_SENSORS]) -> &[Real; L] {
    a.first_chunk().unwrap_or(&[0.0; L])
}

/// What one step's ray casts read: the patches within reach, the sensors and their
/// rays, the range (in meters) and the response.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cast<'a> {
    /// The patches within the sensors' reach (robot frame).
    pub(super) near: &'a [NearPatch],
    /// The sensors and their rays' directions as lanes.
    pub(super) lanes: &'a Lanes,
    /// The rays, sensor by sensor (for their cosines and weights).
    pub(super) rays: &'a [RayProfile],
    /// How far a sensor sees (in meters).
    pub(super) range: Real,
    /// The response, prepared.
    pub(super) response: &'a Response,
}

/// Each sensor's response before background and noise, into `out`: for each ray of its
/// fan (`N` rays a sensor, robot frame), the nearest hit among the patches within range
/// through the response at the hit's distance × the ray's cosine to the axis × the
/// patch's reflectivity factor, weighted.
///
/// A segment is cast against as a line. A sensor at signed distance h from it skips it
/// when farther than the range, when its rays all head away from the line or reach it
/// only beyond the range, or when it lies beyond the segment's ends by more than the
/// range (no ray can reach it then). A ray with g = ray · normal meets the line at
/// t = −h / g when h g ≤ 0, inside the segment when the hit's coordinate along it is
/// within its length, and counts when t is not beyond the nearest hit so far.
pub(super) fn ray_sums<const N: usize>(cast: &Cast<'_>, out: &mut [Real]) {
    if cast.lanes.n <= 8 {
        ray_sums_in::<N, 8>(cast, out);
    } else {
        ray_sums_in::<N, MAX_FAST_SENSORS>(cast, out);
    }
}

/// [`ray_sums`] with `L` lanes (at least the sensors).
fn ray_sums_in<const N: usize, const L: usize>(cast: &Cast<'_>, out: &mut [Real]) {
    let &Cast {
        near,
        lanes,
        rays,
        range,
        response,
    } = cast;
    let n = lanes.n.min(L).min(out.len());
    if rays.len() < N * n || N > MAX_FAST_RAYS {
        return; // (N rays a sensor: never)
    }
    let (ox, oy) = (first::<L>(&lanes.ox), first::<L>(&lanes.oy));
    let dx: [&[Real; L]; N] = std::array::from_fn(|j| first(&lanes.dx[j]));
    let dy: [&[Real; L]; N] = std::array::from_fn(|j| first(&lanes.dy[j]));
    let range2 = range * range;
    // per ray j and sensor i: the nearest hit so far and its patch's factor
    let mut best = [[range; L]; N];
    let mut inv = [[0.0; L]; N];
    // the sensors whose rays were cast against some patch (the others read 0)
    let mut cast_any = [false; L];
    let (mut h, mut u, mut pass) = ([0.0; L], [0.0; L], [false; L]);
    let mut g = [[0.0; L]; N];
    for np in near {
        match np.shape {
            NearShape::Line {
                a,
                b,
                n: nv,
                t,
                len,
                na,
                ta,
            } => {
                // every sensor's offsets from the line, its rays' g = ray · normal
                for i in 0..L {
                    h[i] = ox[i] * nv.x + oy[i] * nv.y - na;
                    u[i] = ox[i] * t.x + oy[i] * t.y - ta;
                }
                for j in 0..N {
                    for i in 0..L {
                        g[j][i] = dx[j][i] * nv.x + dy[j][i] * nv.y;
                    }
                }
                // a ray meets the line within range only if −h g ≥ h² / range (h g ≤ 0
                // and |h| ≤ range |g|); the sensor passes when one of its rays may, it is
                // within range of the line and not beyond the segment's ends by more
                for i in 0..L {
                    let hi = h[i];
                    // (a comparison, not `f64::max`: the same value without the NaN
                    // handling, m never being NaN)
                    let toward = g.iter().fold(Real::NEG_INFINITY, |m, g| {
                        let v = -hi * g[i];
                        if v > m { v } else { m }
                    });
                    // (the negated tests take NaN as the one-sensor tests took it; `&`
                    // keeps the loop free of branches)
                    #[allow(
                        clippy::neg_cmp_op_on_partial_ord,
                        clippy::needless_bitwise_bool,
                        reason = "see the comment above"
                    )]
                    let passes = !(hi.abs() > range)
                        & !(toward * range < hi * hi * REACH_SLACK)
                        & !(u[i] < -range || u[i] > len + range)
                        & (i < n);
                    pass[i] = passes;
                }
                for i in 0..n {
                    if !pass[i] {
                        continue;
                    }
                    cast_any[i] = true;
                    let (o, hi, ui) = (Point2::new(ox[i], oy[i]), h[i], u[i]);
                    for j in 0..N {
                        let d = Vector2::new(dx[j][i], dy[j][i]);
                        let gj = g[j][i];
                        if hi * gj > 0.0 {
                            continue; // heading away from the line
                        }
                        if gj == 0.0 {
                            // along the line: the general routine settles it
                            if let Some(tt) = along_line(a, b, o, d, best[j][i]) {
                                best[j][i] = tt;
                                inv[j][i] = np.inv_f;
                            }
                            continue;
                        }
                        if hi.abs() > best[j][i] * gj.abs() {
                            continue; // meets the line beyond the nearest hit so far
                        }
                        let tt = -hi / gj;
                        let along = ui + tt * (d.x * t.x + d.y * t.y);
                        if along < 0.0 || along > len {
                            continue;
                        }
                        if tt < best[j][i] {
                            best[j][i] = tt;
                        }
                        inv[j][i] = np.inv_f;
                    }
                }
            }
            NearShape::Other { primitive, lo, hi } => {
                for i in 0..n {
                    let o = Point2::new(ox[i], oy[i]);
                    let ex = (lo.x - o.x).max(o.x - hi.x).max(0.0);
                    let ey = (lo.y - o.y).max(o.y - hi.y).max(0.0);
                    if ex * ex + ey * ey > range2 {
                        continue;
                    }
                    cast_any[i] = true;
                    for j in 0..N {
                        let d = Vector2::new(dx[j][i], dy[j][i]);
                        if let Some(tt) = primitive.ray_distance(o, d, best[j][i]) {
                            best[j][i] = tt;
                            inv[j][i] = np.inv_f;
                        }
                    }
                }
            }
        }
    }
    for (i, (out, fan)) in out[..n].iter_mut().zip(rays.chunks_exact(N)).enumerate() {
        let mut sum = 0.0;
        if !cast_any[i] {
            *out = sum; // (no hit: the sum of no terms)
            continue;
        }
        for (j, ray) in fan.iter().enumerate() {
            if inv[j][i] > 0.0 {
                sum += ray.weight * response.value(best[j][i] * ray.cos * inv[j][i]);
            }
        }
        *out = sum;
    }
}

/// A ray parallel to the segment `a`–`b` (rare: left out of the hot loop).
#[cold]
#[inline(never)]
fn along_line(a: Point2, b: Point2, o: Point2, d: Vector2, max: Real) -> Option<Real> {
    Primitive::Segment { a, b }.ray_distance(o, d, max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// One sensor at a time: the casts as they were before the lanes (the same tests in
    /// the same order, sensor by sensor), for the comparison.
    fn one_at_a_time<const N: usize>(cast: &Cast<'_>, sensors: &[Point2], out: &mut [Real]) {
        let range = cast.range;
        for ((&o, fan), out) in sensors.iter().zip(cast.rays.chunks_exact(N)).zip(out) {
            let (mut best, mut inv) = ([range; N], [0.0; N]);
            for np in cast.near {
                if let NearShape::Line {
                    a,
                    b,
                    n,
                    t,
                    len,
                    na,
                    ta,
                } = np.shape
                {
                    let h = o.x * n.x + o.y * n.y - na;
                    let g: [Real; N] = std::array::from_fn(|j| fan[j].dir.dot(&n));
                    let toward = g.iter().fold(Real::NEG_INFINITY, |m, &g| m.max(-h * g));
                    let u = o.x * t.x + o.y * t.y - ta;
                    if h.abs() > range
                        || toward * range < h * h * REACH_SLACK
                        || u < -range
                        || u > len + range
                    {
                        continue;
                    }
                    for j in 0..N {
                        let (d, g) = (fan[j].dir, g[j]);
                        let hit = if h * g > 0.0 {
                            None
                        } else if g == 0.0 {
                            along_line(a, b, o, d, best[j])
                        } else if h.abs() > best[j] * g.abs() {
                            None
                        } else {
                            let tt = -h / g;
                            let along = u + tt * (d.x * t.x + d.y * t.y);
                            (along >= 0.0 && along <= len).then_some(tt.min(best[j]))
                        };
                        if let Some(tt) = hit {
                            (best[j], inv[j]) = (tt, np.inv_f);
                        }
                    }
                } else if let NearShape::Other { primitive, lo, hi } = np.shape {
                    let dx = (lo.x - o.x).max(o.x - hi.x).max(0.0);
                    let dy = (lo.y - o.y).max(o.y - hi.y).max(0.0);
                    if dx * dx + dy * dy > range * range {
                        continue;
                    }
                    for j in 0..N {
                        if let Some(tt) = primitive.ray_distance(o, fan[j].dir, best[j]) {
                            (best[j], inv[j]) = (tt, np.inv_f);
                        }
                    }
                }
            }
            let mut sum = 0.0;
            for (j, ray) in fan.iter().enumerate() {
                if inv[j] > 0.0 {
                    sum += ray.weight * cast.response.value(best[j] * ray.cos * inv[j]);
                }
            }
            *out = sum;
        }
    }

    /// The Khepera's eight sensors and three-ray fans, their response table and range.
    fn khepera() -> (Vec<Point2>, Vec<RayProfile>, Response, Real) {
        let params = crate::KheperaParams::khepera_ii();
        let k = super::super::Khepera::new(params.clone(), sweep_core::Pose::default(), 1).unwrap();
        let response = Response::new(&params.ir.response, params.ir.range);
        (k.sensors.clone(), k.rays.clone(), response, params.ir.range)
    }

    /// Random segments and circles around the robot, some of no length, some meeting a
    /// sensor's ray head on or along its line.
    fn patches(rng: &mut ChaCha8Rng, count: usize) -> Vec<NearPatch> {
        (0..count)
            .map(|_| {
                let p = Point2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
                let primitive = match rng.random_range(0..10) {
                    0 => Primitive::Circle {
                        centre: p,
                        radius: rng.random_range(0.0..0.05),
                    },
                    1 => Primitive::Segment { a: p, b: p },
                    2 => Primitive::Segment {
                        a: p,
                        b: Point2::new(p.x, p.y + 0.1), // axis-aligned
                    },
                    _ => Primitive::Segment {
                        a: p,
                        b: Point2::new(
                            p.x + rng.random_range(-0.2..0.2),
                            p.y + rng.random_range(-0.2..0.2),
                        ),
                    },
                };
                NearPatch {
                    shape: NearShape::new(primitive),
                    inv_f: [1.0, 1.25, 3.0][rng.random_range(0..3)],
                }
            })
            .collect()
    }

    #[test]
    fn lanes_read_as_one_sensor_at_a_time() {
        let (sensors, rays, response, range) = khepera();
        let lanes = Lanes::new(&sensors, &rays, 3);
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut hits = 0;
        for round in 0..20_000 {
            let near = patches(&mut rng, 1 + round % 6);
            let cast = Cast {
                near: &near,
                lanes: &lanes,
                rays: &rays,
                range,
                response: &response,
            };
            let (mut got, mut want) = ([0.0; 8], [0.0; 8]);
            ray_sums::<3>(&cast, &mut got);
            one_at_a_time::<3>(&cast, &sensors, &mut want);
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(
                    g.to_bits(),
                    w.to_bits(),
                    "round {round}: {got:?} vs {want:?}"
                );
            }
            hits += want.iter().filter(|&&v| v > 0.0).count();
        }
        assert!(
            hits > 20_000,
            "the patches reach the sensors often ({hits})"
        );
    }
}
