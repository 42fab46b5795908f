#!/usr/bin/env bash
# The reliability checks beyond `./gaia test` (docs/RELIABILITY.md), one per argument:
#   fuzz  the libFuzzer targets (fuzz preset, clang) from their seed corpus, ≥ 1M executions
#   asan  the unit and integration tests built with ASan + UBSan (debug preset); the servers,
#         clients and tools they start are instrumented too
#   tsan  the server's concurrency tests (multi-stream, drain, limits, faults, load) from the
#         release build against a ThreadSanitizer gaia-server (tsan preset), reports triaged
# asan: a sanitizer report anywhere (test process or a child) fails the check: children write
# their reports to build/debug/reports/, which must stay empty. tsan: a report in which gaia's
# code is a racing party fails it (tests/reliability/tsan_triage.py; reports wholly inside the
# uninstrumented gRPC are counted, not judged). Needs the release build for tsan.
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc)

# Fails when any process left a sanitizer report in `dir`.
check_reports() {
  local dir=$1
  if compgen -G "$dir/*" > /dev/null; then
    cat "$dir"/* >&2
    echo "sanitizer reports in $dir" >&2
    return 1
  fi
}

fuzz() {
  cmake --preset fuzz > /dev/null
  cmake --build --preset fuzz -j "$jobs"
  bash fuzz/run.sh "${GAIA_FUZZ_RUNS:-200000}"
}

asan() {
  cmake --preset debug > /dev/null
  cmake --build --preset debug -j "$jobs"
  local reports=$PWD/build/debug/reports
  rm -rf "$reports" && mkdir -p "$reports"
  # The load test's duration is the release run's business; 20 s exercises the same paths here.
  # Not run under ASan (all run in ./gaia test): DockerfileRuntimeStage… checks the runtime image
  # against the NEEDED libraries of release binaries (sanitizer builds also need libasan8, c-ares,
  # re2); the `eval` label and the face nets' tfjs golden test, whose time is Node's, not gaia's;
  # the end-to-end neural runs (random StyleGAN2 weights at T = 256 through gaia-tool and
  # gaia-server: minutes of -O1 oneDNN-fed loops whose code NeuralGolden.* covers layer by layer
  # under ASan) and the brute-force UV-binding reference (a quadratic search, no gaia buffers);
  # the tests whose time is another runtime's (headless Chromium driving the viewer, the Node and
  # Python gRPC clients, Python-only unit tests and snippets), whose server paths the C++ client
  # and HTTP tests drive under ASan too; the photo fit's accuracy over 21 rendered views (Ceres at
  # -O1 for minutes), whose fit FitLandmarks.* and PhotoIntegration.* run under ASan, and the
  # trackers on rendered sequences (the same for tens of frames), whose per-frame fit
  # FitLandmarksNext.* and whose command TrackCommand.BadFolders… run under ASan.
  local exclude='^(DeployConfig\.DockerfileRuntimeStage.*|EvalJudge|FaceGolden\..*|NeuralTool\.(RendersAndExports|IdentityIsBitIdentical|RendersAgora).*|NeuralServer\.Serves.*|LowRankExpression\.ToolAndServerFlag|UvBindings\.MatchesBruteForce.*|ViewerBrowser\..*|ForeignClients\..*|FlameToNpz\.PythonUnitTestsPass|TsanTriage\..*|ClientsSnippet\.Python.*|LandmarkFitRender\.FittedViewOfRenders|LandmarkTrackRender\..*|TrackCommand\.Follows.*)$'
  GAIA_LOAD_SECONDS=20 \
  ASAN_OPTIONS="log_path=$reports/asan:detect_leaks=1:abort_on_error=0" \
  UBSAN_OPTIONS="log_path=$reports/ubsan:print_stacktrace=1:halt_on_error=1" \
    ctest --preset debug --exclude-regex "${GAIA_ASAN_EXCLUDE:-$exclude}"
  check_reports "$reports"
}

tsan() {
  cmake --preset tsan > /dev/null
  cmake --build --preset tsan -j "$jobs"
  local reports=$PWD/build/tsan/reports
  rm -rf "$reports" && mkdir -p "$reports"
  # Servers keep running and keep their exit status (exitcode=0) past a report; the triage then
  # fails the check on any report in which gaia's code is a racing party (tsan_triage.py).
  # Not run here: the bit-for-bit comparison with the in-process (release, -O3) pipeline, and the
  # cache-pressure RSS bound (TSan's shadow memory and free quarantine); both run in ./gaia test.
  local rc=0
  GAIA_LOAD_SECONDS=30 GAIA_SERVER_BINARY=$PWD/build/tsan/server/gaia-server \
  TSAN_OPTIONS="log_path=$reports/tsan:halt_on_error=0:exitcode=0:history_size=7:second_deadlock_stack=1:suppressions=$PWD/tests/reliability/tsan.supp" \
    build/release/tests/gaia_tests \
    --gtest_filter='ServerIntegration.*:AuthIntegration.PerClient*:Faults.*:Load.*:ForeignClients.Python*-ServerIntegration.GaussianBuffersMatchTheInProcessPipelineBitForBit:Faults.CachePressure*' \
    || rc=$?
  /usr/bin/python3 tests/reliability/tsan_triage.py "$reports" "$PWD" "$PWD/build/tsan" || rc=1
  return "$rc"
}

for check in "$@"; do
  case "$check" in
    fuzz|asan|tsan) "$check" ;;
    *) echo "usage: tests/reliability/run.sh fuzz|asan|tsan ..." >&2; exit 2 ;;
  esac
done
