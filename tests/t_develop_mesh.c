/* Fold-free development of meshes (src/develop_mesh.c) and the fold-free guarantee of grids.
 * SPDX-License-Identifier: MIT
 */
#include "test.h"
#include "support/shapes.h"
#include "support/fault.h"
#ifdef USTT_HOSTED
#include <stdlib.h>
#endif

/* The grid's two triangles per cell as a mesh (no welds: the shape must have no pole). */
static ust_status grid_mesh(const ust_grid *g, ust_mesh *me, ust_arena *a)
{
    uint32_t m = g->m, n = g->n, i, j;
    size_t k = 0;
    uint32_t *tri = UST_NEW(a, uint32_t, 6 * (size_t)(m - 1) * (n - 1));
    if (tri == NULL) {
        return UST_ENOMEM;
    }
    for (i = 0; i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            uint32_t v = i * n + j;
            tri[k++] = v;
            tri[k++] = v + n;
            tri[k++] = v + n + 1;
            tri[k++] = v;
            tri[k++] = v + n + 1;
            tri[k++] = v + 1;
        }
    }
    memset(me, 0, sizeof *me);
    me->vertex_count = m * n;
    me->triangle_count = 2 * (m - 1) * (n - 1);
    me->pos = g->pos;
    me->tri = tri;
    return UST_OK;
}

static size_t flips_of(const ust_mesh *me, const ust_mesh_blank *b, int sigma)
{
    size_t f = 0;
    uint32_t t;
    for (t = 0; t < me->triangle_count; t++) {
        const uint32_t *v = &me->tri[3 * (size_t)t];
        ust_vec2 p = b->pos[v[0]], q = b->pos[v[1]], r = b->pos[v[2]];
        double a = 0.5 * ((double)(q.x - p.x) * (double)(r.y - p.y) -
                          (double)(q.y - p.y) * (double)(r.x - p.x));
        f += !(sigma * a > 0);
    }
    return f;
}

static void check_shape(ustt *t, ustt_shape s, uint32_t side, double p99_max)
{
    ust_grid g;
    ust_mesh me;
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    ust_diag d;
    ust_status st;
    ust_arena_mark mk = ust_arena_save(&t->out);
    CHECK_OK(ustt_shape_grid(s, side, side, &g, &t->out));
    CHECK_OK(grid_mesh(&g, &me, &t->out));
    if (ust_arena_remaining(&t->scratch) <
        ust_develop_mesh_scratch_size(me.vertex_count, me.triangle_count)) {
        ust_arena_restore(&t->out, mk);
        SKIP("arena too small");
    }
    st = ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, &d);
    if (st != UST_OK || ustt_verbose()) {
        ustt_printf("%s %u: %s %s p99 %.4g%% max %.4g%% area %.3g%% it %u cg %u\n",
                    ustt_shape_name(s), (unsigned)side, ust_status_str(st),
                    st != UST_OK ? d.msg : "", st == UST_OK ? 100 * (double)b.tri_err_p99 : 0.0,
                    st == UST_OK ? 100 * (double)b.tri_err_max : 0.0,
                    st == UST_OK ? (double)b.area_diff_pct : 0.0,
                    st == UST_OK ? (unsigned)b.iterations : 0u,
                    st == UST_OK ? (unsigned)b.cg_iterations : 0u);
    }
    CHECK_OK(st);
    CHECK(b.flipped_triangles == 0);
    CHECK(flips_of(&me, &b, 1) == 0);
    CHECK(b.components == 1 && b.loop_count == 1 && b.holes == 0);
    CHECK(ustt_near((double)b.area_diff_pct, 0, 1e-3));
    CHECK((double)b.tri_err_p99 <= p99_max);
    ust_arena_restore(&t->out, mk);
}

void test_develop_mesh_shapes(ustt *t)
{
#ifdef USTT_SLOW_TARGET
    SKIP("minutes in the soft-double Cortex-M4 emulation: run on the host and the other targets");
#endif
    check_shape(t, USTT_PLANE, 12, 1e-4);
    check_shape(t, USTT_CYLINDER, 20, 1e-3);
    check_shape(t, USTT_DOME, 30, 0.01);
    check_shape(t, USTT_SADDLE, 30, 0.01);
    check_shape(t, USTT_HOOD, 30, 0.01);
}

