/*
 * ph15.h - 1 kHz impedance controller + nonlinear disturbance observer (NDOB) + safety
 * layer for the PHANToM Premium 1.5A, in C99. The only public header of the runtime.
 *
 * Method: the paper in shared/seed (eqs. 3, 5, 6: impedance laws V1, V2, V3; eq. 8: the
 * NDOB; Fig. 1: tau = tauhat_imp - tau_NDOB; Sec. IV: NDOB online/offline), read as fixed
 * by shared/reference/design_notes.md. The model terms (x, J, Jdot, M, S, g) come from the
 * generated code in generated/ (ph15_gen*.h), evaluated with the CONTROLLER'S ESTIMATE of
 * the model parameters (ph15_config.p_model), which may differ from the plant's.
 *
 * Units: SI everywhere (rad, rad/s, m, m/s, N, N m, kg, s). Paper frame: x right, y up,
 * z toward the user, gravity along -y, tip at the origin at q = 0, q3 the ABSOLUTE forearm
 * angle (phantom_model.md §1.1). Adapters convert device units (OpenHaptics mN m, mm).
 *
 * Memory and threads: no heap, no globals, no recursion, no VLAs, no I/O. Every object is
 * caller-owned: allocate a ph15_controller (statically, on the stack or wherever), fill a
 * ph15_config with ph15_config_default() and your changes, call ph15_init(), then
 * ph15_reset() with the measured joint angles, then ph15_step() once per servo tick.
 * Functions are reentrant: distinct controllers may be stepped from distinct threads; one
 * controller must not be used by two threads at once.
 *
 * Scalar type: double by default; float when compiled with -DPH15_USE_FLOAT (Cortex-M4F).
 * The library and every translation unit including this header must agree: check it at
 * start-up with ph15_abi_compatible() (the Python binding and the adapters do).
 *
 * Safety is always on (it has no switch): NaN/Inf/out-of-range inputs are rejected before
 * use and never clamped; stale, repeated and reordered samples are not used; encoder jumps
 * beyond v_max*dt are rejected; dt outside its bounds is rejected and counted; torque is
 * limited per joint and in rate, and folded back toward the continuous rating as the
 * modelled motor windings heat; joint-limit and workspace walls act; repeated rejection
 * or any internal non-finite value latches a FAULT whose reaction (ramp to zero, or hold
 * with gravity compensation and damping) is configurable; the last PH15_RECORD_LEN cycles
 * before the fault are kept; only ph15_reset() leaves the fault.
 */
#ifndef PH15_PH15_H
#define PH15_PH15_H

#include <stddef.h>
#include <stdint.h>

#include "ph15_gen_params.h" /* PH15_NP: length of the model parameter vector */

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------- */
/* Versions                                                                            */
/* ---------------------------------------------------------------------------------- */

#define PH15_VERSION_MAJOR 0
#define PH15_VERSION_MINOR 1
#define PH15_VERSION_PATCH 0
/** Bumped whenever a public struct's layout or an enum value changes. */
#define PH15_ABI_VERSION 7u

#ifdef PH15_USE_FLOAT
typedef float ph15_real;
#else
typedef double ph15_real;
#endif

/** Number of past cycles kept in the fault record (ring buffer, no allocation). */
#define PH15_RECORD_LEN 50

/* ---------------------------------------------------------------------------------- */
/* Enumerations (stored as int32_t in the structs so the layout is fixed)             */
/* ---------------------------------------------------------------------------------- */

/** Return codes. Negative: the call did nothing. */
typedef enum ph15_status {
    PH15_OK = 0,        /**< sample used, torque computed */
    PH15_REJECTED = 1,  /**< sample not used (see output.reject_cause); last torque held */
    PH15_FAULTED = 2,   /**< latched fault; output torque is the safe reaction */
    PH15_ERR_NULL = -1, /**< a required pointer argument was NULL */
    PH15_ERR_CONFIG = -2, /**< the configuration is invalid (ph15_config_error says why) */
    PH15_ERR_STATE = -3,  /**< controller not initialised, or not reset after init */
    PH15_ERR_ARG = -4     /**< an argument is out of range (e.g. unknown mode, NaN q) */
} ph15_status;

/** Impedance laws of the paper. */
typedef enum ph15_law {
    PH15_LAW_V1 = 1, /**< eq. 3 */
    PH15_LAW_V2 = 2, /**< eq. 5 */
    PH15_LAW_V3 = 3  /**< eq. 6 (set-point: uses x_d only; with PH15_REF_INPUT the
                          input's xd_d, xdd_d are ignored, not validated, and reported
                          as 0 in the output, before any smoothing) */
} ph15_law;

