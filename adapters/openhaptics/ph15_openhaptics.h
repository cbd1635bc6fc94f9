/*
 * ph15_openhaptics.h - thin OpenHaptics (HD API) adapter of the ph15 runtime: one servo
 * callback that reads the PHANToM's joint angles, converts them to the paper's convention,
 * steps the controller and writes the joint torques back. Units and joint conventions are
 * converted HERE; the runtime (ph15.h) is SI and paper-frame only.
 *
 * Usage (application thread; error handling shortened):
 *
 *     static ph15_oh oh;                        // caller-owned, lives while scheduled
 *     ph15_oh_config ocfg;  ph15_config cfg;  ph15_config_error err;
 *     HHD hHD = hdInitDevice(HD_DEFAULT_DEVICE);
 *     ph15_oh_config_default(&ocfg);            // conventions of phantom_model.md §1.3
 *     ph15_config_default(&cfg);                // the runtime's own configuration
 *     if (ph15_oh_init(&oh, &ocfg, &cfg, &err) != PH15_OK) { ... err.field, err.reason }
 *     hdStartScheduler();
 *     hdScheduleSynchronous(ph15_oh_reset_cb, &oh, HD_DEFAULT_SCHEDULER_PRIORITY);
 *     if (oh.status != PH15_OK) { ... }        // angles implausible, an HD error, or not
 *                                              // calibrated (oh.calibration): not reset
 *     hdEnable(HD_FORCE_OUTPUT);               // forces only after a calibrated reset
 *     HDSchedulerHandle h = hdScheduleAsynchronous(ph15_oh_servo, &oh,
 *                                                  HD_MAX_SCHEDULER_PRIORITY);
 *     ...  // after a fault (oh.out.fault): hdScheduleSynchronous(ph15_oh_reset_cb, ...)
 *     hdStopScheduler(); hdUnschedule(h); hdDisableDevice(hHD);
 *
 * Per servo tick (ph15_oh_servo): hdBeginFrame; HD_CURRENT_JOINT_ANGLES [rad] (and
 * HD_INSTANTANEOUS_UPDATE_RATE for PH15_OH_DT_UPDATE_RATE); hdCheckCalibration(); drain
 * hdGetError(); fill
 * ph15_input (sample_id = +1 per tick, dt per dt_source, q converted, qd_valid = 0: the
 * HD API has no joint velocity, the runtime's filter is used); ph15_step; tau [N m] ->
 * [mN m] with the convention's sign; hdSetDoublev(HD_CURRENT_JOINT_TORQUE); hdEndFrame;
 * drain hdGetError() again.
 *
 * Errors:
 *   - a device whose calibration is not HD_CALIBRATION_OK (reliability.md row 14: forces
 *     only after calibration OK, the sawSensablePhantom pattern) is a device error: the
 *     reset is refused, and a servo tick reports device_ok = 0 (the angles of an
 *     uncalibrated device are not the arm's);
 *   - any HD error (device fault, warm motors, exceeded force/velocity, invalid call, ...)
 *     makes the NEXT ph15_input carry device_ok = 0, which latches the runtime's fault
 *     (PH15_CAUSE_DEVICE); the callback keeps running so the fault reaction (RAMP to zero
 *     at dtau_max, or HOLD) reaches the motors; only ph15_oh_reset_cb leaves the fault;
 *   - a scheduler error (HD_COMM_ERROR, HD_COMM_CONFIG_ERROR, HD_TIMER_ERROR,
 *     HD_INVALID_PRIORITY, HD_SCHEDULER_FULL: the servo loop itself is broken, as the
 *     SDK's examples classify them) returns HD_CALLBACK_DONE. Seen at the start of a tick,
 *     zero torque is commanded in that frame first (no later tick can ramp); seen after
 *     hdEndFrame, the torque of that tick was already sent;
 *   - a negative ph15_step status (controller not initialised / not reset) commands zero
 *     torque and returns HD_CALLBACK_DONE (a programming error: nothing to ramp from).
 *   After DONE, oh->done = 1 and the callback does nothing more; ph15_oh_reset_cb clears it.
 *
 * Threads: everything here runs in the HD servo thread. The application must touch `oh`
 * (e.g. oh->in.x_d, ph15_set_mode(&oh->ctl, ...)) only from callbacks it runs with
 * hdScheduleSynchronous. No heap, no globals, no I/O, bounded time.
 *
 * Builds against the real SDK (<HD/hd.h>, link libHD) or against adapters/openhaptics/
 * fake/ (tests, CI). ph15_real may be double or float (PH15_USE_FLOAT).
 */
