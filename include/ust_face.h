/* Faces of a part: the format-blind model both CAD readers (IGES, STEP) fill.
 * SPDX-License-Identifier: MIT
 *
 * A face is a surface (as an exact NURBS wherever an exact rational form exists) and its
 * trim loops in that surface's parameter space, as closed polylines within a chordal
 * tolerance: the outer loop counter-clockwise, holes clockwise (u to the right, v up).
 * Everything downstream (tessellation, stitching, development) reads only this model, so
 * it never needs to know which file format a face came from.
 *
 * A face that cannot be used keeps its reason in `status` and `reason`; it never fails
 * the file.
 */
#ifndef UST_FACE_H
#define UST_FACE_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_nurbs.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a face's surface was in the file (its NURBS form is exact unless `offset`). */
typedef enum ust_face_kind {
    UST_FACE_NURBS = 0,  /* IGES 128, STEP B_SPLINE_SURFACE / BEZIER_SURFACE */
    UST_FACE_PLANE,      /* IGES 108, 190; STEP PLANE */
    UST_FACE_SPLINE,     /* IGES 114 parametric spline surface */
    UST_FACE_RULED,      /* IGES 118 */
    UST_FACE_REVOLUTION, /* IGES 120; STEP SURFACE_OF_REVOLUTION */
    UST_FACE_TABULATED,  /* IGES 122; STEP SURFACE_OF_LINEAR_EXTRUSION */
    UST_FACE_OFFSET,     /* IGES 140; STEP OFFSET_SURFACE (approximated) */
    UST_FACE_CYLINDER,   /* IGES 192; STEP CYLINDRICAL_SURFACE */
    UST_FACE_CONE,       /* IGES 194; STEP CONICAL_SURFACE */
    UST_FACE_SPHERE,     /* IGES 196; STEP SPHERICAL_SURFACE */
    UST_FACE_TORUS,      /* IGES 198; STEP TOROIDAL_SURFACE */
    UST_FACE_KIND_COUNT
} ust_face_kind;

/* Where a run of loop points came from: a B-rep edge shared with another face lets the
 * stitcher give both faces identical vertices. */
typedef struct ust_face_segment {
    uint32_t first;   /* index of its first point in the loop */
    uint32_t edge;    /* id of the edge in the file (IGES 504 list DE * 65536 + index,
                         STEP #id of the EDGE_CURVE), 0 when it has none */
    bool reversed;    /* the loop runs along the edge against the edge's direction */
} ust_face_segment;

/* One trim loop: `count` points in parameter space, closed (the last point is not
 * repeated). */
typedef struct ust_face_loop {
    uint32_t count;
    const ust_vec2 *uv;
    uint32_t segment_count;
    const ust_face_segment *segments; /* NULL when the loop has no edges (IGES 144) */
} ust_face_loop;

/* One face. */
typedef struct ust_face {
    uint32_t id;           /* IGES DE of the face entity (128/143/144/510) or STEP #id */
    uint32_t surface_id;   /* IGES DE or STEP #id of its surface */
    uint16_t entity_type;  /* IGES type of the face entity; 0 for STEP */
    ust_face_kind kind;
    ust_nurbs_surface surface;    /* valid when status == UST_OK */
    uint32_t loop_count;          /* outer loop first, then holes */
    const ust_face_loop *loops;
    bool outer_natural;           /* the outer loop is the surface's natural boundary */
    bool reversed;                /* the face's normal is opposite to S_u x S_v */
    uint32_t shell;               /* IGES DE of its 514 shell, STEP #id of its shell; 0 */
    double trimmed_area_mm2;      /* area inside the loops; < 0 when unusable */
    double max_projection_mm;     /* largest deviation of a projected model-space curve;
                                     < 0 when none was projected */
    ust_status status;            /* UST_OK, or why the face is unusable */
    char reason[UST_DIAG_MSG_MAX];
    /* Added by the IGES face builder (zero where a reader does not fill them): */
    uint32_t flags;               /* UST_FACE_* notes below: what was repaired */
    double max_gap_mm;            /* largest gap closed between loop pieces (model space) */
    double tolerance_mm;          /* the chordal tolerance the loops were made with */
} ust_face;

