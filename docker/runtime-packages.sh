#!/usr/bin/env bash
# The Debian packages that hold the shared libraries BINARY loads (ldd, then dpkg -S): what the
# runtime image installs instead of the compilers and -dev packages. One per line.
set -euo pipefail
ldd "$1" | awk '/=> \//{print $3}' | while read -r lib; do
  for path in "$lib" "$(readlink -f "$lib")" "${lib/#\/lib/\/usr\/lib}" "${lib/#\/usr\/lib/\/lib}"; do
    if pkg=$(dpkg -S "$path" 2>/dev/null); then
      echo "${pkg%%:*}"
      break
    fi
  done
done | sort -u
