"""`humanoid-walk pattern`: CoM/ZMP pattern from a desired ZMP (CSV or a paper scenario).

Writes DIR/pattern.csv (one row per input row: t, zmp_desired_x/y, zmp_x/y = the generator's
reference ZMP y(k) at the same sample, com_x/y, com_vx/vy, com_ax/ay) and DIR/metrics.json.
"""

from __future__ import annotations

import argparse
import csv
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from humanoid_walk.config import LIPM_METHODS, PatternConfig
from humanoid_walk.errors import UserError
from humanoid_walk.geometry import GRAVITY_MPS2
from humanoid_walk.output.files import atomic_dir, write_json
from humanoid_walk.pattern.design import check_poles, design
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import PatternResult, run_offline
from humanoid_walk.validators import one_of

COLUMNS = ("t", "zmp_desired_x", "zmp_desired_y", "zmp_x", "zmp_y", "com_x", "com_y",
           "com_vx", "com_vy", "com_ax", "com_ay")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--zmp-csv", metavar="IN.csv",
                     help="desired ZMP: header with t,zmp_x,zmp_y (s, m), optional single_support (0/1)")
    src.add_argument("--scenario", metavar="NAME", help="paper-fig8, paper-fig9 or paper-fig10")
    parser.add_argument("--out", metavar="DIR", required=True, help="output folder (replaced whole)")
    parser.add_argument("--method", default=PatternConfig.method,
                        help=f"{', '.join(LIPM_METHODS)} (default: %(default)s)")
    parser.add_argument("--com-height", type=float, default=0.814, metavar="M", help="z_c, metres")
    parser.add_argument("--dt", type=float, default=0.005, metavar="S", help="sampling time, seconds")
    parser.add_argument("--n-order", type=int, default=PatternConfig.n_order, metavar="N",
                        help="forthcoming samples N_order (preview length for preview control; default: %(default)s)")
    parser.add_argument("--poles", default=",".join(f"{p:g}" for p in PatternConfig.poles), metavar="P2,P3",
                        help="the two free closed-loop poles (the third cancels the stable zero; default: %(default)s)")
    parser.add_argument("--gravity", type=float, default=GRAVITY_MPS2, metavar="G", help="m/s^2")
    parser.add_argument("--preview-qe", type=float, default=PatternConfig.preview_qe, help="preview control: weight Qe")
    parser.add_argument("--preview-r", type=float, default=PatternConfig.preview_r, help="preview control: weight R")


def parse_poles(text: str) -> tuple[float, float]:
    """The --poles text "P2,P3" of `run` and `pattern`: two poles strictly inside the unit circle."""
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise UserError(f"--poles {text!r} is not two numbers P2,P3") from None
    if len(values) != 2:
        raise UserError(f"--poles {text!r} needs exactly two numbers P2,P3")
    return check_poles(values)


