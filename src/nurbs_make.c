/* Exact NURBS constructors (ust_nurbs_make.h): lines, arcs, conics, polylines,
 * compositions; planes, cylinders, cones, spheres, tori, revolutions, extrusions, ruled
 * surfaces.
 * SPDX-License-Identifier: MIT
 *
 * References: L. Piegl and W. Tiller, The NURBS Book, 2nd ed., Springer 1997: 7.3-7.5
 * (rational quadratic circles and conics, A7.1), A5.4 (knot refinement), 5.5 (degree
 * elevation of a Bezier piece), 8.4-8.5 (surfaces of revolution, A8.1). Written from the
 * formulas; no code taken from anywhere.
 *
 * Compositions and ruled surfaces go through Bezier pieces: a curve restricted to its
 * [t0, t1] is refined (A5.4, homogeneous) until every breakpoint has multiplicity
 * degree, its pieces are raised to the common degree and reassembled C0. Exact, at the
 * price of knots of full multiplicity. Cost O(control points x degree^2).
 */
#include "nurbs_internal.h"
#include "ust_nurbs_make.h"

#define ARC_PIECES_MAX 4
#define ARC_CTRL_MAX (2 * ARC_PIECES_MAX + 1)

/* Relative slack of "a full turn" and "at most 90 degrees" (far above rounding). */
#ifdef UST_REAL_FLOAT
#define TURN_TOL UST_R(1e-6)
#else
#define TURN_TOL UST_R(1e-9)
#endif

#define TRY(e) USTI_TRY(e)

/* ---- Frames and small helpers ------------------------------------------------------ */

static bool fin3(ust_vec3 a)
{
    return usti_isfinite(a.x) && usti_isfinite(a.y) && usti_isfinite(a.z);
}

static ust_status bad(ust_diag *diag, const char *what)
{
    return ust_diag_set(diag, UST_EINVAL, "%s", what);
}

/* Orthonormal frame from z and a reference x: X orthogonalised against Z. */
static ust_status frame(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_vec3 *Z, ust_vec3 *X,
                        ust_vec3 *Y, ust_diag *diag)
{
    ust_real lz, lx;
    if (!fin3(o) || !fin3(z) || !fin3(x)) {
        return bad(diag, "placement: origin, axis or reference direction is not finite");
    }
    lz = usti_v3_len(z);
    if (!(lz > 0)) {
        return bad(diag, "placement: the axis is zero");
    }
    *Z = usti_v3_scale(z, UST_R(1.0) / lz);
    *X = usti_v3_sub(x, usti_v3_scale(*Z, usti_v3_dot(x, *Z)));
    lx = usti_v3_len(*X);
    if (!(lx > UST_R(1e-6) * usti_v3_len(x))) {
        return bad(diag, "placement: the reference direction is zero or parallel to the axis");
    }
    *X = usti_v3_scale(*X, UST_R(1.0) / lx);
    *Y = usti_v3_cross(*Z, *X);
    return UST_OK;
}

static ust_vec3 comb(ust_vec3 o, ust_real a, ust_vec3 x, ust_real b, ust_vec3 y)
{
    return usti_v3_add(o, usti_v3_add(usti_v3_scale(x, a), usti_v3_scale(y, b)));
}

static ust_real rcosh(ust_real s)
{
    ust_real e = usti_exp(s);
    return (e + UST_R(1.0) / e) / 2;
}

static ust_real rsinh(ust_real s)
{
    ust_real e = usti_exp(s);
    return (e - UST_R(1.0) / e) / 2;
}

static ust_real rtan(ust_real a)
{
    return usti_sin(a) / usti_cos(a);
}

/* ---- Arcs --------------------------------------------------------------------------- */

int ust_nurbs_arc_pieces(ust_real sweep)
{
    ust_real q = usti_fabs(sweep) / (UST_PI / 2);
    int n = 1;
    while (n < ARC_PIECES_MAX && q > (ust_real)n * (UST_R(1.0) + TURN_TOL)) {
        n++;
    }
    return n;
}

static bool sweep_ok(ust_real a0, ust_real a1)
{
    return usti_isfinite(a0) && usti_isfinite(a1) && a1 > a0 &&
           a1 - a0 <= 2 * UST_PI * (UST_R(1.0) + TURN_TOL);
}

ust_real ust_nurbs_arc_param(ust_real a0, ust_real a1, ust_real theta)
{
    int n = ust_nurbs_arc_pieces(a1 - a0), k;
    ust_real phi = (a1 - a0) / (ust_real)n, lo, m, s;
    if (!(theta > a0)) {
        return a0;
    }
    if (!(theta < a1)) {
        return a1;
    }
    k = (int)((theta - a0) / phi);
    if (k >= n) {
        k = n - 1;
    }
    lo = a0 + (ust_real)k * phi;
    m = lo + phi / 2;
    /* tan((theta - m) / 2) = tan(phi / 4) (2 s - 1) on a symmetric rational quadratic arc */
    s = (UST_R(1.0) + rtan((theta - m) / 2) / rtan(phi / 4)) / 2;
    return lo + s * phi;
}

ust_real ust_nurbs_arc_angle(ust_real a0, ust_real a1, ust_real t)
{
    int n = ust_nurbs_arc_pieces(a1 - a0), k;
    ust_real phi = (a1 - a0) / (ust_real)n, lo, s, q;
    if (!(t > a0)) {
        return a0;
    }
    if (!(t < a1)) {
        return a1;
    }
    k = (int)((t - a0) / phi);
    if (k >= n) {
        k = n - 1;
    }
    lo = a0 + (ust_real)k * phi;
    s = (t - lo) / phi;
    q = rtan(phi / 4) * (2 * s - 1);
    return lo + phi / 2 + 2 * usti_atan2(q, UST_R(1.0));
}

static ust_real rtanh(ust_real x)
{
    ust_real e = usti_exp(2 * x);
    return (e - UST_R(1.0)) / (e + UST_R(1.0));
}

/* Pieces of a hyperbola from s0 to s1 (as ust_nurbs_make_hyperbola makes them). */
static int hyperbola_pieces(ust_real s0, ust_real s1)
{
    return (int)(s1 - s0) + 1;
}

ust_real ust_nurbs_hyperbola_param(ust_real s0, ust_real s1, ust_real s)
{
    int n = hyperbola_pieces(s0, s1), k;
    ust_real w = (s1 - s0) / (ust_real)n, lo, m, sg;
    if (!(s > s0)) {
        return s0;
    }
    if (!(s < s1)) {
        return s1;
    }
    k = (int)((s - s0) / w);
    if (k >= n) {
        k = n - 1;
    }
    lo = s0 + (s1 - s0) * (ust_real)k / (ust_real)n;
    m = lo + w / 2;
    /* tanh((s - m) / 2) = tanh(h / 2) (2 sigma - 1), h = w / 2, on a symmetric piece */
    sg = (UST_R(1.0) + rtanh((s - m) / 2) / rtanh(w / 4)) / 2;
    return lo + sg * w;
}

ust_real ust_nurbs_map_apply(const ust_nurbs_map *m, ust_real x)
{
    ust_real y;
    uint32_t lo = 0, hi;
    if (m == NULL) {
        return x;
    }
    y = m->pre0 + m->pre1 * x;
    hi = m->count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (m->pieces[mid].n1 < y) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    if (lo < m->count && m->pieces[lo].n0 <= y && y <= m->pieces[lo].n1) {
        const ust_nurbs_map_piece *p = &m->pieces[lo];
        y = p->kind == UST_NURBS_PIECE_HYPERBOLA ? ust_nurbs_hyperbola_param(p->n0, p->n1, y)
                                                 : ust_nurbs_arc_param(p->n0, p->n1, y);
    }
    return m->post0 + m->post1 * y;
}

/* The unit arc from a0 to a1 in the frame's (x, y) coordinates: 2n + 1 points
 * (px, py, w) and 2n + 4 knots at the angles. Returns the number of points. */
