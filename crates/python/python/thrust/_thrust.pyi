"""Type stubs of the native module (the Rust half of the package)."""

import os
from typing import Dict, List, Optional, Tuple, Union

import numpy as np

_Path = Union[str, "os.PathLike[str]"]

class ThrustError(ValueError):
    """What thrust refuses, with the command line's message."""

    line: Optional[int]
    column: Optional[int]

class NativeMotor:
    def info_json(self) -> str: ...
    def points(self) -> np.ndarray: ...
    def curve(
        self, model: str = "linear", step_s: float = 0.001, degree: int = 4, mass: str = "impulse"
    ) -> Dict[str, np.ndarray]: ...

def read_motors(path: _Path, library: Optional[_Path] = None) -> Tuple[List[NativeMotor], List[str]]: ...
def compare(motors: List[NativeMotor]) -> str: ...
def simulate(
    rocket: _Path,
    motor: Optional[str] = None,
    overrides: Optional[Dict[str, object]] = None,
    base_dir: Optional[_Path] = None,
    library: Optional[_Path] = None,
    samples_step_s: float = 0.01,
) -> Tuple[str, Dict[str, np.ndarray]]: ...
def monte_carlo(
    rocket: _Path,
    samples: int,
    seed: int = 1,
    base_dir: Optional[_Path] = None,
    library: Optional[_Path] = None,
    threads: Optional[int] = None,
    full_integration: bool = False,
) -> Tuple[str, Dict[str, np.ndarray]]: ...
def guide(
    rocket: _Path, library: Optional[_Path] = None, stage: Optional[str] = None, base_dir: Optional[_Path] = None
) -> str: ...
def aero(
    rocket: _Path, mach: float = 0.3, library: Optional[_Path] = None, base_dir: Optional[_Path] = None
) -> str: ...
