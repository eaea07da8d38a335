"""socnav.load_policy on numpy observations: the batch equals row by row, inputs are checked,
and what cannot be loaded is named."""
import numpy as np
import pytest

import socnav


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
