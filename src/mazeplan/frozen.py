"""An immutable, hashable, picklable mapping for the named weights of frozen dataclasses."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any


class FrozenDict(Mapping[str, float]):
    """A read-only dict (``types.MappingProxyType`` cannot be pickled, so process pools and Ray
    could not ship reward policies).

    Example:
        >>> import pickle
        >>> d = FrozenDict({"oil": -5.0})
        >>> pickle.loads(pickle.dumps(d)) == {"oil": -5.0}, hash(d) == hash(FrozenDict(oil=-5.0))
        (True, True)
    """

    __slots__ = ("_data",)

    def __init__(self, *args: Any, **kwargs: float):
        self._data: dict[str, float] = dict(*args, **kwargs)

    def __getitem__(self, key: str) -> float:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __hash__(self) -> int:
        return hash(tuple(sorted(self._data.items())))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Mapping) and dict(self._data) == dict(other)

    def __repr__(self) -> str:
        return repr(self._data)

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenDict, (self._data,))
