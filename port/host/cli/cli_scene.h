/* The scene pipeline of `unstamp render` and `unstamp animate`: from the part's grid and
 * the results of the other modules to the inputs of the views of ust_scene.h.
 * SPDX-License-Identifier: MIT
 *
 * Core API only (no stdio, no malloc, memory from the caller's arenas), so that
 * tests/t_render.c compiles this very file and runs it on the fixtures.
 */
#ifndef UST_CLI_SCENE_H
#define UST_CLI_SCENE_H

#include "unstamp.h"

/* ---- Strain fields ------------------------------------------------------------------ */

/* The scalar a strain picture shows. */
typedef enum cli_field {
    CLI_FIELD_MAJOR = 0, /* e1, true strain */
    CLI_FIELD_MINOR,     /* e2, true strain */
    CLI_FIELD_THINNING,  /* 1 - exp(e3), a fraction (0.2 = 20 % thinner) */
    CLI_FIELD_EQUIVALENT,
    CLI_FIELD_ZONE,      /* the formability zone (a category per triangle) */
    CLI_FIELD_COUNT
} cli_field;

/* "major", "minor", "thinning", "equivalent", "zone". */
const char *cli_field_name(cli_field f);
/* The field named `s`, or CLI_FIELD_COUNT if none. */
cli_field cli_field_find(const char *s);

/* The colour and display name of each zone, indexed by ust_zone. */
extern const ust_rgb cli_zone_colours[UST_ZONE_COUNT];
extern const char *const cli_zone_names[UST_ZONE_COUNT];

/* The zones that occur, compacted: a per-triangle copy of v->zone renumbered to
 * 0..count-1 in ust_zone order, with the colours and names of the zones present, so that
 * legends list only what is on the picture. */
typedef struct cli_zone_map {
    uint8_t *zone;                        /* tri_count entries, in `out` */
    unsigned count;
    ust_rgb colours[UST_ZONE_COUNT];
    const char *names[UST_ZONE_COUNT];
} cli_zone_map;

/* Builds the compacted zones of verdict *v for tri_count triangles. Returns UST_OK or
 * UST_ENOMEM (out restored). */
ust_status cli_zone_compact(const ust_strain_verdict *v, size_t tri_count, cli_zone_map *zm,
                            ust_arena *out);

/* Fills *sf with field `which` of the strain field *f (verdict *v for the zones) for
 * ust_scene_strain (a grid's field) or ust_scene_strain_mesh (a mesh's,
 * ust_strain_compute_mesh): per triangle (the values the strain report's Table 2 is made of) or,
 * with smooth, the per-vertex averages (not for zones). Triangles (vertices) without a
 * valid strain get NaN, which the view draws grey. The values and the zone map live in
 * `out`. Signed strains get a range symmetric about zero, so that zero is mid-ramp.
 * Returns UST_OK, UST_EINVAL (bad field), UST_ENOMEM (out restored). */
ust_status cli_scene_field(const ust_strain_field *f, const ust_strain_verdict *v,
                           cli_field which, bool smooth, ust_ramp_kind ramp,
                           ust_scalar_field *sf, cli_zone_map *zm, ust_arena *out);

/* Samples of each half (e2 < 0, e2 > 0) of the curves cli_scene_fld draws: each curve has
 * 2 CLI_FLD_SAMPLES + 2 points, point CLI_FLD_SAMPLES at e2 = 0. */
#define CLI_FLD_SAMPLES 12

/* Fills *d for ust_scene_fld: one (e2, e1) point per valid triangle coloured by zone
 * (invalid triangles are left out), the forming-limit curve of v->flc and its safety
 * margin curve sampled over the data's range (at least -0.2 to 0.2 in e2, with e2 = 0
 * exactly, where the curve has its corner). Arrays in `out`. Returns UST_OK or
 * UST_ENOMEM (out restored). */
ust_status cli_scene_fld(const ust_strain_field *f, const ust_strain_verdict *v,
                         ust_fld_data *d, cli_zone_map *zm, ust_arena *out);

/* ---- The Gaussian sphere ------------------------------------------------------------ */

/* The directions the Gaussian sphere shows for visibility result *r: the core's
 * ust_scene_gauss_dirs (the circle also for weakly stampable parts). */
void cli_scene_gauss_dirs(const ust_vis_result *r, ust_vec3 *circle, ust_vec3 *best);

/* ---- The forming sequence ------------------------------------------------------------- */

/* Where the sheet starts (w = 0). */
typedef enum cli_start {
    CLI_START_BLANK = 0, /* the developed blank, flat on the top plane of the part's box */
    CLI_START_FLAT,      /* the part's grid projected onto that top plane */
    CLI_START_THESIS,    /* appendix B: the box's x-y rectangle at its minimum z */
    CLI_START_COUNT
} cli_start;

