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
 * when damped and det A = det(J)^2 >= threshold^2 > 0 otherwise: never a zero division.
 */
int ph15_jacobian_inverse(const ph15_params *p, const ph15_real J[9], ph15_real det_J,
                          ph15_real Jinv[9]) {
    const ph15_real thr = p->cfg.dls_det_threshold;
    const ph15_real ratio = det_J / thr;
    const int damped = PH15_FABS(det_J) < thr;
    const ph15_real lam2 = damped ? p->cfg.dls_lambda_max * p->cfg.dls_lambda_max *
                                        (PH15_R(1.0) - ratio * ratio)
                                  : PH15_R(0.0);
    ph15_real A[9], adj[9], inv_det;
    int i, j, k;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            ph15_real acc = PH15_R(0.0);
            for (k = 0; k < 3; ++k) {
                acc += J[3 * k + i] * J[3 * k + j];
            }
            A[3 * i + j] = acc;
        }
    }
    A[0] += lam2;
    A[4] += lam2;
    A[8] += lam2;
    adj[0] = A[4] * A[8] - A[5] * A[7];
    adj[1] = A[2] * A[7] - A[1] * A[8];
    adj[2] = A[1] * A[5] - A[2] * A[4];
    adj[3] = A[5] * A[6] - A[3] * A[8];
    adj[4] = A[0] * A[8] - A[2] * A[6];
    adj[5] = A[2] * A[3] - A[0] * A[5];
    adj[6] = A[3] * A[7] - A[4] * A[6];
    adj[7] = A[1] * A[6] - A[0] * A[7];
    adj[8] = A[0] * A[4] - A[1] * A[3];
    inv_det = PH15_R(1.0) / (A[0] * adj[0] + A[1] * adj[3] + A[2] * adj[6]);
    /* Jinv = A^-1 J^T */
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            ph15_real acc = PH15_R(0.0);
            for (k = 0; k < 3; ++k) {
                acc += adj[3 * i + k] * J[3 * j + k];
            }
            Jinv[3 * i + j] = acc * inv_det;
        }
    }
    return damped;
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
    if (law == PH15_LAW_V1) {
        ph15_mv(m->Jdot, qd, t1);
        for (i = 0; i < 3; ++i) {
            a[i] = xdd_d[i] - t1[i];
        }
        ph15_mv(Jinv, a, qdd_d);
        ph15_mv(m->M, qdd_d, t1);
        ph15_mv(m->S, qd, t2);
        for (i = 0; i < 3; ++i) {
            tau[i] += t1[i] + t2[i];
        }
    } else if (law == PH15_LAW_V2) {
        ph15_mv(Jinv, xd_d, qd_d);
        ph15_mv(m->Jdot, qd_d, t1);
        for (i = 0; i < 3; ++i) {
            a[i] = xdd_d[i] - t1[i];
        }
        ph15_mv(Jinv, a, qdd_d);
        ph15_mv(m->M, qdd_d, t1);
        ph15_mv(m->S, qd_d, t2);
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
