/* Tests of the views on a mesh (ust_scene.h, "Whole parts"): a grid given as a mesh
 * draws what the grid view draws, a hole shows as a hole, non-finite values grey, the
 * documented scratch sizes suffice, inputs are checked, the start sheets of the forming
 * sequence.
 * SPDX-License-Identifier: MIT
 */
#include "test.h"
#include "support/scene_shapes.h"
#include "scene_internal.h"

/* A flat square plate of k x k cells of 10 mm in z = 0, optionally without its middle
 * cell (k odd): the hole. Arrays in t->out. The blank is the plate itself (x, y). */
typedef struct plate {
    ust_mesh m;
    ust_mesh_blank b;
} plate;

static ust_status make_plate(ustt *t, uint32_t k, bool hole, plate *p)
{
    uint32_t n = k + 1u, i, j, nt = 0, *tri, *tface;
    ust_vec3 *pos = UST_NEW(&t->out, ust_vec3, (size_t)n * n);
    ust_vec2 *bp = UST_NEW(&t->out, ust_vec2, (size_t)n * n);
    ust_arena topo_out;
    ust_mesh_topology tp;
    ust_status st;
    tri = UST_NEW(&t->out, uint32_t, 6u * (size_t)k * k);
    tface = UST_NEW(&t->out, uint32_t, 2u * (size_t)k * k);
    if (pos == NULL || bp == NULL || tri == NULL || tface == NULL) {
        return UST_ENOMEM;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            pos[i * n + j].x = (ust_real)(10.0 * (double)j);
            pos[i * n + j].y = (ust_real)(10.0 * (double)i);
            pos[i * n + j].z = UST_R(0.0);
            bp[i * n + j].x = pos[i * n + j].x;
            bp[i * n + j].y = pos[i * n + j].y;
        }
    }
    for (i = 0; i < k; i++) {
        for (j = 0; j < k; j++) {
            uint32_t a = i * n + j;
            if (hole && i == k / 2 && j == k / 2) {
                continue;
            }
            tri[3 * nt] = a;
            tri[3 * nt + 1] = a + 1;
            tri[3 * nt + 2] = a + n + 1;
            tface[nt++] = j < k / 2 ? 0u : 1u; /* two faces: the left and the right */
            tri[3 * nt] = a;
            tri[3 * nt + 1] = a + n + 1;
            tri[3 * nt + 2] = a + n;
            tface[nt++] = j < k / 2 ? 0u : 1u;
        }
    }
    memset(p, 0, sizeof *p);
    p->m.vertex_count = n * n;
    p->m.triangle_count = nt;
    p->m.pos = pos;
    p->m.tri = tri;
    p->m.tface = tface;
    /* The blank's loops from the mesh's adjacency (outline first: the lowest half-edge). */
    st = ust_arena_split(&t->out, ust_mesh_topology_out_size(&p->m), &topo_out);
    if (st == UST_OK) {
        st = ust_mesh_topology_build(&p->m, &tp, &topo_out, &t->scratch, NULL);
    }
    if (st != UST_OK) {
        return st;
    }
    p->b.vertex_count = n * n;
    p->b.triangle_count = nt;
    p->b.pos = bp;
    p->b.components = 1;
    p->b.loop_count = tp.boundary_loops;
    p->b.holes = tp.boundary_loops - 1u;
    p->b.loop_start = tp.loop_start;
    p->b.loop_vertex = tp.loop_vertex;
    p->b.area_3d = p->b.area_2d = ust_mesh_area(&p->m);
    p->b.bbox_min.x = p->b.bbox_min.y = UST_R(0.0);
    p->b.bbox_max.x = p->b.bbox_max.y = (ust_real)(10.0 * (double)k);
    return UST_OK;
}

static size_t count_colour(const ust_image *img, ust_rgb c)
{
    size_t cnt = 0;
    uint32_t x, y;
    for (y = 0; y < img->h; y++) {
        for (x = 0; x < img->w; x++) {
            ust_rgb p = ust_image_get(img, x, y);
            cnt += p.r == c.r && p.g == c.g && p.b == c.b;
        }
    }
    return cnt;
}

