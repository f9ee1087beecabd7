"""Does a pre-trained FB believe its own values? Q calibration and linear realizability along an FB run.

For each checkpoint and task, z_r is inferred from the true reward (the zero-shot protocol's 10,000 labelled
states), and the actor π(·, z_r) is rolled out. The reward that z_r stands for in FB is r_z(s) = B(s)ᵀ Cov_B⁻¹ z_r,
Cov_B = E_ρ[B Bᵀ] on the data (so E_ρ[B r_z] = z_r, and Q(s, a, z_r) = F(s, a, z_r)ᵀ z_r is its Q-function). Along
each rollout the script compares

* **Q_pred**: the ensemble mean of F(s_t, a_t, z_r)ᵀ z_r, at start times t = 0, 50, 100, ... ;
* **Q_mc**: the discounted sum Σ_k γ^k r_z(s_{t+1+k}) that the rollout actually collected from t, truncated
  where γ^k < 0.01 (228 steps at γ 0.98, 459 at 0.99);

and reports their ratio (> 1: F overestimates what its own actor achieves), and the linear realizability of the true
reward: R² of the least-squares fit r ≈ Bᵀw + c on 20,000 dataset states, and the same w, c on the rollout's states
(where the actor goes). The printed ratio is mean Q_pred / mean Q_mc over the domain's tasks. It writes `results/qcal_<name>.json` and `figures/fb_q_calibration_<name>.png`.

    python bench/q_calibration.py --run runs/zoo/cheetah_quick_s0 --data data/cheetah_rnd_quick_s0 \\
        --steps 2500,10000,20000,40000,70000,100000 --episodes 5
    python bench/q_calibration.py --plot results/qcal_cheetah_quick_s0.json        # redraw the figure

Nothing is asserted: a few episodes per point are indicative only. Run it alone for its wall time.
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
import torch

from fbpbrl.config import TASKS, eval_seed
from fbpbrl.core import Timer, repo_root, write_result
from fbpbrl.data import Dataset
from fbpbrl.envs import split_task
from fbpbrl.evaluate import fb_policy, reward_sample, rollout
from fbpbrl.fb import load_model
from fbpbrl.runs import read_state


def calibrate(model, ds, task_id: str, episodes: int, seed: int,
              b: torch.Tensor,          # n × d float64: B of the fixed dataset states (one per checkpoint)
              r_true: torch.Tensor,     # n float64: the task's true reward of those states
              gamma: float, n_labelled: int = 10_000, every: int = 50) -> dict:
    "Q_pred, Q_mc, their ratio, the return and the realizability R² (data, rollout) of one model on one task."
    domain, task = split_task(task_id)
    next_obs, r_lab = reward_sample(ds, task_id, n_labelled, seed)             # the labelled states of the run's own curve evaluation
    z = model.infer_z_from_rewards(next_obs, r_lab)                           # d
    w = torch.linalg.solve(b.T @ b / len(b), z.double())                       # Cov_B⁻¹ z: r_z(s) = B(s)·w
    ro = rollout(domain, task, fb_policy(model, z, episodes), n_episodes=episodes, seed=seed, record_states=True)
    obs = torch.as_tensor(ro.observation)                                      # e × (T+1) × obs_dim
    act = torch.as_tensor(ro.action)                                           # row t+1 is the action taken at obs t
    e, T1, _ = obs.shape
    b_roll = model.backward(obs.reshape(e * T1, -1)).double()                 # e(T+1) × d
    r_z = (b_roll @ w).reshape(e, T1)                                          # e × (T+1), r_z(s_t)
    H = math.ceil(math.log(0.01) / math.log(gamma))
    disc = gamma ** torch.arange(H, dtype=torch.float64)
    starts = list(range(0, T1 - 1 - H, every))
    q_pred = torch.stack([model.q(obs[:, t], act[:, t + 1], z).mean(0).double() for t in starts])   # starts × e
    q_mc = torch.stack([(r_z[:, t + 1:t + 1 + H] * disc).sum(1) for t in starts])                   # starts × e
    # linear realizability of the true reward by B (with a constant), fitted on dataset states
    bd = torch.cat([b, torch.ones(len(b), 1, dtype=torch.float64)], 1)
    fit = torch.linalg.lstsq(bd, r_true[:, None]).solution
    def r2(x, y): return float(1 - ((x @ fit).squeeze(1) - y).var() / y.var()) if y.var() > 0 else float("nan")
    br = torch.cat([b_roll, torch.ones(len(b_roll), 1, dtype=torch.float64)], 1).reshape(e, T1, -1)[:, 1:].reshape(-1, bd.shape[1])
    return {"return": ro.mean, "returns": ro.returns.tolist(), "q_pred": float(q_pred.mean()), "q_mc": float(q_mc.mean()),
            "ratio": float(q_pred.mean() / q_mc.mean()), "r_z_rollout": float(r_z[:, 1:].mean()),
            "r_z_data": float((b @ w).mean()), "r2_data": r2(bd, r_true),
            "r2_rollout": r2(br, torch.as_tensor(ro.rewards, dtype=torch.float64).reshape(-1)), "horizon": H}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", default="", help="an FB run folder with checkpoints/step_*")
    ap.add_argument("--data", default="", help="the data folder it trained on (with buffer/)")
    ap.add_argument("--steps", default="", help="comma list of checkpoint steps")
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--name", default="", help="name of the outputs (default: the run folder's name)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--plot", default="", help="only redraw the figure of an earlier results/qcal_<name>.json")
    a = ap.parse_args()
    if a.plot:
        from fbpbrl.core import read_json
        name = Path(a.plot).stem.removeprefix("qcal_")
        return plot(read_json(a.plot)["result"]["rows"], repo_root() / "figures" / f"fb_q_calibration_{name}.png", name)
    if not (a.run and a.data and a.steps): ap.error("--run, --data and --steps are required (or --plot)")
    torch.set_num_threads(a.threads)
    run, data = Path(a.run), Path(a.data)
    name = a.name or run.name
    ds = Dataset.from_episodes(data / "buffer", cache_dir=data / "cache", progress=False)
    idx = np.sort(np.random.default_rng(0).choice(ds.n_transitions, min(20_000, ds.n_transitions), replace=False))
    states = np.asarray(ds.observation[ds.rows(idx)])                          # n × obs_dim, the fixed dataset states
    r_true = {}                                                                # task id → n true rewards of those states
    rows = []
    with Timer() as t_all:
        for step in [int(s) for s in a.steps.split(",")]:
            ck = run / "checkpoints" / f"step_{step:09d}"
            model = load_model(ck)
            cfg = read_state(ck, only=("config.json",)).config
            domain = cfg.domain
            t0 = time.perf_counter()
            b = model.backward(states).double()                                # n × d
            for task in TASKS[domain]:
                tid = f"{domain}_{task}"
                if tid not in r_true:
                    r_true[tid] = torch.as_tensor(np.asarray(ds.rewards_for(tid, progress=False))[idx], dtype=torch.float64)
                res = calibrate(model, ds, tid, a.episodes, eval_seed(cfg.seed, "curve"), b, r_true[tid], cfg.fb.discount,
                                cfg.eval.reward_samples)
                rows.append({"step": step, "task_id": tid, **res})
            last = rows[-len(TASKS[domain]):]
            print(f"{step:>7}  return {np.mean([r['return'] for r in last]):6.1f}  Q_pred {np.mean([r['q_pred'] for r in last]):7.1f}"
                  f"  Q_mc {np.mean([r['q_mc'] for r in last]):7.1f}  ratio {np.mean([r['q_pred'] for r in last]) / np.mean([r['q_mc'] for r in last]):5.2f}"
                  f"  R² data {np.mean([r['r2_data'] for r in last]):.3f} rollout {np.nanmean([r['r2_rollout'] for r in last]):.3f}"
                  f"  ({time.perf_counter() - t0:.0f} s)", flush=True)
    root = repo_root()
    out = write_result(root / "results" / f"qcal_{name}.json",
                       {"run": str(run), "data": str(data), "dataset_fingerprint": ds.fingerprint, "episodes": a.episodes,
                        "rows": rows}, cfg={"steps": a.steps, "episodes": a.episodes, "threads": a.threads},
                       seed=cfg.seed, wall_time=t_all.seconds)
    plot(rows, root / "figures" / f"fb_q_calibration_{name}.png", name)
    print("wrote", out)


def plot(rows, path, name):
    import matplotlib; matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    tasks = list(dict.fromkeys(r["task_id"] for r in rows))
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.4))
    for t in tasks:
        rs = [r for r in rows if r["task_id"] == t]; s = [r["step"] for r in rs]; lab = t.split("_", 1)[1]
        ax[0].plot(s, [r["return"] for r in rs], "o-", ms=3, label=lab)
        ax[1].plot(s, [r["q_pred"] for r in rs], "o-", ms=3, label=f"{lab}: Q_pred")
        ax[1].plot(s, [r["q_mc"] for r in rs], "x--", ms=4, color=ax[1].lines[-1].get_color(), label=f"{lab}: Q_mc")
        ax[2].plot(s, [r["r2_data"] for r in rs], "o-", ms=3, label=f"{lab}: data")
        ax[2].plot(s, [r["r2_rollout"] for r in rs], "x--", ms=4, color=ax[2].lines[-1].get_color(), label=f"{lab}: rollout")
    ax[0].set(xlabel="FB updates", ylabel="return (true reward)", title=f"{name}: zero-shot return")
    ax[1].set(xlabel="FB updates", ylabel="Q of r_z", title="F's value (—) and what its actor collects (--)")
    ax[2].set(xlabel="FB updates", ylabel="R² of r ≈ Bᵀw + c", title="linear realizability of the true reward")
    for a_ in ax: a_.legend(fontsize=6)
    fig.tight_layout(); path.parent.mkdir(exist_ok=True); fig.savefig(path, dpi=120); plt.close(fig)


if __name__ == "__main__":
    main()
