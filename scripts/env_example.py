"""The drawing environment: a random policy and the learned replay, and their ink scores.

    python scripts/env_example.py --shape bump-up [--home DIR] [--seed 0] [--gym]

1. A random policy in joint control: each joint target drifts by a bounded random step from
   the last one (uniform targets over the ctrl ranges would slam the arm around), never
   signalling done; the episode is truncated at the time limit.
2. The learned replay: ``teach`` (with execution on the robot, as ``shapeshaper teach``) learns
   the shape and reports the ink score of its drawing; its motor program is then replayed through
   the environment (:func:`shapeshaper.env.replay`) and the environment's final score printed
   beside teach's.

With ``--gym`` the random policy runs through the Gymnasium interface (``shapeshaper/Draw-v0``).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402


def random_policy_dm(shape: str, home, seed: int, time_limit_s: float) -> tuple[float, float, int]:
    from shapeshaper.env import drawing_env

    env = drawing_env(shape, seed=seed, home=home, time_limit_s=time_limit_s)
    rng = np.random.default_rng(seed)
    spec = env.action_spec()
    ts = env.reset()
    q = ts.observation["joint_angles"].copy()
    total, n = 0.0, 0
    while True:
        q = np.clip(q + rng.uniform(-0.01, 0.01, size=q.shape), spec.minimum[:-1], spec.maximum[:-1])
        ts = env.step(np.concatenate([q, [0.0]]))
        total += ts.reward
        n += 1
        if ts.last():
            break
    score = env.last_score
    env.close()
    return score, total, n


def random_policy_gym(shape: str, home, seed: int, time_limit_s: float) -> tuple[float, float, int]:
    import gymnasium

    from shapeshaper.env import register_gym

    env = gymnasium.make(register_gym(), shape=shape, seed=seed, home=home, time_limit_s=time_limit_s)
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed)
    q = obs["joint_angles"].copy()
    low, high = env.action_space.low[:-1], env.action_space.high[:-1]
    total, n = 0.0, 0
    while True:
        q = np.clip(q + rng.uniform(-0.01, 0.01, size=q.shape), low, high)
        obs, reward, terminated, truncated, info = env.step(np.concatenate([q, [0.0]]))
        total += reward
        n += 1
        if terminated or truncated:
            break
    env.close()
    return info["score"], total, n


def learned_replay(shape: str, home, seed: int) -> dict:
    from shapeshaper.env import drawing_env, replay
    from shapeshaper.lesson.teach import teach
    from shapeshaper.world.tip_timing import sample_times

    t0 = time.perf_counter()
    lesson = teach(shape, home=home, seed=seed)
    prog = lesson.motor_program
    t_s = sample_times(prog.p_tip_world, prog.q)
    env = drawing_env(shape, seed=seed, home=home, time_limit_s=float(t_s[-1]) + 8.0)
    t1 = time.perf_counter()
    r = replay(env, prog.q, t_s)
    out = {"teach_ink_score": lesson.real.ink_score, "teach_corrections": len(lesson.real.corrections),
           "replay_score": r.score, "replay_coverage": r.coverage, "replay_return": r.total_reward,
           "steps": r.n_steps, "teach_s": t1 - t0, "replay_s": time.perf_counter() - t1}
    env.close()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="bump-up")
    ap.add_argument("--home", default=None, help="the robot's home folder (calibration, memory)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--time-limit", type=float, default=3.0, help="random policy episode, s")
    ap.add_argument("--gym", action="store_true", help="run the random policy through Gymnasium")
    args = ap.parse_args()

    run = random_policy_gym if args.gym else random_policy_dm
    t = time.perf_counter()
    score, ret, n = run(args.shape, args.home, args.seed, args.time_limit)
    print(f"random policy ({'gymnasium' if args.gym else 'dm_env'}): {n} steps, return {ret:.3f}, "
          f"ink score {score:.3f}  ({time.perf_counter() - t:.1f} s)")
    r = learned_replay(args.shape, args.home, args.seed)
    note = f" after {r['teach_corrections']} correction(s): teach replayed a changed program" \
        if r["teach_corrections"] else ""
    print(f"learned replay: {r['steps']} steps, return {r['replay_return']:.3f}, coverage {r['replay_coverage']:.3f}, "
          f"ink score {r['replay_score']:.3f} (teach reported {r['teach_ink_score']:.3f}{note})  "
          f"(teach {r['teach_s']:.1f} s, replay {r['replay_s']:.1f} s)")


if __name__ == "__main__":
    main()
