"""Speed of the BT reward ensemble's training updates (`fbpbrl.bt.train_bt_reward`), MLP against transformer.

For each preset and architecture asked for, prints the ensemble's shape, the batch of pairs and the segment length
(the preset's `bt.*` and `prefs.segment_len`), the time per update, updates/s, and what one epoch over the preset's
pairs (`prefs.n_pairs`) and the preset's epoch cap would take at that speed (the cap is an upper bound: training stops
early at `bt.stop_acc`). An update is one step of `train_bt_reward` itself (gathering the segments' inputs from the
dataset rows, the batched forward of all members, the BT loss, Adam), timed as `--steps` updates of a fixed schedule
(`bt.epochs = 0`) after a warm-up call, median over `--repeats` calls. The data are random: 20 episodes of 1,000
steps with the given widths, and random pairs of segments inside them. `--relabel` also times relabelling those
20,000 transitions (`fbpbrl.bt.relabel_all`; a transformer scores each episode in blocks with its prefix).

    python bench/bt_update.py --presets quick paper --archs mlp transformer --threads 2 --steps 20 --repeats 3

The transformer's width and depth are the preset's `bt.hidden` and `bt.layers` (the appendix table's 256 × 3);
`--heads` and `--context` set the rest. Nothing is asserted: on a shared machine a timing is indicative only, and
only numbers from one run compare.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from fbpbrl.bt import bt_ensemble_config, make_reward_ensemble, relabel_all, train_bt_reward
from fbpbrl.config import get_config


class _Data:
    "Random ExORL-shaped rows: what train_bt_reward and relabel_all read of a Dataset."
    def __init__(self, obs_dim: int, action_dim: int, episodes: int = 20, T: int = 1000, seed: int = 0):
        g = np.random.default_rng(seed)
        self.episode_len, self.n_episodes, self.n_transitions = T, episodes, episodes * T
        self.observation = g.normal(size=(episodes * (T + 1), obs_dim)).astype(np.float32)
        self.action = g.uniform(-1, 1, size=(episodes * (T + 1), action_dim)).astype(np.float32)


class _Pairs:
    "Random labelled pairs of k-step segments inside the episodes of `data`."
    def __init__(self, data: _Data, n: int, k: int, seed: int = 1):
        g = np.random.default_rng(seed)
        s = g.integers(0, data.n_episodes, size=(2, n)) * data.episode_len + g.integers(0, data.episode_len - k + 1, size=(2, n))
        self.starts1, self.starts2, self.k = s[0], s[1], k
        self.labels = g.choice(np.array([1.0, -1.0, 0.0], np.float32), size=n)


def bench(preset: str, arch: str, data: _Data, steps: int, repeats: int, heads: int, context: int, inputs: str, relabel: bool) -> dict:
    fb = get_config(preset)
    k = min(fb.prefs.segment_len, data.episode_len)
    fields = {"epochs": 0, "steps": steps, "arch": arch}
    if arch == "transformer": fields.update(heads=heads, context=context)
    cfg = bt_ensemble_config(fb.bt, **fields)
    pairs = _Pairs(data, max(cfg.batch, 256), k)
    train_bt_reward(data, pairs, bt_ensemble_config(cfg, steps=2), progress=False, inputs=inputs)   # warm-up: allocator, kernels
    times = []
    for r in range(repeats):
        t0 = time.perf_counter()
        model, _ = train_bt_reward(data, pairs, cfg, seed=r, progress=False, inputs=inputs)
        times.append((time.perf_counter() - t0) / steps)
    med = statistics.median(times)
    out = {"preset": preset, "arch": arch, "members": cfg.members, "hidden": cfg.hidden, "layers": cfg.layers, "batch": cfg.batch, "k": k,
           "prefix": getattr(model, "prefix", 0), "ms": 1e3 * med, "updates_per_s": 1 / med,
           "epoch_s": -(-fb.prefs.n_pairs // cfg.batch) * med, "cap_h": fb.bt.epochs * -(-fb.prefs.n_pairs // cfg.batch) * med / 3600,
           "params": sum(p.numel() for p in model.parameters())}
    if relabel:
        t0 = time.perf_counter(); relabel_all(model, data); out["relabel_per_s"] = data.n_transitions / (time.perf_counter() - t0)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--presets", nargs="+", default=["quick", "paper"], choices=["smoke", "quick", "paper"])
    ap.add_argument("--archs", nargs="+", default=["mlp", "transformer"], choices=["mlp", "transformer"])
    ap.add_argument("--obs-dim", type=int, default=24)            # walker
    ap.add_argument("--action-dim", type=int, default=6)
    ap.add_argument("--inputs", default="next_obs", choices=["next_obs", "obs_action"], help="what a token / MLP input is")
    ap.add_argument("--heads", type=int, default=4, help="transformer: attention heads")
    ap.add_argument("--context", type=int, default=16, help="transformer: attention band")
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    ap.add_argument("--steps", type=int, default=20, help="timed updates per call")
    ap.add_argument("--repeats", type=int, default=3, help="timed calls (median)")
    ap.add_argument("--relabel", action="store_true", help="also time relabelling 20,000 transitions")
    a = ap.parse_args()
    if a.threads: torch.set_num_threads(a.threads)
    data = _Data(a.obs_dim, a.action_dim)
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, cpu, obs {a.obs_dim}, action {a.action_dim}, inputs {a.inputs}, "
          f"{a.steps} updates × {a.repeats} calls (median)")
    print(f"{'preset':6s} {'arch':11s} {'shape':>14s} {'params':>9s} {'batch':>5s} {'k':>4s} {'prefix':>6s} {'ms/update':>10s} {'updates/s':>10s} "
          f"{'1 epoch':>9s} {'epoch cap':>10s}" + (f" {'relabel/s':>10s}" if a.relabel else ""))
    for p in a.presets:
        for arch in a.archs:
            r = bench(p, arch, data, a.steps, a.repeats, a.heads, a.context, a.inputs, a.relabel)
            shape = f"{r['members']}×{r['hidden']}×{r['layers']}"
            print(f"{r['preset']:6s} {r['arch']:11s} {shape:>14s} {r['params']:>9,d} {r['batch']:>5d} {r['k']:>4d} {r['prefix']:>6d} {r['ms']:>10.1f} "
                  f"{r['updates_per_s']:>10.2f} {r['epoch_s']:>8.1f}s {r['cap_h']:>9.2f}h" + (f" {r['relabel_per_s']:>10,.0f}" if a.relabel else ""))


if __name__ == "__main__":
    main()