/** NDOB compensation modes (Fig. 1, Sec. IV). The observer always runs. */
typedef enum ph15_ndob_mode {
    PH15_NDOB_OFF = 0,     /**< no compensation */
    PH15_NDOB_ONLINE = 1,  /**< tau = tauhat_imp - tau_NDOB(t) every cycle */
    PH15_NDOB_OFFLINE = 2, /**< tau = tauhat_imp - c, c captured when switched: at each
                                OFFLINE request (ph15_set_mode, also while OFFLINE: a new
                                capture), once the observer has run handson_settle
                                (5 / L) since ph15_reset(); until then the mode in force
                                stays (ONLINE when ndob_mode = OFFLINE at reset) */
    PH15_NDOB_AUTO = 3     /**< hands-on detector chooses ONLINE / OFFLINE (beyond the paper) */
} ph15_ndob_mode;

/** Observer discretisation (design_notes.md §2). */
typedef enum ph15_ndob_discretization {
    PH15_NDOB_ZOH = 0,  /**< exact zero-order hold: z+ = e^{-L dt} z + (1 - e^{-L dt}) u */
    PH15_NDOB_EULER = 1 /**< forward Euler: z+ = z + dt (-L z + L u), the factor
                             1 - L dt clamped at 0 for intervals longer than 1/L */
} ph15_ndob_discretization;

/** How PH15_NDOB_OFFLINE holds the compensation captured at the switch. */
typedef enum ph15_offline_frame {
    PH15_OFFLINE_JOINT = 0,    /**< constant joint torque c (Sec. IV read literally) */
    PH15_OFFLINE_CARTESIAN = 1 /**< constant tip force f_c: J(q)^T f_c at every pose, so a
                                    tool's weight stays compensated while a hand moves the
                                    scope to another pose (default; Sec. IV's "an
                                    appropriate constant gravity" of the tool) */
} ph15_offline_frame;

/** Source of the desired motion x_d, xd_d, xdd_d. */
typedef enum ph15_reference {
    PH15_REF_INPUT = 0,    /**< from ph15_input.x_d, xd_d, xdd_d */
    PH15_REF_CIRCLE = 1,   /**< eq. 12: circle of radius R and period T in the x-y plane */
    PH15_REF_SETPOINT = 2  /**< Condition 3: linear ramp from x(reset) to a target */
} ph15_reference;

/** Safe reaction of a latched fault (reliability.md (b)). */
typedef enum ph15_fault_reaction {
    PH15_REACT_RAMP = 0, /**< torque ramps to zero at the rate limit */
    PH15_REACT_HOLD = 1  /**< gravity compensation of the last valid state + joint damping
                              (a device error always ramps: the device cannot be trusted;
                              one during a latched HOLD switches it to RAMP for good,
                              PH15_FLAG_RAMP_FORCED) */
} ph15_fault_reaction;

/** Why a sample was rejected or a fault latched (first cause wins). */
typedef enum ph15_cause {
    PH15_CAUSE_NONE = 0,
    PH15_CAUSE_Q_NONFINITE = 1,      /**< NaN/Inf in q */
    PH15_CAUSE_Q_RANGE = 2,          /**< q outside the joint limits +- plausibility margin */
    PH15_CAUSE_QD_NONFINITE = 3,     /**< NaN/Inf in the host's qd */
    PH15_CAUSE_QD_RANGE = 4,         /**< |qd| above v_max */
    PH15_CAUSE_REF_NONFINITE = 5,    /**< NaN/Inf in x_d, xd_d or xdd_d */
    PH15_CAUSE_REF_RANGE = 6,        /**< reference outside its bounds */
    PH15_CAUSE_DT = 7,               /**< dt non-finite or outside [dt_min, dt_max] */
    PH15_CAUSE_STALE = 8,            /**< sample id not advancing (repeated sample) */
    PH15_CAUSE_REORDERED = 9,        /**< sample id older than the last used one */
    PH15_CAUSE_ENCODER_JUMP = 10,    /**< |q - q_prev| > v_max dt + jump margin */
    PH15_CAUSE_ENCODER_FROZEN = 11,  /**< q bit-identical while a large net torque acts */
    PH15_CAUSE_NUMERIC = 12,         /**< an internal value became non-finite */
    PH15_CAUSE_DEVICE = 13,          /**< the host reported a device error */
    PH15_CAUSE_COUNT = 14
} ph15_cause;

