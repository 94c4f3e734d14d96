"""Write each built-in vehicle's working scene, ``mjcf/<name>/scene.xml``: its ``scene_bare.xml``
with the engine plugin (``trackforce.mj.vehicles.scene_xml``). Run after editing a vehicle file or
a bare scene; tests/test_scenes.py checks that the files are current.

    PYTHONPATH=. python tools/make_scenes.py
"""

from __future__ import annotations

from trackforce.mj.plugin import register
from trackforce.mj.vehicles import builtin_names, scene_path, scene_xml


def main() -> None:
    if not register():
        raise SystemExit("make_scenes: the engine plugin is not available (NUMBA_DISABLE_JIT is set)")
    for name in builtin_names():
        path = scene_path(name)
        text = scene_xml(name)
        if not path.is_file() or path.read_text() != text:
            path.write_text(text)
            print(f"wrote {path}")


if __name__ == "__main__":
    main()
