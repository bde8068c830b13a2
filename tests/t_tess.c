/* Tests of the tessellation of trimmed faces (ust_tess.h): exact faces built in code.
 * SPDX-License-Identifier: MIT
 */
#include "t_tess_faces.h"
#include "support/nurbs_ref.h"

#define PI 3.14159265358979323846

/* Area agreement at the default tolerance (issue 14: 0.05 %). */
#define AREA_REL 5e-4

static int check_mesh(ustt *t, const ust_mesh *m, uint32_t id, int poles_ok)
{
    uint32_t i;
    for (i = 0; i < m->vertex_count; i++) {
        double l = (double)ustt_len3(m->nrm[i]);
        if (l < 1 - 1e-4 || l > 1 + 1e-4 || m->vface[i] != id) {
            ustt_fail(t, __FILE__, __LINE__, "vertex normal not unit or face id wrong");
            return 0;
        }
    }
    for (i = 0; i < m->triangle_count; i++) {
        const uint32_t *v = m->tri + 3 * (size_t)i;
        ust_vec3 a, b, c, n;
        double ar;
        if (v[0] >= m->vertex_count || v[1] >= m->vertex_count || v[2] >= m->vertex_count ||
            v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || m->tface[i] != id) {
            ustt_fail(t, __FILE__, __LINE__, "bad triangle");
            return 0;
        }
        a = m->pos[v[0]];
        b = m->pos[v[1]];
        c = m->pos[v[2]];
        n = ustt_cross3(ustt_sub3(b, a), ustt_sub3(c, a));
        ar = (double)ustt_len3(n);
        if (!(ar > 0)) {
            int pole = ustt_same3(a, b) || ustt_same3(b, c) || ustt_same3(a, c);
            if (!(poles_ok && pole)) {
                ustt_fail(t, __FILE__, __LINE__, "triangle of zero area away from a pole");
                return 0;
            }
        } else {
            /* Counter-clockwise about the vertex normals. */
            ust_vec3 s = m->nrm[v[0]];
            s.x += m->nrm[v[1]].x + m->nrm[v[2]].x;
            s.y += m->nrm[v[1]].y + m->nrm[v[2]].y;
            s.z += m->nrm[v[1]].z + m->nrm[v[2]].z;
            if (!((double)(n.x * s.x + n.y * s.y + n.z * s.z) > 0)) {
                ustt_fail(t, __FILE__, __LINE__, "triangle turns against its normals");
                return 0;
            }
        }
    }
    return 1;
}

/* Tessellates f at the defaults and checks area, chordal error and the mesh. */
static void run_face(ustt *t, const char *name, const ust_face *f, double exact, int poles_ok,
                     double min_angle_floor)
{
    ust_mesh m;
    ust_tess_stats st;
    ust_diag d;
    size_t ob = 0, sb = 0;
    double rel;
    ust_status s = ust_tess_face_size(f, NULL, &ob, &sb, &t->scratch, &d);
    if (s != UST_OK) {
        ustt_printf("  %s: %s\n", name, d.msg);
    }
    CHECK_OK(s);
    if (ob > ust_arena_remaining(&t->out) || sb > ust_arena_remaining(&t->scratch)) {
        SKIP("arena too small for this face");
    }
    s = ust_tess_face(f, 7, NULL, &m, &st, &t->out, &t->scratch, &d);
    if (s != UST_OK) {
        ustt_printf("  %s: %s\n", name, d.msg);
    }
    CHECK_OK(s);
    CHECK(ust_arena_high_water(&t->out) <= ob + 64);
    rel = st.area_mm2 / exact - 1.0;
    if (ustt_verbose()) {
        ustt_printf("  %-18s %6u tri  area rel %+.2e  min angle %5.1f deg  chord %.4f mm  h %.2f"
                    "  refined %u\n",
                    name, (unsigned)st.triangles, rel, st.min_angle_deg, st.max_chord_error_mm,
                    st.spacing_mm, (unsigned)st.refined);
    }
    CHECK(st.triangles == m.triangle_count && st.vertices == m.vertex_count);
    CHECK_REL(ust_tess_mesh_area(&m), st.area_mm2, 1e-9);
    CHECK(rel < AREA_REL && rel > -AREA_REL);
    CHECK(st.max_chord_error_mm <= UST_TESS_TOL_DEFAULT * 1.0001);
    CHECK(st.min_angle_deg >= min_angle_floor && st.min_angle_deg < 60.0001);
    if (!check_mesh(t, &m, 7, poles_ok)) {
        return;
    }
}

