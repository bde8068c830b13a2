/* B-spline and NURBS surfaces, hyperpatches, and the appendix A "C array" layout.
 * SPDX-License-Identifier: MIT
 *
 * What is here
 *   - the knot span search and the B-spline basis functions with their derivatives
 *     (The NURBS Book, Piegl & Tiller, algorithms A2.1-A2.3), for any degree up to
 *     UST_BSPLINE_DEG_MAX and any valid knot vector, clamped or not;
 *   - validation of a ust_nurbs_surface (what the IGES reader and every evaluator rely on);
 *   - rational surface point and partial derivatives to second order through homogeneous
 *     coordinates, and the unit normal, with its limit along collapsed edges (poles);
 *   - the true surface area by adaptive Gauss-Legendre quadrature per knot span;
 *   - trivariate tensor-product B-splines (hyperpatches, thesis 7.5.3): the forming
 *     hyperpatch of appendix B, the one whose w = 0 is the developed blank, and their
 *     isoparametric surfaces;
 *   - import and export of surfaces and hyperpatches in the flat "C array" of DT_NURBS
 *     (thesis appendix A).
 * Tessellation into a uniform grid is in ust_grid.h.
 *
 * Conventions
 *   - A surface must pass ust_nurbs_validate() before it is evaluated: the evaluators
 *     check their parameters (u, v finite and inside the valid knot range) but not the
 *     surface data, which would cost O(control points) per call.
 *   - The evaluator is rational exactly when `weights` is not NULL (IGES readers may
 *     hand over all-equal weights with rational = false: same surface, same results).
 *   - Nothing here allocates except the builders and importers, which take the caller's
 *     `out` arena, are transactional (on error nothing is written to the out-params and
 *     `out` is back at its entry mark) and have sizing functions.
 */
#ifndef UST_NURBS_H
#define UST_NURBS_H

#include "ust_base.h"
#include "ust_arena.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Types ------------------------------------------------------------------------ */

/* A tensor-product (rational) B-spline surface, as IGES entity 128 states it.
 *
 * Control point (i, j), i = 0..count_u-1 along u and j = 0..count_v-1 along v, is
 * ctrl[i + j * count_u] (u fastest, the order of IGES parameter data), with weight
 * weights[i + j * count_u] (NULL for a polynomial surface: all weights 1). Knot vectors
 * hold count_u + degree_u + 1 and count_v + degree_v + 1 non-decreasing values; they
 * need not be clamped. The evaluated domain is [u0, u1] x [v0, v1], inside the knots'
 * valid range [knots_u[degree_u], knots_u[count_u]]. Coordinates are millimetres.
 * The arrays are owned by whoever built the surface (usually an arena). */
typedef struct ust_nurbs_surface {
    int degree_u;
    int degree_v;
    int count_u;
    int count_v;
    const ust_real *knots_u;
    const ust_real *knots_v;
    const ust_real *weights;
    const ust_vec3 *ctrl;
    ust_real u0, u1, v0, v1;
    bool rational;   /* IGES PROP3 = 0: weights differ */
    bool closed_u;   /* IGES PROP1 */
    bool closed_v;   /* IGES PROP2 */
    bool periodic_u; /* IGES PROP4 */
    bool periodic_v; /* IGES PROP5 */
} ust_nurbs_surface;

/* A (rational) B-spline curve, format-blind: IGES entity 126 reads into it, and the
 * exact constructors of ust_nurbs_make.h build lines, arcs, conics and compositions as
 * one. Control point i is ctrl[i], weight weights[i] (NULL: all weights 1, polynomial);
 * knots holds count + degree + 1 non-decreasing values (clamped or not). The evaluated
 * range is [t0, t1], inside the valid knot range [knots[degree], knots[count]].
 * `rational` says what the source states (IGES PROP3 = 0) or that the weights differ;
 * the evaluator is rational exactly when `weights` is not NULL. `planar` and `normal`
 * (unit) are what the source says of the curve's plane (false and zero when unknown).
 * Coordinates are millimetres (or parameter-space units for a curve in a surface's
 * parameter space, z = 0). The arrays are owned by whoever built the curve. */
typedef struct ust_nurbs_curve {
    int degree;
    int count;
    const ust_real *knots;
    const ust_real *weights;
    const ust_vec3 *ctrl;
    ust_real t0, t1;
    ust_vec3 normal;
    bool planar, closed, rational, periodic;
} ust_nurbs_curve;

