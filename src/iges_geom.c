/* IGES curves and surfaces other than 126 / 128 as NURBS: 100 circular arc, 102
 * composite curve, 104 conic arc, 106 copious data, 110 line, 112 parametric spline
 * curve, 130 offset curve (approximated); 108 plane, 114 parametric spline surface, 118
 * ruled surface, 120 surface of revolution, 122 tabulated cylinder, 140 offset surface
 * (approximated), 190 plane, 192 cylinder, 194 cone, 196 sphere, 198 torus (with the 116
 * points and 123 directions they point to).
 * SPDX-License-Identifier: MIT
 *
 * References: IGES 5.3, sections 4.3 (100), 4.4 (102), 4.5 (104), 4.6 (106), 4.7 (108),
 * 4.10 (110), 4.11 (112), 4.12 (114), 4.15 (118), 4.16 (120), 4.17 (122), 4.28 (130),
 * 4.31 (140), 4.4x (190-198). The geometry is built by the format-blind constructors of
 * ust_nurbs_make.h. Every builder works in file units: it reads the entity, builds its
 * children (with their own 124 chains, which place them in the entity's definition
 * space), builds its NURBS into `out`, and applies its own 124 chain; the public getters
 * convert units at the end and compact `out` (the children stay only in scratch).
 *
 * Parameters (the NURBS parameter space, in which the faces' loops are expressed):
 *   100  the angle (radians) at the arc's pieces' ends (ust_nurbs_arc_param inside);
 *   104  ellipse: the angle of x = a cos t, y = b sin t, as for 100; parabola: the
 *        abscissa along the axis from the vertex; hyperbola: s of x = a cosh s;
 *   106  0, 1, 2, ... at the points;  110  0 .. 1;  112 and 114: the file's breakpoints;
 *   102  the parts' parameters, continued (IGES 4.4);
 *   108, 190  u, v along an orthonormal frame of the plane (108: x is the principal axis
 *        least aligned with the normal, orthogonalised; 190 form 1: REFDIR), in file
 *        units from the point of the plane nearest the origin (108) or LOCATION (190);
 *   118  u in [0, 1] along both curves, v in [0, 1] from the first to the second;
 *   120  u = the generatrix's parameter, v = the rotation angle SA .. TA;
 *   122  u = the directrix's parameter, v in [0, 1];
 *   192, 194  u = the angle 0 .. 2 pi about the axis from REFDIR, v = the height along
 *        the axis (file units); 196 u = longitude 0 .. 2 pi, v = latitude -pi/2 .. pi/2;
 *        198 u = angle about the axis, v = angle around the tube, both 0 .. 2 pi.
 * Unbounded surfaces (108 form 0, 190, 192, 194) are cut to a box: the one given to the
 * getter, or by default the cube of the file's maximum coordinate (Global 20; 1000 file
 * units when absent), and are flagged `unbounded` in the surface list.
 */
#include "iges_internal.h"
#include "ust_nurbs_make.h"

#define TRY(e) USTI_TRY(e)

/* Deepest nesting of curves in curves (102 in 102, 130 on 130, 140 on 140). */
#define DEPTH_MAX 16

#define PI_D 3.14159265358979323846

static const double ident[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

static ust_status at_entity(const ust_iges *doc, const ust_iges_entity *e, ust_status st,
                            ust_diag *diag)
{
    usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
    if (diag != NULL && diag->code == UST_OK) {
        diag->code = st;
    }
    return st;
}

static ust_status ent_fail(const ust_iges *doc, const ust_iges_entity *e, ust_status st,
                           ust_diag *diag, const char *msg)
{
    ust_diag_set(diag, st, "%s", msg);
    return at_entity(doc, e, st, diag);
}

/* The pieces of a parameter map being recorded while a curve or surface is built (NULL:
 * not recorded); its arrays come from scratch before the build starts. */
typedef struct map_acc {
    ust_nurbs_map_piece *p;
    uint32_t n, cap;
    ust_real pre0, pre1, post0, post1;
} map_acc;

static ust_status acc_add(map_acc *a, ust_real n0, ust_real n1, int kind, ust_diag *diag)
{
    if (a == NULL) {
        return UST_OK;
    }
    if (a->n >= a->cap) {
        return ust_diag_set(diag, UST_ELIMIT, "more arcs in one direction than the map holds");
    }
    a->p[a->n].n0 = n0;
    a->p[a->n].n1 = n1;
    a->p[a->n].kind = kind;
    a->n++;
    return UST_OK;
}

static ust_vec3 v3(double x, double y, double z)
{
    ust_vec3 v;
    v.x = (ust_real)x;
    v.y = (ust_real)y;
    v.z = (ust_real)z;
    return v;
}

static ust_status reals(usti_iges_stream *st, const char *what, int n, double *v,
                        ust_diag *diag)
{
    int i;
    for (i = 0; i < n; i++) {
        TRY(usti_iges_get_real(st, what, 0.0, &v[i], diag));
    }
    return UST_OK;
}

/* The chain of `e` unless flags ask for none. */
static void chain_of(const ust_iges *doc, const ust_iges_entity *e, double m[12])
{
    usti_iges_chain(doc, e->transform, m);
}

static bool is_ident(const double *m)
{
    return memcmp(m, ident, sizeof ident) == 0;
}

static ust_vec3 map_p(const double *m, ust_vec3 p)
{
    double x = (double)p.x, y = (double)p.y, z = (double)p.z;
    return v3(m[0] * x + m[1] * y + m[2] * z + m[3], m[4] * x + m[5] * y + m[6] * z + m[7],
              m[8] * x + m[9] * y + m[10] * z + m[11]);
}

static ust_vec3 map_d(const double *m, ust_vec3 p)
{
    double x = (double)p.x, y = (double)p.y, z = (double)p.z;
    return v3(m[0] * x + m[1] * y + m[2] * z, m[4] * x + m[5] * y + m[6] * z,
              m[8] * x + m[9] * y + m[10] * z);
}

static bool fin_p(ust_vec3 p)
{
    return usti_isfinite(p.x) && usti_isfinite(p.y) && usti_isfinite(p.z);
}

static void curve_map(ust_nurbs_curve *c, const double *m)
{
    ust_vec3 *p = (ust_vec3 *)(uintptr_t)c->ctrl;
    int i;
    if (is_ident(m)) {
        return;
    }
    for (i = 0; i < c->count; i++) {
        p[i] = map_p(m, p[i]);
    }
    if (c->planar) {
        ust_vec3 n = map_d(m, c->normal);
        ust_real l = usti_v3_len(n);
        c->normal = l > 0 ? usti_v3_scale(n, UST_R(1.0) / l) : n;
    }
}

static void surface_map(ust_nurbs_surface *s, const double *m)
{
    ust_vec3 *p = (ust_vec3 *)(uintptr_t)s->ctrl;
    size_t i, n = (size_t)s->count_u * (size_t)s->count_v;
    if (is_ident(m)) {
        return;
    }
    for (i = 0; i < n; i++) {
        p[i] = map_p(m, p[i]);
    }
}

/* Unit vector perpendicular to n: the principal axis least aligned with n,
 * orthogonalised (deterministic). */
static ust_vec3 perp(ust_vec3 n)
{
    ust_real ax = usti_fabs(n.x), ay = usti_fabs(n.y), az = usti_fabs(n.z);
    ust_vec3 e = ax <= ay && ax <= az ? v3(1, 0, 0) : (ay <= az ? v3(0, 1, 0) : v3(0, 0, 1));
    ust_real l2 = usti_v3_dot(n, n);
    ust_vec3 x = usti_v3_sub(e, usti_v3_scale(n, usti_v3_dot(e, n) / l2));
    return usti_v3_scale(x, UST_R(1.0) / usti_v3_len(x));
}

/* ---- Building blocks: 116 points and 123 directions ------------------------------- */

static ust_status read_point(const ust_iges *doc, uint32_t de, bool direction, ust_vec3 *p,
                             ust_diag *diag)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    usti_iges_stream st;
    double v[3], m[12];
    unsigned want = direction ? 123u : 116u;
    if (e == NULL || e->type != want) {
        ust_diag_set(diag, UST_EPARSE, "DE %u is %s %u, not an entity %u (%s)", (unsigned)de,
                     e == NULL ? "no entity" : "entity", e == NULL ? 0u : (unsigned)e->type,
                     want, ust_iges_type_name(want));
        usti_iges_at(diag, 'D', NULL, 0, de, e != NULL ? e->type : 0);
        return UST_EPARSE;
    }
    TRY(usti_iges_open(doc, e, &st, NULL, diag));
    TRY(reals(&st, direction ? "direction" : "point", 3, v, diag));
    *p = v3(v[0], v[1], v[2]);
    chain_of(doc, e, m);
    *p = direction ? map_d(m, *p) : map_p(m, *p);
    if (!fin_p(*p) || (direction && !(usti_v3_len(*p) > 0))) {
        return ent_fail(doc, e, UST_EPARSE, diag,
                        direction ? "the direction is zero or not finite"
                                  : "the point is not finite");
    }
    return UST_OK;
}

