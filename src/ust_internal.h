/* Internal declarations shared by the core's source files: asserts, math, helpers.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_INTERNAL_H
#define UST_INTERNAL_H

#include "ust_base.h"
#include "ust_arena.h"
#include "ust_port.h"

/* <string.h> is not a freestanding header; only the four mem* functions that GCC and
 * Clang require of every environment are used. */
#ifndef UST_HAVE_STRING_H
#define UST_HAVE_STRING_H 1
#endif
#if UST_HAVE_STRING_H
#include <string.h>
#else
void *memcpy(void *dst, const void *src, size_t n);
void *memmove(void *dst, const void *src, size_t n);
void *memset(void *dst, int c, size_t n);
int memcmp(const void *a, const void *b, size_t n);
#endif

#define UST_STATIC_ASSERT(c, name) typedef char ust_sa_##name[(c) ? 1 : -1]

/* Returns the status of `e` from the enclosing function unless it is UST_OK. */
#define USTI_TRY(e)                                                                       \
    do {                                                                                  \
        ust_status usti_try_ = (e);                                                       \
        if (usti_try_ != UST_OK) {                                                        \
            return usti_try_;                                                             \
        }                                                                                 \
    } while (0)

#ifdef UST_NO_ASSERT
#define UST_ASSERT(c) ((void)0)
#else
#define UST_ASSERT(c) ((c) ? (void)0 : ust_port_assert_fail(__FILE__, __LINE__, #c))
#endif

/* ---- Math (src/math.c): the only callers of the port's math ----------------------- */

ust_real usti_sqrt(ust_real x);
ust_real usti_floor(ust_real x);
ust_real usti_exp(ust_real x);
ust_real usti_log(ust_real x);
ust_real usti_sin(ust_real x);
ust_real usti_cos(ust_real x);
ust_real usti_atan2(ust_real y, ust_real x);
ust_real usti_acos(ust_real x);

static inline ust_real usti_fabs(ust_real x) { return x < 0 ? -x : x; }
static inline ust_real usti_min(ust_real a, ust_real b) { return a < b ? a : b; }
static inline ust_real usti_max(ust_real a, ust_real b) { return a > b ? a : b; }

/* True if `x` is neither NaN nor infinite (no <math.h> isfinite in freestanding C). */
static inline bool usti_isfinite(ust_real x)
{
    return x == x && x - x == x - x;
}

/* ---- Compensated sums ------------------------------------------------------------- */

/* Kahan's compensated sum: totals of m n terms (areas) drift by about sqrt(m n) units in
 * the last place with a plain sum, which exceeds the float build's area agreement; this
 * keeps them to a few units. Deterministic with -ffp-contract=off. Start with {0, 0}. */
typedef struct usti_ksum {
    ust_real s, c;
} usti_ksum;

static inline void usti_ksum_add(usti_ksum *k, ust_real x)
{
    ust_real y = x - k->c, t = k->s + y;
    k->c = (t - k->s) - y;
    k->s = t;
}

/* ---- Small vector helpers --------------------------------------------------------- */

static inline ust_vec3 usti_v3(ust_real x, ust_real y, ust_real z)
{
    ust_vec3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}
static inline ust_vec3 usti_v3_sub(ust_vec3 a, ust_vec3 b)
{
    return usti_v3(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline ust_vec3 usti_v3_add(ust_vec3 a, ust_vec3 b)
{
    return usti_v3(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline ust_vec3 usti_v3_scale(ust_vec3 a, ust_real s)
{
    return usti_v3(a.x * s, a.y * s, a.z * s);
}
static inline ust_real usti_v3_dot(ust_vec3 a, ust_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline ust_vec3 usti_v3_cross(ust_vec3 a, ust_vec3 b)
{
    return usti_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline ust_real usti_v3_len(ust_vec3 a)
{
    return usti_sqrt(usti_v3_dot(a, a));
}

/* ---- Union-find --------------------------------------------------------------------- */

/* The root of x in the forest p[] (p[x] == x at a root), halving the path on the way, so
 * a sequence of finds and unions costs nearly linear time. The one union-find of the
 * core (mesh components, stitched faces, skins; develop_mesh.c may use it too). */
static inline uint32_t usti_uf_find(uint32_t *p, uint32_t x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

/* Joins the sets of a and b; the smaller root becomes the root, so the result does not
 * depend on the order of the unions. */
static inline void usti_uf_union(uint32_t *p, uint32_t a, uint32_t b)
{
    a = usti_uf_find(p, a);
    b = usti_uf_find(p, b);
    if (a < b) {
        p[b] = a;
    } else if (b < a) {
        p[a] = b;
    }
}

/* ---- Point sets (geom.c) ------------------------------------------------------------ */

/* Bounding box of the finite points p[0..n-1] into *lo, *hi; false (both untouched) if
 * there is none. The one box of the core: grids, meshes and scenes all use it. */
bool usti_bbox(const ust_vec3 *p, size_t n, ust_vec3 *lo, ust_vec3 *hi);

/* Bounding box of the plane points p[0..n-1] (n >= 1; all finite: blanks, outlines). */
void usti_bbox2(const ust_vec2 *p, size_t n, ust_vec2 *lo, ust_vec2 *hi);

/* The signed area of the closed polygon p[0..n-1] (compensated shoelace; positive
 * counter-clockwise; 0 for n < 3). src/geom.c. */
ust_real usti_poly_area(const ust_vec2 *p, size_t n);

/* ---- Poison: any use of these in a core file is a hard compile error --------------- */
#if defined(__GNUC__)
#pragma GCC poison malloc calloc realloc free printf fprintf sprintf snprintf puts fopen
#pragma GCC poison fwrite exit abort sqrt sin cos atan2 qsort strtod
#endif

#endif /* UST_INTERNAL_H */
