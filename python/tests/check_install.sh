#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# `cmake --install` puts an importable `duet` package under PREFIX/lib/python3.X/dist-packages.
# Usage: check_install.sh BUILD_DIR PYTHON SOURCE_DIR
set -eu
build=$1 python=$2 source=$3
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
site=$(find "$prefix" -type d -path '*dist-packages/duet' | head -n 1)
[ -n "$site" ] || { echo "no dist-packages/duet under $prefix" >&2; exit 1; }
cd "$prefix"
PYTHONPATH=$(dirname "$site") "$python" -c "
import duet, sys
assert duet.__file__.startswith('$prefix'), duet.__file__
r = duet.load_robot('$source/config/robots/kuka_lwr4.yaml')
print('installed duet at', duet.__file__, '-', r)
"
