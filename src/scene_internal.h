/* Internal interface of the scene files: the canvas base (scene_canvas.c) and the views
 * that draw on it (scene.c, scene_plan.c, scene_gauss.c, scene_dieset.c).
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_SCENE_INTERNAL_H
#define UST_SCENE_INTERNAL_H

#include "ust_internal.h"
#include "ust_scene.h"

/* A picture being drawn: the framebuffer (colour in `out`, depth in `scratch`) and the
 * resolved options. */
typedef struct usti_canvas {
    ust_raster r;
    ust_scene_opts o;
    int sc; /* font scale */
} usti_canvas;

/* Bytes of scratch a canvas takes (the depth buffer) for options o. */
size_t usti_canvas_scratch_size(const ust_scene_opts *o);

/* Allocates the image (out) and depth buffer (scratch, when depth), cleared, and
 * resolves the options (NULL: defaults for 640 x 480). UST_EINVAL for a bad size. */
ust_status usti_canvas_begin(usti_canvas *c, const ust_scene_opts *o, bool depth,
                             ust_arena *out, ust_arena *scratch);

/* The title (o.title, or `fallback` when o.title is NULL) at the top left; returns the
 * y below it. */
int32_t usti_canvas_title(usti_canvas *c, const char *fallback);

/* Notes at the bottom left: texts[0..n-1] word-wrapped to the image width, at most a
 * third of the image high (later lines dropped). Returns their height in pixels (0 when
 * there are none) and draws them when `draw` (call once without to reserve space). */
int32_t usti_canvas_notes(usti_canvas *c, const char *const *texts, int n, bool draw);

/* Frames the box with the options' camera settings (or o.camera) into the viewport. */
ust_status usti_scene_view(const usti_canvas *c, ust_vec3 lo, ust_vec3 hi, ust_vec3 def_dir,
                           ust_real vx, ust_real vy, ust_real vw, ust_real vh, ust_view *v);

/* The triangles a view draws: an m x n grid (tri NULL; ust_grid order) or a mesh (tri),
 * with, for a mesh, the edges drawn as its "grid lines" (the boundary and where the face
 * id changes) and its boundary loops (the walls of the die set's tools). One code path
 * per view: the grid views describe their grid with usti_surf_grid, the mesh views
 * their mesh with usti_surf_mesh. */
typedef struct usti_surf {
    const ust_vec3 *pos;
    const ust_vec3 *nrm;      /* per vertex, or NULL (estimated) */
    size_t nv;
    uint32_t m, n;            /* grid */
    const uint32_t *tri;      /* mesh: 3 per triangle */
    size_t nt;                /* triangles (grid: 2 (m-1)(n-1)) */
    const uint32_t *line;     /* mesh: vertex pairs of the edges drawn as lines */
    size_t line_count;
    uint32_t loop_count;      /* mesh: boundary loops */
    const uint32_t *loop_start, *loop_vertex;
} usti_surf;

/* The grid surface of pos (m x n) with normals nrm (or NULL). */
void usti_surf_grid(usti_surf *s, const ust_vec3 *pos, const ust_vec3 *nrm, uint32_t m,
                    uint32_t n);

/* The surface of mesh `msh`: its adjacency (ust_mesh_topology_build) gives the lines
 * (boundary edges, and edges between triangles of different tface when tface is given)
 * and the loops, all in `scratch` (not restored: the caller's mark frees them).
 * UST_EINVAL for an invalid mesh, UST_ENOMEM. */
ust_status usti_surf_mesh(usti_surf *s, const ust_mesh *msh, ust_arena *scratch);

/* The counts and triangles of mesh `msh` into s (no positions, lines or loops), for the
 * scratch sizes; false (s cleared) for a mesh without 3 vertices and a triangle. */
bool usti_surf_shape(usti_surf *s, const ust_mesh *msh);

/* Bytes of scratch usti_surf_mesh takes (and keeps) for mesh `msh`. */
size_t usti_surf_mesh_size(const ust_mesh *msh);

/* The vertex indices of triangle t of s. */
void usti_surf_tri(const usti_surf *s, size_t t, size_t v[3]);

/* Per-vertex normals of s (grid: usti_grid_normals; mesh: the sum of the triangles'
 * vector areas around each vertex) into nrm[0..nv-1]. */
void usti_surf_normals(const usti_surf *s, ust_vec3 *nrm);

