// Integration tests: the real gaia-server binary on a loopback port, driven through gaia.v1 —
// identities (content addresses, paging, delete, persistence across restarts, eviction with
// bit-identical regeneration), Animate to JPEG and to Gaussian buffers (decoded and compared with
// the same pipeline run in-process), LATEST vs LOSSLESS, per-field validation, limits,
// concurrent streams, client cancel and SIGTERM drain.
#include <filesystem>
#include <thread>

#include "core/avatar/avatar.h"
#include "core/encode/gaussian_buffer.h"
#include "core/generator/procedural_generator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"
#include "tests/uv/uv_test_support.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

constexpr int kUv = 64;  // small identities: fast tests

std::vector<std::string> BaseArgs() { return {"--uv-resolution", std::to_string(kUv), "--threads", "2"}; }

std::string Create(v1::AvatarService::Stub& stub, uint64_t seed, std::vector<float> shape = {}) {
  grpc::ClientContext ctx;
  v1::CreateIdentityRequest request;
  request.mutable_spec()->set_seed(seed);
  for (float s : shape) request.mutable_spec()->add_shape(s);
  v1::Identity identity;
  const grpc::Status status = stub.CreateIdentity(&ctx, request, &identity);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return identity.id();
}

struct StreamResult {
  grpc::Status status;
  std::vector<v1::AnimateResponse> responses;
  std::vector<v1::Frame> frames;  // whole (chunks joined)
  std::string gaussian_static;
  v1::StreamStats stats;
  std::vector<v1::InBandStatus> statuses;
};

v1::FlameFrame Frame(uint64_t sequence, float smile, float jaw = 0) {
  v1::FlameFrame f;
  f.set_sequence(sequence);
  f.set_time_code(sequence / 25.0);
  f.add_expr(0);
  f.add_expr(smile);
  for (float v : {jaw, 0.0f, 0.0f}) f.add_jaw_pose(v);
  return f;
}

// Sends config, the frames and the end marker (on a writer thread) and reads everything.
StreamResult RunStream(v1::AvatarService::Stub& stub, const v1::StreamConfig& config,
                       const std::vector<v1::FlameFrame>& frames, bool send_end = true,
                       std::function<void(grpc::ClientContext&, int)> on_response = nullptr) {
  grpc::ClientContext ctx;
  auto stream = stub.Animate(&ctx);
  std::thread writer([&] {
    v1::AnimateRequest r;
    *r.mutable_config() = config;
    if (!stream->Write(r)) return;
    for (const v1::FlameFrame& f : frames) {
      v1::AnimateRequest fr;
      *fr.mutable_frame() = f;
      if (!stream->Write(fr)) return;
    }
    if (send_end) {
      v1::AnimateRequest end;
      end.mutable_end();
      stream->Write(end);
    }
    stream->WritesDone();
  });
  StreamResult result;
  v1::AnimateResponse response;
  std::string pending;
  while (stream->Read(&response)) {
    result.responses.push_back(response);
    if (response.has_frame()) {
      pending += response.frame().payload();
      if (response.frame().chunk_index() + 1 == response.frame().chunk_count()) {
        v1::Frame whole = response.frame();
        whole.set_payload(pending);
        pending.clear();
        result.frames.push_back(whole);
      }
    }
    if (response.has_gaussian_static()) result.gaussian_static += response.gaussian_static().payload();
    if (response.has_stats()) result.stats = response.stats();
    if (response.has_status()) result.statuses.push_back(response.status());
    if (on_response) on_response(ctx, static_cast<int>(result.responses.size()));
  }
  writer.join();
  result.status = stream->Finish();
  return result;
}

v1::StreamConfig Config(const std::string& id, v1::OutputFormat format, int size, v1::DeliveryPolicy policy) {
  v1::StreamConfig c;
  c.set_identity_id(id);
  c.mutable_output()->set_format(format);
  c.mutable_output()->set_width(size);
  c.set_policy(policy);
  return c;
}

