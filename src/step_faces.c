/* STEP faces: the entity graph from shape representations to ADVANCED_FACEs, units,
 * placements, surfaces and trim loops, into the face model of ust_face.h.
 * SPDX-License-Identifier: MIT
 *
 * One walker runs twice: counting (sizes only) for ust_step_faces_size(), then filling.
 * Representations are visited from the roots of the placement graph (those that are no
 * component of a transformed relationship and no MAPPED_ITEM source), following
 * SHAPE_REPRESENTATION_RELATIONSHIPs without transformation both ways (identity),
 * transformed ones from parent (rep_2) to component (rep_1), and MAPPED_ITEMs. Each
 * (solid or shell, placement) pair gives its faces once.
 */
#include "step_internal.h"
#include "ust_nurbs_make.h"
#include "face_internal.h"

/* @@ UST_STEP_CHORD_TOL: chordal tolerance (mm) of trim loops sampled from curved edges. */
#ifndef UST_STEP_CHORD_TOL
#define UST_STEP_CHORD_TOL 1e-3
#endif

/* @@ UST_STEP_EDGE_POINTS_MAX: most polyline segments per edge of a trim loop. */
#ifndef UST_STEP_EDGE_POINTS_MAX
#define UST_STEP_EDGE_POINTS_MAX 2048
#endif

/* @@ UST_STEP_PLACE_DEPTH_MAX: deepest nesting of placed representations. */
#ifndef UST_STEP_PLACE_DEPTH_MAX
#define UST_STEP_PLACE_DEPTH_MAX 16
#endif

/* Circle points between exact cosines and sines: 16 by rotation in double; none in the
 * float build (its cosines' rounding against a rotation by a rounded step made a loop
 * fold back on itself near a vertex). */
#ifdef UST_REAL_FLOAT
#define USTI_STEP_ROTATE_RUN 1u
#else
#define USTI_STEP_ROTATE_RUN 16u
#endif

/* @@ UST_STEP_OFFSET_GRID: most samples per direction of an approximated OFFSET_SURFACE
 * of a B-spline or swept basis (a bilinear grid, ust_nurbs_make_offset), which must
 * follow the offset within UST_STEP_OFFSET_REL of the basis's size. */
#ifndef UST_STEP_OFFSET_GRID
#define UST_STEP_OFFSET_GRID 129
#endif
#ifndef UST_STEP_OFFSET_REL
#define UST_STEP_OFFSET_REL 1e-4
#endif

#define NONE UST_STEP_NONE

/* Most control points of a B-spline edge curve (its knots are held on the stack). */
#define BCURVE_MAX 256

typedef struct xf {
    double m[12]; /* row-major 3x3 rotation (and scale) then translation in m[9..11] */
} xf;

typedef struct relation {
    uint32_t rep1, rep2;  /* instance indices */
    uint32_t trans;       /* ITEM_DEFINED_TRANSFORMATION instance or NONE */
} relation;

typedef struct emitted {
    uint32_t item;
    xf t;
} emitted;

typedef struct walker {
    const ust_step *doc;
    bool fill;
    ust_arena *out, *scratch;
    /* counting */
    size_t bytes;          /* out bytes needed (count mode) */
    size_t max_loop_pts;   /* most points of one face's loops (scratch) */
    uint32_t nface;
    /* filling */
    ust_face *faces;
    uint32_t cap_face;
    relation *rel;
    uint32_t nrel;
    emitted *emit;
    uint32_t nemit, cap_emit;
    uint32_t *stamp;       /* per instance: visit stamp of the current traversal */
    bool *root;            /* per instance: used by a SHAPE_DEFINITION_REPRESENTATION */
    uint32_t cur_stamp;
    uint32_t next_stamp;   /* a fresh stamp per placement */
    ust_vec3 *pts;         /* scratch: points of the face being built */
    uint32_t *seg_first;
    uint32_t solids, shells, placed;
    double radius;         /* the cylinder radius of the analytic face just built (mm) */
    double offset;         /* OFFSET_SURFACE distance of the face being built (mm), or 0 */
    uint32_t pcurve_edges; /* loop segments taken from PCURVEs */
    double pcurve_dev;     /* their largest distance from the model-space edges (mm) */
    char why[UST_DIAG_MSG_MAX]; /* a reason composed for the face being built */
    ust_status fatal;
    ust_diag *diag;
} walker;

/* ---- Attribute access ---------------------------------------------------------------- */

static const ust_step_instance *inst_at(const ust_step *doc, uint32_t i)
{
    return i < doc->instance_count ? &doc->instances[i] : NULL;
}

/* The parameter list of instance i (simple) or of its partial entity `code` (complex). */
static uint32_t params_of(const ust_step *doc, uint32_t i, unsigned code)
{
    const ust_step_instance *in = inst_at(doc, i);
    uint32_t k, j, n;
    if (in == NULL) {
        return NONE;
    }
    if (!in->complex) {
        return in->value;
    }
    n = doc->values[in->value].n;
    for (j = 0, k = in->value + 1; j < n; j++, k = ust_step_next(doc, k)) {
        if (doc->values[k].code == code || code == 0) {
            return k + 1;
        }
    }
    return NONE;
}

static bool has_part(const ust_step *doc, uint32_t i, unsigned code)
{
    const ust_step_instance *in = inst_at(doc, i);
    if (in == NULL) {
        return false;
    }
    if (!in->complex) {
        return in->code == code;
    }
    return params_of(doc, i, code) != NONE;
}

static uint32_t attr(const ust_step *doc, uint32_t i, uint32_t k)
{
    const ust_step_instance *in = inst_at(doc, i);
    if (in == NULL) {
        return NONE;
    }
    return ust_step_item(doc, in->complex ? params_of(doc, i, in->code) : in->value, k);
}

static uint32_t ref_of(const ust_step *doc, uint32_t v)
{
    if (v == NONE || doc->values[v].kind != UST_STEP_REF) {
        return NONE;
    }
    return doc->values[v].v.u.a;
}

/* A number, through typed wrappers such as LENGTH_MEASURE(25.4). */
static bool real_of(const ust_step *doc, uint32_t v, double *r)
{
    int depth = 0;
    while (v != NONE && doc->values[v].kind == UST_STEP_TYPED && depth++ < 4) {
        v = ust_step_item(doc, v + 1, 0);
    }
    if (v == NONE) {
        return false;
    }
    if (doc->values[v].kind == UST_STEP_REAL || doc->values[v].kind == UST_STEP_INT) {
        *r = doc->values[v].v.r;
        return usti_isfinite((ust_real)*r) && *r == *r && *r - *r == 0.0;
    }
    return false;
}

static bool int_of(const ust_step *doc, uint32_t v, int *r)
{
    double d;
    if (!real_of(doc, v, &d) || d != (double)(int)d || d < -1e9 || d > 1e9) {
        return false;
    }
    *r = (int)d;
    return true;
}

/* .T. is 1, .F. is 0, anything else -1. */
static int bool_of(const ust_step *doc, uint32_t v)
{
    uint32_t n;
    const char *s;
    if (v == NONE || doc->values[v].kind != UST_STEP_ENUM) {
        return -1;
    }
    s = ust_step_text(doc, v, &n);
    if (n == 1 && (s[0] == 'T' || s[0] == 't')) {
        return 1;
    }
    if (n == 1 && (s[0] == 'F' || s[0] == 'f')) {
        return 0;
    }
    return -1;
}

static bool enum_is(const ust_step *doc, uint32_t v, const char *name)
{
    uint32_t n, i;
    const char *s;
    if (v == NONE || doc->values[v].kind != UST_STEP_ENUM) {
        return false;
    }
    s = ust_step_text(doc, v, &n);
    for (i = 0; i < n; i++) {
        if (name[i] == '\0' || s[i] != name[i]) {
            return false;
        }
    }
    return name[n] == '\0';
}

static uint32_t code_of(const ust_step *doc, uint32_t i)
{
    const ust_step_instance *in = inst_at(doc, i);
    return in != NULL ? in->code : 0;
}

static uint32_t id_of(const ust_step *doc, uint32_t i)
{
    const ust_step_instance *in = inst_at(doc, i);
    return in != NULL ? in->id : 0;
}

/* CARTESIAN_POINT / DIRECTION coordinates (2 or 3). */
static bool coords(const ust_step *doc, uint32_t i, unsigned code, double c[3])
{
    uint32_t l, k;
    if (code_of(doc, i) != code) {
        return false;
    }
    l = attr(doc, i, 1);
    if (l == NONE || doc->values[l].kind != UST_STEP_LIST || doc->values[l].n < 2 ||
        doc->values[l].n > 3) {
        return false;
    }
    c[2] = 0;
    for (k = 0; k < doc->values[l].n; k++) {
        if (!real_of(doc, ust_step_item(doc, l, k), &c[k])) {
            return false;
        }
    }
    return true;
}

/* ---- Transformations ---------------------------------------------------------------- */

static void xf_identity(xf *t)
{
    memset(t, 0, sizeof *t);
    t->m[0] = t->m[4] = t->m[8] = 1.0;
}

static ust_vec3 xf_point(const xf *t, const double p[3])
{
    return usti_v3((ust_real)(t->m[0] * p[0] + t->m[1] * p[1] + t->m[2] * p[2] + t->m[9]),
                   (ust_real)(t->m[3] * p[0] + t->m[4] * p[1] + t->m[5] * p[2] + t->m[10]),
                   (ust_real)(t->m[6] * p[0] + t->m[7] * p[1] + t->m[8] * p[2] + t->m[11]));
}

/* a * b */
static xf xf_mul(const xf *a, const xf *b)
{
    xf r;
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            r.m[i * 3 + j] = a->m[i * 3] * b->m[j] + a->m[i * 3 + 1] * b->m[3 + j] +
                             a->m[i * 3 + 2] * b->m[6 + j];
        }
        r.m[9 + i] = a->m[i * 3] * b->m[9] + a->m[i * 3 + 1] * b->m[10] +
                     a->m[i * 3 + 2] * b->m[11] + a->m[9 + i];
    }
    return r;
}

/* Inverse of a rigid (orthonormal) transformation. */
static xf xf_inv_rigid(const xf *a)
{
    xf r;
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            r.m[i * 3 + j] = a->m[j * 3 + i];
        }
    }
    for (i = 0; i < 3; i++) {
        r.m[9 + i] = -(r.m[i * 3] * a->m[9] + r.m[i * 3 + 1] * a->m[10] +
                       r.m[i * 3 + 2] * a->m[11]);
    }
    return r;
}

static double dabs(double x)
{
    return x < 0 ? -x : x;
}

