/*
 * ph15sim.h - the simulated PHANToM Premium 1.5A (the "true" plant) and the closed loop
 * with the ph15 runtime, in double precision C99.
 *
 * Plant: the generated model (generated/ph15_gen.h) with its own parameter vector p,
 *   M(q) qdd = tau + J(q)^T F_ext(t, x, xd) - S(q, qd) qd - g(q) - tau_friction + tau_stops,
 * where tau is held constant over each controller period (zero-order hold),
 * tau_friction = b qd + fc tanh(k qd) (when enabled) and tau_stops are spring-dampers
 * outside the joint limits and the q3 - q2 coupling limits (when enabled). The tip payload
 * is a point mass inside the model (p[PH15_P_PAYLOAD_MASS]): a payload change rebuilds the
 * lumped parameters pi. The external tip force is evaluated inside the integrator from the
 * current (t, x, xd). Integrators (per controller period): fixed-step RK4 with `substeps`
 * steps, or adaptive Dormand-Prince 5(4) (FSAL, PI step control) restarted at every period
 * boundary, where the torque and the payload may jump.
 *
 * Sensors: q_meas = q + N(0, noise_std) (xoshiro256** seeded through splitmix64, Box-Muller),
 * then rounded to the nearest multiple of the joint resolution when quantisation is on.
 *
 * Closed loop (ph15sim_run, and the same sequence driven call by call from Python):
 *   tick 0 (t = 0): apply payload events with tick <= 0; measure q; ph15_reset(q, id 0);
 *                   apply mode events with tick <= 0; advance [0, dt] with tau = 0;
 *   tick k = 1..n:  apply payload events of tick k; measure q; apply mode events of tick k;
 *                   ph15_step(sample_id = k, dt, q, device_ok = 1); log row k - 1;
 *                   advance [t_k, t_k + dt] with out.tau (not after the last tick),
 * with t_k = k * dt. So the controller's time since reset equals the plant time at every
 * step and row r of the log is the tick at t = (r + 1) dt.
 *
 * Memory: no heap; every object is caller-owned. Not thread-safe per object.
 */
#ifndef PH15SIM_H
#define PH15SIM_H

#include <stddef.h>
#include <stdint.h>

#include "ph15/ph15.h" /* ph15_config, PH15_NP, PH15_NPI */

#ifdef PH15_USE_FLOAT
#error "ph15sim is double precision: build it against the double runtime"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Bumped whenever a public struct layout changes (the Python binding checks it). */
#define PH15SIM_ABI_VERSION 1u

/* Return codes */
#define PH15SIM_OK 0
#define PH15SIM_ERR_NULL (-1)       /**< a required pointer was NULL */
#define PH15SIM_ERR_CONFIG (-2)     /**< invalid plant configuration or arguments */
#define PH15SIM_ERR_NONFINITE (-3)  /**< the plant state or derivative became non-finite */
#define PH15SIM_ERR_STEP (-4)       /**< DOPRI5: step size underflow or too many steps */
#define PH15SIM_ERR_CONTROLLER (-5) /**< ph15_init / reset / set_mode / step failed */
#define PH15SIM_ERR_STATE (-6)      /**< plant not initialised */

/* Integrators */
#define PH15SIM_RK4 0
#define PH15SIM_DOPRI5 1

/* External tip force kinds (sim/scenario.py ForceKind) */
#define PH15SIM_FORCE_NONE 0
#define PH15SIM_FORCE_SINUSOID 1  /**< eq. 13: (a1 sin(2pi t/t1), a2 sin(2pi t/t2), a3 cos(2pi t/t3)) */
#define PH15SIM_FORCE_HALF_SINE 2 /**< a_i sin(2pi (t - t_on)/t_i) on every row, t in [t_on, t_off) */
#define PH15SIM_FORCE_HAND 3      /**< k (anchor(t) - x) - d xd, t in [t_on, t_off) */

