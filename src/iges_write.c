/* IGES writer: entity 128 surfaces and entity 126 blank outlines and grid lines, as
 * fixed-format 80-column ASCII IGES 5.3 in millimetres.
 * SPDX-License-Identifier: MIT
 *
 * Reference: IGES 5.3 chapter 2 (S, G, D, P, T sections; parameters never split
 * across records except Hollerith strings), 4.23 (entity 126), 4.24 (entity 128).
 * The writer streams through the callback without buffering the file: an entity's
 * parameter records are first formatted in counting mode to learn the line count its
 * directory entry announces, then formatted again for output, so the cost is twice
 * the formatting of every real (each O(1) for ordinary values) and no memory.
 */
#include "iges_internal.h"
#include "ust_grid.h"

#define SEQ_MAX 9999999u

#ifdef UST_REAL_FLOAT
#define AS_FLOAT true
#else
#define AS_FLOAT false
#endif

typedef struct wr {
    ust_write_fn w;
    void *ctx;
    ust_status st;      /* first failure; later output is suppressed */
    uint32_t seq[5];    /* records written per section */
    bool counting;      /* count parameter records only */
    uint32_t count;     /* records counted */
    char buf[81];       /* the record being filled */
    uint32_t col;       /* characters in buf */
    uint32_t width;     /* data columns of the section being written */
    char section;
    uint32_t de;        /* back pointer of parameter records */
    ust_diag *diag;
} wr;

