//! The HTML animation in a real browser: headless Chromium (Debian's `chromium`) loads
//! the page of a short simulated run, runs its script for a few seconds of virtual time,
//! and takes a screenshot. Where no browser is installed the test says plainly that it
//! was skipped (`.ci/run` installs one, so CI always runs it).

use std::path::{Path, PathBuf};
use std::process::Command;
use sweep::core::{Pose, Robot};
use sweep::khepera::KheperaParams;
use sweep::sim::animation::{AnimationFrame, animation_html};
use sweep::sim::{BumpAndTurn, SimConfig, Simulation, arena};
use sweep::world::SvgOptions;

fn browser() -> Option<PathBuf> {
    [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ]
    .iter()
    .find_map(|name| {
        let out = Command::new("which").arg(name).output().ok()?;
        out.status
            .success()
            .then(|| PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
    })
}

fn headless(browser: &Path, extra: &[&str], page: &Path) -> std::process::Output {
    let profile = std::env::temp_dir().join(format!("sweep-chromium-{}", std::process::id()));
    Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--hide-scrollbars",
            "--window-size=1000,800",
            "--virtual-time-budget=4000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("the browser runs")
}

#[test]
fn the_animation_plays_in_headless_chromium() {
    // A short real run: two Kheperas bumping around the paper's small arena.
    let world = arena(0.4, 0.5, Vec::new()).unwrap();
    let config = SimConfig {
        dt: 0.01,
        seed: 3,
        record_every: 0,
    };
    let mut sim = Simulation::new(&world, config).unwrap();
    for (x, y) in [(0.1, 0.1), (0.3, 0.4)] {
        sim.add_khepera(
            KheperaParams::khepera_ii(),
            Pose::new(x, y, 1.0),
            BumpAndTurn::default(),
        )
        .unwrap();
    }
    let mut frames = Vec::new();
    for k in 0..200 {
        sim.run_for(0.1).unwrap();
        frames.push(AnimationFrame {
            time: sim.time(),
            poses: sim
                .robots()
                .iter()
                .map(AsRef::as_ref)
                .map(Robot::pose)
                .collect(),
            labels: vec![format!("bump and turn #{}", k / 50), "wander".into()],
        });
    }
    let html = animation_html(
        &world,
        "two Kheperas",
        &[0.035, 0.035],
        &frames,
        &SvgOptions {
            scale: 1200.0,
            ..SvgOptions::default()
        },
        None,
    );
    let dir = std::env::temp_dir().join(format!("sweep-animation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let page = dir.join("run.html");
    std::fs::write(&page, &html).unwrap();

    let Some(browser) = browser() else {
        eprintln!(
            "SKIPPED: no chromium found on PATH; the HTML animation was written to {} but not tested in a browser (install Debian's `chromium` to run this test)",
            page.display()
        );
        return;
    };
    // The script ran and advanced the animation past the first frame.
    let dom = headless(&browser, &["--dump-dom"], &page);
    let dom = String::from_utf8_lossy(&dom.stdout);
    let frame: usize = dom
        .split("data-frame=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            panic!(
                "the page script did not run: {}",
                &dom[..dom.len().min(2000)]
            )
        });
    assert!(frame > 0, "the animation did not advance");
    assert!(
        dom.contains("robot 2: wander"),
        "the status line shows each robot's task"
    );
    assert!(dom.contains("<circle"), "the robots are drawn");

    // A screenshot: a PNG of the page, kept next to the page for a person to look at.
    let shot = dir.join("run.png");
    let out = headless(
        &browser,
        &[&format!("--screenshot={}", shot.display())],
        &page,
    );
    assert!(
        shot.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(&shot).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "a PNG file");
    assert!(
        png.len() > 10_000,
        "a blank page would compress to almost nothing ({} bytes)",
        png.len()
    );
    eprintln!("screenshot: {}", shot.display());
}
