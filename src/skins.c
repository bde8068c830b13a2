/* Skins of sheet solids: thickness, outer and inner skins, edge strips, the mid-surface.
 * SPDX-License-Identifier: MIT
 *
 * Samples: up to SAMPLES vertices of each face, taken at a stride through its vertices.
 * Each casts a ray along its inward normal against the triangles of the other faces whose
 * bounding box it crosses (Moller-Trumbore in double); the nearest hit of another face seeds Newton's method for the closest point
 * of that face's exact surface. A sample pairs when the two normals are opposite
 * (n . m < -0.9); its distance is exact for exactly offset skins (planes and coaxial
 * cylinders to rounding), so t comes out to 1e-12 relative in double.
 */
#include "tess_internal.h"

#define SAMPLES 16u
#define NONE 0xffffffffu

void ust_skins_opts_default(ust_skins_opts *o)
{
    o->side = UST_SKIN_MID;
    o->k_factor = UST_R(0.5);
    o->rel_tol = UST_R(0.02);
}

/* The triangles of the shell by face (a counting sort, so each bucket keeps the mesh's
 * order) with each bucket's bounding box, so that a ray tests only the faces whose box
 * it crosses: a perforated plate of 606 faces and 2.3 M triangles cast 9696 rays against
 * every triangle (2.2e10 tests, minutes) before. Bucket `count` holds the triangles of
 * no face (they count as another face, as before). */
typedef struct face_buckets {
    uint32_t count;      /* faces; count + 1 buckets */
    uint32_t *start;     /* count + 2 offsets into tri */
    uint32_t *tri;       /* triangle indices, bucket after bucket */
    double *box;         /* 6 per bucket: lo xyz, hi xyz, padded */
} face_buckets;

static bool buckets_build(const ust_mesh *m, uint32_t count, face_buckets *fb,
                          ust_arena *scratch)
{
    uint32_t t, f, k;
    fb->count = count;
    fb->start = (uint32_t *)ust_arena_calloc(scratch, (size_t)count + 2, sizeof(uint32_t));
    fb->tri = UST_NEW(scratch, uint32_t, (size_t)m->triangle_count + 1);
    fb->box = UST_NEW(scratch, double, 6 * ((size_t)count + 1));
    if (fb->start == NULL || fb->tri == NULL || fb->box == NULL) {
        return false;
    }
    for (f = 0; f <= count; f++) {
        double *b = &fb->box[6 * (size_t)f];
        b[0] = b[1] = b[2] = 1e300;
        b[3] = b[4] = b[5] = -1e300;
    }
    for (t = 0; t < m->triangle_count; t++) {
        f = m->tface[t] < count ? m->tface[t] : count;
        fb->start[f + 1]++;
        for (k = 0; k < 3; k++) {
            ust_vec3 q = m->pos[m->tri[3 * (size_t)t + k]];
            double *b = &fb->box[6 * (size_t)f];
            b[0] = (double)q.x < b[0] ? (double)q.x : b[0];
            b[1] = (double)q.y < b[1] ? (double)q.y : b[1];
            b[2] = (double)q.z < b[2] ? (double)q.z : b[2];
            b[3] = (double)q.x > b[3] ? (double)q.x : b[3];
            b[4] = (double)q.y > b[4] ? (double)q.y : b[4];
            b[5] = (double)q.z > b[5] ? (double)q.z : b[5];
        }
    }
    for (f = 0; f <= count; f++) {
        double *b = &fb->box[6 * (size_t)f];
        /* padded beyond the triangle test's 1e-9 slack in barycentric coordinates */
        double pad = 1e-6 * ((b[3] - b[0]) + (b[4] - b[1]) + (b[5] - b[2])) + 1e-9;
        for (k = 0; k < 3; k++) {
            b[k] -= pad;
            b[3 + k] += pad;
        }
        fb->start[f + 1] += fb->start[f];
    }
    for (t = 0; t < m->triangle_count; t++) {
        f = m->tface[t] < count ? m->tface[t] : count;
        fb->tri[fb->start[f]++] = t;
    }
    for (f = count + 1; f > 0; f--) { /* the fill moved each start to its bucket's end */
        fb->start[f] = fb->start[f - 1];
    }
    fb->start[0] = 0;
    return true;
}