/* "blank", "flat", "thesis". */
const char *cli_start_name(cli_start s);
/* The start named `s`, or CLI_START_COUNT if none. */
cli_start cli_start_find(const char *s);

/* The sheet of every frame.
 *
 * blank and flat: every grid vertex moves on a straight line at uniform speed from its
 * start position (on the plane z = top of the part's box, where a blank lies on the die
 * before the punch comes down) to its formed position. That is the hyperpatch of
 * ust_hyperpatch_from_blank (degree 1 in u and v over the grid, quadratic in w with the
 * middle layer at the midpoints, so S(u_i, v_j, w) = (1 - w) start_ij + w V_ij) with its
 * w = 0 layer on the top plane instead of the bottom one: moving the w = 0 layer by dz
 * and the middle layer by dz / 2 moves S by (1 - w) dz (B-splines are affine invariant),
 * which is the same linear interpolation from the raised start. ust_scene_forming draws
 * exactly that interpolation, start + w (part - start), so the start sheet is passed as
 * it is. tests/t_render.c checks the equality on a grid against the module's hyperpatch.
 *
 * thesis: the hyperpatch of ust_hyperpatch_forming (appendix B) over the grid's box. Its
 * w = 0 layer is the box's rectangle at the minimum z, parametrised linearly in (u, v);
 * for a rational surface the homogeneous interpolation moves points on straight lines
 * but not at uniform speed, so it is not a per-vertex linear interpolation. Each frame
 * takes its isoparametric surface at w (ust_hyperpatch_iso), tessellates it at the
 * grid's parameters, and passes the start s' = (S_w - w V) / (1 - w) that makes the
 * view's interpolation land on S_w at every vertex (at w = 1, S_1 = V itself). The
 * rounding of that round trip is a few ulp of the coordinates, independent of w: the
 * division's error is multiplied back by (1 - w). */
typedef struct cli_forming {
    const ust_grid *part;  /* a grid part, or NULL for a mesh (below) */
    const ust_mesh *mesh;  /* a whole part (cli_forming_init_mesh), or NULL */
    cli_start start;
    ust_grid sheet;        /* the start grid passed to ust_scene_forming */
    ust_vec3 *pos;         /* its positions, m n (a mesh: vertex_count), in `out` */
    ust_hyperpatch hp;     /* thesis: the forming hyperpatch */
} cli_forming;

/* Prepares the sequence for grid `part` of surface `s` (thesis only; may be NULL
 * otherwise) with start `start` (blank needs the developed blank `b`, m x n like the
 * part). Arrays in `out`. Returns UST_OK; UST_EINVAL (missing or mismatched input);
 * the hyperpatch's errors; UST_ENOMEM (out restored). */
ust_status cli_forming_init(cli_forming *fm, const ust_grid *part, const ust_nurbs_surface *s,
                            cli_start start, const ust_blank *b, ust_arena *out,
                            ust_diag *diag);

/* Prepares the sequence of a whole part: mesh `part` (its vertices) with start blank (the
 * developed blank `b` of the mesh, ust_forming_blank_start_mesh) or flat (the vertices
 * projected onto the top plane of the part's box); per vertex, the sheet moves on a
 * straight line from its start to the part, as on a grid. The thesis start (a hyperpatch
 * over one surface's box) has no meaning on a mesh: UST_EINVAL with a message saying so
 * (the commands refuse it as a usage error before). Arrays in `out`. Returns UST_OK;
 * UST_EINVAL (missing or mismatched input); UST_ENOMEM (out restored). */
ust_status cli_forming_init_mesh(cli_forming *fm, const ust_mesh *part, cli_start start,
                                 const ust_mesh_blank *b, ust_arena *out, ust_diag *diag);

/* Sets fm->sheet for w in [0, 1], so that ust_scene_forming(part, &fm->sheet, w) draws
 * the start model's sheet at w (a no-op except for the thesis start). scratch is
 * restored. Returns UST_OK or the hyperpatch's or tessellation's error. */
ust_status cli_forming_prepare(cli_forming *fm, ust_real w, ust_arena *scratch,
                               ust_diag *diag);

/* One frame: cli_forming_prepare, then ust_scene_forming (a mesh: ust_scene_forming_mesh)
 * (image in `out`). */
ust_status cli_forming_frame(cli_forming *fm, ust_real w, const ust_dieset_dims *d,
                             const ust_scene_opts *o, ust_image *img, ust_arena *out,
                             ust_arena *scratch, ust_diag *diag);

#endif /* UST_CLI_SCENE_H */
