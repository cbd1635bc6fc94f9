/* ph15_openhaptics.c - OpenHaptics HD servo callback around ph15_step (see the header). */
#include "ph15_openhaptics.h"

#include <math.h>
#include <string.h>

#define MNM_PER_NM 1000.0

void ph15_oh_config_default(ph15_oh_config *ocfg) {
    memset(ocfg, 0, sizeof *ocfg);
    ocfg->convention.sign[0] = -1.0; /* §1.3: OpenHaptics' joint 1 is opposite to theta1 */
    ocfg->convention.sign[1] = 1.0;
    ocfg->convention.sign[2] = 1.0;
    ocfg->convention.joint3_relative = 0; /* §1.3: its joint 3 is absolute, like theta3 */
    ocfg->dt_source = PH15_OH_DT_UPDATE_RATE; /* measured: the runtime sees stalls */
    ocfg->device = HD_INVALID_HANDLE;
    ocfg->clock = NULL;
    ocfg->clock_user = NULL;
}

static ph15_status config_error(ph15_config_error *err, const char *field, const char *why) {
    if (err != NULL) {
        err->field = field;
        err->reason = why;
    }
    return PH15_ERR_CONFIG;
}

static ph15_status validate(const ph15_oh_config *o, ph15_config_error *err) {
    static const char *const sign_names[3] = {"convention.sign[0]", "convention.sign[1]",
                                              "convention.sign[2]"};
    static const char *const offset_names[3] = {"convention.offset[0]", "convention.offset[1]",
                                                "convention.offset[2]"};
    int i;
    for (i = 0; i < 3; ++i) {
        if (o->convention.sign[i] != 1.0 && o->convention.sign[i] != -1.0) {
            return config_error(err, sign_names[i], "must be +1 or -1");
        }
        if (!isfinite(o->convention.offset[i]) || fabs(o->convention.offset[i]) > 7.0) {
            return config_error(err, offset_names[i], "not finite or beyond 7 rad");
        }
    }
    if (o->convention.joint3_relative != 0 && o->convention.joint3_relative != 1) {
        return config_error(err, "convention.joint3_relative", "must be 0 or 1");
    }
    if (o->dt_source < PH15_OH_DT_NOMINAL || o->dt_source > PH15_OH_DT_CLOCK) {
        return config_error(err, "dt_source", "unknown ph15_oh_dt_source");
    }
    if (o->dt_source == PH15_OH_DT_CLOCK && o->clock == NULL) {
        return config_error(err, "clock", "PH15_OH_DT_CLOCK needs a clock function");
    }
    return PH15_OK;
}

ph15_status ph15_oh_init(ph15_oh *oh, const ph15_oh_config *ocfg, const ph15_config *cfg,
                         ph15_config_error *err) {
    ph15_status st;
    if (oh == NULL || ocfg == NULL || cfg == NULL) {
        return PH15_ERR_NULL;
    }
    memset(oh, 0, sizeof *oh);
    if (ph15_abi_version() != PH15_ABI_VERSION || ph15_sizeof_real() != sizeof(ph15_real) ||
        ph15_sizeof_controller() != sizeof(ph15_controller)) {
        /* the double and float runtimes export the same names: a mismatch links */
        return config_error(err, "abi", "libph15 was built for other structs (ABI/ph15_real)");
    }
    st = validate(ocfg, err);
    if (st != PH15_OK) {
        return st;
    }
    oh->cfg = *ocfg;
    oh->status = PH15_ERR_STATE; /* until ph15_oh_reset_cb */
    return ph15_init(&oh->ctl, cfg, err);
}

void ph15_oh_angles_to_paper(const ph15_oh_convention *c, const double raw[3], ph15_real q[3]) {
    const double u1 = c->sign[0] * raw[0];
    const double u2 = c->sign[1] * raw[1];
    const double u3 = c->sign[2] * raw[2];
    q[0] = (ph15_real)(u1 + c->offset[0]);
    q[1] = (ph15_real)(u2 + c->offset[1]);
    q[2] = (ph15_real)(u3 + (c->joint3_relative ? u2 : 0.0) + c->offset[2]);
}