/* UST_OK when mesh `msh` is one a view can draw (positions, triangles, ust_mesh_validate,
 * a finite point); else the error with diag naming the view. */
ust_status usti_mesh_check(const ust_mesh *msh, const char *view, ust_diag *diag);

/* usti_part_view_dir of a grid or mesh. */
void usti_surf_view_dir(const usti_surf *s, ust_vec3 punch, ust_vec3 *dir, ust_vec3 *up);

/* usti_part_view of a grid or mesh. */
ust_status usti_surf_view(const usti_canvas *c, const usti_surf *s, ust_real vx, ust_real vy,
                          ust_real vw, ust_real vh, ust_view *v);

/* usti_draw_surface of a grid or mesh (normals estimated when s->nrm is NULL). */
ust_status usti_draw_surf(usti_canvas *c, const ust_view *v, const usti_surf *s, ust_rgb colour,
                          const ust_scalar_field *f, ust_real lo, ust_real hi, uint8_t alpha,
                          ust_arena *scratch);

/* Fills *mesh with the triangles of s (tri or grid), positions pos and normals nrm. */
void usti_surf_draw_mesh(const usti_surf *s, const ust_vec3 *pos, const ust_vec3 *nrm,
                         ust_draw_mesh *mesh);

/* Bytes of scratch usti_draw_surf needs for s (s->tri given, or a grid). */
size_t usti_surf_draw_scratch_size(const usti_surf *s, bool sort);

/* A blank a plane view draws: the plane positions of a surface's vertices (its triangles
 * from a usti_surf), the bounding box, and the loops drawn over it: a grid blank's trim
 * line (outline[]) or a mesh blank's outline and holes (loop_start and loop_vertex into
 * pos). */
typedef struct usti_plane_blank {
    const ust_vec2 *pos;
    ust_vec2 lo, hi;
    const ust_vec2 *outline;
    size_t outline_count;
    uint32_t loop_count;
    const uint32_t *loop_start, *loop_vertex;
} usti_plane_blank;

/* The plane blank of mesh blank b; false when b is empty or not of mesh m (its vertex
 * and triangle counts). */
bool usti_mesh_plane_blank(const ust_mesh_blank *b, const ust_mesh *m, usti_plane_blank *pb);

/* The automatic view of the part (ust_scene_part): from the punch side (the unit
 * direction `punch`, or estimated from the sheet when zero), tilted 30 degrees about the
 * part's long axis across it (see ust_scene_part for the rule); *dir from the part
 * towards the eye, *up the image's up (+z, or the punch's direction when *dir is nearly
 * along z). */
void usti_part_view_dir(const ust_grid *g, ust_vec3 punch, ust_vec3 *dir, ust_vec3 *up);

/* Lifts light l to the part views' floor: ambient at least 0.45 (diffuse lowered so the
 * sum stays at most 1), two-sided. */
void usti_part_light(ust_light *l);

/* Frames the finite points p[0..n-1] seen from direction dir (towards the eye) with up
 * (replaced by +z or +y when parallel to dir) tightly: ust_camera_frame_points (or
 * o.camera as given). */
ust_status usti_frame_points(const usti_canvas *c, const ust_vec3 *p, size_t n, ust_vec3 dir,
                             ust_vec3 up, ust_real vx, ust_real vy, ust_real vw, ust_real vh,
                             ust_view *v);

/* The part's view into the viewport: o.view_dir (and o.up, default +z) when given, else
 * usti_part_view_dir with o.punch; framed by usti_frame_points. */
ust_status usti_part_view(const usti_canvas *c, const ust_grid *g, ust_real vx, ust_real vy,
                          ust_real vw, ust_real vh, ust_view *v);

/* Per-vertex normals of an m x n grid by central differences (one-sided at the edges);
 * nrm has m n entries. */
void usti_grid_normals(const ust_vec3 *pos, uint32_t m, uint32_t n, ust_vec3 *nrm);

/* Grid-line step for an m x n grid: o.grid_step, or about 16 lines across. */
uint32_t usti_grid_step(const ust_scene_opts *o, uint32_t m, uint32_t n);

/* A small x-y-z axis triad of the view's rotation with its foot at (x, y) pixels. */
void usti_draw_triad(usti_canvas *c, const ust_view *v, int32_t x, int32_t y, int32_t len);

/* Draws a shaded grid surface (colour, or ramp-mapped scalar field f) with its grid
 * lines when o.grid_lines. nrm may be NULL (estimated into scratch). */
