/* Material utilisation: minimum-area rectangle (rotating calipers) and strip layouts of a
 * blank for a coil-fed blanking die. See include/ust_nest.h for the definitions.
 * SPDX-License-Identifier: MIT
 *
 * References: H. Freeman and R. Shapira, "Determining the minimum-area encasing
 * rectangle for an arbitrary closed curve", CACM 18 (1975) (a side lies on a hull
 * edge); G. Toussaint, "Solving geometric problems with the rotating calipers" (1983);
 * D. Douglas and T. Peucker (1973) for the simplification of the search outline; the
 * no-fit polygon of strip nesting (Art 1966, Nee 1984 for blanking layouts), taken here
 * edge pair by edge pair along a line.
 * Complexity: see ust_nest_scratch_size and ust_nest in the header.
 */
#include "ust_internal.h"
#include "ust_nest.h"
#include "ust_hull.h"

/* Intervals buffered per pass of the pitch and offset searches (see ivset). */
#define NEST_IVLS 4096u
/* Two-row candidates whose second row meets more copies of the first than this (a
 * sliver far longer along the feed than its pitch) are skipped: they cost that many
 * times more; such a part is laid out in one row. */
#define NEST_ROW_COPIES_MAX 16

/* ---- Small helpers ---------------------------------------------------------------------- */

static ust_vec2 v2(ust_real x, ust_real y)
{
    ust_vec2 r;
    r.x = x;
    r.y = y;
    return r;
}

static ust_real deg2rad(ust_real d)
{
    return d * (UST_PI / UST_R(180.0));
}

/* Rotates in[0..n-1] by `deg` counter-clockwise into out. */
static void rotate_all(const ust_vec2 *in, size_t n, ust_real deg, ust_vec2 *out)
{
    ust_real a = deg2rad(deg), c = usti_cos(a), s = usti_sin(a);
    size_t i;
    for (i = 0; i < n; i++) {
        out[i] = v2(c * in[i].x - s * in[i].y, s * in[i].x + c * in[i].y);
    }
}

typedef struct box2 {
    ust_real x0, y0, x1, y1;
} box2;

static box2 box_of(const ust_vec2 *p, size_t n)
{
    box2 b;
    ust_vec2 lo, hi;
    usti_bbox2(p, n, &lo, &hi);
    b.x0 = lo.x;
    b.y0 = lo.y;
    b.x1 = hi.x;
    b.y1 = hi.y;
    return b;
}

static ust_real norm_angle(ust_real deg)
{
    while (deg < 0) {
        deg += 180;
    }
    while (deg >= 180) {
        deg -= 180;
    }
    return deg;
}

/* ---- Minimum rectangle -------------------------------------------------------------------- */

void ust_nest_opts_default(ust_nest_opts *o)
{
    o->bridge = UST_R(1.5);
    o->angle_step_deg = 2;
    o->shifts = 24;
    o->two_rows = true;
}

size_t ust_nest_scratch_size(size_t n)
{
    size_t s = ust_hull_out_size(n) + ust_arena_cost(ust_hull_scratch_size(n));
    /* rotated copies (2), the simplified outlines (2), DP flags and stack */
    s += 4u * ust_arena_cost(n * sizeof(ust_vec2)) + ust_arena_cost(n) +
         ust_arena_cost(2u * n * sizeof(size_t)) +
         ust_arena_cost(NEST_IVLS * 2u * sizeof(ust_real));
    return s + 256u;
}

static ust_status check_points(const ust_vec2 *p, size_t n)
{
    size_t i;
    if (p == NULL || n < 3u) {
        return UST_EINVAL;
    }
    if (n > UST_NEST_POINTS_MAX) {
        return UST_ELIMIT;
    }
    for (i = 0; i < n; i++) {
        if (!usti_isfinite(p[i].x) || !usti_isfinite(p[i].y)) {
            return UST_EINVAL;
        }
    }
    return UST_OK;
}

/* Advances the caliper at hull vertex `at` while the next vertex lies farther along
 * (dx, dy); at most once around the hull. */
