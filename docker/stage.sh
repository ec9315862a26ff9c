#!/usr/bin/env bash
# The install tree the runtime image is made of (docker/Dockerfile), from a build:
#
#   docker/stage.sh BUILD_DIR PREFIX
#
# 1. `cmake --install BUILD_DIR --prefix PREFIX --strip`: PREFIX/bin (the nodes, fcs_record and the
#    other tools, fcs_sim, fcs_launch) and PREFIX/share/fcs/config (the executables find it
#    there, next to bin/), plus the headers and static libraries, which the image leaves out;
# 2. PREFIX/share/fcs/runtime-packages: the Debian packages of the shared libraries that the
#    executables of PREFIX/bin link, one a line, found from the binaries themselves (ldd gives
#    every library loaded, dpkg -S the package that ships it), so the runtime image installs
#    exactly those and nothing is guessed.
# The Dockerfile's dev stage runs it on its own build; for the runtime-prebuilt path
# (docker/README.md) the host runs it on the build it already has, and the image takes PREFIX.
# Exit codes: 0 done, 1 a library no installed package ships (named), 2 bad arguments.
set -euo pipefail
prog=stage.sh

if (($# != 2)); then
  echo "usage: docker/stage.sh BUILD_DIR PREFIX   (got $# arguments)" >&2
  exit 2
fi
build=$1
prefix=$2
[[ -f $build/cmake_install.cmake ]] || { echo "$prog: $build is not a CMake build directory (no cmake_install.cmake)" >&2; exit 2; }
[[ $prefix == /* ]] || { echo "$prog: PREFIX must be an absolute path (got '$prefix')" >&2; exit 2; }

cmake --install "$build" --prefix "$prefix" --strip >/dev/null

# Every shared library the executables load, by path (ldd lines "name => /path (addr)"
# and the loader's own "/lib64/ld-linux-x86-64.so.2 (addr)").
mapfile -t libs < <(for exe in "$prefix"/bin/*; do ldd "$exe"; done |
  awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}' | sort -u)
((${#libs[@]})) || { echo "$prog: no shared library found in $prefix/bin (is it empty?)" >&2; exit 1; }

# The package of each library. With the merged /usr of Debian 12, ldd may print /lib/...
# while dpkg knows /usr/lib/... (or the other way round), and a symlink may be shipped by
# one package and its target by another: try the path, its /usr twin, then the real path.
packages=()
for lib in "${libs[@]}"; do
  found=
  for p in "$lib" "/usr$lib" "${lib#/usr}" "$(readlink -f "$lib")"; do
    if out=$(dpkg -S "$p" 2>/dev/null); then
      found=${out%%:*}  # "libssl3:amd64: /usr/lib/..." -> libssl3
      break
    fi
  done
  [[ -n $found ]] || { echo "$prog: no installed Debian package ships $lib (dpkg -S)" >&2; exit 1; }
  packages+=("$found")
done
printf '%s\n' "${packages[@]}" | sort -u >"$prefix/share/fcs/runtime-packages"
echo "$prog: $prefix: $(ls "$prefix/bin" | wc -l) executables, runtime packages: $(tr '\n' ' ' <"$prefix/share/fcs/runtime-packages")"
