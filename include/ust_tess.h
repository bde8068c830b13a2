/* Tessellation of trimmed faces, stitching of faces into one sheet, skins of sheet solids.
 * SPDX-License-Identifier: MIT
 *
 * A face (ust_face.h: a surface and its trim loops in (u, v)) becomes a triangle mesh
 * (ust_mesh.h) in three steps:
 *   1. an arc-length map of the parameter domain: (u, v) -> (x, y) with x the arc length
 *      along the u-isoline through (u, v) measured from its middle and y the mean arc
 *      length along v, sampled on a table of up to UST_TESS_SAMPLES_MAX samples per
 *      direction that includes every knot; distances in (x, y) are millimetres on the
 *      surface to first order, even where the parametric speed varies a thousandfold.
 *      The roles of u and v are exchanged when the speed along u varies less across v
 *      than the speed along v across u (a sphere whose meridian is u: its parallels
 *      shrink to the poles u = 0, 1); a row of the map along an isoline that is one point
 *      (a pole) is one point of the map, so the triangles fan around it as on the
 *      surface;
 *   2. points: the loops, each segment subdivided (in (u, v)) until its 3D chord is at most
 *      the spacing h and its sagitta within the chordal tolerance and the angle bound;
 *      interior points in rows of y spaced h, each row spaced h in x (so triangles are
 *      isotropic in 3D), kept where they lie inside the loops and at least 0.55 h from
 *      every loop segment; on a ruled face (UST_TESS_RULED_RATIO) the rows lie on the
 *      rulings through the loops' points instead, not staggered, so every triangle lies
 *      between two rulings (in one plane on a cylinder or cone: an exactly developable
 *      polyhedron), with no quality points and no 3D flips;
 *   3. a constrained Delaunay triangulation of those points in (x, y) with every loop
 *      segment as a constraint (Lawson's incremental flips, Sloan's constraint recovery):
 *      every topological decision (point location, crossings, convexity) uses the exact
 *      orientation predicate ust_orient2d; the empty-circle test is evaluated in double
 *      with a relative margin (an error there only leaves a valid, less Delaunay mesh);
 *      triangles inside the loops are those an odd number of constraints away from the
 *      outside; then refinement: a point is inserted at the centroid (in the map) of
 *      every triangle whose centroid is farther from its plane than the tolerance, and at
 *      the midpoint of every inner edge whose midpoint's surface point is farther than the
 *      tolerance from the planes of the edge's triangles (the offset across the surface:
 *      next to a pole the map is polar, and an offset along the surface is not chordal
 *      error), until none is; an edge whose midpoint is the opposite vertex of a sliver
 *      of the map is flipped instead. A required point that cannot be inserted leads to
 *      one full measuring pass, so the figures reported are of every triangle.
 * The spacing h is the smallest of `edge`, 0.8 sqrt(8 tolerance / k) and 0.8 angle / k,
 * k the curvature exceeded on at most UST_TESS_CURV_SHARE (5 %) of the surface's area
 * among the normal curvatures sampled on the map's table (area-weighted, quarter-octave
 * bins; a plane with no `edge` uses an eighth of its extent), but at least the extent
 * over UST_TESS_ROWS_MAX unless `edge` asks for less. Where the curvature is above k
 * (the tip of a cone, the end of a fillet) the chordal refinement adds the points, and
 * its budget includes the points the sampled curvatures ask for there; the angle bound
 * holds for the spacing, not inside those regions.
 *
 * Vertices carry the exact surface position, the exact unit normal (ust_nurbs_normal,
 * with its limit at poles; negated for a reversed face), the face id and (u, v).
 * Triangles are counter-clockwise about their normals. No triangle has zero 3D area except
 * where two of its vertices are one point of a collapsed edge (a pole).
 */
#ifndef UST_TESS_H
#define UST_TESS_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_nurbs.h"
#include "ust_face.h"
#include "ust_mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Limits and defaults -------------------------------------------------------------- */

/* @@ UST_TESS_TOL_DEFAULT: default chordal tolerance (mm), issue 14's --tolerance. */
#ifndef UST_TESS_TOL_DEFAULT
#define UST_TESS_TOL_DEFAULT 0.05
#endif

/* @@ UST_TESS_ANGLE_DEFAULT: default largest turn of the surface normal along one
 * triangle edge (degrees). The chordal tolerance alone leaves a relative area deficit of
 * about tolerance / (3 r) on a bend of radius r (0.8 % at r = 2 mm); 3 degrees bounds it
 * by (3 pi / 180)^2 / 24 = 1.1e-4 on a cylinder, whatever r. */
