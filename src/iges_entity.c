/* IGES entities 128 (rational B-spline surface), 126 (rational B-spline curve), 124
 * (transformation matrix), 142 (curve on surface), 102 (composite curve), 143 (bounded
 * surface), 144 (trimmed surface): decoding, validation and the 124 chains. The pass over
 * all entities and the public getters are in iges_catalog.c.
 * SPDX-License-Identifier: MIT
 *
 * References: IGES 5.3 sections 4.21 (entity 124), 4.23 (126), 4.24 (128), 4.32 (142),
 * 4.4 (102), 4.33 (143), 4.34 (144). Each entity is read in O(its parameters): its
 * parameters are counted first, the counts its header announces are checked against that
 * before any array is allocated, then read once. The 124 chains are resolved by one walk
 * per entity over a functional graph with marks (each entity is finished once):
 * O(entities) in all.
 */
#include "iges_internal.h"

/* Relative slack for U(0)..V(1) outside the knot range, absorbing the rounding of files
 * written with 15-16 digits (1e3 times that rounding). Beyond it the range is an error;
 * inside it the range is clamped to the knots. */
#define RANGE_TOL 1e-12
/* Slack for the orthonormality of a 124 rotation (forms 0 and 1), above the rounding of
 * 8-digit writers. */
#define ORTHO_TOL 1e-6

#define TRY(e) USTI_TRY(e)

/* "i" or "i,j" (j < 0: one index) into buf (at least 24 bytes). */
static void index_name(char *buf, int i, int j)
{
    char t[12];
    int n = 0, k = 0, pass;
    for (pass = 0; pass < (j < 0 ? 1 : 2); pass++) {
        int v = pass == 0 ? i : j, m = 0;
        if (pass == 1) {
            buf[n++] = ',';
        }
        do {
            t[m++] = (char)('0' + v % 10);
            v /= 10;
        } while (v > 0 && m < 11);
        for (k = m - 1; k >= 0; k--) {
            buf[n++] = t[k];
        }
    }
    buf[n] = '\0';
}

static ust_status value_error(const usti_iges_stream *st, ust_diag *diag)
{
    usti_iges_pos_at(st, st->tok_pos, diag);
    return diag != NULL ? diag->code : UST_EPARSE;
}

/* ---- Entity types ----------------------------------------------------------------------- */

typedef struct type_name {
    unsigned type;
    const char *name;
} type_name;

static const type_name type_names[] = {
    {0, "null"},
    {100, "circular arc"},
    {102, "composite curve"},
    {104, "conic arc"},
    {106, "copious data"},
    {108, "plane"},
    {110, "line"},
    {112, "parametric spline curve"},
    {114, "parametric spline surface"},
    {116, "point"},
    {118, "ruled surface"},
    {120, "surface of revolution"},
    {122, "tabulated cylinder"},
    {123, "direction"},
    {124, "transformation matrix"},
    {125, "flash"},
    {126, "rational B-spline curve"},
    {128, "rational B-spline surface"},
    {130, "offset curve"},
    {132, "connect point"},
    {134, "node"},
    {136, "finite element"},
    {140, "offset surface"},
    {141, "boundary"},
    {142, "curve on a parametric surface"},
    {143, "bounded surface"},
    {144, "trimmed surface"},
    {150, "block"},
    {152, "right angular wedge"},
    {154, "right circular cylinder"},
    {156, "right circular cone frustum"},
    {158, "sphere"},
    {160, "torus"},
    {162, "solid of revolution"},
    {164, "solid of linear extrusion"},
    {168, "ellipsoid"},
    {180, "boolean tree"},
    {184, "solid assembly"},
    {186, "manifold solid B-rep object"},
    {190, "plane surface"},
    {192, "right circular cylindrical surface"},
    {194, "right circular conical surface"},
    {196, "spherical surface"},
    {198, "toroidal surface"},
    {202, "angular dimension"},
    {206, "diameter dimension"},
    {210, "general label"},
    {212, "general note"},
    {214, "leader (arrow)"},
    {216, "linear dimension"},
    {218, "ordinate dimension"},
    {220, "point dimension"},
    {222, "radius dimension"},
    {228, "general symbol"},
    {230, "sectioned area"},
    {302, "associativity definition"},
    {304, "line font definition"},
    {306, "macro definition"},
    {308, "subfigure definition"},
    {310, "text font definition"},
    {312, "text display template"},
    {314, "color definition"},
    {316, "units data"},
    {320, "network subfigure definition"},
    {322, "attribute table definition"},
    {402, "associativity instance"},
    {404, "drawing"},
    {406, "property"},
    {408, "singular subfigure instance"},
    {410, "view"},
    {412, "rectangular array subfigure instance"},
    {414, "circular array subfigure instance"},
    {416, "external reference"},
    {418, "nodal load/constraint"},
    {420, "network subfigure instance"},
    {422, "attribute table instance"},
    {430, "solid instance"},
    {502, "vertex"},
    {504, "edge"},
    {508, "loop"},
    {510, "face"},
    {514, "shell"},
};

