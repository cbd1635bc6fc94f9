/*
 * ph15_genf: PHANToM Premium 1.5A model, float precision.
 *
 * GENERATED - DO NOT EDIT. Regenerate with `make derive`; `make verify` checks it.
 * Generator: derive/codegen.py with casadi 3.8.2, sympy 1.14.0 (pinned in pyproject.toml).
 * Inputs (sha256):
 *   derive/codegen.py  4f8f3d70735969da
 *   derive/layout.py  8a5bc1ab0a95e2ea
 *   derive/lumped.py  ed5180ebc6f725bc
 *   derive/mechanism.py  8b98058697ec7828
 *   derive/model_code.py  7294158537e2b390
 *   derive/model_sympy.py  1cccec171d6fa845
 *   derive/params.py  67a4d6fa4635f605
 *   derive/trigf.py  d3fa489f2a0e915f
 *   params/phantom_premium_1_5a.toml  1544530ff5ed46ee
 *
 * License: MIT (see LICENSE). The kernels are emitted by CasADi's code generator,
 * whose output is not copyrighted by CasADi; CasADi runtime snippets are MIT-0.
 */
#ifndef PH15_GENF_H
#define PH15_GENF_H

#include "ph15_gen_params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef float ph15_genf_real;

int ph15_genf_lump(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_lump_checkout(void);
void ph15_genf_lump_release(int mem);
void ph15_genf_lump_incref(void);
void ph15_genf_lump_decref(void);
int ph15_genf_lump_n_in(void);
int ph15_genf_lump_n_out(void);
ph15_genf_real ph15_genf_lump_default_in(int i);
const char* ph15_genf_lump_name_in(int i);
const char* ph15_genf_lump_name_out(int i);
const int* ph15_genf_lump_sparsity_in(int i);
const int* ph15_genf_lump_sparsity_out(int i);
int ph15_genf_lump_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_lump_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_lump_SZ_ARG 1
#define ph15_genf_lump_SZ_RES 1
#define ph15_genf_lump_SZ_IW 0
#define ph15_genf_lump_SZ_W 0
int ph15_genf_dynamics(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_dynamics_checkout(void);
void ph15_genf_dynamics_release(int mem);
void ph15_genf_dynamics_incref(void);
void ph15_genf_dynamics_decref(void);
int ph15_genf_dynamics_n_in(void);
int ph15_genf_dynamics_n_out(void);
ph15_genf_real ph15_genf_dynamics_default_in(int i);
const char* ph15_genf_dynamics_name_in(int i);
const char* ph15_genf_dynamics_name_out(int i);
const int* ph15_genf_dynamics_sparsity_in(int i);
const int* ph15_genf_dynamics_sparsity_out(int i);
int ph15_genf_dynamics_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_dynamics_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_dynamics_SZ_ARG 3
#define ph15_genf_dynamics_SZ_RES 6
#define ph15_genf_dynamics_SZ_IW 0
#define ph15_genf_dynamics_SZ_W 0
int ph15_genf_dynamics_p(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_dynamics_p_checkout(void);
void ph15_genf_dynamics_p_release(int mem);
void ph15_genf_dynamics_p_incref(void);
void ph15_genf_dynamics_p_decref(void);
int ph15_genf_dynamics_p_n_in(void);
int ph15_genf_dynamics_p_n_out(void);
ph15_genf_real ph15_genf_dynamics_p_default_in(int i);
const char* ph15_genf_dynamics_p_name_in(int i);
const char* ph15_genf_dynamics_p_name_out(int i);
const int* ph15_genf_dynamics_p_sparsity_in(int i);
const int* ph15_genf_dynamics_p_sparsity_out(int i);
int ph15_genf_dynamics_p_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_dynamics_p_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_dynamics_p_SZ_ARG 3
#define ph15_genf_dynamics_p_SZ_RES 6
#define ph15_genf_dynamics_p_SZ_IW 0
#define ph15_genf_dynamics_p_SZ_W 0
int ph15_genf_fk(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_fk_checkout(void);
void ph15_genf_fk_release(int mem);
void ph15_genf_fk_incref(void);
void ph15_genf_fk_decref(void);
int ph15_genf_fk_n_in(void);
int ph15_genf_fk_n_out(void);
ph15_genf_real ph15_genf_fk_default_in(int i);
const char* ph15_genf_fk_name_in(int i);
const char* ph15_genf_fk_name_out(int i);
const int* ph15_genf_fk_sparsity_in(int i);
const int* ph15_genf_fk_sparsity_out(int i);
int ph15_genf_fk_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_fk_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_fk_SZ_ARG 2
#define ph15_genf_fk_SZ_RES 1
#define ph15_genf_fk_SZ_IW 0
#define ph15_genf_fk_SZ_W 0
int ph15_genf_jac(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_jac_checkout(void);
void ph15_genf_jac_release(int mem);
void ph15_genf_jac_incref(void);
void ph15_genf_jac_decref(void);
int ph15_genf_jac_n_in(void);
int ph15_genf_jac_n_out(void);
ph15_genf_real ph15_genf_jac_default_in(int i);
const char* ph15_genf_jac_name_in(int i);
const char* ph15_genf_jac_name_out(int i);
const int* ph15_genf_jac_sparsity_in(int i);
const int* ph15_genf_jac_sparsity_out(int i);
int ph15_genf_jac_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_jac_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_jac_SZ_ARG 2
#define ph15_genf_jac_SZ_RES 1
#define ph15_genf_jac_SZ_IW 0
#define ph15_genf_jac_SZ_W 0
int ph15_genf_jacdot(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_jacdot_checkout(void);
void ph15_genf_jacdot_release(int mem);
void ph15_genf_jacdot_incref(void);
void ph15_genf_jacdot_decref(void);
int ph15_genf_jacdot_n_in(void);
int ph15_genf_jacdot_n_out(void);
ph15_genf_real ph15_genf_jacdot_default_in(int i);
const char* ph15_genf_jacdot_name_in(int i);
const char* ph15_genf_jacdot_name_out(int i);
const int* ph15_genf_jacdot_sparsity_in(int i);
const int* ph15_genf_jacdot_sparsity_out(int i);
int ph15_genf_jacdot_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_jacdot_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_jacdot_SZ_ARG 3
#define ph15_genf_jacdot_SZ_RES 1
#define ph15_genf_jacdot_SZ_IW 0
#define ph15_genf_jacdot_SZ_W 0
int ph15_genf_mass(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_mass_checkout(void);
void ph15_genf_mass_release(int mem);
void ph15_genf_mass_incref(void);
void ph15_genf_mass_decref(void);
int ph15_genf_mass_n_in(void);
int ph15_genf_mass_n_out(void);
ph15_genf_real ph15_genf_mass_default_in(int i);
const char* ph15_genf_mass_name_in(int i);
const char* ph15_genf_mass_name_out(int i);
const int* ph15_genf_mass_sparsity_in(int i);
const int* ph15_genf_mass_sparsity_out(int i);
int ph15_genf_mass_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_mass_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_mass_SZ_ARG 2
#define ph15_genf_mass_SZ_RES 1
#define ph15_genf_mass_SZ_IW 0
#define ph15_genf_mass_SZ_W 0
int ph15_genf_coriolis(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_coriolis_checkout(void);
void ph15_genf_coriolis_release(int mem);
void ph15_genf_coriolis_incref(void);
void ph15_genf_coriolis_decref(void);
int ph15_genf_coriolis_n_in(void);
int ph15_genf_coriolis_n_out(void);
ph15_genf_real ph15_genf_coriolis_default_in(int i);
const char* ph15_genf_coriolis_name_in(int i);
const char* ph15_genf_coriolis_name_out(int i);
const int* ph15_genf_coriolis_sparsity_in(int i);
const int* ph15_genf_coriolis_sparsity_out(int i);
int ph15_genf_coriolis_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_coriolis_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_coriolis_SZ_ARG 3
#define ph15_genf_coriolis_SZ_RES 1
#define ph15_genf_coriolis_SZ_IW 0
#define ph15_genf_coriolis_SZ_W 0
int ph15_genf_gravity(const ph15_genf_real** arg, ph15_genf_real** res, int* iw, ph15_genf_real* w, int mem);
int ph15_genf_gravity_checkout(void);
void ph15_genf_gravity_release(int mem);
void ph15_genf_gravity_incref(void);
void ph15_genf_gravity_decref(void);
int ph15_genf_gravity_n_in(void);
int ph15_genf_gravity_n_out(void);
ph15_genf_real ph15_genf_gravity_default_in(int i);
const char* ph15_genf_gravity_name_in(int i);
const char* ph15_genf_gravity_name_out(int i);
const int* ph15_genf_gravity_sparsity_in(int i);
const int* ph15_genf_gravity_sparsity_out(int i);
int ph15_genf_gravity_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
int ph15_genf_gravity_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w);
#define ph15_genf_gravity_SZ_ARG 2
#define ph15_genf_gravity_SZ_RES 1
#define ph15_genf_gravity_SZ_IW 0
#define ph15_genf_gravity_SZ_W 0
void ph15_genf_casadi_version(int* major, int* minor, int* patch);
int ph15_genf_casadi_int_size(void);
int ph15_genf_casadi_real_size(void);

/** lumped parameters pi(p); call once per p.
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out pi[22]: lumped parameters (PH15_PI_* in ph15_gen_params.h) (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_lump_eval(const ph15_genf_real p[49], ph15_genf_real pi[22]);

/** fused hot path: all model terms, one sin/cos per joint.
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  qd[3]: joint velocities [rad/s]
 *  in  pi[22]: lumped parameters from *_lump(p), PH15_NPI entries
 *  out x[3]: tip position x(q) [m], paper frame, x(0) = 0 (NULL: not computed)
 *  out J[9]: Jacobian dx/dq [m/rad], row-major (NULL: not computed)
 *  out Jdot[9]: time derivative of J [m/(rad s)], row-major (NULL: not computed)
 *  out M[9]: joint-space inertia matrix [kg m^2], row-major (NULL: not computed)
 *  out S[9]: Coriolis/centrifugal matrix (Christoffel) [kg m^2/s], row-major (NULL: not computed)
 *  out g[3]: gravity torque dU/dq [N m] (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_dynamics_eval(const ph15_genf_real q[3], const ph15_genf_real qd[3], const ph15_genf_real pi[22], ph15_genf_real x[3], ph15_genf_real J[9], ph15_genf_real Jdot[9], ph15_genf_real M[9], ph15_genf_real S[9], ph15_genf_real g[3]);

/** as dynamics, from p (lumps inside; for callers whose p changes each call).
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  qd[3]: joint velocities [rad/s]
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out x[3]: tip position x(q) [m], paper frame, x(0) = 0 (NULL: not computed)
 *  out J[9]: Jacobian dx/dq [m/rad], row-major (NULL: not computed)
 *  out Jdot[9]: time derivative of J [m/(rad s)], row-major (NULL: not computed)
 *  out M[9]: joint-space inertia matrix [kg m^2], row-major (NULL: not computed)
 *  out S[9]: Coriolis/centrifugal matrix (Christoffel) [kg m^2/s], row-major (NULL: not computed)
 *  out g[3]: gravity torque dU/dq [N m] (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_dynamics_p_eval(const ph15_genf_real q[3], const ph15_genf_real qd[3], const ph15_genf_real p[49], ph15_genf_real x[3], ph15_genf_real J[9], ph15_genf_real Jdot[9], ph15_genf_real M[9], ph15_genf_real S[9], ph15_genf_real g[3]);

/** forward kinematics.
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out x[3]: tip position x(q) [m], paper frame, x(0) = 0 (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_fk_eval(const ph15_genf_real q[3], const ph15_genf_real p[49], ph15_genf_real x[3]);

/** Jacobian.
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out J[9]: Jacobian dx/dq [m/rad], row-major (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_jac_eval(const ph15_genf_real q[3], const ph15_genf_real p[49], ph15_genf_real J[9]);

/** Jacobian time derivative.
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  qd[3]: joint velocities [rad/s]
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out Jdot[9]: time derivative of J [m/(rad s)], row-major (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_jacdot_eval(const ph15_genf_real q[3], const ph15_genf_real qd[3], const ph15_genf_real p[49], ph15_genf_real Jdot[9]);

/** inertia matrix.
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out M[9]: joint-space inertia matrix [kg m^2], row-major (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_mass_eval(const ph15_genf_real q[3], const ph15_genf_real p[49], ph15_genf_real M[9]);

/** Coriolis matrix S(q, qd).
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  qd[3]: joint velocities [rad/s]
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out S[9]: Coriolis/centrifugal matrix (Christoffel) [kg m^2/s], row-major (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_coriolis_eval(const ph15_genf_real q[3], const ph15_genf_real qd[3], const ph15_genf_real p[49], ph15_genf_real S[9]);

/** gravity torque.
 *  in  q[3]: joint angles [rad] (theta3 absolute, phantom_model.md §1.1)
 *  in  p[49]: model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)
 *  out g[3]: gravity torque dU/dq [N m] (NULL: not computed)
 *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */
int ph15_genf_gravity_eval(const ph15_genf_real q[3], const ph15_genf_real p[49], ph15_genf_real g[3]);

/** sin x and cos x of the float model's own trigonometry (derive/trigf.py): below
 *  0.87 ulp for every finite float; NaN for NaN and +-Inf. No libm. */
void ph15_genf_sincos_eval(float x, float *sin_x, float *cos_x);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* PH15_GENF_H */
