"""Does the walker collection depend on the CPU? The fingerprint of a short RND collection under each numerical
setting, and under the same setting with the libraries' runtime CPU dispatch capped (as an older CPU would run them),
one subprocess per setting (the variables must be set before torch, MKL and numpy load).

The walker collector is driven by networks (RND), and its rollouts amplify the last bit of any float difference, so
the collection repeats bit for bit on one kind of CPU but not necessarily across kinds. Each library picks its code
path at run time from the CPU: torch's ATen kernels (AVX2 / AVX-512), MKL's GEMM, oneDNN, numpy's SIMD loops and
glibc's libm (FMA variants). `fbpbrl.collect.PORTABLE_NUMERICS` pins all of them to paths every x86-64 CPU runs
alike. If that holds, capping the dispatch further leaves the fingerprint unchanged, while the native setting moves:

    python bench/collect_numerics.py --transitions 5000
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

from fbpbrl.collect import PORTABLE_NUMERICS

OLDER_CPU = {"MKL_ENABLE_INSTRUCTIONS": "SSE4_2",                    # MKL as on a CPU without AVX
             "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-SSE4_1,-SSE4_2",   # libm at plain SSE2
             "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"}      # numpy at its baseline
WITHOUT_LIBM = {k: v for k, v in PORTABLE_NUMERICS.items() if k != "GLIBC_TUNABLES"}
SETTINGS = {"native": {},
            "native, MKL capped at SSE4.2": {"MKL_ENABLE_INSTRUCTIONS": "SSE4_2"},
            "ATEN_CPU_CAPABILITY=default": {"ATEN_CPU_CAPABILITY": "default"},
            "MKL_CBWR=COMPATIBLE": {"MKL_CBWR": "COMPATIBLE"},
            "portable, libm as is": WITHOUT_LIBM,
            "portable, libm as is, without FMA": {**WITHOUT_LIBM, "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"},
            "portable": dict(PORTABLE_NUMERICS),
            "portable, MKL capped at SSE4.2": {**PORTABLE_NUMERICS, "MKL_ENABLE_INSTRUCTIONS": "SSE4_2"},
            "portable, all capped (older CPU)": {**PORTABLE_NUMERICS, **OLDER_CPU}}

ONE = """
import sys, tempfile, torch
from pathlib import Path
from fbpbrl.config import get_config
from fbpbrl.collect import collect
from fbpbrl.data import Dataset
torch.set_num_threads(1)
cfg = get_config("quick", "walker", 0)
d = Path(tempfile.mkdtemp())
collect("walker", "rnd", int(sys.argv[1]), d, cfg.data, seed=0, progress=False, numerics="as_is")
ds = Dataset.from_episodes(d / "buffer", cache_dir=d / "cache", progress=False)
print(torch.backends.cpu.get_cpu_capability(), ds.fingerprint[:16])
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--transitions", type=int, default=5000, help="RND collection length (quick's warm-up is 2,000)")
    ap.add_argument("--only", nargs="*", default=None, help="run only these settings (names as printed)")
    a = ap.parse_args()
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print(f"{cpu}; walker rnd, quick, seed 0, {a.transitions:,} transitions, 1 thread")
    print(f"{'setting':34s} {'torch kernels':14s} {'fingerprint':17s} seconds")
    base = {k: v for k, v in os.environ.items() if k not in {*PORTABLE_NUMERICS, *OLDER_CPU}}
    for name, env in SETTINGS.items():
        if a.only and name not in a.only: continue
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", ONE, str(a.transitions)], env={**base, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", **env},
                             capture_output=True, text=True)
        dt = time.perf_counter() - t0
        res = out.stdout.strip().splitlines()[-1].split() if out.returncode == 0 else ["failed:", out.stderr[-300:]]
        print(f"{name:34s} {res[0]:14s} {' '.join(res[1:]):17s} {dt:.1f}", flush=True)


if __name__ == "__main__":
    main()
