"""Rocket-motor thrust curves and flight prediction: the ``thrust`` libraries from Python.

Every function calls the same Rust library as the ``thrust`` command and returns what it
prints: reports as dicts (the command's JSON), time series as NumPy arrays named like its CSV
columns. Nothing is computed here; the work runs in Rust with the GIL released.

>>> import thrust
>>> alpha = thrust.simulate("examples/alpha_c6.toml")
>>> round(alpha.report["apogee_m"])  # doctest: +SKIP
345
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _thrust
from ._thrust import ThrustError

__all__ = [
    "ThrustError",
    "Motor",
    "Flight",
    "read_motors",
    "compare",
    "simulate",
    "monte_carlo",
    "guide",
    "aero",
]

PathLike = Union[str, "os.PathLike[str]"]


class Motor:
    """One motor of a motor file: the fields of ``thrust info --format json`` as attributes
    (``designation``, ``total_impulse_ns``, ``burn_time_s``, ...), ``points`` an (n, 2)
    array of time (s) and thrust (N).

    >>> c6 = thrust.read_motors("motors/Estes_C6.eng")[0]  # doctest: +SKIP
    >>> c6.impulse_class, c6.points.shape  # doctest: +SKIP
    ('C', (16, 2))
    """

    def __init__(self, native: "_thrust.NativeMotor") -> None:
        self._native = native
        self._info: Dict[str, Any] = json.loads(native.info_json())
        for key, value in self._info.items():
            if key != "points":
                setattr(self, key, value)
        self.points: np.ndarray = native.points()

    def info(self) -> Dict[str, Any]:
        """The motor's object of ``thrust info --format json`` (points as a list)."""
        return dict(self._info)

    def curve(
        self,
        model: str = "linear",
        step: float = 0.001,
        degree: int = 4,
        mass: str = "impulse",
    ) -> Dict[str, np.ndarray]:
        """The thrust model (``linear``, ``spline`` or ``quartic`` of ``degree``) sampled
        every ``step`` seconds up to the burn end: arrays ``t_s``, ``thrust_n``,
        ``propellant_mass_kg`` and ``motor_mass_kg``, as ``thrust curve`` prints them."""
        return self._native.curve(model, step, degree, mass)

    def __repr__(self) -> str:
        return f"Motor({self._info['manufacturer']} {self._info['designation']}, {self._info['source']})"


class Flight:
    """A flown rocket: ``report`` is the dict of ``thrust sim --format json``, ``samples``
    the time series as arrays named like the columns of ``thrust sim --csv`` (NaN where the
    CSV leaves a cell empty)."""

    def __init__(self, report: Dict[str, Any], samples: Dict[str, np.ndarray]) -> None:
        self.report = report
        self.samples = samples

    def __repr__(self) -> str:
        return f"Flight(apogee_m={self.report.get('apogee_m')!r})"


def read_motors(path: PathLike, library: Optional[PathLike] = None) -> List[Motor]:
    """Every motor of a motor file (``.eng``, ``.rse``) or of a library name (``"C6-5"``).
    Entries that do not read are warned about (``UserWarning``); a file of which none reads
    raises :class:`ThrustError` with the position."""
    natives, problems = _thrust.read_motors(os.fspath(path), library)
    for problem in problems:
        warnings.warn(problem, stacklevel=2)
    return [Motor(native) for native in natives]


def compare(motors: Sequence[Union[Motor, PathLike]]) -> List[Dict[str, Any]]:
    """The JSON of ``thrust compare --format json``: one ``info`` object per motor plus its
    ``relative`` figures. Items are :class:`Motor` objects, paths or library names."""
    natives = []
    for item in motors:
        if isinstance(item, Motor):
            natives.append(item._native)
        else:
            natives.extend(m._native for m in read_motors(item))
    return json.loads(_thrust.compare(natives))


def simulate(
    rocket: Union[PathLike, str],
    motor: Optional[str] = None,
    overrides: Optional[Mapping[str, Any]] = None,
    base_dir: Optional[PathLike] = None,
    *,
    library: Optional[PathLike] = None,
    samples_step_s: float = 0.01,
) -> Flight:
    """Flies a rocket as ``thrust sim`` does.

    ``rocket`` is a path (``.toml`` or ``.ork``) or a rocket file's text (a ``str`` with a
    newline); ``motor`` replaces a one-motor rocket's motor (``--motor``); ``overrides``
    sets keys by TOML path without writing a file (``{"rocket.cd": 0.5}``; an unknown key
    raises :class:`ThrustError`); relative paths in rocket text resolve against
    ``base_dir`` (default: the current folder). Samples are ``samples_step_s`` apart and at
    every event, as ``--csv-step``.
    """
    report, samples = _thrust.simulate(
        rocket,
        motor,
        dict(overrides) if overrides is not None else None,
        base_dir,
        library,
        samples_step_s,
    )
    return Flight(json.loads(report), samples)


def monte_carlo(
    rocket: Union[PathLike, str],
    samples: int,
    seed: int = 1,
    *,
    base_dir: Optional[PathLike] = None,
    library: Optional[PathLike] = None,
    threads: Optional[int] = None,
    full_integration: bool = False,
) -> Dict[str, Any]:
    """A Monte Carlo run over the rocket's ``[dispersion]`` spreads, as ``thrust mc``: its
    JSON as a dict plus ``per_sample``, arrays ``apogee_m``, ``max_speed_mps``,
    ``landing_east_m``, ``landing_north_m`` and ``landing_speed_mps`` in sample order (NaN
    for a sample that could not be flown). Seeded results are the same on any thread
    count."""
    report, per_sample = _thrust.monte_carlo(
        rocket, samples, seed, base_dir, library, threads, full_integration
    )
    result = json.loads(report)
    result["per_sample"] = per_sample
    return result


def guide(
    rocket: Union[PathLike, str],
    library: Optional[PathLike] = None,
    *,
    stage: Optional[str] = None,
    base_dir: Optional[PathLike] = None,
) -> List[Dict[str, Any]]:
    """The rocket flown on every library motor that fits its mount, ranked by apogee: the
    entries of ``thrust guide --format json``."""
    return json.loads(_thrust.guide(rocket, library, stage, base_dir))


def aero(
    rocket: Union[PathLike, str],
    mach: float = 0.3,
    *,
    library: Optional[PathLike] = None,
    base_dir: Optional[PathLike] = None,
) -> Dict[str, Any]:
    """A rocket described by parts: mass, CG, CP, stability margin and C_D against Mach, the
    JSON of ``thrust aero --format json``."""
    return json.loads(_thrust.aero(rocket, mach, library, base_dir))