void ph15_oh_torque_to_device(const ph15_oh_convention *c, const ph15_real tau[3],
                              double tau_mNm[3]) {
    const double t1 = (double)tau[0];
    const double t2 = (double)tau[1];
    const double t3 = (double)tau[2];
    tau_mNm[0] = MNM_PER_NM * (c->sign[0] * t1);
    tau_mNm[1] = MNM_PER_NM * (c->sign[1] * (t2 + (c->joint3_relative ? t3 : 0.0)));
    tau_mNm[2] = MNM_PER_NM * (c->sign[2] * t3);
}

int ph15_oh_is_scheduler_error(HDerror code) {
    switch (code) {
    case HD_COMM_ERROR:
    case HD_COMM_CONFIG_ERROR:
    case HD_TIMER_ERROR:
    case HD_INVALID_PRIORITY:
    case HD_SCHEDULER_FULL:
        return 1;
    default:
        return 0;
    }
}

#define DRAIN_ANY 1
#define DRAIN_SCHEDULER 2

/* Pop the HD error stack (bounded); returns DRAIN_* bits. */
static int drain_errors(ph15_oh *oh) {
    int bits = 0;
    int i;
    for (i = 0; i < PH15_OH_MAX_ERRORS_PER_DRAIN; ++i) {
        const HDErrorInfo e = hdGetError();
        if (!HD_DEVICE_ERROR(e)) {
            break;
        }
        if (bits == 0) {
            oh->last_error = e; /* the stack returns the most recent error first */
        }
        bits |= DRAIN_ANY;
        if (ph15_oh_is_scheduler_error(e.errorCode)) {
            bits |= DRAIN_SCHEDULER;
        }
        oh->device_errors++;
    }
    return bits;
}

static HHD device_of(const ph15_oh *oh) {
    return oh->cfg.device != HD_INVALID_HANDLE ? oh->cfg.device : hdGetCurrentDevice();
}

static void command_zero(ph15_oh *oh) {
    oh->tau_mNm[0] = 0.0;
    oh->tau_mNm[1] = 0.0;
    oh->tau_mNm[2] = 0.0;
    hdSetDoublev(HD_CURRENT_JOINT_TORQUE, oh->tau_mNm);
}

static ph15_real tick_dt(ph15_oh *oh) {
    double dt;
    switch (oh->cfg.dt_source) {
    case PH15_OH_DT_UPDATE_RATE: {
        HDdouble rate = 0.0;
        hdGetDoublev(HD_INSTANTANEOUS_UPDATE_RATE, &rate);
        dt = (isfinite(rate) && rate > 0.0) ? 1.0 / rate : 0.0;
        break;
    }
    case PH15_OH_DT_CLOCK: {
        const double t = oh->cfg.clock(oh->cfg.clock_user);
        dt = t - oh->t_prev;
        oh->t_prev = t;
        break;
    }
    default:
        return oh->ctl.params.cfg.dt_nominal;
    }
    return (ph15_real)dt;
}

