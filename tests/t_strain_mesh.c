/* Strains, Gaussian map, writers and verdict of a mesh (ust_strain_compute_mesh and
 * friends): the same answers as the grid path, zero strain on developable parts.
 * SPDX-License-Identifier: MIT
 */
#include "test.h"
#include "support/shapes.h"
#include "support/fault.h"
#include "support/bufcheck.h"

#define PI 3.14159265358979323846

/* TOL_DEVMESH: the largest equivalent strain of a developable polyhedral part (every
 * strip between two rulings is planar, so an exact development exists) developed by
 * ust_develop_mesh: what is left is the minimiser's stopping point and rounding.
 * Measured (21 x 21 cylinder, 31 x 9 bent plate): double 2.3e-5 and 3.0e-5, float 3.0e-4
 * and 2.2e-4 (the float minimiser stops earlier, on float area rounding). The bound
 * for sheet-metal parts, 1e-3, in float; ten times tighter in double. */
#ifdef UST_REAL_FLOAT
#define TOL_DEVMESH 1e-3
#else
#define TOL_DEVMESH 1e-4
#endif

static double dabs(double x)
{
    return x < 0 ? -x : x;
}

/* A grid shape as a mesh with face id `face` and (u, v). */
static void shape_mesh(ustt *t, ustt_shape s, uint32_t m, uint32_t n, uint32_t face,
                       ust_grid *g, ust_mesh *me, int *ok)
{
    *ok = 0;
    if (ustt_shape_grid(s, m, n, g, &t->out) != UST_OK) {
        return;
    }
    if (ust_mesh_from_grid(g, face, UST_MESH_WITH_UV, me, &t->out, NULL) != UST_OK) {
        return;
    }
    *ok = 1;
}

static int same_extreme(const ust_strain_extreme *a, const ust_strain_extreme *b)
{
    return a->tri == b->tri && a->value == b->value;
}

/* The mesh of a grid gives the grid's field: triangle values bit for bit, the statistics
 * too, the vertex averages where the grid shares none; the face id on every extreme. */
