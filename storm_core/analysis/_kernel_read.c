/* storm_core.analysis._kernel: the parts of an analysis that its reading needs in world coordinates, from
 * the kernel's output in the program's frame (storm_core.analysis._results, _reading): every leg's twist
 * generators (generators) and the joint points with their centroids (joint_points), one call each for all
 * legs, as storm_core.mechanism's Program.world_screws / lean_points / world_points (the same formulas);
 * and the entry of the readable bases (describe: the systems of _kernel_describe.c made into
 * ScrewDescription objects).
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

/* ---------------------------------------------------------------------------------------- describe */

static PyObject *KEYS[6]; /* the fields of ScrewDescription, interned */
static const char *KEY_NAMES[6] = {"kind", "point", "direction", "pitch", "coords", "text"};

/* The ScrewDescription objects of this system's described screws (as ScrewDescription._of: the fields set
 * by object.__setattr__), as a tuple; views: the read-only points, directions and coords arrays. */
static PyObject *objects(Out *o, PyObject *cls, PyObject *words, PyObject **views) {
    int n = o->count - o->first;
    PyObject *out = PyTuple_New(n), *none = PyTuple_New(0);
    for (int i = 0; out && none && i < n; i++) {
        int at = o->first + i;
        PyObject *obj = PyBaseObject_Type.tp_new((PyTypeObject *)cls, none, NULL);
        PyObject *v[6] = {PyTuple_GetItem(words, 3 * o->role + o->kinds[i]), PySequence_GetItem(views[0], at),
                          PySequence_GetItem(views[1], at), PyFloat_FromDouble(o->pitches[i]),
                          PySequence_GetItem(views[2], at), o->texts[i]};
        Py_XINCREF(v[0]);
        o->texts[i] = NULL; /* v[5] owns it now */
        int bad = !obj;
        for (int k = 0; k < 6; k++) {
            if (!bad && (!v[k] || PyObject_GenericSetAttr(obj, KEYS[k], v[k]))) bad = 1;
            Py_XDECREF(v[k]);
        }
        if (bad) {
            Py_XDECREF(obj);
            Py_CLEAR(out);
            break;
        }
        PyTuple_SET_ITEM(out, i, obj);
    }
    Py_XDECREF(none);
    return out;
}

static void drop_texts(Out *o) {
    for (int i = 0; i < o->count - o->first; i++) Py_CLEAR(o->texts[i]);
}

/* describe(rows, systems, refs, rules, numbers, coords, views, cls, words): the readable bases of S systems
 * in one call. rows (N x 6) holds every system's rows; systems (S x 6, int64): a_start, a_count, c_start,
 * c_count (the subsystem; 0 rows: none), role (0 wrench, 1 twist, 2 screw), the row of refs (R x 3) it is
 * described about; rules: Reading above. Writes each described screw's point and direction into a row of
 * numbers (x 6) and its unit coordinates into coords (x 6) (at least 6 S rows each); views: a tuple of
 * three read-only arrays whose rows the descriptions hold (points, directions, coords: views of those);
 * cls: ScrewDescription; words: the 9 kind words (3 per role). Returns the list of S tuples of
 * ScrewDescription and the list of their bases (views of coords: the rows of each system's), or None when an SVD did not converge or a system has more than MAXR rows (the caller
 * then takes the reference path). */
PyObject *describe_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *ob[6], *views_tuple, *cls, *words, *views[3];
    if (!PyArg_ParseTuple(args, "OOOOOOO!O!O!", &ob[0], &ob[1], &ob[2], &ob[3], &ob[4], &ob[5], &PyTuple_Type,
                          &views_tuple, &PyType_Type, &cls, &PyTuple_Type, &words))
        return NULL;
    if (PyTuple_GET_SIZE(views_tuple) != 3 || PyTuple_GET_SIZE(words) != 9) {
        PyErr_SetString(PyExc_ValueError, "storm_core.analysis._kernel.describe: 3 views and 9 words expected");
        return NULL;
    }
    for (int i = 0; i < 3; i++) views[i] = PyTuple_GET_ITEM(views_tuple, i);
    for (int i = 0; i < 6; i++)
        if (!KEYS[i] && !(KEYS[i] = PyUnicode_InternFromString(KEY_NAMES[i]))) return NULL;
    Buf b[6];
    memset(b, 0, sizeof(b));
    PyObject *list = NULL, *bases = NULL, *result = NULL;
    if (get(ob[0], &b[0], 0, 1, 0, "rows") || get(ob[1], &b[1], 0, 0, 0, "systems") ||
        get(ob[2], &b[2], 0, 1, 0, "refs") || get(ob[3], &b[3], 0, 1, N_READING, "rules"))
        goto done;
    Py_ssize_t n_rows = b[0].view.len / 48, n_sys = b[1].view.len / 48, n_refs = b[2].view.len / 24;
    if (get(ob[4], &b[4], 1, 1, 36 * n_sys, "numbers") || get(ob[5], &b[5], 1, 1, 36 * n_sys, "coords"))
        goto done;
    const long long *sys = (const long long *)b[1].view.buf;
    int fits = 1;
    for (Py_ssize_t i = 0; i < n_sys; i++) {
        const long long *x = sys + 6 * i;
        if (x[0] < 0 || x[1] < 0 || x[2] < 0 || x[3] < 0 || x[0] + x[1] > n_rows || x[2] + x[3] > n_rows ||
            x[4] < 0 || x[4] > 2 || x[5] < 0 || x[5] >= n_refs) {
            PyErr_Format(PyExc_ValueError, "storm_core.analysis._kernel.describe: system %zd out of range", i);
            goto done;
        }
        if (x[1] > MAXR || x[3] > MAXR) fits = 0;
    }
    if (!fits) {
        result = Py_None;
        Py_INCREF(result);
        goto done;
    }
    list = PyList_New(n_sys);
    bases = PyList_New(n_sys);
    if (!list || !bases) goto done;
    Reading rd;
    memcpy(&rd, b[3].view.buf, sizeof(rd));
    Out o;
    memset(&o, 0, sizeof(o));
    o.r = &rd;
    o.numbers = (double *)b[4].view.buf;
    o.coords = (double *)b[5].view.buf;
    const double *rows = (const double *)b[0].view.buf, *refs = (const double *)b[2].view.buf;
    for (Py_ssize_t i = 0; i < n_sys; i++) {
        const long long *x = sys + 6 * i;
        o.role = (int)x[4];
        o.first = o.count;
        if (describe_one(&o, (int)x[1], rows + 6 * x[0], (int)x[3], rows + 6 * x[2], refs + 3 * x[5])) {
            drop_texts(&o);
            if (PyErr_Occurred()) goto done;
            result = Py_None; /* an SVD did not converge */
            Py_INCREF(result);
            goto done;
        }
        PyObject *t = objects(&o, cls, words, views);
        if (!t) {
            drop_texts(&o);
            goto done;
        }
        PyList_SET_ITEM(list, i, t);
        PyObject *basis = PySequence_GetSlice(views[2], o.first, o.count); /* its rows of coords */
        if (!basis) goto done;
        PyList_SET_ITEM(bases, i, basis);
    }
    result = PyTuple_Pack(2, list, bases);
done:
    Py_XDECREF(list);
    Py_XDECREF(bases);
    release(b, 6);
    return result;
}
