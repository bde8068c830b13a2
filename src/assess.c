/* The assessment of a part: verdict, zone totals, reliability flags and warning codes.
 * SPDX-License-Identifier: MIT
 */
/* Why the policy is here: these few rules (which direction the verdict is along, what
 * counts as stampable, when a figure is unreliable) were the command-line tool's, so a
 * controller running the core could not reach the verdict the workstation printed. They
 * are kept as figures and codes; the words belong to whoever shows them.
 *
 * Complexity: O(1), plus one pass over the Gaussian map for the practical-draft count
 * (triangles with a positive draft below the policy's minimum along the verdict
 * direction), which the visibility result does not hold for two-sided directions.
 */
#include "ust_internal.h"
#include "ust_assess.h"

#define RAD2DEG (UST_R(180.0) / UST_PI)

void ust_assess_policy_default(ust_assess_policy *p)
{
    p->p99_max = UST_ASSESS_P99_MAX;
    p->grid_miss_max = UST_ASSESS_GRID_MISS_MAX;
    p->min_draft_deg = UST_ASSESS_MIN_DRAFT_DEG;
    p->draft_tol_deg = UST_VIS_DRAFT_TOL_DEG;
}

const char *ust_assess_code_name(ust_assess_code c)
{
    static const char *const names[UST_AW_COUNT] = {
        "fallback",  "flipped", "nonfinite",      "invalid",    "area_p99",  "unconverged",
        "grid_miss",
        "trimmed",   "undercut", "edge_on",       "undercut_along", "zero_draft",
        "practical_draft"};
    return (unsigned)c < UST_AW_COUNT ? names[c] : "?";
}

const char *ust_assess_form_name(ust_assess_form f)
{
    static const char *const names[3] = {"ok", "risk", "split"};
    return (unsigned)f < 3 ? names[f] : "?";
}

/* Appends a warning (the list has room for every code once). */
static ust_assess_warning *add(ust_assessment *a, ust_assess_code c)
{
    ust_assess_warning *w;
    if (a->warning_count >= UST_ASSESS_MAX_WARNINGS) {
        return NULL;
    }
    w = &a->warnings[a->warning_count++];
    memset(w, 0, sizeof *w);
    w->code = c;
    return w;
}

static void warn_count(ust_assessment *a, ust_assess_code c, size_t n)
{
    ust_assess_warning *w = add(a, c);
    if (w != NULL) {
        w->count = n;
    }
}

static void warn_values(ust_assessment *a, ust_assess_code c, size_t n, ust_real v0,
                        ust_real v1, ust_real v2)
{
    ust_assess_warning *w = add(a, c);
    if (w != NULL) {
        w->count = n;
        w->value[0] = v0;
        w->value[1] = v1;
        w->value[2] = v2;
    }
}

static bool policy_ok(const ust_assess_policy *p)
{
    return p->p99_max >= 0 && p->p99_max <= UST_R(1.0) && p->grid_miss_max >= 0 &&
           p->grid_miss_max <= UST_R(1.0) && p->min_draft_deg >= 0 &&
           p->min_draft_deg <= UST_R(90.0) && p->draft_tol_deg >= 0 &&
           p->draft_tol_deg <= UST_R(1.0);
}

/* The blank's checks: method, flipped and invalid triangles, area error, grid area, from
 * the figures either blank (grid or mesh) has. */