/* ---- Curves ------------------------------------------------------------------------- */

static ust_status build_126(const ust_iges *doc, const ust_iges_entity *e,
                            ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                            ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch), mo = ust_arena_save(out);
    usti_iges_raw raw;
    ust_real *kn, *w = NULL;
    ust_vec3 *p;
    size_t i, nk;
    ust_status st = usti_iges_read_bspline(doc, e, true, &raw, scratch, NULL, diag);
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return st;
    }
    nk = (size_t)raw.count_u + (size_t)raw.degree_u + 1u;
    kn = UST_NEW(out, ust_real, nk);
    p = UST_NEW(out, ust_vec3, (size_t)raw.count_u);
    if (!raw.weights_one) {
        w = UST_NEW(out, ust_real, (size_t)raw.count_u);
    }
    if (kn == NULL || p == NULL || (!raw.weights_one && w == NULL)) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return ust_arena_oom(out, diag, "iges");
    }
    for (i = 0; i < nk; i++) {
        kn[i] = (ust_real)raw.knots_u[i];
    }
    for (i = 0; i < (size_t)raw.count_u; i++) {
        p[i] = v3(raw.xyz[3 * i], raw.xyz[3 * i + 1], raw.xyz[3 * i + 2]);
        if (w != NULL) {
            w[i] = (ust_real)raw.weights[i];
        }
    }
    memset(c, 0, sizeof *c);
    c->degree = raw.degree_u;
    c->count = raw.count_u;
    c->knots = kn;
    c->weights = w;
    c->ctrl = p;
    c->t0 = (ust_real)raw.u0;
    c->t1 = (ust_real)raw.u1;
    c->planar = raw.prop[0] != 0;
    c->closed = raw.prop[1] != 0;
    c->rational = raw.prop[2] == 0;
    c->periodic = raw.prop[3] != 0;
    c->normal = v3(raw.normal[0], raw.normal[1], raw.normal[2]);
    ust_arena_restore(scratch, ms);
    return UST_OK;
}

static ust_status build_100(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, ust_nurbs_curve *c, ust_arena *out,
                            ust_diag *diag, map_acc *acc)
{
    double v[7], r, r2, a0, a1;
    TRY(reals(st, "arc parameter", 7, v, diag));
    r = (v[3] - v[1]) * (v[3] - v[1]) + (v[4] - v[2]) * (v[4] - v[2]);
    r2 = (v[5] - v[1]) * (v[5] - v[1]) + (v[6] - v[2]) * (v[6] - v[2]);
    r = (double)usti_sqrt((ust_real)r);
    r2 = (double)usti_sqrt((ust_real)r2);
    if (!(r > 0) || !(r2 > 0)) {
        return ent_fail(doc, e, UST_EPARSE, diag, "the arc's start or end is at its centre");
    }
    a0 = (double)usti_atan2((ust_real)(v[4] - v[2]), (ust_real)(v[3] - v[1]));
    a1 = (double)usti_atan2((ust_real)(v[6] - v[2]), (ust_real)(v[5] - v[1]));
    if (v[3] == v[5] && v[4] == v[6]) {
        a1 = a0 + 2 * PI_D; /* start = end: the full circle */
    }
    while (a1 <= a0 + 1e-12) {
        a1 += 2 * PI_D;
    }
    if (a1 - a0 > 2 * PI_D) {
        a1 = a0 + 2 * PI_D;
    }
    if (usti_fabs((ust_real)(r2 - r)) > (ust_real)(1e-3 * r)) {
        return ent_fail(doc, e, UST_EPARSE, diag,
                        "the arc's end is not at the start's distance from its centre");
    }
    if (ust_nurbs_make_arc(v3(v[1], v[2], v[0]), v3(0, 0, 1), v3(1, 0, 0), (ust_real)r,
                           (ust_real)a0, (ust_real)a1, c, out, diag) != UST_OK) {
        return at_entity(doc, e, UST_EPARSE, diag);
    }
    return acc_add(acc, c->t0, c->t1, UST_NURBS_PIECE_ARC, diag);
}

static ust_status build_110(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, ust_nurbs_curve *c, ust_arena *out,
                            ust_diag *diag)
{
    double v[6];
    TRY(reals(st, "line end point", 6, v, diag));
    if (ust_nurbs_make_line(v3(v[0], v[1], v[2]), v3(v[3], v[4], v[5]), 0, 1, c, out, diag) !=
        UST_OK) {
        return at_entity(doc, e, UST_EPARSE, diag);
    }
    return UST_OK;
}

static double asinh_d(double x)
{
    double ax = x < 0 ? -x : x;
    double r = (double)usti_log((ust_real)(ax + (double)usti_sqrt((ust_real)(ax * ax + 1))));
    return x < 0 ? -r : r;
}

/* Entity 104: the conic A x^2 + B xy + C y^2 + D x + E y + F = 0 at z = ZT from
 * (X1, Y1) to (X2, Y2), brought to its principal axes. */
