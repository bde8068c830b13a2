/* Plane views: the developed blank over or beside the part's footprint, and the
 * forming-limit diagram; their 2D mapping, scale bar and rigid alignment.
 * SPDX-License-Identifier: MIT
 *
 * References: thesis 3.4-3.6 and figures 8 and 10 (the developed blank with its mapped
 * grid and start points); Keeler and Goodwin's forming-limit diagram (major strain e1
 * against minor strain e2, with the strain paths of uniaxial tension e1 = -2 e2, pure
 * shear e1 = -e2, plane strain e2 = 0 and equibiaxial stretch e1 = e2); the 2D rigid
 * alignment is the Kabsch (1976) / Umeyama (1991) least-squares rotation, which in the
 * plane has the closed form theta = atan2(sum cross, sum dot) of centred points.
 * Complexity: O(m n) for the blank, O(points + curve) for the FLD, plus pixels drawn.
 */
#include "scene_internal.h"
#include "ust_nest.h"

/* ---- Scale bar, alignment ------------------------------------------------------ */

void usti_scale_bar(usti_canvas *c, const usti_map2 *m, int32_t x, int32_t y, int32_t max_px)
{
    ust_real target = (ust_real)max_px / m->s, p = UST_R(1.0), len;
    char num[32], text[48];
    size_t k;
    int32_t px;
    if (!(target > UST_R(0.0)) || !usti_isfinite(target)) {
        return;
    }
    while (p * UST_R(10.0) <= target) {
        p *= UST_R(10.0);
    }
    while (p > target) {
        p /= UST_R(10.0);
    }
    len =
        target >= UST_R(5.0) * p ? UST_R(5.0) * p : (target >= UST_R(2.0) * p ? UST_R(2.0) * p : p);
    px = (int32_t)(len * m->s + UST_R(0.5));
    ust_raster_rect(&c->r, x, y, x + px, y + c->sc, c->o.foreground, NULL);
    ust_raster_rect(&c->r, x, y - 3 * c->sc, x + c->sc, y + 3 * c->sc, c->o.foreground, NULL);
    ust_raster_rect(&c->r, x + px - c->sc, y - 3 * c->sc, x + px, y + 3 * c->sc, c->o.foreground,
                    NULL);
    (void)ust_format_real(num, sizeof num, len, 3);
    for (k = 0; num[k] != '\0' && k < 40; k++) {
        text[k] = num[k];
    }
    memcpy(text + k, " mm", 4);
    (void)ust_raster_text(&c->r, x + px + 4 * c->sc, y - 3 * c->sc, text, c->o.foreground, c->sc);
}

void usti_align2(const ust_vec2 *a, const ust_vec2 *b, size_t n, ust_real *c, ust_real *s,
                 ust_vec2 *t)
{
    ust_real ax = 0, ay = 0, bx = 0, by = 0, sd = 0, sx = 0, inv, ang;
    size_t i;
    if (n == 0) {
        *c = UST_R(1.0);
        *s = UST_R(0.0);
        t->x = t->y = UST_R(0.0);
        return;
    }
    for (i = 0; i < n; i++) {
        ax += a[i].x;
        ay += a[i].y;
        bx += b[i].x;
        by += b[i].y;
    }
    inv = UST_R(1.0) / (ust_real)n;
    ax *= inv;
    ay *= inv;
    bx *= inv;
    by *= inv;
    for (i = 0; i < n; i++) {
        ust_real px = a[i].x - ax, py = a[i].y - ay, qx = b[i].x - bx, qy = b[i].y - by;
        sd += px * qx + py * qy;
        sx += px * qy - py * qx;
    }
    ang = usti_atan2(sx, sd);
    *c = usti_cos(ang);
    *s = usti_sin(ang);
    /* b ~ R a + t, so t = mean(b) - R mean(a). */
    t->x = bx - (*c * ax - *s * ay);
    t->y = by - (*s * ax + *c * ay);
}

void usti_project_plane(const ust_vec3 *p, size_t n, ust_vec3 d, ust_vec2 *out)
{
    ust_vec3 e1, e2, ref;
    ust_real l;
    size_t i;
    /* e1: the world axis least aligned with d, made perpendicular to it. */
    ref = usti_fabs(d.x) < UST_R(0.9) ? usti_v3(1, 0, 0) : usti_v3(0, 1, 0);
    e1 = usti_v3_sub(ref, usti_v3_scale(d, usti_v3_dot(ref, d)));
    l = usti_v3_len(e1);
    e1 = usti_v3_scale(e1, UST_R(1.0) / l);
    e2 = usti_v3_cross(d, e1);
    for (i = 0; i < n; i++) {
        out[i].x = usti_v3_dot(p[i], e1);
        out[i].y = usti_v3_dot(p[i], e2);
    }
}

/* ---- Blank --------------------------------------------------------------------------------- */

size_t ust_scene_blank_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o)
{
    (void)o;
    if (m < 2 || n < 2) {
        return 0;
    }
    return ust_arena_cost((size_t)m * n * sizeof(ust_vec2));
}

/* Fills mesh surface sf at plane points p through mapping mp (flipped triangles in
 * `flip` when mark) and draws its lines (face boundaries and the boundary). */
