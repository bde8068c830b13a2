/* The scene pipeline of `unstamp render` and `unstamp animate` (see cli_scene.h).
 * SPDX-License-Identifier: MIT
 *
 * References: thesis 6.3 (strain pictures, figures 30 and 31), Keeler and Goodwin's
 * forming-limit diagram as built by ust_strain.h, 7.5.3 and appendix B (hyperpatches and
 * the forming sequence). Every function is O(m n) in the grid size (the FLD curves are
 * a fixed number of samples); memory is one array per output in `out`.
 */
#include <string.h>
#include "cli_scene.h"
#include "ust_port.h"

/* A quiet NaN of ust_real, from its bit pattern (no <math.h>: this file also runs in the
 * freestanding test builds). */
static ust_real real_nan(void)
{
    ust_real r;
    if (sizeof r == sizeof(uint64_t)) {
        uint64_t b = (uint64_t)0x7ff8000000000000ULL;
        memcpy(&r, &b, sizeof r);
    } else {
        uint32_t b = 0x7fc00000u;
        memcpy(&r, &b, sizeof r);
    }
    return r;
}

/* ---- Strain fields ------------------------------------------------------------------ */

static const char *const field_names[CLI_FIELD_COUNT] = {"major", "minor", "thinning",
                                                          "equivalent", "zone"};

const char *cli_field_name(cli_field f)
{
    return (unsigned)f < CLI_FIELD_COUNT ? field_names[f] : "?";
}

cli_field cli_field_find(const char *s)
{
    unsigned k;
    for (k = 0; k < CLI_FIELD_COUNT; k++) {
        if (strcmp(s, field_names[k]) == 0) {
            return (cli_field)k;
        }
    }
    return CLI_FIELD_COUNT;
}

/* Split red, risk amber, safe green, too little stretch grey, compression light blue,
 * wrinkling violet, invalid (no strain: a development defect or a degenerate triangle)
 * dark grey: the usual colours of forming-simulation FLD plots; pure shear with the area
 * kept (within the blank's noise band) teal, between safe and compression. */
const ust_rgb cli_zone_colours[UST_ZONE_COUNT] = {
    {210, 30, 30}, {245, 165, 0}, {40, 165, 60}, {175, 178, 186},
    {80, 150, 225}, {130, 60, 190}, {70, 70, 70}, {40, 160, 160}};
const char *const cli_zone_names[UST_ZONE_COUNT] = {
    "split", "risk of split", "safe", "insufficient stretch",
    "compression", "wrinkling", "invalid", "pure shear"};

ust_status cli_zone_compact(const ust_strain_verdict *v, size_t tri_count, cli_zone_map *zm,
                            ust_arena *out)
{
    uint8_t remap[UST_ZONE_COUNT];
    unsigned z, count = 0;
    size_t t;
    uint8_t *zone = UST_NEW(out, uint8_t, tri_count);
    if (zone == NULL) {
        return UST_ENOMEM;
    }
    for (z = 0; z < UST_ZONE_COUNT; z++) {
        remap[z] = UINT8_MAX;
    }
    for (t = 0; t < tri_count; t++) {
        remap[v->zone[t] < UST_ZONE_COUNT ? v->zone[t] : UST_ZONE_INVALID] = 0;
    }
    for (z = 0; z < UST_ZONE_COUNT; z++) {
        if (remap[z] == 0) {
            remap[z] = (uint8_t)count;
            zm->colours[count] = cli_zone_colours[z];
            zm->names[count] = cli_zone_names[z];
            count++;
        }
    }
    for (t = 0; t < tri_count; t++) {
        zone[t] = remap[v->zone[t] < UST_ZONE_COUNT ? v->zone[t] : UST_ZONE_INVALID];
    }
    zm->zone = zone;
    zm->count = count;
    return UST_OK;
}

/* Field `which` from a (major, minor) pair. */
static ust_real field_value(cli_field which, ust_real major, ust_real minor, ust_real eq)
{
    switch (which) {
    case CLI_FIELD_MAJOR:
        return major;
    case CLI_FIELD_MINOR:
        return minor;
    case CLI_FIELD_THINNING:
        return ust_strain_thinning(major, minor);
    default:
        return eq;
    }
}