static int unit_arc(ust_real a0, ust_real a1, ust_real *px, ust_real *py, ust_real *w,
                    ust_real *kn)
{
    int n = ust_nurbs_arc_pieces(a1 - a0), k;
    ust_real phi = (a1 - a0) / (ust_real)n, ch = usti_cos(phi / 2);
    for (k = 0; k <= n; k++) {
        ust_real a = k == n ? a1 : a0 + (ust_real)k * phi;
        px[2 * k] = usti_cos(a);
        py[2 * k] = usti_sin(a);
        w[2 * k] = UST_R(1.0);
        if (k < n) {
            ust_real m = a + phi / 2;
            px[2 * k + 1] = usti_cos(m) / ch;
            py[2 * k + 1] = usti_sin(m) / ch;
            w[2 * k + 1] = ch;
        }
    }
    if (n * 2 + 1 > 1 && sweep_ok(a0, a1) && a1 - a0 > 2 * UST_PI * (UST_R(1.0) - TURN_TOL)) {
        /* A full turn ends exactly where it starts. */
        px[2 * n] = px[0];
        py[2 * n] = py[0];
    }
    kn[0] = kn[1] = kn[2] = a0;
    for (k = 1; k < n; k++) {
        kn[2 * k + 1] = kn[2 * k + 2] = a0 + (ust_real)k * phi;
    }
    kn[2 * n + 1] = kn[2 * n + 2] = kn[2 * n + 3] = a1;
    return 2 * n + 1;
}

/* A curve held in fixed arrays (arcs and lines used as generatrices). */
typedef struct small_curve {
    ust_nurbs_curve c;
    ust_real kn[2 * ARC_CTRL_MAX + 4];
    ust_real w[ARC_CTRL_MAX];
    ust_vec3 p[ARC_CTRL_MAX];
} small_curve;

static ust_status small_ellipse(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real rx, ust_real ry,
                                ust_real a0, ust_real a1, small_curve *sc, ust_diag *diag)
{
    ust_vec3 Z, X, Y;
    ust_real px[ARC_CTRL_MAX], py[ARC_CTRL_MAX];
    int n, k;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!(rx > 0 && ry > 0 && usti_isfinite(rx) && usti_isfinite(ry))) {
        return ust_diag_set(diag, UST_EINVAL, "arc: radii %g and %g must be positive and finite",
                            (double)rx, (double)ry);
    }
    if (!sweep_ok(a0, a1)) {
        return ust_diag_set(diag, UST_EINVAL,
                            "arc: angles %g .. %g must increase by at most a full turn",
                            (double)a0, (double)a1);
    }
    n = unit_arc(a0, a1, px, py, sc->w, sc->kn);
    for (k = 0; k < n; k++) {
        sc->p[k] = comb(o, rx * px[k], X, ry * py[k], Y);
    }
    memset(&sc->c, 0, sizeof sc->c);
    sc->c.degree = 2;
    sc->c.count = n;
    sc->c.knots = sc->kn;
    sc->c.weights = sc->w;
    sc->c.ctrl = sc->p;
    sc->c.t0 = a0;
    sc->c.t1 = a1;
    sc->c.rational = true;
    sc->c.planar = true;
    sc->c.normal = Z;
    sc->c.closed = a1 - a0 > 2 * UST_PI * (UST_R(1.0) - TURN_TOL);
    return UST_OK;
}

static void small_line(ust_vec3 a, ust_vec3 b, ust_real t0, ust_real t1, small_curve *sc)
{
    memset(&sc->c, 0, sizeof sc->c);
    sc->kn[0] = sc->kn[1] = t0;
    sc->kn[2] = sc->kn[3] = t1;
    sc->p[0] = a;
    sc->p[1] = b;
    sc->c.degree = 1;
    sc->c.count = 2;
    sc->c.knots = sc->kn;
    sc->c.ctrl = sc->p;
    sc->c.t0 = t0;
    sc->c.t1 = t1;
}

static ust_status copy_curve(const ust_nurbs_curve *src, ust_nurbs_curve *c, ust_arena *out,
                             ust_diag *diag)
{
    return ust_nurbs_curve_copy(src, UST_R(1.0), c, out, diag);
}

ust_status ust_nurbs_curve_copy(const ust_nurbs_curve *src, ust_real scale, ust_nurbs_curve *c,
                                ust_arena *out, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    size_t nk = (size_t)src->count + (size_t)src->degree + 1u, i;
    ust_real *kn = UST_NEW(out, ust_real, nk);
    ust_real *w = src->weights != NULL ? UST_NEW(out, ust_real, (size_t)src->count) : NULL;
    ust_vec3 *p = UST_NEW(out, ust_vec3, (size_t)src->count);
    if (kn == NULL || p == NULL || (src->weights != NULL && w == NULL)) {
        ust_arena_restore(out, m);
        return ust_arena_oom(out, diag, "nurbs make");
    }
    memcpy(kn, src->knots, nk * sizeof *kn);
    for (i = 0; i < (size_t)src->count; i++) {
        p[i] = scale == UST_R(1.0) ? src->ctrl[i] : usti_v3_scale(src->ctrl[i], scale);
    }
    if (w != NULL) {
        memcpy(w, src->weights, (size_t)src->count * sizeof *w);
    }
    *c = *src;
    c->knots = kn;
    c->weights = w;
    c->ctrl = p;
    return UST_OK;
}

ust_status ust_nurbs_surface_copy(const ust_nurbs_surface *a, ust_real scale,
                                  ust_nurbs_surface *b, ust_arena *out, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    size_t nc = (size_t)a->count_u * (size_t)a->count_v, i;
    size_t nu = (size_t)(a->count_u + a->degree_u + 1), nv = (size_t)(a->count_v + a->degree_v + 1);
    ust_real *ku = UST_NEW(out, ust_real, nu), *kv = UST_NEW(out, ust_real, nv), *w = NULL;
    ust_vec3 *p = UST_NEW(out, ust_vec3, nc);
    if (a->weights != NULL) {
        w = UST_NEW(out, ust_real, nc);
    }
    if (ku == NULL || kv == NULL || p == NULL || (a->weights != NULL && w == NULL)) {
        ust_arena_restore(out, m);
        return ust_arena_oom(out, diag, "nurbs make");
    }
    memcpy(ku, a->knots_u, nu * sizeof *ku);
    memcpy(kv, a->knots_v, nv * sizeof *kv);
    for (i = 0; i < nc; i++) {
        p[i] = scale == UST_R(1.0) ? a->ctrl[i] : usti_v3_scale(a->ctrl[i], scale);
    }
    if (w != NULL) {
        memcpy(w, a->weights, nc * sizeof *w);
    }
    *b = *a;
    b->knots_u = ku;
    b->knots_v = kv;
    b->weights = w;
    b->ctrl = p;
    return UST_OK;
}

ust_status ust_nurbs_make_ellipse(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real rx, ust_real ry,
                                  ust_real a0, ust_real a1, ust_nurbs_curve *c, ust_arena *out,
                                  ust_diag *diag)
{
    small_curve sc;
    TRY(small_ellipse(o, z, x, rx, ry, a0, a1, &sc, diag));
    return copy_curve(&sc.c, c, out, diag);
}

ust_status ust_nurbs_make_arc(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r, ust_real a0,
                              ust_real a1, ust_nurbs_curve *c, ust_arena *out, ust_diag *diag)
{
    return ust_nurbs_make_ellipse(o, z, x, r, r, a0, a1, c, out, diag);
}

ust_status ust_nurbs_make_line(ust_vec3 a, ust_vec3 b, ust_real t0, ust_real t1,
                               ust_nurbs_curve *c, ust_arena *out, ust_diag *diag)
{
    small_curve sc;
    if (!fin3(a) || !fin3(b) || !usti_isfinite(t0) || !usti_isfinite(t1) || !(t0 < t1)) {
        return bad(diag, "line: end points must be finite and t0 < t1");
    }
    small_line(a, b, t0, t1, &sc);
    return copy_curve(&sc.c, c, out, diag);
}

ust_status ust_nurbs_make_polyline(const ust_vec3 *p, int n, const ust_real *t,
                                   ust_nurbs_curve *c, ust_arena *out, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_real *kn;
    ust_vec3 *q;
    int i;
    if (p == NULL || n < 2 || n > 100000000) {
        return ust_diag_set(diag, UST_EINVAL, "polyline: %d points, at least 2 needed", n);
    }
    for (i = 0; i < n; i++) {
        if (!fin3(p[i]) || (t != NULL && (!usti_isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))))) {
            return ust_diag_set(diag, UST_EINVAL,
                                "polyline: point %d is not finite or its parameter does not "
                                "increase",
                                i);
        }
    }
    kn = UST_NEW(out, ust_real, (size_t)n + 2u);
    q = UST_NEW(out, ust_vec3, (size_t)n);
    if (kn == NULL || q == NULL) {
        ust_arena_restore(out, m);
        return ust_arena_oom(out, diag, "nurbs make");
    }
    for (i = 0; i < n; i++) {
        q[i] = p[i];
        kn[i + 1] = t != NULL ? t[i] : (ust_real)i;
    }
    kn[0] = kn[1];
    kn[n + 1] = kn[n];
    memset(c, 0, sizeof *c);
    c->degree = 1;
    c->count = n;
    c->knots = kn;
    c->ctrl = q;
    c->t0 = kn[0];
    c->t1 = kn[n];
    c->closed = p[0].x == p[n - 1].x && p[0].y == p[n - 1].y && p[0].z == p[n - 1].z;
    return UST_OK;
}

