"""``njit`` whose on-disk cache falls back to a temporary folder, or to no cache, instead of failing.

numba's ``@njit(cache=True)`` raises ``RuntimeError: cannot cache function ...: no locator
available`` when it finds no writable cache folder: neither beside the source (a read-only
install) nor under ``$HOME`` (an unwritable or missing home), nor ``NUMBA_CACHE_DIR``. The
kernels then cannot even be imported. :func:`njit` here is numba's, except that in that case it
points numba's cache at a folder under the temporary directory, or compiles without a cache if
that fails too, and says so once with a :class:`JitCacheWarning`.
"""

from __future__ import annotations

import os
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
import numba.core.config

config: Any = numba.core.config

_NO_LOCATOR = "no locator available"
_warned = False


class JitCacheWarning(UserWarning):
    """The compiled kernels are cached in a temporary folder, or not at all."""


def fallback_folder() -> Path:
    """The temporary cache folder used when numba finds no writable one (one per user)."""
    return Path(tempfile.gettempdir()) / f"mazeplan-numba-cache-{os.getuid() if hasattr(os, 'getuid') else 0}"


def _warn_once(message: str) -> None:
    global _warned
    if not _warned:
        _warned = True
        warnings.warn(message, JitCacheWarning, stacklevel=4)


def _usable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def njit(*args: Any, **options: Any) -> Any:
    """``numba.njit`` with the cache fallback; used as ``@njit(cache=True, ...)`` or ``@njit``.

    Example:
        >>> njit(lambda x: 2 * x)(21)  # a function with no source file cannot be cached at all
        42
    """
    if args and callable(args[0]):
        return njit(**options)(args[0])

    def decorate(fn: Callable[..., Any]) -> Any:
        if not options.get("cache"):
            return numba.njit(*args, **options)(fn)
        try:
            return numba.njit(*args, **options)(fn)
        except RuntimeError as err:
            if _NO_LOCATOR not in str(err):
                raise
        folder = fallback_folder()
        if not config.CACHE_DIR and _usable(folder):
            config.CACHE_DIR = str(folder)
            try:
                compiled = numba.njit(*args, **options)(fn)
            except RuntimeError as err:
                if _NO_LOCATOR not in str(err):
                    raise
                config.CACHE_DIR = ""
            else:
                _warn_once(f"neither the install folder nor $HOME is writable: compiled kernels are cached in "
                           f"{folder} (set NUMBA_CACHE_DIR to choose the folder)")
                return compiled
        _warn_once(f"cannot cache {fn.__qualname__}: no writable folder for numba's cache (install folder, $HOME, "
                   "NUMBA_CACHE_DIR or the temporary folder): the kernels are compiled again in every process")
        return numba.njit(*args, **{**options, "cache": False})(fn)

    return decorate


__all__ = ["JitCacheWarning", "fallback_folder", "njit"]
