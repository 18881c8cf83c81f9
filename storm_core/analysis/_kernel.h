/* storm_core.analysis._kernel: what its three files share (_kernel.c: the single-configuration analysis
 * and the module; _kernel_kin.c: the kinematics and the buffers; _kernel_batch.c: the batch analysis;
 * _kernel_cables.c: the statics and force closure of a cable chain at one configuration).
 * Screws are [s; s0] with s0 = r x s + h s (the paper's eq. 1); rows are row-major 6-vectors. */
#ifndef STORM_KERNEL_H
#define STORM_KERNEL_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#define MAXR 96     /* most rows of a matrix given to the SVD (legs: padded leg length; platform: C + 3) */
#define MAXK 512    /* most joint steps */
#define MAXL 32     /* most legs */
#define MAXP 64     /* most closures */
#define MAXS 64     /* most sub-loops, most sub-loop branches */
#define EPS 2.220446049250313e-16

enum { OK = 0, NOT_CONVERGED = 2, TOO_LARGE = 3 };

/* Every tolerance of the kernel, passed by the caller (storm_core._tolerances.kernel_rules; none is
 * written here): normalized entries below hat_zero are noise; length_noise and absolute_length_noise
 * the length-scale rule (_rank.length_scale); |s|^2 > finite_pitch_ratio |s0|^2 a finite pitch; SVD
 * columns below svd_zero_column |A| zero; |sin| of a rotation below rotation_sine read as is. */
typedef struct {
    double hat_zero, length_noise, absolute_length_noise, finite_pitch_ratio, svd_zero_column, rotation_sine;
} Rules;
#define N_RULES 6

/* The kinematics tables of storm_core.analysis._single.plan_of (see run in _kernel.c): K steps, P closures,
 * nq coordinates; coord (K + 1), parent (K; base = K), ends (2P); Q ((K + 1) 64), the reference screws (6K),
 * the closure centre (3) and the program's origin in world coordinates (3: reals of REALS(K) items). */
#define REALS(K) ((K + 1) * 64 + 6 * (K) + 6)
typedef struct {
    int K, P, nq;
    const long long *coord, *parent, *ends;
    const double *table, *screws0, *centre0;
    const unsigned char *turns; /* per step: 1 when its exponential has cos / sin terms (NULL: every step) */
} Kinematics;

/* kernel_kin.c */
int kinematics_bad(const Kinematics *kin);
void kinematics_turns(const Kinematics *kin, unsigned char *turns);
int kinematics_at(const Kinematics *kin, const Rules *rules, const double *q, double *screws, double *g,
                  double *closure);
void rotation_vector(const double *d, double rotation_sine, double *out);
double length_of(double length2, double own2, const Rules *rules);
void world_rows(int n, const double *rows, const double *origin, double *out);

typedef struct {
    Py_buffer view;
    int held;
} Buf;
int get(PyObject *obj, Buf *b, int writable, int real, Py_ssize_t count, const char *what);
void release(Buf *bufs, int n);
PyObject *line_screws_py(PyObject *self, PyObject *args);

/* kernel.c: the SVD (one-sided Jacobi) of a row-major m x n matrix, n <= 6 */
int svd(int m, int n, const double *a, double zero_column, double *s, double *vh);

/* kernel_cables.c */
PyObject *cable_statics_py(PyObject *self, PyObject *args);
PyObject *force_closure_py(PyObject *self, PyObject *args);
PyObject *tensions_py(PyObject *self, PyObject *args);

/* kernel_batch.c */
PyObject *batch_py(PyObject *self, PyObject *args);

/* kernel_describe.c: the readable bases of many screw systems (storm_core.analysis._reading) */
/* The tolerances of the readable bases, passed by the caller (storm_core.analysis._reading._RULES:
 * DIRECTION_TOL, ZERO_PITCH_TOL, COMMON_POINT_TOL, PRINT_ZERO and SVD_ZERO_COLUMN of storm_core._tolerances). */
typedef struct {
    double direction, zero_pitch, common_point, print_zero, zero_column;
} Reading;
#define N_READING 5

#define MAXD 6 /* most described screws of one system */

typedef struct {
    const Reading *r;
    int role, count, first; /* described so far (all systems), the first of this system */
    double *numbers, *coords;  /* per described screw: point, direction (6); unit coordinates (6) */
    int kinds[MAXD];           /* this system's: kind (the role's words), pitch, text */
    double pitches[MAXD];
    PyObject *texts[MAXD];
} Out;

/* describe_one: the described screws of span(a) (na rows) modulo span(c) (nc rows), about ref, appended to o
 * (0, or -1: an SVD did not converge, or a Python error is set) */
int describe_one(Out *o, int na, const double *a, int nc, const double *c, const double *ref);

/* kernel_read.c: the legs' generators and the joint points in world coordinates; the entry of describe */
PyObject *describe_py(PyObject *self, PyObject *args);
PyObject *generators_py(PyObject *self, PyObject *args);
PyObject *joint_points_py(PyObject *self, PyObject *args);

/* kernel_text.c: a described screw's sentence (put: append s; num: append x as _describe._num prints it;
 * vec3: "(x, y, z)"; num and vec3 return -1 with a Python error set, rarely: Python's dtoa failed) */
typedef struct {
    char s[512];
    int n;
} Text;
void put(Text *t, const char *s);
int num(Text *t, double x);
int vec3(Text *t, const double *v);
PyObject *format_numbers_py(PyObject *self, PyObject *args);

#endif