ust_status ust_nurbs_make_parabola(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real k, ust_real s0,
                                   ust_real s1, ust_nurbs_curve *c, ust_arena *out,
                                   ust_diag *diag)
{
    small_curve sc;
    ust_vec3 Z, X, Y;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!usti_isfinite(k) || !usti_isfinite(s0) || !usti_isfinite(s1) || !(s0 < s1)) {
        return bad(diag, "parabola: coefficient and parameters must be finite, s0 < s1");
    }
    memset(&sc.c, 0, sizeof sc.c);
    sc.kn[0] = sc.kn[1] = sc.kn[2] = s0;
    sc.kn[3] = sc.kn[4] = sc.kn[5] = s1;
    /* The tangents at s0 and s1 meet above (s0 + s1) / 2 at height k s0 s1. */
    sc.p[0] = comb(o, s0, X, k * s0 * s0, Y);
    sc.p[1] = comb(o, (s0 + s1) / 2, X, k * s0 * s1, Y);
    sc.p[2] = comb(o, s1, X, k * s1 * s1, Y);
    sc.c.degree = 2;
    sc.c.count = 3;
    sc.c.knots = sc.kn;
    sc.c.ctrl = sc.p;
    sc.c.t0 = s0;
    sc.c.t1 = s1;
    sc.c.planar = true;
    sc.c.normal = Z;
    return copy_curve(&sc.c, c, out, diag);
}

ust_status ust_nurbs_make_hyperbola(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real a, ust_real b,
                                    ust_real s0, ust_real s1, ust_nurbs_curve *c,
                                    ust_arena *out, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_vec3 Z, X, Y, *p;
    ust_real *kn, *w;
    int n, k;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!(a > 0 && b > 0 && usti_isfinite(a) && usti_isfinite(b)) || !usti_isfinite(s0) ||
        !usti_isfinite(s1) || !(s0 < s1) || usti_fabs(s0) > 40 || usti_fabs(s1) > 40) {
        return bad(diag, "hyperbola: a, b > 0 and s0 < s1 within [-40, 40] are needed");
    }
    n = hyperbola_pieces(s0, s1);
    kn = UST_NEW(out, ust_real, (size_t)(2 * n + 4));
    w = UST_NEW(out, ust_real, (size_t)(2 * n + 1));
    p = UST_NEW(out, ust_vec3, (size_t)(2 * n + 1));
    if (kn == NULL || w == NULL || p == NULL) {
        ust_arena_restore(out, m);
        return ust_arena_oom(out, diag, "nurbs make");
    }
    for (k = 0; k <= n; k++) {
        ust_real s = k == n ? s1 : s0 + (s1 - s0) * (ust_real)k / (ust_real)n;
        p[2 * k] = comb(o, a * rcosh(s), X, b * rsinh(s), Y);
        w[2 * k] = UST_R(1.0);
        if (k < n) {
            ust_real h = (s1 - s0) / (ust_real)n / 2, mm = s + h, ch = rcosh(h);
            p[2 * k + 1] = comb(o, a * rcosh(mm) / ch, X, b * rsinh(mm) / ch, Y);
            w[2 * k + 1] = ch;
        }
        if (k > 0 && k < n) {
            kn[2 * k + 1] = kn[2 * k + 2] = s;
        }
    }
    kn[0] = kn[1] = kn[2] = s0;
    kn[2 * n + 1] = kn[2 * n + 2] = kn[2 * n + 3] = s1;
    memset(c, 0, sizeof *c);
    c->degree = 2;
    c->count = 2 * n + 1;
    c->knots = kn;
    c->weights = w;
    c->ctrl = p;
    c->t0 = s0;
    c->t1 = s1;
    c->rational = true;
    c->planar = true;
    c->normal = Z;
    return UST_OK;
}

/* ---- Bezier pieces ------------------------------------------------------------------ */

/* n pieces of degree p: breakpoints t[0..n], homogeneous points (x w, y w, z w, w) of
 * piece k at h[4 (p + 1) k ...]. */
typedef struct bzlist {
    int p, n;
    ust_real *t;
    ust_real *h;
} bzlist;

#define BZ(L, k, i) ((L)->h + 4 * ((size_t)(k) * (size_t)((L)->p + 1) + (size_t)(i)))

static void copy4(ust_real *d, const ust_real *s)
{
    d[0] = s[0];
    d[1] = s[1];
    d[2] = s[2];
    d[3] = s[3];
}

/* Knot refinement (A5.4): inserts X[0..nx-1] (non-decreasing, inside the valid range)
 * into U / Pw, giving Ub (count + p + 1 + nx knots) and Qw (count + nx points). */
static void refine(int p, int count, const ust_real *U, const ust_real *Pw, const ust_real *X,
                   int nx, ust_real *Ub, ust_real *Qw)
{
    int n = count - 1, m = n + p + 1, r = nx - 1, a, b, i, j, k, l;
    if (nx == 0) {
        memcpy(Ub, U, (size_t)(m + 1) * sizeof *U);
        memcpy(Qw, Pw, (size_t)count * 4u * sizeof *Pw);
        return;
    }
    a = ust_nurbs_find_span(p, count, U, X[0]);
    b = ust_nurbs_find_span(p, count, U, X[r]) + 1;
    for (j = 0; j <= a - p; j++) {
        copy4(Qw + 4 * j, Pw + 4 * j);
    }
    for (j = b - 1; j <= n; j++) {
        copy4(Qw + 4 * (j + r + 1), Pw + 4 * j);
    }
    for (j = 0; j <= a; j++) {
        Ub[j] = U[j];
    }
    for (j = b + p; j <= m; j++) {
        Ub[j + r + 1] = U[j];
    }
    i = b + p - 1;
    k = b + p + r;
    for (j = r; j >= 0; j--) {
        while (X[j] <= U[i] && i > a) {
            copy4(Qw + 4 * (k - p - 1), Pw + 4 * (i - p - 1));
            Ub[k] = U[i];
            k--;
            i--;
        }
        copy4(Qw + 4 * (k - p - 1), Qw + 4 * (k - p));
        for (l = 1; l <= p; l++) {
            int ind = k - p + l, q;
            ust_real alfa = Ub[k + l] - X[j];
            if (alfa == 0) {
                copy4(Qw + 4 * (ind - 1), Qw + 4 * ind);
            } else {
                alfa = alfa / (Ub[k + l] - U[i - p + l]);
                for (q = 0; q < 4; q++) {
                    Qw[4 * (ind - 1) + q] =
                        alfa * Qw[4 * (ind - 1) + q] + (UST_R(1.0) - alfa) * Qw[4 * ind + q];
                }
            }
        }
        Ub[k] = X[j];
        k--;
    }
}

static int mult_of(const ust_real *U, int nk, ust_real v)
{
    int i, m = 0;
    for (i = 0; i < nk; i++) {
        m += U[i] == v;
    }
    return m;
}

