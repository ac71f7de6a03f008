"""The experiment runner (experiments/grid.py, experiments/paper.py) and the results reader (experiments/results.py),
on tiny runs."""
import json
import os
import shlex
import signal
import subprocess
import sys
import time

import numpy as np
from scipy import stats
import pytest

from poar_lite import method_config
from poar_lite.experiments.grid import Grid, main, run_grid
from poar_lite.experiments.paper import EXPERIMENTS, EXTRA_EXPERIMENTS
from poar_lite.experiments.spec import RunSpec
from poar_lite.experiments.results import Run, load_runs, markdown, mean_curve, table

TINY = (("checkpoint_every", 0), ("n_envs", 2), ("n_minibatches", 2), ("n_steps", 16))


def _spec(method="ppo-gt", seed=0, steps=96, label=""):
    return RunSpec("MobileRobot-fixed", method, seed, steps, label, TINY, experiment="test", eval_episodes=1)


def test_specs_are_keyed_by_what_they_train():
    a, b = _spec(), _spec()
    assert a == b and len({a, b}) == 1  # the experiment's name is not part of the identity
    assert a.key == "MobileRobot-fixed/ppo-gt/seed0"
    assert a.overrides["env_kwargs"] == {"random_target": False}
    args = shlex.split(a.command())
    assert args[:4] == ["python", "-m", "poar_lite", "train"] and "--env-kwargs" in args
    every = [spec for make in {**EXPERIMENTS, **EXTRA_EXPERIMENTS}.values() for spec in make()]
    assert all(spec.cost > 0 for spec in every)
    # the grid's runs that two experiments ask for are one run: all keys of distinct specs differ
    distinct = set(every)
    assert len({spec.key for spec in distinct}) == len(distinct)


def test_every_grid_config_is_valid():
    """Each run's overrides make a config (layouts parse, fields exist) before hours are spent on the grid."""
    every = {spec for make in {**EXPERIMENTS, **EXTRA_EXPERIMENTS}.values() for spec in make()}
    for spec in every:
        config = method_config(spec.method, **spec.overrides)
        if spec.method.endswith("-combined"):
            assert config.mode == "combined" and config.state_dim == 230, spec.key
    combined = [spec for spec in EXPERIMENTS["weights"]() if spec.method == "poar-combined"]
    assert {dict(spec.config).get("layout") for spec in combined} >= {"autoencoder:10 inverse:1 forward:1", None}


def test_grid_trains_publishes_and_skips(tmp_path, capsys):
    grid = Grid(out=tmp_path / "results", runs=tmp_path / "runs", command="test")
    specs = [_spec(seed=0), _spec(seed=1)]
    rows = run_grid(specs, grid, jobs=1, progress_bar=False)
    assert [error for _, _, error in rows] == [None, None]
    folder = tmp_path / "results" / "MobileRobot-fixed" / "ppo-gt" / "seed0"
    assert sorted(p.name for p in folder.iterdir()) == ["config.json", "metrics.csv", "provenance.json", "summary.json"]
    provenance = json.loads((folder / "provenance.json").read_text())
    for field in ("run_command", "grid_command", "git_commit", "date_utc", "machine", "versions", "wall_time_s"):
        assert field in provenance
    assert provenance["versions"]["torch"] and provenance["run_command"] == specs[0].command()
    assert grid.is_done(specs[0]) and not grid.is_done(_spec(steps=128))
    assert run_grid(specs, grid, jobs=1, progress_bar=False) == []  # finished: nothing to do
    assert "2 already finished" in capsys.readouterr().out


def test_a_failed_run_is_reported_not_fatal(tmp_path):
    grid = Grid(out=tmp_path / "results", runs=tmp_path / "runs", command="test")
    bad = RunSpec("MobileRobot-fixed", "ppo-gt", 0, 96, "bad", TINY + (("n_epochs", 0),), eval_episodes=1)
    rows = run_grid([bad, _spec()], grid, jobs=1, progress_bar=False)
    errors = {spec.key: error for spec, _, error in rows}
    assert "n_epochs" in errors[bad.key] and errors[_spec().key] is None


