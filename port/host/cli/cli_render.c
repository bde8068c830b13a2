/* Options shared by `unstamp render` and `unstamp animate` (see cli_render.h).
 * SPDX-License-Identifier: MIT
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include "cli_blank.h"
#include "cli_render.h"

void cli_view_opts_default(cli_view_opts *v)
{
    memset(v, 0, sizeof *v);
    v->w = CLI_SIZE_W_DEFAULT;
    v->h = CLI_SIZE_H_DEFAULT;
    v->m = v->n = CLI_GRID_DEFAULT;
    v->zoom = 1.0;
    ust_dieset_dims_default(&v->dims);
    v->start = CLI_START_BLANK;
    cli_partmesh_opts_init(&v->po);
    v->po.auto_side = 1;
}

/* The die-set dimensions by name (the fields of ust_dieset_dims). */
static const struct {
    const char *name;
    size_t offset;
} die_params[] = {
    {"punch_holder_thickness", offsetof(ust_dieset_dims, punch_holder_thickness)},
    {"die_holder_thickness", offsetof(ust_dieset_dims, die_holder_thickness)},
    {"holder_margin", offsetof(ust_dieset_dims, holder_margin)},
    {"flange_width", offsetof(ust_dieset_dims, flange_width)},
    {"flange_thickness", offsetof(ust_dieset_dims, flange_thickness)},
    {"post_diameter", offsetof(ust_dieset_dims, post_diameter)},
    {"post_gap", offsetof(ust_dieset_dims, post_gap)},
    {"post_shorter_by", offsetof(ust_dieset_dims, post_shorter_by)},
    {"bushing_diameter", offsetof(ust_dieset_dims, bushing_diameter)},
    {"bushing_length", offsetof(ust_dieset_dims, bushing_length)},
    {"die_base", offsetof(ust_dieset_dims, die_base)},
    {"punch_base", offsetof(ust_dieset_dims, punch_base)},
    {"clearance", offsetof(ust_dieset_dims, clearance)},
    {"opening", offsetof(ust_dieset_dims, opening)},
};
#define N_DIE_PARAMS (sizeof die_params / sizeof die_params[0])

static int parse_die(const char *cmd, const char *s, ust_dieset_dims *d)
{
    const char *eq = strchr(s, '=');
    size_t k, nl;
    char *end;
    double val;
    if (eq == NULL) {
        cli_usage_error(cmd, "--die needs NAME=MM, e.g. --die clearance=1.5");
        return -1;
    }
    nl = (size_t)(eq - s);
    for (k = 0; k < N_DIE_PARAMS; k++) {
        if (strlen(die_params[k].name) == nl && strncmp(die_params[k].name, s, nl) == 0) {
            break;
        }
    }
    if (k == N_DIE_PARAMS) {
        cli_usage_error(cmd, "--die: unknown dimension '%.*s' (see --help)", (int)nl, s);
        return -1;
    }
    val = strtod(eq + 1, &end);
    if (end == eq + 1 || *end != '\0' || !isfinite(val) ||
        (val < 0 && strcmp(die_params[k].name, "opening") != 0)) {
        cli_usage_error(cmd, "--die %s: '%s' is not a length in mm >= 0", die_params[k].name,
                        eq + 1);
        return -1;
    }
    *(ust_real *)(void *)((unsigned char *)d + die_params[k].offset) = (ust_real)val;
    return 1;
}

static int nonzero(const double v[3])
{
    return v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0;
}

