"""tracking.md: a row per case and method, errors in mm (metres marked m, none as -), and the pole
sweep."""

from __future__ import annotations

from humanoid_walk.experiments.paper_cases import paper_case, paper_params
from humanoid_walk.experiments.paper_table import Reproduction, tracking_markdown
from humanoid_walk.experiments.paper_tracking import Tracking


def test_rows_and_units():
    row = Tracking("paper-fig9", "zpetc", 33.2, float("nan"), 2.345, 40.0, 3.2e-3, 1.5e-3)
    ok = Tracking("paper-fig9", "pzcsa", 3.0e-3, 2.9e-3, 1.8, 3.1e-3, 3.2e-3, 0.0)
    rep = Reproduction(paper_params(), 320, (0.9, 0.9), rows=[row, ok], eq14={"paper-fig9": 3.05e-3},
                       pole_sweep=[((0.8, 0.8), ok)], cases={"paper-fig9": paper_case("paper-fig9")})
    text = tracking_markdown(rep)
    assert "| paper-fig9 | ZPETC | 33.2 m | - | 2.345 | 40 m | < 3.2 | no | 1.500 |" in text
    assert "| paper-fig9 | advanced PZCSA | 3.000 | 2.900 | 1.800 | 3.100 | < 3.2 | yes | 0.000 |" in text
    assert "- paper-fig9: 3.050 mm" in text and "| 0.8 | 3.000 | 1.800 |" in text
    assert "- **paper-fig9** (Fig. 9: desired ZMP positions changing): Stand at y = 0" in text
    assert "time constant 47 ms" in text  # -T / ln(0.9)
