"""Does the walker collection depend on the CPU's float kernels? The fingerprint of a short RND collection under
torch's kernel levels and MKL's code paths, one subprocess per setting (the variables must be set before torch loads).

The walker collector is driven by networks (RND), and its rollouts amplify the last bit of any float difference, so
the collection repeats bit for bit on one kind of CPU but not across kinds. Run this on two machines and compare:
a setting whose fingerprint matches on both is one a portable collection could use.

    python bench/collect_numerics.py --transitions 5000
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys

SETTINGS = {"as is": {}, "ATEN_CPU_CAPABILITY=default": {"ATEN_CPU_CAPABILITY": "default"},
            "MKL_CBWR=COMPATIBLE": {"MKL_CBWR": "COMPATIBLE"},
            "both": {"ATEN_CPU_CAPABILITY": "default", "MKL_CBWR": "COMPATIBLE"}}

ONE = """
import sys, tempfile, torch
from pathlib import Path
from fbpbrl.config import get_config
from fbpbrl.collect import collect
from fbpbrl.data import Dataset
torch.set_num_threads(1)
cfg = get_config("quick", "walker", 0)
d = Path(tempfile.mkdtemp())
collect("walker", "rnd", int(sys.argv[1]), d, cfg.data, seed=0, progress=False)
ds = Dataset.from_episodes(d / "buffer", cache_dir=d / "cache", progress=False)
print(torch.backends.cpu.get_cpu_capability(), ds.fingerprint[:16])
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--transitions", type=int, default=5000, help="RND collection length (quick's warm-up is 2,000)")
    a = ap.parse_args()
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print(f"{cpu}; walker rnd, quick, seed 0, {a.transitions:,} transitions, 1 thread")
    for name, env in SETTINGS.items():
        out = subprocess.run([sys.executable, "-c", ONE, str(a.transitions)], env={**os.environ, "OMP_NUM_THREADS": "1", **env},
                             capture_output=True, text=True)
        print(f"{name:28s} {out.stdout.strip().splitlines()[-1] if out.returncode == 0 else 'failed: ' + out.stderr[-300:]}")


if __name__ == "__main__":
    main()
