#!/bin/sh
# run_quick.sh SHADEBENCH CONFIG OUT: a fresh, uninterrupted sweep into OUT.
set -eu
sb=$1 cfg=$2 out=$3
rm -rf "$out"
start=$(date +%s)
"$sb" sweep --config "$cfg" --out "$out"
echo "quick sweep: $(( $(date +%s) - start )) s"
