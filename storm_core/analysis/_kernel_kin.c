/* storm_core.analysis._kernel: the kinematics of one configuration (both analyses of _kernel.c and
 * _kernel_batch.c) and the buffers of the module's arguments.
 *   kinematics   exp(xi^ theta) = [theta, cos, sin, 1] Q per step (Modern Robotics eq. 3.88), the
 *                products along the tree G_k = G_parent(k) E_k, the screws xi_k = Ad(G_parent(k)) xi_k
 *                and the largest closure residual entry (Program.lean, Program._closure_error). Poses are
 *                rigid: the last rows of Q give [0 0 0 1] exactly, so the products skip them (same bits).
 * No numpy headers: arrays arrive through the buffer protocol (C-contiguous float64 / int64). */
#include "_kernel.h"

/* -------------------------------------------------------------------------------------- kinematics */

/* The product of two rigid poses (4 x 4, last row [0 0 0 1]): the last row's terms are exact zeros and one. */
static void matmul4(const double *a, const double *b, double *out) {
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            out[i * 4 + j] = a[i * 4] * b[j] + a[i * 4 + 1] * b[4 + j] + a[i * 4 + 2] * b[8 + j];
        out[i * 4 + 3] = a[i * 4] * b[3] + a[i * 4 + 1] * b[7] + a[i * 4 + 2] * b[11] + a[i * 4 + 3];
    }
    out[12] = out[13] = out[14] = 0.0;
    out[15] = 1.0;
}

/* The rotation vector (axis times angle, angle in [0, pi]) of the rotation d (3 x 3, row-major) into out.
 * From the antisymmetric part v = sin(angle) n, scaled by angle / sin(angle) (below rotation_sine: as
 * is, angle -> 0); past a quarter turn the axis comes from the symmetric part instead,
 * (d + d^T) / 2 - cos I = (1 - cos) n n^T (its largest column), the sign from v: sin(angle) -> 0 at a
 * half turn, where v says nothing (diag(1, -1, -1) is pi about x). */
void rotation_vector(const double *d, double rotation_sine, double *out) {
    double vx = 0.5 * (d[7] - d[5]), vy = 0.5 * (d[2] - d[6]), vz = 0.5 * (d[3] - d[1]);
    double sn = sqrt(vx * vx + vy * vy + vz * vz);
    double cs = 0.5 * (d[0] + d[4] + d[8] - 1.0);
    double angle = atan2(sn, cs);
    if (cs >= 0.0) {
        double factor = sn > rotation_sine ? angle / sn : 1.0;
        out[0] = vx * factor;
        out[1] = vy * factor;
        out[2] = vz * factor;
        return;
    }
    double b[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) b[3 * i + j] = 0.5 * (d[3 * i + j] + d[3 * j + i]) - (i == j ? cs : 0.0);
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (b[4 * i] > b[4 * k]) k = i;
    double norm = sqrt(b[0 + k] * b[0 + k] + b[3 + k] * b[3 + k] + b[6 + k] * b[6 + k]);
    double n[3] = {b[k] / norm, b[3 + k] / norm, b[6 + k] / norm};
    double sign = (n[0] * vx + n[1] * vy + n[2] * vz) < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; i++) out[i] = sign * angle * n[i];
}

/* Largest closure residual entry (Program._closure_error): for each closure (a, b), D = G_a G_b^-1,
 * the moved centre D c - c and the rotation vector of R_D. */
