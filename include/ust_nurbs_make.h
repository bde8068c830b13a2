/* Exact NURBS constructors: lines, arcs, conics, polylines and compositions of curves;
 * planes, cylinders, cones, spheres, tori, surfaces of revolution, extrusions and ruled
 * surfaces, from plain geometric parameters. Format-blind: the IGES reader and the STEP
 * reader both build their analytic geometry with them.
 * SPDX-License-Identifier: MIT
 *
 * Exactness. Every constructor here is exact in real arithmetic (the result is the
 * analytic shape, not an approximation): circles and ellipses are rational quadratic
 * arcs of at most 90 degrees each (weights cos(phi/2)), parabolas polynomial quadratics,
 * hyperbolas rational quadratics (weights cosh(h)), revolved surfaces the tensor product
 * of their generatrix with such arcs (The NURBS Book, Piegl & Tiller, 2nd ed., 7.3-7.5,
 * 8.4-8.5). Rounding leaves points within a few ulps of the shape (tests: 1e-12 relative
 * in the double build).
 *
 * Parameters. A line or polyline runs over the parameters given. A circular or elliptic
 * arc from angle a0 to a1 is split into n = ust_nurbs_arc_pieces(a1 - a0) pieces of equal
 * sweep; its knots are the angles of the piece ends, so the NURBS parameter equals the
 * angle at those ends and inside a piece is the rational function of the angle that
 * ust_nurbs_arc_param gives (no rational curve is parametrised by the angle itself).
 * Surfaces say which direction is which; "angle" directions follow the same rule.
 *
 * Frames. A placement is an origin `o`, a unit axis `z` and a reference direction `x`
 * (unit, perpendicular to z: it is orthogonalised against z and normalised, and refused
 * when parallel to it); y = z x x completes the right-handed frame.
 *
 * Memory. The results' arrays come from `out` (transactional: on error nothing is
 * written to the out-params and `out` is back at its entry mark); `scratch`, where
 * taken, holds temporary copies and is restored. Sizes are those of the result: 4 reals
 * per control point plus the knots, and for compositions and ruled surfaces about twice
 * that in scratch. Errors: UST_EINVAL with a message for degenerate or non-finite input;
 * UST_ENOMEM.
 */
#ifndef UST_NURBS_MAKE_H
#define UST_NURBS_MAKE_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_nurbs.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Number of equal pieces of at most 90 degrees for an arc of sweep `sweep` radians
 * (1 for sweeps up to pi/2 (1 + 1e-9; 1e-6 in the float build), ...). Time: O(1). */
UST_API int ust_nurbs_arc_pieces(ust_real sweep);

/* The NURBS parameter of the point at angle `theta` of an arc built from a0 to a1 (any
 * of the constructors of this header); theta is clamped to [a0, a1]. Time: O(1). */
UST_API ust_real ust_nurbs_arc_param(ust_real a0, ust_real a1, ust_real theta);

/* The inverse of ust_nurbs_arc_param: the angle of the point at NURBS parameter t. */
UST_API ust_real ust_nurbs_arc_angle(ust_real a0, ust_real a1, ust_real t);

/* Parameter maps. Where a constructor's NURBS parameter is not the shape's own (the
 * angle of an arc, s of a hyperbola), it still agrees with it at the ends of the arc or
 * hyperbola (whose knots are those parameters), so a map from the shape's parameter x to
 * the NURBS parameter t is the identity but inside such pieces. */
#define UST_NURBS_PIECE_ARC 1       /* t = ust_nurbs_arc_param(n0, n1, y) */
#define UST_NURBS_PIECE_HYPERBOLA 2 /* t = ust_nurbs_hyperbola_param(n0, n1, y) */

/* One piece [n0, n1] of a map and its rule. */
typedef struct ust_nurbs_map_piece {
    ust_real n0, n1;
    int kind;
} ust_nurbs_map_piece;

/* A map of one direction: y = pre0 + pre1 x; y inside a piece (sorted, disjoint) is mapped
 * by the piece's rule, elsewhere kept; t = post0 + post1 y. The identity has pre1 = post1
 * = 1, pre0 = post0 = 0 and no pieces. */
