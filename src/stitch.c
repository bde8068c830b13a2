/* Stitching: every face tessellated, loop vertices welded across faces, topology reported.
 * SPDX-License-Identifier: MIT
 *
 * The weld looks up loop vertices in a hash grid of cell size weld (27 cells per query)
 * and merges them with union-find; the topology of the welded mesh (open edges,
 * non-manifold edges, components, boundary loops) is ust_mesh_topology_build's
 * (ust_mesh.h), the gaps are looked up among its open edges in a hash grid.
 */
#include "tess_internal.h"

#define NONE 0xffffffffu

typedef struct hgrid {
    uint32_t mask;
    uint32_t *head, *next;
    ust_real cell;
} hgrid;

static uint32_t hcell(long x, long y, long z, uint32_t mask)
{
    uint32_t h = (uint32_t)x * 73856093u ^ (uint32_t)y * 19349663u ^ (uint32_t)z * 83492791u;
    return (h ^ (h >> 15)) & mask;
}

static long cellof(ust_real v, ust_real cell)
{
    return (long)usti_floor(v / cell);
}

static ust_status hgrid_build(hgrid *g, const ust_vec3 *p, const uint32_t *ids, uint32_t n,
                              ust_real cell, ust_arena *a)
{
    uint32_t size = 64, i;
    while (size < 2 * n && size < 0x40000000u) {
        size *= 2;
    }
    g->mask = size - 1;
    g->cell = cell;
    g->head = UST_NEW(a, uint32_t, size);
    g->next = UST_NEW(a, uint32_t, n);
    if (g->head == NULL || g->next == NULL) {
        return UST_ENOMEM;
    }
    for (i = 0; i < size; i++) {
        g->head[i] = NONE;
    }
    for (i = 0; i < n; i++) {
        ust_vec3 q = p[ids[i]];
        uint32_t h = hcell(cellof(q.x, cell), cellof(q.y, cell), cellof(q.z, cell), g->mask);
        g->next[i] = g->head[h];
        g->head[h] = i;
    }
    return UST_OK;
}

static ust_real d3(ust_vec3 a, ust_vec3 b)
{
    return usti_v3_len(usti_v3_sub(a, b));
}

/* One loop-point insertion: on segment `seg` (a point index of the face's loops, the
 * segment from it to the next) at parameter t, the point `r` of the global list. */
typedef struct ins {
    uint32_t seg, r;
    ust_real t;
} ins;

/* Points of other faces' loops on the segments of face a's loops: counted (out NULL) or
 * stored. */
static uint32_t find_on_segments(uint32_t a, const usti_tess_loops *lps, const ust_vec3 *gp,
                                 const uint32_t *gface, const hgrid *g, ust_real weld,
                                 uint32_t *stamp, uint32_t *stamp_id, ins *out)
{
    const usti_tess_loops *lp = &lps[a];
    uint32_t k, i, n = 0;
    for (k = 0; k < lp->count; k++) {
        uint32_t s0 = lp->start[k], s1 = lp->start[k + 1];
        for (i = s0; i < s1; i++) {
            ust_vec3 p = lp->p[i], q = lp->p[i + 1 < s1 ? i + 1 : s0], e = usti_v3_sub(q, p);
            ust_real l2 = usti_v3_dot(e, e), len = usti_sqrt(l2);
            uint32_t steps, st;
            (*stamp_id)++;
            if (!(len > 2 * weld)) {
                continue;
            }
            steps = (uint32_t)(len / g->cell) + 1;
            for (st = 0; st <= steps; st++) {
                ust_vec3 c = usti_v3_add(p, usti_v3_scale(e, (ust_real)st / (ust_real)steps));
                long cx = cellof(c.x, g->cell), cy = cellof(c.y, g->cell), cz = cellof(c.z, g->cell);
                int dx, dy, dz;
                for (dx = -1; dx <= 1; dx++) {
                    for (dy = -1; dy <= 1; dy++) {
                        for (dz = -1; dz <= 1; dz++) {
                            uint32_t x = g->head[hcell(cx + dx, cy + dy, cz + dz, g->mask)];
                            for (; x != NONE; x = g->next[x]) {
                                ust_vec3 d;
                                ust_real t, dd;
                                if (gface[x] == a || stamp[x] == *stamp_id) {
                                    continue;
                                }
                                d = usti_v3_sub(gp[x], p);
                                t = usti_v3_dot(d, e) / l2;
                                if (!(t > 0 && t < 1)) {
                                    continue;
                                }
                                dd = usti_v3_len(usti_v3_sub(d, usti_v3_scale(e, t)));
                                if (dd > weld || d3(gp[x], p) <= weld || d3(gp[x], q) <= weld) {
                                    continue;
                                }
                                stamp[x] = *stamp_id;
                                if (out != NULL) {
                                    out[n].seg = i;
                                    out[n].r = x;
                                    out[n].t = t;
                                }
                                n++;
                            }
                        }
                    }
                }
            }
        }
    }
    return n;
}