int cli_view_parse(const char *cmd, int argc, char **argv, int *i, cli_view_opts *v)
{
    const char *s;
    int r;
    if ((r = cli_opt_size(argc, argv, i, cmd, "--size", &v->w, &v->h)) != 0) {
        return r;
    }
    if ((r = cli_opt_grid(argc, argv, i, "--grid", &v->m, &v->n)) != 0) {
        v->grid_given = r > 0;
        return r;
    }
    if ((r = cli_partmesh_parse_opt(cmd, argc, argv, i, &v->po)) != 0) {
        if (r != 1) {
            return -1;
        }
        v->part_opt = 1;
        return 1;
    }
    if ((r = cli_opt_long(argc, argv, i, "--surface", &v->de)) != 0) {
        if (r > 0 && v->de <= 0) {
            cli_usage_error(cmd, "--surface needs a DE number > 0");
            return -1;
        }
        return r;
    }
    if ((r = cli_opt_dir(argc, argv, i, "--camera-dir", v->cam_dir)) != 0) {
        if (r > 0 && !nonzero(v->cam_dir)) {
            cli_usage_error(cmd, "--camera-dir must not be zero");
            return -1;
        }
        v->have_cam_dir = 1;
        return r;
    }
    if ((r = cli_opt_dir(argc, argv, i, "--camera-up", v->cam_up)) != 0) {
        if (r > 0 && !nonzero(v->cam_up)) {
            cli_usage_error(cmd, "--camera-up must not be zero");
            return -1;
        }
        v->have_cam_up = 1;
        return r;
    }
    if ((r = cli_opt_vec3(argc, argv, i, "--camera-eye", v->eye)) != 0) {
        v->have_eye = 1;
        return r;
    }
    if ((r = cli_opt_vec3(argc, argv, i, "--camera-target", v->target)) != 0) {
        v->have_target = 1;
        return r;
    }
    if ((r = cli_opt_real(argc, argv, i, "--fov", &v->fov_deg)) != 0) {
        if (r > 0 && !(v->fov_deg >= 1 && v->fov_deg <= 150)) {
            cli_usage_error(cmd, "--fov must be from 1 to 150 degrees");
            return -1;
        }
        return r;
    }
    if ((r = cli_opt_real(argc, argv, i, "--zoom", &v->zoom)) != 0) {
        if (r > 0 && !(v->zoom >= 0.1 && v->zoom <= 10)) {
            cli_usage_error(cmd, "--zoom must be from 0.1 to 10");
            return -1;
        }
        return r;
    }
    if ((r = cli_opt_str(argc, argv, i, "--title", &v->title)) != 0) {
        return r;
    }
    if ((r = cli_opt_long(argc, argv, i, "--grid-step", &v->grid_step)) != 0) {
        if (r > 0 && (v->grid_step < 1 || v->grid_step > UST_GRID_MAX)) {
            cli_usage_error(cmd, "--grid-step must be a positive number of grid lines");
            return -1;
        }
        return r;
    }
    if ((r = cli_opt_str(argc, argv, i, "--die", &s)) != 0) {
        v->have_dims = 1;
        return r < 0 ? -1 : parse_die(cmd, s, &v->dims);
    }
    if ((r = cli_opt_str(argc, argv, i, "--start", &s)) != 0) {
        if (r > 0) {
            cli_start st = cli_start_find(s);
            if (st == CLI_START_COUNT) {
                cli_usage_error(cmd, "--start must be blank, flat or thesis, not '%s'", s);
                return -1;
            }
            if (v->have_start && st != v->start) {
                cli_usage_error(cmd, "two different starts (--start, --thesis-start)");
                return -1;
            }
            v->start = st;
            v->have_start = 1;
        }
        return r;
    }
    if ((r = cli_opt_str(argc, argv, i, "--method", &v->method)) != 0) {
        if (r > 0 && strcmp(v->method, "robust") != 0 && strcmp(v->method, "thesis") != 0) {
            cli_usage_error(cmd, "--method must be robust or thesis, not '%s'", v->method);
            return -1;
        }
        return r;
    }
    if (cli_flag(argv, *i, "--thesis-start")) {
        if (v->have_start && v->start != CLI_START_THESIS) {
            cli_usage_error(cmd, "two different starts (--start, --thesis-start)");
            return -1;
        }
        v->start = CLI_START_THESIS;
        v->have_start = 1;
        return 1;
    }
    if (cli_flag(argv, *i, "--no-transform")) {
        v->no_transform = 1;
    } else if (cli_flag(argv, *i, "--ortho")) {
        v->ortho = 1;
    } else if (cli_flag(argv, *i, "--no-grid")) {
        v->no_grid = 1;
    } else if (cli_flag(argv, *i, "--no-legend")) {
        v->no_legend = 1;
    } else if (cli_flag(argv, *i, "--transparent")) {
        v->transparent = 1;
    } else {
        return 0;
    }
    return 1;
}