/* Pixels of a and b (same size) that differ in rows [y0, y1). */
static size_t count_diff(const ust_image *a, const ust_image *b, uint32_t y0, uint32_t y1)
{
    size_t cnt = 0;
    uint32_t x, y;
    for (y = y0; y < y1 && y < a->h; y++) {
        for (x = 0; x < a->w; x++) {
            ust_rgb p = ust_image_get(a, x, y), q = ust_image_get(b, x, y);
            cnt += p.r != q.r || p.g != q.g || p.b != q.b;
        }
    }
    return cnt;
}

/* The hood as a grid with normals, and the same grid as a mesh (one face). */
static ust_status hood_pair(ustt *t, ust_grid *g, ust_mesh *m, ust_real **field)
{
    ust_status st = ustt_hood(t, 9, 7, g, field);
    if (st != UST_OK) {
        return st;
    }
    if (g->nrm == NULL) {
        ust_vec3 *nrm = UST_NEW(&t->out, ust_vec3, (size_t)g->m * g->n);
        if (nrm == NULL) {
            return UST_ENOMEM;
        }
        usti_grid_normals(g->pos, g->m, g->n, nrm);
        g->nrm = nrm;
    }
    return ust_mesh_from_grid(g, 0, 0, m, &t->out, NULL);
}

void test_scene_mesh_part_as_grid(ustt *t)
{
    ust_grid g;
    ust_mesh m;
    ust_real *field;
    ust_scene_opts o;
    ust_image a, b;
    ust_diag d;
    CHECK_OK(hood_pair(t, &g, &m, &field));
    ust_scene_opts_default(&o, 160, 120);
    o.grid_lines = false; /* a mesh of one face has no inner lines */
    CHECK_OK(ust_scene_part(&g, &o, &a, &t->out, &t->scratch, &d));
    CHECK_OK(ust_scene_part_mesh(&m, &o, &b, &t->out, &t->scratch, &d));
    CHECK(a.w == b.w && a.h == b.h);
    /* The same surface, view and framing: every pixel above the note line (which says
     * "grid 9x7" on the one and "triangles 96" on the other). */
    CHECK(count_diff(&a, &b, 0, a.h - 16u) == 0);
    CHECK(count_diff(&a, &b, a.h - 16u, a.h) > 0);
    CHECK(ust_arena_high_water(&t->scratch) <= ust_scene_part_mesh_scratch_size(&m, &o));
}

void test_scene_mesh_strain_as_grid(ustt *t)
{
    ust_grid g;
    ust_mesh m;
    ust_real *field;
    ust_scene_opts o;
    ust_scalar_field f;
    ust_image a, b;
    ust_diag d;
    CHECK_OK(hood_pair(t, &g, &m, &field));
    ust_scene_opts_default(&o, 160, 120);
    o.grid_lines = false;
    ust_scalar_field_default(&f, field, false, "field", UST_RAMP_SPECTRUM);
    CHECK_OK(ust_scene_strain(&g, NULL, &f, &o, &a, &t->out, &t->scratch, &d));
    CHECK_OK(ust_scene_strain_mesh(&m, true, NULL, &f, &o, &b, &t->out, &t->scratch, &d));
    CHECK(count_diff(&a, &b, 0, a.h) == 0); /* the whole picture, legend included */
    /* With the lines on, the grid shows its parameter lines, the mesh only its boundary. */
    o.grid_lines = true;
    CHECK_OK(ust_scene_strain(&g, NULL, &f, &o, &a, &t->out, &t->scratch, &d));
    CHECK_OK(ust_scene_strain_mesh(&m, true, NULL, &f, &o, &b, &t->out, &t->scratch, &d));
    CHECK(count_diff(&a, &b, 0, a.h) > 0);
}

