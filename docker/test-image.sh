#!/usr/bin/env bash
# Builds docker/Dockerfile with Debian's podman and checks the image (issue 19):
#   1. a Debian 12 base from Debian's packages when there is none (docker/make-debian-base.sh)
#   2. podman build --isolation chroot: the build stage compiles and runs the tests that need
#      no Slurm cluster and no browser (their summary is printed)
#   3. the runtime image's size, and `settler --version` inside it
#   4. the main job started in it, GET /api/v1/health answered through a published port, and
#      a job of the default campaign seen running; then stopped (it drains)
# How it runs here: this machine withholds CAP_SYS_RESOURCE and mounts cgroups in hybrid mode.
# `podman run` as it comes fails twice: crun cannot set podman's default rlimits (RLIMIT_NOFILE
# 1048576 above the hard limit; RLIMIT_NPROC even at the current value), and crun refuses hybrid
# cgroups. Debian's runc takes hybrid cgroups, and limits below the current ones are allowed:
# podman --runtime runc run --ulimit nofile=<current>:<current> --ulimit nproc=4096:4096.
# Run as root; about 20 minutes on two cores (the build stage compiles and tests everything).
#   bash docker/test-image.sh [IMAGE]        SKIP_BUILD=1 bash docker/test-image.sh (checks only)
set -euo pipefail
cd "$(dirname "$0")/.."
image=${1:-localhost/settler:test}
port=${PORT:-18080}
command -v podman > /dev/null && command -v runc > /dev/null && command -v debootstrap > /dev/null || {
  echo "podman, runc or debootstrap is missing: apt-get install podman runc debootstrap"
  exit 1
}
if [[ -z ${SKIP_BUILD:-} ]]; then  # SKIP_BUILD=1: check an image built before
  bash docker/make-debian-base.sh
  commit=$(git describe --always --dirty --abbrev=12 2> /dev/null || echo unknown)
  echo "== podman build ($commit)"
  podman build --isolation chroot -f docker/Dockerfile -t "$image" --build-arg SETTLER_COMMIT="$commit" .
fi
echo "== runtime image"
podman image ls "$image" --format '{{.Repository}}:{{.Tag}} {{.Size}}'
podman image inspect "$image" --format 'bytes {{.Size}}'
nofile=$(ulimit -n)
limits=(--runtime runc)
podman_run() { podman "${limits[@]}" run --ulimit "nofile=$nofile:$nofile" --ulimit nproc=4096:4096 "$@"; }
podman_run --rm "$image" settler --version
echo "== the main job, port $port published to the container's 8080"
podman volume rm -f settler-test-state > /dev/null 2>&1 || true
cid=$(podman_run -d -p "127.0.0.1:$port:8080" -v settler-test-state:/state "$image")
trap 'podman stop -t 30 "$cid" > /dev/null 2>&1 || true; podman rm -f "$cid" > /dev/null 2>&1 || true' EXIT
for _ in $(seq 60); do
  if health=$(curl -fsS "http://127.0.0.1:$port/api/v1/health" 2> /dev/null); then break; fi
  sleep 1
done
echo "health from outside: ${health:?no answer through the published port}"
sleep 20
podman "${limits[@]}" exec "$cid" settler status --state /state
echo "== writes need the token"
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST -H 'Content-Type: application/json' \
  "http://127.0.0.1:$port/api/v1/campaigns" -d '{}')
echo "POST without a token: $code"
[[ $code == 401 ]]
echo "image checked"