static size_t put_u32(char *s, uint32_t v)
{
    char t[10];
    size_t n = 0, i;
    do {
        t[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0);
    for (i = 0; i < n; i++) {
        s[i] = t[n - 1 - i];
    }
    return n;
}

/* Right-justifies `v` (or `txt`) in an 8-column field. */
static void field8(char *dst, const char *txt, size_t n)
{
    size_t i;
    for (i = 0; i < 8; i++) {
        dst[i] = ' ';
    }
    if (n > 8) {
        n = 8;
    }
    memcpy(dst + 8 - n, txt, n);
}

static void field8_int(char *dst, long v)
{
    char t[12];
    size_t n = 0;
    if (v < 0) {
        t[n++] = '-';
        n += put_u32(t + n, (uint32_t)(-v));
    } else {
        n = put_u32(t, (uint32_t)v);
    }
    field8(dst, t, n);
}

static int sec_index(char c)
{
    return c == 'S' ? 0 : c == 'G' ? 1 : c == 'D' ? 2 : c == 'P' ? 3 : 4;
}

/* Writes one record: data (padded to 72 columns), section letter, sequence number. */
static void record(wr *w, const char *data, size_t n, char section)
{
    char line[82];
    int k = sec_index(section);
    char num[10];
    size_t nl, i;
    if (w->st != UST_OK) {
        return;
    }
    if (w->seq[k] >= SEQ_MAX) {
        w->st = ust_diag_set(w->diag, UST_ELIMIT,
                             "section %c would need more than %u records", section,
                             (unsigned)SEQ_MAX);
        return;
    }
    w->seq[k]++;
    for (i = 0; i < 72; i++) {
        line[i] = i < n ? data[i] : ' ';
    }
    line[72] = section;
    nl = put_u32(num, w->seq[k]);
    for (i = 0; i < 7; i++) {
        line[73 + i] = i < 7 - nl ? ' ' : num[i - (7 - nl)];
    }
    line[80] = '\n';
    w->st = w->w(w->ctx, line, 81);
}

/* ---- Free-format sections (G and P) ---------------------------------------------- */

static void flush_line(wr *w)
{
    if (w->col == 0) {
        return;
    }
    if (w->section == 'P') {
        uint32_t i;
        for (i = w->col; i < 64; i++) {
            w->buf[i] = ' ';
        }
        field8_int(w->buf + 64, (long)w->de);
        w->buf[64] = ' ';
        if (w->counting) {
            w->count++;
        } else {
            record(w, w->buf, 72, 'P');
        }
    } else {
        record(w, w->buf, w->col, w->section);
    }
    w->col = 0;
}

/* Appends a token and its delimiter; a token that does not fit starts a new record,
 * and only a Hollerith string longer than a record is split. */
static void token(wr *w, const char *t, size_t n, char delim, bool splittable)
{
    size_t i;
    if (w->col + n + 1 > w->width && w->col > 0 && !(splittable && n + 1 > w->width)) {
        flush_line(w);
    }
    for (i = 0; i < n; i++) {
        if (w->col == w->width) {
            flush_line(w);
        }
        w->buf[w->col++] = t[i];
    }
    if (w->col == w->width) {
        flush_line(w);
    }
    w->buf[w->col++] = delim;
}

static void tok_int(wr *w, long v, char delim)
{
    char t[12];
    size_t n = 0;
    if (v < 0) {
        t[n++] = '-';
        n += put_u32(t + n, (uint32_t)(-v));
    } else {
        n = put_u32(t, (uint32_t)v);
    }
    token(w, t, n, delim, false);
}

static void tok_real(wr *w, double v, char delim)
{
    char t[32];
    size_t n = ust_iges_format_real(v, AS_FLOAT, t, sizeof t);
    if (n == 0) {
        t[0] = '0';
        t[1] = '.';
        n = 2; /* not reached: inputs are checked to be finite */
    }
    token(w, t, n, delim, false);
}

/* A Hollerith string of printable characters (others become '?'), at most 256. */
static void tok_str(wr *w, const char *s, char delim)
{
    char t[270];
    size_t len = 0, n, i;
    while (s[len] != '\0' && len < 256) {
        len++;
    }
    if (len == 0) {
        token(w, "", 0, delim, false); /* an empty field: the default, read as "" */
        return;
    }
    n = put_u32(t, (uint32_t)len);
    t[n++] = 'H';
    for (i = 0; i < len; i++) {
        char c = s[i];
        t[n++] = (c >= 0x20 && c < 0x7f) ? c : '?';
    }
    token(w, t, n, delim, true);
}

/* ---- Entities ---------------------------------------------------------------------- */

/* One entity to write: a surface, or a degree-1 polyline through points
 * pts[first + k * stride], k = 0..npts-1 (closed: point `first` once more at the end). */
typedef struct went {
    uint16_t type;
    const ust_nurbs_surface *s;
    const ust_vec2 *pts;
    size_t first, stride, npts;
    const uint32_t *idx; /* not NULL: point i is pts[idx[first + i]] (stride unused) */
    bool closed;
    const char *label;
    long subscript;
    long color;
    /* faces (ust_iges_write_faces): the status field, the form, and the parameters of a
     * 142 or 144 (NULL for the others) */
    const char *status;
    const long *ints;
    size_t nints;
} went;

static void emit_surface(wr *w, const ust_nurbs_surface *s, char pd, char rd)
{
    size_t i, nku = (size_t)s->count_u + (size_t)s->degree_u + 1u;
    size_t nkv = (size_t)s->count_v + (size_t)s->degree_v + 1u;
    size_t ncp = (size_t)s->count_u * (size_t)s->count_v;
    tok_int(w, 128, pd);
    tok_int(w, s->count_u - 1, pd);
    tok_int(w, s->count_v - 1, pd);
    tok_int(w, s->degree_u, pd);
    tok_int(w, s->degree_v, pd);
    tok_int(w, s->closed_u ? 1 : 0, pd);
    tok_int(w, s->closed_v ? 1 : 0, pd);
    tok_int(w, ust_nurbs_weights_vary(s->weights, ncp) ? 0 : 1, pd);
    tok_int(w, s->periodic_u ? 1 : 0, pd);
    tok_int(w, s->periodic_v ? 1 : 0, pd);
    for (i = 0; i < nku && w->st == UST_OK; i++) {
        tok_real(w, (double)s->knots_u[i], pd);
    }
    for (i = 0; i < nkv && w->st == UST_OK; i++) {
        tok_real(w, (double)s->knots_v[i], pd);
    }
    for (i = 0; i < ncp && w->st == UST_OK; i++) {
        tok_real(w, s->weights != NULL ? (double)s->weights[i] : 1.0, pd);
    }
    for (i = 0; i < ncp && w->st == UST_OK; i++) {
        tok_real(w, (double)s->ctrl[i].x, pd);
        tok_real(w, (double)s->ctrl[i].y, pd);
        tok_real(w, (double)s->ctrl[i].z, pd);
    }
    tok_real(w, (double)s->u0, pd);
    tok_real(w, (double)s->u1, pd);
    tok_real(w, (double)s->v0, pd);
    tok_real(w, (double)s->v1, rd);
}

static void emit_polyline(wr *w, const went *e, char pd, char rd)
{
    size_t k = e->npts + (e->closed ? 1u : 0u) - 1u, i;
    tok_int(w, 126, pd);
    tok_int(w, (long)k, pd);
    tok_int(w, 1, pd);
    tok_int(w, 1, pd);                  /* PROP1 planar */
    tok_int(w, e->closed ? 1 : 0, pd);  /* PROP2 closed */
    tok_int(w, 1, pd);                  /* PROP3 polynomial */
    tok_int(w, 0, pd);                  /* PROP4 not periodic */
    tok_real(w, 0.0, pd);
    for (i = 0; i <= k && w->st == UST_OK; i++) {
        tok_real(w, (double)i, pd);
    }
    tok_real(w, (double)k, pd);
    for (i = 0; i <= k && w->st == UST_OK; i++) {
        tok_real(w, 1.0, pd);
    }
    for (i = 0; i <= k && w->st == UST_OK; i++) {
        size_t q = i == e->npts ? 0u : i;
        const ust_vec2 *p = e->idx != NULL ? &e->pts[e->idx[e->first + q]]
                                           : &e->pts[e->first + q * e->stride];
        tok_real(w, (double)p->x, pd);
        tok_real(w, (double)p->y, pd);
        tok_real(w, 0.0, pd);
    }
    tok_real(w, 0.0, pd);
    tok_real(w, (double)k, pd);
    tok_real(w, 0.0, pd);
    tok_real(w, 0.0, pd);
    tok_real(w, 1.0, rd);
}

static void emit_entity(wr *w, const went *e, uint32_t de)
{
    w->section = 'P';
    w->width = 64;
    w->de = de;
    w->col = 0;
    if (e->type == 128) {
        emit_surface(w, e->s, ',', ';');
    } else if (e->ints != NULL) {
        size_t i;
        tok_int(w, e->type, ',');
        for (i = 0; i < e->nints; i++) {
            tok_int(w, e->ints[i], i + 1u < e->nints ? ',' : ';');
        }
    } else {
        emit_polyline(w, e, ',', ';');
    }
    flush_line(w);
}

static void dir_entry(wr *w, const went *e, uint32_t pseq, uint32_t plines)
{
    char l1[72], l2[72];
    size_t ln = 0;
    field8_int(l1, e->type);
    field8_int(l1 + 8, (long)pseq);
    field8_int(l1 + 16, 0);  /* structure */
    field8_int(l1 + 24, 1);  /* line font: solid */
    field8_int(l1 + 32, 0);  /* level */
    field8_int(l1 + 40, 0);  /* view */
    field8_int(l1 + 48, 0);  /* transformation matrix */
    field8_int(l1 + 56, 0);  /* label display */
    memcpy(l1 + 64, e->status != NULL ? e->status : "00000000", 8);
    record(w, l1, 72, 'D');
    field8_int(l2, e->type);
    field8_int(l2 + 8, 0);   /* line weight */
    field8_int(l2 + 16, e->color);
    field8_int(l2 + 24, (long)plines);
    field8_int(l2 + 32, 0);  /* form */
    field8(l2 + 40, "", 0);
    field8(l2 + 48, "", 0);
    while (e->label[ln] != '\0' && ln < 8) {
        ln++;
    }
    field8(l2 + 56, e->label, ln);
    field8_int(l2 + 64, e->subscript);
    record(w, l2, 72, 'D');
}

/* ---- Whole files --------------------------------------------------------------------- */

typedef struct wfile {
    const ust_iges_write_info *info;
    const char *start_default;
    double max_coord;
    /* The entity list is virtual: entity(k) fills a went. */
    size_t count;
    void (*entity)(const void *src, size_t k, went *e);
    const void *src;
} wfile;

static void write_start(wr *w, const char *text)
{
    char line[72];
    size_t n = 0;
    bool any = false;
    for (;; text++) {
        char c = *text;
        if (c == '\0' || c == '\n' || n == 72) {
            record(w, line, n, 'S');
            any = true;
            n = 0;
            if (c == '\0') {
                break;
            }
            if (c == '\n') {
                continue;
            }
        }
        line[n++] = (c >= 0x20 && c < 0x7f) ? c : '?';
    }
    if (!any) {
        record(w, "", 0, 'S');
    }
}

static ust_status write_file(const wfile *f, ust_write_fn fn, void *ctx, ust_diag *diag)
{
    wr w;
    const ust_iges_write_info *in = f->info;
    const char *date = (in != NULL && in->date != NULL) ? in->date : "20000101.000000";
    const char *name = (in != NULL && in->file_name != NULL) ? in->file_name : "unstamp.igs";
    uint32_t pseq = 1, plines;
    size_t k;
    went e;
    char tail[72];
    memset(&w, 0, sizeof w);
    w.w = fn;
    w.ctx = ctx;
    w.diag = diag;
    write_start(&w, (in != NULL && in->start_text != NULL) ? in->start_text
                                                           : f->start_default);
    /* Global section. */
    w.section = 'G';
    w.width = 72;
    w.col = 0;
    token(&w, "1H,", 3, ',', false);
    token(&w, "1H;", 3, ',', false);
    tok_str(&w, "unstamp", ',');
    tok_str(&w, name, ',');
    tok_str(&w, "unstamp " UST_VERSION_STRING, ',');
    tok_str(&w, "unstamp IGES writer " UST_VERSION_STRING, ',');
    tok_int(&w, 32, ',');
    tok_int(&w, 38, ',');
    tok_int(&w, 6, ',');
    tok_int(&w, 308, ',');
    tok_int(&w, 15, ',');
    tok_str(&w, "unstamp", ',');
    tok_real(&w, 1.0, ',');
    tok_int(&w, 2, ',');
    tok_str(&w, "MM", ',');
    tok_int(&w, 1, ',');
    tok_real(&w, 1.0, ',');
    tok_str(&w, date, ',');
    tok_real(&w, 1e-6, ',');
    tok_real(&w, f->max_coord, ',');
    tok_str(&w, (in != NULL && in->author != NULL) ? in->author : "", ',');
    tok_str(&w, (in != NULL && in->organization != NULL) ? in->organization : "", ',');
    tok_int(&w, 11, ',');
    tok_int(&w, 0, ',');
    tok_str(&w, date, ';');
    flush_line(&w);
    /* Directory: each entity's parameter records are counted first. */
    for (k = 0; k < f->count && w.st == UST_OK; k++) {
        f->entity(f->src, k, &e);
        w.counting = true;
        w.count = 0;
        emit_entity(&w, &e, (uint32_t)(2u * k + 1u));
        w.counting = false;
        plines = w.count;
        dir_entry(&w, &e, pseq, plines);
        if (pseq > SEQ_MAX - plines) {
            w.st = ust_diag_set(diag, UST_ELIMIT, "the P section would exceed %u records",
                                (unsigned)SEQ_MAX);
        }
        pseq += plines;
    }
    for (k = 0; k < f->count && w.st == UST_OK; k++) {
        f->entity(f->src, k, &e);
        emit_entity(&w, &e, (uint32_t)(2u * k + 1u));
    }
    /* Terminate. */
    {
        size_t n = 0;
        int s;
        static const char letters[4] = {'S', 'G', 'D', 'P'};
        for (s = 0; s < 4; s++) {
            char num[10];
            size_t nl = put_u32(num, w.seq[s]), i;
            tail[n++] = letters[s];
            for (i = 0; i < 7; i++) {
                tail[n++] = i < 7 - nl ? ' ' : num[i - (7 - nl)];
            }
        }
        record(&w, tail, n, 'T');
    }
    return w.st;
}

/* ---- Surfaces ------------------------------------------------------------------------ */

static bool finite(double x)
{
    return x == x && x - x == x - x;
}

static ust_status check_surface(const ust_nurbs_surface *s, size_t idx, double *maxc,
                                ust_diag *diag)
{
    size_t i, nku, nkv, ncp;
    if (s->degree_u < 1 || s->degree_v < 1 || s->degree_u > UST_BSPLINE_DEG_MAX ||
        s->degree_v > UST_BSPLINE_DEG_MAX || s->count_u <= s->degree_u ||
        s->count_v <= s->degree_v || s->knots_u == NULL || s->knots_v == NULL ||
        s->ctrl == NULL) {
        return ust_diag_set(diag, UST_EINVAL,
                            "surface %lu: degrees %d x %d with %d x %d control points cannot "
                            "be written",
                            (unsigned long)idx, s->degree_u, s->degree_v, s->count_u,
                            s->count_v);
    }
    nku = (size_t)s->count_u + (size_t)s->degree_u + 1u;
    nkv = (size_t)s->count_v + (size_t)s->degree_v + 1u;
    ncp = (size_t)s->count_u * (size_t)s->count_v;
    for (i = 0; i < nku; i++) {
        if (!finite((double)s->knots_u[i]) || (i > 0 && s->knots_u[i] < s->knots_u[i - 1])) {
            return ust_diag_set(diag, UST_EINVAL, "surface %lu: u knot %lu is not finite or "
                                                  "decreases",
                                (unsigned long)idx, (unsigned long)i);
        }
    }
    for (i = 0; i < nkv; i++) {
        if (!finite((double)s->knots_v[i]) || (i > 0 && s->knots_v[i] < s->knots_v[i - 1])) {
            return ust_diag_set(diag, UST_EINVAL, "surface %lu: v knot %lu is not finite or "
                                                  "decreases",
                                (unsigned long)idx, (unsigned long)i);
        }
    }
    for (i = 0; i < ncp; i++) {
        double x = (double)s->ctrl[i].x, y = (double)s->ctrl[i].y, z = (double)s->ctrl[i].z;
        if (s->weights != NULL && !(s->weights[i] > 0 && finite((double)s->weights[i]))) {
            return ust_diag_set(diag, UST_EINVAL, "surface %lu: weight %lu is not positive",
                                (unsigned long)idx, (unsigned long)i);
        }
        if (!finite(x) || !finite(y) || !finite(z)) {
            return ust_diag_set(diag, UST_EINVAL,
                                "surface %lu: control point %lu is not finite",
                                (unsigned long)idx, (unsigned long)i);
        }
        x = x < 0 ? -x : x;
        y = y < 0 ? -y : y;
        z = z < 0 ? -z : z;
        *maxc = x > *maxc ? x : *maxc;
        *maxc = y > *maxc ? y : *maxc;
        *maxc = z > *maxc ? z : *maxc;
    }
    if (!finite((double)s->u0) || !finite((double)s->u1) || !finite((double)s->v0) ||
        !finite((double)s->v1) || !(s->u0 < s->u1) || !(s->v0 < s->v1)) {
        return ust_diag_set(diag, UST_EINVAL, "surface %lu: the parameter range is not a "
                                              "finite non-empty rectangle",
                            (unsigned long)idx);
    }
    return UST_OK;
}

static void surface_entity(const void *src, size_t k, went *e)
{
    const ust_nurbs_surface *s = (const ust_nurbs_surface *)src;
    memset(e, 0, sizeof *e);
    e->type = 128;
    e->s = &s[k];
    e->label = "SURFACE";
    e->subscript = (long)k + 1;
    e->color = 0;
}

ust_status ust_iges_write_surfaces(const ust_nurbs_surface *s, size_t n,
                                   const ust_iges_write_info *info, ust_write_fn w, void *ctx,
                                   ust_arena *scratch, ust_diag *diag)
{
    wfile f;
    size_t i;
    ust_status st;
    (void)scratch;
    ust_diag_clear(diag);
    if (s == NULL || n == 0 || w == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "no surface to write");
    }
    if (n > (SEQ_MAX - 1u) / 2u) {
        return ust_diag_set(diag, UST_ELIMIT, "%lu surfaces exceed the D section",
                            (unsigned long)n);
    }
    memset(&f, 0, sizeof f);
    for (i = 0; i < n; i++) {
        st = check_surface(&s[i], i, &f.max_coord, diag);
        if (st != UST_OK) {
            return st;
        }
    }
    f.info = info;
    f.start_default = "unstamp " UST_VERSION_STRING
                      ": rational B-spline surfaces (entity 128), millimetres";
    f.count = n;
    f.entity = surface_entity;
    f.src = s;
    return write_file(&f, w, ctx, diag);
}

