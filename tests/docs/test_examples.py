"""The scripts of examples/ run as a user runs them (`python examples/NAME.py`, headless), each in
a fresh folder, and write what they say they write. The ones that simulate more than a few
seconds are slow-marked; the pattern comparison and the first walk run in the default suite."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

CASES = [
    pytest.param("01_first_walk.py", ["first_walk_zmp.png"], "ZMP error", id="first-walk"),
    pytest.param("02_generators_compared.py", ["generators_compared.png"], "advanced PZCSA", id="generators"),
    pytest.param("03_sweep_dataframe.py", ["sweep_zmp_gain.png", "sweep-zmp-gain/results.parquet"], "zmp_gain 0.6",
                 id="sweep", marks=pytest.mark.slow),
    pytest.param("04_push_in_rerun.py", ["push/recording.rrd", "push/metrics.json"], "footstep(s) moved",
                 id="push-rerun", marks=pytest.mark.slow),
]


def test_every_example_is_tested_and_jupytext_paired():
    scripts = sorted(p.name for p in EXAMPLES.glob("*.py"))
    assert scripts == sorted(c.values[0] for c in CASES)
    for name in scripts:
        text = (EXAMPLES / name).read_text()
        assert "format_name: percent" in text and "# %% [markdown]" in text, name


@pytest.mark.sim
@pytest.mark.parametrize("script, outputs, printed", CASES)
def test_example_runs(script, outputs, printed, tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg",
           "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, str(EXAMPLES / script)], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert printed in proc.stdout
    for name in outputs:
        assert (tmp_path / "runs" / "examples" / name).stat().st_size > 1000, name


NOTEBOOK_TOOLS = ("jupytext", "nbclient", "ipykernel")


@pytest.mark.sim
@pytest.mark.skipif(any(importlib.util.find_spec(m) is None for m in NOTEBOOK_TOOLS),
                    reason="the notebooks extra is not installed: pip install -e '.[notebooks]'")
def test_an_example_runs_as_a_notebook(tmp_path, monkeypatch):
    import jupytext
    import nbclient

    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    nb = jupytext.read(EXAMPLES / "02_generators_compared.py")
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert any(o.output_type == "display_data" for o in outputs)  # the figure, inline
    assert "advanced PZCSA" in "".join(o.get("text", "") for o in outputs)
    assert (tmp_path / "runs" / "examples" / "generators_compared.png").is_file()
