/* Import and export of surfaces and hyperpatches in the DT_NURBS "C array" layout.
 * SPDX-License-Identifier: MIT
 *
 * Reference: thesis appendix A (the C array of DT_NURBS, Boeing Computer Services 1990,
 * described there with 1-based Fortran indices C(1)...; here c[k] = C(k+1)); DT_NURBS
 * stores a rational spline with a negative number of dependent variables, -(dim + 1),
 * whose last dependent variable is the denominator (weight) and the others the weighted
 * numerators. The layout is documented in include/ust_nurbs.h.
 *
 * Complexity: O(len) for export and import (each knot and coefficient once, plus one
 * validation pass over the imported spline); no scratch; the importer allocates the
 * knots, control points and weights once each in `out`.
 */
#include "nurbs_internal.h"

/* A spline of nv = 2 or 3 parametric variables, viewed uniformly. */
typedef struct spline_view {
    int nv;
    int degree[3];
    int count[3];
    const ust_real *knots[3];
    const ust_vec3 *ctrl;
    const ust_real *weights; /* NULL or all-equal weights: exported as polynomial */
} spline_view;

static size_t view_points(const spline_view *v)
{
    size_t n = 1;
    int d;
    for (d = 0; d < v->nv; d++) {
        n *= (size_t)v->count[d];
    }
    return n;
}

static size_t view_len(const spline_view *v)
{
    size_t len = 3 * (size_t)v->nv + 2;
    int d;
    for (d = 0; d < v->nv; d++) {
        len += (size_t)v->count[d] + (size_t)v->degree[d] + 1;
    }
    return len + (ust_nurbs_weights_vary(v->weights, view_points(v)) ? 4 : 3) * view_points(v);
}

static ust_status view_export(const spline_view *v, double *c, size_t cap, size_t *len,
                              ust_diag *diag)
{
    size_t need = view_len(v), k = 0, i, nc = view_points(v);
    bool rat = ust_nurbs_weights_vary(v->weights, view_points(v));
    int d, j;
    if (c == NULL || cap < need) {
        return ust_diag_set(diag, UST_ENOMEM, "C array: needs %zu doubles, room for %zu",
                            need, c == NULL ? (size_t)0 : cap);
    }
    c[k++] = (double)v->nv;
    c[k++] = rat ? -4.0 : 3.0;
    for (d = 0; d < v->nv; d++) {
        c[k++] = (double)(v->degree[d] + 1);
    }
    for (d = 0; d < v->nv; d++) {
        c[k++] = (double)v->count[d];
    }
    for (d = 0; d < v->nv; d++) {
        /* jspan: the first valid span, whose left knot is C-index k_j (1-based). */
        c[k++] = (double)(v->degree[d] + 1);
    }
    for (d = 0; d < v->nv; d++) {
        for (j = 0; j < v->count[d] + v->degree[d] + 1; j++) {
            c[k++] = (double)v->knots[d][j];
        }
    }
    for (d = 0; d < (rat ? 4 : 3); d++) {
        for (i = 0; i < nc; i++) {
            ust_vec3 p = v->ctrl[i];
            double w = rat ? (double)v->weights[i] : 1.0;
            double x = d == 0 ? (double)p.x : (d == 1 ? (double)p.y : (double)p.z);
            c[k++] = d == 3 ? w : (rat ? x * w : x);
        }
    }
    UST_ASSERT(k == need);
    *len = need;
    return UST_OK;
}

/* ---- Import ------------------------------------------------------------------------- */

static bool finite_d(double x)
{
    return x == x && x - x == 0.0;
}

/* c[k] as an integer in [lo, hi], else false. */
static bool as_int(double x, long lo, long hi, long *out)
{
    long k;
    if (!(x >= (double)lo && x <= (double)hi)) {
        return false;
    }
    k = (long)x;
    if ((double)k != x) {
        return false;
    }
    *out = k;
    return true;
}

typedef struct header {
    int nv;
    bool rational;
    int order[3];
    int count[3];
    size_t knot_at[3]; /* 0-based index of the first knot of each variable */
    size_t coef_at;    /* 0-based index of the first coefficient */
    size_t points;
    size_t len;
} header;

