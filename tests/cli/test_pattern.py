import csv
import json
import math

import numpy as np
import pytest

from humanoid_walk.cli.main import main
from humanoid_walk.cli.pattern import COLUMNS
from humanoid_walk.pattern.lipm import LipmParams

P = LipmParams(0.814, 0.005)


def write_csv(path, t, zmp, single=None, header=None):
    header = header or (["t", "zmp_x", "zmp_y"] + (["single_support"] if single is not None else []))
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for i in range(len(t)):
            row = [repr(float(t[i])), repr(float(zmp[i][0])), repr(float(zmp[i][1]))]
            if single is not None:
                row.append(int(single[i]))
            w.writerow(row)


def read_pattern(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def profile(n=900):
    t = np.arange(n) * 0.005
    zmp = np.zeros((n, 2))
    zmp[:, 0] = np.clip((t - 1.0) * 0.3, 0, 0.6)
    zmp[(t > 1.7) & (t < 2.5), 1] = 0.1
    zmp[(t > 2.7) & (t < 3.5), 1] = -0.1
    single = ((t > 1.7) & (t < 2.5)) | ((t > 2.7) & (t < 3.5))
    return t, zmp, single


def test_csv_round_trip_satisfies_eq1_and_eq14(tmp_path):
    t, zmp, single = profile()
    src = tmp_path / "in.csv"
    write_csv(src, t, zmp, single)
    out = tmp_path / "out"
    assert main(["pattern", "--zmp-csv", str(src), "--out", str(out)]) == 0
    header, data = read_pattern(out / "pattern.csv")
    assert tuple(header) == COLUMNS
    assert data.shape == (len(t), len(COLUMNS))
    col = {name: data[:, i] for i, name in enumerate(header)}
    assert np.allclose(col["t"], t, atol=1e-12)
    assert np.allclose(col["zmp_desired_x"], zmp[:, 0]) and np.allclose(col["zmp_desired_y"], zmp[:, 1])
    w2 = P.omega ** 2
    for ax in "xy":
        assert np.abs(col[f"zmp_{ax}"] - (col[f"com_{ax}"] - col[f"com_a{ax}"] / w2)).max() < 1e-9  # eq. 1
        yd = col[f"zmp_desired_{ax}"]
        ahead = np.concatenate([yd, np.full(320, yd[-1])])[320 : 320 + len(yd)]
        pred = yd - (ahead - yd) / (P.z_u ** 320 - 1)
        assert np.abs(col[f"zmp_{ax}"] - pred).max() < 1e-8  # eq. 14, well under 0.1 mm
    m = json.loads((out / "metrics.json").read_text())
    assert m["method"] == "pzcsa" and m["n_order"] == 320
    assert m["unstable_zero"] == pytest.approx(1.0175, abs=1e-4)
    err = np.hypot(col["zmp_x"] - zmp[:, 0], col["zmp_y"] - zmp[:, 1])
    assert m["max_error_m"] == pytest.approx(err.max(), abs=1e-9)
    assert m["rms_error_m"] == pytest.approx(math.sqrt(np.mean(err ** 2)), abs=1e-9)
    assert m["max_error_single_support_m"] == pytest.approx(err[single].max(), abs=1e-9)


@pytest.mark.parametrize("method", ["pzcsa-basic", "preview", "zpetc"])
def test_other_methods_and_options(tmp_path, method):
    t, zmp, _ = profile(400)
    src = tmp_path / "in.csv"
    write_csv(src, t, zmp)
    out = tmp_path / "out"
    rc = main(["pattern", "--zmp-csv", str(src), "--out", str(out), "--method", method,
               "--n-order", "100", "--poles", "0.8,0.85"])
    assert rc == 0
    m = json.loads((out / "metrics.json").read_text())
    assert m["method"] == method and m["n_order"] == 100
    assert "max_error_single_support_m" not in m  # no flag column given
    _, data = read_pattern(out / "pattern.csv")
    assert len(data) == len(t)


def test_scenario(tmp_path, capsys):
    out = tmp_path / "fig8"
    assert main(["pattern", "--scenario", "paper-fig8", "--out", str(out)]) == 0
    m = json.loads((out / "metrics.json").read_text())
    assert m["max_error_single_support_y_m"] < 1e-3
    assert "single support max" in capsys.readouterr().out


def _bad_csvs(tmp_path):
    t, zmp, _ = profile(50)
    cases = {}
    t2 = t.copy()
    t2[10], t2[11] = t2[11], t2[10]
    cases["non-monotonic"] = (dict(t=t2, zmp=zmp), [], "not increasing")
    t3 = t.copy()
    t3[20:] += 0.002
    cases["uneven"] = (dict(t=t3, zmp=zmp), [], "not evenly spaced")
    cases["dt mismatch"] = (dict(t=t * 2, zmp=zmp), [], "does not match --dt 0.005")
    z4 = zmp.copy()
    z4[7, 1] = np.nan
    cases["nan"] = (dict(t=t, zmp=z4), [], "zmp_y = 'nan' is not finite")
    cases["missing column"] = (dict(t=t, zmp=zmp, header=["t", "zmp_x", "zmp_z"]), [], "no column 'zmp_y'")
    cases["n-order"] = (dict(t=t, zmp=zmp), ["--n-order", "0"], "n_order")
    cases["dt"] = (dict(t=t, zmp=zmp), ["--dt", "0"], "dt must be")
    cases["com height"] = (dict(t=t, zmp=zmp), ["--com-height", "-0.8"], "com height")
    cases["pole"] = (dict(t=t, zmp=zmp), ["--poles", "0.9,1.0"], "pole 1.0")
    cases["pole text"] = (dict(t=t, zmp=zmp), ["--poles", "0.9"], "--poles '0.9'")
    cases["method"] = (dict(t=t, zmp=zmp), ["--method", "mpc"],
                       "--method must be one of pzcsa, pzcsa-basic, preview, zpetc, got 'mpc'")
    return cases


@pytest.mark.parametrize("case", ["non-monotonic", "uneven", "dt mismatch", "nan", "missing column",
                                  "n-order", "dt", "com height", "pole", "pole text", "method"])
def test_bad_input_exit_2_one_line_nothing_written(tmp_path, capsys, case):
    kwargs, extra, message = _bad_csvs(tmp_path)[case]
    src = tmp_path / "in.csv"
    write_csv(src, **kwargs)
    out = tmp_path / "out"
    assert main(["pattern", "--zmp-csv", str(src), "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert message in err
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["in.csv"]  # no temporary folder left behind


def test_missing_value_and_unknown_scenario(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("t,zmp_x,zmp_y\n0,0,0\n0.005,,0\n")
    assert main(["pattern", "--zmp-csv", str(src), "--out", str(tmp_path / "o")]) == 2
    assert "line 3: missing value in column 'zmp_x'" in capsys.readouterr().err
    assert main(["pattern", "--scenario", "paper-fig11", "--out", str(tmp_path / "o")]) == 2
    assert "unknown scenario 'paper-fig11'" in capsys.readouterr().err
    assert main(["pattern", "--zmp-csv", str(tmp_path / "nope.csv"), "--out", str(tmp_path / "o")]) == 2
    assert "not found" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
