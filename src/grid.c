/* Uniform grid tessellation of a NURBS surface, seam and pole flags, polyhedral area.
 * SPDX-License-Identifier: MIT
 *
 * Reference: thesis 3.2.1 (V_ij = S(u_i, v_j) on uniform parametric intervals, a
 * topologically rectangular mesh) and 3.3 (8-neighbour adjacency, which ust_grid.h gives
 * by index arithmetic instead of the thesis's 8-record pointer lists).
 *
 * Method (tensor product, The NURBS Book 3.4): for grid row i the u-basis N_a(u_i)
 * (and N'_a) is computed once and every control column jj is collapsed to one
 * homogeneous point R_jj = sum_a N_a(u_i) Pw[su-p+a][jj] (and R'_jj with N'_a). The
 * v-basis of every grid column is computed once for the whole grid. A vertex is then
 * sum_b N_b(v_j) R[sv-q+b]: q+1 terms, one division if rational; with normals the two
 * more sums sum_b N'_b(v_j) R and sum_b N_b(v_j) R' give S_v and S_u.
 *
 * Complexity: O(n q^2) for the column bases, O(m (p^2 + count_v (p+1))) for the rows
 * (plus O(m count_v (p+1)(q+1)) for the local derivative scales with normals), and
 * O(m n (q+1)) for the vertices: a constant of 3 (q+1) multiply-adds per vertex for
 * positions, 9 (q+1) plus a cross product and a square root with normals. Scratch is
 * O(n q + count_v), independent of m. Flags are O(m + n), the area O(m n).
 */
#include "nurbs_internal.h" /* a client of the NURBS module: its count limit */
#include "ust_grid.h"
#include "ust_mesh.h" /* ust_mesh_same_point: the one "same point" test */

typedef struct hvec {
    ust_real x, y, z, w;
} hvec;

void ust_grid_opts_default(ust_grid_opts *o)
{
    o->normals = false;
    o->weld_tol = UST_R(0.0);
}

static bool sides_ok(uint32_t m, uint32_t n)
{
    return m >= 2 && n >= 2 && m <= UST_GRID_MAX && n <= UST_GRID_MAX;
}

size_t ust_grid_out_size(uint32_t m, uint32_t n, bool with_normals)
{
    size_t one;
    if (!sides_ok(m, n)) {
        return 0;
    }
    one = ust_arena_cost((size_t)m * (size_t)n * sizeof(ust_vec3));
    return with_normals ? 2 * one : one;
}

size_t ust_grid_scratch_size(const ust_nurbs_surface *s, uint32_t n, bool with_normals)
{
    size_t q1, cv, nb, sz;
    if (s == NULL || s->degree_v < 1 || s->degree_v > UST_BSPLINE_DEG_MAX ||
        s->count_v < s->degree_v + 1 || s->count_v > USTI_NURBS_COUNT_MAX || n < 2 ||
        n > UST_GRID_MAX) {
        return 0;
    }
    q1 = (size_t)s->degree_v + 1;
    cv = (size_t)s->count_v;
    nb = with_normals ? 2 : 1;
    sz = ust_arena_cost((size_t)n * sizeof(int));                  /* column spans */
    sz += nb * ust_arena_cost((size_t)n * q1 * sizeof(ust_real));  /* N_b(v_j), N'_b */
    sz += nb * ust_arena_cost(cv * sizeof(hvec));                  /* R, R' */
    if (with_normals) {
        sz += 2 * ust_arena_cost(cv * sizeof(ust_real));       /* scales per v span */
        sz += ust_arena_cost((size_t)n * sizeof(ust_real));    /* column parameters */
    }
    return sz;
}

static ust_real grid_param(ust_real lo, ust_real hi, uint32_t i, uint32_t count)
{
    if (i + 1 >= count) {
        return hi;
    }
    return lo + (hi - lo) * ((ust_real)i / (ust_real)(count - 1));
}

ust_real ust_grid_u(const ust_grid *g, uint32_t i)
{
    return grid_param(g->u0, g->u1, i, g->m);
}

