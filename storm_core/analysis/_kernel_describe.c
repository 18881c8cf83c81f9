/* storm_core.analysis._kernel: the readable bases of many screw systems in one call (describe).
 *
 * The same computation as the Python reference storm_core.screws._describe (read that first: this file
 * follows it function by function, with the same formulas and tolerances): a system A modulo a subsystem
 * C (C empty: a readable basis of A) is split into its pure part (s = 0) and one screw per remaining
 * direction (_split); the pure part beyond C's and the directions beyond C's in reduced row-echelon form
 * (_complement, _rref); the moments reduced modulo the pure part; a common point when the least-squares
 * residual allows one, else each screw on its own axis nearest the reference point; each screw described
 * (describe_screw): kind, point, unit direction, pitch, unit coordinates and its sentence. The readable
 * basis does not depend on the basis the SVDs happen to return, only on the span: the results are those
 * of the reference to rounding (tests/test_reading.py holds them together).
 * The SVDs are the kernel's one-sided Jacobi (svd in _kernel.c, for three columns): U Sigma = A V is all that
 * is needed
 * (u_j / sigma_j = A v_j / sigma_j^2). The sentences and their numbers: _kernel_text.c.
 * Screws are [s; s0] with s0 = r x s + h s (the paper's eq. 1); rows are row-major 6-vectors. */
#include "_kernel.h"

static const char *WORDS[3][3] = {
    {"force", "couple", "wrench"}, {"rotation", "translation", "twist"},
    {"zero-pitch screw", "infinite-pitch screw", "screw"}};
enum { WRENCH = 0, TWIST = 1 };

/* --------------------------------------------------------------------------------- described screws */

/* _clean: entries below print_zero max(scale, 1) are zero. */
static void clean(double *v, int n, double scale, const Reading *r) {
    double limit = r->print_zero * (scale > 1.0 ? scale : 1.0);
    for (int i = 0; i < n; i++)
        if (fabs(v[i]) < limit) v[i] = 0.0;
}

/* describe_screw(x, role, point): appends one described screw (point NULL: the axis point nearest the
 * origin). */
static int emit(Out *o, const double *x, const double *point) {
    if (o->count - o->first >= MAXD) return -1;
    const Reading *r = o->r;
    int at = o->count, kind;
    double *p = o->numbers + 6 * at, *u = p + 3, *unit = o->coords + 6 * at, h;
    double sx = x[0], sy = x[1], sz = x[2], mx = x[3], my = x[4], mz = x[5];
    double ns = sqrt(sx * sx + sy * sy + sz * sz), n0 = sqrt(mx * mx + my * my + mz * mz);
    Text t;
    t.n = 0;
    t.s[0] = 0;
    if (ns <= r->direction * (n0 > 1e-300 ? n0 : 1e-300) || ns == 0.0) {
        double n = n0 > 1e-300 ? n0 : 1e-300;
        for (int i = 0; i < 3; i++) {
            u[i] = n0 > 0 ? x[3 + i] / n0 : 0.0;
            p[i] = NAN;
        }
        clean(u, 3, 1.0, r);
        for (int i = 0; i < 6; i++) unit[i] = x[i] / n;
        clean(unit, 6, 1.0, r);
        kind = 1;
        h = INFINITY;
        put(&t, WORDS[o->role][1]);
        put(&t, o->role == WRENCH ? " about " : " along ");
        if (vec3(&t, u)) return -1;
    } else {
        u[0] = sx / ns, u[1] = sy / ns, u[2] = sz / ns;
        h = (u[0] * mx + u[1] * my + u[2] * mz) / ns;
        if (point) {
            memcpy(p, point, sizeof(double) * 3);
        } else {
            double n2 = ns * ns;
            p[0] = (sy * mz - sz * my) / n2, p[1] = (sz * mx - sx * mz) / n2, p[2] = (sx * my - sy * mx) / n2;
        }
        double scale = 1.0 + sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (int i = 0; i < 6; i++) unit[i] = x[i] / ns;
        clean(unit, 6, scale, r);
        clean(u, 3, 1.0, r);
        clean(p, 3, scale, r);
        if (fabs(h) <= r->zero_pitch * scale) {
            kind = 0;
            h = 0.0;
            put(&t, o->role == WRENCH ? "force " : o->role == TWIST ? "rotation about the axis " : "zero-pitch screw on the axis ");
        } else {
            kind = 2;
            put(&t, WORDS[o->role][2]);
            put(&t, " of pitch ");
            if (num(&t, h)) return -1;
            put(&t, " on the axis ");
        }
        put(&t, "through ");
        if (vec3(&t, p)) return -1;
        put(&t, " along ");
        if (vec3(&t, u)) return -1;
    }
    PyObject *s = PyUnicode_FromStringAndSize(t.s, t.n);
    if (!s) return -1;
    int i = at - o->first;
    o->texts[i] = s;
    o->kinds[i] = kind;
    o->pitches[i] = h;
    o->count++;
    return 0;
}

