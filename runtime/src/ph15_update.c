/*
 * ph15_update.c - lock-free triple buffer for concurrent parameter updates
 * (reliability.md (b) row 21; the contract is in include/ph15/ph15_update.h).
 *
 * Ownership invariant: at every instant each of the three slots belongs to exactly one of
 * {writer (mb->back), shared (mb->shared & PH15_UPD_IDX), reader (mb->front)}. Only the two
 * atomic exchanges on mb->shared move a slot between owners, so neither thread can touch a
 * slot the other owns:
 *   publish: fill slot[back]; back <- exchange(shared, back | NEW)      (acq_rel)
 *   apply:   if (shared & NEW) { front <- exchange(shared, front) & IDX (acq_rel); copy }
 * Release on publish makes the slot's contents visible before its index; acquire on apply
 * makes the reader see them. The reverse direction matters as much: the writer's acquire
 * on getting a slot back orders its next writes after the reader's last read of that slot
 * (released by the reader's exchange). The NEW bit is what makes apply a no-op when
 * nothing was published since its last take (the reader hands back the slot it ran, so
 * without the bit it would take its own old set back).
 */
#include <string.h>

#include "ph15_internal.h"
#include "ph15/ph15_update.h"

/* C99 has no atomics: the mailbox needs the GCC/Clang __atomic builtins (gcc, clang,
 * arm-none-eabi-gcc). Written as #if/#else so static analysers take the compiling branch. */
#if defined(__GNUC__) || defined(__clang__)
#if defined(__GCC_ATOMIC_INT_LOCK_FREE) && (__GCC_ATOMIC_INT_LOCK_FREE != 2)
/* e.g. Cortex-M0/M0+: the "atomics" would be libatomic calls that may take a lock, and
 * the RT side could block inside one */
#error "ph15_update.c: 32-bit atomics are not always lock-free on this target: row 21's mailbox is unavailable"
#endif
#else
#error "ph15_update.c needs the GCC/Clang __atomic builtins: build it with gcc or clang, or leave it out (then swap configurations between steps with ph15_init)"
#endif

#define PH15_UPD_MAGIC 0x55504454u /* "UPDT" */
#define PH15_UPD_NEW 0x80000000u   /* shared slot holds a set the reader has not taken */
#define PH15_UPD_IDX 0x00000003u

/* The atomic accesses, in one place (the only shared fields are uint32_t). */
static uint32_t upd_exchange(uint32_t *p, uint32_t v, int order) {
    return __atomic_exchange_n(p, v, order);
}

static uint32_t upd_load(const uint32_t *p, int order) { return __atomic_load_n(p, order); }

static void upd_store(uint32_t *p, uint32_t v, int order) { __atomic_store_n(p, v, order); }

ph15_status ph15_update_init(ph15_update_mailbox *mb) {
    if (mb == NULL) {
        return PH15_ERR_NULL;
    }
    memset(mb, 0, sizeof(*mb));
    mb->front = 0u;
    mb->shared = 1u; /* without NEW: nothing to take */
    mb->back = 2u;
    mb->next_version = 1u;
    /* plain stores are fine: the caller orders init before both threads (header) */
    mb->magic = PH15_UPD_MAGIC;
    return PH15_OK;
}

ph15_status ph15_update_publish(ph15_update_mailbox *mb, const ph15_config *cfg,
                                ph15_config_error *err, uint32_t *version_out) {
    ph15_update_slot *slot;
    ph15_status st;
    uint32_t v;
    if (mb == NULL) {
        if (err != NULL) {
            err->field = "mailbox";
            err->reason = "NULL";
        }
        return PH15_ERR_NULL;
    }
    if (mb->magic != PH15_UPD_MAGIC) {
        if (err != NULL) {
            err->field = "mailbox";
            err->reason = "not initialised (ph15_update_init)";
        }
        return PH15_ERR_STATE;
    }
    /* try-lock among writers only (the reader never looks at it): a second writer thread
     * is refused instead of corrupting back/next_version; the acquire/release pair also
     * orders the writer-private fields between writers that take turns */
    if (upd_exchange(&mb->writer_busy, 1u, __ATOMIC_ACQUIRE) != 0u) {
        if (err != NULL) {
            err->field = "mailbox";
            err->reason = "another publish is in progress (exactly one writer thread)";
        }
        return PH15_ERR_STATE;
    }
    if (mb->back > 2u) { /* corrupt: never index out of the slots */
        upd_store(&mb->writer_busy, 0u, __ATOMIC_RELEASE);
        if (err != NULL) {
            err->field = "mailbox";
            err->reason = "corrupt (slot index)";
        }
        return PH15_ERR_STATE;
    }
    slot = &mb->slot[mb->back];
    /* the writer owns slot[back]: a failed derivation leaves it half written, which nobody
     * can see (it is not exchanged), so a refused config publishes nothing */
    st = ph15_params_derive(&slot->params, cfg, err);
    if (st != PH15_OK) {
        mb->rejections += 1u;
        upd_store(&mb->writer_busy, 0u, __ATOMIC_RELEASE);
        return st;
    }
    v = mb->next_version;
    slot->version = v;
    slot->reserved = 0u;
    /* published first: the reader can take (and acknowledge) v as soon as the exchange
     * below makes it visible, and another thread must never see applied_version ahead of
     * published_version (an audit's monitor thread did, 6 M times in 24 M samples) */
    upd_store(&mb->published, v, __ATOMIC_RELEASE);
    mb->back = upd_exchange(&mb->shared, mb->back | PH15_UPD_NEW, __ATOMIC_ACQ_REL) & PH15_UPD_IDX;
    mb->next_version = (v == UINT32_MAX) ? 1u : v + 1u; /* 0 means "none": skipped on wrap */
    mb->publications += 1u;
    upd_store(&mb->writer_busy, 0u, __ATOMIC_RELEASE);
    if (version_out != NULL) {
        *version_out = v;
    }
    return PH15_OK;
}

