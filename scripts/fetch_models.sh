#!/bin/sh
# scripts/fetch_models.sh [--all] [--strict]
#
# Extracts the real models the scenes use into meshes/cache/ (git-ignored), from Debian
# packages installed on this machine. Idempotent: a model already in the cache is kept.
#   bunny.obj    glmark2-data   /usr/share/glmark2/models/bunny.obj
#   fandisk.off  libcgal-demo   /usr/share/doc/libcgal-dev/data.tar.gz: data/meshes/fandisk.off
# --all also extracts every data/meshes/*.off of libcgal-demo into meshes/cache/cgal/
# (extra models for loader robustness checks). A missing package or file is reported and
# the scenes needing it are skipped by the harness (sb::MissingModel, "mesh file not
# found"); the script still exits 0 so setup goes on, unless --strict is given.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
cache="$root/meshes/cache"
all=0 strict=0
for arg in "$@"; do
  case "$arg" in
    --all) all=1 ;;
    --strict) strict=1 ;;
    *) echo "usage: $0 [--all] [--strict]" >&2; exit 2 ;;
  esac
done
mkdir -p "$cache" || exit 1
missing=0

note_missing() { # model package file scenes
  echo "fetch_models: MISSING $1: $3 not found (install Debian package $2); skipped scenes: $4" >&2
  missing=$((missing + 1))
}

# Copy through a temporary name so that an interrupted run never leaves half a file.
install_file() { # src dst
  cp "$1" "$2.tmp.$$" && mv -f "$2.tmp.$$" "$2"
}

bunny_src=/usr/share/glmark2/models/bunny.obj
if [ -s "$cache/bunny.obj" ]; then
  echo "fetch_models: bunny.obj already cached"
elif [ -r "$bunny_src" ]; then
  install_file "$bunny_src" "$cache/bunny.obj" && echo "fetch_models: bunny.obj <- $bunny_src"
else
  note_missing bunny.obj glmark2-data "$bunny_src" "meshes/scenes/bunny.toml"
fi

cgal_tar=/usr/share/doc/libcgal-dev/data.tar.gz
extract_cgal() { # member dst
  tmp=$(mktemp -d) || return 1
  if tar -xzf "$cgal_tar" -C "$tmp" "$1" 2>/dev/null && [ -s "$tmp/$1" ]; then
    mv -f "$tmp/$1" "$2"; rc=0
  else
    rc=1
  fi
  rm -rf "$tmp"
  return $rc
}
if [ -s "$cache/fandisk.off" ]; then
  echo "fetch_models: fandisk.off already cached"
elif [ ! -r "$cgal_tar" ]; then
  note_missing fandisk.off libcgal-demo "$cgal_tar" "meshes/scenes/fandisk.toml"
elif extract_cgal data/meshes/fandisk.off "$cache/fandisk.off"; then
  echo "fetch_models: fandisk.off <- $cgal_tar"
else
  note_missing fandisk.off libcgal-demo "data/meshes/fandisk.off in $cgal_tar" "meshes/scenes/fandisk.toml"
fi

if [ "$all" = 1 ] && [ -r "$cgal_tar" ]; then
  mkdir -p "$cache/cgal"
  if [ -z "$(ls "$cache/cgal" 2>/dev/null)" ]; then
    tmp=$(mktemp -d) && tar -xzf "$cgal_tar" -C "$tmp" --wildcards 'data/meshes/*.off' 2>/dev/null
    mv -f "$tmp"/data/meshes/*.off "$cache/cgal/" 2>/dev/null
    rm -rf "$tmp"
  fi
  echo "fetch_models: $(ls "$cache/cgal" | wc -l) CGAL meshes in meshes/cache/cgal/"
fi

if [ "$missing" -gt 0 ]; then
  echo "fetch_models: $missing model(s) missing; the scenes listed above will be skipped" >&2
  [ "$strict" = 1 ] && exit 1
fi
exit 0
