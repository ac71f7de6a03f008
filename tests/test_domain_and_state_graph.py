"""The domain-resemblance prior inside POAR, and the state graph callback. Small settings, seconds each."""
import numpy as np
import pytest
import torch

from poar_lite import POAR, PPO, POARConfig, PPOConfig, SRLModel, StateGraph, load_demos
from poar_lite.state_graph import load_snapshots, project

DOMAIN_LAYOUT = "autoencoder:1:8 inverse:1:4 forward:1:4 domain:1:2"


@pytest.fixture
def make_poar(env_id, small_poar, mobile_demos):
    """POAR at test size with the domain prior; keyword arguments change its config."""
    def make(**fields):
        return POAR(env_id, POARConfig(**{**small_poar, "layout": DOMAIN_LAYOUT, "demos": mobile_demos, **fields}))
    return make


@pytest.mark.parametrize("domain_on,layout", [("state", DOMAIN_LAYOUT),
                                              ("forward", "autoencoder:1:8 inverse:1:4 forward:1:4 domain:1:-1")])
def test_poar_trains_with_the_domain_prior(make_poar, domain_on, layout):
    model = make_poar(domain_on=domain_on, layout=layout)
    model.learn(64)
    losses = [row["srl/domain"] for row in model.history]
    assert all(np.isfinite(losses)) and all(value > 0 for value in losses)


def test_the_domain_prior_pulls_its_slice_towards_the_experts(make_poar, mobile_demos):
    """Only the MMD prior, on a fixed batch of random frames: the MMD falls and the slice moves to the experts' area."""
    torch.manual_seed(0)
    model = make_poar(layout="autoencoder:0.01:8 domain:1:2")
    rollout = model.collect_rollout()
    frames = rollout.obs[:, 0]  # (17, 36, 36, 3)
    experts = torch.as_tensor(load_demos(mobile_demos).robot_positions)
    srl = model.srl
    opt = torch.optim.Adam(srl.parameters(), lr=3e-3)
    start = None
    for _ in range(150):
        rows = torch.randint(len(experts), (128,))
        _, losses = srl.loss_from_sequence(frames, rollout.actions[:, 0], rollout.env_rewards[:, 0],
                                           domain_samples=experts[rows])
        start = losses["domain"].item() if start is None else start
        opt.zero_grad()
        losses["domain"].backward()
        opt.step()
    assert losses["domain"].item() < 0.2 * start
    slice_mean = srl.predict_states(frames)[:, srl.layout.slices["domain"]].mean(0)
    np.testing.assert_allclose(slice_mean, experts.mean(0).numpy(), atol=0.5)


def test_the_domain_distance_can_be_replaced(make_poar, mobile_demos):
    """``SRLModel.domain_distance`` is what the prior calls: a replacement sees the slice and the expert rows."""
    model = make_poar(layout="autoencoder:0.01:8 domain:1:2")
    rollout = model.collect_rollout()
    experts = torch.as_tensor(load_demos(mobile_demos).robot_positions[:64])
    seen = []

    def spy(pulled, samples, bandwidths):
        seen.append((pulled.shape, samples.shape, bandwidths))
        return (pulled.mean(0) - samples.mean(0)).pow(2).sum()

    model.srl.domain_distance = spy
    _, losses = model.srl.loss_from_sequence(rollout.obs[:, 0], rollout.actions[:, 0], rollout.env_rewards[:, 0],
                                             domain_samples=experts)
    states = model.srl.predict_states(rollout.obs[:, 0])[:, 8:10]
    assert seen == [((len(rollout.obs), 2), (64, 2), model.srl.mmd_bandwidths)]
    assert np.isclose(losses["domain"].item(), ((states.mean(0) - experts.mean(0).numpy()) ** 2).sum(), atol=1e-5)


def test_forward_mode_needs_the_forward_slice(make_poar):
    envs = make_poar().envs
    obs_space, act_space = envs.single_observation_space, envs.single_action_space
    with pytest.raises(ValueError, match="domain:1:-1"):
        SRLModel(obs_space, act_space, DOMAIN_LAYOUT, domain_on="forward")
    with pytest.raises(ValueError, match="domain_on"):
        SRLModel(obs_space, act_space, DOMAIN_LAYOUT, domain_on="nowhere")


@pytest.mark.parametrize("change,message", [
    (dict(demos="nowhere.npz"), "does not exist"),
    (dict(layout="autoencoder:1:8 domain:1:3"), "make its dim 2"),
    (dict(domain_samples=100_000), "N >= 100000"),
    (dict(demos=None), "must name a demonstration file"),
])
def test_bad_demonstrations_fail_before_training(make_poar, change, message):
    with pytest.raises((ValueError, FileNotFoundError), match=message):
        make_poar(**change)


def test_non_finite_demonstrations_fail_before_training(make_poar, mobile_demos, tmp_path):
    with np.load(mobile_demos, allow_pickle=False) as data:
        arrays = {key: data[key] for key in data.files}
    arrays["ground_truth"] = arrays["ground_truth"].copy()
    arrays["ground_truth"][3, 0] = np.nan
    path = tmp_path / "bad.npz"
    np.savez(path, **arrays)
    with pytest.raises(ValueError, match="ground_truth must be finite"):
        make_poar(demos=str(path))


def test_projection_keeps_its_sign_between_refreshes():
    rng = np.random.default_rng(0)
    states = rng.normal(size=(200, 5)) * [5, 3, 1, 1, 1]
    first, ratio = project(states, 2)
    assert ratio[0] > ratio[1] > 0
    flipped, _ = project(-states, 2, reference=first)  # the same cloud, PCA's signs would flip: we flip them back
    np.testing.assert_allclose(flipped, first, atol=1e-9)
    with pytest.raises(ValueError, match="dims"):
        project(states, 4)


def test_state_graph_callback_writes_snapshots_and_a_gif(env_id, small, tmp_path):
    model = PPO(env_id, PPOConfig(**small), run_dir=tmp_path)
    graph = StateGraph(every=2, run_dir=tmp_path, display=False)
    model.learn(32 * 5, callback=graph)
    # updates 2 and 4, and the last one (5)
    assert [snap["update"] for snap in graph.snapshots] == [2, 4, 5]
    snap = graph.snapshots[-1]
    assert snap["points"].shape == (32, 2) and snap["robot"].shape == (32, 2) and snap["rewards"].shape == (32,)
    pngs = sorted(p.name for p in (tmp_path / "state_graph").glob("*.png"))
    assert pngs == ["update_00002.png", "update_00004.png", "update_00005.png"]
    assert (tmp_path / "state_graph" / "evolution.gif").stat().st_size > 0
    loaded = load_snapshots(graph.save_snapshots(tmp_path / "snaps.npz"))
    assert [s["update"] for s in loaded] == [2, 4, 5]
    np.testing.assert_array_equal(loaded[-1]["points"], snap["points"])


def test_state_graph_rejects_bad_settings():
    with pytest.raises(ValueError, match="every"):
        StateGraph(every=0)
    with pytest.raises(ValueError, match="dims"):
        StateGraph(dims=4)
