/* The die set of thesis 7.3-7.5 (figure 33) sized from the part, and the forming
 * sequence of 7.5.3 (figure 36).
 * SPDX-License-Identifier: MIT
 *
 * References: thesis 7.3 (bounding box -> assembly, a regular back-post medium die set),
 * 7.4.1-7.4.4 (punch holder, die holder 1 1/4 and 1 1/2 in thick, guide posts at least
 * 1/4 in shorter than the shut height, shut height), 7.5.2 (components built from
 * primitives "stitched" together and skinned with triangle meshes), 7.5.3 and Appendix
 * B (hyperpatch linear in w between a start sheet and the surface, w on a quadratic
 * schedule). Complexity: O(m n) for the tool faces plus O(1) primitives; scratch holds
 * one primitive at a time (the largest is a tool block: 2 m n + 2 (m + n) vertices).
 */
#include "scene_internal.h"

#define IN_MM UST_R(25.4)
#define CYL_SEG 32u

void ust_dieset_dims_default(ust_dieset_dims *d)
{
    d->punch_holder_thickness = UST_R(1.25) * IN_MM;
    d->die_holder_thickness = UST_R(1.5) * IN_MM;
    d->holder_margin = UST_R(1.0) * IN_MM;
    d->flange_width = UST_R(1.5) * IN_MM;
    d->flange_thickness = UST_R(0.75) * IN_MM;
    d->post_diameter = UST_R(1.25) * IN_MM;
    d->post_gap = UST_R(0.5) * IN_MM;
    d->post_shorter_by = UST_R(0.25) * IN_MM;
    d->bushing_diameter = UST_R(1.75) * IN_MM;
    d->bushing_length = UST_R(2.5) * IN_MM;
    d->die_base = UST_R(1.0) * IN_MM;
    d->punch_base = UST_R(1.0) * IN_MM;
    d->clearance = UST_R(1.0);
    d->opening = UST_R(-1.0);
}

static bool dim_ok(ust_real v)
{
    return usti_isfinite(v) && v >= UST_R(0.0);
}

/* The assembly around the part's box [lo, hi]. */
static ust_status dieset_box(ust_vec3 lo, ust_vec3 hi, const ust_dieset_dims *d, ust_dieset *ds,
                             ust_diag *diag);

ust_status ust_dieset_compute(const ust_grid *g, const ust_dieset_dims *d, ust_dieset *ds,
                              ust_diag *diag)
{
    ust_vec3 lo, hi;
    if (g == NULL || g->pos == NULL || g->m < 2 || g->n < 2 ||
        !usti_bbox(g->pos, (size_t)g->m * g->n, &lo, &hi)) {
        return ust_diag_set(diag, UST_EINVAL, "die set: the part grid is empty");
    }
    return dieset_box(lo, hi, d, ds, diag);
}

ust_status ust_dieset_compute_mesh(const ust_mesh *m, const ust_dieset_dims *d, ust_dieset *ds,
                                   ust_diag *diag)
{
    ust_vec3 lo, hi;
    if (m == NULL || m->pos == NULL || m->triangle_count < 1 || !ust_mesh_bbox(m, &lo, &hi)) {
        return ust_diag_set(diag, UST_EINVAL, "die set: the part mesh is empty");
    }
    return dieset_box(lo, hi, d, ds, diag);
}

static ust_status dieset_box(ust_vec3 lo, ust_vec3 hi, const ust_dieset_dims *d, ust_dieset *ds,
                             ust_diag *diag)
{
    ust_dieset_dims dd;
    ust_dieset r;
    ust_real yp, gap;
    if (d == NULL) {
        ust_dieset_dims_default(&dd);
    } else {
        dd = *d;
    }
    if (!dim_ok(dd.punch_holder_thickness) || !dim_ok(dd.die_holder_thickness) ||
        !dim_ok(dd.holder_margin) || !dim_ok(dd.flange_width) || !dim_ok(dd.flange_thickness) ||
        !dim_ok(dd.post_diameter) || !dim_ok(dd.post_gap) || !dim_ok(dd.post_shorter_by) ||
        !dim_ok(dd.bushing_diameter) || !dim_ok(dd.bushing_length) || !dim_ok(dd.die_base) ||
        !dim_ok(dd.punch_base) || !dim_ok(dd.clearance) || !usti_isfinite(dd.opening)) {
        return ust_diag_set(diag, UST_EINVAL, "die set: a dimension is negative or not finite");
    }
    if (dd.opening < UST_R(0.0)) {
        dd.opening = (hi.z - lo.z) + IN_MM;
    }
    if (dd.bushing_diameter < dd.post_diameter) {
        dd.bushing_diameter = dd.post_diameter;
    }
    r.part_min = lo;
    r.part_max = hi;
    r.z_die_holder_top = lo.z - dd.die_base;
    r.z_die_holder_bottom = r.z_die_holder_top - dd.die_holder_thickness;
    r.z_die_bottom = r.z_die_holder_top;
    r.z_punch_top = hi.z + dd.clearance + dd.punch_base;
    r.z_punch_holder_top = r.z_punch_top + dd.punch_holder_thickness;
    r.shut_height = r.z_punch_holder_top - r.z_die_holder_bottom;
    /* Back posts: behind the tools (+y), near the left and right ends. */
    yp = hi.y + dd.post_gap + dd.bushing_diameter * UST_R(0.5);
    r.x0 = lo.x - dd.holder_margin;
    r.x1 = hi.x + dd.holder_margin;
    r.y0 = lo.y - dd.holder_margin;
    r.y1 = yp + dd.bushing_diameter * UST_R(0.5) + dd.holder_margin * UST_R(0.5);
    r.post[0].x = r.x0 + dd.holder_margin * UST_R(0.5) + dd.bushing_diameter * UST_R(0.5);
    r.post[1].x = r.x1 - dd.holder_margin * UST_R(0.5) - dd.bushing_diameter * UST_R(0.5);
    r.post[0].y = r.post[1].y = yp;
    r.post_length = r.shut_height - dd.post_shorter_by - dd.die_holder_thickness;
    /* Bushings hang below the punch holder; when shut they must clear the die holder. */
    gap = r.z_punch_top - r.z_die_holder_top - dd.post_shorter_by;
    if (dd.bushing_length > gap) {
        dd.bushing_length = gap > UST_R(0.0) ? gap : UST_R(0.0);
    }
    r.dims = dd;
    *ds = r;
    return UST_OK;
}

/* ---- Primitives ------------------------------------------------------------------------ */

/* Most boundary edges of a mesh tool's wall drawn at once. */
#define WALL_CHUNK 4096u

