#!/usr/bin/env python3
"""Compare two shatter output trees file by file.

    scripts/compare_outputs.py BEFORE AFTER [--ignore-checks]

BEFORE and AFTER are run folders (each holding a summary.json) or folders of run
folders (out/quick). Every file present in either tree must be present in both and
byte-identical, except summary.json, which is compared as JSON without what differs
between two runs of the same case on the same build by nature: wall-clock timings and
speeds, the thread count, the commit, and absolute paths (case_file, reference data
paths); and case.toml, which records the reference data by absolute path, is compared
with those paths cut to their file names (and its manifest entry by name only, its
size and checksum following the paths). With --ignore-checks the `checks` list is left out too (for a change that
re-classifies or re-words checks but must not move the physics).

Exit 0 when the trees agree, 1 with one line per difference otherwise, 2 on bad
arguments.
"""

import json
import os
import re
import sys

# Keys of summary.json that are not outputs of the physics.
VOLATILE = {
    "wall_seconds",
    "particle_steps_per_second",
    "particle_steps_per_second_per_core",
    "threads",
    "git_commit",
    "case_file",
    "phase_seconds",
    "machine",
    "started",
}


def strip_paths(value):
    """Replaces absolute paths (strings starting with '/') by their file name."""
    if isinstance(value, dict):
        return {k: strip_paths(v) for k, v in value.items()}
    if isinstance(value, list):
        return [strip_paths(v) for v in value]
    if isinstance(value, str) and value.startswith("/"):
        return "<path>/" + os.path.basename(value)
    return value


def summary_view(path, ignore_checks):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    for key in VOLATILE:
        data.pop(key, None)
    if ignore_checks:
        data.pop("checks", None)
    # case.toml records the reference data by absolute path, so its size and checksum
    # in the manifest follow the checkout's location; the file itself is compared with
    # the paths cut (below).
    for entry in data.get("manifest", []):
        if isinstance(entry, dict) and entry.get("file") == "case.toml":
            entry.pop("bytes", None)
            entry.pop("crc32", None)
    return strip_paths(data)


def files_under(root):
    out = set()
    for folder, _, names in os.walk(root):
        for name in names:
            out.add(os.path.relpath(os.path.join(folder, name), root))
    return out


def first_difference(a, b, prefix=""):
    """The first JSON path where a and b differ, for the message."""
    if type(a) is not type(b):
        return prefix or "/"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{prefix}/{k}"
            d = first_difference(a[k], b[k], f"{prefix}/{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{prefix} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{prefix}/{i}")
            if d:
                return d
        return None
    return None if a == b else (prefix or "/")


def compare(before, after, ignore_checks):
    differences = []
    fa, fb = files_under(before), files_under(after)
    for rel in sorted(fa - fb):
        differences.append(f"only in {before}: {rel}")
    for rel in sorted(fb - fa):
        differences.append(f"only in {after}: {rel}")
    for rel in sorted(fa & fb):
        pa, pb = os.path.join(before, rel), os.path.join(after, rel)
        if os.path.basename(rel) == "summary.json":
            va, vb = summary_view(pa, ignore_checks), summary_view(pb, ignore_checks)
            if va != vb:
                differences.append(f"{rel}: differs at {first_difference(va, vb)}")
        elif os.path.basename(rel) in ("checkpoint.bin", ".lock"):
            continue
        elif os.path.basename(rel) == "case.toml":
            cut = lambda text: re.sub(r'"/[^"]*/([^"/]+)"', r'"<path>/\1"', text)
            with open(pa, encoding="utf-8") as f:
                a = cut(f.read())
            with open(pb, encoding="utf-8") as f:
                b = cut(f.read())
            if a != b:
                differences.append(f"{rel}: differs apart from absolute paths")
        else:
            with open(pa, "rb") as f:
                a = f.read()
            with open(pb, "rb") as f:
                b = f.read()
            if a != b:
                differences.append(f"{rel}: bytes differ ({len(a)} vs {len(b)} bytes)")
    return differences


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    flags = [a for a in argv[1:] if a.startswith("--")]
    unknown = [f for f in flags if f != "--ignore-checks"]
    if len(args) != 2 or unknown:
        print(
            "usage: compare_outputs.py BEFORE AFTER [--ignore-checks]"
            + (f" (unknown flag {unknown[0]}; allowed: --ignore-checks)" if unknown else ""),
            file=sys.stderr,
        )
        return 2
    before, after = args
    for d in (before, after):
        if not os.path.isdir(d):
            print(f"error: {d}: not a folder", file=sys.stderr)
            return 2
    differences = compare(before, after, "--ignore-checks" in flags)
    for d in differences:
        print(d)
    n = len(files_under(before) | files_under(after))
    print(f"{n} files compared, {len(differences)} differ")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