const char *ust_iges_type_name(unsigned type)
{
    size_t lo = 0, hi = sizeof type_names / sizeof type_names[0];
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (type_names[mid].type == type) {
            return type_names[mid].name;
        }
        if (type_names[mid].type < type) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return "";
}

bool usti_iges_is_surface_type(unsigned t)
{
    return t == 108 || t == 114 || t == 118 || t == 120 || t == 122 || t == 128 ||
           t == 140 || t == 143 || t == 144 || (t >= 190 && t <= 198 && t % 2 == 0);
}
/* ---- Entities 128 and 126 ------------------------------------------------------------- */

static ust_status read_knots(usti_iges_stream *st, uint32_t n, int m, double *dst,
                             const char *dir, double *first, double *lo, double *hi,
                             int count, ust_diag *diag)
{
    uint32_t i;
    double prev = 0.0, x;
    for (i = 0; i < n; i++) {
        TRY(usti_iges_get_real(st, "knot", 0.0, &x, diag));
        if (i > 0 && x < prev) {
            ust_diag_set(diag, UST_EPARSE,
                         "knot %s(%d) = %g is less than the knot before it (%g): knots "
                         "must not decrease",
                         dir, (int)i - m, x, prev);
            return value_error(st, diag);
        }
        if (dst != NULL) {
            dst[i] = x;
        }
        if (i == 0) {
            *first = x;
        }
        if ((int)i == m) {
            *lo = x;
        }
        if ((int)i == count) {
            *hi = x;
        }
        prev = x;
    }
    return UST_OK;
}

/* Checks [a, b] of the direction named `par` against the knots' valid range [lo, hi]:
 * rounding-level excursions are clamped; a range that is empty, reversed or outside the
 * knots beyond that (a Rhino 2001 export writes U0 = 0, U1 = -520) is repaired (issue 13.6)
 * to its intersection with the knot range, or the knot range itself where that is empty,
 * with a warning (when `b` collects them). */
static ust_status check_range(usti_iges_stream *st, uint32_t pos, const char *par,
                              double *a, double *b, double lo, double hi,
                              usti_iges_build *bw, ust_diag *diag)
{
    double tol = RANGE_TOL * ((hi - lo) + (lo < 0 ? -lo : lo) + (hi < 0 ? -hi : hi));
    double a0 = *a, b0 = *b;
    st->tok_pos = pos;
    if (!(lo < hi)) {
        ust_diag_set(diag, UST_EPARSE, "the %s knots leave no parameter range (%g .. %g)", par, lo,
                     hi);
        return value_error(st, diag);
    }
    if (a0 < b0 && a0 >= lo - tol && b0 <= hi + tol) {
        *a = a0 < lo ? lo : a0;
        *b = b0 > hi ? hi : b0;
        return UST_OK;
    }
    *a = a0 > lo ? a0 : lo;
    *b = b0 < hi ? b0 : hi;
    if (!(*a < *b) || !(a0 < b0)) {
        *a = lo;
        *b = hi;
    }
    if (bw != NULL) {
        ust_diag w;
        ust_diag_clear(&w);
        ust_diag_set(&w, UST_OK,
                     "the %s range %g .. %g is %s; read as %g .. %g (within the knot range %g "
                     ".. %g)",
                     par, a0, b0,
                     !(a0 < b0) ? "empty or reversed" : "outside the knot range", *a, *b, lo,
                     hi);
        usti_iges_pos_at(st, pos, &w);
        usti_iges_warn(bw, &w);
    }
    return UST_OK;
}