/* ---- Issue 16: the failure classes of the robust method, on grids ---------------------- */

#define GUARD_TEST 0.025 /* GUARD_P99 of src/develop_mesh.c */

typedef struct fcase {
    const char *file;
    double p99; /* target */
} fcase;

static const fcase fcases[4] = {{"fixtures/iges/speed.igs", 0.01},
                                {"fixtures/iges/helix_strip.igs", 0.02},
                                {"fixtures/iges/cone_closed.igs", 0.01},
                                {"fixtures/iges/degen_edge.igs", 0.01}};

static void check_fixture(ustt *t, const fcase *fc, uint32_t side)
{
    size_t len;
    const char *text;
    ust_iges doc;
    ust_nurbs_surface srf;
    ust_grid g;
    ust_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    ust_diag d;
    ust_status st;
    long si;
    uint64_t t0;
    ust_arena_mark mk = ust_arena_save(&t->out);
    if (ust_arena_remaining(&t->scratch) < ust_develop_scratch_size(side, side) ||
        ust_arena_remaining(&t->out) < ust_develop_out_size(side, side) + 4 * 1024 * 1024) {
        SKIP("arena too small");
    }
    text = ustt_load(t, fc->file, &len);
    if (text == NULL) {
        SKIP("fixtures/iges not readable here");
    }
    CHECK_OK(ust_iges_parse(text, len, &doc, &t->out, &t->scratch, NULL));
    si = ust_iges_surface_largest(&doc);
    CHECK(si >= 0);
    CHECK_OK(ust_iges_surface_get(&doc, doc.surfaces[si].de, 0, &srf, &t->out, &t->scratch,
                                  NULL));
    CHECK_OK(ust_grid_tessellate(&srf, side, side, NULL, &g, &t->out, &t->scratch, NULL));
#ifdef USTT_HOSTED
    if (ustt_verbose() && getenv("DEVMESH_BOTH") != NULL) {
        ust_mesh me;
        ust_mesh_blank mb;
        ust_arena_mark m2 = ust_arena_save(&t->out);
        CHECK_OK(grid_mesh(&g, &me, &t->out));
        st = ust_develop_mesh(&me, &o, &mb, &t->out, &t->scratch, &d);
        ustt_printf("  mesh path: %s %s p99 %.4g%% max %.4g%% it %u cg %u\n", ust_status_str(st),
                    st != UST_OK ? d.msg : "", st == UST_OK ? 100 * (double)mb.tri_err_p99 : 0.0,
                    st == UST_OK ? 100 * (double)mb.tri_err_max : 0.0,
                    st == UST_OK ? (unsigned)mb.iterations : 0u,
                    st == UST_OK ? (unsigned)mb.cg_iterations : 0u);
        ust_arena_restore(&t->out, m2);
    }
#endif
    t0 = ust_port_ticks();
    st = ust_develop(&g, &o, &b, &t->out, &t->scratch, &d);
    t0 = ust_port_ticks() - t0;
    if (st != UST_OK || ustt_verbose()) {
        ustt_printf("%s %ux%u: %.0f ms %s %s flipped %zu area %.3g%% p99 %.4g%% max %.4g%% %s\n",
                    fc->file, (unsigned)side, (unsigned)side,
                    1e3 * (double)t0 / (double)ust_port_ticks_per_sec(), ust_status_str(st),
                    st != UST_OK ? d.msg : "", st == UST_OK ? b.flipped_triangles : 0,
                    st == UST_OK ? (double)b.area_diff_pct : 0.0,
                    st == UST_OK ? 100 * (double)b.tri_err_p99 : 0.0,
                    st == UST_OK ? 100 * (double)b.tri_err_max : 0.0,
                    st == UST_OK && b.repaired ? "(fold-free mesh method)" : "");
    }
    CHECK_OK(st);
    CHECK(b.flipped_triangles == 0);
    CHECK(ustt_near((double)b.area_diff_pct, 0, 1e-3));
#ifdef UST_REAL_FLOAT
    /* float: the robust blank of degen_edge at 100 x 100 has p99 2.47%, below the guard's
     * 2.5%, and stands (double: 4.2%, polished to 0.08%) */
    CHECK((double)b.tri_err_p99 <= (fc->p99 > GUARD_TEST ? fc->p99 : GUARD_TEST));
#else
    CHECK((double)b.tri_err_p99 <= fc->p99);
#endif
    ust_arena_restore(&t->out, mk);
}

