#!/usr/bin/env bash
# Installs the Python client as its README says (a venv over Debian's packages, pip offline
# without build isolation), then against a real daemon runs test_client.py (ctest python_client)
# or executes examples/analysis.ipynb (ctest example_notebook, with `notebook` as 4th argument).
#   check_client.sh SETTLER_BINARY SOURCE_DIR SCRATCH_DIR [notebook]
set -euo pipefail
bin=$1 src=$2 scratch=$3 what=${4:-client}
rm -rf "$scratch"
mkdir -p "$scratch"
/usr/bin/python3 -m venv --system-site-packages "$scratch/venv"
# A copy of the package: pip's setuptools build writes build/ and *.egg-info beside the sources.
cp -r "$src/python" "$scratch/package"
"$scratch/venv/bin/pip" install --quiet --no-index --no-build-isolation "$scratch/package"
cd "$scratch"  # so that the installed package is imported, not the source folder
if [ "$what" = notebook ]; then
  # Debian's kernel "python3" runs /usr/bin/python3, which does not see the venv's client: the
  # venv's own kernel of that name comes first in jupyter's search path.
  "$scratch/venv/bin/python" -m ipykernel install --sys-prefix --name python3 > /dev/null
  exec "$scratch/venv/bin/python" "$src/tests/python/run_notebook.py" "$bin" \
    "$src/examples/analysis.ipynb" "$scratch/run"
fi
exec "$scratch/venv/bin/python" "$src/tests/python/test_client.py" "$bin" "$scratch/run"