ust_status usti_iges_read_bspline(const ust_iges *doc, const ust_iges_entity *e, bool curve,
                                  usti_iges_raw *r, ust_arena *a, usti_iges_build *b,
                                  ust_diag *diag)
{
    usti_iges_stream st;
    int32_t k1, k2 = 0, m1, m2 = 0;
    int nprop = curve ? 4 : 5, i;
    uint32_t rem, pos_head, pos_range;
    uint64_t nku, nkv, ncp, need;
    double first, x;
    size_t idx;
    memset(r, 0, sizeof *r);
    TRY(usti_iges_open(doc, e, &st, b, diag));
    pos_head = st.pos;
    TRY(usti_iges_get_int(&st, curve ? "K" : "K1", -1, &k1, diag));
    if (!curve) {
        TRY(usti_iges_get_int(&st, "K2", -1, &k2, diag));
    }
    TRY(usti_iges_get_int(&st, curve ? "M" : "M1", -1, &m1, diag));
    if (!curve) {
        TRY(usti_iges_get_int(&st, "M2", -1, &m2, diag));
    }
    for (i = 0; i < nprop; i++) {
        TRY(usti_iges_get_int(&st, "PROP", 0, &r->prop[i], diag));
        if (r->prop[i] != 0 && r->prop[i] != 1) {
            if (b != NULL) {
                ust_diag w;
                ust_diag_clear(&w);
                ust_diag_set(&w, UST_OK, "PROP%d = %d should be 0 or 1; read as 1", i + 1,
                             (int)r->prop[i]);
                usti_iges_pos_at(&st, st.tok_pos, &w);
                usti_iges_warn(b, &w);
            }
            r->prop[i] = 1;
        }
    }
    st.tok_pos = pos_head;
    for (i = 0; i < (curve ? 1 : 2); i++) {
        int32_t k = i == 0 ? k1 : k2, m = i == 0 ? m1 : m2;
        const char *dn = curve ? "" : (i == 0 ? "1" : "2");
        if (m < 1) {
            ust_diag_set(diag, UST_EPARSE, "degree M%s = %d: a B-spline needs degree >= 1",
                         dn, (int)m);
            return value_error(&st, diag);
        }
        if (m > UST_BSPLINE_DEG_MAX) {
            ust_diag_set(diag, UST_ELIMIT, "degree M%s = %d exceeds UST_BSPLINE_DEG_MAX (%d)",
                         dn, (int)m, UST_BSPLINE_DEG_MAX);
            return value_error(&st, diag);
        }
        if (k < m || k > INT32_MAX - m - 2) {
            ust_diag_set(diag, UST_EPARSE,
                         "K%s = %d with degree %d: a B-spline of degree M needs K >= M "
                         "(K + 1 control points)",
                         dn, (int)k, (int)m);
            return value_error(&st, diag);
        }
    }
    TRY(usti_iges_count(&st, &rem, diag));
    nku = (uint64_t)k1 + (uint64_t)m1 + 2u;
    nkv = curve ? 0u : (uint64_t)k2 + (uint64_t)m2 + 2u;
    ncp = ((uint64_t)k1 + 1u) * (curve ? 1u : ((uint64_t)k2 + 1u));
    need = nku + nkv + 4u * ncp + (curve ? 5u : 4u);
    if (need > rem + (curve ? 3u : 0u)) {
        ust_diag_set(diag, UST_EPARSE,
                     "%s%d x %d control points of degree %d x %d need %lu parameters but "
                     "the entity has %lu",
                     curve ? "" : "", (int)k1 + 1, curve ? 1 : (int)k2 + 1, (int)m1,
                     curve ? 0 : (int)m2, (unsigned long)need, (unsigned long)rem);
        return value_error(&st, diag);
    }
    r->k1 = k1;
    r->k2 = k2;
    r->m1 = m1;
    r->m2 = m2;
    r->count_u = k1 + 1;
    r->count_v = curve ? 1 : k2 + 1;
    r->degree_u = m1;
    r->degree_v = m2;
    if (a != NULL) {
        r->knots_u = UST_NEW(a, double, (size_t)nku);
        r->knots_v = curve ? NULL : UST_NEW(a, double, (size_t)nkv);
        r->weights = UST_NEW(a, double, (size_t)ncp);
        r->xyz = UST_NEW(a, double, (size_t)ncp * 3u);
        if (r->knots_u == NULL || (!curve && r->knots_v == NULL) || r->weights == NULL ||
            r->xyz == NULL) {
            return ust_arena_oom(a, diag, "iges");
        }
    }
    {
        double lo_u = 0, hi_u = 0, lo_v = 0, hi_v = 0;
        TRY(read_knots(&st, (uint32_t)nku, m1, r->knots_u, curve ? "T" : "S", &first, &lo_u,
                       &hi_u, k1 + 1, diag));
        if (!curve) {
            TRY(read_knots(&st, (uint32_t)nkv, m2, r->knots_v, "T", &first, &lo_v, &hi_v,
                           k2 + 1, diag));
        }
        r->weights_vary = false;
        r->weights_one = true;
        for (idx = 0; idx < (size_t)ncp; idx++) {
            TRY(usti_iges_get_real(&st, "weight", 0.0, &x, diag));
            if (!(x > 0.0)) {
                int wi = (int)(idx % (size_t)r->count_u), wj = (int)(idx / (size_t)r->count_u);
                char wn[32];
                index_name(wn, wi, curve ? -1 : wj);
                if (x == 0.0) {
                    ust_diag_set(diag, UST_EPARSE, "weight W(%s) is zero: weights must be "
                                                   "positive",
                                 wn);
                } else {
                    ust_diag_set(diag, UST_EPARSE, "weight W(%s) = %g: weights must be positive",
                                 wn, x);
                }
                return value_error(&st, diag);
            }
            if (idx == 0) {
                first = x;
            } else if (x != first) {
                r->weights_vary = true;
            }
            if (x != 1.0) {
                r->weights_one = false;
            }
            if (r->weights != NULL) {
                r->weights[idx] = x;
            }
        }
        for (idx = 0; idx < (size_t)ncp * 3u; idx++) {
            TRY(usti_iges_get_real(&st, "control point coordinate", 0.0, &x, diag));
            if (r->xyz != NULL) {
                r->xyz[idx] = x;
            }
        }
        pos_range = st.pos;
        TRY(usti_iges_get_real(&st, curve ? "V(0)" : "U(0)", 0.0, &r->u0, diag));
        TRY(usti_iges_get_real(&st, curve ? "V(1)" : "U(1)", 0.0, &r->u1, diag));
        if (!curve) {
            TRY(usti_iges_get_real(&st, "V(0)", 0.0, &r->v0, diag));
            TRY(usti_iges_get_real(&st, "V(1)", 0.0, &r->v1, diag));
        } else {
            for (i = 0; i < 3; i++) {
                if (st.done) {
                    break; /* some writers omit the normal of a non-planar curve */
                }
                TRY(usti_iges_get_real(&st, "normal", 0.0, &r->normal[i], diag));
            }
        }
        TRY(check_range(&st, pos_range, curve ? "t" : "u", &r->u0, &r->u1, lo_u, hi_u, b,
                        diag));
        if (!curve) {
            TRY(check_range(&st, pos_range, "v", &r->v0, &r->v1, lo_v, hi_v, b, diag));
        }
    }
    if (b != NULL && r->prop[2] == 1 && r->weights_vary) {
        ust_diag w;
        ust_diag_clear(&w);
        ust_diag_set(&w, UST_OK,
                     "PROP3 = 1 says polynomial but the weights differ; the weights are used");
        usti_iges_pos_at(&st, pos_head, &w);
        usti_iges_warn(b, &w);
    }
    return UST_OK;
}