void test_develop_mesh_fixtures_40(ustt *t)
{
    int k;
#ifdef USTT_SLOW_TARGET
    SKIP("minutes in the soft-double Cortex-M4 emulation: run on the host and the other targets");
#endif
    for (k = 0; k < 4 && !t->skipped; k++) {
        check_fixture(t, &fcases[k], 40);
    }
}

/* 100 x 100: 2 to 3 s for each of the three that take the mesh method (host, loaded), so
 * only on request (UNSTAMP_TEST_BIG=1); the figures are in the README. */
void test_develop_mesh_fixtures_100(ustt *t)
{
    int k;
#ifdef USTT_HOSTED
    if (getenv("UNSTAMP_TEST_BIG") == NULL) {
        SKIP("issue 16 fixtures at 100 x 100: set UNSTAMP_TEST_BIG=1 (about 8 s)");
    }
#else
    SKIP("issue 16 fixtures at 100 x 100: host only");
#endif
    for (k = 0; k < 4 && !t->skipped; k++) {
        check_fixture(t, &fcases[k], 100);
    }
}

/* ---- Meshes by hand: holes, components, refusals ------------------------------------------ */

/* A polar ring r in [r0, r1] (nr radial x na angular vertices, the seam stitched), on the
 * sphere of radius R about (0, 0, -R0) when R > 0, else flat. Triangles counter-clockwise
 * seen from +z. */
static ust_status ring_mesh(uint32_t nr, uint32_t na, double r0, double r1, double R,
                            uint32_t voff, ust_vec3 *pos, uint32_t *tri)
{
    uint32_t i, j, k = 0;
    for (i = 0; i < nr; i++) {
        double r = r0 + (r1 - r0) * i / (nr - 1);
        for (j = 0; j < na; j++) {
            double a = 2 * 3.14159265358979323846 * j / na, z = 0;
            if (R > 0) {
                z = ust_port_sqrt(R * R - r * r);
            }
            pos[i * na + j].x = (ust_real)(r * ust_port_cos(a));
            pos[i * na + j].y = (ust_real)(r * ust_port_sin(a));
            pos[i * na + j].z = (ust_real)z;
        }
    }
    for (i = 0; i + 1 < nr; i++) {
        for (j = 0; j < na; j++) {
            uint32_t a = voff + i * na + j, b = voff + i * na + (j + 1) % na;
            uint32_t c = a + na, d = b + na;
            tri[k++] = a, tri[k++] = c, tri[k++] = d;
            tri[k++] = a, tri[k++] = d, tri[k++] = b;
        }
    }
    return UST_OK;
}

static double loop_area(const ust_mesh_blank *b, uint32_t L)
{
    double s = 0;
    uint32_t a = b->loop_start[L], e = b->loop_start[L + 1], q;
    for (q = a; q < e; q++) {
        ust_vec2 p = b->pos[b->loop_vertex[q]], r = b->pos[b->loop_vertex[q + 1 < e ? q + 1 : a]];
        s += (double)p.x * (double)r.y - (double)p.y * (double)r.x;
    }
    return 0.5 * s;
}

/* A ring (one hole): the hole stays a hole of its area (flat: exact), clockwise; the outline
 * counter-clockwise; curved: no flip, area and p99 as for a disc. */