/* A point of a surface and its partial derivatives: p = S(u, v), su = dS/du,
 * sv = dS/dv, suu = d2S/du2, suv = d2S/dudv, svv = d2S/dv2. Entries above the order that
 * was asked for are zero. */
typedef struct ust_nurbs_derivs {
    ust_vec3 p;
    ust_vec3 su, sv;
    ust_vec3 suu, suv, svv;
} ust_nurbs_derivs;

/* A trivariate tensor-product (rational) B-spline, a "hyperpatch" (thesis 7.5.3):
 * S(u, v, w) = sum_ijr P_ijr N_i(u) N_j(v) N_r(w) (divided by the same sum of weights
 * when rational). Direction d = 0, 1, 2 is u, v, w. Control point (i, j, r) is
 * ctrl[i + count[0] * (j + count[1] * r)] (u fastest, then v, then w: the order of the
 * C array), its weight at the same index in `weights` (NULL: polynomial). knots[d]
 * holds count[d] + degree[d] + 1 non-decreasing values. The domain is
 * [lo[d], hi[d]] in each direction, inside the valid knot range. */
typedef struct ust_hyperpatch {
    int degree[3];
    int count[3];
    const ust_real *knots[3];
    const ust_real *weights;
    const ust_vec3 *ctrl;
    ust_real lo[3], hi[3];
    bool rational;
} ust_hyperpatch;

/* ---- Tolerances of this module ------------------------------------------------------ */

/* @@ UST_NURBS_EPS_NORMAL: relative size under which a first derivative counts as
 * vanished (|S_u| against the surface's natural derivative scale, bounding-box diagonal of
 * the control net over the parameter range) or S_u x S_v as degenerate (against
 * |S_u| |S_v|): the normal is then taken from the limit (ust_nurbs_normal). Far above
 * rounding noise (1e-16 resp. 1e-7 relative), far below any real parametrisation. */
#ifndef UST_NURBS_EPS_NORMAL
#ifdef UST_REAL_FLOAT
#define UST_NURBS_EPS_NORMAL 1e-4f
#else
#define UST_NURBS_EPS_NORMAL 1e-9
#endif
#endif

/* @@ UST_NURBS_AREA_REL: default relative accuracy of ust_nurbs_area (issue 4: 1e-10;
 * float cannot resolve that: 1e-5, a hundred times its epsilon). */
#ifndef UST_NURBS_AREA_REL
#ifdef UST_REAL_FLOAT
#define UST_NURBS_AREA_REL 1e-5f
#else
#define UST_NURBS_AREA_REL 1e-10
#endif
#endif

/* @@ UST_NURBS_AREA_DEPTH_MAX: most halvings (in u or v) of a knot-span cell by
 * ust_nurbs_area: 30 reaches cells of 2^-15 of a span in both directions. Bounds its stack
 * (depth + 2 cells of 48 bytes) and its time on non-smooth integrands. */
#ifndef UST_NURBS_AREA_DEPTH_MAX
#define UST_NURBS_AREA_DEPTH_MAX 30
#endif

/* ---- Basis functions (A2.1-A2.3) ---------------------------------------------------- */

/* Knot span search (A2.1, binary search). For a knot vector knots[0..count+degree] and t,
 * returns the span s, degree <= s <= count-1, with knots[s] <= t < knots[s+1] and
 * knots[s] < knots[s+1]; t at or beyond the end of the valid range knots[count] gives the
 * last non-empty span, t at or before knots[degree] the first. The knot vector must be
 * non-decreasing with knots[degree] < knots[count] (ust_nurbs_validate checks it).
 * Time O(log count); no memory. */
UST_API int ust_nurbs_find_span(int degree, int count, const ust_real *knots, ust_real t);

/* The degree+1 non-zero basis functions N_{span-degree..span, degree}(t) (A2.2, the
 * Cox-de Boor recursion in triangular form), stored in n[0..degree]. They are
 * non-negative and sum to 1 for t in the span. 1 <= degree <= UST_BSPLINE_DEG_MAX
 * (asserted). Time O(degree^2); stack O(UST_BSPLINE_DEG_MAX). */
UST_API void ust_nurbs_basis(int span, ust_real t, int degree, const ust_real *knots,
                             ust_real *n);

/* The basis functions and their derivatives up to order nd (A2.3):
 * ders[k * (degree+1) + j] = d^k/dt^k N_{span-degree+j, degree}(t), k = 0..nd, j =
 * 0..degree. Derivatives above the degree are zero. 0 <= nd <= UST_BSPLINE_DEG_MAX
 * (asserted). Time O((nd+1) degree^2); stack O(UST_BSPLINE_DEG_MAX^2). */