ust_status cli_scene_field(const ust_strain_field *f, const ust_strain_verdict *v,
                           cli_field which, bool smooth, ust_ramp_kind ramp,
                           ust_scalar_field *sf, cli_zone_map *zm, ust_arena *out)
{
    static const char *const titles[CLI_FIELD_COUNT] = {
        "major strain e1 (true)", "minor strain e2 (true)", "thinning (fraction)",
        "equivalent strain", "formability zone"};
    ust_arena_mark mo = ust_arena_save(out);
    size_t k, count;
    ust_real *val;
    ust_real nan = real_nan();
    if ((unsigned)which >= CLI_FIELD_COUNT || (which == CLI_FIELD_ZONE && v == NULL)) {
        return UST_EINVAL;
    }
    if (which == CLI_FIELD_ZONE) {
        smooth = false;
    }
    count = smooth ? (f->tri != NULL ? f->vertex_count : (size_t)f->m * f->n) : f->tri_count;
    val = UST_NEW(out, ust_real, count);
    if (val == NULL) {
        return UST_ENOMEM;
    }
    if (which == CLI_FIELD_ZONE) {
        if (cli_zone_compact(v, count, zm, out) != UST_OK) {
            ust_arena_restore(out, mo);
            return UST_ENOMEM;
        }
        for (k = 0; k < count; k++) {
            val[k] = (ust_real)zm->zone[k];
        }
    } else if (smooth) {
        for (k = 0; k < count; k++) {
            val[k] = f->vvalid[k] ? field_value(which, f->vmajor[k], f->vminor[k],
                                                f->vequivalent[k])
                                  : nan;
        }
    } else {
        for (k = 0; k < count; k++) {
            val[k] = f->flags[k] == 0
                         ? field_value(which, f->major[k], f->minor[k],
                                       ust_strain_equivalent(f->major[k], f->minor[k]))
                         : nan;
        }
    }
    ust_scalar_field_default(sf, val, !smooth, titles[which], ramp);
    sf->symmetric = which == CLI_FIELD_MAJOR || which == CLI_FIELD_MINOR ||
                    which == CLI_FIELD_THINNING;
    if (which == CLI_FIELD_ZONE) {
        sf->category_count = zm->count;
        sf->category_colours = zm->colours;
        sf->category_names = zm->names;
    }
    return UST_OK;
}

/* CLI_FLD_SAMPLES (cli_scene.h), the samples per branch of the forming-limit curve
 * (left: e2 < 0, right: e2 > 0), is 12: both
 * branches are straight or nearly so in true strain (the margin curve bends by at most
 * 2e-5 between samples), and segments of a dashed line start with a dash, so short ones
 * would draw it solid. */
ust_status cli_scene_fld(const ust_strain_field *f, const ust_strain_verdict *v,
                         ust_fld_data *d, cli_zone_map *zm, ust_arena *out)
{
    ust_arena_mark mo = ust_arena_save(out);
    size_t t, n = 0;
    ust_real lo = UST_R(-0.2), hi = UST_R(0.2);
    ust_real *minor = UST_NEW(out, ust_real, f->tri_count);
    ust_real *major = UST_NEW(out, ust_real, f->tri_count);
    uint8_t *zone = UST_NEW(out, uint8_t, f->tri_count);
    ust_vec2 *curve = UST_NEW(out, ust_vec2, 2 * CLI_FLD_SAMPLES + 2);
    ust_vec2 *margin = UST_NEW(out, ust_vec2, 2 * CLI_FLD_SAMPLES + 2);
    ust_real kink, rise;
    int k, count;
    if (minor == NULL || major == NULL || zone == NULL || curve == NULL || margin == NULL ||
        cli_zone_compact(v, f->tri_count, zm, out) != UST_OK) {
        ust_arena_restore(out, mo);
        return UST_ENOMEM;
    }
    for (t = 0; t < f->tri_count; t++) {
        if (f->flags[t] != 0) {
            continue;
        }
        minor[n] = f->minor[t];
        major[n] = f->major[t];
        zone[n] = zm->zone[t];
        lo = f->minor[t] * UST_R(1.1) < lo ? f->minor[t] * UST_R(1.1) : lo;
        hi = f->minor[t] * UST_R(1.1) > hi ? f->minor[t] * UST_R(1.1) : hi;
        n++;
    }
    /* Left branch from lo up to 0, right branch from 0 to hi: the corner at e2 = 0 is a
     * sample, so the drawn curve has it exactly, and so is the end of the right branch's
     * rise (engineering e2 = UST_FLC_RIGHT_END), after which the curve is flat. */
    kink = (ust_real)ust_port_log(1.0 + (double)UST_FLC_RIGHT_END);
    rise = hi < kink ? hi : kink;
    for (k = 0; k <= 2 * CLI_FLD_SAMPLES; k++) {
        ust_real x = k <= CLI_FLD_SAMPLES
                         ? lo * (ust_real)(CLI_FLD_SAMPLES - k) / (ust_real)CLI_FLD_SAMPLES
                         : rise * (ust_real)(k - CLI_FLD_SAMPLES) / (ust_real)CLI_FLD_SAMPLES;
        curve[k].x = margin[k].x = x;
    }
    count = 2 * CLI_FLD_SAMPLES + 1;
    if (hi > kink) {
        curve[count].x = margin[count].x = hi;
        count++;
    }
    for (k = 0; k < count; k++) {
        curve[k].y = ust_flc_limit(&v->flc, curve[k].x);
        margin[k].y = ust_flc_margin_limit(&v->flc, curve[k].x);
    }
    ust_fld_data_default(d, minor, major, n);
    d->zone = zone;
    d->zone_count = zm->count;
    d->zone_colours = zm->colours;
    d->zone_names = zm->names;
    d->curve = curve;
    d->curve_count = (size_t)count;
    d->margin_curve = margin;
    d->margin_curve_count = (size_t)count;
    return UST_OK;
}

