/* Internal interface between the blank-development framework and its methods.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_DEVELOP_INTERNAL_H
#define UST_DEVELOP_INTERNAL_H

#include "ust_internal.h"
#include "ust_develop.h"

/* The thesis method (src/develop_thesis.c). `g` is already expressed in the punch frame
 * (punch travel along +z, blank plane z = 0). Writes pos[0..m*n-1] (every vertex; ones
 * never reached are left at their z-projection and counted as UST_CASE_UNMAPPED),
 * adds to case_count[], and stores at most `starts_cap` start indices in starts[]
 * (count in *start_count). Uses only `scratch`, which it restores.
 * Returns UST_OK, UST_ENOMEM, UST_EDEGEN (no interior vertex, or a degenerate seed). */
ust_status usti_develop_thesis(const ust_grid *g, const ust_develop_opts *o, ust_vec2 *pos,
                               size_t case_count[UST_CASE_COUNT], size_t *starts,
                               size_t starts_cap, size_t *start_count, ust_arena *scratch,
                               ust_diag *diag);

/* Bytes of scratch usti_develop_thesis needs at most for an m x n grid. */
size_t usti_develop_thesis_scratch_size(uint32_t m, uint32_t n);

/* ---- Shared by the framework (src/develop.c) and the robust method ------------------ */

/* The punch frame: blank x axis e1, y axis e2 and punch direction d, orthonormal and
 * right-handed (e1 x e2 = d). A point P has blank-plane coordinates (P.e1, P.e2) and
 * height P.d. `identity` is true when (e1, e2, d) are the global axes. */
typedef struct usti_frame {
    ust_vec3 e1, e2, d;
    bool identity;
    int sigma; /* +1 if the grid is counter-clockwise seen from the punch, else -1 */
} usti_frame;

static inline ust_real usti_frame_height(const usti_frame *f, ust_vec3 p)
{
    return f->identity ? p.z : usti_v3_dot(p, f->d);
}

static inline ust_vec2 usti_frame_project(const usti_frame *f, ust_vec3 p)
{
    ust_vec2 r;
    if (f->identity) {
        r.x = p.x;
        r.y = p.y;
    } else {
        r.x = usti_v3_dot(p, f->e1);
        r.y = usti_v3_dot(p, f->e2);
    }
    return r;
}

/* The punch frame (src/develop_base.c) of direction d (not normalised): x the global X axis made perpendicular
 * to d, or Y when X is within 25 degrees of d; sigma is left for the caller. Returns UST_OK
 * or UST_EINVAL (d zero or not finite). */
ust_status usti_develop_frame(ust_vec3 d, usti_frame *f, ust_diag *diag);

/* The 99th percentile (nearest rank, src/develop_base.c) of n non-negative floats, 0 if n is 0 (radix select
 * in place of a sort; hist: 256 words). */
ust_real usti_develop_p99(const float *err, size_t n, uint32_t *hist);

/* The representative of grid vertex (i, j) once the welds `w` are applied: ust_grid_rep. */
#define usti_dev_rep(w, m, n, i, j) ust_grid_rep((w), (m), (n), (i), (j))

/* Start points of the robust method (src/develop_start.c; thesis 3.4, 5.1): the plateau at the top and every
 * peak or plateau within o->peak_tol of it. Each start is the vertex deepest inside its
 * plateau (largest edge distance from the plateau's rim, welds respected), so a revolved
 * part starts at its pole and a rectangular punch face at its centre. Stores at most `cap`
 * starts, highest first, in starts[] (count in *count); *plateau_count gets the number of
 * vertices of the first start's plateau and, if `plateau` is not NULL, plateau[v] = 1 marks
 * them (others 0). Uses scratch only (restored). Returns UST_OK, UST_ENOMEM, UST_EDEGEN
 * (no vertex off the open boundary). Time: O(m n). */
ust_status usti_develop_find_starts(const ust_grid *g, uint32_t welds, const usti_frame *fr,
                                    const ust_develop_opts *o, size_t *starts, size_t cap,
                                    size_t *count, unsigned char *plateau,
                                    size_t *plateau_count, ust_arena *scratch);

