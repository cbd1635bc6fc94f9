/*
 * ph15_gen_params.h: layout of the parameter vectors p and pi.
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

#ifndef PH15_GEN_PARAMS_H
#define PH15_GEN_PARAMS_H

/* p: model parameters (derive/layout.py). SI units; body inertia about the body's
 * centre of mass in home-pose paper axes (full tensor entries); COM offsets from the
 * body's pivot at the home pose. */
#define PH15_NP 49
#define PH15_P_GRAVITY       0  /* [m/s^2] */
#define PH15_P_L1            1  /* [m] */
#define PH15_P_L2            2  /* [m] */
#define PH15_P_L3            3  /* [m] */
#define PH15_P_TURRET_IYY    4  /* [kg m^2] */
#define PH15_P_PAYLOAD_MASS  5  /* [kg] */
#define PH15_P_ROTOR_1       6  /* [kg m^2] */
#define PH15_P_ROTOR_2       7  /* [kg m^2] */
#define PH15_P_ROTOR_3       8  /* [kg m^2] */
#define PH15_P_BE_M          9  /* [kg] */
#define PH15_P_BE_RX        10  /* [m] */
#define PH15_P_BE_RY        11  /* [m] */
#define PH15_P_BE_RZ        12  /* [m] */
#define PH15_P_BE_IXX       13  /* [kg m^2] */
#define PH15_P_BE_IYY       14  /* [kg m^2] */
#define PH15_P_BE_IZZ       15  /* [kg m^2] */
#define PH15_P_BE_IXY       16  /* [kg m^2] */
#define PH15_P_BE_IXZ       17  /* [kg m^2] */
#define PH15_P_BE_IYZ       18  /* [kg m^2] */
#define PH15_P_DF_M         19  /* [kg] */
#define PH15_P_DF_RX        20  /* [m] */
#define PH15_P_DF_RY        21  /* [m] */
#define PH15_P_DF_RZ        22  /* [m] */
#define PH15_P_DF_IXX       23  /* [kg m^2] */
#define PH15_P_DF_IYY       24  /* [kg m^2] */
#define PH15_P_DF_IZZ       25  /* [kg m^2] */
#define PH15_P_DF_IXY       26  /* [kg m^2] */
#define PH15_P_DF_IXZ       27  /* [kg m^2] */
#define PH15_P_DF_IYZ       28  /* [kg m^2] */
#define PH15_P_A_M          29  /* [kg] */
#define PH15_P_A_RX         30  /* [m] */
#define PH15_P_A_RY         31  /* [m] */
#define PH15_P_A_RZ         32  /* [m] */
#define PH15_P_A_IXX        33  /* [kg m^2] */
#define PH15_P_A_IYY        34  /* [kg m^2] */
#define PH15_P_A_IZZ        35  /* [kg m^2] */
#define PH15_P_A_IXY        36  /* [kg m^2] */
#define PH15_P_A_IXZ        37  /* [kg m^2] */
#define PH15_P_A_IYZ        38  /* [kg m^2] */
#define PH15_P_C_M          39  /* [kg] */
#define PH15_P_C_RX         40  /* [m] */
#define PH15_P_C_RY         41  /* [m] */
#define PH15_P_C_RZ         42  /* [m] */
#define PH15_P_C_IXX        43  /* [kg m^2] */
#define PH15_P_C_IYY        44  /* [kg m^2] */
#define PH15_P_C_IZZ        45  /* [kg m^2] */
#define PH15_P_C_IXY        46  /* [kg m^2] */
#define PH15_P_C_IXZ        47  /* [kg m^2] */
#define PH15_P_C_IYZ        48  /* [kg m^2] */

/* pi: lumped parameters, pi = *_lump(p) (derive/lumped.py). Name = the entry and
 * trigonometric monomial it multiplies first (s2c2 = sin(q2) cos(q2)). */
#define PH15_NPI 22
#define PH15_PI_L1        0
#define PH15_PI_L2        1
#define PH15_PI_M11_S2S3  2
#define PH15_PI_M11_S2C2  3
#define PH15_PI_M11_S3C2  4
#define PH15_PI_M11_S3C3  5
#define PH15_PI_M11_C2C2  6
#define PH15_PI_M11_C2C3  7
#define PH15_PI_M11_C3C3  8
#define PH15_PI_M11_1     9
#define PH15_PI_M12_S2   10
#define PH15_PI_M12_C2   11
#define PH15_PI_M13_S3   12
#define PH15_PI_M13_C3   13
#define PH15_PI_M22_1    14
#define PH15_PI_M23_S2S3 15
#define PH15_PI_M23_S2C3 16
#define PH15_PI_M33_1    17
#define PH15_PI_G2_S2    18
#define PH15_PI_G2_C2    19
#define PH15_PI_G3_S3    20
#define PH15_PI_G3_C3    21