/* Notes in ust_face.flags: nothing of these makes a face unusable. */
#define UST_FACE_GAP_CLOSED 0x1u    /* a gap up to the tolerance was closed */
#define UST_FACE_REORIENTED 0x2u    /* a loop was reversed to be CCW (outer) / CW (hole) */
#define UST_FACE_PIECE_FLIPPED 0x4u /* a curve of a loop ran against its neighbours and
                                       was reversed to chain */
#define UST_FACE_OUTER_CHOSEN 0x8u  /* the file named no outer loop (510 OF = 0, 143): the
                                       loop enclosing the largest area was taken */
#define UST_FACE_PROJECTED 0x10u    /* some loop curve was projected from model space */
#define UST_FACE_CLAMPED 0x20u      /* parameter-space points slightly outside the
                                       surface's knot range were clamped into it */

/* ---- Format-blind checks and measures ----------------------------------------------- */

/* @@ UST_FACE_AREA_REL: relative accuracy of the trimmed area integrals. */
#ifndef UST_FACE_AREA_REL
#ifdef UST_REAL_FLOAT
#define UST_FACE_AREA_REL 1e-5
#else
#define UST_FACE_AREA_REL 1e-8
#endif
#endif

/* Orients and validates the loops of `f` in place (its loop point arrays must be
 * writable; the builder that made them owns them). Loop 0 is the outer loop: it is made
 * counter-clockwise, every other loop clockwise (a reversed loop sets
 * UST_FACE_REORIENTED; its segments are re-indexed and their `reversed` toggled). Then
 * checks: each loop has >= 3 distinct points and a non-zero area; no segment of any loop
 * crosses or touches a non-adjacent one (exact orientation predicates, ust_orient2d);
 * every hole lies inside the outer loop and outside the other holes.
 * Returns UST_OK; UST_EDEGEN (a degenerate loop), UST_EINVAL (crossing loops, a hole
 * outside the outer loop) with `why` naming the loops and the place. The points are
 * reversed even when a later check fails. Segment pairs are found through a uniform
 * grid of about n / 4 cells over the loops (each pair tested once, in the first cell
 * both cover; a segment covering more than 16 cells is tested against all).
 * Memory: scratch, about 40 bytes per loop point (up to 90 when segments span many
 * cells), restored; UST_ENOMEM when it lacks them (the 4 reals per loop of the nesting
 * test's bounding boxes are optional: without them the test takes the slow way).
 * Time: O(n + pairs sharing a cell + long segments x n) for n points: O(n) for loops of
 * even spacing, plus the nesting test: for each hole, a winding sum over the outer loop
 * and over each hole whose bounding box holds its first point.
 */
UST_API ust_status ust_face_loops_check(ust_face *f, ust_arena *scratch, ust_diag *why);

/* The area of the surface of `f` inside its loops taken as the polylines they are
 * (Green's theorem: the closed integral of F(u, v) dv with F(u, v) the integral of
 * |S_u x S_v|(s, v) ds from the surface's u0, adaptive Gauss-Kronrod in both; no
 * triangulation), outer loop CCW and holes CW as ust_face_loops_check leaves them.
 * rel_tol <= 0 means UST_FACE_AREA_REL. Returns UST_OK; UST_EINVAL (no loops, a point
 * outside the surface's knot range); UST_ERANGE (non-finite); UST_ENOCONV (the
 * integrals did not reach rel_tol). Memory: none. Time: O(points x 15 x 15 x the knot
 * spans in u crossed) surface evaluations. */
UST_API ust_status ust_face_area(const ust_face *f, ust_real rel_tol, double *area,
                                 ust_diag *diag);

/* Returns the name of `k` as the JSON key `kind` spells it: "nurbs", "plane", "spline",
 * "ruled", "revolution", "tabulated", "offset", "cylinder", "cone", "sphere", "torus";
 * "" for a value outside the enum. Time: O(1). */
UST_API const char *ust_face_kind_name(ust_face_kind k);

#ifdef __cplusplus
}
#endif

#endif /* UST_FACE_H */
