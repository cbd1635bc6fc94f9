/*
 * ph15_info.c - versions, struct sizes for FFI loaders, and names for logs.
 */
#include "ph15_internal.h"

uint32_t ph15_abi_version(void) { return PH15_ABI_VERSION; }

const char *ph15_version_string(void) {
#ifdef PH15_USE_FLOAT
    return "0.1.0 (float)";
#else
    return "0.1.0 (double)";
#endif
}

size_t ph15_sizeof_real(void) { return sizeof(ph15_real); }
size_t ph15_sizeof_config(void) { return sizeof(ph15_config); }
size_t ph15_sizeof_input(void) { return sizeof(ph15_input); }
size_t ph15_sizeof_output(void) { return sizeof(ph15_output); }
size_t ph15_sizeof_params(void) { return sizeof(ph15_params); }
size_t ph15_sizeof_state(void) { return sizeof(ph15_state); }
size_t ph15_sizeof_controller(void) { return sizeof(ph15_controller); }

const char *ph15_cause_name(int32_t cause) {
    static const char *const names[PH15_CAUSE_COUNT] = {
        "none",           "q_nonfinite",  "q_range",        "qd_nonfinite", "qd_range",
        "ref_nonfinite",  "ref_range",    "dt",             "stale",        "reordered",
        "encoder_jump",   "encoder_frozen", "numeric",      "device"};
    if (cause < 0 || cause >= PH15_CAUSE_COUNT) {
        return "unknown";
    }
    return names[cause];
}

const char *ph15_status_name(int32_t status) {
    switch (status) {
    case PH15_OK:
        return "PH15_OK";
    case PH15_REJECTED:
        return "PH15_REJECTED";
    case PH15_FAULTED:
        return "PH15_FAULTED";
    case PH15_ERR_NULL:
        return "PH15_ERR_NULL";
    case PH15_ERR_CONFIG:
        return "PH15_ERR_CONFIG";
    case PH15_ERR_STATE:
        return "PH15_ERR_STATE";
    case PH15_ERR_ARG:
        return "PH15_ERR_ARG";
    default:
        return "unknown";
    }
}