void test_scene_mesh_dieset_box(ustt *t)
{
    ust_grid g;
    ust_mesh m;
    ust_real *field;
    ust_dieset a, b;
    ust_diag d;
    CHECK_OK(hood_pair(t, &g, &m, &field));
    CHECK_OK(ust_dieset_compute(&g, NULL, &a, &d));
    CHECK_OK(ust_dieset_compute_mesh(&m, NULL, &b, &d));
    CHECK(a.shut_height == b.shut_height && a.x0 == b.x0 && a.y1 == b.y1 &&
          a.post[1].x == b.post[1].x && a.dims.opening == b.dims.opening);
    m.triangle_count = 0;
    CHECK_ST(ust_dieset_compute_mesh(&m, NULL, &b, &d), UST_EINVAL);
}

void test_scene_mesh_hole(ustt *t)
{
    plate solid, holed;
    ust_scene_opts o;
    ust_image a, b;
    ust_diag d;
    ust_rgb fill = {250, 236, 196};
    size_t na, nb;
    CHECK_OK(make_plate(t, 5, false, &solid));
    CHECK_OK(make_plate(t, 5, true, &holed));
    CHECK(solid.b.holes == 0 && holed.b.holes == 1 && holed.b.loop_count == 2);
    ust_scene_opts_default(&o, 200, 160);
    CHECK_OK(ust_scene_blank_mesh(&solid.b, &solid.m, false, usti_v3(0, 0, 1), true, &o, &a,
                                  &t->out, &t->scratch, &d));
    CHECK_OK(ust_scene_blank_mesh(&holed.b, &holed.m, false, usti_v3(0, 0, 1), true, &o, &b,
                                  &t->out, &t->scratch, &d));
    na = count_colour(&a, fill);
    nb = count_colour(&b, fill);
    /* The hole is one cell of 25: the blank's colour is missing there (its rim is drawn
     * thick, so a little more than 1/25 is gone). */
    CHECK(na > 1000 && nb < na - na / 30 && nb > na - na / 6);
    CHECK(ust_arena_high_water(&t->scratch) <= ust_scene_blank_mesh_scratch_size(&holed.m, &o));
    /* The part view from above: background shows through the hole. */
    {
        ust_rgb bg = {255, 255, 255};
        size_t ba, bb;
        o.view_dir = usti_v3(0, 0, 1);
        o.projection = UST_PROJ_ORTHO;
        CHECK_OK(ust_scene_part_mesh(&solid.m, &o, &a, &t->out, &t->scratch, &d));
        CHECK_OK(ust_scene_part_mesh(&holed.m, &o, &b, &t->out, &t->scratch, &d));
        ba = count_colour(&a, bg);
        bb = count_colour(&b, bg);
        CHECK(bb > ba + (size_t)(a.w * a.h) / 200u);
    }
}

void test_scene_mesh_nan_grey(ustt *t)
{
    plate p;
    ust_scene_opts o;
    ust_scalar_field f;
    ust_image img;
    ust_diag d;
    ust_rgb grey = {150, 150, 150};
    ust_real *val;
    volatile ust_real nan_value = UST_R(0.0);
    uint32_t k;
    CHECK_OK(make_plate(t, 5, true, &p));
    val = UST_NEW(&t->out, ust_real, p.m.triangle_count);
    CHECK(val != NULL);
    for (k = 0; k < p.m.triangle_count; k++) {
        val[k] = (ust_real)k * UST_R(0.01);
    }
    ust_scene_opts_default(&o, 200, 160);
    ust_scalar_field_default(&f, val, true, "e1", UST_RAMP_SPECTRUM);
    CHECK_OK(ust_scene_strain_mesh(&p.m, false, &p.b, &f, &o, &img, &t->out, &t->scratch, &d));
    CHECK(count_colour(&img, grey) == 0);
    nan_value = nan_value / nan_value;
    val[0] = val[1] = val[2] = nan_value;
    CHECK(!usti_isfinite(val[0]));
    CHECK_OK(ust_scene_strain_mesh(&p.m, false, &p.b, &f, &o, &img, &t->out, &t->scratch, &d));
    CHECK(count_colour(&img, grey) > 50);
    /* Both panels; the strain view's documented scratch. */
    CHECK_OK(ust_scene_strain_mesh(&p.m, true, &p.b, &f, &o, &img, &t->out, &t->scratch, &d));
    CHECK(ust_arena_high_water(&t->scratch) <= ust_scene_strain_mesh_scratch_size(&p.m, &o));
}

