/* Fixture generator: writes the .igs files of fixtures/iges from exact analytic definitions through
 * unstamp's own IGES writer, and the broken files of fixtures/iges/bad/ from them.
 * SPDX-License-Identifier: MIT
 *
 * Host program (stdio, libm). `make fixtures` builds and runs it; its outputs are
 * committed. For every surface it prints the deviation of the NURBS from its analytic
 * definition and its area by Gauss-Legendre quadrature (48 x 48 nodes per knot span,
 * checked against 32 x 32), which fixtures/README.md quotes.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "unstamp.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define MAXC 64
#define MAXK (MAXC + 8)

typedef struct surf {
    int pu, pv, nu, nv;
    double ku[MAXK], kv[MAXK];
    double w[MAXC * MAXC];
    double x[MAXC * MAXC][3];
    double u0, u1, v0, v1;
    int closed_u, closed_v;
} surf;

/* ---- Evaluation with first derivatives (Piegl & Tiller A2.1-A2.3) ---------------- */

static int span(const double *k, int n, int p, double t)
{
    int s;
    if (t >= k[n]) {
        for (s = n - 1; s > p && k[s] >= k[n]; s--) {
        }
        return s;
    }
    for (s = p; s < n - 1 && k[s + 1] <= t; s++) {
    }
    return s;
}

static void basis(const double *k, int s, int p, double t, double *N)
{
    double left[20], right[20];
    int j, r;
    N[0] = 1;
    for (j = 1; j <= p; j++) {
        double saved = 0;
        left[j] = t - k[s + 1 - j];
        right[j] = k[s + j] - t;
        for (r = 0; r < j; r++) {
            double den = right[r + 1] + left[j - r];
            double tmp = den != 0 ? N[r] / den : 0;
            N[r] = saved + right[r + 1] * tmp;
            saved = left[j - r] * tmp;
        }
        N[j] = saved;
    }
}

static void dbasis(const double *k, int s, int p, double t, double *N, double *dN)
{
    double Nm[20];
    int r;
    basis(k, s, p, t, N);
    basis(k, s, p - 1, t, Nm);
    for (r = 0; r <= p; r++) {
        int i = s - p + r;
        double a = 0, b = 0;
        if (r >= 1 && k[i + p] > k[i]) {
            a = Nm[r - 1] / (k[i + p] - k[i]);
        }
        if (r <= p - 1 && k[i + p + 1] > k[i + 1]) {
            b = Nm[r] / (k[i + p + 1] - k[i + 1]);
        }
        dN[r] = p * (a - b);
    }
}

static void eval(const surf *S, double u, double v, double P[3], double Su[3], double Sv[3])
{
    double Nu[20], dNu[20], Nv[20], dNv[20], A[3] = {0}, Au[3] = {0}, Av[3] = {0};
    double W = 0, Wu = 0, Wv = 0;
    int su = span(S->ku, S->nu, S->pu, u), sv = span(S->kv, S->nv, S->pv, v), i, j, c;
    dbasis(S->ku, su, S->pu, u, Nu, dNu);
    dbasis(S->kv, sv, S->pv, v, Nv, dNv);
    for (j = 0; j <= S->pv; j++) {
        for (i = 0; i <= S->pu; i++) {
            int idx = (su - S->pu + i) + (sv - S->pv + j) * S->nu;
            double w = S->w[idx];
            W += Nu[i] * Nv[j] * w;
            Wu += dNu[i] * Nv[j] * w;
            Wv += Nu[i] * dNv[j] * w;
            for (c = 0; c < 3; c++) {
                A[c] += Nu[i] * Nv[j] * w * S->x[idx][c];
                Au[c] += dNu[i] * Nv[j] * w * S->x[idx][c];
                Av[c] += Nu[i] * dNv[j] * w * S->x[idx][c];
            }
        }
    }
    for (c = 0; c < 3; c++) {
        P[c] = A[c] / W;
        if (Su != NULL) {
            Su[c] = (Au[c] - Wu * P[c]) / W;
            Sv[c] = (Av[c] - Wv * P[c]) / W;
        }
    }
}

/* ---- Gauss-Legendre area ------------------------------------------------------------ */

static void gauss(int n, double *x, double *w)
{
    int i, j, it;
    for (i = 0; i < n; i++) {
        double z = cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 0;
        for (it = 0; it < 100; it++) {
            double p1 = 1, p2 = 0, z1;
            for (j = 1; j <= n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = n * (z * p1 - p2) / (z * z - 1);
            z1 = z;
            z = z1 - p1 / pp;
            if (fabs(z - z1) < 1e-16) {
                break;
            }
        }
        x[i] = z;
        w[i] = 2 / ((1 - z * z) * pp * pp);
    }
}

static double area_gl(const surf *S, int n)
{
    double gx[64], gw[64], sum = 0;
    int a, b, i, j;
    gauss(n, gx, gw);
    for (a = S->pu; a < S->nu; a++) {
        double ua = fmax(S->ku[a], S->u0), ub = fmin(S->ku[a + 1], S->u1);
        if (!(ua < ub)) {
            continue;
        }
        for (b = S->pv; b < S->nv; b++) {
            double va = fmax(S->kv[b], S->v0), vb = fmin(S->kv[b + 1], S->v1);
            if (!(va < vb)) {
                continue;
            }
            for (i = 0; i < n; i++) {
                double u = 0.5 * (ua + ub) + 0.5 * (ub - ua) * gx[i];
                for (j = 0; j < n; j++) {
                    double v = 0.5 * (va + vb) + 0.5 * (vb - va) * gx[j], P[3], Su[3], Sv[3];
                    double cx, cy, cz;
                    eval(S, u, v, P, Su, Sv);
                    cx = Su[1] * Sv[2] - Su[2] * Sv[1];
                    cy = Su[2] * Sv[0] - Su[0] * Sv[2];
                    cz = Su[0] * Sv[1] - Su[1] * Sv[0];
                    sum += gw[i] * gw[j] * 0.25 * (ub - ua) * (vb - va) *
                           sqrt(cx * cx + cy * cy + cz * cz);
                }
            }
        }
    }
    return sum;
}

/* ---- Construction helpers ------------------------------------------------------------ */

static void clamped_uniform(double *k, int n, int p)
{
    int i, m = n + p + 1;
    for (i = 0; i < m; i++) {
        int q = i - p;
        if (q < 0) {
            q = 0;
        }
        if (q > n - p) {
            q = n - p;
        }
        k[i] = (double)q / (n - p);
    }
}

/* Greville abscissa of control point i. */
static double greville(const double *k, int p, int i)
{
    double s = 0;
    int j;
    for (j = 1; j <= p; j++) {
        s += k[i + j];
    }
    return s / p;
}

/* Blossom of g(t) = a + b t + c t^2 at the p knots after i (degree-p coefficients). */
static double blossom2(const double *k, int p, int i, double a, double b, double c)
{
    double s1 = 0, s2 = 0;
    int j, l;
    for (j = 1; j <= p; j++) {
        s1 += k[i + j];
        for (l = j + 1; l <= p; l++) {
            s2 += k[i + j] * k[i + l];
        }
    }
    return a + b * s1 / p + c * s2 / (p * (p - 1) / 2.0);
}

static void set_pt(surf *S, int i, int j, double x, double y, double z, double w)
{
    int idx = i + j * S->nu;
    S->x[idx][0] = x;
    S->x[idx][1] = y;
    S->x[idx][2] = z;
    S->w[idx] = w;
}

static void finish(surf *S)
{
    S->u0 = S->ku[S->pu];
    S->u1 = S->ku[S->nu];
    S->v0 = S->kv[S->pv];
    S->v1 = S->kv[S->nv];
}

/* The circle of 9 poles (4 quarter arcs) in the plane, unit radius, and its weights. */
static const double circ9[9][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0},
                                   {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
static double circ9_w(int i)
{
    return (i % 2) ? sqrt(0.5) : 1.0;
}
static const double circ9_k[12] = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};

/* ---- Output -------------------------------------------------------------------------- */

typedef struct outbuf {
    char *p;
    size_t n, cap;
} outbuf;

static ust_status out_write(void *ctx, const void *data, size_t n)
{
    outbuf *o = (outbuf *)ctx;
    if (o->n + n > o->cap) {
        o->cap = (o->n + n) * 2 + 65536;
        o->p = (char *)realloc(o->p, o->cap);
        if (o->p == NULL) {
            return UST_EIO;
        }
    }
    memcpy(o->p + o->n, data, n);
    o->n += n;
    return UST_OK;
}

static void save(const char *dir, const char *name, const char *text, size_t n)
{
    char path[512];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (f == NULL || fwrite(text, 1, n, f) != n || fclose(f) != 0) {
        fprintf(stderr, "gen_fixtures: cannot write %s\n", path);
        exit(1);
    }
}

static ust_real ku_r[MAXK], kv_r[MAXK], w_r[MAXC * MAXC];
static ust_vec3 c_r[MAXC * MAXC];

static outbuf write_surf(const surf *S, const char *name, const char *start)
{
    ust_nurbs_surface s;
    ust_iges_write_info info;
    outbuf o = {NULL, 0, 0};
    ust_diag d;
    int i, n = S->nu * S->nv, vary = 0;
    memset(&s, 0, sizeof s);
    for (i = 0; i < S->nu + S->pu + 1; i++) {
        ku_r[i] = S->ku[i];
    }
    for (i = 0; i < S->nv + S->pv + 1; i++) {
        kv_r[i] = S->kv[i];
    }
    for (i = 0; i < n; i++) {
        w_r[i] = S->w[i];
        vary |= S->w[i] != S->w[0];
        c_r[i].x = S->x[i][0];
        c_r[i].y = S->x[i][1];
        c_r[i].z = S->x[i][2];
    }
    s.degree_u = S->pu;
    s.degree_v = S->pv;
    s.count_u = S->nu;
    s.count_v = S->nv;
    s.knots_u = ku_r;
    s.knots_v = kv_r;
    s.weights = vary ? w_r : NULL;
    s.ctrl = c_r;
    s.u0 = S->u0;
    s.u1 = S->u1;
    s.v0 = S->v0;
    s.v1 = S->v1;
    s.rational = vary;
    s.closed_u = S->closed_u;
    s.closed_v = S->closed_v;
    memset(&info, 0, sizeof info);
    info.start_text = start;
    info.file_name = name;
    info.author = "unstamp fixture generator";
    info.organization = "unstamp";
    if (ust_iges_write_surface(&s, &info, out_write, &o, NULL, &d) != UST_OK) {
        fprintf(stderr, "gen_fixtures: %s: %s\n", name, d.msg);
        exit(1);
    }
    return o;
}

typedef double (*dev_fn)(const double *p);

/* Writes one fixture; reports the largest deviation from the analytic surface (through
 * `dev`, a signed distance or residual) and the area. */
static void emit(const char *dir, const surf *S, const char *name, const char *start,
                 dev_fn dev, double exact)
{
    outbuf o = write_surf(S, name, start);
    double maxdev = 0, a48 = area_gl(S, 48), a32 = area_gl(S, 32);
    int i, j;
    if (dev != NULL) {
        for (i = 0; i <= 100; i++) {
            for (j = 0; j <= 100; j++) {
                double P[3];
                eval(S, S->u0 + (S->u1 - S->u0) * i / 100.0, S->v0 + (S->v1 - S->v0) * j / 100.0,
                     P, NULL, NULL);
                maxdev = fmax(maxdev, fabs(dev(P)));
            }
        }
    }
    save(dir, name, o.p, o.n);
    printf("%-18s %dx%d poles, degree %dx%d: area GL48 %.17g (GL32 diff %.1e)", name, S->nu,
           S->nv, S->pu, S->pv, a48, fabs(a48 - a32) / a48);
    if (exact > 0) {
        printf(", exact %.17g (rel %.1e)", exact, fabs(a48 - exact) / exact);
    }
    if (dev != NULL) {
        printf(", max deviation %.1e mm", maxdev);
    }
    {
        double P[3], Su[3], Sv[3], nz;
        eval(S, 0.5 * (S->u0 + S->u1), 0.5 * (S->v0 + S->v1), P, Su, Sv);
        nz = Su[0] * Sv[1] - Su[1] * Sv[0];
        printf(", normal z at the centre %s", nz > 0 ? "+" : nz < 0 ? "-" : "0");
    }
    printf("\n");
    free(o.p);
}

/* ---- The surfaces ---------------------------------------------------------------------- */

static double dev_dome(const double *p)
{
    return sqrt(p[0] * p[0] + p[1] * p[1] + (p[2] + 60) * (p[2] + 60)) - 100;
}

static void make_dome(surf *S)
{
    /* Spherical cap R 100, h 40: sphere centred (0,0,-60), rim circle r 80 at z = 0,
     * apex (0,0,40). u: the rim circle (9 poles, closed seam); v: the meridian from the
     * rim (v = 0) to the apex (v = 1), one rational quadratic arc of 53.13 degrees. */
    static const double prof[3][3] = {{80, 0, 1}, {50, 40, 0}, {0, 40, 1}};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = 2;
    S->pv = 2;
    S->nu = 9;
    S->nv = 3;
    memcpy(S->ku, circ9_k, sizeof circ9_k);
    S->kv[0] = S->kv[1] = S->kv[2] = 0;
    S->kv[3] = S->kv[4] = S->kv[5] = 1;
    for (j = 0; j < 3; j++) {
        double wj = j == 1 ? sqrt(0.8) : 1.0; /* cos(53.13/2 deg) = sqrt((1 + 0.6) / 2) */
        for (i = 0; i < 9; i++) {
            set_pt(S, i, j, prof[j][0] * circ9[i][0], prof[j][0] * circ9[i][1], prof[j][1],
                   circ9_w(i) * wj);
        }
    }
    S->closed_u = 1;
    finish(S);
}

static double dev_saddle(const double *p)
{
    return p[2] - (p[0] * p[0] - p[1] * p[1]) / 500;
}

static void make_saddle(surf *S)
{
    /* z = (x^2 - y^2) / 500, x in [-200, 200] (u), y in [-150, 150] (v): biquadratic
     * Bezier, poles from the polar forms x0 x1 and y0 y1. */
    static const double xs[3] = {-200, 0, 200}, ys[3] = {-150, 0, 150};
    static const double cx[3] = {40000, -40000, 40000}, cy[3] = {22500, -22500, 22500};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 2;
    S->nu = S->nv = 3;
    clamped_uniform(S->ku, 3, 2);
    clamped_uniform(S->kv, 3, 2);
    for (j = 0; j < 3; j++) {
        for (i = 0; i < 3; i++) {
            set_pt(S, i, j, xs[i], ys[j], (cx[i] - cy[j]) / 500, 1);
        }
    }
    finish(S);
}

static double dev_hood(const double *p)
{
    double a = p[0] / 400, b = p[1] / 250;
    return p[2] - 60 * (1 - a * a) * (1 - b * b);
}

static void make_hood(surf *S)
{
    /* z = 60 (1 - (x/400)^2)(1 - (y/250)^2), x = 800u - 400, y = 500v - 250: bicubic
     * with interior knots u 0.15, 0.4, 0.7 and v 0.3, 0.55; poles by blossoming (exact,
     * as x is linear and z biquadratic in u, v). */
    static const double ku[11] = {0, 0, 0, 0, 0.15, 0.4, 0.7, 1, 1, 1, 1};
    static const double kv[10] = {0, 0, 0, 0, 0.3, 0.55, 1, 1, 1, 1};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 3;
    S->nu = 7;
    S->nv = 6;
    memcpy(S->ku, ku, sizeof ku);
    memcpy(S->kv, kv, sizeof kv);
    for (j = 0; j < S->nv; j++) {
        for (i = 0; i < S->nu; i++) {
            /* 1 - (2u - 1)^2 = 4u - 4u^2 */
            double g = blossom2(S->ku, 3, i, 0, 4, -4), h = blossom2(S->kv, 3, j, 0, 4, -4);
            set_pt(S, i, j, 800 * greville(S->ku, 3, i) - 400, 500 * greville(S->kv, 3, j) - 250,
                   60 * g * h, 1);
        }
    }
    finish(S);
}

static void make_fan(surf *S)
{
    /* Example 1 of the thesis: a fan-shaped bicubic Bezier patch, one span, 4 x 4 poles:
     * pole (i, j) at radius 100 + 100 i and angle -35 + 70 j / 3 degrees, domed by
     * z = 80 a_i a_j with a = (0, 1, 1, 0). */
    static const double a[4] = {0, 1, 1, 0};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 3;
    S->nu = S->nv = 4;
    clamped_uniform(S->ku, 4, 3);
    clamped_uniform(S->kv, 4, 3);
    for (j = 0; j < 4; j++) {
        double th = (-35.0 + 70.0 * j / 3.0) * M_PI / 180.0;
        for (i = 0; i < 4; i++) {
            double r = 100.0 + 100.0 * i;
            set_pt(S, i, j, r * cos(th), r * sin(th), 80 * a[i] * a[j], 1);
        }
    }
    finish(S);
}

static void make_twin(surf *S)
{
    /* Two peaks of nearly equal height: bicubic, 8 x 6 poles, clamped uniform knots,
     * x and y linear in u and v (Greville abscissae over 600 x 300), pole heights
     * z(i, j) = A_i B_j. */
    static const double A[8] = {0, 10, 60, 20, 20, 58, 10, 0};
    static const double B[6] = {0, 0.8, 1, 1, 0.8, 0};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 3;
    S->nu = 8;
    S->nv = 6;
    clamped_uniform(S->ku, 8, 3);
    clamped_uniform(S->kv, 6, 3);
    for (j = 0; j < 6; j++) {
        for (i = 0; i < 8; i++) {
            set_pt(S, i, j, 600 * greville(S->ku, 3, i), 300 * greville(S->kv, 3, j),
                   A[i] * B[j], 1);
        }
    }
    finish(S);
}

/* Pan profile: x positions and 0/1 heights of 19 poles (half: flange, wall, top). */
static void pan_profile(double half, double flange, double depth, double wall_deg,
                        double *x, double *h)
{
    /* Poles 0-3 flange (z 0), 3-6 on the wall line (foot at pole 3, top edge at pole 6),
     * 6-9 top (z 1), mirrored about pole 9. Spans with four collinear poles are exact:
     * flange, straight wall, flat top. */
    double foot = half - flange, run = depth / tan(wall_deg * M_PI / 180.0);
    double top_edge = foot - run;
    int i;
    double xs[10], hs[10];
    xs[0] = half;
    xs[1] = half - flange / 3;
    xs[2] = half - 2 * flange / 3;
    xs[3] = foot;
    xs[4] = foot - run / 3;
    xs[5] = foot - 2 * run / 3;
    xs[6] = top_edge;
    xs[7] = top_edge * 2 / 3;
    xs[8] = top_edge / 3;
    xs[9] = 0;
    hs[0] = hs[1] = hs[2] = hs[3] = 0;
    hs[4] = 1.0 / 3;
    hs[5] = 2.0 / 3;
    hs[6] = hs[7] = hs[8] = hs[9] = 1;
    for (i = 0; i < 10; i++) {
        x[i] = -xs[i];
        h[i] = hs[i];
        x[18 - i] = xs[i];
        h[18 - i] = hs[i];
    }
}

static void make_pan(surf *S)
{
    /* Flat-topped pan 360 x 260 mm, 50 mm deep, 80 degree walls, 25 mm flange, one
     * bicubic patch of the product form (X(u), Y(v), 50 p(u) q(v)). */
    double xu[19], pu[19], yv[19], qv[19];
    int i, j;
    memset(S, 0, sizeof *S);
    pan_profile(180, 25, 50, 80, xu, pu);
    pan_profile(130, 25, 50, 80, yv, qv);
    S->pu = S->pv = 3;
    S->nu = S->nv = 19;
    clamped_uniform(S->ku, 19, 3);
    clamped_uniform(S->kv, 19, 3);
    for (j = 0; j < 19; j++) {
        for (i = 0; i < 19; i++) {
            set_pt(S, i, j, xu[i], yv[j], 50 * pu[i] * qv[j], 1);
        }
    }
    finish(S);
}

static double dev_cyl(const double *p)
{
    double zc = p[2] + 300 * cos(M_PI / 4);
    return sqrt(p[0] * p[0] + zc * zc) - 300;
}

static void make_cylinder(surf *S)
{
    /* Cylinder R 300 about an axis parallel to y at z = -300 cos 45: a 90 degree arch
     * (u, one rational quadratic arc) 400 mm long (v, linear); edges at z = 0. */
    double c = cos(M_PI / 4), z0 = -300 * c;
    int j;
    memset(S, 0, sizeof *S);
    S->pu = 2;
    S->pv = 1;
    S->nu = 3;
    S->nv = 2;
    clamped_uniform(S->ku, 3, 2);
    clamped_uniform(S->kv, 2, 1);
    for (j = 0; j < 2; j++) {
        double y = 400.0 * j;
        set_pt(S, 0, j, -300 * sin(M_PI / 4), y, 300 * c + z0, 1);
        set_pt(S, 1, j, 0, y, 300 / c + z0, c);
        set_pt(S, 2, j, 300 * sin(M_PI / 4), y, 300 * c + z0, 1);
    }
    finish(S);
}

static double dev_cone(const double *p)
{
    return sqrt(p[0] * p[0] + p[1] * p[1]) - (250 - p[2]);
}

static void make_cone(surf *S)
{
    /* Frustum of a cone about z: radius 250 at z = 0 down to 100 at z = 150 (45 degree
     * half angle); a 120 degree panel (u, one rational quadratic arc, weight cos 60),
     * v linear from the base to the top. */
    static const double r[2] = {250, 100}, z[2] = {0, 150};
    int j;
    memset(S, 0, sizeof *S);
    S->pu = 2;
    S->pv = 1;
    S->nu = 3;
    S->nv = 2;
    clamped_uniform(S->ku, 3, 2);
    clamped_uniform(S->kv, 2, 1);
    for (j = 0; j < 2; j++) {
        set_pt(S, 0, j, r[j] * cos(-M_PI / 3), r[j] * sin(-M_PI / 3), z[j], 1);
        set_pt(S, 1, j, r[j] * 2, 0, z[j], 0.5);
        set_pt(S, 2, j, r[j] * cos(M_PI / 3), r[j] * sin(M_PI / 3), z[j], 1);
    }
    finish(S);
}

static double dev_cup(const double *p)
{
    /* Distance to the profile: bottom z = 0 (rho <= 100), the corner arc about
     * (100, 20) of radius 20, the wall rho = 120 (z >= 20). */
    double rho = sqrt(p[0] * p[0] + p[1] * p[1]), z = p[2];
    if (rho <= 100 + 1e-9) {
        return z;
    }
    if (z >= 20 - 1e-9) {
        return rho - 120;
    }
    return sqrt((rho - 100) * (rho - 100) + (z - 20) * (z - 20)) - 20;
}

static void make_cup_wall(surf *S, double wall_deg, int outward);

static void make_cup(surf *S)
{
    /* Revolved cup: flat bottom of diameter d = 200, corner radius r = 20, height
     * h = 80 (wall radius 120). u: the profile from the bottom centre (a collapsed pole)
     * out and up, degree 2: bottom line, quarter arc, wall line; v: the full circle
     * (9 poles, closed seam). Normals point into the cup (+z on the bottom). */
    make_cup_wall(S, 0, 0);
}

/* A revolved cup like make_cup whose wall has `wall_deg` of draft along +z (positive:
 * the wall leans out, the cup opens wider; negative: it leans in, an undercut). The corner
 * arc (radius 20 about (100, 20)) turns from the bottom through 90 - wall_deg degrees to
 * the wall's tangent; the wall line runs from the arc's end up to z = 80. `outward` runs
 * the circle the other way, so the normals point out of the cup (-z on the bottom). */
static void make_cup_wall(surf *S, double wall_deg, int outward)
{
    static const double ku[10] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 3};
    double th = (90.0 - wall_deg) * M_PI / 180.0, prof[7][3];
    double ex = 100 + 20 * sin(th), ez = 20 - 20 * cos(th), t = (80 - ez) / sin(th);
    double mid = cos(th / 2);
    int i, j;
    double p[7][3] = {{0, 0, 1}, {50, 0, 1}, {100, 0, 1}, {100 + 20 * tan(th / 2), 0, 0},
                      {ex, ez, 1}, {ex + 0.5 * t * cos(th), ez + 0.5 * t * sin(th), 1},
                      {ex + t * cos(th), 80, 1}};
    static const double vertical[7][3] = {{0, 0, 1},    {50, 0, 1},   {100, 0, 1}, {120, 0, 0},
                                          {120, 20, 1}, {120, 50, 1}, {120, 80, 1}};
    if (wall_deg == 0) {
        /* The vertical wall with exact poles (no rounding of sin, cos, tan). */
        memcpy(p, vertical, sizeof p);
        mid = sqrt(0.5);
    }
    memcpy(prof, p, sizeof prof);
    memset(S, 0, sizeof *S);
    S->pu = 2;
    S->pv = 2;
    S->nu = 7;
    S->nv = 9;
    for (i = 0; i < 10; i++) {
        S->ku[i] = ku[i] / 3.0;
    }
    memcpy(S->kv, circ9_k, sizeof circ9_k);
    for (j = 0; j < 9; j++) {
        int jj = outward ? 8 - j : j;
        for (i = 0; i < 7; i++) {
            double wi = prof[i][2] == 0 ? mid : 1.0;
            set_pt(S, i, jj, prof[i][0] * circ9[j][0], prof[i][0] * circ9[j][1], prof[i][1],
                   wi * circ9_w(j));
        }
    }
    S->closed_v = 1;
    finish(S);
}

