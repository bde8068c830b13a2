/* Rasteriser core: framebuffer, fixed-point triangles with the top-left fill rule,
 * lines, points, rectangles, guard-band clipping in screen space.
 * SPDX-License-Identifier: MIT
 *
 * References: Pineda, "A parallel algorithm for polygon rasterization" (SIGGRAPH 1988)
 * for edge functions; the top-left rule as specified by Direct3D 10 and OpenGL (any
 * consistent tie rule makes shared edges exact); Sutherland and Hodgman, "Reentrant
 * polygon clipping" (CACM 1974); olive.c for integer barycentrics.
 * Complexity: a triangle costs O(1) setup plus O(1) per pixel of its bounding box
 * (clamped to the scissor); a line O(1) per pixel along its major axis; clipping a
 * polygon of n vertices against the four guard planes O(n).
 *
 * Why the fill rule is exact: snapped coordinates are integers in 1/256 pixel and pixel
 * centres are at 256 i + 128, so each edge function E(p) is an exact integer (|E| < 2^50
 * by the guard band). For a shared edge, the two triangles evaluate E and -E at every
 * centre (the expansion of E_ab + E_ba is identically 0), and the tie E == 0 goes to
 * exactly one side by the top-left rule, which depends only on the edge's direction.
 */
#include "raster_internal.h"

/* ---- Integer helpers ---------------------------------------------------------------- */

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    if ((a % b) != 0 && a < 0) {
        q--;
    }
    return q;
}

static int64_t ceil_div(int64_t a, int64_t b) /* b > 0 */
{
    return -floor_div(-a, b);
}

/* n / d rounded to nearest, ties towards +infinity (d != 0). */
static int64_t round_div(int64_t n, int64_t d)
{
    if (d < 0) {
        n = -n;
        d = -d;
    }
    return floor_div(2 * n + d, 2 * d);
}

static int32_t min3(int32_t a, int32_t b, int32_t c)
{
    int32_t m = a < b ? a : b;
    return m < c ? m : c;
}

static int32_t max3(int32_t a, int32_t b, int32_t c)
{
    int32_t m = a > b ? a : b;
    return m > c ? m : c;
}

/* ---- Colour helpers ----------------------------------------------------------------- */

uint8_t ust_channel(ust_real v)
{
    if (!(v > UST_R(0.0))) {
        return 0; /* also NaN */
    }
    if (v >= UST_R(254.5)) {
        return 255;
    }
    return (uint8_t)(v + UST_R(0.5));
}

ust_rgb ust_rgb_from_real(ust_real r, ust_real g, ust_real b)
{
    ust_rgb c;
    c.r = ust_channel(r);
    c.g = ust_channel(g);
    c.b = ust_channel(b);
    return c;
}

static uint8_t blend8(unsigned dst, unsigned src, unsigned a)
{
    return (uint8_t)((src * a + dst * (255u - a) + 127u) / 255u);
}

ust_rgb ust_rgb_blend(ust_rgb dst, ust_rgb src, uint8_t a)
{
    ust_rgb c;
    c.r = blend8(dst.r, src.r, a);
    c.g = blend8(dst.g, src.g, a);
    c.b = blend8(dst.b, src.b, a);
    return c;
}

uint32_t usti_depth_q(ust_real z, int32_t bias)
{
    int64_t q;
    if (!(z > UST_R(0.0))) {
        q = 0;
    } else if (z >= UST_R(1.0)) {
        q = UST_RASTER_DEPTH_MAX;
    } else {
        q = (int64_t)(z * (ust_real)UST_RASTER_DEPTH_MAX + UST_R(0.5));
    }
    q += bias;
    if (q < 0) {
        q = 0;
    } else if (q > (int64_t)UST_RASTER_DEPTH_MAX) {
        q = UST_RASTER_DEPTH_MAX;
    }
    return (uint32_t)q;
}

/* ---- Framebuffer -------------------------------------------------------------------- */

size_t ust_raster_out_size(uint32_t w, uint32_t h, bool with_depth)
{
    size_t px = ust_image_bytes(w, h);
    if (px == 0) {
        return 0;
    }
    return ust_arena_cost(px) + (with_depth ? ust_arena_cost((size_t)w * h * 4u) : 0);
}

