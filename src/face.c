/* Faces of a part: names of the face kinds, loop checks and trimmed areas.
 * SPDX-License-Identifier: MIT
 */
#include "face_internal.h"
#include "hull_internal.h"
#include "ust_hull.h"

const char *ust_face_kind_name(ust_face_kind k)
{
    static const char *const names[UST_FACE_KIND_COUNT] = {
        "nurbs", "plane", "spline", "ruled", "revolution", "tabulated",
        "offset", "cylinder", "cone", "sphere", "torus"};
    if ((unsigned)k >= (unsigned)UST_FACE_KIND_COUNT) {
        return "";
    }
    return names[k];
}

/* ---- Quadrature -------------------------------------------------------------------- */

static const ust_real xgk[8] = {
    UST_R(0.991455371120812639206854697526329), UST_R(0.949107912342758524526189684047851),
    UST_R(0.864864423359769072789712788640926), UST_R(0.741531185599394439863864773280788),
    UST_R(0.586087235467691130294144845693013), UST_R(0.405845151377397166906606412076961),
    UST_R(0.207784955007898467600689403773245), UST_R(0.0)};
static const ust_real wgk[8] = {
    UST_R(0.022935322010529224963732008058970), UST_R(0.063092092629978553290700663189204),
    UST_R(0.104790010322250183839876322541518), UST_R(0.140653259715525918745189590510238),
    UST_R(0.169004726639267902826583426598550), UST_R(0.190350578064785409913256402421014),
    UST_R(0.204432940075298892414161999234649), UST_R(0.209482141084727828012999174891714)};
static const ust_real wg[4] = {
    UST_R(0.129484966168869693270611432679082), UST_R(0.279705391489276667901467771423780),
    UST_R(0.381830050505118944950369775488975), UST_R(0.417959183673469387755102040816327)};

static ust_status gk_step(usti_fn1 f, void *ctx, ust_real a, ust_real b, ust_real *k,
                          ust_real *g)
{
    ust_real c = (a + b) * UST_R(0.5), h = (b - a) * UST_R(0.5), fc, f1, f2;
    usti_ksum sk = {0, 0}, sg = {0, 0};
    int j;
    USTI_TRY(f(ctx, c, &fc));
    usti_ksum_add(&sk, wgk[7] * fc);
    usti_ksum_add(&sg, wg[3] * fc);
    for (j = 0; j < 7; j++) {
        USTI_TRY(f(ctx, c - h * xgk[j], &f1));
        USTI_TRY(f(ctx, c + h * xgk[j], &f2));
        usti_ksum_add(&sk, wgk[j] * (f1 + f2));
        if (j % 2 == 1) {
            usti_ksum_add(&sg, wg[j / 2] * (f1 + f2));
        }
    }
    *k = sk.s * h;
    *g = sg.s * h;
    if (!usti_isfinite(*k)) {
        return UST_ERANGE;
    }
    return UST_OK;
}

static ust_status gk_rec(usti_fn1 f, void *ctx, ust_real a, ust_real b, ust_real kab,
                         ust_real gab, ust_real rel, ust_real abs_floor, int depth,
                         usti_ksum *sum, ust_real *err)
{
    ust_real m, k1, g1, k2, g2;
    ust_real e = usti_fabs(kab - gab);
    if (e <= rel * usti_fabs(kab) + abs_floor || depth <= 0) {
        usti_ksum_add(sum, kab);
        if (e > rel * usti_fabs(kab) + abs_floor) {
            *err += e;
        }
        return UST_OK;
    }
    m = (a + b) * UST_R(0.5);
    if (!(m > a && m < b)) {
        usti_ksum_add(sum, kab);
        return UST_OK;
    }
    USTI_TRY(gk_step(f, ctx, a, m, &k1, &g1));
    USTI_TRY(gk_step(f, ctx, m, b, &k2, &g2));
    USTI_TRY(gk_rec(f, ctx, a, m, k1, g1, rel, abs_floor * UST_R(0.5), depth - 1, sum, err));
    return gk_rec(f, ctx, m, b, k2, g2, rel, abs_floor * UST_R(0.5), depth - 1, sum, err);
}