void test_develop_mesh_hole(ustt *t)
{
    static const double R[2] = {0, 160};
    int k;
    for (k = 0; k < 2; k++) {
        uint32_t nr = 8, na = 48, nv = nr * na, nt = 2 * (nr - 1) * na, L;
        ust_vec3 *pos = UST_NEW(&t->out, ust_vec3, nv);
        uint32_t *tri = UST_NEW(&t->out, uint32_t, 3 * (size_t)nt);
        ust_mesh me;
        ust_mesh_blank b;
        ust_develop_opts o = ust_develop_opts_default();
        double hole = 0, outl = 0;
        CHECK(pos != NULL && tri != NULL);
        CHECK_OK(ring_mesh(nr, na, 40, 100, R[k], 0, pos, tri));
        memset(&me, 0, sizeof me);
        me.vertex_count = nv;
        me.triangle_count = nt;
        me.pos = pos;
        me.tri = tri;
        CHECK_OK(ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, NULL));
        CHECK(b.components == 1 && b.loop_count == 2 && b.holes == 1);
        CHECK(b.flipped_triangles == 0 && flips_of(&me, &b, 1) == 0);
        CHECK(ustt_near((double)b.area_diff_pct, 0, 1e-3));
        CHECK((double)b.tri_err_p99 <= 0.01);
        for (L = 0; L < 2; L++) {
            CHECK(b.loop_start[L + 1] - b.loop_start[L] == na);
            if (b.loop_hole[L]) {
                hole = loop_area(&b, L);
            } else {
                outl = loop_area(&b, L);
            }
        }
        CHECK(hole < 0 && outl > 0);
        if (R[k] == 0) { /* flat: the blank is the ring itself */
            double want = 0.5 * na * 40.0 * 40.0 * ust_port_sin(2 * 3.14159265358979323846 / na);
#ifdef UST_REAL_FLOAT
            CHECK_REL(-hole, want, 2e-3);
            CHECK((double)b.tri_err_max < 2e-3);
#else
            CHECK_REL(-hole, want, 1e-4);
            CHECK((double)b.tri_err_max < 1e-4);
#endif
        }
    }
}

/* A flat plate with a hole is its own blank (distances kept, not only areas): from
 * Floater's start, whose outline is an ellipse, the minimisation stopped at its Newton
 * cap 13 mm off on a 300 mm plate; a shallow part starts from its projection. */
void test_develop_mesh_flat_plate_hole(ustt *t)
{
    const uint32_t cx = 12, cy = 8, nv = (cx + 1) * (cy + 1);
    ust_vec3 *pos = UST_NEW(&t->out, ust_vec3, nv);
    uint32_t *tri = UST_NEW(&t->out, uint32_t, 6 * (size_t)cx * cy);
    uint32_t i, j, nt = 0, v;
    ust_mesh me;
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    double worst = 0;
    CHECK(pos != NULL && tri != NULL);
    for (j = 0; j <= cy; j++) {
        for (i = 0; i <= cx; i++) {
            ust_vec3 *q = &pos[j * (cx + 1) + i];
            q->x = (ust_real)(25.0 * i);
            q->y = (ust_real)(25.0 * j);
            q->z = 0;
        }
    }
    for (j = 0; j < cy; j++) {
        for (i = 0; i < cx; i++) {
            uint32_t a = j * (cx + 1) + i;
            if (i >= 4 && i < 8 && j >= 3 && j < 5) {
                continue; /* the hole: 100 x 50 mm */
            }
            tri[3 * nt] = a, tri[3 * nt + 1] = a + 1, tri[3 * nt + 2] = a + cx + 2, nt++;
            tri[3 * nt] = a, tri[3 * nt + 1] = a + cx + 2, tri[3 * nt + 2] = a + cx + 1, nt++;
        }
    }
    memset(&me, 0, sizeof me);
    me.vertex_count = nv;
    me.triangle_count = nt;
    me.pos = pos;
    me.tri = tri;
    CHECK_OK(ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, NULL));
    CHECK(b.components == 1 && b.holes == 1 && b.flipped_triangles == 0);
    CHECK(b.converged); /* its own blank: the minimum is reached, not the cap */
    for (v = 1; v < nv; v++) {
        uint32_t vi = v % (cx + 1), vj = v / (cx + 1);
        double px = (double)(pos[v].x - pos[0].x), py = (double)(pos[v].y - pos[0].y);
        double d3 = ust_port_sqrt(px * px + py * py);
        if (vi > 4 && vi < 8 && vj == 4) {
            continue; /* inside the hole: in no triangle */
        }
        double dx = (double)(b.pos[v].x - b.pos[0].x), dy = (double)(b.pos[v].y - b.pos[0].y);
        double e = ust_port_sqrt(dx * dx + dy * dy) - d3;
        worst = e < 0 ? (-e > worst ? -e : worst) : (e > worst ? e : worst);
    }