/* ---- The Gaussian sphere ------------------------------------------------------------ */

void cli_scene_gauss_dirs(const ust_vis_result *r, ust_vec3 *circle, ust_vec3 *best)
{
    ust_scene_gauss_dirs(r, circle, best); /* the rule lives in the core */
}

/* ---- The forming sequence ------------------------------------------------------------- */

static const char *const start_names[CLI_START_COUNT] = {"blank", "flat", "thesis"};

const char *cli_start_name(cli_start s)
{
    return (unsigned)s < CLI_START_COUNT ? start_names[s] : "?";
}

cli_start cli_start_find(const char *s)
{
    unsigned k;
    for (k = 0; k < CLI_START_COUNT; k++) {
        if (strcmp(s, start_names[k]) == 0) {
            return (cli_start)k;
        }
    }
    return CLI_START_COUNT;
}

ust_status cli_forming_init(cli_forming *fm, const ust_grid *part, const ust_nurbs_surface *s,
                            cli_start start, const ust_blank *b, ust_arena *out,
                            ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out);
    ust_vec3 *pos;
    ust_status st;
    cli_forming r;
    if (part == NULL || part->pos == NULL || part->m < 2 || part->n < 2 ||
        (start == CLI_START_BLANK && b == NULL) || (start == CLI_START_THESIS && s == NULL) ||
        (unsigned)start >= CLI_START_COUNT) {
        return ust_diag_set(diag, UST_EINVAL, "forming: missing part, blank or surface");
    }
    memset(&r, 0, sizeof r);
    r.part = part;
    r.start = start;
    pos = UST_NEW(out, ust_vec3, (size_t)part->m * part->n);
    if (pos == NULL) {
        return ust_diag_set(diag, UST_ENOMEM, "forming: out of memory");
    }
    r.pos = pos;
    if (start == CLI_START_BLANK) {
        st = ust_forming_blank_start(part, b, false, pos, &r.sheet);
        if (st != UST_OK) {
            ust_arena_restore(out, mo);
            return ust_diag_set(diag, st, "forming: the blank (%u x %u) does not fit the %u x %u "
                                "grid",
                                (unsigned)b->m, (unsigned)b->n, (unsigned)part->m,
                                (unsigned)part->n);
        }
    } else {
        /* flat: the start itself; thesis: a placeholder that cli_forming_prepare fills. */
        st = ust_forming_flat_start(part, false, pos, &r.sheet);
        if (st == UST_OK && start == CLI_START_THESIS) {
            ust_vec3 box[2];
            ust_grid_bbox(part, &box[0], &box[1]);
            st = ust_hyperpatch_forming(s, box, &r.hp, out, diag);
        }
        if (st != UST_OK) {
            ust_arena_restore(out, mo);
            return diag != NULL && diag->code != UST_OK
                       ? st
                       : ust_diag_set(diag, st, "forming: %s", ust_status_str(st));
        }
    }
    *fm = r;
    return UST_OK;
}

