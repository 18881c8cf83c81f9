/* storm_core.analysis._kernel: a cable-driven serial chain at one configuration (storm_core.cables): its statics
 * (storm_core.cables._chain.cable_statics) and the numbers of its force closure
 * (storm_core.cables._closure: unit rows, the rank, the null space, the positive null vector in closed form),
 * with the formulas of the numpy code, in one call each. */
#include "_kernel.h"

/* ---------------------------------------------------------------------------------- cable statics */

/* cable_statics(sizes, ints, reals, q, rules, cable_ints, cable_reals, twists, ends, wrenches, structure)
 * The statics of a cable-driven serial chain at one configuration (storm_core.cables._chain.cable_statics,
 * the same formulas): the joint twists in world coordinates ([s; s0 + o x s], moment entries at the
 * rounding of the shift, 8 eps (|o| |s| + |s0|), cleared), the cables' end points moved with their links'
 * world poses (R (p - o) + t + o), the unit cable wrenches [u; p x u] (u from the attachment to the anchor,
 * p the attachment) and the structure matrix A[j, i] = w_j . m_i + v_j . u_i where cable i acts across
 * joint j (eq. 3), else 0.
 *   sizes, ints, reals, rules  the kinematics tables of run (_kernel.c)
 *   q            float64 (nq)
 *   cable_ints   int64 [m] | end steps (2 m: the anchors', then the attachments'; K: the base) | acts (K m)
 *   cable_reals  float64 origin (3) | reference end points (2 m 3) | zero_length
 *   twists (K 6), ends (2 m 3: anchors, then attachments), wrenches (m 6), structure (K m): float64 outputs
 * Returns -1, or the index of the first cable of zero length (|anchor - attachment| <= zero_length
 * max(1, |attachment|_inf)). */
