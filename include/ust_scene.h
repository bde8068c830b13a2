/* The views: part, blank, strain, FLD, Gaussian sphere, die set, forming.
 * SPDX-License-Identifier: MIT
 *
 * Each view turns results of the other modules into a picture: an RGB image allocated
 * from `out`, drawn with the rasteriser (ust_raster.h) using `scratch` for the depth
 * buffer and meshes (restored before return). Inputs are plain arrays or the shared
 * types (ust_grid, ust_blank), so this module does not depend on the strain or
 * visibility code. Every view has the same calling pattern:
 *
 *     ust_status ust_scene_<view>(inputs..., const ust_scene_opts *o, ust_image *img,
 *                                 ust_arena *out, ust_arena *scratch, ust_diag *diag);
 *
 * and returns UST_OK; UST_EINVAL for inconsistent inputs (diag says which); UST_ENOMEM
 * if `out` lacks ust_scene_out_size() or `scratch` lacks the view's scratch size (both
 * arenas then as at entry, img untouched). Time: O(vertices + triangles + pixels).
 *
 * Conventions: millimetres; the punch moves along -z (the part's z axis points from the
 * die towards the punch); scalar colours follow thesis 6.3 with the spectrum ramp (red
 * for the lowest value = compression, violet for the highest = tension) and say so in
 * the legend, or use viridis.
 */
#ifndef UST_SCENE_H
#define UST_SCENE_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_image.h"
#include "ust_raster.h"
#include "ust_grid.h"
#include "ust_develop.h"
#include "ust_visibility.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Common options ------------------------------------------------------------ */

typedef struct ust_scene_opts {
    uint32_t w, h;          /* image size in pixels (default 640 x 480) */
    ust_rgb background;     /* default white */
    ust_rgb foreground;     /* text, axes, frames; default near-black */
    const char *title;      /* NULL: the view's own title; "" for none */
    int font_scale;         /* 0: automatic (1 below 500 px, 2 up to 1000, ...) */
    ust_projection projection; /* 3D views; default perspective */
    ust_real fov_y;         /* perspective field of view, radians (default 0.5) */
    ust_vec3 view_dir;      /* from the target towards the eye; zero: the view's default */
    ust_vec3 up;            /* zero: +z */
    ust_real margin;        /* border around the object, relative (default 0.06) */
    const ust_camera *camera; /* not NULL: used as given instead of framing the object */
    ust_light light;        /* default ust_light_default */
    bool grid_lines;        /* draw the parameter grid over surfaces (default true) */
    uint32_t grid_step;     /* every grid_step-th line; 0: automatic (about 16 lines) */
    bool legend;            /* scalar views: draw the legend (default true) */
    bool transparent;       /* die set: holders and punch half transparent (default false) */
    ust_vec3 punch;         /* part and strain views: the direction the punch comes from
                             * (the side of the sheet it meets faces it), e.g. the
                             * requested punch direction; zero: estimated from the sheet
                             * (see ust_scene_part) */
} ust_scene_opts;

/* Fills `o` with the defaults above for a w x h image. Time: O(1). */
UST_API void ust_scene_opts_default(ust_scene_opts *o, uint32_t w, uint32_t h);

/* Bytes of `out` every view takes for the image of `o` (its w x h RGB pixels). Time: O(1). */
UST_API size_t ust_scene_out_size(const ust_scene_opts *o);

/* ---- Part ---------------------------------------------------------------------- */

/* Bytes of scratch ust_scene_part needs for an m x n grid and options `o`. Time: O(1). */
UST_API size_t ust_scene_part_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o);

