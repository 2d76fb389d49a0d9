# ttb — build and test entry points (see README.md, "How to run").
#
#   make book                      set up, execute every chapter, build the HTML book (_build/html)
#   make test                      set up, ruff, pytest, nbval (strict), strict book build, browser
#                                  check, fresh-venv install check
#   make chapter NB=book/01_x.py   execute one chapter into its committed notebook
#   make html                      build the HTML from the committed notebooks (no execution)
#   make lint                      ruff
#   make data                      regenerate all of book/data with provenance (slow: every run)
#
# Set-up is idempotent and cheap when already done: each step leaves a stamp file whose name
# carries a hash of its inputs (requirements.txt + pyproject.toml for the venv, package.json +
# package-lock.json for node_modules and the vendored JS), so it re-runs only when they change.

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
MAKEFLAGS += --no-print-directory

PYTHON ?= python3
VENV := .venv
BIN := $(CURDIR)/$(VENV)/bin
PY := $(BIN)/python
# Tools from the venv first (jupyter, jupytext, the kernel), and prefer the venv's kernelspecs
# over any user-level "python3" kernel that might point at another interpreter.
export PATH := $(BIN):$(PATH)
export JUPYTER_PREFER_ENV_PATH := 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1
export PIP_DISABLE_PIP_VERSION_CHECK := 1
# The full 8-car stability sweep (90-720 km/h on three meshes, ~30 s) runs with `make test`;
# `make pytest TTB_SLOW=` skips it for a quick run.
TTB_SLOW ?= 1
export TTB_SLOW

hash = $(shell cat $(1) 2>/dev/null | sha256sum | cut -c1-12)
PY_STAMP := $(VENV)/.ttb-setup-$(call hash,requirements.txt pyproject.toml)
NPM_STAMP := node_modules/.ttb-npm-$(call hash,package.json package-lock.json)
VENDOR_DIR := book/_static/vendor
VENDOR_STAMP := $(VENDOR_DIR)/.ttb-vendor-$(call hash,package-lock.json scripts/vendor_js.sh)

