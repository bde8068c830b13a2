/* Blank development framework: welds, methods, results, export (the punch frame and the
 * p99 every method uses are develop_base.c's, the robust method's start points
 * develop_start.c's).
 * SPDX-License-Identifier: MIT
 *
 * References: thesis ch. 3 (the constant area transformation, the start at V_max, 3.4),
 * 4 (Table 1: 3D area, 2D area, difference, time) and 5 (several peaks and plateaus, 5.1).
 * Complexity: every pass below (validation, weld detection, start points, outline, areas,
 * the 99th percentile by a four-pass radix select) is O(m n) time; the temporaries are
 * O(m n) bytes of scratch (at most 8 per vertex here, the methods' own bounds on top).
 */
#include "develop_internal.h"

/* ---- Names, defaults --------------------------------------------------------------------- */

ust_develop_opts ust_develop_opts_default(void)
{
    ust_develop_opts o;
    memset(&o, 0, sizeof o);
    o.method = UST_DEVELOP_ROBUST;
    o.epsilon = UST_R(0.3);
    o.direction = usti_v3(0, 0, 1);
    o.plateau_tol = UST_R(1e-6);
    o.sweeps = 12;
    o.peak_tol = UST_R(0.05);
    return o;
}

const char *ust_develop_case_name(ust_develop_case c)
{
    static const char *const names[UST_CASE_COUNT] = {
        "start", "seed", "plateau", "three", "common_normal", "four", "five_a",
        "five_b", "six",   "seven", "front",   "weld",  "unmapped"};
    return (unsigned)c < UST_CASE_COUNT ? names[c] : "?";
}

const char *ust_develop_method_name(ust_develop_method m)
{
    return m == UST_DEVELOP_ROBUST ? "robust" : m == UST_DEVELOP_THESIS ? "thesis" : "?";
}

/* ---- Sizes ---------------------------------------------------------------------------- */

static size_t outline_cap(uint32_t m, uint32_t n)
{
    return 2 * ((size_t)m + n) + 4;
}

size_t ust_develop_out_size(uint32_t m, uint32_t n)
{
    size_t N;
    if (m < 2 || n < 2 || m > UST_GRID_MAX || n > UST_GRID_MAX) {
        return 0;
    }
    N = (size_t)m * n;
    return ust_arena_cost(N * sizeof(ust_vec2)) +
           ust_arena_cost(outline_cap(m, n) * sizeof(ust_vec2)) +
           ust_arena_cost(UST_DEVELOP_STARTS_MAX * sizeof(size_t));
}

/* The framework's own temporaries after a method ran: the placement's plateau marks (kept
 * from the robust method), the part area of every triangle, the per-triangle errors
 * (float) and the radix-select histogram. */
static size_t stats_scratch(uint32_t m, uint32_t n)
{
    size_t T = 2 * (size_t)(m - 1) * (n - 1), N = (size_t)m * n;
    return ust_arena_cost(N) + ust_arena_cost(T * sizeof(ust_real)) +
           ust_arena_cost(T * sizeof(float)) + ust_arena_cost(256 * sizeof(uint32_t));
}

size_t ust_develop_scratch_size(uint32_t m, uint32_t n)
{
    size_t N, rot, th, ro, s;
    if (m < 2 || n < 2 || m > UST_GRID_MAX || n > UST_GRID_MAX) {
        return 0;
    }
    N = (size_t)m * n;
    rot = 2 * ust_arena_cost(N * sizeof(ust_vec3)); /* the grid in the punch frame */
    th = rot + usti_develop_thesis_scratch_size(m, n);
    ro = ust_arena_cost(N) + usti_develop_robust_scratch_size(m, n); /* with the plateau */
    if (ust_arena_cost(N) + usti_develop_repair_scratch_size(m, n) > ro) {
        ro = ust_arena_cost(N) + usti_develop_repair_scratch_size(m, n);
    }
    s = th > ro ? th : ro;
    if (stats_scratch(m, n) > s) {
        s = stats_scratch(m, n);
    }
    return s;
}

/* ---- Welds -------------------------------------------------------------------------- */

