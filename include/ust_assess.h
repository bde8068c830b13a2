/* The assessment of a part: the verdict, zone totals, reliability and warnings.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_ASSESS_H
#define UST_ASSESS_H

/* What this module is for.
 *
 * The stages of the library each answer one question: the blank (ust_develop.h), the
 * strains and zones (ust_strain.h), the punch direction (ust_visibility.h). A press shop
 * wants one verdict from them: can the part be stamped in one stroke and along which
 * direction, will it split, which figures are reliable and what needs care. That policy
 * (the thresholds below, "stampable", "reliable") lives here, in the core, so that a
 * press-side controller running the core reaches the verdict the workstation prints.
 * The result holds codes and figures, no prose: the command-line tool and the report
 * put them into words (port/host/cli/cli_assess.c).
 */

#include "ust_base.h"
#include "ust_develop.h"
#include "ust_strain.h"
#include "ust_visibility.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Policy ------------------------------------------------------------------------ */

/* @@ UST_ASSESS_P99_MAX: the 99th percentile of the blank's per-triangle area error
 * |A2/A3 - 1| above which the strains are only locally approximate (1 %). */
#define UST_ASSESS_P99_MAX UST_R(0.01)
/* @@ UST_ASSESS_GRID_MISS_MAX: the share of the true surface area the tessellated grid
 * may miss (or add) before a finer grid is advised (0.5 %). */
#define UST_ASSESS_GRID_MISS_MAX UST_R(0.005)
/* @@ UST_ASSESS_MIN_DRAFT_DEG: the draft below which a die needs care in practice
 * (0.5 degrees): a positive draft below it earns the practical-draft warning. */
#define UST_ASSESS_MIN_DRAFT_DEG UST_R(0.5)

/* The thresholds of the verdict; ust_assess_policy_default sets the values above and
 * the draft tolerance UST_VIS_DRAFT_TOL_DEG (the one the visibility result was made
 * with is what counts for its classes; this one is only reported). */
typedef struct ust_assess_policy {
    ust_real p99_max;
    ust_real grid_miss_max;
    ust_real min_draft_deg;
    ust_real draft_tol_deg;
} ust_assess_policy;

UST_API void ust_assess_policy_default(ust_assess_policy *p);

/* ---- Input ------------------------------------------------------------------------- */

/* What the stages produced. Any of the three groups may be absent (NULL): the verdict
 * then says nothing of it (a controller may run visibility alone). A whole part (a mesh)
 * gives mesh_blank instead of blank, its field from ust_strain_compute_mesh and its map
 * from ust_vis_gmap_mesh; everything else is the same. true_area is then the sum of the
 * faces' true areas (0 if unknown). */
typedef struct ust_assess_input {
    const ust_vis_result *vis;       /* the visibility result (ust_vis_analyse) */
    const ust_gmap *gmap;            /* its Gaussian map (for the practical-draft count) */
    bool direction_given;            /* the punch direction was asked for: the verdict is
                                        along it, the best direction only beside it */
    const ust_blank *blank;          /* the developed blank of a grid, or NULL */
    const ust_mesh_blank *mesh_blank; /* the developed blank of a mesh (ust_develop_mesh),
                                        used when `blank` is NULL: the same checks, with
                                        no method fallback (the mesh method has none) */
    ust_real true_area;              /* the surface's true area (mm^2), 0 if unknown */
    bool trimmed;                    /* a trimmed surface was assessed untrimmed */
    uint32_t trimmed_de;             /* its DE number */
    const ust_strain_field *field;   /* the strains (with `verdict`) */
    const ust_strain_verdict *verdict;
} ust_assess_input;

/* ---- Result ------------------------------------------------------------------------ */

/* The warning codes, in the order they are listed. Figures: count, value[0..2]. */
typedef enum ust_assess_code {
    UST_AW_FALLBACK = 0,  /* the thesis method failed; the robust one developed the blank */
    UST_AW_FLIPPED,       /* count blank triangles turned over or empty (development) */
    UST_AW_NONFINITE,     /* count triangles with non-finite coordinates */
    UST_AW_INVALID,       /* count blank triangles the strains found turned over or empty
                             (when the development reported none) */
    UST_AW_AREA_P99,      /* value[0] the 99th percentile area error, value[1] the limit */
    UST_AW_UNCONVERGED,   /* the mesh development stopped before its minimum (count:
                             its Newton iterations; value[0] its p99 area error): its
                             shear is above the minimum's, so the strains are likely
                             too high */
    UST_AW_GRID_MISS,     /* value[0] (true - grid) / true area, value[1] the limit */
    UST_AW_TRIMMED,       /* count = the DE of the trimmed surface */
    UST_AW_UNDERCUT,      /* no direction stamps the part: count triangles, value[0] mm^2
                             undercut along the verdict direction, value[1] its smallest
                             draft (degrees) */
    UST_AW_EDGE_ON,       /* along the verdict direction every triangle is edge-on (zero
                             draft): the punch meets nothing; count triangles */
    UST_AW_UNDERCUT_ALONG, /* the requested direction leaves count triangles (value[0]
                              mm^2) undercut, value[1] its smallest draft; `direction` the
                              best direction, which does stamp (class in value[2]) */
    UST_AW_ZERO_DRAFT,    /* weakly stampable: count triangles of zero draft (vertical
                             walls), value[0] their share of the area, value[1] mm^2: a
                             draw die is needed */
    UST_AW_PRACTICAL_DRAFT, /* count triangles (value[0] mm^2) with a positive draft below
                               value[1] degrees (the policy's minimum); value[2] the
                               smallest positive draft */
    UST_AW_COUNT
} ust_assess_code;

