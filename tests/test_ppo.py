"""PPO's pieces: GAE, the bootstrap of truncated episodes, the clipped losses, the networks, the configs."""
import gymnasium as gym
import numpy as np
import pytest
import torch

from poar_lite import POAR, PPO, PPOConfig, POARConfig, Rollout, clipped_losses, gae, method_config


# -- GAE -----------------------------------------------------------------------------------------------------------
def test_gae_by_hand_one_env():
    gamma, lam = 0.9, 0.8
    values = torch.tensor([[1.0], [2.0], [3.0]])
    last_value = torch.tensor([4.0])
    rewards = torch.tensor([[1.0], [0.0], [1.0]])
    done = torch.tensor([[False], [True], [False]])
    adv, ret = gae(rewards, values, done, last_value, gamma, lam)
    # by hand, backwards: t=2 continues into last_value; t=1 ends an episode; t=0 continues into t=1
    d2 = 1 + gamma * 4 - 3
    d1 = 0 - 2  # done: no bootstrap from the next (new-episode) frame
    d0 = 1 + gamma * 2 - 1
    expected = torch.tensor([[d0 + gamma * lam * d1], [d1], [d2]])
    torch.testing.assert_close(adv, expected)
    torch.testing.assert_close(ret, expected + values)


def test_gae_a_termination_gets_no_bootstrap_and_a_truncation_only_the_one_in_its_reward():
    """Env 0's episode terminates at t = 0, env 1's is truncated there: the rollout added gamma V(final obs) to env
    1's reward (``collect_rollout``), and GAE must add nothing more for either: frame 1 is a new episode's first."""
    gamma, lam = 0.5, 0.5
    v_final = 10.0  # V of env 1's true last observation, already inside its reward
    rewards = torch.tensor([[1.0, 1.0 + gamma * v_final], [2.0, 2.0]])
    values = torch.tensor([[3.0, 3.0], [4.0, 5.0]])
    done = torch.tensor([[True, True], [False, False]])
    last_value = torch.tensor([6.0, 7.0])
    adv, ret = gae(rewards, values, done, last_value, gamma, lam)
    a1 = torch.tensor([2.0 + gamma * 6.0 - 4.0, 2.0 + gamma * 7.0 - 5.0])
    a0 = torch.tensor([1.0 - 3.0, 1.0 + gamma * v_final - 3.0])  # nothing from frame 1 (V 4 and 5) reaches t = 0
    torch.testing.assert_close(adv, torch.stack([a0, a1]))
    torch.testing.assert_close(ret, adv + values)


def test_gae_equals_the_sum_of_discounted_td_errors():
    """A_t = sum_l (gamma lambda)^l delta_t+l up to the episode's end, with delta_t = r_t + gamma V_t+1 (1 - done_t)
    - V_t, written as the definition's double loop on random data."""
    gen = torch.Generator().manual_seed(0)
    T, N, gamma, lam = 12, 3, 0.95, 0.9
    rewards, values = torch.randn(T, N, generator=gen), torch.randn(T, N, generator=gen)
    done = torch.rand(T, N, generator=gen) < 0.2
    last_value = torch.randn(N, generator=gen)
    adv, ret = gae(rewards, values, done, last_value, gamma, lam)
    next_values = torch.cat([values[1:], last_value[None]])
    delta = rewards + gamma * next_values * (~done) - values
    expected = torch.zeros(T, N)
    for i in range(N):
        for t in range(T):
            for k in range(t, T):
                expected[t, i] += (gamma * lam) ** (k - t) * delta[k, i]
                if done[k, i]:
                    break
    torch.testing.assert_close(adv, expected, rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(ret, expected + values, rtol=1e-5, atol=1e-5)


# -- the rollout's bootstrap ---------------------------------------------------------------------------------------
class RecordFinalObs(gym.vector.VectorWrapper):
    """Keeps, for every step, ``{env index: its true last observation}`` of the episodes that ended there."""

    def __init__(self, env):
        super().__init__(env)
        self.finals: list[dict[int, np.ndarray]] = []

    def step(self, actions):
        obs, rewards, terminated, truncated, infos = self.env.step(actions)
        ended = terminated | truncated
        self.finals.append({int(i): np.array(infos["final_obs"][i]) for i in np.flatnonzero(ended)})
        return obs, rewards, terminated, truncated, infos


def same_step_vec_env(env_id, max_episode_steps, **kwargs):
    return RecordFinalObs(gym.make_vec(env_id, num_envs=2, vectorization_mode="sync",
                                       vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP},
                                       max_episode_steps=max_episode_steps, **kwargs))