PyObject *cable_statics_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o[11];
    if (!PyArg_ParseTuple(args, "OOOOOOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7], &o[8],
                          &o[9], &o[10]))
        return NULL;
    Buf b[11];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o[0], &b[0], 0, 0, 10, "sizes") != 0 || get(o[5], &b[5], 0, 0, 1, "cable_ints") != 0) goto done;
    const long long *sizes = (const long long *)b[0].view.buf, *ci = (const long long *)b[5].view.buf;
    int K = (int)sizes[0], P = (int)sizes[1], nq = (int)sizes[4], m = (int)ci[0];
    if (K < 0 || K > MAXK || P < 0 || P > MAXP || m < 1 || m > MAXK) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.cable_statics: sizes out of range");
        goto done;
    }
    if (get(o[1], &b[1], 0, 0, (K + 1) + K + 2 * P, "ints") != 0 ||
        get(o[2], &b[2], 0, 1, REALS(K), "reals") != 0 || get(o[3], &b[3], 0, 1, nq, "q") != 0 ||
        get(o[4], &b[4], 0, 1, N_RULES, "rules") != 0) goto done;
    release(&b[5], 1);
    b[5].held = 0;
    if (get(o[5], &b[5], 0, 0, 1 + 2 * m + (Py_ssize_t)K * m, "cable_ints") != 0 ||
        get(o[6], &b[6], 0, 1, 3 + 6 * m + 1, "cable_reals") != 0 || get(o[7], &b[7], 1, 1, 6 * K, "twists") != 0 ||
        get(o[8], &b[8], 1, 1, 6 * m, "ends") != 0 || get(o[9], &b[9], 1, 1, 6 * m, "wrenches") != 0 ||
        get(o[10], &b[10], 1, 1, (Py_ssize_t)K * m, "structure") != 0)
        goto done;
    ci = (const long long *)b[5].view.buf;
    const long long *coord = (const long long *)b[1].view.buf, *end_steps = ci + 1, *acts = ci + 1 + 2 * m;
    const double *table = (const double *)b[2].view.buf, *cr = (const double *)b[6].view.buf;
    Kinematics kin = {K, P, nq, coord, coord + K + 1, coord + 2 * K + 1, table, table + (K + 1) * 64,
                      table + (K + 1) * 64 + 6 * K, NULL};
    int bad = kinematics_bad(&kin);
    for (int i = 0; i < 2 * m; i++) bad |= end_steps[i] < 0 || end_steps[i] > K;
    if (bad) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.cable_statics: an index of the tables is out of range");
        goto done;
    }
    const double *rv = (const double *)b[4].view.buf, *origin = cr, *ref = cr + 3, zero_length = cr[3 + 6 * m];
    Rules rules = {rv[0], rv[1], rv[2], rv[3], rv[4], rv[5]};
    double *tw = (double *)b[7].view.buf, *ends = (double *)b[8].view.buf, *wr = (double *)b[9].view.buf;
    double *a = (double *)b[10].view.buf;
    double *screws = PyMem_RawMalloc(sizeof(double) * (size_t)(22 * (K + 1)));
    if (screws == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    double *g = screws + 6 * (K + 1), closure, ox = origin[0], oy = origin[1], oz = origin[2];
    kinematics_at(&kin, &rules, (const double *)b[3].view.buf, screws, g, &closure);
    world_rows(K, screws, origin, tw);
    for (int e = 0; e < 2 * m; e++) { /* R (p - o) + t + o */
        const double *gp = g + 16 * end_steps[e], *p = ref + 3 * e;
        for (int r = 0; r < 3; r++) {
            double shift = gp[4 * r + 3] + origin[r] - (gp[4 * r] * ox + gp[4 * r + 1] * oy + gp[4 * r + 2] * oz);
            ends[3 * e + r] = gp[4 * r] * p[0] + gp[4 * r + 1] * p[1] + gp[4 * r + 2] * p[2] + shift;
        }
    }
    long long short_cable = -1;
    for (int i = 0; i < m; i++) {
        const double *an = ends + 3 * i, *p = ends + 3 * (m + i);
        double d[3] = {an[0] - p[0], an[1] - p[1], an[2] - p[2]};
        double length = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), big = 1.0;
        for (int r = 0; r < 3; r++) big = fabs(p[r]) > big ? fabs(p[r]) : big;
        if (length <= zero_length * big && short_cable < 0) short_cable = i;
        double *w = wr + 6 * i, ux = d[0] / length, uy = d[1] / length, uz = d[2] / length;
        w[0] = ux;
        w[1] = uy;
        w[2] = uz;
        w[3] = p[1] * uz - p[2] * uy;
        w[4] = p[2] * ux - p[0] * uz;
        w[5] = p[0] * uy - p[1] * ux;
    }
    for (int j = 0; j < K; j++)
        for (int i = 0; i < m; i++) {
            const double *t = tw + 6 * j, *w = wr + 6 * i;
            double prod = (t[0] * w[3] + t[1] * w[4] + t[2] * w[5]) + (t[3] * w[0] + t[4] * w[1] + t[5] * w[2]);
            a[j * m + i] = acts[j * m + i] ? prod : 0.0;
        }
    PyMem_RawFree(screws);
    result = PyLong_FromLongLong(short_cable);
done:
    release(b, 11);
    return result;
}

/* ------------------------------------------------------------------------------------ force closure */

/* force_closure(a, n, m, tol, vertex_tol, zero_column, null_vector, numbers, zero_rows)
 * The numbers of storm_core.cables._closure._batch_force_closure for one structure matrix a (n x m,
 * row-major, m <= 6) whose null space has dimension 0, 1 or 2:
 *   unit rows   each row of a scaled to unit norm (rows of at most tol times the largest norm: zero;
 *               squares that may underflow: each row scaled by its largest entry first), as unit_rows;
 *   rank        the singular values (the kernel's SVD) above tol times the largest, of the first min(n, m);
 *   null vector the one with the largest min/max entry ratio (storm_core.cables._vertex.
 *               positive_null_direction: d = 1 the basis vector or its negative; d = 2 the vectors with two
 *               entries equal, one per pair, either sign), not yet normalized (zeros when none has its
 *               entries >= -vertex_tol).
 * Outputs: null_vector (m), numbers float64 [rank, smallest kept, largest dropped], zero_rows int64 (n).
 * Returns 0, 1 when the null space has more than two dimensions (the linear program does it), 2 when the
 * SVD did not converge. */
