/* The assessment in words: the stamping headline, the warnings, the thinning line.
 * SPDX-License-Identifier: MIT
 * The figures and the policy are the core's (src/assess.c); only the wording is here.
 */
#include <math.h>
#include <string.h>
#include "cli_assess.h"

double cli_nz(double x, int prec)
{
    double half = 0.5;
    int k;
    for (k = 0; k < prec; k++) {
        half /= 10.0;
    }
    return fabs(x) < half ? 0.0 : x;
}

void cli_assess_dir(char *buf, size_t cap, ust_vec3 d, int prec)
{
    snprintf(buf, cap, "(%.*f, %.*f, %.*f)", prec, cli_nz((double)d.x, prec), prec,
             cli_nz((double)d.y, prec), prec, cli_nz((double)d.z, prec));
}

static ust_vec3 neg(ust_vec3 d)
{
    d.x = -d.x;
    d.y = -d.y;
    d.z = -d.z;
    return d;
}

static const char *side_words(ust_vis_side s)
{
    return s == UST_VIS_SIDE_OPPOSITE ? "the side opposite the normals" : "the normals' side";
}

void cli_assess_stamp_text(const ust_assessment *a, char *buf, size_t cap)
{
    char d[64], o[64], b[64];
    cli_assess_dir(d, sizeof d, a->direction, 3);
    cli_assess_dir(o, sizeof o, neg(a->direction), 3);
    cli_assess_dir(b, sizeof b, a->best_direction, 3);
    if (!a->has_stamp) {
        snprintf(buf, cap, "not assessed");
        return;
    }
    if (a->stamp != UST_VIS_NOT) {
        char tail[160];
        if (a->stamp == UST_VIS_STAMPABLE) {
            snprintf(tail, sizeof tail, ", draft >= %.2f deg", (double)a->min_draft_deg);
        } else {
            snprintf(tail, sizeof tail, "; %.1f%% of the area is vertical wall (0 deg draft): "
                                        "it needs a draw die",
                     100.0 * (double)a->zero_draft_fraction);
        }
        if (a->along_given) {
            snprintf(buf, cap, "yes, one stroke along %s as asked, the punch meeting %s%s", d,
                     side_words(a->side), tail);
        } else {
            snprintf(buf, cap, "yes, one stroke along %s or %s from the other side%s", d, o,
                     tail);
        }
        return;
    }
    if (a->undercut_count == 0) {
        snprintf(buf, cap, "no: along %s every triangle is edge-on (0 deg draft), the punch "
                           "meets nothing%s%s",
                 d, a->has_best ? "; the best direction is " : "", a->has_best ? b : "");
    } else if (a->has_best) {
        snprintf(buf, cap, "no, not along %s (%zu triangles undercut on either side); the best "
                           "direction %s stamps it",
                 d, a->undercut_count, b);
    } else {
        snprintf(buf, cap, "no: no single punch direction reaches the whole surface");
    }
}

