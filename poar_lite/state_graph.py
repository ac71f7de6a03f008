"""The state graph: learned states s = phi(o) projected to 2-D or 3-D with PCA, coloured by reward.

Looking at the states is how the paper diagnoses a policy (section 4.2): a reward gradient across the cloud means the
state separates good from bad places, a hole is a region of the world the encoder maps nowhere (or nobody visits),
a collapse is a cloud squeezed to a point or a line (the state stopped telling frames apart).

* ``project(states, dims)``: PCA, ``(N, D) -> (N, dims)``, and the share of variance each axis explains;
* ``plot_state_graph(ax, points, colour)``: one scatter, 2-D or 3-D;
* ``StateGraph``: a ``learn`` callback. Every ``every`` updates it encodes the frames of the rollout just collected
  (no extra environment steps) and redraws one figure: in JupyterLab the same output is updated in place; in a
  terminal (or with ``run_dir`` set) each refresh is a PNG in ``run_dir/state_graph/`` and ``finish()`` (called
  by itself after the last update) writes ``evolution.gif``. ``snapshots`` keeps the projected points of every
  refresh, so a figure of the evolution can be drawn afterwards without retraining.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from .common.vector_env import sub_envs


def project(states, dims: int = 2, reference=None):
    """PCA of ``states`` ``(N, D)`` to ``dims`` axes: ``(points (N, dims), explained variance ratio (dims,))``.

    ``reference`` ``(M, dims)``: points of an earlier projection of the same frames; each axis is flipped to agree
    with it, so that an animation does not jump when PCA's sign convention changes between refreshes.
    """
    from sklearn.decomposition import PCA

    states = np.asarray(states, dtype=np.float64)
    if states.ndim != 2 or len(states) < dims + 1:
        raise ValueError(f"states must be (N, D) with N > dims={dims}, got shape {states.shape}")
    if dims not in (2, 3):
        raise ValueError(f"dims must be 2 or 3, got {dims!r}")
    width = min(dims, states.shape[1])
    pca = PCA(n_components=width, svd_solver="full").fit(states)  # exact: no random state involved
    points = pca.transform(states)
    if width < dims:  # a state narrower than the plot: pad with zeros
        points = np.pad(points, ((0, 0), (0, dims - width)))
    ratio = np.pad(pca.explained_variance_ratio_, (0, dims - width))
    if reference is not None and len(reference) == len(points):
        signs = np.sign(np.sum(points * reference, axis=0))
        points = points * np.where(signs == 0, 1.0, signs)
    return points, ratio


def plot_state_graph(ax, points, colour, title: str = "", colour_label: str = "reward", cmap: str = "coolwarm",
                     ratio=None, vmin=None, vmax=None):
    """Scatter ``points`` ``(N, 2|3)`` coloured by ``colour`` ``(N,)`` on ``ax`` (a 3-D axes for 3 columns)."""
    points = np.asarray(points)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise ValueError(f"points must be (N, 2) or (N, 3), got shape {points.shape}")
    ax.cla()
    sc = ax.scatter(*points.T, c=colour, s=6, cmap=cmap, vmin=vmin, vmax=vmax, linewidths=0)
    names = [f"PC{i + 1}" + (f" ({ratio[i]:.0%})" if ratio is not None else "") for i in range(points.shape[1])]
    ax.set_xlabel(names[0], fontsize=8)
    ax.set_ylabel(names[1], fontsize=8)
    if points.shape[1] == 3:
        ax.set_zlabel(names[2], fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(title, fontsize=9)
    return sc


def rollout_frames(rollout, max_points: int = 1024):
    """The frames of a rollout a state graph shows: ``obs`` ``(K, *obs_shape)``, reward on arriving ``(K,)``,
    ground truth ``(K, G)`` or None; K <= ``max_points``, evenly spread over the rollout."""
    obs = rollout.obs[1:]  # frame t + 1, reached by transition t
    T, N = obs.shape[:2]
    obs = obs.reshape(T * N, *obs.shape[2:])
    rewards = rollout.env_rewards.reshape(T * N)
    gt = rollout.ground_truth
    gt = None if gt is None else gt.reshape(T * N, -1)
    keep = np.linspace(0, T * N - 1, min(max_points, T * N)).astype(int)
    return obs[keep], rewards[keep].numpy(), None if gt is None else gt[keep].numpy()


@torch.no_grad()
def encode(model, obs, batch_size: int = 512) -> np.ndarray:
    """phi of ``model`` (any poar_lite learner) on ``obs`` ``(K, *obs_shape)`` -> ``(K, D)`` numpy."""
    encoder = model.agent.encoder
    device = next(encoder.parameters(), torch.empty(0)).device
    obs = torch.as_tensor(obs)
    return torch.cat([encoder(obs[i:i + batch_size].to(device)).cpu() for i in range(0, len(obs), batch_size)]).numpy()


def robot_slice(model) -> slice:
    """Which ground-truth columns are the robot's position (the poar_lite envs say; otherwise the first two)."""
    envs = sub_envs(model.envs)
    return getattr(envs[0].unwrapped, "robot_slice", slice(0, 2)) if envs else slice(0, 2)


