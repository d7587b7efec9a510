"""Issue 32: the Gymnasium environment passes gymnasium's own checker."""
import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import erector  # noqa: E402
from conftest import PAPER  # noqa: E402
from erector.gym import PlacementEnv  # noqa: E402


def test_check_env_passes():
    env = PlacementEnv(PAPER, set={"sim.t_end_s": 0.5})
    check_env(env, skip_render_check=True)


def test_zero_residual_is_the_builtin_controller_and_efforts_alone_fall():
    env = PlacementEnv(erector.load(PAPER, set={"sim.t_end_s": 0.2}), periods=10)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.zeros(7, dtype=np.float32))
        done = terminated or truncated
    assert truncated and not terminated and info["summary"]["stable"]
    # bare efforts of zero: the arm falls, the health check stops the run: terminated
    env = PlacementEnv(erector.load(PAPER, set={"sim.t_end_s": 2.0}), action="efforts", periods=10)
    env.reset()
    for _ in range(200):
        obs, reward, terminated, truncated, info = env.step(np.zeros(7, dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and not info["summary"]["stable"] and reward < 0