def read_zmp_csv(path: Path | str, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(t (N,), zmp (N, 2), single_support (N,) bool or None) from a desired-ZMP CSV."""
    path = Path(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except FileNotFoundError:
        raise UserError(f"ZMP file not found: {str(path)!r}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"cannot read ZMP file {str(path)!r}: {exc}") from None
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise UserError(f"ZMP file {str(path)!r} is empty")
    header = [h.strip() for h in rows[0]]
    for name in ("t", "zmp_x", "zmp_y"):
        if name not in header:
            raise UserError(f"ZMP file {str(path)!r} has no column {name!r} (header: {','.join(header)})")
    names = ["t", "zmp_x", "zmp_y"] + (["single_support"] if "single_support" in header else [])
    idx = [header.index(n) for n in names]
    data = rows[1:]
    if not data:
        raise UserError(f"ZMP file {str(path)!r} has no data rows")
    values = np.empty((len(data), len(names)))
    for r, row in enumerate(data):
        for j, (name, i) in enumerate(zip(names, idx)):
            line = r + 2
            if i >= len(row) or not row[i].strip():
                raise UserError(f"{path.name} line {line}: missing value in column {name!r}")
            try:
                v = float(row[i])
            except ValueError:
                raise UserError(f"{path.name} line {line}: {name} = {row[i].strip()!r} is not a number") from None
            if not math.isfinite(v):
                raise UserError(f"{path.name} line {line}: {name} = {row[i].strip()!r} is not finite")
            values[r, j] = v
    t = values[:, 0]
    zmp = values[:, 1:3]
    single = None
    if len(names) == 4:
        flags = values[:, 3]
        bad = np.flatnonzero((flags != 0) & (flags != 1))
        if bad.size:
            raise UserError(f"{path.name} line {bad[0] + 2}: single_support = {flags[bad[0]]:g} is not 0 or 1")
        single = flags.astype(bool)
    check_times(t, dt_s, path.name)
    return t, zmp, single


def check_times(t: np.ndarray, dt_s: float, where: str) -> None:
    """t strictly increasing and evenly spaced by dt_s (to 0.1 % of dt, without drift)."""
    if len(t) < 2:
        return
    steps = np.diff(t)
    if (steps <= 0).any():
        k = int(np.flatnonzero(steps <= 0)[0])
        raise UserError(f"{where}: t is not increasing at line {k + 3} (t = {t[k + 1]:g} after {t[k]:g})")
    tol = 1e-3 * dt_s
    median = float(np.median(steps))
    if abs(median - dt_s) > tol:
        raise UserError(f"{where}: t is sampled every {median:g} s, which does not match --dt {dt_s:g}")
    drift = np.abs(t - (t[0] + dt_s * np.arange(len(t))))
    if (drift > tol).any():
        k = int(np.flatnonzero(drift > tol)[0])
        raise UserError(f"{where}: t is not evenly spaced by {dt_s:g} s (line {k + 2}: t = {t[k]:g})")


def metrics(result: PatternResult, params: LipmParams, method: str, n_order: int, poles: Sequence[float],
            single: np.ndarray | None, source: str) -> dict:
    err = result.zmp_ref_m - result.zmp_desired_m
    norm = np.linalg.norm(err, axis=1)
    m = {
        "method": method,
        "errors": "y - y_d of the reference ZMP; *_m without axis: Euclidean norm over (x, y)",
        "n_order": n_order,
        "unstable_zero": params.z_u,
        "stable_zero": params.z_s,
        "poles": list(poles) if method != "preview" else None,
        "com_height_m": params.com_height_m,
        "dt_s": params.dt_s,
        "gravity_mps2": params.gravity_mps2,
        "omega_per_s": params.omega,
        "n_samples": int(len(norm)),
        "source": source,
        "max_error_m": float(norm.max()),
        "rms_error_m": float(np.sqrt(np.mean(norm ** 2))),
        "max_error_x_m": float(np.abs(err[:, 0]).max()),
        "max_error_y_m": float(np.abs(err[:, 1]).max()),
    }
    if single is not None:
        any_ss = bool(single.any())
        m["max_error_single_support_m"] = float(norm[single].max()) if any_ss else 0.0
        m["max_error_single_support_x_m"] = float(np.abs(err[single, 0]).max()) if any_ss else 0.0
        m["max_error_single_support_y_m"] = float(np.abs(err[single, 1]).max()) if any_ss else 0.0
    return m


def write_pattern_csv(path: Path, t: np.ndarray, r: PatternResult) -> None:
    table = np.column_stack([t, r.zmp_desired_m, r.zmp_ref_m, r.com_m, r.com_vel_mps, r.com_acc_mps2])
    np.savetxt(path, table, fmt="%.12g", delimiter=",", header=",".join(COLUMNS), comments="")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.experiments.paper_cases import paper_case
    from humanoid_walk.experiments.paper_loop import simulate_case

    one_of(args.method, "--method", LIPM_METHODS)
    params = LipmParams(com_height_m=args.com_height, dt_s=args.dt, gravity_mps2=args.gravity)
    poles = parse_poles(args.poles)
    d = design(args.method, params, args.n_order, poles, args.preview_qe, args.preview_r)
    if args.scenario is not None:
        case = paper_case(args.scenario, params.dt_s)
        followed = case.followed()
        t, single = followed.t_s, followed.single_support
        result = simulate_case(case, args.method, params, args.n_order, poles, args.preview_qe, args.preview_r)
        source = f"scenario {args.scenario}"
    else:
        t, zmp, single = read_zmp_csv(args.zmp_csv, params.dt_s)
        result = run_offline(d, zmp)
        source = str(args.zmp_csv)
    m = metrics(result, params, args.method, args.n_order, poles, single, source)
    with atomic_dir(args.out) as tmp:
        write_pattern_csv(tmp / "pattern.csv", t, result)
        write_json(tmp / "metrics.json", m)
    line = (f"{args.method}: {m['n_samples']} samples, max |y - y_d| {m['max_error_m'] * 1e3:.3f} mm, "
            f"rms {m['rms_error_m'] * 1e3:.3f} mm")
    if "max_error_single_support_m" in m:
        line += f", single support max {m['max_error_single_support_m'] * 1e3:.3f} mm"
    print(line)
    print(f"wrote {Path(args.out) / 'pattern.csv'} and metrics.json")
    return 0
