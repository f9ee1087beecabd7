"""A short run of every stage at the paper's sizes, on a GPU: collect (RND explorer), FB pre-training, preferences,
Ours-T, FB-BT-T and Ours-FT, each timed, with the projected time of the paper's full step counts.

    python bench/gpu_stages.py --device cuda --out /tmp/stages          # a few minutes on one H100
    python bench/gpu_stages.py --device cpu --episodes 3 --fb-steps 20 --ft-steps 10   # the same path on a CPU

The step counts are tiny, so the returns mean nothing; what it checks is that each stage runs at paper sizes on the
device (widths, batches, pair counts, segment length 200) and how long a full-length stage would take there.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch

from fbpbrl.config import TASKS, eval_seed, get_config
from fbpbrl.core import seed_everything


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--device", default="cuda")
    ap.add_argument("--domain", default="walker")
    ap.add_argument("--episodes", type=int, default=5, help="episodes to collect (the RND explorer starts after 4 of warm-up)")
    ap.add_argument("--fb-steps", type=int, default=300)
    ap.add_argument("--ft-steps", type=int, default=200)
    ap.add_argument("--bt-steps", type=int, default=200)
    ap.add_argument("--eval-episodes", type=int, default=2)
    ap.add_argument("--bf16", action="store_true", help="bf16 autocast for FB (fb.bf16)")
    ap.add_argument("--out", default="gpu_stages")
    a = ap.parse_args(argv)
    out = Path(a.out); out.mkdir(parents=True, exist_ok=True)
    from fbpbrl.collect import collect
    from fbpbrl.data import Dataset
    from fbpbrl.evaluate import evaluate_fb, zero_shot_eval
    from fbpbrl.fb import load_model, pretrain
    from fbpbrl.runs import latest_checkpoint
    from fbpbrl.prefs import scripted_preferences
    from fbpbrl.ours_t import ours_t
    from fbpbrl.bt import fb_bt_t, train_bt_reward
    from fbpbrl.pgft import agent_from_pretrained, finetune

    cfg = get_config("paper", a.domain, 0, device=a.device, fb__bf16=a.bf16, eval__episodes=a.eval_episodes)
    seed_everything(0)
    task = f"{a.domain}_{TASKS[a.domain][1]}"
    times, full = {}, {}

    def timed(name, fn, steps=None, full_steps=None):
        if torch.cuda.is_available(): torch.cuda.synchronize()
        t = time.perf_counter(); r = fn()
        if torch.cuda.is_available(): torch.cuda.synchronize()
        times[name] = time.perf_counter() - t
        if steps and full_steps: full[name] = times[name] / steps * full_steps / 3600
        print(f"{name:<28} {times[name]:8.1f} s" + (f"   → {full[name]:,.1f} h for {full_steps:,} steps" if name in full else ""), flush=True)
        return r

    data = out / "data"
    timed("collect (RND, paper sizes)", lambda: collect(a.domain, "rnd", a.episodes * 1000, data, cfg.data, seed=0, progress=False),
          a.episodes * 1000, cfg.data.episodes * 1000)
    ds = Dataset.from_episodes(data / "buffer", progress=False)
    tasks = [f"{a.domain}_{t}" for t in TASKS[a.domain]]
    def eval_fn(model, step):
        return {f"{t}_return": v["mean"] for t, v in zero_shot_eval(model, ds, tasks, cfg.eval.reward_samples, a.eval_episodes, 0).items()}
    timed("FB pre-training", lambda: pretrain(ds, cfg, out / "fb", steps=a.fb_steps, progress=False), a.fb_steps, cfg.fb.steps)
    timed("zero-shot eval (4 tasks)", lambda: eval_fn(load_model(latest_checkpoint(out / "fb"), a.device), a.fb_steps))
    model = load_model(latest_checkpoint(out / "fb"), a.device)
    prefs = timed("preferences (2000 pairs)", lambda: scripted_preferences(ds, task, cfg.prefs, seed=0))
    train, held = prefs.split(cfg.prefs.heldout_frac, seed=0)
    z_t, cert = timed("Ours-T (CPTS)", lambda: ours_t(model, ds, train, cfg.cpts, device=a.device))
    bt_cfg = get_config("paper", a.domain, 0, bt__steps=a.bt_steps).bt
    rm, _ = timed("BT reward ensemble", lambda: train_bt_reward(ds, train, bt_cfg, seed=0, progress=False), a.bt_steps, cfg.bt.steps)
    timed("FB-BT-T z", lambda: fb_bt_t(model, rm, ds, cfg.eval.reward_samples, seed=0))
    agent = agent_from_pretrained(latest_checkpoint(out / "fb"), cfg, device=a.device)
    summary = timed("Ours-FT (PG-FT)", lambda: finetune(agent, ds, train, cfg, out / "pgft", z_t, heldout=held, steps=a.ft_steps, progress=False),
                    a.ft_steps, cfg.pgft.steps)
    dom, tk = task.split("_", 1)
    r = timed("evaluate Ours-FT", lambda: evaluate_fb(agent.model, torch.tensor(summary["z"]), dom, tk, a.eval_episodes, eval_seed(0, "final")))
    peak = torch.cuda.max_memory_allocated() / 2**30 if torch.cuda.is_available() else None
    rec = {"device": a.device, "gpu": torch.cuda.get_device_name() if torch.cuda.is_available() else None, "torch": torch.__version__,
           "bf16": a.bf16, "times_s": times, "projected_full_h": full, "peak_gpu_memory_gib": peak,
           "cpts_certificate_optimal": bool(getattr(cert, "globally_optimal", False)), "smoke_return": float(r.mean)}
    (out / "stages.json").write_text(json.dumps(rec, indent=1))
    print(json.dumps({k: v for k, v in rec.items() if k not in ("times_s",)}, indent=1))


if __name__ == "__main__":
    main()
