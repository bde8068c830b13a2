/* The STEP fixtures of our generator (fixtures/step/, tests/tools/gen_fixtures.c) read
 * back with their exact areas.
 * SPDX-License-Identifier: MIT
 */
#include <string.h>
#include "test.h"
#include "unstamp.h"

#define PI 3.14159265358979323846

typedef struct fixture {
    const char *name;
    unsigned faces;
    const char *units;
    double area[3]; /* per face, mm2 */
    double tol;     /* absolute, mm2: the chordal tolerance of sampled circles */
} fixture;

static const fixture fixtures[] = {
    {"plate.stp", 1, "MM", {1200, 0, 0}, 0},
    /* the hole is a polygon within 1e-3 mm of the circle: at most perimeter x 1e-3 */
    {"plate_hole_inch.stp", 1, "INCH", {(12 - PI / 4) * 645.16, 0, 0}, 2 * PI * 12.7e-3},
    {"cylinder.stp", 1, "MM", {300 * PI / 2 * 400, 0, 0}, 0},
    /* the hood's area by 48 x 48-point Gauss-Legendre per span (the generator prints it) */
    {"hood_bspline.stp", 1, "MM", {411146.225213273, 0, 0}, 1e-6},
    {"bracket.stp", 3, "MM", {2000, 100 * PI, 1200}, 0},
    {"assembly.stp", 2, "MM", {1200, 1200, 0}, 0},
};

static ust_status load_model(ustt *t, const char *name, ust_step *doc, ust_step_model *m)
{
    char path[128];
    size_t len;
    const char *text;
    ust_diag d;
    ust_status st;
    size_t k = 0, n;
    static const char dir[] = "fixtures/step/";
    /* by hand: the bare RISC-V target's <string.h> has no strcpy or strcat */
    n = strlen(name);
    if (sizeof dir - 1 + n + 1 > sizeof path) {
        return UST_EINVAL;
    }
    memcpy(path, dir, sizeof dir - 1);
    k = sizeof dir - 1;
    memcpy(path + k, name, n + 1);
    text = ustt_load(t, path, &len);
    if (text == NULL) {
        return UST_EIO;
    }
    st = ust_step_parse(text, len, doc, &t->out, &t->scratch, &d);
    if (st == UST_OK) {
        st = ust_step_faces(doc, m, &t->out, &t->scratch, &d);
    }
    return st;
}

void test_step_fixtures_areas(ustt *t)
{
    size_t k;
    int found = 0;
    for (k = 0; k < sizeof fixtures / sizeof fixtures[0]; k++) {
        const fixture *fx = &fixtures[k];
        ust_step doc;
        ust_step_model m;
        unsigned i;
        ust_status st = load_model(t, fx->name, &doc, &m);
        if (st == UST_EIO) {
            continue;
        }
        found++;
        CHECK_MSG(st == UST_OK, fx->name);
        if (st != UST_OK) {
            continue;
        }
        CHECK_MSG(m.face_count == fx->faces && m.usable == fx->faces, fx->name);
        CHECK_MSG(strcmp(m.units, fx->units) == 0, fx->name);
        for (i = 0; i < m.face_count && i < 3; i++) {
            double tol = fx->tol + fx->area[i] * USTT_TOL_REL * 10;
            CHECK_MSG(m.faces[i].entity_type == 0, fx->name);
            CHECK_MSG(ustt_near(m.faces[i].trimmed_area_mm2, fx->area[i], tol), fx->name);
            if (!ustt_near(m.faces[i].trimmed_area_mm2, fx->area[i], tol)) {
                ustt_printf("%s face %u: %.12g, want %.12g\n", fx->name, i,
                            m.faces[i].trimmed_area_mm2, fx->area[i]);
            }
        }
    }
    if (found == 0) {
        SKIP("fixtures/step is absent (no file system on this target)");
    }
}

/* The bracket's faces name the EDGE_CURVEs they share: flange and bend one, bend and leg
 * another, so the stitcher can join them. */
