/* Material utilisation of a blank: the minimum-area enclosing rectangle of its outline
 * and the strip layout of a coil-fed blanking die (one row, or two rows with every other
 * part turned 180 degrees).
 * SPDX-License-Identifier: MIT
 *
 * Definitions. The outline is the blank's trim line, a simple polygon (generally not
 * convex), in millimetres; `part_area` is the blank's own area (for a blank with holes,
 * less than the area inside the outline: holes are scrap inside the part, so they count
 * against utilisation).
 * - Minimum rectangle: the smallest-area rectangle containing the outline (a side of it
 *   lies on an edge of the convex hull: Freeman and Shapira 1975; found by rotating
 *   calipers over the hull). utilisation = part_area / (width height).
 * - Strip: the coil runs along x (the feed). A part is rotated by `angle_deg`
 *   (counter-clockwise) and repeated every `pitch_mm` along x. With two rows, a second
 *   row of the part turned by a further 180 degrees runs beside the first, shifted by
 *   (offset_x, offset_y). `bridge` is the smallest web of material between two parts
 *   and between a part and the strip edge: every two placed copies keep a clearance of
 *   at least `bridge` (the distance between their outlines), and the strip width is the
 *   width of the placed parts across the feed plus two bridges. utilisation =
 *   rows part_area / (pitch width).
 */
#ifndef UST_NEST_H
#define UST_NEST_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* @@ UST_NEST_POINTS_MAX: most outline vertices ust_nest accepts. */
#ifndef UST_NEST_POINTS_MAX
#define UST_NEST_POINTS_MAX 65536u
#endif

/* @@ UST_NEST_SEARCH_POINTS: the angle and shift searches run on the outline simplified
 * (Douglas-Peucker) to at most this many vertices; the pitch and the row offset of the
 * layouts found are then computed on the outline (UST_NEST_FINAL_POINTS), so the
 * results keep the bridge on the real outline. */
#ifndef UST_NEST_SEARCH_POINTS
#define UST_NEST_SEARCH_POINTS 64u
#endif

/* @@ UST_NEST_FINAL_POINTS: the final pitch and offsets run on the outline itself up to
 * this many vertices; a longer outline is simplified to this many within a tolerance
 * tol, and the bridge widened by 2 tol, so the clearance on the real outline still is at
 * least the bridge (the layout is then conservative by at most 2 tol, a few micrometres
 * for a blank from a fine grid). Their cost is quadratic in this count. */
#ifndef UST_NEST_FINAL_POINTS
#define UST_NEST_FINAL_POINTS 1024u
#endif

/* The minimum-area enclosing rectangle. `angle_deg` in [0, 180) is the direction of its
 * `width` side (width >= height), counter-clockwise from +x; corner[0..3] its corners,
 * counter-clockwise. */
typedef struct ust_min_rect {
    ust_real width, height;
    ust_real angle_deg;
    ust_real area;
    ust_real utilisation; /* part_area / area */
    ust_vec2 corner[4];
} ust_min_rect;

/* One strip layout (see the definitions at the top). A point p of the outline, of the
 * copy number k in row r (0 or 1), is placed at rot(angle_deg + 180 r) p + (shift_x +
 * k pitch_mm + r offset_x, shift_y + r offset_y): see ust_strip_place. In that frame
 * the strip runs from y = 0 to y = width_mm and the first copy of row 0 starts at
 * x = 0. */
typedef struct ust_strip {
    int rows;             /* 1 or 2; 0: no layout */
    ust_real angle_deg;   /* in [0, 180) */
    ust_real pitch_mm;
    ust_real width_mm;
    ust_real utilisation;
    ust_real offset_x, offset_y; /* the second row's shift (0 with one row) */
    ust_real shift_x, shift_y;   /* placement of row 0's copy 0 (see above) */
    ust_real bridge;
} ust_strip;

/* Options of ust_nest. Start from ust_nest_opts_default(). */
typedef struct ust_nest_opts {
    ust_real bridge;         /* mm, > 0; default 1.5 (1.5 t0 for 1 mm sheet) */
    ust_real angle_step_deg; /* coarse angle grid, refined around the best; default 2 */
    unsigned shifts;         /* second-row shifts tried per pitch; default 24 */
    bool two_rows;           /* also search the two-row layout; default true */
} ust_nest_opts;

/* Results: the minimum rectangle, the best layout of each kind, and `best` the one of
 * higher utilisation (one row on a tie). */
typedef struct ust_nest_result {
    ust_min_rect min_rect;
    ust_strip one_row;
    ust_strip two_rows; /* rows = 0 when not searched */
    ust_strip best;
} ust_nest_result;

/* Fills `o` with the defaults. Time: O(1). */
UST_API void ust_nest_opts_default(ust_nest_opts *o);

/* Bytes of scratch ust_min_rect_compute and ust_nest need for an outline of n vertices
 * (an upper bound: about 100 bytes per vertex and 64 KiB of intervals). Time: O(1). */
UST_API size_t ust_nest_scratch_size(size_t n);

