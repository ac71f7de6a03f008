"""Table 1's other baselines: A2C and PPO with an LSTM policy, from pixels through the same CNN as our pixel PPO.

They come from Stable-Baselines3 (``A2C``) and sb3-contrib (``RecurrentPPO``), ``pip install -e '.[bench]'``, and
train in the grid like our methods (``methods.py``: ``a2c-pixels``, ``ppo-lstm-pixels``), into the same run folders:

* ``metrics.csv`` and TensorBoard: one row per 1024 env steps (our PPO's update), with the mean return of the
  episodes that ended in it, so that curves and policy regret are computed as for every other method;
* ``checkpoint.pt``: the policy's and its optimizer's weights, the step count and the rows so far, as tensors and
  plain values (SB3's own ``.zip`` is not used: loading it unpickles objects), written every ``checkpoint_every``
  rows, at the end, and when training stops on an error or Ctrl-C. Running the same command again resumes from it
  with the same weights, step count and learning-rate schedule; the episodes start afresh, so unlike our learners a
  resumed baseline does not match an uninterrupted run bit for bit.

The network: our ``PixelEncoder`` (state_dim 256) as SB3's features extractor, a ReLU, then (PPO-LSTM only) an LSTM
of 256 units under each head, then policy and value heads of one hidden layer of 64 ReLUs, as our pixel PPO's heads.
The CNN is shared by both heads, so that the value loss trains it too, as in our PPO (see ``LSTMConfig``).
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from ..common.checkpoints import FORMAT, checkpoint_path, plain, read, write
from ..common.logs import RunLog
from ..encoder import PixelEncoder, orthogonal_init

ROW_STEPS = 1024  # env steps per metrics row: 8 envs x 128 steps, one update of our PPO


def _sb3(what: str):
    """The SB3 class ``what`` ("A2C", "RecurrentPPO", "BaseFeaturesExtractor", "BaseCallback", "make_vec_env"), or a
    clear error naming the extra to install."""
    try:
        if what == "RecurrentPPO":
            from sb3_contrib import RecurrentPPO
            return RecurrentPPO
        import stable_baselines3 as sb3
        from stable_baselines3.common import callbacks, env_util, torch_layers
    except ImportError as error:
        package = "sb3-contrib" if what == "RecurrentPPO" else "stable-baselines3"
        raise ImportError(f"this baseline needs {package} ({error.name} is missing): pip install -e '.[bench]'") from None
    return {"A2C": sb3.A2C, "BaseFeaturesExtractor": torch_layers.BaseFeaturesExtractor,
            "BaseCallback": callbacks.BaseCallback, "make_vec_env": env_util.make_vec_env}[what]


_PIXEL_FEATURES: list = []  # the class, made once SB3 is imported


def pixel_features_class() -> type:
    """Our CNN as an SB3 features extractor class. SB3 hands images channels first, ``(B, 3, H, W)`` floats in
    [0, 255] (``normalize_images=False``); they go back to channels last for ``PixelEncoder``: ``-> (B, state_dim)``,
    after a ReLU (our pixel PPO's heads start with one)."""
    if not _PIXEL_FEATURES:
        class PixelFeatures(_sb3("BaseFeaturesExtractor")):
            def __init__(self, observation_space: gym.Space, state_dim: int = 256):
                super().__init__(observation_space, features_dim=state_dim)
                channels, height, width = observation_space.shape
                self.encoder = PixelEncoder((height, width, channels), state_dim)

            def forward(self, obs: torch.Tensor) -> torch.Tensor:
                return torch.relu(self.encoder(obs.permute(0, 2, 3, 1)))

        _PIXEL_FEATURES.append(PixelFeatures)
    return _PIXEL_FEATURES[0]


def init_heads(policy: nn.Module) -> None:
    """The heads' orthogonal initialisation of our PPO (and SB3's): sqrt(2) in the hidden layers, 0.01 on the
    policy's output, 1 on the value's. The CNN keeps ``PixelEncoder``'s own (SB3's pass over it fails on its
    channels-last weights)."""
    for layer in policy.mlp_extractor.modules():
        if isinstance(layer, nn.Linear):
            orthogonal_init(layer, np.sqrt(2))
    orthogonal_init(policy.action_net, 0.01)
    orthogonal_init(policy.value_net, 1.0)


@dataclass
class SB3Config:
    """What both baselines share: 8 envs, the decay of the learning rate, the network's sizes, seed, device, the
    checkpoints and the env's arguments."""

    n_envs: int = 8
    anneal_lr: bool = True
    gamma: float = 0.99
    ent_coef: float = 0.01
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    state_dim: int = 256
    head_hidden: list = field(default_factory=lambda: [64])
    seed: int = 0
    device: str = "cpu"
    checkpoint_every: int = 20
    env_kwargs: dict = field(default_factory=dict)


@dataclass
class A2CConfig(SB3Config):
    """SB3's A2C defaults (RMSprop, 5-step returns) with our PPO's entropy bonus, linear learning-rate decay and
    8 envs."""

    n_steps: int = 5
    learning_rate: float = 7e-4
    gae_lambda: float = 1.0


@dataclass
class LSTMConfig(SB3Config):
    """Our PPO's settings (8 envs x 128 steps, 4 epochs of 4 minibatches, lr 2.5e-4 decaying, clip 0.2) with LSTMs
    of ``lstm_hidden`` units between the CNN and the heads."""

    n_steps: int = 128
    n_epochs: int = 4
    n_minibatches: int = 4
    learning_rate: float = 2.5e-4
    gae_lambda: float = 0.95
    clip_coef: float = 0.2
    lstm_hidden: int = 256
    shared_lstm: bool = False
    """one LSTM under both heads (True), or one each (sb3-contrib's default). sb3-contrib's shared LSTM detaches
    the value head from it: the value loss then trains neither the LSTM nor the CNN beneath, which is most of what
    trains our pixel PPO's CNN (notebook 09 shows what that did)."""


class SB3Baseline:
    """An SB3 algorithm behind the interface ``runs.train`` uses: ``learn``, ``evaluate``, ``predict``, ``load``,
    ``history``, ``global_step``."""

    algorithm = ""
    config_class: type = A2CConfig
    supports_state_graph = False  # the state graph and GTC read our learners' rollouts

    def __init__(self, env: str, config=None, run_dir: str | Path | None = None, **overrides):
        if not isinstance(env, str):
            raise TypeError(f"env must be a Gymnasium id for an SB3 baseline, got {type(env).__name__}")
        config = config or self.config_class()
        config = dataclasses.replace(config, **overrides) if overrides else config
        if not isinstance(config, self.config_class):
            raise TypeError(f"config must be a {self.config_class.__name__}, got {type(config).__name__}")
        self.env_id, self.config, self.env_kwargs = env, config, dict(config.env_kwargs)
        self.run_dir = Path(run_dir) if run_dir is not None else None
        self.history: list[dict] = []
        self.elapsed_before = 0.0
        self.pixels = True
        envs = _sb3("make_vec_env")(env, n_envs=config.n_envs, seed=config.seed, env_kwargs=self.env_kwargs)
        self.model = self.build(envs)
        init_heads(self.model.policy)

    # -- what each algorithm sets --------------------------------------------------------------------------------
    def policy_kwargs(self) -> dict:
        return dict(features_extractor_class=pixel_features_class(),
                    features_extractor_kwargs=dict(state_dim=self.config.state_dim), normalize_images=False,
                    net_arch=dict(pi=list(self.config.head_hidden), vf=list(self.config.head_hidden)),
                    activation_fn=nn.ReLU, ortho_init=False)  # SB3's would redo our CNN's: see init_heads

    def learning_rate(self):
        lr = self.config.learning_rate
        return (lambda progress_remaining: progress_remaining * lr) if self.config.anneal_lr else lr

    def build(self, envs):
        raise NotImplementedError

    # -- training ------------------------------------------------------------------------------------------------
    @property
    def global_step(self) -> int:
        return int(self.model.num_timesteps)

    def elapsed_s(self) -> float:
        return self.elapsed_before + getattr(self, "session_s", 0.0)

    def learn(self, total_timesteps: int, progress_bar: bool = True, callback=None):
        """Train until ``total_timesteps`` env steps in all (a resumed model goes on from its step count)."""
        from tqdm import tqdm

        remaining = int(total_timesteps) - self.global_step
        if remaining <= 0:
            return self
        log = RunLog(self.run_dir, purge_step=self.global_step + 1) if self.run_dir is not None else None
        if log is not None and self.history:
            log.rewrite(self.history)
        bar = tqdm(total=int(total_timesteps), initial=self.global_step, unit="step", disable=not progress_bar)
        start = time.perf_counter()
        try:
            self.model.learn(remaining, callback=_Rows(self, log, bar, start, _sb3("BaseCallback")),
                             reset_num_timesteps=False)
        finally:  # finished, crashed or Ctrl-C: the weights so far are saved
            self.session_s = time.perf_counter() - start
            bar.close()
            self.save_checkpoint()
        return self

    # -- acting --------------------------------------------------------------------------------------------------
    def predict(self, observation, state=None, episode_start=None, deterministic: bool = False):
        """SB3's ``predict``: ``(action, state)``; PPO-LSTM's ``state`` is its LSTM's, to pass back each step."""
        return self.model.predict(observation, state=state, episode_start=episode_start, deterministic=deterministic)

    def evaluate(self, n_episodes: int = 10, deterministic: bool = True, seed: int = 1_000_000) -> np.ndarray:
        """Returns of ``n_episodes`` episodes on a fresh env (resets seeded ``seed + i``), the LSTM's state carried
        through each episode: ``(n_episodes,)``."""
        env = gym.make(self.env_id, **self.env_kwargs)
        returns = []
        for i in range(n_episodes):
            obs, _ = env.reset(seed=seed + i)
            state, start, total, done = None, True, 0.0, False
            while not done:
                action, state = self.predict(obs, state, np.array([start]), deterministic)
                obs, reward, terminated, truncated, _ = env.step(int(action))
                total, start, done = total + float(reward), False, terminated or truncated
            returns.append(total)
        env.close()
        return np.array(returns)

    # -- checkpoints ---------------------------------------------------------------------------------------------
    def save_checkpoint(self) -> None:
        if self.run_dir is None:
            return
        policy = self.model.policy
        write(self.run_dir, {"format": FORMAT, "algorithm": self.algorithm, "env_id": self.env_id,
                             "config": plain(dataclasses.asdict(self.config)), "policy": policy.state_dict(),
                             "optimizer": policy.optimizer.state_dict(), "num_timesteps": self.global_step,
                             "history": self.history, "elapsed_s": self.elapsed_s()})

    @classmethod
    def load(cls, path, run_dir=None, device: str | None = None):
        """A baseline from its ``checkpoint.pt`` (or run folder), ready to ``learn`` on or ``evaluate``."""
        ckpt = read(checkpoint_path(path))
        if ckpt.get("algorithm") != cls.algorithm:
            raise ValueError(f"{path} holds a {ckpt.get('algorithm')!r} run, not {cls.algorithm!r}")
        config = cls.config_class(**{**ckpt["config"], **({"device": device} if device else {})})
        model = cls(ckpt["env_id"], config, run_dir=run_dir if run_dir is not None else checkpoint_path(path).parent)
        model.model.policy.load_state_dict(ckpt["policy"])
        model.model.policy.optimizer.load_state_dict(ckpt["optimizer"])
        model.model.num_timesteps = int(ckpt["num_timesteps"])
        model.history, model.elapsed_before = list(ckpt["history"]), float(ckpt["elapsed_s"])
        return model


def _Rows(baseline: SB3Baseline, log: RunLog | None, bar, start: float, base):
    """An SB3 callback that turns finished episodes into one metrics row per ``ROW_STEPS`` steps."""

    class Rows(base):
        def _on_training_start(self):
            self.returns, self.lengths = [], []
            self.next_row = (baseline.global_step // ROW_STEPS + 1) * ROW_STEPS
            self.last_checkpoint = len(baseline.history)

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:  # SB3's Monitor: the finished episode's return and length
                    self.returns.append(float(info["episode"]["r"]))
                    self.lengths.append(int(info["episode"]["l"]))
            bar.n = self.num_timesteps
            bar.refresh()
            if self.num_timesteps >= self.next_row:
                self.next_row += ROW_STEPS
                elapsed = time.perf_counter() - start
                row = {"global_step": self.num_timesteps, "update": len(baseline.history) + 1,
                       "time_s": baseline.elapsed_before + elapsed,
                       "charts/episodic_return": float(np.mean(self.returns)) if self.returns else math.nan,
                       "charts/episodes": len(self.returns),
                       "charts/learning_rate": self.model.policy.optimizer.param_groups[0]["lr"]}
                baseline.history.append(row)
                if log is not None:
                    log.append(row, self.lengths)
                self.returns, self.lengths = [], []
                every = baseline.config.checkpoint_every
                if every and len(baseline.history) - self.last_checkpoint >= every:
                    baseline.session_s = elapsed
                    baseline.save_checkpoint()
                    self.last_checkpoint = len(baseline.history)
            return True

    return Rows()


class A2CBaseline(SB3Baseline):
    """Stable-Baselines3's A2C on our CNN."""

    algorithm = "a2c"
    config_class = A2CConfig

    def build(self, envs):
        c = self.config
        return _sb3("A2C")("CnnPolicy", envs, learning_rate=self.learning_rate(), n_steps=c.n_steps, gamma=c.gamma,
                           gae_lambda=c.gae_lambda, ent_coef=c.ent_coef, vf_coef=c.vf_coef,
                           max_grad_norm=c.max_grad_norm, policy_kwargs=self.policy_kwargs(), seed=c.seed,
                           device=c.device, verbose=0)


class LSTMBaseline(SB3Baseline):
    """sb3-contrib's RecurrentPPO (PPO with an LSTM policy) on our CNN."""

    algorithm = "ppo-lstm"
    config_class = LSTMConfig

    def build(self, envs):
        c = self.config
        kwargs = dict(self.policy_kwargs(), lstm_hidden_size=c.lstm_hidden, shared_lstm=c.shared_lstm,
                      enable_critic_lstm=not c.shared_lstm)
        return _sb3("RecurrentPPO")("CnnLstmPolicy", envs, learning_rate=self.learning_rate(), n_steps=c.n_steps,
                                    batch_size=c.n_envs * c.n_steps // c.n_minibatches, n_epochs=c.n_epochs,
                                    gamma=c.gamma, gae_lambda=c.gae_lambda, clip_range=c.clip_coef,
                                    ent_coef=c.ent_coef, vf_coef=c.vf_coef, max_grad_norm=c.max_grad_norm,
                                    policy_kwargs=kwargs, seed=c.seed, device=c.device, verbose=0)
