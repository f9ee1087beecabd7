# The reproduction DAG of fbpbrl: every stage executes one experiment notebook with papermill.
#
#   snakemake --cores 2                                     # the main job, quick preset, seed 0 (what `make reproduce` runs)
#   snakemake --cores 2 --config preset=smoke seeds=0,1 variants=true
#   snakemake --cores 2 --dry-run                           # what is stale, and why (--summary: per output file)
#   snakemake --profile profiles/slurm --config preset=paper    # on a SLURM cluster
#
# Targets: all (default, the main job); curves (FB learning curves, 24_fb_curves: hours on a CPU, see below);
#          baselines (every baseline of BASELINES on the suite's tasks and seeds, 25_baselines, and Table 1 with them)
#          zeroshot (22_task under the zero-shot protocol, Table 2); sweeps (22_task along the axes of SWEEPS: the ablations)
# Config values (--config key=value):
#   preset    smoke | quick | paper (default quick)
#   seeds     seeds of the per-seed stages: 0, "0,1,2" or "0 1 2" (default 0)
#   variants  true: also the PG-FT variants of 23_variants (dot form, margin, FB-BT-FT) on the suite's variant domains
#             (default: the suite's `variants`: false for main, true for full)
#   suite     which tasks: "main" (default; point-mass maze and walker, 8 of the paper's 16 tasks). A "full" suite
#             (all four domains) goes into SUITES below.
#   domains   a subset of the suite's domains, e.g. domains=pointmass (default: all of them)
#   threads   torch threads per stage (default: 1 on the CPU presets, so `--cores 2` runs two stages at once; 8 on paper)
#   from_scratch  true: pre-train FB even where zoo/ holds a model trained on the same data with the same FB config
#                 (and train the baselines even where zoo/results/ holds their result from the same code, data and settings)
#   baselines true: the baselines join the main job (default: the suite's `baselines`, false for main; asking for
#             the `baselines` target turns it on too)
#
# Staleness: Snakemake reruns a stage when its notebook, its papermill parameters, its shell command, or an fbpbrl
# module the notebook imports (directly or through other fbpbrl modules, found with `ast` below) changed, and then
# everything downstream of it. Inputs under 1 MB are compared by checksum, so a bare `touch` or an `nbdev_export`
# that rewrites a module unchanged reruns nothing (add `--max-checksum-file-size 0` to go by modification times only).
#
# The checkpoint folders data/ and runs/ are deliberately NOT outputs: Snakemake deletes the declared outputs of a
# job before rerunning it, and a stage that was killed must resume from its checkpoints inside the notebook.
# A failed stage leaves no outputs (Snakemake removes them); its executed notebook is kept in results/failed/ and its
# log in results/logs/.
import ast
import json
import os
import re
import shlex
import sys
from pathlib import Path