ust_status usti_gk15(usti_fn1 f, void *ctx, ust_real a, ust_real b, ust_real rel,
                     ust_real abs_floor, int depth, ust_real *result, ust_real *err)
{
    ust_real k, g;
    usti_ksum sum = {0, 0};
    if (a == b) {
        *result = 0;
        return UST_OK;
    }
    USTI_TRY(gk_step(f, ctx, a, b, &k, &g));
    USTI_TRY(gk_rec(f, ctx, a, b, k, g, rel, abs_floor, depth, &sum, err));
    *result = sum.s;
    return UST_OK;
}

/* ---- Green's theorem ------------------------------------------------------------------ */

typedef struct jac_ctx {
    const ust_nurbs_surface *s;
    ust_real v;
    usti_green *g;
} jac_ctx;

static ust_status jac_fn(void *ctx, ust_real u, ust_real *value)
{
    const jac_ctx *c = (const jac_ctx *)ctx;
    ust_nurbs_derivs d;
    ust_status st;
    if (++c->g->evals > (c->g->budget != 0 ? c->g->budget : USTI_GREEN_BUDGET)) {
        return UST_ENOCONV;
    }
    st = ust_nurbs_eval(c->s, u, c->v, 1, &d);
    if (st != UST_OK) {
        return st;
    }
    *value = usti_v3_len(usti_v3_cross(d.su, d.sv));
    return UST_OK;
}

bool usti_face_clamp(const ust_nurbs_surface *s, ust_real *u, ust_real *v)
{
    ust_real ua = s->knots_u[s->degree_u], ub = s->knots_u[s->count_u];
    ust_real va = s->knots_v[s->degree_v], vb = s->knots_v[s->count_v];
    ust_real eu = (ub - ua) * UST_R(1e-9), ev = (vb - va) * UST_R(1e-9);
    bool moved = *u < ua - eu || *u > ub + eu || *v < va - ev || *v > vb + ev;
    *u = usti_min(usti_max(*u, ua), ub);
    *v = usti_min(usti_max(*v, va), vb);
    return moved;
}

ust_status usti_green_F(usti_green *g, ust_real u, ust_real v, ust_real *F)
{
    const ust_nurbs_surface *s = g->s;
    jac_ctx c;
    ust_real lo = g->uref, hi = u, sign = 1, a, part;
    usti_ksum sum = {0, 0};
    int k, kn = s->count_u;
    c.s = s;
    c.v = v;
    c.g = g;
    if (hi < lo) {
        lo = u;
        hi = g->uref;
        sign = -1;
    }
    a = lo;
    for (k = s->degree_u + 1; k <= kn; k++) {
        ust_real kt = s->knots_u[k];
        if (kt <= a) {
            continue;
        }
        if (kt >= hi) {
            break;
        }
        USTI_TRY(usti_gk15(jac_fn, &c, a, kt, g->rel, UST_R(0.0), 12, &part, &g->err));
        usti_ksum_add(&sum, part);
        a = kt;
    }
    USTI_TRY(usti_gk15(jac_fn, &c, a, hi, g->rel, UST_R(0.0), 12, &part, &g->err));
    usti_ksum_add(&sum, part);
    *F = sign * sum.s;
    return UST_OK;
}

typedef struct seg_ctx {
    usti_green *g;
    ust_vec2 a, d;
} seg_ctx;

static ust_status seg_fn(void *ctx, ust_real t, ust_real *value)
{
    seg_ctx *c = (seg_ctx *)ctx;
    ust_real F;
    USTI_TRY(usti_green_F(c->g, c->a.x + t * c->d.x, c->a.y + t * c->d.y, &F));
    *value = F * c->d.y;
    return UST_OK;
}

