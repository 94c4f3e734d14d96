"""The MuJoCo side: the MJCF declaration of a vehicle, ``Tracks`` (apply, outputs, compiled rollout)."""