/** Output flags (bit mask). */
#define PH15_FLAG_SATURATED 0x0001u    /**< torque scaled down to the per-joint limits */
#define PH15_FLAG_RATE_LIMITED 0x0002u /**< torque change limited to dtau_max * dt */
#define PH15_FLAG_DLS 0x0004u          /**< near-singular J: damped least squares used */
#define PH15_FLAG_FHAT_INVALID 0x0008u /**< f_hat unreliable (near-singular J) */
#define PH15_FLAG_JOINT_WALL 0x0010u   /**< a joint-limit wall torque acts */
#define PH15_FLAG_WORKSPACE 0x0020u    /**< a workspace wall force acts */
#define PH15_FLAG_HANDS_ON 0x0040u     /**< hands-on detector: a hand moves the tool */
#define PH15_FLAG_BLENDING 0x0080u     /**< NDOB compensation is being blended (switch) */
#define PH15_FLAG_SAMPLE_GAP 0x0100u   /**< sample ids skipped since the last used one */
#define PH15_FLAG_QD_FILTERED 0x0200u  /**< velocity from the built-in filtered difference */
#define PH15_FLAG_SPEED_LIMIT 0x0400u  /**< a joint approaches its limit faster than it can
                                            stop: braking torque acts (reliability.md row 9) */
#define PH15_FLAG_THERMAL 0x0800u      /**< a motor's modelled winding is above thermal_warn_c:
                                            its torque limit is folded back toward tau_cont */
#define PH15_FLAG_RAMP_FORCED 0x1000u  /**< the latched fault ramps because a device error
                                            arrived (as its cause or later), whatever the
                                            first cause's reaction (out.fault keeps it) */

/* ---------------------------------------------------------------------------------- */
/* Configuration                                                                       */
/* ---------------------------------------------------------------------------------- */

