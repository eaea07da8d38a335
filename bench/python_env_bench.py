#!/usr/bin/python3
"""Environment steps per second of socnav.VectorEnv from Python, for 1, 8 and 16
environments: each step renders every environment's depth frame and computes the expert's
labels; the actions are the expert's (from the previous step's info), or with --policy a
learned policy's, decided for all environments in one batched call; episodes autoreset.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_env_bench.py [--seconds 10] [--policy runs/quick/bc/best.pt]
"""
import argparse
import time

import socnav


def steps_per_second(num_envs: int, seconds: float, scenarios, policy) -> tuple:
    env = socnav.VectorEnv(scenarios, num_envs=num_envs, seed=1)
    obs, info = env.reset(seed=1)

    def step():
        nonlocal obs, info
        actions = policy.act(obs["depth"], obs["desired_force"]) if policy else info["expert_action"].copy()
        obs, _, _, _, info = env.step(actions)

    for _ in range(10):  # warm up
        step()
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        step()
        steps += 1
    elapsed = time.perf_counter() - start
    return steps * num_envs / elapsed, elapsed / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--scenarios", nargs="+", default=["passing", "crossing", "group_crossing"])
    parser.add_argument("--policy", help="a checkpoint or policy file that acts instead of the expert")
    args = parser.parse_args()
    policy = socnav.load_policy(args.policy) if args.policy else None
    print(f"actions: {args.policy or 'the expert labels'}")
    print(f"{'envs':>4s} {'env steps/s':>12s} {'ms per step() call':>19s}")
    for n in (1, 8, 16):
        rate, per_call_s = steps_per_second(n, args.seconds, args.scenarios, policy)
        print(f"{n:4d} {rate:12.0f} {per_call_s * 1e3:19.2f}")


if __name__ == "__main__":
    main()