static void draw_plane_mesh(usti_canvas *c, const usti_map2 *mp, const usti_surf *sf,
                            const ust_vec2 *p, ust_rgb fill, ust_rgb line, bool mark,
                            ust_rgb flip)
{
    ust_raster_style s;
    size_t t, e;
    ust_real sign = UST_R(0.0);
    ust_raster_style_overlay(&s);
    s.flags = UST_RS_FLAT;
    for (t = 0; mark && t < sf->nt; t++) {
        const uint32_t *q = sf->tri + 3u * t;
        ust_vec2 pa = p[q[0]], pb = p[q[1]], pc = p[q[2]];
        sign += (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    }
    sign = sign < 0 ? UST_R(-1.0) : UST_R(1.0);
    for (t = 0; t < sf->nt; t++) {
        const uint32_t *q = sf->tri + 3u * t;
        ust_vec2 pa = p[q[0]], pb = p[q[1]], pc = p[q[2]];
        ust_rvertex v[3];
        ust_real o1 = sign * ((pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x));
        v[0] = ust_rvertex_make(usti_map2_x(mp, pa.x), usti_map2_y(mp, pa.y), 0,
                                mark && !(o1 > 0) ? flip : fill);
        v[1] = ust_rvertex_make(usti_map2_x(mp, pb.x), usti_map2_y(mp, pb.y), 0, fill);
        v[2] = ust_rvertex_make(usti_map2_x(mp, pc.x), usti_map2_y(mp, pc.y), 0, fill);
        ust_raster_tri(&c->r, v, &s);
    }
    s.flags = 0;
    for (e = 0; e < sf->line_count; e++) {
        ust_vec2 a = p[sf->line[2u * e]], b = p[sf->line[2u * e + 1u]];
        ust_rvertex va = ust_rvertex_make(usti_map2_x(mp, a.x), usti_map2_y(mp, a.y), 0, line);
        ust_rvertex vb = ust_rvertex_make(usti_map2_x(mp, b.x), usti_map2_y(mp, b.y), 0, line);
        ust_raster_line(&c->r, &va, &vb, &s);
    }
}

/* Fills and outlines the grid `p` (m x n plane points) through mapping mp. */
static void draw_plane_grid(usti_canvas *c, const usti_map2 *mp, const ust_vec2 *p, uint32_t m,
                            uint32_t n, ust_rgb fill, ust_rgb line, uint32_t step,
                            bool mark, ust_rgb flip)
{
    ust_raster_style s;
    uint32_t i, j;
    ust_real sign = UST_R(0.0);
    ust_raster_style_overlay(&s);
    s.flags = UST_RS_FLAT;
    /* A flipped triangle has the opposite orientation of the blank as a whole, as
     * ust_develop counts them: a blank developed along -z (seen from the other side of
     * the sheet) is clockwise in its parameter cells throughout, and none is flipped. */
    for (i = 0; mark && i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            size_t a = (size_t)i * n + j;
            ust_vec2 pa = p[a], pb = p[a + n], pc = p[a + n + 1], pd = p[a + 1];
            sign += (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
            sign += (pc.x - pa.x) * (pd.y - pa.y) - (pc.y - pa.y) * (pd.x - pa.x);
        }
    }
    sign = sign < 0 ? UST_R(-1.0) : UST_R(1.0);
    for (i = 0; i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            size_t a = (size_t)i * n + j;
            ust_vec2 pa = p[a], pb = p[a + n], pc = p[a + n + 1], pd = p[a + 1];
            ust_rvertex t1[3], t2[3];
            ust_real o1 = sign * ((pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x));
            ust_real o2 = sign * ((pc.x - pa.x) * (pd.y - pa.y) - (pc.y - pa.y) * (pd.x - pa.x));
            t1[0] = ust_rvertex_make(usti_map2_x(mp, pa.x), usti_map2_y(mp, pa.y), 0,
                            mark && !(o1 > 0) ? flip : fill);
            t1[1] = ust_rvertex_make(usti_map2_x(mp, pb.x), usti_map2_y(mp, pb.y), 0, fill);
            t1[2] = ust_rvertex_make(usti_map2_x(mp, pc.x), usti_map2_y(mp, pc.y), 0, fill);
            t2[0] = ust_rvertex_make(usti_map2_x(mp, pa.x), usti_map2_y(mp, pa.y), 0,
                            mark && !(o2 > 0) ? flip : fill);
            t2[1] = t1[2];
            t2[2] = ust_rvertex_make(usti_map2_x(mp, pd.x), usti_map2_y(mp, pd.y), 0, fill);
            ust_raster_tri(&c->r, t1, &s);
            ust_raster_tri(&c->r, t2, &s);
        }
    }
    s.flags = 0;
    for (i = 0; i < m; i++) {
        bool on = i == 0 || i == m - 1 || i % step == 0;
        for (j = 0; on && j + 1 < n; j++) {
            ust_vec2 a = p[(size_t)i * n + j], b = p[(size_t)i * n + j + 1];
            ust_rvertex va = ust_rvertex_make(usti_map2_x(mp, a.x), usti_map2_y(mp, a.y), 0, line);
            ust_rvertex vb = ust_rvertex_make(usti_map2_x(mp, b.x), usti_map2_y(mp, b.y), 0, line);
            ust_raster_line(&c->r, &va, &vb, &s);
        }
    }
    for (j = 0; j < n; j++) {
        bool on = j == 0 || j == n - 1 || j % step == 0;
        for (i = 0; on && i + 1 < m; i++) {
            ust_vec2 a = p[(size_t)i * n + j], b = p[(size_t)(i + 1) * n + j];
            ust_rvertex va = ust_rvertex_make(usti_map2_x(mp, a.x), usti_map2_y(mp, a.y), 0, line);
            ust_rvertex vb = ust_rvertex_make(usti_map2_x(mp, b.x), usti_map2_y(mp, b.y), 0, line);
            ust_raster_line(&c->r, &va, &vb, &s);
        }
    }
}

/* The boundary loop of an m x n grid, counter-clockwise in parameter space. */
static size_t plane_loop(uint32_t m, uint32_t n, size_t k)
{
    size_t a = (size_t)m - 1u, b = (size_t)n - 1u;
    if (k < a) {
        return k * n;
    }
    k -= a;
    if (k < b) {
        return a * n + k;
    }
    k -= b;
    if (k < a) {
        return (a - k) * n + b;
    }
    k -= a;
    return b - k;
}

/* The plane surface of sf at points p: draw_plane_grid (step) or draw_plane_mesh. */
static void draw_plane(usti_canvas *c, const usti_map2 *mp, const usti_surf *sf,
                       const ust_vec2 *p, ust_rgb fill, ust_rgb line, uint32_t step, bool mark,
                       ust_rgb flip)
{
    if (sf->tri == NULL) {
        draw_plane_grid(c, mp, p, sf->m, sf->n, fill, line, step, mark, flip);
    } else {
        draw_plane_mesh(c, mp, sf, p, fill, line, mark, flip);
    }
}

/* Draws the boundary of surface sf at plane points p (the grid's boundary loop, every
 * boundary loop of a mesh) in colour col, width width px. */
static void draw_boundary(usti_canvas *c, const usti_map2 *mp, const usti_surf *sf,
                          const ust_vec2 *p, ust_rgb col, ust_real width)
{
    ust_raster_style s;
    uint32_t l, nloops = sf->tri == NULL ? 1u : sf->loop_count;
    ust_raster_style_overlay(&s);
    s.width = width;
    for (l = 0; l < nloops; l++) {
        size_t nl, q;
        if (sf->tri == NULL) {
            nl = 2u * ((size_t)sf->m - 1u) + 2u * ((size_t)sf->n - 1u);
        } else {
            nl = (size_t)sf->loop_start[l + 1u] - sf->loop_start[l];
        }
        for (q = 0; q < nl; q++) {
            size_t ia, ib;
            ust_vec2 p0, p1;
            ust_rvertex va, vb;
            if (sf->tri == NULL) {
                ia = plane_loop(sf->m, sf->n, q);
                ib = plane_loop(sf->m, sf->n, (q + 1) % nl);
            } else {
                ia = sf->loop_vertex[sf->loop_start[l] + q];
                ib = sf->loop_vertex[sf->loop_start[l] + (q + 1) % nl];
            }
            p0 = p[ia];
            p1 = p[ib];
            va = ust_rvertex_make(usti_map2_x(mp, p0.x), usti_map2_y(mp, p0.y), 0, col);
            vb = ust_rvertex_make(usti_map2_x(mp, p1.x), usti_map2_y(mp, p1.y), 0, col);
            ust_raster_line(&c->r, &va, &vb, &s);
        }
    }
}