typedef struct dctx {
    usti_canvas *c;
    const ust_view *v;
    ust_arena *scratch;
    uint8_t alpha;
} dctx;

static ust_status draw_mesh(dctx *x, const ust_draw_mesh *m, bool smooth)
{
    ust_mesh_style s;
    ust_mesh_style_default(&s, &x->c->o.light);
    s.smooth = smooth;
    s.raster.alpha = x->alpha;
    /* The same polygon offset as the grid surfaces (usti_draw_surface), so the sheet
     * stays in front of the die face it lies on. */
    s.raster.slope_bias = UST_R(1.0);
    s.raster.depth_bias = 256;
    if (x->alpha < 255) {
        s.raster.flags = UST_RS_DEPTH_TEST;
        s.sort = true;
    }
    return ust_raster_mesh(&x->c->r, x->v, m, &s, x->scratch);
}

static ust_status draw_box(dctx *x, ust_vec3 lo, ust_vec3 hi, ust_rgb col)
{
    static const uint32_t tri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    ust_vec3 p[8];
    ust_draw_mesh m;
    int k;
    for (k = 0; k < 8; k++) {
        p[k].x = (k == 1 || k == 2 || k == 5 || k == 6) ? hi.x : lo.x;
        p[k].y = (k == 2 || k == 3 || k == 6 || k == 7) ? hi.y : lo.y;
        p[k].z = k >= 4 ? hi.z : lo.z;
    }
    memset(&m, 0, sizeof m);
    m.pos = p;
    m.vertex_count = 8;
    m.tri = tri;
    m.tri_count = 12;
    m.colour = col;
    return draw_mesh(x, &m, false);
}

/* A vertical cylinder: the side as a 2 x (seg + 1) grid with radial normals, the caps as
 * fans. */
static ust_status draw_cylinder(dctx *x, ust_real cx, ust_real cy, ust_real z0, ust_real z1,
                                ust_real r, ust_rgb col)
{
    ust_arena_mark mk = ust_arena_save(x->scratch);
    ust_vec3 *p = UST_NEW(x->scratch, ust_vec3, 2u * (CYL_SEG + 1u) + 2u);
    ust_vec3 *nm = UST_NEW(x->scratch, ust_vec3, 2u * (CYL_SEG + 1u));
    uint32_t *tri = UST_NEW(x->scratch, uint32_t, 6u * CYL_SEG);
    ust_draw_mesh m;
    ust_status st;
    uint32_t k, cb = 2u * (CYL_SEG + 1u);
    if (p == NULL || nm == NULL || tri == NULL) {
        ust_arena_restore(x->scratch, mk);
        return UST_ENOMEM;
    }
    if (!(z1 > z0) || !(r > UST_R(0.0))) {
        ust_arena_restore(x->scratch, mk);
        return UST_OK;
    }
    for (k = 0; k <= CYL_SEG; k++) {
        ust_real a = UST_R(2.0) * UST_PI * (ust_real)k / (ust_real)CYL_SEG;
        ust_real ca = usti_cos(a), sa = usti_sin(a);
        /* grid row 0 at z0, row 1 at z1 */
        p[k] = usti_v3(cx + r * ca, cy + r * sa, z0);
        p[CYL_SEG + 1u + k] = usti_v3(cx + r * ca, cy + r * sa, z1);
        nm[k] = nm[CYL_SEG + 1u + k] = usti_v3(ca, sa, 0);
    }
    memset(&m, 0, sizeof m);
    m.pos = p;
    m.nrm = nm;
    m.vertex_count = cb;
    m.grid_m = 2;
    m.grid_n = CYL_SEG + 1u;
    m.colour = col;
    st = draw_mesh(x, &m, true);
    if (st == UST_OK) {
        /* Caps: centres at cb (bottom) and cb + 1 (top). */
        p[cb] = usti_v3(cx, cy, z0);
        p[cb + 1u] = usti_v3(cx, cy, z1);
        for (k = 0; k < CYL_SEG; k++) {
            tri[6u * k] = cb;
            tri[6u * k + 1u] = k + 1u;
            tri[6u * k + 2u] = k;
            tri[6u * k + 3u] = cb + 1u;
            tri[6u * k + 4u] = CYL_SEG + 1u + k;
            tri[6u * k + 5u] = CYL_SEG + 2u + k;
        }
        memset(&m, 0, sizeof m);
        m.pos = p;
        m.vertex_count = cb + 2u;
        m.tri = tri;
        m.tri_count = 2u * CYL_SEG;
        m.colour = col;
        st = draw_mesh(x, &m, false);
    }
    ust_arena_restore(x->scratch, mk);
    return st;
}

/* The boundary loop of an m x n grid, counter-clockwise in parameter space: returns the
 * vertex index of loop position k (0 <= k < 2 (m - 1) + 2 (n - 1)). */
static size_t loop_index(uint32_t m, uint32_t n, size_t k)
{
    size_t a = (size_t)m - 1u, b = (size_t)n - 1u;
    if (k < a) {
        return k * n; /* (k, 0) */
    }
    k -= a;
    if (k < b) {
        return a * n + k; /* (m - 1, k) */
    }
    k -= b;
    if (k < a) {
        return (a - k) * n + b; /* (m - 1 - k, n - 1) */
    }
    k -= a;
    return b - k; /* (0, n - 1 - k) */
}

/* A tool block: the working face (surface sf at positions `face`, offset by dz), the flat
 * back at z_back, and the walls between their boundaries (7.5.2: primitives stitched
 * together): the grid's boundary loop, or every boundary loop of a mesh. */
