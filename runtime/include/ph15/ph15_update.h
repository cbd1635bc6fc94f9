/*
 * ph15_update.h - concurrent parameter update: a non-RT thread publishes a new
 * configuration, the RT (servo) thread takes it at a cycle boundary without ever blocking.
 * reliability.md table (b) row 21: "TSan clean; RT side never blocks (try-lock or lock-free
 * double buffer); no torn parameter sets (version counter)".
 *
 * Mechanism: a lock-free triple buffer of ph15_params inside a caller-owned mailbox (no
 * heap, no globals). Slot ownership moves by atomic exchange of one 32-bit index:
 *   - the writer owns the BACK slot: ph15_update_publish() validates the config and derives
 *     the parameters into it (ph15_init's own code, including the expensive lumping, so the
 *     RT side never lumps), stamps it with the next version and exchanges it with the
 *     SHARED slot (release: the slot's contents are visible before its index);
 *   - the reader owns the FRONT slot: ph15_update_apply() exchanges it with the shared one
 *     only when that holds a set it has not taken yet (acquire), then copies it into the
 *     controller (one memcpy of ph15_params: constant time, no loop over anything variable,
 *     no lock, no wait, no system call).
 * The writer can therefore never write the slot the reader is reading: a torn set is
 * impossible by construction, and every set carries the version it was published with.
 * Several publications between two applies: the reader takes the newest; the intermediate
 * ones are dropped (their versions are skipped: the version_out sequence is strictly
 * increasing but not necessarily contiguous).
 *
 * Thread roles (the caller's contract; misuse is detected where that is cheap):
 *   - EXACTLY ONE WRITER thread calls ph15_update_publish() (a second concurrent publisher
 *     gets PH15_ERR_STATE and publishes nothing; serialise your non-RT sources, e.g. a GUI
 *     and a ROS parameter callback, behind one writer);
 *   - EXACTLY ONE READER, the RT thread that steps the controller, calls
 *     ph15_update_apply() between two ph15_step() calls (a "cycle boundary"): the controller
 *     itself is never shared between threads (ph15.h);
 *   - ph15_update_init() runs before either thread uses the mailbox (e.g. before the threads
 *     are created: thread creation orders it);
 *   - ph15_update_applied_version() and ph15_update_published_version() may be called from
 *     any thread (atomic loads).
 * Ownership: the mailbox is caller-owned (static, stack of a long-lived frame, pool) and
 * must outlive both threads' use; it holds three ph15_params (about 3 x 1.5 kB in double).
 * Its fields are private: access them only through these functions.
 *
 * What apply does to the controller (one rule: the parameters are replaced, the state is
 * kept, and the few state fields whose meaning depends on the configuration are
 * re-derived so the controller continues as if it had always run the new set from this
 * instant, or the consequence is documented here):
 *   - gains, model estimate, limits (K, D, p_model, tau_max, dtau_max, walls, ...): take
 *     effect in the next ph15_step. The torque-rate limit (of the NEW set) bounds the
 *     per-cycle torque change |tau(k) - tau(k-1)| <= dtau_max dt, so a gain change is
 *     bumpless in torque (runtime/tests/test_update.c). Raising dtau_max therefore allows
 *     a larger step at once: lower it first, or change it with the gains it protects.
 *     A lowered tau_max is the cycle's limit at once, but the rate limit still governs the
 *     step: a torque above the new limit is walked down to it at dtau_max (never grows,
 *     never a step), which takes |tau| - tau_max_new over dtau_max seconds (1-2 cycles with
 *     the defaults; 50 cycles for 0.035 -> 0.01 N m at 0.5 N m/s), the rule of the thermal
 *     foldback's falling limit.
 *   - observer: z is kept; if ndob_Y changes, z and the held observer input are shifted by
 *     (Y_old - Y_new) qd (qd = the velocity used in the last cycle), which keeps the
 *     estimate tau_NDOB = z + Y qd continuous (the rule ph15_step uses to start z after a
 *     reset). ndob_Mhat and ndob_discretization only enter the factors e^{-L dt}, which
 *     are recomputed every cycle.
 *   - NDOB mode: cfg.ndob_mode is the mode at ph15_reset. If a set changes it (with
 *     respect to the set the controller ran), apply requests the new mode exactly as
 *     ph15_set_mode() does (blended over blend_time, AUTO restarts its baselines); if it is
 *     unchanged, a mode the RT side chose with ph15_set_mode() stays in force.
 *   - offline_frame: both frames are captured at every switch to OFFLINE (offline_c and
 *     offline_f), so a set that changes it while OFFLINE holds the same compensation in the
 *     other frame from the next cycle (equal at the pose of the switch; the torque-rate
 *     limit bounds the difference elsewhere).
 *   - blend in progress: its fraction is kept (the elapsed time is rescaled to the new
 *     blend_time), so the compensation does not jump; except to blend_time = 0, which
 *     means no blend: the compensation goes to its target in the next cycle (the torque
 *     rate limit bounds the step).
 *   - reference: PH15_REF_CIRCLE and PH15_REF_SETPOINT are functions of the time since
 *     reset (and of x at reset), so a new setpoint or ramp time is a step of x_d, as a
 *     set-point step of reliability.md (b) row 12: torque rate limited; set
 *     ref_smoothing_tau > 0 from the start to have it smoothed (enabling the smoothing by
 *     an update starts the filter from its stored value, x at reset). Changing the
 *     reference source mid-run is allowed and equally a step.
 *   - joint / workspace limits, dt bounds, reject counters: a sample that the new set
 *     rejects is rejected from the next cycle on (and latches by its counters): the safe
 *     reactions of ph15.h apply unchanged.
 *   - motor thermal model: the modelled absolute temperatures are kept (the motors did
 *     not cool; a new thermal_ambient_c shifts the stored rises: ph15.h T_ambient_ref);
 *     new motor or thermal parameters, and the limits they fold back to, take effect in
 *     the next ph15_step. A kept rise beyond ten times the new set's allowed rise (a set
 *     with much lower thermal limits than the motors' present temperature) is taken as
 *     corrupt: the winding restarts at the new limit (fully folded back), not at its
 *     temperature.
 *   - latched fault: the fault stays latched (only ph15_reset leaves it); the new set's
 *     fault_reaction governs the reaction from the next step, and ph15_reset uses the new
 *     set. gravity_off: applied at once to the held gravity of a HOLD reaction (also while
 *     the samples stay invalid); otherwise the next cycle recomputes it.
 *   - a controller between ph15_init and ph15_reset: the parameters are replaced; nothing
 *     else (ph15_reset derives the state from them).
 * ph15_init() on the controller replaces its parameters outside the mailbox (the recovery
 * path); the applied version stays the last one taken from the mailbox.
 *
 * Versions: uint32_t, 1 for the first publication of a mailbox, +1 per publication, 0 is
 * never used (it means "nothing taken from this mailbox yet"); after 2^32 - 1 publications
 * the counter wraps to 1. Compare versions wrap-aware: (int32_t)(a - b) > 0 means a is
 * newer. The writer learns which set the RT side runs from ph15_update_applied_version()
 * (the acknowledged version, stored by apply with release order after the copy).
 *
 * Atomics: C99 has none; this uses the GCC/Clang __atomic builtins (gcc >= 4.7, clang,
 * arm-none-eabi-gcc: LDREX/STREX on Cortex-M3/M4/M7). A toolchain without them fails at
 * compile time with an explicit #error (ph15_update.c); 32-bit atomics must be lock-free
 * (checked at compile time: on Cortex-M0/M0+ they are not, and this API is not available).
 *
 * Units: those of ph15_config (ph15.h). Scalar type: as ph15.h (PH15_USE_FLOAT).
 *
 * Use (tests: runtime/tests/test_update.c, stress_update.c; soak/soak.c --param-writer):
 *
 *   static ph15_update_mailbox mb;          // shared, caller-owned
 *   ph15_update_init(&mb);                  // before the threads start
 *   // non-RT thread (GUI, ROS parameter callback, ...):
 *   if (ph15_update_publish(&mb, &cfg, &err, &v) != PH15_OK) report(err.field, err.reason);
 *   while (ph15_update_applied_version(&mb) != v) sleep_ms(1);   // optional: wait for ack
 *   // RT thread, once per tick:
 *   (void)ph15_update_apply(&ctl, &mb, NULL);   // cycle boundary: never blocks
 *   ph15_step(&ctl, &in, &out);
 */
