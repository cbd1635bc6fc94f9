/* semihost.h - the two Arm semihosting calls the QEMU replay uses (startup_mps2.c). */
#ifndef PH15_SEMIHOST_H
#define PH15_SEMIHOST_H
void semihost_write0(const char *s);        /* SYS_WRITE0: NUL-terminated string */
void semihost_exit(int ok) __attribute__((noreturn)); /* SYS_EXIT: status 0 if ok, else 1 */
#endif
