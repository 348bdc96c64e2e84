#!/usr/bin/env bash
# The peer comparison of issue 15: glmark2's `shading` scene (glmark2-x11, llvmpipe's GL
# driver, off-screen under xvfb-run) and the matching shadebench cells (lavapipe, on the same
# Mesa, and the C path) on the same bunny, alternately, in one run.
#
#   scripts/peer_glmark2.sh [--out DIR] [--sizes 256,1024,2048] [--rounds 3]
#                           [--duration 10] [--frames match|N] [--warmup 3] [--smoke]
#
# Per round, per size, per interpolant (gouraud, phong): one glmark2 cell
# (`-b shading:shading=INTERP:model=bunny:duration=D`, its mean frame time, glFinish per
# frame as off-screen glmark2 does by default), then one shadebench sweep of
# meshes/scenes/bunny-glmark2.toml (the bunny framed as glmark2 frames it) with lavapipe and
# soft on that interpolant (and ea after phong). D = 10 s is one full turn of glmark2's
# rotating model (36 degrees/s). Writes DIR/peer.csv: one row per cell and round with the
# mean frame time (glmark2 reports only that), shadebench's median and minimum too, the
# Mesa version and the 1-minute load average when the cell started; shadebench's raw
# per-frame tables stay in DIR/peer-sweeps/. --frames match (the default): each shadebench
# cell times as many frames as glmark2 drew in the cell just before it, so both means
# amortize one-time costs over the same number of frames (lavapipe's first frames fault in
# fresh memory: one frame of about 20 ms among the first ten, which in a 60-frame mean is
# 0.3 ms; glmark2's mean spreads its own over thousands of frames). --warmup frames are
# untimed before them. Both tools run under one heap policy: glibc's
# trim threshold at 1 GiB (shadebench sets it itself, pipelines/vulkan/vk_context.cpp:
# llvmpipe frees and re-mallocs each frame's binned scene, and glibc's default would give
# those pages back to the kernel every frame; glmark2 gets it by GLIBC_TUNABLES).
# `report.py` adds a "peer" table to the report of a run folder that holds a peer.csv.
# --smoke: one short cell (CI).
#
# Exit 0 done, 1 a tool failed, 2 bad usage, 77 glmark2 or xvfb-run missing (scripts/setup.sh
# installs them).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shadebench="${SB_SHADEBENCH:-$root/build/shadebench}"
scene="$root/meshes/scenes/bunny-glmark2.toml"
out="$root/results/runs/peer-$(date -u +%Y%m%dT%H%M%SZ)"
sizes="256,1024,2048"
rounds=3
duration=10
frames=match
warmup=3
interps="gouraud phong"

usage() { sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while (($#)); do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --warmup) warmup="$2"; shift 2 ;;
    --smoke) sizes=64; rounds=1; duration=1; frames=3; warmup=1; interps="gouraud"; shift ;;
    -h|--help) usage ;;
    *) echo "peer_glmark2: unknown argument '$1'" >&2; usage ;;
  esac
done
[[ "$rounds" =~ ^[1-9][0-9]*$ && "$frames" =~ ^(match|[1-9][0-9]*)$ && "$warmup" =~ ^[0-9]+$ &&
   "$duration" =~ ^[0-9]+([.][0-9]+)?$ && "$sizes" =~ ^[1-9][0-9]*(,[1-9][0-9]*)*$ ]] ||
  { echo "peer_glmark2: bad --rounds, --frames, --warmup, --duration or --sizes" >&2; exit 2; }
for tool in glmark2 xvfb-run; do
  command -v "$tool" >/dev/null || { echo "peer_glmark2: $tool is not installed (scripts/setup.sh installs it)" >&2; exit 77; }
done
[[ -x "$shadebench" ]] || { echo "peer_glmark2: $shadebench not built (scripts/setup.sh)" >&2; exit 1; }
[[ -f "$root/meshes/cache/bunny.obj" ]] || bash "$root/scripts/fetch_models.sh" >&2

mkdir -p "$out/peer-sweeps"
csv="$out/peer.csv"
echo "schema_version,round,tool,backend,interp,scene,width,height,threads,frames,ms_mean,ms_median,ms_min,load_1min,mesa,tool_version,error" >"$csv"
load() { cut -d' ' -f1 /proc/loadavg; }
threads=$(nproc)
version_line=""
glmark2_frames="" # frames glmark2 drew in its last cell (--frames match)