int cli_view_check(const char *cmd, const cli_view_opts *v)
{
    if (v->have_eye != v->have_target) {
        return cli_usage_error(cmd, "--camera-eye and --camera-target go together");
    }
    if (v->have_eye) {
        double d[3];
        int k;
        for (k = 0; k < 3; k++) {
            d[k] = v->target[k] - v->eye[k];
        }
        if (!nonzero(d)) {
            return cli_usage_error(cmd, "--camera-eye and --camera-target must differ");
        }
        if (v->have_cam_dir) {
            return cli_usage_error(cmd, "--camera-dir and --camera-eye exclude each other");
        }
    }
    return 0;
}

static ust_vec3 vec3(const double v[3])
{
    ust_vec3 r;
    r.x = (ust_real)v[0];
    r.y = (ust_real)v[1];
    r.z = (ust_real)v[2];
    return r;
}

/* cli_view_scene_opts with the part's box [lo, hi] (have_box 0: none). */
static void scene_opts_box(cli_view_opts *v, int have_box, ust_vec3 lo, ust_vec3 hi,
                           ust_scene_opts *o);

void cli_view_scene_opts(cli_view_opts *v, const ust_grid *g, ust_scene_opts *o)
{
    ust_vec3 lo = {0, 0, 0}, hi = {0, 0, 0};
    if (g != NULL) {
        ust_grid_bbox(g, &lo, &hi);
    }
    scene_opts_box(v, g != NULL, lo, hi, o);
}

void cli_view_scene_opts_mesh(cli_view_opts *v, const ust_mesh *m, ust_scene_opts *o)
{
    ust_vec3 lo = {0, 0, 0}, hi = {0, 0, 0};
    int have = m != NULL && ust_mesh_bbox(m, &lo, &hi);
    scene_opts_box(v, have, lo, hi, o);
}

static void scene_opts_box(cli_view_opts *v, int have_box, ust_vec3 lo, ust_vec3 hi,
                           ust_scene_opts *o)
{
    ust_scene_opts_default(o, (uint32_t)v->w, (uint32_t)v->h);
    o->title = v->title;
    o->projection = v->ortho ? UST_PROJ_ORTHO : UST_PROJ_PERSPECTIVE;
    if (v->fov_deg > 0) {
        o->fov_y = (ust_real)(v->fov_deg * 3.14159265358979323846 / 180.0);
    }
    /* --zoom 2 shows the object twice as large: the framing margin (relative border,
     * default 0.06) becomes (1 + margin) / zoom - 1, down to the framer's -0.9. */
    if (v->zoom != 1.0) {
        double mg = (1.0 + (double)o->margin) / v->zoom - 1.0;
        o->margin = (ust_real)(mg < -0.9 ? -0.9 : mg);
    }
    if (v->have_cam_dir) {
        o->view_dir = vec3(v->cam_dir);
    }
    if (v->have_cam_up) {
        o->up = vec3(v->cam_up);
    }
    o->grid_lines = !v->no_grid;
    o->grid_step = (uint32_t)v->grid_step;
    o->legend = !v->no_legend;
    o->transparent = v->transparent != 0;
    if (v->have_eye && have_box) {
        /* An explicit camera: near and far enclose a sphere around the part generous
         * enough for the die set (its holders, posts and opening stay within about the
         * part's diagonal plus 300 mm of it). */
        ust_vec3 eye = vec3(v->eye), tgt = vec3(v->target), up;
        double c[3], f[3], len = 0, along = 0, r, dist, zn;
        int k;
        c[0] = 0.5 * ((double)lo.x + (double)hi.x);
        c[1] = 0.5 * ((double)lo.y + (double)hi.y);
        c[2] = 0.5 * ((double)lo.z + (double)hi.z);
        r = 0.5 * sqrt(((double)hi.x - (double)lo.x) * ((double)hi.x - (double)lo.x) +
                       ((double)hi.y - (double)lo.y) * ((double)hi.y - (double)lo.y) +
                       ((double)hi.z - (double)lo.z) * ((double)hi.z - (double)lo.z));
        r = 2.0 * r + 300.0;
        for (k = 0; k < 3; k++) {
            f[k] = v->target[k] - v->eye[k];
            len += f[k] * f[k];
        }
        len = sqrt(len);
        for (k = 0; k < 3; k++) {
            along += (c[k] - v->eye[k]) * f[k] / len;
        }
        up = v->have_cam_up ? vec3(v->cam_up) : vec3((const double[3]){0, 0, 1});
        if (fabs(f[2] / len) > 0.999 && !v->have_cam_up) {
            up = vec3((const double[3]){0, 1, 0}); /* looking straight down or up */
        }
        memset(&v->camera, 0, sizeof v->camera);
        v->camera.projection = o->projection;
        v->camera.fov_y = o->fov_y;
        ust_camera_look_at(&v->camera, eye, tgt, up);
        dist = along;
        if (o->projection == UST_PROJ_ORTHO) {
            v->camera.half_height = (ust_real)(len * tan(0.5 * (double)o->fov_y));
            v->camera.z_near = (ust_real)(dist - r);
            v->camera.z_far = (ust_real)(dist + r);
        } else {
            zn = dist - r;
            if (zn < 0.02 * (dist + r)) {
                zn = 0.02 * (dist + r);
            }
            v->camera.z_near = (ust_real)zn;
            v->camera.z_far = (ust_real)(dist + r);
        }
        o->camera = &v->camera;
    }
}

