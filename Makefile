# ricon: the README's two commands, `make demo` and `make test`, plus `make bench`.
# Everything the project needs is installed here, into .venv (and .venv-bench for the peers).

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
BENCH  := .venv-bench
OUT    ?= ricon-report

DEV_DEPS   := "maturin>=1.7,<2" "numpy>=1.26" "matplotlib>=3.8" "tqdm>=4.66" "pytest>=8" "ruff>=0.6" "mypy>=1.11"
BENCH_DEPS := "maturin>=1.7,<2" "numpy>=2" "pin>=3" "roboticstoolbox-python>=1.1" "ruckig>=0.12" "matplotlib>=3.8" "tqdm>=4.66"

.PHONY: demo test bench develop rust-checks python-checks examples clean

$(BIN)/.ready: pyproject.toml Makefile
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet $(DEV_DEPS)
	touch $@

# Build the Rust extension in release mode into the virtual environment.
develop: $(BIN)/.ready
	VIRTUAL_ENV=$(abspath $(VENV)) $(BIN)/maturin develop --release --quiet

demo: develop
	$(BIN)/ricon demo --out $(OUT)

rust-checks:
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -- -D warnings
	cargo test --release

python-checks: develop
	$(BIN)/ruff check python tests examples benches
	$(BIN)/ruff format --check python tests examples benches
	$(BIN)/python -m mypy.stubtest ricon._ricon --ignore-missing-stub --allowlist tests/stubtest_allowlist.txt
	$(BIN)/python -m pytest -q

examples: develop
	@for f in examples/*.py; do echo "== $$f"; MPLBACKEND=Agg $(BIN)/python $$f || exit 1; done

test: rust-checks python-checks examples docs

$(BENCH)/.ready: Makefile
	$(PYTHON) -m venv $(BENCH)
	$(BENCH)/bin/python -m pip install --quiet --upgrade pip
	$(BENCH)/bin/python -m pip install --quiet $(BENCH_DEPS)
	touch $@

# Core timings (criterion), then ricon against Pinocchio and the Robotics Toolbox from Python.
bench: $(BENCH)/.ready
	VIRTUAL_ENV=$(abspath $(BENCH)) $(BENCH)/bin/maturin develop --release --quiet
	cargo bench -p ricon --bench kinematics --bench dynamics --bench trajectory --bench mobile --bench mobile_planning --bench mobile_control --bench learning
	$(BENCH)/bin/python benches/bench_kinematics.py
	$(BENCH)/bin/python benches/bench_urdf.py
	$(BENCH)/bin/python benches/bench_dynamics.py
	$(BENCH)/bin/python benches/bench_trajectory.py
	$(BENCH)/bin/python benches/bench_mobile.py
	$(BENCH)/bin/python benches/bench_mobile_control.py
	$(BENCH)/bin/python benches/bench_learning.py

clean:
	rm -rf $(VENV) $(BENCH) $(OUT) target

# The documentation site in docs/_build/html, warnings as errors, offline: the gallery runs
# examples/ and the tutorials' `plot` blocks run as the pages build. Tools: pyproject's docs extra.
$(BIN)/.docs-ready: $(BIN)/.ready pyproject.toml
	$(BIN)/python -c "import tomllib; print(*tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['docs'], sep='\n')" > $(VENV)/docs-requirements.txt
	$(BIN)/python -m pip install --quiet -r $(VENV)/docs-requirements.txt
	touch $@

docs: develop $(BIN)/.docs-ready
	MPLBACKEND=Agg $(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html

.PHONY: docs
