/* The part and strain views and what the 3D views share (the part's view direction and
 * light, surfaces, legends); the canvas they draw on is scene_canvas.c's.
 * SPDX-License-Identifier: MIT
 *
 * References: thesis 7.5.1 (the surface rendered as a triangle mesh with normals for
 * lighting) and 6.3 with figures 30 and 31 (strains as colour-coded images, violet for
 * tension and red for compression). Complexity: O(m n) per view plus the pixels drawn;
 * scratch O(w h + m n), see the *_scratch_size functions.
 */
#include "scene_internal.h"

/* ---- The part's own view ------------------------------------------------------------------ */

/* The tilt of the automatic part view away from the punch direction (degrees), and the
 * share of the area below which a view counts as nearly edge-on. */
#define PART_TILT_DEG UST_R(30.0)
#define PART_EDGE_ON UST_R(0.25)
#define PART_DISH UST_R(0.6)
#define PART_AZIMUTH_DEG UST_R(15.0)
/* The part and strain views' light: at least this ambient term (two-sided, so no side
 * of the sheet renders darker than this share of its colour). */
#define PART_AMBIENT UST_R(0.45)

void usti_part_light(ust_light *l)
{
    if (l->ambient < PART_AMBIENT) {
        l->ambient = PART_AMBIENT;
    }
    if (l->diffuse > UST_R(1.0) - l->ambient) {
        l->diffuse = UST_R(1.0) - l->ambient;
    }
    l->two_sided = true;
}

static bool unit3(ust_vec3 a, ust_vec3 *u)
{
    ust_real l = usti_v3_len(a);
    if (!(l > UST_R(0.0)) || !usti_isfinite(l)) {
        return false;
    }
    *u = usti_v3_scale(a, UST_R(1.0) / l);
    return true;
}

/* The vector area of cell (i, j) of an m x n grid: half the cross product of its
 * diagonals (exact for a planar quad); zero if a corner is not finite. */
static ust_vec3 cell_area(const ust_vec3 *p, uint32_t n, uint32_t i, uint32_t j)
{
    size_t a = (size_t)i * n + j;
    ust_vec3 d1 = usti_v3_sub(p[a + n + 1], p[a]), d2 = usti_v3_sub(p[a + 1], p[a + n]);
    ust_vec3 c = usti_v3_scale(usti_v3_cross(d1, d2), UST_R(0.5));
    if (!usti_isfinite(c.x) || !usti_isfinite(c.y) || !usti_isfinite(c.z)) {
        return usti_v3(0, 0, 0);
    }
    return c;
}

/* The elements whose vector areas the automatic view weighs: the cells of a grid (their
 * quads), the triangles of a mesh. */
static size_t surf_elems(const usti_surf *s)
{
    return s->tri != NULL ? s->nt : (size_t)(s->m - 1u) * (s->n - 1u);
}

/* The vector area of element e of s (cell_area of a grid cell; half the cross product of a
 * mesh triangle's edges); zero if a corner is not finite. */
static ust_vec3 elem_area(const usti_surf *s, size_t e)
{
    if (s->tri == NULL) {
        return cell_area(s->pos, s->n, (uint32_t)(e / (s->n - 1u)), (uint32_t)(e % (s->n - 1u)));
    } else {
        const uint32_t *t = s->tri + 3u * e;
        ust_vec3 a = s->pos[t[0]];
        ust_vec3 c = usti_v3_scale(usti_v3_cross(usti_v3_sub(s->pos[t[1]], a),
                                                 usti_v3_sub(s->pos[t[2]], a)),
                                   UST_R(0.5));
        if (!usti_isfinite(c.x) || !usti_isfinite(c.y) || !usti_isfinite(c.z)) {
            return usti_v3(0, 0, 0);
        }
        return c;
    }
}

/* The area the surface shows to a viewer along unit v: each element's area projected on
 * v, counted when side `s` of it (+1: its normal's side, -1: the other, 0: either) faces
 * the viewer. With total: the elements' total area into *total. */
static ust_real shown_area(const usti_surf *sf, ust_vec3 v, ust_real s, ust_real *total)
{
    usti_ksum k = {0, 0}, t = {0, 0};
    size_t e, ne = surf_elems(sf);
    for (e = 0; e < ne; e++) {
        ust_vec3 c = elem_area(sf, e);
        ust_real d = usti_v3_dot(c, v);
        if (s != UST_R(0.0)) {
            d *= s;
        } else {
            d = usti_fabs(d);
        }
        if (d > UST_R(0.0)) {
            usti_ksum_add(&k, d);
        }
        if (total != NULL) {
            usti_ksum_add(&t, usti_v3_len(c));
        }
    }
    if (total != NULL) {
        *total = t.s;
    }
    return k.s;
}

void usti_part_view_dir(const ust_grid *g, ust_vec3 punch, ust_vec3 *dir, ust_vec3 *up)
{
    usti_surf s;
    usti_surf_grid(&s, g->pos, g->nrm, g->m, g->n);
    usti_surf_view_dir(&s, punch, dir, up);
}