/* The Bezier pieces of c over [c->t0, c->t1] (arrays in `a`). */
static ust_status bz_from_curve(const ust_nurbs_curve *c, bzlist *L, ust_arena *a,
                                ust_diag *diag)
{
    const int p = c->degree, nk = c->count + p + 1;
    ust_real *Pw, *X, *Ub, *Qw;
    int i, nx = 0, cap, np = 0, span, k;
    cap = p * (c->count + 2) + 2;
    Pw = UST_NEW(a, ust_real, (size_t)c->count * 4u);
    X = UST_NEW(a, ust_real, (size_t)cap);
    if (Pw == NULL || X == NULL) {
        return ust_arena_oom(a, diag, "nurbs make");
    }
    for (i = 0; i < c->count; i++) {
        ust_real w = c->weights != NULL ? c->weights[i] : UST_R(1.0);
        Pw[4 * i] = c->ctrl[i].x * w;
        Pw[4 * i + 1] = c->ctrl[i].y * w;
        Pw[4 * i + 2] = c->ctrl[i].z * w;
        Pw[4 * i + 3] = w;
    }
    /* Breakpoints: t0, the distinct knots strictly inside, t1; each to multiplicity p. */
    {
        ust_real prev = c->t0;
        int need = p - mult_of(c->knots, nk, c->t0);
        while (need-- > 0 && nx < cap) {
            X[nx++] = c->t0;
        }
        for (i = 0; i < nk; i++) {
            ust_real v = c->knots[i];
            if (v > prev && v < c->t1) {
                need = p - mult_of(c->knots, nk, v);
                while (need-- > 0 && nx < cap) {
                    X[nx++] = v;
                }
                prev = v;
            }
        }
        need = p - mult_of(c->knots, nk, c->t1);
        while (need-- > 0 && nx < cap) {
            X[nx++] = c->t1;
        }
    }
    Ub = UST_NEW(a, ust_real, (size_t)(nk + nx));
    Qw = UST_NEW(a, ust_real, (size_t)(c->count + nx) * 4u);
    if (Ub == NULL || Qw == NULL) {
        return ust_arena_oom(a, diag, "nurbs make");
    }
    refine(p, c->count, c->knots, Pw, X, nx, Ub, Qw);
    for (span = p; span < c->count + nx; span++) {
        if (Ub[span] < Ub[span + 1] && Ub[span] >= c->t0 && Ub[span + 1] <= c->t1) {
            np++;
        }
    }
    if (np == 0) {
        return bad(diag, "curve: no knot span inside its parameter range");
    }
    L->p = p;
    L->n = np;
    L->t = UST_NEW(a, ust_real, (size_t)np + 1u);
    L->h = UST_NEW(a, ust_real, (size_t)np * (size_t)(p + 1) * 4u);
    if (L->t == NULL || L->h == NULL) {
        return ust_arena_oom(a, diag, "nurbs make");
    }
    k = 0;
    for (span = p; span < c->count + nx; span++) {
        if (Ub[span] < Ub[span + 1] && Ub[span] >= c->t0 && Ub[span + 1] <= c->t1) {
            memcpy(BZ(L, k, 0), Qw + 4 * (span - p), (size_t)(p + 1) * 4u * sizeof *Qw);
            L->t[k] = Ub[span];
            L->t[k + 1] = Ub[span + 1];
            k++;
        }
    }
    return UST_OK;
}

/* Raises every piece of L to degree q (>= L->p), into new arrays from `a`. */
static ust_status bz_elevate(bzlist *L, int q, ust_arena *a, ust_diag *diag)
{
    while (L->p < q) {
        int p = L->p, k, i, c;
        bzlist E = *L;
        E.p = p + 1;
        E.h = UST_NEW(a, ust_real, (size_t)L->n * (size_t)(p + 2) * 4u);
        if (E.h == NULL) {
            return ust_arena_oom(a, diag, "nurbs make");
        }
        for (k = 0; k < L->n; k++) {
            copy4(BZ(&E, k, 0), BZ(L, k, 0));
            copy4(BZ(&E, k, p + 1), BZ(L, k, p));
            for (i = 1; i <= p; i++) {
                ust_real al = (ust_real)i / (ust_real)(p + 1);
                for (c = 0; c < 4; c++) {
                    BZ(&E, k, i)[c] = al * BZ(L, k, i - 1)[c] + (UST_R(1.0) - al) * BZ(L, k, i)[c];
                }
            }
        }
        *L = E;
    }
    return UST_OK;
}

/* Splits the pieces of L at every value of x[0..nx-1] (sorted) strictly inside one. */
static ust_status bz_split(bzlist *L, const ust_real *x, int nx, ust_arena *a, ust_diag *diag)
{
    const int p = L->p;
    int k, j = 0, cnt = 0, o = 0;
    bzlist S;
    for (k = 0; k < L->n; k++) {
        while (j < nx && x[j] <= L->t[k]) {
            j++;
        }
        while (j < nx && x[j] < L->t[k + 1]) {
            cnt++;
            j++;
        }
    }
    if (cnt == 0) {
        return UST_OK;
    }
    S.p = p;
    S.n = L->n + cnt;
    S.t = UST_NEW(a, ust_real, (size_t)S.n + 1u);
    S.h = UST_NEW(a, ust_real, (size_t)S.n * (size_t)(p + 1) * 4u);
    if (S.t == NULL || S.h == NULL) {
        return ust_arena_oom(a, diag, "nurbs make");
    }
    j = 0;
    for (k = 0; k < L->n; k++) {
        ust_real lo = L->t[k], hi = L->t[k + 1];
        ust_real cur[4 * USTI_ORD_MAX];
        memcpy(cur, BZ(L, k, 0), (size_t)(p + 1) * 4u * sizeof *cur);
        while (j < nx && x[j] <= lo) {
            j++;
        }
        while (j < nx && x[j] < hi) {
            /* de Casteljau at the fraction of [lo, hi]: the left part goes out. */
            ust_real lam = (x[j] - lo) / (hi - lo), tmp[4 * USTI_ORD_MAX];
            int r, i, c;
            memcpy(tmp, cur, (size_t)(p + 1) * 4u * sizeof *tmp);
            copy4(BZ(&S, o, 0), tmp);
            for (r = 1; r <= p; r++) {
                for (i = 0; i <= p - r; i++) {
                    for (c = 0; c < 4; c++) {
                        tmp[4 * i + c] = (UST_R(1.0) - lam) * tmp[4 * i + c] + lam * tmp[4 * (i + 1) + c];
                    }
                }
                copy4(BZ(&S, o, r), tmp);
                copy4(cur + 4 * (p - r), tmp + 4 * (p - r));
            }
            S.t[o] = lo;
            o++;
            lo = x[j];
            j++;
        }
        memcpy(BZ(&S, o, 0), cur, (size_t)(p + 1) * 4u * sizeof *cur);
        S.t[o] = lo;
        o++;
    }
    S.t[o] = L->t[L->n];
    *L = S;
    return UST_OK;
}

/* The homogeneous control points of the C0 assembly of L: n p + 1 points into `pts`
 * and the knots into `kn` (n p + p + 2). */
static void bz_assemble(const bzlist *L, ust_real *pts, ust_real *kn)
{
    const int p = L->p;
    int k, i, o = 0;
    for (k = 0; k < L->n; k++) {
        for (i = k == 0 ? 0 : 1; i <= p; i++) {
            copy4(pts + 4 * o, BZ(L, k, i));
            o++;
        }
    }
    o = 0;
    for (i = 0; i <= p; i++) {
        kn[o++] = L->t[0];
    }
    for (k = 1; k < L->n; k++) {
        for (i = 0; i < p; i++) {
            kn[o++] = L->t[k];
        }
    }
    for (i = 0; i <= p; i++) {
        kn[o++] = L->t[L->n];
    }
}

/* Cartesian points and weights (NULL when all are exactly 1) from homogeneous ones. */
static ust_status from_homogeneous(const ust_real *h, size_t n, ust_vec3 **pts, ust_real **wts,
                                   ust_arena *out, ust_diag *diag)
{
    size_t i;
    bool one = true;
    ust_vec3 *p = UST_NEW(out, ust_vec3, n);
    ust_real *w = NULL;
    if (p == NULL) {
        return ust_arena_oom(out, diag, "nurbs make");
    }
    for (i = 0; i < n; i++) {
        one = one && h[4 * i + 3] == UST_R(1.0);
    }
    if (!one) {
        w = UST_NEW(out, ust_real, n);
        if (w == NULL) {
            return ust_arena_oom(out, diag, "nurbs make");
        }
    }
    for (i = 0; i < n; i++) {
        ust_real iw = UST_R(1.0) / h[4 * i + 3];
        p[i] = usti_v3(h[4 * i] * iw, h[4 * i + 1] * iw, h[4 * i + 2] * iw);
        if (w != NULL) {
            w[i] = h[4 * i + 3];
        }
    }
    *pts = p;
    *wts = w;
    return UST_OK;
}

/* ---- Compositions ------------------------------------------------------------------- */