UST_API void ust_nurbs_basis_ders(int span, ust_real t, int degree, const ust_real *knots,
                                  int nd, ust_real *ders);

/* ---- Curves -------------------------------------------------------------------------- */

/* Checks that `c` is a curve the evaluator accepts, as ust_nurbs_validate checks a
 * surface: 1 <= degree <= UST_BSPLINE_DEG_MAX, count >= degree + 1, knots and control
 * points present and finite, knots non-decreasing with a non-empty valid range, weights
 * (when not NULL) finite and positive, t0 < t1 inside the valid knot range (up to
 * UST_EPS_REL of it). Returns UST_OK; UST_EINVAL with a message naming the array, index
 * and value; UST_ELIMIT for a degree above UST_BSPLINE_DEG_MAX. Time O(count); no
 * memory. */
UST_API ust_status ust_nurbs_curve_validate(const ust_nurbs_curve *c, ust_diag *diag);

/* The point C(t) and its derivatives of a validated curve: out[0] = C(t), out[1] = C'(t)
 * (order >= 1), out[2] = C''(t) (order 2); entries above `order` are not written. The
 * homogeneous derivatives come from ust_nurbs_basis_ders, then the quotient rule for a
 * rational curve (weights not NULL). t may be anywhere in the valid knot range, not only
 * [t0, t1]. Returns UST_OK; UST_EINVAL for order outside 0..2 or t non-finite or outside
 * the valid knot range (out untouched). Time O((order+1) degree^2); no memory. */
UST_API ust_status ust_nurbs_curve_eval(const ust_nurbs_curve *c, ust_real t, int order,
                                        ust_vec3 out[3]);

/* The axis-aligned bounding box of a curve's control points (which contains the curve,
 * as for surfaces). Time O(count); no memory. */
UST_API void ust_nurbs_curve_ctrl_bbox(const ust_nurbs_curve *c, ust_vec3 *lo, ust_vec3 *hi);

/* ---- Surfaces ------------------------------------------------------------------------ */

/* Checks that `s` is a surface the evaluators accept: 1 <= degrees <= UST_BSPLINE_DEG_MAX,
 * count >= degree + 1 in each direction (and small enough that every array size fits in
 * size_t and int), arrays present (weights when `rational`), knots finite and
 * non-decreasing with a non-empty valid range, weights finite and positive, control
 * points finite, u0 < u1 and v0 < v1 inside the valid knot ranges (values outside by at
 * most UST_EPS_REL of the range are accepted: evaluation clamps them to the range).
 * Returns UST_OK; UST_EINVAL with a message naming the array, index and values; UST_ELIMIT
 * when a degree exceeds UST_BSPLINE_DEG_MAX. Time O(counts); no memory. */
UST_API ust_status ust_nurbs_validate(const ust_nurbs_surface *s, ust_diag *diag);

/* The point S(u, v) (A2.2 in each direction, homogeneous sum, one division).
 * (u, v) may be anywhere in the valid knot ranges, not only [u0,u1] x [v0,v1].
 * Returns UST_OK; UST_EINVAL for non-finite or out-of-range parameters (p untouched).
 * Time O((degree_u+1)(degree_v+1)); no memory. */
UST_API ust_status ust_nurbs_point(const ust_nurbs_surface *s, ust_real u, ust_real v,
                                   ust_vec3 *p);

/* The point and its partial derivatives up to `order` (0, 1 or 2) at (u, v): the
 * homogeneous derivatives from A2.3 in each direction, then the quotient rule (A4.4) for
 * rational surfaces. Returns UST_OK; UST_EINVAL for order outside 0..2 or bad parameters
 * (d untouched). Time O((order+1)^2 (degree_u+1)(degree_v+1)); no memory. */
UST_API ust_status ust_nurbs_eval(const ust_nurbs_surface *s, ust_real u, ust_real v,
                                  int order, ust_nurbs_derivs *d);

