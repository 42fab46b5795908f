#!/usr/bin/python3
"""Unit tests of tests/reliability/tsan_triage.py on synthetic ThreadSanitizer reports."""
import pathlib
import re
import sys
import tempfile
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import tsan_triage  # noqa: E402

ROOT = "/src/gaia/"
SEP = "==================\n"
EXECUTOR = f"""  Thread T7 (tid=2, running) created by main thread at:
    #0 pthread_create ../../../../src/libsanitizer/tsan/tsan_interceptors_posix.cpp:1001 (libtsan.so.2+0x1)
    #1 std::thread::_M_start_thread(std::unique_ptr<std::thread::_State>, void (*)()) <null> (libstdc++.so.6+0x2)
    #2 gaia::AvatarRuntime::Create(gaia::ServerOptions const&) {ROOT}server/avatar_runtime.cc:59 (gaia-server+0x3)
"""
# A gRPC thread that gRPC started lazily from inside a gaia call (Finish on the executor).
GRPC_THREAD_FROM_GAIA = f"""  Thread T16 'default-executo' (tid=4, running) created by thread T7 at:
    #0 pthread_create ../../../../src/libsanitizer/tsan/tsan_interceptors_posix.cpp:1001 (libtsan.so.2+0x1)
    #1 grpc_core::Thread::Thread(char const*, void (*)(void*), void*, bool*) <null> (libgpr.so.29+0xb0cb)
    #2 grpc::ServerUnaryReactor::Finish(grpc::Status) /usr/include/grpcpp/support/server_callback.h:730 (gaia-server+0x4)
    #3 operator() {ROOT}server/avatar_service.cc:85 (gaia-server+0x5)
    #4 gaia::Executor::Loop() {ROOT}server/executor.cc:40 (gaia-server+0x6)
"""
GRPC_THREAD = """  Thread T{n} 'nexting_thread' (tid=3, running) created by main thread at:
    #0 pthread_create ../../../../src/libsanitizer/tsan/tsan_interceptors_posix.cpp:1001 (libtsan.so.2+0x1)
    #1 grpc_core::Thread::Thread(char const*, void (*)(void*), void*, bool*) <null> (libgpr.so.29+0xb0cb)
"""


def race(first, second, threads):
    return f"""WARNING: ThreadSanitizer: data race (pid=1)
  Write of size 8 at 0x7b0 by thread T7:
{first}
  Previous read of size 8 at 0x7b0 by thread T16:
{second}
{threads}
SUMMARY: ThreadSanitizer: data race
"""


def frame(n, function, file):
    return f"    #{n} {function} {file} (gaia-server+0x{n})"


MISSING_LOCK = race(
    "\n".join([frame(0, "std::vector<int>::push_back(int const&)", "/usr/include/c++/12/bits/stl_vector.h:1280"),
               frame(1, "gaia::StreamCore::Push()", ROOT + "server/animate_stream.cc:240")]),
    "\n".join([frame(0, "gaia::StreamCore::ReadDone(bool)", ROOT + "server/animate_stream.cc:40"),
               frame(1, "grpc::internal::CallbackWithSuccessTag::Run(bool)", "/usr/include/grpcpp/support/callback_common.h:212")]),
    EXECUTOR + GRPC_THREAD.format(n=16))
HANDOFF_TO_GRPC = race(
    frame(0, "gaia::v1::Identity::SharedCtor()", ROOT + "build/tsan/proto/gaia/v1/avatar.pb.cc:1342"),
    frame(0, "gaia::v1::Identity::~Identity()", ROOT + "build/tsan/proto/gaia/v1/avatar.pb.cc:1367"),
    EXECUTOR + GRPC_THREAD.format(n=16))
BETWEEN_GRPC_THREADS = race(
    frame(0, "gaia::StreamCore::Done()", ROOT + "server/animate_stream.cc:298"),
    frame(0, "gaia::AvatarServiceImpl::Animate(grpc::CallbackServerContext*)", ROOT + "server/avatar_service.cc:227"),
    GRPC_THREAD.format(n=7) + GRPC_THREAD.format(n=16))
BETWEEN_GRPC_THREADS_ONE_STARTED_FROM_GAIA = race(
    frame(0, "gaia::StreamCore::Done()", ROOT + "server/animate_stream.cc:298"),
    frame(0, "gaia::AvatarServiceImpl::Animate(grpc::CallbackServerContext*)", ROOT + "server/avatar_service.cc:227"),
    GRPC_THREAD.format(n=7) + GRPC_THREAD_FROM_GAIA)
INSIDE_GRPC_COPY = ("    #0 memcpy ../../../../src/libsanitizer/x.inc:827 (libtsan.so.2+0x5dda6)\n"
                    "    #1 grpc_slice_copy <null> (libgrpc.so.29+0x4d35d8)")
