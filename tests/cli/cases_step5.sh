# STEP OFFSET_SURFACEs (issue 20): `unstamp info` on the generated offset fixtures, and
# the refusal of self-intersecting offsets with their reason. Sourced by tests/cli/run.sh.
# SPDX-License-Identifier: MIT

if want step5; then
    begin "step5: info --json offset.stp (exact and approximated offsets)"
    ust info --json "fixtures/step/offset.stp"
    rc_is 0 && json_ok "$T/out" format='"step"' face_count=2 usable=2 \
        faces.*.kind='"offset"' faces.*.face_usable=true \
        faces.0.trimmed_area_mm2'>'189752.19 faces.0.trimmed_area_mm2'<'189752.20 \
        faces.1.trimmed_area_mm2'>'189745 faces.1.trimmed_area_mm2'<'189752.2 \
        faces.1.max_projection_mm'>'0 faces.1.max_projection_mm'<'0.05

    begin "step5: info offset_refused.stp names why each offset is refused"
    ust info "fixtures/step/offset_refused.stp"
    rc_is 0 && out_has 'faces: +2 \(0 usable\)' && out_has "takes the cylinder's radius 3 mm" &&
        out_has 'folds over' && out_has 'intersects itself'

    begin "step5: info --json plate.stp has no PCURVE segments"
    ust info --json "fixtures/step/plate.stp"
    rc_is 0 && json_ok "$T/out" pcurve_edges=0 pcurve_max_dev_mm:null

    if [ -f ../shared/step/rhino_splinecage.stp ]; then
        begin "step5: the Rhino cage's loops come from its PCURVEs"
        ust info --json ../shared/step/rhino_splinecage.stp
        rc_is 0 && json_ok "$T/out" pcurve_edges'>'11 pcurve_max_dev_mm'<'0.001 usable=4
    else
        skip step5-shared-step-absent
    fi
fi