ust_status ust_iges_write_surface(const ust_nurbs_surface *s, const ust_iges_write_info *info,
                                  ust_write_fn w, void *ctx, ust_arena *scratch, ust_diag *diag)
{
    return ust_iges_write_surfaces(s, 1, info, w, ctx, scratch, diag);
}

/* ---- Blanks ---------------------------------------------------------------------------- */

typedef struct blank_src {
    const ust_vec2 *outline;
    size_t outline_count;
    const ust_vec2 *grid;
    uint32_t m, n;
    uint32_t rows, cols; /* lines drawn (ust_grid_lines_drawn) */
} blank_src;

static void blank_entity(const void *src, size_t k, went *e)
{
    const blank_src *b = (const blank_src *)src;
    memset(e, 0, sizeof *e);
    e->type = 126;
    if (k == 0) {
        e->pts = b->outline;
        e->first = 0;
        e->stride = 1;
        e->npts = b->outline_count;
        e->closed = true;
        e->label = "OUTLINE";
        e->subscript = 0;
        e->color = 2; /* red */
    } else if (k <= b->rows) {
        uint32_t i = ust_grid_drawn_line((uint32_t)(k - 1u), b->m);
        e->pts = b->grid;
        e->first = (size_t)i * b->n;
        e->stride = 1;
        e->npts = b->n;
        e->label = "ROW";
        e->subscript = (long)i;
        e->color = 4; /* blue */
    } else {
        uint32_t j = ust_grid_drawn_line((uint32_t)(k - 1u - b->rows), b->n);
        e->pts = b->grid;
        e->first = (size_t)j;
        e->stride = b->n;
        e->npts = b->m;
        e->label = "COLUMN";
        e->subscript = (long)j;
        e->color = 4;
    }
}

