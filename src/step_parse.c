/* STEP (ISO 10303-21) clear text encoding: lexer, parser, reference resolution.
 * SPDX-License-Identifier: MIT
 *
 * Reference: ISO 10303-21:2016 (edition 3), sections 5 (tokens), 6 (string encoding),
 * 8 (header), 9 (data). Line ends carry no meaning (a record may be broken anywhere),
 * so the character reader skips them everywhere, counting lines for messages. The same
 * parser runs twice: counting (nothing stored), then filling arrays of the counted
 * sizes. Lists are parsed with an explicit stack (no recursion on hostile input).
 */
#include "step_internal.h"

/* ---- Names ----------------------------------------------------------------------- */

static const char *const code_names[USTI_STEP_CODE_COUNT] = {
    "",
#define USTI_STEP_STR_(n) #n,
    USTI_STEP_NAMES(USTI_STEP_STR_)
#undef USTI_STEP_STR_
};

static int name_cmp(const char *s, size_t n, const char *name)
{
    size_t i;
    for (i = 0; i < n && name[i] != '\0'; i++) {
        if ((unsigned char)s[i] != (unsigned char)name[i]) {
            return (unsigned char)s[i] < (unsigned char)name[i] ? -1 : 1;
        }
    }
    if (i < n) {
        return 1;
    }
    return name[i] == '\0' ? 0 : -1;
}

uint16_t usti_step_code(const char *s, size_t n)
{
    unsigned lo = 1, hi = USTI_STEP_CODE_COUNT - 1;
    while (lo <= hi) {
        unsigned mid = (lo + hi) / 2;
        int c = name_cmp(s, n, code_names[mid]);
        if (c == 0) {
            return (uint16_t)mid;
        }
        if (c < 0) {
            hi = mid - 1;
        } else {
            lo = mid + 1;
        }
    }
    return 0;
}

const char *usti_step_code_name(unsigned c)
{
    return c < USTI_STEP_CODE_COUNT ? code_names[c] : "";
}

unsigned usti_utf8_put(uint32_t cp, unsigned char *b)
{
    if (cp < 0x80u) {
        b[0] = (unsigned char)cp;
        return 1;
    }
    if (cp < 0x800u) {
        b[0] = (unsigned char)(0xC0u | (cp >> 6));
        b[1] = (unsigned char)(0x80u | (cp & 0x3Fu));
        return 2;
    }
    if (cp < 0x10000u) {
        b[0] = (unsigned char)(0xE0u | (cp >> 12));
        b[1] = (unsigned char)(0x80u | ((cp >> 6) & 0x3Fu));
        b[2] = (unsigned char)(0x80u | (cp & 0x3Fu));
        return 3;
    }
    b[0] = (unsigned char)(0xF0u | (cp >> 18));
    b[1] = (unsigned char)(0x80u | ((cp >> 12) & 0x3Fu));
    b[2] = (unsigned char)(0x80u | ((cp >> 6) & 0x3Fu));
    b[3] = (unsigned char)(0x80u | (cp & 0x3Fu));
    return 4;
}

/* ---- Parser state ---------------------------------------------------------------- */

#define HDR_MAX 16

typedef struct hdr_ent {
    uint16_t code;
    uint32_t value; /* its parameter LIST */
} hdr_ent;

typedef struct sp {
    const char *t;
    size_t len, pos;
    uint32_t line;
    size_t line_start;
    bool fill;
    ust_step_value *vals;
    uint32_t nval;
    ust_step_instance *inst;
    uint32_t ninst;
    char *str;
    uint32_t nstr;
    uint32_t cur_id; /* instance being read, for messages */
    char section;
    hdr_ent hdr[HDR_MAX];
    uint32_t nhdr;
} sp;

static ust_status fail(sp *p, ust_diag *d, ust_status code, const char *fmt, const char *a)
{
    if (d != NULL) {
        ust_diag_set(d, code, fmt, a);
        d->line = p->line;
        d->col = (uint32_t)(p->pos - p->line_start) + 1u;
        d->section = p->section;
        d->seq = 0;
        d->entity = p->cur_id;
        d->entity_type = 0;
        d->stage = "step";
    }
    return code;
}

/* The next character that is not a line end (line ends are counted), -1 at the end. */
static int peekc(sp *p)
{
    while (p->pos < p->len) {
        char c = p->t[p->pos];
        if (c == '\n') {
            p->pos++;
            p->line++;
            p->line_start = p->pos;
        } else if (c == '\r') {
            p->pos++;
            if (p->pos >= p->len || p->t[p->pos] != '\n') {
                p->line++;
                p->line_start = p->pos;
            }
        } else {
            return (unsigned char)c;
        }
    }
    return -1;
}

static int getc_(sp *p)
{
    int c = peekc(p);
    if (c >= 0) {
        p->pos++;
    }
    return c;
}

