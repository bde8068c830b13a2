/* Internals of the tessellation shared by tess.c, stitch.c and skins.c.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_TESS_INTERNAL_H
#define UST_TESS_INTERNAL_H

#include "ust_tess.h"
#include "ust_internal.h"

/* The arc-length map of a face's domain (see ust_tess.h). */
typedef struct usti_tess_map {
    uint32_t ku, kv;   /* samples along u, v */
    ust_real *us, *vs; /* sample parameters */
    ust_real *xt;      /* x at (us[i], vs[j]): xt[j * ku + i] */
    ust_real *yt;      /* y at vs[j] */
    ust_real h;        /* spacing of the interior points, mm */
    ust_real kmax;     /* largest sampled normal curvature, 1/mm */
    ust_real kref;     /* the curvature h is spaced for (UST_TESS_CURV_SHARE), 1/mm */
    uint32_t extra;    /* points the refinement is expected to add where the curvature
                          is above kref (part of the sizes and the budget) */
    ust_real tol;      /* chordal tolerance, mm */
    ust_real ang;      /* angle bound, radians (0: none) */
    bool swap;         /* the map's parameters (a, b) are (v, u): rows run along v (the
                          tables' "u" samples us are then v's); else (a, b) = (u, v) */
    bool ruled;        /* the a-isolines are straight (degree 1, one span: rulings of a
                          cylinder, cone or other ruled surface) and the speed along b
                          varies at most UST_TESS_RULED_RATIO along them (no pole): the
                          interior rows lie on rulings through the loops' points */
} usti_tess_map;

/* Loop points of a face, loop after loop: loop k is points start[k] .. start[k+1]-1
 * (closed, the last not repeated); uv in the face's domain, p = S(uv) (or the position
 * the stitcher chose for a shared point). */
typedef struct usti_tess_loops {
    uint32_t count;  /* loops */
    uint32_t *start; /* count + 1 */
    ust_vec2 *uv;
    ust_vec3 *p;
} usti_tess_loops;

/* Validates `f` and builds its map (tables in `a`). */
ust_status usti_tess_map_build(const ust_face *f, const ust_tess_opts *o, usti_tess_map *mp,
                               ust_arena *a, ust_diag *diag);

/* Bytes of `a` usti_tess_map_build needs at most. */
size_t usti_tess_map_size(void);

/* Point of the face at (u, v), the parameters clamped to its domain. */
ust_status usti_tess_point(const ust_face *f, ust_vec2 uv, ust_vec3 *p);

/* The face's loops, each segment subdivided to the map's spacing, tolerance and angle
 * (arrays in `a`, exactly sized; `extra` more points of room at the end of uv and p for
 * the stitcher's insertions, recorded as cap). Returns the total point count in *n. */
ust_status usti_tess_loops_refine(const ust_face *f, const usti_tess_map *mp,
                                  usti_tess_loops *lp, uint32_t extra, ust_arena *a,
                                  ust_diag *diag);

/* Upper bound of the interior points of the map (rows times row lengths; twice that on
 * a ruled face, whose rows on rulings may be closer). */
uint32_t usti_tess_interior_bound(const usti_tess_map *mp);

/* Tessellates with the given loops (used as they are). If loop_vertex is not NULL it
 * receives, for each loop point, the index of its mesh vertex. (The open sides of a mesh
 * are ust_mesh_topology_build's.) */
ust_status usti_tess_build(const ust_face *f, uint32_t face_id, const usti_tess_map *mp,
                           const usti_tess_loops *lp, ust_mesh *m, ust_tess_stats *st,
                           uint32_t *loop_vertex, ust_arena *out, ust_arena *scratch,
                           ust_diag *diag);

/* The parts of ust_tess_face_size: out, the map and loops (kept while the face is
 * built), and the build's own scratch. */
ust_status usti_tess_face_sizes(const ust_face *f, const ust_tess_opts *o, size_t *out_bytes,
                                size_t *keep_bytes, size_t *build_bytes, ust_arena *scratch,
                                ust_diag *diag);

/* Bytes of out and scratch usti_tess_build needs at most for np points in all. */
size_t usti_tess_build_out_size(uint32_t np);
size_t usti_tess_build_scratch_size(uint32_t np);

/* Union-find: usti_uf_find / usti_uf_union of ust_internal.h (stitch.c, skins.c). */

/* Area of triangle (a, b, c). */
static inline ust_real usti_tess_tri_area(ust_vec3 a, ust_vec3 b, ust_vec3 c)
{
    return UST_R(0.5) * usti_v3_len(usti_v3_cross(usti_v3_sub(b, a), usti_v3_sub(c, a)));
}

#endif /* UST_TESS_INTERNAL_H */
