/* The catalogue of an IGES file: the pass over every entity (each read and validated by
 * iges_entity.c, or built by iges_geom.c for the other curve and surface types), the
 * surface list with an area estimate, and the getters of the public API.
 * SPDX-License-Identifier: MIT
 *
 * This file sits above both decoders: iges_geom.c builds its curves and surfaces on the
 * 126 / 128 / 124 readers of iges_entity.c, and both are reached from here, so the two
 * depend one way. The area estimate evaluates the raw double-precision B-spline of a 128
 * before it becomes a ust_real NURBS (in the float build the file's digits would be lost
 * first): Piegl & Tiller, The NURBS Book, 2nd ed., algorithms A2.1 and A2.2, on an
 * s x s sampling, s <= UST_IGES_SAMPLES_MAX; O(s^2 (p+1)(q+1)) per surface.
 */
#include "iges_internal.h"

#define TRY(e) USTI_TRY(e)

static bool finite_d(double x)
{
    return x == x && x - x == x - x;
}

/* ---- B-spline evaluation for the area estimate ------------------------------------- */

static int find_span(const double *kn, int count, int p, double t)
{
    int lo = p, hi = count;
    if (t >= kn[count]) {
        int s = count - 1;
        while (s > p && kn[s] >= kn[count]) {
            s--;
        }
        return s;
    }
    if (t <= kn[p]) {
        int s = p;
        while (s < count - 1 && kn[s + 1] <= t) {
            s++;
        }
        return s;
    }
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (t < kn[mid]) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return lo;
}

static void basis(const double *kn, int s, int p, double t, double *N)
{
    double left[UST_BSPLINE_DEG_MAX + 1], right[UST_BSPLINE_DEG_MAX + 1];
    int j, r;
    N[0] = 1.0;
    for (j = 1; j <= p; j++) {
        double saved = 0.0;
        left[j] = t - kn[s + 1 - j];
        right[j] = kn[s + j] - t;
        for (r = 0; r < j; r++) {
            double den = right[r + 1] + left[j - r];
            double tmp = den != 0.0 ? N[r] / den : 0.0;
            N[r] = saved + right[r + 1] * tmp;
            saved = left[j - r] * tmp;
        }
        N[j] = saved;
    }
}

static void eval_point(const usti_iges_raw *r, double u, double v, double *out)
{
    double Nu[UST_BSPLINE_DEG_MAX + 1], Nv[UST_BSPLINE_DEG_MAX + 1];
    double hw = 0.0, hx = 0.0, hy = 0.0, hz = 0.0;
    int su = find_span(r->knots_u, r->count_u, r->degree_u, u);
    int sv = find_span(r->knots_v, r->count_v, r->degree_v, v);
    int i, j;
    basis(r->knots_u, su, r->degree_u, u, Nu);
    basis(r->knots_v, sv, r->degree_v, v, Nv);
    for (j = 0; j <= r->degree_v; j++) {
        for (i = 0; i <= r->degree_u; i++) {
            size_t idx = (size_t)(su - r->degree_u + i) +
                         (size_t)(sv - r->degree_v + j) * (size_t)r->count_u;
            double w = r->weights[idx] * Nu[i] * Nv[j];
            hw += w;
            hx += w * r->xyz[3 * idx];
            hy += w * r->xyz[3 * idx + 1];
            hz += w * r->xyz[3 * idx + 2];
        }
    }
    if (hw == 0.0) {
        hw = 1.0;
    }
    out[0] = hx / hw;
    out[1] = hy / hw;
    out[2] = hz / hw;
}

/* sqrt in double through the core's ust_real sqrt: scaled into a safe range and
 * refined by one Newton step (the float build's seed has 24 bits). */
static double dsqrt(double q)
{
    double s = 1.0, x;
    if (!(q > 0.0)) {
        return 0.0;
    }
    if (q - q != q - q) {
        return q; /* infinite: the scaling below would never end */
    }
    while (q > 1e30) {
        q *= 1e-30;
        s *= 1e15;
    }
    while (q < 1e-30) {
        q *= 1e30;
        s *= 1e-15;
    }
    x = (double)usti_sqrt((ust_real)q);
    if (x > 0.0) {
        x = 0.5 * (x + q / x);
    }
    return s * x;
}

static int spans_in(const double *kn, int count, int p, double a, double b)
{
    int i, n = 0;
    for (i = p; i < count; i++) {
        if (kn[i] < kn[i + 1] && kn[i + 1] > a && kn[i] < b) {
            n++;
        }
    }
    return n;
}

static int samples_for(int spans)
{
    long s = 8L * spans + 1;
    if (s < 17) {
        s = 17;
    }
    if (s > UST_IGES_SAMPLES_MAX) {
        s = UST_IGES_SAMPLES_MAX;
    }
    return (int)s;
}