/* ------------------------------------------------------------------------------------ linear algebra */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *out) {
    out[0] = a[1] * b[2] - a[2] * b[1], out[1] = a[2] * b[0] - a[0] * b[2], out[2] = a[0] * b[1] - a[1] * b[0];
}

/* The SVD of the row-major k x 3 matrix a: singular values s (3, descending) and the rows of vh (3 x 3):
 * the kernel's svd (_kernel.c) with the reading's zero-column rule. */
static int svd3(int k, const double *a, const Reading *r, double *s, double *vh) {
    return svd(k, 3, a, r->zero_column, s, vh);
}

/* The number of singular values above tol max(1, s[0]) (_orth, _split). */
static int rank_of(const double *s, double tol) {
    double limit = tol * (s[0] > 1.0 ? s[0] : 1.0);
    int n = 0;
    while (n < 3 && s[n] > limit) n++;
    return n;
}

/* _orth: an orthonormal basis (returned count, rows into out) of the span of the k x 3 rows. */
static int orth(int k, const double *rows, const Reading *r, double *out) {
    if (k == 0) return 0;
    if (k == 1) {
        double n = sqrt(dot3(rows, rows));
        if (!(n > r->direction * (n > 1.0 ? n : 1.0))) return 0;
        for (int i = 0; i < 3; i++) out[i] = rows[i] / n;
        return 1;
    }
    double s[3], vh[9];
    if (svd3(k, rows, r, s, vh)) return -1;
    int n = rank_of(s, r->direction);
    memcpy(out, vh, sizeof(double) * 3 * (size_t)n);
    return n;
}

/* _complement: an orthonormal basis of the part of span(big) orthogonal to span(small) (orthonormal rows). */
static int complement(int nb, const double *big, int ns, const double *small, const Reading *r, double *out) {
    if (nb == 0) return 0;
    if (ns == 0) {
        memcpy(out, big, sizeof(double) * 3 * (size_t)nb);
        return nb;
    }
    int want = nb - ns;
    if (want <= 0) return 0;
    double proj[9], s[3], vh[9];
    for (int i = 0; i < nb; i++) {
        double *x = proj + 3 * i;
        memcpy(x, big + 3 * i, sizeof(double) * 3);
        for (int j = 0; j < ns; j++) {
            double c = dot3(big + 3 * i, small + 3 * j);
            for (int l = 0; l < 3; l++) x[l] -= c * small[3 * j + l];
        }
    }
    if (svd3(nb, proj, r, s, vh)) return -1;
    memcpy(out, vh, sizeof(double) * 3 * (size_t)want);
    return want;
}

/* _rref: reduced row-echelon form of n independent rows (n x 3, in place), each then unit; returns the
 * number of rows kept (pivots above tol). */