void usti_surf_view_dir(const usti_surf *sf, ust_vec3 punch, ust_vec3 *dir, ust_vec3 *up)
{
    const ust_vec3 *p = sf->pos;
    size_t k, e, ne = surf_elems(sf), nv = sf->nv, cnt = 0;
    ust_vec3 b, va = usti_v3(0, 0, 0), e1, e2, ax[2], best = usti_v3(0, 0, 1);
    ust_real total = UST_R(0.0), side = UST_R(0.0), sxx = 0, syy = 0, sxy = 0, mx = 0, my = 0;
    ust_real best_score = -UST_R(1.0), ct, st, ang;
    int pass, a, sg;
    for (e = 0; e < ne; e++) {
        va = usti_v3_add(va, elem_area(sf, e));
    }
    (void)shown_area(sf, usti_v3(0, 0, 1), 0, &total);
    /* The direction the punch comes from: given, else the sheet's vector area (the way
     * its normals face on the whole) turned towards +z (the press axis: a sheet can be
     * met from either side) when the sheet is dish-like (the vector area at least
     * PART_DISH of the area), else +z (closed, twisted or wall-like shapes). */
    if (!unit3(punch, &b)) {
        if (usti_v3_len(va) >= PART_DISH * total && unit3(va, &b)) {
            if (b.z < UST_R(0.0)) {
                b = usti_v3_scale(b, UST_R(-1.0));
            }
        } else {
            b = usti_v3(0, 0, 1);
        }
    }
    /* The side the punch meets: the one the vector area turns to b; none (both count)
     * when the sheet is edge-on to b on the whole. */
    {
        ust_real f = usti_v3_dot(va, b);
        side = f > UST_R(0.05) * total ? UST_R(1.0) : (f < -UST_R(0.05) * total ? UST_R(-1.0) : 0);
    }
    /* The long axis: the principal axis of the points projected across b. */
    e1 = usti_fabs(b.x) < UST_R(0.9) ? usti_v3(1, 0, 0) : usti_v3(0, 1, 0);
    e1 = usti_v3_sub(e1, usti_v3_scale(b, usti_v3_dot(e1, b)));
    (void)unit3(e1, &e1);
    e2 = usti_v3_cross(b, e1);
    for (k = 0; k < nv; k++) {
        if (usti_isfinite(p[k].x) && usti_isfinite(p[k].y) && usti_isfinite(p[k].z)) {
            mx += usti_v3_dot(p[k], e1);
            my += usti_v3_dot(p[k], e2);
            cnt++;
        }
    }
    if (cnt > 0) {
        mx /= (ust_real)cnt;
        my /= (ust_real)cnt;
    }
    for (k = 0; k < nv; k++) {
        if (usti_isfinite(p[k].x) && usti_isfinite(p[k].y) && usti_isfinite(p[k].z)) {
            ust_real x = usti_v3_dot(p[k], e1) - mx, y = usti_v3_dot(p[k], e2) - my;
            sxx += x * x;
            syy += y * y;
            sxy += x * y;
        }
    }
    ang = UST_R(0.5) * usti_atan2(UST_R(2.0) * sxy, sxx - syy);
    ax[0] = usti_v3_add(usti_v3_scale(e1, usti_cos(ang)), usti_v3_scale(e2, usti_sin(ang)));
    ax[1] = usti_v3_cross(b, ax[0]);
    /* From the punch side, tilted about the long axis (then the short one; 60 degrees
     * only when 30 leave the sheet nearly edge-on): the candidate showing the most of the
     * punch's side, the one towards the front (-y), then the right (+x), on a tie. */
    for (pass = 0; pass < 2; pass++) {
        ust_real t = (pass == 0 ? PART_TILT_DEG : UST_R(2.0) * PART_TILT_DEG) * UST_PI / UST_R(180.0);
        ct = usti_cos(t);
        st = usti_sin(t);
        for (a = 0; a < 2; a++) {
            ust_vec3 side_dir = usti_v3_cross(ax[a], b);
            if (side_dir.y > UST_R(1e-9) || (!(side_dir.y < -UST_R(1e-9)) && side_dir.x < 0)) {
                side_dir = usti_v3_scale(side_dir, UST_R(-1.0));
            }
            for (sg = 0; sg < 2; sg++) {
                ust_vec3 v = usti_v3_add(usti_v3_scale(b, ct),
                                         usti_v3_scale(side_dir, sg == 0 ? st : -st));
                ust_real sc = shown_area(sf, v, side, NULL);
                if (sc > best_score * UST_R(1.02)) {
                    best_score = sc;
                    best = v;
                }
            }
            if (pass == 0 && a == 0 && best_score >= PART_EDGE_ON * total) {
                break; /* the long axis is enough */
            }
        }
        if (best_score >= PART_EDGE_ON * total) {
            break;
        }
    }
    /* Turned 15 degrees about b (the eye towards the end of the long axis at +x), so that
     * the part's relief reads in three dimensions rather than as a plan. */
    {
        ust_real az = PART_AZIMUTH_DEG * UST_PI / UST_R(180.0), along = usti_v3_dot(best, b);
        ust_vec3 across = usti_v3_sub(best, usti_v3_scale(b, along)), turn = usti_v3_cross(b, across);
        /* the eye towards the end of the long axis at +x (as the old fixed view) */
        if (ax[0].x < UST_R(0.0)) {
            ax[0] = usti_v3_scale(ax[0], UST_R(-1.0));
        }
        if (usti_v3_dot(turn, ax[0]) < UST_R(0.0) ||
            (usti_v3_dot(turn, ax[0]) == UST_R(0.0) && turn.x < UST_R(0.0))) {
            turn = usti_v3_scale(turn, UST_R(-1.0));
        }
        best = usti_v3_add(usti_v3_add(usti_v3_scale(b, along), usti_v3_scale(across, usti_cos(az))),
                           usti_v3_scale(turn, usti_sin(az)));
    }
    *dir = best;
    /* The part upright: +z up in the picture, unless the view looks nearly along z
     * (then the punch's direction, else +y). */
    if (usti_fabs(best.z) < UST_R(0.95)) {
        *up = usti_v3(0, 0, 1);
    } else if (!unit3(usti_v3_sub(b, usti_v3_scale(best, usti_v3_dot(b, best))), up)) {
        *up = usti_v3(0, 1, 0);
    }
}

ust_status usti_frame_points(const usti_canvas *c, const ust_vec3 *p, size_t n, ust_vec3 dir,
                             ust_vec3 up, ust_real vx, ust_real vy, ust_real vw, ust_real vh,
                             ust_view *v)
{
    ust_camera cam;
    ust_vec3 d;
    ust_status st;
    if (c->o.camera != NULL) {
        return ust_view_init(v, c->o.camera, vx, vy, vw, vh);
    }
    if (!unit3(dir, &d)) {
        return UST_EINVAL;
    }
    if (usti_v3_len(usti_v3_cross(d, up)) <= UST_R(1e-6) * usti_v3_len(up)) {
        up = usti_fabs(d.z) < UST_R(0.9) ? usti_v3(0, 0, 1) : usti_v3(0, 1, 0);
    }
    memset(&cam, 0, sizeof cam);
    st = ust_camera_frame_points(&cam, p, n, d, up, c->o.projection, c->o.fov_y, vw / vh,
                                 c->o.margin);
    if (st != UST_OK) {
        return st;
    }
    return ust_view_init(v, &cam, vx, vy, vw, vh);
}

