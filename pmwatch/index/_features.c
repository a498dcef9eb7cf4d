/* The features of many PMIs in one pass over their samples (pmwatch/index/join.py, which falls
 * back on numpy when this module was not built).
 *
 * Each PMI's samples are in time order, so every sum below adds a (PMI, channel) key's samples
 * in that order, as numpy's bincount over the samples sorted stably by key does: each PMI's
 * numbers are those of computing it alone. The build turns off floating-point contraction
 * (setup.py): a fused v * v + sum would round differently from numpy's product then sum.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

typedef struct {
    Py_buffer view;
    int taken;
} Arg;

/* A C-contiguous buffer of ``items`` native elements of ``itemsize`` bytes whose struct code is
 * one of ``codes`` (numpy's int64 is "l" on some platforms, "q" on others). */
static int take(PyObject *obj, Arg *arg, const char *codes, Py_ssize_t itemsize, Py_ssize_t items, int writable, const char *name)
{
    if (PyObject_GetBuffer(obj, &arg->view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0)
        return -1;
    arg->taken = 1;
    const char *format = arg->view.format;
    if (format[0] == '@' || format[0] == '=')
        format++;
    if (arg->view.itemsize != itemsize || format[0] == '\0' || format[1] != '\0' || strchr(codes, format[0]) == NULL ||
        arg->view.len != items * itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: %zd items of %zd bytes expected", name, items, itemsize);
        return -1;
    }
    return 0;
}

PyDoc_STRVAR(accumulate_doc,
"accumulate(ch, t, val, offsets, edges, size, bins, count, total, squares, lo, hi, rough, n_cell, s_cell)\n"
"--\n\n"
"Add the samples (ch int32, t int64, val float64; PMI i's are offsets[i]:offsets[i + 1], in time\n"
"order) into the per-key outputs, key = i * size + ch: count (int64), total, squares, lo, hi and\n"
"rough (the sum of |a - 2b + c| over consecutive samples) of n * size float64, and n_cell\n"
"(int64), s_cell (float64) of n * size * bins, bin b of PMI i holding the samples with\n"
"edges[i, b - 1] <= t < edges[i, b] (edges int64, n * (bins - 1)). The outputs start as zeros,\n"
"lo as +inf and hi as -inf; a NaN is its key's extreme.");

static PyObject *accumulate(PyObject *self, PyObject *args)
{
    PyObject *objs[15];
    Py_ssize_t size, bins;
    if (!PyArg_ParseTuple(args, "OOOOOnnOOOOOOOO", &objs[0], &objs[1], &objs[2], &objs[3], &objs[4], &size, &bins,
                          &objs[7], &objs[8], &objs[9], &objs[10], &objs[11], &objs[12], &objs[13], &objs[14]))
        return NULL;
    if (size < 1 || bins < 1) {
        PyErr_SetString(PyExc_ValueError, "size and bins must be at least 1");
        return NULL;
    }
    Arg a[15];
    memset(a, 0, sizeof a);
    PyObject *result = NULL;
    double *prev = NULL;
    Py_buffer probe;
    if (PyObject_GetBuffer(objs[3], &probe, PyBUF_C_CONTIGUOUS) < 0)
        return NULL;
    Py_ssize_t n = probe.len / (Py_ssize_t)sizeof(int64_t) - 1;
    PyBuffer_Release(&probe);
    if (PyObject_GetBuffer(objs[0], &probe, PyBUF_C_CONTIGUOUS) < 0)
        return NULL;
    Py_ssize_t samples = probe.len / (Py_ssize_t)sizeof(int32_t);
    PyBuffer_Release(&probe);
    if (n < 0 || (n && size > PY_SSIZE_T_MAX / n / bins / (Py_ssize_t)sizeof(double))) {
        PyErr_SetString(PyExc_ValueError, "offsets must hold n + 1 items, and n * size * bins fit in memory");
        return NULL;
    }
    Py_ssize_t keys = n * size, cells = keys * bins;
    if (take(objs[0], &a[0], "il", 4, samples, 0, "ch") < 0 || take(objs[1], &a[1], "lq", 8, samples, 0, "t") < 0 ||
        take(objs[2], &a[2], "d", 8, samples, 0, "val") < 0 || take(objs[3], &a[3], "lq", 8, n + 1, 0, "offsets") < 0 ||
        take(objs[4], &a[4], "lq", 8, n * (bins - 1), 0, "edges") < 0 || take(objs[7], &a[7], "lq", 8, keys, 1, "count") < 0 ||
        take(objs[8], &a[8], "d", 8, keys, 1, "total") < 0 || take(objs[9], &a[9], "d", 8, keys, 1, "squares") < 0 ||
        take(objs[10], &a[10], "d", 8, keys, 1, "lo") < 0 || take(objs[11], &a[11], "d", 8, keys, 1, "hi") < 0 ||
        take(objs[12], &a[12], "d", 8, keys, 1, "rough") < 0 || take(objs[13], &a[13], "lq", 8, cells, 1, "n_cell") < 0 ||
        take(objs[14], &a[14], "d", 8, cells, 1, "s_cell") < 0)
        goto done;
    const int32_t *ch = a[0].view.buf;
    const int64_t *t = a[1].view.buf, *offsets = a[3].view.buf, *edges = a[4].view.buf;
    const double *val = a[2].view.buf;
    int64_t *count = a[7].view.buf, *n_cell = a[13].view.buf;
    double *total = a[8].view.buf, *squares = a[9].view.buf, *lo = a[10].view.buf, *hi = a[11].view.buf;
    double *rough = a[12].view.buf, *s_cell = a[14].view.buf;
    if (n && (offsets[0] != 0 || offsets[n] != samples)) {
        PyErr_SetString(PyExc_ValueError, "offsets must run from 0 to the number of samples");
        goto done;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        if (offsets[i + 1] < offsets[i]) {
            PyErr_SetString(PyExc_ValueError, "offsets must not decrease");
            goto done;
        }
    }
    for (Py_ssize_t j = 0; j < samples; j++) {
        if (ch[j] < 0 || ch[j] >= size) {
            PyErr_Format(PyExc_ValueError, "channel id %d outside 0 .. %zd", (int)ch[j], size - 1);
            goto done;
        }
    }
    prev = PyMem_RawMalloc(2 * (size_t)(keys ? keys : 1) * sizeof(double)); /* per key: the last two values */
    if (prev == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t i = 0; i < n; i++) {
        const int64_t *edge = edges + i * (bins - 1);
        Py_ssize_t bin = 0;
        for (int64_t j = offsets[i]; j < offsets[i + 1]; j++) {
            while (bin < bins - 1 && t[j] >= edge[bin])
                bin++;
            Py_ssize_t k = i * size + ch[j];
            double v = val[j];
            int64_t seen = count[k]++;
            total[k] += v;
            double square = v * v;
            squares[k] += square;
            if (seen == 0) {
                lo[k] = hi[k] = v;
            } else {
                if (!(lo[k] < v || isnan(lo[k])))
                    lo[k] = v;
                if (!(hi[k] > v || isnan(hi[k])))
                    hi[k] = v;
            }
            if (seen >= 2) {
                double second = v - 2.0 * prev[2 * k];
                second += prev[2 * k + 1];
                rough[k] += fabs(second);
            }
            prev[2 * k + 1] = prev[2 * k];
            prev[2 * k] = v;
            n_cell[k * bins + bin]++;
            s_cell[k * bins + bin] += v;
        }
    }
    Py_END_ALLOW_THREADS
    result = Py_None;
    Py_INCREF(result);
done:
    PyMem_RawFree(prev);
    for (int i = 0; i < 15; i++)
        if (a[i].taken)
            PyBuffer_Release(&a[i].view);
    return result;
}

static PyMethodDef methods[] = {
    {"accumulate", accumulate, METH_VARARGS, accumulate_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "pmwatch.index._features",
    "The features of many PMIs in one pass over their samples (see pmwatch/index/join.py).", -1, methods,
};

PyMODINIT_FUNC PyInit__features(void)
{
    return PyModule_Create(&module);
}
