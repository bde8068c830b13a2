/* Tests of the NURBS evaluator: basis functions, points, derivatives, normals, validation.
 * SPDX-License-Identifier: MIT
 * Every value is compared with the independent reference of tests/support/nurbs_ref.c
 * (Cox-de Boor recursion over every control point, in double) or with the analytic
 * surface it was built from.
 */
#include "support/nurbs_ref.h"

/* Tolerances, relative to the natural scale of the compared quantity (the largest norm of
 * that quantity over the samples): the issue asks 1e-12 in the double build, where the
 * measured worst case is 2e-15 (run with -v). The float build carries 24-bit mantissas
 * through sums of (p+1)(q+1) terms and the quotient rule: measured worst 1.1e-6, so
 * 1e-5 (USTT_TOL_REL) for every quantity. */
#ifdef UST_REAL_FLOAT
#define TOL_P 1e-5
#define TOL_D1 1e-5
#define TOL_D2 1e-5
#define TOL_N 1e-5
#else
#define TOL_P 1e-12
#define TOL_D1 1e-12
#define TOL_D2 1e-12
#define TOL_N 1e-12
#endif

static double vlen(ust_vec3 a)
{
    return ust_port_sqrt((double)a.x * (double)a.x + (double)a.y * (double)a.y +
                         (double)a.z * (double)a.z);
}

/* ---- Basis functions ------------------------------------------------------------------ */

void test_nurbs_basis_matches_recursion(ustt *t)
{
    /* Clamped with a triple interior knot, unclamped uniform, and non-uniform unclamped. */
    static const double kv[3][14] = {
        {0, 0, 0, 0, 0.3, 0.3, 0.3, 0.5, 0.9, 1, 1, 1, 1, 1},
        {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13},
        {-3, -2.5, -1, 0, 0.25, 2, 2, 3.5, 4, 6, 7, 7.5, 9, 10}};
    ust_real knots[14];
    int set, p;
    for (set = 0; set < 3; set++) {
        int k;
        for (k = 0; k < 14; k++) {
            knots[k] = (ust_real)kv[set][k];
        }
        for (p = 1; p <= 5; p++) {
            int count = 14 - p - 1, step;
            double hmin = 1e300;
            if (set == 0 && p != 3) {
                continue; /* the clamped vector is cubic */
            }
            for (k = 0; k < 13; k++) {
                double dk = (double)knots[k + 1] - (double)knots[k];
                if (dk > 0 && dk < hmin) {
                    hmin = dk;
                }
            }
            for (step = 0; step <= 40; step++) {
                double lo = (double)knots[p], hi = (double)knots[count];
                double tt = lo + (hi - lo) * step / 40.0;
                int span = ust_nurbs_find_span(p, count, knots, (ust_real)tt);
                ust_real ders[4 * USTT_DEG1];
                double sum = 0.0;
                int j, d;
                tt = (double)(ust_real)tt;
                CHECK(span >= p && span < count);
                CHECK(knots[span] <= (ust_real)tt && knots[span] < knots[span + 1]);
                CHECK((ust_real)tt < knots[span + 1] || span == count - 1 ||
                      knots[span + 1] == knots[count]);
                ust_nurbs_basis_ders(span, (ust_real)tt, p, knots, 3, ders);
                for (j = 0; j <= p; j++) {
                    sum += (double)ders[j];
                    CHECK(ders[j] >= 0);
                    for (d = 0; d <= 3; d++) {
                        double ref = ustt_ref_basis(knots, count, span - p + j, p, tt, d);
                        /* Derivative d scales like (p / smallest span)^d. */
                        double f = (double)p / hmin;
                        double scale = d == 0 ? 1.0 : (d == 1 ? f : (d == 2 ? f * f : f * f * f));
                        CHECK_NEAR(ders[d * (p + 1) + j], ref, TOL_D2 * scale);
                    }
                }
                CHECK_NEAR(sum, 1.0, TOL_P);
                {
                    ust_real n[USTT_DEG1];
                    ust_nurbs_basis(span, (ust_real)tt, p, knots, n);
                    for (j = 0; j <= p; j++) {
                        CHECK_NEAR(n[j], ders[j], TOL_P);
                    }
                }
            }
        }
    }
}

