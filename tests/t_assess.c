/* Tests of the assessment module: the verdict, its direction, warnings and flags.
 * SPDX-License-Identifier: MIT
 * Runs on the embedded targets too: every input is built in memory (a handful of normals,
 * a blank and a strain verdict filled by hand).
 */
#include "test.h"

#ifdef UST_REAL_FLOAT
#define TOL 1e-5
#else
#define TOL 1e-12
#endif

static ust_vec3 V3(double x, double y, double z)
{
    ust_vec3 v;
    v.x = (ust_real)x;
    v.y = (ust_real)y;
    v.z = (ust_real)z;
    return v;
}

static int has_code(const ust_assessment *a, ust_assess_code c)
{
    unsigned k;
    for (k = 0; k < a->warning_count; k++) {
        if (a->warnings[k].code == c) {
            return (int)k + 1;
        }
    }
    return 0;
}

/* A cup's normals: a bottom (+z, area 3) and four vertical walls (area 1 each), the
 * walls a rounding below the equator: weakly stampable along +z. */
static void cup_normals(ust_vec3 *n, ust_real *area)
{
    n[0] = V3(0, 0, 1);
    n[1] = V3(1, 0, -1e-14);
    n[2] = V3(0, 1, -1e-14);
    n[3] = V3(-1, 0, -1e-14);
    n[4] = V3(0, -1, -1e-14);
    area[0] = 3;
    area[1] = area[2] = area[3] = area[4] = 1;
}

static ust_status vis_of(ustt *t, const ust_vec3 *n, const ust_real *area, size_t count,
                         ust_vec3 dir, ust_gmap *gm, ust_vis_result *r)
{
    ust_vis_opts o;
    ust_status st = ust_vis_gmap_normals(n, area, count, gm, &t->out, NULL);
    if (st != UST_OK) {
        return st;
    }
    ust_vis_opts_default(&o);
    o.direction = dir;
    return ust_vis_analyse(gm, &o, r, &t->scratch, NULL);
}

void test_assess_cup_weakly_stampable(ustt *t)
{
    ust_vec3 n[5];
    ust_real area[5];
    ust_gmap gm;
    ust_vis_result vr;
    ust_assess_input in;
    ust_assessment a;
    int k;
    cup_normals(n, area);
    CHECK_OK(vis_of(t, n, area, 5, V3(0, 0, 1), &gm, &vr));
    memset(&in, 0, sizeof in);
    in.vis = &vr;
    in.gmap = &gm;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.has_stamp && !a.has_form && a.stamp == UST_VIS_WEAKLY);
    CHECK(a.weakly_stampable && !a.stampable);
    CHECK((double)a.direction.z > 0.999999 && a.side == UST_VIS_SIDE_NORMALS);
    CHECK(a.punch_side == UST_VIS_SIDE_NORMALS);
    CHECK_NEAR(a.zero_draft_fraction, 4.0 / 7.0, TOL);
    CHECK(a.zero_draft_count == 4);
    k = has_code(&a, UST_AW_ZERO_DRAFT);
    CHECK(k > 0);
    if (k > 0) {
        CHECK(a.warnings[k - 1].count == 4);
        CHECK_NEAR(a.warnings[k - 1].value[0], 4.0 / 7.0, TOL);
    }
    CHECK(!has_code(&a, UST_AW_UNDERCUT) && !has_code(&a, UST_AW_PRACTICAL_DRAFT));
    /* The normals the other way round: the same verdict, from the other side. */
    for (k = 0; k < 5; k++) {
        n[k] = V3(-(double)n[k].x, -(double)n[k].y, -(double)n[k].z);
    }
    CHECK_OK(vis_of(t, n, area, 5, V3(0, 0, 1), &gm, &vr));
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.stamp == UST_VIS_WEAKLY && a.punch_side == UST_VIS_SIDE_OPPOSITE);
    CHECK((double)a.direction.z < -0.999999 && a.side == UST_VIS_SIDE_NORMALS);
    /* Asked along +z: the verdict is along +z itself, from the opposite side. */
    in.direction_given = true;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.stamp == UST_VIS_WEAKLY && a.along_given && (double)a.direction.z > 0.999999);
    CHECK(a.side == UST_VIS_SIDE_OPPOSITE);
}