ust_status usti_part_view(const usti_canvas *c, const ust_grid *g, ust_real vx, ust_real vy,
                          ust_real vw, ust_real vh, ust_view *v)
{
    usti_surf s;
    usti_surf_grid(&s, g->pos, g->nrm, g->m, g->n);
    return usti_surf_view(c, &s, vx, vy, vw, vh, v);
}

ust_status usti_surf_view(const usti_canvas *c, const usti_surf *s, ust_real vx, ust_real vy,
                          ust_real vw, ust_real vh, ust_view *v)
{
    ust_vec3 dir = c->o.view_dir, up = c->o.up;
    if (usti_v3_dot(dir, dir) == UST_R(0.0)) {
        ust_vec3 aup;
        usti_surf_view_dir(s, c->o.punch, &dir, &aup);
        if (usti_v3_dot(up, up) == UST_R(0.0)) {
            up = aup;
        }
    } else if (usti_v3_dot(up, up) == UST_R(0.0)) {
        up = usti_v3(0, 0, 1);
    }
    return usti_frame_points(c, s->pos, s->nv, dir, up, vx, vy, vw, vh, v);
}

void usti_grid_normals(const ust_vec3 *pos, uint32_t m, uint32_t n, ust_vec3 *nrm)
{
    uint32_t i, j;
    for (i = 0; i < m; i++) {
        uint32_t ia = i > 0 ? i - 1 : 0, ib = i + 1 < m ? i + 1 : i;
        for (j = 0; j < n; j++) {
            uint32_t ja = j > 0 ? j - 1 : 0, jb = j + 1 < n ? j + 1 : j;
            ust_vec3 du = usti_v3_sub(pos[(size_t)ib * n + j], pos[(size_t)ia * n + j]);
            ust_vec3 dv = usti_v3_sub(pos[(size_t)i * n + jb], pos[(size_t)i * n + ja]);
            nrm[(size_t)i * n + j] = usti_v3_cross(du, dv);
        }
    }
}

uint32_t usti_grid_step(const ust_scene_opts *o, uint32_t m, uint32_t n)
{
    uint32_t big = m > n ? m : n;
    if (o->grid_step > 0) {
        return o->grid_step;
    }
    return big <= 17 ? 1u : (big - 1u + 8u) / 16u;
}

void usti_draw_triad(usti_canvas *c, const ust_view *v, int32_t x, int32_t y, int32_t len)
{
    static const char *const names[3] = {"x", "y", "z"};
    ust_rgb col[3];
    ust_raster_style s;
    int k;
    col[0] = ust_rgb_from_real(200, 30, 30);
    col[1] = ust_rgb_from_real(20, 150, 20);
    col[2] = ust_rgb_from_real(30, 60, 210);
    ust_raster_style_overlay(&s);
    s.width = (ust_real)c->sc + UST_R(0.5);
    for (k = 0; k < 3; k++) {
        /* The axis in camera coordinates: right and up components. */
        ust_vec3 a = usti_v3(k == 0 ? 1 : 0, k == 1 ? 1 : 0, k == 2 ? 1 : 0);
        ust_real dx = usti_v3_dot(a, v->right), dy = usti_v3_dot(a, v->up);
        ust_rvertex p = ust_rvertex_make((ust_real)x, (ust_real)y, 0, col[k]);
        ust_rvertex q = ust_rvertex_make((ust_real)x + dx * (ust_real)len, (ust_real)y - dy * (ust_real)len,
                                0, col[k]);
        ust_raster_line(&c->r, &p, &q, &s);
        ust_raster_text_at(&c->r, (int32_t)(q.x + dx * (ust_real)(4 * c->sc)),
                           (int32_t)(q.y - dy * (ust_real)(4 * c->sc)),
                           UST_ANCHOR_HCENTER | UST_ANCHOR_VCENTER, names[k], col[k], c->sc);
    }
}

/* ---- Surfaces ---------------------------------------------------------------------------- */

void usti_surf_grid(usti_surf *s, const ust_vec3 *pos, const ust_vec3 *nrm, uint32_t m,
                    uint32_t n)
{
    memset(s, 0, sizeof *s);
    s->pos = pos;
    s->nrm = nrm;
    s->m = m;
    s->n = n;
    s->nv = (size_t)m * n;
    s->nt = (m < 2 || n < 2) ? 0 : 2u * (size_t)(m - 1u) * (n - 1u);
}

ust_status usti_mesh_check(const ust_mesh *msh, const char *view, ust_diag *diag)
{
    ust_status st;
    if (msh == NULL || msh->pos == NULL || msh->tri == NULL || msh->vertex_count < 3 ||
        msh->triangle_count < 1 || msh->vertex_count > UST_MESH_MAX ||
        msh->triangle_count > UST_MESH_MAX) {
        return ust_diag_set(diag, UST_EINVAL, "%s: the mesh needs positions and at least one "
                                              "triangle", view);
    }
    st = ust_mesh_validate(msh, diag); /* its message names the triangle or vertex */
    return st;
}

bool usti_surf_shape(usti_surf *s, const ust_mesh *msh)
{
    memset(s, 0, sizeof *s);
    if (msh == NULL || msh->vertex_count < 3 || msh->triangle_count < 1) {
        return false;
    }
    s->tri = msh->tri;
    s->nv = msh->vertex_count;
    s->nt = msh->triangle_count;
    return true;
}

size_t usti_surf_mesh_size(const ust_mesh *msh)
{
    size_t t = msh->triangle_count;
    return ust_arena_cost(ust_mesh_topology_out_size(msh)) + ust_mesh_topology_scratch_size(msh) +
           ust_arena_cost(6u * t * sizeof(uint32_t));
}

