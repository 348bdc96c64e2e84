#!/bin/sh
# kill_resume.sh SHADEBENCH CONFIG OUT: the robustness run of issue 5.
#   1. start the sweep, SIGKILL it once about a third of the cells are done;
#   2. append a torn line to summary.csv (what a kill in mid-write leaves);
#   3. --resume, SIGINT it at about two thirds: it must exit 1 and leave valid tables
#      (copied to OUT.sigint for the gtest checks);
#   4. --resume to the end.
set -eu
sb=$1 cfg=$2 out=$3
rm -rf "$out" "$out.sigint"
mkdir -p "$(dirname "$out")"

rows() { if [ -f "$1" ]; then wc -l < "$1"; else echo 0; fi; }
# wait_rows FILE N PID: until FILE has more than N lines; fails if PID ends first.
wait_rows() {
  while [ "$(rows "$1")" -le "$2" ]; do
    if ! kill -0 "$3" 2>/dev/null; then echo "kill_resume: the sweep ended before $2 rows"; return 1; fi
    sleep 0.05
  done
}

"$sb" sweep --config "$cfg" --out "$out" 2>"$out.log1" &
pid=$!
wait_rows "$out/summary.csv" 45 $pid
kill -KILL $pid
wait $pid || true
echo "killed at $(rows "$out/summary.csv") summary lines"
printf '1,soft,cpu,gouraud,sphere,2,12' >> "$out/summary.csv"

"$sb" sweep --config "$cfg" --out "$out" --resume 2>"$out.log2" &
pid=$!
wait_rows "$out/summary.csv" 95 $pid
kill -INT $pid
rc=0
wait $pid || rc=$?
if [ "$rc" -ne 1 ]; then echo "kill_resume: SIGINT gave exit $rc, expected 1"; exit 1; fi
grep -q "removed a torn last line" "$out.log2" || { echo "kill_resume: the torn line was not reported"; exit 1; }
echo "interrupted at $(rows "$out/summary.csv") summary lines"
cp -r "$out" "$out.sigint"

"$sb" sweep --config "$cfg" --out "$out" --resume 2>"$out.log3"
echo "resumed to $(rows "$out/summary.csv") summary lines"
