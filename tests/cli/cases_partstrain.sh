# CLI cases of `unstamp strain` and `unstamp visibility` on whole parts (issue 15 item 4):
# a part of faces, a STEP file and a mesh file go through the shared loader and the mesh;
# extremes and the worst triangle name their face (IGES DE, STEP #id); one surface keeps
# its grid. Sourced by tests/cli/run.sh.
# SPDX-License-Identifier: MIT

if want partstrain; then
    PS=$T/partstrain
    mkdir -p "$PS"
    # The keys of the grid path keep their meaning; a whole part adds face and part.
    PS_SPEC='triangle_count:int valid_count:int flipped_count:int verdict:str
worst.triangle:int worst.u:num|null worst.v:num|null worst.major:num worst.flc_ratio:num
equivalent.max:num equivalent.max_at.triangle:int part.source:str part.faces:int
part.components:int part.side:null|str part.thickness_mm:null|num'

    begin "partstrain: strain of a trimmed IGES face (a flat plate) is the whole part, no strain"
    ust strain "$FIX/trimmed.igs" --json
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $PS_SPEC part.faces=1 part.source='"iges-faces"' \
        worst.face=7 equivalent.max_at.face=7 'equivalent.max<0.001' flipped_count=0 \
        verdict='"ok"'

    begin "partstrain: strain of a STEP plate names its face by #id"
    ust strain "fixtures/step/plate.stp" --json
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $PS_SPEC part.source='"step-faces"' worst.face:int \
        'equivalent.max<0.001' 'area_part_mm2>1199.99' 'area_part_mm2<1200.01'

    begin "partstrain: strain of an STL has no faces and no (u, v): null, not 0"
    ust mesh "$FIX/hood.igs" --grid 30x20 --out "$PS/hood.stl"
    ust strain "$PS/hood.stl" --json
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $PS_SPEC part.faces=0 worst.face:null worst.u:null \
        equivalent.max_at.face:null triangle_count=1102 'equivalent.max<0.05'

    begin "partstrain: strain of a STEP bracket: the strains of each of its three faces"
    ust strain --arena-bytes 268435456 "fixtures/step/bracket.stp" --json
    rc_is 0 && json_ok "$T/out" part.faces=3 faces#3 faces.*.face:int faces.*.kind:str \
        faces.*.triangles:int faces.*.area_mm2:num faces.*.equivalent_max:num \
        faces.*.flc_ratio_max:num faces.*.worst_triangle:int faces.1.kind='"cylinder"' \
        'faces.0.area_mm2>1999.9' 'faces.0.area_mm2<2000.1' worst.face:int
    begin "partstrain: the text summary of a part of several faces has a table of them"
    ust strain --arena-bytes 268435456 "fixtures/step/bracket.stp"
    rc_is 0 && out_has '^face +kind +triangles' && out_has '^  [0-9]+ +cylinder +[0-9]+ +314\.1'

    begin "partstrain: the text summary names the face of every extreme and of the worst"
    ust strain "$FIX/trimmed.igs"
    rc_is 0 && out_has '^  equivalent +[0-9.]+  face 7 ' &&
        out_has '^worst: triangle [0-9]+ on face 7: '

    begin "partstrain: --csv of a whole part has a face column, --vtk a face_id per cell"
    ust strain "$FIX/trimmed.igs" --csv "$PS/t.csv" --vtk "$PS/t.vtk"
    rc_is 0 && no_tmp "$PS" &&
        head -n 1 "$PS/t.csv" | grep -q '^triangle,face,x,y,z,u,v,major,minor,thickness_strain,equivalent,thinning,theta_deg,area_mm2,flc_ratio,zone,status$' &&
        [ "$(sed -n '2p' "$PS/t.csv" | cut -d, -f2)" = 7 ] &&
        [ "$(wc -l <"$PS/t.csv")" -eq 63 ] &&
        grep -a -q 'SCALARS face_id int 1' "$PS/t.vtk" &&
        grep -a -q 'SCALARS face_id int 1' "$PS/t_blank.vtk" &&
        grep -a -q 'SCALARS zone int 1' "$PS/t.vtk" || no "bad CSV or VTK of a whole part"

    begin "partstrain: --surface DE keeps one surface on its grid (no part key)"
    ust strain "$FIX/trimmed.igs" --surface 7 --grid 10x10 --json
    rc_is 0 && ! grep -q '"part"' "$T/out" && json_ok "$T/out" triangle_count=162 \
        worst.u:num || no "--surface took the whole-part path"

    begin "partstrain: one untrimmed surface keeps its grid"
    ust strain "$FIX/dome.igs" --grid 10x10 --json
    rc_is 0 && ! grep -q '"face"' "$T/out" && json_ok "$T/out" triangle_count=162 ||
        no "a surface took the whole-part path"

    begin "partstrain: --method thesis on a whole part is refused"
    ust strain "$FIX/trimmed.igs" --method thesis
    usage_checks && err_has 'not a whole part'

    begin "partstrain: --surface and --faces exclude each other"
    ust strain "$FIX/trimmed.igs" --surface 7 --faces 7
    usage_checks && err_has '--faces strains the whole part; --surface picks one surface'

    begin "partstrain: part options do not apply to a grid file"
    printf '2 2\n0 0 0\n0 1 0\n1 0 0\n1 1 0\n' >"$PS/g.txt"
    ust strain --grid-file "$PS/g.txt" --tolerance 0.1
    usage_checks && err_has 'part-mesh options strains the whole part; --grid-file picks'

    begin "partstrain: a part option takes one untrimmed surface as a whole part"
    ust strain "$FIX/dome.igs" --tolerance 0.5 --json
    rc_is 0 && json_ok "$T/out" part.source='"iges-surface"' part.faces=1 worst.face:int

    begin "partstrain: --no-transform applies to one surface on a grid"
    ust strain "$FIX/trimmed.igs" --no-transform
    usage_checks && err_has 'not to a whole part'

    begin "partstrain: visibility: --surface and --faces exclude each other"
    ust visibility "$FIX/trimmed.igs" --surface 7 --faces 7
    usage_checks && err_has '--faces assesses the whole part'

    begin "partstrain: visibility: part options do not apply to --normals"
    printf '0 0 1\n' >"$PS/n.txt"
    ust visibility --normals "$PS/n.txt" --side mid
    usage_checks && err_has 'not to --normals'

    begin "partstrain: a truncated mesh file is an error naming where, no output left"
    printf 'solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0\n' >"$PS/bad.stl"
    ust strain "$PS/bad.stl" --csv "$PS/bad.csv"
    rc_is 1 && err_has 'bad.stl:[0-9]+: ' && file_absent "$PS/bad.csv" && no_tmp "$PS"

    begin "partstrain: a closed part cannot be developed: an error, not a crash"
    ust strain "$FIX/brep_box.igs" --json
    rc_is 1 && out_empty && err_has 'brep_box.igs'

    VIS_SPEC='source:str normals:int worst_triangle:int worst_face:int|null