/* Collapsed rows and columns and coincident opposite sides, as UST_GRID_* bits: the grid's
 * own detection (ust_grid_detect_flags, the one weld mechanism) at the development's
 * tolerance, except that a side that is one point is not a seam partner of a collapsed
 * opposite side. */
static uint32_t detect_welds(const ust_grid *g, ust_real tol)
{
    uint32_t f = ust_grid_detect_flags(g, tol);
    uint32_t u = UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_U1;
    uint32_t v = UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1;
    if ((f & u) == u) {
        f &= ~(uint32_t)UST_GRID_SEAM_U;
    }
    if ((f & v) == v) {
        f &= ~(uint32_t)UST_GRID_SEAM_V;
    }
    return f;
}

/* A revolved part whose grid has two distinct vertices round its seam (3 wide): each ring
 * is two opposite points, so the grid is a cross-section through the axis covered twice,
 * not an approximation of the part, and its disc cannot be laid flat (the two sectors
 * round the pole would lie on the same side of their common edges). */
static ust_status narrow_seam(uint32_t m, uint32_t n, ust_diag *diag)
{
    return ust_diag_set(diag, UST_EDEGEN, "develop: a %ux%u grid has only two distinct points "
                                          "round its closed seam; a revolved part needs at "
                                          "least 4 grid lines round it", (unsigned)m,
                        (unsigned)n);
}

/* Which of the flags are welded (the disc rule of ust_develop); UST_EDEGEN for a closed
 * surface or a seam too narrow (narrow_seam). */
static ust_status choose_welds(uint32_t f, uint32_t m, uint32_t n, uint32_t *w, ust_diag *diag)
{
    uint32_t poles_u = f & (UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_U1);
    uint32_t poles_v = f & (UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1);
    uint32_t r = poles_u | poles_v;
    if ((f & UST_GRID_SEAM_U) != 0 && (f & UST_GRID_SEAM_V) != 0) {
        return ust_diag_set(diag, UST_EDEGEN, "develop: closed surface (seams in u and v, a "
                                              "torus) has no boundary to develop");
    }
    if ((f & UST_GRID_SEAM_V) != 0) {
        if (poles_u == (UST_GRID_COLLAPSED_U0 | UST_GRID_COLLAPSED_U1)) {
            return ust_diag_set(diag, UST_EDEGEN, "develop: closed surface (a seam and two "
                                                  "poles) has no boundary to develop");
        }
        if (poles_u != 0) {
            if (n <= 3) {
                return narrow_seam(m, n, diag);
            }
            r |= UST_GRID_SEAM_V;
        }
    }
    if ((f & UST_GRID_SEAM_U) != 0) {
        if (poles_v == (UST_GRID_COLLAPSED_V0 | UST_GRID_COLLAPSED_V1)) {
            return ust_diag_set(diag, UST_EDEGEN, "develop: closed surface (a seam and two "
                                                  "poles) has no boundary to develop");
        }
        if (poles_v != 0) {
            if (m <= 3) {
                return narrow_seam(m, n, diag);
            }
            r |= UST_GRID_SEAM_U;
        }
    }
    *w = r;
    return UST_OK;
}

/* ---- Outline -------------------------------------------------------------------------- */

static void push_outline(ust_vec2 *out, size_t *cnt, size_t *last, size_t r, const ust_vec2 *pos)
{
    if (*last == r) {
        return;
    }
    out[(*cnt)++] = pos[r];
    *last = r;
}

