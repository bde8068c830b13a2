/* STEP files in the command-line tool: `unstamp info` on an ISO 10303-21 file.
 * SPDX-License-Identifier: MIT
 */
#include <stdio.h>
#include <string.h>
#include "cli_step.h"

static void json_str_or_null(cli_file *f, const char *s)
{
    if (s != NULL && s[0] != '\0') {
        cli_json_str(f, s);
    } else {
        cli_file_printf(f, "null");
    }
}

static void json_step_diag(cli_file *f, const ust_diag *d)
{
    cli_file_printf(f, "{\"line\": %u, \"col\": %u, \"step_id\": %u, \"message\": ",
                    (unsigned)d->line, (unsigned)d->col, (unsigned)d->entity);
    cli_json_str(f, d->msg);
    cli_file_printf(f, "}");
}

static void print_json(cli_file *f, const char *path, const ust_step *doc,
                       const ust_step_model *m)
{
    const ust_step_header *h = &doc->header;
    uint32_t k;
    cli_file_printf(f, "{\n  \"file\": ");
    cli_json_str(f, path);
    cli_file_printf(f, ",\n  \"format\": \"step\",\n  \"originating_system\": ");
    json_str_or_null(f, h->originating_system);
    cli_file_printf(f, ",\n  \"preprocessor\": ");
    json_str_or_null(f, h->preprocessor_version);
    cli_file_printf(f, ",\n  \"schema\": ");
    json_str_or_null(f, h->schema);
    cli_file_printf(f, ",\n  \"file_name\": ");
    json_str_or_null(f, h->name);
    cli_file_printf(f, ",\n  \"time_stamp\": ");
    json_str_or_null(f, h->time_stamp);
    cli_file_printf(f, ",\n  \"description\": ");
    json_str_or_null(f, h->description);
    cli_file_printf(f, ",\n  \"units\": ");
    cli_json_str(f, m->units);
    cli_file_printf(f, ",\n  \"mm_per_unit\": ");
    cli_json_real(f, m->mm_per_unit);
    cli_file_printf(f, ",\n  \"instances\": %u,\n  \"products\": [", (unsigned)doc->instance_count);
    for (k = 0; k < m->product_count; k++) {
        cli_file_printf(f, "%s", k > 0 ? ", " : "");
        cli_json_str(f, m->products[k]);
    }
    cli_file_printf(f, "],\n  \"solids\": %u,\n  \"shells\": %u,\n  \"placements\": %u,\n",
                    (unsigned)m->solid_count, (unsigned)m->shell_count,
                    (unsigned)m->placed_count);
    cli_file_printf(f, "  \"pcurve_edges\": %u,\n  \"pcurve_max_dev_mm\": ",
                    (unsigned)m->pcurve_edges);
    if (m->pcurve_edges > 0) {
        cli_json_real(f, m->pcurve_max_dev_mm);
    } else {
        cli_file_printf(f, "null");
    }
    cli_file_printf(f, ",\n");
    cli_file_printf(f, "  \"face_count\": %u,\n  \"usable\": %u,\n  \"faces\": [",
                    (unsigned)m->face_count, (unsigned)m->usable);
    for (k = 0; k < m->face_count; k++) {
        const ust_face *fc = &m->faces[k];
        bool ok = fc->status == UST_OK;
        cli_file_printf(f, "%s\n    {\"step_id\": %u, \"de\": null, \"kind\": ", k > 0 ? "," : "",
                        (unsigned)fc->id);
        cli_json_str(f, ust_face_kind_name(fc->kind));
        cli_file_printf(f, ", \"surface_step_id\": %u, \"shell\": ", (unsigned)fc->surface_id);
        if (fc->shell != 0) {
            cli_file_printf(f, "%u", (unsigned)fc->shell);
        } else {
            cli_file_printf(f, "null");
        }
        cli_file_printf(f, ", \"reversed\": %s, \"loops\": ", fc->reversed ? "true" : "false");
        if (ok) {
            cli_file_printf(f, "%u, \"trimmed_area_mm2\": ", (unsigned)fc->loop_count);
            cli_json_real(f, fc->trimmed_area_mm2);
        } else {
            cli_file_printf(f, "null, \"trimmed_area_mm2\": null");
        }
        cli_file_printf(f, ", \"max_projection_mm\": ");
        if (fc->max_projection_mm >= 0) {
            cli_json_real(f, fc->max_projection_mm);
        } else {
            cli_file_printf(f, "null");
        }
        cli_file_printf(f, ", \"face_usable\": %s, \"face_reason\": ", ok ? "true" : "false");
        if (ok) {
            cli_file_printf(f, "null");
        } else {
            cli_json_str(f, fc->reason);
        }
        cli_file_printf(f, "}");
    }
    cli_file_printf(f, "%s],\n  \"warnings_total\": %u,\n  \"warnings\": [",
                    m->face_count > 0 ? "\n  " : "", (unsigned)doc->warnings_total);
    for (k = 0; k < doc->warning_count; k++) {
        cli_file_printf(f, "%s\n    ", k > 0 ? "," : "");
        json_step_diag(f, &doc->warnings[k]);
    }
    cli_file_printf(f, "%s]\n}\n", doc->warning_count > 0 ? "\n  " : "");
}