/* Skips blanks, line ends and comments. */
static ust_status skip_ws(sp *p, ust_diag *d)
{
    for (;;) {
        int c = peekc(p);
        if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
            p->pos++;
            continue;
        }
        if (c == '/' && p->pos + 1 < p->len && p->t[p->pos + 1] == '*') {
            uint32_t line0 = p->line;
            p->pos += 2;
            for (;;) {
                c = getc_(p);
                if (c < 0) {
                    char buf[16];
                    unsigned k = 0, v = line0;
                    char tmp[12];
                    do {
                        tmp[k++] = (char)('0' + v % 10u);
                        v /= 10u;
                    } while (v > 0 && k < sizeof tmp);
                    for (v = 0; v < k; v++) {
                        buf[v] = tmp[k - 1 - v];
                    }
                    buf[k] = '\0';
                    return fail(p, d, UST_EPARSE,
                                "comment opened on line %s is not closed: the file is "
                                "truncated", buf);
                }
                if (c == '*' && peekc(p) == '/') {
                    p->pos++;
                    break;
                }
            }
            continue;
        }
        return UST_OK;
    }
}

static bool is_name_start(int c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == '!';
}

static bool is_name_char(int c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == '-' ||
           (c >= '0' && c <= '9');
}

/* Reads a keyword into buf (upper case, NUL-terminated); its start and span in the
 * text (line ends included) go to *off and *span. */
