/* Robust development of parts with a pole and a closed seam at the start point.
 * SPDX-License-Identifier: MIT
 * Regression: fixtures/iges/dome.igs (a spherical cap, u the rim circle with its seam, v
 * the meridian to the apex pole, which is also the start point) folded at 200^2, 250^2
 * and 400^2 (29 to 1111 flipped triangles, p99 up to 490 %). The cause was the coarse
 * levels' reference data: unfolding a triangle across the pole's zero-length edges put
 * points at 1e27 mm, the coarsest energy was NaN and the interpolated start folded.
 */
#include "test.h"

#define PI_T 3.14159265358979323846

/* The dome of dome.igs without the file: sphere R 100 about (0, 0, -60), cut at z = 0
 * (rim radius 80, apex (0, 0, 40)); u the rim angle (row 0 = row m-1: the seam), v from
 * the rim (column 0) to the apex (column n-1: the pole). */
static int polar_cap(ustt *t, uint32_t m, uint32_t n, ust_grid *g)
{
    uint32_t i, j;
    double theta0 = ust_port_acos(0.6); /* the rim: cos = 60 / 100 */
    ust_vec3 *p = UST_NEW(&t->out, ust_vec3, (size_t)m * n);
    if (p == NULL) {
        return 0;
    }
    for (i = 0; i < m; i++) {
        double phi = 2 * PI_T * (double)i / (double)(m - 1);
        for (j = 0; j < n; j++) {
            double th = theta0 * (1.0 - (double)j / (double)(n - 1));
            double r = 100.0 * ust_port_sin(th);
            ust_vec3 *q = &p[(size_t)i * n + j];
            q->x = (ust_real)(j + 1 == n ? 0.0 : r * ust_port_cos(phi));
            q->y = (ust_real)(j + 1 == n ? 0.0 : r * ust_port_sin(phi));
            q->z = (ust_real)(100.0 * ust_port_cos(th) - 60.0);
        }
    }
    /* the seam exactly closed, as a tessellator evaluating the same poles gives it */
    for (j = 0; j < n; j++) {
        p[(size_t)(m - 1) * n + j] = p[j];
    }
    memset(g, 0, sizeof *g);
    g->m = m;
    g->n = n;
    g->pos = p;
    g->u1 = g->v1 = 1;
    return 1;
}

/* p99 limits: the cap is doubly curved (Gaussian curvature 1e-4 / mm^2), so area is kept
 * only at the cost of shear. From 100^2 the method holds 99 % of the triangles within 1 %
 * (measured 0.19 to 0.55 % on dome.igs from 150^2 to 400^2, 0.28 % on this cap at 200^2);
 * on a 40^2 grid the coarse cells near the pole are too few to spread the error (measured
 * 1.02 % on this cap), so it gets 2 %. */
#define POLE_P99_MAX UST_R(0.01)
#define POLE_P99_MAX_COARSE UST_R(0.02)
#ifdef UST_REAL_FLOAT
#define POLE_AREA_REL UST_R(1e-5)
#else
#define POLE_AREA_REL UST_R(1e-9)
#endif

static void check_cap(ustt *t, uint32_t side)
{
    ust_grid g;
    ust_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    size_t need = (size_t)side * side * sizeof(ust_vec3) + ust_develop_out_size(side, side);
    if (ust_arena_remaining(&t->out) < need ||
        ust_arena_remaining(&t->scratch) < ust_develop_scratch_size(side, side)) {
        SKIP("arena too small for this grid");
    }
    CHECK(polar_cap(t, side, side, &g));
    CHECK_OK(ust_develop(&g, &o, &b, &t->out, &t->scratch, NULL));
    CHECK(b.flipped_triangles == 0);
    if (ustt_verbose()) {
        ustt_printf("cap %u: p99 %g\n", (unsigned)side, (double)b.tri_err_p99);
    }
    CHECK(b.tri_err_p99 <= (side < 100 ? POLE_P99_MAX_COARSE : POLE_P99_MAX));
    /* a disc of the cap's area (2 pi R h = 25132.7 mm^2: radius 89.44 mm) under the apex */
    CHECK_REL(b.area_2d, b.area_3d, POLE_AREA_REL);
    CHECK(b.bbox_max.x - b.bbox_min.x > UST_R(2 * 85.0));
    CHECK(b.bbox_max.x - b.bbox_min.x < UST_R(2 * 95.0));
}

void test_develop_poles_cap_40(ustt *t)
{
    check_cap(t, 40);
}

void test_develop_poles_cap_200(ustt *t)
{
    check_cap(t, 200);
}

void test_develop_poles_cap_250(ustt *t)
{
    check_cap(t, 250);
}

/* The bundled file itself at a size that folded (host: reads fixtures/). */
void test_develop_poles_dome_file(ustt *t)
{
    size_t len = 0;
    const char *text = ustt_load(t, "fixtures/iges/dome.igs", &len);
    ust_iges doc;
    ust_nurbs_surface s;
    ust_grid g;
    ust_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    long k;
    if (text == NULL) {
        SKIP("fixtures/iges/dome.igs not readable here");
    }
    if (ust_arena_remaining(&t->out) < (size_t)40u << 20) {
        SKIP("arena too small for 200 x 200");
    }
    CHECK_OK(ust_iges_parse(text, len, &doc, &t->out, &t->scratch, NULL));
    k = ust_iges_surface_largest(&doc);
    CHECK(k >= 0);
    CHECK_OK(ust_iges_surface_get(&doc, doc.surfaces[k].de, 0, &s, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_grid_tessellate(&s, 200, 200, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_develop(&g, &o, &b, &t->out, &t->scratch, NULL));
    CHECK(b.flipped_triangles == 0);
    CHECK(b.tri_err_p99 <= POLE_P99_MAX);
}