void test_tess_plane_with_hole(ustt *t)
{
    ustt_tface tf;
    double exact;
    CHECK_OK(ustt_face_plane_hole(&t->out, 100.0, 80.0, 50.0, 40.0, 20.0, 720, &tf, &exact));
    /* The 720-gon hole (0.17 mm sides) against 12.5 mm interior spacing: the quality
     * refinement grades the mesh; next to the hole, where circumcentres would crowd it,
     * a few thin triangles remain. */
    run_face(t, "plane with hole", &tf.face, exact, 0, 5.0);
}

void test_tess_cylinder_with_hole(ustt *t)
{
    ustt_tface tf;
    double exact;
    CHECK_OK(ustt_face_cylinder(&t->out, 30.0, 50.0, 0.75 * PI, 1, &tf, &exact));
    /* Rows on the rulings through the loops' points (as close as 0.3 h next to the
     * hole's corners): 13 degrees there (20 with the lattice). */
    run_face(t, "cylinder, hole", &tf.face, exact, 0, 12.0);
}

void test_tess_cone(ustt *t)
{
    ustt_tface tf;
    double exact;
    CHECK_OK(ustt_face_cone(&t->out, 10.0, 40.0, 50.0, 1.5 * PI, &tf, &exact));
    run_face(t, "cone", &tf.face, exact, 0, 25.0);
}

/* A cone out to (nearly) its apex: the curvature grows as 1 / r there (0.785 / r). The
 * interior spacing serves all but UST_TESS_CURV_SHARE of the area (r above about 9 mm,
 * h about 0.4 mm) and the refinement the tip; one spacing from the largest curvature
 * (r = 0.5 mm: 0.027 mm) would be held only by the floor of UST_TESS_ROWS_MAX rows
 * (0.31 mm on the 188 mm rim), and the count is the square of it. */
void test_tess_cone_apex(ustt *t)
{
    ustt_tface tip;
    double exact;
    ust_tess_stats st;
    ust_mesh m;
    ust_diag d;
    size_t ob = 0, sb = 0;
    double rel;
#ifdef USTT_SLOW_TARGET
    SKIP("110 k triangles: seconds in the soft-double Cortex-M4 emulation");
#endif
    CHECK_OK(ustt_face_cone(&t->out, 0.5, 40.0, 50.0, 1.5 * PI, &tip, &exact));
    CHECK_OK(ust_tess_face_size(&tip.face, NULL, &ob, &sb, &t->scratch, &d));
    if (ob > ust_arena_remaining(&t->out) || sb > ust_arena_remaining(&t->scratch)) {
        SKIP("arena too small for the cone");
    }
    CHECK_OK(ust_tess_face(&tip.face, 1, NULL, &m, &st, &t->out, &t->scratch, &d));
    rel = st.area_mm2 / exact - 1.0;
    if (ustt_verbose()) {
        ustt_printf("  cone to its apex %u tri  area rel %+.2e  min angle %.1f deg  chord %.4f mm"
                    "  h %.2f\n", (unsigned)st.triangles, rel, st.min_angle_deg,
                    st.max_chord_error_mm, st.spacing_mm);
    }
    CHECK(rel < AREA_REL && rel > -AREA_REL);
    CHECK(st.max_chord_error_mm <= UST_TESS_TOL_DEFAULT * 1.0001);
    CHECK(st.min_angle_deg >= 1.0);
    CHECK(check_mesh(t, &m, 1, 0));
    CHECK(st.spacing_mm > 1.1 * (1.5 * PI * 40.0 / UST_TESS_ROWS_MAX));
    CHECK(st.spacing_mm < 0.8 * 3.0 * PI / 180.0 * 9.0 / 0.785 * 1.2);
}

void test_tess_sphere_zone_and_cap(ustt *t)
{
    ustt_tface tf;
    double exact;
    CHECK_OK(ustt_face_sphere(&t->out, 40.0, 20.0, 75.0, 0.5 * PI, &tf, &exact));
    run_face(t, "sphere zone", &tf.face, exact, 0, 15.0);
}

/* Faces with poles, in both orientations of the parametrisation: the pole an edge v =
 * const (u around: the map's rows shrink to the pole as they are) and an edge u = const
 * (u the meridian, as SolidWorks writes spheres: the map must run its rows along v, or
 * the parallels near the pole are stretched to the equator's length and the chordal
 * refinement cannot converge there). The chordal error is within the tolerance, the
 * area within 0.05 %, no triangle of zero area away from the pole. */
