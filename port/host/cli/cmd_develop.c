/* unstamp develop: the flat blank of a part (constant area transformation).
 * SPDX-License-Identifier: MIT
 */
#include <string.h>
#include "cli_develop.h"

static void help(FILE *f)
{
    fprintf(f, "usage: unstamp develop FILE.igs [options]\n"
               "       unstamp develop --grid-file GRID.txt [options]\n\n"
               "Develops the part surface onto the blank plane so that every triangle keeps\n"
               "its area (the constant area transformation) and prints the Table 1 report:\n"
               "3D and 2D area, their difference, time, start points and cases.\n\n"
               "options:\n");
    cli_develop_help(f, 1);
    fprintf(f, "\nEvery file is staged as F.tmp and all are renamed together at the end: a run\n"
               "that fails leaves none of them, and existing files keep their content.\n"
               "\nexit status: 0 success, 1 failure of the input or computation, 2 wrong "
               "usage\n");
}

int cli_cmd_develop(cli_env *env, int argc, char **argv)
{
    cli_develop_args a;
    cli_develop_stats st;
    const char *input = NULL;
    ust_grid g;
    ust_blank b;
    cli_file f;
    int i, r;
    cli_develop_args_init(&a);
    int dashdash = 0, dd;
    for (i = 1; i < argc; i++) {
        if ((dd = cli_dashdash("develop", argv, i, &dashdash, &input)) >= 0) {
            if (dd != 0) {
                return dd;
            }
            continue;
        }
        if (cli_flag(argv, i, "--help") || cli_flag(argv, i, "-h")) {
            help(stdout);
            return CLI_OK;
        }
        r = cli_develop_parse_opt(argc, argv, &i, &a);
        if (r < 0) {
            fprintf(stderr, "see 'unstamp develop --help'\n");
            return CLI_USAGE;
        }
        if (r == 1) {
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return cli_usage_error("develop", "unknown option '%s'", argv[i]);
        }
        if (input != NULL) {
            return cli_usage_error("develop", "more than one input file ('%s', '%s')", input,
                                   argv[i]);
        }
        input = argv[i];
    }
    if (input == NULL && a.grid_file == NULL) {
        return cli_usage_error("develop", "give FILE.igs or --grid-file F");
    }
    if (input != NULL && a.grid_file != NULL) {
        return cli_usage_error("develop", "give FILE.igs or --grid-file F, not both");
    }
    if (a.grid_file != NULL && a.no_transform) {
        return cli_usage_error("develop", "--no-transform applies to IGES input, not to "
                                          "--grid-file");
    }
    if (cli_develop_check_outputs("develop", &a, a.json) != 0) {
        return CLI_USAGE;
    }
    if (cli_develop_load(env, &a, input, &g) != 0) {
        return CLI_FAIL;
    }
    cli_progress(env, "developing %u x %u grid (%s method)", (unsigned)g.m, (unsigned)g.n,
                 ust_develop_method_name(a.opts.method));
    a.input = input != NULL ? input : a.grid_file;
    if (cli_develop_run(env, &a, &g, &b, &st) != 0) {
        return CLI_FAIL;
    }
    if (cli_develop_outputs(env, &a, &b) != 0) {
        return CLI_FAIL;
    }
    /* A file written to standard output is the only thing there; the report then goes to
     * standard error so pipelines stay clean. */
    {
        int stdout_taken = (a.svg != NULL && strcmp(a.svg, "-") == 0) ||
                           (a.dxf != NULL && strcmp(a.dxf, "-") == 0) ||
                           (a.csv != NULL && strcmp(a.csv, "-") == 0) ||
                           (a.iges != NULL && strcmp(a.iges, "-") == 0);
        if (stdout_taken && !a.json) {
            cli_file_open(&f, "-");
            cli_develop_report(&f, &g, &b, &st);
            fwrite(f.data, 1, f.len, stderr);
            cli_file_abort(&f);
            return CLI_OK;
        }
    }
    cli_file_open(&f, "-");
    if (a.json) {
        cli_develop_json(&f, &g, &b, &st);
        cli_file_printf(&f, "\n");
    } else {
        cli_develop_report(&f, &g, &b, &st);
    }
    return cli_file_commit(&f);
}