static ust_status read_name(sp *p, char *buf, uint32_t *off, uint32_t *span, size_t *n,
                            ust_diag *d)
{
    size_t k = 0;
    int c = peekc(p);
    if (!is_name_start(c)) {
        return fail(p, d, UST_EPARSE, "a keyword (entity name) was expected%s", "");
    }
    *off = (uint32_t)p->pos;
    do {
        if (k >= UST_STEP_NAME_MAX) {
            return fail(p, d, UST_ELIMIT, "keyword longer than %s characters",
                        "UST_STEP_NAME_MAX");
        }
        buf[k++] = (char)(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
        p->pos++;
        c = peekc(p);
    } while (is_name_char(c));
    buf[k] = '\0';
    *span = (uint32_t)(p->pos - *off);
    *n = k;
    return UST_OK;
}

/* Expects character `want` after blanks. */
static ust_status expect(sp *p, int want, const char *what, ust_diag *d)
{
    size_t pos = p->pos, ls = p->line_start;
    uint32_t line = p->line;
    ust_status st = skip_ws(p, d);
    int c;
    if (st != UST_OK) {
        return st;
    }
    c = peekc(p);
    if (c != want) {
        if (c >= 0 && line != p->line) { /* report the end of what came before */
            p->pos = pos;
            p->line_start = ls;
            p->line = line;
        }
        if (c < 0) {
            return fail(p, d, UST_EPARSE, "the file ends where %s was expected: it is "
                                          "truncated", what);
        }
        return fail(p, d, UST_EPARSE, "%s expected", what);
    }
    p->pos++;
    return UST_OK;
}

static ust_step_value *new_val(sp *p, uint8_t kind)
{
    ust_step_value *v = NULL;
    if (p->fill) {
        v = &p->vals[p->nval];
        memset(v, 0, sizeof *v);
        v->kind = kind;
    }
    p->nval++;
    return v;
}

static void put_byte(sp *p, unsigned char c)
{
    if (p->fill) {
        p->str[p->nstr] = (char)c;
    }
    p->nstr++;
}

static int hexval(int c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

static void put_cp(sp *p, uint32_t cp)
{
    unsigned char b[4];
    unsigned k, n = usti_utf8_put(cp, b);
    for (k = 0; k < n; k++) {
        put_byte(p, b[k]);
    }
}

/* Reads the hex groups of \X2\ (4 digits) or \X4\ (8 digits) up to \X0\. */
static ust_status read_ext(sp *p, int digits, ust_diag *d)
{
    for (;;) {
        int c = peekc(p), k;
        uint32_t cp = 0;
        if (c == '\\') {
            p->pos++;
            if (getc_(p) != 'X' || getc_(p) != '0' || getc_(p) != '\\') {
                return fail(p, d, UST_EPARSE,
                            "\\X%s\\ escape not ended by \\X0\\ (or its hex digits are "
                            "not a multiple of the group size)",
                            digits == 4 ? "2" : "4");
            }
            return UST_OK;
        }
        for (k = 0; k < digits; k++) {
            int h = hexval(getc_(p));
            if (h < 0) {
                return fail(p, d, UST_EPARSE,
                            "\\X%s\\ escape: hex digits expected, up to \\X0\\",
                            digits == 4 ? "2" : "4");
            }
            cp = cp * 16u + (uint32_t)h;
        }
        if (cp > 0x10FFFFu || (cp >= 0xD800u && cp <= 0xDFFFu)) {
            return fail(p, d, UST_EPARSE, "\\X%s\\ escape: not a Unicode scalar value",
                        digits == 4 ? "2" : "4");
        }
        put_cp(p, cp);
    }
}

/* A string: at the opening quote. Decoded bytes are appended to the pool. */
static ust_status read_string(sp *p, uint32_t *off, uint32_t *n, ust_diag *d)
{
    uint32_t line0 = p->line, start;
    ust_status st;
    p->pos++;
    start = p->nstr;
    *off = start;
    for (;;) {
        int c = getc_(p);
        if (c < 0) {
            p->line = line0;
            return fail(p, d, UST_EPARSE, "string not closed (no ending quote): the file "
                                          "is truncated or the quote is missing%s", "");
        }
        if (c == '\'') {
            if (peekc(p) == '\'') {
                p->pos++;
                put_byte(p, '\'');
                continue;
            }
            break;
        }
        if (c == '\\') {
            int e = getc_(p);
            if (e == '\\') {
                put_byte(p, '\\');
            } else if (e == 'X') {
                int f = getc_(p);
                if (f == '\\') {
                    int h1 = hexval(getc_(p)), h2 = hexval(getc_(p));
                    if (h1 < 0 || h2 < 0) {
                        return fail(p, d, UST_EPARSE,
                                    "\\X\\ escape needs two hex digits%s", "");
                    }
                    put_cp(p, (uint32_t)(h1 * 16 + h2));
                } else if ((f == '2' || f == '4') && getc_(p) == '\\') {
                    st = read_ext(p, f == '2' ? 4 : 8, d);
                    if (st != UST_OK) {
                        return st;
                    }
                } else {
                    return fail(p, d, UST_EPARSE,
                                "unknown \\X escape (\\X\\hh, \\X2\\ or \\X4\\)%s", "");
                }
            } else if (e == 'S') {
                int c2;
                if (getc_(p) != '\\' || (c2 = getc_(p)) < 0x20 || c2 > 0x7E) {
                    return fail(p, d, UST_EPARSE,
                                "\\S\\ escape needs one printable character%s", "");
                }
                if (c2 == '\'') {
                    if (peekc(p) != '\'') {
                        return fail(p, d, UST_EPARSE,
                                    "\\S\\ escape of a quote must double it%s", "");
                    }
                    p->pos++;
                }
                put_cp(p, (uint32_t)c2 + 0x80u);
            } else if (e == 'P') {
                int c2 = getc_(p);
                if (c2 < 'A' || c2 > 'I' || getc_(p) != '\\') {
                    return fail(p, d, UST_EPARSE, "\\P\\ escape needs a letter A-I%s", "");
                }
            } else if (e == 'N') {
                if (getc_(p) != '\\') {
                    return fail(p, d, UST_EPARSE, "\\N\\ escape not closed%s", "");
                }
                put_byte(p, '\n');
            } else {
                return fail(p, d, UST_EPARSE,
                            "unknown escape in a string (\\\\, \\X\\, \\X2\\, \\X4\\, "
                            "\\S\\, \\P?\\ or \\N\\)%s", "");
            }
            continue;
        }
        put_byte(p, (unsigned char)c);
    }
    *n = p->nstr - start;
    put_byte(p, '\0');
    return UST_OK;
}

static ust_status read_number(sp *p, double *r, bool *is_int, ust_diag *d)
{
    char buf[UST_IGES_NUMBER_MAX + 1];
    size_t k = 0;
    int c = peekc(p);
    ust_status st;
    while ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'E' ||
           c == 'e') {
        if (k >= UST_IGES_NUMBER_MAX) {
            return fail(p, d, UST_EPARSE, "number longer than %s characters",
                        "UST_IGES_NUMBER_MAX");
        }
        buf[k++] = (char)c;
        p->pos++;
        c = peekc(p);
    }
    buf[k] = '\0';
    st = ust_read_real(buf, k, r, is_int);
    if (st == UST_ERANGE) {
        return fail(p, d, UST_ERANGE, "number '%s' is beyond the double range", buf);
    }
    if (st != UST_OK) {
        return fail(p, d, UST_EPARSE, "malformed number '%s'", buf);
    }
    return UST_OK;
}

static ust_status read_id(sp *p, uint32_t *id, ust_diag *d)
{
    uint64_t v = 0;
    int c = peekc(p);
    bool any = false;
    while (c >= '0' && c <= '9') {
        v = v * 10u + (uint64_t)(c - '0');
        if (v > 0xFFFFFFFEu) {
            return fail(p, d, UST_ELIMIT, "instance number beyond %s", "4294967294");
        }
        any = true;
        p->pos++;
        c = peekc(p);
    }
    if (!any || v == 0) {
        return fail(p, d, UST_EPARSE, "instance number (#1, #2, ...) expected after '#'%s",
                    "");
    }
    *id = (uint32_t)v;
    return UST_OK;
}

/* ---- Parameter lists ------------------------------------------------------------ */

typedef struct level {
    uint32_t list;  /* its LIST value */
    uint32_t typed; /* the TYPED value owning it, or UST_STEP_NONE */
    uint32_t count;
} level;

static void close_level(sp *p, const level *lv)
{
    if (p->fill) {
        ust_step_value *v = &p->vals[lv->list];
        v->n = lv->count;
        v->v.u.a = p->nval - lv->list;
        if (lv->typed != UST_STEP_NONE) {
            p->vals[lv->typed].v.u.a = p->nval - lv->typed;
        }
    }
}

/* Parses a parenthesised parameter list; at its '('. With `complex`, the outer list is
 * that of a complex instance: entities NAME(...) separated by blanks, not commas. */
static ust_status parse_list(sp *p, bool complex, ust_diag *d)
{
    level stack[UST_STEP_DEPTH_MAX];
    int top = 0;
    char name[UST_STEP_NAME_MAX + 1];
    ust_status st;
    p->pos++;
    stack[0].list = p->nval;
    stack[0].typed = UST_STEP_NONE;
    stack[0].count = 0;
    (void)new_val(p, UST_STEP_LIST);
    for (;;) {
        int c;
        ust_step_value *v;
        level *lv = &stack[top];
        if ((st = skip_ws(p, d)) != UST_OK) {
            return st;
        }
        c = peekc(p);
        if (c == ')' && lv->count == 0) {
            p->pos++;
            close_level(p, lv);
            if (top == 0) {
                return UST_OK;
            }
            top--;
            goto after_item;
        }
        lv->count++;
        if (lv->count == 0) {
            return fail(p, d, UST_ELIMIT, "list with too many items%s", "");
        }
        switch (c) {
        case '$':
            p->pos++;
            (void)new_val(p, UST_STEP_UNSET);
            break;
        case '*':
            p->pos++;
            (void)new_val(p, UST_STEP_DERIVED);
            break;
        case '#': {
            uint32_t id;
            p->pos++;
            if ((st = read_id(p, &id, d)) != UST_OK) {
                return st;
            }
            v = new_val(p, UST_STEP_REF);
            if (v != NULL) {
                v->v.u.a = UST_STEP_NONE;
                v->v.u.b = id;
            }
            break;
        }
        case '\'': {
            uint32_t off = 0, n = 0;
            if ((st = read_string(p, &off, &n, d)) != UST_OK) {
                return st;
            }
            v = new_val(p, UST_STEP_STRING);
            if (v != NULL) {
                v->v.u.a = off;
                v->n = n;
            }
            break;
        }
        case '"': {
            uint32_t off;
            int h;
            p->pos++;
            off = (uint32_t)p->pos;
            h = peekc(p);
            if (h < '0' || h > '3') {
                return fail(p, d, UST_EPARSE,
                            "binary must start with a digit 0-3 (the unused bits)%s", "");
            }
            while ((h = peekc(p)) >= 0 && hexval(h) >= 0) {
                p->pos++;
            }
            if (h != '"') {
                return fail(p, d, UST_EPARSE, "binary: hex digits and a closing '\"' "
                                              "expected%s", "");
            }
            v = new_val(p, UST_STEP_BINARY);
            if (v != NULL) {
                v->v.u.b = off;
                v->n = (uint32_t)(p->pos - off);
            }
            p->pos++;
            break;
        }
        case '.': {
            uint32_t off, span;
            size_t n;
            p->pos++;
            if ((st = read_name(p, name, &off, &span, &n, d)) != UST_OK) {
                return fail(p, d, UST_EPARSE, "enumeration .NAME. expected after '.'%s",
                            "");
            }
            if (getc_(p) != '.') {
                return fail(p, d, UST_EPARSE, "enumeration .%s not closed by '.'", name);
            }
            v = new_val(p, UST_STEP_ENUM);
            if (v != NULL) {
                v->v.u.b = off;
                v->n = span;
            }
            break;
        }
        case '(':
            if (top + 1 >= UST_STEP_DEPTH_MAX) {
                return fail(p, d, UST_ELIMIT, "lists nested deeper than %s",
                            "UST_STEP_DEPTH_MAX");
            }
            p->pos++;
            top++;
            stack[top].list = p->nval;
            stack[top].typed = UST_STEP_NONE;
            stack[top].count = 0;
            (void)new_val(p, UST_STEP_LIST);
            continue;
        default:
            if ((c >= '0' && c <= '9') || c == '+' || c == '-') {
                double r;
                bool is_int;
                if ((st = read_number(p, &r, &is_int, d)) != UST_OK) {
                    return st;
                }
                v = new_val(p, is_int ? UST_STEP_INT : UST_STEP_REAL);
                if (v != NULL) {
                    v->v.r = r;
                }
                break;
            }
            if (is_name_start(c)) {
                uint32_t off, span, tv;
                size_t n;
                if ((st = read_name(p, name, &off, &span, &n, d)) != UST_OK) {
                    return st;
                }
                if ((st = expect(p, '(', "'(' after a type name", d)) != UST_OK) {
                    return st;
                }
                if (top + 1 >= UST_STEP_DEPTH_MAX) {
                    return fail(p, d, UST_ELIMIT, "lists nested deeper than %s",
                                "UST_STEP_DEPTH_MAX");
                }
                tv = p->nval;
                v = new_val(p, UST_STEP_TYPED);
                if (v != NULL) {
                    v->code = usti_step_code(name, n);
                    v->v.u.b = off;
                    v->n = span;
                }
                top++;
                stack[top].list = p->nval;
                stack[top].typed = tv;
                stack[top].count = 0;
                (void)new_val(p, UST_STEP_LIST);
                continue;
            }
            if (c < 0) {
                return fail(p, d, UST_EPARSE, "the file ends inside a parameter list: it is "
                                              "truncated%s", "");
            }
            return fail(p, d, UST_EPARSE,
                        "a parameter was expected ($, *, #n, a number, 'string', .ENUM., "
                        "\"binary\", (list) or TYPE(...))%s", "");
        }
    after_item:
        if ((st = skip_ws(p, d)) != UST_OK) {
            return st;
        }
        lv = &stack[top];
        if (complex && top == 0) {
            c = peekc(p);
            if (c == ')') {
                p->pos++;
                close_level(p, lv);
                return UST_OK;
            }
            if (is_name_start(c)) {
                continue;
            }
            return fail(p, d, UST_EPARSE, "complex instance: every item must be an entity "
                                          "NAME(...), then ')'%s", "");
        }
        c = getc_(p);
        if (c == ',') {
            if ((st = skip_ws(p, d)) != UST_OK) {
                return st;
            }
            if (peekc(p) == ')') {
                return fail(p, d, UST_EPARSE, "a parameter was expected after ','%s", "");
            }
            continue;
        }
        if (c == ')') {
            close_level(p, lv);
            if (top == 0) {
                return UST_OK;
            }
            top--;
            goto after_item;
        }
        if (c < 0) {
            return fail(p, d, UST_EPARSE, "the file ends inside a parameter list: it is "
                                          "truncated%s", "");
        }
        p->pos--;
        if (stack[0].typed == UST_STEP_NONE && top == 0 && c == ';') {
            return fail(p, d, UST_EPARSE, "';' inside the parameter list: a ')' is "
                                          "missing%s", "");
        }
        return fail(p, d, UST_EPARSE, "',' or ')' expected after a parameter%s", "");
    }
}

/* ---- Sections ---------------------------------------------------------------------- */

static ust_status keyword_is(sp *p, const char *want, ust_diag *d, bool *is)
{
    size_t save = p->pos, save_ls = p->line_start;
    uint32_t save_line = p->line, off, span;
    char name[UST_STEP_NAME_MAX + 1];
    size_t n;
    ust_status st = skip_ws(p, d);
    if (st != UST_OK) {
        return st;
    }
    *is = false;
    if (!is_name_start(peekc(p))) {
        return UST_OK;
    }
    save = p->pos;
    save_ls = p->line_start;
    save_line = p->line;
    if ((st = read_name(p, name, &off, &span, &n, d)) != UST_OK) {
        return st;
    }
    if (name_cmp(name, n, want) == 0) {
        *is = true;
        return UST_OK;
    }
    p->pos = save;
    p->line_start = save_ls;
    p->line = save_line;
    return UST_OK;
}

static ust_status parse_header(sp *p, ust_diag *d)
{
    char name[UST_STEP_NAME_MAX + 1];
    ust_status st;
    bool is;
    p->section = 'H';
    for (;;) {
        uint32_t off, span, first;
        size_t n;
        if ((st = keyword_is(p, "ENDSEC", d, &is)) != UST_OK) {
            return st;
        }
        if (is) {
            return expect(p, ';', "';' after ENDSEC", d);
        }
        if (peekc(p) < 0) {
            return fail(p, d, UST_EPARSE, "the file ends in the HEADER section (no "
                                          "ENDSEC;): it is truncated%s", "");
        }
        if ((st = read_name(p, name, &off, &span, &n, d)) != UST_OK) {
            return fail(p, d, UST_EPARSE,
                        "a header entity (FILE_DESCRIPTION, FILE_NAME, FILE_SCHEMA) or "
                        "ENDSEC; expected%s", "");
        }
        if ((st = expect(p, '(', "'(' after a header entity name", d)) != UST_OK) {
            return st;
        }
        p->pos--;
        first = p->nval;
        if ((st = parse_list(p, false, d)) != UST_OK) {
            return st;
        }
        if ((st = expect(p, ';', "';' after a header entity", d)) != UST_OK) {
            return st;
        }
        if (p->nhdr < HDR_MAX) {
            p->hdr[p->nhdr].code = usti_step_code(name, n);
            p->hdr[p->nhdr].value = first;
            p->nhdr++;
        }
    }
}

static ust_status parse_instance(sp *p, ust_diag *d)
{
    char name[UST_STEP_NAME_MAX + 1];
    uint32_t id, off = 0, span = 0, first;
    size_t n = 0;
    bool complex = false;
    int c;
    ust_status st;
    uint32_t line = p->line;
    p->pos++; /* '#' */
    p->cur_id = 0;
    if ((st = read_id(p, &id, d)) != UST_OK) {
        return st;
    }
    p->cur_id = id;
    if ((st = expect(p, '=', "'=' after the instance number", d)) != UST_OK) {
        return st;
    }
    if ((st = skip_ws(p, d)) != UST_OK) {
        return st;
    }
    c = peekc(p);
    first = p->nval;
    if (c == '(') {
        uint32_t k, i;
        complex = true;
        if ((st = parse_list(p, true, d)) != UST_OK) {
            return st;
        }
        if (p->fill) {
            const ust_step_value *lv = &p->vals[first];
            if (lv->n == 0) {
                return fail(p, d, UST_EPARSE, "complex instance with no partial entity%s",
                            "");
            }
            for (i = 0, k = first + 1; i < lv->n; i++, k += p->vals[k].v.u.a) {
                const ust_step_value *pv = &p->vals[k];
                if (pv->kind != UST_STEP_TYPED) {
                    return fail(p, d, UST_EPARSE,
                                "complex instance: every item must be an entity "
                                "NAME(...)%s", "");
                }
                if (i == 0) {
                    off = pv->v.u.b;
                    span = pv->n;
                    n = 0;
                }
            }
        }
    } else {
        if ((st = read_name(p, name, &off, &span, &n, d)) != UST_OK) {
            return fail(p, d, UST_EPARSE, "entity name or '(' expected after '='%s", "");
        }
        if ((st = expect(p, '(', "'(' after the entity name", d)) != UST_OK) {
            return st;
        }
        p->pos--;
        if ((st = parse_list(p, false, d)) != UST_OK) {
            return st;
        }
    }
    if ((st = expect(p, ';', "';' at the end of the instance", d)) != UST_OK) {
        return st;
    }
    if (p->fill) {
        ust_step_instance *in = &p->inst[p->ninst];
        in->id = id;
        in->line = line;
        in->value = first;
        in->name_off = off;
        in->name_len = (uint16_t)(span > 0xFFFFu ? 0xFFFFu : span);
        in->complex = complex;
        if (complex) {
            in->code = p->vals[first + 1].code;
        } else {
            in->code = usti_step_code(name, n);
        }
    }
    if (p->ninst == UINT32_MAX - 1) {
        return fail(p, d, UST_ELIMIT, "too many instances%s", "");
    }
    p->ninst++;
    return UST_OK;
}

static ust_status parse_data(sp *p, ust_diag *d)
{
    ust_status st;
    bool is;
    int c;
    p->section = 'D';
    if ((st = skip_ws(p, d)) != UST_OK) {
        return st;
    }
    if (peekc(p) == '(') { /* edition 3: DATA('name', ('schema')); */
        if ((st = parse_list(p, false, d)) != UST_OK) {
            return st;
        }
    }
    if ((st = expect(p, ';', "';' after DATA", d)) != UST_OK) {
        return st;
    }
    for (;;) {
        p->cur_id = 0;
        if ((st = skip_ws(p, d)) != UST_OK) {
            return st;
        }
        c = peekc(p);
        if (c == '#') {
            if ((st = parse_instance(p, d)) != UST_OK) {
                return st;
            }
            continue;
        }
        p->cur_id = 0;
        if ((st = keyword_is(p, "ENDSEC", d, &is)) != UST_OK) {
            return st;
        }
        if (is) {
            return expect(p, ';', "';' after ENDSEC", d);
        }
        if (c < 0) {
            return fail(p, d, UST_EPARSE, "the file ends in the DATA section (no "
                                          "ENDSEC;): it is truncated%s", "");
        }
        return fail(p, d, UST_EPARSE, "an instance #n = ...; or ENDSEC; expected%s", "");
    }
}

/* Skips a UTF-8 byte order mark at the start of the text. */
static void skip_bom(sp *p)
{
    if (p->len >= 3 && (unsigned char)p->t[0] == 0xEF && (unsigned char)p->t[1] == 0xBB &&
        (unsigned char)p->t[2] == 0xBF) {
        p->pos = 3;
        p->line_start = 3;
    }
}

static ust_status parse_all(sp *p, ust_diag *d)
{
    ust_status st;
    bool is;
    int ndata = 0;
    p->section = 0;
    skip_bom(p);
    if ((st = keyword_is(p, "ISO-10303-21", d, &is)) != UST_OK) {
        return st;
    }
    if (!is) {
        return fail(p, d, UST_EPARSE, "not a STEP file: it must start with "
                                      "ISO-10303-21;%s", "");
    }
    if ((st = expect(p, ';', "';' after ISO-10303-21", d)) != UST_OK) {
        return st;
    }
    if ((st = keyword_is(p, "HEADER", d, &is)) != UST_OK) {
        return st;
    }
    if (!is) {
        return fail(p, d, UST_EPARSE, "HEADER; expected after ISO-10303-21;%s", "");
    }
    if ((st = expect(p, ';', "';' after HEADER", d)) != UST_OK) {
        return st;
    }
    if ((st = parse_header(p, d)) != UST_OK) {
        return st;
    }
    for (;;) {
        p->section = 0;
        p->cur_id = 0;
        if ((st = keyword_is(p, "DATA", d, &is)) != UST_OK) {
            return st;
        }
        if (is) {
            if ((st = parse_data(p, d)) != UST_OK) {
                return st;
            }
            ndata++;
            continue;
        }
        if ((st = keyword_is(p, "END-ISO-10303-21", d, &is)) != UST_OK) {
            return st;
        }
        if (is) {
            break;
        }
        if (peekc(p) < 0) {
            return fail(p, d, UST_EPARSE, "the file ends without END-ISO-10303-21;: it is "
                                          "truncated%s", "");
        }
        return fail(p, d, UST_EPARSE, "DATA; or END-ISO-10303-21; expected%s", "");
    }
    if ((st = expect(p, ';', "';' after END-ISO-10303-21", d)) != UST_OK) {
        return st;
    }
    if (ndata == 0) {
        return fail(p, d, UST_EPARSE, "no DATA section%s", "");
    }
    return UST_OK;
}

/* ---- Sorting and references --------------------------------------------------------- */

static void sift(ust_step_instance *a, size_t i, size_t n)
{
    for (;;) {
        size_t c = 2 * i + 1;
        ust_step_instance t;
        if (c >= n) {
            return;
        }
        if (c + 1 < n && a[c + 1].id > a[c].id) {
            c++;
        }
        if (a[i].id >= a[c].id) {
            return;
        }
        t = a[i];
        a[i] = a[c];
        a[c] = t;
        i = c;
    }
}

static void sort_instances(ust_step_instance *a, size_t n)
{
    size_t i;
    bool sorted = true;
    for (i = 1; i < n && sorted; i++) {
        sorted = a[i - 1].id < a[i].id;
    }
    if (sorted) {
        return;
    }
    for (i = n / 2; i-- > 0;) {
        sift(a, i, n);
    }
    for (i = n; i-- > 1;) {
        ust_step_instance t = a[0];
        a[0] = a[i];
        a[i] = t;
        sift(a, 0, i);
    }
}

uint32_t ust_step_find(const ust_step *doc, uint32_t id)
{
    uint32_t lo = 0, hi = doc->instance_count;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        uint32_t m = doc->instances[mid].id;
        if (m == id) {
            return mid;
        }
        if (m < id) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return UST_STEP_NONE;
}

/* The instance whose parameters include value k (instances are sorted by id, not by
 * value; a linear scan, used only for the first warnings). */
static const ust_step_instance *owner_of(const ust_step *doc, uint32_t k)
{
    uint32_t i;
    for (i = 0; i < doc->instance_count; i++) {
        const ust_step_instance *in = &doc->instances[i];
        if (k >= in->value && k < in->value + doc->values[in->value].v.u.a) {
            return in;
        }
    }
    return NULL;
}

/* ---- Public ---------------------------------------------------------------------- */

bool ust_step_detect(const char *text, size_t len)
{
    sp p;
    bool is = false;
    if (text == NULL) {
        return false;
    }
    memset(&p, 0, sizeof p);
    p.t = text;
    p.len = len;
    p.line = 1;
    skip_bom(&p);
    if (keyword_is(&p, "ISO-10303-21", NULL, &is) != UST_OK) {
        return false;
    }
    return is;
}

size_t ust_step_out_size(size_t len)
{
    return 23u * len + sizeof(ust_diag) * UST_STEP_WARNINGS_MAX + 16u * 64u;
}

static const char *hdr_string(const ust_step *doc, const sp *p, unsigned code,
                              uint32_t attr, uint32_t *count)
{
    uint32_t i;
    for (i = 0; i < p->nhdr; i++) {
        if (p->hdr[i].code == code) {
            uint32_t k = ust_step_item(doc, p->hdr[i].value, attr);
            if (k != UST_STEP_NONE && doc->values[k].kind == UST_STEP_LIST) {
                if (count != NULL) {
                    *count = doc->values[k].n;
                }
                k = ust_step_item(doc, k, 0);
            }
            if (k != UST_STEP_NONE) {
                return ust_step_string(doc, k);
            }
            return "";
        }
    }
    return "";
}

ust_status ust_step_parse(const char *text, size_t len, ust_step *doc, ust_arena *out,
                          ust_arena *scratch, ust_diag *diag)
{
    sp p;
    ust_arena_mark m;
    ust_status st;
    ust_step res;
    ust_diag *warn;
    uint32_t nval, ninst, nstr, k;
    (void)scratch;
    if (text == NULL || doc == NULL || out == NULL) {
        return ust_diag_set(diag, UST_EINVAL, "step: NULL argument");
    }
    if (len >= 0xFFFFFFF0u) {
        return ust_diag_set(diag, UST_ELIMIT, "step: text of 4 GiB or more");
    }
    ust_diag_clear(diag);
    m = ust_arena_save(out);
    memset(&p, 0, sizeof p);
    p.t = text;
    p.len = len;
    p.line = 1;
    st = parse_all(&p, diag);
    if (st != UST_OK) {
        return st;
    }
    nval = p.nval;
    ninst = p.ninst;
    nstr = p.nstr;
    memset(&res, 0, sizeof res);
    res.text = text;
    res.len = len;
    res.values = NULL;
    {
        ust_step_value *vals = UST_NEW(out, ust_step_value, nval);
        ust_step_instance *inst = UST_NEW(out, ust_step_instance, ninst > 0 ? ninst : 1);
        char *str = (char *)ust_arena_alloc(out, (size_t)nstr + 1u);
        warn = UST_NEW(out, ust_diag, UST_STEP_WARNINGS_MAX);
        if (vals == NULL || inst == NULL || str == NULL || warn == NULL) {
            st = ust_arena_oom(out, diag, "step");
            ust_arena_restore(out, m);
            return st;
        }
        memset(&p, 0, sizeof p);
        p.t = text;
        p.len = len;
        p.line = 1;
        p.fill = true;
        p.vals = vals;
        p.inst = inst;
        p.str = str;
        str[nstr] = '\0';
        st = parse_all(&p, diag);
        if (st != UST_OK || p.nval != nval || p.ninst != ninst || p.nstr != nstr) {
            ust_arena_restore(out, m);
            return st != UST_OK ? st : ust_diag_set(diag, UST_EPARSE, "step: passes differ");
        }
        sort_instances(inst, ninst);
        for (k = 1; k < ninst; k++) {
            if (inst[k].id == inst[k - 1].id) {
                ust_diag_set(diag, UST_EPARSE,
                             "#%u is defined twice (lines %u and %u)", (unsigned)inst[k].id,
                             (unsigned)(inst[k - 1].line < inst[k].line ? inst[k - 1].line
                                                                        : inst[k].line),
                             (unsigned)(inst[k - 1].line < inst[k].line ? inst[k].line
                                                                        : inst[k - 1].line));
                diag->line = inst[k - 1].line > inst[k].line ? inst[k - 1].line
                                                             : inst[k].line;
                diag->entity = inst[k].id;
                diag->section = 'D';
                diag->stage = "step";
                ust_arena_restore(out, m);
                return UST_EPARSE;
            }
        }
        res.values = vals;
        res.value_count = nval;
        res.instances = inst;
        res.instance_count = ninst;
        res.strings = str;
        res.string_bytes = nstr;
        res.warnings = warn;
        for (k = 0; k < nval; k++) {
            if (vals[k].kind == UST_STEP_REF) {
                uint32_t ix = ust_step_find(&res, vals[k].v.u.b);
                vals[k].v.u.a = ix;
                if (ix == UST_STEP_NONE) {
                    res.dangling++;
                    if (res.warning_count < UST_STEP_WARNINGS_MAX) {
                        ust_diag *w = &warn[res.warning_count++];
                        const ust_step_instance *in = owner_of(&res, k);
                        ust_diag_clear(w);
                        ust_diag_set(w, UST_OK, "#%u refers to #%u, which the file lacks",
                                     in != NULL ? (unsigned)in->id : 0u,
                                     (unsigned)vals[k].v.u.b);
                        w->line = in != NULL ? in->line : 0;
                        w->entity = in != NULL ? in->id : 0;
                        w->section = 'D';
                        w->stage = "step";
                    }
                    res.warnings_total++;
                }
            }
        }
        ust_arena_shrink(out, warn, sizeof(ust_diag) * (res.warning_count > 0
                                                            ? res.warning_count : 1));
    }
    res.header.description = hdr_string(&res, &p, USTI_STEP_FILE_DESCRIPTION, 0, NULL);
    res.header.implementation_level =
        hdr_string(&res, &p, USTI_STEP_FILE_DESCRIPTION, 1, NULL);
    res.header.name = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 0, NULL);
    res.header.time_stamp = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 1, NULL);
    res.header.author = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 2, NULL);
    res.header.organization = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 3, NULL);
    res.header.preprocessor_version = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 4, NULL);
    res.header.originating_system = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 5, NULL);
    res.header.authorization = hdr_string(&res, &p, USTI_STEP_FILE_NAME, 6, NULL);
    res.header.schema =
        hdr_string(&res, &p, USTI_STEP_FILE_SCHEMA, 0, &res.header.schema_count);
    *doc = res;
    return UST_OK;
}