/** Everything the controller needs; validated by ph15_init(). Defaults: ph15_config_default(). */
typedef struct ph15_config {
    /* model estimate (generated layout, PH15_P_* in ph15_gen_params.h) */
    ph15_real p_model[PH15_NP]; /**< controller's estimate of the model parameters */

    /* impedance law (Table I "Simulation": K = 7.5 I N/m, D = 2 sqrt(7.5) I N s/m) */
    int32_t law;          /**< ph15_law */
    ph15_real K[9];       /**< stiffness K_m [N/m], row-major, symmetric PSD */
    ph15_real D[9];       /**< damping D_m [N s/m], row-major, symmetric PSD */
    int32_t gravity_off;  /**< 1: drop g from the law and observer (host compensates it) */

    /* desired motion */
    int32_t reference;              /**< ph15_reference */
    ph15_real circle_radius;        /**< R [m] of eq. 12 (0.02) */
    ph15_real circle_period;        /**< t1 [s] of eq. 12 (5) */
    ph15_real setpoint[3];          /**< target [m] for PH15_REF_SETPOINT */
    ph15_real setpoint_ramp_time;   /**< [s] linear ramp duration (2) */
    ph15_real ref_smoothing_tau;    /**< [s] first-order smoothing of x_d from x(reset); 0 off */
    ph15_real ref_pos_limit;        /**< max |x_d_i| [m] accepted */
    ph15_real ref_vel_limit;        /**< max |xd_d_i| [m/s] accepted */
    ph15_real ref_acc_limit;        /**< max |xdd_d_i| [m/s^2] accepted */

    /* NDOB, eq. 8 with diagonal Mhat and Y (Table I: Mhat = 1e-3 I, Y = 9.58e-3 I) */
    ph15_real ndob_Mhat[3];   /**< observer's constant nominal inertia, diagonal [kg m^2] */
    ph15_real ndob_Y[3];      /**< observer gain Y, diagonal [kg m^2/s]; L = Y Mhat^-1 */
    int32_t ndob_discretization; /**< ph15_ndob_discretization */
    int32_t ndob_mode;        /**< initial ph15_ndob_mode */
    ph15_real blend_time;     /**< [s] compensation blend on every mode switch (bumpless) */
    int32_t offline_frame;    /**< ph15_offline_frame of PH15_NDOB_OFFLINE (default CARTESIAN) */

    /* hands-on detector (PH15_NDOB_AUTO): |f_hat - f_baseline| with hysteresis + dwell;
     * after a reset or a switch to AUTO the baselines first follow the estimate for
     * ph15_params.handson_settle (5 observer time constants), then detection starts. The
     * detector's timers and the blend count each accepted cycle as at most dt_max: a
     * stall's credited time (dt_pending) does not stand in for samples (one sample after
     * a 100 ms stall is not a 50 ms dwell) */
    ph15_real handson_on_N;        /**< deviation [N] above which a hand is assumed */
    ph15_real handson_off_N;       /**< deviation [N] below which it is assumed gone */
    ph15_real handson_dwell_on;    /**< [s] the deviation must persist to switch OFFLINE */
    ph15_real handson_dwell_off;   /**< [s] quiet time required to switch back ONLINE */
    ph15_real handson_baseline_tau; /**< [s] time constant of the baseline tracker (hands off) */

    /* Jacobian inverse: damped least squares below a manipulability threshold */
    ph15_real dls_det_threshold; /**< |det J| [m^3] below which damping is blended in */
    ph15_real dls_lambda_max;    /**< damping lambda [m] at det J = 0 */

    /* sensing */
    int32_t use_host_qd;          /**< 1: use input.qd when input.qd_valid; else filter */
    ph15_real qd_filter_cutoff_hz; /**< first-order low-pass of the backward difference */
    ph15_real v_max[3];           /**< [rad/s] plausible joint speed (jump and qd checks) */
    ph15_real jump_margin[3];     /**< [rad] extra allowed |dq| per sample (encoder counts) */
    ph15_real dt_nominal;         /**< [s] servo period (1e-3) */
    ph15_real dt_min;             /**< [s] smallest accepted dt */
    ph15_real dt_max;             /**< [s] largest accepted dt */
    ph15_real dt_stall_max;       /**< [s] longest rejected dt credited as elapsed time: a
                                       sample with dt in (dt_max, dt_stall_max] (a host
                                       stall) is rejected, and its dt joins the next
                                       accepted interval; beyond it, dt_nominal (0.25) */

    /* safety */
    ph15_real tau_max[3];        /**< per-joint torque limit [N m] (1.5A peak: 1.716, 1.445, 1.445) */
    /** torque-rate limit [N m/s] (default 20). It acts inside the loop: a large set-point
     * step at a high stiffness (5 cm at K >= 200 N/m with the default) can break into a
     * growing rate-limited oscillation that only the encoder-jump / qd_range checks stop;
     * raise it (60 N m/s: K <= 500) or smooth the set-point (ref_smoothing_tau = 0.2 s:
     * K <= 300). Measured in test_faults.c test_row12_stiff_step_rate_limit_envelope. */
    ph15_real dtau_max[3];
    ph15_real q_min[3];          /**< joint limits [rad] */
    ph15_real q_max[3];
    ph15_real coupling_min;      /**< lower limit of q3 - q2 [rad] */
    ph15_real coupling_max;      /**< upper limit of q3 - q2 [rad] */
    ph15_real q_plausible_margin; /**< [rad] beyond the limits a sample is implausible */
    ph15_real joint_wall_k;      /**< joint-limit wall stiffness [N m/rad] */
    ph15_real joint_wall_d;      /**< joint-limit wall damping [N m s/rad] */
    ph15_real joint_wall_tau_max; /**< bound on each wall torque [N m] */
    /* speed limit near the joint limits (reliability.md (b) row 9, libfranka-style
     * v_max(q)): the speed toward the limit ahead, at distance d, may not exceed
     * sqrt(2 joint_brake_acc d); beyond it a braking torque joint_brake_d (|qd| - v_allow)
     * (at most joint_wall_tau_max) acts against the motion, on the joints and on q3 - q2 */
    ph15_real joint_brake_acc;   /**< [rad/s^2] deceleration the speed limit assumes (> 0) */
    ph15_real joint_brake_d;     /**< [N m s/rad] braking gain on the excess speed */
    ph15_real ws_min[3];         /**< workspace box of the tip [m] */
    ph15_real ws_max[3];
    ph15_real ws_wall_k;         /**< workspace wall stiffness [N/m] */
    ph15_real ws_wall_d;         /**< workspace wall damping [N s/m] */
    ph15_real ws_wall_f_max;     /**< bound on each wall force component [N] */
    int32_t max_invalid_cycles;  /**< consecutive invalid samples tolerated (R-REJECT) */
    int32_t max_stale_cycles;    /**< consecutive stale/reordered samples tolerated */
    int32_t max_dt_cycles;       /**< consecutive dt rejections tolerated */
    ph15_real frozen_tau;        /**< [N m] law torque beyond gravity + compensation above which a frozen q is a fault */
    ph15_real frozen_time;       /**< [s] how long q may stay bit-identical under that torque */
    int32_t fault_reaction;      /**< ph15_fault_reaction of state faults (q, qd, dt, ids,
                                      frozen encoder, numeric); default RAMP */
    int32_t ref_fault_reaction;  /**< ph15_fault_reaction of reference faults (ref_nonfinite,
                                      ref_range); default HOLD: the state is valid, so the arm
                                      and the scope are held rather than dropped
                                      (reliability.md (b) row 2: setpoint faults -> R-HOLD) */
    ph15_real hold_damping[3];   /**< [N m s/rad] joint damping of PH15_REACT_HOLD */

    /* motor thermal model (phantom_model.md §5: "put an I^2 t or two-node thermal model in
     * the controller"; Maxon RE 25 118743 datasheet values): per motor, winding and housing
     * temperature rises above ambient from the winding loss R i^2, i = tau / (gear_ratio
     * motor_kt), of the torque actually output. The torque limit of a joint is tau_max
     * while its winding is below thermal_warn_c and folds back linearly to tau_cont at
     * thermal_max_c (tau_max, the stall torque, can be held for a few seconds only: the
     * winding time constant is 12 s). ph15_init checks that tau_cont held forever keeps the
     * winding below thermal_max_c, which makes that limit hold (ph15_safety.c). Always
     * on, like the rest of the safety layer: a motor with other data is described by these
     * parameters, not switched off. */
    ph15_real motor_kt;          /**< [N m/A] motor torque constant (23.4e-3) */
    ph15_real motor_r;           /**< [ohm] winding (terminal) resistance (2.18) */
    ph15_real gear_ratio[3];     /**< [-] capstan ratio eta, tau_joint = eta kt i
                                      (13.3, 11.2, 11.2) */
    ph15_real thermal_r_wh;      /**< [K/W] thermal resistance winding-housing (3.1) */
    ph15_real thermal_r_ha;      /**< [K/W] thermal resistance housing-ambient (14) */
    ph15_real thermal_tau_w;     /**< [s] thermal time constant of the winding (12) */
    ph15_real thermal_tau_h;     /**< [s] thermal time constant of the motor (612) */
    ph15_real thermal_ambient_c; /**< [degC] assumed ambient: the warmest expected (40) */
    ph15_real thermal_warn_c;    /**< [degC] winding temperature where the foldback starts (90) */
    ph15_real thermal_max_c;     /**< [degC] winding limit (100, the datasheet maximum) */
    ph15_real tau_cont[3];       /**< [N m] continuous joint torque, the limit at thermal_max_c
                                      (eta x 28.6 mN m: 0.380, 0.320, 0.320) */
} ph15_config;