static double norm3(double v[3])
{
    double l = (double)usti_sqrt((ust_real)(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    if (l > 0) {
        v[0] /= l;
        v[1] /= l;
        v[2] /= l;
    }
    return l;
}

/* AXIS2_PLACEMENT_3D(name, location, axis, ref_direction) as a frame: columns x, y, z,
 * translation the location scaled by `s` (mm per unit). */
static bool placement(const ust_step *doc, uint32_t i, double s, xf *t)
{
    double o[3], z[3] = {0, 0, 1}, x[3] = {1, 0, 0}, y[3], d;
    uint32_t r;
    if (code_of(doc, i) != USTI_STEP_AXIS2_PLACEMENT_3D) {
        return false;
    }
    if (!coords(doc, ref_of(doc, attr(doc, i, 1)), USTI_STEP_CARTESIAN_POINT, o)) {
        return false;
    }
    r = ref_of(doc, attr(doc, i, 2));
    if (r != NONE && !coords(doc, r, USTI_STEP_DIRECTION, z)) {
        return false;
    }
    r = ref_of(doc, attr(doc, i, 3));
    if (r != NONE && !coords(doc, r, USTI_STEP_DIRECTION, x)) {
        return false;
    }
    if (norm3(z) == 0) {
        return false;
    }
    d = x[0] * z[0] + x[1] * z[1] + x[2] * z[2];
    x[0] -= d * z[0];
    x[1] -= d * z[1];
    x[2] -= d * z[2];
    if (norm3(x) < 1e-9) { /* ref_direction parallel to the axis: any perpendicular */
        x[0] = dabs(z[0]) < 0.9 ? 1 : 0;
        x[1] = x[0] == 0 ? 1 : 0;
        x[2] = 0;
        d = x[0] * z[0] + x[1] * z[1] + x[2] * z[2];
        x[0] -= d * z[0];
        x[1] -= d * z[1];
        x[2] -= d * z[2];
        norm3(x);
    }
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    t->m[0] = x[0];
    t->m[1] = y[0];
    t->m[2] = z[0];
    t->m[3] = x[1];
    t->m[4] = y[1];
    t->m[5] = z[1];
    t->m[6] = x[2];
    t->m[7] = y[2];
    t->m[8] = z[2];
    t->m[9] = o[0] * s;
    t->m[10] = o[1] * s;
    t->m[11] = o[2] * s;
    return true;
}

/* ---- Units ------------------------------------------------------------------------- */

static const char *unit_name_of(double mm)
{
    static const struct {
        double mm;
        const char *name;
    } names[] = {{1.0, "MM"},      {10.0, "CM"},     {1000.0, "M"},  {25.4, "INCH"},
                 {304.8, "FOOT"},  {1e-3, "MICRON"}, {1e6, "KM"},    {0.0254, "MIL"},
                 {100.0, "DM"}};
    size_t k;
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        double r = mm / names[k].mm;
        if (r > 1 - 1e-9 && r < 1 + 1e-9) {
            return names[k].name;
        }
    }
    return "OTHER";
}

/* Millimetres per unit of a NAMED_UNIT instance (SI_UNIT with prefix, or
 * CONVERSION_BASED_UNIT on another length unit); 0 if not a length unit we know. */
static double unit_mm(const ust_step *doc, uint32_t u, int depth)
{
    uint32_t p;
    if (u == NONE || depth > 4) {
        return 0;
    }
    if ((p = params_of(doc, u, USTI_STEP_SI_UNIT)) != NONE && has_part(doc, u, USTI_STEP_SI_UNIT)) {
        static const struct {
            const char *name;
            double f;
        } pre[] = {{"EXA", 1e18},  {"PETA", 1e15}, {"TERA", 1e12}, {"GIGA", 1e9},
                   {"MEGA", 1e6},  {"KILO", 1e3},  {"HECTO", 1e2}, {"DECA", 1e1},
                   {"DECI", 1e-1}, {"CENTI", 1e-2}, {"MILLI", 1e-3}, {"MICRO", 1e-6},
                   {"NANO", 1e-9}, {"PICO", 1e-12}};
        uint32_t pv, nv;
        double f = 1;
        size_t k;
        /* SI_UNIT(prefix, name); a simple SI_UNIT has the NAMED_UNIT dimensions first */
        if (inst_at(doc, u)->complex) {
            pv = ust_step_item(doc, p, 0);
            nv = ust_step_item(doc, p, 1);
        } else {
            pv = ust_step_item(doc, p, 1);
            nv = ust_step_item(doc, p, 2);
        }
        if (!enum_is(doc, nv, "METRE")) {
            return 0;
        }
        if (pv != NONE && doc->values[pv].kind == UST_STEP_ENUM) {
            for (k = 0; k < sizeof pre / sizeof pre[0]; k++) {
                if (enum_is(doc, pv, pre[k].name)) {
                    f = pre[k].f;
                    break;
                }
            }
            if (k == sizeof pre / sizeof pre[0]) {
                return 0;
            }
        }
        return f * 1000.0;
    }
    if ((p = params_of(doc, u, USTI_STEP_CONVERSION_BASED_UNIT)) != NONE &&
        has_part(doc, u, USTI_STEP_CONVERSION_BASED_UNIT)) {
        /* CONVERSION_BASED_UNIT(name, conversion_factor) */
        uint32_t k0 = inst_at(doc, u)->complex ? 0 : 1;
        uint32_t mw = ref_of(doc, ust_step_item(doc, p, k0 + 1));
        double f, base;
        if (mw == NONE || !real_of(doc, attr(doc, mw, 0), &f)) {
            return 0;
        }
        base = unit_mm(doc, ref_of(doc, attr(doc, mw, 1)), depth + 1);
        return f * base;
    }
    return 0;
}

/* The length unit of a representation context (GLOBAL_UNIT_ASSIGNED_CONTEXT units). */
static double context_mm(const ust_step *doc, uint32_t ctx)
{
    uint32_t p = params_of(doc, ctx, USTI_STEP_GLOBAL_UNIT_ASSIGNED_CONTEXT), l, k;
    if (p == NONE || !has_part(doc, ctx, USTI_STEP_GLOBAL_UNIT_ASSIGNED_CONTEXT)) {
        return 0;
    }
    l = ust_step_item(doc, p, inst_at(doc, ctx)->complex ? 0 : 2);
    if (l == NONE || doc->values[l].kind != UST_STEP_LIST) {
        return 0;
    }
    for (k = 0; k < doc->values[l].n; k++) {
        uint32_t u = ref_of(doc, ust_step_item(doc, l, k));
        if (u != NONE && has_part(doc, u, USTI_STEP_LENGTH_UNIT)) {
            double mm = unit_mm(doc, u, 0);
            return mm > 0 ? mm : -1; /* -1: a length unit this reader cannot read */
        }
    }
    return 0;
}

/* Millimetres per unit of a representation: 1 without a length unit, -1 for one that
 * cannot be read (its faces are then unusable). */
static double rep_mm(const ust_step *doc, uint32_t rep)
{
    double mm = context_mm(doc, ref_of(doc, attr(doc, rep, 2)));
    return mm != 0 ? mm : 1;
}

/* ---- Representations ---------------------------------------------------------------- */

static bool is_rep(const ust_step *doc, uint32_t i)
{
    switch (code_of(doc, i)) {
    case USTI_STEP_SHAPE_REPRESENTATION:
    case USTI_STEP_ADVANCED_BREP_SHAPE_REPRESENTATION:
    case USTI_STEP_MANIFOLD_SURFACE_SHAPE_REPRESENTATION:
    case USTI_STEP_GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION:
    case USTI_STEP_EDGE_BASED_WIREFRAME_SHAPE_REPRESENTATION:
    case USTI_STEP_REPRESENTATION:
        return true;
    default:
        return false;
    }
}

/* ---- Faces ------------------------------------------------------------------------ */

static void face_fail(ust_face *f, ust_status st, const char *what, uint32_t id)
{
    ust_diag d;
    if (f->status != UST_OK) {
        return;
    }
    ust_diag_clear(&d);
    ust_diag_set(&d, st, "%s (#%u)", what, (unsigned)id);
    f->status = st;
    memcpy(f->reason, d.msg, sizeof f->reason);
    f->trimmed_area_mm2 = -1;
}

/* Evaluates a B-spline curve given by STEP attributes at t (own de Boor, no arena). */
typedef struct bcurve {
    int degree, count, nknots;
    const ust_step *doc;
    uint32_t cp;       /* LIST of point refs */
    uint32_t wl;       /* LIST of weights or NONE */
    double knots[BCURVE_MAX + UST_BSPLINE_DEG_MAX + 2];
} bcurve;

/* Outcomes of expand_knots. */
enum { KNOTS_OK, KNOTS_DISAGREE, KNOTS_LONG, KNOTS_SHORT };

/* Expands a STEP knot vector given as multiplicities (list ml) and distinct knots (list
 * kl) into exactly `want` knots, written to dk (doubles) or else rk (reals): the one
 * expansion of curves and surfaces. KNOTS_DISAGREE if the two are not lists of one
 * length, KNOTS_LONG if a multiplicity is not an integer >= 1, a knot not a number or
 * the vector would pass `want`, KNOTS_SHORT if it ends before. */
static int expand_knots(const ust_step *doc, uint32_t ml, uint32_t kl, int want, double *dk,
                        ust_real *rk)
{
    uint32_t k;
    int total = 0;
    if (ml == NONE || kl == NONE || doc->values[ml].kind != UST_STEP_LIST ||
        doc->values[kl].kind != UST_STEP_LIST || doc->values[ml].n != doc->values[kl].n) {
        return KNOTS_DISAGREE;
    }
    for (k = 0; k < doc->values[ml].n; k++) {
        int mult, q;
        double kv;
        if (!int_of(doc, ust_step_item(doc, ml, k), &mult) ||
            !real_of(doc, ust_step_item(doc, kl, k), &kv) || mult < 1 || total + mult > want) {
            return KNOTS_LONG;
        }
        for (q = 0; q < mult; q++, total++) {
            if (dk != NULL) {
                dk[total] = kv;
            } else {
                rk[total] = (ust_real)kv;
            }
        }
    }
    return total == want ? KNOTS_OK : KNOTS_SHORT;
}

static bool bcurve_init(const ust_step *doc, uint32_t ci, bcurve *b)
{
    uint32_t p = params_of(doc, ci, USTI_STEP_B_SPLINE_CURVE), kp, ml, kl, k;
    bool complex = inst_at(doc, ci)->complex;
    uint32_t base = complex ? 0 : 1;
    int total = 0;
    b->doc = doc;
    b->wl = NONE;
    if (!complex) {
        p = inst_at(doc, ci)->value;
    }
    if (p == NONE || !int_of(doc, ust_step_item(doc, p, base), &b->degree)) {
        return false;
    }
    b->cp = ust_step_item(doc, p, base + 1);
    if (b->cp == NONE || doc->values[b->cp].kind != UST_STEP_LIST) {
        return false;
    }
    b->count = (int)doc->values[b->cp].n;
    if (b->degree < 1 || b->degree > UST_BSPLINE_DEG_MAX || b->count <= b->degree ||
        b->count > BCURVE_MAX) {
        return false;
    }
    if (code_of(doc, ci) == USTI_STEP_BEZIER_CURVE && !complex) {
        b->nknots = 2 * (b->degree + 1);
        if (b->count != b->degree + 1) {
            return false;
        }
        for (k = 0; k < (uint32_t)b->nknots; k++) {
            b->knots[k] = k <= (uint32_t)b->degree ? 0.0 : 1.0;
        }
        return true;
    }
    if (complex) {
        kp = params_of(doc, ci, USTI_STEP_B_SPLINE_CURVE_WITH_KNOTS);
        if (kp == NONE) {
            return false;
        }
        ml = ust_step_item(doc, kp, 0);
        kl = ust_step_item(doc, kp, 1);
        if (has_part(doc, ci, USTI_STEP_RATIONAL_B_SPLINE_CURVE)) {
            b->wl = ust_step_item(doc, params_of(doc, ci, USTI_STEP_RATIONAL_B_SPLINE_CURVE), 0);
        }
    } else {
        ml = ust_step_item(doc, p, 6);
        kl = ust_step_item(doc, p, 7);
    }
    total = b->count + b->degree + 1;
    if (expand_knots(doc, ml, kl, total, b->knots, NULL) != KNOTS_OK) {
        return false;
    }
    b->nknots = total;
    for (k = 1; k < (uint32_t)total; k++) {
        if (b->knots[k] < b->knots[k - 1]) {
            return false;
        }
    }
    if (!(b->knots[b->degree] < b->knots[b->count])) {
        return false;
    }
    if (b->wl != NONE && (doc->values[b->wl].kind != UST_STEP_LIST ||
                          doc->values[b->wl].n != (uint32_t)b->count)) {
        return false;
    }
    return true;
}

/* The curve of `b` as a ust_nurbs_curve with arrays from `a`: control points scaled by s
 * and placed by t. Returns UST_OK, UST_EPARSE (a control point or weight the file gets
 * wrong, *reason set) or UST_ENOMEM. */
static ust_status bcurve_nurbs(const ust_step *doc, const bcurve *b, ust_arena *a, double s,
                               const xf *t, ust_nurbs_curve *c, const char **reason)
{
    ust_vec3 *cp = UST_NEW(a, ust_vec3, (size_t)b->count);
    ust_real *kn = UST_NEW(a, ust_real, (size_t)b->nknots), *wt = NULL;
    int k;
    if (b->wl != NONE) {
        wt = UST_NEW(a, ust_real, (size_t)b->count);
    }
    if (cp == NULL || kn == NULL || (b->wl != NONE && wt == NULL)) {
        return UST_ENOMEM;
    }
    for (k = 0; k < b->count; k++) {
        double q[3], wv = 1;
        if (!coords(doc, ref_of(doc, ust_step_item(doc, b->cp, (uint32_t)k)),
                    USTI_STEP_CARTESIAN_POINT, q) ||
            (wt != NULL &&
             (!real_of(doc, ust_step_item(doc, b->wl, (uint32_t)k), &wv) || !(wv > 0)))) {
            *reason = "malformed B-spline curve control point or weight";
            return UST_EPARSE;
        }
        q[0] *= s;
        q[1] *= s;
        q[2] *= s;
        cp[k] = xf_point(t, q);
        if (wt != NULL) {
            wt[k] = (ust_real)wv;
        }
    }
    for (k = 0; k < b->nknots; k++) {
        kn[k] = (ust_real)b->knots[k];
    }
    memset(c, 0, sizeof *c);
    c->degree = b->degree;
    c->count = b->count;
    c->knots = kn;
    c->weights = wt;
    c->ctrl = cp;
    c->t0 = kn[b->degree];
    c->t1 = kn[b->count];
    c->rational = wt != NULL;
    if (ust_nurbs_curve_validate(c, NULL) != UST_OK) {
        *reason = "B-spline curve fails validation";
        return UST_EPARSE;
    }
    return UST_OK;
}

static double dist2(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
}

/* Samples edge curve `ci` from point a to point b (file units, edge direction; the curve
 * runs that way when `sense`), storing points a, ..., (not b) into pts (NULL: count
 * only). Returns the count, 0 if the curve cannot be sampled (reason in *why). */
static uint32_t sample_edge(const ust_step *doc, uint32_t ci, const double a[3],
                            const double b[3], bool sense, double s, double (*pts)[3],
                            ust_arena *scratch, const char **why)
{
    uint32_t code;
    int depth = 0;
    for (;;) {
        code = code_of(doc, ci);
        if ((code == USTI_STEP_SURFACE_CURVE || code == USTI_STEP_SEAM_CURVE ||
             code == USTI_STEP_TRIMMED_CURVE) && depth++ < 4) {
            ci = ref_of(doc, attr(doc, ci, 1));
            continue;
        }
        break;
    }
    if (code == USTI_STEP_LINE) {
        if (pts != NULL) {
            memcpy(pts[0], a, sizeof pts[0]);
        }
        return 1;
    }
    if (code == USTI_STEP_CIRCLE || code == USTI_STEP_ELLIPSE) {
        xf f, inv;
        double r1, r2 = 0, la[3], lb[3], a0, a1, sweep, step, tol;
        uint32_t n, k;
        if (!placement(doc, ref_of(doc, attr(doc, ci, 1)), 1.0, &f) ||
            !real_of(doc, attr(doc, ci, 2), &r1) || !(r1 > 0) ||
            (code == USTI_STEP_ELLIPSE && (!real_of(doc, attr(doc, ci, 3), &r2) || !(r2 > 0)))) {
            *why = "malformed circle or ellipse";
            return 0;
        }
        if (code == USTI_STEP_CIRCLE) {
            r2 = r1;
        }
        inv = xf_inv_rigid(&f);
        {
            ust_vec3 pa = xf_point(&inv, a), pb = xf_point(&inv, b);
            la[0] = pa.x; la[1] = pa.y; la[2] = pa.z;
            lb[0] = pb.x; lb[1] = pb.y; lb[2] = pb.z;
        }
        a0 = (double)usti_atan2((ust_real)(la[1] / r2), (ust_real)(la[0] / r1));
        a1 = (double)usti_atan2((ust_real)(lb[1] / r2), (ust_real)(lb[0] / r1));
        if (sense) {
            sweep = a1 - a0;
        } else {
            sweep = a0 - a1;
        }
        while (sweep <= 1e-12) {
            sweep += 2 * 3.14159265358979323846;
        }
        if (dist2(a, b) <= 1e-18 * (r1 * r1 + r2 * r2)) { /* a closed edge: full turn */
            sweep = 2 * 3.14159265358979323846;
        }
        tol = UST_STEP_CHORD_TOL / s;
        {
            double rm = r1 > r2 ? r1 : r2, c = 1 - tol / rm;
            step = c > -1 ? 2 * (double)usti_acos((ust_real)c) : 3.14159265358979323846;
        }
        if (!(step > 0)) {
            step = 1e-3;
        }
        n = (uint32_t)(sweep / step) + 1u;
        if (n < 2) {
            n = 2;
        }
        if (n > UST_STEP_EDGE_POINTS_MAX) {
            n = UST_STEP_EDGE_POINTS_MAX;
        }
        if (pts != NULL) {
            /* the angle steps by a rotation, restarted from cos and sin every
             * USTI_STEP_ROTATE_RUN points (the recurrence's rounding stays within a few
             * ulps) */
            double dth = (sense ? 1 : -1) * sweep / (double)n, cd = 1, sd = 0, cs = 1, sn = 0;
            cd = (double)usti_cos((ust_real)dth);
            sd = (double)usti_sin((ust_real)dth);
            for (k = 0; k < n; k++) {
                double lp[3];
                ust_vec3 q;
                if (k % USTI_STEP_ROTATE_RUN == 0) {
                    double th = a0 + (sense ? 1 : -1) * sweep * (double)k / (double)n;
                    cs = (double)usti_cos((ust_real)th);
                    sn = (double)usti_sin((ust_real)th);
                } else {
                    double c2 = cs * cd - sn * sd;
                    sn = sn * cd + cs * sd;
                    cs = c2;
                }
                lp[0] = r1 * cs;
                lp[1] = r2 * sn;
                lp[2] = 0;
                q = xf_point(&f, lp);
                pts[k][0] = q.x;
                pts[k][1] = q.y;
                pts[k][2] = q.z;
            }
            memcpy(pts[0], a, sizeof pts[0]);
        }
        return n;
    }
    if (code == USTI_STEP_POLYLINE) {
        uint32_t l = attr(doc, ci, 1), k, ia = 0, ib = 0, n;
        double best_a = -1, best_b = -1, c[3];
        if (l == NONE || doc->values[l].kind != UST_STEP_LIST || doc->values[l].n < 2) {
            *why = "malformed polyline";
            return 0;
        }
        n = doc->values[l].n;
        for (k = 0; k < n; k++) {
            double da, db;
            if (!coords(doc, ref_of(doc, ust_step_item(doc, l, k)), USTI_STEP_CARTESIAN_POINT,
                        c)) {
                *why = "malformed polyline point";
                return 0;
            }
            da = dist2(c, a);
            db = dist2(c, b);
            if (best_a < 0 || da < best_a) {
                best_a = da;
                ia = k;
            }
            if (best_b < 0 || db < best_b) {
                best_b = db;
                ib = k;
            }
        }
        if (ia == ib) {
            ib = ia == 0 ? n - 1 : 0;
        }
        {
            uint32_t cnt = ia < ib ? ib - ia : ia - ib;
            if (pts != NULL) {
                for (k = 0; k < cnt; k++) {
                    uint32_t j = ia < ib ? ia + k : ia - k;
                    (void)coords(doc, ref_of(doc, ust_step_item(doc, l, j)),
                                 USTI_STEP_CARTESIAN_POINT, pts[k]);
                }
                memcpy(pts[0], a, sizeof pts[0]);
            }
            return cnt;
        }
    }
    if (has_part(doc, ci, USTI_STEP_B_SPLINE_CURVE_WITH_KNOTS) ||
        has_part(doc, ci, USTI_STEP_B_SPLINE_CURVE) || code == USTI_STEP_BEZIER_CURVE) {
        static const uint32_t probe = 64;
        bcurve bc;
        ust_nurbs_curve nc;
        xf id;
        double t0, t1, ta = 0, tb = 0, da = -1, db = -1;
        uint32_t k, n, m;
        ust_arena_mark mk;
        if (!bcurve_init(doc, ci, &bc)) {
            *why = "malformed B-spline curve";
            return 0;
        }
        n = (uint32_t)(bc.count - bc.degree) * 16u;
        if (n > UST_STEP_EDGE_POINTS_MAX) {
            n = UST_STEP_EDGE_POINTS_MAX;
        }
        if (pts == NULL) { /* counting */
            return n;
        }
        xf_identity(&id);
        mk = ust_arena_save(scratch);
        if (bcurve_nurbs(doc, &bc, scratch, 1.0, &id, &nc, why) != UST_OK) {
            ust_arena_restore(scratch, mk);
            if (*why == NULL) {
                *why = "no scratch memory for a B-spline edge";
            }
            return 0;
        }
        t0 = nc.t0;
        t1 = nc.t1;
        /* the parameters of the vertices: the nearest of 64 samples per span */
        m = probe * (uint32_t)(bc.count - bc.degree);
        for (k = 0; k <= m; k++) {
            double t = t0 + (t1 - t0) * (double)k / (double)m, c[3], e1, e2;
            ust_vec3 q[3];
            (void)ust_nurbs_curve_eval(&nc, (ust_real)t, 0, q);
            c[0] = q[0].x;
            c[1] = q[0].y;
            c[2] = q[0].z;
            e1 = dist2(c, a);
            e2 = dist2(c, b);
            if (da < 0 || e1 < da) {
                da = e1;
                ta = t;
            }
            if (db < 0 || e2 < db) {
                db = e2;
                tb = t;
            }
        }
        if (dist2(a, b) == 0) { /* closed edge: the whole curve */
            ta = sense ? t0 : t1;
            tb = sense ? t1 : t0;
        }
        for (k = 0; k < n; k++) {
            ust_vec3 q[3];
            (void)ust_nurbs_curve_eval(&nc, (ust_real)(ta + (tb - ta) * (double)k / (double)n), 0,
                                       q);
            pts[k][0] = q[0].x;
            pts[k][1] = q[0].y;
            pts[k][2] = q[0].z;
        }
        memcpy(pts[0], a, sizeof pts[0]);
        ust_arena_restore(scratch, mk);
        return n;
    }
    *why = "edge curve of an unsupported type";
    return 0;
}

/* Vertex point of VERTEX_POINT(name, point). */
static bool vertex(const ust_step *doc, uint32_t v, double c[3])
{
    if (code_of(doc, v) != USTI_STEP_VERTEX_POINT) {
        return false;
    }
    return coords(doc, ref_of(doc, attr(doc, v, 1)), USTI_STEP_CARTESIAN_POINT, c);
}

/* The points of one bound's loop in model space (mm, transformed), appended at pts[*np]
 * (NULL: counted), with the segment starts. Returns false with *why on failure. */
static bool loop_points(walker *w, uint32_t loop, bool along, const xf *t, double s,
                        uint32_t *np, uint32_t *nseg, ust_face_segment *segs,
                        const char **why, uint32_t *bad)
{
    const ust_step *doc = w->doc;
    uint32_t l = attr(doc, loop, 1), k;
    double (*tmp)[3] = NULL;
    ust_arena_mark m = ust_arena_save(w->scratch);
    if (code_of(doc, loop) == USTI_STEP_VERTEX_LOOP) {
        return true;
    }
    if (code_of(doc, loop) != USTI_STEP_EDGE_LOOP || l == NONE ||
        doc->values[l].kind != UST_STEP_LIST || doc->values[l].n == 0) {
        *why = "bound is not an EDGE_LOOP with edges";
        *bad = id_of(doc, loop);
        return false;
    }
    if (w->pts != NULL) {
        tmp = (double (*)[3])ust_arena_alloc(w->scratch, sizeof(double) * 3 *
                                                           (UST_STEP_EDGE_POINTS_MAX + 1));
        if (tmp == NULL) {
            w->fatal = ust_arena_oom(w->scratch, w->diag, "step");
            return false;
        }
    }
    for (k = 0; k < doc->values[l].n; k++) {
        /* a bound used against its loop (FACE_BOUND orientation .F.) runs its edges
         * backwards, each reversed */
        uint32_t oe = ref_of(doc, ust_step_item(doc, l, along ? k : doc->values[l].n - 1 - k));
        uint32_t ec, j, n;
        int orient, same;
        double a[3], b[3];
        if (code_of(doc, oe) != USTI_STEP_ORIENTED_EDGE) {
            *why = "loop item is not an ORIENTED_EDGE";
            *bad = id_of(doc, oe != NONE ? oe : loop);
            ust_arena_restore(w->scratch, m);
            return false;
        }
        ec = ref_of(doc, attr(doc, oe, 3));
        orient = bool_of(doc, attr(doc, oe, 4));
        if (!along && orient >= 0) {
            orient = !orient;
        }
        if (code_of(doc, ec) != USTI_STEP_EDGE_CURVE || orient < 0) {
            *why = "oriented edge without an EDGE_CURVE or orientation";
            *bad = id_of(doc, oe);
            ust_arena_restore(w->scratch, m);
            return false;
        }
        same = bool_of(doc, attr(doc, ec, 4));
        if (same < 0 || !vertex(doc, ref_of(doc, attr(doc, ec, 1)), a) ||
            !vertex(doc, ref_of(doc, attr(doc, ec, 2)), b)) {
            *why = "edge curve with malformed vertices or same_sense";
            *bad = id_of(doc, ec);
            ust_arena_restore(w->scratch, m);
            return false;
        }
        n = sample_edge(doc, ref_of(doc, attr(doc, ec, 3)), a, b, same == 1, s, tmp, w->scratch,
                        why);
        if (n == 0) {
            *bad = id_of(doc, ec);
            ust_arena_restore(w->scratch, m);
            return false;
        }
        if (segs != NULL) {
            segs[*nseg].first = *np;
            segs[*nseg].edge = id_of(doc, ec);
            segs[*nseg].reversed = orient == 0;
        }
        (*nseg)++;
        if (w->pts != NULL) {
            /* edge direction a -> b sampled as tmp[0..n-1] (b excluded); reversed: b ->
             * a is b, tmp[n-1], ..., tmp[1] */
            for (j = 0; j < n; j++) {
                double q[3];
                ust_vec3 p;
                if (orient == 1) {
                    memcpy(q, tmp[j], sizeof q);
                } else if (j == 0) {
                    memcpy(q, b, sizeof q);
                } else {
                    memcpy(q, tmp[n - j], sizeof q);
                }
                q[0] *= s;
                q[1] *= s;
                q[2] *= s;
                p = xf_point(t, q);
                w->pts[*np + j] = p;
            }
        }
        *np += n;
    }
    ust_arena_restore(w->scratch, m);
    return true;
}


/* B_SPLINE_SURFACE(_WITH_KNOTS), its rational complex form and BEZIER_SURFACE. */
static ust_status bspline_surface(walker *w, uint32_t si, const xf *t, double s,
                                  ust_nurbs_surface *out_s, const char **why)
{
    const ust_step *doc = w->doc;
    bool complex = inst_at(doc, si)->complex;
    uint32_t p = complex ? params_of(doc, si, USTI_STEP_B_SPLINE_SURFACE)
                         : inst_at(doc, si)->value;
    uint32_t base = complex ? 0 : 1, cp, kp = NONE, wl = NONE, i, j;
    int du, dv, nu, nv, dir;
    ust_real *ku = NULL, *kv = NULL, *wt = NULL;
    ust_vec3 *ctrl = NULL;
    ust_nurbs_surface r;
    ust_diag d;
    if (!has_part(doc, si, USTI_STEP_B_SPLINE_SURFACE) &&
        !has_part(doc, si, USTI_STEP_B_SPLINE_SURFACE_WITH_KNOTS) &&
        code_of(doc, si) != USTI_STEP_BEZIER_SURFACE) {
        *why = "surface of an unsupported type";
        return UST_EUNSUP;
    }
    if (p == NONE || !int_of(doc, ust_step_item(doc, p, base), &du) ||
        !int_of(doc, ust_step_item(doc, p, base + 1), &dv)) {
        *why = "malformed B-spline surface degrees";
        return UST_EPARSE;
    }
    cp = ust_step_item(doc, p, base + 2);
    if (cp == NONE || doc->values[cp].kind != UST_STEP_LIST || doc->values[cp].n < 2 ||
        doc->values[ust_step_item(doc, cp, 0)].kind != UST_STEP_LIST) {
        *why = "malformed B-spline control net";
        return UST_EPARSE;
    }
    nu = (int)doc->values[cp].n;
    nv = (int)doc->values[ust_step_item(doc, cp, 0)].n;
    if (du < 1 || dv < 1 || du > UST_BSPLINE_DEG_MAX || dv > UST_BSPLINE_DEG_MAX ||
        nu <= du || nv <= dv || nu > 100000 || nv > 100000) {
        *why = "B-spline surface degrees and control net disagree";
        return UST_EPARSE;
    }
    if (code_of(doc, si) == USTI_STEP_BEZIER_SURFACE && !complex) {
        kp = NONE;
    } else if (complex) {
        kp = params_of(doc, si, USTI_STEP_B_SPLINE_SURFACE_WITH_KNOTS);
        if (kp == NONE) {
            *why = "complex B-spline surface without knots";
            return UST_EUNSUP;
        }
        if (has_part(doc, si, USTI_STEP_RATIONAL_B_SPLINE_SURFACE)) {
            wl = ust_step_item(doc, params_of(doc, si, USTI_STEP_RATIONAL_B_SPLINE_SURFACE), 0);
            if (wl == NONE || doc->values[wl].kind != UST_STEP_LIST ||
                doc->values[wl].n != (uint32_t)nu) {
                *why = "rational B-spline weights disagree with the control net";
                return UST_EPARSE;
            }
        }
    } else {
        kp = p + 0; /* knots follow the B_SPLINE_SURFACE attributes in the simple form */
    }
    if (!w->fill) { /* counting */
        w->bytes += ust_arena_cost(sizeof(ust_vec3) * (size_t)nu * (size_t)nv) +
                    ust_arena_cost(sizeof(ust_real) * (size_t)nu * (size_t)nv) +
                    ust_arena_cost(sizeof(ust_real) * (size_t)(nu + du + 1)) +
                    ust_arena_cost(sizeof(ust_real) * (size_t)(nv + dv + 1));
        return UST_OK;
    }
    ctrl = UST_NEW(w->out, ust_vec3, (size_t)nu * (size_t)nv);
    ku = UST_NEW(w->out, ust_real, (size_t)(nu + du + 1));
    kv = UST_NEW(w->out, ust_real, (size_t)(nv + dv + 1));
    if (wl != NONE) {
        wt = UST_NEW(w->out, ust_real, (size_t)nu * (size_t)nv);
    }
    if (ctrl == NULL || ku == NULL || kv == NULL || (wl != NONE && wt == NULL)) {
        w->fatal = ust_arena_oom(w->out, w->diag, "step");
        return UST_ENOMEM;
    }
    for (i = 0; i < (uint32_t)nu; i++) {
        uint32_t row = ust_step_item(doc, cp, i), wrow = wl != NONE ? ust_step_item(doc, wl, i) : NONE;
        if (row == NONE || doc->values[row].kind != UST_STEP_LIST ||
            doc->values[row].n != (uint32_t)nv ||
            (wl != NONE && (wrow == NONE || doc->values[wrow].kind != UST_STEP_LIST ||
                            doc->values[wrow].n != (uint32_t)nv))) {
            *why = "B-spline control net rows of different lengths";
            return UST_EPARSE;
        }
        for (j = 0; j < (uint32_t)nv; j++) {
            double c[3], wv;
            if (!coords(doc, ref_of(doc, ust_step_item(doc, row, j)), USTI_STEP_CARTESIAN_POINT,
                        c)) {
                *why = "B-spline control point is not a CARTESIAN_POINT";
                return UST_EPARSE;
            }
            c[0] *= s;
            c[1] *= s;
            c[2] *= s;
            ctrl[i + j * (uint32_t)nu] = xf_point(t, c);
            if (wl != NONE) {
                if (!real_of(doc, ust_step_item(doc, wrow, j), &wv) || !(wv > 0)) {
                    *why = "B-spline weight not positive";
                    return UST_EPARSE;
                }
                wt[i + j * (uint32_t)nu] = (ust_real)wv;
            }
        }
    }
    for (dir = 0; dir < 2; dir++) {
        int deg = dir == 0 ? du : dv, cnt = dir == 0 ? nu : nv;
        ust_real *kn = dir == 0 ? ku : kv;
        uint32_t ml, kl, k;
        if (kp == NONE) { /* Bezier */
            for (k = 0; k < (uint32_t)(2 * deg + 2); k++) {
                kn[k] = k <= (uint32_t)deg ? 0 : 1;
            }
            continue;
        }
        if (complex) {
            ml = ust_step_item(doc, kp, (uint32_t)dir);
            kl = ust_step_item(doc, kp, 2u + (uint32_t)dir);
        } else {
            ml = ust_step_item(doc, p, 8u + (uint32_t)dir);
            kl = ust_step_item(doc, p, 10u + (uint32_t)dir);
        }
        switch (expand_knots(doc, ml, kl, cnt + deg + 1, NULL, kn)) {
        case KNOTS_DISAGREE:
            *why = "B-spline knot multiplicities and knots disagree";
            return UST_EPARSE;
        case KNOTS_LONG:
            *why = "B-spline knot vector longer than count + degree + 1";
            return UST_EPARSE;
        case KNOTS_SHORT:
            *why = "B-spline knot vector shorter than count + degree + 1";
            return UST_EPARSE;
        default:
            break;
        }
    }
    memset(&r, 0, sizeof r);
    r.degree_u = du;
    r.degree_v = dv;
    r.count_u = nu;
    r.count_v = nv;
    r.knots_u = ku;
    r.knots_v = kv;
    r.ctrl = ctrl;
    r.weights = wt;
    r.u0 = ku[du];
    r.u1 = ku[nu];
    r.v0 = kv[dv];
    r.v1 = kv[nv];
    if (wt != NULL) {
        size_t q;
        for (q = 1; q < (size_t)nu * (size_t)nv; q++) {
            if (wt[q] != wt[0]) {
                r.rational = true;
            }
        }
    }
    if (ust_nurbs_validate(&r, &d) != UST_OK) {
        *why = "B-spline surface fails validation";
        return UST_EINVAL;
    }
    *out_s = r;
    return UST_OK;
}

/* Radians per plane angle unit of the context of the representation being walked
 * (SI_UNIT RADIAN, or CONVERSION_BASED_UNIT such as DEGREE on it); 1 if none. */
static double angle_factor(const ust_step *doc)
{
    uint32_t i;
    for (i = 0; i < doc->instance_count; i++) {
        if (has_part(doc, i, USTI_STEP_PLANE_ANGLE_UNIT) &&
            has_part(doc, i, USTI_STEP_CONVERSION_BASED_UNIT)) {
            uint32_t p = params_of(doc, i, USTI_STEP_CONVERSION_BASED_UNIT);
            uint32_t k0 = inst_at(doc, i)->complex ? 0 : 1;
            uint32_t mw = ref_of(doc, ust_step_item(doc, p, k0 + 1));
            double f;
            if (mw != NONE && real_of(doc, attr(doc, mw, 0), &f) && f > 0) {
                return f;
            }
        }
    }
    return 1.0;
}

static double wrap_pi(double a)
{
    const double tp = 2 * 3.14159265358979323846;
    while (a > 3.14159265358979323846) {
        a -= tp;
    }
    while (a <= -3.14159265358979323846) {
        a += tp;
    }
    return a;
}

/* Projects the model-space loop points onto the B-spline surface of f (point inversion,
 * each from the previous point's parameters). */
static ust_status project_loops(walker *w, ust_face *f, const ust_vec3 *mp, ust_vec2 *uv,
                                uint32_t np)
{
    uint32_t k;
    double dev = f->max_projection_mm > 0 ? f->max_projection_mm : 0; /* an offset's fit */
    (void)w;
    for (k = 0; k < np; k++) {
        ust_real u, v, dist;
        ust_status st = ust_nurbs_project(&f->surface, mp[k], k > 0 ? &uv[k - 1] : NULL, &u,
                                          &v, &dist);
        if (st != UST_OK && st != UST_ENOCONV) {
            return st;
        }
        uv[k].x = u;
        uv[k].y = v;
        if ((double)dist > dev) {
            dev = (double)dist;
        }
    }
    f->max_projection_mm = dev;
    f->flags |= UST_FACE_PROJECTED;
    return UST_OK;
}

/* ---- PCURVEs ------------------------------------------------------------------------- */

/* The 2D B-spline curve of a PCURVE of edge curve `ci` (a SURFACE_CURVE or SEAM_CURVE)
 * on surface `si` whose start lies nearest `near` (a seam has two), in scratch; false if
 * there is none. */
static bool pcurve_of(walker *w, uint32_t ci, uint32_t si, ust_vec2 near, ust_nurbs_curve *pc)
{
    const ust_step *doc = w->doc;
    uint32_t code = code_of(doc, ci), l, k, n;
    double best = -1;
    xf id;
    bool found = false;
    if (code != USTI_STEP_SURFACE_CURVE && code != USTI_STEP_SEAM_CURVE) {
        return false;
    }
    l = attr(doc, ci, 2);
    if (l == NONE || doc->values[l].kind != UST_STEP_LIST) {
        return false;
    }
    xf_identity(&id);
    n = doc->values[l].n;
    for (k = 0; k < n; k++) {
        uint32_t pi = ref_of(doc, ust_step_item(doc, l, k)), dr, c2, items;
        bcurve bc;
        ust_nurbs_curve c;
        const char *why = NULL;
        ust_vec3 q[3];
        uint32_t j;
        if (code_of(doc, pi) != USTI_STEP_PCURVE || ref_of(doc, attr(doc, pi, 1)) != si) {
            continue;
        }
        dr = ref_of(doc, attr(doc, pi, 2));
        items = code_of(doc, dr) == USTI_STEP_DEFINITIONAL_REPRESENTATION ? attr(doc, dr, 1)
                                                                           : NONE;
        c2 = items != NONE ? ref_of(doc, ust_step_item(doc, items, 0)) : NONE;
        if (c2 == NONE || !bcurve_init(doc, c2, &bc) ||
            bcurve_nurbs(doc, &bc, w->scratch, 1.0, &id, &c, &why) != UST_OK) {
            continue;
        }
        /* the distance of the curve (64 samples per span) from `near` */
        for (j = 0; j <= 64u * (uint32_t)(c.count - c.degree); j++) {
            double t = (double)c.t0 + (double)(c.t1 - c.t0) * j / (64.0 * (c.count - c.degree));
            double dx, dy;
            (void)ust_nurbs_curve_eval(&c, (ust_real)t, 0, q);
            dx = (double)q[0].x - (double)near.x;
            dy = (double)q[0].y - (double)near.y;
            if (best < 0 || dx * dx + dy * dy < best) {
                best = dx * dx + dy * dy;
                *pc = c;
                found = true;
            }
        }
    }
    return found;
}

/* The parameter of curve c nearest `p` in the plane (64 samples per span). */
static double pcurve_param(const ust_nurbs_curve *c, ust_vec2 p)
{
    uint32_t j, m = 64u * (uint32_t)(c->count - c->degree);
    double best = -1, bt = (double)c->t0;
    for (j = 0; j <= m; j++) {
        double t = (double)c->t0 + (double)(c->t1 - c->t0) * j / (double)m, dx, dy;
        ust_vec3 q[3];
        (void)ust_nurbs_curve_eval(c, (ust_real)t, 0, q);
        dx = (double)q[0].x - (double)p.x;
        dy = (double)q[0].y - (double)p.y;
        if (best < 0 || dx * dx + dy * dy < best) {
            best = dx * dx + dy * dy;
            bt = t;
        }
    }
    return bt;
}

/* Distance from p to segment ab (model space). */
static double seg_dist(ust_vec3 p, ust_vec3 a, ust_vec3 b)
{
    ust_vec3 ab = usti_v3_sub(b, a), ap = usti_v3_sub(p, a);
    double l2 = (double)usti_v3_dot(ab, ab), t = l2 > 0 ? (double)usti_v3_dot(ap, ab) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return (double)usti_v3_len(usti_v3_sub(p, usti_v3_add(a, usti_v3_scale(ab, (ust_real)t))));
}

/* The loops of a B-spline face from the PCURVEs of its edges where the file has them on
 * the face's surface `si`: each such segment's points become the 2D curve sampled as
 * many times between the parameters nearest its end points' projections, when the
 * surface at those points lies within 10 chordal tolerances of the model-space edge's
 * polyline (else the projection stays); the largest such distance is recorded. */
static void pcurve_loops(walker *w, ust_face *f, uint32_t si, const ust_vec3 *mp, ust_vec2 *uv)
{
    const ust_step *doc = w->doc;
    uint32_t li;
    for (li = 0; li < f->loop_count; li++) {
        const ust_face_loop *lp = &f->loops[li];
        uint32_t base = (uint32_t)(lp->uv - uv), sk;
        for (sk = 0; sk < lp->segment_count; sk++) {
            const ust_face_segment *sg = &lp->segments[sk];
            uint32_t a = sg->first, e = sk + 1u < lp->segment_count ? lp->segments[sk + 1].first
                                                                  : lp->count;
            uint32_t n = e - a, k, ei = ust_step_find(doc, sg->edge);
            uint32_t ci = ei != NONE ? ref_of(doc, attr(doc, ei, 3)) : NONE;
            ust_arena_mark mk = ust_arena_save(w->scratch);
            ust_nurbs_curve pc;
            ust_vec2 *q;
            double ta, tb, dev = 0;
            if (ci == NONE || n == 0 || !pcurve_of(w, ci, si, uv[base + a], &pc)) {
                ust_arena_restore(w->scratch, mk);
                continue;
            }
            q = UST_NEW(w->scratch, ust_vec2, n);
            if (q == NULL) {
                ust_arena_restore(w->scratch, mk);
                continue;
            }
            ta = pcurve_param(&pc, uv[base + a]);
            tb = pcurve_param(&pc, uv[base + (e % lp->count)]);
            for (k = 0; k < n && dev <= 10 * UST_STEP_CHORD_TOL; k++) {
                ust_vec3 c[3], p;
                double dmin = -1;
                uint32_t j, j0 = k >= 2 ? k - 2 : 0, j1 = k + 2 < n ? k + 2 : n;
                (void)ust_nurbs_curve_eval(&pc, (ust_real)(ta + (tb - ta) * k / n), 0, c);
                q[k].x = c[0].x;
                q[k].y = c[0].y;
                /* on the surface by definition: rounding (the float build) may put it a
                 * little outside the knot range; farther is a PCURVE of another range */
                {
                    ust_real x = q[k].x, y = q[k].y;
                    const ust_nurbs_surface *sf = &f->surface;
                    ust_real su = sf->knots_u[sf->count_u] - sf->knots_u[sf->degree_u];
                    ust_real sv = sf->knots_v[sf->count_v] - sf->knots_v[sf->degree_v];
                    (void)usti_face_clamp(sf, &q[k].x, &q[k].y);
                    if (usti_fabs(x - q[k].x) > su * UST_R(1e-5) ||
                        usti_fabs(y - q[k].y) > sv * UST_R(1e-5)) {
                        dev = 1e300;
                        break;
                    }
                }
                if (ust_nurbs_point(&f->surface, q[k].x, q[k].y, &p) != UST_OK) {
                    dev = 1e300;
                    break;
                }
                for (j = j0; j < j1 || j == j0; j++) {
                    double dd = seg_dist(p, mp[base + a + j], mp[base + (a + j + 1u) % lp->count]);
                    if (dmin < 0 || dd < dmin) {
                        dmin = dd;
                    }
                }
                dev = dmin > dev ? dmin : dev;
            }
            if (dev <= 10 * UST_STEP_CHORD_TOL) {
                memcpy(&uv[base + a], q, sizeof *q * n);
                w->pcurve_edges++;
                if (dev > w->pcurve_dev) {
                    w->pcurve_dev = dev;
                }
            }
            ust_arena_restore(w->scratch, mk);
        }
    }
}

/* Reverses loop q[0..n-1] keeping q[0] first (q0, q(n-1), ..., q1) and its segments
 * (their runs reversed, `reversed` toggled, still sorted by first point); then makes
 * the angle x continuous again. */
static ust_status reverse_loop(walker *w, ust_vec2 *q, uint32_t n, ust_face_segment *sg,
                               uint32_t ns)
{
    uint32_t i;
    ust_arena_mark m = ust_arena_save(w->scratch);
    ust_face_segment *copy = UST_NEW(w->scratch, ust_face_segment, ns > 0 ? ns : 1);
    if (copy == NULL) {
        w->fatal = ust_arena_oom(w->scratch, w->diag, "step");
        return UST_ENOMEM;
    }
    for (i = 1; i < n - i; i++) {
        ust_vec2 tq = q[i];
        q[i] = q[n - i];
        q[n - i] = tq;
    }
    memcpy(copy, sg, sizeof *sg * ns);
    /* old segment i runs from point f_i to f_(i+1) (or back to 0); reversed it starts at
     * n - f_(i+1), and the last old one becomes the first */
    for (i = 0; i < ns; i++) {
        uint32_t end = i + 1 < ns ? copy[i + 1].first : n;
        ust_face_segment *o = &sg[ns - 1 - i];
        *o = copy[i];
        o->first = (n - end) % n;
        o->reversed = !copy[i].reversed;
    }
    for (i = 1; i < n; i++) {
        q[i].x = (ust_real)((double)q[i - 1].x + wrap_pi((double)q[i].x - (double)q[i - 1].x));
    }
    ust_arena_restore(w->scratch, m);
    return UST_OK;
}

/* The index of the segment of sg[0..ns-1] holding point k. */
static uint32_t segment_at(const ust_face_segment *sg, uint32_t ns, uint32_t k)
{
    uint32_t i = 0;
    while (i + 1 < ns && sg[i + 1].first <= k) {
        i++;
    }
    return i;
}

/* Joins the two loops that wind once around the axis (wind[] = +-1) into one band loop
 * in (angle, height): loop A turned to increase from its first angle a to a + 2 pi, the
 * seam up, loop B cut at the angle a (+ 2 pi) and run back to a, the seam down. The
 * other loops (holes) follow. New arrays in `out`. */
static ust_status merge_band(walker *w, ust_vec2 **uv_io, ust_face_loop **loops_io,
                             uint32_t *nloops_io, const int *wind, bool *outer,
                             const char **reason)
{
    const double tp = 2 * 3.14159265358979323846;
    ust_face_loop *loops = *loops_io, *nl;
    uint32_t nloops = *nloops_io, ia = UINT32_MAX, ib = UINT32_MAX, li, k, total = 0, nseg = 0;
    ust_vec2 *nuv, *A, *B;
    ust_face_segment *nsg, *SA, *SB;
    uint32_t na, nb, nsa, nsb, cut = 0, pos, sp, sc;
    double a0, qx, qy, fq;
    bool skip_first, skip_last;
    for (li = 0; li < nloops; li++) {
        total += loops[li].count;
        nseg += loops[li].segment_count;
        if (wind[li] != 0) {
            if (ia == UINT32_MAX) {
                ia = li;
            } else {
                ib = li;
            }
        }
    }
    /* the loops' points and segments are writable: they live in this face's arrays */
    A = *uv_io + (loops[ia].uv - *uv_io);
    B = *uv_io + (loops[ib].uv - *uv_io);
    na = loops[ia].count;
    nb = loops[ib].count;
    nsa = loops[ia].segment_count;
    nsb = loops[ib].segment_count;
    SA = (ust_face_segment *)NULL;
    SB = (ust_face_segment *)NULL;
    nuv = UST_NEW(w->out, ust_vec2, total + 3u);
    nsg = UST_NEW(w->out, ust_face_segment, nseg + 4u);
    nl = UST_NEW(w->out, ust_face_loop, nloops - 1u);
    {
        ust_face_segment *tmp = UST_NEW(w->out, ust_face_segment, nsa + nsb + 2u);
        if (nuv == NULL || nsg == NULL || nl == NULL || tmp == NULL) {
            w->fatal = ust_arena_oom(w->out, w->diag, "step");
            return UST_ENOMEM;
        }
        SA = tmp;
        SB = tmp + nsa;
        memcpy(SA, loops[ia].segments, sizeof *SA * nsa);
        memcpy(SB, loops[ib].segments, sizeof *SB * nsb);
    }
    if (na < 2 || nb < 2 || nsa == 0 || nsb == 0) {
        *reason = "band face with a degenerate loop";
        return UST_EDEGEN;
    }
    if (wind[ia] < 0 && reverse_loop(w, A, na, SA, nsa) != UST_OK) {
        return UST_ENOMEM;
    }
    if (wind[ib] > 0 && reverse_loop(w, B, nb, SB, nsb) != UST_OK) {
        return UST_ENOMEM;
    }
    /* A runs up from a0; B runs down: cut B where it passes a0 (mod 2 pi) */
    a0 = A[0].x;
    for (k = 0; k < nb; k++) {
        double x0 = B[k].x, x1 = k + 1 < nb ? (double)B[k + 1].x : (double)B[0].x - tp;
        double m = (double)usti_floor((ust_real)((x0 - a0) / tp)), c = a0 + tp * m;
        if (x1 <= c && c <= x0 && x0 > x1) {
            cut = k;
            break;
        }
    }
    if (k == nb) {
        *reason = "band face: a loop does not cross the seam angle";
        return UST_EDEGEN;
    }
    {
        double x0 = B[cut].x, x1 = cut + 1 < nb ? (double)B[cut + 1].x : (double)B[0].x - tp;
        double m = (double)usti_floor((ust_real)((x0 - a0) / tp)), c = a0 + tp * m;
        double y1 = cut + 1 < nb ? (double)B[cut + 1].y : (double)B[0].y;
        fq = x0 > x1 ? (x0 - c) / (x0 - x1) : 0;
        qx = c;
        qy = (double)B[cut].y + fq * (y1 - (double)B[cut].y);
    }
    /* Q on a point of B: that point is not repeated */
    skip_last = fq <= 1e-12;
    skip_first = !skip_last && fq >= 1 - 1e-12;
    /* the band: A, A's end at a0 + 2 pi, Q (B cut, at a0 + 2 pi), B on to the cut, Q at
     * a0; then the seam back to A[0] */
    pos = 0;
    sp = 0;
    for (k = 0; k < na; k++) {
        nuv[pos++] = A[k];
    }
    for (k = 0; k < nsa; k++) {
        nsg[sp++] = SA[k];
    }
    nuv[pos].x = (ust_real)((double)A[0].x + tp);
    nuv[pos].y = A[0].y;
    nsg[sp].first = pos;
    nsg[sp].edge = 0; /* the seam: no edge of the file */
    nsg[sp].reversed = false;
    sp++;
    pos++;
    sc = segment_at(SB, nsb, skip_first ? (cut + 1) % nb : cut);
    nuv[pos].x = (ust_real)(a0 + tp);
    nuv[pos].y = (ust_real)qy;
    nsg[sp] = SB[sc];
    nsg[sp].first = pos;
    sp++;
    pos++;
    {
        double shift = a0 + tp - qx;
        for (k = 1; k <= nb; k++) {
            uint32_t j = (cut + k) % nb;
            double x;
            if (j == 0 && cut + k == nb) { /* B wraps from its last point to its first */
                shift -= (double)B[0].x - ((double)B[nb - 1].x + wrap_pi((double)B[0].x -
                                                                         (double)B[nb - 1].x));
            }
            if ((k == 1 && skip_first) || (k == nb && skip_last)) {
                continue;
            }
            x = (double)B[j].x + shift;
            if (SB[segment_at(SB, nsb, j)].first == j) {
                nsg[sp] = SB[segment_at(SB, nsb, j)];
                nsg[sp].first = pos;
                sp++;
            }
            nuv[pos].x = (ust_real)x;
            nuv[pos].y = B[j].y;
            pos++;
        }
    }
    nuv[pos].x = (ust_real)a0;
    nuv[pos].y = (ust_real)qy;
    nsg[sp].first = pos;
    nsg[sp].edge = 0;
    nsg[sp].reversed = false;
    sp++;
    pos++;
    (void)sp;
    nl[0].count = pos;
    nl[0].uv = nuv;
    nl[0].segment_count = sp;
    nl[0].segments = nsg;
    outer[0] = true;
    k = 1;
    for (li = 0; li < nloops; li++) {
        uint32_t j;
        if (li == ia || li == ib) {
            continue;
        }
        nl[k].count = loops[li].count;
        nl[k].uv = nuv + pos;
        nl[k].segment_count = loops[li].segment_count;
        nl[k].segments = nsg + sp;
        for (j = 0; j < loops[li].count; j++) {
            nuv[pos++] = loops[li].uv[j];
        }
        for (j = 0; j < loops[li].segment_count; j++) {
            nsg[sp++] = loops[li].segments[j];
        }
        outer[k] = false;
        k++;
    }
    *uv_io = nuv;
    *loops_io = nl;
    *nloops_io = nloops - 1u;
    return UST_OK;
}

/* Coordinates of model point q (mm) in the surface's own terms: plane (x, y), cylinder
 * and cone (angle, height), sphere (longitude, latitude), torus (angle about the axis,
 * angle around the tube); *e is its distance from the surface. */
static void local_coords(const xf *inv, const double q[3], ust_face_kind kind, double r1,
                         double r2, double half, double *a, double *b, double *e)
{
    ust_vec3 l = xf_point(inv, q);
    double lx = l.x, ly = l.y, lz = l.z;
    double rho = (double)usti_sqrt((ust_real)(lx * lx + ly * ly));
    *a = rho > 0 ? (double)usti_atan2((ust_real)ly, (ust_real)lx) : 0;
    switch (kind) {
    case UST_FACE_PLANE:
        *a = lx;
        *b = ly;
        *e = dabs(lz);
        break;
    case UST_FACE_CYLINDER:
        *b = lz;
        *e = dabs(rho - r1);
        break;
    case UST_FACE_CONE: {
        double c = (double)usti_cos((ust_real)half), sn = (double)usti_sin((ust_real)half);
        *b = lz;
        *e = dabs((rho - (r1 + lz * sn / c)) * c);
        break;
    }
    case UST_FACE_SPHERE:
        *b = (double)usti_atan2((ust_real)lz, (ust_real)rho);
        *e = dabs((double)usti_sqrt((ust_real)(rho * rho + lz * lz)) - r1);
        break;
    default: /* torus */
        *b = (double)usti_atan2((ust_real)lz, (ust_real)(rho - r1));
        *e = dabs((double)usti_sqrt((ust_real)((rho - r1) * (rho - r1) + lz * lz)) - r2);
        break;
    }
}

/* True if model point p is the apex of a cone or a pole of a sphere (within 1e-9 of the
 * radius, relative). */
static bool is_apex(const xf *inv, ust_vec3 p, ust_face_kind kind, double r1, double half)
{
    double q[3] = {p.x, p.y, p.z}, rho;
    ust_vec3 l = xf_point(inv, q);
    rho = (double)usti_sqrt((ust_real)((double)l.x * (double)l.x + (double)l.y * (double)l.y));
    if (kind == UST_FACE_CONE) {
        double c = (double)usti_cos((ust_real)half), sn = (double)usti_sin((ust_real)half);
        double scale = dabs(r1) + dabs((double)l.z * sn / c) + 1e-300;
        return rho <= 1e-7 * scale;
    }
    return rho <= 1e-7 * r1;
}

/* Doubles every apex point of the loops (mp and the loop arrays are replaced by copies
 * with room, segments re-indexed: the second copy starts no segment). */
static ust_status split_apex(walker *w, const xf *inv, ust_face_kind kind, double r1,
                             double half, const ust_vec3 **mp_io, ust_vec2 **uv_io,
                             ust_face_loop **loops_io, uint32_t nloops, uint32_t total)
{
    const ust_vec3 *mp = *mp_io;
    ust_face_loop *loops = *loops_io, *nl;
    uint32_t li, k, pos = 0, sp = 0, nseg = 0, base = 0;
    ust_vec3 *nmp;
    ust_vec2 *nuv;
    ust_face_segment *nsg;
    for (li = 0; li < nloops; li++) {
        nseg += loops[li].segment_count;
    }
    nmp = UST_NEW(w->scratch, ust_vec3, 2 * total);
    nuv = UST_NEW(w->out, ust_vec2, 2 * total);
    nsg = UST_NEW(w->out, ust_face_segment, nseg > 0 ? nseg : 1);
    nl = UST_NEW(w->out, ust_face_loop, nloops);
    if (nmp == NULL || nuv == NULL || nsg == NULL || nl == NULL) {
        w->fatal = ust_arena_oom(nmp == NULL ? w->scratch : w->out, w->diag, "step");
        return UST_ENOMEM;
    }
    for (li = 0; li < nloops; li++) {
        uint32_t n = loops[li].count, start = pos, j = 0;
        nl[li].uv = nuv + start;
        nl[li].segments = nsg + sp;
        nl[li].segment_count = loops[li].segment_count;
        for (k = 0; k < n; k++) {
            while (j < loops[li].segment_count && loops[li].segments[j].first == k) {
                nsg[sp] = loops[li].segments[j];
                nsg[sp].first = pos - start;
                sp++;
                j++;
            }
            nmp[pos++] = mp[base + k];
            if (is_apex(inv, mp[base + k], kind, r1, half)) {
                nmp[pos++] = mp[base + k];
            }
        }
        nl[li].count = pos - start;
        base += n;
    }
    *mp_io = nmp;
    *uv_io = nuv;
    *loops_io = nl;
    return UST_OK;
}

/* Adds the line of a cone's apex or a sphere's pole at height vp as a loop winding
 * `dir` (+-1) once around the axis, then joins it with the one winding loop as a band. */
static ust_status add_pole_loop(walker *w, ust_vec2 **uv_io, ust_face_loop **loops_io,
                                uint32_t *nloops_io, int *wind, bool *outer, double vp,
                                int dir)
{
    const double tp = 2 * 3.14159265358979323846;
    ust_face_loop *loops = *loops_io, *nl;
    uint32_t nloops = *nloops_io, li, total = 0, k, pos = 0;
    ust_vec2 *nuv;
    ust_face_segment *seg;
    for (li = 0; li < nloops; li++) {
        total += loops[li].count;
    }
    nuv = UST_NEW(w->out, ust_vec2, total + 3u);
    nl = UST_NEW(w->out, ust_face_loop, nloops + 1u);
    seg = UST_NEW(w->out, ust_face_segment, 1);
    if (nuv == NULL || nl == NULL || seg == NULL) {
        w->fatal = ust_arena_oom(w->out, w->diag, "step");
        return UST_ENOMEM;
    }
    for (li = 0; li < nloops; li++) {
        nl[li] = loops[li];
        nl[li].uv = nuv + pos;
        for (k = 0; k < loops[li].count; k++) {
            nuv[pos++] = loops[li].uv[k];
        }
    }
    for (k = 0; k < 3; k++) {
        nuv[pos + k].x = (ust_real)(dir * tp * (double)k / 3.0);
        nuv[pos + k].y = (ust_real)vp;
    }
    seg->first = 0;
    seg->edge = 0; /* the apex or pole: no edge of the file */
    seg->reversed = false;
    nl[nloops].count = 3;
    nl[nloops].uv = nuv + pos;
    nl[nloops].segment_count = 1;
    nl[nloops].segments = seg;
    wind[nloops] = dir;
    outer[nloops] = false;
    *uv_io = nuv;
    *loops_io = nl;
    *nloops_io = nloops + 1u;
    return UST_OK;
}

/* Plane, cylinder, cone, sphere and torus faces: the loop points in the surface's own
 * coordinates (angles unwrapped along each loop), the exact NURBS patch over their
 * range from the shared constructors, then the NURBS parameters of the points. */
static ust_status merge_band(walker *w, ust_vec2 **uv_io, ust_face_loop **loops_io,
                             uint32_t *nloops_io, const int *wind, bool *outer,
                             const char **reason);

static ust_status analytic_face(walker *w, ust_face *f, uint32_t si, const xf *t, double s,
                                const ust_vec3 *mp, ust_vec2 **uv_io, ust_face_loop **loops_io,
                                uint32_t *nloops_io, bool *loop_outer, const char **reason)
{
    ust_vec2 *uv = *uv_io;
    ust_face_loop *loops = *loops_io;
    uint32_t nloops = *nloops_io, nwind = 0;
    int *wind = UST_NEW(w->scratch, int, nloops + 2u); /* released with the face's scratch */
    const ust_step *doc = w->doc;
    const double tp = 2 * 3.14159265358979323846;
    xf pf, inv;
    double r1 = 0, r2 = 0, half = 0, dev = 0, lo[2] = {0, 0}, hi[2] = {0, 0};
    uint32_t li, k, base = 0;
    ust_vec3 o, z, x;
    ust_status st;
    ust_diag d;
    bool ang_u = f->kind != UST_FACE_PLANE;
    bool ang_v = f->kind == UST_FACE_SPHERE || f->kind == UST_FACE_TORUS;
    bool wrap_v = f->kind == UST_FACE_TORUS;
    if (wind == NULL) {
        w->fatal = ust_arena_oom(w->scratch, w->diag, "step");
        return UST_ENOMEM;
    }
    if (f->kind != UST_FACE_PLANE && f->kind != UST_FACE_CYLINDER &&
        f->kind != UST_FACE_CONE && f->kind != UST_FACE_SPHERE && f->kind != UST_FACE_TORUS) {
        *reason = "surface type not supported";
        return UST_EUNSUP;
    }
    if (!placement(doc, ref_of(doc, attr(doc, si, 1)), s, &pf)) {
        *reason = "surface without a valid AXIS2_PLACEMENT_3D";
        return UST_EPARSE;
    }
    if (f->kind != UST_FACE_PLANE) {
        if (!real_of(doc, attr(doc, si, 2), &r1)) {
            *reason = "surface radius is not a number";
            return UST_EPARSE;
        }
        r1 *= s;
        if (f->kind == UST_FACE_CONE) {
            if (!real_of(doc, attr(doc, si, 3), &half)) {
                *reason = "cone semi-angle is not a number";
                return UST_EPARSE;
            }
            half *= angle_factor(doc);
        } else if (f->kind == UST_FACE_TORUS) {
            if (!real_of(doc, attr(doc, si, 3), &r2)) {
                *reason = "torus minor radius is not a number";
                return UST_EPARSE;
            }
            r2 *= s;
        }
    }
    if (w->offset != 0) {
        /* an OFFSET_SURFACE of an elementary surface is one of its kind: exact */
        double od = w->offset, r0 = f->kind == UST_FACE_TORUS ? r2 : r1;
        const char *what = NULL;
        switch (f->kind) {
        case UST_FACE_PLANE:
            pf.m[9] += pf.m[2] * od;
            pf.m[10] += pf.m[5] * od;
            pf.m[11] += pf.m[8] * od;
            break;
        case UST_FACE_CONE:
            r1 += od / (double)usti_cos((ust_real)half);
            what = r1 < 0 ? "cone's reference radius" : NULL;
            break;
        case UST_FACE_TORUS:
            r2 += od;
            what = !(r2 > 0) || !(r2 < r1) ? "torus' minor radius" : NULL;
            break;
        default:
            r1 += od;
            what = !(r1 > 0) ? (f->kind == UST_FACE_SPHERE ? "sphere's radius"
                                                          : "cylinder's radius")
                             : NULL;
            break;
        }
        if (what != NULL) {
            ust_diag_clear(&d);
            ust_diag_set(&d, UST_EDEGEN, "the offset by %g mm takes the %s %g mm to %g mm: "
                                         "the offset surface degenerates or intersects "
                                         "itself; refused",
                         od, what, r0, f->kind == UST_FACE_TORUS ? r2 : r1);
            memcpy(w->why, d.msg, sizeof w->why);
            *reason = w->why;
            return UST_EDEGEN;
        }
    }
    pf = xf_mul(t, &pf);
    inv = xf_inv_rigid(&pf);
    o = usti_v3((ust_real)pf.m[9], (ust_real)pf.m[10], (ust_real)pf.m[11]);
    x = usti_v3((ust_real)pf.m[0], (ust_real)pf.m[3], (ust_real)pf.m[6]);
    z = usti_v3((ust_real)pf.m[2], (ust_real)pf.m[5], (ust_real)pf.m[8]);
    /* Apex of a cone, poles of a sphere: the angle is undefined there; a loop through such
     * a point gets it twice, at the angle it arrives with and the one it leaves with. */
    if (f->kind == UST_FACE_CONE || f->kind == UST_FACE_SPHERE) {
        uint32_t napex = 0, total = 0;
        for (li = 0; li < nloops; li++) {
            total += loops[li].count;
        }
        for (k = 0; k < total; k++) {
            if (is_apex(&inv, mp[k], f->kind, r1, half)) {
                napex++;
            }
        }
        if (napex > 0) {
            st = split_apex(w, &inv, f->kind, r1, half, &mp, uv_io, loops_io, nloops, total);
            if (st != UST_OK) {
                return st;
            }
            uv = *uv_io;
            loops = *loops_io;
            f->loops = loops;
        }
    }
    for (li = 0; li < nloops; li++) {
        double prev_u = 0, prev_v = 0, first_u = 0, first_v = 0;
        uint32_t n = loops[li].count;
        /* raw coordinates; apex points take the angle of the neighbour that is not one */
        for (k = 0; k < n; k++) {
            double q[3] = {mp[base + k].x, mp[base + k].y, mp[base + k].z}, a, bb, e;
            local_coords(&inv, q, f->kind, r1, r2, half, &a, &bb, &e);
            if (e > dev) {
                dev = e;
            }
            uv[base + k].x = (ust_real)a;
            uv[base + k].y = (ust_real)bb;
        }
        if (f->kind == UST_FACE_CONE || f->kind == UST_FACE_SPHERE) {
            for (k = 0; k < n; k++) {
                if (is_apex(&inv, mp[base + k], f->kind, r1, half)) {
                    uint32_t nb2 = (k + 1) % n, pv = (k + n - 1) % n;
                    bool next_apex = is_apex(&inv, mp[base + nb2], f->kind, r1, half);
                    uint32_t from = next_apex ? pv : nb2;
                    uv[base + k].x = uv[base + from].x;
                }
            }
        }
        {
            /* the jump between the two copies of an apex point is whatever keeps the loop
             * from winding (it is pi, or near it, either way round) */
            uint32_t jk = UINT32_MAX;
            double sum = 0;
            if (ang_u && (f->kind == UST_FACE_CONE || f->kind == UST_FACE_SPHERE)) {
                for (k = 0; k < n; k++) {
                    uint32_t pv = (k + n - 1) % n;
                    sum += wrap_pi((double)uv[base + k].x - (double)uv[base + pv].x);
                    if (jk == UINT32_MAX && n > 2 && is_apex(&inv, mp[base + k], f->kind, r1, half) &&
                        is_apex(&inv, mp[base + pv], f->kind, r1, half)) {
                        jk = k;
                    }
                }
            }
            for (k = 0; k < n; k++) {
                double a = uv[base + k].x, bb = uv[base + k].y;
                if (k > 0 && ang_u) {
                    a = prev_u + wrap_pi(a - prev_u);
                    if (k == jk) {
                        a -= sum;
                    }
                }
                if (k > 0 && wrap_v) {
                    bb = prev_v + wrap_pi(bb - prev_v);
                }
                if (k == 0) {
                    first_u = a;
                    first_v = bb;
                }
                uv[base + k].x = (ust_real)a;
                uv[base + k].y = (ust_real)bb;
                prev_u = a;
                prev_v = bb;
            }
            if (jk != UINT32_MAX) { /* closed in parameter space by construction */
                prev_u = first_u + wrap_pi(prev_u - first_u);
                if (jk == 0) { /* the closing jump is the apex one: it spans the rest */
                    prev_u = first_u;
                }
            }
        }
        /* a loop that winds around the axis is not closed in parameter space */
        {
            double wu = prev_u + wrap_pi(first_u - prev_u) - first_u;
            wind[li] = !ang_u || dabs(wu) < 1.0 ? 0 : wu > 0 ? 1 : -1;
            nwind += wind[li] != 0;
            if (wrap_v && dabs(prev_v + wrap_pi(first_v - prev_v) - first_v) > 1.0) {
                *reason = "a trim loop winds around the torus' tube";
                return UST_EUNSUP;
            }
        }
        base += n;
    }
    if (nwind == 1 && (f->kind == UST_FACE_CONE || f->kind == UST_FACE_SPHERE)) {
        /* a cap: one loop around the axis; the rest of its boundary is the apex or the
         * pole on the side of the loop's mean height, a line in parameter space */
        double mean = 0, vp;
        uint32_t n0 = 0;
        for (li = 0; li < nloops && wind[li] == 0; li++) {
        }
        for (k = 0; k < loops[li].count; k++) {
            mean += (double)loops[li].uv[k].y;
            n0++;
        }
        mean /= n0 > 0 ? n0 : 1;
        if (f->kind == UST_FACE_CONE) {
            double tn = (double)usti_sin((ust_real)half) / (double)usti_cos((ust_real)half);
            if (!(dabs(tn) > 1e-12)) {
                *reason = "cone with a zero semi-angle";
                return UST_EINVAL;
            }
            vp = -r1 / tn;
        } else {
            /* the face lies left of its loop about its normal: a loop running east (about
             * +z) bounds the northern cap when the face's normal points outwards */
            int side = wind[li] * (f->reversed ? -1 : 1);
            vp = side > 0 ? tp / 4 : -tp / 4;
            (void)mean;
        }
        st = add_pole_loop(w, uv_io, loops_io, nloops_io, wind, loop_outer, vp,
                           -wind[li]);
        if (st != UST_OK) {
            return st;
        }
        nwind = 2;
        uv = *uv_io;
        loops = *loops_io;
        nloops = *nloops_io;
    }
    if (nwind > 0) {
        /* a band bounded by two full turns (no seam edge): one loop with the seam */
        if (nwind != 2 || f->kind == UST_FACE_PLANE || f->kind == UST_FACE_TORUS) {
            *reason = nwind == 1 ? "a trim loop winds once around the surface's axis"
                                 : "more than two trim loops wind around the surface's axis";
            return UST_EUNSUP;
        }
        st = merge_band(w, uv_io, loops_io, nloops_io, wind, loop_outer, reason);
        if (st != UST_OK) {
            return st;
        }
        uv = *uv_io;
        loops = *loops_io;
        nloops = *nloops_io;
    }
    f->loops = loops;
    f->loop_count = nloops;
    /* holes moved by whole turns next to loop 0 (the outer candidate) */
    base = 0;
    for (li = 0; li < nloops; li++) {
        double mu = 0, mv = 0, su = 0, sv = 0;
        for (k = 0; k < loops[li].count; k++) {
            mu += (double)uv[base + k].x;
            mv += (double)uv[base + k].y;
        }
        mu /= loops[li].count;
        mv /= loops[li].count;
        if (li == 0) {
            lo[0] = mu;
            lo[1] = mv;
        } else {
            if (ang_u) {
                su = tp * (double)usti_floor((ust_real)((lo[0] - mu) / tp + 0.5));
            }
            if (wrap_v) {
                sv = tp * (double)usti_floor((ust_real)((lo[1] - mv) / tp + 0.5));
            }
            for (k = 0; k < loops[li].count; k++) {
                uv[base + k].x = (ust_real)((double)uv[base + k].x + su);
                uv[base + k].y = (ust_real)((double)uv[base + k].y + sv);
            }
        }
        base += loops[li].count;
    }
    for (k = 0; k < base; k++) {
        if (k == 0 || (double)uv[k].x < lo[0]) {
            lo[0] = (double)uv[k].x;
        }
        if (k == 0 || (double)uv[k].x > hi[0]) {
            hi[0] = (double)uv[k].x;
        }
        if (k == 0 || (double)uv[k].y < lo[1]) {
            lo[1] = (double)uv[k].y;
        }
        if (k == 0 || (double)uv[k].y > hi[1]) {
            hi[1] = (double)uv[k].y;
        }
    }
    if (base < 3 || !(hi[0] > lo[0]) || !(hi[1] > lo[1])) {
        *reason = "face whose loops enclose no area";
        return UST_EDEGEN;
    }
    if (ang_u && hi[0] - lo[0] > tp) {
        if (hi[0] - lo[0] > tp * (1 + 64 * (double)UST_REAL_EPSILON)) {
            *reason = "face loops span more than a full turn";
            return UST_EINVAL;
        }
        hi[0] = lo[0] + tp;
    }
    if (ang_v && !wrap_v) { /* sphere latitude */
        if (lo[1] < -tp / 4) {
            lo[1] = -tp / 4;
        }
        if (hi[1] > tp / 4) {
            hi[1] = tp / 4;
        }
    }
    if (wrap_v && hi[1] - lo[1] > tp) {
        hi[1] = lo[1] + tp;
    }
    ust_diag_clear(&d);
    switch (f->kind) {
    case UST_FACE_PLANE:
        st = ust_nurbs_make_plane(o, z, x, (ust_real)lo[0], (ust_real)hi[0], (ust_real)lo[1],
                                  (ust_real)hi[1], &f->surface, w->out, &d);
        break;
    case UST_FACE_CYLINDER:
        st = ust_nurbs_make_cylinder(o, z, x, (ust_real)r1, (ust_real)lo[0], (ust_real)hi[0],
                                     (ust_real)lo[1], (ust_real)hi[1], &f->surface, w->out, &d);
        break;
    case UST_FACE_CONE:
        st = ust_nurbs_make_cone(o, z, x, (ust_real)r1, (ust_real)half, (ust_real)lo[0],
                                 (ust_real)hi[0], (ust_real)lo[1], (ust_real)hi[1], &f->surface,
                                 w->out, &d);
        break;
    case UST_FACE_SPHERE:
        st = ust_nurbs_make_sphere(o, z, x, (ust_real)r1, (ust_real)lo[0], (ust_real)hi[0],
                                   (ust_real)lo[1], (ust_real)hi[1], &f->surface, w->out, &d);
        break;
    default:
        st = ust_nurbs_make_torus(o, z, x, (ust_real)r1, (ust_real)r2, (ust_real)lo[0],
                                  (ust_real)hi[0], (ust_real)lo[1], (ust_real)hi[1],
                                  &f->surface, w->out, &d);
        break;
    }
    if (st == UST_ENOMEM) {
        w->fatal = ust_arena_oom(w->out, w->diag, "step");
        return st;
    }
    if (st != UST_OK) {
        *reason = "the surface's exact NURBS form could not be built";
        return st;
    }
    for (k = 0; k < base; k++) {
        if (ang_u) {
            uv[k].x = ust_nurbs_arc_param((ust_real)lo[0], (ust_real)hi[0], uv[k].x);
        }
        if (ang_v) {
            uv[k].y = ust_nurbs_arc_param((ust_real)lo[1], (ust_real)hi[1], uv[k].y);
        }
    }
    f->max_projection_mm = dev;
    f->flags |= UST_FACE_PROJECTED;
    w->radius = f->kind == UST_FACE_CYLINDER ? r1 : 0;
    return UST_OK;
}

/* ---- Areas of plane and cylinder faces ------------------------------------------------ */

/* The area of a plane or cylinder face inside its loops as the polylines they are, the
 * same integral as ust_face_area() (Green's theorem, the closed integral of F dv with
 * F(u, v) the integral of |S_u x S_v| from u0) but in closed form where the exact NURBS
 * forms of ust_nurbs_make_plane / _cylinder allow it: a plane is affine in (u, v), so
 * |S_u x S_v| is one constant J and the area J times the loops' signed polygon area; a
 * cylinder is theta(u) around (the rational arc's angle, ust_nurbs_arc_angle) and
 * affine along, so F = r c theta(u) (c = |S_v|, constant) and each segment's share a 1D
 * integral of the angle alone, 15 angle evaluations where the general path takes 15 x 15
 * surface evaluations with derivatives. Loops oriented (ust_face_loops_check). */
typedef struct cyl_seg {
    ust_real a0, a1;
    ust_vec2 a, d;
} cyl_seg;

static ust_status cyl_theta(void *ctx, ust_real s, ust_real *value)
{
    const cyl_seg *c = (const cyl_seg *)ctx;
    *value = ust_nurbs_arc_angle(c->a0, c->a1, c->a.x + s * c->d.x);
    return UST_OK;
}

static ust_status plane_cyl_area(const ust_face *f, double r, double *area, ust_diag *diag)
{
    const ust_nurbs_surface *sf = &f->surface;
    ust_real um = (sf->knots_u[sf->degree_u] + sf->knots_u[sf->count_u]) / 2;
    ust_real vm = (sf->knots_v[sf->degree_v] + sf->knots_v[sf->count_v]) / 2;
    ust_nurbs_derivs d;
    usti_ksum sum = {0, 0};
    ust_real err = 0, scale;
    uint32_t l, i;
    cyl_seg c;
    ust_status st = ust_nurbs_eval(sf, um, vm, 1, &d);
    if (st != UST_OK) {
        return ust_diag_set(diag, st, "face %u: the surface cannot be evaluated",
                            (unsigned)f->id);
    }
    c.a0 = sf->knots_u[sf->degree_u];
    c.a1 = sf->knots_u[sf->count_u];
    if (f->kind == UST_FACE_PLANE) {
        scale = usti_v3_len(usti_v3_cross(d.su, d.sv));
        for (l = 0; l < f->loop_count; l++) {
            usti_ksum_add(&sum, usti_face_loop_area(f->loops[l].uv, f->loops[l].count));
        }
    } else {
        scale = (ust_real)r * usti_v3_len(d.sv);
        for (l = 0; l < f->loop_count; l++) {
            const ust_face_loop *lp = &f->loops[l];
            for (i = 0; i < lp->count; i++) {
                ust_vec2 a = lp->uv[i], b = lp->uv[(i + 1u) % lp->count];
                ust_real I;
                if (a.y == b.y) {
                    continue;
                }
                c.a = a;
                c.d.x = b.x - a.x;
                c.d.y = b.y - a.y;
                st = usti_gk15(cyl_theta, &c, 0, 1, (ust_real)UST_FACE_AREA_REL,
                               (ust_real)UST_FACE_AREA_REL * UST_R(1e-3), 16, &I, &err);
                if (st != UST_OK) {
                    return ust_diag_set(diag, st, "face %u: the area integral failed (%s)",
                                        (unsigned)f->id, ust_status_str(st));
                }
                usti_ksum_add(&sum, I * c.d.y);
            }
        }
    }
    sum.s *= scale;
    if (!usti_isfinite(sum.s)) {
        return ust_diag_set(diag, UST_ERANGE, "face %u: the area is not finite",
                            (unsigned)f->id);
    }
    if (err * scale > UST_R(1e-6) * usti_fabs(sum.s) + scale * UST_R(1e-12)) {
        return ust_diag_set(diag, UST_ENOCONV, "face %u: the area integral did not converge",
                            (unsigned)f->id);
    }
    *area = (double)sum.s;
    return UST_OK;
}

/* A bounded curve of the file as a NURBS curve in model space (mm, placed): B-spline and
 * Bezier curves as they are, circles and ellipses as a full turn, polylines, and
 * TRIMMED_CURVEs of circles, ellipses and lines with parameter trims. */
static ust_status step_curve(walker *w, uint32_t ci, const xf *t, double s,
                             ust_nurbs_curve *c, const char **reason)
{
    const ust_step *doc = w->doc;
    uint32_t code = code_of(doc, ci);
    ust_diag d;
    ust_status st;
    double t0 = 0, t1 = 0;
    bool trimmed = false;
    ust_diag_clear(&d);
    if (code == USTI_STEP_TRIMMED_CURVE) {
        /* TRIMMED_CURVE(name, basis, trim_1, trim_2, sense, preference): the parameter
         * values of the trims (PARAMETER_VALUE(x)) */
        uint32_t l1 = attr(doc, ci, 2), l2 = attr(doc, ci, 3), k;
        bool h1 = false, h2 = false;
        for (k = 0; l1 != NONE && k < doc->values[l1].n; k++) {
            uint32_t v = ust_step_item(doc, l1, k);
            if (doc->values[v].kind == UST_STEP_TYPED && real_of(doc, v, &t0)) {
                h1 = true;
            }
        }
        for (k = 0; l2 != NONE && k < doc->values[l2].n; k++) {
            uint32_t v = ust_step_item(doc, l2, k);
            if (doc->values[v].kind == UST_STEP_TYPED && real_of(doc, v, &t1)) {
                h2 = true;
            }
        }
        if (!h1 || !h2 || bool_of(doc, attr(doc, ci, 4)) != 1) {
            *reason = "swept TRIMMED_CURVE without parameter trims (or with sense .F.)";
            return UST_EUNSUP;
        }
        trimmed = true;
        ci = ref_of(doc, attr(doc, ci, 1));
        code = code_of(doc, ci);
    }
    if (code == USTI_STEP_CIRCLE || code == USTI_STEP_ELLIPSE) {
        xf f;
        double r1, r2;
        ust_vec3 o, x, z;
        if (!placement(doc, ref_of(doc, attr(doc, ci, 1)), s, &f) ||
            !real_of(doc, attr(doc, ci, 2), &r1) ||
            (code == USTI_STEP_ELLIPSE && !real_of(doc, attr(doc, ci, 3), &r2))) {
            *reason = "malformed swept circle or ellipse";
            return UST_EPARSE;
        }
        if (code == USTI_STEP_CIRCLE) {
            r2 = r1;
        }
        f = xf_mul(t, &f);
        o = usti_v3((ust_real)f.m[9], (ust_real)f.m[10], (ust_real)f.m[11]);
        x = usti_v3((ust_real)f.m[0], (ust_real)f.m[3], (ust_real)f.m[6]);
        z = usti_v3((ust_real)f.m[2], (ust_real)f.m[5], (ust_real)f.m[8]);
        if (trimmed) {
            double af = angle_factor(doc);
            t0 *= af;
            t1 *= af;
            while (t1 <= t0) {
                t1 += 2 * 3.14159265358979323846;
            }
        } else {
            t0 = 0;
            t1 = 2 * 3.14159265358979323846;
        }
        st = ust_nurbs_make_ellipse(o, z, x, (ust_real)(r1 * s), (ust_real)(r2 * s),
                                    (ust_real)t0, (ust_real)t1, c, w->out, &d);
    } else if (code == USTI_STEP_LINE && trimmed) {
        /* LINE(name, pnt, VECTOR(name, orientation, magnitude)): pnt + t magnitude dir */
        double p[3], dir[3], mag, a[3], b[3];
        uint32_t vec = ref_of(doc, attr(doc, ci, 2));
        if (!coords(doc, ref_of(doc, attr(doc, ci, 1)), USTI_STEP_CARTESIAN_POINT, p) ||
            !coords(doc, ref_of(doc, attr(doc, vec, 1)), USTI_STEP_DIRECTION, dir) ||
            !real_of(doc, attr(doc, vec, 2), &mag) || !(t1 > t0)) {
            *reason = "malformed swept line";
            return UST_EPARSE;
        }
        norm3(dir);
        for (uint32_t k = 0; k < 3; k++) {
            a[k] = (p[k] + t0 * mag * dir[k]) * s;
            b[k] = (p[k] + t1 * mag * dir[k]) * s;
        }
        st = ust_nurbs_make_line(xf_point(t, a), xf_point(t, b), (ust_real)t0, (ust_real)t1, c,
                                 w->out, &d);
    } else if (code == USTI_STEP_POLYLINE) {
        uint32_t l = attr(doc, ci, 1), k, n;
        ust_vec3 *pts;
        if (l == NONE || doc->values[l].kind != UST_STEP_LIST || doc->values[l].n < 2) {
            *reason = "malformed swept polyline";
            return UST_EPARSE;
        }
        n = doc->values[l].n;
        pts = UST_NEW(w->scratch, ust_vec3, n);
        if (pts == NULL) {
            w->fatal = ust_arena_oom(w->scratch, w->diag, "step");
            return UST_ENOMEM;
        }
        for (k = 0; k < n; k++) {
            double q[3];
            if (!coords(doc, ref_of(doc, ust_step_item(doc, l, k)), USTI_STEP_CARTESIAN_POINT, q)) {
                *reason = "malformed swept polyline point";
                return UST_EPARSE;
            }
            q[0] *= s;
            q[1] *= s;
            q[2] *= s;
            pts[k] = xf_point(t, q);
        }
        st = ust_nurbs_make_polyline(pts, (int)n, NULL, c, w->out, &d);
    } else if (has_part(doc, ci, USTI_STEP_B_SPLINE_CURVE_WITH_KNOTS) ||
               has_part(doc, ci, USTI_STEP_B_SPLINE_CURVE) || code == USTI_STEP_BEZIER_CURVE) {
        bcurve bc;
        if (trimmed) {
            *reason = "trimmed swept B-spline curves are not read";
            return UST_EUNSUP;
        }
        if (!bcurve_init(doc, ci, &bc)) {
            *reason = "malformed swept B-spline curve";
            return UST_EPARSE;
        }
        st = bcurve_nurbs(doc, &bc, w->out, s, t, c, reason);
    } else {
        *reason = "swept curve of an unsupported type (bounded curves only)";
        return UST_EUNSUP;
    }
    if (st == UST_ENOMEM) {
        w->fatal = ust_arena_oom(w->out, w->diag, "step");
        return st;
    }
    if (st != UST_OK) {
        *reason = "the swept curve's NURBS form could not be built";
    }
    return st;
}

/* SURFACE_OF_LINEAR_EXTRUSION and SURFACE_OF_REVOLUTION: the exact NURBS surface of the
 * swept curve over the range the face's loop points need (found from the points: the
 * extent along the extrusion, the angles about the axis from the curve's own). */
static ust_status swept_surface(walker *w, ust_face *f, uint32_t si, const xf *t, double s,
                                const ust_vec3 *mp, uint32_t np, const char **reason)
{
    const ust_step *doc = w->doc;
    ust_nurbs_curve c;
    ust_status st;
    ust_diag d;
    uint32_t k;
    if (np == 0) {
        *reason = "swept surface face without loops";
        return UST_EDEGEN;
    }
    st = step_curve(w, ref_of(doc, attr(doc, si, 1)), t, s, &c, reason);
    if (st != UST_OK) {
        return st;
    }
    ust_diag_clear(&d);
    if (f->kind == UST_FACE_TABULATED) {
        /* (name, swept_curve, extrusion_axis VECTOR(name, orientation, magnitude)) */
        uint32_t vec = ref_of(doc, attr(doc, si, 2));
        double dir[3], mag, dd[3], len, pmin = 0, pmax = 0, cmin = 0, cmax = 0;
        ust_vec3 dv;
        xf rot = *t;
        if (!coords(doc, ref_of(doc, attr(doc, vec, 1)), USTI_STEP_DIRECTION, dir) ||
            !real_of(doc, attr(doc, vec, 2), &mag) || !(mag > 0) || norm3(dir) == 0) {
            *reason = "extrusion without a valid VECTOR";
            return UST_EPARSE;
        }
        rot.m[9] = rot.m[10] = rot.m[11] = 0;
        dv = xf_point(&rot, dir); /* the direction, rotated (unit) */
        dd[0] = dv.x;
        dd[1] = dv.y;
        dd[2] = dv.z;
        len = mag * s;
        for (k = 0; k < np; k++) {
            double p = (double)mp[k].x * dd[0] + (double)mp[k].y * dd[1] + (double)mp[k].z * dd[2];
            pmin = k == 0 || p < pmin ? p : pmin;
            pmax = k == 0 || p > pmax ? p : pmax;
        }
        for (k = 0; k < (uint32_t)c.count; k++) {
            double p = (double)c.ctrl[k].x * dd[0] + (double)c.ctrl[k].y * dd[1] +
                       (double)c.ctrl[k].z * dd[2];
            cmin = k == 0 || p < cmin ? p : cmin;
            cmax = k == 0 || p > cmax ? p : cmax;
        }
        st = ust_nurbs_make_extrude(&c, usti_v3((ust_real)(dd[0] * len), (ust_real)(dd[1] * len),
                                                (ust_real)(dd[2] * len)),
                                    (ust_real)((pmin - cmax) / len), (ust_real)((pmax - cmin) / len),
                                    &f->surface, w->out, &d);
    } else {
        /* (name, swept_curve, axis_position AXIS1_PLACEMENT(name, location, axis)) */
        uint32_t ax = ref_of(doc, attr(doc, si, 2));
        double o[3], z[3] = {0, 0, 1}, ref[3] = {0, 0, 0}, best = -1, lo = 0, hi = 0, prev = 0;
        ust_vec3 ow, zw;
        xf rot = *t;
        if (code_of(doc, ax) != USTI_STEP_AXIS1_PLACEMENT ||
            !coords(doc, ref_of(doc, attr(doc, ax, 1)), USTI_STEP_CARTESIAN_POINT, o) ||
            (ref_of(doc, attr(doc, ax, 2)) != NONE &&
             !coords(doc, ref_of(doc, attr(doc, ax, 2)), USTI_STEP_DIRECTION, z)) ||
            norm3(z) == 0) {
            *reason = "surface of revolution without a valid AXIS1_PLACEMENT";
            return UST_EPARSE;
        }
        o[0] *= s;
        o[1] *= s;
        o[2] *= s;
        ow = xf_point(t, o);
        rot.m[9] = rot.m[10] = rot.m[11] = 0;
        zw = xf_point(&rot, z);
        z[0] = zw.x;
        z[1] = zw.y;
        z[2] = zw.z;
        /* the generatrix's own angle: its control point farthest from the axis */
        for (k = 0; k < (uint32_t)c.count; k++) {
            double q[3] = {(double)c.ctrl[k].x - (double)ow.x, (double)c.ctrl[k].y - (double)ow.y,
                           (double)c.ctrl[k].z - (double)ow.z};
            double h = q[0] * z[0] + q[1] * z[1] + q[2] * z[2], r2;
            q[0] -= h * z[0];
            q[1] -= h * z[1];
            q[2] -= h * z[2];
            r2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
            if (r2 > best) {
                best = r2;
                memcpy(ref, q, sizeof ref);
            }
        }
        if (!(best > 0) || norm3(ref) == 0) {
            *reason = "the swept curve lies on the axis of revolution";
            return UST_EDEGEN;
        }
        for (k = 0; k < np; k++) {
            double q[3] = {(double)mp[k].x - (double)ow.x, (double)mp[k].y - (double)ow.y,
                           (double)mp[k].z - (double)ow.z};
            double y[3] = {z[1] * ref[2] - z[2] * ref[1], z[2] * ref[0] - z[0] * ref[2],
                           z[0] * ref[1] - z[1] * ref[0]};
            double a = (double)usti_atan2((ust_real)(q[0] * y[0] + q[1] * y[1] + q[2] * y[2]),
                                          (ust_real)(q[0] * ref[0] + q[1] * ref[1] + q[2] * ref[2]));
            if (k > 0) {
                a = prev + wrap_pi(a - prev);
            }
            lo = k == 0 || a < lo ? a : lo;
            hi = k == 0 || a > hi ? a : hi;
            prev = a;
        }
        if (hi - lo > 2 * 3.14159265358979323846 - 1e-6 || !(hi - lo > 1e-9)) {
            lo = 0;
            hi = 2 * 3.14159265358979323846;
        }
        st = ust_nurbs_make_revolve(&c, ow, usti_v3((ust_real)z[0], (ust_real)z[1], (ust_real)z[2]),
                                    (ust_real)lo, (ust_real)hi, &f->surface, w->out, &d);
    }
    if (st == UST_ENOMEM) {
        w->fatal = ust_arena_oom(w->out, w->diag, "step");
        return st;
    }
    if (st != UST_OK) {
        *reason = "the swept surface's exact NURBS form could not be built";
    }
    return st;
}

/* The face kind of a surface entity's code (B-spline and unknown types: NURBS). */
static ust_face_kind face_kind_of(uint32_t code)
{
    static const struct {
        uint16_t code;
        uint8_t kind;
    } kinds[] = {{USTI_STEP_PLANE, UST_FACE_PLANE},
                 {USTI_STEP_CYLINDRICAL_SURFACE, UST_FACE_CYLINDER},
                 {USTI_STEP_CONICAL_SURFACE, UST_FACE_CONE},
                 {USTI_STEP_SPHERICAL_SURFACE, UST_FACE_SPHERE},
                 {USTI_STEP_TOROIDAL_SURFACE, UST_FACE_TORUS},
                 {USTI_STEP_SURFACE_OF_REVOLUTION, UST_FACE_REVOLUTION},
                 {USTI_STEP_SURFACE_OF_LINEAR_EXTRUSION, UST_FACE_TABULATED},
                 {USTI_STEP_OFFSET_SURFACE, UST_FACE_OFFSET}};
    size_t k;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        if (kinds[k].code == code) {
            return (ust_face_kind)kinds[k].kind;
        }
    }
    return UST_FACE_NURBS;
}

