"""The two tiers of results side by side: the paper's settings, and each method tuned by the sweep (``sweep.py``).

Every regret here is normalised per task by the mean regret of the paper tier's pixel PPO over the same budget
(``ppo-pixels_e4m4_lr0.00025``: the paper's update, trained on seeds 0-9 by the ``paper_tier`` experiment), as
every other table of the course is by Table 1's pixel PPO. The headline rows read only ``TUNED_SEEDS``: the sweep's
seeds picked the settings and are never reported. Aggregates are ``poar_lite.aggregate``'s: the interquartile
mean with a 95% stratified bootstrap interval, and the probability that a run of the row has lower regret than a
run of tuned pixel PPO on the same task, with its interval.

*Equal samples* integrates regret over the first 100k env steps. *Equal wall-clock* integrates it over the first
W seconds of training, W per task the shortest median run time among the rows compared, so that every row has
data up to W; a method whose updates cost more has then seen fewer steps. The times are the grid's, two runs side
by side on two cores with one torch thread each.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import aggregate
from ..bench.update_cost import cost_of
from .results import RESULTS, Run, few_seeds_note, interval, select, verdict
from .sweep import (GT_GRID, PAPER_UPDATE, PIXEL_GRID, POAR_KNOBS, SWEEP_ENVS, SWEEP_SEEDS, SWEEP_STEPS, TOLERANCE,
                    TUNED, TUNED_LABELS, TUNED_SEEDS, after_poar_labels, decoupled_knob, decoupled_knobs, pixel_update,
                    poar_knob, srl_label, update_label)

#: every regret of both tiers is over paper-setting pixel PPO's, the paper tier's runs on ``TUNED_SEEDS``
REFERENCE = update_label("ppo-pixels", *PAPER_UPDATE)


def _runs(runs: list[Run], env: str, label: str, seeds) -> list[Run]:
    return [run for run in select(runs, env, label) if seeds is None or run.seed in seeds]


def normalised_regrets(runs: list[Run], env: str, label: str, seeds=TUNED_SEEDS, reference: str = REFERENCE,
                       reference_seeds=TUNED_SEEDS, budget: int | None = None,
                       seconds: float | None = None) -> np.ndarray:
    """``(n,)``: each run's regret over ``budget`` steps (or over ``seconds`` of wall-clock) divided by the mean of
    ``reference``'s over the same budget."""
    def regret(run):
        return run.regret_in_time(seconds) if seconds is not None else run.regret(budget)

    ref = [regret(run) for run in _runs(runs, env, reference, reference_seeds)]
    if not ref:
        raise ValueError(f"no {reference!r} runs on {env} to normalise by")
    return np.array([regret(run) for run in _runs(runs, env, label, seeds)]) / float(np.mean(ref))


def scores(runs: list[Run], label: str, tasks=SWEEP_ENVS, **kwargs) -> dict[str, np.ndarray]:
    """``{task: normalised regrets}`` of ``label`` on every task that has runs of it."""
    out = {task: normalised_regrets(runs, task, label, **kwargs) for task in tasks}
    return {task: values for task, values in out.items() if len(values)}


def wall_clock_budget(runs: list[Run], env: str, labels, seeds=TUNED_SEEDS) -> float:
    """The shortest median wall time (seconds) among ``labels`` on ``env``: the cheapest method's typical run
    length (a median, as the grid's load varies from run to run; ``Run.regret_in_time`` charges a run that ended
    sooner its final gap for the time left)."""
    medians = [np.median([run.seconds[-1] for run in _runs(runs, env, label, seeds)]) for label in labels
               if _runs(runs, env, label, seeds)]
    if not medians:
        raise ValueError(f"no runs of {list(labels)} on {env} to take a wall-clock budget from")
    return float(min(medians))