/** Why ph15_init() refused a configuration: the field (C name) and the reason. */
typedef struct ph15_config_error {
    const char *field;  /**< e.g. "K", "tau_max" (a vector field is named without an index); string literal, never freed */
    const char *reason; /**< e.g. "not finite" */
} ph15_config_error;

/* ---------------------------------------------------------------------------------- */
/* Per-cycle input and output                                                          */
/* ---------------------------------------------------------------------------------- */

typedef struct ph15_input {
    uint32_t sample_id; /**< increments by 1 per new encoder sample (wraps at 2^32) */
    int32_t qd_valid;   /**< 1: qd holds the host's joint velocity */
    int32_t device_ok;  /**< 0: the host reports a device/amplifier error (-> fault) */
    int32_t reserved;   /**< keep 0 (alignment) */
    ph15_real dt;       /**< [s] time since the previous sample */
    ph15_real q[3];     /**< [rad] joint angles */
    ph15_real qd[3];    /**< [rad/s] host joint velocity (if qd_valid) */
    ph15_real x_d[3];   /**< [m] desired tip position (PH15_REF_INPUT) */
    ph15_real xd_d[3];  /**< [m/s] desired tip velocity */
    ph15_real xdd_d[3]; /**< [m/s^2] desired tip acceleration */
} ph15_input;

typedef struct ph15_output {
    ph15_real tau[3];      /**< [N m] joint torque to apply (limited); always finite */
    ph15_real tau_imp[3];  /**< [N m] impedance law output tauhat_imp */
    ph15_real tau_ndob[3]; /**< [N m] observer estimate tau_NDOB (eq. 8) */
    ph15_real tau_comp[3]; /**< [N m] compensation subtracted this cycle */
    ph15_real f_hat[3];    /**< [N] Cartesian estimate J^-T tau_NDOB (see FHAT_INVALID) */
    ph15_real x[3];        /**< [m] tip position x(q) */
    ph15_real xd[3];       /**< [m/s] tip velocity J qd */
    ph15_real x_d[3];      /**< [m] desired position used */
    ph15_real xd_d[3];     /**< [m/s] desired velocity used */
    ph15_real xdd_d[3];    /**< [m/s^2] desired acceleration used */
    ph15_real qd[3];       /**< [rad/s] joint velocity used */
    ph15_real det_J;       /**< [m^3] det J at q */
    ph15_real time;        /**< [s] time since reset (sum of accepted dt) */
    ph15_real T_winding[3]; /**< [degC] modelled winding temperatures (thermal model) */
    ph15_real tau_limit[3]; /**< [N m] this cycle's torque limits (tau_max, or less when
                                 the thermal foldback acts) */
    uint32_t flags;        /**< PH15_FLAG_* */
    int32_t ndob_mode;     /**< effective compensation mode (ONLINE/OFFLINE/OFF) */
    int32_t reject_cause;  /**< ph15_cause of this cycle's rejection, or NONE */
    int32_t fault;         /**< latched ph15_cause (NONE while running) */
    uint32_t cycles;       /**< accepted cycles since reset */
    uint32_t rejected;     /**< rejected samples since reset */
    uint32_t dt_rejected;  /**< of which because of dt */
    uint32_t skipped_ids;  /**< sample ids skipped since reset (gaps) */
} ph15_output;

/* ---------------------------------------------------------------------------------- */
/* Controller: validated parameters + mutable state (both exposed POD, caller-owned)   */
/* ---------------------------------------------------------------------------------- */