static void check_matches_grid(ustt *t, ustt_shape s, uint32_t side)
{
    ust_grid g;
    ust_mesh me;
    ust_blank b;
    ust_strain_field fg, fm;
    ust_strain_verdict vg, vm;
    ust_material mat;
    ust_flc flc;
    ust_develop_opts o = ust_develop_opts_default();
    size_t k, shared = 0;
    int ok;
    double du = 0;
    shape_mesh(t, s, side, side, 7, &g, &me, &ok);
    CHECK(ok);
    CHECK_OK(ust_develop(&g, &o, &b, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_strain_compute(&g, b.pos, &fg, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_strain_compute_mesh(&me, b.pos, &fm, &t->out, &t->scratch, NULL));
    CHECK(fm.tri_count == fg.tri_count && fm.vertex_count == fg.vertex_count);
    CHECK(fm.m == 0 && fm.tri == me.tri && fm.tface == me.tface);
    CHECK(memcmp(fm.major, fg.major, fg.tri_count * sizeof(ust_real)) == 0);
    CHECK(memcmp(fm.minor, fg.minor, fg.tri_count * sizeof(ust_real)) == 0);
    CHECK(memcmp(fm.theta, fg.theta, fg.tri_count * sizeof(ust_real)) == 0);
    CHECK(memcmp(fm.area, fg.area, fg.tri_count * sizeof(ust_real)) == 0);
    CHECK(memcmp(fm.flags, fg.flags, fg.tri_count) == 0);
    CHECK(fm.stats.valid_count == fg.stats.valid_count);
    CHECK(fm.stats.zero_part_count == fg.stats.zero_part_count);
    CHECK(fm.stats.area_part == fg.stats.area_part);
    CHECK(fm.stats.equivalent_mean == fg.stats.equivalent_mean);
    CHECK(same_extreme(&fm.stats.major_max, &fg.stats.major_max));
    CHECK(same_extreme(&fm.stats.minor_min, &fg.stats.minor_min));
    CHECK(same_extreme(&fm.stats.equivalent_max, &fg.stats.equivalent_max));
    CHECK(same_extreme(&fm.stats.thinning_max, &fg.stats.thinning_max));
    CHECK(fm.stats.equivalent_max.face == 7 && fg.stats.equivalent_max.face == UST_MESH_NO_FACE);
    /* (u, v) of the mesh extreme is the mean of its vertices' (u, v): the grid's centroid
     * to rounding. */
    du = dabs((double)fm.stats.equivalent_max.u - (double)fg.stats.equivalent_max.u) +
         dabs((double)fm.stats.equivalent_max.v - (double)fg.stats.equivalent_max.v);
    CHECK(du <= 1e-5 * (1.0 + dabs((double)g.u1) + dabs((double)g.v1)));
    for (k = 0; k < fg.vertex_count; k++) {
        if (fm.vvalid[k] != fg.vvalid[k] || fm.vmajor[k] != fg.vmajor[k] ||
            fm.vminor[k] != fg.vminor[k] || fm.vequivalent[k] != fg.vequivalent[k]) {
            shared++;
        }
    }
    if ((g.flags & (UST_GRID_SEAM_U | UST_GRID_SEAM_V | UST_GRID_COLLAPSED_U0 |
                    UST_GRID_COLLAPSED_U1 | UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1)) ==
        0) {
        CHECK(shared == 0);
    } else {
        /* Only seam and pole vertices, at most the outer rows and columns, differ. */
        CHECK(shared > 0 && shared <= 2 * (size_t)(g.m + g.n));
    }
    CHECK_OK(ust_material_find("DC04", &mat));
    CHECK_OK(ust_flc_init(&mat, UST_FLC_MARGIN_DEFAULT, &flc, NULL));
    CHECK_OK(ust_strain_classify(&fg, &flc, &vg, &t->out, NULL));
    CHECK_OK(ust_strain_classify(&fm, &flc, &vm, &t->out, NULL));
    CHECK(vm.worst_tri == vg.worst_tri && vm.worst_ratio == vg.worst_ratio);
    CHECK(memcmp(vm.zone, vg.zone, fg.tri_count) == 0);
    CHECK(vm.worst_face == 7 && vg.worst_face == UST_MESH_NO_FACE);
    if (ustt_verbose()) {
        ustt_printf("%s %u: mesh == grid, %lu vertices shared by seam/pole, worst tri %lu\n",
                    ustt_shape_name(s), (unsigned)side, (unsigned long)shared,
                    (unsigned long)vm.worst_tri);
    }
}

void test_strain_mesh_matches_grid(ustt *t)
{
    check_matches_grid(t, USTT_HOOD, 25);
}

void test_strain_mesh_matches_grid_pole(ustt *t)
{
    check_matches_grid(t, USTT_CUP, 21);
}

/* The Gaussian map of the mesh of a grid is the grid's. */
void test_vis_gmap_mesh_matches_grid(ustt *t)
{
    ust_grid g;
    ust_mesh me;
    ust_gmap a, b;
    int ok;
    shape_mesh(t, USTT_CUP, 21, 21, 3, &g, &me, &ok);
    CHECK(ok);
    CHECK(ust_vis_gmap_mesh_out_size(&me) == ust_vis_gmap_grid_out_size(&g));
    CHECK_OK(ust_vis_gmap_grid(&g, UST_VIS_OUTWARD, &a, &t->out, NULL));
    CHECK_OK(ust_vis_gmap_mesh(&me, UST_VIS_OUTWARD, &b, &t->out, NULL));
    CHECK(a.count == b.count && a.skipped == b.skipped && a.skipped > 0);
    CHECK(a.total_area == b.total_area);
    CHECK(memcmp(a.n, b.n, a.count * sizeof(ust_vec3)) == 0);
    CHECK(memcmp(a.src, b.src, a.count * sizeof(uint32_t)) == 0);
    CHECK_OK(ust_vis_gmap_mesh(&me, UST_VIS_INWARD, &b, &t->out, NULL));
    CHECK(b.n[0].z == -a.n[0].z);
}

/* A bent plate: flat 50, a 90 degree bend of radius 10, flat 40, 60 wide, rulings along
 * y; ns nodes along the developed length (not on the tangent lines: every strip between
 * two rulings is planar all the same). Face ids: 1 flat, 2 bend, 3 flat, by the centroid. */
static int bent_plate(ustt *t, uint32_t ns, uint32_t nw, ust_mesh *me, double *length)
{
    const double f1 = 50, r = 10, f2 = 40, w = 60, bend = r * PI / 2;
    double L = f1 + bend + f2;
    uint32_t i, j, k = 0, V = ns * nw, T = 2 * (ns - 1) * (nw - 1);
    ust_vec3 *pos = UST_NEW(&t->out, ust_vec3, V);
    uint32_t *tri = UST_NEW(&t->out, uint32_t, 3 * (size_t)T);
    uint32_t *tface = UST_NEW(&t->out, uint32_t, T);
    if (pos == NULL || tri == NULL || tface == NULL) {
        return 0;
    }
    for (i = 0; i < ns; i++) {
        double s = L * i / (ns - 1), x, z;
        if (s <= f1) {
            x = s - f1;
            z = 0;
        } else if (s <= f1 + bend) {
            double a = (s - f1) / r;
            x = r * ust_port_sin(a);
            z = r - r * ust_port_cos(a);
        } else {
            x = r;
            z = r + (s - f1 - bend);
        }
        for (j = 0; j < nw; j++) {
            pos[i * nw + j].x = (ust_real)x;
            pos[i * nw + j].y = (ust_real)(w * j / (nw - 1));
            pos[i * nw + j].z = (ust_real)z;
        }
    }
    for (i = 0; i + 1 < ns; i++) {
        double sc = L * (i + 0.5) / (ns - 1);
        uint32_t face = sc < f1 ? 1u : sc < f1 + bend ? 2u : 3u;
        for (j = 0; j + 1 < nw; j++) {
            uint32_t v = i * nw + j;
            tri[3 * k] = v;
            tri[3 * k + 1] = v + nw;
            tri[3 * k + 2] = v + nw + 1;
            tface[k++] = face;
            tri[3 * k] = v;
            tri[3 * k + 1] = v + nw + 1;
            tri[3 * k + 2] = v + 1;
            tface[k++] = face;
        }
    }
    memset(me, 0, sizeof *me);
    me->vertex_count = V;
    me->triangle_count = T;
    me->pos = pos;
    me->tri = tri;
    me->tface = tface;
    *length = L;
    return 1;
}

static void develop_and_strain(ustt *t, const ust_mesh *me, ust_mesh_blank *b,
                               ust_strain_field *f, int *ok)
{
    ust_develop_opts o = ust_develop_opts_default();
    *ok = 0;
    if (ust_arena_remaining(&t->scratch) <
        ust_develop_mesh_scratch_size(me->vertex_count, me->triangle_count)) {
        *ok = -1;
        return;
    }
    if (ust_develop_mesh(me, &o, b, &t->out, &t->scratch, NULL) != UST_OK) {
        return;
    }
    if (ust_strain_compute_mesh(me, b->pos, f, &t->out, &t->scratch, NULL) != UST_OK) {
        return;
    }
    *ok = 1;
}

void test_strain_mesh_developable(ustt *t)
{
    ust_grid g;
    ust_mesh cyl, plate;
    ust_mesh_blank b;
    ust_strain_field f;
    double L;
    int ok;
#ifdef USTT_SLOW_TARGET
    SKIP("half a minute in the soft-double Cortex-M4 emulation: run on the host and the "
         "other targets");
#endif
    shape_mesh(t, USTT_CYLINDER, 21, 21, 0, &g, &cyl, &ok);
    CHECK(ok);
    develop_and_strain(t, &cyl, &b, &f, &ok);
    if (ok < 0) {
        SKIP("arena too small");
    }
    CHECK(ok == 1);
    CHECK(f.stats.valid_count == f.tri_count && b.flipped_triangles == 0);
    if (ustt_verbose()) {
        ustt_printf("cylinder mesh: max equivalent %.3g, thinning [%.3g, %.3g]\n",
                    (double)f.stats.equivalent_max.value, (double)f.stats.thinning_min.value,
                    (double)f.stats.thinning_max.value);
    }
    CHECK((double)f.stats.equivalent_max.value <= TOL_DEVMESH);
    CHECK(f.stats.equivalent_max.face == 0);

    CHECK(bent_plate(t, 31, 9, &plate, &L));
    develop_and_strain(t, &plate, &b, &f, &ok);
    CHECK(ok == 1);
    CHECK(f.stats.valid_count == f.tri_count && b.flipped_triangles == 0);
    if (ustt_verbose()) {
        ustt_printf("bent plate mesh: max equivalent %.3g on face %u, blank %.4f x %.4f "
                    "(flat length %.4f by chords)\n",
                    (double)f.stats.equivalent_max.value,
                    (unsigned)f.stats.equivalent_max.face,
                    (double)(b.bbox_max.x - b.bbox_min.x),
                    (double)(b.bbox_max.y - b.bbox_min.y), L);
    }
    CHECK((double)f.stats.equivalent_max.value <= TOL_DEVMESH);
    CHECK(f.stats.equivalent_max.face >= 1 && f.stats.equivalent_max.face <= 3);
    CHECK(f.stats.equivalent_max.u == 0); /* no (u, v) in this mesh */
}

/* A spherical cap developed with its area kept: sheared, stretched along the radius and
 * compressed around it (e1 > 0 > e2, e1 + e2 ~ 0), the more the farther from the top. */
void test_strain_mesh_dome_signs(ustt *t)
{
    ust_grid g;
    ust_mesh me;
    ust_mesh_blank b;
    ust_strain_field f;
    uint32_t k, counted = 0, pattern = 0, radial = 0;
    double inner = 0, outer = 0;
    uint32_t ni = 0, no = 0;
    ust_vec2 c = {0, 0};
    int ok;
#ifdef USTT_SLOW_TARGET
    SKIP("half a minute in the soft-double Cortex-M4 emulation: run on the host and the "
         "other targets");
#endif
    shape_mesh(t, USTT_DOME, 21, 21, 5, &g, &me, &ok);
    CHECK(ok);
    develop_and_strain(t, &me, &b, &f, &ok);
    if (ok < 0) {
        SKIP("arena too small");
    }
    CHECK(ok == 1);
    CHECK(f.stats.valid_count == f.tri_count);
    c = b.pos[10 * 21 + 10]; /* the top of the dome in the blank */
    for (k = 0; k < me.triangle_count; k++) {
        const uint32_t *v = &me.tri[3 * (size_t)k];
        double px = ((double)me.pos[v[0]].x + (double)me.pos[v[1]].x +
                     (double)me.pos[v[2]].x) / 3;
        double py = ((double)me.pos[v[0]].y + (double)me.pos[v[1]].y +
                     (double)me.pos[v[2]].y) / 3;
        double bx = ((double)b.pos[v[0]].x + (double)b.pos[v[1]].x + (double)b.pos[v[2]].x) /
                        3 - (double)c.x;
        double by = ((double)b.pos[v[0]].y + (double)b.pos[v[1]].y + (double)b.pos[v[2]].y) /
                        3 - (double)c.y;
        double r = ust_port_sqrt(px * px + py * py), e1 = f.major[k], e2 = f.minor[k];
        double eq = (double)ust_strain_equivalent(f.major[k], f.minor[k]);
        if (r < 20) {
            inner += eq;
            ni++;
        } else if (r > 55) {
            outer += eq;
            no++;
        }
        if (r < 30) {
            continue;
        }
        counted++;
        pattern += e1 > 0 && e2 < 0 && dabs(e1 + e2) < 0.2 * e1;
        /* The major direction in the blank against the radius from the top. */
        radial += dabs(ust_port_cos((double)f.theta[k]) * bx +
                       ust_port_sin((double)f.theta[k]) * by) >
                  0.9 * ust_port_sqrt(bx * bx + by * by);
    }
    if (ustt_verbose()) {
        ustt_printf("dome mesh: %u of %u outer triangles e1 > 0 > e2, %u radial; mean "
                    "equivalent inner %.3g outer %.3g; max %.3g\n",
                    (unsigned)pattern, (unsigned)counted, (unsigned)radial,
                    inner / (ni ? ni : 1), outer / (no ? no : 1),
                    (double)f.stats.equivalent_max.value);
    }
    CHECK(counted > 100 && ni > 0 && no > 0);
    CHECK(pattern >= counted * 95 / 100);
    CHECK(radial >= counted * 80 / 100);
    CHECK(outer / no > 3 * (inner / ni));
    CHECK(f.stats.equivalent_max.face == 5);
}

/* ---- Hostile input --------------------------------------------------------------------- */

void test_strain_mesh_errors(ustt *t)
{
    ust_vec3 pos[5] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {10, 10, 0}, {0, 0, 0}};
    ust_vec2 bl[5] = {{0, 0}, {10, 0}, {0, 10}, {10, 10}, {0, 0}};
    uint32_t tri[12] = {0, 1, 2, 1, 3, 2, 0, 0, 1, 0, 1, 4};
    ust_mesh me;
    ust_strain_field f, keep;
    ust_gmap gm;
    ust_diag d;
    size_t used;
    memset(&me, 0, sizeof me);
    me.vertex_count = 5;
    me.triangle_count = 4;
    me.pos = pos;
    me.tri = tri;
    memset(&keep, 0x5a, sizeof keep);
    f = keep;
    used = t->out.used;
    CHECK_ST(ust_strain_compute_mesh(NULL, bl, &f, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK_ST(ust_strain_compute_mesh(&me, NULL, &f, &t->out, &t->scratch, &d), UST_EINVAL);
    me.tri = NULL;
    CHECK_ST(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d), UST_EINVAL);
    me.tri = tri;
    me.triangle_count = 0;
    CHECK_ST(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d), UST_EINVAL);
    me.triangle_count = 4;
    tri[5] = 5; /* out of range */
    CHECK_ST(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK(strstr(d.msg, "triangle 1") != NULL);
    CHECK_ST(ust_vis_gmap_mesh(&me, UST_VIS_OUTWARD, &gm, &t->out, &d), UST_EINVAL);
    tri[5] = 2;
    me.triangle_count = UST_MESH_MAX + 1u;
    CHECK_ST(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d), UST_ELIMIT);
    CHECK(ust_strain_mesh_out_size(3, UST_MESH_MAX + 1u) == 0);
    me.triangle_count = 4;
    CHECK(memcmp(&f, &keep, sizeof f) == 0 && t->out.used == used);

    /* A repeated vertex and a zero-area triangle are flagged, not errors; a turned-over
     * blank triangle is flipped; a NaN is non-finite. */
    CHECK_OK(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d));
    CHECK(f.stats.valid_count == 2 && f.stats.zero_part_count == 2);
    CHECK(f.flags[2] == UST_STRAIN_ZERO_PART && f.flags[3] == UST_STRAIN_ZERO_PART);
    CHECK(f.major[2] == 0 && f.stats.equivalent_max.tri <= 1);
    bl[3].x = -10; /* one of the two triangles is against the blank's orientation */
    bl[3].y = -10;
    CHECK_OK(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d));
    CHECK(f.stats.flipped_count + f.stats.zero_blank_count == 1);
    bl[3].x = 10;
    bl[3].y = 10;
    {
        volatile double zero = 0.0;
        pos[3].z = (ust_real)(zero / zero);
    }
    CHECK_OK(ust_strain_compute_mesh(&me, bl, &f, &t->out, &t->scratch, &d));
    CHECK(f.stats.nonfinite_count == 1 && f.flags[1] == UST_STRAIN_NONFINITE);
    CHECK(f.major[1] == 0);
    CHECK_ST(ust_vis_gmap_mesh(&me, UST_VIS_OUTWARD, &gm, &t->out, &d), UST_ERANGE);
    CHECK(strstr(d.msg, "vertex 3") != NULL);
    pos[3].z = 0;
    /* Every triangle degenerate: no Gaussian map. */
    {
        uint32_t degen[6] = {0, 0, 1, 0, 1, 4};
        ust_mesh dm = me;
        dm.tri = degen;
        dm.triangle_count = 2;
        CHECK_ST(ust_vis_gmap_mesh(&dm, UST_VIS_OUTWARD, &gm, &t->out, &d), UST_EDEGEN);
    }
}