static void raster_setup(ust_raster *r, const ust_image *img, uint32_t *depth)
{
    r->img = *img;
    r->depth = depth;
    r->clip_x0 = 0;
    r->clip_y0 = 0;
    r->clip_x1 = img->w;
    r->clip_y1 = img->h;
    r->px_written = 0;
    r->tri_drawn = 0;
}

ust_status ust_raster_alloc(ust_raster *r, uint32_t w, uint32_t h, ust_rgb bg,
                            bool with_depth, ust_arena *out)
{
    ust_arena_mark m;
    ust_image img;
    uint32_t *depth = NULL;
    ust_status st;
    UST_ASSERT(r != NULL && out != NULL);
    if (ust_image_bytes(w, h) == 0) {
        return UST_EINVAL;
    }
    m = ust_arena_save(out);
    st = ust_image_alloc(&img, w, h, bg, out);
    if (st != UST_OK) {
        return st;
    }
    if (with_depth) {
        depth = UST_NEW(out, uint32_t, (size_t)w * h);
        if (depth == NULL) {
            ust_arena_restore(out, m);
            return UST_ENOMEM;
        }
    }
    raster_setup(r, &img, depth);
    ust_raster_clear_depth(r);
    return UST_OK;
}

ust_status ust_raster_init(ust_raster *r, const ust_image *img, uint32_t *depth)
{
    UST_ASSERT(r != NULL);
    if (img == NULL || img->px == NULL || ust_image_bytes(img->w, img->h) == 0) {
        return UST_EINVAL;
    }
    raster_setup(r, img, depth);
    return UST_OK;
}

void ust_raster_clear(ust_raster *r, ust_rgb bg)
{
    ust_image_fill(&r->img, bg);
    ust_raster_clear_depth(r);
}

void ust_raster_clear_depth(ust_raster *r)
{
    size_t i, n = (size_t)r->img.w * r->img.h;
    if (r->depth == NULL) {
        return;
    }
    for (i = 0; i < n; i++) {
        r->depth[i] = UST_RASTER_DEPTH_MAX;
    }
}

void ust_raster_set_clip(ust_raster *r, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1)
{
    r->clip_x1 = x1 < r->img.w ? x1 : r->img.w;
    r->clip_y1 = y1 < r->img.h ? y1 : r->img.h;
    r->clip_x0 = x0 < r->clip_x1 ? x0 : r->clip_x1;
    r->clip_y0 = y0 < r->clip_y1 ? y0 : r->clip_y1;
}

void ust_raster_style_default(ust_raster_style *s)
{
    s->flags = UST_RS_DEPTH_TEST | UST_RS_DEPTH_WRITE;
    s->alpha = 255;
    s->depth_bias = 0;
    s->slope_bias = UST_R(0.0);
    s->width = UST_R(1.0);
    s->lut = NULL;
}

void ust_raster_style_overlay(ust_raster_style *s)
{
    ust_raster_style_default(s);
    s->flags = 0;
}

/* ---- Fragments ---------------------------------------------------------------------- */

static inline void frag(ust_raster *r, size_t idx, uint32_t q, ust_rgb c, uint32_t flags,
                        uint8_t alpha)
{
    uint8_t *p;
    if (r->depth != NULL) {
        if ((flags & UST_RS_DEPTH_TEST) != 0 && q > r->depth[idx]) {
            return;
        }
        if ((flags & UST_RS_DEPTH_WRITE) != 0) {
            r->depth[idx] = q;
        }
    }
    p = r->img.px + 3u * idx;
    if (alpha == 255) {
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
    } else {
        p[0] = blend8(p[0], c.r, alpha);
        p[1] = blend8(p[1], c.g, alpha);
        p[2] = blend8(p[2], c.b, alpha);
    }
    r->px_written++;
}

void usti_raster_fragment(ust_raster *r, int32_t x, int32_t y, uint32_t q, ust_rgb c,
                          const ust_raster_style *s)
{
    if (x < (int32_t)r->clip_x0 || y < (int32_t)r->clip_y0 || x >= (int32_t)r->clip_x1 ||
        y >= (int32_t)r->clip_y1) {
        return;
    }
    frag(r, (size_t)y * r->img.w + (size_t)x, q, c, s->flags, s->alpha);
}

