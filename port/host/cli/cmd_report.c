/* unstamp report: the whole assessment of a part, written into one folder.
 * SPDX-License-Identifier: MIT
 * Stages: read, tessellate, develop, strain, visibility, pictures, files. Every output is
 * staged as NAME.tmp in an output set (cli_outset.h) and all are renamed together at the
 * end, so a run that fails (the error names the stage) or is interrupted leaves the
 * folder as it was. The pictures are drawn by the code of `unstamp render` and `unstamp
 * animate` (cli_scene.h, cli_anim.h), so they are the same images those commands make.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli.h"
#include "cli_anim.h"
#include "cli_assess.h"
#include "cli_develop.h"
#include "cli_image.h"
#include "cli_info.h"
#include "cli_outset.h"
#include "cli_render.h"
#include "cli_strain.h"
#include "cli_visibility.h"

static void usage(FILE *f)
{
    fputs("usage: unstamp report FILE --out DIR [options]\n"
          "\n"
          "The whole assessment of a part in one run: reads the part, meshes it, develops\n"
          "the blank, computes the strains and the formability verdict, tests visibility,\n"
          "and writes into DIR (created if missing) the files below.\n"
          "FILE is an IGES or STEP file or a mesh (STL, OBJ, PLY). The whole part is\n"
          "assessed by default, as one mesh (every usable face stitched; a sheet solid's\n"
          "--side, default mid; holes stay holes): one blank, one strain map, one verdict,\n"
          "a table of the faces, and every extreme named by its face (IGES DE, STEP #id).\n"
          "One surface is assessed on a uniform grid when picked by its DE (below), or for\n"
          "an IGES file of exactly one untrimmed surface (and standard input, FILE '-').\n"
          "  report.txt     the one-page summary (also printed on standard output)\n"
          "  report.json    the same figures for scripts: part, blank, strain, visibility\n"
          "                 (what info, develop, strain and visibility --json print),\n"
          "                 verdict, warnings, pictures\n"
          "  report.html    the summary and every picture; opens in any browser, offline\n"
          "  part.png blank.png strain_major.png strain_minor.png thinning.png zones.png\n"
          "  fld.png gauss.png dieset.png strip.png forming.gif   the pictures (one not\n"
          "                 drawn is named, with the reason, in every report file)\n"
          "  blank.dxf blank.svg blank.igs              the blank outline (trim line); of a\n"
          "                 whole part also the holes (DXF layers OUTLINE and HOLES) and\n"
          "                 blank.csv, the loops' points\n"
          "  strain.vtk strain_blank.vtk                strain fields for ParaView (binary;\n"
          "                                             a whole part's with face_id)\n"
          "  vertices.csv triangles.csv                 per vertex, per triangle (up to\n"
          "                                             250000 triangles, or --full-csv)\n"
          "All files are written together at the end (as NAME.tmp, then renamed): a run\n"
          "that fails or is interrupted leaves DIR as it was, and the error names the stage\n"
          "that failed (read, tessellate, develop, strain, visibility, pictures, files).\n"
          "\n"
          "part and blank:\n"
          "  --out DIR          the output folder (required)\n"
          "  --surface DE       the surface by directory-entry number (default: the\n"
          "                     largest usable entity 128, 143 or 144)\n"
          "  --grid MxN         tessellation grid (default 100x100; 2..4000 a side)\n"
          "  --no-transform     ignore the entity 124 transformation of the surface\n"
          "  --method M         blank development: robust (default) or thesis\n"
          "  --epsilon E        thesis method: common-normal condition number (default 0.3)\n"
          "  --direction x,y,z  punch direction (default 0,0,1); also the blank plane's\n"
          "                     normal\n"
          "\n"
          "visibility:\n"
          "  --min-draft DEG    the draft a die needs in practice: positive drafts below\n"
          "                     it are warned of (default 0.5)\n"
          "  --draft-tol DEG    drafts within +-DEG are zero (vertical walls), below -DEG\n"
          "                     undercuts (default 0.001)\n"
          "  --inward           orient triangle normals against S_u x S_v\n"
          "\n"
          "whole part (mesh; the grid options above apply to one surface):\n",
          f);
    cli_partmesh_help(f);
    fputs("\n"
          "pictures:\n"
          "  --size WxH         picture size in pixels (default 800x600, 64..16384 a side;\n"
          "                     the forming GIF is half of it)\n"
          "  --frames N         frames of the forming GIF (default 24; 0: no GIF; at most 1000)\n"
          "\n"
          "files:\n"
          "  --vtk-ascii        the VTK files in the legacy ASCII form (default BINARY, about\n"
          "                     a third of the size)\n"
          "  --full-csv         vertices.csv and triangles.csv at any size (by default only\n"
          "                     up to 250000 triangles: a 1000x1000 grid makes 500 MB)\n"
          "\n",
          f);
    cli_strain_help(f);
    fputs("\n"
          "  --quiet            no progress lines on standard error and no summary on\n"
          "                     standard output (the files are written all the same)\n"
          "\n"
          "exit status: 0 success, 1 failure of the input or computation, 2 wrong usage\n",
          f);
}

#define MAX_WARNINGS 12
#define MAX_PICTURES 12

typedef struct report_opts {
    const char *path;
    const char *outdir;
    cli_develop_args da;
    int no_transform;
    cli_strain_opts strain;
    double min_draft;
    double draft_tol;
    int dir_given;
    int inward;
    long width, height;
    long frames;
    int vtk_ascii;  /* --vtk-ascii: the VTK files as text (default binary) */
    int full_csv;   /* --full-csv: the CSV tables at any size */
    cli_partmesh_opts po; /* the whole part's loader options (cli_partmesh.h) */
    int part_opt;         /* one of them was given */
} report_opts;

/* Above this many triangles the per-vertex and per-triangle CSV tables (hundreds of MB at
 * 1000 x 1000) are written only with --full-csv: the figures are in the VTK files too. */
#define REPORT_CSV_TRIANGLES_MAX 250000u

typedef struct report {
    report_opts o;
    cli_part part;
    ust_grid grid;
    ust_vec3 lo, hi;          /* the part's bounding box */
    ust_real true_area;
    ust_blank blank;
    ust_material material;
    cli_strain_result strain;
    cli_develop_stats dstats;
    ust_gmap gmap;
    ust_vis_result vis;
    ust_assessment as;
    double ms_tessellate;
    const char *pictures[MAX_PICTURES];
    const char *captions[MAX_PICTURES];
    int picture_count;
    char warnings[MAX_WARNINGS][240];
    int warning_count;
    cli_outset set;
    /* The whole part (whole != 0): its mesh, blank and the pictures not drawn. */
    int whole;
    cli_partmesh pm;
    cli_develop_mesh dm;
    const char *undrawn[MAX_PICTURES];
    int undrawn_count;
    const char *undrawn_why;
    int t0_from_part;         /* the material's t0 is the sheet solid's thickness */
} report;

/* Whether this run writes the CSV tables (see REPORT_CSV_TRIANGLES_MAX). */
static int report_has_csv(const report *r)
{
    size_t t = r->whole ? (size_t)r->pm.mesh.triangle_count : ust_grid_triangle_count(&r->grid);
    return r->o.full_csv || t <= REPORT_CSV_TRIANGLES_MAX;
}


static int join(char *buf, size_t cap, const char *dir, const char *name)
{
    int n = snprintf(buf, cap, "%s/%s", dir, name);
    return (n < 0 || (size_t)n >= cap) ? -1 : 0;
}

static int stage_fail(const char *path, const char *stage)
{
    cli_error("%s: report stopped in stage '%s'", path, stage);
    return CLI_FAIL;
}

/* ---- Options ---------------------------------------------------------------------- */

static int bad_value(void)
{
    fprintf(stderr, "see 'unstamp report --help'\n");
    return CLI_USAGE;
}

static int parse(int argc, char **argv, report_opts *o)
{
    int i, files_only = 0;
    memset(o, 0, sizeof *o);
    o->width = CLI_SIZE_W_DEFAULT;
    o->height = CLI_SIZE_H_DEFAULT;
    o->frames = 24;
    o->min_draft = (double)UST_ASSESS_MIN_DRAFT_DEG;
    o->draft_tol = (double)UST_VIS_DRAFT_TOL_DEG;
    cli_develop_args_init(&o->da);
    cli_strain_opts_default(&o->strain);
    cli_partmesh_opts_init(&o->po);
    o->po.auto_side = 1; /* a sheet solid passes on its mid skin, as in develop */
    for (i = 1; i < argc; i++) {
        int r;
        if (files_only || argv[i][0] != '-' || argv[i][1] == '\0') {
            if (o->path != NULL) {
                return cli_usage_error("report", "one file only ('%s' and '%s')", o->path,
                                       argv[i]);
            }
            o->path = argv[i];
            continue;
        }
        if (cli_flag(argv, i, "--")) {
            files_only = 1;
            continue;
        }
        if (cli_flag(argv, i, "--help") || cli_flag(argv, i, "-h")) {
            usage(stdout);
            return -1;
        }
        if (cli_flag(argv, i, "--no-transform")) {
            o->no_transform = 1;
            continue;
        }
        if (cli_flag(argv, i, "--inward")) {
            o->inward = 1;
            continue;
        }
        if (cli_flag(argv, i, "--vtk-ascii")) {
            o->vtk_ascii = 1;
            continue;
        }
        if (cli_flag(argv, i, "--full-csv")) {
            o->full_csv = 1;
            continue;
        }
        if (strncmp(argv[i], "--direction", 11) == 0 &&
            (argv[i][11] == '\0' || argv[i][11] == '=')) {
            o->dir_given = 1; /* the verdict is along it (cli_develop parses it) */
        }
        if ((r = cli_opt_str(argc, argv, &i, "--out", &o->outdir)) != 0 ||
            (r = cli_opt_real(argc, argv, &i, "--min-draft", &o->min_draft)) != 0 ||
            (r = cli_opt_real(argc, argv, &i, "--draft-tol", &o->draft_tol)) != 0 ||
            (r = cli_opt_long(argc, argv, &i, "--frames", &o->frames)) != 0 ||
            (r = cli_strain_parse(argc, argv, &i, &o->strain)) != 0 ||
            (r = cli_develop_parse_opt(argc, argv, &i, &o->da)) != 0) {
            if (r < 0) {
                return bad_value();
            }
            continue;
        }
        if ((r = cli_opt_size(argc, argv, &i, "report", "--size", &o->width, &o->height)) !=
            0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            continue;
        }
        if ((r = cli_partmesh_parse_opt("report", argc, argv, &i, &o->po)) != 0) {
            if (r != 1) {
                return CLI_USAGE;
            }
            o->part_opt = 1;
            continue;
        }
        return cli_usage_error("report", "unknown option '%s'", argv[i]);
    }
    if (o->da.grid_file != NULL || o->da.json || o->da.svg != NULL || o->da.dxf != NULL ||
        o->da.csv != NULL || o->da.iges != NULL) {
        return cli_usage_error("report", "--grid-file, --json, --svg, --dxf, --csv and --iges "
                                         "belong to 'unstamp develop'; report writes them all");
    }
    if (o->path == NULL) {
        return cli_usage_error("report", "no input file given");
    }
    if (o->part_opt && o->da.surface_de > 0) {
        return cli_usage_error("report", "%s assesses the whole part; --surface picks one "
                               "surface on a grid",
                               o->po.faces != NULL  ? "--faces"
                               : o->po.side != NULL ? "--side"
                                                    : "the part-mesh options");
    }
    if (o->outdir == NULL || o->outdir[0] == '\0') {
        return cli_usage_error("report", "--out DIR is required");
    }
    if (strcmp(o->outdir, "-") == 0) {
        return cli_usage_error("report", "--out needs a folder (the report is several files; "
                                         "the summary goes to standard output anyway)");
    }
    if (o->frames < 0 || o->frames == 1 || o->frames > CLI_FRAMES_MAX) {
        return cli_usage_error("report", "--frames must be 0 or 2..%ld", CLI_FRAMES_MAX);
    }
    if (!(o->min_draft >= 0 && o->min_draft <= 90)) {
        return cli_usage_error("report", "--min-draft must be between 0 and 90 degrees");
    }
    if (!(o->draft_tol >= 0 && o->draft_tol <= 1)) {
        return cli_usage_error("report", "--draft-tol must be between 0 and 1 degree");
    }
    o->da.input = o->path;
    return 0;
}

/* Material utilisation of the blank: in its smallest rectangle when the layout ran,
 * else in its bounding box. */
static double util_of(const report *r)
{
    return r->dstats.have_nest ? (double)r->dstats.nest.min_rect.utilisation
           : r->whole          ? r->dm.utilisation
                               : (double)r->blank.utilisation;
}

/* The blank's size as the verdict gives it (the smallest rectangle when the layout ran,
 * else the bounding rectangle) and its area. */
static void blank_box(const report *r, double *w, double *h, double *area_2d)
{
    if (r->dstats.have_nest) {
        *w = (double)r->dstats.nest.min_rect.width;
        *h = (double)r->dstats.nest.min_rect.height;
    } else if (r->whole) {
        *w = (double)(r->dm.b.bbox_max.x - r->dm.b.bbox_min.x);
        *h = (double)(r->dm.b.bbox_max.y - r->dm.b.bbox_min.y);
    } else {
        *w = (double)(r->blank.bbox_max.x - r->blank.bbox_min.x);
        *h = (double)(r->blank.bbox_max.y - r->blank.bbox_min.y);
    }
    *area_2d = r->whole ? (double)r->dm.b.area_2d : (double)r->blank.area_2d;
}

