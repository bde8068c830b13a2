/* unstamp render: draw one view of the part (part, blank, strain, fld, gauss, dieset,
 * forming) into a PPM, PNG or GIF image.
 * SPDX-License-Identifier: MIT
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli_blank.h"
#include "cli_image.h"
#include "cli_loops.h"
#include "cli_render.h"
#include "cli_strain.h"
#include "cli_visibility.h"

typedef enum view {
    V_PART = 0,
    V_BLANK,
    V_STRAIN,
    V_FLD,
    V_GAUSS,
    V_DIESET,
    V_FORMING,
    V_LOOPS,
    V_COUNT
} view;

static const char *const view_names[V_COUNT] = {"part",  "blank",   "strain", "fld",
                                                "gauss", "dieset", "forming", "loops"};

#define VB(v) (1u << (v))
#define V_3D (VB(V_PART) | VB(V_STRAIN) | VB(V_GAUSS) | VB(V_DIESET) | VB(V_FORMING))

/* The options that apply to some views only: the first one given of each, and where it
 * applies, so that a misplaced option is an error rather than silently ignored. */
enum {
    O_FIELD = 0,
    O_ON,
    O_RAMP,
    O_BANDS,
    O_RANGE,
    O_SMOOTH,
    O_MATERIAL,
    O_DIRECTION,
    O_INWARD,
    O_FOOTPRINT,
    O_W,
    O_START,
    O_DIE,
    O_CAMERA,
    O_METHOD,
    O_LEGEND,
    O_GRIDLINES,
    O_FROM,
    O_COUNT
};

static const unsigned opt_views[O_COUNT] = {
    VB(V_STRAIN),                                   /* --field */
    VB(V_STRAIN),                                   /* --on */
    VB(V_STRAIN),                                   /* --ramp */
    VB(V_STRAIN),                                   /* --bands */
    VB(V_STRAIN),                                   /* --range */
    VB(V_STRAIN),                                   /* --smooth */
    VB(V_STRAIN) | VB(V_FLD),                       /* material options */
    VB(V_PART) | VB(V_BLANK) | VB(V_STRAIN) | VB(V_FLD) | VB(V_GAUSS), /* --direction */
    VB(V_GAUSS),                                    /* --inward */
    VB(V_BLANK),                                    /* --footprint */
    VB(V_FORMING),                                  /* --w */
    VB(V_FORMING),                                  /* --start, --thesis-start */
    VB(V_DIESET) | VB(V_FORMING),                   /* --die, --transparent */
    V_3D,                                           /* camera options */
    VB(V_BLANK) | VB(V_STRAIN) | VB(V_FLD) | VB(V_FORMING), /* --method */
    VB(V_STRAIN) | VB(V_FLD),                       /* --no-legend */
    VB(V_PART) | VB(V_STRAIN) | VB(V_BLANK) | VB(V_DIESET) | VB(V_FORMING), /* grid lines */
    VB(V_PART) | VB(V_STRAIN),                      /* --from */
};

/* The shared options (cli_render.h) that apply to some views only, by name prefix. */
static const struct {
    const char *prefix;
    int opt;
} shared_opts[] = {
    {"--start", O_START},      {"--thesis-start", O_START}, {"--die", O_DIE},
    {"--transparent", O_DIE},  {"--camera", O_CAMERA},      {"--ortho", O_CAMERA},
    {"--fov", O_CAMERA},       {"--zoom", O_CAMERA},        {"--method", O_METHOD},
    {"--no-legend", O_LEGEND}, {"--no-grid", O_GRIDLINES},  {"--grid-step", O_GRIDLINES},
};
#define N_SHARED (sizeof shared_opts / sizeof shared_opts[0])