/* "fallback", "flipped", ..., "practical_draft" (and "?" out of range): names for JSON. */
UST_API const char *ust_assess_code_name(ust_assess_code c);

typedef struct ust_assess_warning {
    ust_assess_code code;
    size_t count;
    ust_real value[3];
    ust_vec3 direction;
} ust_assess_warning;

/* The forming verdict: split if any triangle is above the forming limit curve, risk if
 * any is within the margin, else ok. */
typedef enum ust_assess_form {
    UST_FORM_OK = 0,
    UST_FORM_RISK = 1,
    UST_FORM_SPLIT = 2
} ust_assess_form;

/* "ok", "risk", "split" (and "?"). */
UST_API const char *ust_assess_form_name(ust_assess_form f);

/* The forming verdict of strain verdict *v (split, risk or ok, as above). O(1). */
UST_API ust_assess_form ust_assess_formability(const ust_strain_verdict *v);

/* Reliability flags (ust_assessment.flags): set when the check holds. */
#define UST_ASSESS_METHOD_OK 0x01u /* no fallback of the development method */
#define UST_ASSESS_NO_FLIPPED 0x02u /* no blank triangle turned over */
#define UST_ASSESS_AREA_OK 0x04u   /* area error p99 within the policy */
#define UST_ASSESS_GRID_OK 0x08u   /* grid area within the policy of the true area */

#define UST_ASSESS_MAX_WARNINGS 16

/* The verdict.
 * Stamping (has_stamp): `stamp` is the class of the verdict direction `direction` for
 * side `side` of the sheet: with direction_given the requested direction, from the side
 * the punch meets along it; otherwise the feasible direction the visibility search found
 * (for the normals' side; -direction from the other side), or the given default when
 * none stamps. stampable / weakly_stampable restate `stamp`. The figures along it: the
 * smallest draft, the zero-draft triangles, their area and share, the undercut ones.
 * `punch_side` is the side the punch meets along the requested (or default) direction.
 * Beside it the best direction: has_best, best_direction (normals' side), best_cls and
 * its smallest draft.
 * Forming (has_form): the forming verdict, the worst triangle's ratio to the limit, the
 * zone totals (count and area share per ust_zone), the noise band (negative: none) and
 * the largest thinning beyond it (thinning_beyond: false when the blank predicts shear
 * only).
 * Reliability: `reliable` (no method fallback, no flipped triangle, and a mesh development
 * that converged) and `flags`.
 * Warnings: warnings[0..warning_count-1] in ust_assess_code order. */
typedef struct ust_assessment {
    bool has_stamp;
    ust_vis_class stamp;
    bool stampable, weakly_stampable;
    bool along_given;
    ust_vec3 direction;
    ust_vis_side side;
    ust_vis_side punch_side;
    ust_real min_draft_deg;
    size_t zero_draft_count, undercut_count;
    ust_real zero_draft_area, zero_draft_fraction, undercut_area;
    ust_real draft_tol_deg;
    bool has_best;
    ust_vec3 best_direction;
    ust_vis_class best_cls;
    ust_real best_min_draft_deg;

    bool has_form;
    ust_assess_form form;
    ust_real worst_ratio;
    size_t zone_count[UST_ZONE_COUNT];
    ust_real zone_fraction[UST_ZONE_COUNT];
    ust_real noise_band;
    bool thinning_beyond;
    ust_real thinning_beyond_max;

    bool reliable;
    unsigned flags;

    ust_assess_warning warnings[UST_ASSESS_MAX_WARNINGS];
    unsigned warning_count;
} ust_assessment;

/* Assesses the stages' results `in` under policy `p` (NULL: the defaults) into *a.
 *
 * Returns UST_OK; UST_EINVAL if in or a is NULL, a group is half given (field without
 * verdict, vis without gmap), or the policy's values are out of range (p99_max and
 * grid_miss_max in [0, 1], min_draft_deg in [0, 90], draft_tol_deg in [0, 1]). On error
 * *a is untouched. No memory. Time: O(1), plus O(normals) for the practical-draft count.
 */
UST_API ust_status ust_assess(const ust_assess_input *in, const ust_assess_policy *p,
                              ust_assessment *a, ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_ASSESS_H */
