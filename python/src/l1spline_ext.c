/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * l1spline._ext: the CPython extension over libl1spline.so (NumPy C API).
 *
 * The Python layer (l1spline/_api.py) checks shapes and converts inputs to
 * C-contiguous float64 arrays; this layer only takes their data pointers
 * (no copy), allocates the output arrays, and calls the library with the GIL
 * released. Every library status becomes an exception carrying the report's
 * index and column (raise_status).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <dlfcn.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <l1spline/l1spline.h>

#include "l1spline_method.h"

#define L1S_STR2(x) #x
#define L1S_STR(x) L1S_STR2(x)
/* The header's version, fixed when this extension was compiled. */
#define HEADER_VERSION                                                                             \
    L1S_STR(L1S_VERSION_MAJOR) "." L1S_STR(L1S_VERSION_MINOR) "." L1S_STR(L1S_VERSION_PATCH)

/* Points per l1s_curve_eval call when only one derivative is kept: bounds
 * the scratch buffer for the lower derivatives. */
#define EVAL_BLOCK 1024

/* ---------------------------------------------------------------------- */
/* Errors                                                                  */

static const char *status_name(l1s_status st)
{
    static const char *const names[] = {
        "L1S_OK",         "L1S_ERR_NULL",       "L1S_ERR_TOO_FEW",        "L1S_ERR_DIM",
        "L1S_ERR_ORDER",  "L1S_ERR_NOT_FINITE", "L1S_ERR_NOT_INCREASING", "L1S_ERR_DUPLICATE",
        "L1S_ERR_PERIOD", "L1S_ERR_OVERFLOW",   "L1S_ERR_NOMEM",          "L1S_ERR_DOMAIN",
        "L1S_ERR_ARG",    "L1S_ERR_CALLBACK",   "L1S_ERR_STATE",          "L1S_ERR_THREAD",
        "L1S_ERR_SOLVER", "L1S_ERR_UNSUPPORTED"};
    size_t k = (size_t)st;
    return k < sizeof names / sizeof names[0] ? names[k] : "L1S_ERR_UNKNOWN";
}

/* Bad data and arguments are ValueError, resources MemoryError, the rest
 * (threads, solver, internal states) RuntimeError. */
static PyObject *exception_type(l1s_status st)
{
    switch (st) {
    case L1S_ERR_TOO_FEW:
    case L1S_ERR_DIM:
    case L1S_ERR_ORDER:
    case L1S_ERR_NOT_FINITE:
    case L1S_ERR_NOT_INCREASING:
    case L1S_ERR_DUPLICATE:
    case L1S_ERR_PERIOD:
    case L1S_ERR_DOMAIN:
    case L1S_ERR_ARG:
        return PyExc_ValueError;
    case L1S_ERR_NOMEM:
    case L1S_ERR_OVERFLOW:
        return PyExc_MemoryError;
    default:
        return PyExc_RuntimeError;
    }
}

/* Where a failure happened, as far as the call can tell. */
typedef struct where {
    int has_index;  /* index names a point (fits, streams) or a parameter (evaluation) */
    int has_column; /* column is meaningful for this status */
    size_t index;
    size_t column;
    const char *what; /* "point" or "t" */
    int has_value;    /* evaluation: value is t[index] */
    double value;
} where;

static where where_none(void)
{
    where w = {0, 0, 0, 0, "point", 0, 0.0};
    return w;
}

/* The report of a fit: which fields the status fills (l1spline.h). */
static where where_report(l1s_status st, const l1s_report *rep)
{
    where w = where_none();
    w.index = rep->index;
    w.column = rep->column;
    w.has_index = st == L1S_ERR_NOT_FINITE || st == L1S_ERR_NOT_INCREASING ||
                  st == L1S_ERR_DUPLICATE || st == L1S_ERR_PERIOD || st == L1S_ERR_TOO_FEW;
    w.has_column = st == L1S_ERR_NOT_FINITE || st == L1S_ERR_PERIOD;
    return w;
}

/* Sets the exception for st: message "<status message>: point I, column C
 * (<STATUS_NAME>)", attributes status, status_name, index, column (None
 * where not applicable). Returns NULL for `return raise_status(...)`. */
static PyObject *raise_status(l1s_status st, where w)
{
    char msg[512];
    const char *text = l1s_status_message(st);
    if (w.has_value)
        snprintf(msg, sizeof msg, "%s: %s[%zu] = %.17g (%s)", text, w.what, w.index, w.value,
                 status_name(st));
    else if (st == L1S_ERR_TOO_FEW && w.has_index)
        snprintf(msg, sizeof msg, "%s: %zu usable (%s)", text, w.index, status_name(st));
    else if (w.has_index && w.has_column)
        snprintf(msg, sizeof msg, "%s: %s %zu, column %zu (%s)", text, w.what, w.index, w.column,
                 status_name(st));
    else if (w.has_index)
        snprintf(msg, sizeof msg, "%s: %s %zu (%s)", text, w.what, w.index, status_name(st));
    else
        snprintf(msg, sizeof msg, "%s (%s)", text, status_name(st));
    PyObject *type = exception_type(st);
    PyObject *exc = PyObject_CallFunction(type, "s", msg);
    if (!exc)
        return NULL;
    PyObject *attrs[4] = {PyLong_FromLong((long)st), PyUnicode_FromString(status_name(st)),
                          w.has_index ? PyLong_FromSize_t(w.index) : Py_NewRef(Py_None),
                          w.has_column ? PyLong_FromSize_t(w.column) : Py_NewRef(Py_None)};
    static const char *const names[4] = {"status", "status_name", "index", "column"};
    int bad = 0;
    for (int k = 0; k < 4; k++) {
        bad = bad || !attrs[k] || PyObject_SetAttrString(exc, names[k], attrs[k]) < 0;
        Py_XDECREF(attrs[k]);
    }
    if (bad) {
        Py_DECREF(exc);
        return NULL;
    }
    PyErr_SetObject(type, exc);
    Py_DECREF(exc);
    return NULL;
}

/* ---------------------------------------------------------------------- */
/* Arguments                                                               */

/* The Python layer passes C-contiguous, aligned float64 arrays; anything
 * else is a bug there, reported as TypeError rather than read wrongly. */
