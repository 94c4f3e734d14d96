"""Built-in vehicle models: the folders of ``mjcf/`` (shipped inside the wheel as package data)."""

from __future__ import annotations

from pathlib import Path


def mjcf_root() -> Path:
    """The folder holding the built-in models: ``trackforce/mjcf`` in a wheel, ``mjcf/`` in a checkout."""
    here = Path(__file__).resolve().parent.parent
    for cand in (here / "mjcf", here.parent / "mjcf"):
        if cand.is_dir():
            return cand
    raise FileNotFoundError("trackforce: the built-in MJCF models are missing from this installation")


def builtin_names() -> tuple[str, ...]:
    """Names of the built-in vehicles (``mjcf/<name>/<name>.xml``)."""
    try:
        root = mjcf_root()
    except FileNotFoundError:
        return ()
    return tuple(sorted(p.name for p in root.iterdir() if (p / f"{p.name}.xml").is_file()))


def vehicle_path(name: str) -> Path:
    """The vehicle file of a built-in vehicle (no floor, no options: for attaching to a scene)."""
    path = mjcf_root() / name / f"{name}.xml"
    if not path.is_file():
        raise ValueError(f"unknown vehicle {name!r}; built-in vehicles: {', '.join(builtin_names())}")
    return path


def scene_path(name: str) -> Path:
    """The scene of a built-in vehicle: the vehicle on a floor, with the model's time step."""
    return vehicle_path(name).with_name("scene.xml")