void test_assess_direction_given(ustt *t)
{
    /* A shallow dome of normals within 20 degrees of +z. */
    ust_vec3 n[4];
    ust_real area[4] = {1, 1, 1, 1};
    ust_gmap gm;
    ust_vis_result vr;
    ust_assess_input in;
    ust_assessment a;
    int k;
    n[0] = V3(0, 0, 1);
    n[1] = V3(0.34, 0, 0.94);
    n[2] = V3(-0.34, 0, 0.94);
    n[3] = V3(0, 0.34, 0.94);
    memset(&in, 0, sizeof in);
    in.vis = &vr;
    in.gmap = &gm;
    in.direction_given = true;
    /* Along -z: stampable from the other side (the sheet has two). */
    CHECK_OK(vis_of(t, n, area, 4, V3(0, 0, -1), &gm, &vr));
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.stampable && (double)a.direction.z < -0.999999 && a.side == UST_VIS_SIDE_OPPOSITE);
    CHECK(a.has_best && a.best_cls == UST_VIS_STAMPABLE);
    CHECK((double)a.min_draft_deg > 69 && (double)a.min_draft_deg < 71);
    /* Along x: sideways, undercut on either side; the best direction stamps. */
    CHECK_OK(vis_of(t, n, area, 4, V3(1, 0, 0), &gm, &vr));
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.stamp == UST_VIS_NOT && a.undercut_count > 0);
    k = has_code(&a, UST_AW_UNDERCUT_ALONG);
    CHECK(k > 0 && !has_code(&a, UST_AW_UNDERCUT));
    if (k > 0) {
        CHECK((double)a.warnings[k - 1].direction.z > 0.9);
    }
    /* A draft of 0.06 degrees: stampable, with the practical-draft warning. */
    {
        double s = ust_port_sin(0.06 * 3.14159265358979323846 / 180);
        double c = ust_port_cos(0.06 * 3.14159265358979323846 / 180);
        ust_vec3 p[1];
        ust_real pa[1] = {5};
        ust_assess_policy pol;
        p[0] = V3(0, 0, 1);
        CHECK_OK(vis_of(t, p, pa, 1, V3(c, 0, s), &gm, &vr));
        CHECK_OK(ust_assess(&in, NULL, &a, NULL));
        CHECK(a.stampable);
        k = has_code(&a, UST_AW_PRACTICAL_DRAFT);
        CHECK(k > 0);
        if (k > 0) {
            CHECK(a.warnings[k - 1].count == 1);
            CHECK_NEAR(a.warnings[k - 1].value[0], 5, 1e-9);
            CHECK_NEAR(a.warnings[k - 1].value[1], 0.5, 1e-6);
            CHECK_NEAR(a.warnings[k - 1].value[2], 0.06, 1e-3);
        }
        ust_assess_policy_default(&pol);
        pol.min_draft_deg = UST_R(0.05);
        CHECK_OK(ust_assess(&in, &pol, &a, NULL));
        CHECK(!has_code(&a, UST_AW_PRACTICAL_DRAFT));
        pol.min_draft_deg = UST_R(91.0);
        CHECK_ST(ust_assess(&in, &pol, &a, NULL), UST_EINVAL);
        /* Edge-on along x: zero draft everywhere is not stampable, and says so. */
        CHECK_OK(vis_of(t, p, pa, 1, V3(1, 0, 0), &gm, &vr));
        CHECK_OK(ust_assess(&in, NULL, &a, NULL));
        CHECK(a.stamp == UST_VIS_NOT && has_code(&a, UST_AW_EDGE_ON));
        CHECK_NEAR(a.zero_draft_fraction, 1, TOL);
    }
}