static size_t caliper(const ust_vec2 *v, size_t hn, size_t at, ust_real dx, ust_real dy)
{
    size_t guard;
    for (guard = 0; guard < hn; guard++) {
        const ust_vec2 *p = &v[at % hn], *q = &v[(at + 1u) % hn];
        if (!((q->x - p->x) * dx + (q->y - p->y) * dy > 0)) {
            break;
        }
        at++;
    }
    return at;
}

ust_status ust_min_rect_compute(const ust_vec2 *outline, size_t n, ust_real part_area,
                                ust_min_rect *r, ust_arena *scratch)
{
    ust_arena_mark m;
    ust_hull h;
    ust_status st = check_points(outline, n);
    ust_min_rect best;
    ust_real best_area = UST_REAL_MAX;
    size_t i, j = 0, k = 0, l = 0, hn;
    const ust_vec2 *v;
    UST_ASSERT(r != NULL && scratch != NULL);
    if (st != UST_OK) {
        return st;
    }
    if (!usti_isfinite(part_area) || part_area < 0) {
        return UST_EINVAL;
    }
    m = ust_arena_save(scratch);
    {
        /* The hull's own scratch is a block carved from ours, so that its restore
         * cannot release the hull itself. */
        size_t hs = ust_hull_scratch_size(n);
        void *blk = ust_arena_alloc(scratch, hs);
        ust_arena sub;
        if (blk == NULL) {
            ust_arena_restore(scratch, m);
            return UST_ENOMEM;
        }
        ust_arena_init(&sub, blk, hs);
        st = ust_hull_graham(outline, n, &h, scratch, &sub);
    }
    if (st != UST_OK) {
        ust_arena_restore(scratch, m);
        return st;
    }
    if (h.n < 3u) {
        ust_arena_restore(scratch, m);
        return UST_EDEGEN;
    }
    v = h.v;
    hn = h.n;
    memset(&best, 0, sizeof best);
    /* Rotating calipers: for the hull edge i, j is the vertex farthest along the edge,
     * k the farthest from its line, l the farthest back along it; each only advances. */
    for (i = 0; i < hn; i++) {
        const ust_vec2 *a = &v[i], *b = &v[(i + 1u) % hn];
        ust_real ex = b->x - a->x, ey = b->y - a->y, len = usti_sqrt(ex * ex + ey * ey);
        ust_real ux = ex / len, uy = ey / len, nx = -uy, ny = ux;
        ust_real umax, umin, hgt, area;
        if (i == 0) {
            j = 1;
        }
        j = caliper(v, hn, j, ux, uy);
        if (i == 0) {
            k = j;
        }
        k = caliper(v, hn, k, nx, ny);
        if (i == 0) {
            l = k;
        }
        l = caliper(v, hn, l, -ux, -uy);
        umax = (v[j % hn].x - a->x) * ux + (v[j % hn].y - a->y) * uy;
        umin = (v[l % hn].x - a->x) * ux + (v[l % hn].y - a->y) * uy;
        hgt = (v[k % hn].x - a->x) * nx + (v[k % hn].y - a->y) * ny;
        area = (umax - umin) * hgt;
        if (area < best_area) {
            ust_real w = umax - umin;
            best_area = area;
            best.corner[0] = v2(a->x + ux * umin, a->y + uy * umin);
            best.corner[1] = v2(a->x + ux * umax, a->y + uy * umax);
            best.corner[2] = v2(best.corner[1].x + nx * hgt, best.corner[1].y + ny * hgt);
            best.corner[3] = v2(best.corner[0].x + nx * hgt, best.corner[0].y + ny * hgt);
            if (w >= hgt) {
                best.width = w;
                best.height = hgt;
                best.angle_deg = norm_angle(usti_atan2(uy, ux) * (UST_R(180.0) / UST_PI));
            } else {
                best.width = hgt;
                best.height = w;
                best.angle_deg = norm_angle(usti_atan2(ny, nx) * (UST_R(180.0) / UST_PI));
            }
        }
    }
    ust_arena_restore(scratch, m);
    if (!(best_area > 0) || !usti_isfinite(best_area)) {
        return UST_EDEGEN;
    }
    best.area = best_area;
    best.utilisation = part_area / best_area;
    *r = best;
    return UST_OK;
}