/* True if the ray p + t d, 0 < t < tmax, meets box b (slabs). */
static bool ray_box(const double *b, const double *p, const double *d, double tmax)
{
    double lo = 0, hi = tmax;
    int k;
    for (k = 0; k < 3; k++) {
        if (d[k] == 0) {
            if (p[k] < b[k] || p[k] > b[3 + k]) {
                return false;
            }
        } else {
            double t0 = (b[k] - p[k]) / d[k], t1 = (b[3 + k] - p[k]) / d[k];
            if (t0 > t1) {
                double x = t0;
                t0 = t1;
                t1 = x;
            }
            lo = t0 > lo ? t0 : lo;
            hi = t1 < hi ? t1 : hi;
            if (lo > hi) {
                return false;
            }
        }
    }
    return true;
}

/* Nearest hit t > eps of the ray p + t d on a triangle of another face; NONE if none.
 * Among equal t the lowest triangle index wins, as in a scan of every triangle. */
static uint32_t ray_cast(const ust_mesh *m, const face_buckets *fb, uint32_t face, ust_vec3 p,
                         ust_vec3 d, double *tbest, double *bu, double *bv)
{
    uint32_t best = NONE, f, q;
    double px = (double)p.x, py = (double)p.y, pz = (double)p.z;
    double dx = (double)d.x, dy = (double)d.y, dz = (double)d.z;
    double pp[3], dd[3];
    pp[0] = px, pp[1] = py, pp[2] = pz;
    dd[0] = dx, dd[1] = dy, dd[2] = dz;
    *tbest = 1e300;
    for (f = 0; f <= fb->count; f++) {
        if (f == face || fb->start[f] == fb->start[f + 1] ||
            !ray_box(&fb->box[6 * (size_t)f], pp, dd, *tbest)) {
            continue;
        }
        for (q = fb->start[f]; q < fb->start[f + 1]; q++) {
            uint32_t t = fb->tri[q];
            const uint32_t *v = m->tri + 3 * (size_t)t;
            ust_vec3 a = m->pos[v[0]], b = m->pos[v[1]], c = m->pos[v[2]];
            double e1x = (double)b.x - (double)a.x, e1y = (double)b.y - (double)a.y;
            double e1z = (double)b.z - (double)a.z, e2x = (double)c.x - (double)a.x;
            double e2y = (double)c.y - (double)a.y, e2z = (double)c.z - (double)a.z;
            double hx = dy * e2z - dz * e2y, hy = dz * e2x - dx * e2z, hz = dx * e2y - dy * e2x;
            double det = e1x * hx + e1y * hy + e1z * hz, inv, sx, sy, sz, u, vv, qx, qy, qz, tt;
            if (det > -1e-300 && det < 1e-300) { /* the bucket is not `face`'s */
                continue;
            }
            inv = 1.0 / det;
            sx = px - (double)a.x;
            sy = py - (double)a.y;
            sz = pz - (double)a.z;
            u = (sx * hx + sy * hy + sz * hz) * inv;
            if (u < -1e-9 || u > 1 + 1e-9) {
                continue;
            }
            qx = sy * e1z - sz * e1y;
            qy = sz * e1x - sx * e1z;
            qz = sx * e1y - sy * e1x;
            vv = (dx * qx + dy * qy + dz * qz) * inv;
            if (vv < -1e-9 || u + vv > 1 + 1e-9) {
                continue;
            }
            tt = (e2x * qx + e2y * qy + e2z * qz) * inv;
            if (tt > 1e-9 && (tt < *tbest || (tt == *tbest && t < best))) {
                *tbest = tt;
                *bu = u;
                *bv = vv;
                best = t;
            }
        }
    }
    return best;
}

/* The closest point of face f's surface to p (ust_nurbs_project from (u, v)) and the
 * face's outward normal there. */
static ust_status closest(const ust_face *f, ust_vec3 p, ust_vec2 uv, ust_vec3 *q,
                          ust_vec3 *n)
{
    ust_real u, v;
    ust_status st = ust_nurbs_project(&f->surface, p, &uv, &u, &v, NULL);
    if (st != UST_OK) {
        return st;
    }
    uv.x = u;
    uv.y = v;
    st = usti_tess_point(f, uv, q);
    if (st == UST_OK) {
        st = ust_nurbs_normal(&f->surface, u, v, n);
    }
    if (st == UST_OK && f->reversed) {
        *n = usti_v3_scale(*n, UST_R(-1.0));
    }
    return st;
}

