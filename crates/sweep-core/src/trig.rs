//! `sin_cos` for the robot's headings, without a libm call: fdlibm's argument reduction
//! by π/2 (the "medium" case of `e_rem_pio2.c`, for |x| < 2²⁰ π/2) and its polynomial
//! kernels `__kernel_sin` and `__kernel_cos` (as in FreeBSD's msun). Both results are
//! within one unit in the last place of the true values, as libm's are; larger or
//! non-finite arguments go to libm.
//!
//! The constants and the algorithms are fdlibm's, under its notice:
//!
//! > Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//! >
//! > Developed at SunPro, a Sun Microsystems, Inc. business.
//! > Permission to use, copy, modify, and distribute this
//! > software is freely granted, provided that this notice
//! > is preserved.

#![allow(
    clippy::excessive_precision,
    clippy::approx_constant,
    clippy::unreadable_literal,
    reason = "fdlibm's constants as it prints them (their bits are tested)"
)]

/// 2/π.
const INV_PIO2: f64 = 6.366_197_723_675_813_824_33e-1;
/// The first 33 bits of π/2.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// π/2 − [`PIO2_1`].
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// The second 33 bits of π/2.
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
/// π/2 − [`PIO2_1`] − [`PIO2_2`].
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
/// The third 33 bits of π/2.
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
/// π/2 − [`PIO2_1`] − [`PIO2_2`] − [`PIO2_3`].
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;
/// 1.5 × 2⁵²: adding and subtracting it rounds to an integer (|v| < 2⁵¹).
const TO_INT: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// sin(x + y) for |x + y| ≤ π/4, y the tail of x (|y| < ulp(x)/2), or sin x when
/// there is no tail (`tail` false).
#[inline]
fn kernel_sin(x: f64, y: f64, tail: bool) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if tail {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    } else {
        x + v * (S1 + z * r)
    }
}

/// cos(x + y) for |x + y| ≤ π/4, y the tail of x.
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// The biased exponent of `x`.
#[inline]
fn exponent(x: f64) -> i32 {
    ((x.to_bits() >> 52) & 0x7ff) as i32
}

/// `(x.sin(), x.cos())`, each within one ulp, and the same bits on every platform
/// (no libm call below 2²⁰ π/2): the robots' headings and arcs use it, so a seeded run
/// is reproducible across machines.
///
/// # Examples
///
/// ```
/// let (s, c) = sweep_core::math::sin_cos(1.0);
/// assert!((s - 1f64.sin()).abs() < 1e-15 && (c - 1f64.cos()).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        if ax < 7.450_580_596_923_828e-9 {
            // |x| < 2⁻²⁷: sin x = x and cos x = 1 to the last bit
            return (x, 1.0);
        }
        return (kernel_sin(x, 0.0, false), kernel_cos(x, 0.0));
    }
    if ax.is_nan() || ax >= 1.647_099_3e6 {
        // beyond 2²⁰ π/2, and NaN and infinities
        return x.sin_cos();
    }
    // x = n π/2 + (y0 + y1), π/2 in three parts of 33 bits, each product exact
    let f = x * INV_PIO2 + TO_INT - TO_INT;
    let n = f as i32;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let e = exponent(x);
    if e - exponent(y0) > 16 {
        // cancellation: a second part of π/2, good to 118 bits
        (r, w, y0) = next_part(f, r, PIO2_2, PIO2_2T);
        if e - exponent(y0) > 49 {
            // and a third, good to 151 bits
            (r, w, y0) = next_part(f, r, PIO2_3, PIO2_3T);
        }
    }
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1, true), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `f` times the next part of π/2 (`part`, with `tail` the rest below it) taken off the
/// remainder `r`: the new remainder, its rounding error and their difference (the new
/// `y0`).
#[inline]
fn next_part(f: f64, r: f64, part: f64, tail: f64) -> (f64, f64, f64) {
    let taken = f * part;
    let rest = r - taken;
    let w = f * tail - ((r - rest) - taken);
    (rest, w, rest - w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// How many units in the last place `a` is from `b` (rounded-to-nearest libm values
    /// are within half an ulp of the truth, ours within one: together within 1.5).
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp
    }

    /// The next float toward +∞ (`f64::next_up`, newer than the MSRV).
    fn next_up(x: f64) -> f64 {
        if x == 0.0 {
            f64::from_bits(1)
        } else if x > 0.0 {
            f64::from_bits(x.to_bits() + 1)
        } else {
            f64::from_bits(x.to_bits() - 1)
        }
    }

    fn check(x: f64) {
        let (s, c) = sin_cos(x);
        let (ls, lc) = x.sin_cos();
        assert!(ulps(s, ls) <= 1.0, "sin {x:e}: {s:e} vs {ls:e}");
        assert!(ulps(c, lc) <= 1.0, "cos {x:e}: {c:e} vs {lc:e}");
    }

    #[test]
    fn constants_are_fdlibms() {
        for (c, bits) in [
            (INV_PIO2, 0x3FE4_5F30_6DC9_C883_u64),
            (PIO2_1, 0x3FF9_21FB_5440_0000),
            (PIO2_1T, 0x3DD0_B461_1A62_6331),
            (PIO2_2, 0x3DD0_B461_1A60_0000),
            (PIO2_2T, 0x3BA3_198A_2E03_7073),
            (PIO2_3, 0x3BA3_198A_2E00_0000),
            (PIO2_3T, 0x397B_839A_2520_49C1),
            (S1, 0xBFC5_5555_5555_5549),
            (S2, 0x3F81_1111_1110_F8A6),
            (S3, 0xBF2A_01A0_19C1_61D5),
            (S4, 0x3EC7_1DE3_57B1_FE7D),
            (S5, 0xBE5A_E5E6_8A2B_9CEB),
            (S6, 0x3DE5_D93A_5ACF_D57C),
            (C1, 0x3FA5_5555_5555_554C),
            (C2, 0xBF56_C16C_16C1_5177),
            (C3, 0x3EFA_01A0_19CB_1590),
            (C4, 0xBE92_7E4F_809C_52AD),
            (C5, 0x3E21_EE9E_BDB4_B1C4),
            (C6, 0xBDA8_FAE9_BE88_38D4),
        ] {
            assert_eq!(c.to_bits(), bits, "{c:e}");
        }
    }

    #[test]
    fn agrees_with_libm() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..2_000_000 {
            check(rng.random_range(-7.0..7.0));
        }
        for _ in 0..200_000 {
            check(rng.random_range(-1e6..1e6));
            check(rng.random_range(-1e-6..1e-6));
        }
        // near the multiples of π/4 (the quadrant boundaries and the cancellations)
        for k in -16..=16 {
            let m = f64::from(k) * std::f64::consts::FRAC_PI_4;
            let mut x = m;
            let mut y = m;
            for _ in 0..2_000 {
                check(x);
                check(y);
                x = next_up(x);
                y = -next_up(-y);
            }
        }
        for x in [0.0, -0.0, 1e-300, -1e-300, 5e-324, 2e6, -3e9, 1e300] {
            check(x);
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }
}