static void usage(FILE *f)
{
    fprintf(f,
            "usage: unstamp render FILE --view V --out F.png|F.ppm|F.gif|- [options]\n\n"
            "Draws one view of the part with unstamp's own rasteriser into an image (PNG,\n"
            "binary PPM or a one-frame GIF by the extension; '-' is PPM on standard output).\n\n"
            "views:\n"
            "  part      the shaded surface with its parameter grid (a whole part: its\n"
            "            face boundaries, outline and holes)\n"
            "  blank     the developed blank: mapped grid, trim line, start points, over or\n"
            "            beside the part's footprint (thesis figures 8 and 10); a whole\n"
            "            part's blank with its face boundaries, outline and holes\n"
            "  strain    a strain field or the formability zones on the part and/or the\n"
            "            blank, with its legend (figures 30 and 31)\n"
            "  fld       the forming-limit diagram: every triangle's (e2, e1), coloured by\n"
            "            zone, with the limit curve and the safety margin\n"
            "  gauss     the Gaussian sphere: normals, separating great circle, punch and\n"
            "            best direction (figures 24 and 25)\n"
            "  dieset    the press-forming assembly sized from the part (figure 33)\n"
            "  forming   one frame of the forming sequence at --w (figure 36)\n"
            "  loops     the face --surface DE in its parameter space: domain, knot lines,\n"
            "            the --grid base grid, the outer loop (blue) and holes (red)\n\n"
            "  --view V            one of the views above (required)\n"
            "  --out F             the image file (required); written atomically\n\n"
            "strain and fld:\n"
            "  --field F           major (default), minor, thinning, equivalent or zone\n"
            "  --on P              part, blank or both (default both, side by side)\n"
            "  --ramp R            spectrum (thesis 6.3: red compression, violet tension;\n"
            "                      the default) or viridis (perceptually uniform)\n"
            "  --bands N           N flat colour bands instead of a continuous ramp\n"
            "  --range LO,HI       the ramp's value range (default: the data's)\n"
            "  --smooth            per-vertex averages (default: the value of each triangle)\n\n");
    cli_strain_help(f);
    fprintf(f,
            "\npart and strain:\n"
            "  --from X,Y,Z        the view direction by hand: from the part towards the eye\n"
            "                      (framed to fit; default: from the side of the sheet the\n"
            "                      punch meets, tilted 30 deg about the part's long axis)\n\n"
            "part, blank and gauss:\n"
            "  --direction X,Y,Z   punch direction (default 0,0,1): the side the part view\n"
            "                      looks at (default: the side the sheet faces on the\n"
            "                      whole), the blank plane, the footprint and the punch\n"
            "                      arrow of the Gaussian sphere\n"
            "  --footprint P       blank: over (default), beside or none\n"
            "  --inward            gauss: orient the normals against S_u x S_v\n\n"
            "forming:\n"
            "  --w W               the hyperpatch parameter in [0, 1] (default 0.5):\n"
            "                      0 the start sheet, 1 the formed part, punch shut\n\n");
    cli_view_help(f, 0);
    fprintf(f, "\nThe die set and the forming sequence press along -z (the part's z axis "
               "points from\nthe die to the punch): orient the part that way.\n\n"
               "exit status: 0 success, 1 failure of the input or computation, 2 wrong usage\n");
}

static int parse_range(const char *s, double *lo, double *hi)
{
    char *end;
    *lo = strtod(s, &end);
    if (end == s || *end != ',') {
        return -1;
    }
    s = end + 1;
    *hi = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(*lo) || !isfinite(*hi) || !(*lo < *hi)) {
        return -1;
    }
    return 0;
}

/* Everything the command line asked for. */
typedef struct render_args {
    const char *path, *out;
    view v;
    cli_field field;
    int on_part, on_blank;
    ust_ramp_kind ramp;
    long bands;
    double range_lo, range_hi;
    int have_range, smooth;
    double dir[3], from[3];
    int have_dir, have_from, inward;
    int footprint; /* 0 none, 1 over, 2 beside */
    double w;
    cli_strain_opts so;
    cli_view_opts vo;
    const char *given[O_COUNT];
} render_args;

