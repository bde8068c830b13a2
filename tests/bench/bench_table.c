/* The combined table of `make bench` (issue 9): every stage of the pipeline on one core.
 * SPDX-License-Identifier: MIT
 *
 * For the bundled bicubic hood panel (fixtures/iges/hood.igs, the example of `make run`)
 * and the dome (fixtures/iges/dome.igs, a rational spherical cap with a pole), on grids
 * 40^2, 100^2, 400^2, 1000^2 and 2000^2: tessellation (positions and unit normals), blank
 * development by both methods, strains with the formability verdict, the visibility
 * analysis and one 1024 x 1024 picture of the part. Each row gives the time of one run
 * (the best of repeated runs where one run is short), the time per grid vertex, its ratio
 * to the same stage's 40^2 figure (linear time keeps it near 1), the throughput, and the
 * peak arena bytes per vertex of that stage (out growth plus scratch high water; the
 * stage's inputs, made by earlier stages, are not counted). A last row per grid gives the
 * peak of the whole pipeline as the report holds it: grid, blank, strains and Gaussian map
 * live at once, plus the largest scratch.
 *
 * Then the thesis's Table 1 cases: its Example 1 (the fan-shaped bicubic Bezier surface,
 * fixtures/iges/fan.igs) on 40 x 40 and 60 x 60, both methods, beside the seconds and area
 * differences the thesis reports for a 1993 Silicon Graphics Indigo.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bench.h"

#define TABLE_RENDER_SIDE 1024u

/* The stage rows of one grid, in table order. */
enum {
    ST_TESS,
    ST_ROBUST,
    ST_THESIS,
    ST_STRAIN,
    ST_VIS,
    ST_RENDER,
    ST_COUNT
};

static const char *const stage_names[ST_COUNT] = {
    "tessellate", "develop robust", "develop thesis", "strain + verdict", "visibility",
    "render 1024^2"};

/* Time per vertex of each stage at the first (40^2) grid of the current part. */
typedef struct table_ref {
    double nsv[ST_COUNT];
} table_ref;

typedef struct table_part {
    const char *label;
    ust_nurbs_surface s;
} table_part;

/* ---- Loading a part ---------------------------------------------------------------- */

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (f == NULL) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    buf = (char *)malloc((size_t)n + 1);
    if (buf != NULL && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    *len = (size_t)n;
    return buf;
}

/* Reads the largest surface of an IGES file into `p` (arrays in `out`), as the CLI does. */
static int load_part(const char *path, const char *label, table_part *p, ust_arena *out,
                     ust_arena *scratch)
{
    size_t len = 0;
    char *text = read_file(path, &len);
    ust_arena_mark m = ust_arena_save(out);
    ust_iges doc;
    ust_diag d;
    long k;
    int ok = 0;
    ust_diag_clear(&d);
    if (text == NULL) {
        ustb_printf("table: cannot read %s (run make bench from the repository root)\n", path);
        return 0;
    }
    if (ust_iges_parse(text, len, &doc, out, scratch, &d) == UST_OK &&
        (k = ust_iges_surface_largest(&doc)) >= 0) {
        ust_nurbs_surface s;
        /* The surface arrays stay in `out`; the document (line tables) is not needed after
         * the copy, but it lives below them and is simply kept. */
        if (ust_iges_surface_get(&doc, doc.surfaces[k].de, 0, &s, out, scratch, &d) == UST_OK) {
            p->s = s;
            p->label = label;
            ok = 1;
        }
    }
    if (!ok) {
        ustb_printf("table: %s: %s\n", path, d.msg);
        ust_arena_restore(out, m);
    }
    free(text);
    return ok;
}

/* ---- One timed stage ------------------------------------------------------------- */

typedef struct stage_ctx {
    int stage;
    const ust_nurbs_surface *s;
    uint32_t side;
    ust_grid *g;       /* ST_TESS writes it; the others read it */
    ust_blank *blank;  /* the robust blank, input of strain */
    ust_blank thesis;
    ust_flc flc;
    ust_vis_result vis;
    ust_gmap gm;
    ust_strain_verdict verdict;
    size_t strain_flipped;
    ust_arena *out, *scratch;
    bool keep;         /* leave the result in `out` (the last, untimed run) */
    ust_status st;
} stage_ctx;