/* ---- Triangles ---------------------------------------------------------------------- */

/* Colour modes of the triangle loop. */
enum { MODE_FLAT = 0, MODE_RGB = 1, MODE_LUT = 2 };

typedef struct tri_setup {
    int64_t e[3];       /* biased edge values at the first pixel centre of the box */
    int64_t dx[3];      /* change per pixel to the right */
    int64_t dy[3];      /* change per pixel down */
    int64_t bias[3];    /* 0 for top-left edges, -1 otherwise */
    int32_t px0, px1, py0, py1; /* inclusive pixel box */
} tri_setup;

/* The pixel loop, specialised per mode by the constant `mode` after inlining. Weights:
 * vertex b gets E(c->a) / area, vertex c gets E(a->b) / area. The interpolation set-up
 * (one division) waits for the first covered pixel: most triangles of a dense mesh
 * cover none or one. */
static inline void tri_loop(ust_raster *r, const tri_setup *t, const usti_rv *a,
                            const usti_rv *b, const usti_rv *c, int64_t area,
                            const ust_raster_style *s, int mode)
{
    const uint32_t flags = s->flags;
    const uint8_t alpha = s->alpha;
    int32_t zbias = s->depth_bias;
    ust_real inv = UST_R(0.0), dz1 = UST_R(0.0), dz2 = UST_R(0.0);
    ust_real d1[3] = {0, 0, 0}, d2[3] = {0, 0, 0};
    ust_rgb flat = {0, 0, 0};
    bool ready = false;
    int64_t e0r = t->e[0], e1r = t->e[1], e2r = t->e[2];
    int32_t x, y, k;
    for (y = t->py0; y <= t->py1; y++) {
        int64_t e0 = e0r, e1 = e1r, e2 = e2r;
        size_t row = (size_t)y * r->img.w;
        for (x = t->px0; x <= t->px1; x++) {
            if ((e0 | e1 | e2) >= 0) {
                ust_real w1, w2;
                uint32_t q;
                ust_rgb col;
                if (!ready) {
                    inv = UST_R(1.0) / (ust_real)area;
                    dz1 = b->z - a->z;
                    dz2 = c->z - a->z;
                    for (k = 0; k < 3; k++) {
                        d1[k] = b->a[k] - a->a[k];
                        d2[k] = c->a[k] - a->a[k];
                    }
                    if (mode == MODE_FLAT) {
                        flat = ust_rgb_from_real(a->a[0], a->a[1], a->a[2]);
                    }
                    if (s->slope_bias > UST_R(0.0)) {
                        /* Depth change per pixel across x and y, from the edge steps. */
                        ust_real gx = ((ust_real)t->dx[1] * dz1 + (ust_real)t->dx[2] * dz2) * inv;
                        ust_real gy = ((ust_real)t->dy[1] * dz1 + (ust_real)t->dy[2] * dz2) * inv;
                        ust_real g = usti_max(usti_fabs(gx), usti_fabs(gy)) * s->slope_bias *
                                     (ust_real)UST_RASTER_DEPTH_MAX;
                        zbias = s->depth_bias + (g < UST_R(1.0e7) ? (int32_t)g : 10000000);
                    }
                    ready = true;
                }
                w1 = (ust_real)(e1 - t->bias[1]) * inv;
                w2 = (ust_real)(e2 - t->bias[2]) * inv;
                q = usti_depth_q(a->z + w1 * dz1 + w2 * dz2, zbias);
                if (mode == MODE_FLAT) {
                    col = flat;
                } else if (mode == MODE_RGB) {
                    col.r = ust_channel(a->a[0] + w1 * d1[0] + w2 * d2[0]);
                    col.g = ust_channel(a->a[1] + w1 * d1[1] + w2 * d2[1]);
                    col.b = ust_channel(a->a[2] + w1 * d1[2] + w2 * d2[2]);
                } else {
                    ust_real sv = a->a[0] + w1 * d1[0] + w2 * d2[0];
                    ust_real sh = a->a[1] + w1 * d1[1] + w2 * d2[1];
                    ust_real sp = UST_R(255.0) * (a->a[2] + w1 * d1[2] + w2 * d2[2]);
                    ust_rgb base = s->lut[ust_channel(sv * UST_R(255.0))];
                    col.r = ust_channel((ust_real)base.r * sh + sp);
                    col.g = ust_channel((ust_real)base.g * sh + sp);
                    col.b = ust_channel((ust_real)base.b * sh + sp);
                }
                frag(r, row + (size_t)x, q, col, flags, alpha);
            }
            e0 += t->dx[0];
            e1 += t->dx[1];
            e2 += t->dx[2];
        }
        e0r += t->dy[0];
        e1r += t->dy[1];
        e2r += t->dy[2];
    }
}

