"""A policy trained in PyTorch goes through socnav's own evaluation: examples/train_bc.py
trains and exports it as TorchScript with its observation contract, `socnav evaluate`
drives it, and what it decided is what the module computes on the same frame."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import torch

import socnav
from test_policy import TINY_COLLECT

REPO = pathlib.Path(__file__).resolve().parents[2]


def binary() -> str:
    path = os.environ.get("SOCNAV_BINARY")
    if not path:
        pytest.skip("SOCNAV_BINARY (the socnav program) is not set; ctest sets it")
    return path


@pytest.fixture(scope="module")
def exported(tmp_path_factory) -> pathlib.Path:
    """mine.pt from the example, trained one epoch on a tiny data set."""
    folder = tmp_path_factory.mktemp("torchscript")
    (folder / "collect.yaml").write_text(TINY_COLLECT)
    subprocess.run([binary(), "collect", "--config", "collect.yaml", "--out", "data.h5"], cwd=folder, check=True,
                   capture_output=True)
    trained = subprocess.run([sys.executable, str(REPO / "examples" / "train_bc.py"), "data.h5", "--epochs", "1",
                              "--export", "mine.pt", "--no-closed-loop"], cwd=folder, capture_output=True, text=True,
                             env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert trained.returncode == 0, trained.stdout + trained.stderr
    return folder


def evaluate(folder: pathlib.Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([binary(), "evaluate", *args], cwd=folder, capture_output=True, text=True)


def test_the_exported_policy_is_evaluated_and_decides_as_the_module_does(exported):
    run = evaluate(exported, "--policy", "mine=mine.pt", "--policy", "expert", "--scenario", "passing",
                   "--out", "eval")
    assert run.returncode == 0, run.stdout + run.stderr
    summary = json.loads((exported / "eval" / "summary.json").read_text())
    assert summary["policies"] == ["mine", "expert"]
    trajectory = json.loads((exported / "eval" / "trajectories" / "mine" / "passing_1001.json").read_text())
    # the same first frame from VectorEnv, through the module in Python
    env = socnav.VectorEnv("passing", num_envs=1)
    obs, _ = env.reset(options={"episode_seeds": [1001]})
    module = torch.jit.load(str(exported / "mine.pt"))
    with torch.no_grad():
        action = module(torch.from_numpy(obs["depth"]), torch.from_numpy(obs["desired_force"])).numpy()[0]
    np.testing.assert_allclose(trajectory["steps"][0]["action"], action, rtol=1e-5, atol=1e-6)


def test_a_module_without_its_contract_or_with_a_wrong_output_is_refused_in_one_line(exported):
    module = torch.jit.load(str(exported / "mine.pt"))
    module.save(str(exported / "bare.pt"))  # no extra file
    run = evaluate(exported, "--policy", "bare.pt", "--scenario", "passing", "--out", "bare_eval")
    assert run.returncode == 2 and "without its observation contract" in run.stderr, run.stderr
    assert not (exported / "bare_eval").exists()

    class ThreeActions(torch.nn.Module):
        def forward(self, depth: torch.Tensor, desired_force: torch.Tensor) -> torch.Tensor:
            return torch.zeros(depth.shape[0], 3)

    files = {"socnav_contract.json": ""}
    torch.jit.load(str(exported / "mine.pt"), _extra_files=files)
    contract = json.loads(files["socnav_contract.json"])
    torch.jit.script(ThreeActions()).save(str(exported / "three.pt"),
                                          _extra_files={"socnav_contract.json": json.dumps(contract)})
    run = evaluate(exported, "--policy", "three.pt", "--scenario", "passing", "--out", "three_eval")
    assert run.returncode == 2 and "forward returned a tensor of shape" in run.stderr, run.stderr
    run = evaluate(exported, "--policy", "mine.pt", "--stochastic", "--scenario", "passing", "--out", "s_eval")
    assert run.returncode == 2 and "drop --stochastic" in run.stderr, run.stderr