@dataclass
class TierRow:
    """One method of one tier, over the tasks it has runs on."""

    label: str
    tier: str
    seeds: dict
    iqm: float
    iqm_ci: tuple
    p_better: float
    """P(a run of this row has lower regret than one of tuned pixel PPO), averaged over tasks"""
    p_ci: tuple
    versus_seeds: int = 0
    """the peer's fewest seeds on a task"""

    @property
    def verdict(self) -> str:
        """What P(better)'s interval supports: "lower" or "higher" regret than the peer where it excludes 0.5, else
        "not told apart"; starred below ``results.FEW_SEEDS`` seeds on a side ("-" without a peer)."""
        return verdict({"p_ci": self.p_ci, "seeds": min(self.seeds.values()), "versus_seeds": self.versus_seeds})

    @property
    def told_apart(self) -> bool:
        """Whether the interval of P(better) excludes 0.5, the only case in which the course says one is faster
        (False where there is no interval: no runs of the peer)."""
        return self.verdict.rstrip("*") in ("lower", "higher")


def tier_rows(runs: list[Run], rows: list[tuple[str, str]], versus: str, tasks=SWEEP_ENVS, seconds=None,
              reps: int = 2000) -> list[TierRow]:
    """``rows``: ``(tier, label)`` pairs; ``versus``: the label every row's P(better) is taken against.
    ``seconds``: ``{task: W}`` for regret at equal wall-clock (``wall_clock_budget``); None: at equal samples."""
    def task_scores(label):
        out = {}
        for task in tasks:
            kwargs = {"seconds": seconds[task]} if seconds else {}
            values = normalised_regrets(runs, task, label, **kwargs)
            if len(values):
                out[task] = values
        return out

    base = task_scores(versus)
    out = []
    for tier, label in rows:
        chosen = task_scores(label)
        if not chosen:
            continue
        p, p_ci = (aggregate.probability_of_improvement(chosen, base),
                   aggregate.improvement_ci(chosen, base, reps=reps)) if base else (math.nan, (math.nan, math.nan))
        out.append(TierRow(label, tier, {task: len(v) for task, v in chosen.items()}, aggregate.iqm(chosen),
                           aggregate.stratified_bootstrap_ci(chosen, reps=reps), p, p_ci,
                           min((len(v) for v in base.values()), default=0)))
    return out


def tier_markdown(rows: list[TierRow], title: str = "", versus: str = "tuned pixel PPO") -> str:
    lines = [f"**{title}**", ""] if title else []
    lines += [f"| tier | method | seeds per task | IQM regret [95% CI] | P(better than {versus}) [95% CI] | verdict |",
              "|---|---|---|---|---|---|"]
    for r in rows:
        seeds = ", ".join(str(n) for n in r.seeds.values())
        lines.append(f"| {r.tier} | {r.label} | {seeds} | {interval(r.iqm, r.iqm_ci)} | "
                     f"{interval(r.p_better, r.p_ci, 2)} | {r.verdict} |")
    return "\n".join(lines + few_seeds_note(r.verdict for r in rows))


def per_task_markdown(rows: list[tuple[str, str]], column: str, cell, title: str = "", tasks=SWEEP_ENVS) -> str:
    """A table with one column per task headed ``"<task>: <column>"``: ``cell(label, task)`` fills it (None: "-");
    a row that has no cell on any task is left out."""
    lines = [f"**{title}**", ""] if title else []
    lines += ["| tier | method | " + " | ".join(f"{task}: {column}" for task in tasks) + " |",
              "|---|---|" + "---|" * len(tasks)]
    for tier, label in rows:
        cells = [cell(label, task) for task in tasks]
        if any(c is not None for c in cells):
            lines.append(f"| {tier} | {label} | " + " | ".join("-" if c is None else c for c in cells) + " |")
    return "\n".join(lines)


def task_markdown(runs: list[Run], rows: list[tuple[str, str]], versus: str, title: str = "",
                  tasks=SWEEP_ENVS, reps: int = 2000, seconds=None) -> str:
    """``tier_rows`` task by task, in one table: per task, the IQM regret [95% CI] and P(better than ``versus``)
    [95% CI], with the seeds behind them. ``seconds``: ``{task: W}`` at equal wall-clock; None: at equal samples."""
    per_task = {task: {r.label: r for r in tier_rows(runs, rows, versus, tasks=(task,), seconds=seconds, reps=reps)}
                for task in tasks}

    def cell(label, task):
        r = per_task[task].get(label)
        return None if r is None else (f"{r.seeds[task]}, {interval(r.iqm, r.iqm_ci)}, "
                                       f"{interval(r.p_better, r.p_ci, 2)}, {r.verdict}")

    table = per_task_markdown(rows, "seeds, IQM [95% CI], P(better) [95% CI], verdict", cell, title, tasks)
    return "\n".join([table] + few_seeds_note(r.verdict for task in tasks for r in per_task[task].values()))