static void stage_run(void *vctx)
{
    stage_ctx *c = (stage_ctx *)vctx;
    ust_arena_mark m = ust_arena_save(c->out);
    switch (c->stage) {
    case ST_TESS: {
        ust_grid_opts go;
        ust_grid_opts_default(&go);
        go.normals = true;
        c->st = ust_grid_tessellate(c->s, c->side, c->side, &go, c->g, c->out, c->scratch, NULL);
        break;
    }
    case ST_ROBUST:
    case ST_THESIS: {
        ust_develop_opts o = ust_develop_opts_default();
        if (c->stage == ST_THESIS) {
            o.method = UST_DEVELOP_THESIS;
        }
        c->st = ust_develop(c->g, &o, c->stage == ST_THESIS ? &c->thesis : c->blank, c->out,
                            c->scratch, NULL);
        break;
    }
    case ST_STRAIN: {
        ust_strain_field f;
        c->st = ust_strain_compute(c->g, c->blank->pos, &f, c->out, c->scratch, NULL);
        if (c->st == UST_OK) {
            c->st = ust_strain_classify(&f, &c->flc, &c->verdict, c->out, NULL);
        }
        break;
    }
    case ST_VIS: {
        ust_vis_opts vo;
        ust_vis_opts_default(&vo);
        c->st = ust_vis_gmap_grid(c->g, UST_VIS_OUTWARD, &c->gm, c->out, NULL);
        if (c->st == UST_OK) {
            c->st = ust_vis_analyse(&c->gm, &vo, &c->vis, c->scratch, NULL);
        }
        break;
    }
    default: {
        ust_scene_opts so;
        ust_image img;
        ust_scene_opts_default(&so, TABLE_RENDER_SIDE, TABLE_RENDER_SIDE);
        c->st = ust_scene_part(c->g, &so, &img, c->out, c->scratch, NULL);
        break;
    }
    }
    if (!c->keep || c->st != UST_OK) {
        ust_arena_restore(c->out, m);
    }
}

static void stage_note(const stage_ctx *c, char *note, size_t cap)
{
    note[0] = '\0';
    switch (c->stage) {
    case ST_TESS:
        snprintf(note, cap, "positions + unit normals");
        break;
    case ST_ROBUST:
    case ST_THESIS: {
        const ust_blank *b = c->stage == ST_THESIS ? &c->thesis : c->blank;
        snprintf(note, cap, "area %+.1e%%, p99 %.2f%%, %zu flipped%s", (double)b->area_diff_pct,
                 100.0 * (double)b->tri_err_p99, b->flipped_triangles,
                 b->fallback ? ", FELL BACK to robust" : "");
        break;
    }
    case ST_STRAIN:
        snprintf(note, cap, "DC04, worst FLC ratio %.2f, split %.2f%%", (double)c->verdict.worst_ratio,
                 100.0 * (double)c->verdict.area_fraction[UST_ZONE_SPLIT]);
        break;
    case ST_VIS:
        snprintf(note, cap, "%zu normals, %s", c->gm.count,
                 c->vis.hemi.hemispherical ? "hemispherical" : "not hemispherical");
        break;
    default:
        snprintf(note, cap, "%zu triangles, part view", (size_t)2 * (c->side - 1) * (c->side - 1));
        break;
    }
}

static void table_row(const char *part, uint32_t side, const char *stage, double seconds,
                      double ratio, double bytes, const char *note)
{
    double v = (double)side * side;
    char grid[24], r[16];
    snprintf(grid, sizeof grid, "%ux%u", (unsigned)side, (unsigned)side);
    if (ratio > 0) {
        snprintf(r, sizeof r, "%.2f", ratio);
    } else {
        snprintf(r, sizeof r, "-");
    }
    if (seconds > 0) {
        ustb_printf("| %-5s | %-9s | %-16s | %10.2f | %9.1f | %6s | %9.2f | %7.1f | %s |\n", part,
                    grid, stage, seconds * 1e3, seconds * 1e9 / v, r, v / seconds / 1e6,
                    bytes / v, note);
    } else {
        ustb_printf("| %-5s | %-9s | %-16s | %10s | %9s | %6s | %9s | %7.1f | %s |\n", part, grid,
                    stage, "-", "-", "-", "-", bytes / v, note);
    }
}