static double tri_area(const double *a, const double *b, const double *c)
{
    double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    return 0.5 * dsqrt(cx * cx + cy * cy + cz * cz);
}

/* The sum of the triangles of an su x sv sampling of [u0, u1] x [v0, v1] by `point`. */
typedef void (*sample_fn)(const void *ctx, double u, double v, double *out);

static ust_status sampled_area(sample_fn point, const void *ctx, int su, int sv, double u0,
                               double u1, double v0, double v1, ust_arena *scratch,
                               double *area, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(scratch);
    double *rows = UST_NEW(scratch, double, (size_t)2 * 3 * (size_t)sv);
    double sum = 0.0;
    int i, j;
    if (rows == NULL) {
        return ust_arena_oom(scratch, diag, "iges");
    }
    for (i = 0; i < su; i++) {
        double u = i == su - 1 ? u1 : u0 + (u1 - u0) * (double)i / (su - 1);
        double *cur = rows + (size_t)(i % 2) * 3 * (size_t)sv;
        double *prev = rows + (size_t)((i + 1) % 2) * 3 * (size_t)sv;
        for (j = 0; j < sv; j++) {
            double v = j == sv - 1 ? v1 : v0 + (v1 - v0) * (double)j / (sv - 1);
            point(ctx, u, v, cur + 3 * j);
        }
        if (i > 0) {
            for (j = 0; j + 1 < sv; j++) {
                const double *p00 = prev + 3 * j, *p01 = prev + 3 * (j + 1);
                const double *p10 = cur + 3 * j, *p11 = cur + 3 * (j + 1);
                sum += tri_area(p00, p10, p11) + tri_area(p00, p11, p01);
            }
        }
    }
    ust_arena_restore(scratch, m);
    if (sum - sum != sum - sum) {
        ust_diag_set(diag, UST_ERANGE,
                     "the control points are too large: the surface's area overflows a "
                     "double");
        return UST_ERANGE;
    }
    *area = sum;
    return UST_OK;
}

static void raw_point(const void *ctx, double u, double v, double *out)
{
    eval_point((const usti_iges_raw *)ctx, u, v, out);
}

static ust_status area_estimate(const usti_iges_raw *r, ust_arena *scratch, double *area,
                                ust_diag *diag)
{
    int su = samples_for(spans_in(r->knots_u, r->count_u, r->degree_u, r->u0, r->u1));
    int sv = samples_for(spans_in(r->knots_v, r->count_v, r->degree_v, r->v0, r->v1));
    return sampled_area(raw_point, r, su, sv, r->u0, r->u1, r->v0, r->v1, scratch, area, diag);
}

/* ---- Other curves and surfaces (built by iges_geom.c) --------------------------------- */

/* The kind of a surface entity type (before it is built: the kind of an unusable one). */
static ust_face_kind kind_of_type(unsigned t)
{
    switch (t) {
    case 108:
    case 190:
        return UST_FACE_PLANE;
    case 114:
        return UST_FACE_SPLINE;
    case 118:
        return UST_FACE_RULED;
    case 120:
        return UST_FACE_REVOLUTION;
    case 122:
        return UST_FACE_TABULATED;
    case 140:
        return UST_FACE_OFFSET;
    case 192:
        return UST_FACE_CYLINDER;
    case 194:
        return UST_FACE_CONE;
    case 196:
        return UST_FACE_SPHERE;
    case 198:
        return UST_FACE_TORUS;
    default:
        return UST_FACE_NURBS;
    }
}

static bool geom_106_form(int32_t f)
{
    return f == 1 || f == 2 || f == 3 || f == 11 || f == 12 || f == 13 || f == 63;
}

/* The `out` of a trial build, carved from scratch (restored by the caller): USTI_IGES_TRIAL
 * bytes for a text of `len` when scratch keeps USTI_IGES_TRIAL_SIDE beside them (always
 * within ust_iges_scratch_size), else half of its free space. */
static ust_status trial_arena(const ust_iges *doc, ust_arena *scratch, ust_arena *sub,
                              ust_diag *diag)
{
    size_t rem = ust_arena_remaining(scratch), want = USTI_IGES_TRIAL(doc->len);
    size_t side = USTI_IGES_TRIAL_SIDE(doc->len);
    if (rem < want || rem - want < side) {
        want = rem / 2u;
    }
    if (ust_arena_split(scratch, want, sub) != UST_OK) {
        return ust_arena_oom(scratch, diag, "iges");
    }
    return UST_OK;
}

static ust_status geom_check_curve(const ust_iges *doc, const ust_iges_entity *e,
                                   ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(scratch);
    ust_arena sub;
    ust_nurbs_curve c;
    ust_status s = trial_arena(doc, scratch, &sub, diag);
    if (s == UST_OK) {
        s = usti_iges_geom_curve(doc, e->de, USTI_IGES_NO_COMPACT, &c, &sub, scratch, diag);
    }
    if (s == UST_ENOMEM) {
        usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
    }
    ust_arena_restore(scratch, m);
    return s;
}

