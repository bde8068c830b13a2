/* Geometric strains of a developed blank: deformation gradient, principal stretches, stats.
 * SPDX-License-Identifier: MIT
 */
/* Reference: thesis 6.2.6, eq. 6.22-6.28, after Sowerby, Duncan and Chu (1982) and
 * Sowerby and Chakravarti (1983): the homogeneous deformation of each triangle from the
 * blank (undeformed) to the part (deformed), both brought into one plane by rigid
 * rotations; C = F^T F; principal stretches from the eigenvalues of C; logarithmic
 * strains; volume constancy for the thickness strain.
 *
 * Complexity: the kernel is O(1) per triangle (about 80 flops, one sqrt for |x1|, one
 * for |x1 x x2|, one hypot, one sqrt, two logs, one atan2, one exp). ust_strain_compute
 * makes one pass over the 2(m-1)(n-1) triangles for the blank's orientation, one for the
 * strains, statistics and vertex sums, and one over the m n vertices for the averages:
 * O(m n) time. Memory: the result arrays (out) and one weight per vertex (scratch), O(m n).
 */
#include "ust_internal.h"
#include "ust_strain.h"
#include "tri_source.h"

/* ---- Derived strains ------------------------------------------------------------- */

ust_real ust_strain_equivalent(ust_real major, ust_real minor)
{
    ust_real e3 = -(major + minor);
    return usti_sqrt(UST_R(2.0) / UST_R(3.0) * (major * major + minor * minor + e3 * e3));
}

ust_real ust_strain_thinning(ust_real major, ust_real minor)
{
    return UST_R(1.0) - usti_exp(-(major + minor));
}

/* ---- One triangle ---------------------------------------------------------------- */

static ust_real hypot2(ust_real a, ust_real b)
{
    /* sqrt(a^2 + b^2) without overflow or underflow of the squares. */
    ust_real x = usti_fabs(a), y = usti_fabs(b), t;
    if (x < y) {
        t = x;
        x = y;
        y = t;
    }
    if (x == 0) {
        return 0;
    }
    t = y / x;
    return x * usti_sqrt(UST_R(1.0) + t * t);
}

static ust_real max3(ust_real a, ust_real b, ust_real c)
{
    return usti_max(a, usti_max(b, c));
}

/* The kernel. `orient` is +1 when the blank as a whole is counter-clockwise, -1 when it
 * is clockwise (a mirrored blank frame): a triangle of the other sign is flipped, and the
 * part is mirrored with the blank so that det F > 0 either way. */
