/* Internal declarations of the IGES module, shared by src/iges_*.c.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_IGES_INTERNAL_H
#define UST_IGES_INTERNAL_H

#include "ust_internal.h"
#include "ust_iges.h"
#include "ust_nurbs_make.h"

/* Section indices of ust_iges.section_lines. */
#define USTI_S 0
#define USTI_G 1
#define USTI_D 2
#define USTI_P 3
#define USTI_T 4

/* Data columns: Global records use 1-72, parameter records 1-64 (65-72 hold the DE
 * back pointer), directory records nine 8-column fields. */
#define USTI_G_WIDTH 72
#define USTI_P_WIDTH 64

/* One record of the text: where it starts, its length without the line end (it may be
 * shorter than 80 when trailing blanks were stripped), the 1-based line of the text and
 * the sequence number written in columns 74-80 (0 if unreadable). */
typedef struct usti_iges_line {
    uint32_t off;
    uint32_t len;
    uint32_t lineno;
    uint32_t seq;
} usti_iges_line;

/* The document's private tables (struct ust_iges_lines of the public header). */
struct ust_iges_lines {
    const usti_iges_line *sec[5]; /* records of S, G, D, P, T */
    uint32_t count[5];
    const double *matrix;         /* 12 reals (R row-major with T) per entity 124 */
    const uint32_t *aux;          /* per entity: matrix index (124), surface index
                                     (128/143/144), else UINT32_MAX */
};

/* ---- Parse context --------------------------------------------------------------- */

/* What a reader needs while it builds a document: the text, the tables built so far and
 * a sink for warnings (NULL when an entity is re-read after the parse). */
typedef struct usti_iges_build {
    ust_iges *doc;
    struct ust_iges_lines *tab;
    ust_diag *warn;     /* capacity UST_IGES_WARNINGS_MAX, in scratch */
    uint32_t nwarn;
    uint32_t nwarn_total;
} usti_iges_build;

/* Records a warning (a copy of `d` with code `code`); counts it if the list is full. */
void usti_iges_warn(usti_iges_build *b, const ust_diag *d);

/* Sets the position fields of `d` (NULL accepted): section letter, record `ln` (its
 * line and sequence number; NULL leaves them 0), 1-based column `col`, entity. */
void usti_iges_at(ust_diag *d, char section, const usti_iges_line *ln, uint32_t col,
                  uint32_t de, uint16_t type);

/* ---- Lexing of records and sections (iges_lex.c) ------------------------------------- */

/* Splits the text into records, checks the section letters, their order, the line
 * lengths and the sequence numbers, and fills tab->sec / tab->count (arrays in `out`).
 * Refuses the compressed and binary forms. Warnings go to `b`. */
ust_status usti_iges_lex(const char *text, size_t len, struct ust_iges_lines *tab,
                         usti_iges_build *b, ust_arena *out, ust_diag *diag);

/* Reads the Terminate record and compares its counts with the sections. */
ust_status usti_iges_check_terminate(const char *text, const struct ust_iges_lines *tab,
                                     ust_diag *diag);

/* The Start section as one string in `out`. */
ust_status usti_iges_start_text(const char *text, const struct ust_iges_lines *tab,
                                const char **start, ust_arena *out, ust_diag *diag);

/* ---- Parameter streams (iges_param.c) -------------------------------------------------- */

/* A free-format parameter stream over the data columns of consecutive records. A
 * position is linear: (record - first) * width + column (0-based), so the data windows
 * of the records form one string; columns a stripped record lacks read as blanks. */
typedef struct usti_iges_stream {
    const char *text;
    const usti_iges_line *lines; /* the section's records */
    uint32_t first;              /* first record of the stream */
    uint32_t nrec;               /* records in the stream */
    uint32_t width;              /* data columns per record */
    uint32_t pos;                /* next character */
    uint32_t end;                /* nrec * width */
    char pd, rd;                 /* parameter and record delimiters */
    char section;                /* 'G' or 'P' */
    bool done;                   /* the record delimiter has been read */
    bool count_only;             /* numbers are delimited, not converted */
    uint32_t index;              /* parameters read so far */
    uint32_t tok_pos;            /* position of the last parameter read */
    uint32_t de;                 /* entity, for messages (0 in G) */
    uint16_t type;
    usti_iges_build *b;          /* warnings sink, or NULL */
} usti_iges_stream;