/** One entry of the fault record. */
typedef struct ph15_record {
    uint32_t sample_id;
    int32_t status;   /**< ph15_status of the cycle */
    int32_t cause;    /**< reject or fault cause */
    uint32_t flags;
    ph15_real dt;
    ph15_real q[3];
    ph15_real tau[3];     /**< [N m] torque output in the cycle */
    ph15_real tau_ndob[3]; /**< [N m] observer estimate: the cycle's out->tau_ndob when it was
                                PH15_OK; for a REJECTED or FAULTED cycle (the observer does
                                not run, out->tau_ndob is 0) the estimate of the last accepted
                                cycle since ph15_reset() (0 if none) */
} ph15_record;

/** Model terms at one state, evaluated with the controller's estimate parameters
 *  (generated/ph15_gen.h: ph15_gen_dynamics). Row-major 3x3 matrices, SI units. */
typedef struct ph15_model_terms {
    ph15_real x[3];    /**< [m] tip position x(q) */
    ph15_real J[9];    /**< [m/rad] J = dx/dq */
    ph15_real Jdot[9]; /**< [m/(rad s)] dJ/dt */
    ph15_real M[9];    /**< [kg m^2] inertia matrix Mhat */
    ph15_real S[9];    /**< [kg m^2/s] Christoffel matrix Shat (S qd = Coriolis + centrifugal) */
    ph15_real g[3];    /**< [N m] gravity torque ghat */
} ph15_model_terms;

/** Immutable after ph15_init(): the validated config plus derived constants. */
typedef struct ph15_params {
    ph15_config cfg;
    ph15_real pi_model[PH15_NPI]; /**< lumped parameters of p_model (ph15_gen_lump) */
    ph15_real ndob_L[3];          /**< L = Y Mhat^-1 [1/s] */
    ph15_real qd_filter_tau;      /**< 1 / (2 pi f_c) [s] */
    ph15_real dt_rate_cap;        /**< [s] longest interval the torque-rate limit is given:
                                       dt_max (1 + the largest of max_dt_cycles,
                                       max_stale_cycles, max_invalid_cycles) */
    ph15_real handson_settle;     /**< [s] 5 / min_i L_i: after ph15_reset() or a switch to
                                       PH15_NDOB_AUTO the hands-on detector lets its baselines
                                       follow the estimate this long before it detects, so
                                       the observer has converged on the static load (a tool
                                       the model does not know is not a hand) */
    ph15_real thermal_p_coef[3];  /**< [W/(N m)^2] winding loss per squared joint torque:
                                       motor_r / (gear_ratio motor_kt)^2 */
    ph15_real thermal_cw_inv;     /**< [K/J] 1 / C_w, C_w = thermal_tau_w / thermal_r_wh */
    ph15_real thermal_ch_inv;     /**< [K/J] 1 / C_h, C_h = thermal_tau_h / thermal_r_ha */
    uint32_t magic;               /**< set by ph15_init() */
} ph15_params;