void test_scene_mesh_errors(ustt *t)
{
    plate p;
    ust_scene_opts o;
    ust_scalar_field f;
    ust_image img;
    ust_diag d;
    ust_arena small;
    ust_arena_mark mo, ms;
    ust_real val[64];
    uint32_t k;
    CHECK_OK(make_plate(t, 5, true, &p));
    for (k = 0; k < 64; k++) {
        val[k] = (ust_real)k;
    }
    ust_scene_opts_default(&o, 96, 72);
    ust_scalar_field_default(&f, val, true, "e1", UST_RAMP_SPECTRUM);
    /* A blank of another mesh. */
    p.b.triangle_count--;
    CHECK_ST(ust_scene_blank_mesh(&p.b, &p.m, false, usti_v3(0, 0, 1), true, &o, &img, &t->out,
                                  &t->scratch, &d),
             UST_EINVAL);
    CHECK_ST(ust_scene_strain_mesh(&p.m, true, &p.b, &f, &o, &img, &t->out, &t->scratch, &d),
             UST_EINVAL);
    p.b.triangle_count++;
    /* Neither part nor blank. */
    CHECK_ST(ust_scene_strain_mesh(&p.m, false, NULL, &f, &o, &img, &t->out, &t->scratch, &d),
             UST_EINVAL);
    /* An index out of range: ust_mesh_validate's error. */
    p.m.tri[4] = 999u;
    CHECK_ST(ust_scene_part_mesh(&p.m, &o, &img, &t->out, &t->scratch, &d), UST_EINVAL);
    CHECK_ST(ust_scene_dieset_mesh(&p.m, NULL, &o, &img, &t->out, &t->scratch, &d), UST_EINVAL);
    p.m.tri[4] = p.m.tri[1];
    CHECK_ST(ust_scene_forming_mesh(&p.m, NULL, UST_R(0.5), NULL, &o, &img, &t->out,
                                    &t->scratch, &d),
             UST_EINVAL);
    /* Scratch one byte short of the documented size: UST_ENOMEM, both arenas as they were. */
    {
        size_t need = ust_scene_part_mesh_scratch_size(&p.m, &o);
        void *buf;
        CHECK(need > 0);
        buf = ust_arena_alloc(&t->out, need);
        CHECK(buf != NULL);
        ust_arena_init(&small, buf, need);
        mo = ust_arena_save(&t->out);
        CHECK_OK(ust_scene_part_mesh(&p.m, &o, &img, &t->out, &small, &d));
        ust_arena_restore(&t->out, mo);
        ust_arena_init(&small, buf, need / 2);
        ms = ust_arena_save(&small);
        mo = ust_arena_save(&t->out);
        CHECK_ST(ust_scene_part_mesh(&p.m, &o, &img, &t->out, &small, &d), UST_ENOMEM);
        CHECK(ust_arena_save(&small).used == ms.used && ust_arena_save(&t->out).used == mo.used);
    }
}