ust_status usti_surf_mesh(usti_surf *s, const ust_mesh *msh, ust_arena *scratch)
{
    ust_arena topo_out;
    ust_mesh_topology topo;
    ust_status st;
    uint32_t *line;
    size_t t, nt = msh->triangle_count, nl = 0;
    st = ust_arena_split(scratch, ust_mesh_topology_out_size(msh), &topo_out);
    if (st != UST_OK) {
        return st;
    }
    st = ust_mesh_topology_build(msh, &topo, &topo_out, scratch, NULL);
    if (st != UST_OK) {
        return st;
    }
    line = UST_NEW(scratch, uint32_t, 6u * nt);
    if (line == NULL) {
        return UST_ENOMEM;
    }
    for (t = 0; t < nt; t++) {
        int k;
        for (k = 0; k < 3; k++) {
            uint32_t o = topo.opposite[3u * t + (size_t)k];
            bool draw;
            if (o == UST_MESH_BOUNDARY || o == UST_MESH_NONMANIFOLD) {
                draw = true;
            } else {
                size_t ot = o / 3u;
                draw = ot > t && msh->tface != NULL && msh->tface[ot] != msh->tface[t];
            }
            if (draw) {
                line[2u * nl] = msh->tri[3u * t + (size_t)k];
                line[2u * nl + 1u] = msh->tri[3u * t + (size_t)((k + 1) % 3)];
                nl++;
            }
        }
    }
    memset(s, 0, sizeof *s);
    s->pos = msh->pos;
    s->nrm = msh->nrm;
    s->nv = msh->vertex_count;
    s->tri = msh->tri;
    s->nt = nt;
    s->line = line;
    s->line_count = nl;
    s->loop_count = topo.boundary_loops;
    s->loop_start = topo.loop_start;
    s->loop_vertex = topo.loop_vertex;
    return UST_OK;
}

void usti_surf_tri(const usti_surf *s, size_t t, size_t v[3])
{
    if (s->tri != NULL) {
        v[0] = s->tri[3u * t];
        v[1] = s->tri[3u * t + 1u];
        v[2] = s->tri[3u * t + 2u];
    } else {
        ust_grid g;
        memset(&g, 0, sizeof g);
        g.m = s->m;
        g.n = s->n;
        ust_grid_triangle(&g, t, v);
    }
}

void usti_surf_normals(const usti_surf *s, ust_vec3 *nrm)
{
    size_t i, t;
    if (s->tri == NULL) {
        usti_grid_normals(s->pos, s->m, s->n, nrm);
        return;
    }
    for (i = 0; i < s->nv; i++) {
        nrm[i] = usti_v3(0, 0, 0);
    }
    for (t = 0; t < s->nt; t++) {
        const uint32_t *q = s->tri + 3u * t;
        ust_vec3 a = s->pos[q[0]];
        ust_vec3 c = usti_v3_cross(usti_v3_sub(s->pos[q[1]], a), usti_v3_sub(s->pos[q[2]], a));
        int k;
        if (!usti_isfinite(c.x) || !usti_isfinite(c.y) || !usti_isfinite(c.z)) {
            continue;
        }
        for (k = 0; k < 3; k++) {
            nrm[q[k]] = usti_v3_add(nrm[q[k]], c);
        }
    }
}

void usti_surf_draw_mesh(const usti_surf *sf, const ust_vec3 *pos, const ust_vec3 *nrm,
                         ust_draw_mesh *mesh)
{
    memset(mesh, 0, sizeof *mesh);
    mesh->pos = pos;
    mesh->nrm = nrm;
    mesh->vertex_count = sf->nv;
    if (sf->tri != NULL) {
        mesh->tri = sf->tri;
        mesh->tri_count = sf->nt;
    } else {
        mesh->grid_m = sf->m;
        mesh->grid_n = sf->n;
    }
}

size_t usti_surf_draw_scratch_size(const usti_surf *sf, bool sort)
{
    ust_draw_mesh mesh;
    ust_mesh_style s;
    usti_surf_draw_mesh(sf, NULL, NULL, &mesh);
    ust_mesh_style_default(&s, NULL);
    s.sort = sort;
    return ust_arena_cost(sf->nv * sizeof(ust_vec3)) + ust_arena_cost(sf->nt * sizeof(ust_rgb)) +
           ust_raster_mesh_scratch_size(&mesh, &s);
}

size_t usti_surface_scratch_size(uint32_t m, uint32_t n, bool sort)
{
    usti_surf s;
    usti_surf_grid(&s, NULL, NULL, m, n);
    return usti_surf_draw_scratch_size(&s, sort);
}

ust_status usti_draw_surface(usti_canvas *c, const ust_view *v, const ust_vec3 *pos,
                             const ust_vec3 *nrm, uint32_t m, uint32_t n, ust_rgb colour,
                             const ust_scalar_field *f, ust_real lo, ust_real hi,
                             uint8_t alpha, ust_arena *scratch)
{
    usti_surf s;
    usti_surf_grid(&s, pos, nrm, m, n);
    return usti_draw_surf(c, v, &s, colour, f, lo, hi, alpha, scratch);
}

