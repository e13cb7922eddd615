//! The paper's Table 2 experiment (§5.2): a Khepera II covering four arenas for 60 s with
//! every coverage strategy of sweep-coverage — the paper's random walk (algorithm I) and
//! hybrid spiral (algorithm II) as §4.3 has them (`random-walk-paper`, `spiral-paper`
//! with a random escape turn, `spiral-paper-allotted` with a set one) and as we improved
//! them (`random walk`, `hybrid spiral`), and the others — R seeds each, from random start poses,
//! from the centre and from near a wall. Prints, per arena, strategy and start, the mean,
//! standard deviation and 95 % confidence interval of the area covered (cm²), the
//! efficiency η and the redundancy ρ, beside the paper's numbers; for each of the paper's
//! claims and each pair of its two algorithms (ours; the paper's with either escape turn)
//! whether our simulation supports it (one-sided Welch's t-test at the 5 % level,
//! with a bootstrap 95 % CI of the difference); and writes pictures (a trajectory and
//! heat map per arena and strategy, a coverage-over-time plot per arena with each
//! strategy's mean and 95 % band) to a folder.
//!
//! Run with `cargo run --release --example coverage_table2 -- [--runs R] [--seconds 60]
//! [--json] [--pictures DIR] [--starts all|random] [--strategies NAME,…] [--svg FILE]` (pictures default to
//! `coverage_table2/`; `--pictures none` skips them; `--starts random` runs only the
//! random starts, without which the start-point claims are not tested; `--svg FILE`
//! draws the table of the random starts, each mean with its 95 % CI beside the
//! paper's value; `--strategies` runs only the strategies named). `--help`
//! lists the flags; a progress bar shows on a terminal (not with `--json`). A run whose
//! results would not fit in 2 GiB (`--runs` × `--seconds` too large) is refused.

#[path = "cli/coverage_table2.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;
#[allow(dead_code, reason = "shared with the experiment example")]
#[path = "experiment/plot.rs"]
mod plot;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde_json::json;
use std::collections::HashMap;
use sweep::core::{CoverageStrategy, Geometry, Point2, Pose};
use sweep::coverage::stats::{bootstrap_difference_ci95, summary, welch_greater};
use sweep::coverage::{
    Boustrophedon, Composite, EscapeTurn, HybridSpiral, HybridSpiralParams, RandomWalk,
    RandomWalkParams, SpiralStc, SpiralStcParams, WallFollow,
};
use sweep::khepera::KheperaParams;
use sweep::sim::coverage::{CoverageRun, CoverageRunConfig, CoverageSample, run_coverage};
use sweep::world::{SvgOptions, World};

const DT: f64 = 0.01;
const CELL: f64 = 0.005;
/// The strategies' forward speed (m/s): 10 Khepera speed units. The paper gives none.
const SPEED: f64 = 0.08;

/// Makes a fresh strategy for one run from the world and the start pose (the map-based
/// planner reads the map).
type MakeStrategy = fn(&World, Pose) -> Box<dyn CoverageStrategy>;

/// The strategies, with the paper's column for the two it has.
fn strategies() -> Vec<(&'static str, MakeStrategy, Option<usize>)> {
    vec![
        (
            "random walk",
            |_, _| Box::new(RandomWalk::default()),
            Some(0),
        ),
        (
            "hybrid spiral",
            |_, _| Box::new(HybridSpiral::default()),
            Some(1),
        ),
        (
            "random-walk-paper",
            |_, _| Box::new(RandomWalk::new(RandomWalkParams::paper()).expect("valid")),
            Some(0),
        ),
        (
            "spiral-paper",
            |_, _| Box::new(HybridSpiral::new(HybridSpiralParams::paper()).expect("valid")),
            Some(1),
        ),
        (
            "spiral-paper-allotted",
            |_, _| {
                let params = HybridSpiralParams {
                    escape_turn: EscapeTurn::Allotted,
                    ..HybridSpiralParams::paper()
                };
                Box::new(HybridSpiral::new(params).expect("valid"))
            },
            Some(1),
        ),
        ("wall follow", |_, _| Box::new(WallFollow::default()), None),
        (
            "boustrophedon",
            |_, _| Box::new(Boustrophedon::default()),
            None,
        ),
        ("composite", |_, _| Box::new(Composite::default()), None),
        (
            "spiral-STC (map)",
            |world, start| {
                Box::new(
                    SpiralStc::new(
                        world,
                        world.bounds(),
                        start,
                        0.035,
                        SpiralStcParams::default(),
                    )
                    .expect("a free start in a valid arena"),
                )
            },
            None,
        ),
    ]
}

