/* Fake HD API (see HD/hd.h and hd_fake.h): records calls, serves canned device state. */
#include "hd_fake.h"

#include <string.h>

hd_fake hd_fake_state;

static void log_call(int kind, HDenum pname, HHD device) {
    hd_fake *f = &hd_fake_state;
    if (f->n_log < HD_FAKE_LOG_LEN) {
        f->log[f->n_log].kind = kind;
        f->log[f->n_log].pname = pname;
        f->log[f->n_log].device = device;
        f->n_log++;
    }
}

void hd_fake_reset(void) {
    memset(&hd_fake_state, 0, sizeof hd_fake_state);
    hd_fake_state.device = 7u;
    hd_fake_state.update_rate = 1000.0;
    hd_fake_state.calibration = HD_CALIBRATION_OK;
}

void hd_fake_push_error(HDerror code) {
    hd_fake *f = &hd_fake_state;
    if (f->n_errors < HD_FAKE_MAX_ERRORS) {
        f->errors[f->n_errors].errorCode = code;
        f->errors[f->n_errors].internalErrorCode = (int)code + 1;
        f->errors[f->n_errors].hHD = f->device;
        f->n_errors++;
    }
}

int hd_fake_count(int kind, HDenum pname) {
    int i, n = 0;
    for (i = 0; i < hd_fake_state.n_log; ++i) {
        if (hd_fake_state.log[i].kind == kind &&
            (pname == 0u || hd_fake_state.log[i].pname == pname)) {
            ++n;
        }
    }
    return n;
}

void hd_fake_clear_log(void) {
    hd_fake_state.n_log = 0;
    hd_fake_state.torque_writes = 0;
}

HHD hdGetCurrentDevice(void) {
    log_call(HD_FAKE_CURRENT_DEVICE, 0u, hd_fake_state.device);
    return hd_fake_state.device;
}

void hdBeginFrame(HHD hHD) {
    log_call(HD_FAKE_BEGIN, 0u, hHD);
    if (hd_fake_state.frame_depth != 0 || hHD != hd_fake_state.device) {
        hd_fake_state.violations++;
    }
    hd_fake_state.frame_depth++;
}

void hdEndFrame(HHD hHD) {
    log_call(HD_FAKE_END, 0u, hHD);
    if (hd_fake_state.frame_depth != 1 || hHD != hd_fake_state.device) {
        hd_fake_state.violations++;
    }
    hd_fake_state.frame_depth--;
    if (hd_fake_state.error_at_end != HD_SUCCESS) {
        hd_fake_push_error(hd_fake_state.error_at_end);
        hd_fake_state.error_at_end = HD_SUCCESS;
    }
}

HDErrorInfo hdGetError(void) {
    HDErrorInfo e;
    log_call(HD_FAKE_GET_ERROR, 0u, 0u);
    if (hd_fake_state.n_errors > 0) {
        return hd_fake_state.errors[--hd_fake_state.n_errors]; /* most recent first */
    }
    e.errorCode = HD_SUCCESS;
    e.internalErrorCode = 0;
    e.hHD = hd_fake_state.device;
    return e;
}

void hdGetDoublev(HDenum pname, HDdouble *params) {
    log_call(HD_FAKE_GET, pname, 0u);
    if (hd_fake_state.frame_depth != 1) {
        hd_fake_state.violations++;
    }
    switch (pname) {
    case HD_CURRENT_JOINT_ANGLES:
        memcpy(params, hd_fake_state.joint_angles, sizeof hd_fake_state.joint_angles);
        break;
    case HD_INSTANTANEOUS_UPDATE_RATE:
        params[0] = hd_fake_state.update_rate;
        break;
    default:
        hd_fake_state.violations++;
        hd_fake_push_error(HD_INVALID_ENUM);
        break;
    }
}

void hdSetDoublev(HDenum pname, const HDdouble *params) {
    log_call(HD_FAKE_SET, pname, 0u);
    if (hd_fake_state.frame_depth != 1) {
        hd_fake_state.violations++;
    }
    if (pname == HD_CURRENT_JOINT_TORQUE) {
        memcpy(hd_fake_state.torque, params, sizeof hd_fake_state.torque);
        hd_fake_state.torque_writes++;
    } else {
        hd_fake_state.violations++;
        hd_fake_push_error(HD_INVALID_ENUM);
    }
}

HDenum hdCheckCalibration(void) {
    log_call(HD_FAKE_CHECK_CALIBRATION, 0u, 0u);
    return hd_fake_state.calibration;
}

HDdouble hdGetSchedulerTimeStamp(void) {
    log_call(HD_FAKE_TIMESTAMP, 0u, 0u);
    return hd_fake_state.timestamp;
}