def test_results_tables_normalise_by_pixel_ppo(tmp_path):
    grid = Grid(out=tmp_path / "results", runs=tmp_path / "runs", command="test")
    # a pixel run as the reference and a ground-truth run, both tiny
    specs = [_spec("ppo-pixels", steps=1024), _spec("ppo-gt", steps=1024)]  # each env ends 2 episodes
    run_grid(specs, grid, jobs=1, progress_bar=False)
    runs = load_runs(tmp_path / "results")
    assert [(r.label, r.seed) for r in runs] == [("ppo-gt", 0), ("ppo-pixels", 0)]
    rows = {row["label"]: row for row in table(runs, "MobileRobot-fixed", ["ppo-pixels", "ppo-gt"])}
    assert rows["ppo-pixels"]["regret"] == pytest.approx(1.0)
    pixel = runs[1]
    steps, returns = pixel.curve()
    assert len(steps) >= 2  # the regret by hand, trapezoids
    gap = pixel.summary["expert_return"] - returns
    assert pixel.regret() == pytest.approx(np.sum((gap[1:] + gap[:-1]) / 2 * np.diff(steps)))
    assert "| ppo-gt | 1 |" in markdown(list(rows.values()))


def test_results_tables_give_intervals_and_a_verdict_only_where_they_support_one():
    """IQM and bootstrap intervals, not mean +- std; "lower" only where P(lower)'s interval excludes one half, and
    starred below FEW_SEEDS seeds a side."""
    from poar_lite.experiments.results import FEW_SEEDS, verdict

    steps = np.arange(1, 11) * 100.0

    def run(label, seed, level):  # a flat curve ``level`` below an expert at 1: regret level x 900 steps
        summary = {"expert_return": 1.0, "eval_return_mean": 1.0 - level, "steps": 1000}
        return Run("e", label, seed, summary, steps, np.full(10, 1.0 - level), None)

    many = range(FEW_SEEDS + 5)
    runs = [run("ref", s, 1.0 + 0.01 * s) for s in many] + [run("fast", s, 0.5 + 0.01 * s) for s in many]
    runs += [run("same", s, 1.0 + 0.01 * s) for s in many] + [run("few", s, 0.5) for s in range(3)]
    rows = {row["label"]: row for row in table(runs, "e", ["ref", "fast", "same", "few"], reference="ref", reps=200)}
    ref_mean = np.mean([1.0 + 0.01 * s for s in many])
    assert rows["fast"]["regret"] == pytest.approx(stats.trim_mean([(0.5 + 0.01 * s) / ref_mean for s in many], 0.25))
    low, high = rows["fast"]["regret_ci"]
    assert low < rows["fast"]["regret"] < high
    assert rows["fast"]["p_better"] == 1.0 and verdict(rows["fast"]) == "lower"
    assert rows["same"]["p_better"] == pytest.approx(0.5) and verdict(rows["same"]) == "not told apart"
    assert verdict(rows["few"]) == "lower*" and verdict(rows["ref"]) == "-"
    text = markdown(list(rows.values()))
    assert "+-" not in text and "| lower |" in text and "a hint, not a finding" in text


def test_mean_curve_bands():
    steps = np.arange(1, 11) * 100.0
    runs = [Run("e", "l", s, {"expert_return": 1.0}, steps, np.full(10, float(s)), None) for s in (0, 2)]
    grid, mean, std = mean_curve(runs, grid_points=5, window=1)
    np.testing.assert_allclose(mean, 1.0)
    np.testing.assert_allclose(std, 1.0)
    assert grid[0] == 100 and grid[-1] == 1000


def test_grid_list_command(capsys):
    assert main(["--list", "--experiment", "alpha"]) == 0
    out = capsys.readouterr().out
    assert "MobileRobot-fixed/poar-split_alpha=0_60k/seed0" in out and "left:" in out


def test_grid_list_uses_measured_wall_times(tmp_path, capsys):
    from poar_lite.experiments.sweep import sweep_ppo_gt

    specs = sweep_ppo_gt()[:2]  # one setting on reaching, seeds 100 and 101
    grid = Grid(out=tmp_path)
    assert grid.measured_cost(specs[1]) is None
    finished = grid.result_dir(specs[0])
    finished.mkdir(parents=True)
    (finished / "summary.json").write_text(json.dumps({"steps": specs[0].steps}))
    (finished / "provenance.json").write_text(json.dumps({"wall_time_s": 600.0}))
    (finished / "config.json").write_text(json.dumps({"method": specs[0].method, "steps": specs[0].steps,
                                                      "config": dict(specs[0].config)}))
    assert grid.measured_cost(specs[1]) == 600.0
    assert main(["--list", "--experiment", "sweep_ppo_gt", "--out", str(tmp_path)]) == 0
    line = next(row for row in capsys.readouterr().out.splitlines() if specs[1].key in row)
    assert line.startswith("todo") and "~10 min (measured)" in line