#ifndef PH15_PH15_UPDATE_H
#define PH15_PH15_UPDATE_H

#include <stddef.h>
#include <stdint.h>

#include "ph15.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Slots of the triple buffer: one the writer fills, one shared, one the reader runs. */
#define PH15_UPDATE_SLOTS 3

/** ph15_update_apply(): a new set was taken / nothing new (errors are the negative
 *  ph15_status codes PH15_ERR_NULL, PH15_ERR_STATE). */
#define PH15_UPDATE_TAKEN 1
#define PH15_UPDATE_NONE 0

/** One slot: derived parameters plus the version they were published with. */
typedef struct ph15_update_slot {
    ph15_params params;
    uint32_t version;
    uint32_t reserved; /**< 0 */
} ph15_update_slot;

/** The mailbox (caller-owned POD; private fields: use the functions below). */
typedef struct ph15_update_mailbox {
    ph15_update_slot slot[PH15_UPDATE_SLOTS];
    uint32_t magic;        /**< set by ph15_update_init() */
    /* shared between the threads: accessed only with __atomic builtins */
    uint32_t shared;       /**< index of the shared slot | bit 31: not yet taken */
    uint32_t applied;      /**< version the reader runs (0: none taken) */
    uint32_t published;    /**< version of the last publication (0: none) */
    uint32_t writer_busy;  /**< 1 while a publish is in progress (second-writer detection) */
    /* writer-private */
    uint32_t back;         /**< slot the writer fills */
    uint32_t next_version; /**< version of the next publication */
    uint32_t publications; /**< successful publications (wraps) */
    uint32_t rejections;   /**< configurations refused by publish (wraps) */
    /* reader-private */
    uint32_t front;        /**< slot the reader last took */
    uint32_t takes;        /**< sets taken by apply (wraps) */
    uint32_t reserved;     /**< 0 */
} ph15_update_mailbox;