ROOT = Path(workflow.basedir)
workdir: str(ROOT)
# Stages import this checkout's package (the one whose modules the DAG tracks), also from a scratch clone.
sys.path.insert(0, str(ROOT))
os.environ["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])
os.environ.setdefault("GOMP_SPINCOUNT", "10000")   # torch's OpenMP threads must not spin-wait when two stages share the cores

try: from fbpbrl.config import PRESETS, DOMAINS, TASKS, Layout
except ImportError:           # before the split of fbpbrl.config out of core/envs
    from fbpbrl.core import PRESETS, DOMAINS
    from fbpbrl.envs import TASKS

# ---------------------------------------------------------------- suites
# domains: whose tasks run; algo: the reward-free collector per domain on the CPU presets (the paper preset uses
# RND everywhere); variant_domains: where `variants=true` adds the 23_variants stages.
SUITES = {
    # A quick-size RND run on the maze (100 episodes) never reaches the right-hand rooms (29% of cells, zero reward
    # for three of its four tasks), so the maze uses the cheap 'sticky' random explorer. The maze's unrewarded rooms
    # carry no signal for the variant comparison, so variants run on walker only.
    "main": dict(domains=("pointmass", "walker"), algo={"pointmass": "sticky", "walker": "rnd"}, variant_domains=("walker",)),
    # every table and figure of the paper at the preset's scale: all 16 tasks, the PG-FT variants where the paper has
    # them, the baselines, the zero-shot protocol (Table 2) and the ablation sweeps (SWEEPS below). Hours on 2 cores;
    # it resumes, and runs in pieces with `domains=` (e.g. `make reproduce SUITE=full DOMAINS=walker`).
    "full": dict(domains=DOMAINS, algo={"pointmass": "sticky", "walker": "rnd", "cheetah": "rnd", "quadruped": "rnd"},
                 variant_domains=("walker", "cheetah", "quadruped"), variants=True, baselines=True, zeroshot=True, sweeps=True),
}

def _seeds(v):
    "0 | '0,1,2' | '0 1 2' | [0, 1] -> (0, 1, 2); non-negative and unique."
    items = v if isinstance(v, (list, tuple)) else re.split(r"[,\s]+", str(v).strip())
    try: seeds = tuple(int(s) for s in items if str(s) != "")
    except ValueError: raise ValueError(f"config seeds={v!r}: expected integers such as 0 or '0,1,2'") from None
    if not seeds or min(seeds) < 0: raise ValueError(f"config seeds={v!r}: expected one or more non-negative integers")
    if len(set(seeds)) != len(seeds): raise ValueError(f"config seeds={v!r}: duplicate seed")
    return seeds

def _bool(v, name="variants"):
    if isinstance(v, bool): return v
    if str(v).lower() in ("1", "true", "yes", "on"): return True
    if str(v).lower() in ("0", "false", "no", "off", ""): return False
    raise ValueError(f"config {name}={v!r}: expected true or false")

PRESET = str(config.get("preset", "quick"))
if PRESET not in PRESETS: raise ValueError(f"config preset={PRESET!r}: expected one of {sorted(PRESETS)}")
SUITE = str(config.get("suite", "main"))
if SUITE not in SUITES: raise ValueError(f"config suite={SUITE!r}: expected one of {sorted(SUITES)}")
SEEDS = _seeds(config.get("seeds", 0))
FROM_SCRATCH = _bool(config.get("from_scratch", False), "from_scratch")   # pre-train even where zoo/ has a model for the data
PAPER = PRESET == "paper"
THREADS = int(config.get("threads", 8 if PAPER else 1))
if THREADS < 1: raise ValueError(f"config threads={THREADS}: expected a positive integer")
GPU = 1 if PAPER else 0          # pre-training and the per-task stages use the GPU on the paper preset
S = SUITES[SUITE]
VARIANTS = _bool(config.get("variants", S.get("variants", False)))   # the suite's default: full runs them
DOMS = tuple(S["domains"])
if config.get("domains"):     # a subset of the suite's domains, e.g. domains=pointmass (the notebook's end-to-end test)
    DOMS = tuple(d for d in re.split(r"[,\s]+", str(config["domains"]).strip()) if d)
    if not set(DOMS) <= set(S["domains"]): raise ValueError(f"config domains={config['domains']!r}: the {SUITE} suite has {S['domains']}")

def algo(domain): return "rnd" if PAPER else S["algo"][domain]

# ---------------------------------------------------------------- code dependencies
PKG = ROOT / "fbpbrl"

def _imports(tree, here_pkg: bool):
    "fbpbrl module names that an AST imports (`here_pkg`: relative imports are fbpbrl's own)."
    mods = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name == "fbpbrl" or a.name.startswith("fbpbrl."): mods.add(a.name.split(".")[1] if "." in a.name else "__init__")
        elif isinstance(node, ast.ImportFrom):
            if node.level and here_pkg: base = node.module.split(".")[0] if node.module else None
            elif node.module == "fbpbrl": base = None
            elif node.module and node.module.startswith("fbpbrl."): base = node.module.split(".")[1]
            else: continue
            if base is None: mods.update(a.name for a in node.names)   # from fbpbrl import core / from . import core
            else: mods.add(base)
    return {m for m in mods if (PKG / f"{m}.py").exists()} | ({"__init__"} if mods else set())

def _module_imports(name):
    try: return _imports(ast.parse((PKG / f"{name}.py").read_text()), here_pkg=True)
    except (OSError, SyntaxError, ValueError): return set()   # half-edited: the module itself is still an input

def _notebook_imports(nb):
    "fbpbrl modules imported by a notebook's code cells (IPython magics and shell lines dropped)."
    mods = set()
    try: cells = json.loads(Path(nb).read_text())["cells"]
    except (OSError, ValueError, KeyError, TypeError): return mods   # not a notebook: the stage fails in papermill, with its log
    for cell in cells:
        if cell["cell_type"] != "code": continue
        src = "".join(cell["source"])
        src = "\n".join("" if l.lstrip().startswith(("%", "!")) else l for l in src.splitlines())
        try: mods |= _imports(ast.parse(src), here_pkg=False)
        except SyntaxError:       # a cell that is not plain Python: fall back to its import lines
            for l in src.splitlines():
                try: mods |= _imports(ast.parse(l.strip()), here_pkg=False)
                except SyntaxError: pass
    return mods

def module_deps(mods):
    "fbpbrl/*.py of the modules `mods` and of everything they import, transitively (fbpbrl/_modidx.py excluded)."
    todo, seen = list(mods), set()
    while todo:
        m = todo.pop()
        if m in seen or m == "_modidx": continue
        seen.add(m); todo += _module_imports(m)
    return [f"fbpbrl/{m}.py" for m in sorted(seen)]

def code_deps(notebook, leave_out=()):
    "Every fbpbrl/*.py the notebook imports, transitively, less the modules `leave_out`; the rules add the notebook itself."
    return module_deps(_notebook_imports(ROOT / "nbs" / notebook) - set(leave_out))

# ---------------------------------------------------------------- the stage command
# `papermill -p` types its values (ints, floats, True/False); `-r` keeps strings strings. Parameter names and values
# are those of the notebooks' `parameters` cells; the injected cell is what makes results reproducible.
def papermill_args(params):
    return " ".join(f"{'-r' if isinstance(v, str) else '-p'} {k} {shlex.quote(str(v))}" for k, v in params.items())

PY = sys.executable
# {params.pm}: the papermill parameters, which are also what Snakemake's params trigger compares (so they must not
# depend on threads: a params function that asks for threads counts as "derived" and is not compared). {threads}
# travels as OMP_NUM_THREADS and, in the notebooks that have a `threads` parameter (RUN_T), as `-p threads`; like
# before, the thread count is not part of a stage's identity.
def _run(threads_param):
    return ("mkdir -p results/executed results/logs results/failed && "
            "FBPBRL_STAGE=1 OMP_NUM_THREADS={threads} TQDM_MININTERVAL=10 " + PY + " -m papermill {input.nb} {output.nb} --cwd nbs -k python3 "
            "--language python --no-progress-bar --log-output {params.pm}" + (" -p threads {threads}" if threads_param else "")
            + " > {log} 2>&1 || {{ s=$?; cp -f {output.nb} results/failed/ 2>/dev/null; "   # {{ }}: a literal { } in the shell
            "echo \"stage failed (exit $s): log {log}, notebook results/failed/\"; exit $s; }}")
RUN, RUN_T = _run(False), _run(True)

def pm(p): return lambda wildcards: papermill_args(p(wildcards))

WC = dict(domain="|".join(DOMAINS), task="[a-z][a-z_]*[a-z]", seed=r"\d+")
wildcard_constraints: **WC

TASK_IDS = [(d, t) for d in DOMS for t in TASKS[d]]
def task_jsons(): return [f"results/task_{d}_{t}_s{s}.json" for s in SEEDS for d, t in TASK_IDS]
def variant_jsons():
    return [f"results/variants_{d}_{t}_s{s}.json" for s in SEEDS for d, t in TASK_IDS if d in S["variant_domains"]] if VARIANTS else []

# the baselines (their rules are below): which methods, and which of their results the main table waits for
BASELINES = ["mr", "oprl", "lire", "dppo", "clarify", "oppo"]   # a method joins once its chapter's tests pass
def _baseline_modules():
    "fbpbrl.zoo.BASELINE_MODULES (a baseline → the module its stage runs), read from zoo.py's source: the DAG imports no torch."
    for node in ast.parse((PKG / "zoo.py").read_text()).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "BASELINE_MODULES" for t in node.targets):
            return {m: mod.removeprefix("fbpbrl.") for m, mod in ast.literal_eval(node.value).items()}
    raise ValueError(f"{PKG / 'zoo.py'}: no BASELINE_MODULES assignment (the baselines' modules)")