static int rref(int n, double *a, const Reading *r) {
    int lead = 0;
    for (int col = 0; col < 3 && lead < n; col++) {
        int piv = lead;
        for (int i = lead + 1; i < n; i++)
            if (fabs(a[3 * i + col]) > fabs(a[3 * piv + col])) piv = i; /* the first largest */
        if (fabs(a[3 * piv + col]) <= r->direction) continue;
        for (int l = 0; l < 3; l++) {
            double x = a[3 * lead + l];
            a[3 * lead + l] = a[3 * piv + l];
            a[3 * piv + l] = x;
        }
        double d = a[3 * lead + col];
        for (int l = 0; l < 3; l++) a[3 * lead + l] /= d;
        for (int i = 0; i < n; i++) {
            if (i == lead) continue;
            double f = a[3 * i + col];
            for (int l = 0; l < 3; l++) a[3 * i + l] -= f * a[3 * lead + l];
        }
        lead++;
    }
    for (int i = 0; i < lead; i++) {
        double *x = a + 3 * i, norm = sqrt(dot3(x, x));
        if (norm > 0)
            for (int l = 0; l < 3; l++) x[l] /= norm;
        clean(x, 3, 1.0, r);
    }
    return lead;
}

/* _least_squares: the minimum-norm solution x (3) of a x = b, a (m x 3), singular values at most the
 * direction tolerance (absolutely) zero: x = sum_j v_j ((a v_j) . b) / s_j^2. */
static int least_squares(int m, const double *a, const double *b, const Reading *r, double *x) {
    double s[3], vh[9];
    if (svd3(m, a, r, s, vh)) return -1;
    x[0] = x[1] = x[2] = 0.0;
    for (int j = 0; j < 3; j++) {
        if (!(s[j] > r->direction)) continue;
        double c = 0.0;
        for (int i = 0; i < m; i++) c += dot3(a + 3 * i, vh + 3 * j) * b[i];
        c /= s[j] * s[j];
        for (int l = 0; l < 3; l++) x[l] += c * vh[3 * j + l];
    }
    return 0;
}

/* _split: pure (np x 3, orthonormal directions of the screws of the span with s = 0), dirs (nd x 3, an
 * orthonormal basis of the s parts) and line (nd x 6, screws of the span with those s parts) of k rows. */
static int split(int k, const double *rows, const Reading *r, double *pure, int *np, double *dirs, int *nd,
                 double *line) {
    *np = *nd = 0;
    if (k == 0) return 0;
    if (k == 1) {
        double ns = sqrt(dot3(rows, rows));
        if (ns > r->direction * (ns > 1.0 ? ns : 1.0)) {
            for (int i = 0; i < 6; i++) line[i] = rows[i] / ns;
            memcpy(dirs, line, sizeof(double) * 3);
            *nd = 1;
            return 0;
        }
        *np = orth(1, rows + 3, r, pure);
        return 0;
    }
    double s3[3 * MAXR], m3[3 * MAXR], s[3], vh[9], w[MAXR]; /* w: (S v_j)_i */
    for (int i = 0; i < k; i++) {
        memcpy(s3 + 3 * i, rows + 6 * i, sizeof(double) * 3);
        memcpy(m3 + 3 * i, rows + 6 * i + 3, sizeof(double) * 3);
    }
    if (svd3(k, s3, r, s, vh)) return -1;
    int n = rank_of(s, r->direction);
    for (int j = 0; j < n; j++) { /* line_j = sum_i (S v_j)_i rows_i / s_j^2; the moments less it */
        double *l = line + 6 * j;
        memset(l, 0, sizeof(double) * 6);
        for (int i = 0; i < k; i++) {
            w[i] = dot3(s3 + 3 * i, vh + 3 * j);
            for (int c = 0; c < 6; c++) l[c] += w[i] * rows[6 * i + c];
        }
        for (int c = 0; c < 6; c++) l[c] /= s[j] * s[j];
        for (int i = 0; i < k; i++)
            for (int c = 0; c < 3; c++) m3[3 * i + c] -= w[i] * l[3 + c];
    }
    memcpy(dirs, vh, sizeof(double) * 3 * (size_t)n);
    *nd = n;
    if (n < k) { /* the pure part: the moments of the screws with s = 0 */
        int p = orth(k, m3, r, pure);
        if (p < 0) return -1;
        *np = p;
    }
    return 0;
}