void test_nurbs_basis_ders_above_degree_are_zero(ustt *t)
{
    static const ust_real k[6] = {0, 0, 0, 1, 1, 1};
    ust_real d[4 * 3];
    int j;
    ust_nurbs_basis_ders(2, UST_R(0.3), 2, k, 3, d);
    for (j = 0; j < 3; j++) {
        CHECK(d[9 + j] == 0);
    }
    /* Bernstein quadratic: second derivatives 2, -4, 2. */
    CHECK_NEAR(d[6], 2.0, TOL_D1);
    CHECK_NEAR(d[7], -4.0, TOL_D1);
    CHECK_NEAR(d[8], 2.0, TOL_D1);
}

void test_nurbs_find_span_edges(ustt *t)
{
    /* count 6, degree 2: valid range [k2, k6] = [0, 4]; knot 2 has multiplicity 2. */
    static const ust_real k[9] = {0, 0, 0, 1, 2, 2, 4, 4, 4};
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(0.0)) == 2);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(-1.0)) == 2);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(0.999)) == 2);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(1.0)) == 3);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(2.0)) == 5);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(3.9)) == 5);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(4.0)) == 5);
    CHECK(ust_nurbs_find_span(2, 6, k, UST_R(9.0)) == 5);
}

/* ---- Points and derivatives against the reference ------------------------------------ */

/* Compares ust_nurbs_eval with the reference on an s x s sample grid of the domain (ends,
 * knots and interior points), each derivative against its largest norm. */
static int compare_with_ref(ustt *t, const ust_nurbs_surface *s, int samples)
{
    double scale[6] = {0, 0, 0, 0, 0, 0}, worst[6] = {0, 0, 0, 0, 0, 0};
    static const double tol[6] = {TOL_P, TOL_D1, TOL_D1, TOL_D2, TOL_D2, TOL_D2};
    int pass, a, b, k;
    for (pass = 0; pass < 2; pass++) {
        for (a = 0; a <= samples; a++) {
            for (b = 0; b <= samples; b++) {
                ust_real u = s->u0 + (s->u1 - s->u0) * ((ust_real)a / (ust_real)samples);
                ust_real v = s->v0 + (s->v1 - s->v0) * ((ust_real)b / (ust_real)samples);
                double ref[6][3];
                ust_nurbs_derivs d;
                ust_vec3 got[6], pt;
                if (a == samples) {
                    u = s->u1;
                }
                if (b == samples) {
                    v = s->v1;
                }
                ustt_ref_eval(s, (double)u, (double)v, ref);
                if (pass == 0) {
                    for (k = 0; k < 6; k++) {
                        double nrm = ustt_norm3(ref[k]);
                        scale[k] = nrm > scale[k] ? nrm : scale[k];
                    }
                    continue;
                }
                if (a == 0 && b == 0) {
                    /* A derivative that vanishes identically (S_uv of a cylinder) is
                     * compared with the scale of its order instead. */
                    double s1 = scale[1] > scale[2] ? scale[1] : scale[2];
                    double s2 = scale[3] > scale[4] ? scale[3] : scale[4];
                    s2 = s2 > scale[5] ? s2 : scale[5];
                    for (k = 1; k < 6; k++) {
                        double f = k < 3 ? s1 : s2;
                        scale[k] = scale[k] > f ? scale[k] : f;
                    }
                }
                if (ust_nurbs_eval(s, u, v, 2, &d) != UST_OK ||
                    ust_nurbs_point(s, u, v, &pt) != UST_OK) {
                    ustt_fail(t, __FILE__, __LINE__, "eval refused a domain point");
                    return 0;
                }
                got[0] = d.p;
                got[1] = d.su;
                got[2] = d.sv;
                got[3] = d.suu;
                got[4] = d.suv;
                got[5] = d.svv;
                for (k = 0; k < 6; k++) {
                    double err = ustt_dist3(ref[k], got[k]);
                    worst[k] = err / scale[k] > worst[k] ? err / scale[k] : worst[k];
                    if (!(err <= tol[k] * scale[k])) {
                        ustt_printf("derivative %d at (%.17g, %.17g): error %.3g, scale %.3g\n",
                                    k, (double)u, (double)v, err, scale[k]);
                        ustt_fail(t, __FILE__, __LINE__, "derivative differs from reference");
                        return 0;
                    }
                }
                if (!(ustt_dist3(ref[0], pt) <= TOL_P * scale[0])) {
                    ustt_fail(t, __FILE__, __LINE__, "point differs from reference");
                    return 0;
                }
            }
        }
    }
    if (ustt_verbose()) {
        ustt_printf("  worst relative errors: p %.2g, su %.2g, sv %.2g, suu %.2g, suv %.2g, "
                    "svv %.2g\n", worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]);
    }
    return 1;
}