static void nurbs_point(const void *ctx, double u, double v, double *out)
{
    ust_vec3 p;
    p.x = p.y = p.z = 0;
    (void)ust_nurbs_point((const ust_nurbs_surface *)ctx, (ust_real)u, (ust_real)v, &p);
    out[0] = (double)p.x;
    out[1] = (double)p.y;
    out[2] = (double)p.z;
}

/* Area estimate of a built surface: the triangles of an s x s sampling, as for 128. */
static ust_status surface_area_estimate(const ust_nurbs_surface *sf, ust_arena *scratch,
                                        double *area, ust_diag *diag)
{
    int su = samples_for(sf->count_u - sf->degree_u), sv = samples_for(sf->count_v - sf->degree_v);
    return sampled_area(nurbs_point, sf, su, sv, (double)sf->u0, (double)sf->u1, (double)sf->v0,
                        (double)sf->v1, scratch, area, diag);
}

/* Builds surface `e` once (the check of its data) and fills its list entry. */
static ust_status geom_info(const ust_iges *doc, const ust_iges_entity *e,
                            ust_iges_surface_info *inf, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark m = ust_arena_save(scratch);
    ust_arena sub;
    ust_nurbs_surface sf;
    ust_face_kind kind = UST_FACE_NURBS;
    bool unb = false;
    ust_status s = trial_arena(doc, scratch, &sub, diag);
    if (s == UST_OK) {
        s = usti_iges_geom_surface(doc, e->de, USTI_IGES_NO_COMPACT, NULL, &sf, &kind, &unb, &sub,
                                   scratch, diag);
    }
    if (s == UST_OK) {
        inf->kind = kind;
        inf->unbounded = unb;
        inf->degree_u = sf.degree_u;
        inf->degree_v = sf.degree_v;
        inf->count_u = sf.count_u;
        inf->count_v = sf.count_v;
        inf->rational = sf.weights != NULL;
        inf->weights_vary = sf.weights != NULL;
        inf->closed_u = sf.closed_u;
        inf->closed_v = sf.closed_v;
        inf->u0 = (double)sf.u0;
        inf->u1 = (double)sf.u1;
        inf->v0 = (double)sf.v0;
        inf->v1 = (double)sf.v1;
        /* Built in file units (the trial build is not converted). */
        s = surface_area_estimate(&sf, scratch, &inf->area_mm2, diag);
        inf->area_mm2 *= doc->global.mm_per_unit * doc->global.mm_per_unit;
        if (s == UST_OK && !finite_d(inf->area_mm2)) {
            s = ust_diag_set(diag, UST_ERANGE, "the surface's area in mm^2 overflows a double");
        }
    }
    if (s != UST_OK) {
        usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
    }
    ust_arena_restore(scratch, m);
    return s;
}

/* ---- The pass over all entities -------------------------------------------------------- */

static void warn_entity(usti_iges_build *b, const ust_diag *d)
{
    usti_iges_warn(b, d);
}

static void fill_info_128(ust_iges_surface_info *si, const ust_iges_entity *e,
                          const usti_iges_raw *r)
{
    si->degree_u = r->degree_u;
    si->degree_v = r->degree_v;
    si->count_u = r->count_u;
    si->count_v = r->count_v;
    si->rational = r->prop[2] == 0;
    si->weights_vary = r->weights_vary;
    si->closed_u = r->prop[0] != 0;
    si->closed_v = r->prop[1] != 0;
    si->periodic_u = r->prop[3] != 0;
    si->periodic_v = r->prop[4] != 0;
    si->u0 = r->u0;
    si->u1 = r->u1;
    si->v0 = r->v0;
    si->v1 = r->v1;
    (void)e;
}