TEST(ServerIntegration, IdentitiesAreContentAddressedPagedAndDeletable) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string a = Create(*stub, 1, {0.5f});
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(Create(*stub, 1, {0.5f, 0.0f, 0.0f}), a) << "trailing zero β is the same spec";
  const std::string b = Create(*stub, 2);
  const std::string c = Create(*stub, 3);
  EXPECT_NE(a, b);
  std::set<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    grpc::ClientContext ctx;
    v1::ListIdentitiesRequest request;
    request.set_page_size(2);
    request.set_page_token(token);
    v1::ListIdentitiesResponse page;
    ASSERT_TRUE(stub->ListIdentities(&ctx, request, &page).ok());
    for (const auto& i : page.identities()) seen.insert(i.id());
    token = page.next_page_token();
    ++pages;
  } while (!token.empty());
  EXPECT_EQ(seen, (std::set<std::string>{a, b, c}));
  EXPECT_EQ(pages, 2);
  {
    grpc::ClientContext ctx;
    v1::DeleteIdentityRequest request;
    request.set_id(b);
    v1::DeleteIdentityResponse response;
    ASSERT_TRUE(stub->DeleteIdentity(&ctx, request, &response).ok());
  }
  grpc::ClientContext ctx;
  v1::GetIdentityRequest get;
  get.set_id(b);
  v1::Identity identity;
  EXPECT_EQ(stub->GetIdentity(&ctx, get, &identity).error_code(), grpc::NOT_FOUND);
}

TEST(ServerIntegration, JpegFramesFollowTheExpressionAndRepeatForEqualInputs) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 4);
  const StreamResult r =
      RunStream(*stub, Config(id, v1::JPEG, 96, v1::LOSSLESS), {Frame(0, 0), Frame(1, 1.5f, 0.25f), Frame(2, 0)});
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_TRUE(r.responses[0].has_config());
  EXPECT_EQ(r.responses[0].config().output().width(), 96);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.frames[i].sequence(), static_cast<uint64_t>(i));
    EXPECT_EQ(r.frames[i].payload().substr(0, 2), std::string("\xFF\xD8", 2)) << "a JPEG";
    EXPECT_THAT(r.frames[i].payload(), HasSubstr("digitalsourcetype/algorithmicMedia"));
    EXPECT_THAT(r.frames[i].payload(), HasSubstr(id));
  }
  // Compared as booleans: a failure names the frames, not 2 KB of JPEG bytes.
  EXPECT_TRUE(r.frames[0].payload() == r.frames[2].payload()) << "same input, same bytes: frames 0 and 2 differ";
  EXPECT_TRUE(r.frames[0].payload() != r.frames[1].payload()) << "frame 1 (a smile) equals frame 0";
  EXPECT_EQ(r.stats.frames_received(), 3u);
  EXPECT_EQ(r.stats.frames_sent(), 3u);
}

TEST(ServerIntegration, GaussianBuffersMatchTheInProcessPipelineBitForBit) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 5, {0.3f, -0.2f});
  const std::vector<v1::FlameFrame> frames = {Frame(0, 1.0f, 0.2f), Frame(1, -0.5f, 0.1f)};
  const StreamResult r = RunStream(*stub, Config(id, v1::GAUSSIANS_F32, 64, v1::LOSSLESS), frames);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_EQ(r.frames.size(), 2u);
  auto part = DecodeGaussianStatic(r.gaussian_static);
  ASSERT_TRUE(part.ok()) << part.status();
  // The same identity and frames in-process.
  auto rig = BuildAvatarRig(ProceduralHeadShared(), kUv, kUv);
  ASSERT_TRUE(rig.ok());
  ProceduralGenerator generator(*rig);
  ThreadPool pool(2);
  IdentitySpec spec;
  spec.seed = 5;
  spec.beta = {0.3f, -0.2f};
  auto identity = CreateIdentity(**rig, generator, spec, &pool);
  ASSERT_TRUE(identity.ok());
  Avatar avatar(*rig, *identity, generator, &pool);
  for (size_t f = 0; f < frames.size(); ++f) {
    FlameParams params;
    params.expr = {frames[f].expr().begin(), frames[f].expr().end()};
    params.jaw_pose = {frames[f].jaw_pose(0), 0, 0};
    const GaussianCloud& local = avatar.Animate(params);
    auto seq = ApplyGaussianDynamic(r.frames[f].payload(), part->dynamic_index, part->cloud);
    ASSERT_TRUE(seq.ok()) << seq.status();
    EXPECT_EQ(*seq, f);
    EXPECT_EQ(part->cloud.positions, local.positions);
    EXPECT_EQ(part->cloud.rotations, local.rotations);
    EXPECT_EQ(part->cloud.scales, local.scales);
    EXPECT_EQ(part->cloud.opacities, local.opacities);
    EXPECT_EQ(part->cloud.sh, local.sh);
  }
}