/* Edge from p to q, evaluated at the sample (sx, sy): E = (qx-px)(sy-py) - (qy-py)(sx-px),
 * positive inside a triangle of positive area. */
static void edge_setup(tri_setup *t, int k, const usti_rv *p, const usti_rv *q, int64_t sx,
                       int64_t sy)
{
    int64_t ex = (int64_t)q->X - p->X, ey = (int64_t)q->Y - p->Y;
    bool top_left = ey < 0 || (ey == 0 && ex > 0);
    t->bias[k] = top_left ? 0 : -1;
    t->e[k] = ex * (sy - p->Y) - ey * (sx - p->X) + t->bias[k];
    t->dx[k] = -ey * USTI_SUB;
    t->dy[k] = ex * USTI_SUB;
}

void usti_raster_tri_snapped(ust_raster *r, const usti_rv *a, const usti_rv *b,
                             const usti_rv *c, const ust_raster_style *s)
{
    tri_setup t;
    int32_t lo, hi;
    int64_t sx, sy, area;
    /* Pixel box first: centres 256 i + 128 within [min X, max X], clamped to the
     * scissor. Most triangles of a dense mesh hold no centre and end here. */
    lo = min3(a->X, b->X, c->X);
    hi = max3(a->X, b->X, c->X);
    t.px0 = (int32_t)ceil_div((int64_t)lo - USTI_HALF, USTI_SUB);
    t.px1 = (int32_t)floor_div((int64_t)hi - USTI_HALF, USTI_SUB);
    if (t.px0 < (int32_t)r->clip_x0) {
        t.px0 = (int32_t)r->clip_x0;
    }
    if (t.px1 > (int32_t)r->clip_x1 - 1) {
        t.px1 = (int32_t)r->clip_x1 - 1;
    }
    if (t.px0 > t.px1) {
        return;
    }
    lo = min3(a->Y, b->Y, c->Y);
    hi = max3(a->Y, b->Y, c->Y);
    t.py0 = (int32_t)ceil_div((int64_t)lo - USTI_HALF, USTI_SUB);
    t.py1 = (int32_t)floor_div((int64_t)hi - USTI_HALF, USTI_SUB);
    if (t.py0 < (int32_t)r->clip_y0) {
        t.py0 = (int32_t)r->clip_y0;
    }
    if (t.py1 > (int32_t)r->clip_y1 - 1) {
        t.py1 = (int32_t)r->clip_y1 - 1;
    }
    if (t.py0 > t.py1) {
        return;
    }
    area = ((int64_t)b->X - a->X) * ((int64_t)c->Y - a->Y) -
           ((int64_t)b->Y - a->Y) * ((int64_t)c->X - a->X);
    if (area == 0) {
        return;
    }
    if (area < 0) {
        /* Counter-clockwise as seen on the y-down screen: front-facing. */
        const usti_rv *tmp = b;
        if ((s->flags & UST_RS_CULL_FRONT) != 0) {
            return;
        }
        b = c;
        c = tmp;
        area = -area;
    } else if ((s->flags & UST_RS_CULL_BACK) != 0) {
        return;
    }
    sx = (int64_t)t.px0 * USTI_SUB + USTI_HALF;
    sy = (int64_t)t.py0 * USTI_SUB + USTI_HALF;
    edge_setup(&t, 0, b, c, sx, sy); /* opposite a */
    edge_setup(&t, 1, c, a, sx, sy); /* opposite b */
    edge_setup(&t, 2, a, b, sx, sy); /* opposite c */
    r->tri_drawn++;
    if (s->lut != NULL) {
        tri_loop(r, &t, a, b, c, area, s, MODE_LUT);
    } else if ((s->flags & UST_RS_FLAT) != 0) {
        /* flat: the colour of the first vertex as given (before any swap) */
        tri_loop(r, &t, a, b, c, area, s, MODE_FLAT);
    } else {
        tri_loop(r, &t, a, b, c, area, s, MODE_RGB);
    }
}