/* ---- Simplification (Douglas-Peucker on the closed outline) ------------------------------- */

static ust_real seg_dist2(ust_vec2 p, ust_vec2 a, ust_vec2 b)
{
    ust_real dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy, t, ex, ey;
    t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    ex = a.x + t * dx - p.x;
    ey = a.y + t * dy - p.y;
    return ex * ex + ey * ey;
}

/* Keeps vertices of p so that every dropped vertex is within tol of its chord; returns
 * the number kept (at least 3 for a polygon with area), written to out. */
static size_t simplify(const ust_vec2 *p, size_t n, ust_real tol, uint8_t *keep,
                       size_t *stack, ust_vec2 *out)
{
    size_t far = 0, i, sp = 0, m = 0;
    ust_real best = -1, tol2 = tol * tol;
    memset(keep, 0, n);
    for (i = 1; i < n; i++) {
        ust_real dx = p[i].x - p[0].x, dy = p[i].y - p[0].y, d = dx * dx + dy * dy;
        if (d > best) {
            best = d;
            far = i;
        }
    }
    keep[0] = 1;
    keep[far] = 1;
    /* Chains 0..far and far..n (n meaning 0 again). */
    stack[sp++] = 0;
    stack[sp++] = far;
    stack[sp++] = far;
    stack[sp++] = n;
    while (sp > 0) {
        size_t hi = stack[--sp], lo = stack[--sp], at = 0, q;
        ust_real dmax = -1;
        ust_vec2 a = p[lo], b = p[hi % n];
        for (q = lo + 1u; q < hi; q++) {
            ust_real d = seg_dist2(p[q], a, b);
            if (d > dmax) {
                dmax = d;
                at = q;
            }
        }
        /* The first split of each chain is forced so that at least 4 vertices stay. */
        if (at != 0 && (dmax > tol2 || (lo == 0 && hi == far) || (lo == far && hi == n))) {
            keep[at] = 1;
            stack[sp++] = lo;
            stack[sp++] = at;
            stack[sp++] = at;
            stack[sp++] = hi;
        }
    }
    for (i = 0; i < n; i++) {
        if (keep[i]) {
            out[m++] = p[i];
        }
    }
    return m;
}

/* Simplifies to at most `target` vertices (doubling the tolerance from 1e-6 of the
 * diagonal); returns the count in out and the tolerance in *tol_out (0 when p is
 * copied whole). */
static size_t simplify_to(const ust_vec2 *p, size_t n, size_t target, uint8_t *keep,
                          size_t *stack, ust_vec2 *out, ust_real *tol_out)
{
    box2 b = box_of(p, n);
    ust_real tol = usti_sqrt((b.x1 - b.x0) * (b.x1 - b.x0) + (b.y1 - b.y0) * (b.y1 - b.y0)) *
                   UST_R(1e-6);
    size_t m;
    *tol_out = 0;
    if (n <= target) {
        memcpy(out, p, n * sizeof *p);
        return n;
    }
    for (;;) {
        m = simplify(p, n, tol, keep, stack, out);
        if (m <= target) {
            *tol_out = tol;
            return m;
        }
        tol *= 2;
    }
}

/* ---- Too-close intervals ------------------------------------------------------------------ */

typedef struct ivl {
    ust_real lo, hi; /* empty when lo >= hi */
} ivl;

static void ivl_add(ivl *acc, ust_real lo, ust_real hi)
{
    if (!(lo < hi)) {
        return;
    }
    if (!(acc->lo < acc->hi)) {
        acc->lo = lo;
        acc->hi = hi;
        return;
    }
    acc->lo = usti_min(acc->lo, lo);
    acc->hi = usti_max(acc->hi, hi);
}

