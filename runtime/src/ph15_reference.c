/*
 * ph15_reference.c - desired motion: from the input, the circle of eq. 12, or the
 * Condition-3 set-point with a linear ramp; optional first-order smoothing of the start
 * (the IIR filter the paper suggests in Sec. III.C for the initial deviation).
 */
#include "ph15_internal.h"

#define PH15_TWO_PI PH15_R(6.283185307179586)

void ph15_reference_eval(const ph15_params *p, ph15_state *s, const ph15_input *in,
                         ph15_real dt, ph15_real x_d[3], ph15_real xd_d[3],
                         ph15_real xdd_d[3]) {
    const ph15_config *cfg = &p->cfg;
    const ph15_real t = s->time;
    int i;
    if (cfg->reference == PH15_REF_CIRCLE) {
        /* eq. 12: x = R sin(w t), y = R cos(w t) + R, z = 0, w = 2 pi / t1 */
        /* the phase is taken modulo the period (fmod is exact), so the sin/cos argument
         * stays in [0, 2 pi) however long the run: no large-argument reduction. Float
         * build: the model's own sincos (PH15_SINCOS), no libm trig at all. */
        const ph15_real R = cfg->circle_radius;
        const ph15_real w = PH15_TWO_PI / cfg->circle_period;
        const ph15_real phase = w * PH15_FMOD(t, cfg->circle_period);
        ph15_real sn, cs;
        PH15_SINCOS(phase, &sn, &cs);
        x_d[0] = R * sn;
        x_d[1] = R * cs + R;
        x_d[2] = PH15_R(0.0);
        xd_d[0] = R * w * cs;
        xd_d[1] = -R * w * sn;
        xd_d[2] = PH15_R(0.0);
        xdd_d[0] = -R * w * w * sn;
        xdd_d[1] = -R * w * w * cs;
        xdd_d[2] = PH15_R(0.0);
    } else if (cfg->reference == PH15_REF_SETPOINT) {
        /* Condition 3: from x(reset) to the target, linearly over setpoint_ramp_time */
        const ph15_real T = cfg->setpoint_ramp_time;
        const int ramping = T > PH15_R(0.0) && t < T;
        const ph15_real frac = ramping ? t / T : PH15_R(1.0);
        for (i = 0; i < 3; ++i) {
            const ph15_real span = cfg->setpoint[i] - s->x_start[i];
            x_d[i] = s->x_start[i] + frac * span;
            xd_d[i] = ramping ? span / T : PH15_R(0.0);
            xdd_d[i] = PH15_R(0.0);
        }
    } else if (cfg->law == PH15_LAW_V3) {
        /* eq. 6 uses x_d only: ph15_check_input does not validate xd_d and xdd_d for V3,
         * so they must not enter any arithmetic or the output (a NaN there once came out
         * of a PH15_OK cycle as out->xd_d, and through the smoothing filter as xdd_d) */
        ph15_copy3(in->x_d, x_d);
        for (i = 0; i < 3; ++i) {
            xd_d[i] = PH15_R(0.0);
            xdd_d[i] = PH15_R(0.0);
        }
    } else {
        ph15_copy3(in->x_d, x_d);
        ph15_copy3(in->xd_d, xd_d);
        ph15_copy3(in->xdd_d, xdd_d);
    }
    if (cfg->ref_smoothing_tau > PH15_R(0.0)) {
        /* x_f' = (x_d - x_f) / tau (backward Euler), started at x(reset); the derivatives
         * reported are those of the filtered trajectory, so V1/V2 see a consistent one */
        const ph15_real tau = cfg->ref_smoothing_tau;
        const ph15_real alpha = dt / (tau + dt);
        for (i = 0; i < 3; ++i) {
            const ph15_real xf = s->x_filt[i] + alpha * (x_d[i] - s->x_filt[i]);
            const ph15_real xdf = (x_d[i] - xf) / tau;
            const ph15_real xddf = (xd_d[i] - xdf) / tau;
            s->x_filt[i] = xf;
            s->xd_filt[i] = xdf;
            x_d[i] = xf;
            xd_d[i] = xdf;
            xdd_d[i] = xddf;
        }
    }
}