static ust_status draw_tool(dctx *x, const usti_surf *sf, const ust_vec3 *face,
                            const ust_vec3 *nrm, ust_real dz, ust_real z_back, ust_rgb col)
{
    ust_arena_mark mk = ust_arena_save(x->scratch);
    size_t nv = sf->nv, nl, i;
    uint32_t l, nloops = sf->tri == NULL ? 1u : sf->loop_count;
    ust_vec3 *p = UST_NEW(x->scratch, ust_vec3, nv), *w;
    ust_draw_mesh mm;
    ust_status st;
    nl = sf->tri == NULL ? 2u * ((size_t)sf->m - 1u) + 2u * ((size_t)sf->n - 1u) : WALL_CHUNK;
    w = UST_NEW(x->scratch, ust_vec3, 2u * (nl + 1u));
    if (p == NULL || w == NULL) {
        ust_arena_restore(x->scratch, mk);
        return UST_ENOMEM;
    }
    for (i = 0; i < nv; i++) {
        p[i] = usti_v3(face[i].x, face[i].y, face[i].z + dz);
    }
    usti_surf_draw_mesh(sf, p, nrm, &mm);
    mm.colour = col;
    st = draw_mesh(x, &mm, nrm != NULL);
    if (st == UST_OK) {
        for (i = 0; i < nv; i++) {
            p[i].z = z_back;
        }
        st = draw_mesh(x, &mm, false);
    }
    for (l = 0; st == UST_OK && l < nloops; l++) {
        /* Walls: a 2 x (k + 1) grid, row 0 on the face boundary, row 1 on the back; a
         * mesh's loops in pieces of at most WALL_CHUNK edges. */
        size_t len = sf->tri == NULL ? nl : (size_t)sf->loop_start[l + 1u] - sf->loop_start[l];
        size_t s0;
        if (len < 2) {
            continue;
        }
        for (s0 = 0; st == UST_OK && s0 < len; s0 += nl) {
            size_t k = len - s0 < nl ? len - s0 : nl;
            for (i = 0; i <= k; i++) {
                size_t at = (s0 + i) % len;
                ust_vec3 q = face[sf->tri == NULL ? loop_index(sf->m, sf->n, at)
                                                  : sf->loop_vertex[sf->loop_start[l] + at]];
                w[i] = usti_v3(q.x, q.y, q.z + dz);
                w[k + 1u + i] = usti_v3(q.x, q.y, z_back);
            }
            memset(&mm, 0, sizeof mm);
            mm.pos = w;
            mm.vertex_count = 2u * (k + 1u);
            mm.grid_m = 2;
            mm.grid_n = (uint32_t)(k + 1u);
            mm.colour = col;
            st = draw_mesh(x, &mm, false);
        }
    }
    ust_arena_restore(x->scratch, mk);
    return st;
}

/* The scratch of the die set and forming views of surface sf (tri or grid) whose walls
 * are drawn nl edges at a time, plus `extra` (a mesh's adjacency and lines). */
static size_t dieset_scratch(const usti_surf *sf, size_t nl, size_t extra,
                             const ust_scene_opts *o)
{
    size_t nv = sf->nv, tool, cyl, sheet;
    ust_draw_mesh mesh;
    ust_mesh_style s;
    ust_mesh_style_default(&s, NULL);
    s.sort = true;
    usti_surf_draw_mesh(sf, NULL, NULL, &mesh);
    tool = ust_arena_cost(nv * sizeof(ust_vec3)) +
           ust_arena_cost(2u * (nl + 1u) * sizeof(ust_vec3)) +
           ust_raster_mesh_scratch_size(&mesh, &s);
    mesh.tri = NULL;
    mesh.tri_count = 0;
    mesh.grid_m = 2;
    mesh.grid_n = (uint32_t)(nl + 1u);
    mesh.vertex_count = 2u * (nl + 1u);
    {
        size_t wall = ust_arena_cost(nv * sizeof(ust_vec3)) +
                      ust_arena_cost(2u * (nl + 1u) * sizeof(ust_vec3)) +
                      ust_raster_mesh_scratch_size(&mesh, &s);
        tool = tool > wall ? tool : wall;
    }
    mesh.grid_n = CYL_SEG + 1u;
    mesh.vertex_count = 2u * (CYL_SEG + 1u);
    cyl = ust_arena_cost((2u * (CYL_SEG + 1u) + 2u) * sizeof(ust_vec3)) +
          ust_arena_cost(2u * (CYL_SEG + 1u) * sizeof(ust_vec3)) +
          ust_arena_cost(6u * CYL_SEG * sizeof(uint32_t)) +
          ust_raster_mesh_scratch_size(&mesh, &s) +
          ust_arena_cost(2u * CYL_SEG * (sizeof(ust_real) + sizeof(uint32_t)) * 2u);
    sheet = usti_surf_draw_scratch_size(sf, true);
    tool = tool > cyl ? tool : cyl;
    tool = tool > sheet ? tool : sheet;
    /* the canvas, the tool normals, the forming sheet, and the largest primitive */
    return extra + usti_canvas_scratch_size(o) + 2u * ust_arena_cost(nv * sizeof(ust_vec3)) +
           tool;
}

size_t ust_scene_dieset_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o)
{
    usti_surf sf;
    if (m < 2 || n < 2) {
        return 0;
    }
    usti_surf_grid(&sf, NULL, NULL, m, n);
    return dieset_scratch(&sf, 2u * ((size_t)m - 1u) + 2u * ((size_t)n - 1u), 0, o);
}

size_t ust_scene_dieset_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o)
{
    usti_surf sf;
    if (!usti_surf_shape(&sf, m)) {
        return 0;
    }
    return dieset_scratch(&sf, WALL_CHUNK, usti_surf_mesh_size(m), o);
}

size_t ust_scene_forming_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o)
{
    return ust_scene_dieset_scratch_size(m, n, o);
}

ust_real ust_forming_w(uint32_t k, uint32_t n)
{
    ust_real t;
    if (n < 2) {
        return UST_R(1.0);
    }
    if (k >= n) {
        k = n - 1u;
    }
    t = (ust_real)k / (ust_real)(n - 1u);
    return t * t;
}

/* A transparent component waiting to be drawn back to front. */
typedef struct deferred {
    int kind; /* 0 box, 1 cylinder, 2 punch */
    ust_vec3 lo, hi;
    ust_real dist;
} deferred;

/* Draws the whole assembly with the punch side raised by `lift` and the sheet `sheet`
 * (m x n; may be the part itself). */