/* The face id (mesh.tface) of triangle t of the whole part, UST_MESH_NO_FACE without. */
static uint32_t tri_face(const report *r, size_t t)
{
    return r->pm.mesh.tface != NULL && t < r->pm.mesh.triangle_count ? r->pm.mesh.tface[t]
                                                                      : UST_MESH_NO_FACE;
}

/* The name of face id `face` of the whole part: "DE 27" (IGES), "#27" (STEP), or "-"
 * (a mesh file, a triangle of no face). */
static const char *face_name(const report *r, uint32_t face, char *buf, size_t cap)
{
    long label = cli_strain_face_label(&r->strain, face);
    if (label < 0) {
        snprintf(buf, cap, "-");
    } else if (strncmp(r->pm.source, "step", 4) == 0) {
        snprintf(buf, cap, "#%ld", label);
    } else {
        snprintf(buf, cap, "DE %ld", label);
    }
    return buf;
}

/* Where extreme e lies on the whole part: its face, or its triangle without one. */
static const char *extreme_where(const report *r, const ust_strain_extreme *e, char *buf,
                                 size_t cap)
{
    if (face_name(r, e->face, buf, cap)[0] == '-') {
        snprintf(buf, cap, "triangle %zu", e->tri);
    }
    return buf;
}

/* ---- Pictures --------------------------------------------------------------------- */

static int stage_png(cli_env *env, report *r, const ust_image *img, const char *name,
                     const char *caption)
{
    char path[4096];
    cli_file f;
    ust_status st;
    if (join(path, sizeof path, r->o.outdir, name) != 0) {
        cli_error("%s: output path too long", r->o.outdir);
        return CLI_FAIL;
    }
    cli_file_open(&f, path);
    st = cli_png_encode(env, img, &f);
    if (st != UST_OK) {
        cli_file_abort(&f);
        cli_error("%s: cannot encode the image: %s", path, ust_status_str(st));
        return CLI_FAIL;
    }
    if (cli_outset_add(&r->set, &f) != 0) {
        return CLI_FAIL;
    }
    if (r->picture_count < MAX_PICTURES) {
        r->pictures[r->picture_count] = name;
        r->captions[r->picture_count] = caption;
        r->picture_count++;
    }
    return 0;
}

/* The view options `unstamp render` starts from, at the report's size and grid. */
static void view_opts(const report *r, cli_view_opts *vo, long w, long h)
{
    cli_view_opts_default(vo);
    vo->w = w;
    vo->h = h;
    vo->m = (long)r->grid.m;
    vo->n = (long)r->grid.n;
}

/* The scene options of view opts vo for the report's part: its grid, or its mesh. */
static void scene_opts(const report *r, cli_view_opts *vo, ust_scene_opts *so)
{
    if (r->whole) {
        cli_view_scene_opts_mesh(vo, &r->pm.mesh, so);
    } else {
        cli_view_scene_opts(vo, &r->grid, so);
    }
}

static int view_fail(report *r, const char *what, ust_status st, const ust_diag *d)
{
    return cli_view_fail(r->o.path, what, st, d);
}

/* Ends one picture: writes it as `name` if the view `what` drew it (st), else reports the
 * failure; releases the image back to mark mo either way. */
static int picture_done(cli_env *env, report *r, ust_arena_mark mo, ust_status st,
                        const ust_image *img, const ust_diag *d, const char *what,
                        const char *name, const char *caption)
{
    int rc = st == UST_OK ? stage_png(env, r, img, name, caption) : view_fail(r, what, st, d);
    ust_arena_restore(&env->out, mo);
    return rc;
}

static int strain_picture(cli_env *env, report *r, cli_field which, const char *name,
                          const char *caption)
{
    cli_view_opts vo;
    ust_scene_opts so;
    ust_scalar_field sf;
    cli_zone_map zm;
    ust_image img;
    ust_diag d;
    ust_status st;
    ust_arena_mark mo = ust_arena_save(&env->out);
    view_opts(r, &vo, r->o.width, r->o.height);
    scene_opts(r, &vo, &so);
    if (r->o.dir_given) {
        so.punch = r->o.da.opts.direction; /* as `render --view strain --direction` */
    }
    ust_diag_clear(&d);
    st = cli_scene_field(&r->strain.field, &r->strain.verdict, which, false, UST_RAMP_SPECTRUM,
                         &sf, &zm, &env->out);
    if (st == UST_OK && r->whole) {
        st = ust_scene_strain_mesh(&r->pm.mesh, true, &r->dm.b, &sf, &so, &img, &env->out,
                                   &env->scratch, &d);
    } else if (st == UST_OK) {
        st = ust_scene_strain(&r->grid, &r->blank, &sf, &so, &img, &env->out, &env->scratch,
                              &d);
    }
    return picture_done(env, r, mo, st, &img, &d, "strain", name, caption);
}

/* The forming-limit diagram and the Gaussian map: pictures of the strain field and the
 * normals alone, the same on a grid and on a whole part's mesh. */
static int pictures_fld_gauss(cli_env *env, report *r, const ust_scene_opts *sop)
{
    ust_scene_opts so = *sop;
    ust_image img;
    ust_diag d;
    ust_status st;
    ust_arena_mark mo = ust_arena_save(&env->out);
    int rc;
    {
        ust_fld_data fd;
        cli_zone_map zm;
        ust_diag_clear(&d);
        st = cli_scene_fld(&r->strain.field, &r->strain.verdict, &fd, &zm, &env->out);
        if (st == UST_OK) {
            st = ust_scene_fld(&fd, &so, &img, &env->out, &env->scratch, &d);
        }
        rc = picture_done(env, r, mo, st, &img, &d, "fld", "fld.png",
                          "Forming-limit diagram: every triangle's (minor, major) strain, "
                          "the limit curve and the safety margin");
        if (rc != 0) {
            return rc;
        }
    }
    {
        ust_vec3 circle, best;
        cli_scene_gauss_dirs(&r->vis, &circle, &best);
        ust_diag_clear(&d);
        st = ust_scene_gauss(r->gmap.n, r->gmap.count, circle, r->o.da.opts.direction, best,
                             &so, &img, &env->out, &env->scratch, &d);
        rc = picture_done(env, r, mo, st, &img, &d, "gauss", "gauss.png",
                          "Gaussian map of the triangle normals, the punch direction and "
                          "the best direction");
        if (rc != 0) {
            return rc;
        }
    }

    return 0;
}

static int pictures(cli_env *env, report *r)
{
    cli_view_opts vo;
    ust_scene_opts so;
    ust_image img;
    ust_diag d;
    ust_status st;
    ust_arena_mark mo = ust_arena_save(&env->out);
    int rc;

    view_opts(r, &vo, r->o.width, r->o.height);
    scene_opts(r, &vo, &so);
    if (r->o.dir_given) {
        so.punch = r->o.da.opts.direction; /* the part seen from the side the punch meets */
    }
    ust_diag_clear(&d);
    st = r->whole ? ust_scene_part_mesh(&r->pm.mesh, &so, &img, &env->out, &env->scratch, &d)
                  : ust_scene_part(&r->grid, &so, &img, &env->out, &env->scratch, &d);
    rc = picture_done(env, r, mo, st, &img, &d, "part", "part.png",
                      r->whole ? "The part: its shaded mesh, box size"
                               : "The part: shaded surface with its parameter grid, box size");
    if (rc != 0) {
        return rc;
    }

    ust_diag_clear(&d);
    st = r->whole ? ust_scene_blank_mesh(&r->dm.b, &r->pm.mesh, true, r->o.da.opts.direction,
                                         true, &so, &img, &env->out, &env->scratch, &d)
                  : ust_scene_blank(&r->blank, &r->grid, r->o.da.opts.direction, true, &so, &img,
                                    &env->out, &env->scratch, &d);
    rc = picture_done(env, r, mo, st, &img, &d, "blank", "blank.png",
                      r->whole ? "The developed blank over the part's footprint: its "
                                 "triangles, outline and holes, size"
                               : "The developed blank over the part's footprint: mapped grid, "
                                 "trim line, start points, size");
    if (rc != 0) {
        return rc;
    }

    if (r->dstats.have_nest) {
        ust_diag_clear(&d);
        st = r->whole ? ust_scene_strip_mesh(&r->dm.b, &r->pm.mesh, &r->dstats.nest.best, 3,
                                             &so, &img, &env->out, &env->scratch, &d)
                      : ust_scene_strip(&r->blank, &r->dstats.nest.best, 3, &so, &img,
                                        &env->out, &env->scratch, &d);
        rc = picture_done(env, r, mo, st, &img, &d, "strip", "strip.png",
                          "The strip layout of a blanking die: placed blanks, pitch, strip "
                          "width and bridge");
        if (rc != 0) {
            return rc;
        }
    }

    if (strain_picture(env, r, CLI_FIELD_MAJOR, "strain_major.png",
                       "Major strain (true) on the part and on the blank") != 0 ||
        strain_picture(env, r, CLI_FIELD_MINOR, "strain_minor.png",
                       "Minor strain (true) on the part and on the blank") != 0 ||
        strain_picture(env, r, CLI_FIELD_THINNING, "thinning.png",
                       "Thinning 1 - t/t0 on the part and on the blank") != 0 ||
        strain_picture(env, r, CLI_FIELD_ZONE, "zones.png",
                       "Formability zones on the part and on the blank") != 0) {
        return CLI_FAIL;
    }

    if ((rc = pictures_fld_gauss(env, r, &so)) != 0) {
        return rc;
    }

    vo.transparent = 1;
    scene_opts(r, &vo, &so);
    ust_diag_clear(&d);
    st = r->whole ? ust_scene_dieset_mesh(&r->pm.mesh, &vo.dims, &so, &img, &env->out,
                                          &env->scratch, &d)
                  : ust_scene_dieset(&r->grid, &vo.dims, &so, &img, &env->out, &env->scratch,
                                     &d);
    return picture_done(env, r, mo, st, &img, &d, "dieset", "dieset.png",
                        "The press-forming die set sized from the part");
}

/* The forming sequence as `unstamp animate --gif-only` draws it, at half the size. */
static int forming_gif(cli_env *env, report *r)
{
    static char caption[96];
    ust_arena_mark mo = ust_arena_save(&env->out);
    cli_view_opts vo;
    ust_scene_opts so;
    cli_forming fm;
    cli_anim_opts ao;
    cli_file f;
    char path[4096];
    ust_diag d;
    ust_status st;
    int rc;
    if (join(path, sizeof path, r->o.outdir, "forming.gif") != 0) {
        cli_error("%s: output path too long", r->o.outdir);
        return CLI_FAIL;
    }
    view_opts(r, &vo, r->o.width / 2, r->o.height / 2);
    scene_opts(r, &vo, &so);
    ust_diag_clear(&d);
    st = r->whole ? cli_forming_init_mesh(&fm, &r->pm.mesh, CLI_START_BLANK, &r->dm.b,
                                          &env->out, &d)
                  : cli_forming_init(&fm, &r->grid, &r->part.surface, CLI_START_BLANK,
                                     &r->blank, &env->out, &d);
    if (st != UST_OK) {
        ust_arena_restore(&env->out, mo);
        return view_fail(r, "forming", st, &d);
    }
    cli_anim_opts_default(&ao);
    ao.frames = r->o.frames;
    ao.progress = 0;
    cli_file_open(&f, path);
    rc = cli_anim_run(env, r->o.path, &fm, &vo.dims, &so, &ao, &f);
    ust_arena_restore(&env->out, mo);
    if (rc != 0 || cli_outset_add(&r->set, &f) != 0) {
        return CLI_FAIL;
    }
    snprintf(caption, sizeof caption,
             "The forming sequence: the blank drawn into the die (%ld frames)", r->o.frames);
    if (r->picture_count < MAX_PICTURES) {
        r->pictures[r->picture_count] = "forming.gif";
        r->captions[r->picture_count] = caption;
        r->picture_count++;
    }
    return 0;
}

/* ---- Warnings --------------------------------------------------------------------- */

static const ust_iges_surface_info *chosen_info(const report *r)
{
    const ust_iges *doc = (const ust_iges *)r->part.doc;
    return doc != NULL ? ust_iges_surface_find(doc, r->part.de) : NULL;
}

/* The verdict (the core's ust_assess) and its warnings in plain words. */
static int find_warnings(report *r)
{
    const ust_iges_surface_info *si = chosen_info(r);
    ust_assess_input in;
    ust_assess_policy pol;
    ust_diag d;
    unsigned k;
    memset(&in, 0, sizeof in);
    in.vis = &r->vis;
    in.gmap = &r->gmap;
    in.direction_given = r->o.dir_given != 0;
    in.blank = r->whole ? NULL : &r->blank;
    in.mesh_blank = r->whole ? &r->dm.b : NULL;
    in.true_area = r->true_area;
    in.trimmed = si != NULL && si->trimmed;
    in.trimmed_de = si != NULL ? si->de : 0;
    in.field = &r->strain.field;
    in.verdict = &r->strain.verdict;
    ust_assess_policy_default(&pol);
    pol.min_draft_deg = (ust_real)r->o.min_draft;
    pol.draft_tol_deg = (ust_real)r->o.draft_tol;
    ust_diag_clear(&d);
    if (ust_assess(&in, &pol, &r->as, &d) != UST_OK) {
        cli_error_diag(r->o.path, &d);
        return CLI_FAIL;
    }
    for (k = 0; k < r->as.warning_count && r->warning_count < MAX_WARNINGS; k++) {
        (r->whole ? cli_assess_warning_text_mesh : cli_assess_warning_text)(
            &r->as, &r->as.warnings[k], r->warnings[r->warning_count], sizeof r->warnings[0]);
        r->warning_count++;
    }
    return 0;
}

