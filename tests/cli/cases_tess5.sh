# CLI cases of the tessellation of ruled faces in rows on their rulings (helper tess5): the
# generated sheet solids' bends mesh as developable polyhedra, so the mid surface develops
# with (near) zero strain. Sourced by tests/cli/run.sh.
# SPDX-License-Identifier: MIT

if want tess5; then
    # The sheets mesh to 30-130 MB of arena, above the sanitizer run's 16 MiB default.
    # Before the rows on rulings: 2.6e-4 (L) and 2.8e-4 (hole); now 8.6e-7 and 1.1e-6.
    begin "tess5: the L bracket's mid surface develops with strain below 1e-5"
    ust strain --arena-bytes 268435456 fixtures/iges/sheet_l.igs --json --quiet
    rc_is 0 && json_ok "$T/out" 'equivalent.max<1e-5' 'major.max<1e-5' 'minor.min>-1e-5'
    begin "tess5: the bracket with a hole develops with strain below 1e-5"
    ust strain --arena-bytes 268435456 fixtures/iges/sheet_hole.igs --json --quiet
    rc_is 0 && json_ok "$T/out" 'equivalent.max<1e-5'
    begin "tess5: the L bracket stitches into one closed sheet solid"
    ust mesh --arena-bytes 268435456 fixtures/iges/sheet_l.igs --json --quiet
    rc_is 0 && json_ok "$T/out" components=1 non_manifold_edges=0 gaps=0 boundary_loops=0 \
        'max_chord_error_mm<0.050001'
fi

if want tess5; then
    # The sheets mesh to 30-130 MB of arena, above the sanitizer run's 16 MiB default.
    # At the 3-degree default the hat's 2 mm bends sample their loops finer than the
    # default weld (0.05 mm) near the corners and two points of one loop are welded into
    # one (0.28 at the defaults, the README's limits); a weld below the loop spacing
    # keeps the skin whole.
    begin "tess5: the hat section develops with strain below 1e-4 with --weld 0.02"
    ust strain --arena-bytes 268435456 fixtures/iges/sheet_hat.igs --weld 0.02 --json --quiet
    rc_is 0 && json_ok "$T/out" 'equivalent.max<1e-4'
    begin "tess5: the hat section's outer skin is one closed sheet side"
    ust mesh --arena-bytes 268435456 fixtures/iges/sheet_hat.igs --side outer --json --quiet
    rc_is 0 && json_ok "$T/out" components=1 boundary_loops=1 gaps=0 non_manifold_edges=0
fi