ust_status ust_nurbs_make_compose(const ust_nurbs_curve *parts, int n, ust_real gap_tol,
                                  ust_nurbs_curve *c, ust_real *max_gap, ust_arena *out,
                                  ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    bzlist *L, A;
    int k, q = 1, total = 0, o;
    ust_real T, gmax = 0, *kn, *w = NULL;
    ust_vec3 *pts = NULL;
    ust_status st = UST_OK;
    bool all_planar = true;
    if (parts == NULL || n < 1 || n > 1000000 || !(gap_tol > 0)) {
        return bad(diag, "compose: at least one part and a positive gap tolerance needed");
    }
    L = UST_NEW(scratch, bzlist, (size_t)n);
    if (L == NULL) {
        return ust_arena_oom(scratch, diag, "nurbs make");
    }
    for (k = 0; k < n && st == UST_OK; k++) {
        ust_diag d;
        st = ust_nurbs_curve_validate(&parts[k], &d);
        if (st != UST_OK) {
            st = ust_diag_set(diag, st, "compose: part %d: %s", k, d.msg);
            break;
        }
        st = bz_from_curve(&parts[k], &L[k], scratch, diag);
        q = L[k].p > q ? L[k].p : q;
        all_planar = all_planar && parts[k].planar;
    }
    for (k = 0; k < n && st == UST_OK; k++) {
        st = bz_elevate(&L[k], q, scratch, diag);
        total += L[k].n;
    }
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return st;
    }
    /* Parameters continue; weights of each part scaled to meet the previous end. */
    T = parts[0].t0;
    for (k = 0; k < n; k++) {
        ust_real shift = T - L[k].t[0];
        int i;
        for (i = 0; i <= L[k].n; i++) {
            L[k].t[i] += shift;
        }
        L[k].t[0] = T;
        T = L[k].t[L[k].n];
        if (k > 0) {
            ust_real *e = BZ(&L[k - 1], L[k - 1].n - 1, q), *f = BZ(&L[k], 0, 0);
            ust_real sc = e[3] / f[3], g;
            ust_vec3 pe = usti_v3(e[0] / e[3], e[1] / e[3], e[2] / e[3]);
            ust_vec3 pf = usti_v3(f[0] / f[3], f[1] / f[3], f[2] / f[3]), mid;
            size_t j, nh = (size_t)L[k].n * (size_t)(q + 1) * 4u;
            g = usti_v3_len(usti_v3_sub(pe, pf));
            gmax = g > gmax ? g : gmax;
            if (!(g <= gap_tol)) {
                ust_arena_restore(scratch, ms);
                return ust_diag_set(diag, UST_EINVAL,
                                    "compose: part %d starts %g mm from the end of part %d "
                                    "(tolerance %g)",
                                    k, (double)g, k - 1, (double)gap_tol);
            }
            if (sc != UST_R(1.0)) {
                for (j = 0; j < nh; j++) {
                    L[k].h[j] *= sc;
                }
            }
            mid = usti_v3_scale(usti_v3_add(pe, pf), UST_R(0.5));
            if (g > 0) {
                e[0] = f[0] = mid.x * e[3];
                e[1] = f[1] = mid.y * e[3];
                e[2] = f[2] = mid.z * e[3];
            }
        }
    }
    /* One list of all pieces. */
    A.p = q;
    A.n = total;
    A.t = UST_NEW(scratch, ust_real, (size_t)total + 1u);
    A.h = UST_NEW(scratch, ust_real, (size_t)total * (size_t)(q + 1) * 4u);
    if (A.t == NULL || A.h == NULL) {
        ust_arena_restore(scratch, ms);
        return ust_arena_oom(scratch, diag, "nurbs make");
    }
    o = 0;
    for (k = 0; k < n; k++) {
        memcpy(BZ(&A, o, 0), L[k].h, (size_t)L[k].n * (size_t)(q + 1) * 4u * sizeof *A.h);
        memcpy(A.t + o, L[k].t, (size_t)L[k].n * sizeof *A.t);
        o += L[k].n;
    }
    A.t[total] = T;
    {
        size_t np = (size_t)total * (size_t)q + 1u;
        ust_real *h = UST_NEW(scratch, ust_real, np * 4u);
        kn = UST_NEW(out, ust_real, np + (size_t)q + 1u);
        if (h == NULL || kn == NULL) {
            ust_arena_restore(scratch, ms);
            ust_arena_restore(out, mo);
            return ust_arena_oom(h == NULL ? scratch : out, diag, "nurbs make");
        }
        bz_assemble(&A, h, kn);
        st = from_homogeneous(h, np, &pts, &w, out, diag);
        if (st != UST_OK) {
            ust_arena_restore(scratch, ms);
            ust_arena_restore(out, mo);
            return st;
        }
        memset(c, 0, sizeof *c);
        c->degree = q;
        c->count = (int)np;
        c->knots = kn;
        c->weights = w;
        c->ctrl = pts;
        c->t0 = A.t[0];
        c->t1 = T;
        c->rational = w != NULL;
        c->planar = all_planar && n == 1;
        c->normal = parts[0].normal;
        {
            ust_vec3 a = pts[0], b = pts[np - 1];
            c->closed = usti_v3_len(usti_v3_sub(a, b)) <= gap_tol;
        }
    }
    ust_arena_restore(scratch, ms);
    if (max_gap != NULL) {
        *max_gap = gmax;
    }
    return UST_OK;
}

/* ---- Surfaces ------------------------------------------------------------------------ */

/* Allocates a surface's arrays (weights when `rat`). */
static ust_status alloc_surface(ust_nurbs_surface *s, int pu, int nu, int pv, int nv, bool rat,
                                ust_real **ku, ust_real **kv, ust_real **w, ust_vec3 **p,
                                ust_arena *out, ust_diag *diag)
{
    size_t nc = (size_t)nu * (size_t)nv;
    memset(s, 0, sizeof *s);
    s->degree_u = pu;
    s->degree_v = pv;
    s->count_u = nu;
    s->count_v = nv;
    *ku = UST_NEW(out, ust_real, (size_t)(nu + pu + 1));
    *kv = UST_NEW(out, ust_real, (size_t)(nv + pv + 1));
    *p = UST_NEW(out, ust_vec3, nc);
    *w = rat ? UST_NEW(out, ust_real, nc) : NULL;
    if (*ku == NULL || *kv == NULL || *p == NULL || (rat && *w == NULL)) {
        return ust_arena_oom(out, diag, "nurbs make");
    }
    s->knots_u = *ku;
    s->knots_v = *kv;
    s->ctrl = *p;
    s->weights = *w;
    s->rational = rat;
    return UST_OK;
}

ust_status ust_nurbs_make_plane(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real u0, ust_real u1,
                                ust_real v0, ust_real v1, ust_nurbs_surface *s, ust_arena *out,
                                ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_vec3 Z, X, Y, *p;
    ust_real *ku, *kv, *w;
    ust_nurbs_surface r;
    ust_status st;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!usti_isfinite(u0) || !usti_isfinite(u1) || !usti_isfinite(v0) ||
        !usti_isfinite(v1) || !(u0 < u1) || !(v0 < v1)) {
        return bad(diag, "plane: the ranges must be finite and non-empty");
    }
    st = alloc_surface(&r, 1, 2, 1, 2, false, &ku, &kv, &w, &p, out, diag);
    if (st != UST_OK) {
        ust_arena_restore(out, m);
        return st;
    }
    ku[0] = ku[1] = u0;
    ku[2] = ku[3] = u1;
    kv[0] = kv[1] = v0;
    kv[2] = kv[3] = v1;
    p[0] = comb(o, u0, X, v0, Y);
    p[1] = comb(o, u1, X, v0, Y);
    p[2] = comb(o, u0, X, v1, Y);
    p[3] = comb(o, u1, X, v1, Y);
    r.u0 = u0;
    r.u1 = u1;
    r.v0 = v0;
    r.v1 = v1;
    *s = r;
    return UST_OK;
}