/* ---- Text summary ----------------------------------------------------------------- */

/* x, with values that print as zero at `prec` decimals printed as 0 (not -0.0000). */
static double nz(double x, int prec)
{
    return cli_nz(x, prec);
}

static const char *zone_words(ust_zone z)
{
    static const char *const words[UST_ZONE_COUNT] = {
        "split", "risk of split", "safe", "insufficient stretch", "compression",
        "wrinkling tendency", "invalid", "pure shear (area kept)"};
    return (unsigned)z < UST_ZONE_COUNT ? words[z] : "?";
}

static const char *verdict_words(const report *r)
{
    const char *w = cli_strain_verdict_word(&r->strain);
    if (strcmp(w, "split") == 0) {
        return "split predicted";
    }
    if (strcmp(w, "risk") == 0) {
        return "risk of split (within the safety margin)";
    }
    return "no split predicted";
}

static void text_surfaces(const report *r, cli_file *f)
{
    const ust_iges *doc = (const ust_iges *)r->part.doc;
    uint32_t i, shown = 0, usable = 0;
    if (doc == NULL) {
        return;
    }
    for (i = 0; i < doc->surface_count; i++) {
        usable += doc->surfaces[i].status == UST_OK;
    }
    cli_file_printf(f, "  surfaces    %u in the file, %u usable:\n", (unsigned)doc->surface_count,
                    (unsigned)usable);
    for (i = 0; i < doc->surface_count; i++) {
        const ust_iges_surface_info *s = &doc->surfaces[i];
        int chosen = s->de == r->part.de;
        if (shown >= 8 && !chosen) {
            continue;
        }
        shown++;
        cli_file_printf(f, "    %s DE %-5u type %u", chosen ? "*" : " ", (unsigned)s->de,
                        (unsigned)s->type);
        if (s->type != 128) {
            cli_file_printf(f, " on DE %u (type %u)", (unsigned)s->base_de,
                            (unsigned)s->base_type);
        }
        if (s->area_mm2 > 0) {
            cli_file_printf(f, ", about %.6g mm^2", s->area_mm2);
        }
        cli_file_printf(f, "%s%s\n", s->trimmed ? ", trimmed" : "",
                        s->status == UST_OK          ? ""
                        : s->status == UST_EUNSUP    ? ", not usable (base not entity 128)"
                                                     : ", DEFECTIVE");
    }
    if (shown < doc->surface_count) {
        cli_file_printf(f, "      ... and %u more ('unstamp info FILE' lists them all)\n",
                        (unsigned)(doc->surface_count - shown));
    }
}

/* `text` with the spaces inside parentheses made non-breaking ('\1') for wrapped(). */
static void keep_parens(char *text)
{
    int depth = 0;
    for (; *text != '\0'; text++) {
        depth += *text == '(' ? 1 : (*text == ')' ? -1 : 0);
        if (depth > 0 && *text == ' ') {
            *text = '\1';
        }
    }
}

/* Text after `lead` (which ends at column `col`), wrapped at spaces to 79 columns. */
static void wrapped(cli_file *f, const char *lead, size_t col, const char *text)
{
    size_t at = strlen(lead);
    cli_file_printf(f, "%s", lead);
    while (*text != '\0') {
        const char *sp = strchr(text, ' ');
        size_t n = sp != NULL ? (size_t)(sp - text) : strlen(text);
        if (at > col && at + 1 + n > 79) {
            cli_file_printf(f, "\n%*s", (int)col, "");
            at = col;
        } else if (at > col) {
            cli_file_printf(f, " ");
            at++;
        }
        {
            /* '\1' is a space that does not break (inside a direction's parentheses). */
            size_t c;
            for (c = 0; c < n; c++) {
                cli_file_write(f, text[c] == '\1' ? " " : &text[c], 1);
            }
        }
        at += n;
        text += n;
        while (*text == ' ') {
            text++;
        }
    }
    cli_file_printf(f, "\n");
}

/* "safe 47.3%, compression 47.1%, ..." after a label of width `col`, wrapped at 79
 * columns, then `tail`. */
static void zones_list(cli_file *f, const ust_strain_verdict *v, size_t col, const char *tail)
{
    size_t at = col;
    int z, first = 1;
    for (z = 0; z < UST_ZONE_COUNT; z++) {
        char item[64];
        size_t n;
        if (v->count[z] == 0) {
            continue;
        }
        n = (size_t)snprintf(item, sizeof item, "%s %.1f%%", zone_words((ust_zone)z),
                             100.0 * (double)v->area_fraction[z]);
        if (!first && at + 2 + n > 79) {
            cli_file_printf(f, ",\n%*s", (int)col, "");
            at = col;
        } else if (!first) {
            cli_file_printf(f, ", ");
            at += 2;
        }
        cli_file_printf(f, "%s", item);
        at += n;
        first = 0;
    }
    if (first) {
        cli_file_printf(f, "(none)");
        at += 6;
    }
    if (at + 1 + strlen(tail) > 79) {
        cli_file_printf(f, "\n%*s%s\n", (int)col, "", tail);
    } else {
        cli_file_printf(f, " %s\n", tail);
    }
}

/* The title and the Verdict section. */
static void text_verdict(const report *r, cli_file *f)
{
    const ust_strain_verdict *v = &r->strain.verdict;
    double bw, bh, area_2d;
    const char *name = strrchr(r->o.path, '/');
    blank_box(r, &bw, &bh, &area_2d);
    name = name != NULL ? name + 1 : r->o.path;
    cli_file_printf(f, "unstamp %s press-forming report: %s\n", UST_VERSION_STRING, name);
    cli_file_printf(f, "=========================================================="
                       "=====================\n\n");

    cli_file_printf(f, "Verdict\n");
    {
        char line[400];
        cli_assess_stamp_text(&r->as, line, sizeof line);
        keep_parens(line);
        wrapped(f, "  stampable     ", 16, line);
    }
    cli_file_printf(f, "  formability   %s: %s; worst at %.0f%% of the limit (%s)\n",
                    cli_strain_verdict_word(&r->strain), verdict_words(r),
                    100.0 * (double)v->worst_ratio, r->material.name);
    cli_file_printf(f, "  zones         ");
    zones_list(f, v, 16, "of the area");
    cli_file_printf(f, "  blank         %.1f x %.1f mm, %.0f mm^2, material utilisation "
                       "%.1f%%\n",
                    bw, bh, area_2d, 100.0 * util_of(r));
    if (r->dstats.have_nest) {
        const ust_strip *sl = &r->dstats.nest.best;
        cli_file_printf(f, "  strip         %d row%s, pitch %.1f mm, width %.1f mm: utilisation "
                           "%.1f%%\n", sl->rows, sl->rows == 1 ? "" : "s",
                        (double)sl->pitch_mm, (double)sl->width_mm,
                        100.0 * (double)sl->utilisation);
    }
    {
        char line[200];
        cli_assess_thinning_text(&r->as, line, sizeof line);
        wrapped(f, "  thinning      ", 16, line);
    }
    if (r->warning_count == 0) {
        cli_file_printf(f, "  warnings      none\n\n");
    } else {
        cli_file_printf(f, "  warnings      %d (below): the figures need care\n\n",
                        r->warning_count);
    }
}

/* The area conservation table of the Blank section (thesis Table 1): the grid's size or
 * the mesh's triangles, the areas, their difference, the time, the per-triangle error. */
static void text_table1(const report *r, cli_file *f, double a3, double a2, double diff_pct,
                        double p99, double emax)
{
    char g[24];
    cli_file_printf(f, "  area conservation (thesis Table 1)\n");
    cli_file_printf(f, "    %-11s %14s %14s %12s %9s\n", r->whole ? "mesh" : "grid",
                    "3D area mm^2", "2D area mm^2", "difference", "time s");
    if (r->whole) {
        snprintf(g, sizeof g, "%lu tri", (unsigned long)r->dm.b.triangle_count);
    } else {
        snprintf(g, sizeof g, "%u x %u", (unsigned)r->grid.m, (unsigned)r->grid.n);
    }
    cli_file_printf(f, "    %-11s %14.2f %14.2f %11.5f%% %9.3f\n", g, a3, a2, nz(diff_pct, 5),
                    r->dstats.time_ms / 1000.0);
    cli_file_printf(f, "    per triangle |A2/A3 - 1|: 99th percentile %.3f%%, largest %.3f%%\n\n",
                    100.0 * p99, 100.0 * emax);
}

/* The smallest rectangle and the strip layout lines of the Blank section. */
static void text_nest(const report *r, cli_file *f)
{
    if (!r->dstats.have_nest) {
        return;
    }
    {
        const ust_min_rect *mr = &r->dstats.nest.min_rect;
        const ust_strip *sl = &r->dstats.nest.best;
        cli_file_printf(f, "  smallest    %.1f x %.1f mm rectangle at %.1f deg (smallest sheet)\n",
                        (double)mr->width, (double)mr->height, (double)mr->angle_deg);
        cli_file_printf(f, "  strip       %d row%s at %.1f deg, pitch %.1f mm, width %.1f mm\n",
                        sl->rows, sl->rows == 1 ? "" : "s", (double)sl->angle_deg,
                        (double)sl->pitch_mm, (double)sl->width_mm);
        cli_file_printf(f, "              bridge %.2f mm, utilisation %.1f%% of strip%s\n",
                        (double)sl->bridge, 100.0 * (double)sl->utilisation,
                        sl->rows == 1 ? "" : "; row 2 turned 180 deg");
    }
}

/* One row of Table 2: the maximum and the minimum with where they lie. */
static void extreme_row(const report *r, cli_file *f, const char *name,
                        const ust_strain_extreme *mx, const ust_strain_extreme *mn,
                        double scale, int prec)
{
    char a[48], b[48];
    if (mx->tri == SIZE_MAX) {
        cli_file_printf(f, "    %-18s %9s\n", name, "-");
        return;
    }
    if (!r->whole) {
        cli_file_printf(f, "    %-18s %9.*f  (%.3f, %.3f)  %9.*f  (%.3f, %.3f)\n", name, prec,
                        nz(scale * (double)mx->value, prec), (double)mx->u, (double)mx->v, prec,
                        nz(scale * (double)mn->value, prec), (double)mn->u, (double)mn->v);
        return;
    }
    cli_file_printf(f, "    %-18s %9.*f  %-14s  %9.*f  %s\n", name, prec,
                    nz(scale * (double)mx->value, prec), extreme_where(r, mx, a, sizeof a), prec,
                    nz(scale * (double)mn->value, prec), extreme_where(r, mn, b, sizeof b));
}

/* The Strains section up to the verdict (Table 2 with where each extreme lies: (u, v)
 * on a grid, the face on a whole part). */
static void text_strains(const report *r, cli_file *f)
{
    const ust_strain_stats *s = &r->strain.field.stats;
    const ust_strain_verdict *v = &r->strain.verdict;
    cli_file_printf(f, "Strains (true strains; %s, t0 %.2f mm, n %.3f; FLD0 %.1f%%, margin "
                       "%.0f%%)\n",
                    r->material.name, (double)r->material.thickness_mm, (double)r->material.n,
                    100.0 * (double)v->flc.fld0, 100.0 * r->o.strain.margin);
    if (r->t0_from_part) {
        cli_file_printf(f, "  t0          the sheet solid's thickness (--thickness sets "
                           "another)\n");
    }
    cli_file_printf(f, "  strain extremes (thesis Table 2)\n");
    cli_file_printf(f, "    %-18s %9s  %-14s  %9s  %s\n", "", "maximum", r->whole ? "on" : "at (u, v)",
                    "minimum", r->whole ? "on" : "at (u, v)");
    extreme_row(r, f, "major", &s->major_max, &s->major_min, 1.0, 4);
    extreme_row(r, f, "minor", &s->minor_max, &s->minor_min, 1.0, 4);
    extreme_row(r, f, "average (e1+e2)/2", &s->average_max, &s->average_min, 1.0, 4);
    extreme_row(r, f, "equivalent", &s->equivalent_max, &s->equivalent_min, 1.0, 4);
    extreme_row(r, f, "thinning %", &s->thinning_max, &s->thinning_min, 100.0, 2);
    if (s->thinning_max.tri != SIZE_MAX) {
        double t0 = (double)r->material.thickness_mm;
        cli_file_printf(f, "  thickness   %.3f to %.3f mm (t0 %.2f mm); mean equivalent strain "
                           "%.4f\n",
                        t0 * (1.0 - (double)s->thinning_max.value),
                        t0 * (1.0 - (double)s->thinning_min.value), t0,
                        (double)s->equivalent_mean);
    }
    cli_file_printf(f, "  zones       ");
    zones_list(f, v, 14, "of the part area");
    cli_file_printf(f, "  verdict     %s: %s (worst triangle at %.0f%% of the limit)\n",
                    cli_strain_verdict_word(&r->strain), verdict_words(r),
                    100.0 * (double)v->worst_ratio);
}

