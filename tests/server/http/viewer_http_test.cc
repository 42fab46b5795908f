// The viewer port of the real gaia-server without a browser: the embedded page, the demo track,
// the .ply download, and the WebSocket protocol (docs/viewer.md) with its errors, its message
// limits and identities from photos.
#include <regex>
#include <string>

#include <filesystem>
#include <fstream>

#include "absl/strings/escaping.h"
#include "core/encode/gaussian_quantized.h"
#include "core/encode/image_encoder.h"
#include "core/io/file_bytes.h"
#include "core/io/ply.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/identity_id.h"
#include "tests/server/http/viewer_client.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace http = boost::beast::http;
using nlohmann::json;

// Small identities keep the tests quick; the pipeline is the same.
const std::vector<std::string> kSmall = {"--uv-resolution", "64", "--threads", "2"};

std::vector<std::string> With(std::vector<std::string> extra) {
  std::vector<std::string> args = kSmall;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// Creates the identity of `seed` over the socket; returns its id.
std::string CreateIdentity(ViewerSocketClient& socket, int seed) {
  socket.Send(json{{"create_identity", {{"seed", std::to_string(seed)}}}});
  return socket.ReadEvent("identity")["id"];
}

json Config(const std::string& id, int size) {
  return {{"config", {{"identity_id", id}, {"output", {{"format", "JPEG"}, {"width", size}}}}}};
}

// A create_identity with `photo`'s bytes as the proto3 JSON of bytes (base64), as the page sends it.
json PhotoRequest(const std::string& photo, int seed) {
  return {{"create_identity", {{"seed", std::to_string(seed)}, {"shape", {0.5, -0.5}}, {"photo", absl::Base64Escape(photo)}}}};
}

TEST(ViewerHttp, ServesTheEmbeddedPageAndItsAssets) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  const HttpReply page = HttpRequest(server->http_port(), http::verb::get, "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("<canvas id=\"view\""), std::string::npos);
  EXPECT_NE(page.body.find("src=\"/viewer.js\""), std::string::npos);
  EXPECT_EQ(page.body.find("http"), std::string::npos) << "the page must not load anything from elsewhere";
  const HttpReply script = HttpRequest(server->http_port(), http::verb::get, "/viewer.js");
  EXPECT_EQ(script.status, 200);
  EXPECT_EQ(script.content_type, "text/javascript; charset=utf-8");
  EXPECT_NE(script.body.find("new WebSocket"), std::string::npos);
  EXPECT_EQ(HttpRequest(server->http_port(), http::verb::get, "/viewer.css").status, 200);
}

TEST(ViewerHttp, RejectsUnknownPathsWrongMethodsAndOversizeBodies) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  const HttpReply missing = HttpRequest(server->http_port(), http::verb::get, "/nope");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.body, "/nope: not found\n");
  EXPECT_EQ(HttpRequest(server->http_port(), http::verb::get, "/api/avatar.ply").body, "/api/avatar.ply: POST only\n");
  const HttpReply big = HttpRequest(server->http_port(), http::verb::post, "/api/avatar.ply", std::string(70000, ' '));
  EXPECT_EQ(big.status, 413);
  EXPECT_EQ(big.body, "body: over 65536 bytes, the limit\n");
}

TEST(ViewerHttp, OnlyTheServersOwnPageMayOpenTheSocket) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  const HttpHeaders upgrade = {{http::field::upgrade, "websocket"},
                               {http::field::connection, "Upgrade"},
                               {http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ=="},
                               {http::field::sec_websocket_version, "13"},
                               {http::field::origin, "http://elsewhere.example"}};
  const HttpReply refused = HttpRequest(server->http_port(), http::verb::get, "/ws", "", upgrade);
  EXPECT_EQ(refused.status, 403);
  EXPECT_EQ(refused.body, "origin: not this server's page\n");
}

