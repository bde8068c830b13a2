/* Blank development: the constant area transformation (thesis ch. 3-5).
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_DEVELOP_H
#define UST_DEVELOP_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_grid.h"
#include "ust_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Types ------------------------------------------------------------------------ */

typedef enum ust_develop_method {
    UST_DEVELOP_ROBUST = 0, /* the default: see src/develop_robust.c */
    UST_DEVELOP_THESIS = 1  /* the thesis's marching algorithm, faithful, for comparison */
} ust_develop_method;

/* How many vertices went through each case (Table 1 style report). */
typedef enum ust_develop_case {
    UST_CASE_START = 0,     /* a start point, projected (3.4) */
    UST_CASE_SEED,          /* primary neighbour of a start, length of line kept (3.4) */
    UST_CASE_PLATEAU,       /* plateau vertex, mapped with no change of area (5.1.2) */
    UST_CASE_THREE,         /* three-neighbour kernel: two area loci intersected (3.5) */
    UST_CASE_COMMON_NORMAL, /* nearly parallel loci: common normal method (4.2.1) */
    UST_CASE_FOUR,          /* four mapped neighbours (5.2) */
    UST_CASE_FIVE_A,        /* five, type A (5.2) */
    UST_CASE_FIVE_B,        /* five, type B with the pseudo vertex (5.2) */
    UST_CASE_SIX,           /* six (5.2) */
    UST_CASE_SEVEN,         /* seven (5.2) */
    UST_CASE_FRONT,         /* robust method: placed by least squares over its mapped fan */
    UST_CASE_WELD,          /* welded to a seam or pole partner */
    UST_CASE_UNMAPPED,      /* never reached (thesis method stalled) */
    UST_CASE_COUNT
} ust_develop_case;

typedef struct ust_develop_opts {
    ust_develop_method method;
    ust_real epsilon;     /* common-normal condition number (4.2.1); default 0.3 */
    ust_vec3 direction;   /* punch direction; default (0, 0, 1): blank plane XY */
    ust_real plateau_tol; /* plateau: |z - z_max| <= plateau_tol * (z range); 1e-6 */
    int sweeps;           /* robust method: area-polishing sweeps on its base grid and the
                           * next finer one (a quarter of them on each finer grid after
                           * that); default 12 */
    ust_real peak_tol;    /* a local maximum within peak_tol * (z range) of the top is a
                           * start point too (several peaks, 5.1.1); default 0.05 */
} ust_develop_opts;

/* A developed blank. pos[i * n + j] is grid vertex (i, j) in the blank plane (mm), in a
 * frame whose x, y axes are perpendicular to the punch direction (for the default
 * direction +z they are the global X and Y; otherwise x is the global X axis, or Y when X
 * is within 25 degrees of the direction, made perpendicular to it, and y = direction x x).
 * `outline` is the trim line: the image of the surface boundary (seams and poles welded
 * away) as a closed counter-clockwise polygon, first vertex not repeated.
 *
 * A triangle is flipped when its blank image has zero area or the orientation opposite to
 * that of the part seen from the punch (for a part whose grid is counter-clockwise seen
 * from the punch, as every CAD normal pointing at the punch makes it: clockwise).
 * Triangles that are degenerate on the part (3D area below UST_DEVELOP_DEGEN_REL of the
 * mean, e.g. at a pole) take no part in any area figure. */
typedef struct ust_blank {
    uint32_t m, n;
    ust_vec2 *pos;
    ust_vec2 *outline;
    size_t outline_count;
    size_t *starts; /* grid indices of the start points */
    size_t start_count;
    ust_real area_3d;          /* polyhedral area of the grid (mm^2) */
    ust_real area_2d;          /* area of the developed triangles (mm^2) */
    ust_real area_diff_pct;    /* 100 (area_2d - area_3d) / area_3d */
    ust_real perimeter;        /* of the outline (mm) */
    ust_vec2 bbox_min, bbox_max;
    ust_real utilisation;      /* blank area / bounding rectangle area */
    ust_real tri_err_p99;      /* 99th percentile of |A2/A3 - 1| over triangles */
    ust_real tri_err_max;      /* largest |A2/A3 - 1| */
    size_t flipped_triangles;  /* triangles whose blank image is clockwise or empty */
    size_t case_count[UST_CASE_COUNT];
    ust_develop_method method; /* the method that produced pos */
    bool fallback;             /* true if the requested method failed and another ran */
    bool repaired;             /* true if the robust result folded (or more than 1% of its
                                * triangles were off their area by 10%) and the fold-free
                                * mesh method (ust_develop_mesh) developed the part */
} ust_blank;

