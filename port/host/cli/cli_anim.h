/* The forming sequence as frames and an animated GIF: the loop shared by `unstamp animate`
 * and `unstamp report` (hosted CLI code).
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_CLI_ANIM_H
#define UST_CLI_ANIM_H

#include "cli.h"
#include "cli_scene.h"

typedef struct cli_anim_opts {
    long frames;   /* 2 or more; frame k is drawn at w = ust_forming_w(k, frames) */
    long delay;    /* GIF: hundredths of a second per frame (default 5) */
    long hold;     /* GIF: hundredths of a second on the last frame (default 100) */
    int dither;    /* GIF: ordered dithering */
    int progress;  /* a progress line per tenth of the frames (unless --quiet) */
    /* Called with each frame (animate writes the PNG frames), or NULL. Returns 0, or
     * CLI_FAIL with the error printed, which stops the sequence. */
    int (*frame)(void *ctx, long k, const ust_image *img);
    void *ctx;
} cli_anim_opts;

/* Fills `o` with the defaults above (no callback, progress on). */
void cli_anim_opts_default(cli_anim_opts *o);

/* Draws the frames of `fm` with die set `dims` and scene options `so`. When `gif` is not
 * NULL (a cli_file opened by the caller), the GIF is encoded into it: one 256-colour
 * palette by median cut over the first, middle and last frames (the fixed colour cube
 * would turn the die's brown pink), `delay` per frame, `hold` on the last one, looping.
 * Returns 0 (the GIF's bytes are in *gif, for the caller to commit), or prints the error
 * naming `path` (the input) and returns CLI_FAIL (*gif is then aborted). Each frame's
 * image is released before the next one. */
int cli_anim_run(cli_env *env, const char *path, cli_forming *fm, const ust_dieset_dims *dims,
                 const ust_scene_opts *so, const cli_anim_opts *o, cli_file *gif);

#endif /* UST_CLI_ANIM_H */
