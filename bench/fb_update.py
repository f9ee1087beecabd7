"""Speed of one FB pre-training update (`fbpbrl.fb.FBAgent.update`) on this machine.

Prints the median time per update, updates/s, the FLOPs of one update counted analytically from the layer shapes
and checked against `torch.utils.flop_counter.FlopCounterMode`, the achieved FLOP/s, and that as a fraction of the
machine's measured matmul peak (a large square matmul in the same dtype and thread count).

    python bench/fb_update.py --obs-dim 24 --action-dim 6 --z-dim 100 --hidden-f 1024 --hidden-b 256 \
        --hidden-actor 1024 --batch 1024 --threads 2 --dtype bf16 --steps 20 --warmup 3

FLOP accounting (matmuls only, as FlopCounterMode counts: linear layers, bmm/baddbmm and the batch × batch
products). A linear layer with N rows, fan-in i, fan-out o (per ensemble member) costs 2·N·i·o per pass: once
forward, once for the input gradient when something upstream needs it, once for the weight gradient when its
weights are trained in that backward pass. One update is
  1. B(s') forward, with backward (weight grads; input grads except the first layer, whose input is data);
  2. no-grad targets: actor(s', z), target F(s', a', z) for every member, target B(s'), target M = F̄ B̄ᵀ;
  3. online F(s, a, z) forward + backward (weight grads; input grads except the two first layers), M = F Bᵀ
     (forward + both operand gradients), Cov = B Bᵀ (forward + two operand gradients);
  4. actor step: actor(s, z) forward + backward, F(s, π(s,z), z) forward and *only* the input gradients on the path
     to the action (`backward(inputs=actor params)`: F's weight gradients are skipped, the (s,z) branch of F needs no
     backward at all).
Elementwise work (LayerNorm, tanh, Adam, Polyak) is not counted; at these sizes it is small but not negligible.
"""
from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import torch
from torch.utils.flop_counter import FlopCounterMode

from fbpbrl.config import get_config
from fbpbrl.fb import FBAgent, FBModel


def linear_flops(n, i, o, members=1, fwd=True, grad_in=False, grad_w=False):
    return 2 * n * i * o * members * (int(fwd) + int(grad_in) + int(grad_w))


def analytic_update_flops(obs, act, d, hf, hb, ha, n, ens=2) -> dict:
    "Matmul FLOPs of one update, per phase."
    L = linear_flops
    hf2, ha2 = hf // 2, ha // 2
    b_layers = [(obs, hb), (hb, hb), (hb, d)]
    actor_layers = [(obs, ha), (ha, ha2), (obs + d, ha), (ha, ha2), (2 * ha2, ha), (ha, act)]
    f_layers = [(obs + act, hf), (hf, hf2), (obs + d, hf), (hf, hf2), (2 * hf2, hf), (hf, d)]
    first_f = {0, 2}                # first layers of the (s,a) and (s,z) branches: inputs are data
    first_actor = {0, 2}
    phases = {}
    # 1. online B(s') with backward
    phases["B online fwd+bwd"] = sum(L(n, i, o, 1, True, k > 0, True) for k, (i, o) in enumerate(b_layers))
    # 2. targets (no grad)
    phases["actor(s') target fwd"] = sum(L(n, i, o) for i, o in actor_layers)
    phases["target F fwd"] = sum(L(n, i, o, ens) for i, o in f_layers)
    phases["target B fwd"] = sum(L(n, i, o) for i, o in b_layers)
    phases["target M"] = 2 * ens * n * n * d
    # 3. online F with backward, M and Cov
    phases["F online fwd+bwd"] = sum(L(n, i, o, ens, True, k not in first_f, True) for k, (i, o) in enumerate(f_layers))
    phases["M = F B^T fwd+bwd"] = 3 * 2 * ens * n * n * d
    phases["Cov = B B^T fwd+bwd"] = 3 * 2 * n * n * d
    # 4. actor step
    phases["actor step: actor fwd+bwd"] = sum(L(n, i, o, 1, True, k not in first_actor, True) for k, (i, o) in enumerate(actor_layers))
    # F: forward everywhere; input grads only on the action's path: trunk layers, (s,a) branch layers 1 and 0
    f_grad_in = {0, 1, 4, 5}
    phases["actor step: F fwd + action-path bwd"] = sum(L(n, i, o, ens, True, k in f_grad_in, False) for k, (i, o) in enumerate(f_layers))
    return phases


def sync(device):
    if device.type == "cuda": torch.cuda.synchronize(device)