typedef struct ust_nurbs_map {
    ust_real pre0, pre1, post0, post1;
    uint32_t count;
    const ust_nurbs_map_piece *pieces;
} ust_nurbs_map;

/* The NURBS parameter of natural parameter x under map m (NULL: the identity).
 * Time O(log count). */
UST_API ust_real ust_nurbs_map_apply(const ust_nurbs_map *m, ust_real x);

/* The NURBS parameter at s of a hyperbola built from s0 to s1 by ust_nurbs_make_hyperbola
 * (s clamped into [s0, s1]). Time O(1). */
UST_API ust_real ust_nurbs_hyperbola_param(ust_real s0, ust_real s1, ust_real s);

/* ---- Curves --------------------------------------------------------------------- */

/* The segment C(t) = a + (t - t0) / (t1 - t0) (b - a), t in [t0, t1] (t0 < t1), degree 1.
 * a = b is accepted (a point-like curve; its derivative is zero). */
UST_API ust_status ust_nurbs_make_line(ust_vec3 a, ust_vec3 b, ust_real t0, ust_real t1,
                                       ust_nurbs_curve *c, ust_arena *out, ust_diag *diag);

/* The degree-1 curve through p[0..n-1] (n >= 2) with parameter t[i] at p[i] (t NULL:
 * t[i] = i; otherwise strictly increasing). `closed` is set when p[n-1] = p[0]. */
UST_API ust_status ust_nurbs_make_polyline(const ust_vec3 *p, int n, const ust_real *t,
                                           ust_nurbs_curve *c, ust_arena *out,
                                           ust_diag *diag);

/* The elliptic arc C(theta) = o + rx cos(theta) x + ry sin(theta) y, theta from a0 to a1,
 * 0 < a1 - a0 <= 2 pi (1 + 1e-9), rx, ry > 0, in the plane of the placement (o, z, x);
 * y = z x x. A circle has rx = ry. Degree 2, rational, 2n + 1 control points for n =
 * ust_nurbs_arc_pieces(a1 - a0), knots at the angles (see the header comment); `closed`
 * for a full turn, `planar` with normal z. */
UST_API ust_status ust_nurbs_make_ellipse(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real rx,
                                          ust_real ry, ust_real a0, ust_real a1,
                                          ust_nurbs_curve *c, ust_arena *out,
                                          ust_diag *diag);

/* The circular arc of radius r: ust_nurbs_make_ellipse with rx = ry = r. */
UST_API ust_status ust_nurbs_make_arc(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r,
                                      ust_real a0, ust_real a1, ust_nurbs_curve *c,
                                      ust_arena *out, ust_diag *diag);

/* The parabola C(s) = o + s x + k s^2 y, s from s0 to s1 (s0 < s1): one polynomial
 * quadratic piece whose parameter is s itself. */
UST_API ust_status ust_nurbs_make_parabola(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real k,
                                           ust_real s0, ust_real s1, ust_nurbs_curve *c,
                                           ust_arena *out, ust_diag *diag);

/* The hyperbola branch C(s) = o + a cosh(s) x + b sinh(s) y, s from s0 to s1 (s0 < s1,
 * |s| <= 40), a, b > 0: rational quadratic pieces of at most 1 in s, knots at the piece
 * ends' s values. */
UST_API ust_status ust_nurbs_make_hyperbola(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real a,
                                            ust_real b, ust_real s0, ust_real s1,
                                            ust_nurbs_curve *c, ust_arena *out,
                                            ust_diag *diag);

/* One curve through parts[0..n-1] in order (n >= 1), each restricted to its [t0, t1]:
 * every part is split into its Bezier pieces, raised to the largest degree, and the
 * pieces are joined C0 (every interior knot of multiplicity = degree). Part k runs over
 * [T_k, T_k + (t1 - t0)] with T_0 = parts[0].t0 (the parameters continue as IGES 102
 * prescribes). A rational part is scaled so that the shared control points agree in
 * weight. Consecutive ends further apart than `gap_tol` (mm, > 0) are an error
 * (UST_EINVAL naming the part); closer ones are joined at their midpoint. *max_gap (may
 * be NULL) receives the largest end-to-start distance met. Memory: out, the result;
 * scratch, twice that. Time: O(total control points x degree^2). */
