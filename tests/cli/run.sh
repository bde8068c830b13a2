#!/bin/sh
# End-to-end tests of the unstamp command-line tool (`make test-cli`).
# SPDX-License-Identifier: MIT
#
# POSIX sh, run from the repository root. The binary comes from $UNSTAMP (default
# build/native-host/unstamp), so the same script runs a sanitizer build:
#   UNSTAMP=build/san-cli/unstamp sh tests/cli/run.sh
# Optional environment:
#   CLI_ARENA=N   pass --arena-bytes N to every run that does not set its own; for a
#                 binary built with AddressSanitizer it defaults to 16 MiB (ASan and
#                 LeakSanitizer make the default 512 MiB arena cost ~1 s a run)
#   CLI_WRAP=CMD  run every command through CMD (e.g. "valgrind -q --error-exitcode=99")
#   CLI_T=substr  run only the test groups whose name contains substr
#   CLI_V=1       also print "ok name" for every case that passes
#
# Every test case prints one line when it fails ("FAIL name: why"). Tests of commands
# that are still placeholders ("not available in this build yet") are skipped, and run
# by themselves once the command lands. A run that exits with a signal (status >= 128)
# or prints a sanitizer or assertion report fails whatever test it belongs to.
# The last line is exactly "cli: N passed, N failed"; the exit status is 1 on a failure.

set -u
LC_ALL=C
export LC_ALL

UNSTAMP=${UNSTAMP:-build/native-host/unstamp}
CLI_ARENA=${CLI_ARENA:-}
CLI_WRAP=${CLI_WRAP:-}
CLI_T=${CLI_T:-}
CLI_V=${CLI_V:-}
FIX=fixtures/iges
BAD=$FIX/bad
ANA=fixtures/iges-analytic
SHARED=../shared/iges
# ASan: a failed malloc (the --arena-bytes test) must return NULL, not abort.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1"
export ASAN_OPTIONS

if [ ! -x "$UNSTAMP" ]; then
    echo "cli: no executable $UNSTAMP (build it with make, or set UNSTAMP=)"
    echo "cli: 0 passed, 1 failed"
    exit 1
fi
if [ ! -f "$FIX/plane.igs" ]; then
    echo "cli: run me from the repository root (no $FIX/plane.igs here)"
    echo "cli: 0 passed, 1 failed"
    exit 1
fi

T=$(mktemp -d "${TMPDIR:-/tmp}/unstamp-cli.XXXXXX") || exit 1
cleanup() {
    chmod -R u+rwx "$T" 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
trap 'cleanup; exit 130' INT TERM

PASS=0
FAILN=0
SKIPN=0
SKIPPED=
TN=
TFAIL=0
TOPEN=0
RC=0
ERRTXT=
TMSG=
TCRASH=0
XFAILN=0

# ---- Known failures -----------------------------------------------------------------
# Bugs this suite found in code it does not own, each with where it is. A known case that
# fails prints "XFAIL" and is not counted as failed; one that passes prints "XPASS" and
# counts as failed, so that the list is kept true. A crash is never a known failure.

# known NAME: 0 (and the reason in KWHY) if case NAME is a known failure.
known() {
    # Nothing is known to fail today. An entry looks like:
    #   "develop: cup.igs --grid 3x3: ...") KWHY="where the bug is"; return 0 ;;
    case "$1" in
    *) return 1 ;;
    esac
}

# result NAME PASSED MESSAGE CRASHED: counts one case.
result() {
    if [ "$2" = 1 ]; then
        if known "$1"; then
            echo "XPASS $1: passes now; remove it from known() in tests/cli/run.sh"
            FAILN=$((FAILN + 1))
        else
            PASS=$((PASS + 1))
            [ -z "$CLI_V" ] || echo "ok $1"
        fi
    elif [ "$4" = 0 ] && known "$1"; then
        echo "XFAIL $1: $3 [known: $KWHY]"
        XFAILN=$((XFAILN + 1))
    else
        echo "FAIL $1: $3"
        FAILN=$((FAILN + 1))
    fi
}

# ---- Test cases -------------------------------------------------------------------

# begin NAME: starts a test case (and closes the one before).
begin() {
    end_case
    TN=$1
    TFAIL=0
    TCRASH=0
    TMSG=
    TOPEN=1
}

end_case() {
    if [ "$TOPEN" = 1 ]; then
        if [ "$TFAIL" = 0 ]; then
            result "$TN" 1 "" 0
        else
            result "$TN" 0 "$TMSG" "$TCRASH"
        fi
    fi
    TOPEN=0
}

# no WHY: the current case fails (only its first failure is printed, when it ends).
no() {
    if [ "$TFAIL" = 0 ]; then
        TMSG="$*"
    fi
    TFAIL=1
    return 1
}

# live: true while the current case has not failed (later checks are skipped).
live() {
    [ "$TFAIL" = 0 ]
}

# skip GROUP WHY: counts a skipped case; the reasons are summed up at the end.
skip() {
    SKIPN=$((SKIPN + 1))
    case " $SKIPPED " in
    *" $1 "*) ;;
    *) SKIPPED="$SKIPPED $1" ;;
    esac
}

# want GROUP: 0 if the group is selected by CLI_T.
want() {
    [ -z "$CLI_T" ] && return 0
    case "$1" in *"$CLI_T"*) return 0 ;; esac
    return 1
}

# ---- Running the tool ---------------------------------------------------------------
# ust ARGS...: runs the tool with standard input from /dev/null; stdout in $T/out, stderr
# in $T/err, status in RC. ust_in FILE ARGS...: the same with standard input from FILE.
# A signal, a sanitizer report or an assertion failure fails the current case.

ARENA_ARGS=
if [ -z "$CLI_ARENA" ] && grep -q __asan_init "$UNSTAMP" 2>/dev/null; then
    CLI_ARENA=16777216
fi
if [ -n "$CLI_ARENA" ]; then
    ARENA_ARGS="--arena-bytes $CLI_ARENA"
fi

ust_in() {
    _in=$1
    shift
    # The test's own --arena-bytes comes later and wins (main() takes the last one).
    # shellcheck disable=SC2086
    $CLI_WRAP "$UNSTAMP" $ARENA_ARGS "$@" <"$_in" >"$T/out" 2>"$T/err"
    RC=$?
    crash_check "$*"
}

ust() {
    ust_in /dev/null "$@"
}

crash_check() {
    if [ "$RC" -ge 128 ]; then
        TCRASH=1
        no "crashed (exit $RC) on: unstamp $1: $(grep -v '^unstamp: ' "$T/err" | head -n 2 | tr '\n' ' ')"
        return 1
    fi
    ERRTXT=
    [ -s "$T/err" ] || return 0
    # A read loop, not grep: this runs after every command, and forks are slow.
    while IFS= read -r _l || [ -n "$_l" ]; do
        ERRTXT="$ERRTXT$_l
"
        case $_l in
        *"ERROR: "*Sanitizer* | *"runtime error:"* | *"assertion failed"* | \
            *"Assertion "*" failed"* | *"Invalid read"* | *"Invalid write"* | *uninitialised* | \
            *"definitely lost"* | *"Invalid free"*)
            TCRASH=1
            no "sanitizer/assertion report on: unstamp $1: $_l"
            return 1
            ;;
        esac
    done <"$T/err"
    return 0
}

# ---- Checks on the last run -------------------------------------------------------

rc_is() {
    live || return 1
    [ "$RC" = "$1" ] && return 0
    no "exit status $RC, expected $1; stderr: $(head -n 2 "$T/err" | tr '\n' ' ')"
}

out_empty() {
    live || return 1
    [ -s "$T/out" ] && no "standard output should be empty, has: $(head -c 120 "$T/out" | tr '\n' ' ')"
    return 0
}

err_empty() {
    live || return 1
    [ -s "$T/err" ] && no "standard error should be empty, has: $(head -n 2 "$T/err" | tr '\n' ' ')"
    return 0
}

out_nonempty() {
    live || return 1
    [ -s "$T/out" ] || no "standard output is empty"
}

# out_has ERE / err_has ERE / err_lacks ERE
out_has() {
    live || return 1
    grep -Eq -- "$1" "$T/out" || no "standard output lacks /$1/: $(head -c 160 "$T/out" | tr '\n' ' ')"
}

err_has() {
    live || return 1
    case $1 in
    *[]\\.*^$+?\(\){}\|[]*)
        grep -Eq -- "$1" "$T/err" && return 0
        ;;
    *)
        # A plain word: matched in the text crash_check read (no fork).
        case $ERRTXT in *"$1"*) return 0 ;; esac
        ;;
    esac
    no "standard error lacks /$1/: $(head -n 3 "$T/err" | tr '\n' ' ')"
}

err_lacks() {
    live || return 1
    grep -Eq -- "$1" "$T/err" && no "standard error should not match /$1/: $(grep -E -- "$1" "$T/err" | head -n 1)"
    return 0
}

# err_format FILE [LINE]: the first line of stderr is "unstamp: FILE(:N)?: message", every
# line starts with "unstamp", and, when LINE is given, an error line (not a warning) is
# "unstamp: FILE:LINE: message".
err_format() {
    live || return 1
    [ -s "$T/err" ] || {
        no "no message on standard error"
        return 1
    }
    _first=1
    _seen=0
    [ -n "${2:-}" ] || _seen=1
    while IFS= read -r _l || [ -n "$_l" ]; do
        case $_l in
        "unstamp: report: "* | "unstamp: visibility: tessellating"* | "unstamp: developing "* | \
            *": developing the blank on a "*)
            continue ;; # progress lines (cli_progress) may precede the error
        esac
        if [ "$_first" = 1 ]; then
            _first=0
            case $_l in
            "unstamp: $1: "?* | "unstamp: $1:"[0-9]*": "?*) ;;
            *)
                no "first stderr line is not 'unstamp: $1(:LINE)?: ...': $_l"
                return 1
                ;;
            esac
        fi
        case $_l in
        *": warning: "*) ;;
        "unstamp: $1:${2:-}: "?*) _seen=1 ;;
        esac
        case $_l in
        unstamp*) ;;
        *)
            no "stderr line not starting with 'unstamp': $_l"
            return 1
            ;;
        esac
    done <"$T/err"
    [ "$_seen" = 1 ] || no "no error line 'unstamp: $1:$2: ...': $(head -n 1 "$T/err")"
}

# The usage error form: exit 2, nothing on stdout, a message on stderr.
usage_checks() {
    rc_is 2 && out_empty && err_has '^(unstamp|usage: unstamp)'
}

re_quote() {
    printf '%s' "$1" | sed 's/[][\.*^$+?(){}|/]/\\&/g'
}

file_absent() {
    live || return 1
    [ -e "$1" ] && no "$1 exists after a failed run"
    return 0
}

# no_tmp DIR: no *.tmp file left anywhere under DIR.
no_tmp() {
    live || return 1
    _t=$(find "$1" -name '*.tmp' 2>/dev/null | head -n 1)
    [ -n "$_t" ] && no "temporary file left behind: $_t"
    return 0
}

same_file() {
    live || return 1
    cmp -s "$1" "$2" || no "$1 and $2 differ"
}

# ---- JSON (python3 when present) ----------------------------------------------------

# The checks are queued and run by one python process at the end (python's start-up
# costs more than a run of the tool); each JSON check counts as a case of its own.
HAVE_PY=0
PY=
if command -v python3 >/dev/null 2>&1; then
    # The real interpreter, not a version manager's shell shim (slow to start).
    PY=$(python3 -c 'import json, sys; print(sys.executable)' 2>/dev/null) &&
        [ -x "$PY" ] && HAVE_PY=1
fi
JN=0
mkdir -p "$T/j"
cat >"$T/jcheck.py" <<'EOF'
# jcheck.py DIR: checks every DIR/N.json against DIR/N.spec (one spec per line) and
# prints "PASS<tab>name (JSON)<tab>" or "FAIL<tab>name (JSON)<tab>why" for each, then END.
# A spec is PATH:TYPE[|TYPE] (types num int bool str arr obj null any vec3 unit3 points),
# PATH=JSON (equal), PATH<NUM, PATH>NUM or PATH#N (length). PATH is dot-separated keys,
# '*' for every member, '.' for the root. The file must be strict JSON (UTF-8, no NaN).
import json, math, os, sys


class Bad(Exception):
    pass


def reject(c):
    raise ValueError("non-standard constant " + c)


