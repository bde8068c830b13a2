/* STEP (ISO 10303-21) reader over a caller buffer: the exchange structure and its faces.
 * SPDX-License-Identifier: MIT
 *
 * Reading. ust_step_parse() reads a whole ISO 10303-21 "clear text encoding" held in
 * memory: the ISO-10303-21; line, the HEADER section (FILE_DESCRIPTION, FILE_NAME with
 * the originating system, FILE_SCHEMA) and one or more DATA sections with simple
 * instances `#n = ENTITY(...)` and complex instances `#n = (A(...) B(...) ...)`, up to
 * END-ISO-10303-21;. Parameters are integers, reals, strings ('' for a quote; the
 * \X\hh, \X2\...\X0\, \X4\...\X0\ and \S\ escapes and \\ are decoded to UTF-8; \P?\
 * code page switches are accepted and ignored), enumerations .T., binaries "...",
 * references #n, $ (unset), * (derived), typed parameters NAME(value) and nested lists.
 * Comments (slash-star to star-slash) and line ends may stand anywhere (line ends even inside tokens:
 * records broken across lines anywhere read as if they were one line). Every reference
 * is resolved to the index of its instance after the whole text is read, so forward
 * references are free; a reference to an instance the file lacks is a warning, and
 * reads as unresolved (UST_STEP_NONE).
 *
 * The document refers to the text (entity names, enumerations), which must outlive it.
 *
 * Faces. ust_step_faces() walks the entity graph from its shape representations to
 * ADVANCED_FACE / FACE_SURFACE entities and fills the format-blind face model of
 * ust_face.h (entity_type 0, id = STEP #id), with the length unit of the geometric
 * context converted to millimetres and placements (MAPPED_ITEM, assembly
 * transformations) applied. An OFFSET_SURFACE of a plane, cylinder, cone, sphere or
 * torus is the elementary surface it is (exact; refused where the distance takes a
 * radius to zero or below, or a torus' tube past its axis); of a B-spline or swept
 * basis, a bilinear grid that follows S + d N within 1e-4 of the basis's size
 * (ust_nurbs_make_offset, at most 129 x 129 samples; its deviation is recorded in the
 * face's max_projection_mm; refused where the basis has no normal or the offset folds
 * over). Its faces have kind UST_FACE_OFFSET.
 *
 * Errors. Every failure fills the optional ust_diag: `line` (1-based line of the text),
 * `col` (1-based column), `entity` (the #id of the instance being read, 0 in the
 * header), `section` 'H' (header) or 'D' (data), `stage` "step". Numbers are read by the
 * core's correctly rounded decimal parser (ust_read_real, src/num.c: no strtod, no
 * locale); a number beyond the double range is UST_ERANGE.
 */
#ifndef UST_STEP_H
#define UST_STEP_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_nurbs.h"
#include "ust_face.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Limits --------------------------------------------------------------------- */

/* @@ UST_STEP_WARNINGS_MAX: warnings kept in a document (each ~200 bytes of `out`);
 * further ones are only counted in ust_step.warnings_total. */
#ifndef UST_STEP_WARNINGS_MAX
#define UST_STEP_WARNINGS_MAX 32
#endif
#if UST_STEP_WARNINGS_MAX < 1
#error "UST_STEP_WARNINGS_MAX must be >= 1"
#endif

/* @@ UST_STEP_DEPTH_MAX: deepest nesting of parameter lists and typed parameters in one
 * instance (B-spline control nets nest 3 deep); deeper is UST_ELIMIT. */
#ifndef UST_STEP_DEPTH_MAX
#define UST_STEP_DEPTH_MAX 32
#endif

/* @@ UST_STEP_NAME_MAX: longest keyword (entity or type name) in characters. */
#ifndef UST_STEP_NAME_MAX
#define UST_STEP_NAME_MAX 256
#endif

/* An unresolved reference, a missing instance. */
#define UST_STEP_NONE UINT32_MAX

/* ---- Values --------------------------------------------------------------------- */

/* Parameter kinds of ust_step_value. */
typedef enum ust_step_kind {
    UST_STEP_UNSET = 0, /* $ */
    UST_STEP_DERIVED,   /* * */
    UST_STEP_INT,       /* an integer (its value in r) */
    UST_STEP_REAL,      /* a real (r) */
    UST_STEP_STRING,    /* a string, decoded: ust_step_string() */
    UST_STEP_ENUM,      /* .NAME. (the name without the dots: ust_step_text()) */
    UST_STEP_BINARY,    /* "hex" (the digits: ust_step_text()) */
    UST_STEP_REF,       /* #n: ref = instance index or UST_STEP_NONE, id = n */
    UST_STEP_LIST,      /* ( ... ): count children follow, in order */
    UST_STEP_TYPED      /* NAME(...): the LIST of its parameters follows (one for a
                           typed parameter, all the attributes for a partial entity of
                           a complex instance) */
} ust_step_kind;

/* One parameter. The values of a document form one array in pre-order: a LIST or TYPED
 * value at index k is followed by its children; the first child is at k + 1 and each
 * next sibling at (child + its span). Use ust_step_child() / ust_step_next(). */
