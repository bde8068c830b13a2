/* Hyperpatches: trivariate tensor-product B-splines, the forming hyperpatch of a surface
 * (thesis appendix B) and isoparametric surfaces (the one of a developed blank, built from
 * a grid, is grid_hyperpatch.c's: the NURBS module does not depend on the grid).
 * SPDX-License-Identifier: MIT
 *
 * References: thesis 7.5.3 (S(u,v,w) = sum P_ijr N_i,k(u) N_j,l(v) N_r,q(w); incremental
 * isoparametric surfaces w = const simulate the forming) and appendix B (w = 0 the plane
 * of the bounding box at its minimum z, obtained by linear interpolation of its corners;
 * order 3 in w, no interior knots, end knots repeated); M. E. Mortenson, Geometric
 * Modeling, 1985 (hyperpatches); Piegl & Tiller 3.4 and 4.5 (tensor products,
 * homogeneous coordinates); Greville abscissae and the reproduction of linear functions
 * (de Boor, A Practical Guide to Splines, IX (36)), which makes the w = 0 plane exact.
 *
 * Complexity: the builders write each of the 3 count_u count_v control points once:
 * O(count_u count_v) (O(m n) for the blank hyperpatch). A point costs
 * O((p+1)(q+1)(r+1)) after three span searches; an isoparametric surface O(number of
 * control points x (degree+1) of the fixed direction).
 */
#include "nurbs_internal.h"

/* The name of direction d is "uvw"[d] (a string, not a table of pointers, so that no
 * relocated data is needed). */
#define DIR_NAME(d) ("uvw"[(d)])

/* ---- Validation and evaluation ------------------------------------------------------ */

static size_t hp_count(const ust_hyperpatch *h)
{
    return (size_t)h->count[0] * (size_t)h->count[1] * (size_t)h->count[2];
}

ust_status ust_hyperpatch_validate(const ust_hyperpatch *h, ust_diag *diag)
{
    ust_status st;
    size_t k, nc;
    int d;
    if (h == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "hyperpatch: missing (NULL)");
    }
    for (d = 0; d < 3; d++) {
        const char *what = d == 0 ? "hyperpatch u" : (d == 1 ? "hyperpatch v" : "hyperpatch w");
        if ((st = usti_nurbs_check_dims(what, h->degree[d], h->count[d], diag)) != UST_OK) {
            return st;
        }
    }
    nc = hp_count(h);
    if (nc > (size_t)USTI_NURBS_COUNT_MAX * 4) {
        return ust_diag_set(diag, UST_ELIMIT,
                            "hyperpatch: %d x %d x %d control points is too many",
                            h->count[0], h->count[1], h->count[2]);
    }
    for (d = 0; d < 3; d++) {
        const ust_real *kn = h->knots[d];
        ust_real lo, hi, slack;
        const char *what = d == 0 ? "knots[0]" : (d == 1 ? "knots[1]" : "knots[2]");
        if ((st = usti_nurbs_check_knots(what, h->degree[d], h->count[d], kn, diag)) !=
            UST_OK) {
            return st;
        }
        lo = kn[h->degree[d]];
        hi = kn[h->count[d]];
        slack = (hi - lo) * UST_EPS_REL;
        if (!usti_isfinite(h->lo[d]) || !usti_isfinite(h->hi[d]) || !(h->lo[d] < h->hi[d]) ||
            h->lo[d] < lo - slack || h->hi[d] > hi + slack) {
            return ust_diag_set(diag, UST_EINVAL,
                                "hyperpatch: %c range [%g, %g] is empty, not finite or "
                                "outside the valid knot range [%g, %g]",
                                DIR_NAME(d), (double)h->lo[d], (double)h->hi[d], (double)lo,
                                (double)hi);
        }
    }
    if (h->ctrl == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "hyperpatch: control points missing (NULL)");
    }
    if (h->rational && h->weights == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "hyperpatch: rational but weights missing");
    }
    for (k = 0; k < nc; k++) {
        ust_vec3 p = h->ctrl[k];
        if (!usti_isfinite(p.x) || !usti_isfinite(p.y) || !usti_isfinite(p.z)) {
            return ust_diag_set(diag, UST_EINVAL, "hyperpatch: control point %zu is not finite",
                                k);
        }
        if (h->weights != NULL && !(h->weights[k] > 0 && usti_isfinite(h->weights[k]))) {
            return ust_diag_set(diag, UST_EINVAL,
                                "hyperpatch: weight %zu = %g: weights must be positive and "
                                "finite",
                                k, (double)h->weights[k]);
        }
    }
    return UST_OK;
}

