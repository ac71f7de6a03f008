"""``train --compare``: a run set beside the stored runs of the same setting and of pixel PPO."""
import csv
import json
import re
import shutil

import numpy as np
import pytest

from poar_lite.experiments.compare import comparison
from poar_lite.experiments.results import RESULTS


def test_a_run_is_compared_with_its_setting_and_pixel_ppo(tmp_path):
    stored = RESULTS / "MobileRobot-fixed" / "poar-split_srl=constant" / "seed0"
    shutil.copytree(stored, tmp_path / "run")  # as if this run had just been trained
    text = comparison(tmp_path / "run")
    lines = text.splitlines()
    assert "MobileRobot-fixed" in lines[0] and "100,000 steps" in lines[0]
    assert lines[1].lstrip().startswith("this run (poar-split, seed 0)") and "0.80" in lines[1]
    assert "poar-split_srl=constant, the same setting (3 seeds)" in lines[2]
    assert lines[3].lstrip().startswith("ppo-pixels (3 seeds)")
    # three seeds: the IQM is their mean, inside its bootstrap interval, which lies within the seeds' range
    for line, mean in ((lines[2], 0.75), (lines[3], 1.00)):
        iqm, low, high = map(float, re.search(r"regret / pixel PPO\s+([\d.]+) \[([\d.]+), ([\d.]+)\]", line).groups())
        assert iqm == pytest.approx(mean, abs=0.005) and low < iqm < high
    assert "+-" not in "\n".join(lines[:4])


def test_a_run_is_set_beside_both_tiers_with_intervals(tmp_path):
    """On the tuned tier's tasks the run's regret is also given over paper-update pixel PPO's on seeds 0-9, beside
    that row's and tuned ground truth's interquartile means and intervals."""
    from scipy import stats

    from poar_lite.experiments.sweep import TUNED, update_label
    from poar_lite.experiments.tiers import REFERENCE, describe_update

    stored = RESULTS / "MobileRobot-fixed" / "poar-split_srl=constant" / "seed0"
    shutil.copytree(stored, tmp_path / "run")
    lines = comparison(tmp_path / "run").splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("Beside notebook 09's two tiers"))

    def regret(folder):  # by hand from metrics.csv: the trapezoid area of the gap to the expert, the whole run
        with open(folder / "metrics.csv", newline="") as f:
            rows = [(float(r["global_step"]), float(r["charts/episodic_return"])) for r in csv.DictReader(f)]
        steps, returns = np.array([r for r in rows if not np.isnan(r[1])]).T
        gap = json.loads((folder / "summary.json").read_text())["expert_return"] - returns
        return float(np.sum((gap[1:] + gap[:-1]) / 2 * np.diff(steps)))

    def row(label):
        folders = sorted((RESULTS / "MobileRobot-fixed" / label).glob("seed[0-9]"))
        return np.array([regret(folder) for folder in folders])

    paper = row(REFERENCE)
    assert len(paper) == 10
    assert lines[start + 1].split()[-1] == f"{regret(stored) / paper.mean():.3f}"
    tuned_gt = update_label("ppo-gt", *TUNED["ppo-gt"])
    for name, label in (("the paper's update (10 seeds)", REFERENCE),
                        (f"({describe_update(TUNED['ppo-gt'])})", tuned_gt)):
        printed = next(line for line in lines[start:] if name in line)
        iqm, low, high = (float(x) for x in re.findall(r"\d+\.\d+", printed)[-3:])
        assert iqm == pytest.approx(stats.trim_mean(row(label) / paper.mean(), 0.25), abs=5e-4)
        assert low < iqm < high and high - low < 0.5


def test_no_tier_block_away_from_the_tuned_tier(tmp_path):
    stored = RESULTS / "MobileRobot" / "poar-split_srl=constant" / "seed0"  # the random target, 300k steps
    shutil.copytree(stored, tmp_path / "run")
    assert "two tiers" not in comparison(tmp_path / "run")


def test_the_original_schedule_matches_under_either_spelling(tmp_path):
    """A stored run written when the original lr2 schedule was spelled "code" is the same setting as "original"."""
    stored = RESULTS / "MobileRobot-fixed" / "poar-split" / "seed1"
    shutil.copytree(stored, tmp_path / "run")
    config = (tmp_path / "run" / "config.json").read_text().replace('"code"', '"original"')
    (tmp_path / "run" / "config.json").write_text(config)
    assert "poar-split, the same setting (3 seeds)" in comparison(tmp_path / "run")


def test_no_stored_runs_for_the_budget_says_so(tmp_path):
    stored = RESULTS / "MobileRobot-fixed" / "poar-split" / "seed1"
    shutil.copytree(stored, tmp_path / "run")
    summary = (tmp_path / "run" / "summary.json").read_text().replace('"steps": 100000', '"steps": 12345')
    (tmp_path / "run" / "summary.json").write_text(summary)
    assert comparison(tmp_path / "run").startswith("No stored pixel PPO runs")