TEST(ViewerHttp, DemoTrackIsTheClientsDemoTrack) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  const HttpReply reply = HttpRequest(server->http_port(), http::verb::get, "/api/demo_track");
  ASSERT_EQ(reply.status, 200);
  const json track = json::parse(reply.body);
  EXPECT_EQ(track["fps"], 25);
  ASSERT_EQ(track["frames"].size(), 150u);  // make-demo-track's default 6 s at 25 fps
  EXPECT_EQ(track["frames"][0]["expr"].size(), 100u);
  EXPECT_EQ(track["frames"][149]["sequence"], "149");
}

TEST(ViewerHttp, PlyIsTheCurrentAvatarAsAStandardGaussianPly) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  const int gaussians = socket.ReadEvent("model")["info"]["gaussians"];
  const std::string id = CreateIdentity(socket, 5);
  const json request = {{"identity_id", id}, {"frame", {{"expr", {1.5, 0.5}}, {"jaw_pose", {0.2, 0, 0}}}}};
  const HttpReply ply = HttpRequest(server->http_port(), http::verb::post, "/api/avatar.ply", request.dump());
  ASSERT_EQ(ply.status, 200) << ply.body;
  auto cloud = ParseGaussianPly(ply.body);
  ASSERT_TRUE(cloud.ok()) << cloud.status();
  EXPECT_EQ(static_cast<int>(cloud->size()), gaussians);

  const json unknown = {{"identity_id", std::string(64, 'a')}};
  const HttpReply missing = HttpRequest(server->http_port(), http::verb::post, "/api/avatar.ply", unknown.dump());
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.body, "identity_id: no identity '" + std::string(64, 'a') + "'\n");
  const json bad = {{"identity_id", id}, {"frame", {{"jaw_pose", {1, 2}}}}};
  const HttpReply invalid = HttpRequest(server->http_port(), http::verb::post, "/api/avatar.ply", bad.dump());
  EXPECT_EQ(invalid.status, 400);
  EXPECT_EQ(invalid.body, "frame.jaw_pose: 2 values, expected 0 or 3\n");
  EXPECT_EQ(HttpRequest(server->http_port(), http::verb::post, "/api/avatar.ply", "{").status, 400);
}

TEST(ViewerSocket, CreatesContentAddressedIdentitiesAndStreamsJpegFrames) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  const json model = socket.ReadEvent("model");
  EXPECT_GT(model["info"]["expr_dim"], 0);
  EXPECT_EQ(model["expr_names"][1], "smile");
  const std::string id = CreateIdentity(socket, 3);
  EXPECT_TRUE(std::regex_match(id, std::regex("[0-9a-f]{64}"))) << id;
  EXPECT_EQ(CreateIdentity(socket, 3), id) << "the same spec must give the same id";
  EXPECT_NE(CreateIdentity(socket, 4), id);

  socket.Send(Config(id, 96));
  const json accepted = socket.ReadEvent("config");
  EXPECT_EQ(accepted["output"]["width"], 96);
  EXPECT_EQ(accepted["output"]["height"], 96);
  EXPECT_EQ(accepted["policy"], "LATEST");
  socket.Send(json{{"frame", {{"sequence", 7}, {"expr", {2.0}}, {"camera", {{"orbit", {{"yaw", 0.3}}}}}}}});
  const json frame = socket.ReadEvent("frame");
  const std::string image = socket.ReadImage();
  EXPECT_EQ(frame["sequence"], "7");
  EXPECT_EQ(frame["format"], "JPEG");
  EXPECT_EQ(frame["width"], 96);
  EXPECT_EQ(frame["bytes"], std::to_string(image.size()));
  EXPECT_GT(frame["timings"]["render_ms"].get<double>(), 0);
  EXPECT_GT(frame["server_ms"].get<double>(), 0);
  ASSERT_GE(image.size(), 2u);
  EXPECT_EQ(image.substr(0, 2), "\xFF\xD8") << "a JPEG file";
}