/// The paper's four arenas (`sweep_world::arena::table2_arenas`: the block positions are
/// ours, the paper does not give them) with the paper's figures.
fn arenas() -> Vec<(&'static str, World, [f64; 2])> {
    sweep::world::arena::table2_arenas()
        .expect("the Table 2 arenas are valid")
        .into_iter()
        .map(|a| (a.name, a.world, a.paper_cm2))
        .collect()
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Start {
    Random,
    Centre,
    NearWall,
}

impl Start {
    fn name(self) -> &'static str {
        match self {
            Self::Random => "random",
            Self::Centre => "centre",
            Self::NearWall => "near wall",
        }
    }
}

fn start_pose(world: &World, start: Start, rng: &mut ChaCha8Rng) -> Pose {
    let b = world.bounds();
    let r = 0.035;
    match start {
        // The free point nearest the centre (an obstacle may sit on it), on rings of
        // 5 mm, 16 directions each.
        Start::Centre => {
            let c = b.centre();
            let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            for ring in 0..200 {
                for k in 0..16 {
                    let a = f64::from(k) * std::f64::consts::TAU / 16.0;
                    let d = 0.005 * f64::from(ring);
                    let p = Point2::new(c.x + d * a.cos(), c.y + d * a.sin());
                    if world.disc_is_free(p, r + 0.005) {
                        return Pose::new(p.x, p.y, heading);
                    }
                }
            }
            Pose::new(c.x, c.y, heading)
        }
        Start::NearWall => Pose::new(
            b.min.x + r + 0.01,
            b.centre().y,
            std::f64::consts::FRAC_PI_2,
        ),
        Start::Random => {
            sweep::world::arena::random_start(world, r, 0.005, rng).expect("a free start")
        }
    }
}

/// One run.
fn run(world: &World, make: MakeStrategy, start: Start, seed: u64, seconds: f64) -> CoverageRun {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pose = start_pose(world, start, &mut rng);
    let mut strategy = make(world, pose);
    let config = CoverageRunConfig {
        dt: DT,
        seconds,
        cell: CELL,
        reference_speed: SPEED,
        path_every: 10,
        seed: seed ^ 0x9e37_79b9,
        ..CoverageRunConfig::default()
    };
    run_coverage(
        world,
        KheperaParams::khepera_ii(),
        pose,
        &mut *strategy,
        &config,
    )
    .expect("a valid run")
}

fn slug(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    s.trim_matches('_').to_owned()
}

/// The covered area (cm²) over time of several runs sampled alike: mean and 95 % CI.
fn band_of(name: &str, runs: &[&RunSummary]) -> plot::Band {
    let n = runs.iter().map(|r| r.series.len()).min().unwrap_or(0);
    let mut band = plot::Band {
        name: name.to_owned(),
        x: Vec::with_capacity(n),
        mean: Vec::with_capacity(n),
        lo: Vec::with_capacity(n),
        hi: Vec::with_capacity(n),
    };
    let mut column = Vec::with_capacity(runs.len());
    for k in 0..n {
        column.clear();
        column.extend(runs.iter().map(|r| r.series[k].covered_area * 1e4));
        let Some(s) = summary(&column) else { continue };
        band.x.push(runs[0].series[k].time);
        band.mean.push(s.mean);
        band.lo.push(s.ci95[0].max(0.0));
        band.hi.push(s.ci95[1]);
    }
    band
}

/// What the tables and plots need of one run (a whole run, with its path and grid, is
/// kept only for the pictures' first random start).
struct RunSummary {
    covered_area: f64,
    efficiency: f64,
    redundancy: f64,
    coverage: f64,
    visible_contacts: usize,
    longest_stall: f64,
    series: Vec<CoverageSample>,
}

