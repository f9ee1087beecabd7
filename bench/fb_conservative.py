"""Does a value-conservative F stop FB's collapse? FB pre-training with a CQL-style penalty on F's values.

`bench/q_calibration.py` found that the cheetah and quadruped pre-trainings fall because F comes to overvalue what its
own actor does (F(s, a, z)ᵀz over the discounted reward the actor collects goes from ≈1 to 3.5–4.3), while B keeps
improving. The standard cure in offline RL is conservatism (CQL, Kumar et al. 2020); for FB it is the
value-conservative FB of Jeen et al. ("Zero-Shot Reinforcement Learning from Low Quality Data", NeurIPS 2024), which
penalises Q(s, a, z) = F(s, a, z)ᵀz on actions away from the data. This script adds such a penalty to the FB loss,
trains on the same data, seed and schedule as a shipped run, and logs the same zero-shot curve (FB with the true
reward, 10 episodes per task every `--eval-every` updates), so the two curves compare point by point.

The penalty is the library's `fb.vc_*` option (`10_fb`, "A value-conservative F"): with `fb.vc_alpha` > 0 the F/B
loss of a pre-training update adds α·gap, gap = mean over members of E_s[logsumexp_k Q_e(s, a_k, z)] − E[Q_e(s, a, z)]
over `--uniform` uniform actions, `--policy` noisy actor actions and the dataset action, with α tuned by dual ascent
towards the target gap `--target` (τ). This script sets those fields from its flags and runs `fbpbrl.api.pretrain`,
so it is the same as

    fbpbrl pretrain --data data/cheetah_rnd_quick_s0 --out runs/exp/cheetah_vcfb_t5_s0 --steps 100000 \
        --set fb.vc_alpha=0.01 --set fb.vc_target=5 --set fb.eval_every=10000 --set threads=1

plus the curve record. The flags' defaults follow the authors' published VC-FB config where it carries over
(α₀ = 0.01, τ = 50 for their sum over the two ensemble members, here 25 per member, half the samples uniform); the
sub-batch of m = 32 states and the dual step size are choices for a 2-core CPU, stated in the result file.

(Until this revision the script swapped the agent class in-process; the library option reproduces that
implementation bit for bit: 200 cheetah updates give the same weights, Adam states, generators, log α and train.csv.
Runs it made, with the penalty's state in `vc.safetensors`, resume only with that older script.)

    python bench/fb_conservative.py --data data/cheetah_rnd_quick_s0 --out runs/exp/cheetah_vcfb_s0 --steps 100000
    python bench/q_calibration.py --run runs/exp/cheetah_vcfb_s0 --data data/cheetah_rnd_quick_s0 --steps 10000,...
    python bench/fb_conservative.py --plot results/vcfb_cheetah_vcfb_s0.json zoo/curves/curve_cheetah_quick_s0.json
    python bench/fb_conservative.py --cost walker --target 5        # the penalty's cost per update (a ratio)

It writes `results/vcfb_<run name>.json` with `fbpbrl.zoo.write_curve` (the curve record of `fbpbrl zoo`: the run's config,
its wall clock over all sittings), plus the penalty's settings and the gap, α and Q along training (`vc_train`).
Nothing is asserted: one seed, 10 episodes per point.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch

import fbpbrl.fb as fb
from fbpbrl.api import config_for, pretrain
from fbpbrl.core import read_csv, repo_root
from fbpbrl.zoo import write_curve

def vc_overrides(a) -> dict:
    "The `fb.vc_*` config fields these flags ask for."
    return {"fb.vc_alpha": a.alpha, "fb.vc_target": a.target, "fb.vc_lagrange": not a.no_lagrange, "fb.vc_alpha_lr": a.alpha_lr,
            "fb.vc_alpha_min": a.alpha_min, "fb.vc_alpha_max": a.alpha_max, "fb.vc_states": a.states,
            "fb.vc_uniform": a.uniform, "fb.vc_policy": a.policy}


def update_cost(domain: str, preset: str, threads: int, vc: dict, blocks: int = 8, per_block: int = 40) -> dict:
    "Seconds per update of plain FB and of FB with the penalty `vc` (fb.* overrides), interleaved in blocks on one fixed batch; their ratio per block."
    import statistics
    import numpy as np
    from fbpbrl.envs import action_dim, obs_dim
    torch.set_num_threads(threads)
    cfg, cfg_vc = config_for(preset, domain, 0), config_for(preset, domain, 0, vc)
    o, a, n = obs_dim(domain), action_dim(domain), cfg.fb.batch_size
    g = np.random.default_rng(0)
    batch = {"obs": g.standard_normal((n, o)).astype(np.float32), "action": g.uniform(-1, 1, (n, a)).astype(np.float32),
             "next_obs": g.standard_normal((n, o)).astype(np.float32), "discount": np.ones((n, 1), np.float32)}
    agents = [fb.FBAgent(fb.FBModel(o, a, c.fb, seed=0), c.fb, seed=0) for c in (cfg, cfg_vc)]
    for ag in agents:
        for _ in range(20): ag.update(batch)          # warm-up
    t = [[], []]
    for _ in range(blocks):
        for i, ag in enumerate(agents):
            t0 = time.perf_counter()
            for _ in range(per_block): ag.update(batch)
            t[i].append((time.perf_counter() - t0) / per_block)
    r = [c / p for p, c in zip(*t)]
    out = {"plain_ms": 1e3 * statistics.median(t[0]), "vc_ms": 1e3 * statistics.median(t[1]),
           "ratio": statistics.median(r), "ratio_min": min(r), "ratio_max": max(r)}
    print(f"{domain} {preset}, {threads} thread(s): plain {out['plain_ms']:.1f} ms, VC-FB {out['vc_ms']:.1f} ms per update, "
          f"ratio {out['ratio']:.2f} ({out['ratio_min']:.2f}–{out['ratio_max']:.2f} over {blocks} blocks)")
    return out


def plot_curves(paths: list, out: Path) -> Path:
    "FB (GT) curves of several result files (per task and their mean), and α and the gap of the VC-FB ones."
    import matplotlib; matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from fbpbrl.core import read_json
    recs = [(Path(p), read_json(p)["result"]) for p in paths]
    tasks = sorted({k for _, r in recs for k in r["eval"] if k.endswith("_return")})
    vc = [(p, r) for p, r in recs if "vc_train" in r]
    fig, axes = plt.subplots(1, len(tasks) + 1 + (1 if vc else 0), figsize=(3.2 * (len(tasks) + 2), 3), squeeze=False)
    axes = axes[0]
    for p, r in recs:
        label = r.get("name", p.stem) + (" (VC-FB)" if "penalty" in r else "")
        step = np.asarray(r["eval"]["step"]) / 1e3
        have = [t for t in tasks if t in r["eval"]]
        for ax, t in zip(axes, tasks):
            if t in r["eval"]: ax.plot(step, r["eval"][t], marker=".", label=label)
        axes[len(tasks)].plot(step, np.mean([r["eval"][t] for t in have], 0), marker=".", label=label)
    for ax, t in zip(axes, tasks + ["mean over tasks"]):
        ax.set_title(t.removesuffix("_return"), fontsize=9); ax.set_xlabel("updates (×1000)"); ax.grid(alpha=0.3)
    axes[0].set_ylabel("FB (GT) return, 10 episodes"); axes[len(tasks)].legend(fontsize=7)
    if vc:
        ax = axes[-1]
        for p, r in vc:
            tr = r["vc_train"]; step = np.asarray(tr["step"]) / 1e3
            ax.plot(step, tr["vc_gap"], label=f"gap ({r['name']})")
            ax.axhline(r["penalty"]["target"], color="grey", ls=":", lw=1)
            ax2 = ax.twinx(); ax2.plot(step, tr["vc_alpha"], color="k", lw=1, label="α"); ax2.set_yscale("log"); ax2.set_ylabel("α")
        ax.set_title("conservative gap (τ dotted) and α", fontsize=9); ax.set_xlabel("updates (×1000)"); ax.legend(fontsize=7)
    fig.tight_layout(); out.parent.mkdir(parents=True, exist_ok=True); fig.savefig(out, dpi=110); plt.close(fig)
    print(out); return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--data", help="what `fbpbrl collect` wrote, e.g. data/cheetah_rnd_quick_s0")
    p.add_argument("--out", help="run folder (resumed when it has a checkpoint)")
    p.add_argument("--steps", type=int, default=100_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--preset", default="quick")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--eval-every", type=int, default=10_000)
    p.add_argument("--ckpt-every", type=int, default=2_500)
    p.add_argument("--episodes", type=int, default=10, help="zero-shot evaluation episodes per task and point")
    p.add_argument("--states", type=int, default=32, help="m: states of the batch the penalty is computed on")
    p.add_argument("--uniform", type=int, default=4, help="uniform action samples per state")
    p.add_argument("--policy", type=int, default=3, help="noisy actor action samples per state")
    p.add_argument("--alpha", type=float, default=0.01, help="α (initial α with the dual ascent)")
    p.add_argument("--target", type=float, default=25.0, help="τ: the gap the dual ascent aims at (per ensemble member)")
    p.add_argument("--alpha-lr", type=float, default=1e-3, help="Adam step size of log α")
    p.add_argument("--alpha-min", type=float, default=1e-3, help="floor of α: without one, the early steps (gap < τ) drive α towards 0 and it takes as long to come back")
    p.add_argument("--alpha-max", type=float, default=1e3)
    p.add_argument("--no-lagrange", action="store_true", help="keep α fixed")
    p.add_argument("--plot", nargs="+", default=[], metavar="JSON",
                   help="only draw these curve files side by side (results/vcfb_*.json, zoo/curves/curve_*.json)")
    p.add_argument("--figure", default="", help="with --plot: the PNG to write (default figures/fb_vcfb_<first name>.png)")
    p.add_argument("--cost", default="", metavar="DOMAIN", help="only time plain FB against this agent per update at the preset's sizes (interleaved)")
    a = p.parse_args()
    vc = vc_overrides(a)
    if a.cost: return update_cost(a.cost, a.preset, a.threads, vc)
    if a.plot:
        out = Path(a.figure) if a.figure else repo_root() / "figures" / f"fb_vcfb_{Path(a.plot[0]).stem.removeprefix('vcfb_')}.png"
        return plot_curves(a.plot, out)
    if not (a.data and a.out): p.error("--data and --out are required (or --plot, or --cost)")
    out = Path(a.out)
    overrides = {"threads": a.threads, "fb.eval_every": a.eval_every, "fb.ckpt_every": a.ckpt_every, **vc}
    pretrain(a.data, out, preset=a.preset, steps=a.steps, seed=a.seed, overrides=overrides, resume=True,
             eval_episodes=a.episodes, progress=True)
    tr = read_csv(out / "train.csv")                                              # {column: array}
    rec = write_curve(out, repo_root() / "results" / f"vcfb_{out.name}.json", data=a.data, eval_episodes=a.episodes,
                      penalty={k.removeprefix("fb.vc_"): v for k, v in vc.items()} | {"k": a.uniform + a.policy + 1},
                      vc_train={k: tr[k].tolist() for k in ("step", "vc_gap", "vc_alpha", "q")})
    ev = rec["eval"]
    tasks = [k for k in ev if k.endswith("_return")]
    for i, step in enumerate(ev["step"]): print(f"step {int(step):>7}: FB (GT) mean {sum(ev[k][i] for k in tasks) / len(tasks):.1f}")


if __name__ == "__main__":
    main()