// Client-side rendering: a GAUSSIANS_Q stream sends its static part once (a gaussian_static event
// and a binary message), then frames whose payloads decode against it; the model says how the
// server places an orbit camera.
TEST(ViewerSocket, GaussiansQStreamsSendTheStaticPartThenFramesThatDecode) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  const json model = socket.ReadEvent("model");
  ASSERT_EQ(model["framing"]["target"].size(), 3u);
  EXPECT_GT(model["framing"]["radius"].get<double>(), 0.1);
  EXPECT_NEAR(model["framing"]["normalized_focal"].get<double>(), 4.2647, 1e-9);
  const std::string id = CreateIdentity(socket, 3);
  json config = Config(id, 96);
  config["config"]["output"]["format"] = "GAUSSIANS_Q";
  socket.Send(config);
  EXPECT_EQ(socket.ReadEvent("config")["output"]["format"], "GAUSSIANS_Q");
  const json info = socket.ReadEvent("gaussian_static");
  const std::string static_bytes = socket.ReadImage();
  EXPECT_EQ(info["format"], "GAUSSIANS_Q");
  EXPECT_EQ(info["bytes"], std::to_string(static_bytes.size()));
  absl::StatusOr<GaussianQuantizedStatic> part = DecodeGaussianQuantizedStatic(static_bytes);
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->canonical.size(), model["info"]["gaussians"].get<int>());
  for (int sequence : {5, 6}) {
    socket.Send(json{{"frame", {{"sequence", sequence}, {"jaw_pose", {0.2, 0, 0}}, {"rotation", {0, 0.3, 0}}}}});
    const json frame = socket.ReadEvent("frame");
    const std::string payload = socket.ReadImage();
    EXPECT_EQ(frame["format"], "GAUSSIANS_Q");
    EXPECT_EQ(frame["bytes"], std::to_string(payload.size()));
    GaussianCloud cloud;
    absl::StatusOr<uint64_t> decoded = ApplyGaussianQuantized(payload, *part, cloud);
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    EXPECT_EQ(*decoded, static_cast<uint64_t>(sequence));
  }
  // A new config: the new stream's static part again, before its frames.
  socket.Send(config);
  socket.ReadEvent("config");
  EXPECT_EQ(socket.ReadEvent("gaussian_static")["format"], "GAUSSIANS_Q");
  EXPECT_EQ(socket.ReadImage().substr(0, 8), "GAIAQS01");
}

TEST(ViewerSocket, BadMessagesAreErrorsNamingTheFieldAndTheStreamGoesOn) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  const std::string id = CreateIdentity(socket, 1);
  socket.Send(json{{"frame", {{"sequence", 1}}}});
  EXPECT_EQ(socket.ReadEvent("error")["message"], "frame: no stream (send a config first)");
  socket.Send(Config(id, 64));
  socket.ReadEvent("config");

  socket.Send(std::string("{\"frame\": "));
  EXPECT_EQ(socket.ReadEvent("error")["message"].get<std::string>().rfind("message: not a ViewerRequest: ", 0), 0u);
  socket.Send(json{{"frame", {{"jaws", {1}}}}});
  EXPECT_NE(socket.ReadEvent("error")["message"].get<std::string>().find("jaws"), std::string::npos);
  socket.Send(json{{"frame", {{"eyelids", {0, 0.5, 1}}}}});
  EXPECT_EQ(socket.ReadEvent("error")["message"], "frame.eyelids: 3 values, expected 0 or 2");
  socket.Send(json{{"frame", {{"expr", {0, 1e9}}}}});
  EXPECT_EQ(socket.ReadEvent("error")["message"], "frame.expr[1]: must be finite with |value| ≤ 1000");
  socket.Send(json{{"frame", {{"camera", {{"orbit", {{"radius", 500}}}}}}}});
  EXPECT_EQ(socket.ReadEvent("error")["message"], "frame.camera.orbit.radius: 500, must be in [0.05, 100] (0 = 1)");
  const std::string oversize = json{{"frame", {{"expr", std::vector<float>(20000, 0.5f)}}}}.dump();
  socket.Send(oversize);
  const json error = socket.ReadEvent("error");
  EXPECT_EQ(error["message"], "message: " + std::to_string(oversize.size()) + " bytes, the limit is 65536");
  EXPECT_EQ(error["code"], 3) << "INVALID_ARGUMENT";
  EXPECT_EQ(error["stream_ended"], false);

  socket.Send(json{{"frame", {{"sequence", 42}}}});
  EXPECT_EQ(socket.ReadEvent("frame")["sequence"], "42") << "the stream survives bad messages";
}