static PyArrayObject *input_array(PyObject *obj, int ndim, const char *name)
{
    if (!PyArray_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "%s: expected a numpy.ndarray", name);
        return NULL;
    }
    PyArrayObject *a = (PyArrayObject *)obj;
    if (PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_ISCARRAY_RO(a) || PyArray_ISBYTESWAPPED(a) ||
        PyArray_NDIM(a) != ndim) {
        PyErr_Format(PyExc_TypeError, "%s: expected a C-contiguous float64 array of %d dimensions",
                     name, ndim);
        return NULL;
    }
    return a;
}

static size_t dim_of(PyArrayObject *a, int k)
{
    return (size_t)PyArray_DIM(a, k);
}
static const double *data_of(PyArrayObject *a)
{
    return (const double *)PyArray_DATA(a);
}

/* Options in the order every fit function takes them. */
#define OPTION_FORMAT "iiiiiinpi"
#define OPTION_ARGS(o)                                                                             \
    &(o)->order, &(o)->closed, &frame_arg, &(o)->drop_duplicates, &engine_arg, &(o)->threads,      \
        &chunk_arg, &(o)->pin, &param_arg

static int finish_options(l1s_options *o, int frame, int engine, Py_ssize_t chunk, int param)
{
    if (param < L1S_PARAM_CHORDAL || param > L1S_PARAM_UNIFORM) {
        PyErr_SetString(PyExc_ValueError, "param: unknown value");
        return -1;
    }
    o->param = (l1s_param)param;
    if (frame != L1S_FRAME_LOCAL && frame != L1S_FRAME_AXES) {
        PyErr_SetString(PyExc_ValueError, "frame: unknown value");
        return -1;
    }
    if (engine < L1S_ENGINE_AUTO || engine > L1S_ENGINE_PIPELINE) {
        PyErr_SetString(PyExc_ValueError, "engine: unknown value");
        return -1;
    }
    if (chunk < 0 || o->threads < 0) {
        PyErr_SetString(PyExc_ValueError, "threads and chunk must not be negative");
        return -1;
    }
    o->frame = (l1s_frame)frame;
    o->engine = (l1s_engine)engine;
    o->chunk = (size_t)chunk;
    return 0;
}

/* The order is checked before any allocation sized by it. */
static int order_ok(int order)
{
    if (order >= 1 && order <= L1S_MAX_ORDER)
        return 1;
    raise_status(L1S_ERR_ORDER, where_none());
    return 0;
}

/* The derivative method of the optional last argument: None is the local
 * method (fn = NULL), else a capsule from l1spline._global. */
static int method_of(PyObject *obj, l1spy_method *m)
{
    m->fn = NULL;
    m->ctx = NULL;
    if (!obj || obj == Py_None)
        return 0;
    const l1spy_method *p = PyCapsule_GetPointer(obj, L1SPY_METHOD_CAPSULE);
    if (!p)
        return -1;
    *m = *p;
    return 0;
}

/* ---------------------------------------------------------------------- */
/* The arguments of the fits                                               */

/* (a, b, the options..., method=None): 0, or -1 with the exception set. */
static int fit_args(PyObject *args, PyObject **a, PyObject **b, l1s_options *o, l1spy_method *meth)
{
    l1s_options_init(o);
    int frame_arg = 0, engine_arg = 0, param_arg = 0;
    Py_ssize_t chunk_arg = 0;
    PyObject *method_arg = NULL;
    if (!PyArg_ParseTuple(args, "OO" OPTION_FORMAT "|O", a, b, OPTION_ARGS(o), &method_arg) ||
        finish_options(o, frame_arg, engine_arg, chunk_arg, param_arg) ||
        method_of(method_arg, meth))
        return -1;
    return 0;
}

/* Functional data: x (n) and y (n x m); the order checked when order >= 0
 * (before the shapes are compared). 0, or -1 with the exception set. */
static int functional_inputs(PyObject *xo, PyObject *yo, int order, PyArrayObject **x,
                             PyArrayObject **y, size_t *n, size_t *m)
{
    *x = input_array(xo, 1, "x");
    *y = *x ? input_array(yo, 2, "y") : NULL;
    if (!*y || (order >= 0 && !order_ok(order)))
        return -1;
    *n = dim_of(*x, 0);
    *m = dim_of(*y, 1);
    if (dim_of(*y, 0) != *n) {
        PyErr_Format(PyExc_ValueError, "y has %zu rows for %zu abscissae", dim_of(*y, 0), *n);
        return -1;
    }
    return 0;
}

