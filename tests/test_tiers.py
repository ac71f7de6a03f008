"""The tuned tier: the sweep's specs, its table and pick, the headline rows at equal samples and equal wall-clock
(``experiments/sweep.py``, ``experiments/tiers.py``), on made-up runs whose regrets are known."""
import functools

import numpy as np
import pytest

from poar_lite import method_config
from poar_lite.experiments import sweep, tiers
from poar_lite.experiments.results import Run

STEPS = np.arange(1, 101) * 1000.0


def _run(env, label, seed, level, seconds_per_step=0.001):
    """A learning curve whose gap to an expert at 1 closes linearly from ``level`` at step 0 to 0 at 100k steps:
    regret about level x 50k steps."""
    return Run(env, label, seed, {"expert_return": 1.0}, STEPS, 1.0 - level * (1 - STEPS / 1e5), None,
               seconds=STEPS * seconds_per_step)


def test_the_paper_tier_trains_the_reference_on_the_reported_seeds():
    """Both tiers are normalised by the paper tier's pixel PPO, the paper's update on seeds 0-9 in the sweep's
    folder for it, apart from Table 1's runs (``ppo-pixels``, seeds 0-2), which stay as they are."""
    specs = sweep.paper_tier()
    assert {spec.label for spec in specs} == {tiers.REFERENCE, sweep.update_label("ppo-gt", *sweep.PAPER_UPDATE)}
    assert {spec.seed for spec in specs} == set(sweep.TUNED_SEEDS) and len(specs) == 40
    defaults = method_config("ppo-pixels")
    config = method_config("ppo-pixels", **specs[0].overrides)
    assert (config.n_epochs, config.n_minibatches, config.learning_rate) == (
        defaults.n_epochs, defaults.n_minibatches, defaults.learning_rate) == sweep.PAPER_UPDATE


def test_sweeps_hold_only_held_out_seeds_and_valid_configs():
    specs = sweep.sweep_ppo_gt() + sweep.sweep_ppo_pixels()
    assert {spec.seed for spec in specs} == set(sweep.SWEEP_SEEDS)
    assert not set(sweep.SWEEP_SEEDS) & set(sweep.TUNED_SEEDS)
    assert len({spec.key for spec in specs}) == len(specs)
    for spec in specs:
        config = method_config(spec.method, **spec.overrides)
        assert spec.label == sweep.update_label(spec.method, config.n_epochs, config.n_minibatches,
                                                config.learning_rate)
    # more epochs cost more in the grid's estimate
    by_label = {spec.label: spec for spec in specs}
    assert by_label["ppo-pixels_e10m8_lr0.00025"].cost > 2 * by_label["ppo-pixels_e4m4_lr0.00025"].cost


def test_sweep_rows_normalise_by_the_methods_own_paper_setting_and_pick_the_cheapest_good_one():
    paper = sweep.update_label("ppo-pixels", *sweep.PAPER_UPDATE)
    grid = [sweep.PAPER_UPDATE, (10, 8, 2.5e-4), (10, 32, 2.5e-4)]
    levels = {paper: 0.5, "ppo-pixels_e10m8_lr0.00025": 0.2, "ppo-pixels_e10m32_lr0.00025": 0.195}
    cost = {paper: 0.001, "ppo-pixels_e10m8_lr0.00025": 0.002, "ppo-pixels_e10m32_lr0.00025": 0.003}
    runs = [_run(env, label, seed, level, cost[label]) for env in sweep.SWEEP_ENVS for label, level in levels.items()
            for seed in sweep.SWEEP_SEEDS]
    runs += [_run(env, paper, 0, 5.0) for env in sweep.SWEEP_ENVS]  # a reported seed: never read by the sweep
    rows = tiers.sweep_rows(runs, "ppo-pixels", grid)
    assert [row.mean_regret for row in rows] == pytest.approx([1.0, 0.4, 0.39])
    assert tiers.pick(rows).label == "ppo-pixels_e10m8_lr0.00025"  # within 5% of the best, and cheaper
    assert tiers.pick(rows, tolerance=0.0).label == "ppo-pixels_e10m32_lr0.00025"
    assert "**(picked)**" in tiers.sweep_markdown(rows)
    assert "**(picked)**" not in tiers.sweep_markdown(rows[:2], complete=False)
    with pytest.raises(ValueError, match="train the sweep"):
        tiers.pick([])