/* Part, Blank and Strains of one surface on its grid. */
static void text_grid(const report *r, cli_file *f)
{
    const ust_blank *b = &r->blank;
    const ust_strain_verdict *v = &r->strain.verdict;
    double bw = (double)(b->bbox_max.x - b->bbox_min.x);
    double bh = (double)(b->bbox_max.y - b->bbox_min.y);
    if (r->dstats.have_nest) {
        /* As in the Verdict (the smallest rectangle's size). */
        bw = (double)r->dstats.nest.min_rect.width;
        bh = (double)r->dstats.nest.min_rect.height;
    }
    cli_file_printf(f, "Part\n  file        %s\n  system      %s\n  units       %s (converted "
                       "to mm)\n",
                    r->o.path, r->part.system[0] != '\0' ? r->part.system : "(unspecified)",
                    r->part.units);
    cli_file_printf(f, "  size        %.1f x %.1f x %.1f mm (bounding box, x y z)\n",
                    (double)(r->hi.x - r->lo.x), (double)(r->hi.y - r->lo.y),
                    (double)(r->hi.z - r->lo.z));
    text_surfaces(r, f);
    {
        char lead[64], why[sizeof r->part.why + 8];
        snprintf(lead, sizeof lead, "  surface     DE %u (type %u):", (unsigned)r->part.de,
                 (unsigned)r->part.entity_type);
        snprintf(why, sizeof why, "%s", r->part.why);
        wrapped(f, lead, 14, why);
    }
    cli_file_printf(f, "  NURBS       degree %d x %d, %d x %d control points%s\n",
                    r->part.surface.degree_u, r->part.surface.degree_v, r->part.surface.count_u,
                    r->part.surface.count_v, r->part.surface.rational ? ", rational" : "");
    cli_file_printf(f, "  grid        %u x %u vertices (%zu triangles)\n", (unsigned)r->grid.m,
                    (unsigned)r->grid.n, ust_grid_triangle_count(&r->grid));
    cli_file_printf(f, "  area        %.2f mm^2 true surface; %.2f on the grid (%+.4f%%)\n\n",
                    (double)r->true_area, (double)b->area_3d,
                    r->true_area > 0 ? nz(100.0 * ((double)b->area_3d - (double)r->true_area) /
                                              (double)r->true_area, 4)
                                     : 0.0);

    cli_file_printf(f, "Blank (%s method%s)\n", ust_develop_method_name(b->method),
                    b->fallback ? ", after the thesis method failed" : "");
    cli_file_printf(f, "  outline     %.1f x %.1f mm bounding rectangle (axis-aligned)\n",
                    bw, bh);
    text_nest(r, f);
    cli_file_printf(f, "  perimeter   %.1f mm (the trim line; %zu points)\n",
                    (double)b->perimeter, b->outline_count);
    cli_file_printf(f, "  area        %.2f mm^2; utilisation %.1f%% of the %s rectangle\n",
                    (double)b->area_2d, 100.0 * util_of(r),
                    r->dstats.have_nest ? "smallest" : "bounding");
    cli_file_printf(f, "  start       %zu start point%s; %zu flipped triangles\n", b->start_count,
                    b->start_count == 1 ? "" : "s", b->flipped_triangles);
    text_table1(r, f, (double)b->area_3d, (double)b->area_2d, (double)b->area_diff_pct,
                (double)b->tri_err_p99, (double)b->tri_err_max);

    text_strains(r, f);
    cli_file_printf(f, "  worst       triangle %zu at u %.3f v %.3f: major %.4f, minor %.4f\n\n",
                    v->worst_tri, (double)v->worst_u, (double)v->worst_v,
                    nz((double)v->worst_major, 4), nz((double)v->worst_minor, 4));

}

/* Visibility, Warnings and the closing note. */
static void text_visibility(const report *r, cli_file *f)
{
    const ust_vis_result *vr = &r->vis;
    int k;
    cli_file_printf(f, "Visibility (%zu triangle normals; zero draft within +-%.3g deg)\n",
                    r->gmap.count, (double)vr->draft_tol_deg);
    cli_file_printf(f, "  one punch direction stamps it: %s\n",
                    vr->cls == UST_VIS_STAMPABLE ? "yes"
                    : vr->cls == UST_VIS_WEAKLY  ? "yes, with walls of zero draft (draw die)"
                                                 : "no");
    if (vr->has_feasible) {
        cli_file_printf(f, "  feasible direction (%.4f, %.4f, %.4f), the normals' side\n"
                           "    (its opposite from the other side): minimum draft %.2f deg,\n"
                           "    zero draft on %.1f%% of the area\n",
                        nz((double)vr->feasible.direction.x, 4),
                        nz((double)vr->feasible.direction.y, 4),
                        nz((double)vr->feasible.direction.z, 4),
                        nz((double)vr->feasible.min_draft_deg, 2),
                        100.0 * (double)vr->feasible.zero_fraction);
    }
    if (vr->hemi.hemispherical) {
        cli_file_printf(f, "  feasible punch direction (%.4f, %.4f, %.4f), minimum draft "
                           "%.2f deg\n",
                        nz((double)vr->hemi.direction.x, 4), nz((double)vr->hemi.direction.y, 4),
                        nz((double)vr->hemi.direction.z, 4),
                        (double)vr->hemi.direction_min_draft_deg);
    }
    if (vr->has_best) {
        cli_file_printf(f, "  best direction (%.4f, %.4f, %.4f), minimum draft %.2f deg\n",
                        nz((double)vr->best.direction.x, 4), nz((double)vr->best.direction.y, 4),
                        nz((double)vr->best.direction.z, 4), (double)vr->best.min_draft_deg);
    }
    cli_file_printf(f, "  given direction (%.4f, %.4f, %.4f)%s:\n    the punch meets %s; "
                       "minimum draft %.2f deg;\n    undercut (< -%.3g deg): %zu triangles, "
                       "%.1f mm^2;\n    zero draft: %zu triangles, %.1f%% of the area\n",
                    nz((double)vr->along.direction.x, 4), nz((double)vr->along.direction.y, 4),
                    nz((double)vr->along.direction.z, 4),
                    r->o.dir_given ? " (--direction)" : " (default)",
                    vr->punch_side == UST_VIS_SIDE_OPPOSITE ? "the side opposite the normals"
                                                            : "the normals' side",
                    nz((double)vr->along.min_draft_deg, 2), (double)vr->draft_tol_deg,
                    vr->along.undercut_count, (double)vr->along.undercut_area,
                    vr->along.zero_count, 100.0 * (double)vr->along.zero_fraction);
    if (r->whole) {
        char fn[48];
        uint32_t t = r->gmap.src[vr->along.worst];
        if (face_name(r, tri_face(r, t), fn, sizeof fn)[0] != '-') {
            cli_file_printf(f, "    the smallest draft is on face %s (triangle %lu)\n", fn,
                            (unsigned long)t);
        } else {
            cli_file_printf(f, "    the smallest draft is on triangle %lu\n", (unsigned long)t);
        }
    }
    cli_file_printf(f, "\n");

    if (r->undrawn_count > 0) {
        /* No picture is left out silently. */
        char line[600];
        size_t n = 0;
        cli_file_printf(f, "Pictures\n");
        line[0] = '\0';
        for (k = 0; k < r->picture_count && n + 40 < sizeof line; k++) {
            n += (size_t)snprintf(line + n, sizeof line - n, "%s%s", k > 0 ? " " : "",
                                  r->pictures[k]);
        }
        wrapped(f, "  drawn       ", 14, r->picture_count > 0 ? line : "none");
        n = 0;
        line[0] = '\0';
        for (k = 0; k < r->undrawn_count && n + 40 < sizeof line; k++) {
            n += (size_t)snprintf(line + n, sizeof line - n, "%s%s", k > 0 ? " " : "",
                                  r->undrawn[k]);
        }
        wrapped(f, "  not drawn   ", 14, line);
        snprintf(line, sizeof line, "(%s)", r->undrawn_why != NULL ? r->undrawn_why : "");
        wrapped(f, "              ", 14, line);
        cli_file_printf(f, "\n");
    }
    cli_file_printf(f, "Warnings\n");
    if (r->warning_count == 0) {
        cli_file_printf(f, "  - none\n");
    }
    for (k = 0; k < r->warning_count; k++) {
        char w[sizeof r->warnings[0]];
        memcpy(w, r->warnings[k], sizeof w);
        keep_parens(w);
        wrapped(f, "  - ", 4, w);
    }
    cli_file_printf(f, "\nThe strain verdict is a geometric estimate from an area-conserving "
                       "blank, not a\nfinite-element simulation (thesis 6.4).\n");
}

/* ---- The whole part: text --------------------------------------------------------- */

/* The total length of the hole loops of the blank (mm). */
static double holes_length(const ust_mesh_blank *b)
{
    double len = 0;
    uint32_t k, i;
    for (k = 0; k < b->loop_count; k++) {
        uint32_t a = b->loop_start[k], e = b->loop_start[k + 1];
        if (!b->loop_hole[k] || e - a < 2) {
            continue;
        }
        for (i = a; i < e; i++) {
            const ust_vec2 *p = &b->pos[b->loop_vertex[i]];
            const ust_vec2 *q = &b->pos[b->loop_vertex[i + 1 < e ? i + 1 : a]];
            len += hypot((double)(q->x - p->x), (double)(q->y - p->y));
        }
    }
    return len;
}

/* What the input was, in words. */
static const char *source_words(const cli_partmesh *p)
{
    if (strcmp(p->source, "iges-faces") == 0) {
        return "an IGES file";
    }
    if (strcmp(p->source, "step-faces") == 0) {
        return "a STEP file";
    }
    if (strcmp(p->source, "iges-surface") == 0) {
        return "one IGES surface on its grid";
    }
    return "a mesh file";
}

/* The area of face k in the tables: inside its trim loops where known, else (and on a
 * sheet solid's skin, whose faces are not the skin's) of its triangles. */
static double face_area(const report *r, unsigned k)
{
    const cli_partmesh *p = &r->pm;
    if (p->side == NULL && p->face[k].trimmed_area_mm2 > 0) {
        return p->face[k].trimmed_area_mm2;
    }
    return (double)r->strain.face_stat[k].area_part;
}

#define REPORT_FACE_ROWS 40 /* faces listed in report.txt (report.json lists all) */

/* The per-face table: DE (or #id), kind, area, triangles, the largest equivalent strain
 * and the zone of its triangle, the face's worst share of the forming limit. */
static void text_faces(const report *r, cli_file *f)
{
    const cli_partmesh *p = &r->pm;
    const ust_strain_verdict *v = &r->strain.verdict;
    unsigned k, shown = 0, empty = 0, more = 0;
    if (r->strain.face_stat == NULL || p->faces == 0) {
        cli_file_printf(f, "Faces\n  none: a mesh file is one surface of triangles (the "
                           "extremes name triangles)\n\n");
        return;
    }
    cli_file_printf(f, "Faces (%u: each one's largest equivalent strain, its zone, worst FLC "
                       "share)\n", p->faces);
    cli_file_printf(f, "    %-8s %-10s %10s %7s %8s  %-20s %4s\n", "face", "kind", "area mm^2",
                    "tri", "max eqv", "zone there", "FLC");
    for (k = 0; k < r->strain.face_count && k < p->faces; k++) {
        const ust_strain_face_stat *fs = &r->strain.face_stat[k];
        double area = face_area(r, k);
        char fn[48];
        if (fs->triangles == 0) {
            empty++;
            continue;
        }
        if (shown >= REPORT_FACE_ROWS) {
            more++;
            continue;
        }
        shown++;
        cli_file_printf(f, "    %-8s %-10s %10.2f %7zu", face_name(r, k, fn, sizeof fn),
                        ust_face_kind_name(p->face[k].kind), area, fs->triangles);
        if (fs->equivalent_max.tri != SIZE_MAX) {
            cli_file_printf(f, " %8.4f  %-20s", nz((double)fs->equivalent_max.value, 4),
                            ust_zone_name((ust_zone)v->zone[fs->equivalent_max.tri]));
        } else {
            cli_file_printf(f, " %8s  %-20s", "-", "-");
        }
        if (fs->worst_tri != SIZE_MAX) {
            cli_file_printf(f, " %3.0f%%\n", 100.0 * (double)fs->worst_ratio);
        } else {
            cli_file_printf(f, " %4s\n", "-");
        }
    }
    if (more > 0) {
        cli_file_printf(f, "    ... and %u more (report.json part.face_table lists them all)\n",
                        more);
    }
    if (empty > 0) {
        cli_file_printf(f, "    (%u face%s of the file not in the mesh%s)\n", empty,
                        empty == 1 ? "" : "s",
                        p->side != NULL ? ": the other skin and the sheet's edges" : "");
    }
    cli_file_printf(f, "    (area: %s)\n\n",
                    p->side != NULL ? "of the skin's triangles on the face"
                                    : "inside the face's trim loops where known, else on "
                                      "the mesh");
}

