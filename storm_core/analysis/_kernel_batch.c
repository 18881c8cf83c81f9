/* storm_core.analysis._kernel: the batch analysis (storm_core.analysis._fast.fast_batch, the default of
 * analyze_batch): the orders and margins of N configurations in one call, one configuration after another,
 * by Algorithm 1 (cofactor). No Python and no temporary array per configuration.
 *
 * The same systems, normalization and decisions as the reference path storm_core.analysis._run._run with
 * method "cofactor", with the formulas of the numpy kernels it runs, in the same order
 * (storm_core.screws._rank.normalized_columns; storm_core.screws._kernels.cofactor_advance, _null_from_minors):
 *   kinematics  the screws of every step and the closure residual (_kernel_kin.c);
 *   legs        the joint screws normalized (centre, length scale, unit rows, halves swapped: eq. 6) and fed
 *               one by one to the exterior-product recursion W <- W ^ v, a screw kept when its distance
 *               |W ^ v| / |W| from the span of those kept before exceeds tol (Algorithm 1, line 4); the
 *               reciprocal screws are the cofactors of the largest minor (eqs. 10-14), mapped back to
 *               [f; L m + c x f] (entries below hat_zero cleared first, not rescaled: they only feed further
 *               decisions, which normalize every screw anyway);
 *   platform    the same on the stacked leg constraint wrenches (margins kept); the rotation count
 *               continues its recursion with the three couples (in normalized coordinates e_0, e_1, e_2);
 *   hybrid      the end-effector twist system: the platform twists and the carried chain's screws;
 *   locked      each leg without its actuated joints (the actuation wrenches), then the locked platform twist
 *               system (a hybrid's: with the carried chain's unactuated screws).
 * A system's own zero rows change nothing (zero distance, no part in the centre or the length scale), so
 * each configuration stacks exactly its own rows where the numpy batch pads to the largest in a block.
 * tests/test_fast_analysis.py and tests/test_engine.py hold this to the reference path. */
#include "_kernel.h"

#define TINY 1e-150 /* spans smaller than this are rescaled (no underflow for tiny tol) */

/* The exterior algebra of R^6 by tables, built once: the m-subsets of {0..5} in itertools.combinations
 * order (comb_mask[m][j], and comb_index of a mask); the cofactors of grade n (1..4) per pivot subset P and
 * free column f (t-th): for J = P + {f} sorted, entry J_i of the null vector is (-1)^i W_{J - J_i} (cof_w -1:
 * a zero entry), as _kernels._cofactor_tables. */
static int n_comb[7];
static int comb_mask[7][20];
static int comb_index[64];
static signed char cof_w[5][20][5][6], cof_pos[5][20][5][6];
static int tables_ready = 0;

static void subsets(int m, int start, int depth, int mask) {
    if (depth == m) {
        comb_mask[m][n_comb[m]] = mask;
        comb_index[mask] = n_comb[m]++;
        return;
    }
    for (int x = start; x < 6; x++) subsets(m, x + 1, depth + 1, mask | (1 << x));
}

static int members(int mask, int *out) {
    int n = 0;
    for (int x = 0; x < 6; x++)
        if (mask & (1 << x)) out[n++] = x;
    return n;
}

static void build_tables(void) {
    for (int m = 0; m <= 6; m++) subsets(m, 0, 0, 0);
    for (int n = 1; n <= 4; n++)
        for (int p = 0; p < n_comb[n]; p++) {
            int pivot = comb_mask[n][p];
            for (int t = 0, f = 0; f < 6; f++) {
                if (pivot & (1 << f)) continue;
                int cols[6], size = members(pivot | (1 << f), cols);
                for (int c = 0; c < 6; c++) cof_w[n][p][t][c] = -1;
                for (int i = 0; i < size; i++) {
                    cof_w[n][p][t][cols[i]] = (signed char)comb_index[(pivot | (1 << f)) & ~(1 << cols[i])];
                    cof_pos[n][p][t][cols[i]] = (signed char)(i % 2 == 0);
                }
                t++;
            }
        }
    tables_ready = 1;
}