def test_equal_wall_clock_scores_every_run_over_the_same_window():
    """``[0, W]`` for every run: the time before the first logged update is charged that update's gap, a run that
    ended sooner its last gap, and a longer run is interpolated at W (not cut at its last point before it)."""
    times = np.arange(1, 11) * 10.0  # an update logged every 10 s, the first at 10 s
    steady = Run("Env", "m", 0, {"expert_return": 1.0}, times * 100, np.full(10, 0.5), None, seconds=times)
    assert steady.regret_in_time(100.0) == pytest.approx(0.5 * 100)  # not 0.5 x 90: the first 10 s count
    assert steady.regret_in_time(55.0) == pytest.approx(0.5 * 55)  # not 0.5 x 50: interpolated at 55 s
    assert steady.regret_in_time(130.0) == pytest.approx(0.5 * 130)  # charged 0.5 for the 30 s after its end
    climbing = Run("Env", "m", 0, {"expert_return": 1.0}, times * 100, 1.0 - times / 100, None, seconds=times)
    # gap t / 100 from 10 s on, 0.1 before: 0.1 x 10 + (55^2 - 10^2) / 200
    assert climbing.regret_in_time(55.0) == pytest.approx(1.0 + (55**2 - 10**2) / 200)
    untimed = Run("Env", "m", 0, {"expert_return": 1.0}, times * 100, np.full(10, 0.5), "runs/x", seconds=None)
    with pytest.raises(ValueError, match="time_s"):
        untimed.regret_in_time(50.0)


def test_tier_rows_at_equal_samples_and_equal_wall_clock():
    runs = []
    for env in sweep.SWEEP_ENVS:
        for seed in sweep.TUNED_SEEDS:
            runs.append(_run(env, tiers.REFERENCE, seed, 0.5 + 0.01 * seed))
            runs.append(_run(env, "tuned", seed, 0.2 + 0.01 * seed, seconds_per_step=0.002))
            runs.append(_run(env, "same", seed, 0.2 + 0.01 * seed, seconds_per_step=0.002))
        runs.append(_run(env, "tuned", 100, 9.0))  # a sweep seed: not in the headline
    rows = {r.label: r for r in tiers.tier_rows(runs, [("paper", tiers.REFERENCE), ("tuned", "tuned"),
                                                        ("tuned", "same")], versus="tuned", reps=200)}
    assert rows["tuned"].seeds == {env: 10 for env in sweep.SWEEP_ENVS}
    assert rows["tuned"].iqm == pytest.approx(np.mean(0.2 + 0.01 * np.arange(3, 7)) / np.mean(0.5 + 0.01 * np.arange(10)))
    assert rows[tiers.REFERENCE].p_better == 0.0 and rows[tiers.REFERENCE].told_apart
    assert rows["same"].p_better == pytest.approx(0.5) and not rows["same"].told_apart
    budget = {env: tiers.wall_clock_budget(runs, env, [tiers.REFERENCE, "tuned"]) for env in sweep.SWEEP_ENVS}
    assert budget == pytest.approx({env: 100.0 for env in sweep.SWEEP_ENVS})  # the cheaper runs' full length
    slow = _run(sweep.SWEEP_ENVS[0], tiers.REFERENCE, 9, 0.5, seconds_per_step=0.0005)
    slow.returns[-1] = 0.5  # ends with a gap of 0.5: charged 0.5 x 50 s more
    assert slow.regret_in_time(100.0) - slow.regret_in_time(50.0) == pytest.approx(25.0)
    assert tiers.timed_rows([("paper", tiers.REFERENCE), ("paper", "ppo-gt_e4m4_lr0.00025"),
                             ("paper", "poar-split"), ("tuned", "tuned")]) == [("paper", tiers.REFERENCE),
                                                                              ("tuned", "tuned")]
    timed = {r.label: r for r in tiers.tier_rows(runs, [("tuned", "tuned")], versus="tuned", seconds=budget, reps=50)}
    # in 100 s the costlier run sees only its first 50k steps, where its gap is widest: its mean gap over that
    # time is 3/4 of its first level against the reference's 1/2 over its whole run, so 1.5 times the ratio
    assert timed["tuned"].iqm == pytest.approx(rows["tuned"].iqm * 1.5, rel=0.02)
    # task by task at equal wall-clock: the same 1.5 times, not the equal-samples value
    by_clock = tiers.task_markdown(runs, [("tuned", "tuned")], "tuned", tasks=sweep.SWEEP_ENVS[:1], reps=50,
                                   seconds=budget)
    assert f"| tuned | tuned | 10, {timed['tuned'].iqm:.3f} [" in by_clock
    assert f"10, {rows['tuned'].iqm:.3f} [" not in by_clock
    assert "| tuned | tuned | 10, 10 |" in tiers.tier_markdown(list(rows.values()))