TEST(ServerIntegration, LosslessDeliversEveryFrameLatestDropsStaleOnes) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 6);
  std::vector<v1::FlameFrame> frames;
  for (int i = 0; i < 40; ++i) frames.push_back(Frame(i, std::sin(0.3f * i)));
  const StreamResult lossless = RunStream(*stub, Config(id, v1::JPEG, 384, v1::LOSSLESS), frames);
  ASSERT_TRUE(lossless.status.ok()) << lossless.status.error_message();
  ASSERT_EQ(lossless.frames.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(lossless.frames[i].sequence(), i);
  EXPECT_EQ(lossless.stats.frames_dropped_stale(), 0u);
  const StreamResult latest = RunStream(*stub, Config(id, v1::JPEG, 384, v1::LATEST), frames);
  ASSERT_TRUE(latest.status.ok()) << latest.status.error_message();
  EXPECT_LT(latest.frames.size(), frames.size()) << "frames sent faster than rendered must be dropped";
  EXPECT_GT(latest.stats.frames_dropped_stale(), 0u);
  EXPECT_EQ(latest.frames.size() + latest.stats.frames_dropped_stale(), frames.size());
  ASSERT_FALSE(latest.frames.empty());
  EXPECT_EQ(latest.frames.back().sequence(), frames.size() - 1) << "the newest frame is always delivered";
  for (size_t i = 1; i < latest.frames.size(); ++i) EXPECT_GT(latest.frames[i].sequence(), latest.frames[i - 1].sequence());
}

TEST(ServerIntegration, BadInputsAreRejectedNamingTheField) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 7);
  struct Case {
    std::function<void(v1::StreamConfig&, v1::FlameFrame&)> mutate;
    grpc::StatusCode code;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](v1::StreamConfig& c, v1::FlameFrame&) { c.set_identity_id("nope"); }, grpc::NOT_FOUND, "config.identity_id"},
      {[](v1::StreamConfig& c, v1::FlameFrame&) { c.mutable_output()->set_width(100000); }, grpc::INVALID_ARGUMENT,
       "config.output.width"},
      {[](v1::StreamConfig& c, v1::FlameFrame&) { c.mutable_output()->set_jpeg_quality(101); }, grpc::INVALID_ARGUMENT,
       "config.output.jpeg_quality"},
      {[](v1::StreamConfig& c, v1::FlameFrame&) { c.set_expr_dim(101); }, grpc::INVALID_ARGUMENT, "config.expr_dim"},
      {[](v1::StreamConfig& c, v1::FlameFrame&) { c.mutable_camera()->mutable_orbit()->set_radius(-1); },
       grpc::INVALID_ARGUMENT, "config.camera.orbit.radius"},
      {[](v1::StreamConfig&, v1::FlameFrame& f) { f.set_jaw_pose(0, NAN); }, grpc::INVALID_ARGUMENT, "frame.jaw_pose[0]"},
      {[](v1::StreamConfig&, v1::FlameFrame& f) { f.add_eyes_pose(0.1f); }, grpc::INVALID_ARGUMENT, "frame.eyes_pose"},
      {[](v1::StreamConfig&, v1::FlameFrame& f) { f.mutable_expr()->Resize(101, 0.0f); }, grpc::INVALID_ARGUMENT,
       "frame.expr"},
      {[](v1::StreamConfig&, v1::FlameFrame& f) { f.add_translation(1e9f); f.add_translation(0); f.add_translation(0); },
       grpc::INVALID_ARGUMENT, "frame.translation[0]"},
  };
  for (const Case& c : cases) {
    v1::StreamConfig config = Config(id, v1::JPEG, 64, v1::LOSSLESS);
    v1::FlameFrame frame = Frame(0, 0.5f);
    c.mutate(config, frame);
    const StreamResult r = RunStream(*stub, config, {frame});
    EXPECT_EQ(r.status.error_code(), c.code) << c.field << ": " << r.status.error_message();
    EXPECT_THAT(r.status.error_message(), HasSubstr(c.field));
  }
  // A frame before the config.
  {
    grpc::ClientContext ctx;
    auto stream = stub->Animate(&ctx);
    v1::AnimateRequest r;
    *r.mutable_frame() = Frame(0, 0);
    stream->Write(r);
    stream->WritesDone();
    v1::AnimateResponse response;
    while (stream->Read(&response)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), grpc::FAILED_PRECONDITION);
  }
  // Unary validation.
  grpc::ClientContext ctx;
  v1::CreateIdentityRequest create;
  create.mutable_spec()->mutable_shape()->Resize(301, 0.1f);
  v1::Identity identity;
  const grpc::Status s = stub->CreateIdentity(&ctx, create, &identity);
  EXPECT_EQ(s.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("spec.shape"));
  grpc::ClientContext ctx2;
  v1::ListIdentitiesRequest list;
  list.set_page_size(5000);
  v1::ListIdentitiesResponse page;
  EXPECT_THAT(stub->ListIdentities(&ctx2, list, &page).error_message(), HasSubstr("page_size"));
}