@torch.no_grad()
def test_truncated_steps_are_bootstrapped_with_the_value_of_their_final_observation(env_id, small):
    """After an ending, ``rollout.obs[t + 1]`` is the next episode's first frame; the bootstrap must use the
    episode's own last frame, which the SAME_STEP vector env hands out in ``infos["final_obs"]``."""
    gamma = 0.9
    env = same_step_vec_env(env_id, max_episode_steps=5, image_size=36)
    model = PPO(env, PPOConfig(**small, gamma=gamma))
    rollout = model.collect_rollout()
    assert isinstance(rollout, Rollout) and rollout.rewards.shape == (16, 2)
    truncated = [t for t, finals in enumerate(env.finals) if finals]
    assert truncated == [4, 9, 14]  # 5-step episodes: MobileRobot never terminates, the time limit cuts them
    assert not rollout.terminated.any()
    assert rollout.done.nonzero()[:, 0].unique().tolist() == truncated
    for t in truncated:
        envs = sorted(env.finals[t])
        final_obs = torch.as_tensor(np.stack([env.finals[t][i] for i in envs]))
        bootstrap = gamma * model.agent(final_obs)[1]
        # exactly r_t + gamma V(final obs): the rollout's own sum, bit for bit
        assert torch.equal(rollout.rewards[t, envs], rollout.env_rewards[t, envs] + bootstrap), t
        torch.testing.assert_close(rollout.rewards[t, envs] - rollout.env_rewards[t, envs], bootstrap)
        # ... and not gamma V of the next episode's first frame, which is what obs[t + 1] holds
        next_first = rollout.obs[t + 1, envs]
        assert not torch.equal(next_first, final_obs)
        wrong = gamma * model.agent(next_first)[1]
        assert not torch.allclose(rollout.rewards[t, envs] - rollout.env_rewards[t, envs], wrong, atol=1e-6), t
    # every other step is the env's reward, untouched
    untouched = torch.ones(16, dtype=torch.bool)
    untouched[truncated] = False
    assert torch.equal(rollout.rewards[untouched], rollout.env_rewards[untouched])


@torch.no_grad()
def test_terminated_steps_get_no_bootstrap_and_truncated_ones_do():
    """CartPole ends both ways within a rollout: a fall (termination) keeps its reward as it is; a time limit
    (truncation) gets gamma V(final obs)."""
    gamma = 0.9
    env = same_step_vec_env("CartPole-v1", max_episode_steps=12)
    model = PPO(env, PPOConfig(n_envs=2, n_steps=64, n_minibatches=2, n_epochs=1, checkpoint_every=0, gamma=gamma))
    rollout = model.collect_rollout()
    terminated = rollout.terminated
    truncated = rollout.done & ~terminated
    assert terminated.any() and truncated.any()  # the seed gives both (a random CartPole falls in ~20 steps)
    assert torch.equal(rollout.rewards[terminated], rollout.env_rewards[terminated])
    for t, i in truncated.nonzero().tolist():
        bootstrap = gamma * model.agent(torch.as_tensor(env.finals[t][i])[None])[1][0]
        torch.testing.assert_close(rollout.rewards[t, i] - rollout.env_rewards[t, i], bootstrap)
        assert bootstrap != 0
    assert torch.equal(rollout.rewards[~rollout.done], rollout.env_rewards[~rollout.done])
    # the rollout keeps V(final obs) apart too, for a GAE that takes truncations and terminations apart
    assert torch.equal(rollout.final_values[~truncated], torch.zeros(int((~truncated).sum())))
    assert torch.equal(rollout.rewards, rollout.env_rewards + gamma * rollout.final_values * truncated)
    assert torch.equal(rollout.truncated, truncated)


