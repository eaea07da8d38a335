"""socnav.VectorEnv as a learner meets it: shapes and dtypes, determinism, rewards that add
up to the distance gained, termination against truncation, autoreset, refused actions."""
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import socnav

CONTROL_DT_S = 0.1  # configs/sim/paper.yaml
GOAL_RADIUS_M = 0.3

# no pedestrians: a robot 4 m from its goal in an empty corridor, a 2 s time limit
EMPTY_CORRIDOR = """
name: empty_corridor
description: "The robot alone, 4 m from its goal."
timeout_s: 2
layout:
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
robot:
  platform: sim_agent
  start: {x: -2.0, y: 0.0, heading_deg: 0}
  goal: {x: 2.0, y: 0.0}
test_seeds: [1]
"""


@pytest.fixture
def corridor(tmp_path: pathlib.Path) -> str:
    path = tmp_path / "empty_corridor.yaml"
    path.write_text(EMPTY_CORRIDOR.replace("timeout_s: 2", "timeout_s: 30"))
    return str(path)


@pytest.fixture
def short_corridor(tmp_path: pathlib.Path) -> str:
    path = tmp_path / "short_corridor.yaml"
    path.write_text(EMPTY_CORRIDOR)
    return str(path)


def run_until_done(env, policy, max_steps=1000):
    """Steps a one-environment env until its episode ends; returns rewards, the last step and the count."""
    obs, info = env.reset(seed=0)
    rewards = []
    for k in range(1, max_steps + 1):
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        rewards.append(float(reward[0]))
        if terminated[0] or truncated[0]:
            return rewards, (obs, terminated, truncated, info), k
    raise AssertionError("episode did not end")


def test_shapes_and_dtypes():
    env = socnav.VectorEnv(["passing", "crossing"], num_envs=3, seed=5)
    obs, info = env.reset(seed=5)
    h, w = env.depth_shape
    assert (h, w) == (50, 80)  # configs/sensors/paper.yaml
    assert obs["depth"].shape == (3, h, w) and obs["depth"].dtype == np.float32
    assert obs["desired_force"].shape == (3, 2) and obs["desired_force"].dtype == np.float32
    # the desired force is the unit vector toward the goal
    np.testing.assert_allclose(np.linalg.norm(obs["desired_force"], axis=1), 1.0, rtol=1e-5)
    assert info["expert_action"].shape == (3, 2) and info["expert_action"].dtype == np.float32
    assert list(info["scenario_index"]) == [0, 1, 0]
    assert env.scenarios == ["passing", "crossing"]
    obs2, reward, terminated, truncated, info = env.step(np.zeros((3, 2)))
    assert reward.shape == (3,) and reward.dtype == np.float64
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert not info["_metrics"].any()
    # views of the environment's buffers: no copy, overwritten by the next step
    assert np.shares_memory(obs["depth"], obs2["depth"])
    assert (obs2["depth"] >= 0).all() and (obs2["depth"] <= 3.5).all() and (obs2["depth"] > 0).any()


def test_spaces_describe_what_reset_and_step_exchange():
    env = socnav.VectorEnv(["passing", "crossing"], num_envs=3, seed=5)
    obs, info = env.reset(seed=5)
    single, batched = env.single_observation_space, env.observation_space
    # the camera's 50 x 80 frame in metres up to its 3.5 m range (configs/sensors/paper.yaml)
    assert single["depth"].shape == (50, 80) and batched["depth"].shape == (3, 50, 80)
    assert single["depth"].dtype == np.float32
    assert float(single["depth"].low.min()) == 0.0 and float(single["depth"].high.max()) == pytest.approx(3.5)
    assert batched["desired_force"].shape == (3, 2)
    for key in ("depth", "desired_force"):
        assert batched[key].contains(obs[key]), key
    assert env.single_action_space.shape == (2,) and env.action_space.shape == (3, 2)
    assert env.action_space.contains(info["expert_action"])
    assert not env.action_space.contains(np.full((3, 2), 2.0, np.float32))
    sample = env.action_space.sample()
    assert sample.shape == (3, 2) and env.action_space.contains(sample)
    env.step(sample)


def test_close_ends_the_environment():
    with socnav.VectorEnv("passing", num_envs=1) as env:
        env.reset(seed=1)
        assert not env.closed
    assert env.closed
    with pytest.raises(socnav.Error, match="closed"):
        env.step(np.zeros((1, 2)))
    with pytest.raises(socnav.Error, match="closed"):
        env.reset(seed=1)


def test_a_negative_seed_is_named():
    env = socnav.VectorEnv("passing", num_envs=1)
    with pytest.raises(ValueError, match=r"VectorEnv.reset: seed must be 0 or more, got -1"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match=r"VectorEnv: seed must be 0 or more, got -3"):
        socnav.VectorEnv("passing", seed=-3)