#ifdef UST_REAL_FLOAT
    CHECK(worst < 1e-3);
#else
    if (!(worst < 1e-9)) {
        ustt_printf("worst %g p99 %g\n", worst, (double)b.tri_err_p99);
    }
    CHECK(worst < 1e-9);
#endif
}

/* Two pieces: one blank each, side by side, bounding boxes apart. */
void test_develop_mesh_components(ustt *t)
{
    uint32_t nr = 5, na = 24, nv1 = nr * na, nt1 = 2 * (nr - 1) * na, v;
    ust_vec3 *pos = UST_NEW(&t->out, ust_vec3, 2 * nv1);
    uint32_t *tri = UST_NEW(&t->out, uint32_t, 6 * (size_t)nt1);
    ust_mesh me;
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    double lo[2][2] = {{1e30, 1e30}, {1e30, 1e30}}, hi[2][2] = {{-1e30, -1e30}, {-1e30, -1e30}};
    CHECK(pos != NULL && tri != NULL);
    CHECK_OK(ring_mesh(nr, na, 20, 60, 120, 0, pos, tri));
    CHECK_OK(ring_mesh(nr, na, 10, 50, 0, nv1, pos + nv1, tri + 3 * (size_t)nt1));
    memset(&me, 0, sizeof me);
    me.vertex_count = 2 * nv1;
    me.triangle_count = 2 * nt1;
    me.pos = pos;
    me.tri = tri;
    CHECK_OK(ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, NULL));
    CHECK(b.components == 2 && b.loop_count == 4 && b.holes == 2);
    CHECK(b.component[0] == 0 && b.component[nt1] == 1);
    CHECK(b.flipped_triangles == 0 && flips_of(&me, &b, 1) == 0);
    for (v = 0; v < 2 * nv1; v++) {
        int c = v < nv1 ? 0 : 1;
        lo[c][0] = lo[c][0] < (double)b.pos[v].x ? lo[c][0] : (double)b.pos[v].x;
        hi[c][0] = hi[c][0] > (double)b.pos[v].x ? hi[c][0] : (double)b.pos[v].x;
    }
    CHECK(lo[1][0] > hi[0][0]);
    (void)lo[0][1];
    (void)hi[0][1];
}

static ust_status try_mesh(ustt *t, const ust_vec3 *pos, uint32_t nv, const uint32_t *tri,
                           uint32_t nt, ust_diag *d)
{
    ust_mesh me;
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    memset(&me, 0, sizeof me);
    me.vertex_count = nv;
    me.triangle_count = nt;
    me.pos = (ust_vec3 *)(uintptr_t)pos;
    me.tri = (uint32_t *)(uintptr_t)tri;
    return ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, d);
}

/* Points of a torus (radii 100 and 30), na round the axis, nb round the tube. */
static void torus_points(uint32_t na, uint32_t nb, ust_vec3 *tp)
{
    uint32_t i, j;
    for (i = 0; i < na; i++) {
        for (j = 0; j < nb; j++) {
            double a = 6.283185307179586 * i / na, c = 6.283185307179586 * j / nb;
            double r = 100 + 30 * ust_port_cos(c);
            tp[i * nb + j].x = (ust_real)(r * ust_port_cos(a));
            tp[i * nb + j].y = (ust_real)(r * ust_port_sin(a));
            tp[i * nb + j].z = (ust_real)(30 * ust_port_sin(c));
        }
    }
}