BASELINE_MODULES = _baseline_modules()
def _targets():
    "The targets named on the command line: Snakemake parses the Snakefile in its own process, before its DAG settings exist."
    try: return set(workflow.dag_settings.targets)
    except AttributeError: return {a for a in sys.argv[1:] if not a.startswith("-") and "=" not in a}
BASELINES_ON = _bool(config.get("baselines", S.get("baselines", False)), "baselines") or "baselines" in _targets()
def baseline_jsons(): return [f"results/baseline_{m}_{d}_{t}_s{s}.json" for s in SEEDS for d, t in TASK_IDS for m in BASELINES]
SMOKE_BASELINES = [f"results/baseline_mr_{TASK_IDS[0][0]}_{TASK_IDS[0][1]}_s{SEEDS[0]}.json"] if PRESET == "smoke" else []
def table_baselines(): return baseline_jsons() if BASELINES_ON else SMOKE_BASELINES   # the ones Table 1 waits for

# ---------------------------------------------------------------- rules
rule all:
    input:
        "results/cpts_benchmark.json",
        "results/executed/derivation.ipynb",
        [f"results/data_{d}_s{s}.json" for s in SEEDS for d in DOMS],
        [f"results/fb_{d}_s{s}.json" for s in SEEDS for d in DOMS],
        task_jsons(), variant_jsons(), table_baselines(),
        "results/table_main.md", "results/table_main.csv",
        lambda w: suite_extras(),  # the zero-shot protocol, the sweeps, the query study and Table 3, on suites that have them (below)
        "results/executed/ablations.ipynb", "results/executed/diagnostics.ipynb", "results/executed/claims.ipynb",
        "results/executed/index.ipynb"