def time_markdown(runs: list[Run], rows: list[tuple[str, str]], title: str = "", tasks=SWEEP_ENVS) -> str:
    """Where each row's wall time goes, per task: the median seconds of a whole run and the median seconds until its
    first logged update had ended (one rollout and one update for PPO; the decoupled baseline's offline stage, its
    random episodes and SRL steps, comes before that), over ``TUNED_SEEDS``."""
    def cell(label, task):
        chosen = [run for run in _runs(runs, task, label, TUNED_SEEDS) if run.seconds is not None]
        return (f"{len(chosen)}, {np.median([run.seconds[-1] for run in chosen]):.0f}, "
                f"{np.median([run.seconds[0] for run in chosen]):.0f}" if chosen else None)

    return per_task_markdown(rows, "seeds, run, to the first update's end (s)", cell, title, tasks)


# -- the sweep -----------------------------------------------------------------------------------------------------
@dataclass
class SweepRow:
    """One setting of a sweep: its mean normalised regret per task and overall, and the mean wall time of the
    sweep's runs with its epochs and minibatches (any learning rate)."""

    label: str
    setting: tuple
    regret: dict
    mean_regret: float
    wall_s: float
    seeds: int


def load_update_costs(root=None) -> dict | None:
    """``python -m poar_lite.bench.update_cost``'s table (seconds per update of each shape), if it was stored."""
    path = Path(root or RESULTS) / "update_costs.json"
    return json.loads(path.read_text())["seconds_per_update"] if path.is_file() else None