void test_assess_blank_and_strain(ustt *t)
{
    ust_blank b;
    ust_strain_field f;
    ust_strain_verdict v;
    ust_assess_input in;
    ust_assessment a, keep;
    (void)t;
    memset(&b, 0, sizeof b);
    memset(&f, 0, sizeof f);
    memset(&v, 0, sizeof v);
    b.area_3d = UST_R(99.0);
    b.tri_err_p99 = UST_R(0.02);
    b.flipped_triangles = 3;
    b.fallback = true;
    v.count[UST_ZONE_RISK] = 2;
    v.count[UST_ZONE_SHEAR] = 10;
    v.area_fraction[UST_ZONE_SHEAR] = UST_R(0.9);
    v.band = UST_R(0.02);
    v.thinning_beyond_max.tri = SIZE_MAX;
    v.worst_ratio = UST_R(0.95);
    memset(&in, 0, sizeof in);
    in.blank = &b;
    in.field = &f;
    in.verdict = &v;
    in.true_area = UST_R(100.0);
    in.trimmed = true;
    in.trimmed_de = 7;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(!a.has_stamp && a.has_form && a.form == UST_FORM_RISK);
    CHECK(!a.reliable && a.flags == 0);
    CHECK(has_code(&a, UST_AW_FALLBACK) == 1 && has_code(&a, UST_AW_FLIPPED) == 2);
    CHECK(has_code(&a, UST_AW_AREA_P99) && has_code(&a, UST_AW_GRID_MISS));
    CHECK(has_code(&a, UST_AW_TRIMMED) && a.warnings[has_code(&a, UST_AW_TRIMMED) - 1].count == 7);
    CHECK_NEAR(a.warnings[has_code(&a, UST_AW_GRID_MISS) - 1].value[0], 0.01, TOL);
    CHECK(a.zone_count[UST_ZONE_SHEAR] == 10 && !a.thinning_beyond);
    CHECK_NEAR(a.noise_band, 0.02, TOL);
    /* A healthy blank: every flag, reliable, no warning. */
    b.tri_err_p99 = UST_R(0.001);
    b.flipped_triangles = 0;
    b.fallback = false;
    b.area_3d = UST_R(99.9);
    in.trimmed = false;
    v.count[UST_ZONE_RISK] = 0;
    v.count[UST_ZONE_SPLIT] = 1;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.reliable && a.warning_count == 0 && a.form == UST_FORM_SPLIT);
    CHECK(a.flags == (UST_ASSESS_METHOD_OK | UST_ASSESS_NO_FLIPPED | UST_ASSESS_AREA_OK |
                      UST_ASSESS_GRID_OK));
    /* Half a group, or NULL: refused, the result untouched. */
    keep = a;
    in.verdict = NULL;
    CHECK_ST(ust_assess(&in, NULL, &a, NULL), UST_EINVAL);
    CHECK_ST(ust_assess(NULL, NULL, &a, NULL), UST_EINVAL);
    CHECK(memcmp(&a, &keep, sizeof a) == 0);
    CHECK(strcmp(ust_assess_code_name(UST_AW_ZERO_DRAFT), "zero_draft") == 0);
    CHECK(strcmp(ust_assess_code_name(UST_AW_COUNT), "?") == 0);
    CHECK(strcmp(ust_assess_form_name(UST_FORM_RISK), "risk") == 0);
}

/* A mesh blank whose minimisation stopped short of its minimum (iteration cap, blocked
 * step): warned with its steps and p99, and not reliable; converged: neither. */
void test_assess_mesh_blank_unconverged(ustt *t)
{
    ust_mesh_blank mb;
    ust_assess_input in;
    ust_assessment a;
    int k;
    (void)t;
    memset(&mb, 0, sizeof mb);
    mb.area_3d = UST_R(100.0);
    mb.tri_err_p99 = UST_R(0.0057);
    mb.iterations = 66;
    mb.converged = false;
    memset(&in, 0, sizeof in);
    in.mesh_blank = &mb;
    in.true_area = UST_R(100.0);
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    k = has_code(&a, UST_AW_UNCONVERGED);
    CHECK(k > 0 && !a.reliable);
    if (k > 0) {
        CHECK(a.warnings[k - 1].count == 66);
        CHECK_NEAR(a.warnings[k - 1].value[0], 0.0057, 1e-6);
    }
    CHECK(strcmp(ust_assess_code_name(UST_AW_UNCONVERGED), "unconverged") == 0);
    mb.converged = true;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(has_code(&a, UST_AW_UNCONVERGED) == 0 && a.reliable);
}