static void make_s_shape(surf *S)
{
    /* An overhanging S: a cubic B-spline profile in the xz plane (8 poles, clamped
     * uniform) whose tangent turns past 180 degrees, extruded 300 mm along y. */
    static const double prof[8][2] = {{0, 0},    {100, 0}, {180, 40},  {120, 100},
                                      {40, 70},  {20, 140}, {80, 190}, {200, 190}};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = 3;
    S->pv = 1;
    S->nu = 8;
    S->nv = 2;
    clamped_uniform(S->ku, 8, 3);
    clamped_uniform(S->kv, 2, 1);
    for (j = 0; j < 2; j++) {
        for (i = 0; i < 8; i++) {
            set_pt(S, i, j, prof[i][0], 300.0 * j, prof[i][1], 1);
        }
    }
    finish(S);
}

static double dev_sphere(const double *p)
{
    return sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 50;
}

static void make_sphere(surf *S)
{
    /* Sphere R 50 about the origin: u the circle of longitude (9 poles, closed seam),
     * v the meridian from the south pole to the north pole (two quarter arcs). */
    static const double mer[5][2] = {{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}};
    static const double kv[8] = {0, 0, 0, 0.5, 0.5, 1, 1, 1};
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 2;
    S->nu = 9;
    S->nv = 5;
    memcpy(S->ku, circ9_k, sizeof circ9_k);
    memcpy(S->kv, kv, sizeof kv);
    for (j = 0; j < 5; j++) {
        double wj = (j % 2) ? sqrt(0.5) : 1.0;
        for (i = 0; i < 9; i++) {
            set_pt(S, i, j, 50 * mer[j][0] * circ9[i][0], 50 * mer[j][0] * circ9[i][1],
                   50 * mer[j][1], circ9_w(i) * wj);
        }
    }
    S->closed_u = 1;
    finish(S);
}

static double dev_plane(const double *p)
{
    return p[2];
}

static void make_plane(surf *S, double tilt_deg, double lift)
{
    /* Rectangle 300 x 200 mm, bilinear; tilted about the x axis by tilt_deg and lifted. */
    double c = cos(tilt_deg * M_PI / 180), s = sin(tilt_deg * M_PI / 180);
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 1;
    S->nu = S->nv = 2;
    clamped_uniform(S->ku, 2, 1);
    clamped_uniform(S->kv, 2, 1);
    for (j = 0; j < 2; j++) {
        for (i = 0; i < 2; i++) {
            double x = 300.0 * i - 150, y = 200.0 * j - 100;
            set_pt(S, i, j, x, y * c, y * s + lift, 1);
        }
    }
    finish(S);
}

static double dev_tilted(const double *p)
{
    /* The plane through the tilted rectangle: -sin(30) y + cos(30) (z - 50) = 0. */
    return -sin(M_PI / 6) * p[1] + cos(M_PI / 6) * (p[2] - 50);
}

/* ---- Hand-assembled files ----------------------------------------------------------
 * A raw assembler: entities given as parameter text; it lays out the S, G, D, P and T
 * sections (parameter records broken at delimiters, DE back pointers, counts). The
 * broken fixtures are made from its output by one edit each. */

typedef struct ent {
    int type, form, transform;
    const char *params; /* the whole parameter data, "128,...;" */
    const char *label;
} ent;

static void add_record(outbuf *o, const char *data, size_t n, char sec, int seq)
{
    char line[82];
    memset(line, ' ', 80);
    memcpy(line, data, n > 72 ? 72 : n);
    char num[24];
    line[72] = sec;
    snprintf(num, sizeof num, "%7d", seq);
    memcpy(line + 73, num, 7);
    line[80] = '\n';
    out_write(o, line, 81);
}

/* Free-format text split at delimiter `pd` into records of `width` columns; P records
 * carry the DE in columns 65-72. Returns the records written. */
static int add_free(outbuf *o, const char *text, char pd, char rd, int width, char sec,
                    int seq0, int de)
{
    char buf[128];
    int col = 0, seq = seq0;
    const char *p = text;
    while (*p != '\0') {
        const char *q = p;
        int len;
        while (*q != '\0' && *q != pd && *q != rd) {
            q++;
        }
        if (*q != '\0') {
            q++;
        }
        len = (int)(q - p);
        if (col + len > width && col > 0) {
            if (de > 0) {
                memset(buf + col, ' ', (size_t)(64 - col));
                snprintf(buf + 64, 9, "%8d", de);
                add_record(o, buf, 72, sec, seq++);
            } else {
                add_record(o, buf, (size_t)col, sec, seq++);
            }
            col = 0;
        }
        memcpy(buf + col, p, (size_t)len);
        col += len;
        p = q;
    }
    if (col > 0) {
        if (de > 0) {
            memset(buf + col, ' ', (size_t)(64 - col));
            snprintf(buf + 64, 9, "%8d", de);
            add_record(o, buf, 72, sec, seq++);
        } else {
            add_record(o, buf, (size_t)col, sec, seq++);
        }
    }
    return seq - seq0;
}

static const char *const global_mm =
    "1H,,1H;,7Hunstamp,8Hhand.igs,22Hunstamp hand assembler,3H0.1,32,38,6,308,15,"
    "7Hunstamp,1.,2,2HMM,1,1.,15H20000101.000000,1.D-6,1000.,7Hunstamp,7Hunstamp,"
    "11,0,15H20000101.000000;";

static outbuf assemble(const char *start, const char *global, char pd, char rd,
                       const ent *e, int n)
{
    outbuf o = {NULL, 0, 0};
    outbuf ptmp = {NULL, 0, 0};
    int ns, ng, nd = 0, np = 0, k, pcount[64];
    char t[128];
    ns = add_free(&o, start, '\n', '\n', 72, 'S', 1, 0);
    ng = add_free(&o, global, pd, rd, 72, 'G', 1, 0);
    for (k = 0; k < n; k++) {
        pcount[k] = add_free(&ptmp, e[k].params, pd, rd, 64, 'P', 1, 2 * k + 1);
    }
    free(ptmp.p);
    for (k = 0; k < n; k++) {
        char l1[128], l2[128];
        snprintf(l1, sizeof l1, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", e[k].type, np + 1, 0, 1, 0, 0,
                 e[k].transform, 0, "00000000");
        snprintf(l2, sizeof l2, "%8d%8d%8d%8d%8d%8s%8s%8s%8d", e[k].type, 0, 0, pcount[k],
                 e[k].form, "", "", e[k].label != NULL ? e[k].label : "", 0);
        add_record(&o, l1, 72, 'D', ++nd);
        add_record(&o, l2, 72, 'D', ++nd);
        np += pcount[k];
    }
    np = 0;
    for (k = 0; k < n; k++) {
        np += add_free(&o, e[k].params, pd, rd, 64, 'P', np + 1, 2 * k + 1);
    }
    snprintf(t, sizeof t, "S%7dG%7dD%7dP%7d", ns, ng, nd, np);
    add_record(&o, t, 32, 'T', 1);
    return o;
}

/* Line number (1-based) of the first line whose columns 73-80 read `tag`. */
static int find_line(const char *src, size_t n, const char *tag)
{
    size_t i;
    for (i = 0; i + 81 <= n; i += 81) {
        if (memcmp(src + i + 72, tag, 8) == 0) {
            return (int)(i / 81) + 1;
        }
    }
    fprintf(stderr, "gen_fixtures: no line %s\n", tag);
    exit(1);
}

/* Byte offset of line `line` (1-based). */
static size_t line_off(const outbuf *o, int line)
{
    (void)o;
    return (size_t)(line - 1) * 81u;
}

static void save_ents(const char *dir, const char *name, const char *start, const ent *e, int n)
{
    outbuf o = assemble(start, global_mm, ',', ';', e, n);
    save(dir, name, o.p, o.n);
    free(o.p);
}

#define PLANE_KNOTS "0.,0.,1.,1.,0.,0.,1.,1.,"
#define PLANE_W "1.,1.,1.,1.,"
#define PLANE_XYZ "-150.,-100.,0.,150.,-100.,0.,-150.,100.,0.,150.,100.,0.,"
#define PLANE_RANGE "0.,1.,0.,1.;"

