/* Tessellation of one trimmed face: arc-length map, loop refinement, interior rows,
 * constrained Delaunay triangulation (tess_cdt.c), chordal refinement, output mesh.
 * SPDX-License-Identifier: MIT
 *
 * See ust_tess.h for the method. Memory: the map's table (UST_TESS_SAMPLES_MAX^2 reals)
 * and the loops in scratch; the triangulation's arrays in scratch (usti_cdt_size, about
 * 28 bytes per triangle plus 12 per vertex), the vertices' (u, v) and 3D positions (40
 * bytes per vertex); the mesh in out, exactly sized.
 */
#include "tess_internal.h"
#include "tess_cdt.h"

#define NONE USTI_CDT_NONE
/* Deepest subdivision of one loop segment (2^20 pieces). */
#define LOOP_DEPTH 20
/* Passes of the chordal refinement. */
#define REFINE_PASSES 10
/* Passes that also insert circumcentres of badly shaped triangles. */
#define QUALITY_PASSES 6
/* Interior points keep this many spacings away from the loops. */
#define MARGIN UST_R(0.55)

void ust_tess_opts_default(ust_tess_opts *o)
{
    o->tolerance = (ust_real)UST_TESS_TOL_DEFAULT;
    o->edge = UST_R(0.0);
    o->angle_deg = (ust_real)UST_TESS_ANGLE_DEFAULT;
    o->weld = UST_R(0.0);
}

static void opts_get(const ust_tess_opts *o, ust_tess_opts *r)
{
    if (o == NULL) {
        ust_tess_opts_default(r);
        return;
    }
    *r = *o;
    if (!(r->tolerance > 0) || !usti_isfinite(r->tolerance)) {
        r->tolerance = (ust_real)UST_TESS_TOL_DEFAULT;
    }
    if (!(r->edge > 0) || !usti_isfinite(r->edge)) {
        r->edge = UST_R(0.0);
    }
    if (!(r->angle_deg > 0) || !usti_isfinite(r->angle_deg)) {
        r->angle_deg = UST_R(0.0);
    }
    if (!(r->weld > 0) || !usti_isfinite(r->weld)) {
        r->weld = r->tolerance;
    }
}

static ust_real clampr(ust_real x, ust_real lo, ust_real hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

ust_status usti_tess_point(const ust_face *f, ust_vec2 uv, ust_vec3 *p)
{
    const ust_nurbs_surface *s = &f->surface;
    return ust_nurbs_point(s, clampr(uv.x, s->u0, s->u1), clampr(uv.y, s->v0, s->v1), p);
}

/* ---- The arc-length map ------------------------------------------------------------- */

size_t usti_tess_map_size(void)
{
    size_t k = UST_TESS_SAMPLES_MAX;
    /* the tables, and the samples' curvatures and areas while it is built */
    return 3 * ust_arena_cost(k * sizeof(ust_real)) + 3 * ust_arena_cost(k * k * sizeof(ust_real));
}

/* Sample parameters of [lo, hi]: every distinct knot inside, each span cut evenly, at most
 * UST_TESS_SAMPLES_MAX in all. */
static uint32_t sample_params(const ust_real *knots, int degree, int count, ust_real lo,
                              ust_real hi, ust_real *out)
{
    const uint32_t kmax = UST_TESS_SAMPLES_MAX;
    uint32_t spans = 1, per, n = 0, i;
    int j;
    ust_real prev = lo;
    for (j = degree + 1; j < count; j++) {
        if (knots[j] > prev && knots[j] < hi) {
            spans++;
            prev = knots[j];
        }
    }
    if (spans > kmax - 1) {
        for (i = 0; i < kmax; i++) {
            out[i] = i + 1 == kmax ? hi : lo + (hi - lo) * ((ust_real)i / (ust_real)(kmax - 1));
        }
        return kmax;
    }
    per = (kmax - 1) / spans;
    if (per > 16) {
        per = 16;
    }
    if (per < 1) {
        per = 1;
    }
    prev = lo;
    for (j = degree + 1; j <= count; j++) {
        ust_real b = j < count ? knots[j] : hi;
        if (j == count || (b > prev && b < hi)) {
            if (j == count) {
                b = hi;
            }
            for (i = 0; i < per; i++) {
                out[n++] = prev + (b - prev) * ((ust_real)i / (ust_real)per);
            }
            prev = b;
        }
    }
    out[n++] = hi;
    return n;
}

static ust_status face_check(const ust_face *f, ust_diag *diag)
{
    uint32_t k, i;
    ust_status s;
    if (f == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "tessellate: no face");
    }
    if (f->status != UST_OK) {
        return ust_diag_set(diag, UST_EINVAL, "tessellate: face %u is unusable: %s",
                            (unsigned)f->id, f->reason);
    }
    s = ust_nurbs_validate(&f->surface, diag);
    if (s != UST_OK) {
        return s;
    }
    if (f->loop_count == 0 || f->loops == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "tessellate: face %u has no loop",
                            (unsigned)f->id);
    }
    for (k = 0; k < f->loop_count; k++) {
        const ust_face_loop *l = &f->loops[k];
        if (l->count < 3 || l->uv == NULL) {
            return ust_diag_set(diag, UST_EINVAL,
                                "tessellate: face %u loop %u has %u points (3 or more needed)",
                                (unsigned)f->id, (unsigned)k, (unsigned)l->count);
        }
        if (l->count > UST_TESS_POINTS_MAX) {
            return ust_diag_set(diag, UST_ELIMIT, "tessellate: face %u loop %u: %u points",
                                (unsigned)f->id, (unsigned)k, (unsigned)l->count);
        }
        for (i = 0; i < l->count; i++) {
            if (!usti_isfinite(l->uv[i].x) || !usti_isfinite(l->uv[i].y)) {
                return ust_diag_set(diag, UST_EINVAL,
                                    "tessellate: face %u loop %u point %u is not finite",
                                    (unsigned)f->id, (unsigned)k, (unsigned)i);
            }
        }
    }
    return UST_OK;
}

/* The spacing the chordal tolerance and the angle bound ask for at curvature k > 0 (before
 * the map's margin of 0.8). */
static ust_real spacing_for(const ust_tess_opts *o, ust_real ang, ust_real k)
{
    ust_real h = usti_sqrt(UST_R(8.0) * o->tolerance / k);
    if (ang > 0) {
        h = usti_min(h, ang / k);
    }
    return h;
}

/* The curvature the lattice is spaced for: the smallest k such that at most
 * UST_TESS_CURV_SHARE of the surface's area (samples k[i] with area shares w[i]) is more
 * curved. One spacing from the largest curvature would make the whole face as fine as
 * its sharpest corner (the apex of a cone asks for a thousand times the points its
 * flank needs); the refinement adds the points the more curved rest needs. Bins of a
 * quarter octave below kmax. */
static ust_real area_quantile(const ust_real *k, const ust_real *w, uint32_t n, ust_real kmax)
{
    ust_real bin[64], edge[64], total = 0, acc = 0, lim;
    uint32_t i, b;
    if (!(kmax > 0)) {
        return kmax;
    }
    edge[0] = kmax;
    for (b = 0; b < 64; b++) {
        bin[b] = 0;
        if (b > 0) {
            edge[b] = edge[b - 1] * UST_R(0.84089641525371454); /* 2^(-1/4) */
        }
    }
    for (i = 0; i < n; i++) {
        total += w[i];
        if (k[i] > 0) {
            for (b = 0; b < 63 && k[i] < edge[b + 1]; b++) {
            }
            bin[b] += w[i];
        }
    }
    lim = UST_TESS_CURV_SHARE * total;
    for (b = 0; b < 64; b++) {
        acc += bin[b];
        if (acc > lim) {
            return edge[b]; /* this bin's upper edge: what is above it is within lim */
        }
    }
    return edge[63];
}

/* (u, v) of the map's parameters (a, b), and back: the identity, or the exchange when the
 * map runs its rows along v. */
static ust_vec2 map_ab(const usti_tess_map *mp, ust_vec2 p)
{
    ust_vec2 r;
    if (!mp->swap) {
        return p;
    }
    r.x = p.y;
    r.y = p.x;
    return r;
}

/* Chooses the direction of the map's rows (mp->swap). The map takes the speed across the
 * rows (along y) as one mean per row, so the direction whose speed varies least along the
 * other goes across: on a surface of revolution whose meridian is u (the parallels
 * shrink to the poles at u = 0 and 1), the rows run along v, each as long as its
 * parallel, and the map is isotropic up to the pole, where a row is a point; with the
 * rows along u the map would stretch the parallels near the pole to the equator's
 * length and its triangles would be slivers there. The variation of a direction is the
 * largest ratio max / min of its speed over a sample line of the other (speeds floored
 * at 1e-3 of the largest, as the map does). Ties keep the rows along u. */