def _all_cores():
    "--cores (the whole machine for a timing benchmark); THREADS where no --cores is given (--dag, cluster executors)."
    try: return int(workflow.cores) if workflow.cores else THREADS
    except Exception: return THREADS

SMALL = PRESET == "smoke"
CPTS_PARAMS = {"bench_pairs": 200 if SMALL else 2000, "bench_dim": 10 if SMALL else 100,
               "adam_max_steps": 200 if SMALL else 5000, "results_file": "../results/cpts_benchmark.json"}

# the solver timing benchmark: all cores, alone (threads = --cores)
rule cpts_solver:
    input: code_deps("04_cpts.ipynb"), nb="nbs/04_cpts.ipynb"
    output: json="results/cpts_benchmark.json", nb="results/executed/cpts_solver.ipynb"
    log: "results/logs/cpts_solver.log"
    threads: _all_cores()
    params: pm=papermill_args(CPTS_PARAMS)
    shell: RUN

# the loss derivation's checks (no parameters, no result file)
rule derivation:
    input: code_deps("03_losses.ipynb"), nb="nbs/03_losses.ipynb"
    output: nb="results/executed/derivation.ipynb"
    log: "results/logs/derivation.log"
    threads: THREADS
    params: pm=""
    shell: RUN

def base(w): return {"domain": w.domain, "algo": algo(w.domain), "preset": PRESET, "seed": int(w.seed)}

rule collect:
    input: code_deps("20_collect.ipynb"), nb="nbs/20_collect.ipynb"
    output: json="results/data_{domain}_s{seed}.json", nb="results/executed/collect_{domain}_s{seed}.ipynb"
    log: "results/logs/collect_{domain}_s{seed}.log"
    threads: THREADS
    params: pm=pm(base)
    shell: RUN_T

def zoo_files(w):
    "The files of zoo/<domain>_*/ entries trained with this seed: a new or changed one reruns this seed's pre-training stage."
    out = []
    for entry in sorted((ROOT / "zoo").glob(f"{w.domain}_*")):
        try: seed = json.loads((entry / "config.json").read_text()).get("seed")
        except (OSError, ValueError): seed = None      # unreadable: an input of every seed, whose stage then names the problem
        if seed is None or str(seed) == str(w.seed): out += [str(p.relative_to(ROOT)) for p in sorted(entry.iterdir()) if p.is_file()]
    return out

rule pretrain:
    input: code_deps("21_pretrain.ipynb"), "results/data_{domain}_s{seed}.json", zoo_files, nb="nbs/21_pretrain.ipynb"
    output: json="results/fb_{domain}_s{seed}.json", nb="results/executed/pretrain_{domain}_s{seed}.ipynb"
    log: "results/logs/pretrain_{domain}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(lambda w: {**base(w), "from_scratch": FROM_SCRATCH})
    shell: RUN_T

def task_params(w):
    tid = f"{w.domain}_{w.task}"
    return {"task_id": tid, "algo": algo(w.domain), "preset": PRESET, "seed": int(w.seed), "tsne": tid == "walker_walk"}