ust_real ust_grid_v(const ust_grid *g, uint32_t j)
{
    return grid_param(g->v0, g->v1, j, g->n);
}

/* ---- Vertex kernels -------------------------------------------------------------------
 * `q` is passed as a constant from the dispatch below so that the compiler unrolls the
 * (q+1)-term sums of the common degrees. */

static inline void row_positions(uint32_t n, int q, const int *span, const ust_real *nv,
                                 const hvec *r, bool rational, ust_vec3 *pos)
{
    uint32_t j;
    const int q1 = q + 1;
    for (j = 0; j < n; j++) {
        const hvec *rr = r + (span[j] - q);
        const ust_real *b = nv + (size_t)j * (size_t)q1;
        ust_real x = UST_R(0.0), y = UST_R(0.0), z = UST_R(0.0), w = UST_R(0.0);
        int k;
        for (k = 0; k < q1; k++) {
            x += b[k] * rr[k].x;
            y += b[k] * rr[k].y;
            z += b[k] * rr[k].z;
            if (rational) {
                w += b[k] * rr[k].w;
            }
        }
        if (rational) {
            ust_real iw = UST_R(1.0) / w;
            x *= iw;
            y *= iw;
            z *= iw;
        }
        pos[j].x = x;
        pos[j].y = y;
        pos[j].z = z;
    }
}

typedef struct row_ctx {
    const ust_nurbs_surface *s;
    uint32_t n;
    const int *span;
    const ust_real *nv, *dnv;
    const hvec *r, *ru;
    const ust_real *lu, *lv; /* derivative scales of this row's u span, per v span */
    const ust_real *vpar;    /* column parameters (clamped to the knot range) */
    ust_real u;              /* this row's parameter (clamped) */
} row_ctx;

/* Positions and normals of one row. Returns UST_EDEGEN (column in *bad) if a vertex has
 * no normal. */
static inline ust_status row_normals(const row_ctx *c, int q, bool rational, ust_vec3 *pos,
                                     ust_vec3 *nrm, uint32_t *bad)
{
    const ust_real e2 = UST_NURBS_EPS_NORMAL * UST_NURBS_EPS_NORMAL;
    const int q1 = q + 1;
    uint32_t j;
    for (j = 0; j < c->n; j++) {
        const int sv = c->span[j];
        const hvec *rr = c->r + (sv - q), *ru = c->ru + (sv - q);
        const ust_real *b = c->nv + (size_t)j * (size_t)q1;
        const ust_real *db = c->dnv + (size_t)j * (size_t)q1;
        ust_real x = UST_R(0.0), y = UST_R(0.0), z = UST_R(0.0), w = UST_R(0.0);
        ust_real ux = UST_R(0.0), uy = UST_R(0.0), uz = UST_R(0.0), uw = UST_R(0.0);
        ust_real vx = UST_R(0.0), vy = UST_R(0.0), vz = UST_R(0.0), vw = UST_R(0.0);
        ust_real a2, b2, c2, lu, lv, nx, ny, nz;
        int k;
        for (k = 0; k < q1; k++) {
            x += b[k] * rr[k].x;
            y += b[k] * rr[k].y;
            z += b[k] * rr[k].z;
            ux += b[k] * ru[k].x;
            uy += b[k] * ru[k].y;
            uz += b[k] * ru[k].z;
            vx += db[k] * rr[k].x;
            vy += db[k] * rr[k].y;
            vz += db[k] * rr[k].z;
            if (rational) {
                w += b[k] * rr[k].w;
                uw += b[k] * ru[k].w;
                vw += db[k] * rr[k].w;
            }
        }
        if (rational) {
            /* S = A / W, S_u = (A_u - W_u S) / W, S_v = (A_v - W_v S) / W. */
            ust_real iw = UST_R(1.0) / w;
            x *= iw;
            y *= iw;
            z *= iw;
            ux = (ux - uw * x) * iw;
            uy = (uy - uw * y) * iw;
            uz = (uz - uw * z) * iw;
            vx = (vx - vw * x) * iw;
            vy = (vy - vw * y) * iw;
            vz = (vz - vw * z) * iw;
        }
        pos[j].x = x;
        pos[j].y = y;
        pos[j].z = z;
        nx = uy * vz - uz * vy;
        ny = uz * vx - ux * vz;
        nz = ux * vy - uy * vx;
        a2 = ux * ux + uy * uy + uz * uz;
        b2 = vx * vx + vy * vy + vz * vz;
        c2 = nx * nx + ny * ny + nz * nz;
        lu = c->lu[sv];
        lv = c->lv[sv];
        /* The test of usti_nurbs_regular, inline. */
        if (a2 > e2 * lu * lu && b2 > e2 * lv * lv && a2 > e2 * b2 && b2 > e2 * a2 &&
            c2 > e2 * a2 * b2) {
            ust_real il = UST_R(1.0) / usti_sqrt(c2);
            nrm[j].x = nx * il;
            nrm[j].y = ny * il;
            nrm[j].z = nz * il;
        } else {
            ust_status st = usti_nurbs_normal_clamped(c->s, c->u, c->vpar[j], 0, &nrm[j]);
            if (st != UST_OK) {
                *bad = j;
                return st;
            }
        }
    }
    return UST_OK;
}

