"""`robots init`'s draft written as a description file: TOML, its notes as comments on top."""

from __future__ import annotations

from humanoid_walk.robot.draft import Draft


def draft_toml(draft: Draft, urdf_value: str) -> str:
    """The draft as TOML text, `urdf_value` as its `urdf`; empty tables left out but `[posture]`."""
    import tomli_w

    values = dict(draft.values, name=draft.name, urdf=urdf_value)
    values = {k: v for k, v in values.items() if v != {} or k in ("posture",)}
    head = "".join(f"# {n}\n" for n in [f"Draft of {draft.name} by `humanoid-walk robots init`:"] + draft.notes)
    return head + tomli_w.dumps(values)
