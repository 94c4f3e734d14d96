"""A plain (non-editable) install works: the built-in vehicles ship inside the wheel, recording
is the optional extra `rerun` (the test extra pulls it in), and a run needs no rerun."""

import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_runs_a_builtin_vehicle(tmp_path):
    wheel_dir = tmp_path / "wheel"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheel_dir), str(ROOT)],
                   check=True, capture_output=True, timeout=600)
    wheels = list(wheel_dir.glob("trackforce-*.whl"))
    assert len(wheels) == 1
    import zipfile
    names = zipfile.ZipFile(wheels[0]).namelist()
    assert "trackforce/mjcf/paper/paper.xml" in names and "trackforce/mjcf/paper/scene.xml" in names
    assert "trackforce/mjcf/paper/scene_bare.xml" in names
    meta = zipfile.ZipFile(wheels[0]).read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    requires = [line.split(":", 1)[1].strip() for line in meta.splitlines() if line.startswith("Requires-Dist:")]
    rerun = [r for r in requires if r.startswith("rerun-sdk")]
    # recording only with an extra: `rerun`, and `rl` and `test` (hatchling expands their trackforce[rerun])
    assert sorted(rerun) == ["rerun-sdk<0.42,>=0.41; extra == 'rerun'", "rerun-sdk<0.42,>=0.41; extra == 'rl'",
                             "rerun-sdk<0.42,>=0.41; extra == 'test'"], requires

    # A fresh environment that sees the already installed dependencies but not this checkout.
    env_dir = tmp_path / "env"
    venv.EnvBuilder(system_site_packages=True, with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps", "-q",
                    "--force-reinstall", str(wheels[0])], check=True, capture_output=True, env=env, timeout=600)
    scn = tmp_path / "s.toml"
    scn.write_text('[run]\nduration = 0.2\n[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n'
                   '[output]\nrate = 1000.0\n')
    out = tmp_path / "out.csv"
    code = ("import sys; sys.modules['rerun'] = None; "   # a run without the recording extra
            "import trackforce, pathlib; "
            "assert 'site-packages' in trackforce.__file__, trackforce.__file__; "
            "from trackforce.cli import main; sys.exit(main(['run', sys.argv[1], '--csv', sys.argv[2]]))")
    res = subprocess.run([str(py), "-c", code, str(scn), str(out)], cwd=tmp_path, capture_output=True,
                         text=True, env=env, timeout=600)
    assert res.returncode == 0, res.stderr
    header = out.read_text().splitlines()[0].split(",")
    assert header[:4] == ["t", "x", "y", "yaw"]
    assert len(out.read_text().splitlines()) == 201 + 1