/* Parses and checks the header of c[0..len-1] for nv parametric variables. */
static ust_status parse_header(const double *c, size_t len, int nv, header *h,
                               ust_diag *diag)
{
    long v;
    size_t k;
    int d;
    const char *kind = nv == 2 ? "surface" : "hyperpatch";
    if (c == NULL || len < 2) {
        return ust_diag_set(diag, UST_EINVAL, "C array: %zu doubles, too short for a header",
                            c == NULL ? (size_t)0 : len);
    }
    if (!as_int(c[0], 1, 100, &v)) {
        return ust_diag_set(diag, UST_EINVAL,
                            "C array: C(1) = %g is not a number of parametric variables",
                            c[0]);
    }
    if (v != nv) {
        return ust_diag_set(diag, UST_EUNSUP,
                            "C array: C(1) = %ld parametric variables; a %s has %d", v, kind,
                            nv);
    }
    if (!as_int(c[1], -100, 100, &v) || (v != 3 && v != -4)) {
        return ust_diag_set(diag, UST_EUNSUP,
                            "C array: C(2) = %g dependent variables; only 3 (x, y, z) and -4 "
                            "(rational w x, w y, w z, w) are supported",
                            c[1]);
    }
    memset(h, 0, sizeof *h);
    h->nv = nv;
    h->rational = v < 0;
    if (len < 3 * (size_t)nv + 2) {
        return ust_diag_set(diag, UST_EINVAL, "C array: %zu doubles, the header needs %d",
                            len, 3 * nv + 2);
    }
    for (d = 0; d < nv; d++) {
        if (!as_int(c[2 + d], 1, 1000000000L, &v) || v < 2) {
            return ust_diag_set(diag, UST_EINVAL,
                                "C array: C(%d) = %g is not a spline order (an integer >= 2)",
                                3 + d, c[2 + d]);
        }
        if (v > UST_BSPLINE_DEG_MAX + 1) {
            return ust_diag_set(diag, UST_ELIMIT,
                                "C array: C(%d) = order %ld exceeds UST_BSPLINE_DEG_MAX + 1 = %d",
                                3 + d, v, UST_BSPLINE_DEG_MAX + 1);
        }
        h->order[d] = (int)v;
        if (!as_int(c[2 + nv + d], 1, USTI_NURBS_COUNT_MAX, &v) || v < h->order[d]) {
            return ust_diag_set(diag, UST_EINVAL,
                                "C array: C(%d) = %g is not a coefficient count (an integer "
                                "from the order %d to %d)",
                                3 + nv + d, c[2 + nv + d], h->order[d], USTI_NURBS_COUNT_MAX);
        }
        h->count[d] = (int)v;
    }
    /* C(2n+3..3n+2), jspan, is a search hint: ignored. */
    k = 3 * (size_t)nv + 2;
    h->points = 1;
    for (d = 0; d < nv; d++) {
        h->knot_at[d] = k;
        k += (size_t)h->order[d] + (size_t)h->count[d];
        h->points *= (size_t)h->count[d];
    }
    if (h->points > (size_t)USTI_NURBS_COUNT_MAX * 4) {
        return ust_diag_set(diag, UST_ELIMIT, "C array: %zu coefficients per variable is too many",
                            h->points);
    }
    h->coef_at = k;
    h->len = k + (h->rational ? 4 : 3) * h->points;
    if (len < h->len) {
        return ust_diag_set(diag, UST_EINVAL,
                            "C array: %zu doubles, its header describes %zu", len, h->len);
    }
    return UST_OK;
}

static size_t header_out_size(const header *h)
{
    size_t sz = ust_arena_cost(h->points * sizeof(ust_vec3));
    int d;
    for (d = 0; d < h->nv; d++) {
        sz += ust_arena_cost(((size_t)h->order[d] + (size_t)h->count[d]) * sizeof(ust_real));
    }
    if (h->rational) {
        sz += ust_arena_cost(h->points * sizeof(ust_real));
    }
    return sz;
}