/* c = w ^ v from grade m to m + 1, one line per target subset S = (S_0 .. S_m) in itertools order:
 * the sum over i = m .. 0 of (-1)^(m - i) w_{S - S_i} v_{S_i}, left to right as _kernels._wedge_columns
 * adds them (generated from _kernels._wedge_terms). */
static void wedge1(const double *w, const double *v, double *c) {
    c[0] = w[0] * v[1] - w[1] * v[0];
    c[1] = w[0] * v[2] - w[2] * v[0];
    c[2] = w[0] * v[3] - w[3] * v[0];
    c[3] = w[0] * v[4] - w[4] * v[0];
    c[4] = w[0] * v[5] - w[5] * v[0];
    c[5] = w[1] * v[2] - w[2] * v[1];
    c[6] = w[1] * v[3] - w[3] * v[1];
    c[7] = w[1] * v[4] - w[4] * v[1];
    c[8] = w[1] * v[5] - w[5] * v[1];
    c[9] = w[2] * v[3] - w[3] * v[2];
    c[10] = w[2] * v[4] - w[4] * v[2];
    c[11] = w[2] * v[5] - w[5] * v[2];
    c[12] = w[3] * v[4] - w[4] * v[3];
    c[13] = w[3] * v[5] - w[5] * v[3];
    c[14] = w[4] * v[5] - w[5] * v[4];
}

static void wedge2(const double *w, const double *v, double *c) {
    c[0] = w[0] * v[2] - w[1] * v[1] + w[5] * v[0];
    c[1] = w[0] * v[3] - w[2] * v[1] + w[6] * v[0];
    c[2] = w[0] * v[4] - w[3] * v[1] + w[7] * v[0];
    c[3] = w[0] * v[5] - w[4] * v[1] + w[8] * v[0];
    c[4] = w[1] * v[3] - w[2] * v[2] + w[9] * v[0];
    c[5] = w[1] * v[4] - w[3] * v[2] + w[10] * v[0];
    c[6] = w[1] * v[5] - w[4] * v[2] + w[11] * v[0];
    c[7] = w[2] * v[4] - w[3] * v[3] + w[12] * v[0];
    c[8] = w[2] * v[5] - w[4] * v[3] + w[13] * v[0];
    c[9] = w[3] * v[5] - w[4] * v[4] + w[14] * v[0];
    c[10] = w[5] * v[3] - w[6] * v[2] + w[9] * v[1];
    c[11] = w[5] * v[4] - w[7] * v[2] + w[10] * v[1];
    c[12] = w[5] * v[5] - w[8] * v[2] + w[11] * v[1];
    c[13] = w[6] * v[4] - w[7] * v[3] + w[12] * v[1];
    c[14] = w[6] * v[5] - w[8] * v[3] + w[13] * v[1];
    c[15] = w[7] * v[5] - w[8] * v[4] + w[14] * v[1];
    c[16] = w[9] * v[4] - w[10] * v[3] + w[12] * v[2];
    c[17] = w[9] * v[5] - w[11] * v[3] + w[13] * v[2];
    c[18] = w[10] * v[5] - w[11] * v[4] + w[14] * v[2];
    c[19] = w[12] * v[5] - w[13] * v[4] + w[14] * v[3];
}