ust_status ust_hyperpatch_point(const ust_hyperpatch *h, ust_real u, ust_real v, ust_real w,
                                ust_vec3 *p)
{
    ust_real t[3], nb[3][USTI_ORD_MAX];
    ust_real x = UST_R(0.0), y = UST_R(0.0), z = UST_R(0.0), ws = UST_R(0.0);
    int span[3], d, i, j, r;
    const size_t c0 = (size_t)h->count[0], c01 = c0 * (size_t)h->count[1];
    UST_ASSERT(h != NULL && p != NULL);
    t[0] = u;
    t[1] = v;
    t[2] = w;
    for (d = 0; d < 3; d++) {
        if (!usti_nurbs_param(h->degree[d], h->count[d], h->knots[d], t[d], &t[d])) {
            return UST_EINVAL;
        }
        span[d] = ust_nurbs_find_span(h->degree[d], h->count[d], h->knots[d], t[d]);
        ust_nurbs_basis(span[d], t[d], h->degree[d], h->knots[d], nb[d]);
    }
    for (r = 0; r <= h->degree[2]; r++) {
        for (j = 0; j <= h->degree[1]; j++) {
            ust_real f = nb[2][r] * nb[1][j];
            size_t base = (size_t)(span[0] - h->degree[0]) +
                          c0 * (size_t)(span[1] - h->degree[1] + j) +
                          c01 * (size_t)(span[2] - h->degree[2] + r);
            for (i = 0; i <= h->degree[0]; i++) {
                ust_real g = f * nb[0][i];
                ust_vec3 P = h->ctrl[base + (size_t)i];
                if (h->weights != NULL) {
                    g *= h->weights[base + (size_t)i];
                }
                x += g * P.x;
                y += g * P.y;
                z += g * P.z;
                ws += g;
            }
        }
    }
    if (h->weights != NULL) {
        ust_real iw = UST_R(1.0) / ws;
        x *= iw;
        y *= iw;
        z *= iw;
    }
    *p = usti_v3(x, y, z);
    return UST_OK;
}

/* ---- The forming hyperpatch of a surface (appendix B) ------------------------------- */

const ust_real usti_hyperpatch_w_knots[6] = {UST_R(0.0), UST_R(0.0), UST_R(0.0),
                                             UST_R(1.0), UST_R(1.0), UST_R(1.0)};

size_t usti_hyperpatch_out_size(int cu, int cv, int nku, int nkv, bool rational)
{
    size_t nc = (size_t)cu * (size_t)cv * 3;
    size_t sz = ust_arena_cost((size_t)nku * sizeof(ust_real)) +
                ust_arena_cost((size_t)nkv * sizeof(ust_real)) +
                ust_arena_cost(6 * sizeof(ust_real)) + ust_arena_cost(nc * sizeof(ust_vec3));
    if (rational) {
        sz += ust_arena_cost(nc * sizeof(ust_real));
    }
    return sz;
}

size_t ust_hyperpatch_forming_out_size(const ust_nurbs_surface *s)
{
    size_t nc;
    if (ust_nurbs_validate(s, NULL) != UST_OK) {
        return 0;
    }
    nc = (size_t)s->count_u * (size_t)s->count_v;
    return usti_hyperpatch_out_size(s->count_u, s->count_v, s->count_u + s->degree_u + 1,
                                    s->count_v + s->degree_v + 1,
                                    ust_nurbs_weights_vary(s->weights, nc));
}

/* Greville abscissa of control point i: the mean of knots[i+1..i+degree]. */
static ust_real greville(const ust_real *knots, int degree, int i)
{
    ust_real sum = UST_R(0.0);
    int k;
    for (k = 1; k <= degree; k++) {
        sum += knots[i + k];
    }
    return sum / (ust_real)degree;
}

ust_real *usti_hyperpatch_copy_reals(ust_arena *out, const ust_real *src, size_t n)
{
    ust_real *d = UST_NEW(out, ust_real, n);
    if (d != NULL) {
        memcpy(d, src, n * sizeof(ust_real));
    }
    return d;
}

