"""What the notebooks' graded checks use to make sure an exercise was built, not borrowed.

An exercise that says "by hand" must fail when the answer calls the library's version of the same thing (or
autograd, where the gradient is the exercise). ``disabled`` runs a block of a check with those functions replaced by
ones that raise, in the notebook's namespace and wherever ``poar_lite`` holds them, then puts everything back.
"""
from __future__ import annotations

import sys
from contextlib import contextmanager


class BorrowedError(AssertionError):
    """An exercise's answer called what it was asked to build."""


def _raiser(name: str):
    def borrowed(*args, **kwargs):
        raise BorrowedError(f"this exercise asks you to build it yourself: your answer called {name}")

    borrowed.__name__ = name.rsplit(".", 1)[-1]
    return borrowed


def _owner_and_attr(namespace: dict, name: str):
    """``"gae"`` -> (namespace, "gae"); ``"torch.autograd.grad"`` -> (the module torch.autograd, "grad")."""
    head, _, attr = name.rpartition(".")
    if not head:
        return namespace, attr
    root, *rest = head.split(".")
    owner = namespace.get(root) if root in namespace else sys.modules.get(root)
    if owner is None:
        raise ValueError(f"disabled: cannot find {root!r} (of {name!r}) in the namespace or among loaded modules")
    for part in rest:
        owner = getattr(owner, part)
    return owner, attr


def _get(owner, attr):
    return owner[attr] if isinstance(owner, dict) else getattr(owner, attr)


def _set(owner, attr, value):
    if isinstance(owner, dict):
        owner[attr] = value
    else:
        setattr(owner, attr, value)


@contextmanager
def disabled(namespace: dict, *names: str):
    """Within the block, every function named in ``names`` raises ``BorrowedError`` when called.

    ``namespace``: the notebook's ``globals()``. A plain name (``"gae"``) is replaced there and in every loaded
    ``poar_lite`` module that holds the same object; a dotted one (``"torch.Tensor.backward"``) on its owner.
    Names that the namespace does not hold are skipped, so a check may list every shortcut it knows of.
    """
    saved = []
    try:
        for name in names:
            try:
                owner, attr = _owner_and_attr(namespace, name)
                original = _get(owner, attr)
            except (KeyError, AttributeError):
                continue
            stand_in = _raiser(name)
            places = [(owner, attr)]
            if owner is namespace:  # the library's own copies of the same function
                places += [(module, attr) for key, module in list(sys.modules.items())
                           if key.split(".")[0] == "poar_lite" and getattr(module, attr, None) is original]
            for place, key in places:
                saved.append((place, key, _get(place, key)))
                _set(place, key, stand_in)
        yield
    finally:
        for place, key, original in reversed(saved):
            _set(place, key, original)