ust_status usti_iges_entities(ust_iges *doc, usti_iges_build *b, ust_arena *out,
                              ust_arena *scratch, ust_diag *diag)
{
    ust_iges_entity *ents = (ust_iges_entity *)(uintptr_t)doc->entities;
    struct ust_iges_lines *tab = b->tab;
    uint32_t n = doc->entity_count, k, n124 = 0, nsurf = 0, mi = 0, si = 0;
    uint32_t *aux;
    double *mats;
    ust_iges_surface_info *surfs;
    uint8_t *state;
    uint32_t *depth;
    ust_arena_mark sm = ust_arena_save(scratch);
    ust_diag d;
    for (k = 0; k < n; k++) {
        if (ents[k].type == 124) {
            n124++;
        } else if (usti_iges_is_surface_type(ents[k].type)) {
            nsurf++;
        }
    }
    aux = UST_NEW(out, uint32_t, n);
    mats = UST_NEW(out, double, (size_t)n124 * 12u);
    surfs = (ust_iges_surface_info *)ust_arena_calloc(out, nsurf, sizeof *surfs);
    state = (uint8_t *)ust_arena_calloc(scratch, n, 1);
    depth = UST_NEW(scratch, uint32_t, n);
    if (aux == NULL || mats == NULL || surfs == NULL) {
        ust_arena_restore(scratch, sm);
        return ust_arena_oom(out, diag, "iges");
    }
    if (state == NULL || depth == NULL) {
        ust_arena_restore(scratch, sm);
        return ust_arena_oom(scratch, diag, "iges");
    }
    tab->aux = aux;
    tab->matrix = mats;
    /* Builders of composite surfaces (140 on a 128) look surfaces up while the list fills. */
    doc->surfaces = surfs;
    doc->surface_count = nsurf;
    for (k = 0; k < n; k++) {
        aux[k] = UINT32_MAX;
        depth[k] = 0;
        if (ents[k].type == 124) {
            aux[k] = mi++;
        } else if (usti_iges_is_surface_type(ents[k].type)) {
            aux[k] = si++;
        }
    }
    /* 1. Transformation matrices. */
    for (k = 0; k < n; k++) {
        ust_iges_entity *e = &ents[k];
        if (e->type != 124) {
            continue;
        }
        memcpy(&mats[12 * (size_t)aux[k]], usti_iges_identity, sizeof usti_iges_identity);
        if (e->status != UST_OK) {
            continue;
        }
        ust_diag_clear(&d);
        e->status = usti_iges_read_124(doc, e, &mats[12 * (size_t)aux[k]], b, &d);
        if (e->status != UST_OK) {
            warn_entity(b, &d);
        }
    }
    /* 2. Chains: state 0 new, 1 on the current walk, 2 good, 3 bad. */
    for (k = 0; k < n; k++) {
        uint32_t j = k, len = 0, base = 0, i;
        uint8_t result = 2;
        if (state[k] != 0 || ents[k].type == 0) {
            continue;
        }
        for (;;) {
            uint32_t t = ents[j].transform, ti;
            const ust_iges_entity *tg;
            state[j] = 1;
            len++;
            if (t == 0) {
                base = 0;
                break;
            }
            tg = usti_iges_entity(doc, t);
            if (tg == NULL || tg->type != 124 || tg->status != UST_OK) {
                result = 3;
                break;
            }
            ti = (t - 1u) / 2u;
            if (state[ti] == 1) {
                result = 3; /* a cycle */
                break;
            }
            if (state[ti] == 2 || state[ti] == 3) {
                result = state[ti];
                base = depth[ti] + 1u;
                break;
            }
            j = ti;
        }
        for (i = 0, j = k; i < len; i++) {
            uint32_t t = ents[j].transform;
            state[j] = result;
            depth[j] = base + (len - 1u - i);
            if (t == 0 || i + 1 == len) {
                break;
            }
            j = (t - 1u) / 2u;
        }
    }
    for (k = 0; k < n; k++) {
        ust_iges_entity *e = &ents[k];
        unsigned t = e->type;
        bool read = t == 124 || t == 126 || t == 142 || usti_iges_is_surface_type(t) ||
                    usti_iges_geom_curve_type(t);
        if (state[k] == 3 && e->status == UST_OK && read) {
            ust_diag_clear(&d);
            e->status = usti_iges_chain_error(doc, e, false, &d);
            if (e->status == UST_OK) {
                e->status = UST_EPARSE; /* a cycle found by the marks */
                ust_diag_set(&d, UST_EPARSE, "its transformation chain is invalid");
                usti_iges_at(&d, 'D', &tab->sec[USTI_D][e->de - 1u], 49, e->de, e->type);
            }
            warn_entity(b, &d);
        }
    }
    /* 3. Curves, curves on surfaces, composite curves, surfaces. */
    for (k = 0; k < n; k++) {
        ust_iges_entity *e = &ents[k];
        usti_iges_raw raw;
        ust_iges_refs refs;
        ust_arena_mark m = ust_arena_save(scratch);
        ust_status s = UST_OK;
        ust_diag_clear(&d);
        if (e->type == 126 || e->type == 142 || e->type == 102) {
            if (e->status == UST_OK) {
                s = e->type == 126 ? usti_iges_read_bspline(doc, e, true, &raw, NULL, b, &d)
                                   : usti_iges_read_refs(doc, e, &refs, NULL, b, &d);
                e->status = s;
                if (s != UST_OK) {
                    warn_entity(b, &d);
                }
            }
        } else if (usti_iges_geom_curve_type(e->type)) {
            if (e->status == UST_OK && (e->type != 106 || geom_106_form(e->form))) {
                /* Out of memory here makes the entity unusable, not the file. */
                s = geom_check_curve(doc, e, scratch, &d);
                e->status = s;
                if (s != UST_OK) {
                    warn_entity(b, &d);
                }
            }
        } else if (usti_iges_geom_surface_type(e->type)) {
            ust_iges_surface_info *inf = &surfs[aux[k]];
            inf->de = e->de;
            inf->type = e->type;
            inf->form = e->form;
            inf->base_de = e->de;
            inf->base_type = e->type;
            inf->kind = kind_of_type(e->type);
            inf->unbounded = e->type == 190 || e->type == 192 || e->type == 194 ||
                             (e->type == 108 && e->form == 0);
            inf->has_transform = e->transform != 0;
            inf->transform_depth = depth[k];
            inf->dependent = e->subordinate != 0;
            if (e->status == UST_OK) {
                s = geom_info(doc, e, inf, scratch, &d);
                e->status = s;
                if (s != UST_OK) {
                    warn_entity(b, &d);
                }
            }
            inf->status = e->status;
        } else if (e->type == 128) {
            ust_iges_surface_info *inf = &surfs[aux[k]];
            inf->de = e->de;
            inf->type = 128;
            inf->form = e->form;
            inf->base_de = e->de;
            inf->base_type = 128;
            inf->has_transform = e->transform != 0;
            inf->transform_depth = depth[k];
            inf->dependent = e->subordinate != 0;
            if (e->status == UST_OK) {
                s = usti_iges_read_bspline(doc, e, false, &raw, scratch, b, &d);
                if (s == UST_OK) {
                    fill_info_128(inf, e, &raw);
                    s = area_estimate(&raw, scratch, &inf->area_mm2, &d);
                    inf->area_mm2 *= doc->global.mm_per_unit * doc->global.mm_per_unit;
                    if (s == UST_OK && !finite_d(inf->area_mm2)) {
                        s = ust_diag_set(&d, UST_ERANGE, "the surface's area in mm^2 overflows "
                                                         "a double");
                    }
                    if (s == UST_ERANGE) {
                        usti_iges_at(&d, 'D', &tab->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
                        inf->area_mm2 = 0;
                    }
                }
                if (s == UST_ENOMEM) {
                    ust_arena_restore(scratch, sm);
                    if (diag != NULL) {
                        *diag = d;
                    }
                    return s;
                }
                if (s != UST_OK) {
                    warn_entity(b, &d);
                }
                e->status = s;
                if (e->form < 0 || e->form > 9) {
                    ust_diag w;
                    ust_diag_clear(&w);
                    ust_diag_set(&w, UST_OK, "form %d of entity 128 is not an IGES form (0-9)",
                                 (int)e->form);
                    usti_iges_at(&w, 'D', &tab->sec[USTI_D][e->de], 33, e->de, e->type);
                    usti_iges_warn(b, &w);
                }
            }
            inf->status = e->status;
        }
        ust_arena_restore(scratch, m);
    }
    /* 4. Bounded and trimmed surfaces, which take their geometry from a base. */
    for (k = 0; k < n; k++) {
        ust_iges_entity *e = &ents[k];
        ust_iges_refs refs;
        ust_iges_surface_info *inf;
        const ust_iges_entity *base;
        if (e->type != 143 && e->type != 144) {
            continue;
        }
        inf = &surfs[aux[k]];
        inf->de = e->de;
        inf->type = e->type;
        inf->form = e->form;
        inf->dependent = e->subordinate != 0;
        inf->has_transform = e->transform != 0;
        inf->transform_depth = depth[k];
        memset(&refs, 0, sizeof refs);
        if (e->status == UST_OK) {
            ust_diag_clear(&d);
            e->status = usti_iges_read_refs(doc, e, &refs, NULL, b, &d);
            if (e->status != UST_OK) {
                warn_entity(b, &d);
            }
        }
        inf->status = e->status;
        if (e->status != UST_OK) {
            continue;
        }
        base = usti_iges_entity(doc, refs.surface);
        inf->base_de = refs.surface;
        inf->base_type = base != NULL ? base->type : 0;
        inf->kind = kind_of_type(inf->base_type);
        inf->trimmed = e->type == 143 || !refs.outer_is_domain || refs.item_count > 0;
        if (base != NULL && usti_iges_is_surface_type(base->type) && base->type != 143 &&
            base->type != 144) {
            const ust_iges_surface_info *bi = &surfs[aux[(base->de - 1u) / 2u]];
            uint32_t keep_de = inf->de, keep_base = inf->base_de, dep = inf->transform_depth;
            uint16_t keep_type = inf->type, keep_bt = inf->base_type;
            int32_t keep_form = inf->form;
            bool keep_trim = inf->trimmed, keep_dep = inf->dependent, tr = inf->has_transform;
            *inf = *bi;
            inf->de = keep_de;
            inf->type = keep_type;
            inf->form = keep_form;
            inf->base_de = keep_base;
            inf->base_type = keep_bt;
            inf->trimmed = keep_trim;
            inf->dependent = keep_dep;
            inf->has_transform = tr || bi->has_transform;
            inf->transform_depth = dep + bi->transform_depth;
            inf->status = bi->status;
        } else {
            inf->status = UST_EUNSUP;
        }
    }
    ust_arena_restore(scratch, sm);
    doc->surfaces = surfs;
    doc->surface_count = nsurf;
    return UST_OK;
}

/* ---- Queries and getters ---------------------------------------------------------------- */

const ust_iges_surface_info *ust_iges_surface_find(const ust_iges *doc, uint32_t de)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    uint32_t k;
    if (e == NULL || !usti_iges_is_surface_type(e->type)) {
        return NULL;
    }
    k = doc->lines->aux[(de - 1u) / 2u];
    return k < doc->surface_count ? &doc->surfaces[k] : NULL;
}

