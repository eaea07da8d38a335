#!/usr/bin/env python3
"""Behavior cloning in Python: a small network trained with PyTorch on socnav's expert data
set, then driven in closed loop in socnav.VectorEnv on the scenarios' test seeds, beside
the expert and the blind `straight` floor. With --export it is saved as a TorchScript
policy that `socnav evaluate`, `report` and `view` take like their own.

    socnav collect --config examples/small_dataset.yaml --out data/small.h5
    PYTHONPATH=build/python python3 examples/train_bc.py data/small.h5 --epochs 3 --export mine.pt
    socnav evaluate --policy mine=mine.pt --policy expert --scenario passing --out runs/eval_mine
"""
import argparse
import json
import time

import h5py
import numpy as np
import torch
from torch import nn

import socnav

class Net(nn.Module):
    """Depth frame and desired force in, action (velocity / top speed) out; depth is scaled
    by the far limit of the camera that recorded the data."""

    def __init__(self, height: int, width: int, max_depth_m: float):
        super().__init__()
        self.max_depth_m = max_depth_m
        self.conv = nn.Sequential(
            nn.Conv2d(1, 16, 5, stride=2), nn.ReLU(),
            nn.Conv2d(16, 32, 3, stride=2), nn.ReLU(),
            nn.Conv2d(32, 32, 3, stride=2), nn.ReLU(),
            nn.Flatten())
        with torch.no_grad():
            features = self.conv(torch.zeros(1, 1, height, width)).shape[1]
        self.head = nn.Sequential(nn.Linear(features + 2, 128), nn.ReLU(), nn.Linear(128, 2))

    def forward(self, depth: torch.Tensor, desired_force: torch.Tensor) -> torch.Tensor:
        x = self.conv(depth.unsqueeze(1) / self.max_depth_m)
        return self.head(torch.cat([x, desired_force], dim=1))


def load(path: str):
    with h5py.File(path, "r") as f:
        split = f["split"][:]
        columns = {k: torch.from_numpy(f[k][:]) for k in ("depth", "desired_force", "action")}
    return columns, torch.from_numpy(split == 0), torch.from_numpy(split == 1)


def contract(path: str) -> dict:
    """The observation contract socnav checks a TorchScript policy by: the frame size, and the
    platform and sensor config the data set was recorded with (its provenance attributes)."""
    with h5py.File(path, "r") as f:
        attrs = f["provenance"].attrs
        platforms = [k for k in attrs if k.startswith("platform.")]
        if len(platforms) != 1:
            raise SystemExit(f"{path}: records {len(platforms)} platforms; a policy is trained for one")
        height, width = f["depth"].shape[1:]
        return {"format": "socnav-torchscript-policy", "width_px": int(width), "height_px": int(height),
                "platform": attrs[platforms[0]].decode(), "sensor_config": attrs["sensor_config"].decode()}


def far_m(sensor_config: str) -> float:
    """camera.far_m of a sensor config's YAML, without a YAML library: the line under camera:."""
    in_camera = False
    for line in sensor_config.splitlines():
        if not line.startswith(" "):
            in_camera = line.split("#")[0].strip() == "camera:"
        elif in_camera and line.strip().startswith("far_m:"):
            return float(line.split(":", 1)[1].split("#")[0])
    raise SystemExit("the data set's sensor_config names no camera.far_m")


def export(net: Net, contract_of: dict, out: str) -> None:
    """The network as TorchScript, its contract in the extra file socnav reads."""
    scripted = torch.jit.script(net.eval())
    scripted.save(out, _extra_files={"socnav_contract.json": json.dumps(contract_of)})
    print(f"saved {out}: socnav evaluate --policy NAME={out} runs it")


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
    parser.add_argument("--export", metavar="FILE.pt", help="save the trained network as a TorchScript policy")
    parser.add_argument("--no-closed-loop", action="store_true", help="skip the VectorEnv table")
    args = parser.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(2)

    data, train_rows, held_rows = load(args.dataset)
    print(f"{int(train_rows.sum())} training pairs, {int(held_rows.sum())} held out")
    recorded = contract(args.dataset)
    net = Net(*data["depth"].shape[1:], far_m(recorded["sensor_config"]))
    train(net, data, train_rows, held_rows, args.epochs, args.batch)
    if args.export:
        export(net, recorded, args.export)
    if args.no_closed_loop:
        return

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
