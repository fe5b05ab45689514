#!/usr/bin/env bash
# Creates the Python environment the peer benchmarks run in (Open3D 0.20 from PyPI, CPU build).
# Why a venv and not Debian's python3-open3d: Debian's 0.16 lacks the tensor odometry on the CPU
# (its bilateral filter is not built), which the 0.20 wheel has (docs/performance.md, "Peers").
# Idempotent: a second run only checks the versions and returns.
#   HEADON_PEER_VENV  where the venv lives (default: <repo>/.venv-bench, gitignored)
#   PYTHON            interpreter that creates it (default: python3; open3d-cpu 0.20 needs 3.8–3.12)
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="${HEADON_PEER_VENV:-${repo_root}/.venv-bench}"
python="${PYTHON:-python3}"
open3d_version="0.20.0"

if [[ -x "${venv}/bin/python" ]] &&
   "${venv}/bin/python" -c "import open3d, numpy, sys; sys.exit(open3d.__version__ != '${open3d_version}')" 2>/dev/null; then
    echo "peer venv ready: ${venv} (open3d ${open3d_version})"
    exit 0
fi

echo "creating peer venv at ${venv}"
"${python}" -m venv "${venv}"
"${venv}/bin/python" -m pip install --quiet "open3d-cpu==${open3d_version}" numpy
"${venv}/bin/python" -c "import open3d, numpy; print('peer venv ready:', '${venv}', 'open3d', open3d.__version__, 'numpy', numpy.__version__)"