static void hand_files(const char *dir)
{
    char bad[512];
    outbuf o;
    snprintf(bad, sizeof bad, "%s/bad", dir);
    {
        /* A plane under a chain of two 124s: rotate 90 degrees about z (DE 3), then
         * translate by (10, 20, 30) (DE 5). */
        static const ent e[3] = {
            {128, 0, 3, "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W PLANE_XYZ PLANE_RANGE,
             "PLANE"},
            {124, 0, 5, "124,0.,-1.,0.,0.,1.,0.,0.,0.,0.,0.,1.,0.;", "ROT"},
            {124, 0, 0, "124,1.,0.,0.,10.,0.,1.,0.,20.,0.,0.,1.,30.;", "MOVE"}};
        save_ents(dir, "chain124.igs",
                  "chain124: plane 300 x 200 under 124 DE 3 (rotate 90 deg about z), itself\n"
                  "under 124 DE 5 (translate 10, 20, 30).",
                  e, 3);
    }
    {
        /* A 144 trimmed surface on the plane: outer boundary 142 -> 126 in (u, v), and a
         * 124 on the 144 itself (translate z by 5). */
        static const ent e[5] = {
            {128, 0, 0, "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W PLANE_XYZ PLANE_RANGE,
             "BASE"},
            {126, 0, 0,
             "126,4,1,1,1,1,0,0.,0.,1.,2.,3.,4.,4.,1.,1.,1.,1.,1.,0.1,0.1,0.,0.9,0.1,0.,0.9,"
             "0.9,0.,0.1,0.9,0.,0.1,0.1,0.,0.,4.,0.,0.,1.;",
             "UVLOOP"},
            {142, 0, 0, "142,1,1,3,0,1;", "CURVE"},
            {144, 0, 9, "144,1,1,0,5;", "TRIMMED"},
            {124, 0, 0, "124,1.,0.,0.,0.,0.,1.,0.,0.,0.,0.,1.,5.;", "LIFT"}};
        save_ents(dir, "trimmed.igs",
                  "trimmed: entity 144 (DE 7) on the plane 128 (DE 1), outer loop 142 (DE 5)\n"
                  "over a 126 in parameter space (DE 3); the 144 is moved by 124 DE 9.",
                  e, 5);
    }
    {
        /* Delimiters other than , and ; (G fields 1 and 2): '/' and '#'. */
        static const ent e[1] = {{128, 0, 0,
                                  "128/1/1/1/1/0/0/1/0/0/0./0./1./1./0./0./1./1./1./1./1./1./"
                                  "-150./-100./0./150./-100./0./-150./100./0./150./100./0./0./"
                                  "1./0./1.#",
                                  "PLANE"}};
        o = assemble("delimiters: the plane with parameter delimiter / and record delimiter #",
                     "1H//1H#/7Hunstamp/14Hdelimiters.igs/22Hunstamp hand assembler/3H0.1/"
                     "32/38/6/308/15/7Hunstamp/1./2/2HMM/1/1./15H20000101.000000/1.D-6/150./"
                     "11Hslash, hash/7Hunstamp/11/0/15H20000101.000000#",
                     '/', '#', e, 1);
        save(dir, "delimiters.igs", o.p, o.n);
        free(o.p);
    }
    {
        /* A composite curve 102 (DE 5) of two degree-1 126 curves (DE 1 and DE 3). */
        static const ent e[3] = {
            {126, 0, 0,
             "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,0.,0.,0.,100.,0.,0.,0.,1.,0.,0.,1.;", "EDGE1"},
            {126, 0, 0,
             "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,100.,0.,0.,100.,50.,0.,0.,1.,0.,0.,1.;",
             "EDGE2"},
            {102, 0, 0, "102,2,1,3;", "CHAIN"}};
        save_ents(dir, "composite.igs",
                  "composite: entity 102 (DE 5) joining the 126 lines DE 1 and DE 3", e, 3);
    }
    /* ---- Broken files: each has one defect. ---- */
    {
        static const ent plane[1] = {
            {128, 0, 0, "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W PLANE_XYZ PLANE_RANGE,
             "PLANE"}};
        size_t off;
        o = assemble("broken: truncated", global_mm, ',', ';', plane, 1);
        /* truncated: cut 30 columns into the second P record. */
        save(bad, "truncated.igs", o.p, line_off(&o, find_line(o.p, o.n, "P      2")) + 30u);
        free(o.p);
        o = assemble("broken: the Terminate record counts 3 P lines, the file has 2", global_mm,
                     ',', ';', plane, 1);
        off = line_off(&o, find_line(o.p, o.n, "T      1"));
        memcpy(o.p + off + 24, "P      3", 8);
        save(bad, "wrong_terminate.igs", o.p, o.n);
        free(o.p);
        o = assemble("broken: the directory entry gives 1 parameter line, the entity has 2",
                     global_mm, ',', ';', plane, 1);
        off = line_off(&o, find_line(o.p, o.n, "D      2"));
        memcpy(o.p + off + 24, "       1", 8);
        save(bad, "wrong_line_count.igs", o.p, o.n);
        free(o.p);
        o = assemble("broken: parameter pointer 40 beyond the 2-line P section", global_mm, ',',
                     ';', plane, 1);
        off = line_off(&o, find_line(o.p, o.n, "D      1"));
        memcpy(o.p + off + 8, "      40", 8);
        save(bad, "pointer.igs", o.p, o.n);
        free(o.p);
        o = assemble("broken: no Terminate section", global_mm, ',', ';', plane, 1);
        save(bad, "no_terminate.igs", o.p, o.n - 81u);
        free(o.p);
    }
    {
        static const ent e[1] = {{128, 0, 0,
                                  "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W
                                  "-150.,-100.,0.,150.,NaN,0.,-150.,100.,0.,150.,100.,0.,"
                                  PLANE_RANGE,
                                  "PLANE"}};
        save_ents(bad, "nan.igs", "broken: a control point coordinate reads NaN", e, 1);
    }
    {
        static const ent e[1] = {{128, 0, 0,
                                  "128,99999999,99999999,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W
                                      PLANE_XYZ PLANE_RANGE,
                                  "PLANE"}};
        save_ents(bad, "absurd_count.igs",
                  "broken: K1 = K2 = 99999999 (10^16 control points) in a 2-line entity", e, 1);
    }
    {
        static const ent e[1] = {{128, 0, 0,
                                  "128,1,1,1,1,0,0,0,0,0," PLANE_KNOTS "1.,0.,1.,1.," PLANE_XYZ
                                      PLANE_RANGE,
                                  "PLANE"}};
        save_ents(bad, "zero_weight.igs", "broken: weight W(1,0) is zero", e, 1);
    }
    {
        static const ent e[1] = {{128, 0, 0,
                                  "128,1,1,1,1,0,0,1,0,0,0.,0.5,0.25,1.,0.,0.,1.,1.," PLANE_W
                                      PLANE_XYZ PLANE_RANGE,
                                  "PLANE"}};
        save_ents(bad, "decreasing_knots.igs", "broken: u knots 0, 0.5, 0.25, 1 decrease", e, 1);
    }
    {
        static const ent e[1] = {{128, 0, 0,
                                  "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W PLANE_XYZ
                                  "0.,2.,0.,1.;",
                                  "PLANE"}};
        save_ents(dir, "defective_range.igs",
                  "defective_range: U(1) = 2 beyond the knots 0..1 (read with the knot range)", e,
                  1);
    }
    {
        /* The 144's base pointer names the 126 curve, not a surface. */
        static const ent e[4] = {
            {128, 0, 0, "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W PLANE_XYZ PLANE_RANGE,
             "BASE"},
            {126, 0, 0,
             "126,4,1,1,1,1,0,0.,0.,1.,2.,3.,4.,4.,1.,1.,1.,1.,1.,0.1,0.1,0.,0.9,0.1,0.,0.9,"
             "0.9,0.,0.1,0.9,0.,0.1,0.1,0.,0.,4.,0.,0.,1.;",
             "UVLOOP"},
            {142, 0, 0, "142,1,1,3,0,1;", "CURVE"},
            {144, 0, 0, "144,3,1,0,5;", "TRIMMED"}};
        save_ents(bad, "pointer_type.igs",
                  "broken: the 144's surface pointer PTS names DE 3, a 126 curve", e, 4);
    }
    {
        static const ent e[3] = {
            {128, 0, 3, "128,1,1,1,1,0,0,1,0,0," PLANE_KNOTS PLANE_W PLANE_XYZ PLANE_RANGE,
             "PLANE"},
            {124, 0, 5, "124,0.,-1.,0.,0.,1.,0.,0.,0.,0.,0.,1.,0.;", "ROT"},
            {124, 0, 3, "124,1.,0.,0.,10.,0.,1.,0.,20.,0.,0.,1.,30.;", "MOVE"}};
        save_ents(bad, "cycle124.igs",
                  "broken: the 124 at DE 3 is transformed by DE 5, which is transformed by DE 3",
                  e, 3);
    }
    {
        /* The compressed ASCII form starts with a flag record, 'C' in column 73. */
        outbuf c = {NULL, 0, 0};
        add_record(&c, "", 0, 'C', 1);
        out_write(&c, "unstamp compressed-form placeholder;\n", 37);
        save(bad, "compressed.igs", c.p, c.n);
        free(c.p);
    }
    {
        /* The binary form: a flag record 'B' and binary data. */
        static const unsigned char bin[48] = {'B', 0,  0,   0,  0x1c, 0, 0, 0, 1, 0, 0, 0,
                                              0x80, 0x3f, 0, 0, 7,  0, 0, 0, 'S', 0, 0, 0,
                                              0xff, 0xfe, 0, 1, 2,  3, 4, 5, 6, 7, 8, 9,
                                              0x10, 0x11, 0, 0, 0,  0, 0, 0, 0, 0, 0, 0};
        save(bad, "binary.igs", (const char *)bin, sizeof bin);
    }
}

/* The cups of the verdict tests (two-sided, tolerant visibility): the vertical-walled
 * cup with its normals out of the cup, a cup with 2 degrees of draft, and one whose wall
 * leans 5 degrees in (a true undercut). */
static void emit_verdict_fixtures(const char *dir, surf *S)
{
    make_cup_wall(S, 0, 1);
    emit(dir, S, "cup_out.igs",
         "cup_out: the cup (d = 200, r = 20, h = 80 mm, vertical wall) with its\n"
         "normals pointing out of the cup (-z on the bottom).",
         dev_cup, M_PI * 100 * 100 + 2 * M_PI * 20 * (100 * M_PI / 2 + 20) +
                      2 * M_PI * 120 * 60);
    make_cup_wall(S, 2, 0);
    emit(dir, S, "cup_draft.igs",
         "cup_draft: the cup with 2 degrees of draft: corner arc of 88 degrees,\n"
         "wall leaning out to z = 80; normals into the cup.",
         NULL, 0);
    make_cup_wall(S, -5, 0);
    emit(dir, S, "cup_undercut.igs",
         "cup_undercut: the cup with its wall leaning 5 degrees in (an undercut\n"
         "along +z): corner arc of 95 degrees; normals into the cup.",
         NULL, 0);
}

/* ---- STEP fixtures (fixtures/step/): simple parts with exact areas ------------------ */

typedef struct stepw {
    char *p;
    size_t n, cap;
    int id;
} stepw;

static void sw_raw(stepw *w, const char *fmt, ...)
{
    va_list ap;
    int k;
    for (;;) {
        size_t room = w->cap - w->n;
        va_start(ap, fmt);
        k = vsnprintf(w->p + w->n, room, fmt, ap);
        va_end(ap);
        if (k >= 0 && (size_t)k < room) {
            w->n += (size_t)k;
            return;
        }
        w->cap = w->cap * 2 + (size_t)k + 4096;
        w->p = (char *)realloc(w->p, w->cap);
        if (w->p == NULL) {
            fprintf(stderr, "gen_fixtures: out of memory\n");
            exit(1);
        }
    }
}

/* Writes "#id=<text>;" and returns the id. */
static int sw_add(stepw *w, const char *fmt, ...)
{
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    w->id++;
    sw_raw(w, "#%d=%s;\n", w->id, buf);
    return w->id;
}

static void sw_begin(stepw *w, const char *name, const char *what)
{
    memset(w, 0, sizeof *w);
    w->cap = 65536;
    w->p = (char *)malloc(w->cap);
    if (w->p == NULL) {
        exit(1);
    }
    sw_raw(w, "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('%s'),'2;1');\n"
              "FILE_NAME('%s','2000-01-01T00:00:00',('unstamp'),(''),'unstamp gen_fixtures',"
              "'unstamp fixture generator','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\n"
              "DATA;\n",
           what, name);
}

static void sw_end(stepw *w, const char *dir, const char *name)
{
    sw_raw(w, "ENDSEC;\nEND-ISO-10303-21;\n");
    save(dir, name, w->p, w->n);
    free(w->p);
}

static int sw_pt(stepw *w, double x, double y, double z)
{
    return sw_add(w, "CARTESIAN_POINT('',(%.17g,%.17g,%.17g))", x, y, z);
}

static int sw_dir(stepw *w, double x, double y, double z)
{
    return sw_add(w, "DIRECTION('',(%.17g,%.17g,%.17g))", x, y, z);
}

static int sw_ax(stepw *w, double ox, double oy, double oz, double zx, double zy, double zz,
                 double xx, double xy, double xz)
{
    int o = sw_pt(w, ox, oy, oz), z = sw_dir(w, zx, zy, zz), x = sw_dir(w, xx, xy, xz);
    return sw_add(w, "AXIS2_PLACEMENT_3D('',#%d,#%d,#%d)", o, z, x);
}

/* The geometric context in mm or inch; returns its id. */
static int sw_context(stepw *w, int inch)
{
    int mm = sw_add(w, "(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))"), u = mm;
    if (inch) {
        int mw = sw_add(w, "LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#%d)", mm);
        int de = sw_add(w, "DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.)");
        u = sw_add(w, "(CONVERSION_BASED_UNIT('INCH',#%d)LENGTH_UNIT()NAMED_UNIT(#%d))", mw, de);
    }
    return sw_add(w, "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#%d))"
                     "REPRESENTATION_CONTEXT('',''))", u);
}

static int sw_vertex(stepw *w, double x, double y, double z)
{
    return sw_add(w, "VERTEX_POINT('',#%d)", sw_pt(w, x, y, z));
}

/* A straight edge between two vertex points at p and q. */
static int sw_line_edge(stepw *w, int va, int vb, const double p[3], const double q[3])
{
    int o = sw_pt(w, p[0], p[1], p[2]);
    double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    int dir = sw_dir(w, d[0] / l, d[1] / l, d[2] / l);
    int vec = sw_add(w, "VECTOR('',#%d,%.17g)", dir, l);
    int line = sw_add(w, "LINE('',#%d,#%d)", o, vec);
    return sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", va, vb, line);
}

/* A face bound from edges[0..n-1] with their orientations; returns the bound id. */
static int sw_bound(stepw *w, const int *edges, const int *fwd, int n, int outer)
{
    char list[1024];
    size_t k = 0;
    int i, loop;
    for (i = 0; i < n; i++) {
        int oe = sw_add(w, "ORIENTED_EDGE('',*,*,#%d,%s)", edges[i], fwd[i] ? ".T." : ".F.");
        k += (size_t)snprintf(list + k, sizeof list - k, "%s#%d", i > 0 ? "," : "", oe);
    }
    loop = sw_add(w, "EDGE_LOOP('',(%s))", list);
    return sw_add(w, "%s('',#%d,.T.)", outer ? "FACE_OUTER_BOUND" : "FACE_BOUND", loop);
}

/* A W x H plate in the plane z = 0 of placement `ax` (origin corner), optionally with a
 * round hole of radius r at (cx, cy); returns the face id. */
static int sw_plate(stepw *w, double W, double H, double r, double cx, double cy)
{
    double c[4][3] = {{0, 0, 0}, {W, 0, 0}, {W, H, 0}, {0, H, 0}};
    int v[4], e[4], fwd[4] = {1, 1, 1, 1}, i, ob, hb = 0;
    int ax = sw_ax(w, 0, 0, 0, 0, 0, 1, 1, 0, 0), pl = sw_add(w, "PLANE('',#%d)", ax);
    for (i = 0; i < 4; i++) {
        v[i] = sw_vertex(w, c[i][0], c[i][1], c[i][2]);
    }
    for (i = 0; i < 4; i++) {
        e[i] = sw_line_edge(w, v[i], v[(i + 1) % 4], c[i], c[(i + 1) % 4]);
    }
    ob = sw_bound(w, e, fwd, 4, 1);
    if (r > 0) {
        int hv = sw_vertex(w, cx + r, cy, 0), hax = sw_ax(w, cx, cy, 0, 0, 0, 1, 1, 0, 0);
        int circ = sw_add(w, "CIRCLE('',#%d,%.17g)", hax, r);
        int he = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", hv, hv, circ), back = 0;
        hb = sw_bound(w, &he, &back, 1, 0);
        return sw_add(w, "ADVANCED_FACE('',(#%d,#%d),#%d,.T.)", ob, hb, pl);
    }
    return sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.T.)", ob, pl);
}

static int sw_surface_model(stepw *w, const int *faces, int n, int ctx, const char *rep)
{
    char list[1024];
    size_t k = 0;
    int i, sh, m;
    for (i = 0; i < n; i++) {
        k += (size_t)snprintf(list + k, sizeof list - k, "%s#%d", i > 0 ? "," : "", faces[i]);
    }
    sh = sw_add(w, "OPEN_SHELL('',(%s))", list);
    m = sw_add(w, "SHELL_BASED_SURFACE_MODEL('',(#%d))", sh);
    return sw_add(w, "%s('',(#%d),#%d)", rep, m, ctx);
}

static void sw_product(stepw *w, const char *name, int rep)
{
    int ctx = sw_add(w, "APPLICATION_CONTEXT('unstamp fixtures')");
    int pc = sw_add(w, "PRODUCT_CONTEXT('',#%d,'mechanical')", ctx);
    int pr = sw_add(w, "PRODUCT('%s','%s','',(#%d))", name, name, pc);
    int pf = sw_add(w, "PRODUCT_DEFINITION_FORMATION('','',#%d)", pr);
    int dc = sw_add(w, "PRODUCT_DEFINITION_CONTEXT('part definition',#%d,'design')", ctx);
    int pd = sw_add(w, "PRODUCT_DEFINITION('design','',#%d,#%d)", pf, dc);
    int ps = sw_add(w, "PRODUCT_DEFINITION_SHAPE('','',#%d)", pd);
    (void)sw_add(w, "SHAPE_DEFINITION_REPRESENTATION(#%d,#%d)", ps, rep);
}