/* Part, Faces, Blank and Strains of the whole part. */
static void text_whole(const report *r, cli_file *f)
{
    const cli_partmesh *p = &r->pm;
    const ust_mesh_blank *b = &r->dm.b;
    const ust_strain_verdict *v = &r->strain.verdict;
    double holes = holes_length(b);
    char fn[48];
    cli_file_printf(f, "Part (the whole part)\n  file        %s\n", r->o.path);
    cli_file_printf(f, "  input       %s", source_words(p));
    if (p->faces > 0) {
        cli_file_printf(f, ": %u face%s stitched", p->faces, p->faces == 1 ? "" : "s");
    }
    cli_file_printf(f, "; %lu component%s\n", (unsigned long)p->components,
                    p->components == 1 ? "" : "s");
    if (p->side != NULL) {
        cli_file_printf(f, "  sheet       a sheet solid %.3f mm thick: its %s skin is assessed\n",
                        p->thickness, p->side);
    }
    cli_file_printf(f, "  size        %.1f x %.1f x %.1f mm (bounding box, x y z)\n",
                    (double)(r->hi.x - r->lo.x), (double)(r->hi.y - r->lo.y),
                    (double)(r->hi.z - r->lo.z));
    cli_file_printf(f, "  mesh        %lu vertices, %lu triangles", (unsigned long)p->mesh.vertex_count,
                    (unsigned long)p->mesh.triangle_count);
    if (p->chord == p->chord) {
        cli_file_printf(f, "; chordal error %.3g mm", nz(p->chord, 6));
    }
    cli_file_printf(f, "\n");
    if (r->true_area > 0) {
        cli_file_printf(f, "  area        %.2f mm^2 of the faces; %.2f on the mesh (%+.4f%%)\n",
                        (double)r->true_area, (double)b->area_3d,
                        nz(100.0 * ((double)b->area_3d - (double)r->true_area) /
                               (double)r->true_area, 4));
    } else {
        cli_file_printf(f, "  area        %.2f mm^2 on the mesh\n", (double)b->area_3d);
    }
    {
        /* What the loader repaired (the welding of faces' shared edges is the stitching
         * itself: named for a mesh file only). */
        char line[240];
        size_t n = 0;
        unsigned long w = p->faces == 0 ? (unsigned long)p->welded : 0;
        line[0] = '\0';
        if (w > 0) {
            n += (size_t)snprintf(line + n, sizeof line - n, "%lu vertices welded", w);
        }
        if (p->degenerate + p->duplicate > 0) {
            n += (size_t)snprintf(line + n, sizeof line - n, "%s%lu degenerate and %lu duplicate "
                                  "triangles removed", n > 0 ? ", " : "",
                                  (unsigned long)p->degenerate, (unsigned long)p->duplicate);
        }
        if (p->flipped > 0) {
            (void)snprintf(line + n, sizeof line - n, "%s%lu triangles turned to one "
                           "orientation", n > 0 ? ", " : "", (unsigned long)p->flipped);
        }
        if (line[0] != '\0') {
            wrapped(f, "  repairs     ", 14, line);
        }
    }
    cli_file_printf(f, "\n");
    text_faces(r, f);

    cli_file_printf(f, "Blank (%s method: the fold-free development of the whole mesh)\n",
                    ust_develop_method_name(r->o.da.opts.method));
    cli_file_printf(f, "  pieces      %lu component%s, %lu hole%s%s\n",
                    (unsigned long)b->components, b->components == 1 ? "" : "s",
                    (unsigned long)b->holes, b->holes == 1 ? "" : "s",
                    b->holes > 0 ? " (cut as holes: layer HOLES of blank.dxf)" : "");
    cli_file_printf(f, "  outline     %.1f x %.1f mm bounding rectangle (axis-aligned)\n",
                    (double)(b->bbox_max.x - b->bbox_min.x),
                    (double)(b->bbox_max.y - b->bbox_min.y));
    text_nest(r, f);
    cli_file_printf(f, "  perimeter   %.1f mm (the trim line", r->dm.perimeter);
    if (b->holes > 0) {
        cli_file_printf(f, "; the holes %.1f mm more", holes);
    }
    cli_file_printf(f, ")\n");
    cli_file_printf(f, "  area        %.2f mm^2; utilisation %.1f%% of the %s rectangle\n",
                    (double)b->area_2d, 100.0 * util_of(r),
                    r->dstats.have_nest ? "smallest" : "bounding");
    cli_file_printf(f, "  folding     %zu flipped triangles (the method never folds)\n",
                    b->flipped_triangles);
    text_table1(r, f, (double)b->area_3d, (double)b->area_2d, (double)b->area_diff_pct,
                (double)b->tri_err_p99, (double)b->tri_err_max);

    text_strains(r, f);
    if (v->worst_tri != SIZE_MAX) {
        char at[64];
        if (face_name(r, tri_face(r, v->worst_tri), fn, sizeof fn)[0] != '-') {
            snprintf(at, sizeof at, " on face %s", fn);
        } else {
            at[0] = '\0';
        }
        cli_file_printf(f, "  worst       triangle %zu%s: major %.4f, minor %.4f\n\n",
                        v->worst_tri, at, nz((double)v->worst_major, 4),
                        nz((double)v->worst_minor, 4));
    } else {
        cli_file_printf(f, "\n");
    }
}

static void text_report(const report *r, cli_file *f)
{
    text_verdict(r, f);
    if (r->whole) {
        text_whole(r, f);
    } else {
        text_grid(r, f);
    }
    text_visibility(r, f);
}

/* ---- JSON ------------------------------------------------------------------------- */

static void json_vec3(cli_file *f, ust_vec3 v)
{
    cli_file_printf(f, "[");
    cli_json_real(f, (double)v.x);
    cli_file_printf(f, ", ");
    cli_json_real(f, (double)v.y);
    cli_file_printf(f, ", ");
    cli_json_real(f, (double)v.z);
    cli_file_printf(f, "]");
}

/* The members of the `info --json` object (without its braces), indented one level. */
static void json_info_members(cli_env *env, const report *r, cli_file *f)
{
    cli_file tmp;
    size_t a, e;
    cli_file_open(&tmp, "-");
    cli_info_json(env, &tmp, r->o.path, (const ust_iges *)r->part.doc);
    a = 0;
    e = tmp.len;
    while (a < e && tmp.data[a] != '{') {
        a++;
    }
    a++;
    while (e > a && (tmp.data[e - 1] == '\n' || tmp.data[e - 1] == ' ')) {
        e--;
    }
    if (e > a && tmp.data[e - 1] == '}') {
        e--;
    }
    while (e > a && (tmp.data[e - 1] == '\n' || tmp.data[e - 1] == ' ')) {
        e--;
    }
    for (; a < e; a++) {
        /* JSON strings hold no raw newline, so every newline is layout. */
        cli_file_write(f, &tmp.data[a], 1);
        if (tmp.data[a] == '\n') {
            cli_file_write(f, "  ", 2);
        }
    }
    cli_file_abort(&tmp);
}

/* The part's bounding box and size: {"min": .., "max": ..},\n "size_mm": [..]. */
static void json_box(const report *r, cli_file *f)
{
    ust_vec3 sz;
    json_vec3(f, r->lo);
    cli_file_printf(f, ", \"max\": ");
    json_vec3(f, r->hi);
    cli_file_printf(f, "},\n    \"size_mm\": ");
    sz.x = r->hi.x - r->lo.x;
    sz.y = r->hi.y - r->lo.y;
    sz.z = r->hi.z - r->lo.z;
    json_vec3(f, sz);
}

static void json_part(cli_env *env, const report *r, cli_file *f)
{
    const ust_nurbs_surface *s = &r->part.surface;
    cli_file_printf(f, "{");
    json_info_members(env, r, f);
    cli_file_printf(f, ",\n    \"surface_count\": %u,\n    \"de\": %u,\n    \"type\": %u,\n"
                       "    \"why\": ",
                    r->part.surface_count, (unsigned)r->part.de, (unsigned)r->part.entity_type);
    cli_json_str(f, r->part.why);
    cli_file_printf(f, ",\n    \"degree_u\": %d,\n    \"degree_v\": %d,\n    \"count_u\": %d,\n"
                       "    \"count_v\": %d,\n    \"rational\": %s,\n    \"periodic_u\": %s,\n"
                       "    \"periodic_v\": %s,\n    \"u_range\": [",
                    s->degree_u, s->degree_v, s->count_u, s->count_v,
                    s->rational ? "true" : "false", s->periodic_u ? "true" : "false",
                    s->periodic_v ? "true" : "false");
    cli_json_real(f, (double)s->u0);
    cli_file_printf(f, ", ");
    cli_json_real(f, (double)s->u1);
    cli_file_printf(f, "],\n    \"v_range\": [");
    cli_json_real(f, (double)s->v0);
    cli_file_printf(f, ", ");
    cli_json_real(f, (double)s->v1);
    cli_file_printf(f, "],\n    \"grid\": [%u, %u],\n    \"grid_flags\": %u,\n"
                       "    \"bbox\": {\"min\": ",
                    (unsigned)r->grid.m, (unsigned)r->grid.n, (unsigned)r->grid.flags);
    json_box(r, f);
    cli_file_printf(f, ",\n    \"area_true\": ");
    cli_json_real(f, (double)r->true_area);
    cli_file_printf(f, ",\n    \"area_polyhedral\": ");
    cli_json_real(f, (double)r->blank.area_3d);
    cli_file_printf(f, ",\n    \"tessellate_ms\": ");
    cli_json_real(f, r->ms_tessellate);
    /* The keys of a whole part's, for one surface. */
    cli_file_printf(f, ",\n    \"faces\": 1,\n    \"components\": 1,\n"
                       "    \"thickness_mm\": null,\n    \"side\": null\n  }");
}

/* The part object of a whole part: the keys of a grid's part that apply (de, type,
 * degrees, ranges, grid_flags: null), the whole part's own (source, faces, components,
 * thickness_mm, side, vertices, triangles, chord_mm, the face table). */
static void json_part_whole(const report *r, cli_file *f)
{
    const cli_partmesh *p = &r->pm;
    const ust_strain_verdict *v = &r->strain.verdict;
    unsigned k;
    cli_file_printf(f, "{\n    \"file\": ");
    cli_json_str(f, r->o.path);
    cli_file_printf(f, ",\n    \"source\": ");
    cli_json_str(f, p->source);
    cli_file_printf(f, ",\n    \"surface_count\": %u,\n    \"de\": null,\n    \"type\": null,\n"
                       "    \"why\": \"the whole part\",\n    \"degree_u\": null,\n"
                       "    \"degree_v\": null,\n    \"count_u\": null,\n    \"count_v\": null,\n"
                       "    \"rational\": null,\n    \"periodic_u\": null,\n"
                       "    \"periodic_v\": null,\n    \"u_range\": null,\n"
                       "    \"v_range\": null,\n    \"grid\": ",
                    p->faces);
    if (p->gm > 0) {
        cli_file_printf(f, "[%ld, %ld]", p->gm, p->gn);
    } else {
        cli_file_printf(f, "null");
    }
    cli_file_printf(f, ",\n    \"grid_flags\": null,\n    \"bbox\": {\"min\": ");
    json_box(r, f);
    cli_file_printf(f, ",\n    \"area_true\": ");
    if (r->true_area > 0) {
        cli_json_real(f, (double)r->true_area);
    } else {
        cli_file_printf(f, "null");
    }
    cli_file_printf(f, ",\n    \"area_polyhedral\": ");
    cli_json_real(f, (double)r->dm.b.area_3d);
    cli_file_printf(f, ",\n    \"tessellate_ms\": ");
    cli_json_real(f, r->ms_tessellate);
    cli_file_printf(f, ",\n    \"faces\": %u,\n    \"components\": %lu,\n    \"thickness_mm\": ",
                    p->faces, (unsigned long)p->components);
    cli_json_real(f, p->thickness);
    cli_file_printf(f, ",\n    \"side\": ");
    if (p->side != NULL) {
        cli_json_str(f, p->side);
    } else {
        cli_file_printf(f, "null");
    }
    cli_file_printf(f, ",\n    \"vertices\": %lu,\n    \"triangles\": %lu,\n    \"chord_mm\": ",
                    (unsigned long)p->mesh.vertex_count, (unsigned long)p->mesh.triangle_count);
    cli_json_real(f, p->chord);
    cli_file_printf(f, ",\n    \"face_table\": [");
    for (k = 0; r->strain.face_stat != NULL && k < r->strain.face_count && k < p->faces; k++) {
        const ust_strain_face_stat *fs = &r->strain.face_stat[k];
        cli_file_printf(f, "%s\n      {\"face\": %lu, \"entity_type\": %u, \"kind\": \"%s\", "
                           "\"area_mm2\": ",
                        k > 0 ? "," : "", (unsigned long)p->face[k].id,
                        (unsigned)p->face[k].entity_type, ust_face_kind_name(p->face[k].kind));
        cli_json_real(f, p->face[k].trimmed_area_mm2 >= 0 ? p->face[k].trimmed_area_mm2 : (double)NAN);
        cli_file_printf(f, ", \"area_mesh_mm2\": ");
        cli_json_real(f, (double)fs->area_part);
        cli_file_printf(f, ", \"triangles\": %zu, \"equivalent_max\": ", fs->triangles);
        if (fs->equivalent_max.tri != SIZE_MAX) {
            cli_json_real(f, (double)fs->equivalent_max.value);
            cli_file_printf(f, ", \"equivalent_max_triangle\": %zu, \"equivalent_max_zone\": ",
                            fs->equivalent_max.tri);
            cli_json_str(f, ust_zone_name((ust_zone)v->zone[fs->equivalent_max.tri]));
        } else {
            cli_file_printf(f, "null, \"equivalent_max_triangle\": null, "
                               "\"equivalent_max_zone\": null");
        }
        cli_file_printf(f, ", \"thinning_max\": ");
        cli_json_real(f, fs->thinning_max.tri != SIZE_MAX ? (double)fs->thinning_max.value : (double)NAN);
        cli_file_printf(f, ", \"flc_ratio_max\": ");
        if (fs->worst_tri != SIZE_MAX) {
            cli_json_real(f, (double)fs->worst_ratio);
            cli_file_printf(f, ", \"worst_triangle\": %zu, \"worst_zone\": ", fs->worst_tri);
            cli_json_str(f, ust_zone_name((ust_zone)v->zone[fs->worst_tri]));
            cli_file_printf(f, "}");
        } else {
            cli_file_printf(f, "null, \"worst_triangle\": null, \"worst_zone\": null}");
        }
    }
    cli_file_printf(f, "%s]\n  }", k > 0 ? "\n    " : "");
}