typedef struct mesh_ctx {
    ust_mesh me;
    ust_vec2 *b;
    ust_strain_field f;
} mesh_ctx;

static ust_status call_compute_mesh(ustt *t, void *ctx)
{
    mesh_ctx *c = (mesh_ctx *)ctx;
    return ust_strain_compute_mesh(&c->me, c->b, &c->f, &t->out, &t->scratch, NULL);
}

static ust_status call_gmap_mesh(ustt *t, void *ctx)
{
    mesh_ctx *c = (mesh_ctx *)ctx;
    ust_gmap gm;
    return ust_vis_gmap_mesh(&c->me, UST_VIS_OUTWARD, &gm, &t->out, NULL);
}

/* The documented sizes are exact, and every failing allocation leaves the arenas. */
void test_strain_mesh_sizes(ustt *t)
{
    /* from the test's arena, not static: the M4's RAM has no 80 KB to spare */
    const size_t bo_cap = 1u << 16, bs_cap = 1u << 14;
    unsigned char *bo = (unsigned char *)ust_arena_alloc(&t->out, bo_cap);
    unsigned char *bs = (unsigned char *)ust_arena_alloc(&t->out, bs_cap);
    ust_grid g;
    mesh_ctx c;
    ust_arena out, scr;
    size_t so, ss, k;
    int ok;
    shape_mesh(t, USTT_PLANE, 9, 7, 1, &g, &c.me, &ok);
    CHECK(ok);
    c.b = UST_NEW(&t->out, ust_vec2, c.me.vertex_count);
    CHECK(c.b != NULL);
    for (k = 0; k < c.me.vertex_count; k++) {
        c.b[k].x = g.pos[k].x;
        c.b[k].y = g.pos[k].y;
    }
    so = ust_strain_mesh_out_size(c.me.vertex_count, c.me.triangle_count);
    ss = ust_strain_mesh_scratch_size(c.me.vertex_count);
    CHECK(so == ust_strain_out_size(9, 7) && ss == ust_strain_scratch_size(9, 7));
    CHECK(bo != NULL && bs != NULL && so <= bo_cap && ss <= bs_cap);
    ust_arena_init(&out, bo, so);
    ust_arena_init(&scr, bs, ss);
    CHECK_OK(ust_strain_compute_mesh(&c.me, c.b, &c.f, &out, &scr, NULL));
    CHECK(out.used == so && scr.used == 0);
    ust_arena_init(&out, bo, so - 1);
    ust_arena_init(&scr, bs, ss);
    CHECK_ST(ust_strain_compute_mesh(&c.me, c.b, &c.f, &out, &scr, NULL), UST_ENOMEM);
    CHECK(out.used == 0 && scr.used == 0);
    ust_arena_init(&out, bo, so);
    ust_arena_init(&scr, bs, ss - 1);
    CHECK_ST(ust_strain_compute_mesh(&c.me, c.b, &c.f, &out, &scr, NULL), UST_ENOMEM);
    CHECK(out.used == 0 && scr.used == 0);
    CHECK_FAULT_WALK(call_compute_mesh, &c);
    CHECK_FAULT_WALK(call_gmap_mesh, &c);
}