# One glmark2 cell: the shading scene at WxH, its mean frame time.
glmark2_cell() { # round interp w h
  local r=$1 interp=$2 w=$3 h=$4 l log fps ms err=""
  l=$(load)
  log="$out/peer-sweeps/glmark2-r$r-$interp-${w}x$h.log"
  if ! GLIBC_TUNABLES=glibc.malloc.trim_threshold=1073741824 \
      xvfb-run -a -s "-screen 0 $((w + 64))x$((h + 64))x24" glmark2 --off-screen -s "${w}x$h" \
      -b "shading:shading=$interp:model=bunny:duration=$duration" >"$log" 2>&1; then
    err="glmark2 failed (see $(basename "$log"))"
  fi
  local mesa gl_version
  gl_version=$(sed -n 's/.*GL_VERSION: *//p' "$log" | head -1)
  mesa=$(sed -n 's/.*\(Mesa [0-9][0-9.]*\).*/\1/p' <<<"$gl_version")
  version_line=$(sed -n 's/^ *\(glmark2 [0-9][0-9.]*\).*/\1/p' "$log" | head -1)
  fps=$(sed -n 's/.*FPS: *\([0-9.]*\).*/\1/p' "$log" | tail -1)
  ms=$(sed -n 's/.*FrameTime: *\([0-9.]*\) ms.*/\1/p' "$log" | tail -1)
  [[ -n "$ms" || -n "$err" ]] || err="no FrameTime in glmark2's output"
  local n=""
  [[ -n "$fps" ]] && n=$(awk -v f="$fps" -v d="$duration" 'BEGIN { printf "%d", f * d + 0.5 }')
  glmark2_frames=$n
  echo "1,$r,glmark2,llvmpipe-gl,$interp,bunny,$w,$h,$threads,$n,$ms,,,$l,$mesa,$version_line,$err" >>"$csv"
  [[ -z "$err" ]] || { echo "peer_glmark2: $err" >&2; return 1; }
}

# One shadebench sweep (lavapipe and soft, the given interpolants, one size) and its rows.
shadebench_cells() { # round w h interp...
  local r=$1 w=$2 h=$3
  shift 3
  local l name cfg dir
  l=$(load)
  name="shadebench-r$r-$1-${w}x$h"
  cfg="$out/peer-sweeps/$name.toml"
  dir="$out/peer-sweeps/$name"
  local list cell_frames=$frames
  list=$(printf '"%s", ' "$@")
  if [[ "$frames" == match ]]; then
    cell_frames=${glmark2_frames:-0}
    ((cell_frames >= 20)) || cell_frames=20 # glmark2 failed or drew almost nothing
  fi
  cat >"$cfg" <<EOF
description = "peer_glmark2.sh: round $r"
backends = ["lavapipe", "soft"]
interps = [${list%, }]
resolutions = [[$w, $h]]
frames = $cell_frames
warmup = $warmup
[[scenes]]
file = "$scene"
EOF
  rm -rf "$dir"
  if ! "$shadebench" sweep --config "$cfg" --out "$dir" >"$dir.log" 2>&1; then
    echo "peer_glmark2: shadebench sweep failed (see $dir.log)" >&2
    return 1
  fi
  local mesa
  mesa=$(grep -o '"vulkan_driver_version": *"Mesa [0-9][0-9.]*' "$dir/meta.json" | grep -o 'Mesa [0-9.]*' | head -1)
  # Mean, median and minimum of the timed frames per (backend, interp), by column name
  # (the quoted device column, "llvmpipe (LLVM 15.0.6, 256 bits)", is blanked first: it
  # holds a comma and is not needed here).
  sed 's/"[^"]*"//g' "$dir/timings.csv" | awk -F, -v r="$r" -v l="$l" -v mesa="$mesa" -v ver="shadebench $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')" '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    $col["warmup"] == 0 && $col["error"] == "" {
      k = $col["backend"] SUBSEP $col["interp"] SUBSEP $col["width"] SUBSEP $col["height"] SUBSEP $col["threads"]
      n[k]++; s[k] += $col["ms"]; v[k, n[k]] = $col["ms"] + 0
    }
    END {
      for (k in n) {
        split(k, f, SUBSEP)
        m = n[k]
        for (i = 1; i <= m; ++i) a[i] = v[k, i]
        for (i = 2; i <= m; ++i) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; --j) a[j + 1] = a[j]; a[j + 1] = x }
        med = m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
        printf "1,%s,shadebench,%s,%s,bunny-glmark2,%s,%s,%s,%d,%.4f,%.4f,%.4f,%s,%s,%s,\n", r, f[1], f[2], f[3], f[4], f[5], m, s[k] / m, med, a[1], l, mesa, ver
      }
    }' | sort -t, -k4,5 >>"$csv"
}

IFS=, read -r -a size_list <<<"$sizes"
status=0
for ((r = 1; r <= rounds; ++r)); do
  for s in "${size_list[@]}"; do
    for interp in $interps; do
      echo "peer_glmark2: round $r/$rounds, ${s}x$s, $interp (load $(load))" >&2
      glmark2_cell "$r" "$interp" "$s" "$s" || status=1
      if [[ "$interp" == phong ]]; then
        shadebench_cells "$r" "$s" "$s" phong ea || status=1
      else
        shadebench_cells "$r" "$s" "$s" "$interp" || status=1
      fi
    done
  done
done
# Every cell must have left its row: glmark2 once per (round, size, interp), shadebench's
# lavapipe and soft once per (round, size, interp) and for ea after phong.
n_interps=$(wc -w <<<"$interps")
n_ea=$([[ " $interps " == *" phong "* ]] && echo 1 || echo 0)
want=$((rounds * ${#size_list[@]} * (3 * n_interps + 2 * n_ea)))
got=$(awk -F, 'NR > 1 && $NF == "" && $11 > 0' "$csv" | wc -l)
if ((got != want)); then
  echo "peer_glmark2: $csv has $got good rows, expected $want" >&2
  status=1
fi
echo "peer_glmark2: wrote $csv" >&2
exit "$status"
