"""Benchmark of fbpbrl.data at the paper's scale: a synthetic 5M-transition walker-shaped cache.

    .venv/bin/python bench/data_cache.py [--episodes 5000] [--batch 1024] [--relabel-episodes 10]

1. Writes 5,000 synthetic episodes (obs 24, action 6, physics 18; 1,001 rows each) straight into a cache with
   `fbpbrl.data.CacheWriter` (the same writer `build_cache` uses, without 5,000 intermediate .npz files), on /tmp.
2. In a fresh process, measures `Dataset.open` time and resident memory (VmRSS) before and after opening, and after
   drawing 100 batches with `sample_transitions` and 100 batches of segments with `segment_rows`.
3. Measures relabelling speed through `Dataset.rewards_for` on small real collections (walker, point mass).
Everything is written under a temporary folder that is deleted at the end. Numbers are printed, never asserted.
"""
import argparse, json, os, shutil, subprocess, sys, tempfile, time
from pathlib import Path

import numpy as np


def vmrss_mb() -> str:
    "VmRSS (RssAnon private + RssFile page-cache pages of the memory maps) from /proc/self/status, in MB."
    v = {l.split(":")[0]: int(l.split()[1]) / 1024 for l in open("/proc/self/status") if l.startswith(("VmRSS", "RssAnon", "RssFile"))}
    return f"{v['VmRSS']:.0f} ({v['RssAnon']:.0f} anon + {v['RssFile']:.0f} file)"


def build(cache: Path, episodes: int):
    from fbpbrl.data import FIELDS, CacheWriter
    T, widths = 1000, {"observation": 24, "action": 6, "reward": 1, "discount": 1, "physics": 18}
    g = np.random.default_rng(0)
    w = CacheWriter(cache, episodes, T + 1, widths)
    t0 = time.perf_counter()
    for e in range(episodes):
        ep = {"observation": g.standard_normal((T + 1, 24), np.float32), "action": g.uniform(-1, 1, (T + 1, 6)).astype(np.float32),
              "reward": g.random((T + 1, 1), np.float32), "discount": np.ones((T + 1, 1), np.float32),
              "physics": g.standard_normal((T + 1, 18))}
        ep["action"][0] = 0
        w.add(ep, f"synthetic episode {e}")
    w.finish(domain="walker", source={"synthetic": True})
    size = sum((cache / f"{k}.npy").stat().st_size for k in FIELDS) / 2**30
    return time.perf_counter() - t0, size


def measure(cache: Path, batch: int) -> dict:
    from fbpbrl.data import Dataset
    out = {"rss_before_open_mb": vmrss_mb()}
    t0 = time.perf_counter(); ds = Dataset.open(cache); out["open_s"] = time.perf_counter() - t0
    out["rss_after_open_mb"] = vmrss_mb(); out["n_transitions"] = ds.n_transitions
    g = np.random.default_rng(0)
    t0 = time.perf_counter()
    for _ in range(100): b = ds.sample_transitions(batch, g)
    out["sample_ms_per_batch"] = (time.perf_counter() - t0) * 10
    out["rss_after_100_batches_mb"] = vmrss_mb()
    starts = ds.valid_segment_starts(25)
    t0 = time.perf_counter()
    for _ in range(100):
        rows = ds.segment_rows(g.choice(starts, 256), 25); x = np.asarray(ds.observation[rows.reshape(-1)])
    out["segments_ms_per_batch_256x25"] = (time.perf_counter() - t0) * 10
    out["rss_after_segments_mb"] = vmrss_mb()
    out["touched_bytes_mb_upper_bound"] = 100 * batch * (2 * 24 + 6 + 1) * 4 / 2**20
    return out


def relabel_speed(root: Path, episodes: int) -> dict:
    from fbpbrl.collect import collect
    from fbpbrl.config import get_config
    from fbpbrl.data import Dataset
    res = {}
    for domain, task in (("walker", "walker_walk"), ("pointmass", "pointmass_reach_top_right")):
        col = collect(domain, "random", episodes * 1000, root / domain, get_config("quick").data, seed=0, progress=False)
        ds = Dataset.from_episodes(col, progress=False)
        t0 = time.perf_counter(); ds.rewards_for(task, progress=False); dt = time.perf_counter() - t0
        res[task] = {"states": ds.n_transitions, "states_per_s": ds.n_transitions / dt}
        t0 = time.perf_counter(); ds.rewards_for(task, progress=False); res[task]["cache_hit_s"] = time.perf_counter() - t0
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=5000)
    ap.add_argument("--batch", type=int, default=1024)
    ap.add_argument("--relabel-episodes", type=int, default=10)
    ap.add_argument("--measure", help=argparse.SUPPRESS)      # internal: run the open/sample measurement in a fresh process
    a = ap.parse_args()
    if a.measure: print(json.dumps(measure(Path(a.measure), a.batch))); return
    root = Path(tempfile.mkdtemp(prefix="fbpbrl_bench_", dir="/tmp"))
    try:
        secs, gib = build(root / "cache", a.episodes)
        print(f"synthetic cache: {a.episodes} episodes, {a.episodes * 1000:,} transitions, {gib:.2f} GiB, written in {secs:.1f} s")
        r = subprocess.run([sys.executable, __file__, "--measure", str(root / "cache"), "--batch", str(a.batch)],
                           capture_output=True, text=True, check=True)
        m = json.loads(r.stdout.strip().splitlines()[-1])
        print(f"Dataset.open: {m['open_s'] * 1e3:.1f} ms")
        print(f"VmRSS MB: before open {m['rss_before_open_mb']}; after open {m['rss_after_open_mb']}; after 100 batches "
              f"of {a.batch} {m['rss_after_100_batches_mb']}; after 100 segment batches {m['rss_after_segments_mb']}")
        print(f"  (the sampled rows themselves are ≤ {m['touched_bytes_mb_upper_bound']:.0f} MB, but each random row maps at "
              f"least one 4 KiB page: file pages are the kernel's page cache, shared and evictable)")
        print(f"sample_transitions({a.batch}): {m['sample_ms_per_batch']:.2f} ms/batch; "
              f"256 segments × 25 rows: {m['segments_ms_per_batch_256x25']:.2f} ms/batch")
        shutil.rmtree(root / "cache")
        for task, v in relabel_speed(root, a.relabel_episodes).items():
            print(f"rewards_for({task}): {v['states']:,} states at {v['states_per_s']:,.0f} states/s; cache hit {v['cache_hit_s'] * 1e3:.1f} ms")
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
