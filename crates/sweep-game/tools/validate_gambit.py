#!/usr/bin/env python3
"""validate_gambit.py - check sweep-game against Gambit on random games.

For every configuration (players N, actions K, seed S, team or not) this script
  1. writes a random game with gambit_peer.py --random N K S [--team],
  2. solves it with Gambit (gambit_peer.py GAME.json --write-nfg GAME.nfg), which also
     writes the game as Gambit itself writes .nfg files,
  3. solves Gambit's .nfg file with sweep-game's example
     (solve_nfg GAME.nfg --method all --json), so our .nfg reader is exercised on
     Gambit's own output,
  4. compares pure equilibria (exactly), team optima (team games), and for N = 2 our
     vertex enumeration with Gambit's enummixed and our Lemke-Howson ("accessible"
     equilibria) with Gambit's lcp (as sets, rounded to 6 decimals),
and prints a summary. With --fixtures DIR it copies a small subset (.nfg and the
expected answers) into DIR for the crate's own tests, which need no Python.

Usage (from the workspace root, after building the example in release mode):
    CARGO_TARGET_DIR=/tmp/target-game cargo build --release -p sweep-game --example solve_nfg
    /tmp/gambit/bin/python crates/sweep-game/tools/validate_gambit.py \
        --peer ../shared/tools/gambit_peer.py --ours /tmp/target-game/release/examples/solve_nfg \
        --work /tmp/gambit_validation [--fixtures crates/sweep-game/tests/data]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

CONFIGS = [(2, k) for k in (2, 3, 4, 5, 6, 8)] + [(3, k) for k in (2, 3, 4, 5)] + \
    [(4, k) for k in (2, 3, 4)] + [(5, 2), (5, 3), (6, 2), (6, 3), (7, 2), (8, 2)]


def canon(eqs):
    return sorted(tuple(tuple(round(p, 6) + 0.0 for p in s) for s in e) for e in eqs)


def close(e, f, tol=1e-6):
    return all(abs(x - y) <= tol for s, t in zip(e, f) for x, y in zip(s, t))


def same_set(ours, theirs):
    """Equal as sets of profiles, up to 1e-6 in every probability."""
    return len(ours) == len(theirs) and \
        all(any(close(e, f) for f in theirs) for e in ours) and \
        all(any(close(e, f) for f in ours) for e in theirs)


def subset(small, big):
    return all(any(close(e, f) for f in big) for e in small)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{cmd}: {r.stderr}")
    return r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peer", required=True)
    ap.add_argument("--ours", required=True)
    ap.add_argument("--work", default="/tmp/gambit_validation")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--team-seeds", type=int, default=3)
    ap.add_argument("--extra-two-player", type=int, default=20,
                    help="extra seeds of 2-player games with K = 3..6")
    ap.add_argument("--fixtures", help="copy a subset of games and answers here")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    py = sys.executable
    jobs = []
    for n, k in CONFIGS:
        jobs += [(n, k, s, False) for s in range(1, a.seeds + 1)]
        jobs += [(n, k, s, True) for s in range(1, a.team_seeds + 1)]
    for k in (3, 4, 5, 6):
        jobs += [(2, k, s, False) for s in range(100, 100 + a.extra_two_player)]
    stats = {"games": 0, "pure_agree": 0, "team_games": 0, "team_agree": 0,
             "two_player": 0, "enummixed_agree": 0, "lcp_agree": 0,
             "support_enum_agree": 0, "lcp_subset_of_enummixed": 0,
             "max_regret": 0.0, "by_players": {}}
    failures = []
    fixtures = []
    for n, k, s, team in jobs:
        name = f"game_N{n}_K{k}_S{s}{'_team' if team else ''}"
        gj = os.path.join(a.work, name + ".json")
        gn = os.path.join(a.work, name + ".nfg")
        run([py, a.peer, "--random", str(n), str(k), str(s), "-o", gj] + (["--team"] if team else []))
        cached = os.path.join(a.work, name + ".gambit.json")
        if os.path.exists(cached) and os.path.exists(gn):
            with open(cached) as f:
                ref = json.load(f)
        else:
            ref = json.loads(run([py, a.peer, gj, "--write-nfg", gn, "--no-numpy"]))
            with open(cached, "w") as f:
                json.dump(ref, f)
        ours = json.loads(run([a.ours, gn, "--method", "all", "--json"]))
        stats["games"] += 1
        bp = stats["by_players"].setdefault(str(n), [0, 0])
        bp[0] += 1
        ok = ours["pure_nash"] == ref["pure_nash"]
        stats["pure_agree"] += ok
        bp[1] += ok
        if not ok:
            failures.append((name, "pure", ours["pure_nash"], ref["pure_nash"]))
        expected = {"pure_nash": ref["pure_nash"]}
        if team:
            stats["team_games"] += 1
            t_ok = ours["team_optima"] == ref["team"]["team_optima"]
            stats["team_agree"] += t_ok
            expected["team_optima"] = ref["team"]["team_optima"]
            if not t_ok:
                failures.append((name, "team", ours["team_optima"], ref["team"]["team_optima"]))
        if n == 2:
            tp = ref["two_player"]
            stats["two_player"] += 1
            em, lc = tp["enummixed"]["equilibria"], tp["lcp"]["equilibria"]
            mine_em, mine_lc = ours["mixed"], ours["lemke_howson"]
            mine_se = ours["support_enumeration"]
            stats["enummixed_agree"] += same_set(mine_em, em)
            stats["lcp_agree"] += same_set(mine_lc, lc)
            stats["support_enum_agree"] += same_set(mine_se, em)
            stats["lcp_subset_of_enummixed"] += subset(mine_lc, mine_em)
            stats["gambit_lcp_subset_of_our_enummixed"] = \
                stats.get("gambit_lcp_subset_of_our_enummixed", 0) + subset(lc, mine_em)
            stats["max_regret"] = max(stats["max_regret"], ours["max_regret"])
            if not same_set(mine_em, em):
                failures.append((name, "enummixed", canon(mine_em), canon(em)))
            if not same_set(mine_lc, lc):
                failures.append((name, "lcp", canon(mine_lc), canon(lc)))
            if not same_set(mine_se, em):
                failures.append((name, "support_enumeration", canon(mine_se), canon(em)))
            expected["enummixed"] = tp["enummixed"]["equilibria"]
            expected["lcp"] = tp["lcp"]["equilibria"]
        if s == 1 or (n == 2 and s in (2, 3, 100, 101)):
            fixtures.append((name, gn, expected))
    print(json.dumps({"stats": stats, "failures": failures[:40]}, indent=1))
    if a.fixtures:
        os.makedirs(a.fixtures, exist_ok=True)
        for name, gn, expected in fixtures:
            if os.path.getsize(gn) > 10000:
                continue
            shutil.copy(gn, os.path.join(a.fixtures, name + ".nfg"))
            with open(os.path.join(a.fixtures, name + ".expected.json"), "w") as f:
                json.dump(expected, f, separators=(",", ":"))
                f.write("\n")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