#ifndef UST_TESS_ANGLE_DEFAULT
#define UST_TESS_ANGLE_DEFAULT 3.0
#endif

/* @@ UST_TESS_SAMPLES_MAX: most samples per direction of the arc-length map's table. */
#ifndef UST_TESS_SAMPLES_MAX
#define UST_TESS_SAMPLES_MAX 65
#endif

/* @@ UST_TESS_ROWS_MAX: the interior spacing is at least the face's larger extent over
 * this (a curvature spike of the sampled table, as at a near-degenerate point, would
 * otherwise ask for millions of points; the chordal refinement covers the rest). */
#ifndef UST_TESS_ROWS_MAX
#define UST_TESS_ROWS_MAX 600
#endif

/* @@ UST_TESS_CURV_SHARE: the share of a face's area whose curvature may exceed the one
 * the interior spacing is made for (see the top of this header); there the refinement
 * adds points. */
#ifndef UST_TESS_CURV_SHARE
#define UST_TESS_CURV_SHARE UST_R(0.05)
#endif

/* @@ UST_TESS_RULED_RATIO: a face of degree 1 (one span) in one direction is tessellated
 * in rows along its rulings (through the loops' points, so that a cylinder or a cone
 * meshes as an exactly developable polyhedron) when the speed across the rulings varies
 * at most this much along each of them (more: a pole, as at a cone's tip). */
#ifndef UST_TESS_RULED_RATIO
#define UST_TESS_RULED_RATIO UST_R(2.0)
#endif

/* @@ UST_TESS_POINTS_MAX: most points of one face's triangulation. */
#ifndef UST_TESS_POINTS_MAX
#define UST_TESS_POINTS_MAX 16000000u
#endif

/* ---- Types ---------------------------------------------------------------------------- */

/* Options. Zero-filled is not the default: use ust_tess_opts_default. */
typedef struct ust_tess_opts {
    ust_real tolerance; /* chordal tolerance, mm; <= 0: UST_TESS_TOL_DEFAULT */
    ust_real edge;      /* target edge length, mm; 0: from the tolerance and angle */
    ust_real angle_deg; /* largest normal turn per edge, degrees; <= 0: no angle bound */
    ust_real weld;      /* stitching: loop points of different faces closer than this
                           are one vertex, mm; <= 0: the tolerance */
} ust_tess_opts;

/* Figures of a tessellation (and of a stitched mesh). */
typedef struct ust_tess_stats {
    uint32_t vertices;
    uint32_t triangles;
    double area_mm2;           /* sum of the 3D triangle areas (compensated) */
    double min_angle_deg;      /* smallest 3D triangle angle, triangles of zero area at
                                  poles excluded; 0 when there is none */
    double max_chord_error_mm; /* largest distance of the surface point at a triangle's
                                  centroid (in the map) from its plane, of an inner edge's
                                  midpoint from the planes of its triangles, and of a loop
                                  segment's midpoint from the segment */
    double spacing_mm;         /* the spacing h of the interior points (largest of the
                                  faces when stitched) */
    uint32_t refined;          /* points inserted by the chordal refinement */
} ust_tess_stats;

/* Sets `o` to the defaults: tolerance UST_TESS_TOL_DEFAULT, edge 0, angle
 * UST_TESS_ANGLE_DEFAULT, weld 0 (the tolerance). */
UST_API void ust_tess_opts_default(ust_tess_opts *o);

/* ---- One face ------------------------------------------------------------------------- */

/* Bytes of scratch ust_tess_face_size itself needs: the map's table. */
UST_API size_t ust_tess_size_scratch(void);

/* Sizes the tessellation of face `f` with options `o` (NULL: the defaults): runs the
 * map and the loop refinement (not the triangulation) and stores in *out_bytes and
 * *scratch_bytes upper bounds of what ust_tess_face needs in `out` and `scratch` (the
 * chordal refinement may insert up to half as many points again as the map and loops
 * give; more is UST_ELIMIT). Returns UST_OK; the errors of ust_tess_face for a face it
 * cannot tessellate; UST_ENOMEM if scratch has fewer than ust_tess_size_scratch() bytes.
 * `scratch` is restored. Time: O(samples^2 + loop points x depth) surface evaluations. */