void test_develop_mesh_refused(ustt *t)
{
    /* an octahedron: closed */
    static const ust_vec3 oct[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    static const uint32_t otri[24] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                      2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    static const ust_vec3 quad[5] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 1}};
    static const uint32_t three[9] = {0, 1, 2, 1, 0, 3, 1, 0, 4}; /* edge 0-1 thrice */
    static const uint32_t against[6] = {0, 1, 2, 0, 1, 3};         /* both 0 -> 1 */
    static const uint32_t repeat[3] = {0, 1, 1};
    static const uint32_t beyond[3] = {0, 1, 7};
    ust_diag d;
    uint32_t na = 12, nb = 8, i, j, k = 0;
    ust_vec3 *tp = UST_NEW(&t->out, ust_vec3, na * nb);
    uint32_t *tt = UST_NEW(&t->out, uint32_t, 6 * (size_t)na * nb);
    CHECK_ST(try_mesh(t, oct, 6, otri, 8, &d), UST_EDEGEN);
    CHECK(strstr(d.msg, "closed") != NULL);
    CHECK_ST(try_mesh(t, quad, 5, three, 3, &d), UST_EDEGEN);
    CHECK(strstr(d.msg, "three or more") != NULL);
    CHECK_ST(try_mesh(t, quad, 5, against, 2, &d), UST_EDEGEN);
    CHECK(strstr(d.msg, "oriented against") != NULL);
    CHECK_ST(try_mesh(t, quad, 5, repeat, 1, &d), UST_EDEGEN);
    CHECK_ST(try_mesh(t, quad, 5, beyond, 1, &d), UST_EINVAL);
    CHECK_ST(try_mesh(t, quad, 2, beyond, 1, &d), UST_EINVAL);
    /* a torus: no boundary, genus 1 */
    CHECK(tp != NULL && tt != NULL);
    torus_points(na, nb, tp);
    for (i = 0; i < na; i++) {
        for (j = 0; j < nb; j++) {
            uint32_t a = i * nb + j, b = i * nb + (j + 1) % nb, c = ((i + 1) % na) * nb + j;
            uint32_t e = ((i + 1) % na) * nb + (j + 1) % nb;
            tt[k++] = a, tt[k++] = c, tt[k++] = e;
            tt[k++] = a, tt[k++] = e, tt[k++] = b;
        }
    }
    CHECK_ST(try_mesh(t, tp, na * nb, tt, 2 * na * nb, &d), UST_EDEGEN);
    CHECK(strstr(d.msg, "closed") != NULL);
    /* the torus cut open along one circle: a tube, two loops but genus... an annulus: fine */
    {
        ust_mesh me;
        ust_mesh_blank b;
        ust_develop_opts o = ust_develop_opts_default();
        o.method = UST_DEVELOP_THESIS;
        memset(&me, 0, sizeof me);
        me.vertex_count = 4;
        me.triangle_count = 2;
        me.pos = (ust_vec3 *)(uintptr_t)quad;
        me.tri = (uint32_t *)(uintptr_t)otri;
        CHECK_ST(ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, &d), UST_EUNSUP);
        CHECK_ST(ust_develop_mesh(NULL, &o, &b, &t->out, &t->scratch, &d), UST_EINVAL);
    }
    CHECK(ust_develop_mesh_scratch_size(2, 1) == 0 && ust_develop_mesh_out_size(3, 0) == 0);
}

/* A torus with one disc cut out: a boundary but a handle, refused as such. */
void test_develop_mesh_handle(ustt *t)
{
    uint32_t na = 12, nb = 8, i, j, k = 0;
    ust_vec3 *tp = UST_NEW(&t->out, ust_vec3, na * nb);
    uint32_t *tt = UST_NEW(&t->out, uint32_t, 6 * (size_t)na * nb);
    ust_diag d;
    CHECK(tp != NULL && tt != NULL);
    torus_points(na, nb, tp);
    for (i = 0; i < na; i++) {
        for (j = 0; j < nb; j++) {
            uint32_t a = i * nb + j, b = i * nb + (j + 1) % nb, c = ((i + 1) % na) * nb + j;
            uint32_t e = ((i + 1) % na) * nb + (j + 1) % nb;
            if (i == 0 && j == 0) {
                continue; /* one cell out */
            }
            tt[k++] = a, tt[k++] = c, tt[k++] = e;
            tt[k++] = a, tt[k++] = e, tt[k++] = b;
        }
    }
    CHECK_ST(try_mesh(t, tp, na * nb, tt, k / 3, &d), UST_EDEGEN);
    CHECK(strstr(d.msg, "handles") != NULL);
}

