/*
 * baremetal_isr.c - the ph15 controller on a bare Cortex-M: a SysTick interrupt at 1 kHz
 * calls ph15_step(); main() configures, initialises, resets and then sleeps.
 *
 * No vendor headers: the few core registers used (SysTick, SCB CPACR / SHPR3) are
 * defined below with their CMSIS names and Armv7-M ARM addresses. The board I/O is three
 * hooks, board_read_encoders(), board_write_torques() and board_device_ok(), which this
 * file defines weakly as a motionless fake (tool at rest at q = (0.1, 0.3, 0.4) rad, away
 * from the home pose) so that the example links and runs anywhere; a board support file
 * overrides them. The controller holds the tip where it is at reset (x_d = x(q_reset)
 * through the input reference): a surgical holder must not move when switched on.
 *
 * Build: `make -C firmware` (Cortex-M4F float build and Cortex-M7 double build, linked
 * with examples/cortexm.ld; this image is also the footprint measured by size_report.py).
 * With -DPH15_EXAMPLE_QEMU the image stops itself after PH15_EXAMPLE_TICKS ticks through
 * Arm semihosting (firmware/tests/test_firmware.py runs it under qemu-system-arm).
 *
 * Timing: SysTick counts the core clock (SYSTICK_CLOCK_HZ, 25 MHz on MPS2; set yours),
 * reloading every 1 ms, so dt is the nominal period; a board whose encoder interface
 * timestamps its samples should pass the measured interval instead (ph15 rejects dt
 * outside [dt_min, dt_max]). An overrun (step longer than one period) is counted through
 * SysTick's COUNTFLAG, but NOT reported to the controller: the sample after it is taken
 * late and still labelled dt = 1 ms (SysTick's pending bit merges the missed wraps), so
 * the velocity filter overestimates that cycle (an audit measured +48 % after a 3-period
 * stall). A product should time its samples with a free-running counter (DWT CYCCNT or a
 * second timer) and pass the measured dt, or treat any overrun as a fault; and a step
 * longer than the period on every tick starves main() (SysTick tail-chains). The FPU is enabled in Reset_Handler before any floating-point
 * instruction; exception entry stacks the FP context lazily (FPCCR reset value), so the
 * ISR may use the FPU freely.
 */
#include <stdint.h>
#include <string.h>

#include "ph15/ph15.h"

/* ---- core registers (Armv7-M Architecture Reference Manual, B3.2 / B3.3) ------------ */
#define PH15_REG(addr) (*(volatile uint32_t *)(addr))
#define SysTick_CTRL PH15_REG(0xE000E010u) /* SYST_CSR */
#define SysTick_LOAD PH15_REG(0xE000E014u) /* SYST_RVR */
#define SysTick_VAL PH15_REG(0xE000E018u)  /* SYST_CVR */
#define SCB_SHPR3 PH15_REG(0xE000ED20u) /* priorities of PendSV [23:16] and SysTick [31:24] */
#define SCB_CPACR PH15_REG(0xE000ED88u)
#define SysTick_CTRL_ENABLE (1u << 0)
#define SysTick_CTRL_TICKINT (1u << 1)
#define SysTick_CTRL_CLKSOURCE (1u << 2) /* 1: processor clock */
#define SysTick_CTRL_COUNTFLAG (1u << 16)

#ifndef SYSTICK_CLOCK_HZ
#define SYSTICK_CLOCK_HZ 25000000u /* MPS2 FPGA images: 25 MHz */
#endif
#define SERVO_HZ 1000u
#define PH15_R0 ((ph15_real)0)

/* ---- board hooks (weak fakes: a tool at rest at the home pose) ---------------------- */
__attribute__((weak)) void board_read_encoders(ph15_real q[3]) {
    q[0] = (ph15_real)0.1f;
    q[1] = (ph15_real)0.3f;
    q[2] = (ph15_real)0.4f;
}
__attribute__((weak)) void board_write_torques(const ph15_real tau[3]) { (void)tau; }
__attribute__((weak)) int board_device_ok(void) { return 1; }