/* The lambdas where q + lambda u (|u| = 1, an axis) is closer than r to point c. */
static void disk_ivl(ivl *acc, ust_vec2 c, ust_vec2 q, ust_vec2 u, ust_real r)
{
    ust_real wx = c.x - q.x, wy = c.y - q.y;
    ust_real pr = wx * u.x + wy * u.y, perp = wx * u.y - wy * u.x;
    if (usti_fabs(perp) < r) {
        ust_real h = usti_sqrt(r * r - perp * perp);
        ivl_add(acc, pr - h, pr + h);
    }
}

/* The lambdas where q + lambda u is closer than r to the inside of segment ab (its
 * perpendicular projection falls strictly inside). */
static void band_ivl(ivl *acc, ust_vec2 a, ust_vec2 b, ust_vec2 q, ust_vec2 u, ust_real r)
{
    ust_real dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy, rl;
    ust_real f0, f1, g0, g1, lo = -UST_REAL_MAX, hi = UST_REAL_MAX;
    if (!(l2 > 0)) {
        return;
    }
    rl = r * usti_sqrt(l2);
    f0 = (q.x - a.x) * dy - (q.y - a.y) * dx;
    f1 = u.x * dy - u.y * dx;
    g0 = (q.x - a.x) * dx + (q.y - a.y) * dy;
    g1 = u.x * dx + u.y * dy;
    if (f1 == 0) {
        if (!(usti_fabs(f0) < rl)) {
            return;
        }
    } else {
        ust_real l1 = (-rl - f0) / f1, l2b = (rl - f0) / f1;
        lo = usti_max(lo, usti_min(l1, l2b));
        hi = usti_min(hi, usti_max(l1, l2b));
    }
    if (g1 == 0) {
        if (!(g0 > 0 && g0 < l2)) {
            return;
        }
    } else {
        ust_real m1 = -g0 / g1, m2 = (l2 - g0) / g1;
        lo = usti_max(lo, usti_min(m1, m2));
        hi = usti_min(hi, usti_max(m1, m2));
    }
    ivl_add(acc, lo, hi);
}

/* The lambdas at which edge f (b0 b1) moved by q + lambda u comes closer than r to edge
 * e (a0 a1): the line's crossing of the r-neighbourhood of the parallelogram e - f
 * (convex, so one interval: the hull of those of its corners and sides). */
static ivl pair_ivl(ust_vec2 a0, ust_vec2 a1, ust_vec2 b0, ust_vec2 b1, ust_vec2 q,
                    ust_vec2 u, ust_real r)
{
    ivl acc;
    ust_vec2 c00 = v2(a0.x - b0.x, a0.y - b0.y), c10 = v2(a1.x - b0.x, a1.y - b0.y);
    ust_vec2 c01 = v2(a0.x - b1.x, a0.y - b1.y), c11 = v2(a1.x - b1.x, a1.y - b1.y);
    acc.lo = 0;
    acc.hi = 0;
    disk_ivl(&acc, c00, q, u, r);
    disk_ivl(&acc, c10, q, u, r);
    disk_ivl(&acc, c01, q, u, r);
    disk_ivl(&acc, c11, q, u, r);
    band_ivl(&acc, c00, c10, q, u, r);
    band_ivl(&acc, c01, c11, q, u, r);
    band_ivl(&acc, c00, c01, q, u, r);
    band_ivl(&acc, c10, c11, q, u, r);
    return acc;
}

/* ---- Pitch and row offset ---------------------------------------------------------------- */

/* A bounded set of too-close intervals met in one pass over the edge pairs, for the
 * smallest uncovered value at or above t. Only intervals ending above t are kept; when
 * the buffer fills, the half with the largest starts is dropped and `limit` lowered to
 * the smallest start dropped, so the sweep's answer is exact below `limit` and a lower
 * bound above it (the next pass continues from there). */
typedef struct ivset {
    ivl *buf;
    size_t n, cap;
    ust_real t, limit;
} ivset;

static void ivl_sift(ivl *a, size_t i, size_t n)
{
    for (;;) {
        size_t c = 2u * i + 1u;
        ivl tmp;
        if (c >= n) {
            return;
        }
        if (c + 1u < n && a[c + 1u].lo > a[c].lo) {
            c++;
        }
        if (!(a[c].lo > a[i].lo)) {
            return;
        }
        tmp = a[i];
        a[i] = a[c];
        a[c] = tmp;
        i = c;
    }
}