int cli_view_choose(cli_env *env, const char *cmd, const char *path, const cli_view_opts *v,
                    int forming, int *whole)
{
    int kind = CLI_PARTMESH_OTHER;
    const char *popt = v->po.faces != NULL  ? "--faces"
                       : v->po.side != NULL ? "--side"
                                            : "the part-mesh options";
    *whole = 0;
    if (v->de > 0) {
        if (v->part_opt) {
            return cli_usage_error(cmd, "%s takes the whole part; --surface picks one surface "
                                   "on a grid", popt);
        }
        return 0;
    }
    kind = cli_partmesh_kind(env, path);
    if (kind < 0) {
        return CLI_FAIL;
    }
    *whole = kind == CLI_PARTMESH_FACES || kind == CLI_PARTMESH_MESH ||
             (v->part_opt && kind == CLI_PARTMESH_SURFACE);
    if (!*whole) {
        return 0;
    }
    if (v->method != NULL && strcmp(v->method, "thesis") == 0) {
        return cli_usage_error(cmd, "--method thesis develops one surface's grid, not a whole "
                               "part: give --surface DE, or use the robust method");
    }
    if (v->no_transform) {
        return cli_usage_error(cmd, "--no-transform applies to one surface on a grid "
                               "(--surface DE), not to a whole part");
    }
    if (forming && v->start == CLI_START_THESIS) {
        return cli_usage_error(cmd, "--start thesis is the hyperpatch of one surface's box "
                               "(appendix B): give --surface DE, or start a whole part from "
                               "its blank (the default) or flat");
    }
    return 0;
}

int cli_view_load_mesh(cli_env *env, const char *cmd, const char *path, cli_view_opts *v,
                       cli_partmesh *pm)
{
    v->po.de = 0;
    if (v->grid_given) {
        v->po.m = v->m;
        v->po.n = v->n;
        v->po.have_grid = 1;
    }
    return cli_partmesh_load(env, cmd, path, &v->po, pm);
}

int cli_view_develop_mesh(cli_env *env, const char *path, const double *dir,
                          const cli_partmesh *pm, cli_develop_mesh *dm)
{
    cli_develop_args da;
    cli_develop_stats dst;
    cli_develop_args_init(&da);
    da.opts = cli_blank_opts(NULL, dir);
    da.input = path;
    return cli_develop_mesh_run(env, &da, pm, dm, &dst);
}

int cli_view_load(cli_env *env, const char *path, const cli_view_opts *v, cli_part *part,
                  ust_grid *g)
{
    if (cli_load_part(env, path, v->de, v->no_transform, part) != 0) {
        return CLI_FAIL;
    }
    return cli_tessellate(env, part, v->m, v->n, 1, g);
}