ust_status ust_nurbs_make_plane_cover(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_vec3 lo,
                                      ust_vec3 hi, ust_real margin, ust_nurbs_surface *s,
                                      ust_arena *out, ust_diag *diag)
{
    ust_vec3 Z, X, Y;
    ust_real u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    int k;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!fin3(lo) || !fin3(hi) || !(margin >= 0) || !usti_isfinite(margin)) {
        return bad(diag, "plane cover: box and margin must be finite, margin >= 0");
    }
    for (k = 0; k < 8; k++) {
        ust_vec3 c = usti_v3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
        ust_vec3 d = usti_v3_sub(c, o);
        ust_real u = usti_v3_dot(d, X), v = usti_v3_dot(d, Y);
        if (k == 0 || u < u0) {
            u0 = u;
        }
        if (k == 0 || u > u1) {
            u1 = u;
        }
        if (k == 0 || v < v0) {
            v0 = v;
        }
        if (k == 0 || v > v1) {
            v1 = v;
        }
    }
    if (!(u1 - u0 + 2 * margin > 0) || !(v1 - v0 + 2 * margin > 0)) {
        return bad(diag, "plane cover: the box projects to a segment or a point on the plane");
    }
    return ust_nurbs_make_plane(o, Z, X, u0 - margin, u1 + margin, v0 - margin, v1 + margin, s,
                                out, diag);
}

ust_status ust_nurbs_make_revolve(const ust_nurbs_curve *gen, ust_vec3 o, ust_vec3 z,
                                  ust_real a0, ust_real a1, ust_nurbs_surface *s,
                                  ust_arena *out, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_real px[ARC_CTRL_MAX], py[ARC_CTRL_MAX], aw[ARC_CTRL_MAX], akn[2 * ARC_CTRL_MAX + 4];
    ust_vec3 Z, *p;
    ust_real *ku, *kv, *w, lz;
    ust_nurbs_surface r;
    ust_status st;
    int na, i, j;
    ust_diag d;
    if (gen == NULL || ust_nurbs_curve_validate(gen, &d) != UST_OK) {
        return ust_diag_set(diag, UST_EINVAL, "revolve: generatrix: %s",
                            gen == NULL ? "missing" : d.msg);
    }
    if (!fin3(o) || !fin3(z) || !((lz = usti_v3_len(z)) > 0)) {
        return bad(diag, "revolve: the axis must be finite and non-zero");
    }
    if (!sweep_ok(a0, a1)) {
        return ust_diag_set(diag, UST_EINVAL,
                            "revolve: angles %g .. %g must increase by at most a full turn",
                            (double)a0, (double)a1);
    }
    Z = usti_v3_scale(z, UST_R(1.0) / lz);
    na = unit_arc(a0, a1, px, py, aw, akn);
    st = alloc_surface(&r, gen->degree, gen->count, 2, na, true, &ku, &kv, &w, &p, out, diag);
    if (st != UST_OK) {
        ust_arena_restore(out, m);
        return st;
    }
    memcpy(ku, gen->knots, (size_t)(gen->count + gen->degree + 1) * sizeof *ku);
    memcpy(kv, akn, (size_t)(na + 3) * sizeof *kv);
    for (i = 0; i < gen->count; i++) {
        ust_vec3 P = gen->ctrl[i];
        ust_vec3 Oi = usti_v3_add(o, usti_v3_scale(Z, usti_v3_dot(usti_v3_sub(P, o), Z)));
        ust_vec3 rx = usti_v3_sub(P, Oi), ry = usti_v3_cross(Z, rx);
        ust_real wi = gen->weights != NULL ? gen->weights[i] : UST_R(1.0);
        for (j = 0; j < na; j++) {
            size_t idx = (size_t)i + (size_t)j * (size_t)gen->count;
            p[idx] = comb(Oi, px[j], rx, py[j], ry);
            w[idx] = wi * aw[j];
        }
    }
    r.u0 = gen->t0;
    r.u1 = gen->t1;
    r.v0 = a0;
    r.v1 = a1;
    r.closed_u = gen->closed;
    r.closed_v = a1 - a0 > 2 * UST_PI * (UST_R(1.0) - TURN_TOL);
    *s = r;
    return UST_OK;
}

ust_status ust_nurbs_make_extrude(const ust_nurbs_curve *dir, ust_vec3 dv, ust_real v0,
                                  ust_real v1, ust_nurbs_surface *s, ust_arena *out,
                                  ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_vec3 *p;
    ust_real *ku, *kv, *w;
    ust_nurbs_surface r;
    ust_status st;
    ust_diag d;
    int i, j;
    if (dir == NULL || ust_nurbs_curve_validate(dir, &d) != UST_OK) {
        return ust_diag_set(diag, UST_EINVAL, "extrude: directrix: %s",
                            dir == NULL ? "missing" : d.msg);
    }
    if (!fin3(dv) || !(usti_v3_len(dv) > 0) || !usti_isfinite(v0) || !usti_isfinite(v1) ||
        !(v0 < v1)) {
        return bad(diag, "extrude: the vector must be finite and non-zero, v0 < v1");
    }
    st = alloc_surface(&r, dir->degree, dir->count, 1, 2, dir->weights != NULL, &ku, &kv, &w,
                       &p, out, diag);
    if (st != UST_OK) {
        ust_arena_restore(out, m);
        return st;
    }
    memcpy(ku, dir->knots, (size_t)(dir->count + dir->degree + 1) * sizeof *ku);
    kv[0] = kv[1] = v0;
    kv[2] = kv[3] = v1;
    for (j = 0; j < 2; j++) {
        ust_real v = j == 0 ? v0 : v1;
        for (i = 0; i < dir->count; i++) {
            size_t idx = (size_t)i + (size_t)j * (size_t)dir->count;
            p[idx] = usti_v3_add(dir->ctrl[i], usti_v3_scale(dv, v));
            if (w != NULL) {
                w[idx] = dir->weights[i];
            }
        }
    }
    r.u0 = dir->t0;
    r.u1 = dir->t1;
    r.v0 = v0;
    r.v1 = v1;
    r.closed_u = dir->closed;
    *s = r;
    return UST_OK;
}

/* The pieces of c mapped onto [0, 1] (reversed when rev). */
static ust_status unit_pieces(const ust_nurbs_curve *c, bool rev, bzlist *L, ust_arena *a,
                              ust_diag *diag)
{
    ust_real t0 = c->t0, len = c->t1 - c->t0;
    int k, i;
    TRY(bz_from_curve(c, L, a, diag));
    for (k = 0; k <= L->n; k++) {
        L->t[k] = k == 0 ? UST_R(0.0) : (k == L->n ? UST_R(1.0) : (L->t[k] - t0) / len);
    }
    if (rev) {
        int n = L->n, p = L->p;
        for (k = 0; k < n / 2; k++) {
            for (i = 0; i <= p; i++) {
                ust_real tmp[4];
                copy4(tmp, BZ(L, k, i));
                copy4(BZ(L, k, i), BZ(L, n - 1 - k, i));
                copy4(BZ(L, n - 1 - k, i), tmp);
            }
        }
        for (k = 0; k < n; k++) {
            for (i = 0; i < (p + 1) / 2; i++) {
                ust_real tmp[4];
                copy4(tmp, BZ(L, k, i));
                copy4(BZ(L, k, i), BZ(L, k, p - i));
                copy4(BZ(L, k, p - i), tmp);
            }
        }
        for (k = 0; k <= n / 2; k++) {
            ust_real x = L->t[k];
            L->t[k] = UST_R(1.0) - L->t[n - k];
            L->t[n - k] = UST_R(1.0) - x;
        }
        L->t[0] = 0;
        L->t[n] = 1;
    }
    return UST_OK;
}