/* ---- Entity 124 ------------------------------------------------------------------------- */

ust_status usti_iges_read_124(const ust_iges *doc, const ust_iges_entity *e, double *m,
                              usti_iges_build *b, ust_diag *diag)
{
    static const char *const names[12] = {"R11", "R12", "R13", "T1", "R21", "R22",
                                          "R23", "T2",  "R31", "R32", "R33", "T3"};
    usti_iges_stream st;
    int i, r, c;
    double err = 0.0, det;
    TRY(usti_iges_open(doc, e, &st, b, diag));
    for (i = 0; i < 12; i++) {
        TRY(usti_iges_get_real(&st, names[i], 0.0, &m[i], diag));
    }
    if (b == NULL) {
        return UST_OK;
    }
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++) {
            double d = m[4 * r] * m[4 * c] + m[4 * r + 1] * m[4 * c + 1] +
                       m[4 * r + 2] * m[4 * c + 2] - (r == c ? 1.0 : 0.0);
            err = d < 0 ? (err > -d ? err : -d) : (err > d ? err : d);
        }
    }
    det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
          m[2] * (m[4] * m[9] - m[5] * m[8]);
    if ((e->form == 0 || e->form == 1) &&
        (err > ORTHO_TOL || (e->form == 0 && det < 0) || (e->form == 1 && det > 0))) {
        ust_diag w;
        ust_diag_clear(&w);
        ust_diag_set(&w, UST_OK,
                     "the rotation is not orthonormal with determinant %s1 as form %d "
                     "requires (error %g, determinant %g); it is applied as given",
                     e->form == 0 ? "+" : "-", (int)e->form, err, det);
        usti_iges_pos_at(&st, 0, &w);
        usti_iges_warn(b, &w);
    } else if (e->form != 0 && e->form != 1 && e->form != 10 && e->form != 11 &&
               e->form != 12) {
        ust_diag w;
        ust_diag_clear(&w);
        ust_diag_set(&w, UST_OK, "form %d of entity 124 is not an IGES form (0, 1, 10-12)",
                     (int)e->form);
        usti_iges_at(&w, 'D', &doc->lines->sec[USTI_D][e->de], 33, e->de, e->type);
        usti_iges_warn(b, &w);
    }
    return UST_OK;
}

