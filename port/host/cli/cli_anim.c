/* The forming sequence as frames and an animated GIF: see cli_anim.h.
 * SPDX-License-Identifier: MIT
 */
#include <string.h>
#include "cli_anim.h"
#include "cli_render.h"

void cli_anim_opts_default(cli_anim_opts *o)
{
    memset(o, 0, sizeof *o);
    o->delay = 5;
    o->hold = 100;
    o->progress = 1;
}

int cli_anim_run(cli_env *env, const char *path, cli_forming *fm, const ust_dieset_dims *dims,
                 const ust_scene_opts *so, const cli_anim_opts *o, cli_file *gif)
{
    ust_gif gw;
    ust_rgb palette[256];
    ust_diag d;
    ust_status st;
    ust_arena_mark mgif = ust_arena_save(&env->out);
    long k, step = o->frames / 10 > 1 ? o->frames / 10 : 1;
    uint32_t n = (uint32_t)o->frames;
    if (gif != NULL) {
        ust_arena_mark mo = ust_arena_save(&env->out);
        ust_image sample[3];
        ust_gif_opts go;
        long pick[3];
        int s;
        pick[0] = 0;
        pick[1] = o->frames / 2;
        pick[2] = o->frames - 1;
        for (s = 0; s < 3; s++) {
            ust_diag_clear(&d);
            st = cli_forming_frame(fm, ust_forming_w((uint32_t)pick[s], n), dims, so,
                                   &sample[s], &env->out, &env->scratch, &d);
            if (st != UST_OK) {
                ust_arena_restore(&env->out, mo);
                cli_file_abort(gif);
                return cli_view_fail(path, "forming", st, &d);
            }
        }
        st = ust_gif_palette_build(sample, 3, palette, &env->scratch);
        ust_arena_restore(&env->out, mo);
        if (st != UST_OK) {
            cli_file_abort(gif);
            cli_error("%s: cannot build the GIF palette: %s", gif->path, ust_status_str(st));
            return CLI_FAIL;
        }
        ust_gif_opts_default(&go);
        go.dither = o->dither != 0;
        go.palette = palette;
        st = ust_gif_begin(&gw, so->w, so->h, &go, cli_file_write, gif, &env->out);
        if (st != UST_OK) {
            ust_arena_restore(&env->out, mgif);
            cli_file_abort(gif);
            cli_error("%s: cannot start the GIF: %s", gif->path, ust_status_str(st));
            return CLI_FAIL;
        }
    }
    for (k = 0; k < o->frames; k++) {
        ust_arena_mark mo = ust_arena_save(&env->out);
        ust_real w = ust_forming_w((uint32_t)k, n);
        ust_image img;
        if (o->progress && (k % step == 0 || k == o->frames - 1)) {
            cli_progress(env, "animate: frame %ld/%ld, w = %.4f (%s start)", k + 1, o->frames,
                         (double)w, cli_start_name(fm->start));
        }
        ust_diag_clear(&d);
        st = cli_forming_frame(fm, w, dims, so, &img, &env->out, &env->scratch, &d);
        if (st != UST_OK) {
            ust_arena_restore(&env->out, mgif);
            if (gif != NULL) {
                cli_file_abort(gif);
            }
            return cli_view_fail(path, "forming", st, &d);
        }
        if (o->frame != NULL && o->frame(o->ctx, k, &img) != 0) {
            ust_arena_restore(&env->out, mgif);
            if (gif != NULL) {
                cli_file_abort(gif);
            }
            return CLI_FAIL;
        }
        if (gif != NULL) {
            st = ust_gif_frame(&gw, &img, (uint16_t)(k == o->frames - 1 ? o->hold : o->delay));
            if (st != UST_OK) {
                ust_arena_restore(&env->out, mgif);
                cli_file_abort(gif);
                cli_error("%s: cannot encode frame %ld: %s", gif->path, k, ust_status_str(st));
                return CLI_FAIL;
            }
        }
        ust_arena_restore(&env->out, mo);
    }
    if (gif != NULL) {
        st = ust_gif_end(&gw);
        ust_arena_restore(&env->out, mgif);
        if (st != UST_OK) {
            cli_file_abort(gif);
            cli_error("%s: cannot finish the GIF: %s", gif->path, ust_status_str(st));
            return CLI_FAIL;
        }
    }
    return 0;
}
