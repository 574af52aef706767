"""The optional `mujoco` package, imported on first use.

`nullspace.mujoco` must import (for its docs, its type stubs and `help()`) where MuJoCo is not
installed, so no module of this package imports `mujoco` at its top: every function that needs
it calls :func:`import_mujoco`, which says how to install it when it is missing.
"""

from __future__ import annotations

from typing import Any


def import_mujoco() -> Any:
    """The `mujoco` module (it ships no type information, hence ``Any``)."""
    try:
        import mujoco  # type: ignore[import-untyped]
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError(
            "nullspace.mujoco needs the `mujoco` package (Apache-2.0, 3.3 or later): "
            "pip install 'nullspace[mujoco]' or pip install mujoco"
        ) from error
    return mujoco
