/*
 * cost_cal.S - calibration loops and empty callees of the cost image (cost_main.c).
 *
 * Written in assembly so that the number of instructions each executes is fixed by this
 * file, not by the compiler; firmware/cost_qemu.py reads it back from the linked image's
 * disassembly (arm-none-eabi-objdump -d) rather than trusting these comments:
 *   cost_loop2(n)  n iterations of 2 instructions (subs, bne), then bx lr
 *   cost_loop5(n)  n iterations of 5 instructions (3 x adds, subs, bne), then bx lr
 *   cost_null_step, cost_null_trig, cost_null_dyn  return 0 (movs, bx lr): the empty
 *                  callees that stand in for ph15_step, the trig floor and the dynamics
 *                  call in the same timed harness (cost_main.c declares their C types)
 */
    .syntax unified
    .thumb
    .text

    .global cost_loop2
    .type cost_loop2, %function
    .thumb_func
cost_loop2:
1:  subs r0, r0, #1
    bne 1b
    bx lr
    .size cost_loop2, . - cost_loop2

    .global cost_loop5
    .type cost_loop5, %function
    .thumb_func
cost_loop5:
1:  adds r1, r1, #1
    adds r2, r2, #1
    adds r3, r3, #1
    subs r0, r0, #1
    bne 1b
    bx lr
    .size cost_loop5, . - cost_loop5

    .global cost_null_step
    .type cost_null_step, %function
    .thumb_func
cost_null_step:
    movs r0, #0
    bx lr
    .size cost_null_step, . - cost_null_step

    .global cost_null_trig
    .type cost_null_trig, %function
    .thumb_func
cost_null_trig:
    movs r0, #0
    bx lr
    .size cost_null_trig, . - cost_null_trig

    .global cost_null_dyn
    .type cost_null_dyn, %function
    .thumb_func
cost_null_dyn:
    movs r0, #0
    bx lr
    .size cost_null_dyn, . - cost_null_dyn
