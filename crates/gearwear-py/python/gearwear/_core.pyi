"""Type stubs of the native module (the package's functions wrap these)."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

class InputError(ValueError):
    field: Optional[str]

def scenario_toml(
    preset: Optional[str] = ..., toml: Optional[str] = ..., set: Sequence[Tuple[str, str]] = ...
) -> str: ...
def presets() -> List[Tuple[str, str]]: ...
def stage_toml(toml: str, k: int) -> str: ...
def tvms(scenario: str, points: Optional[int] = ...) -> Dict[str, Any]: ...
def wear(scenario: str, revs: Sequence[float]) -> Dict[str, Any]: ...
def simulate(
    scenario: str, revs: Sequence[float], duration: Optional[float] = ..., fs: Optional[float] = ...
) -> Dict[str, Any]: ...
def rig(
    scenario: str,
    revs: Sequence[float],
    fs: float = ...,
    length_revs: float = ...,
    fluctuation: float = ...,
    fluctuation_hz: float = ...,
    snr_db: Optional[float] = ...,
    ppr: int = ...,
    shaft: str = ...,
    seed: int = ...,
    housing: bool = ...,
) -> List[Dict[str, Any]]: ...
def simulate_train(
    scenario: str, revs: Sequence[float], duration: Optional[float] = ..., fs: Optional[float] = ...
) -> Dict[str, Any]: ...
def rig_train(
    scenario: str,
    revs: Sequence[float],
    accelerometers: Sequence[Union[str, Sequence[float]]] = ...,
    tach_shaft: str = ...,
    fs: float = ...,
    length_revs: float = ...,
    fluctuation: float = ...,
    fluctuation_hz: float = ...,
    snr_db: Optional[float] = ...,
    ppr: int = ...,
    seed: int = ...,
    housing: bool = ...,
) -> List[Dict[str, Any]]: ...
def tsa(
    vibration: np.ndarray,
    fs: float,
    tach: Optional[np.ndarray] = ...,
    pulses: Optional[np.ndarray] = ...,
    ppr: int = ...,
    teeth: Optional[int] = ...,
    train: Optional[str] = ...,
    shaft: Optional[str] = ...,
    speed_shaft: Optional[str] = ...,
    nominal_rpm: Optional[float] = ...,
    samples_per_rev: Optional[int] = ...,
    tacho_mesh: Optional[int] = ...,
    tacho_harmonic: Optional[int] = ...,
    tacho_band: Optional[float] = ...,
    tacho_search_pct: float = ...,
    band_limit: Union[float, str, None] = ...,
    speed_range: Optional[Tuple[float, float]] = ...,
) -> Dict[str, Any]: ...
def dataset(
    scenario: str,
    axes: Sequence[Tuple[str, Sequence[str]]],
    revs: Sequence[float],
    fs: float = ...,
    length_revs: float = ...,
    snr_db: Optional[float] = ...,
    seed: int = ...,
    progress: Optional[Callable[[int, int], Any]] = ...,
    shard: Optional[Tuple[int, int]] = ...,
) -> List[Dict[str, Any]]: ...
__version__: str

def contact(scenario: str, revs: float = ...) -> str: ...
def map(
    scenario: str,
    speeds_rpm: Sequence[float],
    torques: Sequence[float] = ...,
    revs: float = ...,
    sweep: str = ...,
    progress: Optional[Callable[[int, int], Any]] = ...,
) -> str: ...
def diagnose(
    scenario: str,
    records: Sequence[Tuple[np.ndarray, float, np.ndarray, float]],
    ppr: int = ...,
    unknown_gain: bool = ...,
    limit_depth_m: float = ...,
    transfer: str = ...,
) -> str: ...