/* Collapses control column jj of row span su with basis f[0..p] into one homogeneous
 * point. */
static hvec weigh_column(const ust_nurbs_surface *s, int su, int jj, const ust_real *f)
{
    const int p = s->degree_u;
    size_t base = (size_t)(su - p) + (size_t)jj * (size_t)s->count_u;
    hvec h;
    int a;
    h.x = h.y = h.z = h.w = UST_R(0.0);
    for (a = 0; a <= p; a++) {
        ust_vec3 P = s->ctrl[base + (size_t)a];
        ust_real w = s->weights != NULL ? s->weights[base + (size_t)a] : UST_R(1.0);
        ust_real fw = f[a] * w;
        h.x += fw * P.x;
        h.y += fw * P.y;
        h.z += fw * P.z;
        h.w += fw;
    }
    return h;
}

/* Along an edge that collapses within the weld tolerance (only approximately, in CAD data,
 * where the residual S_v of a pole row is noise in a random direction) the normal is the
 * limit across the edge: recomputed with the vanishing derivative forced. O(m + n). */
static ust_status edge_normal(const ust_nurbs_surface *s, ust_grid *g, const ust_real *vpar,
                              uint32_t i, uint32_t j, ust_diag *diag)
{
    const uint32_t f = g->flags;
    int force = 0;
    ust_real uc;
    ust_status st;
    if ((i == 0 && (f & UST_GRID_COLLAPSED_U0)) || (i == g->m - 1 && (f & UST_GRID_COLLAPSED_U1))) {
        force |= 1;
    }
    if ((j == 0 && (f & UST_GRID_COLLAPSED_V0)) || (j == g->n - 1 && (f & UST_GRID_COLLAPSED_V1))) {
        force |= 2;
    }
    if (force == 0) {
        return UST_OK;
    }
    (void)usti_nurbs_param(s->degree_u, s->count_u, s->knots_u,
                           grid_param(s->u0, s->u1, i, g->m), &uc);
    st = usti_nurbs_normal_clamped(s, uc, vpar[j], force, &g->nrm[(size_t)i * g->n + j]);
    if (st != UST_OK) {
        return ust_diag_set(diag, st,
                            "no surface normal at grid vertex (%u, %u) on a collapsed edge: "
                            "the surface collapses to a point around it",
                            (unsigned)i, (unsigned)j);
    }
    return UST_OK;
}

static ust_status edge_normals(const ust_nurbs_surface *s, ust_grid *g, const ust_real *vpar,
                               ust_diag *diag)
{
    const uint32_t m = g->m, n = g->n;
    uint32_t i, j;
    ust_status st;
    for (i = 0; i < m; i++) {
        bool row = (i == 0 || i == m - 1);
        /* Every vertex of the first and last rows, the two end vertices of the others. */
        for (j = 0; j < n; j = (row || j + 1 >= n - 1) ? j + 1 : n - 1) {
            if ((st = edge_normal(s, g, vpar, i, j, diag)) != UST_OK) {
                return st;
            }
        }
    }
    return UST_OK;
}