static void wedge3(const double *w, const double *v, double *c) {
    c[0] = w[0] * v[3] - w[1] * v[2] + w[4] * v[1] - w[10] * v[0];
    c[1] = w[0] * v[4] - w[2] * v[2] + w[5] * v[1] - w[11] * v[0];
    c[2] = w[0] * v[5] - w[3] * v[2] + w[6] * v[1] - w[12] * v[0];
    c[3] = w[1] * v[4] - w[2] * v[3] + w[7] * v[1] - w[13] * v[0];
    c[4] = w[1] * v[5] - w[3] * v[3] + w[8] * v[1] - w[14] * v[0];
    c[5] = w[2] * v[5] - w[3] * v[4] + w[9] * v[1] - w[15] * v[0];
    c[6] = w[4] * v[4] - w[5] * v[3] + w[7] * v[2] - w[16] * v[0];
    c[7] = w[4] * v[5] - w[6] * v[3] + w[8] * v[2] - w[17] * v[0];
    c[8] = w[5] * v[5] - w[6] * v[4] + w[9] * v[2] - w[18] * v[0];
    c[9] = w[7] * v[5] - w[8] * v[4] + w[9] * v[3] - w[19] * v[0];
    c[10] = w[10] * v[4] - w[11] * v[3] + w[13] * v[2] - w[16] * v[1];
    c[11] = w[10] * v[5] - w[12] * v[3] + w[14] * v[2] - w[17] * v[1];
    c[12] = w[11] * v[5] - w[12] * v[4] + w[15] * v[2] - w[18] * v[1];
    c[13] = w[13] * v[5] - w[14] * v[4] + w[15] * v[3] - w[19] * v[1];
    c[14] = w[16] * v[5] - w[17] * v[4] + w[18] * v[3] - w[19] * v[2];
}

static void wedge4(const double *w, const double *v, double *c) {
    c[0] = w[0] * v[4] - w[1] * v[3] + w[3] * v[2] - w[6] * v[1] + w[10] * v[0];
    c[1] = w[0] * v[5] - w[2] * v[3] + w[4] * v[2] - w[7] * v[1] + w[11] * v[0];
    c[2] = w[1] * v[5] - w[2] * v[4] + w[5] * v[2] - w[8] * v[1] + w[12] * v[0];
    c[3] = w[3] * v[5] - w[4] * v[4] + w[5] * v[3] - w[9] * v[1] + w[13] * v[0];
    c[4] = w[6] * v[5] - w[7] * v[4] + w[8] * v[3] - w[9] * v[2] + w[14] * v[0];
    c[5] = w[10] * v[5] - w[11] * v[4] + w[12] * v[3] - w[13] * v[2] + w[14] * v[1];
}

static void wedge5(const double *w, const double *v, double *c) {
    c[0] = w[0] * v[5] - w[1] * v[4] + w[2] * v[3] - w[3] * v[2] + w[4] * v[1] - w[5] * v[0];
}

/* One system during the recursion: its grade (order so far), W (the C(6, grade) minors of the kept
 * screws), |W|, and the margins: smallest distance kept, largest dropped. */
typedef struct {
    int grade;
    double w[20], norm, kept, dropped;
} Span;

static void span_start(Span *s) {
    s->grade = 0;
    s->w[0] = 1.0;
    s->norm = 1.0;
    s->kept = INFINITY;
    s->dropped = 0.0;
}

/* Feed the normalized screw v (6) to s (cofactor_advance; track: update the margins). */
static void feed(Span *s, const double *v, double tol, int track) {
    int m = s->grade;
    if (m == 6) return; /* nothing is independent of a 6-system */
    double cand[20], c2 = 0.0;
    int nc = n_comb[m + 1];
    switch (m) {
    case 0:
        for (int j = 0; j < 6; j++) cand[j] = v[j] * s->w[0];
        break;
    case 1:
        wedge1(s->w, v, cand);
        break;
    case 2:
        wedge2(s->w, v, cand);
        break;
    case 3:
        wedge3(s->w, v, cand);
        break;
    case 4:
        wedge4(s->w, v, cand);
        break;
    default:
        wedge5(s->w, v, cand);
    }
    for (int t = 0; t < nc; t++) c2 += cand[t] * cand[t];
    double cn = sqrt(c2), dist = m == 0 ? cn : cn / s->norm;
    if (dist > tol) {
        if (track && dist < s->kept) s->kept = dist;
        memcpy(s->w, cand, sizeof(double) * (size_t)nc);
        s->norm = cn;
        s->grade = m + 1;
        if (cn < TINY) {
            for (int t = 0; t < nc; t++) s->w[t] /= cn;
            s->norm = 1.0;
        }
    } else if (track && dist > s->dropped) {
        s->dropped = dist;
    }
}