/* Heap sort by start (in place, no memory). */
static void ivl_sort(ivl *a, size_t n)
{
    size_t i;
    for (i = n / 2u; i-- > 0;) {
        ivl_sift(a, i, n);
    }
    for (i = n; i-- > 1u;) {
        ivl tmp = a[0];
        a[0] = a[i];
        a[i] = tmp;
        ivl_sift(a, 0, i);
    }
}

static void ivset_add(ivset *v, ust_real lo, ust_real hi)
{
    if (!(hi > v->t) || !(lo < v->limit) || !(lo < hi)) {
        return;
    }
    if (v->n == v->cap) {
        ivl_sort(v->buf, v->n);
        v->n = v->cap / 2u;
        v->limit = v->buf[v->n].lo;
        if (!(lo < v->limit)) {
            return;
        }
    }
    v->buf[v->n].lo = lo;
    v->buf[v->n].hi = hi;
    v->n++;
}

/* Sweeps the set from v->t: returns the smallest value >= t in no interval (exact
 * below v->limit). */
static ust_real ivset_sweep(ivset *v)
{
    ust_real t = v->t;
    size_t i;
    ivl_sort(v->buf, v->n);
    for (i = 0; i < v->n && v->buf[i].lo < t; i++) {
        if (v->buf[i].hi > t) {
            t = v->buf[i].hi;
        }
    }
    return t;
}

#define NEST_PASSES_MAX 10000u

/* One pass of the pitch: the advances t' at which copy k (k t' along x) comes closer
 * than r to p, for k = 1 (kall false) or every k with a chance of meeting above v->t. */
static void pitch_pass(const ust_vec2 *p, size_t n, ust_real r, bool kall, ivset *v)
{
    ust_vec2 q = v2(0, 0), u = v2(1, 0);
    size_t i, j;
    for (i = 0; i < n; i++) {
        ust_vec2 a0 = p[i], a1 = p[(i + 1u) % n];
        ust_real ay0 = usti_min(a0.y, a1.y), ay1 = usti_max(a0.y, a1.y);
        for (j = 0; j < n; j++) {
            ust_vec2 b0 = p[j], b1 = p[(j + 1u) % n];
            ivl iv;
            unsigned k;
            if (usti_max(b0.y, b1.y) + r <= ay0 || usti_min(b0.y, b1.y) - r >= ay1) {
                continue;
            }
            iv = pair_ivl(a0, a1, b0, b1, q, u, r);
            if (!(iv.hi > v->t)) {
                continue;
            }
            ivset_add(v, iv.lo, iv.hi);
            for (k = 2; kall && (ust_real)k * v->t < iv.hi; k++) {
                ivset_add(v, iv.lo / (ust_real)k, iv.hi / (ust_real)k);
            }
        }
    }
}

/* Smallest t >= r such that p (n vertices) moved by k t along x clears p by r for every
 * k >= 1: first for k = 1, then with the multiples. Returns a negative value if it did
 * not settle. */
static ust_real pitch_of(const ust_vec2 *p, size_t n, ust_real r, ivl *buf, size_t cap)
{
    ivset v;
    unsigned pass, stage;
    v.buf = buf;
    v.cap = cap;
    v.t = r; /* no advance below the bridge can clear */
    for (stage = 0; stage < 2u; stage++) {
        for (pass = 0; pass < NEST_PASSES_MAX; pass++) {
            ust_real t;
            v.n = 0;
            v.limit = UST_REAL_MAX;
            pitch_pass(p, n, r, stage == 1u, &v);
            t = ivset_sweep(&v);
            if (t == v.t && t < v.limit) {
                break;
            }
            v.t = t;
        }
        if (pass == NEST_PASSES_MAX) {
            return -1;
        }
    }
    return v.t;
}

/* Smallest dy >= dy0 such that b (nb vertices) moved by (s + k pitch, dy) clears a by r
 * for every integer k. Returns -UST_REAL_MAX if it did not settle. */