static ust_status not_sheet(ust_skins_report *rep, ust_diag *diag, ust_arena *scratch,
                            ust_arena_mark ms, const char *why, unsigned a, double b)
{
    ust_diag d;
    ust_diag_set(&d, UST_EDEGEN, why, a, b);
    ust_arena_restore(scratch, ms);
    if (rep != NULL) {
        memset(rep, 0, sizeof(*rep));
        memcpy(rep->reason, d.msg, sizeof(rep->reason));
    }
    if (diag != NULL) {
        *diag = d;
    }
    return UST_EDEGEN;
}

/* Bends of the chosen skin: bend[f] = the mean of (n_b - n_a) . (p_b - p_a) /
 * |p_b - p_a|^2 over the edges of the triangles of outer face f, a normal curvature: > 0
 * where the skin is the outside of a bend (normals diverge), < 0 the inside, 0 flat.
 * `den` has count entries of scratch. Time O(T). */
static void face_bends(const ust_mesh *m, const uint8_t *r8, uint32_t count, double *bend,
                       double *den)
{
    uint32_t i, k, f;
    for (f = 0; f < count; f++) {
        bend[f] = den[f] = 0;
    }
    for (i = 0; i < m->triangle_count; i++) {
        uint32_t fc = m->tface[i];
        if (fc >= count || r8[fc] != UST_SKIN_ROLE_OUTER) {
            continue;
        }
        for (k = 0; k < 3; k++) {
            uint32_t a = m->tri[3 * i + k], b = m->tri[3 * i + (k + 1) % 3];
            ust_vec3 dp = usti_v3_sub(m->pos[b], m->pos[a]);
            ust_vec3 dn = usti_v3_sub(m->nrm[b], m->nrm[a]);
            bend[fc] += (double)usti_v3_dot(dn, dp);
            den[fc] += (double)usti_v3_dot(dp, dp);
        }
    }
    for (f = 0; f < count; f++) {
        bend[f] = den[f] > 0 ? bend[f] / den[f] : 0;
    }
}

/* The neutral surface's distance below the outer skin at each of its vertices (off[v]
 * for the shell's vertex v): K t from the inner side of every bend, so (1 - K) t where
 * the outer skin is the outside of a bend and K t where it is the inside (a skin is the
 * outside of some bends and the inside of others when they turn both ways, as on a hat
 * section). A vertex of flat faces only takes the offsets of the nearest bend vertices of
 * its face, interpolated by distance between the nearest of each kind (a flat between
 * bends of both senses tilts through the thickness: its length changes by the square of
 * (1 - 2K) t over twice its length). Returns false if scratch lacks the room. */