uint32_t ust_step_child(const ust_step *doc, uint32_t k)
{
    const ust_step_value *v;
    if (k >= doc->value_count) {
        return UST_STEP_NONE;
    }
    v = &doc->values[k];
    if ((v->kind == UST_STEP_LIST && v->n > 0) || v->kind == UST_STEP_TYPED) {
        return k + 1;
    }
    return UST_STEP_NONE;
}

uint32_t ust_step_next(const ust_step *doc, uint32_t k)
{
    const ust_step_value *v = &doc->values[k];
    if (v->kind == UST_STEP_LIST || v->kind == UST_STEP_TYPED) {
        return k + v->v.u.a;
    }
    return k + 1;
}

uint32_t ust_step_item(const ust_step *doc, uint32_t k, uint32_t i)
{
    uint32_t c;
    if (k >= doc->value_count || doc->values[k].kind != UST_STEP_LIST ||
        i >= doc->values[k].n) {
        return UST_STEP_NONE;
    }
    if (doc->values[k].v.u.a == doc->values[k].n + 1u) {
        return k + 1u + i; /* every child a single value (references, numbers): direct */
    }
    c = k + 1;
    while (i-- > 0) {
        c = ust_step_next(doc, c);
    }
    return c;
}

const char *ust_step_string(const ust_step *doc, uint32_t k)
{
    if (k >= doc->value_count || doc->values[k].kind != UST_STEP_STRING) {
        return "";
    }
    return doc->strings + doc->values[k].v.u.a;
}