ust_status ust_grid_tessellate(const ust_nurbs_surface *s, uint32_t m, uint32_t n,
                               const ust_grid_opts *opts, ust_grid *g, ust_arena *out,
                               ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo, ms;
    ust_grid_opts o;
    ust_grid res;
    ust_status st;
    int p, q, cv, *span;
    ust_real *nv, *dnv = NULL, *lu = NULL, *lv = NULL, *vpar = NULL;
    ust_real nu[2 * USTI_ORD_MAX];
    hvec *r, *ru = NULL;
    bool rational;
    uint32_t i, j;
    UST_ASSERT(g != NULL && out != NULL && scratch != NULL && out != scratch);
    if ((st = ust_nurbs_validate(s, diag)) != UST_OK) {
        return st;
    }
    if (m > UST_GRID_MAX || n > UST_GRID_MAX) {
        return ust_diag_set(diag, UST_ELIMIT, "grid %u x %u: each side at most %d (UST_GRID_MAX)",
                            (unsigned)m, (unsigned)n, UST_GRID_MAX);
    }
    if (m < 2 || n < 2) {
        return ust_diag_set(diag, UST_EINVAL, "grid %u x %u: each side needs at least 2",
                            (unsigned)m, (unsigned)n);
    }
    if (opts != NULL) {
        o = *opts;
    } else {
        ust_grid_opts_default(&o);
    }
    p = s->degree_u;
    q = s->degree_v;
    cv = s->count_v;
    rational = ust_nurbs_weights_vary(s->weights, (size_t)s->count_u * (size_t)s->count_v);
    mo = ust_arena_save(out);
    ms = ust_arena_save(scratch);
    memset(&res, 0, sizeof res);
    res.m = m;
    res.n = n;
    res.u0 = s->u0;
    res.u1 = s->u1;
    res.v0 = s->v0;
    res.v1 = s->v1;
    res.pos = UST_NEW(out, ust_vec3, (size_t)m * n);
    if (res.pos == NULL) {
        goto nomem_out;
    }
    if (o.normals) {
        res.nrm = UST_NEW(out, ust_vec3, (size_t)m * n);
        if (res.nrm == NULL) {
            goto nomem_out;
        }
    }
    span = UST_NEW(scratch, int, n);
    nv = UST_NEW(scratch, ust_real, (size_t)n * (size_t)(q + 1));
    r = UST_NEW(scratch, hvec, (size_t)cv);
    if (span == NULL || nv == NULL || r == NULL) {
        goto nomem_scratch;
    }
    if (o.normals) {
        dnv = UST_NEW(scratch, ust_real, (size_t)n * (size_t)(q + 1));
        ru = UST_NEW(scratch, hvec, (size_t)cv);
        lu = UST_NEW(scratch, ust_real, (size_t)cv);
        lv = UST_NEW(scratch, ust_real, (size_t)cv);
        vpar = UST_NEW(scratch, ust_real, n);
        if (dnv == NULL || ru == NULL || lu == NULL || lv == NULL || vpar == NULL) {
            goto nomem_scratch;
        }
    }
    /* Column bases, once for the grid. */
    for (j = 0; j < n; j++) {
        ust_real vc, ders[2 * USTI_ORD_MAX];
        ust_real *b = nv + (size_t)j * (size_t)(q + 1);
        int k;
        (void)usti_nurbs_param(q, cv, s->knots_v, grid_param(s->v0, s->v1, j, n), &vc);
        span[j] = ust_nurbs_find_span(q, cv, s->knots_v, vc);
        if (o.normals) {
            vpar[j] = vc;
            ust_nurbs_basis_ders(span[j], vc, q, s->knots_v, 1, ders);
            for (k = 0; k <= q; k++) {
                b[k] = ders[k];
                dnv[(size_t)j * (size_t)(q + 1) + (size_t)k] = ders[q + 1 + k];
            }
        } else {
            ust_nurbs_basis(span[j], vc, q, s->knots_v, b);
        }
    }
    for (i = 0; i < m; i++) {
        ust_real uc;
        int su, jj;
        ust_vec3 *prow = res.pos + (size_t)i * n;
        (void)usti_nurbs_param(p, s->count_u, s->knots_u, grid_param(s->u0, s->u1, i, m), &uc);
        su = ust_nurbs_find_span(p, s->count_u, s->knots_u, uc);
        if (o.normals) {
            ust_nurbs_basis_ders(su, uc, p, s->knots_u, 1, nu);
        } else {
            ust_nurbs_basis(su, uc, p, s->knots_u, nu);
        }
        for (jj = 0; jj < cv; jj++) {
            r[jj] = weigh_column(s, su, jj, nu);
        }
        if (!o.normals) {
            switch (q) {
            case 1:
                row_positions(n, 1, span, nv, r, rational, prow);
                break;
            case 2:
                row_positions(n, 2, span, nv, r, rational, prow);
                break;
            case 3:
                row_positions(n, 3, span, nv, r, rational, prow);
                break;
            default:
                row_positions(n, q, span, nv, r, rational, prow);
                break;
            }
        } else {
            row_ctx c;
            uint32_t bad = 0;
            for (jj = 0; jj < cv; jj++) {
                ru[jj] = weigh_column(s, su, jj, nu + p + 1);
            }
            /* The derivative scales of usti_nurbs_normal_clamped, per v span of this row
             * (only non-empty spans are ever used). */
            for (jj = q; jj < cv; jj++) {
                ust_real luv;
                lu[jj] = lv[jj] = UST_R(0.0);
                if (s->knots_v[jj] < s->knots_v[jj + 1]) {
                    usti_nurbs_scales(s, su, jj, &lu[jj], &lv[jj], &luv);
                }
            }
            c.s = s;
            c.n = n;
            c.span = span;
            c.nv = nv;
            c.dnv = dnv;
            c.r = r;
            c.ru = ru;
            c.lu = lu;
            c.lv = lv;
            c.vpar = vpar;
            c.u = uc;
            /* Constant degree and rationality let the compiler specialise the kernel. */
            if (q == 3 && rational) {
                st = row_normals(&c, 3, true, prow, res.nrm + (size_t)i * n, &bad);
            } else if (q == 3) {
                st = row_normals(&c, 3, false, prow, res.nrm + (size_t)i * n, &bad);
            } else if (q == 2) {
                st = row_normals(&c, 2, rational, prow, res.nrm + (size_t)i * n, &bad);
            } else {
                st = row_normals(&c, q, rational, prow, res.nrm + (size_t)i * n, &bad);
            }
            if (st != UST_OK) {
                ust_diag_set(diag, st,
                             "no surface normal at grid vertex (%u, %u), (u, v) = (%g, %g): "
                             "the surface collapses to a curve or a point there",
                             (unsigned)i, (unsigned)bad, (double)uc, (double)vpar[bad]);
                goto fail;
            }
        }
    }
    res.flags = ust_grid_detect_flags(&res, o.weld_tol);
    if (o.normals && (res.flags & (UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_U1 |
                                   UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1)) != 0) {
        if ((st = edge_normals(s, &res, vpar, diag)) != UST_OK) {
            goto fail;
        }
    }
    ust_arena_restore(scratch, ms);
    *g = res;
    return UST_OK;
nomem_out:
    st = ust_arena_oom(out, diag, "tessellate");
    goto fail;
nomem_scratch:
    st = ust_arena_oom(scratch, diag, "tessellate");
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return st;
}