static void tri_kernel(const ust_vec2 *b0, const ust_vec2 *b1, const ust_vec2 *b2,
                       const ust_vec3 *p0, const ust_vec3 *p1, const ust_vec3 *p2,
                       ust_real orient, ust_strain_point *r)
{
    ust_real X1x, X1y, X2x, X2y, D, twoA, Lp, Lb, l1, L1, c, s, bx, by, ax2, ay2, bx2, by2;
    ust_real mean, half, rad, J;
    ust_vec3 x1, x2, nv;
    memset(r, 0, sizeof *r);
    if (!usti_isfinite(b0->x) || !usti_isfinite(b0->y) || !usti_isfinite(b1->x) ||
        !usti_isfinite(b1->y) || !usti_isfinite(b2->x) || !usti_isfinite(b2->y) ||
        !usti_isfinite(p0->x) || !usti_isfinite(p0->y) || !usti_isfinite(p0->z) ||
        !usti_isfinite(p1->x) || !usti_isfinite(p1->y) || !usti_isfinite(p1->z) ||
        !usti_isfinite(p2->x) || !usti_isfinite(p2->y) || !usti_isfinite(p2->z)) {
        r->flags = UST_STRAIN_NONFINITE;
        return;
    }
    X1x = b1->x - b0->x;
    X1y = b1->y - b0->y;
    X2x = b2->x - b0->x;
    X2y = b2->y - b0->y;
    x1 = usti_v3_sub(*p1, *p0);
    x2 = usti_v3_sub(*p2, *p0);
    D = X1x * X2y - X1y * X2x; /* twice the signed blank area */
    nv = usti_v3_cross(x1, x2);
    twoA = usti_v3_len(nv); /* twice the part area */
    if (!usti_isfinite(D) || !usti_isfinite(twoA)) {
        r->flags = UST_STRAIN_NONFINITE;
        return;
    }
    r->area_part = twoA / 2;
    r->area_blank = D / 2;
    Lp = max3(usti_v3_dot(x1, x1), usti_v3_dot(x2, x2),
              usti_v3_dot(usti_v3_sub(x2, x1), usti_v3_sub(x2, x1)));
    Lb = max3(X1x * X1x + X1y * X1y, X2x * X2x + X2y * X2y,
              (X2x - X1x) * (X2x - X1x) + (X2y - X1y) * (X2y - X1y));
    /* Written as !(a > b) so that zero edges (0 > 0 false) are degenerate too. */
    if (!(twoA > UST_STRAIN_EPS_SHAPE * Lp)) {
        r->flags = UST_STRAIN_ZERO_PART;
        return;
    }
    if (!(usti_fabs(D) > UST_STRAIN_EPS_SHAPE * Lb)) {
        r->flags = UST_STRAIN_ZERO_BLANK;
        return;
    }
    if (D * orient < 0) {
        r->flags = UST_STRAIN_FLIPPED;
        return;
    }
    /* The part triangle in its own plane (eq. 6.22-6.23): x1 -> (l1, 0), x2 -> (bx, by)
     * with by > 0, a rigid rotation; mirrored (by < 0) with a mirrored blank. */
    l1 = usti_sqrt(usti_v3_dot(x1, x1));
    bx = usti_v3_dot(x2, x1) / l1;
    by = orient * twoA / l1;
    /* Then rotated in that plane so that x1 runs along the blank edge X1: the common
     * plane is the blank's, and F holds the stretch plus only the triangle's relative
     * rotation. */
    L1 = usti_sqrt(X1x * X1x + X1y * X1y);
    c = X1x / L1;
    s = X1y / L1;
    ax2 = l1 * c;
    ay2 = l1 * s;
    bx2 = bx * c - by * s;
    by2 = bx * s + by * c;
    /* F [X1 X2] = [x1' x2'] (eq. 6.24) solved with the inverse of [X1 X2] (eq. 6.25). */
    r->F[0][0] = (ax2 * X2y - bx2 * X1y) / D;
    r->F[0][1] = (bx2 * X1x - ax2 * X2x) / D;
    r->F[1][0] = (ay2 * X2y - by2 * X1y) / D;
    r->F[1][1] = (by2 * X1x - ay2 * X2x) / D;
    /* C = F^T F (eq. 6.26-6.27). */
    r->C11 = r->F[0][0] * r->F[0][0] + r->F[1][0] * r->F[1][0];
    r->C12 = r->F[0][0] * r->F[0][1] + r->F[1][0] * r->F[1][1];
    r->C22 = r->F[0][1] * r->F[0][1] + r->F[1][1] * r->F[1][1];
    /* Eigenvalues of C (eq. 6.28) without cancellation: the larger as a sum of two
     * non-negative terms, the smaller from det F = J = lambda1 lambda2, with J taken
     * from the two areas directly rather than from C11 C22 - C12^2. */
    mean = (r->C11 + r->C22) / 2;
    half = (r->C11 - r->C22) / 2;
    rad = hypot2(half, r->C12);
    J = twoA / usti_fabs(D);
    r->lambda1 = usti_sqrt(mean + rad);
    r->lambda2 = J / r->lambda1;
    if (r->lambda2 > r->lambda1) {
        r->lambda2 = r->lambda1; /* isotropic stretch; rounding put J^2 above mean^2 */
    }
    /* tan 2 theta = 2 C12 / (C11 - C22), the quadrant of lambda1 from atan2. */
    if (rad > UST_STRAIN_EPS_ISO * mean) {
        r->theta = usti_atan2(r->C12, half) / 2;
        if (r->theta <= -UST_PI / 2) {
            r->theta += UST_PI;
        }
    }
    r->major = usti_log(r->lambda1);
    r->minor = usti_log(r->lambda2);
    r->thickness = -(r->major + r->minor);
    r->equivalent = ust_strain_equivalent(r->major, r->minor);
    r->thinning = ust_strain_thinning(r->major, r->minor);
}