/* The OFFSET_SURFACE of a B-spline or swept basis (f->surface, in mm): its bilinear
 * approximation (ust_nurbs_make_offset) replaces it; the largest deviation of the grid
 * from the offset it samples is recorded in max_projection_mm (the loops' projection
 * onto it raises it further where they deviate more). Folds and singular normals are
 * refused with the reason. */
static ust_status offset_surface(walker *w, ust_face *f, const char **reason)
{
    ust_vec3 lo, hi;
    ust_real dev = 0;
    ust_nurbs_surface r;
    ust_diag d;
    ust_status st;
    ust_nurbs_ctrl_bbox(&f->surface, &lo, &hi);
    ust_diag_clear(&d);
    st = ust_nurbs_make_offset(&f->surface, (ust_real)w->offset,
                               usti_v3_len(usti_v3_sub(hi, lo)) * (ust_real)UST_STEP_OFFSET_REL,
                               UST_STEP_OFFSET_GRID, true, &r, &dev, w->out, w->scratch, &d);
    if (st == UST_ENOMEM) {
        w->fatal = st;
        if (w->diag != NULL) {
            *w->diag = d;
        }
        return st;
    }
    if (st != UST_OK) {
        memcpy(w->why, d.msg, sizeof w->why);
        *reason = w->why;
        return st;
    }
    f->surface = r;
    f->max_projection_mm = (double)dev;
    return UST_OK;
}