/* ---- Limits and tolerances ----------------------------------------------------------- */

/* @@ UST_DEVELOP_STARTS_MAX: most start points reported (and used by the thesis method).
 * Each is one plateau or peak; 64 is far above any stamped part's punch faces. */
#ifndef UST_DEVELOP_STARTS_MAX
#define UST_DEVELOP_STARTS_MAX 64
#endif

/* @@ UST_DEVELOP_WELD_REL: two grid points closer than this times the grid's bounding-box
 * diagonal are the same point (pole and seam detection). Tessellators evaluate a pole or
 * a closed seam from the same control points, so they agree to rounding: 1e-9 leaves six
 * orders of headroom in double; float rounding of coordinates needs 1e-5. */
#ifndef UST_DEVELOP_WELD_REL
#ifdef UST_REAL_FLOAT
#define UST_DEVELOP_WELD_REL 1e-5f
#else
#define UST_DEVELOP_WELD_REL 1e-9
#endif
#endif

/* @@ UST_DEVELOP_DEGEN_REL: a part triangle whose 3D area is below this fraction of the
 * mean triangle area is degenerate (a collapsed edge) and ignored by every area figure. */
#ifndef UST_DEVELOP_DEGEN_REL
#ifdef UST_REAL_FLOAT
#define UST_DEVELOP_DEGEN_REL 1e-5f
#else
#define UST_DEVELOP_DEGEN_REL 1e-9
#endif
#endif

/* ---- Development ------------------------------------------------------------------- */

/* Returns the default options: robust method, epsilon 0.3, direction (0, 0, 1),
 * plateau_tol 1e-6, sweeps 12, peak_tol 0.05. Time: O(1). */
UST_API ust_develop_opts ust_develop_opts_default(void);

/* Bytes of `out` that ust_develop needs at most for an m x n grid: the vertex positions,
 * the outline (at most 2 (m + n) points) and the start list. Returns 0 if m or n is below 2
 * or the size overflows size_t. Memory: about 16 m n bytes (8 m n in the float build). */
UST_API size_t ust_develop_out_size(uint32_t m, uint32_t n);

/* Bytes of `scratch` that ust_develop needs at most for an m x n grid with any method and
 * direction (0 if m or n is below 2 or the size overflows): about 250 m n, the budget of
 * the fold-free guarantee (a robust blank that folds is developed again by the mesh
 * method, src/develop_mesh.c: about 125 bytes per triangle). The robust method itself
 * uses 35 to 45 m n (and a part that passes the check no more); the thesis method with a
 * punch direction other than +z first turns the grid into the punch frame, 48 m n, plus
 * its own temporaries. */
UST_API size_t ust_develop_scratch_size(uint32_t m, uint32_t n);

