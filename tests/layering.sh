#!/usr/bin/env bash
# CTest: libacslam's folders say its architecture, and the code keeps to it. The layers, lowest
# first (docs/usage.md, "Layout"):
#   src/detail/   private helpers of every layer (cpu_time.h, errors.h, ini.h): nothing of acslam
#   filter/       the particle filter and its parts
#   smoother/     nonlinear least squares over poses and landmarks (Ceres)
#   data/         rawlogs, datasets, ground truth, importers, simulator, calibration
#   evaluation/   runs, metrics, MRPT's baselines, comparisons, figures
#   app/          the CLI as a class, its progress line and live view
# Public headers are include/acslam/LAYER/X.h, sources src/LAYER/X.cpp, private headers of one
# layer src/LAYER/detail/X.h; include/acslam/LAYER.h is the layer's umbrella header. Checked, for
# every file under libacslam/include and libacslam/src:
#  - it sits in a layer's folder, or is a layer's umbrella;
#  - every layer has its umbrella, which includes each public header of its layer and, of
#    acslam, nothing else;
#  - each #include of acslam names an existing file, as <acslam/LAYER/X.h> (public) or, from
#    libacslam/src, "detail/X.h" / "LAYER/detail/X.h" (private: of the same layer only);
#  - what it includes is of its own layer or a lower one;
#  - it forward-declares no type that a higher layer's public header defines (a way to call
#    up without an include);
#  - it has at most 900 lines (over 800: a note, the sign to look for a seam).
# Prints FILE:LINE of each offence and fails if there is one.
# Usage: layering.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: layering.sh SOURCE_DIR}
cd "$src/libacslam"
[ -d include/acslam ] && [ -d src ] || { echo "FAIL: no libacslam/include/acslam or src in $src"; exit 1; }
max_lines=900 note_lines=800

rank() {
    case $1 in
    detail) echo 0 ;; filter) echo 1 ;; smoother) echo 2 ;; data) echo 3 ;; evaluation) echo 4 ;;
    app) echo 5 ;;
    *) echo -1 ;;
    esac
}
# The layer of a file of libacslam, or "" when it is in none.
layer_of() {
    local l
    case $1 in
    include/acslam/*/*) l=${1#include/acslam/}; l=${l%%/*} ;;
    include/acslam/*.h)  # a layer's umbrella
        l=${1#include/acslam/}; l=${l%.h}; [ "$(rank "$l")" -gt 0 ] || l= ;;
    src/detail/*) l=detail ;;
    src/*/*) l=${1#src/}; l=${l%%/*} ;;
    *) l= ;;
    esac
    [ -n "$l" ] && [ "$l" != detail ] || { echo "$l"; return; }
    # include/acslam/detail/ is no layer: only src/ has the common private room
    [ "$(rank "$l")" -gt 0 ] && echo "$l" || echo ""
}

bad=0
offence() { echo "$1: $2"; bad=1; }
mapfile -t files < <(find include src -type f \( -name '*.h' -o -name '*.cpp' \) | LC_ALL=C sort)