rule task:
    input: code_deps("22_task.ipynb"), "results/fb_{domain}_s{seed}.json", nb="nbs/22_task.ipynb"
    output: json="results/task_{domain}_{task}_s{seed}.json", nb="results/executed/task_{domain}_{task}_s{seed}.ipynb"
    log: "results/logs/task_{domain}_{task}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(task_params)
    shell: RUN_T

def variant_params(w): return {"task_id": f"{w.domain}_{w.task}", "algo": algo(w.domain), "preset": PRESET, "seed": int(w.seed)}

# Ours-FT in the dot form, with the margin loss, and FB-BT-FT (23_variants' `variants` default)
rule variants:
    input: code_deps("23_variants.ipynb"), "results/task_{domain}_{task}_s{seed}.json", nb="nbs/23_variants.ipynb"
    output: json="results/variants_{domain}_{task}_s{seed}.json", nb="results/executed/variants_{domain}_{task}_s{seed}.ipynb"
    log: "results/logs/variants_{domain}_{task}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(variant_params)
    shell: RUN_T

# ---------------------------------------------------------------- the zero-shot protocol and the ablation sweeps
# Both run 22_task under another setting and a tag: their preferences and PG-FT runs go to
# runs/tasks/<task>_<preset>_s<seed>/<tag>/, their results to results/<tag>_<task>_s<seed>.json, on the main job's
# data and pre-trained FB. They join `all` where the suite has zeroshot=True / sweeps=True (SUITES["full"]); the
# targets `zeroshot` and `sweeps` ask for them on any suite (rules zeroshot_task and sweep make them). Table 1 (rule
# results) does not wait for them. On the smoke preset: the first task of each domain, the first value of each axis.
#   zeroshot: the zero-shot protocol (Table 2): pairs from a pool of prefs.pool_segments segments of 25 steps
#   sweeps:   one axis at a time away from the main setting (whose value is given in the comments)
SWEEPS = {   # axis: the protocol, 22_task's parameter, the values (as they appear in file names), and where (domains or tasks)
    "pairs":   dict(protocol="zeroshot", param="n_pairs", values=("200", "500", "1000"),      # Fig. 5a, walker robustness (2000: rule zeroshot)
                    where=("quadruped", "walker")),
    "noise":   dict(protocol="pbrl", param="noise", values=("0.05", "0.1", "0.2"),            # Fig. 5b, walker robustness, quadruped noise (0: main)
                    where=("quadruped", "walker")),
    "alpha":   dict(protocol="pbrl", param="alpha", values=("10", "1000"),                    # Fig. 5c, Table alpha (100: main)
                    where=("walker", "quadruped_walk")),
    "lambda":  dict(protocol="pbrl", param="ortho", values=("0.3", "3"),                      # Table lambda (1: main)
                    where=("walker_walk", "quadruped_walk")),
    "segment": dict(protocol="pbrl", param="segment_len", values=("25", "50", "100"),         # Table segment size (200: main)
                    where=("walker",)),
}
SWEEP_INT = {"n_pairs", "segment_len"}       # the parameters that are counts (the others are floats)
SWEEP_METHODS, ZEROSHOT_METHODS = "ours_t,ours_ft", "fb_gt,ours_t,ours_ft"

ALL_IDS = {f"{d}_{t}": (d, t) for d in TASKS for t in TASKS[d]}

def _where(where):
    "(domain, task) of the entries of `where` (a domain: all its tasks; 'domain_task': that task) on the suite's DOMS."
    out = []
    for w in where:
        if w in TASKS: ids = [(w, t) for t in TASKS[w]]
        elif w in ALL_IDS: ids = [ALL_IDS[w]]
        else: raise ValueError(f"Snakefile SWEEPS: {w!r} is neither a domain nor a task")
        out += [(d, t) for d, t in ids if d in DOMS]
    return out

def _first_per_domain(ids): return [(d, t) for i, (d, t) in enumerate(ids) if d not in [e[0] for e in ids[:i]]]

def zeroshot_jsons():
    ids = _first_per_domain(TASK_IDS) if SMALL else TASK_IDS        # smoke: the first task of each domain
    return [f"results/zeroshot_{d}_{t}_s{s}.json" for s in SEEDS for d, t in ids]

def sweep_jsons():
    out = []
    for axis, a in SWEEPS.items():
        values, ids = a["values"], _where(a["where"])
        if SMALL: values, ids = values[:1], _first_per_domain(ids)  # smoke: one value per axis, first task of each domain
        out += [f"results/sweep_{a['protocol']}_{axis}-{v}_{d}_{t}_s{s}.json" for s in SEEDS for v in values for d, t in ids]
    return out

