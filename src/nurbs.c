/* NURBS surfaces: span search, basis functions, validation, points, derivatives, normals.
 * SPDX-License-Identifier: MIT
 *
 * References: L. Piegl and W. Tiller, The NURBS Book, 2nd ed., Springer 1997:
 * A2.1 (FindSpan), A2.2 (BasisFuns), A2.3 (DersBasisFuns), A3.6 (SurfaceDerivsAlg1) and
 * A4.4 (RatSurfaceDerivs); thesis 3.2.1 (the surface S(u, v) = sum P_ij N_i,k(u) N_j,l(v)).
 * Written from the recurrences; no code taken from anywhere.
 *
 * Complexity: the span search is a binary search, O(log count). The basis functions of
 * degree p cost O(p^2) (the triangular Cox-de Boor table) and their derivatives up to
 * order d O((d+1) p^2). A point or its derivatives combine (p+1)(q+1) homogeneous control
 * points: O((d+1)^2 (p+1)(q+1)). Validation reads every knot, weight and control point
 * once: O(count_u count_v). Nothing allocates; the stack holds basis tables of at most
 * (UST_BSPLINE_DEG_MAX+1)^2 reals.
 */
#include "nurbs_internal.h"

/* ---- Basis functions ---------------------------------------------------------------- */

int ust_nurbs_find_span(int degree, int count, const ust_real *knots, ust_real t)
{
    int lo = degree, hi = count;
    UST_ASSERT(degree >= 0 && count > degree && knots != NULL);
    if (!(t < knots[count])) {
        /* The end of the valid range belongs to the last non-empty span. */
        int s = count - 1;
        while (s > degree && !(knots[s] < knots[count])) {
            s--;
        }
        return s;
    }
    if (!(t > knots[degree])) {
        t = knots[degree];
    }
    /* Invariant: knots[lo] <= t < knots[hi]. */
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (t < knots[mid]) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return lo;
}

