"""``RecordEpisodes``: a rerun recording (``.rrd``) of every episode of a single environment.

    env = RecordEpisodes(gymnasium.make("trackforce/Waypoints-v0"), "episodes/")
    ... reset and step as usual: episodes/episode_0000.rrd, episode_0001.rrd, ...

Each file is what ``trackforce run --rrd`` writes for a scenario (``trackforce.record``'s layout:
the vehicle in 3-D following it, the map of its path, the time series of every SCENARIO.md
column), from the plugin rows of every physics step of the episode (``env.unwrapped.rows()``).
An episode is written when it ends (terminated or truncated), or at the next ``reset`` or
``close`` if it was cut short. Needs the extra ``trackforce[rerun]``.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np

from ..mj.tracks import Tracks
from .world import PREFIX


class RecordEpisodes(gym.Wrapper):
    """Write ``folder/<name>_<nnnn>.rrd`` per episode (``paths`` lists the files written).

    Args: env (a trackforce environment, wrapped or not), folder (made if missing), name (the
    files' stem), log_rate [Hz] of the 3-D view (None: ``trackforce.record``'s default).
    """

    def __init__(self, env: gym.Env, folder, name: str = "episode", log_rate: float | None = None):
        super().__init__(env)
        from .. import record

        record.require()
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.name = name
        self.log_rate = log_rate
        self.paths: list[Path] = []
        self._rows: list[np.ndarray] = []
        self._episode = 0
        self._geometry = Tracks(env.unwrapped.world.model).geometry(PREFIX)

    def reset(self, **kwargs):
        self._write()
        return super().reset(**kwargs)

    def step(self, action):
        out = super().step(action)
        self._rows.append(self.env.unwrapped.rows())
        if out[2] or out[3]:
            self._write()
        return out

    def close(self):
        self._write()
        super().close()

    def _write(self) -> None:
        rows = [r for r in self._rows if len(r)]
        self._rows = []
        if not rows:
            return
        from ..record import write_columns

        table = np.concatenate(rows)
        names = self.env.unwrapped.columns
        columns = {c: table[:, k] for k, c in enumerate(names) if c != "plugin_status"}
        path = self.folder / f"{self.name}_{self._episode:04d}.rrd"
        kwargs = {} if self.log_rate is None else {"log_rate": self.log_rate}
        self.paths.append(write_columns(columns, self._geometry, path, name=f"{self.name} {self._episode}", **kwargs))
        self._episode += 1
