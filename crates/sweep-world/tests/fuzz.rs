//! The world loader against hostile input: arbitrary bytes and mutations of valid world
//! files always give `Ok` or `Err`, never a panic, a hang or unbounded memory; and the
//! corpus of hostile files in `tests/corpus/worlds/` gives the documented answers.

use proptest::prelude::*;
use std::time::{Duration, Instant};
use sweep_world::{Error, Warning, World};

/// A valid world of two rooms, a corridor of two parts, three doors and furniture.
const VALID: &str = r#"{
  "name": "fuzz seed",
  "sectors": [
    { "id": "A",  "top_left": [0.0, 7.0], "bottom_right": [4.0, 3.0], "cluttering": 0.3 },
    { "id": "B",  "top_left": [4.0, 7.0], "bottom_right": [8.0, 3.0], "centre": [6.0, 5.5] },
    { "id": "C1", "top_left": [0.0, 3.0], "bottom_right": [4.0, 0.0] },
    { "id": "C2", "top_left": [4.0, 3.0], "bottom_right": [8.0, 0.0] }
  ],
  "doors": [
    { "id": "DA", "sectors": ["A", "C1"], "centre": [2.0, 3.0], "radius": 0.45, "open_probability": 0.95 },
    { "id": "DB", "sectors": ["B", "C2"], "centre": [6.0, 3.0], "radius": 0.45, "open_probability": 0.8 },
    { "id": "DAB", "sectors": ["A", "B"], "centre": [4.0, 5.0], "radius": 0.4, "open_probability": 0.02 }
  ],
  "links": [["C1", "C2"]],
  "furniture": [
    { "id": "desk", "reflectivity": 0.8,
      "shape": { "rectangle": { "top_left": [0.5, 6.5], "bottom_right": [2.0, 5.8] } } },
    { "id": "bin", "reflectivity": 0.0, "shape": { "circle": { "centre": [7.3, 6.3], "radius": 0.2 } } },
    { "id": "cabinet", "reflectivity": 0.5,
      "shape": { "convex_polygon": { "points": [[5.0, 6.9], [5.0, 6.3], [5.8, 6.3], [6.1, 6.6]] } } }
  ],
  "goals": ["A", "B", "C1", "C2"],
  "starts": ["C1", "C2"]
}"#;

/// Far beyond what loading any input below takes (a few milliseconds): a guard against
/// hangs, not a speed target.
const HANG: Duration = Duration::from_secs(5);

/// The process's peak resident memory (Linux `VmHWM`, KiB), where the system tells it.
fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Loads `text` (and lints it when valid), checking the time taken.
fn load(text: &str) -> Result<World, Error> {
    let start = Instant::now();
    let world = World::from_json(text);
    if let Ok(w) = &world {
        let _ = w.lint();
        let _ = w.to_json();
    }
    assert!(start.elapsed() < HANG, "took {:?}", start.elapsed());
    world
}

/// Hostile numbers a mutation writes in place of a number of the file.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-300",
    "5e-8",
    "1e6",
    "1000001",
    "2e6",
    "1e400",
    "-1",
    "0.5",
    "18446744073709551615",
    "1e-7",
    "3.0000001",
];

/// Hostile strings a mutation writes in place of an id.
const IDS: &[&str] = &["", " ", "A", "B", "DA", "C1", "\u{0}", "ä\u{301}", "desk"];

/// One edit of the text.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the k-th number literal.
    Number(usize, usize),
    /// Replace the k-th string literal.
    Id(usize, usize),
    /// Delete a byte range.
    Delete(usize, usize),
    /// Repeat a byte range right after itself.
    Repeat(usize, usize),
    /// Insert a byte.
    Insert(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0..200usize, 0..NUMBERS.len()).prop_map(|(k, v)| Mutation::Number(k, v)),
        (0..80usize, 0..IDS.len()).prop_map(|(k, v)| Mutation::Id(k, v)),
        (0..2_000usize, 1..40usize).prop_map(|(at, n)| Mutation::Delete(at, n)),
        (0..2_000usize, 1..400usize).prop_map(|(at, n)| Mutation::Repeat(at, n)),
        (0..2_000usize, any::<u8>()).prop_map(|(at, b)| Mutation::Insert(at, b)),
    ]
}