UST_API ust_status ust_tess_face_size(const ust_face *f, const ust_tess_opts *o,
                                      size_t *out_bytes, size_t *scratch_bytes,
                                      ust_arena *scratch, ust_diag *diag);

/* Tessellates face `f` (see the top of this header) into `m`, every vertex and triangle
 * with face id `face_id`. pos, nrm, uv, vface, tri and tface are allocated in `out`, exactly
 * m->vertex_count and m->triangle_count long. `st` (may be NULL) receives the figures.
 * Returns UST_OK; UST_EINVAL (f->status not UST_OK (its reason is copied), an invalid
 * surface, no loops, a loop of fewer than 3 points, non-finite (u, v)); UST_EDEGEN (loops
 * that cross each other, a face with no triangle inside its loops, a surface with no normal
 * at a vertex); UST_ELIMIT (more than UST_TESS_POINTS_MAX points, or the refinement needs
 * more than its budget); UST_ENOCONV (the chordal error is not within the tolerance after
 * the refinement's passes); UST_ENOMEM. Transactional: on error *m and *st are untouched
 * and `out` is restored; `scratch` is always restored.
 * Memory: the bounds of ust_tess_face_size (about 60 bytes of out and 70 of scratch per
 * triangle). Time: O(points log points) expected (points inserted in rows, so the walks
 * are short), plus about 3 surface evaluations per triangle. */
UST_API ust_status ust_tess_face(const ust_face *f, uint32_t face_id, const ust_tess_opts *o,
                                 ust_mesh *m, ust_tess_stats *st, ust_arena *out,
                                 ust_arena *scratch, ust_diag *diag);

/* The area of mesh `m` (sum of its triangle areas, compensated), mm^2. Time O(triangles). */
UST_API double ust_tess_mesh_area(const ust_mesh *m);

/* ---- Many faces: one stitched sheet --------------------------------------------------- */

/* What stitching found. Gaps and components are of the welded mesh. */
typedef struct ust_stitch_report {
    uint32_t faces;              /* faces tessellated (usable ones) */
    uint32_t skipped;            /* unusable faces left out (status not UST_OK) */
    uint32_t welded;             /* loop vertices merged into another face's */
    uint32_t components;         /* edge-connected components */
    uint32_t boundary_loops;     /* closed chains of open edges (outline and holes) */
    uint32_t boundary_edges;     /* edges with one triangle */
    uint32_t nonmanifold_edges;  /* edges with more than two triangles */
    uint32_t gaps;               /* open edges within 20 weld tolerances (and half their
                                    length) of another face's open vertex: faces that
                                    should meet but are farther apart than the weld */
    double max_gap_mm;           /* the widest such gap (0 when none) */
    ust_tess_stats stats;        /* of the whole mesh (area, angles, chordal error) */
} ust_stitch_report;

/* Bytes of out and scratch ust_stitch_faces needs for faces[0..count-1] with options o:
 * the sum of ust_tess_face_size over the usable faces plus the merge (about 2 x the mesh
 * in scratch). Returns UST_OK or an error of ust_tess_face_size (for a usable face).
 * `scratch` is restored. */
UST_API ust_status ust_stitch_size(const ust_face *faces, uint32_t count,
                                   const ust_tess_opts *o, size_t *out_bytes,
                                   size_t *scratch_bytes, ust_arena *scratch, ust_diag *diag);

/* Tessellates every usable face of faces[0..count-1] (face id = its index) and welds them
 * into one mesh: loop vertices of different faces within o->weld (default: the tolerance)
 * become one vertex (the one of the lower face index keeps its face id and (u, v));
 * triangles made degenerate by the weld are dropped. Conformity comes from the loops:
 * faces whose shared boundaries are sampled at the same points (the same edge refined by
 * the same rule on both sides, as for straight shared edges) weld exactly; a boundary
 * sampled differently on its two sides stays open and is reported in `gaps`.
 * Unusable faces are counted in rep->skipped and left out. Returns UST_OK; UST_EINVAL
 * (no usable face); the errors of ust_tess_face (with the face's index); UST_ENOMEM.
 * Transactional: on error *m and *rep are untouched and `out` restored; `scratch` is
 * always restored. Memory: ust_stitch_size. Time: the tessellations plus O(V + T) for
 * the weld (a hash grid) and the topology. */