/* Bytes of scratch usti_develop_find_starts needs at most. */
size_t usti_develop_find_starts_scratch_size(uint32_t m, uint32_t n);

/* Grows a one-vertex placement region reg[] (m*n marks) to the edge neighbours of start s
 * (welds w respected, as the start search walks them), so the placement's rotation is
 * fixed. Time O(degree of s). */
void usti_develop_grow_region(uint32_t w, uint32_t m, uint32_t n, size_t s, unsigned char *reg);

/* The robust method (src/develop_robust.c). `g` in its own coordinates; `welds` the
 * welded UST_GRID_* bits; `fr` the punch frame. Writes pos[0..m*n-1] in a frame of its
 * own, counter-clockwise in parameter orientation (its initial guess is the projection,
 * mirrored in x when fr->sigma < 0): the framework mirrors it back, scales it and places
 * it. Adds to case_count[] and stores the start points, the first start's plateau marks
 * (plateau[0..m*n-1], the caller's) and their count as usti_develop_find_starts does.
 * Uses only `scratch` (restored).
 * Returns UST_OK, UST_ENOMEM, UST_EDEGEN. Time and memory: O(m n). */
ust_status usti_develop_robust(const ust_grid *g, uint32_t welds, const usti_frame *fr,
                               const ust_develop_opts *o, ust_vec2 *pos,
                               size_t case_count[UST_CASE_COUNT], size_t *starts,
                               size_t starts_cap, size_t *start_count, unsigned char *plateau,
                               size_t *plateau_count, ust_arena *scratch, ust_diag *diag);

/* Bytes of scratch usti_develop_robust needs at most for an m x n grid. */
size_t usti_develop_robust_scratch_size(uint32_t m, uint32_t n);

/* The fold-free guarantee. A robust blank with a flipped (non-degenerate) triangle, or
 * whose p99 of |A2/A3 - 1| is above USTI_DEVELOP_GUARD_P99, is developed again by the
 * mesh method. The robust method's own figures on the analytic parts are within it (the
 * pan's 2.2% at 100 x 100 the largest): they are not touched. */
#ifndef USTI_DEVELOP_GUARD_P99
#define USTI_DEVELOP_GUARD_P99 UST_R(0.025)
#endif

/* The repair (src/develop_mesh.c): develops grid g (welds applied) by the fold-free mesh
 * method. `pos` is the framework's placed blank (mirrored when sigma < 0) with `flips`
 * flipped triangles and percentile `p99`; without flips it is the start (unmirrored), else
 * a fold-free one is built. The result replaces pos, in the robust method's frame
 * (counter-clockwise in parameter orientation), and *repaired is set, when pos folded or
 * the result's p99 is lower; otherwise pos is untouched. Uses only scratch (restored).
 * Returns UST_OK, UST_ENOMEM, or the mesh method's error when pos folded and the mesh
 * method failed. */
ust_status usti_develop_repair(const ust_grid *g, uint32_t welds, ust_vec2 *pos, int sigma,
                               size_t flips, ust_real p99, bool *repaired, ust_arena *scratch,
                               ust_diag *diag);

/* Bytes of scratch usti_develop_repair needs at most for an m x n grid. */
size_t usti_develop_repair_scratch_size(uint32_t m, uint32_t n);


/* ---- The energy of the robust method, shared with the mesh method (src/develop_mesh.c) -- */

/* One triangle of a vertex's fan: the other two corners and the part metric. */
typedef struct usti_fantri {
    size_t q, r;     /* the other two corners, counter-clockwise after the vertex */
    ust_real a2, b2, c2, A; /* |qr|^2, |pr|^2, |pq|^2 and part area */
} usti_fantri;

/* Energy of triangle (p, q, r) and its gradient and Hessian with respect to p (h = xx, xy,
 * yy). A blank triangle that is not counter-clockwise has no MIPS term (it is unbounded
 * there), only the area term, whose pull towards the part area unfolds it; the function
 * then returns 1 (a flip), else 0. */
