"""What the notebooks' graded checks use to make sure an exercise was built, not borrowed.

An exercise that says "by hand" must fail when the answer calls the library's version of the same thing (or
autograd, where the gradient is the exercise). ``disabled`` runs a block of a check with those functions replaced by
ones that raise, in the notebook's namespace and wherever ``poar_lite`` holds them, then puts everything back.
"""
from __future__ import annotations

import inspect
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


_INHERITED = object()  # a class attribute that the class inherits: put back by deleting the stand-in


def _get(owner, attr):
    """What to put back: a class's own entry as stored (a classmethod or a property stays one), else the value."""
    if isinstance(owner, dict):
        return owner[attr]
    if isinstance(owner, type):
        inspect.getattr_static(owner, attr)  # AttributeError if the class has no such attribute at all
        return vars(owner)[attr] if attr in vars(owner) else _INHERITED
    return getattr(owner, attr)


def _set(owner, attr, value):
    if isinstance(owner, dict):
        owner[attr] = value
    elif value is _INHERITED:
        delattr(owner, attr)
    else:
        setattr(owner, attr, value)


@contextmanager
def disabled(namespace: dict, *names: str):
    """Within the block, every function named in ``names`` raises ``BorrowedError`` when called.

    ``namespace``: the notebook's ``globals()``. A plain name (``"gae"``) is replaced there and in every loaded
    ``poar_lite`` module that holds the same object; a dotted one (``"torch.Tensor.backward"``) on its owner. On a
    class, a method, classmethod or ``__init__`` raises when called, a property when read
    (``"Demonstrations.episode_returns"``), and the class's own entries are put back as they were.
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
            if isinstance(owner, type) and isinstance(inspect.getattr_static(owner, attr), property):
                stand_in = property(stand_in)  # a property raises when it is read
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
