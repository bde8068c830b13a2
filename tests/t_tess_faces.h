/* Exact trimmed faces built in code for the tessellation tests (t_tess_faces.c).
 * SPDX-License-Identifier: MIT
 */
#ifndef USTT_TESS_FACES_H
#define USTT_TESS_FACES_H

#include "test.h"

/* A face and the storage of its loops. */
typedef struct ustt_tface {
    ust_face face;
    ust_face_loop loops[4];
} ustt_tface;

static inline ust_vec3 ustt_sub3(ust_vec3 a, ust_vec3 b)
{
    ust_vec3 r;
    r.x = a.x - b.x;
    r.y = a.y - b.y;
    r.z = a.z - b.z;
    return r;
}
static inline ust_vec3 ustt_cross3(ust_vec3 a, ust_vec3 b)
{
    ust_vec3 r;
    r.x = a.y * b.z - a.z * b.y;
    r.y = a.z * b.x - a.x * b.z;
    r.z = a.x * b.y - a.y * b.x;
    return r;
}
static inline ust_real ustt_len3(ust_vec3 a)
{
    return (ust_real)ust_port_sqrt((double)(a.x * a.x + a.y * a.y + a.z * a.z));
}
static inline int ustt_same3(ust_vec3 a, ust_vec3 b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

/* A surface of revolution about z: `theta` radians of exact rational quadratic circle in u
 * (from the +x axis), the profile in v: np points (r, z) with weights w, degree deg,
 * knots (np + deg + 1 values). */
ust_status ustt_revolve(ust_arena *out, int deg, int np, const double *knots,
                        const double *r, const double *z, const double *w, double theta,
                        ust_nurbs_surface *s);

/* The whole domain [u0,u1] x [v0,v1] of s as the outer loop (counter-clockwise), with
 * `per_side` points per side. Points in `out`. */
ust_status ustt_loop_rect(ust_arena *out, ust_real u0, ust_real v0, ust_real u1, ust_real v1,
                          bool hole, uint32_t per_side, ust_face_loop *l);

/* Plane [0,w] x [0,h] (z = 0, u = x / w, v = y / h) with a round hole of radius rad at
 * (cx, cy) as an n-gon; *exact = w h - area of the n-gon. */
ust_status ustt_face_plane_hole(ust_arena *out, double w, double h, double cx, double cy,
                                double rad, uint32_t n, ustt_tface *tf, double *exact);

/* Cylinder radius r, height hgt, `theta` radians; with_hole: a (u, v) rectangle hole
 * [0.3, 0.6] x [0.3, 0.6]. *exact: the trimmed area. */
ust_status ustt_face_cylinder(ust_arena *out, double r, double hgt, double theta,
                              int with_hole, ustt_tface *tf, double *exact);

/* Cone from radius r0 at z = 0 to r1 at z = hgt, `theta` radians. */
ust_status ustt_face_cone(ust_arena *out, double r0, double r1, double hgt, double theta,
                          ustt_tface *tf, double *exact);

/* Sphere of radius r between polar angles phi0 and phi1 (degrees; phi0 = 0: a pole). */
ust_status ustt_face_sphere(ust_arena *out, double r, double phi0, double phi1, double theta,
                            ustt_tface *tf, double *exact);

/* Torus: tube centre radius rc, tube radius a, tube angles psi0..psi1 (degrees, < 180
 * apart), `theta` radians around. */
ust_status ustt_face_torus(ust_arena *out, double rc, double a, double psi0, double psi1,
                           double theta, ustt_tface *tf, double *exact);

/* A doubly curved bicubic with a parametrisation whose speed varies about 1000x in u. */
ust_status ustt_face_bumpy(ust_arena *out, ustt_tface *tf);

/* Sums of the triangle angles at every vertex of m into sum[0..vertex_count-1] (2 pi
 * minus it is a vertex's angle defect: 0 inside a developable mesh; vertices of no
 * triangle: 0). */
void ustt_angle_sums(const ust_mesh *m, double *sum);

/* Sets the common fields of a usable face around s with the loops of tf. */
void ustt_face_init(ustt_tface *tf, const ust_nurbs_surface *s, uint32_t loops,
                    ust_face_kind kind);

#endif /* USTT_TESS_FACES_H */
