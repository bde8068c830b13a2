#!/bin/sh
# The core's modules depend one way: no two object files of src/ reach each other through
# the symbols they define and use (nm), directly or round a longer cycle. Prints each
# module left in a cycle with the symbols it takes from the others of the cycle, exits 1.
# Usage: module_layers.sh NM OBJ...
set -eu
nm_tool=$1
shift
for o in "$@"; do
    "$nm_tool" "$o" | awk -v m="$(basename "$o" .o)" '
        $2 ~ /^[TDRBC]$/ { print "def", m, $3 }
        $1 == "U"        { print "use", m, $2 }'
done | awk '
    $1 == "def" { owner[$3] = $2; mods[$2] = 1; next }
    { uses[NR] = $2 " " $3 }
    END {
        for (k in uses) {
            split(uses[k], a, " ")
            o = owner[a[2]]
            if (o != "" && o != a[1]) {
                if (!((a[1], o) in edge)) { edge[a[1], o] = a[2]; out[a[1]]++ }
                else if (index(edge[a[1], o], a[2]) == 0 && length(edge[a[1], o]) < 80)
                    edge[a[1], o] = edge[a[1], o] " " a[2]
            }
        }
        # Peel the modules that use no remaining module; what is left is in a cycle or
        # depends on one.
        do {
            changed = 0
            for (m in mods) if (!(m in gone) && out[m] + 0 == 0) {
                gone[m] = 1; changed = 1
                for (key in edge) { split(key, p, SUBSEP); if (p[2] == m && !(p[1] in gone)) out[p[1]]-- }
            }
        } while (changed)
        bad = 0
        for (key in edge) {
            split(key, p, SUBSEP)
            if (!(p[1] in gone) && !(p[2] in gone)) { print "layers: " p[1] " -> " p[2] ": " edge[key]; bad = 1 }
        }
        n = 0; for (m in mods) n++
        if (bad) { print "layers: the modules above depend on each other"; exit 1 }
        print "layers: " n " modules of src/ depend one way"
    }'