/* ---- Screen-space polygons and the guard band --------------------------------------- */

#define POLY_MAX 16

static ust_real sv_coord(const usti_sv *v, int axis)
{
    return axis == 0 ? v->x : v->y;
}

/* v = in + t (out - in): always from the inside vertex, so that a shared edge gives the
 * same new vertex in both of its triangles. */
static usti_sv sv_lerp(const usti_sv *in, const usti_sv *out, ust_real t)
{
    usti_sv v;
    int k;
    v.x = in->x + t * (out->x - in->x);
    v.y = in->y + t * (out->y - in->y);
    v.z = in->z + t * (out->z - in->z);
    for (k = 0; k < 3; k++) {
        v.a[k] = in->a[k] + t * (out->a[k] - in->a[k]);
    }
    return v;
}

/* Clips poly[0..n-1] to sign * coord(axis) <= G; returns the new count. */
static size_t clip_guard(const usti_sv *in, size_t n, usti_sv *out, int axis, ust_real sign)
{
    const ust_real g = (ust_real)UST_RASTER_GUARD_PX;
    size_t i, m = 0;
    for (i = 0; i < n; i++) {
        const usti_sv *p = &in[i], *q = &in[(i + 1) % n];
        ust_real dp = g - sign * sv_coord(p, axis), dq = g - sign * sv_coord(q, axis);
        bool pin = dp >= 0, qin = dq >= 0;
        if (pin) {
            out[m++] = *p;
        }
        if (pin != qin) {
            out[m++] = pin ? sv_lerp(p, q, dp / (dp - dq)) : sv_lerp(q, p, dq / (dq - dp));
        }
    }
    return m;
}

static bool sv_finite(const usti_sv *v)
{
    return usti_isfinite(v->x) && usti_isfinite(v->y) && usti_isfinite(v->z) &&
           usti_isfinite(v->a[0]) && usti_isfinite(v->a[1]) && usti_isfinite(v->a[2]);
}

static void sv_snap(const usti_sv *v, usti_rv *o)
{
    o->X = usti_snap(v->x);
    o->Y = usti_snap(v->y);
    o->z = v->z;
    o->a[0] = v->a[0];
    o->a[1] = v->a[1];
    o->a[2] = v->a[2];
}

void usti_raster_poly_screen(ust_raster *r, const usti_sv *v, size_t n,
                             const ust_raster_style *s)
{
    usti_sv buf[2][POLY_MAX];
    const usti_sv *poly = v;
    usti_rv first, prev, cur;
    size_t i;
    bool inside = true;
    UST_ASSERT(n <= 12);
    if (n < 3) {
        return;
    }
    for (i = 0; i < n; i++) {
        const ust_real g = (ust_real)UST_RASTER_GUARD_PX;
        if (!sv_finite(&v[i])) {
            return;
        }
        if (v[i].x < -g || v[i].x > g || v[i].y < -g || v[i].y > g) {
            inside = false;
        }
    }
    if (!inside) {
        /* Each plane adds at most one vertex: n + 4 <= 16. */
        n = clip_guard(v, n, buf[0], 0, UST_R(1.0));
        n = clip_guard(buf[0], n, buf[1], 0, UST_R(-1.0));
        n = clip_guard(buf[1], n, buf[0], 1, UST_R(1.0));
        n = clip_guard(buf[0], n, buf[1], 1, UST_R(-1.0));
        poly = buf[1];
        if (n < 3) {
            return;
        }
    }
    sv_snap(&poly[0], &first);
    sv_snap(&poly[1], &prev);
    for (i = 2; i < n; i++) {
        sv_snap(&poly[i], &cur);
        usti_raster_tri_snapped(r, &first, &prev, &cur, s);
        prev = cur;
    }
}