static void print_text(cli_file *f, const char *path, const ust_step *doc,
                       const ust_step_model *m)
{
    const ust_step_header *h = &doc->header;
    uint32_t k;
    double total = 0;
    cli_file_printf(f, "file:         %s (STEP, ISO 10303-21)\n", path);
    cli_file_printf(f, "system:       %s", h->originating_system[0] != '\0'
                                             ? h->originating_system : "(none)");
    if (h->preprocessor_version[0] != '\0') {
        cli_file_printf(f, " (preprocessor %s)", h->preprocessor_version);
    }
    cli_file_printf(f, "\nschema:       %s\n", h->schema[0] != '\0' ? h->schema : "(none)");
    cli_file_printf(f, "file name:    %s; %s\n", h->name[0] != '\0' ? h->name : "(none)",
                    h->time_stamp[0] != '\0' ? h->time_stamp : "(no time stamp)");
    cli_file_printf(f, "units:        %s, %.17g mm per unit\n", m->units, m->mm_per_unit);
    cli_file_printf(f, "products:     %u:", (unsigned)m->product_count);
    for (k = 0; k < m->product_count; k++) {
        cli_file_printf(f, "%s %s", k > 0 ? "," : "", m->products[k][0] != '\0'
                                                          ? m->products[k] : "(unnamed)");
    }
    cli_file_printf(f, "\ninstances:    %u; %u solids, %u shells, %u placements\n",
                    (unsigned)doc->instance_count, (unsigned)m->solid_count,
                    (unsigned)m->shell_count, (unsigned)m->placed_count);
    if (m->pcurve_edges > 0) {
        cli_file_printf(f, "pcurves:      %u loop segments from PCURVEs (largest distance "
                           "from the 3D edges %.3g mm)\n",
                        (unsigned)m->pcurve_edges, m->pcurve_max_dev_mm);
    }
    cli_file_printf(f, "faces:        %u (%u usable)\n", (unsigned)m->face_count,
                    (unsigned)m->usable);
    cli_file_printf(f, "  %-8s %-10s %-9s %5s %16s %11s  %s\n", "#id", "kind", "surface",
                    "loops", "area mm2", "dev mm", "status");
    for (k = 0; k < m->face_count; k++) {
        const ust_face *fc = &m->faces[k];
        char id[16], sid[16];
        snprintf(id, sizeof id, "#%u", (unsigned)fc->id);
        snprintf(sid, sizeof sid, "#%u", (unsigned)fc->surface_id);
        if (fc->status == UST_OK) {
            total += fc->trimmed_area_mm2;
            cli_file_printf(f, "  %-8s %-10s %-9s %5u %16.6f %11.3g  ok%s\n", id,
                            ust_face_kind_name(fc->kind), sid, (unsigned)fc->loop_count,
                            fc->trimmed_area_mm2, fc->max_projection_mm,
                            fc->reversed ? " (reversed)" : "");
        } else {
            cli_file_printf(f, "  %-8s %-10s %-9s %5s %16s %11s  unusable: %s\n", id,
                            ust_face_kind_name(fc->kind), sid, "-", "-", "-", fc->reason);
        }
    }
    cli_file_printf(f, "usable area:  %.6f mm2\n", total);
    if (doc->warnings_total > 0) {
        cli_file_printf(f, "warnings:     %u\n", (unsigned)doc->warnings_total);
        for (k = 0; k < doc->warning_count; k++) {
            cli_file_printf(f, "  line %u: %s\n", (unsigned)doc->warnings[k].line,
                            doc->warnings[k].msg);
        }
    }
}