/* The normalization of the k rows (k x 6) of one system (normalized_columns with swap): centre c (3),
 * length scale *length and the unit rows hat (k x 6, halves swapped); no rows: c = 0, length 1. */
static void normalize(int k, const double *rows, const Rules *rules, double *hat, double *c, double *length) {
    double ss[MAXR], inv[MAXR], mm[MAXR], sh[3 * MAXR], px = 0.0, py = 0.0, pz = 0.0, noise2 = 0.0;
    int count = 0;
    for (int i = 0; i < k; i++) {
        const double *r = rows + 6 * i;
        double s2 = r[0] * r[0], m2 = r[3] * r[3];
        s2 += r[1] * r[1];
        s2 += r[2] * r[2];
        m2 += r[4] * r[4];
        m2 += r[5] * r[5];
        int finite = s2 > rules->finite_pitch_ratio * m2;
        ss[i] = s2;
        inv[i] = finite ? 1.0 / s2 : 0.0;
        count += finite;
        double x = r[1] * r[5], y = r[2] * r[3], z = r[0] * r[4];
        x -= r[2] * r[4];
        y -= r[0] * r[5];
        z -= r[1] * r[3];
        px += x * inv[i];
        py += y * inv[i];
        pz += z * inv[i];
        double own = m2 * inv[i];
        if (own > noise2) noise2 = own;
    }
    double denom = 1.0 / (count > 1 ? count : 1);
    c[0] = px * denom;
    c[1] = py * denom;
    c[2] = pz * denom;
    double length2 = 0.0;
    for (int i = 0; i < k; i++) {
        const double *r = rows + 6 * i;
        double x = c[1] * r[2], y = c[2] * r[0], z = c[0] * r[1];
        x -= c[2] * r[1];
        y -= c[0] * r[2];
        z -= c[1] * r[0];
        double *h = sh + 3 * i;
        h[0] = r[3] - x;
        h[1] = r[4] - y;
        h[2] = r[5] - z;
        double d = h[0] * h[0];
        d += h[1] * h[1];
        d += h[2] * h[2];
        mm[i] = d;
        length2 += d * inv[i];
    }
    length2 *= denom;
    double cc = c[0] * c[0];
    cc += c[1] * c[1];
    cc += c[2] * c[2];
    if (cc > noise2) noise2 = cc;
    double own = sqrt(noise2), ln2 = rules->length_noise * rules->length_noise;
    double aln2 = rules->absolute_length_noise * rules->absolute_length_noise;
    *length = (length2 > noise2 * ln2 && length2 > aln2) ? sqrt(length2) : (own > 1.0 ? own : 1.0);
    double scale = 1.0 / *length, scale2 = scale * scale;
    for (int i = 0; i < k; i++) {
        const double *r = rows + 6 * i;
        double d = mm[i] * scale2;
        d += ss[i];
        double unit = d > 0.0 ? 1.0 / sqrt(d) : 1.0;
        double *h = hat + 6 * i;
        h[3] = r[0] * unit;
        h[4] = r[1] * unit;
        h[5] = r[2] * unit;
        unit *= scale;
        h[0] = sh[3 * i] * unit;
        h[1] = sh[3 * i + 1] * unit;
        h[2] = sh[3 * i + 2] * unit;
    }
}

/* The 6 - grade reciprocal screws of the fed span s (_null_from_minors: unit null vectors of the
 * normalized system), mapped back about the centre c with the length scale (_fast._world_rows), into out;
 * returns their number. */
