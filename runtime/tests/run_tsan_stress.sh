#!/bin/sh
# run_tsan_stress.sh - ctest's stress_update_tsan (reliability.md (b) row 21: "TSan clean").
# Builds runtime/tests/stress_update.c together with the runtime sources and the generated
# model with clang -fsanitize=thread (every translation unit instrumented: the mailbox is
# in the library), double and float, and runs both; any ThreadSanitizer report fails
# (halt_on_error=1, exitcode=66).
#   run_tsan_stress.sh <clang or ""> <runtime dir> <generated dir> <work dir> [publications]
# Exit 77 (ctest SKIP_RETURN_CODE) with a message when clang or its TSan runtime is
# missing, or when TSan cannot start on this kernel even with ASLR disabled (setarch -R:
# TSan of clang 14 refuses some high-entropy mmap layouts, "unexpected memory mapping").
set -u
CLANG=${1:-}
RT=$2
GEN=$3
WORK=$4
NPUB=${5:-50000}

skip() { echo "SKIP stress_update_tsan: $*"; exit 77; }

if [ -z "$CLANG" ] || ! command -v "$CLANG" >/dev/null 2>&1; then
    skip "clang not found (install clang and libclang-rt-dev for ThreadSanitizer)"
fi
mkdir -p "$WORK" || exit 1
printf 'int main(void) { return 0; }\n' > "$WORK/probe.c"
if ! "$CLANG" -fsanitize=thread "$WORK/probe.c" -o "$WORK/probe" >"$WORK/probe.log" 2>&1; then
    skip "$CLANG cannot link -fsanitize=thread ($(head -c 300 "$WORK/probe.log"))"
fi

STRICT="-std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror"
TSAN="-fsanitize=thread -O1 -g -fno-omit-frame-pointer"
SRCS="$RT/src/ph15_config.c $RT/src/ph15_info.c $RT/src/ph15_laws.c $RT/src/ph15_ndob.c \
$RT/src/ph15_reference.c $RT/src/ph15_safety.c $RT/src/ph15_step.c $RT/src/ph15_update.c"
INC="-I$RT/include -I$RT/src -I$GEN"

# TSAN_OPTIONS: a report is a failure; history large enough for the long-lived slots
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 history_size=4 second_deadlock_stack=1"

run() { # run <exe>: directly; if TSan cannot map its shadow here, once more without ASLR
    "$1" --publications "$NPUB" >"$1.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ] && grep -q "unexpected memory mapping\|FATAL: ThreadSanitizer" "$1.log"; then
        echo "note: TSan could not start with ASLR on; retrying under setarch -R"
        setarch "$(uname -m)" -R "$1" --publications "$NPUB" >"$1.log" 2>&1
        rc=$?
        if [ $rc -ne 0 ] && grep -q "unexpected memory mapping\|FATAL: ThreadSanitizer" "$1.log"; then
            cat "$1.log"
            skip "ThreadSanitizer cannot start on this kernel, even with setarch -R"
        fi
    fi
    cat "$1.log"
    return $rc
}

status=0
for variant in double float; do
    exe="$WORK/stress_update_tsan_$variant"
    def=""
    gen="$GEN/ph15_gen.c"
    if [ "$variant" = float ]; then
        def="-DPH15_USE_FLOAT"
        gen="$GEN/ph15_genf.c"
    fi
    # the hand-written code with the project's strict flags, the generated model with its own
    # (as runtime/CMakeLists.txt: the generated code is not -Wconversion clean by design)
    objs=""
    for s in $SRCS "$RT/tests/stress_update.c"; do
        o="$WORK/$(basename "$s" .c)_$variant.o"
        "$CLANG" $STRICT $TSAN $def $INC -c "$s" -o "$o" || exit 1
        objs="$objs $o"
    done
    go="$WORK/model_$variant.o"
    "$CLANG" -std=c99 -Wall -Wextra -Wpedantic -Wdouble-promotion -Werror $TSAN $def $INC \
        -c "$gen" -o "$go" || exit 1
    "$CLANG" -fsanitize=thread -pthread $objs "$go" -lm -o "$exe" || exit 1
    if ! run "$exe"; then
        echo "FAIL: stress_update under ThreadSanitizer ($variant)"
        status=1
    elif grep -q "WARNING: ThreadSanitizer" "$exe.log"; then
        echo "FAIL: ThreadSanitizer report ($variant)"
        status=1
    fi
done
exit $status
