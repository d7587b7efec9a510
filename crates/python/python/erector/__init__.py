"""erector: the shield-TBM segment erector plant from Python.

The plant is the rapier3d-f64 multibody erector in its tunnel (sensors, cylinders, faults,
metrics and pass criteria), the same code as the ``erector`` command line; the controller is
the paper's hybrid position/force/impedance controller (``"builtin"``) or yours.

    >>> import erector
    >>> sc = erector.load("scenarios/paper.toml", set={"sim.t_end_s": 10.0})
    >>> summary, trace = erector.run(sc)          # the built-in controller, in memory
    >>> sim = erector.Simulation(sc, controller=None)
    >>> while not sim.done:
    ...     m = sim.measurements()                  # what the sensors deliver
    ...     sim.step(my_law(m))                     # one controller period with your efforts

Errors: bad input is a ``ScenarioError`` (a ``ValueError``) with the CLI's one-line message
and ``.key``; wrong efforts are ``TypeError``/``ValueError``; stepping an ended simulation is
``SimulationDone`` (a ``RuntimeError``).
"""
from __future__ import annotations

import json
import math
import os
from typing import Any, Dict, Iterable, Optional, Tuple, Union

import numpy as np

from . import _erector
from ._erector import Model, Scenario, ScenarioError, SimulationDone, SimulationError

__version__ = _erector.__version__
__all__ = [
    "load",
    "run",
    "montecarlo",
    "Simulation",
    "Scenario",
    "Model",
    "Trace",
    "to_pandas",
    "ScenarioError",
    "SimulationDone",
    "SimulationError",
    "MODES",
]

#: The trace's ``mode`` values: which contact carries over 1 N at the sample.
MODES = ("free", "tips", "ring")


def _toml_value(v: Any) -> str:
    """A Python value as the TOML value of a ``--set key=value``."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, np.ndarray):
        return _toml_value(v.tolist())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"a scenario value must be a bool, number, string or list, got {type(v).__name__}")


def _sets(set: Union[None, Dict[str, Any], Iterable[str], str]) -> list:
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={_toml_value(v)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return [str(s) for s in set]


def load(
    path: Union[str, os.PathLike],
    set: Union[None, Dict[str, Any], Iterable[str]] = None,
    seed: Optional[int] = None,
    contact: Optional[str] = None,
    package_paths: Iterable[Union[str, os.PathLike]] = (),
) -> Scenario:
    """Reads and validates a scenario as ``erector run PATH --set k=v --seed N`` does.

    ``set``: overrides, a dict ``{"ring.rot_x_rad": 0.08}`` (Python values as TOML values)
    or ``"key=TOML value"`` strings as ``--set`` takes them, applied in order. ``contact``:
    ``"engine"`` or ``"analytic"`` (``--contact``). ``package_paths``: as ``--package-path``.
    The scene is built once to validate it (as ``erector check``). Raises ``ScenarioError``
    with the CLI's message and ``.key``.
    """
    sets = _sets(set)
    if contact is not None:
        sets.append(f"contact={json.dumps(contact)}")
    return _erector.load(os.fspath(path), sets, seed, [os.fspath(p) for p in package_paths])


class Trace(np.ndarray):
    """A run's trace: a numpy structured array, one record per controller sample; the
    fields are the CSV trace's columns (units in the names, ``trace.csv``'s header), float64,
    except ``mode`` (a string of ``MODES``)."""

    def to_pandas(self):
        """The trace as a pandas DataFrame (needs pandas)."""
        return to_pandas(self)

    @property
    def columns(self) -> Tuple[str, ...]:
        return tuple(self.dtype.names or ())


def _trace(names, table) -> Trace:
    dtype = [(n, "U4") if n == "mode" else (n, "f8") for n in names]
    out = np.empty(table.shape[0], dtype=dtype)
    modes = np.asarray(MODES)
    for k, n in enumerate(names):
        if n == "mode":
            out[n] = modes[table[:, k].astype(np.intp)]
        else:
            out[n] = table[:, k]
    return out.view(Trace)


def to_pandas(table: np.ndarray):
    """A structured array (a trace, a Monte Carlo table) as a pandas DataFrame."""
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas needs pandas: pip install pandas") from e
    if table.dtype.names is None:
        raise TypeError("to_pandas takes a whole trace or table, not one of its columns")
    return pd.DataFrame({n: np.asarray(table[n]) for n in table.dtype.names})


def run(
    scenario: Scenario,
    out: Union[None, str, os.PathLike] = None,
    force: bool = False,
) -> Tuple[Dict[str, Any], Trace]:
    """Runs the scenario with its built-in controller, as ``erector run``: returns the
    summary (``summary.json``'s keys) and the trace. Writes nothing unless ``out`` is given
    (then the run directory ``erector run --out OUT`` writes; ``force`` as ``--force``).
    The GIL is released while it runs."""
    summary, names, table = _erector.run_table(
        scenario, None if out is None else os.fspath(out), force
    )
    return summary, _trace(names, table)


def montecarlo(
    scenario: Scenario,
    runs: int,
    jobs: Optional[int] = None,
    seed: Optional[int] = None,
) -> np.ndarray:
    """``runs`` runs of the scenario, each with its own controller-model draw (run ``i``'s
    seed derives from ``seed``, default the scenario's, and ``i``, as ``erector montecarlo``),
    on ``jobs`` threads (default: every core), the GIL released. Returns ``runs.csv`` as a
    structured array: index, seed, the metric columns, stable, pass, failed."""
    metrics, rows = _erector.montecarlo_table(scenario, int(runs), jobs, seed)
    width = max([len(r[5]) for r in rows] + [1])
    dtype = (
        [("index", "i8"), ("seed", "u8")]
        + [(m, "f8") for m in metrics]
        + [("stable", "?"), ("pass", "?"), ("failed", f"U{width}")]
    )
    out = np.empty(len(rows), dtype=dtype)
    for i, (index, seed_i, values, stable, passed, failed) in enumerate(rows):
        out[i] = (index, seed_i, *values, stable, passed, failed)
    return out


class Simulation(_erector.Simulation):
    """One run of a scenario, stepped one controller period at a time from Python.

    ``Simulation(scenario, controller="builtin", trace=True)``; see ``__init__.pyi``.
    """

    def trace(self) -> Trace:
        """The rows recorded so far (one per sample stepped), as ``erector.run``'s trace."""
        names, table = self.trace_table()
        return _trace(names, table)
