#!/usr/bin/env python3
"""gambit_nplayer.py METHOD GAME.nfg [REPEAT] - run one of Gambit's N-player methods (enumpure,
logit, liap, simpdiv, gnm, ipa, enumpoly) through pygambit on a .nfg file and print one
JSON object: the equilibria (per player, probabilities), Gambit's regret of each, the
solve's wall time in seconds (parse excluded; the fastest of REPEAT solves, default 1,
no repeat after a solve of more than 2 s) and the payoff range. Used for
docs/validation.md; needs the pygambit venv of gambit_peer.py."""
import sys, time, json, signal
import pygambit as gbt
method=sys.argv[1]; path=sys.argv[2]
g=gbt.read_nfg(path)
def run():
    if method=='logit': return gbt.nash.logit_solve(g)
    if method=='liap': return gbt.nash.liap_solve(g.mixed_strategy_profile())
    if method=='simpdiv': return gbt.nash.simpdiv_solve(g.mixed_strategy_profile(rational=True))
    if method=='enumpure': return gbt.nash.enumpure_solve(g)
    if method=='gnm': return gbt.nash.gnm_solve(g)
    if method=='ipa': return gbt.nash.ipa_solve(g)
    if method=='enumpoly': return gbt.nash.enumpoly_solve(g)
repeat=int(sys.argv[3]) if len(sys.argv)>3 else 1
el=float('inf')
for _ in range(repeat):
    t=time.perf_counter(); r=run(); el=min(el,time.perf_counter()-t)
    if el>2: break
eqs=[[[float(p[s]) for s in pl.strategies] for pl in g.players] for p in r.equilibria]
regs=[float(p.max_regret()) for p in r.equilibria]
pays=[float(g[prof][pl]) for prof in __import__('itertools').product(*[pl.strategies for pl in g.players]) for pl in g.players]
print(json.dumps({"equilibria":eqs,"regrets":regs,"seconds":el,"range":max(pays)-min(pays)}))
