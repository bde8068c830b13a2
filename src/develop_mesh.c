/* Fold-free development of any triangle mesh (and the fold-free guarantee of grids).
 * SPDX-License-Identifier: MIT
 *
 * What it computes: the same blank as the robust grid method (src/develop_robust.c), the
 * minimiser over the blank positions x of
 *
 *     E(x) = sum_t A_t [ (S_t(x) / a_t(x) - 2) + w (a_t(x) / A_t - 1)^2 ]
 *
 * (MIPS shear plus an area penalty; the per-triangle term is usti_dev_tri_vertex, the very
 * function the grid method minimises), but on any triangulation and by a method that can
 * never return a folded blank:
 *
 * 1. Topology. Half-edges are matched through a hash table; an edge of three triangles, a
 *    pair of triangles oriented against each other, a vertex where two boundary loops (or
 *    two components) touch, a repeated vertex in a triangle: refused. Components are
 *    edge-connected (union-find). Each must be a disc with holes: Euler characteristic
 *    V - E + F = 2 - b with b >= 1 boundary loops (b = 0: closed; less: handles). A closed
 *    surface or a torus has no fold-free area-conserving blank (any map of a sphere or a
 *    torus into the plane folds somewhere): UST_EDEGEN, naming the component.
 * 2. Holes. The longest loop of a component (3D length) is its outline; every other loop
 *    is a hole, filled by a virtual vertex at its 3D centroid and a fan of virtual
 *    triangles, so the component becomes a disc. Virtual triangles carry only a weak MIPS
 *    term (weight VIRT_W), no area: they do not pull on the blank, but their barrier and the
 *    inversion test keep the hole an embedded polygon, star-shaped about its virtual
 *    vertex: a hole stays a hole and never overlaps itself or closes.
 *    (The alternative, letting hole loops float free, lets a hole fold over its own rim.)
 * 3. A fold-free start: Floater's barycentric embedding (Tutte's theorem with positive
 *    weights: mean-value weights from the 3D angles, symmetrised, so conjugate gradients
 *    solve it) with the outline on a circle of the component's area, by 3D arc length.
 *    Every triangle of it is counter-clockwise; this is checked.
 * 4. Minimisation with a free outline: inexact Newton steps. The model Hessian is, per
 *    triangle, the MIPS term's cotangent stiffness at the current area (positive
 *    semi-definite for every triangle shape) plus rank-one terms along the gradient of the
 *    area (the area penalty's Gauss-Newton part and the barrier's curvature); the step
 *    solves it by Jacobi-preconditioned conjugate gradients to 10% of the gradient. Its
 *    length is capped at 0.9 times the first positive root, over all triangles, of the
 *    blank area along the step (a quadratic in the step length), then halved until the
 *    energy decreases enough (Armijo) and no triangle (degenerate and virtual ones
 *    included) is anything but counter-clockwise. A step that cannot be accepted ends the
 *    stage. Two stages, w = 1 (shape, well conditioned) then w = 1000 (the robust
 *    method's polishing weight: per-triangle area errors about 1e-3). The second also
 *    ends once the blank is accurate enough (MESH_P99_GOAL): the conjugate gradients run
 *    at their cap on most parts, each step buying less, and the steps after the accuracy
 *    is reached cost as much as those before it.
 * The blank is then scaled per component to its exact part area (a uniform scale keeps
 * every orientation).
 *
 * Memory (double build): per triangle 12 bytes of adjacency, 12 of indices, 16 of
 * reference metric, 16 of the cached Newton model (the MIPS stiffness and the square root
 * of the rank-one weight; the area gradient is recomputed from the positions, which the
 * conjugate gradients do not move), which holds the 12 of Tutte weights of the start, 4 of
 * union-find; per vertex (real or virtual) 16 of positions and 56 of Newton /
 * conjugate-gradient vectors plus 12 of preconditioner. Time: each conjugate-gradient iteration is one pass over the triangles;
 * the iteration counts grow like the square root of the size (O(T^1.5) in all).
 */
#include "develop_internal.h"

#ifndef VIRT_W
#define VIRT_W UST_R(1e-3) /* weight of the virtual triangles' MIPS term */
#endif
#ifndef MESH_W0
#define MESH_W0 1 /* area weight of the first stage */
#endif
#ifndef MESH_W1
#define MESH_W1 1000 /* ... and of the second (as the robust method's polishing) */
#endif
#ifndef MESH_IT0
#define MESH_IT0 6 /* Newton iterations at most per stage */
#endif
#ifndef MESH_IT1
#define MESH_IT1 60
#endif
#ifndef MESH_CG
#define MESH_CG 100 /* conjugate-gradient iterations at most per Newton step (up to */
                    /* 20000 vertices; more above, see newton()) */
#endif
#ifndef WA_BOOST_MAX
#define WA_BOOST_MAX UST_R(1e4)
#endif
#ifndef CG_ETA
#define CG_ETA UST_R(0.1) /* inexact Newton: residual at most 10% of the gradient */
#endif
/* @@ MESH_P99_GOAL: the second stage ends once the blank's p99 of |A2/A3 - 1| (each
 * component scaled to its part area, as returned) is at most this and the energy falls by
 * less than MESH_GOAL_STALL of itself per Newton step: the accuracy a blank needs is
 * reached, and the steps after it buy a little shear at their full cost (on the hood at
 * 20 k triangles, 41 more steps for 7 % less energy, a shear strain about 3 % lower
 * relative, 0.03 % absolute). */
#ifndef MESH_P99_GOAL
#define MESH_P99_GOAL UST_R(1e-3) /* 0.1 %: the issue-15 target */
#endif
#ifndef MESH_GOAL_STALL
#define MESH_GOAL_STALL UST_R(1e-2)
#endif
#define ARMIJO UST_R(1e-4)
#define BACKTRACK 40 /* halvings of a step */
#ifdef UST_REAL_FLOAT
#define TUTTE_TOL UST_R(1e-6)
#define STALL_REL UST_R(1e-6)
#else
#define TUTTE_TOL UST_R(1e-12)
#ifdef STALL_X
#define STALL_REL UST_R(STALL_X)
#else
#ifdef STALL_X
#define STALL_REL UST_R(STALL_X)
#else
#define STALL_REL UST_R(1e-4)
#endif
#endif
#endif
#ifdef UST_REAL_FLOAT
#define ETINY_REL UST_R(1e-7) /* E / part area below this: the blank is exact to rounding */
#else
#define ETINY_REL UST_R(1e-10)
#endif
#define NOLINK 0xffffffffu
#define HM 4 /* floats of the cached model per triangle */

/* The conjugate-gradient vectors of a Newton step (an inexact solve to 10%: float is
 * plenty, and halves their memory). */
typedef struct fv2 {
    float x, y;
} fv2;

/* ---- The working set -------------------------------------------------------------------- */

typedef struct mdev {
    /* input */
    uint32_t nv, nt;
    const ust_vec3 *P;
    const uint32_t *tri;
    const ust_vec2 *x0; /* a fold-free start (nv positions), or NULL: Floater's */
    const usti_frame *proj; /* without x0: try the part's projection first, x mirrored */
    int sigma;              /* by sigma (the punch side), as the start */
    bool holes_ok;      /* the scratch budget covers a virtual hole fill */
    ust_real degen; /* 3D area at or below which a triangle is degenerate */
    /* topology (filled by topology()) */
    uint32_t *comp;        /* nt: component of each triangle */
    uint32_t ncomp;
    uint32_t *loop_start;  /* nloops + 1 */
    uint32_t *loop_vertex; /* boundary vertices */
    uint32_t *loop_comp;
    unsigned char *loop_hole;
    uint32_t nloops, nholes;
    uint32_t *vcomp; /* nv: component of each vertex, NOLINK if unused */
    /* the filled problem */
    uint32_t NV, NT; /* with virtual vertices and triangles */
    uint32_t *T3;    /* 3 NT */
    float *ref;      /* 4 NT: |v1v2|^2, |v2v0|^2, |v0v1|^2, A (0: no energy) */
    ust_vec3 *VP;    /* virtual vertices' 3D positions (NV - nv) */
    unsigned char *mask; /* NV: 0 free, 1 fixed (Tutte outline), 2 unused */
    ust_vec2 *x;         /* NV */
    float *hm;           /* HM NT: the model of each triangle (cw[3], sqrt(beta)) */
    ust_real wa;
    ust_real abar;  /* mean part area of a real triangle */
    ust_real etiny; /* an energy this small is zero (developable: isometric) */
    uint32_t iters, cgits;
    bool settled;       /* the second stage ended at its goal or a stationary point */
} mdev;

static ust_vec3 P3(const mdev *c, uint32_t v)
{
    return v < c->nv ? c->P[v] : c->VP[v - c->nv];
}