void usti_iges_mat_mul(const double *a, const double *b, double *out)
{
    /* out = a o b: out(x) = a(b(x)), 3x4 row-major affine maps. */
    double t[12];
    int r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 4; c++) {
            t[4 * r + c] = a[4 * r] * b[c] + a[4 * r + 1] * b[4 + c] + a[4 * r + 2] * b[8 + c] +
                           (c == 3 ? a[4 * r + 3] : 0.0);
        }
    }
    memcpy(out, t, sizeof t);
}

const double usti_iges_identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

void usti_iges_chain(const ust_iges *doc, uint32_t tde, double m[12])
{
    uint32_t steps = 0;
    memcpy(m, usti_iges_identity, sizeof usti_iges_identity);
    while (tde != 0 && steps <= doc->entity_count) {
        const ust_iges_entity *t = usti_iges_entity(doc, tde);
        uint32_t k;
        if (t == NULL || t->type != 124) {
            break;
        }
        k = (tde - 1u) / 2u;
        usti_iges_mat_mul(&doc->lines->matrix[12 * (size_t)doc->lines->aux[k]], m, m);
        tde = t->transform;
        steps++;
    }
}

static ust_status chain_fail(const ust_iges *doc, const ust_iges_entity *from, ust_diag *diag)
{
    usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][from->de - 1u], 49, from->de,
                 from->type);
    return UST_EPARSE;
}

/* The error of an invalid 124 chain from entity `from`: the whole chain is walked when
 * `full` (getters), else only its first link is looked at (the parse, which finds the
 * bad chains with marks in linear time). Returns UST_OK if nothing is wrong. */
ust_status usti_iges_chain_error(const ust_iges *doc, const ust_iges_entity *from, bool full,
                                 ust_diag *diag)
{
    uint32_t tde = from->transform, steps = 0, prev = from->de;
    while (tde != 0) {
        const ust_iges_entity *t = usti_iges_entity(doc, tde);
        if (t == NULL) {
            ust_diag_set(diag, UST_EPARSE,
                         "transformation pointer %u (from DE %u) is not a directory entry",
                         (unsigned)tde, (unsigned)prev);
            return chain_fail(doc, from, diag);
        }
        if (t->type != 124) {
            ust_diag_set(diag, UST_EPARSE,
                         "transformation pointer %u (from DE %u) is entity %u, not 124",
                         (unsigned)tde, (unsigned)prev, (unsigned)t->type);
            return chain_fail(doc, from, diag);
        }
        if (!full) {
            if (t->status != UST_OK) {
                ust_diag_set(diag, UST_EPARSE,
                             "its transformation, entity 124 DE %u, is invalid or in a "
                             "cycle",
                             (unsigned)tde);
            } else {
                ust_diag_set(diag, UST_EPARSE,
                             "the transformation chain through entity 124 DE %u has a cycle "
                             "or an invalid entity 124",
                             (unsigned)tde);
            }
            return chain_fail(doc, from, diag);
        }
        if (steps > doc->entity_count) {
            ust_diag_set(diag, UST_EPARSE,
                         "the transformation matrices form a cycle (through DE %u)",
                         (unsigned)tde);
            return chain_fail(doc, from, diag);
        }
        prev = tde;
        tde = t->transform;
        steps++;
    }
    for (tde = from->transform; tde != 0;) {
        const ust_iges_entity *t = usti_iges_entity(doc, tde);
        if (t->status != UST_OK) {
            ust_diag_set(diag, UST_EPARSE, "its transformation, entity 124 DE %u, is invalid",
                         (unsigned)tde);
            return chain_fail(doc, from, diag);
        }
        tde = t->transform;
    }
    return UST_OK;
}