static void append(char *buf, size_t cap, size_t *k, const char *s)
{
    while (*s != '\0' && *k + 1 < cap) {
        buf[(*k)++] = *s++;
    }
    buf[*k] = '\0';
}

static void append_fixed(char *buf, size_t cap, size_t *k, ust_real v, int dec)
{
    char num[32];
    (void)ust_format_fixed(num, sizeof num, v, dec);
    append(buf, cap, k, num);
}

/* The blank view of surface sf (its triangles) at the plane points pb, with the part's
 * footprint from part_pos (sf->nv points, or NULL), the notes text and text2, and the
 * numbered start points (grid blanks). */
static ust_status blank_draw(const usti_surf *sf, const usti_plane_blank *pb,
                             const ust_vec3 *part_pos, ust_vec3 direction, bool over,
                             const char *text, const char *text2, const size_t *starts,
                             size_t start_count, const ust_scene_opts *o, ust_image *img,
                             ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_canvas c;
    usti_map2 mp, mf;
    ust_vec2 *foot = NULL, lo, hi;
    ust_status st;
    size_t nv = sf->nv, i;
    int32_t top, ph, pw;
    uint32_t step;
    const char *notes[2];
    int32_t fh;
    ust_rgb fill = {250, 236, 196}, line = {120, 130, 170}, flip = {220, 40, 40};
    ust_rgb foot_fill = {214, 218, 226}, foot_line = {160, 165, 178}, start_c = {190, 20, 20};
    bool beside;
    st = usti_canvas_begin(&c, o, false, out, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    top = usti_canvas_title(&c, "developed blank");
    notes[0] = text;
    notes[1] = text2;
    fh = usti_canvas_notes(&c, notes, 2, false);
    usti_bbox2(pb->pos, nv, &lo, &hi);
    if (part_pos != NULL) {
        ust_real cs, sn, len2 = usti_v3_dot(direction, direction);
        ust_vec2 tr;
        ust_vec3 d = len2 > UST_R(0.0) ? usti_v3_scale(direction, UST_R(1.0) / usti_sqrt(len2))
                                       : usti_v3(0, 0, 1);
        foot = UST_NEW(scratch, ust_vec2, nv);
        if (foot == NULL) {
            st = UST_ENOMEM;
            goto fail;
        }
        usti_project_plane(part_pos, nv, d, foot);
        usti_align2(foot, pb->pos, nv, &cs, &sn, &tr);
        for (i = 0; i < nv; i++) {
            ust_vec2 p = foot[i];
            foot[i].x = cs * p.x - sn * p.y + tr.x;
            foot[i].y = sn * p.x + cs * p.y + tr.y;
            if (over) {
                lo.x = usti_min(lo.x, foot[i].x);
                lo.y = usti_min(lo.y, foot[i].y);
                hi.x = usti_max(hi.x, foot[i].x);
                hi.y = usti_max(hi.y, foot[i].y);
            }
        }
    }
    beside = foot != NULL && !over;
    ph = (int32_t)c.o.h - top - fh - 10 * c.sc;
    pw = (int32_t)c.o.w - 16 * c.sc;
    step = sf->tri == NULL ? usti_grid_step(&c.o, sf->m, sf->n) : 1u;
    if (beside) {
        /* Same scale in both panels: fit the larger extent of the two. */
        ust_vec2 flo, fhi;
        ust_real ex, ey;
        usti_bbox2(foot, nv, &flo, &fhi);
        ex = usti_max(hi.x - lo.x, fhi.x - flo.x);
        ey = usti_max(hi.y - lo.y, fhi.y - flo.y);
        usti_map2_fit(&mf, flo.x, flo.y, flo.x + ex, flo.y + ey, (ust_real)(8 * c.sc),
                      (ust_real)(top + 12 * c.sc), (ust_real)(pw / 2 - 8 * c.sc),
                      (ust_real)(ph - 12 * c.sc));
        usti_map2_fit(&mp, lo.x, lo.y, lo.x + ex, lo.y + ey, (ust_real)(pw / 2 + 16 * c.sc),
                      (ust_real)(top + 12 * c.sc), (ust_real)(pw / 2 - 8 * c.sc),
                      (ust_real)(ph - 12 * c.sc));
        (void)ust_raster_text(&c.r, 8 * c.sc, top, "part footprint", c.o.foreground, c.sc);
        (void)ust_raster_text(&c.r, pw / 2 + 16 * c.sc, top, "blank", c.o.foreground, c.sc);
        draw_plane(&c, &mf, sf, foot, foot_fill, foot_line, step, false, flip);
    } else {
        usti_map2_fit(&mp, lo.x, lo.y, hi.x, hi.y, (ust_real)(8 * c.sc), (ust_real)top,
                      (ust_real)pw, (ust_real)ph);
        if (foot != NULL) {
            if (sf->tri == NULL) {
                draw_plane_grid(&c, &mp, foot, sf->m, sf->n, foot_fill, foot_line,
                                sf->m + sf->n, false, flip);
            } else {
                usti_surf bare = *sf; /* the footprint filled, without its face lines */
                bare.line_count = 0;
                draw_plane_mesh(&c, &mp, &bare, foot, foot_fill, foot_line, false, flip);
            }
        }
    }
    draw_plane(&c, &mp, sf, pb->pos, fill, line, step, true, flip);
    if (foot != NULL && !beside) {
        /* The footprint's boundary over the blank, so both outlines show. */
        ust_rgb fb = {110, 115, 130};
        draw_boundary(&c, &mp, sf, foot, fb, (ust_real)c.sc + UST_R(0.5));
    }
    {
        /* The trim line (outline and holes), thick. */
        ust_raster_style s;
        usti_draw_plane_loops(&c, &mp, pb, UST_R(2.0) * (ust_real)c.sc);
        ust_raster_style_overlay(&s);
        /* The start points, numbered. */
        s.width = UST_R(6.0) * (ust_real)c.sc;
        for (i = 0; i < start_count; i++) {
            size_t at = starts[i];
            char lab[16];
            size_t kk = 0;
            ust_rvertex pv;
            if (at >= nv) {
                continue;
            }
            pv = ust_rvertex_make(usti_map2_x(&mp, pb->pos[at].x), usti_map2_y(&mp, pb->pos[at].y), 0,
                         start_c);
            ust_raster_point(&c.r, &pv, &s);
            lab[0] = '\0';
            append(lab, sizeof lab, &kk, "S");
            append_fixed(lab, sizeof lab, &kk, (ust_real)(i + 1), 0);
            (void)ust_raster_text(&c.r, (int32_t)pv.x + 5 * c.sc, (int32_t)pv.y - 10 * c.sc, lab,
                                  start_c, c.sc);
        }
    }
    (void)usti_canvas_notes(&c, notes, 2, true);
    usti_scale_bar(&c, &mp, (int32_t)c.o.w - 110 * c.sc, (int32_t)c.o.h - fh - 4 * c.sc, 70 * c.sc);
    ust_arena_restore(scratch, ms);
    *img = c.r.img;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return ust_diag_set(diag, st, "blank view: %s", ust_status_str(st));
}

/* "blank W x H mm, area A mm2 (part A3, D %)" into text (160 bytes). */
static void blank_size_text(char *text, size_t cap, ust_vec2 lo, ust_vec2 hi, ust_real a2,
                            ust_real a3, ust_real pct)
{
    size_t k = 0;
    text[0] = '\0';
    append(text, cap, &k, "blank ");
    append_fixed(text, cap, &k, hi.x - lo.x, 1);
    append(text, cap, &k, " x ");
    append_fixed(text, cap, &k, hi.y - lo.y, 1);
    append(text, cap, &k, " mm, area ");
    append_fixed(text, cap, &k, a2, 0);
    append(text, cap, &k, " mm2 (part ");
    append_fixed(text, cap, &k, a3, 0);
    append(text, cap, &k, ", ");
    append_fixed(text, cap, &k, pct, 3);
    append(text, cap, &k, " %)");
}

ust_status ust_scene_blank(const ust_blank *b, const ust_grid *part, ust_vec3 direction,
                           bool over, const ust_scene_opts *o, ust_image *img, ust_arena *out,
                           ust_arena *scratch, ust_diag *diag)
{
    usti_surf sf;
    usti_plane_blank pb;
    char text[160], text2[160];
    size_t k;
    if (b == NULL || b->pos == NULL || b->m < 2 || b->n < 2) {
        return ust_diag_set(diag, UST_EINVAL, "blank view: the blank is empty");
    }
    if (part != NULL && (part->pos == NULL || part->m != b->m || part->n != b->n)) {
        return ust_diag_set(diag, UST_EINVAL, "blank view: the part grid is not %u x %u like "
                                              "the blank", (unsigned)b->m, (unsigned)b->n);
    }
    blank_size_text(text, sizeof text, b->bbox_min, b->bbox_max, b->area_2d, b->area_3d,
                    b->area_diff_pct);
    k = 0;
    text2[0] = '\0';
    append(text2, sizeof text2, &k, "perimeter ");
    append_fixed(text2, sizeof text2, &k, b->perimeter, 1);
    append(text2, sizeof text2, &k, " mm, utilisation ");
    append_fixed(text2, sizeof text2, &k, b->utilisation * 100, 1);
    append(text2, sizeof text2, &k, " %");
    if (b->flipped_triangles > 0) {
        append(text2, sizeof text2, &k, ", flipped (red) ");
        append_fixed(text2, sizeof text2, &k, (ust_real)b->flipped_triangles, 0);
    }
    usti_surf_grid(&sf, part != NULL ? part->pos : NULL, NULL, b->m, b->n);
    memset(&pb, 0, sizeof pb);
    pb.pos = b->pos;
    pb.outline = b->outline;
    pb.outline_count = b->outline_count;
    return blank_draw(&sf, &pb, part != NULL ? part->pos : NULL, direction, over, text, text2,
                      b->starts, b->start_count, o, img, out, scratch, diag);
}

size_t ust_scene_blank_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o)
{
    (void)o;
    if (m == NULL || m->vertex_count < 3 || m->triangle_count < 1) {
        return 0;
    }
    return usti_surf_mesh_size(m) + ust_arena_cost((size_t)m->vertex_count * sizeof(ust_vec2));
}

