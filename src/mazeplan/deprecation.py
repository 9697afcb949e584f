"""Old spellings of renamed public names, accepted for one release with a :class:`DeprecationWarning`."""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")


def _warn(owner: str, old: str, new: str, stacklevel: int) -> None:
    warnings.warn(f"{owner}: {old!r} is now {new!r}; the old name goes in the next release", DeprecationWarning,
                  stacklevel=stacklevel)


def renamed(**old_to_new: str) -> Callable[[T], T]:
    """Accept the keyword arguments ``old`` as their ``new`` names (and, on a class, read them as attributes).

    Example:
        >>> import warnings
        >>> @renamed(tol="theta")
        ... def run(theta=1.0):
        ...     return theta
        >>> with warnings.catch_warnings(record=True) as caught:
        ...     warnings.simplefilter("always")
        ...     run(tol=0.5), caught[0].category.__name__
        (0.5, 'DeprecationWarning')
    """

    def translate(owner: str, kwargs: dict[str, Any]) -> dict[str, Any]:
        for old, new in old_to_new.items():
            if old in kwargs:
                if new in kwargs:
                    raise TypeError(f"{owner}: give {new!r} only (its old name {old!r} as well is ambiguous)")
                _warn(owner, old, new, 4)
                kwargs[new] = kwargs.pop(old)
        return kwargs

    def wrap(target: Any) -> Any:
        if not isinstance(target, type):
            @functools.wraps(target)
            def call(*args: Any, **kwargs: Any) -> Any:
                return target(*args, **translate(target.__qualname__, kwargs))

            return call
        init = vars(target)["__init__"]

        @functools.wraps(init)
        def init_with_old_names(self: Any, *args: Any, **kwargs: Any) -> None:
            init(self, *args, **translate(target.__name__, kwargs))

        def read_old_name(self: Any, name: str) -> Any:
            if name in old_to_new:
                _warn(target.__name__, name, old_to_new[name], 3)
                return getattr(self, old_to_new[name])
            raise AttributeError(f"{target.__name__!r} object has no attribute {name!r}")

        setattr(target, "__init__", init_with_old_names)  # noqa: B010 (a method replaced on the class)
        setattr(target, "__getattr__", read_old_name)  # noqa: B010
        return target

    return wrap