void cli_assess_warning_text(const ust_assessment *a, const ust_assess_warning *w, char *buf,
                             size_t cap)
{
    char d[64], vd[64];
    cli_assess_dir(d, sizeof d, w->direction, 3);
    cli_assess_dir(vd, sizeof vd, a->direction, 3);
    switch (w->code) {
    case UST_AW_FALLBACK:
        snprintf(buf, cap, "the thesis method failed or left vertices unmapped; the robust "
                           "method developed the blank instead");
        break;
    case UST_AW_FLIPPED:
        snprintf(buf, cap, "%zu blank triangles are turned over or of zero area: the "
                           "development failed there and their strains are invalid (try a "
                           "finer --grid or --method robust)",
                 w->count);
        break;
    case UST_AW_NONFINITE:
        snprintf(buf, cap, "%zu triangles have non-finite coordinates: no strain there",
                 w->count);
        break;
    case UST_AW_INVALID:
        snprintf(buf, cap, "%zu blank triangles are turned over or of zero area: their strains "
                           "are invalid (left out of the statistics)",
                 w->count);
        break;
    case UST_AW_AREA_P99:
        snprintf(buf, cap, "the blank keeps each triangle's area only to %.1f%% (99th "
                           "percentile): the strains are locally approximate; a finer --grid "
                           "reduces it",
                 100.0 * (double)w->value[0]);
        break;
    case UST_AW_UNCONVERGED:
        snprintf(buf, cap, "the development stopped after %zu Newton steps, short of its "
                           "minimum (area p99 %.2f%%): the blank is more sheared than the "
                           "part needs, so the strains are likely too high, most near holes "
                           "and free edges",
                 w->count, 100.0 * (double)w->value[0]);
        break;
    case UST_AW_GRID_MISS:
        snprintf(buf, cap, "the grid misses %.2f%% of the surface's area: use a finer --grid",
                 100.0 * (double)w->value[0]);
        break;
    case UST_AW_TRIMMED:
        snprintf(buf, cap, "DE %zu is a trimmed surface: its whole untrimmed base surface was "
                           "assessed, not the trimmed face",
                 w->count);
        break;
    case UST_AW_UNDERCUT:
        snprintf(buf, cap, "the normals do not lie in one hemisphere: no single punch direction "
                           "stamps this part from either side (it has undercuts: %zu triangles, "
                           "%.1f mm^2 along %s, down to %.2f deg; a cam, a second operation or "
                           "a change of shape is needed)",
                 w->count, (double)w->value[0], vd, (double)w->value[1]);
        break;
    case UST_AW_EDGE_ON:
        snprintf(buf, cap, "along the punch direction %s all %zu triangles are edge-on (0 deg "
                           "draft within +-%.3g deg, walls parallel to the punch): the punch "
                           "meets nothing%s%s",
                 vd, w->count, (double)a->draft_tol_deg,
                 w->value[2] != (ust_real)UST_VIS_NOT ? "; the best direction is " : "",
                 w->value[2] != (ust_real)UST_VIS_NOT ? d : "");
        break;
    case UST_AW_UNDERCUT_ALONG:
        snprintf(buf, cap, "the punch direction %s leaves %zu triangles (%.1f mm^2) undercut "
                           "from either side (down to %.2f deg of draft); the best direction %s "
                           "has none",
                 vd, w->count, (double)w->value[0], (double)w->value[1], d);
        break;
    case UST_AW_ZERO_DRAFT:
        snprintf(buf, cap, "%.1f%% of the area (%zu triangles, %.1f mm^2) is vertical wall: 0 "
                           "deg draft within +-%.3g deg, walls parallel to the punch; it needs "
                           "a draw die, or draft to release from the die",
                 100.0 * (double)w->value[0], w->count, (double)w->value[1],
                 (double)a->draft_tol_deg);
        break;
    case UST_AW_PRACTICAL_DRAFT:
        snprintf(buf, cap, "%zu triangles (%.1f mm^2) have less than the %.3g deg of draft a die "
                           "needs in practice (--min-draft); the smallest is %.3g deg",
                 w->count, (double)w->value[0], (double)w->value[1], (double)w->value[2]);
        break;
    default:
        snprintf(buf, cap, "%s", ust_assess_code_name(w->code));
        break;
    }
}

void cli_assess_thinning_text(const ust_assessment *a, char *buf, size_t cap)
{
    double band = 100.0 * (1.0 - exp(-(double)a->noise_band));
    if (!a->has_form || a->noise_band < 0) {
        snprintf(buf, cap, "not assessed");
    } else if (!a->thinning_beyond) {
        snprintf(buf, cap, "none beyond the noise band of +-%.2f%% (the area-conserving blank "
                           "predicts shear, not thinning)",
                 band);
    } else {
        snprintf(buf, cap, "at most %.1f%% beyond the noise band of +-%.2f%%",
                 100.0 * (double)a->thinning_beyond_max, band);
    }
}

void cli_assess_warning_text_mesh(const ust_assessment *a, const ust_assess_warning *w,
                                  char *buf, size_t cap)
{
    if (w->code == UST_AW_AREA_P99) {
        snprintf(buf, cap, "the blank keeps each triangle's area only to %.1f%% (99th "
                           "percentile): the strains are locally approximate; a finer mesh "
                           "(--edge) reduces it",
                 100.0 * (double)w->value[0]);
    } else if (w->code == UST_AW_GRID_MISS) {
        snprintf(buf, cap, "the mesh misses %.2f%% of the faces' area: use a smaller "
                           "--tolerance",
                 100.0 * (double)w->value[0]);
    } else {
        cli_assess_warning_text(a, w, buf, cap);
    }
}