ust_status usti_iges_chain_check(const ust_iges *doc, const ust_iges_entity *e, ust_diag *diag)
{
    return usti_iges_chain_error(doc, e, true, diag);
}

/* ---- Entities 102, 142, 143, 144 ------------------------------------------------------ */

ust_status usti_iges_get_ptr(const ust_iges *doc, usti_iges_stream *st, const char *what,
                            bool allow_zero, uint32_t *v, ust_diag *diag)
{
    int32_t x;
    TRY(usti_iges_get_int(st, what, 0, &x, diag));
    if (x < 0) {
        x = -x; /* a negated pointer marks a reversed or special use; the DE is |x| */
    }
    if (x == 0 && !allow_zero) {
        ust_diag_set(diag, UST_EPARSE, "%s (parameter %u) is 0: a directory entry is needed",
                     what, (unsigned)st->index);
        return value_error(st, diag);
    }
    if (x != 0 && usti_iges_entity(doc, (uint32_t)x) == NULL) {
        ust_diag_set(diag, UST_EPARSE,
                     "%s (parameter %u) is %d, which is not the DE of a directory entry", what,
                     (unsigned)st->index, (int)x);
        return value_error(st, diag);
    }
    *v = (uint32_t)x;
    return UST_OK;
}

static ust_status want_type(const ust_iges *doc, usti_iges_stream *st, uint32_t de,
                            const char *what, bool surface, unsigned type, ust_diag *diag)
{
    const ust_iges_entity *t = usti_iges_entity(doc, de);
    if (t == NULL) {
        return UST_OK;
    }
    if (surface ? !usti_iges_is_surface_type(t->type) : t->type != type) {
        ust_diag_set(diag, UST_EPARSE, "%s DE %u is entity %u (%s), not %s", what, (unsigned)de,
                     (unsigned)t->type, ust_iges_type_name(t->type),
                     surface ? "a surface" : ust_iges_type_name(type));
        return value_error(st, diag);
    }
    return UST_OK;
}

/* Reads entity 102, 142, 143 or 144; items into `a` (NULL: checked only). */
ust_status usti_iges_read_refs(const ust_iges *doc, const ust_iges_entity *e,
                               ust_iges_refs *r, ust_arena *a, usti_iges_build *b,
                               ust_diag *diag)
{
    usti_iges_stream st;
    int32_t n = 0, x;
    uint32_t rem, i, *items = NULL, p;
    memset(r, 0, sizeof *r);
    r->de = e->de;
    r->type = e->type;
    TRY(usti_iges_open(doc, e, &st, b, diag));
    switch (e->type) {
    case 142:
        TRY(usti_iges_get_int(&st, "CRTN", 0, &r->creation, diag));
        TRY(usti_iges_get_ptr(doc, &st, "SPTR", false, &r->surface, diag));
        TRY(want_type(doc, &st, r->surface, "SPTR", true, 0, diag));
        TRY(usti_iges_get_ptr(doc, &st, "BPTR", true, &r->param_curve, diag));
        TRY(usti_iges_get_ptr(doc, &st, "CPTR", true, &r->model_curve, diag));
        TRY(usti_iges_get_int(&st, "PREF", 0, &r->preference, diag));
        return UST_OK;
    case 102:
        TRY(usti_iges_get_int(&st, "N", 0, &n, diag));
        break;
    case 143:
        TRY(usti_iges_get_int(&st, "TYPE", 0, &r->bound_type, diag));
        TRY(usti_iges_get_ptr(doc, &st, "SPTR", false, &r->surface, diag));
        TRY(want_type(doc, &st, r->surface, "SPTR", true, 0, diag));
        TRY(usti_iges_get_int(&st, "N", 0, &n, diag));
        break;
    case 144:
        TRY(usti_iges_get_ptr(doc, &st, "PTS", false, &r->surface, diag));
        TRY(want_type(doc, &st, r->surface, "PTS", true, 0, diag));
        TRY(usti_iges_get_int(&st, "N1", 0, &x, diag));
        r->outer_is_domain = x == 0;
        TRY(usti_iges_get_int(&st, "N2", 0, &n, diag));
        TRY(usti_iges_get_ptr(doc, &st, "PTO", r->outer_is_domain, &r->outer, diag));
        if (r->outer != 0) {
            TRY(want_type(doc, &st, r->outer, "PTO", false, 142, diag));
        }
        break;
    default:
        ust_diag_set(diag, UST_EINVAL, "entity %u has no pointers read by this module",
                     (unsigned)e->type);
        usti_iges_at(diag, 'D', NULL, 0, e->de, e->type);
        return UST_EINVAL;
    }
    p = st.tok_pos;
    TRY(usti_iges_count(&st, &rem, diag));
    if (n < 0 || (uint32_t)n > rem) {
        ust_diag_set(diag, UST_EPARSE, "count %d of pointers, but the entity has %lu more "
                                       "parameters",
                     (int)n, (unsigned long)rem);
        st.tok_pos = p;
        return value_error(&st, diag);
    }
    if (a != NULL && n > 0) {
        items = UST_NEW(a, uint32_t, (size_t)n);
        if (items == NULL) {
            return ust_arena_oom(a, diag, "iges");
        }
    }
    for (i = 0; i < (uint32_t)n; i++) {
        uint32_t v;
        TRY(usti_iges_get_ptr(doc, &st, e->type == 102 ? "curve" : "boundary", false, &v, diag));
        if (e->type == 144) {
            TRY(want_type(doc, &st, v, "PTI", false, 142, diag));
        } else if (e->type == 143) {
            TRY(want_type(doc, &st, v, "BDPT", false, 141, diag));
        }
        if (items != NULL) {
            items[i] = v;
        }
    }
    r->items = items;
    r->item_count = (uint32_t)n;
    return UST_OK;
}

