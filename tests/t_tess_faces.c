/* Exact trimmed faces built in code for the tessellation tests.
 * SPDX-License-Identifier: MIT
 */
#include "t_tess_faces.h"

#define PI 3.14159265358979323846

void ustt_face_init(ustt_tface *tf, const ust_nurbs_surface *s, uint32_t loops,
                    ust_face_kind kind)
{
    ust_face *f = &tf->face;
    memset(f, 0, sizeof(*f));
    f->id = 1;
    f->surface_id = 1;
    f->entity_type = 144;
    f->kind = kind;
    f->surface = *s;
    f->loop_count = loops;
    f->loops = tf->loops;
    f->status = UST_OK;
    f->trimmed_area_mm2 = -1;
    f->max_projection_mm = -1;
}

ust_status ustt_revolve(ust_arena *out, int deg, int np, const double *knots,
                        const double *r, const double *z, const double *w, double theta,
                        ust_nurbs_surface *s)
{
    int narcs = (int)(theta / (0.5 * PI) - 1e-9) + 1, nu = 2 * narcs + 1, i, j;
    double dt = theta / narcs, cw = ust_port_cos(0.5 * dt);
    ust_real *ku = UST_NEW(out, ust_real, (size_t)nu + 3);
    ust_real *kv = UST_NEW(out, ust_real, (size_t)np + deg + 1);
    ust_real *wt = UST_NEW(out, ust_real, (size_t)nu * np);
    ust_vec3 *c = UST_NEW(out, ust_vec3, (size_t)nu * np);
    if (ku == NULL || kv == NULL || wt == NULL || c == NULL) {
        return UST_ENOMEM;
    }
    ku[0] = ku[1] = ku[2] = 0;
    for (i = 1; i < narcs; i++) {
        ku[1 + 2 * i] = ku[2 + 2 * i] = (ust_real)((double)i / narcs);
    }
    ku[nu] = ku[nu + 1] = ku[nu + 2] = 1;
    for (j = 0; j < np + deg + 1; j++) {
        kv[j] = (ust_real)knots[j];
    }
    for (j = 0; j < np; j++) {
        for (i = 0; i < nu; i++) {
            double ang = 0.5 * dt * i, f = (i & 1) ? 1.0 / cw : 1.0, wa = (i & 1) ? cw : 1.0;
            c[i + j * nu].x = (ust_real)(r[j] * f * ust_port_cos(ang));
            c[i + j * nu].y = (ust_real)(r[j] * f * ust_port_sin(ang));
            c[i + j * nu].z = (ust_real)z[j];
            wt[i + j * nu] = (ust_real)(wa * w[j]);
        }
    }
    memset(s, 0, sizeof(*s));
    s->degree_u = 2;
    s->degree_v = deg;
    s->count_u = nu;
    s->count_v = np;
    s->knots_u = ku;
    s->knots_v = kv;
    s->weights = wt;
    s->ctrl = c;
    s->rational = true;
    s->u0 = 0;
    s->u1 = 1;
    s->v0 = kv[deg];
    s->v1 = kv[np];
    return ust_nurbs_validate(s, NULL);
}

ust_status ustt_loop_rect(ust_arena *out, ust_real u0, ust_real v0, ust_real u1, ust_real v1,
                          bool hole, uint32_t per_side, ust_face_loop *l)
{
    uint32_t n = 4 * per_side, k, i;
    ust_vec2 *p = UST_NEW(out, ust_vec2, n);
    ust_real cu[5], cv[5];
    if (p == NULL) {
        return UST_ENOMEM;
    }
    cu[0] = u0; cv[0] = v0;
    cu[1] = u1; cv[1] = v0;
    cu[2] = u1; cv[2] = v1;
    cu[3] = u0; cv[3] = v1;
    cu[4] = u0; cv[4] = v0;
    for (k = 0; k < 4; k++) {
        for (i = 0; i < per_side; i++) {
            ust_real a = (ust_real)i / (ust_real)per_side;
            p[k * per_side + i].x = cu[k] + a * (cu[k + 1] - cu[k]);
            p[k * per_side + i].y = cv[k] + a * (cv[k + 1] - cv[k]);
        }
    }
    if (hole) {
        for (i = 0; i < n / 2; i++) {
            ust_vec2 tmp = p[i];
            p[i] = p[n - 1 - i];
            p[n - 1 - i] = tmp;
        }
    }
    l->count = n;
    l->uv = p;
    l->segment_count = 0;
    l->segments = NULL;
    return UST_OK;
}