/* The part: the shaded surface of grid `g` (Gouraud, two-sided light with an ambient
 * floor of 0.45, so no side of the sheet renders dark; normals from g->nrm or estimated
 * from the grid) with its grid lines, a title, an axis triad and the box size in mm.
 * The view: o->camera, or from o->view_dir (up o->up, default +z), or automatic: from
 * the side of the sheet the punch comes from (o->punch; when zero, the sheet's vector
 * area turned to z >= 0 if it is at least 0.6 of the area, else +z), tilted 30 degrees
 * about the part's long axis across that direction (the principal axis of the points
 * projected across it), towards the front (-y) on a tie; when that shows less than a
 * quarter of the area (nearly edge-on), the short axis and 60 degrees are tried and the
 * view showing the most of the punch's side is kept; then turned 15 degrees about the
 * punch axis so the relief reads in depth. +z is up in the picture (the punch's
 * direction when the view looks nearly along z).
 * Framed on the grid points themselves (not the bounding box), so the part fills the
 * picture.
 * Returns as described at the top; UST_EINVAL if g has fewer than 2 x 2 vertices or no
 * positions. Time: O(m n + pixels). */
UST_API ust_status ust_scene_part(const ust_grid *g, const ust_scene_opts *o, ust_image *img,
                                  ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ---- Scalar fields: strain on the part or the blank ---------------------------- */

/* A scalar per vertex or per triangle of an m x n grid (ust_grid order), or a category
 * per triangle (formability zone). */
typedef struct ust_scalar_field {
    const ust_real *values;  /* m n per vertex, or 2 (m-1)(n-1) per triangle */
    bool per_triangle;
    const char *name;        /* legend title, e.g. "major strain" */
    ust_ramp_kind ramp;      /* UST_RAMP_SPECTRUM (thesis) or UST_RAMP_VIRIDIS */
    unsigned bands;          /* 0 continuous, else that many flat colour bands */
    ust_real lo, hi;         /* value range of the ramp; lo >= hi: from the data */
    bool symmetric;          /* automatic range symmetric about zero */
    /* Categories instead of a ramp: values are indices 0..count-1, drawn in colours[]
     * and listed with names[] in the legend. */
    unsigned category_count;
    const ust_rgb *category_colours;
    const char *const *category_names;
} ust_scalar_field;

/* A per-vertex field of ramp `ramp`, automatic range, continuous. Time: O(1). */
UST_API void ust_scalar_field_default(ust_scalar_field *f, const ust_real *values,
                                      bool per_triangle, const char *name, ust_ramp_kind ramp);

/* The range the legend of `f` shows for grid size m x n: [lo, hi] given, or the data's
 * finite minimum and maximum (symmetric if asked; widened if they coincide). Returns
 * UST_EINVAL if no value is finite. Time: O(number of values). */
UST_API ust_status ust_scalar_field_range(const ust_scalar_field *f, uint32_t m, uint32_t n,
                                          ust_real *lo, ust_real *hi);

/* Bytes of scratch ust_scene_strain needs for an m x n grid (0 if m or n < 2).
 * Time: O(1). */
UST_API size_t ust_scene_strain_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o);

/* A scalar field on the part (g not NULL, 3D like ust_scene_part) and/or on the blank
 * (b not NULL, 2D in the blank plane); with both, the two are side by side. Both must
 * be m x n with the field. Non-finite values are drawn grey. With the spectrum ramp the
 * legend says "red: compression" and "violet: tension" (thesis 6.3). Time: O(m n + pixels). */
UST_API ust_status ust_scene_strain(const ust_grid *g, const ust_blank *b,
                                    const ust_scalar_field *f, const ust_scene_opts *o,
                                    ust_image *img, ust_arena *out, ust_arena *scratch,
                                    ust_diag *diag);

/* ---- Blank --------------------------------------------------------------------- */

/* Bytes of scratch ust_scene_blank needs for an m x n blank (the footprint). Time: O(1). */
UST_API size_t ust_scene_blank_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o);

/* The developed blank (figures 8 and 10): the blank triangles filled, the mapped grid
 * lines, the trim line (b->outline) thick, the start points numbered, flipped
 * triangles in red, a scale bar and the blank's size and area. With `part` (m x n like
 * the blank), the part's footprint (its projection along `direction`, rigidly aligned
 * to the blank by least squares) is drawn under the blank (over = true) or beside it.
 * Returns UST_EINVAL if b is empty or part does not match. Time: O(m n + pixels). */
