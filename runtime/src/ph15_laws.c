/*
 * ph15_laws.c - model evaluation, damped Jacobian inverse and the impedance laws.
 *
 * Laws (paper, Sec. II.A; design_notes.md §3), with the controller's model estimate
 * (Mhat, Shat, ghat from ph15_config.p_model) and F = D (xd_d - xd) + K (x_d - x):
 *   V1, eq. 3: tau = M J^-1 (xdd_d - Jdot qd) + S qd + g + J^T F
 *   V2, eq. 5: tau = M J^-1 (xdd_d - Jdot J^-1 xd_d) + S J^-1 xd_d + g + J^T F
 *              (= M qdd_d + S qd_d + g + J^T F with qd_d = J^-1 xd_d,
 *                 qdd_d = J^-1 (xdd_d - Jdot qd_d))
 *   V3, eq. 6: tau = J^T [K (x_d - x) - D xd] + g
 * gravity_off drops g (hosts such as libfranka compensate gravity themselves).
 */
#include "ph15_internal.h"

void ph15_model_eval(const ph15_params *p, const ph15_real q[3], const ph15_real qd[3],
                     ph15_model_terms *m) {
    (void)PH15_GEN_DYNAMICS(q, qd, p->pi_model, m->x, m->J, m->Jdot, m->M, m->S, m->g);
}

/*
 * J^-1 as (J^T J + lambda^2 I)^-1 J^T: the exact inverse when lambda = 0, damped least
 * squares (Nakamura & Hanafusa 1986; reliability.md) when |det J| < threshold, with
 * lambda^2 = lambda_max^2 (1 - (det J / threshold)^2), continuous at the threshold. One
 * code path for every pose, so the cost does not depend on the state. det A >= lambda^6 > 0
 * when damped and det A = det(J)^2 >= threshold^2 > 0 otherwise - in exact arithmetic. In
 * floating point an underflowing lambda^2 (a tiny dls_lambda_max, which ph15_init accepts)
 * or a degenerate model (subnormal lengths) can still make det A exactly 0: then there is
 * no division (float-divide-by-zero, found by fuzz/targets/fuzz_init.c), Jinv = 0 and the
 * inverse is reported as damped (f_hat invalid).
 */
int ph15_jacobian_inverse(const ph15_params *p, const ph15_real J[9], ph15_real det_J,
                          ph15_real Jinv[9]) {
    const ph15_real thr = p->cfg.dls_det_threshold;
    const ph15_real ratio = det_J / thr;
    const int damped = PH15_FABS(det_J) < thr;
    const ph15_real lam2 = damped ? p->cfg.dls_lambda_max * p->cfg.dls_lambda_max *
                                        (PH15_R(1.0) - ratio * ratio)
                                  : PH15_R(0.0);
    /* A = J^T J + lambda^2 I and its adjugate are symmetric: six entries each, unrolled
     * (the loop form was 600 instructions at -O2, bench/runtime_bench.py) */
    const ph15_real a00 = J[0] * J[0] + J[3] * J[3] + J[6] * J[6] + lam2;
    const ph15_real a11 = J[1] * J[1] + J[4] * J[4] + J[7] * J[7] + lam2;
    const ph15_real a22 = J[2] * J[2] + J[5] * J[5] + J[8] * J[8] + lam2;
    const ph15_real a01 = J[0] * J[1] + J[3] * J[4] + J[6] * J[7];
    const ph15_real a02 = J[0] * J[2] + J[3] * J[5] + J[6] * J[8];
    const ph15_real a12 = J[1] * J[2] + J[4] * J[5] + J[7] * J[8];
    const ph15_real c00 = a11 * a22 - a12 * a12;
    const ph15_real c01 = a02 * a12 - a01 * a22;
    const ph15_real c02 = a01 * a12 - a02 * a11;
    const ph15_real c11 = a00 * a22 - a02 * a02;
    const ph15_real c12 = a01 * a02 - a00 * a12;
    const ph15_real c22 = a00 * a11 - a01 * a01;
    const ph15_real den = a00 * c00 + a01 * c01 + a02 * c02;
    const int degenerate = !(den > PH15_R(0.0)); /* also NaN */
    const ph15_real inv_det = degenerate ? PH15_R(0.0) : PH15_R(1.0) / den;
    /* Jinv = A^-1 J^T: row i of adj(A) dotted with row j of J */
    Jinv[0] = (c00 * J[0] + c01 * J[1] + c02 * J[2]) * inv_det;
    Jinv[1] = (c00 * J[3] + c01 * J[4] + c02 * J[5]) * inv_det;
    Jinv[2] = (c00 * J[6] + c01 * J[7] + c02 * J[8]) * inv_det;
    Jinv[3] = (c01 * J[0] + c11 * J[1] + c12 * J[2]) * inv_det;
    Jinv[4] = (c01 * J[3] + c11 * J[4] + c12 * J[5]) * inv_det;
    Jinv[5] = (c01 * J[6] + c11 * J[7] + c12 * J[8]) * inv_det;
    Jinv[6] = (c02 * J[0] + c12 * J[1] + c22 * J[2]) * inv_det;
    Jinv[7] = (c02 * J[3] + c12 * J[4] + c22 * J[5]) * inv_det;
    Jinv[8] = (c02 * J[6] + c12 * J[7] + c22 * J[8]) * inv_det;
    return damped | degenerate;
}

void ph15_law_eval(const ph15_params *p, const ph15_model_terms *m, const ph15_real Jinv[9],
                   const ph15_real qd[3], const ph15_real xd[3], const ph15_real x_d[3],
                   const ph15_real xd_d[3], const ph15_real xdd_d[3], ph15_real tau[3]) {
    const ph15_config *cfg = &p->cfg;
    ph15_real e[3], ed[3], F[3], t1[3], t2[3], a[3], qd_d[3], qdd_d[3];
    int i;
    const int law = cfg->law;
    for (i = 0; i < 3; ++i) {
        e[i] = x_d[i] - m->x[i];
        ed[i] = (law == PH15_LAW_V3 ? PH15_R(0.0) : xd_d[i]) - xd[i];
    }
    ph15_mv(cfg->K, e, t1);
    ph15_mv(cfg->D, ed, t2);
    for (i = 0; i < 3; ++i) {
        F[i] = t1[i] + t2[i];
    }
    ph15_mtv(m->J, F, tau); /* J^T F */
    if (law != PH15_LAW_V3) {
        /* V1 and V2 share one form with the joint velocity v of the feed-forward terms:
         * tau += M J^-1 (xdd_d - Jdot v) + S v, v = qd (V1, eq. 3) or v = qd_d = J^-1 xd_d
         * (V2, eq. 5); one code path keeps the firmware image small */
        const ph15_real *v = qd;
        if (law == PH15_LAW_V2) {
            ph15_mv(Jinv, xd_d, qd_d);
            v = qd_d;
        }
        ph15_mv(m->Jdot, v, t1);
        for (i = 0; i < 3; ++i) {
            a[i] = xdd_d[i] - t1[i];
        }
        ph15_mv(Jinv, a, qdd_d);
        ph15_mv(m->M, qdd_d, t1);
        ph15_mv(m->S, v, t2);
        for (i = 0; i < 3; ++i) {
            tau[i] += t1[i] + t2[i];
        }
    }
    if (!cfg->gravity_off) {
        for (i = 0; i < 3; ++i) {
            tau[i] += m->g[i];
        }
    }
}