void test_tess_sphere_poles(ustt *t)
{
    ustt_tface tf;
    ust_nurbs_surface s;
    double exact;
    CHECK_OK(ustt_face_sphere(&t->out, 40.0, 0.0, 60.0, 1.5 * PI, &tf, &exact));
    run_face(t, "cap, pole at v", &tf.face, exact, 1, 10.0);
    CHECK_OK(ustt_surf_sphere_cap(&t->out, 50.0, &s));
    CHECK_OK(ustt_loop_rect(&t->out, s.u0, s.v0, s.u1, s.v1, false, 1, &tf.loops[0]));
    ustt_face_init(&tf, &s, 1, UST_FACE_SPHERE);
    run_face(t, "cap, pole at u", &tf.face, PI * 50.0 * 50.0, 1, 5.0);
    CHECK_OK(ustt_surf_sphere(&t->out, 50.0, &s));
    CHECK_OK(ustt_loop_rect(&t->out, s.u0, s.v0, s.u1, s.v1, false, 1, &tf.loops[0]));
    ustt_face_init(&tf, &s, 1, UST_FACE_SPHERE);
    run_face(t, "sphere, two poles", &tf.face, 4.0 * PI * 50.0 * 50.0, 1, 1.0);
}

void test_tess_torus(ustt *t)
{
    ustt_tface tf;
    double exact;
    CHECK_OK(ustt_face_torus(&t->out, 60.0, 15.0, -60.0, 100.0, 0.6 * PI, &tf, &exact));
    run_face(t, "torus patch", &tf.face, exact, 0, 15.0);
}

void test_tess_bend_small_radius(ustt *t)
{
    /* A sheet-metal bend: r = 2 mm, 90 degrees, 120 mm long. */
    ustt_tface tf;
    double exact;
    CHECK_OK(ustt_face_cylinder(&t->out, 2.0, 120.0, 0.5 * PI, 0, &tf, &exact));
    run_face(t, "bend r 2", &tf.face, exact, 0, 15.0);
}

void test_tess_nonuniform_bspline(ustt *t)
{
    ustt_tface tf;
    ust_real a;
    CHECK_OK(ustt_face_bumpy(&t->out, &tf));
    CHECK_OK(ust_nurbs_area(&tf.face.surface, UST_R(0.0), 0, &a, NULL, NULL));
    /* The strip u < 0.16 is about 0.1 mm wide in 3D (x grows like u^4): its triangles
     * are thin by the geometry. */
    run_face(t, "non-uniform bicubic", &tf.face, (double)a, 0, 2.0);
}

void test_tess_reversed_face_and_options(ustt *t)
{
    ustt_tface tf;
    double exact;
    ust_tess_opts o;
    ust_mesh m, m2;
    ust_tess_stats st, st2;
    size_t ob = 0, sb = 0;
    CHECK_OK(ustt_face_cylinder(&t->out, 30.0, 50.0, 0.5 * PI, 0, &tf, &exact));
    tf.face.reversed = true;
    run_face(t, "reversed cylinder", &tf.face, exact, 0, 10.0);
    /* A finer edge gives more triangles and a smaller chordal error. */
    ust_tess_opts_default(&o);
    o.edge = UST_R(0.7);
    CHECK_OK(ust_tess_face_size(&tf.face, &o, &ob, &sb, &t->scratch, NULL));
    if (2 * ob > ust_arena_remaining(&t->out) || sb > ust_arena_remaining(&t->scratch)) {
        SKIP("arena too small for the fine edge");
    }
    o.edge = UST_R(0.0);
    CHECK_OK(ust_tess_face(&tf.face, 1, &o, &m, &st, &t->out, &t->scratch, NULL));
    o.edge = UST_R(0.7);
    CHECK_OK(ust_tess_face(&tf.face, 1, &o, &m2, &st2, &t->out, &t->scratch, NULL));
    CHECK(st2.triangles > 2 * st.triangles);
    CHECK(st2.max_chord_error_mm < st.max_chord_error_mm);
    CHECK(st2.spacing_mm <= 0.7 + 1e-6);
}