long ust_iges_surface_largest(const ust_iges *doc)
{
    long best = -1;
    uint32_t i;
    for (i = 0; i < doc->surface_count; i++) {
        const ust_iges_surface_info *s = &doc->surfaces[i], *b;
        if (s->status != UST_OK || s->unbounded) {
            continue;
        }
        if (best < 0) {
            best = (long)i;
            continue;
        }
        b = &doc->surfaces[best];
        if (s->area_mm2 > b->area_mm2) {
            best = (long)i;
        } else if (s->area_mm2 == b->area_mm2) {
            /* The wrapper of a surface carries the whole placement: prefer it to its base. */
            if (s->base_de != s->de && b->base_de == b->de && s->base_de == b->de) {
                best = (long)i;
            }
        }
    }
    return best;
}

/* A surface whose base is not an entity 128: built by iges_geom.c in file units, the
 * wrapper's chain applied, then converted to mm. */
static ust_status geom_get(const ust_iges *doc, const ust_iges_entity *e,
                           const ust_iges_entity *base, unsigned flags, const ust_vec3 *box,
                           ust_nurbs_surface *s, ust_arena *out, ust_arena *scratch,
                           ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out);
    double scale = (flags & UST_IGES_FILE_UNITS) ? 1.0 : doc->global.mm_per_unit, m[12];
    ust_vec3 fb[2];
    ust_nurbs_surface r;
    ust_status st;
    size_t i, n;
    if (box != NULL && scale != 1.0) {
        fb[0] = usti_v3_scale(box[0], (ust_real)(1.0 / scale));
        fb[1] = usti_v3_scale(box[1], (ust_real)(1.0 / scale));
        box = fb;
    }
    st = usti_iges_geom_surface(doc, base->de, flags | UST_IGES_FILE_UNITS, box, &r, NULL, NULL,
                                out, scratch, diag);
    if (st != UST_OK) {
        return st;
    }
    n = (size_t)r.count_u * (size_t)r.count_v;
    if (e != base && !(flags & UST_IGES_NO_TRANSFORM)) {
        usti_iges_chain(doc, e->transform, m);
        if (!usti_iges_is_identity(m)) {
            ust_vec3 *p = (ust_vec3 *)(uintptr_t)r.ctrl;
            for (i = 0; i < n; i++) {
                double q[3];
                q[0] = (double)p[i].x;
                q[1] = (double)p[i].y;
                q[2] = (double)p[i].z;
                usti_iges_map_point(m, true, 1.0, q, &p[i]);
            }
        }
    }
    if (scale != 1.0) {
        ust_vec3 *p = (ust_vec3 *)(uintptr_t)r.ctrl;
        for (i = 0; i < n; i++) {
            p[i] = usti_v3_scale(p[i], (ust_real)scale);
        }
    }
    st = usti_iges_check_finite(doc, e, NULL, 0, r.ctrl, n, diag);
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        return st;
    }
    *s = r;
    return UST_OK;
}