/** Everything that changes from cycle to cycle. */
typedef struct ph15_state {
    uint32_t magic;         /**< set by ph15_reset() */
    uint32_t last_id;       /**< sample id of the last used sample */
    int32_t mode_request;   /**< requested ph15_ndob_mode */
    int32_t mode_active;    /**< effective ONLINE/OFFLINE/OFF */
    int32_t fault;          /**< latched ph15_cause */
    int32_t invalid_run;    /**< consecutive invalid samples */
    int32_t stale_run;      /**< consecutive stale/reordered samples */
    int32_t dt_run;         /**< consecutive dt rejections */
    int32_t hands_on;       /**< detector: 1 hand on, 0 off, -1 baselines start next cycle */
    int32_t record_head;    /**< next slot of the ring buffer */
    int32_t record_count;   /**< valid entries (<= PH15_RECORD_LEN) */
    int32_t record_frozen;  /**< 1 once a fault latched: the record is kept */
    int32_t ramp_forced;    /**< 1 once a device error arrived (the fault's cause or a later
                                 one): the reaction is RAMP until ph15_reset() */
    int32_t offline_capture; /**< 1: an OFFLINE request waits for its capture (cleared by
                                  the switch; set by ph15_set_mode(OFFLINE) and by a
                                  reset with ndob_mode = OFFLINE) */
    uint32_t cycles, rejected, dt_rejected, skipped_ids;
    ph15_real time;         /**< [s] since reset */
    ph15_real dt_pending;   /**< [s] time the held torque acted since the last accepted q
                                 (each rejected sample's dt if in (0, dt_stall_max], else
                                 dt_nominal), added to the next interval */
    ph15_real q_prev[3];    /**< last accepted q */
    ph15_real qd_filt[3];   /**< filtered velocity */
    ph15_real z[3];         /**< observer state z (eq. 8) */
    ph15_real u_prev[3];    /**< observer input of the previous interval: Shat qd + ghat - p - tau */
    ph15_real tau_prev[3];  /**< last applied torque */
    ph15_real comp_prev[3]; /**< compensation applied in the previous cycle */
    ph15_real comp_from[3]; /**< compensation at the start of the current blend */
    ph15_real blend_t;      /**< [s] elapsed in the current blend (>= blend_time: done) */
    ph15_real offline_c[3]; /**< constant compensation of OFFLINE [N m] (JOINT frame) */
    ph15_real offline_f[3]; /**< the same as a tip force [N] (CARTESIAN frame): f_hat, or
                                 the detector's baseline in AUTO, at the switch */
    int32_t offline_f_valid; /**< 0: offline_f was captured at a near-singular pose
                                  (FHAT_INVALID): the CARTESIAN frame holds offline_c */
    ph15_real baseline[3];  /**< hands-on detector: f_hat baseline [N] */
    ph15_real baseline_tau[3]; /**< tau_NDOB baseline [N m] (OFFLINE capture in AUTO) */
    ph15_real dwell;        /**< [s] detector dwell timer */
    ph15_real ndob_age;     /**< [s] observer run time since ph15_reset(), counted up to
                                 handson_settle (an OFFLINE capture waits for it) */
    ph15_real frozen_t;     /**< [s] q bit-identical under torque */
    ph15_real x_start[3];   /**< x at reset (setpoint ramp start, smoothing start) */
    ph15_real x_filt[3];    /**< smoothed reference */
    ph15_real xd_filt[3];
    ph15_real g_hold[3];    /**< gravity torque at the last valid state (HOLD reaction) */
    ph15_real dt_cached;    /**< dt of the last observer factors; < 0 until the first update */
    ph15_real ndob_a[3];    /**< last e^{-L dt} (ZOH) or 1 - L dt (Euler) */
    ph15_real time_comp;    /**< [s] compensation of the summed time (Kahan): exact to ~1 ulp in float */
    ph15_real tau_ndob_last[3]; /**< [N m] observer estimate of the last accepted cycle (0
                                     from ph15_reset()): the fault record's tau_ndob of a
                                     cycle whose observer did not run */
    /* thermal model: kept across ph15_reset() and ph15_init() (a fault and its recovery do
     * not cool the motors); a state that never held it (thermal_magic unset) starts at
     * ambient */
    uint32_t thermal_magic;  /**< PH15_THERMAL_MAGIC once the temperatures below are valid */
    ph15_real T_ambient_ref; /**< [degC] the ambient T_w and T_h are rises above (the
                                  config's when they were set): a config with another
                                  thermal_ambient_c (ph15_update apply, or ph15_init
                                  then ph15_reset) shifts the rises so the absolute
                                  temperatures are kept (a rise below 0 becomes 0) */
    ph15_real T_w[3];        /**< [K] winding temperature rise above ambient */
    ph15_real T_h[3];        /**< [K] housing temperature rise above ambient */
    ph15_real tau_lim[3];    /**< [N m] torque limits of the current cycle */
    ph15_record record[PH15_RECORD_LEN];
    /* Work memory of ph15_step (caller-owned, like CasADi's work arrays): the model terms
     * and J^-1 of the cycle live here instead of on the stack, which keeps the firmware
     * stack budget (firmware/budgets.toml). Written before being read in every accepted
     * cycle; after a PH15_OK step they hold that cycle's terms (useful for logging). */
    ph15_model_terms model; /**< model terms at the last accepted sample */
    ph15_real Jinv[9];      /**< damped J^-1 at the last accepted sample [rad/m] */
} ph15_state;

/** The stateful controller used by ph15_step(). */
typedef struct ph15_controller {
    ph15_params params;
    ph15_state state;
} ph15_controller;

/* ---------------------------------------------------------------------------------- */
/* API                                                                                 */
/* ---------------------------------------------------------------------------------- */

/** ABI version the library was built with (compare with PH15_ABI_VERSION). */
uint32_t ph15_abi_version(void);
/** "MAJOR.MINOR.PATCH (double|float)". */
const char *ph15_version_string(void);
/** sizeof(ph15_real) in the library: 8 or 4. */
size_t ph15_sizeof_real(void);
/** sizeof of each public struct in the library (for FFI loaders). */
size_t ph15_sizeof_config(void);
size_t ph15_sizeof_input(void);
size_t ph15_sizeof_output(void);
size_t ph15_sizeof_params(void);
size_t ph15_sizeof_state(void);
size_t ph15_sizeof_controller(void);

/** 1 when the library linked agrees with this header as the caller compiled it: the same
 *  ABI version, scalar type and struct sizes; else 0. Call it once at start-up, before
 *  ph15_init: a caller built with -DPH15_USE_FLOAT and linked to the double library (both
 *  export the same names) would otherwise pass structs of the wrong size. Inline on
 *  purpose: it compares the caller's sizeof with the library's. */