UST_API ust_status ust_scene_blank(const ust_blank *b, const ust_grid *part, ust_vec3 direction,
                                   bool over, const ust_scene_opts *o, ust_image *img,
                                   ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ---- Forming-limit diagram ----------------------------------------------------- */

/* The data of an FLD: one (minor, major) true-strain point per element, optional zones,
 * the forming-limit curve and a safety margin below it. */
typedef struct ust_fld_data {
    const ust_real *minor;       /* e2 per point */
    const ust_real *major;       /* e1 per point */
    size_t count;
    const uint8_t *zone;         /* per point, index into zone colours/names, or NULL */
    unsigned zone_count;
    const ust_rgb *zone_colours;
    const char *const *zone_names;
    const ust_vec2 *curve;       /* forming-limit curve (x = e2, y = e1), increasing x */
    size_t curve_count;
    ust_real margin;             /* safety line = curve - margin in e1 (0: none) */
    /* The safety line as its own polyline (x = e2, y = e1, increasing x), for a margin that
     * is not a constant offset in true strain (ust_flc_margin_limit is one in engineering
     * strain); when margin_curve_count > 1 it is drawn instead of curve - margin. */
    const ust_vec2 *margin_curve;
    size_t margin_curve_count;
    ust_real x_lo, x_hi, y_lo, y_hi; /* axis ranges; lo >= hi: automatic */
} ust_fld_data;

/* Fills `d` with the points and no zones, curve, margin or margin curve, automatic axes.
 * Time: O(1). */
UST_API void ust_fld_data_default(ust_fld_data *d, const ust_real *minor,
                                  const ust_real *major, size_t count);

/* The FLD: axes with ticks (minor strain across, major strain up), the lines of pure
 * shear e1 = -e2, uniaxial tension e1 = -2 e2 and plane strain e2 = 0 dotted, the
 * curve, the margin line (margin_curve, else curve - margin) dashed, every point coloured
 * by zone, and the zone legend. Uses no scratch beyond a few bytes of stack. Returns
 * UST_EINVAL if count is 0 with no curve, or an array is missing.
 * Time: O(count + curve + pixels). */
UST_API ust_status ust_scene_fld(const ust_fld_data *d, const ust_scene_opts *o, ust_image *img,
                                 ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ---- Gaussian sphere ----------------------------------------------------------- */

/* Bytes of scratch ust_scene_gauss needs (depth buffer and the sphere mesh). Time: O(1). */
UST_API size_t ust_scene_gauss_scratch_size(const ust_scene_opts *o);

/* The Gaussian map (figures 24 and 25): the unit sphere with latitude and longitude
 * lines, each unit normal n[i] as a point on it (blue when n . best >= 0 within the zero
 * draft of UST_VIS_DRAFT_TOL_DEG, red when it lies on the wrong side), the separating great circle (the circle of unit vectors
 * perpendicular to `circle`, if not zero), and arrows along `punch` and `best` (each
 * drawn if not zero), labelled. Normals need not be unit (they are normalised; zero
 * ones are skipped). Time: O(count + pixels). */
UST_API ust_status ust_scene_gauss(const ust_vec3 *n, size_t count, ust_vec3 circle,
                                   ust_vec3 punch, ust_vec3 best, const ust_scene_opts *o,
                                   ust_image *img, ust_arena *out, ust_arena *scratch,
                                   ust_diag *diag);

/* The directions the Gaussian view draws for visibility result `r`: the separating
 * circle (*circle: around the best direction of a stampable part, the hemisphere's pole
 * when there is no best direction, the feasible direction of a weakly stampable part,
 * whose zero-draft normals lie on it; zero when no hemisphere, open or closed, holds
 * the normals) and the best arrow (*best: the best direction, or the feasible one of a
 * weakly stampable part; else zero). Time: O(1). */
UST_API void ust_scene_gauss_dirs(const ust_vis_result *r, ust_vec3 *circle, ust_vec3 *best);

/* ---- Die set ------------------------------------------------------------------- */

/* Every dimension of the press-forming assembly of thesis 7.3-7.5 (figure 33), in mm.
 * ust_dieset_dims_default states the defaults in one place: the holder thicknesses are
 * the thesis's ASTM-derived standards for small and medium die sets (7.4.2); the other
 * values are assumed proportions of a commercial medium back-post die set, chosen for
 * this tool and not taken from the ASTM tables. */
typedef struct ust_dieset_dims {
    ust_real punch_holder_thickness; /* 1 1/4 in = 31.75 (thesis 7.4.2) */
    ust_real die_holder_thickness;   /* 1 1/2 in = 38.1 (thesis 7.4.2) */
    ust_real holder_margin;          /* holder plan beyond the tool footprint: 1 in */
    ust_real flange_width;           /* die holder clamping flange, each side: 1 1/2 in */
    ust_real flange_thickness;       /* flange plate: 3/4 in */
    ust_real post_diameter;          /* guide posts: 1 1/4 in */
    ust_real post_gap;               /* from the footprint's back edge to the post
                                      * surfaces: 1/2 in */
    ust_real post_shorter_by;        /* posts shorter than the shut height: 1/4 in
                                      * (7.4.3; the thesis tool did not keep it, we do) */
    ust_real bushing_diameter;       /* outside diameter: 1 3/4 in */
    ust_real bushing_length;         /* below the punch holder: 2 1/2 in */
    ust_real die_base;               /* die block below the surface's lowest point: 1 in */
    ust_real punch_base;             /* punch block above the surface's highest point: 1 in */
    ust_real clearance;              /* punch face above the die face: the sheet, 1 mm */
    ust_real opening;                /* punch lift above the shut position; < 0: automatic
                                      * (the part's height plus 1 in) */
} ust_dieset_dims;

/* The computed assembly: every z level at the shut position, the plans, the post and
 * bushing centres, and the shut height (7.4.4: bottom of the die holder to the top of
 * the punch holder, punch at its lowest working position). */
typedef struct ust_dieset {
    ust_dieset_dims dims;       /* as used (automatic values resolved) */
    ust_vec3 part_min, part_max;
    ust_real x0, x1, y0, y1;    /* punch holder plan (die holder: same y, x +- flange) */
    ust_real z_die_holder_bottom, z_die_holder_top;
    ust_real z_die_bottom;      /* die block: z_die_holder_top */
    ust_real z_punch_top;       /* punch block top = punch holder bottom (shut) */
    ust_real z_punch_holder_top;
    ust_real shut_height;
    ust_real post_length;       /* above the die holder top */
    ust_vec2 post[2];           /* post axes (back posts: both at the rear, y = y1 side) */
} ust_dieset;

/* The defaults (see ust_dieset_dims). Time: O(1). */
UST_API void ust_dieset_dims_default(ust_dieset_dims *d);

/* Computes the assembly for grid `g` with dimensions `d` (NULL: defaults).
 * Returns UST_OK; UST_EINVAL if g is empty or a dimension is negative or not finite
 * (ds untouched). Time: O(m n). */
UST_API ust_status ust_dieset_compute(const ust_grid *g, const ust_dieset_dims *d,
                                      ust_dieset *ds, ust_diag *diag);

/* Bytes of scratch ust_scene_dieset needs for an m x n part (0 if m or n < 2): the depth
 * buffer, the tool normals and the largest primitive. Time: O(1). */
UST_API size_t ust_scene_dieset_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o);

/* The die set (figure 33), opened by dims.opening: die holder with flanges, die block
 * with its working face on the part surface, the part on it, the punch whose face is
 * the surface offset by the clearance, the punch holder, the back guide posts and the
 * bushings, and the shut height dimensioned; holders and punch half transparent with
 * o->transparent. Time: O(m n + pixels). */
UST_API ust_status ust_scene_dieset(const ust_grid *g, const ust_dieset_dims *d,
                                    const ust_scene_opts *o, ust_image *img, ust_arena *out,
                                    ust_arena *scratch, ust_diag *diag);

/* ---- Forming sequence ---------------------------------------------------------- */

/* The parameter w of frame k of n (0 <= k < n, n >= 2) on the quadratic schedule of
 * thesis 7.5.3: w = (k / (n - 1))^2, so the sheet moves fast at first and slows as it
 * takes the shape. Time: O(1). */
UST_API ust_real ust_forming_w(uint32_t k, uint32_t n);

/* Bytes of scratch ust_scene_forming needs for an m x n part (the die set's, plus the
 * sheet). Time: O(1). */
UST_API size_t ust_scene_forming_scratch_size(uint32_t m, uint32_t n, const ust_scene_opts *o);

/* One frame of the forming sequence (7.5.3, figure 36): the hyperpatch's isoparametric
 * surface at w, here (1 - w) start + w part vertex by vertex (the hyperpatch of
 * Appendix B is linear in w between the start sheet and the part, so this equals
 * evaluating it at the grid's parameters), between the die and the punch, which
 * descends from the open position (w = 0) to the shut position (w = 1). `start` is the
 * m x n start sheet (ust_forming_flat_start or ust_forming_blank_start). The camera is
 * framed on the whole open assembly, so the frames of a sequence line up. Time: O(m n + pixels). */
UST_API ust_status ust_scene_forming(const ust_grid *part, const ust_grid *start, ust_real w,
                                     const ust_dieset_dims *d, const ust_scene_opts *o,
                                     ust_image *img, ust_arena *out, ust_arena *scratch,
                                     ust_diag *diag);

/* Fills pos[0..m n - 1] (caller memory) with a flat start sheet and makes `start` an
 * m x n grid over it (the parameter range copied from part, nrm = NULL): the part's grid
 * points projected onto a horizontal plane. With thesis_min_z the plane is the bounding
 * box's at its minimum z, as in thesis Appendix B; otherwise at its maximum z, where a
 * blank lies on the die before the descending punch pushes it down (the default of
 * the forming view). Returns UST_EINVAL if part is empty. Time: O(m n). */
UST_API ust_status ust_forming_flat_start(const ust_grid *part, bool thesis_min_z, ust_vec3 *pos,
                                          ust_grid *start);

/* As ust_forming_flat_start, with the developed blank b in that plane instead of the
 * flattened grid, rigidly aligned to the part's footprint by least squares (as in
 * ust_scene_blank). Returns UST_EINVAL if the sizes differ. Time: O(m n). */
UST_API ust_status ust_forming_blank_start(const ust_grid *part, const ust_blank *b,
                                           bool thesis_min_z, ust_vec3 *pos, ust_grid *start);

/* ---- Whole parts: the views on a mesh ----------------------------------------------
 *
 * The same views on a triangle mesh (ust_mesh.h: a whole part, every face stitched) and
 * its developed blank (ust_mesh_blank, ust_develop_mesh). Each is the grid view's own code
 * with the mesh's triangles instead of the grid's: the grid views are these views on the
 * grid's triangles, so a grid given as a mesh draws the same surface. What differs: a
 * mesh has no parameter lines, so its "grid lines" are the edges where the face id
 * (tface) changes plus the boundary (outline and holes), each drawn once; a mesh blank's
 * trim lines are its loops (outline and holes); a mesh's normals are m->nrm or, when
 * NULL, the sum of the vector areas of the triangles around each vertex. Scalar fields
 * on a mesh hold m->vertex_count values per vertex or m->triangle_count per triangle
 * (ust_strain_compute_mesh's order). The mesh must pass ust_mesh_validate (UST_EINVAL or
 * UST_ERANGE with its message otherwise); a blank must have the mesh's vertex and
 * triangle counts. Memory: the *_scratch_size functions below; they include the mesh's
 * adjacency (ust_mesh_topology_build, about 60 bytes per triangle) and the lines.
 * Time: O(V + T + pixels). */

/* The range of field f over its first `count` values (as ust_scalar_field_range).
 * Time: O(count). */
UST_API ust_status ust_scalar_field_range_count(const ust_scalar_field *f, size_t count,
                                                ust_real *lo, ust_real *hi);

/* Bytes of scratch ust_scene_part_mesh needs for mesh m (0 for an empty mesh): the depth
 * buffer, the adjacency and lines, the normals and the rasteriser's per-vertex arrays,
 * about 12 w h + 100 T + 60 V bytes. Time: O(1). */
UST_API size_t ust_scene_part_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o);