static ust_real sarea2(ust_vec2 a, ust_vec2 b, ust_vec2 c)
{
    return UST_R(0.5) * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

/* ---- 1. Topology ------------------------------------------------------------------------ */

static uint32_t hnext(uint32_t h)
{
    return h % 3 == 2 ? h - 2 : h + 1;
}

static uint32_t find(uint32_t *par, uint32_t a)
{
    while (par[a] != a) {
        par[a] = par[par[a]];
        a = par[a];
    }
    return a;
}

/* Matches half-edges, finds components and boundary loops and checks that every component
 * is a disc with holes. `opp` (3 nt) is the caller's; the rest temporary in scratch. */
static ust_status topology(mdev *c, uint32_t *opp, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mk = ust_arena_save(scratch);
    uint32_t nt = c->nt, nv = c->nv, H = 3 * nt, h, cap = 16, t, k, v;
    uint32_t *tab, *par, *outb, *cv, *ce, *cl;
    size_t nb = 0, nl = 0;
    while (cap < 2 * H) {
        cap *= 2;
    }
    tab = UST_NEW(scratch, uint32_t, cap);
    if (tab == NULL) {
        ust_arena_restore(scratch, mk);
        return ust_arena_oom(scratch, diag, "develop mesh: edge table");
    }
    memset(tab, 0xff, (size_t)cap * sizeof(uint32_t));
    for (h = 0; h < H; h++) {
        opp[h] = UST_MESH_BOUNDARY;
    }
    for (h = 0; h < H; h++) {
        uint32_t a = c->tri[h], b = c->tri[hnext(h)], lo = a < b ? a : b, hi = a ^ b ^ lo;
        uint32_t s = (uint32_t)((lo * 2654435761u) ^ (hi * 40503u)) & (cap - 1);
        for (;;) {
            uint32_t e = tab[s];
            if (e == NOLINK) {
                tab[s] = h;
                break;
            }
            {
                uint32_t ea = c->tri[e], eb = c->tri[hnext(e)];
                if ((ea == a && eb == b) || (ea == b && eb == a)) {
                    if (ea == a) {
                        ust_arena_restore(scratch, mk);
                        return ust_diag_set(diag, UST_EDEGEN, "develop mesh: triangles %u and %u "
                                            "are oriented against each other across edge "
                                            "(%u, %u) (not orientable, or flip one of them)",
                                            (unsigned)(e / 3), (unsigned)(h / 3), (unsigned)a,
                                            (unsigned)b);
                    }
                    if (opp[e] != UST_MESH_BOUNDARY) {
                        ust_arena_restore(scratch, mk);
                        return ust_diag_set(diag, UST_EDEGEN, "develop mesh: edge (%u, %u) has "
                                            "three or more triangles (%u, %u, %u): not a "
                                            "manifold", (unsigned)a, (unsigned)b,
                                            (unsigned)(e / 3), (unsigned)(opp[e] / 3),
                                            (unsigned)(h / 3));
                    }
                    opp[e] = h;
                    opp[h] = e;
                    /* e stays in the table: a third copy of the edge finds it matched */
                    break;
                }
            }
            s = (s + 1) & (cap - 1);
        }
    }
    ust_arena_restore(scratch, mk);
    /* components: union-find over interior edges */
    par = UST_NEW(scratch, uint32_t, nt);
    outb = UST_NEW(scratch, uint32_t, nv);
    if (par == NULL || outb == NULL) {
        ust_arena_restore(scratch, mk);
        return ust_arena_oom(scratch, diag, "develop mesh: components");
    }
    for (t = 0; t < nt; t++) {
        par[t] = t;
    }
    for (h = 0; h < H; h++) {
        if (opp[h] < H) {
            uint32_t a = find(par, h / 3), b = find(par, opp[h] / 3);
            if (a != b) {
                par[a < b ? b : a] = a < b ? a : b;
            }
        }
    }
    c->ncomp = 0;
    for (t = 0; t < nt; t++) {
        uint32_t r = find(par, t);
        if (r == t) {
            c->comp[t] = c->ncomp++;
        } else {
            c->comp[t] = c->comp[r]; /* r < t: labelled already */
        }
    }
    /* vertices: one component each; outgoing boundary half-edge */
    for (v = 0; v < nv; v++) {
        c->vcomp[v] = NOLINK;
        outb[v] = NOLINK;
    }
    for (h = 0; h < H; h++) {
        uint32_t a = c->tri[h], cc = c->comp[h / 3];
        if (c->vcomp[a] == NOLINK) {
            c->vcomp[a] = cc;
        } else if (c->vcomp[a] != cc) {
            ust_arena_restore(scratch, mk);
            return ust_diag_set(diag, UST_EDEGEN, "develop mesh: vertex %u joins components %u "
                                "and %u at a point (split it into two vertices)", (unsigned)a,
                                (unsigned)c->vcomp[a], (unsigned)cc);
        }
        if (opp[h] == UST_MESH_BOUNDARY) {
            if (outb[a] != NOLINK) {
                ust_arena_restore(scratch, mk);
                return ust_diag_set(diag, UST_EDEGEN, "develop mesh: vertex %u lies on two "
                                    "boundary loops (or twice on one): not a manifold",
                                    (unsigned)a);
            }
            outb[a] = h;
            nb++;
        }
    }
    /* loops: follow the boundary, the part on the left */
    {
        uint32_t pos = 0;
        for (h = 0; h < H; h++) {
            uint32_t e = h, a0;
            if (opp[h] != UST_MESH_BOUNDARY || outb[c->tri[h]] != h) {
                continue;
            }
            a0 = c->tri[h];
            c->loop_start[nl] = pos;
            c->loop_comp[nl] = c->comp[h / 3];
            c->loop_hole[nl] = 0;
            for (;;) {
                uint32_t a = c->tri[e], b = c->tri[hnext(e)];
                c->loop_vertex[pos++] = a;
                outb[a] = NOLINK; /* visited */
                if (b == a0) {
                    break;
                }
                e = outb[b];
                if (e == NOLINK) { /* cannot happen on a manifold boundary */
                    ust_arena_restore(scratch, mk);
                    return ust_diag_set(diag, UST_EDEGEN, "develop mesh: boundary at vertex %u "
                                        "does not close", (unsigned)b);
                }
            }
            nl++;
        }
        c->loop_start[nl] = pos;
        (void)nb;
    }
    c->nloops = (uint32_t)nl;
    /* Euler characteristic per component: V - E + F = 2 - b for a disc with b - 1 holes */
    ust_arena_restore(scratch, mk);
    cv = UST_NEW(scratch, uint32_t, c->ncomp);
    ce = UST_NEW(scratch, uint32_t, c->ncomp);
    cl = UST_NEW(scratch, uint32_t, c->ncomp);
    if (cv == NULL || ce == NULL || cl == NULL) {
        ust_arena_restore(scratch, mk);
        return ust_arena_oom(scratch, diag, "develop mesh: components");
    }
    memset(cv, 0, c->ncomp * sizeof(uint32_t));
    memset(ce, 0, c->ncomp * sizeof(uint32_t));
    memset(cl, 0, c->ncomp * sizeof(uint32_t));
    for (v = 0; v < nv; v++) {
        if (c->vcomp[v] != NOLINK) {
            cv[c->vcomp[v]]++;
        }
    }
    for (h = 0; h < H; h++) {
        /* each interior edge once (from its smaller half-edge), each boundary edge once */
        if (opp[h] == UST_MESH_BOUNDARY || opp[h] > h) {
            ce[c->comp[h / 3]]++;
        }
    }
    for (k = 0; k < nl; k++) {
        cl[c->loop_comp[k]]++;
    }
    {
        /* faces per component in one pass */
        uint32_t *fc = UST_NEW(scratch, uint32_t, c->ncomp);
        if (fc == NULL) {
            ust_arena_restore(scratch, mk);
            return ust_arena_oom(scratch, diag, "develop mesh: components");
        }
        memset(fc, 0, c->ncomp * sizeof(uint32_t));
        for (t = 0; t < nt; t++) {
            fc[c->comp[t]]++;
        }
        for (k = 0; k < c->ncomp; k++) {
            long chi = (long)cv[k] - (long)ce[k] + (long)fc[k], loops = (long)cl[k];
            if (loops == 0) {
                ust_arena_restore(scratch, mk);
                return ust_diag_set(diag, UST_EDEGEN, "develop mesh: component %u is a closed "
                                    "surface (no boundary, Euler characteristic %ld): no "
                                    "area-conserving blank exists without folding; cut it open",
                                    (unsigned)k, chi);
            }
            if (chi != 2 - loops) {
                ust_arena_restore(scratch, mk);
                return ust_diag_set(diag, UST_EDEGEN, "develop mesh: component %u has handles "
                                    "(genus %ld, %ld boundary loops: a torus-like surface): no "
                                    "fold-free blank exists without cutting it", (unsigned)k,
                                    (2 - loops - chi) / 2, loops);
            }
        }
    }
    ust_arena_restore(scratch, mk);
    return UST_OK;
}

/* ---- 2. The filled problem: virtual hole fill, reference metric -------------------------- */

static ust_real d2(ust_vec3 a, ust_vec3 b)
{
    ust_vec3 e = usti_v3_sub(a, b);
    return usti_v3_dot(e, e);
}

static ust_real area3(ust_vec3 a, ust_vec3 b, ust_vec3 c)
{
    return UST_R(0.5) * usti_v3_len(usti_v3_cross(usti_v3_sub(b, a), usti_v3_sub(c, a)));
}

/* Chooses each component's outline (its longest loop), counts the holes and the virtual
 * triangles. */
static void choose_outlines(mdev *c, ust_real *len, uint32_t *best)
{
    uint32_t k, q;
    for (k = 0; k < c->ncomp; k++) {
        best[k] = NOLINK;
    }
    for (k = 0; k < c->nloops; k++) {
        ust_real L = 0;
        uint32_t a = c->loop_start[k], b = c->loop_start[k + 1], cc = c->loop_comp[k];
        for (q = a; q < b; q++) {
            uint32_t u = c->loop_vertex[q], w = c->loop_vertex[q + 1 < b ? q + 1 : a];
            L += usti_sqrt(d2(c->P[u], c->P[w]));
        }
        len[k] = L;
        if (best[cc] == NOLINK || L > len[best[cc]]) {
            best[cc] = k;
        }
    }
    c->nholes = 0;
    for (k = 0; k < c->nloops; k++) {
        c->loop_hole[k] = best[c->loop_comp[k]] != k;
        c->nholes += c->loop_hole[k];
    }
}

/* Reference metric of triangle t: squared edge lengths opposite each corner and the area,
 * the virtual ones scaled by VIRT_W (so their MIPS term weighs VIRT_W). */
static void set_ref(mdev *c, uint32_t t)
{
    uint32_t *v = &c->T3[3 * (size_t)t];
    ust_vec3 a = P3(c, v[0]), b = P3(c, v[1]), q = P3(c, v[2]);
    ust_real L0 = d2(b, q), L1 = d2(q, a), L2 = d2(a, b), A = area3(a, b, q), s = 1;
    float *r = &c->ref[4 * (size_t)t];
    if (t >= c->nt) {
        s = VIRT_W;
        if (!(A > c->degen)) { /* a flat hole fan: an equilateral stand-in on the rim edge */
            L0 = L1 = L2;
            A = UST_R(0.4330127) * L2;
        }
    } else if (!(A > c->degen)) {
        A = 0;
    }
    r[0] = (float)(s * L0);
    r[1] = (float)(s * L1);
    r[2] = (float)(s * L2);
    r[3] = (float)(s * A);
}

/* ---- 3. The fold-free start --------------------------------------------------------------- */

/* tan(theta / 2) of the angle at a between b and c, and the lengths |ab|, |ac|. */
static ust_real half_tan(ust_vec3 a, ust_vec3 b, ust_vec3 q)
{
    ust_vec3 u = usti_v3_sub(b, a), w = usti_v3_sub(q, a);
    ust_real lu = usti_v3_len(u), lw = usti_v3_len(w), den = lu * lw + usti_v3_dot(u, w);
    ust_real num = usti_v3_len(usti_v3_cross(u, w));
    if (!(den > 0)) {
        return 1;
    }
    return num / den;
}

/* y = L p over the free vertices (p zero elsewhere is not assumed: fixed entries of p are
 * the boundary values when computing the right-hand side). */
static void tutte_apply(const mdev *c, const float *W, const ust_vec2 *p, ust_vec2 *y)
{
    uint32_t t, k;
    memset(y, 0, (size_t)c->NV * sizeof(ust_vec2));
    for (t = 0; t < c->NT; t++) {
        const uint32_t *v = &c->T3[3 * (size_t)t];
        for (k = 0; k < 3; k++) {
            uint32_t i = v[k], j = v[k == 2 ? 0 : k + 1];
            ust_real w = (ust_real)W[3 * (size_t)t + k];
            ust_real dx = p[i].x - p[j].x, dy = p[i].y - p[j].y;
            y[i].x += w * dx;
            y[i].y += w * dy;
            y[j].x -= w * dx;
            y[j].y -= w * dy;
        }
    }
    for (t = 0; t < c->NV; t++) {
        if (c->mask[t] != 0) {
            y[t].x = y[t].y = 0;
        }
    }
}

/* A triangle whose orientation counts: every virtual one and every real one that is not
 * degenerate in 3D (a degenerate one has no orientation to keep, and no figure counts it,
 * as in ust_develop). */
static bool checked(const mdev *c, uint32_t t)
{
    return c->ref[4 * (size_t)t + 3] > 0;
}

static size_t count_flips(const mdev *c, const ust_vec2 *x)
{
    size_t f = 0;
    uint32_t t;
    for (t = 0; t < c->NT; t++) {
        const uint32_t *v = &c->T3[3 * (size_t)t];
        f += checked(c, t) && !(sarea2(x[v[0]], x[v[1]], x[v[2]]) > 0);
    }
    return f;
}

/* Semi-axes ea >= eb of the ellipse of area A whose aspect is that of the rectangle of
 * area A and perimeter L (at most 50): a circle for a square or round part, a long
 * ellipse for a strip. */
static void ellipse(ust_real A, ust_real L, ust_real *ea, ust_real *eb)
{
    ust_real k = L * L / (4 * A), r = 1;
    if (k > 4) { /* (1 + r)^2 / r = k */
        r = UST_R(0.5) * ((k - 2) + usti_sqrt((k - 2) * (k - 2) - 4));
        r = usti_min(r, 50);
    }
    *ea = usti_sqrt(A * r / UST_PI);
    *eb = *ea / r;
}

/* Floater's embedding: outline on an ellipse of the component's area by 3D arc length, the
 * rest the solution of the symmetric mean-value Laplace system (conjugate gradients,
 * Jacobi preconditioner, both coordinates at once). vec: 3 NV scratch vectors; W (3 NT
 * edge weights) and dg (NV) temporaries. */
static ust_status tutte(mdev *c, const uint32_t *outl, const ust_real *llen,
                        const ust_real *carea, ust_vec2 *vec, float *W, ust_real *dg,
                        ust_diag *diag)
{
    ust_vec2 *r = vec, *p = vec + c->NV, *Ap = vec + 2 * (size_t)c->NV, *x = c->x;
    ust_real wsum = 0, wbar, rz[2], r0[2], it_max;
    uint32_t t, k, v, it;
    size_t nw = 0;
    /* weights: per triangle edge (k, k+1), tan(half angle) / length from both its ends */
    for (t = 0; t < c->NT; t++) {
        const uint32_t *tv = &c->T3[3 * (size_t)t];
        ust_vec3 q[3];
        ust_real th[3];
        for (k = 0; k < 3; k++) {
            q[k] = P3(c, tv[k]);
        }
        for (k = 0; k < 3; k++) {
            th[k] = half_tan(q[k], q[(k + 1) % 3], q[(k + 2) % 3]);
        }
        for (k = 0; k < 3; k++) {
            ust_real len = usti_sqrt(d2(q[k], q[(k + 1) % 3]));
            ust_real w = (th[k] + th[(k + 1) % 3]) / len;
            if (!(w > 0) || !usti_isfinite(w)) {
                W[3 * (size_t)t + k] = -1; /* set below */
                continue;
            }
            W[3 * (size_t)t + k] = (float)w;
            wsum += w;
            nw++;
        }
    }
    wbar = nw > 0 ? wsum / (ust_real)nw : 1;
    for (t = 0; t < 3 * c->NT; t++) {
        ust_real w = (ust_real)W[t];
        if (!(w > 0)) {
            w = wbar;
        }
        w = usti_min(usti_max(w, UST_R(1e-6) * wbar), UST_R(1e6) * wbar);
        W[t] = (float)w;
    }
    /* the outline on an ellipse of the component's area and outline length (a circle when
     * the outline is short), its ends at the two outline vertices farthest apart */
    for (v = 0; v < c->NV; v++) {
        x[v].x = x[v].y = 0;
        c->mask[v] = (unsigned char)(v < c->nv && c->vcomp[v] == NOLINK ? 2 : 0);
    }
    for (k = 0; k < c->ncomp; k++) {
        uint32_t L = outl[k], a = c->loop_start[L], b = c->loop_start[L + 1], q, n = b - a;
        uint32_t ia = 0, ib = 0, j;
        ust_real ea, eb, s = 0, sB = 0, Lk = llen[L];
        ellipse(carea[k], Lk, &ea, &eb);
        for (j = 0; j < 2; j++) { /* two sweeps: far from the first, then far from that */
            ust_vec3 o = c->P[c->loop_vertex[a + (j == 0 ? 0 : ia)]];
            ust_real dm = -1;
            for (q = 0; q < n; q++) {
                ust_real dd = d2(o, c->P[c->loop_vertex[a + q]]);
                if (dd > dm) {
                    dm = dd;
                    if (j == 0) {
                        ia = q;
                    } else {
                        ib = q;
                    }
                }
            }
        }
        for (q = 0; q < n; q++) { /* arc length from ia to ib */
            uint32_t u = c->loop_vertex[a + (ia + q) % n], w = c->loop_vertex[a + (ia + q + 1) % n];
            if ((ia + q) % n == ib) {
                sB = s;
            }
            s += usti_sqrt(d2(c->P[u], c->P[w]));
        }
        if (!(sB > 0) || !(sB < Lk)) {
            sB = UST_R(0.5) * Lk;
        }
        s = 0;
        for (q = 0; q < n; q++) {
            uint32_t u = c->loop_vertex[a + (ia + q) % n], w = c->loop_vertex[a + (ia + q + 1) % n];
            ust_real ang = s <= sB ? UST_PI * s / sB : UST_PI + UST_PI * (s - sB) / (Lk - sB);
            x[u].x = ea * usti_cos(ang);
            x[u].y = eb * usti_sin(ang);
            c->mask[u] = 1;
            s += usti_sqrt(d2(c->P[u], c->P[w]));
        }
    }
    /* preconditioner */
    memset(dg, 0, (size_t)c->NV * sizeof(ust_real));
    for (t = 0; t < c->NT; t++) {
        for (k = 0; k < 3; k++) {
            ust_real w = (ust_real)W[3 * (size_t)t + k];
            dg[c->T3[3 * (size_t)t + k]] += w;
            dg[c->T3[3 * (size_t)t + (k + 1) % 3]] += w;
        }
    }
    /* r = -L x0 on the free vertices */
    tutte_apply(c, W, x, r);
    rz[0] = rz[1] = 0;
    for (v = 0; v < c->NV; v++) {
        r[v].x = -r[v].x;
        r[v].y = -r[v].y;
        if (c->mask[v] == 0 && dg[v] > 0) {
            p[v].x = r[v].x / dg[v];
            p[v].y = r[v].y / dg[v];
        } else {
            p[v].x = p[v].y = 0;
        }
        rz[0] += r[v].x * p[v].x;
        rz[1] += r[v].y * p[v].y;
    }
    r0[0] = rz[0];
    r0[1] = rz[1];
    it_max = 50 + 20 * usti_sqrt((ust_real)c->NV);
    for (it = 0; (ust_real)it < it_max; it++) {
        ust_real pAp[2] = {0, 0}, al[2], nz[2] = {0, 0}, be[2];
        bool done[2];
        done[0] = !(rz[0] > TUTTE_TOL * TUTTE_TOL * r0[0]);
        done[1] = !(rz[1] > TUTTE_TOL * TUTTE_TOL * r0[1]);
        if (done[0] && done[1]) {
            break;
        }
        tutte_apply(c, W, p, Ap);
        for (v = 0; v < c->NV; v++) {
            pAp[0] += p[v].x * Ap[v].x;
            pAp[1] += p[v].y * Ap[v].y;
        }
        al[0] = !done[0] && pAp[0] > 0 ? rz[0] / pAp[0] : 0;
        al[1] = !done[1] && pAp[1] > 0 ? rz[1] / pAp[1] : 0;
        for (v = 0; v < c->NV; v++) {
            x[v].x += al[0] * p[v].x;
            x[v].y += al[1] * p[v].y;
            r[v].x -= al[0] * Ap[v].x;
            r[v].y -= al[1] * Ap[v].y;
            if (dg[v] > 0 && c->mask[v] == 0) {
                nz[0] += r[v].x * r[v].x / dg[v];
                nz[1] += r[v].y * r[v].y / dg[v];
            }
        }
        be[0] = rz[0] > 0 ? nz[0] / rz[0] : 0;
        be[1] = rz[1] > 0 ? nz[1] / rz[1] : 0;
        for (v = 0; v < c->NV; v++) {
            if (c->mask[v] == 0 && dg[v] > 0) {
                p[v].x = r[v].x / dg[v] + be[0] * p[v].x;
                p[v].y = r[v].y / dg[v] + be[1] * p[v].y;
            }
        }
        rz[0] = nz[0];
        rz[1] = nz[1];
    }
    {
        size_t f = count_flips(c, x);
        if (f > 0) {
            return ust_diag_set(diag, UST_EDEGEN, "develop mesh: the barycentric start has %zu "
                                "inverted triangles (rounding: triangles too small for the "
                                "%s build next to large ones)", f,
                                sizeof(ust_real) == 4 ? "float" : "double");
        }
    }
    return UST_OK;
}

/* ---- 4. Minimisation ------------------------------------------------------------------------ */

/* The area weight of a real triangle of part area A: w, raised for triangles smaller than
 * the mean so that every triangle's relative area error counts (the p99 is over
 * triangles, not over area). */
static ust_real tri_wa(const mdev *c, ust_real A)
{
#ifdef MESH_WA_FLAT
    return c->wa;
#else
    return A < c->abar ? c->wa * usti_min(c->abar / A, WA_BOOST_MAX) : c->wa;
#endif
}

static void load_tri(const mdev *c, uint32_t t, usti_fantri f[3], ust_real *wa)
{
    const float *r = &c->ref[4 * (size_t)t];
    int k;
    for (k = 0; k < 3; k++) {
        f[k].a2 = (ust_real)r[k];
        f[k].b2 = (ust_real)r[(k + 1) % 3];
        f[k].c2 = (ust_real)r[(k + 2) % 3];
        f[k].A = (ust_real)r[3];
    }
    *wa = t < c->nt ? tri_wa(c, (ust_real)r[3]) : 0;
}

/* E(x + s d) (d may be NULL); the count of triangles that are not counter-clockwise is
 * returned, and with it the energy is not meaningful. */
static size_t energy_at(const mdev *c, const ust_vec2 *d, ust_real s, ust_real *E)
{
    usti_ksum e = {0, 0};
    size_t f = 0;
    uint32_t t;
    for (t = 0; t < c->NT; t++) {
        const uint32_t *v = &c->T3[3 * (size_t)t];
        ust_vec2 q[3];
        int k;
        if (!checked(c, t)) {
            continue;
        }
        for (k = 0; k < 3; k++) {
            q[k] = c->x[v[k]];
            if (d != NULL) {
                q[k].x += s * d[v[k]].x;
                q[k].y += s * d[v[k]].y;
            }
        }
        if (!(sarea2(q[0], q[1], q[2]) > 0)) {
            f++;
            continue;
        }
        {
            usti_fantri ft[3];
            ust_real wa, et = 0;
            load_tri(c, t, ft, &wa);
            f += (size_t)usti_dev_tri_vertex(q[0].x, q[0].y, q[1], q[2], &ft[0], wa, &et, NULL,
                                             NULL);
            usti_ksum_add(&e, et);
        }
    }
    *E = e.s;
    return f;
}

/* The gradient g (NV) of E at x; returns E. */
static ust_real gradient(const mdev *c, ust_vec2 *g)
{
    uint32_t t;
    usti_ksum e = {0, 0};
    memset(g, 0, (size_t)c->NV * sizeof(ust_vec2));
    for (t = 0; t < c->NT; t++) {
        const uint32_t *v = &c->T3[3 * (size_t)t];
        usti_fantri ft[3];
        ust_real wa, et = 0, dummy = 0;
        int k;
        if (!(c->ref[4 * (size_t)t + 3] > 0)) {
            continue;
        }
        load_tri(c, t, ft, &wa);
        for (k = 0; k < 3; k++) {
            ust_real gk[2] = {0, 0};
            ust_vec2 p = c->x[v[k]];
            (void)usti_dev_tri_vertex(p.x, p.y, c->x[v[(k + 1) % 3]], c->x[v[(k + 2) % 3]],
                                      &ft[k], wa, k == 0 ? &et : &dummy, gk, NULL);
            g[v[k]].x += gk[0];
            g[v[k]].y += gk[1];
        }
        usti_ksum_add(&e, et);
    }
    for (t = 0; t < c->NV; t++) {
        if (c->mask[t] == 2) {
            g[t].x = g[t].y = 0;
        }
    }
    return e.s;
}

/* The model Hessian of triangle t at x: MIPS stiffness coefficients cw[k] (edge opposite
 * corner k, over 4 l), the rank-one weight beta along grad l, and grad l itself. Returns
 * false for a triangle without energy. */
static bool model(const mdev *c, uint32_t t, ust_real cw[3], ust_real *beta, ust_vec2 gl[3])
{
    const uint32_t *v = &c->T3[3 * (size_t)t];
    const float *r = &c->ref[4 * (size_t)t];
    ust_vec2 q[3];
    ust_real l, S = 0, A = (ust_real)r[3], M, wa = t < c->nt ? tri_wa(c, A) : 0;
    int k;
    if (!(A > 0)) {
        return false;
    }
    for (k = 0; k < 3; k++) {
        q[k] = c->x[v[k]];
    }
    l = sarea2(q[0], q[1], q[2]);
    if (!(l > 0)) {
        return false;
    }
    for (k = 0; k < 3; k++) {
        ust_vec2 a = q[(k + 1) % 3], b = q[(k + 2) % 3];
        ust_real ck = (ust_real)r[(k + 1) % 3] + (ust_real)r[(k + 2) % 3] - (ust_real)r[k];
        S += ck * ((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
        cw[k] = ck / (4 * l);
        gl[k].x = UST_R(0.5) * (a.y - b.y);
        gl[k].y = UST_R(0.5) * (b.x - a.x);
    }
    S *= UST_R(0.5);
    M = UST_R(0.25) * S / l;
    *beta = 2 * M / (l * l) + 2 * wa / A;
    return true;
}

/* y = H p (the model cached by precond(): cw[3] and sqrt(beta); grad l from x, which the
 * conjugate gradients do not move), plus eps p; returns p . y. */
static ust_real hess_apply(const mdev *c, const fv2 *p, fv2 *y, ust_real eps)
{
    uint32_t t;
    ust_real pap = 0;
    memset(y, 0, (size_t)c->NV * sizeof(fv2));
    for (t = 0; t < c->NT; t++) {
        /* each corner's p, x and y once, in registers: y_k += sum over the edges at k of
         * cw (p_k - p_other) + s sqrt(beta) grad_k l, s = sqrt(beta) grad l . p */
        const uint32_t *v = &c->T3[3 * (size_t)t];
        const float *h = &c->hm[HM * (size_t)t];
        fv2 q0, q1, q2, e0, e1, e2;
        float sb = h[3], w0 = h[0], w1 = h[1], w2 = h[2], hx0, hy0, hx1, hy1, hx2, hy2, s;
        ust_vec2 x0, x1, x2;
        uint32_t a0 = v[0], a1 = v[1], a2 = v[2];
        if (sb == 0 && w0 == 0 && w1 == 0 && w2 == 0) {
            continue;
        }
        q0 = p[a0];
        q1 = p[a1];
        q2 = p[a2];
        x0 = c->x[a0];
        x1 = c->x[a1];
        x2 = c->x[a2];
        /* sqrt(beta) grad l at each corner (the opposite edge turned; differences taken in
         * full precision: tiny triangles far from the origin) */
        hx0 = sb * (float)(UST_R(0.5) * (x1.y - x2.y));
        hy0 = sb * (float)(UST_R(0.5) * (x2.x - x1.x));
        hx1 = sb * (float)(UST_R(0.5) * (x2.y - x0.y));
        hy1 = sb * (float)(UST_R(0.5) * (x0.x - x2.x));
        hx2 = sb * (float)(UST_R(0.5) * (x0.y - x1.y));
        hy2 = sb * (float)(UST_R(0.5) * (x1.x - x0.x));
        s = hx0 * q0.x + hy0 * q0.y + hx1 * q1.x + hy1 * q1.y + hx2 * q2.x + hy2 * q2.y;
        /* edge k joins the two corners other than k */
        e0.x = w0 * (q1.x - q2.x);
        e0.y = w0 * (q1.y - q2.y);
        e1.x = w1 * (q2.x - q0.x);
        e1.y = w1 * (q2.y - q0.y);
        e2.x = w2 * (q0.x - q1.x);
        e2.y = w2 * (q0.y - q1.y);
        y[a0].x += e2.x - e1.x + s * hx0;
        y[a0].y += e2.y - e1.y + s * hy0;
        y[a1].x += e0.x - e2.x + s * hx1;
        y[a1].y += e0.y - e2.y + s * hy1;
        y[a2].x += e1.x - e0.x + s * hx2;
        y[a2].y += e1.y - e0.y + s * hy2;
    }
    for (t = 0; t < c->NV; t++) {
        if (c->mask[t] == 2) {
            y[t].x = y[t].y = 0;
        } else {
            y[t].x += (float)eps * p[t].x;
            y[t].y += (float)eps * p[t].y;
            pap += (ust_real)(p[t].x * y[t].x + p[t].y * y[t].y);
        }
    }
    return pap;
}

/* Caches the model of every triangle (c->hm) and stores the inverse 2x2 diagonal blocks of
 * it (pre[3 v .. 3 v + 2] = xx, xy, yy); returns the mean trace. */
static ust_real precond(const mdev *c, float *pre)
{
    uint32_t t, v;
    ust_real tr = 0;
    memset(pre, 0, 3 * (size_t)c->NV * sizeof(float));
    for (t = 0; t < c->NT; t++) {
        const uint32_t *tv = &c->T3[3 * (size_t)t];
        ust_real cw[3], beta, sb;
        ust_vec2 gl[3];
        float *hc = &c->hm[HM * (size_t)t];
        int k;
        if (!model(c, t, cw, &beta, gl)) {
            memset(hc, 0, HM * sizeof(float));
            continue;
        }
        sb = usti_sqrt(beta);
        for (k = 0; k < 3; k++) {
            hc[k] = (float)cw[k];
        }
        hc[3] = (float)sb;
        for (k = 0; k < 3; k++) {
            float *b = &pre[3 * (size_t)tv[k]];
            ust_real dd = cw[(k + 1) % 3] + cw[(k + 2) % 3];
            b[0] += (float)(dd + beta * gl[k].x * gl[k].x);
            b[1] += (float)(beta * gl[k].x * gl[k].y);
            b[2] += (float)(dd + beta * gl[k].y * gl[k].y);
        }
    }
    for (v = 0; v < c->NV; v++) {
        tr += (ust_real)pre[3 * (size_t)v] + (ust_real)pre[3 * (size_t)v + 2];
    }
    tr = c->NV > 0 ? tr / (ust_real)c->NV : 1;
    for (v = 0; v < c->NV; v++) {
        float *b = &pre[3 * (size_t)v];
        ust_real a0 = (ust_real)b[0] + UST_R(1e-9) * tr, a1 = (ust_real)b[1];
        ust_real a2 = (ust_real)b[2] + UST_R(1e-9) * tr, det = a0 * a2 - a1 * a1;
        if (c->mask[v] == 2 || !(det > 0)) {
            b[0] = b[2] = (float)(c->mask[v] == 2 ? 0 : (tr > 0 ? 1 / tr : 1));
            b[1] = 0;
            continue;
        }
        b[0] = (float)(a2 / det);
        b[1] = (float)(-a1 / det);
        b[2] = (float)(a0 / det);
    }
    return tr;
}

static fv2 pmul(const float *pre, uint32_t v, fv2 r)
{
    const float *b = &pre[3 * (size_t)v];
    fv2 z;
    z.x = b[0] * r.x + b[1] * r.y;
    z.y = b[1] * r.x + b[2] * r.y;
    return z;
}

/* True when the blank x, each component scaled to its part area as the wrapper will, has
 * p99 of |A2/A3 - 1| at most tau (the nearest-rank 99th percentile: at most n - ceil(0.99 n)
 * triangles above tau). sum: ncomp (<= nv / 3) temporaries. */
static bool area_within(const mdev *c, ust_vec2 *sum, ust_real tau)
{
    uint32_t t, k;
    size_t n = 0, over = 0, rank;
    for (k = 0; k < c->ncomp; k++) {
        sum[k].x = sum[k].y = 0;
    }
    for (t = 0; t < c->nt; t++) {
        const uint32_t *v = &c->T3[3 * (size_t)t];
        ust_real A = (ust_real)c->ref[4 * (size_t)t + 3];
        if (A > 0) {
            sum[c->comp[t]].x += sarea2(c->x[v[0]], c->x[v[1]], c->x[v[2]]);
            sum[c->comp[t]].y += A;
        }
    }
    for (k = 0; k < c->ncomp; k++) {
        sum[k].x = sum[k].x > 0 ? sum[k].y / sum[k].x : 0;
    }
    for (t = 0; t < c->nt; t++) {
        const uint32_t *v = &c->T3[3 * (size_t)t];
        ust_real A = (ust_real)c->ref[4 * (size_t)t + 3];
        if (A > 0) {
            ust_real e = sum[c->comp[t]].x * sarea2(c->x[v[0]], c->x[v[1]], c->x[v[2]]) / A;
            n++;
            over += !(usti_fabs(e - 1) <= tau);
        }
    }
    rank = (size_t)usti_floor(UST_R(0.99) * (ust_real)n);
    if ((ust_real)rank < UST_R(0.99) * (ust_real)n) {
        rank++;
    }
    return over <= n - rank;
}


/* One stage of inexact Newton at area weight wa. vec: g, d (NV ust_vec2 each), then r,
 * p, Ap (NV fv2 each). True when the stage ended where it should: its accuracy goal, a
 * stationary point (no descent left, the energy no longer falling); false when it ran out
 * of iterations or no step could be accepted (the blank is then not the minimiser's, and
 * its strains can be far from the part's: the dome panel's hole came back as a star). */
static bool newton(mdev *c, ust_real wa, int iters, void *vec, float *pre)
{
    ust_vec2 *g = (ust_vec2 *)vec, *d = g + c->NV;
    fv2 *r = (fv2 *)(void *)(d + c->NV), *p = r + c->NV, *Ap = p + c->NV;
    ust_vec2 *sum = (ust_vec2 *)(void *)r; /* after the solve: per-component sums */
    int it, cgmax = MESH_CG;
    uint32_t v, t;
    bool settled = false;
    c->wa = wa;
    /* the cap of conjugate-gradient iterations grows like their need (the square root of
     * the size) above 20000 vertices, to 4x */
    if (c->NV > 20000) {
        ust_real f = usti_sqrt((ust_real)c->NV / 20000);
        cgmax = (int)((ust_real)MESH_CG * usti_min(f, UST_R(4.0)));
    }
    for (it = 0; it < iters; it++) {
        ust_real E = gradient(c, g), tr = precond(c, pre), eps = UST_R(1e-9) * tr;
        ust_real rz = 0, rz0, gd = 0, s = 1, E1 = 0;
        int cg, tries;
        bool ok = false;
        /* conjugate gradients on H d = -g */
        for (v = 0; v < c->NV; v++) {
            fv2 z;
            d[v].x = d[v].y = 0;
            r[v].x = (float)-g[v].x;
            r[v].y = (float)-g[v].y;
            z = pmul(pre, v, r[v]);
            p[v] = z;
            rz += (ust_real)(r[v].x * z.x + r[v].y * z.y);
        }
        rz0 = rz;
        if (!(rz0 > 0) || !(E > c->etiny)) {
            settled = true;
            break;
        }
        for (cg = 0; cg < cgmax; cg++) {
            ust_real pAp, al, nz = 0, be;
            pAp = hess_apply(c, p, Ap, eps);
            if (!(pAp > 0)) {
                break;
            }
            al = rz / pAp;
            for (v = 0; v < c->NV; v++) { /* Ap, used, holds the preconditioned residual */
                fv2 z;
                d[v].x += al * (ust_real)p[v].x;
                d[v].y += al * (ust_real)p[v].y;
                r[v].x -= (float)al * Ap[v].x;
                r[v].y -= (float)al * Ap[v].y;
                z = pmul(pre, v, r[v]);
                Ap[v] = z;
                nz += (ust_real)(r[v].x * z.x + r[v].y * z.y);
            }
            if (!(nz > CG_ETA * CG_ETA * rz0)) {
                break;
            }
            be = nz / rz;
            for (v = 0; v < c->NV; v++) {
                p[v].x = Ap[v].x + (float)be * p[v].x;
                p[v].y = Ap[v].y + (float)be * p[v].y;
            }
            rz = nz;
        }
        c->cgits += (uint32_t)cg;
        for (v = 0; v < c->NV; v++) {
            gd += g[v].x * d[v].x + g[v].y * d[v].y;
        }
        if (!(gd < 0)) {
            break;
        }
        /* the cap: below the first inversion of any triangle along d */
        for (t = 0; t < c->NT; t++) {
            const uint32_t *tv = &c->T3[3 * (size_t)t];
            if (!checked(c, t)) {
                continue;
            }
            s = usti_min(s, usti_dev_safe_t(c->x[tv[0]], c->x[tv[1]], c->x[tv[2]], d[tv[0]],
                                            d[tv[1]], d[tv[2]], 0));
        }
        for (tries = 0; tries < BACKTRACK && s > 0; tries++) {
            if (energy_at(c, d, s, &E1) == 0 && E1 <= E + ARMIJO * s * gd) {
                ok = true;
                break;
            }
            s *= UST_R(0.5);
        }
        if (!ok) {
            break;
        }
        for (v = 0; v < c->NV; v++) {
            c->x[v].x += s * d[v].x;
            c->x[v].y += s * d[v].y;
        }
        c->iters++;
        if (!(E - E1 > STALL_REL * E)) {
            settled = true;
            break;
        }
        /* the accuracy a blank needs: its area error within the goal, and the shear no
         * longer falling by more than MESH_GOAL_STALL of the energy per step */
        if (wa > 1 && !(E - E1 > MESH_GOAL_STALL * E) && area_within(c, sum, MESH_P99_GOAL)) {
            settled = true;
            break;
        }
    }
    return settled;
}

/* ---- The core: topology, fill, start, minimisation ---------------------------------------- */

static uint64_t c64(uint64_t bytes)
{
    if (bytes > (uint64_t)(SIZE_MAX / 4)) {
        return (uint64_t)SIZE_MAX;
    }
    return (uint64_t)ust_arena_cost((size_t)bytes);
}

/* ust_vec2 elements of the vector block: Newton's g, d (ust_vec2) and r, p, Ap (fv2), or
 * the start's three ust_vec2 vectors, whichever is larger. */
static uint64_t vec_count(uint64_t NV)
{
    uint64_t a = 2 * NV * sizeof(ust_vec2) + 3 * NV * sizeof(fv2), b = 3 * NV * sizeof(ust_vec2);
    return ((a > b ? a : b) + sizeof(ust_vec2) - 1) / sizeof(ust_vec2);
}

/* Scratch of core() for nv vertices, nt triangles and, if `holes`, at most bnd boundary
 * vertices (their virtual fill). */
static uint64_t core_scratch(uint64_t nv, uint64_t nt, uint64_t bnd, bool holes)
{
    uint64_t loops = bnd / 3 + 2, NV = nv + (holes ? loops : 0), NT = nt + (holes ? bnd : 0);
    uint64_t cap = 16, topo, keep;
    while (cap < 6 * nt) {
        cap *= 2;
    }
    topo = c64(cap * 4);
    if (c64(4 * nt) + c64(4 * nv) > topo) {
        topo = c64(4 * nt) + c64(4 * nv);
    }
    if (4 * c64(4 * nt) > topo) {
        topo = 4 * c64(4 * nt);
    }
    keep = c64(loops * sizeof(ust_real)) + (holes ? c64(12 * NT) : 0) +
           c64(loops * sizeof(ust_vec3)) + c64(16 * NT) + (holes ? c64(NV * sizeof(ust_vec2)) : 0) +
           c64(NV) + c64(vec_count(NV) * sizeof(ust_vec2)) + c64(12 * NV) +
           c64(4 * HM * NT);
    return c64(12 * nt) + (topo > keep ? topo : keep);
}

/* Develops c->tri over c->P (c->comp, c->vcomp, loop arrays: the caller's, sized as in the
 * header)
 * into xout[0 .. nv - 1], every triangle counter-clockwise. */
/* True if segments ab and cd meet anywhere other than at a shared end point (touching
 * and collinear overlap count: the test is conservative). */
static bool segments_meet(ust_vec2 a, ust_vec2 b, ust_vec2 c, ust_vec2 d)
{
    ust_real d1 = sarea2(a, b, c), d2 = sarea2(a, b, d), d3 = sarea2(c, d, a),
             d4 = sarea2(c, d, b);
    return !((d1 > 0 && d2 > 0) || (d1 < 0 && d2 < 0) || (d3 > 0 && d4 > 0) ||
             (d3 < 0 && d4 < 0)) &&
           usti_min(a.x, b.x) <= usti_max(c.x, d.x) && usti_min(c.x, d.x) <= usti_max(a.x, b.x) &&
           usti_min(a.y, b.y) <= usti_max(c.y, d.y) && usti_min(c.y, d.y) <= usti_max(a.y, b.y);
}

/* @@ MESH_PROJ_COS_MIN: the projection is the start only if every triangle keeps at least
 * this share of its area in it (the cosine of its slope to the blank plane: 60 degrees). */
#ifndef MESH_PROJ_COS_MIN
#define MESH_PROJ_COS_MIN UST_R(0.5)
#endif

/* @@ MESH_PROJ_BOUNDARY_MAX: most boundary edges of a part whose projection is tried as the
 * start (the check that its loops do not cross is quadratic in them). */
#ifndef MESH_PROJ_BOUNDARY_MAX
#define MESH_PROJ_BOUNDARY_MAX 4096u
#endif

/* True if no two boundary edges of one component of x meet other than at their shared
 * vertex. With every triangle, real and virtual, positive, such a start is
 * one-to-one: a locally injective map of a disc whose boundary is simple is injective. */
static bool loops_simple(const mdev *c, const ust_vec2 *x)
{
    uint32_t n = c->loop_start[c->nloops], i, j, li = 0, lj;
    if (n > MESH_PROJ_BOUNDARY_MAX) {
        return false;
    }
    for (i = 0; i < n; i++) {
        uint32_t i1;
        while (c->loop_start[li + 1] <= i) {
            li++;
        }
        i1 = i + 1 < c->loop_start[li + 1] ? i + 1 : c->loop_start[li];
        lj = li;
        for (j = i + 1; j < n; j++) {
            uint32_t j1;
            while (c->loop_start[lj + 1] <= j) {
                lj++;
            }
            j1 = j + 1 < c->loop_start[lj + 1] ? j + 1 : c->loop_start[lj];
            if (c->loop_comp[lj] != c->loop_comp[li]) {
                continue; /* components are laid apart afterwards */
            }
            if (j == i1 || j1 == i) {
                continue; /* neighbours along the loop share a vertex */
            }
            if (segments_meet(x[c->loop_vertex[i]], x[c->loop_vertex[i1]],
                              x[c->loop_vertex[j]], x[c->loop_vertex[j1]])) {
                return false;
            }
        }
    }
    return true;
}

/* Completes a start of the real vertices in c->x (masks set): each hole's virtual vertex
 * at the mean of its rim, free. True if the start is one-to-one: every triangle that
 * counts (the hole fans too) positive and no two boundary edges of a component crossing. */
static bool start_one_to_one(mdev *c)
{
    uint32_t k, q, vv = c->nv;
    for (k = 0; k < c->nloops; k++) {
        ust_vec2 m = {0, 0};
        uint32_t a = c->loop_start[k], b = c->loop_start[k + 1];
        if (!c->loop_hole[k]) {
            continue;
        }
        for (q = a; q < b; q++) {
            m.x += c->x[c->loop_vertex[q]].x;
            m.y += c->x[c->loop_vertex[q]].y;
        }
        c->x[vv].x = m.x / (ust_real)(b - a);
        c->x[vv].y = m.y / (ust_real)(b - a);
        c->mask[vv++] = 0;
    }
    return count_flips(c, c->x) == 0 && loops_simple(c, c->x);
}

/* The start given (x0) or the part's projection, with each hole's virtual vertex at the
 * mean of its rim: used if every triangle that counts is positive and no boundary loops
 * cross. For a shallow part the projection is near the answer; Floater's start puts the
 * outline on an ellipse, far from a rectangle's, and the minimisation may not walk back
 * within its iterations (a flat plate with a hole came back 13 mm off). */
static bool given_start(mdev *c)
{
    uint32_t v;
    for (v = 0; v < c->nv; v++) {
        if (c->x0 == NULL) {
            ust_vec2 p = usti_frame_project(c->proj, c->P[v]);
            p.x *= (ust_real)c->sigma;
            c->x[v] = p;
        } else if (c->x != c->x0) {
            c->x[v] = c->x0[v];
        }
        c->mask[v] = (unsigned char)(c->vcomp[v] == NOLINK ? 2 : 0);
    }
    if (c->x0 == NULL) {
        /* a steep wall projects to slivers that the minimisation cannot open again within
         * its iterations (a hat section's came back 46 mm short): shallow parts only */
        uint32_t t;
        for (t = 0; t < c->nt; t++) {
            const uint32_t *tv = &c->T3[3 * (size_t)t];
            ust_real A = (ust_real)c->ref[4 * (size_t)t + 3];
            if (A > 0 && !(sarea2(c->x[tv[0]], c->x[tv[1]], c->x[tv[2]]) >=
                           MESH_PROJ_COS_MIN * A)) {
                return false;
            }
        }
    }
    return start_one_to_one(c);
}

/* ---- The conformal start of a steep part ------------------------------------------------ */

/* Triangle t's frame for its conformality rows (Lévy et al. 2002, least squares conformal
 * maps): in a frame of its own plane (counter-clockwise), corner 0 at the origin, corner 1
 * on +x, all over sqrt(2 A): x1, x2, y2 into c->hm (its 4 floats per triangle are free
 * before the minimisation), and 1 in the fourth (0: degenerate, no rows). Computed once:
 * the conjugate gradients read it every iteration. */
static void lscm_frame(const mdev *c, uint32_t t)
{
    const uint32_t *tv = &c->tri[3 * (size_t)t];
    ust_vec3 a = c->P[tv[0]], e1 = usti_v3_sub(c->P[tv[1]], a), e2 = usti_v3_sub(c->P[tv[2]], a);
    ust_vec3 n = usti_v3_cross(e1, e2), f1, f2;
    ust_real l1 = usti_v3_len(e1), A2 = usti_v3_len(n), s;
    float *h = &c->hm[HM * (size_t)t];
    if (!(c->ref[4 * (size_t)t + 3] > 0) || !(l1 > 0) || !(A2 > 0)) {
        h[0] = h[1] = h[2] = h[3] = 0;
        return;
    }
    f1 = usti_v3_scale(e1, 1 / l1);
    f2 = usti_v3_scale(usti_v3_cross(n, e1), 1 / (A2 * l1));
    s = 1 / usti_sqrt(A2);
    h[0] = (float)(l1 * s);
    h[1] = (float)(usti_v3_dot(e2, f1) * s);
    h[2] = (float)(usti_v3_dot(e2, f2) * s);
    h[3] = 1;
}

/* Triangle t's rows from its cached frame: W_j = z_{j+2} - z_{j+1}; the residual
 * sum_j W_j (u_j + i v_j) is zero for a map that keeps the triangle's shape and
 * orientation. False for a degenerate triangle. */
static bool lscm_rows(const mdev *c, uint32_t t, ust_real wr[3], ust_real wi[3])
{
    const float *h = &c->hm[HM * (size_t)t];
    ust_real x1 = (ust_real)h[0], x2 = (ust_real)h[1], y2 = (ust_real)h[2];
    if (h[3] == 0) {
        return false;
    }
    wr[0] = x2 - x1;
    wi[0] = y2;
    wr[1] = -x2;
    wi[1] = -y2;
    wr[2] = x1;
    wi[2] = 0;
    return true;
}

/* y = M p, M the normal matrix of every real triangle's rows; fixed vertices' rows zero. */
static void lscm_apply(const mdev *c, const ust_vec2 *p, ust_vec2 *y)
{
    uint32_t t, j;
    memset(y, 0, (size_t)c->nv * sizeof(ust_vec2));
    for (t = 0; t < c->nt; t++) {
        const uint32_t *tv = &c->tri[3 * (size_t)t];
        ust_real wr[3], wi[3], re = 0, im = 0;
        if (!lscm_rows(c, t, wr, wi)) {
            continue;
        }
        for (j = 0; j < 3; j++) {
            re += wr[j] * p[tv[j]].x - wi[j] * p[tv[j]].y;
            im += wi[j] * p[tv[j]].x + wr[j] * p[tv[j]].y;
        }
        for (j = 0; j < 3; j++) {
            y[tv[j]].x += wr[j] * re + wi[j] * im;
            y[tv[j]].y += -wi[j] * re + wr[j] * im;
        }
    }
    for (t = 0; t < c->nv; t++) {
        if (c->mask[t] != 0) {
            y[t].x = y[t].y = 0;
        }
    }
}

/* @@ MESH_LSCM_IT_MAX: most conjugate-gradient iterations of the conformal start. */
#ifndef MESH_LSCM_IT_MAX
#define MESH_LSCM_IT_MAX 4000u
#endif

/* A start for a part too steep for its projection: the least squares conformal map, two
 * far outline vertices of each component pinned, solved by Jacobi-preconditioned
 * conjugate gradients in vec (3 nv) and dg (nv). A developable part (a bent sheet) maps
 * onto its flat pattern up to scale, which the area term then fixes. Used, like the
 * projection, only if every triangle and hole fan is positive and no boundary edges
 * cross. */
static bool lscm_start(mdev *c, const uint32_t *outl, ust_vec2 *vec, ust_real *dg)
{
    ust_vec2 *r = vec, *p = vec + c->nv, *Ap = vec + 2 * (size_t)c->nv, *x = c->x;
    ust_real rz = 0, r0, it_max;
    uint32_t t, j, k, v, it;
    for (v = 0; v < c->nv; v++) {
        x[v].x = x[v].y = 0;
        c->mask[v] = (unsigned char)(c->vcomp[v] == NOLINK ? 2 : 0);
    }
    for (k = 0; k < c->ncomp; k++) {
        uint32_t L = outl[k], a = c->loop_start[L], n = c->loop_start[L + 1] - a, q, far = 0;
        uint32_t v0 = c->loop_vertex[a];
        ust_real dm = -1;
        for (q = 1; q < n; q++) {
            ust_real dd = d2(c->P[v0], c->P[c->loop_vertex[a + q]]);
            if (dd > dm) {
                dm = dd;
                far = c->loop_vertex[a + q];
            }
        }
        if (!(dm > 0)) {
            return false;
        }
        c->mask[v0] = c->mask[far] = 1;
        x[far].x = usti_sqrt(dm);
    }
    /* preconditioner: the diagonal of M */
    memset(dg, 0, (size_t)c->nv * sizeof(ust_real));
    for (t = 0; t < c->nt; t++) {
        lscm_frame(c, t);
    }
    for (t = 0; t < c->nt; t++) {
        const uint32_t *tv = &c->tri[3 * (size_t)t];
        ust_real wr[3], wi[3];
        if (lscm_rows(c, t, wr, wi)) {
            for (j = 0; j < 3; j++) {
                dg[tv[j]] += wr[j] * wr[j] + wi[j] * wi[j];
            }
        }
    }
    /* r = -M x (the pins' pull), p = r / dg */
    lscm_apply(c, x, Ap);
    for (v = 0; v < c->nv; v++) {
        r[v].x = -Ap[v].x;
        r[v].y = -Ap[v].y;
        if (c->mask[v] != 0 || !(dg[v] > 0)) {
            r[v].x = r[v].y = 0;
            p[v].x = p[v].y = 0;
            continue;
        }
        p[v].x = r[v].x / dg[v];
        p[v].y = r[v].y / dg[v];
        rz += r[v].x * p[v].x + r[v].y * p[v].y;
    }
    r0 = rz;
    it_max = usti_min((ust_real)MESH_LSCM_IT_MAX, 40 * usti_sqrt((ust_real)c->nv) + 200);
    for (it = 0; (ust_real)it < it_max && rz > r0 * UST_R(1e-16) && rz > 0; it++) {
        ust_real pAp = 0, al, nz = 0, be;
        lscm_apply(c, p, Ap);
        for (v = 0; v < c->nv; v++) {
            pAp += p[v].x * Ap[v].x + p[v].y * Ap[v].y;
        }
        if (!(pAp > 0)) {
            break;
        }
        al = rz / pAp;
        for (v = 0; v < c->nv; v++) {
            x[v].x += al * p[v].x;
            x[v].y += al * p[v].y;
            r[v].x -= al * Ap[v].x;
            r[v].y -= al * Ap[v].y;
            if (c->mask[v] == 0 && dg[v] > 0) {
                nz += (r[v].x * r[v].x + r[v].y * r[v].y) / dg[v];
            }
        }
        be = nz / rz;
        for (v = 0; v < c->nv; v++) {
            if (c->mask[v] == 0 && dg[v] > 0) {
                p[v].x = r[v].x / dg[v] + be * p[v].x;
                p[v].y = r[v].y / dg[v] + be * p[v].y;
            }
        }
        rz = nz;
    }
    for (v = 0; v < c->nv; v++) {
        if (!usti_isfinite(x[v].x) || !usti_isfinite(x[v].y)) {
            return false;
        }
        c->mask[v] = (unsigned char)(c->vcomp[v] == NOLINK ? 2 : 0);
    }
    /* each component to its part area about its pin at the origin: the pins' chord is not
     * their distance in the blank, and a start at the right size is one the minimisation
     * need not grow (it sheared the bent brackets doing so) */
    for (k = 0; k < c->ncomp; k++) { /* blank and part area (ncomp <= nv / 3) */
        Ap[k].x = Ap[k].y = 0;
    }
    for (t = 0; t < c->nt; t++) {
        const uint32_t *tv = &c->tri[3 * (size_t)t];
        if (c->ref[4 * (size_t)t + 3] > 0) {
            Ap[c->comp[t]].x += sarea2(x[tv[0]], x[tv[1]], x[tv[2]]);
            Ap[c->comp[t]].y += (ust_real)c->ref[4 * (size_t)t + 3];
        }
    }
    for (k = 0; k < c->ncomp; k++) {
        if (!(Ap[k].x > 0) || !(Ap[k].y > 0)) {
            return false;
        }
        Ap[k].x = usti_sqrt(Ap[k].y / Ap[k].x);
    }
    for (v = 0; v < c->nv; v++) {
        if (c->vcomp[v] != NOLINK) {
            x[v].x *= Ap[c->vcomp[v]].x;
            x[v].y *= Ap[c->vcomp[v]].x;
        }
    }
    return start_one_to_one(c);
}

static ust_status core(mdev *c, ust_vec2 *xout, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mk = ust_arena_save(scratch);
    uint32_t *opp, *best, t, k, q, vt, vv;
    ust_real *llen, *carea;
    float *pre;
    ust_vec2 *vec;
    ust_status st;
    size_t f;
    opp = UST_NEW(scratch, uint32_t, 3 * (size_t)c->nt);
    if (opp == NULL) {
        st = ust_arena_oom(scratch, diag, "develop mesh: topology");
        goto done;
    }
    st = topology(c, opp, scratch, diag);
    if (st != UST_OK) {
        goto done;
    }
    llen = UST_NEW(scratch, ust_real, c->nloops);
    /* the adjacency is done with: its 12 bytes per triangle hold the components' areas and
     * outlines (ncomp <= nt) */
    carea = (ust_real *)(void *)opp;
    best = (uint32_t *)(void *)(carea + c->ncomp);
    if (llen == NULL) {
        st = ust_arena_oom(scratch, diag, "develop mesh: loops");
        goto done;
    }
    choose_outlines(c, llen, best);
    if (c->nholes > 0 && !c->holes_ok) {
        st = ust_diag_set(diag, UST_EDEGEN, "develop mesh: %u holes in a grid",
                          (unsigned)c->nholes);
        goto done;
    }
    c->NV = c->nv + c->nholes;
    c->NT = c->nt;
    for (k = 0; k < c->nloops; k++) {
        if (c->loop_hole[k]) {
            c->NT += c->loop_start[k + 1] - c->loop_start[k];
        }
    }
    /* without holes the caller's triangles and output serve as they are */
    c->T3 = c->nholes > 0 ? UST_NEW(scratch, uint32_t, 3 * (size_t)c->NT)
                          : (uint32_t *)(uintptr_t)c->tri;
    c->VP = UST_NEW(scratch, ust_vec3, c->nholes + 1);
    c->ref = UST_NEW(scratch, float, 4 * (size_t)c->NT);
    c->x = c->nholes > 0 ? UST_NEW(scratch, ust_vec2, c->NV) : xout;
    c->mask = UST_NEW(scratch, unsigned char, c->NV);
    vec = UST_NEW(scratch, ust_vec2, (size_t)vec_count(c->NV));
    pre = UST_NEW(scratch, float, 3 * (size_t)c->NV);
    c->hm = UST_NEW(scratch, float, HM * (size_t)c->NT);
    if (c->hm == NULL || c->T3 == NULL || c->VP == NULL || c->ref == NULL || c->x == NULL ||
        c->mask == NULL || vec == NULL || pre == NULL) {
        st = ust_arena_oom(scratch, diag, "develop mesh: minimisation");
        goto done;
    }
    if (c->nholes > 0) {
        memcpy(c->T3, c->tri, 3 * (size_t)c->nt * sizeof(uint32_t));
    }
    /* holes: a virtual vertex at the centroid and a fan across every rim edge */
    vt = c->nt;
    vv = c->nv;
    for (k = 0; k < c->nloops; k++) {
        uint32_t a = c->loop_start[k], b = c->loop_start[k + 1];
        ust_vec3 s = usti_v3(0, 0, 0);
        if (!c->loop_hole[k]) {
            continue;
        }
        for (q = a; q < b; q++) {
            s = usti_v3_add(s, c->P[c->loop_vertex[q]]);
        }
        c->VP[vv - c->nv] = usti_v3_scale(s, UST_R(1.0) / (ust_real)(b - a));
        for (q = a; q < b; q++) {
            uint32_t *tv = &c->T3[3 * (size_t)vt++];
            tv[0] = c->loop_vertex[q + 1 < b ? q + 1 : a];
            tv[1] = c->loop_vertex[q];
            tv[2] = vv;
        }
        vv++;
    }
    for (k = 0; k < c->ncomp; k++) {
        carea[k] = 0;
    }
    for (t = 0; t < c->NT; t++) {
        set_ref(c, t);
        if (t < c->nt) {
            carea[c->comp[t]] += (ust_real)c->ref[4 * (size_t)t + 3];
        }
    }
    for (k = 0; k < c->ncomp; k++) {
        if (!(carea[k] > 0)) {
            st = ust_diag_set(diag, UST_EDEGEN, "develop mesh: component %u has no area (every "
                              "triangle degenerate)", (unsigned)k);
            goto done;
        }
    }
    c->etiny = 0;
    for (k = 0; k < c->ncomp; k++) {
        c->etiny += carea[k];
    }
    c->abar = c->etiny / (ust_real)c->nt;
    c->etiny *= ETINY_REL;
    st = UST_EDEGEN;
    if ((c->x0 != NULL || c->proj != NULL) && given_start(c)) {
        st = UST_OK;
    } else if (c->proj != NULL && lscm_start(c, best, vec, (ust_real *)(void *)pre)) {
        st = UST_OK;
    }
    if (st != UST_OK) {
        /* its temporaries in the model cache and the preconditioner, unused yet */
        st = tutte(c, best, llen, carea, vec, c->hm, (ust_real *)(void *)pre, diag);
    }
    if (st != UST_OK) {
        goto done;
    }
    c->iters = 0;
    (void)newton(c, MESH_W0, MESH_IT0, vec, pre); /* the shape stage: a start for the next */
    c->settled = newton(c, MESH_W1, MESH_IT1, vec, pre);
    f = count_flips(c, c->x);
    if (f > 0) { /* every accepted step was checked: this cannot happen */
        st = ust_diag_set(diag, UST_ERANGE, "develop mesh: %zu triangles inverted", f);
        goto done;
    }
    for (t = 0; t < c->nv; t++) {
        if (!usti_isfinite(c->x[t].x) || !usti_isfinite(c->x[t].y)) {
            st = ust_diag_set(diag, UST_ERANGE, "develop mesh: diverged at vertex %u",
                              (unsigned)t);
            goto done;
        }
    }
    if (c->x != xout) {
        memcpy(xout, c->x, (size_t)c->nv * sizeof(ust_vec2));
    }
    st = UST_OK;
done:
    ust_arena_restore(scratch, mk);
    return st;
}

/* ---- The public mesh development ---------------------------------------------------------- */

static uint64_t loops_cap(uint64_t nv)
{
    return nv / 3 + 2;
}

size_t ust_develop_mesh_out_size(uint32_t vertex_count, uint32_t triangle_count)
{
    uint64_t nv = vertex_count, nt = triangle_count, s;
    if (nv < 3 || nt < 1 || nv > UST_MESH_DEVELOP_MAX || nt > UST_MESH_DEVELOP_MAX) {
        return 0;
    }
    s = c64(nv * sizeof(ust_vec2)) + c64(4 * nt) + c64(4 * loops_cap(nv)) + c64(4 * nv) +
        c64(4 * loops_cap(nv)) + c64(loops_cap(nv));
    return s > (uint64_t)(SIZE_MAX / 2) ? 0 : (size_t)s;
}

/* The wrapper's own temporaries besides core(): per-component sums and the statistics. */
static uint64_t wrap_scratch(uint64_t nv, uint64_t nt)
{
    (void)nv;
    return c64(nt * 12 * sizeof(ust_real)) + c64(4 * nt) + c64(256 * 4);
}

size_t ust_develop_mesh_scratch_size(uint32_t vertex_count, uint32_t triangle_count)
{
    uint64_t nv = vertex_count, nt = triangle_count, a, b;
    if (nv < 3 || nt < 1 || nv > UST_MESH_DEVELOP_MAX || nt > UST_MESH_DEVELOP_MAX) {
        return 0;
    }
    a = core_scratch(nv, nt, nv, true);
    b = wrap_scratch(nv, nt);
    a = c64(4 * nv) + (a > b ? a : b);
    return a > (uint64_t)(SIZE_MAX / 2) ? 0 : (size_t)a;
}

enum { K_A3 = 0, K_A2, K_CPX, K_CPY, K_CQX, K_CQY, K_N, K_SXX, K_SXY, K_MINX, K_MINY, K_MAXX };
#define KW 12

ust_status ust_develop_mesh(const ust_mesh *mesh, const ust_develop_opts *o, ust_mesh_blank *b,
                            ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo, ms;
    mdev c;
    usti_frame fr;
    uint32_t nv, nt, t, v, k;
    ust_vec2 *pos;
    ust_real *ks, sproj = 0, a3 = 0, mean, emax = 0, p99 = 0, gap = 0, xoff = 0;
    usti_ksum k3 = {0, 0}, k2 = {0, 0};
    float *err;
    size_t nerr = 0, nflip = 0;
    int sigma;
    ust_status st;
    ust_vec2 bmin, bmax;
    if (mesh == NULL || o == NULL || b == NULL || out == NULL || scratch == NULL ||
        out == scratch) {
        return ust_diag_set(diag, UST_EINVAL, "develop mesh: NULL argument or out == scratch");
    }
    nv = mesh->vertex_count;
    nt = mesh->triangle_count;
    if (mesh->pos == NULL || mesh->tri == NULL || nv < 3 || nt < 1 ||
        nv > UST_MESH_DEVELOP_MAX || nt > UST_MESH_DEVELOP_MAX) {
        return ust_diag_set(diag, UST_EINVAL, "develop mesh: a mesh needs positions, triangles, "
                            "3 to %u vertices and 1 to %u triangles (has %u, %u)",
                            (unsigned)UST_MESH_DEVELOP_MAX, (unsigned)UST_MESH_DEVELOP_MAX,
                            (unsigned)nv, (unsigned)nt);
    }
    if (o->method == UST_DEVELOP_THESIS) {
        return ust_diag_set(diag, UST_EUNSUP, "develop mesh: the thesis method marches over a "
                            "grid's rows and columns; a mesh is developed by the robust method "
                            "only");
    }
    if (o->method != UST_DEVELOP_ROBUST) {
        return ust_diag_set(diag, UST_EINVAL, "develop mesh: unknown method %d", (int)o->method);
    }
    st = usti_develop_frame(o->direction, &fr, diag);
    if (st != UST_OK) {
        return st;
    }
    for (v = 0; v < nv; v++) {
        ust_vec3 p = mesh->pos[v];
        if (!usti_isfinite(p.x) || !usti_isfinite(p.y) || !usti_isfinite(p.z)) {
            return ust_diag_set(diag, UST_ERANGE, "develop mesh: vertex %u is not finite",
                                (unsigned)v);
        }
    }
    for (t = 0; t < nt; t++) {
        const uint32_t *tv = &mesh->tri[3 * (size_t)t];
        ust_vec3 A, B, C, n;
        if (tv[0] >= nv || tv[1] >= nv || tv[2] >= nv) {
            return ust_diag_set(diag, UST_EINVAL, "develop mesh: triangle %u names a vertex "
                                "beyond %u", (unsigned)t, (unsigned)nv);
        }
        if (tv[0] == tv[1] || tv[1] == tv[2] || tv[2] == tv[0]) {
            return ust_diag_set(diag, UST_EDEGEN, "develop mesh: triangle %u repeats vertex %u",
                                (unsigned)t, (unsigned)(tv[0] == tv[1] ? tv[0] : tv[2]));
        }
        A = mesh->pos[tv[0]];
        B = mesh->pos[tv[1]];
        C = mesh->pos[tv[2]];
        n = usti_v3_cross(usti_v3_sub(B, A), usti_v3_sub(C, A));
        usti_ksum_add(&k3, UST_R(0.5) * usti_v3_len(n));
        sproj += usti_v3_dot(n, fr.d);
    }
    mean = k3.s / (ust_real)nt;
    if (!(mean > 0) || !usti_isfinite(mean)) {
        return ust_diag_set(diag, UST_EDEGEN, "develop mesh: the mesh has no area");
    }
    sigma = sproj < 0 ? -1 : 1;
    memset(&c, 0, sizeof c);
    c.nv = nv;
    c.nt = nt;
    c.P = mesh->pos;
    c.tri = mesh->tri;
    c.degen = mean * UST_DEVELOP_DEGEN_REL;
    c.holes_ok = true;
    c.proj = &fr;
    c.sigma = sigma;
    mo = ust_arena_save(out);
    ms = ust_arena_save(scratch);
    pos = UST_NEW(out, ust_vec2, nv);
    c.comp = UST_NEW(out, uint32_t, nt);
    c.loop_start = UST_NEW(out, uint32_t, (size_t)loops_cap(nv));
    c.loop_vertex = UST_NEW(out, uint32_t, nv);
    c.loop_comp = UST_NEW(out, uint32_t, (size_t)loops_cap(nv));
    c.loop_hole = UST_NEW(out, unsigned char, (size_t)loops_cap(nv));
    if (pos == NULL || c.comp == NULL || c.loop_start == NULL || c.loop_vertex == NULL ||
        c.loop_comp == NULL || c.loop_hole == NULL) {
        st = ust_arena_oom(out, diag, "develop mesh: blank");
        goto fail;
    }
    c.vcomp = UST_NEW(scratch, uint32_t, nv);
    if (c.vcomp == NULL) {
        st = ust_arena_oom(scratch, diag, "develop mesh: topology");
        goto fail;
    }
    st = core(&c, pos, scratch, diag);
    if (st != UST_OK) {
        goto fail;
    }
    ks = UST_NEW(scratch, ust_real, (size_t)c.ncomp * KW);
    err = UST_NEW(scratch, float, nt);
    if (ks == NULL || err == NULL) {
        st = ust_arena_oom(scratch, diag, "develop mesh: statistics");
        goto fail;
    }
    memset(ks, 0, (size_t)c.ncomp * KW * sizeof(ust_real));
    /* per component: exact-area scale, the mirror, then the fit onto the projection */
    for (t = 0; t < nt; t++) {
        const uint32_t *tv = &mesh->tri[3 * (size_t)t];
        ust_real A = area3(mesh->pos[tv[0]], mesh->pos[tv[1]], mesh->pos[tv[2]]);
        ust_real *K = &ks[(size_t)c.comp[t] * KW];
        if (A > c.degen) {
            K[K_A3] += A;
            K[K_A2] += sarea2(pos[tv[0]], pos[tv[1]], pos[tv[2]]);
        }
    }
    for (v = 0; v < nv; v++) {
        ust_real *K, sc;
        ust_vec2 q;
        if (c.vcomp[v] == NOLINK) {
            continue;
        }
        K = &ks[(size_t)c.vcomp[v] * KW];
        sc = K[K_A2] > 0 ? usti_sqrt(K[K_A3] / K[K_A2]) : 1;
        pos[v].x *= sc * (ust_real)sigma;
        pos[v].y *= sc;
        q = usti_frame_project(&fr, mesh->pos[v]);
        K[K_CPX] += pos[v].x;
        K[K_CPY] += pos[v].y;
        K[K_CQX] += q.x;
        K[K_CQY] += q.y;
        K[K_N] += 1;
    }
    for (v = 0; v < nv; v++) {
        ust_real *K, px, py, qx, qy;
        ust_vec2 q;
        if (c.vcomp[v] == NOLINK) {
            continue;
        }
        K = &ks[(size_t)c.vcomp[v] * KW];
        q = usti_frame_project(&fr, mesh->pos[v]);
        px = pos[v].x - K[K_CPX] / K[K_N];
        py = pos[v].y - K[K_CPY] / K[K_N];
        qx = q.x - K[K_CQX] / K[K_N];
        qy = q.y - K[K_CQY] / K[K_N];
        K[K_SXX] += px * qx + py * qy;
        K[K_SXY] += px * qy - py * qx;
    }
    for (k = 0; k < c.ncomp; k++) {
        ust_real *K = &ks[(size_t)k * KW];
        ust_real th = (K[K_SXX] == 0 && K[K_SXY] == 0) ? 0 : usti_atan2(K[K_SXY], K[K_SXX]);
        K[K_SXX] = usti_cos(th); /* from here: cos, sin of the turn */
        K[K_SXY] = usti_sin(th);
        K[K_MINX] = K[K_MINY] = UST_REAL_MAX;
        K[K_MAXX] = -UST_REAL_MAX;
    }
    for (v = 0; v < nv; v++) {
        ust_real *K, px, py;
        if (c.vcomp[v] == NOLINK) {
            pos[v].x = pos[v].y = 0;
            continue;
        }
        K = &ks[(size_t)c.vcomp[v] * KW];
        px = pos[v].x - K[K_CPX] / K[K_N];
        py = pos[v].y - K[K_CPY] / K[K_N];
        pos[v].x = K[K_CQX] / K[K_N] + K[K_SXX] * px - K[K_SXY] * py;
        pos[v].y = K[K_CQY] / K[K_N] + K[K_SXY] * px + K[K_SXX] * py;
        K[K_MINX] = usti_min(K[K_MINX], pos[v].x);
        K[K_MINY] = usti_min(K[K_MINY], pos[v].y);
        K[K_MAXX] = usti_max(K[K_MAXX], pos[v].x);
        gap = usti_max(gap, K[K_MAXX] - K[K_MINX]);
    }
    /* side by side: the first component stays under the punch, the others follow along +x
     * at a gap of a twentieth of the widest, their lowest points level with the first's */
    gap *= UST_R(0.05);
    for (k = 1; k < c.ncomp; k++) {
        ust_real *K = &ks[(size_t)k * KW], *P0 = &ks[(size_t)(k - 1) * KW];
        xoff = P0[K_MAXX] + gap - K[K_MINX];
        K[K_CPX] = xoff;                      /* the shift of this component */
        K[K_CPY] = ks[K_MINY] - K[K_MINY];
        K[K_MINX] += xoff;
        K[K_MAXX] += xoff;
    }
    for (v = 0; v < nv; v++) {
        const ust_real *K;
        if (c.vcomp[v] == NOLINK || c.vcomp[v] == 0) {
            continue;
        }
        K = &ks[(size_t)c.vcomp[v] * KW];
        pos[v].x += K[K_CPX];
        pos[v].y += K[K_CPY];
    }
    /* figures */
    for (t = 0; t < nt; t++) {
        const uint32_t *tv = &mesh->tri[3 * (size_t)t];
        ust_real A = area3(mesh->pos[tv[0]], mesh->pos[tv[1]], mesh->pos[tv[2]]), A2, e;
        if (!(A > c.degen)) {
            continue;
        }
        A2 = (ust_real)sigma * sarea2(pos[tv[0]], pos[tv[1]], pos[tv[2]]);
        a3 += A;
        usti_ksum_add(&k2, A2);
        nflip += A2 <= 0;
        e = usti_fabs(A2 / A - 1);
        emax = usti_max(emax, e);
        err[nerr++] = (float)e;
    }
    if (nerr > 0) {
        uint32_t *hist = UST_NEW(scratch, uint32_t, 256);
        if (hist == NULL) {
            st = ust_arena_oom(scratch, diag, "develop mesh: statistics");
            goto fail;
        }
        p99 = usti_develop_p99(err, nerr, hist);
    }
    if (nflip > 0) { /* core() checked every triangle: cannot happen */
        st = ust_diag_set(diag, UST_ERANGE, "develop mesh: %zu triangles flipped", nflip);
        goto fail;
    }
    if (!(p99 <= UST_DEVELOP_MESH_P99_MAX)) {
        st = ust_diag_set(diag, UST_ERANGE, "develop mesh: the minimisation did not converge: "
                          "1 %% of the triangles are off their part area by more than %g %% "
                          "(at most %g %% is a blank)", (double)(100 * p99),
                          (double)(100 * UST_DEVELOP_MESH_P99_MAX));
        goto fail;
    }
    bmin.x = bmin.y = UST_REAL_MAX;
    bmax.x = bmax.y = -UST_REAL_MAX;
    for (v = 0; v < nv; v++) {
        if (c.vcomp[v] != NOLINK) {
            bmin.x = usti_min(bmin.x, pos[v].x);
            bmin.y = usti_min(bmin.y, pos[v].y);
            bmax.x = usti_max(bmax.x, pos[v].x);
            bmax.y = usti_max(bmax.y, pos[v].y);
        }
    }
    /* loops: outlines counter-clockwise in the blank, holes clockwise (traced with the part
     * on their left; a mirrored blank turns them round) */
    if (sigma < 0) {
        for (k = 0; k < c.nloops; k++) {
            uint32_t lo = c.loop_start[k], hi = c.loop_start[k + 1] - 1;
            while (lo < hi) {
                uint32_t tmp = c.loop_vertex[lo];
                c.loop_vertex[lo++] = c.loop_vertex[hi];
                c.loop_vertex[hi--] = tmp;
            }
        }
    }
    ust_arena_restore(scratch, ms);
    memset(b, 0, sizeof *b);
    b->vertex_count = nv;
    b->triangle_count = nt;
    b->pos = pos;
    b->component = c.comp;
    b->components = c.ncomp;
    b->loop_count = c.nloops;
    b->holes = c.nholes;
    b->loop_start = c.loop_start;
    b->loop_vertex = c.loop_vertex;
    b->loop_component = c.loop_comp;
    b->loop_hole = c.loop_hole;
    b->area_3d = a3;
    b->area_2d = k2.s;
    b->area_diff_pct = 100 * (k2.s - a3) / a3;
    b->bbox_min = bmin;
    b->bbox_max = bmax;
    b->tri_err_p99 = p99;
    b->tri_err_max = emax;
    b->flipped_triangles = nflip;
    b->iterations = c.iters;
    b->cg_iterations = c.cgits;
    b->converged = c.settled;
    return UST_OK;
fail:
    ust_arena_restore(scratch, ms);
    ust_arena_restore(out, mo);
    return st;
}

/* ---- The fold-free guarantee of grids ------------------------------------------------------ */


/* The grid as a mesh: two triangles per cell through the weld representatives, those with
 * a repeated corner (a welded pole or seam makes them empty) left out.
 * TODO(mesh helper): switch to ust_mesh_from_grid once merged. */
static uint32_t grid_triangles(const ust_grid *g, uint32_t w, uint32_t *tri)
{
    uint32_t m = g->m, n = g->n, i, j, nt = 0, k;
    for (i = 0; i + 1 < m; i++) {
        for (j = 0; j + 1 < n; j++) {
            uint32_t a = (uint32_t)usti_dev_rep(w, m, n, i, j);
            uint32_t b = (uint32_t)usti_dev_rep(w, m, n, i + 1, j);
            uint32_t q = (uint32_t)usti_dev_rep(w, m, n, i + 1, j + 1);
            uint32_t d = (uint32_t)usti_dev_rep(w, m, n, i, j + 1);
            uint32_t tv[2][3];
            tv[0][0] = a, tv[0][1] = b, tv[0][2] = q;
            tv[1][0] = a, tv[1][1] = q, tv[1][2] = d;
            for (k = 0; k < 2; k++) {
                if (tv[k][0] != tv[k][1] && tv[k][1] != tv[k][2] && tv[k][2] != tv[k][0]) {
                    tri[3 * (size_t)nt] = tv[k][0];
                    tri[3 * (size_t)nt + 1] = tv[k][1];
                    tri[3 * (size_t)nt + 2] = tv[k][2];
                    nt++;
                }
            }
        }
    }
    return nt;
}

/* Flipped triangles and the p99 of |A2/A3 - 1| of blank x after the exact-area scale (the
 * mesh's triangles; degenerate ones, 3D area at or below tol, left out). err: nt floats,
 * hist: 256 words. */
static ust_real grid_faults(const ust_grid *g, const uint32_t *tri, uint32_t nt,
                            const ust_vec2 *x, ust_real tol, size_t *flips, float *err,
                            uint32_t *hist)
{
    ust_real a3 = 0, a2 = 0, s;
    uint32_t t;
    size_t ne = 0;
    *flips = 0;
    for (t = 0; t < nt; t++) {
        const uint32_t *v = &tri[3 * (size_t)t];
        ust_real A = area3(g->pos[v[0]], g->pos[v[1]], g->pos[v[2]]);
        if (A > tol) {
            ust_real l = sarea2(x[v[0]], x[v[1]], x[v[2]]);
            a3 += A;
            a2 += l;
            *flips += !(l > 0);
        }
    }
    s = a2 > 0 ? a3 / a2 : 1;
    for (t = 0; t < nt; t++) {
        const uint32_t *v = &tri[3 * (size_t)t];
        ust_real A = area3(g->pos[v[0]], g->pos[v[1]], g->pos[v[2]]);
        if (A > tol) {
            ust_real e = usti_fabs(s * sarea2(x[v[0]], x[v[1]], x[v[2]]) / A - 1);
            err[ne++] = usti_isfinite(e) ? (float)usti_min(e, UST_R(1e30)) : (float)1e30;
        }
    }
    return usti_develop_p99(err, ne, hist);
}

/* A fold-free start for a grid without welds: the tensor grid of the mean arc lengths of
 * its rows and columns (every cell a rectangle). False if a row or column has no length. */
static bool tensor_start(const ust_grid *g, ust_vec2 *x)
{
    uint32_t m = g->m, n = g->n, i, j;
    ust_real X = 0, Y = 0;
    for (i = 0; i < m; i++) {
        ust_real d = 0;
        if (i > 0) {
            for (j = 0; j < n; j++) {
                d += usti_sqrt(d2(g->pos[(size_t)i * n + j], g->pos[(size_t)(i - 1) * n + j]));
            }
            if (!(d > 0)) {
                return false;
            }
            X += d / (ust_real)n;
        }
        for (j = 0; j < n; j++) {
            x[(size_t)i * n + j].x = X;
        }
    }
    for (j = 0; j < n; j++) {
        ust_real d = 0;
        if (j > 0) {
            for (i = 0; i < m; i++) {
                d += usti_sqrt(d2(g->pos[(size_t)i * n + j], g->pos[(size_t)i * n + j - 1]));
            }
            if (!(d > 0)) {
                return false;
            }
            Y += d / (ust_real)m;
        }
        for (i = 0; i < m; i++) {
            x[(size_t)i * n + j].y = Y;
        }
    }
    return true;
}

size_t usti_develop_repair_scratch_size(uint32_t m, uint32_t n)
{
    uint64_t N = (uint64_t)m * n, T = 2 * (uint64_t)(m - 1) * (n - 1), B = 2 * ((uint64_t)m + n);
    uint64_t f = c64(4 * T) + c64(256 * 4), s;
    s = c64(4 * T) + c64(4 * (B / 3 + 2)) + c64(4 * B) + c64(4 * (B / 3 + 2)) + c64(B / 3 + 2) +
        c64(4 * N) + core_scratch(N, T, B, false);
    s = c64(12 * T) + c64(N * sizeof(ust_vec2)) + (s > f ? s : f);
    return s > (uint64_t)(SIZE_MAX / 2) ? 0 : (size_t)s;
}

ust_status usti_develop_repair(const ust_grid *g, uint32_t welds, ust_vec2 *pos, int sigma,
                               size_t flips, ust_real p99, bool *repaired, ust_arena *scratch,
                               ust_diag *diag)
{
    ust_arena_mark mk = ust_arena_save(scratch), m2;
    uint32_t m = g->m, n = g->n, i, j, nt, *tri;
    size_t N = (size_t)m * n, T = 2 * (size_t)(m - 1) * (n - 1), f2, v;
    size_t B = 2 * ((size_t)m + n);
    ust_real tol = 0, p2;
    ust_vec2 *x;
    float *err;
    uint32_t *hist;
    mdev c;
    ust_status st;
    *repaired = false;
    tri = UST_NEW(scratch, uint32_t, 3 * T);
    x = UST_NEW(scratch, ust_vec2, N);
    m2 = ust_arena_save(scratch);
    if (tri == NULL || x == NULL) {
        ust_arena_restore(scratch, mk);
        return ust_arena_oom(scratch, diag, "develop: fold-free method");
    }
    nt = grid_triangles(g, welds, tri);
    for (i = 0; i + 1 < m; i++) { /* the framework's degenerate threshold */
        for (j = 0; j + 1 < n; j++) {
            size_t a = (size_t)i * n + j;
            tol += area3(g->pos[a], g->pos[a + n], g->pos[a + n + 1]) +
                   area3(g->pos[a], g->pos[a + n + 1], g->pos[a + 1]);
        }
    }
    tol = tol / (ust_real)T * UST_DEVELOP_DEGEN_REL;
    memset(&c, 0, sizeof c);
    c.nv = (uint32_t)N;
    c.nt = nt;
    c.P = g->pos;
    c.tri = tri;
    c.degen = tol;
    if (flips == 0) { /* the start: the blank itself, seen from the part's side */
        for (v = 0; v < N; v++) {
            x[v].x = (ust_real)sigma * pos[v].x;
            x[v].y = pos[v].y;
        }
        c.x0 = x;
    } else {
        c.x0 = welds == 0 && tensor_start(g, x) ? x : NULL;
    }
    c.comp = UST_NEW(scratch, uint32_t, nt);
    c.loop_start = UST_NEW(scratch, uint32_t, B / 3 + 2);
    c.loop_vertex = UST_NEW(scratch, uint32_t, B);
    c.loop_comp = UST_NEW(scratch, uint32_t, B / 3 + 2);
    c.loop_hole = UST_NEW(scratch, unsigned char, B / 3 + 2);
    c.vcomp = UST_NEW(scratch, uint32_t, N);
    if (c.comp == NULL || c.loop_start == NULL || c.loop_vertex == NULL ||
        c.loop_comp == NULL || c.loop_hole == NULL || c.vcomp == NULL) {
        ust_arena_restore(scratch, mk);
        return ust_arena_oom(scratch, diag, "develop: fold-free method");
    }
    st = core(&c, x, scratch, diag);
    if (st != UST_OK) {
        char why[UST_DIAG_MSG_MAX];
        ust_arena_restore(scratch, mk);
        if (st == UST_ENOMEM || diag == NULL) {
            return st;
        }
        memcpy(why, diag->msg, sizeof why);
        why[sizeof why - 1] = 0;
        if (flips == 0) { /* the polish failed: the robust blank stands */
            ust_diag_clear(diag);
            return UST_OK;
        }
        return ust_diag_set(diag, st, "develop: the robust method left %zu flipped triangles, "
                            "and the fold-free method failed: %s", flips, why);
    }
    ust_arena_restore(scratch, m2); /* core's and the loops' memory: err and hist again */
    err = UST_NEW(scratch, float, T);
    hist = UST_NEW(scratch, uint32_t, 256);
    if (err == NULL || hist == NULL) {
        ust_arena_restore(scratch, mk);
        return ust_arena_oom(scratch, diag, "develop: fold-free check");
    }
    p2 = grid_faults(g, tri, nt, x, tol, &f2, err, hist);
    if (flips > 0 || (f2 == 0 && p2 < p99)) {
        for (v = 0; v < N; v++) {
            pos[v] = x[usti_dev_rep(welds, m, n, (uint32_t)(v / n), (uint32_t)(v % n))];
        }
        *repaired = true;
    }
    ust_arena_restore(scratch, mk);
    return UST_OK;
}