/* Reads knots, control points and weights into `out` (transactional on failure). */
static ust_status import_arrays(const double *c, const header *h, ust_real *knots[3],
                                ust_vec3 **ctrl, ust_real **weights, ust_arena *out,
                                ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out);
    ust_status st;
    size_t k, i;
    int d;
    *weights = NULL;
    for (d = 0; d < h->nv; d++) {
        size_t nk = (size_t)h->order[d] + (size_t)h->count[d];
        knots[d] = UST_NEW(out, ust_real, nk);
        if (knots[d] == NULL) {
            goto nomem;
        }
        for (k = 0; k < nk; k++) {
            size_t at = h->knot_at[d] + k;
            ust_real t = (ust_real)c[at];
            if (!finite_d(c[at]) || !usti_isfinite(t)) {
                st = ust_diag_set(diag, UST_EINVAL,
                                  "C array: C(%zu), knot %zu of variable %d, is not finite "
                                  "(or out of range of the real type)",
                                  at + 1, k + 1, d + 1);
                goto fail;
            }
            if (k > 0 && t < knots[d][k - 1]) {
                st = ust_diag_set(diag, UST_EINVAL,
                                  "C array: C(%zu) = %g, knot %zu of variable %d, is less than "
                                  "the one before (%g): the knot vector decreases",
                                  at + 1, c[at], k + 1, d + 1, (double)knots[d][k - 1]);
                goto fail;
            }
            knots[d][k] = t;
        }
    }
    *ctrl = UST_NEW(out, ust_vec3, h->points);
    if (*ctrl == NULL) {
        goto nomem;
    }
    if (h->rational) {
        *weights = UST_NEW(out, ust_real, h->points);
        if (*weights == NULL) {
            goto nomem;
        }
    }
    for (i = 0; i < h->points; i++) {
        size_t at[4];
        double x[4], w = 1.0;
        ust_real r[3];
        for (d = 0; d < (h->rational ? 4 : 3); d++) {
            at[d] = h->coef_at + (size_t)d * h->points + i;
            x[d] = c[at[d]];
            if (!finite_d(x[d])) {
                st = ust_diag_set(diag, UST_EINVAL,
                                  "C array: C(%zu), coefficient %zu of dependent variable %d, "
                                  "is not finite",
                                  at[d] + 1, i + 1, d + 1);
                goto fail;
            }
        }
        if (h->rational) {
            w = x[3];
            if (!(w > 0) || !usti_isfinite((ust_real)w)) {
                st = ust_diag_set(diag, UST_EINVAL,
                                  "C array: C(%zu) = %g, weight %zu: weights must be positive",
                                  at[3] + 1, w, i + 1);
                goto fail;
            }
            (*weights)[i] = (ust_real)w;
        }
        for (d = 0; d < 3; d++) {
            r[d] = (ust_real)(h->rational ? x[d] / w : x[d]);
            if (!usti_isfinite(r[d])) {
                st = ust_diag_set(diag, UST_EINVAL,
                                  "C array: C(%zu): coefficient %zu is out of range of the "
                                  "real type",
                                  at[d] + 1, i + 1);
                goto fail;
            }
        }
        (*ctrl)[i] = usti_v3(r[0], r[1], r[2]);
    }
    return UST_OK;
nomem:
    st = ust_arena_oom(out, diag, "C array import");
fail:
    ust_arena_restore(out, mo);
    return st;
}

/* ---- Surfaces ----------------------------------------------------------------------- */

static void surface_view(const ust_nurbs_surface *s, spline_view *v)
{
    memset(v, 0, sizeof *v);
    v->nv = 2;
    v->degree[0] = s->degree_u;
    v->degree[1] = s->degree_v;
    v->count[0] = s->count_u;
    v->count[1] = s->count_v;
    v->knots[0] = s->knots_u;
    v->knots[1] = s->knots_v;
    v->ctrl = s->ctrl;
    v->weights = s->weights;
}

size_t ust_nurbs_carray_len(const ust_nurbs_surface *s)
{
    spline_view v;
    if (ust_nurbs_validate(s, NULL) != UST_OK) {
        return 0;
    }
    surface_view(s, &v);
    return view_len(&v);
}

ust_status ust_nurbs_to_carray(const ust_nurbs_surface *s, double *c, size_t cap, size_t *len,
                               ust_diag *diag)
{
    spline_view v;
    ust_status st;
    UST_ASSERT(len != NULL);
    if ((st = ust_nurbs_validate(s, diag)) != UST_OK) {
        return st;
    }
    surface_view(s, &v);
    return view_export(&v, c, cap, len, diag);
}

size_t ust_nurbs_from_carray_out_size(const double *c, size_t len)
{
    header h;
    if (parse_header(c, len, 2, &h, NULL) != UST_OK) {
        return 0;
    }
    return header_out_size(&h);
}