/* The boundary loop (see ust_develop), counter-clockwise in the parameter plane. */
static size_t outline(const ust_grid *g, uint32_t w, const ust_vec2 *pos, ust_vec2 *out,
                      size_t *first_rep)
{
    uint32_t m = g->m, n = g->n, i, j;
    size_t cnt = 0, last = (size_t)-1, first = (size_t)-1;
#define PUSH(ii, jj)                                                                       \
    do {                                                                                   \
        size_t r_ = usti_dev_rep(w, m, n, (ii), (jj));                                     \
        if (first == (size_t)-1) {                                                         \
            first = r_;                                                                    \
        }                                                                                  \
        push_outline(out, &cnt, &last, r_, pos);                                           \
    } while (0)
    if ((w & UST_GRID_SEAM_V) != 0) {
        /* a tube closed in v: the boundary is the row that is not a pole */
        uint32_t row = (w & UST_GRID_COLLAPSED_U0) != 0 ? m - 1 : 0;
        for (j = 0; j + 1 < n; j++) {
            PUSH(row, row == 0 ? n - 2 - j : j);
        }
    } else if ((w & UST_GRID_SEAM_U) != 0) {
        uint32_t col = (w & UST_GRID_COLLAPSED_V0) != 0 ? n - 1 : 0;
        for (i = 0; i + 1 < m; i++) {
            PUSH(col == 0 ? i : m - 2 - i, col);
        }
    } else {
        for (i = 0; i < m; i++) {
            PUSH(i, 0);
        }
        for (j = 1; j < n; j++) {
            PUSH(m - 1, j);
        }
        for (i = m - 1; i-- > 0;) {
            PUSH(i, n - 1);
        }
        for (j = n - 1; j-- > 1;) {
            PUSH(0, j);
        }
    }
#undef PUSH
    if (cnt > 1 && last == first) {
        cnt--;
    }
    *first_rep = first;
    return cnt;
}

/* ---- Placement of a robust blank -------------------------------------------------------- */

/* Scales pos to area `want` about the origin, mirrors it when the part is clockwise seen
 * from the punch (sigma < 0), then moves it rigidly onto the projection of the region
 * marked in `reg` (least squares: 2D Procrustes without reflection). */
static void place(const ust_grid *g, const usti_frame *fr, ust_vec2 *pos, ust_real scale,
                  int sigma, const unsigned char *reg)
{
    size_t N = (size_t)g->m * g->n, v;
    ust_real cpx = 0, cpy = 0, cqx = 0, cqy = 0, cnt = 0, sxx = 0, sxy = 0, th, c, s;
    for (v = 0; v < N; v++) {
        pos[v].x *= scale * (ust_real)sigma;
        pos[v].y *= scale;
    }
    for (v = 0; v < N; v++) {
        if (reg[v] != 0) {
            ust_vec2 q = usti_frame_project(fr, g->pos[v]);
            cpx += pos[v].x;
            cpy += pos[v].y;
            cqx += q.x;
            cqy += q.y;
            cnt += 1;
        }
    }
    if (!(cnt > 0)) {
        return;
    }
    cpx /= cnt;
    cpy /= cnt;
    cqx /= cnt;
    cqy /= cnt;
    for (v = 0; v < N; v++) {
        if (reg[v] != 0) {
            ust_vec2 q = usti_frame_project(fr, g->pos[v]);
            ust_real px = pos[v].x - cpx, py = pos[v].y - cpy, qx = q.x - cqx, qy = q.y - cqy;
            sxx += px * qx + py * qy;
            sxy += px * qy - py * qx;
        }
    }
    th = (sxx == 0 && sxy == 0) ? 0 : usti_atan2(sxy, sxx);
    c = usti_cos(th);
    s = usti_sin(th);
    for (v = 0; v < N; v++) {
        ust_real px = pos[v].x - cpx, py = pos[v].y - cpy;
        pos[v].x = cqx + c * px - s * py;
        pos[v].y = cqy + s * px + c * py;
    }
}

/* ---- Development ------------------------------------------------------------------------ */

static ust_status run_thesis(const ust_grid *g, const usti_frame *fr, const ust_develop_opts *o,
                             ust_vec2 *pos, size_t *cc, size_t *starts, size_t *ns,
                             ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mk = ust_arena_save(scratch);
    ust_grid rg = *g;
    ust_status st;
    if (!fr->identity) {
        size_t N = (size_t)g->m * g->n, v;
        ust_vec3 *P = UST_NEW(scratch, ust_vec3, N);
        ust_vec3 *Q = g->nrm != NULL ? UST_NEW(scratch, ust_vec3, N) : NULL;
        if (P == NULL || (g->nrm != NULL && Q == NULL)) {
            ust_arena_restore(scratch, mk);
            return ust_arena_oom(scratch, diag, "develop: punch frame");
        }
        for (v = 0; v < N; v++) {
            ust_vec3 p = g->pos[v];
            P[v] = usti_v3(usti_v3_dot(p, fr->e1), usti_v3_dot(p, fr->e2), usti_v3_dot(p, fr->d));
            if (Q != NULL) {
                p = g->nrm[v];
                Q[v] = usti_v3(usti_v3_dot(p, fr->e1), usti_v3_dot(p, fr->e2),
                               usti_v3_dot(p, fr->d));
            }
        }
        rg.pos = P;
        rg.nrm = Q;
    }
    st = usti_develop_thesis(&rg, o, pos, cc, starts, UST_DEVELOP_STARTS_MAX, ns, scratch, diag);
    ust_arena_restore(scratch, mk);
    return st;
}