ust_status ust_iges_surface_get(const ust_iges *doc, uint32_t de, unsigned flags,
                                ust_nurbs_surface *s, ust_arena *out, ust_arena *scratch,
                                ust_diag *diag)
{
    return ust_iges_surface_get_cover(doc, de, flags, NULL, s, out, scratch, diag);
}

ust_status ust_iges_surface_get_cover(const ust_iges *doc, uint32_t de, unsigned flags,
                                      const ust_vec3 *box, ust_nurbs_surface *s,
                                      ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    const ust_iges_surface_info *inf = ust_iges_surface_find(doc, de);
    const ust_iges_entity *e, *base;
    double m[12], mb[12];
    double scale = (flags & UST_IGES_FILE_UNITS) ? 1.0 : doc->global.mm_per_unit;
    ust_status st;
    if (inf == NULL) {
        const ust_iges_entity *x = usti_iges_entity(doc, de);
        ust_diag_set(diag, UST_EINVAL, "DE %u is %s%s%s, not a surface (128, 143 or 144)",
                     (unsigned)de, x != NULL ? "entity " : "no directory entry",
                     x != NULL ? ust_iges_type_name(x->type) : "", "");
        usti_iges_at(diag, 0, NULL, 0, de, x != NULL ? x->type : 0);
        return UST_EINVAL;
    }
    e = usti_iges_entity(doc, de);
    if (usti_iges_geom_surface_type(e->type)) {
        return geom_get(doc, e, e, flags, box, s, out, scratch, diag);
    }
    if (e->type != 128) {
        ust_iges_refs refs;
        if (e->status != UST_OK) {
            st = usti_iges_chain_error(doc, e, true, diag);
            if (st == UST_OK) {
                st = usti_iges_read_refs(doc, e, &refs, NULL, NULL, diag);
            }
            return st != UST_OK ? st : e->status;
        }
        base = usti_iges_entity(doc, inf->base_de);
        if (base != NULL && usti_iges_geom_surface_type(base->type)) {
            return geom_get(doc, e, base, flags, box, s, out, scratch, diag);
        }
        if (base == NULL || base->type != 128) {
            ust_diag_set(diag, UST_EUNSUP,
                         "its base surface, DE %u, is entity %u (%s), which is not converted "
                         "to NURBS",
                         (unsigned)inf->base_de, base != NULL ? (unsigned)base->type : 0u,
                         base != NULL ? ust_iges_type_name(base->type) : "");
            usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
            return UST_EUNSUP;
        }
    } else {
        base = e;
    }
    if (base->status != UST_OK) {
        return usti_iges_base_error(doc, base, false, scratch, diag);
    }
    if (flags & UST_IGES_NO_TRANSFORM) {
        memcpy(m, usti_iges_identity, sizeof usti_iges_identity);
    } else {
        usti_iges_chain(doc, base->transform, m);
        if (e != base) {
            usti_iges_chain(doc, e->transform, mb);
            usti_iges_mat_mul(mb, m, m);
        }
    }
    return usti_iges_nurbs_128(doc, base, m, scale, s, out, scratch, diag);
}