conflicting_faces:arr part.faces:int part.components:int part.triangles:int
stampable:bool hemispherical:bool'

    begin "partstrain: visibility of a B-rep box: every face, undercut, the faces named"
    ust visibility "$FIX/brep_box.igs" --json
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $VIS_SPEC source='"iges"' part.faces=6 stampable=false \
        hemispherical=false 'worst_face>36' 'worst_face<68' 'conflicting_faces.*>36'

    begin "partstrain: visibility of a STEP bracket: one stroke, the worst face by #id"
    ust visibility --arena-bytes 268435456 "fixtures/step/bracket.stp" --json
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $VIS_SPEC source='"step"' part.faces=3 stampable=true \
        worst_face:int

    begin "partstrain: visibility of a mesh file has no face ids"
    ust visibility "$PS/hood.stl" --json
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $VIS_SPEC source='"mesh"' part.faces=0 worst_face:null \
        stampable=true normals=1102

    begin "partstrain: visibility text names the face of the worst triangle"
    ust visibility "$FIX/brep_box.igs"
    rc_is 0 && out_has 'smallest draft -90.000 deg at triangle [0-9]+ \(face [0-9]+\)'

    begin "partstrain: visibility of one surface keeps its grid and its keys"
    ust visibility "$FIX/dome.igs" --grid 10x10 --json
    rc_is 0 && ! grep -q '"worst_face"' "$T/out" && json_ok "$T/out" source='"iges"' \
        'normals>140' || no "a surface took the whole-part path"
fi