typedef struct ust_step_value {
    uint8_t kind;    /* ust_step_kind */
    uint8_t pad;
    uint16_t code;   /* TYPED: internal code of a known name (0 = unknown) */
    uint32_t n;      /* LIST: child count; STRING: decoded bytes; ENUM, BINARY, TYPED:
                        characters of the name or digits in the text */
    union {
        double r;    /* INT, REAL */
        struct {
            uint32_t a; /* LIST, TYPED: span (values in the subtree, itself included);
                           STRING: offset in ust_step.strings; REF: instance index */
            uint32_t b; /* ENUM, BINARY, TYPED: offset of the name or digits in the
                           text; REF: the #id as written */
        } u;
    } v;
} ust_step_value;

/* One instance of the DATA section. */
typedef struct ust_step_instance {
    uint32_t id;       /* #id */
    uint32_t line;     /* line of its '#' */
    uint32_t value;    /* index of its parameter LIST (simple) or of the LIST of its
                          partial entities, each a TYPED value (complex) */
    uint32_t name_off; /* entity name in the text (simple: the entity; complex: the
                          first partial entity) */
    uint16_t name_len;
    uint16_t code;     /* internal code of a known entity name, 0 otherwise */
    bool complex;
} ust_step_instance;

/* The HEADER section. Strings are "" when absent; list fields hold their first
 * element (and the count where it matters). */
typedef struct ust_step_header {
    const char *description;          /* FILE_DESCRIPTION description[0] */
    const char *implementation_level; /* FILE_DESCRIPTION, e.g. "2;1" */
    const char *name;                 /* FILE_NAME */
    const char *time_stamp;
    const char *author;               /* author[0] */
    const char *organization;         /* organization[0] */
    const char *preprocessor_version;
    const char *originating_system;
    const char *authorization;
    const char *schema;               /* FILE_SCHEMA schema[0] */
    uint32_t schema_count;
} ust_step_header;

/* A parsed exchange structure. Everything lives in the `out` arena of ust_step_parse();
 * the text must stay valid while the document is used. */
typedef struct ust_step {
    const char *text;
    size_t len;
    ust_step_header header;
    const ust_step_instance *instances; /* sorted by #id (ids are unique) */
    uint32_t instance_count;
    const ust_step_value *values;
    uint32_t value_count;
    const char *strings;                /* decoded strings, each NUL-terminated */
    uint32_t string_bytes;
    uint32_t dangling;                  /* references to #ids the file lacks */
    const ust_diag *warnings;           /* the first UST_STEP_WARNINGS_MAX warnings */
    uint32_t warning_count;
    uint32_t warnings_total;
} ust_step;

/* ---- Reading -------------------------------------------------------------------- */

/* Returns true if `text` starts (after a UTF-8 byte order mark, blanks and comments)
 * with "ISO-10303-21": the test every caller uses to tell a STEP file from an IGES one.
 * Time: O(leading blanks). */
UST_API bool ust_step_detect(const char *text, size_t len);

/* Parses the exchange structure `text[0..len-1]` into `doc`.
 *
 * Two passes over the text: the first checks the syntax and counts instances, values
 * and string bytes, the second fills arrays of exactly those sizes. Instances are then
 * sorted by #id (in place; already sorted files cost one linear check) and every
 * reference is resolved by binary search.
 *
 * Returns UST_OK, also when references dangle (counted in `dangling`, each of the first
 * ones a warning naming the referring #id and line); UST_EPARSE for anything malformed:
 * no ISO-10303-21; line, a missing HEADER or DATA section, a record without its ';', an
 * unterminated string or comment, a bad escape (\X\ without two hex digits, \X2\ with a
 * digit count not a multiple of 4, \X4\ not of 8, a code point beyond U+10FFFF or a
 * surrogate), a malformed number or keyword, unbalanced parentheses, an #id defined
 * twice, text after END-ISO-10303-21; other than blanks; UST_ERANGE for a number beyond
 * the double range; UST_ELIMIT for nesting deeper than UST_STEP_DEPTH_MAX, a keyword
 * longer than UST_STEP_NAME_MAX, or a text of 4 GiB or more; UST_ENOMEM if `out` is too
 * small. On error `doc` is untouched, `out` restored and `diag` names the line, column
 * and #id. `scratch` is unused (may be NULL).
 * Memory: out <= ust_step_out_size(len); exactly 16 bytes per value plus 24 per
 * instance plus the decoded strings (about 2.5 bytes per input byte for B-rep files).
 * Time: O(len + references * log(instances)).
 */
UST_API ust_status ust_step_parse(const char *text, size_t len, ust_step *doc,
                                  ust_arena *out, ust_arena *scratch, ust_diag *diag);

/* Returns an upper bound of the `out` bytes ust_step_parse() uses for a text of `len`
 * bytes: every value needs at least one character of text and every instance four
 * ("#1=X"), so 16 len + 6 len + len + the warnings. Time: O(1). */
UST_API size_t ust_step_out_size(size_t len);

/* Returns the index of the instance #id, or UST_STEP_NONE. Time: O(log n). */
UST_API uint32_t ust_step_find(const ust_step *doc, uint32_t id);