static double closure_error(int p, const long long *ends, const double *g, const double *c, const Rules *rules) {
    double err = 0.0;
    for (int k = 0; k < p; k++) {
        const double *a = g + 16 * ends[2 * k], *b = g + 16 * ends[2 * k + 1];
        double d[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                d[3 * i + j] = a[4 * i] * b[4 * j] + a[4 * i + 1] * b[4 * j + 1] + a[4 * i + 2] * b[4 * j + 2];
        double ux = c[0] - b[3], uy = c[1] - b[7], uz = c[2] - b[11];
        double m[3];
        for (int i = 0; i < 3; i++) m[i] = d[3 * i] * ux + d[3 * i + 1] * uy + d[3 * i + 2] * uz + a[4 * i + 3] - c[i];
        double r[3];
        rotation_vector(d, rules->rotation_sine, r);
        double v = fabs(r[0]) > fabs(r[1]) ? fabs(r[0]) : fabs(r[1]);
        v = fabs(r[2]) > v ? fabs(r[2]) : v;
        for (int i = 0; i < 3; i++)
            if (fabs(m[i]) > err) err = fabs(m[i]);
        if (v > err) err = v;
    }
    return err;
}

/* The tables are checked once per call, so that no index reads outside: 1 when one is out of range. */
int kinematics_bad(const Kinematics *kin) {
    int bad = 0, K = kin->K;
    for (int i = 0; i <= K; i++) bad |= kin->coord[i] < 0 || kin->coord[i] >= (kin->nq > 0 ? kin->nq : 1);
    for (int i = 0; i < K; i++)
        bad |= kin->parent[i] < 0 || kin->parent[i] > K || (kin->parent[i] < K && kin->parent[i] >= i);
    for (int i = 0; i < 2 * kin->P; i++) bad |= kin->ends[i] < 0 || kin->ends[i] > K;
    return bad;
}

/* Which steps turn (a rotation part: the cos and sin rows of Q not zero); the others, slides, need no
 * trigonometry (their exponential is I + theta xi^ exactly). */
void kinematics_turns(const Kinematics *kin, unsigned char *turns) {
    for (int i = 0; i < kin->K; i++) {
        const double *t = kin->table + 64 * i;
        int any = 0;
        for (int j = 16; j < 48; j++) any |= t[j] != 0.0;
        turns[i] = (unsigned char)any;
    }
}

/* The screws of every step at q into screws ((K + 1) x 6, the last row zero: the padding row of the
 * gathers), the poses into g ((K + 1) x 16, the last the base) and the largest closure residual entry;
 * returns 1 at the reference configuration (q = 0: the screws as given, identities, closed by
 * construction), else 0. */
int kinematics_at(const Kinematics *kin, const Rules *rules, const double *q, double *screws, double *g,
                  double *closure) {
    int K = kin->K, nq = kin->nq;
    const long long *coord = kin->coord, *parent = kin->parent;
    int reference = 1;
    for (int i = 0; i < nq; i++)
        if (q[i] != 0.0) reference = 0;
    *closure = 0.0;
    if (reference) {
        memcpy(screws, kin->screws0, sizeof(double) * (size_t)(6 * K));
        for (int i = 0; i <= K; i++)
            for (int j = 0; j < 16; j++) g[16 * i + j] = (j % 5 == 0) ? 1.0 : 0.0;
    } else {
        for (int j = 0; j < 16; j++) g[16 * K + j] = (j % 5 == 0) ? 1.0 : 0.0; /* the base */
        for (int i = 0; i < K; i++) {
            double th = nq > 0 ? q[coord[i]] : 0.0, e[16];
            const double *t = kin->table + 64 * i;
            if (kin->turns == NULL || kin->turns[i]) {
                double cs = cos(th), sn = sin(th);
                for (int j = 0; j < 12; j++) e[j] = th * t[j] + cs * t[16 + j] + sn * t[32 + j] + t[48 + j];
            } else { /* cos and sin rows zero: th t + 0 + 0 + t_48, the same bits */
                for (int j = 0; j < 12; j++) e[j] = th * t[j] + t[48 + j];
            }
            e[12] = e[13] = e[14] = 0.0;
            e[15] = 1.0;
            if (parent[i] < K) { /* parents come first: G_parent is final */
                matmul4(g + 16 * parent[i], e, g + 16 * i);
            } else {
                memcpy(g + 16 * i, e, sizeof(e));
            }
        }
        for (int i = 0; i < K; i++) {
            const double *gp = g + 16 * (parent[i] < K ? parent[i] : K), *x = kin->screws0 + 6 * i;
            double w[3], v[3];
            for (int r = 0; r < 3; r++) {
                w[r] = gp[4 * r] * x[0] + gp[4 * r + 1] * x[1] + gp[4 * r + 2] * x[2];
                v[r] = gp[4 * r] * x[3] + gp[4 * r + 1] * x[4] + gp[4 * r + 2] * x[5];
            }
            double px = gp[3], py = gp[7], pz = gp[11];
            double *out = screws + 6 * i;
            out[0] = w[0];
            out[1] = w[1];
            out[2] = w[2];
            out[3] = v[0] + (py * w[2] - pz * w[1]);
            out[4] = v[1] + (pz * w[0] - px * w[2]);
            out[5] = v[2] + (px * w[1] - py * w[0]);
        }
        *closure = closure_error(kin->P, kin->ends, g, kin->centre0, rules);
    }
    for (int j = 0; j < 6; j++) screws[6 * K + j] = 0.0;
    return reference;
}

/* Rows (n x 6) of the program frame (about origin) in world coordinates into out (Program.world_screws):
 * [s; s0 + origin x s], moment entries at the rounding of the shift (8 eps (|origin| |s| + |s0|)) set to
 * zero; a copy when origin is zero. */
void world_rows(int n, const double *rows, const double *origin, double *out) {
    double ox = origin[0], oy = origin[1], oz = origin[2];
    int shifted = ox != 0.0 || oy != 0.0 || oz != 0.0;
    double onorm = sqrt(ox * ox + oy * oy + oz * oz);
    for (int k = 0; k < n; k++) {
        const double *x = rows + 6 * k;
        double *t = out + 6 * k;
        memcpy(t, x, sizeof(double) * 6);
        if (!shifted) continue;
        double size = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) * onorm +
                      sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5]);
        t[3] = x[3] + (oy * x[2] - oz * x[1]);
        t[4] = x[4] + (oz * x[0] - ox * x[2]);
        t[5] = x[5] + (ox * x[1] - oy * x[0]);
        for (int j = 3; j < 6; j++)
            if (fabs(t[j]) <= 8 * EPS * size) t[j] = 0.0;
    }
}