def sweep_rows(runs: list[Run], method: str, grid, seeds=SWEEP_SEEDS, tasks=SWEEP_ENVS,
               label_of=update_label, costs: dict | None = None, reference: str | None = None) -> list[SweepRow]:
    """Every setting of ``grid`` that has runs on all ``tasks``, each task's regrets normalised by the same
    method's paper setting on the same seeds (the sweep then says how far tuning moves each method from the
    paper's setting), or by ``reference``'s runs on those seeds (POAR's and decoupled's own knobs: by tuned pixel
    PPO). ``costs``: ``load_update_costs()``'s table; a row's ``wall_s`` is then its seconds per update there times
    the updates of a run (measured side by side, so fair between settings), else (a method or shape it has not
    timed) the mean wall time of the sweep's runs of the same shape. Knobs that are not an update's shape (POAR's
    alpha > 0 and lr2 schedule, the decoupled PPO phase's lr) change nothing an update computes, so their rows
    share one cost, the mean over all the sweep's runs: their pick is then the best, not the one that happened to
    run beside a lighter load."""
    reference = reference or label_of(method, *PAPER_UPDATE)
    shape_of = (lambda setting: tuple(setting[:2])) if label_of is update_label else (lambda setting: ())
    # an update's cost depends on its epochs and minibatches, not on the learning rate: pool the wall times of
    # every setting with the same two, which evens out the load of whatever else ran beside the sweep
    walls_by_shape: dict = {}
    for setting in grid:
        for task in tasks:
            walls_by_shape.setdefault(shape_of(setting), []).extend(
                run.seconds[-1] for run in _runs(runs, task, label_of(method, *setting), seeds))
    out = []
    for setting in grid:
        label = label_of(method, *setting)
        per_task, n = {}, []
        for task in tasks:
            chosen = _runs(runs, task, label, seeds)
            if not chosen or not _runs(runs, task, reference, seeds):
                break
            per_task[task] = float(np.mean(normalised_regrets(runs, task, label, seeds, reference, seeds)))
            n.append(len(chosen))
        else:
            if (label_of is update_label and costs is not None
                    and f"{setting[0]}x{setting[1]}" in costs.get(method, {})):
                wall = cost_of(costs, method, setting) * -(-SWEEP_STEPS // 1024)  # 8 x 128 steps an update
            else:
                wall = float(np.mean(walls_by_shape[shape_of(setting)]))
            out.append(SweepRow(label, tuple(setting), per_task, float(np.mean(list(per_task.values()))),
                                wall, min(n)))
    return out


def pick(rows: list[SweepRow], tolerance: float = TOLERANCE) -> SweepRow:
    """The cheapest setting (mean wall time) whose mean regret is within ``tolerance`` of the best one's; of
    equally cheap ones, the first in the sweep's order (the paper's setting comes first)."""
    if not rows:
        raise ValueError("no sweep rows to pick from: train the sweep first (python -m poar_lite grid "
                         "--experiment sweep_ppo_gt ...)")
    best = min(row.mean_regret for row in rows)
    good = [row for row in rows if row.mean_regret <= best + tolerance * abs(best)]
    return min(good, key=lambda row: row.wall_s)


def describe_update(setting) -> str:
    return f"{setting[0]} x {setting[1]}, {setting[2]:g}"


def sweep_markdown(rows: list[SweepRow], title: str = "", complete: bool = True,
                   header: str = "setting (epochs, minibatches, lr1_0)", describe=describe_update,
                   baseline=tuple(PAPER_UPDATE)) -> str:
    """The sweep as a table, best first; ``complete``: every setting has its runs (only then is one marked picked).
    ``describe``: a setting as text; ``baseline``: the setting whose cost the others are shown relative to."""
    picked = pick(rows) if rows and complete else None
    tasks = list(rows[0].regret) if rows else []
    lines = [f"**{title}**", ""] if title else []
    paper = next((row.wall_s for row in rows if row.setting == tuple(baseline)), None)
    against = "paper's" if tuple(baseline) == tuple(PAPER_UPDATE) else f"{describe(baseline)}'s"
    lines += [f"| {header} | " + " | ".join(tasks) + f" | mean | cost / {against} | seeds |",
              "|---|" + "---|" * (len(tasks) + 3)]
    for row in sorted(rows, key=lambda r: r.mean_regret):
        mark = " **(picked)**" if row is picked else ""
        values = " | ".join(f"{row.regret[t]:.3f}" for t in tasks)
        cost = f"{row.wall_s / paper:.2f}" if paper else "-"
        lines.append(f"| {describe(row.setting)}{mark} | {values} | {row.mean_regret:.3f} | {cost} | {row.seeds} |")
    return "\n".join(lines)


def srl_sweeps() -> list[tuple]:
    """POAR's and decoupled's own-knob sweeps on PPO's tuned update, as ``(method, grid, label_of, header,
    describe)`` for ``sweep_rows`` / ``sweep_markdown`` (none before pixel PPO's update is picked)."""
    if "ppo-pixels" not in TUNED:
        return []
    update = pixel_update()
    return [("poar-split", POAR_KNOBS, lambda m, a, s: srl_label(m, update, poar_knob(a, s)), "alpha, lr2 schedule",
             lambda k: f"{k[0]:g}, {k[1]}"),
            ("decoupled-split", decoupled_knobs(),
             lambda m, lr, norm: srl_label(m, (*update[:2], lr), decoupled_knob(norm)), "PPO phase lr1_0, states",
             lambda k: f"{k[0]:g}, {'standardised' if k[1] else 'raw'}")]


def plot_sweep(ax, rows: list[SweepRow], method: str, complete: bool = True):
    """One sweep on ``ax``: a column per update shape (epochs x minibatches, cheapest first, its cost per update
    relative to the paper's under it), a marker per learning rate at the shape's mean normalised regret; the pick
    circled (only if ``complete``)."""
    from .palette import color_of

    paper = next((row.wall_s for row in rows if row.setting == tuple(PAPER_UPDATE)), None)
    cost = {}
    for row in rows:  # relative to the paper's update once it has runs, in seconds until then
        cost.setdefault(tuple(row.setting[:2]), row.wall_s / paper if paper else row.wall_s)
    shapes = sorted(cost, key=lambda shape: (cost[shape], shape))
    picked = pick(rows) if rows and complete else None
    for lr, marker in zip(sorted({row.setting[2] for row in rows}), "os^vD"):
        chosen = sorted((row for row in rows if row.setting[2] == lr), key=lambda r: shapes.index(r.setting[:2]))
        ax.plot([shapes.index(r.setting[:2]) for r in chosen], [r.mean_regret for r in chosen], marker=marker,
                color=color_of(method), lw=0.8, ms=5, label=f"lr {lr:g}")
    if picked is not None:
        ax.scatter(shapes.index(picked.setting[:2]), picked.mean_regret, s=150, facecolors="none",
                   edgecolors="black", zorder=4, label="picked")
    unit = "x" if paper else " s"
    ax.set_xticks(range(len(shapes)), [f"{e}x{m}\n{cost[(e, m)]:.2f}{unit}" for e, m in shapes], fontsize=7)
    ax.set_xlabel("update: epochs x minibatches (cost / the paper's {} x {})".format(*PAPER_UPDATE[:2]) if paper
                  else "update: epochs x minibatches (seconds a run)")
    ax.set_ylabel("mean regret / paper setting's")
    ax.set_title(f"{method}: {len(rows)} settings, seeds {SWEEP_SEEDS[0]}-{SWEEP_SEEDS[-1]}", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    return ax

# -- the report (``python -m poar_lite results``) -------------------------------------------------------------------
#: the paper tier's SRL rows that the course's conclusions name (Table 1's runs, 3 seeds: seeds 0-2 of the
#: reported ones), set against tuned pixel PPO as they stand
PAPER_SRL_LABELS = ("poar-split", "poar-split_srl=constant", "decoupled-split", "decoupled-combined")


def headline(runs: list[Run]) -> list[tuple[str, str]]:
    """The headline rows that have runs: ``(tier, label)``, the paper's tier first."""
    rows = [("paper", update_label(method, *PAPER_UPDATE)) for method in ("ppo-pixels", "ppo-gt")]
    rows += [("paper", label) for label in PAPER_SRL_LABELS]
    rows += [("tuned", update_label(method, *setting)) for method, setting in TUNED.items()]
    rows += [("tuned", label) for label in (*TUNED_LABELS, *after_poar_labels())]
    present = {(run.env, run.label) for run in runs if run.seed in TUNED_SEEDS}
    return [(tier, label) for tier, label in rows if any((task, label) in present for task in SWEEP_ENVS)]


def timed_rows(rows: list[tuple[str, str]]) -> list[tuple[str, str]]:
    """The headline rows whose wall times answer the question at equal wall-clock: the pixel methods, but not
    Table 1's runs (timed long ago under another load). Ground truth renders no frames: its runs end in a fraction
    of a pixel run's time, and a budget cut to its length would score the pixel methods on their first steps."""
    return [(tier, label) for tier, label in rows if label not in PAPER_SRL_LABELS and not label.startswith("ppo-gt")]


def wall_clock_budgets(runs: list[Run], timed: list[tuple[str, str]]) -> dict[str, float]:
    """``{task: W}``: each task's equal wall-clock budget, taken over the ``timed`` rows (``timed_rows``)."""
    return {task: wall_clock_budget(runs, task, [label for _, label in timed]) for task in SWEEP_ENVS}


def versus_label() -> str | None:
    """Tuned pixel PPO's label, every headline row's peer (None until the sweep has picked it)."""
    return update_label("ppo-pixels", *TUNED["ppo-pixels"]) if "ppo-pixels" in TUNED else None


def report(runs: list[Run], figures=None, reps: int = 2000, root=None) -> str:
    """The sweeps' tables, both tiers at equal samples and at equal wall-clock, and (with ``figures``, a folder)
    the performance-profile figure; returns the Markdown. ``root``: the results folder (for the update costs)."""
    parts = []
    costs = load_update_costs(root)
    update_sweeps = [(method, grid, sweep_rows(runs, method, grid, costs=costs))
                     for method, grid in (("ppo-gt", GT_GRID), ("ppo-pixels", PIXEL_GRID))]
    for method, grid, rows in update_sweeps:
        if rows:
            left = "" if len(rows) == len(grid) else f" (incomplete: {len(rows)} of {len(grid)} settings, no pick yet)"
            parts.append(sweep_markdown(rows, f"Sweep of {method}'s update, seeds {SWEEP_SEEDS}: mean regret per "
                                              f"task / {method}'s at the paper's setting, same seeds{left}",
                                        complete=len(rows) == len(grid)))
    versus = versus_label()
    for method, grid, label_of, header, describe in srl_sweeps():
        rows = sweep_rows(runs, method, grid, label_of=label_of, reference=versus)
        if rows:
            left = "" if len(rows) == len(grid) else f" (incomplete: {len(rows)} of {len(grid)} settings, no pick yet)"
            parts.append(sweep_markdown(rows, f"Sweep of {method}'s own knobs on pixel PPO's tuned update, seeds "
                                              f"{SWEEP_SEEDS}: mean regret per task / tuned pixel PPO's, same "
                                              f"seeds{left}", complete=len(rows) == len(grid), header=header,
                                        describe=describe, baseline=grid[0]))
    rows = headline(runs)
    if rows and any(label == versus for _, label in rows):
        parts.append(tier_markdown(tier_rows(runs, rows, versus, reps=reps),
                                   "Both tiers at equal samples (100k steps), reaching and circling pooled"))
        parts.append(tier_markdown(tier_rows(runs, rows, REFERENCE, reps=reps),
                                   "Both tiers at equal samples, pooled, against pixel PPO at the paper's update",
                                   versus="paper-update pixel PPO"))
        parts.append(task_markdown(runs, rows, versus, "Both tiers at equal samples, task by task", reps=reps))
        timed = timed_rows(rows)
        seconds = wall_clock_budgets(runs, timed)
        when = ", ".join(f"{task} {value:.0f} s" for task, value in seconds.items())
        parts.append(tier_markdown(tier_rows(runs, timed, versus, seconds=seconds, reps=reps),
                                   f"Both tiers at equal wall-clock ({when})"))
        parts.append(task_markdown(runs, timed, versus, "Both tiers at equal wall-clock, task by task", reps=reps,
                                   seconds=seconds))
        parts.append(time_markdown(runs, timed, "Where the time goes: median seconds per run, two runs side by side"))
        if figures is not None:
            parts.append(f"figure: {profile_figure(runs, rows, figures)}")
    if figures is not None and any(rows for _, _, rows in update_sweeps):
        parts.append(f"figure: {sweep_figure(update_sweeps, figures)}")
    return "\n\n".join(parts)


def plot_profiles(ax, runs: list[Run], rows: list[tuple[str, str]], reps: int = 500):
    """Performance profiles (fraction of runs with normalised regret <= tau) with 95% bands on ``ax``, one line per
    ``(tier, label)`` row: solid for the tuned tier, dashed for the paper's, in the method's colour."""
    from .palette import color_of

    taus = np.linspace(0, 2, 81)
    for tier, label in rows:
        chosen = scores(runs, label)
        low, high = aggregate.profile_ci(chosen, taus, reps=reps)
        color = color_of(label)
        ax.plot(taus, aggregate.performance_profile(chosen, taus), color=color,
                ls="-" if tier == "tuned" else "--", label=f"{label} ({tier})")
        ax.fill_between(taus, low, high, color=color, alpha=0.15, linewidth=0)
    ax.set_xlabel("normalised policy regret tau (1 = paper-setting pixel PPO)")
    ax.set_ylabel("fraction of runs with regret <= tau")
    ax.legend(fontsize=7, loc="lower right")
    return ax


def profile_figure(runs: list[Run], rows: list[tuple[str, str]], folder) -> str:
    """``plot_profiles`` saved as ``folder/tiers_profile.png``; returns the path."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.8))
    plot_profiles(ax, runs, rows)
    ax.set_title("Performance profiles, reaching and circling", fontsize=10)
    fig.tight_layout()
    path = Path(folder) / "tiers_profile.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return str(path)


def sweep_figure(update_sweeps, folder) -> str:
    """``plot_sweep`` for each ``(method, grid, rows)`` side by side, saved as ``folder/tiers_sweep.png``."""
    import matplotlib.pyplot as plt

    update_sweeps = [sweep for sweep in update_sweeps if sweep[2]]  # a sweep with no finished runs draws nothing
    fig, axes = plt.subplots(1, max(len(update_sweeps), 1), figsize=(5 * max(len(update_sweeps), 1), 3.6),
                             squeeze=False)
    for ax, (method, grid, rows) in zip(axes[0], update_sweeps):
        plot_sweep(ax, rows, method, complete=len(rows) == len(grid))
    fig.tight_layout()
    path = Path(folder) / "tiers_sweep.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return str(path)