/* ---- Conversion to ust_real ---------------------------------------------------------- */

ust_status usti_iges_base_error(const ust_iges *doc, const ust_iges_entity *e, bool curve,
                                ust_arena *scratch, ust_diag *diag)
{
    usti_iges_raw raw;
    ust_arena_mark m = ust_arena_save(scratch);
    ust_status s;
    s = usti_iges_chain_error(doc, e, true, diag);
    if (s != UST_OK) {
        return s;
    }
    s = usti_iges_read_bspline(doc, e, curve, &raw, NULL, NULL, diag);
    ust_arena_restore(scratch, m);
    if (s == UST_OK) {
        s = e->status;
        if (s == UST_ERANGE) {
            ust_diag_set(diag, s, "the control points are too large: the surface's area "
                                  "overflows a double");
        } else {
            ust_diag_set(diag, s, "the entity cannot be used (%s)", ust_status_str(s));
        }
        usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
    }
    return s;
}

/* Checks that converted reals stayed finite (unit scale, transformation, the float
 * build's range); names the first that did not. */
ust_status usti_iges_check_finite(const ust_iges *doc, const ust_iges_entity *e,
                                  const ust_real *r, size_t n, const ust_vec3 *p, size_t np,
                                  ust_diag *diag)
{
    size_t i;
    for (i = 0; i < n; i++) {
        if (!usti_isfinite(r[i])) {
            ust_diag_set(diag, UST_ERANGE, "knot or weight %lu is beyond the range of ust_real",
                         (unsigned long)i);
            usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
            return UST_ERANGE;
        }
    }
    for (i = 0; i < np; i++) {
        if (!usti_isfinite(p[i].x) || !usti_isfinite(p[i].y) || !usti_isfinite(p[i].z)) {
            ust_diag_set(diag, UST_ERANGE,
                         "control point %lu is beyond the range of ust_real once converted "
                         "to mm and transformed",
                         (unsigned long)i);
            usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][e->de - 1u], 1, e->de, e->type);
            return UST_ERANGE;
        }
    }
    return UST_OK;
}

bool usti_iges_is_identity(const double *m)
{
    return memcmp(m, usti_iges_identity, sizeof usti_iges_identity) == 0;
}

void usti_iges_map_point(const double *m, bool apply, double scale, const double *p,
                         ust_vec3 *o)
{
    double x = p[0], y = p[1], z = p[2];
    if (apply) {
        double tx = m[0] * x + m[1] * y + m[2] * z + m[3];
        double ty = m[4] * x + m[5] * y + m[6] * z + m[7];
        double tz = m[8] * x + m[9] * y + m[10] * z + m[11];
        x = tx;
        y = ty;
        z = tz;
    }
    if (scale != 1.0) {
        x *= scale;
        y *= scale;
        z *= scale;
    }
    o->x = (ust_real)x;
    o->y = (ust_real)y;
    o->z = (ust_real)z;
}