def zeroshot_params(w):
    return {**task_params(w), "tsne": False, "protocol": "zeroshot", "methods": ZEROSHOT_METHODS, "tag": "zeroshot"}

def sweep_params(w):
    param = SWEEPS[w.axis]["param"]
    value = int(w.value) if param in SWEEP_INT else float(w.value)
    return {**task_params(w), "tsne": False, "protocol": w.protocol, "methods": SWEEP_METHODS,
            "tag": f"sweep_{w.protocol}_{w.axis}-{w.value}", param: value}

rule zeroshot_task:
    input: code_deps("22_task.ipynb"), "results/fb_{domain}_s{seed}.json", nb="nbs/22_task.ipynb"
    output: json="results/zeroshot_{domain}_{task}_s{seed}.json", nb="results/executed/zeroshot_{domain}_{task}_s{seed}.ipynb"
    log: "results/logs/zeroshot_{domain}_{task}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(zeroshot_params)
    shell: RUN_T

rule sweep:
    input: code_deps("22_task.ipynb"), "results/fb_{domain}_s{seed}.json", nb="nbs/22_task.ipynb"
    output: json="results/sweep_{protocol}_{axis}-{value}_{domain}_{task}_s{seed}.json",
            nb="results/executed/sweep_{protocol}_{axis}-{value}_{domain}_{task}_s{seed}.ipynb"
    wildcard_constraints: protocol="pbrl|zeroshot", axis="|".join(SWEEPS), value=r"\d+(\.\d+)?"
    log: "results/logs/sweep_{protocol}_{axis}-{value}_{domain}_{task}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(sweep_params)
    shell: RUN_T

# ---------------------------------------------------------------- label-efficient queries and human preferences
# 26_queries: Ours-T on pairs chosen at random, by OPRL's ensemble disagreement and by the FB-native log det design,
# at several label budgets, on the main job's data and FB. 27_human: Table 3 (Adroit pen, MetaWorld button press) on
# the human label files, or a "needs data" record naming the files it expects when they are absent.
QUERY_TASKS = ("walker_walk", "quadruped_walk", "pointmass_reach_top_left")
QUERY_BUDGETS = "20,50" if SMALL else "200,500,1000,2000"
HUMAN_TASKS = ("pen_human", "pen_cloned", "button_press_topdown")

def query_jsons():
    return [f"results/queries_{ALL_IDS[t][0]}_{ALL_IDS[t][1]}_s{s}.json" for s in SEEDS for t in QUERY_TASKS if ALL_IDS[t][0] in DOMS]

def human_jsons(): return [f"results/human_{t}_s{s}.json" for s in SEEDS for t in HUMAN_TASKS]

rule queries:
    input: code_deps("26_queries.ipynb"), "results/fb_{domain}_s{seed}.json", nb="nbs/26_queries.ipynb"
    output: json="results/queries_{domain}_{task}_s{seed}.json", nb="results/executed/queries_{domain}_{task}_s{seed}.ipynb"
    log: "results/logs/queries_{domain}_{task}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(lambda w: {"task_id": f"{w.domain}_{w.task}", "algo": algo(w.domain), "preset": PRESET, "seed": int(w.seed), "budgets": QUERY_BUDGETS})
    shell: RUN_T

rule human:
    input: code_deps("27_human.ipynb"), nb="nbs/27_human.ipynb"
    output: json="results/human_{htask}_s{seed}.json", nb="results/executed/human_{htask}_s{seed}.ipynb"
    wildcard_constraints: htask="|".join(HUMAN_TASKS)
    log: "results/logs/human_{htask}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(lambda w: {"task": w.htask, "preset": PRESET, "seed": int(w.seed)})
    shell: RUN

def suite_extras():
    "What `all` adds on a suite with zeroshot / sweeps / baselines (read when the DAG is built: rule all is above)."
    return ((zeroshot_jsons() if S.get("zeroshot") else []) + (sweep_jsons() if S.get("sweeps") else [])
            + (query_jsons() + human_jsons() if S.get("sweeps") else []))

