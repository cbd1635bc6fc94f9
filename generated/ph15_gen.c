/*
 * ph15_gen: PHANToM Premium 1.5A model, double precision.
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
#ifdef __cplusplus
extern "C" {
#endif

/* How to prefix internal symbols */
#ifdef CASADI_CODEGEN_PREFIX
  #define CASADI_NAMESPACE_CONCAT(NS, ID) _CASADI_NAMESPACE_CONCAT(NS, ID)
  #define _CASADI_NAMESPACE_CONCAT(NS, ID) NS ## ID
  #define CASADI_PREFIX(ID) CASADI_NAMESPACE_CONCAT(CODEGEN_PREFIX, ID)
#else
  #define CASADI_PREFIX(ID) ph15_gen_ ## ID
#endif

#include <math.h>

#include "ph15_gen.h"

/* Add prefix to internal symbols */
#define casadi_f0 CASADI_PREFIX(f0)
#define casadi_f1 CASADI_PREFIX(f1)
#define casadi_f2 CASADI_PREFIX(f2)
#define casadi_f3 CASADI_PREFIX(f3)
#define casadi_f4 CASADI_PREFIX(f4)
#define casadi_f5 CASADI_PREFIX(f5)
#define casadi_f6 CASADI_PREFIX(f6)
#define casadi_f7 CASADI_PREFIX(f7)
#define casadi_f8 CASADI_PREFIX(f8)
#define casadi_s0 CASADI_PREFIX(s0)
#define casadi_s1 CASADI_PREFIX(s1)
#define casadi_s2 CASADI_PREFIX(s2)
#define casadi_s3 CASADI_PREFIX(s3)
#define casadi_sq CASADI_PREFIX(sq)

/* Symbol visibility in DLLs */
#ifndef CASADI_SYMBOL_EXPORT
  #if defined(_WIN32) || defined(__WIN32__) || defined(__CYGWIN__)
    #if defined(STATIC_LINKED)
      #define CASADI_SYMBOL_EXPORT
    #else
      #define CASADI_SYMBOL_EXPORT __declspec(dllexport)
    #endif
  #elif defined(__GNUC__) && defined(GCC_HASCLASSVISIBILITY)
    #define CASADI_SYMBOL_EXPORT __attribute__ ((visibility ("default")))
  #else
    #define CASADI_SYMBOL_EXPORT
  #endif
#endif

static ph15_gen_real casadi_sq(ph15_gen_real x) { return x*x;}

/* Configuration this file was compiled with */
CASADI_SYMBOL_EXPORT void ph15_gen_casadi_version(int* major, int* minor, int* patch) {
  *major = 3;
  *minor = 8;
  *patch = 2;
}
CASADI_SYMBOL_EXPORT int ph15_gen_casadi_int_size(void) { return (int) sizeof(int); }
CASADI_SYMBOL_EXPORT int ph15_gen_casadi_real_size(void) { return (int) sizeof(ph15_gen_real); }

static const int casadi_s0[3] = {49, 1, 1};
static const int casadi_s1[3] = {22, 1, 1};
static const int casadi_s2[3] = {3, 1, 1};
static const int casadi_s3[3] = {9, 1, 1};