ust_status ust_scene_blank_mesh(const ust_mesh_blank *b, const ust_mesh *m, bool footprint,
                                ust_vec3 direction, bool over, const ust_scene_opts *o,
                                ust_image *img, ust_arena *out, ust_arena *scratch,
                                ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    usti_surf sf;
    usti_plane_blank pb;
    char text[160], text2[160];
    size_t k;
    uint32_t l;
    usti_ksum per = {0, 0};
    ust_status st = usti_mesh_check(m, "blank view", diag);
    if (st != UST_OK) {
        return st;
    }
    if (!usti_mesh_plane_blank(b, m, &pb)) {
        return ust_diag_set(diag, UST_EINVAL, "blank view: the blank is empty or not of the "
                                              "mesh (%u vertices, %u triangles)",
                            (unsigned)m->vertex_count, (unsigned)m->triangle_count);
    }
    for (l = 0; l < b->loop_count; l++) {
        size_t k0 = b->loop_start[l], k1 = b->loop_start[l + 1u], q;
        for (q = k0; q < k1; q++) {
            ust_vec2 p0 = b->pos[b->loop_vertex[q]];
            ust_vec2 p1 = b->pos[b->loop_vertex[q + 1u < k1 ? q + 1u : k0]];
            ust_real dx = p1.x - p0.x, dy = p1.y - p0.y;
            usti_ksum_add(&per, usti_sqrt(dx * dx + dy * dy));
        }
    }
    blank_size_text(text, sizeof text, b->bbox_min, b->bbox_max, b->area_2d, b->area_3d,
                    b->area_diff_pct);
    k = 0;
    text2[0] = '\0';
    append(text2, sizeof text2, &k, "perimeter ");
    append_fixed(text2, sizeof text2, &k, per.s, 1);
    append(text2, sizeof text2, &k, " mm, holes ");
    append_fixed(text2, sizeof text2, &k, (ust_real)b->holes, 0);
    append(text2, sizeof text2, &k, ", pieces ");
    append_fixed(text2, sizeof text2, &k, (ust_real)b->components, 0);
    if (b->flipped_triangles > 0) {
        append(text2, sizeof text2, &k, ", flipped (red) ");
        append_fixed(text2, sizeof text2, &k, (ust_real)b->flipped_triangles, 0);
    }
    st = usti_surf_mesh(&sf, m, scratch);
    if (st == UST_OK) {
        st = blank_draw(&sf, &pb, footprint ? m->pos : NULL, direction, over, text, text2, NULL,
                        0, o, img, out, scratch, diag);
    } else {
        st = ust_diag_set(diag, st, "blank view: %s", ust_status_str(st));
    }
    ust_arena_restore(scratch, ms);
    return st;
}

/* ---- Forming-limit diagram --------------------------------------------------------------------
 */

void ust_fld_data_default(ust_fld_data *d, const ust_real *minor, const ust_real *major,
                          size_t count)
{
    memset(d, 0, sizeof *d);
    d->minor = minor;
    d->major = major;
    d->count = count;
}

typedef struct plot {
    usti_canvas *c;
    ust_real x0, x1, y0, y1;   /* data range */
    int32_t px0, py0, px1, py1; /* plot box in pixels */
} plot;

static ust_real plot_x(const plot *p, ust_real x)
{
    return (ust_real)p->px0 + (x - p->x0) / (p->x1 - p->x0) * (ust_real)(p->px1 - p->px0);
}

static ust_real plot_y(const plot *p, ust_real y)
{
    return (ust_real)p->py1 - (y - p->y0) / (p->y1 - p->y0) * (ust_real)(p->py1 - p->py0);
}

/* A data-space segment, clipped to the plot box; dash > 0 draws dashes of that many
 * pixels with equal gaps. */