/* Parses argv into *a. Returns -1 to go on, or the exit status. */
static int parse_args(int argc, char **argv, render_args *a)
{
    const char *view_name = NULL;
    int i, r, k;
    memset(a, 0, sizeof *a);
    a->field = CLI_FIELD_MAJOR;
    a->on_part = a->on_blank = 1;
    a->ramp = UST_RAMP_SPECTRUM;
    a->dir[2] = 1.0;
    a->footprint = 1;
    a->w = 0.5;
    a->v = V_COUNT;
    cli_strain_opts_default(&a->so);
    cli_view_opts_default(&a->vo);
    int dashdash = 0, dd;
    for (i = 1; i < argc; i++) {
        const char *s = NULL, *arg = argv[i];
        if ((dd = cli_dashdash("render", argv, i, &dashdash, &a->path)) >= 0) {
            if (dd != 0) {
                return dd;
            }
            continue;
        }
        if (cli_flag(argv, i, "--help") || cli_flag(argv, i, "-h")) {
            usage(stdout);
            return CLI_OK;
        }
        if ((r = cli_opt_str(argc, argv, &i, "--view", &view_name)) != 0 ||
            (r = cli_opt_str(argc, argv, &i, "--out", &a->out)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            continue;
        }
        if ((r = cli_strain_parse(argc, argv, &i, &a->so)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            a->given[O_MATERIAL] = arg;
            continue;
        }
        if ((r = cli_view_parse("render", argc, argv, &i, &a->vo)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            for (k = 0; k < (int)N_SHARED; k++) {
                if (strncmp(arg, shared_opts[k].prefix, strlen(shared_opts[k].prefix)) == 0) {
                    a->given[shared_opts[k].opt] = arg;
                    break;
                }
            }
            continue;
        }
        if ((r = cli_opt_str(argc, argv, &i, "--field", &s)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            a->field = cli_field_find(s);
            if (a->field == CLI_FIELD_COUNT) {
                return cli_usage_error("render", "--field must be major, minor, thinning, "
                                                 "equivalent or zone, not '%s'",
                                       s);
            }
            a->given[O_FIELD] = arg;
        } else if ((r = cli_opt_str(argc, argv, &i, "--on", &s)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            a->on_part = strcmp(s, "part") == 0 || strcmp(s, "both") == 0;
            a->on_blank = strcmp(s, "blank") == 0 || strcmp(s, "both") == 0;
            if (!a->on_part && !a->on_blank) {
                return cli_usage_error("render", "--on must be part, blank or both, not '%s'",
                                       s);
            }
            a->given[O_ON] = arg;
        } else if ((r = cli_opt_str(argc, argv, &i, "--ramp", &s)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            if (strcmp(s, "spectrum") == 0) {
                a->ramp = UST_RAMP_SPECTRUM;
            } else if (strcmp(s, "viridis") == 0) {
                a->ramp = UST_RAMP_VIRIDIS;
            } else {
                return cli_usage_error("render", "--ramp must be spectrum or viridis, not '%s'",
                                       s);
            }
            a->given[O_RAMP] = arg;
        } else if ((r = cli_opt_long(argc, argv, &i, "--bands", &a->bands)) != 0) {
            if (r < 0 || a->bands < 2 || a->bands > 256) {
                return cli_usage_error("render", "--bands must be from 2 to 256");
            }
            a->given[O_BANDS] = arg;
        } else if ((r = cli_opt_str(argc, argv, &i, "--range", &s)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            if (parse_range(s, &a->range_lo, &a->range_hi) != 0) {
                return cli_usage_error("render", "--range must be LO,HI with LO < HI, not '%s'",
                                       s);
            }
            a->have_range = 1;
            a->given[O_RANGE] = arg;
        } else if ((r = cli_opt_dir(argc, argv, &i, "--direction", a->dir)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            if (a->dir[0] == 0 && a->dir[1] == 0 && a->dir[2] == 0) {
                return cli_usage_error("render", "--direction must not be zero");
            }
            a->have_dir = 1;
            a->given[O_DIRECTION] = arg;
        } else if ((r = cli_opt_dir(argc, argv, &i, "--from", a->from)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            if (a->from[0] == 0 && a->from[1] == 0 && a->from[2] == 0) {
                return cli_usage_error("render", "--from must not be zero");
            }
            a->have_from = 1;
            a->given[O_FROM] = arg;
        } else if ((r = cli_opt_str(argc, argv, &i, "--footprint", &s)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            if (strcmp(s, "none") == 0) {
                a->footprint = 0;
            } else if (strcmp(s, "over") == 0) {
                a->footprint = 1;
            } else if (strcmp(s, "beside") == 0) {
                a->footprint = 2;
            } else {
                return cli_usage_error("render", "--footprint must be over, beside or none");
            }
            a->given[O_FOOTPRINT] = arg;
        } else if ((r = cli_opt_real(argc, argv, &i, "--w", &a->w)) != 0) {
            if (r < 0 || !(a->w >= 0 && a->w <= 1)) {
                return cli_usage_error("render", "--w must be a number from 0 to 1");
            }
            a->given[O_W] = arg;
        } else if (cli_flag(argv, i, "--smooth")) {
            a->smooth = 1;
            a->given[O_SMOOTH] = arg;
        } else if (cli_flag(argv, i, "--inward")) {
            a->inward = 1;
            a->given[O_INWARD] = arg;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            return cli_usage_error("render", "unknown option '%s'", arg);
        } else if (a->path != NULL) {
            return cli_usage_error("render", "one input file only ('%s' and '%s')", a->path,
                                   arg);
        } else {
            a->path = arg;
        }
    }
    if (a->path == NULL) {
        return cli_usage_error("render", "no input file");
    }
    if (view_name == NULL) {
        return cli_usage_error("render", "--view is required (part, blank, strain, fld, "
                                         "gauss, dieset, forming or loops)");
    }
    for (k = 0; k < V_COUNT; k++) {
        if (strcmp(view_name, view_names[k]) == 0) {
            a->v = (view)k;
        }
    }
    if (a->v == V_COUNT) {
        return cli_usage_error("render", "unknown view '%s' (part, blank, strain, fld, gauss, "
                                         "dieset, forming or loops)",
                               view_name);
    }
    if (a->out == NULL) {
        return cli_usage_error("render", "--out is required (F.png, F.ppm, F.gif or - for PPM "
                                         "on standard output)");
    }
    if (cli_image_format_of(a->out) == CLI_IMAGE_UNKNOWN) {
        return cli_usage_error("render", "--out %s: unknown image type (use .png, .ppm or "
                                         ".gif, or - for PPM on standard output)",
                               a->out);
    }
    for (k = 0; k < O_COUNT; k++) {
        if (a->given[k] != NULL && (opt_views[k] & VB(a->v)) == 0) {
            return cli_usage_error("render", "%s does not apply to --view %s", a->given[k],
                                   view_names[a->v]);
        }
    }
    if (a->field == CLI_FIELD_ZONE && (a->given[O_RAMP] || a->given[O_BANDS] ||
                                       a->given[O_RANGE] || a->given[O_SMOOTH])) {
        return cli_usage_error("render", "--field zone is a category per triangle: --ramp, "
                                         "--bands, --range and --smooth do not apply");
    }
    if (cli_view_check("render", &a->vo) != 0) {
        return CLI_USAGE;
    }
    if (a->have_from && (a->vo.have_cam_dir || a->vo.have_eye)) {
        return cli_usage_error("render", "--from excludes --camera-dir and --camera-eye");
    }
    return -1;
}

/* The blank (and strains) the views blank, strain and fld need. */
static int develop(cli_env *env, const render_args *a, const ust_grid *g, ust_blank *b)
{
    ust_develop_opts o = cli_blank_opts(a->vo.method, a->have_dir ? a->dir : NULL);
    return cli_blank_develop(env, a->path, g, &o, b);
}

static int strains(cli_env *env, const render_args *a, const ust_grid *g, const ust_blank *b,
                   cli_strain_result *res)
{
    ust_material mat;
    int rc = cli_strain_material("render", &a->so, &mat);
    if (rc != 0) {
        return rc;
    }
    return cli_strain_run(env, a->path, g, b, &mat, a->so.margin, res);
}

static ust_vec3 v3(const double d[3])
{
    ust_vec3 r;
    r.x = (ust_real)d[0];
    r.y = (ust_real)d[1];
    r.z = (ust_real)d[2];
    return r;
}

/* The part and strain views: the view direction --from, or the side of the sheet the
 * punch meets along --direction (the punch comes from +direction); without either the
 * views estimate the punch side from the sheet, as the report's pictures do. */
static void part_view(const render_args *a, ust_scene_opts *so)
{
    if (a->have_from) {
        so->view_dir = v3(a->from);
    } else if (a->have_dir) {
        so->punch = v3(a->dir);
    }
}

/* The field --field of a strain result with --smooth, --ramp, --bands and --range. */
static ust_status field_of(const render_args *a, const cli_strain_result *res,
                           ust_scalar_field *f, cli_zone_map *zm, ust_arena *out)
{
    ust_status st = cli_scene_field(&res->field, &res->verdict, a->field, a->smooth != 0,
                                    a->ramp, f, zm, out);
    if (st == UST_OK) {
        f->bands = (unsigned)a->bands;
        if (a->have_range) {
            f->lo = (ust_real)a->range_lo;
            f->hi = (ust_real)a->range_hi;
        }
    }
    return st;
}

/* The strain or FLD view of a strain result: of grid g with blank b, or of mesh m with
 * blank mb. */
static ust_status strain_view(cli_env *env, const render_args *a, const cli_strain_result *res,
                              const ust_grid *g, const ust_blank *b, const ust_mesh *m,
                              const ust_mesh_blank *mb, const ust_scene_opts *so,
                              ust_image *img, ust_diag *d)
{
    cli_zone_map zm;
    ust_status st;
    if (a->v == V_STRAIN) {
        ust_scalar_field f;
        st = field_of(a, res, &f, &zm, &env->out);
        if (st == UST_OK && m != NULL) {
            st = ust_scene_strain_mesh(m, a->on_part != 0, a->on_blank ? mb : NULL, &f, so, img,
                                       &env->out, &env->scratch, d);
        } else if (st == UST_OK) {
            st = ust_scene_strain(a->on_part ? g : NULL, a->on_blank ? b : NULL, &f, so, img,
                                  &env->out, &env->scratch, d);
        }
    } else {
        ust_fld_data fd;
        st = cli_scene_fld(&res->field, &res->verdict, &fd, &zm, &env->out);
        if (st == UST_OK) {
            st = ust_scene_fld(&fd, so, img, &env->out, &env->scratch, d);
        }
    }
    return st;
}

/* The Gaussian map of grid g or (g NULL) mesh m into *st; returns CLI_FAIL when the grid's
 * map failed (printed), else 0. */
static int gauss_view(cli_env *env, const render_args *a, const ust_grid *g, const ust_mesh *m,
                      const ust_scene_opts *so, ust_image *img, ust_diag *d, ust_status *st)
{
    ust_vis_opts vo;
    ust_vis_result vr;
    ust_gmap gm;
    ust_vec3 circle, best;
    ust_vis_orient orient = a->inward ? UST_VIS_INWARD : UST_VIS_OUTWARD;
    ust_vis_opts_default(&vo);
    vo.direction = v3(a->dir);
    *st = UST_OK;
    if (m == NULL) {
        if (cli_visibility_grid(env, a->path, g, orient, &vo, &gm, &vr) != 0) {
            return CLI_FAIL;
        }
    } else {
        *st = ust_vis_gmap_mesh(m, orient, &gm, &env->out, d);
        if (*st == UST_OK) {
            ust_diag_clear(d);
            *st = ust_vis_analyse(&gm, &vo, &vr, &env->scratch, d);
        }
    }
    if (*st == UST_OK) {
        ust_scene_gauss_dirs(&vr, &circle, &best);
        *st = ust_scene_gauss(gm.n, gm.count, circle, v3(a->dir), best, so, img, &env->out,
                              &env->scratch, d);
    }
    return 0;
}

/* Every view of a whole part: the mesh views of ust_scene.h. */
static int render_mesh(cli_env *env, render_args *a, uint64_t t0)
{
    cli_partmesh pm;
    cli_develop_mesh dm;
    ust_scene_opts so;
    ust_image img;
    ust_diag d;
    ust_status st = UST_OK;
    int rc;
    if ((rc = cli_view_load_mesh(env, "render", a->path, &a->vo, &pm)) != CLI_OK) {
        return rc;
    }
    cli_view_scene_opts_mesh(&a->vo, &pm.mesh, &so);
    ust_diag_clear(&d);
    if (a->v == V_PART || a->v == V_STRAIN) {
        part_view(a, &so);
    }
    if (a->v == V_BLANK || a->v == V_STRAIN || a->v == V_FLD ||
        (a->v == V_FORMING && a->vo.start == CLI_START_BLANK)) {
        cli_progress(env, "%s: developing the blank of %u triangles", a->path,
                     (unsigned)pm.mesh.triangle_count);
        if (cli_view_develop_mesh(env, a->path, a->have_dir ? a->dir : NULL, &pm, &dm) != 0) {
            return CLI_FAIL;
        }
    }
    switch (a->v) {
    case V_PART:
        st = ust_scene_part_mesh(&pm.mesh, &so, &img, &env->out, &env->scratch, &d);
        break;
    case V_BLANK:
        st = ust_scene_blank_mesh(&dm.b, &pm.mesh, a->footprint != 0, v3(a->dir),
                                  a->footprint == 1, &so, &img, &env->out, &env->scratch, &d);
        break;
    case V_STRAIN:
    case V_FLD: {
        cli_strain_result res;
        ust_material mat;
        if ((rc = cli_strain_material("render", &a->so, &mat)) != 0 ||
            (rc = cli_strain_run_mesh(env, a->path, &pm, &dm.b, &mat, a->so.margin, &res)) != 0) {
            return rc;
        }
        st = strain_view(env, a, &res, NULL, NULL, &pm.mesh, &dm.b, &so, &img, &d);
        break;
    }
    case V_GAUSS:
        if (gauss_view(env, a, NULL, &pm.mesh, &so, &img, &d, &st) != 0) {
            return CLI_FAIL;
        }
        break;
    case V_DIESET:
        st = ust_scene_dieset_mesh(&pm.mesh, &a->vo.dims, &so, &img, &env->out, &env->scratch,
                                   &d);
        break;
    case V_FORMING:
    default: {
        cli_forming fm;
        st = cli_forming_init_mesh(&fm, &pm.mesh, a->vo.start, &dm.b, &env->out, &d);
        if (st == UST_OK) {
            st = cli_forming_frame(&fm, (ust_real)a->w, &a->vo.dims, &so, &img, &env->out,
                                   &env->scratch, &d);
        }
        break;
    }
    }
    if (st != UST_OK) {
        return cli_view_fail(a->path, view_names[a->v], st, &d);
    }
    if ((rc = cli_image_write(env, &img, a->out)) != 0) {
        return rc;
    }
    cli_progress(env, "render: %s view of %s (whole part, %u triangles), %ux%u, in %.0f ms -> %s",
                 view_names[a->v], a->path, (unsigned)pm.mesh.triangle_count, (unsigned)img.w,
                 (unsigned)img.h, cli_ms_since(t0), a->out);
    return CLI_OK;
}

int cli_cmd_render(cli_env *env, int argc, char **argv)
{
    render_args a;
    cli_part part;
    ust_grid g;
    ust_scene_opts so;
    ust_image img;
    ust_diag d;
    ust_status st = UST_OK;
    int rc = parse_args(argc, argv, &a);
    uint64_t t0 = ust_port_ticks();
    if (rc >= 0) {
        return rc;
    }
    if (a.v == V_STRAIN || a.v == V_FLD) {
        /* Refuse a bad material or margin before the expensive part. */
        ust_material mat;
        ust_flc flc;
        if ((rc = cli_strain_material("render", &a.so, &mat)) != 0) {
            return rc;
        }
        ust_diag_clear(&d);
        if (ust_flc_init(&mat, (ust_real)a.so.margin, &flc, &d) != UST_OK) {
            return cli_usage_error("render", "%s", d.msg);
        }
    }
    if (a.v == V_LOOPS) {
        if (cli_loops_image(env, a.path, &a.vo, &img) != CLI_OK) {
            return CLI_FAIL;
        }
        if ((rc = cli_image_write(env, &img, a.out)) != 0) {
            return rc;
        }
        cli_progress(env, "render: loops view of %s, %ux%u, in %.0f ms -> %s", a.path,
                     (unsigned)img.w, (unsigned)img.h, cli_ms_since(t0), a.out);
        return CLI_OK;
    }
    {
        int whole = 0;
        if ((rc = cli_view_choose(env, "render", a.path, &a.vo, a.v == V_FORMING, &whole)) !=
            0) {
            return rc;
        }
        if (whole) {
            return render_mesh(env, &a, t0);
        }
    }
    if (cli_view_load(env, a.path, &a.vo, &part, &g) != 0) {
        return CLI_FAIL;
    }
    cli_view_scene_opts(&a.vo, &g, &so);
    ust_diag_clear(&d);
    if (a.v == V_PART || a.v == V_STRAIN) {
        part_view(&a, &so);
    }
    switch (a.v) {
    case V_PART:
        st = ust_scene_part(&g, &so, &img, &env->out, &env->scratch, &d);
        break;
    case V_BLANK: {
        ust_blank b;
        if (develop(env, &a, &g, &b) != 0) {
            return CLI_FAIL;
        }
        st = ust_scene_blank(&b, a.footprint != 0 ? &g : NULL, v3(a.dir), a.footprint == 1, &so,
                             &img, &env->out, &env->scratch, &d);
        break;
    }
    case V_STRAIN:
    case V_FLD: {
        ust_blank b;
        cli_strain_result res;
        if (develop(env, &a, &g, &b) != 0) {
            return CLI_FAIL;
        }
        if ((rc = strains(env, &a, &g, &b, &res)) != 0) {
            return rc;
        }
        st = strain_view(env, &a, &res, &g, &b, NULL, NULL, &so, &img, &d);
        break;
    }
    case V_GAUSS:
        if (gauss_view(env, &a, &g, NULL, &so, &img, &d, &st) != 0) {
            return CLI_FAIL;
        }
        break;
    case V_DIESET:
        st = ust_scene_dieset(&g, &a.vo.dims, &so, &img, &env->out, &env->scratch, &d);
        break;
    case V_FORMING:
    default: {
        cli_forming fm;
        ust_blank b;
        if (a.vo.start == CLI_START_BLANK && develop(env, &a, &g, &b) != 0) {
            return CLI_FAIL;
        }
        st = cli_forming_init(&fm, &g, &part.surface, a.vo.start, &b, &env->out, &d);
        if (st == UST_OK) {
            st = cli_forming_frame(&fm, (ust_real)a.w, &a.vo.dims, &so, &img, &env->out,
                                   &env->scratch, &d);
        }
        break;
    }
    }
    if (st != UST_OK) {
        return cli_view_fail(a.path, view_names[a.v], st, &d);
    }
    if ((rc = cli_image_write(env, &img, a.out)) != 0) {
        return rc;
    }
    cli_progress(env, "render: %s view of %s, %ux%u, in %.0f ms -> %s", view_names[a.v], a.path,
                 (unsigned)img.w, (unsigned)img.h, cli_ms_since(t0), a.out);
    return CLI_OK;
}