/* One face with placement t and unit s (mm per file unit). */
static void build_face(walker *w, uint32_t fi, uint32_t shell, const xf *t, double s)
{
    const ust_step *doc = w->doc;
    uint32_t bl = attr(doc, fi, 1), si = ref_of(doc, attr(doc, fi, 2)), k, nb, np = 0, nseg = 0;
    int same = bool_of(doc, attr(doc, fi, 3));
    uint32_t scode = code_of(doc, si);
    ust_face *f = NULL, tmpf;
    const char *why = NULL, *reason = NULL;
    uint32_t bad = 0;
    ust_arena_mark sm = ust_arena_save(w->scratch);
    uint32_t *loop_np, *loop_seg;
    bool *loop_outer;
    uint32_t nloops = 0;
    bool offset = false;
    if (w->fill) {
        if (w->nface >= w->cap_face) {
            w->nface++;
            return;
        }
        f = &w->faces[w->nface];
    } else {
        f = &tmpf;
    }
    w->nface++;
    memset(f, 0, sizeof *f);
    f->id = id_of(doc, fi);
    f->surface_id = id_of(doc, si);
    f->entity_type = 0;
    f->shell = id_of(doc, shell);
    f->status = UST_OK;
    f->trimmed_area_mm2 = -1;
    f->max_projection_mm = -1;
    f->reversed = same == 0;
    {
        /* a RECTANGULAR_TRIMMED_SURFACE(name, basis, u1, u2, v1, v2, usense, vsense): the
         * face's loops bound it anyway; its basis gives the geometry (the sense flags
         * only reverse the parametrisation) */
        /* an OFFSET_SURFACE(name, basis, distance, self_intersect): its basis's geometry
         * moved along the basis's normal (distances of nested offsets add) */
        int depth = 0;
        w->offset = 0;
        while ((scode == USTI_STEP_RECTANGULAR_TRIMMED_SURFACE ||
                scode == USTI_STEP_OFFSET_SURFACE) && depth++ < 4) {
            if (scode == USTI_STEP_OFFSET_SURFACE) {
                double dd;
                if (!real_of(doc, attr(doc, si, 2), &dd)) {
                    face_fail(f, UST_EPARSE, "offset surface distance is not a number",
                              id_of(doc, si));
                    return;
                }
                w->offset += dd * s;
                offset = true;
            }
            si = ref_of(doc, attr(doc, si, 1));
            scode = code_of(doc, si);
        }
    }
    f->kind = face_kind_of(scode);
    if (f->kind == UST_FACE_OFFSET) {
        face_fail(f, UST_EUNSUP, "offset surface nested deeper than 4", f->surface_id);
        return;
    }
    if (si == NONE) {
        face_fail(f, UST_EPARSE, "face without a surface", f->id);
        return;
    }
    if (!(s > 0)) {
        face_fail(f, UST_EUNSUP, "the length unit of the face's representation is not one "
                                 "this reader knows", f->id);
        return;
    }
    if (same < 0 || bl == NONE || doc->values[bl].kind != UST_STEP_LIST) {
        face_fail(f, UST_EPARSE, "malformed face (bounds or same_sense)", f->id);
        return;
    }
    nb = doc->values[bl].n;
    /* per bound (and one more for a cap's apex or pole), in scratch */
    loop_np = UST_NEW(w->scratch, uint32_t, nb + 2u);
    loop_seg = UST_NEW(w->scratch, uint32_t, nb + 2u);
    loop_outer = UST_NEW(w->scratch, bool, nb + 2u);
    if (loop_np == NULL || loop_seg == NULL || loop_outer == NULL) {
        w->fatal = ust_arena_oom(w->scratch, w->diag, "step");
        return;
    }
    /* Trim loops in model space. */
    for (k = 0; k < nb; k++) {
        uint32_t b = ref_of(doc, ust_step_item(doc, bl, k));
        uint32_t bc = code_of(doc, b), lp;
        int orient = bool_of(doc, attr(doc, b, 2));
        uint32_t np0 = np, ns0 = nseg;
        if ((bc != USTI_STEP_FACE_BOUND && bc != USTI_STEP_FACE_OUTER_BOUND) || orient < 0) {
            face_fail(f, UST_EPARSE, "face bound is not a FACE_BOUND with an orientation",
                      b != NONE ? id_of(doc, b) : f->id);
            ust_arena_restore(w->scratch, sm);
            return;
        }
        lp = ref_of(doc, attr(doc, b, 1));
        if (code_of(doc, lp) == USTI_STEP_VERTEX_LOOP) {
            continue;
        }
        if (!loop_points(w, lp, orient == 1, t, s, &np, &nseg, NULL, &why, &bad)) {
            if (w->fatal != UST_OK) {
                return;
            }
            face_fail(f, UST_EUNSUP, why, bad);
            ust_arena_restore(w->scratch, sm);
            return;
        }
        loop_np[nloops] = np - np0;
        loop_seg[nloops] = nseg - ns0;
        loop_outer[nloops] = bc == USTI_STEP_FACE_OUTER_BOUND;
        nloops++;
    }
    /* counting: the loops' arrays in out, the points in scratch */
    if (!w->fill) {
        w->bytes += ust_arena_cost(sizeof(ust_face_loop) * nloops) +
                    ust_arena_cost(sizeof(ust_vec2) * np) * 2 +
                    ust_arena_cost(sizeof(ust_face_segment) * nseg) + 64u * nloops;
        /* a band face's merged loop (merge_band) */
        w->bytes += ust_arena_cost(sizeof(ust_vec2) * (np + 3u)) +
                    2 * ust_arena_cost(sizeof(ust_face_segment) * (nseg + 4u)) +
                    ust_arena_cost(sizeof(ust_face_loop) * nloops);
        if (np > w->max_loop_pts) {
            w->max_loop_pts = np;
        }
        if (offset && f->kind != UST_FACE_PLANE && f->kind != UST_FACE_CYLINDER &&
            f->kind != UST_FACE_CONE && f->kind != UST_FACE_SPHERE &&
            f->kind != UST_FACE_TORUS) {
            w->bytes += ust_arena_cost(sizeof(ust_vec3) * UST_STEP_OFFSET_GRID *
                                       UST_STEP_OFFSET_GRID) +
                        2 * ust_arena_cost(sizeof(ust_real) * (UST_STEP_OFFSET_GRID + 2));
        }
        if (f->kind == UST_FACE_NURBS) {
            (void)bspline_surface(w, si, t, s, &f->surface, &why);
        } else if (f->kind == UST_FACE_TABULATED || f->kind == UST_FACE_REVOLUTION) {
            /* the swept curve (at most 2 x 8 + 1 arc points per polyline or B-spline
             * point) and its surface: 9 rows of it, with weights and knots */
            uint32_t ci = ref_of(doc, attr(doc, si, 1)), cl = attr(doc, ci, 1);
            size_t n = 64;
            if (cl != NONE && doc->values[cl].kind == UST_STEP_LIST) {
                n += doc->values[cl].n;
            }
            cl = attr(doc, ci, 2);
            if (cl != NONE && doc->values[cl].kind == UST_STEP_LIST) {
                n += doc->values[cl].n;
            }
            w->bytes += 20 * ust_arena_cost((sizeof(ust_vec3) + 2 * sizeof(ust_real)) * n);
        } else {
            /* the largest exact patch (sphere, torus): 9 x 9 rational control points */
            w->bytes += ust_arena_cost(sizeof(ust_vec3) * 81) + ust_arena_cost(sizeof(ust_real) * 81) +
                        2 * ust_arena_cost(sizeof(ust_real) * 16);
        }
        ust_arena_restore(w->scratch, sm);
        return;
    }
    {
        ust_vec3 *mp = UST_NEW(w->scratch, ust_vec3, np > 0 ? np : 1);
        ust_face_segment *segs = UST_NEW(w->out, ust_face_segment, nseg > 0 ? nseg : 1);
        ust_face_loop *loops = UST_NEW(w->out, ust_face_loop, nloops > 0 ? nloops : 1);
        ust_vec2 *uv = UST_NEW(w->out, ust_vec2, np > 0 ? np : 1);
        uint32_t np2 = 0, ns2 = 0, li = 0, outer = 0;
        if (mp == NULL || segs == NULL || loops == NULL || uv == NULL) {
            w->fatal = ust_arena_oom(mp == NULL ? w->scratch : w->out, w->diag, "step");
            return;
        }
        w->pts = mp;
        for (k = 0; k < nb; k++) {
            uint32_t b = ref_of(doc, ust_step_item(doc, bl, k));
            uint32_t lp = ref_of(doc, attr(doc, b, 1));
            if (code_of(doc, lp) == USTI_STEP_VERTEX_LOOP) {
                continue;
            }
            (void)loop_points(w, lp, bool_of(doc, attr(doc, b, 2)) == 1, t, s, &np2, &ns2, segs,
                              &why, &bad);
            if (w->fatal != UST_OK) {
                return;
            }
        }
        f->loop_count = nloops;
        f->loops = loops;
        np2 = 0;
        ns2 = 0;
        for (li = 0; li < nloops; li++) {
            loops[li].count = loop_np[li];
            loops[li].uv = uv + np2;
            loops[li].segment_count = loop_seg[li];
            loops[li].segments = segs + ns2;
            for (k = 0; k < loop_seg[li]; k++) {
                segs[ns2 + k].first -= np2;
            }
            np2 += loop_np[li];
            ns2 += loop_seg[li];
        }
        {
            ust_status st;
            ust_diag fd;
            double area = -1;
            if (f->kind == UST_FACE_NURBS) {
                st = bspline_surface(w, si, t, s, &f->surface, &reason);
                if (w->fatal != UST_OK) {
                    return;
                }
                if (st != UST_OK) {
                    face_fail(f, st, reason, f->surface_id);
                    goto done;
                }
                if (offset && (st = offset_surface(w, f, &reason)) != UST_OK) {
                    if (w->fatal != UST_OK) {
                        return;
                    }
                    face_fail(f, st, reason, f->surface_id);
                    goto done;
                }
                st = project_loops(w, f, mp, uv, np);
                if (st == UST_OK && !offset) {
                    pcurve_loops(w, f, si, mp, uv);
                }
            } else if (f->kind == UST_FACE_TABULATED || f->kind == UST_FACE_REVOLUTION) {
                st = swept_surface(w, f, si, t, s, mp, np, &reason);
                if (w->fatal != UST_OK) {
                    return;
                }
                if (st != UST_OK) {
                    face_fail(f, st, reason, f->surface_id);
                    goto done;
                }
                if (offset && (st = offset_surface(w, f, &reason)) != UST_OK) {
                    if (w->fatal != UST_OK) {
                        return;
                    }
                    face_fail(f, st, reason, f->surface_id);
                    goto done;
                }
                st = project_loops(w, f, mp, uv, np);
            } else {
                w->radius = 0;
                st = analytic_face(w, f, si, t, s, mp, &uv, &loops, &nloops, loop_outer, &reason);
            }
            if (w->fatal != UST_OK) {
                return;
            }
            if (st != UST_OK) {
                face_fail(f, st, reason, f->surface_id);
                goto done;
            }
            /* outer loop first: the FACE_OUTER_BOUND, else the largest (the shared
             * check orients them) */
            for (li = 0; li < nloops; li++) {
                if (loop_outer[li]) {
                    outer = li;
                    break;
                }
            }
            if (li == nloops) {
                double best = -1;
                for (li = 0; li < nloops; li++) {
                    double a = dabs((double)usti_face_loop_area(loops[li].uv, loops[li].count));
                    if (a > best) {
                        best = a;
                        outer = li;
                    }
                }
                if (nloops > 1) {
                    f->flags |= UST_FACE_OUTER_CHOSEN;
                }
            }
            if (outer != 0) {
                ust_face_loop tl = loops[0];
                loops[0] = loops[outer];
                loops[outer] = tl;
            }
            f->tolerance_mm = UST_STEP_CHORD_TOL;
            ust_diag_clear(&fd);
            if ((st = ust_face_loops_check(f, w->scratch, &fd)) != UST_OK) {
                face_fail(f, st, fd.msg, f->id);
                goto done;
            }
            if (f->kind == UST_FACE_PLANE || (f->kind == UST_FACE_CYLINDER && w->radius > 0)) {
                st = plane_cyl_area(f, w->radius, &area, &fd);
            } else {
                st = ust_face_area(f, 0, &area, &fd);
            }
            if (st != UST_OK) {
                face_fail(f, st, fd.msg, f->id);
                goto done;
            }
            f->trimmed_area_mm2 = area;
        }
    done:
        if (offset) {
            f->kind = UST_FACE_OFFSET;
        }
        w->pts = NULL;
        ust_arena_restore(w->scratch, sm);
    }
}

