"""`nullspace.sweep` on a Dask cluster of two worker processes gives the same table, row for
row, as `nullspace sweep` on this machine (the wall-clock column aside)."""

from __future__ import annotations

import csv
import io
import subprocess
from pathlib import Path

import pytest

import nullspace

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "robots/akasha/experiment1.toml"
GRID = ["task.gains=[0.8,0.8,0.8];[0.9,0.9,0.9]", "period=0.1;0.2", "solver=pinv;qp"]
SETS = ["duration=8"]
TIMING = "step_time_median_us"


def without_timing(text: str) -> list[list[str]]:
    rows = list(csv.reader(io.StringIO(text)))
    timing = rows[0].index(TIMING)
    return [row[:timing] + row[timing + 1:] for row in rows]


@pytest.fixture(scope="module")
def command_line_table(cli: Path, tmp_path_factory: pytest.TempPathFactory) -> str:
    out = tmp_path_factory.mktemp("sweep") / "out"
    command = [str(cli), "sweep", str(SCENARIO), "--out", str(out), "--jobs", "2"]
    for axis in GRID:
        command += ["--grid", axis]
    for assignment in SETS:
        command += ["--set", assignment]
    subprocess.run(command, check=True, capture_output=True)
    return (out / "sweep.csv").read_text()


def test_the_local_sweep_is_the_command_line_table(command_line_table: str) -> None:
    table = nullspace.sweep(SCENARIO, GRID, sets=SETS)
    assert len(table.rows) == 8
    assert without_timing(table.csv) == without_timing(command_line_table)
    # The grid as a mapping is the same grid.
    mapping = nullspace.sweep(
        SCENARIO,
        {"task.gains": [[0.8, 0.8, 0.8], [0.9, 0.9, 0.9]], "period": [0.1, 0.2],
         "solver": ["pinv", "qp"]},
        sets=SETS,
    )
    assert [row[3:-1] for row in mapping.rows] == [row[3:-1] for row in table.rows]


def test_a_dask_cluster_gives_the_same_table(command_line_table: str) -> None:
    distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        with distributed.get_task_stream(client) as stream:
            table = nullspace.sweep(SCENARIO, GRID, sets=SETS, client=client)
        # Both workers ran points: the sweep was distributed, not run on one.
        runs = [task for task in stream.data if task["key"].startswith("_row")]
        assert len(runs) == 8
        assert len({task["worker"] for task in runs}) == 2
    assert without_timing(table.csv) == without_timing(command_line_table)
    expected = without_timing(command_line_table)
    index = expected[0].index("position_violations")
    assert table.column("position_violations") == [float(row[index]) for row in expected[1:]]


def test_a_bad_point_is_an_error_naming_it() -> None:
    with pytest.raises(nullspace.ScenarioError, match="period"):
        nullspace.sweep(SCENARIO, ["period=0.1;-1"], sets=SETS)
    with pytest.raises(ValueError, match="given twice"):
        nullspace.sweep(SCENARIO, ["period=0.1", "period=0.2"])
    with pytest.raises(ValueError, match="separate values"):
        nullspace.sweep(SCENARIO, {"plant": ["exact;euler"]})
    with pytest.raises(TypeError, match="list of `KEY=VALUE`"):
        nullspace.sweep(SCENARIO, ["period=0.1"], sets="duration=1")