PyObject *force_closure_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_a, *o_vec, *o_num, *o_zero;
    int n, m;
    double tol, vertex_tol, zero_column;
    if (!PyArg_ParseTuple(args, "OiidddOOO", &o_a, &n, &m, &tol, &vertex_tol, &zero_column, &o_vec, &o_num,
                          &o_zero))
        return NULL;
    if (n < 1 || n > MAXR || m < 1 || m > 6) {
        PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.force_closure: shape (%d, %d) outside (1..%d, 1..6)",
                     n, m, MAXR);
        return NULL;
    }
    Buf b[4];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_a, &b[0], 0, 1, (Py_ssize_t)n * m, "a") != 0 || get(o_vec, &b[1], 1, 1, m, "null_vector") != 0 ||
        get(o_num, &b[2], 1, 1, 3, "numbers") != 0 || get(o_zero, &b[3], 1, 0, n, "zero_rows") != 0)
        goto done;
    const double *a = (const double *)b[0].view.buf;
    double *vec = (double *)b[1].view.buf, *num = (double *)b[2].view.buf;
    long long *zero = (long long *)b[3].view.buf;
    double unit[6 * MAXR], norms[MAXR], top = 0.0, low = INFINITY;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < m; j++) s += a[i * m + j] * a[i * m + j];
        norms[i] = sqrt(s);
        low = norms[i] < low ? norms[i] : low;
    }
    if (low < 1e-150) /* the squares may have underflowed: scale each row by its largest entry */
        for (int i = 0; i < n; i++) {
            double big = 0.0, s = 0.0;
            for (int j = 0; j < m; j++) big = fabs(a[i * m + j]) > big ? fabs(a[i * m + j]) : big;
            double div = big > 0.0 ? big : 1.0;
            for (int j = 0; j < m; j++) s += (a[i * m + j] / div) * (a[i * m + j] / div);
            norms[i] = big * sqrt(s);
        }
    for (int i = 0; i < n; i++) top = norms[i] > top ? norms[i] : top;
    for (int i = 0; i < n; i++) {
        zero[i] = norms[i] <= tol * top;
        for (int j = 0; j < m; j++) unit[i * m + j] = zero[i] ? 0.0 : a[i * m + j] / norms[i];
    }
    double sv[6], vh[36];
    int st = svd(n, m, unit, zero_column, sv, vh), count = n < m ? n : m, rank = 0;
    if (st != OK) {
        result = PyLong_FromLong(2);
        goto done;
    }
    double smax = sv[0] > 2.2250738585072014e-308 ? sv[0] : 2.2250738585072014e-308, rel[6];
    for (int i = 0; i < count; i++) {
        rel[i] = sv[i] / smax;
        rank += rel[i] > tol;
    }
    num[0] = rank;
    num[1] = rank > 0 ? rel[rank - 1] : INFINITY;
    num[2] = rank < count ? rel[rank] : 0.0;
    int d = m - rank;
    for (int j = 0; j < m; j++) vec[j] = 0.0;
    if (d > 2) {
        result = PyLong_FromLong(1);
        goto done;
    }
    if (d > 0) {
        const double *basis = vh + m * rank; /* the null space: rows rank.. of vh (basis[c * m + r]: N[r][c]) */
        double best = -INFINITY, best_top = 1.0, coef[2] = {0.0, 0.0};
        int pairs = d == 1 ? 1 : m * (m - 1) / 2;
        for (int sign = 0; sign < 2; sign++)
            for (int p = 0, i = 0, k = 1; p < pairs; p++) {
                double c[2];
                if (d == 1) {
                    c[0] = sign ? -1.0 : 1.0;
                    c[1] = 0.0;
                } else { /* u = quarter turn of n_i - n_k: (-(y), x) */
                    double x = basis[i] - basis[k], y = basis[m + i] - basis[m + k];
                    c[0] = sign ? y : -y;
                    c[1] = sign ? -x : x;
                    if (++k == m) {
                        i++;
                        k = i + 1;
                    }
                }
                double lo = INFINITY, hi = -INFINITY;
                for (int r = 0; r < m; r++) {
                    double v = basis[r] * c[0] + (d == 2 ? basis[m + r] * c[1] : 0.0);
                    lo = v < lo ? v : lo;
                    hi = v > hi ? v : hi;
                }
                double ratio = hi > vertex_tol ? lo / hi : -INFINITY;
                if (ratio > best) {
                    best = ratio;
                    best_top = hi;
                    coef[0] = c[0];
                    coef[1] = c[1];
                }
            }
        double scale = best >= -vertex_tol ? 1.0 / (isfinite(best) ? best_top : 1.0) : 0.0;
        for (int r = 0; r < m; r++)
            vec[r] = (basis[r] * coef[0] + (d == 2 ? basis[m + r] * coef[1] : 0.0)) * scale;
    }
    result = PyLong_FromLong(0);
