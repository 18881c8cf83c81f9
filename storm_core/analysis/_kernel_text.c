/* storm_core.analysis._kernel: the numbers and sentences of the described screws (storm_core.screws._describe:
 * _num, _fmt3), for _kernel_describe.c. A number prints as _num prints it: 4 significant digits by way of 12
 * (so that a value at a rounding boundary prints the same whichever side of it the computation's rounding
 * put it), Python's format '.4g'; "-0" prints "0". */
#include "_kernel.h"

void put(Text *t, const char *s) {
    size_t n = strlen(s), room = sizeof(t->s) - 1 - (size_t)t->n;
    if (n > room) n = room;
    memcpy(t->s + t->n, s, n);
    t->n += (int)n;
    t->s[t->n] = 0;
}

/* _num by Python's dtoa: repr of x to 12 digits, read back, formatted to 4; "-0" prints "0". */
static int num_slow(Text *t, double x) {
    char *a = PyOS_double_to_string(x, 'g', 12, 0, NULL);
    if (!a) return -1;
    double y = PyOS_string_to_double(a, NULL, NULL);
    PyMem_Free(a);
    if (y == -1.0 && PyErr_Occurred()) return -1;
    char *b = PyOS_double_to_string(y, 'g', 4, 0, NULL);
    if (!b) return -1;
    put(t, (strcmp(b, "-0") == 0 || strcmp(b, "-0.0") == 0) ? "0" : b);
    PyMem_Free(b);
    return 0;
}

static const double P10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* |x| times 10^s, one correctly rounded operation (powers of ten up to 1e22 are exact doubles). */
static double scaled(double a, int s) { return s >= 0 ? a * P10[s] : a / P10[-s]; }

/* _num(x): the 12-digit decimal D 10^(e - 11) of x as an integer (from |x| 10^(11 - e), within half an ulp,
 * below 1.3e-4: unambiguous unless its fraction is within 1e-3 of one half), then rounded to 4 digits on
 * that integer (the nearest double of D 10^(e - 11) is 1e-16 from it, the nearest 4-digit tie at least
 * 1e-12: it rounds alike, except at the tie itself, where the double decides: Python's dtoa), printed as
 * Python's format '.4g' (fixed notation for exponents -4..3, trailing zeros dropped). */
int num(Text *t, double x) {
    if (x == 0.0 || x == 1.0 || x == -1.0) { /* the most frequent numbers of unit directions */
        put(t, x == 0.0 ? "0" : x > 0.0 ? "1" : "-1");
        return 0;
    }
    double a = fabs(x);
    if (!isfinite(x) || a < 1e-11 || a >= 1e11) return num_slow(t, x);
    int e = (int)floor(log10(a)); /* maybe one off: corrected once below */
    double y = scaled(a, 11 - e);
    if (y >= 1e12) e++;
    else if (y < 1e11) e--;
    if (11 - e < 0 || 11 - e > 22) return num_slow(t, x);
    y = scaled(a, 11 - e);
    double whole = floor(y), frac = y - whole;
    if (!(y >= 1e11 && y < 1e12) || fabs(frac - 0.5) < 1e-3) return num_slow(t, x);
    long long d = (long long)whole + (frac > 0.5);
    if (d == 1000000000000LL) {
        d = 100000000000LL;
        e++;
    }
    long long q = d / 100000000LL, rem = d % 100000000LL;
    if (rem == 50000000LL) return num_slow(t, x);
    if (rem > 50000000LL) q++;
    if (q == 10000) {
        q = 1000;
        e++;
    }
    char dig[5] = {(char)('0' + q / 1000), (char)('0' + q / 100 % 10), (char)('0' + q / 10 % 10),
                   (char)('0' + q % 10), 0};
    int last = 3; /* the last significant digit: trailing zeros dropped */
    while (last > 0 && dig[last] == '0') last--;
    char out[32];
    int n = 0;
    if (x < 0) out[n++] = '-';
    if (e >= -4 && e < 4) {
        if (e < 0) {
            out[n++] = '0';
            out[n++] = '.';
            for (int i = 0; i < -e - 1; i++) out[n++] = '0';
            for (int i = 0; i <= last; i++) out[n++] = dig[i];
        } else {
            for (int i = 0; i <= e; i++) out[n++] = dig[i];
            if (last > e) {
                out[n++] = '.';
                for (int i = e + 1; i <= last; i++) out[n++] = dig[i];
            }
        }
    } else {
        out[n++] = dig[0];
        if (last > 0) {
            out[n++] = '.';
            for (int i = 1; i <= last; i++) out[n++] = dig[i];
        }
        n += snprintf(out + n, sizeof(out) - (size_t)n, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
    }
    out[n] = 0;
    put(t, out);
    return 0;
}

int vec3(Text *t, const double *v) {
    put(t, "(");
    for (int i = 0; i < 3; i++) {
        if (i) put(t, ", ");
        if (num(t, v[i])) return -1;
    }
    put(t, ")");
    return 0;
}

/* format_numbers(values): _num of each float64 of values, as a list of str (for the tests). */
PyObject *format_numbers_py(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *ob;
    if (!PyArg_ParseTuple(args, "O", &ob)) return NULL;
    Buf b;
    memset(&b, 0, sizeof(b));
    PyObject *out = NULL;
    if (get(ob, &b, 0, 1, 0, "values") == 0) {
        Py_ssize_t n = b.view.len / 8;
        out = PyList_New(n);
        for (Py_ssize_t i = 0; out && i < n; i++) {
            Text t;
            t.n = 0;
            t.s[0] = 0;
            PyObject *s = num(&t, ((const double *)b.view.buf)[i]) ? NULL : PyUnicode_FromString(t.s);
            if (!s) {
                Py_CLEAR(out);
                break;
            }
            PyList_SET_ITEM(out, i, s);
        }
    }
    release(&b, 1);
    return out;
}

