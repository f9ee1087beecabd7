# fbpbrl: two commands on a fresh clone.
#   make reproduce   install (if needed), then run the main job with Snakemake (quick preset, two stages at a time)
#   make test        install (if needed), then run every notebook's tests (nbdev_test)
SHELL := /bin/bash
# torch's OpenMP threads spin-wait by default, which slows 2-thread jobs 10-70x when another process shares the cores
export GOMP_SPINCOUNT ?= 10000
VENV ?= .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip
BIN := $(VENV)/bin
# torch 2.13.0 CPU build: the local wheel when present, else PyTorch's CPU index (never the multi-GB CUDA build).
TORCH_WHEEL ?= $(firstword $(wildcard /opt/wheels/torch-2.13.0+cpu-*.whl))
TORCH_SRC := $(if $(TORCH_WHEEL),$(TORCH_WHEEL),torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu)
# the main job's Snakemake config values, and extra snakemake flags in ARGS
PRESET ?= quick
SEEDS ?= 0
SUITE ?= main
DOMAINS ?=
VARIANTS ?=
FROM_SCRATCH ?=
CORES ?= 2
ARGS ?=

.PHONY: install test reproduce export clean-nbs check-sync readme bench lab docs

# two steps: what the main job needs (`make reproduce` stops here), then the development tools (nbdev, jupyterlab, ...)
install: $(VENV)/.installed
$(VENV)/.installed-run: settings.ini setup.py
	test -x $(PY) || python3 -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q $(TORCH_SRC)
	$(PIP) install -q -e .
	touch $@
$(VENV)/.installed: $(VENV)/.installed-run
	$(PIP) install -q -e ".[dev]"
	touch $@

test: install
	$(BIN)/nbdev_test --n_workers 2 --timing --do_print

# snakemake --cores $(CORES) --rerun-incomplete --config preset=$(PRESET) seeds=$(SEEDS) variants=... suite=$(SUITE) $(ARGS)
# on the Snakefile, through `fbpbrl reproduce`, which first removes the lock left by a killed run (when no other
# snakemake works here). More seeds and the PG-FT variants: make reproduce SEEDS="0 1 2" VARIANTS=1
# A dry run: make reproduce ARGS=--dry-run; everything again: make reproduce ARGS=--forceall
# Pre-train FB even where zoo/ has a model for the data (and train the baselines even where zoo/results/ has their result): make reproduce FROM_SCRATCH=1
# Every table and figure (hours; resumable, in pieces): make reproduce SUITE=full [DOMAINS=walker] [SEEDS="0 1 2"]
reproduce: $(VENV)/.installed-run
	$(BIN)/fbpbrl reproduce --preset $(PRESET) --seeds $(SEEDS) --suite $(SUITE) --cores $(CORES) $(if $(DOMAINS),--domains $(DOMAINS)) \
	  $(if $(filter 1 true yes,$(VARIANTS)),--variants) $(if $(filter 1 true yes,$(FROM_SCRATCH)),--from-scratch) -- $(ARGS)

export: install
	$(BIN)/nbdev_export

clean-nbs: install
	$(BIN)/nbdev_clean

readme: install
	$(PY) -c "from fbpbrl.core import write_readme; write_readme()"

# CI: exporting and cleaning the notebooks, and regenerating README.md, must not change the tree.
check-sync: install
	$(BIN)/nbdev_export && $(BIN)/nbdev_clean && $(MAKE) -s readme
	@git diff --exit-code --stat -- fbpbrl nbs README.md || { echo "nbdev_export/nbdev_clean/readme changed the tree: run 'make export clean-nbs readme' and commit"; exit 1; }
	@test -z "$$(git status --porcelain -- fbpbrl nbs README.md)" || { git status --porcelain -- fbpbrl nbs README.md; echo "untracked exported files"; exit 1; }

lab: install
	$(BIN)/jupyter lab nbs

# The docs site in _docs/ (not committed). With the quarto binary on PATH (quarto.org/docs/get-started; none of the
# package registries this project installs from carries it): nbdev_docs renders every notebook with Quarto, without
# running them; it also rewrites README.md from index.ipynb, so `make readme` puts back the README this project
# generates, and figures/ is copied beside the pages. Without quarto (here and in CI): tools/docs.py writes static
# pages with nbconvert (text, maths and code; index.html lists the notebooks), offline maths with Debian's libjs-mathjax.
docs: install
	@if command -v quarto >/dev/null; then $(BIN)/nbdev_docs && $(MAKE) -s readme && cp -r figures _docs/; \
	else echo "make docs: no quarto on PATH: static pages with nbconvert (tools/docs.py)"; $(PY) tools/docs.py; fi
