//! The statistics the coverage experiments report: mean, standard deviation, a 95 %
//! confidence interval, and Welch's t-test.

use serde::{Deserialize, Serialize};

/// Summary of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator; 0 for n < 2).
    pub sd: f64,
    /// 95 % confidence interval of the mean (Student's t).
    pub ci95: [f64; 2],
}

/// Summarises `xs` (`None` for an empty sample).
///
/// # Examples
///
/// ```
/// let s = sweep_coverage::stats::summary(&[1.0, 2.0, 3.0, 4.0]).unwrap();
/// assert_eq!(s.mean, 2.5);
/// assert!((s.sd - 1.2909944).abs() < 1e-6);
/// assert!(s.ci95[0] < 2.5 && s.ci95[1] > 2.5);
/// ```
#[must_use]
pub fn summary(xs: &[f64]) -> Option<Summary> {
    let n = xs.len();
    if n == 0 {
        return None;
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let half = if n > 1 {
        t_quantile(0.975, (n - 1) as f64) * sd / (n as f64).sqrt()
    } else {
        0.0
    };
    Some(Summary {
        n,
        mean,
        sd,
        ci95: [mean - half, mean + half],
    })
}

/// Welch's t-test of H1: mean(a) > mean(b). Returns (t, degrees of freedom, one-sided
/// p-value); `None` when either sample has fewer than 2 values or both have no spread.
///
/// # Examples
///
/// ```
/// use sweep_coverage::stats::welch_greater;
/// let (t, _, p) = welch_greater(&[5.1, 4.9, 5.3, 5.2, 4.8], &[4.0, 4.2, 3.9, 4.1, 4.3]).unwrap();
/// assert!(t > 5.0 && p < 0.001);
/// ```
#[must_use]
pub fn welch_greater(a: &[f64], b: &[f64]) -> Option<(f64, f64, f64)> {
    let (sa, sb) = (summary(a)?, summary(b)?);
    if sa.n < 2 || sb.n < 2 {
        return None;
    }
    let (va, vb) = (sa.sd * sa.sd / sa.n as f64, sb.sd * sb.sd / sb.n as f64);
    let se = (va + vb).sqrt();
    if se == 0.0 {
        return None;
    }
    let t = (sa.mean - sb.mean) / se;
    let df = (va + vb).powi(2) / (va * va / (sa.n - 1) as f64 + vb * vb / (sb.n - 1) as f64);
    Some((t, df, 1.0 - t_cdf(t, df)))
}

/// A percentile-bootstrap 95 % confidence interval of mean(a) − mean(b): `resamples`
/// resamples of each sample drawn with replacement from a ChaCha8 stream of `seed`
/// (same seed, same interval). `None` when either sample is empty or `resamples` is 0.
///
/// # Examples
///
/// ```
/// use sweep_coverage::stats::bootstrap_difference_ci95;
/// let a = [5.1, 4.9, 5.3, 5.2, 4.8, 5.0];
/// let b = [4.0, 4.2, 3.9, 4.1, 4.3, 4.0];
/// let [lo, hi] = bootstrap_difference_ci95(&a, &b, 2000, 7).unwrap();
/// assert!(lo > 0.6 && hi < 1.4 && lo < hi);
/// ```
#[must_use]
pub fn bootstrap_difference_ci95(
    a: &[f64],
    b: &[f64],
    resamples: usize,
    seed: u64,
) -> Option<[f64; 2]> {
    use rand::{Rng, SeedableRng};
    if a.is_empty() || b.is_empty() || resamples == 0 {
        return None;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mean_of_resample = |xs: &[f64], rng: &mut rand_chacha::ChaCha8Rng| {
        (0..xs.len())
            .map(|_| xs[rng.random_range(0..xs.len())])
            .sum::<f64>()
            / xs.len() as f64
    };
    let mut diffs: Vec<f64> = (0..resamples)
        .map(|_| mean_of_resample(a, &mut rng) - mean_of_resample(b, &mut rng))
        .collect();
    diffs.sort_by(f64::total_cmp);
    let at = |q: f64| diffs[((q * (resamples - 1) as f64).round() as usize).min(resamples - 1)];
    Some([at(0.025), at(0.975)])
}

/// Student's t cumulative distribution function with `df` degrees of freedom.
#[must_use]
pub fn t_cdf(t: f64, df: f64) -> f64 {
    let x = df / (df + t * t);
    let tail = 0.5 * incomplete_beta(0.5 * df, 0.5, x);
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The `p`-quantile of Student's t with `df` degrees of freedom, by bisection on
/// [`t_cdf`].
#[must_use]
pub fn t_quantile(p: f64, df: f64) -> f64 {
    let (mut lo, mut hi) = (-1e3, 1e3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if t_cdf(mid, df) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn ln_gamma(x: f64) -> f64 {
    // Lanczos approximation (g = 7, n = 9), accurate to ~1e-15 for x > 0.
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularised incomplete beta function `I_x(a, b)`, by its continued fraction.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_fraction(b, a, 1.0 - x) / b
    }
}

fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_distribution_reference_values() {
        // Quantiles from standard tables.
        assert!((t_quantile(0.975, 1.0) - 12.706).abs() < 1e-3);
        assert!((t_quantile(0.975, 10.0) - 2.228).abs() < 1e-3);
        assert!((t_quantile(0.975, 99.0) - 1.984).abs() < 1e-3);
        assert!((t_cdf(0.0, 5.0) - 0.5).abs() < 1e-12);
        assert!((t_cdf(2.015, 5.0) - 0.95).abs() < 1e-3);
    }

    #[test]
    fn welch_on_equal_samples_is_not_significant() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0];
        let (t, _, p) = welch_greater(&a, &a).unwrap();
        assert_eq!(t, 0.0);
        assert!((p - 0.5).abs() < 1e-9);
        assert!(welch_greater(&[1.0], &a).is_none());
    }
}