TEST(ViewerSocket, CreatesPhotoIdentitiesLikeGrpcWithTheirProvenance) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  const std::string astronaut =
      ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/astronaut.png", "test").value();
  socket.Send(PhotoRequest(astronaut, 3));
  const json identity = socket.ReadEvent("identity");
  const std::string id = identity["id"];
  EXPECT_EQ(identity["spec"]["photo_sha256"], Sha256Hex(astronaut));
  EXPECT_EQ(identity["spec"].value("photo", ""), "") << "the photo is never echoed";
  EXPECT_NE(id, CreateIdentity(socket, 3));

  // The same identity creation as gRPC: the same seed and photo there give the same id (without
  // the page's shape sliders: with a photo the fit gives β).
  grpc::ClientContext context;
  v1::CreateIdentityRequest request;
  request.mutable_spec()->set_seed(3);
  request.mutable_spec()->set_photo(astronaut);
  v1::Identity over_grpc;
  ASSERT_TRUE(server->Stub()->CreateIdentity(&context, request, &over_grpc).ok());
  EXPECT_EQ(over_grpc.id(), id);

  // Its frames on the socket carry the photo provenance.
  socket.Send(Config(id, 64));
  socket.ReadEvent("config");
  socket.Send(json{{"frame", {{"sequence", 1}}}});
  socket.ReadEvent("frame");
  EXPECT_THAT(socket.ReadImage(), ::testing::HasSubstr("gaia:DerivedFromPhoto=\"true\""));

  // No face: the service's error, naming spec.photo; the socket goes on.
  const std::vector<float> grey(256 * 256 * 3, 0.5f);
  std::string png;
  ASSERT_TRUE(ImageEncoder().Encode(grey.data(), 256, 256, {.format = ImageFormat::kPng}, png).ok());
  socket.Send(PhotoRequest(png, 3));
  const json error = socket.ReadEvent("error");
  EXPECT_EQ(error["message"], "spec.photo: no face found");
  EXPECT_EQ(error["code"], 3) << "INVALID_ARGUMENT";
  EXPECT_EQ(error["stream_ended"], false);
  socket.Send(json{{"frame", {{"sequence", 2}}}});
  EXPECT_EQ(socket.ReadEvent("frame")["sequence"], "2");
}

TEST(ViewerSocket, MessageLimitsAreErrorsNamingTheLimitAndTheSocketStaysOpen) {
  auto server = ServerProcess::StartWithViewer(kSmall);
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  // A photo over 10 MiB fits the socket's limit (its base64 plus JSON); the service refuses it.
  socket.Send(PhotoRequest(std::string(10 * 1024 * 1024 + 1, 'x'), 1));
  EXPECT_EQ(socket.ReadEvent("error")["message"], "spec.photo: 10485761 bytes, at most 10485760 (10 MiB)");
  // Over the socket's limit: read to its end, dropped, answered.
  const std::string huge = PhotoRequest(std::string(11 * 1024 * 1024, 'x'), 1).dump();
  socket.Send(huge);
  const json error = socket.ReadEvent("error");
  EXPECT_EQ(error["message"], "message: " + std::to_string(huge.size()) +
                                  " bytes, the limit is 14046552 (a create_identity with a 10485760-byte photo)");
  EXPECT_EQ(error["code"], 3) << "INVALID_ARGUMENT";
  // Only a photo may be over 64 KiB: a create_identity without one is not.
  const std::string shapes = json{{"create_identity", {{"shape", std::vector<float>(20000, 0.5f)}}}}.dump();
  socket.Send(shapes);
  EXPECT_EQ(socket.ReadEvent("error")["message"], "message: " + std::to_string(shapes.size()) + " bytes, the limit is 65536");
  // Binary messages are refused at any size.
  socket.SendBinary(std::string(100000, '\0'));
  EXPECT_EQ(socket.ReadEvent("error")["message"],
            "message: binary messages are not accepted (send ViewerRequest JSON as text)");
  EXPECT_TRUE(std::regex_match(CreateIdentity(socket, 5), std::regex("[0-9a-f]{64}"))) << "the socket goes on";
}

