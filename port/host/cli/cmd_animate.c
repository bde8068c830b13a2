/* unstamp animate: the forming sequence (thesis 7.5.3, figure 36) as numbered PNG frames
 * and an animated GIF of our own encoding.
 * SPDX-License-Identifier: MIT
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli_anim.h"
#include "cli_blank.h"
#include "cli_image.h"
#include "cli_outset.h"
#include "cli_render.h"


static void usage(FILE *f)
{
    fprintf(f,
            "usage: unstamp animate FILE --frames N --out DIR [--size WxH]\n"
            "                       [--start blank|flat|thesis] [--gif-only | --frames-only] "
            "[options]\n\n"
            "Writes the forming sequence: the sheet between its start (w = 0) and the part\n"
            "(w = 1) as the hyperpatch's isoparametric surfaces, the punch descending with w,\n"
            "at w = (k / (N - 1))^2 for frame k (the quadratic schedule of thesis 7.5.3), as\n"
            "DIR/frame_0000.png ... and the animated GIF DIR/forming.gif. A whole part (see\n"
            "part: below) moves vertex by vertex from its blank (or flat) to the part.\n"
            "DIR is created if it does not exist. All files are written together at the\n"
            "end (as NAME.tmp, then renamed): a run that fails or is interrupted leaves the\n"
            "folder as it was.\n\n"
            "  --frames N          number of frames, 2 to 1000 (required)\n"
            "  --out DIR           the output folder (required)\n"
            "  --gif-only          only DIR/forming.gif\n"
            "  --frames-only       only the PNG frames\n"
            "  --delay CS          GIF: hundredths of a second per frame (default 5)\n"
            "  --hold CS           GIF: how long the formed part stays (default 100)\n"
            "  --dither            GIF: ordered dithering (smoother shading, larger file)\n\n");
    cli_view_help(f, 1);
    fprintf(f, "\nThe die set presses along -z (the part's z axis points from the die to the "
               "punch).\n\n"
               "exit status: 0 success, 1 failure of the input or computation, 2 wrong usage\n");
}

/* The name of frame k: DIR/frame_0007.png, with at least four digits. */
static int frame_path(char *buf, size_t cap, const char *dir, int digits, long k)
{
    int dg = digits < 4 ? 4 : (digits > 9 ? 9 : digits);
    int n = snprintf(buf, cap, "%s/frame_%0*ld.png", dir, dg, k);
    return n > 0 && (size_t)n < cap ? 0 : -1;
}

/* Where the PNG frames go: staged into the run's output set. */
typedef struct frame_ctx {
    cli_env *env;
    cli_outset *set;
    const char *dir;
    int digits;
} frame_ctx;

static int write_frame(void *ctx, long k, const ust_image *img)
{
    frame_ctx *c = (frame_ctx *)ctx;
    char fpath[4096];
    cli_file f;
    ust_status st;
    (void)frame_path(fpath, sizeof fpath, c->dir, c->digits, k);
    cli_file_open(&f, fpath);
    st = cli_png_encode(c->env, img, &f);
    if (st != UST_OK) {
        cli_file_abort(&f);
        cli_error("%s: cannot encode the image: %s", fpath, ust_status_str(st));
        return CLI_FAIL;
    }
    return cli_outset_add(c->set, &f);
}

