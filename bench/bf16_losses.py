"""Does bf16 autocast train FB like fp32? The same agent, seed and batches for N updates in fp32 and in bf16, and the
relative difference of each loss averaged over windows of 100 updates.

    python bench/bf16_losses.py --data data/walker_rnd_quick_s0/cache --steps 1000      # quick sizes
    python bench/bf16_losses.py --data ... --hidden 1024 --batch 1024 --steps 1000       # paper sizes (slow on a CPU)
"""
from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import torch

from fbpbrl.config import get_config
from fbpbrl.core import rng
from fbpbrl.data import Dataset
from fbpbrl.fb import FBAgent, FBModel

KEYS = ("fb_loss", "orth_loss", "actor_loss", "q")


def train(ds, fb, steps, threads):
    torch.set_num_threads(threads)
    agent = FBAgent(FBModel(ds.obs_dim, ds.action_dim, fb, seed=0), fb, seed=0)
    g, out, t = rng(0, "fb-batches"), {k: [] for k in KEYS}, time.perf_counter()
    for _ in range(steps):
        m = agent.update(ds.sample_transitions(fb.batch_size, g))
        for k in KEYS: out[k].append(m[k])
    return {k: np.array(v) for k, v in out.items()}, (time.perf_counter() - t) / steps


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", required=True, help="a dataset cache folder")
    ap.add_argument("--domain", default="walker")
    ap.add_argument("--hidden", type=int, default=256); ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--steps", type=int, default=1000); ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args(argv)
    ds = Dataset.open(a.data)
    base = dataclasses.replace(get_config("quick", a.domain).fb, hidden_f=a.hidden, hidden_b=a.hidden, hidden_actor=a.hidden,
                               batch_size=a.batch)
    f32, t32 = train(ds, dataclasses.replace(base, bf16=False), a.steps, a.threads)
    b16, t16 = train(ds, dataclasses.replace(base, bf16=True), a.steps, a.threads)
    print(f"{a.steps} updates, width {a.hidden}, batch {a.batch}, {a.threads} thread(s): fp32 {t32 * 1e3:.1f} ms/update, "
          f"bf16 {t16 * 1e3:.1f} ms/update ({t32 / t16:.2f}×)")
    print(f"{'window':>12}" + "".join(f"{k:>26}" for k in KEYS))
    for lo in range(0, a.steps, max(100, a.steps // 10)):
        hi = min(lo + 100, a.steps); row = f"{lo + 1:>5}–{hi:<6}"
        for k in KEYS:
            x, y = f32[k][lo:hi].mean(), b16[k][lo:hi].mean()
            row += f"{x:>11.4g} {y:>9.4g} {abs(y - x) / max(abs(x), 1e-12):>4.1%}"
        print(row)
    last = {k: abs(b16[k][-100:].mean() - f32[k][-100:].mean()) / max(abs(f32[k][-100:].mean()), 1e-12) for k in KEYS}
    print("last 100 updates, |bf16 − fp32| / |fp32|:", {k: f"{v:.2%}" for k, v in last.items()})


if __name__ == "__main__":
    main()
