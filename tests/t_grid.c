/* Tests of the grid tessellation: vertices and normals against the reference evaluator,
 * pole and seam flags, the triangulation convention, polyhedral area, errors, memory.
 * SPDX-License-Identifier: MIT
 */
#include "support/fault.h"
#include "support/nurbs_ref.h"

/* As in t_nurbs.c: 1e-12 relative (double; measured about 1e-15), 1e-5 (float). */
#ifdef UST_REAL_FLOAT
#define TOL 1e-5
#else
#define TOL 1e-12
#endif

static double bbox_diag(const ust_grid *g)
{
    ust_vec3 lo, hi;
    double d[3];
    ust_grid_bbox(g, &lo, &hi);
    d[0] = (double)hi.x - (double)lo.x;
    d[1] = (double)hi.y - (double)lo.y;
    d[2] = (double)hi.z - (double)lo.z;
    return ustt_norm3(d);
}

/* Every vertex and normal of g against the reference at the grid parameters. */
static int grid_matches_ref(ustt *t, const ust_nurbs_surface *s, const ust_grid *g)
{
    double scale = bbox_diag(g);
    uint32_t i, j;
    for (i = 0; i < g->m; i++) {
        for (j = 0; j < g->n; j++) {
            double u = (double)ust_grid_u(g, i), v = (double)ust_grid_v(g, j);
            double ref[6][3], n[3];
            size_t k = ust_grid_index(g, i, j);
            ustt_ref_eval(s, u, v, ref);
            if (!(ustt_dist3(ref[0], g->pos[k]) <= TOL * scale)) {
                ustt_printf("vertex (%u, %u): off by %.3g (scale %.3g)\n", (unsigned)i,
                            (unsigned)j, ustt_dist3(ref[0], g->pos[k]), scale);
                ustt_fail(t, __FILE__, __LINE__, "grid vertex differs from the reference");
                return 0;
            }
            if (g->nrm != NULL && ustt_ref_normal(s, u, v, n) &&
                !(ustt_dist3(n, g->nrm[k]) <= TOL)) {
                ustt_printf("normal (%u, %u): off by %.3g\n", (unsigned)i, (unsigned)j,
                            ustt_dist3(n, g->nrm[k]));
                ustt_fail(t, __FILE__, __LINE__, "grid normal differs from the reference");
                return 0;
            }
        }
    }
    return 1;
}

static ust_grid_opts with_normals(void)
{
    ust_grid_opts o;
    ust_grid_opts_default(&o);
    o.normals = true;
    return o;
}

void test_grid_matches_reference(ustt *t)
{
    static const int deg[5][2] = {{3, 3}, {2, 3}, {3, 1}, {1, 2}, {5, 4}};
    ust_grid_opts o = with_normals();
    int k;
    for (k = 0; k < 5; k++) {
        ust_nurbs_surface s;
        ust_grid g;
        bool rat = (k % 2) == 0;
        CHECK_OK(ustt_surf_random(&t->out, deg[k][0], deg[k][1], deg[k][0] + 4,
                                  deg[k][1] + 3, 100u + (unsigned)k, rat, &s));
        CHECK_OK(ust_grid_tessellate(&s, 23, 31, &o, &g, &t->out, &t->scratch, NULL));
        CHECK(g.m == 23 && g.n == 31 && g.nrm != NULL);
        CHECK(grid_matches_ref(t, &s, &g));
        CHECK_OK(ust_grid_tessellate(&s, 17, 2, NULL, &g, &t->out, &t->scratch, NULL));
        CHECK(g.nrm == NULL);
        CHECK(grid_matches_ref(t, &s, &g));
    }
}

void test_grid_unclamped_periodic_has_seam(ustt *t)
{
    ust_nurbs_surface s;
    ust_grid g;
    ust_grid_opts o = with_normals();
    uint32_t j;
    CHECK_OK(ustt_surf_periodic(&t->out, 11, &s));
    CHECK_OK(ust_grid_tessellate(&s, 40, 9, &o, &g, &t->out, &t->scratch, NULL));
    CHECK(grid_matches_ref(t, &s, &g));
    CHECK(g.flags == UST_GRID_SEAM_U);
    /* The seam normals agree too (the surface is C2 across it). */
    for (j = 0; j < g.n; j++) {
        ust_vec3 a = g.nrm[j], b = g.nrm[ust_grid_index(&g, g.m - 1, j)];
        CHECK_NEAR(a.x, b.x, TOL * 10);
        CHECK_NEAR(a.y, b.y, TOL * 10);
        CHECK_NEAR(a.z, b.z, TOL * 10);
    }
}

