"""Train PPO (Stable-Baselines3) on trackforce/Waypoints-v0's vector environment, on a CPU.

    python -m pip install ".[rl]"
    python examples/rl/train_ppo.py --out-dir results/rl --minutes 13

Trains for a wall-time budget (``--minutes``) on ``--envs`` vehicles stepped in one compiled call
(``trackforce.envs.sb3.TrackforceVecEnv``), observations and rewards normalised by SB3's
``VecNormalize``. Every ``--eval-every`` timesteps the deterministic policy drives one episode on
each of ``--eval-seeds`` fixed seeds (held out from training's); at the end it and the scripted
``PurePursuit`` drive ``--final-seeds`` seeds. Writes to ``--out-dir``: ``learning_curve.png``
(evaluation return against timesteps, with the scripted controller's and 80 % of it),
``learning_curve.csv``, ``summary.json`` (wall time, timesteps, final returns and success
rates), ``ppo_waypoints.zip`` and ``vecnormalize.pkl`` (the policy), and
``policy_episode_0000.rrd``, a rerun recording of the trained policy on one seed.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import gymnasium
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecNormalize

import trackforce.envs as tfe
from trackforce.envs.sb3 import TrackforceVecEnv

ENV_ID = "trackforce/Waypoints-v0"
EVAL_SEED0 = 100_000        # evaluation seeds start here (training's are 0 ...)


class Evaluator:
    """One episode per seed of ``seeds``, all at once in one vector environment (kept for reuse)."""

    def __init__(self, seeds: list[int], options: dict, threads: int):
        self.seeds = seeds
        self.envs = gymnasium.make_vec(ENV_ID, num_envs=len(seeds), threads=threads, **options)

    def __call__(self, policy) -> tuple[np.ndarray, np.ndarray]:
        """Returns and successes of ``policy(obs_batch) -> actions``."""
        return evaluate(self.envs, policy, self.seeds)


def evaluate(envs, policy, seeds: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Returns and successes of ``policy`` over one episode per seed in the vector env ``envs``."""
    obs, _ = envs.reset(seed=seeds)
    returns, success = np.zeros(len(seeds)), np.zeros(len(seeds), bool)
    done = np.zeros(len(seeds), bool)
    while not done.all():
        obs, reward, terminated, truncated, info = envs.step(policy(obs))
        returns += np.where(done, 0.0, reward)
        success |= ~done & info["is_success"]
        done |= terminated | truncated
    return returns, success


def ppo_policy(model: PPO, norm: VecNormalize):
    return lambda obs: model.predict(norm.normalize_obs(obs), deterministic=True)[0]


class Budget(BaseCallback):
    """Stops training at the wall-time budget; evaluates every ``every`` timesteps."""

    def __init__(self, seconds: float, every: int, evaluator: Evaluator, curve: list):
        super().__init__()
        self.seconds, self.every, self.evaluator, self.curve = seconds, every, evaluator, curve
        self.start = time.monotonic()
        self.next = 0

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next:
            self.next += self.every
            returns, success = self.evaluator(ppo_policy(self.model, self.training_env))
            elapsed = time.monotonic() - self.start
            self.curve.append((self.num_timesteps, elapsed, float(returns.mean()), float(success.mean())))
            print(f"{self.num_timesteps:8d} steps {elapsed:6.0f} s: eval return {returns.mean():7.2f}, "
                  f"success {success.mean():.0%}", flush=True)
        return time.monotonic() - self.start < self.seconds


def plot(curve, scripted: float, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps, _, ret, _ = np.array(curve).T
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, ret, "o-", label="PPO (deterministic), mean evaluation return")
    ax.axhline(scripted, color="k", ls="--", label=f"scripted PurePursuit ({scripted:.1f})")
    ax.axhline(0.8 * scripted, color="grey", ls=":", label="80 % of scripted")
    ax.set_xlabel("timesteps")
    ax.set_ylabel("return per episode")
    ax.set_title("PPO on trackforce/Waypoints-v0 (paper vehicle), 2-core CPU")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def record(model: PPO, norm: VecNormalize, seed: int, out: Path, options: dict) -> Path:
    env = tfe.RecordEpisodes(gymnasium.make(ENV_ID, **options), out, name="policy_episode")
    obs, _ = env.reset(seed=seed)
    while True:
        action = model.predict(norm.normalize_obs(obs[None]), deterministic=True)[0][0]
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    env.close()
    return env.paths[-1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", type=Path, default=Path("results/rl"))
    ap.add_argument("--minutes", type=float, default=13.0, help="training's wall-time budget")
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--threads", type=int, default=2, help="threads stepping the vehicles")
    ap.add_argument("--eval-every", type=int, default=40_000)
    ap.add_argument("--eval-seeds", type=int, default=20)
    ap.add_argument("--final-seeds", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)      # on 2 cores torch's threads would fight the vehicles' (40 ms per forward pass)
    options = {"vehicle": "paper"}
    t0 = time.monotonic()

    venv = TrackforceVecEnv(ENV_ID, args.envs, threads=args.threads, **options)
    venv.seed(args.seed)
    norm = VecNormalize(venv, norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=0.99)
    model = PPO("MlpPolicy", norm, n_steps=128, batch_size=256, n_epochs=10, learning_rate=3e-4, gamma=0.99,
                gae_lambda=0.95, clip_range=0.2, ent_coef=0.0, policy_kwargs={"net_arch": [64, 64]},
                seed=args.seed, device="cpu", verbose=0)
    eval_seeds = list(range(EVAL_SEED0, EVAL_SEED0 + args.eval_seeds))
    evaluator = Evaluator(eval_seeds, options, args.threads)
    curve: list = []
    model.learn(total_timesteps=10**9, callback=Budget(60.0 * args.minutes, args.eval_every, evaluator, curve))
    train_time = time.monotonic() - t0
    norm.training = False
    model.save(args.out_dir / "ppo_waypoints.zip")
    norm.save(str(args.out_dir / "vecnormalize.pkl"))

    final = Evaluator(list(range(EVAL_SEED0, EVAL_SEED0 + args.final_seeds)), options, args.threads)
    scripted = tfe.PurePursuit(final.envs)
    s_ret, s_ok = final(scripted)
    p_ret, p_ok = final(ppo_policy(model, norm))
    e_ret, _ = evaluator(scripted)
    returns, success = evaluator(ppo_policy(model, norm))
    curve.append((model.num_timesteps, train_time, float(returns.mean()), float(success.mean())))
    plot(curve, float(e_ret.mean()), args.out_dir / "learning_curve.png")
    np.savetxt(args.out_dir / "learning_curve.csv", np.array(curve), delimiter=",",
               header="timesteps,wall_s,eval_return,eval_success", comments="")
    rrd = record(model, norm, EVAL_SEED0, args.out_dir, options)
    summary = {
        "train_wall_s": round(train_time, 1), "total_wall_s": round(time.monotonic() - t0, 1),
        "timesteps": int(model.num_timesteps), "envs": args.envs, "threads": args.threads,
        "ppo_mean_return": float(p_ret.mean()), "ppo_success": float(p_ok.mean()),
        "scripted_mean_return": float(s_ret.mean()), "scripted_success": float(s_ok.mean()),
        "ppo_over_scripted": float(p_ret.mean() / s_ret.mean()), "final_seeds": args.final_seeds,
        "recording": str(rrd),
    }
    (args.out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
