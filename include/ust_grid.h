/* Uniform parameter grid of a surface: tessellation and implicit 8-neighbour topology.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_GRID_H
#define UST_GRID_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_nurbs.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Types ------------------------------------------------------------------------ */

/* Edge and seam flags of a grid (ust_grid.flags). */
#define UST_GRID_COLLAPSED_U0 0x01u /* row i = 0 maps to one point (a pole) */
#define UST_GRID_COLLAPSED_U1 0x02u /* row i = m-1 maps to one point */
#define UST_GRID_COLLAPSED_V0 0x04u /* column j = 0 maps to one point */
#define UST_GRID_COLLAPSED_V1 0x08u /* column j = n-1 maps to one point */
#define UST_GRID_SEAM_U 0x10u       /* row i = 0 coincides with row i = m-1 (closed in u) */
#define UST_GRID_SEAM_V 0x20u       /* column j = 0 coincides with column j = n-1 */

/* An m x n grid of surface points V(i, j) = S(u_i, v_j), u_i = u0 + i (u1-u0)/(m-1),
 * v_j = v0 + j (v1-v0)/(n-1). Vertex (i, j) is stored at index i * n + j (row-major,
 * i slowest). `nrm` holds unit normals (S_u x S_v direction) or is NULL.
 *
 * Triangulation, used by every area and strain figure: cell (i, j), i < m-1, j < n-1,
 * with corners a = (i,j), b = (i+1,j), c = (i+1,j+1), d = (i,j+1) is split along the
 * diagonal a-c into triangle 2k = (a, b, c) and triangle 2k+1 = (a, c, d), k = i*(n-1)+j.
 * Both are counter-clockwise in parameter space (u to the right, v up). */
typedef struct ust_grid {
    uint32_t m;
    uint32_t n;
    ust_vec3 *pos;
    ust_vec3 *nrm;
    ust_real u0, u1, v0, v1;
    uint32_t flags;
} ust_grid;

static inline size_t ust_grid_index(const ust_grid *g, uint32_t i, uint32_t j)
{
    return (size_t)i * g->n + j;
}

static inline size_t ust_grid_triangle_count(const ust_grid *g)
{
    return (g->m < 2 || g->n < 2) ? 0 : 2 * (size_t)(g->m - 1) * (g->n - 1);
}

/* The representative of vertex (i, j) of an m x n grid once the welds `w` (UST_GRID_*
 * flags; the grid's own flags, or the subset a stage welds) are applied: the copy with
 * the smallest index of the point (i, j) is. A seam's last row (column) is its first; a
 * collapsed row or column is one point, and collapsed lines that meet at a corner (or
 * face each other across a seam) are the same point. So every copy of one point has the
 * same representative and ust_grid_rep of a representative is itself, for every flag
 * set a surface can have (a seam beside one pole makes both sides poles). The one owner
 * of "which grid vertices are one point" once the flags are known. O(1). */
static inline size_t ust_grid_rep(uint32_t w, uint32_t m, uint32_t n, uint32_t i, uint32_t j)
{
    /* Line bits: 1 row 0, 2 row m-1, 4 column 0, 8 column n-1 (the flags' own order). */
    uint32_t lines = 0, grown;
    if ((w & UST_GRID_SEAM_U) != 0 && i == m - 1) {
        i = 0;
    }
    if ((w & UST_GRID_SEAM_V) != 0 && j == n - 1) {
        j = 0;
    }
    lines |= i == 0 ? 1u : 0u;
    lines |= i == m - 1 ? 2u : 0u;
    lines |= j == 0 ? 4u : 0u;
    lines |= j == n - 1 ? 8u : 0u;
    lines &= w;
    if (lines == 0) {
        return (size_t)i * n + j;
    }
    do {
        grown = lines;
        if ((lines & 3u) != 0) { /* a row-pole meets the column-poles at its ends */
            lines |= w & 12u;
        }
        if ((lines & 12u) != 0) {
            lines |= w & 3u;
        }
        if ((w & UST_GRID_SEAM_U) != 0 && (lines & 3u) != 0) {
            lines |= w & 3u;
        }
        if ((w & UST_GRID_SEAM_V) != 0 && (lines & 12u) != 0) {
            lines |= w & 12u;
        }
    } while (lines != grown);
    if ((lines & 5u) != 0) {
        return 0; /* row 0 or column 0 holds vertex (0, 0) */
    }
    return (lines & 8u) != 0 ? (size_t)n - 1 : (size_t)(m - 1) * n;
}


