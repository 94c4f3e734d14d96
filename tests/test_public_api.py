"""The public surface: ``__all__``, ``dir()``, ``python -m trackforce``, and the drop-in API
without the optional recording extra (rerun-sdk and pyarrow made unimportable)."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import trackforce

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))

USER_NAMES = {"Tracks", "add_vehicle", "set_drivetrain", "Terrain", "register", "load_model", "load_scenario",
              "run", "run_scenario", "write_rrd", "Recording", "sweep", "fit"}


def python(code: str, tmp_path, *args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code), *map(str, args)],
                          capture_output=True, text=True, cwd=tmp_path, env=ENV, timeout=300)


def test_all_is_what_users_need_and_every_name_resolves():
    assert set(trackforce.__all__) == USER_NAMES
    for name in trackforce.__all__:
        obj = getattr(trackforce, name)
        assert callable(obj) and obj.__doc__, name


def test_dir_lists_the_lazy_names():
    assert USER_NAMES <= set(dir(trackforce))


def test_physics_types_stay_in_physics():
    assert not hasattr(trackforce, "Vehicle") and not hasattr(trackforce, "Options")
    from trackforce.physics import Options, Track, Vehicle  # noqa: F401


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        trackforce.nope


def test_python_dash_m_runs_the_cli(tmp_path):
    res = subprocess.run([sys.executable, "-m", "trackforce", "--version"], capture_output=True,
                         text=True, cwd=tmp_path, env=ENV, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == f"trackforce {trackforce.__version__}"


def test_import_is_light_and_first_use_registers_the_plugin(tmp_path):
    """``import trackforce`` loads neither MuJoCo, numba nor rerun and registers nothing; the
    first ``add_vehicle`` registers the engine plugin (issue 23 item 4)."""
    res = python("""
        import sys, trackforce
        heavy = lambda: sorted({m.split('.')[0] for m in sys.modules} & {'mujoco', 'numba', 'rerun', 'pyarrow'})
        print(heavy())
        import mujoco
        from trackforce.mj.plugin import registered
        print(registered())
        trackforce.add_vehicle(mujoco.MjSpec(), "paper")
        print(registered(), heavy())
    """, tmp_path)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split("\n")[:3] == ["[]", "False", "True ['mujoco', 'numba']"], res.stdout
    assert res.stderr == ""


@pytest.mark.parametrize("code", ["import trackforce.physics.reference as r; print(r.evaluate.__name__)",
                                  "from trackforce.cli import main; main(['--help'])",
                                  "from trackforce.cli import main; main(['run', '--help'])"])
def test_reference_and_help_need_neither_numba_nor_mujoco(tmp_path, code):
    res = python("import sys; sys.modules['numba'] = sys.modules['mujoco'] = None\n" + code, tmp_path)
    assert res.returncode == 0, res.stderr


def test_check_compiles_no_kernel_of_the_run(tmp_path):
    res = python("""
        import sys
        from trackforce.cli import main
        assert main(['check', sys.argv[1]]) == 0
        from trackforce.physics import step
        from trackforce.mj import stepping
        print(step.evaluate.signatures, stepping.fill_controls.signatures)
    """, tmp_path, ROOT / "examples" / "step_steer.toml")
    assert res.returncode == 0, res.stderr
    assert res.stdout.split("\n")[-2] == "[] []", res.stdout


def test_without_jit_register_says_in_one_line_that_the_plugin_is_missing(tmp_path):
    res = subprocess.run([sys.executable, "-c", "import trackforce; print(trackforce.register())"],
                         capture_output=True, text=True, cwd=tmp_path, env=dict(ENV, NUMBA_DISABLE_JIT="1"),
                         timeout=300)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "False"
    assert len(res.stderr.strip().splitlines()) == 1 and "NUMBA_DISABLE_JIT" in res.stderr


BLOCK_RERUN = """
    import sys
    sys.modules["rerun"] = None     # as if rerun-sdk (and pyarrow) were not installed
    sys.modules["pyarrow"] = None
"""

DROP_IN = """
    import mujoco
    import trackforce
    from trackforce import *        # every public name resolves without rerun
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/")
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    data.ctrl[model.actuator("a/track_right").id] = 1.0
    data.ctrl[model.actuator("a/track_left").id] = 1.0
    mujoco.mj_step(model, data, nstep=20)          # the engine plugin applies the track forces
    vx = tracks.outputs(data, "a/")["vx"]
    assert vx > 0.0, vx
    for make in (lambda: trackforce.write_rrd({"t": [0.0]}, sys.argv[1] + "/x.rrd"),
                 lambda: trackforce.Recording(sys.argv[1] + "/y.rrd", tracks.geometry("a/"))):
        try:
            make()
        except ImportError as err:
            assert type(err).__name__ == "RecordingUnavailable", repr(err)
            print(err)
        else:
            raise AssertionError("no error without rerun")
    import trackforce.record
    try:
        trackforce.record.require()
    except trackforce.record.RecordingUnavailable as err:
        print(err)
    assert sys.modules["rerun"] is None and sys.modules["pyarrow"] is None
"""


def test_drop_in_api_runs_without_rerun_and_writers_say_what_to_install(tmp_path):
    res = python(BLOCK_RERUN + DROP_IN, tmp_path, tmp_path)
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines() == ["recording needs rerun-sdk: pip install 'trackforce[rerun]'"] * 3
    assert list(tmp_path.iterdir()) == []


def test_a_broken_rerun_install_is_named(tmp_path):
    """rerun present but failing on its own import (say, pyarrow missing): the message says so."""
    fake = tmp_path / "fake" / "rerun"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("import pyarrow_is_not_here\n")
    res = python(f"""
        import sys
        sys.path.insert(0, {str(fake.parent)!r})
        import trackforce
        try:
            trackforce.write_rrd({{}}, "x.rrd")
        except ImportError as err:
            print(err)
        """, tmp_path)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == ("recording needs rerun-sdk: pip install 'trackforce[rerun]' "
                                  "(importing rerun failed: No module named 'pyarrow_is_not_here')")


def test_writers_are_the_real_ones_with_rerun():
    pytest.importorskip("rerun")
    from trackforce.record import rerun_log
    assert trackforce.write_rrd is rerun_log.write_rrd and trackforce.Recording is rerun_log.Recording


def readme_blocks(lang: str) -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return [b.split("```", 1)[0] for b in text.split(f"```{lang}\n")[1:]]


def test_readme_python_snippets_run_as_printed(tmp_path):
    """In order, in one interpreter (the recording snippet continues the drop-in one), from a
    folder that has the examples: every file they write lands in that folder."""
    pytest.importorskip("rerun")
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    res = python("\n".join(readme_blocks("python")), tmp_path)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["drive.rrd", "examples", "step_steer.rrd"]


def test_readme_test_command_is_what_ci_runs():
    top = readme_blocks("bash")[0].splitlines()
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert top[1] == ci
