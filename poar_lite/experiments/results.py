"""Reading ``data/results/``: learning curves, tables of policy regret and return, figures (notebook 09, README).

``python -m poar_lite results`` prints every table as Markdown and writes the figures to ``data/results/figures/``
(the README's table and figure come from this command).

Measures, as in the paper (section 4): the *policy regret* of a run is the area between the scripted expert's mean
return and the run's learning curve (mean return of the episodes finished in each update), integrated over env
steps up to a budget; it is normalised by the mean regret of pixel PPO's seeds over the same budget, so pixel PPO
scores 1 (with its own spread) and below 1 means faster learning. The *final return* is the mean of 10 greedy
evaluation episodes after training.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..metrics import curve_regret, learning_curve
from .palette import EXPERT_COLOR, METHOD_COLORS, color_of

#: the full-length runs: data/results of a clone, or where POAR_LITE_RESULTS points (an install from git or a wheel
#: does not carry them: they are several MB)
RESULTS = Path(os.environ.get("POAR_LITE_RESULTS", Path(__file__).resolve().parents[2] / "data" / "results"))


@dataclass
class Run:
    """One finished run of the grid: ``data/results/<env>/<label>/seed<k>/``."""

    env: str
    label: str
    seed: int
    summary: dict
    steps: np.ndarray
    """(K,) env steps at the end of each update"""
    returns: np.ndarray
    """(K,) mean return of the episodes that ended in that update (NaN: none ended)"""
    folder: Path
    seconds: np.ndarray | None = None
    """(K,) wall-clock seconds of training at the end of each update (as logged: a resumed run's clock goes on)"""

    def curve(self, budget: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The learning curve without NaNs, cut at ``budget`` steps: ``(steps, returns)``."""
        return learning_curve(self.steps, self.returns, budget)

    def regret(self, budget: int | None = None) -> float:
        """Policy regret of this run's curve up to ``budget`` steps (NaN with fewer than two points)."""
        return curve_regret(self.steps, self.returns, self.summary["expert_return"], budget)

    def regret_in_time(self, seconds: float) -> float:
        """Policy regret over the first ``seconds`` of wall-clock training, integrated over seconds instead of
        steps: a method whose updates cost more sees fewer steps in the same time. A run that ended sooner is
        charged its last logged return's gap for the time left, as if its final policy had gone on collecting; the
        time before its first logged update is charged that update's gap (a costlier update logs its first return
        later); a longer run's curve is interpolated at ``seconds``. So every run is scored over ``[0, seconds]``."""
        if self.seconds is None or not np.isfinite(self.seconds).all():
            raise ValueError(f"{self.folder}: metrics.csv has no time_s (or a blank one), so this run cannot be "
                             "scored at equal wall-clock")
        times, returns = learning_curve(self.seconds, self.returns)
        if not len(times):
            return float("nan")
        at_window_end = returns[-1] if times[-1] <= seconds else np.interp(seconds, times, returns)
        inside = times < seconds
        times = np.concatenate([[0.0], times[inside], [seconds]])
        returns = np.concatenate([[returns[0]], returns[inside], [at_window_end]])
        return curve_regret(times, returns, self.summary["expert_return"], seconds)


def load_runs(root: str | Path = RESULTS) -> list[Run]:
    """Every finished run under ``root`` (those with a ``summary.json``), sorted by env, label, seed."""
    if not Path(root).is_dir():
        raise FileNotFoundError(
            f"no results folder at {root}: the stored runs come with a clone of the repository (git clone, then "
            f"POAR_LITE_RESULTS=<clone>/data/results if poar_lite is installed elsewhere), or "
            f"`python -m poar_lite grid --out {root}` trains them")
    runs = []
    for summary_path in sorted(Path(root).glob("*/*/seed*/summary.json")):
        folder = summary_path.parent
        with open(folder / "metrics.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        runs.append(Run(env=folder.parent.parent.name, label=folder.parent.name, seed=int(folder.name[4:]),
                        summary=json.loads(summary_path.read_text()),
                        steps=np.array([float(r["global_step"]) for r in rows]),
                        returns=np.array([float(r["charts/episodic_return"]) for r in rows]), folder=folder,
                        seconds=np.array([float(r.get("time_s") or "nan") for r in rows])))
    return runs


def select(runs: list[Run], env: str, label: str) -> list[Run]:
    """The runs of ``label`` on ``env``."""
    return [run for run in runs if run.env == env and run.label == label]


def by_label(runs: list[Run], env: str, labels: list[str]):
    """``(label, its runs on env)`` for each of ``labels`` that has any, in the order given."""
    for label in labels:
        chosen = select(runs, env, label)
        if chosen:
            yield label, chosen


def table(runs: list[Run], env: str, labels: list[str], budget: int | None = None,
          reference: str = "ppo-pixels", reps: int = 2000) -> list[dict]:
    """One row per label present: its seeds; its regrets normalised by the mean of ``reference``'s, as their
    interquartile mean with a 95% bootstrap interval over seeds, and P(a run of it has lower regret than one of
    ``reference``) with its interval (``poar_lite.aggregate``; NaN on the reference's own row); the final greedy
    return's IQM and interval; the GTC of s. A spread over 3 seeds says little: the intervals say how little.

    ``budget``: integrate regret up to this many steps (default: each run's full length; give it when the runs
    compared have different lengths).
    """
    from .. import aggregate

    ref = np.array([run.regret(budget) for run in select(runs, env, reference)])
    ref_mean = float(np.mean(ref)) if len(ref) else math.nan
    rows = []
    for label, chosen in by_label(runs, env, labels):
        regrets = np.array([run.regret(budget) for run in chosen]) / ref_mean
        finals = np.array([run.summary["eval_return_mean"] for run in chosen])
        gtc = [run.summary["gtc_state"] for run in chosen if "gtc_state" in run.summary]
        row = {"label": label, "seeds": len(chosen), "regrets": regrets, "versus": reference,
               "versus_seeds": len(ref), "regret": aggregate.iqm({env: regrets}),
               "regret_ci": aggregate.stratified_bootstrap_ci({env: regrets}, reps=reps),
               "p_better": math.nan, "p_ci": (math.nan, math.nan), "final": aggregate.iqm({env: finals}),
               "final_ci": aggregate.stratified_bootstrap_ci({env: finals}, reps=reps),
               "gtc": float(np.mean(gtc)) if gtc else math.nan,
               "steps": int(budget or max(run.summary["steps"] for run in chosen))}
        if label != reference and len(ref):
            peer = {env: ref / ref_mean}
            row["p_better"] = aggregate.probability_of_improvement({env: regrets}, peer)
            row["p_ci"] = aggregate.improvement_ci({env: regrets}, peer, reps=reps)
        rows.append(row)
    return rows


def interval(value: float, ci: tuple, digits: int = 3) -> str:
    """An estimate with its interval as the course prints it: ``0.753 [0.671, 0.799]``."""
    return f"{value:.{digits}f} [{ci[0]:.{digits}f}, {ci[1]:.{digits}f}]"


#: below this many seeds on either side a verdict is starred: a bootstrap over 3 runs has only 10 distinct resamples,
#: so its interval is too narrow (an exact test of 3 runs against 3 cannot reach p < 0.05 at all)
FEW_SEEDS = 5


def verdict(row: dict) -> str:
    """What a row's P(lower regret than its reference) supports: "lower" or "higher" where its 95% interval excludes
    one half, else "not told apart" ("-" on the reference's own row); starred below ``FEW_SEEDS`` seeds a side."""
    low, high = row["p_ci"]
    if math.isnan(low):
        return "-"
    word = "lower" if low > 0.5 else "higher" if high < 0.5 else "not told apart"
    return word + ("*" if min(row["seeds"], row["versus_seeds"]) < FEW_SEEDS else "")


def markdown(rows: list[dict], title: str = "") -> str:
    """A table as Markdown: IQM [95% CI] of regret and final return, P(lower regret than the reference) [95% CI]
    and what it supports (``verdict``)."""
    versus = rows[0]["versus"] if rows else "ppo-pixels"
    lines = [f"**{title}**", ""] if title else []
    lines += [f"| method | seeds | regret / {versus}: IQM [95% CI] | P(lower than {versus}) [95% CI] | verdict | "
              "final greedy return: IQM [95% CI] | GTC of s |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        gtc = "" if math.isnan(r["gtc"]) else f"{r['gtc']:.2f}"
        p = "-" if math.isnan(r["p_better"]) else interval(r["p_better"], r["p_ci"], 2)
        lines.append(f"| {r['label']} | {r['seeds']} | {interval(r['regret'], r['regret_ci'])} | {p} | {verdict(r)} | "
                     f"{interval(r['final'], r['final_ci'], 1)} | {gtc} |")
    return "\n".join(lines + few_seeds_note(verdict(r) for r in rows))


def few_seeds_note(verdicts) -> list[str]:
    """The footnote a table needs when one of its ``verdicts`` is starred (fewer than ``FEW_SEEDS`` seeds a side)."""
    if not any(v.endswith("*") for v in verdicts):
        return []
    return ["", f"\\* fewer than {FEW_SEEDS} seeds on a side: a hint, not a finding (the interval over so few runs is "
                "too narrow)"]


def mean_curve(runs: list[Run], grid_points: int = 100, window: int = 5, budget: int | None = None):
    """Mean and std over seeds of the smoothed curves, on a common step grid: ``(steps, mean, std)``."""
    from .plots import smooth

    top = min(run.steps.max() for run in runs) if budget is None else budget
    grid = np.linspace(min(run.steps.min() for run in runs), top, grid_points)
    curves = []
    for run in runs:
        values = smooth(run.returns, window)
        keep = ~np.isnan(values)
        curves.append(np.interp(grid, run.steps[keep], values[keep]))
    curves = np.array(curves)
    return grid, curves.mean(0), curves.std(0)


def plot_curves(ax, runs: list[Run], env: str, labels: list[str], budget: int | None = None, title: str = ""):
    """Mean learning curves with a one-std band per label on ``ax``; the expert's return dashed."""
    target = None
    for label, chosen in by_label(runs, env, labels):
        steps, mean, std = mean_curve(chosen, budget=budget)
        variant = label not in METHOD_COLORS  # a variant takes its method's colour, dashed
        line, = ax.plot(steps, mean, color=color_of(label), ls="--" if variant else "-",
                        label=f"{label} ({len(chosen)})")
        ax.fill_between(steps, mean - std, mean + std, color=line.get_color(), alpha=0.2, linewidth=0)
        target = chosen[0].summary["expert_return"]
    if target is not None:
        ax.axhline(target, ls=":", color=EXPERT_COLOR, lw=1, label="scripted expert")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("episode return")
    ax.set_title(title or env, fontsize=10)
    if ax.lines:
        ax.legend(fontsize=7, loc="lower right")
    return ax


TABLE1_LABELS = ["ppo-pixels", "ppo-gt", "decoupled-split", "decoupled-combined", "poar-split", "poar-combined"]
#: Table 1's other baselines, from Stable-Baselines3 (``baselines.py``); apart, so that A2C's circling returns
#: (about -24000) do not squash the other curves' axis
SB3_LABELS = ["a2c-pixels", "ppo-lstm-pixels"]
#: Table 1's methods and the variants that explain it: POAR with a constant lr2, with and without domain resemblance,
#: with the reward prior weighted 20, and with alpha = 1
SUMMARY_LABELS = TABLE1_LABELS + ["poar-split_srl=constant", "poar-split_domain_srl=constant",
                                   "poar-split_r20_srl=constant", "poar-split_alpha=1_srl=constant",
                                   "poar-split_alpha=1"] + SB3_LABELS

#: the arm's runs: both PPOs over 300k steps, the POAR variants over 100k (``paper.arm``)
ARM_LABELS = ["ppo-pixels", "ppo-gt", "poar-split", "poar-split_domain", "poar-split_srl=constant",
              "poar-split_domain_srl=constant"]
ARM_COMPARISON_STEPS = 100_000


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m poar_lite results", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", default=str(RESULTS), help="the results folder")
    parser.add_argument("--figures", default=None, help="where to write figures (default: <root>/figures)")
    args = parser.parse_args(argv)
    runs = load_runs(args.root)
    print(f"{len(runs)} finished runs in {args.root}\n")
    names = {"MobileRobot-fixed": "MobileRobot-fixed", "OmniRobotCircle": "OmniRobotCircle",
             "MobileRobot": "MobileRobot, random target", "MobileRobot-1M": "MobileRobot, random target"}
    for env, name in names.items():
        rows = table(runs, env, SUMMARY_LABELS)
        if rows:
            print(markdown(rows, f"{name}, {rows[0]['steps']:,} steps") + "\n")
    rows = table(runs, "ArmButton", ARM_LABELS, budget=ARM_COMPARISON_STEPS)
    if rows:
        print(markdown(rows, f"ArmButton: regret over the first {ARM_COMPARISON_STEPS:,} steps (final return: "
                             "after each run's own length)") + "\n")
        print(markdown(table(runs, "ArmButton", ARM_LABELS[:2]), "ArmButton, the two PPOs over 300,000 steps") + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .tiers import report

    figures = Path(args.figures or Path(args.root) / "figures")
    figures.mkdir(parents=True, exist_ok=True)
    tiers = report(runs, figures, root=args.root)
    if tiers:
        print(tiers + "\n")
    envs = [env for env in ("MobileRobot-fixed", "OmniRobotCircle") if any(run.env == env for run in runs)]
    if envs:
        fig, axes = plt.subplots(1, len(envs), figsize=(6 * len(envs), 3.8), squeeze=False)
        for ax, env in zip(axes[0], envs):
            plot_curves(ax, runs, env, TABLE1_LABELS + ["poar-split_srl=constant"])
        fig.tight_layout()
        fig.savefig(figures / "table1_curves.png", dpi=90)
        print(f"figure: {figures / 'table1_curves.png'}")
    return 0