/* Runs one stage: repeated for at least min_seconds (once for big grids), then once more
 * with the result kept; prints its row. Returns 0 if the stage failed. */
static int stage(stage_ctx *c, int which, const char *part, table_ref *ref, size_t *live)
{
    double v = (double)c->side * c->side, sec, nsv, min_seconds;

    size_t base, peak;
    char note[128];
    c->stage = which;
    /* Repetitions for half a second (the best run counts), a single run where one takes
     * longer: a single cold run of a short stage measured 2-3x its steady time here. */
    min_seconds = 0.5;
    c->keep = false;
    ust_arena_reset_high_water(c->scratch);
    base = c->out->used;
    ust_arena_reset_high_water(c->out);
    sec = ustb_time(stage_run, c, min_seconds);
    if (c->st != UST_OK) {
        ustb_printf("| %-5s | %ux%u | %s: %s |\n", part, (unsigned)c->side, (unsigned)c->side,
                    stage_names[which], ust_status_str(c->st));
        return 0;
    }
    c->keep = true;
    stage_run(c);
    if (c->st != UST_OK) {
        return 0;
    }
    peak = (ust_arena_high_water(c->out) - base) + ust_arena_high_water(c->scratch);
    *live = c->out->used;
    nsv = sec * 1e9 / v;
    if (c->side == 40) {
        ref->nsv[which] = nsv;
    }
    stage_note(c, note, sizeof note);
    table_row(part, c->side, stage_names[which], sec,
              ref->nsv[which] > 0 ? nsv / ref->nsv[which] : 0, (double)peak, note);
    return 1;
}

static void one_grid(ustb *b, const table_part *p, uint32_t side, table_ref *ref,
                     const ust_material *mat)
{
    ust_arena_mark m0 = ust_arena_save(&b->out);
    size_t base = b->out.used, live = base, scratch_peak = 0;
    ust_grid g;
    ust_blank robust;
    stage_ctx c;
    int k;
    char note[96];
    memset(&c, 0, sizeof c);
    c.s = &p->s;
    c.side = side;
    c.g = &g;
    c.blank = &robust;
    c.out = &b->out;
    c.scratch = &b->scratch;
    ust_flc_init(mat, UST_FLC_MARGIN_DEFAULT, &c.flc, NULL);
    for (k = 0; k < ST_COUNT; k++) {
        ust_arena_mark mk = ust_arena_save(&b->out);
        if (!stage(&c, k, p->label, ref, &live)) {
            if (k <= ST_ROBUST) {
                break; /* every later stage needs the grid and the robust blank */
            }
            continue;
        }
        scratch_peak = ust_arena_high_water(&b->scratch) > scratch_peak
                           ? ust_arena_high_water(&b->scratch)
                           : scratch_peak;
        /* The thesis blank and the picture are not part of what the report keeps. */
        if (k == ST_THESIS || k == ST_RENDER) {
            ust_arena_restore(&b->out, mk);
        } else {
            live = b->out.used;
        }
    }
    snprintf(note, sizeof note, "grid + blank + strains + Gaussian map + largest scratch");
    table_row(p->label, side, "pipeline peak", 0, 0, (double)(live - base + scratch_peak), note);
    ust_arena_restore(&b->out, m0);
}

/* ---- Table 1 ----------------------------------------------------------------------- */

