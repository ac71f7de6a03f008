"""``python -m poar_lite.bench.update_cost``: the sweep's cost per update shape, timed side by side."""
import json

from poar_lite.bench import update_cost


def test_costs_grow_with_the_epochs_and_are_written_with_their_command(tmp_path, monkeypatch):
    # 1 x 4 against 32 x 4, 32 times the gradient steps, median of 3 rounds: the ordering holds on a loaded machine
    # (at 8 x 4 and one round, the rollout's noise could swap the two)
    monkeypatch.setattr(update_cost, "METHODS", {"ppo-gt": [(1, 4, 1e-3), (32, 4, 1e-3)]})
    out = tmp_path / "costs.json"
    assert update_cost.main(["--updates", "2", "--rounds", "3", "--out", str(out)]) == 0
    record = json.loads(out.read_text())
    costs = record["seconds_per_update"]["ppo-gt"]
    assert set(costs) == {"1x4", "32x4"} and costs["32x4"] > costs["1x4"] > 0
    assert record["commands"]["ppo-gt"].startswith("python -m poar_lite.bench.update_cost --method ppo-gt")
    assert update_cost.cost_of(record["seconds_per_update"], "ppo-gt", (32, 4, 0.1)) == costs["32x4"]