def isnum(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def vec3(x):
    return isinstance(x, list) and len(x) == 3 and all(isnum(c) for c in x)


TYPES = {
    "num": isnum,
    "int": lambda x: isinstance(x, int) and not isinstance(x, bool),
    "bool": lambda x: isinstance(x, bool),
    "str": lambda x: isinstance(x, str),
    "arr": lambda x: isinstance(x, list),
    "obj": lambda x: isinstance(x, dict),
    "null": lambda x: x is None,
    "any": lambda x: True,
    "vec3": vec3,
    "unit3": lambda x: vec3(x) and abs(math.sqrt(sum(c * c for c in x)) - 1) < 1e-9,
    "points": lambda x: isinstance(x, list) and len(x) >= 3 and all(
        isinstance(p, list) and len(p) == 2 and all(isnum(c) for c in p) for p in x),
}


def walk(node, keys, where):
    if not keys:
        yield where, node
        return
    k = keys[0]
    if k == "*":
        if isinstance(node, dict):
            items = list(node.items())
        elif isinstance(node, list):
            items = list(enumerate(node))
        else:
            raise Bad("%s: not an object or array" % where)
        for kk, v in items:
            for r in walk(v, keys[1:], "%s.%s" % (where, kk)):
                yield r
    elif isinstance(node, dict):
        if k not in node:
            raise Bad("%s: no key '%s' (has %s)" % (where, k, ", ".join(sorted(node))[:200]))
        for r in walk(node[k], keys[1:], where + "." + k):
            yield r
    elif isinstance(node, list) and k.isdigit() and int(k) < len(node):
        for r in walk(node[int(k)], keys[1:], "%s.%s" % (where, k)):
            yield r
    else:
        raise Bad("%s: cannot take '%s'" % (where, k))


def check(path, specs):
    try:
        with open(path, "rb") as f:
            doc = json.loads(f.read().decode("utf-8"), parse_constant=reject)
    except Exception as e:
        raise Bad("not valid JSON: %s" % e)
    for spec in specs:
        found = [spec.find(c) for c in ":=<>#" if spec.find(c) >= 0]
        if not found:
            raise Bad("bad spec " + spec)
        pos = min(found)
        path_, op, arg = spec[:pos], spec[pos], spec[pos + 1:]
        keys = [] if path_ in ("", ".") else path_.split(".")
        for where, v in walk(doc, keys, "$"):
            shown = json.dumps(v)[:80]
            if op == ":":
                if not any(TYPES[t](v) for t in arg.split("|")):
                    raise Bad("%s is %s, expected %s" % (where, shown, arg))
            elif op == "=":
                if v != json.loads(arg):
                    raise Bad("%s is %s, expected %s" % (where, shown, arg))
            elif op in "<>":
                if not isnum(v) or (v >= float(arg) if op == "<" else v <= float(arg)):
                    raise Bad("%s is %s, expected %s %s" % (where, shown, op, arg))
            elif op == "#":
                if not isinstance(v, (list, dict, str)) or len(v) != int(arg):
                    raise Bad("%s is %s, expected length %s" % (where, shown, arg))


d = sys.argv[1]
ok = bad = 0
for n in sorted(int(f[:-5]) for f in os.listdir(d) if f.endswith(".spec")):
    base = os.path.join(d, str(n))
    name = open(base + ".name").read().strip()
    specs = [s for s in open(base + ".spec").read().split("\n") if s]
    try:
        check(base + ".json", specs)
        print("PASS\t%s (JSON)\t" % name)
    except Bad as e:
        print("FAIL\t%s (JSON)\t%s" % (name, str(e).replace("\t", " ").replace("\n", " ")))
print("END")
EOF

# json_ok FILE SPEC...: queues a check of (a copy of) FILE; a no-op without python3.
json_ok() {
    live || return 1
    [ "$HAVE_PY" = 1 ] || return 0
    [ -f "$1" ] || {
        no "no JSON file $1"
        return 1
    }
    JN=$((JN + 1))
    cp "$1" "$T/j/$JN.json"
    printf '%s\n' "$TN" >"$T/j/$JN.name"
    shift
    printf '%s\n' "$@" >"$T/j/$JN.spec"
    return 0
}

# json_run: runs the queued checks and counts them as cases.
json_run() {
    [ "$JN" -gt 0 ] || return 0
    "$PY" "$T/jcheck.py" "$T/j" >"$T/jres" 2>&1
    _end=0
    while IFS='	' read -r _k _n _m; do
        case $_k in
        PASS) result "$_n" 1 "" 0 ;;
        FAIL) result "$_n" 0 "$_m" 0 ;;
        END) _end=1 ;;
        *) echo "FAIL the JSON checker: $_k $_n $_m" ;;
        esac
    done <"$T/jres"
    if [ "$_end" = 0 ]; then
        echo "FAIL the JSON checker did not finish: $(tail -n 1 "$T/jres")"
        FAILN=$((FAILN + 1))
    fi
}

# ---- CSV of eval (awk) -------------------------------------------------------------

EVAL_HEADER='i,j,u,v,x,y,z,nx,ny,nz'

# csv_eval_ok FILE M N: header exact, M*N rows in row-major order (i slowest), every
# real finite and printed as %.17g prints it, unit normals, u and v increasing.
csv_eval_ok() {
    live || return 1
    _m=$(awk -F, -v M="$2" -v N="$3" -v H="$EVAL_HEADER" '
        function isnum(s) { return s ~ /^-?[0-9]+(\.[0-9]+)?(e[-+][0-9]+)?$/ }
        function fail(s) { print s; bad = 1; exit 1 }
        NR == 1 { if ($0 != H) fail("CSV header is \"" $0 "\", expected \"" H "\""); next }
        {
            k = NR - 2
            if (NF != 10) fail("row " NR ": " NF " fields")
            if ($1 != int(k / N) || $2 != k % N)
                fail("row " NR ": i,j = " $1 "," $2 ", expected " int(k / N) "," (k % N))
            for (c = 3; c <= 10; c++) {
                if (!isnum($c)) fail("row " NR " field " c ": not a finite number: " $c)
                # awk reads "-0" as 0; C prints -0.0 as "-0", which is right.
                if ($c != "-0" && sprintf("%.17g", $c + 0) != $c)
                    fail("row " NR " field " c ": " $c " is not printed as %.17g (" sprintf("%.17g", $c + 0) ")")
            }
            r = $8 * $8 + $9 * $9 + $10 * $10
            if (r < 1 - 1e-12 || r > 1 + 1e-12) fail("row " NR ": normal not unit, |n|^2 = " r)
            if ($2 == 0 && $1 > 0 && !($3 > pu)) fail("row " NR ": u does not increase")
            if ($2 > 0 && !($4 > pv)) fail("row " NR ": v does not increase")
            if ($2 == 0) { pu = $3 }
            pv = $4
        }
        END {
            if (bad) exit 1
            if (NR == 0) { print "empty output"; exit 1 }
            if (NR - 1 != M * N) { print NR - 1 " rows, expected " M * N; exit 1 }
        }' "$1" 2>&1) || no "$_m"
}

# csv_17 FILE: some real of the CSV has exactly 17 significant digits (none more).
csv_17() {
    live || return 1
    _m=$(awk -F, '
        function sig(s) { sub(/^-/, "", s); sub(/e.*/, "", s); sub(/\./, "", s);
                          sub(/^0+/, "", s); return length(s) }
        NR > 1 { for (c = 3; c <= NF; c++) if (sig($c) > m) m = sig($c) }
        END { if (m != 17) { print "longest number has " m " significant digits, not 17"; exit 1 } }' "$1") ||
        no "$1: $_m"
}

# csv_implicit FILE KIND ARGS... SCALE: every point of an eval CSV lies on the analytic
# surface within 1e-9 * SCALE (the file units are converted by SCALE_MM, first arg).
csv_implicit() {
    live || return 1
    _f=$1
    shift
    _m=$(awk -F, -v spec="$*" '
        BEGIN { n = split(spec, a, " "); mm = a[1]; kind = a[2] }
        NR == 1 { next }
        {
            x = $5 / mm; y = $6 / mm; z = $7 / mm
            if (kind == "sphere") { d = sqrt((x-a[3])^2 + (y-a[4])^2 + (z-a[5])^2) - a[6]; s = a[6] }
            else if (kind == "cylx") { d = sqrt(y*y + z*z) - a[3]; s = a[3] }
            else if (kind == "cyly") { d = sqrt((x-a[4])^2 + (z-a[5])^2) - a[3]; s = a[3] }
            else if (kind == "saddle") { d = z - (x*x - y*y) / (2*a[3]); s = a[3] }
            else if (kind == "hood") { d = z - a[3]*(1-(x/a[4])^2)*(1-(y/a[5])^2); s = a[4] }
            else if (kind == "plane") { d = a[3]*x + a[4]*y + a[5]*z - a[6]; s = 100 }
            else { print "unknown kind " kind; exit 1 }
            if (d < 0) d = -d
            if (d > 1e-9 * s) { print "row " NR " (" $5 "," $6 "," $7 ") is " d " off the " kind; exit 1 }
        }' "$_f" 2>&1) || no "$_f: $_m"
}

# csv_close A B TOL: two eval CSVs of the same grid agree in x,y,z within TOL.
csv_close() {
    live || return 1
    _m=$(awk -F, -v tol="$3" '
        NR == FNR { x[FNR] = $5; y[FNR] = $6; z[FNR] = $7; n = FNR; next }
        FNR == 1 { next }
        {
            d = ($5 - x[FNR])^2 + ($6 - y[FNR])^2 + ($7 - z[FNR])^2
            if (d > tol * tol) { print "row " FNR " differs by " sqrt(d); exit 1 }
        }
        END { if (FNR != n) { print "row counts differ"; exit 1 } }' "$1" "$2" 2>&1) ||
        no "$_m"
}

# ---- Which commands have landed -------------------------------------------------------

NOT_YET='not (available )?in this build yet'
COMMANDS='report info eval develop strain visibility render animate'

# placeholder CMD: 0 if `unstamp CMD --help` says the command is not in this build.
placeholder() {
    "$UNSTAMP" $ARENA_ARGS "$1" --help </dev/null >/dev/null 2>"$T/ph"
    grep -Eq "$NOT_YET" "$T/ph"
}

for c in $COMMANDS; do
    if placeholder "$c"; then
        eval "HAVE_$c=0"
    else
        eval "HAVE_$c=1"
    fi
done

# have CMD: 0 if the command has landed; else counts a skip.
have() {
    eval "_h=\$HAVE_$1"
    [ "$_h" = 1 ] && return 0
    skip "$1(placeholder)"
    return 1
}

# later CMD: 0 if the last run answered that CMD needs a module not in this build yet;
# then the current case is dropped and counted as skipped.
later() {
    if grep -Eq "$NOT_YET" "$T/err"; then
        skip "$1(needs-a-later-module)"
        TOPEN=0
        TFAIL=0
        return 0
    fi
    return 1
}

GRID_MAX=$("$UNSTAMP" $ARENA_ARGS eval --help 2>/dev/null | sed -n 's/.*<= M, N <= \([0-9][0-9]*\).*/\1/p' | head -n 1)
GRID_MAX=${GRID_MAX:-4000}
VERSION=$(sed -n 's/.*UST_VERSION_STRING "\(.*\)".*/\1/p' include/ust_base.h)
IS_ROOT=0
[ "$(id -u 2>/dev/null)" = 0 ] && IS_ROOT=1

mkdir -p "$T/o"
echo "original content" >"$T/keep"
# A reference the groups compare with (checked itself in "stdio").
"$UNSTAMP" $ARENA_ARGS --quiet eval --grid 5x4 "$FIX/dome.igs" >"$T/dome.csv" 2>/dev/null </dev/null

# ---- 1. Help, version, usage errors ---------------------------------------------------

if want help; then
    for a in --help -h help; do
        begin "help: unstamp $a"
        ust "$a"
        rc_is 0 && err_empty && out_has '^usage: unstamp COMMAND'
        for c in $COMMANDS; do
            out_has "^  $c "
        done
    done

    begin "help: unstamp --version"
    ust --version
    rc_is 0 && err_empty && out_has "^unstamp $(re_quote "$VERSION")\$"

    begin "help: unstamp (no arguments) prints usage on stderr"
    ust
    rc_is 2 && out_empty && err_has '^usage: unstamp'

    begin "usage: unknown command"
    ust frobnicate "$FIX/plane.igs"
    usage_checks && err_has 'frobnicate'

    begin "usage: unknown global option"
    ust --frobnicate
    usage_checks && err_has 'frobnicate'

    for c in $COMMANDS; do
        if have "$c" "help"; then
            begin "help: unstamp $c --help"
            ust "$c" --help
            rc_is 0 && err_empty && out_has "usage: unstamp $c"
            begin "help: unstamp $c -h"
            ust "$c" -h
            rc_is 0 && err_empty && out_has "usage: unstamp $c"
            begin "help: unstamp $c FILE --help (help wins)"
            ust "$c" "$FIX/plane.igs" --help
            rc_is 0 && err_empty && out_has "usage: unstamp $c"
            begin "usage: unstamp $c --frobnicate"
            ust "$c" "$FIX/plane.igs" --frobnicate
            usage_checks && err_has -- '--frobnicate'
            begin "usage: unstamp $c with two input files"
            ust "$c" "$FIX/plane.igs" "$FIX/dome.igs"
            usage_checks
        fi
    done

    # Missing value, malformed value: exit 2 before the input is even read (the input
    # named here does not exist, so reading it would give exit 1).
    NOFILE="$T/no-such-file.igs"
    usage_case() {
        _c=$1
        shift
        begin "usage: unstamp $_c $*"
        ust "$_c" "$@"
        usage_checks
    }
    if have info usage; then
        usage_case info "$NOFILE" -o
        usage_case info
    fi
    if have eval usage; then
        usage_case eval "$NOFILE"
        usage_case eval "$NOFILE" --grid
        usage_case eval "$NOFILE" --grid 3
        usage_case eval "$NOFILE" --grid 1x5
        usage_case eval "$NOFILE" --grid 5x1
        usage_case eval "$NOFILE" --grid 0x5
        usage_case eval "$NOFILE" --grid -5x5
        usage_case eval "$NOFILE" --grid 5x
        usage_case eval "$NOFILE" --grid x5
        usage_case eval "$NOFILE" --grid 5x5x5
        usage_case eval "$NOFILE" --grid 5y5
        usage_case eval "$NOFILE" --grid 5.5x5
        usage_case eval "$NOFILE" --grid "$((GRID_MAX + 1))x2"
        usage_case eval "$NOFILE" --grid 99999999999999999999x2
        usage_case eval "$NOFILE" --grid=abc
        usage_case eval "$NOFILE" --grid 5x5 --surface
        usage_case eval "$NOFILE" --grid 5x5 --surface abc
        usage_case eval "$NOFILE" --grid 5x5 --surface 0
        usage_case eval "$NOFILE" --grid 5x5 --surface -3
        usage_case eval "$NOFILE" --grid 5x5 --surface 99999999999999999999
        usage_case eval "$NOFILE" --grid 5x5 --out
        usage_case eval --grid 5x5
        begin "usage: the bad value is quoted in the message"
        ust eval "$NOFILE" --grid=7x
        usage_checks && err_has "'7x'"
    fi
    if have strain usage; then
        usage_case strain "$NOFILE" --direction 1,2
        usage_case strain "$NOFILE" --direction 1,2,3,4
        usage_case strain "$NOFILE" --direction a,b,c
        usage_case strain "$NOFILE" --direction 1,,3
        usage_case strain "$NOFILE" --direction 0,0,0
        usage_case strain "$NOFILE" --direction nan,0,1
        usage_case strain "$NOFILE" --direction
        usage_case strain "$NOFILE" --grid 3
        usage_case strain "$NOFILE" --grid 1x5
        usage_case strain "$NOFILE" --method bogus
        usage_case strain "$NOFILE" --material nosuch
        usage_case strain "$NOFILE" --thickness -1
        usage_case strain "$NOFILE" --thickness abc
        usage_case strain "$NOFILE" --n 2
        usage_case strain "$NOFILE" --flc bogus
        usage_case strain "$NOFILE" --margin 5
        usage_case strain "$NOFILE" --csv
        usage_case strain "$NOFILE" --vtk -
        usage_case strain "$NOFILE" --surface x
        usage_case strain
    fi
    if have develop usage; then
        usage_case develop "$NOFILE" --grid 3
        usage_case develop "$NOFILE" --grid 1x5
        usage_case develop "$NOFILE" --direction 1,2
        usage_case develop "$NOFILE" --direction 0,0,0
        usage_case develop "$NOFILE" --method bogus
        usage_case develop "$NOFILE" --epsilon abc
        usage_case develop "$NOFILE" --epsilon
        usage_case develop "$NOFILE" --svg
        usage_case develop "$NOFILE" --dxf
        usage_case develop "$NOFILE" --csv
        usage_case develop "$NOFILE" --iges
        usage_case develop --grid-file
        usage_case develop
    fi
    if have visibility usage; then
        usage_case visibility "$NOFILE" --grid 3
        usage_case visibility "$NOFILE" --grid 1x5
        usage_case visibility "$NOFILE" --direction 1,2
        usage_case visibility "$NOFILE" --direction 0,0,0
        usage_case visibility "$NOFILE" --min-draft abc
        usage_case visibility "$NOFILE" --min-draft
        usage_case visibility --normals
        usage_case visibility
    fi
    if have report usage; then
        usage_case report "$NOFILE" --grid 3
        usage_case report "$NOFILE" --direction 1,2
        usage_case report "$NOFILE" --out
        usage_case report
    fi
    if have render usage; then
        usage_case render "$NOFILE" --size 3
        usage_case render
    fi
    if have animate usage; then
        usage_case animate "$NOFILE" --frames abc
        usage_case animate
    fi

    begin "usage: --arena-bytes without a value"
    ust info "$FIX/plane.igs" --arena-bytes
    usage_checks
    for v in abc 12k -5 0 100 99999999999999999999999; do
        begin "usage: --arena-bytes $v"
        ust info "$FIX/plane.igs" --arena-bytes "$v"
        usage_checks && err_has 'arena-bytes'
    done
fi

# ---- 2. Broken and hostile input ------------------------------------------------------

# expect_bad NAME: sets LINE and WORD, the line the error must name and a word it must
# have, per fixture (a file added later is still checked for the generic rules).
expect_bad() {
    case "$1" in
    absurd_count) LINE=7 WORD='need [0-9]+ parameters' ;;
    binary) LINE=1 WORD=binary ;;
    compressed) LINE=1 WORD=compressed ;;
    cycle124) LINE=5 WORD=cycle ;;
    decreasing_knots) LINE=7 WORD=decrease ;;
    fuzz_overflow) LINE=6 WORD=overflow ;;
    nan) LINE=8 WORD=NaN ;;
    no_terminate) LINE=8 WORD=Terminate ;;
    pointer) LINE=5 WORD=pointer ;;
    pointer_type) LINE=18 WORD='not a surface' ;;
    range) LINE=8 WORD=range ;;
    truncated) LINE=8 WORD=truncated ;;
    wrong_line_count) LINE=7 WORD='record delimiter' ;;
    wrong_terminate) LINE=9 WORD=Terminate ;;
    zero_weight) LINE=7 WORD=weight ;;
    *) LINE= WORD=. ;;
    esac
}

