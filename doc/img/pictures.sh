#!/bin/sh
# Regenerates the README's pictures (doc/img/*.png, *.gif) with `unstamp render` and
# `unstamp animate`: `make pictures`. Each command below is the one the README shows.
# unstamp's PNG writer stores its deflate blocks uncompressed (issue 8 asks no more), so
# the PNGs are recompressed losslessly with ImageMagick for the repository; the pixels
# are checked identical with `compare -metric AE`.
# SPDX-License-Identifier: MIT
set -e
U=${UNSTAMP:-build/native-host/unstamp}
OUT=doc/img
TMP=build/pictures
command -v convert >/dev/null && command -v compare >/dev/null || {
    echo "pictures: ImageMagick (convert, compare) is needed to recompress the PNGs"; exit 1; }
rm -rf "$TMP"
mkdir -p "$TMP" "$OUT"

pic() {
    name=$1
    shift
    echo "unstamp render $* --out $name.png"
    "$U" --quiet render "$@" --out "$TMP/$name.png"
    convert "$TMP/$name.png" -strip -define png:compression-level=9 "PNG24:$OUT/$name.png"
    ae=$(compare -metric AE "$TMP/$name.png" "$OUT/$name.png" null: 2>&1 || true)
    [ "$ae" = 0 ] || { echo "pictures: $name.png: $ae pixels changed by recompression"; exit 1; }
}

S="--size 480x360"
pic part fixtures/iges/hood.igs --view part $S
pic blank fixtures/iges/hood.igs --view blank $S
pic strain fixtures/iges/hood.igs --view strain --field major $S
pic fld fixtures/iges/hood.igs --view fld $S
pic gauss fixtures/iges/hood.igs --view gauss $S
pic dieset fixtures/iges/hood.igs --view dieset $S
pic forming fixtures/iges/hood.igs --view forming --w 0.4 --transparent $S
pic pan_blank fixtures/iges/pan.igs --view blank $S
pic cup_blank fixtures/iges/cup.igs --view blank --footprint beside $S
pic pan_strain fixtures/iges/pan.igs --view strain --field thinning --on blank --bands 12 $S
pic pan_zone fixtures/iges/pan.igs --view strain --field zone --on part $S
pic pan_fld fixtures/iges/pan.igs --view fld $S
pic pan_gauss fixtures/iges/pan.igs --view gauss $S
pic dome_part fixtures/iges/dome_panel.igs --view part $S
pic sheet_blank fixtures/iges/sheet_hole.igs --view blank $S

echo "unstamp animate fixtures/iges/pan.igs --frames 24 --size 400x300 --transparent --gif-only --out DIR"
"$U" --quiet animate fixtures/iges/pan.igs --frames 24 --size 400x300 --transparent --gif-only \
    --out "$TMP/anim"
cp "$TMP/anim/forming.gif" "$OUT/pan_forming.gif"