static bool point_ok(const ust_vec2 *p, double *maxc)
{
    double x = (double)p->x, y = (double)p->y;
    if (!finite(x) || !finite(y)) {
        return false;
    }
    x = x < 0 ? -x : x;
    y = y < 0 ? -y : y;
    *maxc = x > *maxc ? x : *maxc;
    *maxc = y > *maxc ? y : *maxc;
    return true;
}

ust_status ust_iges_write_blank(const ust_vec2 *outline, size_t outline_count,
                                const ust_vec2 *grid, uint32_t m, uint32_t n, ust_write_fn w,
                                void *ctx, ust_arena *scratch, ust_diag *diag)
{
    blank_src b;
    wfile f;
    size_t i;
    (void)scratch;
    ust_diag_clear(diag);
    if (outline == NULL || w == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "no outline to write");
    }
    if (outline_count >= 2 && outline[outline_count - 1].x == outline[0].x &&
        outline[outline_count - 1].y == outline[0].y) {
        outline_count--; /* the closing point is written by the curve itself */
    }
    if (outline_count < 3) {
        return ust_diag_set(diag, UST_EINVAL,
                            "a blank outline needs at least 3 distinct points, got %lu",
                            (unsigned long)outline_count);
    }
    if (grid != NULL && (m < 2 || n < 2)) {
        return ust_diag_set(diag, UST_EINVAL, "a grid of %u x %u points has no lines",
                            (unsigned)m, (unsigned)n);
    }
    if (outline_count > 50000000u ||
        (grid != NULL && ((size_t)m + (size_t)n > (SEQ_MAX - 3u) / 2u ||
                          (size_t)m * (size_t)n > 50000000u))) {
        return ust_diag_set(diag, UST_ELIMIT, "the blank is too large for one IGES file");
    }
    memset(&f, 0, sizeof f);
    for (i = 0; i < outline_count; i++) {
        if (!point_ok(&outline[i], &f.max_coord)) {
            return ust_diag_set(diag, UST_EINVAL, "outline point %lu is not finite",
                                (unsigned long)i);
        }
    }
    if (grid != NULL) {
        for (i = 0; i < (size_t)m * n; i++) {
            if (!point_ok(&grid[i], &f.max_coord)) {
                return ust_diag_set(diag, UST_EINVAL, "grid point %lu is not finite",
                                    (unsigned long)i);
            }
        }
    }
    b.outline = outline;
    b.outline_count = outline_count;
    b.grid = grid;
    b.m = grid != NULL ? m : 0;
    b.n = grid != NULL ? n : 0;
    b.rows = ust_grid_lines_drawn(b.m);
    b.cols = ust_grid_lines_drawn(b.n);
    f.start_default = grid != NULL
                          ? "unstamp " UST_VERSION_STRING ": developed blank: outline "
                            "(entity 126, closed) and mapped grid rows and columns, z = 0, mm"
                          : "unstamp " UST_VERSION_STRING ": developed blank outline "
                            "(entity 126, closed, degree 1), z = 0, millimetres";
    f.count = 1u + (size_t)b.rows + b.cols;
    f.entity = blank_entity;
    f.src = &b;
    return write_file(&f, w, ctx, diag);
}

