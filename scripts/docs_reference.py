"""The generated reference pages of the documentation site, written from the code at build time.

Each function returns one Markdown page from the one place its subject is defined, so that the
site cannot drift from the code:

- `cli_markdown`: every command and option, walked from `humanoid_walk.cli.main.build_parser()`;
- `config_markdown`: every table and key of a run's config.toml with its type, default, rule
  and attribute docstring, from the dataclasses of `humanoid_walk.config` (docstrings read with
  `ast`, rules with `validators.field_rule`);
- `files_markdown`: the tables and keys of robot description files (`robot.description`'s
  dataclasses and key lists), plan files (`plan.plan_file`) and each `[generator]` kind's
  parameters (the signatures of `plan.generators`), and the tables of sweep files
  (`experiments.sweep_file`);
- `columns_markdown`: the columns of timeseries.parquet, named by `runner.columns`;
- `metrics_markdown`: the fields of metrics.json, named by `experiments.check_suite` (what a
  suite's `expect` may name);
- `results_markdown`: the README's table of results/ and their commands, and every figure.

The columns, metrics and plan keys have no per-name docstring in the code, so their descriptions
are the tables below (taken from the README); their pages raise when a name
in the code has no description or a description names nothing in the code, which fails the
site's strict build. `python scripts/docs_reference.py OUT_DIR` writes the pages without mkdocs.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import re
import sys
import textwrap
import typing
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
"""The repository (README.md, results/)."""

UNIT_SUFFIXES = {"_m": "m", "_s": "s", "_n": "N", "_rad": "rad", "_deg": "deg", "_mps": "m/s",
                 "_mps2": "m/s²", "_mps3": "m/s³", "_kg": "kg", "_us": "µs", "_rel": "ratio", "_fraction": "ratio"}
"""Name endings that state a unit (the project's convention: units in names)."""

COLUMNS = {
    "t": ("s", "simulated time of the control tick"),
    "base_x": ("m", "floating base position"), "base_y": ("m", ""), "base_z": ("m", ""),
    "base_qw": ("", "floating base orientation, quaternion w x y z"), "base_qx": ("", ""), "base_qy": ("", ""),
    "base_qz": ("", ""),
    "com_x": ("m", "simulated centre of mass"), "com_y": ("m", ""), "com_z": ("m", ""),
    "com_vx": ("m/s", "simulated CoM velocity"), "com_vy": ("m/s", ""), "com_vz": ("m/s", ""),
    "zmp_measured_x": ("m", "ZMP measured from the contact forces (NaN without contact)"),
    "zmp_measured_y": ("m", ""),
    "zmp_margin_m": ("m", "signed distance of the measured ZMP to the support polygon's edge, > 0 inside"),
    "fz_left": ("N", "normal contact force of each foot"), "fz_right": ("N", ""),
    "cop_left_x": ("m", "centre of pressure of each foot (NaN when the foot is unloaded)"),
    "cop_left_y": ("m", ""), "cop_right_x": ("m", ""), "cop_right_y": ("m", ""),
    "left_sole_x": ("m", "simulated sole frame pose (position, yaw)"), "left_sole_y": ("m", ""),
    "left_sole_z": ("m", ""), "left_sole_yaw": ("rad", ""), "right_sole_x": ("m", ""), "right_sole_y": ("m", ""),
    "right_sole_z": ("m", ""), "right_sole_yaw": ("rad", ""),
    "trunk_tilt_rad": ("rad", "angle of the trunk's z axis from the vertical"),
    "support": ("text", "measured contact: double, left, right or none"),
    "zmp_desired_x": ("m", "desired ZMP from the footsteps (the generator's input)"), "zmp_desired_y": ("m", ""),
    "zmp_ref_x": ("m", "the pattern generator's reference ZMP"), "zmp_ref_y": ("m", ""),
    "com_ref_x": ("m", "the pattern's reference CoM"), "com_ref_y": ("m", ""), "com_ref_z": ("m", ""),
    "com_cmd_x": ("m", "CoM target after the stabilizer's offset"), "com_cmd_y": ("m", ""),
    "left_sole_planned_x": ("m", "planned sole pose at the whole-body solves"), "left_sole_planned_y": ("m", ""),
    "left_sole_planned_z": ("m", ""), "left_sole_planned_yaw": ("rad", ""), "right_sole_planned_x": ("m", ""),
    "right_sole_planned_y": ("m", ""), "right_sole_planned_z": ("m", ""), "right_sole_planned_yaw": ("rad", ""),
    "f_left_x": ("N", "contact force of each foot, world frame"), "f_left_y": ("N", ""), "f_left_z": ("N", ""),
    "f_right_x": ("N", ""), "f_right_y": ("N", ""), "f_right_z": ("N", ""),
    "zmp_error_m": ("m", "distance of the measured ZMP from the reference ZMP"),
    "dcm_x": ("m", "measured DCM at footstep adaptation's checks"), "dcm_y": ("m", ""),
    "cp_check_x": ("m", "footstep adaptation's checked point (the DCM offset put on the support sole)"),
    "cp_check_y": ("m", ""),
    "cp_margin_m": ("m", "signed distance of the checked point to the support sole's edge, > 0 inside"),
    "zmp_cmd_x": ("m", "ZMP the stabilizer commands (reference plus its offset)"), "zmp_cmd_y": ("m", ""),
    "dcm_measured_x": ("m", "measured DCM c + c'/omega of the simulated CoM"), "dcm_measured_y": ("m", ""),
    "dcm_ref_x": ("m", "the reference's DCM"), "dcm_ref_y": ("m", ""),
    "support_planned": ("text", "planned support: double, left or right"),
}
"""Unit and description of every timeseries.parquet column ("" continues the row above)."""

METRICS = {
    "status": "what happened, in one word: ok, zmp_outside, incomplete, fell, failed (error: a case raised)",
    "error": "a sweep's or suite's row: why the status is not ok",
    "robot": "robot name", "scenario": "scenario name", "method": "pattern generator",
    "stabilizer": "on or off", "version": "package version",
    "fell": "the fall check stopped the run", "fall_time_s": "simulated time of the fall",
    "fall_reason": "why the fall check fired", "failed": "the run stopped without a fall",
    "failure": "why it stopped (e.g. an infeasible whole-body IK)",
    "sim_time_s": "simulated time", "wall_time_s": "wall time of the simulation (`run_walk`)",
    "real_time_factor": "simulated over wall time of `run_walk`",
    "steps_planned": "footsteps in the plan", "steps_completed": "footsteps landed",
    "distance_m": "distance walked by the soles' midpoint",
    "foot_placement_error_max_m": "largest distance of a landed foot from its plan",
    "foot_height_error_max_m": "largest height error of a landed sole (walks on a terrain only)",
    "zmp_error_rms_m": "RMS of measured minus reference ZMP, ticks with contact",
    "zmp_error_max_m": "largest measured minus reference ZMP",
    "zmp_error_cmd_rms_m": "RMS of measured minus commanded ZMP",
    "zmp_error_cmd_max_m": "largest measured minus commanded ZMP",
    "dcm_error_rms_m": "RMS of measured minus reference DCM", "dcm_error_max_m": "largest measured minus reference DCM",
    "zmp_inside_fraction": "share of ticks with contact whose measured ZMP is inside the support polygon",
    "zmp_inside_fraction_single_support": "the same over planned single-support ticks",
    "zmp_margin_min_single_support_m": "smallest margin in planned single support (<= 0: zmp_outside)",
    "zmp_margin_min_m": "smallest margin of the run",
    "com_error_rms_m": "RMS of simulated minus reference CoM", "com_jerk_rms_mps3": "RMS jerk of the commanded CoM",
    "ticks": "control ticks", "wall_per_tick_us": "wall time per control tick",
    "loop_wall_time_s": "wall time of the walking loop",
    "torque_saturation_worst_joint": "joint at its effort limit most often",
    "torque_saturation_worst_fraction": "share of ticks that joint is at its limit",
    "joint_stop_worst_joint": "joint at its position limit most often (none: no joint reached one)",
    "joint_stop_worst_fraction": "share of ticks that joint is at its position limit",
    "steps_adapted": "footsteps moved by footstep adaptation", "adaptations": "adaptations made",
    "step_displacement_max_m": "largest distance of a footstep from the original plan",
    "cp_margin_min_m": "smallest capture-point margin",
    "control_dt_s": "control tick (standing)", "timestep_s": "physics step (standing)",
    "mass_kg": "robot mass", "mass_scale": "deliberate mass error (1: exact)", "settle_s": "settling time",
    "com_drift_after_settle_m": "largest CoM drift after settling (standing)",
    "zmp_com_offset_max_m": "largest measured ZMP to CoM projection distance after settling (standing)",
    "fz_total_error_max_rel": "largest relative error of the total normal force against m g (standing)",
    "double_support_fraction": "share of ticks in double support (standing)",
    "execute_wall_time_s": "the whole command's wall time but the interpreter start",
    "record_wall_time_s": "wall time of writing the recording",
    "record_overhead_fraction": "recording wall time over simulation wall time",
    "video_wall_time_s": "wall time of the video",
}
"""Description of every metrics.json field a suite's `expect` may name."""


def unit_of(name: str) -> str:
    """The unit a name's ending states ("" when none: a count, a flag, a text or a ratio)."""
    for suffix in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return UNIT_SUFFIXES[suffix]
    return ""


def _cell(text: object) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


# ---- command line ------------------------------------------------------------------------------
def _option_row(action: argparse.Action) -> str:
    names = ", ".join(f"`{n}`" for n in action.option_strings) or f"`{action.metavar or action.dest}`"
    if action.option_strings and action.nargs != 0:
        names += f" `{action.metavar or action.dest.upper()}`"
    choices = ", ".join(f"`{c}`" for c in action.choices) if action.choices else ""
    default = "" if action.default in (None, argparse.SUPPRESS, False) or action.nargs == 0 else f"`{action.default}`"
    helptext = (action.help or "").replace("%(default)s", str(action.default))
    return f"| {names} | {_cell(choices)} | {_cell(default)} | {_cell(helptext)} |"


def _parser_section(parser: argparse.ArgumentParser, title: str) -> list[str]:
    out = [f"## `{title}`", "", parser.description or "", "", "```text", parser.format_usage().strip(), "```", ""]
    rows = [_option_row(a) for a in parser._actions if not isinstance(a, (argparse._HelpAction,
                                                                           argparse._SubParsersAction))]
    if rows:
        out += ["| argument | choices | default | what |", "|---|---|---|---|", *rows, ""]
    return out


def cli_markdown() -> str:
    """Every command of `humanoid-walk` with its usage and options, from the argparse parser."""
    from humanoid_walk.cli.main import build_parser

    parser = build_parser()
    out = ["# Command line", "", "Generated from `humanoid_walk.cli.main.build_parser()` at build time: "
           "`humanoid-walk COMMAND --help` prints the same.", "", *_parser_section(parser, "humanoid-walk")]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out += _parser_section(sub, f"humanoid-walk {name}")
    return "\n".join(out) + "\n"


# ---- run configuration -------------------------------------------------------------------------
def attribute_docstrings(cls: type) -> dict[str, str]:
    """{field: docstring} of a class's attribute docstrings (a string right after `name: type = ...`)."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    body = tree.body[0].body  # type: ignore[attr-defined]
    out = {}
    for node, after in zip(body, body[1:]):
        if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and isinstance(after, ast.Expr)
                and isinstance(after.value, ast.Constant) and isinstance(after.value.value, str)):
            out[node.target.id] = inspect.cleandoc(after.value.value)
    return out


def _rule_text(cls: type, name: str) -> str:
    from humanoid_walk.validators import field_rule

    rule = field_rule(cls, name)
    if rule is None:
        return ""
    words = {"positive": "> 0", "non_negative": ">= 0", "number": "finite", "integer": "integer"}
    text = words.get(rule.func.__name__, rule.func.__name__)  # type: ignore[attr-defined]
    kw = rule.keywords  # type: ignore[attr-defined]
    if "choices" in kw:
        text = "one of " + ", ".join(f"`{c}`" for c in kw["choices"])
    elif "low" in kw:
        text = f"each in ({kw['low']:g}, {kw['high']:g})"
    elif kw.get("minimum") is not None:
        text += f" >= {kw['minimum']}"
    return text


def _default_text(f: dataclasses.Field) -> str:
    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return "(table)"
    else:
        return "required"
    if value is None:
        return "none"
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, str):
        return f'`"{value}"`'
    return f"`{list(value) if isinstance(value, tuple) else value}`"


def _type_text(tp: object) -> str:
    text = str(tp).replace("typing.", "").replace(" | ", " or ")
    return tp.__name__ if isinstance(tp, type) else text


def config_tables() -> list[tuple[str, type]]:
    """(table name, dataclass) of config.toml in field order; "" is the file's top level."""
    from humanoid_walk.config import RunConfig

    hints = typing.get_type_hints(RunConfig)
    return [("", RunConfig)] + [(f.name, hints[f.name]) for f in dataclasses.fields(RunConfig)
                                if dataclasses.is_dataclass(hints[f.name])]


def config_markdown() -> str:
    """Every table and key of a run's config.toml: type, default, allowed values, unit, docstring."""
    out = ["# Run configuration (config.toml)", "",
           "Generated from the dataclasses of `humanoid_walk.config` at build time. A run folder's "
           "`config.toml` holds every key; `--config FILE.toml` and `hw.run(**{\"TABLE.KEY\": value})` "
           "take any of them (dotted names in the Python API and in sweeps).", ""]
    for table, cls in config_tables():
        docs = attribute_docstrings(cls)
        hints = typing.get_type_hints(cls)
        out += [f"## `[{table}]`" if table else "## top level", ""]
        if cls.__doc__ and not cls.__doc__.startswith(cls.__name__ + "("):
            out += [inspect.cleandoc(cls.__doc__), ""]
        out += ["| key | type | default | allowed | unit | what |", "|---|---|---|---|---|---|"]
        for f in dataclasses.fields(cls):
            if dataclasses.is_dataclass(hints[f.name]):
                continue
            tp = _type_text(hints[f.name])
            out.append(f"| `{f.name}` | `{tp}` | {_default_text(f)} | {_cell(_rule_text(cls, f.name))} | "
                       f"{unit_of(f.name)} | {_cell(docs.get(f.name, ''))} |")
        out.append("")
    return "\n".join(out) + "\n"


# ---- outputs -------------------------------------------------------------------------------------
def _check_names(kind: str, in_code: list[str], described: dict) -> None:
    missing = [n for n in in_code if n not in described]
    stale = [n for n in described if n not in in_code]
    if missing or stale:
        raise ValueError(f"docs_reference.{kind}: undocumented {missing}, documented but gone {stale}")


def columns_markdown() -> str:
    """The columns of timeseries.parquet, in the file's order, with unit and meaning."""
    from humanoid_walk.runner.columns import EXTRA_COLUMNS, TRACE_COLUMNS

    names = [*TRACE_COLUMNS, *EXTRA_COLUMNS, "support_planned"]
    _check_names("COLUMNS", names, COLUMNS)
    out = ["# timeseries.parquet columns", "",
           "One row per control tick (5 ms by default), SI units, NaN where a value does not exist. "
           "Names from `humanoid_walk.runner.columns` at build time. Every run has the first group; "
           "a walk adds the second.", "",
           "| column | unit | what |", "|---|---|---|"]
    for name in names:
        if name == EXTRA_COLUMNS[0]:
            out += ["", "A walk adds:", "", "| column | unit | what |", "|---|---|---|"]
        unit, what = COLUMNS[name]
        out.append(f"| `{name}` | {unit} | {_cell(what) or '(as above)'} |")
    return "\n".join(out) + "\n"


def metrics_markdown() -> str:
    """The fields of metrics.json that a suite's `expect` may name, with unit and meaning."""
    from humanoid_walk.experiments import check_suite as cs

    groups = [("Walking", cs.WALKING_METRICS), ("Standing", cs.STANDING_METRICS),
              ("Outputs (command line only)", cs.OUTPUT_METRICS), ("Every run and row", ("status", "error"))]
    _check_names("METRICS", [n for _, g in groups for n in g], METRICS)
    out = ["# metrics.json fields", "",
           "Names from `humanoid_walk.experiments.check_suite` (what a suite's `expect` may name) at build "
           "time; a sweep's results.parquet has one column per scalar field. `torque_saturation_fraction` "
           "(per servo group) and `parameters` (the run's config) are tables.", ""]
    for title, names in groups:
        out += [f"## {title}", "", "| field | unit | what |", "|---|---|---|"]
        out += [f"| `{n}` | {unit_of(n)} | {_cell(METRICS[n])} |" for n in names]
        out.append("")
    return "\n".join(out) + "\n"


# ---- robot and plan files ------------------------------------------------------------------------
PLAN_KEYS = {
    "description": "one line about the plan", "left_start": "start pose of the left sole: { x_m, y_m, yaw_rad }",
    "right_start": "start pose of the right sole", "start_hold_s": "both feet down before step 1 (>= 0; default 1.0)",
    "end_double_support_s": "the final transfer", "end_hold_s": "standing after the final transfer (>= 0)",
    "single_support_s": "the swing time: at the top level every step's, in a step its own (> 0; default: the "
                        "robot's [walk])",
    "double_support_s": "the transfer before a step: every step's, or a step's own (> 0)",
    "steps": "the `[[steps]]` tables, in order",
    "generator": "a `[generator]` table instead of steps (below)",
    "side": "the swinging foot: left or right (required)", "x_m": "sole frame origin, world x (required)",
    "y_m": "sole frame origin, world y (required)", "yaw_rad": "heading about z (default 0)",
    "z_m": "height of the sole frame origin, checked against the surface under the sole (within 1 mm; "
           "default: that surface's)",
}
"""Meaning of each key of a plan file (its top level and its `[[steps]]`)."""


def _class_doc(cls: type) -> str:
    doc = inspect.getdoc(cls) or ""
    return "" if doc.startswith(cls.__name__ + "(") else doc  # a dataclass's generated signature


SWEEP_TABLES = {
    "base": "config keys (dotted or as tables) for every case",
    "grid": "config keys, each with a list of values: the cartesian product of the lists",
    "cases": "`[[cases]]`: explicit cases (config keys), added to the grid's",
}
"""Meaning of each table of a sweep file."""


def _fields_table(cls: type, keys: list[str] | None = None, rename: dict[str, str] | None = None,
                  optional: dict[str, str] | None = None) -> list[str]:
    docs, rename, optional = attribute_docstrings(cls), rename or {}, optional or {}
    out = ["| key | type | default | unit | what |", "|---|---|---|---|---|"]
    for f in dataclasses.fields(cls):
        key = rename.get(f.name, f.name)
        if keys is None or key in keys:
            default = optional.get(key) or _default_text(f)
            out.append(f"| `{key}` | `{_type_text(typing.get_type_hints(cls)[f.name])}` | {default} | "
                       f"{unit_of(f.name)} | {_cell(docs.get(f.name, ''))} |")
    return [*out, ""]


def _toml_text(value: object) -> str:
    if value is inspect.Parameter.empty:
        return "required"
    if value is None:
        return "none"
    return f"`{str(value).lower()}`" if isinstance(value, bool) else f'`"{value}"`' if isinstance(value, str) \
        else f"`{value}`"


def _plan_rows(keys: tuple[str, ...]) -> list[str]:
    return ["| key | unit | what |", "|---|---|---|", *(f"| `{k}` | {unit_of(k)} | {_cell(PLAN_KEYS[k])} |"
                                                       for k in keys), ""]


def _sweep_rows() -> list[str]:
    from humanoid_walk.experiments.sweep_file import SWEEP_TABLES as tables

    _check_names("SWEEP_TABLES", list(tables), SWEEP_TABLES)
    return ["## Sweep file (`humanoid-walk sweep SWEEP.toml`)", "", "| table | what |", "|---|---|",
            *(f"| `[{t}]` | {SWEEP_TABLES[t]} |" for t in tables), "",
            "A suite (`humanoid-walk check SUITE.toml`) has a `[base]` table of the same form and `[[check]]` "
            "tables: `name`, `expect` (thresholds on [metrics](metrics.md)) and grid keys.", ""]


def files_markdown() -> str:
    """The keys of robot description files, plan files and their generators (`[generator] kind`)."""
    from humanoid_walk.plan import plan_file
    from humanoid_walk.plan.generators import GENERATORS
    from humanoid_walk.robot import description as rd

    plan_keys = ("description", *plan_file._PLAN_KEYS)
    _check_names("PLAN_KEYS", [*plan_keys, *plan_file._STEP_KEYS], PLAN_KEYS)
    top = [k for k in rd._FILE_KEYS if k not in rd._TABLES and k not in ("servo", "frames")]
    out = ["# Robot, plan and sweep files", "", "Generated at build time from `robot.description` (the robot file's "
           "dataclasses and keys), `plan.plan_file` and `plan.generators`. Every table and key is checked on "
           "load: a misspelt one is an error naming it (exit 2).", "",
           "## Robot description (`models/robots/NAME.toml`, `--robot FILE.toml`)", "", "### top level", "",
           *_fields_table(rd.RobotDescription, top, optional={"description": '`""`'})]  # read with a default
    for name, cls in rd._TABLES.items():
        out += [f"### `[{name}]`", "", _class_doc(cls), "", *_fields_table(cls)]
    out += ["### `[servo.GROUP]`", "", _class_doc(rd.ServoGroup), "",
            *_fields_table(rd.ServoGroup, list(rd._SERVO_KEYS), {"patterns": "joints"}),
            "### `[frames.NAME]`", "", _class_doc(rd.AddedFrame), "",
            *_fields_table(rd.AddedFrame, list(rd._FRAME_KEYS)),
            "## Plan file (`--scenario PLAN.toml`)", "", *_plan_rows(plan_keys), "### `[[steps]]`", "",
            *_plan_rows(plan_file._STEP_KEYS), "## `[generator]`", "",
            "`kind` names one generator; its other keys are the generator's parameters (a list gives one value "
            "per step), and every kind takes `start_x_m`, `start_y_m`, `start_yaw_rad` (default 0).", ""]
    for kind, fn in GENERATORS.items():
        params = [p for p in inspect.signature(fn).parameters.values() if p.name not in ("walk", "start")]
        out += [f"### `kind = \"{kind}\"`", "", inspect.getdoc(fn).split("\n\n")[0], "",
                "| key | default | unit |", "|---|---|---|"]
        out += [f"| `{p.name}` | {_toml_text(p.default)} | {unit_of(p.name)} |" for p in params]
        out.append("")
    out += _sweep_rows()
    return "\n".join(out) + "\n"


# ---- results -----------------------------------------------------------------------------------
RESULTS_SECTION = "## Results and how to regenerate them"


def _link_if_present(match: re.Match) -> str:
    path = match.group(1)
    return f"[`{path}`]({path})" if (ROOT / path).is_file() else f"`{path}` (not in this checkout)"


def results_markdown() -> str:
    """The README's table of results/ files and their commands, with every figure of results/ shown."""
    readme = (ROOT / "README.md").read_text()
    if RESULTS_SECTION not in readme:
        raise ValueError(f"README.md has no section {RESULTS_SECTION!r}")
    body = readme.split(RESULTS_SECTION, 1)[1].split("\n## ", 1)[0].strip()
    body = re.sub(r"`(results/[\w/.-]+\.md)`", _link_if_present, body)
    out = ["# Results", "", "What the code measures today, in `results/`, and the command that regenerates each "
           "file (the README's table, read at build time).", "", body, "", "## Figures", ""]
    for png in sorted((ROOT / "results").rglob("*.png")):
        rel = png.relative_to(ROOT).as_posix()
        out += [f"### `{rel}`", "", f"![{rel}]({rel})", ""]
    return "\n".join(out) + "\n"


PAGES = {"reference/cli.md": cli_markdown, "reference/config.md": config_markdown,
         "reference/files.md": files_markdown, "reference/columns.md": columns_markdown,
         "reference/metrics.md": metrics_markdown,
         "results.md": results_markdown}
"""The generated pages, by their path in the site."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="folder for the generated pages")
    args = parser.parse_args(argv)
    for path, make in PAGES.items():
        (args.out / path).parent.mkdir(parents=True, exist_ok=True)
        (args.out / path).write_text(make())
    return 0


if __name__ == "__main__":
    sys.exit(main())