INSIDE_GRPC = race(
    "    #0 memcpy ../../../../src/libsanitizer/x.inc:827 (libtsan.so.2+0x5dda6)\n"
    "    #1 grpc_slice_copy <null> (libgrpc.so.29+0x4d35d8)",
    "    #0 recvmsg ../../../../src/libsanitizer/x.inc:3062 (libtsan.so.2+0x589fe)\n"
    "    #1 <null> <null> (libgrpc.so.29+0x420f1f)",
    GRPC_THREAD.format(n=7) + GRPC_THREAD.format(n=16))
# gRPC sending bytes (sendmsg in tcp_send on one of its threads) that gaia's code wrote afterwards.
SENDMSG = ("    #0 sendmsg ../../../../src/libsanitizer/x.inc:3147 (libtsan.so.2+0x5b1f2)\n"
           "    #1 tcp_send(int, msghdr const*, int*, int) <null> (libgrpc.so.29+0x432a51)")
GAIA_WRITES_AFTER_HANDOFF = race(
    "\n".join([frame(0, "memcpy", "../../../../src/libsanitizer/x.inc:827"),
               frame(1, "gaia::StreamCore::Push()", ROOT + "server/animate_stream.cc:240")]),
    SENDMSG, EXECUTOR + GRPC_THREAD.format(n=16))
# The same race on memory gaia allocated (the write itself in libprotobuf).
GAIA_BUFFER_SENT = race(
    "    #0 memcpy ../../../../src/libsanitizer/x.inc:827 (libtsan.so.2+0x5dda6)\n"
    "    #1 google::protobuf::io::EpsCopyOutputStream::Flush(unsigned char*) <null> (libprotobuf.so.32+0x1)",
    SENDMSG + "\n  Location is heap block of size 4467 at 0x7b84 allocated by thread T7:\n" +
    "\n".join([frame(0, "operator new[](unsigned long)", "../../../../src/libsanitizer/x.cpp:89"),
               frame(1, "gaia::StreamCore::Push()", ROOT + "server/animate_stream.cc:238")]),
    EXECUTOR + GRPC_THREAD.format(n=16))
# What gRPC really sends: a slice its serializer allocated, filled by protobuf before the hand-off.
SERIALIZED_SLICE_SENT = race(
    "    #0 memcpy ../../../../src/libsanitizer/x.inc:827 (libtsan.so.2+0x5dda6)\n"
    "    #1 google::protobuf::io::EpsCopyOutputStream::Flush(unsigned char*) <null> (libprotobuf.so.32+0x1)\n" +
    frame(2, "grpc::SerializationTraits<gaia::v1::AnimateResponse, void>::Serialize()",
          "/usr/include/grpcpp/impl/codegen/proto_utils.h:54") + "\n" +
    frame(3, "gaia::StreamCore::TryWrite()", ROOT + "server/animate_stream.cc:260"),
    SENDMSG + "\n  Location is heap block of size 4467 at 0x7b84 allocated by thread T7:\n" +
    "    #0 operator new[](unsigned long) ../../../../src/libsanitizer/x.cpp:89 (libtsan.so.2+0x8)\n"
    "    #1 grpc_slice_malloc_large <null> (libgrpc.so.29+0x4d3e0c)",
    EXECUTOR + GRPC_THREAD.format(n=16))
# The auth processor made on main (its allocation is TSan's "write") and locked by a gRPC thread
# that gRPC handed it to (CI, 2026-12-18); the same allocation raced by gaia's executor is a
# publication TSan would have seen, so a finding.
ALLOCATION = "\n".join([
    "    #0 operator new(unsigned long) ../../../../src/libsanitizer/tsan/tsan_new_delete.cpp:64 (libtsan.so.2+0x8)",
    frame(1, "std::shared_ptr<gaia::TokenAuthProcessor> std::make_shared<gaia::TokenAuthProcessor>()",
          "<null>"),
    frame(2, "ServerCredentialsFor", ROOT + "server/server_main.cc:138")])
LOCKED_ON_A_THREAD = "\n".join([
    "    #0 pthread_mutex_lock ../../../../src/libsanitizer/x.inc:4324 (libtsan.so.2+0x558e1)",
    frame(1, "std::mutex::lock()", "/usr/include/c++/12/bits/std_mutex.h:100"),
    frame(2, "gaia::TokenAuthProcessor::Accepts(std::basic_string_view<char>) const", ROOT + "server/token_auth.cc:46")])
MADE_THEN_HANDED_TO_GRPC = f"""WARNING: ThreadSanitizer: data race (pid=1)
  Atomic read of size 1 at 0x7b1c by thread T8:
{LOCKED_ON_A_THREAD}

  Previous write of size 8 at 0x7b1c by main thread:
{ALLOCATION}

{GRPC_THREAD.format(n=8)}
SUMMARY: ThreadSanitizer: data race
"""
MADE_THEN_RACED_BY_THE_EXECUTOR = race(LOCKED_ON_A_THREAD, ALLOCATION, EXECUTOR).replace(
    "by thread T16", "by main thread")