/* ---- Loops of a developed mesh ----------------------------------------------------------- */

typedef struct loops_src {
    const ust_vec2 *pos;
    const uint32_t *start, *vertex;
    const unsigned char *hole;
} loops_src;

static void loop_entity(const void *src, size_t k, went *e)
{
    const loops_src *b = (const loops_src *)src;
    bool hole = b->hole != NULL && b->hole[k] != 0;
    memset(e, 0, sizeof *e);
    e->type = 126;
    e->pts = b->pos;
    e->idx = b->vertex;
    e->first = b->start[k];
    e->npts = (size_t)(b->start[k + 1] - b->start[k]);
    e->closed = true;
    e->label = hole ? "HOLE" : "OUTLINE";
    e->subscript = (long)k;
    e->color = hole ? 3 : 2; /* green, red */
}

ust_status usti_iges_write_loops(const ust_vec2 *pos, size_t pos_count,
                                 const uint32_t *loop_start, const uint32_t *loop_vertex,
                                 const unsigned char *hole, uint32_t loop_count,
                                 ust_write_fn w, void *ctx, ust_diag *diag)
{
    loops_src b;
    wfile f;
    uint32_t k, i;
    ust_diag_clear(diag);
    if (pos == NULL || loop_start == NULL || loop_vertex == NULL || w == NULL ||
        loop_count == 0) {
        return ust_diag_set(diag, UST_EINVAL, "no loops to write");
    }
    if (loop_count > (SEQ_MAX - 1u) / 2u) {
        return ust_diag_set(diag, UST_ELIMIT, "%u loops are too many for one IGES file",
                            (unsigned)loop_count);
    }
    memset(&f, 0, sizeof f);
    for (k = 0; k < loop_count; k++) {
        if (loop_start[k + 1] < loop_start[k] || loop_start[k + 1] - loop_start[k] < 3) {
            return ust_diag_set(diag, UST_EINVAL, "loop %u has fewer than 3 points",
                                (unsigned)k);
        }
        if (loop_start[k + 1] - loop_start[k] > 50000000u) {
            return ust_diag_set(diag, UST_ELIMIT, "loop %u is too long for one IGES file",
                                (unsigned)k);
        }
        for (i = loop_start[k]; i < loop_start[k + 1]; i++) {
            if (loop_vertex[i] >= pos_count || !point_ok(&pos[loop_vertex[i]], &f.max_coord)) {
                return ust_diag_set(diag, UST_EINVAL,
                                    "point %u of loop %u is out of range or not finite",
                                    (unsigned)(i - loop_start[k]), (unsigned)k);
            }
        }
    }
    b.pos = pos;
    b.start = loop_start;
    b.vertex = loop_vertex;
    b.hole = hole;
    f.start_default = "unstamp " UST_VERSION_STRING ": developed blank: outlines and holes "
                      "(entity 126, closed, degree 1), z = 0, millimetres";
    f.count = loop_count;
    f.entity = loop_entity;
    f.src = &b;
    return write_file(&f, w, ctx, diag);
}

