#!/usr/bin/env python3
"""check_layering.py — do the rooms' #include lines keep the layering of docs/conventions.md?

Usage: scripts/check_layering.py [SOURCE_DIR]   (default: the directory above this script)

Reads every .h and .cpp file of the source rooms (core, slicer, config, drivers/protocol,
drivers, sim, machine, console, app) and each `#include "ROOM/..."` line in it, and checks
the included room against ALLOWED below (the room itself is always allowed; a few single
headers are allowed to a room that may not use the rest of theirs). tests/, bench/ and
fuzz/ sit on top of every room and are not checked.

Output: one line per offending include, "FILE:LINE: includes "PATH" (ROOM may include
...)", and exit status 1; otherwise one summary line and exit status 0. An include whose
first path component is not a room (a system header in quotes, a header next to the file)
is not a layering question and is skipped.
"""

import os
import re
import sys

# Room -> the rooms (or single headers) it may include besides itself. Keep in step with
# docs/conventions.md ("Rooms and dependencies").
ALLOWED = {
    "core": set(),
    "slicer": {"core"},
    "protocol": {"core"},
    "config": {"core", "protocol"},
    "drivers": {"core", "protocol"},
    "sim": {"core", "protocol", "config", "slicer", "drivers/serial_port.h"},
    "machine": {"core", "drivers", "protocol", "config", "slicer"},
    "console": {"core", "machine", "sim", "drivers", "protocol", "config", "slicer"},
    "app": {"core", "console", "machine", "sim", "drivers", "protocol", "config", "slicer"},
}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def room_of(path):
    """The room a source-relative path belongs to, or None if it is not in one."""
    parts = path.split("/")
    if len(parts) >= 2 and parts[0] == "drivers" and parts[1] == "protocol":
        return "protocol"
    return parts[0] if len(parts) >= 2 and parts[0] in ALLOWED else None


def room_files(root):
    """(relative path, room) of every .h/.cpp file of the source rooms, sorted."""
    out = []
    for top in ("core", "slicer", "config", "drivers", "sim", "machine", "console", "app"):
        for d, _, names in os.walk(os.path.join(root, top)):
            for n in names:
                if n.endswith((".h", ".cpp")):
                    rel = os.path.relpath(os.path.join(d, n), root).replace(os.sep, "/")
                    out.append((rel, room_of(rel)))
    return sorted(out)


def problems(root):
    """The offending includes (one message each), and how many files and includes were read."""
    files = includes = 0
    bad = []
    for rel, room in room_files(root):
        files += 1
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = m.group(1)
                to = room_of(target)
                if to is None:
                    continue
                includes += 1
                allowed = ALLOWED[room]
                if to == room or to in allowed or target in allowed:
                    continue
                may = ", ".join(sorted(allowed)) or "nothing outside itself"
                bad.append(f'{rel}:{number}: includes "{target}" ({room} may include {may})')
    return bad, files, includes


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    bad, files, includes = problems(os.path.abspath(root))
    for b in bad:
        print(b)
    if bad:
        print(f"check_layering: {len(bad)} include(s) break the layering (docs/conventions.md)")
        return 1
    print(f"check_layering: {includes} room includes in {files} files keep the layering")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