ust_status usti_draw_surf(usti_canvas *c, const ust_view *v, const usti_surf *sf, ust_rgb colour,
                          const ust_scalar_field *f, ust_real lo, ust_real hi, uint8_t alpha,
                          ust_arena *scratch)
{
    ust_arena_mark mk = ust_arena_save(scratch);
    ust_draw_mesh mesh;
    ust_mesh_style s;
    ust_rgb lut[256];
    ust_status st;
    const ust_vec3 *nrm = sf->nrm;
    size_t nv = sf->nv, nt = sf->nt;
    if (nrm == NULL) {
        ust_vec3 *est = UST_NEW(scratch, ust_vec3, nv);
        if (est == NULL) {
            return UST_ENOMEM;
        }
        usti_surf_normals(sf, est);
        nrm = est;
    }
    usti_surf_draw_mesh(sf, sf->pos, nrm, &mesh);
    mesh.colour = colour;
    ust_mesh_style_default(&s, &c->o.light);
    s.raster.alpha = alpha;
    if (c->o.grid_lines) {
        /* Push the surface back (polygon offset) so its grid lines show. */
        s.raster.slope_bias = UST_R(1.0);
        s.raster.depth_bias = 256;
    }
    if (alpha < 255) {
        s.raster.flags = UST_RS_DEPTH_TEST;
        s.sort = true;
    }
    if (f != NULL && f->category_count > 0) {
        /* Categories: one colour per triangle (or per vertex), no ramp. */
        ust_rgb *fc = UST_NEW(scratch, ust_rgb, f->per_triangle ? nt : nv);
        size_t i, k = f->per_triangle ? nt : nv;
        ust_rgb grey = {150, 150, 150};
        if (fc == NULL) {
            ust_arena_restore(scratch, mk);
            return UST_ENOMEM;
        }
        for (i = 0; i < k; i++) {
            ust_real x = f->values[i];
            fc[i] = grey;
            if (x >= UST_R(0.0) && x < (ust_real)f->category_count) {
                fc[i] = f->category_colours[(unsigned)x];
            }
        }
        if (f->per_triangle) {
            mesh.fcolour = fc;
        } else {
            mesh.vcolour = fc;
        }
    } else if (f != NULL) {
        ust_ramp_lut(f->ramp, f->bands, lut);
        s.ramp_lut = lut;
        s.scalar_lo = lo;
        s.scalar_hi = hi;
        if (f->per_triangle) {
            mesh.fscalar = f->values;
        } else {
            mesh.vscalar = f->values;
        }
    }
    st = ust_raster_mesh(&c->r, v, &mesh, &s, scratch);
    if (st == UST_OK && c->o.grid_lines) {
        ust_raster_style ls;
        ust_rgb lc = {45, 45, 60};
        ust_raster_style_default(&ls);
        ls.depth_bias = -256;
        ls.alpha = alpha < 255 ? alpha : 200;
        ls.flags = UST_RS_DEPTH_TEST;
        if (sf->tri == NULL) {
            uint32_t step = usti_grid_step(&c->o, sf->m, sf->n);
            st = ust_raster_grid_lines(&c->r, v, sf->pos, sf->m, sf->n, step, step, lc, &ls);
        } else {
            /* The mesh's lines: face boundaries and the outline and holes. */
            size_t e;
            for (e = 0; e < sf->line_count; e++) {
                ust_raster_line3(&c->r, v, sf->pos[sf->line[2u * e]], sf->pos[sf->line[2u * e + 1u]],
                                 lc, &ls);
            }
        }
    }
    ust_arena_restore(scratch, mk);
    return st;
}

/* ---- Part ---------------------------------------------------------------------------------- */

static bool grid_ok(const ust_grid *g)
{
    return g != NULL && g->pos != NULL && g->m >= 2 && g->n >= 2 &&
           (size_t)g->m * g->n <= 0xFFFFFFFFu;
}

size_t ust_scene_part_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o)
{
    if (m < 2 || n < 2) {
        return 0;
    }
    return usti_canvas_scratch_size(o) + usti_surface_scratch_size(m, n, false);
}

/* "box A x B x C mm" and `label` with the count n1 (and "x" n2 when n2 > 0): the grid's
 * "grid M x N" or a mesh's "triangles T". */
static void box_text(char *buf, size_t cap, ust_vec3 lo, ust_vec3 hi, const char *label,
                     size_t n1, size_t n2)
{
    char a[32], b[32], d[32], e[24], f[24];
    size_t k = 0;
    const char *parts[11];
    size_t i;
    (void)ust_format_fixed(e, sizeof e, (ust_real)n1, 0);
    (void)ust_format_fixed(f, sizeof f, (ust_real)n2, 0);
    parts[0] = "box ";
    parts[1] = a;
    parts[2] = " x ";
    parts[3] = b;
    parts[4] = " x ";
    parts[5] = d;
    parts[6] = label;
    (void)ust_format_real(a, sizeof a, hi.x - lo.x, 4);
    (void)ust_format_real(b, sizeof b, hi.y - lo.y, 4);
    (void)ust_format_real(d, sizeof d, hi.z - lo.z, 4);
    parts[7] = e;
    parts[8] = n2 > 0 ? "x" : "";
    parts[9] = n2 > 0 ? f : "";
    parts[10] = "";
    for (i = 0; i < 11 && k + 1 < cap; i++) {
        const char *s = parts[i];
        while (*s != '\0' && k + 1 < cap) {
            buf[k++] = *s++;
        }
    }
    buf[k] = '\0';
}

ust_status ust_scene_part(const ust_grid *g, const ust_scene_opts *o, ust_image *img,
                          ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    return usti_scene_part_dbg(g, o, NULL, img, out, scratch, diag);
}

/* The part view of surface sf with the note `text`. */
static ust_status part_draw(const usti_surf *sf, const char *text, const ust_scene_opts *o,
                            usti_scene_debug *dbg, ust_image *img, ust_arena *out,
                            ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_canvas c;
    ust_view v;
    ust_status st;
    int32_t top, fh;
    const char *notes[1];
    ust_rgb steel = {176, 184, 200};
    st = usti_canvas_begin(&c, o, true, out, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    usti_part_light(&c.o.light);
    top = usti_canvas_title(&c, "part");
    notes[0] = text;
    fh = usti_canvas_notes(&c, notes, 1, false);
    st = usti_surf_view(&c, sf, 0, (ust_real)top, (ust_real)c.o.w,
                        (ust_real)((int32_t)c.o.h - top - fh), &v);
    if (st != UST_OK) {
        goto fail;
    }
    st = usti_draw_surf(&c, &v, sf, steel, NULL, 0, 1, 255, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    (void)usti_canvas_notes(&c, notes, 1, true);
    usti_draw_triad(&c, &v, (int32_t)c.o.w - 18 * c.sc, (int32_t)c.o.h - fh - 6 * c.sc,
                    12 * c.sc);
    ust_arena_restore(scratch, ms);
    if (dbg != NULL) {
        memset(dbg, 0, sizeof *dbg);
        dbg->view = usti_rect_make(0, top, (int32_t)c.o.w, (int32_t)c.o.h - fh);
    }
    *img = c.r.img;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    if (st == UST_ENOMEM) {
        return ust_diag_set(diag, st, "part view: out of memory");
    }
    return ust_diag_set(diag, st, "part view: %s", ust_status_str(st));
}

ust_status usti_scene_part_dbg(const ust_grid *g, const ust_scene_opts *o, usti_scene_debug *dbg,
                               ust_image *img, ust_arena *out, ust_arena *scratch,
                               ust_diag *diag)
{
    usti_surf sf;
    ust_vec3 lo, hi;
    char text[128];
    if (!grid_ok(g) || !usti_bbox(g->pos, (size_t)g->m * g->n, &lo, &hi)) {
        return ust_diag_set(diag, UST_EINVAL, "part view: the grid needs at least 2 x 2 finite "
                                              "points");
    }
    box_text(text, sizeof text, lo, hi, " mm, grid ", g->m, g->n);
    usti_surf_grid(&sf, g->pos, g->nrm, g->m, g->n);
    return part_draw(&sf, text, o, dbg, img, out, scratch, diag);
}

size_t ust_scene_part_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o)
{
    usti_surf sf;
    if (!usti_surf_shape(&sf, m)) {
        return 0;
    }
    return usti_canvas_scratch_size(o) + usti_surf_mesh_size(m) +
           usti_surf_draw_scratch_size(&sf, false);
}

ust_status ust_scene_part_mesh(const ust_mesh *m, const ust_scene_opts *o, ust_image *img,
                               ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    usti_surf sf;
    ust_vec3 lo, hi;
    ust_status st;
    char text[128];
    st = usti_mesh_check(m, "part view", diag);
    if (st != UST_OK) {
        return st;
    }
    (void)ust_mesh_bbox(m, &lo, &hi);
    st = usti_surf_mesh(&sf, m, scratch);
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return ust_diag_set(diag, st, "part view: %s", st == UST_ENOMEM ? "out of memory"
                                                                         : ust_status_str(st));
    }
    box_text(text, sizeof text, lo, hi, " mm, triangles ", m->triangle_count, 0);
    st = part_draw(&sf, text, o, NULL, img, out, scratch, diag);
    ust_arena_restore(scratch, ms);
    return st;
}