/* Adds to br[] (sorted later) the t in (0, 1) where a + t d crosses the knots. */
static int knot_breaks(const ust_real *kn, int lo, int hi, ust_real a, ust_real d,
                       ust_real *br, int n, int cap)
{
    int k;
    if (d == 0) {
        return n;
    }
    for (k = lo; k <= hi && n < cap; k++) {
        ust_real t = (kn[k] - a) / d;
        if (t > 0 && t < 1 && (n == 0 || br[n - 1] != t)) {
            br[n++] = t;
        }
    }
    return n;
}

ust_status usti_green_segment(usti_green *g, ust_vec2 a, ust_vec2 b, ust_real *I)
{
    const ust_nurbs_surface *s = g->s;
    seg_ctx c;
    ust_real br[66], t0 = 0, part;
    usti_ksum sum = {0, 0};
    int n = 0, i, j;
    if (a.y == b.y) {
        *I = 0;
        return UST_OK;
    }
    c.g = g;
    c.a = a;
    c.d.x = b.x - a.x;
    c.d.y = b.y - a.y;
    n = knot_breaks(s->knots_u, s->degree_u + 1, s->count_u - 1, a.x, c.d.x, br, n, 32);
    n = knot_breaks(s->knots_v, s->degree_v + 1, s->count_v - 1, a.y, c.d.y, br, n, 64);
    for (i = 1; i < n; i++) { /* insertion sort: few breaks */
        ust_real x = br[i];
        for (j = i; j > 0 && br[j - 1] > x; j--) {
            br[j] = br[j - 1];
        }
        br[j] = x;
    }
    br[n++] = 1;
    for (i = 0; i < n; i++) {
        if (br[i] <= t0) {
            continue;
        }
        USTI_TRY(usti_gk15(seg_fn, &c, t0, br[i], g->rel, g->scale * g->rel * UST_R(1e-3), 16,
                      &part, &g->err));
        usti_ksum_add(&sum, part);
        t0 = br[i];
    }
    *I = sum.s;
    return UST_OK;
}

ust_status ust_face_area(const ust_face *f, ust_real rel_tol, double *area, ust_diag *diag)
{
    usti_green g;
    usti_ksum sum = {0, 0};
    uint32_t l, i;
    ust_real scale;
    ust_vec3 lo, hi;
    if (f == NULL || area == NULL || f->loop_count == 0 || f->loops == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "face: no loops to integrate over");
    }
    USTI_TRY(ust_nurbs_validate(&f->surface, diag));
    g.s = &f->surface;
    g.uref = f->surface.u0;
    g.rel = rel_tol > 0 ? rel_tol : (ust_real)UST_FACE_AREA_REL;
    g.err = 0;
    g.evals = 0;
    g.budget = 0;
    ust_nurbs_ctrl_bbox(&f->surface, &lo, &hi);
    scale = usti_v3_dot(usti_v3_sub(hi, lo), usti_v3_sub(hi, lo));
    g.scale = scale;
    for (l = 0; l < f->loop_count; l++) {
        const ust_face_loop *lp = &f->loops[l];
        for (i = 0; i < lp->count; i++) {
            ust_vec2 a = lp->uv[i], b = lp->uv[(i + 1u) % lp->count];
            ust_real I, ua = a.x, va = a.y, ub = b.x, vb = b.y;
            ust_status st;
            if (usti_face_clamp(g.s, &ua, &va) || usti_face_clamp(g.s, &ub, &vb)) {
                return ust_diag_set(diag, UST_EINVAL,
                                    "face %u: loop %u point %u lies outside the surface's "
                                    "knot range",
                                    (unsigned)f->id, (unsigned)l, (unsigned)i);
            }
            a.x = ua;
            a.y = va;
            b.x = ub;
            b.y = vb;
            st = usti_green_segment(&g, a, b, &I);
            if (st != UST_OK) {
                return ust_diag_set(diag, st, "face %u: the area integral failed (%s)",
                                    (unsigned)f->id, ust_status_str(st));
            }
            usti_ksum_add(&sum, I);
        }
    }
    if (!usti_isfinite(sum.s)) {
        return ust_diag_set(diag, UST_ERANGE, "face %u: the area is not finite",
                            (unsigned)f->id);
    }
    if (g.err > UST_R(1e-6) * usti_fabs(sum.s) + scale * UST_R(1e-12)) {
        return ust_diag_set(diag, UST_ENOCONV,
                            "face %u: the area integral did not converge (estimate %g, "
                            "error %g)",
                            (unsigned)f->id, (double)sum.s, (double)g.err);
    }
    *area = (double)sum.s;
    return UST_OK;
}

