#!/usr/bin/env bash
# A Debian 12 base image from Debian's own packages, for machines that reach Debian's mirror but
# no image registry: debootstrap --variant=minbase bookworm into a scratch root, with the apt
# sources of Debian's images, imported into podman as docker.io/library/debian:12, the name
# `FROM debian:12` resolves to without a pull. Does nothing when that image is there.
#   bash docker/make-debian-base.sh            (root; DEBIAN_MIRROR to use another mirror)
set -euo pipefail
image=docker.io/library/debian:12
if podman image exists "$image"; then
  echo "base image $image is there"
  exit 0
fi
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
root=$(mktemp -d /tmp/settler-debian-root.XXXXXX)
trap 'rm -rf "$root"' EXIT
echo "debootstrap --variant=minbase bookworm from $mirror (a few minutes)"
debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.log" 2>&1 || {
  tail -20 "$root.log"
  exit 1
}
rm -f "$root.log"
cat > "$root/etc/apt/sources.list" <<SOURCES
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
SOURCES
# As Debian's images: no caches, no documentation beyond copyrights.
rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
tar -C "$root" --numeric-owner -c . | podman import --change 'CMD ["bash"]' - "$image"
echo "made $image ($(podman image inspect "$image" --format '{{.Size}}') bytes)"