static int reciprocal_rows(const Span *s, const double *c, double length, double zero, double *out) {
    int m = s->grade, rows = 6 - m;
    double y[36];
    if (m == 6) return 0;
    if (m == 0) {
        for (int i = 0; i < 36; i++) y[i] = (i % 7 == 0) ? 1.0 : 0.0;
    } else if (m == 5) { /* y_i = (-1)^i W_{J - i}: the generalized cross product */
        double r = 1.0 / s->norm;
        for (int j = 0; j < 6; j++) y[j] = s->w[5 - j] * r;
        for (int j = 1; j < 6; j += 2) y[j] *= -1.0;
    } else {
        int p = 0;
        double big = fabs(s->w[0]);
        for (int j = 1; j < n_comb[m]; j++)
            if (fabs(s->w[j]) > big) {
                big = fabs(s->w[j]);
                p = j;
            }
        for (int t = 0; t < rows; t++) {
            double *v = y + 6 * t, n2 = 0.0;
            for (int col = 0; col < 6; col++) {
                int iw = cof_w[m][p][t][col];
                v[col] = iw < 0 ? 0.0 : (cof_pos[m][p][t][col] ? s->w[iw] : s->w[iw] * -1.0);
                n2 += v[col] * v[col];
            }
            double scale = 1.0 / sqrt(n2);
            for (int col = 0; col < 6; col++) v[col] *= scale;
        }
    }
    for (int t = 0; t < rows; t++) {
        double h[6], *o = out + 6 * t;
        for (int j = 0; j < 6; j++) h[j] = fabs(y[6 * t + j]) < zero ? 0.0 : y[6 * t + j];
        double x = c[1] * h[2], yy = c[2] * h[0], z = c[0] * h[1];
        x -= c[2] * h[1];
        yy -= c[0] * h[2];
        z -= c[1] * h[0];
        o[0] = h[0];
        o[1] = h[1];
        o[2] = h[2];
        o[3] = h[3] * length + x;
        o[4] = h[4] * length + yy;
        o[5] = h[5] * length + z;
    }
    return rows;
}

/* The recursion of the k rows (k x 6) of one system: normalized, fed in order (track: the margins); the
 * reciprocal screws appended to out at *at when out is given. */
static void solve(int k, const double *rows, double tol, const Rules *rules, int track, Span *s, double *out,
                  int *at) {
    double hat[6 * MAXR], c[3], length;
    span_start(s);
    normalize(k, rows, rules, hat, c, &length);
    for (int i = 0; i < k; i++) feed(s, hat + 6 * i, tol, track);
    if (out != NULL) *at += reciprocal_rows(s, c, length, rules->hat_zero, out + 6 * *at);
}

/* The systems of the batch (storm_core.analysis._fast.batch_tables): L legs, n_car carried joint steps,
 * hybrid; per leg its joint steps and which are actuated (CSR), whether it shares its normalization with
 * its locked system (every actuated joint prismatic: a screw of infinite pitch adds nothing to the centre
 * or the length scale, so the locked system's unit rows are the free system's and its recursion continues
 * the free one's from before the first actuated screw), the carried steps and which are actuated. */
typedef struct {
    int L, n_car, hybrid;
    const long long *leg_off, *leg_shared, *leg_steps, *leg_act, *car_steps, *car_act;
} Systems;

/* One configuration: out_i [plat_order, rotations, ee_order, locked_order, leg_order (L)], out_f [closure,
 * plat_kept, plat_dropped, leg_kept (L), leg_dropped (L)]. */