/* ust_scene_part of mesh m (the automatic view from the triangles' vector areas); the
 * note gives the box and the triangle count. */
UST_API ust_status ust_scene_part_mesh(const ust_mesh *m, const ust_scene_opts *o,
                                       ust_image *img, ust_arena *out, ust_arena *scratch,
                                       ust_diag *diag);

/* Bytes of scratch ust_scene_strain_mesh needs for mesh m (0 for an empty mesh).
 * Time: O(1). */
UST_API size_t ust_scene_strain_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o);

/* ust_scene_strain on mesh m: on the part when `part`, on the blank b when not NULL (its
 * outline and holes drawn over the colours), side by side with both. UST_EINVAL if
 * neither, or b is not of m. */
UST_API ust_status ust_scene_strain_mesh(const ust_mesh *m, bool part, const ust_mesh_blank *b,
                                         const ust_scalar_field *f, const ust_scene_opts *o,
                                         ust_image *img, ust_arena *out, ust_arena *scratch,
                                         ust_diag *diag);

/* Bytes of scratch ust_scene_blank_mesh needs for mesh m (0 for an empty mesh): the
 * lines and the footprint. Time: O(1). */
UST_API size_t ust_scene_blank_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o);

/* ust_scene_blank of mesh blank b developed from mesh m: the blank's triangles filled
 * (flipped ones red), the face boundaries mapped, the outline and the holes thick (a hole
 * shows the background), a scale bar and the blank's size, area, perimeter (every loop),
 * holes and components. With footprint, m's projection along `direction` rigidly aligned
 * to the blank is drawn under it (over) or beside it. UST_EINVAL if b is empty or not of
 * m. */