HDCallbackCode HDCALLBACK ph15_oh_reset_cb(void *user) {
    ph15_oh *oh = (ph15_oh *)user;
    ph15_real q[3];
    HHD h;
    int bits;
    if (oh == NULL) {
        return HD_CALLBACK_DONE;
    }
    h = device_of(oh);
    hdBeginFrame(h);
    hdGetDoublev(HD_CURRENT_JOINT_ANGLES, oh->raw_q);
    oh->calibration = hdCheckCalibration();
    bits = drain_errors(oh);
    if (oh->calibration != HD_CALIBRATION_OK) {
        /* angles of an uncalibrated device are not the arm's: no reset (a running
         * controller keeps its state; its servo ticks report device_ok = 0) */
        oh->status = PH15_ERR_ARG;
        oh->error_pending = oh->error_pending || bits != 0;
    } else if (bits != 0 || oh->error_pending) {
        /* no reset on a device reporting errors (now, or after the last servo frame): the
         * error stays pending, so the next servo tick still reports device_ok = 0 and the
         * runtime latches (or keeps) its device fault, whose reaction ramps the torque */
        oh->status = PH15_ERR_ARG;
        oh->error_pending = 1;
    } else {
        if (oh->running && oh->ctl.state.fault != PH15_CAUSE_NONE) {
            /* the reset wipes the runtime's record of the latched fault: keep a copy (a
             * refused reset leaves the fault latched, so the copy is still its record) */
            oh->fault_record_n = ph15_record_copy(&oh->ctl.state, oh->fault_record,
                                                  PH15_RECORD_LEN);
            oh->fault_cause = oh->ctl.state.fault;
        }
        ph15_oh_angles_to_paper(&oh->cfg.convention, oh->raw_q, q);
        oh->status = ph15_reset(&oh->ctl, q, oh->counter);
    }
    if (oh->status == PH15_OK || (bits & DRAIN_SCHEDULER) != 0 || !oh->running) {
        command_zero(oh); /* reset: the runtime restarts from zero; broken loop; never run */
    } else {
        /* refused on a running controller: the torque it commanded stays (no step); the
         * next servo tick's fault reaction takes it from there at the rate limit */
        hdSetDoublev(HD_CURRENT_JOINT_TORQUE, oh->tau_mNm);
    }
    hdEndFrame(h);
    bits |= drain_errors(oh);
    if ((bits & DRAIN_SCHEDULER) != 0) {
        oh->done = 1; /* the servo loop itself is broken (as in ph15_oh_servo) */
        oh->running = 0;
    } else if (oh->status == PH15_OK) {
        oh->done = 0;
        oh->running = 1;
        oh->error_pending = bits != 0; /* reported by the end of this frame: next tick faults */
        if (oh->cfg.dt_source == PH15_OH_DT_CLOCK) {
            oh->t_prev = oh->cfg.clock(oh->cfg.clock_user);
        }
    } else {
        oh->error_pending = oh->error_pending || bits != 0;
    }
    return HD_CALLBACK_DONE;
}

HDCallbackCode HDCALLBACK ph15_oh_servo(void *user) {
    ph15_oh *oh = (ph15_oh *)user;
    ph15_status st;
    HHD h;
    int bits;
    if (oh == NULL || oh->done) {
        return HD_CALLBACK_DONE;
    }
    h = device_of(oh);
    hdBeginFrame(h);
    hdGetDoublev(HD_CURRENT_JOINT_ANGLES, oh->raw_q);
    oh->in.dt = tick_dt(oh);
    oh->calibration = hdCheckCalibration();
    bits = drain_errors(oh);
    if (bits & DRAIN_SCHEDULER) {
        command_zero(oh);
        hdEndFrame(h);
        oh->done = 1;
        oh->running = 0;
        return HD_CALLBACK_DONE;
    }
    oh->counter++;
    oh->in.sample_id = oh->counter;
    oh->in.device_ok =
        (bits == 0 && !oh->error_pending && oh->calibration == HD_CALIBRATION_OK) ? 1 : 0;
    oh->in.qd_valid = 0; /* the HD API reports no joint velocity */
    oh->error_pending = 0;
    ph15_oh_angles_to_paper(&oh->cfg.convention, oh->raw_q, oh->in.q);
    st = ph15_step(&oh->ctl, &oh->in, &oh->out);
    oh->status = st;
    if (st < 0) {
        command_zero(oh);
        hdEndFrame(h);
        oh->done = 1;
        oh->running = 0;
        return HD_CALLBACK_DONE;
    }
    ph15_oh_torque_to_device(&oh->cfg.convention, oh->out.tau, oh->tau_mNm);
    hdSetDoublev(HD_CURRENT_JOINT_TORQUE, oh->tau_mNm);
    hdEndFrame(h);
    bits = drain_errors(oh);
    if (bits & DRAIN_SCHEDULER) {
        oh->done = 1;
        oh->running = 0;
        return HD_CALLBACK_DONE;
    }
    if (bits != 0) {
        oh->error_pending = 1;
    }
    return HD_CALLBACK_CONTINUE;
}