ust_status ust_iges_surface_maps(const ust_iges *doc, uint32_t de, ust_nurbs_map *mu,
                                 ust_nurbs_map *mv, ust_arena *out, ust_arena *scratch,
                                 ust_diag *diag)
{
    const ust_iges_surface_info *inf = ust_iges_surface_find(doc, de);
    const ust_iges_entity *base;
    if (inf == NULL) {
        ust_diag_set(diag, UST_EINVAL, "DE %u is not a surface of the document", (unsigned)de);
        usti_iges_at(diag, 0, NULL, 0, de, 0);
        return UST_EINVAL;
    }
    base = usti_iges_entity(doc, inf->base_de);
    if (base != NULL && usti_iges_geom_surface_type(base->type)) {
        return usti_iges_geom_maps(doc, base->de, mu, mv, out, scratch, diag);
    }
    memset(mu, 0, sizeof *mu);
    memset(mv, 0, sizeof *mv);
    mu->pre1 = mu->post1 = mv->pre1 = mv->post1 = UST_R(1.0);
    return UST_OK;
}

ust_status ust_iges_curve_get(const ust_iges *doc, uint32_t de, unsigned flags,
                              ust_iges_curve *c, ust_arena *out, ust_arena *scratch,
                              ust_diag *diag)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_iges_raw raw;
    double m[12], scale = (flags & UST_IGES_FILE_UNITS) ? 1.0 : doc->global.mm_per_unit;
    double n[3], len;
    bool apply;
    size_t i;
    ust_iges_curve r;
    ust_vec3 *cp;
    ust_status st;
    if (e != NULL && usti_iges_geom_curve_type(e->type)) {
        return usti_iges_geom_curve(doc, de, flags, c, out, scratch, diag);
    }
    if (e == NULL || e->type != 126) {
        ust_diag_set(diag, UST_EINVAL,
                     "DE %u is not a curve (entity 100, 102, 104, 106, 110, 112, 126 or 130)",
                     (unsigned)de);
        usti_iges_at(diag, 0, NULL, 0, de, e != NULL ? e->type : 0);
        return UST_EINVAL;
    }
    if (e->status != UST_OK) {
        return usti_iges_base_error(doc, e, true, scratch, diag);
    }
    st = usti_iges_read_bspline(doc, e, true, &raw, scratch, NULL, diag);
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return st;
    }
    if (flags & UST_IGES_NO_TRANSFORM) {
        memcpy(m, usti_iges_identity, sizeof usti_iges_identity);
    } else {
        usti_iges_chain(doc, e->transform, m);
    }
    apply = !usti_iges_is_identity(m);
    memset(&r, 0, sizeof r);
    r.degree = raw.degree_u;
    r.count = raw.count_u;
    r.knots = usti_iges_copy_reals(out, raw.knots_u,
                                   (size_t)raw.count_u + (size_t)raw.degree_u + 1u);
    r.weights = raw.weights_one ? NULL
                                : usti_iges_copy_reals(out, raw.weights, (size_t)raw.count_u);
    cp = UST_NEW(out, ust_vec3, (size_t)raw.count_u);
    if (r.knots == NULL || (!raw.weights_one && r.weights == NULL) || cp == NULL) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return ust_arena_oom(out, diag, "iges");
    }
    for (i = 0; i < (size_t)raw.count_u; i++) {
        usti_iges_map_point(m, apply, scale, &raw.xyz[3 * i], &cp[i]);
    }
    r.ctrl = cp;
    r.t0 = (ust_real)raw.u0;
    r.t1 = (ust_real)raw.u1;
    st = usti_iges_check_finite(doc, e, r.knots, (size_t)r.count + (size_t)r.degree + 1u, cp,
                                (size_t)r.count, diag);
    if (st == UST_OK && r.weights != NULL) {
        st = usti_iges_check_finite(doc, e, r.weights, (size_t)r.count, NULL, 0, diag);
    }
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return st;
    }
    n[0] = raw.normal[0];
    n[1] = raw.normal[1];
    n[2] = raw.normal[2];
    if (apply) {
        double t0 = m[0] * n[0] + m[1] * n[1] + m[2] * n[2];
        double t1 = m[4] * n[0] + m[5] * n[1] + m[6] * n[2];
        double t2 = m[8] * n[0] + m[9] * n[1] + m[10] * n[2];
        len = dsqrt(t0 * t0 + t1 * t1 + t2 * t2);
        if (len > 0.0) {
            n[0] = t0 / len;
            n[1] = t1 / len;
            n[2] = t2 / len;
        }
    }
    r.normal.x = (ust_real)n[0];
    r.normal.y = (ust_real)n[1];
    r.normal.z = (ust_real)n[2];
    r.planar = raw.prop[0] != 0;
    r.closed = raw.prop[1] != 0;
    r.rational = raw.prop[2] == 0;
    r.periodic = raw.prop[3] != 0;
    ust_arena_restore(scratch, ms);
    *c = r;
    return UST_OK;
}

