"""Statistics over seeds and tasks that hold at 10 seeds (Agarwal et al. 2021, "Deep RL at the edge of the
statistical precipice"; their rliable library is archived, so these are numpy versions, tested against scipy.stats).

Scores here are *normalised policy regrets*, one per run, grouped by task: ``{"MobileRobot-fixed": (n,) array, ...}``.
Lower regret is better, the opposite of rliable's convention, and every function below says which way it reads.

* ``iqm``: the interquartile mean, the mean of the middle 50% of all runs pooled over tasks. Less swayed by one
  lucky or broken seed than the mean, far less noisy than the median.
* ``stratified_bootstrap_ci``: a 95% interval of any such aggregate, resampling runs with replacement *within* each
  task (so that every resample keeps each task's share), percentile method.
* ``probability_of_improvement``: P(X < Y), the chance that a run of X has lower regret than a run of Y on the same
  task (ties count one half), averaged over tasks; 0.5 means the two are not told apart. With
  ``improvement_ci``'s interval: a claim "X learns faster than Y" stands only where the interval excludes 0.5.
* ``performance_profile``: for each threshold tau, the fraction of runs with regret <= tau (each task weighted
  equally); a curve above another's is better everywhere.
"""
from __future__ import annotations

from typing import Callable, Mapping

import numpy as np

Scores = Mapping[str, np.ndarray]


def _checked(scores: Scores, name: str = "scores") -> dict[str, np.ndarray]:
    if not scores:
        raise ValueError(f"{name} is empty: give {{task: array of per-run scores}}")
    out = {}
    for task, values in scores.items():
        values = np.asarray(values, dtype=np.float64)
        if values.ndim != 1 or len(values) == 0:
            raise ValueError(f"{name}[{task!r}] must be a non-empty 1-D array of per-run scores, got shape "
                             f"{values.shape}")
        if not np.all(np.isfinite(values)):
            raise ValueError(f"{name}[{task!r}] holds NaN or inf")
        out[task] = values
    return out


def iqm(scores: Scores) -> float:
    """Interquartile mean of every run's score, pooled over tasks (scipy's 25% trimmed mean)."""
    return _trimmed_mean(np.concatenate(list(_checked(scores).values())))


def _trimmed_mean(values: np.ndarray) -> float:
    """``scipy.stats.trim_mean(values, 0.25)`` of a 1-D float64 array by the same partition and mean, so the same
    number, without scipy's checks on every call (they took most of the 2000 resamples of an interval)."""
    cut = int(0.25 * len(values))
    return float(np.partition(values, (cut, len(values) - cut - 1))[cut:len(values) - cut].mean())


def stratified_bootstrap_ci(scores: Scores, statistic: Callable[[Scores], float] = iqm, reps: int = 2000,
                            confidence: float = 0.95, seed: int = 0) -> tuple[float, float]:
    """``(low, high)``: the percentile interval of ``statistic`` over ``reps`` resamples, each task's runs drawn
    with replacement from that task's own runs."""
    scores = _checked(scores)
    rng = np.random.default_rng(seed)
    draws = [statistic({task: values[rng.integers(0, len(values), len(values))] for task, values in scores.items()})
             for _ in range(reps)]
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(draws, [tail, 100 - tail])
    return float(low), float(high)


def _task_probability(x: np.ndarray, y: np.ndarray) -> float:
    """P(a run of x < a run of y) on one task, ties one half, over all n m pairs (the Mann-Whitney U of (y, x) over
    n m, counted pair by pair: scipy's ``mannwhitneyu`` gives the same number far more slowly, and the bootstrap
    calls this 2000 times a task)."""
    below, tied = x[:, None] < y[None, :], x[:, None] == y[None, :]
    return float((below.sum() + 0.5 * tied.sum()) / (len(x) * len(y)))


def probability_of_improvement(x: Scores, y: Scores) -> float:
    """P(X < Y): how often a run of X has lower regret than a run of Y on the same task, averaged over the tasks
    both have."""
    x, y = _checked(x, "x"), _checked(y, "y")
    tasks = _common_tasks(x, y)
    return float(np.mean([_task_probability(x[task], y[task]) for task in tasks]))


def improvement_ci(x: Scores, y: Scores, reps: int = 2000, confidence: float = 0.95,
                   seed: int = 0) -> tuple[float, float]:
    """Percentile interval of ``probability_of_improvement(x, y)``, X's and Y's runs resampled independently
    within each task."""
    x, y = _checked(x, "x"), _checked(y, "y")
    tasks = _common_tasks(x, y)
    rng = np.random.default_rng(seed)

    def resample(values):
        return values[rng.integers(0, len(values), len(values))]

    draws = [np.mean([_task_probability(resample(x[t]), resample(y[t])) for t in tasks]) for _ in range(reps)]
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(draws, [tail, 100 - tail])
    return float(low), float(high)


def _common_tasks(x: dict, y: dict) -> list[str]:
    tasks = [task for task in x if task in y]
    if not tasks:
        raise ValueError(f"x and y share no task: x has {sorted(x)}, y has {sorted(y)}")
    return tasks


def performance_profile(scores: Scores, taus) -> np.ndarray:
    """``(len(taus),)``: for each tau the fraction of runs with regret <= tau, the mean over tasks of each task's
    fraction."""
    scores, taus = _checked(scores), np.asarray(taus, dtype=np.float64)
    return np.mean([(values[None, :] <= taus[:, None]).mean(1) for values in scores.values()], axis=0)


def profile_ci(scores: Scores, taus, reps: int = 2000, confidence: float = 0.95,
               seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Pointwise stratified-bootstrap interval of ``performance_profile``: ``(low, high)``, each ``(len(taus),)``."""
    scores = _checked(scores)
    rng = np.random.default_rng(seed)
    draws = np.array([performance_profile(
        {task: values[rng.integers(0, len(values), len(values))] for task, values in scores.items()}, taus)
        for _ in range(reps)])
    tail = 100 * (1 - confidence) / 2
    return np.percentile(draws, tail, axis=0), np.percentile(draws, 100 - tail, axis=0)
