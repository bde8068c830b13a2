/* The assessment (ust_assess.h) in words, for `unstamp visibility` and `unstamp report`.
 * SPDX-License-Identifier: MIT
 */
#ifndef UST_CLI_ASSESS_H
#define UST_CLI_ASSESS_H

#include "cli.h"

/* x, with values that print as zero at `prec` decimals returned as 0 (not -0.000). */
double cli_nz(double x, int prec);

/* "(x, y, z)" at `prec` decimals, with values that print as zero printed as 0. */
void cli_assess_dir(char *buf, size_t cap, ust_vec3 d, int prec);

/* The stamping verdict after "stampable": "yes, one stroke along (0.000, 0.000, 1.000)
 * or (0.000, 0.000, -1.000) from the other side, draft >= 10.00 deg", "no: ...". */
void cli_assess_stamp_text(const ust_assessment *a, char *buf, size_t cap);

/* Warning `w` of `a` in plain words. */
void cli_assess_warning_text(const ust_assessment *a, const ust_assess_warning *w, char *buf,
                             size_t cap);

/* cli_assess_warning_text for the mesh of a whole part: the advice that names the grid
 * (the per-triangle area error, the area the tessellation misses) names the mesh's
 * options (--edge, --tolerance) instead; every other warning as cli_assess_warning_text. */
void cli_assess_warning_text_mesh(const ust_assessment *a, const ust_assess_warning *w,
                                  char *buf, size_t cap);

/* The noise band and thinning beyond it, after "thinning": "none beyond the noise band of
 * +-2.55% (the area-conserving blank predicts shear, not thinning)" or "at most 3.1%
 * beyond the noise band of +-0.2%". */
void cli_assess_thinning_text(const ust_assessment *a, char *buf, size_t cap);

#endif /* UST_CLI_ASSESS_H */