static inline int ph15_abi_compatible(void) {
    return ph15_abi_version() == PH15_ABI_VERSION && ph15_sizeof_real() == sizeof(ph15_real) &&
           ph15_sizeof_config() == sizeof(ph15_config) &&
           ph15_sizeof_input() == sizeof(ph15_input) &&
           ph15_sizeof_output() == sizeof(ph15_output) &&
           ph15_sizeof_params() == sizeof(ph15_params) &&
           ph15_sizeof_state() == sizeof(ph15_state) &&
           ph15_sizeof_controller() == sizeof(ph15_controller);
}

/** Defaults: Table I "Simulation" column (K = 7.5 I, D = 2 sqrt(7.5) I, Mhat = 1e-3 I,
 *  Y = 9.58e-3 I), law V2, NDOB ONLINE, p_model = cavusoglu2002, the 1.5A's peak torques
 *  and joint limits (phantom_model.md §1.4, §5). Never fails; cfg must not be NULL. */
void ph15_config_default(ph15_config *cfg);

/** Validate cfg and derive the constants into c->params. On PH15_ERR_CONFIG, err (if not
 *  NULL) names the field and reason and c is left unusable. Of the state it only marks it
 *  not reset (ph15_reset is required after every init; the thermal model is kept). */
ph15_status ph15_init(ph15_controller *c, const ph15_config *cfg, ph15_config_error *err);

/** Validate a config without a controller (same checks as ph15_init). */
ph15_status ph15_config_validate(const ph15_config *cfg, ph15_config_error *err);

/** (Re)start from the measured joint angles q [rad]: clears the fault, the counters and the
 *  record; observer estimate 0; torque restarts from 0 (rate-limited). The explicit
 *  recovery after a fault. PH15_ERR_ARG if q is not finite or implausible. */
ph15_status ph15_reset(ph15_controller *c, const ph15_real q[3], uint32_t sample_id);

/** One servo cycle. Always writes a finite, limited torque to out->tau when it returns
 *  PH15_OK, PH15_REJECTED or PH15_FAULTED. */
ph15_status ph15_step(ph15_controller *c, const ph15_input *in, ph15_output *out);

/** Request an NDOB mode; the switch is blended over cfg.blend_time (bumpless). OFFLINE
 *  captures the estimate at the switch (requested again while OFFLINE: captures anew), or
 *  once the observer has settled when requested within handson_settle of the reset. */
ph15_status ph15_set_mode(ph15_controller *c, int32_t mode);

/** Pure step for hosts that cannot keep state (Simulink): s_out = f(params, s_in, in).
 *  s_in and s_out may be the same object. */
ph15_status ph15_step_pure(const ph15_params *params, const ph15_state *s_in,
                           const ph15_input *in, ph15_state *s_out, ph15_output *out);

/** Pure forms of reset and set_mode. */
ph15_status ph15_reset_pure(const ph15_params *params, const ph15_real q[3],
                            uint32_t sample_id, ph15_state *s_out);
ph15_status ph15_set_mode_pure(const ph15_params *params, ph15_state *s, int32_t mode);

/** Seed the motor thermal model with temperatures the host knows [degC] (e.g. stored at
 *  the last shutdown, or the device's own estimate), each in [thermal_ambient_c,
 *  thermal_ambient_c + 10 (thermal_max_c - thermal_ambient_c)]; the limits follow at once.
 *  Without it, a state that never held a model starts at ambient (ph15_reset), which
 *  understates warm motors. Any time after ph15_init (before or after ph15_reset);
 *  PH15_ERR_ARG for a non-finite or out-of-range value (nothing is changed). */
ph15_status ph15_thermal_set(ph15_controller *c, const ph15_real T_winding_c[3],
                             const ph15_real T_housing_c[3]);
ph15_status ph15_thermal_set_pure(const ph15_params *params, ph15_state *s,
                                  const ph15_real T_winding_c[3],
                                  const ph15_real T_housing_c[3]);

/** Copy the fault record, oldest first, into out (up to max entries); returns the count. */
int32_t ph15_record_copy(const ph15_state *s, ph15_record *out, int32_t max);

/** The reaction (ph15_fault_reaction) a fault with this cause runs under cfg: a device
 *  error always ramps; reference causes use ref_fault_reaction; every other cause
 *  fault_reaction. -1 if cfg is NULL. */
int32_t ph15_fault_reaction_of(const ph15_config *cfg, int32_t cause);

/** Names for logs ("q_nonfinite", "PH15_REJECTED", ...). Never NULL. */
const char *ph15_cause_name(int32_t cause);
const char *ph15_status_name(int32_t status);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* PH15_PH15_H */