ust_status ust_hyperpatch_forming(const ust_nurbs_surface *s, const ust_vec3 *box,
                                  ust_hyperpatch *h, ust_arena *out, ust_diag *diag)
{
    ust_arena_mark mo;
    ust_hyperpatch res;
    ust_status st;
    ust_vec3 lo, hi, *ctrl;
    ust_real *wts = NULL, *ku, *kv, *kw;
    const int cu = s != NULL ? s->count_u : 0, cv = s != NULL ? s->count_v : 0;
    const size_t layer = (size_t)cu * (size_t)cv;
    bool rational;
    int i, j;
    UST_ASSERT(h != NULL && out != NULL);
    if ((st = ust_nurbs_validate(s, diag)) != UST_OK) {
        return st;
    }
    if (box != NULL) {
        lo = box[0];
        hi = box[1];
        if (!usti_isfinite(lo.x) || !usti_isfinite(lo.y) || !usti_isfinite(lo.z) ||
            !usti_isfinite(hi.x) || !usti_isfinite(hi.y) || !usti_isfinite(hi.z) ||
            lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) {
            return ust_diag_set(diag, UST_EINVAL,
                                "hyperpatch: bounding box is not finite or has min > max");
        }
    } else {
        ust_nurbs_ctrl_bbox(s, &lo, &hi);
    }
    rational = ust_nurbs_weights_vary(s->weights, (size_t)s->count_u * (size_t)s->count_v);
    mo = ust_arena_save(out);
    ku = usti_hyperpatch_copy_reals(out, s->knots_u, (size_t)(cu + s->degree_u + 1));
    kv = usti_hyperpatch_copy_reals(out, s->knots_v, (size_t)(cv + s->degree_v + 1));
    kw = usti_hyperpatch_copy_reals(out, usti_hyperpatch_w_knots, 6);
    ctrl = UST_NEW(out, ust_vec3, 3 * layer);
    if (rational) {
        wts = UST_NEW(out, ust_real, 3 * layer);
    }
    if (ku == NULL || kv == NULL || kw == NULL || ctrl == NULL || (rational && wts == NULL)) {
        st = ust_arena_oom(out, diag, "hyperpatch");
        ust_arena_restore(out, mo);
        return st;
    }
    for (j = 0; j < cv; j++) {
        ust_real b = (greville(s->knots_v, s->degree_v, j) - s->v0) / (s->v1 - s->v0);
        for (i = 0; i < cu; i++) {
            ust_real a = (greville(s->knots_u, s->degree_u, i) - s->u0) / (s->u1 - s->u0);
            size_t k = (size_t)i + (size_t)j * (size_t)cu;
            ust_vec3 p0 = usti_v3(lo.x + (hi.x - lo.x) * a, lo.y + (hi.y - lo.y) * b, lo.z);
            ust_vec3 p2 = s->ctrl[k];
            ctrl[k] = p0;
            ctrl[2 * layer + k] = p2;
            if (rational) {
                /* Homogeneous midpoint: W1 = (1 + w) / 2, P1 = (P0 + w P2) / (1 + w). */
                ust_real w = s->weights[k];
                ust_real iw = UST_R(1.0) / (UST_R(1.0) + w);
                wts[k] = UST_R(1.0);
                wts[layer + k] = UST_R(0.5) * (UST_R(1.0) + w);
                wts[2 * layer + k] = w;
                ctrl[layer + k] = usti_v3((p0.x + w * p2.x) * iw, (p0.y + w * p2.y) * iw,
                                          (p0.z + w * p2.z) * iw);
            } else {
                ctrl[layer + k] = usti_v3(UST_R(0.5) * (p0.x + p2.x), UST_R(0.5) * (p0.y + p2.y),
                                          UST_R(0.5) * (p0.z + p2.z));
            }
        }
    }
    memset(&res, 0, sizeof res);
    res.degree[0] = s->degree_u;
    res.degree[1] = s->degree_v;
    res.degree[2] = 2;
    res.count[0] = cu;
    res.count[1] = cv;
    res.count[2] = 3;
    res.knots[0] = ku;
    res.knots[1] = kv;
    res.knots[2] = kw;
    res.weights = wts;
    res.ctrl = ctrl;
    res.lo[0] = s->u0;
    res.hi[0] = s->u1;
    res.lo[1] = s->v0;
    res.hi[1] = s->v1;
    res.lo[2] = UST_R(0.0);
    res.hi[2] = UST_R(1.0);
    res.rational = rational;
    *h = res;
    return UST_OK;
}

/* ---- Isoparametric surfaces --------------------------------------------------------- */

static void other_dirs(int dir, int *a, int *b)
{
    *a = dir == 0 ? 1 : 0;
    *b = dir == 2 ? 1 : 2;
}