/* Points (n x d) and parameters u (n) or None; the order as above. */
static int curve_inputs(PyObject *po, PyObject *uo, int order, PyArrayObject **p, PyArrayObject **u,
                        size_t *n, size_t *d)
{
    *u = NULL;
    if (!(*p = input_array(po, 2, "points")))
        return -1;
    if (uo != Py_None && !(*u = input_array(uo, 1, "u")))
        return -1;
    if (order >= 0 && !order_ok(order))
        return -1;
    *n = dim_of(*p, 0);
    *d = dim_of(*p, 1);
    if (*u && dim_of(*u, 0) != *n) {
        PyErr_Format(PyExc_ValueError, "u has %zu values for %zu points", dim_of(*u, 0), *n);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------- */
/* Fits returning derivative arrays                                        */

static PyObject *ext_fit_functional(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *xo, *yo;
    l1s_options o;
    l1spy_method meth;
    if (fit_args(args, &xo, &yo, &o, &meth) < 0)
        return NULL;
    PyArrayObject *x, *y;
    size_t n, m;
    if (functional_inputs(xo, yo, o.order, &x, &y, &n, &m) < 0)
        return NULL;
    npy_intp dims[3] = {o.order, (npy_intp)n, (npy_intp)m};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(3, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    l1s_report rep;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_fit_functional_with(n, m, data_of(x), data_of(y), &o, meth.fn, meth.ctx,
                                 (double *)PyArray_DATA(out), &rep);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, where_report(st, &rep));
    }
    return (PyObject *)out;
}

/* Returns (u, deriv) with deriv of shape (K, rows, d): rows = n minus the
 * dropped duplicates (the library compacts the blocks, so they are copied
 * into an array of the smaller shape then). */

/* Dropped duplicates: the fit's K blocks (and u) hold only `points` rows;
 * *deriv and *u_out are replaced by arrays of that size (both released on
 * failure, then -1 with the Python error set). */
static int pack_kept(PyArrayObject **deriv, PyArrayObject **u_out, int order, size_t points,
                     size_t d)
{
    npy_intp small[3] = {order, (npy_intp)points, (npy_intp)d};
    PyArrayObject *packed = (PyArrayObject *)PyArray_SimpleNew(3, small, NPY_DOUBLE);
    PyArrayObject *u_packed =
        packed ? (PyArrayObject *)PyArray_SimpleNew(1, small + 1, NPY_DOUBLE) : NULL;
    if (u_packed) {
        memcpy(PyArray_DATA(packed), PyArray_DATA(*deriv),
               (size_t)order * points * d * sizeof(double));
        memcpy(PyArray_DATA(u_packed), PyArray_DATA(*u_out), points * sizeof(double));
    } else {
        Py_XDECREF(packed);
        packed = NULL;
    }
    Py_DECREF(*deriv);
    Py_DECREF(*u_out);
    *deriv = packed;
    *u_out = u_packed;
    return packed ? 0 : -1;
}

static PyObject *ext_fit_curve(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *po, *uo;
    l1s_options o;
    l1spy_method meth;
    if (fit_args(args, &po, &uo, &o, &meth) < 0)
        return NULL;
    PyArrayObject *p, *u;
    size_t n, d;
    if (curve_inputs(po, uo, o.order, &p, &u, &n, &d) < 0)
        return NULL;
    npy_intp dims[3] = {o.order, (npy_intp)n, (npy_intp)d};
    PyArrayObject *deriv = (PyArrayObject *)PyArray_SimpleNew(3, dims, NPY_DOUBLE);
    PyArrayObject *u_out =
        deriv ? (PyArrayObject *)PyArray_SimpleNew(1, dims + 1, NPY_DOUBLE) : NULL;
    if (!u_out) {
        Py_XDECREF(deriv);
        return NULL;
    }
    l1s_report rep;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_fit_curve_with(n, d, data_of(p), u ? data_of(u) : NULL, &o, meth.fn, meth.ctx,
                            (double *)PyArray_DATA(u_out), (double *)PyArray_DATA(deriv), &rep);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(deriv);
        Py_DECREF(u_out);
        return raise_status(st, where_report(st, &rep));
    }
    if (rep.points < n) {
        if (pack_kept(&deriv, &u_out, o.order, rep.points, d) < 0)
            return NULL;
    }
    PyObject *res =
        Py_BuildValue("(NNn)", (PyObject *)u_out, (PyObject *)deriv, (Py_ssize_t)rep.dropped);
    return res;
}

/* ---------------------------------------------------------------------- */
/* The curve object                                                        */

typedef struct {
    PyObject_HEAD l1s_curve *curve;
    Py_ssize_t dropped;
} CurveObject;

static PyTypeObject CurveType;

static void curve_dealloc(CurveObject *self)
{
    l1s_curve_free(self->curve);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyObject *wrap_curve(l1s_curve *c, size_t dropped)
{
    CurveObject *obj = PyObject_New(CurveObject, &CurveType);
    if (!obj) {
        l1s_curve_free(c);
        return NULL;
    }
    obj->curve = c;
    obj->dropped = (Py_ssize_t)dropped;
    return (PyObject *)obj;
}

static PyObject *ext_curve_fit(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *po, *uo;
    l1s_options o;
    l1spy_method meth;
    if (fit_args(args, &po, &uo, &o, &meth) < 0)
        return NULL;
    PyArrayObject *p, *u;
    size_t n, d;
    if (curve_inputs(po, uo, -1, &p, &u, &n, &d) < 0)
        return NULL;
    l1s_curve *c = NULL;
    l1s_report rep;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_fit_with(&c, n, d, data_of(p), u ? data_of(u) : NULL, &o, meth.fn, meth.ctx,
                            &rep);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK)
        return raise_status(st, where_report(st, &rep));
    return wrap_curve(c, rep.dropped);
}

static PyObject *ext_curve_fit_functional(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *xo, *yo;
    l1s_options o;
    l1spy_method meth;
    if (fit_args(args, &xo, &yo, &o, &meth) < 0)
        return NULL;
    PyArrayObject *x, *y;
    size_t n, m;
    if (functional_inputs(xo, yo, -1, &x, &y, &n, &m) < 0)
        return NULL;
    l1s_curve *c = NULL;
    l1s_report rep;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_fit_functional_with(&c, n, m, data_of(x), data_of(y), &o, meth.fn, meth.ctx,
                                       &rep);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK)
        return raise_status(st, where_report(st, &rep));
    return wrap_curve(c, 0);
}

/* A read-only array over memory the curve owns; it keeps the curve alive. */
static PyObject *curve_view(CurveObject *self, const double *data, int ndim, npy_intp *dims)
{
    PyObject *arr = PyArray_New(&PyArray_Type, ndim, dims, NPY_DOUBLE, NULL, (void *)data, 0,
                                NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED, NULL);
    if (!arr)
        return NULL;
    Py_INCREF(self);
    if (PyArray_SetBaseObject((PyArrayObject *)arr, (PyObject *)self) < 0) {
        Py_DECREF(arr);
        return NULL;
    }
    return arr;
}

static PyObject *curve_params(CurveObject *self, PyObject *noargs)
{
    (void)noargs;
    npy_intp dims[1] = {(npy_intp)l1s_curve_knots(self->curve)};
    return curve_view(self, l1s_curve_params(self->curve), 1, dims);
}

static PyObject *curve_derivs(CurveObject *self, PyObject *arg)
{
    long j = PyLong_AsLong(arg);
    if (j == -1 && PyErr_Occurred())
        return NULL;
    if (j < 0 || j > l1s_curve_order(self->curve))
        return PyErr_Format(PyExc_ValueError, "derivs(j): j = %ld is outside 0..%d", j,
                            l1s_curve_order(self->curve));
    npy_intp dims[2] = {(npy_intp)l1s_curve_knots(self->curve),
                        (npy_intp)l1s_curve_dim(self->curve)};
    return curve_view(self, l1s_curve_derivs(self->curve, (int)j), 2, dims);
}

/* A parameter outside an open curve's domain (or not finite). */
static where where_param(PyArrayObject *t, size_t bad)
{
    where w = where_none();
    w.has_index = 1;
    w.index = bad;
    w.what = "t";
    if (bad < dim_of(t, 0)) {
        w.has_value = 1;
        w.value = data_of(t)[bad];
    }
    return w;
}

