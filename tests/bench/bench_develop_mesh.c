/* Benchmark of the mesh development (ust_develop_mesh): time and arena memory per triangle
 * on the hood as a triangle mesh, 2 (s - 1)^2 triangles for s = 40, 100 (20 k triangles)
 * and 317 (200 k), and on the dome at s = 100 and 317, against the grid path (ust_develop)
 * on the same grid.
 * SPDX-License-Identifier: MIT
 * Targets (issue 15): at most 128 peak arena bytes per triangle (out and scratch high water
 * of the call, the mesh itself not counted); at 200 k triangles at least 20x faster than
 * CGAL's LSCM (tests/tools/cgal_compare.sh measures LSCM: about 7.5 s wall on the hood at
 * 200 k triangles on the development machine), p99 per-triangle area error at most 0.1 %.
 */
#include <stdio.h>
#include "bench.h"

#define PI_B 3.14159265358979323846

/* The hood (as bench_develop.c; dome 0) or the dome (sphere R 150 over 120 x 120 mm, as
 * bench_thesis.c; dome 1) as an s x s grid and as its mesh. */
static int hood_mesh(ust_arena *a, uint32_t s, int dome, ust_grid *g, ust_mesh *me)
{
    uint32_t i, j, t = 0;
    g->pos = UST_NEW(a, ust_vec3, (size_t)s * s);
    me->tri = UST_NEW(a, uint32_t, 6 * (size_t)(s - 1) * (s - 1));
    if (g->pos == NULL || me->tri == NULL) {
        return 0;
    }
    for (i = 0; i < s; i++) {
        for (j = 0; j < s; j++) {
            double x = -400.0 + 800.0 * i / (s - 1), y = -250.0 + 500.0 * j / (s - 1);
            ust_vec3 *p = &g->pos[(size_t)i * s + j];
            if (dome) {
                x = -60.0 + 120.0 * i / (s - 1);
                y = -60.0 + 120.0 * j / (s - 1);
            }
            p->x = (ust_real)x;
            p->y = (ust_real)y;
            p->z = dome ? (ust_real)(ust_port_sqrt(150.0 * 150.0 - x * x - y * y) - 100)
                        : (ust_real)(60.0 * ust_port_cos(PI_B * x / 800.0) *
                                     ust_port_cos(PI_B * y / 500.0));
        }
    }
    for (i = 0; i + 1 < s; i++) {
        for (j = 0; j + 1 < s; j++) {
            uint32_t a0 = i * s + j, b0 = a0 + s, c0 = b0 + 1, d0 = a0 + 1, *q = &me->tri[6 * (size_t)t];
            q[0] = a0;
            q[1] = b0;
            q[2] = c0;
            q[3] = a0;
            q[4] = c0;
            q[5] = d0;
            t++;
        }
    }
    g->m = g->n = s;
    g->nrm = NULL;
    g->u0 = g->v0 = 0;
    g->u1 = g->v1 = 1;
    g->flags = 0;
    me->vertex_count = s * s;
    me->triangle_count = 2 * t;
    me->pos = g->pos;
    me->nrm = NULL;
    me->uv = NULL;
    me->vface = NULL;
    me->tface = NULL;
    return 1;
}

typedef struct meshrun {
    const ust_mesh *me;
    const ust_grid *g;
    ust_develop_opts o;
    ust_arena *out, *scratch;
    ust_status st;
    ust_mesh_blank b;
    ust_blank gb;
} meshrun;

static void run_mesh(void *ctx)
{
    meshrun *r = (meshrun *)ctx;
    ust_arena_mark mo = ust_arena_save(r->out);
    r->st = ust_develop_mesh(r->me, &r->o, &r->b, r->out, r->scratch, NULL);
    if (r->st == UST_OK) {
        ust_arena_restore(r->out, mo);
    }
}

static void run_grid(void *ctx)
{
    meshrun *r = (meshrun *)ctx;
    ust_arena_mark mo = ust_arena_save(r->out);
    r->st = ust_develop(r->g, &r->o, &r->gb, r->out, r->scratch, NULL);
    if (r->st == UST_OK) {
        ust_arena_restore(r->out, mo);
    }
}

void bench_develop_mesh(ustb *b)
{
    static const uint32_t sizes[] = {40, 100, 317, 100, 317};
    double bpt_max = 0;
    size_t k;
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        uint32_t s = sizes[k];
        int dome = k >= 3;
        ust_arena_mark mg = ust_arena_save(&b->out);
        ust_grid g;
        ust_mesh me;
        meshrun r;
        double sec, gsec, T, bpt;
        size_t peak;
        char name[64], note[128];
        if (!hood_mesh(&b->out, s, dome, &g, &me) ||
            ust_arena_remaining(&b->out) < ust_develop_mesh_out_size(me.vertex_count,
                                                                     me.triangle_count) ||
            ust_arena_remaining(&b->scratch) <
                ust_develop_mesh_scratch_size(me.vertex_count, me.triangle_count)) {
            ustb_printf("develop mesh: %ux%u does not fit the bench arenas\n", (unsigned)s,
                        (unsigned)s);
            ust_arena_restore(&b->out, mg);
            continue;
        }
        T = (double)me.triangle_count;
        r.me = &me;
        r.g = &g;
        r.o = ust_develop_opts_default();
        r.out = &b->out;
        r.scratch = &b->scratch;
        gsec = ustb_time(run_grid, &r, s <= 100 ? 0.5 : 0.0);
        ust_arena_reset_high_water(&b->out);
        ust_arena_reset_high_water(&b->scratch);
        {
            size_t o0 = ust_arena_high_water(&b->out);
            sec = ustb_time(run_mesh, &r, s <= 40 ? 0.5 : 0.0);
            if (r.st != UST_OK) {
                ustb_printf("develop mesh %ux%u: %s\n", (unsigned)s, (unsigned)s,
                            ust_status_str(r.st));
                ust_arena_restore(&b->out, mg);
                continue;
            }
            run_mesh(&r);
            peak = ust_arena_high_water(&b->out) - o0 + ust_arena_high_water(&b->scratch);
        }
        bpt = (double)peak / T;
        bpt_max = bpt > bpt_max ? bpt : bpt_max;
        snprintf(name, sizeof name, "mesh %s %u tri", dome ? "dome" : "hood",
                 (unsigned)me.triangle_count);
        snprintf(note, sizeof note,
                 "per triangle; p99 %.2e flipped %zu; %.0fx the grid path's %.1f ms",
                 (double)r.b.tri_err_p99, r.b.flipped_triangles, sec / gsec, gsec * 1e3);
        ustb_row("develop", name, T, sec, peak, note);
        ust_arena_restore(&b->out, mg);
    }
    if (bpt_max > 0) {
        ustb_printf("develop mesh: peak <= %.1f bytes/triangle (target <= 128)\n", bpt_max);
    }
}
