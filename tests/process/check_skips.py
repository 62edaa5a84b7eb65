#!/usr/bin/python3
"""A process test that cannot run here (no network namespaces) exits 77, which ctest counts as skipped; with
SWIRL_REQUIRE_ALL_TESTS=1, as .ci/run sets, it fails instead, so that under CI a skip cannot hide. An `ip` that
always fails stands in for a machine without namespaces."""
import argparse
import os
import subprocess
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--bin", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    fake = os.path.join(a.work, "no-namespaces")
    os.makedirs(fake, exist_ok=True)
    with open(os.path.join(fake, "ip"), "w") as f:
        f.write("#!/bin/sh\necho 'ip: namespaces are not allowed here' >&2\nexit 1\n")
    os.chmod(os.path.join(fake, "ip"), 0o755)
    failures = 0
    for test in ("lossy-10", "multi-host"):
        for required, expected in (("0", 77), ("1", 1)):
            env = dict(os.environ, PATH=fake + os.pathsep + os.environ["PATH"], SWIRL_REQUIRE_ALL_TESTS=required)
            proc = subprocess.run([sys.executable, os.path.join(a.root, "tests", "process", "run_process_test.py"),
                                   test, "--bin", a.bin, "--root", a.root, "--domain", "0",
                                   "--work", os.path.join(a.work, "runs")],
                                  capture_output=True, text=True, timeout=120, env=env)
            ok = proc.returncode == expected
            failures += not ok
            print(("ok   " if ok else "FAIL ") + f"{test} without namespaces, SWIRL_REQUIRE_ALL_TESTS={required}: "
                  f"exit {proc.returncode} (expected {expected}) {proc.stdout.strip()[-200:]}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
