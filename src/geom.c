/* Small geometric helpers over point sets that every module may use (the grid, the mesh,
 * the scenes): one owner for each, below all of them.
 * SPDX-License-Identifier: MIT
 */
#include "ust_internal.h"

/* Non-finite points are skipped rather than propagated: a box that is NaN would frame no
 * picture and weld nothing, while the finite points still say where the part is. */
bool usti_bbox(const ust_vec3 *p, size_t n, ust_vec3 *lo, ust_vec3 *hi)
{
    size_t i;
    bool any = false;
    for (i = 0; i < n; i++) {
        ust_vec3 q = p[i];
        if (!usti_isfinite(q.x) || !usti_isfinite(q.y) || !usti_isfinite(q.z)) {
            continue;
        }
        if (!any) {
            *lo = q;
            *hi = q;
            any = true;
            continue;
        }
        lo->x = usti_min(lo->x, q.x);
        lo->y = usti_min(lo->y, q.y);
        lo->z = usti_min(lo->z, q.z);
        hi->x = usti_max(hi->x, q.x);
        hi->y = usti_max(hi->y, q.y);
        hi->z = usti_max(hi->z, q.z);
    }
    return any;
}

void usti_bbox2(const ust_vec2 *p, size_t n, ust_vec2 *lo, ust_vec2 *hi)
{
    ust_vec2 a = p[0], b = p[0];
    size_t i;
    for (i = 1; i < n; i++) {
        a.x = usti_min(a.x, p[i].x);
        a.y = usti_min(a.y, p[i].y);
        b.x = usti_max(b.x, p[i].x);
        b.y = usti_max(b.y, p[i].y);
    }
    *lo = a;
    *hi = b;
}

/* Measured from p[0], so that a small polygon far from the origin keeps its digits. */
ust_real usti_poly_area(const ust_vec2 *p, size_t n)
{
    usti_ksum s = {0, 0};
    size_t i;
    for (i = 0; i < n; i++) {
        const ust_vec2 *a = &p[i], *b = &p[(i + 1u) % n];
        usti_ksum_add(&s, (a->x - p[0].x) * (b->y - p[0].y) - (b->x - p[0].x) * (a->y - p[0].y));
    }
    return s.s * UST_R(0.5);
}