/* ---- Flags, box, area ----------------------------------------------------------------- */

void ust_grid_bbox(const ust_grid *g, ust_vec3 *lo, ust_vec3 *hi)
{
    /* Every grid constructor refuses non-finite vertices, so the box of the finite points
     * is the box of all of them; the fallback only keeps the out-params defined. */
    if (!usti_bbox(g->pos, (size_t)g->m * g->n, lo, hi)) {
        *lo = g->pos[0];
        *hi = g->pos[0];
    }
}

ust_real ust_grid_weld_tol(const ust_grid *g)
{
    ust_vec3 lo, hi;
    ust_real d;
    ust_grid_bbox(g, &lo, &hi);
    d = usti_v3_len(usti_v3_sub(hi, lo)) * UST_GRID_WELD_REL;
    return d > UST_EPS_LEN_MM ? d : UST_EPS_LEN_MM;
}

/* True if the `count` vertices first, first + stride, ... are all the same point as the
 * first (ust_mesh_same_point: the library's one "same point" test). */
static bool collapsed(const ust_grid *g, size_t first, size_t stride, uint32_t count,
                      ust_real tol)
{
    uint32_t k;
    for (k = 1; k < count; k++) {
        if (!ust_mesh_same_point(g->pos[first + k * stride], g->pos[first], tol)) {
            return false;
        }
    }
    return true;
}