/* The B-spline panel: surface S with its four boundary rows as B-spline edges. */
static int sw_bspline_face(stepw *w, const surf *S)
{
    int i, j, pts[MAXC * MAXC], v[4], e[4], fwd[4] = {1, 1, 0, 0}, bs, ob;
    char buf[4096];
    size_t k = 0;
    for (j = 0; j < S->nv; j++) {
        for (i = 0; i < S->nu; i++) {
            const double *x = S->x[i + j * S->nu];
            pts[i + j * S->nu] = sw_pt(w, x[0], x[1], x[2]);
        }
    }
    /* control_points_list: nu rows of nv points (row i along v) */
    k += (size_t)snprintf(buf + k, sizeof buf - k, "B_SPLINE_SURFACE_WITH_KNOTS('',%d,%d,(", S->pu,
                          S->pv);
    for (i = 0; i < S->nu; i++) {
        k += (size_t)snprintf(buf + k, sizeof buf - k, "%s(", i > 0 ? "," : "");
        for (j = 0; j < S->nv; j++) {
            k += (size_t)snprintf(buf + k, sizeof buf - k, "%s#%d", j > 0 ? "," : "",
                                  pts[i + j * S->nu]);
        }
        k += (size_t)snprintf(buf + k, sizeof buf - k, ")");
    }
    k += (size_t)snprintf(buf + k, sizeof buf - k, "),.UNSPECIFIED.,.F.,.F.,.F.,(");
    {
        /* multiplicities and distinct knots of each direction */
        int d;
        for (d = 0; d < 2; d++) {
            const double *kn = d == 0 ? S->ku : S->kv;
            int m = (d == 0 ? S->nu + S->pu : S->nv + S->pv) + 1, a, first = 1;
            char mul[512], val[1024];
            size_t km = 0, kv = 0;
            for (a = 0; a < m;) {
                int b = a;
                while (b < m && kn[b] == kn[a]) {
                    b++;
                }
                km += (size_t)snprintf(mul + km, sizeof mul - km, "%s%d", first ? "" : ",", b - a);
                kv += (size_t)snprintf(val + kv, sizeof val - kv, "%s%.17g", first ? "" : ",", kn[a]);
                first = 0;
                a = b;
            }
            (void)val;
            k += (size_t)snprintf(buf + k, sizeof buf - k, "%s%s", d > 0 ? "),(" : "", mul);
            if (d == 1) {
                /* knots after both multiplicity lists: rebuild them below */
            }
        }
        k += (size_t)snprintf(buf + k, sizeof buf - k, "),(");
        for (d = 0; d < 2; d++) {
            const double *kn = d == 0 ? S->ku : S->kv;
            int m = (d == 0 ? S->nu + S->pu : S->nv + S->pv) + 1, a, first = 1;
            for (a = 0; a < m;) {
                int b = a;
                while (b < m && kn[b] == kn[a]) {
                    b++;
                }
                k += (size_t)snprintf(buf + k, sizeof buf - k, "%s%.17g", first ? "" : ",", kn[a]);
                first = 0;
                a = b;
            }
            k += (size_t)snprintf(buf + k, sizeof buf - k, "%s", d == 0 ? "),(" : "");
        }
        k += (size_t)snprintf(buf + k, sizeof buf - k, "),.UNSPECIFIED.)");
    }
    bs = sw_add(w, "%s", buf);
    /* corners and the boundary curves (u = 0, v = 0, u = 1, v = 1 rows) */
    {
        const int ci[4] = {0, S->nu - 1, S->nu - 1 + (S->nv - 1) * S->nu, (S->nv - 1) * S->nu};
        for (i = 0; i < 4; i++) {
            v[i] = sw_add(w, "VERTEX_POINT('',#%d)", pts[ci[i]]);
        }
        for (i = 0; i < 4; i++) {
            /* edge i: 0 along u at v = 0, 1 along v at u = 1, 2 along u at v = 1, 3 along
             * v at u = 0; edges 2 and 3 run backwards in the loop */
            int n = (i % 2 == 0) ? S->nu : S->nv, p = (i % 2 == 0) ? S->pu : S->pv, q, a, first = 1;
            const double *kn = (i % 2 == 0) ? S->ku : S->kv;
            size_t kk = 0;
            char cb[4096];
            int from = i == 0 ? v[0] : i == 1 ? v[1] : i == 2 ? v[3] : v[0];
            int to = i == 0 ? v[1] : i == 1 ? v[2] : i == 2 ? v[2] : v[3];
            kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "B_SPLINE_CURVE_WITH_KNOTS('',%d,(", p);
            for (q = 0; q < n; q++) {
                int idx = i == 0 ? q : i == 1 ? S->nu - 1 + q * S->nu
                                   : i == 2 ? q + (S->nv - 1) * S->nu : q * S->nu;
                kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "%s#%d", q > 0 ? "," : "", pts[idx]);
            }
            kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "),.UNSPECIFIED.,.F.,.F.,(");
            for (a = 0; a < n + p + 1;) {
                int b = a;
                while (b < n + p + 1 && kn[b] == kn[a]) {
                    b++;
                }
                kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "%s%d", first ? "" : ",", b - a);
                first = 0;
                a = b;
            }
            kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "),(");
            first = 1;
            for (a = 0; a < n + p + 1;) {
                int b = a;
                while (b < n + p + 1 && kn[b] == kn[a]) {
                    b++;
                }
                kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "%s%.17g", first ? "" : ",", kn[a]);
                first = 0;
                a = b;
            }
            kk += (size_t)snprintf(cb + kk, sizeof cb - kk, "),.UNSPECIFIED.)");
            {
                int c = sw_add(w, "%s", cb);
                e[i] = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", from, to, c);
            }
        }
    }
    ob = sw_bound(w, e, fwd, 4, 1);
    return sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.T.)", ob, bs);
}

/* A quarter cylinder R, length L about z (angles 0..90 degrees); returns the face. */
static int sw_cylinder_face(stepw *w, double R, double L)
{
    int ax = sw_ax(w, 0, 0, 0, 0, 0, 1, 1, 0, 0), top = sw_ax(w, 0, 0, L, 0, 0, 1, 1, 0, 0);
    int cyl = sw_add(w, "CYLINDRICAL_SURFACE('',#%d,%.17g)", ax, R);
    double p[4][3] = {{R, 0, 0}, {0, R, 0}, {0, R, L}, {R, 0, L}};
    int v[4], e[4], fwd[4] = {1, 1, 0, 0}, i, c0, c1;
    for (i = 0; i < 4; i++) {
        v[i] = sw_vertex(w, p[i][0], p[i][1], p[i][2]);
    }
    c0 = sw_add(w, "CIRCLE('',#%d,%.17g)", ax, R);
    c1 = sw_add(w, "CIRCLE('',#%d,%.17g)", top, R);
    e[0] = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", v[0], v[1], c0);
    e[1] = sw_line_edge(w, v[1], v[2], p[1], p[2]);
    e[2] = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", v[3], v[2], c1);
    e[3] = sw_line_edge(w, v[0], v[3], p[0], p[3]);
    return sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.T.)", sw_bound(w, e, fwd, 4, 1), cyl);
}

/* A sheet bracket's mid surface: flange 50 x 40 in z = 0 (x 0..50), a 90 degree bend of
 * radius 5 about the line x = 50, z = 5 (parallel to y), and a 30 mm leg up at x = 55.
 * Neighbouring faces share their EDGE_CURVEs; the shell is consistently oriented (normals
 * +z on the flange, towards the inside of the L elsewhere). Areas 2000, 5 pi / 2 * 40,
 * 1200. */
static void sw_bracket(stepw *w, int faces[3])
{
    double a[3] = {0, 0, 0}, b[3] = {50, 0, 0}, c[3] = {50, 40, 0}, d[3] = {0, 40, 0};
    double e0[3] = {55, 0, 5}, e1[3] = {55, 40, 5}, f0[3] = {55, 0, 35}, f1[3] = {55, 40, 35};
    int va = sw_vertex(w, a[0], a[1], a[2]), vb = sw_vertex(w, b[0], b[1], b[2]);
    int vc = sw_vertex(w, c[0], c[1], c[2]), vd = sw_vertex(w, d[0], d[1], d[2]);
    int ve0 = sw_vertex(w, e0[0], e0[1], e0[2]), ve1 = sw_vertex(w, e1[0], e1[1], e1[2]);
    int vf0 = sw_vertex(w, f0[0], f0[1], f0[2]), vf1 = sw_vertex(w, f1[0], f1[1], f1[2]);
    int ab = sw_line_edge(w, va, vb, a, b), bc = sw_line_edge(w, vb, vc, b, c);
    int cd = sw_line_edge(w, vc, vd, c, d), da = sw_line_edge(w, vd, va, d, a);
    /* bend: cylinder axis through (50, 0, 5) along +y, x axis towards -z */
    int bax0 = sw_ax(w, 50, 0, 5, 0, -1, 0, 0, 0, -1), bax1 = sw_ax(w, 50, 40, 5, 0, -1, 0, 0, 0, -1);
    int cyl = sw_add(w, "CYLINDRICAL_SURFACE('',#%d,5.)", bax0);
    int arc0 = sw_add(w, "CIRCLE('',#%d,5.)", bax0), arc1 = sw_add(w, "CIRCLE('',#%d,5.)", bax1);
    int be0 = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", vb, ve0, arc0);
    int be1 = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", vc, ve1, arc1);
    int ee = sw_line_edge(w, ve0, ve1, e0, e1);
    int l0 = sw_line_edge(w, ve0, vf0, e0, f0), l1 = sw_line_edge(w, vf0, vf1, f0, f1);
    int l2 = sw_line_edge(w, ve1, vf1, e1, f1);
    int pax = sw_ax(w, 0, 0, 0, 0, 0, 1, 1, 0, 0), pl = sw_add(w, "PLANE('',#%d)", pax);
    int lax = sw_ax(w, 55, 0, 0, 1, 0, 0, 0, 1, 0), pl2 = sw_add(w, "PLANE('',#%d)", lax);
    {
        int e[4] = {ab, bc, cd, da}, fw[4] = {1, 1, 1, 1};
        faces[0] = sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.T.)", sw_bound(w, e, fw, 4, 1), pl);
    }
    {
        int e[4] = {be0, ee, be1, bc}, fw[4] = {1, 1, 0, 0};
        /* the cylinder's normal points away from its axis: the face's (inside the
         * bend, continuing the flange's +z) is opposite */
        faces[1] = sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.F.)", sw_bound(w, e, fw, 4, 1), cyl);
    }
    {
        int e[4] = {l0, l1, l2, ee}, fw[4] = {1, 1, 0, 0};
        faces[2] = sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.F.)", sw_bound(w, e, fw, 4, 1), pl2);
    }
}

/* A quarter cylinder face of radius R + d, 0..L along z, on an OFFSET_SURFACE by d of a
 * cylinder of radius R (an elementary CYLINDRICAL_SURFACE, or with `bspline` the same
 * quarter as a rational B_SPLINE_SURFACE_WITH_KNOTS, u round from +x to +y, v along z:
 * its normal S_u x S_v points outwards too). The edges lie on the offset. */
static int sw_offset_cylinder_face(stepw *w, double R, double d, double L, int bspline)
{
    int ax = sw_ax(w, 0, 0, 0, 0, 0, 1, 1, 0, 0), top = sw_ax(w, 0, 0, L, 0, 0, 1, 1, 0, 0);
    double Q = R + d, p[4][3] = {{Q, 0, 0}, {0, Q, 0}, {0, Q, L}, {Q, 0, L}};
    int v[4], e[4], fwd[4] = {1, 1, 0, 0}, i, c0, c1, basis, off;
    if (bspline) {
        double c[3][2] = {{R, 0}, {R, R}, {0, R}};
        int q[3][2];
        for (i = 0; i < 3; i++) {
            q[i][0] = sw_pt(w, c[i][0], c[i][1], 0);
            q[i][1] = sw_pt(w, c[i][0], c[i][1], L);
        }
        basis = sw_add(w, "(BOUNDED_SURFACE()B_SPLINE_SURFACE(2,1,((#%d,#%d),(#%d,#%d),(#%d,#%d)),"
                          ".UNSPECIFIED.,.F.,.F.,.F.)B_SPLINE_SURFACE_WITH_KNOTS((3,3),(2,2),"
                          "(0.,1.),(0.,1.),.UNSPECIFIED.)GEOMETRIC_REPRESENTATION_ITEM()"
                          "RATIONAL_B_SPLINE_SURFACE(((1.,1.),(%.17g,%.17g),(1.,1.)))"
                          "REPRESENTATION_ITEM('')SURFACE())",
                       q[0][0], q[0][1], q[1][0], q[1][1], q[2][0], q[2][1], sqrt(0.5), sqrt(0.5));
    } else {
        basis = sw_add(w, "CYLINDRICAL_SURFACE('',#%d,%.17g)", ax, R);
    }
    off = sw_add(w, "OFFSET_SURFACE('',#%d,%.17g,.F.)", basis, d);
    for (i = 0; i < 4; i++) {
        v[i] = sw_vertex(w, p[i][0], p[i][1], p[i][2]);
    }
    c0 = sw_add(w, "CIRCLE('',#%d,%.17g)", ax, fabs(Q));
    c1 = sw_add(w, "CIRCLE('',#%d,%.17g)", top, fabs(Q));
    e[0] = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", v[0], v[1], c0);
    e[1] = sw_line_edge(w, v[1], v[2], p[1], p[2]);
    e[2] = sw_add(w, "EDGE_CURVE('',#%d,#%d,#%d,.T.)", v[3], v[2], c1);
    e[3] = sw_line_edge(w, v[0], v[3], p[0], p[3]);
    return sw_add(w, "ADVANCED_FACE('',(#%d),#%d,.T.)", sw_bound(w, e, fwd, 4, 1), off);
}

/* The offset fixtures (written after the others: their files are new). */
static void step_offset_fixtures(const char *dir)
{
    stepw w;
    int ctx, rep, f[4];
    sw_begin(&w, "offset.stp",
             "offset: quarter cylinders, 400 mm long, on OFFSET_SURFACEs by 2 mm: of a "
             "CYLINDRICAL_SURFACE R 300 (exact) and of the same quarter as a rational B-spline "
             "(approximated). Areas 302 pi / 2 * 400 mm2 each.");
    ctx = sw_context(&w, 0);
    f[0] = sw_offset_cylinder_face(&w, 300, 2, 400, 0);
    f[1] = sw_offset_cylinder_face(&w, 300, 2, 400, 1);
    rep = sw_surface_model(&w, f, 2, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "offset panels", rep);
    sw_end(&w, dir, "offset.stp");
    printf("offset.stp: areas %.9f mm2 each\n", 302 * M_PI / 2 * 400);

    sw_begin(&w, "offset_refused.stp",
             "offset_refused: quarter cylinders R 3 offset by -5 mm (through the axis: the "
             "offset intersects itself), elementary and B-spline. Both faces refused.");
    ctx = sw_context(&w, 0);
    f[0] = sw_offset_cylinder_face(&w, 3, -5, 10, 0);
    f[1] = sw_offset_cylinder_face(&w, 3, -5, 10, 1);
    rep = sw_surface_model(&w, f, 2, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "refused offsets", rep);
    sw_end(&w, dir, "offset_refused.stp");
    printf("offset_refused.stp: two faces refused\n");
}

static void step_fixtures(const char *dir)
{
    stepw w;
    int ctx, rep, f[3];
    static surf S;
    sw_begin(&w, "plate.stp", "plate: 40 x 30 mm rectangle in z = 0. Area 1200 mm2.");
    ctx = sw_context(&w, 0);
    f[0] = sw_plate(&w, 40, 30, 0, 0, 0);
    rep = sw_surface_model(&w, f, 1, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "plate", rep);
    sw_end(&w, dir, "plate.stp");
    printf("plate.stp: area 1200 mm2\n");

    sw_begin(&w, "plate_hole_inch.stp",
             "plate_hole_inch: 4 x 3 inch plate with a 1 inch hole at (2, 1.5), inch units. "
             "Area (12 - pi / 4) * 645.16 mm2.");
    ctx = sw_context(&w, 1);
    f[0] = sw_plate(&w, 4, 3, 0.5, 2, 1.5);
    rep = sw_surface_model(&w, f, 1, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "plate with hole", rep);
    sw_end(&w, dir, "plate_hole_inch.stp");
    printf("plate_hole_inch.stp: area %.9f mm2\n", (12 - M_PI / 4) * 645.16);

    sw_begin(&w, "cylinder.stp",
             "cylinder: quarter cylinder R = 300 mm, 400 mm long. Area R pi / 2 L.");
    ctx = sw_context(&w, 0);
    f[0] = sw_cylinder_face(&w, 300, 400);
    rep = sw_surface_model(&w, f, 1, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "cylinder panel", rep);
    sw_end(&w, dir, "cylinder.stp");
    printf("cylinder.stp: area %.9f mm2\n", 300 * M_PI / 2 * 400);

    make_hood(&S);
    sw_begin(&w, "hood_bspline.stp",
             "hood_bspline: the hood of fixtures/iges/hood.igs as a B_SPLINE_SURFACE_WITH_KNOTS "
             "bounded by its four boundary curves.");
    ctx = sw_context(&w, 0);
    f[0] = sw_bspline_face(&w, &S);
    rep = sw_surface_model(&w, f, 1, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "hood", rep);
    sw_end(&w, dir, "hood_bspline.stp");
    printf("hood_bspline.stp: area %.9f mm2 (Gauss-Legendre 48)\n", area_gl(&S, 48));

    sw_begin(&w, "bracket.stp",
             "bracket: sheet bracket mid surface, flange 50 x 40, bend R 5 (90 degrees), leg 30 x "
             "40; shared edges. Areas 2000, 100 pi, 1200 mm2.");
    ctx = sw_context(&w, 0);
    sw_bracket(&w, f);
    rep = sw_surface_model(&w, f, 3, ctx, "MANIFOLD_SURFACE_SHAPE_REPRESENTATION");
    sw_product(&w, "bracket", rep);
    sw_end(&w, dir, "bracket.stp");
    printf("bracket.stp: areas 2000, %.9f, 1200 mm2\n", 100 * M_PI);

    sw_begin(&w, "assembly.stp",
             "assembly: two placed instances (MAPPED_ITEM) of a 40 x 30 mm plate, at x = 100 "
             "and rotated 90 degrees about z at z = 50. Areas 1200 mm2 each.");
    ctx = sw_context(&w, 0);
    f[0] = sw_plate(&w, 40, 30, 0, 0, 0);
    {
        int origin = sw_ax(&w, 0, 0, 0, 0, 0, 1, 1, 0, 0);
        int shell = sw_add(&w, "OPEN_SHELL('',(#%d))", f[0]);
        int model = sw_add(&w, "SHELL_BASED_SURFACE_MODEL('',(#%d))", shell);
        int part = sw_add(&w, "SHAPE_REPRESENTATION('plate',(#%d,#%d),#%d)", model, origin, ctx);
        int map = sw_add(&w, "REPRESENTATION_MAP(#%d,#%d)", origin, part);
        int t1 = sw_ax(&w, 100, 0, 0, 0, 0, 1, 1, 0, 0), t2 = sw_ax(&w, 0, 0, 50, 0, 0, 1, 0, 1, 0);
        int m1 = sw_add(&w, "MAPPED_ITEM('',#%d,#%d)", map, t1);
        int m2 = sw_add(&w, "MAPPED_ITEM('',#%d,#%d)", map, t2);
        rep = sw_add(&w, "SHAPE_REPRESENTATION('assembly',(#%d,#%d,#%d),#%d)", m1, m2, origin, ctx);
        sw_product(&w, "assembly", rep);
    }
    sw_end(&w, dir, "assembly.stp");
    printf("assembly.stp: two faces of 1200 mm2\n");
}