static ust_status build_104(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, ust_nurbs_curve *c, ust_arena *out,
                            ust_diag *diag, map_acc *acc)
{
    int piece = 0;
    double v[11], A, B, C, D, E, F, th, cs, sn, A2, C2, D2, E2, x1, y1, x2, y2, scale, disc;
    int kind; /* 1 ellipse, 2 hyperbola, 3 parabola */
    ust_vec3 o, X, Z = v3(0, 0, 1);
    ust_status s;
    TRY(reals(st, "conic parameter", 11, v, diag));
    A = v[0];
    B = v[1];
    C = v[2];
    D = v[3];
    E = v[4];
    F = v[5];
    scale = (A < 0 ? -A : A) + (B < 0 ? -B : B) + (C < 0 ? -C : C);
    if (!(scale > 0)) {
        return ent_fail(doc, e, UST_EPARSE, diag, "the conic has no quadratic terms");
    }
    disc = B * B - 4 * A * C;
    kind = e->form >= 1 && e->form <= 3
               ? (int)e->form
               : (disc < -1e-12 * scale * scale ? 1 : (disc > 1e-12 * scale * scale ? 2 : 3));
    th = 0.5 * (double)usti_atan2((ust_real)B, (ust_real)(A - C));
    cs = (double)usti_cos((ust_real)th);
    sn = (double)usti_sin((ust_real)th);
    A2 = A * cs * cs + B * cs * sn + C * sn * sn;
    C2 = A * sn * sn - B * cs * sn + C * cs * cs;
    D2 = D * cs + E * sn;
    E2 = -D * sn + E * cs;
    /* Start and end in the rotated frame. */
    x1 = v[7] * cs + v[8] * sn;
    y1 = -v[7] * sn + v[8] * cs;
    x2 = v[9] * cs + v[10] * sn;
    y2 = -v[9] * sn + v[10] * cs;
    X = v3(cs, sn, 0);
    if (kind == 1 || kind == 2) {
        double x0, y0, F2, p, q, a, b, lx1, ly1, lx2, ly2;
        if (A2 == 0 || C2 == 0) {
            return ent_fail(doc, e, UST_EPARSE, diag,
                            "the conic's form says ellipse or hyperbola but it has no centre");
        }
        x0 = -D2 / (2 * A2);
        y0 = -E2 / (2 * C2);
        F2 = F + D2 * x0 / 2 + E2 * y0 / 2;
        p = -F2 / A2;
        q = -F2 / C2;
        o = v3(x0 * cs - y0 * sn, x0 * sn + y0 * cs, v[6]);
        lx1 = x1 - x0;
        ly1 = y1 - y0;
        lx2 = x2 - x0;
        ly2 = y2 - y0;
        if (kind == 1) {
            double a0, a1;
            if (!(p > 0 && q > 0)) {
                return ent_fail(doc, e, UST_EPARSE, diag,
                                "the conic's coefficients do not describe a real ellipse");
            }
            a = (double)usti_sqrt((ust_real)p);
            b = (double)usti_sqrt((ust_real)q);
            a0 = (double)usti_atan2((ust_real)(ly1 / b), (ust_real)(lx1 / a));
            a1 = (double)usti_atan2((ust_real)(ly2 / b), (ust_real)(lx2 / a));
            while (a1 <= a0 + 1e-12) {
                a1 += 2 * PI_D;
            }
            if (a1 - a0 > 2 * PI_D) {
                a1 = a0 + 2 * PI_D;
            }
            s = ust_nurbs_make_ellipse(o, Z, X, (ust_real)a, (ust_real)b, (ust_real)a0,
                                       (ust_real)a1, c, out, diag);
            piece = UST_NURBS_PIECE_ARC;
        } else {
            double s0, s1;
            if (!((p > 0 && q < 0) || (p < 0 && q > 0))) {
                return ent_fail(doc, e, UST_EPARSE, diag,
                                "the conic's coefficients do not describe a real hyperbola");
            }
            if (p < 0) {
                /* Transverse axis along the rotated y: turn the frame by 90 degrees. */
                double t;
                X = v3(-sn, cs, 0);
                t = lx1;
                lx1 = ly1;
                ly1 = -t;
                t = lx2;
                lx2 = ly2;
                ly2 = -t;
                t = p;
                p = q;
                q = t;
            }
            a = (double)usti_sqrt((ust_real)p);
            b = (double)usti_sqrt((ust_real)-q);
            if (lx1 < 0) {
                /* The other branch: turn by 180 degrees. */
                X = usti_v3_scale(X, -1);
                lx1 = -lx1;
                ly1 = -ly1;
                lx2 = -lx2;
                ly2 = -ly2;
            }
            s0 = asinh_d(ly1 / b);
            s1 = asinh_d(ly2 / b);
            if (s1 < s0) {
                Z = v3(0, 0, -1); /* y = z x x flips: s runs the other way */
                s0 = -s0;
                s1 = -s1;
            }
            if (!(s1 > s0)) {
                return ent_fail(doc, e, UST_EPARSE, diag, "the conic arc is empty");
            }
            s = ust_nurbs_make_hyperbola(o, Z, X, (ust_real)a, (ust_real)b, (ust_real)s0,
                                         (ust_real)s1, c, out, diag);
            piece = UST_NURBS_PIECE_HYPERBOLA;
        }
    } else {
        /* Parabola: the quadratic term along one rotated axis only. */
        double k, xv, yv, s0, s1;
        if ((A2 < 0 ? -A2 : A2) >= (C2 < 0 ? -C2 : C2)) {
            if (E2 == 0) {
                return ent_fail(doc, e, UST_EPARSE, diag, "the parabola is degenerate (E = 0)");
            }
            xv = -D2 / (2 * A2);
            yv = -(A2 * xv * xv + D2 * xv + F) / E2;
            k = -A2 / E2;
            s0 = x1 - xv;
            s1 = x2 - xv;
            o = v3(xv * cs - yv * sn, xv * sn + yv * cs, v[6]);
        } else {
            double yv2, xv2;
            if (D2 == 0) {
                return ent_fail(doc, e, UST_EPARSE, diag, "the parabola is degenerate (D = 0)");
            }
            yv2 = -E2 / (2 * C2);
            xv2 = -(C2 * yv2 * yv2 + E2 * yv2 + F) / D2;
            /* Axis along the rotated y; the opening along -(frame x) of the turned frame. */
            X = v3(-sn, cs, 0);
            k = C2 / D2;
            s0 = y1 - yv2;
            s1 = y2 - yv2;
            o = v3(xv2 * cs - yv2 * sn, xv2 * sn + yv2 * cs, v[6]);
        }
        if (s1 < s0) {
            X = usti_v3_scale(X, -1);
            Z = v3(0, 0, -1);
            s0 = -s0;
            s1 = -s1;
        }
        if (!(s1 > s0)) {
            return ent_fail(doc, e, UST_EPARSE, diag, "the conic arc is empty");
        }
        s = ust_nurbs_make_parabola(o, Z, X, (ust_real)k, (ust_real)s0, (ust_real)s1, c, out,
                                    diag);
    }
    if (s != UST_OK) {
        return at_entity(doc, e, UST_EPARSE, diag);
    }
    /* The arc must start and end at the points the file gives. */
    {
        ust_vec3 q0[3], q1[3];
        double tol = 1e-4 * ((double)usti_v3_len(usti_v3_sub(c->ctrl[0], c->ctrl[c->count - 1])) +
                             (double)usti_v3_len(usti_v3_sub(c->ctrl[0], c->ctrl[1])) + 1e-9);
        (void)ust_nurbs_curve_eval(c, c->t0, 0, q0);
        (void)ust_nurbs_curve_eval(c, c->t1, 0, q1);
        if (usti_fabs(q0[0].x - (ust_real)v[7]) + usti_fabs(q0[0].y - (ust_real)v[8]) >
                (ust_real)tol ||
            usti_fabs(q1[0].x - (ust_real)v[9]) + usti_fabs(q1[0].y - (ust_real)v[10]) >
                (ust_real)tol) {
            return ent_fail(doc, e, UST_EPARSE, diag,
                            "the conic arc's start or end point is not on the conic");
        }
    }
    return piece != 0 ? acc_add(acc, c->t0, c->t1, piece, diag) : UST_OK;
}

static ust_status build_106(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, ust_nurbs_curve *c, ust_arena *out,
                            ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    int32_t ip, n;
    uint32_t rem;
    double zt = 0, v[6];
    int i, per, np;
    ust_vec3 *p;
    ust_status s;
    int f = (int)e->form;
    if (!(f == 1 || f == 2 || f == 3 || f == 11 || f == 12 || f == 13 || f == 63)) {
        ust_diag_set(diag, UST_EUNSUP,
                     "form %d of entity 106 is not a curve (forms 1-3, 11-13 and 63 are read)",
                     f);
        return at_entity(doc, e, UST_EUNSUP, diag);
    }
    TRY(usti_iges_get_int(st, "IP", 1, &ip, diag));
    TRY(usti_iges_get_int(st, "N", 0, &n, diag));
    if (ip < 1 || ip > 3) {
        return ent_fail(doc, e, UST_EPARSE, diag, "the interpretation flag IP must be 1, 2 or 3");
    }
    per = ip == 1 ? 2 : (ip == 2 ? 3 : 6);
    TRY(usti_iges_count(st, &rem, diag));
    if (n < 1 || (uint64_t)n * (uint64_t)per + (ip == 1 ? 1u : 0u) > (uint64_t)rem) {
        return ent_fail(doc, e, UST_EPARSE, diag,
                        "the point count N exceeds the parameters present (or is < 1)");
    }
    if (ip == 1) {
        TRY(usti_iges_get_real(st, "ZT", 0.0, &zt, diag));
    }
    np = n + (f == 63 ? 1 : 0);
    p = UST_NEW(scratch, ust_vec3, (size_t)np + 1u);
    if (p == NULL) {
        return ust_arena_oom(scratch, diag, "iges");
    }
    for (i = 0; i < n; i++) {
        s = reals(st, "coordinate", per, v, diag);
        if (s != UST_OK) {
            ust_arena_restore(scratch, ms);
            return s;
        }
        p[i] = ip == 1 ? v3(v[0], v[1], zt) : v3(v[0], v[1], v[2]);
    }
    if (f == 63) {
        if (n > 1 && p[n - 1].x == p[0].x && p[n - 1].y == p[0].y && p[n - 1].z == p[0].z) {
            np = n;
        } else {
            p[n] = p[0];
        }
    }
    if (np < 2) {
        p[1] = p[0];
        np = 2;
    }
    s = ust_nurbs_make_polyline(p, np, NULL, c, out, diag);
    ust_arena_restore(scratch, ms);
    if (s != UST_OK) {
        return at_entity(doc, e, s == UST_ENOMEM ? s : UST_EPARSE, diag);
    }
    if (ip == 1 || f == 63) {
        c->planar = true;
        c->normal = v3(0, 0, 1);
    }
    return UST_OK;
}