static void plot_seg(const plot *p, ust_real xa, ust_real ya, ust_real xb, ust_real yb, ust_rgb c,
                     ust_real width, int dash)
{
    ust_raster_style s;
    ust_real ax = plot_x(p, xa), ay = plot_y(p, ya), bx = plot_x(p, xb), by = plot_y(p, yb);
    ust_real len = usti_sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    ust_raster_style_overlay(&s);
    s.width = width;
    ust_raster_set_clip(&p->c->r, (uint32_t)p->px0, (uint32_t)p->py0, (uint32_t)p->px1 + 1,
                        (uint32_t)p->py1 + 1);
    if (dash <= 0 || !(len > UST_R(0.0))) {
        ust_rvertex a = ust_rvertex_make(ax, ay, 0, c), b = ust_rvertex_make(bx, by, 0, c);
        ust_raster_line(&p->c->r, &a, &b, &s);
    } else {
        ust_real t0;
        for (t0 = 0; t0 < len; t0 += (ust_real)(2 * dash)) {
            ust_real t1 = usti_min(len, t0 + (ust_real)dash);
            ust_rvertex a = ust_rvertex_make(ax + (bx - ax) * t0 / len, ay + (by - ay) * t0 / len, 0, c);
            ust_rvertex b = ust_rvertex_make(ax + (bx - ax) * t1 / len, ay + (by - ay) * t1 / len, 0, c);
            ust_raster_line(&p->c->r, &a, &b, &s);
        }
    }
    ust_raster_set_clip(&p->c->r, 0, 0, p->c->o.w, p->c->o.h);
}

/* A legend entry of the FLD: a swatch (0), a line (1) or a dashed line (2). */
#define LEG_MAX 16
typedef struct lentry {
    int kind;
    ust_rgb c;
    const char *name;
} lentry;

/* Lays entries out left to right from (x0, y), wrapping before x1; returns the height
 * used (with a small border) and draws when `draw`. */
static int32_t flow_legend(usti_canvas *c, const lentry *e, int n, int32_t x0, int32_t x1,
                           int32_t y, bool draw)
{
    int32_t x = x0, sw = 8 * c->sc, lh = (UST_FONT_LINE + 3) * c->sc, rows = 1;
    int k;
    y += 2 * c->sc;
    for (k = 0; k < n; k++) {
        int32_t w = sw + 3 * c->sc + ust_text_width(e[k].name, c->sc) + 8 * c->sc;
        if (x > x0 && x + w > x1) {
            x = x0;
            y += lh;
            rows++;
        }
        if (draw) {
            if (e[k].kind == 0) {
                ust_raster_rect(&c->r, x, y, x + sw, y + sw, e[k].c, NULL);
                ust_raster_frame(&c->r, x - 1, y - 1, x + sw + 1, y + sw + 1, c->o.foreground);
            } else {
                ust_raster_style s;
                ust_rvertex a, b;
                int32_t seg = e[k].kind == 2 ? 3 * c->sc : sw;
                int32_t q;
                ust_raster_style_overlay(&s);
                s.width =
                    e[k].kind == 1 ? UST_R(2.0) * (ust_real)c->sc : (ust_real)c->sc + UST_R(0.5);
                for (q = 0; q < sw; q += 2 * seg) {
                    int32_t q1 = q + seg < sw ? q + seg : sw;
                    a = ust_rvertex_make((ust_real)(x + q), (ust_real)(y + sw / 2), 0, e[k].c);
                    b = ust_rvertex_make((ust_real)(x + q1), (ust_real)(y + sw / 2), 0, e[k].c);
                    ust_raster_line(&c->r, &a, &b, &s);
                }
            }
            (void)ust_raster_text(&c->r, x + sw + 3 * c->sc, y, e[k].name, c->o.foreground, c->sc);
        }
        x += w;
    }
    return rows * lh + 2 * c->sc;
}

static void tick_text(char *buf, ust_real v, int dec)
{
    (void)ust_format_fixed(buf, 32, v, dec);
}