static void json_report(cli_env *env, const report *r, cli_file *f)
{
    cli_vis_info info;
    int k;
    cli_file_printf(f, "{\n  \"unstamp\": ");
    cli_json_str(f, UST_VERSION_STRING);
    cli_file_printf(f, ",\n  \"part\": ");
    if (r->whole) {
        json_part_whole(r, f);
    } else {
        json_part(env, r, f);
    }
    cli_file_printf(f, ",\n  \"blank\": ");
    if (r->whole) {
        cli_develop_mesh_json(f, &r->dm, &r->dstats);
    } else {
        cli_develop_json(f, &r->grid, &r->blank, &r->dstats);
    }
    cli_file_printf(f, ",\n  \"strain\": ");
    cli_strain_json(f, &r->strain, 2);
    cli_file_printf(f, ",\n  \"visibility\": ");
    info.source = !r->whole                               ? "iges"
                  : strncmp(r->pm.source, "step", 4) == 0 ? "step"
                  : strncmp(r->pm.source, "iges", 4) == 0 ? "iges"
                                                          : "mesh";
    info.orient = r->o.inward ? UST_VIS_INWARD : UST_VIS_OUTWARD;
    info.triangles = true;
    info.direction_given = r->o.dir_given != 0;
    if (r->whole) {
        cli_visibility_json_part(f, &r->vis, &r->gmap, &info, &r->pm);
    } else {
        cli_visibility_json(f, &r->vis, &r->gmap, &info);
    }
    cli_file_printf(f, ",\n  \"punch_direction\": ");
    json_vec3(f, r->o.da.opts.direction);
    cli_file_printf(f, ",\n  \"pictures\": [");
    for (k = 0; k < r->picture_count; k++) {
        cli_file_printf(f, "%s", k > 0 ? ", " : "");
        cli_json_str(f, r->pictures[k]);
    }
    if (r->whole) {
        /* The pictures this run could not draw, and why (none is left out silently). */
        cli_file_printf(f, "],\n  \"pictures_not_drawn\": [");
        for (k = 0; k < r->undrawn_count; k++) {
            cli_file_printf(f, "%s{\"file\": ", k > 0 ? ", " : "");
            cli_json_str(f, r->undrawn[k]);
            cli_file_printf(f, ", \"why\": ");
            cli_json_str(f, r->undrawn_why != NULL ? r->undrawn_why : "");
            cli_file_printf(f, "}");
        }
    }
    cli_file_printf(f, "],\n  \"verdict\": {\"stampable\": %s, \"weakly_stampable\": %s, "
                       "\"formability\": ",
                    r->as.stampable ? "true" : "false", r->as.weakly_stampable ? "true" : "false");
    cli_json_str(f, ust_assess_form_name(r->as.form));
    cli_file_printf(f, ", \"reliable\": %s, \"zero_draft_fraction\": ",
                    r->as.reliable ? "true" : "false");
    cli_json_real(f, (double)r->as.zero_draft_fraction);
    cli_file_printf(f, "},\n  \"warnings\": [");
    for (k = 0; k < r->warning_count; k++) {
        cli_file_printf(f, "%s\n    ", k > 0 ? "," : "");
        cli_json_str(f, r->warnings[k]);
    }
    cli_file_printf(f, "%s]\n}\n", r->warning_count > 0 ? "\n  " : "");
}

/* ---- HTML ------------------------------------------------------------------------- */

static void html_escape(cli_file *f, const unsigned char *s, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        switch (s[i]) {
        case '<':
            cli_file_printf(f, "&lt;");
            break;
        case '>':
            cli_file_printf(f, "&gt;");
            break;
        case '&':
            cli_file_printf(f, "&amp;");
            break;
        case '"':
            cli_file_printf(f, "&quot;");
            break;
        default:
            cli_file_write(f, &s[i], 1);
        }
    }
}

static void html_str(cli_file *f, const char *s)
{
    html_escape(f, (const unsigned char *)s, strlen(s));
}

static void html_row(cli_file *f, const char *head, const char *cls, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    cli_file_printf(f, "<tr><th>%s</th><td class=\"%s\">", head, cls);
    html_str(f, buf);
    cli_file_printf(f, "</td></tr>\n");
}

/* The Part row of the key table of a whole part. */
static void html_part_row(const report *r, cli_file *f)
{
    const cli_partmesh *p = &r->pm;
    const ust_strain_face_stat *worst = NULL;
    unsigned k, wk = 0;
    char sheet[160], fn[48], wf[200];
    sheet[0] = '\0';
    wf[0] = '\0';
    if (p->side != NULL) {
        snprintf(sheet, sizeof sheet, "; the %s skin of a sheet solid %.3f mm thick", p->side,
                 p->thickness);
    }
    for (k = 0; r->strain.face_stat != NULL && k < r->strain.face_count && k < p->faces; k++) {
        const ust_strain_face_stat *fs = &r->strain.face_stat[k];
        if (fs->worst_tri != SIZE_MAX && (worst == NULL || fs->worst_ratio > worst->worst_ratio)) {
            worst = fs;
            wk = k;
        }
    }
    if (worst != NULL) {
        snprintf(wf, sizeof wf, "; the worst face is %s at %.0f%% of the forming limit",
                 face_name(r, wk, fn, sizeof fn), 100.0 * (double)worst->worst_ratio);
    }
    html_row(f, "Part", "", "the whole part: %s, %u face%s, %lu component%s, %lu triangles%s%s",
             source_words(p), p->faces, p->faces == 1 ? "" : "s",
             (unsigned long)p->components, p->components == 1 ? "" : "s",
             (unsigned long)p->mesh.triangle_count, sheet, wf);
}

/* The per-face table of a whole part. */
static void html_faces(const report *r, cli_file *f)
{
    const cli_partmesh *p = &r->pm;
    const ust_strain_verdict *v = &r->strain.verdict;
    unsigned k;
    if (r->strain.face_stat == NULL || p->faces == 0) {
        return;
    }
    /* Columns apart (the key table's cells have no side padding). */
    cli_file_printf(f, "<h2>Faces</h2>\n<style>table.faces{border-collapse:collapse}"
                       "table.faces th,table.faces td{padding:0.2em 1.2em 0.2em 0;"
                       "text-align:left;vertical-align:top}table.faces td.n{text-align:right}"
                       "</style>\n");
    cli_file_printf(f, "<table class=\"faces\">\n<tr><th>face</th><th>kind</th>"
                       "<th>area mm^2</th><th>triangles</th><th>max equivalent strain</th>"
                       "<th>its zone</th><th>worst share of the forming limit</th>"
                       "<th>its zone</th></tr>\n");
    for (k = 0; k < r->strain.face_count && k < p->faces; k++) {
        const ust_strain_face_stat *fs = &r->strain.face_stat[k];
        double area = face_area(r, k);
        char fn[48];
        if (fs->triangles == 0) {
            continue;
        }
        cli_file_printf(f, "<tr><td>%s</td><td>%s</td><td class=\"n\">%.2f</td>"
                           "<td class=\"n\">%zu</td>",
                        face_name(r, k, fn, sizeof fn), ust_face_kind_name(p->face[k].kind),
                        area, fs->triangles);
        if (fs->equivalent_max.tri != SIZE_MAX) {
            cli_file_printf(f, "<td class=\"n\">%.4f</td><td>%s</td>",
                            nz((double)fs->equivalent_max.value, 4),
                            zone_words((ust_zone)v->zone[fs->equivalent_max.tri]));
        } else {
            cli_file_printf(f, "<td>-</td><td>-</td>");
        }
        if (fs->worst_tri != SIZE_MAX) {
            ust_zone z = (ust_zone)v->zone[fs->worst_tri];
            cli_file_printf(f, "<td class=\"n %s\">%.0f%%</td><td>%s</td></tr>\n",
                            z == UST_ZONE_SPLIT ? "bad" : z == UST_ZONE_RISK ? "warn" : "ok",
                            100.0 * (double)fs->worst_ratio, zone_words(z));
        } else {
            cli_file_printf(f, "<td>-</td><td>-</td></tr>\n");
        }
    }
    cli_file_printf(f, "</table>\n");
}

/* The Files list and the end of the page of a whole part. */
static void html_files_whole(const report *r, cli_file *f)
{
    cli_file_printf(f, "<h2>Files</h2>\n<ul>\n<li><a href=\"report.txt\">report.txt"
                       "</a>: this summary as text</li>\n<li><a href=\"report.json\">"
                       "report.json</a>: every figure for scripts</li>\n<li><a href=\"blank.dxf\">"
                       "blank.dxf</a> (layers OUTLINE and HOLES), <a href=\"blank.svg\">blank.svg"
                       "</a>, <a href=\"blank.igs\">blank.igs</a>, <a href=\"blank.csv\">"
                       "blank.csv</a>: the blank's outline and holes for blanking and laser "
                       "software, a browser, CAD and scripts</li>\n"
                       "<li><a href=\"strain.vtk\">strain.vtk</a>, <a href=\"strain_blank.vtk\">"
                       "strain_blank.vtk</a>: strain fields on the part and the blank for "
                       "ParaView, with the face of every triangle (face_id)</li>\n%s</ul>\n"
                       "<p><small>The strain verdict is a geometric estimate from an area-"
                       "conserving blank, not a finite-element simulation. unstamp %s."
                       "</small></p>\n</body></html>\n",
                    report_has_csv(r) ? "<li><a href=\"vertices.csv\">vertices.csv</a>, <a "
                                        "href=\"triangles.csv\">triangles.csv</a>: per mesh "
                                        "vertex and per triangle values (with the face)</li>\n"
                                      : "<li>vertices.csv and triangles.csv are left out at "
                                        "this size (<code>--full-csv</code> writes them); the "
                                        "VTK files hold the same fields</li>\n",
                    UST_VERSION_STRING);
}

