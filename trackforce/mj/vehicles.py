"""Built-in vehicle models: the folders of ``mjcf/`` (shipped inside the wheel as package data).

Each is ``mjcf/<name>/<name>.xml`` (the vehicle), ``scene.xml`` (it on a floor, with its engine
plugin), ``scene_bare.xml`` (the same without it) and ``README.md``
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
    """The working scene of a built-in vehicle: the vehicle on a floor with the model's time step
    and its engine plugin (load it once the plugin is registered: ``trackforce.mj.plugin.register()``).
    Generated from ``bare_scene_path`` by ``scene_xml`` (``tools/make_scenes.py``)."""
    return vehicle_path(name).with_name("scene.xml")


def bare_scene_path(name: str) -> Path:
    """The scene of a built-in vehicle without the engine plugin (the vehicle on a floor, with the
    model's time step): what scenario runs build on, and the source of ``scene_path``'s file."""
    return vehicle_path(name).with_name("scene_bare.xml")


SCENE_HEADER = """<!-- Generated from scene_bare.xml and {name}.xml (in place of its include) with the engine
     plugin trackforce.tracks (tools/make_scenes.py; trackforce vehicle new for a vehicle of a
     table): do not edit by hand (edit {name}.xml or scene_bare.xml and generate it again). The
     vehicle's track forces are computed by the plugin, so load this file once it is registered:
         import trackforce, trackforce.mj.plugin; trackforce.mj.plugin.register()
     Without it MuJoCo refuses the file, naming the plugin it lacks. The numeric tf_par is
     filled by the plugin when the model is loaded. -->
"""


def working_scene(bare: Path, name: str) -> str:
    """The working scene of the bare scene ``bare`` (a vehicle ``name`` on a floor): the same
    with the vehicle's engine plugin (default options), as MJCF. Written from the files' own
    text (the vehicle file in place of its ``<include>``, its comments and numbers as written:
    MuJoCo's own writer keeps 6 digits), with what ``plugin.attach`` adds: the instance, the
    force body in the hull, the sensor and ``tf_par`` (sized; the plugin packs it at load).
    Needs the plugin registered."""
    import xml.etree.ElementTree as ET

    import mujoco

    from .plugin import attach, plugin_sizes
    from .plugin.declare import FORCE_BODY_MASS
    from .plugin.layout import FORCE_BODY_SUFFIX, INSTANCE_SUFFIX, PAR_SUFFIX, PLUGIN_NAME, SENSOR_SUFFIX

    spec = mujoco.MjSpec.from_file(str(bare))
    attach(spec, "")
    n_par, nstate, noutput = plugin_sizes(spec, "")

    def parse(path):
        return ET.parse(path, ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))).getroot()

    root = parse(bare)
    root.set("model", f"{name} scene")
    for k, child in enumerate(list(root)):
        if child.tag == "include":
            root.remove(child)
            for j, part in enumerate(parse(bare.parent / child.get("file"))):
                root.insert(k + j, part)
    hull = root.find(".//body[@name='hull']")
    inertial = hull.find("inertial")
    force = ET.SubElement(hull, "body", name=FORCE_BODY_SUFFIX,
                          pos=inertial.get("pos", "0 0 0") if inertial is not None else "0 0 0")
    ET.SubElement(force, "inertial", pos="0 0 0", mass=f"{FORCE_BODY_MASS:g}", diaginertia="0 0 0")
    ET.SubElement(force, "plugin", instance=INSTANCE_SUFFIX)
    extension = ET.Element("extension")
    instance = ET.SubElement(ET.SubElement(extension, "plugin", plugin=PLUGIN_NAME), "instance", name=INSTANCE_SUFFIX)
    ET.SubElement(instance, "config", key="nstate", value=str(nstate))
    ET.SubElement(instance, "config", key="noutput", value=str(noutput))
    root.insert(0, extension)
    ET.SubElement(ET.SubElement(root, "sensor"), "plugin", instance=INSTANCE_SUFFIX, name=SENSOR_SUFFIX)
    ET.SubElement(ET.SubElement(root, "custom"), "numeric", name=PAR_SUFFIX, size=str(n_par))
    ET.indent(root, space="  ")
    return SCENE_HEADER.format(name=name) + ET.tostring(root, encoding="unicode") + "\n"


def scene_xml(name: str) -> str:
    """The text of ``scene_path(name)``: ``working_scene`` of the built-in's bare scene."""
    return working_scene(bare_scene_path(name), name)