def _in_notebook() -> bool:
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    return is_notebook_shell(get_ipython())


def is_notebook_shell(shell) -> bool:
    """True for an IPython shell that shows rich outputs in place: a Jupyter kernel (JupyterLab, VS Code, PyCharm
    run ipykernel's ``ZMQInteractiveShell``) or Google Colab's own shell; False for a terminal IPython or None."""
    if shell is None:
        return False
    kinds = {(cls.__module__, cls.__name__) for cls in type(shell).__mro__}
    return any(name == "ZMQInteractiveShell" for _, name in kinds) or any(
        module.startswith("google.colab") for module, _ in kinds)


class StateGraph:
    """A ``learn(callback=...)`` callback drawing the state graph of the latest rollout every ``every`` updates.

    ``dims``: 2 or 3. ``state_slice``: which dims of s to project (e.g. the domain slice), default all.
    ``ground_truth``: also draw the robot's true positions, coloured the same, beside the projection.
    ``run_dir``: where PNG snapshots and the GIF go (default: the model's run folder outside a notebook;
    nothing is written in a notebook unless given). ``display``: update a notebook output in place (default: when
    running in a Jupyter kernel). The callback never stops training (it returns None).
    """

    def __init__(self, every: int = 10, dims: int = 2, state_slice: slice | None = None, ground_truth: bool = True,
                 max_points: int = 1024, run_dir: str | Path | None = None, display: bool | None = None):
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ValueError(f"every must be a positive int, got {every!r}")
        if dims not in (2, 3):
            raise ValueError(f"dims must be 2 or 3, got {dims!r}")
        self.every, self.dims, self.state_slice = every, dims, state_slice
        self.ground_truth, self.max_points = ground_truth, max_points
        self.run_dir = Path(run_dir) if run_dir is not None else None
        self.display = _in_notebook() if display is None else display
        self.snapshots: list[dict] = []
        self.seconds = 0.0  # time spent in this callback, to compare with training time
        self._fig = self._axes = self._handle = None
        self._finished = False

    # -- the callback ------------------------------------------------------------------------------------------------
    def __call__(self, model) -> None:
        import time

        start = time.perf_counter()
        if model.update % self.every == 0 or model.update == model.total_updates:
            self.snapshot(model)
            self.draw(self.snapshots[-1])
            self._publish(model)
        if model.update == model.total_updates:
            self.finish(model)
        self.seconds += time.perf_counter() - start

    def snapshot(self, model) -> dict:
        """Project the latest rollout's states and keep them in ``snapshots``; returns the new snapshot."""
        obs, rewards, gt = rollout_frames(model.last_rollout, self.max_points)
        states = encode(model, obs)
        if self.state_slice is not None:
            states = states[:, self.state_slice]
        reference = self.snapshots[-1]["points"] if self.snapshots else None
        points, ratio = project(states, self.dims, reference)
        robot = None
        if gt is not None:
            robot = gt[:, robot_slice(model)]
        snap = {"update": model.update, "step": model.global_step, "points": points.astype(np.float32),
                "ratio": ratio, "rewards": rewards.astype(np.float32),
                "robot": None if robot is None else robot.astype(np.float32)}
        self.snapshots.append(snap)
        return snap

    # -- drawing -----------------------------------------------------------------------------------------------------
    def _make_figure(self, with_truth: bool):
        import matplotlib.pyplot as plt

        cols = 2 if with_truth else 1
        fig = plt.figure(figsize=(4.2 * cols + 0.6, 3.6))
        grid = fig.add_gridspec(1, cols + 1, width_ratios=[1] * cols + [0.05])  # the last: the colour bar
        axes = [fig.add_subplot(grid[0, 0], projection="3d" if self.dims == 3 else None)]
        if with_truth:
            axes.append(fig.add_subplot(grid[0, 1]))
        axes.append(fig.add_subplot(grid[0, cols]))
        if self.display:
            plt.close(fig)  # we show it ourselves, once, and then update that output
        return fig, axes

    def draw(self, snap: dict):
        """Draw one snapshot into the callback's figure (made on first use); returns the figure."""
        with_truth = self.ground_truth and snap["robot"] is not None
        if self._fig is None:
            self._fig, self._axes = self._make_figure(with_truth)
        # symmetric limits: a reward of 0 is the colour map's neutral middle, penalties blue, rewards red
        high = max(float(np.max(np.abs(snap["rewards"]))), 1e-6)
        low = -high
        dots = plot_state_graph(self._axes[0], snap["points"], snap["rewards"], ratio=snap["ratio"], vmin=low,
                                vmax=high, title=f"learned states, update {snap['update']} (step {snap['step']:,})")
        if with_truth:
            robot = snap["robot"]
            plot_state_graph(self._axes[1], robot[:, :2], snap["rewards"], vmin=low, vmax=high,
                             title="the same frames: true robot position")
            self._axes[1].set_xlabel("x", fontsize=8)
            self._axes[1].set_ylabel("y", fontsize=8)
        colour_bar = self._axes[-1]  # one scale for both panels
        colour_bar.cla()
        self._fig.colorbar(dots, cax=colour_bar).set_label("reward on arriving", fontsize=8)
        colour_bar.tick_params(labelsize=7)
        if not self.snapshots or snap is self.snapshots[0]:
            self._fig.tight_layout()  # once: it costs as much as the drawing itself
        return self._fig

    def _publish(self, model) -> None:
        if self.display:
            from IPython.display import display

            if self._handle is None:
                self._handle = display(self._fig, display_id=True)
            else:
                self._handle.update(self._fig)
        folder = self._folder(model)
        if folder is not None:
            folder.mkdir(parents=True, exist_ok=True)
            self._fig.savefig(folder / f"update_{model.update:05d}.png", dpi=80)

    def _folder(self, model) -> Path | None:
        if self.run_dir is not None:
            return self.run_dir / "state_graph"
        if not self.display and getattr(model, "run_dir", None) is not None:
            return Path(model.run_dir) / "state_graph"
        return None

    def finish(self, model=None) -> Path | None:
        """After training: write ``evolution.gif`` from the PNG snapshots; returns its path (None if no PNGs)."""
        if self._finished:
            return None
        self._finished = True
        folder = self._folder(model) if model is not None else (self.run_dir and self.run_dir / "state_graph")
        if folder is None or not folder.is_dir():
            return None
        from PIL import Image

        frames = [Image.open(p).convert("P", palette=Image.Palette.ADAPTIVE) for p in sorted(folder.glob("update_*.png"))]
        if not frames:
            return None
        path = folder / "evolution.gif"
        frames[0].save(path, save_all=True, append_images=frames[1:], duration=400, loop=0)
        return path

    def save_snapshots(self, path: str | Path) -> Path:
        """Every snapshot's points, rewards and robot positions in one ``.npz`` (no pickles)."""
        arrays = {}
        for i, snap in enumerate(self.snapshots):
            for key in ("points", "ratio", "rewards", "robot"):
                if snap[key] is not None:
                    arrays[f"{i}_{key}"] = np.asarray(snap[key])
            arrays[f"{i}_meta"] = np.array([snap["update"], snap["step"]])
        np.savez_compressed(path, **arrays)
        return Path(path)


def load_snapshots(path: str | Path) -> list[dict]:
    """Read ``StateGraph.save_snapshots`` back (``allow_pickle=False``)."""
    with np.load(path, allow_pickle=False) as data:
        count = len({key.split("_", 1)[0] for key in data.files})
        return [{"update": int(data[f"{i}_meta"][0]), "step": int(data[f"{i}_meta"][1]),
                 "points": data[f"{i}_points"], "ratio": data[f"{i}_ratio"], "rewards": data[f"{i}_rewards"],
                 "robot": data[f"{i}_robot"] if f"{i}_robot" in data.files else None} for i in range(count)]