/* The argument checks of ust_develop (its contract's UST_EINVAL list, except the punch
 * direction, which usti_develop_frame checks). */
static ust_status check_args(const ust_grid *g, const ust_develop_opts *o, const ust_blank *b,
                             const ust_arena *out, const ust_arena *scratch, ust_diag *diag)
{
    if (g == NULL || o == NULL || b == NULL || out == NULL || scratch == NULL || out == scratch) {
        return ust_diag_set(diag, UST_EINVAL, "develop: NULL argument or out == scratch");
    }
    if (g->m < 2 || g->n < 2 || g->m > UST_GRID_MAX || g->n > UST_GRID_MAX || g->pos == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "develop: grid %ux%u must be 2..%d per side with "
                                              "points", (unsigned)g->m, (unsigned)g->n,
                            UST_GRID_MAX);
    }
    if (o->method != UST_DEVELOP_ROBUST && o->method != UST_DEVELOP_THESIS) {
        return ust_diag_set(diag, UST_EINVAL, "develop: unknown method %d", (int)o->method);
    }
    if (!usti_isfinite(o->epsilon) || o->epsilon < 0 || !usti_isfinite(o->plateau_tol) ||
        o->plateau_tol < 0 || !usti_isfinite(o->peak_tol) || o->peak_tol < 0 || o->sweeps < 0) {
        return ust_diag_set(diag, UST_EINVAL, "develop: epsilon, plateau_tol, peak_tol and "
                                              "sweeps must be finite and not negative");
    }
    return UST_OK;
}

/* The blank's per-triangle figures over the part triangles that are not degenerate
 * (a3t[t] > 0): the blank area (*a2, compensated sum), the flipped triangles (blank area
 * not positive in the orientation sigma), and the largest and 99th-percentile |A2/A3 - 1|.
 * Run after each development (and again after a repair), so it is one function rather
 * than a block behind a goto. Uses scratch for one float per triangle and the p99's
 * histogram; the caller restores it. */
static ust_status triangle_errors(const ust_vec2 *pos, const ust_real *a3t, uint32_t m,
                                  uint32_t n, int sigma, ust_real *a2_out, size_t *nflip_out,
                                  ust_real *emax_out, ust_real *p99_out, ust_arena *scratch,
                                  ust_diag *diag)
{
    size_t T = 2 * (size_t)(m - 1) * (n - 1), nflip = 0, nt = 0;
    uint32_t i, j;
    usti_ksum ka2 = {0, 0};
    ust_real emax = 0, p99 = 0;
    float *err = UST_NEW(scratch, float, T);
    if (err == NULL) {
        return ust_arena_oom(scratch, diag, "develop: statistics");
    }
    for (i = 0; i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            size_t a = (size_t)i * n + j, tv[2][3], ti = 2 * ((size_t)i * (n - 1) + j);
            int t;
            tv[0][0] = a, tv[0][1] = a + n, tv[0][2] = a + n + 1;
            tv[1][0] = a, tv[1][1] = a + n + 1, tv[1][2] = a + 1;
            for (t = 0; t < 2; t++) {
                ust_real A3 = a3t[ti + (size_t)t];
                const ust_vec2 *p0 = &pos[tv[t][0]], *p1 = &pos[tv[t][1]], *p2 = &pos[tv[t][2]];
                ust_real A2 = (ust_real)sigma * UST_R(0.5) *
                              ((p1->x - p0->x) * (p2->y - p0->y) -
                               (p1->y - p0->y) * (p2->x - p0->x));
                ust_real e;
                if (!(A3 > 0)) {
                    continue; /* degenerate on the part: in no figure */
                }
                usti_ksum_add(&ka2, A2);
                nflip += A2 <= 0;
                e = usti_fabs(A2 / A3 - 1);
                emax = usti_max(emax, e);
                err[nt++] = (float)e;
            }
        }
    }
    if (nt > 0) {
        uint32_t *hist = UST_NEW(scratch, uint32_t, 256);
        if (hist == NULL) {
            return ust_arena_oom(scratch, diag, "develop: statistics");
        }
        p99 = usti_develop_p99(err, nt, hist);
    }
    *a2_out = ka2.s;
    *nflip_out = nflip;
    *emax_out = emax;
    *p99_out = p99;
    return UST_OK;
}

