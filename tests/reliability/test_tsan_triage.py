#!/usr/bin/python3
"""Unit tests of tests/reliability/tsan_triage.py on synthetic ThreadSanitizer reports."""
import pathlib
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
INSIDE_GRPC = race(
    "    #0 memcpy ../../../../src/libsanitizer/x.inc:827 (libtsan.so.2+0x5dda6)\n"
    "    #1 grpc_slice_copy <null> (libgrpc.so.29+0x4d35d8)",
    "    #0 recvmsg ../../../../src/libsanitizer/x.inc:3062 (libtsan.so.2+0x589fe)\n"
    "    #1 <null> <null> (libgrpc.so.29+0x420f1f)",
    GRPC_THREAD.format(n=7) + GRPC_THREAD.format(n=16))
LOCK_ORDER = f"""WARNING: ThreadSanitizer: lock-order-inversion (potential deadlock) (pid=1)
  Cycle in lock order graph: M0 => M1 => M0
  Mutex M1 acquired here while holding mutex M0 in thread T7:
{frame(0, "pthread_mutex_lock", "../../../../src/libsanitizer/x.inc:4324")}
{frame(1, "gaia::IdentityCache::Get()", ROOT + "server/identity_cache.cc:50")}
SUMMARY: ThreadSanitizer: lock-order-inversion
"""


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
