/* storm_core.analysis._kernel: the single-configuration analysis (storm_core.analysis._single) in one C call.
 *
 * The same computation as the reference path storm_core.analysis._run._run with method "svd" on one
 * configuration (read that first: this file follows it step by step, with the same formulas; the tree
 * products run parent first), sub-loops included. Every tolerance comes from the caller (Rules below).
 *   kinematics   the screws and poses of every step and the closure residual (_kernel_kin.c);
 *   sub-loops    each branch's reciprocal, then the reciprocal of their span: the intersection of
 *                the branch twist systems (storm_core.analysis._run._subloops; the Delta's parallelograms);
 *   legs         the reciprocal of the joint screws and sub-loop twists: normalized (storm_core.screws._rank:
 *                centre, length scale, unit rows with the halves swapped, by the rule of
 *                _rank.normalized_columns and _rank.length_scale), the SVD
 *                (one-sided Jacobi, below), the rank decision, the null space turned by canonical_null's
 *                rule, mapped back to unit screws (_rank.restored_rows);
 *   platform     the same on the stacked leg constraints, and once more with the three couples added
 *                (the rotation count).
 * The SVD is this file's own (one-sided Jacobi: a LAPACK call costs ~6 us on these 6-column matrices,
 * eight of them most of the analysis); tests/test_kernel.py checks it against numpy's, and
 * tests/test_single_analysis.py the whole against the reference path.
 *
 * Screws are [s; s0] with s0 = r x s + h s (the paper's eq. 1); rows are row-major 6-vectors.
 * No numpy headers: arrays arrive through the buffer protocol (C-contiguous float64 / int64).
 */
#include "_kernel.h"

/* ---------------------------------------------------------------------------------------------- SVD */

#define MAX_SWEEPS 60

/* Singular values s (n of them, descending) and right singular vectors (the rows of vh, n x n row-major:
 * numpy's vh) of the row-major m x n matrix a (n <= 6, m <= MAXR), by one-sided Jacobi (Hestenes):
 * plane rotations V of the columns of a until every pair is orthogonal to rounding (|a_p . a_q| <=
 * m eps |a_p| |a_q|, the rounding of the dot product; columns below zero_column |A| count as zero); then
 * A V = U S with S the column norms. When m < n the last n - m values are zero to rounding (only the
 * first min(m, n) are a matrix's singular values, as LAPACK returns them). Jacobi
 * computes the small singular values to high relative accuracy (Demmel & Veselic 1992). Returns OK or
 * NOT_CONVERGED (no convergence in MAX_SWEEPS sweeps, or a non-finite entry). */
int svd(int m, int n, const double *a, double zero_column, double *s, double *vh) {
    double col[6 * MAXR], v[36], norm2[6];
    int perm[6];
    double amax = 0.0; /* scaled to entries below 1 (squares neither overflow nor underflow early) */
    for (int i = 0; i < m * n; i++) {
        if (!isfinite(a[i])) return NOT_CONVERGED;
        if (fabs(a[i]) > amax) amax = fabs(a[i]);
    }
    int exponent = 0; /* amax = f 2^exponent, f in [0.5, 1): scaling by 2^-exponent is exact */
    frexp(amax, &exponent);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++) col[j * m + i] = ldexp(a[i * n + j], -exponent);
    for (int i = 0; i < n * n; i++) v[i] = (i % (n + 1) == 0) ? 1.0 : 0.0; /* v[j * n + i]: V[i][j] */
    /* columns below zero_column |A| count as zero: rotations shrink the null columns on and on, into
     * underflow, where the orthogonality test means nothing */
    double frob2 = 0.0;
    for (int i = 0; i < m * n; i++) frob2 += col[i] * col[i];
    double floor2 = frob2 * zero_column * zero_column;
    int converged = 0;
    double orthogonal = EPS * (double)m;
    for (int sweep = 0; sweep < MAX_SWEEPS && !converged; sweep++) {
        converged = 1;
        for (int p = 0; p < n - 1; p++)
            for (int q = p + 1; q < n; q++) {
                double *x = col + p * m, *y = col + q * m, alpha = 0.0, beta = 0.0, gamma = 0.0;
                for (int i = 0; i < m; i++) {
                    alpha += x[i] * x[i];
                    beta += y[i] * y[i];
                    gamma += x[i] * y[i];
                }
                if (alpha <= floor2 || beta <= floor2 || !(fabs(gamma) > orthogonal * sqrt(alpha) * sqrt(beta)))
                    continue;
                converged = 0;
                double zeta = (beta - alpha) / (2.0 * gamma);
                double t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + hypot(1.0, zeta));
                double c = 1.0 / sqrt(1.0 + t * t), sn = c * t;
                for (int i = 0; i < m; i++) {
                    double xi = x[i], yi = y[i];
                    x[i] = c * xi - sn * yi;
                    y[i] = sn * xi + c * yi;
                }
                double *vp = v + p * n, *vq = v + q * n;
                for (int i = 0; i < n; i++) {
                    double xi = vp[i], yi = vq[i];
                    vp[i] = c * xi - sn * yi;
                    vq[i] = sn * xi + c * yi;
                }
            }
    }
    if (!converged) return NOT_CONVERGED;
    for (int j = 0; j < n; j++) {
        double acc = 0.0;
        for (int i = 0; i < m; i++) acc += col[j * m + i] * col[j * m + i];
        norm2[j] = acc;
        perm[j] = j;
    }
    for (int j = 1; j < n; j++) { /* insertion sort, descending (stable) */
        int k = perm[j], i = j - 1;
        while (i >= 0 && norm2[perm[i]] < norm2[k]) {
            perm[i + 1] = perm[i];
            i--;
        }
        perm[i + 1] = k;
    }
    for (int j = 0; j < n; j++) {
        s[j] = ldexp(sqrt(norm2[perm[j]]), exponent);
        memcpy(vh + j * n, v + perm[j] * n, sizeof(double) * (size_t)n);
    }
    return OK;
}

