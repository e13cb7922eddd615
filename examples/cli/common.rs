//! What the examples' command lines share: value parsers that refuse nonsense with a
//! clear message, and the progress bar of long runs. Included by path (`#[path]`) from
//! each example and from `tests/cli.rs`; not every example uses every item.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A finite number > 0.
pub(crate) fn positive(text: &str) -> Result<f64, String> {
    let v: f64 = text.parse().map_err(|e| format!("{text:?}: {e}"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{text}: must be a finite number > 0"))
    }
}

/// A finite number in (0, `max`].
pub(crate) fn positive_at_most(text: &str, max: f64) -> Result<f64, String> {
    let v = positive(text)?;
    if v <= max {
        Ok(v)
    } else {
        Err(format!("{text}: must be at most {max}"))
    }
}

/// `WHAT@SECONDS` with a finite time ≥ 0.
pub(crate) fn at(text: &str) -> Result<(String, f64), String> {
    let (what, when) = text
        .split_once('@')
        .ok_or(format!("{text}: expected WHAT@SECONDS"))?;
    let t: f64 = when.parse().map_err(|_| format!("{text}: bad time"))?;
    if !(t.is_finite() && t >= 0.0) {
        return Err(format!("{text}: the time must be >= 0"));
    }
    Ok((what.to_owned(), t))
}

/// A progress bar of `len` steps on stderr, hidden when `quiet` or when stdout is not a
/// terminal (output piped to a file or another program).
pub(crate) fn progress(len: u64, quiet: bool, what: &str) -> ProgressBar {
    if quiet || !std::io::stdout().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template(
        "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} (eta {eta})",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_message(what.to_owned());
    bar
}
