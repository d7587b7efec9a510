"""A Gymnasium environment of the placement: ``erector.gym.PlacementEnv`` (needs gymnasium).

Observation (a ``Dict`` of float64 ``Box``es): what the sensors deliver, as
``Simulation.measurements()``: ``q``, ``qd``, ``ft_force``, ``ft_torque`` (the flange F/T
reading in S; 0 for a lost sample, ``info["ft_valid"]`` False), ``strokes``, ``efforts``,
``t`` (shape (1,)). Never the truth.

Action (``Box(-1, 1, (nq,), float32)``), by ``action``:

- ``"residual"`` (default): efforts added to the built-in controller's,
  ``tau = builtin + a * residual_scale * effort_limits``; ``a = 0`` is the paper's
  controller, which places the segment.
- ``"efforts"``: the efforts themselves, ``tau = a * effort_limits`` (no controller:
  gravity is yours to hold).

Each ``step`` is ``periods`` controller periods with the same action.

Reward, per step: ``-dt * (face_angle / 0.005 rad + face_gap / 0.01 m + inplane / 0.01 m)``
from the truth (the paper's three placement tolerances, each 1 at its limit; ``dt`` the
step's simulated time), and at the end of the run ``+10`` if it passes every criterion,
``-10`` if it diverged or lost the ring.

``terminated``: the run diverged (a health check stopped it: runaway, non-finite state) or
the ring was lost (``t_ring_lost_s``); ``truncated``: the run reached ``sim.t_end_s``
(shorten it with ``set={"sim.t_end_s": ...}``). ``info``: ``t``, ``ft_valid``, and at the
end ``summary``.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Optional, Union

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("erector.gym needs gymnasium: pip install gymnasium") from e

from . import Scenario, Simulation, load

_OBS = ("q", "qd", "ft_force", "ft_torque", "strokes", "efforts")


class PlacementEnv(gymnasium.Env):
    """The paper's placement as an episode (see the module's docstring)."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        scenario: Union[Scenario, str, os.PathLike] = "scenarios/paper.toml",
        set: Optional[Dict[str, Any]] = None,
        action: str = "residual",
        residual_scale: float = 0.05,
        periods: int = 1,
    ):
        if not isinstance(scenario, Scenario):
            scenario = load(scenario, set=set)
        elif set:
            raise ValueError("set= applies to a scenario path; load the Scenario with it instead")
        if action not in ("residual", "efforts"):
            raise ValueError(f'action must be "residual" or "efforts", got {action!r}')
        if periods < 1:
            raise ValueError(f"periods must be >= 1, got {periods}")
        self.scenario = scenario
        self.action_mode = action
        self.periods = int(periods)
        self.sim: Optional[Simulation] = None
        probe = Simulation(scenario, controller=None, trace=False)
        self._scale = probe.model.effort_limits * (residual_scale if action == "residual" else 1.0)
        nq, nt = scenario.nq, scenario.n_tips
        box = lambda n: spaces.Box(-np.inf, np.inf, (n,), np.float64)
        self.observation_space = spaces.Dict(
            {"q": box(nq), "qd": box(nq), "ft_force": box(3), "ft_torque": box(3),
             "strokes": box(nt), "efforts": box(nq), "t": spaces.Box(0.0, np.inf, (1,), np.float64)}
        )
        self.action_space = spaces.Box(-1.0, 1.0, (nq,), np.float32)

    def _observe(self):
        m = self.sim.measurements()
        obs = {k: np.nan_to_num(np.asarray(m[k], dtype=np.float64), nan=0.0, posinf=0.0, neginf=0.0) for k in _OBS}
        obs["t"] = np.array([m["t"]], dtype=np.float64)
        return obs, {"t": m["t"], "ft_valid": bool(m["ft_valid"])}

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        controller = "builtin" if self.action_mode == "residual" else None
        self.sim = Simulation(self.scenario, controller=controller, trace=False)
        self._steps, self._ring_met = 0, False
        self._check_every = max(1, round(0.1 / (self.sim.period * self.periods)))
        return self._observe()

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0) * self._scale
        sim, reward, t0 = self.sim, 0.0, self.sim.t
        for _ in range(self.periods):
            tau = sim.builtin_efforts() + a if self.action_mode == "residual" else a
            if not sim.step(tau):
                break
        tr = sim.truth()
        dt = sim.t - t0
        reward -= dt * (tr["face_angle_rad"] / 0.005 + tr["face_gap_m"] / 0.01
                        + np.hypot(tr["inplane_radial_m"], tr["inplane_tangential_m"]) / 0.01)
        obs, info = self._observe()
        terminated = truncated = False
        self._steps += 1
        # the ring lost is the summary's verdict (0.1 s under 1 N after flush): read every
        # 0.1 s of simulated time once the ring carries force (a summary costs ~250 us)
        watch = tr["ring_force_n"] > 1.0 or self._ring_met
        self._ring_met = watch
        if sim.done or (watch and self._steps % self._check_every == 0):
            s = sim.summary()
            lost = s.get("t_ring_lost_s") is not None
            terminated = (not s["stable"]) or lost
            truncated = sim.done and not terminated
            if terminated or truncated:
                info["summary"] = s
                reward += 10.0 if s["pass"] else (-10.0 if terminated else 0.0)
        return obs, float(reward), terminated, truncated, info