/* Order, smallest kept and largest dropped relative singular value of sv[0..count) (descending), as
 * _recip._svd_small decides them. */
static int decide(const double *sv, int count, double tol, int *order, double *kept, double *dropped) {
    double smax = count ? sv[0] : 0.0;
    if (!(smax > 0.0)) {
        if (smax != smax) return NOT_CONVERGED;
        *order = 0;
        *kept = INFINITY;
        *dropped = 0.0;
        return OK;
    }
    int o = 0;
    while (o < count && sv[o] / smax > tol) o++;
    *order = o;
    *kept = sv[o - 1] / smax;
    *dropped = o < count ? sv[o] / smax : 0.0;
    return OK;
}

/* canonical_null's turn of a null-space basis null (c x 6, row-major) in place: by U^T, U the left
 * singular vectors of its first halves, when c >= 2 (_rank.canonical_null). */
static int turn(int c, double *null, const Rules *rules) {
    if (c < 2) return OK;
    double first_t[3 * 6], sv[6], w[36], out[36];
    for (int i = 0; i < c; i++) /* the first halves, transposed (3 x c): its right singular vectors are U */
        for (int j = 0; j < 3; j++) first_t[j * c + i] = null[i * 6 + j];
    int st = svd(3, c, first_t, rules->svd_zero_column, sv, w);
    if (st != OK) return st;
    for (int i = 0; i < c; i++) /* row i of U^T null: U's column i is w's row i */
        for (int j = 0; j < 6; j++) {
            double acc = 0.0;
            for (int r = 0; r < c; r++) acc += w[i * c + r] * null[r * 6 + j];
            out[i * 6 + j] = acc;
        }
    memcpy(null, out, sizeof(double) * (size_t)(c * 6));
    return OK;
}

/* Normalized null vectors (rows y = [f; m^]) mapped back to world unit screws (_rank.restored_rows):
 * [f; L m^ + c x f], entries below HAT_ZERO cleared first, entries at the rounding of the map or below
 * 4 eps of the largest cleared after, then unit direction (or unit moment). Writes rows to out. */