/* _axis_point: the point nearest ref of the axis of [f; m] (f unit): the axis passes through f x (m - h f). */
static void axis_point(const double *f, const double *m, const double *ref, double *out) {
    double h = dot3(f, m), mm[3] = {m[0] - h * f[0], m[1] - h * f[1], m[2] - h * f[2]}, a[3];
    cross3(f, mm, a);
    double t = (ref[0] - a[0]) * f[0] + (ref[1] - a[1]) * f[1] + (ref[2] - a[2]) * f[2];
    for (int i = 0; i < 3; i++) out[i] = a[i] + t * f[i];
}

/* The matrix (row-major 3 x 3) of x -> v x x. */
static void skew(const double *v, double *out) {
    double m[9] = {0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0};
    memcpy(out, m, sizeof(m));
}

static void matvec(const double *a, const double *x, double *out) {
    for (int i = 0; i < 3; i++) out[i] = dot3(a + 3 * i, x);
}

/* The screws [f_j; p x f_j] through the common point p. */
static int through(Out *o, int n, const double *dirs, const double *p) {
    for (int j = 0; j < n; j++) {
        double x[6];
        memcpy(x, dirs + 3 * j, sizeof(double) * 3);
        cross3(p, dirs + 3 * j, x + 3);
        if (emit(o, x, p)) return -1;
    }
    return 0;
}

/* The screws [f_j; m_j], each on its own axis through the point nearest ref. */
static int own_axes(Out *o, int n, const double *dirs, const double *moments, const double *ref) {
    for (int j = 0; j < n; j++) {
        double x[6], p[3];
        memcpy(x, dirs + 3 * j, sizeof(double) * 3);
        memcpy(x + 3, moments + 3 * j, sizeof(double) * 3);
        axis_point(dirs + 3 * j, moments + 3 * j, ref, p);
        if (emit(o, x, p)) return -1;
    }
    return 0;
}

/* mats (n stacked 3 x 3), rhs (n x 3): p = ref + the least-squares solution of mats (p - ref) = rhs - mats ref,
 * and the largest residual entry |mats p - rhs|. */
static int common_point(int n, const double *mats, const double *rhs, const double *ref, const Reading *r,
                        double *p, double *res) {
    double b[9], d[3], y[3];
    for (int j = 0; j < n; j++) {
        matvec(mats + 9 * j, ref, y);
        for (int i = 0; i < 3; i++) b[3 * j + i] = rhs[3 * j + i] - y[i];
    }
    if (least_squares(3 * n, mats, b, r, d)) return -1;
    for (int i = 0; i < 3; i++) p[i] = ref[i] + d[i];
    *res = 0.0;
    for (int j = 0; j < n; j++) {
        matvec(mats + 9 * j, p, y);
        for (int i = 0; i < 3; i++)
            if (fabs(y[i] - rhs[3 * j + i]) > *res) *res = fabs(y[i] - rhs[3 * j + i]);
    }
    return 0;
}

static double largest(int n, const double *v) {
    double out = 0.0;
    for (int i = 0; i < n; i++)
        if (fabs(v[i]) > out) out = fabs(v[i]);
    return out;
}

/* _lines_described: [f_j; m_j] (unit f_j, no pure part) through a common point when there is one, else each
 * on its own axis nearest ref. */
static int lines(Out *o, int n, const double *dirs, const double *moments, const double *ref) {
    double scale = 1.0 + sqrt(dot3(ref, ref)) + largest(3 * n, moments), p[3], res;
    if (n == 1) {
        axis_point(dirs, moments, ref, p);
        double h = dot3(dirs, moments), big = largest(3, dirs);
        res = fabs(h) * big;
    } else {
        double mats[27], rhs[9];
        for (int j = 0; j < n; j++) {
            skew(dirs + 3 * j, mats + 9 * j);
            for (int i = 0; i < 3; i++) rhs[3 * j + i] = -moments[3 * j + i];
        }
        if (common_point(n, mats, rhs, ref, o->r, p, &res)) return -1;
    }
    if (res <= o->r->common_point * scale) return through(o, n, dirs, p);
    return own_axes(o, n, dirs, moments, ref);
}

