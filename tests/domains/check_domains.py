#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Fails when two tests of one suite run joined the same DDS domain.

ctest runs tests side by side (-j2 in CI); two tests on one domain then discover each other's participants —
foreign traffic, foreign endpoints, a recorder recording the other test's topics. Which pairs overlap depends on
the scheduler, so such a collision shows up as a rare flake. Here it is found on every run, whether or not the
two happened to overlap: each participant appends "<domain> <netns> <test> <pid>" to the log
(libs/middleware/include/duet/mw/domain_log.hpp); this script reads it after the suite.

A network namespace of its own does not make a domain private: Fast DDS's shared-memory transport meets across
namespaces (its segments are files in /dev/shm), and a namespace's inode number is reused once it is gone, so two
tests' namespaces cannot be told apart by it. The check is by domain alone; the namespace is printed.

Tests that can never run at the same time may share a domain: ctest's RUN_SERIAL, or one RESOURCE_LOCK held by
both (read from `ctest --show-only=json-v1` in the build directory).

  check_domains.py LOG BUILD_DIR exit 1 and name the tests when a domain was shared
  check_domains.py --self-test   the check itself, on made-up logs
"""
import collections
import itertools
import json
import os
import subprocess
import sys
import tempfile


def exclusions(build_dir):
    """{test: (run_serial, set of resource locks)} from ctest's own listing of the suite."""
    listing = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build_dir, check=True, capture_output=True, text=True)
    out = {}
    for test in json.loads(listing.stdout)["tests"]:
        props = {p["name"]: p["value"] for p in test.get("properties", [])}
        out[test["name"]] = (bool(props.get("RUN_SERIAL", False)), set(props.get("RESOURCE_LOCK", [])))
    return out


def may_overlap(a, b, excl):
    serial_a, locks_a = excl.get(a, (False, set()))
    serial_b, locks_b = excl.get(b, (False, set()))
    return not (serial_a or serial_b or (locks_a & locks_b))


def collisions(lines, excl=None):
    """{domain: sorted test names} for every domain joined by two tests that ctest may run together."""
    users = collections.defaultdict(set)
    for number, line in enumerate(lines, 1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != 4 or not fields[0].isdigit():
            raise ValueError(f"line {number}: {line.strip()!r}: expected '<domain> <netns> <test> <pid>'")
        domain, netns, test, _ = fields
        if test == "-":
            continue  # a process outside ctest (a developer's shell with the variable set)
        users[int(domain)].add(test)
    excl = excl or {}
    out = {}
    for key, tests in users.items():
        clash = {t for a, b in itertools.combinations(sorted(tests), 2) if may_overlap(a, b, excl) for t in (a, b)}
        if clash:
            out[key] = sorted(clash)
    return out


def report(log_path, excl):
    if not os.path.exists(log_path):
        print(f"{log_path}: no participant was created (no DDS test ran)")
        return 0
    with open(log_path, encoding="utf-8") as f:
        lines = f.readlines()
    try:
        shared = collisions(lines, excl)
    except ValueError as e:
        print(f"{log_path}: {e}")
        return 1
    domains = {line.split()[0] for line in lines if line.strip()}
    if not shared:
        print(f"{log_path}: {len(lines)} participants on {len(domains)} domains, none shared between tests that may "
              "run together")
        return 0
    namespaces = collections.defaultdict(set)
    for line in lines:
        fields = line.split()
        if len(fields) == 4:
            namespaces[(int(fields[0]), fields[2])].add(fields[1])
    for domain, tests in sorted(shared.items()):
        where = "; ".join(f"{t} in {' '.join(sorted(namespaces[(domain, t)]))}" for t in tests)
        print(f"DDS domain {domain} was joined by {len(tests)} tests ({where}) — "
              f"ctest -j can run them side by side; give each its own domain (or a RESOURCE_LOCK they share)")
    return 1


def self_test():
    clean = ["150 net:[1] bench_latency_smoke 10\n", "150 net:[1] bench_latency_smoke 11\n",
             "154 net:[1] constraints_scenarios_test 12\n", "155 net:[2] netns_test 13\n", "154 net:[1] - 14\n"]
    assert collisions(clean) == {}, collisions(clean)
    shared = clean + ["154 net:[1] bench_latency_smoke 15\n"]
    assert collisions(shared) == {154: ["bench_latency_smoke", "constraints_scenarios_test"]}
    # In another network namespace too: Fast DDS's shared memory crosses them.
    assert collisions(clean + ["155 net:[3] fault_test 16\n"]) == {155: ["fault_test", "netns_test"]}
    # Never side by side: one lock held by both, or either RUN_SERIAL.
    assert collisions(shared, {"bench_latency_smoke": (False, {"x"}), "constraints_scenarios_test": (False, {"x"})}) == {}
    assert collisions(shared, {"bench_latency_smoke": (True, set())}) == {}
    assert collisions(shared, {"bench_latency_smoke": (False, {"x"}), "constraints_scenarios_test": (False, {"y"})})
    try:
        collisions(["154 net:[1]\n"])
        raise AssertionError("a short line passed")
    except ValueError as e:
        assert "line 1" in str(e)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "log")
        with open(path, "w", encoding="utf-8") as f:
            f.writelines(shared)
        assert report(path, {}) == 1
        with open(path, "w", encoding="utf-8") as f:
            f.writelines(clean)
        assert report(path, {}) == 0
    print("check_domains.py self-test passed")
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    sys.exit(report(sys.argv[1], exclusions(sys.argv[2])))