ust_status ustt_face_plane_hole(ust_arena *out, double w, double h, double cx, double cy,
                                double rad, uint32_t n, ustt_tface *tf, double *exact)
{
    static const double kn[4] = {0, 0, 1, 1};
    ust_nurbs_surface s;
    ust_real *ku = UST_NEW(out, ust_real, 4), *kv = UST_NEW(out, ust_real, 4);
    ust_vec3 *c = UST_NEW(out, ust_vec3, 4);
    ust_vec2 *hp = UST_NEW(out, ust_vec2, n);
    uint32_t i;
    ust_status st;
    if (ku == NULL || kv == NULL || c == NULL || hp == NULL) {
        return UST_ENOMEM;
    }
    for (i = 0; i < 4; i++) {
        ku[i] = kv[i] = (ust_real)kn[i];
    }
    c[0].x = 0; c[0].y = 0; c[0].z = 0;
    c[1].x = (ust_real)w; c[1].y = 0; c[1].z = 0;
    c[2].x = 0; c[2].y = (ust_real)h; c[2].z = 0;
    c[3].x = (ust_real)w; c[3].y = (ust_real)h; c[3].z = 0;
    memset(&s, 0, sizeof(s));
    s.degree_u = s.degree_v = 1;
    s.count_u = s.count_v = 2;
    s.knots_u = ku;
    s.knots_v = kv;
    s.ctrl = c;
    s.u1 = s.v1 = 1;
    st = ustt_loop_rect(out, 0, 0, 1, 1, false, 1, &tf->loops[0]);
    if (st != UST_OK) {
        return st;
    }
    for (i = 0; i < n; i++) { /* clockwise */
        double a = -2.0 * PI * i / n;
        hp[i].x = (ust_real)((cx + rad * ust_port_cos(a)) / w);
        hp[i].y = (ust_real)((cy + rad * ust_port_sin(a)) / h);
    }
    tf->loops[1].count = n;
    tf->loops[1].uv = hp;
    tf->loops[1].segment_count = 0;
    tf->loops[1].segments = NULL;
    ustt_face_init(tf, &s, 2, UST_FACE_PLANE);
    *exact = w * h - 0.5 * n * rad * rad * ust_port_sin(2.0 * PI / n);
    return UST_OK;
}

static double angle_at(const ust_nurbs_surface *s, ust_real u)
{
    ust_vec3 p;
    double a;
    if (ust_nurbs_point(s, u, s->v0, &p) != UST_OK) {
        return 0;
    }
    a = ust_port_atan2((double)p.y, (double)p.x);
    return a < -1e-9 ? a + 2 * PI : a;
}

ust_status ustt_face_cylinder(ust_arena *out, double r, double hgt, double theta,
                              int with_hole, ustt_tface *tf, double *exact)
{
    static const double kn[4] = {0, 0, 1, 1}, w[2] = {1, 1};
    double rr[2], zz[2];
    ust_nurbs_surface s;
    ust_status st;
    rr[0] = rr[1] = r;
    zz[0] = 0;
    zz[1] = hgt;
    st = ustt_revolve(out, 1, 2, kn, rr, zz, w, theta, &s);
    if (st == UST_OK) {
        st = ustt_loop_rect(out, 0, 0, 1, 1, false, 1, &tf->loops[0]);
    }
    if (st == UST_OK && with_hole) {
        st = ustt_loop_rect(out, UST_R(0.3), UST_R(0.3), UST_R(0.6), UST_R(0.6), true, 1,
                            &tf->loops[1]);
    }
    if (st != UST_OK) {
        return st;
    }
    ustt_face_init(tf, &s, with_hole ? 2u : 1u, UST_FACE_CYLINDER);
    *exact = theta * r * hgt;
    if (with_hole) {
        double a0 = angle_at(&s, UST_R(0.3)), a1 = angle_at(&s, UST_R(0.6));
        *exact -= (a1 - a0) * r * 0.3 * hgt;
    }
    return UST_OK;
}

