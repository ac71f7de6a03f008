"""How one run compares with the stored runs of ``data/results/``: ``python -m poar_lite train ... --compare``.

The stored runs compared are those on the same environment (the same env id and arguments) and budget: pixel PPO
(the reference the paper normalises policy regret by) and the stored runs whose config is this run's but for the
seed. Regret is normalised by the stored pixel PPO runs' mean regret, as in ``python -m poar_lite results``.
On the tuned tier's tasks and budget (notebook 09) a second block sets the run beside pixel PPO at the paper's
update and both PPOs tuned, seeds 0-9: the interquartile mean of their regret with its 95% bootstrap interval.
"""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from .. import aggregate
from ..common.checkpoints import plain
from ..schedules import SCHEDULE_ALIASES
from .methods import METHODS, method_config
from .results import RESULTS, load_runs, select
from .spec import ENVS
from .sweep import SWEEP_ENVS, SWEEP_STEPS, TUNED, TUNED_SEEDS, update_label
from .tiers import REFERENCE, describe_update, normalised_regrets

#: config fields that say how a run was carried out, not what it is
NOT_COMPARED = ("seed", "checkpoint_every", "device")


def _setting(config: dict) -> dict:
    setting = {k: v for k, v in config.items() if k not in NOT_COMPARED}
    if "srl_schedule" in setting:  # stored runs may spell the original schedule the old way
        setting["srl_schedule"] = SCHEDULE_ALIASES.get(setting["srl_schedule"], setting["srl_schedule"])
    return setting


def _setting_of(folder: Path) -> dict | None:
    """A run folder's setting; fields added to the configs since it ran take their defaults."""
    path = folder / "config.json"
    if not path.is_file():
        return None
    stored = json.loads(path.read_text())
    if stored.get("method") not in METHODS:
        return None
    defaults = plain(dataclasses.asdict(method_config(stored["method"])))
    return _setting({**defaults, **stored["config"]})


def comparison(run_dir: str | Path, root: str | Path = RESULTS) -> str:
    """A few lines: this run's regret / pixel PPO's and greedy return, beside the stored runs of the same setting
    and of pixel PPO on the same env and budget (the IQM over their seeds with its 95% bootstrap interval)."""
    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    config = json.loads((run_dir / "config.json").read_text())["config"]
    env_kwargs = {k: v for k, v in config["env_kwargs"].items() if k != "obs_mode"}
    runs = load_runs(root)
    folders = [name for name, (env_id, kwargs) in ENVS.items() if env_id == summary["env_id"] and kwargs == env_kwargs
               and any(r.summary["steps"] == summary["steps"] for r in select(runs, name, "ppo-pixels"))]
    if not folders:
        return (f"No stored pixel PPO runs of {summary['env_id']} {env_kwargs} over {summary['steps']:,} steps in "
                f"{root} to compare with (python -m poar_lite grid makes them).")
    env, budget = folders[0], summary["steps"]
    reference = [r for r in select(runs, env, "ppo-pixels") if r.summary["steps"] == budget]
    scale = float(np.mean([r.regret(budget) for r in reference]))
    this = _setting_of(run_dir)
    same = [] if this is None else [r for r in runs if r.env == env and r.summary["steps"] == budget
                                    and _setting_of(r.folder) == this]

    def row(name: str, regrets, greedy) -> str:
        regrets, greedy = np.asarray(regrets, float) / scale, np.asarray(greedy, float)
        def spread(x, digits):
            if len(x) == 1:
                return f"{x[0]:6.{digits}f}"
            low, high = aggregate.stratified_bootstrap_ci({env: x})
            return f"{aggregate.iqm({env: x}):6.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"

        return f"  {name:52s} regret / pixel PPO {spread(regrets, 2)}   greedy return {spread(greedy, 1)}"

    own = summary["policy_regret"]  # over the run's whole curve, which is the budget
    where = Path(root).resolve() / env
    shown = where.relative_to(Path.cwd()) if where.is_relative_to(Path.cwd()) else where
    lines = [f"Compared with the stored runs in {shown} ({budget:,} steps; the scripted expert's return "
             f"{summary['expert_return']:.1f}):",
             row(f"this run ({summary['method']}, seed {summary['seed']})", [own], [summary["eval_return_mean"]])]
    if same:
        lines.append(row(f"{same[0].label}, the same setting ({len(same)} seeds)", [r.regret(budget) for r in same],
                         [r.summary["eval_return_mean"] for r in same]))
    lines.append(row(f"ppo-pixels ({len(reference)} seeds)", [r.regret(budget) for r in reference],
                     [r.summary["eval_return_mean"] for r in reference]))
    if math.isnan(own):
        lines.append("  (this run's curve has fewer than two points: no regret)")
    if env in SWEEP_ENVS and budget == SWEEP_STEPS:
        lines += tier_lines(runs, env, own)
    return "\n".join(lines)


def tier_lines(runs, env: str, own: float) -> list[str]:
    """This run's regret ``own`` (over its whole curve) beside the headline PPO rows of both tiers on ``env`` (seeds
    0-9), each normalised by the mean regret of pixel PPO at the paper's update on those seeds; no lines where those
    runs are not stored."""
    # every run over its whole curve, as notebook 09's tables score them (a 100k-step run logs up to 100,352)
    paper = [r.regret() for r in select(runs, env, REFERENCE) if r.seed in TUNED_SEEDS]
    if not paper:
        return []
    rows = [("pixel PPO, the paper's update", REFERENCE)]
    rows += [(f"{name}, tuned ({describe_update(TUNED[method])})", update_label(method, *TUNED[method]))
             for method, name in (("ppo-pixels", "pixel PPO"), ("ppo-gt", "ground-truth PPO")) if method in TUNED]
    lines = ["Beside notebook 09's two tiers (regret / paper-update pixel PPO's, seeds 0-9; IQM [95% CI]):",
             f"  {'this run':52s} {own / float(np.mean(paper)):6.3f}"]
    for name, label in rows:
        values = normalised_regrets(runs, env, label)
        if len(values):
            low, high = aggregate.stratified_bootstrap_ci({env: values})
            lines.append(f"  {name + f' ({len(values)} seeds)':52s} {aggregate.iqm({env: values}):6.3f} "
                         f"[{low:.3f}, {high:.3f}]")
    return lines