const char *ust_step_text(const ust_step *doc, uint32_t k, uint32_t *n)
{
    const ust_step_value *v;
    *n = 0;
    if (k >= doc->value_count) {
        return "";
    }
    v = &doc->values[k];
    if (v->kind != UST_STEP_ENUM && v->kind != UST_STEP_BINARY && v->kind != UST_STEP_TYPED) {
        return "";
    }
    *n = v->n;
    return doc->text + v->v.u.b;
}

/* Compares a name of the text (line ends inside it skipped, case-insensitive). */
static bool text_name_is(const char *s, uint32_t n, const char *name)
{
    uint32_t i;
    size_t j = 0;
    for (i = 0; i < n; i++) {
        char c = s[i];
        if (c == '\r' || c == '\n') {
            continue;
        }
        if (c >= 'a' && c <= 'z') {
            c = (char)(c - 'a' + 'A');
        }
        if (name[j] == '\0' || name[j] != c) {
            return false;
        }
        j++;
    }
    return name[j] == '\0';
}

bool ust_step_is(const ust_step *doc, uint32_t inst, const char *name)
{
    const ust_step_instance *in;
    if (inst >= doc->instance_count) {
        return false;
    }
    in = &doc->instances[inst];
    if (!in->complex) {
        return text_name_is(doc->text + in->name_off, in->name_len, name);
    } else {
        const ust_step_value *lv = &doc->values[in->value];
        uint32_t i, k = in->value + 1;
        for (i = 0; i < lv->n; i++, k = ust_step_next(doc, k)) {
            if (text_name_is(doc->text + doc->values[k].v.u.b, doc->values[k].n, name)) {
                return true;
            }
        }
    }
    return false;
}