/* ---- Walking ------------------------------------------------------------------------- */

static bool xf_equal(const xf *a, const xf *b)
{
    int k;
    for (k = 0; k < 12; k++) {
        double d = a->m[k] - b->m[k];
        if (d > 1e-9 || d < -1e-9) {
            return false;
        }
    }
    return true;
}

/* Records (item, t); false if it was emitted before. */
static bool first_emit(walker *w, uint32_t item, const xf *t)
{
    uint32_t k;
    for (k = 0; k < w->nemit; k++) {
        if (w->emit[k].item == item && xf_equal(&w->emit[k].t, t)) {
            return false;
        }
    }
    if (w->nemit < w->cap_emit) { /* beyond: no longer deduplicated */
        w->emit[w->nemit].item = item;
        w->emit[w->nemit].t = *t;
        w->nemit++;
    }
    return true;
}

static void shell_faces(walker *w, uint32_t sh, const xf *t, double s)
{
    const ust_step *doc = w->doc;
    uint32_t l, k, code = code_of(doc, sh);
    if (code == USTI_STEP_ORIENTED_CLOSED_SHELL || code == USTI_STEP_ORIENTED_OPEN_SHELL) {
        sh = ref_of(doc, attr(doc, sh, 2)); /* (name, *, shell_element, orientation) */
        code = code_of(doc, sh);
    }
    if (code != USTI_STEP_CLOSED_SHELL && code != USTI_STEP_OPEN_SHELL) {
        return;
    }
    if (!first_emit(w, sh, t)) {
        return;
    }
    w->shells++;
    l = attr(doc, sh, 1);
    if (l == NONE || doc->values[l].kind != UST_STEP_LIST) {
        return;
    }
    for (k = 0; k < doc->values[l].n && w->fatal == UST_OK; k++) {
        uint32_t fi = ref_of(doc, ust_step_item(doc, l, k));
        uint32_t fc = code_of(doc, fi);
        if (fc == USTI_STEP_ADVANCED_FACE || fc == USTI_STEP_FACE_SURFACE) {
            build_face(w, fi, sh, t, s);
        }
    }
}

