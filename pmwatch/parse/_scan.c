/* The bulk reader's byte passes in one: a window's skeleton and its runs of numeric characters,
 * each run's value as Python's float() reads it (pmwatch/parse/bulk.py, which falls back on
 * numpy and Arrow when this module was not built).
 *
 * A run's value: runs of up to 19 significant digits whose value fits in 53 bits, with at most
 * 22 digits after the point, are exact integers divided by an exact power of ten, one correctly
 * rounded IEEE division (Clinger's fast path); any other run is converted by
 * PyOS_string_to_double, which float() uses. A run float() refuses ("1-2", ".", "-") is bad.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <float.h>
#include <stdint.h>
#include <string.h>

/* the fast path needs doubles evaluated as doubles (not x87 extended precision) */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
#define FAST_PATH 1
#else
#define FAST_PATH 0
#endif

enum { OK = 0, BAD = 1, SLOW = 2 };

static uint8_t numeric[256];

static const double powers[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
};

/* Per run of numeric characters: its offset and length, its value, and OK, BAD or SLOW. */
typedef struct {
    int64_t *start, *length;
    double *value;
    uint8_t *bad;
    Py_ssize_t n, capacity;
} Runs;

/* Room for twice the runs (4096 at first). -1: out of memory; what was noted stays valid. */
static int grow(Runs *r)
{
    Py_ssize_t capacity = r->capacity ? 2 * r->capacity : 4096;
    int64_t *start = PyMem_RawRealloc(r->start, capacity * sizeof(int64_t));
    if (start == NULL)
        return -1;
    r->start = start;
    int64_t *length = PyMem_RawRealloc(r->length, capacity * sizeof(int64_t));
    if (length == NULL)
        return -1;
    r->length = length;
    double *value = PyMem_RawRealloc(r->value, capacity * sizeof(double));
    if (value == NULL)
        return -1;
    r->value = value;
    uint8_t *bad = PyMem_RawRealloc(r->bad, capacity);
    if (bad == NULL)
        return -1;
    r->bad = bad;
    r->capacity = capacity;
    return 0;
}

static void release(Runs *r)
{
    PyMem_RawFree(r->start);
    PyMem_RawFree(r->length);
    PyMem_RawFree(r->value);
    PyMem_RawFree(r->bad);
}

/* Copy the non-numeric bytes of data[0:n] to skeleton (returns how many) and note every run of
 * numeric bytes with its value: OK, BAD (float() refuses it) or SLOW (outside the fast path, for
 * convert_slow). -1: out of memory. Touches no Python object: runs without the GIL. */
static Py_ssize_t split(const unsigned char *data, Py_ssize_t n, char *skeleton, Runs *runs)
{
    Py_ssize_t kept = 0, i = 0;
    while (i < n) {
        Py_ssize_t j = i;
        while (j < n && !numeric[data[j]])
            j++;
        memcpy(skeleton + kept, data + i, j - i);
        kept += j - i;
        if (j == n)
            break;
        /* a run: -?digits with at most one point, read as it is scanned */
        Py_ssize_t first = j;
        int negative = data[j] == '-', digits = 0, after_point = 0, point = 0, any_digit = 0, status = OK;
        uint64_t m = 0;
        for (j += negative; j < n; j++) {
            unsigned int c = data[j], d = c - '0';
            if (d < 10) {
                any_digit = 1;
                after_point += point;
                if (m == 0 && d == 0)
                    continue; /* a leading zero only scales */
                if (++digits > 19)
                    status |= SLOW;
                else
                    m = m * 10 + d;
            }
            else if (c == '.') {
                status |= point ? BAD : OK; /* a second point */
                point = 1;
            }
            else if (c == '-') {
                status |= BAD; /* a sign inside */
            }
            else {
                break;
            }
        }
        if (!any_digit)
            status |= BAD;
        if (!FAST_PATH || m > ((uint64_t)1 << 53) || after_point > 22)
            status |= SLOW;
        if (runs->n == runs->capacity && grow(runs) < 0)
            return -1;
        Py_ssize_t k = runs->n++;
        runs->start[k] = first;
        runs->length[k] = j - first;
        runs->value[k] = 0.0;
        if (status == OK) {
            double v = (double)m / powers[after_point];
            runs->value[k] = negative ? -v : v;
        }
        runs->bad[k] = (uint8_t)(status & BAD ? BAD : status);
        i = j;
    }
    return kept;
}