done:
    release(b, 4);
    return result;
}

/* ------------------------------------------------------------------------------- least tensions */

/* x (k) with mat x = rhs (mat k x k row-major, copied) by Gaussian elimination with partial pivoting, and
 * its determinant (the product of the pivots, signed) into *det. */
static void solve_square(int k, const double *mat, const double *rhs, double *x, double *det) {
    double a[36], b[6];
    memcpy(a, mat, sizeof(double) * (size_t)(k * k));
    memcpy(b, rhs, sizeof(double) * (size_t)k);
    double d = 1.0;
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int r = c + 1; r < k; r++)
            if (fabs(a[r * k + c]) > fabs(a[p * k + c])) p = r;
        if (p != c) {
            for (int j = 0; j < k; j++) {
                double t = a[c * k + j];
                a[c * k + j] = a[p * k + j];
                a[p * k + j] = t;
            }
            double t = b[c];
            b[c] = b[p];
            b[p] = t;
            d = -d;
        }
        d *= a[c * k + c];
        if (a[c * k + c] == 0.0) {
            *det = 0.0;
            return;
        }
        for (int r = c + 1; r < k; r++) {
            double f = a[r * k + c] / a[c * k + c];
            for (int j = c; j < k; j++) a[r * k + j] -= f * a[c * k + j];
            b[r] -= f * b[c];
        }
    }
    for (int c = k - 1; c >= 0; c--) {
        double s = b[c];
        for (int j = c + 1; j < k; j++) s -= a[c * k + j] * x[j];
        x[c] = s / a[c * k + c];
    }
    *det = d;
}

/* tensions(a, n, m, tau, lo, hi, row_tol, vertex_tol, singular_det, t, numbers)
 * storm_core.cables._tensions.distribute with method "auto" for one system whose candidate vertices are few
 * (storm_core.cables._vertex.least_tension_vertex): rows of a (n x m, m <= 6, n <= m) scaled to unit norm
 * (rows of at most row_tol times the largest: zero, their torque kept), tensions scaled by max hi; every
 * vertex (n basic tensions solving the rows, the others at a bound: bases in itertools.combinations
 * order, bound choices in itertools.product order; |det| <= singular_det: not a vertex) within the
 * bounds (vertex_tol) is a candidate, the least total wins (the first of equal ones), clipped to the
 * bounds. Outputs: t (m), numbers [feasible, residual max_j |(A t - tau)_j|]. Returns 0, or 1 for a row
 * whose squares may underflow (left to the numpy path). */
