"""What one closed-loop simulation run is: plant, controller, events and forces, as data.

A scenario file (TOML, sim/scenarios/*.toml) is parsed by ``sim.config`` into these frozen
dataclasses; the engines (``sim.engine``: the C loop and the Python loop through the
runtime's binding) consume them and return a ``sim.log.Log``. Units are SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum


class ForceKind(StrEnum):
    """External tip forces (paper eq. 13 and the pHRI hand)."""

    NONE = "none"
    SINUSOID = "sinusoid"  # eq. 13: F = (a1 sin(2 pi t/t1), a2 sin(2 pi t/t2), a3 cos(2 pi t/t3))
    HALF_SINE = "half_sine"  # eq. 13 y-row restricted to [t_on, t_off]: 2 N bump of Condition 3
    HAND = "hand"  # spring from a moving anchor + damper against the world, [t_on, t_off]


@dataclass(frozen=True)
class Force:
    kind: ForceKind = ForceKind.NONE
    amplitude: tuple[float, float, float] = (0.0, 0.0, 0.0)  # a1, a2, a3 [N]
    period: tuple[float, float, float] = (1.0, 1.0, 1.0)  # t1, t2, t3 [s]
    t_on: float = 0.0  # [s] force active from ...
    t_off: float = float("inf")  # [s] ... until (exclusive)
    # HAND: anchor moves linearly from hand_from to hand_to during [t_on, t_move_end],
    # then stays; F = k (anchor - x) - d xdot while t_on <= t < t_off
    hand_from: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m]
    hand_to: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m]
    t_move_end: float = 0.0  # [s]
    hand_k: float = 0.0  # [N/m]
    hand_d: float = 0.0  # [N s/m]


@dataclass(frozen=True)
class PlantSpec:
    """The true robot."""

    parameter_set: str = "cavusoglu2002"
    rotor_inertia: bool = False
    friction: bool = False  # Coulomb (tanh-smoothed) + viscous, params file [device]
    hard_stops: bool = True  # springs outside the joint limits (params file [device])
    encoder_quantization: bool = False  # round q to the joint resolution
    noise_std: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [rad] Gaussian on q
    seed: int = 1
    q0: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [rad] initial pose (at rest)
    integrator: str = "rk4"  # "rk4" (fixed) or "dopri5" (adaptive)
    substeps: int = 10  # RK4 steps per 1 ms controller tick (10 -> 10 kHz)
    rtol: float = 1e-10  # dopri5
    atol: float = 1e-12  # dopri5


@dataclass(frozen=True)
class ControllerSpec:
    """The runtime's configuration: ph15_config_default() plus these overrides."""

    law: int = 2  # 1, 2, 3 (PH15_LAW_V*)
    parameter_set: str = "cavusoglu2002"  # the controller's model estimate p_model
    model_payload: float = 0.0  # [kg] payload the controller's model knows about
    model_rotor_inertia: bool = False
    K: float = 7.5  # [N/m] K_m = K I (Table I)
    D: float = 5.477225575051661  # [N s/m] D_m = D I (Table I: 2 sqrt(7.5))
    ndob_mode: int = 1  # initial PH15_NDOB_* (0 off, 1 online, 2 offline, 3 auto)
    reference: int = 1  # PH15_REF_* (0 input, 1 circle, 2 setpoint)
    setpoint: tuple[float, float, float] = (0.01, 0.04, 0.0)
    setpoint_ramp_time: float = 2.0
    ref_smoothing_tau: float = 0.0
    overrides: tuple[tuple[str, float | int | tuple[float, ...]], ...] = ()  # other fields


@dataclass(frozen=True)
class Scenario:
    """One run: name, duration, plant, controller and timed events."""

    name: str
    duration: float  # [s]
    plant: PlantSpec = field(default_factory=PlantSpec)
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    payload: tuple[tuple[float, float], ...] = ()  # (t [s], tip mass [kg]) set from t on
    force: Force = field(default_factory=Force)
    modes: tuple[tuple[float, int], ...] = ()  # (t [s], PH15_NDOB_* requested from t on)
    dt: float = 1e-3  # [s] controller period
    description: str = ""
