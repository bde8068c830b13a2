/* The `unstamp info` listing of an IGES file, for the commands that embed it (report).
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_CLI_INFO_H
#define UST_CLI_INFO_H

#include "cli.h"

/* Writes exactly what `unstamp info --json` prints for document `doc` read from `path`
 * (one JSON object and a newline; keys in the README, "IGES input and output"). */
void cli_info_json(cli_env *env, cli_file *f, const char *path, const ust_iges *doc);

#endif /* UST_CLI_INFO_H */