size_t ust_hyperpatch_iso_out_size(const ust_hyperpatch *h, int dir)
{
    int a, b;
    size_t nc, sz;
    if (h == NULL || dir < 0 || dir > 2 || ust_hyperpatch_validate(h, NULL) != UST_OK) {
        return 0;
    }
    other_dirs(dir, &a, &b);
    nc = (size_t)h->count[a] * (size_t)h->count[b];
    sz = ust_arena_cost((size_t)(h->count[a] + h->degree[a] + 1) * sizeof(ust_real)) +
         ust_arena_cost((size_t)(h->count[b] + h->degree[b] + 1) * sizeof(ust_real)) +
         ust_arena_cost(nc * sizeof(ust_vec3));
    if (h->weights != NULL) {
        sz += ust_arena_cost(nc * sizeof(ust_real));
    }
    return sz;
}

ust_status ust_hyperpatch_iso(const ust_hyperpatch *h, int dir, ust_real t,
                              ust_nurbs_surface *s, ust_arena *out, ust_diag *diag)
{
    ust_arena_mark mo, mw;
    ust_nurbs_surface res;
    ust_real nb[USTI_ORD_MAX], tc, *ka, *kb, *wts = NULL;
    ust_vec3 *ctrl;
    size_t stride[3], nc;
    int a, b, ia, ib, r, span, deg;
    bool differ = false;
    UST_ASSERT(h != NULL && s != NULL && out != NULL);
    if (dir < 0 || dir > 2) {
        return ust_diag_set(diag, UST_EINVAL, "isoparametric surface: direction %d, not 0..2",
                            dir);
    }
    deg = h->degree[dir];
    if (!usti_nurbs_param(deg, h->count[dir], h->knots[dir], t, &tc)) {
        return ust_diag_set(diag, UST_EINVAL,
                            "isoparametric surface: %c = %g is outside the valid knot range",
                            DIR_NAME(dir), (double)t);
    }
    other_dirs(dir, &a, &b);
    stride[0] = 1;
    stride[1] = (size_t)h->count[0];
    stride[2] = stride[1] * (size_t)h->count[1];
    nc = (size_t)h->count[a] * (size_t)h->count[b];
    span = ust_nurbs_find_span(deg, h->count[dir], h->knots[dir], tc);
    ust_nurbs_basis(span, tc, deg, h->knots[dir], nb);
    mo = ust_arena_save(out);
    ka = usti_hyperpatch_copy_reals(out, h->knots[a], (size_t)(h->count[a] + h->degree[a] + 1));
    kb = usti_hyperpatch_copy_reals(out, h->knots[b], (size_t)(h->count[b] + h->degree[b] + 1));
    ctrl = UST_NEW(out, ust_vec3, nc);
    mw = ust_arena_save(out);
    if (h->weights != NULL) {
        wts = UST_NEW(out, ust_real, nc);
    }
    if (ka == NULL || kb == NULL || ctrl == NULL || (h->weights != NULL && wts == NULL)) {
        ust_status st = ust_arena_oom(out, diag, "isoparametric surface");
        ust_arena_restore(out, mo);
        return st;
    }
    for (ib = 0; ib < h->count[b]; ib++) {
        for (ia = 0; ia < h->count[a]; ia++) {
            size_t base = (size_t)ia * stride[a] + (size_t)ib * stride[b];
            ust_real x = UST_R(0.0), y = UST_R(0.0), z = UST_R(0.0), ws = UST_R(0.0);
            size_t k = (size_t)ia + (size_t)ib * (size_t)h->count[a];
            for (r = 0; r <= deg; r++) {
                size_t idx = base + (size_t)(span - deg + r) * stride[dir];
                ust_real f = nb[r];
                ust_vec3 P = h->ctrl[idx];
                if (h->weights != NULL) {
                    f *= h->weights[idx];
                }
                x += f * P.x;
                y += f * P.y;
                z += f * P.z;
                ws += f;
            }
            if (h->weights != NULL) {
                ust_real iw = UST_R(1.0) / ws;
                ctrl[k] = usti_v3(x * iw, y * iw, z * iw);
                wts[k] = ws;
                differ = differ || ws != wts[0];
            } else {
                ctrl[k] = usti_v3(x, y, z);
            }
        }
    }
    if (wts != NULL && !differ) {
        /* Equal weights cancel: a polynomial surface. */
        ust_arena_restore(out, mw);
        wts = NULL;
    }
    memset(&res, 0, sizeof res);
    res.degree_u = h->degree[a];
    res.degree_v = h->degree[b];
    res.count_u = h->count[a];
    res.count_v = h->count[b];
    res.knots_u = ka;
    res.knots_v = kb;
    res.weights = wts;
    res.ctrl = ctrl;
    res.u0 = h->lo[a];
    res.u1 = h->hi[a];
    res.v0 = h->lo[b];
    res.v1 = h->hi[b];
    res.rational = wts != NULL;
    *s = res;
    return UST_OK;
}