static ust_status draw_assembly(usti_canvas *c, const ust_view *v, const ust_dieset *ds,
                                const usti_surf *g, const ust_vec3 *gn, const ust_vec3 *sheet,
                                ust_real lift, ust_arena *scratch)
{
    const ust_dieset_dims *d = &ds->dims;
    ust_rgb holder = {112, 124, 146}, tool = {152, 126, 104}, post = {206, 210, 220};
    ust_rgb bushing = {190, 142, 72}, part = {236, 142, 44}, slot = {50, 54, 64};
    dctx x;
    ust_status st;
    deferred q[8];
    int nq = 0, i, j;
    ust_real r_post = d->post_diameter * UST_R(0.5), r_bush = d->bushing_diameter * UST_R(0.5);
    ust_real zph0 = ds->z_punch_top + lift, zph1 = ds->z_punch_holder_top + lift;
    x.c = c;
    x.v = v;
    x.scratch = scratch;
    x.alpha = 255;
    /* Die side, opaque: holder, flanges with slots, die block, posts. */
    st = draw_box(&x, usti_v3(ds->x0, ds->y0, ds->z_die_holder_bottom),
                  usti_v3(ds->x1, ds->y1, ds->z_die_holder_top), holder);
    for (i = 0; st == UST_OK && i < 2; i++) {
        ust_real fx0 = i == 0 ? ds->x0 - d->flange_width : ds->x1;
        ust_real fx1 = i == 0 ? ds->x0 : ds->x1 + d->flange_width;
        ust_real sy = (ds->y0 + ds->y1) * UST_R(0.5), sw = d->flange_width * UST_R(0.22);
        ust_real ft = ds->z_die_holder_bottom + d->flange_thickness;
        st = draw_box(&x, usti_v3(fx0, ds->y0, ds->z_die_holder_bottom), usti_v3(fx1, ds->y1, ft),
                      holder);
        if (st == UST_OK && d->flange_width > UST_R(0.0)) {
            /* The bolt slot, open to the outer edge. */
            ust_real s0 = i == 0 ? fx0 : fx0 + d->flange_width * UST_R(0.35);
            ust_real s1 = i == 0 ? fx1 - d->flange_width * UST_R(0.35) : fx1;
            st =
                draw_box(&x, usti_v3(s0, sy - sw, ft), usti_v3(s1, sy + sw, ft + UST_R(0.3)), slot);
        }
    }
    if (st == UST_OK) {
        st = draw_tool(&x, g, g->pos, gn, 0, ds->z_die_bottom, tool);
    }
    if (st == UST_OK) {
        /* The sheet, a little above the die face so it is not hidden in it. */
        usti_surf sg = *g;
        ust_arena_mark mk = ust_arena_save(scratch);
        ust_vec3 *sp = UST_NEW(scratch, ust_vec3, g->nv);
        size_t k, nv = g->nv;
        ust_scene_opts keep = c->o;
        if (sp == NULL) {
            return UST_ENOMEM;
        }
        for (k = 0; k < nv; k++) {
            sp[k] = usti_v3(sheet[k].x, sheet[k].y, sheet[k].z + d->clearance * UST_R(0.5));
        }
        sg.pos = sp;
        sg.nrm = sheet == g->pos ? gn : NULL;
        c->o.grid_lines = true;
        st = usti_draw_surf(c, v, &sg, part, NULL, 0, 1, 255, scratch);
        c->o = keep;
        ust_arena_restore(scratch, mk);
    }
    for (i = 0; st == UST_OK && i < 2; i++) {
        st = draw_cylinder(&x, ds->post[i].x, ds->post[i].y, ds->z_die_holder_top,
                           ds->z_die_holder_top + ds->post_length, r_post, post);
    }
    if (st != UST_OK) {
        return st;
    }
    /* Punch side: opaque, or deferred and drawn back to front when transparent. */
    q[nq].kind = 0;
    q[nq].lo = usti_v3(ds->x0, ds->y0, zph0);
    q[nq++].hi = usti_v3(ds->x1, ds->y1, zph1);
    q[nq].kind = 2;
    q[nq].lo = usti_v3(ds->part_min.x, ds->part_min.y, ds->part_min.z + lift);
    q[nq++].hi = usti_v3(ds->part_max.x, ds->part_max.y, zph0);
    for (i = 0; i < 2; i++) {
        q[nq].kind = 1;
        q[nq].lo = usti_v3(ds->post[i].x - r_bush, ds->post[i].y - r_bush,
                           zph0 - d->bushing_length);
        q[nq++].hi = usti_v3(ds->post[i].x + r_bush, ds->post[i].y + r_bush, zph0);
    }
    for (i = 0; i < nq; i++) {
        ust_vec3 ctr = usti_v3_scale(usti_v3_add(q[i].lo, q[i].hi), UST_R(0.5));
        q[i].dist = usti_v3_len(usti_v3_sub(ctr, v->eye));
    }
    if (c->o.transparent) {
        x.alpha = 130;
        for (i = 1; i < nq; i++) { /* far first, stable */
            deferred t = q[i];
            for (j = i; j > 0 && q[j - 1].dist < t.dist; j--) {
                q[j] = q[j - 1];
            }
            q[j] = t;
        }
    }
    for (i = 0; st == UST_OK && i < nq; i++) {
        if (q[i].kind == 0) {
            st = draw_box(&x, q[i].lo, q[i].hi, holder);
        } else if (q[i].kind == 1) {
            st = draw_cylinder(&x, (q[i].lo.x + q[i].hi.x) * UST_R(0.5),
                               (q[i].lo.y + q[i].hi.y) * UST_R(0.5), q[i].lo.z, q[i].hi.z, r_bush,
                               bushing);
        } else {
            st = draw_tool(&x, g, g->pos, gn, d->clearance + lift, zph0, tool);
        }
    }
    return st;
}

static void put(char *buf, size_t cap, size_t *k, const char *s)
{
    while (*s != '\0' && *k + 1 < cap) {
        buf[(*k)++] = *s++;
    }
    buf[*k] = '\0';
}

static void put_num(char *buf, size_t cap, size_t *k, ust_real v)
{
    char num[32];
    (void)ust_format_fixed(num, sizeof num, v, 1);
    put(buf, cap, k, num);
}

/* ---- Labels ------------------------------------------------------------------------------
 * Each label is a text with a leader from a projected anchor. Its box goes to the first
 * best of a fixed set of candidate positions around the anchor (eight directions at eight
 * distances): inside the picture between the title and the notes, clear of every label
 * placed before it and of the sheet's screen box (exact integer rectangle tests), and
 * among those the one over the fewest drawn pixels, then the nearest. A label with no
 * such position is left out rather than drawn over something. */

typedef struct labels {
    usti_canvas *c;
    usti_rect area;  /* where labels may go */
    usti_rect sheet; /* the sheet's screen box (empty: none) */
    usti_rect dim;   /* the dimension line's screen box (empty: none) */
    unsigned count;
    usti_rect box[USTI_LABELS_MAX];
    bool drawn[USTI_LABELS_MAX];
} labels;

/* Drawn (non-background) pixels in r. */
static uint32_t busy_pixels(const usti_canvas *c, usti_rect r)
{
    uint32_t n = 0;
    int32_t x, y;
    const ust_image *img = &c->r.img;
    ust_rgb bg = c->o.background;
    for (y = r.y0; y < r.y1; y++) {
        for (x = r.x0; x < r.x1; x++) {
            const uint8_t *p = img->px + 3 * ((size_t)y * img->w + (size_t)x);
            n += (p[0] != bg.r || p[1] != bg.g || p[2] != bg.b) ? 1u : 0u;
        }
    }
    return n;
}