ust_status ust_scene_fld(const ust_fld_data *d, const ust_scene_opts *o, ust_image *img,
                         ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_canvas c;
    plot p;
    ust_status st;
    size_t i;
    int32_t top, lw;
    ust_real first, step;
    int count, dec, k, ne;
    int32_t leg_h, bottom;
    lentry ent[LEG_MAX];
    char buf[32];
    ust_rgb grid = {225, 228, 234}, axis = {120, 120, 130}, curve = {200, 20, 20};
    ust_rgb marg = {240, 140, 0}, dot_c = {40, 80, 200}, refl = {150, 150, 160};
    if (d == NULL || (d->count > 0 && (d->minor == NULL || d->major == NULL)) ||
        (d->count == 0 && d->curve_count == 0) || (d->curve_count > 0 && d->curve == NULL) ||
        (d->margin_curve_count > 0 && d->margin_curve == NULL) ||
        (d->zone != NULL && (d->zone_count == 0 || d->zone_colours == NULL))) {
        return ust_diag_set(diag, UST_EINVAL, "FLD view: missing points, curve or zone colours");
    }
    st = usti_canvas_begin(&c, o, false, out, scratch);
    if (st != UST_OK) {
        goto fail;
    }
    top = usti_canvas_title(&c, "forming-limit diagram");
    /* Axis ranges: the data and the curve, with zero in both. */
    p.x0 = p.x1 = p.y0 = p.y1 = UST_R(0.0);
    for (i = 0; i < d->count; i++) {
        if (usti_isfinite(d->minor[i]) && usti_isfinite(d->major[i])) {
            p.x0 = usti_min(p.x0, d->minor[i]);
            p.x1 = usti_max(p.x1, d->minor[i]);
            p.y0 = usti_min(p.y0, d->major[i]);
            p.y1 = usti_max(p.y1, d->major[i]);
        }
    }
    for (i = 0; i < d->curve_count; i++) {
        p.x0 = usti_min(p.x0, d->curve[i].x);
        p.x1 = usti_max(p.x1, d->curve[i].x);
        p.y0 = usti_min(p.y0, d->curve[i].y - (d->margin_curve_count > 1 ? 0 : d->margin));
        p.y1 = usti_max(p.y1, d->curve[i].y);
    }
    for (i = 0; d->margin_curve_count > 1 && i < d->margin_curve_count; i++) {
        p.x0 = usti_min(p.x0, d->margin_curve[i].x);
        p.x1 = usti_max(p.x1, d->margin_curve[i].x);
        p.y0 = usti_min(p.y0, d->margin_curve[i].y);
        p.y1 = usti_max(p.y1, d->margin_curve[i].y);
    }
    {
        ust_real dx = (p.x1 - p.x0) * UST_R(0.08) + UST_R(1e-3);
        ust_real dy = (p.y1 - p.y0) * UST_R(0.08) + UST_R(1e-3);
        p.x0 -= dx;
        p.x1 += dx;
        p.y0 -= dy;
        p.y1 += dy;
    }
    if (d->x_lo < d->x_hi) {
        p.x0 = d->x_lo;
        p.x1 = d->x_hi;
    }
    if (d->y_lo < d->y_hi) {
        p.y0 = d->y_lo;
        p.y1 = d->y_hi;
    }
    /* The legend flows in rows under the axis label: zones, the curve, the margin. */
    ne = 0;
    if (c.o.legend) {
        unsigned z;
        for (z = 0; d->zone != NULL && z < d->zone_count && ne < LEG_MAX - 2; z++) {
            ent[ne].kind = 0;
            ent[ne].c = d->zone_colours[z];
            ent[ne++].name = d->zone_names != NULL ? d->zone_names[z] : "";
        }
        if (d->curve_count > 1) {
            ent[ne].kind = 1;
            ent[ne].c = curve;
            ent[ne++].name = "forming limit";
            if (d->margin > UST_R(0.0) || d->margin_curve_count > 1) {
                ent[ne].kind = 2;
                ent[ne].c = marg;
                ent[ne++].name = "safety margin";
            }
        }
    }
    leg_h = ne > 0 ? flow_legend(&c, ent, ne, 4 * c.sc, (int32_t)c.o.w - 4 * c.sc, 0, false) : 0;
    p.c = &c;
    lw = 7 * UST_FONT_ADVANCE * c.sc; /* room for labels like "-0.25" */
    if (lw > (int32_t)c.o.w / 4) {
        lw = (int32_t)c.o.w / 4; /* tiny images: the labels may crowd, the plot stays */
    }
    p.px0 = lw + 6 * c.sc;
    /* Margins: the axis label above, tick labels and the axis name below (smaller in
     * tiny images, where the text may crowd but the plot stays). */
    bottom = 24 * c.sc < (int32_t)c.o.h / 4 ? 24 * c.sc : (int32_t)c.o.h / 4;
    p.py0 = top + (10 * c.sc < (int32_t)c.o.h / 8 ? 10 * c.sc : (int32_t)c.o.h / 8);
    p.px1 = (int32_t)c.o.w - 10 * c.sc;
    p.py1 = (int32_t)c.o.h - bottom - leg_h;
    if (p.py1 - p.py0 < (int32_t)c.o.h / 3 && ne > 0) {
        ne = 0; /* a legend that would squeeze the plot is left out */
        leg_h = 0;
        p.py1 = (int32_t)c.o.h - bottom;
    }
    if (p.px1 - p.px0 < 8 || p.py1 - p.py0 < 8) {
        st = UST_EINVAL;
        goto fail;
    }
    /* Grid, ticks and numbers. */
    /* About one number per 8 characters of width (labels like "-0.15" and a gap). */
    dec = ust_nice_ticks(p.x0, p.x1, (p.px1 - p.px0) / (8 * UST_FONT_ADVANCE * c.sc) + 1, &first,
                         &step, &count);
    {
        /* The tick steps are nice numbers, so more ticks may come than were asked for:
         * label every stride-th one, counted from zero (so zero keeps its label), so that
         * no two labels touch. */
        int32_t widest = 0, gap = 2 * UST_FONT_ADVANCE * c.sc, tick_px;
        long stride = 1, k0 = 0;
        for (k = 0; dec >= 0 && k < count; k++) {
            int32_t wd;
            tick_text(buf, first + (ust_real)k * step, dec);
            wd = ust_text_width(buf, c.sc);
            widest = wd > widest ? wd : widest;
        }
        if (dec >= 0 && count > 1) {
            tick_px = (int32_t)(plot_x(&p, first + step) - plot_x(&p, first));
            while (tick_px > 0 && stride * tick_px < widest + gap && stride < (long)count) {
                stride++;
            }
            k0 = (long)usti_floor(-first / step + UST_R(0.5));
        }
        for (k = 0; dec >= 0 && k < count; k++) {
            ust_real x = first + (ust_real)k * step;
            int32_t px = (int32_t)(plot_x(&p, x) + UST_R(0.5));
            long rel = (long)k - k0;
            plot_seg(&p, x, p.y0, x, p.y1, grid, 1, 0);
            if (rel % stride != 0) {
                continue;
            }
            tick_text(buf, x, dec);
            ust_raster_text_at(&c.r, px, p.py1 + 4 * c.sc, UST_ANCHOR_HCENTER | UST_ANCHOR_TOP,
                               buf, c.o.foreground, c.sc);
        }
    }
    dec = ust_nice_ticks(p.y0, p.y1, (p.py1 - p.py0) / (3 * UST_FONT_LINE * c.sc) + 1, &first,
                         &step, &count);
    for (k = 0; dec >= 0 && k < count; k++) {
        ust_real y = first + (ust_real)k * step;
        int32_t py = (int32_t)(plot_y(&p, y) + UST_R(0.5));
        plot_seg(&p, p.x0, y, p.x1, y, grid, 1, 0);
        tick_text(buf, y, dec);
        ust_raster_text_at(&c.r, p.px0 - 4 * c.sc, py, UST_ANCHOR_RIGHT | UST_ANCHOR_VCENTER, buf,
                           c.o.foreground, c.sc);
    }
    /* Zero axes and the strain paths through the origin. */
    plot_seg(&p, 0, p.y0, 0, p.y1, axis, (ust_real)c.sc, 0);
    plot_seg(&p, p.x0, 0, p.x1, 0, axis, (ust_real)c.sc, 0);
    plot_seg(&p, 0, 0, p.x0, -2 * p.x0, refl, 1, 2 * c.sc);  /* uniaxial tension */
    plot_seg(&p, 0, 0, p.x0, -p.x0, refl, 1, 2 * c.sc);      /* pure shear */
    plot_seg(&p, 0, 0, p.x1, p.x1, refl, 1, 2 * c.sc);       /* equibiaxial */
    /* The curve and the margin line. */
    for (i = 0; i + 1 < d->curve_count; i++) {
        plot_seg(&p, d->curve[i].x, d->curve[i].y, d->curve[i + 1].x, d->curve[i + 1].y, curve,
                 UST_R(2.0) * (ust_real)c.sc, 0);
        if (d->margin > UST_R(0.0) && d->margin_curve_count < 2) {
            plot_seg(&p, d->curve[i].x, d->curve[i].y - d->margin, d->curve[i + 1].x,
                     d->curve[i + 1].y - d->margin, marg, (ust_real)c.sc + UST_R(0.5), 4 * c.sc);
        }
    }
    for (i = 0; i + 1 < d->margin_curve_count; i++) {
        plot_seg(&p, d->margin_curve[i].x, d->margin_curve[i].y, d->margin_curve[i + 1].x,
                 d->margin_curve[i + 1].y, marg, (ust_real)c.sc + UST_R(0.5), 4 * c.sc);
    }
    /* The points. */
    {
        ust_raster_style s;
        ust_raster_style_overlay(&s);
        s.width = UST_R(3.0) * (ust_real)c.sc;
        ust_raster_set_clip(&c.r, (uint32_t)p.px0, (uint32_t)p.py0, (uint32_t)p.px1 + 1,
                            (uint32_t)p.py1 + 1);
        for (i = 0; i < d->count; i++) {
            ust_rgb col = dot_c;
            ust_rvertex v;
            if (!usti_isfinite(d->minor[i]) || !usti_isfinite(d->major[i])) {
                continue;
            }
            if (d->zone != NULL && d->zone[i] < d->zone_count) {
                col = d->zone_colours[d->zone[i]];
            }
            v = ust_rvertex_make(plot_x(&p, d->minor[i]), plot_y(&p, d->major[i]), 0, col);
            ust_raster_point(&c.r, &v, &s);
        }
        ust_raster_set_clip(&c.r, 0, 0, c.o.w, c.o.h);
    }
    ust_raster_frame(&c.r, p.px0 - 1, p.py0 - 1, p.px1 + 2, p.py1 + 2, c.o.foreground);
    ust_raster_text_at(&c.r, (p.px0 + p.px1) / 2, (int32_t)c.o.h - 3 * c.sc - leg_h,
                       UST_ANCHOR_HCENTER | UST_ANCHOR_BOTTOM, "minor strain e2", c.o.foreground,
                       c.sc);
    (void)ust_raster_text(&c.r, p.px0, top, "major strain e1", c.o.foreground, c.sc);
    if (ne > 0) {
        (void)flow_legend(&c, ent, ne, 4 * c.sc, (int32_t)c.o.w - 4 * c.sc,
                          (int32_t)c.o.h - leg_h, true);
    }
    ust_arena_restore(scratch, ms);
    *img = c.r.img;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return ust_diag_set(diag, st, "FLD view: %s", ust_status_str(st));
}