/* ph15_gen_lump:(p[49])->(pi[22]) */
static int casadi_f0(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  ph15_gen_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  ph15_gen_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34;
  a00=arg[0][1];
  if (res[0]!=0) res[0][0]=a00;
  a01=arg[0][2];
  if (res[0]!=0) res[0][1]=a01;
  a02=-2.;
  a03=arg[0][39];
  a04=(a02*a03);
  a05=arg[0][41];
  a04=(a04*a05);
  a06=arg[0][3];
  a07=(a04*a06);
  if (res[0]!=0) res[0][2]=a07;
  a07=arg[0][18];
  a07=(2.*a07);
  a08=arg[0][48];
  a08=(2.*a08);
  a07=(a07+a08);
  a08=arg[0][9];
  a09=(a02*a08);
  a10=arg[0][11];
  a09=(a09*a10);
  a11=arg[0][12];
  a09=(a09*a11);
  a07=(a07+a09);
  a09=arg[0][42];
  a04=(a04*a09);
  a07=(a07+a04);
  if (res[0]!=0) res[0][3]=a07;
  a07=arg[0][29];
  a04=(a02*a07);
  a12=arg[0][31];
  a04=(a04*a12);
  a13=(a04*a00);
  a14=(2.*a03);
  a14=(a14*a09);
  a14=(a14*a06);
  a13=(a13+a14);
  a14=(2.*a00);
  a14=(a14*a01);
  a15=arg[0][5];
  a14=(a14*a15);
  a13=(a13+a14);
  if (res[0]!=0) res[0][4]=a13;
  a13=arg[0][38];
  a13=(2.*a13);
  a14=arg[0][28];
  a14=(2.*a14);
  a13=(a13+a14);
  a14=arg[0][32];
  a04=(a04*a14);
  a13=(a13+a04);
  a04=arg[0][19];
  a02=(a02*a04);
  a16=arg[0][21];
  a02=(a02*a16);
  a17=arg[0][22];
  a02=(a02*a17);
  a13=(a13+a02);
  if (res[0]!=0) res[0][5]=a13;
  a13=arg[0][14];
  a02=arg[0][44];
  a13=(a13+a02);
  a02=arg[0][15];
  a13=(a13-a02);
  a18=arg[0][45];
  a13=(a13-a18);
  a19=casadi_sq(a00);
  a20=(a07*a19);
  a13=(a13+a20);
  a21=casadi_sq(a11);
  a21=(a08*a21);
  a13=(a13+a21);
  a22=casadi_sq(a09);
  a22=(a03*a22);
  a13=(a13+a22);
  a19=(a15*a19);
  a13=(a13+a19);
  a23=casadi_sq(a10);
  a23=(a08*a23);
  a13=(a13-a23);
  a24=casadi_sq(a05);
  a24=(a03*a24);
  a13=(a13-a24);
  if (res[0]!=0) res[0][6]=a13;
  a13=(2.*a07);
  a13=(a13*a14);
  a13=(a13*a00);
  if (res[0]!=0) res[0][7]=a13;
  a13=arg[0][34];
  a25=arg[0][24];
  a13=(a13+a25);
  a25=arg[0][35];
  a13=(a13-a25);
  a26=arg[0][25];
  a13=(a13-a26);
  a27=casadi_sq(a14);
  a27=(a07*a27);
  a13=(a13+a27);
  a28=casadi_sq(a17);
  a28=(a04*a28);
  a13=(a13+a28);
  a29=casadi_sq(a12);
  a29=(a07*a29);
  a13=(a13-a29);
  a30=casadi_sq(a06);
  a30=(a03*a30);
  a13=(a13-a30);
  a31=casadi_sq(a16);
  a31=(a04*a31);
  a13=(a13-a31);
  a32=casadi_sq(a01);
  a32=(a15*a32);
  a13=(a13-a32);
  if (res[0]!=0) res[0][8]=a13;
  a25=(a25+a02);
  a25=(a25+a18);
  a25=(a25+a26);
  a26=arg[0][6];
  a25=(a25+a26);
  a26=arg[0][4];
  a25=(a25+a26);
  a26=arg[0][30];
  a18=casadi_sq(a26);
  a18=(a07*a18);
  a25=(a25+a18);
  a25=(a25+a29);
  a18=arg[0][10];
  a02=casadi_sq(a18);
  a02=(a08*a02);
  a25=(a25+a02);
  a25=(a25+a23);
  a02=arg[0][40];
  a13=casadi_sq(a02);
  a13=(a03*a13);
  a25=(a25+a13);
  a25=(a25+a24);
  a25=(a25+a30);
  a13=arg[0][20];
  a33=casadi_sq(a13);
  a33=(a04*a33);
  a25=(a25+a33);
  a25=(a25+a31);
  a25=(a25+a32);
  if (res[0]!=0) res[0][9]=a25;
  a26=(a07*a26);
  a25=(a26*a00);
  a33=arg[0][17];
  a34=arg[0][47];
  a33=(a33+a34);
  a25=(a25-a33);
  a18=(a08*a18);
  a33=(a18*a11);
  a25=(a25+a33);
  a02=(a03*a02);
  a33=(a02*a09);
  a25=(a25+a33);
  if (res[0]!=0) res[0][10]=a25;
  a18=(a18*a10);
  a25=arg[0][16];
  a33=arg[0][46];
  a25=(a25+a33);
  a18=(a18-a25);
  a25=(a02*a05);
  a18=(a18+a25);
  if (res[0]!=0) res[0][11]=a18;
  a18=(a26*a14);
  a25=arg[0][37];
  a33=arg[0][27];
  a25=(a25+a33);
  a18=(a18-a25);
  a13=(a04*a13);
  a25=(a13*a17);
  a18=(a18+a25);
  if (res[0]!=0) res[0][12]=a18;
  a26=(a26*a12);
  a18=arg[0][36];
  a25=arg[0][26];
  a18=(a18+a25);
  a26=(a26-a18);
  a13=(a13*a16);
  a26=(a26+a13);
  a02=(a02*a06);
  a26=(a26-a02);
  if (res[0]!=0) res[0][13]=a26;
  a26=arg[0][13];
  a02=arg[0][43];
  a26=(a26+a02);
  a02=arg[0][7];
  a26=(a26+a02);
  a26=(a26+a20);
  a26=(a26+a23);
  a26=(a26+a21);
  a26=(a26+a24);
  a26=(a26+a22);
  a26=(a26+a19);
  if (res[0]!=0) res[0][14]=a26;
  a14=(a07*a14);
  a26=(a14*a00);
  a05=(a03*a05);
  a19=(a05*a06);
  a26=(a26-a19);
  if (res[0]!=0) res[0][15]=a26;
  a12=(a07*a12);
  a26=(a12*a00);
  a09=(a03*a09);
  a19=(a09*a06);
  a26=(a26-a19);
  a19=(a00*a01);
  a19=(a19*a15);
  a26=(a26-a19);
  if (res[0]!=0) res[0][16]=a26;
  a26=arg[0][33];
  a19=arg[0][23];
  a26=(a26+a19);
  a19=arg[0][8];
  a26=(a26+a19);
  a26=(a26+a29);
  a26=(a26+a27);
  a26=(a26+a30);
  a26=(a26+a31);
  a26=(a26+a28);
  a26=(a26+a32);
  if (res[0]!=0) res[0][17]=a26;
  a10=(a08*a10);
  a26=arg[0][0];
  a10=(a10*a26);
  a05=(a05*a26);
  a10=(a10+a05);
  a10=(-a10);
  if (res[0]!=0) res[0][18]=a10;
  a07=(a07*a26);
  a07=(a07*a00);
  a08=(a08*a11);
  a08=(a08*a26);
  a07=(a07+a08);
  a09=(a09*a26);
  a07=(a07+a09);
  a00=(a26*a00);
  a00=(a00*a15);
  a07=(a07+a00);
  if (res[0]!=0) res[0][19]=a07;
  a03=(a03*a26);
  a03=(a03*a06);
  a01=(a26*a01);
  a01=(a01*a15);
  a03=(a03+a01);
  a12=(a12*a26);
  a03=(a03-a12);
  a16=(a04*a16);
  a16=(a16*a26);
  a03=(a03-a16);
  if (res[0]!=0) res[0][20]=a03;
  a14=(a14*a26);
  a04=(a04*a17);
  a04=(a04*a26);
  a14=(a14+a04);
  if (res[0]!=0) res[0][21]=a14;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_lump(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f0(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_lump_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_lump_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_lump_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_lump_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_lump_n_in(void) { return 1;}

CASADI_SYMBOL_EXPORT int ph15_gen_lump_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_lump_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_lump_name_in(int i) {
  switch (i) {
    case 0: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_lump_name_out(int i) {
  switch (i) {
    case 0: return "pi";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_lump_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_lump_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s1;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_lump_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 1;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_lump_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 1*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_dynamics:(q[3],qd[3],pi[22])->(x[3],J[9],Jdot[9],M[9],S[9],g[3]) */
static int casadi_f1(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  ph15_gen_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  ph15_gen_real a24, a25, a26, a27, a28, a29;
  a00=arg[0][0];
  a01=sin(a00);
  a02=arg[2][0];
  a03=arg[0][1];
  a04=cos(a03);
  a05=(a02*a04);
  a06=arg[2][1];
  a07=arg[0][2];
  a08=sin(a07);
  a09=(a06*a08);
  a10=(a05+a09);
  a11=(a01*a10);
  if (res[0]!=0) res[0][0]=a11;
  a03=sin(a03);
  a11=(a02*a03);
  a07=cos(a07);
  a12=(a06*a07);
  a13=(a11-a12);
  a13=(a06+a13);
  if (res[0]!=0) res[0][1]=a13;
  a00=cos(a00);
  a13=(a00*a10);
  a13=(a13-a02);
  if (res[0]!=0) res[0][2]=a13;
  a13=(a10*a00);
  if (res[1]!=0) res[1][0]=a13;
  a13=(a01*a11);
  a13=(-a13);
  if (res[1]!=0) res[1][1]=a13;
  a13=(a01*a12);
  if (res[1]!=0) res[1][2]=a13;
  a13=0.;
  if (res[1]!=0) res[1][3]=a13;
  if (res[1]!=0) res[1][4]=a05;
  if (res[1]!=0) res[1][5]=a09;
  a09=(a10*a01);
  a09=(-a09);
  if (res[1]!=0) res[1][6]=a09;
  a09=(a00*a11);
  a09=(-a09);
  if (res[1]!=0) res[1][7]=a09;
  a09=(a00*a12);
  if (res[1]!=0) res[1][8]=a09;
  a09=arg[1][2];
  a05=(a07*a09);
  a05=(a06*a05);
  a14=arg[1][1];
  a15=(a03*a14);
  a15=(a02*a15);
  a16=(a05-a15);
  a17=(a00*a16);
  a18=arg[1][0];
  a19=(a01*a18);
  a20=(a10*a19);
  a17=(a17-a20);
  if (res[2]!=0) res[2][0]=a17;
  a17=(a00*a18);
  a20=(a11*a17);
  a21=(a04*a14);
  a02=(a02*a21);
  a21=(a01*a02);
  a20=(a20+a21);
  a20=(-a20);
  if (res[2]!=0) res[2][1]=a20;
  a20=(a12*a17);
  a21=(a08*a09);
  a06=(a06*a21);
  a21=(a01*a06);
  a20=(a20-a21);
  if (res[2]!=0) res[2][2]=a20;
  if (res[2]!=0) res[2][3]=a13;
  a15=(-a15);
  if (res[2]!=0) res[2][4]=a15;
  if (res[2]!=0) res[2][5]=a05;
  a01=(a01*a16);
  a10=(a10*a17);
  a01=(a01+a10);
  a01=(-a01);
  if (res[2]!=0) res[2][6]=a01;
  a02=(a00*a02);
  a11=(a11*a19);
  a02=(a02-a11);
  a02=(-a02);
  if (res[2]!=0) res[2][7]=a02;
  a12=(a12*a19);
  a00=(a00*a06);
  a12=(a12+a00);
  a12=(-a12);
  if (res[2]!=0) res[2][8]=a12;
  a12=arg[2][2];
  a00=(a03*a08);
  a06=(a12*a00);
  a19=arg[2][3];
  a02=(a03*a04);
  a02=(a19*a02);
  a06=(a06+a02);
  a02=arg[2][4];
  a11=(a08*a04);
  a01=(a02*a11);
  a06=(a06+a01);
  a01=arg[2][5];
  a10=(a08*a07);
  a10=(a01*a10);
  a06=(a06+a10);
  a10=arg[2][6];
  a17=casadi_sq(a04);
  a16=(a10*a17);
  a06=(a06+a16);
  a16=arg[2][7];
  a05=(a04*a07);
  a15=(a16*a05);
  a06=(a06+a15);
  a15=arg[2][8];
  a20=casadi_sq(a07);
  a21=(a15*a20);
  a06=(a06+a21);
  a21=arg[2][9];
  a06=(a06+a21);
  if (res[3]!=0) res[3][0]=a06;
  a06=arg[2][10];
  a21=(a06*a03);
  a22=arg[2][11];
  a23=(a22*a04);
  a21=(a21+a23);
  if (res[3]!=0) res[3][1]=a21;
  a23=arg[2][12];
  a24=(a23*a08);
  a25=arg[2][13];
  a26=(a25*a07);
  a24=(a24+a26);
  if (res[3]!=0) res[3][2]=a24;
  if (res[3]!=0) res[3][3]=a21;
  a21=arg[2][14];
  if (res[3]!=0) res[3][4]=a21;
  a21=arg[2][15];
  a26=(a21*a00);
  a27=arg[2][16];
  a28=(a03*a07);
  a29=(a27*a28);
  a26=(a26+a29);
  a29=(a27*a11);
  a26=(a26-a29);
  a29=(a21*a05);
  a26=(a26+a29);
  if (res[3]!=0) res[3][5]=a26;
  if (res[3]!=0) res[3][6]=a24;
  if (res[3]!=0) res[3][7]=a26;
  a26=arg[2][17];
  if (res[3]!=0) res[3][8]=a26;
  a26=5.0000000000000000e-01;
  a24=(a12*a11);
  a29=casadi_sq(a03);
  a17=(a17-a29);
  a19=(a19*a17);
  a24=(a24+a19);
  a19=(a08*a03);
  a17=(a02*a19);
  a24=(a24-a17);
  a17=(2.*a04);
  a17=(a17*a03);
  a10=(a10*a17);
  a24=(a24-a10);
  a10=(a07*a03);
  a17=(a16*a10);
  a24=(a24-a17);
  a24=(a26*a24);
  a17=(a24*a14);
  a12=(a12*a28);
  a02=(a02*a05);
  a12=(a12+a02);
  a02=casadi_sq(a08);
  a20=(a20-a02);
  a01=(a01*a20);
  a12=(a12+a01);
  a01=(a04*a08);
  a16=(a16*a01);
  a12=(a12-a16);
  a16=(2.*a07);
  a16=(a16*a08);
  a15=(a15*a16);
  a12=(a12-a15);
  a26=(a26*a12);
  a12=(a26*a09);
  a17=(a17+a12);
  if (res[4]!=0) res[4][0]=a17;
  a24=(a24*a18);
  a06=(a06*a04);
  a22=(a22*a03);
  a06=(a06-a22);
  a06=(a06*a14);
  a06=(a24+a06);
  if (res[4]!=0) res[4][1]=a06;
  a26=(a26*a18);
  a23=(a23*a07);
  a25=(a25*a08);
  a23=(a23-a25);
  a23=(a23*a09);
  a23=(a26+a23);
  if (res[4]!=0) res[4][2]=a23;
  a24=(-a24);
  if (res[4]!=0) res[4][3]=a24;
  if (res[4]!=0) res[4][4]=a13;
  a28=(a21*a28);
  a00=(a27*a00);
  a28=(a28-a00);
  a05=(a27*a05);
  a28=(a28-a05);
  a01=(a21*a01);
  a28=(a28-a01);
  a28=(a28*a09);
  if (res[4]!=0) res[4][5]=a28;
  a26=(-a26);
  if (res[4]!=0) res[4][6]=a26;
  a11=(a21*a11);
  a26=(a07*a04);
  a26=(a27*a26);
  a11=(a11+a26);
  a27=(a27*a19);
  a11=(a11+a27);
  a21=(a21*a10);
  a11=(a11-a21);
  a11=(a11*a14);
  if (res[4]!=0) res[4][7]=a11;
  if (res[4]!=0) res[4][8]=a13;
  if (res[5]!=0) res[5][0]=a13;
  a13=arg[2][18];
  a13=(a13*a03);
  a03=arg[2][19];
  a03=(a03*a04);
  a13=(a13+a03);
  if (res[5]!=0) res[5][1]=a13;
  a13=arg[2][20];
  a13=(a13*a08);
  a08=arg[2][21];
  a08=(a08*a07);
  a13=(a13+a08);
  if (res[5]!=0) res[5][2]=a13;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f1(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_dynamics_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_dynamics_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_dynamics_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_n_out(void) { return 6;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_dynamics_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_dynamics_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "pi";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_dynamics_name_out(int i) {
  switch (i) {
    case 0: return "x";
    case 1: return "J";
    case 2: return "Jdot";
    case 3: return "M";
    case 4: return "S";
    case 5: return "g";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_dynamics_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s2;
    case 2: return casadi_s1;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_dynamics_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s3;
    case 2: return casadi_s3;
    case 3: return casadi_s3;
    case 4: return casadi_s3;
    case 5: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 6;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 6*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_dynamics_p:(q[3],qd[3],p[49])->(x[3],J[9],Jdot[9],M[9],S[9],g[3]) */
static int casadi_f2(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  ph15_gen_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  ph15_gen_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  ph15_gen_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47;
  ph15_gen_real a48, a49, a50, a51, a52, a53, a54, a55, a56, a57;
  a00=arg[0][0];
  a01=sin(a00);
  a02=arg[2][1];
  a03=arg[0][1];
  a04=cos(a03);
  a05=(a02*a04);
  a06=arg[2][2];
  a07=arg[0][2];
  a08=sin(a07);
  a09=(a06*a08);
  a10=(a05+a09);
  a11=(a01*a10);
  if (res[0]!=0) res[0][0]=a11;
  a03=sin(a03);
  a11=(a02*a03);
  a07=cos(a07);
  a12=(a06*a07);
  a13=(a11-a12);
  a13=(a06+a13);
  if (res[0]!=0) res[0][1]=a13;
  a00=cos(a00);
  a13=(a00*a10);
  a13=(a13-a02);
  if (res[0]!=0) res[0][2]=a13;
  a13=(a10*a00);
  if (res[1]!=0) res[1][0]=a13;
  a13=(a01*a11);
  a13=(-a13);
  if (res[1]!=0) res[1][1]=a13;
  a13=(a01*a12);
  if (res[1]!=0) res[1][2]=a13;
  a13=0.;
  if (res[1]!=0) res[1][3]=a13;
  if (res[1]!=0) res[1][4]=a05;
  if (res[1]!=0) res[1][5]=a09;
  a09=(a10*a01);
  a09=(-a09);
  if (res[1]!=0) res[1][6]=a09;
  a09=(a00*a11);
  a09=(-a09);
  if (res[1]!=0) res[1][7]=a09;
  a09=(a00*a12);
  if (res[1]!=0) res[1][8]=a09;
  a09=arg[1][2];
  a05=(a07*a09);
  a05=(a06*a05);
  a14=arg[1][1];
  a15=(a03*a14);
  a15=(a02*a15);
  a16=(a05-a15);
  a17=(a00*a16);
  a18=arg[1][0];
  a19=(a01*a18);
  a20=(a10*a19);
  a17=(a17-a20);
  if (res[2]!=0) res[2][0]=a17;
  a17=(a00*a18);
  a20=(a11*a17);
  a21=(a04*a14);
  a21=(a02*a21);
  a22=(a01*a21);
  a20=(a20+a22);
  a20=(-a20);
  if (res[2]!=0) res[2][1]=a20;
  a20=(a12*a17);
  a22=(a08*a09);
  a22=(a06*a22);
  a23=(a01*a22);
  a20=(a20-a23);
  if (res[2]!=0) res[2][2]=a20;
  if (res[2]!=0) res[2][3]=a13;
  a15=(-a15);
  if (res[2]!=0) res[2][4]=a15;
  if (res[2]!=0) res[2][5]=a05;
  a01=(a01*a16);
  a10=(a10*a17);
  a01=(a01+a10);
  a01=(-a01);
  if (res[2]!=0) res[2][6]=a01;
  a21=(a00*a21);
  a11=(a11*a19);
  a21=(a21-a11);
  a21=(-a21);
  if (res[2]!=0) res[2][7]=a21;
  a12=(a12*a19);
  a00=(a00*a22);
  a12=(a12+a00);
  a12=(-a12);
  if (res[2]!=0) res[2][8]=a12;
  a12=-2.;
  a00=arg[2][39];
  a22=(a12*a00);
  a19=arg[2][41];
  a22=(a22*a19);
  a21=arg[2][3];
  a11=(a22*a21);
  a01=(a03*a08);
  a10=(a11*a01);
  a17=arg[2][18];
  a17=(2.*a17);
  a16=arg[2][48];
  a16=(2.*a16);
  a17=(a17+a16);
  a16=arg[2][9];
  a05=(a12*a16);
  a15=arg[2][11];
  a05=(a05*a15);
  a20=arg[2][12];
  a05=(a05*a20);
  a17=(a17+a05);
  a05=arg[2][42];
  a22=(a22*a05);
  a17=(a17+a22);
  a22=(a03*a04);
  a22=(a17*a22);
  a10=(a10+a22);
  a22=arg[2][29];
  a23=(a12*a22);
  a24=arg[2][31];
  a23=(a23*a24);
  a25=(a23*a02);
  a26=(2.*a00);
  a26=(a26*a05);
  a26=(a26*a21);
  a25=(a25+a26);
  a26=(2.*a02);
  a26=(a26*a06);
  a27=arg[2][5];
  a26=(a26*a27);
  a25=(a25+a26);
  a26=(a08*a04);
  a28=(a25*a26);
  a10=(a10+a28);
  a28=arg[2][38];
  a28=(2.*a28);
  a29=arg[2][28];
  a29=(2.*a29);
  a28=(a28+a29);
  a29=arg[2][32];
  a23=(a23*a29);
  a28=(a28+a23);
  a23=arg[2][19];
  a12=(a12*a23);
  a30=arg[2][21];
  a12=(a12*a30);
  a31=arg[2][22];
  a12=(a12*a31);
  a28=(a28+a12);
  a12=(a08*a07);
  a12=(a28*a12);
  a10=(a10+a12);
  a12=arg[2][14];
  a32=arg[2][44];
  a12=(a12+a32);
  a32=arg[2][15];
  a12=(a12-a32);
  a33=arg[2][45];
  a12=(a12-a33);
  a34=casadi_sq(a02);
  a35=(a22*a34);
  a12=(a12+a35);
  a36=casadi_sq(a20);
  a36=(a16*a36);
  a12=(a12+a36);
  a37=casadi_sq(a05);
  a37=(a00*a37);
  a12=(a12+a37);
  a34=(a27*a34);
  a12=(a12+a34);
  a38=casadi_sq(a15);
  a38=(a16*a38);
  a12=(a12-a38);
  a39=casadi_sq(a19);
  a39=(a00*a39);
  a12=(a12-a39);
  a40=casadi_sq(a04);
  a41=(a12*a40);
  a10=(a10+a41);
  a41=(2.*a22);
  a41=(a41*a29);
  a41=(a41*a02);
  a42=(a04*a07);
  a43=(a41*a42);
  a10=(a10+a43);
  a43=arg[2][34];
  a44=arg[2][24];
  a43=(a43+a44);
  a44=arg[2][35];
  a43=(a43-a44);
  a45=arg[2][25];
  a43=(a43-a45);
  a46=casadi_sq(a29);
  a46=(a22*a46);
  a43=(a43+a46);
  a47=casadi_sq(a31);
  a47=(a23*a47);
  a43=(a43+a47);
  a48=casadi_sq(a24);
  a48=(a22*a48);
  a43=(a43-a48);
  a49=casadi_sq(a21);
  a49=(a00*a49);
  a43=(a43-a49);
  a50=casadi_sq(a30);
  a50=(a23*a50);
  a43=(a43-a50);
  a51=casadi_sq(a06);
  a51=(a27*a51);
  a43=(a43-a51);
  a52=casadi_sq(a07);
  a53=(a43*a52);
  a10=(a10+a53);
  a44=(a44+a32);
  a44=(a44+a33);
  a44=(a44+a45);
  a45=arg[2][6];
  a44=(a44+a45);
  a45=arg[2][4];
  a44=(a44+a45);
  a45=arg[2][30];
  a33=casadi_sq(a45);
  a33=(a22*a33);
  a44=(a44+a33);
  a44=(a44+a48);
  a33=arg[2][10];
  a32=casadi_sq(a33);
  a32=(a16*a32);
  a44=(a44+a32);
  a44=(a44+a38);
  a32=arg[2][40];
  a53=casadi_sq(a32);
  a53=(a00*a53);
  a44=(a44+a53);
  a44=(a44+a39);
  a44=(a44+a49);
  a53=arg[2][20];
  a54=casadi_sq(a53);
  a54=(a23*a54);
  a44=(a44+a54);
  a44=(a44+a50);
  a44=(a44+a51);
  a10=(a10+a44);
  if (res[3]!=0) res[3][0]=a10;
  a45=(a22*a45);
  a10=(a45*a02);
  a44=arg[2][17];
  a54=arg[2][47];
  a44=(a44+a54);
  a10=(a10-a44);
  a33=(a16*a33);
  a44=(a33*a20);
  a10=(a10+a44);
  a32=(a00*a32);
  a44=(a32*a05);
  a10=(a10+a44);
  a44=(a10*a03);
  a33=(a33*a15);
  a54=arg[2][16];
  a55=arg[2][46];
  a54=(a54+a55);
  a33=(a33-a54);
  a54=(a32*a19);
  a33=(a33+a54);
  a54=(a33*a04);
  a44=(a44+a54);
  if (res[3]!=0) res[3][1]=a44;
  a54=(a45*a29);
  a55=arg[2][37];
  a56=arg[2][27];
  a55=(a55+a56);
  a54=(a54-a55);
  a53=(a23*a53);
  a55=(a53*a31);
  a54=(a54+a55);
  a55=(a54*a08);
  a45=(a45*a24);
  a56=arg[2][36];
  a57=arg[2][26];
  a56=(a56+a57);
  a45=(a45-a56);
  a53=(a53*a30);
  a45=(a45+a53);
  a32=(a32*a21);
  a45=(a45-a32);
  a32=(a45*a07);
  a55=(a55+a32);
  if (res[3]!=0) res[3][2]=a55;
  if (res[3]!=0) res[3][3]=a44;
  a44=arg[2][13];
  a32=arg[2][43];
  a44=(a44+a32);
  a32=arg[2][7];
  a44=(a44+a32);
  a44=(a44+a35);
  a44=(a44+a38);
  a44=(a44+a36);
  a44=(a44+a39);
  a44=(a44+a37);
  a44=(a44+a34);
  if (res[3]!=0) res[3][4]=a44;
  a29=(a22*a29);
  a44=(a29*a02);
  a19=(a00*a19);
  a34=(a19*a21);
  a44=(a44-a34);
  a34=(a44*a01);
  a24=(a22*a24);
  a37=(a24*a02);
  a05=(a00*a05);
  a39=(a05*a21);
  a37=(a37-a39);
  a39=(a02*a06);
  a39=(a39*a27);
  a37=(a37-a39);
  a39=(a03*a07);
  a36=(a37*a39);
  a34=(a34+a36);
  a36=(a37*a26);
  a34=(a34-a36);
  a36=(a44*a42);
  a34=(a34+a36);
  if (res[3]!=0) res[3][5]=a34;
  if (res[3]!=0) res[3][6]=a55;
  if (res[3]!=0) res[3][7]=a34;
  a34=arg[2][33];
  a55=arg[2][23];
  a34=(a34+a55);
  a55=arg[2][8];
  a34=(a34+a55);
  a34=(a34+a48);
  a34=(a34+a46);
  a34=(a34+a49);
  a34=(a34+a50);
  a34=(a34+a47);
  a34=(a34+a51);
  if (res[3]!=0) res[3][8]=a34;
  a34=5.0000000000000000e-01;
  a51=(a11*a26);
  a47=casadi_sq(a03);
  a40=(a40-a47);
  a17=(a17*a40);
  a51=(a51+a17);
  a17=(a08*a03);
  a40=(a25*a17);
  a51=(a51-a40);
  a40=(2.*a04);
  a40=(a40*a03);
  a12=(a12*a40);
  a51=(a51-a12);
  a12=(a07*a03);
  a40=(a41*a12);
  a51=(a51-a40);
  a51=(a34*a51);
  a40=(a51*a14);
  a11=(a11*a39);
  a25=(a25*a42);
  a11=(a11+a25);
  a25=casadi_sq(a08);
  a52=(a52-a25);
  a28=(a28*a52);
  a11=(a11+a28);
  a28=(a04*a08);
  a41=(a41*a28);
  a11=(a11-a41);
  a41=(2.*a07);
  a41=(a41*a08);
  a43=(a43*a41);
  a11=(a11-a43);
  a34=(a34*a11);
  a11=(a34*a09);
  a40=(a40+a11);
  if (res[4]!=0) res[4][0]=a40;
  a51=(a51*a18);
  a10=(a10*a04);
  a33=(a33*a03);
  a10=(a10-a33);
  a10=(a10*a14);
  a10=(a51+a10);
  if (res[4]!=0) res[4][1]=a10;
  a34=(a34*a18);
  a54=(a54*a07);
  a45=(a45*a08);
  a54=(a54-a45);
  a54=(a54*a09);
  a54=(a34+a54);
  if (res[4]!=0) res[4][2]=a54;
  a51=(-a51);
  if (res[4]!=0) res[4][3]=a51;
  if (res[4]!=0) res[4][4]=a13;
  a39=(a44*a39);
  a01=(a37*a01);
  a39=(a39-a01);
  a42=(a37*a42);
  a39=(a39-a42);
  a28=(a44*a28);
  a39=(a39-a28);
  a39=(a39*a09);
  if (res[4]!=0) res[4][5]=a39;
  a34=(-a34);
  if (res[4]!=0) res[4][6]=a34;
  a26=(a44*a26);
  a34=(a07*a04);
  a34=(a37*a34);
  a26=(a26+a34);
  a37=(a37*a17);
  a26=(a26+a37);
  a44=(a44*a12);
  a26=(a26-a44);
  a26=(a26*a14);
  if (res[4]!=0) res[4][7]=a26;
  if (res[4]!=0) res[4][8]=a13;
  if (res[5]!=0) res[5][0]=a13;
  a13=arg[2][0];
  a22=(a22*a13);
  a22=(a22*a02);
  a20=(a16*a20);
  a20=(a20*a13);
  a22=(a22+a20);
  a05=(a05*a13);
  a22=(a22+a05);
  a02=(a13*a02);
  a02=(a02*a27);
  a22=(a22+a02);
  a22=(a22*a04);
  a16=(a16*a15);
  a16=(a16*a13);
  a19=(a19*a13);
  a16=(a16+a19);
  a16=(a16*a03);
  a22=(a22-a16);
  if (res[5]!=0) res[5][1]=a22;
  a00=(a00*a13);
  a00=(a00*a21);
  a06=(a13*a06);
  a06=(a06*a27);
  a00=(a00+a06);
  a24=(a24*a13);
  a00=(a00-a24);
  a30=(a23*a30);
  a30=(a30*a13);
  a00=(a00-a30);
  a00=(a00*a08);
  a29=(a29*a13);
  a23=(a23*a31);
  a23=(a23*a13);
  a29=(a29+a23);
  a29=(a29*a07);
  a00=(a00+a29);
  if (res[5]!=0) res[5][2]=a00;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_p(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f2(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_p_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_dynamics_p_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_dynamics_p_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_dynamics_p_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_p_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_p_n_out(void) { return 6;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_dynamics_p_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_dynamics_p_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_dynamics_p_name_out(int i) {
  switch (i) {
    case 0: return "x";
    case 1: return "J";
    case 2: return "Jdot";
    case 3: return "M";
    case 4: return "S";
    case 5: return "g";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_dynamics_p_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s2;
    case 2: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_dynamics_p_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s3;
    case 2: return casadi_s3;
    case 3: return casadi_s3;
    case 4: return casadi_s3;
    case 5: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_p_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 6;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_dynamics_p_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 6*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_fk:(q[3],p[49])->(x[3]) */
static int casadi_f3(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a0, a1, a2, a3, a4, a5, a6, a7;
  a0=arg[0][0];
  a1=sin(a0);
  a2=arg[1][1];
  a3=arg[0][1];
  a4=cos(a3);
  a4=(a2*a4);
  a5=arg[1][2];
  a6=arg[0][2];
  a7=sin(a6);
  a7=(a5*a7);
  a4=(a4+a7);
  a1=(a1*a4);
  if (res[0]!=0) res[0][0]=a1;
  a3=sin(a3);
  a3=(a2*a3);
  a6=cos(a6);
  a6=(a5*a6);
  a3=(a3-a6);
  a5=(a5+a3);
  if (res[0]!=0) res[0][1]=a5;
  a0=cos(a0);
  a0=(a0*a4);
  a0=(a0-a2);
  if (res[0]!=0) res[0][2]=a0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_fk(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f3(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_fk_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_fk_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_fk_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_fk_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_fk_n_in(void) { return 2;}

CASADI_SYMBOL_EXPORT int ph15_gen_fk_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_fk_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_fk_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_fk_name_out(int i) {
  switch (i) {
    case 0: return "x";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_fk_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_fk_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_fk_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_fk_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_jac:(q[3],p[49])->(J[9]) */
static int casadi_f4(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
  a0=arg[1][1];
  a1=arg[0][1];
  a2=cos(a1);
  a2=(a0*a2);
  a3=arg[1][2];
  a4=arg[0][2];
  a5=sin(a4);
  a5=(a3*a5);
  a6=(a2+a5);
  a7=arg[0][0];
  a8=cos(a7);
  a9=(a6*a8);
  if (res[0]!=0) res[0][0]=a9;
  a7=sin(a7);
  a1=sin(a1);
  a0=(a0*a1);
  a1=(a7*a0);
  a1=(-a1);
  if (res[0]!=0) res[0][1]=a1;
  a4=cos(a4);
  a3=(a3*a4);
  a4=(a7*a3);
  if (res[0]!=0) res[0][2]=a4;
  a4=0.;
  if (res[0]!=0) res[0][3]=a4;
  if (res[0]!=0) res[0][4]=a2;
  if (res[0]!=0) res[0][5]=a5;
  a6=(a6*a7);
  a6=(-a6);
  if (res[0]!=0) res[0][6]=a6;
  a0=(a8*a0);
  a0=(-a0);
  if (res[0]!=0) res[0][7]=a0;
  a8=(a8*a3);
  if (res[0]!=0) res[0][8]=a8;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_jac(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f4(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_jac_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_jac_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_jac_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_jac_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_jac_n_in(void) { return 2;}

CASADI_SYMBOL_EXPORT int ph15_gen_jac_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_jac_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_jac_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_jac_name_out(int i) {
  switch (i) {
    case 0: return "J";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_jac_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_jac_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_jac_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_jac_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_jacdot:(q[3],qd[3],p[49])->(Jdot[9]) */
static int casadi_f5(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  ph15_gen_real a12, a13, a14, a15, a16, a17;
  a00=arg[0][0];
  a01=cos(a00);
  a02=arg[2][2];
  a03=arg[0][2];
  a04=cos(a03);
  a05=arg[1][2];
  a06=(a04*a05);
  a06=(a02*a06);
  a07=arg[2][1];
  a08=arg[0][1];
  a09=sin(a08);
  a10=arg[1][1];
  a11=(a09*a10);
  a11=(a07*a11);
  a12=(a06-a11);
  a13=(a01*a12);
  a08=cos(a08);
  a14=(a07*a08);
  a03=sin(a03);
  a15=(a02*a03);
  a14=(a14+a15);
  a00=sin(a00);
  a15=arg[1][0];
  a16=(a00*a15);
  a17=(a14*a16);
  a13=(a13-a17);
  if (res[0]!=0) res[0][0]=a13;
  a09=(a07*a09);
  a15=(a01*a15);
  a13=(a09*a15);
  a08=(a08*a10);
  a07=(a07*a08);
  a08=(a00*a07);
  a13=(a13+a08);
  a13=(-a13);
  if (res[0]!=0) res[0][1]=a13;
  a04=(a02*a04);
  a13=(a04*a15);
  a03=(a03*a05);
  a02=(a02*a03);
  a03=(a00*a02);
  a13=(a13-a03);
  if (res[0]!=0) res[0][2]=a13;
  a13=0.;
  if (res[0]!=0) res[0][3]=a13;
  a11=(-a11);
  if (res[0]!=0) res[0][4]=a11;
  if (res[0]!=0) res[0][5]=a06;
  a00=(a00*a12);
  a14=(a14*a15);
  a00=(a00+a14);
  a00=(-a00);
  if (res[0]!=0) res[0][6]=a00;
  a07=(a01*a07);
  a09=(a09*a16);
  a07=(a07-a09);
  a07=(-a07);
  if (res[0]!=0) res[0][7]=a07;
  a04=(a04*a16);
  a01=(a01*a02);
  a04=(a04+a01);
  a04=(-a04);
  if (res[0]!=0) res[0][8]=a04;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_jacdot(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f5(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_jacdot_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_jacdot_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_jacdot_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_jacdot_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_jacdot_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT int ph15_gen_jacdot_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_jacdot_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_jacdot_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_jacdot_name_out(int i) {
  switch (i) {
    case 0: return "Jdot";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_jacdot_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s2;
    case 2: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_jacdot_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_jacdot_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_jacdot_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_mass:(q[3],p[49])->(M[9]) */
static int casadi_f6(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  ph15_gen_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  ph15_gen_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  ph15_gen_real a36, a37, a38, a39, a40, a41;
  a00=-2.;
  a01=arg[1][39];
  a02=(a00*a01);
  a03=arg[1][41];
  a02=(a02*a03);
  a04=arg[1][3];
  a05=(a02*a04);
  a06=arg[0][1];
  a07=sin(a06);
  a08=arg[0][2];
  a09=sin(a08);
  a10=(a07*a09);
  a05=(a05*a10);
  a11=arg[1][18];
  a11=(2.*a11);
  a12=arg[1][48];
  a12=(2.*a12);
  a11=(a11+a12);
  a12=arg[1][9];
  a13=(a00*a12);
  a14=arg[1][11];
  a13=(a13*a14);
  a15=arg[1][12];
  a13=(a13*a15);
  a11=(a11+a13);
  a13=arg[1][42];
  a02=(a02*a13);
  a11=(a11+a02);
  a06=cos(a06);
  a02=(a07*a06);
  a11=(a11*a02);
  a05=(a05+a11);
  a11=arg[1][29];
  a02=(a00*a11);
  a16=arg[1][31];
  a02=(a02*a16);
  a17=arg[1][1];
  a18=(a02*a17);
  a19=(2.*a01);
  a19=(a19*a13);
  a19=(a19*a04);
  a18=(a18+a19);
  a19=(2.*a17);
  a20=arg[1][2];
  a19=(a19*a20);
  a21=arg[1][5];
  a19=(a19*a21);
  a18=(a18+a19);
  a19=(a09*a06);
  a18=(a18*a19);
  a05=(a05+a18);
  a18=arg[1][38];
  a18=(2.*a18);
  a22=arg[1][28];
  a22=(2.*a22);
  a18=(a18+a22);
  a22=arg[1][32];
  a02=(a02*a22);
  a18=(a18+a02);
  a02=arg[1][19];
  a00=(a00*a02);
  a23=arg[1][21];
  a00=(a00*a23);
  a24=arg[1][22];
  a00=(a00*a24);
  a18=(a18+a00);
  a08=cos(a08);
  a00=(a09*a08);
  a18=(a18*a00);
  a05=(a05+a18);
  a18=arg[1][14];
  a00=arg[1][44];
  a18=(a18+a00);
  a00=arg[1][15];
  a18=(a18-a00);
  a25=arg[1][45];
  a18=(a18-a25);
  a26=casadi_sq(a17);
  a27=(a11*a26);
  a18=(a18+a27);
  a28=casadi_sq(a15);
  a28=(a12*a28);
  a18=(a18+a28);
  a29=casadi_sq(a13);
  a29=(a01*a29);
  a18=(a18+a29);
  a26=(a21*a26);
  a18=(a18+a26);
  a30=casadi_sq(a14);
  a30=(a12*a30);
  a18=(a18-a30);
  a31=casadi_sq(a03);
  a31=(a01*a31);
  a18=(a18-a31);
  a32=casadi_sq(a06);
  a18=(a18*a32);
  a05=(a05+a18);
  a18=(2.*a11);
  a18=(a18*a22);
  a18=(a18*a17);
  a32=(a06*a08);
  a18=(a18*a32);
  a05=(a05+a18);
  a18=arg[1][34];
  a33=arg[1][24];
  a18=(a18+a33);
  a33=arg[1][35];
  a18=(a18-a33);
  a34=arg[1][25];
  a18=(a18-a34);
  a35=casadi_sq(a22);
  a35=(a11*a35);
  a18=(a18+a35);
  a36=casadi_sq(a24);
  a36=(a02*a36);
  a18=(a18+a36);
  a37=casadi_sq(a16);
  a37=(a11*a37);
  a18=(a18-a37);
  a38=casadi_sq(a04);
  a38=(a01*a38);
  a18=(a18-a38);
  a39=casadi_sq(a23);
  a39=(a02*a39);
  a18=(a18-a39);
  a40=casadi_sq(a20);
  a40=(a21*a40);
  a18=(a18-a40);
  a41=casadi_sq(a08);
  a18=(a18*a41);
  a05=(a05+a18);
  a33=(a33+a00);
  a33=(a33+a25);
  a33=(a33+a34);
  a34=arg[1][6];
  a33=(a33+a34);
  a34=arg[1][4];
  a33=(a33+a34);
  a34=arg[1][30];
  a25=casadi_sq(a34);
  a25=(a11*a25);
  a33=(a33+a25);
  a33=(a33+a37);
  a25=arg[1][10];
  a00=casadi_sq(a25);
  a00=(a12*a00);
  a33=(a33+a00);
  a33=(a33+a30);
  a00=arg[1][40];
  a18=casadi_sq(a00);
  a18=(a01*a18);
  a33=(a33+a18);
  a33=(a33+a31);
  a33=(a33+a38);
  a18=arg[1][20];
  a41=casadi_sq(a18);
  a41=(a02*a41);
  a33=(a33+a41);
  a33=(a33+a39);
  a33=(a33+a40);
  a05=(a05+a33);
  if (res[0]!=0) res[0][0]=a05;
  a34=(a11*a34);
  a05=(a34*a17);
  a33=arg[1][17];
  a41=arg[1][47];
  a33=(a33+a41);
  a05=(a05-a33);
  a12=(a12*a25);
  a15=(a12*a15);
  a05=(a05+a15);
  a00=(a01*a00);
  a15=(a00*a13);
  a05=(a05+a15);
  a05=(a05*a07);
  a12=(a12*a14);
  a14=arg[1][16];
  a15=arg[1][46];
  a14=(a14+a15);
  a12=(a12-a14);
  a14=(a00*a03);
  a12=(a12+a14);
  a12=(a12*a06);
  a05=(a05+a12);
  if (res[0]!=0) res[0][1]=a05;
  a12=(a34*a22);
  a06=arg[1][37];
  a14=arg[1][27];
  a06=(a06+a14);
  a12=(a12-a06);
  a02=(a02*a18);
  a24=(a02*a24);
  a12=(a12+a24);
  a12=(a12*a09);
  a34=(a34*a16);
  a09=arg[1][36];
  a24=arg[1][26];
  a09=(a09+a24);
  a34=(a34-a09);
  a02=(a02*a23);
  a34=(a34+a02);
  a00=(a00*a04);
  a34=(a34-a00);
  a34=(a34*a08);
  a12=(a12+a34);
  if (res[0]!=0) res[0][2]=a12;
  if (res[0]!=0) res[0][3]=a05;
  a05=arg[1][13];
  a34=arg[1][43];
  a05=(a05+a34);
  a34=arg[1][7];
  a05=(a05+a34);
  a05=(a05+a27);
  a05=(a05+a30);
  a05=(a05+a28);
  a05=(a05+a31);
  a05=(a05+a29);
  a05=(a05+a26);
  if (res[0]!=0) res[0][4]=a05;
  a22=(a11*a22);
  a22=(a22*a17);
  a03=(a01*a03);
  a03=(a03*a04);
  a22=(a22-a03);
  a10=(a22*a10);
  a11=(a11*a16);
  a11=(a11*a17);
  a01=(a01*a13);
  a01=(a01*a04);
  a11=(a11-a01);
  a17=(a17*a20);
  a17=(a17*a21);
  a11=(a11-a17);
  a07=(a07*a08);
  a07=(a11*a07);
  a10=(a10+a07);
  a11=(a11*a19);
  a10=(a10-a11);
  a22=(a22*a32);
  a10=(a10+a22);
  if (res[0]!=0) res[0][5]=a10;
  if (res[0]!=0) res[0][6]=a12;
  if (res[0]!=0) res[0][7]=a10;
  a10=arg[1][33];
  a12=arg[1][23];
  a10=(a10+a12);
  a12=arg[1][8];
  a10=(a10+a12);
  a10=(a10+a37);
  a10=(a10+a35);
  a10=(a10+a38);
  a10=(a10+a39);
  a10=(a10+a36);
  a10=(a10+a40);
  if (res[0]!=0) res[0][8]=a10;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_mass(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f6(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_mass_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_mass_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_mass_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_mass_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_mass_n_in(void) { return 2;}

CASADI_SYMBOL_EXPORT int ph15_gen_mass_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_mass_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_mass_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_mass_name_out(int i) {
  switch (i) {
    case 0: return "M";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_mass_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_mass_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_mass_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_mass_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_coriolis:(q[3],qd[3],p[49])->(S[9]) */
static int casadi_f7(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  ph15_gen_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  ph15_gen_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34;
  a00=5.0000000000000000e-01;
  a01=-2.;
  a02=arg[2][39];
  a03=(a01*a02);
  a04=arg[2][41];
  a03=(a03*a04);
  a05=arg[2][3];
  a06=(a03*a05);
  a07=arg[0][2];
  a08=sin(a07);
  a09=arg[0][1];
  a10=cos(a09);
  a11=(a08*a10);
  a12=(a06*a11);
  a13=arg[2][18];
  a13=(2.*a13);
  a14=arg[2][48];
  a14=(2.*a14);
  a13=(a13+a14);
  a14=arg[2][9];
  a15=(a01*a14);
  a16=arg[2][11];
  a15=(a15*a16);
  a17=arg[2][12];
  a15=(a15*a17);
  a13=(a13+a15);
  a15=arg[2][42];
  a03=(a03*a15);
  a13=(a13+a03);
  a03=casadi_sq(a10);
  a09=sin(a09);
  a18=casadi_sq(a09);
  a03=(a03-a18);
  a13=(a13*a03);
  a12=(a12+a13);
  a13=arg[2][29];
  a03=(a01*a13);
  a18=arg[2][31];
  a03=(a03*a18);
  a19=arg[2][1];
  a20=(a03*a19);
  a21=(2.*a02);
  a21=(a21*a15);
  a21=(a21*a05);
  a20=(a20+a21);
  a21=(2.*a19);
  a22=arg[2][2];
  a21=(a21*a22);
  a23=arg[2][5];
  a21=(a21*a23);
  a20=(a20+a21);
  a21=(a08*a09);
  a24=(a20*a21);
  a12=(a12-a24);
  a24=arg[2][14];
  a25=arg[2][44];
  a24=(a24+a25);
  a25=arg[2][15];
  a24=(a24-a25);
  a25=arg[2][45];
  a24=(a24-a25);
  a25=casadi_sq(a19);
  a26=(a13*a25);
  a24=(a24+a26);
  a26=casadi_sq(a17);
  a26=(a14*a26);
  a24=(a24+a26);
  a26=casadi_sq(a15);
  a26=(a02*a26);
  a24=(a24+a26);
  a25=(a23*a25);
  a24=(a24+a25);
  a25=casadi_sq(a16);
  a25=(a14*a25);
  a24=(a24-a25);
  a25=casadi_sq(a04);
  a25=(a02*a25);
  a24=(a24-a25);
  a25=(2.*a10);
  a25=(a25*a09);
  a24=(a24*a25);
  a12=(a12-a24);
  a24=(2.*a13);
  a25=arg[2][32];
  a24=(a24*a25);
  a24=(a24*a19);
  a07=cos(a07);
  a26=(a07*a09);
  a27=(a24*a26);
  a12=(a12-a27);
  a12=(a00*a12);
  a27=arg[1][1];
  a28=(a12*a27);
  a29=(a09*a07);
  a06=(a06*a29);
  a30=(a10*a07);
  a20=(a20*a30);
  a06=(a06+a20);
  a20=arg[2][38];
  a20=(2.*a20);
  a31=arg[2][28];
  a31=(2.*a31);
  a20=(a20+a31);
  a03=(a03*a25);
  a20=(a20+a03);
  a03=arg[2][19];
  a01=(a01*a03);
  a31=arg[2][21];
  a01=(a01*a31);
  a32=arg[2][22];
  a01=(a01*a32);
  a20=(a20+a01);
  a01=casadi_sq(a07);
  a33=casadi_sq(a08);
  a01=(a01-a33);
  a20=(a20*a01);
  a06=(a06+a20);
  a20=(a10*a08);
  a24=(a24*a20);
  a06=(a06-a24);
  a24=arg[2][34];
  a01=arg[2][24];
  a24=(a24+a01);
  a01=arg[2][35];
  a24=(a24-a01);
  a01=arg[2][25];
  a24=(a24-a01);
  a01=casadi_sq(a25);
  a01=(a13*a01);
  a24=(a24+a01);
  a01=casadi_sq(a32);
  a01=(a03*a01);
  a24=(a24+a01);
  a01=casadi_sq(a18);
  a01=(a13*a01);
  a24=(a24-a01);
  a01=casadi_sq(a05);
  a01=(a02*a01);
  a24=(a24-a01);
  a01=casadi_sq(a31);
  a01=(a03*a01);
  a24=(a24-a01);
  a01=casadi_sq(a22);
  a01=(a23*a01);
  a24=(a24-a01);
  a01=(2.*a07);
  a01=(a01*a08);
  a24=(a24*a01);
  a06=(a06-a24);
  a00=(a00*a06);
  a06=arg[1][2];
  a24=(a00*a06);
  a28=(a28+a24);
  if (res[0]!=0) res[0][0]=a28;
  a28=arg[1][0];
  a12=(a12*a28);
  a24=arg[2][30];
  a24=(a13*a24);
  a01=(a24*a19);
  a33=arg[2][17];
  a34=arg[2][47];
  a33=(a33+a34);
  a01=(a01-a33);
  a33=arg[2][10];
  a14=(a14*a33);
  a17=(a14*a17);
  a01=(a01+a17);
  a17=arg[2][40];
  a17=(a02*a17);
  a33=(a17*a15);
  a01=(a01+a33);
  a01=(a01*a10);
  a14=(a14*a16);
  a16=arg[2][16];
  a33=arg[2][46];
  a16=(a16+a33);
  a14=(a14-a16);
  a16=(a17*a04);
  a14=(a14+a16);
  a14=(a14*a09);
  a01=(a01-a14);
  a01=(a01*a27);
  a01=(a12+a01);
  if (res[0]!=0) res[0][1]=a01;
  a00=(a00*a28);
  a28=(a24*a25);
  a01=arg[2][37];
  a14=arg[2][27];
  a01=(a01+a14);
  a28=(a28-a01);
  a01=arg[2][20];
  a03=(a03*a01);
  a32=(a03*a32);
  a28=(a28+a32);
  a28=(a28*a07);
  a24=(a24*a18);
  a32=arg[2][36];
  a01=arg[2][26];
  a32=(a32+a01);
  a24=(a24-a32);
  a03=(a03*a31);
  a24=(a24+a03);
  a17=(a17*a05);
  a24=(a24-a17);
  a24=(a24*a08);
  a28=(a28-a24);
  a28=(a28*a06);
  a28=(a00+a28);
  if (res[0]!=0) res[0][2]=a28;
  a12=(-a12);
  if (res[0]!=0) res[0][3]=a12;
  a12=0.;
  if (res[0]!=0) res[0][4]=a12;
  a25=(a13*a25);
  a25=(a25*a19);
  a04=(a02*a04);
  a04=(a04*a05);
  a25=(a25-a04);
  a29=(a25*a29);
  a13=(a13*a18);
  a13=(a13*a19);
  a02=(a02*a15);
  a02=(a02*a05);
  a13=(a13-a02);
  a19=(a19*a22);
  a19=(a19*a23);
  a13=(a13-a19);
  a09=(a09*a08);
  a09=(a13*a09);
  a29=(a29-a09);
  a30=(a13*a30);
  a29=(a29-a30);
  a20=(a25*a20);
  a29=(a29-a20);
  a29=(a29*a06);
  if (res[0]!=0) res[0][5]=a29;
  a00=(-a00);
  if (res[0]!=0) res[0][6]=a00;
  a11=(a25*a11);
  a07=(a07*a10);
  a07=(a13*a07);
  a11=(a11+a07);
  a13=(a13*a21);
  a11=(a11+a13);
  a25=(a25*a26);
  a11=(a11-a25);
  a11=(a11*a27);
  if (res[0]!=0) res[0][7]=a11;
  if (res[0]!=0) res[0][8]=a12;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_coriolis(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f7(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_coriolis_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_coriolis_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_coriolis_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_coriolis_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_coriolis_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT int ph15_gen_coriolis_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_coriolis_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_coriolis_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_coriolis_name_out(int i) {
  switch (i) {
    case 0: return "S";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_coriolis_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s2;
    case 2: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_coriolis_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_coriolis_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_coriolis_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}

/* ph15_gen_gravity:(q[3],p[49])->(g[3]) */
static int casadi_f8(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem) {
  (void)iw; (void)w; (void)mem;
  ph15_gen_real a0, a1, a2, a3, a4, a5, a6, a7;
  a0=0.;
  if (res[0]!=0) res[0][0]=a0;
  a0=arg[1][29];
  a1=arg[1][0];
  a2=(a0*a1);
  a3=arg[1][1];
  a2=(a2*a3);
  a4=arg[1][9];
  a5=arg[1][12];
  a5=(a4*a5);
  a5=(a5*a1);
  a2=(a2+a5);
  a5=arg[1][39];
  a6=arg[1][42];
  a6=(a5*a6);
  a6=(a6*a1);
  a2=(a2+a6);
  a3=(a1*a3);
  a6=arg[1][5];
  a3=(a3*a6);
  a2=(a2+a3);
  a3=arg[0][1];
  a7=cos(a3);
  a2=(a2*a7);
  a7=arg[1][11];
  a4=(a4*a7);
  a4=(a4*a1);
  a7=arg[1][41];
  a7=(a5*a7);
  a7=(a7*a1);
  a4=(a4+a7);
  a3=sin(a3);
  a4=(a4*a3);
  a2=(a2-a4);
  if (res[0]!=0) res[0][1]=a2;
  a5=(a5*a1);
  a2=arg[1][3];
  a5=(a5*a2);
  a2=arg[1][2];
  a2=(a1*a2);
  a2=(a2*a6);
  a5=(a5+a2);
  a2=arg[1][31];
  a2=(a0*a2);
  a2=(a2*a1);
  a5=(a5-a2);
  a2=arg[1][19];
  a6=arg[1][21];
  a6=(a2*a6);
  a6=(a6*a1);
  a5=(a5-a6);
  a6=arg[0][2];
  a4=sin(a6);
  a5=(a5*a4);
  a4=arg[1][32];
  a0=(a0*a4);
  a0=(a0*a1);
  a4=arg[1][22];
  a2=(a2*a4);
  a2=(a2*a1);
  a0=(a0+a2);
  a6=cos(a6);
  a0=(a0*a6);
  a5=(a5+a0);
  if (res[0]!=0) res[0][2]=a5;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_gravity(const ph15_gen_real** arg, ph15_gen_real** res, int* iw, ph15_gen_real* w, int mem){
  return casadi_f8(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int ph15_gen_gravity_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void ph15_gen_gravity_release(int mem) {
  (void)mem;
}

CASADI_SYMBOL_EXPORT void ph15_gen_gravity_incref(void) {
}

CASADI_SYMBOL_EXPORT void ph15_gen_gravity_decref(void) {
}

CASADI_SYMBOL_EXPORT int ph15_gen_gravity_n_in(void) { return 2;}

CASADI_SYMBOL_EXPORT int ph15_gen_gravity_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT ph15_gen_real ph15_gen_gravity_default_in(int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_gravity_name_in(int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "p";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* ph15_gen_gravity_name_out(int i) {
  switch (i) {
    case 0: return "g";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_gravity_sparsity_in(int i) {
  switch (i) {
    case 0: return casadi_s2;
    case 1: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const int* ph15_gen_gravity_sparsity_out(int i) {
  switch (i) {
    case 0: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int ph15_gen_gravity_work(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int ph15_gen_gravity_work_bytes(int *sz_arg, int* sz_res, int *sz_iw, int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const ph15_gen_real*);
  if (sz_res) *sz_res = 1*sizeof(ph15_gen_real*);
  if (sz_iw) *sz_iw = 0*sizeof(int);
  if (sz_w) *sz_w = 0*sizeof(ph15_gen_real);
  return 0;
}



/* Plain-array wrappers. */
int ph15_gen_lump_eval(const ph15_gen_real p[49], ph15_gen_real pi[22]) {
  const ph15_gen_real* arg[ph15_gen_lump_SZ_ARG];
  ph15_gen_real* res[ph15_gen_lump_SZ_RES];
  int iw[ph15_gen_lump_SZ_IW > 0 ? ph15_gen_lump_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_lump_SZ_W > 0 ? ph15_gen_lump_SZ_W : 1];
  arg[0] = p;
  res[0] = pi;
  return ph15_gen_lump(arg, res, iw, w, 0);
}

int ph15_gen_dynamics_eval(const ph15_gen_real q[3], const ph15_gen_real qd[3], const ph15_gen_real pi[22], ph15_gen_real x[3], ph15_gen_real J[9], ph15_gen_real Jdot[9], ph15_gen_real M[9], ph15_gen_real S[9], ph15_gen_real g[3]) {
  const ph15_gen_real* arg[ph15_gen_dynamics_SZ_ARG];
  ph15_gen_real* res[ph15_gen_dynamics_SZ_RES];
  int iw[ph15_gen_dynamics_SZ_IW > 0 ? ph15_gen_dynamics_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_dynamics_SZ_W > 0 ? ph15_gen_dynamics_SZ_W : 1];
  arg[0] = q;
  arg[1] = qd;
  arg[2] = pi;
  res[0] = x;
  res[1] = J;
  res[2] = Jdot;
  res[3] = M;
  res[4] = S;
  res[5] = g;
  return ph15_gen_dynamics(arg, res, iw, w, 0);
}

int ph15_gen_dynamics_p_eval(const ph15_gen_real q[3], const ph15_gen_real qd[3], const ph15_gen_real p[49], ph15_gen_real x[3], ph15_gen_real J[9], ph15_gen_real Jdot[9], ph15_gen_real M[9], ph15_gen_real S[9], ph15_gen_real g[3]) {
  const ph15_gen_real* arg[ph15_gen_dynamics_p_SZ_ARG];
  ph15_gen_real* res[ph15_gen_dynamics_p_SZ_RES];
  int iw[ph15_gen_dynamics_p_SZ_IW > 0 ? ph15_gen_dynamics_p_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_dynamics_p_SZ_W > 0 ? ph15_gen_dynamics_p_SZ_W : 1];
  arg[0] = q;
  arg[1] = qd;
  arg[2] = p;
  res[0] = x;
  res[1] = J;
  res[2] = Jdot;
  res[3] = M;
  res[4] = S;
  res[5] = g;
  return ph15_gen_dynamics_p(arg, res, iw, w, 0);
}

int ph15_gen_fk_eval(const ph15_gen_real q[3], const ph15_gen_real p[49], ph15_gen_real x[3]) {
  const ph15_gen_real* arg[ph15_gen_fk_SZ_ARG];
  ph15_gen_real* res[ph15_gen_fk_SZ_RES];
  int iw[ph15_gen_fk_SZ_IW > 0 ? ph15_gen_fk_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_fk_SZ_W > 0 ? ph15_gen_fk_SZ_W : 1];
  arg[0] = q;
  arg[1] = p;
  res[0] = x;
  return ph15_gen_fk(arg, res, iw, w, 0);
}

int ph15_gen_jac_eval(const ph15_gen_real q[3], const ph15_gen_real p[49], ph15_gen_real J[9]) {
  const ph15_gen_real* arg[ph15_gen_jac_SZ_ARG];
  ph15_gen_real* res[ph15_gen_jac_SZ_RES];
  int iw[ph15_gen_jac_SZ_IW > 0 ? ph15_gen_jac_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_jac_SZ_W > 0 ? ph15_gen_jac_SZ_W : 1];
  arg[0] = q;
  arg[1] = p;
  res[0] = J;
  return ph15_gen_jac(arg, res, iw, w, 0);
}

int ph15_gen_jacdot_eval(const ph15_gen_real q[3], const ph15_gen_real qd[3], const ph15_gen_real p[49], ph15_gen_real Jdot[9]) {
  const ph15_gen_real* arg[ph15_gen_jacdot_SZ_ARG];
  ph15_gen_real* res[ph15_gen_jacdot_SZ_RES];
  int iw[ph15_gen_jacdot_SZ_IW > 0 ? ph15_gen_jacdot_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_jacdot_SZ_W > 0 ? ph15_gen_jacdot_SZ_W : 1];
  arg[0] = q;
  arg[1] = qd;
  arg[2] = p;
  res[0] = Jdot;
  return ph15_gen_jacdot(arg, res, iw, w, 0);
}

int ph15_gen_mass_eval(const ph15_gen_real q[3], const ph15_gen_real p[49], ph15_gen_real M[9]) {
  const ph15_gen_real* arg[ph15_gen_mass_SZ_ARG];
  ph15_gen_real* res[ph15_gen_mass_SZ_RES];
  int iw[ph15_gen_mass_SZ_IW > 0 ? ph15_gen_mass_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_mass_SZ_W > 0 ? ph15_gen_mass_SZ_W : 1];
  arg[0] = q;
  arg[1] = p;
  res[0] = M;
  return ph15_gen_mass(arg, res, iw, w, 0);
}

int ph15_gen_coriolis_eval(const ph15_gen_real q[3], const ph15_gen_real qd[3], const ph15_gen_real p[49], ph15_gen_real S[9]) {
  const ph15_gen_real* arg[ph15_gen_coriolis_SZ_ARG];
  ph15_gen_real* res[ph15_gen_coriolis_SZ_RES];
  int iw[ph15_gen_coriolis_SZ_IW > 0 ? ph15_gen_coriolis_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_coriolis_SZ_W > 0 ? ph15_gen_coriolis_SZ_W : 1];
  arg[0] = q;
  arg[1] = qd;
  arg[2] = p;
  res[0] = S;
  return ph15_gen_coriolis(arg, res, iw, w, 0);
}

int ph15_gen_gravity_eval(const ph15_gen_real q[3], const ph15_gen_real p[49], ph15_gen_real g[3]) {
  const ph15_gen_real* arg[ph15_gen_gravity_SZ_ARG];
  ph15_gen_real* res[ph15_gen_gravity_SZ_RES];
  int iw[ph15_gen_gravity_SZ_IW > 0 ? ph15_gen_gravity_SZ_IW : 1];
  ph15_gen_real w[ph15_gen_gravity_SZ_W > 0 ? ph15_gen_gravity_SZ_W : 1];
  arg[0] = q;
  arg[1] = p;
  res[0] = g;
  return ph15_gen_gravity(arg, res, iw, w, 0);
}

#ifdef __cplusplus
} /* extern "C" */
#endif