/* ---- Faces ------------------------------------------------------------------------------ */

/* Per usable face: its 128 (physically dependent), per written loop a closed degree-1 126
 * in parameter space and its 142, then the 144. A natural outer loop is not written
 * (144 N1 = 0). The 144's parameters live in the call's context in scratch. */
static size_t face_written_loops(const ust_face *f)
{
    return f->loop_count - (f->outer_natural ? 1u : 0u);
}

static size_t face_entities(const ust_face *f)
{
    return f->status == UST_OK ? 2u + 2u * face_written_loops(f) : 0u;
}

/* The most loops of a face that is written (its 144 has 4 + holes parameters). */
#define FACE_HOLES_MAX 4096

typedef struct faces_ctx {
    const ust_face *f;
    size_t n;
    long p144[4 + FACE_HOLES_MAX];
    long p142[5];
} faces_ctx;

static void face_entity(const void *src, size_t k, went *e)
{
    faces_ctx *c = (faces_ctx *)(uintptr_t)src;
    size_t i, base = 0, de0;
    memset(e, 0, sizeof *e);
    for (i = 0; i < c->n; i++) {
        size_t m = face_entities(&c->f[i]);
        if (k < base + m) {
            break;
        }
        base += m;
    }
    {
        const ust_face *f = &c->f[i];
        size_t r = k - base, nl = face_written_loops(f), l0 = f->outer_natural ? 1u : 0u;
        de0 = 2u * base + 1u; /* DE of the face's 128 */
        e->subscript = (long)f->id;
        e->label = "FACE";
        if (r == 0) {
            e->type = 128;
            e->s = &f->surface;
            e->status = "00010000";
        } else if (r <= 2u * nl) {
            size_t l = (r - 1u) / 2u + l0;
            if ((r - 1u) % 2u == 0) {
                e->type = 126;
                e->pts = f->loops[l].uv;
                e->first = 0;
                e->stride = 1;
                e->npts = f->loops[l].count;
                e->closed = true;
                e->status = "00010500";
            } else {
                e->type = 142;
                c->p142[0] = 0;                      /* CRTN */
                c->p142[1] = (long)de0;              /* SPTR */
                c->p142[2] = (long)(2u * (k - 1u) + 1u); /* BPTR: the 126 before */
                c->p142[3] = 0;                      /* CPTR */
                c->p142[4] = 1;                      /* PREF: parameter space */
                e->ints = c->p142;
                e->nints = 5;
                e->status = "00010000";
            }
        } else {
            size_t j, h = 0;
            e->type = 144;
            c->p144[0] = (long)de0;
            c->p144[1] = f->outer_natural ? 0 : 1;
            c->p144[2] = (long)(f->loop_count - 1u);
            c->p144[3] = f->outer_natural ? 0 : (long)(de0 + 4u);
            for (j = 1; j < f->loop_count; j++) {
                /* the 142 of written loop w is entity base + 2 + 2 w */
                size_t w = j - l0;
                c->p144[4 + h++] = (long)(2u * (base + 2u + 2u * w) + 1u);
            }
            e->ints = c->p144;
            e->nints = 4u + h;
            e->status = "00000000";
        }
    }
}

