//! `experiment merge`: the lines of any number of shards back into one experiment, then
//! per configuration (world, strategy, planner) the tables with 95 % confidence
//! intervals (Markdown and JSON) and the SVG plots (coverage over time with bands,
//! makespan per configuration).

use crate::plot::{Band, Interval, band_plot, interval_chart};
use crate::run::RunLine;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::io::BufRead as _;
use std::path::{Path, PathBuf};
use sweep::coverage::stats::summary;

/// What stops a merge, naming the file and line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub(crate) enum MergeError {
    /// A file cannot be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file (`-` for stdin).
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line is not a run's line.
    #[error("{path}:{line}: not a run line: {source}")]
    Line {
        /// The file.
        path: PathBuf,
        /// The line (from 1).
        line: usize,
        /// What serde found.
        source: serde_json::Error,
    },
    /// Two lines have one run index (a shard merged twice, or two experiments mixed).
    #[error("{path}:{line}: run {index} appears twice")]
    Duplicate {
        /// The file of the second one.
        path: PathBuf,
        /// Its line.
        line: usize,
        /// The run index.
        index: u64,
    },
    /// Runs of one configuration were sampled at different intervals.
    #[error("configuration {config}: runs sampled every {a} s and every {b} s")]
    MixedSampling {
        /// The configuration.
        config: String,
        /// One interval.
        a: f64,
        /// The other.
        b: f64,
    },
    /// No lines at all.
    #[error("no run lines in the input")]
    Empty,
}

/// The most lines a merge reads (a line is a few kilobytes).
pub(crate) const MAX_LINES: usize = 10_000_000;

/// Reads the lines of `paths` (`-` = stdin), sorted by run index.
///
/// # Errors
///
/// [`MergeError`] for an unreadable file, a bad line, a repeated index, no lines.
pub(crate) fn read_lines(paths: &[PathBuf]) -> Result<Vec<RunLine>, MergeError> {
    let mut lines: Vec<(RunLine, PathBuf, usize)> = Vec::new();
    for path in paths {
        let read = |source| MergeError::Read {
            path: path.clone(),
            source,
        };
        let reader: Box<dyn std::io::BufRead> = if path == Path::new("-") {
            Box::new(std::io::stdin().lock())
        } else {
            Box::new(std::io::BufReader::new(
                std::fs::File::open(path).map_err(read)?,
            ))
        };
        for (k, text) in reader.lines().enumerate() {
            let text = text.map_err(read)?;
            if text.trim().is_empty() {
                continue;
            }
            if lines.len() >= MAX_LINES {
                return Err(read(std::io::Error::other(format!(
                    "more than {MAX_LINES} lines"
                ))));
            }
            let line = serde_json::from_str(&text).map_err(|source| MergeError::Line {
                path: path.clone(),
                line: k + 1,
                source,
            })?;
            lines.push((line, path.clone(), k + 1));
        }
    }
    if lines.is_empty() {
        return Err(MergeError::Empty);
    }
    lines.sort_by_key(|(l, _, _)| l.index);
    for pair in lines.windows(2) {
        if pair[0].0.index == pair[1].0.index {
            let (l, path, line) = &pair[1];
            return Err(MergeError::Duplicate {
                path: path.clone(),
                line: *line,
                index: l.index,
            });
        }
    }
    Ok(lines.into_iter().map(|(l, _, _)| l).collect())
}

/// n, mean and 95 % CI (Student's t) of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Stat {
    /// Sample size.
    pub(crate) n: usize,
    /// Mean.
    pub(crate) mean: f64,
    /// Standard deviation (n − 1).
    pub(crate) sd: f64,
    /// 95 % confidence interval of the mean.
    pub(crate) ci95: [f64; 2],
}

/// n, mean, sd and 95 % CI of `xs` (`None` when empty).
fn stat(xs: &[f64]) -> Option<Stat> {
    summary(xs).map(|s| Stat {
        n: s.n,
        mean: s.mean,
        sd: s.sd,
        ci95: s.ci95,
    })
}

/// [`stat`] of a fraction, its CI clipped to [0, 1] (Student's t knows no bounds).
fn fraction_stat(xs: &[f64]) -> Option<Stat> {
    stat(xs).map(|s| Stat {
        ci95: [s.ci95[0].max(0.0), s.ci95[1].min(1.0)],
        ..s
    })
}

