/*
 * Test-side control of the fake HD API (fake/HD/hd.h): set what the "device" reports,
 * queue errors, and read back every call the adapter made. One process-wide device, as
 * with the SDK (the fake is test code; the runtime itself has no globals).
 */
#ifndef PH15_HD_FAKE_H
#define PH15_HD_FAKE_H

#include <HD/hd.h>

#define HD_FAKE_LOG_LEN 8192
#define HD_FAKE_MAX_ERRORS 32

typedef enum hd_fake_kind {
    HD_FAKE_CURRENT_DEVICE = 1,
    HD_FAKE_BEGIN = 2,
    HD_FAKE_END = 3,
    HD_FAKE_GET = 4,
    HD_FAKE_SET = 5,
    HD_FAKE_GET_ERROR = 6,
    HD_FAKE_TIMESTAMP = 7,
    HD_FAKE_CHECK_CALIBRATION = 8
} hd_fake_kind;

typedef struct hd_fake_call {
    int kind;     /* hd_fake_kind */
    HDenum pname; /* GET/SET: the parameter */
    HHD device;   /* BEGIN/END: the handle passed */
} hd_fake_call;

typedef struct hd_fake {
    /* what the device reports (set by the test) */
    HHD device;                 /* hdGetCurrentDevice() */
    HDdouble joint_angles[3];   /* HD_CURRENT_JOINT_ANGLES [rad] */
    HDdouble update_rate;       /* HD_INSTANTANEOUS_UPDATE_RATE [Hz] */
    HDdouble timestamp;         /* hdGetSchedulerTimeStamp() [s] */
    HDenum calibration;         /* hdCheckCalibration() (reset: HD_CALIBRATION_OK) */
    /* pending errors: hdGetError() returns the most recent first, then HD_SUCCESS */
    HDErrorInfo errors[HD_FAKE_MAX_ERRORS];
    int n_errors;
    HDerror error_at_end; /* one-shot: queued by the next hdEndFrame (0: none) */
    /* what the adapter did */
    HDdouble torque[3]; /* last HD_CURRENT_JOINT_TORQUE [mN m] */
    int torque_writes;
    int frame_depth;    /* inside hdBeginFrame/hdEndFrame */
    int violations;     /* get/set outside a frame, nested begin, end without begin,
                           unknown parameter */
    hd_fake_call log[HD_FAKE_LOG_LEN];
    int n_log;
} hd_fake;

extern hd_fake hd_fake_state;

/** Everything back to a quiet device: 1 kHz, angles 0, calibrated, no errors, empty log. */
void hd_fake_reset(void);
/** Queue an error (it is also what the next hdGetError() returns first). */
void hd_fake_push_error(HDerror code);
/** Number of logged calls of this kind (pname ignored when 0). */
int hd_fake_count(int kind, HDenum pname);
/** Forget the call log and the torque-write counter (device state kept). */
void hd_fake_clear_log(void);

#endif /* PH15_HD_FAKE_H */
