"""PG-FT's z* step size at a short budget: how far z* travels, and what that does to the return.

The paper's PG-FT runs 1M updates with z*'s Adam step size `pgft.lr_z` = 1e-5, so z* can travel about
1e-5 × 1M = 10 = √d per coordinate: anywhere on the √d sphere. At the quick preset's 1,000 updates the same step
size moves it by at most 0.01, so from the authors' random start Ours-FT would keep a random task vector. This script
runs PG-FT on a main job's pre-trained FB and scripted pairs under several (start, lr_z) settings and prints, for each,
the held-out preference accuracy, cos(z*, Ours-T's z), cos(z*, its start) and the return with the true reward.

    python bench/pgft_zstep.py --root . --domain walker --task stand --settings prior:1e-5 prior:1e-2 cpts:1e-5

`--root` is a checkout where the quick main job ran (its data/, runs/fb/ and runs/tasks/ folders). Nothing is
asserted: one seed and 10 evaluation episodes are indicative only.
"""
from __future__ import annotations

import argparse
import json
import time
import tempfile
from pathlib import Path

import numpy as np
import torch

from fbpbrl.config import Layout, eval_seed, get_config
from fbpbrl.data import Dataset
from fbpbrl.evaluate import evaluate_fb
from fbpbrl.fb import load_model
from fbpbrl.ours_t import ours_t
from fbpbrl.pgft import PrefBatcher, agent_from_pretrained, finetune, initial_z, load_finetuned, pref_accuracy
from fbpbrl.prefs import PreferenceSet
from fbpbrl.runs import latest_checkpoint


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=".", help="a checkout where the main job ran")
    ap.add_argument("--domain", default="walker"); ap.add_argument("--algo", default="rnd")
    ap.add_argument("--task", default="stand"); ap.add_argument("--preset", default="quick")
    ap.add_argument("--seed", type=int, default=0); ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--settings", nargs="+", default=["prior:1e-5", "prior:1e-2", "cpts:1e-5"],
                    help="start:lr_z pairs; start is 'prior' (the authors' random start) or 'cpts' (Ours-T's z)")
    ap.add_argument("--out", default="", help="write the numbers as JSON here")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    lay, tid = Layout(Path(a.root).resolve()), f"{a.domain}_{a.task}"
    base = get_config(a.preset, a.domain, a.seed); base.threads = a.threads
    ds = Dataset.open(lay.cache(a.domain, a.algo, a.preset, a.seed))
    ck = latest_checkpoint(lay.fb_run(a.domain, a.algo, a.preset, a.seed))
    work = lay.task_run(tid, a.preset, a.seed)
    if ck is None or not (work / "prefs.npz").is_file(): raise SystemExit(f"{a.root}: run the main job's {tid} stage first")
    prefs, held = PreferenceSet.load(work / "prefs.npz", dataset=ds), PreferenceSet.load(work / "heldout.npz", dataset=ds)
    model = load_model(ck)
    z_t, _ = ours_t(model, ds, prefs, base.cpts)
    hb = PrefBatcher(ds, held)

    def acc(m, z): return pref_accuracy(m.b_net, hb, z, np.arange(hb.n), "cpu", base.cpts.form, base.cpts.temperature)
    def ret(m, z): return float(evaluate_fb(m, z, a.domain, a.task, base.eval.episodes, eval_seed(a.seed, "final")).returns.mean())
    def cos(x, y): return float(torch.nn.functional.cosine_similarity(x, y, dim=0))

    out = {"task": tid, "fb_checkpoint": str(ck), "pgft_steps": base.pgft.steps, "ours_t": {"heldout_acc": acc(model, z_t), "return": ret(model, z_t)}}
    print(f"{tid}: Ours-T held-out acc {out['ours_t']['heldout_acc']:.3f}, return {out['ours_t']['return']:.1f}", flush=True)
    for s in a.settings:
        start, lr = s.split(":")
        cfg = get_config(a.preset, a.domain, a.seed, pgft__z_init=start, pgft__lr_z=float(lr)); cfg.threads = a.threads
        z0 = initial_z(cfg, z_t)
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            finetune(agent_from_pretrained(ck, cfg), ds, prefs, cfg, Path(d) / "ft", z0, heldout=held, progress=False)
            m, z, _ = load_finetuned(Path(d) / "ft", cfg=cfg)
            rec = {"heldout_acc": acc(m, z), "cos_z_ours_t": cos(z, z_t), "cos_z_start": cos(z, z0), "return": ret(m, z),
                   "seconds": time.perf_counter() - t0}
        out[s] = rec
        print(f"{tid} start={start} lr_z={lr}: held-out acc {rec['heldout_acc']:.3f}, cos(z*, Ours-T) {rec['cos_z_ours_t']:.2f}, "
              f"cos(z*, start) {rec['cos_z_start']:.2f}, return {rec['return']:.1f} ({rec['seconds']:.0f} s)", flush=True)
    if a.out: Path(a.out).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
