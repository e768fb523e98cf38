#!/usr/bin/env bash
# Install PPAL-Drake into the active Python environment (a virtualenv is recommended):
#   python3 -m venv .venv && . .venv/bin/activate && ./install.sh
# 1. graphviz's `dot` (pydot renders Diagram graphs with it), from Debian's packages when root.
# 2. torch: the CPU build 2.13.0 when the local index has it (a plain `torch` requirement
#    would pull a multi-GB CUDA build); otherwise whatever pip resolves.
# 3. the package itself, editable, with the dev extras.
set -euo pipefail
cd "$(dirname "$0")"

if ! command -v dot >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq graphviz >/dev/null
  else
    echo "install.sh: graphviz 'dot' not found; install it (Debian: apt-get install graphviz)" >&2
  fi
fi

python -m pip install -q --upgrade pip
if ! python -c "import torch" >/dev/null 2>&1; then
  python -m pip install -q "torch==2.13.0" 2>/dev/null || echo "install.sh: torch 2.13.0 (CPU) not available here; pip will resolve torch" >&2
fi
python -m pip install -q -e ".[dev]"
python -c "import pydrake, torch, lcm, pydot; print('ppal-drake installed: drake', __import__('importlib.metadata').metadata.version('drake'), '| torch', torch.__version__)"