void ust_strain_triangle(const ust_vec2 blank[3], const ust_vec3 part[3], ust_strain_point *r)
{
    UST_ASSERT(blank != NULL && part != NULL && r != NULL);
    tri_kernel(&blank[0], &blank[1], &blank[2], &part[0], &part[1], &part[2], UST_R(1.0), r);
}

/* ---- Grid and mesh --------------------------------------------------------------- */

static size_t tri_total(uint32_t m, uint32_t n)
{
    return (m < 2 || n < 2) ? 0 : 2 * (size_t)(m - 1) * (n - 1);
}

/* The bytes of the result arrays for T triangles and V vertices. */
static size_t field_bytes(size_t T, size_t V)
{
    return 4 * ust_arena_cost(T * sizeof(ust_real)) + ust_arena_cost(T) +
           3 * ust_arena_cost(V * sizeof(ust_real)) + ust_arena_cost(V);
}

size_t ust_strain_out_size(uint32_t m, uint32_t n)
{
    if (m > UST_GRID_MAX || n > UST_GRID_MAX) {
        return 0;
    }
    return field_bytes(tri_total(m, n), (size_t)m * n);
}

size_t ust_strain_scratch_size(uint32_t m, uint32_t n)
{
    if (m > UST_GRID_MAX || n > UST_GRID_MAX) {
        return 0;
    }
    return ust_arena_cost((size_t)m * n * sizeof(ust_real));
}

size_t ust_strain_mesh_out_size(uint32_t vertex_count, uint32_t triangle_count)
{
    if (vertex_count > UST_MESH_MAX || triangle_count > UST_MESH_MAX) {
        return 0;
    }
    return field_bytes(triangle_count, vertex_count);
}

size_t ust_strain_mesh_scratch_size(uint32_t vertex_count)
{
    if (vertex_count > UST_MESH_MAX) {
        return 0;
    }
    return ust_arena_cost((size_t)vertex_count * sizeof(ust_real));
}

void ust_strain_tri_centroid(const ust_grid *g, size_t t, ust_real *u, ust_real *v)
{
    size_t k = t / 2;
    size_t i = k / (g->n - 1), j = k % (g->n - 1);
    ust_real ci, cj;
    UST_ASSERT(g->m >= 2 && g->n >= 2);
    /* (a, b, c) = (i,j), (i+1,j), (i+1,j+1) and (a, c, d) = (i,j), (i+1,j+1), (i,j+1). */
    if ((t & 1u) == 0) {
        ci = (ust_real)i + UST_R(2.0) / UST_R(3.0);
        cj = (ust_real)j + UST_R(1.0) / UST_R(3.0);
    } else {
        ci = (ust_real)i + UST_R(1.0) / UST_R(3.0);
        cj = (ust_real)j + UST_R(2.0) / UST_R(3.0);
    }
    *u = g->u0 + (g->u1 - g->u0) * ci / (ust_real)(g->m - 1);
    *v = g->v0 + (g->v1 - g->v0) * cj / (ust_real)(g->n - 1);
}

/* Where the triangles of a strain computation come from: a grid (implicit triangles,
 * seam and pole partners sharing one vertex average) or a mesh (explicit triangles,
 * vertices as they are). One loop (strain_run) serves both. */
typedef struct strain_src {
    const ust_grid *g;   /* the grid, or NULL for a mesh */
    const ust_vec3 *pos;
    const uint32_t *tri; /* the mesh's triangles */
    size_t T, V;
} strain_src;

static void src_triangle(const strain_src *s, size_t t, size_t v[3])
{
    usti_tri_vertices(s->g, s->tri, t, v);
}

static size_t src_rep(const strain_src *s, size_t vid)
{
    if (s->g == NULL) {
        return vid;
    }
    return ust_grid_rep(s->g->flags, s->g->m, s->g->n, (uint32_t)(vid / s->g->n),
                        (uint32_t)(vid % s->g->n));
}