UST_API ust_status ust_nurbs_make_compose(const ust_nurbs_curve *parts, int n,
                                          ust_real gap_tol, ust_nurbs_curve *c,
                                          ust_real *max_gap, ust_arena *out,
                                          ust_arena *scratch, ust_diag *diag);

/* ---- Surfaces ------------------------------------------------------------------- */

/* The plane patch S(u, v) = o + u x + v y over [u0, u1] x [v0, v1] (bilinear, degree 1
 * x 1, four control points). */
UST_API ust_status ust_nurbs_make_plane(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real u0,
                                        ust_real u1, ust_real v0, ust_real v1,
                                        ust_nurbs_surface *s, ust_arena *out, ust_diag *diag);

/* The plane patch of the placement (o, z, x) that covers the orthogonal projection of the
 * axis-aligned box [lo, hi] onto the plane, grown by `margin` (>= 0, mm) on each side:
 * the u and v ranges are the extents of the box's eight corners in (x, y), so the patch
 * contains every point of the plane whose projection lies in the box. */
UST_API ust_status ust_nurbs_make_plane_cover(ust_vec3 o, ust_vec3 z, ust_vec3 x,
                                              ust_vec3 lo, ust_vec3 hi, ust_real margin,
                                              ust_nurbs_surface *s, ust_arena *out,
                                              ust_diag *diag);

/* The surface of revolution of the validated curve `gen` about the axis through o with
 * direction z (unit), from angle a0 to a1 (0 < a1 - a0 <= 2 pi (1 + 1e-9)), rotating
 * right-handed about z: S(u, v) = gen(u) rotated by v. u runs over gen's [t0, t1] with
 * gen's knots (unclamped and sub-ranges kept), v is an angle direction (see the header
 * comment). Points of gen on the axis give collapsed rows (poles). */
UST_API ust_status ust_nurbs_make_revolve(const ust_nurbs_curve *gen, ust_vec3 o, ust_vec3 z,
                                          ust_real a0, ust_real a1, ust_nurbs_surface *s,
                                          ust_arena *out, ust_diag *diag);

/* The extrusion S(u, v) = dir(u) + v d, v in [v0, v1] (v0 < v1), of the validated curve
 * `dir` along the vector d (non-zero): IGES 122 has v0 = 0, v1 = 1 and d the generatrix
 * end minus the directrix start. */
UST_API ust_status ust_nurbs_make_extrude(const ust_nurbs_curve *dir, ust_vec3 d, ust_real v0,
                                          ust_real v1, ust_nurbs_surface *s, ust_arena *out,
                                          ust_diag *diag);

/* The ruled surface between the validated curves c1 (v = 0) and c2 (v = 1): each curve is
 * restricted to its [t0, t1], mapped affinely onto u in [0, 1] (c2 reversed first when
 * `reverse`), raised to the larger degree and split at the union of both curves'
 * breakpoints, so that the rulings join the points of equal parameter fraction:
 * S(u, v) = (1 - v) c1(u) + v c2(u) for polynomial curves (for rational ones the ruling
 * through c1(u) and c2(u) is the same straight segment, with v running along it by the
 * two weights). That is IGES 118 form 1 (equal parametric); form 0 (equal arc length)
 * is the same where both curves' arc length is proportional to their parameter (lines,
 * and arcs of equal sweep), and is read so elsewhere too. Memory: out, the result;
 * scratch, about four times the curves. Time: O(control points x degree^2). */
UST_API ust_status ust_nurbs_make_ruled(const ust_nurbs_curve *c1, const ust_nurbs_curve *c2,
                                        bool reverse, ust_nurbs_surface *s, ust_arena *out,
                                        ust_arena *scratch, ust_diag *diag);

/* The cylinder S(u, v) = o + r (cos u x + sin u y) + v z, u from a0 to a1 (an angle
 * direction), v from v0 to v1 (linear). r > 0. */
UST_API ust_status ust_nurbs_make_cylinder(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r,
                                           ust_real a0, ust_real a1, ust_real v0,
                                           ust_real v1, ust_nurbs_surface *s, ust_arena *out,
                                           ust_diag *diag);