static void restore(int rows, const double *null, const double *c, double length, const Rules *rules,
                    double *out) {
    double cx = c[0], cy = c[1], cz = c[2];
    double csize = sqrt(cx * cx + cy * cy + cz * cz);
    for (int i = 0; i < rows; i++) {
        double y[6], row[6], mag[6];
        for (int j = 0; j < 6; j++) {
            double v = null[i * 6 + j];
            y[j] = (v >= rules->hat_zero || v <= -rules->hat_zero) ? v : 0.0;
        }
        double a = y[0], b = y[1], d = y[2], e = y[3], f = y[4], g = y[5];
        row[0] = a;
        row[1] = b;
        row[2] = d;
        row[3] = e * length + (cy * d - cz * b);
        row[4] = f * length + (cz * a - cx * d);
        row[5] = g * length + (cx * b - cy * a);
        double big = 0.0;
        for (int j = 0; j < 6; j++) {
            mag[j] = fabs(row[j]);
            if (mag[j] > big) big = mag[j];
        }
        double rounding = csize * sqrt(a * a + b * b + d * d) + length * sqrt(e * e + f * f + g * g);
        double limit = 4 * EPS * big;
        if (8 * EPS * rounding > limit) limit = 8 * EPS * rounding;
        for (int j = 0; j < 6; j++) row[j] = mag[j] > limit ? row[j] : 0.0;
        double sn = row[0] * row[0] + row[1] * row[1] + row[2] * row[2];
        double mn = row[3] * row[3] + row[4] * row[4] + row[5] * row[5];
        double scale = 1.0 / sqrt(sn > 0.0 ? sn : mn > 0.0 ? mn : 1.0);
        for (int j = 0; j < 6; j++) out[i * 6 + j] = row[j] * scale;
    }
}

/* Normalized rows (halves swapped, unit) of the system rows (n x 6), its centre and length scale
 * (_rank.normalized_columns). */
static void platform_hat(int n, const double *rows, double *hat, double *centre, double *length,
                         const Rules *rules) {
    double inv[MAXR], own[MAXR], px = 0.0, py = 0.0, pz = 0.0;
    int cnt = 0;
    for (int i = 0; i < n; i++) {
        const double *r = rows + 6 * i;
        double sx = r[0], sy = r[1], sz = r[2], mx = r[3], my = r[4], mz = r[5];
        double ss = sx * sx + sy * sy + sz * sz, s0s0 = mx * mx + my * my + mz * mz;
        inv[i] = (ss > rules->finite_pitch_ratio * s0s0 && ss > 0.0) ? 1.0 / ss : 0.0;
        if (inv[i] != 0.0) {
            cnt++;
            px += (sy * mz - sz * my) * inv[i];
            py += (sz * mx - sx * mz) * inv[i];
            pz += (sx * my - sy * mx) * inv[i];
        }
        own[i] = s0s0 * inv[i];
    }
    double denom = 1.0 / (cnt > 1 ? cnt : 1);
    double cx = px * denom, cy = py * denom, cz = pz * denom;
    double length2 = 0.0, own2 = cx * cx + cy * cy + cz * cz;
    for (int i = 0; i < n; i++) {
        const double *r = rows + 6 * i;
        double sx = r[0], sy = r[1], sz = r[2];
        double hx = r[3] - (cy * sz - cz * sy), hy = r[4] - (cz * sx - cx * sz), hz = r[5] - (cx * sy - cy * sx);
        length2 += (hx * hx + hy * hy + hz * hz) * inv[i];
        if (own[i] > own2) own2 = own[i];
        double *h = hat + 6 * i;
        h[0] = hx;
        h[1] = hy;
        h[2] = hz;
        h[3] = sx;
        h[4] = sy;
        h[5] = sz;
    }
    double len = length_of(length2 * denom, own2, rules);
    for (int i = 0; i < n; i++) {
        double *h = hat + 6 * i;
        double hx = h[0] / len, hy = h[1] / len, hz = h[2] / len;
        double norm = sqrt(hx * hx + hy * hy + hz * hz + h[3] * h[3] + h[4] * h[4] + h[5] * h[5]);
        norm = norm > 0.0 ? norm : 1.0;
        h[0] = hx / norm;
        h[1] = hy / norm;
        h[2] = hz / norm;
        h[3] /= norm;
        h[4] /= norm;
        h[5] /= norm;
    }
    centre[0] = cx;
    centre[1] = cy;
    centre[2] = cz;
    *length = len;
}

/* The reciprocal system of the n rows (n x 6, zero rows allowed; none: the 0-system) as _recip does it
 * with method "svd": normalized (platform_hat), decomposed, the order decided, the null space turned
 * and mapped back; out (6 x 6) gets its 6 - order unit screws, then zero rows. */
