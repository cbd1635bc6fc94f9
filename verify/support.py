"""Shared fixtures-in-code for the verify/ suite: parameter vectors, states, numeric models.

Everything numeric here is evaluated from the *SymPy energy derivation* (``derive.model_sympy``)
through ``lambdify``, i.e. independently of the CasADi graph and of the generated C, so tests
can compare the code against it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import sympy as sp

from derive import model_sympy as ms
from derive import params

SET_NAMES: tuple[str, ...] = ("cavusoglu2002", "mahi_cad")


@cache
def robot() -> params.RobotModelFile:
    return params.load_robot(params.DEFAULT_ROBOT_FILE)


def pvec(set_name: str, *, payload: float = 0.0, rotor: bool = False) -> np.ndarray:
    """Parameter vector p of a set (optionally with tip payload [kg] and rotor inertia)."""
    r = robot()
    return np.array(
        params.parameter_vector(
            r.sets[set_name], r.device, payload_mass=payload, rotor_inertia=rotor
        )
    )


def joint_box() -> tuple[np.ndarray, np.ndarray]:
    """Joint limits [rad] of the device (params file [device])."""
    d = robot().device
    return np.array(d.joint_lower), np.array(d.joint_upper)


def coupling_limits() -> tuple[float, float]:
    """Bounds of theta3 - theta2 [rad]."""
    d = robot().device
    return d.coupling_lower, d.coupling_upper


def sample_q(rng: np.random.Generator, n: int, *, coupled: bool = True) -> np.ndarray:
    """n joint vectors uniform in the joint box (and inside the coupling limits)."""
    lo, hi = joint_box()
    clo, chi = coupling_limits()
    out: list[np.ndarray] = []
    while len(out) < n:
        q = rng.uniform(lo, hi)
        if not coupled or clo <= q[2] - q[1] <= chi:
            out.append(q)
    return np.array(out)


def perturbed(p: np.ndarray, rng: np.random.Generator, rel: float = 0.3) -> np.ndarray:
    """p with every entry scaled by an independent factor in [1 - rel, 1 + rel]."""
    return p * rng.uniform(1.0 - rel, 1.0 + rel, size=p.shape)


@dataclass(frozen=True)
class NumericModel:
    """The SymPy model as fast numpy callables f(q, qd, p)."""

    x: Callable[..., np.ndarray]
    J: Callable[..., np.ndarray]
    Jdot: Callable[..., np.ndarray]
    M: Callable[..., np.ndarray]
    S: Callable[..., np.ndarray]
    g: Callable[..., np.ndarray]
    kinetic: Callable[..., float]
    potential: Callable[..., float]


@cache
def numeric_model() -> NumericModel:
    m = ms.derive_model()
    args = (list(ms.Q), list(ms.QD), list(ms.P_SYMBOLS))

    def fn(expr: sp.Expr | sp.Matrix) -> Callable[..., np.ndarray]:
        f = sp.lambdify(args, expr, modules="numpy", cse=True)

        def call(q: np.ndarray, qd: np.ndarray, p: np.ndarray) -> np.ndarray:
            return np.array(
                f(*(np.asarray(a, dtype=float).ravel().tolist() for a in (q, qd, p))), dtype=float
            )

        return call

    def squeeze(f: Callable[..., np.ndarray], shape: tuple[int, ...]) -> Callable[..., np.ndarray]:
        return lambda q, qd, p: f(q, qd, p).reshape(shape)

    kinetic = fn(sp.Matrix([m.kinetic]))
    potential = fn(sp.Matrix([m.potential]))
    return NumericModel(
        x=squeeze(fn(m.x), (3,)),
        J=squeeze(fn(m.J), (3, 3)),
        Jdot=squeeze(fn(m.Jdot), (3, 3)),
        M=squeeze(fn(m.M), (3, 3)),
        S=squeeze(fn(m.S), (3, 3)),
        g=squeeze(fn(m.g), (3,)),
        kinetic=lambda q, qd, p: float(kinetic(q, qd, p).ravel()[0]),
        potential=lambda q, qd, p: float(potential(q, qd, p).ravel()[0]),
    )


REPO = Path(__file__).resolve().parents[1]


def sci(value: float, digits: int = 2) -> str:
    """value in the README's scientific notation: digits significant digits, the exponent
    without sign padding or leading zeros (8.04e-4 -> "8.0e-4" for digits = 2)."""
    mant, exp = f"{value:.{digits - 1}e}".split("e")
    return f"{mant}e{int(exp)}"


def assert_readme_states(phrase: str) -> None:
    """The README (whitespace-normalised) contains phrase: a figure the README prints is the
    one the calling test just computed."""
    text = " ".join((REPO / "README.md").read_text().split())
    assert phrase in text, f"README does not state {phrase!r}"
