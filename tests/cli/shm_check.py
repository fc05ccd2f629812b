#!/usr/bin/env python3
"""What a mission leaves in /dev/shm (Fast DDS's shared-memory files).

  shm_check.py watch SEEN          until killed: every 50 ms, appends to SEEN the /dev/shm
                                    entries that a process whose command line holds
                                    $SHM_WATCH_PATTERN has open or mapped (its segment, its lock
                                    files, the ports it listens on and writes to); the pattern
                                    comes from the environment so that this process's own
                                    command line does not hold it
  shm_check.py check SEEN           exit 1, listing them, when an entry of a group seen (a
                                    segment with its lock; a port with its locks and its mutex)
                                    is still in /dev/shm although no live process uses it (no
                                    lock of the group held, no entry open or mapped); entries
                                    another live process uses are listed and allowed
"""
import os
import sys
import time

SHM = "/dev/shm"


def group(entry):
    g = entry[4:] if entry.startswith("sem.") else entry
    for suffix in ("_mutex", "_el", "_sl"):
        if g.endswith(suffix):
            return g[: -len(suffix)]
    return g


def fast_dds(entry):
    bare = entry[4:] if entry.startswith("sem.") else entry
    return bare.startswith("fastrtps_") or bare.startswith("fast_datasharing_")


def files_of(pid):
    """The /dev/shm entries process pid has open or mapped."""
    out = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                t = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if t.startswith(SHM + "/"):
                out.add(t[len(SHM) + 1:].replace(" (deleted)", ""))
        with open(f"/proc/{pid}/maps") as f:
            for line in f:
                i = line.find(SHM + "/")
                if i >= 0:
                    out.add(line[i + len(SHM) + 1:].strip().replace(" (deleted)", ""))
    except OSError:
        pass
    return out


def pids():
    return [p for p in os.listdir("/proc") if p.isdigit()]


def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def watch(pattern, seen_file):
    seen = set()
    while True:
        for pid in pids():
            if pattern in cmdline(pid):
                new = {e for e in files_of(pid) if fast_dds(e)} - seen
                if new:
                    seen |= new
                    with open(seen_file, "a") as f:
                        f.write("".join(e + "\n" for e in sorted(new)))
        time.sleep(0.05)


def held_locks():
    held = set()
    with open("/proc/locks") as f:
        for line in f:
            for tok in line.split():
                parts = tok.split(":")
                if len(parts) == 3:
                    try:
                        held.add((int(parts[0], 16), int(parts[1], 16), int(parts[2])))
                    except ValueError:
                        continue
                    break
    return held


def check(seen_file):
    try:
        seen = {l.strip() for l in open(seen_file) if l.strip()}
    except FileNotFoundError:
        seen = set()
    ours = {group(e) for e in seen}
    left = [e for e in sorted(os.listdir(SHM)) if fast_dds(e) and group(e) in ours]
    used = set()
    for pid in pids():
        used |= files_of(pid)
    held = held_locks()
    in_use = set()
    for e in left:
        if e in used:
            in_use.add(group(e))
        if e.endswith("_el") or e.endswith("_sl"):
            try:
                st = os.stat(os.path.join(SHM, e))
            except OSError:
                continue
            if (os.major(st.st_dev), os.minor(st.st_dev), st.st_ino) in held:
                in_use.add(group(e))
    abandoned = [e for e in left if group(e) not in in_use]
    kept = [e for e in left if group(e) in in_use]
    print(f"shm: the mission's processes used {len(ours)} groups ({len(seen)} entries) of {SHM}; "
          f"{len(abandoned)} entries left abandoned, {len(kept)} still used by another process")
    if kept:
        print("  still in use: " + " ".join(kept[:10]))
    if abandoned:
        print("  abandoned: " + " ".join(abandoned[:20]))
        return 1
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "watch" and os.environ.get("SHM_WATCH_PATTERN"):
        watch(os.environ["SHM_WATCH_PATTERN"], sys.argv[2])
    elif len(sys.argv) == 3 and sys.argv[1] == "check":
        sys.exit(check(sys.argv[2]))
    else:
        sys.exit(__doc__)