/* True if vertex first + k stride is the same point as first + off + k stride for every k. */
static bool seam(const ust_grid *g, size_t first, size_t off, size_t stride, uint32_t count,
                 ust_real tol)
{
    uint32_t k;
    for (k = 0; k < count; k++) {
        if (!ust_mesh_same_point(g->pos[first + k * stride], g->pos[first + off + k * stride],
                                 tol)) {
            return false;
        }
    }
    return true;
}

uint32_t ust_grid_detect_flags(const ust_grid *g, ust_real tol)
{
    const uint32_t m = g->m, n = g->n;
    uint32_t f = 0;
    if (!(tol > 0)) {
        tol = ust_grid_weld_tol(g);
    }
    if (collapsed(g, 0, 1, n, tol)) {
        f |= UST_GRID_COLLAPSED_U0;
    }
    if (collapsed(g, (size_t)(m - 1) * n, 1, n, tol)) {
        f |= UST_GRID_COLLAPSED_U1;
    }
    if (collapsed(g, 0, n, m, tol)) {
        f |= UST_GRID_COLLAPSED_V0;
    }
    if (collapsed(g, n - 1, n, m, tol)) {
        f |= UST_GRID_COLLAPSED_V1;
    }
    if (seam(g, 0, (size_t)(m - 1) * n, 1, n, tol)) {
        f |= UST_GRID_SEAM_U;
    }
    if (seam(g, 0, n - 1, n, m, tol)) {
        f |= UST_GRID_SEAM_V;
    }
    return f;
}

static ust_real tri_area(ust_vec3 a, ust_vec3 b, ust_vec3 c)
{
    return UST_R(0.5) * usti_v3_len(usti_v3_cross(usti_v3_sub(b, a), usti_v3_sub(c, a)));
}

ust_real ust_grid_triangle_area(const ust_grid *g, size_t t)
{
    size_t v[3];
    ust_grid_triangle(g, t, v);
    return tri_area(g->pos[v[0]], g->pos[v[1]], g->pos[v[2]]);
}

ust_real ust_grid_area(const ust_grid *g)
{
    /* Compensated sums per row, then over rows. */
    usti_ksum total = {UST_R(0.0), UST_R(0.0)};
    uint32_t i, j;
    if (g->m < 2 || g->n < 2) {
        return UST_R(0.0);
    }
    for (i = 0; i + 1 < g->m; i++) {
        usti_ksum row = {UST_R(0.0), UST_R(0.0)};
        const ust_vec3 *r0 = g->pos + (size_t)i * g->n, *r1 = r0 + g->n;
        for (j = 0; j + 1 < g->n; j++) {
            usti_ksum_add(&row, tri_area(r0[j], r1[j], r1[j + 1]) +
                                    tri_area(r0[j], r1[j + 1], r0[j + 1]));
        }
        usti_ksum_add(&total, row.s);
    }
    return total.s;
}