bool ust_strain_tri_locate(const ust_strain_field *f, size_t t, ust_real *u, ust_real *v,
                           uint32_t *face)
{
    *u = 0;
    *v = 0;
    *face = UST_MESH_NO_FACE;
    if (t == SIZE_MAX || t >= f->tri_count) {
        return false;
    }
    if (f->m >= 2 && f->n >= 2) {
        /* The centroid needs only the grid's shape and parameter range, both kept in
         * the field. */
        ust_grid g;
        memset(&g, 0, sizeof g);
        g.m = f->m;
        g.n = f->n;
        g.u0 = f->u0;
        g.u1 = f->u1;
        g.v0 = f->v0;
        g.v1 = f->v1;
        ust_strain_tri_centroid(&g, t, u, v);
        return true;
    }
    if (f->tface != NULL) {
        *face = f->tface[t];
    }
    if (f->tri != NULL && f->uv != NULL) {
        uint32_t a = f->tri[3 * t], b = f->tri[3 * t + 1], c = f->tri[3 * t + 2];
        if (f->vface != NULL && f->tface != NULL &&
            (f->vface[a] != *face || f->vface[b] != *face || f->vface[c] != *face)) {
            return false;
        }
        *u = (f->uv[a].x + f->uv[b].x + f->uv[c].x) / UST_R(3.0);
        *v = (f->uv[a].y + f->uv[b].y + f->uv[c].y) / UST_R(3.0);
        return true;
    }
    return false;
}

static void extreme_init(ust_strain_extreme *e)
{
    e->value = 0;
    e->tri = SIZE_MAX;
    e->u = 0;
    e->v = 0;
    e->face = UST_MESH_NO_FACE;
}

/* Ties keep the earlier (lower) triangle: strict comparisons, ascending order. */
static void track(ust_strain_extreme *mx, ust_strain_extreme *mn, ust_real x, size_t t)
{
    if (mx->tri == SIZE_MAX || x > mx->value) {
        mx->value = x;
        mx->tri = t;
    }
    if (mn->tri == SIZE_MAX || x < mn->value) {
        mn->value = x;
        mn->tri = t;
    }
}

static void locate(const ust_strain_field *f, ust_strain_extreme *e)
{
    (void)ust_strain_tri_locate(f, e->tri, &e->u, &e->v, &e->face);
}

/* The shared computation: r arrives with its shape and location fields set (m, n, the
 * parameter range or the mesh arrays, tri_count, vertex_count); the arrays and the
 * statistics are filled here. Transactional as ust_strain_compute. */
