/* True area of a NURBS surface by adaptive Gauss-Legendre quadrature per knot span.
 * SPDX-License-Identifier: MIT
 *
 * Reference: the area is the integral of |S_u x S_v| over the parameter domain (do Carmo,
 * Differential Geometry of Curves and Surfaces, 2-8); Gauss-Legendre product rules
 * (Davis & Rabinowitz, Methods of Numerical Integration, 2.7 and 5.6). The integrand is
 * analytic inside each knot-span cell and only C^(p-1) across knots, so the domain is
 * first cut at every knot; each cell then gets the 8 x 8-point rule (exact for
 * polynomials of degree 15 in each variable). A cell is halved in u and, separately, in
 * v; if neither pair of halves changes its value by more than the cell's share of the
 * tolerance (proportional to its parameter area) the finer value is kept, otherwise the
 * cell is split in the direction that changed more (anisotropic refinement: a kink along
 * a parameter line costs O(depth) cells instead of O(2^depth)). Issue 4 asks for 1e-10
 * relative so that the discretisation error of the grid (ust_grid_area) can be told from
 * mapping error.
 *
 * Complexity: for a smooth surface each of the C = (spans_u)(spans_v) cells costs 6 rule
 * applications of 64 points (one for the tolerance estimate, one whole, four halves),
 * each point O(q+1) after O((p+1)(q+1)) per u node: O(C (p+1)(q+1)) overall.
 * Refinement is bounded by UST_NURBS_AREA_DEPTH_MAX halvings per cell. No arena; the
 * stack holds depth + 2 pending cells and the 8 v-node bases.
 */
#include "nurbs_internal.h"

#define GL_N 8

/* Nodes and weights of the 8-point Gauss-Legendre rule on [-1, 1] (25 digits, computed
 * by Newton's method on P_8 in 50-digit arithmetic). */
static const ust_real gl_x[GL_N] = {
    UST_R(-0.9602898564975362316835609), UST_R(-0.7966664774136267395915539),
    UST_R(-0.5255324099163289858177390), UST_R(-0.1834346424956498049394761),
    UST_R(0.1834346424956498049394761),  UST_R(0.5255324099163289858177390),
    UST_R(0.7966664774136267395915539),  UST_R(0.9602898564975362316835609)};
static const ust_real gl_w[GL_N] = {
    UST_R(0.1012285362903762591525314), UST_R(0.2223810344533744705443560),
    UST_R(0.3137066458778872873379622), UST_R(0.3626837833783619829651504),
    UST_R(0.3626837833783619829651504), UST_R(0.3137066458778872873379622),
    UST_R(0.2223810344533744705443560), UST_R(0.1012285362903762591525314)};

typedef struct hvec {
    ust_real x, y, z, w;
} hvec;

/* The 8 x 8 rule for the integral of |S_u x S_v| over [ua,ub] x [va,vb] inside the knot
 * span cell (su, sv). */