void ust_nurbs_basis(int span, ust_real t, int degree, const ust_real *knots, ust_real *n)
{
    ust_real left[USTI_ORD_MAX], right[USTI_ORD_MAX];
    int j, r;
    UST_ASSERT(degree >= 0 && degree <= UST_BSPLINE_DEG_MAX);
    n[0] = UST_R(1.0);
    for (j = 1; j <= degree; j++) {
        ust_real saved = UST_R(0.0);
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        for (r = 0; r < j; r++) {
            ust_real temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
}

void ust_nurbs_basis_ders(int span, ust_real t, int degree, const ust_real *knots, int nd,
                          ust_real *ders)
{
    ust_real ndu[USTI_ORD_MAX][USTI_ORD_MAX];
    ust_real a[2][USTI_ORD_MAX];
    ust_real left[USTI_ORD_MAX], right[USTI_ORD_MAX];
    int p = degree, j, r, k, top;
    UST_ASSERT(p >= 0 && p <= UST_BSPLINE_DEG_MAX && nd >= 0 && nd <= UST_BSPLINE_DEG_MAX);
    /* As in A2.3: the upper triangle ndu[r][j] (r <= j) holds the basis functions of
     * degree j, the lower triangle ndu[j][r] (j > r) the knot differences. */
    ndu[0][0] = UST_R(1.0);
    for (j = 1; j <= p; j++) {
        ust_real saved = UST_R(0.0);
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        for (r = 0; r < j; r++) {
            ust_real temp;
            ndu[j][r] = right[r + 1] + left[j - r];
            temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for (j = 0; j <= p; j++) {
        ders[j] = ndu[j][p];
    }
    top = nd < p ? nd : p;
    for (r = 0; r <= p; r++) {
        int s1 = 0, s2 = 1;
        a[0][0] = UST_R(1.0);
        for (k = 1; k <= top; k++) {
            ust_real d = UST_R(0.0);
            int rk = r - k, pk = p - k, j1, j2, tmp;
            if (r >= k) {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            j1 = rk >= -1 ? 1 : -rk;
            j2 = (r - 1 <= pk) ? k - 1 : p - r;
            for (j = j1; j <= j2; j++) {
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
                d += a[s2][j] * ndu[rk + j][pk];
            }
            if (r <= pk) {
                a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                d += a[s2][k] * ndu[r][pk];
            }
            ders[k * (p + 1) + r] = d;
            tmp = s1;
            s1 = s2;
            s2 = tmp;
        }
    }
    /* Multiply by p! / (p-k)!. */
    {
        ust_real f = (ust_real)p;
        for (k = 1; k <= top; k++) {
            for (j = 0; j <= p; j++) {
                ders[k * (p + 1) + j] *= f;
            }
            f *= (ust_real)(p - k);
        }
    }
    for (k = top + 1; k <= nd; k++) {
        for (j = 0; j <= p; j++) {
            ders[k * (p + 1) + j] = UST_R(0.0);
        }
    }
}

/* ---- Validation --------------------------------------------------------------------- */

ust_status usti_nurbs_check_dims(const char *what, int degree, int count, ust_diag *diag)
{
    if (degree > UST_BSPLINE_DEG_MAX) {
        return ust_diag_set(diag, UST_ELIMIT,
                            "%s: degree %d exceeds UST_BSPLINE_DEG_MAX = %d", what, degree,
                            UST_BSPLINE_DEG_MAX);
    }
    if (degree < 1) {
        return ust_diag_set(diag, UST_EINVAL, "%s: degree %d, must be at least 1", what,
                            degree);
    }
    if (count < degree + 1) {
        return ust_diag_set(diag, UST_EINVAL,
                            "%s: %d control points, degree %d needs at least %d", what, count,
                            degree, degree + 1);
    }
    if (count > USTI_NURBS_COUNT_MAX) {
        return ust_diag_set(diag, UST_ELIMIT, "%s: %d control points, at most %d accepted",
                            what, count, USTI_NURBS_COUNT_MAX);
    }
    return UST_OK;
}

ust_status usti_nurbs_check_knots(const char *what, int degree, int count,
                                  const ust_real *knots, ust_diag *diag)
{
    int k, nk = count + degree + 1;
    if (knots == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "%s: missing (NULL)", what);
    }
    for (k = 0; k < nk; k++) {
        if (!usti_isfinite(knots[k])) {
            return ust_diag_set(diag, UST_EINVAL, "%s[%d] is not a finite number", what, k);
        }
        if (k > 0 && knots[k] < knots[k - 1]) {
            return ust_diag_set(diag, UST_EINVAL,
                                "%s[%d] = %g is less than %s[%d] = %g: the knot vector "
                                "decreases",
                                what, k, (double)knots[k], what, k - 1, (double)knots[k - 1]);
        }
    }
    if (!(knots[degree] < knots[count])) {
        return ust_diag_set(diag, UST_EINVAL,
                            "%s: empty valid range [%s[%d], %s[%d]] = [%g, %g]", what, what,
                            degree, what, count, (double)knots[degree], (double)knots[count]);
    }
    return UST_OK;
}

static ust_status check_range(const char *what, ust_real a, ust_real b, int degree,
                              int count, const ust_real *knots, ust_diag *diag)
{
    ust_real lo = knots[degree], hi = knots[count];
    ust_real slack = (hi - lo) * UST_EPS_REL;
    if (!usti_isfinite(a) || !usti_isfinite(b)) {
        return ust_diag_set(diag, UST_EINVAL, "%s parameter range is not finite", what);
    }
    if (!(a < b)) {
        return ust_diag_set(diag, UST_EINVAL, "%s parameter range [%g, %g] is empty", what,
                            (double)a, (double)b);
    }
    if (a < lo - slack || b > hi + slack) {
        return ust_diag_set(diag, UST_EINVAL,
                            "%s parameter range [%g, %g] is outside the valid knot range "
                            "[%g, %g]",
                            what, (double)a, (double)b, (double)lo, (double)hi);
    }
    return UST_OK;
}

ust_status ust_nurbs_validate(const ust_nurbs_surface *s, ust_diag *diag)
{
    ust_status st;
    size_t k, nc;
    if (s == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "surface: missing (NULL)");
    }
    if ((st = usti_nurbs_check_dims("surface u", s->degree_u, s->count_u, diag)) != UST_OK ||
        (st = usti_nurbs_check_dims("surface v", s->degree_v, s->count_v, diag)) != UST_OK) {
        return st;
    }
    nc = (size_t)s->count_u * (size_t)s->count_v;
    if (nc > (size_t)USTI_NURBS_COUNT_MAX * 4) {
        return ust_diag_set(diag, UST_ELIMIT, "surface: %d x %d control points is too many",
                            s->count_u, s->count_v);
    }
    if ((st = usti_nurbs_check_knots("knots_u", s->degree_u, s->count_u, s->knots_u,
                                     diag)) != UST_OK ||
        (st = usti_nurbs_check_knots("knots_v", s->degree_v, s->count_v, s->knots_v,
                                     diag)) != UST_OK) {
        return st;
    }
    if (s->ctrl == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "surface: control points missing (NULL)");
    }
    if (s->rational && s->weights == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "surface: rational but weights missing (NULL)");
    }
    for (k = 0; k < nc; k++) {
        ust_vec3 p = s->ctrl[k];
        if (!usti_isfinite(p.x) || !usti_isfinite(p.y) || !usti_isfinite(p.z)) {
            return ust_diag_set(diag, UST_EINVAL, "control point (%d, %d) is not finite",
                                (int)(k % (size_t)s->count_u), (int)(k / (size_t)s->count_u));
        }
        if (s->weights != NULL && !(s->weights[k] > 0 && usti_isfinite(s->weights[k]))) {
            return ust_diag_set(diag, UST_EINVAL,
                                "weight (%d, %d) = %g: weights must be positive and finite",
                                (int)(k % (size_t)s->count_u), (int)(k / (size_t)s->count_u),
                                (double)s->weights[k]);
        }
    }
    if ((st = check_range("u", s->u0, s->u1, s->degree_u, s->count_u, s->knots_u, diag)) !=
            UST_OK ||
        (st = check_range("v", s->v0, s->v1, s->degree_v, s->count_v, s->knots_v, diag)) !=
            UST_OK) {
        return st;
    }
    return UST_OK;
}

/* ---- Evaluation --------------------------------------------------------------------- */

bool usti_nurbs_param(int degree, int count, const ust_real *knots, ust_real t, ust_real *tc)
{
    ust_real lo = knots[degree], hi = knots[count];
    ust_real slack = (hi - lo) * UST_EPS_REL;
    if (!usti_isfinite(t) || t < lo - slack || t > hi + slack) {
        return false;
    }
    *tc = t < lo ? lo : (t > hi ? hi : t);
    return true;
}

typedef struct hvec {
    ust_real x, y, z, w;
} hvec;

void usti_nurbs_eval_clamped(const ust_nurbs_surface *s, ust_real u, ust_real v, int order,
                             ust_nurbs_derivs *d, int *span_u, int *span_v)
{
    const int p = s->degree_u, q = s->degree_v, cu = s->count_u;
    ust_real nu[3 * USTI_ORD_MAX], nv[3 * USTI_ORD_MAX];
    hvec A[3][3];
    int su, sv, a, b, k, l;
    const ust_real *wts = s->weights;
    UST_ASSERT(order >= 0 && order <= 2);
    su = ust_nurbs_find_span(p, cu, s->knots_u, u);
    sv = ust_nurbs_find_span(q, s->count_v, s->knots_v, v);
    if (order == 0) {
        ust_nurbs_basis(su, u, p, s->knots_u, nu);
        ust_nurbs_basis(sv, v, q, s->knots_v, nv);
    } else {
        ust_nurbs_basis_ders(su, u, p, s->knots_u, order, nu);
        ust_nurbs_basis_ders(sv, v, q, s->knots_v, order, nv);
    }
    memset(A, 0, sizeof A);
    for (b = 0; b <= q; b++) {
        hvec T[3];
        memset(T, 0, sizeof T);
        for (a = 0; a <= p; a++) {
            size_t idx = (size_t)(su - p + a) + (size_t)(sv - q + b) * (size_t)cu;
            ust_vec3 P = s->ctrl[idx];
            ust_real w = wts != NULL ? wts[idx] : UST_R(1.0);
            hvec h;
            if (wts != NULL) {
                h.x = P.x * w;
                h.y = P.y * w;
                h.z = P.z * w;
            } else {
                h.x = P.x;
                h.y = P.y;
                h.z = P.z;
            }
            h.w = w;
            for (k = 0; k <= order; k++) {
                ust_real f = nu[k * (p + 1) + a];
                T[k].x += f * h.x;
                T[k].y += f * h.y;
                T[k].z += f * h.z;
                T[k].w += f * h.w;
            }
        }
        for (l = 0; l <= order; l++) {
            ust_real g = nv[l * (q + 1) + b];
            for (k = 0; k + l <= order; k++) {
                A[k][l].x += g * T[k].x;
                A[k][l].y += g * T[k].y;
                A[k][l].z += g * T[k].z;
                A[k][l].w += g * T[k].w;
            }
        }
    }
    /* Quotient rule (A4.4): S_kl = (A_kl - sum of binomial(k,i) binomial(l,j) w_ij
     * S_(k-i)(l-j) over (i,j) != (0,0)) / w_00, written out for k + l <= 2. */
    {
        ust_real iw = UST_R(1.0);
        ust_vec3 S00, S10, S01;
        memset(d, 0, sizeof *d);
        if (wts != NULL) {
            iw = UST_R(1.0) / A[0][0].w;
        }
        /* Polynomial (no weights): the basis sums to 1 and has no weight derivatives. */
        S00 = usti_v3(A[0][0].x * iw, A[0][0].y * iw, A[0][0].z * iw);
        d->p = S00;
        if (order >= 1) {
            S10 = usti_v3(A[1][0].x, A[1][0].y, A[1][0].z);
            S01 = usti_v3(A[0][1].x, A[0][1].y, A[0][1].z);
            if (wts != NULL) {
                S10 = usti_v3_scale(usti_v3_sub(S10, usti_v3_scale(S00, A[1][0].w)), iw);
                S01 = usti_v3_scale(usti_v3_sub(S01, usti_v3_scale(S00, A[0][1].w)), iw);
            }
            d->su = S10;
            d->sv = S01;
            if (order >= 2) {
                ust_vec3 S20 = usti_v3(A[2][0].x, A[2][0].y, A[2][0].z);
                ust_vec3 S11 = usti_v3(A[1][1].x, A[1][1].y, A[1][1].z);
                ust_vec3 S02 = usti_v3(A[0][2].x, A[0][2].y, A[0][2].z);
                if (wts != NULL) {
                    ust_real two = UST_R(2.0);
                    S20 = usti_v3_sub(S20, usti_v3_scale(S10, two * A[1][0].w));
                    S20 = usti_v3_scale(usti_v3_sub(S20, usti_v3_scale(S00, A[2][0].w)), iw);
                    S11 = usti_v3_sub(S11, usti_v3_scale(S01, A[1][0].w));
                    S11 = usti_v3_sub(S11, usti_v3_scale(S10, A[0][1].w));
                    S11 = usti_v3_scale(usti_v3_sub(S11, usti_v3_scale(S00, A[1][1].w)), iw);
                    S02 = usti_v3_sub(S02, usti_v3_scale(S01, two * A[0][1].w));
                    S02 = usti_v3_scale(usti_v3_sub(S02, usti_v3_scale(S00, A[0][2].w)), iw);
                }
                d->suu = S20;
                d->suv = S11;
                d->svv = S02;
            }
        }
    }
    if (span_u != NULL) {
        *span_u = su;
    }
    if (span_v != NULL) {
        *span_v = sv;
    }
}

ust_status ust_nurbs_point(const ust_nurbs_surface *s, ust_real u, ust_real v, ust_vec3 *p)
{
    ust_nurbs_derivs d;
    ust_real uc, vc;
    UST_ASSERT(s != NULL && p != NULL);
    if (!usti_nurbs_param(s->degree_u, s->count_u, s->knots_u, u, &uc) ||
        !usti_nurbs_param(s->degree_v, s->count_v, s->knots_v, v, &vc)) {
        return UST_EINVAL;
    }
    usti_nurbs_eval_clamped(s, uc, vc, 0, &d, NULL, NULL);
    *p = d.p;
    return UST_OK;
}

ust_status ust_nurbs_eval(const ust_nurbs_surface *s, ust_real u, ust_real v, int order,
                          ust_nurbs_derivs *d)
{
    ust_real uc, vc;
    UST_ASSERT(s != NULL && d != NULL);
    if (order < 0 || order > 2 ||
        !usti_nurbs_param(s->degree_u, s->count_u, s->knots_u, u, &uc) ||
        !usti_nurbs_param(s->degree_v, s->count_v, s->knots_v, v, &vc)) {
        return UST_EINVAL;
    }
    usti_nurbs_eval_clamped(s, uc, vc, order, d, NULL, NULL);
    return UST_OK;
}

static void points_bbox(const ust_vec3 *pts, size_t nc, ust_vec3 *lo, ust_vec3 *hi)
{
    size_t k;
    ust_vec3 a = pts[0], b = pts[0];
    for (k = 1; k < nc; k++) {
        ust_vec3 p = pts[k];
        a.x = usti_min(a.x, p.x);
        a.y = usti_min(a.y, p.y);
        a.z = usti_min(a.z, p.z);
        b.x = usti_max(b.x, p.x);
        b.y = usti_max(b.y, p.y);
        b.z = usti_max(b.z, p.z);
    }
    *lo = a;
    *hi = b;
}

bool ust_nurbs_weights_vary(const ust_real *w, size_t n)
{
    size_t k;
    if (w == NULL) {
        return false;
    }
    for (k = 1; k < n; k++) {
        if (w[k] != w[0]) {
            return true;
        }
    }
    return false;
}

void ust_nurbs_ctrl_bbox(const ust_nurbs_surface *s, ust_vec3 *lo, ust_vec3 *hi)
{
    points_bbox(s->ctrl, (size_t)s->count_u * (size_t)s->count_v, lo, hi);
}

void ust_nurbs_curve_ctrl_bbox(const ust_nurbs_curve *c, ust_vec3 *lo, ust_vec3 *hi)
{
    points_bbox(c->ctrl, (size_t)c->count, lo, hi);
}

/* ---- Normals ------------------------------------------------------------------------ */

void usti_nurbs_scales(const ust_nurbs_surface *s, int su, int sv, ust_real *lu, ust_real *lv,
                       ust_real *luv)
{
    const int p = s->degree_u, q = s->degree_v, cu = s->count_u;
    ust_vec3 a = s->ctrl[(size_t)(su - p) + (size_t)(sv - q) * (size_t)cu], b = a;
    ust_real diag, du, dv;
    int i, j;
    for (j = sv - q; j <= sv; j++) {
        for (i = su - p; i <= su; i++) {
            ust_vec3 c = s->ctrl[(size_t)i + (size_t)j * (size_t)cu];
            a.x = usti_min(a.x, c.x);
            a.y = usti_min(a.y, c.y);
            a.z = usti_min(a.z, c.z);
            b.x = usti_max(b.x, c.x);
            b.y = usti_max(b.y, c.y);
            b.z = usti_max(b.z, c.z);
        }
    }
    diag = usti_v3_len(usti_v3_sub(b, a));
    du = s->knots_u[su + 1] - s->knots_u[su];
    dv = s->knots_v[sv + 1] - s->knots_v[sv];
    *lu = diag / du;
    *lv = diag / dv;
    *luv = diag / (du * dv);
}

bool usti_nurbs_regular(ust_vec3 su, ust_vec3 sv, ust_real lu, ust_real lv)
{
    const ust_real e = UST_NURBS_EPS_NORMAL;
    ust_real a = usti_v3_dot(su, su), b = usti_v3_dot(sv, sv);
    ust_vec3 n = usti_v3_cross(su, sv);
    ust_real c = usti_v3_dot(n, n);
    /* Squared forms of |S_u| > e max(L_u, |S_v|), |S_v| > e max(L_v, |S_u|),
     * |S_u x S_v| > e |S_u| |S_v|. */
    return a > e * e * lu * lu && b > e * e * lv * lv && a > e * e * b && b > e * e * a &&
           c > e * e * a * b;
}

static ust_vec3 unit(ust_vec3 n)
{
    return usti_v3_scale(n, UST_R(1.0) / usti_v3_len(n));
}

/* +1 if t is nearer the low end of [lo, hi] (or in the middle), else -1: the direction
 * towards the inside of the domain. */
static ust_real inward(ust_real t, ust_real lo, ust_real hi)
{
    return (t - lo) <= (hi - t) ? UST_R(1.0) : UST_R(-1.0);
}

ust_status usti_nurbs_normal_clamped(const ust_nurbs_surface *s, ust_real u, ust_real v,
                                     int force, ust_vec3 *n)
{
    const ust_real e = UST_NURBS_EPS_NORMAL;
    static const ust_real steps[3] = {UST_R(1e-6), UST_R(1e-4), UST_R(1e-2)};
    ust_nurbs_derivs d;
    ust_real lu, lv, luv, du, dv, ulo, uhi, vlo, vhi;
    int su, sv, k;
    bool vanish_u, vanish_v;
    usti_nurbs_eval_clamped(s, u, v, 2, &d, &su, &sv);
    usti_nurbs_scales(s, su, sv, &lu, &lv, &luv);
    if (force == 0 && usti_nurbs_regular(d.su, d.sv, lu, lv)) {
        *n = unit(usti_v3_cross(d.su, d.sv));
        return UST_OK;
    }
    /* Degenerate: the limit from inside the domain (clamped to the knot range). */
    ulo = usti_max(s->u0, s->knots_u[s->degree_u]);
    uhi = usti_min(s->u1, s->knots_u[s->count_u]);
    vlo = usti_max(s->v0, s->knots_v[s->degree_v]);
    vhi = usti_min(s->v1, s->knots_v[s->count_v]);
    du = inward(u, ulo, uhi);
    dv = inward(v, vlo, vhi);
    {
        ust_real a = usti_v3_len(d.su), b = usti_v3_len(d.sv);
        vanish_u = (force & 2) != 0 || !(a > e * lu && a > e * b);
        vanish_v = (force & 1) != 0 || !(b > e * lv && b > e * a);
    }
    if (vanish_v != vanish_u) {
        /* One derivative vanishes: the first-order term of S_u x S_v approaching along
         * (du, dv) from inside, du N_u + dv N_v with N_u = d/du (S_u x S_v) = S_uu x S_v +
         * S_u x S_uv and N_v = S_uv x S_v + S_u x S_vv. At a pole (S_v = 0 along the whole
         * edge u = const) N_v vanishes and this is du S_u x S_uv; along an edge v = const
         * where S_v vanishes for every u (a doubled row of control points) N_u vanishes
         * and it is dv S_u x S_vv; similarly with u and v exchanged. */
        ust_vec3 nu = usti_v3_add(usti_v3_cross(d.suu, d.sv), usti_v3_cross(d.su, d.suv));
        ust_vec3 nv = usti_v3_add(usti_v3_cross(d.suv, d.sv), usti_v3_cross(d.su, d.svv));
        ust_vec3 m = usti_v3_add(usti_v3_scale(nu, du), usti_v3_scale(nv, dv));
        if (usti_v3_len(m) > e * (lu + lv) * luv) {
            *n = unit(m);
            return UST_OK;
        }
    }
    /* Second-order degeneracy (both derivatives vanish, or S_u parallel to S_v, or the
     * first-order term vanishes too): the normal at nearby parameters, diagonally inside. */
    for (k = 0; k < 3; k++) {
        ust_real uu = u + du * steps[k] * (uhi - ulo), vv = v + dv * steps[k] * (vhi - vlo);
        ust_nurbs_derivs d2;
        int su2, sv2;
        usti_nurbs_eval_clamped(s, uu, vv, 1, &d2, &su2, &sv2);
        usti_nurbs_scales(s, su2, sv2, &lu, &lv, &luv);
        if (usti_nurbs_regular(d2.su, d2.sv, lu, lv)) {
            *n = unit(usti_v3_cross(d2.su, d2.sv));
            return UST_OK;
        }
    }
    return UST_EDEGEN;
}

ust_status ust_nurbs_normal(const ust_nurbs_surface *s, ust_real u, ust_real v, ust_vec3 *n)
{
    ust_real uc, vc;
    UST_ASSERT(s != NULL && n != NULL);
    if (!usti_nurbs_param(s->degree_u, s->count_u, s->knots_u, u, &uc) ||
        !usti_nurbs_param(s->degree_v, s->count_v, s->knots_v, v, &vc)) {
        return UST_EINVAL;
    }
    return usti_nurbs_normal_clamped(s, uc, vc, 0, n);
}

/* ---- Curves ------------------------------------------------------------------------- */

ust_status ust_nurbs_curve_validate(const ust_nurbs_curve *c, ust_diag *diag)
{
    ust_status st;
    int k;
    if (c == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "curve: missing (NULL)");
    }
    if ((st = usti_nurbs_check_dims("curve", c->degree, c->count, diag)) != UST_OK ||
        (st = usti_nurbs_check_knots("curve knots", c->degree, c->count, c->knots, diag)) !=
            UST_OK) {
        return st;
    }
    if (c->ctrl == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "curve: control points missing (NULL)");
    }
    for (k = 0; k < c->count; k++) {
        ust_vec3 p = c->ctrl[k];
        if (!usti_isfinite(p.x) || !usti_isfinite(p.y) || !usti_isfinite(p.z)) {
            return ust_diag_set(diag, UST_EINVAL, "curve control point %d is not finite", k);
        }
        if (c->weights != NULL && !(c->weights[k] > 0 && usti_isfinite(c->weights[k]))) {
            return ust_diag_set(diag, UST_EINVAL,
                                "curve weight %d = %g: weights must be positive and finite", k,
                                (double)c->weights[k]);
        }
    }
    return check_range("curve t", c->t0, c->t1, c->degree, c->count, c->knots, diag);
}