/* Stores the vertex indices of triangle `t` (0 <= t < ust_grid_triangle_count) in v[3],
 * counter-clockwise in parameter space. */
static inline void ust_grid_triangle(const ust_grid *g, size_t t, size_t v[3])
{
    size_t k = t / 2;
    size_t i = k / (g->n - 1), j = k % (g->n - 1);
    size_t a = i * g->n + j;
    v[0] = a;
    if ((t & 1u) == 0) {
        v[1] = a + g->n;     /* (i+1, j) */
        v[2] = a + g->n + 1; /* (i+1, j+1) */
    } else {
        v[1] = a + g->n + 1; /* (i+1, j+1) */
        v[2] = a + 1;        /* (i, j+1) */
    }
}

/* The 8-neighbour ring of vertex (i, j), counter-clockwise in parameter space starting
 * at (i+1, j): offsets (di, dj) for k = 0..7. Even k are the primary neighbours (i±1,
 * j±1), odd k the secondary (diagonal) ones (thesis 3.3). A neighbour exists when
 * 0 <= i+di < m and 0 <= j+dj < n. */
static inline void ust_grid_ring_offset(int k, int *di, int *dj)
{
    static const signed char ring_di[8] = {1, 1, 0, -1, -1, -1, 0, 1};
    static const signed char ring_dj[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    *di = ring_di[k & 7];
    *dj = ring_dj[k & 7];
}

/* ---- Tessellation --------------------------------------------------------------------
 * Reference: thesis 3.2.1 (uniform parametric grid V_ij = S(u_i, v_j)) and 3.3 (the
 * 8-neighbour topology, implicit here). Vertex (i, j) is evaluated by the tensor
 * product: the u-basis once per grid row, the v-basis (and its derivative) once per grid
 * column, each row's control rows weighted once, then a degree_v + 1 term sum per vertex.
 * Memory per vertex is the output only: 3 reals (positions) or 6 (with normals), i.e. 24
 * or 48 bytes in the double build; topology costs nothing (index arithmetic above). */

/* Tessellation options. */
typedef struct ust_grid_opts {
    bool normals;      /* also compute unit normals into ust_grid.nrm */
    ust_real weld_tol; /* distance (mm) under which points coincide for the seam and
                          collapsed-edge flags; <= 0: the default,
                          max(UST_EPS_LEN_MM, UST_GRID_WELD_REL * bounding-box diagonal) */
} ust_grid_opts;

/* @@ UST_GRID_WELD_REL: default weld tolerance relative to the grid's size. Poles and
 * seams of CAD surfaces coincide to rounding (1e-15) when built exactly, otherwise to the
 * modeller's tolerance (1e-7 units in OpenCascade, 1e-6 to 1e-3 mm elsewhere; one of the
 * shared CAD files has a seam open by 3.5e-7 of the part). A whole boundary row must lie
 * within it, so a generous value cannot weld real edges: 1e-5 (0.001 mm on 100 mm). */
#ifndef UST_GRID_WELD_REL
#ifdef UST_REAL_FLOAT
#define UST_GRID_WELD_REL 1e-5f
#else
#define UST_GRID_WELD_REL 1e-5
#endif
#endif

/* @@ UST_GRID_LINES_DRAWN_MAX: most rows (and most columns) of a mapped grid that an
 * export draws (the blank's SVG and IGES): a 1000 x 1000 blank drawn whole is 2000
 * polylines of 1000 points each, far more than a drawing shows and 130 MB of IGES. */
#ifndef UST_GRID_LINES_DRAWN_MAX
#define UST_GRID_LINES_DRAWN_MAX 200u
#endif

/* The step between drawn lines when `count` lines (rows or columns) exist: every k-th line
 * is drawn, and always the last, so at most UST_GRID_LINES_DRAWN_MAX + 1 are. */
static inline uint32_t ust_grid_line_step(uint32_t count)
{
    return count > UST_GRID_LINES_DRAWN_MAX
               ? (count + UST_GRID_LINES_DRAWN_MAX - 1u) / UST_GRID_LINES_DRAWN_MAX
               : 1u;
}

/* The index of the k-th drawn line of `count` (k < ust_grid_lines_drawn(count)). */
static inline uint32_t ust_grid_drawn_line(uint32_t k, uint32_t count)
{
    uint64_t i = (uint64_t)k * ust_grid_line_step(count);
    return i < (uint64_t)count - 1u ? (uint32_t)i : count - 1u;
}

/* The number of lines drawn of `count` with step ust_grid_line_step(count). */
static inline uint32_t ust_grid_lines_drawn(uint32_t count)
{
    uint32_t k = ust_grid_line_step(count);
    return count == 0 ? 0u : (count - 1u) / k + 1u + ((count - 1u) % k != 0 ? 1u : 0u);
}

/* Sets `o` to the defaults: no normals, default weld tolerance. */
UST_API void ust_grid_opts_default(ust_grid_opts *o);

/* Bytes of `out` ust_grid_tessellate needs for an m x n grid: m n positions, plus m n
 * normals if with_normals. 0 if m or n is outside 2..UST_GRID_MAX. */
UST_API size_t ust_grid_out_size(uint32_t m, uint32_t n, bool with_normals);

/* Bytes of `scratch` ust_grid_tessellate needs for surface `s` on a grid with n columns:
 * the span and v-basis of every column (twice with normals: the basis and its
 * derivative; plus the column parameter), the weighted control row (4 count_v reals;
 * twice with normals) and, with normals, two derivative scales per v span. O(n degree_v
 * + count_v), independent of m. 0 if s is NULL or its degree or counts are out of range. */
UST_API size_t ust_grid_scratch_size(const ust_nurbs_surface *s, uint32_t n,
                                     bool with_normals);

/* Validates `s` (ust_nurbs_validate) and tessellates it on the uniform m x n grid over
 * [u0,u1] x [v0,v1] (see ust_grid above; u_i as ust_grid_u gives it, the last exactly
 * u1). opts NULL means ust_grid_opts_default. Writes pos (and nrm) into `out`, the
 * parameter range, and flags: UST_GRID_COLLAPSED_* when every vertex of a boundary row
 * or column is within weld_tol of its first vertex, UST_GRID_SEAM_U / _V when every
 * vertex of row 0 / column 0 is within weld_tol of its partner in row m-1 / column n-1.
 * Normals are unit and finite everywhere: at vertices where S_u x S_v degenerates
 * (poles, collapsed edges) they are the limit of ust_nurbs_normal approached from inside
 * the grid; on an edge flagged collapsed they are that limit even when the edge collapses
 * only within weld_tol (CAD poles often do: the residual S_v is then noise in a random
 * direction, and S_u x S_v would point anywhere). Returns UST_OK; UST_EINVAL (invalid surface: the validation message; m or
 * n < 2); UST_ELIMIT (m or n > UST_GRID_MAX); UST_EDEGEN (normals asked for and the
 * surface has no normal at some vertex, even nearby); UST_ENOMEM. Transactional: on error
 * *g is untouched and `out` restored; `scratch` is always restored.
 * Memory: ust_grid_out_size(m, n, normals) in out, ust_grid_scratch_size(s, n, normals)
 * in scratch. Time O(m count_v (degree_u + 1) + m n (degree_v + 1)): a small constant per
 * vertex (see `make bench`). */
UST_API ust_status ust_grid_tessellate(const ust_nurbs_surface *s, uint32_t m, uint32_t n,
                                       const ust_grid_opts *opts, ust_grid *g,
                                       ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* The parameter u_i of grid row i (0 <= i < m): u0 + (u1 - u0) i / (m - 1), exactly u1
 * for i = m - 1. Time O(1). */
UST_API ust_real ust_grid_u(const ust_grid *g, uint32_t i);

/* The parameter v_j of grid column j (0 <= j < n), as ust_grid_u. */
UST_API ust_real ust_grid_v(const ust_grid *g, uint32_t j);

/* Recomputes the collapsed-edge and seam flags of `g` (as ust_grid_tessellate sets them)
 * with weld tolerance `tol` (<= 0: the default) and returns them. Time O(m + n), plus
 * O(m n) for the default tolerance (ust_grid_weld_tol). */
UST_API uint32_t ust_grid_detect_flags(const ust_grid *g, ust_real tol);

/* The default weld tolerance of `g`: max(UST_EPS_LEN_MM, UST_GRID_WELD_REL * diagonal
 * of its bounding box). Time O(m n). */
UST_API ust_real ust_grid_weld_tol(const ust_grid *g);

/* The axis-aligned bounding box of the grid's vertices. Time O(m n). */
UST_API void ust_grid_bbox(const ust_grid *g, ust_vec3 *lo, ust_vec3 *hi);

/* The area of triangle t (0 <= t < ust_grid_triangle_count) of the triangulation above,
 * in mm^2. Time O(1). */
UST_API ust_real ust_grid_triangle_area(const ust_grid *g, size_t t);

/* The polyhedral area of the grid: the sum of its 2 (m-1)(n-1) triangle areas with the
 * triangulation above (compensated summation, so the sum adds no error beyond a few ulp).
 * Compare with ust_nurbs_area to separate discretisation from mapping error.
 * Time O(m n); no memory. */
UST_API ust_real ust_grid_area(const ust_grid *g);

/* ---- The hyperpatch of a developed blank (thesis 7.5.3, appendix B) -------------------- */

/* Bytes of `out` that ust_hyperpatch_from_blank needs for an m x n grid. */
UST_API size_t ust_hyperpatch_blank_out_size(uint32_t m, uint32_t n);

/* The forming hyperpatch whose w = 0 is the developed blank: grid vertex (i, j) travels
 * in a straight line from its blank position blank[i * n + j] (x, y), lifted to
 * z = the smallest z of the grid's vertices, at w = 0, to its formed position
 * g->pos[i * n + j] at w = 1. It is a trivariate B-spline of degree 1 in u and v whose
 * knots are the grid parameters u_i, v_j (doubled at the ends), so that its control net
 * is the grid itself, and of degree 2 in w (knots 0 0 0 1 1 1, middle layer the
 * midpoints: a per-vertex quadratic in w that is a straight line at uniform speed).
 * Hence S(u_i, v_j, w) = (1-w) blank_ij + w V_ij exactly; between vertices it is the
 * bilinear interpolant of the cells. Blank coordinates are taken as world x, y (punch
 * along +z); rotate them first for another punch frame. The arrays live in `out`.
 * Returns UST_OK; UST_EINVAL (m or n < 2, NULL or non-finite data, empty range);
 * UST_ELIMIT (m or n above UST_GRID_MAX); UST_ENOMEM (transactional).
 * Memory: ust_hyperpatch_blank_out_size(m, n). Time O(m n). */
UST_API ust_status ust_hyperpatch_from_blank(const ust_grid *g, const ust_vec2 *blank,
                                             ust_hyperpatch *h, ust_arena *out,
                                             ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_GRID_H */