static void item_faces(walker *w, uint32_t it, const xf *t, double s, int depth);

static void rep_faces(walker *w, uint32_t rep, const xf *t, int depth)
{
    const ust_step *doc = w->doc;
    uint32_t l, k;
    double s;
    /* a hostile MAPPED_ITEM may map "$" or a number instead of a representation */
    if (rep == NONE || depth > UST_STEP_PLACE_DEPTH_MAX || w->fatal != UST_OK) {
        return;
    }
    l = attr(doc, rep, 1);
    s = rep_mm(doc, rep);
    if (w->stamp[rep] == w->cur_stamp) {
        return;
    }
    w->stamp[rep] = w->cur_stamp;
    if (l != NONE && doc->values[l].kind == UST_STEP_LIST) {
        for (k = 0; k < doc->values[l].n; k++) {
            item_faces(w, ref_of(doc, ust_step_item(doc, l, k)), t, s, depth);
        }
    }
    for (k = 0; k < w->nrel; k++) {
        const relation *r = &w->rel[k];
        if (r->trans == NONE) {
            if (r->rep1 == rep) {
                rep_faces(w, r->rep2, t, depth);
            } else if (r->rep2 == rep) {
                rep_faces(w, r->rep1, t, depth);
            }
        } else if (r->rep2 == rep) {
            /* ITEM_DEFINED_TRANSFORMATION(name, desc, item_1, item_2): the component's
             * frame item_1 goes onto item_2 of the parent */
            xf a, b, x, ia;
            uint32_t saved = w->cur_stamp;
            if (placement(doc, ref_of(doc, attr(doc, r->trans, 2)), s, &a) &&
                placement(doc, ref_of(doc, attr(doc, r->trans, 3)), s, &b)) {
                ia = xf_inv_rigid(&a);
                x = xf_mul(&b, &ia);
                x = xf_mul(t, &x);
                w->placed++;
                w->cur_stamp = ++w->next_stamp; /* a new placement: seen again */
                rep_faces(w, r->rep1, &x, depth + 1);
                w->cur_stamp = saved;
            }
        }
    }
}