void test_nurbs_derivs_match_reference_rational(ustt *t)
{
    ust_nurbs_surface s;
    CHECK_OK(ustt_surf_random(&t->out, 3, 3, 8, 7, 12345u, true, &s));
    CHECK_OK(ust_nurbs_validate(&s, NULL));
    CHECK(compare_with_ref(t, &s, 23));
    CHECK_OK(ustt_surf_random(&t->out, 2, 4, 5, 9, 777u, true, &s));
    CHECK(compare_with_ref(t, &s, 19));
    CHECK_OK(ustt_surf_random(&t->out, 1, 5, 4, 8, 99u, true, &s));
    CHECK(compare_with_ref(t, &s, 17));
}

void test_nurbs_derivs_match_reference_polynomial(ustt *t)
{
    ust_nurbs_surface s;
    CHECK_OK(ustt_surf_random(&t->out, 3, 2, 9, 6, 4242u, false, &s));
    CHECK(compare_with_ref(t, &s, 21));
    CHECK_OK(ustt_surf_random(&t->out, 5, 3, 6, 4, 31u, false, &s));
    CHECK(compare_with_ref(t, &s, 15));
}

void test_nurbs_unclamped_knots(ustt *t)
{
    ust_nurbs_surface s;
    ust_vec3 a, b;
    CHECK_OK(ustt_surf_periodic(&t->out, 10, &s));
    CHECK_OK(ust_nurbs_validate(&s, NULL));
    CHECK(compare_with_ref(t, &s, 20));
    /* Closed: the ends of the valid range meet for every v. */
    CHECK_OK(ust_nurbs_point(&s, s.u0, UST_R(0.3), &a));
    CHECK_OK(ust_nurbs_point(&s, s.u1, UST_R(0.3), &b));
    CHECK_NEAR(a.x, b.x, 1e-9 + TOL_P * 100);
    CHECK_NEAR(a.y, b.y, 1e-9 + TOL_P * 100);
    CHECK_NEAR(a.z, b.z, 1e-9 + TOL_P * 100);
}

/* ---- Analytic surfaces ---------------------------------------------------------------- */

void test_nurbs_plane_is_exact(ustt *t)
{
    const double O[3] = USTT_PLANE_O, E1[3] = USTT_PLANE_E1, E2[3] = USTT_PLANE_E2;
    double nref[3], len;
    ust_nurbs_surface s;
    int a, b, k;
    CHECK_OK(ustt_surf_plane(&t->out, &s));
    nref[0] = E1[1] * E2[2] - E1[2] * E2[1];
    nref[1] = E1[2] * E2[0] - E1[0] * E2[2];
    nref[2] = E1[0] * E2[1] - E1[1] * E2[0];
    len = ustt_norm3(nref);
    for (k = 0; k < 3; k++) {
        nref[k] /= len;
    }
    for (a = 0; a <= 10; a++) {
        for (b = 0; b <= 10; b++) {
            double u = a / 10.0, v = b / 10.0, p[3];
            ust_nurbs_derivs d;
            ust_vec3 n;
            CHECK_OK(ust_nurbs_eval(&s, (ust_real)u, (ust_real)v, 2, &d));
            CHECK_OK(ust_nurbs_normal(&s, (ust_real)u, (ust_real)v, &n));
            u = (double)(ust_real)u;
            v = (double)(ust_real)v;
            for (k = 0; k < 3; k++) {
                p[k] = O[k] + u * E1[k] + v * E2[k];
            }
            CHECK(ustt_dist3(p, d.p) <= TOL_P * 200.0);
            CHECK(ustt_dist3(E1, d.su) <= TOL_D1 * 200.0);
            CHECK(ustt_dist3(E2, d.sv) <= TOL_D1 * 200.0);
            CHECK(vlen(d.suu) + vlen(d.suv) + vlen(d.svv) <= TOL_D2 * 2e3);
            CHECK(ustt_dist3(nref, n) <= TOL_N);
        }
    }
}