static inline int usti_dev_tri_vertex(ust_real px, ust_real py, ust_vec2 q, ust_vec2 r,
                                      const usti_fantri *t, ust_real wa, ust_real *e,
                                      ust_real g[2], ust_real h[3])
{
    /* area term wa (l - A)^2 / A; MIPS term A S / l - 2 A = S' / (4 l) - 2 A with S' = 4 A S
     * the cotangent-weighted squared edges (cot = (b2 + c2 - a2) / 4A): one division
     * 1 / (A l) gives both 1 / A and 1 / l */
    ust_real A = t->A, a2 = t->a2, b2 = t->b2, c2 = t->c2;
    ust_real qx = q.x - px, qy = q.y - py, rx = r.x - px, ry = r.y - py;
    ust_real l = UST_R(0.5) * (qx * ry - qy * rx), d = l - A;
    ust_real glx = UST_R(0.5) * (q.y - r.y), gly = UST_R(0.5) * (r.x - q.x);
    ust_real iA, il, wr, cp, cq, cr, S, M, gsx, gsy, hs, il2, dqr_x, dqr_y;
    if (l > 0) {
        ust_real inv = UST_R(1.0) / (A * l);
        iA = l * inv;
        il = A * inv;
    } else {
        iA = UST_R(1.0) / A;
        il = 0;
    }
    wr = 2 * wa * d * iA;
    *e += wa * d * d * iA;
    if (g != NULL) {
        g[0] += wr * glx;
        g[1] += wr * gly;
    }
    if (h != NULL) {
        ust_real wa2 = 2 * wa * iA;
        h[0] += wa2 * glx * glx;
        h[1] += wa2 * glx * gly;
        h[2] += wa2 * gly * gly;
    }
    if (!(l > 0)) {
        return 1;
    }
    cp = b2 + c2 - a2;
    cq = a2 + c2 - b2;
    cr = a2 + b2 - c2;
    dqr_x = q.x - r.x;
    dqr_y = q.y - r.y;
    S = UST_R(0.5) *
        (cp * (dqr_x * dqr_x + dqr_y * dqr_y) + cq * (rx * rx + ry * ry) +
         cr * (qx * qx + qy * qy));
    M = UST_R(0.25) * S * il;
    *e += M - 2 * A;
    if (g == NULL) {
        return 0;
    }
    gsx = -(cq * rx + cr * qx);
    gsy = -(cq * ry + cr * qy);
    g[0] += UST_R(0.25) * il * gsx - M * il * glx;
    g[1] += UST_R(0.25) * il * gsy - M * il * gly;
    if (h != NULL) {
        ust_real m2 = 2 * M * il * il, q4 = UST_R(0.25) * il * il;
        hs = UST_R(0.25) * il * (cq + cr);
        il2 = 2 * q4;
        h[0] += hs - il2 * gsx * glx + m2 * glx * glx;
        h[1] += -q4 * (gsx * gly + glx * gsy) + m2 * glx * gly;
        h[2] += hs - il2 * gsy * gly + m2 * gly * gly;
    }
    return 0;
}

/* The largest t <= 1 (times 0.9) for which triangle (p + t dp, q + t dq, r + t dr) keeps
 * `keep` of its area (0: does not invert): the first root of a quadratic in t. */