/* ---- Scalar fields --------------------------------------------------------------------------- */

void ust_scalar_field_default(ust_scalar_field *f, const ust_real *values, bool per_triangle,
                              const char *name, ust_ramp_kind ramp)
{
    memset(f, 0, sizeof *f);
    f->values = values;
    f->per_triangle = per_triangle;
    f->name = name;
    f->ramp = ramp;
    f->bands = 0;
    f->lo = UST_R(0.0);
    f->hi = UST_R(0.0);
    f->symmetric = false;
}

ust_status ust_scalar_field_range(const ust_scalar_field *f, uint32_t m, uint32_t n,
                                  ust_real *lo, ust_real *hi)
{
    if (f == NULL || m < 2 || n < 2) {
        return UST_EINVAL;
    }
    return ust_scalar_field_range_count(f, f->per_triangle ? 2u * (size_t)(m - 1u) * (n - 1u)
                                                           : (size_t)m * n,
                                        lo, hi);
}

ust_status ust_scalar_field_range_count(const ust_scalar_field *f, size_t cnt, ust_real *lo,
                                        ust_real *hi)
{
    size_t k;
    ust_real a = UST_R(0.0), b = UST_R(0.0);
    bool any = false;
    if (f == NULL || f->values == NULL || cnt == 0) {
        return UST_EINVAL;
    }
    if (f->category_count > 0) {
        *lo = UST_R(0.0);
        *hi = (ust_real)f->category_count;
        return UST_OK;
    }
    if (f->lo < f->hi && usti_isfinite(f->lo) && usti_isfinite(f->hi)) {
        *lo = f->lo;
        *hi = f->hi;
        return UST_OK;
    }
    for (k = 0; k < cnt; k++) {
        ust_real x = f->values[k];
        if (!usti_isfinite(x)) {
            continue;
        }
        if (!any) {
            a = b = x;
            any = true;
        }
        a = usti_min(a, x);
        b = usti_max(b, x);
    }
    if (!any) {
        return UST_EINVAL;
    }
    if (f->symmetric) {
        ust_real mx = usti_max(usti_fabs(a), usti_fabs(b));
        a = -mx;
        b = mx;
    }
    if (!(b > a)) {
        ust_real d = usti_fabs(a) * UST_R(0.01) + UST_R(1e-6);
        a -= d;
        b += d;
    }
    *lo = a;
    *hi = b;
    return UST_OK;
}

void usti_category_legend(usti_canvas *c, int32_t x, int32_t y, unsigned count,
                          const ust_rgb *colours, const char *const *names)
{
    unsigned k;
    int32_t sw = 8 * c->sc, lh = (UST_FONT_LINE + 3) * c->sc;
    for (k = 0; k < count; k++) {
        int32_t yy = y + (int32_t)k * lh;
        ust_raster_rect(&c->r, x, yy, x + sw, yy + sw, colours[k], NULL);
        ust_raster_frame(&c->r, x - 1, yy - 1, x + sw + 1, yy + sw + 1, c->o.foreground);
        if (names != NULL && names[k] != NULL) {
            (void)ust_raster_text(&c->r, x + sw + 4 * c->sc, yy, names[k], c->o.foreground, c->sc);
        }
    }
}

/* Draws the field's legend in the right-hand strip starting at x0; returns nothing. */
static void field_legend(usti_canvas *c, const ust_scalar_field *f, ust_real lo, ust_real hi,
                         int32_t x0, int32_t y0)
{
    if (!c->o.legend) {
        return;
    }
    if (f->category_count > 0) {
        if (f->name != NULL) {
            (void)ust_raster_text(&c->r, x0, y0, f->name, c->o.foreground, c->sc);
        }
        usti_category_legend(c, x0, y0 + (UST_FONT_LINE + 4) * c->sc, f->category_count,
                             f->category_colours, f->category_names);
    } else {
        ust_legend l;
        int32_t bx0, by0, bx1, by1;
        int32_t bh = (int32_t)c->o.h - y0 - 46 * c->sc;
        ust_legend_default(&l, f->ramp, lo, hi, 0, 0, 10 * c->sc, bh > 40 ? bh : 40);
        l.bands = f->bands;
        l.title = f->name;
        l.scale = c->sc;
        l.fg = c->o.foreground;
        l.ticks = bh > 200 * c->sc ? 7 : 5;
        if (ust_legend_bounds(&l, &bx0, &by0, &bx1, &by1)) {
            l.x += x0 - bx0;
            l.y += y0 - by0;
            ust_raster_legend(&c->r, &l);
        }
    }
}