/* The unit normal at (u, v), in the direction of S_u x S_v.
 * Where the surface degenerates (a first derivative vanishes, as along a collapsed edge
 * or at a pole of a revolved patch, or S_u and S_v are parallel) it is the limit of the
 * normal as the parameter approaches (u, v): from the inside of [u0,u1] x [v0,v1] when
 * (u, v) is on its boundary, otherwise from the side of the domain's centre. The limit is
 * taken from the first-order expansion of S_u x S_v (e.g. S_u x S_uv where S_v vanishes),
 * and, if that vanishes too (both derivatives zero at a corner), from the normal at
 * nearby parameters 1e-6, 1e-4, 1e-2 of the range inside. The result is always finite and
 * of unit length. (An edge that collapses only to within a modelling tolerance is not
 * degenerate here; ust_grid_tessellate, which knows its weld tolerance, takes the limit
 * along such edges.) Returns UST_OK; UST_EINVAL for bad parameters; UST_EDEGEN when no
 * normal exists even nearby (the surface collapses to a curve or a point there); n is
 * untouched on error. Time O((degree_u+1)(degree_v+1)) (a few times that at
 * degenerate points); no memory. */
UST_API ust_status ust_nurbs_normal(const ust_nurbs_surface *s, ust_real u, ust_real v,
                                    ust_vec3 *n);

/* The axis-aligned bounding box of the control net. By the convex hull property (positive
 * weights) it contains the surface; it is exact where the extreme control points lie on
 * the surface (corners of clamped surfaces). Time O(count_u count_v); no memory. */
UST_API void ust_nurbs_ctrl_bbox(const ust_nurbs_surface *s, ust_vec3 *lo, ust_vec3 *hi);

/* True if the n weights w[0..n-1] are not all equal (w NULL: none, false). All-equal
 * weights cancel, so the spline they weigh is polynomial. Time O(n); no memory. */
UST_API bool ust_nurbs_weights_vary(const ust_real *w, size_t n);

/* The true area of S over [u0,u1] x [v0,v1]: the integral of |S_u x S_v|, by 8 x 8-point
 * Gauss-Legendre quadrature on each knot-span cell, each cell halved (in u or in v,
 * whichever changes the value more) until two halves agree with the whole within its
 * share of rel_tol * area (adaptive: smooth cells stop at once, only cells with steep or
 * non-smooth integrands refine). The cost grows on a fold (S_u x S_v changing sign: a
 * self-overlapping surface), whose kink is resolved to cells of width about rel_tol.
 * rel_tol <= 0 means UST_NURBS_AREA_REL; values below 64 epsilon are raised to it.
 * max_depth bounds the halvings of one cell (and so the time on non-smooth integrands);
 * <= 0 or above UST_NURBS_AREA_DEPTH_MAX means UST_NURBS_AREA_DEPTH_MAX. A cell at the
 * limit is kept with its error estimate; the result must still meet rel_tol overall.
 * Stores the area (mm^2) and, if err is not NULL, the sum of the local error estimates
 * (conservative: each is the change from the coarser to the kept, finer value).
 * Returns UST_OK; UST_EINVAL for an invalid surface (the validation message); UST_ERANGE
 * if the integrand is not finite; UST_ENOCONV if the summed estimates exceed rel_tol *
 * area (outputs untouched). Time O(cells x 384 evaluations of O(degree_v + 1)) for
 * smooth surfaces; stack O(UST_NURBS_AREA_DEPTH_MAX); no arena. */
UST_API ust_status ust_nurbs_area(const ust_nurbs_surface *s, ust_real rel_tol, int max_depth,
                                  ust_real *area, ust_real *err, ust_diag *diag);

/* @@ UST_NURBS_PROJECT_GRID: samples per direction of the coarse start search of
 * ust_nurbs_project (at most; fewer for surfaces with few knot spans). */
#ifndef UST_NURBS_PROJECT_GRID
#define UST_NURBS_PROJECT_GRID 24
#endif

/* Point inversion: the parameters (u, v) in [u0,u1] x [v0,v1] of the point of `s`
 * nearest to `p` (a local minimum of |S(u,v) - p| found by Newton's method on
 * (S - p).S_u = (S - p).S_v = 0, steps clamped to the domain and halved while they do not
 * reduce the distance; The NURBS Book 6.1). The start is `guess` when given (e.g. the
 * previous point of a curve being projected); when there is none, or Newton from it
 * ends farther than a coarse search finds, the start is the nearest of a grid of at most
 * UST_NURBS_PROJECT_GRID^2 samples (4 per knot span per direction), and the better of the
 * two results is kept. Stores the parameters and, if `dist` is not NULL, the distance
 * in mm. The surface must be valid (ust_nurbs_validate).
 * Returns UST_OK; UST_EINVAL for a non-finite point or guess; UST_ENOCONV if Newton did
 * not settle within 50 steps from either start (outputs then hold the best point found,
 * which is still a useful approximation). Time: O(grid + 50) evaluations; no memory. */
