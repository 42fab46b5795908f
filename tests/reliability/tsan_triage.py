#!/usr/bin/python3
"""Judges ThreadSanitizer reports of the TSan gaia-server (tests/reliability/run.sh tsan).

    tsan_triage.py REPORT_DIR REPO_ROOT [BUILD_DIR]

Debian's gRPC is not instrumented: TSan sees its threads only through the interceptors it calls
(memcpy, malloc, recvmsg, ...) and not the synchronisation inside it, so every hand-off through
gRPC looks like a race: between gRPC's own threads, and between gaia's threads and gRPC's (a
response filled on the executor and destroyed by gRPC after Finish; a reactor made on one gRPC
thread and finished on another). Those cannot be judged here. A data race is a FINDING when
both racing accesses are made by gaia's hand-written code (the first frame of each access stack
that is not the sanitizer, the C++ standard library or Abseil's inline headers lies under
REPO_ROOT, outside its build/ tree of generated code) and at least one of the two threads is
gaia's (main, or created from gaia's code: the executor, thread pools): that is the shape of a
missing lock between gaia's own threads and its callbacks, whose locks TSan does see. Any other
kind of report (lock-order inversion, use after free, thread leak, ...) is a finding when any
frame is gaia's. A data race in which gRPC's socket I/O reads bytes it was handed (sendmsg in
tcp_send, memcpy in grpc_slice_copy) is a FINDING when the other access is gaia's hand-written
code or gaia's hand-written code allocated the memory: gaia kept writing a buffer after handing it
to gRPC (tsan.supp no longer hides these; the bytes gRPC sends are otherwise in slices it
allocated and protobuf filled). A data race whose access on gaia's thread is the allocation of
the memory (operator new or malloc the first frame of its stack) and whose other access is on a
gRPC thread is a hand-off: gaia made the object (the auth processor, a reactor) and handed it to
gRPC, whose queues TSan cannot see; had gaia published it through its own threads, TSan would see
that synchronisation, and a plain pointer handed over unsynchronised is a race of its own on the
pointer. Everything else is counted, grouped by the owning frames, and
summarised. Not covered: a race between two gRPC threads both running gaia callbacks (gRPC
serialises a reactor's callbacks, through the synchronisation TSan cannot see).

Source paths a compiler recorded relative (ccache's base_dir rewrites them so) are taken relative
to BUILD_DIR (default REPO_ROOT/build/tsan, the tsan preset's).

Exit status: 0 without findings, 1 with (each printed in full), 2 on bad usage.
"""
import collections
import os
import pathlib
import re
import sys

FRAME = re.compile(r"^\s+#\d+ (?P<function>.*?) (?P<file>\S+) \((?P<module>[^)]*)\)$")
ACCESS = re.compile(r"^  (Previous )?(atomic |Atomic )?(read|write|Read|Write) of size \d+ at \S+ by (?P<thread>main thread|thread T\d+)")
THREAD = re.compile(r"^  Thread (?P<thread>T\d+) .*created by")
LOCATION = re.compile(r"^  Location is heap block")
# gRPC reading bytes it was handed: sending them on a socket, copying them between slices.
GRPC_IO = ("tcp_send", "grpc_slice_copy")
ALLOCATORS = ("operator new", "malloc", "calloc", "realloc", "posix_memalign", "aligned_alloc")
PASS_THROUGH = ("/usr/include/c++/", "/usr/include/x86_64-linux-gnu/c++/", "/usr/include/absl/", "libsanitizer/",
                "libtsan.so")


def absolute(file, build_dir):
    """`file` (path:line) made absolute against `build_dir` if the compiler recorded it relative."""
    if file.startswith("/") or file.startswith("<") or build_dir is None:
        return file
    return os.path.normpath(os.path.join(build_dir, file))


def stacks(report, build_dir=None):
    """[(header line, [frames])] for each stack of one report."""
    result, current, header = [], None, ""
    for line in report.splitlines():
        frame = FRAME.match(line)
        if frame:
            if current is None:
                current = []
                result.append((header, current))
            f = frame.groupdict()
            f["file"] = absolute(f["file"], build_dir)
            current.append(f)
        else:
            current = None
            header = line
    return result