int cli_cmd_animate(cli_env *env, int argc, char **argv)
{
    cli_view_opts vo;
    const char *path = NULL, *dir = NULL;
    long frames = 0, delay = 5, hold = 100, k;
    int gif_only = 0, frames_only = 0, dither = 0, i, r, digits = 4, rc = CLI_OK;
    cli_part part;
    ust_grid g;
    ust_blank b;
    cli_partmesh pm;
    cli_develop_mesh dm;
    int whole = 0;
    ust_scene_opts so;
    cli_forming fm;
    ust_diag d;
    ust_status st;
    cli_file gf;
    char fpath[4096], gpath[4096];
    uint64_t t0 = ust_port_ticks();
    cli_outset set;
    cli_anim_opts ao;
    frame_ctx fctx;
    cli_view_opts_default(&vo);
    int dashdash = 0, dd;
    for (i = 1; i < argc; i++) {
        if ((dd = cli_dashdash("animate", argv, i, &dashdash, &path)) >= 0) {
            if (dd != 0) {
                return dd;
            }
            continue;
        }
        if (cli_flag(argv, i, "--help") || cli_flag(argv, i, "-h")) {
            usage(stdout);
            return CLI_OK;
        }
        if ((r = cli_view_parse("animate", argc, argv, &i, &vo)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
            continue;
        }
        if ((r = cli_opt_long(argc, argv, &i, "--frames", &frames)) != 0) {
            if (r < 0 || frames < 2 || frames > CLI_FRAMES_MAX) {
                return cli_usage_error("animate", "--frames must be from 2 to %ld", CLI_FRAMES_MAX);
            }
        } else if ((r = cli_opt_str(argc, argv, &i, "--out", &dir)) != 0) {
            if (r < 0) {
                return CLI_USAGE;
            }
        } else if ((r = cli_opt_long(argc, argv, &i, "--delay", &delay)) != 0) {
            if (r < 0 || delay < 1 || delay > 65535) {
                return cli_usage_error("animate", "--delay must be from 1 to 65535 "
                                                  "hundredths of a second");
            }
        } else if ((r = cli_opt_long(argc, argv, &i, "--hold", &hold)) != 0) {
            if (r < 0 || hold < 1 || hold > 65535) {
                return cli_usage_error("animate", "--hold must be from 1 to 65535 "
                                                  "hundredths of a second");
            }
        } else if (cli_flag(argv, i, "--gif-only")) {
            gif_only = 1;
        } else if (cli_flag(argv, i, "--frames-only")) {
            frames_only = 1;
        } else if (cli_flag(argv, i, "--dither")) {
            dither = 1;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return cli_usage_error("animate", "unknown option '%s'", argv[i]);
        } else if (path != NULL) {
            return cli_usage_error("animate", "one input file only ('%s' and '%s')", path,
                                   argv[i]);
        } else {
            path = argv[i];
        }
    }
    if (path == NULL) {
        return cli_usage_error("animate", "no input file");
    }
    if (frames == 0) {
        return cli_usage_error("animate", "--frames N is required");
    }
    if (dir == NULL || dir[0] == '\0') {
        return cli_usage_error("animate", "--out DIR is required");
    }
    if (strcmp(dir, "-") == 0) {
        return cli_usage_error("animate", "--out needs a folder (the frames are several files)");
    }
    if (gif_only && frames_only) {
        return cli_usage_error("animate", "--gif-only and --frames-only exclude each other");
    }
    if (frames_only && (dither || delay != 5 || hold != 100)) {
        return cli_usage_error("animate", "--delay, --hold and --dither are GIF options; "
                                          "not with --frames-only");
    }
    if (cli_view_check("animate", &vo) != 0) {
        return CLI_USAGE;
    }
    for (k = frames - 1; k >= 10000L; k /= 10) {
        digits++; /* frame_0000 .. frame_9999, then as many digits as the last one needs */
    }
    if (frame_path(fpath, sizeof fpath, dir, digits, frames - 1) != 0 ||
        snprintf(gpath, sizeof gpath, "%s/forming.gif", dir) >= (int)sizeof gpath) {
        return cli_usage_error("animate", "--out: the folder name is too long");
    }
    if ((rc = cli_view_choose(env, "animate", path, &vo, 1, &whole)) != 0) {
        return rc;
    }
    ust_diag_clear(&d);
    if (whole) {
        /* A whole part: every vertex from its place on the start sheet to the part. */
        if ((rc = cli_view_load_mesh(env, "animate", path, &vo, &pm)) != CLI_OK) {
            return rc;
        }
        if (vo.start == CLI_START_BLANK &&
            cli_view_develop_mesh(env, path, NULL, &pm, &dm) != 0) {
            cli_error("(--start flat animates without the developed blank)");
            return CLI_FAIL;
        }
        st = cli_forming_init_mesh(&fm, &pm.mesh, vo.start, &dm.b, &env->out, &d);
    } else {
        if (cli_view_load(env, path, &vo, &part, &g) != 0) {
            return CLI_FAIL;
        }
        if (vo.start == CLI_START_BLANK) {
            ust_develop_opts dopt = cli_blank_opts(vo.method, NULL);
            if (cli_blank_develop(env, path, &g, &dopt, &b) != 0) {
                cli_error("(--start flat or --start thesis animate without the developed "
                          "blank)");
                return CLI_FAIL;
            }
        }
        st = cli_forming_init(&fm, &g, &part.surface, vo.start, &b, &env->out, &d);
    }
    if (st != UST_OK) {
        return cli_view_fail(path, "forming", st, &d);
    }
    /* All or nothing: every frame and the GIF go to NAME.tmp and are renamed together at
     * the end, so a failed or interrupted run leaves the folder as it was (a folder it
     * created is removed again). */
    cli_outset_init(&set);
    if (cli_outset_dir(&set, dir) != 0) {
        cli_outset_abort(&set);
        return CLI_FAIL;
    }
    if (whole) {
        cli_view_scene_opts_mesh(&vo, &pm.mesh, &so);
    } else {
        cli_view_scene_opts(&vo, &g, &so);
    }
    fctx.env = env;
    fctx.set = &set;
    fctx.dir = dir;
    fctx.digits = digits;
    cli_anim_opts_default(&ao);
    ao.frames = frames;
    ao.delay = delay;
    ao.hold = hold;
    ao.dither = dither;
    ao.frame = gif_only ? NULL : write_frame;
    ao.ctx = &fctx;
    cli_file_open(&gf, gpath);
    rc = cli_anim_run(env, path, &fm, &vo.dims, &so, &ao, frames_only ? NULL : &gf);
    if (rc == CLI_OK && !frames_only) {
        size_t bytes = gf.len;
        rc = cli_outset_add(&set, &gf);
        if (rc == CLI_OK) {
            cli_progress(env, "animate: %s, %zu KiB", gpath, (bytes + 1023) / 1024);
        }
    } else {
        cli_file_abort(&gf);
    }
    if (rc == CLI_OK) {
        rc = cli_outset_commit(&set);
    } else {
        cli_outset_abort(&set);
    }
    if (rc != CLI_OK) {
        return rc;
    }
    cli_progress(env, "animate: %ld frames of %ldx%ld in %.1f s -> %s", frames, vo.w, vo.h,
                 cli_ms_since(t0) / 1000.0, dir);
    return CLI_OK;
}
