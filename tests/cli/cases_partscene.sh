# CLI cases of `unstamp render` and `unstamp animate` on whole parts (issue 15 item 5): an
# IGES file of several or trimmed faces, a sheet solid and a mesh file are drawn as the
# whole part's mesh (every view), the holes show, one surface keeps its grid. Sourced by
# tests/cli/run.sh.
# SPDX-License-Identifier: MIT
# shellcheck shell=sh

if want partscene && have render; then
    PSC=$T/partscene
    # Whole parts take more arena than the 16 MiB a sanitizer run gives (sheet_hole.igs
    # about 20 MB to mesh): the cases ask for their own.
    PSA="--arena-bytes 268435456"
    mkdir -p "$PSC"

    # enclosed.py PPM MODE N: at least N background regions enclosed by the drawing (holes
    # that show): MODE blank counts inside the blank's fill colour, part inside anything
    # not white. Regions of fewer than 12 pixels (antialiasing specks) are not counted.
    cat >"$PSC/enclosed.py" <<'PYEOF'
import sys
d = open(sys.argv[1], "rb").read()
parts = d.split(b"\n", 3)
w, h = map(int, parts[1].split())
px = parts[3]
mode, want = sys.argv[2], int(sys.argv[3])
def at(x, y):
    i = 3 * (y * w + x)
    return px[i], px[i + 1], px[i + 2]
if mode == "blank":
    ink = lambda c: c == (250, 236, 196)
else:
    ink = lambda c: c != (255, 255, 255)
# The drawing's box: the ink between the title (top 24 rows) and the notes (bottom 40).
xs = []
ys = []
for y in range(24, h - 40):
    for x in range(w):
        if ink(at(x, y)):
            xs.append(x)
            ys.append(y)
if not xs:
    print("nothing drawn")
    sys.exit()
x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
white = lambda x, y: at(x, y) == (255, 255, 255)
seen = set()
holes = 0
for sy in range(y0, y1 + 1):
    for sx in range(x0, x1 + 1):
        if (sx, sy) in seen or not white(sx, sy):
            continue
        stack = [(sx, sy)]
        seen.add((sx, sy))
        n = 0
        edge = False
        while stack:
            x, y = stack.pop()
            n += 1
            if x in (x0, x1) or y in (y0, y1):
                edge = True
            for q in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
                if x0 <= q[0] <= x1 and y0 <= q[1] <= y1 and q not in seen and white(*q):
                    seen.add(q)
                    stack.append(q)
        if not edge and n >= 12:
            holes += 1