/* eval(t, nu): derivative nu at every t, shape (count, d). The library
 * writes derivatives 0..nu of each point; only nu is kept, so points go in
 * blocks through a scratch buffer unless nu == 0. */
static PyObject *curve_eval(CurveObject *self, PyObject *args)
{
    PyObject *to;
    int nu;
    if (!PyArg_ParseTuple(args, "Oi", &to, &nu))
        return NULL;
    PyArrayObject *t = input_array(to, 1, "t");
    if (!t)
        return NULL;
    int deg = 2 * l1s_curve_order(self->curve) + 1;
    if (nu < 0 || nu > deg)
        return PyErr_Format(PyExc_ValueError, "nu = %d is outside 0..%d", nu, deg);
    size_t count = dim_of(t, 0), d = l1s_curve_dim(self->curve);
    npy_intp dims[2] = {(npy_intp)count, (npy_intp)d};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    double *res = PyArray_DATA(out), *scratch = NULL;
    const double *tv = data_of(t);
    size_t row = ((size_t)nu + 1) * d, bad = 0;
    if (nu > 0 && count > 0 && !(scratch = malloc(EVAL_BLOCK * row * sizeof(double)))) {
        Py_DECREF(out);
        return PyErr_NoMemory();
    }
    l1s_status st = L1S_OK;
    Py_BEGIN_ALLOW_THREADS;
    if (nu == 0) {
        st = l1s_curve_eval(self->curve, count, tv, 0, res, &bad);
    } else {
        for (size_t k0 = 0; k0 < count && st == L1S_OK; k0 += EVAL_BLOCK) {
            size_t m = count - k0 < EVAL_BLOCK ? count - k0 : EVAL_BLOCK;
            st = l1s_curve_eval(self->curve, m, tv + k0, nu, scratch, &bad);
            if (st != L1S_OK) {
                bad += k0;
                break;
            }
            for (size_t k = 0; k < m; k++)
                memcpy(res + (k0 + k) * d, scratch + k * row + (size_t)nu * d, d * sizeof(double));
        }
    }
    Py_END_ALLOW_THREADS;
    free(scratch);
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, st == L1S_ERR_DOMAIN ? where_param(t, bad) : where_none());
    }
    return (PyObject *)out;
}

/* eval_all(t, nderiv): derivatives 0..nderiv, shape (count, nderiv + 1, d),
 * the library's own layout. */
static PyObject *curve_eval_all(CurveObject *self, PyObject *args)
{
    PyObject *to;
    int nderiv;
    if (!PyArg_ParseTuple(args, "Oi", &to, &nderiv))
        return NULL;
    PyArrayObject *t = input_array(to, 1, "t");
    if (!t)
        return NULL;
    int deg = 2 * l1s_curve_order(self->curve) + 1;
    if (nderiv < 0 || nderiv > deg)
        return PyErr_Format(PyExc_ValueError, "nderiv = %d is outside 0..%d", nderiv, deg);
    size_t count = dim_of(t, 0), bad = 0;
    npy_intp dims[3] = {(npy_intp)count, nderiv + 1, (npy_intp)l1s_curve_dim(self->curve)};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(3, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_eval(self->curve, count, data_of(t), nderiv, PyArray_DATA(out), &bad);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, st == L1S_ERR_DOMAIN ? where_param(t, bad) : where_none());
    }
    return (PyObject *)out;
}

static PyObject *curve_curvature(CurveObject *self, PyObject *to)
{
    PyArrayObject *t = input_array(to, 1, "t");
    if (!t)
        return NULL;
    size_t count = dim_of(t, 0), bad = 0;
    npy_intp dims[1] = {(npy_intp)count};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    l1s_status st = L1S_OK;
    Py_BEGIN_ALLOW_THREADS;
    if (count > 0)
        st = l1s_curve_curvature(self->curve, count, data_of(t), PyArray_DATA(out), &bad);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, st == L1S_ERR_DOMAIN ? where_param(t, bad) : where_none());
    }
    return (PyObject *)out;
}

static PyObject *curve_length(CurveObject *self, PyObject *args)
{
    double t0, t1, len = 0.0;
    if (!PyArg_ParseTuple(args, "dd", &t0, &t1))
        return NULL;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_length(self->curve, t0, t1, &len);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK)
        return raise_status(st, where_none());
    return PyFloat_FromDouble(len);
}

static PyObject *curve_sample(CurveObject *self, PyObject *args)
{
    Py_ssize_t count;
    int by;
    if (!PyArg_ParseTuple(args, "ni", &count, &by))
        return NULL;
    if (count < 0)
        return raise_status(L1S_ERR_ARG, where_none());
    npy_intp dims[1] = {(npy_intp)count};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_sample(self->curve, (size_t)count, (l1s_sample_by)by, PyArray_DATA(out));
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, where_none());
    }
    return (PyObject *)out;
}

static PyObject *curve_get_knots(CurveObject *self, void *unused)
{
    (void)unused;
    return PyLong_FromSize_t(l1s_curve_knots(self->curve));
}
static PyObject *curve_get_dim(CurveObject *self, void *unused)
{
    (void)unused;
    return PyLong_FromSize_t(l1s_curve_dim(self->curve));
}
static PyObject *curve_get_order(CurveObject *self, void *unused)
{
    (void)unused;
    return PyLong_FromLong(l1s_curve_order(self->curve));
}
static PyObject *curve_get_closed(CurveObject *self, void *unused)
{
    (void)unused;
    return PyBool_FromLong(l1s_curve_closed(self->curve));
}
static PyObject *curve_get_start(CurveObject *self, void *unused)
{
    (void)unused;
    return PyFloat_FromDouble(l1s_curve_start(self->curve));
}
static PyObject *curve_get_end(CurveObject *self, void *unused)
{
    (void)unused;
    return PyFloat_FromDouble(l1s_curve_end(self->curve));
}
static PyObject *curve_get_dropped(CurveObject *self, void *unused)
{
    (void)unused;
    return PyLong_FromSsize_t(self->dropped);
}

/* ---------------------------------------------------------------------- */
/* Queries and export (l1spline.h, "Queries and export")                   */