static void html_report(const report *r, const cli_file *txt, cli_file *f)
{
    const ust_blank *b = &r->blank;
    const char *word = cli_strain_verdict_word(&r->strain);
    int k;
    cli_file_printf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                       "<title>unstamp report: ");
    html_str(f, r->o.path);
    cli_file_printf(f, "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em "
                       "auto;padding:0 1em;color:#222}pre{background:#f4f4f4;padding:1em;"
                       "overflow:auto}figure{display:inline-block;margin:0.5em;vertical-align:top;"
                       "max-width:520px}img{max-width:100%%;border:1px solid #ccc}"
                       "table.key{border-collapse:collapse}table.key th{text-align:left;"
                       "padding:0.3em 1em 0.3em 0;vertical-align:top}table.key td{padding:0.3em "
                       "0}.ok{color:#170}.bad{color:#b00;font-weight:bold}.warn{color:#a60}"
                       "</style></head><body>\n");
    cli_file_printf(f, "<h1>Press-forming report: <code>");
    html_str(f, r->o.path);
    cli_file_printf(f, "</code></h1>\n<table class=\"key\">\n");
    {
        char line[400];
        cli_assess_stamp_text(&r->as, line, sizeof line);
        html_row(f, "Stampable in one stroke",
                 r->as.stamp == UST_VIS_STAMPABLE ? "ok"
                 : r->as.stamp == UST_VIS_WEAKLY  ? "warn"
                                                  : "bad",
                 "%s", line);
    }
    html_row(f, "Formability", strcmp(word, "ok") == 0 ? "ok" : "bad",
             "%s: %s; worst triangle at %.0f%% of the forming limit (%s, t0 %.2f mm)", word,
             verdict_words(r), 100.0 * (double)r->strain.verdict.worst_ratio, r->material.name,
             (double)r->material.thickness_mm);
    {
        char zones[400];
        size_t n = 0;
        int z;
        zones[0] = '\0';
        for (z = 0; z < UST_ZONE_COUNT; z++) {
            if (r->strain.verdict.count[z] > 0 && n + 64 < sizeof zones) {
                n += (size_t)snprintf(zones + n, sizeof zones - n, "%s%s %.1f%%",
                                      n > 0 ? ", " : "", zone_words((ust_zone)z),
                                      100.0 * (double)r->strain.verdict.area_fraction[z]);
            }
        }
        html_row(f, "Zones", "", "%s of the part area", n > 0 ? zones : "(none)");
    }
    if (r->whole) {
        const ust_mesh_blank *mb = &r->dm.b;
        html_part_row(r, f);
        html_row(f, "Blank", "", "%.1f x %.1f mm, %.0f mm^2, material utilisation %.1f%%; "
                 "%lu piece%s, %lu hole%s",
                 (double)(mb->bbox_max.x - mb->bbox_min.x),
                 (double)(mb->bbox_max.y - mb->bbox_min.y), (double)mb->area_2d,
                 100.0 * util_of(r), (unsigned long)mb->components,
                 mb->components == 1 ? "" : "s", (unsigned long)mb->holes,
                 mb->holes == 1 ? "" : "s");
    } else {
        html_row(f, "Blank", "", "%.1f x %.1f mm, %.0f mm^2, material utilisation %.1f%%",
                 (double)(b->bbox_max.x - b->bbox_min.x),
                 (double)(b->bbox_max.y - b->bbox_min.y), (double)b->area_2d,
                 100.0 * util_of(r));
    }
    if (r->dstats.have_nest) {
        const ust_strip *sl = &r->dstats.nest.best;
        html_row(f, "Strip layout", "", "%d row%s, pitch %.1f mm, width %.1f mm, bridge %.1f mm: "
                 "utilisation %.1f%%", sl->rows, sl->rows == 1 ? "" : "s",
                 (double)sl->pitch_mm, (double)sl->width_mm, (double)sl->bridge,
                 100.0 * (double)sl->utilisation);
    }
    {
        char line[200];
        cli_assess_thinning_text(&r->as, line, sizeof line);
        html_row(f, "Thinning", "", "%s; major strain up to %.3f", line,
                 (double)r->strain.field.stats.major_max.value);
    }
    if (r->warning_count == 0) {
        html_row(f, "Warnings", "ok", "none");
    } else {
        cli_file_printf(f, "<tr><th>Warnings</th><td class=\"warn\"><ul>\n");
        for (k = 0; k < r->warning_count; k++) {
            cli_file_printf(f, "<li>");
            html_str(f, r->warnings[k]);
            cli_file_printf(f, "</li>\n");
        }
        cli_file_printf(f, "</ul></td></tr>\n");
    }
    cli_file_printf(f, "</table>\n");
    if (r->whole) {
        html_faces(r, f);
    }
    cli_file_printf(f, "<h2>Pictures</h2>\n");
    for (k = 0; k < r->picture_count; k++) {
        cli_file_printf(f, "<figure><a href=\"%s\"><img src=\"%s\" alt=\"", r->pictures[k],
                        r->pictures[k]);
        html_str(f, r->captions[k]);
        cli_file_printf(f, "\"></a><figcaption>");
        html_str(f, r->captions[k]);
        cli_file_printf(f, "</figcaption></figure>\n");
    }
    if (r->undrawn_count > 0) {
        cli_file_printf(f, "<p class=\"warn\">Not drawn: ");
        for (k = 0; k < r->undrawn_count; k++) {
            cli_file_printf(f, "%s", k > 0 ? ", " : "");
            html_str(f, r->undrawn[k]);
        }
        cli_file_printf(f, " (");
        html_str(f, r->undrawn_why != NULL ? r->undrawn_why : "");
        cli_file_printf(f, ")</p>\n");
    }
    cli_file_printf(f, "<h2>Summary</h2>\n<pre>");
    html_escape(f, txt->data, txt->len);
    if (r->whole) {
        cli_file_printf(f, "</pre>\n");
        html_files_whole(r, f);
        return;
    }
    cli_file_printf(f, "</pre>\n<h2>Files</h2>\n<ul>\n<li><a href=\"report.txt\">report.txt"
                       "</a>: this summary as text</li>\n<li><a href=\"report.json\">"
                       "report.json</a>: every figure for scripts</li>\n<li><a href=\"blank.dxf\">"
                       "blank.dxf</a>, <a href=\"blank.svg\">blank.svg</a>, <a href=\"blank.igs\">"
                       "blank.igs</a>: the blank outline for blanking and laser software, a "
                       "browser and CAD (SVG and IGES with the mapped grid)</li>\n"
                       "<li><a href=\"strain.vtk\">strain.vtk</a>, <a href=\"strain_blank.vtk\">"
                       "strain_blank.vtk</a>: strain fields on the part and the blank for "
                       "ParaView</li>\n%s</ul>\n"
                       "<p><small>The strain verdict is a geometric estimate from an area-"
                       "conserving blank, not a finite-element simulation. unstamp %s."
                       "</small></p>\n</body></html>\n",
                    report_has_csv(r) ? "<li><a href=\"vertices.csv\">vertices.csv</a>, <a "
                                        "href=\"triangles.csv\">triangles.csv</a>: per grid "
                                        "vertex and per triangle values</li>\n"
                                      : "<li>vertices.csv and triangles.csv are left out at "
                                        "this size (<code>--full-csv</code> writes them); the "
                                        "VTK files hold the same fields</li>\n",
                    UST_VERSION_STRING);
}

/* ---- Files ------------------------------------------------------------------------ */

static int stage_named(report *r, cli_file *f, const char *name, char *path, size_t cap)
{
    if (join(path, cap, r->o.outdir, name) != 0) {
        cli_error("%s: output path too long", r->o.outdir);
        return CLI_FAIL;
    }
    f->path = path;
    return cli_outset_add(&r->set, f);
}

typedef ust_status (*blank_writer)(const ust_blank *b, ust_write_fn w, void *ctx);

static int stage_blank_file(report *r, const char *name, blank_writer fn)
{
    char path[4096];
    cli_file f;
    ust_status st;
    cli_file_open(&f, name);
    st = fn(&r->blank, cli_file_write, &f);
    if (st != UST_OK) {
        cli_file_abort(&f);
        cli_error("%s/%s: cannot encode the blank: %s (its outline has %zu points, its area is "
                  "%.6g mm^2 against %.6g on the part: the development failed; try another "
                  "--grid)",
                  r->o.outdir, name, ust_status_str(st), r->blank.outline_count,
                  (double)r->blank.area_2d, (double)r->blank.area_3d);
        return CLI_FAIL;
    }
    return stage_named(r, &f, name, path, sizeof path);
}

static int stage_vertices(report *r)
{
    char path[4096];
    cli_file f;
    uint32_t i, j;
    const ust_grid *g = &r->grid;
    cli_file_open(&f, "vertices.csv");
    cli_file_printf(&f, "i,j,u,v,x,y,z,nx,ny,nz,blank_x,blank_y,major,minor,equivalent\n");
    for (i = 0; i < g->m; i++) {
        double u = (double)g->u0 + (double)(g->u1 - g->u0) * i / (double)(g->m - 1);
        for (j = 0; j < g->n; j++) {
            double v = (double)g->v0 + (double)(g->v1 - g->v0) * j / (double)(g->n - 1);
            size_t k = ust_grid_index(g, i, j);
            const ust_vec3 *p = &g->pos[k];
            ust_vec3 nn = {0, 0, 0};
            if (g->nrm != NULL) {
                nn = g->nrm[k];
            }
            cli_file_printf(&f, "%u,%u,%.10g,%.10g,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.10g,%.10g,"
                                "%.8g,%.8g,%.8g\n",
                            i, j, u, v, (double)p->x, (double)p->y, (double)p->z, (double)nn.x,
                            (double)nn.y, (double)nn.z, (double)r->blank.pos[k].x,
                            (double)r->blank.pos[k].y, (double)r->strain.field.vmajor[k],
                            (double)r->strain.field.vminor[k],
                            (double)r->strain.field.vequivalent[k]);
        }
    }
    return stage_named(r, &f, "vertices.csv", path, sizeof path);
}

static int stage_triangles(report *r)
{
    char path[4096];
    cli_file f;
    ust_status st;
    cli_file_open(&f, "triangles.csv");
    st = ust_strain_write_csv(&r->grid, &r->strain.field, &r->strain.verdict, cli_file_write,
                              &f);
    if (st != UST_OK) {
        cli_file_abort(&f);
        cli_error("%s/triangles.csv: cannot write the CSV: %s", r->o.outdir, ust_status_str(st));
        return CLI_FAIL;
    }
    return stage_named(r, &f, "triangles.csv", path, sizeof path);
}

static int stage_vtk(report *r, const char *name, const ust_vec2 *blank)
{
    char path[4096];
    cli_file f;
    ust_status st;
    cli_file_open(&f, name);
    st = (r->o.vtk_ascii ? ust_strain_write_vtk : ust_strain_write_vtk_binary)(
        &r->grid, blank, &r->strain.field, &r->strain.verdict, cli_file_write, &f);
    if (st != UST_OK) {
        cli_file_abort(&f);
        cli_error("%s/%s: cannot write the VTK file: %s", r->o.outdir, name, ust_status_str(st));
        return CLI_FAIL;
    }
    return stage_named(r, &f, name, path, sizeof path);
}

static int stale_tables(cli_env *env, report *r);

/* One file of the whole part's blank, written by `st` (the writer's status). */
static int stage_whole_blank(report *r, cli_file *f, const char *name, ust_status st,
                             const ust_diag *d)
{
    char path[4096];
    if (st != UST_OK) {
        cli_file_abort(f);
        if (d != NULL && d->msg[0] != '\0') {
            cli_error("%s/%s: cannot write the blank: %s", r->o.outdir, name, d->msg);
        } else {
            cli_error("%s/%s: cannot write the blank: %s", r->o.outdir, name,
                      ust_status_str(st));
        }
        return CLI_FAIL;
    }
    return stage_named(r, f, name, path, sizeof path);
}

/* vertices.csv of the whole part: one row per mesh vertex. */
static int stage_vertices_whole(report *r)
{
    char path[4096], fn[48];
    cli_file f;
    const ust_mesh *m = &r->pm.mesh;
    const ust_strain_field *sf = &r->strain.field;
    uint32_t k;
    cli_file_open(&f, "vertices.csv");
    cli_file_printf(&f, "vertex,face,x,y,z,nx,ny,nz,blank_x,blank_y,major,minor,equivalent\n");
    for (k = 0; k < m->vertex_count; k++) {
        const ust_vec3 *p = &m->pos[k];
        ust_vec3 nn = {0, 0, 0};
        if (m->nrm != NULL) {
            nn = m->nrm[k];
        }
        if (m->vface == NULL || face_name(r, m->vface[k], fn, sizeof fn)[0] == '-') {
            fn[0] = '\0';
        } else {
            /* The label alone (the column is the face's DE or #id). */
            snprintf(fn, sizeof fn, "%ld", cli_strain_face_label(&r->strain, m->vface[k]));
        }
        cli_file_printf(&f, "%lu,%s,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.10g,%.10g,%.8g,%.8g,%.8g\n",
                        (unsigned long)k, fn, (double)p->x, (double)p->y, (double)p->z,
                        (double)nn.x, (double)nn.y, (double)nn.z, (double)r->dm.b.pos[k].x,
                        (double)r->dm.b.pos[k].y, (double)sf->vmajor[k], (double)sf->vminor[k],
                        (double)sf->vequivalent[k]);
    }
    return stage_named(r, &f, "vertices.csv", path, sizeof path);
}

/* The blank files, strain fields and tables of the whole part. */
static int stage_data_whole(cli_env *env, report *r)
{
    const ust_mesh_blank *b = &r->dm.b;
    char path[4096];
    cli_file f;
    ust_diag d;
    ust_diag_clear(&d);
    cli_file_open(&f, "blank.svg");
    if (stage_whole_blank(r, &f, "blank.svg",
                          ust_develop_mesh_write_svg(b, r->pm.mesh.tri, cli_file_write, &f),
                          NULL) != 0) {
        return CLI_FAIL;
    }
    cli_file_open(&f, "blank.dxf");
    if (stage_whole_blank(r, &f, "blank.dxf", ust_develop_mesh_write_dxf(b, cli_file_write, &f),
                          NULL) != 0) {
        return CLI_FAIL;
    }
    cli_file_open(&f, "blank.igs");
    if (stage_whole_blank(r, &f, "blank.igs",
                          ust_develop_mesh_write_iges(b, cli_file_write, &f, &d), &d) != 0) {
        return CLI_FAIL;
    }
    cli_file_open(&f, "blank.csv");
    if (stage_whole_blank(r, &f, "blank.csv", ust_develop_mesh_write_csv(b, cli_file_write, &f),
                          NULL) != 0) {
        return CLI_FAIL;
    }
    if (join(path, sizeof path, r->o.outdir, "strain.vtk") != 0 ||
        cli_strain_stage_vtk(&r->set, path, NULL, b->pos, &r->strain, r->o.vtk_ascii) != 0) {
        return CLI_FAIL;
    }
    if (report_has_csv(r)) {
        if (join(path, sizeof path, r->o.outdir, "triangles.csv") != 0 ||
            cli_strain_stage_csv(&r->set, path, NULL, &r->strain) != 0 ||
            stage_vertices_whole(r) != 0) {
            return CLI_FAIL;
        }
    } else if (stale_tables(env, r) != 0) {
        return CLI_FAIL;
    }
    return 0;
}

