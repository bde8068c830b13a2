/* The STEP reader on files exported by other CAD systems (../shared/step, not copied
 * into the project; skipped when absent).
 * SPDX-License-Identifier: MIT
 */
#include <string.h>
#include "test.h"
#include "unstamp.h"

#ifdef UST_REAL_FLOAT
#define AREA_FORM_TOL 1e-4 /* the closed-form plane and cylinder areas against the integral */
#else
#define AREA_FORM_TOL 1e-9
#endif

typedef struct shared_step {
    const char *name;
    unsigned faces;      /* distinct ADVANCED_FACEs, as ../shared/step/README.md counts */
    const char *units;
    unsigned min_usable; /* faces usable at least (distinct ids): all of them */
    unsigned placed;     /* faces of all placed instances (as OpenCascade 7.6 finds them) */
} shared_step;

static const shared_step files[] = {
    {"sw2016_ender3_enclosure_top.stp", 112, "MM", 112, 112},
    {"sw2018_base_interface_ap203_in.stp", 30, "INCH", 30, 30},
    {"catiav5r13_as1_l-bracket.stp", 16, "MM", 16, 16},
    {"nx9_face_recognition_part.stp", 23, "MM", 23, 23},
    {"proe2008_as1_ap203e2_in.stp", 53, "INCH", 53, 160},
    {"inventor2017_bracket.stp", 40, "MM", 40, 40},
    {"fusion_bakeneko60_plate.stp", 606, "MM", 606, 606},
    {"onshape_frc_plate_m.stp", 19, "M", 19, 19},
    {"solidedge_welding_part3.stp", 56, "MM", 56, 56},
    {"rhino_splinecage.stp", 4, "MM", 4, 4},
    {"ug18_c2_face_in.stp", 1, "INCH", 1, 1},
};

static const char *load(ustt *t, const char *name, size_t *len)
{
    char path[256];
    size_t n = strlen(name);
    memcpy(path, "../shared/step/", 15);
    memcpy(path + 15, name, n + 1);
    return ustt_load(t, path, len);
}

/* Distinct face ids among faces[0..n-1] (placed instances repeat ids), and how many of
 * them are usable. */
static void distinct(const ust_step_model *m, unsigned *all, unsigned *usable)
{
    uint32_t i, j;
    *all = *usable = 0;
    for (i = 0; i < m->face_count; i++) {
        for (j = 0; j < i && m->faces[j].id != m->faces[i].id; j++) {
        }
        if (j == i) {
            (*all)++;
            *usable += m->faces[i].status == UST_OK;
        }
    }
}

void test_step_shared_every_file(ustt *t)
{
    size_t k;
    int found = 0, too_big = 0;
#ifdef USTT_SLOW_TARGET
    SKIP("minutes in the soft-double Cortex-M4 emulation: run on the host and the other targets");
#endif
    for (k = 0; k < sizeof files / sizeof files[0]; k++) {
        const shared_step *f = &files[k];
        ust_arena_mark m0 = ust_arena_save(&t->out);
        size_t len;
        const char *text = load(t, f->name, &len);
        ust_step doc;
        ust_step_model m;
        ust_diag d;
        ust_status st;
        unsigned all, usable;
        uint32_t i;
        if (text == NULL) {
            continue;
        }
        found++;
        CHECK_MSG(ust_step_detect(text, len), f->name);
        st = ust_step_parse(text, len, &doc, &t->out, &t->scratch, &d);
        if (st == UST_OK) {
            st = ust_step_faces(&doc, &m, &t->out, &t->scratch, &d);
        }
        if (st == UST_ENOMEM) {
            too_big++;
            ust_arena_restore(&t->out, m0);
            continue;
        }
        CHECK_MSG(st == UST_OK, f->name);
        if (st != UST_OK) {
            ustt_printf("%s: line %u #%u: %s\n", f->name, (unsigned)d.line,
                        (unsigned)d.entity, d.msg);
            ust_arena_restore(&t->out, m0);
            continue;
        }
        CHECK_MSG(doc.dangling == 0, f->name);
        /* the Rhino cage's B-spline faces have PCURVEs (on the surface: the 3D edges
         * within rounding); the other files have none */
        if (strcmp(f->name, "rhino_splinecage.stp") == 0) {
            CHECK_MSG(m.pcurve_edges >= 12 && m.pcurve_max_dev_mm >= 0 &&
                          m.pcurve_max_dev_mm < 1e-3,
                      f->name);
        } else {
            CHECK_MSG(m.pcurve_edges == 0 && m.pcurve_max_dev_mm < 0, f->name);
        }
        CHECK_MSG(strcmp(m.units, f->units) == 0, f->name);
        distinct(&m, &all, &usable);
        CHECK_MSG(all == f->faces, f->name);
        CHECK_MSG(m.face_count == f->placed, f->name); /* each placed instance once */
#ifdef UST_REAL_FLOAT
        /* a few small faces' area integrals do not converge in float (ust_face_area) */
        CHECK_MSG(usable * 100u >= f->min_usable * 98u, f->name);
#else
        CHECK_MSG(usable >= f->min_usable, f->name);
#endif
        for (i = 0; i < m.face_count; i++) {
            const ust_face *fc = &m.faces[i];
            if (fc->status == UST_OK) {
                CHECK_MSG(fc->trimmed_area_mm2 > 0, f->name);
                CHECK_MSG(fc->loop_count > 0, f->name);
                CHECK_MSG(fc->max_projection_mm >= 0 && fc->max_projection_mm < 0.01, f->name);
                if ((fc->kind == UST_FACE_PLANE || fc->kind == UST_FACE_CYLINDER) &&
                    (i % 8u == 0 || m.face_count < 200)) {
                    /* the closed form of the reader against the general Green integral */
                    double a = -1;
                    if (ust_face_area(fc, 0, &a, NULL) == UST_OK) {
                        double e = a - fc->trimmed_area_mm2;
                        CHECK_MSG((e < 0 ? -e : e) <= AREA_FORM_TOL * a, f->name);
                    }
                }
            } else {
                CHECK_MSG(fc->reason[0] != '\0', f->name); /* unusable, with a reason */
            }
        }
        if (ustt_verbose()) {
            ustt_printf("  %s: %u faces (%u distinct, %u usable), %s\n", f->name,
                        (unsigned)m.face_count, all, usable, m.units);
        }
        ust_arena_restore(&t->out, m0);
    }
    if (found == 0) {
        SKIP("../shared/step is absent");
    }
    if (too_big == found) {
        SKIP("no file of ../shared/step fits this target's arena");
    }
}

/* The defective file: a clear error on its first broken record (line 12, #2). */
void test_step_shared_bad_file(ustt *t)
{
    size_t len;
    const char *text = load(t, "BAD_occt70_bug32314_corrupted.stp", &len);
    ust_step doc;
    ust_diag d;
    size_t used;
    if (text == NULL) {
        SKIP("../shared/step is absent");
    }
    used = t->out.used;
    if (ust_step_out_size(len) > ust_arena_remaining(&t->out)) {
        SKIP("the file does not fit this target's arena");
    }
    CHECK(ust_step_parse(text, len, &doc, &t->out, &t->scratch, &d) == UST_EPARSE);
    CHECK(d.line == 12 && d.entity == 2);
    CHECK(strstr(d.msg, "expected") != NULL);
    CHECK(t->out.used == used);
}