static ust_real offset_of(const ust_vec2 *a, size_t na, const ust_vec2 *b, size_t nb,
                          ust_real pitch, ust_real s, ust_real dy0, ust_real r, ivl *buf,
                          size_t cap)
{
    box2 ba = box_of(a, na), bb = box_of(b, nb);
    ust_vec2 u = v2(0, 1);
    ivset v;
    long k0, k1;
    unsigned pass;
    v.buf = buf;
    v.cap = cap;
    v.t = dy0;
    /* The copies of b whose x-range comes within r of a's. */
    k0 = (long)usti_floor((ba.x0 - r - bb.x1 - s) / pitch);
    k1 = (long)usti_floor((ba.x1 + r - bb.x0 - s) / pitch) + 1;
    if (k1 - k0 > (long)NEST_ROW_COPIES_MAX) {
        return -UST_REAL_MAX; /* a sliver across the feed: not a two-row candidate */
    }
    for (pass = 0; pass < NEST_PASSES_MAX; pass++) {
        ust_real t;
        long k;
        v.n = 0;
        v.limit = UST_REAL_MAX;
        for (k = k0; k <= k1; k++) {
            ust_real dx = s + (ust_real)k * pitch;
            ust_vec2 q = v2(dx, 0);
            size_t i, j;
            for (i = 0; i < na; i++) {
                ust_vec2 a0 = a[i], a1 = a[(i + 1u) % na];
                ust_real ax0 = usti_min(a0.x, a1.x), ax1 = usti_max(a0.x, a1.x);
                for (j = 0; j < nb; j++) {
                    ust_vec2 b0 = b[j], b1 = b[(j + 1u) % nb];
                    ivl iv;
                    if (usti_max(b0.x, b1.x) + dx + r <= ax0 ||
                        usti_min(b0.x, b1.x) + dx - r >= ax1) {
                        continue;
                    }
                    iv = pair_ivl(a0, a1, b0, b1, q, u, r);
                    ivset_add(&v, iv.lo, iv.hi);
                }
            }
        }
        t = ivset_sweep(&v);
        if (t == v.t && t < v.limit) {
            return t;
        }
        v.t = t;
    }
    return -UST_REAL_MAX;
}

/* ---- Layouts ---------------------------------------------------------------------------- */

typedef struct nest_ctx {
    const ust_vec2 *src;
    size_t n;
    ust_real area, r;
    ust_vec2 *ra, *rb; /* rotated copies, n each */
    ivl *iv;           /* interval buffer, NEST_IVLS entries */
} nest_ctx;

/* One-row layout of src at angle deg: fills s (rows = 0 if it failed). */
static void eval_one(const nest_ctx *c, ust_real deg, ust_strip *s)
{
    box2 b;
    ust_real p;
    memset(s, 0, sizeof *s);
    rotate_all(c->src, c->n, deg, c->ra);
    b = box_of(c->ra, c->n);
    p = pitch_of(c->ra, c->n, c->r, c->iv, NEST_IVLS);
    if (!(p > 0)) {
        return;
    }
    s->rows = 1;
    s->angle_deg = deg;
    s->pitch_mm = p;
    s->width_mm = b.y1 - b.y0 + 2 * c->r;
    s->utilisation = c->area / (p * s->width_mm);
    s->shift_x = -b.x0;
    s->shift_y = c->r - b.y0;
    s->bridge = c->r;
}

/* Two-row layout at angle deg, pitch p, second-row shift sx (rows = 0 if it failed). */
static void eval_two(const nest_ctx *c, ust_real deg, ust_real p, ust_real sx, ust_strip *s)
{
    box2 a;
    ust_real dy, top;
    memset(s, 0, sizeof *s);
    rotate_all(c->src, c->n, deg, c->ra);
    rotate_all(c->src, c->n, deg + 180, c->rb);
    a = box_of(c->ra, c->n);
    dy = offset_of(c->ra, c->n, c->rb, c->n, p, sx, a.y0 + a.y1, c->r, c->iv, NEST_IVLS);
    if (dy == -UST_REAL_MAX) {
        return;
    }
    top = usti_max(a.y1, dy - a.y0); /* b's top: its y-range is [-a.y1, -a.y0] + dy */
    s->rows = 2;
    s->angle_deg = deg;
    s->pitch_mm = p;
    s->width_mm = top - a.y0 + 2 * c->r;
    s->utilisation = 2 * c->area / (p * s->width_mm);
    s->offset_x = sx;
    s->offset_y = dy;
    s->shift_x = -usti_min(a.x0, sx - a.x1);
    s->shift_y = c->r - a.y0;
    s->bridge = c->r;
}