/* Entity 112: N cubic segments in power form, each turned into its Bezier points. */
static ust_status build_112(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, ust_nurbs_curve *c, ust_arena *out,
                            ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out);
    int32_t ctype, h, ndim, n;
    uint32_t rem;
    ust_real *kn;
    ust_vec3 *p;
    int i, j;
    ust_status s;
    TRY(usti_iges_get_int(st, "CTYPE", 3, &ctype, diag));
    TRY(usti_iges_get_int(st, "H", 0, &h, diag));
    TRY(usti_iges_get_int(st, "NDIM", 3, &ndim, diag));
    TRY(usti_iges_get_int(st, "N", 0, &n, diag));
    TRY(usti_iges_count(st, &rem, diag));
    if (n < 1 || n > 1000000 || (uint64_t)n * 13u + 1u > (uint64_t)rem) {
        return ent_fail(doc, e, UST_EPARSE, diag,
                        "the segment count N exceeds the parameters present (or is < 1)");
    }
    kn = UST_NEW(out, ust_real, (size_t)(3 * n + 5));
    p = UST_NEW(out, ust_vec3, (size_t)(3 * n + 1));
    if (kn == NULL || p == NULL) {
        ust_arena_restore(out, mo);
        return ust_arena_oom(out, diag, "iges");
    }
    {
        double t, prev = 0;
        for (i = 0; i <= n; i++) {
            s = usti_iges_get_real(st, "breakpoint", 0.0, &t, diag);
            if (s == UST_OK && i > 0 && !(t > prev)) {
                s = ent_fail(doc, e, UST_EPARSE, diag, "the breakpoints must increase");
            }
            if (s != UST_OK) {
                ust_arena_restore(out, mo);
                return s;
            }
            if (i == 0) {
                kn[0] = kn[1] = kn[2] = kn[3] = (ust_real)t;
            } else if (i == n) {
                kn[3 * n + 1] = kn[3 * n + 2] = kn[3 * n + 3] = kn[3 * n + 4] = (ust_real)t;
            } else {
                kn[3 * i + 1] = kn[3 * i + 2] = kn[3 * i + 3] = (ust_real)t;
            }
            prev = t;
        }
    }
    for (i = 0; i < n; i++) {
        double q[12], hh = (double)(kn[3 * i + 4] - kn[3 * i + 1]), b[4][3];
        s = reals(st, "coefficient", 12, q, diag);
        if (s != UST_OK) {
            ust_arena_restore(out, mo);
            return s;
        }
        for (j = 0; j < 3; j++) {
            double A = q[4 * j], B = q[4 * j + 1], C = q[4 * j + 2], D = q[4 * j + 3];
            b[0][j] = A;
            b[1][j] = A + B * hh / 3;
            b[2][j] = A + 2 * B * hh / 3 + C * hh * hh / 3;
            b[3][j] = A + B * hh + C * hh * hh + D * hh * hh * hh;
        }
        for (j = 0; j < 3; j++) {
            p[3 * i + j] = v3(b[j][0], b[j][1], b[j][2]);
        }
        if (i == n - 1) {
            p[3 * n] = v3(b[3][0], b[3][1], b[3][2]);
        }
    }
    memset(c, 0, sizeof *c);
    c->degree = 3;
    c->count = 3 * n + 1;
    c->knots = kn;
    c->ctrl = p;
    c->t0 = kn[0];
    c->t1 = kn[3 * n + 4];
    c->planar = ndim == 2;
    c->normal = v3(0, 0, ndim == 2 ? 1 : 0);
    for (i = 0; i < c->count; i++) {
        if (!fin_p(p[i])) {
            ust_arena_restore(out, mo);
            return ent_fail(doc, e, UST_ERANGE, diag, "a Bezier point overflows");
        }
    }
    (void)ctype;
    (void)h;
    return UST_OK;
}

static ust_status build_curve(const ust_iges *doc, uint32_t de, int depth,
                              ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                              ust_diag *diag, map_acc *acc);
static ust_status build_curve_x(const ust_iges *doc, uint32_t de, int depth, bool skip_chain,
                                ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                                ust_diag *diag, map_acc *acc);

/* The largest extent of a curve's control net (a length scale for tolerances). */
static ust_real ctrl_extent(const ust_nurbs_curve *c)
{
    ust_vec3 lo, hi;
    ust_nurbs_curve_ctrl_bbox(c, &lo, &hi);
    return usti_v3_len(usti_v3_sub(hi, lo));
}

static ust_status build_102(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, int depth, ust_nurbs_curve *c,
                            ust_arena *out, ust_arena *scratch, ust_diag *diag, map_acc *acc)
{
    uint32_t first = acc != NULL ? acc->n : 0, k;
    ust_real T = 0;
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    int32_t n;
    uint32_t rem, i;
    ust_nurbs_curve *parts;
    ust_real ext = 0, tol, gap;
    ust_status s = UST_OK;
    int np = 0;
    TRY(usti_iges_get_int(st, "N", 0, &n, diag));
    TRY(usti_iges_count(st, &rem, diag));
    if (n < 1 || (uint32_t)n > rem) {
        return ent_fail(doc, e, UST_EPARSE, diag,
                        "the curve count N exceeds the parameters present (or is < 1)");
    }
    parts = UST_NEW(scratch, ust_nurbs_curve, (size_t)n);
    if (parts == NULL) {
        return ust_arena_oom(scratch, diag, "iges");
    }
    for (i = 0; i < (uint32_t)n && s == UST_OK; i++) {
        uint32_t cde;
        s = usti_iges_get_ptr(doc, st, "curve", false, &cde, diag);
        if (s == UST_OK && usti_iges_entity(doc, cde)->type == 116) {
            continue; /* a point marking a connection (IGES 4.4 allows it) */
        }
        if (s == UST_OK) {
            /* The parts are temporaries in `out` (compacted by the getter). */
            s = build_curve(doc, cde, depth + 1, &parts[np], out, scratch, diag, acc);
        }
        if (s == UST_OK) {
            /* The parts' parameters continue (as ust_nurbs_make_compose joins them). */
            ust_real shift;
            if (np == 0) {
                T = parts[0].t0;
            }
            shift = T - parts[np].t0;
            for (k = first; acc != NULL && k < acc->n; k++) {
                acc->p[k].n0 += shift;
                acc->p[k].n1 += shift;
            }
            first = acc != NULL ? acc->n : 0;
            T += parts[np].t1 - parts[np].t0;
            ext = usti_max(ext, ctrl_extent(&parts[np]));
            np++;
        }
    }
    if (s == UST_OK && np == 0) {
        s = ent_fail(doc, e, UST_EPARSE, diag, "the composite curve has no curve");
    }
    if (s != UST_OK) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return s;
    }
    tol = (ust_real)(10.0 * doc->global.min_resolution);
    tol = usti_max(tol, ext * UST_R(1e-3));
    if (!(tol > 0)) {
        tol = UST_R(1e-9);
    }
    s = ust_nurbs_make_compose(parts, np, tol, c, &gap, out, scratch, diag);
    ust_arena_restore(scratch, ms);
    if (s != UST_OK) {
        return at_entity(doc, e, s == UST_ENOMEM ? s : UST_EPARSE, diag);
    }
    return UST_OK;
}

/* ---- Approximations: 130 offset curves, 140 offset surfaces ------------------------- */

/* Most points of an approximated offset curve. */
#define APPROX_MAX 1025

/* Most samples per direction of an approximated offset surface (bilinear grid). */
#define OFFSET_GRID_MAX 65

/* Relative tolerance of the approximations, against the base's size: offset curves,
 * offset surfaces. */
#define APPROX_REL 1e-4
#define APPROX_REL_SURFACE 1e-3

static ust_status build_130(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, int depth, ust_nurbs_curve *c,
                            ust_arena *out, ust_arena *scratch, ust_diag *diag, map_acc *acc)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    uint32_t bde, fde;
    int32_t flag, ndim, dstind;
    double td1, tt1, td2, tt2, vv[3], tt3, tt4;
    ust_nurbs_curve base;
    ust_vec3 V, *p = NULL;
    ust_real tol, a, b;
    int n = 16, i;
    ust_status s;
    TRY(usti_iges_get_ptr(doc, st, "BDE", false, &bde, diag));
    TRY(usti_iges_get_int(st, "FLAG", 1, &flag, diag));
    TRY(usti_iges_get_ptr(doc, st, "FDE", true, &fde, diag));
    TRY(usti_iges_get_int(st, "NDIM", 0, &ndim, diag));
    TRY(usti_iges_get_int(st, "DSTIND", 0, &dstind, diag));
    TRY(usti_iges_get_real(st, "TD1", 0.0, &td1, diag));
    TRY(usti_iges_get_real(st, "TT1", 0.0, &tt1, diag));
    TRY(usti_iges_get_real(st, "TD2", 0.0, &td2, diag));
    TRY(usti_iges_get_real(st, "TT2", 0.0, &tt2, diag));
    TRY(reals(st, "VX", 3, vv, diag));
    TRY(usti_iges_get_real(st, "TT3", 0.0, &tt3, diag));
    TRY(usti_iges_get_real(st, "TT4", 0.0, &tt4, diag));
    if (flag != 1 && flag != 2) {
        return ent_fail(doc, e, UST_EUNSUP, diag,
                        "only offset distances FLAG 1 (constant) and 2 (linear) are read");
    }
    V = v3(vv[0], vv[1], vv[2]);
    if (!(usti_v3_len(V) > 0)) {
        return ent_fail(doc, e, UST_EPARSE, diag, "the offset plane normal is zero");
    }
    TRY(build_curve(doc, bde, depth + 1, &base, out, scratch, diag, acc));
    a = (ust_real)tt3;
    b = (ust_real)tt4;
    if (!(a < b)) {
        a = base.t0;
        b = base.t1;
    }
    a = usti_max(a, base.t0);
    b = usti_min(b, base.t1);
    if (!(a < b)) {
        ust_arena_restore(out, mo);
        return ent_fail(doc, e, UST_EPARSE, diag, "the offset's parameter range is empty");
    }
    tol = ctrl_extent(&base) * (ust_real)APPROX_REL + usti_fabs((ust_real)td1) * UST_R(1e-6);
    for (;;) {
        ust_real worst = 0;
        ust_arena_restore(scratch, ms);
        p = UST_NEW(scratch, ust_vec3, (size_t)(2 * n + 1));
        if (p == NULL) {
            ust_arena_restore(out, mo);
            return ust_arena_oom(scratch, diag, "iges");
        }
        for (i = 0; i <= 2 * n; i++) {
            ust_real t = a + (b - a) * (ust_real)i / (ust_real)(2 * n);
            ust_vec3 d[3], nn;
            ust_real dist, l;
            (void)ust_nurbs_curve_eval(&base, t, 1, d);
            nn = usti_v3_cross(d[1], V);
            l = usti_v3_len(nn);
            if (!(l > 0)) {
                ust_arena_restore(scratch, ms);
                ust_arena_restore(out, mo);
                return ent_fail(doc, e, UST_EDEGEN, diag,
                                "the base curve's tangent vanishes or is parallel to the "
                                "offset normal: no offset direction");
            }
            dist = flag == 1 ? (ust_real)td1
                             : (ust_real)(td1 + (td2 - td1) * ((double)t - tt1) /
                                                    (tt2 != tt1 ? tt2 - tt1 : 1.0));
            p[i] = usti_v3_add(d[0], usti_v3_scale(nn, dist / l));
        }
        for (i = 1; i < 2 * n; i += 2) {
            ust_vec3 m = usti_v3_scale(usti_v3_add(p[i - 1], p[i + 1]), UST_R(0.5));
            worst = usti_max(worst, usti_v3_len(usti_v3_sub(m, p[i])));
        }
        if (worst <= tol) {
            break;
        }
        if (2 * n + 1 >= APPROX_MAX) {
            ust_arena_restore(scratch, ms);
            ust_arena_restore(out, mo);
            ust_diag_set(diag, UST_ENOCONV,
                         "the offset curve needs more than %d points for a deviation of %g",
                         APPROX_MAX, (double)tol);
            return at_entity(doc, e, UST_ENOCONV, diag);
        }
        n *= 2;
    }
    {
        /* Keep the odd samples too: 2n + 1 points, parameters those of the base. */
        ust_real *t = UST_NEW(scratch, ust_real, (size_t)(2 * n + 1));
        if (t == NULL) {
            ust_arena_restore(scratch, ms);
            ust_arena_restore(out, mo);
            return ust_arena_oom(scratch, diag, "iges");
        }
        for (i = 0; i <= 2 * n; i++) {
            t[i] = i == 2 * n ? b : a + (b - a) * (ust_real)i / (ust_real)(2 * n);
        }
        /* The base is abandoned in `out` below the result (compacted by the getter). */
        s = ust_nurbs_make_polyline(p, 2 * n + 1, t, c, out, diag);
    }
    ust_arena_restore(scratch, ms);
    if (s != UST_OK) {
        ust_arena_restore(out, mo);
        return at_entity(doc, e, s == UST_ENOMEM ? s : UST_EPARSE, diag);
    }
    (void)fde;
    (void)ndim;
    (void)dstind;
    return UST_OK;
}