static void label(labels *L, const ust_view *v, ust_vec3 p, int side, const char *text)
{
    static const int dirs[8][2] = {{1, 0}, {1, -1}, {1, 1}, {0, -1}, {0, 1}, {-1, 0},
                                   {-1, -1}, {-1, 1}};
    /* Penalties of the directions for a label on the right (side > 0; mirrored for the
     * left): outwards first, then up or down, inwards last. */
    static const uint32_t dpen[8] = {0, 25, 25, 70, 70, 140, 160, 160};
    static const int dist[8] = {12, 22, 34, 50, 72, 100, 140, 190};
    usti_canvas *c = L->c;
    ust_vec3 s;
    ust_raster_style st;
    ust_rvertex a, b;
    int32_t sc = c->sc, tw = ust_text_width(text, c->sc), th = ust_text_height(text, c->sc);
    int32_t pad = sc, gap = 2 * sc, bx = 0, by = 0;
    uint32_t best = UINT32_MAX;
    usti_rect bb = usti_rect_make(0, 0, 0, 0);
    int di, k;
    unsigned q, id = L->count;
    if (id >= USTI_LABELS_MAX) {
        return;
    }
    L->count++;
    L->drawn[id] = false;
    L->box[id] = bb;
    if (!ust_view_project(v, p, &s)) {
        return;
    }
    for (di = 0; di < 8; di++) {
        for (k = 0; k < 8; k++) {
            int dx = side < 0 ? -dirs[k][0] : dirs[k][0];
            int32_t ex = (int32_t)s.x + dx * dist[di] * sc;
            int32_t ey = (int32_t)s.y + dirs[k][1] * dist[di] * sc * 2 / 3;
            int32_t x0 = dx > 0 ? ex + gap : (dx < 0 ? ex - gap - tw : ex - tw / 2);
            int32_t y0 = dirs[k][1] > 0 ? ey + gap : (dirs[k][1] < 0 ? ey - gap - th : ey - th / 2);
            usti_rect r = usti_rect_make(x0 - pad, y0 - pad, x0 + tw + pad, y0 + th + pad);
            usti_rect grown = usti_rect_make(r.x0 - gap, r.y0 - gap, r.x1 + gap, r.y1 + gap);
            uint32_t score;
            bool ok = usti_rect_inside(r, L->area) && !usti_rect_overlap(r, L->sheet) &&
                      !usti_rect_overlap(r, L->dim);
            for (q = 0; ok && q < id; q++) {
                ok = !L->drawn[q] || !usti_rect_overlap(grown, L->box[q]);
            }
            if (!ok) {
                continue;
            }
            score = busy_pixels(c, r) * 3u + (uint32_t)di * 30u + dpen[k];
            if (score < best) {
                best = score;
                bb = r;
                bx = ex;
                by = ey;
            }
        }
    }
    if (best == UINT32_MAX) {
        return;
    }
    ust_raster_style_overlay(&st);
    a = ust_rvertex_make(s.x, s.y, 0, c->o.foreground);
    {
        /* The leader ends at the box's nearest point to the leader's elbow. */
        ust_real lx = (ust_real)(bx < bb.x0 ? bb.x0 : (bx >= bb.x1 ? bb.x1 - 1 : bx));
        ust_real ly = (ust_real)(by < bb.y0 ? bb.y0 : (by >= bb.y1 ? bb.y1 - 1 : by));
        b = ust_rvertex_make(lx, ly, 0, c->o.foreground);
    }
    ust_raster_line(&c->r, &a, &b, &st);
    ust_raster_rect(&c->r, bb.x0, bb.y0, bb.x1, bb.y1, c->o.background, NULL);
    (void)ust_raster_text(&c->r, bb.x0 + pad, bb.y0 + pad, text, c->o.foreground, c->sc);
    L->box[id] = bb;
    L->drawn[id] = true;
}

/* The point at height fraction zf on the vertical edge of box [lo, hi] that is the
 * leftmost (side < 0) or rightmost (side > 0) in the picture: a silhouette edge, so the
 * label's leader points away from the assembly. */
static ust_vec3 side_edge(const ust_view *v, ust_vec3 lo, ust_vec3 hi, ust_real zf, int side)
{
    ust_vec3 best = lo, q, sp;
    ust_real bx = UST_R(0.0);
    bool any = false;
    int k;
    for (k = 0; k < 4; k++) {
        q = usti_v3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, lo.z + zf * (hi.z - lo.z));
        if (ust_view_project(v, q, &sp) &&
            (!any || (side > 0 ? sp.x > bx : sp.x < bx))) {
            best = q;
            bx = sp.x;
            any = true;
        }
    }
    return best;
}

