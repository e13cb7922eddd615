#!/usr/bin/env python3
"""nplayer_speed.py --ours SOLVE_NFG --gambit-python PY --methods ipa,gnm,simpdiv GAME.nfg...

Side by side on each game and method, one right after the other (same load): ours,
`solve_nfg GAME --method M --json --repeat 5` (fastest of 5 solves, parse excluded), and
Gambit's, `gambit_nplayer.py M GAME 3` (fastest of 3 pygambit calls, parse excluded; one
call if it takes more than 2 s; killed after --timeout seconds). Prints one markdown row
per (method, game): equilibria, worst regret relative to the payoff range, time, speed-up
and, when the counts differ, the speed-up per equilibrium found; then the median
speed-up per method and game shape (the actions of each player). Used for
docs/validation.md."""
import argparse, json, os, statistics, subprocess, sys

HERE = os.path.dirname(os.path.abspath(__file__))


def ours(solver, game, method):
    out = subprocess.run([solver, game, '--method', method, '--json', '--repeat', '5'],
                         capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    shape = 'x'.join(map(str, d['actions']))
    return len(d['equilibria']), d['max_regret'], d['solve_seconds'], d['termination'], shape


def gambit(python, game, method, timeout):
    try:
        out = subprocess.run([python, os.path.join(HERE, 'gambit_nplayer.py'), method, game, '3'],
                             capture_output=True, text=True, timeout=timeout, check=True).stdout
    except subprocess.TimeoutExpired:
        return None
    return json.loads(out)


def ms(s):
    return f'{1e3 * s:.3g} ms'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--ours', required=True)
    ap.add_argument('--gambit-python', required=True)
    ap.add_argument('--methods', default='ipa,gnm,simpdiv')
    ap.add_argument('--timeout', type=float, default=60)
    ap.add_argument('games', nargs='+')
    a = ap.parse_args()
    ratios = {}
    print('| method | game | ours: equilibria | ours: worst relative regret | ours: time '
          '| Gambit: equilibria | Gambit: worst relative regret | Gambit: time | speed-up '
          '| per equilibrium |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for method in a.methods.split(','):
        for game in a.games:
            n, reg, t, term, shp = ours(a.ours, game, method)
            g = gambit(a.gambit_python, game, method, a.timeout)
            name = os.path.basename(game)
            if g is None:
                ratio = a.timeout / t
                row = ['—', '—', f'> {a.timeout:g} s (killed)', f'> {ratio:,.0f}×', '']
            else:
                rng = g['range'] or 1.0
                greg = max(g['regrets'], default=None)
                ratio = g['seconds'] / t
                per = ''
                if len(g['equilibria']) != n:
                    per = ('∞ (Gambit: none)' if not g['equilibria'] else
                           f"{(g['seconds'] / len(g['equilibria'])) / (t / max(n, 1)):,.0f}×")
                row = [str(len(g['equilibria'])),
                       '—' if greg is None else f'{greg / rng:.1e}',
                       ms(g['seconds']), f'{ratio:,.1f}×', per]
            mine = f'{reg / (g["range"] if g else 1.0) if g else reg:.1e}'
            status = '' if term == 'Complete' else f' ({term})'
            print(f'| `{method}` | {name} | {n}{status} | {mine} | {ms(t)} | ' + ' | '.join(row) + ' |')
            sys.stdout.flush()
            ratios.setdefault((method, shp), []).append(ratio)
    print()
    for (method, shp), r in sorted(ratios.items()):
        print(f'{method} {shp}: median speed-up {statistics.median(r):,.1f}× over {len(r)} games '
              f'({", ".join(f"{x:,.1f}" for x in r)})')


if __name__ == '__main__':
    main()