/// The byte ranges of number literals (`numbers`) or string literals in `text`.
fn literals(text: &[u8], numbers: bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        if c == b'"' {
            let end = text[i + 1..]
                .iter()
                .position(|&b| b == b'"')
                .map_or(text.len(), |p| i + 1 + p);
            if !numbers {
                out.push((i + 1, end));
            }
            i = end + 1;
        } else if numbers && (c == b'-' || c.is_ascii_digit()) {
            let len = text[i..]
                .iter()
                .position(|&b| !(b.is_ascii_digit() || b"-+.eE".contains(&b)))
                .unwrap_or(text.len() - i);
            out.push((i, i + len));
            i += len;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let len = text.len();
    match *m {
        Mutation::Number(k, v) | Mutation::Id(k, v) => {
            let numbers = matches!(m, Mutation::Number(..));
            let spots = literals(text, numbers);
            if spots.is_empty() {
                return;
            }
            let (a, b) = spots[k % spots.len()];
            let with = if numbers { NUMBERS[v] } else { IDS[v] };
            text.splice(a..b, with.bytes());
        }
        Mutation::Delete(at, n) => {
            let a = at % len.max(1);
            text.drain(a..(a + n).min(len));
        }
        Mutation::Repeat(at, n) => {
            let a = at % len.max(1);
            let piece: Vec<u8> = text[a..(a + n).min(len)].to_vec();
            let b = a + piece.len();
            text.splice(b..b, piece);
        }
        Mutation::Insert(at, byte) => text.insert(at % (len + 1), byte),
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_2026),
        ..ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2_048)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = load(&text);
    }

    #[test]
    fn mutated_worlds_never_panic(edits in proptest::collection::vec(mutation(), 1..6)) {
        let before = peak_rss_kib();
        let mut text = VALID.as_bytes().to_vec();
        for m in &edits {
            apply(&mut text, m);
        }
        let text = String::from_utf8_lossy(&text);
        if let Ok(w) = load(&text) {
            // a valid world saves and loads back to itself
            let again = World::from_json(&w.to_json());
            prop_assert_eq!(again, Ok(w));
        }
        // the input is a few KiB: loading it never takes hundreds of MiB
        if let (Some(b), Some(a)) = (before, peak_rss_kib()) {
            prop_assert!(a.saturating_sub(b) < 256 * 1024, "peak RSS grew {} KiB", a - b);
        }
    }
}

#[test]
fn the_seed_of_the_mutations_is_valid() {
    assert!(load(VALID).unwrap().lint().is_empty());
    let spots = literals(VALID.as_bytes(), true);
    assert!(spots.len() > 40, "{}", spots.len());
    assert!(literals(VALID.as_bytes(), false).len() > 30);
}

/// What loading each corpus file must give: the start of its error message, or `ok`
/// with the warnings' kinds.
const EXPECTED: &[(&str, &str)] = &[
    ("blank_id.json", "sector number 1 has an empty or blank id"),
    ("cluttering_1e308.json", "\"A\" has invalid cluttering"),
    ("deeply_nested.json", "invalid world file"),
    ("door_past_the_wall.json", "door \"D\" is not on a wall"),
    (
        "door_to_door.json",
        "\"D\" would join door \"D\" to door \"D\"",
    ),
    ("duplicate_door_id.json", "duplicate id \"D\""),
    ("empty.json", "invalid world file"),
    (
        "furniture_blocks_the_only_door.json",
        "ok DoorBlocked GoalCutOff",
    ),
    (
        "furniture_fills_a_goal.json",
        "ok DoorBlocked GoalCutOff GoalFilled",
    ),
    ("goals_empty.json", "the goal list is empty"),
    (
        "goals_repeated.json",
        "goal sector \"A\" is listed more than once",
    ),
    ("huge_integer.json", "invalid world file"),
    ("identical_doors.json", "doors \"D\" and \"D copy\" overlap"),
    ("nan_literal.json", "invalid world file"),
    ("needle_polygon.json", "\"needle\" has invalid width"),
    ("no_sectors.json", "the world has no sector"),
    ("number_1e400.json", "invalid world file"),
    (
        "open_probability_5e-324.json",
        "door \"D\" has open probability 5e-324",
    ),
    (
        "overlapping_sectors.json",
        "sectors \"A\" and \"B\" overlap",
    ),
    ("sector_2e6_wide.json", "ok"),
    (
        "self_crossing_polygon.json",
        "furniture \"bowtie\" is not a convex",
    ),
    (
        "self_link.json",
        "\"links[0]\" joins sector \"A\" to itself",
    ),
    (
        "sliver_inside_a_sector.json",
        "\"sliver\" has invalid width",
    ),
    ("speck_1e-300.json", "\"speck\" has invalid width"),
    ("trailing_garbage.json", "invalid world file"),
    ("unknown_field.json", "invalid world file"),
];

fn kind(w: &Warning) -> &'static str {
    match w {
        Warning::DoorBlocked { .. } => "DoorBlocked",
        Warning::GoalCutOff { .. } => "GoalCutOff",
        Warning::GoalFilled { .. } => "GoalFilled",
        _ => "other",
    }
}

#[test]
fn the_corpus_of_hostile_worlds_gives_the_documented_answers() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/corpus/worlds");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let listed: Vec<&str> = EXPECTED.iter().map(|(f, _)| *f).collect();
    assert_eq!(files, listed, "every corpus file has an expected answer");
    for (file, expected) in EXPECTED {
        let text = std::fs::read_to_string(format!("{dir}/{file}")).unwrap();
        let got = match load(&text) {
            Ok(w) => std::iter::once("ok")
                .chain(w.lint().iter().map(kind))
                .collect::<Vec<_>>()
                .join(" "),
            Err(e) => e.to_string(),
        };
        if expected.starts_with("ok") {
            assert_eq!(&got, expected, "{file}");
        } else {
            assert!(got.starts_with(expected), "{file}: {got}");
        }
    }
}