UST_API ust_status ust_scene_blank_mesh(const ust_mesh_blank *b, const ust_mesh *m,
                                        bool footprint, ust_vec3 direction, bool over,
                                        const ust_scene_opts *o, ust_image *img,
                                        ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ust_dieset_compute sized from the box of the whole mesh m. UST_EINVAL as there. */
UST_API ust_status ust_dieset_compute_mesh(const ust_mesh *m, const ust_dieset_dims *d,
                                           ust_dieset *ds, ust_diag *diag);

/* Bytes of scratch ust_scene_dieset_mesh and ust_scene_forming_mesh need for mesh m (0 for
 * an empty mesh). Time: O(1). */
UST_API size_t ust_scene_dieset_mesh_scratch_size(const ust_mesh *m, const ust_scene_opts *o);

/* ust_scene_dieset for mesh m: the die's and the punch's working faces are the mesh (the
 * punch's offset by the clearance), their walls run along every boundary loop (outline
 * and holes). */
UST_API ust_status ust_scene_dieset_mesh(const ust_mesh *m, const ust_dieset_dims *d,
                                         const ust_scene_opts *o, ust_image *img,
                                         ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ust_scene_forming for mesh m: the sheet at w is (1 - w) start[i] + w m->pos[i] vertex
 * by vertex (start: m->vertex_count positions, from ust_forming_flat_start_mesh or
 * ust_forming_blank_start_mesh). */
UST_API ust_status ust_scene_forming_mesh(const ust_mesh *m, const ust_vec3 *start, ust_real w,
                                          const ust_dieset_dims *d, const ust_scene_opts *o,
                                          ust_image *img, ust_arena *out, ust_arena *scratch,
                                          ust_diag *diag);

/* ust_forming_flat_start for a mesh: pos[i] (m->vertex_count entries, caller memory) is
 * vertex i projected onto the plane z = the box's maximum (minimum with thesis_min_z).
 * UST_EINVAL if m is empty or has no finite point. Time: O(V). */
UST_API ust_status ust_forming_flat_start_mesh(const ust_mesh *m, bool thesis_min_z,
                                               ust_vec3 *pos);

/* ust_forming_blank_start for a mesh: the developed blank b of m in that plane, rigidly
 * aligned to the part's footprint (x, y) by least squares over the vertices. UST_EINVAL
 * if b is not of m. Time: O(V). */
UST_API ust_status ust_forming_blank_start_mesh(const ust_mesh *m, const ust_mesh_blank *b,
                                                bool thesis_min_z, ust_vec3 *pos);

#ifdef __cplusplus
}
#endif

#endif /* UST_SCENE_H */