PyObject *tensions_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_a, *o_tau, *o_lo, *o_hi, *o_t, *o_num;
    int n, m;
    double row_tol, vertex_tol, singular_det;
    if (!PyArg_ParseTuple(args, "OiiOOOdddOO", &o_a, &n, &m, &o_tau, &o_lo, &o_hi, &row_tol, &vertex_tol,
                          &singular_det, &o_t, &o_num))
        return NULL;
    if (m < 1 || m > 6 || n < 1 || n > m) {
        PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.tensions: shape (%d, %d) outside 1 <= n <= m <= 6", n, m);
        return NULL;
    }
    Buf b[6];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_a, &b[0], 0, 1, (Py_ssize_t)n * m, "a") != 0 || get(o_tau, &b[1], 0, 1, n, "tau") != 0 ||
        get(o_lo, &b[2], 0, 1, m, "lo") != 0 || get(o_hi, &b[3], 0, 1, m, "hi") != 0 ||
        get(o_t, &b[4], 1, 1, m, "t") != 0 || get(o_num, &b[5], 1, 1, 2, "numbers") != 0)
        goto done;
    const double *a = (const double *)b[0].view.buf, *tau = (const double *)b[1].view.buf;
    const double *lo0 = (const double *)b[2].view.buf, *hi0 = (const double *)b[3].view.buf;
    double *t = (double *)b[4].view.buf, *num = (double *)b[5].view.buf;
    double unit[36], norms[6], rhs[6], lo[6], hi[6], top = 0.0, scale = 0.0;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < m; j++) s += a[i * m + j] * a[i * m + j];
        norms[i] = sqrt(s);
        top = norms[i] > top ? norms[i] : top;
        if (norms[i] < 1e-150) { /* squares that may have underflowed: the numpy path rescales them */
            result = PyLong_FromLong(1);
            goto done;
        }
    }
    for (int j = 0; j < m; j++) scale = hi0[j] > scale ? hi0[j] : scale;
    for (int j = 0; j < m; j++) {
        lo[j] = lo0[j] / scale;
        hi[j] = hi0[j] / scale;
    }
    for (int i = 0; i < n; i++) {
        int zero = norms[i] <= row_tol * top;
        for (int j = 0; j < m; j++) unit[i * m + j] = zero ? 0.0 : a[i * m + j] / norms[i];
        rhs[i] = tau[i] / (zero ? 1.0 : norms[i]) / scale;
    }
    int basic[6], rest[6], k = m - n, found = 0;
    double best = INFINITY, best_t[6];
    /* the n-subsets in lexicographic (itertools.combinations) order */
    for (int i = 0; i < n; i++) basic[i] = i;
    for (;;) {
        int r = 0;
        for (int j = 0, bi = 0; j < m; j++) {
            if (bi < n && basic[bi] == j) bi++;
            else rest[r++] = j;
        }
        double cols[36];
        for (int row = 0; row < n; row++)
            for (int c = 0; c < n; c++) cols[row * n + c] = unit[row * m + basic[c]];
        for (int v = 0; v < (1 << k); v++) { /* itertools.product((0, 1), repeat=k): the first slowest */
            double fixed[6], sum = 0.0, rv[6], x[6], det;
            for (int j = 0; j < k; j++) {
                int upper = (v >> (k - 1 - j)) & 1;
                fixed[j] = lo[rest[j]] + upper * (hi[rest[j]] - lo[rest[j]]);
            }
            for (int row = 0; row < n; row++) {
                double s = 0.0;
                for (int j = 0; j < k; j++) s += unit[row * m + rest[j]] * fixed[j];
                rv[row] = rhs[row] - s;
            }
            solve_square(n, cols, rv, x, &det);
            if (!(fabs(det) > singular_det)) continue;
            int ok = 1;
            double cost = 0.0;
            for (int c = 0; c < n; c++) {
                ok &= x[c] >= lo[basic[c]] - vertex_tol && x[c] <= hi[basic[c]] + vertex_tol;
                cost += x[c];
            }
            for (int j = 0; j < k; j++) sum += fixed[j];
            cost += sum;
            if (ok && cost < best) {
                best = cost;
                found = 1;
                for (int c = 0; c < n; c++) best_t[basic[c]] = x[c];
                for (int j = 0; j < k; j++) best_t[rest[j]] = fixed[j];
            }
        }
        int i = n - 1; /* the next subset */
        while (i >= 0 && basic[i] == m - n + i) i--;
        if (i < 0) break;
        basic[i]++;
        for (int j = i + 1; j < n; j++) basic[j] = basic[j - 1] + 1;
    }
    double residual = 0.0;
    for (int j = 0; j < m; j++) {
        double v = found ? best_t[j] : NAN;
        v = v < lo[j] ? lo[j] : (v > hi[j] ? hi[j] : v);
        v *= scale;
        t[j] = v < lo0[j] ? lo0[j] : (v > hi0[j] ? hi0[j] : v);
    }
    for (int i = 0; i < n && found; i++) {
        double s = 0.0;
        for (int j = 0; j < m; j++) s += a[i * m + j] * t[j];
        residual = fabs(s - tau[i]) > residual ? fabs(s - tau[i]) : residual;
    }
    num[0] = found;
    num[1] = found ? residual : NAN;
    result = PyLong_FromLong(0);
done:
    release(b, 6);
    return result;
}