/* ---- Faces (issue 13): trimmed, projected and B-rep faces with closed-form areas ------- */

/* A growing parameter text: "%.17g," per real. */
typedef struct ptext {
    char b[8192];
    size_t n;
} ptext;

static void pt_s(ptext *t, const char *s)
{
    size_t k = strlen(s);
    if (t->n + k + 1 > sizeof t->b) {
        fprintf(stderr, "gen_fixtures: parameter text too long\n");
        exit(1);
    }
    memcpy(t->b + t->n, s, k + 1);
    t->n += k;
}

static void pt_r(ptext *t, double v)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", v);
    if (strchr(buf, '.') == NULL && strchr(buf, 'e') == NULL) {
        strcat(buf, ".");
    }
    {
        char *e = strchr(buf, 'e');
        if (e != NULL) {
            *e = 'D';
        }
    }
    pt_s(t, buf);
    pt_s(t, ",");
}

static void pt_i(ptext *t, long v)
{
    char buf[24];
    snprintf(buf, sizeof buf, "%ld,", v);
    pt_s(t, buf);
}

static void pt_end(ptext *t)
{
    if (t->n > 0 && t->b[t->n - 1] == ',') {
        t->b[t->n - 1] = ';';
    }
}

/* Entity 128 plane: corner c0, u along c1 - c0, v along c3 - c0 (bilinear). */
static void pt_plane(ptext *t, const double *c0, const double *c1, const double *c3)
{
    int i, j, k;
    pt_s(t, "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,");
    for (j = 0; j < 2; j++) {
        for (i = 0; i < 2; i++) {
            for (k = 0; k < 3; k++) {
                pt_r(t, c0[k] + i * (c1[k] - c0[k]) + j * (c3[k] - c0[k]));
            }
        }
    }
    pt_s(t, "0.,1.,0.,1.;");
}

/* Entity 126 degree-1 line from a to b (3D; z = 0 for parameter space). */
static void pt_line(ptext *t, const double *a, const double *b)
{
    int k;
    pt_s(t, "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,");
    for (k = 0; k < 3; k++) {
        pt_r(t, a[k]);
    }
    for (k = 0; k < 3; k++) {
        pt_r(t, b[k]);
    }
    pt_s(t, "0.,1.,0.,0.,1.;");
}

#define FACE_ENTS_MAX 64
static ptext face_pt[FACE_ENTS_MAX];

static void save_face_ents(const char *dir, const char *name, const char *start, ent *e,
                           int n)
{
    /* the assembler keeps each Start line's '\n' in its record: pad lines to 72 columns
     * so that it falls beyond them */
    char pad[1024];
    size_t k = 0, col = 0;
    for (; *start != '\0' && k + 80 < sizeof pad; start++) {
        if (*start == '\n') {
            while (col < 72) {
                pad[k++] = ' ';
                col++;
            }
            pad[k++] = '\n';
            col = 0;
        } else {
            pad[k++] = *start;
            col++;
        }
    }
    pad[k] = '\0';
    save_ents(dir, name, pad, e, n);
    printf("%s: %d entities\n", name, n);
}