/** Prepare an empty mailbox (nothing published, versions start at 1). Call before any
 *  thread uses it. PH15_ERR_NULL if mb is NULL. Not for a mailbox in use. */
ph15_status ph15_update_init(ph15_update_mailbox *mb);

/** WRITER (non-RT thread). Validate cfg and derive its parameters exactly as ph15_init()
 *  (the same checks, the same status: PH15_ERR_CONFIG with err naming the field and the
 *  reason, PH15_ERR_NULL for a NULL cfg), then publish them under the next version. On
 *  any error nothing is published and the shared slot is untouched. Never waits for the
 *  reader; never touches the slot the reader owns. version_out (may be NULL) receives the
 *  version published (unchanged on error). PH15_ERR_STATE if the mailbox is not
 *  initialised or another publish is in progress (more than one writer). Cost: one
 *  validation + one lumping (non-RT). */
ph15_status ph15_update_publish(ph15_update_mailbox *mb, const ph15_config *cfg,
                                ph15_config_error *err, uint32_t *version_out);

/** READER (the RT thread, between two steps). If a set newer than the one taken last is
 *  published, take it: copy it into c->params and re-derive the dependent state (see the
 *  rules above); return PH15_UPDATE_TAKEN. Otherwise return PH15_UPDATE_NONE and change
 *  nothing. Constant time (at most one memcpy of ph15_params and a few 3-vector updates),
 *  lock-free: no lock, no loop of its own, never waits for the writer (on LL/SC cores, ARM
 *  LDREX/STREX, the one atomic exchange retries only while the writer's own exchange
 *  interleaves with it, i.e. at most once per publication). version_out (may
 *  be NULL) receives the version the controller now runs from this mailbox (0: none yet).
 *  PH15_ERR_NULL / PH15_ERR_STATE (controller not initialised by ph15_init, mailbox not
 *  initialised or corrupt): nothing changed. */
int32_t ph15_update_apply(ph15_controller *c, ph15_update_mailbox *mb, uint32_t *version_out);

/** ph15_update_apply() for hosts that keep params and state apart (ph15_step_pure). */
int32_t ph15_update_apply_pure(ph15_params *params, ph15_state *s, ph15_update_mailbox *mb,
                               uint32_t *version_out);

/** The version the reader last took (the acknowledgement; 0: none). Any thread. */
uint32_t ph15_update_applied_version(const ph15_update_mailbox *mb);

/** The version of the last publication (0: none). Any thread. */
uint32_t ph15_update_published_version(const ph15_update_mailbox *mb);

/** sizeof(ph15_update_mailbox) in the library (for FFI loaders). */
size_t ph15_sizeof_update_mailbox(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* PH15_PH15_UPDATE_H */