static void assess_blank(const ust_assess_input *in, const ust_assess_policy *p,
                         ust_assessment *a)
{
    const ust_strain_stats *s = in->field != NULL ? &in->field->stats : NULL;
    bool fallback;
    size_t flipped;
    ust_real p99, area_3d, miss = 0;
    if (in->blank != NULL) {
        fallback = in->blank->fallback;
        flipped = in->blank->flipped_triangles;
        p99 = in->blank->tri_err_p99;
        area_3d = in->blank->area_3d;
    } else {
        fallback = false;
        flipped = in->mesh_blank->flipped_triangles;
        p99 = in->mesh_blank->tri_err_p99;
        area_3d = in->mesh_blank->area_3d;
    }
    if (fallback) {
        warn_count(a, UST_AW_FALLBACK, 0);
    } else {
        a->flags |= UST_ASSESS_METHOD_OK;
    }
    if (flipped > 0) {
        warn_count(a, UST_AW_FLIPPED, flipped);
    } else {
        a->flags |= UST_ASSESS_NO_FLIPPED;
    }
    if (s != NULL) {
        size_t invalid = s->nonfinite_count + s->zero_blank_count + s->flipped_count;
        if (s->nonfinite_count > 0) {
            warn_count(a, UST_AW_NONFINITE, s->nonfinite_count);
        }
        if (flipped == 0 && invalid > s->nonfinite_count) {
            warn_count(a, UST_AW_INVALID, invalid - s->nonfinite_count);
        }
    }
    if (p99 > p->p99_max) {
        warn_values(a, UST_AW_AREA_P99, 0, p99, p->p99_max, 0);
    } else {
        a->flags |= UST_ASSESS_AREA_OK;
    }
    if (in->mesh_blank != NULL && !in->mesh_blank->converged) {
        warn_values(a, UST_AW_UNCONVERGED, in->mesh_blank->iterations, p99, 0, 0);
    }
    if (in->true_area > 0) {
        miss = (in->true_area - area_3d) / in->true_area;
    }
    if (usti_fabs(miss) > p->grid_miss_max) {
        warn_values(a, UST_AW_GRID_MISS, 0, miss, p->grid_miss_max, 0);
    } else {
        a->flags |= UST_ASSESS_GRID_OK;
    }
    a->reliable = !fallback && flipped == 0 &&
                  (in->mesh_blank == NULL || in->mesh_blank->converged);
}

/* Triangles of side `side` along unit u with a draft above tol but below min_deg: their
 * count and area, and the smallest positive draft (degrees; 90 when none). */
static size_t practical_pass(const ust_gmap *gm, ust_vec3 u, ust_vis_side side, ust_real tol,
                             ust_real min_deg, ust_real *area, ust_real *smallest)
{
    ust_real st = usti_sin(tol / RAD2DEG), sm = usti_sin(min_deg / RAD2DEG);
    ust_real sg = side == UST_VIS_SIDE_OPPOSITE ? UST_R(-1.0) : UST_R(1.0);
    ust_real least = UST_R(2.0), c;
    size_t i, n = 0;
    *area = 0;
    for (i = 0; i < gm->count; i++) {
        ust_real d = sg * usti_v3_dot(gm->n[i], u);
        if (d > st) {
            if (d < least) {
                least = d;
            }
            if (d < sm) {
                n++;
                *area += gm->area != NULL ? gm->area[i] : UST_R(0.0);
            }
        }
    }
    if (least > UST_R(1.0)) {
        *smallest = UST_R(90.0);
        return n;
    }
    c = UST_R(1.0) - least * least;
    *smallest = usti_atan2(least, usti_sqrt(c > 0 ? c : UST_R(0.0))) * RAD2DEG;
    return n;
}