/* solve(coord, value) -> (t (count x 2: t0, t1), interval (count,) bool).
 * A first call sizes the array, the second fills it; the curve does not
 * change in between (it is immutable), so the counts agree. */
static PyObject *curve_solve(CurveObject *self, PyObject *args)
{
    Py_ssize_t coord;
    double value;
    if (!PyArg_ParseTuple(args, "nd", &coord, &value))
        return NULL;
    if (coord < 0)
        return raise_status(L1S_ERR_ARG, where_none());
    size_t count = 0;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_solve(self->curve, (size_t)coord, value, 0, NULL, &count);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK)
        return raise_status(st, where_none());
    l1s_root *roots = malloc((count ? count : 1) * sizeof *roots);
    if (!roots)
        return PyErr_NoMemory();
    size_t got = 0;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_solve(self->curve, (size_t)coord, value, count, roots, &got);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK || got != count) {
        free(roots);
        return st != L1S_OK
                   ? raise_status(st, where_none())
                   : PyErr_Format(PyExc_RuntimeError, "solve: %zu roots, then %zu", count, got);
    }
    npy_intp dt[2] = {(npy_intp)count, 2}, dk[1] = {(npy_intp)count};
    PyArrayObject *t = (PyArrayObject *)PyArray_SimpleNew(2, dt, NPY_DOUBLE);
    PyArrayObject *kind = t ? (PyArrayObject *)PyArray_SimpleNew(1, dk, NPY_BOOL) : NULL;
    if (!kind) {
        Py_XDECREF(t);
        free(roots);
        return NULL;
    }
    double *tv = PyArray_DATA(t);
    npy_bool *kv = PyArray_DATA(kind);
    for (size_t k = 0; k < count; k++) {
        tv[2 * k] = roots[k].t0;
        tv[2 * k + 1] = roots[k].t1;
        kv[k] = roots[k].kind == L1S_ROOT_INTERVAL;
    }
    free(roots);
    return Py_BuildValue("NN", t, kind);
}

/* integral(t0, t1) -> (d,). */
static PyObject *curve_integral(CurveObject *self, PyObject *args)
{
    double t0, t1;
    if (!PyArg_ParseTuple(args, "dd", &t0, &t1))
        return NULL;
    npy_intp dims[1] = {(npy_intp)l1s_curve_dim(self->curve)};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_integral(self->curve, t0, t1, PyArray_DATA(out));
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, where_none());
    }
    return (PyObject *)out;
}

/* antiderivative() -> a new Curve of order K + 1. */
static PyObject *curve_antiderivative(CurveObject *self, PyObject *noargs)
{
    (void)noargs;
    l1s_curve *c = NULL;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_antiderivative(self->curve, &c);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK)
        return raise_status(st, where_none());
    return wrap_curve(c, 0);
}

/* area() -> float. */
static PyObject *curve_area(CurveObject *self, PyObject *noargs)
{
    (void)noargs;
    double area = 0.0;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_area(self->curve, &area);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK)
        return raise_status(st, where_none());
    return PyFloat_FromDouble(area);
}

/* bezier(seg) -> (2K + 2, d); a short call, the GIL stays held. */
static PyObject *curve_bezier(CurveObject *self, PyObject *args)
{
    Py_ssize_t seg;
    if (!PyArg_ParseTuple(args, "n", &seg))
        return NULL;
    if (seg < 0)
        return raise_status(L1S_ERR_ARG, where_none());
    npy_intp dims[2] = {2 * (npy_intp)l1s_curve_order(self->curve) + 2,
                        (npy_intp)l1s_curve_dim(self->curve)};
    PyArrayObject *out = (PyArrayObject *)PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (!out)
        return NULL;
    l1s_status st = l1s_curve_bezier(self->curve, (size_t)seg, PyArray_DATA(out));
    if (st != L1S_OK) {
        Py_DECREF(out);
        return raise_status(st, where_none());
    }
    return (PyObject *)out;
}

/* bspline() -> (knots (nknots,), ctrl (nctrl, d)). */
static PyObject *curve_bspline(CurveObject *self, PyObject *noargs)
{
    (void)noargs;
    size_t nknots = 0, nctrl = 0;
    l1s_status st = l1s_curve_bspline(self->curve, NULL, &nknots, NULL, &nctrl);
    if (st != L1S_OK)
        return raise_status(st, where_none());
    npy_intp dk[1] = {(npy_intp)nknots};
    npy_intp dc[2] = {(npy_intp)nctrl, (npy_intp)l1s_curve_dim(self->curve)};
    PyArrayObject *knots = (PyArrayObject *)PyArray_SimpleNew(1, dk, NPY_DOUBLE);
    PyArrayObject *ctrl = knots ? (PyArrayObject *)PyArray_SimpleNew(2, dc, NPY_DOUBLE) : NULL;
    if (!ctrl) {
        Py_XDECREF(knots);
        return NULL;
    }
    double *kv = PyArray_DATA(knots), *cv = PyArray_DATA(ctrl);
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_curve_bspline(self->curve, kv, &nknots, cv, &nctrl);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(knots);
        Py_DECREF(ctrl);
        return raise_status(st, where_none());
    }
    return Py_BuildValue("NN", knots, ctrl);
}