UST_API ust_status ust_nurbs_project(const ust_nurbs_surface *s, ust_vec3 p,
                                     const ust_vec2 *guess, ust_real *u, ust_real *v,
                                     ust_real *dist);

/* ---- Hyperpatches (thesis 7.5.3, appendix B) ---------------------------------------- */

/* Checks a hyperpatch as ust_nurbs_validate checks a surface (degrees, counts, arrays,
 * knots, weights, control points, lo < hi inside each valid knot range). Returns UST_OK,
 * UST_EINVAL or UST_ELIMIT with a message. Time O(control points); no memory. */
UST_API ust_status ust_hyperpatch_validate(const ust_hyperpatch *h, ust_diag *diag);

/* The point S(u, v, w) of a validated hyperpatch. Returns UST_OK or UST_EINVAL for
 * non-finite or out-of-range parameters (p untouched). Time O(product of (degree+1));
 * no memory. */
UST_API ust_status ust_hyperpatch_point(const ust_hyperpatch *h, ust_real u, ust_real v,
                                        ust_real w, ust_vec3 *p);

/* Bytes of `out` that ust_hyperpatch_forming needs for `s` (0 if s is invalid). */
UST_API size_t ust_hyperpatch_forming_out_size(const ust_nurbs_surface *s);

/* The forming hyperpatch of surface `s` (thesis appendix B): u and v as in `s` (same
 * degrees, knots and domain), w quadratic (order 3) on [0, 1] with no interior knots
 * (knots 0 0 0 1 1 1), so three layers of control points:
 *   r = 2: the surface's control points and weights: S(u, v, 1) = s(u, v);
 *   r = 0: the blank plane, z = box z minimum, spanned over the box's x-y rectangle by
 *          linear interpolation of its four corners at the Greville abscissae of the
 *          knots, weights 1. Because B-splines reproduce linear functions from Greville
 *          points, S(u, v, 0) is exactly (xlo + (xhi-xlo) a, ylo + (yhi-ylo) b, zlo)
 *          with a = (u-u0)/(u1-u0), b = (v-v0)/(v1-v0);
 *   r = 1: the homogeneous midpoint of the two, so that every point travels on a
 *          straight line: S(u, v, w) = ((1-w) H0 + w H2) projected, with H0 and H2
 *          the homogeneous points of the plane and the surface (the thesis's "linear
 *          curve in the w direction", held as a quadratic). The animation's timing
 *          (thesis: "a quadratic function is used to generate values of w") is the
 *          caller's choice of w.
 * `box` is {min, max} of the part, or NULL for the control net's box
 * (ust_nurbs_ctrl_bbox; pass the grid's box, ust_grid_bbox, for the tight one).
 * Rational if the weights of `s` differ. The result's arrays live in `out`.
 * Returns UST_OK; UST_EINVAL (invalid surface or box); UST_ENOMEM (transactional).
 * Memory: ust_hyperpatch_forming_out_size(s). Time O(count_u count_v). */
UST_API ust_status ust_hyperpatch_forming(const ust_nurbs_surface *s, const ust_vec3 *box,
                                          ust_hyperpatch *h, ust_arena *out,
                                          ust_diag *diag);

/* The hyperpatch whose w = 0 is the developed blank is built from a grid:
 * ust_hyperpatch_from_blank in ust_grid.h. */

/* Bytes of `out` that ust_hyperpatch_iso needs for direction `dir` of `h`. */
UST_API size_t ust_hyperpatch_iso_out_size(const ust_hyperpatch *h, int dir);

/* The isoparametric surface of a validated hyperpatch at parameter t of direction dir
 * (0 = u, 1 = v, 2 = w; for the forming hyperpatches, dir 2 and t = w give the partly
 * formed blank). The other two directions, in their order, become the surface's u and v
 * (degrees, knots and domain copied); its control points are the homogeneous
 * combinations sum_r N_r(t) H_ijr, so it is exact: s(a, b) = S at (a, b, t).
 * rational is set when the combined weights differ. The arrays live in `out`.
 * Returns UST_OK; UST_EINVAL (dir outside 0..2, t non-finite or outside the valid knot
 * range); UST_ENOMEM (transactional). Memory: ust_hyperpatch_iso_out_size(h, dir).
 * Time O(control points). */
UST_API ust_status ust_hyperpatch_iso(const ust_hyperpatch *h, int dir, ust_real t,
                                      ust_nurbs_surface *s, ust_arena *out,
                                      ust_diag *diag);

