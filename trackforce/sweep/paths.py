"""``paths.rrd``: every case's vehicle and ground path in one rerun view
(``trackforce.record.SceneRecording``, one vehicle per case under ``world/case-<index>``, each in
its own colour and named by its swept values: "case 3: terrain.friction = 0.5, initial.vx = 4")."""

from __future__ import annotations

from pathlib import Path

__all__ = ["write_paths"]


def write_paths(results: dict, cases: dict, path: Path) -> Path | None:
    """Write the recording of the cases in ``results`` (index -> CaseResult with its rows at
    ``run.PATH_RATE``); None when no case finished (there is no path to draw)."""
    from trackforce.record import SceneRecording

    from .run import PATH_RATE

    if not results:
        return None
    vehicles = {f"case-{i}/": r.geometry for i, r in results.items()}
    labels = {f"case-{i}/": f"case {i}: " + ", ".join(f"{k} = {_shown(v)}" for k, v in cases[i].values.items())
              for i in results}
    with SceneRecording(path, vehicles, log_rate=PATH_RATE, name="sweep paths", labels=labels) as rec:
        for i, r in results.items():
            prefix = f"case-{i}/"
            names = list(r.path)
            for k in range(len(r.path["t"])):
                rec.append(prefix, {n: float(r.path[n][k]) for n in names})
    return path


def _shown(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)