void test_grid_flags_of_analytic_surfaces(ustt *t)
{
    ust_nurbs_surface s;
    ust_grid g;
    CHECK_OK(ustt_surf_plane(&t->out, &s));
    CHECK_OK(ust_grid_tessellate(&s, 12, 9, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK(g.flags == 0);
    CHECK_OK(ustt_surf_cylinder(&t->out, 30.0, 40.0, &s));
    CHECK_OK(ust_grid_tessellate(&s, 25, 5, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK(g.flags == UST_GRID_SEAM_U);
    CHECK_OK(ustt_surf_sphere_cap(&t->out, 50.0, &s));
    CHECK_OK(ust_grid_tessellate(&s, 10, 21, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK(g.flags == (UST_GRID_COLLAPSED_U0 | UST_GRID_SEAM_V));
    CHECK_OK(ustt_surf_sphere(&t->out, 50.0, &s));
    CHECK_OK(ust_grid_tessellate(&s, 10, 21, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK(g.flags == (UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_U1 | UST_GRID_SEAM_V));
    /* The same sphere transposed in the parameters: the flags follow. */
    {
        ust_nurbs_surface tr = s;
        ust_vec3 *c = UST_NEW(&t->out, ust_vec3, 45);
        ust_real *w = UST_NEW(&t->out, ust_real, 45);
        int i, j;
        CHECK(c != NULL && w != NULL);
        for (i = 0; i < 5; i++) {
            for (j = 0; j < 9; j++) {
                c[j + 9 * i] = s.ctrl[i + 5 * j];
                w[j + 9 * i] = s.weights[i + 5 * j];
            }
        }
        tr.count_u = 9;
        tr.count_v = 5;
        tr.knots_u = s.knots_v;
        tr.knots_v = s.knots_u;
        tr.ctrl = c;
        tr.weights = w;
        CHECK_OK(ust_grid_tessellate(&tr, 21, 10, NULL, &g, &t->out, &t->scratch, NULL));
        CHECK(g.flags == (UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1 | UST_GRID_SEAM_U));
    }
    /* A weld tolerance below the pole's spread clears nothing here (exact pole), and
     * ust_grid_detect_flags agrees with the tessellator. */
    CHECK(ust_grid_detect_flags(&g, UST_R(0.0)) == g.flags);
}

void test_grid_pole_normals_are_finite_limits(ustt *t)
{
    const double r = 50.0;
    ust_nurbs_surface s;
    ust_grid g;
    ust_grid_opts o = with_normals();
    size_t k;
    CHECK_OK(ustt_surf_sphere(&t->out, r, &s));
    CHECK_OK(ust_grid_tessellate(&s, 31, 24, &o, &g, &t->out, &t->scratch, NULL));
    for (k = 0; k < (size_t)g.m * g.n; k++) {
        /* Outward radial everywhere, including both pole rows. */
        ust_vec3 p = g.pos[k], n = g.nrm[k];
        CHECK(ustt_finite3(n));
        CHECK_NEAR((double)n.x, (double)p.x / r, TOL);
        CHECK_NEAR((double)n.y, (double)p.y / r, TOL);
        CHECK_NEAR((double)n.z, (double)p.z / r, TOL);
    }
    CHECK_NEAR(g.nrm[0].z, 1.0, TOL);
    CHECK_NEAR(g.nrm[(size_t)g.m * g.n - 1].z, -1.0, TOL);
}

void test_grid_params_and_triangles(ustt *t)
{
    ust_nurbs_surface s;
    ust_grid g;
    size_t tri, sum_check = 0;
    CHECK_OK(ustt_surf_random(&t->out, 3, 3, 6, 6, 7u, false, &s));
    CHECK_OK(ust_grid_tessellate(&s, 7, 5, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK(ust_grid_u(&g, 0) == s.u0 && ust_grid_u(&g, 6) == s.u1);
    CHECK(ust_grid_v(&g, 0) == s.v0 && ust_grid_v(&g, 4) == s.v1);
    CHECK(ust_grid_triangle_count(&g) == 2 * 6 * 4);
    for (tri = 0; tri < ust_grid_triangle_count(&g); tri++) {
        size_t v[3];
        double a[2], b[2], c[2], cross;
        int q;
        ust_grid_triangle(&g, tri, v);
        /* Counter-clockwise in parameter space (u right, v up). */
        a[0] = (double)ust_grid_u(&g, (uint32_t)(v[0] / g.n));
        a[1] = (double)ust_grid_v(&g, (uint32_t)(v[0] % g.n));
        b[0] = (double)ust_grid_u(&g, (uint32_t)(v[1] / g.n));
        b[1] = (double)ust_grid_v(&g, (uint32_t)(v[1] % g.n));
        c[0] = (double)ust_grid_u(&g, (uint32_t)(v[2] / g.n));
        c[1] = (double)ust_grid_v(&g, (uint32_t)(v[2] % g.n));
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        CHECK(cross > 0);
        for (q = 0; q < 3; q++) {
            sum_check += v[q];
        }
        CHECK(ust_grid_triangle_area(&g, tri) > 0);
    }
    CHECK(sum_check > 0);
}

void test_grid_area_converges_to_true_area(ustt *t)
{
    const double r = 40.0, h = 90.0, exact = 2.0 * 3.14159265358979323846 * r * h;
    ust_nurbs_surface s;
    ust_grid g;
    double prev_err = 0, a;
    uint32_t m;
    CHECK_OK(ustt_surf_cylinder(&t->out, r, h, &s));
    for (m = 9; m <= 65; m = 2 * m - 1) {
        double err;
        CHECK_OK(ust_grid_tessellate(&s, m, 3, NULL, &g, &t->out, &t->scratch, NULL));
        a = (double)ust_grid_area(&g);
        err = exact - a;
        /* Inscribed polyhedron: below the true area, error O(h^2). */
        CHECK(err > 0);
        if (prev_err > 0) {
            CHECK(err < prev_err / 3.0 && err > prev_err / 5.0);
        }
        prev_err = err;
    }
    /* The plane is exact whatever the grid. */
    CHECK_OK(ustt_surf_plane(&t->out, &s));
    CHECK_OK(ust_grid_tessellate(&s, 13, 8, NULL, &g, &t->out, &t->scratch, NULL));
    {
        const double E1[3] = USTT_PLANE_E1, E2[3] = USTT_PLANE_E2;
        double n[3];
        n[0] = E1[1] * E2[2] - E1[2] * E2[1];
        n[1] = E1[2] * E2[0] - E1[0] * E2[2];
        n[2] = E1[0] * E2[1] - E1[1] * E2[0];
        CHECK_REL(ust_grid_area(&g), ustt_norm3(n), TOL * 10);
    }
}

void test_grid_rejects_bad_input(ustt *t)
{
    ust_nurbs_surface s, bad;
    ust_grid g, g0;
    ust_diag d;
    size_t used;
    CHECK_OK(ustt_surf_plane(&t->out, &s));
    memset(&g, 0x3c, sizeof g);
    g0 = g;
    used = t->out.used;
    CHECK_ST(ust_grid_tessellate(&s, 1, 5, NULL, &g, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK(strstr(d.msg, "at least 2") != NULL);
    CHECK_ST(ust_grid_tessellate(&s, 5, UST_GRID_MAX + 1, NULL, &g, &t->out, &t->scratch, &d),
             UST_ELIMIT);
    bad = s;
    bad.degree_u = UST_BSPLINE_DEG_MAX + 1;
    CHECK_ST(ust_grid_tessellate(&bad, 5, 5, NULL, &g, &t->out, &t->scratch, &d), UST_ELIMIT);
    bad = s;
    bad.v0 = UST_R(2.0);
    CHECK_ST(ust_grid_tessellate(&bad, 5, 5, NULL, &g, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK(memcmp(&g, &g0, sizeof g) == 0);
    CHECK(t->out.used == used);
    CHECK(ust_grid_out_size(1, 5, false) == 0);
    CHECK(ust_grid_out_size(5, 5, true) == 2 * ust_grid_out_size(5, 5, false));
}

void test_grid_no_normal_is_edegen(ustt *t)
{
    static const ust_real k[4] = {0, 0, 1, 1};
    ust_vec3 c[4];
    ust_nurbs_surface s;
    ust_grid g;
    ust_grid_opts o = with_normals();
    ust_diag d;
    size_t used = t->out.used;
    int i;
    for (i = 0; i < 4; i++) {
        c[i].x = c[i].y = c[i].z = (ust_real)(i % 2) + (ust_real)(i / 2);
    }
    memset(&s, 0, sizeof s);
    s.degree_u = s.degree_v = 1;
    s.count_u = s.count_v = 2;
    s.knots_u = s.knots_v = k;
    s.ctrl = c;
    s.u1 = s.v1 = UST_R(1.0);
    CHECK_ST(ust_grid_tessellate(&s, 4, 4, &o, &g, &t->out, &t->scratch, &d), UST_EDEGEN);
    CHECK(strstr(d.msg, "grid vertex (0, 0)") != NULL);
    CHECK(t->out.used == used);
    /* Positions alone are fine (a curve is a valid, if degenerate, surface). */
    CHECK_OK(ust_grid_tessellate(&s, 4, 4, NULL, &g, &t->out, &t->scratch, &d));
    CHECK(g.flags == 0);
}

typedef struct tess_ctx {
    ust_nurbs_surface s;
    bool normals;
} tess_ctx;

static ust_status call_tessellate(ustt *t, void *ctx)
{
    tess_ctx *c = (tess_ctx *)ctx;
    ust_grid_opts o;
    ust_grid g;
    ust_grid_opts_default(&o);
    o.normals = c->normals;
    return ust_grid_tessellate(&c->s, 9, 7, &o, &g, &t->out, &t->scratch, NULL);
}

void test_grid_fault_walk(ustt *t)
{
    tess_ctx c;
    CHECK_OK(ustt_surf_sphere_cap(&t->out, 20.0, &c.s));
    c.normals = false;
    CHECK_FAULT_WALK(call_tessellate, &c);
    c.normals = true;
    CHECK_FAULT_WALK(call_tessellate, &c);
}

/* The sizing functions are exact: the documented bytes suffice, one byte less does not. */
void test_grid_exact_capacity(ustt *t)
{
    ust_nurbs_surface s;
    int normals;
    CHECK_OK(ustt_surf_random(&t->out, 3, 2, 7, 6, 3u, true, &s));
    for (normals = 0; normals < 2; normals++) {
        size_t os = ust_grid_out_size(21, 17, normals != 0);
        size_t ss = ust_grid_scratch_size(&s, 17, normals != 0);
        unsigned char *ob = (unsigned char *)ust_arena_alloc(&t->out, os);
        unsigned char *sb = (unsigned char *)ust_arena_alloc(&t->out, ss);
        ust_arena ao, as;
        ust_grid_opts o;
        ust_grid g;
        CHECK(ob != NULL && sb != NULL && os > 0 && ss > 0);
        ust_grid_opts_default(&o);
        o.normals = normals != 0;
        ust_arena_init(&ao, ob, os);
        ust_arena_init(&as, sb, ss);
        CHECK(ao.cap == os && as.cap == ss);
        CHECK_OK(ust_grid_tessellate(&s, 21, 17, &o, &g, &ao, &as, NULL));
        CHECK(ao.used == os && as.high == ss && as.used == 0);
        ust_arena_init(&ao, ob, os);
        ust_arena_init(&as, sb, ss - 1);
        CHECK_ST(ust_grid_tessellate(&s, 21, 17, &o, &g, &ao, &as, NULL), UST_ENOMEM);
        ust_arena_init(&ao, ob, os - 1);
        ust_arena_init(&as, sb, ss);
        CHECK_ST(ust_grid_tessellate(&s, 21, 17, &o, &g, &ao, &as, NULL), UST_ENOMEM);
        CHECK(ao.used == 0 && as.used == 0);
    }
}

/* A bigger grid, skipped where the arena is small (embedded targets). */
void test_grid_large_matches_pointwise_eval(ustt *t)
{
    ust_nurbs_surface s;
    ust_grid g;
    ust_grid_opts o = with_normals();
    uint32_t i, j;
    if (ust_arena_remaining(&t->out) < ust_grid_out_size(400, 300, true) + 65536) {
        SKIP("arena too small for a 400 x 300 grid");
    }
    CHECK_OK(ustt_surf_random(&t->out, 3, 3, 12, 10, 2024u, true, &s));
    CHECK_OK(ust_grid_tessellate(&s, 400, 300, &o, &g, &t->out, &t->scratch, NULL));
    for (i = 0; i < g.m; i += 37) {
        for (j = 0; j < g.n; j += 29) {
            ust_nurbs_derivs d;
            ust_vec3 n;
            size_t k = ust_grid_index(&g, i, j);
            CHECK_OK(ust_nurbs_eval(&s, ust_grid_u(&g, i), ust_grid_v(&g, j), 0, &d));
            CHECK_OK(ust_nurbs_normal(&s, ust_grid_u(&g, i), ust_grid_v(&g, j), &n));
            CHECK_NEAR(g.pos[k].x, d.p.x, TOL * 300);
            CHECK_NEAR(g.pos[k].y, d.p.y, TOL * 300);
            CHECK_NEAR(g.pos[k].z, d.p.z, TOL * 300);
            CHECK_NEAR(g.nrm[k].x, n.x, TOL);
            CHECK_NEAR(g.nrm[k].y, n.y, TOL);
            CHECK_NEAR(g.nrm[k].z, n.z, TOL);
        }
    }
}

/* CAD poles are often collapsed only to the modeller's tolerance: perturb the pole row of
 * a sphere cap by up to 2e-6 mm (inside the default weld tolerance, 1e-7 of the part).
 * The edge is still flagged, and its normals are the limit, not the direction of the
 * tiny residual S_v. */
void test_grid_approximate_pole(ustt *t)
{
    const double r = 60.0;
    ust_nurbs_surface s;
    ust_vec3 *c;
    ust_grid g;
    ust_grid_opts o = with_normals();
    uint32_t j;
    int k;
    CHECK_OK(ustt_surf_sphere_cap(&t->out, r, &s));
    c = UST_NEW(&t->out, ust_vec3, 27);
    CHECK(c != NULL);
    memcpy(c, s.ctrl, 27 * sizeof *c);
    for (k = 0; k < 9; k++) {
        /* Pole row i = 0: control points (0, k) at index 3 k; keep the seam closed. */
        double e = 2e-6 * (double)((k * 7) % 5 - 2) / 2.0;
        if (k < 8) {
            c[3 * k].x += (ust_real)e;
            c[3 * k].y -= (ust_real)(0.5 * e);
        }
    }
    c[24] = c[0];
    s.ctrl = c;
    CHECK_OK(ust_grid_tessellate(&s, 17, 33, &o, &g, &t->out, &t->scratch, NULL));
    CHECK(g.flags == (UST_GRID_COLLAPSED_U0 | UST_GRID_SEAM_V));
    for (j = 0; j < g.n; j++) {
        /* The limit normal of the perturbed surface differs from the exact axis by the
         * perturbation's angle, ~1e-7 here. */
        CHECK_NEAR(g.nrm[j].z, 1.0, 1e-6);
    }
}

/* ust_grid_rep, for every combination of the six weld flags on a 4 x 5 grid: a fixed
 * point, never a larger index, and every vertex of a welded line has the representative
 * of the line's first vertex (the corner where a collapsed row meets a collapsed column
 * included: both lines are then one point). */
void test_grid_rep_fixed_point_every_flag_set(ustt *t)
{
    const uint32_t m = 4, n = 5;
    uint32_t w, i, j;
    for (w = 0; w < 64; w++) {
        uint32_t pu = w & (UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_U1);
        uint32_t pv = w & (UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1);
        /* A seam joins its two sides: one of them a pole makes both poles, so a flag set
         * with a seam and one pole beside it cannot come from a surface. */
        if (((w & UST_GRID_SEAM_U) != 0 && pu != 0 && pu != 3u) ||
            ((w & UST_GRID_SEAM_V) != 0 && pv != 0 && pv != 12u)) {
            continue;
        }
        for (i = 0; i < m; i++) {
            for (j = 0; j < n; j++) {
                size_t r = ust_grid_rep(w, m, n, i, j);
                CHECK(r <= (size_t)i * n + j);
                CHECK(ust_grid_rep(w, m, n, (uint32_t)(r / n), (uint32_t)(r % n)) == r);
                if ((w & UST_GRID_COLLAPSED_U0) != 0 && i == 0) {
                    CHECK(r == ust_grid_rep(w, m, n, 0, 0));
                }
                if ((w & UST_GRID_COLLAPSED_V1) != 0 && j == n - 1) {
                    CHECK(r == ust_grid_rep(w, m, n, 0, n - 1));
                }
                if ((w & UST_GRID_SEAM_U) != 0 && i == m - 1) {
                    CHECK(r == ust_grid_rep(w, m, n, 0, j));
                }
            }
        }
    }
    /* The corner case the one-pass rule got wrong: a pole row meeting a pole column. */
    w = UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_V1;
    for (i = 0; i < m; i++) {
        CHECK(ust_grid_rep(w, m, n, i, n - 1) == 0);
    }
}