/* ---- the controller: caller-owned, static (no heap anywhere) ------------------------ */
static ph15_controller g_ctl;
static ph15_input g_in;
static ph15_output g_out;
static volatile uint32_t g_ticks;
static volatile uint32_t g_overruns;
static volatile uint32_t g_faults;
static volatile uint32_t g_not_ok; /* steps that did not return PH15_OK */
static volatile int32_t g_last_status;
static volatile uint32_t g_max_busy; /* longest ISR, in SysTick counts (core clock cycles) */
#ifdef PH15_EXAMPLE_QEMU
static volatile uint32_t g_max_ref_err_nm; /* max |x_d - x| over the run [nm] */
#endif
/* the configuration and its error report are needed only by main's set-up, but on the
 * stack they are main's frame for ever, under every ISR (1.3 KiB in the double build):
 * static, so the main stack fits cortexm.ld's reserve (firmware/size_report.py checks) */
static ph15_config g_cfg;
static ph15_config_error g_err;

void SysTick_Handler(void);
void SysTick_Handler(void) {
    ph15_status st;
    (void)SysTick_CTRL;   /* read clears COUNTFLAG: the wrap that raised this interrupt */
    g_in.sample_id += 1u; /* one new encoder sample per tick */
    board_read_encoders(g_in.q);
    g_in.device_ok = board_device_ok();
    st = ph15_step(&g_ctl, &g_in, &g_out);
    board_write_torques(g_out.tau); /* finite and limited in every status */
    if (st == PH15_FAULTED) {
        g_faults += 1u; /* out.fault says why; ph15_reset() is the explicit recovery */
    }
    if (st != PH15_OK) {
        g_not_ok += 1u;
    }
    g_last_status = (int32_t)st;
    g_ticks += 1u;
#ifdef PH15_EXAMPLE_QEMU
    {
        int i;
        for (i = 0; i < 3; ++i) {
            const ph15_real e = g_out.x_d[i] - g_out.x[i];
            const float nm = 1e9f * (float)(e < PH15_R0 ? -e : e);
            const uint32_t v = nm < 4e9f ? (uint32_t)nm : 0xFFFFFFFFu;
            g_max_ref_err_nm = v > g_max_ref_err_nm ? v : g_max_ref_err_nm;
        }
    }
#endif
    if (SysTick_CTRL & SysTick_CTRL_COUNTFLAG) { /* wrapped again meanwhile: this */
        g_overruns += 1u;                         /* step took longer than 1 ms */
    } else {
        const uint32_t busy = SysTick_LOAD - SysTick_VAL; /* counts since the reload */
        g_max_busy = busy > g_max_busy ? busy : g_max_busy;
    }
}

#ifdef PH15_EXAMPLE_QEMU
#ifndef PH15_EXAMPLE_TICKS
#define PH15_EXAMPLE_TICKS 200u
#endif
/* Arm semihosting (IHI 0073): SYS_WRITE0 = 0x04, SYS_EXIT = 0x18 */
static uint32_t semihost(uint32_t op, const void *arg) {
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
static void put_str(const char *s) { (void)semihost(0x04u, s); }
static void put_u32(uint32_t v) {
    char buf[11];
    int i = 10;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u && i > 0);
    put_str(&buf[i]);
}
static void finish(int ok) {
    put_str("ticks ");
    put_u32(g_ticks);
    put_str(" status ");
    put_str(ph15_status_name(g_last_status));
    put_str(" faults ");
    put_u32(g_faults);
    put_str(" not_ok ");
    put_u32(g_not_ok);
    put_str(" overruns ");
    put_u32(g_overruns);
    put_str(" max_isr_counts ");
    put_u32(g_max_busy);
    put_str(" max_ref_err_nm ");
    put_u32(g_max_ref_err_nm);
    put_str(ok ? "\nBAREMETAL OK\n" : "\nBAREMETAL FAIL\n");
    /* ADP_Stopped_ApplicationExit (0x20026): exit status 0; RunTimeErrorUnknown: 1 */
    (void)semihost(0x18u, (const void *)(uintptr_t)(ok ? 0x20026u : 0x20023u));
}
#endif

