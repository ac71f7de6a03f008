"""One training run in a run folder: the ``python -m poar_lite train`` command.

A run folder holds ``config.json`` (method, env, every config field), ``metrics.csv`` (one row per PPO update),
``checkpoint.pt`` (everything needed to resume, no pickles), ``learning_curve.png`` and ``summary.json`` (final
evaluation, expert return, policy regret). Running the same command again on a finished run does nothing; on a
run that was cut off it resumes from the checkpoint.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from ..common.checkpoints import plain
from ..envs.experts import expert_return
from ..metrics import curve_regret
from .methods import METHODS, make_model, method_config


def run_folder(root: str | Path, env_id: str, method: str, seed: int) -> Path:
    return Path(root) / env_id.split("/")[-1] / method / f"seed{seed}"


def train(env_id: str, method: str, steps: int, seed: int = 0, run_dir: str | Path | None = None,
          progress_bar: bool = True, eval_episodes: int = 10, capture_video: bool = False, **overrides) -> dict:
    """Train (or resume, or skip if finished) one run; returns its summary. ``capture_video``: also save the first
    greedy evaluation episode as ``greedy_episode.gif`` in the run folder."""
    if method not in METHODS:
        raise ValueError(f"method={method!r} is unknown; choose one of {list(METHODS)}")
    run_dir = Path(run_dir) if run_dir is not None else run_folder("runs", env_id, method, seed)
    summary_path, checkpoint = run_dir / "summary.json", run_dir / "checkpoint.pt"
    if summary_path.is_file():
        summary = json.loads(summary_path.read_text())
        if summary.get("steps") == steps:
            print(f"{run_dir}: already finished ({steps} steps); delete it to train again")
            return summary
    cls = METHODS[method][0]
    if checkpoint.is_file():
        model = cls.load(checkpoint, run_dir=run_dir, device=overrides.get("device"))
        asked = plain(dataclasses.asdict(method_config(method, seed=seed, **overrides)))
        changed = sorted(k for k, v in plain(dataclasses.asdict(model.config)).items()
                         if k not in ("device", "checkpoint_every") and asked.get(k) != v)
        if changed:
            raise ValueError(f"{run_dir} holds a run cut off with other values of {changed}; it resumes only as "
                             f"it was set (give the same ones), or delete the folder to start again")
        print(f"{run_dir}: resuming at step {model.global_step}")
    else:
        model = make_model(method, env_id, run_dir=run_dir, seed=seed, **overrides)
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "config.json").write_text(json.dumps(
            {"env_id": env_id, "method": method, "steps": steps, "algorithm": model.algorithm,
             "config": plain(model.config.__dict__)}, indent=2))
    graph = _state_graph(model, run_dir, steps)
    model.learn(steps, progress_bar=progress_bar, callback=graph)
    if capture_video:  # evaluate's first episode, drawn while it is played; then the rest as evaluate plays them
        from .video import record_episode

        first, _ = record_episode(model, run_dir / "greedy_episode.gif")
        rest = model.evaluate(eval_episodes - 1, seed=1_000_001) if eval_episodes > 1 else np.zeros(0)
        returns = np.concatenate([[first], rest])
    else:
        returns = model.evaluate(eval_episodes)
    target = expert_return(env_id, {k: v for k, v in model.config.env_kwargs.items() if k != "obs_mode"})
    history_steps = [row["global_step"] for row in model.history]
    curve = [row["charts/episodic_return"] for row in model.history]
    summary = {"env_id": env_id, "method": method, "seed": seed, "steps": steps,
               "eval_return_mean": float(returns.mean()), "eval_return_std": float(returns.std()),
               "expert_return": target, "policy_regret": curve_regret(history_steps, curve, target),
               "wall_time_s": model.elapsed_s(), **state_quality(model)}
    _save_curve(model.history, run_dir / "learning_curve.png", f"{method} seed {seed}", target)
    summary_path.write_text(json.dumps(summary, indent=2))
    print(f"{run_dir}: eval return {summary['eval_return_mean']:.1f} +- {summary['eval_return_std']:.1f} "
          f"(expert {target:.1f})")
    return summary


def _state_graph(model, run_dir: Path, steps: int):
    """For pixel runs: a StateGraph callback taking ~10 snapshots over the run (3-D PCA), each saved at once to
    ``state_graph.npz`` (so a resumed run keeps the earlier ones), PNGs and ``evolution.gif`` in ``state_graph/``."""
    if not model.pixels or not getattr(model, "supports_state_graph", True):
        return None
    from ..state_graph import StateGraph, load_snapshots

    n_updates = -(-steps // model.config.batch_size)
    graph = StateGraph(every=max(1, n_updates // 10), dims=3, display=False, run_dir=run_dir)
    path = run_dir / "state_graph.npz"
    if path.is_file():
        graph.snapshots = [snap for snap in load_snapshots(path) if snap["update"] <= model.update]

    def callback(m):
        count = len(graph.snapshots)
        graph(m)
        if len(graph.snapshots) > count:
            graph.save_snapshots(path)

    return callback


def state_quality(model) -> dict:
    """GTC of the learned state (and of its domain slice, if any) against the robot's true position, on the frames
    of the last rollout (or a fresh one for a model loaded finished); {} for ground-truth runs."""
    if not model.pixels or not getattr(model, "supports_state_graph", True):
        return {}
    from ..metrics import ground_truth_correlation
    from ..state_graph import encode, robot_slice, rollout_frames

    rollout = model.last_rollout or model.collect_rollout()
    obs, _, gt = rollout_frames(rollout, max_points=2048)
    if gt is None:
        return {}
    states, robot = encode(model, obs), gt[:, robot_slice(model)]
    out = {"gtc_state": ground_truth_correlation(states, robot)[0]}
    srl = getattr(model, "srl", None)
    if srl is not None and "domain" in srl.layout:
        out["gtc_domain"] = ground_truth_correlation(states[:, srl.layout.slices["domain"]], robot)[0]
    return out


def _save_curve(history, path: Path, label: str, target: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import plot_learning_curve

    fig, ax = plt.subplots(figsize=(6, 3.5))
    plot_learning_curve(ax, history, label, target)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