/* Width of the legend strip at the right of a scalar view. */
static int32_t legend_strip(const usti_canvas *c, const ust_scalar_field *f)
{
    int32_t w = 0;
    if (!c->o.legend) {
        return 0;
    }
    if (f->category_count > 0) {
        unsigned k;
        for (k = 0; k < f->category_count; k++) {
            const char *nm = f->category_names != NULL ? f->category_names[k] : NULL;
            int32_t tw = nm != NULL ? ust_text_width(nm, c->sc) : 0;
            w = tw > w ? tw : w;
        }
        w += 16 * c->sc;
    } else {
        w = 10 * c->sc + 6 * c->sc + 6 * UST_FONT_ADVANCE * c->sc;
        if (f->ramp == UST_RAMP_SPECTRUM) {
            /* the notes of ust_legend_default */
            int32_t nw = ust_text_width("red: compression", c->sc);
            w = nw > w ? nw : w;
        }
    }
    if (f->name != NULL) {
        int32_t tw = ust_text_width(f->name, c->sc);
        w = tw > w ? tw : w;
    }
    return w + 12 * c->sc;
}

size_t ust_scene_strain_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o)
{
    size_t nt;
    if (m < 2 || n < 2) {
        return 0;
    }
    nt = 2u * (size_t)(m - 1u) * (n - 1u);
    return usti_canvas_scratch_size(o) + usti_surface_scratch_size(m, n, false) +
           ust_arena_cost(nt * sizeof(ust_rgb));
}

/* The blank coloured by the field, in the pixel box (bx, by, bw, bh). */
static void strain_blank(usti_canvas *c, const usti_surf *sf, const usti_plane_blank *b,
                         const ust_scalar_field *f, ust_real lo, ust_real hi, int32_t bx,
                         int32_t by, int32_t bw, int32_t bh)
{
    usti_map2 mp;
    ust_raster_style s;
    ust_rgb lut[256], grey = {150, 150, 150};
    size_t t;
    ust_real inv = UST_R(1.0) / (hi - lo);
    ust_vec2 bl = b->lo, bu = b->hi;
    usti_map2_fit(&mp, bl.x, bl.y, bu.x, bu.y, (ust_real)bx, (ust_real)by, (ust_real)bw,
                  (ust_real)bh);
    ust_raster_style_overlay(&s);
    ust_ramp_lut(f->ramp, f->bands, lut);
    for (t = 0; t < sf->nt; t++) {
        size_t vi[3];
        int q;
        ust_rvertex v[3];
        bool nan = false, cat = f->category_count > 0;
        usti_surf_tri(sf, t, vi);
        for (q = 0; q < 3; q++) {
            ust_vec2 p = b->pos[vi[q]];
            ust_real x = f->per_triangle ? f->values[t] : f->values[vi[q]];
            v[q] = ust_rvertex_make(usti_map2_x(&mp, p.x), usti_map2_y(&mp, p.y), 0, grey);
            if (!usti_isfinite(x)) {
                nan = true;
                continue;
            }
            if (cat) {
                if (x >= UST_R(0.0) && x < (ust_real)f->category_count) {
                    v[q].c = f->category_colours[(unsigned)x];
                }
            } else {
                ust_real tt = (x - lo) * inv;
                v[q].s = tt < UST_R(0.0) ? UST_R(0.0) : (tt > UST_R(1.0) ? UST_R(1.0) : tt);
            }
        }
        s.lut = (cat || nan) ? NULL : lut;
        s.flags = cat && f->per_triangle ? UST_RS_FLAT : 0;
        if (nan) {
            v[0].c = v[1].c = v[2].c = grey;
        }
        ust_raster_tri(&c->r, v, &s);
    }
    /* The trim line (outline and holes) over the colours. */
    usti_draw_plane_loops(c, &mp, b, (ust_real)c->sc + UST_R(0.5));
}

void usti_draw_plane_loops(usti_canvas *c, const usti_map2 *mp, const usti_plane_blank *b,
                           ust_real width)
{
    ust_raster_style s;
    size_t i;
    uint32_t l;
    ust_raster_style_overlay(&s);
    s.width = width;
    for (i = 0; i < b->outline_count; i++) {
        ust_vec2 p = b->outline[i], q = b->outline[(i + 1) % b->outline_count];
        ust_rvertex a = ust_rvertex_make(usti_map2_x(mp, p.x), usti_map2_y(mp, p.y), 0,
                                         c->o.foreground);
        ust_rvertex e = ust_rvertex_make(usti_map2_x(mp, q.x), usti_map2_y(mp, q.y), 0,
                                         c->o.foreground);
        ust_raster_line(&c->r, &a, &e, &s);
    }
    for (l = 0; l < b->loop_count; l++) {
        size_t k0 = b->loop_start[l], k1 = b->loop_start[l + 1u], k;
        for (k = k0; k < k1; k++) {
            ust_vec2 p = b->pos[b->loop_vertex[k]];
            ust_vec2 q = b->pos[b->loop_vertex[k + 1u < k1 ? k + 1u : k0]];
            ust_rvertex a = ust_rvertex_make(usti_map2_x(mp, p.x), usti_map2_y(mp, p.y), 0,
                                             c->o.foreground);
            ust_rvertex e = ust_rvertex_make(usti_map2_x(mp, q.x), usti_map2_y(mp, q.y), 0,
                                             c->o.foreground);
            ust_raster_line(&c->r, &a, &e, &s);
        }
    }
}