ust_status ustt_face_cone(ust_arena *out, double r0, double r1, double hgt, double theta,
                          ustt_tface *tf, double *exact)
{
    static const double kn[4] = {0, 0, 1, 1}, w[2] = {1, 1};
    double rr[2], zz[2], sl;
    ust_nurbs_surface s;
    ust_status st;
    rr[0] = r0;
    rr[1] = r1;
    zz[0] = 0;
    zz[1] = hgt;
    st = ustt_revolve(out, 1, 2, kn, rr, zz, w, theta, &s);
    if (st == UST_OK) {
        st = ustt_loop_rect(out, 0, 0, 1, 1, false, 1, &tf->loops[0]);
    }
    if (st != UST_OK) {
        return st;
    }
    ustt_face_init(tf, &s, 1, UST_FACE_CONE);
    sl = ust_port_sqrt((r1 - r0) * (r1 - r0) + hgt * hgt);
    *exact = theta * 0.5 * (r0 + r1) * sl;
    return UST_OK;
}

/* A circular arc of the profile plane (rational quadratic, < 180 degrees): centre
 * (rc, 0), radius a, from angle t0 to t1 (radians, measured as (r, z) = (rc + a cos t,
 * a sin t)). */
static ust_status arc_profile(ust_arena *out, double rc, double zc, double a, double t0,
                              double t1, double theta, ust_nurbs_surface *s)
{
    static const double kn[6] = {0, 0, 0, 1, 1, 1};
    double dm = 0.5 * (t1 - t0), tm = 0.5 * (t0 + t1), cw = ust_port_cos(dm);
    double rr[3], zz[3], w[3];
    rr[0] = rc + a * ust_port_cos(t0);
    zz[0] = zc + a * ust_port_sin(t0);
    rr[1] = rc + a / cw * ust_port_cos(tm);
    zz[1] = zc + a / cw * ust_port_sin(tm);
    rr[2] = rc + a * ust_port_cos(t1);
    zz[2] = zc + a * ust_port_sin(t1);
    w[0] = w[2] = 1;
    w[1] = cw;
    return ustt_revolve(out, 2, 3, kn, rr, zz, w, theta, s);
}

ust_status ustt_face_sphere(ust_arena *out, double r, double phi0, double phi1, double theta,
                            ustt_tface *tf, double *exact)
{
    ust_nurbs_surface s;
    double p0 = phi0 * PI / 180, p1 = phi1 * PI / 180;
    /* Polar angle phi from +z: (r, z) = (r sin phi, r cos phi) = angle t = pi/2 - phi. */
    ust_status st = arc_profile(out, 0, 0, r, 0.5 * PI - p1, 0.5 * PI - p0, theta, &s);
    if (st == UST_OK) {
        st = ustt_loop_rect(out, 0, 0, 1, 1, false, 1, &tf->loops[0]);
    }
    if (st != UST_OK) {
        return st;
    }
    if (phi0 == 0) {
        /* The profile runs from the pole down: then the loop is clockwise with u around
         * and v down the meridian; reverse it to stay counter-clockwise. */
    }
    ustt_face_init(tf, &s, 1, UST_FACE_SPHERE);
    *exact = theta * r * r * (ust_port_cos(p0) - ust_port_cos(p1));
    return UST_OK;
}

