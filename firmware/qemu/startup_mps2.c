/*
 * startup_mps2.c - vector table, reset handler and Arm semihosting calls for the QEMU
 * replay image (qemu-system-arm -M mps2-an386 -cpu cortex-m4 -semihosting), linked with
 * examples/cortexm.ld (the MPS2 memory map). No crt0 and no newlib stdio: output goes
 * through SYS_WRITE0 and the run ends with SYS_EXIT, so the image needs nothing of libc
 * beyond what the runtime itself references (memset, memcpy).
 */
#include <stdint.h>

#include "semihost.h"

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
int main(void);
void Reset_Handler(void);
void Fault_Handler(void);

static uint32_t semihost_call(uint32_t op, const void *arg) {
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write0(const char *s) { (void)semihost_call(0x04u, s); }

void semihost_exit(int ok) {
    /* ADP_Stopped_ApplicationExit -> QEMU exit status 0; RunTimeErrorUnknown -> 1 */
    (void)semihost_call(0x18u, (const void *)(uintptr_t)(ok ? 0x20026u : 0x20023u));
    for (;;) {
    }
}

void Fault_Handler(void) {
    semihost_write0("FAULT: processor exception\n");
    semihost_exit(0);
}

void Reset_Handler(void) {
    volatile uint32_t *src = &_sidata;
    volatile uint32_t *dst = &_sdata;
    while (dst < &_edata) {
        *dst++ = *src++;
    }
    for (dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0u;
    }
    SCB_CPACR |= (0xFu << 20); /* FPU: CP10/CP11 full access, before any FP instruction */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    semihost_exit(main() == 0);
}

typedef void (*vector)(void);
__attribute__((section(".isr_vector"), used)) static const vector g_vectors[16] = {
    (vector)(uintptr_t)&_estack, Reset_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler,               Fault_Handler, Fault_Handler, 0,
    0,                           0,             0,             Fault_Handler,
    Fault_Handler,               0,             Fault_Handler, Fault_Handler,
};
