# Two commands do everything on a fresh machine:
#   make run    create .venv, install poar_lite, run the main job (a short POAR training)
#   make test   create .venv, install poar_lite with its test tools, run the whole test suite
# Re-running a target reinstalls nothing unless pyproject.toml or constraints.txt changed.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
PIP    := $(BIN)/python -m pip install --disable-pip-version-check -q -c constraints.txt

.PHONY: run tour test unit notebooks book lab kernel student autograde feedback demos experiments results bench-envs bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(VENV)/.installed: $(BIN)/python pyproject.toml constraints.txt
	$(PIP) -e .
	@touch $@

$(VENV)/.installed-test: $(VENV)/.installed
	$(PIP) -e ".[test]"
	@touch $@

# POAR at its tuned setting: pixel PPO's tuned update (sweep.TUNED), the knobs sweep_poar picked (sweep.TUNED_POAR);
# then how it compares with the stored runs of data/results and with both tiers
run: $(VENV)/.installed  ## the main job: a short POAR training on MobileRobot (fixed target), into runs/main
	$(BIN)/python -m poar_lite train --env poar_lite/MobileRobot-v0 --method poar-split --steps 100000 --seed 0 \
	    --env-kwargs '{"random_target": false}' --run-dir runs/main --compare \
	    --config '{"n_epochs": 10, "n_minibatches": 8, "learning_rate": 0.001, "alpha": 1.0, "srl_schedule": "constant"}'

tour: $(VENV)/.installed  ## experts and random policies on every env, pictures in runs/tour
	$(BIN)/python -m poar_lite tour --out runs/tour

# one torch thread per pytest worker: two workers with two threads each on two cores run several times slower
test: $(VENV)/.installed-test  ## unit tests, every notebook under nbval, the book
	OMP_NUM_THREADS=1 $(BIN)/python -m pytest tests notebooks --nbval --nbval-current-env \
	    --nbval-sanitize-with tests/sanitize.cfg -n 2 --dist loadfile -q --durations=20
	$(MAKE) --no-print-directory book

unit: $(VENV)/.installed-test
	$(BIN)/python -m pytest tests -n 2 -q

notebooks: $(VENV)/.installed-test
	OMP_NUM_THREADS=1 $(BIN)/python -m pytest notebooks --nbval --nbval-current-env \
	    --nbval-sanitize-with tests/sanitize.cfg -n 2 --dist loadfile -q --durations=20

book: $(VENV)/.installed-test  ## the website, from the stored notebook outputs (no execution), warnings as errors
	rm -rf book/_build
	$(BIN)/jupyter-book build book --warningiserror --nitpick --keep-going
	$(BIN)/python tests/check_book_offline.py book/_build/html
	$(BIN)/python tests/check_book_js.py book/_build/html
	@echo "open book/_build/html/index.html"

lab: $(VENV)/.installed-test
	$(BIN)/jupyter lab notebooks

kernel: $(VENV)/.installed-test  ## a Jupyter kernel "poar_lite" for your own JupyterLab or VS Code, running this .venv
	$(BIN)/python -m ipykernel install --user --name poar_lite --display-name "poar_lite (.venv)"

# nbgrader runs `alembic` from the PATH, hence the venv's bin in front; nbgrader_config.py says where things go
NBGRADER := PATH="$(abspath $(BIN)):$$PATH" $(BIN)/nbgrader

student: $(VENV)/.installed-test  ## instructors: the student release of every notebook, into course/release/notebooks
	$(NBGRADER) generate_assignment notebooks --force
	@echo "the student release is in course/release/notebooks"

autograde: $(VENV)/.installed-test  ## instructors: grade course/submitted/<student>/notebooks/ (runs each notebook)
	$(NBGRADER) autograde notebooks --create --force

feedback: $(VENV)/.installed-test  ## instructors: HTML feedback per student, into course/feedback
	$(NBGRADER) generate_feedback notebooks --force

demos: $(VENV)/.installed  ## regenerate data/demos (deterministic)
	$(BIN)/python -m poar_lite demos

experiments: $(VENV)/.installed  ## the paper's experiments into data/results (resumable; `grid --list` shows what is left)
	OMP_NUM_THREADS=1 $(BIN)/python -m poar_lite grid --jobs 2

results: $(VENV)/.installed  ## tables (Markdown) and figures from data/results
	$(BIN)/python -m poar_lite results

bench-envs: $(VENV)/.installed
	$(BIN)/python -m poar_lite bench-envs

$(VENV)/.installed-bench: $(VENV)/.installed
	$(PIP) -e ".[bench]"
	@touch $@

bench: $(VENV)/.installed-bench  ## every benchmark: speed (the RL one against Stable-Baselines3), learning from vectors
	$(BIN)/python -m poar_lite bench-envs
	$(BIN)/python -m poar_lite.bench.srl
	$(BIN)/python -m poar_lite.bench.rl
	OMP_NUM_THREADS=1 $(BIN)/python -m poar_lite.bench.vector

clean:
	rm -rf $(VENV) book/_build runs course