static ust_status share_points(const ust_face *faces, uint32_t count, usti_tess_loops *lps,
                               ust_real weld, ust_arena *a)
{
    uint32_t i, k, total = 0, *gface, *ids, *stamp, stamp_id = 0;
    ust_vec3 *gp;
    hgrid g;
    ust_real cell = UST_REAL_MAX;
    ust_status s;
    for (i = 0; i < count; i++) {
        if (faces[i].status == UST_OK) {
            total += lps[i].start[lps[i].count];
        }
    }
    gp = UST_NEW(a, ust_vec3, total ? total : 1);
    gface = UST_NEW(a, uint32_t, total ? total : 1);
    ids = UST_NEW(a, uint32_t, total ? total : 1);
    stamp = (uint32_t *)ust_arena_calloc(a, total ? total : 1, sizeof(uint32_t));
    if (gp == NULL || gface == NULL || ids == NULL || stamp == NULL) {
        return UST_ENOMEM;
    }
    total = 0;
    for (i = 0; i < count; i++) {
        uint32_t n;
        if (faces[i].status != UST_OK) {
            continue;
        }
        n = lps[i].start[lps[i].count];
        for (k = 0; k < n; k++) {
            gp[total] = lps[i].p[k];
            gface[total] = i;
            ids[total] = total;
            total++;
            if (k > 0) {
                ust_real l = d3(lps[i].p[k], lps[i].p[k - 1]);
                if (l > 4 * weld && l < cell) {
                    cell = l;
                }
            }
        }
    }
    if (cell >= UST_REAL_MAX) {
        cell = 4 * weld;
    }
    cell = usti_max(cell, 4 * weld);
    s = hgrid_build(&g, gp, ids, total, cell, a);
    if (s != UST_OK) {
        return s;
    }
    for (i = 0; i < count; i++) {
        usti_tess_loops *lp = &lps[i];
        uint32_t n, nl, j, w, kk;
        ins *list;
        usti_tess_loops nw;
        if (faces[i].status != UST_OK) {
            continue;
        }
        n = find_on_segments(i, lps, gp, gface, &g, weld, stamp, &stamp_id, NULL);
        if (n == 0) {
            continue;
        }
        list = UST_NEW(a, ins, n);
        nl = lp->start[lp->count];
        nw.count = lp->count;
        nw.start = UST_NEW(a, uint32_t, (size_t)lp->count + 1);
        nw.uv = UST_NEW(a, ust_vec2, (size_t)nl + n);
        nw.p = UST_NEW(a, ust_vec3, (size_t)nl + n);
        if (list == NULL || nw.start == NULL || nw.uv == NULL || nw.p == NULL) {
            return UST_ENOMEM;
        }
        n = find_on_segments(i, lps, gp, gface, &g, weld, stamp, &stamp_id, list);
        /* Sort by (segment, t): insertion sort (runs are short and mostly in order). */
        for (j = 1; j < n; j++) {
            ins x = list[j];
            uint32_t q = j;
            while (q > 0 && (list[q - 1].seg > x.seg ||
                             (list[q - 1].seg == x.seg && list[q - 1].t > x.t))) {
                list[q] = list[q - 1];
                q--;
            }
            list[q] = x;
        }
        w = 0;
        j = 0;
        for (kk = 0; kk < lp->count; kk++) {
            uint32_t s0 = lp->start[kk], s1 = lp->start[kk + 1], pi;
            nw.start[kk] = w;
            for (pi = s0; pi < s1; pi++) {
                ust_vec2 ua = lp->uv[pi], ub = lp->uv[pi + 1 < s1 ? pi + 1 : s0];
                ust_vec3 last = lp->p[pi];
                nw.uv[w] = ua;
                nw.p[w] = last;
                w++;
                while (j < n && list[j].seg == pi) {
                    ust_vec3 r = gp[list[j].r];
                    if (d3(r, last) > weld) {
                        ust_real t = list[j].t;
                        nw.uv[w].x = ua.x + t * (ub.x - ua.x);
                        nw.uv[w].y = ua.y + t * (ub.y - ua.y);
                        nw.p[w] = r;
                        last = r;
                        w++;
                    }
                    j++;
                }
            }
        }
        nw.start[lp->count] = w;
        *lp = nw;
    }
    return UST_OK;
}