/* describe_quotient: readable screws of span(a) (na rows) that with span(c) (nc rows) span it. */
int describe_one(Out *o, int na, const double *a, int nc, const double *c, const double *ref) {
    const Reading *r = o->r;
    double pure_a[9], dirs_a[9], line_a[18], pure_c[9], dirs_c[9], line_c[18], ext[9];
    int npa, nda, npc, ndc;
    if (split(na, a, r, pure_a, &npa, dirs_a, &nda, line_a) || split(nc, c, r, pure_c, &npc, dirs_c, &ndc, line_c))
        return -1;
    int ne = complement(npa, pure_a, npc, pure_c, r, ext);
    if (ne < 0) return -1;
    ne = rref(ne, ext, r);
    for (int j = 0; j < ne; j++) {
        double x[6] = {0.0, 0.0, 0.0, ext[3 * j], ext[3 * j + 1], ext[3 * j + 2]};
        if (emit(o, x, NULL)) return -1;
    }
    int nr = complement(nda, dirs_a, ndc, dirs_c, r, ext);
    if (nr < 0) return -1;
    nr = rref(nr, ext, r);
    if (nr == 0) return 0;
    double moments[9]; /* (ext dirs_a^T) line_a[:, 3:] */
    for (int j = 0; j < nr; j++)
        for (int i = 0; i < 3; i++) {
            double acc = 0.0;
            for (int l = 0; l < nda; l++) acc += dot3(ext + 3 * j, dirs_a + 3 * l) * line_a[6 * l + 3 + i];
            moments[3 * j + i] = acc;
        }
    if (npa == 0) return lines(o, nr, ext, moments, ref);
    double perp[9], mats[27], rhs[9], k[9], p[3], res, y[3];
    for (int i = 0; i < 3; i++)
        for (int l = 0; l < 3; l++) {
            double acc = 0.0;
            for (int q = 0; q < npa; q++) acc += pure_a[3 * q + i] * pure_a[3 * q + l];
            perp[3 * i + l] = (i == l ? 1.0 : 0.0) - acc;
        }
    for (int j = 0; j < nr; j++) {
        matvec(perp, moments + 3 * j, y); /* moments @ perp (perp symmetric) */
        memcpy(moments + 3 * j, y, sizeof(y));
    }
    double scale = 1.0 + sqrt(dot3(ref, ref)) + largest(3 * nr, moments);
    for (int j = 0; j < nr; j++) { /* perp (m_j + f_j x p) = 0 */
        skew(ext + 3 * j, k);
        for (int i = 0; i < 3; i++)
            for (int l = 0; l < 3; l++)
                mats[9 * j + 3 * i + l] = perp[3 * i] * k[l] + perp[3 * i + 1] * k[3 + l] + perp[3 * i + 2] * k[6 + l];
        matvec(perp, moments + 3 * j, y);
        for (int i = 0; i < 3; i++) rhs[3 * j + i] = -y[i];
    }
    if (common_point(nr, mats, rhs, ref, r, p, &res)) return -1;
    if (res <= r->common_point * scale) return through(o, nr, ext, p);
    for (int j = 0; j < nr; j++) { /* each its own best point p_j, the screw [f; m + couple] with it */
        double b[3], d[3], pj[3], turn[3], m[6], q[3];
        matvec(mats + 9 * j, ref, y);
        for (int i = 0; i < 3; i++) b[i] = rhs[3 * j + i] - y[i];
        if (least_squares(3, mats + 9 * j, b, r, d)) return -1;
        for (int i = 0; i < 3; i++) pj[i] = ref[i] + d[i];
        cross3(pj, ext + 3 * j, turn);
        for (int i = 0; i < 3; i++) y[i] = moments[3 * j + i] - turn[i];
        matvec(perp, y, q);
        memcpy(m, ext + 3 * j, sizeof(double) * 3);
        for (int i = 0; i < 3; i++) m[3 + i] = turn[i] + q[i];
        axis_point(m, m + 3, ref, pj);
        if (emit(o, m, pj)) return -1;
    }
    return 0;
}