print("ok" if holes >= want else "%d holes show, expected at least %d" % (holes, want))
PYEOF

    for v in part blank strain fld gauss dieset forming; do
        begin "partscene: render --view $v of a trimmed part with a hole draws the whole part"
        ust $PSA render "$FIX/sheet_hole.igs" --view $v --size 320x240 --out "$PSC/sh_$v.png"
        rc_is 0 && is_png "$PSC/sh_$v.png" 320 240 && err_has 'whole part, [0-9]+ triangles' &&
            no_tmp "$PSC"
    done

    begin "partscene: render --view strain --field zone and --smooth on a whole part"
    ust $PSA --quiet render "$FIX/sheet_hole.igs" --view strain --field zone --size 320x240 \
        --out "$PSC/sh_zone.png"
    rc_is 0 && is_png "$PSC/sh_zone.png" 320 240 &&
        ust $PSA --quiet render "$FIX/sheet_hole.igs" --view strain --field thinning --smooth \
            --on blank --size 320x240 --out "$PSC/sh_thin.png"
    rc_is 0 && is_png "$PSC/sh_thin.png" 320 240

    cp "$PSC/enclosed.py" "$T/py_$$.py"
    ust $PSA --quiet render "$FIX/sheet_hole.igs" --view blank --size 400x300 --out "$PSC/sh_blank.ppm"
    py_case "partscene: the blank of sheet_hole.igs shows its hole" "$PSC/sh_blank.ppm" blank 1
    ust $PSA --quiet render "$FIX/sheet_hole.igs" --view part --size 400x300 --out "$PSC/sh_part.ppm"
    py_case "partscene: the part view of sheet_hole.igs shows its hole" "$PSC/sh_part.ppm" part 1
    ust $PSA --quiet render "$FIX/dome_panel.igs" --view blank --footprint none --size 400x300 \
        --out "$PSC/dp_blank.ppm"
    py_case "partscene: the blank of dome_panel.igs shows the apex hole and the bolt hole" \
        "$PSC/dp_blank.ppm" blank 2
    ust $PSA --quiet render "$FIX/dome_panel.igs" --view part --size 400x300 --out "$PSC/dp_part.ppm"
    py_case "partscene: the part view of dome_panel.igs shows both holes" \
        "$PSC/dp_part.ppm" part 2

    begin "partscene: the blank over its footprint is not covered by it"
    ust $PSA --quiet render "$FIX/dome_panel.igs" --view blank --size 400x300 --out "$PSC/dp_over.ppm"
    rc_is 0 && live && {
        _fill=$(od -An -v -tu1 -j15 "$PSC/dp_over.ppm" | tr -s ' ' '\n' | grep -v '^$' |
            paste - - - | grep -c '^250	236	196$')
        [ "$_fill" -gt 40000 ] || no "only $_fill pixels of the blank's colour"
    }

    begin "partscene: the part view's note counts the mesh's triangles, not a grid"
    ust $PSA render "$FIX/dome_panel.igs" --view part --size 320x240 --out "$PSC/dp_part.png"
    rc_is 0 && err_has 'whole part, [0-9]+ triangles' && err_lacks 'grid'

    begin "partscene: render of an STL written by unstamp mesh --out"
    ust $PSA --quiet mesh "$FIX/dome_panel.igs" --out "$PSC/dome.stl"
    rc_is 0 && ust $PSA render "$PSC/dome.stl" --view strain --field zone --size 320x240 \
        --out "$PSC/stl_zone.png"
    rc_is 0 && is_png "$PSC/stl_zone.png" 320 240 && err_has 'whole part'
    for v in part blank dieset forming gauss; do
        begin "partscene: render --view $v of the STL"
        ust $PSA --quiet render "$PSC/dome.stl" --view $v --size 200x150 --out "$PSC/stl_$v.png"
        rc_is 0 && is_png "$PSC/stl_$v.png" 200 150
    done

    begin "partscene: --surface DE keeps the grid path (one face on its grid)"
    ust $PSA render "$FIX/dome_panel.igs" --surface 27 --view part --size 200x150 --grid 20x20 \
        --out "$PSC/dp_27.png"
    rc_is 0 && is_png "$PSC/dp_27.png" 200 150 && err_lacks 'whole part'

    begin "partscene: a file of one untrimmed surface keeps the grid path"
    ust $PSA render "$FIX/hood.igs" --view part --size 200x150 --grid 20x20 --out "$PSC/hood.png"
    rc_is 0 && err_lacks 'whole part'

    begin "partscene: --side applies to a whole part, not with --surface"
    ust $PSA render "$FIX/dome_panel.igs" --surface 27 --side outer --view part --out "$PSC/x.png"
    usage_checks && err_has 'surface' && file_absent "$PSC/x.png"

    begin "partscene: --method thesis on a whole part is refused (exit 2)"
    ust $PSA render "$FIX/dome_panel.igs" --view blank --method thesis --out "$PSC/x.png"
    usage_checks && err_has 'whole part' && file_absent "$PSC/x.png"

    begin "partscene: render --view forming --start thesis on a whole part is refused (exit 2)"
    ust $PSA render "$FIX/dome_panel.igs" --view forming --start thesis --out "$PSC/x.png"
    usage_checks && err_has 'start thesis' && file_absent "$PSC/x.png"

    begin "partscene: the forming view of a whole part moves the sheet with --w"
    ust $PSA --quiet render "$FIX/sheet_hole.igs" --view forming --w 0 --size 200x150 \
        --out "$PSC/f0.ppm"
    rc_is 0 && ust $PSA --quiet render "$FIX/sheet_hole.igs" --view forming --w 1 --size 200x150 \
        --out "$PSC/f1.ppm"
    rc_is 0 && live && cmp -s "$PSC/f0.ppm" "$PSC/f1.ppm" && no "--w 0 and --w 1 draw the same"
fi

if want partscene && have animate; then
    PSA="--arena-bytes 268435456"
    begin "partscene: animate a whole part: frames and the GIF"
    rm -rf "$T/partscene/anim"
    ust $PSA animate "$FIX/dome_panel.igs" --frames 3 --size 160x120 --out "$T/partscene/anim"
    rc_is 0 && is_png "$T/partscene/anim/frame_0000.png" 160 120 &&
        is_png "$T/partscene/anim/frame_0002.png" 160 120 &&
        [ -s "$T/partscene/anim/forming.gif" ] || no "no GIF"
    live && cmp -s "$T/partscene/anim/frame_0000.png" "$T/partscene/anim/frame_0002.png" &&
        no "the first and last frames are the same"

    begin "partscene: animate a whole part --start flat"
    rm -rf "$T/partscene/flat"
    ust $PSA --quiet animate "$FIX/sheet_hole.igs" --frames 2 --start flat --size 160x120 \
        --frames-only --out "$T/partscene/flat"
    rc_is 0 && is_png "$T/partscene/flat/frame_0001.png" 160 120

    begin "partscene: animate --start thesis on a whole part is refused, nothing written"
    rm -rf "$T/partscene/th"
    ust $PSA animate "$FIX/dome_panel.igs" --frames 3 --start thesis --out "$T/partscene/th"
    usage_checks && err_has 'whole part' && file_absent "$T/partscene/th"

    begin "partscene: animate an STL"
    rm -rf "$T/partscene/stl"
    ust $PSA --quiet animate "$T/partscene/dome.stl" --frames 2 --size 160x120 --gif-only \
        --out "$T/partscene/stl"
    rc_is 0 && [ -s "$T/partscene/stl/forming.gif" ] || no "no GIF of the STL"
fi