void test_step_fixtures_shared_edges(ustt *t)
{
    ust_step doc;
    ust_step_model m;
    unsigned shared = 0, a, b, i, j;
    ust_status st = load_model(t, "bracket.stp", &doc, &m);
    if (st == UST_EIO) {
        SKIP("fixtures/step is absent (no file system on this target)");
    }
    CHECK_OK(st);
    CHECK(m.face_count == 3);
    for (a = 0; a < 3; a++) {
        for (b = a + 1; b < 3; b++) {
            const ust_face_loop *la = &m.faces[a].loops[0], *lb = &m.faces[b].loops[0];
            for (i = 0; i < la->segment_count; i++) {
                for (j = 0; j < lb->segment_count; j++) {
                    if (la->segments[i].edge == lb->segments[j].edge) {
                        shared++;
                        /* loops run counter-clockwise in (u, v), so about the face normal
                         * unless the face is reversed; faces of a consistently oriented
                         * shell run along a shared edge in opposite directions */
                        CHECK((la->segments[i].reversed != lb->segments[j].reversed) ==
                              (m.faces[a].reversed == m.faces[b].reversed));
                    }
                }
            }
        }
    }
    CHECK(shared == 2);
}

/* Whether `s` holds `w` (by hand: the bare RISC-V target's <string.h> is small). */
static int holds(const char *s, const char *w)
{
    size_t n = strlen(w);
    for (; *s != '\0'; s++) {
        if (strncmp(s, w, n) == 0) {
            return 1;
        }
    }
    return 0;
}

/* OFFSET_SURFACEs: of a cylinder, exact (an elementary cylinder of radius R + d); of the
 * same quarter as a rational B-spline, the bilinear approximation, its deviation recorded
 * and its area within that deviation's share; refused, with the reason, where the offset
 * by -5 mm of radius 3 mm passes the axis (both kinds). */
void test_step_fixtures_offset(ustt *t)
{
    ust_step doc;
    ust_step_model m;
    const double want = 302 * PI / 2 * 400;
    ust_arena_mark m0 = ust_arena_save(&t->out);
    ust_status st = load_model(t, "offset.stp", &doc, &m);
    if (st == UST_EIO) {
        SKIP("fixtures/step is absent (no file system on this target)");
    }
    if (st == UST_ENOMEM) {
        SKIP("the offset's 129 x 129 grid does not fit this target's arena");
    }
    CHECK(st == UST_OK);
    if (st != UST_OK) {
        return;
    }
    CHECK(m.face_count == 2 && m.usable == 2);
    if (m.face_count == 2 && m.usable == 2) {
        const ust_face *ex = &m.faces[0], *ap = &m.faces[1];
        CHECK(ex->kind == UST_FACE_OFFSET && ap->kind == UST_FACE_OFFSET);
        CHECK(ustt_near(ex->trimmed_area_mm2, want, want * USTT_TOL_REL * 10));
        CHECK(ex->max_projection_mm < 1e-6 * 302);
        /* the grid's chords cut the arc by at most the deviation recorded (and it is not
         * zero: the grid is an approximation) */
        CHECK(ap->max_projection_mm > 0 && ap->max_projection_mm <= 0.05);
        CHECK(ustt_near(ap->trimmed_area_mm2, want, want * ap->max_projection_mm / 302 * 2));
        CHECK(ap->trimmed_area_mm2 < want); /* inscribed */
        if (ustt_verbose()) {
            ustt_printf("offset: exact %.9g, approximated %.9g (want %.9g), deviation %.3g mm\n",
                    ex->trimmed_area_mm2, ap->trimmed_area_mm2, want, ap->max_projection_mm);
        }
    }
    ust_arena_restore(&t->out, m0);
    st = load_model(t, "offset_refused.stp", &doc, &m);
    CHECK(st == UST_OK);
    if (st == UST_OK) {
        CHECK(m.face_count == 2 && m.usable == 0);
        if (m.face_count == 2) {
            CHECK(m.faces[0].status == UST_EDEGEN && m.faces[1].status == UST_EDEGEN);
            CHECK(holds(m.faces[0].reason, "radius"));
            CHECK(holds(m.faces[1].reason, "folds over"));
            CHECK(m.faces[0].kind == UST_FACE_OFFSET && m.faces[1].kind == UST_FACE_OFFSET);
        }
    }
    ust_arena_restore(&t->out, m0);
}