/* The minimum-area rectangle of `outline[0..n-1]` (any polygon or point set: only its
 * convex hull matters), by rotating calipers on the Graham hull (ust_hull_graham).
 *
 * Returns UST_OK; UST_EINVAL if n < 3, a coordinate is not finite or part_area is
 * negative or not finite; UST_EDEGEN if the points are collinear (no area); UST_ELIMIT
 * if n > UST_NEST_POINTS_MAX; UST_ENOMEM if scratch is too small. `r` untouched and
 * scratch restored on error (and restored on success).
 * Memory: scratch <= ust_nest_scratch_size(n). Time: O(n log n) for the hull, O(h) for
 * the calipers.
 */
UST_API ust_status ust_min_rect_compute(const ust_vec2 *outline, size_t n, ust_real part_area,
                                        ust_min_rect *r, ust_arena *scratch);

/* Minimum rectangle and strip layouts of the outline `outline[0..n-1]` (a simple
 * polygon, either orientation) for a part of area `part_area` (<= 0: the polygon's own
 * area).
 *
 * The pitch at an angle is the smallest advance at which the part clears its own copy
 * by `bridge` at every multiple of the advance: for each pair of outline edges, the
 * advances at which they come closer than the bridge form one open interval (the line
 * of advances crosses the bridge-wide neighbourhood of the two edges' Minkowski
 * difference, a convex set: the no-fit idea edge by edge); the pitch is the smallest
 * advance outside every interval, found by jumping to interval ends until none
 * contains it. Two congruent polygons whose outlines keep a positive distance cannot
 * lie one inside the other (equal areas), so clearance of the outlines is clearance of
 * the parts. The second row's offset across the feed is found the same way along y for
 * each shift along x. Angles are searched on a grid of angle_step_deg and refined
 * around the best (one row: twice, steps / 4 and / 16; two rows: once, with the
 * shifts, a grid of `shifts` over one pitch, refined once with steps / 4). The
 * searches use the outline simplified to UST_NEST_SEARCH_POINTS vertices; the final
 * pitch and offsets are computed on the outline (see UST_NEST_FINAL_POINTS).
 * Interval ends are rounded (a few units in the last place of the coordinates).
 *
 * Returns UST_OK; UST_EINVAL if n < 3, a coordinate or part_area is not finite, bridge
 * is not positive and finite, angle_step_deg not in (0, 90] or shifts is 0;
 * UST_EDEGEN if the outline has no area; UST_ELIMIT if n > UST_NEST_POINTS_MAX;
 * UST_ENOMEM if scratch is too small (diag says so). `r` untouched and scratch restored.
 * Memory: scratch <= ust_nest_scratch_size(n).
 * Time: O(A s^2) for the search, with A the angles tried (about 3 * 180 / step) and
 * s = min(n, UST_NEST_SEARCH_POINTS), times `shifts` for two rows; O(n^2) per final
 * pitch and offset (each pass over the edge pairs sorts at most 4096 intervals and
 * jumps past all of them that chain). A two-row candidate whose second row would meet
 * more than 16 copies of the first (a sliver across the feed) is skipped. The hood's
 * 396-vertex outline takes about 0.2 s, its 3996-vertex outline (grid 1000 x 1000)
 * about 1 s.
 */
UST_API ust_status ust_nest(const ust_vec2 *outline, size_t n, ust_real part_area,
                            const ust_nest_opts *o, ust_nest_result *r, ust_arena *scratch,
                            ust_diag *diag);

/* Where outline point p of copy k (0, 1, ...) of row `row` (0 or 1) lies in the strip
 * frame of `s`. Time: O(1). */
UST_API ust_vec2 ust_strip_place(const ust_strip *s, ust_vec2 p, int row, int k);

/* ---- Picture ------------------------------------------------------------------- */

/* The strip layout as a picture (src/scene_plan.c), following the calling pattern of
 * ust_scene.h: the coil strip (its two edges), `copies` (3..64) placed copies of each
 * row of `s` filled with the blank's triangles (row 0 and row 1 in two colours) and
 * outlined by the trim line, one pitch dimensioned, a title and the layout's figures.
 * Returns UST_OK; UST_EINVAL if the blank is empty, has no outline, s->rows is not 1
 * or 2 or copies is outside 3..64; UST_ENOMEM as the other views.
 * Memory: out ust_scene_out_size(o); no scratch beyond the canvas.
 * Time: O(copies rows m n + pixels). */
UST_API ust_status ust_scene_strip(const ust_blank *b, const ust_strip *s, int copies,
                                   const ust_scene_opts *o, ust_image *img, ust_arena *out,
                                   ust_arena *scratch, ust_diag *diag);

/* ust_scene_strip of a whole part's blank: mesh blank b of mesh m (ust_develop_mesh), each
 * copy filled with the mesh's triangles and outlined by every loop of the blank (outline
 * and holes). Returns as ust_scene_strip; UST_EINVAL also if m is invalid or b is not of
 * m. Memory: as ust_scene_strip. Time: O(copies rows T + pixels). */
UST_API ust_status ust_scene_strip_mesh(const ust_mesh_blank *b, const ust_mesh *m,
                                        const ust_strip *s, int copies,
                                        const ust_scene_opts *o, ust_image *img,
                                        ust_arena *out, ust_arena *scratch, ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_NEST_H */