impl RunSummary {
    fn of(run: &CoverageRun) -> Self {
        Self {
            covered_area: run.metrics.covered_area,
            efficiency: run.metrics.efficiency,
            redundancy: run.metrics.redundancy,
            coverage: run.metrics.coverage,
            visible_contacts: run.visible_contacts,
            longest_stall: run.longest_stall,
            series: run.series.clone(),
        }
    }
}

/// The most memory the runs' results may take.
const MAX_RESULT_BYTES: usize = 2 << 30;

struct Claim {
    text: String,
    /// (arena, strategy, start) of the sample that should be larger, then the smaller.
    greater: (&'static str, &'static str, Start),
    smaller: (&'static str, &'static str, Start),
}

/// The pairs of the paper's two algorithms whose claims are tested: (label, random walk,
/// spiral).
const PAIRS: [(&str, &str, &str); 3] = [
    ("ours", "random walk", "hybrid spiral"),
    ("paper", "random-walk-paper", "spiral-paper"),
    (
        "paper, allotted turn",
        "random-walk-paper",
        "spiral-paper-allotted",
    ),
];

/// The paper's claims, for each pair of [`PAIRS`].
fn claims() -> Vec<Claim> {
    let (empty, one, five) = (
        "800x500 empty",
        "800x500 one obstacle 100 cm2",
        "800x500 five obstacles 150 cm2",
    );
    let mut out = Vec::new();
    for (label, walk, spiral) in PAIRS {
        let claim = |text: &str, greater, smaller| Claim {
            text: format!("[{label}: {walk} / {spiral}] {text}"),
            greater,
            smaller,
        };
        out.extend([
            claim(
                "spiral beats random in the larger empty arena (800x500, random starts)",
                (empty, spiral, Start::Random),
                (empty, walk, Start::Random),
            ),
            claim(
                "random beats spiral among obstacles (five obstacles, random starts)",
                (five, walk, Start::Random),
                (five, spiral, Start::Random),
            ),
            claim(
                "random beats spiral among obstacles (one obstacle, random starts)",
                (one, walk, Start::Random),
                (one, spiral, Start::Random),
            ),
            claim(
                "the spiral is best from the centre (800x500 empty: centre vs near a wall)",
                (empty, spiral, Start::Centre),
                (empty, spiral, Start::NearWall),
            ),
            claim(
                "the spiral is best from the centre (800x500 empty: centre vs random starts)",
                (empty, spiral, Start::Centre),
                (empty, spiral, Start::Random),
            ),
        ]);
    }
    out
}