/* The first child of LIST or TYPED value `k` (UST_STEP_NONE if it has none or `k` is
 * neither), and the sibling after value `k` inside its parent (no check that one
 * exists: count children with the parent's `n`). Time: O(1). */
UST_API uint32_t ust_step_child(const ust_step *doc, uint32_t k);
UST_API uint32_t ust_step_next(const ust_step *doc, uint32_t k);

/* Child `i` of LIST value `k`, or UST_STEP_NONE if `k` is not a list or has fewer
 * children. Time: O(1) when every child is a single value (a list of references or
 * numbers), O(i) otherwise. */
UST_API uint32_t ust_step_item(const ust_step *doc, uint32_t k, uint32_t i);

/* The decoded UTF-8 text of STRING value `k` (NUL-terminated), "" for another kind. */
UST_API const char *ust_step_string(const ust_step *doc, uint32_t k);

/* The characters of an ENUM, BINARY or TYPED value or of an instance's entity name in
 * the text: stores the length in *n and returns a pointer into the text (not
 * NUL-terminated). Line ends inside a name broken across lines are part of the
 * returned span (ust_step_name_is skips them). */
UST_API const char *ust_step_text(const ust_step *doc, uint32_t k, uint32_t *n);

/* True if the entity name of instance `inst` (a simple instance, or any partial entity
 * of a complex one) is `name` (upper case). Time: O(name length * partials). */
UST_API bool ust_step_is(const ust_step *doc, uint32_t inst, const char *name);

/* ---- Faces ---------------------------------------------------------------------- */

/* What ust_step_faces() found besides the faces. */
typedef struct ust_step_model {
    ust_face *faces;          /* every face of every shape, in order of discovery */
    uint32_t face_count;
    uint32_t usable;          /* faces with status UST_OK */
    double mm_per_unit;       /* length unit of the (first) geometric context (1 when the
                                 file has none, -1 when it cannot be read) */
    const char *units;        /* its name: "MM", "M", "INCH", "CM", ..., "OTHER" for
                                 another factor, "UNKNOWN" */
    const char *const *products; /* PRODUCT names (decoded strings of the document) */
    uint32_t product_count;
    uint32_t solid_count;     /* MANIFOLD_SOLID_BREP and BREP_WITH_VOIDS */
    uint32_t shell_count;     /* shells reached */
    uint32_t placed_count;    /* shape instances placed (assembly occurrences) */
    uint32_t pcurve_edges;    /* loop segments of B-spline faces taken from the edges'
                                 PCURVEs on the face's surface (2D B-spline curves) */
    double pcurve_max_dev_mm; /* the largest distance of the surface along those from the
                                 model-space edges' polylines; -1 when none */
} ust_step_model;

/* Returns an upper bound of the `out` bytes ust_step_faces() uses for `doc` (faces,
 * their surfaces and trim loops), from the same walk counting instead of building; 0 if
 * `scratch` is too small for the walk (or doc is NULL). `scratch` is restored.
 * Time: that of ust_step_faces(). */
UST_API size_t ust_step_faces_size(const ust_step *doc, ust_arena *scratch);

/* Returns an upper bound of the `scratch` bytes ust_step_faces() uses: a few words per
 * instance for the walk, the relations and the placed items, plus the sampled points
 * of the largest face, plus, when the file has an OFFSET_SURFACE, the sample grid of its
 * approximation (2 x UST_STEP_OFFSET_GRID^2 points: 0.8 MB in double). Time:
 * O(instances). */
UST_API size_t ust_step_faces_scratch_size(const ust_step *doc);

/* Builds the faces of `doc` into `model`.
 *
 * Two walks: the first counts, the second fills arrays of exactly those sizes.
 * Shapes are found from SHAPE_DEFINITION_REPRESENTATION and shape representations;
 * MANIFOLD_SOLID_BREP, BREP_WITH_VOIDS, SHELL_BASED_SURFACE_MODEL, CLOSED_SHELL and
 * OPEN_SHELL lead to faces. Each placed instance of a shape (MAPPED_ITEM,
 * SHAPE_REPRESENTATION_RELATIONSHIP with REPRESENTATION_RELATIONSHIP_WITH_
 * TRANSFORMATION) gives its faces once, transformed. A face that cannot be built keeps
 * its reason (an unsupported surface type, a dangling reference, a malformed
 * parameter) and never fails the call.
 * A representation whose length unit cannot be read (not SI metres with a prefix, nor a
 * CONVERSION_BASED_UNIT on a length unit) gives unusable faces with that reason.
 * Returns UST_OK; UST_ENOMEM. On error
 * `model` is untouched and `out` restored; `scratch` is restored in every case.
 * Memory: out <= ust_step_faces_size(doc, scratch), scratch <=
 * ust_step_faces_scratch_size(doc).
 * Time: O(instances + control points).
 */
UST_API ust_status ust_step_faces(const ust_step *doc, ust_step_model *model,
                                  ust_arena *out, ust_arena *scratch, ust_diag *diag);

#ifdef __cplusplus
}
#endif

#endif /* UST_STEP_H */