/* Parameter sets of params/phantom_premium_1_5a.toml as initialiser lists
 * (no payload, no rotor inertia): double and float (f-suffixed) literals. */
#define PH15_P_SET_CAVUSOGLU2002 { 9.81, 0.215, 0.17, 0.0325, 0.001187, 0.0, 0.0, 0.0, 0.0, 0.2359, 0.0, 0.0, -0.0368, 0.000789534784, 0.0006865347839999999, 5.91e-05, 0.0, 0.0, 0.0, 0.1906, 0.0, 0.0527, 0.0, 0.00018164852600000014, 6.29e-05, 9.52485260000001e-05, 0.0, 0.0, 0.0, 0.0202, 0.0, -0.085, 0.0, 4.864e-05, 1.843e-07, 4.864e-05, 0.0, 0.0, 0.0, 0.0249, 0.0, 0.0, 0.1075, 9.59e-05, 9.59e-05, 5.1e-07, 0.0, 0.0, 0.0 }
#define PH15_P_SET_CAVUSOGLU2002_F { 9.81f, 0.215f, 0.17f, 0.0325f, 0.001187f, 0.0f, 0.0f, 0.0f, 0.0f, 0.2359f, 0.0f, 0.0f, -0.0368f, 0.000789534784f, 0.0006865347839999999f, 5.91e-05f, 0.0f, 0.0f, 0.0f, 0.1906f, 0.0f, 0.0527f, 0.0f, 0.00018164852600000014f, 6.29e-05f, 9.52485260000001e-05f, 0.0f, 0.0f, 0.0f, 0.0202f, 0.0f, -0.085f, 0.0f, 4.864e-05f, 1.843e-07f, 4.864e-05f, 0.0f, 0.0f, 0.0f, 0.0249f, 0.0f, 0.0f, 0.1075f, 9.59e-05f, 9.59e-05f, 5.1e-07f, 0.0f, 0.0f, 0.0f }
#define PH15_P_SET_MAHI_CAD { 9.80665, 0.20955, 0.169545, 0.03175, 0.00104913668681228, 0.0, 0.0, 0.0, 0.0, 0.26784, -0.0023242, -6.28e-05, -0.0351888, 0.00082222, 0.00091667, 0.0001133, 4.8e-07, -2.296e-05, -4.1e-07, 0.21542, -0.0040287, 0.0515354, 0.00060903, 0.00015823, 0.0001214, 0.00026133, 7.45e-06, 3.23e-06, -3.2e-07, 0.02622, 0.0, -0.0523789, 2.423e-05, 6.004e-05, 5.7e-07, 6.029e-05, 0.0, 0.0, 0.0, 0.026146, 0.0, 0.0, 0.1047774, 0.00013138, 0.00013177, 8.9e-07, 0.0, 0.0, 0.0 }
#define PH15_P_SET_MAHI_CAD_F { 9.80665f, 0.20955f, 0.169545f, 0.03175f, 0.00104913668681228f, 0.0f, 0.0f, 0.0f, 0.0f, 0.26784f, -0.0023242f, -6.28e-05f, -0.0351888f, 0.00082222f, 0.00091667f, 0.0001133f, 4.8e-07f, -2.296e-05f, -4.1e-07f, 0.21542f, -0.0040287f, 0.0515354f, 0.00060903f, 0.00015823f, 0.0001214f, 0.00026133f, 7.45e-06f, 3.23e-06f, -3.2e-07f, 0.02622f, 0.0f, -0.0523789f, 2.423e-05f, 6.004e-05f, 5.7e-07f, 6.029e-05f, 0.0f, 0.0f, 0.0f, 0.026146f, 0.0f, 0.0f, 0.1047774f, 0.00013138f, 0.00013177f, 8.9e-07f, 0.0f, 0.0f, 0.0f }

#endif /* PH15_GEN_PARAMS_H */
