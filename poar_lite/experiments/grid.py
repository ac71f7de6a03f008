"""The experiment runner: a grid of (env, method, config, seed) runs, in parallel processes, into ``data/results/``.

``python -m poar_lite grid --experiment table1 --jobs 2`` trains every run of the experiment that has no result yet.
Each run trains in its own folder under ``runs/grid/`` (checkpoints live there, so a run cut off by Ctrl-C or a crash
resumes where it stopped), and once finished its small files are copied to
``data/results/<env>/<label>/seed<k>/`` (keyed by what the run is, see ``spec.py``):

* ``metrics.csv``: one row per PPO update (the learning curve and every loss);
* ``summary.json``: final greedy evaluation, the expert's return, the policy regret, wall time;
* ``config.json``: every config field of the run;
* ``state_graph.npz``: ~10 snapshots of the learned states over training, PCA to 3-D (pixel runs);
* ``provenance.json``: the exact command that reproduces this run alone, the grid command, the git commit, package
  versions, the date, the machine and the wall time.

Runs go through joblib, one process per run and one torch thread each: the networks are too small for threads to
share one run's work well, so the cores serve more when each trains its own run (the benchmarks page has the
figures). A larger sweep can use another joblib backend (dask, ray) unchanged.
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime as dt
import json
import os
import platform
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from .cluster import BACKENDS, parallel_backend
from .paper import EXPERIMENTS, EXTRA_EXPERIMENTS
from .spec import ENVS, RunSpec
from .sweep import SWEEP_EXPERIMENTS

RESULT_FILES = ("metrics.csv", "summary.json", "config.json", "state_graph.npz")


@dataclass
class Grid:
    """Where a grid writes: finished results under ``out``, working folders (checkpoints) under ``runs``."""

    out: Path = Path("data/results")
    runs: Path = Path("runs/grid")
    threads: int = 1
    command: str = field(default_factory=lambda: shlex.join([Path(sys.executable).name, "-m", "poar_lite", *sys.argv[1:]]))

    def result_dir(self, spec: RunSpec) -> Path:
        return self.out / spec.key

    def is_done(self, spec: RunSpec) -> bool:
        summary = self.result_dir(spec) / "summary.json"
        return summary.is_file() and json.loads(summary.read_text()).get("steps") == spec.steps

    def run(self, spec: RunSpec) -> dict:
        """Train one run (resuming its checkpoint if there is one) and publish its results; returns its summary."""
        import torch

        from .runs import train

        torch.set_num_threads(self.threads)
        start = time.perf_counter()
        summary = train(spec.env_id, spec.method, spec.steps, seed=spec.seed, run_dir=self.runs / spec.key,
                        progress_bar=False, eval_episodes=spec.eval_episodes, **spec.overrides)
        target = self.result_dir(spec)
        target.mkdir(parents=True, exist_ok=True)
        for name in RESULT_FILES:
            if (self.runs / spec.key / name).is_file():  # ground-truth runs have no state graph
                shutil.copyfile(self.runs / spec.key / name, target / name)
        (target / "provenance.json").write_text(json.dumps(self.provenance(spec, time.perf_counter() - start), indent=2))
        return summary

    def measured_cost(self, spec: RunSpec) -> float | None:
        """The median wall time of the finished runs of this setting (its folder's seeds, this one's too if it has
        finished, at the same steps), in seconds, or None if none has: a better guide than ``spec.cost`` once one
        has. A resumed run's ``wall_time_s`` counts only its last session."""
        times = []
        for provenance in sorted(self.result_dir(spec).parent.glob("seed*/provenance.json")):
            summary = json.loads((provenance.parent / "summary.json").read_text())
            if summary.get("steps") == spec.steps:
                times.append(json.loads(provenance.read_text()).get("wall_time_s"))
        times = [t for t in times if t]
        return float(statistics.median(times)) if times else None

    def load_factor(self, spec: RunSpec) -> float | None:
        """How many times its ``RunSpec.cost`` a run like ``spec`` took: the median of measured over estimated wall
        time of the finished runs under ``out`` of its method family at its update (epochs x minibatches), else at
        any update, or None if none has finished. The estimate assumes a core to itself and an update that costs
        what pixel PPO's does; the grid's runs share their cores, and the SRL methods' updates cost more."""
        ratios = {True: [], False: []}  # at spec's update, at another
        for provenance in self.out.glob("*/*/seed*/provenance.json"):
            wall_time_s = json.loads(provenance.read_text()).get("wall_time_s")
            run = json.loads((provenance.parent / "config.json").read_text())
            update = {name: run["config"][name] for name in ("n_epochs", "n_minibatches") if name in run["config"]}
            like = RunSpec(provenance.parents[2].name, run["method"], 0, run["steps"],
                           config=tuple(sorted(update.items())))
            if wall_time_s and like.family == spec.family:
                ratios[like.intensity_factor == spec.intensity_factor].append(wall_time_s / like.cost)
        chosen = ratios[True] or ratios[False]
        return float(statistics.median(chosen)) if chosen else None

    def provenance(self, spec: RunSpec, wall_time_s: float) -> dict:
        return {"run_command": spec.command(), "grid_command": self.command,
                "git_commit": _git("rev-parse", "HEAD"), "git_dirty": bool(_git("status", "--porcelain", "--", "poar_lite", "envs")),
                "date_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
                "machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                            "cpu_count": os.cpu_count(), "torch_threads": self.threads},
                "versions": _versions(), "wall_time_s": round(wall_time_s, 1),
                "note": "wall time of this session's part of the run; a resumed run's earlier parts are not included"}


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).resolve().parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": platform.python_version()}
    for name in ("poar_lite", "torch", "gymnasium", "pymunk", "mujoco", "numpy", "scikit-learn"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = None
    return out


def _run_in_worker(grid: Grid, spec: RunSpec) -> tuple[RunSpec, dict | None, str | None]:
    try:
        return spec, grid.run(spec), None
    except Exception as err:  # one failed run must not take the grid down; it is reported at the end
        return spec, None, f"{type(err).__name__}: {err}"


@contextmanager
def stop_on_sigterm():
    """Within it, ``kill`` (SIGTERM) stops the grid as Ctrl-C does. Why: joblib stops its worker processes when the
    grid is interrupted, but not when the grid is killed; they would then train on, orphaned, and collide with the
    next grid's runs in the same folders. (A run resumes from its last checkpoint either way.)"""
    if threading.current_thread() is not threading.main_thread():  # only the main thread may set handlers
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run_grid(specs: list[RunSpec], grid: Grid, jobs: int = 2, progress_bar: bool = True, backend: str = "local",
             address: str | None = None) -> list[tuple]:
    """Train every spec without a finished result, ``jobs`` at a time (``cluster.py``: on local processes or a Dask
    cluster); returns ``(spec, summary, error)`` rows."""
    from joblib import Parallel, delayed
    from tqdm import tqdm  # text, not a widget: it shows in every front end and in the book

    pending = [spec for spec in specs if not grid.is_done(spec)]
    print(f"{len(specs)} runs, {len(specs) - len(pending)} already finished, {len(pending)} to train ({jobs} at a time)")
    if not pending:
        return []
    # longest first, so the last minutes are not one long run on one core
    pending.sort(key=lambda s: -s.cost)
    # absolute folders: a worker process need not share this one's working folder
    grid = dataclasses.replace(grid, out=grid.out.resolve(), runs=grid.runs.resolve())
    rows = []
    with stop_on_sigterm(), parallel_backend(backend, jobs, address) as options, \
            tqdm(total=len(pending), desc="grid", unit="run", disable=not progress_bar) as bar:
        jobs_iter = Parallel(**options)(delayed(_run_in_worker)(grid, spec) for spec in pending)
        for spec, summary, error in jobs_iter:
            rows.append((spec, summary, error))
            bar.update()
            if error:
                bar.write(f"FAILED {spec.key}: {error}")
            else:
                bar.write(f"{spec.key}: eval {summary['eval_return_mean']:.1f} (expert {summary['expert_return']:.1f}), "
                          f"{summary['wall_time_s']:.0f} s")
    failed = [row for row in rows if row[2]]
    if failed:
        print(f"{len(failed)} runs failed; run the same command again to retry them")
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m poar_lite grid", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiment", action="append", choices=list(EXPERIMENTS) + list(EXTRA_EXPERIMENTS) + list(SWEEP_EXPERIMENTS),
                        help=f"experiment to run (repeatable); default: {' '.join(EXPERIMENTS)}")
    parser.add_argument("--env", action="append", choices=list(ENVS), help="only runs on this env (repeatable)")
    parser.add_argument("--method", action="append", help="only runs of this method (repeatable)")
    parser.add_argument("--label", action="append", help="only runs with this label, e.g. poar-split_srl=constant")
    parser.add_argument("--seeds", type=int, nargs="+", help="seeds (default: the experiment's, 0 1 2)")
    parser.add_argument("--jobs", type=int, default=2, help="runs in parallel (processes)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads per run")
    parser.add_argument("--out", default="data/results", help="where finished runs' files go")
    parser.add_argument("--runs", default="runs/grid", help="working folders with checkpoints")
    parser.add_argument("--list", action="store_true", help="print the runs and their state, train nothing")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local processes, or a Dask cluster (pip install -e '.[cluster]')")
    parser.add_argument("--address", help="the Dask scheduler's address (default: a local cluster of --jobs workers)")
    args = parser.parse_args(argv)
    if args.jobs < 1 or args.threads < 1:
        parser.error("--jobs and --threads must be >= 1")
    # a run that two experiments share (equal specs: the experiment's name is not compared) is trained once
    specs = list(dict.fromkeys(spec for name in (args.experiment or EXPERIMENTS)
                               for spec in {**EXPERIMENTS, **EXTRA_EXPERIMENTS, **SWEEP_EXPERIMENTS}[name](args.seeds)))
    if args.env:
        specs = [spec for spec in specs if spec.env in args.env]
    if args.method:
        specs = [spec for spec in specs if spec.method in args.method]
    if args.label:
        specs = [spec for spec in specs if (spec.label or spec.method) in args.label]
    grid = Grid(out=Path(args.out), runs=Path(args.runs), threads=args.threads)
    if args.list:
        # where runs beside one have finished, their median wall time (measured as the grid ran them, --jobs 2 on
        # 2 cores) replaces the per-step estimate; elsewhere the estimate is scaled by what its method family's
        # finished runs took against theirs (the per-step figures know nothing of this machine's load)
        factors = {}  # one per (family, update): reading every run's files once per spec would take a while
        costs, hows = {}, {}
        for spec in specs:
            key = (spec.family, spec.intensity_factor)
            factors[key] = factors[key] if key in factors else grid.load_factor(spec)
            measured, factor = grid.measured_cost(spec), factors[key]
            costs[spec] = measured or spec.cost * (factor or 1)
            hows[spec] = ("measured" if measured else f"estimated x{factor:.1f} as {spec.family}'s finished runs"
                          if factor else "estimated")
        for spec in specs:
            how = hows[spec]
            print(f"{'done' if grid.is_done(spec) else 'todo'}  {spec.key:60s} {spec.steps:>8d} steps  "
                  f"~{costs[spec] / 60:.0f} min ({how})")
        for what, chosen in (("all of it", specs), ("left", [spec for spec in specs if not grid.is_done(spec)])):
            total = sum(costs[spec] for spec in chosen)
            print(f"{what}: {len(chosen)} runs, ~{total / 3600:.1f} h of one core, "
                  f"~{total / 3600 / args.jobs:.1f} h with --jobs {args.jobs}")
        return 0
    try:
        rows = run_grid(specs, grid, jobs=args.jobs, backend=args.backend, address=args.address)
    except KeyboardInterrupt:
        print("grid stopped: finished runs are in their results folder; the same command resumes the others from "
              "their last checkpoints", file=sys.stderr)
        return 130
    return 1 if any(error for _, _, error in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
