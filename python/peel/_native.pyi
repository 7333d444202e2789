# Stubs of the extension module (python/src/*.rs). The public, documented API is
# peel/__init__.py; these functions take every flag positionally and return JSON text or
# raw float64 bytes, which __init__.py turns into dicts, numpy arrays and DataFrames.
from typing import Any, Callable, Dict, List, Optional, Tuple

__all__ = ["__version__", "classify", "cli_defaults", "load", "lyapunov", "simulate", "stability", "sweep"]
__version__: str

def simulate(
    inertia: float, mass: float, velocity: float, t_end: float, dt: float,
    transient: float, perturb: float, rtol: float, atol: float, method: str,
    stiffness: float, radius: float, distance: float,
) -> Tuple[List[bytes], str]: ...
def stability(
    inertia: float, mass: float, velocity: float,
    stiffness: float, radius: float, distance: float,
) -> str: ...
def lyapunov(
    inertia: float, mass: float, velocity: float, t_end: float, transient: float,
    tangent_transient: float, k: int, tau: float, blocks: int, rtol: float, atol: float,
    method: str, tangent_tol: float, tangent_control: bool, growth_cap: Optional[float],
    measured_zero: bool, last_from_trace: bool, integrator: str, perturb: float,
    history_dt: Optional[float], stiffness: float, radius: float, distance: float,
) -> str: ...
def classify(
    inertia: float, mass: float, velocity: float, settings_file: Optional[str],
    settings_json: Optional[str], origin: str,
    stiffness: float, radius: float, distance: float,
) -> str: ...
def cli_defaults(command: str) -> Dict[str, str]: ...
def sweep(
    definition_file: Optional[str], definition_json: Optional[str], origin: str,
    out: Optional[str], threads: Optional[int], force_new: bool, shard: Optional[str],
    progress: Optional[Callable[[str], Any]],
) -> str: ...
def load(dir: str) -> Tuple[List[Tuple[str, str, Any]], Optional[str]]: ...