static ust_real quad_cell(const ust_nurbs_surface *s, int su, int sv, ust_real ua,
                          ust_real ub, ust_real va, ust_real vb)
{
    const int p = s->degree_u, q = s->degree_v, cu = s->count_u;
    const ust_real hu = UST_R(0.5) * (ub - ua), hv = UST_R(0.5) * (vb - va);
    const ust_real mu = UST_R(0.5) * (ua + ub), mv = UST_R(0.5) * (va + vb);
    ust_real bv[GL_N][2 * USTI_ORD_MAX];
    ust_real acc = UST_R(0.0);
    int a, b, i, k;
    for (b = 0; b < GL_N; b++) {
        ust_nurbs_basis_ders(sv, mv + hv * gl_x[b], q, s->knots_v, 1, bv[b]);
    }
    for (a = 0; a < GL_N; a++) {
        ust_real bu[2 * USTI_ORD_MAX], row = UST_R(0.0);
        hvec t0[USTI_ORD_MAX], t1[USTI_ORD_MAX];
        ust_nurbs_basis_ders(su, mu + hu * gl_x[a], p, s->knots_u, 1, bu);
        for (k = 0; k <= q; k++) {
            size_t base = (size_t)(su - p) + (size_t)(sv - q + k) * (size_t)cu;
            hvec h0 = {0, 0, 0, 0}, h1 = {0, 0, 0, 0};
            for (i = 0; i <= p; i++) {
                ust_vec3 P = s->ctrl[base + (size_t)i];
                ust_real w = s->weights != NULL ? s->weights[base + (size_t)i] : UST_R(1.0);
                ust_real f0 = bu[i] * w, f1 = bu[p + 1 + i] * w;
                h0.x += f0 * P.x;
                h0.y += f0 * P.y;
                h0.z += f0 * P.z;
                h0.w += f0;
                h1.x += f1 * P.x;
                h1.y += f1 * P.y;
                h1.z += f1 * P.z;
                h1.w += f1;
            }
            t0[k] = h0;
            t1[k] = h1;
        }
        for (b = 0; b < GL_N; b++) {
            const ust_real *nb = bv[b], *db = bv[b] + q + 1;
            hvec A = {0, 0, 0, 0}, Au = {0, 0, 0, 0}, Av = {0, 0, 0, 0};
            ust_vec3 S, Su, Sv;
            ust_real iw;
            for (k = 0; k <= q; k++) {
                A.x += nb[k] * t0[k].x;
                A.y += nb[k] * t0[k].y;
                A.z += nb[k] * t0[k].z;
                A.w += nb[k] * t0[k].w;
                Au.x += nb[k] * t1[k].x;
                Au.y += nb[k] * t1[k].y;
                Au.z += nb[k] * t1[k].z;
                Au.w += nb[k] * t1[k].w;
                Av.x += db[k] * t0[k].x;
                Av.y += db[k] * t0[k].y;
                Av.z += db[k] * t0[k].z;
                Av.w += db[k] * t0[k].w;
            }
            iw = UST_R(1.0) / A.w;
            S = usti_v3(A.x * iw, A.y * iw, A.z * iw);
            Su = usti_v3_scale(usti_v3_sub(usti_v3(Au.x, Au.y, Au.z), usti_v3_scale(S, Au.w)),
                               iw);
            Sv = usti_v3_scale(usti_v3_sub(usti_v3(Av.x, Av.y, Av.z), usti_v3_scale(S, Av.w)),
                               iw);
            row += gl_w[b] * usti_v3_len(usti_v3_cross(Su, Sv));
        }
        acc += gl_w[a] * row;
    }
    return acc * hu * hv;
}

typedef struct cell {
    ust_real ua, ub, va, vb, q;
    int depth;
} cell;


/* Parameter interval of knot span `span` clipped to [lo, hi]; false if empty. */
static bool span_part(const ust_real *knots, int span, ust_real lo, ust_real hi, ust_real *a,
                      ust_real *b)
{
    *a = usti_max(knots[span], lo);
    *b = usti_min(knots[span + 1], hi);
    return *a < *b;
}

