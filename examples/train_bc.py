#!/usr/bin/env python3
"""Behavior cloning in Python: a small network trained with PyTorch on socnav's expert data
set, then driven in closed loop in socnav.VectorEnv on the scenarios' test seeds, beside
the expert and the blind `straight` floor.

    socnav collect --config examples/small_dataset.yaml --out data/small.h5
    PYTHONPATH=build/python python3 examples/train_bc.py data/small.h5 --epochs 3
"""
import argparse
import time

import h5py
import numpy as np
import torch
from torch import nn

import socnav

MAX_DEPTH_M = 3.5  # the camera's far_m (configs/sensors/paper.yaml)


class Net(nn.Module):
    """Depth frame and desired force in, action (velocity / top speed) out."""

    def __init__(self, height: int, width: int):
        super().__init__()
        self.conv = nn.Sequential(
            nn.Conv2d(1, 16, 5, stride=2), nn.ReLU(),
            nn.Conv2d(16, 32, 3, stride=2), nn.ReLU(),
            nn.Conv2d(32, 32, 3, stride=2), nn.ReLU(),
            nn.Flatten())
        with torch.no_grad():
            features = self.conv(torch.zeros(1, 1, height, width)).shape[1]
        self.head = nn.Sequential(nn.Linear(features + 2, 128), nn.ReLU(), nn.Linear(128, 2))

    def forward(self, depth: torch.Tensor, desired_force: torch.Tensor) -> torch.Tensor:
        x = self.conv(depth.unsqueeze(1) / MAX_DEPTH_M)
        return self.head(torch.cat([x, desired_force], dim=1))


def load(path: str):
    with h5py.File(path, "r") as f:
        split = f["split"][:]
        columns = {k: torch.from_numpy(f[k][:]) for k in ("depth", "desired_force", "action")}
    return columns, torch.from_numpy(split == 0), torch.from_numpy(split == 1)


def train(net: Net, data, train_rows, held_rows, epochs: int, batch: int) -> None:
    optimizer = torch.optim.Adam(net.parameters(), lr=1e-3)
    index = torch.nonzero(train_rows).squeeze(1)
    held = torch.nonzero(held_rows).squeeze(1)
    for epoch in range(1, epochs + 1):
        start = time.perf_counter()
        net.train()
        order = index[torch.randperm(len(index))]
        losses = []
        for first in range(0, len(order), batch):
            rows = order[first:first + batch]
            loss = nn.functional.mse_loss(net(data["depth"][rows], data["desired_force"][rows]), data["action"][rows])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
        net.eval()
        with torch.no_grad():
            held_loss = nn.functional.mse_loss(net(data["depth"][held], data["desired_force"][held]),
                                               data["action"][held]).item()
        print(f"epoch {epoch}: train loss {np.mean(losses):.4f}, held-out loss {held_loss:.4f} "
              f"({time.perf_counter() - start:.1f} s)")


def closed_loop(scenario: str, act) -> list:
    """Every test seed of `scenario` once, one environment each; the outcomes in seed order."""
    probe = socnav.VectorEnv(scenario)
    seeds = probe.test_seeds[0]
    env = socnav.VectorEnv(scenario, num_envs=len(seeds))
    obs, info = env.reset(options={"episode_seeds": seeds})
    outcome = [None] * len(seeds)
    while any(o is None for o in outcome):
        obs, _, _, _, info = env.step(act(obs, info))
        for i in np.flatnonzero(info["_metrics"]):
            if outcome[i] is None:
                outcome[i] = (info["metrics"]["outcome"][i], info["metrics"]["travel_time_s"][i])
    return outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset")
    parser.add_argument("--epochs", type=int, default=3)
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(2)

    data, train_rows, held_rows = load(args.dataset)
    print(f"{int(train_rows.sum())} training pairs, {int(held_rows.sum())} held out")
    net = Net(*data["depth"].shape[1:])
    train(net, data, train_rows, held_rows, args.epochs, args.batch)

    def learned(obs, info):
        with torch.no_grad():
            return net(torch.from_numpy(obs["depth"]), torch.from_numpy(obs["desired_force"])).numpy()

    drivers = {"bc (python)": learned,
               "expert": lambda obs, info: info["expert_action"].copy(),
               "straight": lambda obs, info: obs["desired_force"].copy()}
    with h5py.File(args.dataset, "r") as f:
        scenarios = f["provenance"].attrs["scenario_names"].decode().split(",")
    print(f"{'scenario':22s} {'policy':12s} reached  mean travel time")
    for scenario in scenarios:
        for name, act in drivers.items():
            outcomes = closed_loop(scenario, act)
            reached = [t for o, t in outcomes if o == "reached_goal"]
            mean_s = f"{np.mean(reached):.1f} s" if reached else "-"
            print(f"{scenario:22s} {name:12s} {len(reached):3d}/{len(outcomes):<3d}  {mean_s}")


if __name__ == "__main__":
    main()