/* The cone S(u, v) = o + (r + v tan(half)) (cos u x + sin u y) + v z, u from a0 to a1 (an
 * angle direction), v from v0 to v1 (linear); r >= 0 is the radius at v = 0, `half` the
 * half-angle (radians, |half| < pi/2). The apex (radius 0) may lie inside [v0, v1]. */
UST_API ust_status ust_nurbs_make_cone(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r,
                                       ust_real half, ust_real a0, ust_real a1, ust_real v0,
                                       ust_real v1, ust_nurbs_surface *s, ust_arena *out,
                                       ust_diag *diag);

/* The sphere S(u, v) = o + r (cos v (cos u x + sin u y) + sin v z), u (longitude) from a0
 * to a1, v (latitude) from b0 to b1 inside [-pi/2, pi/2]; both angle directions. */
UST_API ust_status ust_nurbs_make_sphere(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real r,
                                         ust_real a0, ust_real a1, ust_real b0, ust_real b1,
                                         ust_nurbs_surface *s, ust_arena *out, ust_diag *diag);

/* The torus S(u, v) = o + (R + r cos v) (cos u x + sin u y) + r sin v z, u from a0 to a1
 * about the axis, v from b0 to b1 around the tube (both angle directions, sweeps up to a
 * full turn); R > 0 and r > 0 (R < r gives the self-intersecting spindle torus). */
UST_API ust_status ust_nurbs_make_torus(ust_vec3 o, ust_vec3 z, ust_vec3 x, ust_real R,
                                        ust_real r, ust_real a0, ust_real a1, ust_real b0,
                                        ust_real b1, ust_nurbs_surface *s, ust_arena *out,
                                        ust_diag *diag);

/* Deep copies of a curve or a surface into `out` (knots, weights, control points; the
 * other fields copied as they are), the control points multiplied by `scale` (1: the same
 * bits). Returns UST_OK or UST_ENOMEM (transactional). */
UST_API ust_status ust_nurbs_curve_copy(const ust_nurbs_curve *c, ust_real scale,
                                        ust_nurbs_curve *r, ust_arena *out, ust_diag *diag);
UST_API ust_status ust_nurbs_surface_copy(const ust_nurbs_surface *s, ust_real scale,
                                          ust_nurbs_surface *r, ust_arena *out,
                                          ust_diag *diag);

/* The offset surface S(u, v) + d N(u, v) of `base` (N the unit normal of ust_nurbs_normal,
 * along S_u x S_v, its limit at a degenerate point), approximated as a bilinear grid of
 * samples (degree 1 x 1, uniform knots over base's ranges): 17 x 17 samples first, each
 * direction's count doubled until the odd samples lie within `tol` (model units) of the
 * interpolation of the even ones (along u, along v, and bilinear at the cells' centres),
 * at most `grid_max` (>= 17) samples per direction. The
 * worst of those deviations of the accepted grid goes to *deviation (may be NULL).
 * Returns UST_OK; UST_EINVAL for bad parameters; UST_EDEGEN when base has no normal at a
 * sample (a singular normal: the offset is undefined there) or, with `refuse_folds`,
 * when the offset folds over (a grid cell turns against the orientation of the base's
 * cell: |d| beyond a radius of curvature, the offset intersects itself), the message
 * saying which; UST_ENOCONV when `tol` needs more than `grid_max` samples. On error
 * `res` is untouched and `out` restored.
 * Memory: out, grid_max^2 points + 2 (grid_max + 2) knots at most; scratch, the same
 * grid, restored. Time: O(samples) surface evaluations. */
UST_API ust_status ust_nurbs_make_offset(const ust_nurbs_surface *base, ust_real d,
                                         ust_real tol, int grid_max, bool refuse_folds,
                                         ust_nurbs_surface *res,
                                         ust_real *deviation, ust_arena *out,
                                         ust_arena *scratch, ust_diag *diag);

/* Exchanges the u and v directions of `s` (knots, ranges, flags; control points
 * transposed into new arrays from `out`), so S'(u, v) = S(v, u). */
UST_API ust_status ust_nurbs_swap_uv(const ust_nurbs_surface *s, ust_nurbs_surface *r,
                                     ust_arena *out, ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_NURBS_MAKE_H */