def test_the_tier_tables_say_what_each_interval_supports():
    """A verdict beside every P(better): "lower" or "higher" regret only where its interval excludes 0.5, starred
    (with the footnote) where a side has fewer than 5 seeds."""
    runs = []
    for env in sweep.SWEEP_ENVS:
        for seed in sweep.TUNED_SEEDS:
            runs.append(_run(env, tiers.REFERENCE, seed, 0.5 + 0.01 * seed))
            runs.append(_run(env, "tuned", seed, 0.2 + 0.01 * seed))
            runs.append(_run(env, "same", seed, 0.2 + 0.01 * (9 - seed)))
        runs += [_run(env, "few", seed, 0.1) for seed in sweep.TUNED_SEEDS[:3]]
    labels = [("paper", tiers.REFERENCE), ("tuned", "same"), ("tuned", "few")]
    rows = {r.label: r for r in tiers.tier_rows(runs, labels, versus="tuned", reps=200)}
    assert (rows[tiers.REFERENCE].verdict, rows["same"].verdict, rows["few"].verdict) == (
        "higher", "not told apart", "lower*")
    pooled = tiers.tier_markdown(list(rows.values()))
    assert "| 0.00 [0.00, 0.00] | higher |" in pooled and "| lower* |" in pooled and "a hint, not a finding" in pooled
    by_task = tiers.task_markdown(runs, labels, "tuned", tasks=sweep.SWEEP_ENVS[:1], reps=200)
    assert "0.50 [" in by_task and "], not told apart |" in by_task and "], lower* |" in by_task
    assert "a hint" not in tiers.tier_markdown([rows[tiers.REFERENCE], rows["same"]])


@functools.lru_cache(maxsize=1)
def _stored_runs():
    """data/results, read once for every test of this file that checks a stored pick."""
    from poar_lite.experiments.results import load_runs

    return load_runs()


@pytest.mark.parametrize("method", sorted(sweep.TUNED))
def test_the_stored_sweep_still_picks_the_tuned_settings(method):
    """``sweep.TUNED`` is written down from the sweep; the sweep's runs in data/results must still pick it."""
    grid = {"ppo-gt": sweep.GT_GRID, "ppo-pixels": sweep.PIXEL_GRID}[method]
    rows = tiers.sweep_rows(_stored_runs(), method, grid, costs=tiers.load_update_costs())
    assert len(rows) == len(grid), f"the sweep of {method} is incomplete in data/results: {len(rows)} of {len(grid)}"
    assert tiers.pick(rows).setting == tuple(sweep.TUNED[method])


@pytest.mark.parametrize("method", ["poar-split", "decoupled-split"])
def test_the_stored_srl_sweeps_still_pick_the_tuned_knobs(method):
    """``sweep.TUNED_POAR`` / ``TUNED_DECOUPLED`` are written down from their sweeps: a complete sweep in
    data/results must still pick them, and a knob stays None only while its sweep is incomplete."""
    [(_, grid, label_of, *_)] = [found for found in tiers.srl_sweeps() if found[0] == method]
    rows = tiers.sweep_rows(_stored_runs(), method, grid, label_of=label_of, reference=tiers.versus_label())
    tuned = sweep.TUNED_POAR if method == "poar-split" else sweep.TUNED_DECOUPLED
    if tuned is None:
        assert len(rows) < len(grid), f"the sweep of {method} is complete: write its pick into sweep.py"
    else:
        assert len(rows) == len(grid), f"the sweep of {method} is incomplete in data/results"
        assert tiers.pick(rows).setting == tuple(tuned)
        assert {spec.label for spec in sweep.tuned_srl() if spec.method == method} == {tiers.pick(rows).label}


