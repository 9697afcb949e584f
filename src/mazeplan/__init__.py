"""mazeplan: path planning on grid maps with dynamic programming, and reward-design auto-tuning.

The public names (``__all__``) are listed in ``__init__.pyi`` and imported on first use, so that
``import mazeplan`` (and ``mazeplan --help``) does not import numba, scipy or matplotlib.

Example:
    >>> import mazeplan
    >>> mazeplan.RewardPolicy().step
    -1.0
"""

import lazy_loader

__version__ = "0.1.0"

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