TEST(ServerIntegration, StreamLimitIsResourceExhausted) {
  std::vector<std::string> args = BaseArgs();
  args.insert(args.end(), {"--max-streams", "1"});
  auto server = ServerProcess::Start(args);
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 8);
  grpc::ClientContext ctx;
  auto first = stub->Animate(&ctx);
  v1::AnimateRequest r;
  *r.mutable_config() = Config(id, v1::JPEG, 64, v1::LATEST);
  ASSERT_TRUE(first->Write(r));
  v1::AnimateResponse echo;
  ASSERT_TRUE(first->Read(&echo));  // the stream is open
  const StreamResult second = RunStream(*stub, Config(id, v1::JPEG, 64, v1::LATEST), {Frame(0, 0)});
  EXPECT_EQ(second.status.error_code(), grpc::RESOURCE_EXHAUSTED);
  EXPECT_THAT(second.status.error_message(), HasSubstr("--max-streams"));
  first->WritesDone();
  while (first->Read(&echo)) {
  }
  EXPECT_TRUE(first->Finish().ok());
}

// A Render of identity `id` as float32 Gaussians (static + dynamic payload).
std::string RenderGaussians(v1::AvatarService::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::RenderRequest request;
  request.set_identity_id(id);
  *request.mutable_frame() = Frame(0, 0.7f, 0.1f);
  request.mutable_output()->set_format(v1::GAUSSIANS_F32);
  v1::RenderResponse response;
  const grpc::Status s = stub.Render(&ctx, request, &response);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return response.gaussian_static().payload() + response.frame().payload();
}

TEST(ServerIntegration, EvictedIdentitiesRegenerateBitIdentically) {
  std::vector<std::string> args = BaseArgs();
  args.insert(args.end(), {"--cache-mb", "1"});  // one 64² identity (~0.6 MB) fits
  auto server = ServerProcess::Start(args);
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string a = Create(*stub, 9);
  const std::string before = RenderGaussians(*stub, a);
  const std::string b = Create(*stub, 10);  // evicts a
  grpc::ClientContext ctx;
  v1::GetIdentityRequest get;
  get.set_id(a);
  v1::Identity identity;
  ASSERT_TRUE(stub->GetIdentity(&ctx, get, &identity).ok());
  EXPECT_FALSE(identity.cached()) << "a should have been evicted";
  EXPECT_EQ(RenderGaussians(*stub, a), before);
  EXPECT_NE(RenderGaussians(*stub, b), before);
}

TEST(ServerIntegration, RestartKeepsIdentityIds) {
  const std::filesystem::path dir = ScratchDir();
  std::vector<std::string> args = BaseArgs();
  args.insert(args.end(), {"--data-dir", dir.string()});
  std::string id;
  {
    auto server = ServerProcess::Start(args);
    ASSERT_NE(server, nullptr);
    id = Create(*server->Stub(), 11, {0.25f});
    EXPECT_EQ(server->SignalAndWait(SIGTERM), 0);
  }
  auto server = ServerProcess::Start(args);
  ASSERT_NE(server, nullptr);
  grpc::ClientContext ctx;
  v1::GetIdentityRequest get;
  get.set_id(id);
  v1::Identity identity;
  ASSERT_TRUE(server->Stub()->GetIdentity(&ctx, get, &identity).ok());
  EXPECT_EQ(identity.spec().seed(), 11u);
  ASSERT_EQ(identity.spec().shape_size(), 1);
  EXPECT_EQ(identity.spec().shape(0), 0.25f);
}