static int reciprocal(int n, const double *rows, double tol, const Rules *rules, int *order, double *kept,
                      double *dropped, double *out) {
    static const double zero_row[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (n > MAXR) return TOO_LARGE;
    if (n == 0) { /* as one zero row */
        rows = zero_row;
        n = 1;
    }
    double hat[MAXR * 6], c[3], len, sv[6], vh[36];
    int st;
    platform_hat(n, rows, hat, c, &len, rules);
    if ((st = svd(n, 6, hat, rules->svd_zero_column, sv, vh)) != OK || (st = decide(sv, n < 6 ? n : 6, tol, order, kept, dropped)) != OK)
        return st;
    int nc = 6 - *order;
    if ((st = turn(nc, vh + 6 * *order, rules)) != OK) return st;
    restore(nc, vh + 6 * *order, c, len, rules, out);
    memset(out + 6 * nc, 0, sizeof(double) * (size_t)(6 * (6 - nc)));
    return OK;
}

/* ------------------------------------------------------------------------------------------- entry */

/* run(sizes, ints, reals, q, tol, rules, screws, poses, constraints, twists, subs, iout, fout)
 *   sizes  int64 [K, P, L, k, nq, NB, NS, NBS, NSB, NLS]
 *   ints   int64 coord (K + 1) | parent (K; base = K) | closure ends (2P; base = K)
 *                | leg joint rows (L k, padded with K) | branch offsets (NB + 1) | branch steps (NBS)
 *                | sub-loop offsets (NS + 1) | sub-loop branches (NSB) | leg offsets (L + 1)
 *                | leg sub-loops (NLS)
 *   reals  float64 Q ((K + 1) 64) | screws at the reference (6K) | centre (3) | origin (3)
 *   q      float64 (nq)
 *   tol    the relative tolerance of every rank decision
 *   rules  float64 (N_RULES): the other tolerances, the fields of Rules in order
 *   screws, poses, constraints, twists, subs: float64 outputs ((K + 1) 6, (K + 1) 16, L 36: each leg's
 *          constraint wrenches, then zero rows, 36: the platform twists, then zero rows, 36 max(NS, 1): each
 *          sub-loop's twist system, the intersection of its branches')
 *   iout   int64 output (4 + 2 L + NS): plat_order, rotations, 6 - plat_order, reference, leg_order (L),
 *          leg_idle (L), sub_order (NS)
 *   fout   float64 output (3 + 2 L): closure, plat_kept, plat_dropped, leg_kept (L), leg_dropped (L)
 *   world  float64 output (6 + 6 L rows of 6): in world coordinates (Program.world_screws) the platform
 *          twists (6 - plat_order rows), then from row 6 the leg constraint wrenches stacked
 * Returns the status: 0 ok, 2 the SVD did not converge, 3 sizes beyond this kernel's (the reference path
 * does it). */
static PyObject *run(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_sizes, *o_ints, *o_reals, *o_q, *o_rules, *o_screws, *o_poses, *o_con, *o_tw, *o_subs, *o_iout;
    PyObject *o_fout, *o_world;
    double tol;
    if (!PyArg_ParseTuple(args, "OOOOdOOOOOOOOO", &o_sizes, &o_ints, &o_reals, &o_q, &tol, &o_rules, &o_screws,
                          &o_poses, &o_con, &o_tw, &o_subs, &o_iout, &o_fout, &o_world))
        return NULL;
    Buf b[13];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_sizes, &b[0], 0, 0, 10, "sizes") != 0) goto done;
    const long long *sizes = (const long long *)b[0].view.buf;
    int K = (int)sizes[0], P = (int)sizes[1], L = (int)sizes[2], kk = (int)sizes[3], nq = (int)sizes[4];
    int NB = (int)sizes[5], NS = (int)sizes[6], NBS = (int)sizes[7], NSB = (int)sizes[8], NLS = (int)sizes[9];
    if (K < 0 || K > MAXK || P < 0 || P > MAXP || L < 1 || L > MAXL || kk < 1 || kk > MAXR ||
        6 * L + 3 > MAXR || NB < 0 || NB > MAXS || NS < 0 || NS > MAXS || NBS < 0 || NBS > 8 * MAXK || NSB < 0 ||
        NSB > MAXS || NLS < 0 || NLS > MAXS) {
        result = PyLong_FromLong(TOO_LARGE);
        goto done;
    }
    Py_ssize_t n_ints = (K + 1) + K + 2 * P + L * kk + (NB + 1) + NBS + (NS + 1) + NSB + (L + 1) + NLS;
    if (get(o_ints, &b[1], 0, 0, n_ints, "ints") != 0) goto done;
    if (get(o_reals, &b[2], 0, 1, REALS(K), "reals") != 0) goto done;
    if (get(o_rules, &b[9], 0, 1, N_RULES, "rules") != 0) goto done;
    if (get(o_q, &b[3], 0, 1, nq, "q") != 0) goto done;
    if (get(o_screws, &b[4], 1, 1, (K + 1) * 6, "screws") != 0) goto done;
    if (get(o_poses, &b[5], 1, 1, (K + 1) * 16, "poses") != 0) goto done;
    if (get(o_con, &b[6], 1, 1, 36 * L, "constraints") != 0) goto done;
    if (get(o_tw, &b[7], 1, 1, 36, "twists") != 0) goto done;
    if (get(o_subs, &b[8], 1, 1, 36 * (NS > 1 ? NS : 1), "subs") != 0) goto done;
    if (get(o_iout, &b[10], 1, 0, 4 + 2 * L + NS, "iout") != 0) goto done;
    if (get(o_fout, &b[11], 1, 1, 3 + 2 * L, "fout") != 0) goto done;
    if (get(o_world, &b[12], 1, 1, 36 + 36 * L, "world") != 0) goto done;

    const long long *coord = (const long long *)b[1].view.buf;
    const long long *parent = coord + (K + 1);
    const long long *ends = parent + K;
    const long long *leg_index = ends + 2 * P;
    const long long *branch_off = leg_index + L * kk, *branch_steps = branch_off + NB + 1;
    const long long *sub_off = branch_steps + NBS, *sub_branches = sub_off + NS + 1;
    const long long *leg_off = sub_branches + NSB, *leg_subs = leg_off + L + 1;
    const double *table = (const double *)b[2].view.buf;
    const double *screws0 = table + (K + 1) * 64;
    const double *centre0 = screws0 + 6 * K;
    const double *rv = (const double *)b[9].view.buf;
    Rules rules = {rv[0], rv[1], rv[2], rv[3], rv[4], rv[5]};
    const double *q = (const double *)b[3].view.buf;
    double *screws = (double *)b[4].view.buf, *g = (double *)b[5].view.buf;
    double *blocks = (double *)b[6].view.buf, *tw = (double *)b[7].view.buf, *subs = (double *)b[8].view.buf;
    double con[MAXR * 6]; /* the leg constraint wrenches stacked */
    long long *iout = (long long *)b[10].view.buf;
    double *fout = (double *)b[11].view.buf;
    /* the tables come from storm_core.analysis._single.plan_of; checked anyway, so that no index reads outside */
    Kinematics kin = {K, P, nq, coord, parent, ends, table, screws0, centre0, NULL};
    int bad = kinematics_bad(&kin);
    for (int i = 0; i < L * kk; i++) bad |= leg_index[i] < 0 || leg_index[i] > K;
    bad |= branch_off[0] != 0 || branch_off[NB] != NBS || sub_off[0] != 0 || sub_off[NS] != NSB || leg_off[0] != 0 ||
           leg_off[L] != NLS;
    for (int i = 0; i < NB; i++) bad |= branch_off[i + 1] < branch_off[i] || branch_off[i + 1] - branch_off[i] > MAXR;
    for (int i = 0; i < NS; i++) bad |= sub_off[i + 1] < sub_off[i] || 6 * (sub_off[i + 1] - sub_off[i]) > MAXR;
    for (int i = 0; i < L; i++) bad |= leg_off[i + 1] < leg_off[i] || kk + 6 * (leg_off[i + 1] - leg_off[i]) > MAXR;
    for (int i = 0; i < NBS; i++) bad |= branch_steps[i] < 0 || branch_steps[i] >= K;
    for (int i = 0; i < NSB; i++) bad |= sub_branches[i] < 0 || sub_branches[i] >= NB;
    for (int i = 0; i < NLS; i++) bad |= leg_subs[i] < 0 || leg_subs[i] >= NS;
    if (bad) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel: an index of the tables is out of range");
        goto done;
    }

    double closure;
    int reference = kinematics_at(&kin, &rules, q, screws, g, &closure);

    /* sub-loops: the intersection of the branch twist systems, the reciprocal of the span of their
     * reciprocals (_run) */
    int st, sub_order[MAXS], branch_rank[MAXS];
    double kept_unused, dropped_unused, rows[MAXR * 6], brows[MAXS * 36];
    for (int i = 0; i < NB; i++) {
        int n = (int)(branch_off[i + 1] - branch_off[i]);
        for (int j = 0; j < n; j++)
            memcpy(rows + 6 * j, screws + 6 * branch_steps[branch_off[i] + j], sizeof(double) * 6);
        if ((st = reciprocal(n, rows, tol, &rules, &branch_rank[i], &kept_unused, &dropped_unused, brows + 36 * i)) !=
            OK) {
            result = PyLong_FromLong(st);
            goto done;
        }
    }
    for (int i = 0; i < NS; i++) {
        int n = 0, wrench_order;
        for (long long j = sub_off[i]; j < sub_off[i + 1]; j++, n += 6)
            memcpy(rows + 6 * n, brows + 36 * sub_branches[j], sizeof(double) * 36);
        st = reciprocal(n, rows, tol, &rules, &wrench_order, &kept_unused, &dropped_unused, subs + 36 * i);
        if (st != OK) {
            result = PyLong_FromLong(st);
            goto done;
        }
        sub_order[i] = 6 - wrench_order;
    }

    /* legs: the joint screws and the sub-loop twist systems -> the constraint wrenches */
    int leg_order[MAXL], leg_idle[MAXL], n_con = 0;
    double leg_kept[MAXL], leg_dropped[MAXL], out6[36];
    for (int l = 0; l < L; l++) {
        int n = 0, freedoms = 0;
        for (int j = 0; j < kk; j++, n++) {
            long long row = leg_index[l * kk + j];
            freedoms += row < K;
            memcpy(rows + 6 * n, screws + 6 * row, sizeof(double) * 6);
        }
        for (long long j = leg_off[l]; j < leg_off[l + 1]; j++) {
            long long sub = leg_subs[j];
            memcpy(rows + 6 * n, subs + 36 * sub, sizeof(double) * 36);
            n += 6;
            freedoms += sub_order[sub];
            for (long long bj = sub_off[sub]; bj < sub_off[sub + 1]; bj++) {
                long long br = sub_branches[bj];
                freedoms += (int)(branch_off[br + 1] - branch_off[br]) - branch_rank[br];
            }
        }
        if ((st = reciprocal(n, rows, tol, &rules, &leg_order[l], &leg_kept[l], &leg_dropped[l], out6)) != OK) {
            result = PyLong_FromLong(st);
            goto done;
        }
        int nc = 6 - leg_order[l];
        memcpy(con + 6 * n_con, out6, sizeof(double) * (size_t)(6 * nc));
        memcpy(blocks + 36 * l, out6, sizeof(out6));
        n_con += nc;
        leg_idle[l] = freedoms - leg_order[l];
    }

    /* platform: the span of the leg constraints, then with the three couples (rotations) */
    double pc[3], plength, mat[MAXR * 6], psv[6], pvh[36];
    int prows = n_con + 3, p_order, second;
    double p_kept, p_dropped, kept2, dropped2;
    platform_hat(n_con, con, mat, pc, &plength, &rules);
    memset(mat + 6 * n_con, 0, sizeof(double) * 18);
    int pcount = prows < 6 ? prows : 6;
    if ((st = svd(prows, 6, mat, rules.svd_zero_column, psv, pvh)) != OK ||
        (st = decide(psv, pcount, tol, &p_order, &p_kept, &p_dropped)) != OK) {
        result = PyLong_FromLong(st);
        goto done;
    }
    double mat2[MAXR * 6], sv2[6], vh2[36];
    memcpy(mat2, mat, sizeof(double) * (size_t)(6 * n_con));
    memset(mat2 + 6 * n_con, 0, sizeof(double) * 18);
    for (int i = 0; i < 3; i++) mat2[6 * (n_con + i) + i] = 1.0; /* the couples [0; e_i], halves swapped */
    if ((st = svd(prows, 6, mat2, rules.svd_zero_column, sv2, vh2)) != OK ||
        (st = decide(sv2, pcount, tol, &second, &kept2, &dropped2)) != OK) {
        result = PyLong_FromLong(st);
        goto done;
    }
    int nt = 6 - p_order;
    if ((st = turn(nt, pvh + 6 * p_order, &rules)) != OK) {
        result = PyLong_FromLong(st);
        goto done;
    }
    restore(nt, pvh + 6 * p_order, pc, plength, &rules, tw);

    memset(tw + 6 * nt, 0, sizeof(double) * (size_t)(6 * p_order));
    double *world = (double *)b[12].view.buf; /* the platform twists, then the stacked leg constraints */
    world_rows(nt, tw, centre0 + 3, world);
    world_rows(n_con, con, centre0 + 3, world + 36);
    iout[0] = p_order;
    iout[1] = second - p_order;
    iout[2] = nt;
    iout[3] = reference;
    fout[0] = closure;
    fout[1] = p_kept;
    fout[2] = p_dropped;
    for (int l = 0; l < L; l++) {
        iout[4 + l] = leg_order[l];
        iout[4 + L + l] = leg_idle[l];
        fout[3 + l] = leg_kept[l];
        fout[3 + L + l] = leg_dropped[l];
    }
    for (int i = 0; i < NS; i++) iout[4 + 2 * L + i] = sub_order[i];
    result = PyLong_FromLong(OK);