#define USTI_TOK_DEFAULT UST_IGES_DEFAULT
#define USTI_TOK_INT UST_IGES_INT
#define USTI_TOK_REAL UST_IGES_REAL
#define USTI_TOK_STRING UST_IGES_STRING

/* One parameter; a string's characters are s_len characters from position s_pos. */
typedef struct usti_iges_tok {
    int kind;
    double r;        /* value of an INT or REAL */
    int32_t i;       /* value of an INT that fits in 32 bits */
    bool ibig;       /* INT beyond 32 bits */
    uint32_t pos;    /* position of its first character */
    uint32_t s_pos, s_len;
    bool last;       /* ended by the record delimiter */
} usti_iges_tok;

/* Starts a stream over records lines[first .. first+count-1]. */
void usti_iges_stream_init(usti_iges_stream *st, const char *text,
                           const usti_iges_line *lines, uint32_t first, uint32_t count,
                           uint32_t width, char pd, char rd, char section);

/* The character at stream position `pos` (blank beyond a stripped record), -1 past
 * the end. */
int usti_iges_char(const usti_iges_stream *st, uint32_t pos);

/* Sets diag's position to stream position `pos` (section, record, 1-based column). */
void usti_iges_pos_at(const usti_iges_stream *st, uint32_t pos, ust_diag *d);

/* Reads the next parameter. Returns UST_OK; UST_EPARSE (malformed, or the records end
 * before a record delimiter; diag names the place); UST_ERANGE (number overflow). */
ust_status usti_iges_next(usti_iges_stream *st, usti_iges_tok *tk, ust_diag *diag);

/* Copies a string token into buf (NUL-terminated, truncated to cap-1). */
void usti_iges_tok_string(const usti_iges_stream *st, const usti_iges_tok *tk, char *buf,
                          size_t cap);

/* Counts the parameters left before the record delimiter (the stream is not moved). */
ust_status usti_iges_count(const usti_iges_stream *st, uint32_t *count, ust_diag *diag);

/* Typed reads naming the parameter `what` in errors. An empty parameter gives `dflt`.
 * Integers accept an integral real (with a warning); reals accept integers. */
ust_status usti_iges_get_int(usti_iges_stream *st, const char *what, int32_t dflt,
                             int32_t *v, ust_diag *diag);
ust_status usti_iges_get_real(usti_iges_stream *st, const char *what, double dflt,
                              double *v, ust_diag *diag);


/* ---- Global and directory sections (iges_global.c, iges_dir.c) ----------------------- */

ust_status usti_iges_global(ust_iges *doc, usti_iges_build *b, ust_arena *out,
                            ust_diag *diag);

/* Reads every directory entry into doc->entities (in `out`) and checks their pointers
 * to the parameter section. */
ust_status usti_iges_directory(ust_iges *doc, usti_iges_build *b, ust_arena *out,
                               ust_diag *diag);

/* Entity of DE `de`, or NULL if `de` is not the DE of an entry. */
const ust_iges_entity *usti_iges_entity(const ust_iges *doc, uint32_t de);

/* Opens the parameter stream of an entity and reads its type number. Returns
 * UST_EPARSE if its pointer is out of range or the type number disagrees. */
ust_status usti_iges_open(const ust_iges *doc, const ust_iges_entity *e,
                          usti_iges_stream *st, usti_iges_build *b, ust_diag *diag);

/* ---- Entities (iges_entity.c) --------------------------------------------------------- */

/* An entity 128 or 126 as the file holds it: doubles in file units, no transformation.
 * For a curve, count_v = 1, degree_v = 0 and the v fields are unused. */
typedef struct usti_iges_raw {
    int32_t k1, k2, m1, m2;
    int32_t prop[5];
    int count_u, count_v, degree_u, degree_v;
    double *knots_u, *knots_v, *weights, *xyz; /* xyz: 3 per control point */
    double u0, u1, v0, v1;
    double normal[3];
    bool weights_vary;
    bool weights_one; /* every weight is exactly 1 */
} usti_iges_raw;

