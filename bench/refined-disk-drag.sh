#!/usr/bin/env bash
# The AR 0.1 disk's terminal drag against Clift et al. through a refined run (issue 36): d_eq DEQ
# at the disk in a box that follows it, DEQ/2 outside, against the same run on a uniform
# lattice at DEQ (and bench/disk-drag.sh's uniform rows at DEQ/2). Four domain heights of fall,
# the last 40 % averaged, as bench/disk-drag.sh. RESULT lines as JSON lines into OUT.
# About 6 min per refined point and 35 min per uniform point at DEQ 16 on 2 cores.
#   Usage: bench/refined-disk-drag.sh OUT.jsonl [DEQ] [RE ...]   (uniform: SETTLER_UNIFORM=1)
set -euo pipefail
out=${1:?usage: bench/refined-disk-drag.sh OUT.jsonl [DEQ] [RE ...]}
deq=${2:-16}
shift $(( $# >= 2 ? 2 : 1 ))
res=("$@")
[ ${#res[@]} -gt 0 ] || res=(100 250)
bin=${SETTLER_BUILD:-build}/validation/settler-settle-disk
levels=$([ "${SETTLER_UNIFORM:-0}" = 1 ] && echo 1 || echo 2)
for re in "${res[@]}"; do
  # The speed budget of bench/disk-drag.sh: faster for high Re keeps tau above about 0.506.
  u=$(python3 -c "print(0.04 if $re <= 100 else 0.06)")
  steps=$(python3 -c "print(round(4 * round(37.6 * $deq) / $u))")
  echo "== Re $re (u $u, d_eq $deq, $levels level(s), $steps steps)" >&2
  "$bin" --deq "$deq" --re "$re" --u "$u" --steps "$steps" --every 4000 --tank-bottom \
    --refine-levels "$levels" | tee -a /dev/stderr | sed -n 's/^RESULT //p' >> "$out"
done
echo "wrote $out" >&2