static void face_files(const char *dir)
{
    {
        /* plate_hole: a 300 x 200 plane (u, v in [0, 1]), natural outer boundary (N1 = 0),
         * one hole: a circle of radius 40 mm at the centre, in parameter space the ellipse
         * of semi-axes 40/300, 40/200 (the 9-pole rational circle, mapped affinely, is
         * exact). Area 60000 - 1600 pi. */
        ent e[4];
        double c0[3] = {-150, -100, 0}, c1[3] = {150, -100, 0}, c3[3] = {-150, 100, 0};
        int i;
        memset(e, 0, sizeof e);
        memset(face_pt, 0, 4 * sizeof face_pt[0]);
        pt_plane(&face_pt[0], c0, c1, c3);
        pt_s(&face_pt[1], "126,8,2,1,1,0,0,");
        for (i = 0; i < 12; i++) {
            pt_r(&face_pt[1], circ9_k[i]);
        }
        for (i = 0; i < 9; i++) {
            pt_r(&face_pt[1], circ9_w(i));
        }
        for (i = 0; i < 9; i++) {
            pt_r(&face_pt[1], 0.5 + 40.0 / 300.0 * circ9[i][0]);
            pt_r(&face_pt[1], 0.5 + 40.0 / 200.0 * circ9[i][1]);
            pt_r(&face_pt[1], 0.0);
        }
        pt_s(&face_pt[1], "0.,1.,0.,0.,1.;");
        pt_s(&face_pt[2], "142,1,1,3,0,1;");
        pt_s(&face_pt[3], "144,1,0,1,0,5;");
        for (i = 0; i < 4; i++) {
            static const int ty[4] = {128, 126, 142, 144};
            static const char *const lb[4] = {"PLATE", "HOLE", "HOLE", "FACE"};
            e[i].type = ty[i];
            e[i].params = face_pt[i].b;
            e[i].label = lb[i];
        }
        save_face_ents(dir, "plate_hole.igs",
                       "plate_hole: 144 (DE 7) on the plane 300 x 200 (128 DE 1), natural\n"
                       "outer boundary, a hole of radius 40 at the centre: 142 (DE 5)\n"
                       "over a rational 126 in parameter space (DE 3).\n"
                       "Area 60000 - 1600 pi.",
                       e, 4);
        printf("plate_hole: area %.17g\n", 60000.0 - 1600.0 * M_PI);
    }
    {
        /* projected: a 90 degree cylinder panel R = 100 about the y axis (points
         * (R sin t, y, R cos t), t in [-45, 45] degrees, y in [0, 200]), trimmed by a loop
         * of model-space curves only (142 with BPTR = 0): the arc t in [-30, 30] at
         * y = 50, the generator at t = 30 up to y = 150, the arc back at y = 150 and the
         * generator down. Area R (pi / 3) 100. */
        ent e[9];
        double R = 100, c45 = sqrt(0.5), c30 = cos(M_PI / 6), s30 = 0.5;
        int i, k;
        memset(e, 0, sizeof e);
        memset(face_pt, 0, 9 * sizeof face_pt[0]);
        pt_s(&face_pt[0], "128,2,1,2,1,0,0,0,0,0,0.,0.,0.,1.,1.,1.,0.,0.,1.,1.,");
        for (k = 0; k < 2; k++) {
            pt_r(&face_pt[0], 1.0);
            pt_r(&face_pt[0], c45);
            pt_r(&face_pt[0], 1.0);
        }
        for (k = 0; k < 2; k++) {
            double y = k * 200.0;
            pt_r(&face_pt[0], -R * c45); pt_r(&face_pt[0], y); pt_r(&face_pt[0], R * c45);
            pt_r(&face_pt[0], 0.0); pt_r(&face_pt[0], y); pt_r(&face_pt[0], R / c45);
            pt_r(&face_pt[0], R * c45); pt_r(&face_pt[0], y); pt_r(&face_pt[0], R * c45);
        }
        pt_s(&face_pt[0], "0.,1.,0.,1.;");
        /* arcs: DE 3 at y = 50 from -30 to 30; DE 7 at y = 150 from 30 to -30 */
        for (k = 0; k < 2; k++) {
            ptext *t = &face_pt[k == 0 ? 1 : 3];
            double y = k == 0 ? 50.0 : 150.0, sg = k == 0 ? 1.0 : -1.0;
            pt_s(t, "126,2,2,1,0,0,0,0.,0.,0.,1.,1.,1.,1.,");
            pt_r(t, c30);
            pt_s(t, "1.,");
            pt_r(t, -sg * R * s30); pt_r(t, y); pt_r(t, R * c30);
            pt_r(t, 0.0); pt_r(t, y); pt_r(t, R / c30);
            pt_r(t, sg * R * s30); pt_r(t, y); pt_r(t, R * c30);
            pt_s(t, "0.,1.,0.,0.,0.;");
        }
        {
            double a[3] = {R * s30, 50, R * c30}, b[3] = {R * s30, 150, R * c30};
            double c[3] = {-R * s30, 150, R * c30}, d[3] = {-R * s30, 50, R * c30};
            pt_line(&face_pt[2], a, b); /* DE 5 */
            pt_line(&face_pt[4], c, d); /* DE 9 */
        }
        pt_s(&face_pt[5], "102,4,3,5,7,9;");   /* DE 11 */
        pt_s(&face_pt[6], "142,0,1,0,11,2;");  /* DE 13: model space only */
        pt_s(&face_pt[7], "144,1,1,0,13;");    /* DE 15 */
        for (i = 0; i < 8; i++) {
            static const int ty[8] = {128, 126, 126, 126, 126, 102, 142, 144};
            static const char *const lb[8] = {"PANEL", "ARC1", "LINE1", "ARC2", "LINE2",
                                              "LOOP", "LOOP", "FACE"};
            e[i].type = ty[i];
            e[i].params = face_pt[i].b;
            e[i].label = lb[i];
        }
        save_face_ents(dir, "projected.igs",
                       "projected: 144 (DE 15) on a 90 degree cylinder panel R 100\n"
                       "(128 DE 1); its outer loop 142 (DE 13) has only a model-space\n"
                       "curve: the 102 (DE 11) of two arcs and two lines.\n"
                       "Area 100 R pi / 3.",
                       e, 8);
        printf("projected: area %.17g\n", 100.0 * R * M_PI / 3.0);
    }
    {
        /* brep_box: a closed box 100 x 60 x 40 as a manifold solid B-rep: 186 -> 514 (six
         * faces) -> 510 on 128 planes -> 508 loops of 504 edges (twelve 126 lines) with
         * 502 vertices. The top face's loop carries parameter-space curves; the others are
         * projected. The bottom face's loop is listed clockwise (it is re-oriented). */
        static const int corner[6][4] = {
            {0, 2, 3, 1}, /* z = 0, seen from below (outward -z) */
            {4, 5, 7, 6}, /* z = 40 (top) */
            {0, 1, 5, 4}, /* y = 0 */
            {2, 6, 7, 3}, /* y = 60 */
            {0, 4, 6, 2}, /* x = 0 */
            {1, 3, 7, 5}, /* x = 100 */
        };
        double V[8][3];
        int edges[12][2], ne = 0, f, i, k, n;
        ent e[FACE_ENTS_MAX];
        /* DE layout: 1 186, 3 514, 5 502, 7 504, 9..31 edge curves (12), then per face
         * 128, 508, 510 (DE 33 + 6 f, +2, +4), then the top face's 4 pcurves. */
        int de_curve0 = 9, de_face0 = 33, de_pc0 = 33 + 36;
        memset(e, 0, sizeof e);
        memset(face_pt, 0, sizeof face_pt);
        for (i = 0; i < 8; i++) {
            V[i][0] = (i & 1) ? 100 : 0;
            V[i][1] = (i & 2) ? 60 : 0;
            V[i][2] = (i & 4) ? 40 : 0;
        }
        for (i = 0; i < 8; i++) {
            for (k = 0; k < 3; k++) {
                int j = i | (1 << k);
                if (j != i) {
                    edges[ne][0] = i;
                    edges[ne][1] = j;
                    ne++;
                }
            }
        }
        pt_s(&face_pt[0], "186,3,1,0;");
        pt_s(&face_pt[1], "514,6,");
        for (f = 0; f < 6; f++) {
            pt_i(&face_pt[1], de_face0 + 6 * f + 4);
            pt_i(&face_pt[1], 1);
        }
        pt_end(&face_pt[1]);
        pt_s(&face_pt[2], "502,8,");
        for (i = 0; i < 8; i++) {
            for (k = 0; k < 3; k++) {
                pt_r(&face_pt[2], V[i][k]);
            }
        }
        pt_end(&face_pt[2]);
        pt_s(&face_pt[3], "504,12,");
        for (i = 0; i < 12; i++) {
            pt_i(&face_pt[3], de_curve0 + 2 * i);
            pt_i(&face_pt[3], 5);
            pt_i(&face_pt[3], edges[i][0] + 1);
            pt_i(&face_pt[3], 5);
            pt_i(&face_pt[3], edges[i][1] + 1);
        }
        pt_end(&face_pt[3]);
        for (i = 0; i < 12; i++) {
            pt_line(&face_pt[4 + i], V[edges[i][0]], V[edges[i][1]]);
        }
        n = 16;
        for (f = 0; f < 6; f++) {
            const int *c = corner[f];
            int order[4], m;
            pt_plane(&face_pt[n], V[c[0]], V[c[1]], V[c[3]]);
            for (m = 0; m < 4; m++) {
                order[m] = f == 0 ? c[(4 - m) % 4] : c[m]; /* bottom: clockwise */
            }
            pt_s(&face_pt[n + 1], "508,4,");
            for (m = 0; m < 4; m++) {
                int a = order[m], b = order[(m + 1) % 4], ei;
                for (ei = 0; ei < 12; ei++) {
                    if ((edges[ei][0] == a && edges[ei][1] == b) ||
                        (edges[ei][0] == b && edges[ei][1] == a)) {
                        break;
                    }
                }
                pt_i(&face_pt[n + 1], 0);
                pt_i(&face_pt[n + 1], 7);
                pt_i(&face_pt[n + 1], ei + 1);
                pt_i(&face_pt[n + 1], edges[ei][0] == a ? 1 : 0);
                if (f == 1) {
                    pt_i(&face_pt[n + 1], 1);
                    pt_i(&face_pt[n + 1], 0);
                    pt_i(&face_pt[n + 1], de_pc0 + 2 * m);
                } else {
                    pt_i(&face_pt[n + 1], 0);
                }
            }
            pt_end(&face_pt[n + 1]);
            pt_s(&face_pt[n + 2], "510,");
            pt_i(&face_pt[n + 2], de_face0 + 6 * f);
            pt_s(&face_pt[n + 2], "1,1,");
            pt_i(&face_pt[n + 2], de_face0 + 6 * f + 2);
            pt_end(&face_pt[n + 2]);
            n += 3;
        }
        /* top face pcurves (u, v of its plane: corner c0 = (0,0), c1 = (1,0), c3 =
         * (0,1)), each along its edge's model direction */
        {
            static const double uv[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
            const int *c = corner[1];
            int m;
            for (m = 0; m < 4; m++) {
                int a = c[m], b = c[(m + 1) % 4], ei;
                for (ei = 0; ei < 12; ei++) {
                    if (edges[ei][0] == a && edges[ei][1] == b) {
                        break;
                    }
                }
                if (ei < 12) {
                    pt_line(&face_pt[n + m], uv[m], uv[(m + 1) % 4]);
                } else {
                    pt_line(&face_pt[n + m], uv[(m + 1) % 4], uv[m]);
                }
            }
            n += 4;
        }
        for (i = 0; i < n; i++) {
            int ty = atoi(face_pt[i].b);
            e[i].type = ty;
            e[i].form = (ty == 502 || ty == 504 || ty == 508 || ty == 510 || ty == 514) ? 1 : 0;
            e[i].params = face_pt[i].b;
            e[i].label = "BOX";
        }
        save_face_ents(dir, "brep_box.igs",
                       "brep_box: a box 100 x 60 x 40 as a manifold solid B-rep 186\n"
                       "(DE 1), shell 514 (DE 3), six 510 faces on 128 planes, 508\n"
                       "loops, 504 edges (twelve 126 lines), 502 vertices; the top\n"
                       "face has parameter curves. Faces 6000, 6000, 4000, 4000,\n"
                       "2400, 2400 (total 24800).",
                       e, n);
    }
}

/* ---- Fixtures of the other surface and curve entities (issue 13) -------------------------
 * Each file holds one surface type (or a family: 120 over several generatrices, 122 over
 * several directrices) with exact, known geometry; tests/t_iges_geom.c checks points
 * against the analytic surface and areas against the closed forms quoted in
 * fixtures/README.md. */


static char *fmt(const char *f, ...)
{
    static char pool[64][2048];
    static int next;
    char *b = pool[next++ % 64];
    va_list ap;
    va_start(ap, f);
    vsnprintf(b, 2048, f, ap);
    va_end(ap);
    return b;
}

/* save_ents with every Start line but the last padded to 72 columns (the assembler splits
 * the Start text at its line ends, which must fall in column 73). */
static void save_geom(const char *dir, const char *name, const char *start, const ent *e, int n)
{
    char buf[1024];
    size_t o = 0, col = 0;
    const char *p;
    for (p = start; *p != '\0' && o + 80 < sizeof buf; p++) {
        if (*p == '\n') {
            while (col < 72) {
                buf[o++] = ' ';
                col++;
            }
            col = 0;
        } else {
            col++;
        }
        buf[o++] = *p;
    }
    buf[o] = '\0';
    save_ents(dir, name, buf, e, n);
}

static void geom_files(const char *dir)
{
    const double pi = M_PI;
    {
        /* 108 form 1 bounded by a 106 form 63 rectangle at z = 10; 108 form 0 unbounded. */
        ent e[3] = {
            {106, 63, 0, "106,1,5,10.,-100.,-50.,100.,-50.,100.,50.,-100.,50.,-100.,-50.;",
             "RECT"},
            {108, 1, 0, "108,0.,0.,1.,10.,1,0.,0.,10.,0.;", "BOUNDED"},
            {108, 0, 0, "108,0.,0.,1.,10.,0,0.,0.,0.,0.;", "UNBOUND"}};
        save_geom(dir, "g108_plane.igs",
                  "g108_plane: 108 form 1 (DE 3) z = 10 bounded by the 106 form 63\n"
                  "rectangle 200 x 100 (DE 1); 108 form 0 (DE 5), the same plane\n"
                  "unbounded.",
                  e, 3);
    }
    {
        /* 114: x = u + u^2/2, y = v + v^3/10, z = x / 5; u in 0..2 (two patches), v in 0..3. */
        char buf[8192];
        int i, j, c, n = 0;
        n += snprintf(buf + n, sizeof buf - (size_t)n, "114,3,0,2,1,0.,1.,2.,0.,3.,");
        for (i = 0; i <= 2; i++) {
            for (j = 0; j <= 1; j++) {
                double q[48];
                memset(q, 0, sizeof q);
                if (i < 2 && j < 1) {
                    q[0] = i + 0.5 * i * i; /* x: A */
                    q[1] = 1 + i;           /* B s */
                    q[2] = 0.5;             /* C s^2 */
                    q[16 + 4] = 1;          /* y: t */
                    q[16 + 12] = 0.1;       /* y: t^3 */
                    for (c = 0; c < 16; c++) {
                        q[32 + c] = 0.2 * q[c];
                    }
                }
                for (c = 0; c < 48; c++) {
                    n += snprintf(buf + n, sizeof buf - (size_t)n, "%.17g%s", q[c],
                                  (i == 2 && j == 1 && c == 47) ? ";" : ",");
                }
            }
        }
        {
            ent e[1] = {{114, 0, 0, buf, "SPLINE"}};
            save_geom(dir, "g114_spline.igs",
                  "g114_spline: 114 (DE 1), bicubic power form, 2 x 1 patches: x = u\n"
                  "+ u^2/2, y = v + v^3/10, z = x/5, u in 0..2, v in 0..3.",
                      e, 1);
        }
    }
    {
        /* 118 between two coaxial 100 arcs of 120 degrees: r 30 at z 0, r 50 at z 40. */
        ent e[4] = {
            {100, 0, 0, fmt("100,0.,0.,0.,30.,0.,%.17g,%.17g;", 30 * cos(2 * pi / 3), 30 * sin(2 * pi / 3)),
             "ARC30"},
            {100, 0, 0, fmt("100,40.,0.,0.,50.,0.,%.17g,%.17g;", 50 * cos(2 * pi / 3), 50 * sin(2 * pi / 3)),
             "ARC50"},
            {118, 1, 0, "118,1,3,0,0;", "RULED1"},
            {118, 0, 0, "118,1,3,0,0;", "RULED0"}};
        save_geom(dir, "g118_ruled.igs",
                  "g118_ruled: 118 form 1 (DE 5) and form 0 (DE 7) between the 100\n"
                  "arcs r 30 at z 0 (DE 1) and r 50 at z 40 (DE 3), 0..120 degrees: a\n"
                  "cone frustum.",
                  e, 4);
    }
    {
        /* 120 cone: the line (20,0,0)-(60,0,30) about z, 0..270 degrees. */
        ent e[4] = {{110, 0, 0, "110,0.,0.,0.,0.,0.,1.;", "AXIS"},
                    {110, 0, 0, "110,20.,0.,0.,60.,0.,30.;", "LINE"},
                    {120, 0, 0, fmt("120,1,3,0.,%.17g;", 1.5 * pi), "CONE"},
                    {144, 0, 0, "144,5,0,0,0;", "FACE"}};
        save_geom(dir, "g120_cone.igs",
                  "g120_cone: 120 (DE 5) of the 110 line (20,0,0)-(60,0,30) (DE 3)\n"
                  "about the z axis (DE 1), 0..270 degrees: a cone frustum patch;\n"
                  "144 (DE 7) on it with its natural boundary.",
                  e, 4);
    }
    {
        /* 120 torus: a 100 half circle centre (80, 0, 0) r 20 in the xz plane (124 turns
         * the arc's xy plane into xz), about z, 0..90 degrees. */
        ent e[4] = {{110, 0, 0, "110,0.,0.,0.,0.,0.,1.;", "AXIS"},
                    {124, 0, 0, "124,1.,0.,0.,0.,0.,0.,-1.,0.,0.,1.,0.,0.;", "TOXZ"},
                    {100, 0, 3, "100,0.,80.,0.,80.,-20.,80.,20.;", "TUBE"},
                    {120, 0, 0, fmt("120,1,5,0.,%.17g;", pi / 2), "TORUS"}};
        save_geom(dir, "g120_torus.igs",
                  "g120_torus: 120 (DE 7) of the 100 half circle r 20 about (80,0,0)\n"
                  "in the xz plane (DE 5 under 124 DE 3) about z (DE 1), 0..90\n"
                  "degrees: a torus patch.",
                  e, 4);
    }
    {
        /* 120 prolate spheroid: the 104 ellipse x^2/30^2 + y^2/50^2 = 1 (x >= 0) turned
         * into the xz plane, about z, a full turn. */
        ent e[4] = {{110, 0, 0, "110,0.,0.,0.,0.,0.,1.;", "AXIS"},
                    {124, 0, 0, "124,1.,0.,0.,0.,0.,0.,-1.,0.,0.,1.,0.,0.;", "TOXZ"},
                    {104, 1, 3, "104,2500.,0.,900.,0.,0.,-2250000.,0.,0.,-50.,0.,50.;", "ELLIPSE"},
                    {120, 0, 0, fmt("120,1,5,0.,%.17g;", 2 * pi), "SPHEROID"}};
        save_geom(dir, "g120_spheroid.igs",
                  "g120_spheroid: 120 (DE 7) of the 104 half ellipse a 30, c 50 (DE 5\n"
                  "under 124 DE 3, in the xz plane) about z, a full turn: a prolate\n"
                  "spheroid.",
                  e, 4);
    }
    {
        /* 120 cup: a 102 of line, quarter arc, line (the cup profile) about z. */
        ent e[7] = {{110, 0, 0, "110,0.,0.,0.,0.,0.,1.;", "AXIS"},
                    {110, 0, 0, "110,0.,0.,0.,80.,0.,0.;", "BOTTOM"},
                    {124, 0, 0, "124,1.,0.,0.,0.,0.,0.,-1.,0.,0.,1.,0.,0.;", "TOXZ"},
                    {100, 0, 5, "100,0.,80.,20.,80.,0.,100.,20.;", "CORNER"},
                    {110, 0, 0, "110,100.,0.,20.,100.,0.,60.;", "WALL"},
                    {102, 0, 0, "102,3,3,7,9;", "PROFILE"},
                    {120, 0, 0, fmt("120,1,11,0.,%.17g;", 2 * pi), "CUP"}};
        save_geom(dir, "g120_cup.igs",
                  "g120_cup: 120 (DE 13) of a 102 profile (DE 11: 110 bottom, 100\n"
                  "corner r 20 under 124, 110 wall) about z: bottom r 80, wall r 100\n"
                  "up to z 60.",
                  e, 7);
    }
    {
        /* 122 over five directrices. */
        double s0 = -1, s1 = 1.5;
        ent e[12] = {
            {100, 0, 0, "100,0.,0.,0.,40.,0.,-40.,0.;", "HALFCIRC"},
            {122, 0, 0, "122,1,40.,0.,50.;", "HALFCYL"},
            {112, 0, 0,
             "112,3,1,2,1,0.,1.,0.,1.,0.,0.,0.,0.,1.,0.,0.,0.,0.,0.,1.,1.,0.,0.,1.,2.,1.,0.,"
             "0.,0.,0.,0.;",
             "PARAB112"},
            {122, 0, 0, "122,5,0.,0.,10.;", "TAB112"},
            {106, 12, 0, "106,2,3,0.,0.,0.,30.,40.,0.,60.,0.,0.;", "POLY"},
            {122, 0, 0, "122,9,0.,0.,20.;", "TAB106"},
            {104, 3, 0, "104,1.,0.,0.,0.,-40.,0.,0.,-20.,10.,40.,40.;", "PARAB104"},
            {122, 0, 0, "122,13,-20.,10.,5.;", "TAB104P"},
            {104, 2, 0,
             fmt("104,4.,0.,-9.,0.,0.,-36.,0.,%.17g,%.17g,%.17g,%.17g;", 3 * cosh(s0),
                 2 * sinh(s0), 3 * cosh(s1), 2 * sinh(s1)),
             "HYPERB"},
            {122, 0, 0, fmt("122,17,%.17g,%.17g,7.;", 3 * cosh(s0), 2 * sinh(s0)), "TAB104H"},
            {126, 0, 0, "126,1,1,1,0,1,0,0.,0.,1.,1.,1.,1.,0.,0.,0.,0.,100.,0.,0.,1.,0.,0.,1.;",
             "LINE126"},
            {122, 0, 0, "122,21,0.,0.,30.;", "TAB126"}};
        save_geom(dir, "g122_tabulated.igs",
                  "g122_tabulated: 122 over a 100 half circle r 40 (DE 3, height 50),\n"
                  "a 112 parabola y = x^2 (DE 7, 10), a 106 polyline (DE 11, 20), a\n"
                  "104 parabola y = x^2/40 (DE 15, 5), a 104 hyperbola x^2/9 - y^2/4\n"
                  "= 1 (DE 19, 7), a 126 line (DE 23, 30).",
                  e, 12);
    }
    {
        /* 140 offset (5 mm outwards) of a quarter cylinder r 100 about z (128, DE 1);
         * 130 offset (5 mm) of a 100 half circle r 50. */
        ent e[4] = {
            {128, 0, 0,
             fmt("128,2,1,2,1,0,0,0,0,0,0.,0.,0.,1.,1.,1.,0.,0.,1.,1.,1.,%.17g,1.,1.,%.17g,1.,"
                 "100.,0.,0.,100.,100.,0.,0.,100.,0.,100.,0.,50.,100.,100.,50.,0.,100.,50.,"
                 "0.,1.,0.,1.;",
                 sqrt(0.5), sqrt(0.5)),
             "QCYL"},
            {140, 0, 0, "140,1.,0.,0.,5.,1;", "OFFSET"},
            {100, 0, 0, "100,0.,0.,0.,50.,0.,-50.,0.;", "HALFCIRC"},
            {130, 0, 0, fmt("130,5,1,0,0,0,5.,0.,0.,0.,0.,0.,1.,0.,%.17g;", pi), "OFFCURVE"}};
        save_geom(dir, "g140_offset.igs",
                  "g140_offset: 140 (DE 3) offsetting the quarter cylinder r 100, 50\n"
                  "high (128 DE 1) by 5 mm outwards; 130 (DE 7) offsetting the 100\n"
                  "half circle r 50 (DE 5) by 5 mm in its plane.",
                  e, 4);
    }
    {
        ent e[4] = {{116, 0, 0, "116,0.,0.,5.,0;", "LOC"},
                    {123, 0, 0, "123,0.,0.,1.;", "NORMAL"},
                    {123, 0, 0, "123,1.,0.,0.;", "REFDIR"},
                    {190, 1, 0, "190,1,3,5;", "PLANE"}};
        save_geom(dir, "g190_plane.igs",
                  "g190_plane: 190 form 1 (DE 7): the plane z = 5 (location DE 1,\n"
                  "normal DE 3, reference direction DE 5), unbounded.",
                  e, 4);
    }
    {
        ent e[4] = {{116, 0, 0, "116,0.,0.,0.,0;", "LOC"},
                    {123, 0, 0, "123,0.,0.,1.;", "AXIS"},
                    {123, 0, 0, "123,1.,0.,0.;", "REFDIR"},
                    {192, 1, 0, "192,1,3,25.,5;", "CYL"}};
        save_geom(dir, "g192_cylinder.igs",
                  "g192_cylinder: 192 form 1 (DE 7): radius 25 about the z axis, unbounded.", e,
                  4);
    }
    {
        ent e[4] = {{116, 0, 0, "116,0.,0.,0.,0;", "LOC"},
                    {123, 0, 0, "123,0.,0.,1.;", "AXIS"},
                    {123, 0, 0, "123,1.,0.,0.;", "REFDIR"},
                    {194, 1, 0, "194,1,3,10.,30.,5;", "CONE"}};
        save_geom(dir, "g194_cone.igs",
                  "g194_cone: 194 form 1 (DE 7): radius 10 at the origin, semi-angle\n"
                  "30 degrees, about the z axis, unbounded.",
                  e, 4);
    }
    {
        ent e[5] = {{116, 0, 0, "116,10.,20.,30.,0;", "CENTRE"},
                    {123, 0, 0, "123,0.,0.,1.;", "AXIS"},
                    {123, 0, 0, "123,1.,0.,0.;", "REFDIR"},
                    {196, 1, 0, "196,1,25.,3,5;", "SPHERE1"},
                    {196, 0, 0, "196,1,25.;", "SPHERE0"}};
        save_geom(dir, "g196_sphere.igs",
                  "g196_sphere: 196 form 1 (DE 7) and form 0 (DE 9): radius 25 about\n"
                  "(10, 20, 30).",
                  e, 5);
    }
    {
        ent e[5] = {{116, 0, 0, "116,0.,0.,0.,0;", "CENTRE"},
                    {123, 0, 0, "123,0.,0.,1.;", "AXIS"},
                    {123, 0, 0, "123,1.,0.,0.;", "REFDIR"},
                    {198, 1, 0, "198,1,3,50.,10.,5;", "TORUS1"},
                    {198, 0, 0, "198,1,3,50.,10.;", "TORUS0"}};
        save_geom(dir, "g198_torus.igs",
                  "g198_torus: 198 form 1 (DE 7) and form 0 (DE 9): major radius 50,\n"
                  "minor radius 10 about the z axis.",
                  e, 5);
    }
}

/* ---- Issue 16's failure classes of the robust development (helper devmesh) ------------- */

/* Largest / smallest area speed |Su x Sv| over a 201 x 201 parameter sample. */
static double speed_ratio(const surf *S)
{
    double lo = 1e300, hi = 0;
    int i, j;
    for (i = 0; i <= 200; i++) {
        for (j = 0; j <= 200; j++) {
            double P[3], Su[3], Sv[3], n[3], a;
            eval(S, S->u0 + (S->u1 - S->u0) * (0.0025 + 0.995 * i / 200.0),
                 S->v0 + (S->v1 - S->v0) * (0.0025 + 0.995 * j / 200.0), P, Su, Sv);
            n[0] = Su[1] * Sv[2] - Su[2] * Sv[1];
            n[1] = Su[2] * Sv[0] - Su[0] * Sv[2];
            n[2] = Su[0] * Sv[1] - Su[1] * Sv[0];
            a = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            lo = fmin(lo, a);
            hi = fmax(hi, a);
        }
    }
    return lo > 0 ? hi / lo : 0;
}

/* A degree-5 patch 200 x 160 mm, gently domed (18 mm), whose parametric speed varies
 * about 1000x in area: control points in geometric progression towards u = 0 and v = 0
 * and interior knots clustered there (a CATIA V4 style parametrisation). */
static void make_speed(surf *S)
{
    static const double kin[4] = {0.004, 0.02, 0.08, 0.3};
    static const double bump[10] = {0, 0.15, 0.4, 0.7, 0.9, 1, 0.9, 0.7, 0.4, 0};
    double q = 2.4;
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = S->pv = 5;
    S->nu = S->nv = 10;
    for (i = 0; i < 6; i++) {
        S->ku[i] = S->kv[i] = 0;
        S->ku[i + 10] = S->kv[i + 10] = 1;
    }
    for (i = 0; i < 4; i++) {
        S->ku[6 + i] = S->kv[6 + i] = kin[i];
    }
    for (i = 0; i < 10; i++) {
        double x = 200 * (pow(q, i) - 1) / (pow(q, 9) - 1);
        for (j = 0; j < 10; j++) {
            double y = 160 * (pow(q, j) - 1) / (pow(q, 9) - 1);
            set_pt(S, i, j, x, y, 18 * bump[i] * bump[j], 1);
        }
    }
    finish(S);
}

/* A helical strip: the helicoid r in [50, 90] mm, 1.5 turns, pitch 80 mm per turn; a
 * uniform cubic B-spline in u (48 poles, radii scaled so the curve keeps the radius) by
 * linear in v. */
static void make_helix(surf *S)
{
    int i, j, n = 48;
    double turns = 1.5, pitch = 80, dth = 2 * M_PI * turns / (n - 3);
    double shrink = (2 + cos(dth)) / 3;
    memset(S, 0, sizeof *S);
    S->pu = 3;
    S->pv = 1;
    S->nu = n;
    S->nv = 2;
    clamped_uniform(S->ku, n, 3);
    clamped_uniform(S->kv, 2, 1);
    for (i = 0; i < n; i++) {
        double th = greville(S->ku, 3, i) * 2 * M_PI * turns;
        for (j = 0; j < 2; j++) {
            double r = (j == 0 ? 50 : 90) / shrink;
            set_pt(S, i, j, r * cos(th), r * sin(th), pitch * th / (2 * M_PI), 1);
        }
    }
    finish(S);
}

/* A closed cone: base radius 100 at z = 0, apex (0, 0, 80); u the full circle (9 poles,
 * closed seam), v linear from the apex (v = 0: a collapsed edge) to the base. */
static void make_cone_closed(surf *S)
{
    int i;
    memset(S, 0, sizeof *S);
    S->pu = 2;
    S->pv = 1;
    S->nu = 9;
    S->nv = 2;
    memcpy(S->ku, circ9_k, sizeof circ9_k);
    clamped_uniform(S->kv, 2, 1);
    for (i = 0; i < 9; i++) {
        set_pt(S, i, 0, 0, 0, 80, circ9_w(i));
        set_pt(S, i, 1, 100 * circ9[i][0], 100 * circ9[i][1], 0, circ9_w(i));
    }
    S->closed_u = 1;
    finish(S);
}

/* A quarter fan whose u = 0 edge is one point where S_u and S_uu both vanish (the first
 * three rows of poles coincide, degree 4 in u), domed: radius 150 mm, 90 degrees, apex
 * 40 mm high. */
static void make_degen_edge(surf *S)
{
    int i, j;
    memset(S, 0, sizeof *S);
    S->pu = 4;
    S->pv = 3;
    S->nu = 6;
    S->nv = 5;
    clamped_uniform(S->ku, 6, 4);
    clamped_uniform(S->kv, 5, 3);
    for (i = 0; i < 6; i++) {
        double r = i < 3 ? 0 : 150 * (i - 2) / 3.0;
        for (j = 0; j < 5; j++) {
            double ph = M_PI / 2 * j / 4.0;
            set_pt(S, i, j, r * cos(ph), r * sin(ph), 40 * (1 - (r / 150) * (r / 150)) +
                   (i >= 3 ? 6 * sin(M_PI * j / 4.0) : 0), 1);
        }
    }
    finish(S);
}

static void devmesh_fixtures(const char *dir)
{
    static surf S;
    make_speed(&S);
    emit(dir, &S, "speed.igs",
         "speed: degree-5 patch 200 x 160 mm, domed 18 mm, parametric speed\n"
         "varying about 1000x in area (geometric poles, clustered knots near u = v = 0).",
         NULL, 0);
    printf("speed: area speed ratio %.0f\n", speed_ratio(&S));
    make_helix(&S);
    emit(dir, &S, "helix_strip.igs",
         "helix_strip: helicoid strip r 50..90 mm, 1.5 turns, pitch 80 mm, cubic x\n"
         "linear.",
         NULL, 0);
    make_cone_closed(&S);
    emit(dir, &S, "cone_closed.igs",
         "cone_closed: full cone, base radius 100, apex (0,0,80) on the v = 0 edge,\n"
         "closed seam in u. Area pi R s.",
         NULL, M_PI * 100 * sqrt(100.0 * 100 + 80 * 80));
    make_degen_edge(&S);
    emit(dir, &S, "degen_edge.igs",
         "degen_edge: domed quarter fan, radius 150, whose u = 0 edge is one point\n"
         "with S_u = S_uu = 0 there (three coincident pole rows, degree 4).",
         NULL, 0);
}

/* ---- Issue 15: whole parts (helper sheetparts) ------------------------------------------
 * Sheet-metal solids as closed shells of trimmed faces (a profile of flats and bends in the
 * xz plane, extruded along y over the width W): per segment of the profile its two skins
 * (128 planes and rational cylinders, natural boundaries), the two end strips, the two side
 * faces (144 on a plane, one 142 over a rational quadratic 126 of the whole closed profile
 * in parameter space) and, for a hole, 144 skins with a circular 142 hole and the hole's
 * cylindrical wall. Every normal points out of the material. And the dome panel of make
 * run: a spherical cap, a toroidal fillet and a square flange with a bolt hole, three faces
 * meeting along two circles. */

#define SP_MAX 96
static ptext sp_pt[SP_MAX];
static ent sp_e[SP_MAX];
static int sp_n;

/* A new entity's parameter text; its DE is 2 k + 1. */
static ptext *sp_new(int *de)
{
    if (sp_n >= SP_MAX) {
        fprintf(stderr, "gen_fixtures: too many entities\n");
        exit(1);
    }
    memset(&sp_pt[sp_n], 0, sizeof sp_pt[0]);
    *de = 2 * sp_n + 1;
    return &sp_pt[sp_n++];
}

/* Entity 128: nu x nv poles (u fastest), degrees pu, pv, knots ku (nu + pu + 1), kv. */
static int sp_surf(int nu, int nv, int pu, int pv, const double *ku, const double *kv,
                   const double *w, const double (*P)[3], int closed_u, int closed_v)
{
    int de, i, poly = 1;
    ptext *t = sp_new(&de);
    for (i = 0; i < nu * nv; i++) {
        poly = poly && w[i] == 1.0;
    }
    pt_s(t, "128,");
    pt_i(t, nu - 1);
    pt_i(t, nv - 1);
    pt_i(t, pu);
    pt_i(t, pv);
    pt_i(t, closed_u);
    pt_i(t, closed_v);
    pt_i(t, poly);
    pt_s(t, "0,0,");
    for (i = 0; i < nu + pu + 1; i++) {
        pt_r(t, ku[i]);
    }
    for (i = 0; i < nv + pv + 1; i++) {
        pt_r(t, kv[i]);
    }
    for (i = 0; i < nu * nv; i++) {
        pt_r(t, w[i]);
    }
    for (i = 0; i < nu * nv; i++) {
        pt_r(t, P[i][0]);
        pt_r(t, P[i][1]);
        pt_r(t, P[i][2]);
    }
    pt_r(t, ku[pu]);
    pt_r(t, ku[nu]);
    pt_r(t, kv[pv]);
    pt_r(t, kv[nv]);
    pt_end(t);
    return de;
}

/* Entity 126 in parameter space (z = 0): n poles (x, y), degree p, knots k (n + p + 1). */
static int sp_curve2(int n, int p, const double *k, const double *w, const double (*P)[2],
                     int closed)
{
    int de, i, poly = 1;
    ptext *t = sp_new(&de);
    for (i = 0; i < n; i++) {
        poly = poly && w[i] == 1.0;
    }
    pt_s(t, "126,");
    pt_i(t, n - 1);
    pt_i(t, p);
    pt_s(t, "1,");
    pt_i(t, closed);
    pt_i(t, poly);
    pt_s(t, "0,");
    for (i = 0; i < n + p + 1; i++) {
        pt_r(t, k[i]);
    }
    for (i = 0; i < n; i++) {
        pt_r(t, w[i]);
    }
    for (i = 0; i < n; i++) {
        pt_r(t, P[i][0]);
        pt_r(t, P[i][1]);
        pt_r(t, 0.0);
    }
    pt_r(t, k[p]);
    pt_r(t, k[n]);
    pt_s(t, "0.,0.,1.;");
    return de;
}

/* A circle of radius (ru, rv) about (cu, cv) in parameter space (the 9-pole circle). */
static int sp_circle2(double cu, double cv, double ru, double rv)
{
    double P[9][2], w[9];
    int i;
    for (i = 0; i < 9; i++) {
        P[i][0] = cu + ru * circ9[i][0];
        P[i][1] = cv + rv * circ9[i][1];
        w[i] = circ9_w(i);
    }
    return sp_curve2(9, 2, circ9_k, w, (const double (*)[2])P, 1);
}

/* 142 on surface `srf` over parameter curve `crv`, then nothing else. */
static int sp_loop(int srf, int crv)
{
    int de;
    ptext *t = sp_new(&de);
    pt_s(t, "142,1,");
    pt_i(t, srf);
    pt_i(t, crv);
    pt_s(t, "0,1;");
    return de;
}

/* 144 on `srf`: outer loop `outer` (0: natural), holes[0..nh-1]. */
static int sp_trim(int srf, int outer, const int *holes, int nh)
{
    int de, i;
    ptext *t = sp_new(&de);
    pt_s(t, "144,");
    pt_i(t, srf);
    pt_i(t, outer != 0 ? 1 : 0);
    pt_i(t, nh);
    pt_i(t, outer);
    for (i = 0; i < nh; i++) {
        pt_i(t, holes[i]);
    }
    pt_end(t);
    return de;
}

/* Bilinear plane: corner c0, u along c1 - c0, v along c3 - c0. */
static int sp_plane(const double *c0, const double *c1, const double *c3)
{
    static const double k[4] = {0, 0, 1, 1}, w[4] = {1, 1, 1, 1};
    double P[4][3];
    int i, j, m;
    for (j = 0; j < 2; j++) {
        for (i = 0; i < 2; i++) {
            for (m = 0; m < 3; m++) {
                P[2 * j + i][m] = c0[m] + i * (c1[m] - c0[m]) + j * (c3[m] - c0[m]);
            }
        }
    }
    return sp_surf(2, 2, 1, 1, k, k, w, (const double (*)[3])P, 0, 0);
}

static void sp_save(const char *dir, const char *name, const char *start)
{
    int i;
    memset(sp_e, 0, sizeof sp_e);
    for (i = 0; i < sp_n; i++) {
        sp_e[i].type = atoi(sp_pt[i].b);
        sp_e[i].params = sp_pt[i].b;
        sp_e[i].label = "SHEET";
    }
    save_face_ents(dir, name, start, sp_e, sp_n);
}

/* A profile segment: a flat of length `len`, or a bend of inner radius r by `ang` radians
 * (> 0 to the left, turning counter-clockwise in (x, z)). */
typedef struct sseg {
    double len, ang;
    double hole_s, hole_y, hole_r; /* a hole in a flat (hole_r > 0): at s along it, y */
} sseg;

/* One side (left = +t/2, right = -t/2 from the mid line) of the profile as 2D pieces:
 * lines and arcs, each three poles of a rational quadratic (a line: the middle pole at its
 * midpoint, weight 1). q[3 k .. 3 k + 2], w likewise. */
typedef struct sprof {
    int n;              /* pieces */
    double q[64][2], w[64];
} sprof;

static void piece(sprof *p, const double *a, const double *m, double wm, const double *b)
{
    int k = 3 * p->n;
    p->q[k][0] = a[0];
    p->q[k][1] = a[1];
    p->q[k + 1][0] = m[0];
    p->q[k + 1][1] = m[1];
    p->q[k + 2][0] = b[0];
    p->q[k + 2][1] = b[1];
    p->w[k] = p->w[k + 2] = 1;
    p->w[k + 1] = wm;
    p->n++;
}

/* Moves the mid line's point (x, z) and heading h over segment g (bends of mid radius
 * r + t/2). */
static void advance(const sseg *g, double r, double t, double *x, double *z, double *h)
{
    if (g->ang == 0) {
        *x += g->len * cos(*h);
        *z += g->len * sin(*h);
    } else {
        double sg = g->ang > 0 ? 1 : -1, rm = r + 0.5 * t;
        double cx = *x - sg * rm * sin(*h), cz = *z + sg * rm * cos(*h);
        double a0 = atan2(*z - cz, *x - cx) + g->ang;
        *x = cx + rm * cos(a0);
        *z = cz + rm * sin(a0);
        *h += g->ang;
    }
}

/* Writes a sheet solid of thickness t, inner bend radius r, width W, profile seg[0..n-1]
 * starting at the origin heading +x; returns the mid line's developed length with K. */
static void sheet_solid(const char *dir, const char *name, const char *start, double t,
                        double r, double W, const sseg *seg, int n)
{
    double px = 0, pz = 0, ph = 0; /* mid line point and heading */
    sprof side[2];                 /* 0 left, 1 right */
    int s, sd;
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
    sp_n = 0;
    memset(side, 0, sizeof side);
    for (s = 0; s < n; s++) {
        double dx = cos(ph), dz = sin(ph), nx = -dz, nz = dx;
        for (sd = 0; sd < 2; sd++) {
            double off = sd == 0 ? 0.5 * t : -0.5 * t;
            double a[2] = {px + off * nx, pz + off * nz};
            if (seg[s].ang == 0) {
                double b[2] = {a[0] + seg[s].len * dx, a[1] + seg[s].len * dz};
                double m[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
                piece(&side[sd], a, m, 1, b);
            } else {
                double sg = seg[s].ang > 0 ? 1 : -1, rm = r + 0.5 * t;
                double cx = px + sg * rm * nx, cz = pz + sg * rm * nz;
                double rho = rm - sg * off, th = seg[s].ang;
                double a0 = atan2(a[1] - cz, a[0] - cx), am = a0 + 0.5 * th, a1 = a0 + th;
                double m[2] = {cx + rho / cos(0.5 * th) * cos(am),
                               cz + rho / cos(0.5 * th) * sin(am)};
                double b[2] = {cx + rho * cos(a1), cz + rho * sin(a1)};
                piece(&side[sd], a, m, cos(0.5 * th), b);
            }
        }
        advance(&seg[s], r, t, &px, &pz, &ph);
    }
    /* Skins: per piece a surface over (piece, y in [0, W]); left ones run with the
     * profile, right ones against it (so S_u x S_v points out of the material). */
    for (sd = 0; sd < 2; sd++) {
        for (s = 0; s < n; s++) {
            const double *q0 = side[sd].q[3 * s], *q2 = side[sd].q[3 * s + 2];
            double P[6][3], w[6];
            static const double ku[6] = {0, 0, 0, 1, 1, 1}, kv[4] = {0, 0, 1, 1};
            int srf, i, j;
            for (j = 0; j < 2; j++) {
                for (i = 0; i < 3; i++) {
                    int ii = sd == 0 ? i : 2 - i;
                    P[3 * j + i][0] = side[sd].q[3 * s + ii][0];
                    P[3 * j + i][1] = j * W;
                    P[3 * j + i][2] = side[sd].q[3 * s + ii][1];
                    w[3 * j + i] = side[sd].w[3 * s + ii];
                }
            }
            if (seg[s].ang == 0) {
                double c0[3], c1[3], c3[3];
                const double *a = sd == 0 ? q0 : q2, *b = sd == 0 ? q2 : q0;
                c0[0] = a[0]; c0[1] = 0; c0[2] = a[1];
                c1[0] = b[0]; c1[1] = 0; c1[2] = b[1];
                c3[0] = a[0]; c3[1] = W; c3[2] = a[1];
                srf = sp_plane(c0, c1, c3);
                if (seg[s].hole_r > 0) {
                    double L = seg[s].len, us = seg[s].hole_s / L;
                    int c = sp_circle2(sd == 0 ? us : 1 - us, seg[s].hole_y / W,
                                       seg[s].hole_r / L, seg[s].hole_r / W);
                    int l = sp_loop(srf, c);
                    sp_trim(srf, 0, &l, 1);
                }
            } else {
                sp_surf(3, 2, 2, 1, ku, kv, w, (const double (*)[3])P, 0, 0);
            }
            (void)srf;
        }
    }
    /* Hole walls: cylinders about the flat's normal, from the left skin to the right one,
     * u the circle (counter-clockwise about the left normal), v from left to right: the
     * normal points into the hole. */
    {
        double qx = 0, qz = 0, qh = 0;
        for (s = 0; s < n; s++) {
            double dx = cos(qh), dz = sin(qh), nx = -dz, nz = dx;
            if (seg[s].ang == 0 && seg[s].hole_r > 0) {
                double P[18][3], w[18], kv[4] = {0, 0, 1, 1};
                double c[3] = {qx + seg[s].hole_s * dx, seg[s].hole_y, qz + seg[s].hole_s * dz};
                double e1[3] = {dx, 0, dz}, e2[3] = {0, 1, 0}, nl[3] = {nx, 0, nz};
                int i, j, m;
                for (j = 0; j < 2; j++) {
                    double off = j == 0 ? 0.5 * t : -0.5 * t;
                    for (i = 0; i < 9; i++) {
                        for (m = 0; m < 3; m++) {
                            P[9 * j + i][m] = c[m] + off * nl[m] +
                                              seg[s].hole_r * (circ9[i][0] * e1[m] +
                                                               circ9[i][1] * e2[m]);
                        }
                        w[9 * j + i] = circ9_w(i);
                    }
                }
                sp_surf(9, 2, 2, 1, circ9_k, kv, w, (const double (*)[3])P, 1, 0);
            }
            advance(&seg[s], r, t, &qx, &qz, &qh);
        }
    }
    /* End strips: at the start (normal -d) and the end (normal +d). */
    {
        const double *l0 = side[0].q[0], *r0 = side[1].q[0];
        const double *l1 = side[0].q[3 * n - 1], *r1 = side[1].q[3 * n - 1];
        double c0[3] = {r0[0], 0, r0[1]}, c1[3] = {l0[0], 0, l0[1]}, c3[3] = {r0[0], W, r0[1]};
        double e0[3] = {l1[0], 0, l1[1]}, e1[3] = {r1[0], 0, r1[1]}, e3[3] = {l1[0], W, l1[1]};
        sp_plane(c0, c1, c3);
        sp_plane(e0, e1, e3);
    }
    /* Side faces y = 0 (normal -y: u along x, v along z) and y = W (u along z, v along
     * x): one closed rational quadratic over the profile: left pieces, the end cap, the
     * right pieces backwards, the start cap. */
    {
        double Q[140][2], w[140], kn[150];
        int np = 0, m, i;
        for (sd = 0; sd < 2; sd++) {
            for (i = 0; i < 3 * n; i++) {
                lo[0] = fmin(lo[0], side[sd].q[i][0]);
                hi[0] = fmax(hi[0], side[sd].q[i][0]);
                lo[1] = fmin(lo[1], side[sd].q[i][1]);
                hi[1] = fmax(hi[1], side[sd].q[i][1]);
            }
        }
        lo[0] -= 1; /* the plane a little larger than the profile */
        lo[1] -= 1;
        hi[0] += 1;
        hi[1] += 1;
        for (s = 0; s < n; s++) { /* left, forwards */
            for (i = (s == 0 ? 0 : 1); i < 3; i++) {
                Q[np][0] = side[0].q[3 * s + i][0];
                Q[np][1] = side[0].q[3 * s + i][1];
                w[np++] = side[0].w[3 * s + i];
            }
        }
        /* end cap to the right side's end */
        Q[np][0] = 0.5 * (side[0].q[3 * n - 1][0] + side[1].q[3 * n - 1][0]);
        Q[np][1] = 0.5 * (side[0].q[3 * n - 1][1] + side[1].q[3 * n - 1][1]);
        w[np++] = 1;
        Q[np][0] = side[1].q[3 * n - 1][0];
        Q[np][1] = side[1].q[3 * n - 1][1];
        w[np++] = 1;
        for (s = n - 1; s >= 0; s--) { /* right, backwards */
            for (i = 1; i >= 0; i--) {
                Q[np][0] = side[1].q[3 * s + i][0];
                Q[np][1] = side[1].q[3 * s + i][1];
                w[np++] = side[1].w[3 * s + i];
            }
        }
        Q[np][0] = 0.5 * (side[0].q[0][0] + side[1].q[0][0]);
        Q[np][1] = 0.5 * (side[0].q[0][1] + side[1].q[0][1]);
        w[np++] = 1;
        Q[np][0] = side[0].q[0][0];
        Q[np][1] = side[0].q[0][1];
        w[np++] = 1;
        /* pieces (np - 1) / 2: knots 0,0,0, 1,1, ..., N,N,N */
        {
            int N = (np - 1) / 2, nk = 0;
            kn[nk++] = 0;
            for (i = 0; i <= N; i++) {
                kn[nk++] = i;
                kn[nk++] = i;
            }
            kn[nk++] = N;
        }
        for (m = 0; m < 2; m++) {
            double c0[3], c1[3], c3[3], uv[140][2];
            double y = m * W;
            int srf, crv;
            c0[0] = lo[0]; c0[1] = y; c0[2] = lo[1];
            if (m == 0) {
                c1[0] = hi[0]; c1[1] = y; c1[2] = lo[1];
                c3[0] = lo[0]; c3[1] = y; c3[2] = hi[1];
            } else {
                c1[0] = lo[0]; c1[1] = y; c1[2] = hi[1];
                c3[0] = hi[0]; c3[1] = y; c3[2] = lo[1];
            }
            for (i = 0; i < np; i++) {
                double u = (Q[i][0] - lo[0]) / (hi[0] - lo[0]);
                double v = (Q[i][1] - lo[1]) / (hi[1] - lo[1]);
                uv[i][0] = m == 0 ? u : v;
                uv[i][1] = m == 0 ? v : u;
            }
            srf = sp_plane(c0, c1, c3);
            crv = sp_curve2(np, 2, kn, w, (const double (*)[2])uv, 1);
            sp_trim(srf, sp_loop(srf, crv), NULL, 0);
        }
    }
    sp_save(dir, name, start);
    {
        double L = 0, K = 0.5, hole = 0;
        for (s = 0; s < n; s++) {
            L += seg[s].ang == 0 ? seg[s].len : (r + K * t) * fabs(seg[s].ang);
            hole += M_PI * seg[s].hole_r * seg[s].hole_r;
        }
        printf("%s: t %g r %g W %g: mid flat length (K 0.5) %.12g, mid area %.12g\n", name, t,
               r, W, L, L * W - hole);
    }
}

static void sheet_files(const char *dir)
{
    const double q = 0.5 * M_PI;
    {
        static const sseg p[3] = {{50, 0, 0, 0, 0}, {0, 0.5 * M_PI, 0, 0, 0}, {40, 0, 0, 0, 0}};
        sheet_solid(dir, "sheet_l.igs",
                    "sheet_l: L bracket, sheet solid of trimmed faces: t = 2, inner bend\n"
                    "radius r = 3, width 30; flats 50 and 40 (mid line), one 90 degree\n"
                    "bend. Mid-surface flat length 90 + (r + K t) pi/2.",
                    2, 3, 30, p, 3);
    }
    {
        static const sseg p[5] = {{30, 0, 0, 0, 0}, {0, 0.5 * M_PI, 0, 0, 0}, {60, 0, 0, 0, 0},
                                  {0, 0.5 * M_PI, 0, 0, 0}, {30, 0, 0, 0, 0}};
        sheet_solid(dir, "sheet_u.igs",
                    "sheet_u: U channel, t = 1.5, r = 4, width 30; flats 30, 60, 30 (mid\n"
                    "line), two 90 degree bends the same way. Mid flat length\n"
                    "120 + 2 (r + K t) pi/2.",
                    1.5, 4, 30, p, 5);
    }
    {
        sseg p[9];
        static const double len[9] = {20, 0, 25, 0, 40, 0, 25, 0, 20};
        static const double ang[9] = {0, -1, 0, 1, 0, 1, 0, -1, 0};
        int i;
        memset(p, 0, sizeof p);
        for (i = 0; i < 9; i++) {
            p[i].len = len[i];
            p[i].ang = ang[i] * q;
        }
        sheet_solid(dir, "sheet_hat.igs",
                    "sheet_hat: hat section, t = 1, r = 2, width 20; flats 20, 25, 40,\n"
                    "25, 20 (mid line), four 90 degree bends (down, up, up, down).\n"
                    "Mid flat length 130 + 4 (r + K t) pi/2.",
                    1, 2, 20, p, 9);
    }
    {
        static const sseg p[3] = {{60, 0, 25, 15, 6}, {0, M_PI / 3, 0, 0, 0}, {35, 0, 0, 0, 0}};
        sheet_solid(dir, "sheet_hole.igs",
                    "sheet_hole: bracket with a hole, t = 2, r = 2.5, width 30; flat 60\n"
                    "with a hole of radius 6 at 25 along it, y = 15; a 60 degree bend;\n"
                    "flat 35. Mid flat length 95 + (r + K t) pi/3, hole area 36 pi.",
                    2, 2.5, 30, p, 3);
    }
}

/* A quarter (q = 0..3: from q 90 + rot degrees) of a surface of revolution about z: u a
 * quarter of the 9-pole circle counter-clockwise, v the meridian (rho, z), a rational
 * quadratic given outwards m[0..2] and run inwards (as dome.igs): normals up where the
 * meridian falls outwards. (One face per quarter: the tessellator's arc-length map of a
 * whole turn shears its triangles far from the middle of the circle.) */
static int sp_revolve(const double (*m)[2], const double *wm, int q, double rot_deg)
{
    static const double k[6] = {0, 0, 0, 1, 1, 1};
    double P[9][3], w[9], c = cos(rot_deg * M_PI / 180), s = sin(rot_deg * M_PI / 180);
    int i, j;
    for (j = 0; j < 3; j++) {
        for (i = 0; i < 3; i++) {
            double x = circ9[2 * q + i][0], y = circ9[2 * q + i][1];
            P[3 * j + i][0] = m[2 - j][0] * (c * x - s * y);
            P[3 * j + i][1] = m[2 - j][0] * (s * x + c * y);
            P[3 * j + i][2] = m[2 - j][1];
            w[3 * j + i] = wm[2 - j] * circ9_w(2 * q + i);
        }
    }
    return sp_surf(3, 3, 2, 2, k, k, w, (const double (*)[3])P, 0, 0);
}

/* The dome panel: a spherical cap R 150 (centre on the axis at z = 20 - sqrt(170^2 -
 * 110^2)) with an apex hole r 20, a toroidal fillet r 20 about the circle of radius 110 at
 * z = 20, tangent to the cap and to the flange z = 0, and the square flange 300 x 300 with
 * a bolt hole r 10 at (115, 115). Nine faces: the cap and the fillet as four 128 quarters
 * each (natural boundaries; the fillet's turned 45 degrees so that no point is shared by
 * four faces), the flange a 144 with two holes. */
static void dome_panel(const char *dir)
{
    double Rs = 150, a = 110, rf = 20, half = 150, hr = 10, hx = 115, ha = 20, cap_h;
    double zc = rf - sqrt((Rs + rf) * (Rs + rf) - a * a);
    double sphi = a / (Rs + rf), cphi = (rf - zc) / (Rs + rf), phi = atan2(sphi, cphi);
    double m[3][2], wm[3];
    double c0[3] = {-half, -half, 0}, c1[3] = {half, -half, 0}, c3[3] = {-half, half, 0};
    double cap, fillet, flange;
    int srf, holes[2], q;
    sp_n = 0;
    /* cap: from the apex hole's rim (radius ha) to the tangent circle */
    {
        double p0 = asin(ha / Rs), dp = phi - p0, pm = 0.5 * (p0 + phi);
        m[0][0] = Rs * sin(p0);
        m[0][1] = zc + Rs * cos(p0);
        m[1][0] = Rs / cos(0.5 * dp) * sin(pm);
        m[1][1] = zc + Rs / cos(0.5 * dp) * cos(pm);
        m[2][0] = Rs * sphi;
        m[2][1] = zc + Rs * cphi;
        wm[0] = wm[2] = 1;
        wm[1] = cos(0.5 * dp);
        for (q = 0; q < 4; q++) {
            sp_revolve((const double (*)[2])m, wm, q, 0);
        }
        cap_h = Rs * (cos(p0) - cphi);
    }
    wm[1] = cos(0.5 * phi);
    /* fillet: from the tangent circle down to the flange */
    m[0][0] = a - rf * sphi;
    m[0][1] = rf - rf * cphi;
    m[1][0] = a - rf * tan(0.5 * phi);
    m[1][1] = 0;
    m[2][0] = a;
    m[2][1] = 0;
    for (q = 0; q < 4; q++) {
        sp_revolve((const double (*)[2])m, wm, q, 45);
    }
    srf = sp_plane(c0, c1, c3);
    holes[0] = sp_loop(srf, sp_circle2(0.5, 0.5, a / (2 * half), a / (2 * half)));
    holes[1] = sp_loop(srf, sp_circle2((hx + half) / (2 * half), (hx + half) / (2 * half),
                                       hr / (2 * half), hr / (2 * half)));
    sp_trim(srf, 0, holes, 2);
    sp_save(dir, "dome_panel.igs",
            "dome_panel: a doubly curved panel of nine faces: a spherical cap\n"
            "R 150 with an apex hole r 20 (four 128 quarters, DE 1-7), a\n"
            "toroidal fillet r 20 tangent to it and to the flange (four 128\n"
            "quarters turned 45 degrees, DE 9-15), the flange 300 x 300 at z = 0\n"
            "(144 DE 27) with the fillet's circle r 110 and a bolt hole r 10 at\n"
            "(115, 115). Area 93125.020268 mm2.");
    cap = 2 * M_PI * Rs * cap_h;
    fillet = 2 * M_PI * rf * (a * phi - rf * (1 - cphi));
    flange = 4 * half * half - M_PI * (a * a + hr * hr);
    printf("dome_panel: zc %.12g, phi %.12g deg, height %.12g; areas cap %.12g fillet %.12g "
           "flange %.12g total %.12g\n",
           zc, phi * 180 / M_PI, zc + Rs, cap, fillet, flange, cap + fillet + flange);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "fixtures/iges";
    static surf S;
    double R = 100, h = 40;
    make_dome(&S);
    emit(dir, &S, "dome.igs",
         "dome: spherical cap R = 100 mm, h = 40 mm (sphere centre (0,0,-60), rim\n"
         "radius 80 at z = 0), rational biquadratic, u = rim circle (closed), v =\n"
         "meridian to the apex pole. Exact area 2 pi R h.",
         dev_dome, 2 * M_PI * R * h);
    make_saddle(&S);
    emit(dir, &S, "saddle.igs",
         "saddle: z = (x^2 - y^2)/500 over 400 x 300 mm, biquadratic Bezier\n"
         "(exact).",
         dev_saddle, 0);
    make_hood(&S);
    emit(dir, &S, "hood.igs",
         "hood: z = 60 (1 - (x/400)^2)(1 - (y/250)^2) over 800 x 500 mm, bicubic,\n"
         "interior knots u 0.15 0.4 0.7, v 0.3 0.55 (exact).",
         dev_hood, 0);
    make_fan(&S);
    emit(dir, &S, "fan.igs",
         "fan: thesis Example 1, fan-shaped bicubic Bezier (one span, 4 x 4\n"
         "poles), radius 100..400 mm, 70 degrees, domed (pole heights 80 a_i a_j,\n"
         "a = 0 1 1 0).",
         NULL, 0);
    make_twin(&S);
    emit(dir, &S, "twin_peaks.igs",
         "twin_peaks: bicubic 600 x 300 mm with two peaks of nearly equal height\n"
         "(pole heights A_i B_j, A = 0 10 60 20 20 58 10 0, B = 0 .8 1 1 .8 0).",
         NULL, 0);
    {
        /* The two peaks: the highest point on each half (u < 0.5, u > 0.5), 2001^2 grid. */
        double best[2] = {-1, -1}, at[2][2] = {{0, 0}, {0, 0}};
        int i, j;
        for (i = 0; i <= 2000; i++) {
            for (j = 0; j <= 2000; j++) {
                double P[3], u = i / 2000.0, v = j / 2000.0;
                int side = u < 0.5 ? 0 : 1;
                eval(&S, u, v, P, NULL, NULL);
                if (P[2] > best[side]) {
                    best[side] = P[2];
                    at[side][0] = P[0];
                    at[side][1] = P[1];
                }
            }
        }
        printf("twin_peaks: peaks z %.4f at (%.2f, %.2f) and z %.4f at (%.2f, %.2f)\n", best[0],
               at[0][0], at[0][1], best[1], at[1][0], at[1][1]);
    }
    make_pan(&S);
    emit(dir, &S, "pan.igs",
         "pan: flat-topped pan 360 x 260 mm, 50 mm deep, 80 degree walls, 25 mm\n"
         "flange; one bicubic patch (X(u), Y(v), 50 p(u) q(v)), 19 x 19 poles.",
         NULL, 0);
    make_cylinder(&S);
    emit(dir, &S, "cylinder.igs",
         "cylinder: developable panel, radius 300 mm, 90 degrees of arc, 400 mm\n"
         "long, rational quadratic x linear (exact). Area R (pi/2) L.",
         dev_cyl, 300 * M_PI / 2 * 400);
    make_cone(&S);
    emit(dir, &S, "cone.igs",
         "cone: developable panel, frustum radius 250 (z 0) to 100 (z 150), 120\n"
         "degrees, rational quadratic x linear (exact). Area pi (R1 + R0) s / 3.",
         dev_cone, M_PI * (250 + 100) * sqrt(150.0 * 150 + 150.0 * 150) / 3);
    make_cup(&S);
    emit(dir, &S, "cup.igs",
         "cup: revolved, flat bottom diameter d = 200 mm, corner radius r = 20 mm,\n"
         "height h = 80 mm; rational biquadratic, pole at the bottom centre,\n"
         "closed seam.",
         dev_cup, M_PI * 100 * 100 + 2 * M_PI * 20 * (100 * M_PI / 2 + 20) +
                      2 * M_PI * 120 * 60);
    emit_verdict_fixtures(dir, &S);
    make_s_shape(&S);
    emit(dir, &S, "s_shape.igs",
         "s_shape: overhanging S profile (cubic, tangent turning past 180 degrees)\n"
         "extruded 300 mm: its normals fill more than a hemisphere.",
         NULL, 0);
    {
        /* The profile's tangent angle range: more than 180 degrees means no direction sees
         * every normal. */
        double lo = 1e9, hi = -1e9, prev = 0;
        int i;
        for (i = 0; i <= 20000; i++) {
            double P[3], Su[3], Sv[3], a;
            eval(&S, i / 20000.0, 0.5, P, Su, Sv);
            a = atan2(Su[2], Su[0]) * 180 / M_PI;
            if (i > 0) {
                while (a - prev > 180) {
                    a -= 360;
                }
                while (a - prev < -180) {
                    a += 360;
                }
            }
            prev = a;
            lo = fmin(lo, a);
            hi = fmax(hi, a);
        }
        printf("s_shape: profile tangent from %.2f to %.2f degrees: normals span %.2f "
               "degrees\n", lo, hi, hi - lo);
    }
    make_sphere(&S);
    emit(dir, &S, "sphere.igs",
         "sphere: R = 50 mm, closed, rational biquadratic, poles at z = -50 and\n"
         "50.",
         dev_sphere, 4 * M_PI * 50 * 50);
    make_plane(&S, 0, 0);
    emit(dir, &S, "plane.igs",
         "plane: rectangle 300 x 200 mm in z = 0, bilinear.",
         dev_plane,
         60000);
    make_plane(&S, 30, 50);
    emit(dir, &S, "tilted_plane.igs",
         "tilted_plane: rectangle 300 x 200 mm tilted 30 degrees about x, centre z\n"
         "= 50.",
         dev_tilted, 60000);
    devmesh_fixtures(dir);
    hand_files(dir);
    face_files(dir);
    geom_files(dir);
    sheet_files(dir);
    dome_panel(dir);
    step_fixtures(argc > 2 ? argv[2] : "fixtures/step");
    step_offset_fixtures(argc > 2 ? argv[2] : "fixtures/step");
    return 0;
}