static void one(const Kinematics *kin, const Systems *sys, const Rules *rules, double tol, int locked,
                const double *q, double *screws, double *g, long long *out_i, double *out_f) {
    double rows[6 * MAXR], con[6 * MAXR], act[6 * MAXR];
    con[0] = act[0] = 0.0; /* (no row is read before it is written: for the compiler's flow analysis) */
    int n_con = 0, n_act = 0, L = sys->L;
    Span s, plat;
    kinematics_at(kin, rules, q, screws, g, &out_f[0]);
    for (int l = 0; l < L; l++) {
        int k = 0, shared = locked && sys->leg_shared[l];
        const long long *steps = sys->leg_steps + sys->leg_off[l], *acts = sys->leg_act + sys->leg_off[l];
        int size = (int)(sys->leg_off[l + 1] - sys->leg_off[l]);
        for (int j = 0; j < size; j++) memcpy(rows + 6 * j, screws + 6 * steps[j], sizeof(double) * 6);
        double hat[6 * MAXR], c[3], length;
        Span lk;
        span_start(&s);
        span_start(&lk);
        normalize(size, rows, rules, hat, c, &length);
        for (int j = 0, branched = 0; j < size; j++) {
            if (shared && !branched && acts[j]) { /* the locked recursion continues from here */
                lk = s;
                branched = 1;
            }
            feed(&s, hat + 6 * j, tol, 1);
            if (branched && !acts[j]) feed(&lk, hat + 6 * j, tol, 0);
        }
        n_con += reciprocal_rows(&s, c, length, rules->hat_zero, con + 6 * n_con);
        out_i[4 + l] = s.grade;
        out_f[3 + l] = s.kept;
        out_f[3 + L + l] = s.dropped;
        if (!locked) continue;
        if (shared) {
            n_act += reciprocal_rows(&lk, c, length, rules->hat_zero, act + 6 * n_act);
            continue;
        }
        for (int j = 0; j < size; j++)
            if (!acts[j]) memcpy(rows + 6 * k++, screws + 6 * steps[j], sizeof(double) * 6);
        solve(k, rows, tol, rules, 0, &s, act, &n_act);
    }
    int at = 0;
    solve(n_con, con, tol, rules, 1, &plat, sys->hybrid ? rows : NULL, &at);
    out_i[0] = plat.grade;
    out_f[1] = plat.kept;
    out_f[2] = plat.dropped;
    static const double couples[18] = {1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0};
    Span rot = plat;
    for (int j = 0; j < 3; j++) feed(&rot, couples + 6 * j, tol, 0);
    out_i[1] = rot.grade - plat.grade;
    if (sys->hybrid) { /* the platform twists, then the carried chain's screws */
        for (int j = 0; j < sys->n_car; j++) memcpy(rows + 6 * at++, screws + 6 * sys->car_steps[j], sizeof(double) * 6);
        solve(at, rows, tol, rules, 0, &s, NULL, NULL);
        out_i[2] = s.grade;
    } else {
        out_i[2] = 6 - plat.grade;
    }
    out_i[3] = 0;
    if (!locked) return;
    int free_car = 0;
    for (int j = 0; j < sys->n_car; j++) free_car += !sys->car_act[j];
    at = 0;
    int need = sys->hybrid && free_car > 0;
    solve(n_act, act, tol, rules, 0, &s, need ? rows : NULL, &at);
    if (!need) { /* the locked (end-effector) twist system is the reciprocal of the actuation stack */
        out_i[3] = 6 - s.grade;
        return;
    }
    for (int j = 0; j < sys->n_car; j++)
        if (!sys->car_act[j]) memcpy(rows + 6 * at++, screws + 6 * sys->car_steps[j], sizeof(double) * 6);
    solve(at, rows, tol, rules, 0, &s, NULL, NULL);
    out_i[3] = s.grade;
}

/* batch(sizes, ints, reals, qs, n, tol, rules, systems, locked, out_i, out_f)
 *   sizes, ints, reals  the tables of run (_kernel.c; only the kinematics are read)
 *   qs      float64 (n, nq) configurations
 *   systems int64 [L, n_car, hybrid] | leg offsets (L + 1) | leg shared (L) | leg steps (T)
 *           | leg actuated (T) | carried steps (n_car) | carried actuated (n_car)
 *   locked  whether the locked systems are computed (else locked_order 0)
 *   out_i   int64 (n, 4 + L), out_f float64 (n, 3 + 2 L): see one() above
 * Returns 0, or 3 when the systems are beyond this kernel's buffers (the reference path does them). */
