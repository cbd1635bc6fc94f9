/* Built with PH15_USE_FLOAT but linked against the DOUBLE runtime (adapters/CMakeLists.txt):
 * the two libraries export the same names, so this links; ph15_sl_init must notice that
 * the structs it was compiled for are not the library's and refuse (PH15_ERR_CONFIG)
 * before touching them, instead of the stack corruption that followed otherwise. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "ph15_sl.h"

static void test_mismatched_library_is_refused(void **unused) {
    static ph15_config cfg; /* float layout; never handed to the double library */
    static ph15_params params;
    (void)unused;
    assert_true(ph15_sizeof_real() != sizeof(ph15_real)); /* the premise: a mismatch */
    memset(&params, 0x5a, sizeof params);
    assert_int_equal(ph15_sl_init(&cfg, &params), PH15_ERR_CONFIG);
    {
        static const ph15_params zero;
        assert_memory_equal(&params, &zero, sizeof params); /* left unusable */
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mismatched_library_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