/* storm_core.screws._rank.length_scale of one system. */
double length_of(double length2, double own2, const Rules *rules) {
    if (length2 > own2 * rules->length_noise * rules->length_noise &&
        length2 > rules->absolute_length_noise * rules->absolute_length_noise)
        return sqrt(length2);
    double own = sqrt(own2);
    return own > 1.0 ? own : 1.0;
}

/* ----------------------------------------------------------------------------------------- buffers */

/* The buffer of obj as C-contiguous float64 (real != 0) or int64 items, at least count of them. */
int get(PyObject *obj, Buf *b, int writable, int real, Py_ssize_t count, const char *what) {
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, &b->view, flags) != 0) return -1;
    b->held = 1;
    const char *f = b->view.format ? b->view.format : "B";
    if (*f == '<' || *f == '=' || *f == '@') f++;
    int kind_ok = real ? strcmp(f, "d") == 0 : (strcmp(f, "q") == 0 || strcmp(f, "l") == 0);
    if (!kind_ok || b->view.itemsize != 8 || b->view.len < count * 8) {
        PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel: %s: expected at least %zd %s", what, count,
                     real ? "float64 items" : "int64 items");
        return -1;
    }
    return 0;
}

void release(Buf *bufs, int n) {
    for (int i = 0; i < n; i++)
        if (bufs[i].held) PyBuffer_Release(&bufs[i].view);
}

/* ----------------------------------------------------------------------------------- line screws */

/* line_screws(axis, anchor, steps, joints, lin, rev, coef, centre, out): row steps[i] of out (K x 6) set to
 * [r a; r (p - c) x a + h b] with a, p row joints[i] of axis and anchor (N x 3), b row lin[i] of axis,
 * r = rev[i], h = coef[i], c = centre (3): the hinge, slide and helical screws (STORM eq. 1) of a simulated
 * state from its joint axes and anchors, moments about c (storm_sim's MechanismReader). */
PyObject *line_screws_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o[9];
    if (!PyArg_ParseTuple(args, "OOOOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7], &o[8]))
        return NULL;
    Buf b[9];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o[0], &b[0], 0, 1, 0, "axis") || get(o[1], &b[1], 0, 1, 0, "anchor") || get(o[2], &b[2], 0, 0, 0, "steps"))
        goto done;
    Py_ssize_t n = b[2].view.len / 8, njnt = b[0].view.len / 24;
    if (b[1].view.len / 24 < njnt) njnt = b[1].view.len / 24;
    if (get(o[3], &b[3], 0, 0, n, "joints") || get(o[4], &b[4], 0, 0, n, "lin") || get(o[5], &b[5], 0, 1, n, "rev") ||
        get(o[6], &b[6], 0, 1, n, "coef") || get(o[7], &b[7], 0, 1, 3, "centre") || get(o[8], &b[8], 1, 1, 0, "out"))
        goto done;
    const double *axis = (const double *)b[0].view.buf, *anchor = (const double *)b[1].view.buf;
    const long long *steps = (const long long *)b[2].view.buf, *joints = (const long long *)b[3].view.buf,
                    *lin = (const long long *)b[4].view.buf;
    const double *rev = (const double *)b[5].view.buf, *coef = (const double *)b[6].view.buf,
                 *c = (const double *)b[7].view.buf;
    double *out = (double *)b[8].view.buf;
    Py_ssize_t rows = b[8].view.len / 48;
    for (Py_ssize_t i = 0; i < n; i++) {
        long long j = joints[i], l = lin[i], st = steps[i];
        if (j < 0 || j >= njnt || l < 0 || l >= njnt || st < 0 || st >= rows) {
            PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.line_screws: entry %zd out of range", i);
            goto done;
        }
        const double *a = axis + 3 * j, *q = anchor + 3 * j, *bb = axis + 3 * l;
        double p0 = q[0] - c[0], p1 = q[1] - c[1], p2 = q[2] - c[2], r = rev[i], h = coef[i];
        double *row = out + 6 * st;
        row[0] = r * a[0];
        row[1] = r * a[1];
        row[2] = r * a[2];
        row[3] = r * (p1 * a[2] - p2 * a[1]) + h * bb[0];
        row[4] = r * (p2 * a[0] - p0 * a[2]) + h * bb[1];
        row[5] = r * (p0 * a[1] - p1 * a[0]) + h * bb[2];
    }
    result = Py_None;
    Py_INCREF(result);
done:
    release(b, 9);
    return result;
}