/* Parses the text and builds its faces; prints the error (and the arena hint) and
 * returns the status on failure, diag in *d. */
static ust_status read_step(cli_env *env, const char *path, const char *text, size_t len,
                            ust_step *doc, ust_step_model *m, ust_diag *d)
{
    ust_status st = ust_step_parse(text, len, doc, &env->out, &env->scratch, d);
    if (st == UST_OK) {
        st = ust_step_faces(doc, m, &env->out, &env->scratch, d);
    }
    if (st != UST_OK) {
        cli_error_read(env, path, st, d);
    }
    return st;
}

int cli_step_info(cli_env *env, const char *path, const char *text, size_t len, int json,
                  const char *outp)
{
    ust_step doc;
    ust_step_model m;
    ust_diag d;
    ust_status st;
    cli_file f;
    st = read_step(env, path, text, len, &doc, &m, &d);
    if (st != UST_OK) {
        if (json && strcmp(outp, "-") == 0) {
            cli_file_open(&f, outp);
            cli_file_printf(&f, "{\n  \"file\": ");
            cli_json_str(&f, path);
            cli_file_printf(&f, ",\n  \"format\": \"step\",\n  \"error\": ");
            json_step_diag(&f, &d);
            cli_file_printf(&f, "\n}\n");
            (void)cli_file_commit(&f);
        }
        return CLI_FAIL;
    }
    cli_file_open(&f, outp);
    if (json) {
        print_json(&f, path, &doc, &m);
    } else {
        print_text(&f, path, &doc, &m);
    }
    return cli_file_commit(&f);
}

int cli_step_load_part(cli_env *env, const char *path, const char *text, size_t len,
                       long id, cli_part *part)
{
    ust_step doc;
    ust_step_model m;
    ust_diag d;
    const ust_face *pick = NULL;
    uint32_t k;
    if (read_step(env, path, text, len, &doc, &m, &d) != UST_OK) {
        return CLI_FAIL;
    }
    if (id > 0) {
        for (k = 0; k < m.face_count && pick == NULL; k++) {
            if ((long)m.faces[k].id == id) {
                pick = &m.faces[k];
            }
        }
        if (pick == NULL) {
            cli_error("%s: #%ld is not a face of the file ('unstamp info %s' lists them)", path,
                      id, path);
            return CLI_FAIL;
        }
        if (pick->status != UST_OK) {
            cli_error("%s: face #%ld is not usable: %s", path, id, pick->reason);
            return CLI_FAIL;
        }
        snprintf(part->why, sizeof part->why, "asked for with --surface #%ld", id);
    } else {
        for (k = 0; k < m.face_count; k++) {
            const ust_face *f = &m.faces[k];
            if (f->status == UST_OK &&
                (pick == NULL || f->trimmed_area_mm2 > pick->trimmed_area_mm2)) {
                pick = f;
            }
        }
        if (pick == NULL) {
            cli_error("%s: no usable face among %u ('unstamp info %s' says why)", path,
                      (unsigned)m.face_count, path);
            return CLI_FAIL;
        }
        snprintf(part->why, sizeof part->why,
                 "the largest of %u usable faces (trimmed area %.6g mm^2), STEP #%u",
                 (unsigned)m.usable, pick->trimmed_area_mm2, (unsigned)pick->id);
    }
    part->surface = pick->surface;
    part->de = pick->id;
    part->entity_type = 0;
    snprintf(part->units, sizeof part->units, "%s", m.units);
    snprintf(part->system, sizeof part->system, "%s", doc.header.originating_system);
    part->surface_count = m.face_count;
    part->doc = NULL;
    return CLI_OK;
}