PyObject *batch_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o_sizes, *o_ints, *o_reals, *o_qs, *o_rules, *o_sys, *o_oi, *o_of;
    Py_ssize_t n;
    double tol;
    int locked;
    if (!PyArg_ParseTuple(args, "OOOOndOOpOO", &o_sizes, &o_ints, &o_reals, &o_qs, &n, &tol, &o_rules, &o_sys,
                          &locked, &o_oi, &o_of))
        return NULL;
    if (!tables_ready) build_tables();
    Buf b[8];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o_sizes, &b[0], 0, 0, 10, "sizes") != 0 || get(o_sys, &b[1], 0, 0, 4, "systems") != 0) goto done;
    const long long *sizes = (const long long *)b[0].view.buf, *sv = (const long long *)b[1].view.buf;
    int K = (int)sizes[0], P = (int)sizes[1], nq = (int)sizes[4];
    Systems sys = {(int)sv[0], (int)sv[1], (int)sv[2], sv + 3, NULL, NULL, NULL, NULL, NULL};
    int L = sys.L;
    Py_ssize_t have = b[1].view.len / 8;
    if (K < 0 || K > MAXK || P < 0 || P > MAXP || L < 1 || L > MAXL || 6 * L > MAXR || sys.n_car < 0 ||
        sys.n_car + 6 > MAXR || n < 0 || have < 3 + L + 1) {
        result = PyLong_FromLong(TOO_LARGE);
        goto done;
    }
    long long total = sys.leg_off[L];
    if (total < 0 || have < 3 + L + 1 + L + 2 * total + 2 * sys.n_car) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.batch: systems: too few items");
        goto done;
    }
    sys.leg_shared = sys.leg_off + L + 1;
    sys.leg_steps = sys.leg_shared + L;
    sys.leg_act = sys.leg_steps + total;
    sys.car_steps = sys.leg_act + total;
    sys.car_act = sys.car_steps + sys.n_car;
    if (get(o_ints, &b[2], 0, 0, (K + 1) + K + 2 * P, "ints") != 0) goto done;
    if (get(o_reals, &b[3], 0, 1, REALS(K), "reals") != 0) goto done;
    if (get(o_rules, &b[4], 0, 1, N_RULES, "rules") != 0) goto done;
    if (get(o_qs, &b[5], 0, 1, n * nq, "qs") != 0) goto done;
    if (get(o_oi, &b[6], 1, 0, n * (4 + L), "out_i") != 0) goto done;
    if (get(o_of, &b[7], 1, 1, n * (3 + 2 * L), "out_f") != 0) goto done;
    const long long *coord = (const long long *)b[2].view.buf;
    const double *table = (const double *)b[3].view.buf;
    Kinematics kin = {K, P, nq, coord, coord + K + 1, coord + 2 * K + 1, table, table + (K + 1) * 64,
                      table + (K + 1) * 64 + 6 * K, NULL};
    int bad = kinematics_bad(&kin) || sys.leg_off[0] != 0;
    for (int l = 0; l < L; l++) bad |= sys.leg_off[l + 1] < sys.leg_off[l] || sys.leg_off[l + 1] - sys.leg_off[l] > MAXR;
    for (long long j = 0; j < total; j++) bad |= sys.leg_steps[j] < 0 || sys.leg_steps[j] >= K;
    for (int j = 0; j < sys.n_car; j++) bad |= sys.car_steps[j] < 0 || sys.car_steps[j] >= K;
    if (bad) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.batch: an index of the tables is out of range");
        goto done;
    }
    const double *rv = (const double *)b[4].view.buf;
    Rules rules = {rv[0], rv[1], rv[2], rv[3], rv[4], rv[5]};
    const double *qs = (const double *)b[5].view.buf;
    long long *oi = (long long *)b[6].view.buf;
    double *of = (double *)b[7].view.buf;
    double *screws = PyMem_RawMalloc(sizeof(double) * (size_t)(6 * (K + 1) + 16 * (K + 1)) + (size_t)K + 1);
    if (screws == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    unsigned char *turns = (unsigned char *)(screws + 22 * (K + 1));
    kinematics_turns(&kin, turns);
    kin.turns = turns;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t i = 0; i < n; i++)
        one(&kin, &sys, &rules, tol, locked, qs + i * nq, screws, screws + 6 * (K + 1), oi + i * (4 + L),
            of + i * (3 + 2 * L));
    Py_END_ALLOW_THREADS
    PyMem_RawFree(screws);
    result = PyLong_FromLong(OK);
done:
    release(b, 8);
    return result;
}