/* Develops the m x n part grid `g` onto the blank plane: the constant area
 * transformation. The blank plane is perpendicular to o->direction (default +z, the punch
 * travel) and the blank lies under the part: the punch face (the plateau at the top, or
 * the highest peak) keeps its projected position.
 *
 * Poles and seams are welded: a row or column that is one point (UST_GRID_COLLAPSED_*) maps
 * to one blank point, and the two columns (rows) of a closed seam (UST_GRID_SEAM_*) map to
 * the same blank points, so a revolved cup develops into one disc. When g->flags is 0 the
 * grid is searched for collapsed and coincident boundary rows and columns
 * (UST_DEVELOP_WELD_REL). A seam is welded only if the surface then has exactly one
 * boundary loop (a pole at one end of it); a tube open at both ends is cut along its seam.
 *
 * o->method selects the algorithm. UST_DEVELOP_ROBUST (src/develop_robust.c): a multigrid
 * minimisation of shear under an area-conservation penalty, a Poisson redistribution of area
 * and local area polishing; linear in the vertex count. UST_DEVELOP_THESIS
 * (src/develop_thesis.c): the thesis's marching algorithm. If the thesis method fails
 * (any error but UST_ENOMEM) or leaves a vertex unmapped, the robust method develops the
 * part instead and b->fallback is set; flipped triangles alone do not trigger the fallback,
 * because the thesis method is offered for comparison.
 *
 * The fold-free guarantee (robust method): if a non-degenerate triangle of the robust
 * blank is turned over, or the 99th percentile of |A2/A3 - 1| is above 2.5%, the grid
 * (welds applied) is developed by the mesh method of ust_develop_mesh, from the robust
 * blank when it has no fold, else from a fold-free start; that blank is returned (and
 * b->repaired set) when the robust one folded or it is better. A robust result is never
 * returned folded: if the mesh method fails on a folded one, the error is returned.
 *
 * On success fills *b: positions, outline, start points (in `out`) and every figure of
 * struct ust_blank. The total blank area equals the polyhedral part area to rounding: a
 * robust result is finally scaled uniformly by sqrt(area_3d / area_2d) (a change below the
 * reported per-triangle errors); a thesis result is reported as computed.
 *
 * Returns UST_OK; UST_EINVAL if g, o, b, out or scratch is NULL, out == scratch, m or n is
 * below 2 or above UST_GRID_MAX, g->pos is NULL, o->direction is zero or not finite,
 * o->epsilon or o->plateau_tol or o->peak_tol is negative or not finite, o->sweeps is
 * negative, or o->method is unknown; UST_ERANGE if a grid coordinate is not finite or
 * the method diverged (a blank position that is not finite);
 * UST_EDEGEN if the grid has no area (all points equal, or every triangle degenerate), is a
 * closed surface with no boundary (a sphere, a torus), has a pole and a closed seam with
 * only 3 grid lines round the seam (two distinct points per ring: no disc can be laid flat
 * from it), or the method found it degenerate;
 * UST_ENOMEM if `out` has fewer than ust_develop_out_size(m, n) or `scratch` fewer than
 * ust_develop_scratch_size(m, n) bytes free. On any error *b is untouched and `out` is as
 * at entry; `scratch` is always restored. `diag` (may be NULL) gets a message.
 * Memory: out <= ust_develop_out_size(m, n), scratch <= ust_develop_scratch_size(m, n).
 * Time: O(m n) for the robust method (a bounded number of linear passes).
 */