static inline ust_real usti_dev_safe_t(ust_vec2 p, ust_vec2 q, ust_vec2 r, ust_vec2 dp,
                                       ust_vec2 dq, ust_vec2 dr, ust_real keep)
{
    ust_real ux = q.x - p.x, uy = q.y - p.y, vx = r.x - p.x, vy = r.y - p.y;
    ust_real dux = dq.x - dp.x, duy = dq.y - dp.y, dvx = dr.x - dp.x, dvy = dr.y - dp.y;
    ust_real a0 = ux * vy - uy * vx, a1 = ux * dvy + dux * vy - uy * dvx - duy * vx;
    ust_real a2 = dux * dvy - duy * dvx, c0, disc, t = UST_R(1.0), root;
    if (!(a0 > 0)) {
        return 0;
    }
    c0 = a0 * (1 - keep);
    /* c0 + a1 t + a2 t^2 > 0 on [0, t] */
    if (a2 == 0) {
        if (a1 < 0) {
            root = -c0 / a1;
            t = usti_min(t, UST_R(0.9) * root);
        }
        return t;
    }
    disc = a1 * a1 - 4 * a2 * c0;
    if (disc < 0) {
        return t; /* never reaches the limit */
    }
    disc = usti_sqrt(disc);
    {
        ust_real r1 = (-a1 - disc) / (2 * a2), r2 = (-a1 + disc) / (2 * a2), lo = usti_min(r1, r2);
        ust_real hi = usti_max(r1, r2);
        root = lo > 0 ? lo : (hi > 0 ? hi : UST_REAL_MAX);
    }
    if (root < UST_REAL_MAX) {
        t = usti_min(t, UST_R(0.9) * root);
    }
    return t;
}

/* The robust method's energy of one triangle (p, q, r) of the blank, counter-clockwise,
 * whose part triangle has squared sides a2 = |qr|^2, b2 = |pr|^2, c2 = |pq|^2 and area A:
 * A [(S / a - 2) + wa (a / A - 1)^2] (MIPS shape term only while the blank triangle is
 * counter-clockwise). g (2) and h (xx, xy, yy), when not NULL, get its gradient and
 * Hessian with respect to p. For the derivative test; the method calls the same code. */
ust_real usti_develop_tri_energy(ust_vec2 p, ust_vec2 q, ust_vec2 r, ust_real a2, ust_real b2,
                                 ust_real c2, ust_real A, ust_real wa, ust_real g[2],
                                 ust_real h[3]);

/* ---- Export helpers (src/develop_export.c), shared by the grid and mesh writers ---- */

/* A write buffer: text is gathered in b[] and passed to w in pieces; st keeps the first
 * error of w (later output is dropped). Numbers are formatted without libc (fixed point,
 * round half away from zero), so files are byte-identical everywhere. */
typedef struct usti_wbuf {
    ust_write_fn w;
    void *ctx;
    ust_status st;
    size_t len;
    char b[256];
} usti_wbuf;

void usti_wb_init(usti_wbuf *o, ust_write_fn w, void *ctx);
void usti_wb_flush(usti_wbuf *o);
void usti_wb_str(usti_wbuf *o, const char *s);
void usti_wb_uint(usti_wbuf *o, unsigned long long v);
/* x with `dec` decimals (dec <= 9). */
void usti_wb_num(usti_wbuf *o, ust_real x, int dec);
/* Flushes; returns the first error of w or UST_OK. */
ust_status usti_wb_end(usti_wbuf *o);
/* The SVG prologue of a blank whose drawing spans lo..hi (mm, y up: a margin of 3 %, the
 * group flipped); returns the outline stroke width (a sixth of the margin). */
ust_real usti_svg_begin(usti_wbuf *o, ust_vec2 lo, ust_vec2 hi);
/* "x,y " with 4 decimals (SVG path and polyline points). */
void usti_svg_pt(usti_wbuf *o, ust_vec2 p);

/* DXF R12: HEADER (extents lo..hi), TABLES (line type CONTINUOUS, the layers, the first
 * white, the others red) and the start of ENTITIES. */
void usti_dxf_begin(usti_wbuf *o, ust_vec2 lo, ust_vec2 hi, const char *const *layers,
                    unsigned nlayers);
/* One closed 2D POLYLINE on `layer` through pts[idx[k]] (idx NULL: pts[k]), k < count. */
void usti_dxf_polyline(usti_wbuf *o, const char *layer, const ust_vec2 *pts,
                       const uint32_t *idx, size_t count);
/* The end of ENTITIES and EOF. */
void usti_dxf_end(usti_wbuf *o);

#endif /* UST_DEVELOP_INTERNAL_H */