ust_status usti_draw_surface(usti_canvas *c, const ust_view *v, const ust_vec3 *pos,
                             const ust_vec3 *nrm, uint32_t m, uint32_t n, ust_rgb colour,
                             const ust_scalar_field *f, ust_real lo, ust_real hi,
                             uint8_t alpha, ust_arena *scratch);

/* Bytes of scratch usti_draw_surface needs. */
size_t usti_surface_scratch_size(uint32_t m, uint32_t n, bool sort);

/* Formats v with 4 significant digits into buf (32 bytes) and returns buf. */
const char *usti_num(char *buf, ust_real v);

/* A 2D mapping from plane coordinates (mm, y up) to pixels (y down): a uniform scale
 * that fits [x0, x1] x [y0, y1] into the pixel box (bx, by, bw, bh), centred. */
typedef struct usti_map2 {
    ust_real s, ox, oy; /* px = ox + s x, py = oy - s y */
} usti_map2;
void usti_map2_fit(usti_map2 *m, ust_real x0, ust_real y0, ust_real x1, ust_real y1,
                   ust_real bx, ust_real by, ust_real bw, ust_real bh);
ust_real usti_map2_x(const usti_map2 *m, ust_real x);
ust_real usti_map2_y(const usti_map2 *m, ust_real y);

/* Draws the trim lines of b (its outline[] and its loops) through mapping mp in the
 * foreground colour, `width` pixels wide. */
void usti_draw_plane_loops(usti_canvas *c, const usti_map2 *mp, const usti_plane_blank *b,
                           ust_real width);

/* Draws a scale bar of a nice length (1, 2 or 5 times a power of ten mm) about a fifth
 * of max_px long, with its left end at (x, y). */
void usti_scale_bar(usti_canvas *c, const usti_map2 *m, int32_t x, int32_t y, int32_t max_px);

/* The rigid 2D motion (rotation angle as cos/sin, then translation) that best maps the
 * points a[i] onto b[i] in least squares (Kabsch / Umeyama without scale). */
void usti_align2(const ust_vec2 *a, const ust_vec2 *b, size_t n, ust_real *c, ust_real *s,
                 ust_vec2 *t);

/* Projects grid positions along the unit direction d onto its perpendicular plane, in
 * the frame (e1, e2) with e1 x e2 = d, into out[0..n-1]. */
void usti_project_plane(const ust_vec3 *p, size_t n, ust_vec3 d, ust_vec2 *out);

/* Legend of a categorical field: swatches and names from (x, y) downwards. */
void usti_category_legend(usti_canvas *c, int32_t x, int32_t y, unsigned count,
                          const ust_rgb *colours, const char *const *names);

/* A pixel rectangle [x0, x1) x [y0, y1). */
typedef struct usti_rect {
    int32_t x0, y0, x1, y1;
} usti_rect;

usti_rect usti_rect_make(int32_t x0, int32_t y0, int32_t x1, int32_t y1);

/* Whether rectangles a and b share a pixel (exact integer test). */
bool usti_rect_overlap(usti_rect a, usti_rect b);

/* Whether a lies inside b. */
bool usti_rect_inside(usti_rect a, usti_rect b);

#define USTI_LABELS_MAX 12

/* What a view did, for the tests (NULL in the public entry points): the part view's
 * viewport (the part is framed in it; title and notes outside), the die set's label
 * boxes (text and its padding) as placed. */
typedef struct usti_scene_debug {
    usti_rect view;
    unsigned label_count;
    usti_rect label[USTI_LABELS_MAX];
    bool label_drawn[USTI_LABELS_MAX];
    usti_rect sheet; /* die set: the screen box of the sheet */
} usti_scene_debug;

/* ust_scene_part, with what it did into *dbg (if not NULL). */
ust_status usti_scene_part_dbg(const ust_grid *g, const ust_scene_opts *o, usti_scene_debug *dbg,
                               ust_image *img, ust_arena *out, ust_arena *scratch,
                               ust_diag *diag);

/* ust_scene_dieset, with the label boxes into *dbg (if not NULL). */
ust_status usti_scene_dieset_dbg(const ust_grid *g, const ust_dieset_dims *d,
                                 const ust_scene_opts *o, usti_scene_debug *dbg, ust_image *img,
                                 ust_arena *out, ust_arena *scratch, ust_diag *diag);

#endif /* UST_SCENE_INTERNAL_H */