static ust_status strain_run(const strain_src *s, const ust_vec2 *blank, ust_strain_field *r,
                             ust_strain_field *f, ust_arena *out, ust_arena *scratch,
                             ust_diag *diag)
{
    ust_arena_mark mo, ms;
    ust_strain_stats *st = &r->stats;
    ust_real *w, orient, sum_blank = 0, sum_eq = 0, sum_w = 0;
    size_t T = s->T, V = s->V, t, k;
    ust_strain_extreme *ex[10];
    UST_ASSERT(out != scratch);
    mo = ust_arena_save(out);
    ms = ust_arena_save(scratch);
    memset(st, 0, sizeof *st);
    r->major = UST_NEW(out, ust_real, T);
    r->minor = UST_NEW(out, ust_real, T);
    r->theta = UST_NEW(out, ust_real, T);
    r->area = UST_NEW(out, ust_real, T);
    r->flags = UST_NEW(out, uint8_t, T);
    r->vmajor = UST_NEW(out, ust_real, V);
    r->vminor = UST_NEW(out, ust_real, V);
    r->vequivalent = UST_NEW(out, ust_real, V);
    r->vvalid = UST_NEW(out, uint8_t, V);
    if (r->major == NULL || r->minor == NULL || r->theta == NULL || r->area == NULL ||
        r->flags == NULL || r->vmajor == NULL || r->vminor == NULL ||
        r->vequivalent == NULL || r->vvalid == NULL) {
        ust_arena_oom(out, diag, "strain");
        ust_arena_restore(out, mo);
        return UST_ENOMEM;
    }
    w = UST_NEW(scratch, ust_real, V);
    if (w == NULL) {
        ust_arena_oom(scratch, diag, "strain");
        ust_arena_restore(out, mo);
        return UST_ENOMEM;
    }
    for (k = 0; k < V; k++) {
        r->vmajor[k] = 0;
        r->vminor[k] = 0;
        r->vequivalent[k] = 0;
        w[k] = 0;
    }

    /* The blank's orientation: the sign of its total signed area. */
    for (t = 0; t < T; t++) {
        size_t v[3];
        ust_real d;
        src_triangle(s, t, v);
        d = (blank[v[1]].x - blank[v[0]].x) * (blank[v[2]].y - blank[v[0]].y) -
            (blank[v[1]].y - blank[v[0]].y) * (blank[v[2]].x - blank[v[0]].x);
        if (usti_isfinite(d)) {
            sum_blank += d;
        }
    }
    orient = sum_blank < 0 ? UST_R(-1.0) : UST_R(1.0);

    ex[0] = &st->major_max;
    ex[1] = &st->major_min;
    ex[2] = &st->minor_max;
    ex[3] = &st->minor_min;
    ex[4] = &st->average_max;
    ex[5] = &st->average_min;
    ex[6] = &st->equivalent_max;
    ex[7] = &st->equivalent_min;
    ex[8] = &st->thinning_max;
    ex[9] = &st->thinning_min;
    for (k = 0; k < 10; k++) {
        extreme_init(ex[k]);
    }

    for (t = 0; t < T; t++) {
        size_t v[3], rv[3];
        ust_strain_point p;
        src_triangle(s, t, v);
        tri_kernel(&blank[v[0]], &blank[v[1]], &blank[v[2]], &s->pos[v[0]], &s->pos[v[1]],
                   &s->pos[v[2]], orient, &p);
        r->major[t] = p.major;
        r->minor[t] = p.minor;
        r->theta[t] = p.theta;
        r->area[t] = p.area_part;
        r->flags[t] = (uint8_t)p.flags;
        st->area_part += p.area_part;
        st->area_blank += p.area_blank;
        if (p.flags != 0) {
            if ((p.flags & UST_STRAIN_NONFINITE) != 0) {
                st->nonfinite_count++;
            } else if ((p.flags & UST_STRAIN_ZERO_PART) != 0) {
                st->zero_part_count++;
            } else if ((p.flags & UST_STRAIN_ZERO_BLANK) != 0) {
                st->zero_blank_count++;
            } else {
                st->flipped_count++;
            }
            continue;
        }
        st->valid_count++;
        track(&st->major_max, &st->major_min, p.major, t);
        track(&st->minor_max, &st->minor_min, p.minor, t);
        track(&st->average_max, &st->average_min, (p.major + p.minor) / 2, t);
        track(&st->equivalent_max, &st->equivalent_min, p.equivalent, t);
        track(&st->thinning_max, &st->thinning_min, p.thinning, t);
        sum_eq += p.area_part * p.equivalent;
        sum_w += p.area_part;
        /* Vertex sums, once per distinct point of the surface. */
        for (k = 0; k < 3; k++) {
            rv[k] = src_rep(s, v[k]);
        }
        for (k = 0; k < 3; k++) {
            if ((k >= 1 && rv[k] == rv[0]) || (k == 2 && rv[2] == rv[1])) {
                continue;
            }
            r->vmajor[rv[k]] += p.area_part * p.major;
            r->vminor[rv[k]] += p.area_part * p.minor;
            r->vequivalent[rv[k]] += p.area_part * p.equivalent;
            w[rv[k]] += p.area_part;
        }
    }
    st->equivalent_mean = sum_w > 0 ? sum_eq / sum_w : 0;
    for (k = 0; k < 10; k++) {
        locate(r, ex[k]);
    }

    /* Averages at the representative vertices, then copied to their partners. */
    for (k = 0; k < V; k++) {
        if (w[k] > 0) {
            r->vmajor[k] /= w[k];
            r->vminor[k] /= w[k];
            r->vequivalent[k] /= w[k];
            r->vvalid[k] = 1;
        } else {
            r->vvalid[k] = 0;
        }
    }
    if (s->g != NULL) {
        for (k = 0; k < V; k++) {
            size_t rep = src_rep(s, k);
            if (rep != k) {
                r->vmajor[k] = r->vmajor[rep];
                r->vminor[k] = r->vminor[rep];
                r->vequivalent[k] = r->vequivalent[rep];
                r->vvalid[k] = r->vvalid[rep];
            }
        }
    }
    ust_arena_restore(scratch, ms);
    *f = *r;
    return UST_OK;
}

