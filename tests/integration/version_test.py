"""Every binary answers --version with one line: its name, the engine version and the git
commit it was built from (engine/core/build_info.h), and exits 0. The commit must be the
checkout's HEAD (with "-dirty" when tracked files differ), so a stale build info fails.

    version_test.py SOURCE_DIR ENGINE_VERSION BINARY...
"""
import os
import re
import subprocess
import sys


def main():
    source, engine_version, binaries = sys.argv[1], sys.argv[2], sys.argv[3:]
    head = subprocess.run(["git", "-C", source, "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True)
    expected_commit = head.stdout.strip() if head.returncode == 0 else "unknown"
    failures = []
    for binary in binaries:
        name = os.path.basename(binary)
        run = subprocess.run([binary, "--version"], capture_output=True, text=True, timeout=30)
        line = run.stdout.strip()
        match = re.fullmatch(r"(\S+) (\S+) \(commit ([0-9a-f]{12}(?:-dirty)?|unknown)\)", line)
        if run.returncode != 0 or match is None:
            failures.append(f"{name}: exit {run.returncode}, stdout {line!r}, stderr {run.stderr.strip()!r}")
            continue
        program, version, commit = match.groups()
        if program != name:
            failures.append(f"{name}: names itself {program!r}")
        if version != engine_version:
            failures.append(f"{name}: version {version!r}, engine {engine_version!r}")
        if commit.removesuffix("-dirty") != expected_commit:
            failures.append(f"{name}: commit {commit!r}, checkout at {expected_commit!r}")
        print(line)
    if failures:
        print("\n".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