ust_status ust_nurbs_make_ruled(const ust_nurbs_curve *c1, const ust_nurbs_curve *c2,
                                bool reverse, ust_nurbs_surface *s, ust_arena *out,
                                ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    bzlist A, B;
    ust_status st;
    ust_diag d;
    ust_real *ha, *hb, *ka, *kb, *ku, *kv, *w;
    ust_vec3 *p;
    ust_nurbs_surface r;
    size_t np, i;
    bool rat;
    int q;
    if (c1 == NULL || c2 == NULL || ust_nurbs_curve_validate(c1, &d) != UST_OK ||
        ust_nurbs_curve_validate(c2, &d) != UST_OK) {
        return ust_diag_set(diag, UST_EINVAL, "ruled: a curve is invalid: %s",
                            c1 == NULL || c2 == NULL ? "missing" : d.msg);
    }
    st = unit_pieces(c1, false, &A, scratch, diag);
    if (st == UST_OK) {
        st = unit_pieces(c2, reverse, &B, scratch, diag);
    }
    q = c1->degree > c2->degree ? c1->degree : c2->degree;
    if (st == UST_OK) {
        st = bz_elevate(&A, q, scratch, diag);
    }
    if (st == UST_OK) {
        st = bz_elevate(&B, q, scratch, diag);
    }
    if (st == UST_OK) {
        int na0 = A.n + 1;
        ust_real *ta = UST_NEW(scratch, ust_real, (size_t)A.n + 1u);
        if (ta == NULL) {
            st = ust_arena_oom(scratch, diag, "nurbs make");
        } else {
            memcpy(ta, A.t, ((size_t)A.n + 1u) * sizeof *ta);
            st = bz_split(&A, B.t, B.n + 1, scratch, diag);
            if (st == UST_OK) {
                st = bz_split(&B, ta, na0, scratch, diag);
            }
        }
    }
    if (st == UST_OK && A.n != B.n) {
        st = bad(diag, "ruled: the curves' breakpoints could not be merged");
    }
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return st;
    }
    np = (size_t)A.n * (size_t)q + 1u;
    ha = UST_NEW(scratch, ust_real, np * 4u);
    hb = UST_NEW(scratch, ust_real, np * 4u);
    ka = UST_NEW(scratch, ust_real, np + (size_t)q + 1u);
    kb = UST_NEW(scratch, ust_real, np + (size_t)q + 1u);
    if (ha == NULL || hb == NULL || ka == NULL || kb == NULL) {
        ust_arena_restore(scratch, ms);
        return ust_arena_oom(scratch, diag, "nurbs make");
    }
    /* Both on the same breakpoints: A's (B's agree up to rounding of the splits). */
    memcpy(B.t, A.t, ((size_t)A.n + 1u) * sizeof *A.t);
    bz_assemble(&A, ha, ka);
    bz_assemble(&B, hb, kb);
    rat = false;
    for (i = 0; i < np; i++) {
        rat = rat || ha[4 * i + 3] != UST_R(1.0) || hb[4 * i + 3] != UST_R(1.0);
    }
    st = alloc_surface(&r, q, (int)np, 1, 2, rat, &ku, &kv, &w, &p, out, diag);
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return st;
    }
    memcpy(ku, ka, (np + (size_t)q + 1u) * sizeof *ku);
    kv[0] = kv[1] = 0;
    kv[2] = kv[3] = 1;
    for (i = 0; i < np; i++) {
        const ust_real *a = ha + 4 * i, *b = hb + 4 * i;
        p[i] = usti_v3(a[0] / a[3], a[1] / a[3], a[2] / a[3]);
        p[i + np] = usti_v3(b[0] / b[3], b[1] / b[3], b[2] / b[3]);
        if (w != NULL) {
            w[i] = a[3];
            w[i + np] = b[3];
        }
    }
    r.u0 = 0;
    r.u1 = 1;
    r.v0 = 0;
    r.v1 = 1;
    ust_arena_restore(scratch, ms);
    *s = r;
    return UST_OK;
}

ust_status ust_nurbs_swap_uv(const ust_nurbs_surface *s, ust_nurbs_surface *r, ust_arena *out,
                             ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_nurbs_surface t;
    ust_real *ku, *kv, *w;
    ust_vec3 *p;
    int i, j;
    ust_status st = alloc_surface(&t, s->degree_v, s->count_v, s->degree_u, s->count_u,
                                  s->weights != NULL, &ku, &kv, &w, &p, out, diag);
    if (st != UST_OK) {
        ust_arena_restore(out, m);
        return st;
    }
    memcpy(ku, s->knots_v, (size_t)(s->count_v + s->degree_v + 1) * sizeof *ku);
    memcpy(kv, s->knots_u, (size_t)(s->count_u + s->degree_u + 1) * sizeof *kv);
    for (j = 0; j < s->count_v; j++) {
        for (i = 0; i < s->count_u; i++) {
            size_t a = (size_t)i + (size_t)j * (size_t)s->count_u;
            size_t b = (size_t)j + (size_t)i * (size_t)s->count_v;
            p[b] = s->ctrl[a];
            if (w != NULL) {
                w[b] = s->weights[a];
            }
        }
    }
    t.rational = s->rational;
    t.u0 = s->v0;
    t.u1 = s->v1;
    t.v0 = s->u0;
    t.v1 = s->u1;
    t.closed_u = s->closed_v;
    t.closed_v = s->closed_u;
    t.periodic_u = s->periodic_v;
    t.periodic_v = s->periodic_u;
    *r = t;
    return UST_OK;
}

/* Revolves a small generatrix and swaps so that u is the rotation angle (the unswapped
 * copy, at most 2 x 9 control points, stays in `out`). */
static ust_status revolve_swapped(const ust_nurbs_curve *gen, ust_vec3 o, ust_vec3 z,
                                  ust_real a0, ust_real a1, ust_nurbs_surface *s,
                                  ust_arena *out, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(out);
    ust_nurbs_surface a, b;
    ust_status st = ust_nurbs_make_revolve(gen, o, z, a0, a1, &a, out, diag);
    if (st == UST_OK) {
        st = ust_nurbs_swap_uv(&a, &b, out, diag);
    }
    if (st != UST_OK) {
        ust_arena_restore(out, m);
        return st;
    }
    *s = b;
    return UST_OK;
}

ust_status ust_nurbs_make_cylinder(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r, ust_real a0,
                                   ust_real a1, ust_real v0, ust_real v1, ust_nurbs_surface *s,
                                   ust_arena *out, ust_diag *diag)
{
    return ust_nurbs_make_cone(o, z, x, r, 0, a0, a1, v0, v1, s, out, diag);
}

ust_status ust_nurbs_make_cone(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r, ust_real half,
                               ust_real a0, ust_real a1, ust_real v0, ust_real v1,
                               ust_nurbs_surface *s, ust_arena *out, ust_diag *diag)
{
    ust_vec3 Z, X, Y;
    small_curve g;
    ust_real ta;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!(r >= 0) || !usti_isfinite(r) || !usti_isfinite(half) ||
        !(usti_fabs(half) < UST_PI / 2 * (UST_R(1.0) - UST_R(1e-6))) || !usti_isfinite(v0) ||
        !usti_isfinite(v1) || !(v0 < v1)) {
        return bad(diag, "cone: radius >= 0, |half-angle| < pi/2 and v0 < v1 are needed");
    }
    ta = rtan(half);
    if (r == 0 && half == 0) {
        return bad(diag, "cylinder: the radius must be positive");
    }
    small_line(comb(o, r + v0 * ta, X, v0, Z), comb(o, r + v1 * ta, X, v1, Z), v0, v1, &g);
    (void)Y;
    return revolve_swapped(&g.c, o, Z, a0, a1, s, out, diag);
}

ust_status ust_nurbs_make_sphere(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r, ust_real a0,
                                 ust_real a1, ust_real b0, ust_real b1, ust_nurbs_surface *s,
                                 ust_arena *out, ust_diag *diag)
{
    ust_vec3 Z, X, Y;
    small_curve g;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!(b0 >= -UST_PI / 2 * (UST_R(1.0) + TURN_TOL)) ||
        !(b1 <= UST_PI / 2 * (UST_R(1.0) + TURN_TOL)) || !(b0 < b1)) {
        return ust_diag_set(diag, UST_EINVAL,
                            "sphere: latitudes %g .. %g must increase inside [-pi/2, pi/2]",
                            (double)b0, (double)b1);
    }
    /* The meridian in the plane of X and Z: o + r cos(b) X + r sin(b) Z. */
    TRY(small_ellipse(o, usti_v3_cross(X, Z), X, r, r, b0, b1, &g, diag));
    (void)Y;
    return revolve_swapped(&g.c, o, Z, a0, a1, s, out, diag);
}

ust_status ust_nurbs_make_torus(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real R, ust_real r,
                                ust_real a0, ust_real a1, ust_real b0, ust_real b1,
                                ust_nurbs_surface *s, ust_arena *out, ust_diag *diag)
{
    ust_vec3 Z, X, Y;
    small_curve g;
    TRY(frame(o, z, x, &Z, &X, &Y, diag));
    if (!(R > 0) || !usti_isfinite(R)) {
        return bad(diag, "torus: the major radius must be positive and finite");
    }
    /* The tube circle about o + R X in the plane of X and Z. */
    TRY(small_ellipse(usti_v3_add(o, usti_v3_scale(X, R)), usti_v3_cross(X, Z), X, r, r, b0, b1,
                      &g, diag));
    (void)Y;
    return revolve_swapped(&g.c, o, Z, a0, a1, s, out, diag);
}