TEST(ViewerSocket, ServiceErrorsReachThePage) {
  auto server = ServerProcess::StartWithViewer(With({"--max-resolution", "256"}));
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  socket.Send(Config(std::string(64, 'b'), 64));
  EXPECT_EQ(socket.ReadEvent("error")["message"], "config.identity_id: no identity '" + std::string(64, 'b') + "'");
  const std::string id = CreateIdentity(socket, 2);
  socket.Send(Config(id, 4096));
  EXPECT_EQ(socket.ReadEvent("error")["message"], "config.output.width: 4096, must be in [16, 256] (--max-resolution)");
  socket.Send(json{{"create_identity", {{"shape", std::vector<float>(1000, 0.1f)}}}});
  EXPECT_NE(socket.ReadEvent("error")["message"].get<std::string>().find("spec.shape: 1000 values"), std::string::npos);
}

TEST(ViewerSocket, PagesCountAgainstMaxStreams) {
  auto server = ServerProcess::StartWithViewer(With({"--max-streams", "1"}));
  ASSERT_TRUE(server);
  ViewerSocketClient socket(server->http_port());
  const std::string id = CreateIdentity(socket, 2);
  socket.Send(Config(id, 64));
  socket.ReadEvent("config");
  ViewerSocketClient second(server->http_port());
  second.Send(Config(id, 64));
  const json refused = second.ReadEvent("error");
  EXPECT_EQ(refused["code"], 8) << "RESOURCE_EXHAUSTED";
  EXPECT_EQ(refused["message"], "streams: 1 open, the limit is 1 (--max-streams)");
  EXPECT_EQ(refused["stream_ended"], true);
}

// --web-modules: the page's npm JavaScript is served from it at /modules/; other names are 404
// naming the install script; a given folder without fzstd.js stops the server naming the flag.
TEST(ViewerHttp, ServesTheWebModulesFolder) {
  const std::filesystem::path dir = ScratchDir() / "web-modules";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "fzstd.js") << "/* fzstd stand-in */ self.fzstd = {};\n";
  auto server = ServerProcess::StartWithViewer(With({"--web-modules", dir.string()}));
  ASSERT_TRUE(server);
  const HttpReply js = HttpRequest(server->http_port(), http::verb::get, "/modules/fzstd.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(js.body, "/* fzstd stand-in */ self.fzstd = {};\n");
  const HttpReply other = HttpRequest(server->http_port(), http::verb::get, "/modules/other.js");
  EXPECT_EQ(other.status, 404);
  EXPECT_NE(other.body.find("deploy/fetch-web-modules.sh"), std::string::npos) << other.body;
  EXPECT_EQ(HttpRequest(server->http_port(), http::verb::post, "/modules/fzstd.js").status, 405);
  for (const std::string script : {"/gaussians_q.js", "/splat_view.js"}) {
    EXPECT_EQ(HttpRequest(server->http_port(), http::verb::get, script).status, 200) << script;
  }

  const std::filesystem::path empty = ScratchDir() / "no-modules";
  std::filesystem::create_directories(empty);
  const CommandResult r = RunCommand(GAIA_SERVER_BINARY, "--port 0 --http-port 0 --web-modules " + empty.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--web-modules: " + (empty / "fzstd.js").string() + " is missing or empty"), std::string::npos)
      << r.output;
}

TEST(ViewerFlags, HttpPortIsRefusedWithAuthTokens) {
  const CommandResult r = RunCommand(GAIA_SERVER_BINARY, "--port 0 --http-port 0 --auth-tokens /dev/null");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--http-port: the viewer has no authentication"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gaia