done:
    release(b, 13);
    return result;
}

/* svd(a, m, n, zero_column, s, vh): the SVD above on the row-major m x n float64 buffer a, into s (n) and
 * vh (n x n); returns the status (0 ok, 2 not converged). For the tests. */
static PyObject *svd_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_a, *o_s, *o_vh;
    int m, n;
    double zero_column;
    if (!PyArg_ParseTuple(args, "OiidOO", &o_a, &m, &n, &zero_column, &o_s, &o_vh)) return NULL;
    if (m < 1 || m > MAXR || n < 1 || n > 6) {
        PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.svd: shape (%d, %d) outside (1..%d, 1..6)", m, n, MAXR);
        return NULL;
    }
    Buf b[3];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_a, &b[0], 0, 1, (Py_ssize_t)m * n, "a") == 0 && get(o_s, &b[1], 1, 1, n, "s") == 0 &&
        get(o_vh, &b[2], 1, 1, (Py_ssize_t)n * n, "vh") == 0)
        result = PyLong_FromLong(svd(m, n, (const double *)b[0].view.buf, zero_column, (double *)b[1].view.buf,
                                     (double *)b[2].view.buf));
    release(b, 3);
    return result;
}

/* The m x 6 row-major a (m > 6) reduced in place to its 6 x 6 triangular factor R (first 6 rows) by Householder
 * reflections (A = Q R): R has A's singular values and right vectors, and the SVD of R costs as one of 6 rows
 * whatever m (QR-preconditioned Jacobi; backward stable, errors ~ eps |A|). */