/* Runs `run` in child arenas of exactly `need` scratch and `oneed` out bytes (it must
 * succeed), then one byte below each high-water mark (it must fail with UST_ENOMEM and
 * leave both arenas empty). run(t, ctx, out, scratch) returns the status. */
typedef ust_status (*arena_run)(ustt *t, void *ctx, ust_arena *out, ust_arena *scratch);

static void exact_capacity(ustt *t, size_t need, size_t oneed, arena_run run, void *ctx)
{
    size_t hw, ohw;
    ust_arena s2, o2;
    void *sb = ust_arena_alloc(&t->out, need), *ob = ust_arena_alloc(&t->out, oneed);
    CHECK(sb != NULL && ob != NULL);
    ust_arena_init(&s2, sb, need);
    ust_arena_init(&o2, ob, oneed);
    CHECK_OK(run(t, ctx, &o2, &s2));
    hw = ust_arena_high_water(&s2);
    ohw = ust_arena_high_water(&o2);
    CHECK(hw <= need && ohw <= oneed && s2.used == 0);
    ust_arena_init(&s2, sb, hw - 1);
    ust_arena_init(&o2, ob, oneed);
    CHECK_ST(run(t, ctx, &o2, &s2), UST_ENOMEM);
    CHECK(s2.used == 0 && o2.used == 0);
    ust_arena_init(&s2, sb, need);
    ust_arena_init(&o2, ob, ohw - 1);
    CHECK_ST(run(t, ctx, &o2, &s2), UST_ENOMEM);
    CHECK(s2.used == 0 && o2.used == 0);
    /* hand the buffers back whole (see test_develop_exact_capacity) */
    ust_arena_init(&s2, sb, need);
    ust_arena_init(&o2, ob, oneed);
    (void)ust_arena_alloc(&s2, s2.cap);
    (void)ust_arena_alloc(&o2, o2.cap);
}

static ust_status mesh_in(ustt *t, void *ctx, ust_arena *out, ust_arena *scratch)
{
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    (void)t;
    return ust_develop_mesh((const ust_mesh *)ctx, &o, &b, out, scratch, NULL);
}

/* Memory: exactly the *_size() bytes suffice, one below the high-water mark fails cleanly. */
static ust_status run_mesh(ustt *t, void *ctx)
{
    const ust_mesh *me = (const ust_mesh *)ctx;
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    return ust_develop_mesh(me, &o, &b, &t->out, &t->scratch, NULL);
}

void test_develop_mesh_memory(ustt *t)
{
    uint32_t nr = 5, na = 16, nv = nr * na, nt = 2 * (nr - 1) * na;
    ust_vec3 *pos = UST_NEW(&t->out, ust_vec3, nv);
    uint32_t *tri = UST_NEW(&t->out, uint32_t, 3 * (size_t)nt);
    ust_mesh me;
    CHECK(pos != NULL && tri != NULL);
    CHECK_OK(ring_mesh(nr, na, 30, 70, 150, 0, pos, tri));
    memset(&me, 0, sizeof me);
    me.vertex_count = nv;
    me.triangle_count = nt;
    me.pos = pos;
    me.tri = tri;
    exact_capacity(t, ust_develop_mesh_scratch_size(nv, nt), ust_develop_mesh_out_size(nv, nt),
                   mesh_in, &me);
    if (t->failed) {
        return;
    }
    CHECK_FAULT_WALK(run_mesh, &me);
}