void test_nurbs_cylinder_is_exact(ustt *t)
{
    const double r = 50.0, h = 120.0;
    ust_nurbs_surface s;
    int a, b;
    CHECK_OK(ustt_surf_cylinder(&t->out, r, h, &s));
    CHECK_OK(ust_nurbs_validate(&s, NULL));
    CHECK(compare_with_ref(t, &s, 16));
    for (a = 0; a <= 32; a++) {
        for (b = 0; b <= 4; b++) {
            ust_real u = (ust_real)a / UST_R(32.0), v = (ust_real)b / UST_R(4.0);
            ust_nurbs_derivs d;
            ust_vec3 n;
            double rho, radial[3];
            CHECK_OK(ust_nurbs_eval(&s, u, v, 1, &d));
            CHECK_OK(ust_nurbs_normal(&s, u, v, &n));
            rho = ust_port_sqrt((double)d.p.x * (double)d.p.x + (double)d.p.y * (double)d.p.y);
            CHECK_REL(rho, r, TOL_P);
            CHECK_NEAR(d.p.z, h * (double)v, TOL_P * h);
            radial[0] = (double)d.p.x / rho;
            radial[1] = (double)d.p.y / rho;
            radial[2] = 0.0;
            CHECK(ustt_dist3(radial, n) <= TOL_N);
            /* S_u is tangent to the circle, S_v is the axis direction scaled by h. */
            CHECK_NEAR((double)d.su.x * radial[0] + (double)d.su.y * radial[1], 0.0,
                       TOL_D1 * 1e3);
            CHECK_NEAR(d.sv.z, h, TOL_D1 * h);
        }
    }
}

void test_nurbs_sphere_pole_normal_is_the_limit(ustt *t)
{
    const double r = 80.0;
    ust_nurbs_surface s;
    int b, a;
    CHECK_OK(ustt_surf_sphere_cap(&t->out, r, &s));
    CHECK_OK(ust_nurbs_validate(&s, NULL));
    CHECK(compare_with_ref(t, &s, 12));
    for (b = 0; b <= 16; b++) {
        ust_real v = (ust_real)b / UST_R(16.0);
        ust_nurbs_derivs d;
        ust_vec3 n;
        CHECK_OK(ust_nurbs_eval(&s, UST_R(0.0), v, 1, &d));
        /* At the pole S_v vanishes: S_u x S_v is zero there, */
        CHECK(vlen(d.sv) <= TOL_D1 * r);
        CHECK_OK(ust_nurbs_normal(&s, UST_R(0.0), v, &n));
        /* but the normal is the limit, the outward axis. */
        CHECK(ustt_finite3(n));
        CHECK_NEAR(n.x, 0.0, TOL_N);
        CHECK_NEAR(n.y, 0.0, TOL_N);
        CHECK_NEAR(n.z, 1.0, TOL_N);
        /* Elsewhere the normal is the radial direction S / r. */
        for (a = 1; a <= 8; a++) {
            ust_real u = (ust_real)a / UST_R(8.0);
            CHECK_OK(ust_nurbs_eval(&s, u, v, 0, &d));
            CHECK_OK(ust_nurbs_normal(&s, u, v, &n));
            CHECK_NEAR(n.x, (double)d.p.x / r, TOL_N);
            CHECK_NEAR(n.y, (double)d.p.y / r, TOL_N);
            CHECK_NEAR(n.z, (double)d.p.z / r, TOL_N);
        }
    }
    /* Both poles of the whole sphere. */
    CHECK_OK(ustt_surf_sphere(&t->out, r, &s));
    for (b = 0; b <= 8; b++) {
        ust_real v = (ust_real)b / UST_R(8.0);
        ust_vec3 n;
        CHECK_OK(ust_nurbs_normal(&s, UST_R(0.0), v, &n));
        CHECK_NEAR(n.z, 1.0, TOL_N);
        CHECK_OK(ust_nurbs_normal(&s, UST_R(1.0), v, &n));
        CHECK_NEAR(n.x, 0.0, TOL_N);
        CHECK_NEAR(n.y, 0.0, TOL_N);
        CHECK_NEAR(n.z, -1.0, TOL_N);
    }
}