# ---------------------------------------------------------------- the other tables and figures, and their index
# 31_ablations (Table 2, the sweeps' tables and Fig. 5, margin vs SimCLR, Table 4, Table 3, the query figure) and
# 32_diagnostics (realizability, H_B, over-optimisation, point-mass diagnostics, learning curves, wall-clock, compute
# time) read whatever results/ holds and print "not yet" for the rest; 33_index lists every table and figure of the
# paper with the file that regenerates it (figures/README.md). They wait for what this suite produces.
FIG_PARAMS = papermill_args({"preset": PRESET, "seeds": ",".join(map(str, SEEDS))})
def suite_results(): return task_jsons() + variant_jsons() + table_baselines() + suite_extras()

rule ablations:
    input: code_deps("31_ablations.ipynb"), "nbs/paper_tables.csv", suite_results(), nb="nbs/31_ablations.ipynb"
    output: nb="results/executed/ablations.ipynb"
    log: "results/logs/ablations.log"
    threads: THREADS
    params: pm=FIG_PARAMS
    shell: RUN

rule diagnostics:
    input: code_deps("32_diagnostics.ipynb"), "nbs/paper_tables.csv", suite_results(),
           [f"results/fb_{d}_s{s}.json" for s in SEEDS for d in DOMS], nb="nbs/32_diagnostics.ipynb"
    output: nb="results/executed/diagnostics.ipynb"
    log: "results/logs/diagnostics.log"
    threads: THREADS
    params: pm=FIG_PARAMS
    shell: RUN

# 34_claims: each claim of the paper with the rule that checks it, the paper's own count and ours (table_claims.md)
rule claims:
    input: code_deps("34_claims.ipynb"), "nbs/paper_tables.csv", suite_results(), nb="nbs/34_claims.ipynb"
    output: nb="results/executed/claims.ipynb"
    log: "results/logs/claims.log"
    threads: THREADS
    params: pm=FIG_PARAMS
    shell: RUN

rule index:
    input: code_deps("33_index.ipynb"), "results/executed/results.ipynb", "results/executed/ablations.ipynb",
           "results/executed/diagnostics.ipynb", "results/executed/claims.ipynb", nb="nbs/33_index.ipynb"
    output: nb="results/executed/index.ipynb"
    log: "results/logs/index.log"
    threads: THREADS
    # figures_dir: results/figures/ for smoke; seeds: the seeds the figure notebooks read (the index lists only those)
    params: pm=papermill_args({"figures_dir": f"../{Layout(ROOT).figures(PRESET).relative_to(ROOT)}", "seeds": ",".join(map(str, SEEDS))})
    shell: RUN

rule zeroshot:
    input: zeroshot_jsons()

rule sweeps:
    input: sweep_jsons()

# ---------------------------------------------------------------- baselines (not part of the main job)
# `fbpbrl reproduce -- baselines`: each baseline on each task and seed of the suite (25_baselines), on the dataset
# the main job collected, with 22_task's scripted pairs (MR, DPPO, OPPO) or the same label budget and teacher (OPRL,
# LiRE, CLARIFY choose their own queries), evaluated on 22_task's episodes; then Table 1 with their columns. A method
# joins BASELINES (the target) once its chapter's module and tests are in; any method of BASELINE_MODULES can be asked
# for by file name. On the smoke preset the main job also runs one tiny baseline (MR on the first task), so the smoke
# test covers this rule.
def baseline_params(w):
    tid = f"{w.domain}_{w.task}"
    return {"method": w.method, "task_id": tid, "algo": algo(w.domain), "preset": PRESET, "seed": int(w.seed), "reuse": not FROM_SCRATCH}

def baseline_deps(w):
    """25_baselines' own imports, and the one baseline module (with what it imports) that this method runs: the same
    files as the code digest the stage records (`fbpbrl.zoo.code_digest`). `fbpbrl.zoo`, which the stage imports
    to find that digest and to adopt a shipped result, is left out with what it alone brings in (`fb`), so an FB-only edit
    re-runs no baseline stage."""
    shared = code_deps("25_baselines.ipynb", leave_out=[*BASELINE_MODULES.values(), "zoo"])
    return sorted(set(shared) | set(module_deps([BASELINE_MODULES[w.method]])))

rule baseline:
    input: baseline_deps, "results/data_{domain}_s{seed}.json", nb="nbs/25_baselines.ipynb"
    output: json="results/baseline_{method}_{domain}_{task}_s{seed}.json",
            nb="results/executed/baseline_{method}_{domain}_{task}_s{seed}.ipynb"
    wildcard_constraints: method="|".join(BASELINE_MODULES)
    log: "results/logs/baseline_{method}_{domain}_{task}_s{seed}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(baseline_params)
    shell: RUN_T

