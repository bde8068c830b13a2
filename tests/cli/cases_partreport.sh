# shellcheck disable=SC2086
# CLI cases of `unstamp report` on whole parts (issue 15 items 2, 6, 7): an IGES part of
# trimmed faces, a sheet solid, a STEP file and a mesh file give one blank (holes
# included), one strain map, one verdict, a table of the faces, and every extreme named by
# its face; --surface DE and a file of one untrimmed surface keep the grid path. Sourced
# by tests/cli/run.sh.
# SPDX-License-Identifier: MIT

if want partreport && have report; then
    PR=$T/partreport
    mkdir -p "$PR"
    # The arena the whole parts need (the sanitizer run's default of 16 MiB is too small
    # for the dome panel's mesh; the test's own --arena-bytes comes last and wins).
    PR_ARENA="--arena-bytes 134217728"
    # The part keys of issue 15 and the keys every report.json has.
    PR_SPEC='unstamp:str part:obj blank:obj strain:obj visibility:obj punch_direction:vec3
pictures:arr verdict.stampable:bool verdict.formability:str verdict.reliable:bool
warnings:arr part.faces:int part.components:int part.thickness_mm:null|num
part.side:null|str part.bbox.min:vec3 part.size_mm:vec3 part.area_polyhedral:num
part.face_table:arr pictures_not_drawn:arr'

    begin "partreport: the dome panel (nine trimmed faces) is reported as one part"
    ust report $PR_ARENA "$FIX/dome_panel.igs" --out "$PR/dome" --size 64x64 --frames 0
    rc_is 0 && no_tmp "$PR/dome" && same_file "$T/out" "$PR/dome/report.txt"
    live && for _f in report.txt report.json report.html blank.dxf blank.svg blank.igs \
        blank.csv strain.vtk strain_blank.vtk triangles.csv vertices.csv part.png blank.png \
        strain_major.png strain_minor.png thinning.png zones.png fld.png gauss.png dieset.png; do
        [ -s "$PR/dome/$_f" ] || { no "no $_f in the report of a whole part"; break; }
    done
    begin "partreport: dome panel report.json: part faces, components, side, thickness, faces"
    # shellcheck disable=SC2086
    json_ok "$PR/dome/report.json" $PR_SPEC part.faces=9 part.components=1 part.side:null \
        part.thickness_mm:null part.source='"iges-faces"' part.face_table#9 \
        part.face_table.*.face:int part.face_table.*.kind:str part.face_table.*.area_mm2:num \
        part.face_table.*.triangles:int part.face_table.*.equivalent_max:num \
        part.face_table.*.equivalent_max_zone:str part.face_table.*.flc_ratio_max:num \
        part.face_table.*.worst_zone:str 'part.area_true>93000' blank.faces=9 blank.holes=2 \
        blank.components=1 blank.flipped_triangles=0 strain.worst.face:int \
        strain.equivalent.max_at.face:int visibility.worst_face:int visibility.part.faces=9 \
        verdict.stampable=true \
        part.de:null part.grid:null
    begin "partreport: dome panel report.txt: a face table, faces named, 79 columns, no -0"
    grep -q '^Faces (9: ' "$PR/dome/report.txt" &&
        grep -Eq '^    DE 27 +[a-z]+ +[0-9.]+ +[0-9]+ +[0-9.]+  [a-z_]+ +[0-9]+%$' \
            "$PR/dome/report.txt" &&
        grep -Eq '^    equivalent +[0-9.]+  DE [0-9]+ ' "$PR/dome/report.txt" &&
        grep -Eq '^  worst       triangle [0-9]+ on face DE [0-9]+: ' "$PR/dome/report.txt" &&
        grep -q '^  pieces      1 component, 2 holes' "$PR/dome/report.txt" &&
        grep -Eq '^    the smallest draft is on face DE [0-9]+' "$PR/dome/report.txt" ||
        no "report.txt lacks the face table or the faces of the extremes"
    live && awk 'length > 79 { print FILENAME ":" FNR ": " $0; exit 1 }' \
        "$PR/dome/report.txt" >"$T/long" || no "$(cat "$T/long")"
    live && grep -q -- '-0\.0*[^0-9]' "$PR/dome/report.txt" &&
        no "negative zero: $(grep -- '-0\.0*[^0-9]' "$PR/dome/report.txt" | head -n 1)"
    begin "partreport: every picture of the mesh is drawn (the strip layout too), none left out"
    json_ok "$PR/dome/report.json" pictures#10 pictures_not_drawn#0
    live && { is_png "$PR/dome/strip.png" 64 64 &&
        ! grep -q '^  not drawn' "$PR/dome/report.txt" &&
        ! grep -q 'Not drawn:' "$PR/dome/report.html" &&
        grep -q '<img src="zones.png"' "$PR/dome/report.html" &&
        grep -q '<img src="strip.png"' "$PR/dome/report.html" ||
        no "a picture of the whole part is missing or named as not drawn"; }
    begin "partreport: the forming sequence of a whole part is a GIF"
    ust report $PR_ARENA "$FIX/dome_panel.igs" --out "$PR/gif" --size 128x96 --frames 3 --quiet
    rc_is 0 && [ "$(head -c 6 "$PR/gif/forming.gif")" = GIF89a ] || no "no forming.gif"
    begin "partreport: dome panel report.html: the faces table, only files beside it"
    grep -q '<h2>Faces</h2>' "$PR/dome/report.html" &&
        grep -q '<td>DE 27</td>' "$PR/dome/report.html" || no "report.html has no faces table"
    grep -o '\(src\|href\)="[^"]*"' "$PR/dome/report.html" | sed 's/^[a-z]*="//; s/"$//' >"$T/refs"
    while IFS= read -r _ref; do
        case $_ref in
        *:* | /*) no "report.html refers to $_ref" ;;
        *) [ -f "$PR/dome/$_ref" ] || no "report.html refers to $_ref, which is not there" ;;
        esac
    done <"$T/refs"
    begin "partreport: the blank DXF has the outline and both holes on layers OUTLINE and HOLES"
    [ "$(grep -c '^POLYLINE' "$PR/dome/blank.dxf")" -eq 3 ] &&
        grep -q '^OUTLINE$' "$PR/dome/blank.dxf" && grep -q '^HOLES$' "$PR/dome/blank.dxf" &&
        head -n 1 "$PR/dome/blank.csv" | grep -q '^loop,component,hole,k,vertex,x,y$' ||
        no "blank.dxf / blank.csv lack the loops"
    begin "partreport: the tables have one row per triangle and per vertex, with the face"
    head -n 1 "$PR/dome/vertices.csv" |
        grep -q '^vertex,face,x,y,z,nx,ny,nz,blank_x,blank_y,major,minor,equivalent$' &&
        head -n 1 "$PR/dome/triangles.csv" | grep -q '^triangle,face,' &&
        grep -a -q 'SCALARS face_id int 1' "$PR/dome/strain.vtk" ||
        no "bad vertices.csv / triangles.csv / strain.vtk of a whole part"
    _nt=$(($(wc -l <"$PR/dome/triangles.csv") - 1))
    _nv=$(($(wc -l <"$PR/dome/vertices.csv") - 1))
    live && json_ok "$PR/dome/report.json" "part.triangles=$_nt" "part.vertices=$_nv"

    begin "partreport: a sheet solid: its mid skin, thickness and hole; t0 from the sheet"
    ust report $PR_ARENA "$FIX/sheet_hole.igs" --out "$PR/sheet" --size 64x64 --frames 0 --quiet
    rc_is 0 && grep -q '^  sheet       a sheet solid 2.000 mm thick: its mid skin' \
        "$PR/sheet/report.txt" && grep -q 't0 2.00 mm' "$PR/sheet/report.txt" ||
        no "report.txt does not give the sheet's side and thickness"
    live && grep -q 'misses' "$PR/sheet/report.txt" &&
        no "a skin's area compared with the whole solid's: $(grep misses "$PR/sheet/report.txt")"
    begin "partreport: sheet solid report.json"
    # shellcheck disable=SC2086
    json_ok "$PR/sheet/report.json" $PR_SPEC part.side='"mid"' 'part.thickness_mm>1.999' \
        'part.thickness_mm<2.001' blank.holes=1 'strain.equivalent.max<0.001' \
        part.area_true:null verdict.formability='"ok"'
    begin "partreport: --side outer reports the outer skin"
    ust report $PR_ARENA "$FIX/sheet_hole.igs" --side outer --out "$PR/sheet_o" --size 64x64 \
        --frames 0 --quiet
    rc_is 0 && json_ok "$PR/sheet_o/report.json" part.side='"outer"' part.thickness_mm:num

    begin "partreport: a STEP part names its faces by #id"
    ust report $PR_ARENA fixtures/step/bracket.stp --out "$PR/step" --size 64x64 --frames 0 --quiet
    rc_is 0 && grep -Eq '^    #[0-9]+ +cylinder ' "$PR/step/report.txt" ||
        no "report.txt of a STEP part lacks its faces"
    live && json_ok "$PR/step/report.json" part.faces=3 part.source='"step-faces"' \
        visibility.source='"step"' part.face_table#3 'part.face_table.1.area_mm2>314.1'

    begin "partreport: a mesh file from 'unstamp mesh --out' is one surface of triangles"
    ust mesh "$FIX/hood.igs" --grid 30x20 --out "$PR/hood.stl"
    ust report $PR_ARENA "$PR/hood.stl" --out "$PR/stl" --size 64x64 --frames 0 --quiet
    rc_is 0 && grep -q '^  none: a mesh file' "$PR/stl/report.txt" &&
        grep -Eq '^    major +[0-9.]+  triangle [0-9]+ ' "$PR/stl/report.txt" ||
        no "report.txt of a mesh file does not name triangles"
    live && json_ok "$PR/stl/report.json" part.faces=0 part.face_table#0 'part.source:str' \
        visibility.source='"mesh"' strain.worst.face:null

    begin "partreport: --surface DE of a part of faces is one surface on its grid"
    ust report $PR_ARENA "$FIX/dome_panel.igs" --surface 27 --grid 12x12 --out "$PR/surf" --size 64x64 \
        --frames 0 --quiet
    rc_is 0 && grep -q '^  surface     DE 27 (type 144): asked for with --surface 27' \
        "$PR/surf/report.txt" && grep -q '^  grid        12 x 12 vertices' "$PR/surf/report.txt" &&
        ! grep -q '^Faces' "$PR/surf/report.txt" || no "--surface did not keep the grid path"
    live && json_ok "$PR/surf/report.json" part.de=27 part.grid='[12, 12]' part.faces=1 \
        part.components=1 part.side:null part.thickness_mm:null part.count_u:int
    begin "partreport: a file of one untrimmed surface keeps the grid path (and its pictures)"
    ust report $PR_ARENA "$FIX/hood.igs" --grid 10x10 --out "$PR/hood" --size 64x64 --frames 0 --quiet
    rc_is 0 && [ -s "$PR/hood/part.png" ] && [ ! -e "$PR/hood/blank.csv" ] &&
        ! grep -q 'pictures_not_drawn' "$PR/hood/report.json" || no "the grid report changed"

    begin "partreport: a part that cannot develop (a closed box): exit 1, no folder"
    ust report $PR_ARENA "$FIX/brep_box.igs" --out "$PR/box" --size 64x64 --frames 0
    rc_is 1 && err_has "stage 'develop'" && err_has 'closed' && file_absent "$PR/box"
    begin "partreport: a part that cannot develop leaves an earlier report as it was"
    (cd "$PR/sheet" && cksum ./* >"$T/pr_old.sum")
    ust report $PR_ARENA "$FIX/brep_box.igs" --out "$PR/sheet" --size 64x64 --frames 0
    rc_is 1 && no_tmp "$PR/sheet" && (cd "$PR/sheet" && cksum ./* >"$T/pr_new.sum") &&
        cmp -s "$T/pr_old.sum" "$T/pr_new.sum" || no "the earlier report changed"
    begin "partreport: --faces naming no face is a usage error, before any folder"
    ust report $PR_ARENA "$FIX/dome_panel.igs" --faces 99999 --out "$PR/nof" --frames 0
    rc_is 2 && file_absent "$PR/nof"
    begin "partreport: --method thesis on a whole part is refused before any folder"
    ust report $PR_ARENA "$FIX/dome_panel.igs" --method thesis --out "$PR/thesis"
    usage_checks && file_absent "$PR/thesis"
    begin "partreport: --side with --surface is refused (the whole part or one surface)"
    ust report $PR_ARENA "$FIX/sheet_hole.igs" --side mid --surface 19 --out "$PR/both"
    usage_checks && file_absent "$PR/both"
    begin "partreport: --help lists the whole-part options"
    ust report --help
    rc_is 0 && out_has '^  --faces DE' && out_has '^  --side S' && out_has 'whole part'
fi
