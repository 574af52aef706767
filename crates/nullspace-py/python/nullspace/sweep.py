"""Sweeps of a scenario over a grid of overrides, in this process or on a Dask cluster.

A point of the grid is one run of the scenario with one value of every key, the first key
varying slowest, exactly as ``nullspace sweep --grid KEY=V1;V2;...`` runs it; every row of the
table is computed by the same Rust code as the command line's ``sweep.csv``, so a sweep on a
cluster gives the same table, row for row, as the command line on one machine (the wall-clock
column ``step_time_median_us`` aside).

>>> table = sweep("robots/akasha/experiment1.toml", {"task.gains": ["[0.8,0.8,0.8]", "[0.9,0.9,0.9]"]})
>>> len(table.rows)
2
"""

from __future__ import annotations

import csv
import io
import json
import os
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Sequence, Union

from . import _core

Grid = Union[Mapping[str, Sequence[Any]], Sequence[str]]


def _literal(value: Any) -> str:
    """A grid value as the command line writes it: strings as given, numbers and lists as TOML."""
    if isinstance(value, str):
        if ";" in value or ("," in value and not value.lstrip().startswith(("[", "{", '"', "'"))):
            raise ValueError(
                f"grid value {value!r}: `;` and a `,` outside brackets separate values; "
                "give each value as its own list entry"
            )
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if hasattr(value, "tolist"):
        value = value.tolist()
    return json.dumps(value, separators=(",", ":"))


def grid_arguments(grid: Grid) -> list[str]:
    """The grid as ``--grid`` arguments: ``KEY=V1;V2;...``, one per key."""
    if isinstance(grid, Mapping):
        return [f"{key}=" + ";".join(_literal(v) for v in values) for key, values in grid.items()]
    if isinstance(grid, str):
        return [grid]
    return list(grid)


@dataclass(frozen=True)
class SweepTable:
    """The table of a sweep: ``sweep.csv`` as text, and by row and column."""

    csv: str
    """``sweep.csv``, as ``nullspace sweep`` writes it."""

    @property
    def columns(self) -> list[str]:
        """The header: ``point``, ``folder``, the grid keys, then the metrics."""
        return next(csv.reader(io.StringIO(self.csv)))

    @property
    def rows(self) -> list[list[str]]:
        """One list of cells per point, in index order (cells as written in the CSV)."""
        return list(csv.reader(io.StringIO(self.csv)))[1:]

    def column(self, name: str) -> list[Optional[float]]:
        """The values of a metric column (None where a run does not define it)."""
        index = self.columns.index(name)
        return [float(row[index]) if row[index] != "" else None for row in self.rows]

    def to_dicts(self) -> list[dict[str, str]]:
        """One dict per point, column name to cell."""
        return [dict(zip(self.columns, row)) for row in self.rows]


def _row(scenario: str, grid: list[str], index: int, sets: list[str]) -> str:
    # A top-level function so that Dask can send it to worker processes by reference.
    from . import _core as core

    return core.sweep_row(scenario, grid, index, sets)


def sweep(
    scenario: Union[str, os.PathLike[str]],
    grid: Grid,
    *,
    sets: Sequence[str] = (),
    client: Any = None,
) -> SweepTable:
    """Runs every point of ``grid`` on ``scenario`` and gathers one table.

    ``grid`` maps each ``--set`` key to its values (``{"period": [0.1, 0.2]}``), or is a list of
    ``KEY=V1;V2;...`` strings as ``nullspace sweep --grid`` takes them. ``sets`` are overrides
    applied to every point. With ``client`` (a ``dask.distributed.Client``) the points run on
    its workers, each a scenario run in Rust; the scenario file (and the robot it names) must be
    readable at the same path on every worker. Without it they run here, one after another.
    """
    if isinstance(sets, str):
        raise TypeError("sets: give a list of `KEY=VALUE` strings, not one string")
    # Workers resolve paths against their own working directory: send an absolute one.
    path = os.path.abspath(os.fspath(scenario))
    arguments = grid_arguments(grid)
    header = _core.sweep_header(arguments)
    count = len(_core.sweep_points(arguments))
    sets = list(sets)
    if client is None:
        rows = [_row(path, arguments, i, sets) for i in range(count)]
    else:
        futures = client.map(
            _row,
            [path] * count,
            [arguments] * count,
            list(range(count)),
            [sets] * count,
            pure=False,
        )
        rows = client.gather(futures)
    return SweepTable(header + "".join(rows))