/* The common body of the die set and forming views. */
static ust_status dieset_view(const usti_surf *g, const ust_dieset *dsp, const ust_vec3 *sheet,
                              ust_real w, const ust_scene_opts *o, bool forming,
                              usti_scene_debug *dbg, ust_image *img, ust_arena *out,
                              ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_canvas c;
    ust_dieset ds;
    ust_view v;
    ust_vec3 lo, hi, *gn;
    ust_status st;
    int32_t top;
    ust_real lift;
    char text[200], text2[200], dimtext[32];
    const char *notes[2];
    int32_t fh;
    size_t k = 0;
    ds = *dsp;
    st = usti_canvas_begin(&c, o, true, out, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    top = usti_canvas_title(&c, forming ? "forming sequence" : "die set");
    /* Framed on the open assembly, flanges included, so forming frames line up. */
    lo = usti_v3(ds.x0 - ds.dims.flange_width, ds.y0, ds.z_die_holder_bottom);
    hi = usti_v3(ds.x1 + ds.dims.flange_width, ds.y1, ds.z_punch_holder_top + ds.dims.opening);
    if (!forming) {
        /* Room for the shut height's dimension line beside any side. */
        lo.x -= IN_MM * UST_R(1.4);
        lo.y -= IN_MM * UST_R(1.4);
        hi.x += IN_MM * UST_R(1.4);
        hi.y += IN_MM * UST_R(1.4);
    }
    gn = UST_NEW(scratch, ust_vec3, g->nv);
    if (gn == NULL) {
        st = UST_ENOMEM;
        goto fail;
    }
    if (g->nrm != NULL) {
        memcpy(gn, g->nrm, g->nv * sizeof(ust_vec3));
    } else {
        usti_surf_normals(g, gn);
    }
    lift = ds.dims.opening;
    if (forming) {
        /* The punch descends with w and never cuts into the sheet. */
        size_t i, nv = g->nv;
        lift = (UST_R(1.0) - w) * ds.dims.opening;
        for (i = 0; i < nv; i++) {
            lift = usti_max(lift, sheet[i].z - g->pos[i].z);
        }
    }
    k = 0;
    text[0] = '\0';
    put(text, sizeof text, &k, "shut height ");
    put_num(text, sizeof text, &k, ds.shut_height);
    put(text, sizeof text, &k, " mm, opening ");
    put_num(text, sizeof text, &k, ds.dims.opening);
    put(text, sizeof text, &k, " mm, holders ");
    put_num(text, sizeof text, &k, ds.dims.punch_holder_thickness);
    put(text, sizeof text, &k, "/");
    put_num(text, sizeof text, &k, ds.dims.die_holder_thickness);
    put(text, sizeof text, &k, " mm");
    k = 0;
    text2[0] = '\0';
    if (forming) {
        char num[32];
        (void)ust_format_fixed(num, sizeof num, w, 3);
        put(text2, sizeof text2, &k, "w = ");
        put(text2, sizeof text2, &k, num);
        put(text2, sizeof text2, &k, " (quadratic schedule), punch ");
        put_num(text2, sizeof text2, &k, lift);
        put(text2, sizeof text2, &k, " mm above shut");
    } else {
        put(text2, sizeof text2, &k, "plan ");
        put_num(text2, sizeof text2, &k, ds.x1 - ds.x0);
        put(text2, sizeof text2, &k, " x ");
        put_num(text2, sizeof text2, &k, ds.y1 - ds.y0);
        put(text2, sizeof text2, &k, " mm, back posts ");
        put_num(text2, sizeof text2, &k, ds.dims.post_diameter);
        put(text2, sizeof text2, &k, " dia x ");
        put_num(text2, sizeof text2, &k, ds.post_length);
        put(text2, sizeof text2, &k, " mm");
    }
    notes[0] = text;
    notes[1] = text2;
    fh = usti_canvas_notes(&c, notes, 2, false);
    /* From behind on the right, above: the back posts stand in front of the tools, so
     * both are seen (from the front the punch hides the far one). Labels need room
     * around the assembly: a wider margin in the die set view. */
    if (!forming) {
        c.o.margin += UST_R(0.2);
    }
    st = usti_scene_view(&c, lo, hi, usti_v3(UST_R(1.2), UST_R(1.5), UST_R(0.9)), 0,
                         (ust_real)top, (ust_real)c.o.w, (ust_real)((int32_t)c.o.h - top - fh),
                         &v);
    if (st != UST_OK) {
        goto fail;
    }
    st = draw_assembly(&c, &v, &ds, g, gn, sheet, lift, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    if (!forming) {
        ust_real xr = ds.x1 + ds.dims.flange_width;

        labels L;
        int near_post;
        ust_real zph0 = ds.z_punch_top + lift;
        ust_vec3 a, b;
        memset(&L, 0, sizeof L);
        L.c = &c;
        L.area = usti_rect_make(0, top, (int32_t)c.o.w, (int32_t)c.o.h - fh);
        {
            /* The sheet's screen box: no label over the part. */
            size_t i, nv = g->nv;
            bool any = false;
            for (i = 0; i < nv; i++) {
                ust_vec3 q;
                if (!ust_view_project(&v, sheet[i], &q)) {
                    continue;
                }
                if (!any) {
                    L.sheet = usti_rect_make((int32_t)q.x, (int32_t)q.y, (int32_t)q.x + 1,
                                             (int32_t)q.y + 1);
                    any = true;
                }
                L.sheet.x0 = (int32_t)q.x < L.sheet.x0 ? (int32_t)q.x : L.sheet.x0;
                L.sheet.y0 = (int32_t)q.y < L.sheet.y0 ? (int32_t)q.y : L.sheet.y0;
                L.sheet.x1 = (int32_t)q.x + 1 > L.sheet.x1 ? (int32_t)q.x + 1 : L.sheet.x1;
                L.sheet.y1 = (int32_t)q.y + 1 > L.sheet.y1 ? (int32_t)q.y + 1 : L.sheet.y1;
            }
        }
        {
            /* The shut height, dimensioned beyond the holders' corner that is furthest
             * right in the picture (clear of the assembly's silhouette). */
            ust_raster_style ls;
            ust_rgb dim = {180, 20, 20};
            ust_real xm = (ds.x0 + ds.x1) * UST_R(0.5), xl = ds.x0 - ds.dims.flange_width;
            ust_vec3 foot[4], from[4], sp;
            ust_real bx = UST_R(0.0);
            int q, pick = 0;
            (void)xm;
            for (q = 0; q < 4; q++) {
                ust_real cx = (q & 1) ? xr : xl, cy = (q & 2) ? ds.y1 : ds.y0;
                ust_real sx = (q & 1) ? UST_R(1.0) : UST_R(-1.0);
                ust_real sy = (q & 2) ? UST_R(1.0) : UST_R(-1.0);
                from[q] = usti_v3(cx, cy, 0);
                foot[q] = usti_v3(cx + sx * IN_MM * UST_R(0.7), cy + sy * IN_MM * UST_R(0.7), 0);
            }
            for (q = 0; q < 4; q++) {
                foot[q].z = from[q].z = ds.z_die_holder_bottom;
                if (ust_view_project(&v, foot[q], &sp) && (q == 0 || sp.x > bx)) {
                    bx = sp.x;
                    pick = q;
                }
            }
            a = foot[pick];
            b = usti_v3(a.x, a.y, ds.z_die_holder_bottom + ds.shut_height);
            {
                /* the ticks run from the assembly's side to 0.3 in beyond the line */
                ust_vec3 t0 = from[pick];
                ust_vec3 t1 = usti_v3_add(a, usti_v3_scale(usti_v3_sub(a, t0), UST_R(0.3)));
                ust_raster_style_overlay(&ls);
                ust_raster_line3(&c.r, &v, a, b, dim, &ls);
                ust_raster_line3(&c.r, &v, t0, t1, dim, &ls);
                ust_raster_line3(&c.r, &v, usti_v3(t0.x, t0.y, b.z), usti_v3(t1.x, t1.y, b.z),
                                 dim, &ls);
            }
            {
                ust_vec3 sa, sb;
                if (ust_view_project(&v, a, &sa) && ust_view_project(&v, b, &sb)) {
                    int32_t x0 = (int32_t)usti_min(sa.x, sb.x), x1 = (int32_t)usti_max(sa.x, sb.x);
                    int32_t y0 = (int32_t)usti_min(sa.y, sb.y), y1 = (int32_t)usti_max(sa.y, sb.y);
                    L.dim = usti_rect_make(x0 - 2, y0, x1 + 3, y1 + 1);
                }
            }
        }
        /* The post and bushing furthest right in the picture carry their labels. */
        {
            ust_vec3 s0, s1;
            near_post = ust_view_project(&v, usti_v3(ds.post[1].x, ds.post[1].y, zph0), &s1) &&
                                ust_view_project(&v, usti_v3(ds.post[0].x, ds.post[0].y, zph0),
                                                 &s0) &&
                                s0.x > s1.x
                            ? 0
                            : 1;
        }
        label(&L, &v,
              side_edge(&v, usti_v3(ds.x0, ds.y0, zph0),
                        usti_v3(ds.x1, ds.y1, ds.z_punch_holder_top + lift), UST_R(0.5), -1),
              -1, "punch holder");
        label(&L, &v,
              side_edge(&v, usti_v3(ds.part_min.x, ds.part_min.y, zph0 - ds.dims.punch_base),
                        usti_v3(ds.part_max.x, ds.part_max.y, zph0), UST_R(0.5), -1),
              -1, "punch");
        label(&L, &v,
              side_edge(&v, usti_v3(ds.part_min.x, ds.part_min.y, ds.z_die_bottom),
                        usti_v3(ds.part_max.x, ds.part_max.y, ds.part_min.z), UST_R(0.5), -1),
              -1, "die");
        label(&L, &v,
              side_edge(&v, usti_v3(ds.x0, ds.y0, ds.z_die_holder_bottom),
                        usti_v3(ds.x1, ds.y1, ds.z_die_holder_top), UST_R(0.5), -1),
              -1, "die holder");
        label(&L, &v,
              usti_v3(ds.post[near_post].x, ds.post[near_post].y,
                      ds.z_die_holder_top + ds.post_length * UST_R(0.3)),
              1, "guide posts");
        label(&L, &v,
              usti_v3(ds.post[near_post].x, ds.post[near_post].y,
                      zph0 - ds.dims.bushing_length * UST_R(0.5)),
              1, "bushing");
        k = 0;
        dimtext[0] = '\0';
        put(dimtext, sizeof dimtext, &k, "shut ");
        put_num(dimtext, sizeof dimtext, &k, ds.shut_height);
        {
            ust_vec3 sa;
            int sd = ust_view_project(&v, a, &sa) && sa.x < (ust_real)c.o.w * UST_R(0.5) ? -1 : 1;
            label(&L, &v, usti_v3(a.x, a.y, (a.z + b.z) * UST_R(0.5)), sd, dimtext);
        }
        if (dbg != NULL) {
            unsigned q;
            dbg->label_count = L.count;
            dbg->sheet = L.sheet;
            for (q = 0; q < L.count; q++) {
                dbg->label[q] = L.box[q];
                dbg->label_drawn[q] = L.drawn[q];
            }
        }
    }
    (void)usti_canvas_notes(&c, notes, 2, true);
    ust_arena_restore(scratch, ms);
    *img = c.r.img;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return ust_diag_set(diag, st, "%s view: %s", forming ? "forming" : "die set",
                        ust_status_str(st));
}

ust_status ust_scene_dieset(const ust_grid *g, const ust_dieset_dims *d, const ust_scene_opts *o,
                            ust_image *img, ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    return usti_scene_dieset_dbg(g, d, o, NULL, img, out, scratch, diag);
}

ust_status usti_scene_dieset_dbg(const ust_grid *g, const ust_dieset_dims *d,
                                 const ust_scene_opts *o, usti_scene_debug *dbg, ust_image *img,
                                 ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    usti_surf sf;
    ust_dieset ds;
    ust_status st;
    if (g == NULL || g->pos == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "die set: no part grid");
    }
    if (dbg != NULL) {
        memset(dbg, 0, sizeof *dbg);
    }
    st = ust_dieset_compute(g, d, &ds, diag);
    if (st != UST_OK) {
        return st;
    }
    usti_surf_grid(&sf, g->pos, g->nrm, g->m, g->n);
    return dieset_view(&sf, &ds, g->pos, UST_R(1.0), o, false, dbg, img, out, scratch, diag);
}

/* The sheet at w, (1 - w) start + w part vertex by vertex, into sheet[0..nv-1]. */
static void forming_sheet(const ust_vec3 *start, const ust_vec3 *part, size_t nv, ust_real w,
                          ust_vec3 *sheet)
{
    size_t i;
    for (i = 0; i < nv; i++) {
        ust_vec3 a = start[i], b = part[i];
        sheet[i] = usti_v3(a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.z + w * (b.z - a.z));
    }
}

ust_status ust_scene_forming(const ust_grid *part, const ust_grid *start, ust_real w,
                             const ust_dieset_dims *d, const ust_scene_opts *o, ust_image *img,
                             ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    ust_vec3 *sheet;
    ust_status st;
    size_t nv;
    ust_dieset ds;
    usti_surf sf;
    if (part == NULL || part->pos == NULL || start == NULL || start->pos == NULL ||
        start->m != part->m || start->n != part->n || part->m < 2 || part->n < 2 ||
        !usti_isfinite(w)) {
        return ust_diag_set(diag, UST_EINVAL,
                            "forming view: the start sheet must be %u x %u "
                            "like the part",
                            part != NULL ? (unsigned)part->m : 0u,
                            part != NULL ? (unsigned)part->n : 0u);
    }
    st = ust_dieset_compute(part, d, &ds, diag);
    if (st != UST_OK) {
        return st;
    }
    w = w < UST_R(0.0) ? UST_R(0.0) : (w > UST_R(1.0) ? UST_R(1.0) : w);
    nv = (size_t)part->m * part->n;
    /* The sheet sits at the bottom of scratch, below everything the view allocates. */
    sheet = UST_NEW(scratch, ust_vec3, nv);
    if (sheet == NULL) {
        return ust_diag_set(diag, UST_ENOMEM, "forming view: out of memory");
    }
    forming_sheet(start->pos, part->pos, nv, w, sheet);
    usti_surf_grid(&sf, part->pos, part->nrm, part->m, part->n);
    st = dieset_view(&sf, &ds, sheet, w, o, true, NULL, img, out, scratch, diag);
    ust_arena_restore(scratch, ms);
    return st;
}

/* The die set (start NULL) or forming (start given) view of mesh m. */
static ust_status mesh_dieset_view(const ust_mesh *m, const ust_vec3 *start, ust_real w,
                                   const ust_dieset_dims *d, const ust_scene_opts *o,
                                   ust_image *img, ust_arena *out, ust_arena *scratch,
                                   ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    const char *name = start != NULL ? "forming view" : "die set view";
    ust_vec3 *sheet = NULL;
    ust_dieset ds;
    usti_surf sf;
    ust_status st = usti_mesh_check(m, name, diag);
    if (st != UST_OK) {
        return st;
    }
    if (!usti_isfinite(w)) {
        return ust_diag_set(diag, UST_EINVAL, "%s: w is not finite", name);
    }
    st = ust_dieset_compute_mesh(m, d, &ds, diag);
    if (st != UST_OK) {
        return st;
    }
    w = w < UST_R(0.0) ? UST_R(0.0) : (w > UST_R(1.0) ? UST_R(1.0) : w);
    if (start != NULL) {
        sheet = UST_NEW(scratch, ust_vec3, m->vertex_count);
        if (sheet == NULL) {
            return ust_diag_set(diag, UST_ENOMEM, "%s: out of memory", name);
        }
        forming_sheet(start, m->pos, m->vertex_count, w, sheet);
    }
    st = usti_surf_mesh(&sf, m, scratch);
    if (st == UST_OK) {
        st = dieset_view(&sf, &ds, sheet != NULL ? sheet : m->pos, start != NULL ? w : UST_R(1.0),
                         o, start != NULL, NULL, img, out, scratch, diag);
    } else {
        st = ust_diag_set(diag, st, "%s: %s", name, ust_status_str(st));
    }
    ust_arena_restore(scratch, ms);
    return st;
}

ust_status ust_scene_dieset_mesh(const ust_mesh *m, const ust_dieset_dims *d,
                                 const ust_scene_opts *o, ust_image *img, ust_arena *out,
                                 ust_arena *scratch, ust_diag *diag)
{
    return mesh_dieset_view(m, NULL, UST_R(1.0), d, o, img, out, scratch, diag);
}

ust_status ust_scene_forming_mesh(const ust_mesh *m, const ust_vec3 *start, ust_real w,
                                  const ust_dieset_dims *d, const ust_scene_opts *o,
                                  ust_image *img, ust_arena *out, ust_arena *scratch,
                                  ust_diag *diag)
{
    if (start == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "forming view: no start sheet");
    }
    return mesh_dieset_view(m, start, w, d, o, img, out, scratch, diag);
}