static ust_status build_curve(const ust_iges *doc, uint32_t de, int depth,
                              ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                              ust_diag *diag, map_acc *acc)
{
    return build_curve_x(doc, de, depth, false, c, out, scratch, diag, acc);
}

static ust_status build_curve_x(const ust_iges *doc, uint32_t de, int depth, bool skip_chain,
                                ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                                ust_diag *diag, map_acc *acc)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    usti_iges_stream st;
    ust_nurbs_curve r;
    double m[12];
    ust_status s;
    if (e == NULL) {
        ust_diag_set(diag, UST_EPARSE, "DE %u is not a directory entry", (unsigned)de);
        usti_iges_at(diag, 'D', NULL, 0, de, 0);
        return UST_EPARSE;
    }
    if (depth > DEPTH_MAX) {
        return ent_fail(doc, e, UST_ELIMIT, diag, "curves nest too deeply (a cycle?)");
    }
    TRY(usti_iges_chain_check(doc, e, diag));
    if (e->type == 126) {
        s = build_126(doc, e, &r, out, scratch, diag);
    } else {
        s = usti_iges_open(doc, e, &st, NULL, diag);
        if (s != UST_OK) {
            return s;
        }
        switch (e->type) {
        case 100:
            s = build_100(doc, e, &st, &r, out, diag, acc);
            break;
        case 102:
            s = build_102(doc, e, &st, depth, &r, out, scratch, diag, acc);
            break;
        case 104:
            s = build_104(doc, e, &st, &r, out, diag, acc);
            break;
        case 106:
            s = build_106(doc, e, &st, &r, out, scratch, diag);
            break;
        case 110:
            s = build_110(doc, e, &st, &r, out, diag);
            break;
        case 112:
            s = build_112(doc, e, &st, &r, out, diag);
            break;
        case 130:
            s = build_130(doc, e, &st, depth, &r, out, scratch, diag, acc);
            break;
        default:
            ust_diag_set(diag, UST_EUNSUP, "entity %u (%s) is not a curve this reader converts",
                         (unsigned)e->type, ust_iges_type_name(e->type));
            return at_entity(doc, e, UST_EUNSUP, diag);
        }
    }
    if (s != UST_OK) {
        return s;
    }
    if (!skip_chain) {
        chain_of(doc, e, m);
        curve_map(&r, m);
    }
    {
        int i;
        for (i = 0; i < r.count; i++) {
            if (!fin_p(r.ctrl[i])) {
                return ent_fail(doc, e, UST_ERANGE, diag,
                                "a control point is beyond the range of ust_real once "
                                "transformed");
            }
        }
    }
    *c = r;
    return UST_OK;
}

/* ---- Surfaces ----------------------------------------------------------------------- */

/* What a surface builder reports besides the NURBS. */
typedef struct geo_info {
    ust_face_kind kind;
    bool unbounded;
    map_acc *mu, *mv; /* the parameter maps being recorded, or NULL */
} geo_info;