if want bad; then
    for f in "$BAD"/*.igs; do
        [ -f "$f" ] || continue
        b=${f##*/}
        expect_bad "${b%.igs}"
        begin "bad: info $f"
        ust info "$f"
        rc_is 1 && err_format "$f" "$LINE" && err_has "$WORD"
        begin "bad: info --json $f"
        ust info --json "$f"
        rc_is 1 && err_format "$f" "$LINE" && err_has "$WORD" && json_ok "$T/out" file:str
        begin "bad: eval $f"
        ust eval --grid 5x5 "$f"
        rc_is 1 && out_empty && err_format "$f" "$LINE" && err_has "$WORD"
        begin "bad: eval $f from standard input"
        ust_in "$f" eval --grid 5x5 -
        rc_is 1 && out_empty && err_format - "$LINE" && err_has "$WORD"
        for c in strain develop visibility; do
            eval "_h=\$HAVE_$c"
            [ "$_h" = 1 ] || continue
            begin "bad: $c $f"
            ust --quiet $c --grid 5x5 "$f"
            later $c || { rc_is 1 && out_empty && err_format "$f" "$LINE" && err_has "$WORD"; }
        done
    done

    begin "bad: info of a missing file names the OS reason"
    ust info "$T/no-such-file.igs"
    rc_is 1 && out_empty && err_format "$T/no-such-file.igs" && err_has 'No such file or directory'
    begin "bad: eval of a missing file names the OS reason"
    ust eval --grid 3x3 "$T/no-such-file.igs"
    rc_is 1 && out_empty && err_format "$T/no-such-file.igs" && err_has 'No such file or directory'
    begin "bad: info of a directory"
    ust info "$T/o"
    rc_is 1 && out_empty && err_format "$T/o" && err_has 'directory'
    if [ "$IS_ROOT" = 0 ]; then
        cp "$FIX/plane.igs" "$T/unreadable.igs"
        chmod 000 "$T/unreadable.igs"
        begin "bad: info of an unreadable file"
        ust info "$T/unreadable.igs"
        rc_is 1 && err_format "$T/unreadable.igs" && err_has 'Permission denied'
    else
        skip "unreadable-file(root)"
    fi
    : >"$T/empty.igs"
    begin "bad: info of an empty file"
    ust info "$T/empty.igs"
    rc_is 1 && err_format "$T/empty.igs" && err_has 'empty'
    begin "bad: info of empty standard input"
    ust info -
    rc_is 1 && err_format - && err_has 'empty'
    begin "bad: info with standard input closed"
    "$UNSTAMP" $ARENA_ARGS info - <&- >"$T/out" 2>"$T/err"
    RC=$?
    crash_check "info - <&-" && rc_is 1 && err_format -
    printf 'this is not an IGES file\n' >"$T/text.igs"
    begin "bad: info of a text file"
    ust info "$T/text.igs"
    rc_is 1 && err_format "$T/text.igs" && err_has 'IGES'
    for a in 4096 8192; do
        begin "bad: --arena-bytes $a cannot hold the file, and the message says so"
        ust info "$FIX/hood.igs" --arena-bytes $a
        rc_is 1 && out_empty && err_format "$FIX/hood.igs" && err_has 'arena-bytes'
        begin "bad: --arena-bytes $a cannot hold standard input"
        ust_in "$FIX/hood.igs" eval --grid 3x3 - --arena-bytes $a
        rc_is 1 && out_empty && err_format - && err_has 'arena-bytes'
    done
    begin "bad: an arena that cannot be reserved"
    ust info "$FIX/plane.igs" --arena-bytes 9000000000000000000
    rc_is 1 && out_empty && err_has 'arena'
    begin "bad: --arena-bytes 65536 too small for the grid"
    ust eval --grid 100x100 "$FIX/hood.igs" --arena-bytes 65536
    rc_is 1 && out_empty && err_format "$FIX/hood.igs" && err_has 'arena-bytes'
    begin "bad: --surface names a transformation, not a surface"
    ust eval --grid 3x3 --surface 3 "$FIX/chain124.igs"
    rc_is 1 && out_empty && err_format "$FIX/chain124.igs" && err_has 'not a surface'
    begin "bad: --surface names no entity"
    ust eval --grid 3x3 --surface 99 "$FIX/plane.igs"
    rc_is 1 && out_empty && err_format "$FIX/plane.igs" && err_has 'DE 99'
    begin "bad: a file with no surface"
    ust eval --grid 3x3 "$FIX/composite.igs"
    rc_is 1 && out_empty && err_format "$FIX/composite.igs" && err_has 'no surface'
    begin "bad: a defective surface blocks the default choice"
    ust eval --grid 3x3 "$BAD/pointer_type.igs"
    rc_is 1 && out_empty && err_has -- '--surface'
    begin "bad: ... but the good surface can be chosen by --surface"
    ust eval --grid 3x3 --surface 1 "$BAD/pointer_type.igs"
    rc_is 0 && csv_eval_ok "$T/out" 3 3 && err_has 'warning'

    # Degenerate surfaces made from the plane, columns kept (P lines 8 and 9).
    P=$FIX/plane.igs
    sed -e '8,9s/-150\./0.000/g; 8,9s/150\./0.00/g; 8,9s/-100\./0.000/g; 8,9s/100\./0.00/g' \
        "$P" >"$T/deg_point.igs"
    sed -e '8,9s/-100\./0.000/g; 8,9s/100\./0.00/g' "$P" >"$T/deg_line.igs"
    sed -e '9s/0\.,1\.,0\.,1\.;/0.,0.,0.,1.;/' "$P" >"$T/deg_urange.igs"
    sed -e '8s/0\.,0\.,1\.,1\.,0\.,0\.,1\.,1\./0.,0.,0.,0.,0.,0.,1.,1./' "$P" >"$T/deg_knots.igs"
    sed -e '8,9s/-150\./-1D99/g' "$P" >"$T/deg_sliver.igs"
    sed -e '8s/1\.,1\.,1\.,1\.,-150/1.,-1,1.,1.,-150/' "$P" >"$T/deg_negweight.igs"
    sed -e '8s/1\.,1\.,1\.,1\.,-150/1.,1D-300,1.,-150/' "$P" >"$T/deg_tinyweight.igs"
    sed -e '9s/-100\.,0\.,150\./-1D308,0.,1D308/' "$P" >"$T/deg_huge.igs"
    for f in "$T"/deg_*.igs; do
        cmp -s "$f" "$P" && {
            begin "bad: $(basename "$f") differs from the plane"
            no "the sed edit did not apply"
            continue
        }
        begin "bad: degenerate $(basename "$f"): info"
        ust info "$f"
        [ "$RC" = 0 ] || { rc_is 1 && err_format "$f"; }
        begin "bad: degenerate $(basename "$f"): eval"
        ust eval --grid 4x4 "$f"
        if [ "$RC" = 0 ]; then
            csv_eval_ok "$T/out" 4 4
        else
            rc_is 1 && out_empty && err_format "$f"
        fi
        for c in strain develop visibility; do
            eval "_h=\$HAVE_$c"
            [ "$_h" = 1 ] || continue
            begin "bad: degenerate $(basename "$f"): $c"
            ust --quiet $c --grid 4x4 "$f"
            [ "$RC" = 0 ] || { rc_is 1 && out_empty && err_format "$f"; }
        done
    done
    begin "bad: a point surface is refused by eval"
    ust eval --grid 4x4 "$T/deg_point.igs"
    rc_is 1 && err_has 'normal'

    # Truncations of good files at awkward places: never a crash; a refusal is clear.
    for f in plane chain124 trimmed dome; do
        src=$FIX/$f.igs
        size=$(wc -c <"$src")
        for cut in 1 80 81 $((size / 3)) $((size / 2)) $((size - 81)) $((size - 1)); do
            [ "$cut" -gt 0 ] && [ "$cut" -lt "$size" ] || continue
            head -c "$cut" "$src" >"$T/cut.igs"
            begin "bad: $f.igs cut to $cut bytes: info"
            ust info "$T/cut.igs"
            [ "$RC" = 0 ] || { rc_is 1 && err_format "$T/cut.igs"; }
            begin "bad: $f.igs cut to $cut bytes: eval"
            ust eval --grid 3x3 "$T/cut.igs"
            if [ "$RC" = 0 ]; then
                csv_eval_ok "$T/out" 3 3
            else
                rc_is 1 && out_empty && err_format "$T/cut.igs"
            fi
        done
    done
    # Line ends: CRLF, CR and none at all read the same surface.
    awk '{ printf "%s\r\n", $0 }' "$FIX/dome.igs" >"$T/crlf.igs"
    awk '{ printf "%s\r", $0 }' "$FIX/dome.igs" >"$T/cr.igs"
    awk '{ printf "%-80s", $0 }' "$FIX/dome.igs" >"$T/noeol.igs"
    for v in crlf cr noeol; do
        begin "input: dome with $v line ends evaluates the same"
        ust --quiet eval --grid 5x4 "$T/$v.igs"
        rc_is 0 && same_file "$T/out" "$T/dome.csv"
    done
fi

# ---- 3. Atomic outputs --------------------------------------------------------------