/* A bilinear patch with one corner pulled onto its neighbours so that both first
 * derivatives vanish there: the normal comes from nearby parameters. */
void test_nurbs_normal_at_doubly_degenerate_corner(ustt *t)
{
    static const ust_real k[6] = {0, 0, 0, 1, 1, 1};
    ust_vec3 c[9];
    ust_nurbs_surface s;
    ust_vec3 n;
    int i, j;
    for (j = 0; j < 3; j++) {
        for (i = 0; i < 3; i++) {
            c[i + 3 * j].x = (ust_real)(10 * i);
            c[i + 3 * j].y = (ust_real)(10 * j);
            c[i + 3 * j].z = UST_R(0.0);
        }
    }
    /* Corner (0,0) and its two neighbours coincide: S_u = S_v = 0 at (0, 0). */
    c[1] = c[0];
    c[3] = c[0];
    memset(&s, 0, sizeof s);
    s.degree_u = s.degree_v = 2;
    s.count_u = s.count_v = 3;
    s.knots_u = s.knots_v = k;
    s.ctrl = c;
    s.u1 = s.v1 = UST_R(1.0);
    CHECK_OK(ust_nurbs_validate(&s, NULL));
    CHECK_OK(ust_nurbs_normal(&s, UST_R(0.0), UST_R(0.0), &n));
    CHECK_NEAR(n.x, 0.0, TOL_N);
    CHECK_NEAR(n.y, 0.0, TOL_N);
    CHECK_NEAR(n.z, 1.0, TOL_N);
}

void test_nurbs_normal_degenerate_surface_is_edegen(ustt *t)
{
    static const ust_real k[4] = {0, 0, 1, 1};
    ust_vec3 c[4], n0 = {7, 7, 7}, n = n0;
    ust_nurbs_surface s;
    int i;
    /* All four control points on a line: the surface is a curve, no normal anywhere. */
    for (i = 0; i < 4; i++) {
        c[i].x = (ust_real)(i % 2) * UST_R(10.0) + (ust_real)(i / 2);
        c[i].y = c[i].x;
        c[i].z = c[i].x;
    }
    memset(&s, 0, sizeof s);
    s.degree_u = s.degree_v = 1;
    s.count_u = s.count_v = 2;
    s.knots_u = s.knots_v = k;
    s.ctrl = c;
    s.u1 = s.v1 = UST_R(1.0);
    CHECK_ST(ust_nurbs_normal(&s, UST_R(0.5), UST_R(0.5), &n), UST_EDEGEN);
    CHECK(n.x == n0.x && n.y == n0.y && n.z == n0.z);
}

/* ---- Parameters and validation --------------------------------------------------------- */

void test_nurbs_eval_rejects_bad_parameters(ustt *t)
{
    ust_nurbs_surface s;
    ust_nurbs_derivs d;
    ust_vec3 p;
    ust_real zero = UST_R(0.0), nan = zero / zero;
    CHECK_OK(ustt_surf_plane(&t->out, &s));
    CHECK_ST(ust_nurbs_point(&s, nan, UST_R(0.5), &p), UST_EINVAL);
    CHECK_ST(ust_nurbs_point(&s, UST_R(0.5), UST_R(1.01), &p), UST_EINVAL);
    CHECK_ST(ust_nurbs_point(&s, UST_R(-0.01), UST_R(0.5), &p), UST_EINVAL);
    CHECK_ST(ust_nurbs_eval(&s, UST_R(0.5), UST_R(0.5), 3, &d), UST_EINVAL);
    CHECK_ST(ust_nurbs_eval(&s, UST_R(0.5), UST_R(0.5), -1, &d), UST_EINVAL);
    CHECK_ST(ust_nurbs_normal(&s, UST_R(2.0), UST_R(0.5), &p), UST_EINVAL);
    /* Just outside by rounding is accepted and clamped to the end. */
    CHECK_OK(ust_nurbs_point(&s, UST_R(1.0) + UST_R(1e-3) * UST_EPS_REL, UST_R(0.5), &p));
}

static int msg_has(const ust_diag *d, const char *what)
{
    return strstr(d->msg, what) != NULL;
}