#ifndef PH15_OPENHAPTICS_H
#define PH15_OPENHAPTICS_H

#include <HD/hd.h>

#include "ph15/ph15.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Joint-angle convention of HD_CURRENT_JOINT_ANGLES relative to the paper's q
 *  (phantom_model.md §1.1: theta1 about +y toward +x, theta2 elevation, theta3 ABSOLUTE):
 *      u_i = sign_i * raw_i,   q1 = u1 + offset1,   q2 = u2 + offset2,
 *      q3 = u3 + (joint3_relative ? u2 : 0) + offset3,
 *  i.e. q = A raw + offset with A = [[s1,0,0],[0,s2,0],[0,r s2,s3]], r = joint3_relative.
 *  The device's joint torques are the generalised forces of ITS angles, so by virtual work
 *  tau_device = A^T tau_paper (and x 1000 for mN m): the torque convention follows from the
 *  angle convention and needs no separate setting.
 *  Defaults (§1.3, as observed on the Omni by Ubitrack and sawSensablePhantom; CHECK the
 *  joint-1 sign on the 1.5A: move the tip to the user's right, theta1 must grow):
 *  sign = {-1, +1, +1} (OpenHaptics' joint 1 is opposite to theta1), joint3_relative = 0
 *  (OpenHaptics' third angle is already absolute), offset = 0 (the device was reset at the
 *  paper's home pose, "orthogonal arms"). */
typedef struct ph15_oh_convention {
    double sign[3];          /**< +1 or -1 per joint */
    int32_t joint3_relative; /**< 1: raw joint 3 is the elbow angle relative to joint 2 */
    int32_t reserved;        /**< keep 0 */
    double offset[3];        /**< [rad] added after the sign and coupling */
} ph15_oh_convention;

/** Where dt comes from. hdGetSchedulerTimeStamp() is not offered: per hdScheduler.h it is
 *  the time since the start of the current frame (a duty-cycle measure), so differences of
 *  it are not the servo period. The default is a measured period: with NOMINAL the runtime
 *  never sees a servo stall (an audit: after a 30 ms stall at 0.5 rad/s the velocity
 *  estimate was 6.8x too large, at 1 rad/s a spurious encoder_jump fault ramped the
 *  torque to zero), nor a scheduler rate other than 1 kHz. */
typedef enum ph15_oh_dt_source {
    PH15_OH_DT_NOMINAL = 0,     /**< the runtime's cfg.dt_nominal every tick */
    PH15_OH_DT_UPDATE_RATE = 1, /**< 1 / HD_INSTANTANEOUS_UPDATE_RATE (default; <= 0 or NaN:
                                     dt = 0, which the runtime rejects as PH15_CAUSE_DT) */
    PH15_OH_DT_CLOCK = 2        /**< difference of a caller-supplied monotonic clock [s] */
} ph15_oh_dt_source;

typedef struct ph15_oh_config {
    ph15_oh_convention convention;
    int32_t dt_source;            /**< ph15_oh_dt_source */
    HHD device;                   /**< HD_INVALID_HANDLE: hdGetCurrentDevice() each tick */
    double (*clock)(void *user);  /**< PH15_OH_DT_CLOCK: monotonic time [s] (no blocking) */
    void *clock_user;             /**< passed to clock */
} ph15_oh_config;

/** Adapter context: pass its address as the callbacks' user pointer. Caller-owned. */
typedef struct ph15_oh {
    ph15_controller ctl;    /**< the runtime controller */
    ph15_oh_config cfg;     /**< validated adapter configuration */
    ph15_input in;          /**< next input; in.x_d/xd_d/xdd_d = reference (PH15_REF_INPUT) */
    ph15_output out;        /**< last step's output */
    int32_t status;         /**< last ph15_status of ph15_oh_reset_cb / ph15_oh_servo */
    int32_t done;           /**< 1 once ph15_oh_servo returned HD_CALLBACK_DONE */
    int32_t error_pending;  /**< an HD error after the last frame: device_ok = 0 next tick */
    int32_t running;        /**< 1 from a successful reset until DONE: the device holds the
                                 torque this adapter commanded (tau_mNm) */
    uint32_t counter;       /**< sample id of the last tick */
    uint32_t device_errors; /**< HD errors seen since ph15_oh_init */
    HDErrorInfo last_error; /**< most recent HD error */
    HDenum calibration;     /**< hdCheckCalibration() of the last tick or reset */
    double t_prev;          /**< PH15_OH_DT_CLOCK: clock at the previous tick [s] */
    double raw_q[3];        /**< last HD_CURRENT_JOINT_ANGLES [rad] */
    double tau_mNm[3];      /**< last HD_CURRENT_JOINT_TORQUE written [mN m] */
    /* the record of the last fault a successful ph15_oh_reset_cb cleared (the reset wipes
     * the runtime's own), oldest first: read it from a synchronous callback */
    ph15_record fault_record[PH15_RECORD_LEN];
    int32_t fault_record_n; /**< entries in fault_record (0: no fault cleared yet) */
    int32_t fault_cause;    /**< that fault's first cause (ph15_cause) */
} ph15_oh;

/** At most this many hdGetError() calls per drain (bounded servo time). */
#define PH15_OH_MAX_ERRORS_PER_DRAIN 16

/** Defaults: see ph15_oh_convention; dt_source UPDATE_RATE; device HD_INVALID_HANDLE. */
void ph15_oh_config_default(ph15_oh_config *ocfg);

/** Validate ocfg (err->field e.g. "convention.sign[0]"; "abi" when the runtime library
 *  linked was built for other structs, e.g. double against a float build) and ph15_init
 *  the controller. Does not touch the device; the controller still needs
 *  ph15_oh_reset_cb. */
ph15_status ph15_oh_init(ph15_oh *oh, const ph15_oh_config *ocfg, const ph15_config *cfg,
                         ph15_config_error *err);

/** hdScheduleSynchronous callback: read the angles, ph15_reset at them (clears a fault),
 *  command zero torque; result in oh->status. Refused (PH15_ERR_ARG) when the device is
 *  not calibrated (oh->calibration), or reports an error, now or after the last servo
 *  frame: the error stays pending, so the
 *  next servo tick reports device_ok = 0 and the runtime latches (or keeps) its device
 *  fault; or when the runtime refuses the angles. A refused reset changes neither the
 *  controller nor the torque a running adapter commands (no step: the fault reaction
 *  ramps it); zero is commanded only on a reset, a scheduler error, or before the first
 *  successful reset. Always returns HD_CALLBACK_DONE. */
HDCallbackCode HDCALLBACK ph15_oh_reset_cb(void *user);

/** hdScheduleAsynchronous servo callback (see the file comment). */
HDCallbackCode HDCALLBACK ph15_oh_servo(void *user);

/** raw HD joint angles [rad] -> paper q [rad]. */
void ph15_oh_angles_to_paper(const ph15_oh_convention *c, const double raw[3], ph15_real q[3]);
/** paper tau [N m] -> HD_CURRENT_JOINT_TORQUE [mN m] (tau_device = 1000 A^T tau). */
void ph15_oh_torque_to_device(const ph15_oh_convention *c, const ph15_real tau[3],
                              double tau_mNm[3]);
/** 1 for the errors that stop the servo loop (HD_CALLBACK_DONE), else 0. */
int ph15_oh_is_scheduler_error(HDerror code);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* PH15_OPENHAPTICS_H */