static ust_status build_surface(const ust_iges *doc, uint32_t de, int depth, bool skip_chain,
                                const ust_vec3 *box, ust_nurbs_surface *s, geo_info *gi,
                                ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* The default box of unbounded surfaces: the cube of Global 20 (1000 when absent). */
static void default_box(const ust_iges *doc, ust_vec3 b[2])
{
    double m = doc->global.max_coordinate > 0 ? doc->global.max_coordinate : 1000.0;
    b[0] = v3(-m, -m, -m);
    b[1] = v3(m, m, m);
}

/* The range of (corner - o) . z over the box's corners. */
static void box_range(const ust_vec3 *box, ust_vec3 o, ust_vec3 z, ust_real *lo, ust_real *hi)
{
    int k;
    for (k = 0; k < 8; k++) {
        ust_vec3 c = v3((double)((k & 1) ? box[1].x : box[0].x), (double)((k & 2) ? box[1].y : box[0].y),
                        (double)((k & 4) ? box[1].z : box[0].z));
        ust_real t = usti_v3_dot(usti_v3_sub(c, o), z);
        if (k == 0 || t < *lo) {
            *lo = t;
        }
        if (k == 0 || t > *hi) {
            *hi = t;
        }
    }
    if (!(*hi > *lo)) {
        *hi = *lo + 1;
    }
}

static ust_status build_108(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, int depth, const ust_vec3 *box,
                            ust_nurbs_surface *s, geo_info *gi, ust_arena *out,
                            ust_arena *scratch, ust_diag *diag)
{
    double v[4];
    uint32_t ptr;
    ust_vec3 n, o, x, b[2];
    ust_real l;
    TRY(reals(st, "plane coefficient", 4, v, diag));
    TRY(usti_iges_get_ptr(doc, st, "PTR", true, &ptr, diag));
    n = v3(v[0], v[1], v[2]);
    l = usti_v3_len(n);
    if (!(l > 0)) {
        return ent_fail(doc, e, UST_EPARSE, diag, "the plane's normal (A, B, C) is zero");
    }
    o = usti_v3_scale(n, (ust_real)v[3] / (l * l));
    x = perp(n);
    gi->kind = UST_FACE_PLANE;
    if (ptr != 0 && e->form != 0) {
        ust_arena_mark mo = ust_arena_save(out);
        ust_nurbs_curve c;
        ust_vec3 lo, hi;
        ust_real pad;
        TRY(build_curve(doc, ptr, depth + 1, &c, out, scratch, diag, NULL));
        ust_nurbs_curve_ctrl_bbox(&c, &lo, &hi);
        ust_arena_restore(out, mo);
        pad = usti_v3_len(usti_v3_sub(hi, lo)) * UST_R(1e-3);
        b[0] = lo;
        b[1] = hi;
        if (ust_nurbs_make_plane_cover(o, n, x, b[0], b[1], pad, s, out, diag) != UST_OK) {
            return at_entity(doc, e, UST_EPARSE, diag);
        }
        return UST_OK;
    }
    gi->unbounded = true;
    if (box == NULL) {
        default_box(doc, b);
        box = b;
    }
    if (ust_nurbs_make_plane_cover(o, n, x, box[0], box[1], 0, s, out, diag) != UST_OK) {
        return at_entity(doc, e, UST_EPARSE, diag);
    }
    return UST_OK;
}

/* Entity 114: bicubic patches in power form, turned into Bezier patches. */
static ust_status build_114(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, ust_nurbs_surface *s, geo_info *gi,
                            ust_arena *out, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out);
    int32_t ctype, ptype, M, N;
    uint32_t rem;
    ust_real *ku, *kv;
    ust_vec3 *p;
    int i, j, a, b, cu, cv;
    ust_status r;
    static const double binom[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
    TRY(usti_iges_get_int(st, "CTYPE", 3, &ctype, diag));
    TRY(usti_iges_get_int(st, "PTYPE", 0, &ptype, diag));
    TRY(usti_iges_get_int(st, "M", 0, &M, diag));
    TRY(usti_iges_get_int(st, "N", 0, &N, diag));
    TRY(usti_iges_count(st, &rem, diag));
    if (M < 1 || N < 1 || M > 10000 || N > 10000 ||
        (uint64_t)(M + 1) + (uint64_t)(N + 1) +
                48u * ((uint64_t)(M - 1) * (uint64_t)(N + 1) + (uint64_t)N) >
            (uint64_t)rem) {
        return ent_fail(doc, e, UST_EPARSE, diag,
                        "the patch counts M x N exceed the parameters present (or are < 1)");
    }
    cu = 3 * M + 1;
    cv = 3 * N + 1;
    ku = UST_NEW(out, ust_real, (size_t)cu + 4u);
    kv = UST_NEW(out, ust_real, (size_t)cv + 4u);
    p = UST_NEW(out, ust_vec3, (size_t)cu * (size_t)cv);
    if (ku == NULL || kv == NULL || p == NULL) {
        ust_arena_restore(out, mo);
        return ust_arena_oom(out, diag, "iges");
    }
    for (a = 0; a < 2; a++) {
        int cnt = a == 0 ? M : N;
        ust_real *kn = a == 0 ? ku : kv;
        double t, prev = 0;
        for (i = 0; i <= cnt; i++) {
            r = usti_iges_get_real(st, "breakpoint", 0.0, &t, diag);
            if (r == UST_OK && i > 0 && !(t > prev)) {
                r = ent_fail(doc, e, UST_EPARSE, diag, "the breakpoints must increase");
            }
            if (r != UST_OK) {
                ust_arena_restore(out, mo);
                return r;
            }
            if (i == 0) {
                kn[0] = kn[1] = kn[2] = kn[3] = (ust_real)t;
            } else if (i == cnt) {
                kn[3 * cnt + 1] = kn[3 * cnt + 2] = kn[3 * cnt + 3] = kn[3 * cnt + 4] =
                    (ust_real)t;
            } else {
                kn[3 * i + 1] = kn[3 * i + 2] = kn[3 * i + 3] = (ust_real)t;
            }
            prev = t;
        }
    }
    /* Patches (i, j), i over u (0..M, the last a terminal one), j over v (0..N). */
    for (i = 0; i < M; i++) {
        double hu = (double)(ku[3 * i + 4] - ku[3 * i + 1]);
        for (j = 0; j <= N; j++) {
            double q[48];
            double hv = j < N ? (double)(kv[3 * j + 4] - kv[3 * j + 1]) : 0;
            r = reals(st, "coefficient", 48, q, diag);
            if (r != UST_OK) {
                ust_arena_restore(out, mo);
                return r;
            }
            if (j == N) {
                continue; /* the terminal patch of the column */
            }
            /* Bezier point (m, k): sum over s^a t^b of coef h^a g^b C(m,a)/C(3,a)
             * C(k,b)/C(3,b). */
            for (b = 0; b <= 3; b++) {
                int m;
                for (m = 0; m <= 3; m++) {
                    double xyz[3] = {0, 0, 0};
                    int d, aa, bb;
                    for (d = 0; d < 3; d++) {
                        for (bb = 0; bb <= b; bb++) {
                            for (aa = 0; aa <= m; aa++) {
                                double coef = q[16 * d + 4 * bb + aa], f = 1;
                                int z;
                                for (z = 0; z < aa; z++) {
                                    f *= hu;
                                }
                                for (z = 0; z < bb; z++) {
                                    f *= hv;
                                }
                                xyz[d] += coef * f * binom[m][aa] / binom[3][aa] *
                                          binom[b][bb] / binom[3][bb];
                            }
                        }
                    }
                    p[(size_t)(3 * i + m) + (size_t)(3 * j + b) * (size_t)cu] =
                        v3(xyz[0], xyz[1], xyz[2]);
                }
            }
        }
    }
    memset(s, 0, sizeof *s);
    s->degree_u = 3;
    s->degree_v = 3;
    s->count_u = cu;
    s->count_v = cv;
    s->knots_u = ku;
    s->knots_v = kv;
    s->ctrl = p;
    s->u0 = ku[0];
    s->u1 = ku[cu + 3];
    s->v0 = kv[0];
    s->v1 = kv[cv + 3];
    gi->kind = UST_FACE_SPLINE;
    (void)ctype;
    (void)ptype;
    return UST_OK;
}

/* A surface from a surface's control points: checks finiteness (after transforms). */
static ust_status surface_finite(const ust_iges *doc, const ust_iges_entity *e,
                                 const ust_nurbs_surface *s, ust_diag *diag)
{
    size_t i, n = (size_t)s->count_u * (size_t)s->count_v;
    for (i = 0; i < n; i++) {
        if (!fin_p(s->ctrl[i])) {
            return ent_fail(doc, e, UST_ERANGE, diag,
                            "a control point is beyond the range of ust_real");
        }
    }
    return UST_OK;
}

static ust_status build_128(const ust_iges *doc, const ust_iges_entity *e,
                            ust_nurbs_surface *s, geo_info *gi, ust_arena *out,
                            ust_arena *scratch, ust_diag *diag)
{
    /* The public getter's conversion without units and transforms (applied by the
     * caller). */
    ust_status st = usti_iges_nurbs_128(doc, e, usti_iges_identity, 1.0, s, out, scratch, diag);
    gi->kind = UST_FACE_NURBS;
    return st; /* fresh arrays in `out`: the caller's transform may write into them */
}

/* Entity 140: S(u, v) + d n(u, v) sampled on a grid refined until the bilinear cells
 * follow it within APPROX_REL_SURFACE of the base's size. */
static ust_status build_140(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, int depth, ust_nurbs_surface *s,
                            geo_info *gi, ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    double nd[3], d;
    uint32_t sde;
    ust_nurbs_surface base;
    geo_info bi;
    ust_vec3 lo, hi, N0;
    ust_real tol, sign = 1;
    ust_status r;
    TRY(reals(st, "NDIR", 3, nd, diag));
    TRY(usti_iges_get_real(st, "D", 0.0, &d, diag));
    TRY(usti_iges_get_ptr(doc, st, "surface", false, &sde, diag));
    memset(&bi, 0, sizeof bi);
    bi.mu = gi->mu;
    bi.mv = gi->mv;
    TRY(build_surface(doc, sde, depth + 1, false, NULL, &base, &bi, out, scratch, diag));
    r = ust_nurbs_validate(&base, diag);
    if (r != UST_OK) {
        ust_arena_restore(out, mo);
        return at_entity(doc, e, UST_EPARSE, diag);
    }
    ust_nurbs_ctrl_bbox(&base, &lo, &hi);
    tol = usti_v3_len(usti_v3_sub(hi, lo)) * (ust_real)APPROX_REL_SURFACE;
    if (ust_nurbs_normal(&base, (base.u0 + base.u1) / 2, (base.v0 + base.v1) / 2, &N0) ==
            UST_OK &&
        usti_v3_dot(N0, v3(nd[0], nd[1], nd[2])) < 0) {
        sign = -1;
    }
    r = ust_nurbs_make_offset(&base, sign * (ust_real)d, tol, OFFSET_GRID_MAX, false, s, NULL,
                              out, scratch, diag);
    if (r != UST_OK) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return at_entity(doc, e, r, diag);
    }
    ust_arena_restore(scratch, ms);
    gi->kind = UST_FACE_OFFSET;
    return UST_OK;
}