if want atomic; then
    O=$T/o
    begin "atomic: eval --out on bad input leaves no file"
    ust eval --grid 3x3 --out "$O/a.csv" "$BAD/nan.igs"
    rc_is 1 && file_absent "$O/a.csv" && no_tmp "$O"
    begin "atomic: eval --out on bad input keeps the existing file"
    cp "$T/keep" "$O/k.csv"
    ust eval --grid 3x3 --out "$O/k.csv" "$BAD/truncated.igs"
    rc_is 1 && same_file "$O/k.csv" "$T/keep" && no_tmp "$O"
    begin "atomic: eval --out with a too small arena leaves no file"
    ust eval --grid 100x100 --out "$O/b.csv" "$FIX/hood.igs" --arena-bytes 65536
    rc_is 1 && file_absent "$O/b.csv" && no_tmp "$O"
    begin "atomic: eval --out with a too small arena keeps the existing file"
    cp "$T/keep" "$O/k.csv"
    ust eval --grid 100x100 --out "$O/k.csv" "$FIX/hood.igs" --arena-bytes 65536
    rc_is 1 && same_file "$O/k.csv" "$T/keep" && no_tmp "$O"
    begin "atomic: eval --out on a usage error keeps the existing file"
    ust eval --grid 1x1 --out "$O/k.csv" "$FIX/plane.igs"
    rc_is 2 && same_file "$O/k.csv" "$T/keep"
    : >"$O/notadir"
    begin "atomic: eval --out into a path through a regular file"
    ust eval --grid 3x3 --out "$O/notadir/x.csv" "$FIX/plane.igs"
    rc_is 1 && out_empty && err_has "$(re_quote "$O/notadir/x.csv")" && err_has 'Not a directory' &&
        no_tmp "$O"
    begin "atomic: eval --out into a missing directory"
    ust eval --grid 3x3 --out "$O/missing/x.csv" "$FIX/plane.igs"
    rc_is 1 && err_has 'No such file or directory' && file_absent "$O/missing"
    mkdir -p "$O/adir"
    begin "atomic: eval --out onto a directory"
    ust eval --grid 3x3 --out "$O/adir" "$FIX/plane.igs"
    rc_is 1 && err_has "$(re_quote "$O/adir")" && no_tmp "$O" && file_absent "$O/adir.tmp"
    if [ "$IS_ROOT" = 0 ]; then
        mkdir -p "$O/ro"
        chmod 555 "$O/ro"
        begin "atomic: eval --out into a read-only directory"
        ust eval --grid 3x3 --out "$O/ro/x.csv" "$FIX/plane.igs"
        rc_is 1 && err_has 'Permission denied' && file_absent "$O/ro/x.csv" && no_tmp "$O"
    else
        skip "read-only-directory(root)"
    fi
    if [ -w /dev/full ]; then
        begin "atomic: eval to a full standard output fails"
        "$UNSTAMP" $ARENA_ARGS eval --grid 3x3 "$FIX/plane.igs" >/dev/full 2>"$T/err"
        RC=$?
        crash_check "eval >/dev/full" && rc_is 1 && err_has 'standard output'
        begin "atomic: info to a full standard output fails"
        "$UNSTAMP" $ARENA_ARGS info "$FIX/plane.igs" >/dev/full 2>"$T/err"
        RC=$?
        crash_check "info >/dev/full" && rc_is 1 && err_has 'standard output'
        begin "atomic: --help to a full standard output fails"
        "$UNSTAMP" --help >/dev/full 2>"$T/err"
        RC=$?
        crash_check "--help >/dev/full" && rc_is 1
    else
        skip "full-stdout(no-/dev/full)"
    fi
    begin "atomic: eval with standard output closed fails"
    "$UNSTAMP" $ARENA_ARGS eval --grid 3x3 "$FIX/plane.igs" >&- 2>"$T/err"
    RC=$?
    crash_check "eval >&-" && rc_is 1
    begin "atomic: eval --out writes what standard output gets"
    ust eval --grid 6x5 "$FIX/dome.igs"
    cp "$T/out" "$T/dome65.csv"
    ust eval --grid 6x5 --out "$O/ok.csv" "$FIX/dome.igs"
    rc_is 0 && out_empty && same_file "$O/ok.csv" "$T/dome65.csv" && no_tmp "$O"
    begin "atomic: eval --out replaces an existing file"
    cp "$T/keep" "$O/k.csv"
    ust eval --grid 6x5 --out "$O/k.csv" "$FIX/dome.igs"
    rc_is 0 && same_file "$O/k.csv" "$T/dome65.csv"
    for j in "" --json; do
        begin "atomic: info $j -o on a refused file leaves no file"
        rm -f "$O/i.txt"
        ust info $j -o "$O/i.txt" "$BAD/truncated.igs"
        rc_is 1 && file_absent "$O/i.txt" && no_tmp "$O"
        begin "atomic: info $j -o on a defective surface leaves no file"
        ust info $j -o "$O/i.txt" "$BAD/zero_weight.igs"
        rc_is 1 && file_absent "$O/i.txt" && no_tmp "$O"
        begin "atomic: info $j -o on a refused file keeps the existing file"
        cp "$T/keep" "$O/k.txt"
        ust info $j -o "$O/k.txt" "$BAD/nan.igs"
        rc_is 1 && same_file "$O/k.txt" "$T/keep"
        begin "atomic: info $j -o writes what standard output gets"
        ust info $j "$FIX/trimmed.igs"
        cp "$T/out" "$T/info.out"
        ust info $j -o "$O/i.txt" "$FIX/trimmed.igs"
        rc_is 0 && out_empty && same_file "$O/i.txt" "$T/info.out"
    done
    begin "atomic: info --out is -o, eval -o is --out"
    ust info --json --out "$O/i2.txt" "$FIX/trimmed.igs"
    rc_is 0 && out_empty && same_file "$O/i2.txt" "$T/info.out" # (the loop's last, --json)
    ust eval --grid 6x5 -o "$O/ok2.csv" "$FIX/dome.igs"
    rc_is 0 && out_empty && same_file "$O/ok2.csv" "$T/dome65.csv"
    begin "atomic: info -o into a path through a regular file"
    ust info -o "$O/notadir/i.txt" "$FIX/plane.igs"
    rc_is 1 && err_has 'Not a directory' && no_tmp "$O"

    if have strain atomic; then
        begin "atomic: strain --csv --vtk on bad input leaves no file"
        ust strain --grid 5x5 --csv "$O/s.csv" --vtk "$O/s.vtk" "$BAD/nan.igs"
        rc_is 1 && file_absent "$O/s.csv" && file_absent "$O/s.vtk" &&
            file_absent "$O/s_blank.vtk" && no_tmp "$O"
        begin "atomic: strain with a too small arena leaves no file"
        ust strain --grid 60x60 --csv "$O/s.csv" --vtk "$O/s.vtk" "$FIX/hood.igs" \
            --arena-bytes 65536
        later strain || { rc_is 1 && file_absent "$O/s.csv" && file_absent "$O/s.vtk" &&
            file_absent "$O/s_blank.vtk" && no_tmp "$O"; }
        begin "atomic: strain --vtk into a path through a regular file"
        ust strain --grid 10x10 --csv "$O/s2.csv" --vtk "$O/notadir/s.vtk" "$FIX/hood.igs"
        later strain || { rc_is 1 && err_has 'Not a directory' && file_absent "$O/s2.csv" &&
            no_tmp "$O"; }
    fi
    if have develop atomic; then
        begin "atomic: develop outputs on bad input leave no file"
        ust develop --grid 5x5 --svg "$O/d.svg" --dxf "$O/d.dxf" --csv "$O/d.csv" \
            --iges "$O/d.igs" "$BAD/nan.igs"
        rc_is 1 && file_absent "$O/d.svg" && file_absent "$O/d.dxf" &&
            file_absent "$O/d.csv" && file_absent "$O/d.igs" && no_tmp "$O"
        begin "atomic: develop with a too small arena leaves no file"
        cp "$T/keep" "$O/k.svg"
        ust develop --grid 60x60 --svg "$O/k.svg" --dxf "$O/d.dxf" --csv "$O/d.csv" \
            --iges "$O/d.igs" "$FIX/hood.igs" --arena-bytes 65536
        rc_is 1 && same_file "$O/k.svg" "$T/keep" && file_absent "$O/d.dxf" &&
            file_absent "$O/d.csv" && file_absent "$O/d.igs" && no_tmp "$O"
        begin "atomic: develop --svg into a path through a regular file"
        ust develop --grid 5x5 --svg "$O/notadir/d.svg" "$FIX/plane.igs"
        rc_is 1 && err_has 'Not a directory' && no_tmp "$O"
    fi
    if have report atomic; then
        begin "atomic: report on bad input leaves no report"
        ust --quiet report "$BAD/nan.igs" --out "$O/rep_bad" --grid 10x10
        rc_is 1 && err_format "$BAD/nan.igs" && file_absent "$O/rep_bad/report.json" &&
            file_absent "$O/rep_bad/report.txt" && file_absent "$O/rep_bad/report.html" &&
            no_tmp "$O"
        begin "atomic: report with a too small arena leaves no report"
        ust report "$FIX/hood.igs" --out "$O/rep_small" --grid 40x40 --arena-bytes 65536
        rc_is 1 && file_absent "$O/rep_small/report.json" &&
            file_absent "$O/rep_small/report.txt" && no_tmp "$O"
        begin "atomic: report --out through a regular file"
        ust report "$FIX/plane.igs" --out "$O/notadir/rep" --grid 10x10
        rc_is 1 && err_has "$(re_quote "$O/notadir")" && no_tmp "$O"
    fi
    begin "atomic: no *.tmp anywhere after all the above"
    no_tmp "$T"
fi

# ---- 4. Standard input and output -----------------------------------------------------

if want stdio; then
    begin "stdio: info - reads standard input"
    ust info --json "$FIX/trimmed.igs"
    grep -v '"file"' "$T/out" >"$T/a.json"
    ust_in "$FIX/trimmed.igs" info --json -
    rc_is 0 && out_has '"file": "-"' && grep -v '"file"' "$T/out" >"$T/b.json" &&
        same_file "$T/a.json" "$T/b.json"
    begin "stdio: info - (text) reads standard input"
    ust_in "$FIX/dome.igs" info -
    rc_is 0 && out_has '^file: +-$' && out_has 'default DE 1'
    begin "stdio: info -o - writes standard output"
    ust info --json -o - "$FIX/trimmed.igs"
    rc_is 0 && grep -v '"file"' "$T/out" >"$T/b.json" && same_file "$T/a.json" "$T/b.json"
    begin "stdio: eval - reads standard input"
    ust_in "$FIX/dome.igs" --quiet eval --grid 5x4 -
    rc_is 0 && err_empty && csv_eval_ok "$T/out" 5 4 && same_file "$T/out" "$T/dome.csv"
    begin "stdio: eval --out - writes standard output"
    ust --quiet eval --grid 5x4 --out - "$FIX/dome.igs"
    rc_is 0 && same_file "$T/out" "$T/dome.csv"
    begin "stdio: a bad file on standard input is named '-'"
    ust_in "$BAD/nan.igs" info -
    rc_is 1 && err_has '^unstamp: -:8: ' && err_has 'NaN'
    if have strain stdio; then
        begin "stdio: strain - --csv - writes only the CSV on standard output"
        ust_in "$FIX/dome.igs" strain --grid 8x8 --csv - -
        later strain || { rc_is 0 && [ "$(grep -cv ',' "$T/out")" = 0 ] ||
            no "standard output has lines that are not CSV: $(grep -v ',' "$T/out" | head -n 1)"; }
    fi
    if have develop stdio; then
        begin "stdio: develop - --csv - writes the vertex CSV"
        ust_in "$FIX/dome.igs" develop --grid 8x7 --csv - -
        rc_is 0 && [ "$(head -n 1 "$T/out")" = 'i,j,x,y' ] && [ "$(wc -l <"$T/out")" = 57 ] ||
            no "expected the header i,j,x,y and 56 rows, nothing else"
        begin "stdio: develop --grid-file - reads standard input"
        printf '2 2\n0 0 0\n0 1 0\n1 0 0\n1 1 0\n' >"$T/g22.txt"
        ust_in "$T/g22.txt" develop --grid-file - --json
        rc_is 0 && json_ok "$T/out" vertices=4
    fi
    if have visibility stdio; then
        begin "stdio: visibility --normals - reads standard input"
        printf '0 0 1\n0.1 0 1\n0 0.1 1\n' >"$T/n3.txt"
        ust_in "$T/n3.txt" visibility --normals - --json
        rc_is 0 && json_ok "$T/out" hemispherical=true
    fi
fi

# ---- 5. eval: values ----------------------------------------------------------------