/* Best one-row angle on the search outline: coarse grid, then two refinements. */
static ust_real search_one(const nest_ctx *c, ust_real step)
{
    ust_strip s;
    ust_real best_deg = 0, best_u = -1, lo = 0, st = step;
    unsigned level, count = (unsigned)(UST_R(180.0) / step + UST_R(0.5)), i;
    for (level = 0; level < 3u; level++) {
        unsigned steps = level == 0 ? count : 9u;
        for (i = 0; i < steps; i++) {
            ust_real d = norm_angle(lo + (ust_real)i * st);
            eval_one(c, d, &s);
            if (s.rows == 1 && s.utilisation > best_u) {
                best_u = s.utilisation;
                best_deg = d;
            }
        }
        st /= 4;
        lo = best_deg - 4 * st;
    }
    return best_deg;
}

static void search_two(const nest_ctx *c, ust_real step, unsigned shifts, ust_real *deg,
                       ust_real *frac)
{
    ust_strip s1, s2;
    ust_real best_u = -1, lo = 0, st = step, flo = 0, fst = UST_R(1.0) / (ust_real)shifts;
    unsigned level, count = (unsigned)(UST_R(180.0) / step + UST_R(0.5)), i, q;
    *deg = 0;
    *frac = 0;
    for (level = 0; level < 2u; level++) {
        unsigned steps = level == 0 ? count : 9u, nf = level == 0 ? shifts : 9u;
        for (i = 0; i < steps; i++) {
            ust_real d = norm_angle(lo + (ust_real)i * st);
            eval_one(c, d, &s1);
            if (s1.rows != 1) {
                continue;
            }
            for (q = 0; q < nf; q++) {
                ust_real f = flo + (ust_real)q * fst;
                f -= usti_floor(f);
                eval_two(c, d, s1.pitch_mm, f * s1.pitch_mm, &s2);
                if (s2.rows == 2 && s2.utilisation > best_u) {
                    best_u = s2.utilisation;
                    *deg = d;
                    *frac = f;
                }
            }
        }
        st /= 4;
        lo = *deg - 4 * st;
        fst /= 4;
        flo = *frac - 4 * fst;
    }
}

