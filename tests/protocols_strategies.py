"""Hypothesis strategies for every protocol message, built from msgspec's type info,
so a new message type or field is covered without touching the tests."""

from __future__ import annotations

from typing import Any

import msgspec.inspect as mi
import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from reactive_gest.protocols.schema import message_types

_TEXT = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=40)


def _arrays() -> st.SearchStrategy[Any]:
    shapes = hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=5)
    return hnp.arrays(np.float64, shapes, elements=st.floats(allow_nan=False, width=64))


def for_type(t: mi.Type) -> st.SearchStrategy[Any]:
    """A strategy for values of one inspected type, within its constraints."""
    if isinstance(t, mi.IntType):
        return st.integers(
            t.ge if t.ge is not None else -(2**40), t.le if t.le is not None else 2**40
        )
    if isinstance(t, mi.FloatType):
        return st.floats(t.ge if t.ge is not None else -1e9, t.le if t.le is not None else 1e9)
    if isinstance(t, mi.StrType):
        return (
            _TEXT if t.max_length is None or t.max_length >= 40 else st.text(max_size=t.max_length)
        )
    if isinstance(t, mi.BoolType):
        return st.booleans()
    if isinstance(t, mi.NoneType):
        return st.none()
    if isinstance(t, mi.LiteralType):
        return st.sampled_from(t.values)
    if isinstance(t, mi.UnionType):
        return st.one_of([for_type(u) for u in t.types])
    if isinstance(t, mi.ListType):
        least = t.min_length or 0
        return st.lists(for_type(t.item_type), min_size=least, max_size=max(3, least))
    if isinstance(t, mi.DictType):
        keys = st.from_regex(r"\A[a-z]{1,6}(\.[a-z]{1,6})?\Z")
        return st.dictionaries(keys, for_type(t.value_type), max_size=3)
    if isinstance(t, mi.StructType):
        return for_struct(t.cls)
    if isinstance(t, mi.CustomType) and t.cls is np.ndarray:
        return _arrays()
    raise NotImplementedError(f"no strategy for {t}")


def for_struct(cls: Any) -> st.SearchStrategy[Any]:
    info = mi.type_info(cls)
    assert isinstance(info, mi.StructType)
    fields = {f.name: for_type(f.type) for f in info.fields if f.name != "v"}
    return st.builds(cls, **fields)


def any_message() -> st.SearchStrategy[Any]:
    return st.one_of([for_struct(cls) for cls in message_types()])