ust_status ust_iges_write_faces(const ust_face *faces, size_t n,
                                const ust_iges_write_info *info, ust_write_fn w, void *ctx,
                                ust_arena *scratch, ust_diag *diag)
{
    wfile f;
    faces_ctx *c;
    size_t i, count = 0, l, p;
    ust_arena_mark m = ust_arena_save(scratch);
    ust_status st;
    ust_diag_clear(diag);
    if (faces == NULL || w == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "no face to write");
    }
    memset(&f, 0, sizeof f);
    for (i = 0; i < n; i++) {
        const ust_face *fc = &faces[i];
        if (fc->status != UST_OK) {
            continue;
        }
        if (fc->loop_count == 0 || fc->loops == NULL || fc->loop_count > FACE_HOLES_MAX) {
            return ust_diag_set(diag, fc->loop_count > FACE_HOLES_MAX ? UST_ELIMIT : UST_EINVAL,
                                "face %u: %u loops cannot be written", (unsigned)fc->id,
                                (unsigned)fc->loop_count);
        }
        st = check_surface(&fc->surface, i, &f.max_coord, diag);
        if (st != UST_OK) {
            return st;
        }
        for (l = 0; l < fc->loop_count; l++) {
            double dummy = 0;
            if (fc->loops[l].count < 3 || fc->loops[l].count > 50000000u) {
                return ust_diag_set(diag, UST_EINVAL, "face %u: loop %u has %u points",
                                    (unsigned)fc->id, (unsigned)l,
                                    (unsigned)fc->loops[l].count);
            }
            for (p = 0; p < fc->loops[l].count; p++) {
                if (!point_ok(&fc->loops[l].uv[p], &dummy)) {
                    return ust_diag_set(diag, UST_EINVAL,
                                        "face %u: loop %u point %lu is not finite",
                                        (unsigned)fc->id, (unsigned)l, (unsigned long)p);
                }
            }
        }
        count += face_entities(fc);
    }
    if (count == 0) {
        return ust_diag_set(diag, UST_EINVAL, "no usable face to write");
    }
    if (count > (SEQ_MAX - 1u) / 2u) {
        return ust_diag_set(diag, UST_ELIMIT, "%lu entities exceed the D section",
                            (unsigned long)count);
    }
    c = UST_NEW(scratch, faces_ctx, 1);
    if (c == NULL) {
        return ust_arena_oom(scratch, diag, "iges");
    }
    c->f = faces;
    c->n = n;
    f.info = info;
    f.start_default = "unstamp " UST_VERSION_STRING
                      ": faces as trimmed surfaces (144 on 128, 142 loops over 126 in (u,v))";
    f.count = count;
    f.entity = face_entity;
    f.src = c;
    st = write_file(&f, w, ctx, diag);
    ust_arena_restore(scratch, m);
    return st;
}