static void triangular_factor(int m, double *a) {
    double v[MAXR];
    for (int j = 0; j < 6; j++) {
        double nn = 0.0;
        for (int i = j; i < m; i++) nn += a[6 * i + j] * a[6 * i + j];
        if (nn == 0.0) continue;
        double alpha = a[6 * j + j] > 0.0 ? -sqrt(nn) : sqrt(nn), vv = 0.0;
        for (int i = j; i < m; i++) v[i] = a[6 * i + j];
        v[j] -= alpha;
        for (int i = j; i < m; i++) vv += v[i] * v[i];
        if (vv == 0.0) continue;
        a[6 * j + j] = alpha;
        for (int i = j + 1; i < m; i++) a[6 * i + j] = 0.0;
        for (int k = j + 1; k < 6; k++) {
            double dot = 0.0;
            for (int i = j; i < m; i++) dot += v[i] * a[6 * i + k];
            double f = 2.0 * dot / vv;
            for (int i = j; i < m; i++) a[6 * i + k] -= f * v[i];
        }
    }
}

/* null_stack(rows, count, m, tol, zero_column, vh, order, s): for each of the count row-major m x 6 float64
 * matrices in rows (C-contiguous), its rows scaled to unit length (zero rows stay zero), the SVD above, its
 * order (the singular values above tol times the largest) into order (int64, count), the singular values
 * into s (count x 6) and V^T into vh (count x 6 x 6) with its first `order` rows zeroed: each system's
 * null space (its reciprocal, eq. 3, in scaled units), in one call. Returns the status (0 ok, 2 not
 * converged). For storm_sim's live analysis of simulated states. */