ust_status ust_iges_refs_get(const ust_iges *doc, uint32_t de, ust_iges_refs *r,
                             ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    ust_arena_mark mo = ust_arena_save(out);
    ust_iges_refs tmp;
    ust_status st;
    (void)scratch;
    if (e == NULL || (e->type != 102 && e->type != 142 && e->type != 143 && e->type != 144)) {
        ust_diag_set(diag, UST_EINVAL, "DE %u is not an entity 102, 142, 143 or 144",
                     (unsigned)de);
        usti_iges_at(diag, 0, NULL, 0, de, e != NULL ? e->type : 0);
        return UST_EINVAL;
    }
    if (e->status != UST_OK) {
        st = usti_iges_chain_error(doc, e, true, diag);
        if (st != UST_OK) {
            return st;
        }
    }
    st = usti_iges_read_refs(doc, e, &tmp, out, NULL, diag);
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        return st;
    }
    *r = tmp;
    return UST_OK;
}

ust_status ust_iges_param(const ust_iges *doc, uint32_t de, uint32_t index, int *kind,
                          double *value, ust_diag *diag)
{
    const ust_iges_entity *e = usti_iges_entity(doc, de);
    usti_iges_stream st;
    usti_iges_tok tk;
    uint32_t i;
    if (e == NULL || e->type == 0) {
        ust_diag_set(diag, UST_EINVAL, "DE %u is not a directory entry", (unsigned)de);
        usti_iges_at(diag, 0, NULL, 0, de, 0);
        return UST_EINVAL;
    }
    TRY(usti_iges_open(doc, e, &st, NULL, diag));
    if (index == 0) {
        *kind = UST_IGES_INT;
        *value = (double)e->type;
        return UST_OK;
    }
    for (i = 1; i <= index; i++) {
        if (st.done) {
            ust_diag_set(diag, UST_EINVAL, "the entity has only %u parameters",
                         (unsigned)(i - 1u));
            usti_iges_at(diag, 'P', NULL, 0, de, e->type);
            return UST_EINVAL;
        }
        TRY(usti_iges_next(&st, &tk, diag));
    }
    *kind = tk.kind;
    *value = (tk.kind == UST_IGES_INT || tk.kind == UST_IGES_REAL) ? tk.r : 0.0;
    return UST_OK;
}