def test_tuned_srl_trains_each_picked_knob_on_the_reported_seeds(monkeypatch):
    monkeypatch.setattr(sweep, "TUNED_POAR", None)
    monkeypatch.setattr(sweep, "TUNED_DECOUPLED", None)
    assert sweep.tuned_srl() == []  # nothing before a sweep has picked
    monkeypatch.setattr(sweep, "TUNED_POAR", (1.0, "constant"))
    monkeypatch.setattr(sweep, "TUNED_DECOUPLED", (3e-3, True))
    specs = sweep.tuned_srl()
    assert len(specs) == 40 and {spec.seed for spec in specs} == set(sweep.TUNED_SEEDS)
    assert {spec.env for spec in specs} == set(sweep.SWEEP_ENVS)
    assert {spec.label for spec in specs} == {"poar-split_e10m8_lr0.001_a1_constant",
                                              "decoupled-split_e10m8_lr0.003_rec2_norm"}
    poar = next(spec for spec in specs if spec.method == "poar-split")
    assert dict(poar.config)["alpha"] == 1.0 and dict(poar.config)["srl_schedule"] == "constant"
    # the same folders as their sweep's runs: the sweep's seeds and the reported ones sit side by side
    assert poar.label in {spec.label for spec in sweep.sweep_poar()}


def test_a_method_the_cost_table_lacks_falls_back_to_the_runs_wall_times():
    paper = sweep.update_label("ppo-pixels", *sweep.PAPER_UPDATE)
    runs = [_run(env, paper, seed, 0.5, 0.002) for env in sweep.SWEEP_ENVS for seed in sweep.SWEEP_SEEDS]
    rows = tiers.sweep_rows(runs, "ppo-pixels", [sweep.PAPER_UPDATE], costs={"ppo-gt": {"4x4": 1.0}})
    assert [row.wall_s for row in rows] == pytest.approx([200.0])


def test_srl_knob_sweeps_are_normalised_by_tuned_pixel_ppo(monkeypatch):
    """POAR's own knobs on PPO's tuned update: each setting's regret over tuned pixel PPO's on the same seeds."""
    monkeypatch.setitem(sweep.TUNED, "ppo-pixels", (10, 8, 1e-3))
    (poar, grid, label_of, header, describe), (decoupled, lrs, decoupled_label, *_) = tiers.srl_sweeps()
    assert poar == "poar-split" and decoupled == "decoupled-split"
    assert label_of(poar, 1.0, "constant") == "poar-split_e10m8_lr0.001_a1_constant"
    assert {spec.label for spec in sweep.sweep_poar()} == {label_of(poar, *knob) for knob in grid}
    assert {spec.label for spec in sweep.sweep_decoupled()} == {decoupled_label(decoupled, *lr) for lr in lrs}
    # the raw state at pixel PPO's lr, ground truth's, and two steps below them (the lowest won each time); then the
    # standardised state at the raw state's pick, pixel PPO's lr and, as the lower won, 1e-4
    assert lrs == [(1e-4, False), (2.5e-4, False), (1e-3, False), (3e-3, False), (1e-4, True), (2.5e-4, True),
                   (1e-3, True)]
    assert decoupled_label(decoupled, 2.5e-4, True) == "decoupled-split_e10m8_lr0.00025_rec2_norm"
    assert {dict(spec.config).get("normalize_states", False) for spec in sweep.sweep_decoupled()} == {False, True}
    versus = tiers.versus_label()
    levels = {versus: 0.4, label_of(poar, *grid[0]): 0.6, label_of(poar, *grid[1]): 0.2}
    # the paper's knob ran beside a heavier load: twice the wall time for the same computation
    slow = {label_of(poar, *grid[0]): 0.002}
    runs = [_run(env, label, seed, level, slow.get(label, 0.001)) for env in sweep.SWEEP_ENVS
            for label, level in levels.items() for seed in sweep.SWEEP_SEEDS]
    rows = tiers.sweep_rows(runs, poar, grid, label_of=label_of, reference=versus)
    assert [row.mean_regret for row in rows] == pytest.approx([1.5, 0.5])  # the third setting has no runs
    # alpha and the lr2 schedule change nothing an update computes: one cost for all, whatever load each ran beside
    assert rows[0].wall_s == rows[1].wall_s
    assert tiers.pick(rows).setting == grid[1]
    assert tiers.pick(rows, tolerance=3.0).setting == grid[0]  # within the tolerance and as cheap: the sweep's first
    table = tiers.sweep_markdown(rows, complete=False, header=header, describe=describe, baseline=grid[0])
    assert "| 0.001, constant |" in table and "cost / 0.001, original's" in table