ust_status ust_nurbs_area(const ust_nurbs_surface *s, ust_real rel_tol, int max_depth,
                          ust_real *area, ust_real *err, ust_diag *diag)
{
    cell stk[UST_NURBS_AREA_DEPTH_MAX + 2];
    ust_status st;
    ust_real ulo, uhi, vlo, vhi, dom, tol, est;
    usti_ksum total = {0, 0}, errs = {0, 0};
    int su, sv;
    UST_ASSERT(area != NULL);
    if ((st = ust_nurbs_validate(s, diag)) != UST_OK) {
        return st;
    }
    if (!(rel_tol > 0)) {
        rel_tol = UST_NURBS_AREA_REL;
    }
    if (rel_tol < UST_R(64.0) * UST_REAL_EPSILON) {
        rel_tol = UST_R(64.0) * UST_REAL_EPSILON;
    }
    if (max_depth <= 0 || max_depth > UST_NURBS_AREA_DEPTH_MAX) {
        max_depth = UST_NURBS_AREA_DEPTH_MAX;
    }
    ulo = usti_max(s->u0, s->knots_u[s->degree_u]);
    uhi = usti_min(s->u1, s->knots_u[s->count_u]);
    vlo = usti_max(s->v0, s->knots_v[s->degree_v]);
    vhi = usti_min(s->v1, s->knots_v[s->count_v]);
    dom = (uhi - ulo) * (vhi - vlo);
    /* A first estimate from one rule per cell sets the absolute tolerance. */
    {
        usti_ksum e0 = {0, 0};
        for (sv = s->degree_v; sv < s->count_v; sv++) {
            ust_real va, vb;
            if (!span_part(s->knots_v, sv, vlo, vhi, &va, &vb)) {
                continue;
            }
            for (su = s->degree_u; su < s->count_u; su++) {
                ust_real ua, ub;
                if (span_part(s->knots_u, su, ulo, uhi, &ua, &ub)) {
                    usti_ksum_add(&e0, quad_cell(s, su, sv, ua, ub, va, vb));
                }
            }
        }
        est = e0.s;
    }
    if (!usti_isfinite(est)) {
        return ust_diag_set(diag, UST_ERANGE, "surface area: the integrand is not finite");
    }
    if (est == 0) {
        *area = UST_R(0.0);
        if (err != NULL) {
            *err = UST_R(0.0);
        }
        return UST_OK;
    }
    tol = rel_tol * est;
    for (sv = s->degree_v; sv < s->count_v; sv++) {
        ust_real va, vb;
        if (!span_part(s->knots_v, sv, vlo, vhi, &va, &vb)) {
            continue;
        }
        for (su = s->degree_u; su < s->count_u; su++) {
            int top = 0;
            if (!span_part(s->knots_u, su, ulo, uhi, &stk[0].ua, &stk[0].ub)) {
                continue;
            }
            stk[0].va = va;
            stk[0].vb = vb;
            stk[0].q = quad_cell(s, su, sv, stk[0].ua, stk[0].ub, va, vb);
            stk[0].depth = 0;
            top = 1;
            while (top > 0) {
                cell c = stk[--top];
                ust_real um = UST_R(0.5) * (c.ua + c.ub), vm = UST_R(0.5) * (c.va + c.vb);
                /* Halve in u and in v; keep the halving that changed the estimate more. */
                ust_real ql = quad_cell(s, su, sv, c.ua, um, c.va, c.vb);
                ust_real qr = quad_cell(s, su, sv, um, c.ub, c.va, c.vb);
                ust_real qb = quad_cell(s, su, sv, c.ua, c.ub, c.va, vm);
                ust_real qt = quad_cell(s, su, sv, c.ua, c.ub, vm, c.vb);
                ust_real du = usti_fabs((ql + qr) - c.q), dv = usti_fabs((qb + qt) - c.q);
                bool split_u = du >= dv;
                ust_real diff = split_u ? du : dv;
                ust_real share = tol * ((c.ub - c.ua) * (c.vb - c.va) / dom);
                /* A cell that reaches the depth limit (or cannot be halved in the real type)
                 * is accepted with its error estimate: what counts is the sum. */
                if (diff <= share || c.depth >= max_depth || !(um > c.ua && um < c.ub) ||
                    !(vm > c.va && vm < c.vb)) {
                    usti_ksum_add(&total, split_u ? ql + qr : qb + qt);
                    usti_ksum_add(&errs, diff);
                    continue;
                }
                UST_ASSERT(top + 2 <= (int)(sizeof stk / sizeof stk[0]));
                stk[top] = c;
                stk[top + 1] = c;
                stk[top].depth = stk[top + 1].depth = c.depth + 1;
                if (split_u) {
                    stk[top].ub = um;
                    stk[top].q = ql;
                    stk[top + 1].ua = um;
                    stk[top + 1].q = qr;
                } else {
                    stk[top].vb = vm;
                    stk[top].q = qb;
                    stk[top + 1].va = vm;
                    stk[top + 1].q = qt;
                }
                top += 2;
            }
        }
    }
    if (!usti_isfinite(total.s)) {
        return ust_diag_set(diag, UST_ERANGE, "surface area: the integrand is not finite");
    }
    if (!(errs.s <= rel_tol * usti_fabs(total.s))) {
        return ust_diag_set(diag, UST_ENOCONV,
                            "surface area did not converge to %g relative within %d "
                            "halvings per cell (estimate %g, error estimate %g)",
                            (double)rel_tol, max_depth, (double)total.s, (double)errs.s);
    }
    *area = total.s;
    if (err != NULL) {
        *err = errs.s;
    }
    return UST_OK;
}
