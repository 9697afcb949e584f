"""Terrain types: what a cell is made of, and the built-in legend."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from mazeplan.errors import MazeplanError


@dataclass(frozen=True)
class Terrain:
    """One kind of cell.

    Attributes:
        name: Identifier used by ``--penalty NAME=R`` and ``--slip NAME=P`` (letters, digits, ``_``).
        symbol: The single character that stands for it in mazeplan's text format.
        passable: Whether a robot can enter the cell.
        penalty: Default reward earned on entering the cell (negative is a penalty).
        slip: Default probability that a move started on this cell goes sideways.
    """

    name: str
    symbol: str
    passable: bool = True
    penalty: float = 0.0
    slip: float = 0.0

    def __post_init__(self) -> None:
        if not self.name or not self.name.replace("_", "").isalnum():
            raise MazeplanError(f"terrain name {self.name!r}: expected letters, digits and '_'")
        if len(self.symbol) != 1 or self.symbol.isspace() or self.symbol in "SG%":
            raise MazeplanError(
                f"terrain {self.name!r}: symbol {self.symbol!r} must be one printable character "
                "other than 'S', 'G' and '%'"
            )
        if not math.isfinite(self.penalty):
            raise MazeplanError(f"terrain {self.name!r}: penalty must be finite, got {self.penalty}")
        if not 0.0 <= self.slip <= 1.0:
            raise MazeplanError(f"terrain {self.name!r}: slip must be in [0, 1], got {self.slip}")


FREE = Terrain("free", ".")
WALL = Terrain("wall", "#", passable=False)
SPEED_BUMP = Terrain("speed_bump", "b", penalty=-10.0)
OIL = Terrain("oil", "o", penalty=-5.0, slip=0.2)

#: The built-in terrain, in code order: code 0 is free, 1 wall, 2 speed bump, 3 oil.
DEFAULT_TERRAIN: tuple[Terrain, ...] = (FREE, WALL, SPEED_BUMP, OIL)


class Legend(Mapping[int, Terrain]):
    """An ordered, immutable mapping from terrain code to :class:`Terrain`.

    Codes are 0..n-1 in declaration order; names and symbols are unique.

    Example:
        >>> legend = Legend.default()
        >>> legend.code("oil"), legend[legend.code("oil")].symbol
        (3, 'o')
    """

    def __init__(self, terrains: Iterable[Terrain]):
        self._terrains = tuple(terrains)
        if not self._terrains:
            raise MazeplanError("a legend needs at least one terrain")
        self._by_name: dict[str, int] = {}
        self._by_symbol: dict[str, int] = {}
        for code, t in enumerate(self._terrains):
            if t.name in self._by_name:
                raise MazeplanError(f"terrain name {t.name!r} is declared twice")
            if t.symbol in self._by_symbol:
                raise MazeplanError(
                    f"terrain symbol {t.symbol!r} is used by both "
                    f"{self._terrains[self._by_symbol[t.symbol]].name!r} and {t.name!r}"
                )
            self._by_name[t.name] = code
            self._by_symbol[t.symbol] = code

    @classmethod
    def default(cls) -> Legend:
        """The built-in legend: free, wall, speed_bump, oil."""
        return cls(DEFAULT_TERRAIN)

    def __getitem__(self, code: int) -> Terrain:
        return self._terrains[code]

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(range(len(self._terrains)))

    def __len__(self) -> int:
        return len(self._terrains)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Legend) and self._terrains == other._terrains

    def __hash__(self) -> int:
        return hash(self._terrains)

    def __repr__(self) -> str:
        return f"Legend({list(self._terrains)!r})"

    @property
    def terrains(self) -> tuple[Terrain, ...]:
        """The terrain types in code order."""
        return self._terrains

    @property
    def names(self) -> tuple[str, ...]:
        """Terrain names in code order."""
        return tuple(t.name for t in self._terrains)

    def code(self, name: str) -> int:
        """The code of the terrain called ``name``; a clear error if there is none."""
        try:
            return self._by_name[name]
        except KeyError:
            raise MazeplanError(
                f"unknown terrain {name!r}; known: {', '.join(self.names)}"
            ) from None

    def code_of_symbol(self, symbol: str) -> int | None:
        """The code whose symbol is ``symbol``, or None."""
        return self._by_symbol.get(symbol)

    def extended(self, terrains: Iterable[Terrain]) -> Legend:
        """A new legend with ``terrains`` appended (replacing built-ins of the same name)."""
        extra = list(terrains)
        names = {t.name for t in extra}
        return Legend([t for t in self._terrains if t.name not in names] + extra)