/* The runs outside the fast path, as float() reads them (needs the GIL). */
static int convert_slow(const unsigned char *data, Runs *runs)
{
    char small[64];
    for (Py_ssize_t k = 0; k < runs->n; k++) {
        if (runs->bad[k] != SLOW)
            continue;
        Py_ssize_t size = runs->length[k];
        char *text = size < (Py_ssize_t)sizeof(small) ? small : PyMem_Malloc(size + 1);
        if (text == NULL) {
            PyErr_NoMemory();
            return -1;
        }
        memcpy(text, data + runs->start[k], size);
        text[size] = '\0';
        char *end = NULL;
        double v = PyOS_string_to_double(text, &end, NULL);
        if (v == -1.0 && PyErr_Occurred()) {
            if (!PyErr_ExceptionMatches(PyExc_ValueError)) {
                if (text != small)
                    PyMem_Free(text);
                return -1;
            }
            PyErr_Clear();
            runs->bad[k] = BAD;
        }
        else {
            runs->bad[k] = end == text + size ? OK : BAD;
            runs->value[k] = runs->bad[k] == OK ? v : 0.0;
        }
        if (text != small)
            PyMem_Free(text);
    }
    return 0;
}

PyDoc_STRVAR(scan_doc,
"scan(data, /) -> (skeleton, start, length, value, bad)\n\n"
"The bytes of data without its numeric characters (-.0-9), and per run of numeric characters:\n"
"its offset and length (int64), its value as float() reads it (float64, 0.0 if bad) and whether\n"
"float() refuses it (one byte, 0 or 1). The arrays are bytes, for numpy.frombuffer.");

static PyObject *scan(PyObject *module, PyObject *arg)
{
    Py_buffer view;
    if (PyObject_GetBuffer(arg, &view, PyBUF_SIMPLE) < 0)
        return NULL;
    const unsigned char *data = view.buf;
    Py_ssize_t n = view.len;
    PyObject *skeleton = PyBytes_FromStringAndSize(NULL, n);
    if (skeleton == NULL) {
        PyBuffer_Release(&view);
        return NULL;
    }
    Runs runs = {0};
    Py_ssize_t kept = grow(&runs); /* (arrays, even for no runs) */
    if (kept == 0) {
        Py_BEGIN_ALLOW_THREADS
        kept = split(data, n, PyBytes_AS_STRING(skeleton), &runs);
        Py_END_ALLOW_THREADS
    }
    PyObject *result = NULL;
    if (kept < 0) {
        PyErr_NoMemory();
        goto done;
    }
    if (convert_slow(data, &runs) < 0 || _PyBytes_Resize(&skeleton, kept) < 0)
        goto done;
    for (Py_ssize_t k = 0; k < runs.n; k++)
        runs.bad[k] = runs.bad[k] != OK;
    result = Py_BuildValue("(Oy#y#y#y#)", skeleton,
                           (const char *)runs.start, runs.n * (Py_ssize_t)sizeof(int64_t),
                           (const char *)runs.length, runs.n * (Py_ssize_t)sizeof(int64_t),
                           (const char *)runs.value, runs.n * (Py_ssize_t)sizeof(double),
                           (const char *)runs.bad, runs.n);
done:
    Py_XDECREF(skeleton);
    release(&runs);
    PyBuffer_Release(&view);
    return result;
}

static PyMethodDef methods[] = {
    {"scan", scan, METH_O, scan_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "pmwatch.parse._scan",
    "The bulk reader's byte passes, compiled (see pmwatch/parse/bulk.py).", -1, methods,
};

PyMODINIT_FUNC PyInit__scan(void)
{
    for (const char *c = "-.0123456789"; *c; c++)
        numeric[(unsigned char)*c] = 1;
    return PyModule_Create(&module);
}