/* ---- Offset surfaces ------------------------------------------------------------------- */

ust_status ust_nurbs_make_offset(const ust_nurbs_surface *base, ust_real d, ust_real tol,
                                 int grid_max, bool refuse_folds, ust_nurbs_surface *res,
                                 ust_real *deviation,
                                 ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    ust_vec3 *g = NULL, *nrm = NULL;
    ust_real worst = 0;
    int nu = 8, nv = 8, i, j, mu = 17, mv = 17;
    if (base == NULL || res == NULL || !(tol > 0) || !usti_isfinite(d) || grid_max < 17) {
        return ust_diag_set(diag, UST_EINVAL, "offset: bad parameters");
    }
    USTI_TRY(ust_nurbs_validate(base, diag));
    for (;;) {
        ust_real wu = 0, wv = 0, wc = 0;
        mu = 2 * nu + 1;
        mv = 2 * nv + 1;
        ust_arena_restore(scratch, ms);
        g = UST_NEW(scratch, ust_vec3, (size_t)mu * (size_t)mv);
        nrm = UST_NEW(scratch, ust_vec3, (size_t)mu * (size_t)mv);
        if (g == NULL || nrm == NULL) {
            ust_arena_restore(scratch, ms);
            return ust_arena_oom(scratch, diag, "offset");
        }
        for (j = 0; j < mv; j++) {
            for (i = 0; i < mu; i++) {
                ust_real u = base->u0 + (base->u1 - base->u0) * (ust_real)i / (ust_real)(mu - 1);
                ust_real v = base->v0 + (base->v1 - base->v0) * (ust_real)j / (ust_real)(mv - 1);
                ust_vec3 p, nn;
                if (ust_nurbs_point(base, u, v, &p) != UST_OK ||
                    ust_nurbs_normal(base, u, v, &nn) != UST_OK) {
                    ust_arena_restore(scratch, ms);
                    return ust_diag_set(diag, UST_EDEGEN,
                                        "the base surface has no normal at a sample (u %g, "
                                        "v %g): the offset is undefined there",
                                        (double)u, (double)v);
                }
                nrm[(size_t)i + (size_t)j * (size_t)mu] = nn;
                g[(size_t)i + (size_t)j * (size_t)mu] = usti_v3_add(p, usti_v3_scale(nn, d));
            }
        }
#define G(a, b) g[(size_t)(a) + (size_t)(b) * (size_t)mu]
        /* The odd samples against the interpolation of the even ones: along u, along v
         * and at the cells' centres (bilinear), each direction refined on its own. */
        for (j = 0; j < mv; j++) {
            for (i = 0; i < mu; i++) {
                ust_vec3 q;
                if (i % 2 == 1 && j % 2 == 0) {
                    q = usti_v3_scale(usti_v3_add(G(i - 1, j), G(i + 1, j)), UST_R(0.5));
                    wu = usti_max(wu, usti_v3_len(usti_v3_sub(q, G(i, j))));
                } else if (i % 2 == 0 && j % 2 == 1) {
                    q = usti_v3_scale(usti_v3_add(G(i, j - 1), G(i, j + 1)), UST_R(0.5));
                    wv = usti_max(wv, usti_v3_len(usti_v3_sub(q, G(i, j))));
                } else if (i % 2 == 1 && j % 2 == 1) {
                    q = usti_v3_scale(usti_v3_add(usti_v3_add(G(i - 1, j - 1), G(i + 1, j - 1)),
                                                  usti_v3_add(G(i - 1, j + 1), G(i + 1, j + 1))),
                                      UST_R(0.25));
                    wc = usti_max(wc, usti_v3_len(usti_v3_sub(q, G(i, j))));
                }
            }
        }
#undef G
        worst = usti_max(wc, usti_max(wu, wv));
        if (worst <= tol) {
            break;
        }
        if ((wu > tol || (wc > tol && wv <= tol)) && 2 * mu - 1 > grid_max) {
            nu = -1;
        }
        if ((wv > tol || (wc > tol && wu <= tol)) && 2 * mv - 1 > grid_max) {
            nv = -1;
        }
        if (nu < 0 || nv < 0) {
            ust_arena_restore(scratch, ms);
            return ust_diag_set(diag, UST_ENOCONV,
                                "the offset surface needs more than %d x %d samples for a "
                                "deviation of %g; refused",
                                grid_max, grid_max, (double)tol);
        }
        if (wu > tol || (wc > tol && wv <= tol)) {
            nu *= 2;
        }
        if (wv > tol || (wc > tol && wu <= tol)) {
            nv *= 2;
        }
    }
    /* Folding: the diagonals' cross product of every cell against the base normal at its
     * centre, where the base's cell has it positive (the offset of a surface past a centre
     * of curvature turns inside out). */
    for (j = 0; refuse_folds && j + 1 < mv; j++) {
        for (i = 0; i + 1 < mu; i++) {
            size_t m = (size_t)mu, k00 = (size_t)i + (size_t)j * m, k11 = k00 + 1u + m;
            ust_vec3 e1 = usti_v3_sub(g[k11], g[k00]);
            ust_vec3 e2 = usti_v3_sub(g[k00 + (size_t)m], g[k00 + 1u]);
            ust_vec3 nb = usti_v3_add(usti_v3_add(nrm[k00], nrm[k11]),
                                      usti_v3_add(nrm[k00 + 1u], nrm[k00 + (size_t)m]));
            /* the base's own cell (samples minus the offset), skipped where it collapses
             * (a pole, a degenerate edge) */
            ust_vec3 b00 = usti_v3_sub(g[k00], usti_v3_scale(nrm[k00], d));
            ust_vec3 b11 = usti_v3_sub(g[k11], usti_v3_scale(nrm[k11], d));
            ust_vec3 b01 = usti_v3_sub(g[k00 + (size_t)m], usti_v3_scale(nrm[k00 + (size_t)m], d));
            ust_vec3 b10 = usti_v3_sub(g[k00 + 1u], usti_v3_scale(nrm[k00 + 1u], d));
            ust_real ob = usti_v3_dot(usti_v3_cross(usti_v3_sub(b11, b00), usti_v3_sub(b01, b10)), nb);
            if (ob > 0 && usti_v3_dot(usti_v3_cross(e1, e2), nb) < 0) {
                ust_arena_restore(scratch, ms);
                return ust_diag_set(diag, UST_EDEGEN,
                                    "the offset by %g folds over near sample (%d, %d): the "
                                    "distance exceeds a radius of curvature, the offset "
                                    "surface intersects itself; refused",
                                    (double)d, i, j);
            }
        }
    }
    {
        ust_real *ku = UST_NEW(out, ust_real, (size_t)mu + 2u);
        ust_real *kv = UST_NEW(out, ust_real, (size_t)mv + 2u);
        ust_vec3 *p = UST_NEW(out, ust_vec3, (size_t)mu * (size_t)mv);
        ust_nurbs_surface r;
        if (ku == NULL || kv == NULL || p == NULL) {
            ust_arena_restore(scratch, ms);
            ust_arena_restore(out, mo);
            return ust_arena_oom(out, diag, "offset");
        }
        memcpy(p, g, (size_t)mu * (size_t)mv * sizeof *p);
        for (i = 0; i < mu; i++) {
            ku[i + 1] = base->u0 + (base->u1 - base->u0) * (ust_real)i / (ust_real)(mu - 1);
        }
        for (i = 0; i < mv; i++) {
            kv[i + 1] = base->v0 + (base->v1 - base->v0) * (ust_real)i / (ust_real)(mv - 1);
        }
        ku[mu] = base->u1;
        kv[mv] = base->v1;
        ku[0] = ku[1];
        kv[0] = kv[1];
        ku[mu + 1] = ku[mu];
        kv[mv + 1] = kv[mv];
        memset(&r, 0, sizeof r);
        r.degree_u = r.degree_v = 1;
        r.count_u = mu;
        r.count_v = mv;
        r.knots_u = ku;
        r.knots_v = kv;
        r.ctrl = p;
        r.u0 = ku[0];
        r.u1 = ku[mu];
        r.v0 = kv[0];
        r.v1 = kv[mv];
        *res = r;
    }
    ust_arena_restore(scratch, ms);
    if (deviation != NULL) {
        *deviation = worst;
    }
    return UST_OK;
}