/* Reads and validates entity 128 (curve = false) or 126 (curve = true) of `e`; arrays
 * from `a` when want_arrays (else only the header is checked against the count). */
ust_status usti_iges_read_bspline(const ust_iges *doc, const ust_iges_entity *e, bool curve,
                                  usti_iges_raw *r, ust_arena *a, usti_iges_build *b,
                                  ust_diag *diag);

/* Reads a pointer parameter (a negated pointer reads as its absolute value) and checks
 * that it is 0 (when allow_zero) or the DE of a directory entry. */
ust_status usti_iges_get_ptr(const ust_iges *doc, usti_iges_stream *st, const char *what,
                             bool allow_zero, uint32_t *v, ust_diag *diag);

/* UST_OK if the 124 chain of `e` is valid (every link a valid 124, no cycle), else its
 * error (UST_EPARSE, diag at the entity's D record). */
ust_status usti_iges_chain_check(const ust_iges *doc, const ust_iges_entity *e,
                                 ust_diag *diag);

/* The identity as a 3x4 row-major affine map. */
extern const double usti_iges_identity[12];

/* The composed 124 chain starting at DE `tde` (0: identity) as 3x4 row-major. */
void usti_iges_chain(const ust_iges *doc, uint32_t tde, double m[12]);

/* The error of an invalid 124 chain from entity `from`: the whole chain is walked when
 * `full` (getters), else only its first link (the parse finds bad chains with marks in
 * linear time). UST_OK if nothing is wrong. */
ust_status usti_iges_chain_error(const ust_iges *doc, const ust_iges_entity *from, bool full,
                                 ust_diag *diag);

/* Reads and validates entity 124 `e` into m (3x4 row-major); warnings through b. */
ust_status usti_iges_read_124(const ust_iges *doc, const ust_iges_entity *e, double *m,
                              usti_iges_build *b, ust_diag *diag);

/* out = a o b (out(x) = a(b(x))) for 3x4 row-major affine maps; out may alias a or b. */
void usti_iges_mat_mul(const double *a, const double *b, double *out);

/* True for the entity types that are surfaces (108 ... 198, 143, 144). */
bool usti_iges_is_surface_type(unsigned t);

/* Reads entity 102, 142, 143 or 144 `e` into r; its items into `a` (NULL: checked only);
 * warnings through b (may be NULL). */
ust_status usti_iges_read_refs(const ust_iges *doc, const ust_iges_entity *e,
                               ust_iges_refs *r, ust_arena *a, usti_iges_build *b,
                               ust_diag *diag);

/* ---- Conversion to ust_real (iges_entity.c) ------------------------------------------- */

/* The error of entity `e` (126 when curve, else 128) whose status is not UST_OK, with
 * its reason: its chain's, its reading's, or its status named. */
ust_status usti_iges_base_error(const ust_iges *doc, const ust_iges_entity *e, bool curve,
                                ust_arena *scratch, ust_diag *diag);

/* Checks that converted reals r[0..n-1] and points p[0..np-1] stayed finite (unit scale,
 * transformation, the float build's range); names the first that did not. */
ust_status usti_iges_check_finite(const ust_iges *doc, const ust_iges_entity *e,
                                  const ust_real *r, size_t n, const ust_vec3 *p, size_t np,
                                  ust_diag *diag);

/* True if m is exactly usti_iges_identity. */
bool usti_iges_is_identity(const double *m);

/* *o = scale (m p) (m applied only when `apply`), rounded to ust_real. */
void usti_iges_map_point(const double *m, bool apply, double scale, const double *p,
                         ust_vec3 *o);

/* A ust_real copy of src[0..n-1] in `out`, or NULL when out is full. */
ust_real *usti_iges_copy_reals(ust_arena *out, const double *src, size_t n);

/* Entity 128 `base` as a NURBS in `out`: control points mapped by the 3x4 affine map m
 * (usti_iges_identity: none) and scaled by `scale`, every converted real checked finite.
 * Errors: the entity's own, its reading's, UST_ERANGE, UST_ENOMEM (arenas restored). */