def measure_peak(dtype, size=4096, reps=5, device=torch.device("cpu")) -> float:
    "FLOP/s of a size × size matmul in `dtype` on `device` (median of `reps`)."
    a = torch.randn(size, size, dtype=dtype, device=device); b = torch.randn(size, size, dtype=dtype, device=device)
    for _ in range(2): a @ b
    ts = []
    for _ in range(reps):
        sync(device); t = time.perf_counter(); a @ b; sync(device); ts.append(time.perf_counter() - t)
    return 2 * size**3 / float(np.median(ts))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--obs-dim", type=int, default=24); p.add_argument("--action-dim", type=int, default=6)
    p.add_argument("--z-dim", type=int, default=100); p.add_argument("--hidden-f", type=int, default=1024)
    p.add_argument("--hidden-b", type=int, default=256); p.add_argument("--hidden-actor", type=int, default=1024)
    p.add_argument("--batch", type=int, default=1024); p.add_argument("--threads", type=int, default=2)
    p.add_argument("--dtype", choices=["fp32", "bf16"], default="fp32")
    p.add_argument("--steps", type=int, default=20); p.add_argument("--warmup", type=int, default=3)
    p.add_argument("--breakdown", action="store_true", help="print the analytic FLOPs per phase")
    p.add_argument("--device", default="cpu", help="cpu or cuda")
    p.add_argument("--compile", action="store_true", help="torch.compile the F, B and actor networks (and targets)")
    p.add_argument("--total", type=int, default=3_000_000, help="updates of a full run, for the projected time")
    a = p.parse_args(argv)
    torch.set_num_threads(a.threads)
    bf16 = a.dtype == "bf16"
    cfg = dataclasses.replace(get_config("paper", "walker").fb, z_dim=a.z_dim, hidden_f=a.hidden_f, hidden_b=a.hidden_b,
                              hidden_actor=a.hidden_actor, batch_size=a.batch, bf16=bf16)
    device = torch.device(a.device)
    agent = FBAgent(FBModel(a.obs_dim, a.action_dim, cfg, seed=0).to(device), cfg, seed=0)
    t_compile = time.perf_counter()
    if a.compile:
        for name in ("f_net", "b_net", "actor_net"): setattr(agent.model, name, torch.compile(getattr(agent.model, name), dynamic=False))
        agent.target_f, agent.target_b = torch.compile(agent.target_f, dynamic=False), torch.compile(agent.target_b, dynamic=False)
    g = np.random.default_rng(0)
    batch = agent.to_tensors({"obs": g.normal(size=(a.batch, a.obs_dim)), "action": g.uniform(-1, 1, (a.batch, a.action_dim)),
                              "next_obs": g.normal(size=(a.batch, a.obs_dim)), "discount": np.ones((a.batch, 1))})
    for _ in range(a.warmup): agent.update(batch)
    sync(device); t_compile = time.perf_counter() - t_compile
    if device.type == "cuda": torch.cuda.reset_peak_memory_stats(device)
    ts = []
    for _ in range(a.steps):
        sync(device); t = time.perf_counter(); agent.update(batch); sync(device); ts.append(time.perf_counter() - t)
    ts = np.array(ts); med = float(np.median(ts))
    peak_mem = torch.cuda.max_memory_allocated(device) / 2**30 if device.type == "cuda" else None

    phases = analytic_update_flops(a.obs_dim, a.action_dim, a.z_dim, a.hidden_f, a.hidden_b, a.hidden_actor, a.batch, cfg.ensemble)
    analytic = sum(phases.values())
    if a.compile: counted = float("nan")       # FlopCounterMode does not see inside compiled graphs
    else:
        with FlopCounterMode(display=False) as fc:
            agent.update(batch)
        counted = fc.get_total_flops()
    peak = measure_peak(torch.bfloat16 if bf16 else torch.float32, 8192 if device.type == "cuda" else 4096, device=device)

    print(f"FB update  obs {a.obs_dim} act {a.action_dim} z {a.z_dim}  h_F {a.hidden_f} h_B {a.hidden_b} h_pi {a.hidden_actor}"
          f"  batch {a.batch}  {a.dtype}  threads {a.threads}  {device}{'  compiled' if a.compile else ''}  ({a.steps} timed, {a.warmup} warm-up)")
    print(f"  time/update     median {med * 1e3:8.1f} ms   (min {ts.min() * 1e3:.1f}, max {ts.max() * 1e3:.1f})")
    print(f"  updates/s       {1 / med:8.2f}            ({600 / med:,.0f} updates in 10 min; {a.total:,} updates in {a.total * med / 3600:,.1f} h)")
    print(f"  warm-up         {t_compile:8.1f} s" + ("   (including compilation)" if a.compile else ""))
    if peak_mem is not None: print(f"  peak memory     {peak_mem:8.2f} GiB (torch.cuda.max_memory_allocated)")
    print(f"  FLOPs/update    analytic {analytic / 1e9:8.3f} GFLOP   FlopCounterMode {counted / 1e9:8.3f} GFLOP"
          f"   (ratio {counted / analytic:.4f})")
    print(f"  achieved        {analytic / med / 1e9:8.1f} GFLOP/s")
    print(f"  matmul peak     {peak / 1e9:8.1f} GFLOP/s  ({a.dtype} square matmul on {device}, {a.threads} threads)"
          f"   -> {analytic / med / peak:6.1%} of peak")
    if a.breakdown:
        for k, v in phases.items(): print(f"    {k:<40} {v / 1e9:8.3f} GFLOP")
        if not a.compile: print("  FlopCounterMode by op:", {str(k): round(v / 1e9, 3) for k, v in fc.get_flop_counts()["Global"].items()})


if __name__ == "__main__":
    main()
