#!/usr/bin/env bash
# CTest: the documentation keeps its promises. In README.md and docs/*.md
#  - every Markdown table (a line starting with '|' followed by a '|---|' separator line) has,
#    on the line above it (blank lines allowed), either
#      <!-- made by: COMMAND (commit HASH) -->   the command that printed it, and its commit
#    or
#      <!-- reference table -->                  a table without measured numbers;
#  - README.md has at most 200 lines;
#  - every relative link or image names a file that exists and, for a '#anchor' into a
#    Markdown file, a heading of that file (GitHub's anchors: lower case, punctuation dropped,
#    spaces to '-', '-1', '-2' ... for repeated headings).
# Prints FILE:LINE of each offence and fails if there is one.
# Usage: docs_tables.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: docs_tables.sh SOURCE_DIR}
cd "$src"
[ -f README.md ] || { echo "FAIL: no README.md in $src"; exit 1; }
files=(README.md)
for f in docs/*.md; do [ -f "$f" ] && files+=("$f"); done

# One pass over the files: H<TAB>file<TAB>anchor for each heading, C<TAB>file:line for each
# table, T<TAB>file:line for each table without its line, L<TAB>file:line<TAB>target for each relative link. Fenced code
# blocks are skipped; inline code spans are ignored when looking for links.
scan=$(LC_ALL=C awk '
FNR == 1 { fence = 0; prev = ""; prevnb = ""; delete seen; pending = 0 }
{
  line = $0
  if (line ~ /^ ? ? ?(```|~~~)/) { fence = !fence; prev = line; next }
  if (fence) { prev = line; next }
  # a table starts on the line before its separator, when that line starts a block of |-lines
  if (pending) {
    if (line ~ /^\|[ :|-]*-[ :|-]*$/ && hdrprev !~ /^\|/) {
      print "C\t" FILENAME ":" (FNR - 1)
      if (hdrnb !~ /^<!-- made by: .+ \(commit [0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][^()]*\) -->[ \t]*$/ &&
          hdrnb !~ /^<!-- reference table -->[ \t]*$/)
        print "T\t" FILENAME ":" (FNR - 1)
    }
    pending = 0
  }
  if (line ~ /^\|/) { pending = 1; hdrprev = prev; hdrnb = prevnb }
  if (line ~ /^#+ /) {
    h = line; sub(/^#+ +/, "", h); sub(/ +#+ *$/, "", h)
    a = tolower(h); gsub(/[^a-z0-9 _-]/, "", a); gsub(/ /, "-", a)
    n = seen[a]++
    print "H\t" FILENAME "\t" (n ? a "-" n : a)
  }
  s = line; gsub(/`[^`]*`/, "", s)
  while (match(s, /\]\([^)]*\)/)) {
    t = substr(s, RSTART + 2, RLENGTH - 3); s = substr(s, RSTART + RLENGTH)
    sub(/ +".*$/, "", t)
    if (t ~ /^[a-z]+:/ || t == "") continue
    print "L\t" FILENAME ":" FNR "\t" t
  }
  prev = line
  if (line !~ /^[ \t]*$/) prevnb = line
}' "${files[@]}")

bad=0
tab=$'\t'
while IFS=$'\t' read -r kind where target; do
  case $kind in
  T) echo "$where: table without '<!-- made by: COMMAND (commit HASH) -->' or '<!-- reference table -->' above it"
     bad=1 ;;
  L) file=${where%:*}
     path=${target%%#*}
     anchor=; [[ $target == *"#"* ]] && anchor=${target#*#}
     if [ -z "$path" ]; then dest=$file; else dest=$(dirname "$file")/$path; fi
     if [ ! -e "$dest" ]; then
       echo "$where: link to $target: no file $dest"; bad=1
     elif [ -n "$anchor" ] && [[ $dest == *.md ]]; then
       norm=$(realpath --relative-to=. "$dest")
       if ! grep -qxF "H${tab}$norm${tab}$anchor" <<<"$scan"; then
         echo "$where: link to $target: no heading of $norm has the anchor #$anchor"; bad=1
       fi
     fi ;;
  esac
done <<<"$scan"

lines=$(wc -l <README.md)
if [ "$lines" -gt 200 ]; then echo "README.md: $lines lines, more than 200"; bad=1; fi

[ $bad -eq 0 ] || { echo "FAIL: see above"; exit 1; }
tables=$(grep -c '^C' <<<"$scan" || true)
echo "ok: ${#files[@]} files, $tables tables, every table with its provenance line, links resolve, README.md $lines lines"