if want eval; then
    for g in 2x2 3x7 17x5; do
        m=${g%x*}
        n=${g#*x}
        for f in plane dome hood sphere cup; do
            begin "eval: $f.igs --grid $g: header, rows, %.17g, finite, unit normals"
            ust eval --grid "$g" "$FIX/$f.igs"
            rc_is 0 && csv_eval_ok "$T/out" "$m" "$n"
        done
    done
    begin "eval: --grid=MxN equals --grid MxN, options in any order"
    ust --quiet eval --grid=5x4 "$FIX/dome.igs"
    rc_is 0 && same_file "$T/out" "$T/dome.csv"
    ust --quiet eval "$FIX/dome.igs" --grid 5X4
    rc_is 0 && same_file "$T/out" "$T/dome.csv"
    begin "eval: output is deterministic"
    ust eval --grid 9x9 "$FIX/twin_peaks.igs"
    cp "$T/out" "$T/tp1.csv"
    ust eval --grid 9x9 "$FIX/twin_peaks.igs"
    rc_is 0 && same_file "$T/out" "$T/tp1.csv"
    begin "eval: numbers carry 17 significant digits"
    ust eval --grid 7x7 "$FIX/dome.igs"
    rc_is 0 && csv_17 "$T/out"
    begin "eval: the plane on a 3x3 grid, exactly"
    ust --quiet eval --grid 3x3 "$FIX/plane.igs"
    cat >"$T/plane33.csv" <<'EOF'
i,j,u,v,x,y,z,nx,ny,nz
0,0,0,0,-150,-100,0,0,0,1
0,1,0,0.5,-150,0,0,0,0,1
0,2,0,1,-150,100,0,0,0,1
1,0,0.5,0,0,-100,0,0,0,1
1,1,0.5,0.5,0,0,0,0,0,1
1,2,0.5,1,0,100,0,0,0,1
2,0,1,0,150,-100,0,0,0,1
2,1,1,0.5,150,0,0,0,0,1
2,2,1,1,150,100,0,0,0,1
EOF
    rc_is 0 && err_empty && same_file "$T/out" "$T/plane33.csv"
    begin "eval: --quiet silences the progress line"
    ust --quiet eval --grid 3x3 "$FIX/plane.igs"
    rc_is 0 && err_empty
    begin "eval: the largest grid side is accepted"
    ust --quiet eval --grid "${GRID_MAX}x2" "$FIX/plane.igs"
    rc_is 0 && [ "$(wc -l <"$T/out")" -eq $((GRID_MAX * 2 + 1)) ] || no "wrong row count"

    # chain124: the plane rotated 90 degrees about z (DE 3), then moved (10, 20, 30) (DE 5).
    begin "eval: chain124.igs has a transform (info)"
    ust info --json "$FIX/chain124.igs"
    rc_is 0 && json_ok "$T/out" surfaces.0.has_transform=true surfaces.0.transform_depth=2
    begin "eval: chain124.igs with its 124 chain applied"
    ust --quiet eval --grid 2x2 "$FIX/chain124.igs"
    cat >"$T/chain.csv" <<'EOF'
i,j,u,v,x,y,z,nx,ny,nz
0,0,0,0,110,-130,30,0,0,1
0,1,0,1,-90,-130,30,0,0,1
1,0,1,0,110,170,30,0,0,1
1,1,1,1,-90,170,30,0,0,1
EOF
    rc_is 0 && csv_close "$T/out" "$T/chain.csv" 1e-12 && csv_eval_ok "$T/out" 2 2 &&
        csv_implicit "$T/out" 1 plane 0 0 1 30
    begin "eval: chain124.igs --no-transform differs and is the plane"
    ust --quiet eval --grid 2x2 --no-transform "$FIX/chain124.igs"
    rc_is 0 && ! cmp -s "$T/out" "$T/chain.csv" && csv_implicit "$T/out" 1 plane 0 0 1 0 &&
        out_has '^0,0,0,0,-150,-100,0,0,0,1$'
    begin "eval: trimmed.igs defaults to the 144 (DE 7, lifted 5 mm)"
    ust --quiet eval --grid 3x3 "$FIX/trimmed.igs"
    rc_is 0 && csv_implicit "$T/out" 1 plane 0 0 1 5
    begin "eval: trimmed.igs --surface 1 is the plain plane"
    ust --quiet eval --grid 3x3 --surface 1 "$FIX/trimmed.igs"
    rc_is 0 && csv_implicit "$T/out" 1 plane 0 0 1 0
    begin "eval: delimiters.igs (other delimiters) reads the plane"
    ust --quiet eval --grid 3x3 "$FIX/delimiters.igs"
    rc_is 0 && same_file "$T/out" "$T/plane33.csv"

    # Points on the analytic surfaces the fixtures were made from (fixtures/README.md).
    chk() {
        _f=$1
        shift
        begin "eval: $_f lies on its analytic surface"
        ust --quiet eval --grid 9x8 "$_f"
        rc_is 0 && csv_eval_ok "$T/out" 9 8 && csv_implicit "$T/out" "$@"
    }
    chk "$FIX/dome.igs" 1 sphere 0 0 -60 100
    chk "$FIX/sphere.igs" 1 sphere 0 0 0 50
    chk "$FIX/saddle.igs" 1 saddle 250
    chk "$FIX/hood.igs" 1 hood 60 400 250
    chk "$FIX/plane.igs" 1 plane 0 0 1 0
    chk "$FIX/tilted_plane.igs" 1 plane 0 -0.5 0.86602540378443865 43.301270189221932
    chk "$FIX/cylinder.igs" 1 cyly 300 0 -212.13203435596427
    # The analytic fixtures written by OpenCascade: their .txt says the surface.
    for txt in "$ANA"/*.txt; do
        [ -f "$txt" ] || continue
        f=${txt%.txt}.igs
        mm=$(sed -n 's/^mm_per_unit: //p' "$txt")
        spec=$(sed -n 's/^check: implicit //p' "$txt" | head -n 1)
        [ -n "$spec" ] || continue
        chk "$f" "$mm" $spec
    done
    begin "eval: the hood in inches evaluates to the hood in millimetres"
    ust --quiet eval --grid 7x6 "$ANA/e_hood.igs"
    cp "$T/out" "$T/hood_mm.csv"
    ust --quiet eval --grid 7x6 "$ANA/e_hood_in.igs"
    rc_is 0 && csv_close "$T/out" "$T/hood_mm.csv" 1e-9
fi

# ---- 6. JSON of info ------------------------------------------------------------------

INFO_SPEC='file:str units:str units_flag:int units_name:str mm_per_unit:num system:str
preprocessor:str sender:str receiver:str file_name:str author:str organization:str date:str
model_date:str iges_version:int drafting_standard:int delimiters:arr delimiters#2
model_scale:num min_resolution:num max_coordinate:num start:str sections:obj sections.S:int
sections.G:int sections.D:int sections.P:int sections.T:int entity_count:int
entity_types:arr entity_types.*.type:int entity_types.*.name:str entity_types.*.count:int
default_surface:int|null surfaces:arr warnings_total:int warnings:arr
surfaces.*.de:int surfaces.*.type:int surfaces.*.form:int surfaces.*.base_de:int
surfaces.*.base_type:int surfaces.*.degree_u:int|null surfaces.*.count_u:int|null
surfaces.*.rational:bool|null surfaces.*.u_range:arr|null surfaces.*.v_range:arr|null
surfaces.*.area_mm2:num|null surfaces.*.has_transform:bool surfaces.*.transform_depth:int
surfaces.*.trimmed:bool surfaces.*.dependent:bool surfaces.*.default:bool
surfaces.*.usable:bool surfaces.*.error:obj|null warnings.*.line:int warnings.*.message:str'

if want json; then
    if [ "$HAVE_PY" = 0 ]; then
        skip "json(no-python3)"
    fi
    for f in "$FIX"/*.igs; do
        begin "json: info --json $f has the documented keys"
        ust info --json "$f"
        # shellcheck disable=SC2086
        rc_is 0 && json_ok "$T/out" $INFO_SPEC
    done
    begin "json: info --json of a refused file is {file, error}"
    ust info --json "$BAD/truncated.igs"
    rc_is 1 && json_ok "$T/out" file:str error:obj error.line=8 error.seq=0 error.col=31 \
        error.section=null error.message:str
    begin "json: a file name that is not UTF-8 still gives valid JSON"
    cp "$FIX/plane.igs" "$T/$(printf 'caf\351.igs')"
    ust info --json "$T/$(printf 'caf\351.igs')"
    rc_is 0 && json_ok "$T/out" file:str
    begin "json: a file name with quotes and backslashes"
    cp "$FIX/plane.igs" "$T/a\"b\\c.igs"
    ust info --json "$T/a\"b\\c.igs"
    rc_is 0 && json_ok "$T/out" file:str
fi

# ---- 7. Other CAD systems' files (../shared/iges) and the analytic fixtures ------------

corpus() {
    for f in "$@"; do
        [ -f "$f" ] || continue
        begin "corpus: info --json $f"
        ust info --json "$f"
        if [ "$RC" = 1 ]; then
            err_format "$f" && json_ok "$T/out" file:str
            continue
        fi
        rc_is 0 || continue
        # shellcheck disable=SC2086
        json_ok "$T/out" $INFO_SPEC || continue
        begin "corpus: info (text) $f"
        ust info "$f"
        rc_is 0 && out_has '^surfaces: '
        # The usable surfaces: table rows whose status is "ok" (python costs more).
        des=$(awk '/^[* ] +[0-9]+ +1(28|43|44) / && /  ok(, [a-z, ]+)?$/ {
            sub(/^\*/, " "); split($0, a, " "); printf "%s ", a[1] }' "$T/out")
        for de in $des; do
            begin "corpus: eval --grid 5x5 --surface $de $f"
            ust --quiet eval --grid 5x5 --surface "$de" "$f"
            rc_is 0 && csv_eval_ok "$T/out" 5 5
        done
        if [ -n "$des" ]; then
            begin "corpus: eval --grid 5x5 $f (the default surface)"
            ust --quiet eval --grid 5x5 "$f"
            rc_is 0 && csv_eval_ok "$T/out" 5 5
        fi
    done
}

