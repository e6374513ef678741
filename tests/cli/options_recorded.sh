#!/usr/bin/env bash
# Every generated file records the command-line options that change its content
# (issue 12): `gapps emit -O` writes "-O" into the Verilog header's
# "Regenerate with:" line and `"optimized": true` with its options into the
# manifest; without -O neither says so; the header's command remakes the file
# byte for byte. Usage: tests/cli/options_recorded.sh PATH/TO/gapps
set -u
gapps=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
problem() { echo "options_recorded: $*"; fails=$((fails + 1)); }
cd "$root"
src=rules/block_pushing.gapps
"$gapps" emit "$src" -O --selector linear -o "$tmp/opt" >/dev/null 2>&1 || problem "emit -O failed"
"$gapps" emit "$src" -o "$tmp/plain" >/dev/null 2>&1 || problem "emit failed"
grep -qx "// Regenerate with: gapps emit $src --selector linear -O" "$tmp/opt/block_pushing.v" \
  || problem "the -O header does not say -O: $(grep Regenerate "$tmp/opt/block_pushing.v")"
grep -qx "// Regenerate with: gapps emit $src --selector log" "$tmp/plain/block_pushing.v" \
  || problem "the plain header is not the plain command: $(grep Regenerate "$tmp/plain/block_pushing.v")"
grep -qx '  "optimized": true,' "$tmp/opt/block_pushing.json" || problem "the -O manifest does not say optimized"
grep -qx '  "options": "--selector linear -O",' "$tmp/opt/block_pushing.json" || problem "the -O manifest lacks its options"
grep -qx '  "optimized": false,' "$tmp/plain/block_pushing.json" || problem "the plain manifest says optimized"
# The recorded command remakes the files exactly.
cmd=$(sed -n 's|^// Regenerate with: ||p' "$tmp/opt/block_pushing.v")
${cmd/gapps/$gapps} -o "$tmp/again" >/dev/null 2>&1 || problem "the recorded command '$cmd' fails"
cmp -s "$tmp/opt/block_pushing.v" "$tmp/again/block_pushing.v" && cmp -s "$tmp/opt/block_pushing.json" "$tmp/again/block_pushing.json" \
  || problem "the recorded command '$cmd' does not remake the files"
# --no-factor (the flat program; diff_drive has a product otherwise) is recorded and remakes the file.
"$gapps" emit rules/diff_drive.gapps --no-factor -o "$tmp/nf" >/dev/null 2>&1 || problem "emit --no-factor failed"
grep -qx "// Regenerate with: gapps emit rules/diff_drive.gapps --selector log --no-factor" "$tmp/nf/diff_drive.v" \
  || problem "the --no-factor header does not say so: $(grep Regenerate "$tmp/nf/diff_drive.v")"
cmd=$(sed -n 's|^// Regenerate with: ||p' "$tmp/nf/diff_drive.v")
${cmd/gapps/$gapps} -o "$tmp/nf2" >/dev/null 2>&1 || problem "the recorded command '$cmd' fails"
cmp -s "$tmp/nf/diff_drive.v" "$tmp/nf2/diff_drive.v" || problem "the recorded command '$cmd' does not remake the file"
"$gapps" emit rules/diff_drive.gapps -o "$tmp/fa" >/dev/null 2>&1
cmp -s "$tmp/nf/diff_drive.v" "$tmp/fa/diff_drive.v" && problem "--no-factor made the factored file"
# The test bench records its options too.
"$gapps" testbench "$src" --vectors 7 --seed 3 -o "$tmp/tb" >/dev/null 2>&1 || problem "testbench failed"
grep -q "^// Regenerate with: gapps testbench $src --vectors 7 --seed 3" "$tmp/tb/block_pushing_tb.v" \
  || problem "the test bench header does not record its options"
[ $fails -eq 0 ]