static void item_faces(walker *w, uint32_t it, const xf *t, double s, int depth)
{
    const ust_step *doc = w->doc;
    uint32_t code = code_of(doc, it), l, k;
    switch (code) {
    case USTI_STEP_MANIFOLD_SOLID_BREP:
    case USTI_STEP_BREP_WITH_VOIDS:
        k = w->shells;
        shell_faces(w, ref_of(doc, attr(doc, it, 1)), t, s);
        if (w->shells > k) { /* not seen before at this placement */
            w->solids++;
        }
        if (code == USTI_STEP_BREP_WITH_VOIDS) {
            l = attr(doc, it, 2);
            if (l != NONE && doc->values[l].kind == UST_STEP_LIST) {
                for (k = 0; k < doc->values[l].n; k++) {
                    shell_faces(w, ref_of(doc, ust_step_item(doc, l, k)), t, s);
                }
            }
        }
        break;
    case USTI_STEP_SHELL_BASED_SURFACE_MODEL:
        l = attr(doc, it, 1);
        if (l != NONE && doc->values[l].kind == UST_STEP_LIST) {
            for (k = 0; k < doc->values[l].n; k++) {
                shell_faces(w, ref_of(doc, ust_step_item(doc, l, k)), t, s);
            }
        }
        break;
    case USTI_STEP_CLOSED_SHELL:
    case USTI_STEP_OPEN_SHELL:
        shell_faces(w, it, t, s);
        break;
    case USTI_STEP_MAPPED_ITEM: {
        /* MAPPED_ITEM(name, mapping_source REPRESENTATION_MAP(origin, rep), target) */
        uint32_t map = ref_of(doc, attr(doc, it, 1));
        uint32_t rep = ref_of(doc, attr(doc, map, 1));
        xf a, b, x, ia;
        if (code_of(doc, map) == USTI_STEP_REPRESENTATION_MAP && is_rep(doc, rep) &&
            placement(doc, ref_of(doc, attr(doc, map, 0)), s, &a) &&
            placement(doc, ref_of(doc, attr(doc, it, 2)), s, &b)) {
            uint32_t saved = w->cur_stamp;
            ia = xf_inv_rigid(&a);
            x = xf_mul(&b, &ia);
            x = xf_mul(t, &x);
            w->placed++;
            w->cur_stamp = ++w->next_stamp;
            rep_faces(w, rep, &x, depth + 1);
            w->cur_stamp = saved;
        }
        break;
    }
    default:
        break;
    }
}