ust_real *usti_iges_copy_reals(ust_arena *out, const double *src, size_t n)
{
    ust_real *d = UST_NEW(out, ust_real, n);
    size_t i;
    if (d != NULL) {
        for (i = 0; i < n; i++) {
            d[i] = (ust_real)src[i];
        }
    }
    return d;
}

/* Entity 128 `base` as a NURBS in `out`: its control points mapped by the 3x4 affine
 * map m (usti_iges_identity: none) and scaled by `scale` (file units to mm), every
 * converted real checked finite. Errors: the entity's own (usti_iges_base_error), its
 * reading's, UST_ERANGE, UST_ENOMEM (out and scratch restored). */
ust_status usti_iges_nurbs_128(const ust_iges *doc, const ust_iges_entity *base,
                               const double *m, double scale, ust_nurbs_surface *s,
                               ust_arena *out, ust_arena *scratch, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out), ms = ust_arena_save(scratch);
    usti_iges_raw raw;
    bool apply;
    size_t ncp, i;
    ust_nurbs_surface r;
    ust_status st;
    if (base->status != UST_OK) {
        return usti_iges_base_error(doc, base, false, scratch, diag);
    }
    st = usti_iges_read_bspline(doc, base, false, &raw, scratch, NULL, diag);
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return st;
    }
    apply = !usti_iges_is_identity(m);
    ncp = (size_t)raw.count_u * (size_t)raw.count_v;
    memset(&r, 0, sizeof r);
    r.degree_u = raw.degree_u;
    r.degree_v = raw.degree_v;
    r.count_u = raw.count_u;
    r.count_v = raw.count_v;
    r.knots_u = usti_iges_copy_reals(out, raw.knots_u,
                                     (size_t)raw.count_u + (size_t)raw.degree_u + 1u);
    r.knots_v = usti_iges_copy_reals(out, raw.knots_v,
                                     (size_t)raw.count_v + (size_t)raw.degree_v + 1u);
    r.weights = raw.weights_one ? NULL : usti_iges_copy_reals(out, raw.weights, ncp);
    {
        ust_vec3 *c = UST_NEW(out, ust_vec3, ncp);
        if (c != NULL) {
            for (i = 0; i < ncp; i++) {
                usti_iges_map_point(m, apply, scale, &raw.xyz[3 * i], &c[i]);
            }
        }
        r.ctrl = c;
    }
    if (r.knots_u == NULL || r.knots_v == NULL || (!raw.weights_one && r.weights == NULL) ||
        r.ctrl == NULL) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return ust_arena_oom(out, diag, "iges");
    }
    r.u0 = (ust_real)raw.u0;
    r.u1 = (ust_real)raw.u1;
    r.v0 = (ust_real)raw.v0;
    r.v1 = (ust_real)raw.v1;
    st = usti_iges_check_finite(doc, base, r.knots_u,
                                (size_t)r.count_u + (size_t)r.degree_u + 1u, r.ctrl, ncp, diag);
    if (st == UST_OK) {
        st = usti_iges_check_finite(doc, base, r.knots_v,
                                    (size_t)r.count_v + (size_t)r.degree_v + 1u, NULL, 0,
                                    diag);
    }
    if (st == UST_OK && r.weights != NULL) {
        st = usti_iges_check_finite(doc, base, r.weights, ncp, NULL, 0, diag);
    }
    if (st == UST_OK && !(r.u0 < r.u1 && r.v0 < r.v1)) {
        ust_diag_set(diag, UST_ERANGE, "the parameter range collapses in ust_real");
        usti_iges_at(diag, 'D', &doc->lines->sec[USTI_D][base->de - 1u], 1, base->de, 128);
        st = UST_ERANGE;
    }
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        ust_arena_restore(out, mo);
        return st;
    }
    r.rational = raw.weights_vary;
    r.closed_u = raw.prop[0] != 0;
    r.closed_v = raw.prop[1] != 0;
    r.periodic_u = raw.prop[3] != 0;
    r.periodic_v = raw.prop[4] != 0;
    ust_arena_restore(scratch, ms);
    *s = r;
    return UST_OK;
}