ust_status ust_nest(const ust_vec2 *outline, size_t n, ust_real part_area,
                    const ust_nest_opts *o, ust_nest_result *r, ust_arena *scratch,
                    ust_diag *diag)
{
    ust_nest_opts def;
    ust_arena_mark m;
    ust_status st = check_points(outline, n);
    ust_nest_result res;
    nest_ctx full, srch;
    ust_vec2 *simp, *fsimp;
    ust_real stol;
    uint8_t *keep;
    size_t *stack, ns;
    ust_real parea, deg, frac;
    UST_ASSERT(r != NULL && scratch != NULL);
    if (o == NULL) {
        ust_nest_opts_default(&def);
        o = &def;
    }
    if (st != UST_OK) {
        return ust_diag_set(diag, st, "nest: the outline needs 3 to %u finite points (has %lu)",
                            (unsigned)UST_NEST_POINTS_MAX, (unsigned long)n);
    }
    if (!usti_isfinite(part_area) || !(o->bridge > 0) || !usti_isfinite(o->bridge) ||
        !(o->angle_step_deg > 0 && o->angle_step_deg <= 90) || o->shifts == 0) {
        return ust_diag_set(diag, UST_EINVAL, "nest: bridge must be positive and finite, "
                                              "the angle step in (0, 90], shifts > 0");
    }
    parea = usti_fabs(usti_poly_area(outline, n));
    if (!(parea > 0)) {
        return ust_diag_set(diag, UST_EDEGEN, "nest: the outline encloses no area");
    }
    if (part_area <= 0) {
        part_area = parea;
    }
    memset(&res, 0, sizeof res);
    st = ust_min_rect_compute(outline, n, part_area, &res.min_rect, scratch);
    if (st != UST_OK) {
        return ust_diag_set(diag, st, "nest: minimum rectangle: %s", ust_status_str(st));
    }
    m = ust_arena_save(scratch);
    full.src = outline;
    full.n = n;
    full.area = part_area;
    full.r = o->bridge;
    full.ra = UST_NEW(scratch, ust_vec2, n);
    full.rb = UST_NEW(scratch, ust_vec2, n);
    full.iv = UST_NEW(scratch, ivl, NEST_IVLS);
    simp = UST_NEW(scratch, ust_vec2, n);
    fsimp = UST_NEW(scratch, ust_vec2, n);
    keep = (uint8_t *)ust_arena_alloc(scratch, n);
    stack = UST_NEW(scratch, size_t, 2u * n);
    if (full.ra == NULL || full.rb == NULL || full.iv == NULL || simp == NULL || fsimp == NULL || keep == NULL || stack == NULL) {
        ust_arena_restore(scratch, m);
        return ust_diag_set(diag, UST_ENOMEM, "nest: scratch too small for %lu points "
                                              "(needs %lu bytes)", (unsigned long)n,
                            (unsigned long)ust_nest_scratch_size(n));
    }
    {
        /* The final pitch and offsets: on the outline itself, or for a long one on its
         * simplification within tol with the bridge widened by 2 tol (every point of the
         * outline is within tol of the simplified one, so the real clearance is at least
         * the bridge asked for). */
        ust_real tol;
        size_t nf = simplify_to(outline, n, UST_NEST_FINAL_POINTS, keep, stack, fsimp, &tol);
        full.src = fsimp;
        full.n = nf;
        full.r = o->bridge + 2 * tol;
    }
    ns = simplify_to(outline, n, UST_NEST_SEARCH_POINTS, keep, stack, simp, &stol);
    srch = full;
    srch.src = simp;
    srch.n = ns;
    srch.r = o->bridge;

    deg = search_one(&srch, o->angle_step_deg);
    eval_one(&full, deg, &res.one_row);
    if (res.one_row.rows != 1) {
        ust_arena_restore(scratch, m);
        return ust_diag_set(diag, UST_ENOCONV, "nest: the strip pitch did not settle");
    }
    res.best = res.one_row;
    if (o->two_rows) {
        ust_strip s1;
        search_two(&srch, o->angle_step_deg, o->shifts, &deg, &frac);
        eval_one(&full, deg, &s1);
        if (s1.rows == 1) {
            eval_two(&full, deg, s1.pitch_mm, frac * s1.pitch_mm, &res.two_rows);
        }
        if (res.two_rows.rows == 2 && res.two_rows.utilisation > res.one_row.utilisation) {
            res.best = res.two_rows;
        }
    }
    /* The bridge asked for (the layouts keep at least that on the outline). */
    res.one_row.bridge = o->bridge;
    res.two_rows.bridge = res.two_rows.rows == 2 ? o->bridge : 0;
    res.best.bridge = o->bridge;
    ust_arena_restore(scratch, m);
    *r = res;
    return UST_OK;
}

ust_vec2 ust_strip_place(const ust_strip *s, ust_vec2 p, int row, int k)
{
    ust_real a = deg2rad(s->angle_deg + (row != 0 ? 180 : 0));
    ust_real c = usti_cos(a), sn = usti_sin(a);
    ust_vec2 q;
    q.x = c * p.x - sn * p.y + s->shift_x + (ust_real)k * s->pitch_mm +
          (row != 0 ? s->offset_x : 0);
    q.y = sn * p.x + c * p.y + s->shift_y + (row != 0 ? s->offset_y : 0);
    return q;
}