ust_status usti_iges_nurbs_128(const ust_iges *doc, const ust_iges_entity *base,
                               const double *m, double scale, ust_nurbs_surface *s,
                               ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* ---- The catalogue (iges_catalog.c) ---------------------------------------------------- */

/* Reads and validates every entity of the types read; fills the surface list. */
ust_status usti_iges_entities(ust_iges *doc, usti_iges_build *b, ust_arena *out,
                              ust_arena *scratch, ust_diag *diag);

/* ---- Curves and surfaces other than 126 / 128 (iges_geom.c) ---------------------------- */

/* Bytes of the trial `out` in which the parse builds each such entity once (its check):
 * 48 per character of the text (a revolved 126 needs 36 and its generatrix 5) and 256 KiB
 * for the grids of offset surfaces (65 x 65 points and their copy). */
#define USTI_IGES_TRIAL(len) ((size_t)48u * (len) + ((size_t)256u << 10))

/* Scratch the trial build uses beside its `out`: parts' Bezier pieces of compositions, the
 * sampling grid of an offset surface (65 x 65) or the points of an offset curve. */
#define USTI_IGES_TRIAL_SIDE(len) ((size_t)48u * (len) + ((size_t)256u << 10))

/* Flag of usti_iges_geom_surface / _curve: leave the result among the temporaries of the
 * build in `out` (no compaction through scratch; the parse's check). */
#define USTI_IGES_NO_COMPACT 0x100u

/* Types iges_geom.c converts: surfaces 108, 114, 118, 120, 122, 140, 190-198; curves 100,
 * 102, 104, 106, 110, 112, 130. */
bool usti_iges_geom_surface_type(unsigned t);
bool usti_iges_geom_curve_type(unsigned t);

/* The NURBS of surface entity `de` (any type iges_geom.c converts, and 128) with its 124
 * chain (unless UST_IGES_NO_TRANSFORM) and units (unless UST_IGES_FILE_UNITS), as
 * ust_iges_surface_get; `box` (mm, NULL: the default) bounds unbounded surfaces. */
ust_status usti_iges_geom_surface(const ust_iges *doc, uint32_t de, unsigned flags,
                                  const ust_vec3 *box, ust_nurbs_surface *s,
                                  ust_face_kind *kind, bool *unbounded, ust_arena *out,
                                  ust_arena *scratch, ust_diag *diag);

/* The maps from the IGES parameters of surface entity `de` (a type iges_geom.c converts)
 * to those of its NURBS, as ust_iges_surface_maps. */
ust_status usti_iges_geom_maps(const ust_iges *doc, uint32_t de, ust_nurbs_map *mu,
                               ust_nurbs_map *mv, ust_arena *out, ust_arena *scratch,
                               ust_diag *diag);

/* The NURBS of curve entity `de` (100-112, 126, 130), as ust_iges_curve_get. */
ust_status usti_iges_geom_curve(const ust_iges *doc, uint32_t de, unsigned flags,
                                ust_nurbs_curve *c, ust_arena *out, ust_arena *scratch,
                                ust_diag *diag);

/* Writes closed blank-plane loops as an IGES 5.3 file in millimetres (src/iges_write.c):
 * loop k is pos[loop_vertex[loop_start[k] .. loop_start[k + 1] - 1]] (first point not
 * repeated), one closed degree-1 entity 126 each (DE 2k + 1, z = 0, parameter t = 0, 1,
 * ... at its points, subscript k), labelled "OUTLINE" (red) where hole is NULL or
 * hole[k] == 0, else "HOLE" (green). Returns UST_OK; UST_EINVAL (NULL, no loop, a loop
 * of fewer than 3 points, a vertex index >= pos_count or a point not finite);
 * UST_ELIMIT (too large for the format); the first error of `w`. Memory: none. Time:
 * O(points). */
ust_status usti_iges_write_loops(const ust_vec2 *pos, size_t pos_count,
                                 const uint32_t *loop_start, const uint32_t *loop_vertex,
                                 const unsigned char *hole, uint32_t loop_count,
                                 ust_write_fn w, void *ctx, ust_diag *diag);

#endif /* UST_IGES_INTERNAL_H */