/// The mean and 95 % CI of a quantity over time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Curve {
    /// Seconds between samples.
    pub(crate) every_s: f64,
    /// Mean at 0, `every_s`, …
    pub(crate) mean: Vec<f64>,
    /// Lower edge of the 95 % CI.
    pub(crate) lo: Vec<f64>,
    /// Upper edge.
    pub(crate) hi: Vec<f64>,
}

/// One configuration's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct ConfigSummary {
    /// The world.
    pub(crate) world: String,
    /// The coverage strategy.
    pub(crate) strategy: String,
    /// The planner.
    pub(crate) planner: String,
    /// Runs.
    pub(crate) n: usize,
    /// Runs that completed.
    pub(crate) completed: usize,
    /// `completed / n`.
    pub(crate) completion_rate: f64,
    /// Makespan of the completed runs (in seconds; `null` if none completed).
    pub(crate) makespan_s: Option<Stat>,
    /// Makespan ÷ physical bound, of the completed runs.
    pub(crate) makespan_ratio: Option<Stat>,
    /// Goal sectors cleaned ÷ goal sectors, over every run (CI clipped to [0, 1]).
    pub(crate) cleaned_fraction: Stat,
    /// Free floor swept ÷ free floor at the end, over every run (CI clipped to [0, 1]).
    pub(crate) coverage: Stat,
    /// Coverage over time; a run that ended early keeps its last value (CI clipped to
    /// [0, 1]).
    pub(crate) coverage_curve: Curve,
}

impl ConfigSummary {
    fn label(&self) -> String {
        format!("{} / {}", self.strategy, self.planner)
    }
}

/// The merged experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Summary {
    /// Runs merged.
    pub(crate) runs: usize,
    /// Per configuration, in the spec's order.
    pub(crate) configs: Vec<ConfigSummary>,
}

/// A configuration (world, strategy, planner) and its runs.
type Group<'a> = ((&'a str, &'a str, &'a str), Vec<&'a RunLine>);

/// The figures of `lines` (sorted by index, as [`read_lines`] gives them).
///
/// # Errors
///
/// [`MergeError::MixedSampling`], [`MergeError::Empty`].
pub(crate) fn summarise(lines: &[RunLine]) -> Result<Summary, MergeError> {
    if lines.is_empty() {
        return Err(MergeError::Empty);
    }
    let mut groups: Vec<Group<'_>> = Vec::new();
    for l in lines {
        let key = (l.world.as_str(), l.strategy.as_str(), l.planner.as_str());
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, g)) => g.push(l),
            None => groups.push((key, vec![l])),
        }
    }
    let mut configs = Vec::new();
    for ((world, strategy, planner), runs) in groups {
        let every = runs[0].sample_every_s;
        if let Some(r) = runs.iter().find(|r| r.sample_every_s != every) {
            return Err(MergeError::MixedSampling {
                config: format!("{world} / {strategy} / {planner}"),
                a: every,
                b: r.sample_every_s,
            });
        }
        let of = |f: fn(&RunLine) -> Option<f64>| -> Vec<f64> {
            runs.iter().filter_map(|r| f(r)).collect()
        };
        let makespans = of(|r| r.makespan_s);
        let ratios = of(|r| r.completed.then_some(r.makespan_ratio));
        let cleaned = of(|r| Some(r.cleaned_fraction));
        let coverage = of(|r| Some(r.coverage));
        let completed = makespans.len();
        configs.push(ConfigSummary {
            world: world.to_owned(),
            strategy: strategy.to_owned(),
            planner: planner.to_owned(),
            n: runs.len(),
            completed,
            completion_rate: completed as f64 / runs.len() as f64,
            makespan_s: stat(&makespans),
            makespan_ratio: stat(&ratios),
            cleaned_fraction: fraction_stat(&cleaned).ok_or(MergeError::Empty)?,
            coverage: fraction_stat(&coverage).ok_or(MergeError::Empty)?,
            coverage_curve: curve(&runs, every),
        });
    }
    Ok(Summary {
        runs: lines.len(),
        configs,
    })
}