/* ---- Strip layout -------------------------------------------------------------------------- */
/* The strip-layout view of ust_nest.h: placed copies of the blank in a coil strip, with the
 * placement of ust_strip_place (src/nest.c). */

static ust_rvertex strip_mapped(const usti_map2 *mp, ust_vec2 p, ust_rgb c)
{
    return ust_rvertex_make(usti_map2_x(mp, p.x), usti_map2_y(mp, p.y), 0, c);
}

/* Trim point k of a strip view's blank: of the grid blank's outline, or of the mesh
 * blank's loops (every loop, one after the other). */
static ust_vec2 trim_point(const ust_blank *b, const ust_mesh_blank *mb, size_t k)
{
    return b != NULL ? b->outline[k] : mb->pos[mb->loop_vertex[k]];
}

/* The strip view of grid blank b, or (b NULL) of mesh blank mb of mesh m. */
static ust_status strip_draw(const ust_blank *b, const ust_mesh_blank *mb, const ust_mesh *m,
                             const ust_strip *s, int copies, const ust_scene_opts *o,
                             ust_image *img, ust_arena *out, ust_arena *scratch,
                             ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_canvas c;
    usti_map2 mp;
    ust_raster_style st_fill, st_line;
    ust_rgb strip_c = {222, 226, 234}, edge_c = {120, 126, 140};
    ust_rgb fills[2] = {{250, 236, 196}, {198, 222, 246}};
    ust_real x0 = UST_REAL_MAX, x1 = -UST_REAL_MAX, pad;
    int32_t top, fh, ph, pw;
    char text[200];
    const char *notes[1];
    size_t k = 0, i;
    int row, cp;
    ust_status st;
    size_t np = b != NULL ? b->outline_count : mb->loop_start[mb->loop_count];
    if (s == NULL || (s->rows != 1 && s->rows != 2) || copies < 3 || copies > 64) {
        return ust_diag_set(diag, UST_EINVAL, "strip view: needs a layout of 1 or 2 rows and "
                                              "3 to 64 copies");
    }
    st = usti_canvas_begin(&c, o, false, out, scratch);
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return st;
    }
    top = usti_canvas_title(&c, "strip layout");
    text[0] = '\0';
    append_fixed(text, sizeof text, &k, (ust_real)s->rows, 0);
    append(text, sizeof text, &k, s->rows == 1 ? " row" : " rows (every other part turned 180 deg)");
    append(text, sizeof text, &k, " at ");
    append_fixed(text, sizeof text, &k, s->angle_deg, 1);
    append(text, sizeof text, &k, " deg: pitch ");
    append_fixed(text, sizeof text, &k, s->pitch_mm, 1);
    append(text, sizeof text, &k, " mm, strip width ");
    append_fixed(text, sizeof text, &k, s->width_mm, 1);
    append(text, sizeof text, &k, " mm, bridge ");
    append_fixed(text, sizeof text, &k, s->bridge, 2);
    append(text, sizeof text, &k, " mm, utilisation ");
    append_fixed(text, sizeof text, &k, s->utilisation * 100, 1);
    append(text, sizeof text, &k, " %");
    notes[0] = text;
    fh = usti_canvas_notes(&c, notes, 1, false);
    for (row = 0; row < s->rows; row++) {
        for (cp = 0; cp < copies; cp++) {
            for (i = 0; i < np; i++) {
                ust_vec2 q = ust_strip_place(s, trim_point(b, mb, i), row, cp);
                x0 = usti_min(x0, q.x);
                x1 = usti_max(x1, q.x);
            }
        }
    }
    pad = s->pitch_mm * UST_R(0.35);
    ph = (int32_t)c.o.h - top - fh - 24 * c.sc;
    pw = (int32_t)c.o.w - 16 * c.sc;
    usti_map2_fit(&mp, x0 - pad, 0, x1 + pad, s->width_mm, (ust_real)(8 * c.sc),
                  (ust_real)(top + 4 * c.sc), (ust_real)pw, (ust_real)ph);
    ust_raster_style_overlay(&st_fill);
    st_fill.flags = UST_RS_FLAT;
    ust_raster_style_overlay(&st_line);
    {
        /* The strip: a band between its two edges. */
        ust_vec2 a, bb, cc, d;
        ust_rvertex t1[3], t2[3], ea, eb;
        a.x = x0 - pad;
        a.y = 0;
        bb.x = x1 + pad;
        bb.y = 0;
        cc.x = x1 + pad;
        cc.y = s->width_mm;
        d.x = x0 - pad;
        d.y = s->width_mm;
        t1[0] = strip_mapped(&mp, a, strip_c);
        t1[1] = strip_mapped(&mp, bb, strip_c);
        t1[2] = strip_mapped(&mp, cc, strip_c);
        t2[0] = t1[0];
        t2[1] = t1[2];
        t2[2] = strip_mapped(&mp, d, strip_c);
        ust_raster_tri(&c.r, t1, &st_fill);
        ust_raster_tri(&c.r, t2, &st_fill);
        st_line.width = UST_R(1.5) * (ust_real)c.sc;
        ea = strip_mapped(&mp, a, edge_c);
        eb = strip_mapped(&mp, bb, edge_c);
        ust_raster_line(&c.r, &ea, &eb, &st_line);
        ea = strip_mapped(&mp, d, edge_c);
        eb = strip_mapped(&mp, cc, edge_c);
        ust_raster_line(&c.r, &ea, &eb, &st_line);
    }
    for (row = 0; row < s->rows; row++) {
        for (cp = 0; cp < copies; cp++) {
            ust_rgb f = fills[row];
            if (b == NULL) {
                /* A mesh blank: every triangle, then every loop (outline and holes). */
                size_t t;
                uint32_t l;
                for (t = 0; t < m->triangle_count; t++) {
                    ust_rvertex tv[3];
                    int q;
                    for (q = 0; q < 3; q++) {
                        tv[q] = strip_mapped(
                            &mp, ust_strip_place(s, mb->pos[m->tri[3u * t + (size_t)q]], row, cp),
                            f);
                    }
                    ust_raster_tri(&c.r, tv, &st_fill);
                }
                st_line.width = UST_R(1.5) * (ust_real)c.sc;
                for (l = 0; l < mb->loop_count; l++) {
                    size_t k0 = mb->loop_start[l], k1 = mb->loop_start[l + 1u], q;
                    for (q = k0; q < k1; q++) {
                        ust_vec2 p = ust_strip_place(s, trim_point(b, mb, q), row, cp);
                        ust_vec2 e = ust_strip_place(s, trim_point(b, mb, q + 1u < k1 ? q + 1u : k0),
                                                     row, cp);
                        ust_rvertex va = strip_mapped(&mp, p, c.o.foreground);
                        ust_rvertex vb = strip_mapped(&mp, e, c.o.foreground);
                        ust_raster_line(&c.r, &va, &vb, &st_line);
                    }
                }
                continue;
            }
            {
            uint32_t ii, jj, rows = ust_grid_lines_drawn(b->m), cols = ust_grid_lines_drawn(b->n);
            /* A flat fill: the cells between the drawn lines of the mapped grid (all of
             * them up to 200 a side; a 1000 x 1000 blank's copies were 10 M triangles). */
            for (ii = 0; ii + 1 < rows; ii++) {
                for (jj = 0; jj + 1 < cols; jj++) {
                    size_t i0 = ust_grid_drawn_line(ii, b->m), i1 = ust_grid_drawn_line(ii + 1, b->m);
                    size_t j0 = ust_grid_drawn_line(jj, b->n), j1 = ust_grid_drawn_line(jj + 1, b->n);
                    ust_rvertex t1[3], t2[3];
                    t1[0] = strip_mapped(&mp, ust_strip_place(s, b->pos[i0 * b->n + j0], row, cp), f);
                    t1[1] = strip_mapped(&mp, ust_strip_place(s, b->pos[i1 * b->n + j0], row, cp), f);
                    t1[2] = strip_mapped(&mp, ust_strip_place(s, b->pos[i1 * b->n + j1], row, cp), f);
                    t2[0] = t1[0];
                    t2[1] = t1[2];
                    t2[2] = strip_mapped(&mp, ust_strip_place(s, b->pos[i0 * b->n + j1], row, cp), f);
                    ust_raster_tri(&c.r, t1, &st_fill);
                    ust_raster_tri(&c.r, t2, &st_fill);
                }
            }
            st_line.width = UST_R(1.5) * (ust_real)c.sc;
            for (i = 0; i < b->outline_count; i++) {
                ust_vec2 p = ust_strip_place(s, b->outline[i], row, cp);
                ust_vec2 q = ust_strip_place(s, b->outline[(i + 1) % b->outline_count], row, cp);
                ust_rvertex va = strip_mapped(&mp, p, c.o.foreground), vb = strip_mapped(&mp, q, c.o.foreground);
                ust_raster_line(&c.r, &va, &vb, &st_line);
            }
            }
        }
    }
    {
        /* One pitch dimensioned under the strip: from copy 0 to copy 1 of row 0. */
        ust_vec2 p0, p1;
        ust_rvertex va, vb;
        char lab[48];
        size_t kk = 0;
        int32_t y;
        ust_real left = UST_REAL_MAX;
        for (i = 0; i < np; i++) {
            left = usti_min(left, ust_strip_place(s, trim_point(b, mb, i), 0, 0).x);
        }
        p0.x = left;
        p0.y = 0;
        p1.x = left + s->pitch_mm;
        p1.y = 0;
        va = strip_mapped(&mp, p0, c.o.foreground);
        vb = strip_mapped(&mp, p1, c.o.foreground);
        y = (int32_t)va.y + 8 * c.sc;
        va.y = (ust_real)y;
        vb.y = (ust_real)y;
        st_line.width = (ust_real)c.sc;
        ust_raster_line(&c.r, &va, &vb, &st_line);
        {
            ust_rvertex ta = va, tb = va;
            ta.y -= (ust_real)(4 * c.sc);
            tb.y += (ust_real)(4 * c.sc);
            ust_raster_line(&c.r, &ta, &tb, &st_line);
            ta.x = vb.x;
            tb.x = vb.x;
            ust_raster_line(&c.r, &ta, &tb, &st_line);
        }
        lab[0] = '\0';
        append(lab, sizeof lab, &kk, "pitch ");
        append_fixed(lab, sizeof lab, &kk, s->pitch_mm, 1);
        append(lab, sizeof lab, &kk, " mm");
        (void)ust_raster_text(&c.r, (int32_t)va.x + 2 * c.sc, y + 3 * c.sc, lab,
                              c.o.foreground, c.sc);
    }
    (void)usti_canvas_notes(&c, notes, 1, true);
    usti_scale_bar(&c, &mp, (int32_t)c.o.w - 110 * c.sc, (int32_t)c.o.h - fh - 4 * c.sc,
                   70 * c.sc);
    ust_arena_restore(scratch, ms);
    *img = c.r.img;
    return UST_OK;
}

ust_status ust_scene_strip(const ust_blank *b, const ust_strip *s, int copies,
                           const ust_scene_opts *o, ust_image *img, ust_arena *out,
                           ust_arena *scratch, ust_diag *diag)
{
    if (b == NULL || b->pos == NULL || b->m < 2 || b->n < 2 || b->outline == NULL ||
        b->outline_count < 3) {
        return ust_diag_set(diag, UST_EINVAL, "strip view: the blank is empty");
    }
    return strip_draw(b, NULL, NULL, s, copies, o, img, out, scratch, diag);
}

ust_status ust_scene_strip_mesh(const ust_mesh_blank *b, const ust_mesh *m, const ust_strip *s,
                                int copies, const ust_scene_opts *o, ust_image *img,
                                ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    usti_plane_blank pb;
    ust_status st = usti_mesh_check(m, "strip view", diag);
    if (st != UST_OK) {
        return st;
    }
    if (!usti_mesh_plane_blank(b, m, &pb) || b->loop_count < 1 || b->loop_start[b->loop_count] < 3) {
        return ust_diag_set(diag, UST_EINVAL, "strip view: the blank is empty or not of the "
                                              "mesh");
    }
    return strip_draw(NULL, b, m, s, copies, o, img, out, scratch, diag);
}
