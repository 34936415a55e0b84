#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# The cores link no DDS vendor: no library of Fast DDS (libfastrtps, libfastcdr) or Cyclone DDS (libddsc) among
# the NEEDED entries of a binary built from them. Usage: check_no_dds.sh CONTROL -- BINARY...
# CONTROL is a binary that does talk DDS: the check must see the vendors there, or it proves nothing.
set -eu
dds='libfastrtps|libfastcdr|libddsc'
control=$1
shift
[ "$1" = "--" ] && shift
if ! readelf -d "$control" | grep NEEDED | grep -Eq "$dds"; then
  echo "check_no_dds: the control binary $control links no DDS library: the check cannot see one" >&2
  exit 2
fi
status=0
for b in "$@"; do
  found=$(readelf -d "$b" | grep NEEDED | grep -Eo "$dds[^]]*" || true)
  if [ -n "$found" ]; then
    echo "FAIL $(basename "$b") links a DDS vendor: $(echo $found)" >&2
    status=1
  else
    echo "ok   $(basename "$b"): no DDS library"
  fi
done
exit $status