static void rv_to_sv(const ust_rvertex *v, const ust_raster_style *s, usti_sv *o)
{
    o->x = v->x;
    o->y = v->y;
    o->z = v->z;
    if (s->lut != NULL) {
        o->a[0] = v->s;
        o->a[1] = v->shade;
        o->a[2] = v->spec;
    } else {
        o->a[0] = (ust_real)v->c.r;
        o->a[1] = (ust_real)v->c.g;
        o->a[2] = (ust_real)v->c.b;
    }
}

void ust_raster_tri(ust_raster *r, const ust_rvertex v[3], const ust_raster_style *s)
{
    usti_sv sv[3];
    int k;
    UST_ASSERT(r != NULL && v != NULL && s != NULL);
    for (k = 0; k < 3; k++) {
        rv_to_sv(&v[k], s, &sv[k]);
    }
    if ((s->flags & UST_RS_FLAT) != 0 && s->lut == NULL) {
        /* The fan and the orientation swap must not change the flat colour. */
        sv[1].a[0] = sv[2].a[0] = sv[0].a[0];
        sv[1].a[1] = sv[2].a[1] = sv[0].a[1];
        sv[1].a[2] = sv[2].a[2] = sv[0].a[2];
    }
    usti_raster_poly_screen(r, sv, 3, s);
}

/* ---- Lines -------------------------------------------------------------------------- */

void usti_raster_line_screen(ust_raster *r, ust_real x0, ust_real y0, ust_real z0,
                             ust_real x1, ust_real y1, ust_real z1, ust_rgb c,
                             const ust_raster_style *s)
{
    int32_t X0 = usti_snap(x0), Y0 = usti_snap(y0), X1 = usti_snap(x1), Y1 = usti_snap(y1);
    int64_t dx = (int64_t)X1 - X0, dy = (int64_t)Y1 - Y0;
    bool xmajor = (dx < 0 ? -dx : dx) >= (dy < 0 ? -dy : dy);
    int64_t M0 = xmajor ? X0 : Y0, M1 = xmajor ? X1 : Y1, m0 = xmajor ? Y0 : X0;
    int64_t dM = M1 - M0, dm = xmajor ? dy : dx, k0, k1, k, step;
    int64_t lo = xmajor ? r->clip_x0 : r->clip_y0, hi = (xmajor ? r->clip_x1 : r->clip_y1);
    int64_t mlo = xmajor ? r->clip_y0 : r->clip_x0, mhi = (xmajor ? r->clip_y1 : r->clip_x1);
    ust_real dz = z1 - z0, inv;
    if (dM == 0) {
        return; /* zero length (the major delta is the larger one) */
    }
    inv = UST_R(1.0) / (ust_real)dM;
    /* Centres 256 k + 128 from M0 (inclusive) to M1 (exclusive) in travel direction. */
    if (dM > 0) {
        k0 = ceil_div(M0 - USTI_HALF, USTI_SUB);
        k1 = ceil_div(M1 - USTI_HALF, USTI_SUB) - 1;
        k0 = k0 < lo ? lo : k0;
        k1 = k1 > hi - 1 ? hi - 1 : k1;
        step = 1;
        if (k0 > k1) {
            return;
        }
    } else {
        k0 = floor_div(M0 - USTI_HALF, USTI_SUB);
        k1 = floor_div(M1 - USTI_HALF, USTI_SUB) + 1;
        k0 = k0 > hi - 1 ? hi - 1 : k0;
        k1 = k1 < lo ? lo : k1;
        step = -1;
        if (k0 < k1) {
            return;
        }
    }
    for (k = k0;; k += step) {
        int64_t cM = k * USTI_SUB + USTI_HALF, t = cM - M0;
        int64_t minor = m0 + round_div(t * dm, dM);
        int64_t j = floor_div(minor, USTI_SUB);
        if (j >= mlo && j < mhi) {
            uint32_t q = usti_depth_q(z0 + ((ust_real)t * inv) * dz, s->depth_bias);
            int32_t px = (int32_t)(xmajor ? k : j), py = (int32_t)(xmajor ? j : k);
            frag(r, (size_t)py * r->img.w + (size_t)px, q, c, s->flags, s->alpha);
        }
        if (k == k1) {
            break;
        }
    }
}