void test_tess_errors(ustt *t)
{
    ustt_tface tf;
    double exact;
    ust_mesh m;
    ust_diag d;
    ust_face f;
    ust_face_loop l;
    ust_vec2 bad[3];
    size_t used;
    CHECK_OK(ustt_face_cylinder(&t->out, 30.0, 50.0, 0.5 * PI, 0, &tf, &exact));
    used = t->out.used;
    f = tf.face;
    f.status = UST_EUNSUP;
    memcpy(f.reason, "offset surface", 15);
    m.vertex_count = 12345;
    CHECK_ST(ust_tess_face(&f, 0, NULL, &m, NULL, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK(strstr(d.msg, "offset surface") != NULL && m.vertex_count == 12345);
    f = tf.face;
    f.loop_count = 0;
    CHECK_ST(ust_tess_face(&f, 0, NULL, &m, NULL, &t->out, &t->scratch, &d), UST_EINVAL);
    bad[0].x = 0;
    bad[0].y = 0;
    bad[1].x = UST_R(0.5);
    {
        volatile double z = 0.0;
        bad[1].y = (ust_real)(z / z);
    }
    bad[2].x = 1;
    bad[2].y = 1;
    l.count = 3;
    l.uv = bad;
    l.segment_count = 0;
    l.segments = NULL;
    f = tf.face;
    f.loops = &l;
    f.loop_count = 1;
    CHECK_ST(ust_tess_face(&f, 0, NULL, &m, NULL, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK(strstr(d.msg, "not finite") != NULL);
    CHECK(t->out.used == used && t->scratch.used == 0);
    /* Arena too small: ENOMEM, arenas restored. */
    {
        ust_arena small;
        static unsigned char buf[3000];
        ust_arena_init(&small, buf, sizeof buf);
        CHECK_ST(ust_tess_face(&tf.face, 0, NULL, &m, NULL, &small, &t->scratch, &d),
                 UST_ENOMEM);
        CHECK(small.used == 0 && t->scratch.used == 0);
    }
}

/* Largest |2 pi - sum of the triangle angles| at a vertex of m inside the domain [0, 1]^2
 * (the boundary vertices, by their (u, v), not counted); -1 without scratch. */
static double ruled_defect(const ust_mesh *m, ust_arena *scratch)
{
    ust_arena_mark mk = ust_arena_save(scratch);
    double *sum = UST_NEW(scratch, double, m->vertex_count), worst = 0;
    uint32_t v;
    if (sum == NULL) {
        return -1;
    }
    ustt_angle_sums(m, sum);
    for (v = 0; v < m->vertex_count; v++) {
        double u = (double)m->uv[v].x, w = (double)m->uv[v].y, d = 2 * PI - sum[v];
        if (u < 1e-6 || u > 1 - 1e-6 || w < 1e-6 || w > 1 - 1e-6) {
            continue;
        }
        d = d < 0 ? -d : d;
        worst = d > worst ? d : worst;
    }
    ust_arena_restore(scratch, mk);
    return worst;
}

/* Ruled faces mesh in rows on their rulings through the loops' points (ust_tess.h,
 * UST_TESS_RULED_RATIO): every triangle lies between two rulings, in one plane on a
 * cylinder or a cone, so the mesh is an exactly developable polyhedron (a lattice across
 * the rulings left 2e-3 rad per vertex on sheet-metal bends). */
void test_tess_ruled_developable(ustt *t)
{
    static const double r1[2] = {30.0, 45.0};
    int k;
    for (k = 0; k < 2; k++) {
        ustt_tface tf;
        double exact, defect, rel;
        ust_mesh m;
        ust_tess_stats st;
        ust_diag d;
        size_t ob = 0, sb = 0;
        ust_arena_mark mo = ust_arena_save(&t->out);
        if (k == 0) {
            CHECK_OK(ustt_face_cylinder(&t->out, 30.0, 50.0, 0.75 * PI, 0, &tf, &exact));
        } else {
            CHECK_OK(ustt_face_cone(&t->out, 30.0, r1[k], 50.0, PI, &tf, &exact));
        }
        CHECK_OK(ust_tess_face_size(&tf.face, NULL, &ob, &sb, &t->scratch, &d));
        if (ob > ust_arena_remaining(&t->out) || sb > ust_arena_remaining(&t->scratch)) {
            SKIP("arena too small for the face");
        }
        CHECK_OK(ust_tess_face(&tf.face, 1, NULL, &m, &st, &t->out, &t->scratch, &d));
        defect = ruled_defect(&m, &t->scratch);
        rel = st.area_mm2 / exact - 1.0;
        if (ustt_verbose()) {
            ustt_printf("  %s: %u tri, area rel %+.2e, min angle %.1f deg, angle defect %.3g rad\n",
                        k == 0 ? "cylinder" : "cone 30..45", (unsigned)st.triangles, rel,
                        st.min_angle_deg, defect);
        }
        CHECK(defect >= 0);
#ifdef UST_REAL_FLOAT
        CHECK(defect < 1e-3);
#else
        CHECK(defect < 1e-9);
#endif
        CHECK(rel < AREA_REL && rel > -AREA_REL);
        CHECK(st.max_chord_error_mm <= UST_TESS_TOL_DEFAULT * 1.0001);
        CHECK(st.min_angle_deg >= 15.0);
        ust_arena_restore(&t->out, mo);
    }
}