static void table1(ustb *b, const table_part *fan)
{
    static const struct {
        uint32_t side;
        double seconds, diff_pct;
    } thesis[2] = {{40, 1.22, 0.0012}, {60, 1.90, 0.0005}};
    int k, meth;
    ustb_printf("\nThe thesis's Table 1, Example 1 (fan-shaped bicubic Bezier surface, "
                "fixtures/iges/fan.igs; thesis figures from a 1993 Silicon Graphics Indigo):\n\n");
    ustb_printf("| grid  | method | ms here | thesis s | speed-up | area diff here %% | "
                "thesis %% | p99 |A2/A3-1| | flipped |\n");
    ustb_printf("|-------|--------|---------|----------|----------|------------------|"
                "----------|---------------|---------|\n");
    for (k = 0; k < 2; k++) {
        for (meth = 0; meth < 2; meth++) {
            ust_arena_mark m0 = ust_arena_save(&b->out);
            ust_grid g;
            ust_blank bl;
            stage_ctx c;
            double sec;
            memset(&c, 0, sizeof c);
            c.s = &fan->s;
            c.side = thesis[k].side;
            c.g = &g;
            c.blank = &bl;
            c.out = &b->out;
            c.scratch = &b->scratch;
            c.stage = ST_TESS;
            c.keep = true;
            stage_run(&c);
            if (c.st != UST_OK) {
                ustb_printf("table 1: tessellation: %s\n", ust_status_str(c.st));
                return;
            }
            c.stage = meth == 0 ? ST_THESIS : ST_ROBUST;
            c.keep = false;
            sec = ustb_time(stage_run, &c, 0.5);
            c.keep = true;
            stage_run(&c);
            if (c.st != UST_OK) {
                ustb_printf("table 1: develop: %s\n", ust_status_str(c.st));
                ust_arena_restore(&b->out, m0);
                return;
            }
            {
                const ust_blank *r = meth == 0 ? &c.thesis : &bl;
                ustb_printf("| %ux%u | %-6s | %7.2f | %8.2f | %8.0f | %16.1e | %8.4f | "
                            "%12.3f%% | %7zu |\n",
                            (unsigned)c.side, (unsigned)c.side, meth == 0 ? "thesis" : "robust",
                            sec * 1e3, thesis[k].seconds, thesis[k].seconds / sec,
                            (double)r->area_diff_pct, thesis[k].diff_pct,
                            100.0 * (double)r->tri_err_p99, r->flipped_triangles);
            }
            ust_arena_restore(&b->out, m0);
        }
    }
    ustb_printf("\nExample 2 of Table 1 (a toy sports-car body, 1.35 s and 1.60 s) has no "
                "published surface, so it is not reproduced.\n");
}

void bench_table(ustb *b)
{
    static const uint32_t sides[] = {40, 100, 400, 1000, 2000};
    static const struct {
        const char *path, *label;
    } parts[] = {{"fixtures/iges/hood.igs", "hood"}, {"fixtures/iges/dome.igs", "dome"}};
    /* USTB_TABLE_MAX=400 stops at that grid, USTB_TABLE_PART=dome runs one part: for
     * quick looks; the recorded table is the whole one. */
    const char *only = getenv("USTB_TABLE_MAX"), *part = getenv("USTB_TABLE_PART");
    uint32_t max_side = only != NULL ? (uint32_t)strtoul(only, NULL, 10) : 2000u;
    ust_material mat;
    table_part fan;
    size_t i, k;
    if (ust_material_find("DC04", &mat) != UST_OK) {
        ustb_printf("table: no DC04 preset\n");
        return;
    }
    ustb_printf("Pipeline on one core (ratio: time per vertex over the stage's 40x40 figure; "
                "B/vert: peak arena bytes per grid vertex)%s\n\n",
                max_side < 2000 || part != NULL ? " -- limited by USTB_TABLE_MAX/PART" : "");
    ustb_printf("| part  | grid      | stage            |         ms |   ns/vert |  ratio |"
                "   Mvert/s |  B/vert | note |\n");
    ustb_printf("|-------|-----------|------------------|------------|-----------|--------|"
                "-----------|---------|------|\n");
    for (i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        ust_arena_mark m0 = ust_arena_save(&b->out);
        table_part p;
        table_ref ref;
        memset(&ref, 0, sizeof ref);
        if (part != NULL && strcmp(part, parts[i].label) != 0) {
            continue;
        }
        if (!load_part(parts[i].path, parts[i].label, &p, &b->out, &b->scratch)) {
            continue;
        }
        for (k = 0; k < sizeof sides / sizeof sides[0]; k++) {
            if (sides[k] <= max_side) {
                one_grid(b, &p, sides[k], &ref, &mat);
            }
        }
        ust_arena_restore(&b->out, m0);
    }
    if (part == NULL && load_part("fixtures/iges/fan.igs", "fan", &fan, &b->out, &b->scratch)) {
        table1(b, &fan);
    }
}