rule baselines:
    input: baseline_jsons(), "results/table_main.md", "results/table_main.csv"

# ---------------------------------------------------------------- FB learning curves (not part of the main job)
# `fbpbrl reproduce -- curves`: FB with the true reward against updates for the settings below (24_fb_curves), each
# on a prefix of one 1,000-episode collection per domain in the main job's data folder (its first 100 episodes are
# the main job's quick data). Hours per run on a CPU; every run resumes where it stopped.
CURVE_GRID = {
    "walker_e100_h256": dict(domain="walker", episodes=100),
    "walker_e300_h256": dict(domain="walker", episodes=300),
    "walker_e1000_h256": dict(domain="walker", episodes=1000),
    "walker_e1000_h512": dict(domain="walker", episodes=1000, hidden=512),
    "walker_e1000_h1024_bf16": dict(domain="walker", episodes=1000, hidden=1024, bf16=True),
    "walker_e1000_h256_b1024": dict(domain="walker", episodes=1000, batch=1024),
    "walker_e100_h256_lr1e-3": dict(domain="walker", episodes=100, lr=1e-3),
    "pointmass_e100_h256": dict(domain="pointmass", episodes=100),
    "pointmass_e1000_h256": dict(domain="pointmass", episodes=1000),
}
SMOKE = PRESET == "smoke"
CURVES = {k: dict(v, episodes=2 if SMOKE else v["episodes"]) for k, v in CURVE_GRID.items()
          if not SMOKE or k in ("walker_e100_h256", "walker_e1000_h512")}
CURVE_COLLECTED, CURVE_STEPS, CURVE_EVAL = (3, 20, 10) if SMOKE else (1000, 200_000, 10_000)

def curve_base(domain):
    return {"domain": domain, "algo": algo(domain), "preset": PRESET, "seed": 0, "collected": CURVE_COLLECTED}

def curve_data_params(w):
    sizes = sorted({c["episodes"] for c in CURVES.values() if c["domain"] == w.domain})
    return {**curve_base(w.domain), "collect_only": True, "prefixes": ",".join(map(str, sizes))}

def curve_params(w):
    c = CURVES[w.curve]
    return {**curve_base(c["domain"]), "episodes": c["episodes"], "hidden": 0 if SMOKE else c.get("hidden", 0),
            "batch": 0 if SMOKE else c.get("batch", 0), "lr": c.get("lr", 0.0), "bf16": c.get("bf16", False),
            "steps": CURVE_STEPS, "eval_every": CURVE_EVAL, "name": w.curve}

def curve_inputs(w): return [*code_deps("24_fb_curves.ipynb"), f"results/curve_data_{CURVES[w.curve]['domain']}_s0.json"]

rule curve_data:
    input: code_deps("24_fb_curves.ipynb"), nb="nbs/24_fb_curves.ipynb"
    output: json="results/curve_data_{domain}_s0.json", nb="results/executed/curve_data_{domain}.ipynb"
    log: "results/logs/curve_data_{domain}.log"
    threads: THREADS
    params: pm=pm(curve_data_params)
    shell: RUN_T

rule curve:
    input: curve_inputs, nb="nbs/24_fb_curves.ipynb"
    output: json="results/curve_{curve}.json", nb="results/executed/curve_{curve}.ipynb"
    wildcard_constraints: curve="|".join(re.escape(k) for k in CURVES)
    log: "results/logs/curve_{curve}.log"
    threads: THREADS
    resources: gpu=GPU
    params: pm=pm(curve_params)
    shell: RUN_T

rule curves:
    input: [f"results/curve_{k}.json" for k in CURVES]

# the tables (figures/ copies and the plots are written too, but are not outputs: committed files). Table 1 shows every
# baseline result in results/ for the seeds; those of `table_baselines()` are waited for.
rule results:
    input: code_deps("30_results.ipynb"), "nbs/paper_tables.csv", task_jsons(), variant_jsons(), table_baselines(), nb="nbs/30_results.ipynb"
    output: *(["results/table_variants.md"] if VARIANTS else []), md="results/table_main.md", csv="results/table_main.csv",
            nb="results/executed/results.ipynb"
    log: "results/logs/results.log"
    threads: THREADS
    params: pm=papermill_args({"preset": PRESET, "seeds": ",".join(map(str, SEEDS))})
    shell: RUN