UST_API ust_status ust_develop(const ust_grid *g, const ust_develop_opts *o, ust_blank *b,
                               ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ---- Development of a mesh ---------------------------------------------------------- */

/* A developed mesh. pos[v] is mesh vertex v in the blank plane (mm), in the frame of
 * ust_blank; a vertex used by no triangle gets (0, 0). Triangle t's image keeps the
 * orientation of the part seen from the punch (as for ust_blank: counter-clockwise when
 * the mesh's triangles are counter-clockwise seen from the punch), so `flipped_triangles`
 * counts the same thing, and is 0 on every success (checked after the fact).
 * Boundary loops: loop k is loop_vertex[loop_start[k] .. loop_start[k + 1] - 1] (vertex
 * indices, first not repeated), on component loop_component[k]; loop_hole[k] is 0 for the
 * component's outline (counter-clockwise in the blank) and 1 for a hole (clockwise).
 * Components (edge-connected pieces) are developed each on its own and laid side by side
 * along +x, with a gap, in the order of their first triangles; component[t] names
 * triangle t's. */
typedef struct ust_mesh_blank {
    uint32_t vertex_count, triangle_count;
    ust_vec2 *pos;
    uint32_t *component;       /* per triangle */
    uint32_t components;
    uint32_t loop_count;       /* outlines (one per component) and holes */
    uint32_t holes;            /* loops that are holes */
    uint32_t *loop_start;      /* loop_count + 1 offsets */
    uint32_t *loop_vertex;
    uint32_t *loop_component;
    unsigned char *loop_hole;
    ust_real area_3d;          /* part area (mm^2), degenerate triangles excluded */
    ust_real area_2d;          /* blank area of the same triangles (mm^2) */
    ust_real area_diff_pct;    /* 100 (area_2d - area_3d) / area_3d */
    ust_vec2 bbox_min, bbox_max;
    ust_real tri_err_p99;      /* 99th percentile of |A2/A3 - 1| over triangles */
    ust_real tri_err_max;      /* largest |A2/A3 - 1| */
    size_t flipped_triangles;  /* 0 (see above) */
    uint32_t iterations;       /* Newton iterations of the minimisation */
    uint32_t cg_iterations;    /* conjugate-gradient iterations in them */
    bool converged;            /* the minimisation ended at its accuracy goal or at a
                                  stationary point; false: it ran out of iterations or
                                  could accept no step, so the blank is not yet the
                                  minimum and its strains may be far too high (the
                                  assessment then warns, UST_AW_UNCONVERGED) */
} ust_mesh_blank;

/* Bytes of `out` that ust_develop_mesh needs at most for a mesh of V vertices and T
 * triangles: positions, per-triangle component ids and the loops (at most V boundary
 * vertices, V / 3 loops). 0 if V < 3, T < 1, V or T above UST_MESH_DEVELOP_MAX, or on
 * overflow. Memory: 8 V (float build 4 V) + 4 T + 4 V + about 3 V bytes. */
UST_API size_t ust_develop_mesh_out_size(uint32_t vertex_count, uint32_t triangle_count);

/* Bytes of `scratch` that ust_develop_mesh needs at most (0 as above): 56 bytes per
 * triangle plus 172 per vertex in the double build, the holes' virtual fill counted at its
 * largest (every vertex on a hole's rim): about 142 bytes per triangle of a mesh with
 * T = 2 V. Used (high water, out + scratch) on a mesh without holes: about 97 bytes per
 * triangle. */
UST_API size_t ust_develop_mesh_scratch_size(uint32_t vertex_count, uint32_t triangle_count);

/* @@ UST_DEVELOP_MESH_P99_MAX: the largest p99 of |A2/A3 - 1| that ust_develop_mesh returns
 * as a blank; above it the minimisation stopped far from a blank (a start it could not
 * walk back from within its iterations) and the call fails with UST_ERANGE. */
#ifndef UST_DEVELOP_MESH_P99_MAX
#define UST_DEVELOP_MESH_P99_MAX UST_R(0.1)
#endif

/* @@ UST_MESH_DEVELOP_MAX: most vertices and most triangles of a mesh to develop (indices,
 * virtual hole fill and sizes stay far inside uint32_t and size_t). */
#ifndef UST_MESH_DEVELOP_MAX
#define UST_MESH_DEVELOP_MAX 0x10000000u
#endif

/* Develops mesh `mesh` (pos and tri; the other arrays are not used) onto the blank plane
 * perpendicular to o->direction, area-conserving and with least shear, and never folding.
 *
 * The method (src/develop_mesh.c): each component must be a disc, possibly with holes (a
 * sphere with k >= 1 boundary loops). Its longest boundary loop (in 3D) is its outline;
 * every other loop is a hole, filled virtually by a fan of triangles about a virtual
 * vertex, so the component becomes a disc. The start is the part's projection onto the
 * blank plane where that is a shallow one-to-one map (every triangle at most 60 degrees
 * to the plane and positive in it, the hole fans too, no two boundary edges crossing:
 * a flat or shallow part starts at or near its answer); otherwise the least squares
 * conformal map (two outline vertices pinned) if it is one-to-one by the same test;
 * otherwise Floater's barycentric embedding (positive mean-value weights, symmetrised)
 * with the outline on a circle by arc length: provably free of inverted triangles. Then
 * the energy of the robust grid method (MIPS shear plus an area penalty, develop_robust.c)
 * is minimised by inexact Newton steps (a positive semi-definite model of its Hessian,
 * block-Jacobi conjugate gradients) with a free outline, in two stages (area weight 1,
 * then 1000); the second ends when the energy stalls, at its step cap, or as soon as the
 * blank is accurate enough: p99 of |A2/A3 - 1| at most 0.1 % (the issue-15 target) and
 * the energy falling by less than 1 % per step. Every step is capped below the first root of any triangle's area along the
 * step (a quadratic in the step length) and accepted only if no triangle, real or virtual,
 * lost its orientation: the blank never folds, and holes stay holes (their fan stays
 * embedded). Each component is then scaled to its exact part area, mirrored to be seen
 * from the punch, turned to fit the part's projection (least squares) and laid next to the
 * previous one.
 *
 * Refused (UST_EDEGEN, the message names the component and what it is): a closed
 * component (no boundary: a sphere, a closed box) or one with handles (a torus, a tube
 * closed into a ring), for which no fold-free area-conserving blank exists; an edge of
 * three or more triangles, two triangles that disagree on orientation across an edge
 * (naming both), a vertex where two boundary loops or two components touch, a triangle
 * with a repeated vertex. Degenerate triangles (3D area below UST_DEVELOP_DEGEN_REL of the
 * mean: no orientation to keep) take no part in the energy, the orientation checks or the
 * figures, as in ust_develop.
 *
 * Returns UST_OK; UST_EINVAL if an argument is NULL, out == scratch, pos or tri is NULL,
 * V < 3 or T < 1 or either above UST_MESH_DEVELOP_MAX, a vertex index is out of range,
 * o->direction is zero or not finite; UST_EUNSUP for o->method UST_DEVELOP_THESIS (a grid
 * method: use ust_develop); UST_ERANGE if a coordinate is not finite, the minimisation
 * diverged or did not converge (p99 above UST_DEVELOP_MESH_P99_MAX); UST_EDEGEN as above
 * or if the mesh has no area; UST_ENOMEM if `out` or
 * `scratch` is smaller than its *_size(). On error *b is untouched, `out` as at entry;
 * `scratch` is always restored. `diag` (may be NULL) gets a message.
 * Memory: out <= ust_develop_mesh_out_size(V, T), scratch <= ust_develop_mesh_scratch_size.
 * Time: O(T^1.5) (a bounded number of Newton steps, each a conjugate-gradient solve of at
 * most 100 iterations, 100 sqrt(V / 20000) above 20000 vertices, at most 400); on the hood
 * about 15 microseconds per triangle at 3 k and 20 k triangles, 35 at 200 k.
 */
UST_API ust_status ust_develop_mesh(const ust_mesh *mesh, const ust_develop_opts *o,
                                    ust_mesh_blank *b, ust_arena *out, ust_arena *scratch,
                                    ust_diag *diag);

/* ---- Export ------------------------------------------------------------------------ */

/* Writes the blank as an SVG 1.1 document through `w`: the outline (closed path), the
 * mapped grid (every row and column polyline; only every k-th one, k chosen so that at most
 * 200 lines are drawn each way, for large grids) and the start points (circles), in
 * millimetres with y up (the SVG is flipped with a transform so that it shows the blank as
 * seen from the punch). Numbers carry 4 decimals.
 *
 * Returns UST_OK, UST_EINVAL if b or w is NULL or b has no positions, or the first error
 * `w` returned (the document is then incomplete). Memory: none (a 256-byte stack buffer).
 * Time: O(m n). */
UST_API ust_status ust_develop_write_svg(const ust_blank *b, ust_write_fn w, void *ctx);

/* Writes the outline as an AutoCAD R12 DXF (ASCII, AC1009): HEADER ($ACADVER, $EXTMIN,
 * $EXTMAX), TABLES (line type CONTINUOUS, layer BLANK) and in ENTITIES one closed 2D
 * POLYLINE (flag 70 = 1) of VERTEX entities ending with SEQEND, which blanking, laser and
 * nesting software read. Coordinates in millimetres (R12 has no unit field) with 6
 * decimals, lines ending in "\n".
 *
 * Returns UST_OK, UST_EINVAL if b or w is NULL or the outline has fewer than 3 points, or
 * the first error of `w`. Memory: none. Time: O(outline). */
UST_API ust_status ust_develop_write_dxf(const ust_blank *b, ust_write_fn w, void *ctx);

/* Writes one CSV row per grid vertex, header exactly `i,j,x,y` then rows `i,j,x,y` in
 * row-major order (i slowest), blank-plane millimetres with 6 decimals, lines ending in
 * "\n".
 *
 * Returns UST_OK, UST_EINVAL if b or w is NULL or b has no positions, or the first error
 * of `w`. Memory: none. Time: O(m n). */
UST_API ust_status ust_develop_write_csv(const ust_blank *b, ust_write_fn w, void *ctx);

/* Writers of a developed mesh (src/develop_mesh_write.c). Each writes every loop of b,
 * outlines (loop_hole 0, counter-clockwise) and holes (1, clockwise), as a closed
 * polyline through pos[loop_vertex[...]] (first point not repeated in the data, closed
 * by the format), in blank-plane millimetres. They return UST_OK; UST_EINVAL if b or w
 * is NULL, b has no positions or no loops, a loop has fewer than 3 points, a loop
 * vertex is out of range or a point not finite (nothing is written then); or the first
 * error of `w` (the file is then incomplete). Memory: none (a 256-byte stack buffer).
 * Time: O(loop points), the SVG O(triangles) too. */

/* DXF R12 (AC1009), as ust_develop_write_dxf but with two layers: OUTLINE (white) with one
 * closed POLYLINE per component's outline, HOLES (red) with one per hole, in loop order. */
UST_API ust_status ust_develop_mesh_write_dxf(const ust_mesh_blank *b, ust_write_fn w,
                                              void *ctx);

/* SVG 1.1 (millimetres, y up, as ust_develop_write_svg): the material as one even-odd
 * filled path of all loops (path id "blank": holes stay open), the triangles when `tri`
 * (3 vertex indices per triangle, b->triangle_count of them: the developed mesh's) is
 * not NULL and there are at most UST_DEVELOP_SVG_TRIANGLES_MAX (50000) of them, then
 * each loop stroked (path class "outline" or "hole"). 4 decimals. UST_EINVAL also for a
 * triangle index out of range. */
UST_API ust_status ust_develop_mesh_write_svg(const ust_mesh_blank *b, const uint32_t *tri,
                                              ust_write_fn w, void *ctx);

/* CSV: header exactly `loop,component,hole,k,vertex,x,y`, then one row per loop point:
 * loop index, its component, 1 for a hole (else 0), the point's index k along the loop,
 * its mesh vertex, x and y with 6 decimals; lines end in "\n". */
UST_API ust_status ust_develop_mesh_write_csv(const ust_mesh_blank *b, ust_write_fn w,
                                              void *ctx);

/* IGES 5.3 in millimetres: one closed degree-1 entity 126 curve per loop (z = 0, DE 2k + 1
 * for loop k, subscript k), label "OUTLINE" (red) or "HOLE" (green); `diag` (may be NULL)
 * names what is wrong. UST_ELIMIT if the blank is too large for one IGES file. */
UST_API ust_status ust_develop_mesh_write_iges(const ust_mesh_blank *b, ust_write_fn w,
                                               void *ctx, ust_diag *diag);

/* A static name of a case ("start", "seed", ..., "unmapped") for reports and JSON keys,
 * or "?" for a value outside the enumeration. */
UST_API const char *ust_develop_case_name(ust_develop_case c);

/* A static name of a method: "robust" or "thesis" ("?" otherwise). */
UST_API const char *ust_develop_method_name(ust_develop_method m);

#ifdef __cplusplus
}
#endif

#endif /* UST_DEVELOP_H */
