#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Every npm package the tests install (tests/js/package-lock.json) runs on Debian 12's own Node.js.

The development machines had a newer Node preinstalled, so a package needing Node 20 (playwright-core 1.66) passed
here and failed on a bare Debian 12 (Node 18.20.4). This reads each package's `engines.node` range from the lock
and checks that Debian 12's version satisfies it: ranges of comparators (>=, >, <=, <, =, ^, ~, x-ranges), joined by
spaces (and) and || (or).
"""
import json
import re
import sys

DEBIAN_12_NODE = (18, 20, 4)  # nodejs 18.20.4+dfsg-1~deb12u3, bookworm(-security)


def version(text):
    parts = [p for p in re.split(r"\.", text.strip().lstrip("v")) if p not in ("", "x", "X", "*")]
    nums = [int(re.match(r"\d+", p).group(0)) for p in parts[:3]]
    return nums


def satisfies(v, comparator):
    m = re.match(r"^(>=|<=|>|<|=|\^|~)?\s*(.*)$", comparator.strip())
    op, rest = m.group(1) or "=", m.group(2)
    if rest in ("", "*", "x"):
        return True
    want = version(rest)
    n = len(want)
    full = tuple(want + [0] * (3 - n))
    if op == "^":
        upper = (full[0] + 1, 0, 0) if full[0] > 0 else (0, full[1] + 1, 0)
        return full <= v < upper
    if op == "~":
        upper = (full[0], full[1] + 1, 0) if n >= 2 else (full[0] + 1, 0, 0)
        return full <= v < upper
    if op == "=":  # "18" or "18.x" means any 18
        return tuple(v[:n]) == tuple(want)
    return {">=": v >= full, ">": v > full, "<=": v <= full, "<": v < full}[op]


def range_ok(v, text):
    for alternative in text.split("||"):
        comparators = re.findall(r"(?:>=|<=|>|<|=|\^|~)?\s*[\dvxX*][\w.*]*", alternative)
        if comparators and all(satisfies(v, c) for c in comparators):
            return True
    return False


def main(lock_path):
    lock = json.load(open(lock_path))
    bad = []
    for name, pkg in sorted(lock.get("packages", {}).items()):
        need = (pkg.get("engines") or {}).get("node") if isinstance(pkg.get("engines"), dict) else None
        if name and need and not range_ok(DEBIAN_12_NODE, need):
            bad.append(f"{name.removeprefix('node_modules/')} {pkg.get('version')} needs Node {need}")
    for b in bad:
        print(f"{lock_path}: {b}; Debian 12 has {'.'.join(map(str, DEBIAN_12_NODE))}", file=sys.stderr)
    print(f"{len(lock.get('packages', {})) - 1} packages checked against Node {'.'.join(map(str, DEBIAN_12_NODE))}: "
          f"{len(bad)} refuse it")
    return 1 if bad else 0


if __name__ == "__main__":
    # Self-check of the range reader on the forms npm packages use.
    v = DEBIAN_12_NODE
    assert range_ok(v, ">=18") and range_ok(v, ">= 14") and not range_ok(v, ">=20")
    assert range_ok(v, "^14.17.0 || ^16.10.0 || >=17.0.0") and not range_ok(v, "^14 || ^16")
    assert range_ok(v, ">=16 <19") and not range_ok(v, ">=16 <18") and range_ok(v, "18.x") and range_ok(v, "~18.20")
    sys.exit(main(sys.argv[1]))
