"""timeseries.parquet as users read it: pyarrow (installed with the package), pandas (the
`analysis` extra) and polars, the same columns and values in each; NaN stays NaN."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest

from humanoid_walk.output.files import read_parquet, write_parquet

COLUMNS = {"t": np.array([0.0, 0.005, 0.01]), "zmp_measured_x": np.array([0.01, np.nan, 0.012]),
           "support": ["double", "none", "left"]}


@pytest.fixture
def table_file(tmp_path):
    path = tmp_path / "timeseries.parquet"
    write_parquet(path, COLUMNS)
    return path


def test_pyarrow_reads_the_columns_back(table_file):
    table = pq.read_table(table_file)
    assert table.column_names == ["t", "zmp_measured_x", "support"] and table.num_rows == 3
    assert table.column("support").to_pylist() == ["double", "none", "left"]
    back = read_parquet(table_file)
    np.testing.assert_array_equal(back["zmp_measured_x"], COLUMNS["zmp_measured_x"])


def test_pandas_reads_it_with_the_analysis_extra(table_file):
    pd = pytest.importorskip("pandas", reason="pip install -e '.[analysis]'")
    frame = pd.read_parquet(table_file)
    assert list(frame.columns) == ["t", "zmp_measured_x", "support"]
    assert np.isnan(frame["zmp_measured_x"][1]) and frame["support"][2] == "left"
    assert pq.read_table(table_file).to_pandas().equals(frame)


def test_polars_reads_it(table_file):
    pl = pytest.importorskip("polars")
    frame = pl.read_parquet(table_file)
    assert frame.columns == ["t", "zmp_measured_x", "support"] and frame["support"][2] == "left"