TEST(ServerIntegration, ConcurrentStreamsAllComplete) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 12);
  std::vector<v1::FlameFrame> frames;
  for (int i = 0; i < 12; ++i) frames.push_back(Frame(i, 0.1f * i));
  std::vector<StreamResult> results(3);
  std::vector<std::thread> threads;
  for (int s = 0; s < 3; ++s) {
    threads.emplace_back([&, s] { results[s] = RunStream(*stub, Config(id, v1::JPEG, 96, v1::LOSSLESS), frames); });
  }
  for (auto& t : threads) t.join();
  for (const StreamResult& r : results) {
    EXPECT_TRUE(r.status.ok()) << r.status.error_message();
    ASSERT_EQ(r.frames.size(), frames.size());
  }
  EXPECT_TRUE(results[0].frames.back().payload() == results[2].frames.back().payload())
      << "streams 0 and 2 (same identity, same frames) end in different bytes";
}

TEST(ServerIntegration, ClientCancelMidStreamLeavesTheServerServing) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 13);
  std::vector<v1::FlameFrame> frames;
  for (int i = 0; i < 200; ++i) frames.push_back(Frame(i, 0.5f));
  const StreamResult r = RunStream(*stub, Config(id, v1::JPEG, 128, v1::LOSSLESS), frames, true,
                                   [](grpc::ClientContext& ctx, int n) {
                                     if (n == 3) ctx.TryCancel();
                                   });
  EXPECT_EQ(r.status.error_code(), grpc::CANCELLED);
  const StreamResult after = RunStream(*stub, Config(id, v1::JPEG, 64, v1::LOSSLESS), {Frame(0, 0)});
  EXPECT_TRUE(after.status.ok()) << after.status.error_message();
  EXPECT_EQ(after.frames.size(), 1u);
}

TEST(ServerIntegration, SigtermDrainsOpenStreamsAndExitsZero) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 14);
  grpc::ClientContext ctx;
  auto stream = stub->Animate(&ctx);
  v1::AnimateRequest r;
  *r.mutable_config() = Config(id, v1::JPEG, 64, v1::LOSSLESS);
  ASSERT_TRUE(stream->Write(r));
  *r.mutable_frame() = Frame(0, 0.3f);
  ASSERT_TRUE(stream->Write(r));
  v1::AnimateResponse response;
  int frames = 0;
  bool told = false;
  ASSERT_TRUE(stream->Read(&response));  // config echo
  ASSERT_TRUE(stream->Read(&response));
  frames += response.has_frame();
  std::thread killer([&] { EXPECT_EQ(server->SignalAndWait(SIGTERM), 0); });
  while (stream->Read(&response)) {
    frames += response.has_frame();
    if (response.has_status()) {
      told = true;
      EXPECT_EQ(response.status().code(), grpc::UNAVAILABLE);
      EXPECT_THAT(response.status().message(), HasSubstr("shutting down"));
    }
  }
  EXPECT_TRUE(stream->Finish().ok());
  killer.join();
  EXPECT_TRUE(told);
  EXPECT_EQ(frames, 1);
}

}  // namespace
}  // namespace gaia

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(ServerIntegration, HealthcheckBinaryExitCodes) {
  auto server = ServerProcess::Start(BaseArgs());
  ASSERT_NE(server, nullptr);
  const std::string probe = std::string(GAIA_HEALTHCHECK_BINARY) + " --timeout-ms 3000 --addr " + server->address();
  EXPECT_EQ(RunCommand(probe, "").exit_code, 0);
  EXPECT_EQ(RunCommand(probe, "--service gaia.v1.AvatarService").exit_code, 0);
  EXPECT_EQ(RunCommand(probe, "--service no.such.Service").exit_code, 3) << "NOT_FOUND is an RPC failure";
  EXPECT_EQ(RunCommand(GAIA_HEALTHCHECK_BINARY, "--addr 127.0.0.1:1 --timeout-ms 300").exit_code, 2);
  EXPECT_EQ(RunCommand(GAIA_HEALTHCHECK_BINARY, "--bogus").exit_code, 1);
}

}  // namespace
}  // namespace gaia