/* ---- Start sheets ---------------------------------------------------------------------- */

static ust_real plane_z(const ust_vec3 *pos, size_t nv, bool thesis_min_z)
{
    ust_vec3 lo, hi;
    if (!usti_bbox(pos, nv, &lo, &hi)) {
        return UST_R(0.0);
    }
    return thesis_min_z ? lo.z : hi.z;
}

/* The blank points b[0..nv-1] moved rigidly onto the footprint (x, y) of the part points
 * p by least squares, at height z, into pos (which may serve as the footprint's storage:
 * the inverse direction of ust_scene_blank's alignment). */
static void blank_on_plane(const ust_vec3 *part, const ust_vec2 *b, size_t nv, ust_real z,
                           ust_vec3 *pos)
{
    size_t i;
    ust_real cs, sn;
    ust_vec2 t;
    for (i = 0; i < nv; i++) {
        pos[i] = usti_v3(part[i].x, part[i].y, 0);
    }
    {
        /* Least squares over pairs (blank -> footprint), accumulated in place. */
        ust_real ax = 0, ay = 0, bx = 0, by = 0, sd = 0, sx = 0, inv = UST_R(1.0) / (ust_real)nv,
                 ang;
        for (i = 0; i < nv; i++) {
            ax += b[i].x;
            ay += b[i].y;
            bx += pos[i].x;
            by += pos[i].y;
        }
        ax *= inv;
        ay *= inv;
        bx *= inv;
        by *= inv;
        for (i = 0; i < nv; i++) {
            ust_real px = b[i].x - ax, py = b[i].y - ay;
            ust_real qx = pos[i].x - bx, qy = pos[i].y - by;
            sd += px * qx + py * qy;
            sx += px * qy - py * qx;
        }
        ang = usti_atan2(sx, sd);
        cs = usti_cos(ang);
        sn = usti_sin(ang);
        t.x = bx - (cs * ax - sn * ay);
        t.y = by - (sn * ax + cs * ay);
    }
    for (i = 0; i < nv; i++) {
        ust_vec2 p = b[i];
        pos[i] = usti_v3(cs * p.x - sn * p.y + t.x, sn * p.x + cs * p.y + t.y, z);
    }
}