/* ---- Loop checks ------------------------------------------------------------------------ */

static void loop_reverse(ust_face_loop *lp)
{
    ust_vec2 *p = (ust_vec2 *)(uintptr_t)lp->uv;
    ust_face_segment *sg = (ust_face_segment *)(uintptr_t)lp->segments;
    uint32_t n = lp->count, i, k;
    /* Old point i goes to (n - i) mod n: point 0 stays first. A segment runs from its
     * first point to the next segment's first (point 0 after the last); reversed, it runs
     * from the image of that end to the image of its first. */
    for (i = 1; i < n - i; i++) {
        ust_vec2 t = p[i];
        p[i] = p[n - i];
        p[n - i] = t;
    }
    if (sg != NULL && lp->segment_count > 0) {
        uint32_t m = lp->segment_count;
        for (k = 0; k < m; k++) {
            uint32_t end = k + 1u < m ? sg[k + 1].first : n;
            sg[k].first = (n - end) % n;
            sg[k].reversed = !sg[k].reversed;
        }
        for (k = 0; k < m / 2; k++) {
            ust_face_segment t = sg[k];
            sg[k] = sg[m - 1u - k];
            sg[m - 1u - k] = t;
        }
    }
}

static bool on_segment(const ust_vec2 *a, const ust_vec2 *b, const ust_vec2 *p)
{
    return usti_min(a->x, b->x) <= p->x && p->x <= usti_max(a->x, b->x) &&
           usti_min(a->y, b->y) <= p->y && p->y <= usti_max(a->y, b->y);
}

