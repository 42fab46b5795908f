// Identities from photos through the real gaia-server on loopback (issue 17's API): CreateIdentity
// with the astronaut's JPEG/PNG bytes in spec.photo gives a content-addressed id (over the photo's
// bytes; the photo is never echoed, only its SHA-256), the photo is stored beside the spec under
// --data-dir and nowhere else, a stream animates the identity and its frames say in their
// provenance that they derive from a photo, a restart regenerates it from the stored photo, and
// DeleteIdentity removes the photo. Bad photos (no face, a face under 64 px, corrupt bytes, over
// 10 MiB) are INVALID_ARGUMENT naming spec.photo, with nothing stored; a wrong --face-models stops
// the server with an error naming the flag.
#include <algorithm>
#include <filesystem>
#include <string>
#include <thread>

#include "core/io/file_bytes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/identity_id.h"
#include "tests/server/server_process.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Skimage(const std::string& name) {
  return ReadFileBytes("/usr/lib/python3/dist-packages/skimage/data/" + name, "test").value();
}

grpc::Status CreateFromPhoto(v1::AvatarService::Stub& stub, const std::string& photo, v1::Identity* out) {
  grpc::ClientContext ctx;
  v1::CreateIdentityRequest request;
  request.mutable_spec()->set_seed(3);
  request.mutable_spec()->set_photo(photo);
  return stub.CreateIdentity(&ctx, request, out);
}

// Config, `frames` smile frames and the end marker; the JPEG frames received.
std::vector<std::string> StreamJpegs(v1::AvatarService::Stub& stub, const std::string& id, int frames) {
  grpc::ClientContext ctx;
  auto stream = stub.Animate(&ctx);
  v1::AnimateRequest r;
  r.mutable_config()->set_identity_id(id);
  r.mutable_config()->mutable_output()->set_format(v1::JPEG);
  r.mutable_config()->mutable_output()->set_width(128);
  r.mutable_config()->set_policy(v1::LOSSLESS);
  EXPECT_TRUE(stream->Write(r));
  for (int f = 0; f < frames; ++f) {
    v1::AnimateRequest fr;
    fr.mutable_frame()->set_sequence(f);
    fr.mutable_frame()->add_expr(0);
    fr.mutable_frame()->add_expr(0.5f * f);
    EXPECT_TRUE(stream->Write(fr));
  }
  v1::AnimateRequest end;
  end.mutable_end();
  stream->Write(end);
  stream->WritesDone();
  std::vector<std::string> jpegs;
  std::string pending;
  v1::AnimateResponse response;
  while (stream->Read(&response)) {
    if (!response.has_frame()) continue;
    pending += response.frame().payload();
    if (response.frame().chunk_index() + 1 == response.frame().chunk_count()) {
      jpegs.push_back(pending);
      pending.clear();
    }
  }
  EXPECT_TRUE(stream->Finish().ok());
  return jpegs;
}

std::vector<std::string> FilesIn(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> Args(const fs::path& data) {
  return {"--uv-resolution", "64", "--threads", "2", "--data-dir", data.string()};
}

TEST(PhotoIntegration, CreateStreamRestartAndDeleteAPhotoIdentity) {
  const fs::path data = ScratchDir() / "data";
  const std::string astronaut = Skimage("astronaut.png");
  std::string id;
  {
    auto server = ServerProcess::Start(Args(data));
    ASSERT_NE(server, nullptr);
    auto stub = server->Stub();
    v1::Identity identity;
    const grpc::Status status = CreateFromPhoto(*stub, astronaut, &identity);
    ASSERT_TRUE(status.ok()) << status.error_message();
    id = identity.id();
    EXPECT_EQ(identity.spec().photo_sha256(), Sha256Hex(astronaut));
    EXPECT_TRUE(identity.spec().photo().empty());  // never echoed
    // The same photo is the same identity; another seed or photo another.
    v1::Identity again;
    ASSERT_TRUE(CreateFromPhoto(*stub, astronaut, &again).ok());
    EXPECT_EQ(again.id(), id);
    // Stored once, beside its spec.
    EXPECT_EQ(FilesIn(data / "identities"), (std::vector<std::string>{id + ".json", id + ".photo"}));
    EXPECT_EQ(ReadFileBytes((data / "identities" / (id + ".photo")).string(), "test").value(), astronaut);
    const std::vector<std::string> jpegs = StreamJpegs(*stub, id, 3);
    ASSERT_EQ(jpegs.size(), 3u);
    for (const std::string& jpeg : jpegs) EXPECT_THAT(jpeg, HasSubstr("gaia:DerivedFromPhoto=\"true\""));
    EXPECT_NE(jpegs[0], jpegs[2]);  // the smile moves
    // A plain identity says nothing of photos.
    grpc::ClientContext ctx;
    v1::CreateIdentityRequest plain;
    plain.mutable_spec()->set_seed(3);
    v1::Identity plain_identity;
    ASSERT_TRUE(stub->CreateIdentity(&ctx, plain, &plain_identity).ok());
    EXPECT_NE(plain_identity.id(), id);
    EXPECT_THAT(StreamJpegs(*stub, plain_identity.id(), 1).at(0), ::testing::Not(HasSubstr("DerivedFromPhoto")));
  }
  {
    // After a restart the photo identity regenerates from the stored photo, then is deleted.
    auto server = ServerProcess::Start(Args(data));
    ASSERT_NE(server, nullptr);
    auto stub = server->Stub();
    EXPECT_EQ(StreamJpegs(*stub, id, 1).size(), 1u);
    grpc::ClientContext ctx;
    v1::DeleteIdentityRequest request;
    request.set_id(id);
    v1::DeleteIdentityResponse response;
    ASSERT_TRUE(stub->DeleteIdentity(&ctx, request, &response).ok());
    const std::vector<std::string> left = FilesIn(data / "identities");
    for (const std::string& name : left) EXPECT_THAT(name, ::testing::Not(HasSubstr(id)));
  }
}

TEST(PhotoIntegration, BadPhotosAreInvalidArgumentAndLeaveNothing) {
  const fs::path data = ScratchDir() / "data";
  auto server = ServerProcess::Start(Args(data));
  ASSERT_NE(server, nullptr);
  auto stub = server->Stub();
  const std::string camera = Skimage("camera.png");
  struct Case {
    std::string photo, message;
  };
  const Case cases[] = {
      {camera, "spec.photo: the face is 53 px, at least 64 px are needed"},
      {camera.substr(0, 400), "spec.photo: image: "},
      {"GIF89a not a photo", "spec.photo: image: "},
      {std::string(10 * 1024 * 1024 + 1, 'x'), "spec.photo: 10485761 bytes, at most 10485760 (10 MiB)"},
  };
  for (const Case& c : cases) {
    v1::Identity identity;
    const grpc::Status status = CreateFromPhoto(*stub, c.photo, &identity);
    EXPECT_EQ(status.error_code(), grpc::INVALID_ARGUMENT) << c.message;
    EXPECT_THAT(status.error_message(), HasSubstr(c.message));
  }
  EXPECT_TRUE(FilesIn(data / "identities").empty());
}

TEST(PhotoIntegration, AWrongFaceModelsFolderStopsTheServerNamingTheFlag) {
  const CommandResult r = RunCommand(GAIA_SERVER_BINARY, "--host 127.0.0.1 --port 0 --face-models /nonexistent/models");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--face-models"));
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/models"));
}

}  // namespace
}  // namespace gaia