static ust_status map_orient(const ust_face *f, usti_tess_map *mp, uint32_t ku, uint32_t kv)
{
    ust_real umin[UST_TESS_SAMPLES_MAX], umax[UST_TESS_SAMPLES_MAX];
    ust_real vmin[UST_TESS_SAMPLES_MAX], vmax[UST_TESS_SAMPLES_MAX];
    ust_real tu = 0, tv = 0, ru = 1, rv = 1;
    uint32_t i, j;
    mp->swap = false;
    for (i = 0; i < ku; i++) {
        umin[i] = UST_REAL_MAX;
        umax[i] = 0;
    }
    for (j = 0; j < kv; j++) {
        vmin[j] = UST_REAL_MAX;
        vmax[j] = 0;
        for (i = 0; i < ku; i++) {
            ust_nurbs_derivs d;
            ust_real lu, lv;
            ust_status st = ust_nurbs_eval(&f->surface, mp->us[i], mp->vs[j], 1, &d);
            if (st != UST_OK) {
                return st;
            }
            lu = usti_v3_len(d.su);
            lv = usti_v3_len(d.sv);
            if (!usti_isfinite(lu) || !usti_isfinite(lv)) {
                return UST_OK; /* reported by the map's own pass */
            }
            /* |S_u| along the v-line i, |S_v| along the u-line j. */
            umin[i] = usti_min(umin[i], lu);
            umax[i] = usti_max(umax[i], lu);
            vmin[j] = usti_min(vmin[j], lv);
            vmax[j] = usti_max(vmax[j], lv);
            tu = usti_max(tu, lu);
            tv = usti_max(tv, lv);
        }
    }
    for (i = 0; i < ku; i++) {
        ru = usti_max(ru, umax[i] / usti_max(umin[i], UST_R(1e-3) * tu));
    }
    for (j = 0; j < kv; j++) {
        rv = usti_max(rv, vmax[j] / usti_max(vmin[j], UST_R(1e-3) * tv));
    }
    /* Rows along u take |S_v| as constant along u (variation rv); rows along v take
     * |S_u| as constant along v (variation ru). A clear margin keeps near ties as they
     * were. */
    mp->swap = tu > 0 && tv > 0 && ru * UST_R(1.5) < rv;
    /* A ruled face (degree 1 in one direction, one span) with the other direction curved
     * and its speed nearly constant along the rulings (no pole): the rows run along the
     * rulings, whatever the speeds say. */
    mp->ruled = false;
    if (tu > 0 && tv > 0) {
        const ust_nurbs_surface *s = &f->surface;
        if (s->degree_v == 1 && s->count_v == 2 && s->degree_u >= 2 &&
            ru <= UST_TESS_RULED_RATIO) {
            mp->swap = true;
            mp->ruled = true;
        } else if (s->degree_u == 1 && s->count_u == 2 && s->degree_v >= 2 &&
                   rv <= UST_TESS_RULED_RATIO) {
            mp->swap = false;
            mp->ruled = true;
        }
    }
    return UST_OK;
}

ust_status usti_tess_map_build(const ust_face *f, const ust_tess_opts *oin, usti_tess_map *mp,
                               ust_arena *a, ust_diag *diag)
{
    const ust_nurbs_surface *s = &f->surface;
    ust_tess_opts o;
    ust_arena_mark mk = ust_arena_save(a);
    uint32_t i, j, ku, kv;
    ust_real sumax = 0, svmax = 0, kmax = 0, h, inf = UST_REAL_MAX, lx = 0, ly;
    ust_real dscale, su_min, sv_min, *ka, *wa, kref, need = 0;
    ust_arena_mark mt;
    ust_vec3 blo, bhi;
    ust_status st = face_check(f, diag);
    if (st != UST_OK) {
        return st;
    }
    opts_get(oin, &o);
    mp->us = UST_NEW(a, ust_real, UST_TESS_SAMPLES_MAX);
    mp->vs = UST_NEW(a, ust_real, UST_TESS_SAMPLES_MAX);
    mp->yt = UST_NEW(a, ust_real, UST_TESS_SAMPLES_MAX);
    mp->xt = UST_NEW(a, ust_real, (size_t)UST_TESS_SAMPLES_MAX * UST_TESS_SAMPLES_MAX);
    if (mp->us == NULL || mp->vs == NULL || mp->yt == NULL || mp->xt == NULL) {
        ust_arena_restore(a, mk);
        return ust_arena_oom(a, diag, "tessellate");
    }
    mt = ust_arena_save(a); /* the samples' curvatures and areas, given back at the end */
    ust_nurbs_ctrl_bbox(s, &blo, &bhi);
    dscale = usti_v3_len(usti_v3_sub(bhi, blo));
    su_min = UST_R(1e-3) * dscale / (s->u1 - s->u0);
    sv_min = UST_R(1e-3) * dscale / (s->v1 - s->v0);
    ka = UST_NEW(a, ust_real, (size_t)UST_TESS_SAMPLES_MAX * UST_TESS_SAMPLES_MAX);
    wa = UST_NEW(a, ust_real, (size_t)UST_TESS_SAMPLES_MAX * UST_TESS_SAMPLES_MAX);
    if (ka == NULL || wa == NULL) {
        ust_arena_restore(a, mk);
        return ust_arena_oom(a, diag, "tessellate");
    }
    ku = sample_params(s->knots_u, s->degree_u, s->count_u, s->u0, s->u1, mp->us);
    kv = sample_params(s->knots_v, s->degree_v, s->count_v, s->v0, s->v1, mp->vs);
    st = map_orient(f, mp, ku, kv);
    if (st != UST_OK) {
        ust_arena_restore(a, mk);
        return ust_diag_set(diag, st, "tessellate: face %u: surface not evaluable",
                            (unsigned)f->id);
    }
    if (mp->swap) {
        ust_real *t = mp->us;
        uint32_t tk = ku;
        mp->us = mp->vs;
        mp->vs = t;
        ku = kv;
        kv = tk;
    }
    mp->ku = ku;
    mp->kv = kv;
    /* Speeds (|S_a| into xt, mean |S_b| into yt) and curvature. */
    for (j = 0; j < kv; j++) {
        ust_real svs = 0;
        for (i = 0; i < ku; i++) {
            ust_nurbs_derivs d;
            ust_real lu, lv, la, lb;
            ust_vec3 n;
            ust_real nl;
            ust_vec2 ab, uv;
            ab.x = mp->us[i];
            ab.y = mp->vs[j];
            uv = map_ab(mp, ab);
            st = ust_nurbs_eval(s, uv.x, uv.y, 2, &d);
            if (st != UST_OK) {
                ust_arena_restore(a, mk);
                return ust_diag_set(diag, st, "tessellate: face %u: surface not evaluable",
                                    (unsigned)f->id);
            }
            lu = usti_v3_len(d.su);
            lv = usti_v3_len(d.sv);
            if (!usti_isfinite(lu) || !usti_isfinite(lv)) {
                ust_arena_restore(a, mk);
                return ust_diag_set(diag, UST_ERANGE,
                                    "tessellate: face %u: derivative not finite",
                                    (unsigned)f->id);
            }
            la = mp->swap ? lv : lu;
            lb = mp->swap ? lu : lv;
            mp->xt[j * ku + i] = la;
            svs += lb;
            sumax = usti_max(sumax, la);
            svmax = usti_max(svmax, lb);
            n = usti_v3_cross(d.su, d.sv);
            nl = usti_v3_len(n);
            ka[j * ku + i] = 0;
            /* The sample's share of the surface's area: |S_u x S_v| times its cell. */
            wa[j * ku + i] =
                nl * UST_R(0.25) *
                (mp->us[i + 1 < ku ? i + 1 : i] - mp->us[i > 0 ? i - 1 : 0]) *
                (mp->vs[j + 1 < kv ? j + 1 : j] - mp->vs[j > 0 ? j - 1 : 0]);
            if (!usti_isfinite(wa[j * ku + i])) {
                wa[j * ku + i] = 0;
            }
            if (nl > UST_R(1e-3) * lu * lv && lu > su_min && lv > sv_min) {
                ust_real ku_ = usti_fabs(usti_v3_dot(d.suu, n)) / (nl * lu * lu);
                ust_real kv_ = usti_fabs(usti_v3_dot(d.svv, n)) / (nl * lv * lv);
                ust_real kuv = usti_fabs(usti_v3_dot(d.suv, n)) / (nl * lu * lv);
                ust_real kk = usti_max(ku_, kv_) + kuv;
                if (usti_isfinite(kk)) {
                    kmax = usti_max(kmax, kk);
                    ka[j * ku + i] = kk;
                }
            }
        }
        mp->yt[j] = svs / (ust_real)ku;
    }
    if (!(sumax > 0) || !(svmax > 0)) {
        ust_arena_restore(a, mk);
        return ust_diag_set(diag, UST_EDEGEN, "tessellate: face %u: the surface is a curve or a point",
                            (unsigned)f->id);
    }
    /* Integrate (trapezoids), speeds floored at 1e-3 of the largest so the map stays
     * injective near poles; x centred on each isoline's middle. A row that is one point
     * (a pole: every speed along it below 1e-6 of the largest) stays one point, x = 0:
     * the triangles at the pole then fan around one point of the map as they do around
     * the pole on the surface (a pole widened to a segment lets a triangle be counter-
     * clockwise in the map and folded on the surface). */
    for (j = 0; j < kv; j++) {
        ust_real *row = mp->xt + (size_t)j * ku, acc = 0, prev, floor_ = UST_R(1e-3) * sumax;
        ust_real rmax = 0;
        for (i = 0; i < ku; i++) {
            rmax = usti_max(rmax, row[i]);
        }
        if (rmax <= UST_R(1e-6) * sumax) {
            floor_ = 0;
            for (i = 0; i < ku; i++) {
                row[i] = 0;
            }
        }
        prev = usti_max(row[0], floor_);
        row[0] = 0;
        for (i = 1; i < ku; i++) {
            ust_real sp = usti_max(row[i], floor_);
            acc += UST_R(0.5) * (sp + prev) * (mp->us[i] - mp->us[i - 1]);
            prev = sp;
            row[i] = acc;
        }
        for (i = 0; i < ku; i++) {
            row[i] -= UST_R(0.5) * acc;
        }
        lx = usti_max(lx, acc);
    }
    {
        ust_real acc = 0, prev = usti_max(mp->yt[0], UST_R(1e-3) * svmax);
        mp->yt[0] = 0;
        for (j = 1; j < kv; j++) {
            ust_real sp = usti_max(mp->yt[j], UST_R(1e-3) * svmax);
            acc += UST_R(0.5) * (sp + prev) * (mp->vs[j] - mp->vs[j - 1]);
            prev = sp;
            mp->yt[j] = acc;
        }
        ly = acc;
    }
    mp->tol = o.tolerance;
    mp->ang = o.angle_deg * (UST_PI / UST_R(180.0));
    mp->kmax = kmax;
    kref = area_quantile(ka, wa, ku * kv, kmax);
    mp->kref = kref;
    h = inf;
    if (o.edge > 0) {
        h = o.edge;
    }
    if (kref > 0) {
        h = usti_min(h, spacing_for(&o, mp->ang, kref));
    }
    if (h >= inf) {
        h = usti_max(lx, ly) / UST_R(8.0);
    } else if (o.edge <= 0 || h < o.edge) {
        h *= UST_R(0.8); /* the map's arc lengths are estimates: stay inside the bounds */
    }
    h = usti_min(h, usti_max(lx, ly));
    /* A curvature spike of the samples (a near-degenerate point, a modelling sliver)
     * must not make the lattice explode: at most UST_TESS_ROWS_MAX rows or columns
     * across the face; the chordal refinement takes care of what this leaves. */
    h = usti_max(h, usti_max(lx, ly) / (ust_real)UST_TESS_ROWS_MAX);
    if (o.edge > 0) {
        h = usti_min(h, o.edge); /* the caller's edge length is honoured */
    }
    if (!(h > 0) || !usti_isfinite(h) ||
        (lx / h + 2) * (ly / h + 2) > (ust_real)UST_TESS_POINTS_MAX) {
        ust_arena_restore(a, mk);
        return ust_diag_set(diag, UST_ELIMIT,
                            "tessellate: face %u: spacing %g mm on %g x %g mm exceeds %u points",
                            (unsigned)f->id, (double)h, (double)lx, (double)ly, (unsigned)UST_TESS_POINTS_MAX);
    }
    mp->h = h;
    /* The refinement's share: where the curvature is above kref the spacing its bounds
     * ask for is finer than h (down to h / 16, below which the refinement stops). */
    if (kmax > kref) {
        for (i = 0; i < ku * kv; i++) {
            if (ka[i] > kref) {
                ust_real hi = usti_max(UST_R(0.8) * spacing_for(&o, mp->ang, ka[i]),
                                       h * UST_R(0.0625));
                if (hi < h) {
                    need += wa[i] * (UST_R(1.0) / (hi * hi) - UST_R(1.0) / (h * h)) *
                            UST_R(1.1547); /* points of a triangular lattice of spacing hi */
                }
            }
        }
    }
    mp->extra = need < (ust_real)UST_TESS_POINTS_MAX ? (uint32_t)need : UST_TESS_POINTS_MAX;
    ust_arena_restore(a, mt);
    return UST_OK;
}