void cli_view_help(FILE *f, int animate)
{
    fprintf(f,
            "part:\n"
            "  FILE is an IGES or STEP file or a mesh (STL, OBJ, PLY). The whole part is\n"
            "  drawn as one mesh (every usable face stitched; a sheet solid's --side,\n"
            "  default mid; holes stay holes; face boundaries drawn as its lines) for a\n"
            "  mesh file, a STEP file, an IGES file with several surfaces or a trimmed\n"
            "  one, or with a part option below; one surface on a uniform grid with\n"
            "  --surface DE or for an IGES file of exactly one untrimmed surface.\n"
            "  --surface DE        one surface entity on its grid\n"
            "  --grid MxN          tessellation grid of one surface (default %dx%d)\n"
            "  --no-transform      ignore entity 124 transformations\n"
            "  --method M          blank development: robust (default) or thesis\n\n"
            "image:\n"
            "  --size WxH          pixels (default %dx%d)\n"
            "  --title T           the title line ('' for none; default: the view's)\n"
            "  --no-grid           no parameter grid lines over surfaces\n"
            "  --grid-step K       every K-th grid line (default: about 16 lines)\n",
            CLI_GRID_DEFAULT, CLI_GRID_DEFAULT, CLI_SIZE_W_DEFAULT, CLI_SIZE_H_DEFAULT);
    if (!animate) {
        fprintf(f, "  --no-legend         no colour legend on scalar views\n");
    }
    fprintf(f, "\npart options (whole parts):\n");
    cli_partmesh_help(f);
    fprintf(f,
            "\ncamera (3D views; the default looks from a view's own direction, framed to fit):\n"
            "  --camera-dir X,Y,Z  direction from the object towards the eye (0,0,1: from\n"
            "                      above); the object stays framed to fit the image\n"
            "  --camera-up X,Y,Z   the direction that is up in the image (default 0,0,1)\n"
            "  --camera-eye X,Y,Z --camera-target X,Y,Z\n"
            "                      an explicit camera in part coordinates (mm), no framing\n"
            "  --ortho             orthographic projection (default perspective)\n"
            "  --fov DEG           vertical field of view (default 28.6); with --ortho and\n"
            "                      --camera-eye it sets the visible height at the target\n"
            "  --zoom F            F times larger than the framing that just fits (default 1)\n\n");
    {
        /* The defaults come from the core's one statement of them, not a copy. */
        ust_dieset_dims dd;
        ust_dieset_dims_default(&dd);
        fprintf(f,
                "die set (views dieset, forming; dimensions in mm):\n"
                "  --transparent       holders and punch half transparent\n"
                "  --die NAME=MM       set one dimension (default): punch_holder_thickness\n"
                "                      (%g), die_holder_thickness (%g), holder_margin (%g),\n"
                "                      flange_width (%g), flange_thickness (%g), post_diameter\n"
                "                      (%g), post_gap (%g), post_shorter_by (%g),\n"
                "                      bushing_diameter (%g), bushing_length (%g), die_base\n"
                "                      (%g), punch_base (%g), clearance (%g), opening (< 0, the\n"
                "                      default: the part's height + 25.4)\n\n",
                (double)dd.punch_holder_thickness, (double)dd.die_holder_thickness,
                (double)dd.holder_margin, (double)dd.flange_width, (double)dd.flange_thickness,
                (double)dd.post_diameter, (double)dd.post_gap, (double)dd.post_shorter_by,
                (double)dd.bushing_diameter, (double)dd.bushing_length, (double)dd.die_base,
                (double)dd.punch_base, (double)dd.clearance);
    }
    fprintf(f,
            "forming sequence:\n"
            "  --start S           where the sheet starts at w = 0: blank (default, the\n"
            "                      developed blank on the die's top plane), flat (the part's\n"
            "                      grid flattened onto that plane) or thesis (appendix B:\n"
            "                      the bounding box's rectangle at its lowest z)\n"
            "  --thesis-start      the same as --start thesis\n");
}

int cli_view_fail(const char *path, const char *what, ust_status st, const ust_diag *d)
{
    ust_diag e = *d;
    if (e.msg[0] == '\0') {
        /* No message: name the stage; the views' own messages already say which. */
        ust_diag_set(&e, st, "%s", ust_status_str(st));
        if (e.stage == NULL) {
            e.stage = what;
        }
    }
    cli_error_diag(path, &e);
    if (st == UST_ENOMEM) {
        cli_error("out of arena memory; give more with --arena-bytes");
    }
    return CLI_FAIL;
}
