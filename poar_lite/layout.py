"""A state layout: which SRL priors act on which slice of the state s, and with which weight w_x.

* ``split``: each prior gets its own slice of s, so priors with different loss sizes cannot crowd each other out
  (the paper's motivation); reconstruction always decodes from *all* of s;
* ``combined``: every prior sees all of s; the slice sizes are then irrelevant, only ``state_dim`` counts.

The original command line spells a layout as ``name:weight:dim`` items, a dim of ``-1`` sharing the previous item's
slice::

    autoencoder:1:200 reward:5:-1 inverse:2:20 forward:1:10
    -> autoencoder s[0:200], reward s[0:200], inverse s[200:220], forward s[220:230]; state_dim 230

Priors: ``autoencoder`` (alias ``reconstruction``), ``forward``, ``inverse``, ``reward``, ``domain`` (alias
``domain_resemblance``, the MMD to expert coordinates: its dim must be the coordinates' dim) and ``self_predictive``
(alias ``spr``, K-step prediction of a moving-average encoder's states, ``self_predictive.py``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

#: the original's split layout, POAR's and the decoupled baseline's default
DEFAULT_LAYOUT = "autoencoder:1:200 reward:5:-1 inverse:2:20 forward:1:10"
PRIOR_NAMES = ("autoencoder", "forward", "inverse", "reward", "domain", "self_predictive")
PRIOR_ALIASES = {"reconstruction": "autoencoder", "domain_resemblance": "domain", "spr": "self_predictive"}
LAYOUT_MODES = ("split", "combined")
SHARE_PREVIOUS = -1


@dataclass(frozen=True)
class PriorSpec:
    """One prior in a layout: its ``name``, loss weight w_x >= 0, and slice width ``dim`` (-1: the previous slice;
    ``None``: only allowed in a combined layout, where widths do not matter)."""

    name: str
    weight: float = 1.0
    dim: int | None = None

    def __str__(self) -> str:
        weight = f"{self.weight:g}" if isinstance(self.weight, (int, float)) else str(self.weight)
        return f"{self.name}:{weight}" + ("" if self.dim is None else f":{self.dim}")


def parse_item(text: str, index: int) -> PriorSpec:
    """One ``name:weight:dim`` item (``index``: its place in the layout, for the error message) as a PriorSpec."""
    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ValueError(f"layout item {index} '{text}': expected name:weight:dim (or name:weight), e.g. 'forward:1:10'")
    name, weight_text = parts[0], parts[1]
    try:
        weight = float(weight_text)
    except ValueError:
        raise ValueError(f"layout item {index} '{text}': weight must be a number, got '{weight_text}'") from None
    dim = None
    if len(parts) == 3:
        try:
            dim = int(parts[2])
        except ValueError:
            raise ValueError(
                f"layout item {index} '{text}': dim must be an integer (or -1 to share the previous slice), "
                f"got '{parts[2]}'") from None
    return PriorSpec(name.strip(), weight, dim)


class StateLayout:
    """Which priors act on which slice of the state; validated on construction.

    ``priors``: ``PriorSpec`` items (or a string in the ``name:weight:dim`` form, see ``parse``); ``mode``: "split" or
    "combined"; ``state_dim``: the state size. In split mode it must equal the sum of the dims (left out, it is that
    sum); in combined mode it is required unless every item has a dim, in which case it defaults to their sum.
    After construction: ``state_dim``, ``names``, ``weights`` {name: w}, ``slices`` {name: slice}.
    """

    def __init__(self, priors: Sequence[PriorSpec] | str, mode: str = "split", state_dim: int | None = None):
        if isinstance(priors, str):
            priors = [parse_item(item, i) for i, item in enumerate(priors.split(), start=1)]
        if mode not in LAYOUT_MODES:
            raise ValueError(f"layout mode must be one of {LAYOUT_MODES}, got {mode!r}")
        priors = tuple(priors)
        if not priors:
            raise ValueError("layout has no priors: give at least one item such as 'autoencoder:1:16'")
        self.mode = mode
        # errors quote each item as it was given, before aliases are resolved
        labels = [f"layout item {i} '{spec}'" for i, spec in enumerate(priors, start=1)]
        checked = []
        for label, spec in zip(labels, priors):
            spec = self._check_item(spec, label)
            if any(spec.name == seen.name for seen in checked):
                raise ValueError(f"{label}: prior '{spec.name}' appears twice; give each prior once")
            checked.append(spec)
        self.priors = tuple(checked)

        # slices in declaration order; -1 reuses the previous item's
        dims, slices, start, previous = [], {}, 0, None
        for label, spec in zip(labels, self.priors):
            if spec.dim == SHARE_PREVIOUS:
                if previous is None:
                    raise ValueError(f"{label}: dim -1 shares the previous item's slice, "
                                     "but there is no previous item")
                slices[spec.name] = previous
            elif spec.dim is not None:
                previous = slice(start, start + spec.dim)
                slices[spec.name] = previous
                start += spec.dim
                dims.append(spec.dim)
            elif mode == "split":
                raise ValueError(f"{label}: a split layout needs a dim for every prior "
                                 "(name:weight:dim)")
        declared = sum(dims)

        if state_dim is not None and (isinstance(state_dim, bool) or not isinstance(state_dim, (int, np.integer))
                                      or state_dim < 1):
            raise ValueError(f"state_dim must be a positive integer, got {state_dim!r}")
        if mode == "split":
            if state_dim is not None and state_dim != declared:
                raise ValueError(f"state_dim is {state_dim} but the split layout's dims sum to {declared} "
                                 f"({' '.join(map(str, self.priors))}); make them agree or leave state_dim out")
            self.state_dim = declared
            self.slices = slices
        else:
            if state_dim is None:
                if any(spec.dim is None for spec in self.priors) or declared == 0:
                    raise ValueError("a combined layout needs state_dim (or a dim on every item, summed)")
                state_dim = declared
            self.state_dim = int(state_dim)
            everything = slice(0, self.state_dim)
            self.slices = {spec.name: everything for spec in self.priors}
        self.names = tuple(spec.name for spec in self.priors)
        self.weights = {spec.name: spec.weight for spec in self.priors}

    @staticmethod
    def _check_item(spec: PriorSpec, label: str) -> PriorSpec:
        if not isinstance(spec, PriorSpec):
            raise ValueError(f"{label} must be a PriorSpec(name, weight, dim)")
        name = PRIOR_ALIASES.get(str(spec.name).lower(), str(spec.name).lower())
        if name not in PRIOR_NAMES:
            raise ValueError(f"{label}: unknown prior '{spec.name}'; known priors: {', '.join(PRIOR_NAMES)}")
        weight = spec.weight
        if isinstance(weight, bool) or not isinstance(weight, (int, float, np.number)) or not math.isfinite(weight):
            raise ValueError(f"{label}: weight must be a finite number >= 0, got {weight!r}")
        if weight < 0:
            raise ValueError(f"{label}: weight must be >= 0, got {weight:g}")
        dim = spec.dim
        if dim is not None:
            if isinstance(dim, bool) or not isinstance(dim, (int, np.integer)):
                raise ValueError(f"{label}: dim must be an integer (or -1 to share the previous slice), got {dim!r}")
            if dim == 0 or dim < SHARE_PREVIOUS:
                raise ValueError(f"{label}: dim must be a positive integer or -1, got {dim}")
            dim = int(dim)
        return PriorSpec(name, float(weight), dim)

    @classmethod
    def parse(cls, text: str, mode: str = "split", state_dim: int | None = None) -> "StateLayout":
        """``"autoencoder:1:200 reward:5:-1 inverse:2:20 forward:1:10"`` -> a ``StateLayout``."""
        if not isinstance(text, str):
            raise ValueError(f"layout text must be a string of name:weight:dim items, got {text!r}")
        return cls(text, mode, state_dim)

    def __contains__(self, name: str) -> bool:
        return name in self.weights

    def __repr__(self) -> str:
        spans = ", ".join(f"{n}[{s.start}:{s.stop}] x{self.weights[n]:g}" for n, s in self.slices.items())
        return f"StateLayout({self.mode}, state_dim={self.state_dim}: {spans})"