/// The mean and CI of the runs' coverage at each sample time, each run carried at its
/// last value after it ended.
fn curve(runs: &[&RunLine], every: f64) -> Curve {
    let len = runs
        .iter()
        .map(|r| r.coverage_samples.len())
        .max()
        .unwrap_or(0);
    let mut c = Curve {
        every_s: every,
        mean: Vec::with_capacity(len),
        lo: Vec::with_capacity(len),
        hi: Vec::with_capacity(len),
    };
    let mut column = Vec::with_capacity(runs.len());
    for k in 0..len {
        column.clear();
        column.extend(runs.iter().filter_map(|r| {
            r.coverage_samples
                .get(k)
                .or(r.coverage_samples.last())
                .copied()
        }));
        let s = stat(&column).unwrap_or(Stat {
            n: 0,
            mean: 0.0,
            sd: 0.0,
            ci95: [0.0, 0.0],
        });
        c.mean.push(s.mean);
        c.lo.push(s.ci95[0].max(0.0));
        c.hi.push(s.ci95[1].min(1.0));
    }
    c
}

/// `mean [lo, hi]` times `scale`, or a dash.
fn ci(s: Option<&Stat>, scale: f64, decimals: usize) -> String {
    s.map_or_else(
        || "—".to_owned(),
        |s| {
            format!(
                "{:.d$} [{:.d$}, {:.d$}]",
                s.mean * scale,
                s.ci95[0] * scale,
                s.ci95[1] * scale,
                d = decimals
            )
        },
    )
}

/// The table as Markdown.
pub(crate) fn markdown(s: &Summary) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| world | strategy | planner | n | completed | makespan (s), mean [95 % CI] | makespan ÷ bound | cleaned (%) | coverage (%) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for c in &s.configs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.0} % | {} | {} | {} | {} |",
            c.world,
            c.strategy,
            c.planner,
            c.n,
            100.0 * c.completion_rate,
            ci(c.makespan_s.as_ref(), 1.0, 0),
            ci(c.makespan_ratio.as_ref(), 1.0, 2),
            ci(Some(&c.cleaned_fraction), 100.0, 1),
            ci(Some(&c.coverage), 100.0, 1),
        );
    }
    md
}

/// A file name from free text.
pub(crate) fn slug(text: &str) -> String {
    let mut s = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('_') {
            s.push('_');
        }
    }
    s.trim_matches('_').to_owned()
}

/// One coverage-over-time plot per world: (file name, SVG).
pub(crate) fn coverage_plots(s: &Summary) -> Vec<(String, String)> {
    let mut worlds: Vec<&str> = Vec::new();
    for c in &s.configs {
        if !worlds.contains(&c.world.as_str()) {
            worlds.push(&c.world);
        }
    }
    worlds
        .into_iter()
        .map(|world| {
            let configs: Vec<&ConfigSummary> =
                s.configs.iter().filter(|c| c.world == world).collect();
            let bands: Vec<Band> = configs
                .iter()
                .map(|c| {
                    let k = &c.coverage_curve;
                    Band {
                        name: format!("{} (n = {})", c.label(), c.n),
                        x: (0..k.mean.len()).map(|i| i as f64 * k.every_s).collect(),
                        mean: k.mean.iter().map(|v| 100.0 * v).collect(),
                        lo: k.lo.iter().map(|v| 100.0 * v).collect(),
                        hi: k.hi.iter().map(|v| 100.0 * v).collect(),
                    }
                })
                .collect();
            let svg = band_plot(
                &format!("{world}: floor swept over time"),
                "time (s)",
                "free floor swept (%)",
                &bands,
                Some(100.0),
            );
            (format!("coverage_{}.svg", slug(world)), svg)
        })
        .collect()
}

/// Makespan (completed runs) per configuration, grouped by world.
pub(crate) fn makespan_plot(s: &Summary) -> String {
    let rows: Vec<Interval> = s
        .configs
        .iter()
        .filter_map(|c| {
            c.makespan_s.map(|m| Interval {
                group: c.world.clone(),
                label: format!("{} ({}/{})", c.label(), c.completed, c.n),
                mean: m.mean,
                lo: m.ci95[0],
                hi: m.ci95[1],
                reference: None,
            })
        })
        .collect();
    interval_chart(
        "Makespan per configuration (completed runs / all)",
        "makespan (s)",
        &rows,
        None,
    )
}

/// Writes `summary.md`, `summary.json`, the coverage plots and `makespan.svg` to `dir`;
/// returns the files written.
///
/// # Errors
///
/// The first file that cannot be written.
pub(crate) fn write_all(dir: &Path, s: &Summary) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let json = serde_json::to_string_pretty(s).map_err(|e| e.to_string())?;
    let mut files = vec![
        ("summary.md".to_owned(), markdown(s)),
        ("summary.json".to_owned(), json + "\n"),
    ];
    files.extend(coverage_plots(s));
    files.push(("makespan.svg".to_owned(), makespan_plot(s)));
    let mut written = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}
