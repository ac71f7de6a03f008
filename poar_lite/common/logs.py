"""A run folder's logs, written as training goes: ``metrics.csv`` (one row per update, appended) and TensorBoard
event files under CleanRL's names, so that ``tensorboard --logdir runs`` compares runs.

A resumed run rewrites ``metrics.csv`` to its checkpoint's rows and tells TensorBoard to drop what an interrupted
session logged past the checkpoint (``purge_step``), so both read as one uninterrupted run.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

#: our column -> CleanRL's TensorBoard tag, where they differ
TENSORBOARD_NAMES = {"charts/sps": "charts/SPS"}
#: bookkeeping columns that are not curves
NOT_PLOTTED = ("global_step", "update")


class RunLog:
    """The logs of one training session in ``run_dir``; ``purge_step``: the first step this session logs (events a
    cut-off session logged from there on are dropped; 1, the default, drops an earlier run's in the same folder)."""

    def __init__(self, run_dir: Path, purge_step: int = 1):
        self.run_dir, self.purge_step, self.writer = Path(run_dir), purge_step, None
        self.columns: list[str] | None = None  # metrics.csv's, once this session has written it

    def rewrite(self, history: list[dict]) -> None:
        """``metrics.csv`` holding exactly ``history``'s rows."""
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.columns = list(dict.fromkeys(k for row in history for k in row))
        with open(self.run_dir / "metrics.csv", "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=self.columns)
            writer.writeheader()
            writer.writerows(history)

    def append(self, row: dict, episode_lengths: list[int]) -> None:
        """One update's row: a line of ``metrics.csv`` and a point of every TensorBoard curve. A session's first
        row starts the file afresh (a resumed session has rewritten it to its checkpoint's rows already)."""
        if self.columns is None or any(key not in self.columns for key in row):
            history = self.rows() + [row] if self.columns is not None else [row]
            self.rewrite(history)  # new columns (rare): the whole file again, with them
        else:
            with open(self.run_dir / "metrics.csv", "a", newline="") as handle:
                csv.DictWriter(handle, fieldnames=self.columns).writerow(row)
        self.tensorboard(row, episode_lengths)

    def rows(self) -> list[dict]:
        with open(self.run_dir / "metrics.csv", newline="") as handle:
            return list(csv.DictReader(handle))

    def tensorboard(self, row: dict, episode_lengths: list[int]) -> None:
        if self.writer is None:
            from torch.utils.tensorboard import SummaryWriter

            self.writer = SummaryWriter(log_dir=str(self.run_dir), purge_step=self.purge_step)
        step = int(row["global_step"])
        for key, value in row.items():
            if key not in NOT_PLOTTED and isinstance(value, (int, float)) and math.isfinite(value):
                self.writer.add_scalar(TENSORBOARD_NAMES.get(key, key), value, step)
        if episode_lengths:
            self.writer.add_scalar("charts/episodic_length", sum(episode_lengths) / len(episode_lengths), step)

    def flush(self) -> None:
        if self.writer is not None:
            self.writer.flush()