def test_same_seed_same_episodes_whatever_the_number_of_environments():
    def record(num_envs, seed):
        env = socnav.VectorEnv("passing", num_envs=num_envs, seed=seed)
        obs, info = env.reset(seed=seed)
        frames = [(obs["depth"][0].copy(), info["episode_seed"][0])]
        for _ in range(30):
            obs, reward, _, _, info = env.step(info["expert_action"].copy())
            frames.append((obs["depth"][0].copy(), float(reward[0])))
        return frames

    one, four, other = record(1, 11), record(4, 11), record(1, 12)
    for (a, ra), (b, rb) in zip(one, four):
        np.testing.assert_array_equal(a, b)
        assert ra == rb
    assert one[0][1] != other[0][1]


def test_the_expert_reaches_the_goal_of_a_passing_test_seed():
    env = socnav.VectorEnv("passing", num_envs=1)
    obs, info = env.reset(options={"episode_seeds": [1008]})
    assert info["episode_seed"][0] == 1008
    start_m = float(info["goal_distance_m"][0])
    total = 0.0
    for step in range(1, 400):
        obs, reward, terminated, truncated, info = env.step(info["expert_action"].copy())
        total += float(reward[0])
        if terminated[0] or truncated[0]:
            break
    assert terminated[0] and not truncated[0]
    m = info["metrics"]
    assert info["_metrics"][0] and m["outcome"][0] == "reached_goal"
    assert m["steps"][0] == step and m["collisions"][0] == 0
    assert m["travel_time_s"][0] == pytest.approx(step * CONTROL_DT_S)
    # what the C++ episode loop gives the expert on this seed:
    # `socnav simulate --scenario passing --seed 1008`: reached_goal after 8.3 s, min-dist 0.81 m
    assert m["travel_time_s"][0] == pytest.approx(8.3)
    assert m["min_dist_m"][0] == pytest.approx(0.81, abs=0.005)
    # the progress terms telescope: the distance gained, plus the goal's bonus of 1
    end_m = float(info["goal_distance_m"][0])
    assert end_m <= GOAL_RADIUS_M
    assert total == pytest.approx(start_m - end_m + 1.0, abs=1e-9)


# a pillar of radius 0.3 m standing 1.5 m ahead of the robot, nobody else
PILLAR_AHEAD = """
name: pillar_ahead
description: "The robot alone, a pillar between it and its goal."
timeout_s: 10
layout:
  walls:
    - [-9, -2, 9, -2]
    - [-9, 2, 9, 2]
obstacles:
  - {shape: cylinder, centre: {x: -0.5, y: 0.0}, radius_m: 0.3, height_m: 2.5}
robot:
  platform: sim_agent
  start: {x: -2.0, y: 0.0, heading_deg: 0}
  goal: {x: 2.0, y: 0.0}
test_seeds: [1]
"""


def test_an_obstacle_scenario_loads_and_its_expert_reaches_the_goal():
    env = socnav.VectorEnv("pillar_corridor", num_envs=1)
    assert env.test_seeds[0][0] == 7001
    obs, info = env.reset(options={"episode_seeds": [7001]})
    for step in range(1, 400):
        obs, reward, terminated, truncated, info = env.step(info["expert_action"].copy())
        if terminated[0] or truncated[0]:
            break
    m = info["metrics"]
    assert m["outcome"][0] == "reached_goal" and m["collisions"][0] == 0
    # `socnav simulate --scenario pillar_corridor --seed 7001`: reached_goal after 9.9 s, min-dist 1.48 m
    assert m["travel_time_s"][0] == pytest.approx(9.9)
    assert m["min_dist_m"][0] == pytest.approx(1.48, abs=0.005)