/* Largest i in 0..k-2 with s[i] <= t (s increasing). */
static uint32_t find_cell(const ust_real *s, uint32_t k, ust_real t)
{
    uint32_t lo = 0, hi = k - 1;
    while (hi - lo > 1) {
        uint32_t mid = (lo + hi) / 2;
        if (s[mid] <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* The cell of t in the increasing samples s[0..k-1] (largest i <= k-2 with s[i] <= t):
 * a guess by linear interpolation, then a walk (the tables are close to linear, so the
 * walk is a step or two). */
static uint32_t guess_cell(const ust_real *s, uint32_t k, ust_real t)
{
    ust_real span = s[k - 1] - s[0];
    long i = span > 0 ? (long)((t - s[0]) / span * (ust_real)(k - 1)) : 0;
    if (i < 0) {
        i = 0;
    }
    if (i > (long)k - 2) {
        i = (long)k - 2;
    }
    while (i > 0 && s[i] > t) {
        i--;
    }
    while (i < (long)k - 2 && s[i + 1] <= t) {
        i++;
    }
    return (uint32_t)i;
}

static ust_vec2 map_fwd(const usti_tess_map *mp, ust_vec2 uvin)
{
    ust_vec2 uv = map_ab(mp, uvin);
    uint32_t i = guess_cell(mp->us, mp->ku, uv.x), j = guess_cell(mp->vs, mp->kv, uv.y);
    ust_real a = (uv.x - mp->us[i]) / (mp->us[i + 1] - mp->us[i]);
    ust_real b = (uv.y - mp->vs[j]) / (mp->vs[j + 1] - mp->vs[j]);
    const ust_real *r0 = mp->xt + (size_t)j * mp->ku, *r1 = r0 + mp->ku;
    ust_real x0, x1;
    ust_vec2 r;
    a = clampr(a, 0, 1);
    b = clampr(b, 0, 1);
    x0 = r0[i] + a * (r0[i + 1] - r0[i]);
    x1 = r1[i] + a * (r1[i + 1] - r1[i]);
    r.x = x0 + b * (x1 - x0);
    r.y = mp->yt[j] + b * (mp->yt[j + 1] - mp->yt[j]);
    return r;
}

/* The inverse of map_fwd (to the table's interpolation). */
static ust_vec2 map_inv(const usti_tess_map *mp, ust_vec2 q)
{
    uint32_t j = guess_cell(mp->yt, mp->kv, q.y), ku = mp->ku;
    ust_real b = clampr((q.y - mp->yt[j]) / (mp->yt[j + 1] - mp->yt[j]), 0, 1), x0, x1, a;
    const ust_real *r0 = mp->xt + (size_t)j * ku, *r1 = r0 + ku;
    ust_real first = r0[0] + b * (r1[0] - r0[0]), lastx = r0[ku - 1] + b * (r1[ku - 1] - r0[ku - 1]);
    long i = lastx > first ? (long)((q.x - first) / (lastx - first) * (ust_real)(ku - 1)) : 0;
    ust_vec2 r;
    if (i < 0) {
        i = 0;
    }
    if (i > (long)ku - 2) {
        i = (long)ku - 2;
    }
    while (i > 0 && r0[i] + b * (r1[i] - r0[i]) > q.x) {
        i--;
    }
    while (i < (long)ku - 2 && r0[i + 1] + b * (r1[i + 1] - r0[i + 1]) <= q.x) {
        i++;
    }
    x0 = r0[i] + b * (r1[i] - r0[i]);
    x1 = r0[i + 1] + b * (r1[i + 1] - r0[i + 1]);
    /* On a pole's row (one point) every a is the pole: the middle. */
    a = x1 > x0 ? clampr((q.x - x0) / (x1 - x0), 0, 1) : UST_R(0.5);
    r.x = mp->us[i] + a * (mp->us[i + 1] - mp->us[i]);
    r.y = mp->vs[j] + b * (mp->vs[j + 1] - mp->vs[j]);
    return map_ab(mp, r);
}

/* The row of the map at height yy: the isoline's x at the samples (xr[ku]), its b (*v),
 * and, for points spaced at most `step`, the count of intervals nc and their width dx. */
static void row_at(const usti_tess_map *mp, ust_real yy, ust_real step, ust_real *v,
                   ust_real *xr, uint32_t *nc, ust_real *dx)
{
    uint32_t j = find_cell(mp->yt, mp->kv, yy), i;
    ust_real b = (yy - mp->yt[j]) / (mp->yt[j + 1] - mp->yt[j]), len, cnt;
    const ust_real *r0 = mp->xt + (size_t)j * mp->ku, *r1 = r0 + mp->ku;
    b = clampr(b, 0, 1);
    for (i = 0; i < mp->ku; i++) {
        xr[i] = r0[i] + b * (r1[i] - r0[i]);
    }
    *v = mp->vs[j] + b * (mp->vs[j + 1] - mp->vs[j]);
    len = xr[mp->ku - 1] - xr[0];
    cnt = len / step + UST_R(0.5);
    *nc = cnt < 1 ? 1u : (cnt > (ust_real)UST_TESS_POINTS_MAX ? UST_TESS_POINTS_MAX : (uint32_t)cnt);
    *dx = len / (ust_real)*nc;
}

/* Row r of nr + 1 rows of the lattice: y, v, xr, nc and dx as row_at gives them. */
static void row_setup(const usti_tess_map *mp, uint32_t r, uint32_t nr, ust_real *y,
                      ust_real *v, ust_real *xr, uint32_t *nc, ust_real *dx)
{
    ust_real ly = mp->yt[mp->kv - 1], yy = nr == 0 ? 0 : ly * ((ust_real)r / (ust_real)nr);
    *y = yy;
    row_at(mp, yy, mp->h, v, xr, nc, dx);
}

static uint32_t row_count(const usti_tess_map *mp)
{
    /* Rows of a triangular lattice: sqrt(3)/2 h apart, odd rows shifted half a step. */
    ust_real c = mp->yt[mp->kv - 1] / (UST_R(0.8660254) * mp->h) + UST_R(0.5);
    return c < 1 ? 1u : (uint32_t)c;
}

uint32_t usti_tess_interior_bound(const usti_tess_map *mp)
{
    ust_real xr[UST_TESS_SAMPLES_MAX], y, v, dx;
    uint32_t nr = row_count(mp), r, nc;
    size_t total = 0;
    for (r = 0; r <= nr; r++) {
        row_setup(mp, r, nr, &y, &v, xr, &nc, &dx);
        total += (size_t)nc + 1;
        if (total > UST_TESS_POINTS_MAX) {
            return UST_TESS_POINTS_MAX + 1u;
        }
    }
    if (mp->ruled) {
        /* Room for the rows on rulings (ruled_rows), which are closer than the
         * lattice's where the loops' points are; more falls back to the lattice. */
        total *= 2;
        if (total > UST_TESS_POINTS_MAX) {
            return UST_TESS_POINTS_MAX + 1u;
        }
    }
    return (uint32_t)total;
}

/* ---- Loops ---------------------------------------------------------------------------- */

typedef struct seg_ctx {
    const ust_face *f;
    const usti_tess_map *mp;
    ust_vec2 *uv; /* NULL: count only */
    ust_vec3 *p;
    uint32_t n;
    ust_status st;
} seg_ctx;

/* Distance of p to the line through a and b (to a if they coincide). */
static ust_real line_dist(ust_vec3 p, ust_vec3 a, ust_vec3 b)
{
    ust_vec3 e = usti_v3_sub(b, a), d = usti_v3_sub(p, a);
    ust_real l2 = usti_v3_dot(e, e);
    if (!(l2 > 0)) {
        return usti_v3_len(d);
    }
    return usti_v3_len(usti_v3_sub(d, usti_v3_scale(e, usti_v3_dot(d, e) / l2)));
}

static bool sag_split(const usti_tess_map *mp, ust_vec3 pa, ust_vec3 pb, ust_vec3 pm)
{
    ust_real len = usti_v3_len(usti_v3_sub(pb, pa));
    ust_real sag = line_dist(pm, pa, pb);
    ust_real lim = mp->tol;
    if (mp->ang > 0) {
        lim = usti_min(lim, mp->ang * len / UST_R(8.0));
    }
    /* A collapsed segment (a pole's, of zero length) has a sagitta of rounding noise: it
     * is not split for that (it would put thousands of points on one 3D point). */
    lim = usti_max(lim, UST_R(1e-6) * mp->tol);
    return len > mp->h * UST_R(1.0001) || sag > lim;
}

/* Emits the points strictly inside segment a-b (recursively halved in (u, v)). */
static void seg_refine(seg_ctx *c, ust_vec2 a, ust_vec3 pa, ust_vec2 b, ust_vec3 pb, int depth)
{
    ust_vec2 m;
    ust_vec3 pm;
    if (c->st != UST_OK || depth >= LOOP_DEPTH) {
        return;
    }
    m.x = UST_R(0.5) * (a.x + b.x);
    m.y = UST_R(0.5) * (a.y + b.y);
    c->st = usti_tess_point(c->f, m, &pm);
    if (c->st != UST_OK || !sag_split(c->mp, pa, pb, pm)) {
        return;
    }
    seg_refine(c, a, pa, m, pm, depth + 1);
    if (c->n >= UST_TESS_POINTS_MAX) {
        c->st = UST_ELIMIT;
        return;
    }
    if (c->uv != NULL) {
        c->uv[c->n] = m;
        c->p[c->n] = pm;
    }
    c->n++;
    seg_refine(c, m, pm, b, pb, depth + 1);
}

static ust_status loops_pass(const ust_face *f, const usti_tess_map *mp, seg_ctx *c,
                             uint32_t *start)
{
    uint32_t k, i;
    c->n = 0;
    c->st = UST_OK;
    for (k = 0; k < f->loop_count; k++) {
        const ust_face_loop *l = &f->loops[k];
        ust_vec3 p0, pa;
        if (start != NULL) {
            start[k] = c->n;
        }
        c->st = usti_tess_point(f, l->uv[0], &p0);
        pa = p0;
        for (i = 0; i < l->count && c->st == UST_OK; i++) {
            ust_vec2 a = l->uv[i], b = l->uv[i + 1 < l->count ? i + 1 : 0];
            ust_vec3 pb;
            if (c->uv != NULL) {
                c->uv[c->n] = a;
                c->p[c->n] = pa;
            }
            c->n++;
            if (i + 1 < l->count) {
                c->st = usti_tess_point(f, b, &pb);
            } else {
                pb = p0;
            }
            if (c->st == UST_OK) {
                seg_refine(c, a, pa, b, pb, 0);
            }
            pa = pb;
        }
        if (c->st != UST_OK) {
            return c->st;
        }
    }
    if (start != NULL) {
        start[f->loop_count] = c->n;
    }
    (void)mp;
    return UST_OK;
}

ust_status usti_tess_loops_refine(const ust_face *f, const usti_tess_map *mp,
                                  usti_tess_loops *lp, uint32_t extra, ust_arena *a,
                                  ust_diag *diag)
{
    seg_ctx c;
    ust_arena_mark mk = ust_arena_save(a);
    ust_status st;
    memset(&c, 0, sizeof(c));
    c.f = f;
    c.mp = mp;
    st = loops_pass(f, mp, &c, NULL);
    if (st != UST_OK) {
        return ust_diag_set(diag, st, "tessellate: face %u: loop refinement failed (%s)",
                            (unsigned)f->id, ust_status_str(st));
    }
    if ((uint64_t)c.n + extra > UST_TESS_POINTS_MAX) {
        return ust_diag_set(diag, UST_ELIMIT, "tessellate: face %u: %u loop points",
                            (unsigned)f->id, (unsigned)c.n);
    }
    lp->count = f->loop_count;
    lp->start = UST_NEW(a, uint32_t, (size_t)f->loop_count + 1);
    lp->uv = UST_NEW(a, ust_vec2, (size_t)c.n + extra);
    lp->p = UST_NEW(a, ust_vec3, (size_t)c.n + extra);
    if (lp->start == NULL || lp->uv == NULL || lp->p == NULL) {
        ust_arena_restore(a, mk);
        return ust_arena_oom(a, diag, "tessellate");
    }
    c.uv = lp->uv;
    c.p = lp->p;
    st = loops_pass(f, mp, &c, lp->start);
    if (st != UST_OK) {
        ust_arena_restore(a, mk);
        return ust_diag_set(diag, st, "tessellate: face %u: loop refinement failed",
                            (unsigned)f->id);
    }
    return UST_OK;
}

/* ---- Triangulation and output ------------------------------------------------------------ */

size_t usti_tess_build_scratch_size(uint32_t np)
{
    /* Vertices: room for the map's points and the refinement's budget (at most np more;
     * see usti_tess_build): (u, v), position, the loops' ids and mapped points, the
     * candidates; triangles: the triangulation and their chordal errors; a row's marks. */
    size_t nv = 2 * (size_t)np + 256, nt = 2 * nv + 8;
    return usti_cdt_size((uint32_t)nv) + 3 * ust_arena_cost(nv * sizeof(ust_vec2)) +
           ust_arena_cost(nv * sizeof(ust_vec3)) + 3 * ust_arena_cost(nv * sizeof(uint32_t)) +
           ust_arena_cost(nt * sizeof(float)) + 2 * ust_arena_cost((nv + 3) * sizeof(int));
}

size_t usti_tess_build_out_size(uint32_t np)
{
    size_t nv = 2 * (size_t)np + 256, nt = 2 * nv;
    return ust_arena_cost(nv * sizeof(ust_vec3)) * 2 + ust_arena_cost(nv * sizeof(ust_vec2)) +
           ust_arena_cost(nv * sizeof(uint32_t)) + ust_arena_cost(nt * 3 * sizeof(uint32_t)) +
           ust_arena_cost(nt * sizeof(uint32_t)) + ust_arena_cost(2 * (size_t)np * 4 + 64);
}

typedef struct build {
    const ust_face *f;
    const usti_tess_map *mp;
    usti_cdt c;
    ust_vec2 *uv; /* per cdt vertex */
    ust_vec3 *x;  /* per cdt vertex */
    float *terr;  /* per cdt triangle: its last measured chordal error */
    bool incremental; /* measure only triangles changed by the last insertions */
    bool on_rulings;  /* the interior rows are a ruled face's rulings (no quality points,
                         which would leave the rulings) */
    ust_real maxerr;
} build;

static ust_status add_vertex(build *b, ust_vec2 uv, ust_vec3 x, uint32_t start, bool keep,
                             uint32_t *id)
{
    int res;
    uint32_t v = usti_cdt_insert(&b->c, map_fwd(b->mp, uv), &x, start, keep, &res);
    if (res == -2) {
        return UST_ELIMIT;
    }
    if (res < 0) {
        *id = NONE;
        return UST_OK;
    }
    if (res == 0) {
        b->uv[v] = uv;
        b->x[v] = x;
    }
    *id = v;
    return UST_OK;
}

/* A row of a ruled face: its height in the map and its b (a ruling). */
typedef struct ruled_row {
    ust_real y, b;
} ruled_row;

/* Sifts a[r] down the heap a[0..n-1] (largest y on top). */
static void rows_sift(ruled_row *a, uint32_t r, uint32_t n)
{
    for (;;) {
        uint32_t c = 2 * r + 1;
        ruled_row t;
        if (c >= n) {
            return;
        }
        if (c + 1 < n && a[c + 1].y > a[c].y) {
            c++;
        }
        if (!(a[c].y > a[r].y)) {
            return;
        }
        t = a[c];
        a[c] = a[r];
        a[r] = t;
        r = c;
    }
}

/* Sorts a[0..n-1] by increasing y (heap sort). */
static void rows_sort(ruled_row *a, uint32_t n)
{
    uint32_t i;
    for (i = n / 2; i-- > 0;) {
        rows_sift(a, i, n);
    }
    for (i = n; i > 1; i--) {
        ruled_row t = a[0];
        a[0] = a[i - 1];
        a[i - 1] = t;
        rows_sift(a, 0, i - 1);
    }
}

/* The rows of a ruled face (mp->ruled): on the rulings through the loops' points (b of
 * every loop point, those closer than 0.3 h to the previous one dropped, gaps wider than
 * 1.6 h divided evenly), so that the triangles between two rows lie between two rulings
 * (on a cylinder or cone: in one plane) and the loops' points along the curved sides are
 * the rows' ends. Returns the rows in *rows and their count in *nrow; 0 rows when the
 * rows' points (spaced h, not staggered) would exceed `bound` (the lattice's rows are
 * then used). */
static ust_status ruled_rows(const usti_tess_map *mp, const usti_tess_loops *lp,
                             const ust_vec2 *P, uint32_t bound, ruled_row **rows,
                             uint32_t *nrow, ust_arena *scratch)
{
    uint32_t nl = lp->start[lp->count], i, n = 0, cap, total = 0;
    ust_real h = mp->h, xr[UST_TESS_SAMPLES_MAX];
    ruled_row *a, *r;
    *nrow = 0;
    cap = nl + 2 * row_count(mp) + 4;
    a = UST_NEW(scratch, ruled_row, nl);
    r = UST_NEW(scratch, ruled_row, cap);
    if (a == NULL || r == NULL) {
        return UST_ENOMEM;
    }
    for (i = 0; i < nl; i++) {
        a[i].y = P[i].y;
        a[i].b = map_ab(mp, lp->uv[i]).y;
    }
    rows_sort(a, nl);
    for (i = 0; i < nl; i++) {
        ust_real gap = n > 0 ? a[i].y - r[n - 1].y : h;
        if (gap < UST_R(0.3) * h) {
            continue;
        }
        if (gap > UST_R(1.6) * h) {
            uint32_t k, parts = (uint32_t)(gap / h + UST_R(0.5));
            for (k = 1; k < parts && n + 1 < cap; k++) {
                ust_vec2 q, ab;
                q.x = 0;
                q.y = r[n - 1].y + gap * ((ust_real)k / (ust_real)parts);
                ab = map_ab(mp, map_inv(mp, q));
                r[n].y = q.y;
                r[n].b = ab.y;
                n++;
            }
        }
        if (n + 1 >= cap) {
            return UST_OK; /* not expected: the lattice */
        }
        r[n++] = a[i];
    }
    for (i = 0; i < n; i++) {
        ust_real v, dx;
        uint32_t nc;
        row_at(mp, r[i].y, h, &v, xr, &nc, &dx);
        total += nc + 1;
        if (total > bound) {
            return UST_OK;
        }
    }
    *rows = r;
    *nrow = n;
    return UST_OK;
}

/* Interior points of every row, filtered by the loops (parity) and the margin. */
static ust_status interior(build *b, const usti_tess_loops *lp, const ust_vec2 *P,
                           ust_arena *scratch)
{
    const usti_tess_map *mp = b->mp;
    ust_real xr[UST_TESS_SAMPLES_MAX], y, v, dx, m = MARGIN * mp->h;
    uint32_t nr = row_count(mp), r, nc, k, i, nrr = 0;
    ruled_row *rr = NULL;
    ust_arena_mark m0 = ust_arena_save(scratch);
    if (mp->ruled) {
        ust_status st = ruled_rows(mp, lp, P, usti_tess_interior_bound(mp), &rr, &nrr,
                                   scratch);
        if (st != UST_OK) {
            ust_arena_restore(scratch, m0);
            return st;
        }
        if (nrr > 0) {
            nr = nrr - 1;
            b->on_rulings = true;
        }
    }
    for (r = 0; r <= nr; r++) {
        ust_arena_mark mk = ust_arena_save(scratch);
        int *par, *exc;
        uint32_t c, si = 0, last;
        ust_real base;
        if (nrr > 0) {
            /* Not staggered: the points of neighbouring rows at the same x (on a
             * cylinder or cone), so a Delaunay edge never skips a row (of the two
             * points of the row between, one is inside any circle through it) */
            y = rr[r].y;
            row_at(mp, y, mp->h, &v, xr, &nc, &dx);
            v = rr[r].b; /* the ruling itself, not its rounded inverse */
            base = xr[0];
            last = nc;
        } else {
            row_setup(mp, r, nr, &y, &v, xr, &nc, &dx);
            base = xr[0] + ((r & 1u) ? UST_R(0.5) * dx : UST_R(0.0));
            last = (r & 1u) ? nc - 1 : nc;
        }
        par = (int *)ust_arena_calloc(scratch, (size_t)nc + 3, sizeof(int));
        exc = (int *)ust_arena_calloc(scratch, (size_t)nc + 3, sizeof(int));
        if (par == NULL || exc == NULL) {
            ust_arena_restore(scratch, mk);
            return UST_ENOMEM;
        }
        for (k = 0; k < lp->count; k++) {
            uint32_t s0 = lp->start[k], s1 = lp->start[k + 1];
            for (i = s0; i < s1; i++) {
                ust_vec2 pp = P[i], qq = P[i + 1 < s1 ? i + 1 : s0];
                ust_real ylo = usti_min(pp.y, qq.y), yhi = usti_max(pp.y, qq.y);
                if ((pp.y > y) != (qq.y > y)) {
                    ust_real xc = pp.x + (y - pp.y) * (qq.x - pp.x) / (qq.y - pp.y);
                    ust_real t = (xc - base) / dx;
                    long kc = t < 0 ? 0 : (t > (ust_real)nc ? (long)nc + 1 : (long)usti_floor(t) + 1);
                    par[kc] ^= 1;
                }
                if (nrr > 0 && pp.y == qq.y && pp.y != y) {
                    /* A ruled face's loop segment along another row (a ruling): the rows
                     * next to it keep their points, so that every triangle lies between
                     * two rulings. */
                } else if (ylo - m < y && yhi + m > y) {
                    /* The segment's capsule of radius m cut by the row: one interval. */
                    ust_real lo = UST_REAL_MAX, hi = -UST_REAL_MAX, dyp = y - pp.y, dyq = y - qq.y;
                    ust_real ex = qq.x - pp.x, ey = qq.y - pp.y, l2 = ex * ex + ey * ey;
                    if (dyp * dyp < m * m) {
                        ust_real s = usti_sqrt(m * m - dyp * dyp);
                        lo = usti_min(lo, pp.x - s);
                        hi = usti_max(hi, pp.x + s);
                    }
                    if (dyq * dyq < m * m) {
                        ust_real s = usti_sqrt(m * m - dyq * dyq);
                        lo = usti_min(lo, qq.x - s);
                        hi = usti_max(hi, qq.x + s);
                    }
                    if (l2 > 0 && usti_fabs(ey) > 0) {
                        /* Band |cross(e, X - P)| < m |e| and 0 <= e.(X - P) <= l2, X = (x, y). */
                        ust_real el = usti_sqrt(l2);
                        ust_real xa = pp.x + (ex * dyp - m * el) / ey;
                        ust_real xb = pp.x + (ex * dyp + m * el) / ey;
                        ust_real ta = (-ey * dyp) / ex, tb = (l2 - ey * dyp) / ex;
                        ust_real blo = usti_min(xa, xb), bhi = usti_max(xa, xb);
                        if (ex != 0) {
                            ust_real c0 = pp.x + usti_min(ta, tb), c1 = pp.x + usti_max(ta, tb);
                            blo = usti_max(blo, c0);
                            bhi = usti_min(bhi, c1);
                        } else if (!(dyp * ey >= 0 && dyp * ey <= l2)) {
                            bhi = blo - 1;
                        }
                        if (bhi >= blo) {
                            lo = usti_min(lo, blo);
                            hi = usti_max(hi, bhi);
                        }
                    } else if (l2 > 0 && usti_fabs(dyp) < m) {
                        lo = usti_min(lo, usti_min(pp.x, qq.x));
                        hi = usti_max(hi, usti_max(pp.x, qq.x));
                    }
                    if (hi >= lo) {
                        ust_real ta = (lo - base) / dx, tb = (hi - base) / dx;
                        if (tb >= 0 && ta <= (ust_real)nc) {
                            long ka = ta < 0 ? 0 : (long)usti_floor(ta);
                            if (ta > 0 && (ust_real)ka < ta) {
                                ka++; /* the first point inside the interval */
                            }
                            long kb = tb > (ust_real)nc ? (long)nc : (long)usti_floor(tb);
                            if (ka <= kb) {
                                exc[ka]++;
                                exc[kb + 1]--;
                            }
                        }
                    }
                }
            }
        }
        {
            int pa = 0, ex = 0;
            for (c = 0; c <= last; c++) {
                ust_real xx = base + dx * (ust_real)c;
                pa ^= par[c];
                ex += exc[c];
                if (pa && ex == 0) {
                    ust_vec2 uv;
                    ust_vec3 X;
                    uint32_t id;
                    ust_status st;
                    ust_real aa;
                    while (si + 2 < mp->ku && xr[si + 1] <= xx) {
                        si++;
                    }
                    aa = xr[si + 1] > xr[si] ? (xx - xr[si]) / (xr[si + 1] - xr[si]) : UST_R(0.5);
                    uv.x = mp->us[si] + clampr(aa, 0, 1) * (mp->us[si + 1] - mp->us[si]);
                    uv.y = v;
                    uv = map_ab(mp, uv);
                    st = usti_tess_point(b->f, uv, &X);
                    if (st == UST_OK) {
                        int res;
                        ust_vec2 q;
                        q.x = xx;
                        q.y = y;
                        id = usti_cdt_insert(&b->c, q, &X, b->c.last, false, &res);
                        if (res == -2) {
                            st = UST_ELIMIT;
                        } else if (res == 0) {
                            b->uv[id] = uv;
                            b->x[id] = X;
                        }
                    }
                    if (st != UST_OK) {
                        ust_arena_restore(scratch, mk);
                        return st;
                    }
                }
            }
        }
        ust_arena_restore(scratch, mk);
    }
    ust_arena_restore(scratch, m0);
    return UST_OK;
}

static ust_real dist3(ust_vec3 a, ust_vec3 b)
{
    return usti_v3_len(usti_v3_sub(a, b));
}

/* Distance of p from the plane of triangle (a, b, c); -1 when it has no plane. */
static ust_real plane_dist(ust_vec3 p, ust_vec3 a, ust_vec3 b, ust_vec3 c)
{
    ust_vec3 n = usti_v3_cross(usti_v3_sub(b, a), usti_v3_sub(c, a));
    ust_real l = usti_v3_len(n);
    return l > 0 ? usti_fabs(usti_v3_dot(usti_v3_sub(p, a), n)) / l : UST_R(-1.0);
}

/* Marks a candidate of chord_pass that is a half-edge to flip, not a point. */
#define FLIP_BIT 0x80000000u

static bool same2(ust_vec2 a, ust_vec2 b)
{
    return a.x == b.x && a.y == b.y;
}

/* One pass of chordal measurement over the inside triangles; with `cand` (room for
 * `room` (u, v) points) it collects refinement points and returns their count. */
static ust_status chord_pass(build *b, ust_vec2 *cand, uint32_t *cand_t, uint32_t room,
                             uint32_t *ncand, uint32_t *nqual)
{
    uint32_t qn = 0;
    usti_cdt *c = &b->c;
    uint32_t t, n = 0, k;
    ust_real maxerr = 0;
    ust_real tol = b->mp->tol;
    for (t = 0; t < c->nt; t++) {
        const uint32_t *v = c->v + 3 * t;
        ust_vec2 g;
        ust_vec3 S, C;
        ust_real lmax = 0, lim, e, terr;
        bool want = false;
        ust_status st;
        if (!c->flag[t] || (b->incremental && c->stamp[t] != c->epoch)) {
            continue;
        }
        terr = 0;
        for (k = 0; k < 3; k++) {
            lmax = usti_max(lmax, dist3(b->x[v[k]], b->x[v[(k + 1) % 3]]));
        }
        if (lmax < b->mp->h * UST_R(0.0625)) {
            b->terr[t] = 0;
            /* Far below the spacing (at a pole's ring): its chordal error is below
             * h^2 k / 2000, and probing through the degenerate map there misleads. */
            continue;
        }
        /* Probe the surface at the centroid in the map (at a pole a vertex's u is
         * arbitrary, the map's centroid is not). */
        g.x = (c->p[v[0]].x + c->p[v[1]].x + c->p[v[2]].x) / UST_R(3.0);
        g.y = (c->p[v[0]].y + c->p[v[1]].y + c->p[v[2]].y) / UST_R(3.0);
        st = usti_tess_point(b->f, map_inv(b->mp, g), &S);
        if (st != UST_OK) {
            return st;
        }
        C = usti_v3_scale(usti_v3_add(usti_v3_add(b->x[v[0]], b->x[v[1]]), b->x[v[2]]),
                          UST_R(1.0) / UST_R(3.0));
        {
            /* Distance of the surface point to the triangle's plane (a tangential offset
             * of S(centroid (u, v)) from the foot point is not chordal error). */
            ust_vec3 nt = usti_v3_cross(usti_v3_sub(b->x[v[1]], b->x[v[0]]),
                                        usti_v3_sub(b->x[v[2]], b->x[v[0]]));
            ust_real nl = usti_v3_len(nt);
            /* A triangle of zero area (two vertices at a pole) has no plane: skip. */
            e = nl > 0 ? usti_fabs(usti_v3_dot(usti_v3_sub(S, C), nt)) / nl : UST_R(0.0);
        }
        terr = usti_max(terr, e);
        lim = tol; /* the angle bound acts through the spacing h only */
        if (e > lim) {
            want = true;
        }
        for (k = 0; k < 3; k++) {
            uint32_t he = 3 * t + k, tw = c->n[he];
            ust_vec2 mu;
            ust_vec3 M;
            ust_real len;
            if (tw != NONE && c->flag[tw / 3u] && tw < he &&
                (!b->incremental || c->stamp[tw / 3u] == c->epoch)) {
                continue; /* measured from the other side */
            }
            mu.x = UST_R(0.5) * (c->p[v[k]].x + c->p[v[(k + 1) % 3]].x);
            mu.y = UST_R(0.5) * (c->p[v[k]].y + c->p[v[(k + 1) % 3]].y);
            if (c->cons[he]) {
                /* A loop segment: the straight (u, v) segment's midpoint, as the loop
                 * refinement measured it. */
                mu.x = UST_R(0.5) * (b->uv[v[k]].x + b->uv[v[(k + 1) % 3]].x);
                mu.y = UST_R(0.5) * (b->uv[v[k]].y + b->uv[v[(k + 1) % 3]].y);
            } else {
                mu = map_inv(b->mp, mu);
            }
            st = usti_tess_point(b->f, mu, &M);
            if (st != UST_OK) {
                return st;
            }
            len = dist3(b->x[v[k]], b->x[v[(k + 1) % 3]]);
            if (len < b->mp->h * UST_R(0.0625)) {
                continue;
            }
            e = line_dist(M, b->x[v[k]], b->x[v[(k + 1) % 3]]);
            if (!c->cons[he]) {
                /* An inner edge: the surface point at its midpoint in the map is off the
                 * chord also along the surface where the map is not Euclidean (next to a
                 * pole the map's x is r theta, and an edge along a parallel ends at its
                 * midpoint on the arc); what is chordal error is the offset across the
                 * surface: the distance from the planes of the edge's triangles. */
                ust_real ep = plane_dist(M, b->x[v[0]], b->x[v[1]], b->x[v[2]]);
                if (tw != NONE && c->flag[tw / 3u]) {
                    const uint32_t *w = c->v + 3 * (tw / 3u);
                    ust_real eq = plane_dist(M, b->x[w[0]], b->x[w[1]], b->x[w[2]]);
                    ep = ep < 0 ? eq : (eq < 0 ? ep : usti_max(ep, eq));
                }
                if (ep >= 0) {
                    e = usti_min(e, ep);
                }
            }
            if (c->cons[he] && e > tol) {
                /* At a pole one vertex stands for loop points of different (u, v) and
                 * keeps the first one's: the straight (u, v) segment then runs across
                 * the domain. The map's midpoint measures the segment as it lies. */
                ust_vec2 mq;
                mq.x = UST_R(0.5) * (c->p[v[k]].x + c->p[v[(k + 1) % 3]].x);
                mq.y = UST_R(0.5) * (c->p[v[k]].y + c->p[v[(k + 1) % 3]].y);
                st = usti_tess_point(b->f, map_inv(b->mp, mq), &M);
                if (st != UST_OK) {
                    return st;
                }
                e = usti_min(e, line_dist(M, b->x[v[k]], b->x[v[(k + 1) % 3]]));
            }
            terr = usti_max(terr, e);
            lim = tol;
            if (e > lim && !c->cons[he]) {
                if (cand != NULL && n < room) {
                    ust_vec2 q;
                    q.x = UST_R(0.5) * (c->p[v[k]].x + c->p[v[(k + 1) % 3]].x);
                    q.y = UST_R(0.5) * (c->p[v[k]].y + c->p[v[(k + 1) % 3]].y);
                    cand[n] = q;
                    cand_t[n] = t;
                    if (same2(q, c->p[v[(k + 2) % 3]]) ||
                        (tw != NONE && same2(q, c->p[c->v[tw / 3u * 3u + (tw % 3u + 2u) % 3u]]))) {
                        /* The midpoint is the opposite vertex: the edge is the long side
                         * of a sliver of the map (near a pole, where the map squeezes the
                         * parallels); no point splits it, a flip removes it. */
                        cand_t[n] = FLIP_BIT | he;
                    }
                }
                n++;
            } else if (e > lim && c->cons[he]) {
                /* A loop segment (refined to the same bound unless at depth): count it. */
                if (e > tol * UST_R(1.0001)) {
                    want = true;
                }
            }
        }
        b->terr[t] = (float)terr;
        if (want && cand != NULL) {
            if (n < room) {
                cand[n].x = (c->p[v[0]].x + c->p[v[1]].x + c->p[v[2]].x) / UST_R(3.0);
                cand[n].y = (c->p[v[0]].y + c->p[v[1]].y + c->p[v[2]].y) / UST_R(3.0);
                cand_t[n] = t;
            }
            n++;
        } else if (want) {
            n++;
        } else if (nqual != NULL && n + qn + 1 < room) {
            /* Quality: circumradius over shortest side in the map above 1 / (2 sin 20 deg)
             * gets its circumcentre (from the back of the candidate list). */
            const ust_vec2 *A = &c->p[v[0]], *B = &c->p[v[1]], *Cc = &c->p[v[2]];
            double bx = (double)B->x - (double)A->x, by = (double)B->y - (double)A->y;
            double cx = (double)Cc->x - (double)A->x, cy = (double)Cc->y - (double)A->y;
            double d = 2.0 * (bx * cy - by * cx), b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
            double ex = (double)Cc->x - (double)B->x, ey = (double)Cc->y - (double)B->y;
            double e2 = ex * ex + ey * ey, m2 = b2 < c2 ? b2 : c2;
            m2 = m2 < e2 ? m2 : e2;
            /* The shape is judged on the surface: circumradius over shortest side in
             * 3D (R = abc / 4 area). */
            ust_real la = dist3(b->x[v[1]], b->x[v[2]]), lb = dist3(b->x[v[2]], b->x[v[0]]);
            ust_real lc = dist3(b->x[v[0]], b->x[v[1]]);
            ust_real ar = usti_tess_tri_area(b->x[v[0]], b->x[v[1]], b->x[v[2]]);
            ust_real lm = usti_min(la, usti_min(lb, lc));
            bool bad3 = ar > 0 && la * lb * lc > UST_R(4.0) * ar * UST_R(1.462) * lm;
            (void)m2;
            if (d > 0 && bad3) {
                double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
                {
                    ust_vec2 q;
                    q.x = (ust_real)((double)A->x + ux);
                    q.y = (ust_real)((double)A->y + uy);
                    qn++;
                    cand[room - qn] = q;
                    cand_t[room - qn] = t;
                }
            }
        }
    }
    for (t = 0; t < c->nt; t++) {
        if (c->flag[t] && (ust_real)b->terr[t] > maxerr) {
            maxerr = (ust_real)b->terr[t];
        }
    }
    b->maxerr = maxerr;
    *ncand = n;
    if (nqual != NULL) {
        *nqual = qn;
    }
    return UST_OK;
}

/* Is q within `eps` (in the map) of a vertex of triangle t? */
static bool near_vertex(const usti_cdt *c, uint32_t t, ust_vec2 q, ust_real eps)
{
    uint32_t k;
    for (k = 0; k < 3; k++) {
        const ust_vec2 *p = &c->p[c->v[3 * t + k]];
        if (usti_fabs(p->x - q.x) <= eps && usti_fabs(p->y - q.y) <= eps) {
            return true;
        }
    }
    return false;
}

/* Does q lie in the diametral circle of a constrained side of t or of its neighbours? */
static bool encroaches(const usti_cdt *c, uint32_t t, const ust_vec2 *q)
{
    uint32_t k, j;
    for (j = 0; j < 4; j++) {
        uint32_t u = t;
        if (j > 0) {
            uint32_t f = c->n[3 * t + j - 1];
            if (f == NONE) {
                continue;
            }
            u = f / 3u;
        }
        for (k = 0; k < 3; k++) {
            if (c->cons[3 * u + k]) {
                const ust_vec2 *a = &c->p[c->v[3 * u + k]];
                const ust_vec2 *b = &c->p[c->v[3 * u + (k + 1) % 3]];
                double d = ((double)a->x - (double)q->x) * ((double)b->x - (double)q->x) +
                           ((double)a->y - (double)q->y) * ((double)b->y - (double)q->y);
                if (d < 0) {
                    return true;
                }
            }
        }
    }
    return false;
}

/* The cosine of the smallest angle of triangle (a, b, c) (the one opposite its shortest
 * side; the largest cosine), or 2 when the triangle has no area (a pole's). */
static ust_real tri_min_angle_cos(ust_vec3 a, ust_vec3 b, ust_vec3 c)
{
    ust_vec3 ab = usti_v3_sub(b, a), bc = usti_v3_sub(c, b), ca = usti_v3_sub(a, c);
    ust_real la = usti_v3_dot(bc, bc), lb = usti_v3_dot(ca, ca), lc = usti_v3_dot(ab, ab);
    ust_vec3 n = usti_v3_cross(ab, usti_v3_scale(ca, UST_R(-1.0)));
    ust_real n2 = usti_v3_dot(n, n), p, q, r;
    if (!(n2 > UST_R(1e-18) * (la + lb + lc) * (la + lb + lc))) {
        return UST_R(2.0);
    }
    /* Shortest side r^2 opposite the smallest angle, between sides p and q. */
    if (la <= lb && la <= lc) {
        r = la;
        p = lb;
        q = lc;
    } else if (lb <= lc) {
        r = lb;
        p = la;
        q = lc;
    } else {
        r = lc;
        p = la;
        q = lb;
    }
    return (p + q - r) / (UST_R(2.0) * usti_sqrt(p * q));
}

ust_status usti_tess_build(const ust_face *f, uint32_t face_id, const usti_tess_map *mp,
                           const usti_tess_loops *lp, ust_mesh *m, ust_tess_stats *st,
                           uint32_t *loop_vertex, ust_arena *out, ust_arena *scratch,
                           ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    build b;
    uint32_t nl = lp->start[lp->count], nin = usti_tess_interior_bound(mp), cap, i, k;
    uint32_t refine_passes = REFINE_PASSES, quality_passes = QUALITY_PASSES;
    uint32_t budget, refined = 0, pass, *lid, *remap, nvo = 0, nto = 0, t;
    ust_vec2 lo, hi, *cand, *pl;
    uint32_t *cand_t;
    ust_status s = UST_OK;
    ust_mesh mm;
    usti_ksum area = {0, 0};
    ust_real maxcos = UST_R(-1.0);
    bool anytri = false, full = false, stuck = false;
    memset(&b, 0, sizeof(b));
    b.f = f;
    b.mp = mp;
    if ((uint64_t)nl + nin + mp->extra > UST_TESS_POINTS_MAX) {
        return ust_diag_set(diag, UST_ELIMIT, "tessellate: face %u: %u + %u points exceed %u",
                            (unsigned)f->id, (unsigned)nl, (unsigned)nin,
                            (unsigned)UST_TESS_POINTS_MAX);
    }
    budget = nl + nin / 2 + mp->extra + 64;
    cap = nl + nin + budget + 3;
    /* Mapped bounding box of the loops. */
    lo.x = lo.y = UST_REAL_MAX;
    hi.x = hi.y = -UST_REAL_MAX;
    b.uv = UST_NEW(scratch, ust_vec2, cap);
    b.x = UST_NEW(scratch, ust_vec3, cap);
    lid = UST_NEW(scratch, uint32_t, nl);
    cand = UST_NEW(scratch, ust_vec2, budget);
    cand_t = UST_NEW(scratch, uint32_t, budget);
    pl = UST_NEW(scratch, ust_vec2, nl);
    if (b.uv == NULL || b.x == NULL || lid == NULL || cand == NULL || cand_t == NULL ||
        pl == NULL) {
        s = UST_ENOMEM;
        goto fail;
    }
    for (i = 0; i < nl; i++) {
        ust_vec2 q = map_fwd(mp, lp->uv[i]);
        pl[i] = q;
        lo.x = usti_min(lo.x, q.x);
        lo.y = usti_min(lo.y, q.y);
        hi.x = usti_max(hi.x, q.x);
        hi.y = usti_max(hi.y, q.y);
    }
    s = usti_cdt_init(&b.c, cap, lo, hi, scratch);
    if (s != UST_OK) {
        goto fail;
    }
    b.c.xs = b.x;
    b.terr = (float *)ust_arena_calloc(scratch, b.c.cap_t, sizeof(float));
    if (b.terr == NULL) {
        s = UST_ENOMEM;
        goto fail;
    }
    /* Loop points: cdt vertices 3 .. 3 + nl - 1 unless duplicates (then remapped). */
    for (i = 0; i < nl; i++) {
        uint32_t id;
        s = add_vertex(&b, lp->uv[i], lp->p[i], b.c.last, false, &id);
        (void)pl;
        if (s != UST_OK) {
            goto fail;
        }
        if (id == NONE) {
            s = UST_EDEGEN;
            goto fail;
        }
        lid[i] = id;
    }
    s = interior(&b, lp, pl, scratch);
    if (s != UST_OK) {
        goto fail;
    }
    /* Constraints. */
    for (k = 0; k < lp->count; k++) {
        uint32_t s0 = lp->start[k], s1 = lp->start[k + 1];
        for (i = s0; i < s1; i++) {
            uint32_t a = lid[i], bb = lid[i + 1 < s1 ? i + 1 : s0];
            if (a == bb) {
                continue;
            }
            s = usti_cdt_constrain(&b.c, a, bb);
            if (s != UST_OK) {
                if (s == UST_EDEGEN) {
                    ust_diag_set(diag, UST_EDEGEN,
                                 "tessellate: face %u: loop %u crosses a loop near point %u",
                                 (unsigned)f->id, (unsigned)k, (unsigned)(i - s0));
                }
                goto fail_msg;
            }
        }
    }
    usti_cdt_delaunay(&b.c);
    s = usti_cdt_classify(&b.c);
    if (s != UST_OK) {
        goto fail;
    }
    /* Inside the loops, flip to the surface's own Delaunay criterion. */
    if (b.on_rulings) {
        /* Rows on rulings: a flip across a ruling would join three of them. */
        quality_passes = 0;
    } else {
        b.c.x3 = b.x;
        usti_cdt_delaunay(&b.c);
    }
    /* Chordal refinement (required) and quality refinement (while there is room). */
    for (pass = 0;; pass++) {
        uint32_t nc, nq = 0, room = budget - refined;
        b.incremental = pass > 0 && !full;
        full = false;
        s = chord_pass(&b, cand, cand_t, room, &nc, pass < quality_passes ? &nq : NULL);
        if (s != UST_OK) {
            goto fail;
        }
        if (nc == 0 && nq == 0) {
            if (b.incremental && stuck) {
                /* The incremental passes measure only the triangles that changed, and a
                 * candidate that could not be inserted left its triangle unchanged: one
                 * full pass decides. */
                full = true;
                stuck = false;
                continue;
            }
            break;
        }
        if (nc > 0 && pass >= refine_passes) {
            s = ust_diag_set(diag, UST_ENOCONV,
                             "tessellate: face %u: chordal error %g mm above %g after %u passes",
                             (unsigned)f->id, (double)b.maxerr, (double)mp->tol, (unsigned)pass);
            goto fail_msg;
        }
        if (nc > room && room > 0) {
            nc = room; /* insert what fits; the next pass measures again */
            nq = 0;
        }
        if (nc > room) {
            s = ust_diag_set(diag, UST_ELIMIT,
                             "tessellate: face %u: refinement needs more than %u points "
                             "(chordal error %g mm after %u passes)",
                             (unsigned)f->id, (unsigned)budget, (double)b.maxerr, (unsigned)pass);
            goto fail_msg;
        }
        b.c.epoch++;
        for (i = 0; i < nc + nq; i++) {
            int res;
            ust_vec3 X;
            uint32_t j = i < nc ? i : room - 1 - (i - nc);
            ust_vec2 q = cand[j], quv;
            uint32_t tt, id;
            int where;
            if (i < nc && (cand_t[j] & FLIP_BIT) != 0) {
                uint32_t he = cand_t[j] & ~FLIP_BIT, tw = b.c.n[he];
                if (tw != NONE && b.c.stamp[he / 3u] != b.c.epoch &&
                    b.c.stamp[tw / 3u] != b.c.epoch && b.c.flag[tw / 3u]) {
                    (void)usti_cdt_flip_convex(&b.c, he);
                }
                continue;
            }
            tt = usti_cdt_locate(&b.c, cand_t[j], &q, &where);
            if (where >= 4 && i < nc && b.c.stamp[cand_t[j]] != b.c.epoch) {
                /* An edge's midpoint in the map that is already a vertex: the edge is the
                 * long side of a sliver of the map (near a pole, where the map is
                 * squeezed); its triangle's centroid splits it instead. */
                const uint32_t *tv = b.c.v + 3 * cand_t[j];
                q.x = (b.c.p[tv[0]].x + b.c.p[tv[1]].x + b.c.p[tv[2]].x) / UST_R(3.0);
                q.y = (b.c.p[tv[0]].y + b.c.p[tv[1]].y + b.c.p[tv[2]].y) / UST_R(3.0);
                tt = usti_cdt_locate(&b.c, cand_t[j], &q, &where);
            }
            if (where >= 0 && where < 4 && near_vertex(&b.c, tt, q, mp->h * UST_R(1e-6))) {
                continue; /* a vertex to rounding: it would only make a sliver */
            }
            if (where < 0 || where >= 4 || !b.c.flag[tt]) {
                continue;
            }
            if (i >= nc && (b.c.stamp[cand_t[j]] == b.c.epoch || encroaches(&b.c, tt, &q))) {
                continue;
            }
            quv = map_inv(mp, q);
            s = usti_tess_point(f, quv, &X);
            if (s != UST_OK) {
                goto fail;
            }
            id = usti_cdt_insert(&b.c, q, &X, tt, true, &res);
            if (res == -2) {
                s = UST_ELIMIT;
                goto fail;
            }
            if (res == 0) {
                b.uv[id] = quv;
                b.x[id] = X;
                refined++;
            }
            if (refined >= budget) {
                break;
            }
        }
        for (i = 0; i < nc; i++) {
            /* A required point's triangle not changed by this pass: not inserted. */
            uint32_t tc = (cand_t[i] & FLIP_BIT) != 0 ? (cand_t[i] & ~FLIP_BIT) / 3u : cand_t[i];
            if (b.c.stamp[tc] != b.c.epoch) {
                stuck = true;
                break;
            }
        }
        if (refined >= budget && nc == 0) {
            /* Out of room for quality: measure once more and stop. */
            s = chord_pass(&b, NULL, NULL, 0, &nc, NULL);
            if (s != UST_OK) {
                goto fail;
            }
            if (nc == 0) {
                break;
            }
        }
    }
    /* Output: loop vertices first, in loop order. */
    remap = UST_NEW(scratch, uint32_t, b.c.nv);
    if (remap == NULL) {
        s = UST_ENOMEM;
        goto fail;
    }
    for (i = 0; i < b.c.nv; i++) {
        remap[i] = NONE;
    }
    for (t = 0; t < b.c.nt; t++) {
        if (b.c.flag[t]) {
            nto++;
            for (k = 0; k < 3; k++) {
                remap[b.c.v[3 * t + k]] = NONE - 1; /* used */
            }
        }
    }
    if (nto == 0) {
        s = ust_diag_set(diag, UST_EDEGEN, "tessellate: face %u: no triangle inside its loops",
                         (unsigned)f->id);
        goto fail_msg;
    }
    for (i = 0; i < nl; i++) {
        if (remap[lid[i]] == NONE - 1) {
            remap[lid[i]] = nvo++;
        }
    }
    for (i = 3; i < b.c.nv; i++) {
        if (remap[i] == NONE - 1) {
            remap[i] = nvo++;
        }
    }
    mm.vertex_count = nvo;
    mm.triangle_count = nto;
    mm.pos = UST_NEW(out, ust_vec3, nvo);
    mm.nrm = UST_NEW(out, ust_vec3, nvo);
    mm.uv = UST_NEW(out, ust_vec2, nvo);
    mm.vface = UST_NEW(out, uint32_t, nvo);
    mm.tri = UST_NEW(out, uint32_t, (size_t)3 * nto);
    mm.tface = UST_NEW(out, uint32_t, nto);
    if (mm.pos == NULL || mm.nrm == NULL || mm.uv == NULL || mm.vface == NULL ||
        mm.tri == NULL || mm.tface == NULL) {
        ust_arena_restore(out, mo);
        ust_arena_restore(scratch, ms);
        return ust_arena_oom(out, diag, "tessellate");
    }
    for (i = 3; i < b.c.nv; i++) {
        uint32_t r = remap[i];
        ust_vec3 n;
        const ust_nurbs_surface *sf = &f->surface;
        if (r == NONE) {
            continue;
        }
        mm.pos[r] = b.x[i];
        mm.uv[r] = b.uv[i];
        mm.vface[r] = face_id;
        s = ust_nurbs_normal(sf, clampr(b.uv[i].x, sf->u0, sf->u1),
                             clampr(b.uv[i].y, sf->v0, sf->v1), &n);
        if (s != UST_OK) {
            ust_arena_restore(out, mo);
            ust_arena_restore(scratch, ms);
            return ust_diag_set(diag, UST_EDEGEN,
                                "tessellate: face %u: no normal at (u, v) = (%g, %g)",
                                (unsigned)f->id, (double)b.uv[i].x, (double)b.uv[i].y);
        }
        if (f->reversed) {
            n = usti_v3_scale(n, UST_R(-1.0));
        }
        mm.nrm[r] = n;
    }
    nto = 0;
    for (t = 0; t < b.c.nt; t++) {
        uint32_t a, bb, cc;
        ust_real ma;
        if (!b.c.flag[t]) {
            continue;
        }
        a = remap[b.c.v[3 * t]];
        bb = remap[b.c.v[3 * t + 1]];
        cc = remap[b.c.v[3 * t + 2]];
        if (f->reversed != mp->swap) {
            /* Counter-clockwise in the map is counter-clockwise in (u, v) unless the map
             * exchanges u and v (a reflection); then reversed once more for a reversed
             * face. */
            uint32_t tmp = bb;
            bb = cc;
            cc = tmp;
        }
        mm.tri[3 * nto] = a;
        mm.tri[3 * nto + 1] = bb;
        mm.tri[3 * nto + 2] = cc;
        mm.tface[nto] = face_id;
        nto++;
        usti_ksum_add(&area, usti_tess_tri_area(mm.pos[a], mm.pos[bb], mm.pos[cc]));
        ma = tri_min_angle_cos(mm.pos[a], mm.pos[bb], mm.pos[cc]);
        if (ma <= UST_R(1.0)) {
            anytri = true;
            maxcos = usti_max(maxcos, ma);
        }
    }
    if (loop_vertex != NULL) {
        for (i = 0; i < nl; i++) {
            loop_vertex[i] = remap[lid[i]];
        }
    }
    if (st != NULL) {
        st->vertices = nvo;
        st->triangles = nto;
        st->area_mm2 = (double)area.s;
        st->min_angle_deg =
            anytri ? (double)(usti_acos(usti_min(maxcos, UST_R(1.0))) * (UST_R(180.0) / UST_PI))
                   : 0.0;
        st->max_chord_error_mm = (double)b.maxerr;
        st->spacing_mm = (double)mp->h;
        st->refined = refined;
    }
    *m = mm;
    ust_arena_restore(scratch, ms);
    return UST_OK;
fail:
    if (s == UST_ENOMEM) {
        ust_arena_restore(out, mo);
        ust_arena_restore(scratch, ms);
        return ust_arena_oom(scratch, diag, "tessellate");
    }
    ust_diag_set(diag, s, "tessellate: face %u: triangulation failed (%s)", (unsigned)f->id,
                 ust_status_str(s));
fail_msg:
    ust_arena_restore(out, mo);
    ust_arena_restore(scratch, ms);
    return s;
}

/* ---- Public API ------------------------------------------------------------------------ */

size_t ust_tess_size_scratch(void)
{
    return usti_tess_map_size() + 4096;
}

static size_t loops_bytes(uint32_t count, uint32_t np)
{
    return ust_arena_cost(((size_t)count + 1) * sizeof(uint32_t)) +
           ust_arena_cost((size_t)np * sizeof(ust_vec2)) +
           ust_arena_cost((size_t)np * sizeof(ust_vec3));
}

ust_status usti_tess_face_sizes(const ust_face *f, const ust_tess_opts *o, size_t *out_bytes,
                                size_t *keep_bytes, size_t *build_bytes, ust_arena *scratch,
                                ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    usti_tess_map mp;
    seg_ctx c;
    uint32_t nin, np;
    ust_status s = usti_tess_map_build(f, o, &mp, scratch, diag);
    if (s != UST_OK) {
        ust_arena_restore(scratch, ms);
        return s;
    }
    memset(&c, 0, sizeof(c));
    c.f = f;
    c.mp = &mp;
    s = loops_pass(f, &mp, &c, NULL);
    nin = usti_tess_interior_bound(&mp);
    ust_arena_restore(scratch, ms);
    if (s != UST_OK) {
        return ust_diag_set(diag, s, "tessellate: face %u: loop refinement failed",
                            (unsigned)f->id);
    }
    if ((uint64_t)c.n + nin + mp.extra > UST_TESS_POINTS_MAX) {
        return ust_diag_set(diag, UST_ELIMIT, "tessellate: face %u: too many points",
                            (unsigned)f->id);
    }
    np = c.n + nin + mp.extra;
    *out_bytes = usti_tess_build_out_size(np);
    *keep_bytes = usti_tess_map_size() + loops_bytes(f->loop_count, c.n);
    *build_bytes = usti_tess_build_scratch_size(np);
    return UST_OK;
}

ust_status ust_tess_face_size(const ust_face *f, const ust_tess_opts *o, size_t *out_bytes,
                              size_t *scratch_bytes, ust_arena *scratch, ust_diag *diag)
{
    size_t ob, kb, bb;
    ust_status s = usti_tess_face_sizes(f, o, &ob, &kb, &bb, scratch, diag);
    if (s == UST_OK) {
        *out_bytes = ob;
        *scratch_bytes = kb + bb;
    }
    return s;
}

ust_status ust_tess_face(const ust_face *f, uint32_t face_id, const ust_tess_opts *o,
                         ust_mesh *m, ust_tess_stats *st, ust_arena *out, ust_arena *scratch,
                         ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch);
    usti_tess_map mp;
    usti_tess_loops lp;
    ust_status s = usti_tess_map_build(f, o, &mp, scratch, diag);
    if (s == UST_OK) {
        s = usti_tess_loops_refine(f, &mp, &lp, 0, scratch, diag);
    }
    if (s == UST_OK) {
        s = usti_tess_build(f, face_id, &mp, &lp, m, st, NULL, out, scratch, diag);
    }
    ust_arena_restore(scratch, ms);
    return s;
}

double ust_tess_mesh_area(const ust_mesh *m)
{
    usti_ksum k = {0, 0};
    uint32_t t;
    for (t = 0; t < m->triangle_count; t++) {
        const uint32_t *v = m->tri + 3 * (size_t)t;
        usti_ksum_add(&k, usti_tess_tri_area(m->pos[v[0]], m->pos[v[1]], m->pos[v[2]]));
    }
    return (double)k.s;
}