ust_status ust_forming_flat_start(const ust_grid *part, bool thesis_min_z, ust_vec3 *pos,
                                  ust_grid *start)
{
    size_t i, nv;
    ust_real z;
    if (part == NULL || part->pos == NULL || part->m < 2 || part->n < 2 || pos == NULL) {
        return UST_EINVAL;
    }
    nv = (size_t)part->m * part->n;
    z = plane_z(part->pos, nv, thesis_min_z);
    for (i = 0; i < nv; i++) {
        pos[i] = usti_v3(part->pos[i].x, part->pos[i].y, z);
    }
    *start = *part;
    start->pos = pos;
    start->nrm = NULL;
    return UST_OK;
}

ust_status ust_forming_blank_start(const ust_grid *part, const ust_blank *b, bool thesis_min_z,
                                   ust_vec3 *pos, ust_grid *start)
{
    size_t nv;
    if (part == NULL || part->pos == NULL || b == NULL || b->pos == NULL || pos == NULL ||
        b->m != part->m || b->n != part->n || part->m < 2 || part->n < 2) {
        return UST_EINVAL;
    }
    nv = (size_t)part->m * part->n;
    blank_on_plane(part->pos, b->pos, nv, plane_z(part->pos, nv, thesis_min_z), pos);
    *start = *part;
    start->pos = pos;
    start->nrm = NULL;
    return UST_OK;
}

ust_status ust_forming_flat_start_mesh(const ust_mesh *m, bool thesis_min_z, ust_vec3 *pos)
{
    size_t i;
    ust_real z;
    ust_vec3 lo, hi;
    if (m == NULL || m->pos == NULL || pos == NULL || !ust_mesh_bbox(m, &lo, &hi)) {
        return UST_EINVAL;
    }
    z = thesis_min_z ? lo.z : hi.z;
    for (i = 0; i < m->vertex_count; i++) {
        pos[i] = usti_v3(m->pos[i].x, m->pos[i].y, z);
    }
    return UST_OK;
}

ust_status ust_forming_blank_start_mesh(const ust_mesh *m, const ust_mesh_blank *b,
                                        bool thesis_min_z, ust_vec3 *pos)
{
    ust_vec3 lo, hi;
    if (m == NULL || m->pos == NULL || b == NULL || b->pos == NULL || pos == NULL ||
        b->vertex_count != m->vertex_count || m->vertex_count < 1 ||
        !ust_mesh_bbox(m, &lo, &hi)) {
        return UST_EINVAL;
    }
    blank_on_plane(m->pos, b->pos, m->vertex_count, thesis_min_z ? lo.z : hi.z, pos);
    return UST_OK;
}