# Chapters: jupytext py:percent sources paired with committed, executed notebooks.
CHAPTER_PY := $(sort $(wildcard book/[0-9]*.py book/appendix*.py))
NOTEBOOKS := $(sort $(wildcard book/*.ipynb))
# Set ALLOW_NO_TESTS=1 to let an empty test suite / a book without notebooks pass (skeleton only).
ALLOW_NO_TESTS ?= 0

JB := $(BIN)/jupyter-book
SANITIZE := tests/nbval_sanitize.cfg

.PHONY: help setup venv npm vendor chromium book chapters chapter html html-strict test lint \
        pytest nbval toc-check browser-check install-check clean distclean data

help:
	@sed -n '2,10p' Makefile | sed 's/^# \{0,1\}//'

# ---------------------------------------------------------------------------------------------
# Set-up
# ---------------------------------------------------------------------------------------------
$(PY):
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)' || \
	  { echo "error: $(PYTHON) is $$($(PYTHON) --version 2>&1); ttb needs Python >= 3.11" >&2; exit 1; }
	$(PYTHON) -m venv $(VENV)

$(PY_STAMP): | $(PY)
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet -e .
	@rm -f $(VENV)/.ttb-setup-*
	@touch $@

venv: $(PY_STAMP)

$(NPM_STAMP): package.json package-lock.json
	@command -v npm >/dev/null || { echo "error: npm not found (install Node.js >= 18)" >&2; exit 1; }
	npm ci --no-audit --no-fund --loglevel=error
	@rm -f node_modules/.ttb-npm-*
	@touch $@

npm: $(NPM_STAMP)

$(VENDOR_STAMP): $(NPM_STAMP) scripts/vendor_js.sh
	bash scripts/vendor_js.sh
	@touch $@

vendor: $(VENDOR_STAMP)

setup: venv vendor

# Debian's Chromium for the rendered-page check; installed only when missing.
chromium:
	@if command -v chromium >/dev/null 2>&1; then \
	  echo "chromium: $$(chromium --version 2>/dev/null | head -1)"; \
	else \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  echo "chromium: not found, installing Debian's package"; \
	  $$SUDO apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq chromium >/dev/null; \
	  chromium --version; \
	fi

# ---------------------------------------------------------------------------------------------
# The main job: execute every chapter, then build the HTML from the fresh notebooks.
# ---------------------------------------------------------------------------------------------
book: setup
	@$(MAKE) chapters
	@$(MAKE) html
	@echo "book: open $(CURDIR)/_build/html/index.html"

chapters: setup
	@if [ -n "$(CHAPTER_PY)" ]; then $(PY) scripts/execute_chapter.py $(CHAPTER_PY); \
	 else echo "chapters: no book/NN_*.py chapters yet"; fi

# Execute one chapter (the .py or .ipynb of a pair) and rewrite its committed notebook.
# scripts/execute_chapter.py = `jupytext --to ipynb --execute` without per-cell timestamps and
# with stable cell ids, so re-executing an unchanged chapter gives a small diff.
chapter: setup
	@test -n "$(NB)" || { echo "usage: make chapter NB=book/01_wavelets.py" >&2; exit 2; }
	$(PY) scripts/execute_chapter.py "$(NB)"

# Regenerate every stored file of book/data from scratch (each generator records its provenance:
# ttb version, git commit, hash of the parameters, command). The chapters read these files.
data: venv
	$(PY) scripts/run_studies.py --fresh
	$(PY) scripts/run_sweeps.py --no-cache
	$(PY) scripts/run_scalograms.py
	$(PY) scripts/run_wdomain.py --force
	$(PY) scripts/run_randomness.py

# Build from the committed notebooks; _config.yml has execute_notebooks: "off".
html: setup
	$(JB) build . --builder html

# As in CI: every page rebuilt from scratch, warnings are errors, nitpicky references.
html-strict: setup
	rm -rf _build/html _build/.doctrees
	$(JB) build . --builder html --all -W -n --keep-going

# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------
# The install check (a fresh venv, one compile of every loop) runs on the second core while
# nbval and the book build run on the first; its log is printed when it is waited for.
test: setup chromium
	@t0=$$(date +%s); step() { local s=$$(date +%s); $(MAKE) "$$1"; \
	  echo "== $$1 done in $$(( $$(date +%s) - s )) s"; }; \
	  step lint; step pytest; step toc-check; \
	  mkdir -p _build; ic_t0=$$(date +%s); \
	  ( $(MAKE) install-check > _build/install-check.log 2>&1; \
	    echo "== install-check done in $$(( $$(date +%s) - ic_t0 )) s (alongside)" \
	      >> _build/install-check.log ) & ic=$$!; \
	  trap 'kill $$ic 2>/dev/null || true' EXIT; \
	  step nbval; step html-strict; step browser-check; \
	  rc=0; wait $$ic || rc=$$?; trap - EXIT; cat _build/install-check.log; \
	  if [ $$rc -ne 0 ]; then echo "error: install-check failed" >&2; exit $$rc; fi; \
	  echo "== make test: all steps passed in $$(( $$(date +%s) - t0 )) s"

# The notebooks' code is linted through their py:percent twins (toc-check keeps the pairs in
# sync), under the book/*.py per-file rules of pyproject.toml.
lint: venv
	$(BIN)/ruff check . --extend-exclude 'book/*.ipynb'

# pytest exit code 5 = "no tests collected": an error unless ALLOW_NO_TESTS=1.
pytest: venv
	@rc=0; $(BIN)/pytest tests ttb --doctest-modules --durations=10 || rc=$$?; \
	  if [ $$rc -eq 5 ]; then \
	    if [ "$(ALLOW_NO_TESTS)" = 1 ]; then echo "pytest: no library tests collected (ALLOW_NO_TESTS=1)"; exit 0; fi; \
	    echo "error: pytest collected no library tests in tests/ (exit 5)" >&2; exit 1; \
	  fi; exit $$rc

# Strict nbval: every cell re-executed against the current library, outputs compared with the
# committed ones after tests/nbval_sanitize.cfg (addresses, timings, progress bars, paths).
nbval: venv
	@if [ -z "$(NOTEBOOKS)" ]; then \
	  if [ "$(ALLOW_NO_TESTS)" = 1 ]; then echo "nbval: no book/*.ipynb yet (ALLOW_NO_TESTS=1)"; exit 0; fi; \
	  echo "error: no book/*.ipynb to test" >&2; exit 1; \
	fi; \
	rc=0; $(BIN)/pytest --nbval --nbval-current-env --nbval-sanitize-with $(SANITIZE) \
	  --nbval-cell-timeout=600 -p no:cacheprovider $(NOTEBOOKS) || rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "error: nbval collected no cells (exit 5)" >&2; exit 1; fi; \
	  exit $$rc

toc-check: venv
	$(PY) scripts/check_toc.py

# `pip install .` into a fresh venv (only the declared dependencies), then each method once.
install-check: venv
	$(PY) scripts/check_install.py

browser-check: chromium
	$(PY) scripts/check_rendered.py --html _build/html --require book/01_wavelets.html \
	  --screenshot _build/rendered-check.png

# ---------------------------------------------------------------------------------------------
clean:
	rm -rf _build .pytest_cache .ruff_cache

distclean: clean
	rm -rf $(VENV) node_modules $(VENDOR_DIR)