# Types each layer's public headers define at namespace scope (clang-format keeps those at
# column 0): TYPE<TAB>LAYER.
defined=$(for f in include/acslam/*/*.h; do
    l=$(layer_of "$f")
    [ -n "$l" ] || continue
    sed -nE 's/^(struct|class|enum class|enum) ([A-Za-z_][A-Za-z0-9_]*)([^;]*)$/\2/p' "$f" |
        sed "s/\$/\t$l/"
done | LC_ALL=C sort -u)

for l in filter smoother data evaluation app; do
    [ -f "include/acslam/$l.h" ] ||
        offence "libacslam/include/acslam/$l.h" "missing: the umbrella of $l/ (includes each of its public headers)"
done

includes=0 longest=0 longest_file=
for f in "${files[@]}"; do
    l=$(layer_of "$f")
    if [ -z "$l" ]; then
        offence "libacslam/$f" "not in a layer's folder (include/acslam/LAYER/, src/LAYER/ or src/detail/) nor a layer's umbrella (include/acslam/LAYER.h)"
        continue
    fi
    umbrella=
    [ "$f" = "include/acslam/$l.h" ] && umbrella=1
    if [ -n "$umbrella" ]; then  # every public header of the layer, each once, and only those
        want=$(cd include && find "acslam/$l" -maxdepth 1 -name '*.h' | LC_ALL=C sort)
        got=$(sed -nE 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*<(acslam\/[^>]*)>.*/\1/p' "$f" |
                  LC_ALL=C sort)
        while read -r h; do
            [ -n "$h" ] && offence "libacslam/$f" "the umbrella of $l/ does not include <$h>"
        done < <(LC_ALL=C comm -23 <(echo "$want") <(echo "$got"))
        while read -r h; do
            [ -n "$h" ] && offence "libacslam/$f" "includes <$h> twice"
        done < <(echo "$got" | uniq -d)
    fi
    r=$(rank "$l")
    n=$(wc -l <"$f")
    if [ "$n" -gt "$longest" ]; then longest=$n longest_file=$f; fi
    if [ "$n" -gt "$max_lines" ]; then
        offence "libacslam/$f" "$n lines, more than $max_lines: split it where its parts are separate steps"
    elif [ "$n" -gt "$note_lines" ]; then
        echo "note: libacslam/$f has $n lines (over $note_lines: is there a seam?)"
    fi
    while IFS=: read -r ln text; do
        [ -n "$ln" ] || continue
        target= tl=
        if [[ $text =~ \#[[:space:]]*include[[:space:]]*\<(acslam/[^>]*)\> ]]; then
            target=${BASH_REMATCH[1]}
            includes=$((includes + 1))
            [ -f "include/$target" ] || { offence "libacslam/$f:$ln" "<$target>: no such public header"; continue; }
            tl=$(layer_of "include/$target")
            [ -n "$tl" ] || { offence "libacslam/$f:$ln" "<$target>: not in a layer's folder"; continue; }
            if [ -n "$umbrella" ] && [[ $target != acslam/$l/* ]]; then
                offence "libacslam/$f:$ln" "<$target>: the umbrella of $l/ includes only $l/'s headers"
                continue
            fi
        elif [[ $text =~ \#[[:space:]]*include[[:space:]]*\"([^\"]*)\" ]]; then
            target=${BASH_REMATCH[1]}
            includes=$((includes + 1))
            if [[ $f != src/* ]]; then
                offence "libacslam/$f:$ln" "\"$target\": a public header includes only public headers (<acslam/LAYER/X.h>)"
                continue
            fi
            [ -f "src/$target" ] || { offence "libacslam/$f:$ln" "\"$target\": no such file under libacslam/src (write paths from there: \"detail/X.h\", \"LAYER/detail/X.h\")"; continue; }
            case $target in
            detail/*) tl=detail ;;
            */detail/*)
                tl=${target%%/*}
                [ "$tl" = "$l" ] || { offence "libacslam/$f:$ln" "\"$target\": private to $tl/, included from $l/"; continue; } ;;
            *) offence "libacslam/$f:$ln" "\"$target\": private headers live in src/detail/ or src/LAYER/detail/"; continue ;;
            esac
        else
            continue
        fi
        tr=$(rank "$tl")
        [ "$tr" -le "$r" ] || offence "libacslam/$f:$ln" "includes $target: $tl/ is above $l/"
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include' "$f" || true)
    # Forward declarations of a higher layer's types.
    while IFS=: read -r ln name; do
        [ -n "$ln" ] || continue
        while IFS=$'\t' read -r _ tl; do
            [ "$(rank "$tl")" -le "$r" ] ||
                offence "libacslam/$f:$ln" "forward-declares $name of $tl/, above $l/"
        done < <(awk -F'\t' -v t="$name" '$1 == t' <<<"$defined")
    done < <(grep -nE '^[[:space:]]*(struct|class) [A-Za-z_][A-Za-z0-9_]*;' "$f" |
                 sed -E 's/^([0-9]+):[[:space:]]*(struct|class) ([A-Za-z_][A-Za-z0-9_]*);.*/\1:\3/' || true)
done

[ $bad -eq 0 ] || { echo "FAIL: see above"; exit 1; }
echo "ok: ${#files[@]} files in libacslam, $includes includes of acslam, each within its layer or" \
     "downward (detail < filter < smoother < data < evaluation < app); longest libacslam/$longest_file ($longest lines)"