static bool neutral_offsets(const ust_mesh *m, const uint8_t *r8, uint32_t count, double t,
                            double k, double *off, ust_arena *scratch)
{
    ust_arena_mark mk = ust_arena_save(scratch);
    double *bend = UST_NEW(scratch, double, count + 1);
    double *den = UST_NEW(scratch, double, count + 1);
    int8_t *tag = UST_NEW(scratch, int8_t, m->vertex_count + 1);
    uint32_t *mark = UST_NEW(scratch, uint32_t, m->vertex_count + 1);
    uint32_t *src_f, *src_v, *start, nsrc = 0, cap = 2 * m->vertex_count + 1, i, j, f;
    double eps = 1e-6 / t, lo = k * t, hi = (1 - k) * t;
    bool both = false;
    int first = 0;
#ifdef UST_REAL_FLOAT
    eps = 1e-3 / t;
#endif
    src_f = UST_NEW(scratch, uint32_t, cap);
    src_v = UST_NEW(scratch, uint32_t, cap);
    start = UST_NEW(scratch, uint32_t, count + 2);
    if (bend == NULL || den == NULL || tag == NULL || mark == NULL || src_f == NULL ||
        src_v == NULL || start == NULL) {
        ust_arena_restore(scratch, mk);
        return false;
    }
    face_bends(m, r8, count, bend, den);
    for (i = 0; i < m->vertex_count; i++) {
        tag[i] = 0;
        mark[i] = NONE;
    }
    /* bend vertices: +1 outside of a bend, -1 inside */
    for (i = 0; i < m->triangle_count; i++) {
        uint32_t fc = m->tface[i];
        int8_t sg;
        if (fc >= count || r8[fc] != UST_SKIN_ROLE_OUTER) {
            continue;
        }
        sg = bend[fc] > eps ? 1 : bend[fc] < -eps ? -1 : 0;
        for (j = 0; j < 3 && sg != 0; j++) {
            tag[m->tri[3 * i + j]] = sg;
            if (first == 0) {
                first = sg;
            } else if (sg != first) {
                both = true;
            }
        }
    }
    for (i = 0; i < m->vertex_count; i++) {
        off[i] = tag[i] < 0 ? lo : hi;
    }
    if (!both) { /* every bend the same way: one offset */
        for (i = 0; i < m->vertex_count; i++) {
            off[i] = first < 0 ? lo : hi;
        }
        ust_arena_restore(scratch, mk);
        return true;
    }
    /* sources: the bend vertices of each flat face (counting sort by face) */
    for (f = 0; f <= count; f++) {
        start[f] = 0;
    }
    for (i = 0; i < m->triangle_count && nsrc < cap; i++) {
        uint32_t fc = m->tface[i];
        if (fc >= count || r8[fc] != UST_SKIN_ROLE_OUTER || bend[fc] > eps || bend[fc] < -eps) {
            continue;
        }
        for (j = 0; j < 3 && nsrc < cap; j++) {
            uint32_t w = m->tri[3 * i + j];
            if (tag[w] != 0 && mark[w] != fc) {
                mark[w] = fc;
                src_f[nsrc] = fc;
                src_v[nsrc++] = w;
                start[fc + 1]++;
            }
        }
    }
    for (f = 0; f < count; f++) {
        start[f + 1] += start[f];
    }
    for (i = 0; i < m->vertex_count; i++) {
        mark[i] = NONE;
    }
    for (i = 0; i < m->triangle_count; i++) { /* each vertex's flat outer face */
        uint32_t fc = m->tface[i];
        if (fc < count && r8[fc] == UST_SKIN_ROLE_OUTER && !(bend[fc] > eps) &&
            !(bend[fc] < -eps)) {
            for (j = 0; j < 3; j++) {
                mark[m->tri[3 * i + j]] = fc;
            }
        }
    }
    {
        /* place the sources by face (src_f reused as the sorted vertex list) */
        uint32_t *pos = UST_NEW(scratch, uint32_t, count + 1), *sorted;
        sorted = UST_NEW(scratch, uint32_t, nsrc + 1);
        if (pos == NULL || sorted == NULL) {
            ust_arena_restore(scratch, mk);
            return false;
        }
        for (f = 0; f < count; f++) {
            pos[f] = start[f];
        }
        for (i = 0; i < nsrc; i++) {
            sorted[pos[src_f[i]]++] = src_v[i];
        }
        for (i = 0; i < m->vertex_count; i++) {
            uint32_t fc = mark[i];
            double d_lo = -1, d_hi = -1;
            if (tag[i] != 0 || fc == NONE) {
                continue;
            }
            for (j = start[fc]; j < start[fc + 1]; j++) {
                uint32_t w = sorted[j];
                double d = (double)usti_v3_len(usti_v3_sub(m->pos[w], m->pos[i]));
                if (tag[w] < 0) {
                    d_lo = d_lo < 0 || d < d_lo ? d : d_lo;
                } else {
                    d_hi = d_hi < 0 || d < d_hi ? d : d_hi;
                }
            }
            if (d_lo >= 0 && d_hi >= 0 && d_lo + d_hi > 0) {
                off[i] = (d_hi * lo + d_lo * hi) / (d_lo + d_hi);
            } else if (d_lo >= 0) {
                off[i] = lo;
            }
        }
    }
    ust_arena_restore(scratch, mk);
    return true;
}