/* The guarantee's own memory: a grid that folds (the helical strip) develops in exactly
 * ust_develop_scratch_size() bytes, one below the high-water mark fails cleanly, and every
 * failing allocation on the way is a clean UST_ENOMEM. */
typedef struct gctx {
    const ust_grid *g;
} gctx;

static ust_status grid_in(ustt *t, void *ctx, ust_arena *out, ust_arena *scratch)
{
    const gctx *c = (const gctx *)ctx;
    ust_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    (void)t;
    return ust_develop(c->g, &o, &b, out, scratch, NULL);
}

static ust_status run_grid(ustt *t, void *ctx)
{
    const gctx *c = (const gctx *)ctx;
    ust_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    return ust_develop(c->g, &o, &b, &t->out, &t->scratch, NULL);
}

void test_develop_mesh_guard_memory(ustt *t)
{
    size_t len;
    const char *text = ustt_load(t, "fixtures/iges/helix_strip.igs", &len);
    ust_iges doc;
    ust_nurbs_surface srf;
    ust_grid g;
    ust_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    gctx gc;
    uint32_t m = 12, n = 16;
#ifdef USTT_SLOW_TARGET
    SKIP("minutes in the soft-double Cortex-M4 emulation: run on the host and the other targets");
#endif
    if (text == NULL) {
        SKIP("fixtures/iges not readable here");
    }
    CHECK_OK(ust_iges_parse(text, len, &doc, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_iges_surface_get(&doc, doc.surfaces[ust_iges_surface_largest(&doc)].de, 0,
                                  &srf, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_grid_tessellate(&srf, m, n, NULL, &g, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_develop(&g, &o, &b, &t->out, &t->scratch, NULL));
    CHECK(b.repaired && b.flipped_triangles == 0);
    gc.g = &g;
    exact_capacity(t, ust_develop_scratch_size(m, n), ust_develop_out_size(m, n), grid_in, &gc);
    if (t->failed) {
        return;
    }
    gc.g = &g;
    CHECK_FAULT_WALK(run_grid, &gc);
}

/* Issue 15's memory target: at most 128 arena bytes per triangle (out + scratch high
 * water of the call) on a mesh without holes; the documented sizes hold the high water. */
void test_develop_mesh_peak_per_triangle(ustt *t)
{
    ust_grid g;
    ust_mesh me;
    ust_mesh_blank b;
    ust_develop_opts o = ust_develop_opts_default();
    ust_arena_mark mk = ust_arena_save(&t->out);
    size_t o0, ohw, shw;
    double bpt;
    CHECK_OK(ustt_shape_grid(USTT_HOOD, 30, 30, &g, &t->out));
    CHECK_OK(grid_mesh(&g, &me, &t->out));
    if (ust_arena_remaining(&t->scratch) <
            ust_develop_mesh_scratch_size(me.vertex_count, me.triangle_count) ||
        ust_arena_remaining(&t->out) <
            ust_develop_mesh_out_size(me.vertex_count, me.triangle_count)) {
        ust_arena_restore(&t->out, mk);
        SKIP("arena too small");
    }
    ust_arena_reset_high_water(&t->out);
    ust_arena_reset_high_water(&t->scratch);
    o0 = ust_arena_high_water(&t->out);
    CHECK_OK(ust_develop_mesh(&me, &o, &b, &t->out, &t->scratch, NULL));
    ohw = ust_arena_high_water(&t->out) - o0;
    shw = ust_arena_high_water(&t->scratch) - t->scratch.used;
    bpt = (double)(ohw + shw) / (double)me.triangle_count;
    if (ustt_verbose()) {
        ustt_printf("develop mesh hood 30x30: %.1f arena bytes per triangle\n", bpt);
    }
    CHECK(b.flipped_triangles == 0);
    CHECK(bpt <= 128);
    CHECK(ohw <= ust_develop_mesh_out_size(me.vertex_count, me.triangle_count));
    CHECK(shw <= ust_develop_mesh_scratch_size(me.vertex_count, me.triangle_count));
    ust_arena_restore(&t->out, mk);
}
