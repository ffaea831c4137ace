"""Type stubs of the shoulderlab package (the extension module shoulderlab._native)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
ELEMENT_NAMES: List[str]
SUBJECT_PRESETS: List[str]

_Path = Union[str, "PathLike[str]"]
_Vec3 = Union[Tuple[float, float, float], Sequence[float], npt.ArrayLike]
_Load = Union[str, float]
_Shard = Union[str, Tuple[int, int]]

class ShoulderLabError(Exception):
    """A file that cannot be read or written, a model that cannot be evaluated."""

class ScenarioError(ValueError):
    """A scenario the model cannot use; the message names the field and what to do."""

class Motion:
    """The model's landmark trajectories (lab frame, metres)."""

    @staticmethod
    def from_file(
        path: _Path, *, landmarks: Optional[_Path] = ..., max_gap_frames: int = ...
    ) -> Motion: ...
    @staticmethod
    def from_arrays(
        time: npt.NDArray[np.float64],
        markers: Mapping[str, npt.NDArray[np.float64]],
        *,
        unit: str = "m",
        rate_hz: Optional[float] = ...,
        landmarks: Optional[_Path] = ...,
        max_gap_frames: int = ...,
        name: str = "arrays",
    ) -> Motion: ...
    @property
    def time(self) -> npt.NDArray[np.float64]: ...
    @property
    def sample_rate_hz(self) -> float: ...
    @property
    def landmarks(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    @property
    def gaps(self) -> List[str]: ...
    @property
    def implausible(self) -> List[str]: ...
    def __len__(self) -> int: ...

class Scenario:
    """Everything that defines a trial; validated on construction."""

    def __init__(
        self,
        *,
        subject: Optional[Union[str, Mapping[str, Any]]] = ...,
        stature_m: Optional[float] = ...,
        mass_kg: Optional[float] = ...,
        strength_nm: Optional[float] = ...,
        sex: Optional[str] = ...,
        target: Optional[Tuple[float, float, float]] = ...,
        azimuth: Optional[float] = ...,
        elevation: Optional[float] = ...,
        distance: Optional[float] = ...,
        motion: Optional[Union[_Path, Motion]] = ...,
        landmarks: Optional[_Path] = ...,
        max_gap_frames: Optional[int] = ...,
        cutoff_hz: Optional[float] = ...,
        window: Optional[Tuple[float, float]] = ...,
        load: Optional[_Load] = ...,
        hand_force: Optional[_Vec3] = ...,
        theta: Optional[float] = ...,
        objective: Optional[str] = ...,
        disable: Optional[Sequence[int]] = ...,
        bound_scale: Optional[float] = ...,
        dynamic: Optional[bool] = ...,
        alpha_c: Optional[str] = ...,
        solver: Optional[str] = ...,
    ) -> None: ...
    def replace(self, **changes: Any) -> Scenario: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Scenario: ...
    @staticmethod
    def from_file(path: _Path) -> Scenario: ...
    def to_file(self, path: _Path, *, force: bool = False) -> None: ...
    @property
    def command_line(self) -> Optional[str]: ...
    @property
    def subject(self) -> Dict[str, Any]: ...
    @property
    def theta(self) -> float: ...
    @property
    def load(self) -> str: ...
    @property
    def target(self) -> Tuple[float, float, float]: ...
    @property
    def hand_force(self) -> Tuple[float, float, float]: ...
    @property
    def disabled(self) -> List[int]: ...

class Result:
    """A solved trial; NaN where a frame is not solved (see status)."""

    @property
    def time(self) -> npt.NDArray[np.float64]: ...
    @property
    def forces_n(self) -> npt.NDArray[np.float64]: ...
    @property
    def nmfp(self) -> npt.NDArray[np.float64]: ...
    @property
    def shoulder_torque_nm(self) -> npt.NDArray[np.float64]: ...
    @property
    def static_shoulder_torque_nm(self) -> npt.NDArray[np.float64]: ...
    @property
    def shoulder_moment_nm(self) -> npt.NDArray[np.float64]: ...
    @property
    def elbow_flexion_torque_nm(self) -> npt.NDArray[np.float64]: ...
    @property
    def gh_contact_n(self) -> npt.NDArray[np.float64]: ...
    @property
    def ac_contact_n(self) -> npt.NDArray[np.float64]: ...
    @property
    def sc_contact_n(self) -> npt.NDArray[np.float64]: ...
    @property
    def gh_force_glenoid_n(self) -> npt.NDArray[np.float64]: ...
    @property
    def relative_residual(self) -> npt.NDArray[np.float64]: ...
    @property
    def status(self) -> List[str]: ...
    @property
    def solved(self) -> npt.NDArray[np.bool_]: ...
    @property
    def phase(self) -> Optional[List[str]]: ...
    @property
    def element_names(self) -> List[str]: ...
    @property
    def element_numbers(self) -> npt.NDArray[np.int64]: ...
    @property
    def fmax_n(self) -> npt.NDArray[np.float64]: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    def summary_json(self) -> Dict[str, Any]: ...
    @property
    def scenario(self) -> Scenario: ...
    @property
    def report(self) -> Optional[Dict[str, Any]]: ...
    @property
    def capable(self) -> Optional[Dict[str, Any]]: ...
    def write(self, dir: _Path, *, force: bool = False) -> None: ...
    def to_dataframe(self) -> Any: ...
    def __len__(self) -> int: ...

def solve(scenario: Scenario) -> Result: ...
def pose(
    *,
    plane: Optional[float] = ...,
    elevation: Optional[float] = ...,
    rotation: Optional[float] = ...,
    elbow: Optional[float] = ...,
    forearm: Optional[float] = ...,
    torso: Optional[float] = ...,
    subject: Optional[Union[str, Mapping[str, Any]]] = ...,
    alpha_c: Optional[str] = ...,
    load: Optional[_Load] = ...,
    hand_force: Optional[_Vec3] = ...,
    theta: Optional[float] = ...,
    population: int = 200,
    seed: int = 1,
) -> Result: ...
def reach(scenario: Scenario) -> Dict[str, Any]: ...
def envelope(
    scenario: Scenario,
    *,
    azimuth: str = "-45:135:15",
    elevation: str = "-30:90:15",
    distance: str = "40:100:10",
) -> Dict[str, Any]: ...
def study(
    *,
    subjects: Optional[Sequence[str]] = ...,
    theta: Optional[Sequence[float]] = ...,
    hand_force: Optional[_Vec3] = ...,
    solver: str = "fast",
    shard: Optional[_Shard] = ...,
    threads: Optional[int] = ...,
    population: Optional[int] = ...,
    seed: Optional[int] = ...,
    population_sex: str = "both",
) -> str: ...
def study_conditions(subjects: int, thetas: int) -> int: ...
def merge(parts: Sequence[Union[str, Tuple[str, str]]]) -> str: ...
def read_table(text: str) -> Any: ...
