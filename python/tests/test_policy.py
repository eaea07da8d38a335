"""socnav.load_policy on numpy observations: the batch equals row by row, inputs are checked,
and what cannot be loaded is named."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import socnav

# a data set and a generator as small as `socnav collect` and `socnav train-bc` accept
TINY_COLLECT = """scenarios: [passing]
sim_config: paper
sensor_config: paper
platform: ""
seed: 7
pairs: 128
eval_pairs: 32
eval_every_episodes: 5
record_every_steps: 2
pedestrian_perspectives: 1
threads: 1
"""
TINY_BC = """model: {stem_channels: 4, stream_channels: 4, hidden: 16}
optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 5, decay_factor: 0.7}
loss: {action_weight: 1.0, social_force_weight: 1.0}
epochs: 1
batch_size: 32
seed: 1
threads: 1
chunk_size: 32
checkpoint_every_epochs: 1
shuffle_buffer: 256
"""


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> pathlib.Path:
    """best.pt from `socnav train-bc` and the policy.socnav `socnav export` makes of it."""
    binary = os.environ.get("SOCNAV_BINARY")
    if not binary:
        pytest.skip("SOCNAV_BINARY (the socnav program) is not set; ctest sets it")
    folder = tmp_path_factory.mktemp("trained")
    (folder / "collect.yaml").write_text(TINY_COLLECT)
    (folder / "bc.yaml").write_text(TINY_BC)
    for args in (["collect", "--config", "collect.yaml", "--out", "data.h5"],
                 ["train-bc", "--config", "bc.yaml", "--data", "data.h5", "--out", "bc"],
                 ["export", "--policy", "bc/best.pt", "--out", "policy.socnav"]):
        subprocess.run([binary, *args], cwd=folder, check=True, capture_output=True)
    return folder


def test_an_untrained_generator_acts_on_the_env_observations():
    env = socnav.VectorEnv("passing", num_envs=4, seed=2)
    obs, _ = env.reset(seed=2)
    policy = socnav.load_policy("untrained", seed=7)
    assert policy.kind == "untrained" and policy.depth_shape == env.depth_shape
    actions = policy.act(obs["depth"], obs["desired_force"])
    assert actions.shape == (4, 2) and actions.dtype == np.float32 and np.isfinite(actions).all()
    # one forward pass for the batch gives what four single rows give
    for i in range(4):
        row = policy.act(obs["depth"][i : i + 1], obs["desired_force"][i : i + 1])
        np.testing.assert_allclose(row[0], actions[i], rtol=1e-5, atol=1e-6)
    # the same seed gives the same weights
    again = socnav.load_policy("untrained", seed=7).act(obs["depth"], obs["desired_force"])
    np.testing.assert_array_equal(again, actions)
    env.step(actions)


def test_inputs_of_the_wrong_shape_are_refused():
    policy = socnav.load_policy("untrained")
    with pytest.raises(ValueError, match=r"depth must have shape \(N, 50, 80\)"):
        policy.act(np.zeros((2, 40, 80), np.float32), np.zeros((2, 2), np.float32))
    with pytest.raises(ValueError, match=r"desired_force must have shape \(2, 2\)"):
        policy.act(np.zeros((2, 50, 80), np.float32), np.zeros((3, 2), np.float32))


def test_a_depth_frame_that_is_not_finite_is_an_error_not_a_nan_action():
    policy = socnav.load_policy("untrained")
    depth = np.ones((2, 50, 80), np.float32)
    depth[1, 3, 7] = np.nan
    with pytest.raises(ValueError, match=r"depth\[1\] holds nan at pixel 247: depth must be finite metres"):
        policy.act(depth, np.zeros((2, 2), np.float32))


def test_what_cannot_be_loaded_is_named(tmp_path):
    with pytest.raises(socnav.Error, match="greedy"):
        socnav.load_policy("greedy")
    missing = tmp_path / "none.pt"
    with pytest.raises(socnav.Error, match="none.pt"):
        socnav.load_policy(str(missing))
    corrupt = tmp_path / "policy.socnav"
    corrupt.write_bytes(b"socnav-policy\nformat_version 1\nmeta_bytes 9999\n")
    with pytest.raises(socnav.Error, match="policy.socnav"):
        socnav.load_policy(str(corrupt))


def test_a_checkpoint_and_its_exported_policy_file_act_alike(trained):
    env = socnav.VectorEnv("passing", num_envs=3, seed=4)
    obs, _ = env.reset(seed=4)
    checkpoint = socnav.load_policy(str(trained / "bc" / "best.pt"))
    exported = socnav.load_policy(str(trained / "policy.socnav"))
    assert (checkpoint.kind, exported.kind) == ("checkpoint", "policy_file")
    actions = checkpoint.act(obs["depth"], obs["desired_force"])
    assert actions.shape == (3, 2) and np.isfinite(actions).all()
    # the same weights: the batched forward pass and the robot's row-by-row one agree
    np.testing.assert_allclose(exported.act(obs["depth"], obs["desired_force"]), actions, rtol=1e-5, atol=1e-6)
    # both know the robot they were trained for, and refuse an environment that drives another
    assert checkpoint.platform == exported.platform == "sim_agent"
    assert socnav.load_policy(str(trained / "bc" / "best.pt"), env=env).kind == "checkpoint"
    waffle = socnav.VectorEnv("passing", num_envs=1, platform="turtlebot3_waffle")
    for spec in (trained / "bc" / "best.pt", trained / "policy.socnav"):
        with pytest.raises(socnav.Error, match=r"trained for platform sim_agent \(1.2 m/s, camera 1 m\), but "
                                               r"environment 0 drives turtlebot3_waffle .*platform='sim_agent'"):
            socnav.load_policy(str(spec), env=waffle)
    # another generator (untrained, the same size) acts otherwise
    other = socnav.load_policy("untrained").act(obs["depth"], obs["desired_force"])
    assert not np.allclose(other, actions)


def test_a_policy_refuses_an_environment_with_another_camera(trained, tmp_path):
    """The camera is part of the contract: a 70-degree policy on an 87-degree camera would
    act on frames it never saw, with no error."""
    paper = pathlib.Path(__file__).resolve().parents[2] / "configs"
    wide = (paper / "sensors" / "paper.yaml").read_text().replace("hfov_deg: 70.0", "hfov_deg: 87.0")
    (tmp_path / "wide.yaml").write_text(wide)
    env = socnav.VectorEnv("passing", num_envs=1, sensor_config=str(tmp_path / "wide.yaml"))
    for spec in (trained / "bc" / "best.pt", trained / "policy.socnav"):
        with pytest.raises(socnav.Error, match=r"trained on another camera than the environment renders "
                                               r"\(hfov_deg 70 and 87: its value, then the environment's\)"):
            socnav.load_policy(str(spec), env=env)
    # the same camera by another file is the same contract
    (tmp_path / "same.yaml").write_text((paper / "sensors" / "paper.yaml").read_text())
    same = socnav.VectorEnv("passing", num_envs=1, sensor_config=str(tmp_path / "same.yaml"))
    assert socnav.load_policy(str(trained / "bc" / "best.pt"), env=same).kind == "checkpoint"


def test_a_policy_of_a_robot_without_a_preset_names_the_file_to_make_its_environment(tmp_path):
    """A platform of your own has no preset name: the advice is its file, which VectorEnv takes."""
    binary = os.environ.get("SOCNAV_BINARY")
    if not binary:
        pytest.skip("SOCNAV_BINARY (the socnav program) is not set; ctest sets it")
    repo = pathlib.Path(__file__).resolve().parents[2]
    mybot = (repo / "configs" / "platforms" / "sim_agent.yaml").read_text()
    mybot = mybot.replace("name: sim_agent", "name: mybot").replace("max_speed_mps: 1.2", "max_speed_mps: 0.6")
    (tmp_path / "mybot.yaml").write_text(mybot)
    (tmp_path / "collect.yaml").write_text(TINY_COLLECT.replace('platform: ""', "platform: mybot.yaml"))
    (tmp_path / "bc.yaml").write_text(TINY_BC)
    for args in (["collect", "--config", "collect.yaml", "--out", "data.h5"],
                 ["train-bc", "--config", "bc.yaml", "--data", "data.h5", "--out", "bc"]):
        subprocess.run([binary, *args], cwd=tmp_path, check=True, capture_output=True)
    checkpoint = str(tmp_path / "bc" / "best.pt")
    with pytest.raises(socnav.Error, match=r"platform= the path of a YAML file of platform mybot"):
        socnav.load_policy(checkpoint, env=socnav.VectorEnv("passing", num_envs=1))
    env = socnav.VectorEnv("passing", num_envs=1, platform=str(tmp_path / "mybot.yaml"))
    assert socnav.load_policy(checkpoint, env=env).platform == "mybot"
