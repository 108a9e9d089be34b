# One-command set-up: `make run` and `make test` both go through `make install`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
PYTEST_ARGS ?=

.PHONY: verify-calibrations install lock run test check format clean adapter calibrations

install: $(STAMP)

# Everything installs from requirements.lock: exact versions with their hashes, nothing resolved
# anew, so a fresh clone next month installs what was tested. tools/lock.py check (stdlib only)
# first refuses a lock that no longer matches pyproject.toml. The project itself installs last,
# editable, without build isolation (its setuptools is the lock's).
# A new top-level package (e.g. scenarios/) needs a re-install: the editable finder maps packages.
$(STAMP): pyproject.toml requirements.lock Makefile $(wildcard */__init__.py)
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "HERACLEs needs Python 3.11 or newer; found " + sys.version.split()[0] + ". Set PYTHON=python3.11 (or newer) and try again.")'
	@$(PYTHON) tools/lock.py check
	@if ! ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then \
		echo "open3d needs the system library libusb-1.0; installing Debian's libusb-1.0-0 ..."; \
		if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
		($$SUDO apt-get update -qq && $$SUDO apt-get install -y -qq libusb-1.0-0) \
		|| { echo "Could not install libusb-1.0-0. Install it by hand (apt-get install libusb-1.0-0) and run make again."; exit 1; }; \
	fi
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	@touch $(STAMP)

# Makes requirements.lock anew from pyproject.toml (the newest versions its ranges allow) and
# prints what changed; make test then checks the project on them.
# It needs no passing check: it is how a disagreeing lock is mended.
lock:
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@$(BIN)/python -c 'import piptools' 2>/dev/null || $(BIN)/python -m pip install --quiet pip-tools
	$(BIN)/python tools/lock.py refresh

run: install
	$(BIN)/heracles run kitchen

check: install
	@$(BIN)/python tools/lock.py check
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/lint-imports

# One torch thread, as tests/llm/conftest.py does in-process: on a shared 2-core machine two
# OpenMP threads are several times slower, and scores recorded and re-scored in separate
# processes with two threads can differ past replay's 1e-4 tolerance (docs/planner.md).
test: check
	OMP_NUM_THREADS=1 $(BIN)/python -m pytest $(PYTEST_ARGS)

# Trains an adapter on the recipe of core/finetune (about 45 minutes on two CPU cores,
# docs/finetune.md) and ships it: the package's adapter, and the templates it was trained
# with, are replaced by the new ones; run make calibrations after it.
ADAPTER_OUT := out/adapter
adapter: install
	$(BIN)/heracles finetune --out $(ADAPTER_OUT) --walks 800 --rooms 150 --minutes 56 --threads 2
	cp $(ADAPTER_OUT)/adapter.safetensors $(ADAPTER_OUT)/adapter.json $(ADAPTER_OUT)/manifest.json core/llm/adapted/
	rm -rf core/llm/adapted/templates && cp -r $(ADAPTER_OUT)/templates core/llm/adapted/templates

# The default model's calibration draws on the shipped scenarios (M = 20, paper mix, seed 0),
# in both dtypes (--dtype auto picks either), so that make run starts without calibrating;
# run again after make adapter. DTYPES=float32 makes the float32 ones only: on a CPU without
# native bf16 (AVX2 only) bfloat16 scoring is slow, and a bf16 machine calibrates on first use.
# SHA256SUMS.txt lists their digests, made last: a run reports a listed calibration as shipped
# and refuses one that differs from its digest (core/calibration.py).
CALIBRATIONS := scenarios/calibrations
SHIPPED_SCENARIOS = $(shell $(PYTHON) -c 'import scenarios; print(*scenarios.names())')
DTYPES ?= float32 bfloat16
calibrations: install
	mkdir -p $(CALIBRATIONS)
	rm -f $(CALIBRATIONS)/*.json $(CALIBRATIONS)/SHA256SUMS.txt
	export OMP_NUM_THREADS=1; for d in $(DTYPES); do \
		if [ $$d = float32 ]; then tag=; else tag=-$$d; fi; \
		for s in $(SHIPPED_SCENARIOS); do \
			out=$(CALIBRATIONS)/$$s$$tag; \
			$(BIN)/heracles calibrate $$s --dtype $$d --out $$out-heracles.json || exit 1; \
			$(BIN)/heracles calibrate $$s --dtype $$d --pad-to-horizon --out $$out-heracles-padded.json || exit 1; \
			$(BIN)/heracles calibrate $$s --dtype $$d --planner knowno --out $$out-knowno.json || exit 1; \
		done; \
	done
	cd $(CALIBRATIONS) && sha256sum *.json > SHA256SUMS.txt

# Re-scores every shipped calibration's draw with its model and checks every stored score
# (heracles calibrate --verify); minutes per file, so a command and not a test.
verify-calibrations: install
	export OMP_NUM_THREADS=1; for f in $(wildcard $(CALIBRATIONS)/*.json); do \
		s=$$(basename $$f | cut -d- -f1); \
		case $$f in *bfloat16*) d=bfloat16;; *) d=float32;; esac; \
		$(BIN)/heracles calibrate $$s --dtype $$d --verify $$f || exit 1; \
	done

format: install
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

clean:
	rm -rf $(VENV) .mypy_cache .pytest_cache .ruff_cache
