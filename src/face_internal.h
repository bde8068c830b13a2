/* Internal declarations of the face module, shared with the face builders.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_FACE_INTERNAL_H
#define UST_FACE_INTERNAL_H

#include "ust_internal.h"
#include "ust_face.h"


/* A real function of one variable for the adaptive quadrature; returns UST_OK or an
 * error (which stops the integration). */
typedef ust_status (*usti_fn1)(void *ctx, ust_real t, ust_real *value);

/* Adaptive Gauss-Kronrod (7/15) integral of f over [a, b]: an interval is halved until
 * |K15 - G7| <= rel * |K15| + abs_floor, at most `depth` times; intervals at the depth
 * limit are kept and their |K15 - G7| added to *err. */
ust_status usti_gk15(usti_fn1 f, void *ctx, ust_real a, ust_real b, ust_real rel,
                     ust_real abs_floor, int depth, ust_real *result, ust_real *err);

/* The Green integrand: F(u, v) = integral of |S_u x S_v|(s, v) ds from uref to u, split
 * at the u knots crossed. */
typedef struct usti_green {
    const ust_nurbs_surface *s;
    ust_real uref;
    ust_real rel;
    ust_real err;   /* accumulated error estimates beyond the depth limit */
    ust_real scale; /* an area scale for absolute floors (set by the caller) */
    uint32_t evals; /* surface evaluations so far */
    uint32_t budget; /* most evaluations before UST_ENOCONV (0: USTI_GREEN_BUDGET) */
} usti_green;

/* Surface evaluations one face's area may take: bounds the time on hostile or folded
 * surfaces (about 200 ms on a desktop core). Real CAD faces need more than one might
 * think: with 500000, faces of four of the STEP files in ../shared (SolidWorks, Pro/E,
 * Fusion) ran out; with 2000000 none does. */
#define USTI_GREEN_BUDGET 2000000u

ust_status usti_green_F(usti_green *g, ust_real u, ust_real v, ust_real *F);

/* The integral of F dv along the straight (u, v) segment a -> b (0 when a.v == b.v). */
ust_status usti_green_segment(usti_green *g, ust_vec2 a, ust_vec2 b, ust_real *I);

/* Clamps (u, v) into the surface's valid knot ranges; returns true if it moved by more
 * than 1e-9 of the range. */
bool usti_face_clamp(const ust_nurbs_surface *s, ust_real *u, ust_real *v);

/* The signed area of a loop's closed polygon p[0..n-1] in parameter space: usti_poly_area
 * (src/geom.c). */
#define usti_face_loop_area(p, n) usti_poly_area((p), (n))

#endif /* UST_FACE_INTERNAL_H */