ust_status ust_strain_compute(const ust_grid *g, const ust_vec2 *blank, ust_strain_field *f,
                              ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_strain_field r;
    strain_src s;
    if (g == NULL || blank == NULL || f == NULL || out == NULL || scratch == NULL ||
        g->pos == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "strain: NULL argument");
    }
    if (g->m < 2 || g->n < 2) {
        return ust_diag_set(diag, UST_EINVAL, "strain: grid %u x %u needs at least 2 x 2",
                            (unsigned)g->m, (unsigned)g->n);
    }
    if (g->m > UST_GRID_MAX || g->n > UST_GRID_MAX) {
        return ust_diag_set(diag, UST_ELIMIT, "strain: grid %u x %u exceeds UST_GRID_MAX %d",
                            (unsigned)g->m, (unsigned)g->n, UST_GRID_MAX);
    }
    memset(&s, 0, sizeof s);
    s.g = g;
    s.pos = g->pos;
    s.T = tri_total(g->m, g->n);
    s.V = (size_t)g->m * g->n;
    memset(&r, 0, sizeof r);
    r.m = g->m;
    r.n = g->n;
    r.u0 = g->u0;
    r.u1 = g->u1;
    r.v0 = g->v0;
    r.v1 = g->v1;
    r.tri_count = s.T;
    r.vertex_count = s.V;
    return strain_run(&s, blank, &r, f, out, scratch, diag);
}

ust_status ust_strain_compute_mesh(const ust_mesh *part, const ust_vec2 *blank,
                                   ust_strain_field *f, ust_arena *out, ust_arena *scratch,
                                   ust_diag *diag)
{
    ust_strain_field r;
    strain_src s;
    size_t k;
    if (part == NULL || blank == NULL || f == NULL || out == NULL || scratch == NULL ||
        part->pos == NULL || part->tri == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "strain: NULL argument");
    }
    if (part->vertex_count > UST_MESH_MAX || part->triangle_count > UST_MESH_MAX) {
        return ust_diag_set(diag, UST_ELIMIT,
                            "strain: mesh of %lu vertices, %lu triangles exceeds UST_MESH_MAX",
                            (unsigned long)part->vertex_count,
                            (unsigned long)part->triangle_count);
    }
    if (part->vertex_count < 3 || part->triangle_count < 1) {
        return ust_diag_set(diag, UST_EINVAL,
                            "strain: mesh of %lu vertices, %lu triangles has no triangle",
                            (unsigned long)part->vertex_count,
                            (unsigned long)part->triangle_count);
    }
    for (k = 0; k < 3 * (size_t)part->triangle_count; k++) {
        if (part->tri[k] >= part->vertex_count) {
            return ust_diag_set(diag, UST_EINVAL,
                                "strain: triangle %lu: vertex index %lu out of range "
                                "(%lu vertices)",
                                (unsigned long)(k / 3), (unsigned long)part->tri[k],
                                (unsigned long)part->vertex_count);
        }
    }
    memset(&s, 0, sizeof s);
    s.pos = part->pos;
    s.tri = part->tri;
    s.T = part->triangle_count;
    s.V = part->vertex_count;
    memset(&r, 0, sizeof r);
    r.tri_count = s.T;
    r.vertex_count = s.V;
    r.tri = part->tri;
    r.tface = part->tface;
    r.uv = part->uv;
    r.vface = part->vface;
    return strain_run(&s, blank, &r, f, out, scratch, diag);
}
