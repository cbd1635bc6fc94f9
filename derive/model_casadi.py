"""The PHANToM model in CasADi SX, derived from energies: the independent cross-check of the
SymPy model (verify/test_model_agreement.py). The C is emitted from derive/model_code.py (the
SymPy model lumped), not from this graph.

Derivation (phantom_model.md §2.1; design_notes.md §2):

* Every point of the arm is ``O + R_y(q1) w(q2, q3)`` with ``w`` in turret axes, so its
  velocity expressed in turret axes is ``w_dot + (q1_dot y_hat) x w`` (velocity in a
  rotating frame). Speeds are frame independent, so the kinetic energy computed this way
  has no q1 in it, and no c1^2 + s1^2 that CasADi could not simplify.
* Body angular velocity, in body (home-aligned) axes, of R = R_y(q1) R_x(-q_k):
  ``omega_b = R_x(-q_k)^T (q1_dot y_hat) - qk_dot x_hat`` (composition of rotations).
  ``model_sympy`` derives it instead from vee(R^T R_dot) of the world rotation, and
  ``verify`` proves the two models identical.
* T = sum_b [1/2 m_b |v_b|^2 + 1/2 omega_b^T I_b omega_b] + 1/2 turret_Iyy q1_dot^2
  + 1/2 m_payload |v_tip|^2 + 1/2 sum_k rotor_k qk_dot^2;
  U = gravity * (sum_b m_b y_b + m_payload y_tip).
* M = d2T/dqd2; g = dU/dq; S_kj = sum_i Gamma_kji qd_i with the Christoffel symbols of
  the first kind Gamma_kji = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k), so that
  Mdot - 2 S is skew-symmetric; x(q) = tip - tip(0) = O + R_y(q1) w_tip (tip(0) = 0);
  J = dx/dq; Jdot = sum_i dJ/dq_i qd_i.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from derive import layout
from derive import mechanism as mech


@dataclass(frozen=True)
class CasadiModel:
    """Symbols and derived expressions (dense SX) of the model."""

    q: ca.SX
    qd: ca.SX
    p: ca.SX
    kinetic: ca.SX
    potential: ca.SX
    x: ca.SX
    J: ca.SX
    Jdot: ca.SX
    M: ca.SX
    S: ca.SX
    g: ca.SX


def _col(v: mech.Vec) -> ca.SX:
    return ca.vertcat(*v)


def derive_model(bodies: tuple[mech.BodySpec, ...] = mech.PHANTOM_BODIES) -> CasadiModel:
    """Derive x, J, Jdot, M, S, g from T and U as functions of (q, qd, p)."""
    q = ca.SX.sym("q", 3)
    qd = ca.SX.sym("qd", 3)
    p_vec = ca.SX.sym("p", layout.NP)
    p = {name: p_vec[i] for i, name in enumerate(layout.NAMES)}
    c = [ca.cos(q[i]) for i in range(3)]
    s = [ca.sin(q[i]) for i in range(3)]
    omega_turret = (0, qd[0], 0)

    def velocity(w: mech.Vec) -> mech.Vec:
        w_dot = ca.jtimes(_col(w), q, qd)
        return mech.add(tuple(w_dot[i] for i in range(3)), mech.cross(omega_turret, w))

    kinetic = 0.5 * p["turret_Iyy"] * qd[0] ** 2
    potential = 0
    for spec in bodies:
        w = mech.com_in_turret(spec, p, c, s)
        v = velocity(w)
        k = spec.rotates_with - 1
        r_k = mech.body_rotation_in_turret(spec, c, s)
        omega_b = mech.sub(mech.matvec(mech.transpose(r_k), omega_turret), (qd[k], 0, 0))
        m = p[f"{spec.name}.m"]
        kinetic += 0.5 * m * mech.dot(v, v) + 0.5 * mech.quad(omega_b, mech.inertia_com(spec, p))
        potential += m * (p["l2"] + w[1])

    w_tip = mech.tip_in_turret(p, c, s)
    v_tip = velocity(w_tip)
    kinetic += 0.5 * p["payload_mass"] * mech.dot(v_tip, v_tip)
    potential += p["payload_mass"] * (p["l2"] + w_tip[1])
    for k in range(3):
        kinetic += 0.5 * p[f"rotor_{k + 1}"] * qd[k] ** 2
    potential = p["gravity"] * potential

    M = ca.hessian(kinetic, qd)[0]
    g = ca.gradient(potential, q)
    dM = [ca.reshape(ca.jacobian(ca.vec(M), q[i]), 3, 3) for i in range(3)]  # dM/dq_i
    S = ca.SX(3, 3)
    for kk in range(3):
        for j in range(3):
            S[kk, j] = sum(
                0.5 * (dM[i][kk, j] + dM[j][kk, i] - dM[kk][i, j]) * qd[i] for i in range(3)
            )
    x = _col(mech.to_world(c, s, p, w_tip))
    J = ca.jacobian(x, q)
    Jdot = ca.reshape(ca.jtimes(ca.vec(J), q, qd), 3, 3)
    return CasadiModel(
        q=q,
        qd=qd,
        p=p_vec,
        kinetic=kinetic,
        potential=potential,
        x=ca.densify(x),
        J=ca.densify(J),
        Jdot=ca.densify(Jdot),
        M=ca.densify(M),
        S=ca.densify(S),
        g=ca.densify(g),
    )