/* The representation of SHAPE_DEFINITION_REPRESENTATION i when it defines the shape of a
 * product (its definition a PRODUCT_DEFINITION_SHAPE, not the PROPERTY_DEFINITION of a
 * shape aspect), else NONE. */
static uint32_t product_shape_rep(const ust_step *doc, uint32_t i)
{
    if (code_of(doc, i) != USTI_STEP_SHAPE_DEFINITION_REPRESENTATION ||
        code_of(doc, ref_of(doc, attr(doc, i, 0))) != USTI_STEP_PRODUCT_DEFINITION_SHAPE) {
        return NONE;
    }
    return ref_of(doc, attr(doc, i, 1));
}

static ust_status walk(walker *w)
{
    const ust_step *doc = w->doc;
    uint32_t i, n = doc->instance_count, k;
    bool *child;
    xf id;
    ust_arena_mark m = ust_arena_save(w->scratch);
    xf_identity(&id);
    w->nrel = 0;
    for (i = 0; i < n; i++) {
        if (has_part(doc, i, USTI_STEP_SHAPE_REPRESENTATION_RELATIONSHIP) ||
            has_part(doc, i, USTI_STEP_REPRESENTATION_RELATIONSHIP)) {
            w->nrel++;
        }
    }
    w->rel = UST_NEW(w->scratch, relation, w->nrel > 0 ? w->nrel : 1);
    w->stamp = UST_NEW(w->scratch, uint32_t, n > 0 ? n : 1);
    child = UST_NEW(w->scratch, bool, n > 0 ? n : 1);
    w->root = UST_NEW(w->scratch, bool, n > 0 ? n : 1);
    w->cap_emit = 16;
    for (i = 0; i < n; i++) {
        uint32_t c = code_of(doc, i);
        if (c == USTI_STEP_CLOSED_SHELL || c == USTI_STEP_OPEN_SHELL) {
            w->cap_emit += 4;
        }
    }
    w->emit = UST_NEW(w->scratch, emitted, w->cap_emit);
    if (w->rel == NULL || w->stamp == NULL || child == NULL || w->emit == NULL ||
        w->root == NULL) {
        return ust_arena_oom(w->scratch, w->diag, "step");
    }
    memset(w->stamp, 0, sizeof *w->stamp * n);
    memset(child, 0, sizeof *child * n);
    w->nrel = 0;
    w->nemit = 0;
    for (i = 0; i < n; i++) {
        if (has_part(doc, i, USTI_STEP_SHAPE_REPRESENTATION_RELATIONSHIP) ||
            has_part(doc, i, USTI_STEP_REPRESENTATION_RELATIONSHIP)) {
            uint32_t p = params_of(doc, i, USTI_STEP_REPRESENTATION_RELATIONSHIP);
            relation *r = &w->rel[w->nrel];
            if (p == NONE || !doc->instances[i].complex) {
                p = doc->instances[i].value;
            }
            r->rep1 = ref_of(doc, ust_step_item(doc, p, 2));
            r->rep2 = ref_of(doc, ust_step_item(doc, p, 3));
            r->trans = NONE;
            if (has_part(doc, i, USTI_STEP_REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION)) {
                uint32_t tp = params_of(doc, i,
                                        USTI_STEP_REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION);
                uint32_t tr = ref_of(doc, ust_step_item(doc, tp, 0));
                if (code_of(doc, tr) == USTI_STEP_ITEM_DEFINED_TRANSFORMATION) {
                    r->trans = tr;
                }
            }
            if (r->rep1 == NONE || r->rep2 == NONE) {
                continue;
            }
            if (r->trans != NONE) {
                child[r->rep1] = true;
            }
            w->nrel++;
        }
        if (code_of(doc, i) == USTI_STEP_REPRESENTATION_MAP) {
            uint32_t r = ref_of(doc, attr(doc, i, 1));
            if (r != NONE) {
                child[r] = true;
            }
        }
    }
    /* a representation linked without transformation to a component is one too */
    for (k = 0; k < 4; k++) {
        for (i = 0; i < w->nrel; i++) {
            if (w->rel[i].trans == NONE && (child[w->rel[i].rep1] || child[w->rel[i].rep2])) {
                child[w->rel[i].rep1] = child[w->rel[i].rep2] = true;
            }
        }
    }
    /* Roots: the representations of product shapes (SHAPE_DEFINITION_REPRESENTATION),
     * not those of properties such as the validation properties' copies of a solid; a
     * file without product shapes: every representation that is no component. */
    {
        bool any_sdr = false;
        for (i = 0; i < n; i++) {
            if (product_shape_rep(doc, i) != NONE) {
                uint32_t r = product_shape_rep(doc, i);
                if (is_rep(doc, r) && !child[r]) {
                    any_sdr = true;
                    break;
                }
            }
        }
        if (any_sdr) {
            bool *root = w->root;
            memset(root, 0, sizeof *root * n);
            for (i = 0; i < n; i++) {
                if (product_shape_rep(doc, i) != NONE) {
                    root[product_shape_rep(doc, i)] = true;
                }
            }
            for (i = 0; i < n; i++) {
                if (!root[i]) {
                    child[i] = true;
                }
            }
        }
    }
    w->next_stamp = 1;
    for (i = 0; i < n && w->fatal == UST_OK; i++) {
        if (is_rep(doc, i) && !child[i]) {
            w->cur_stamp = ++w->next_stamp;
            rep_faces(w, i, &id, 0);
        }
    }
    /* Faces in no representation: every solid and surface model, unplaced. */
    if (w->nface == 0 && w->fatal == UST_OK) {
        for (i = 0; i < n; i++) {
            uint32_t c = code_of(doc, i);
            if (c == USTI_STEP_MANIFOLD_SOLID_BREP || c == USTI_STEP_BREP_WITH_VOIDS ||
                c == USTI_STEP_SHELL_BASED_SURFACE_MODEL) {
                item_faces(w, i, &id, 1.0, 0);
            }
        }
    }
    ust_arena_restore(w->scratch, m);
    return w->fatal;
}

/* ---- Public ------------------------------------------------------------------------- */

size_t ust_step_faces_scratch_size(const ust_step *doc)
{
    size_t n = doc->instance_count + 1u, off = 0;
    uint32_t i;
    for (i = 0; i < doc->instance_count && off == 0; i++) {
        if (doc->instances[i].code == USTI_STEP_OFFSET_SURFACE) {
            /* an offset's grid and its normals (ust_nurbs_make_offset) */
            off = 2 * ust_arena_cost(sizeof(ust_vec3) * UST_STEP_OFFSET_GRID *
                                     UST_STEP_OFFSET_GRID);
        }
    }
    return off + ust_arena_cost(sizeof(relation) * n) + ust_arena_cost(sizeof(uint32_t) * n) +
           2 * ust_arena_cost(n) + ust_arena_cost(sizeof(emitted) * (4 * n + 16)) / 4 +
           ust_arena_cost(sizeof(double) * 3 * (UST_STEP_EDGE_POINTS_MAX + 1)) +
           /* a B-spline edge's curve while it is sampled */
           ust_arena_cost(sizeof(ust_vec3) * BCURVE_MAX) +
           2 * ust_arena_cost(sizeof(ust_real) * (BCURVE_MAX + UST_BSPLINE_DEG_MAX + 2)) +
           ust_arena_cost(sizeof(ust_vec3) * (n * UST_STEP_EDGE_POINTS_MAX / 4 + 16)) + 4096u;
}

static void model_info(const ust_step *doc, ust_step_model *m, const char **prod,
                       uint32_t nprod_cap)
{
    uint32_t i;
    m->product_count = 0;
    m->mm_per_unit = 0;
    for (i = 0; i < doc->instance_count; i++) {
        if (code_of(doc, i) == USTI_STEP_PRODUCT) {
            if (prod != NULL && m->product_count < nprod_cap) {
                uint32_t v = attr(doc, i, 1);
                const char *s = ust_step_string(doc, v);
                if (s[0] == '\0') {
                    s = ust_step_string(doc, attr(doc, i, 0));
                }
                prod[m->product_count] = s;
            }
            m->product_count++;
        }
        if (m->mm_per_unit == 0 && has_part(doc, i, USTI_STEP_GLOBAL_UNIT_ASSIGNED_CONTEXT)) {
            m->mm_per_unit = context_mm(doc, i);
        }
    }
    if (m->mm_per_unit < 0) {
        m->units = "UNKNOWN";
        return;
    }
    if (m->mm_per_unit == 0) {
        m->mm_per_unit = 1;
    }
    m->units = unit_name_of(m->mm_per_unit);
}

size_t ust_step_faces_size(const ust_step *doc, ust_arena *scratch)
{
    walker w;
    ust_step_model m;
    ust_arena_mark sm;
    if (doc == NULL || scratch == NULL) {
        return 0;
    }
    sm = ust_arena_save(scratch);
    memset(&w, 0, sizeof w);
    memset(&m, 0, sizeof m);
    model_info(doc, &m, NULL, 0);
    w.doc = doc;
    w.out = NULL;
    w.scratch = scratch;
    if (walk(&w) != UST_OK) {
        ust_arena_restore(scratch, sm);
        return 0;
    }
    ust_arena_restore(scratch, sm);
    return w.bytes + ust_arena_cost(sizeof(ust_face) * (w.nface + 1u)) +
           ust_arena_cost(sizeof(const char *) * (m.product_count + 1u));
}

ust_status ust_step_faces(const ust_step *doc, ust_step_model *model, ust_arena *out,
                          ust_arena *scratch, ust_diag *diag)
{
    walker w;
    ust_step_model m;
    ust_arena_mark om, sm;
    ust_status st;
    const char **prod;
    uint32_t k;
    if (doc == NULL || model == NULL || out == NULL || scratch == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "step: NULL argument");
    }
    om = ust_arena_save(out);
    sm = ust_arena_save(scratch);
    memset(&m, 0, sizeof m);
    model_info(doc, &m, NULL, 0);
    prod = UST_NEW(out, const char *, m.product_count + 1u);
    if (prod == NULL) {
        return ust_arena_oom(out, diag, "step");
    }
    model_info(doc, &m, prod, m.product_count);
    m.products = prod;
    /* count */
    memset(&w, 0, sizeof w);
    w.doc = doc;
    w.out = out;
    w.scratch = scratch;
    w.diag = diag;
    st = walk(&w);
    if (st != UST_OK) {
        ust_arena_restore(out, om);
        ust_arena_restore(scratch, sm);
        return st;
    }
    /* fill */
    k = w.nface;
    memset(&w, 0, sizeof w);
    w.doc = doc;
    w.out = out;
    w.scratch = scratch;
    w.diag = diag;
    w.fill = true;
    w.cap_face = k;
    w.faces = UST_NEW(out, ust_face, k > 0 ? k : 1);
    if (w.faces == NULL) {
        ust_arena_restore(out, om);
        return ust_arena_oom(out, diag, "step");
    }
    st = walk(&w);
    ust_arena_restore(scratch, sm);
    if (st != UST_OK) {
        ust_arena_restore(out, om);
        return st;
    }
    m.faces = w.faces;
    m.face_count = w.nface < k ? w.nface : k;
    for (k = 0; k < m.face_count; k++) {
        if (m.faces[k].status == UST_OK) {
            m.usable++;
        }
    }
    m.solid_count = w.solids;
    m.shell_count = w.shells;
    m.placed_count = w.placed;
    m.pcurve_edges = w.pcurve_edges;
    m.pcurve_max_dev_mm = w.pcurve_edges > 0 ? w.pcurve_dev : -1;
    *model = m;
    return UST_OK;
}
