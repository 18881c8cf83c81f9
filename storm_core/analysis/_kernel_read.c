/* storm_core.analysis._kernel: the parts of an analysis that its reading needs in world coordinates, from
 * the kernel's output in the program's frame (storm_core.analysis._results, _reading): every leg's twist
 * generators (generators) and the joint points with their centroids (joint_points), one call each for all
 * legs. As storm_core.mechanism's Program.world_screws / lean_points / world_points (the same formulas).
 * Screws are [s; s0] with s0 = r x s + h s (the paper's eq. 1); rows are row-major 6-vectors. */
#include "_kernel.h"

/* generators(rows, count, k, origin, out, counts): the legs' twist generators in world coordinates, the
 * nonzero rows first: rows (count x k x 6, program frame, zero rows padding), each leg's nonzero rows mapped
 * by world_rows (origin: the program's, world coordinates) into the first counts[i] rows of leg i of out
 * (count x k x 6; the rest zero). As storm_core.mechanism's world_screws of the rows that are not zero. */
PyObject *generators_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o[4];
    int count, k;
    if (!PyArg_ParseTuple(args, "OiiOOO", &o[0], &count, &k, &o[1], &o[2], &o[3])) return NULL;
    if (count < 0 || k < 0) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.generators: negative size");
        return NULL;
    }
    Py_ssize_t n = (Py_ssize_t)count * k * 6;
    Buf b[4];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o[0], &b[0], 0, 1, n, "rows") == 0 && get(o[1], &b[1], 0, 1, 3, "origin") == 0 &&
        get(o[2], &b[2], 1, 1, n, "out") == 0 && get(o[3], &b[3], 1, 0, count, "counts") == 0) {
        const double *rows = (const double *)b[0].view.buf, *origin = (const double *)b[1].view.buf;
        double *out = (double *)b[2].view.buf;
        long long *counts = (long long *)b[3].view.buf;
        memset(out, 0, sizeof(double) * (size_t)n);
        for (int i = 0; i < count; i++) {
            int kept = 0;
            for (int j = 0; j < k; j++) {
                const double *x = rows + 6 * ((size_t)i * k + j);
                if (x[0] == 0.0 && x[1] == 0.0 && x[2] == 0.0 && x[3] == 0.0 && x[4] == 0.0 && x[5] == 0.0) continue;
                world_rows(1, x, origin, out + 6 * ((size_t)i * k + kept++));
            }
            counts[i] = kept;
        }
        result = Py_None;
        Py_INCREF(result);
    }
    release(b, 4);
    return result;
}

/* joint_points(poses, count, index, local, origin, weights, n_refs, points, refs): the joint points in world
 * coordinates, points[j] = R p + t + origin with [R t] = poses[index[j]] (poses: (K + 1) 4 x 4, row-major;
 * index: count int64; local p: count x 3, the program's points; origin: 3), and their weighted sums
 * refs[r] = sum_j weights[r][j] points[j] (weights: n_refs x count: the legs' centroids and the whole's). */
PyObject *joint_points_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *o[7];
    int count, n_refs;
    if (!PyArg_ParseTuple(args, "OiOOOOiOO", &o[0], &count, &o[1], &o[2], &o[3], &o[4], &n_refs, &o[5], &o[6]))
        return NULL;
    if (count < 0 || n_refs < 0) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.joint_points: negative size");
        return NULL;
    }
    Buf b[7];
    memset(b, 0, sizeof(b));
    PyObject *result = NULL;
    if (get(o[0], &b[0], 0, 1, 0, "poses") || get(o[1], &b[1], 0, 0, count, "index") ||
        get(o[2], &b[2], 0, 1, 3 * (Py_ssize_t)count, "local") || get(o[3], &b[3], 0, 1, 3, "origin") ||
        get(o[4], &b[4], 0, 1, (Py_ssize_t)n_refs * count, "weights") ||
        get(o[5], &b[5], 1, 1, 3 * (Py_ssize_t)count, "points") || get(o[6], &b[6], 1, 1, 3 * (Py_ssize_t)n_refs, "refs"))
        goto done;
    const double *poses = (const double *)b[0].view.buf, *local = (const double *)b[2].view.buf;
    const double *origin = (const double *)b[3].view.buf, *weights = (const double *)b[4].view.buf;
    const long long *index = (const long long *)b[1].view.buf;
    double *points = (double *)b[5].view.buf, *refs = (double *)b[6].view.buf;
    Py_ssize_t n_poses = b[0].view.len / 128;
    for (int j = 0; j < count; j++) {
        if (index[j] < 0 || index[j] >= n_poses) {
            PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.joint_points: index %d out of range", j);
            goto done;
        }
        const double *g = poses + 16 * index[j], *p = local + 3 * j;
        for (int i = 0; i < 3; i++)
            points[3 * j + i] = (g[4 * i] * p[0] + g[4 * i + 1] * p[1] + g[4 * i + 2] * p[2] + g[4 * i + 3]) + origin[i];
    }
    for (int r = 0; r < n_refs; r++)
        for (int i = 0; i < 3; i++) {
            double acc = 0.0;
            for (int j = 0; j < count; j++) acc += weights[(Py_ssize_t)r * count + j] * points[3 * j + i];
            refs[3 * r + i] = acc;
        }
    result = Py_None;
    Py_INCREF(result);
done:
    release(b, 7);
    return result;
}
