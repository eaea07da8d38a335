#!/usr/bin/env python3
"""Environment steps per second of socnav.VectorEnv from Python, for 1 and 8 environments:
each step renders every environment's depth frame and computes the expert's labels; the
actions are the expert's (from the previous step's info), episodes autoreset.

    PYTHONPATH=build/python python3 bench/python_env_bench.py [--seconds 10]
"""
import argparse
import time

import socnav


def steps_per_second(num_envs: int, seconds: float, scenarios) -> tuple:
    env = socnav.VectorEnv(scenarios, num_envs=num_envs, seed=1)
    _, info = env.reset(seed=1)
    for _ in range(10):  # warm up
        _, _, _, _, info = env.step(info["expert_action"].copy())
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, _, _, info = env.step(info["expert_action"].copy())
        steps += 1
    elapsed = time.perf_counter() - start
    return steps * num_envs / elapsed, elapsed / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--scenarios", nargs="+", default=["passing", "crossing", "group_crossing"])
    args = parser.parse_args()
    print(f"{'envs':>4s} {'env steps/s':>12s} {'ms per step() call':>19s}")
    for n in (1, 8):
        rate, per_call_s = steps_per_second(n, args.seconds, args.scenarios)
        print(f"{n:4d} {rate:12.0f} {per_call_s * 1e3:19.2f}")


if __name__ == "__main__":
    main()