/* The stamping verdict and its warnings. */
static void assess_stamp(const ust_assess_input *in, const ust_assess_policy *p,
                         ust_assessment *a)
{
    const ust_vis_result *v = in->vis;
    const ust_vis_sided *sel;
    a->has_stamp = true;
    a->draft_tol_deg = v->draft_tol_deg;
    a->punch_side = v->punch_side;
    /* Asked for a direction: the verdict is along it. Otherwise the feasible one, if any. */
    sel = (in->direction_given || !v->has_feasible) ? &v->along : &v->feasible;
    a->along_given = in->direction_given;
    a->stamp = sel->cls;
    a->stampable = sel->cls == UST_VIS_STAMPABLE;
    a->weakly_stampable = sel->cls == UST_VIS_WEAKLY;
    a->direction = sel->direction;
    a->side = sel->side;
    a->min_draft_deg = sel->min_draft_deg;
    a->zero_draft_count = sel->zero_count;
    a->zero_draft_area = sel->zero_area;
    a->zero_draft_fraction = sel->zero_fraction;
    a->undercut_count = sel->undercut_count;
    a->undercut_area = sel->undercut_area;
    a->has_best = v->has_feasible;
    a->best_cls = v->cls;
    if (v->has_feasible) {
        a->best_direction = v->feasible.direction;
        a->best_min_draft_deg = v->feasible.min_draft_deg;
    }
    if (sel->cls == UST_VIS_NOT) {
        ust_assess_code c = sel->undercut_count == 0 ? UST_AW_EDGE_ON
                            : v->cls == UST_VIS_NOT  ? UST_AW_UNDERCUT
                                                     : UST_AW_UNDERCUT_ALONG;
        ust_assess_warning *w;
        if (v->cls == UST_VIS_NOT && c == UST_AW_EDGE_ON) {
            /* Edge-on along the direction and nothing stamps anywhere: say both. */
            warn_values(a, UST_AW_UNDERCUT, sel->undercut_count, sel->undercut_area,
                        sel->min_draft_deg, 0);
        }
        w = add(a, c);
        if (w != NULL) {
            w->count = c == UST_AW_EDGE_ON ? sel->zero_count : sel->undercut_count;
            w->value[0] = c == UST_AW_EDGE_ON ? sel->zero_area : sel->undercut_area;
            w->value[1] = sel->min_draft_deg;
            w->value[2] = (ust_real)v->cls;
            w->direction = v->has_feasible ? v->feasible.direction : sel->direction;
        }
        return;
    }
    if (sel->cls == UST_VIS_WEAKLY) {
        warn_values(a, UST_AW_ZERO_DRAFT, sel->zero_count, sel->zero_fraction, sel->zero_area,
                    0);
    }
    if (in->gmap != NULL && in->gmap->count > 0 && p->min_draft_deg > v->draft_tol_deg) {
        ust_real area = 0, smallest = 0;
        size_t n = practical_pass(in->gmap, sel->direction, sel->side, v->draft_tol_deg,
                                  p->min_draft_deg, &area, &smallest);
        if (n > 0) {
            warn_values(a, UST_AW_PRACTICAL_DRAFT, n, area, p->min_draft_deg, smallest);
        }
    }
}

ust_assess_form ust_assess_formability(const ust_strain_verdict *v)
{
    UST_ASSERT(v != NULL);
    return v->count[UST_ZONE_SPLIT] > 0  ? UST_FORM_SPLIT
           : v->count[UST_ZONE_RISK] > 0 ? UST_FORM_RISK
                                         : UST_FORM_OK;
}

/* The forming verdict and the zone totals. */
static void assess_form(const ust_assess_input *in, ust_assessment *a)
{
    const ust_strain_verdict *v = in->verdict;
    int z;
    a->has_form = true;
    a->form = ust_assess_formability(v);
    a->worst_ratio = v->worst_ratio;
    for (z = 0; z < UST_ZONE_COUNT; z++) {
        a->zone_count[z] = v->count[z];
        a->zone_fraction[z] = v->area_fraction[z];
    }
    a->noise_band = v->band;
    a->thinning_beyond = v->thinning_beyond_max.tri != SIZE_MAX;
    a->thinning_beyond_max = a->thinning_beyond ? v->thinning_beyond_max.value : UST_R(0.0);
}

ust_status ust_assess(const ust_assess_input *in, const ust_assess_policy *p,
                      ust_assessment *a, ust_diag *diag)
{
    ust_assess_policy def;
    ust_assessment r;
    if (in == NULL || a == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "assess: NULL argument");
    }
    if (p == NULL) {
        ust_assess_policy_default(&def);
        p = &def;
    }
    if (!policy_ok(p)) {
        return ust_diag_set(diag, UST_EINVAL, "assess: a policy value is out of range");
    }
    if ((in->field == NULL) != (in->verdict == NULL) ||
        (in->vis != NULL && in->gmap == NULL)) {
        return ust_diag_set(diag, UST_EINVAL, "assess: the strain field needs its verdict and "
                                              "the visibility result its Gaussian map");
    }
    memset(&r, 0, sizeof r);
    r.noise_band = UST_R(-1.0);
    r.punch_side = UST_VIS_SIDE_NORMALS;
    r.stamp = UST_VIS_NOT;
    if (in->blank != NULL || in->mesh_blank != NULL) {
        assess_blank(in, p, &r);
    }
    if (in->trimmed) {
        warn_count(&r, UST_AW_TRIMMED, in->trimmed_de);
    }
    if (in->vis != NULL) {
        assess_stamp(in, p, &r);
    }
    if (in->verdict != NULL) {
        assess_form(in, &r);
    }
    *a = r;
    return UST_OK;
}