static PyObject *null_stack_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_a, *o_vh, *o_order, *o_s;
    int count, m;
    double tol, zero_column;
    if (!PyArg_ParseTuple(args, "OiiddOOO", &o_a, &count, &m, &tol, &zero_column, &o_vh, &o_order, &o_s))
        return NULL;
    if (count < 0 || m < 1 || m > MAXR) {
        PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.null_stack: %d systems of %d rows outside "
                     "(0.., 1..%d)", count, m, MAXR);
        return NULL;
    }
    Buf b[4];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_a, &b[0], 0, 1, (Py_ssize_t)count * m * 6, "rows") == 0 &&
        get(o_vh, &b[1], 1, 1, (Py_ssize_t)count * 36, "vh") == 0 &&
        get(o_order, &b[2], 1, 0, count, "order") == 0 && get(o_s, &b[3], 1, 1, (Py_ssize_t)count * 6, "s") == 0) {
        const double *a = (const double *)b[0].view.buf;
        double *vh = (double *)b[1].view.buf, *sv = (double *)b[3].view.buf;
        long long *order = (long long *)b[2].view.buf;
        double unit[6 * MAXR];
        int st = OK;
        for (int k = 0; k < count && st == OK; k++) {
            const double *src = a + (size_t)k * m * 6;
            for (int r = 0; r < m; r++) {
                const double *x = src + 6 * r;
                double nn = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4] + x[5] * x[5];
                double inv = nn > 0.0 ? 1.0 / sqrt(nn) : 0.0;
                for (int j = 0; j < 6; j++) unit[6 * r + j] = x[j] * inv;
            }
            double *sk = sv + 6 * k, *vk = vh + 36 * k;
            if (m > 6) triangular_factor(m, unit);
            st = svd(m > 6 ? 6 : m, 6, unit, zero_column, sk, vk);
            int o = 0;
            for (int j = 0; j < 6; j++) o += sk[j] > tol * sk[0];
            order[k] = o;
            memset(vk, 0, sizeof(double) * 6 * (size_t)o);
        }
        result = PyLong_FromLong(st);
    }
    release(b, 4);
    return result;
}