/* Entities 190-198: LOCATION (116), directions (123), radii. */
static ust_status build_19x(const ust_iges *doc, const ust_iges_entity *e,
                            usti_iges_stream *st, const ust_vec3 *box, ust_nurbs_surface *s,
                            geo_info *gi, ust_arena *out, ust_diag *diag)
{
    uint32_t loc, ax = 0, ref = 0;
    double r1 = 0, r2 = 0;
    ust_vec3 o, z = v3(0, 0, 1), x, b[2];
    bool param = e->form == 1;
    ust_status r;
    const ust_real twopi = 2 * UST_PI;
    TRY(usti_iges_get_ptr(doc, st, "LOCATION", false, &loc, diag));
    if (e->type == 196) {
        TRY(usti_iges_get_real(st, "RADIUS", 0.0, &r1, diag));
        if (param) {
            TRY(usti_iges_get_ptr(doc, st, "AXIS", false, &ax, diag));
            TRY(usti_iges_get_ptr(doc, st, "REFDIR", false, &ref, diag));
        }
    } else {
        TRY(usti_iges_get_ptr(doc, st, e->type == 190 ? "NORMAL" : "AXIS", false, &ax, diag));
        if (e->type == 192 || e->type == 194 || e->type == 198) {
            TRY(usti_iges_get_real(st, e->type == 198 ? "MAJRAD" : "RADIUS", 0.0, &r1, diag));
        }
        if (e->type == 194 || e->type == 198) {
            TRY(usti_iges_get_real(st, e->type == 198 ? "MINRAD" : "ANGLE", 0.0, &r2, diag));
        }
        if (param) {
            TRY(usti_iges_get_ptr(doc, st, "REFDIR", false, &ref, diag));
        }
    }
    TRY(read_point(doc, loc, false, &o, diag));
    if (ax != 0) {
        TRY(read_point(doc, ax, true, &z, diag));
    }
    z = usti_v3_scale(z, UST_R(1.0) / usti_v3_len(z));
    if (ref != 0) {
        TRY(read_point(doc, ref, true, &x, diag));
        x = usti_v3_sub(x, usti_v3_scale(z, usti_v3_dot(x, z)));
        if (!(usti_v3_len(x) > UST_R(1e-6))) {
            return ent_fail(doc, e, UST_EPARSE, diag, "REFDIR is parallel to the axis");
        }
    } else {
        x = perp(z);
    }
    if (box == NULL) {
        default_box(doc, b);
        box = b;
    }
    switch (e->type) {
    case 190:
        gi->kind = UST_FACE_PLANE;
        gi->unbounded = true;
        r = ust_nurbs_make_plane_cover(o, z, x, box[0], box[1], 0, s, out, diag);
        break;
    case 192:
    case 194: {
        ust_real lo = 0, hi = 0;
        gi->kind = e->type == 192 ? UST_FACE_CYLINDER : UST_FACE_CONE;
        gi->unbounded = true;
        box_range(box, o, z, &lo, &hi);
        if (e->type == 194) {
            if (!(r2 > 0 && r2 < 90)) {
                return ent_fail(doc, e, UST_EPARSE, diag,
                                "the cone's semi-angle must lie between 0 and 90 degrees");
            }
            r = ust_nurbs_make_cone(o, z, x, (ust_real)r1, (ust_real)(r2 * PI_D / 180.0), 0, twopi,
                                    lo, hi, s, out, diag);
        } else {
            r = ust_nurbs_make_cylinder(o, z, x, (ust_real)r1, 0, twopi, lo, hi, s, out, diag);
        }
        break;
    }
    case 196:
        gi->kind = UST_FACE_SPHERE;
        r = ust_nurbs_make_sphere(o, z, x, (ust_real)r1, 0, twopi, -UST_PI / 2, UST_PI / 2, s, out,
                                  diag);
        break;
    default:
        gi->kind = UST_FACE_TORUS;
        r = ust_nurbs_make_torus(o, z, x, (ust_real)r1, (ust_real)r2, 0, twopi, 0, twopi, s, out,
                                 diag);
        break;
    }
    if (r != UST_OK) {
        return at_entity(doc, e, r == UST_ENOMEM ? r : UST_EPARSE, diag);
    }
    if (e->type != 190) {
        TRY(acc_add(gi->mu, s->u0, s->u1, UST_NURBS_PIECE_ARC, diag));
    }
    if (e->type == 196 || e->type == 198) {
        TRY(acc_add(gi->mv, s->v0, s->v1, UST_NURBS_PIECE_ARC, diag));
    }
    return UST_OK;
}

static ust_status build_surface(const ust_iges *doc, uint32_t de, int depth, bool skip_chain,
                                const ust_vec3 *box, ust_nurbs_surface *s, geo_info *gi,
                                ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    ust_arena_mark mo = ust_arena_save(out);
    usti_iges_stream st;
    ust_nurbs_surface r;
    double m[12];
    ust_status rs = UST_OK;
    if (e == NULL) {
        ust_diag_set(diag, UST_EPARSE, "DE %u is not a directory entry", (unsigned)de);
        usti_iges_at(diag, 'D', NULL, 0, de, 0);
        return UST_EPARSE;
    }
    if (depth > DEPTH_MAX) {
        return ent_fail(doc, e, UST_ELIMIT, diag, "surfaces nest too deeply (a cycle?)");
    }
    TRY(usti_iges_chain_check(doc, e, diag));
    {
        map_acc *mu = gi->mu, *mv = gi->mv;
        memset(gi, 0, sizeof *gi);
        gi->mu = mu;
        gi->mv = mv;
    }
    if (e->type == 128) {
        rs = build_128(doc, e, &r, gi, out, scratch, diag);
    } else {
        TRY(usti_iges_open(doc, e, &st, NULL, diag));
        switch (e->type) {
        case 108:
            rs = build_108(doc, e, &st, depth, box, &r, gi, out, scratch, diag);
            break;
        case 114:
            rs = build_114(doc, e, &st, &r, gi, out, diag);
            break;
        case 118: {
            uint32_t d1, d2;
            int32_t dir, dev;
            ust_nurbs_curve c1, c2;
            TRY(usti_iges_get_ptr(doc, &st, "DE1", false, &d1, diag));
            TRY(usti_iges_get_ptr(doc, &st, "DE2", false, &d2, diag));
            TRY(usti_iges_get_int(&st, "DIRFLG", 0, &dir, diag));
            TRY(usti_iges_get_int(&st, "DEVFLG", 0, &dev, diag));
            rs = build_curve(doc, d1, depth + 1, &c1, out, scratch, diag, gi->mu);
            if (rs == UST_OK) {
                rs = build_curve(doc, d2, depth + 1, &c2, out, scratch, diag, NULL);
            }
            if (rs == UST_OK && gi->mu != NULL) {
                /* u in [0, 1] along the first curve's parameter. */
                ust_real len = c1.t1 - c1.t0;
                gi->mu->pre0 = c1.t0;
                gi->mu->pre1 = len;
                gi->mu->post0 = -c1.t0 / len;
                gi->mu->post1 = UST_R(1.0) / len;
            }
            if (rs == UST_OK) {
                rs = ust_nurbs_make_ruled(&c1, &c2, dir == 1, &r, out, scratch, diag);
                if (rs != UST_OK) {
                    rs = at_entity(doc, e, rs == UST_ENOMEM ? rs : UST_EPARSE, diag);
                }
            }
            gi->kind = UST_FACE_RULED;
            (void)dev;
            break;
        }
        case 120: {
            uint32_t ld, cd;
            double sa, ta;
            ust_nurbs_curve axis, gen;
            ust_vec3 a0[3], a1[3];
            TRY(usti_iges_get_ptr(doc, &st, "L", false, &ld, diag));
            TRY(usti_iges_get_ptr(doc, &st, "C", false, &cd, diag));
            TRY(usti_iges_get_real(&st, "SA", 0.0, &sa, diag));
            TRY(usti_iges_get_real(&st, "TA", 0.0, &ta, diag));
            if (usti_iges_entity(doc, ld)->type != 110) {
                return ent_fail(doc, e, UST_EPARSE, diag, "the axis L is not an entity 110 line");
            }
            if (!(ta > sa) || ta - sa > 2 * PI_D * (1 + 1e-6)) {
                return ent_fail(doc, e, UST_EPARSE, diag,
                                "the angles SA < TA must span at most a full turn");
            }
            if (ta - sa > 2 * PI_D) {
                ta = sa + 2 * PI_D;
            }
            rs = build_curve(doc, ld, depth + 1, &axis, out, scratch, diag, NULL);
            if (rs == UST_OK) {
                rs = build_curve(doc, cd, depth + 1, &gen, out, scratch, diag, gi->mu);
            }
            if (rs == UST_OK) {
                (void)ust_nurbs_curve_eval(&axis, axis.t0, 0, a0);
                (void)ust_nurbs_curve_eval(&axis, axis.t1, 0, a1);
                rs = ust_nurbs_make_revolve(&gen, a0[0], usti_v3_sub(a1[0], a0[0]),
                                            (ust_real)sa, (ust_real)ta, &r, out, diag);
                if (rs != UST_OK) {
                    rs = at_entity(doc, e, rs == UST_ENOMEM ? rs : UST_EPARSE, diag);
                } else {
                    rs = acc_add(gi->mv, r.v0, r.v1, UST_NURBS_PIECE_ARC, diag);
                }
            }
            gi->kind = UST_FACE_REVOLUTION;
            break;
        }
        case 122: {
            uint32_t dd;
            double l[3];
            ust_nurbs_curve dir;
            ust_vec3 c0[3];
            TRY(usti_iges_get_ptr(doc, &st, "DE", false, &dd, diag));
            TRY(reals(&st, "generatrix end", 3, l, diag));
            rs = build_curve(doc, dd, depth + 1, &dir, out, scratch, diag, gi->mu);
            if (rs == UST_OK) {
                (void)ust_nurbs_curve_eval(&dir, dir.t0, 0, c0);
                rs = ust_nurbs_make_extrude(&dir, usti_v3_sub(v3(l[0], l[1], l[2]), c0[0]), 0, 1,
                                            &r, out, diag);
                if (rs != UST_OK) {
                    rs = at_entity(doc, e, rs == UST_ENOMEM ? rs : UST_EPARSE, diag);
                }
            }
            gi->kind = UST_FACE_TABULATED;
            break;
        }
        case 140:
            rs = build_140(doc, e, &st, depth, &r, gi, out, scratch, diag);
            break;
        case 190:
        case 192:
        case 194:
        case 196:
        case 198:
            rs = build_19x(doc, e, &st, box, &r, gi, out, diag);
            break;
        default:
            ust_diag_set(diag, UST_EUNSUP,
                         "entity %u (%s) is not a surface this reader converts",
                         (unsigned)e->type, ust_iges_type_name(e->type));
            return at_entity(doc, e, UST_EUNSUP, diag);
        }
    }
    if (rs != UST_OK) {
        ust_arena_restore(out, mo);
        return rs;
    }
    if (!skip_chain) {
        chain_of(doc, e, m);
        surface_map(&r, m);
    }
    rs = surface_finite(doc, e, &r, diag);
    if (rs != UST_OK) {
        ust_arena_restore(out, mo);
        return rs;
    }
    *s = r;
    return UST_OK;
}