if want corpus; then
    corpus "$ANA"/*.igs
    if [ -d "$SHARED" ]; then
        corpus "$SHARED"/*.igs "$SHARED"/*.iges "$SHARED"/*.IGS "$SHARED"/*.IGES
    else
        skip "shared-corpus(absent)"
    fi
fi

# ---- 8. Commands of later modules: run once they land --------------------------------

if want strain && have strain; then
    STRAIN_SPEC='major.max:num major.min:num minor.max:num minor.min:num equivalent.max:num
equivalent.mean:num thinning.max:num fld0_pct:num zones:obj zones.*.count:int
zones.*.area_fraction:num material:obj|str'
    begin "strain: --json has the keys of issue 6"
    ust strain --grid 20x20 --json "$FIX/dome.igs"
    if ! later strain; then
        # shellcheck disable=SC2086
        rc_is 0 && json_ok "$T/out" $STRAIN_SPEC
        begin "strain: the plane has no strain"
        ust strain --grid 20x20 --json "$FIX/plane.igs"
        # Through the robust development (iterative, then scaled to the exact area) a plane keeps
        # strains at rounding of its iterations, ~1e-8; the exact development gives 1e-16
        # (tests/t_strain.c).
        rc_is 0 && json_ok "$T/out" 'major.max<1e-7' 'minor.min>-1e-7' 'equivalent.max<1e-7'
        begin "strain: --csv F and --vtk F write their files"
        ust strain --grid 12x10 --csv "$T/o/st.csv" --vtk "$T/o/st.vtk" "$FIX/hood.igs"
        rc_is 0 && [ -s "$T/o/st.csv" ] && head -n 1 "$T/o/st.vtk" 2>/dev/null | grep -q '^# vtk DataFile' &&
            head -n 1 "$T/o/st_blank.vtk" 2>/dev/null | grep -q '^# vtk DataFile' || no "missing or bad file"
        begin "strain: --material and --thickness/--n"
        ust strain --grid 10x10 --json --material DP600 "$FIX/dome.igs"
        rc_is 0 && json_ok "$T/out" fld0_pct:num
        ust strain --grid 10x10 --json --thickness 0.8 --n 0.18 "$FIX/dome.igs"
        rc_is 0 && json_ok "$T/out" 'fld0_pct>29.6' 'fld0_pct<29.8'
        begin "strain: a developable cylinder has (almost) no strain"
        ust strain --grid 40x40 --json "$FIX/cylinder.igs"
        rc_is 0 && json_ok "$T/out" 'equivalent.max<1e-2'
    fi
fi

if want develop && have develop; then
    DEVELOP_SPEC='area_3d:num area_2d:num area_diff_pct:num flipped_triangles:int vertices:int
method:str time_ms:num peak_bytes:int outline:points'
    begin "develop: --json has the keys of issue 5"
    ust develop --grid 20x20 --json "$FIX/dome.igs"
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $DEVELOP_SPEC flipped_triangles=0
    begin "develop: vertices counts the grid"
    ust develop --grid 10x7 --json "$FIX/plane.igs"
    rc_is 0 && json_ok "$T/out" vertices=70
    for meth in robust thesis; do
        begin "develop: --method $meth on the plane conserves area"
        ust develop --grid 10x10 --method "$meth" --json "$FIX/plane.igs"
        rc_is 0 && json_ok "$T/out" method="\"$meth\"" 'area_diff_pct<0.01' 'area_diff_pct>-0.01'
    done
    begin "develop: --csv F has i,j,x,y and m*n rows"
    ust develop --grid 9x7 --csv "$T/o/dv.csv" "$FIX/hood.igs"
    rc_is 0 && [ "$(head -n 1 "$T/o/dv.csv" 2>/dev/null)" = 'i,j,x,y' ] &&
        [ "$(wc -l <"$T/o/dv.csv" 2>/dev/null)" -eq 64 ] || no "bad CSV $T/o/dv.csv"
    begin "develop: --svg and --dxf write their files"
    ust develop --grid 9x7 --svg "$T/o/dv.svg" --dxf "$T/o/dv.dxf" "$FIX/hood.igs"
    rc_is 0 && grep -q '<svg' "$T/o/dv.svg" && grep -q 'EOF' "$T/o/dv.dxf" ||
        no "bad or missing output"
    begin "develop: --iges writes the blank, and it reads back"
    ust develop --grid 9x7 --iges "$T/o/dv.igs" "$FIX/hood.igs"
    later develop || { rc_is 0 && "$UNSTAMP" $ARENA_ARGS info "$T/o/dv.igs" >/dev/null 2>&1 ||
        no "$T/o/dv.igs does not read back"; }
    # Coarse grids and surfaces with no boundary: a sane blank or a clear refusal.
    for f in plane dome cup hood saddle cylinder sphere; do
        for g in 2x2 3x3 4x4; do
            begin "develop: $f.igs --grid $g: a sane blank or a clear refusal"
            ust --quiet develop --grid $g --json "$FIX/$f.igs"
            if [ "$RC" = 0 ]; then
                json_ok "$T/out" 'area_diff_pct<1' 'area_diff_pct>-1' flipped_triangles=0
            else
                rc_is 1 && err_format "$FIX/$f.igs"
            fi
        done
    done
    begin "develop: --grid-file from eval's points equals the IGES run"
    ust --quiet eval --grid 12x9 "$FIX/dome.igs"
    { echo "12 9"; awk -F, 'NR > 1 { print $5, $6, $7 }' "$T/out"; } >"$T/grid.txt"
    ust develop --grid 12x9 --json "$FIX/dome.igs"
    cp "$T/out" "$T/dev_igs.json"
    ust develop --grid-file "$T/grid.txt" --json
    rc_is 0 && json_ok "$T/out" vertices=108 area_3d:num
    if live && [ "$HAVE_PY" = 1 ]; then
        "$PY" - "$T/dev_igs.json" "$T/out" <<'EOF' || no "area_3d differs between the grid file and the IGES run"
import json, sys
a = json.load(open(sys.argv[1]))["area_3d"]
b = json.load(open(sys.argv[2]))["area_3d"]
sys.exit(0 if abs(a - b) <= 1e-9 * abs(a) else 1)
EOF
    fi
    printf '3 3\n0 0 0\n0 1 0\n' >"$T/grid_short.txt"
    printf '2 2\n0 0 0\n0 1 x\n1 0 0\n1 1 0\n' >"$T/grid_word.txt"
    printf '2 2\n0 0 0\n0 1 nan\n1 0 0\n1 1 0\n' >"$T/grid_nan.txt"
    printf '1 1\n0 0 0\n' >"$T/grid_small.txt"
    printf '99999999 99999999\n0 0 0\n' >"$T/grid_huge.txt"
    printf '' >"$T/grid_empty.txt"
    for g in short word nan small huge empty; do
        begin "develop: --grid-file with a $g grid fails clearly"
        ust develop --grid-file "$T/grid_$g.txt" --json
        rc_is 1 && err_format "$T/grid_$g.txt"
    done
    begin "develop: --direction develops for another punch direction"
    ust develop --grid 10x10 --direction 0,0,1 --json "$FIX/dome.igs"
    rc_is 0 && json_ok "$T/out" area_2d:num
fi

if want visibility && have visibility; then
    VIS_SPEC='hemispherical:bool direction:vec3|null best_direction:vec3|null
best_min_draft_deg:num|null given_direction_min_draft_deg:num undercut_triangles:int
undercut_area:num'
    begin "visibility: --json has the keys of issue 7; the dome is stampable"
    ust visibility --grid 20x20 --json "$FIX/dome.igs"
    # shellcheck disable=SC2086
    rc_is 0 && json_ok "$T/out" $VIS_SPEC hemispherical=true direction:unit3 undercut_triangles=0
    for f in s_shape sphere; do
        begin "visibility: $f.igs is not stampable in one direction"
        ust visibility --grid 20x20 --json "$FIX/$f.igs"
        rc_is 0 && json_ok "$T/out" hemispherical=false direction:null
    done
    begin "visibility: --normals F, all in one hemisphere"
    printf '0 0 1\n0.3 0 1\n0 -0.3 1\n' >"$T/n_ok.txt"
    ust visibility --normals "$T/n_ok.txt" --json
    rc_is 0 && json_ok "$T/out" hemispherical=true
    begin "visibility: --normals F, two antipodal normals"
    printf '0 0 1\n0 0 -1\n' >"$T/n_anti.txt"
    ust visibility --normals "$T/n_anti.txt" --json
    rc_is 0 && json_ok "$T/out" hemispherical=false
    printf '0 0 1\n0 x 1\n' >"$T/n_word.txt"
    printf '0 0 1\n0 0\n' >"$T/n_short.txt"
    printf '0 0 1\nnan 0 1\n' >"$T/n_nan.txt"
    printf '0 0 1\n0 0 0\n' >"$T/n_zero.txt"
    for n in word short nan zero; do
        begin "visibility: --normals with a $n line fails at its line"
        ust visibility --normals "$T/n_$n.txt" --json
        rc_is 1 && err_has "^unstamp: $(re_quote "$T/n_$n.txt"):2: "
    done
    begin "visibility: --direction and --min-draft"
    ust visibility --grid 20x20 --direction 0,0,1 --min-draft 3 --json "$FIX/dome.igs"
    rc_is 0 && json_ok "$T/out" given_direction_min_draft_deg:num
fi

if want report && have report; then
    begin "report: writes report.txt, report.json, report.html"
    ust report "$FIX/hood.igs" --out "$T/rep" --grid 20x20
    rc_is 0 && [ -s "$T/rep/report.txt" ] && [ -s "$T/rep/report.json" ] &&
        [ -s "$T/rep/report.html" ] || no "missing report files in $T/rep"
    begin "report: report.json has part, blank, strain and visibility objects"
    json_ok "$T/rep/report.json" part:obj blank:obj strain:obj visibility:obj
    begin "report: report.html needs no network"
    live && grep -Eiq '(src|href)="(https?:)?//' "$T/rep/report.html" &&
        no "report.html loads from the network: $(grep -Eio '(src|href)="(https?:)?//[^"]*' "$T/rep/report.html" | head -n 1)"
    begin "report: pictures are PNG and GIF files"
    for p in "$T"/rep/*.png; do
        [ -f "$p" ] || {
            no "no PNG in the report"
            break
        }
        [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || no "$p is not a PNG"
    done
    for p in "$T"/rep/*.gif; do
        [ -f "$p" ] || {
            no "no GIF in the report"
            break
        }
        head -c 6 "$p" | grep -Eq '^GIF8[79]a$' || no "$p is not a GIF"
    done
    begin "report: the blank as DXF, SVG and IGES; strains as VTK; CSVs"
    for e in dxf svg igs vtk csv; do
        ls "$T"/rep/*."$e" >/dev/null 2>&1 || no "no .$e file in the report"
    done
    begin "report: no temporary files"
    no_tmp "$T/rep"
    begin "report: --quiet prints nothing on success"
    ust report "$FIX/plane.igs" --out "$T/rep2" --grid 10x10 --quiet
    rc_is 0 && err_empty
fi

# ---- render and animate --------------------------------------------------------------

# png_wh FILE: "W H" from the PNG's IHDR chunk.
png_wh() {
    od -An -tu1 -j16 -N8 "$1" | awk '{print $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'
}

# is_png FILE W H: FILE is a PNG of W x H pixels; queued for the zlib check at the end.
is_png() {
    live || return 1
    [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || {
        no "$1 is not a PNG"
        return 1
    }
    [ "$(png_wh "$1")" = "$2 $3" ] || no "$1 is $(png_wh "$1"), expected $2 $3"
    live && echo "$1" >>"$T/pngs"
}
: >"$T/pngs"

if want render && have render; then
    mkdir -p "$T/r"
    begin "render: bad input leaves no image"
    ust render "$BAD/nan.igs" --view part --out "$T/o/rbad.png" --size 64x64
    rc_is 1 && file_absent "$T/o/rbad.png" && no_tmp "$T/o"
    begin "render: a truncated file is reported at its line"
    ust render "$BAD/truncated.igs" --view part --out "$T/o/rbad.png"
    rc_is 1 && err_format "$BAD/truncated.igs" 8 && file_absent "$T/o/rbad.png"
    begin "render: out of arena memory: exit 1, no image, no temporary"
    ust render "$FIX/hood.igs" --view part --out "$T/o/rmem.png" --arena-bytes 300000
    rc_is 1 && err_has 'arena' && file_absent "$T/o/rmem.png" && no_tmp "$T/o"
    begin "render: an unwritable output"
    ust render "$FIX/hood.igs" --view part --size 64x64 --out "$T/no/such/dir/x.png"
    rc_is 1 && err_format "$T/no/such/dir/x.png"
    # Usage: options are checked before any work, and only where they apply.
    begin "render usage: an unknown image type"
    ust render "$FIX/hood.igs" --view part --out "$T/r/x.jpg"
    usage_checks && file_absent "$T/r/x.jpg"
    for a in "--view nope" "--view part --field major" \
        "--view strain --field shear" "--view forming --w 1.5" "--view part --size 4x4" \
        "--view forming --start up" "--view part --camera-eye 0,0,900" \
        "--view dieset --die width=3" "--view fld --camera-dir 0,0,1" \
        "--view strain --field zone --ramp viridis" "--view gauss --footprint over" \
        "--view forming --thesis-start --start flat" "--view part --frobnicate"; do
        begin "render usage: $a"
        # shellcheck disable=SC2086
        ust render "$FIX/hood.igs" $a --out "$T/r/u.png"
        usage_checks && err_has "see 'unstamp render --help'" && file_absent "$T/r/u.png"
    done
    begin "render: --help names the views and the camera options"
    ust render --help
    rc_is 0 && out_has 'dieset' && out_has '--camera-dir' && out_has '--ortho' &&
        out_has '--thesis-start'
    # Every view, on the hood and on the other fixtures where they show more.
    for c in "part hood" "blank hood" "strain hood" "fld hood" "gauss hood" "dieset hood" \
        "forming hood" "blank pan --footprint beside" "strain pan --field zone --on part" \
        "strain cup --field thinning --on blank --ramp viridis --bands 8" \
        "strain pan --field minor --smooth --range -0.2,0.2" "fld pan --material DP600" \
        "gauss s_shape --inward" "dieset pan --transparent --die clearance=2" \
        "forming pan --start flat --w 0.4" "forming cup --thesis-start --w 0.7" \
        "forming dome --start thesis --w 0" "part saddle --camera-dir 0,0,1 --ortho" \
        "part hood --camera-eye 900,-900,700 --camera-target 0,0,0 --fov 40" \
        "part fan --zoom 1.5 --no-grid --title none"; do
        # shellcheck disable=SC2086
        set -- $c
        v=$1
        f=$2
        shift 2
        n=$(echo "$v-$f$*" | tr -c 'a-z0-9\n' '_')
        begin "render: --view $v of $f.igs $*"
        ust render "$FIX/$f.igs" --view "$v" "$@" --grid 40x40 --size 160x120 \
            --out "$T/r/$n.png"
        later render && continue
        rc_is 0 && out_empty && is_png "$T/r/$n.png" 160 120 && no_tmp "$T/r"
    done
    begin "render: the camera changes the picture, and the same command the same bytes"
    ust render "$FIX/hood.igs" --view part --grid 40x40 --size 160x120 --out "$T/r/p1.png"
    rc_is 0
    ust render "$FIX/hood.igs" --view part --grid 40x40 --size 160x120 --out "$T/r/p2.png"
    rc_is 0 && same_file "$T/r/p1.png" "$T/r/p2.png"
    ust render "$FIX/hood.igs" --view part --grid 40x40 --size 160x120 --camera-dir 0,0,1 \
        --out "$T/r/p3.png"
    rc_is 0 && cmp -s "$T/r/p1.png" "$T/r/p3.png" && no "--camera-dir changed nothing"
    begin "render: --out - is a binary PPM on standard output"
    ust render "$FIX/hood.igs" --view part --grid 20x20 --size 96x72 --out -
    rc_is 0 && { [ "$(head -c 13 "$T/out" | od -An -c | tr -d ' \n')" = 'P6\n9672\n255\n' ] &&
        [ "$(wc -c <"$T/out" | tr -d ' ')" -eq $((13 + 96 * 72 * 3)) ] || no "not a 96x72 P6"; }
    begin "render: .ppm and .gif by the extension"
    ust render "$FIX/hood.igs" --view gauss --grid 20x20 --size 96x72 --out "$T/r/g.ppm"
    rc_is 0 && { [ "$(head -c 2 "$T/r/g.ppm")" = P6 ] || no "not P6"; }
    ust render "$FIX/hood.igs" --view gauss --grid 20x20 --size 96x72 --out "$T/r/g.gif"
    rc_is 0 && { [ "$(head -c 6 "$T/r/g.gif")" = GIF89a ] || no "not a GIF"; }
fi

if want animate && have animate; then
    mkdir -p "$T/an"
    begin "animate: bad input leaves no output"
    ust animate "$BAD/nan.igs" --frames 3 --out "$T/o/anim"
    rc_is 1 && err_format "$BAD/nan.igs" && no_tmp "$T/o"
    for a in "--out $T/an/u" "--frames 1 --out $T/an/u" "--frames 3 --out -" \
        "--frames 3 --out $T/an/u --gif-only --frames-only" \
        "--frames 3 --out $T/an/u --frames-only --delay 9"; do
        begin "animate usage: $a"
        # shellcheck disable=SC2086
        ust animate "$FIX/pan.igs" $a
        usage_checks && file_absent "$T/an/u"
    done
    begin "animate: frames, GIF, progress (flat start)"
    ust animate "$FIX/pan.igs" --frames 3 --start flat --grid 30x30 --size 80x64 --out "$T/an/a"
    rc_is 0 && err_has 'frame 3/3' && is_png "$T/an/a/frame_0000.png" 80 64 &&
        is_png "$T/an/a/frame_0002.png" 80 64 && file_absent "$T/an/a/frame_0003.png" &&
        { [ "$(head -c 6 "$T/an/a/forming.gif")" = GIF89a ] || no "no GIF"; }
    live && cmp -s "$T/an/a/frame_0000.png" "$T/an/a/frame_0002.png" && no "first = last frame"
    no_tmp "$T/an"
    if command -v identify >/dev/null 2>&1; then
        live && { [ "$(identify "$T/an/a/forming.gif" 2>/dev/null | wc -l | tr -d ' ')" = 3 ] ||
            no "identify does not see 3 frames"; }
    fi
    begin "animate: --gif-only, --quiet (thesis start on a rational part)"
    ust animate "$FIX/cup.igs" --frames 4 --thesis-start --grid 24x24 --size 80x64 --gif-only \
        --quiet --out "$T/an/b"
    rc_is 0 && err_empty && file_absent "$T/an/b/frame_0000.png" &&
        { [ -f "$T/an/b/forming.gif" ] || no "no GIF"; }
    begin "animate: --frames-only"
    ust animate "$FIX/pan.igs" --frames 2 --start flat --grid 20x20 --size 80x64 --frames-only \
        --out "$T/an/c"
    rc_is 0 && is_png "$T/an/c/frame_0001.png" 80 64 && file_absent "$T/an/c/forming.gif"
    begin "animate: the developed-blank start (the default)"
    ust animate "$FIX/hood.igs" --frames 2 --grid 30x30 --size 80x64 --out "$T/an/d"
    if ! later animate; then
        rc_is 0 && { [ -f "$T/an/d/forming.gif" ] || no "no GIF"; }
    fi
    begin "animate: a frame that cannot be written fails the run and removes its frames"
    mkdir -p "$T/an/e/frame_0001.png"
    ust animate "$FIX/pan.igs" --frames 3 --start flat --grid 20x20 --size 80x64 --out "$T/an/e"
    rc_is 1 && file_absent "$T/an/e/frame_0000.png" && file_absent "$T/an/e/forming.gif" &&
        no_tmp "$T/an/e"
    begin "animate: a file where the folder should be"
    : >"$T/an/file"
    ust animate "$FIX/pan.igs" --frames 2 --start flat --size 80x64 --out "$T/an/file"
    rc_is 1 && err_format "$T/an/file"
fi

# ---- 9. Issue 9 as a new user reads it: conventions, the report in depth ---------------
# Each defect the review of issue 9 found has a case here (report --out -, report help
# listing options it refuses, partial reports, develop's two standard outputs, the man
# page's coverage, '--', ...).

# py_case NAME SCRIPT ARGS...: runs a python3 check now; it prints "ok" or a reason.
py_case() {
    _n=$1
    shift
    begin "$_n"
    if [ "$HAVE_PY" != 1 ]; then
        TOPEN=0
        skip "python(no-python3)"
        return 1
    fi
    _r=$("$PY" - "$@" 2>&1 <"$T/py_$$.py")
    [ "$_r" = ok ] || no "$(printf '%s' "$_r" | head -n 3 | tr '\n' ' ')"
}

# The usage cases of group help, for the groups below when help is not selected.
NOFILE="$T/no-such-file.igs"
usage_case() {
    _c=$1
    shift
    begin "usage: unstamp $_c $*"
    ust "$_c" "$@"
    usage_checks
}

# ust_at DIR ARGS...: runs the tool with DIR as working directory (for names like '-x').
case $UNSTAMP in
/*) UNSTAMP_ABS=$UNSTAMP ;;
*) UNSTAMP_ABS=$PWD/$UNSTAMP ;;
esac
ust_at() {
    _d=$1
    shift
    # shellcheck disable=SC2086
    (cd "$_d" && $CLI_WRAP "$UNSTAMP_ABS" $ARENA_ARGS "$@" </dev/null >"$T/out" 2>"$T/err")
    RC=$?
    crash_check "$*"
}

if want conv; then
    # The man page lists, in each command's section, every long option of its --help.
    sed 's/\\-/-/g; s/\\f[BIRP]//g; s/\\://g' doc/unstamp.1 >"$T/man.txt"
    for c in $COMMANDS; do
        have "$c" conv || continue
        begin "conv: the man page's section on $c names every option of '$c --help'"
        awk -v c="$c" '/^\.S[HS] /{ins = ($0 ~ "^\\.SS \"" c " ")} ins' "$T/man.txt" \
            >"$T/man_$c.txt"
        [ -s "$T/man_$c.txt" ] || no "no section .SS \"$c ...\" in doc/unstamp.1"
        "$UNSTAMP" "$c" --help 2>/dev/null | grep -o -- '--[a-z][a-z0-9-]*' | sort -u |
            grep -Ev -- '^--(help|quiet|arena-bytes|version)$' >"$T/opts_$c"
        while read -r _o; do
            live || break
            grep -q -- "$_o" "$T/man_$c.txt" || no "$_o is not in the man page's section on $c"
        done <"$T/opts_$c"
    done
    begin "conv: the man page's global options are those of 'unstamp --help'"
    "$UNSTAMP" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u >"$T/opts_global"
    while read -r _o; do
        live || break
        grep -q -- "$_o" "$T/man.txt" || no "$_o is not in the man page"
    done <"$T/opts_global"
    if command -v groff >/dev/null 2>&1; then
        begin "conv: the man page renders without a groff warning"
        groff -man -ww -z doc/unstamp.1 >"$T/out" 2>"$T/err"
        [ -s "$T/err" ] && no "groff: $(head -n 2 "$T/err" | tr '\n' ' ')"
    fi

    # Every command that reads an IGES file reads '-' (standard input).
    cp "$FIX/plane.igs" "$T/o/-plane.igs"
    for spec in "info" "eval --grid 3x3" "develop --grid 5x5" "strain --grid 5x5" \
        "visibility --grid 5x5" "render --view part --size 64x64 --out $T/o/si.png" \
        "animate --frames 2 --size 64x64 --gif-only --out $T/o/sian" \
        "report --grid 5x5 --size 64x64 --frames 0 --out $T/o/sirep"; do
        # shellcheck disable=SC2086
        set -- $spec
        have "$1" conv || continue
        begin "conv: unstamp $1 - reads standard input"
        # shellcheck disable=SC2086
        ust_in "$FIX/plane.igs" $spec --quiet -
        rc_is 0 && err_empty
        begin "conv: unstamp $1 -- -plane.igs (a file name after --)"
        # shellcheck disable=SC2086
        ust_at "$T/o" $spec --quiet -- -plane.igs
        rc_is 0 && err_empty
        begin "conv: unstamp $1 -plane.igs without -- is an unknown option"
        # shellcheck disable=SC2086
        ust_at "$T/o" $spec -plane.igs
        usage_checks
        begin "conv: unstamp $1 --quiet prints nothing on standard error"
        # shellcheck disable=SC2086
        ust $spec --quiet "$FIX/plane.igs"
        rc_is 0 && err_empty
    done

    # --opt=value everywhere: the same results as --opt value.
    if have report conv; then
        begin "conv: report takes --opt=value for every valued option"
        ust report "$FIX/hood.igs" --out="$T/o/eq" --grid=12x10 --surface=1 --method=robust \
            --epsilon=0.3 --direction=0,0,1 --min-draft=1 --size=96x64 --frames=2 \
            --material=DC06 --thickness=0.9 --n=0.2 --flc=keeler --margin=0.05 --quiet
        rc_is 0 && err_empty && out_empty && grep -q 'DC06, t0 0.90 mm, n 0.200' \
            "$T/o/eq/report.txt" || no "report.txt does not show --material=DC06 --thickness=0.9 --n=0.2"
    fi
    if have develop conv; then
        begin "conv: develop --svg=F --json"
        ust develop "$FIX/hood.igs" --grid=8x8 --svg="$T/o/eq.svg" --json --quiet
        rc_is 0 && [ -s "$T/o/eq.svg" ] || no "no SVG"
    fi
fi

if want report && have report; then
    R=$T/rep9
    begin "report: the summary on standard output is report.txt"
    ust report "$FIX/pan.igs" --out "$R" --grid 24x24 --size 160x128 --frames 4
    rc_is 0 && same_file "$T/out" "$R/report.txt" && err_has 'report: written to'
    begin "report: report.txt holds what issue 9 lists"
    for w in '^Verdict' 'stampable' 'formability' 'units +MM' 'size +[0-9.]+ x [0-9.]+ x' \
        'surfaces +1 in the file' 'surface +DE 1' 'grid +24 x 24' 'outline +[0-9.]+ x [0-9.]+ mm' \
        'utilisation' 'area conservation \(thesis Table 1\)' '3D area mm\^2 +2D area mm\^2' \
        'strain extremes \(thesis Table 2\)' '^ +major ' '^ +minor ' '^ +average ' \
        'zones +(safe|insufficient stretch|pure shear)' 'best direction' 'minimum draft' '^Warnings'; do
        live || break
        grep -Eq -- "$w" "$R/report.txt" || no "report.txt lacks /$w/"
    done
    begin "report: report.txt has no line over 80 columns and no '-0.0000'"
    awk 'length($0) > 80 { print "line " NR " has " length($0) " columns"; exit 1 }' \
        "$R/report.txt" >"$T/long" || no "$(cat "$T/long")"
    live && grep -q -- '-0\.0*[^0-9]' "$R/report.txt" && no "negative zero: $(grep -- '-0\.0*[^0-9]' "$R/report.txt" | head -n 1)"
    begin "report: report.html shows the verdict, every picture and only local files"
    for p in part.png blank.png strain_major.png strain_minor.png thinning.png zones.png \
        fld.png gauss.png dieset.png forming.gif; do
        live || break
        grep -q "<img src=\"$p\"" "$R/report.html" || no "report.html does not show $p"
        [ -s "$R/$p" ] || no "$p is missing"
    done
    grep -o '\(src\|href\)="[^"]*"' "$R/report.html" | sed 's/^[a-z]*="//; s/"$//' >"$T/refs"
    while read -r _ref; do
        live || break
        case $_ref in
        *:* | /* | //*) no "report.html refers to $_ref (not a file beside it)" ;;
        *) [ -f "$R/$_ref" ] || no "report.html refers to $_ref, which is not there" ;;
        esac
    done <"$T/refs"
    live && grep -Eiq '<script|<link|@import|url\(' "$R/report.html" &&
        no "report.html loads a script, a style sheet or a url()"
    live && { grep -q 'Stampable in one stroke' "$R/report.html" &&
        grep -q 'Formability' "$R/report.html" || no "report.html has no verdict table"; }
    begin "report: the pictures are the images render and animate draw"
    for v in "part part" "blank blank" "strain_major strain --field major" \
        "zones strain --field zone" "fld fld" "gauss gauss" "dieset dieset --transparent"; do
        # shellcheck disable=SC2086
        set -- $v
        _p=$1
        shift
        live || break
        ust render "$FIX/pan.igs" --grid 24x24 --size 160x128 --quiet --view "$@" \
            --out "$T/o/r9_$_p.png"
        rc_is 0 && { cmp -s "$T/o/r9_$_p.png" "$R/$_p.png" ||
            no "$_p.png differs from render --view $*"; }
    done
    ust animate "$FIX/pan.igs" --grid 24x24 --size 80x64 --frames 4 --gif-only --quiet \
        --out "$T/o/r9an"
    rc_is 0 && { cmp -s "$T/o/r9an/forming.gif" "$R/forming.gif" ||
        no "forming.gif differs from animate --gif-only"; }

    cat >"$T/py_$$.py" <<'PYEOF'
import json, subprocess, sys
rep, exe, igs, grid = sys.argv[1:5]
r = json.load(open(rep))
want = ["unstamp", "part", "blank", "strain", "visibility", "punch_direction", "pictures",
        "verdict", "warnings"]
if list(r) != want:
    print("top-level keys", list(r), "expected", want); sys.exit()
def stage(*args):
    out = subprocess.run([exe, "--quiet"] + list(args), stdout=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, check=True).stdout
    return json.loads(out)
for name, args, skip in (
        ("blank", ["develop", igs, "--grid", grid, "--json"], {"time_ms", "peak_bytes"}),
        ("strain", ["strain", igs, "--grid", grid, "--json"], set()),
        ("visibility", ["visibility", igs, "--grid", grid, "--json"], set()),
        ("part", ["info", "--json", igs], set())):
    s = stage(*args)
    a = r[name]
    for k in s:
        if k not in a:
            print(name, "lacks", k, "of", args[0], "--json"); sys.exit()
        if k not in skip and s[k] != a[k]:
            print(name + "." + k, "differs from", args[0], "--json"); sys.exit()
    if name != "part" and set(a) != set(s):
        print(name, "has keys", sorted(set(a) - set(s)), "that", args[0], "lacks"); sys.exit()
for k in ("surface_count", "de", "type", "why", "grid", "bbox", "size_mm", "area_true"):
    if k not in r["part"]:
        print("part lacks", k); sys.exit()
v = r["verdict"]
if set(v) != {"stampable", "weakly_stampable", "formability", "reliable", "zero_draft_fraction"}:
    print("verdict keys", sorted(v)); sys.exit()
if not all(isinstance(w, str) for w in r["warnings"]):
    print("warnings are not strings"); sys.exit()
if sorted(r["pictures"]) != sorted(["part.png", "blank.png", "strip.png", "strain_major.png",
        "strain_minor.png", "thinning.png", "zones.png", "fld.png", "gauss.png",
        "dieset.png", "forming.gif"]):
    print("pictures", r["pictures"]); sys.exit()
print("ok")
PYEOF
    py_case "report: report.json holds exactly what info, develop, strain, visibility --json print" \
        "$R/report.json" "$UNSTAMP" "$FIX/pan.igs" 24x24

    cat >"$T/py_$$.py" <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[1]))
words = sys.argv[2:]
ws = " ".join(r["warnings"])
for w in words:
    if w == "-none":
        if r["warnings"]:
            print("warnings given:", ws[:160]); sys.exit()
    elif w not in ws:
        print("no warning with '%s' in: %s" % (w, ws[:200])); sys.exit()
print("ok")
PYEOF
    for spec in "hood 40x40 -none" "pan 24x24 99th%percentile" "s_shape 20x20 no%single%punch%direction" \
        "cup 40x40 parallel%to%the%punch" "trimmed 10x10 trimmed%surface --surface=7"; do
        # shellcheck disable=SC2086
        set -- $spec
        begin "report: $1.igs --grid $2: the summary warns plainly"
        # (a trimmed face is assessed untrimmed only as one surface on its grid: --surface)
        # shellcheck disable=SC2086
        ust report "$FIX/$1.igs" --out "$T/o/w_$1" --grid "$2" ${4:-} --size 64x64 --frames 0 --quiet
        rc_is 0 || continue
        end_case
        py_case "report: $1.igs: report.json's warnings" "$T/o/w_$1/report.json" \
            $(echo "$3" | tr '%' ' ' | sed 's/^/"/; s/$/"/' | tr -d '"')
    done 2>/dev/null
    begin "report: the hood says 'warnings      none' in its verdict"
    grep -q '^  warnings      none' "$T/o/w_hood/report.txt" || no "no 'warnings none'"

    begin "report: --out - is refused (no file or folder named '-')"
    ust_at "$T/o" report "$PWD/$FIX/plane.igs" --out -
    usage_checks && file_absent "$T/o/-/report.txt"
    begin "report: --out '' is refused"
    ust report "$FIX/plane.igs" --out ''
    usage_checks
    begin "report: --help lists no option that report refuses"
    ust report --help
    rc_is 0 && for o in --grid-file --json --svg --dxf --csv --iges; do
        grep -Eq -- "^ +$o( |\$)" "$T/out" && { no "report --help lists $o"; break; }
    done
    live && { grep -c -- '--surface' "$T/out" | grep -qx 1 ||
        no "report --help lists --surface more than once"; }
    for o in --grid-file --json "--svg x.svg"; do
        # shellcheck disable=SC2086
        usage_case report "$NOFILE" --out "$T/o/x" $o
    done
    begin "report: a margin the curve cannot take is refused before the file is read"
    ust report "$NOFILE" --out "$T/o/m" --margin 0.5
    usage_checks && err_has 'margin' && file_absent "$T/o/m"
    begin "report: a missing file leaves no output folder behind"
    ust report "$NOFILE" --out "$T/o/nofolder"
    rc_is 1 && err_has "stage 'read'" && file_absent "$T/o/nofolder"
    # A failed run over an existing report leaves it as it was, byte for byte.
    ust report "$FIX/hood.igs" --out "$T/o/old" --grid 12x12 --size 64x64 --frames 2 --quiet
    (cd "$T/o/old" && cksum ./* >"$T/old.sum")
    for spec in "sphere.igs 20x20 develop" "bad/nan.igs 20x20 read" "cup.igs 3x3 develop"; do
        # shellcheck disable=SC2086
        set -- $spec
        begin "report: a failure in stage '$3' ($1 --grid $2) leaves the old report as it was"
        ust report "$FIX/$1" --out "$T/o/old" --grid "$2" --size 64x64 --frames 2
        rc_is 1 && err_has "stage '$3'" && no_tmp "$T/o/old"
        live && { (cd "$T/o/old" && cksum ./* >"$T/new.sum"); cmp -s "$T/old.sum" "$T/new.sum" ||
            no "the files of the earlier report changed"; }
    done
    begin "report: a picture that cannot be written fails stage 'pictures', nothing changes"
    mkdir -p "$T/o/old/fld.png.tmp"
    ust report "$FIX/hood.igs" --out "$T/o/old" --grid 14x14 --size 64x64 --frames 2
    rc_is 1 && err_has "stage 'pictures'" && err_has 'fld.png'
    rmdir "$T/o/old/fld.png.tmp"
    live && { (cd "$T/o/old" && cksum ./* >"$T/new.sum"); cmp -s "$T/old.sum" "$T/new.sum" ||
        no "the files of the earlier report changed"; } && no_tmp "$T/o/old"
    if [ -z "$CLI_WRAP" ]; then
        # Killed in the middle (SIGTERM, SIGINT): the staged temporaries go, the old report
        # stays. The run is made slow enough (a fine grid, large pictures) to be caught.
        for sig in TERM INT; do
            begin "report: SIGTERM/SIGINT mid-run ($sig) leaves no temporary and the old report"
            "$UNSTAMP" report "$FIX/hood.igs" --out "$T/o/old" --grid 300x300 --size 1600x1200 \
                --frames 60 --quiet --arena-bytes 536870912 </dev/null >/dev/null 2>"$T/err" &
            _pid=$!
            _k=0
            while [ $_k -lt 200 ]; do
                ls "$T/o/old/"*.tmp >/dev/null 2>&1 && break
                kill -0 $_pid 2>/dev/null || break
                sleep 0.05
                _k=$((_k + 1))
            done
            kill -"$sig" $_pid 2>/dev/null
            wait $_pid 2>/dev/null
            RC=$?
            if [ "$RC" -eq 0 ]; then
                TOPEN=0
                skip "kill(the-run-ended-first)"
                (cd "$T/o/old" && cksum ./* >"$T/old.sum")
                continue
            fi
            [ "$RC" -ge 128 ] || no "exit status $RC, expected death by SIG$sig"
            no_tmp "$T/o/old"
            live && { (cd "$T/o/old" && cksum ./* >"$T/new.sum"); cmp -s "$T/old.sum" "$T/new.sum" ||
                no "the files of the earlier report changed"; }
        done
    fi
    begin "report: --quiet prints nothing at all"
    ust report "$FIX/plane.igs" --out "$T/o/q" --grid 6x6 --size 64x64 --frames 0 --quiet
    rc_is 0 && out_empty && err_empty && [ -s "$T/o/q/report.txt" ] || no "no report.txt"
    begin "report: --surface DE: the summary says the surface was asked for with --surface"
    ust report "$FIX/trimmed.igs" --surface 1 --out "$T/o/ts" --grid 5x5 --size 64x64 \
        --frames 0 --quiet
    rc_is 0 && { grep -q 'DE 1 (type 128): asked for with --surface 1' "$T/o/ts/report.txt" ||
        no "report.txt: $(grep '  surface  ' "$T/o/ts/report.txt")"; }
    begin "report: - reads standard input; the summary names the file '-'"
    ust_in "$FIX/plane.igs" report - --out "$T/o/si2" --grid 6x6 --size 64x64 --frames 0 --quiet
    rc_is 0 && grep -q '^  file        -$' "$T/o/si2/report.txt" || no "report.txt does not name '-'"
fi

if want atomic; then
    O9=$T/o9
    mkdir -p "$O9"
    if have develop atomic; then
        begin "atomic: develop --svg - --dxf - is refused (one standard output)"
        ust develop "$FIX/plane.igs" --grid 5x5 --svg - --dxf -
        usage_checks
        begin "atomic: develop --svg - --json is refused (one standard output)"
        ust develop "$FIX/plane.igs" --grid 5x5 --svg - --json
        usage_checks
        begin "atomic: develop --svg F --dxf F is refused (one file, two outputs)"
        ust develop "$FIX/plane.igs" --grid 5x5 --svg "$O9/a" --dxf "$O9/a"
        usage_checks && file_absent "$O9/a"
        begin "atomic: develop: a later output that fails leaves an earlier one as it was"
        cp "$T/keep" "$O9/k.svg"
        ust develop "$FIX/plane.igs" --grid 5x5 --svg "$O9/k.svg" --dxf "$O9/notadir/d.dxf"
        rc_is 1 && err_has 'notadir' && same_file "$O9/k.svg" "$T/keep" && no_tmp "$O9"
        begin "atomic: develop --svg DIR: the folder is named, nothing is written"
        mkdir -p "$O9/dir.svg"
        ust develop "$FIX/plane.igs" --grid 5x5 --svg "$O9/dir.svg" --csv "$O9/c.csv"
        rc_is 1 && err_has 'Is a directory' && file_absent "$O9/c.csv" && no_tmp "$O9"
        begin "atomic: develop --no-transform applies to IGES input (the 124 chain is skipped)"
        ust develop "$FIX/chain124.igs" --grid 6x6 --json --quiet
        cp "$T/out" "$O9/t.json"
        ust develop "$FIX/chain124.igs" --grid 6x6 --json --no-transform --quiet
        rc_is 0 && { cmp -s "$T/out" "$O9/t.json" && no "--no-transform changed nothing"; }
        usage_case develop --grid-file "$NOFILE" --no-transform
    fi
    if [ -w /dev/full ] && [ -z "$CLI_WRAP" ]; then
        # A full standard output fails the run before any file is renamed into place.
        for spec in "develop --grid 5x5 --svg - --dxf $O9/full.dxf:$O9/full.dxf" \
            "report --grid 5x5 --size 64x64 --frames 0 --out $O9/full:$O9/full"; do
            _f=${spec##*:}
            # shellcheck disable=SC2086
            set -- ${spec%:*}
            have "$1" atomic || continue
            begin "atomic: $1 with standard output full writes no file"
            # shellcheck disable=SC2086
            "$UNSTAMP" $ARENA_ARGS "$@" "$FIX/plane.igs" </dev/null >/dev/full 2>"$T/err"
            RC=$?
            crash_check "$*"
            rc_is 1 && err_has 'cannot write standard output' && file_absent "$_f" &&
                no_tmp "$O9"
        done
    fi
    if have strain atomic; then
        begin "atomic: strain --csv F --vtk (failing): the existing CSV keeps its content"
        cp "$T/keep" "$O9/s.csv"
        ust strain "$FIX/hood.igs" --grid 8x8 --csv "$O9/s.csv" --vtk "$O9/notadir/s.vtk"
        rc_is 1 && err_has 'notadir' && same_file "$O9/s.csv" "$T/keep" && no_tmp "$O9"
        begin "atomic: strain --csv naming the blank VTK file is refused"
        ust strain "$FIX/hood.igs" --grid 8x8 --csv "$O9/s_blank.vtk" --vtk "$O9/s.vtk"
        usage_checks
    fi
    if have animate atomic; then
        begin "atomic: animate: a failed rerun leaves the frames of the earlier run"
        ust animate "$FIX/pan.igs" --frames 2 --start flat --grid 12x12 --size 64x64 \
            --frames-only --quiet --out "$O9/an"
        cp "$O9/an/frame_0000.png" "$O9/an0.png"
        mkdir -p "$O9/an/forming.gif"
        ust animate "$FIX/pan.igs" --frames 2 --start flat --grid 12x12 --size 80x64 \
            --quiet --out "$O9/an"
        rc_is 1 && err_has 'forming.gif' && same_file "$O9/an/frame_0000.png" "$O9/an0.png" &&
            no_tmp "$O9"
    fi
fi

# The PNGs through a decoder that is not ours (Python's zlib): chunk CRCs, the inflated
# size h (1 + 3 w), valid filter bytes; one python run for all of them.
if [ -s "$T/pngs" ]; then
    begin "render, animate: every PNG decodes with zlib"
    if [ "$HAVE_PY" = 1 ]; then
        "$PY" - "$T/pngs" >"$T/pngcheck" 2>&1 <<'PYEOF'
import struct, sys, zlib
bad = 0
for path in open(sys.argv[1]).read().split():
    try:
        d = open(path, "rb").read()
        assert d[:8] == b"\x89PNG\r\n\x1a\n"
        p, idat = 8, b""
        while p < len(d):
            n, = struct.unpack(">I", d[p:p + 4])
            typ, body = d[p + 4:p + 8], d[p + 8:p + 8 + n]
            crc, = struct.unpack(">I", d[p + 8 + n:p + 12 + n])
            assert zlib.crc32(typ + body) & 0xffffffff == crc, typ
            if typ == b"IHDR":
                w, h, bd, ct = struct.unpack(">IIBB", body[:10])
                assert (bd, ct) == (8, 2)
            if typ == b"IDAT":
                idat += body
            p += 12 + n
        raw = zlib.decompress(idat)
        assert len(raw) == h * (1 + 3 * w)
        assert all(raw[r * (1 + 3 * w)] <= 4 for r in range(h))
    except Exception as e:
        print("%s: %r" % (path, e))
        bad += 1
print("bad", bad)
PYEOF
        grep -q '^bad 0$' "$T/pngcheck" || no "$(head -n 2 "$T/pngcheck" | tr '\n' ' ')"
    else
        TOPEN=0
        skip "png(no-python3)"
    fi
fi

# ---- Cases in files of their own ----------------------------------------------------
# Each tests/cli/cases_*.sh holds the cases of one topic, written with the helpers above.
for _cases in tests/cli/cases_*.sh; do
    [ -f "$_cases" ] || continue
    # shellcheck disable=SC1090
    . "$_cases"
done

# ---- Summary --------------------------------------------------------------------------

end_case
json_run
if [ "$SKIPN" -gt 0 ]; then
    echo "cli: $SKIPN skipped:$SKIPPED"
fi
if [ "$XFAILN" -gt 0 ]; then
    echo "cli: $XFAILN known failures (XFAIL above; see known() in tests/cli/run.sh)"
fi
echo "cli: $PASS passed, $FAILN failed"
[ "$FAILN" = 0 ]