#[allow(clippy::too_many_lines)]
fn main() -> Result<(), String> {
    let args = <cli::Args as clap::Parser>::parse();
    // at most cli::MAX_RUNS (clap checks)
    let runs = usize::try_from(args.runs).unwrap_or(cli::MAX_RUNS);
    let seconds = args.seconds;
    let json_out = args.json;
    let pictures = args.pictures_dir();
    let starts = match args.starts {
        cli::Starts::All => vec![Start::Random, Start::Centre, Start::NearWall],
        cli::Starts::Random => vec![Start::Random],
    };
    let clock = std::time::Instant::now();
    let mut strategies = strategies();
    if !args.strategies.is_empty() {
        if let Some(unknown) = args
            .strategies
            .iter()
            .find(|name| !strategies.iter().any(|s| s.0 == name.as_str()))
        {
            let known: Vec<&str> = strategies.iter().map(|s| s.0).collect();
            <cli::Args as clap::CommandFactory>::command()
                .error(
                    clap::error::ErrorKind::InvalidValue,
                    format!(
                        "--strategies: no strategy {unknown:?}; the strategies are: {}",
                        known.join(", ")
                    ),
                )
                .exit();
        }
        strategies.retain(|s| args.strategies.iter().any(|name| name == s.0));
    }
    let arenas = arenas();
    // every (arena, strategy, start, seed) in parallel
    let mut jobs: Vec<(usize, usize, Start, u64)> = Vec::new();
    for a in 0..arenas.len() {
        for s in 0..strategies.len() {
            for &st in &starts {
                jobs.extend((0..runs as u64).map(|seed| (a, s, st, seed)));
            }
        }
    }
    // one sample a second (CoverageRunConfig's default) and the summary's fields
    let per_run = (seconds.ceil() as usize + 2) * size_of::<CoverageSample>()
        + size_of::<RunSummary>()
        + size_of::<(usize, usize, Start, u64)>();
    if jobs.len().saturating_mul(per_run) > MAX_RESULT_BYTES {
        return Err(format!(
            "{} runs of {seconds} s would keep about {} MiB of results, beyond the limit of {} MiB: use fewer --runs or --seconds",
            jobs.len(),
            jobs.len().saturating_mul(per_run) >> 20,
            MAX_RESULT_BYTES >> 20
        ));
    }
    let bar = common::progress(jobs.len() as u64, json_out, "runs");
    let results: Vec<(RunSummary, Option<CoverageRun>)> = jobs
        .par_iter()
        .map(|&(a, s, st, seed)| {
            let r = run(&arenas[a].1, strategies[s].1, st, seed, seconds);
            bar.inc(1);
            let keep = st == Start::Random && seed == 0;
            (RunSummary::of(&r), keep.then_some(r))
        })
        .collect();
    bar.finish_and_clear();
    let elapsed = clock.elapsed().as_secs_f64();
    let mut by_key: HashMap<(usize, usize, Start), Vec<&RunSummary>> = HashMap::new();
    let mut first_random: HashMap<(usize, usize), &CoverageRun> = HashMap::new();
    for (job, (r, whole)) in jobs.iter().zip(&results) {
        by_key.entry((job.0, job.1, job.2)).or_default().push(r);
        if let Some(w) = whole {
            first_random.insert((job.0, job.1), w);
        }
    }
    let mut rows = Vec::new();
    // the random starts' means and CIs, for `--svg`
    let mut chart = Vec::new();
    let mut samples: HashMap<(&str, &str, Start), Vec<f64>> = HashMap::new();
    if !json_out {
        outln!(
            "Table 2: cm² covered in {seconds} s by a Khepera II at {:.0} mm/s, {runs} runs each (5 mm grid, 70 mm footprint)",
            SPEED * 1e3
        );
    }
    for (ai, (arena, _, paper)) in arenas.iter().enumerate() {
        for (si, (strategy, _, column)) in strategies.iter().enumerate() {
            for &start in &starts {
                let group = &by_key[&(ai, si, start)];
                let cm2: Vec<f64> = group.iter().map(|r| r.covered_area * 1e4).collect();
                let s = summary(&cm2).ok_or("no runs")?;
                let mean = |f: fn(&RunSummary) -> f64| {
                    group.iter().map(|r| f(r)).sum::<f64>() / group.len() as f64
                };
                let eta = mean(|r| r.efficiency);
                let rho = mean(|r| r.redundancy);
                let coverage = mean(|r| r.coverage);
                let contacts = mean(|r| r.visible_contacts as f64);
                let stall = mean(|r| r.longest_stall);
                let paper_cm2 = column.map(|c| paper[c]);
                if !json_out {
                    outln!(
                        "{arena:<31} {strategy:<21} {:<9} {:>6.0} ± {:>4.0} cm²  CI [{:>5.0}, {:>5.0}]  {:>3.0} %  η {:.2}  ρ {:.2}  paper {}",
                        start.name(),
                        s.mean,
                        s.sd,
                        s.ci95[0],
                        s.ci95[1],
                        coverage * 100.0,
                        eta,
                        rho,
                        paper_cm2.map_or_else(|| "—".to_owned(), |p| format!("{p:.0}"))
                    );
                }
                rows.push(json!({"arena": arena, "strategy": strategy, "start": start.name(), "runs": runs,
                    "mean_cm2": s.mean, "sd_cm2": s.sd, "ci95_cm2": s.ci95, "eta": eta, "rho": rho,
                    "coverage": coverage, "visible_contacts": contacts, "longest_stall_s": stall,
                    "paper_cm2": paper_cm2}));
                if start == Start::Random {
                    chart.push(plot::Interval {
                        group: (*arena).to_owned(),
                        label: (*strategy).to_owned(),
                        mean: s.mean,
                        lo: s.ci95[0],
                        hi: s.ci95[1],
                        reference: paper_cm2,
                    });
                }
                samples.insert((arena, strategy, start), cm2);
            }
        }
    }
    let claims = claims();
    let mut claim_rows = Vec::new();
    for (k, claim) in claims.iter().enumerate() {
        let get = |key: &(&'static str, &'static str, Start)| {
            samples.get(key).cloned().unwrap_or_default()
        };
        let (a, b) = (get(&claim.greater), get(&claim.smaller));
        if a.is_empty() || b.is_empty() {
            if !json_out {
                outln!(
                    "claim: {}: not tested (its starts or strategies were not run: --starts all, every strategy)",
                    claim.text
                );
            }
            claim_rows.push(
                json!({"claim": claim.text, "supported": false, "tested": false, "p_value": null}),
            );
            continue;
        }
        let (t, df, p) = welch_greater(&a, &b).unwrap_or((0.0, 0.0, 1.0));
        let ci = bootstrap_difference_ci95(&a, &b, 10_000, k as u64).unwrap_or([0.0, 0.0]);
        let supported = p < 0.05;
        if !json_out {
            outln!(
                "claim: {}: {} (Welch's t = {t:.2}, df = {df:.1}, one-sided p = {p:.2e}; difference {:.0} cm², bootstrap 95 % CI [{:.0}, {:.0}])",
                claim.text,
                if supported {
                    "supported"
                } else {
                    "NOT supported"
                },
                summary(&a).map_or(0.0, |s| s.mean) - summary(&b).map_or(0.0, |s| s.mean),
                ci[0],
                ci[1]
            );
        }
        claim_rows.push(json!({"claim": claim.text, "supported": supported, "tested": true, "p_value": p,
            "test": "one-sided Welch's t-test, 5 % level", "t": t, "df": df,
            "difference_ci95_cm2": ci, "difference_test": "percentile bootstrap, 10,000 resamples"}));
    }
    if let Some(file) = &args.svg {
        let svg = plot::interval_chart(
            &format!("Table 2: area covered in {seconds} s, {runs} random starts per row"),
            "covered area (cm²)",
            &chart,
            Some("the paper's value"),
        );
        std::fs::write(file, svg).map_err(|e| format!("{}: {e}", file.display()))?;
    }
    if let Some(dir) = &pictures {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        // every first random run's picture, drawn in parallel (the heat maps are the
        // serial tail's largest part)
        let cells: Vec<(usize, usize)> = (0..arenas.len())
            .flat_map(|a| (0..strategies.len()).map(move |s| (a, s)))
            .collect();
        let drawn: Vec<String> = cells
            .par_iter()
            .map(|&(ai, si)| {
                first_random[&(ai, si)].to_svg(
                    &arenas[ai].1,
                    SvgOptions {
                        scale: 1200.0,
                        margin: 24.0,
                        labels: false,
                    },
                )
            })
            .collect();
        let mut drawn = drawn.into_iter();
        for (ai, (arena, _, _)) in arenas.iter().enumerate() {
            let mut curves = Vec::new();
            for (si, (strategy, _, _)) in strategies.iter().enumerate() {
                let group = &by_key[&(ai, si, Start::Random)];
                let svg = drawn.next().unwrap_or_default();
                let file = dir.join(format!("{}_{}.svg", slug(arena), slug(strategy)));
                std::fs::write(&file, svg).map_err(|e| format!("{}: {e}", file.display()))?;
                curves.push(band_of(strategy, group));
            }
            let free = first_random[&(ai, 0)].metrics.free_area * 1e4;
            let plot = plot::band_plot(
                &format!("{arena}: {runs} random starts (free floor {free:.0} cm²)"),
                "time (s)",
                "covered (cm²)",
                &curves,
                Some(free),
            );
            let file = dir.join(format!("{}_coverage_time.svg", slug(arena)));
            std::fs::write(&file, plot).map_err(|e| format!("{}: {e}", file.display()))?;
        }
        if !json_out {
            outln!("pictures: {}/", dir.display());
        }
    }
    if json_out {
        outln!(
            "{}",
            json!({"seconds": seconds, "dt": DT, "cell_m": CELL, "speed_m_s": SPEED,
                "elapsed_s": elapsed, "rows": rows, "claims": claim_rows})
        );
    } else {
        outln!(
            "{} runs of {seconds} s simulated in {elapsed:.1} s ({} threads)",
            results.len(),
            rayon::current_num_threads()
        );
    }
    Ok(())
}