/* The tables are not written this time: those of an earlier run would describe another
 * run, so they go when this one lands. */
static int stale_tables(cli_env *env, report *r)
{
    char tri[4096], ver[4096];
    cli_progress(env, "report: %zu triangles: vertices.csv and triangles.csv left out "
                      "(--full-csv writes them)",
                 r->whole ? (size_t)r->pm.mesh.triangle_count
                          : ust_grid_triangle_count(&r->grid));
    if (join(tri, sizeof tri, r->o.outdir, "triangles.csv") != 0 ||
        join(ver, sizeof ver, r->o.outdir, "vertices.csv") != 0 ||
        cli_outset_stale(&r->set, tri) != 0 || cli_outset_stale(&r->set, ver) != 0) {
        return CLI_FAIL;
    }
    return 0;
}

/* The blank files, strain fields and tables of one surface on its grid. */
static int stage_data_grid(cli_env *env, report *r)
{
    char path[4096];
    cli_file f;
    ust_diag d;
    ust_status st;
    if (stage_blank_file(r, "blank.svg", ust_develop_write_svg) != 0 ||
        stage_blank_file(r, "blank.dxf", ust_develop_write_dxf) != 0) {
        return CLI_FAIL;
    }
    ust_diag_clear(&d);
    cli_file_open(&f, "blank.igs");
    st = ust_iges_write_blank(r->blank.outline, r->blank.outline_count, r->blank.pos, r->blank.m,
                              r->blank.n, cli_file_write, &f, &env->scratch, &d);
    if (st != UST_OK) {
        cli_file_abort(&f);
        if (d.msg[0] == '\0') {
            ust_diag_set(&d, st, "cannot write the blank as IGES: %s", ust_status_str(st));
        }
        cli_error_diag("blank.igs", &d);
        return CLI_FAIL;
    }
    if (stage_named(r, &f, "blank.igs", path, sizeof path) != 0 ||
        stage_vtk(r, "strain.vtk", NULL) != 0 ||
        stage_vtk(r, "strain_blank.vtk", r->blank.pos) != 0) {
        return CLI_FAIL;
    }
    if (report_has_csv(r)) {
        if (stage_triangles(r) != 0 || stage_vertices(r) != 0) {
            return CLI_FAIL;
        }
    } else if (stale_tables(env, r) != 0) {
        return CLI_FAIL;
    }
    return 0;
}

static int stage_files(cli_env *env, report *r)
{
    char path[4096];
    cli_file f, txt;
    if ((r->whole ? stage_data_whole(env, r) : stage_data_grid(env, r)) != 0) {
        return CLI_FAIL;
    }
    cli_file_open(&txt, "report.txt");
    text_report(r, &txt);
    cli_file_open(&f, "report.html");
    html_report(r, &txt, &f);
    if (stage_named(r, &f, "report.html", path, sizeof path) != 0) {
        cli_file_abort(&txt);
        return CLI_FAIL;
    }
    cli_file_open(&f, "report.json");
    json_report(env, r, &f);
    if (stage_named(r, &f, "report.json", path, sizeof path) != 0) {
        cli_file_abort(&txt);
        return CLI_FAIL;
    }
    if (!env->quiet) {
        /* The summary on standard output too, once every file is in place. */
        cli_file out;
        cli_file_open(&out, "-");
        cli_file_write(&out, txt.data, txt.len);
        if (cli_outset_add(&r->set, &out) != 0) {
            cli_file_abort(&txt);
            return CLI_FAIL;
        }
    }
    return stage_named(r, &txt, "report.txt", path, sizeof path);
}

/* ---- The command ------------------------------------------------------------------ */

/* The visibility options of the report. */
static void vis_opts(const report *r, ust_vis_opts *vo)
{
    ust_vis_opts_default(vo);
    vo->direction = r->o.da.opts.direction;
    vo->min_draft_deg = (ust_real)r->o.min_draft;
    vo->draft_tol_deg = (ust_real)r->o.draft_tol;
}

/* The stages after visibility, on a grid and on a whole part: the verdict, the pictures
 * and the files. */
static int run_rest(cli_env *env, report *r)
{
    if (find_warnings(r) != 0) {
        return stage_fail(r->o.path, "visibility");
    }
    cli_progress(env, "report: pictures into %s", r->o.outdir);
    if (pictures(env, r) != 0 || (r->o.frames > 0 && forming_gif(env, r) != 0)) {
        return stage_fail(r->o.path, "pictures");
    }
    cli_progress(env, "report: files");
    if (stage_files(env, r) != 0) {
        return stage_fail(r->o.path, "files");
    }
    return CLI_OK;
}

/* The stages of a whole part: its mesh (cli_partmesh_load), the fold-free blank, the
 * strains, the visibility of the mesh, the verdict, the pictures and the files. */
static int run_whole(cli_env *env, report *r)
{
    cli_partmesh_opts *po = &r->o.po;
    ust_diag d;
    ust_status st;
    uint64_t t0;
    int rc;
    po->de = 0;
    if (r->o.da.grid_given) {
        po->m = r->o.da.grid_m;
        po->n = r->o.da.grid_n;
        po->have_grid = 1;
    }
    cli_progress(env, "report: reading %s (the whole part)", r->o.path);
    t0 = ust_port_ticks();
    if ((rc = cli_partmesh_load(env, "report", r->o.path, po, &r->pm)) != CLI_OK) {
        (void)stage_fail(r->o.path, "read");
        return rc;
    }
    r->ms_tessellate = cli_ms_since(t0);
    if (!ust_mesh_bbox(&r->pm.mesh, &r->lo, &r->hi)) {
        cli_error("%s: the part's mesh has no finite point", r->o.path);
        return stage_fail(r->o.path, "tessellate");
    }
    /* The faces' own area, except on a sheet solid's skin (the faces are the solid's). */
    r->true_area = r->pm.faces_area > 0 && r->pm.side == NULL ? (ust_real)r->pm.faces_area
                                                              : (ust_real)0;
    if (r->o.strain.thickness_mm == 0 && r->pm.thickness > 0) {
        /* A sheet solid knows its thickness: the forming limit is that sheet's. */
        r->material.thickness_mm = (ust_real)r->pm.thickness;
        r->o.da.t0_mm = r->pm.thickness;
        r->t0_from_part = 1;
    }
    cli_progress(env, "report: developing the whole part: %u faces, %lu triangles (%s, "
                      "fold-free mesh method)",
                 r->pm.faces, (unsigned long)r->pm.mesh.triangle_count,
                 ust_develop_method_name(r->o.da.opts.method));
    if (cli_develop_mesh_run(env, &r->o.da, &r->pm, &r->dm, &r->dstats) != 0) {
        return stage_fail(r->o.path, "develop");
    }
    cli_progress(env, "report: strains and formability (%s)", r->material.name);
    if (cli_strain_run_mesh(env, r->o.path, &r->pm, &r->dm.b, &r->material, r->o.strain.margin,
                            &r->strain) != 0) {
        return stage_fail(r->o.path, "strain");
    }
    cli_progress(env, "report: visibility");
    {
        ust_vis_opts vo;
        vis_opts(r, &vo);
        ust_diag_clear(&d);
        st = ust_vis_gmap_mesh(&r->pm.mesh, r->o.inward ? UST_VIS_INWARD : UST_VIS_OUTWARD,
                               &r->gmap, &env->out, &d);
        if (st == UST_OK) {
            ust_diag_clear(&d);
            st = ust_vis_analyse(&r->gmap, &vo, &r->vis, &env->scratch, &d);
        }
        if (st != UST_OK) {
            if (d.msg[0] != '\0') {
                cli_error_diag(r->o.path, &d);
            } else {
                cli_error("%s: %s", r->o.path, ust_status_str(st));
            }
            return stage_fail(r->o.path, "visibility");
        }
    }
    return run_rest(env, r);
}



static int run(cli_env *env, report *r)
{
    ust_diag d;
    uint64_t t0;
    ust_diag_clear(&d);

    cli_progress(env, "report: reading %s", r->o.path);
    if (cli_load_part(env, r->o.path, r->o.da.surface_de, r->o.no_transform, &r->part) != 0) {
        return stage_fail(r->o.path, "read");
    }
    cli_progress(env, "report: surface DE %u: %s", (unsigned)r->part.de, r->part.why);

    t0 = ust_port_ticks();
    if (cli_tessellate(env, &r->part, r->o.da.grid_m, r->o.da.grid_n, 1, &r->grid) != 0) {
        return stage_fail(r->o.path, "tessellate");
    }
    ust_grid_bbox(&r->grid, &r->lo, &r->hi);
    {
        ust_real err = 0;
        if (ust_nurbs_area(&r->part.surface, UST_R(1e-10), 12, &r->true_area, &err, &d) !=
            UST_OK) {
            r->true_area = 0;
        }
    }
    r->ms_tessellate = cli_ms_since(t0);

    cli_progress(env, "report: developing the blank (%s, %ld x %ld)",
                 ust_develop_method_name(r->o.da.opts.method), r->o.da.grid_m, r->o.da.grid_n);
    if (cli_develop_run(env, &r->o.da, &r->grid, &r->blank, &r->dstats) != 0) {
        return stage_fail(r->o.path, "develop");
    }

    cli_progress(env, "report: strains and formability (%s)", r->material.name);
    if (cli_strain_run(env, r->o.path, &r->grid, &r->blank, &r->material, r->o.strain.margin,
                       &r->strain) != 0) {
        return stage_fail(r->o.path, "strain");
    }

    cli_progress(env, "report: visibility");
    {
        ust_vis_opts vo;
        vis_opts(r, &vo);
        if (cli_visibility_grid(env, r->o.path, &r->grid,
                                r->o.inward ? UST_VIS_INWARD : UST_VIS_OUTWARD, &vo, &r->gmap,
                                &r->vis) != 0) {
            return stage_fail(r->o.path, "visibility");
        }
    }
    return run_rest(env, r);
}

/* The path of the input, as `unstamp develop` chooses it: the whole part (an IGES file of
 * several or trimmed faces or a solid, a STEP file, a mesh file, or a part option) or one
 * surface on its grid (--surface DE, an IGES file of one untrimmed surface, standard
 * input). Sets r->whole; refuses what does not apply to the path before any folder is
 * made. Returns 0, CLI_USAGE or CLI_FAIL (printed). */
static int choose_path(cli_env *env, report *r)
{
    int kind;
    if (r->o.da.surface_de > 0) {
        return 0;
    }
    kind = cli_partmesh_kind(env, r->o.path);
    if (kind < 0) {
        return stage_fail(r->o.path, "read");
    }
    r->whole = kind == CLI_PARTMESH_FACES || kind == CLI_PARTMESH_MESH ||
               (r->o.part_opt && kind == CLI_PARTMESH_SURFACE);
    if (!r->whole) {
        return 0;
    }
    if (r->o.da.opts.method == UST_DEVELOP_THESIS) {
        return cli_usage_error("report", "--method thesis is the thesis's grid method: %s is a "
                               "whole part, developed as a mesh; use the default robust "
                               "method, or --surface DE for one surface on a grid",
                               r->o.path);
    }
    if (r->o.no_transform) {
        return cli_usage_error("report", "--no-transform applies to one surface on a grid "
                               "(--surface DE), not to a whole part");
    }
    return 0;
}

int cli_cmd_report(cli_env *env, int argc, char **argv)
{
    static report r;
    int rc;
    memset(&r, 0, sizeof r);
    rc = parse(argc, argv, &r.o);
    if (rc != 0) {
        return rc < 0 ? CLI_OK : rc;
    }
    if (cli_strain_material("report", &r.o.strain, &r.material) != 0) {
        return CLI_USAGE;
    }
    r.o.da.t0_mm = (double)r.material.thickness_mm; /* the default strip bridge: 1.5 t0 */
    {
        /* Refuse a margin the curve cannot take before the expensive part. */
        ust_flc flc;
        ust_diag d;
        ust_diag_clear(&d);
        if (ust_flc_init(&r.material, (ust_real)r.o.strain.margin, &flc, &d) != UST_OK) {
            return cli_usage_error("report", "%s", d.msg);
        }
    }
    if ((rc = choose_path(env, &r)) != 0) {
        return rc;
    }
    cli_outset_init(&r.set);
    if (cli_outset_dir(&r.set, r.o.outdir) != 0) {
        cli_outset_abort(&r.set);
        return CLI_FAIL;
    }
    if (r.o.frames == 0) {
        /* No GIF this time: one left by an earlier run would describe another run. */
        char gif[4096];
        if (join(gif, sizeof gif, r.o.outdir, "forming.gif") != 0 ||
            cli_outset_stale(&r.set, gif) != 0) {
            cli_outset_abort(&r.set);
            return CLI_FAIL;
        }
    }
    rc = r.whole ? run_whole(env, &r) : run(env, &r);
    if (rc == CLI_OK) {
        rc = cli_outset_commit(&r.set);
        if (rc != CLI_OK) {
            (void)stage_fail(r.o.path, "files");
        }
    } else {
        cli_outset_abort(&r.set);
    }
    if (rc != CLI_OK) {
        return rc;
    }
    cli_progress(env, "report: written to %s/report.html", r.o.outdir);
    return CLI_OK;
}