namespace gaia {
namespace GAIA_TEST_FILE {

// Runs a Python snippet with /usr/bin/python3 and returns its stdout.
std::string Python(const std::string& code) {
  const std::string path = std::string(GAIA_TEST_TMPDIR) + "/snippet." + std::to_string(getpid()) + ".py";
  std::ofstream(path) << code;
  return RunCommand(GAIA_PYTHON, path, false).output;
}

TEST(ServerIntegration, PrometheusScrapesTheMetricsEndpoint) {
  std::vector<std::string> args = BaseArgs();
  args.insert(args.end(), {"--metrics-port", "0"});
  auto server = ServerProcess::Start(args);
  ASSERT_NE(server, nullptr);
  ASSERT_GT(server->metrics_port(), 0);
  auto stub = server->Stub();
  const std::string id = Create(*stub, 15);
  std::vector<v1::FlameFrame> frames;
  for (int i = 0; i < 5; ++i) frames.push_back(Frame(i, 0.2f * i));
  ASSERT_TRUE(RunStream(*stub, Config(id, v1::JPEG, 64, v1::LOSSLESS), frames).status.ok());

  const std::string metrics_url = "http://127.0.0.1:" + std::to_string(server->metrics_port()) + "/metrics";
  const std::string text = Python("import urllib.request\nprint(urllib.request.urlopen('" + metrics_url +
                                  "').read().decode())\n");
  for (const char* name : {"gaia_frames_rendered_total 5", "gaia_frames_in_total 5", "gaia_streams_total 1",
                           "gaia_streams_active 0", "gaia_identity_cache_misses_total 1",
                           "gaia_frame_stage_seconds_bucket{stage=\"render\"", "gaia_out_bytes_total{output=\"jpeg\"}",
                           "gaia_build_info{"}) {
    EXPECT_THAT(text, HasSubstr(name));
  }
  EXPECT_THAT(text, ::testing::Not(HasSubstr(id))) << "no identity ids in labels";

  // A real Prometheus scrapes it; its query API sees the counter that moved.
  const auto dir = ScratchDir();
  const int prometheus_port = std::stoi(Python(
      "import socket\ns = socket.socket()\ns.bind(('127.0.0.1', 0))\nprint(s.getsockname()[1])\n"));
  std::ofstream(dir / "prometheus.yml") << "global:\n  scrape_interval: 1s\nscrape_configs:\n  - job_name: gaia\n"
                                        << "    static_configs:\n      - targets: ['127.0.0.1:"
                                        << server->metrics_port() << "']\n";
  const pid_t prometheus = fork();
  if (prometheus == 0) {
    const std::string config = "--config.file=" + (dir / "prometheus.yml").string();
    const std::string storage = "--storage.tsdb.path=" + (dir / "data").string();
    const std::string listen = "--web.listen-address=127.0.0.1:" + std::to_string(prometheus_port);
    if (!freopen((dir / "prometheus.log").c_str(), "w", stderr)) _exit(126);
    execl("/usr/bin/prometheus", "prometheus", config.c_str(), storage.c_str(), listen.c_str(), nullptr);
    _exit(127);
  }
  const std::string query = "http://127.0.0.1:" + std::to_string(prometheus_port) +
                            "/api/v1/query?query=gaia_frames_rendered_total";
  const std::string value = Python(
      "import json, time, urllib.request\n"
      "for _ in range(120):\n"
      "    try:\n"
      "        r = json.load(urllib.request.urlopen('" + query + "'))['data']['result']\n"
      "        if r:\n"
      "            print(r[0]['value'][1]); break\n"
      "    except Exception:\n"
      "        pass\n"
      "    time.sleep(0.25)\n");
  kill(prometheus, SIGTERM);
  waitpid(prometheus, nullptr, 0);
  EXPECT_EQ(value, "5\n") << "Prometheus log: " << ReadBytes(dir / "prometheus.log").substr(0, 2000);
}

}  // namespace
}  // namespace gaia