ust_status cli_forming_init_mesh(cli_forming *fm, const ust_mesh *part, cli_start start,
                                 const ust_mesh_blank *b, ust_arena *out, ust_diag *diag)
{
    ust_arena_mark mo = ust_arena_save(out);
    ust_status st;
    cli_forming r;
    if (start == CLI_START_THESIS) {
        return ust_diag_set(diag, UST_EINVAL, "forming: the thesis start is the hyperpatch of "
                                              "one surface's box; a whole part starts from "
                                              "its blank or flat");
    }
    if (part == NULL || part->pos == NULL || part->vertex_count < 3 ||
        (start == CLI_START_BLANK && b == NULL) || (unsigned)start >= CLI_START_COUNT) {
        return ust_diag_set(diag, UST_EINVAL, "forming: missing part or blank");
    }
    memset(&r, 0, sizeof r);
    r.mesh = part;
    r.start = start;
    r.pos = UST_NEW(out, ust_vec3, part->vertex_count);
    if (r.pos == NULL) {
        return ust_diag_set(diag, UST_ENOMEM, "forming: out of memory");
    }
    st = start == CLI_START_BLANK ? ust_forming_blank_start_mesh(part, b, false, r.pos)
                                  : ust_forming_flat_start_mesh(part, false, r.pos);
    if (st != UST_OK) {
        ust_arena_restore(out, mo);
        return ust_diag_set(diag, st, "forming: the blank (%u vertices) does not fit the mesh "
                            "(%u vertices)",
                            b != NULL ? (unsigned)b->vertex_count : 0u,
                            (unsigned)part->vertex_count);
    }
    *fm = r;
    return UST_OK;
}

ust_status cli_forming_prepare(cli_forming *fm, ust_real w, ust_arena *scratch,
                               ust_diag *diag)
{
    ust_arena_mark ms;
    ust_arena child;
    ust_nurbs_surface iso;
    ust_grid g;
    ust_grid_opts go;
    ust_status st;
    size_t k, nv, need;
    uint32_t m, n;
    if (fm->start != CLI_START_THESIS) {
        return UST_OK;
    }
    m = fm->part->m;
    n = fm->part->n;
    nv = (size_t)m * n;
    w = w < UST_R(0.0) ? UST_R(0.0) : (w > UST_R(1.0) ? UST_R(1.0) : w);
    ms = ust_arena_save(scratch);
    /* The isoparametric surface and its grid are temporaries: they live in a child of
     * scratch (the tessellator needs distinct out and scratch arenas). */
    need = ust_arena_cost(ust_hyperpatch_iso_out_size(&fm->hp, 2)) +
           ust_arena_cost(ust_grid_out_size(m, n, false)) + 4 * ust_arena_align();
    st = ust_arena_split(scratch, need, &child);
    if (st == UST_OK) {
        st = ust_hyperpatch_iso(&fm->hp, 2, w, &iso, &child, diag);
    }
    if (st == UST_OK) {
        ust_grid_opts_default(&go);
        go.normals = false;
        st = ust_grid_tessellate(&iso, m, n, &go, &g, &child, scratch, diag);
    }
    if (st != UST_OK) {
        ust_arena_restore(scratch, ms);
        return diag != NULL && diag->code != UST_OK
                   ? st
                   : ust_diag_set(diag, st, "forming: isoparametric surface at w: %s",
                                  ust_status_str(st));
    }
    if (w >= UST_R(1.0)) {
        memcpy(fm->pos, g.pos, nv * sizeof(ust_vec3));
    } else {
        ust_real inv = UST_R(1.0) / (UST_R(1.0) - w);
        for (k = 0; k < nv; k++) {
            ust_vec3 s = g.pos[k], v = fm->part->pos[k];
            fm->pos[k].x = (s.x - w * v.x) * inv;
            fm->pos[k].y = (s.y - w * v.y) * inv;
            fm->pos[k].z = (s.z - w * v.z) * inv;
        }
    }
    ust_arena_restore(scratch, ms);
    return UST_OK;
}

ust_status cli_forming_frame(cli_forming *fm, ust_real w, const ust_dieset_dims *d,
                             const ust_scene_opts *o, ust_image *img, ust_arena *out,
                             ust_arena *scratch, ust_diag *diag)
{
    ust_status st;
    if (fm->mesh != NULL) {
        return ust_scene_forming_mesh(fm->mesh, fm->pos, w, d, o, img, out, scratch, diag);
    }
    st = cli_forming_prepare(fm, w, scratch, diag);
    if (st != UST_OK) {
        return st;
    }
    return ust_scene_forming(fm->part, &fm->sheet, w, d, o, img, out, scratch, diag);
}
