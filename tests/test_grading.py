"""``poar_lite.grading.disabled``: a check can run an answer with the library's version of the exercise switched off."""
import pytest
import torch

import poar_lite
from poar_lite import gae
from poar_lite.grading import BorrowedError, disabled


def test_a_disabled_name_raises_in_the_namespace_and_in_the_library_and_comes_back():
    namespace = {"gae": gae, "torch": torch}

    def borrowing_answer():
        return namespace["gae"]

    with disabled(namespace, "gae", "torch.Tensor.backward", "not_there"):
        with pytest.raises(BorrowedError, match="gae"):
            namespace["gae"]()
        with pytest.raises(BorrowedError, match="gae"):
            poar_lite.gae()
        with pytest.raises(BorrowedError, match="gae"):
            poar_lite.ppo.gae()
        with pytest.raises(BorrowedError, match="backward"):
            torch.ones(1, requires_grad=True).sum().backward()
        assert torch.ones(2).sum() == 2  # the rest of torch works
    assert namespace["gae"] is gae and poar_lite.gae is gae and poar_lite.ppo.gae is gae
    x = torch.ones(1, requires_grad=True)
    (2 * x).sum().backward()
    assert x.grad.item() == 2


def test_everything_is_put_back_when_the_block_raises():
    namespace = {"gae": gae}
    with pytest.raises(ZeroDivisionError):
        with disabled(namespace, "gae"):
            1 / 0
    assert namespace["gae"] is gae and poar_lite.gae is gae


def test_an_unknown_owner_is_an_error():
    with pytest.raises(ValueError, match="nowhere"):
        with disabled({}, "nowhere.f"):
            pass


class _Base:
    def inherited(self):
        return "base"


class _Owner(_Base):
    def __init__(self, value=1):
        self.value = value

    @classmethod
    def make(cls):
        return cls(2)

    @property
    def doubled(self):
        return 2 * self.value


def test_on_a_class_init_classmethods_properties_and_inherited_methods_raise_and_come_back_as_they_were():
    namespace = {"_Owner": _Owner}
    entries = dict(vars(_Owner))
    with disabled(namespace, "_Owner.__init__", "_Owner.make", "_Owner.doubled", "_Owner.inherited"):
        with pytest.raises(BorrowedError, match="__init__"):
            _Owner()
        with pytest.raises(BorrowedError, match="make"):
            _Owner.make()
        instance = object.__new__(_Owner)
        instance.value = 3
        with pytest.raises(BorrowedError, match="doubled"):
            instance.doubled  # noqa: B018  (reading the property is what raises)
        with pytest.raises(BorrowedError, match="inherited"):
            instance.inherited()
    assert dict(vars(_Owner)) == entries  # the classmethod and the property as stored, nothing added
    assert _Owner.make().doubled == 4 and _Owner().inherited() == "base"