def test_report_writes_the_sweep_and_profile_figures(tmp_path, monkeypatch):
    """``results``' figures: the update sweeps (cost against regret) and the headline's performance profiles."""
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.setattr(tiers, "TUNED_LABELS", ())
    monkeypatch.setattr(tiers, "after_poar_labels", lambda: [])
    versus = tiers.versus_label()
    levels = {sweep.update_label("ppo-pixels", *setting): 0.5 - 0.05 * i for i, setting in enumerate(sweep.PIXEL_GRID)}
    runs = [_run(env, label, seed, level) for env in sweep.SWEEP_ENVS for label, level in levels.items()
            for seed in sweep.SWEEP_SEEDS]
    runs += [_run(env, label, seed, level + 0.01 * seed) for env in sweep.SWEEP_ENVS
             for label, level in ((tiers.REFERENCE, 0.5), (versus, 0.3)) for seed in sweep.TUNED_SEEDS]
    text = tiers.report(runs, figures=tmp_path, reps=50, root=tmp_path)
    assert (tmp_path / "tiers_profile.png").stat().st_size > 1000
    assert (tmp_path / "tiers_sweep.png").stat().st_size > 1000
    assert "Both tiers at equal samples" in text and f"| tuned | {versus} | 10, 10 |" in text
    assert "**Both tiers at equal wall-clock, task by task**" in text and "**Where the time goes" in text
    # task by task: tuned pixel PPO's own P(better) is one half; the paper's pixel PPO (0.5 + 0.01 seed against
    # 0.3 + 0.01 seed) loses every pairing, and its IQM over its own mean is 1 (seeds 3-6 of 0-9, symmetric)
    by_task = tiers.task_markdown(runs, [("paper", tiers.REFERENCE), ("tuned", versus)], versus, reps=50)
    cell = "10, 1.000 [0.9"
    assert by_task.count(cell) == 2 and ", 0.00 [0.00, 0.00]" in by_task and ", 0.50 [" in by_task


def test_the_time_table_shows_a_stage_before_the_first_update():
    """``time_markdown``: per task the median whole run and the median time to the first logged update's end, where
    an offline stage (the decoupled baseline's) shows; a row with no runs on a task gets a dash there."""
    plain = [_run(env, "ppo", seed, 0.3) for env in sweep.SWEEP_ENVS for seed in sweep.TUNED_SEEDS]
    staged = [_run(sweep.SWEEP_ENVS[0], "decoupled", seed, 0.3) for seed in sweep.TUNED_SEEDS]
    for seed, run in enumerate(staged):
        run.seconds = run.seconds + 500.0 + 2 * seed  # 500-518 s of SRL before PPO's first update (median 509)
    table = tiers.time_markdown(plain + staged, [("tuned", "ppo"), ("tuned", "decoupled")])
    # 100 updates 1 s apart: the run ends at 100 s, its first update at 1 s; the staged one 509 s later
    assert "| tuned | ppo | 10, 100, 1 | 10, 100, 1 |" in table
    assert "| tuned | decoupled | 10, 609, 510 | - |" in table


def test_make_run_trains_poar_at_the_tuned_setting():
    """The README's main job is POAR at pixel PPO's tuned update and the knobs sweep_poar picked: the Makefile's
    ``run`` target must follow ``sweep.TUNED`` and ``sweep.TUNED_POAR`` when they change."""
    import json
    import re
    import shlex
    from pathlib import Path

    makefile = (Path(__file__).resolve().parents[1] / "Makefile").read_text()
    recipe = re.search(r"^run:.*\n((?:\t.*\n)+)", makefile, re.M).group(1).replace("\\\n", " ")
    args = shlex.split(recipe)
    config = json.loads(args[args.index("--config") + 1])
    n_epochs, n_minibatches, learning_rate = sweep.pixel_update()
    alpha, schedule = sweep.TUNED_POAR
    assert args[args.index("--method") + 1] == "poar-split"
    assert config == {"n_epochs": n_epochs, "n_minibatches": n_minibatches, "learning_rate": learning_rate,
                      "alpha": alpha, "srl_schedule": schedule}
