"""One colour per method in every figure of the course and of ``python -m poar_lite results``.

Okabe and Ito's colour-blind-safe set, and for notebook 11's methods four from Paul Tol's "muted" set. A variant of a method (``poar-split_srl=constant``, a tuned
``ppo-pixels_e10m8_lr0.00025``) takes its method's colour; figures tell variants apart by line style.
"""
from __future__ import annotations

#: method -> colour, in the order the course meets them
METHOD_COLORS = {
    "ppo-pixels": "#0072B2",  # blue
    "ppo-gt": "#009E73",  # green
    "decoupled-split": "#E69F00",  # orange
    "decoupled-combined": "#F0E442",  # yellow
    "poar-split": "#D55E00",  # vermillion
    "poar-combined": "#CC79A7",  # pink
    "a2c-pixels": "#56B4E9",  # sky blue
    "ppo-lstm-pixels": "#000000",  # black
    "ppo-pixels-drac": "#332288",  # indigo
    "ppo-pixels-naive": "#882255",  # wine
    "poar-split-spr": "#44AA99",  # teal
    "poar-split-drac": "#999933",  # olive
}
EXPERT_COLOR = "#999999"
OTHER_COLOR = "#7F7F7F"


def color_of(label: str) -> str:
    """The colour of ``label``'s method: the longest method name that ``label`` starts with."""
    matches = [name for name in METHOD_COLORS if label == name or label.startswith(name + "_")]
    return METHOD_COLORS[max(matches, key=len)] if matches else OTHER_COLOR