/* Clips the segment to the guard band (Liang-Barsky); false if nothing is left. */
static bool clip_segment_guard(ust_real *x0, ust_real *y0, ust_real *z0, ust_real *x1,
                               ust_real *y1, ust_real *z1)
{
    const ust_real g = (ust_real)UST_RASTER_GUARD_PX;
    ust_real t0 = UST_R(0.0), t1 = UST_R(1.0);
    ust_real dx = *x1 - *x0, dy = *y1 - *y0, dz = *z1 - *z0;
    ust_real p[4], q[4];
    int i;
    p[0] = -dx;
    q[0] = *x0 + g;
    p[1] = dx;
    q[1] = g - *x0;
    p[2] = -dy;
    q[2] = *y0 + g;
    p[3] = dy;
    q[3] = g - *y0;
    for (i = 0; i < 4; i++) {
        if (p[i] == UST_R(0.0)) {
            if (q[i] < UST_R(0.0)) {
                return false;
            }
        } else {
            ust_real t = q[i] / p[i];
            if (p[i] < UST_R(0.0)) {
                t0 = t > t0 ? t : t0;
            } else {
                t1 = t < t1 ? t : t1;
            }
        }
    }
    if (t0 > t1) {
        return false;
    }
    {
        ust_real ax = *x0, ay = *y0, az = *z0;
        *x0 = ax + t0 * dx;
        *y0 = ay + t0 * dy;
        *z0 = az + t0 * dz;
        *x1 = ax + t1 * dx;
        *y1 = ay + t1 * dy;
        *z1 = az + t1 * dz;
    }
    return true;
}

static void thick_line(ust_raster *r, ust_real x0, ust_real y0, ust_real z0, ust_real x1,
                       ust_real y1, ust_real z1, ust_rgb c, const ust_raster_style *s)
{
    ust_real dx = x1 - x0, dy = y1 - y0, len = usti_sqrt(dx * dx + dy * dy), h;
    ust_real ux, uy;
    usti_sv q[4];
    ust_raster_style st = *s;
    int k;
    if (!(len > UST_R(0.0))) {
        return;
    }
    h = s->width * UST_R(0.5);
    ux = dx / len * h; /* half-width along the segment */
    uy = dy / len * h;
    /* Corners: ends extended by h, offset by h across (-uy, ux). */
    q[0].x = x0 - ux - uy;
    q[0].y = y0 - uy + ux;
    q[1].x = x1 + ux - uy;
    q[1].y = y1 + uy + ux;
    q[2].x = x1 + ux + uy;
    q[2].y = y1 + uy - ux;
    q[3].x = x0 - ux + uy;
    q[3].y = y0 - uy - ux;
    q[0].z = q[3].z = z0;
    q[1].z = q[2].z = z1;
    for (k = 0; k < 4; k++) {
        q[k].a[0] = (ust_real)c.r;
        q[k].a[1] = (ust_real)c.g;
        q[k].a[2] = (ust_real)c.b;
    }
    st.lut = NULL;
    st.flags &= ~(UST_RS_CULL_BACK | UST_RS_CULL_FRONT);
    st.flags |= UST_RS_FLAT;
    usti_raster_poly_screen(r, q, 4, &st);
}

void ust_raster_line(ust_raster *r, const ust_rvertex *a, const ust_rvertex *b,
                     const ust_raster_style *s)
{
    ust_real x0 = a->x, y0 = a->y, z0 = a->z, x1 = b->x, y1 = b->y, z1 = b->z;
    UST_ASSERT(r != NULL && a != NULL && b != NULL && s != NULL);
    if (!usti_isfinite(x0) || !usti_isfinite(y0) || !usti_isfinite(z0) ||
        !usti_isfinite(x1) || !usti_isfinite(y1) || !usti_isfinite(z1)) {
        return;
    }
    if (s->width > UST_R(1.0)) {
        thick_line(r, x0, y0, z0, x1, y1, z1, a->c, s);
        return;
    }
    if (!clip_segment_guard(&x0, &y0, &z0, &x1, &y1, &z1)) {
        return;
    }
    usti_raster_line_screen(r, x0, y0, z0, x1, y1, z1, a->c, s);
}