/* noinline: nothing of main may be scheduled before Reset_Handler enables the FPU */
int main(void) __attribute__((noinline));
int main(void) {
    ph15_config *const cfg = &g_cfg;
    ph15_real q[3];

    if (!ph15_abi_compatible()) { /* a library built for another scalar type or ABI */
#ifdef PH15_EXAMPLE_QEMU
        put_str("ph15 library mismatch\n");
        finish(0);
#endif
        for (;;) {
        }
    }
    ph15_config_default(cfg); /* Table I simulation column, law V2, NDOB online */
    /* hold the tip where it is at reset: x_d from the input, set below to x(q_reset) (a
     * SETPOINT reference would ramp the tip to cfg.setpoint, the home pose for 0) */
    cfg->reference = PH15_REF_INPUT;
    cfg->use_host_qd = 0; /* encoders only: the runtime filters the backward difference */
    if (ph15_init(&g_ctl, cfg, &g_err) != PH15_OK) {
#ifdef PH15_EXAMPLE_QEMU
        put_str("config rejected: ");
        put_str(g_err.field);
        finish(0);
#endif
        for (;;) {
        }
    }
    board_read_encoders(q);
    (void)ph15_reset(&g_ctl, q, 0u);
    memset(&g_in, 0, sizeof g_in);
    g_in.device_ok = 1;
    g_in.dt = (ph15_real)(1.0f / (float)SERVO_HZ);
    memcpy(g_in.x_d, g_ctl.state.x_start, sizeof g_in.x_d); /* x(q) at the reset; at rest */

    SCB_SHPR3 = (SCB_SHPR3 & 0x00FFFFFFu) | (0x00u << 24); /* SysTick: highest priority */
    SysTick_LOAD = SYSTICK_CLOCK_HZ / SERVO_HZ - 1u;
    SysTick_VAL = 0u;
    SysTick_CTRL = SysTick_CTRL_CLKSOURCE | SysTick_CTRL_TICKINT | SysTick_CTRL_ENABLE;

    for (;;) {
        __asm__ volatile("wfi");
#ifdef PH15_EXAMPLE_QEMU
        if (g_ticks >= PH15_EXAMPLE_TICKS) {
            SysTick_CTRL = 0u;
            finish(g_last_status == PH15_OK && g_faults == 0u && g_not_ok == 0u);
        }
#endif
    }
}

/* ---- startup: vector table and reset handler (no crt0, no vendor startup file) ------ */
extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
void Reset_Handler(void);
void Default_Handler(void);

/* HardFault and every unexpected exception: the last PWM torque must not stay on while the
 * core halts here (nothing calls ph15_step any more): zero it first. A product also arms
 * its MCU's independent watchdog (fed from SysTick_Handler), which catches a core that
 * stops without an exception; the MPS2 model used here has none set up (fault table row 7). */
void Default_Handler(void) {
    const ph15_real zero[3] = {PH15_R0, PH15_R0, PH15_R0};
    board_write_torques(zero);
    for (;;) {
    }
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
    SCB_CPACR |= (0xFu << 20); /* CP10, CP11: full access (FPU on) */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    (void)main();
    for (;;) {
    }
}

typedef void (*ph15_vector)(void);
/* Armv7-M vector table: initial MSP, then the 15 system exceptions (B1.5.2) */
__attribute__((section(".isr_vector"), used)) static const ph15_vector g_vectors[16] = {
    (ph15_vector)(uintptr_t)&_estack, /* 0: initial main stack pointer */
    Reset_Handler,                    /* 1 */
    Default_Handler,                  /* 2: NMI */
    Default_Handler,                  /* 3: HardFault */
    Default_Handler,                  /* 4: MemManage */
    Default_Handler,                  /* 5: BusFault */
    Default_Handler,                  /* 6: UsageFault */
    0,
    0,
    0,
    0,
    Default_Handler, /* 11: SVCall */
    Default_Handler, /* 12: DebugMonitor */
    0,
    Default_Handler, /* 14: PendSV */
    SysTick_Handler, /* 15: SysTick */
};