void test_nurbs_validate_reports_each_defect(ustt *t)
{
    ust_nurbs_surface s, b;
    ust_diag d;
    ust_real ku[11], w[35];
    ust_vec3 c[35];
    ust_real zero = UST_R(0.0);
    CHECK_OK(ustt_surf_plane(&t->out, &s));
    CHECK_OK(ust_nurbs_validate(&s, &d));
    memcpy(ku, s.knots_u, sizeof ku);
    memcpy(c, s.ctrl, sizeof c);
    CHECK_ST(ust_nurbs_validate(NULL, &d), UST_EINVAL);

    b = s;
    b.degree_u = 0;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "degree 0"));
    b = s;
    b.degree_v = UST_BSPLINE_DEG_MAX + 1;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_ELIMIT);
    CHECK(msg_has(&d, "UST_BSPLINE_DEG_MAX"));
    b = s;
    b.count_u = 3;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "at least 4"));
    b = s;
    b.knots_v = NULL;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "knots_v"));

    b = s;
    ku[5] = UST_R(0.1); /* below knots_u[4] = 0.2 */
    b.knots_u = ku;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "knots_u[5]") && msg_has(&d, "decreases"));
    ku[5] = zero / zero;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "knots_u[5]") && msg_has(&d, "finite"));
    memcpy(ku, s.knots_u, sizeof ku);
    {
        int k;
        for (k = 0; k < 11; k++) {
            ku[k] = UST_R(0.0); /* empty valid range */
        }
    }
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "empty valid range"));

    b = s;
    c[12].y = UST_R(1.0) / zero;
    b.ctrl = c;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "control point (5, 1)"));
    memcpy(c, s.ctrl, sizeof c);

    b = s;
    b.rational = true;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "weights"));
    {
        int k;
        for (k = 0; k < 35; k++) {
            w[k] = UST_R(1.0);
        }
    }
    b.weights = w;
    CHECK_OK(ust_nurbs_validate(&b, &d));
    w[8] = UST_R(0.0);
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "weight (1, 1)") && msg_has(&d, "positive"));
    w[8] = UST_R(-2.0);
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);

    b = s;
    b.u0 = UST_R(0.7);
    b.u1 = UST_R(0.7);
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "empty"));
    b = s;
    b.v1 = UST_R(1.5);
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "outside the valid knot range"));
    b = s;
    b.u0 = zero / zero;
    CHECK_ST(ust_nurbs_validate(&b, &d), UST_EINVAL);
    CHECK(msg_has(&d, "not finite"));
}

void test_nurbs_ctrl_bbox_contains_surface(ustt *t)
{
    ust_nurbs_surface s;
    ust_vec3 lo, hi, p;
    int a, b;
    CHECK_OK(ustt_surf_random(&t->out, 3, 3, 6, 6, 5u, true, &s));
    ust_nurbs_ctrl_bbox(&s, &lo, &hi);
    for (a = 0; a <= 10; a++) {
        for (b = 0; b <= 10; b++) {
            CHECK_OK(ust_nurbs_point(&s, s.u0 + (s.u1 - s.u0) * (ust_real)a / UST_R(10.0),
                                     s.v0 + (s.v1 - s.v0) * (ust_real)b / UST_R(10.0), &p));
            CHECK(p.x >= lo.x && p.y >= lo.y && p.z >= lo.z);
            CHECK(p.x <= hi.x && p.y <= hi.y && p.z <= hi.z);
        }
    }
}

/* The one "is it rational" test of the core: NULL and all-equal weights are polynomial,
 * one differing weight anywhere (first, middle, last) is not. */
void test_nurbs_weights_vary(ustt *t)
{
    ust_real w[5] = {UST_R(2.0), UST_R(2.0), UST_R(2.0), UST_R(2.0), UST_R(2.0)};
    size_t k;
    CHECK(!ust_nurbs_weights_vary(NULL, 5));
    CHECK(!ust_nurbs_weights_vary(w, 5));
    CHECK(!ust_nurbs_weights_vary(w, 0));
    for (k = 0; k < 5; k++) {
        w[k] = UST_R(0.5);
        CHECK(ust_nurbs_weights_vary(w, 5));
        CHECK(!ust_nurbs_weights_vary(w + k, 1));
        w[k] = UST_R(2.0);
    }
}