static PyMethodDef curve_methods[] = {
    {"params", (PyCFunction)curve_params, METH_NOARGS, "Knot parameters (read-only view)."},
    {"derivs", (PyCFunction)curve_derivs, METH_O, "D^j at the knots (read-only view, n x d)."},
    {"eval", (PyCFunction)curve_eval, METH_VARARGS, "eval(t, nu) -> (count, d)."},
    {"eval_all", (PyCFunction)curve_eval_all, METH_VARARGS,
     "eval_all(t, nderiv) -> (count, nderiv + 1, d)."},
    {"curvature", (PyCFunction)curve_curvature, METH_O, "curvature(t) -> (count,)."},
    {"length", (PyCFunction)curve_length, METH_VARARGS, "length(t0, t1) -> float."},
    {"sample", (PyCFunction)curve_sample, METH_VARARGS, "sample(count, by) -> (count,)."},
    {"solve", (PyCFunction)curve_solve, METH_VARARGS,
     "solve(coord, value) -> (t (count, 2), interval (count,))."},
    {"integral", (PyCFunction)curve_integral, METH_VARARGS, "integral(t0, t1) -> (d,)."},
    {"antiderivative", (PyCFunction)curve_antiderivative, METH_NOARGS,
     "antiderivative() -> Curve of order K + 1."},
    {"area", (PyCFunction)curve_area, METH_NOARGS, "area() -> float (closed, d = 2)."},
    {"bezier", (PyCFunction)curve_bezier, METH_VARARGS, "bezier(seg) -> (2K + 2, d)."},
    {"bspline", (PyCFunction)curve_bspline, METH_NOARGS,
     "bspline() -> (knots (nknots,), ctrl (nctrl, d))."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef curve_getset[] = {
    {"knots", (getter)curve_get_knots, NULL, "number of distinct knots", NULL},
    {"dim", (getter)curve_get_dim, NULL, "dimension d", NULL},
    {"order", (getter)curve_get_order, NULL, "order K", NULL},
    {"closed", (getter)curve_get_closed, NULL, "closed curve", NULL},
    {"start", (getter)curve_get_start, NULL, "domain start", NULL},
    {"end", (getter)curve_get_end, NULL, "domain end", NULL},
    {"dropped", (getter)curve_get_dropped, NULL, "duplicates dropped by the fit", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject CurveType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "l1spline._ext.Curve",
    .tp_basicsize = sizeof(CurveObject),
    .tp_dealloc = (destructor)curve_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "An l1s_curve (made by curve_fit or curve_fit_functional).",
    .tp_methods = curve_methods,
    .tp_getset = curve_getset,
};

/* ---------------------------------------------------------------------- */
/* Streams                                                                 */

/* Finished points are gathered by the callback into plain C buffers (no
 * Python calls, so the push runs without the GIL) and handed out as arrays
 * when the push returns. */
typedef struct {
    PyObject_HEAD l1s_stream *stream;
    size_t d;
    int order;
    int busy;  /* a push or finish is running (possibly without the GIL) */
    int nomem; /* the callback could not grow its buffers */
    size_t count, cap;
    int64_t *index;
    double *u;
    double *rows; /* count x (K + 1) x d, the callback's layout */
} StreamObject;

static PyTypeObject StreamType;

static int stream_collect(void *user, size_t index, double u, const double *derivs)
{
    StreamObject *s = user;
    size_t width = ((size_t)s->order + 1) * s->d;
    if (s->count == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 256;
        int64_t *ni = realloc(s->index, cap * sizeof *ni);
        if (ni)
            s->index = ni;
        double *nu = ni ? realloc(s->u, cap * sizeof *nu) : NULL;
        if (nu)
            s->u = nu;
        double *nr = nu ? realloc(s->rows, cap * width * sizeof *nr) : NULL;
        if (!nr) {
            s->nomem = 1;
            return 1;
        }
        s->rows = nr;
        s->cap = cap;
    }
    s->index[s->count] = (int64_t)index;
    s->u[s->count] = u;
    memcpy(s->rows + s->count * width, derivs, width * sizeof(double));
    s->count++;
    return 0;
}

static PyObject *stream_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    (void)kw;
    Py_ssize_t d;
    int order, frame, drop, param = L1S_PARAM_CHORDAL;
    if (!PyArg_ParseTuple(args, "niip|i", &d, &order, &frame, &drop, &param))
        return NULL;
    if (param < L1S_PARAM_CHORDAL || param > L1S_PARAM_UNIFORM)
        return PyErr_Format(PyExc_ValueError, "param: unknown value");
    if (d < 0)
        return raise_status(L1S_ERR_DIM, where_none());
    if (!order_ok(order))
        return NULL;
    StreamObject *s = (StreamObject *)type->tp_alloc(type, 0);
    if (!s)
        return NULL;
    s->d = (size_t)d;
    s->order = order;
    l1s_options o;
    l1s_options_init(&o);
    o.order = order;
    o.frame = frame ? L1S_FRAME_AXES : L1S_FRAME_LOCAL;
    o.drop_duplicates = drop;
    o.param = (l1s_param)param;
    l1s_status st = l1s_stream_create(&s->stream, s->d, &o, stream_collect, s);
    if (st != L1S_OK) {
        Py_DECREF(s);
        return raise_status(st, where_none());
    }
    return (PyObject *)s;
}

static void stream_dealloc(StreamObject *s)
{
    l1s_stream_free(s->stream);
    free(s->index);
    free(s->u);
    free(s->rows);
    Py_TYPE(s)->tp_free((PyObject *)s);
}

/* (index, u, points, derivs) of the points gathered, derivs as (K, count,
 * d) like the fits; empties the buffers. */
static PyObject *stream_take(StreamObject *s)
{
    size_t c = s->count, d = s->d, K = (size_t)s->order, width = (K + 1) * d;
    npy_intp n1[1] = {(npy_intp)c}, n2[2] = {(npy_intp)c, (npy_intp)d},
             n3[3] = {(npy_intp)K, (npy_intp)c, (npy_intp)d};
    PyObject *idx = PyArray_SimpleNew(1, n1, NPY_INT64);
    PyObject *u = PyArray_SimpleNew(1, n1, NPY_DOUBLE);
    PyObject *pts = PyArray_SimpleNew(2, n2, NPY_DOUBLE);
    PyObject *der = PyArray_SimpleNew(3, n3, NPY_DOUBLE);
    if (!idx || !u || !pts || !der) {
        Py_XDECREF(idx);
        Py_XDECREF(u);
        Py_XDECREF(pts);
        Py_XDECREF(der);
        return NULL;
    }
    if (c) {
        memcpy(PyArray_DATA((PyArrayObject *)idx), s->index, c * sizeof(int64_t));
        memcpy(PyArray_DATA((PyArrayObject *)u), s->u, c * sizeof(double));
        double *p = PyArray_DATA((PyArrayObject *)pts), *q = PyArray_DATA((PyArrayObject *)der);
        for (size_t i = 0; i < c; i++) {
            const double *row = s->rows + i * width;
            memcpy(p + i * d, row, d * sizeof(double));
            for (size_t j = 1; j <= K; j++)
                memcpy(q + ((j - 1) * c + i) * d, row + j * d, d * sizeof(double));
        }
    }
    s->count = 0;
    return Py_BuildValue("(NNNN)", idx, u, pts, der);
}

/* One push or finish: the busy flag (set and read under the GIL) keeps a
 * second Python thread out while the first runs without the GIL. */
static PyObject *stream_run(StreamObject *s, PyArrayObject *points)
{
    if (s->busy)
        return PyErr_Format(PyExc_RuntimeError,
                            "the stream is in use by another thread (one thread at a time)");
    s->busy = 1;
    s->nomem = 0;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    if (points)
        st = l1s_stream_push(s->stream, dim_of(points, 0), data_of(points));
    else
        st = l1s_stream_finish(s->stream);
    Py_END_ALLOW_THREADS;
    s->busy = 0;
    if (st != L1S_OK) {
        s->count = 0;
        if (s->nomem && st == L1S_ERR_CALLBACK)
            return PyErr_NoMemory();
        where w = where_none();
        w.has_index = st != L1S_ERR_STATE && st != L1S_ERR_CALLBACK;
        w.index = l1s_stream_error_index(s->stream);
        return raise_status(st, w);
    }
    return stream_take(s);
}

static PyObject *stream_push(StreamObject *s, PyObject *po)
{
    PyArrayObject *p = input_array(po, 2, "points");
    if (!p)
        return NULL;
    if (dim_of(p, 1) != s->d)
        return PyErr_Format(PyExc_ValueError, "points have %zu columns; the stream has d = %zu",
                            dim_of(p, 1), s->d);
    return stream_run(s, p);
}

static PyObject *stream_finish(StreamObject *s, PyObject *noargs)
{
    (void)noargs;
    return stream_run(s, NULL);
}

static PyObject *stream_get_error_index(StreamObject *s, void *unused)
{
    (void)unused;
    return PyLong_FromSize_t(l1s_stream_error_index(s->stream));
}

static PyMethodDef stream_methods[] = {
    {"push", (PyCFunction)stream_push, METH_O,
     "push(points) -> (index, u, points, derivs) of the points now final."},
    {"finish", (PyCFunction)stream_finish, METH_NOARGS,
     "finish() -> (index, u, points, derivs) of the remaining points."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef stream_getset[] = {{"error_index", (getter)stream_get_error_index, NULL,
                                       "offending point after a failure, else points pushed", NULL},
                                      {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject StreamType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "l1spline._ext.Stream",
    .tp_basicsize = sizeof(StreamObject),
    .tp_dealloc = (destructor)stream_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Stream(d, order, axes_frame, drop_duplicates[, param]): an l1s_stream.",
    .tp_methods = stream_methods,
    .tp_getset = stream_getset,
    .tp_new = stream_new,
};

/* ---------------------------------------------------------------------- */
/* Library information and the benchmark helper                            */

static PyObject *ext_library_version(PyObject *self, PyObject *noargs)
{
    (void)self, (void)noargs;
    return PyUnicode_FromString(l1s_version_string());
}

/* The file the library was loaded from, or None. */
static PyObject *ext_library_path(PyObject *self, PyObject *noargs)
{
    (void)self, (void)noargs;
    Dl_info info;
    union {
        const char *(*fn)(void);
        void *p;
    } addr;
    addr.fn = l1s_version_string;
    if (dladdr(addr.p, &info) && info.dli_fname)
        return PyUnicode_DecodeFSDefault(info.dli_fname);
    return Py_NewRef(Py_None);
}

static PyObject *ext_default_threads(PyObject *self, PyObject *noargs)
{
    (void)self, (void)noargs;
    int t;
    Py_BEGIN_ALLOW_THREADS;
    t = l1s_default_threads();
    Py_END_ALLOW_THREADS;
    return PyLong_FromLong(t);
}

/* For the benchmark: `reps` calls of l1s_fit_functional into one output,
 * timed in C (CLOCK_MONOTONIC); returns the total seconds. It gives the
 * library's own time on the same arrays, for the binding's overhead. */
static PyObject *ext_time_fit_functional(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *xo, *yo;
    Py_ssize_t reps;
    l1s_options o;
    l1s_options_init(&o);
    int frame_arg = 0, engine_arg = 0, param_arg = 0;
    Py_ssize_t chunk_arg = 0;
    if (!PyArg_ParseTuple(args, "OOn" OPTION_FORMAT, &xo, &yo, &reps, OPTION_ARGS(&o)) ||
        finish_options(&o, frame_arg, engine_arg, chunk_arg, param_arg))
        return NULL;
    PyArrayObject *x, *y;
    size_t n, m;
    if (functional_inputs(xo, yo, o.order, &x, &y, &n, &m) < 0)
        return NULL;
    double *out = malloc((size_t)o.order * n * m * sizeof(double) + 1);
    if (!out)
        return PyErr_NoMemory();
    l1s_status st = L1S_OK;
    struct timespec a, b;
    Py_BEGIN_ALLOW_THREADS;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (Py_ssize_t r = 0; r < reps && st == L1S_OK; r++)
        st = l1s_fit_functional(n, m, data_of(x), data_of(y), &o, out, NULL);
    clock_gettime(CLOCK_MONOTONIC, &b);
    Py_END_ALLOW_THREADS;
    free(out);
    if (st != L1S_OK)
        return raise_status(st, where_none());
    return PyFloat_FromDouble((double)(b.tv_sec - a.tv_sec) +
                              1e-9 * (double)(b.tv_nsec - a.tv_nsec));
}

/* ---------------------------------------------------------------------- */
/* Pieces: corners and dropouts                                            */

/* split_pieces(points, x, *options, corner_angle, gaps, gap_distance) ->
 * ([(first, count, closed, corner), ...], skipped); x None for a curve,
 * else the abscissae of functional data (points are then y). */
static PyObject *ext_split_pieces(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *po, *xo;
    l1s_options o;
    l1s_options_init(&o);
    int frame_arg = 0, engine_arg = 0, param_arg = 0;
    Py_ssize_t chunk_arg = 0;
    if (!PyArg_ParseTuple(args, "OO" OPTION_FORMAT "did", &po, &xo, OPTION_ARGS(&o),
                          &o.corner_angle, &o.gaps, &o.gap_distance) ||
        finish_options(&o, frame_arg, engine_arg, chunk_arg, param_arg))
        return NULL;
    PyArrayObject *p = input_array(po, 2, "points"), *x = NULL;
    if (!p)
        return NULL;
    if (xo != Py_None && !(x = input_array(xo, 1, "x")))
        return NULL;
    size_t n = dim_of(p, 0), d = dim_of(p, 1), count = 0, skipped = 0;
    if (x && dim_of(x, 0) != n)
        return PyErr_Format(PyExc_ValueError, "y has %zu rows for %zu abscissae", n, dim_of(x, 0));
    l1s_report rep;
    l1s_status st;
    l1s_piece *pc = NULL;
    for (int pass = 0; pass < 2; pass++) {
        size_t cap = pass ? count : 0;
        if (pass && !(pc = PyMem_Malloc((count ? count : 1) * sizeof *pc)))
            return PyErr_NoMemory();
        Py_BEGIN_ALLOW_THREADS;
        st = x ? l1s_split_pieces_functional(n, d, data_of(x), data_of(p), &o, cap, pc, &count,
                                             &skipped, &rep)
               : l1s_split_pieces(n, d, data_of(p), &o, cap, pc, &count, &skipped, &rep);
        Py_END_ALLOW_THREADS;
        if (st != L1S_OK) {
            PyMem_Free(pc);
            return raise_status(st, where_report(st, &rep));
        }
    }
    PyObject *list = PyList_New((Py_ssize_t)count);
    for (size_t k = 0; list && k < count; k++) {
        PyObject *t = Py_BuildValue("(nnii)", (Py_ssize_t)pc[k].first, (Py_ssize_t)pc[k].count,
                                    pc[k].closed, pc[k].corner);
        if (!t) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)k, t);
    }
    PyMem_Free(pc);
    return list ? Py_BuildValue("(Nn)", list, (Py_ssize_t)skipped) : NULL;
}

/* fit_piece(points, (first, count, closed, corner), u0, *options) ->
 * (u, deriv (K, rows, d)): l1s_fit_piece. */
static PyObject *ext_fit_piece(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *po;
    l1s_options o;
    l1s_options_init(&o);
    int frame_arg = 0, engine_arg = 0, param_arg = 0;
    Py_ssize_t chunk_arg = 0, first, cnt;
    l1s_piece pc;
    double u0;
    if (!PyArg_ParseTuple(args, "O(nnii)d" OPTION_FORMAT, &po, &first, &cnt, &pc.closed, &pc.corner,
                          &u0, OPTION_ARGS(&o)) ||
        finish_options(&o, frame_arg, engine_arg, chunk_arg, param_arg))
        return NULL;
    PyArrayObject *p = input_array(po, 2, "points");
    if (!p || !order_ok(o.order))
        return NULL;
    if (first < 0 || cnt < 2)
        return PyErr_Format(PyExc_ValueError, "not a piece: first %zd, count %zd", first, cnt);
    pc.first = (size_t)first;
    pc.count = (size_t)cnt;
    size_t n = dim_of(p, 0), d = dim_of(p, 1);
    npy_intp dims[3] = {o.order, (npy_intp)cnt, (npy_intp)d};
    PyArrayObject *deriv = (PyArrayObject *)PyArray_SimpleNew(3, dims, NPY_DOUBLE);
    PyArrayObject *u_out =
        deriv ? (PyArrayObject *)PyArray_SimpleNew(1, dims + 1, NPY_DOUBLE) : NULL;
    if (!u_out) {
        Py_XDECREF(deriv);
        return NULL;
    }
    l1s_report rep;
    l1s_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = l1s_fit_piece(n, d, data_of(p), &pc, u0, &o, (double *)PyArray_DATA(u_out),
                       (double *)PyArray_DATA(deriv), &rep);
    Py_END_ALLOW_THREADS;
    if (st != L1S_OK) {
        Py_DECREF(deriv);
        Py_DECREF(u_out);
        return raise_status(st, where_report(st, &rep));
    }
    if (rep.points < (size_t)cnt) {
        /* Dropped duplicates: the blocks are compacted to rows = rep.points. */
        if (pack_kept(&deriv, &u_out, o.order, rep.points, d) < 0)
            return NULL;
    }
    return Py_BuildValue("(NN)", (PyObject *)u_out, (PyObject *)deriv);
}

static PyMethodDef ext_methods[] = {
    {"split_pieces", ext_split_pieces, METH_VARARGS,
     "split_pieces(points, x, *options, corner_angle, gaps, gap_distance) -> (pieces, skipped)."},
    {"fit_piece", ext_fit_piece, METH_VARARGS,
     "fit_piece(points, piece, u0, *options) -> (u, deriv (K, rows, d))."},
    {"fit_functional", ext_fit_functional, METH_VARARGS,
     "fit_functional(x, y, *options) -> deriv (K, n, m)."},
    {"fit_curve", ext_fit_curve, METH_VARARGS,
     "fit_curve(points, u, *options) -> (u, deriv (K, rows, d), dropped)."},
    {"curve_fit", ext_curve_fit, METH_VARARGS, "curve_fit(points, u, *options) -> Curve."},
    {"curve_fit_functional", ext_curve_fit_functional, METH_VARARGS,
     "curve_fit_functional(x, y, *options) -> Curve."},
    {"library_version", ext_library_version, METH_NOARGS, "l1s_version_string()."},
    {"library_path", ext_library_path, METH_NOARGS, "The loaded libl1spline file."},
    {"default_threads", ext_default_threads, METH_NOARGS, "l1s_default_threads()."},
    {"time_fit_functional", ext_time_fit_functional, METH_VARARGS,
     "time_fit_functional(x, y, reps, *options) -> seconds for reps C calls."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef ext_module = {PyModuleDef_HEAD_INIT,
                                        "l1spline._ext",
                                        "The C layer of the l1spline package.",
                                        -1,
                                        ext_methods,
                                        NULL,
                                        NULL,
                                        NULL,
                                        NULL};

PyMODINIT_FUNC PyInit__ext(void)
{
    import_array();
    if (PyType_Ready(&CurveType) < 0 || PyType_Ready(&StreamType) < 0)
        return NULL;
    PyObject *mod = PyModule_Create(&ext_module);
    if (!mod)
        return NULL;
    if (PyModule_AddStringConstant(mod, "HEADER_VERSION", HEADER_VERSION) < 0 ||
        PyModule_AddIntConstant(mod, "MAX_ORDER", L1S_MAX_ORDER) < 0 ||
        PyModule_AddObjectRef(mod, "Curve", (PyObject *)&CurveType) < 0 ||
        PyModule_AddObjectRef(mod, "Stream", (PyObject *)&StreamType) < 0) {
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