/* ---- Writers and verdict ------------------------------------------------------------- */

void test_strain_mesh_writers(ustt *t)
{
    ust_grid g;
    ust_mesh me;
    ust_vec2 *b;
    ust_strain_field f, fg;
    ust_strain_verdict v;
    ust_material mat;
    ust_flc flc;
    ust_bufwriter w;
    unsigned char *buf;
    const size_t cap = 1 << 15;
    uint32_t label[8] = {0, 0, 0, 0, 0, 0, 0, 1234};
    size_t k;
    int ok;
    shape_mesh(t, USTT_PLANE, 3, 3, 7, &g, &me, &ok);
    CHECK(ok);
    b = UST_NEW(&t->out, ust_vec2, 9);
    buf = (unsigned char *)ust_arena_alloc(&t->out, cap);
    CHECK(b != NULL && buf != NULL);
    for (k = 0; k < 9; k++) {
        b[k].x = (ust_real)((double)g.pos[k].x / 1.1);
        b[k].y = (ust_real)((double)g.pos[k].y / 1.1);
    }
    me.tface[3] = UST_MESH_NO_FACE;
    CHECK_OK(ust_strain_compute_mesh(&me, b, &f, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_strain_compute(&g, b, &fg, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_material_find("DC04", &mat));
    CHECK_OK(ust_flc_init(&mat, UST_FLC_MARGIN_DEFAULT, &flc, NULL));
    CHECK_OK(ust_strain_classify(&f, &flc, &v, &t->out, NULL));
    {
        ust_real u, vv;
        uint32_t face;
        CHECK(ust_strain_tri_locate(&f, 0, &u, &vv, &face) && face == 7);
        CHECK(!ust_strain_tri_locate(&f, 3, &u, &vv, &face) && face == UST_MESH_NO_FACE);
        CHECK(u == 0 && vv == 0);
        CHECK(!ust_strain_tri_locate(&f, SIZE_MAX, &u, &vv, &face));
        CHECK(ust_strain_tri_locate(&fg, 3, &u, &vv, &face) && face == UST_MESH_NO_FACE);
    }

    ust_bufwriter_init(&w, buf, cap);
    CHECK_OK(ust_strain_write_vtk_mesh(&me, NULL, &f, &v, label, 8, false,
                                       ust_bufwriter_write, &w));
    CHECK(ustt_buf_contains(&w, "\nASCII\nDATASET POLYDATA\nPOINTS 9 float\n"));
    CHECK(ustt_buf_contains(&w, "\nPOLYGONS 8 32\n3 0 3 4\n3 0 4 1\n"));
    CHECK(ustt_buf_contains(&w, "\nSCALARS zone int 1\n"));
    CHECK(ustt_buf_contains(&w, "\nSCALARS face_id int 1\nLOOKUP_TABLE default\n"
                                "1234\n1234\n1234\n-1\n"));
    CHECK(ustt_buf_contains(&w, "\nPOINT_DATA 9\n"));
    ust_bufwriter_init(&w, buf, cap);
    CHECK_OK(ust_strain_write_vtk_mesh(&me, b, &f, NULL, NULL, 0, true, ust_bufwriter_write,
                                       &w));
    CHECK(ustt_buf_contains(&w, "\nBINARY\n") && ustt_buf_contains(&w, "blank"));
    CHECK(!ustt_buf_contains(&w, "zone"));
    CHECK(ustt_buf_contains(&w, "\nSCALARS face_id int 1\n"));

    ust_bufwriter_init(&w, buf, cap);
    CHECK_OK(ust_strain_write_csv_mesh(&me, &f, &v, label, 8, ust_bufwriter_write, &w));
    CHECK(ustt_buf_contains(&w, "triangle,face,x,y,z,u,v,major,minor,thickness_strain,equivalent,"
                       "thinning,theta_deg,area_mm2,flc_ratio,zone,status\n0,1234,"));
    CHECK(ustt_buf_contains(&w, "\n3,,"));
    CHECK(ustt_buf_contains(&w, ",ok\n"));
    ust_bufwriter_init(&w, buf, cap);
    CHECK_OK(ust_strain_write_csv_mesh(&me, &f, NULL, NULL, 0, ust_bufwriter_write, &w));
    CHECK(ustt_buf_contains(&w, "\n0,7,"));
    /* A field that is not the mesh's, or the mesh field to the grid writer: refused. */
    CHECK_ST(ust_strain_write_csv_mesh(&me, &fg, NULL, NULL, 0, ust_bufwriter_write, &w),
             UST_EINVAL);
    CHECK_ST(ust_strain_write_csv(&g, &f, NULL, ust_bufwriter_write, &w), UST_EINVAL);
    CHECK_ST(ust_strain_write_vtk(&g, NULL, &f, NULL, ust_bufwriter_write, &w), UST_EINVAL);
}

/* The verdict of a whole part from a mesh blank: the same checks as a grid blank. */
void test_assess_mesh_blank(ustt *t)
{
    ust_mesh_blank mb;
    ust_assess_input in;
    ust_assessment a;
    memset(&mb, 0, sizeof mb);
    memset(&in, 0, sizeof in);
    mb.area_3d = 1000;
    mb.tri_err_p99 = (ust_real)0.001;
    mb.converged = true;
    in.mesh_blank = &mb;
    in.true_area = 1000;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(a.reliable && a.warning_count == 0);
    CHECK(a.flags == (UST_ASSESS_METHOD_OK | UST_ASSESS_NO_FLIPPED | UST_ASSESS_AREA_OK |
                      UST_ASSESS_GRID_OK));
    mb.flipped_triangles = 3;
    mb.tri_err_p99 = (ust_real)0.05;
    in.true_area = 1100;
    CHECK_OK(ust_assess(&in, NULL, &a, NULL));
    CHECK(!a.reliable && a.warning_count == 3);
    CHECK(a.warnings[0].code == UST_AW_FLIPPED && a.warnings[0].count == 3);
    CHECK(a.warnings[1].code == UST_AW_AREA_P99);
    CHECK(a.warnings[2].code == UST_AW_GRID_MISS);
}

/* Per-face strains add up to the whole part's, and the worst face holds the worst. */
void test_strain_mesh_face_stats(ustt *t)
{
    ust_grid g;
    ust_mesh me;
    ust_blank b;
    ust_strain_field f, fg;
    ust_strain_verdict v;
    ust_strain_face_stat fs[4], keep[4];
    ust_material mat;
    ust_flc flc;
    ust_develop_opts o = ust_develop_opts_default();
    size_t k, none = 99, tris = 0, best = 0, worst = 0;
    double area = 0;
    int ok;
    shape_mesh(t, USTT_HOOD, 11, 9, 0, &g, &me, &ok);
    CHECK(ok);
    for (k = 0; k < me.triangle_count; k++) {
        me.tface[k] = (uint32_t)(k % 3);
    }
    me.tface[5] = UST_MESH_NO_FACE;
    me.tface[6] = 7; /* beyond face_count */
    CHECK_OK(ust_develop(&g, &o, &b, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_strain_compute_mesh(&me, b.pos, &f, &t->out, &t->scratch, NULL));
    CHECK_OK(ust_material_find("DC04", &mat));
    CHECK_OK(ust_flc_init(&mat, UST_FLC_MARGIN_DEFAULT, &flc, NULL));
    CHECK_OK(ust_strain_classify(&f, &flc, &v, &t->out, NULL));
    CHECK_OK(ust_strain_face_stats(&f, &v, fs, 4, &none, NULL));
    CHECK(none == 2);
    for (k = 0; k < 4; k++) {
        tris += fs[k].triangles;
        area += (double)fs[k].area_part;
        if (fs[k].valid > 0 && fs[k].equivalent_max.value > fs[best].equivalent_max.value) {
            best = k;
        }
        if (fs[k].worst_tri != SIZE_MAX && fs[k].worst_ratio > fs[worst].worst_ratio) {
            worst = k;
        }
    }
    CHECK(tris + none == f.tri_count);
    CHECK(fs[3].triangles == 0 && fs[3].worst_tri == SIZE_MAX &&
          fs[3].equivalent_max.tri == SIZE_MAX);
    CHECK(area <= (double)f.stats.area_part * (1 + 1e-5));
    /* The whole part's extreme is on face best unless it is one of the two unassigned. */
    if (f.stats.equivalent_max.tri != 5 && f.stats.equivalent_max.tri != 6) {
        CHECK(fs[best].equivalent_max.tri == f.stats.equivalent_max.tri);
        CHECK(fs[best].equivalent_max.face == best);
        CHECK(fs[best].equivalent_max.value == f.stats.equivalent_max.value);
    }
    if (v.worst_tri != 5 && v.worst_tri != 6) {
        CHECK(fs[worst].worst_tri == v.worst_tri && fs[worst].worst_ratio == v.worst_ratio);
        CHECK(v.worst_face == worst);
    }
    /* Without a verdict: no worst triangles. Refusals leave out untouched. */
    CHECK_OK(ust_strain_face_stats(&f, NULL, fs, 4, NULL, NULL));
    CHECK(fs[0].worst_tri == SIZE_MAX && fs[0].equivalent_max.tri != SIZE_MAX);
    memcpy(keep, fs, sizeof fs);
    CHECK_OK(ust_strain_compute(&g, b.pos, &fg, &t->out, &t->scratch, NULL));
    CHECK_ST(ust_strain_face_stats(&fg, NULL, fs, 4, NULL, NULL), UST_EINVAL);
    CHECK_ST(ust_strain_face_stats(&f, NULL, fs, 0, NULL, NULL), UST_EINVAL);
    CHECK_ST(ust_strain_face_stats(&f, NULL, NULL, 4, NULL, NULL), UST_EINVAL);
    CHECK(memcmp(keep, fs, sizeof fs) == 0);
}
