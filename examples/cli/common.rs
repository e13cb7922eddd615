//! What the examples' command lines share: value parsers that refuse nonsense with a
//! clear message, the progress bar of long runs, and printing that ends quietly when
//! stdout is closed early (`out!`, `outln!`: include the module with `#[macro_use]`
//! before any code that prints). Included by path (`#[path]`) from
//! each example and from `tests/cli.rs`; not every example uses every item.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use sweep::core::{CoverageStrategy, Real};
use sweep::coverage::{
    Boustrophedon, Composite, HybridSpiral, Lanes, LanesParams, RandomWalk, RandomWalkParams,
    WallFollow,
};

/// The coverage strategy of the `Clean` operator (`office_sim --strategy`, the
/// `strategies` of an experiment's spec).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Strategy {
    /// The paper's random walk at the robot's cruise speed.
    Random,
    /// Systematic lanes planned over the room's cells on the pose estimate, at the
    /// robot's cruise speed, around the furniture the sensors find.
    Lanes,
    /// Back-and-forth lanes (Khepera-tuned: 80 mm/s, 65 mm lanes).
    Boustrophedon,
    /// The paper's hybrid spiral.
    Spiral,
    /// Spiral, lanes and wall following combined.
    Composite,
    /// Wall following.
    Wall,
}

impl Strategy {
    /// Its name on the command line, in specs and in the JSON.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Random => "random",
            Self::Lanes => "lanes",
            Self::Boustrophedon => "boustrophedon",
            Self::Spiral => "spiral",
            Self::Composite => "composite",
            Self::Wall => "wall",
        }
    }

    /// A fresh strategy for one `Clean`; the random walk and the lanes run at `cruise`
    /// (in m/s), the others at their Khepera-tuned defaults.
    pub(crate) fn make(self, cruise: Real) -> Box<dyn CoverageStrategy> {
        match self {
            Self::Random => {
                let params = RandomWalkParams {
                    speed: cruise,
                    ..RandomWalkParams::default()
                };
                // a speed the walk refuses: its own default
                RandomWalk::new(params).map_or_else(
                    |_| Box::new(RandomWalk::default()) as Box<dyn CoverageStrategy>,
                    |w| Box::new(w),
                )
            }
            Self::Lanes => Lanes::new(LanesParams::at_speed(cruise)).map_or_else(
                |_| Box::new(Lanes::default()) as Box<dyn CoverageStrategy>,
                |l| Box::new(l),
            ),
            Self::Boustrophedon => Box::new(Boustrophedon::default()),
            Self::Spiral => Box::new(HybridSpiral::default()),
            Self::Composite => Box::new(Composite::default()),
            Self::Wall => Box::new(WallFollow::default()),
        }
    }
}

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

/// How a mission ended, for its summary line: "completed" or "NOT completed", and
/// "; unreachable: S1, S2" when goal sectors were out of every robot's reach ("" when
/// none was).
pub(crate) fn ending(report: &sweep::sim::mission::MissionReport) -> (&'static str, String) {
    let done = if report.completed {
        "completed"
    } else {
        "NOT completed"
    };
    let unreachable = if report.unreachable.is_empty() {
        String::new()
    } else {
        format!("; unreachable: {}", report.unreachable.join(", "))
    };
    (done, unreachable)
}

/// Writes `args` to stdout. When stdout is closed early (a broken pipe: `| head -1`)
/// the process exits quietly with code 0, as a filter should; on any other write error
/// it says so on stderr and exits with code 1. `print!` would panic in both cases.
pub(crate) fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let result = std::io::stdout().lock().write_fmt(args);
    if let Err(e) = result {
        exit_on_write_error(&e);
    }
}

/// Exits for a failed write to stdout: quietly (code 0) on a broken pipe, else with the
/// error on stderr (code 1).
pub(crate) fn exit_on_write_error(e: &std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("cannot write to stdout: {e}");
    std::process::exit(1)
}

/// `print!` that exits quietly on a broken pipe ([`write_stdout`]).
#[allow(unused_macros, reason = "not every example prints without a newline")]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::common::write_stdout(format_args!($($arg)*))
    };
}

/// `println!` that exits quietly on a broken pipe ([`write_stdout`]).
#[allow(unused_macros, reason = "shared by the examples; each uses a part")]
macro_rules! outln {
    () => {
        $crate::common::write_stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::common::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}