/* The blank's outline into outl (counter-clockwise: reversed if the walk ran clockwise),
 * its perimeter and the bounding box of all blank vertices; returns the outline's count. */
static size_t outline_figures(const ust_grid *g, uint32_t welds, const ust_vec2 *pos,
                              ust_vec2 *outl, ust_real *per_out, ust_vec2 *bmin_out,
                              ust_vec2 *bmax_out)
{
    size_t N = (size_t)g->m * g->n, nout, first_rep, v;
    ust_real per = 0;
    ust_vec2 bmin, bmax;
    nout = outline(g, welds, pos, outl, &first_rep);
    if (usti_poly_area(outl, nout) < 0) {
        size_t k;
        for (k = 0; k < nout / 2; k++) {
            ust_vec2 t = outl[k];
            outl[k] = outl[nout - 1 - k];
            outl[nout - 1 - k] = t;
        }
    }
    for (v = 0; v < nout; v++) {
        const ust_vec2 *p = &outl[v], *q = &outl[(v + 1) % nout];
        per += usti_sqrt((q->x - p->x) * (q->x - p->x) + (q->y - p->y) * (q->y - p->y));
    }
    usti_bbox2(pos, N, &bmin, &bmax);
    *per_out = per;
    *bmin_out = bmin;
    *bmax_out = bmax;
    return nout;
}