ust_status ust_stitch_size(const ust_face *faces, uint32_t count, const ust_tess_opts *o,
                           size_t *out_bytes, size_t *scratch_bytes, ust_arena *scratch,
                           ust_diag *diag)
{
    size_t ob = 0, keep = 0, build = 0, merge, np = 0;
    uint32_t i;
    for (i = 0; i < count; i++) {
        size_t a = 0, k = 0, b = 0;
        ust_status s;
        if (faces[i].status != UST_OK) {
            continue;
        }
        s = usti_tess_face_sizes(&faces[i], o, &a, &k, &b, scratch, diag);
        if (s != UST_OK) {
            return s;
        }
        ob += a;
        keep += 2 * k; /* the loops grow by the shared points: at most doubled */
        build = b > build ? b : build;
        np += k;
    }
    /* The merge copies the meshes (at most out's size) into scratch, with the weld table,
     * then the welded mesh's topology (ust_mesh_topology_build: about 75 bytes per
     * triangle, out and scratch, above the mesh's own 60). */
    merge = 3 * ob + 1024;
    *out_bytes = ob + keep / 4 + 1024; /* meshes and their loop-vertex maps */
    *scratch_bytes = keep + (build > merge ? build : merge) + np;
    return UST_OK;
}

ust_status ust_stitch_faces(const ust_face *faces, uint32_t count, const ust_tess_opts *oin,
                            ust_mesh *m, ust_stitch_report *rep, ust_arena *out,
                            ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    ust_tess_opts o;
    ust_mesh *fm;
    uint32_t **lv, *nlv, i, k, nf = 0, V = 0, T = 0, NL = 0, skipped = 0;
    ust_vec3 *pos, *nrm;
    ust_vec2 *uv;
    uint32_t *vface, *tri, *tface, *par, *lids, *rmap, nv2 = 0, nt2 = 0;
    ust_stitch_report r;
    ust_status s = UST_OK;
    ust_real weld;
    usti_tess_map *mps;
    usti_tess_loops *lps;
    double hmax = 0, minang = 180.0, maxerr = 0;
    uint32_t refined = 0;
    memset(&r, 0, sizeof(r));
    if (oin == NULL) {
        ust_tess_opts_default(&o);
    } else {
        o = *oin;
    }
    if (!(o.tolerance > 0)) {
        o.tolerance = (ust_real)UST_TESS_TOL_DEFAULT;
    }
    weld = o.weld > 0 ? o.weld : o.tolerance;
    fm = UST_NEW(scratch, ust_mesh, count ? count : 1);
    lv = UST_NEW(scratch, uint32_t *, count ? count : 1);
    nlv = UST_NEW(scratch, uint32_t, count ? count : 1);
    if (fm == NULL || lv == NULL || nlv == NULL) {
        s = UST_ENOMEM;
        goto fail;
    }
    /* 1. Maps and refined loops of every usable face (kept in scratch). */
    mps = UST_NEW(scratch, usti_tess_map, count ? count : 1);
    lps = UST_NEW(scratch, usti_tess_loops, count ? count : 1);
    if (mps == NULL || lps == NULL) {
        s = UST_ENOMEM;
        goto fail;
    }
    for (i = 0; i < count; i++) {
        const ust_face *f = &faces[i];
        lps[i].count = 0;
        fm[i].vertex_count = 0;
        fm[i].triangle_count = 0;
        nlv[i] = 0;
        lv[i] = NULL;
        if (f->status != UST_OK) {
            skipped++;
            continue;
        }
        s = usti_tess_map_build(f, &o, &mps[i], scratch, diag);
        if (s == UST_OK) {
            s = usti_tess_loops_refine(f, &mps[i], &lps[i], 0, scratch, diag);
        }
        if (s != UST_OK) {
            goto fail_face;
        }
    }
    /* 2. Conformity: every face's loop gets the loop points of other faces that lie on
     * its segments (within the weld), at their own 3D positions. */
    s = share_points(faces, count, lps, weld, scratch);
    if (s != UST_OK) {
        goto fail;
    }
    /* 3. Every usable face, meshes in out. */
    for (i = 0; i < count; i++) {
        const ust_face *f = &faces[i];
        ust_tess_stats st;
        if (f->status != UST_OK) {
            continue;
        }
        nlv[i] = lps[i].start[lps[i].count];
        lv[i] = UST_NEW(out, uint32_t, nlv[i]);
        s = lv[i] == NULL ? UST_ENOMEM : UST_OK;
        if (s == UST_OK) {
            s = usti_tess_build(f, i, &mps[i], &lps[i], &fm[i], &st, lv[i], out,
                                scratch, diag);
        }
        if (s != UST_OK) {
            goto fail_face;
        }
        nf++;
        V += fm[i].vertex_count;
        T += fm[i].triangle_count;
        NL += nlv[i];
        hmax = st.spacing_mm > hmax ? st.spacing_mm : hmax;
        minang = st.min_angle_deg > 0 && st.min_angle_deg < minang ? st.min_angle_deg : minang;
        maxerr = st.max_chord_error_mm > maxerr ? st.max_chord_error_mm : maxerr;
        refined += st.refined;
    }
    if (nf == 0) {
        ust_arena_restore(out, mo);
        ust_arena_restore(scratch, ms);
        return ust_diag_set(diag, UST_EINVAL, "stitch: no usable face among %u",
                            (unsigned)count);
    }
    /* 2. Concatenate into scratch. */
    pos = UST_NEW(scratch, ust_vec3, V);
    nrm = UST_NEW(scratch, ust_vec3, V);
    uv = UST_NEW(scratch, ust_vec2, V);
    vface = UST_NEW(scratch, uint32_t, V);
    tri = UST_NEW(scratch, uint32_t, (size_t)3 * T);
    tface = UST_NEW(scratch, uint32_t, T);
    par = UST_NEW(scratch, uint32_t, V);
    lids = UST_NEW(scratch, uint32_t, NL);
    rmap = UST_NEW(scratch, uint32_t, V);
    if (pos == NULL || nrm == NULL || uv == NULL || vface == NULL || tri == NULL ||
        tface == NULL || par == NULL || lids == NULL || rmap == NULL) {
        s = UST_ENOMEM;
        goto fail;
    }
    {
        uint32_t vb = 0, tb = 0, lb = 0;
        for (i = 0; i < count; i++) {
            const ust_mesh *q = &fm[i];
            if (q->triangle_count == 0) {
                continue;
            }
            memcpy(pos + vb, q->pos, q->vertex_count * sizeof(ust_vec3));
            memcpy(nrm + vb, q->nrm, q->vertex_count * sizeof(ust_vec3));
            memcpy(uv + vb, q->uv, q->vertex_count * sizeof(ust_vec2));
            memcpy(vface + vb, q->vface, q->vertex_count * sizeof(uint32_t));
            for (k = 0; k < 3 * q->triangle_count; k++) {
                tri[3 * (size_t)tb + k] = q->tri[k] + vb;
            }
            memcpy(tface + tb, q->tface, q->triangle_count * sizeof(uint32_t));
            for (k = 0; k < nlv[i]; k++) {
                if (lv[i][k] != NONE) {
                    lids[lb++] = lv[i][k] + vb;
                }
            }
            vb += q->vertex_count;
            tb += q->triangle_count;
        }
        NL = lb;
    }
    /* 3. Weld loop vertices within `weld` (of different faces, or a seam's sides). */
    for (i = 0; i < V; i++) {
        par[i] = i;
    }
    {
        ust_arena_mark m3 = ust_arena_save(scratch);
        hgrid g;
        ust_real seam_tol = UST_R(1e-4) * weld;
        s = hgrid_build(&g, pos, lids, NL, weld, scratch);
        if (s != UST_OK) {
            goto fail;
        }
        for (i = 0; i < NL; i++) {
            ust_vec3 q = pos[lids[i]];
            long cx = cellof(q.x, weld), cy = cellof(q.y, weld), cz = cellof(q.z, weld);
            int dx, dy, dz;
            uint32_t a = lids[i], best = NONE;
            ust_real bd = weld;
            /* The nearest loop vertex of another face within the weld (only the nearest:
             * merging all of them would chain along loops sampled finer than the weld),
             * and the coincident ones of the same face (the two sides of a seam, equal to
             * rounding). */
            for (dx = -1; dx <= 1; dx++) {
                for (dy = -1; dy <= 1; dy++) {
                    for (dz = -1; dz <= 1; dz++) {
                        uint32_t e = g.head[hcell(cx + dx, cy + dy, cz + dz, g.mask)];
                        for (; e != NONE; e = g.next[e]) {
                            uint32_t b = lids[e];
                            ust_real dd;
                            if (a == b) {
                                continue;
                            }
                            dd = d3(pos[a], pos[b]);
                            if (vface[a] == vface[b]) {
                                if (dd <= seam_tol) {
                                    usti_uf_union(par, a, b);
                                }
                            } else if (dd <= bd) {
                                bd = dd;
                                best = b;
                            }
                        }
                    }
                }
            }
            if (best != NONE) {
                usti_uf_union(par, a, best);
            }
        }
        ust_arena_restore(scratch, m3);
    }
    for (i = 0; i < V; i++) {
        uint32_t root = usti_uf_find(par, i);
        if (root == i) {
            rmap[i] = nv2++;
        } else {
            r.welded++;
        }
    }
    for (i = 0; i < V; i++) {
        rmap[i] = rmap[usti_uf_find(par, i)];
    }
    /* 4. Final mesh in out (the per-face meshes are released first). */
    ust_arena_restore(out, mo);
    for (i = 0; i < T; i++) {
        uint32_t a = rmap[tri[3 * i]], b = rmap[tri[3 * i + 1]], c = rmap[tri[3 * i + 2]];
        if (a != b && b != c && a != c) {
            tri[3 * nt2] = a;
            tri[3 * nt2 + 1] = b;
            tri[3 * nt2 + 2] = c;
            tface[nt2] = tface[i];
            nt2++;
        }
    }
    {
        ust_mesh mm;
        usti_ksum area = {0, 0};
        mm.vertex_count = nv2;
        mm.triangle_count = nt2;
        mm.pos = UST_NEW(out, ust_vec3, nv2);
        mm.nrm = UST_NEW(out, ust_vec3, nv2);
        mm.uv = UST_NEW(out, ust_vec2, nv2);
        mm.vface = UST_NEW(out, uint32_t, nv2);
        mm.tri = UST_NEW(out, uint32_t, (size_t)3 * nt2);
        mm.tface = UST_NEW(out, uint32_t, nt2);
        if (mm.pos == NULL || mm.nrm == NULL || mm.uv == NULL || mm.vface == NULL ||
            mm.tri == NULL || mm.tface == NULL) {
            s = UST_ENOMEM;
            ust_arena_restore(out, mo);
            ust_arena_restore(scratch, ms);
            return ust_arena_oom(out, diag, "stitch");
        }
        for (i = 0; i < V; i++) {
            if (usti_uf_find(par, i) == i) {
                uint32_t j = rmap[i];
                mm.pos[j] = pos[i];
                mm.nrm[j] = nrm[i];
                mm.uv[j] = uv[i];
                mm.vface[j] = vface[i];
            }
        }
        memcpy(mm.tri, tri, (size_t)3 * nt2 * sizeof(uint32_t));
        memcpy(mm.tface, tface, (size_t)nt2 * sizeof(uint32_t));
        for (i = 0; i < nt2; i++) {
            usti_ksum_add(&area, usti_tess_tri_area(mm.pos[mm.tri[3 * i]], mm.pos[mm.tri[3 * i + 1]],
                                                    mm.pos[mm.tri[3 * i + 2]]));
        }
        /* 5. Topology of the welded mesh (ust_mesh_topology_build): components, boundary
         * loops, open and non-manifold edges; then the gaps among the open edges. */
        {
            ust_arena_mark m4 = ust_arena_save(scratch);
            ust_mesh_topology topo;
            ust_arena tout;
            size_t tsize = ust_mesh_topology_out_size(&mm);
            void *tbuf = ust_arena_alloc(scratch, tsize);
            unsigned char *bmark = (unsigned char *)ust_arena_calloc(scratch, nv2 ? nv2 : 1, 1);
            if (tbuf == NULL || bmark == NULL) {
                ust_arena_restore(out, mo);
                ust_arena_restore(scratch, ms);
                return ust_arena_oom(scratch, diag, "stitch");
            }
            ust_arena_init(&tout, tbuf, tsize);
            s = ust_mesh_topology_build(&mm, &topo, &tout, scratch, diag);
            if (s != UST_OK) {
                ust_arena_restore(out, mo);
                ust_arena_restore(scratch, ms);
                return s == UST_ENOMEM ? ust_arena_oom(scratch, diag, "stitch") : s;
            }
            r.components = topo.components;
            r.boundary_loops = topo.boundary_loops;
            r.nonmanifold_edges = topo.nonmanifold_edges;
            for (i = 0; i < 3 * nt2; i++) {
                if (topo.opposite[i] == UST_MESH_BOUNDARY) {
                    r.boundary_edges++;
                    bmark[mm.tri[i]] = 1;
                    bmark[mm.tri[i - i % 3u + (i % 3u + 1u) % 3u]] = 1;
                }
            }
            /* Gaps: open edges near another face's open vertex. */
            if (r.boundary_edges > 0) {
                uint32_t nb = 0, *bid = UST_NEW(scratch, uint32_t, nv2);
                ust_real reach = UST_R(20.0) * weld;
                hgrid g;
                if (bid == NULL) {
                    ust_arena_restore(out, mo);
                    ust_arena_restore(scratch, ms);
                    return ust_arena_oom(scratch, diag, "stitch");
                }
                for (i = 0; i < nv2; i++) {
                    if (bmark[i]) {
                        bid[nb++] = i;
                    }
                }
                s = hgrid_build(&g, mm.pos, bid, nb, reach, scratch);
                if (s != UST_OK) {
                    ust_arena_restore(out, mo);
                    ust_arena_restore(scratch, ms);
                    return ust_arena_oom(scratch, diag, "stitch");
                }
                for (i = 0; i < 3 * nt2; i++) {
                    ust_vec3 pa, pb, q, e;
                    ust_real l2, best = -1;
                    long cx, cy, cz;
                    int dx, dy, dz;
                    uint32_t fa, ia, ib;
                    if (topo.opposite[i] != UST_MESH_BOUNDARY) {
                        continue;
                    }
                    ia = mm.tri[i];
                    ib = mm.tri[i - i % 3u + (i % 3u + 1u) % 3u];
                    pa = mm.pos[ia];
                    pb = mm.pos[ib];
                    fa = mm.tface[i / 3u];
                    q = usti_v3_scale(usti_v3_add(pa, pb), UST_R(0.5));
                    e = usti_v3_sub(pb, pa);
                    l2 = usti_v3_dot(e, e);
                    if (!(l2 > 0)) {
                        continue;
                    }
                    cx = cellof(q.x, reach);
                    cy = cellof(q.y, reach);
                    cz = cellof(q.z, reach);
                    for (dx = -1; dx <= 1; dx++) {
                        for (dy = -1; dy <= 1; dy++) {
                            for (dz = -1; dz <= 1; dz++) {
                                uint32_t x = g.head[hcell(cx + dx, cy + dy, cz + dz, g.mask)];
                                for (; x != NONE; x = g.next[x]) {
                                    uint32_t w = bid[x];
                                    ust_vec3 dw;
                                    ust_real tt, dd;
                                    if (w == ia || w == ib || mm.vface[w] == fa) {
                                        continue;
                                    }
                                    dw = usti_v3_sub(mm.pos[w], pa);
                                    tt = usti_v3_dot(dw, e) / l2;
                                    tt = tt < 0 ? 0 : (tt > 1 ? 1 : tt);
                                    dd = usti_v3_len(usti_v3_sub(dw, usti_v3_scale(e, tt)));
                                    /* Narrow against the edge: a neighbouring outline
                                     * edge's vertex is an edge length away. */
                                    if (dd <= reach && dd * dd < UST_R(0.25) * l2 &&
                                        (best < 0 || dd < best)) {
                                        best = dd;
                                    }
                                }
                            }
                        }
                    }
                    if (best >= 0) {
                        r.gaps++;
                        if ((double)best > r.max_gap_mm) {
                            r.max_gap_mm = (double)best;
                        }
                    }
                }
            }
            ust_arena_restore(scratch, m4);
        }
        r.faces = nf;
        r.skipped = skipped;
        r.stats.vertices = nv2;
        r.stats.triangles = nt2;
        r.stats.area_mm2 = (double)area.s;
        r.stats.min_angle_deg = minang < 180.0 ? minang : 0.0;
        r.stats.max_chord_error_mm = maxerr;
        r.stats.spacing_mm = hmax;
        r.stats.refined = refined;
        *m = mm;
        if (rep != NULL) {
            *rep = r;
        }
    }
    ust_arena_restore(scratch, ms);
    return UST_OK;
fail_face:
    if (diag != NULL) {
        diag->entity = faces[i].id;
    }
    ust_arena_restore(out, mo);
    ust_arena_restore(scratch, ms);
    if (s == UST_ENOMEM) {
        return ust_arena_oom(scratch, diag, "stitch");
    }
    return s;
fail:
    ust_arena_restore(out, mo);
    ust_arena_restore(scratch, ms);
    if (s == UST_ENOMEM) {
        return ust_arena_oom(scratch, diag, "stitch");
    }
    return s;
}