/* ---- Points and rectangles ---------------------------------------------------------- */

void ust_raster_point(ust_raster *r, const ust_rvertex *p, const ust_raster_style *s)
{
    const ust_real g = (ust_real)UST_RASTER_GUARD_PX;
    int32_t X, Y;
    uint32_t q;
    UST_ASSERT(r != NULL && p != NULL && s != NULL);
    if (!usti_isfinite(p->x) || !usti_isfinite(p->y) || !usti_isfinite(p->z) || p->x < -g ||
        p->x > g || p->y < -g || p->y > g) {
        return;
    }
    X = usti_snap(p->x);
    Y = usti_snap(p->y);
    q = usti_depth_q(p->z, s->depth_bias);
    if (!(s->width > UST_R(1.5))) {
        usti_raster_fragment(r, (int32_t)floor_div(X, USTI_SUB), (int32_t)floor_div(Y, USTI_SUB),
                             q, p->c, s);
        return;
    }
    {
        /* Pixels whose centre is within the radius (all in 1/256 pixel units). */
        int64_t rad = usti_snap(s->width * UST_R(0.5)), r2 = rad * rad;
        int64_t x0 = ceil_div(X - rad - USTI_HALF, USTI_SUB);
        int64_t x1 = floor_div(X + rad - USTI_HALF, USTI_SUB);
        int64_t y0 = ceil_div(Y - rad - USTI_HALF, USTI_SUB);
        int64_t y1 = floor_div(Y + rad - USTI_HALF, USTI_SUB), x, y;
        for (y = y0; y <= y1; y++) {
            int64_t cy = y * USTI_SUB + USTI_HALF - Y;
            for (x = x0; x <= x1; x++) {
                int64_t cx = x * USTI_SUB + USTI_HALF - X;
                if (cx * cx + cy * cy <= r2) {
                    usti_raster_fragment(r, (int32_t)x, (int32_t)y, q, p->c, s);
                }
            }
        }
    }
}

void ust_raster_rect(ust_raster *r, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                     ust_rgb c, const ust_raster_style *s)
{
    uint8_t alpha = s != NULL ? s->alpha : 255;
    int32_t x, y;
    if (x0 < (int32_t)r->clip_x0) {
        x0 = (int32_t)r->clip_x0;
    }
    if (y0 < (int32_t)r->clip_y0) {
        y0 = (int32_t)r->clip_y0;
    }
    if (x1 > (int32_t)r->clip_x1) {
        x1 = (int32_t)r->clip_x1;
    }
    if (y1 > (int32_t)r->clip_y1) {
        y1 = (int32_t)r->clip_y1;
    }
    for (y = y0; y < y1; y++) {
        for (x = x0; x < x1; x++) {
            frag(r, (size_t)y * r->img.w + (size_t)x, 0, c, 0, alpha);
        }
    }
}

void ust_raster_frame(ust_raster *r, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
                      ust_rgb c)
{
    if (x1 <= x0 || y1 <= y0) {
        return;
    }
    ust_raster_rect(r, x0, y0, x1, y0 + 1, c, NULL);
    ust_raster_rect(r, x0, y1 - 1, x1, y1, c, NULL);
    ust_raster_rect(r, x0, y0 + 1, x0 + 1, y1 - 1, c, NULL);
    ust_raster_rect(r, x1 - 1, y0 + 1, x1, y1 - 1, c, NULL);
}

ust_rvertex ust_rvertex_make(ust_real x, ust_real y, ust_real z, ust_rgb c)
{
    ust_rvertex v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.c = c;
    v.s = UST_R(0.0);
    v.shade = UST_R(1.0);
    v.spec = UST_R(0.0);
    return v;
}