# MISSING_LOCK as a ccache-built tree records it: paths relative to the build directory.
MISSING_LOCK_RELATIVE = MISSING_LOCK.replace(ROOT + "server/", "../../server/")
LOCK_ORDER = f"""WARNING: ThreadSanitizer: lock-order-inversion (potential deadlock) (pid=1)
  Cycle in lock order graph: M0 => M1 => M0
  Mutex M1 acquired here while holding mutex M0 in thread T7:
{frame(0, "pthread_mutex_lock", "../../../../src/libsanitizer/x.inc:4324")}
{frame(1, "gaia::IdentityCache::Get()", ROOT + "server/identity_cache.cc:50")}
SUMMARY: ThreadSanitizer: lock-order-inversion
"""


SUPPRESSIONS = pathlib.Path(__file__).resolve().parent / "tsan.supp"


def suppressed(report, patterns):
    """Whether TSan would drop `report` for one of the `race:` templates: a template matches a
    frame's function, file or module anywhere (`*` any run, `^`/`$` anchor), in any stack."""
    for template in patterns:
        regex = "" if template.startswith("^") else ".*"
        regex += ".*".join(re.escape(part) for part in template.strip("^$").split("*"))
        regex += "$" if template.endswith("$") else ""
        for _, frames in tsan_triage.stacks(report):
            if any(re.match(regex, f[k]) for f in frames for k in ("function", "file", "module")):
                return True
    return False


def supp_patterns():
    return [line[len("race:"):] for line in SUPPRESSIONS.read_text().splitlines() if line.startswith("race:")]


class TriageTest(unittest.TestCase):
    def judge(self, report):
        return tsan_triage.judge(report, ROOT)[0]

    def test_a_missing_lock_between_gaia_threads_and_callbacks_is_a_finding(self):
        self.assertTrue(self.judge(MISSING_LOCK))

    def test_hand_offs_through_grpc_are_not(self):
        self.assertFalse(self.judge(HANDOFF_TO_GRPC))
        self.assertFalse(self.judge(BETWEEN_GRPC_THREADS))
        self.assertFalse(self.judge(BETWEEN_GRPC_THREADS_ONE_STARTED_FROM_GAIA))
        self.assertFalse(self.judge(INSIDE_GRPC))

    def test_grpc_sending_or_copying_a_buffer_gaia_wrote_or_allocated_is_a_finding(self):
        self.assertTrue(self.judge(GAIA_WRITES_AFTER_HANDOFF))
        self.assertTrue(self.judge(GAIA_BUFFER_SENT))
        self.assertTrue(self.judge(GAIA_WRITES_AFTER_HANDOFF.replace(SENDMSG, INSIDE_GRPC_COPY)))

    def test_an_object_gaia_made_and_handed_to_grpc_is_not(self):
        self.assertFalse(self.judge(MADE_THEN_HANDED_TO_GRPC))
        self.assertTrue(self.judge(MADE_THEN_RACED_BY_THE_EXECUTOR))

    def test_grpc_sending_what_its_serializer_wrote_is_not(self):
        self.assertFalse(self.judge(SERIALIZED_SLICE_SENT))

    def test_suppressions_hide_no_finding_but_grpcs_own_buffers(self):
        gaia_buffer_copied = GAIA_WRITES_AFTER_HANDOFF.replace(SENDMSG, INSIDE_GRPC_COPY)
        for report in (GAIA_WRITES_AFTER_HANDOFF, GAIA_BUFFER_SENT, MISSING_LOCK, gaia_buffer_copied):
            self.assertFalse(suppressed(report, supp_patterns()))
        self.assertTrue(suppressed(SERIALIZED_SLICE_SENT, supp_patterns()))
        # The lines they replace hid them: `race:tcp_send` the first two, `race:grpc_slice_copy`
        # gRPC copying a buffer gaia wrote after handing it over.
        self.assertTrue(suppressed(GAIA_WRITES_AFTER_HANDOFF, ["tcp_send"]))
        self.assertTrue(suppressed(GAIA_BUFFER_SENT, ["tcp_send"]))
        self.assertTrue(suppressed(gaia_buffer_copied, ["grpc_slice_copy"]))

    def test_paths_relative_to_the_build_directory_are_gaias(self):
        self.assertTrue(tsan_triage.judge(MISSING_LOCK_RELATIVE, ROOT, ROOT + "build/tsan")[0])
        self.assertTrue(tsan_triage.judge(MISSING_LOCK_RELATIVE, ROOT)[0], "build/tsan is the default")
        self.assertFalse(tsan_triage.judge(MISSING_LOCK_RELATIVE, ROOT, "/elsewhere/build")[0])

    def test_other_kinds_with_gaia_frames_are_findings(self):
        self.assertTrue(self.judge(LOCK_ORDER))

    def test_main_counts_and_fails_on_findings(self):
        with tempfile.TemporaryDirectory() as d:
            pathlib.Path(d, "tsan.1").write_text(SEP + HANDOFF_TO_GRPC + SEP + INSIDE_GRPC + SEP)
            self.assertEqual(tsan_triage.main(["triage", d, ROOT]), 0)
            pathlib.Path(d, "tsan.2").write_text(SEP + MISSING_LOCK + SEP)
            self.assertEqual(tsan_triage.main(["triage", d, ROOT]), 1)


if __name__ == "__main__":
    unittest.main()