def owner(frames):
    """The first frame that is not a pass-through (sanitizer, std::, absl inline headers)."""
    for f in frames:
        where = f["file"] + " " + f["module"]
        if any(p in where for p in PASS_THROUGH) or f["function"].startswith(("std::", "__gnu_cxx::")):
            continue
        return f
    return frames[0] if frames else None


def in_repo(frame, root):
    return frame is not None and frame["file"].startswith(root) and "/usr/include/" not in frame["file"]


def hand_written(frame, root):
    return in_repo(frame, root) and not frame["file"].startswith(root + "build/")


def grpc_io(frames):
    return any(re.sub(r"\(.*", "", f["function"]) in GRPC_IO for f in frames)


def gaia_buffer_in_grpc_io(all_stacks, root):
    """Whether gRPC's socket I/O raced with a write by gaia's code, or on memory gaia allocated."""
    accesses = [frames for h, frames in all_stacks if ACCESS.match(h)]
    io = [grpc_io(frames) for frames in accesses]
    if len(accesses) != 2 or io.count(True) != 1:
        return False
    other = accesses[io.index(False)]
    allocations = [frames for h, frames in all_stacks if LOCATION.match(h)]
    return hand_written(owner(other), root) or any(hand_written(owner(a), root) for a in allocations)


def allocation(frames):
    """Whether an access stack is the allocation of the memory (TSan counts it as a write)."""
    return bool(frames) and frames[0]["function"].startswith(ALLOCATORS)


def judge(report, root, build_dir=None):
    """(is_finding, group name) for one report."""
    kind = re.search(r"WARNING: ThreadSanitizer: (.*?) \(pid", report)
    kind = kind.group(1) if kind else "unknown"
    all_stacks = stacks(report, build_dir if build_dir is not None else root + "build/tsan")
    if not kind.startswith("data race"):
        return any(hand_written(f, root) for _, frames in all_stacks for f in frames), kind
    # A thread is gaia's when gaia's code started it (the executor, pools): the first frame past
    # pthread_create and std::thread is gaia's. gRPC starts its own threads lazily, sometimes from
    # inside a gaia call (grpc_core::Thread under the executor's Finish): those stay gRPC's.
    gaia_threads = {"main thread"} | {
        "thread " + THREAD.match(h).group("thread")
        for h, frames in all_stacks if THREAD.match(h) and in_repo(owner(frames), root)}
    raced = [(ACCESS.match(h).group("thread"), frames) for h, frames in all_stacks if ACCESS.match(h)]
    accesses = [(t, owner(frames)) for t, frames in raced]
    made_then_handed_to_grpc = any(allocation(frames) for _, frames in raced) and not all(
        t in gaia_threads for t, _ in raced)
    hit = (len(accesses) == 2 and all(hand_written(o, root) for _, o in accesses) and
           any(t in gaia_threads for t, _ in accesses) and not made_then_handed_to_grpc) or \
        gaia_buffer_in_grpc_io(all_stacks, root)
    names = sorted({(o["function"] if o["function"] != "<null>" else o["module"].split("+")[0])
                    for _, o in accesses if o})
    return hit, "data race: " + " / ".join(names)


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    report_dir, root = pathlib.Path(argv[1]), str(pathlib.Path(argv[2]).resolve()) + "/"
    build_dir = str(pathlib.Path(argv[3]).resolve()) if len(argv) == 4 else None
    findings, internal = [], collections.Counter()
    for path in sorted(report_dir.glob("*")):
        for report in path.read_text(errors="replace").split("==================\n"):
            if "WARNING: ThreadSanitizer" not in report:
                continue
            hit, group = judge(report, root, build_dir)
            if hit:
                findings.append((path.name, report))
            else:
                internal[group] += 1
    print(f"tsan_triage: {sum(internal.values())} gRPC-internal report(s), {len(findings)} finding(s)")
    for group, n in internal.most_common():
        print(f"  {n:4d}  {group}")
    for name, report in findings:
        print(f"--- FINDING in {name}:\n{report}")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