/* ---- The C array of DT_NURBS (thesis appendix A) ------------------------------------ */

/* Layout. DT_NURBS holds a spline in one array of doubles C(1..len); the thesis numbers
 * it from 1 (Fortran), this API from 0: c[k] is C(k+1). With n parametric variables
 * (2: surface, 3: hyperpatch) and m dependent variables:
 *   C(1)                   n
 *   C(2)                   m: 3 for x, y, z; -4 for a rational spline, whose four
 *                          dependent variables are w x, w y, w z, w (homogeneous
 *                          coordinates, the DT_NURBS convention for rational splines)
 *   C(3) .. C(n+2)         k_j, the order (degree + 1) in variable j
 *   C(n+3) .. C(2n+2)      N_j, the number of B-spline coefficients in variable j
 *   C(2n+3) .. C(3n+2)     jspan_j, the index of the last span located in variable j (a
 *                          search hint; exported as k_j, the first valid span, read and
 *                          ignored on import)
 *   C(p_j+1) .. C(p_{j+1}) the k_j + N_j knots of variable j, j = 1..n
 *   C(q_i+1) .. C(q_{i+1}) the coefficients of dependent variable i, i = 1..|m|: the
 *                          r = N_1 N_2 ... N_n values with the first index fastest, i.e.
 *                          our ctrl order (i + count_u * (j + count_v * r))
 * with p_1 = 3n+2, p_{j+1} = p_j + k_j + N_j, q_1 = p_{n+1}, q_{i+1} = q_i + r, and
 * len = q_{|m|+1}. (The thesis prints p_i = p_{i-1} + C(2+i) + C(n+2+i), which adds the
 * order and count of variable i instead of i-1; the layout above is the one DT_NURBS
 * and the thesis's own index table describe.) The integers are stored as doubles.
 * The array has no parameter range: import sets the domain to the valid knot range, and
 * export writes the knots whole (a surface trimmed to a smaller [u0,u1] loses the trim).
 * Export is exact; importing a polynomial array is exact, a rational one divides by w
 * (round trip within an ulp or two). */

/* Number of doubles in the C array of `s` (0 if s is invalid). */
UST_API size_t ust_nurbs_carray_len(const ust_nurbs_surface *s);

/* Writes the C array of the validated surface `s` into c[0..cap-1] and its length to
 * *len. Returns UST_OK; UST_EINVAL (invalid surface); UST_ENOMEM when cap is below
 * ust_nurbs_carray_len(s) (nothing written). Time O(control points); no arena. */
UST_API ust_status ust_nurbs_to_carray(const ust_nurbs_surface *s, double *c, size_t cap,
                                       size_t *len, ust_diag *diag);

/* Bytes of `out` ust_nurbs_from_carray needs for the array c[0..len-1] (0 if its header
 * is not that of a surface). */
UST_API size_t ust_nurbs_from_carray_out_size(const double *c, size_t len);

/* Reads a surface (n = 2, m = 3 or -4) from c[0..len-1] (len may exceed the array's own
 * length; the rest is ignored). Knots, weights and control points are copied into `out`;
 * u0..v1 are the valid knot ranges; the flags are false except `rational` (weights
 * differ). Returns UST_OK; UST_EINVAL with a message naming the C index (1-based, as the
 * thesis) for a wrong header, a non-integer count, a short array, a decreasing knot, a
 * non-positive weight, a non-finite number; UST_ELIMIT for an order above
 * UST_BSPLINE_DEG_MAX + 1; UST_EUNSUP for other n or m; UST_ENOMEM (transactional).
 * Memory: ust_nurbs_from_carray_out_size. Time O(len). */
UST_API ust_status ust_nurbs_from_carray(const double *c, size_t len, ust_nurbs_surface *s,
                                         ust_arena *out, ust_diag *diag);

/* As the four above, for hyperpatches (n = 3). */
UST_API size_t ust_hyperpatch_carray_len(const ust_hyperpatch *h);
UST_API ust_status ust_hyperpatch_to_carray(const ust_hyperpatch *h, double *c, size_t cap,
                                            size_t *len, ust_diag *diag);
UST_API size_t ust_hyperpatch_from_carray_out_size(const double *c, size_t len);
UST_API ust_status ust_hyperpatch_from_carray(const double *c, size_t len, ust_hyperpatch *h,
                                              ust_arena *out, ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_NURBS_H */
