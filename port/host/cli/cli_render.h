/* Options shared by `unstamp render` and `unstamp animate`: the part, the image, the
 * camera, the die set and the start of the forming sequence (hosted CLI code).
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_CLI_RENDER_H
#define UST_CLI_RENDER_H

#include "cli.h"
#include "cli_develop.h"
#include "cli_partmesh.h"
#include "cli_scene.h"

typedef struct cli_view_opts {
    long w, h;               /* --size */
    long m, n;               /* --grid */
    long de;                 /* --surface, 0: the largest */
    int no_transform;        /* --no-transform */
    double cam_dir[3];       /* --camera-dir, from the object towards the eye */
    int have_cam_dir;
    double cam_up[3];        /* --camera-up */
    int have_cam_up;
    double eye[3], target[3]; /* --camera-eye, --camera-target */
    int have_eye, have_target;
    int ortho;               /* --ortho */
    double fov_deg;          /* --fov, 0: the default */
    double zoom;             /* --zoom, 1: the default framing */
    const char *title;       /* --title, NULL: the view's own */
    int no_grid;             /* --no-grid */
    long grid_step;          /* --grid-step, 0: automatic */
    int no_legend;           /* --no-legend */
    int transparent;         /* --transparent */
    ust_dieset_dims dims;    /* --die NAME=MM */
    int have_dims;
    cli_start start;         /* --start, --thesis-start */
    int have_start;
    const char *method;      /* --method robust|thesis (blank development) */
    ust_camera camera;       /* built by cli_view_scene_opts from eye and target */
    int grid_given;          /* --grid was on the command line */
    cli_partmesh_opts po;    /* --faces, --side, --tolerance, ... (whole parts) */
    int part_opt;            /* one of them was given */
} cli_view_opts;

/* Fills `v` with the defaults (the sizes above, developed-blank start). */
void cli_view_opts_default(cli_view_opts *v);

/* Parses one shared option at argv[*i] for command `cmd`. Returns 1 if it matched
 * (advancing *i past its value), 0 if argv[*i] is none of them, -1 on a bad value (a usage
 * error is printed; the command returns CLI_USAGE). */
int cli_view_parse(const char *cmd, int argc, char **argv, int *i, cli_view_opts *v);

/* Checks the combination of options (eye with target, ...). 0 or CLI_USAGE (printed). */
int cli_view_check(const char *cmd, const cli_view_opts *v);

/* The scene options for grid `g` (its box places an explicit camera's near and far
 * planes). `v` keeps the camera that o->camera may point to. */
void cli_view_scene_opts(cli_view_opts *v, const ust_grid *g, ust_scene_opts *o);

/* cli_view_scene_opts for a whole part: the box of mesh m places an explicit camera. */
void cli_view_scene_opts_mesh(cli_view_opts *v, const ust_mesh *m, ust_scene_opts *o);

/* The path of command `cmd` for input `path`, as develop and strain choose it: *whole = 1
 * for a whole part (an IGES file of several or trimmed faces, a STEP file, a mesh file,
 * or any file with a part option such as --faces or --side), 0 for one surface on a grid
 * (--surface DE, an IGES file of one untrimmed surface). Refuses, as usage errors, the
 * part options with --surface and, on a whole part, --method thesis and --no-transform
 * (and --start thesis when `forming`). Returns 0, CLI_USAGE or CLI_FAIL (printed). */
int cli_view_choose(cli_env *env, const char *cmd, const char *path, const cli_view_opts *v,
                    int forming, int *whole);

/* Loads the whole part of `path` (cli_partmesh_load, a sheet solid on its mid skin unless
 * --side; --grid for a single untrimmed surface when given). 0 or the loader's status. */
int cli_view_load_mesh(cli_env *env, const char *cmd, const char *path, cli_view_opts *v,
                       cli_partmesh *pm);

/* The blank of whole part *pm (cli_develop_mesh_run, robust method, blank plane across
 * `dir` or 0,0,1 when NULL) for input `path`. 0 or CLI_FAIL (printed). */
int cli_view_develop_mesh(cli_env *env, const char *path, const double *dir,
                          const cli_partmesh *pm, cli_develop_mesh *dm);

/* Loads the part and tessellates it (normals too) on the grid of `v`. 0 or CLI_FAIL. */
int cli_view_load(cli_env *env, const char *path, const cli_view_opts *v, cli_part *part,
                  ust_grid *g);

/* Prints the help lines of the shared options; `animate` leaves out what does not apply. */
void cli_view_help(FILE *f, int animate);

/* Prints the error of a failed view call: "unstamp: PATH: view: message". Returns
 * CLI_FAIL. */
int cli_view_fail(const char *path, const char *what, ust_status st, const ust_diag *d);

#endif /* UST_CLI_RENDER_H */