/** External tip force [N] in the paper frame. Every kind is zero outside [t_on, t_off). */
typedef struct ph15sim_force {
    int32_t kind;       /**< PH15SIM_FORCE_* */
    int32_t reserved;   /**< keep 0 */
    double amplitude[3]; /**< a1, a2, a3 [N] */
    double period[3];    /**< t1, t2, t3 [s], > 0 */
    double t_on;         /**< [s] */
    double t_off;        /**< [s] (may be +inf) */
    double hand_from[3]; /**< HAND: anchor at t_on [m] */
    double hand_to[3];   /**< HAND: anchor from t_move_end on [m] (linear in between) */
    double t_move_end;   /**< [s] */
    double hand_k;       /**< [N/m] */
    double hand_d;       /**< [N s/m] */
} ph15sim_force;

/** Everything the plant needs. Filled by sim/engine.py from a Scenario. */
typedef struct ph15sim_plant_config {
    double p[PH15_NP];       /**< true model parameters (payload entry = initial payload) */
    double q0[3];            /**< [rad] initial pose, at rest */
    int32_t friction;        /**< 1: b qd + fc tanh(k qd) */
    int32_t hard_stops;      /**< 1: springs outside the joint and coupling limits */
    int32_t quantize;        /**< 1: round q_meas to the joint resolution */
    int32_t integrator;      /**< PH15SIM_RK4 or PH15SIM_DOPRI5 */
    int32_t substeps;        /**< RK4 steps per advance (>= 1) */
    int32_t max_steps;       /**< DOPRI5: max steps per advance (<= 0: 100000) */
    uint64_t seed;           /**< sensor noise PRNG seed */
    double friction_viscous[3]; /**< b [N m s/rad] */
    double friction_coulomb[3]; /**< fc [N m] */
    double friction_tanh_gain;  /**< k [s/rad] */
    double joint_lower[3];      /**< [rad] */
    double joint_upper[3];      /**< [rad] */
    double coupling_lower;      /**< lower bound of q3 - q2 [rad] */
    double coupling_upper;      /**< upper bound of q3 - q2 [rad] */
    double stop_k;              /**< hard-stop stiffness [N m/rad] */
    double stop_d;              /**< hard-stop damping [N m s/rad] */
    double noise_std[3];        /**< [rad] Gaussian noise on q_meas */
    double resolution[3];       /**< [rad] encoder resolution (quantisation step) */
    double rtol;                /**< DOPRI5 relative tolerance (> 0) */
    double atol;                /**< DOPRI5 absolute tolerance (> 0) */
    ph15sim_force force;
} ph15sim_plant_config;

/** Plant state (POD, caller-owned). */
typedef struct ph15sim_plant {
    ph15sim_plant_config cfg;
    double p[PH15_NP];   /**< current p (payload updated by events) */
    double pi[PH15_NPI]; /**< lumped parameters of p */
    double q[3];         /**< [rad] */
    double qd[3];        /**< [rad/s] */
    double h_next;       /**< DOPRI5: proposed step for the next advance (0: none yet) */
    double err_old;      /**< DOPRI5: previous accepted error norm (PI control) */
    uint64_t rng[4];     /**< xoshiro256** state */
    double spare;        /**< Box-Muller: second normal of the last pair */
    int32_t have_spare;
    uint32_t magic;
    uint64_t n_evals;    /**< derivative evaluations */
    uint64_t n_steps;    /**< accepted integrator steps */
    uint64_t n_rejected; /**< rejected DOPRI5 steps */
} ph15sim_plant;

/** Timed events, sorted by tick (ties keep their order). Tick of an event at time t:
 *  the first k with k dt >= t (computed by the caller). */
typedef struct ph15sim_events {
    int32_t n_payload;
    int32_t n_modes;
    const int32_t *payload_tick;
    const double *payload_mass; /**< [kg] tip mass from that tick on */
    const int32_t *mode_tick;
    const int32_t *mode;        /**< PH15_NDOB_* requested (ph15_set_mode) */
} ph15sim_events;

/** Caller-provided log arrays, n_ticks rows; vectors are row-major [n_ticks][3].
 *  Any pointer may be NULL (that field is not logged). */