ust_status ust_nurbs_from_carray(const double *c, size_t len, ust_nurbs_surface *s,
                                 ust_arena *out, ust_diag *diag)
{
    ust_arena_mark mo;
    header h;
    ust_status st;
    ust_real *knots[3] = {NULL, NULL, NULL}, *w;
    ust_vec3 *ctrl;
    ust_nurbs_surface res;
    UST_ASSERT(s != NULL && out != NULL);
    if ((st = parse_header(c, len, 2, &h, diag)) != UST_OK) {
        return st;
    }
    mo = ust_arena_save(out);
    if ((st = import_arrays(c, &h, knots, &ctrl, &w, out, diag)) != UST_OK) {
        return st;
    }
    memset(&res, 0, sizeof res);
    res.degree_u = h.order[0] - 1;
    res.degree_v = h.order[1] - 1;
    res.count_u = h.count[0];
    res.count_v = h.count[1];
    res.knots_u = knots[0];
    res.knots_v = knots[1];
    res.ctrl = ctrl;
    res.weights = w;
    res.rational = ust_nurbs_weights_vary(w, h.points);
    res.u0 = knots[0][res.degree_u];
    res.u1 = knots[0][res.count_u];
    res.v0 = knots[1][res.degree_v];
    res.v1 = knots[1][res.count_v];
    if ((st = ust_nurbs_validate(&res, diag)) != UST_OK) {
        ust_arena_restore(out, mo);
        return st;
    }
    *s = res;
    return UST_OK;
}

/* ---- Hyperpatches ------------------------------------------------------------------- */

static void hyper_view(const ust_hyperpatch *h, spline_view *v)
{
    int d;
    memset(v, 0, sizeof *v);
    v->nv = 3;
    for (d = 0; d < 3; d++) {
        v->degree[d] = h->degree[d];
        v->count[d] = h->count[d];
        v->knots[d] = h->knots[d];
    }
    v->ctrl = h->ctrl;
    v->weights = h->weights;
}

size_t ust_hyperpatch_carray_len(const ust_hyperpatch *h)
{
    spline_view v;
    if (ust_hyperpatch_validate(h, NULL) != UST_OK) {
        return 0;
    }
    hyper_view(h, &v);
    return view_len(&v);
}

ust_status ust_hyperpatch_to_carray(const ust_hyperpatch *h, double *c, size_t cap,
                                    size_t *len, ust_diag *diag)
{
    spline_view v;
    ust_status st;
    UST_ASSERT(len != NULL);
    if ((st = ust_hyperpatch_validate(h, diag)) != UST_OK) {
        return st;
    }
    hyper_view(h, &v);
    return view_export(&v, c, cap, len, diag);
}

size_t ust_hyperpatch_from_carray_out_size(const double *c, size_t len)
{
    header h;
    if (parse_header(c, len, 3, &h, NULL) != UST_OK) {
        return 0;
    }
    return header_out_size(&h);
}

ust_status ust_hyperpatch_from_carray(const double *c, size_t len, ust_hyperpatch *hp,
                                      ust_arena *out, ust_diag *diag)
{
    ust_arena_mark mo;
    header h;
    ust_status st;
    ust_real *knots[3] = {NULL, NULL, NULL}, *w;
    ust_vec3 *ctrl;
    ust_hyperpatch res;
    int d;
    UST_ASSERT(hp != NULL && out != NULL);
    if ((st = parse_header(c, len, 3, &h, diag)) != UST_OK) {
        return st;
    }
    mo = ust_arena_save(out);
    if ((st = import_arrays(c, &h, knots, &ctrl, &w, out, diag)) != UST_OK) {
        return st;
    }
    memset(&res, 0, sizeof res);
    for (d = 0; d < 3; d++) {
        res.degree[d] = h.order[d] - 1;
        res.count[d] = h.count[d];
        res.knots[d] = knots[d];
        res.lo[d] = knots[d][res.degree[d]];
        res.hi[d] = knots[d][res.count[d]];
    }
    res.ctrl = ctrl;
    res.weights = w;
    res.rational = ust_nurbs_weights_vary(w, h.points);
    if ((st = ust_hyperpatch_validate(&res, diag)) != UST_OK) {
        ust_arena_restore(out, mo);
        return st;
    }
    *hp = res;
    return UST_OK;
}