/* The strain view of field f on surface sf (when part) and/or blank b (not NULL). */
static ust_status strain_draw(const usti_surf *sf, bool part, const usti_plane_blank *b,
                              const ust_scalar_field *f, const ust_scene_opts *o,
                              ust_image *img, ust_arena *out, ust_arena *scratch,
                              ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_canvas c;
    ust_view v;
    ust_real lo, hi;
    ust_status st;
    int32_t top, strip, pw, ph;
    if (f->category_count > 0 && f->category_colours == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: categories without colours");
    }
    st = ust_scalar_field_range_count(f, f->per_triangle ? sf->nt : sf->nv, &lo, &hi);
    if (st != UST_OK) {
        return ust_diag_set(diag, st, "strain view: the field has no finite value");
    }
    st = usti_canvas_begin(&c, o, part, out, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    usti_part_light(&c.o.light);
    top = usti_canvas_title(&c, f->name != NULL ? f->name : "strain");
    strip = legend_strip(&c, f);
    if (strip > (int32_t)c.o.w / 2) {
        c.o.legend = false; /* no room for a legend in so small an image */
        strip = 0;
    }
    pw = (int32_t)c.o.w - strip;
    ph = (int32_t)c.o.h - top - 14 * c.sc;
    if (pw < 16 || ph < 16) {
        st = UST_EINVAL;
        goto fail;
    }
    if (part) {
        int32_t w3 = b != NULL ? pw / 2 : pw;
        st = usti_surf_view(&c, sf, 0, (ust_real)top, (ust_real)w3, (ust_real)ph, &v);
        if (st == UST_OK) {
            ust_rgb steel = {176, 184, 200};
            st = usti_draw_surf(&c, &v, sf, steel, f, lo, hi, 255, scratch);
        }
        if (st != UST_OK) {
            goto fail;
        }
        if (b != NULL) {
            (void)ust_raster_text(&c.r, 4 * c.sc, top, "on the part", c.o.foreground, c.sc);
            (void)ust_raster_text(&c.r, w3 + 4 * c.sc, top, "on the blank", c.o.foreground, c.sc);
            strain_blank(&c, sf, b, f, lo, hi, w3 + 8 * c.sc, top + 14 * c.sc,
                         pw - w3 - 16 * c.sc, ph - 22 * c.sc);
        }
    } else {
        strain_blank(&c, sf, b, f, lo, hi, 8 * c.sc, top + 4 * c.sc, pw - 16 * c.sc,
                     ph - 12 * c.sc);
    }
    field_legend(&c, f, lo, hi, pw + 4 * c.sc, top + 4 * c.sc);
    ust_arena_restore(scratch, ms);
    *img = c.r.img;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return ust_diag_set(diag, st, "strain view: %s", ust_status_str(st));
}

ust_status ust_scene_strain(const ust_grid *g, const ust_blank *b, const ust_scalar_field *f,
                            const ust_scene_opts *o, ust_image *img, ust_arena *out,
                            ust_arena *scratch, ust_diag *diag)
{
    usti_surf sf;
    usti_plane_blank pb;
    ust_vec3 lo3, hi3;
    uint32_t m, n;
    if (f == NULL || f->values == NULL || (g == NULL && b == NULL)) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: no field, or neither part nor blank");
    }
    if (g != NULL && !grid_ok(g)) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: the part grid is empty");
    }
    m = g != NULL ? g->m : b->m;
    n = g != NULL ? g->n : b->n;
    if (b != NULL && (b->pos == NULL || b->m != m || b->n != n || m < 2 || n < 2)) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: the blank is not %u x %u",
                            (unsigned)m, (unsigned)n);
    }
    if (g != NULL && !usti_bbox(g->pos, (size_t)m * n, &lo3, &hi3)) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: %s", ust_status_str(UST_EINVAL));
    }
    usti_surf_grid(&sf, g != NULL ? g->pos : NULL, g != NULL ? g->nrm : NULL, m, n);
    if (b != NULL) {
        memset(&pb, 0, sizeof pb);
        pb.pos = b->pos;
        pb.lo = b->bbox_min;
        pb.hi = b->bbox_max;
        pb.outline = b->outline;
        pb.outline_count = b->outline_count;
    }
    return strain_draw(&sf, g != NULL, b != NULL ? &pb : NULL, f, o, img, out, scratch, diag);
}

size_t ust_scene_strain_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o)
{
    usti_surf sf;
    if (!usti_surf_shape(&sf, m)) {
        return 0;
    }
    return usti_canvas_scratch_size(o) + usti_surf_mesh_size(m) +
           usti_surf_draw_scratch_size(&sf, false) + ust_arena_cost(sf.nt * sizeof(ust_rgb));
}

/* The plane blank of mesh blank b (NULL-safe: false when it does not match mesh m). */
bool usti_mesh_plane_blank(const ust_mesh_blank *b, const ust_mesh *m, usti_plane_blank *pb)
{
    if (b == NULL || b->pos == NULL || b->vertex_count != m->vertex_count ||
        b->triangle_count != m->triangle_count ||
        (b->loop_count > 0 && (b->loop_start == NULL || b->loop_vertex == NULL))) {
        return false;
    }
    memset(pb, 0, sizeof *pb);
    pb->pos = b->pos;
    pb->lo = b->bbox_min;
    pb->hi = b->bbox_max;
    pb->loop_count = b->loop_count;
    pb->loop_start = b->loop_start;
    pb->loop_vertex = b->loop_vertex;
    return true;
}

ust_status ust_scene_strain_mesh(const ust_mesh *m, bool part, const ust_mesh_blank *b,
                                 const ust_scalar_field *f, const ust_scene_opts *o,
                                 ust_image *img, ust_arena *out, ust_arena *scratch,
                                 ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    usti_surf sf;
    usti_plane_blank pb;
    ust_status st;
    if (f == NULL || f->values == NULL || (!part && b == NULL)) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: no field, or neither part nor blank");
    }
    st = usti_mesh_check(m, "strain view", diag);
    if (st != UST_OK) {
        return st;
    }
    if (b != NULL && !usti_mesh_plane_blank(b, m, &pb)) {
        return ust_diag_set(diag, UST_EINVAL, "strain view: the blank is not of the mesh (%u "
                                              "vertices, %u triangles)",
                            (unsigned)m->vertex_count, (unsigned)m->triangle_count);
    }
    if (part) {
        st = usti_surf_mesh(&sf, m, scratch);
        if (st != UST_OK) {
            ust_arena_restore(scratch, ms);
            return ust_diag_set(diag, st, "strain view: %s", ust_status_str(st));
        }
    } else {
        (void)usti_surf_shape(&sf, m);
        sf.pos = m->pos; /* the blank panel alone: the triangles without lines */
    }
    st = strain_draw(&sf, part, b != NULL ? &pb : NULL, f, o, img, out, scratch, diag);
    ust_arena_restore(scratch, ms);
    return st;
}