static ust_status develop_once(const ust_grid *g, const ust_develop_opts *o, ust_blank *b,
                               ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo, ms, mfig;
    usti_frame fr;
    uint32_t m, n, flags, welds = 0, i, j;
    size_t N, T, v, cc[UST_CASE_COUNT], ns = 0, nout, nflip = 0;
    ust_vec2 *pos, *outl;
    size_t *starts;
    ust_real lo[3], hi[3], diagl, a3 = 0, a2 = 0, sproj = 0, mean, tol;
    usti_ksum ka3 = {0, 0};
    ust_real p99 = 0, emax = 0, per = 0;
    ust_vec2 bmin, bmax;
    ust_status st;
    int sigma;
    bool fallback = false, repaired = false;
    ust_develop_method used;
    ust_real *a3t = NULL;
    unsigned char *reg = NULL;
    size_t nplat = 0;
    st = check_args(g, o, b, out, scratch, diag);
    if (st != UST_OK) {
        return st;
    }
    m = g->m;
    n = g->n;
    st = usti_develop_frame(o->direction, &fr, diag);
    if (st != UST_OK) {
        return st;
    }
    N = (size_t)m * n;
    T = 2 * (size_t)(m - 1) * (n - 1);
    /* ---- input checks: finite, not all one point, some area */
    lo[0] = lo[1] = lo[2] = UST_REAL_MAX;
    hi[0] = hi[1] = hi[2] = -UST_REAL_MAX;
    for (v = 0; v < N; v++) {
        ust_vec3 p = g->pos[v];
        if (!usti_isfinite(p.x) || !usti_isfinite(p.y) || !usti_isfinite(p.z)) {
            return ust_diag_set(diag, UST_ERANGE, "develop: grid point (%u, %u) is not finite",
                                (unsigned)(v / n), (unsigned)(v % n));
        }
        lo[0] = usti_min(lo[0], p.x), hi[0] = usti_max(hi[0], p.x);
        lo[1] = usti_min(lo[1], p.y), hi[1] = usti_max(hi[1], p.y);
        lo[2] = usti_min(lo[2], p.z), hi[2] = usti_max(hi[2], p.z);
    }
    diagl = usti_v3_len(usti_v3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
    if (!(diagl > 0) || !usti_isfinite(diagl)) {
        return ust_diag_set(diag, UST_EDEGEN, "develop: all %zu grid points coincide", N);
    }
    /* part area, the degenerate threshold, the orientation seen from the punch */
    for (i = 0; i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            size_t a = (size_t)i * n + j;
            ust_vec3 P = g->pos[a];
            ust_vec3 u = usti_v3_sub(g->pos[a + n], P), w = usti_v3_sub(g->pos[a + n + 1], P);
            ust_vec3 x = usti_v3_sub(g->pos[a + 1], P);
            usti_ksum_add(&ka3, UST_R(0.5) * (usti_v3_len(usti_v3_cross(u, w)) +
                                         usti_v3_len(usti_v3_cross(w, x))));
            sproj += usti_v3_dot(usti_v3_add(usti_v3_cross(u, w), usti_v3_cross(w, x)), fr.d);
        }
    }
    a3 = ka3.s;
    mean = a3 / (ust_real)T;
    if (!(mean > 0) || !usti_isfinite(a3)) {
        return ust_diag_set(diag, UST_EDEGEN, "develop: the grid has no area (every triangle "
                                              "is degenerate)");
    }
    flags = g->flags != 0 ? g->flags : detect_welds(g, diagl * UST_DEVELOP_WELD_REL);
    st = choose_welds(flags, m, n, &welds, diag);
    if (st != UST_OK) {
        return st;
    }
    tol = mean * UST_DEVELOP_DEGEN_REL;
    sigma = sproj < 0 ? -1 : 1;
    fr.sigma = sigma;
    /* ---- outputs */
    mo = ust_arena_save(out);
    ms = ust_arena_save(scratch);
    pos = UST_NEW(out, ust_vec2, N);
    outl = UST_NEW(out, ust_vec2, outline_cap(m, n));
    starts = UST_NEW(out, size_t, UST_DEVELOP_STARTS_MAX);
    if (pos == NULL || outl == NULL || starts == NULL) {
        st = ust_arena_oom(out, diag, "develop: blank");
        goto fail;
    }
    memset(cc, 0, sizeof cc);
    used = o->method;
    if (o->method == UST_DEVELOP_THESIS) {
        st = run_thesis(g, &fr, o, pos, cc, starts, &ns, scratch, diag);
        if (st == UST_ENOMEM) {
            goto fail;
        }
        if (st != UST_OK || cc[UST_CASE_UNMAPPED] > 0) {
            fallback = true;
            used = UST_DEVELOP_ROBUST;
            memset(cc, 0, sizeof cc);
            ns = 0;
        }
    }
    if (used == UST_DEVELOP_ROBUST) {
        ust_diag_clear(diag);
        reg = UST_NEW(scratch, unsigned char, N); /* the placement's region, from the method */
        if (reg == NULL) {
            st = ust_arena_oom(scratch, diag, "develop: placement");
            goto fail;
        }
        st = usti_develop_robust(g, welds, &fr, o, pos, cc, starts, UST_DEVELOP_STARTS_MAX, &ns,
                                 reg, &nplat, scratch, diag);
        if (st != UST_OK) {
            goto fail;
        }
    }
    /* ---- figures (again after a repair by the fold-free method) */
    mfig = ust_arena_save(scratch);
figures:
    for (v = 0; v < N; v++) {
        if (!usti_isfinite(pos[v].x) || !usti_isfinite(pos[v].y)) {
            st = ust_diag_set(diag, UST_ERANGE, "develop: the %s method diverged at vertex "
                                                "(%u, %u)", ust_develop_method_name(used),
                              (unsigned)(v / n), (unsigned)(v % n));
            goto fail;
        }
    }
    /* ---- figures: the part area of every triangle once (kept for the errors) */
    a3t = UST_NEW(scratch, ust_real, T);
    if (a3t == NULL) {
        st = ust_arena_oom(scratch, diag, "develop: statistics");
        goto fail;
    }
    ka3.s = ka3.c = 0;
    for (i = 0; i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            size_t a = (size_t)i * n + j, t = 2 * ((size_t)i * (n - 1) + j);
            ust_vec3 P = g->pos[a];
            ust_vec3 u = usti_v3_sub(g->pos[a + n], P), w = usti_v3_sub(g->pos[a + n + 1], P);
            ust_vec3 x = usti_v3_sub(g->pos[a + 1], P);
            ust_real t0 = UST_R(0.5) * usti_v3_len(usti_v3_cross(u, w));
            ust_real t1 = UST_R(0.5) * usti_v3_len(usti_v3_cross(w, x));
            a3t[t] = t0 > tol ? t0 : -1;
            a3t[t + 1] = t1 > tol ? t1 : -1;
            if (t0 > tol) {
                usti_ksum_add(&ka3, t0);
            }
            if (t1 > tol) {
                usti_ksum_add(&ka3, t1);
            }
        }
    }
    a3 = ka3.s;
    if (used == UST_DEVELOP_ROBUST) {
        /* exact total area, mirror, placement under the punch face (the first start's
         * plateau, or the start and its edge neighbours) */
        usti_ksum k2 = {0, 0};
        for (i = 0; i + 1 < m; i++) {
            for (j = 0; j + 1 < n; j++) {
                size_t a = (size_t)i * n + j, t = 2 * ((size_t)i * (n - 1) + j);
                const ust_vec2 *pa = &pos[a], *pb = &pos[a + n], *pc = &pos[a + n + 1];
                const ust_vec2 *pd = &pos[a + 1];
                if (a3t[t] > 0) {
                    usti_ksum_add(&k2, UST_R(0.5) * ((pb->x - pa->x) * (pc->y - pa->y) -
                                                (pb->y - pa->y) * (pc->x - pa->x)));
                }
                if (a3t[t + 1] > 0) {
                    usti_ksum_add(&k2, UST_R(0.5) * ((pc->x - pa->x) * (pd->y - pa->y) -
                                                (pc->y - pa->y) * (pd->x - pa->x)));
                }
            }
        }
        if (nplat < 3) {
            usti_develop_grow_region(welds, m, n, starts[0], reg);
        }
        place(g, &fr, pos, k2.s > 0 ? usti_sqrt(a3 / k2.s) : 1, sigma, reg);
    }
    st = triangle_errors(pos, a3t, m, n, sigma, &a2, &nflip, &emax, &p99, scratch, diag);
    if (st != UST_OK) {
        goto fail;
    }
    if (used == UST_DEVELOP_ROBUST && !repaired &&
        (nflip > 0 || p99 > USTI_DEVELOP_GUARD_P99)) {
        /* never a folded blank: src/develop_mesh.c develops the grid again */
        ust_arena_restore(scratch, mfig);
        st = usti_develop_repair(g, welds, pos, sigma, nflip, p99, &repaired, scratch, diag);
        if (st != UST_OK) {
            goto fail;
        }
        if (repaired) {
            goto figures;
        }
    }
    nout = outline_figures(g, welds, pos, outl, &per, &bmin, &bmax);
    ust_arena_restore(scratch, ms);
    /* ---- commit */
    memset(b, 0, sizeof *b);
    b->m = m;
    b->n = n;
    b->pos = pos;
    b->outline = outl;
    b->outline_count = nout;
    b->starts = starts;
    b->start_count = ns;
    b->area_3d = a3;
    b->area_2d = a2;
    b->area_diff_pct = 100 * (a2 - a3) / a3;
    b->perimeter = per;
    b->bbox_min = bmin;
    b->bbox_max = bmax;
    {
        ust_real ba = (bmax.x - bmin.x) * (bmax.y - bmin.y);
        b->utilisation = ba > 0 ? a2 / ba : 0;
    }
    b->tri_err_p99 = p99;
    b->tri_err_max = emax;
    b->flipped_triangles = nflip;
    memcpy(b->case_count, cc, sizeof cc);
    b->method = used;
    b->fallback = fallback;
    b->repaired = repaired;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return st;
}

ust_status ust_develop(const ust_grid *g, const ust_develop_opts *o, ust_blank *b,
                       ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    return develop_once(g, o, b, out, scratch, diag);
}