/* rotation_log(rot, rotation_sine, out): the rotation vector of the row-major 3 x 3 float64 buffer rot
 * into out (3), as the closure residual reads it (rotation_vector above). For the tests. */
static PyObject *rotation_log_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_rot, *o_out;
    double rotation_sine;
    if (!PyArg_ParseTuple(args, "OdO", &o_rot, &rotation_sine, &o_out)) return NULL;
    Buf b[2];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_rot, &b[0], 0, 1, 9, "rot") == 0 && get(o_out, &b[1], 1, 1, 3, "out") == 0) {
        rotation_vector((const double *)b[0].view.buf, rotation_sine, (double *)b[1].view.buf);
        result = Py_None;
        Py_INCREF(result);
    }
    release(b, 2);
    return result;
}

static PyMethodDef methods[] = {
    {"run", run, METH_VARARGS, "The lean analysis of one configuration (see storm_core.analysis._single)."},
    {"batch", batch_py, METH_VARARGS, "The orders and margins of N configurations (see storm_core.analysis._fast)."},
    {"cable_statics", cable_statics_py, METH_VARARGS, "The statics of a cable chain at one configuration."},
    {"force_closure", force_closure_py, METH_VARARGS, "The numbers of one cable chain's force closure."},
    {"tensions", tensions_py, METH_VARARGS, "The least tensions of one cable chain (small systems)."},
    {"svd", svd_py, METH_VARARGS, "The kernel's SVD of a row-major matrix (for the tests)."},
    {"null_stack", null_stack_py, METH_VARARGS, "Null spaces of a stack of unit-row systems (storm_sim's live analysis)."},
    {"line_screws", line_screws_py, METH_VARARGS, "Hinge, slide and helical screws from joint axes and anchors."},
    {"rotation_log", rotation_log_py, METH_VARARGS, "The kernel's rotation vector of a rotation (for the tests)."},
    {"describe", describe_py, METH_VARARGS, "The readable bases of many screw systems (see storm_core.analysis._reading)."},
    {"format_numbers", format_numbers_py, METH_VARARGS, "Numbers as the descriptions print them (for the tests)."},
    {"generators", generators_py, METH_VARARGS, "The legs' twist generators in world coordinates, nonzero rows first."},
    {"joint_points", joint_points_py, METH_VARARGS, "The joint points in world coordinates and their centroids."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kernel", "The lean single-configuration analysis in C (see storm_core.analysis._single).",
    -1, methods, NULL, NULL, NULL, NULL,
};

#ifndef STORM_KERNEL_SOURCE
#define STORM_KERNEL_SOURCE "unknown"
#endif

PyMODINIT_FUNC PyInit__kernel(void) {  /* source_hash: see setup.py's kernel_source_hash */
    PyObject *m = PyModule_Create(&module);
    if (m != NULL && PyModule_AddStringConstant(m, "source_hash", STORM_KERNEL_SOURCE) < 0) Py_CLEAR(m);
    return m;
}