static bool segs_meet(const ust_vec2 *a, const ust_vec2 *b, const ust_vec2 *c,
                      const ust_vec2 *d)
{
    int o1 = ust_orient2d(a, b, c), o2 = ust_orient2d(a, b, d);
    int o3 = ust_orient2d(c, d, a), o4 = ust_orient2d(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) {
        return true;
    }
    return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
           (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

static int winding(const ust_vec2 *p, uint32_t n, const ust_vec2 *q)
{
    int w = 0;
    uint32_t i;
    for (i = 0; i < n; i++) {
        const ust_vec2 *a = &p[i], *b = &p[(i + 1u) % n];
        if (a->y <= q->y) {
            if (b->y > q->y && ust_orient2d(a, b, q) > 0) {
                w++;
            }
        } else if (b->y <= q->y && ust_orient2d(a, b, q) < 0) {
            w--;
        }
    }
    return w;
}

/* Whether segments si and sj (indices into the flattened loops) meet where they should
 * not; UST_EINVAL with the reason then. */
static ust_status pair_check(const ust_face_loop *loops, const uint32_t *base,
                             const uint32_t *loop_of, uint32_t si, uint32_t sj, ust_diag *why)
{
    uint32_t li = loop_of[si], ii = si - base[li], ni = loops[li].count;
    uint32_t lj = loop_of[sj], ij = sj - base[lj], nj = loops[lj].count;
    const ust_vec2 *a = &loops[li].uv[ii], *b = &loops[li].uv[(ii + 1u) % ni];
    const ust_vec2 *c = &loops[lj].uv[ij], *d = &loops[lj].uv[(ij + 1u) % nj];
    bool meet;
    if (si == sj || usti_max(c->y, d->y) < usti_min(a->y, b->y) ||
        usti_min(c->y, d->y) > usti_max(a->y, b->y) ||
        usti_max(c->x, d->x) < usti_min(a->x, b->x) ||
        usti_min(c->x, d->x) > usti_max(a->x, b->x)) {
        return UST_OK;
    }
    if (li == lj && ((ij + 1u) % ni == ii || (ii + 1u) % ni == ij)) {
        /* adjacent: they share a point; they meet elsewhere only when collinear and
         * folding back */
        const ust_vec2 *sh = (ij + 1u) % ni == ii ? a : c;
        const ust_vec2 *x = sh == a ? b : a, *y = sh == a ? c : d;
        if (ni == 3 && !(ust_orient2d(sh, x, y) == 0)) {
            return UST_OK;
        }
        meet = ni > 2 && ust_orient2d(sh, x, y) == 0 &&
               (x->x - sh->x) * (y->x - sh->x) + (x->y - sh->y) * (y->y - sh->y) > 0;
    } else {
        meet = segs_meet(a, b, c, d);
    }
    if (!meet) {
        return UST_OK;
    }
    if (li == lj) {
        return ust_diag_set(why, UST_EINVAL,
                            "loop %u intersects itself (segments %u and %u, near u %g v %g)",
                            (unsigned)li, (unsigned)ii, (unsigned)ij, (double)a->x,
                            (double)a->y);
    }
    return ust_diag_set(why, UST_EINVAL, "loops %u and %u cross or touch (near u %g v %g)",
                        (unsigned)(li < lj ? li : lj), (unsigned)(li < lj ? lj : li),
                        (double)a->x, (double)a->y);
}

/* The cell range of segment k in a g x g grid over [x0, x0 + w] x [y0, y0 + h]. */
typedef struct cell_box {
    uint32_t cx0, cy0, cx1, cy1;
} cell_box;

static uint32_t cell_of(ust_real t, ust_real t0, ust_real span, uint32_t g)
{
    ust_real c = span > 0 ? (t - t0) / span * (ust_real)g : 0;
    if (!(c > 0)) {
        return 0;
    }
    return c >= (ust_real)g ? g - 1u : (uint32_t)c;
}

/* All pairs of segments that share a cell of a uniform grid (each pair once, in the
 * first cell both cover); segments covering more than 16 cells are tested against all.
 * Returns UST_OK, the first pair_check failure, or UST_ENOMEM. */
static ust_status grid_check(const ust_face_loop *loops, uint32_t nloops, const uint32_t *base,
                             const uint32_t *loop_of, uint32_t total, ust_arena *scratch,
                             ust_diag *why)
{
    ust_status res = UST_OK, *st = &res;
    ust_arena_mark m = ust_arena_save(scratch);
    ust_real x0, y0, x1, y1, w, h;
    uint32_t g = 1, l, i, k, nlong = 0, entries = 0, c;
    cell_box *cb;
    uint32_t *start, *fill, *ent, *longs;
    x0 = x1 = loops[0].uv[0].x;
    y0 = y1 = loops[0].uv[0].y;
    for (l = 0; l < nloops; l++) {
        for (i = 0; i < loops[l].count; i++) {
            x0 = usti_min(x0, loops[l].uv[i].x);
            x1 = usti_max(x1, loops[l].uv[i].x);
            y0 = usti_min(y0, loops[l].uv[i].y);
            y1 = usti_max(y1, loops[l].uv[i].y);
        }
    }
    w = x1 - x0;
    h = y1 - y0;
    while (g < 512u && (g * 2u) * (g * 2u) <= total) {
        g *= 2u;
    }
    cb = UST_NEW(scratch, cell_box, total);
    start = UST_NEW(scratch, uint32_t, g * g + 1u);
    fill = UST_NEW(scratch, uint32_t, g * g);
    longs = UST_NEW(scratch, uint32_t, total);
    if (cb == NULL || start == NULL || fill == NULL || longs == NULL) {
        ust_arena_restore(scratch, m);
        return ust_arena_oom(scratch, why, "face");
    }
    memset(start, 0, (size_t)(g * g + 1u) * sizeof *start);
    for (k = 0; k < total; k++) {
        uint32_t li = loop_of[k], ii = k - base[li], ni = loops[li].count;
        const ust_vec2 *a = &loops[li].uv[ii], *b = &loops[li].uv[(ii + 1u) % ni];
        cb[k].cx0 = cell_of(usti_min(a->x, b->x), x0, w, g);
        cb[k].cx1 = cell_of(usti_max(a->x, b->x), x0, w, g);
        cb[k].cy0 = cell_of(usti_min(a->y, b->y), y0, h, g);
        cb[k].cy1 = cell_of(usti_max(a->y, b->y), y0, h, g);
        if ((cb[k].cx1 - cb[k].cx0 + 1u) * (cb[k].cy1 - cb[k].cy0 + 1u) > 16u) {
            longs[nlong++] = k;
            cb[k].cx0 = 1u;
            cb[k].cx1 = 0; /* in no cell */
            continue;
        }
        for (c = cb[k].cy0; c <= cb[k].cy1; c++) {
            uint32_t x;
            for (x = cb[k].cx0; x <= cb[k].cx1; x++) {
                start[c * g + x + 1u]++;
                entries++;
            }
        }
    }
    ent = UST_NEW(scratch, uint32_t, entries > 0 ? entries : 1u);
    if (ent == NULL) {
        ust_arena_restore(scratch, m);
        return ust_arena_oom(scratch, why, "face");
    }
    for (c = 0; c < g * g; c++) {
        start[c + 1u] += start[c];
        fill[c] = start[c];
    }
    for (k = 0; k < total; k++) {
        for (c = cb[k].cy0; cb[k].cx0 <= cb[k].cx1 && c <= cb[k].cy1; c++) {
            uint32_t x;
            for (x = cb[k].cx0; x <= cb[k].cx1; x++) {
                ent[fill[c * g + x]++] = k;
            }
        }
    }
    for (c = 0; c < g * g && *st == UST_OK; c++) {
        uint32_t cx = c % g, cy = c / g, p, q;
        for (p = start[c]; p < start[c + 1u] && *st == UST_OK; p++) {
            uint32_t a = ent[p];
            for (q = p + 1u; q < start[c + 1u]; q++) {
                uint32_t b = ent[q];
                uint32_t fx = cb[a].cx0 > cb[b].cx0 ? cb[a].cx0 : cb[b].cx0;
                uint32_t fy = cb[a].cy0 > cb[b].cy0 ? cb[a].cy0 : cb[b].cy0;
                if (fx != cx || fy != cy) {
                    continue; /* tested in their first common cell */
                }
                *st = pair_check(loops, base, loop_of, a, b, why);
                if (*st != UST_OK) {
                    break;
                }
            }
        }
    }
    for (i = 0; i < nlong && *st == UST_OK; i++) {
        for (k = 0; k < total && *st == UST_OK; k++) {
            bool other_long = cb[k].cx0 > cb[k].cx1;
            if (k == longs[i] || (other_long && k < longs[i])) {
                continue; /* a pair of long segments is tested once */
            }
            *st = pair_check(loops, base, loop_of, longs[i], k, why);
        }
    }
    ust_arena_restore(scratch, m);
    return res;
}

ust_status ust_face_loops_check(ust_face *f, ust_arena *scratch, ust_diag *why)
{
    ust_face_loop *loops = (ust_face_loop *)(uintptr_t)f->loops;
    uint32_t l, i, total = 0, k, j;
    ust_arena_mark m = ust_arena_save(scratch);
    uint32_t *loop_of, *base;
    ust_real *box;
    ust_status st = UST_OK;
    if (f->loop_count == 0 || loops == NULL) {
        return ust_diag_set(why, UST_EDEGEN, "the face has no loop");
    }
    for (l = 0; l < f->loop_count; l++) {
        ust_face_loop *lp = &loops[l];
        ust_real a;
        for (i = 0; i < lp->count; i++) {
            const ust_vec2 *p = &lp->uv[i], *q = &lp->uv[(i + 1u) % lp->count];
            if (p->x == q->x && p->y == q->y) {
                return ust_diag_set(why, UST_EDEGEN, "loop %u repeats point %u", (unsigned)l,
                                    (unsigned)i);
            }
        }
        if (lp->count < 3) {
            return ust_diag_set(why, UST_EDEGEN, "loop %u has %u points (3 needed)",
                                (unsigned)l, (unsigned)lp->count);
        }
        a = usti_face_loop_area(lp->uv, lp->count);
        if (a == 0) {
            return ust_diag_set(why, UST_EDEGEN, "loop %u encloses no area", (unsigned)l);
        }
        if ((l == 0) != (a > 0)) {
            loop_reverse(lp);
            f->flags |= UST_FACE_REORIENTED;
        }
        total += lp->count;
    }
    loop_of = UST_NEW(scratch, uint32_t, total);
    base = UST_NEW(scratch, uint32_t, f->loop_count);
    if (loop_of == NULL || base == NULL) {
        ust_arena_restore(scratch, m);
        return ust_arena_oom(scratch, why, "face");
    }
    for (l = 0, k = 0; l < f->loop_count; l++) {
        base[l] = k;
        for (i = 0; i < loops[l].count; i++, k++) {
            loop_of[k] = l;
        }
    }
    st = grid_check(loops, f->loop_count, base, loop_of, total, scratch, why);
    if (st != UST_OK) {
        ust_arena_restore(scratch, m);
        return st;
    }
    ust_arena_restore(scratch, m);
    /* Nesting: the loops do not cross (above), so one point of each hole decides. A point
     * outside a hole's bounding box has winding 0 in it: the boxes spare the quadratic
     * count of full winding sums on faces with many holes (a perforated plate). */
    box = f->loop_count > 2 ? UST_NEW(scratch, ust_real, 4u * f->loop_count) : NULL;
    if (box != NULL) {
        for (l = 0; l < f->loop_count; l++) {
            ust_real *b = &box[4u * l];
            b[0] = b[2] = loops[l].uv[0].x;
            b[1] = b[3] = loops[l].uv[0].y;
            for (i = 1; i < loops[l].count; i++) {
                b[0] = usti_min(b[0], loops[l].uv[i].x);
                b[1] = usti_min(b[1], loops[l].uv[i].y);
                b[2] = usti_max(b[2], loops[l].uv[i].x);
                b[3] = usti_max(b[3], loops[l].uv[i].y);
            }
        }
    }
    for (l = 1; l < f->loop_count && st == UST_OK; l++) {
        const ust_vec2 *q = &loops[l].uv[0];
        if (winding(loops[0].uv, loops[0].count, q) == 0) {
            st = ust_diag_set(why, UST_EINVAL, "hole %u lies outside the outer loop",
                              (unsigned)l);
        }
        for (j = 1; j < f->loop_count && st == UST_OK; j++) {
            const ust_real *b = box != NULL ? &box[4u * j] : NULL;
            if (j == l || (b != NULL && (q->x < b[0] || q->y < b[1] || q->x > b[2] ||
                                         q->y > b[3]))) {
                continue;
            }
            if (winding(loops[j].uv, loops[j].count, q) != 0) {
                st = ust_diag_set(why, UST_EINVAL, "hole %u lies inside hole %u",
                                  (unsigned)l, (unsigned)j);
            }
        }
    }
    ust_arena_restore(scratch, m);
    return st;
}
