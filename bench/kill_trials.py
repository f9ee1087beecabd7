"""Kill -9 trials: FB pre-training and PG-FT, killed at random points and resumed, must end bit for bit where an
uninterrupted run ends, with complete train.csv / eval.csv and no temporary files left.

    python bench/kill_trials.py                 # 10 kills of each, a few minutes on 2 cores
    python bench/kill_trials.py --kills 20 --what pgft

Each trial runs the loop in a child process (`--child`), sends it SIGKILL at a uniformly random time, and starts it
again with resume until it finishes. The evaluation sleeps a little so that kills land inside it too (the case that
used to lose eval.csv rows). The report counts where the kills landed: before the first checkpoint, between
checkpoints, or during an evaluation.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

TIMING = ("wall_s", "updates_per_s")          # columns that measure time, not state: not compared
STEPS, CKPT, EVAL = 240, 20, 30               # eval not aligned with checkpoints: rows between them too


def make_data(work: Path):
    "A deterministic walker-shaped dataset (30 episodes of 50 steps) and its cache."
    from fbpbrl.data import Dataset, write_episode
    from fbpbrl.envs import action_dim, obs_dim, physics_dim
    g = np.random.default_rng(0)
    for i in range(30):
        T = 50
        write_episode(work / "data" / "buffer" / f"episode_{i:06d}_{T}.npz",
                      observation=g.normal(size=(T + 1, obs_dim("walker"))).astype(np.float32),
                      action=g.uniform(-1, 1, (T + 1, action_dim("walker"))).astype(np.float32),
                      reward=g.uniform(0, 1, (T + 1, 1)).astype(np.float32), discount=np.ones((T + 1, 1), np.float32),
                      physics=g.normal(size=(T + 1, physics_dim("walker"))))
    return Dataset.from_episodes(work / "data" / "buffer", progress=False)


def config(what: str):
    from fbpbrl.config import get_config
    return get_config("smoke", "walker", fb__steps=STEPS, fb__ckpt_every=CKPT, fb__eval_every=EVAL,
                      pgft__steps=STEPS, pgft__ckpt_every=CKPT, pgft__eval_every=EVAL, pgft__selection="heldout")


def child(what: str, work: Path, out: Path):
    "One (possibly killed) attempt: resume the run in `out` if it has a checkpoint, else start it."
    import torch
    from fbpbrl.data import Dataset
    from fbpbrl.fb import pretrain
    from fbpbrl.pgft import agent_from_pretrained, finetune
    from fbpbrl.prefs import PreferenceSet
    from fbpbrl.runs import latest_checkpoint
    ds, cfg = Dataset.open(work / "data" / "cache"), config(what)
    probe = torch.as_tensor(np.asarray(ds.observation[:64]))
    resume = latest_checkpoint(out) is not None
    if what == "pretrain":
        def eval_fn(model, step):                    # deterministic in the weights; slow enough to be killed inside
            time.sleep(0.3)
            with torch.no_grad(): return {"b_mean": float(model.backward(probe).mean()), "b_std": float(model.backward(probe).std())}
        pretrain(ds, cfg, out, resume=resume, eval_fn=eval_fn, progress=False)
    else:
        prefs = PreferenceSet.load(work / "prefs.npz", dataset=ds)
        train, held = prefs.split(0.25, seed=0)
        def eval_fn(model, z, step):
            time.sleep(0.3)
            with torch.no_grad(): return {"bz": float((model.backward(probe) @ z).mean())}
        agent = agent_from_pretrained(latest_checkpoint(work / "fb_base"), cfg)
        finetune(agent, ds, train, cfg, out, torch.ones(cfg.fb.z_dim), heldout=held, eval_fn=eval_fn, resume=resume, progress=False)


def spawn(what, work, out):
    return subprocess.Popen([sys.executable, __file__, "--child", what, "--work", str(work), "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env={**os.environ, "OMP_NUM_THREADS": "1"})


def run_to_end(what, work, out):
    p = spawn(what, work, out); _, err = p.communicate()
    if p.returncode: raise SystemExit(f"{what} child failed:\n{err.decode()[-3000:]}")


def rows(path: Path):
    with path.open(newline="") as f:
        return [{k: v for k, v in r.items() if k not in TIMING} for r in csv.DictReader(f)]


def final_state(out: Path) -> dict:
    "Every tensor and the manifest's metadata of the run's last step checkpoint (and its 'final'/'selected' folders)."
    from fbpbrl.runs import latest_checkpoint, read_state
    got = {}
    for ck in [latest_checkpoint(out)] + [out / "checkpoints" / n for n in ("final", "selected") if (out / "checkpoints" / n).is_dir()]:
        st = read_state(ck)
        got[ck.name] = ({f"{stem}/{k}": v for stem, ts in st.tensors.items() for k, v in ts.items()},
                        {k: v for k, v in st.meta.items()}, st.step)
    return got


def same_state(a: dict, b: dict) -> bool:
    import torch
    if a.keys() != b.keys(): return False
    for name in a:
        (ta, ma, sa), (tb, mb, sb) = a[name], b[name]
        if sa != sb or ta.keys() != tb.keys() or json.dumps(ma, sort_keys=True) != json.dumps(mb, sort_keys=True): return False
        if not all(torch.equal(ta[k], tb[k]) for k in ta): return False
    return True


def leftovers(out: Path) -> list:
    return [str(p.relative_to(out)) for p in out.rglob(".*") if p.name != ".lock"]


def trial(what: str, work: Path, kills: int, rng: random.Random, window: float) -> dict:
    out = work / f"{what}_killed"
    shutil.rmtree(out, ignore_errors=True)
    landed, attempts = [], 0
    while len(landed) < kills:
        attempts += 1
        p = spawn(what, work, out)
        time.sleep(rng.uniform(0.5, window))
        if p.poll() is not None:                          # finished before the kill: start the run over
            if p.returncode: raise SystemExit(f"{what} child failed:\n{p.stderr.read().decode()[-3000:]}")
            shutil.rmtree(out); continue
        evals = len(rows(out / "eval.csv")) if (out / "eval.csv").is_file() else 0
        p.send_signal(signal.SIGKILL); p.wait()
        from fbpbrl.runs import latest_checkpoint
        ck = latest_checkpoint(out)
        landed.append({"checkpoint": ck.name if ck else None, "eval_rows_at_kill": evals})
    run_to_end(what, work, out)
    return {"out": out, "kills": landed, "attempts": attempts}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kills", type=int, default=10, help="kills per loop (default 10)")
    ap.add_argument("--what", choices=["pretrain", "pgft", "both"], default="both")
    ap.add_argument("--seed", type=int, default=0, help="seeds the kill times")
    ap.add_argument("--work", default=None, help="scratch folder (default: a new temp folder, removed at the end)")
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child: return child(a.child, Path(a.work), Path(a.out))
    import tempfile
    work = Path(a.work) if a.work else Path(tempfile.mkdtemp(prefix="fbpbrl-kill-"))
    ds = make_data(work)
    from fbpbrl.prefs import scripted_preferences
    from fbpbrl.config import get_config
    scripted_preferences(ds, "walker_walk", get_config("smoke").prefs, k=10, n_pairs=80, seed=0).save(work / "prefs.npz")
    from fbpbrl.fb import pretrain
    pretrain(ds, get_config("smoke", "walker"), work / "fb_base", progress=False)   # the pre-trained FB PG-FT starts from
    rng, report, ok = random.Random(a.seed), {}, True
    for what in (["pretrain", "pgft"] if a.what == "both" else [a.what]):
        ref = work / f"{what}_reference"; shutil.rmtree(ref, ignore_errors=True)
        t0 = time.perf_counter(); run_to_end(what, work, ref); window = time.perf_counter() - t0
        res = trial(what, work, a.kills, rng, window)
        out = res["out"]
        checks = {"final state bit-identical": same_state(final_state(out), final_state(ref)),
                  "train.csv identical (timing columns aside)": rows(out / "train.csv") == rows(ref / "train.csv"),
                  "eval.csv identical and complete": rows(out / "eval.csv") == rows(ref / "eval.csv")
                                                     and [int(r["step"]) for r in rows(ref / "eval.csv")] == list(range(0, STEPS, EVAL)) + [STEPS],
                  "no temp files left": not leftovers(out)}
        if what == "pgft": checks["summary.json identical"] = (
            {k: v for k, v in json.loads((out / "summary.json").read_text()).items() if k != "wall_s"}
            == {k: v for k, v in json.loads((ref / "summary.json").read_text()).items() if k != "wall_s"})
        ok &= all(checks.values())
        before_first = sum(k["checkpoint"] is None for k in res["kills"])
        print(f"\n{what}: {len(res['kills'])} kills in {res['attempts']} attempts (uninterrupted run {window:.1f} s; "
              f"{before_first} before the first checkpoint, checkpoints at kill: "
              f"{sorted({k['checkpoint'] for k in res['kills'] if k['checkpoint']})})")
        for name, v in checks.items(): print(f"  {'PASS' if v else 'FAIL'}  {name}")
        if leftovers(out): print("  left:", leftovers(out))
        report[what] = {"kills": res["kills"], "attempts": res["attempts"], "checks": checks, "reference_s": window}
    if not a.work: shutil.rmtree(work)
    print("\nall checks passed" if ok else "\nSOME CHECKS FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