ust_status ust_skins(const ust_face *faces, uint32_t count, const ust_mesh *m,
                     const ust_stitch_report *srep, const ust_skins_opts *oin,
                     uint8_t *role, ust_mesh *side, ust_skins_report *rep, ust_arena *out,
                     ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark ms = ust_arena_save(scratch), mo = ust_arena_save(out);
    ust_skins_opts o;
    uint32_t *nverts, *seen, *fpar, *owner, *good, *nsamp, i, k, f, ns = 0, npair = 0;
    double *dist, *fdist, t, tol, spread = 0;
    uint8_t *r8;
    ust_skins_report r;
    face_buckets fb;
    uint32_t groups = 0, g0 = NONE, g1 = NONE;
    double ga[2] = {0, 0};
    if (faces == NULL || m == NULL || srep == NULL || side == NULL || m->nrm == NULL ||
        m->vface == NULL || m->tface == NULL || m->uv == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "skins: shell mesh without normals, (u, v) or face ids");
    }
    if (oin == NULL) {
        ust_skins_opts_default(&o);
    } else {
        o = *oin;
    }
    if (!(o.k_factor > 0 && o.k_factor < 1)) {
        o.k_factor = UST_R(0.5);
    }
    if (!(o.rel_tol > 0)) {
        o.rel_tol = UST_R(0.02);
    }
    memset(&r, 0, sizeof(r));
    if (srep->boundary_edges > 0 || srep->nonmanifold_edges > 0) {
        return not_sheet(rep, diag, scratch, ms,
                         "not a sheet: the shell is not closed (%u open edges, %g non-manifold)",
                         (unsigned)srep->boundary_edges, (double)srep->nonmanifold_edges);
    }
    nverts = (uint32_t *)ust_arena_calloc(scratch, count + 1, sizeof(uint32_t));
    seen = (uint32_t *)ust_arena_calloc(scratch, count + 1, sizeof(uint32_t));
    nsamp = (uint32_t *)ust_arena_calloc(scratch, count + 1, sizeof(uint32_t));
    good = (uint32_t *)ust_arena_calloc(scratch, count + 1, sizeof(uint32_t));
    fpar = UST_NEW(scratch, uint32_t, count + 1);
    owner = UST_NEW(scratch, uint32_t, m->vertex_count + 1);
    dist = UST_NEW(scratch, double, (size_t)SAMPLES * (count + 1));
    fdist = UST_NEW(scratch, double, (size_t)SAMPLES * (count + 1));
    r8 = (uint8_t *)ust_arena_calloc(scratch, count + 1, 1);
    if (nverts == NULL || seen == NULL || nsamp == NULL || good == NULL || fpar == NULL ||
        owner == NULL || dist == NULL || fdist == NULL || r8 == NULL ||
        !buckets_build(m, count, &fb, scratch)) {
        ust_arena_restore(scratch, ms);
        return ust_arena_oom(scratch, diag, "skins");
    }
    for (i = 0; i < m->vertex_count; i++) {
        if (m->vface[i] < count) {
            nverts[m->vface[i]]++;
        }
    }
    /* Samples: every stride-th vertex of each face. */
    for (i = 0; i < m->vertex_count; i++) {
        uint32_t fc = m->vface[i], stride;
        ust_vec3 n, q, qn;
        double tt, bu, bv;
        uint32_t hit, hf, j;
        ust_vec2 uv0;
        if (fc >= count) {
            continue;
        }
        stride = nverts[fc] / SAMPLES + 1;
        if (seen[fc]++ % stride != 0 || nsamp[fc] >= SAMPLES) {
            continue;
        }
        n = m->nrm[i];
        hit = ray_cast(m, &fb, fc, m->pos[i], usti_v3_scale(n, UST_R(-1.0)), &tt, &bu, &bv);
        fdist[(size_t)fc * SAMPLES + nsamp[fc]] = -1;
        nsamp[fc]++;
        if (hit == NONE) {
            continue;
        }
        hf = m->tface[hit];
        if (hf >= count || faces[hf].status != UST_OK) {
            continue;
        }
        /* Start Newton from a vertex of the hit triangle that belongs to that face. */
        uv0.x = UST_R(0.5) * (faces[hf].surface.u0 + faces[hf].surface.u1);
        uv0.y = UST_R(0.5) * (faces[hf].surface.v0 + faces[hf].surface.v1);
        for (j = 0; j < 3; j++) {
            uint32_t w = m->tri[3 * hit + j];
            if (m->vface[w] == hf) {
                uv0 = m->uv[w];
                break;
            }
        }
        (void)bu;
        (void)bv;
        if (closest(&faces[hf], m->pos[i], uv0, &q, &qn) != UST_OK) {
            continue;
        }
        if (!((double)usti_v3_dot(n, qn) < -0.9)) {
            continue;
        }
        fdist[(size_t)fc * SAMPLES + nsamp[fc] - 1] = (double)usti_v3_len(usti_v3_sub(q, m->pos[i]));
        dist[ns++] = fdist[(size_t)fc * SAMPLES + nsamp[fc] - 1];
        npair++;
    }
    if (npair == 0) {
        return not_sheet(rep, diag, scratch, ms,
                         "not a sheet: no face has an opposite face (%u faces, %g samples)",
                         (unsigned)count, 0.0);
    }
    /* t: the median of the paired distances (insertion sort: at most 16 per face). */
    for (i = 1; i < ns; i++) {
        double x = dist[i];
        k = i;
        while (k > 0 && dist[k - 1] > x) {
            dist[k] = dist[k - 1];
            k--;
        }
        dist[k] = x;
    }
    t = dist[ns / 2];
    tol = (double)o.rel_tol * t;
    if (tol < 1e-3) {
        tol = 1e-3;
    }
    /* Roles: skin if most samples agree with t. */
    for (f = 0; f < count; f++) {
        uint32_t agree = 0;
        for (k = 0; k < nsamp[f]; k++) {
            double d = fdist[(size_t)f * SAMPLES + k];
            if (d >= 0 && d - t <= tol && t - d <= tol) {
                agree++;
                if (d - t > spread) {
                    spread = d - t;
                }
                if (t - d > spread) {
                    spread = t - d;
                }
            }
        }
        good[f] = nsamp[f] > 0 && 2 * agree > nsamp[f];
        fpar[f] = f;
    }
    /* Skin faces sharing a vertex are one skin. */
    for (i = 0; i < m->vertex_count; i++) {
        owner[i] = NONE;
    }
    for (i = 0; i < m->triangle_count; i++) {
        uint32_t fc = m->tface[i];
        if (fc >= count || !good[fc]) {
            continue;
        }
        for (k = 0; k < 3; k++) {
            uint32_t w = m->tri[3 * i + k];
            if (owner[w] == NONE) {
                owner[w] = fc;
            } else {
                usti_uf_union(fpar, owner[w], fc);
            }
        }
    }
    for (f = 0; f < count; f++) {
        if (good[f] && usti_uf_find(fpar, f) == f) {
            if (groups == 0) {
                g0 = f;
            } else if (groups == 1) {
                g1 = f;
            }
            groups++;
        }
    }
    if (groups != 2) {
        return not_sheet(rep, diag, scratch, ms,
                         "not a sheet: the faces at a constant distance form %u skins, not 2 "
                         "(distance %g mm)",
                         (unsigned)groups, t);
    }
    /* Areas by role; the larger skin is the outer one. */
    for (i = 0; i < m->triangle_count; i++) {
        uint32_t fc = m->tface[i];
        const uint32_t *v = m->tri + 3 * (size_t)i;
        double a = (double)usti_tess_tri_area(m->pos[v[0]], m->pos[v[1]], m->pos[v[2]]);
        if (fc >= count) {
            continue;
        }
        if (good[fc]) {
            ga[usti_uf_find(fpar, fc) == g0 ? 0 : 1] += a;
        } else {
            r.strip_area_mm2 += a;
        }
    }
    {
        uint32_t outer_root = ga[0] >= ga[1] ? g0 : g1;
        for (f = 0; f < count; f++) {
            if (faces[f].status != UST_OK) {
                r8[f] = UST_SKIN_ROLE_NONE;
            } else if (!good[f]) {
                r8[f] = UST_SKIN_ROLE_STRIP;
                r.strip_faces++;
            } else if (usti_uf_find(fpar, f) == outer_root) {
                r8[f] = UST_SKIN_ROLE_OUTER;
                r.outer_faces++;
            } else {
                r8[f] = UST_SKIN_ROLE_INNER;
                r.inner_faces++;
            }
        }
        r.outer_area_mm2 = ga[0] >= ga[1] ? ga[0] : ga[1];
        r.inner_area_mm2 = ga[0] >= ga[1] ? ga[1] : ga[0];
    }
    if (r.strip_area_mm2 >= r.outer_area_mm2 + r.inner_area_mm2 ||
        t * t > 0.01 * r.inner_area_mm2) {
        return not_sheet(rep, diag, scratch, ms,
                         "not a sheet: %u faces at a constant distance, but %g mm is not thin "
                         "against them (edge faces larger than the skins, or t over a tenth "
                         "of their size)",
                         (unsigned)(r.outer_faces + r.inner_faces), t);
    }
    if (r.strip_faces == 0) {
        return not_sheet(rep, diag, scratch, ms,
                         "not a sheet: %u skin faces but no edge strip of width %g mm",
                         (unsigned)(r.outer_faces + r.inner_faces), t);
    }
    /* The side passed on. */
    {
        uint8_t want = o.side == UST_SKIN_INNER ? UST_SKIN_ROLE_INNER : UST_SKIN_ROLE_OUTER;
        ust_real off = o.side == UST_SKIN_MID ? (UST_R(1.0) - o.k_factor) * (ust_real)t : 0;
        uint32_t nv = 0, nt = 0, *map = owner;
        double *noff;
        ust_mesh sm;
        usti_ksum area = {0, 0};
        for (i = 0; i < m->vertex_count; i++) {
            map[i] = NONE;
        }
        for (i = 0; i < m->triangle_count; i++) {
            if (m->tface[i] < count && r8[m->tface[i]] == want) {
                nt++;
                for (k = 0; k < 3; k++) {
                    uint32_t w = m->tri[3 * i + k];
                    if (map[w] == NONE) {
                        map[w] = nv++;
                    }
                }
            }
        }
        sm.vertex_count = nv;
        sm.triangle_count = nt;
        sm.pos = UST_NEW(out, ust_vec3, nv);
        sm.nrm = UST_NEW(out, ust_vec3, nv);
        sm.uv = UST_NEW(out, ust_vec2, nv);
        sm.vface = UST_NEW(out, uint32_t, nv);
        sm.tri = UST_NEW(out, uint32_t, (size_t)3 * nt);
        sm.tface = UST_NEW(out, uint32_t, nt);
        if (sm.pos == NULL || sm.nrm == NULL || sm.uv == NULL || sm.vface == NULL ||
            sm.tri == NULL || sm.tface == NULL) {
            ust_arena_restore(out, mo);
            ust_arena_restore(scratch, ms);
            return ust_arena_oom(out, diag, "skins");
        }
        noff = o.side == UST_SKIN_MID ? UST_NEW(scratch, double, m->vertex_count + 1) : NULL;
        if (noff != NULL &&
            !neutral_offsets(m, r8, count, t, (double)o.k_factor, noff, scratch)) {
            noff = NULL;
        }
        if (o.side == UST_SKIN_MID && noff == NULL) {
            ust_arena_restore(out, mo);
            ust_arena_restore(scratch, ms);
            return ust_arena_oom(scratch, diag, "skins");
        }
        for (i = 0; i < m->vertex_count; i++) {
            if (map[i] != NONE) {
                ust_vec3 n = m->nrm[i];
                ust_real oi = noff != NULL ? (ust_real)noff[i] : off;
                sm.pos[map[i]] = usti_v3_sub(m->pos[i], usti_v3_scale(n, oi));
                sm.nrm[map[i]] = n;
                sm.uv[map[i]] = m->uv[i];
                sm.vface[map[i]] = m->vface[i];
            }
        }
        nt = 0;
        for (i = 0; i < m->triangle_count; i++) {
            if (m->tface[i] < count && r8[m->tface[i]] == want) {
                for (k = 0; k < 3; k++) {
                    sm.tri[3 * nt + k] = map[m->tri[3 * i + k]];
                }
                sm.tface[nt] = m->tface[i];
                usti_ksum_add(&area, usti_tess_tri_area(sm.pos[sm.tri[3 * nt]],
                                                        sm.pos[sm.tri[3 * nt + 1]],
                                                        sm.pos[sm.tri[3 * nt + 2]]));
                nt++;
            }
        }
        r.side_area_mm2 = (double)area.s;
        *side = sm;
    }
    r.sheet = true;
    r.thickness_mm = t;
    r.thickness_spread_mm = spread;
    if (role != NULL) {
        memcpy(role, r8, count);
    }
    if (rep != NULL) {
        *rep = r;
    }
    ust_arena_restore(scratch, ms);
    return UST_OK;
}

