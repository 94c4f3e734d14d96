"""``trackforce vehicle new TABLE.toml --out DIR``: a vehicle folder from one table of parameters.

Writes ``DIR/<name>.xml`` (the vehicle, attachable), ``DIR/scene.xml`` (it on a floor),
``DIR/README.md`` (its parameters and where each is declared) and ``DIR/<name>.toml`` (the
table), laid out like mjcf/paper/; ``<name>`` is the table's ``[vehicle] name`` or DIR's own name.
The table (docs/SCENARIO.md, "Your own vehicle") is validated and the model compiled, read back and
its parameters packed before anything is written; the files are written under temporary names
and renamed together, so a bad table or a failed write leaves nothing behind. Exit status 0
written, 2 bad input (one line naming the file and key) or an output that cannot be written.
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
import textwrap
from pathlib import Path

from trackforce.cli.console import error, note
from trackforce.cli.exits import EXIT_BAD_INPUT, EXIT_OK

__all__ = ["add_parser", "main", "vehicle_files", "write_folder"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """The ``vehicle`` subcommand's parser (with its own subcommand ``new``)."""
    vehicle = subparsers.add_parser(
        "vehicle", help="make a vehicle folder from a table of its parameters",
        description="Vehicle files. 'trackforce vehicle new my.toml --out mjcf/myrobot/' writes the "
                    "folder of a new vehicle (its MJCF, a scene and a README) from one table.")
    sub = vehicle.add_subparsers(title="commands", metavar="COMMAND", required=True)
    new = sub.add_parser(
        "new", help="write a vehicle folder from a vehicle table",
        description=textwrap.fill(
            "Write DIR/<name>.xml (the vehicle: attach it with trackforce.add_vehicle(spec, "
            "'DIR/<name>.xml') or name it in a scenario's [vehicle] model), DIR/scene.xml, "
            "DIR/README.md and DIR/<name>.toml (the table) from TABLE.toml: a scenario's [vehicle] "
            "keys plus the shapes (hull box, wheel radius, sprocket and idler) and the 3-D "
            "mode's numerics (docs/SCENARIO.md, 'Your own vehicle'). The table is validated and "
            "the model compiled before anything is written; DIR is created if missing.", 78),
        epilog="exit status: 0 written, 2 bad input (the file and key named) or an output that "
               "cannot be written")
    new.add_argument("table", metavar="TABLE.toml", help="the vehicle table")
    new.add_argument("--out", required=True, metavar="DIR",
                     help="the vehicle's folder; <name> is the table's [vehicle] name or DIR's name")
    new.add_argument("--force", action="store_true", help="replace the folder's files if they exist")
    new.set_defaults(command=main)
    return vehicle


def main(args: argparse.Namespace) -> int:
    """``vehicle new``: validate the table, build and check the model, write the folder."""
    from trackforce.scenario.spec import ScenarioError

    out = Path(args.out)
    try:
        design, files = vehicle_files(args.table, out.resolve().name)
    except ScenarioError as err:
        error(str(err))
        return EXIT_BAD_INPUT
    table = Path(args.table).resolve()
    if table == (out / f"{design.name}.toml").resolve():
        files.pop(table.name)                 # the table is already the folder's own
    existing = [out / n for n in files if (out / n).exists()]
    if existing and not args.force:
        error(f"{existing[0]} exists: give --force to replace the folder's files")
        return EXIT_BAD_INPUT
    try:
        write_folder(out, files)
    except OSError as err:
        error(f"cannot write {out}: {err.strerror or err}")
        return EXIT_BAD_INPUT
    print(f"{out}: wrote {', '.join(files)} (vehicle {design.name!r})", flush=True)
    from trackforce.scenario.vehicle_table import step_note

    text = step_note(design)
    if text is not None:
        note(f"{args.table}: {text}")
    return EXIT_OK


def vehicle_files(table: str | os.PathLike, default_name: str) -> tuple[object, dict[str, str]]:
    """The design of the vehicle table and the folder's files (name -> text), checked: the scene
    compiles, the vehicle reads back as the table says and its parameters pack at the scene's time
    step. Raises ScenarioError (the table's file and key named)."""
    from trackforce.mj import mjcf_text
    from trackforce.scenario.spec import ScenarioError
    from trackforce.scenario.vehicle_table import default_eps, load_vehicle_table, step_note

    design = load_vehicle_table(table, default_name)
    source = Path(table).name
    try:
        eps = default_eps(design)
    except ValueError as e:
        raise ScenarioError(str(e), file=table, key="run.timestep") from None
    files = {f"{design.name}.xml": mjcf_text.vehicle_xml(design, source),
             "scene.xml": mjcf_text.scene_xml(design),
             "README.md": mjcf_text.readme(design, source, eps, step_note(design)),
             f"{design.name}.toml": Path(table).read_text(encoding="utf-8")}
    _check(design, files, table)
    return design, files


def _check(design, files: dict[str, str], table) -> None:
    """Compile the scene from the files, read the vehicle back and pack its parameters."""
    import mujoco

    from trackforce.mj import declare, parameters
    from trackforce.physics.params import Options
    from trackforce.scenario.spec import ScenarioError

    with tempfile.TemporaryDirectory() as tmp:
        for name, text in files.items():
            Path(tmp, name).write_text(text, encoding="utf-8")
        try:
            model = mujoco.MjModel.from_xml_path(str(Path(tmp, "scene.xml")))
            decl = declare.read_vehicle(model)
            parameters.vehicle_parameters(model, decl, decl.terrain, Options(), float(model.opt.timestep),
                                          parameters.implicit_integrator(model))
        except (ValueError, declare.DeclarationError) as e:
            raise ScenarioError(f"the vehicle does not build: {' '.join(str(e).split())}", file=table,
                                key="vehicle") from None


def write_folder(out: Path, files: dict[str, str]) -> None:
    """Write ``files`` into ``out`` (created if missing) under temporary names, then rename them
    into place one by one; on a failure before the renames nothing is left behind."""
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".vehicle-", dir=out))
    try:
        for name, text in files.items():
            (tmp / name).write_text(text, encoding="utf-8")
        for name in files:
            os.replace(tmp / name, out / name)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if made:
            shutil.rmtree(out, ignore_errors=True)
        raise
    shutil.rmtree(tmp, ignore_errors=True)