/* ---- Compaction and units ---------------------------------------------------------- */

bool usti_iges_geom_surface_type(unsigned t)
{
    return t == 108 || t == 114 || t == 118 || t == 120 || t == 122 || t == 140 ||
           (t >= 190 && t <= 198 && t % 2 == 0);
}

bool usti_iges_geom_curve_type(unsigned t)
{
    return t == 100 || t == 102 || t == 104 || t == 106 || t == 110 || t == 112 || t == 130;
}

ust_status usti_iges_geom_surface(const ust_iges *doc, uint32_t de, unsigned flags,
                                  const ust_vec3 *box, ust_nurbs_surface *s,
                                  ust_face_kind *kind, bool *unbounded, ust_arena *out,
                                  ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    double scale = (flags & UST_IGES_FILE_UNITS) ? 1.0 : doc->global.mm_per_unit;
    ust_vec3 fb[2];
    ust_nurbs_surface a, t, r;
    geo_info gi;
    ust_status st;
    memset(&gi, 0, sizeof gi);
    if (box != NULL && scale != 1.0) {
        /* The box is in mm; the builders work in file units. */
        fb[0] = usti_v3_scale(box[0], (ust_real)(1.0 / scale));
        fb[1] = usti_v3_scale(box[1], (ust_real)(1.0 / scale));
        box = fb;
    }
    st = build_surface(doc, de, 0, (flags & UST_IGES_NO_TRANSFORM) != 0, box, &a, &gi, out,
                       scratch, diag);
    if (st == UST_OK && (flags & USTI_IGES_NO_COMPACT)) {
        /* The parse's check: the surface as built, temporaries and all, in `out`. */
        if (ust_nurbs_validate(&a, diag) != UST_OK) {
            ust_arena_restore(out, mo);
            st = at_entity(doc, usti_iges_entity(doc, de), UST_EPARSE, diag);
            if (diag != NULL) {
                diag->code = UST_EPARSE;
            }
            return st;
        }
        if (kind != NULL) {
            *kind = gi.kind;
        }
        if (unbounded != NULL) {
            *unbounded = gi.unbounded;
        }
        *s = a;
        return UST_OK;
    }
    if (st == UST_OK && ust_nurbs_validate(&a, diag) != UST_OK) {
        st = at_entity(doc, usti_iges_entity(doc, de), UST_EPARSE, diag);
        if (diag != NULL) {
            diag->code = UST_EPARSE;
        }
    }
    if (st == UST_OK) {
        st = ust_nurbs_surface_copy(&a, UST_R(1.0), &t, scratch, diag);
    }
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        ust_arena_restore(scratch, ms);
        return st;
    }
    ust_arena_restore(out, mo);
    st = ust_nurbs_surface_copy(&t, (ust_real)scale, &r, out, diag);
    ust_arena_restore(scratch, ms);
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        return st;
    }
    if (kind != NULL) {
        *kind = gi.kind;
    }
    if (unbounded != NULL) {
        *unbounded = gi.unbounded;
    }
    *s = r;
    return UST_OK;
}

ust_status usti_iges_geom_curve(const ust_iges *doc, uint32_t de, unsigned flags,
                                ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                                ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    double scale = (flags & UST_IGES_FILE_UNITS) ? 1.0 : doc->global.mm_per_unit;
    ust_nurbs_curve a, t, r;
    ust_status st = build_curve_x(doc, de, 0, (flags & UST_IGES_NO_TRANSFORM) != 0, &a, out,
                                  scratch, diag, NULL);
    if (st == UST_OK && (flags & USTI_IGES_NO_COMPACT)) {
        if (ust_nurbs_curve_validate(&a, diag) != UST_OK) {
            ust_arena_restore(out, mo);
            st = at_entity(doc, usti_iges_entity(doc, de), UST_EPARSE, diag);
            if (diag != NULL) {
                diag->code = UST_EPARSE;
            }
            return st;
        }
        *c = a;
        return UST_OK;
    }
    if (st == UST_OK && ust_nurbs_curve_validate(&a, diag) != UST_OK) {
        st = at_entity(doc, usti_iges_entity(doc, de), UST_EPARSE, diag);
        if (diag != NULL) {
            diag->code = UST_EPARSE;
        }
    }
    if (st == UST_OK) {
        st = ust_nurbs_curve_copy(&a, UST_R(1.0), &t, scratch, diag);
    }
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        ust_arena_restore(scratch, ms);
        return st;
    }
    ust_arena_restore(out, mo);
    st = ust_nurbs_curve_copy(&t, (ust_real)scale, &r, out, diag);
    ust_arena_restore(scratch, ms);
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        return st;
    }
    *c = r;
    return UST_OK;
}

static void map_init(ust_nurbs_map *m)
{
    memset(m, 0, sizeof *m);
    m->pre1 = UST_R(1.0);
    m->post1 = UST_R(1.0);
}

ust_status usti_iges_geom_maps(const ust_iges *doc, uint32_t de, ust_nurbs_map *mu,
                               ust_nurbs_map *mv, ust_arena *out, ust_arena *scratch,
                               ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    uint32_t cap = doc->entity_count * 2u + 8u;
    map_acc au, av;
    geo_info gi;
    ust_nurbs_surface sf;
    ust_nurbs_map ru, rv;
    ust_nurbs_map_piece *pu = NULL, *pv = NULL;
    ust_status st;
    memset(&au, 0, sizeof au);
    memset(&av, 0, sizeof av);
    au.pre1 = au.post1 = av.pre1 = av.post1 = UST_R(1.0);
    au.cap = av.cap = cap;
    au.p = UST_NEW(scratch, ust_nurbs_map_piece, cap);
    av.p = UST_NEW(scratch, ust_nurbs_map_piece, cap);
    if (au.p == NULL || av.p == NULL) {
        ust_arena_restore(scratch, ms);
        return ust_arena_oom(scratch, diag, "iges");
    }
    memset(&gi, 0, sizeof gi);
    gi.mu = &au;
    gi.mv = &av;
    st = build_surface(doc, de, 0, true, NULL, &sf, &gi, out, scratch, diag);
    ust_arena_restore(out, mo);
    if (st == UST_OK && au.n > 0) {
        pu = UST_NEW(out, ust_nurbs_map_piece, au.n);
    }
    if (st == UST_OK && av.n > 0) {
        pv = UST_NEW(out, ust_nurbs_map_piece, av.n);
    }
    if (st == UST_OK && ((au.n > 0 && pu == NULL) || (av.n > 0 && pv == NULL))) {
        st = ust_arena_oom(out, diag, "iges");
    }
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        ust_arena_restore(scratch, ms);
        return st;
    }
    map_init(&ru);
    map_init(&rv);
    if (au.n > 0) {
        memcpy(pu, au.p, au.n * sizeof *pu);
    }
    if (av.n > 0) {
        memcpy(pv, av.p, av.n * sizeof *pv);
    }
    ru.pieces = pu;
    ru.count = au.n;
    ru.pre0 = au.pre0;
    ru.pre1 = au.pre1;
    ru.post0 = au.post0;
    ru.post1 = au.post1;
    rv.pieces = pv;
    rv.count = av.n;
    ust_arena_restore(scratch, ms);
    *mu = ru;
    *mv = rv;
    return UST_OK;
}