ust_status ust_nurbs_curve_eval(const ust_nurbs_curve *c, ust_real t, int order,
                                ust_vec3 out[3])
{
    ust_real nd[3 * USTI_ORD_MAX], tc;
    hvec A[3];
    int p, span, a, k;
    UST_ASSERT(c != NULL && out != NULL);
    if (order < 0 || order > 2 || !usti_nurbs_param(c->degree, c->count, c->knots, t, &tc)) {
        return UST_EINVAL;
    }
    p = c->degree;
    span = ust_nurbs_find_span(p, c->count, c->knots, tc);
    if (order == 0) {
        ust_nurbs_basis(span, tc, p, c->knots, nd);
    } else {
        ust_nurbs_basis_ders(span, tc, p, c->knots, order, nd);
    }
    memset(A, 0, sizeof A);
    for (a = 0; a <= p; a++) {
        int idx = span - p + a;
        ust_vec3 P = c->ctrl[idx];
        ust_real w = c->weights != NULL ? c->weights[idx] : UST_R(1.0);
        for (k = 0; k <= order; k++) {
            ust_real f = nd[k * (p + 1) + a];
            ust_real fw = c->weights != NULL ? f * w : f;
            A[k].x += fw * P.x;
            A[k].y += fw * P.y;
            A[k].z += fw * P.z;
            A[k].w += fw;
        }
    }
    if (c->weights == NULL) {
        for (k = 0; k <= order; k++) {
            out[k] = usti_v3(A[k].x, A[k].y, A[k].z);
        }
        return UST_OK;
    }
    {
        /* Quotient rule: C = A/w, C' = (A' - w' C)/w, C'' = (A'' - 2 w' C' - w'' C)/w. */
        ust_real iw = UST_R(1.0) / A[0].w;
        ust_vec3 C0 = usti_v3(A[0].x * iw, A[0].y * iw, A[0].z * iw);
        out[0] = C0;
        if (order >= 1) {
            ust_vec3 C1 = usti_v3(A[1].x, A[1].y, A[1].z);
            C1 = usti_v3_scale(usti_v3_sub(C1, usti_v3_scale(C0, A[1].w)), iw);
            out[1] = C1;
            if (order >= 2) {
                ust_vec3 C2 = usti_v3(A[2].x, A[2].y, A[2].z);
                C2 = usti_v3_sub(C2, usti_v3_scale(C1, UST_R(2.0) * A[1].w));
                C2 = usti_v3_scale(usti_v3_sub(C2, usti_v3_scale(C0, A[2].w)), iw);
                out[2] = C2;
            }
        }
    }
    return UST_OK;
}
