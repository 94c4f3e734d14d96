"""Built-in vehicle models: the folders of ``mjcf/`` (shipped inside the wheel as package data).

Each is ``mjcf/<name>/<name>.xml`` (the vehicle), ``scene.xml`` (it on a floor) and ``README.md``
(its sources and parameters); ``trackforce vehicle new`` writes a folder of the same layout.
"""

from __future__ import annotations

from pathlib import Path

BUILTIN: dict[str, str] = {
    "paper": "the 13.2 t vehicle of Ozdemir, Kilic and Unlusoy (ISTVS 2016), Table 1",
    "m113": "the M113 armoured personnel carrier, 11.3 t, from Project Chrono's model",
    "ugv": "a 61 kg tracked robot, from mfocchi/tracked_robot_simulator",
}
"""The built-in vehicles: name -> what it is (its folder's README has the sources)."""


def mjcf_root() -> Path:
    """The folder holding the built-in models: ``trackforce/mjcf`` in a wheel, ``mjcf/`` in a checkout."""
    here = Path(__file__).resolve().parent.parent
    for cand in (here / "mjcf", here.parent / "mjcf"):
        if cand.is_dir():
            return cand
    raise FileNotFoundError("trackforce: the built-in MJCF models are missing from this installation")


def builtin_names() -> tuple[str, ...]:
    """Names of the built-in vehicles (``BUILTIN``) whose ``mjcf/<name>/<name>.xml`` is installed."""
    try:
        root = mjcf_root()
    except FileNotFoundError:
        return ()
    return tuple(name for name in BUILTIN if (root / name / f"{name}.xml").is_file())


def vehicle_path(name: str) -> Path:
    """The vehicle file of a built-in vehicle (no floor, no options: for attaching to a scene)."""
    path = mjcf_root() / name / f"{name}.xml"
    if not path.is_file():
        raise ValueError(f"unknown vehicle {name!r}; built-in vehicles: {', '.join(builtin_names())}")
    return path


def scene_path(name: str) -> Path:
    """The scene of a built-in vehicle: the vehicle on a floor, with the model's time step."""
    return vehicle_path(name).with_name("scene.xml")