def test_grid_list_scales_estimates_by_what_a_family_took(tmp_path, capsys):
    """A setting with no finished run is estimated from its family's finished runs at the same update (else at
    any): a POAR run at 10 x 8 that took three times its estimate makes another 10 x 8 POAR setting cost three
    times its own, and leaves a 4 x 4 one at the ratio of the nearest it has (the same, as it is the only one)."""
    from poar_lite.experiments.sweep import sweep_poar

    specs = sweep_poar()
    first, other = specs[0], next(spec for spec in specs if spec.label != specs[0].label)
    grid = Grid(out=tmp_path)
    assert grid.load_factor(other) is None
    finished = grid.result_dir(first)
    finished.mkdir(parents=True)
    (finished / "summary.json").write_text(json.dumps({"steps": first.steps}))
    (finished / "provenance.json").write_text(json.dumps({"wall_time_s": 3 * first.cost}))
    (finished / "config.json").write_text(json.dumps({"method": first.method, "steps": first.steps,
                                                      "config": dict(first.config)}))
    assert grid.load_factor(other) == pytest.approx(3.0)
    paper_shape = RunSpec(first.env, first.method, 0, first.steps, config=(("n_epochs", 4), ("n_minibatches", 4)))
    assert paper_shape.cost < first.cost and grid.load_factor(paper_shape) == pytest.approx(3.0)
    pixel = RunSpec(first.env, "ppo-pixels", 0, first.steps)
    assert grid.load_factor(pixel) is None  # another family's runs say nothing
    assert main(["--list", "--experiment", "sweep_poar", "--out", str(tmp_path)]) == 0
    line = next(row for row in capsys.readouterr().out.splitlines() if other.key in row)
    assert line.startswith("todo") and f"~{3 * other.cost / 60:.0f} min (estimated x3.0 as poar's" in line


_SLEEPING_GRID = """
import dataclasses, os, sys, time
from pathlib import Path
from poar_lite.experiments.grid import Grid, run_grid
from poar_lite.experiments.spec import RunSpec

@dataclasses.dataclass
class SleepingGrid(Grid):  # each run writes its worker's pid, then takes a long time
    def run(self, spec):
        (self.out / f"pid{spec.seed}").write_text(str(os.getpid()))
        time.sleep(120)

out = Path(sys.argv[1])
specs = [RunSpec("MobileRobot-fixed", "ppo-gt", seed, 96, "", (), experiment="test") for seed in (0, 1)]
run_grid(specs, SleepingGrid(out=out, runs=out / "runs", command="test"), jobs=2, progress_bar=False)
"""


def test_killing_the_grid_stops_its_workers(tmp_path):
    """``kill`` on the grid stops its worker processes too: orphans would train on and collide with the next grid."""
    stderr = tmp_path / "stderr.txt"  # a file, not a pipe: orphaned workers would hold a pipe open
    with stderr.open("w") as err:
        grid = subprocess.Popen([sys.executable, "-c", _SLEEPING_GRID, str(tmp_path)], stderr=err)
    pid_files = [tmp_path / f"pid{seed}" for seed in (0, 1)]
    deadline = time.monotonic() + 60
    while not all(path.exists() and path.read_text() for path in pid_files):
        assert grid.poll() is None and time.monotonic() < deadline, stderr.read_text()
        time.sleep(0.2)
    workers = [int(path.read_text()) for path in pid_files]
    grid.send_signal(signal.SIGTERM)
    grid.wait(timeout=30)

    def alive(pid):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return True

    deadline = time.monotonic() + 20
    while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    orphans = [pid for pid in workers if alive(pid)]
    for pid in orphans:  # do not leave them sleeping behind a failed test
        os.kill(pid, signal.SIGKILL)
    assert not orphans
    assert "KeyboardInterrupt: signal 15" in stderr.read_text()