typedef struct ph15sim_log {
    double *t;        /**< [s] tick time k dt */
    double *q_true;   /**< plant q at the tick */
    double *qd_true;  /**< plant qd at the tick */
    double *x_true;   /**< tip x(q) with the plant's p */
    double *xd_true;  /**< tip velocity J qd */
    double *q_meas;   /**< what the controller received */
    double *x_d;      /**< out.x_d */
    double *xd_d;     /**< out.xd_d */
    double *tau;      /**< out.tau (applied over the next period) */
    double *tau_imp;  /**< out.tau_imp */
    double *tau_ndob; /**< out.tau_ndob */
    double *tau_comp; /**< out.tau_comp */
    double *f_hat;    /**< out.f_hat */
    double *f_ext;    /**< external tip force at (t_k, x, xd) */
    double *payload;  /**< [kg] plant tip mass at the tick */
    int32_t *status;  /**< ph15_step return value */
    uint32_t *flags;  /**< out.flags */
    int32_t *ndob_mode; /**< out.ndob_mode */
    int32_t *fault;   /**< out.fault */
} ph15sim_log;

/** What a run did. */
typedef struct ph15sim_run_info {
    int32_t ticks_done;        /**< rows written */
    int32_t controller_status; /**< the failing ph15 call's status (0 if none) */
    uint64_t n_evals;
    uint64_t n_steps;
    uint64_t n_rejected;
    const char *error_field;   /**< ph15_init failure: the config field (or "") */
    const char *error_reason;
} ph15sim_run_info;

uint32_t ph15sim_abi_version(void);
size_t ph15sim_sizeof_plant(void);
size_t ph15sim_sizeof_plant_config(void);
size_t ph15sim_sizeof_log(void);
size_t ph15sim_sizeof_events(void);
size_t ph15sim_sizeof_run_info(void);
/** sizeof(ph15_config) as this library was compiled (the Python mirror must agree). */
size_t ph15sim_sizeof_ph15_config(void);

/** Validate cfg and start the plant at (q0, 0); seeds the PRNG; resets the counters. */
int ph15sim_plant_init(ph15sim_plant *s, const ph15sim_plant_config *cfg);
/** Set the tip payload mass [kg] (>= 0, finite) and rebuild pi. */
int ph15sim_plant_set_payload(ph15sim_plant *s, double mass);
/** Overwrite the state (tests). */
int ph15sim_plant_set_state(ph15sim_plant *s, const double q[3], const double qd[3]);
int ph15sim_plant_get_state(const ph15sim_plant *s, double q[3], double qd[3]);
/** Sensor reading (draws noise: call once per sample). */
int ph15sim_plant_measure(ph15sim_plant *s, double q_meas[3]);
/** Tip position and velocity of the current state. */
int ph15sim_plant_tip(const ph15sim_plant *s, double x[3], double xd[3]);
/** External tip force at time t and the current state. */
int ph15sim_plant_force(const ph15sim_plant *s, double t, double f[3]);
/** Kinetic energy 0.5 qd^T M(q) qd of the current state [J]. */
int ph15sim_plant_kinetic(const ph15sim_plant *s, double *T);
/** State derivative d(q, qd)/dt at (t, y) with torque tau (counts as an evaluation). */
int ph15sim_plant_deriv(ph15sim_plant *s, double t, const double tau[3], const double y[6],
                        double ydot[6]);
/** Advance the state from t0 to t0 + dt with the torque tau held constant. */
int ph15sim_plant_advance(ph15sim_plant *s, double t0, double dt, const double tau[3]);
/** Counters: out[0] evaluations, out[1] accepted steps, out[2] rejected steps. */
int ph15sim_plant_counts(const ph15sim_plant *s, uint64_t out[3]);

/** The whole closed loop in C (sequence in the header comment). cc is the controller's
 *  configuration (ph15_init'ed here); host_qd = 1 passes the true qd with qd_valid = 1.
 *  Returns PH15SIM_OK or the first error (info->ticks_done rows are valid). */
int ph15sim_run(const ph15sim_plant_config *pc, const ph15_config *cc,
                const ph15sim_events *ev, int32_t n_ticks, double dt, int32_t host_qd,
                const ph15sim_log *log, ph15sim_run_info *info);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* PH15SIM_H */
