"""Type stubs of the erector package (the Rust extension's classes included)."""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
MODES: Tuple[str, str, str]

Path = Union[str, os.PathLike]
F64 = npt.NDArray[np.float64]
Efforts = Union[F64, List[float], Tuple[float, ...]]

class ScenarioError(ValueError):
    """Bad input, with the CLI's one-line message."""

    key: Optional[str]
    """The scenario key at fault (``"robot.q_start"``), when the loader names one."""
    kind: Optional[str]
    """Which loader refused it: ``"scenario"``, ``"model"``, ``"setup"``, ``"sweep"``."""

class SimulationDone(RuntimeError):
    """``step`` (or ``builtin_efforts``) on a simulation that has ended."""

class SimulationError(RuntimeError):
    """A failure inside a run that is not bad input."""

class Scenario:
    """A validated scenario (immutable): ``erector.load``'s result."""

    @property
    def name(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def path(self) -> str: ...
    @property
    def urdf(self) -> str: ...
    @property
    def hash(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def n_tips(self) -> int:
        """The acting thrust cylinders (their strokes are measured)."""
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def t_end_s(self) -> float: ...
    @property
    def dt_s(self) -> float:
        """The plant step (s)."""
    @property
    def rate_hz(self) -> float:
        """The controller rate (Hz): one ``Simulation.step`` is one period."""
    @property
    def contact(self) -> str: ...
    def toml(self) -> str:
        """The whole scenario as canonical TOML."""

class Model:
    """The controller's own rigid-body model (mismatched from the truth as the scenario's
    model error says). NOT the truth: a controller may use it, an evaluation must not."""

    def gravity(self, q: Efforts) -> F64:
        """φ(q), one effort per joint."""
    def bias(self, q: Efforts, qd: Efforts) -> F64:
        """C(q, q̇)q̇ + φ(q)."""
    def mass_matrix(self, q: Efforts) -> F64:
        """D(q), nq x nq."""
    def jacobian(self, q: Efforts, frame: str = "segment") -> F64:
        """6 x nq, rows [v; ω] in W (v of the frame's origin). ``frame``: "segment" (T),
        "sensor" (S) or a URDF link."""
    def frame_pose(self, q: Efforts, frame: str = "segment") -> Tuple[F64, F64]:
        """(position (3,), rotation matrix (3, 3)) of the frame in W."""
    @property
    def nq(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def damping(self) -> F64: ...
    @property
    def effort_limits(self) -> F64: ...
    @property
    def velocity_limits(self) -> F64: ...
    @property
    def frames(self) -> List[str]: ...

class Trace(np.ndarray):
    """A structured array: one record per controller sample, the CSV trace's columns."""

    def to_pandas(self) -> Any: ...
    @property
    def columns(self) -> Tuple[str, ...]: ...

class Simulation:
    """One run stepped from Python, one controller period per ``step``."""

    def __init__(
        self,
        scenario: Scenario,
        controller: Optional[str] = "builtin",
        trace: bool = True,
    ) -> None:
        """``controller``: "builtin" (the scenario's hybrid controller; ``step()`` without
        efforts uses it) or None (no controller: your efforts, held from period to period,
        zero at the start). ``trace``: keep every row for ``trace()``."""
    def step(self, tau: Optional[Efforts] = None) -> bool:
        """One controller period: this sample with the efforts ``tau`` (float64, shape
        (nq,), finite; N m or N per joint, model order; locked joints ignore theirs), else
        the built-in controller's (controller=None: the last efforts), then the plant to the
        next sample. Returns whether the run goes on. Raises TypeError (dtype, type),
        ValueError (shape, NaN or inf), SimulationDone (the run has ended)."""
    def builtin_efforts(self) -> F64:
        """The built-in controller's efforts at this sample. It updates now, once a sample:
        ``sim.step(sim.builtin_efforts())`` runs exactly as ``sim.step()``, and as
        ``erector run`` (the same trace, bit for bit). Modify them to wrap it."""
    def measurements(self) -> Dict[str, Any]:
        """What the sensors deliver at this sample: ``t`` (s), ``q``, ``qd`` (encoders, nq),
        ``ft_force`` (N), ``ft_torque`` (N m): the flange F/T reading in the sensor frame S,
        ``ft_valid``, ``ft_saturated``, ``ft_seq``, ``strokes`` (m, per acting cylinder),
        ``efforts`` (the actuators' measured efforts), ``step_radial_m``, ``step_roll_rad``
        (the alignment sensor, NaN without one)."""
    def efforts(self) -> F64:
        """The efforts commanded at the last sample."""
    def truth(self) -> Dict[str, Any]:
        """Evaluation only: ``q``, ``qd`` (true), ``segment_p_W``, ``segment_R_W``,
        ``contact_force_W``, ``contact_torque_T_W`` (about T), per source (``source_names``:
        ring, tip0, ...) ``source_force_W``, ``source_point_W`` (n, 3),
        ``source_penetration_m``; ``strokes``, ``cylinder_force_n``, ``face_angle_rad``,
        ``face_gap_m``, ``inplane_radial_m``, ``inplane_tangential_m``, ``ring_force_n``."""
    def summary(self) -> Dict[str, Any]:
        """The summary so far (``summary.json``'s keys; final once ``done``)."""
    def trace(self) -> Trace:
        """The rows recorded so far."""
    def trace_table(self) -> Tuple[List[str], F64]: ...
    def setup(self) -> Dict[str, Any]:
        """What a controller is told at build time: ``period_s``, ``dt_s``, ``t_end_s``,
        ``f_d_n``, ``locked`` (joint indices), ``segment_frame``, ``sensor_frame``,
        ``leading_face_centre_T`` (3,), ``cylinder_tips0_W``."""
    @property
    def t(self) -> float:
        """Time of this sample (s)."""
    @property
    def done(self) -> bool: ...
    @property
    def period(self) -> float: ...
    @property
    def nq(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def model(self) -> Model:
        """The controller's model (not the truth)."""

def load(
    path: Path,
    set: Union[None, Dict[str, Any], Iterable[str]] = None,
    seed: Optional[int] = None,
    contact: Optional[str] = None,
    package_paths: Iterable[Path] = (),
) -> Scenario: ...
def run(
    scenario: Scenario, out: Optional[Path] = None, force: bool = False
) -> Tuple[Dict[str, Any], Trace]: ...
def montecarlo(
    scenario: Scenario, runs: int, jobs: Optional[int] = None, seed: Optional[int] = None
) -> np.ndarray: ...
def to_pandas(table: np.ndarray) -> Any: ...