/* The state fields whose meaning depends on the configuration, re-derived for the new set
 * (rules in ph15_update.h). old: values of the set that ran until now. */
static void rederive_state(const ph15_params *params, ph15_state *s, const ph15_real Y_old[3],
                           int32_t mode_old, ph15_real blend_old) {
    const ph15_config *cfg = &params->cfg;
    int i;
    /* tau_NDOB = z + Y qd must not jump with Y: shift z and the held input u (which holds
     * -Y qd) by (Y_old - Y_new) qd of the last cycle (qd_filt: the velocity used then,
     * host or filtered; 0 before the first cycle after reset) */
    for (i = 0; i < 3; ++i) {
        const ph15_real dY = Y_old[i] - cfg->ndob_Y[i];
        if (dY < PH15_R(0.0) || dY > PH15_R(0.0)) { /* != without -Wfloat-equal: Y is finite */
            const ph15_real shift = dY * s->qd_filt[i];
            s->z[i] += shift;
            s->u_prev[i] += shift;
        }
    }
    /* a blend in progress keeps its fraction w = blend_t / blend_time */
    if (s->blend_t >= blend_old) {
        s->blend_t = cfg->blend_time; /* done stays done */
    } else {
        s->blend_t = cfg->blend_time * (s->blend_t / blend_old); /* blend_old > blend_t >= 0 */
    }
    /* the thermal model's rises are above the ambient they were taken at: a new
     * thermal_ambient_c shifts them, so the absolute temperatures are kept (the motors did
     * not cool: ph15_update.h); a rise the shift takes below 0 is the new ambient */
    if (s->thermal_magic == PH15_THERMAL_MAGIC) {
        ph15_thermal_carry(cfg, s, s->T_w, s->T_h); /* the rule ph15_reset applies */
        s->T_ambient_ref = cfg->thermal_ambient_c;
    }
    /* gravity_off: the HOLD reaction's held gravity follows at once (with invalid samples
     * it is not refreshed from the model: an audit saw the old gravity held for good) */
    if (cfg->gravity_off) {
        for (i = 0; i < 3; ++i) {
            s->g_hold[i] = PH15_R(0.0);
        }
    }
    /* ndob_mode is the mode at reset: a set that changes it requests the new mode (the
     * same request ph15_set_mode makes: blended, AUTO restarts its baselines) */
    if (cfg->ndob_mode != mode_old) {
        (void)ph15_set_mode_pure(params, s, cfg->ndob_mode);
    }
}

int32_t ph15_update_apply_pure(ph15_params *params, ph15_state *s, ph15_update_mailbox *mb,
                               uint32_t *version_out) {
    ph15_real Y_old[3];
    ph15_real blend_old;
    int32_t mode_old;
    uint32_t got;
    const ph15_update_slot *slot;
    if (params == NULL || s == NULL || mb == NULL) {
        return PH15_ERR_NULL;
    }
    if (mb->magic != PH15_UPD_MAGIC || params->magic != PH15_PARAMS_MAGIC) {
        return PH15_ERR_STATE;
    }
    /* the common case, nothing new: one relaxed load, no barrier (the exchange below
     * carries the ordering when there is something to take) */
    if ((upd_load(&mb->shared, __ATOMIC_RELAXED) & PH15_UPD_NEW) == 0u) {
        if (version_out != NULL) {
            *version_out = upd_load(&mb->applied, __ATOMIC_RELAXED); /* only we store it */
        }
        return PH15_UPDATE_NONE;
    }
    if (mb->front > 2u) {
        return PH15_ERR_STATE; /* corrupt: do not hand out an invalid index */
    }
    got = upd_exchange(&mb->shared, mb->front, __ATOMIC_ACQ_REL);
    mb->front = got & PH15_UPD_IDX;
    if (mb->front > 2u) {
        return PH15_ERR_STATE; /* corrupt shared index (memory fault): nothing copied */
    }
    slot = &mb->slot[mb->front];
    if (slot->params.magic != PH15_PARAMS_MAGIC || slot->version == 0u) {
        return PH15_ERR_STATE; /* only publish fills slots; anything else is corruption */
    }
    ph15_copy3(params->cfg.ndob_Y, Y_old);
    mode_old = params->cfg.ndob_mode;
    blend_old = params->cfg.blend_time;
    memcpy(params, &slot->params, sizeof(*params));
    if (s->magic == PH15_STATE_MAGIC) {
        rederive_state(params, s, Y_old, mode_old, blend_old);
    }
    mb->takes += 1u;
    upd_store(&mb->applied, slot->version, __ATOMIC_RELEASE);
    if (version_out != NULL) {
        *version_out = slot->version;
    }
    return PH15_UPDATE_TAKEN;
}

int32_t ph15_update_apply(ph15_controller *c, ph15_update_mailbox *mb, uint32_t *version_out) {
    if (c == NULL) {
        return PH15_ERR_NULL;
    }
    return ph15_update_apply_pure(&c->params, &c->state, mb, version_out);
}

uint32_t ph15_update_applied_version(const ph15_update_mailbox *mb) {
    return mb == NULL ? 0u : upd_load(&mb->applied, __ATOMIC_ACQUIRE);
}

uint32_t ph15_update_published_version(const ph15_update_mailbox *mb) {
    return mb == NULL ? 0u : upd_load(&mb->published, __ATOMIC_ACQUIRE);
}

size_t ph15_sizeof_update_mailbox(void) { return sizeof(ph15_update_mailbox); }