def test_driving_into_a_pillar_ends_in_an_obstacle_collision(tmp_path):
    path = tmp_path / "pillar_ahead.yaml"
    path.write_text(PILLAR_AHEAD)
    env = socnav.VectorEnv(str(path), num_envs=1)
    obs, info = env.reset(seed=0)
    h, w = env.depth_shape
    # the camera sees the pillar's front, 1.5 - 0.3 = 1.2 m ahead, in the middle of the frame
    assert obs["depth"][0, h // 2, w // 2 - 1 : w // 2 + 1].mean() == pytest.approx(1.2, abs=0.01)
    for step in range(1, 100):
        obs, reward, terminated, truncated, info = env.step(np.array([[1.0, 0.0]]))
        if terminated[0] or truncated[0]:
            break
    assert terminated[0] and not truncated[0]
    assert info["metrics"]["outcome"][0] == "obstacle_collision"
    assert info["metrics"]["collisions"][0] == 1


def test_driving_straight_in_an_empty_corridor_terminates_at_the_goal(corridor):
    env = socnav.VectorEnv(corridor, num_envs=1)
    rewards, (obs, terminated, truncated, info), steps = run_until_done(env, lambda obs, info: obs["desired_force"].copy())
    assert terminated[0] and not truncated[0]
    # 3.7 m to the goal's radius at no more than 1.2 m/s (sim_agent), accelerating at 2 m/s^2
    # from rest over the first 0.36 m (0.6 s): 0.6 + 3.34 / 1.2 = 3.38 s, 34 steps, give or
    # take the one the integration's discretisation may shift
    assert abs(steps - math.ceil((0.6 + (3.7 - 0.36) / 1.2) / CONTROL_DT_S)) <= 1
    assert sum(rewards) == pytest.approx(4.0 - float(info["goal_distance_m"][0]) + 1.0, abs=1e-9)
    assert math.isnan(info["metrics"]["min_dist_m"][0])  # no pedestrian


def test_standing_still_is_truncated_at_the_time_limit_then_autoreset(short_corridor):
    env = socnav.VectorEnv(short_corridor, num_envs=1, seed=3)
    rewards, (obs, terminated, truncated, info), steps = run_until_done(env, lambda obs, info: np.zeros((1, 2)))
    assert steps == 20  # 2 s / 0.1 s
    assert truncated[0] and not terminated[0]
    assert info["metrics"]["outcome"][0] == "timeout" and math.isnan(info["metrics"]["travel_time_s"][0])
    assert rewards == [0.0] * 20
    first_seed = int(info["episode_seed"][0])
    # the next step starts the next episode, ignoring its action
    obs, reward, terminated, truncated, info = env.step(np.ones((1, 2)))
    assert reward[0] == 0.0 and not terminated[0] and not truncated[0] and not info["_metrics"][0]
    assert int(info["episode_seed"][0]) != first_seed
    assert info["goal_distance_m"][0] == pytest.approx(4.0)


def test_bad_actions_raise_one_clear_error():
    env = socnav.VectorEnv("passing", num_envs=2)
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"actions must have shape \(2, 2\), got \(2\)"):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match=r"actions must have shape \(2, 2\), got \(3, 2\)"):
        env.step(np.zeros((3, 2)))
    with pytest.raises(socnav.Error, match=r"actions\[1\] = \(nan, 0.0+\) is not finite"):
        env.step(np.array([[0.0, 0.0], [np.nan, 0.0]]))
    with pytest.raises(ValueError):
        env.step("forward")


def test_bad_configuration_names_what_is_wrong():
    with pytest.raises(socnav.Error, match="num_envs"):
        socnav.VectorEnv("passing", num_envs=0)
    with pytest.raises(socnav.Error, match="nowhere"):
        socnav.VectorEnv("nowhere", num_envs=1)
    with pytest.raises(socnav.Error, match="collision_penalty"):
        socnav.VectorEnv("passing", collision_penalty=-1.0)


def test_odd_inputs_are_socnav_errors_not_crashes_or_silent_casts(tmp_path):
    with pytest.raises(socnav.Error, match=r"scenarios\[0\] must be a name \(str\), not NoneType"):
        socnav.VectorEnv([None])
    with pytest.raises(socnav.Error, match="scenarios must be a name or a list of names, not int"):
        socnav.VectorEnv(3)
    env = socnav.VectorEnv("passing", num_envs=2)
    with pytest.raises(socnav.Error, match=r"episode_seeds\[1\] must be 0 or more"):
        env.reset(options={"episode_seeds": [1, -2]})
    with pytest.raises(socnav.Error, match=r"episode_seeds\[0\] must be below 2\*\*64"):
        env.reset(options={"episode_seeds": [2**70, 1]})
    env.reset(seed=1)
    with pytest.raises(socnav.Error, match="actions must be real numbers, not of dtype complex128"):
        env.step(np.zeros((2, 2), complex))
    with pytest.raises(socnav.Error, match="not a masked one"):
        env.step(np.ma.masked_array(np.zeros((2, 2)), mask=[[1, 0], [0, 0]]))
    with pytest.raises(socnav.Error, match="width_px and height_px must be within"):
        socnav.load_policy("untrained", width_px=10**9)
    with pytest.raises(socnav.Error, match="/dev/zero: is not a regular file"):
        socnav.VectorEnv("passing", sim_config="/dev/zero")
    # a message quoting bytes of invalid UTF-8 (a key in a config) still reads
    odd = tmp_path / "odd.yaml"
    paper = (pathlib.Path(__file__).resolve().parents[2] / "configs" / "sim" / "paper.yaml").read_bytes()
    odd.write_bytes(paper.replace(b"dynamics:\n", b"dynamics:\n  k_\xff\xfe: 1\n", 1))
    with pytest.raises(socnav.Error, match="odd.yaml") as raised:
        socnav.VectorEnv("passing", sim_config=str(odd))
    assert "\ufffd" in str(raised.value)


def test_an_interpreter_without_numpy_is_told_at_import_which_one_to_use():
    # numpy hidden as in an interpreter that lacks it (a pyenv python3 first on PATH): the
    # import fails at once and names the interpreter the module was built for
    script = "import sys; sys.modules['numpy'] = None; import socnav"
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=dict(os.environ))
    assert run.returncode != 0
    assert "ImportError: socnav needs numpy, which " + sys.executable + " does not have" in run.stderr
    assert "the module was built for " in run.stderr and "script.py)" in run.stderr
