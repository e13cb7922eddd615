#!/usr/bin/env python3
"""check_writer.py - Gambit reads the .nfg files sweep-game writes.

For random games (gambit_peer.py --random N K SEED), writes the game with sweep-game's
writer in both forms (solve_nfg GAME.json --write-nfg / --write-nfg-payoffs), reads each
file with pygambit.read_nfg, and checks that Gambit sees exactly the same payoffs
(= -costs, with the profile order converted) and the same enumpure equilibria.

Usage (from the workspace root):
    /tmp/gambit/bin/python crates/sweep-game/tools/check_writer.py \
        --peer ../shared/tools/gambit_peer.py --ours /tmp/target-game/release/examples/solve_nfg
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pygambit as gbt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peer", required=True)
    ap.add_argument("--ours", required=True)
    ap.add_argument("--seeds", type=int, default=5)
    a = ap.parse_args()
    total = agree = 0
    with tempfile.TemporaryDirectory() as d:
        for n, k in [(2, 3), (2, 6), (3, 3), (4, 3), (5, 2), (6, 2)]:
            for seed in range(1, a.seeds + 1):
                gj = os.path.join(d, "g.json")
                subprocess.run([sys.executable, a.peer, "--random", str(n), str(k), str(seed),
                                "-o", gj], check=True, capture_output=True)
                g = json.load(open(gj))
                C = np.array(g["costs"]).reshape(tuple(g["actions"]) + (n,))
                outs = [os.path.join(d, "o.nfg"), os.path.join(d, "p.nfg")]
                ours = json.loads(subprocess.run(
                    [a.ours, gj, "--method", "pure", "--json", "--write-nfg", outs[0],
                     "--write-nfg-payoffs", outs[1]], check=True, capture_output=True,
                    text=True).stdout)
                for f in outs:
                    total += 1
                    game = gbt.read_nfg(f)
                    arrs = [np.asarray(x, dtype=float) for x in game.to_arrays()]
                    same = all(np.array_equal(-arrs[i], C[..., i]) for i in range(n))
                    eqs = sorted([[list(eq[s] for s in p.strategies).index(1)
                                   for p in game.players]
                                  for eq in gbt.nash.enumpure_solve(game).equilibria])
                    ok = same and eqs == ours["pure_nash"]
                    agree += ok
                    if not ok:
                        print("MISMATCH", n, k, seed, f, file=sys.stderr)
    print(json.dumps({"files_written": total, "gambit_reads_identically": agree}))
    return 0 if agree == total else 1


if __name__ == "__main__":
    sys.exit(main())