UST_API ust_status ust_stitch_faces(const ust_face *faces, uint32_t count,
                                    const ust_tess_opts *o, ust_mesh *m,
                                    ust_stitch_report *rep, ust_arena *out,
                                    ust_arena *scratch, ust_diag *diag);

/* ---- Skins of sheet solids ------------------------------------------------------------ */

/* Which part of a sheet solid goes on. */
typedef enum ust_skin_side {
    UST_SKIN_MID = 0, /* the neutral surface, k t from the inner side of every bend */
    UST_SKIN_OUTER,   /* the outer skin (the larger one: the outside of the bends) */
    UST_SKIN_INNER    /* the inner skin */
} ust_skin_side;

/* Role of a face in a sheet solid. */
#define UST_SKIN_ROLE_NONE 0u  /* unusable face, or not a sheet */
#define UST_SKIN_ROLE_OUTER 1u
#define UST_SKIN_ROLE_INNER 2u
#define UST_SKIN_ROLE_STRIP 3u /* edge strip of width t (outline, hole walls) */

typedef struct ust_skins_opts {
    ust_skin_side side;
    ust_real k_factor;  /* neutral surface at k t from the inner skin; <= 0 or >= 1: 0.5 */
    ust_real rel_tol;   /* a distance agrees with t within max(rel_tol t, 1e-3 mm);
                           <= 0: 0.02 */
} ust_skins_opts;

typedef struct ust_skins_report {
    bool sheet;                 /* the shell is a sheet of constant thickness */
    double thickness_mm;        /* t (the median of the exact skin-to-skin distances) */
    double thickness_spread_mm; /* largest |distance - t| over the samples that agree */
    uint32_t outer_faces, inner_faces, strip_faces;
    double outer_area_mm2, inner_area_mm2, strip_area_mm2; /* of the shell's mesh */
    double side_area_mm2;       /* of the mesh passed on */
    char reason[UST_DIAG_MSG_MAX]; /* why it is not a sheet ("" when it is) */
} ust_skins_report;

/* Sets `o` to the defaults: side mid, k 0.5, rel_tol 0.02. */
UST_API void ust_skins_opts_default(ust_skins_opts *o);

/* Recognises the closed shell `shell` (stitched from faces[0..count-1] by
 * ust_stitch_faces, with its report `srep`) as a sheet of thickness t: from up to 16
 * vertices of every face a ray along the inward normal finds the face opposite; the exact
 * distance to that face's surface (closest point by Newton's method from the hit) is
 * kept where the two normals are opposite. t is the median of those distances; a face is
 * a skin when most of its samples agree with t, a strip otherwise. Skin faces that share
 * vertices form the two skins (exactly two are required); the outer one is the larger.
 * A sheet is thin: the strips' area is below the skins' and t at most a tenth of the
 * square root of the inner skin's area.
 * role[0..count-1] (may be NULL) receives each face's UST_SKIN_ROLE_*. `side` gets the
 * chosen skin's triangles (vertices compacted; for mid, positions moved (1 - k) t along
 * the negated normals of the outer skin), allocated in `out`. For mid the offset is K t
 * from the inner side of every bend: (1 - k) t where the outer skin is the outside of a
 * bend, k t where it is the inside (bends turning both ways, as on a hat section); a
 * vertex of flat faces only takes the offsets of its face's nearest bend vertices,
 * interpolated by distance between the two kinds (so a flat between bends of both senses
 * tilts by (1 - 2k) t through the thickness).
 * Returns UST_OK for a sheet; UST_EDEGEN when the shell is not one (not closed, no
 * opposite faces, no constant distance, skins not in two groups: the reason is in
 * rep->reason and the diagnostic); UST_EINVAL (NULL arguments, a shell without normals
 * or face ids); UST_ENOMEM. On error *side is untouched and `out` restored; `scratch` is
 * always restored. Memory: out <= the shell's mesh; scratch O(faces + vertices +
 * triangles) (4 bytes per triangle: the triangles sorted by face).
 * Time: 16 rays per face, each against the faces' boxes and the triangles of the faces
 * whose box it crosses (O(samples x triangles) at worst); for mid with bends of both
 * senses, plus O(flat vertices x bend vertices of their face). */
UST_API ust_status ust_skins(const ust_face *faces, uint32_t count, const ust_mesh *shell,
                             const ust_stitch_report *srep, const ust_skins_opts *o,
                             uint8_t *role, ust_mesh *side, ust_skins_report *rep,
                             ust_arena *out, ust_arena *scratch, ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_TESS_H */