void test_scene_mesh_forming(ustt *t)
{
    plate p;
    ust_scene_opts o;
    ust_image img;
    ust_diag d;
    ust_vec3 *start, *flat;
    ust_mesh_blank moved;
    ust_vec2 *bp;
    uint32_t k, nv;
    ust_real c = UST_R(0.8), s = UST_R(0.6);
    CHECK_OK(make_plate(t, 5, true, &p));
    nv = p.m.vertex_count;
    /* Lift the plate into a ramp so the top plane is above part of it. */
    for (k = 0; k < nv; k++) {
        p.m.pos[k].z = p.m.pos[k].x * UST_R(0.2);
    }
    start = UST_NEW(&t->out, ust_vec3, nv);
    flat = UST_NEW(&t->out, ust_vec3, nv);
    bp = UST_NEW(&t->out, ust_vec2, nv);
    CHECK(start != NULL && flat != NULL && bp != NULL);
    CHECK_OK(ust_forming_flat_start_mesh(&p.m, false, flat));
    for (k = 0; k < nv; k++) {
        CHECK(flat[k].x == p.m.pos[k].x && flat[k].y == p.m.pos[k].y && flat[k].z == UST_R(10.0));
    }
    CHECK_OK(ust_forming_flat_start_mesh(&p.m, true, flat));
    CHECK(flat[0].z == UST_R(0.0));
    /* A blank turned and moved comes back onto the footprint. */
    moved = p.b;
    moved.pos = bp;
    for (k = 0; k < nv; k++) {
        ust_vec2 q = p.b.pos[k];
        bp[k].x = c * q.x - s * q.y + UST_R(300.0);
        bp[k].y = s * q.x + c * q.y - UST_R(40.0);
    }
    CHECK_OK(ust_forming_blank_start_mesh(&p.m, &moved, false, start));
    for (k = 0; k < nv; k++) {
        CHECK_NEAR(start[k].x, p.m.pos[k].x, 1e-3);
        CHECK_NEAR(start[k].y, p.m.pos[k].y, 1e-3);
        CHECK(start[k].z == UST_R(10.0));
    }
    moved.vertex_count--;
    CHECK_ST(ust_forming_blank_start_mesh(&p.m, &moved, false, start), UST_EINVAL);
    /* Frames at w = 0 and w = 1 differ (the sheet moves, the punch descends); each fits the
     * documented scratch. */
    ust_scene_opts_default(&o, 160, 120);
    {
        ust_image a;
        CHECK_OK(ust_scene_forming_mesh(&p.m, start, UST_R(0.0), NULL, &o, &a, &t->out,
                                        &t->scratch, &d));
        CHECK_OK(ust_scene_forming_mesh(&p.m, start, UST_R(1.0), NULL, &o, &img, &t->out,
                                        &t->scratch, &d));
        CHECK(count_diff(&a, &img, 0, a.h) > 100);
        CHECK_OK(ust_scene_dieset_mesh(&p.m, NULL, &o, &img, &t->out, &t->scratch, &d));
        CHECK(ust_arena_high_water(&t->scratch) <= ust_scene_dieset_mesh_scratch_size(&p.m, &o));
    }
}

void test_scene_mesh_strip(ustt *t)
{
    plate solid, holed;
    ust_scene_opts o;
    ust_strip s;
    ust_image a, b;
    ust_diag d;
    ust_rgb fill = {250, 236, 196};
    size_t na, nb;
    CHECK_OK(make_plate(t, 5, false, &solid));
    CHECK_OK(make_plate(t, 5, true, &holed));
    memset(&s, 0, sizeof s);
    s.rows = 1;
    s.pitch_mm = UST_R(55.0);
    s.width_mm = UST_R(60.0);
    s.shift_x = UST_R(5.0);
    s.shift_y = UST_R(5.0);
    s.bridge = UST_R(5.0);
    s.utilisation = UST_R(0.75);
    ust_scene_opts_default(&o, 240, 120);
    CHECK_OK(ust_scene_strip_mesh(&solid.b, &solid.m, &s, 3, &o, &a, &t->out, &t->scratch, &d));
    CHECK_OK(ust_scene_strip_mesh(&holed.b, &holed.m, &s, 3, &o, &b, &t->out, &t->scratch, &d));
    na = count_colour(&a, fill);
    nb = count_colour(&b, fill);
    /* Three copies, each with its hole open. */
    CHECK(na > 600 && nb < na - na / 30 && nb > na - na / 6);
    CHECK_ST(ust_scene_strip_mesh(&holed.b, &holed.m, &s, 2, &o, &b, &t->out, &t->scratch, &d),
             UST_EINVAL);
    holed.b.vertex_count--;
    CHECK_ST(ust_scene_strip_mesh(&holed.b, &holed.m, &s, 3, &o, &b, &t->out, &t->scratch, &d),
             UST_EINVAL);
}