ust_status ustt_face_torus(ust_arena *out, double rc, double a, double psi0, double psi1,
                           double theta, ustt_tface *tf, double *exact)
{
    ust_nurbs_surface s;
    double p0 = psi0 * PI / 180, p1 = psi1 * PI / 180;
    ust_status st = arc_profile(out, rc, 0, a, p0, p1, theta, &s);
    if (st == UST_OK) {
        st = ustt_loop_rect(out, 0, 0, 1, 1, false, 1, &tf->loops[0]);
    }
    if (st != UST_OK) {
        return st;
    }
    ustt_face_init(tf, &s, 1, UST_FACE_TORUS);
    *exact = theta * a * (rc * (p1 - p0) + a * (ust_port_sin(p1) - ust_port_sin(p0)));
    return UST_OK;
}

ust_status ustt_face_bumpy(ust_arena *out, ustt_tface *tf)
{
    enum { NU = 8, NV = 7 };
    ust_nurbs_surface s;
    ust_real *ku = UST_NEW(out, ust_real, NU + 4), *kv = UST_NEW(out, ust_real, NV + 4);
    ust_vec3 *c = UST_NEW(out, ust_vec3, NU * NV);
    int i, j;
    ust_status st;
    if (ku == NULL || kv == NULL || c == NULL) {
        return UST_ENOMEM;
    }
    /* Mildly non-uniform knots; x of the control points grows like a^4, so the speed
     * along u varies about 1000x, while z is a smooth function of x and y. */
    {
        static const double kuv[NU + 4] = {0, 0, 0, 0, 0.2, 0.4, 0.6, 0.8, 1, 1, 1, 1};
        static const double kvv[NV + 4] = {0, 0, 0, 0, 0.1, 0.3, 0.6, 1, 1, 1, 1};
        for (i = 0; i < NU + 4; i++) {
            ku[i] = (ust_real)kuv[i];
        }
        for (i = 0; i < NV + 4; i++) {
            kv[i] = (ust_real)kvv[i];
        }
    }
    for (j = 0; j < NV; j++) {
        for (i = 0; i < NU; i++) {
            double a = (double)i / (NU - 1), b = (double)j / (NV - 1);
            double x = 150.0 * (0.9999 * a * a * a * a + 0.0001 * a), y = 90.0 * b;
            c[i + j * NU].x = (ust_real)x;
            c[i + j * NU].y = (ust_real)y;
            c[i + j * NU].z = (ust_real)(12.0 * ust_port_sin(x / 40.0) *
                                             ust_port_cos(y / 50.0) + y * y / 600.0);
        }
    }
    memset(&s, 0, sizeof(s));
    s.degree_u = s.degree_v = 3;
    s.count_u = NU;
    s.count_v = NV;
    s.knots_u = ku;
    s.knots_v = kv;
    s.ctrl = c;
    s.u1 = s.v1 = 1;
    st = ustt_loop_rect(out, 0, 0, 1, 1, false, 1, &tf->loops[0]);
    if (st != UST_OK) {
        return st;
    }
    ustt_face_init(tf, &s, 1, UST_FACE_NURBS);
    return ust_nurbs_validate(&s, NULL);
}

void ustt_angle_sums(const ust_mesh *m, double *sum)
{
    uint32_t v, tr, i;
    for (v = 0; v < m->vertex_count; v++) {
        sum[v] = 0;
    }
    for (tr = 0; tr < m->triangle_count; tr++) {
        const uint32_t *q = &m->tri[3 * (size_t)tr];
        for (i = 0; i < 3; i++) {
            ust_vec3 a = m->pos[q[i]], b = m->pos[q[(i + 1) % 3]], c = m->pos[q[(i + 2) % 3]];
            double ux = (double)b.x - (double)a.x, uy = (double)b.y - (double)a.y;
            double uz = (double)b.z - (double)a.z, wx = (double)c.x - (double)a.x;
            double wy = (double)c.y - (double)a.y, wz = (double)c.z - (double)a.z;
            double cx = uy * wz - uz * wy, cy = uz * wx - ux * wz, cz = ux * wy - uy * wx;
            sum[q[i]] += ust_port_atan2(ust_port_sqrt(cx * cx + cy * cy + cz * cz),
                                        ux * wx + uy * wy + uz * wz);
        }
    }
}