def _hand_gae(rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    """GAE written from its definition, the way notebook 04's exercise asks for it."""
    advantages = torch.zeros_like(rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    for t in reversed(range(len(rewards))):
        keep = 1.0 - (terminated[t] | truncated[t]).float()
        delta = rewards[t] + gamma * final_values[t] * truncated[t] + gamma * next_value * keep - values[t]
        next_advantage = delta + gamma * lam * keep * next_advantage
        advantages[t], next_value = next_advantage, values[t]
    return advantages


class HandPPO(PPO):
    """PPO trained by the hand-written GAE and objective, through the two public methods made for it."""

    def advantages(self, rollout):
        cfg = self.config
        advantages = _hand_gae(rollout.env_rewards, rollout.values, rollout.terminated, rollout.truncated,
                               rollout.final_values, rollout.last_value, cfg.gamma, cfg.gae_lambda)
        return advantages, advantages + rollout.values

    def surrogate(self, ratio, advantages):
        eps = self.config.clip_coef
        return -torch.min(ratio * advantages, ratio.clamp(1 - eps, 1 + eps) * advantages)


@pytest.mark.parametrize("cls", [PPO, POAR])
def test_a_subclass_that_overrides_advantages_and_surrogate_trains_bit_for_bit_like_the_library(cls, small,
                                                                                             small_poar):
    settings = small if cls is PPO else small_poar
    config = (PPOConfig if cls is PPO else POARConfig)(**settings)
    hand_cls = HandPPO if cls is PPO else type("HandPOAR", (POAR,), {"advantages": HandPPO.advantages,
                                                                     "surrogate": HandPPO.surrogate})
    env = "poar_lite/MobileRobot-v0"
    # each built and trained in turn: building a learner seeds torch's global generator, which training draws on
    library = cls(env, config).learn(2 * config.batch_size)
    hand = hand_cls(env, config).learn(2 * config.batch_size)
    for (name, a), b in zip(library.agent.state_dict().items(), hand.agent.state_dict().values()):
        assert torch.equal(a, b), name


def test_overriding_surrogate_changes_what_trains(small):
    class SignFlipped(PPO):  # the objective where a loss is due: it makes better actions rarer
        def surrogate(self, ratio, advantages):
            return torch.min(ratio * advantages, ratio.clamp(0.8, 1.2) * advantages)

    config = PPOConfig(**small)
    library = PPO("poar_lite/MobileRobot-v0", config).learn(config.batch_size)
    flipped = SignFlipped("poar_lite/MobileRobot-v0", config).learn(config.batch_size)
    policy = lambda model: model.agent.policy_head.state_dict().values()  # noqa: E731
    assert not all(torch.equal(a, b) for a, b in zip(policy(library), policy(flipped)))


def test_rollout_holds_what_its_fields_say(env_id, small):
    model = PPO(env_id, PPOConfig(**small))
    start = model.next_obs.clone()
    rollout = model.collect_rollout()
    T, N = small["n_steps"], small["n_envs"]
    assert rollout.obs.shape == (T + 1, N, 36, 36, 3) and rollout.obs.dtype == torch.uint8
    assert torch.equal(rollout.obs[0], start) and torch.equal(model.next_obs, rollout.obs[T])
    assert rollout.actions.shape == (T, N) and rollout.actions.dtype == torch.long
    assert rollout.ground_truth.shape == (T, N, 4)
    with torch.no_grad():
        logits, values, _ = model.agent(rollout.obs[:T].reshape(T * N, 36, 36, 3))
    torch.testing.assert_close(rollout.values, values.view(T, N))
    logp = torch.log_softmax(logits, -1).gather(1, rollout.actions.view(-1, 1)).view(T, N)
    torch.testing.assert_close(rollout.logprobs, logp)
    torch.testing.assert_close(rollout.last_value, model.agent(rollout.obs[T])[1].detach())
    # flat rows: row t N + i is env i at step t
    adv, ret = torch.randn(T, N), torch.randn(T, N)
    flat = rollout.flat(adv, ret)
    assert flat["obs"].shape == (T * N, 36, 36, 3)
    assert torch.equal(flat["obs"][3 * N + 1], rollout.obs[3, 1]) and flat["advantages"][3 * N + 1] == adv[3, 1]


def test_the_rollouts_ground_truth_is_that_of_the_frame_after_each_step(env_id, small):
    """With state observations o = ground truth, so ``ground_truth[t]`` must equal ``obs[t + 1]``, across the
    episode ends too (there both are the next episode's first)."""
    env = same_step_vec_env(env_id, max_episode_steps=5, obs_mode="state")
    rollout = PPO(env, PPOConfig(**{**small, "env_kwargs": {}})).collect_rollout()
    assert rollout.done.any()
    assert torch.equal(rollout.ground_truth, rollout.obs[1:])


# -- the clipped losses --------------------------------------------------------------------------------------------
def test_clipped_policy_loss_stops_pushing_past_the_clip():
    logits = torch.tensor([[2.0, 0.0, 0.0, 0.0]], requires_grad=True)
    old = torch.log_softmax(torch.zeros(1, 4), -1)[:, 0]  # the old policy was uniform: ratio ~ 2.2 > 1.2
    terms = clipped_losses(logits, torch.zeros(1), torch.tensor([0]), old, torch.zeros(1), torch.tensor([1.0]),
                           torch.zeros(1), clip_coef=0.2, norm_adv=False)  # one sample: normalising divides by 0
    assert set(terms) == {"policy_loss", "value_loss", "entropy", "approx_kl", "clipfrac"}
    assert terms["clipfrac"].item() == 1.0
    assert terms["policy_loss"].item() == pytest.approx(-1.2)  # -A clip(rho) = -1 * 1.2
    terms["policy_loss"].backward()
    assert torch.all(logits.grad == 0)  # clipped on the winning side: no gradient
    # inside the clip range the gradient flows: -A d rho / d logits
    near = torch.tensor([[0.1, 0.0, 0.0, 0.0]], requires_grad=True)
    clipped_losses(near, torch.zeros(1), torch.tensor([0]), old, torch.zeros(1), torch.tensor([1.0]), torch.zeros(1),
                   norm_adv=False)["policy_loss"].backward()
    assert near.grad[0, 0] < 0


def test_clipped_losses_by_hand():
    logits = torch.tensor([[0.0, 1.0], [1.0, 0.0], [0.5, 0.5]])
    actions = torch.tensor([1, 1, 0])
    old_logprobs = torch.tensor([-0.5, -1.0, -0.6])
    old_values, value, returns = torch.tensor([0.0, 1.0, 2.0]), torch.tensor([0.5, 0.7, 2.05]), torch.tensor(
        [1.0, 0.0, 2.0])
    advantages = torch.tensor([1.0, -2.0, 0.5])
    eps = 0.2
    terms = clipped_losses(logits, value, actions, old_logprobs, old_values, advantages, returns, eps,
                           norm_adv=False, clip_value=True)
    logp = torch.log_softmax(logits, -1)
    ratio = (logp[torch.arange(3), actions] - old_logprobs).exp()
    policy = torch.max(-advantages * ratio, -advantages * ratio.clamp(1 - eps, 1 + eps)).mean()
    clipped_v = old_values + (value - old_values).clamp(-eps, eps)  # 0.2, 0.8, 2.05
    value_loss = 0.5 * torch.max((value - returns) ** 2, (clipped_v - returns) ** 2).mean()
    torch.testing.assert_close(terms["policy_loss"], policy)
    torch.testing.assert_close(terms["value_loss"], value_loss)
    torch.testing.assert_close(terms["entropy"], -(logp.exp() * logp).sum(-1).mean())
    unclipped = clipped_losses(logits, value, actions, old_logprobs, old_values, advantages, returns, eps,
                               norm_adv=False, clip_value=False)
    torch.testing.assert_close(unclipped["value_loss"], 0.5 * ((value - returns) ** 2).mean())
    assert terms["value_loss"] > unclipped["value_loss"]  # the clipped value of sample 0 is further from its return
    normed = clipped_losses(logits, value, actions, old_logprobs, old_values, advantages, returns, eps)
    a = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
    torch.testing.assert_close(normed["policy_loss"],
                               torch.max(-a * ratio, -a * ratio.clamp(1 - eps, 1 + eps)).mean())


def test_the_learners_loss_weighs_the_terms_by_the_config(env_id, small):
    model = PPO(env_id, PPOConfig(**small, vf_coef=0.3, ent_coef=0.05))
    rollout = model.collect_rollout()
    adv, ret = gae(rollout.rewards, rollout.values, rollout.done, rollout.last_value, 0.99, 0.95)
    batch = rollout.flat(adv, ret)
    index = torch.tensor([0, 5, 7, 30])
    logits, value, _ = model.agent(batch["obs"][index])
    loss, metrics = model.loss(logits, value, batch, index)
    terms = clipped_losses(logits, value, batch["actions"][index], batch["logprobs"][index],
                           batch["values"][index], batch["advantages"][index], batch["returns"][index])
    torch.testing.assert_close(loss, terms["policy_loss"] + 0.3 * terms["value_loss"] - 0.05 * terms["entropy"])
    assert metrics == pytest.approx({f"losses/{k}": v.item() for k, v in terms.items()})
    # an untrained policy on its own rollout: ratio 1, nothing clipped
    assert metrics["losses/clipfrac"] == 0.0 and abs(metrics["losses/approx_kl"]) < 1e-6


# -- the networks --------------------------------------------------------------------------------------------------
def test_vector_observations_get_separate_policy_and_value_networks(env_id, small):
    """From vectors pi and V share no weight (SB3's MlpPolicy); "shared" keeps the pixel network's single trunk."""
    config = dict(small, env_kwargs={"obs_mode": "state"})
    agent = PPO(env_id, PPOConfig(**config)).agent
    policy, value = set(agent.policy_head.parameters()), set(agent.value_head.parameters())
    assert not policy & value and not list(agent.encoder.parameters())
    assert sum(isinstance(m, torch.nn.Tanh) for m in agent.policy_head.modules()) == 2
    obs = np.array([1.0, 2.0, 3.0, 3.0])  # float64, as a user may pass it
    logits, v, state = agent(torch.as_tensor(obs)[None])
    assert logits.shape == (1, 4) and v.shape == (1,) and torch.equal(state, torch.tensor([[1.0, 2.0, 3.0, 3.0]]))
    # the value loss moves no policy weight
    v.sum().backward()
    assert all(p.grad is None for p in agent.policy_head.parameters())
    shared = PPO(env_id, PPOConfig(**config, vector_net="shared", state_dim=16)).agent
    assert len(list(shared.encoder.parameters())) > 0 and shared(torch.as_tensor(obs)[None])[2].shape == (1, 16)


def test_a_vector_env_must_match_n_envs_and_actions_must_be_discrete(env_id, small):
    with pytest.raises(ValueError, match="n_envs"):
        PPO(same_step_vec_env(env_id, 20, image_size=36), PPOConfig(**{**small, "n_envs": 3, "n_minibatches": 1}))
    with pytest.raises(ValueError, match="Discrete"):
        PPO("Pendulum-v1", PPOConfig(**{**small, "env_kwargs": {}}))
    with pytest.raises(TypeError, match="env must be"):
        PPO(gym.make(env_id), PPOConfig(**small))


def test_config_fields_may_be_given_to_the_learner(env_id, small):
    assert PPO(env_id, **small).config == PPOConfig(**small)
    assert PPO(env_id, PPOConfig(**small), n_epochs=1, gamma=0.5).config == PPOConfig(**{**small, "n_epochs": 1,
                                                                                          "gamma": 0.5})


def test_config_errors_name_the_field():
    with pytest.raises(ValueError, match="n_minibatches"):
        PPOConfig(n_envs=3, n_steps=5, n_minibatches=4)
    with pytest.raises(ValueError, match="gamma"):
        PPOConfig(gamma=1.5)
    with pytest.raises(ValueError, match="PPOConfig.clip_coef"):
        PPOConfig(clip_coef=0)
    with pytest.raises(ValueError, match="alpha"):
        POARConfig(alpha=-1)
    with pytest.raises(ValueError, match="srl_window"):
        POARConfig(srl_window=7)
    with pytest.raises(ValueError, match="demos"):
        POARConfig(layout="autoencoder:1:8 domain:1:2")
    with pytest.raises(ValueError, match="method"):
        method_config("sac")
    with pytest.raises(ValueError, match="vector_net"):
        PPOConfig(vector_net="tied")
    with pytest.raises(ValueError, match="precision"):
        PPOConfig(precision="float16")
    with pytest.raises(ValueError, match="env_kwargs"):
        PPOConfig(env_kwargs=[("image_size", 36)])
    with pytest.raises(TypeError, match="POARConfig"):
        POAR("CartPole-v1", PPOConfig())
