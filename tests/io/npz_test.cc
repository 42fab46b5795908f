// File: npz_test.cc
//
// Tests of the .npz container (core/io/npz.h): WriteNpz/ReadNpz round trips (STORED and DEFLATE),
// files written by real numpy (np.savez / np.savez_compressed, whose members carry ZIP64 extra
// fields; also a streamed savez that uses data descriptors, and local headers with 0xFFFFFFFF
// sizes), the typed reads' shape/dtype checks
// and error messages, and archive-level rejections.
//
//   ./build/release/tests/gaia_tests --gtest_filter='Npz*'

#include "core/io/npz.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;


std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void ExpectError(const absl::Status& status, absl::StatusCode code, const std::string& substring) {
  ASSERT_FALSE(status.ok()) << "expected an error containing: " << substring;
  EXPECT_EQ(status.code(), code) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr(substring));
}

Npz SampleNpz() {
  Npz npz;
  const std::vector<float> f32 = {0.5f, -1.25f, 3.0f, 1e-20f, 7.0f, -0.0f};
  const std::vector<double> f64 = {1.0 / 3.0, -2.5e-300, 1e300};
  const std::vector<int32_t> i32 = {-7, 0, 2147483647, 5};
  const std::vector<int64_t> i64 = {-(int64_t{1} << 62), 42};
  const int64_t scalar = 300;
  npz.Set("f32", MakeNpy({2, 3}, f32.data()));
  npz.Set("f64", MakeNpy({3}, f64.data()));
  npz.Set("i32", MakeNpy({2, 2}, i32.data()));
  npz.Set("i64", MakeNpy({1, 2, 1}, i64.data()));
  npz.Set("n_shape", MakeNpy({}, &scalar));
  NpyArray flags;
  flags.dtype = NpyDType::kBool;
  flags.item_size = 1;
  flags.shape = {3};
  flags.data = {1, 0, 1};
  npz.Set("flags", flags);
  npz.Set("empty", MakeNpy({0, 3}, f32.data()));
  return npz;
}

void ExpectSameNpz(const Npz& a, const Npz& b) {
  ASSERT_EQ(a.Keys(), b.Keys());
  for (const std::string& key : a.Keys()) {
    SCOPED_TRACE(key);
    const NpyArray* x = *a.Get(key);
    const NpyArray* y = *b.Get(key);
    EXPECT_EQ(x->dtype, y->dtype);
    EXPECT_EQ(x->item_size, y->item_size);
    EXPECT_EQ(x->shape, y->shape);
    EXPECT_EQ(x->data, y->data);
  }
}

TEST(NpzTest, RoundTripStoredAndCompressed) {
  const std::filesystem::path dir = ScratchDir();
  const Npz npz = SampleNpz();
  for (bool compress : {false, true}) {
    const std::string path = (dir / (compress ? "deflate.npz" : "stored.npz")).string();
    ASSERT_TRUE(WriteNpz(path, npz, compress).ok());
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    absl::StatusOr<Npz> back = ReadNpz(path);
    ASSERT_TRUE(back.ok()) << back.status();
    ExpectSameNpz(npz, *back);
    // Writing is deterministic.
    absl::StatusOr<std::string> again = SerializeNpz(npz, compress);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, ReadFile(path));
  }
  // Overwriting an existing file works and leaves no temporary behind.
  const std::string path = (dir / "stored.npz").string();
  Npz small;
  const float one = 1.0f;
  small.Set("x", MakeNpy({1}, &one));
  ASSERT_TRUE(WriteNpz(path, small).ok());
  absl::StatusOr<Npz> back = ReadNpz(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->Keys(), std::vector<std::string>{"x"});
}

TEST(NpzTest, EmptyArchiveRoundTrip) {
  absl::StatusOr<std::string> bytes = SerializeNpz(Npz());
  ASSERT_TRUE(bytes.ok());
  absl::StatusOr<Npz> back = ParseNpz(*bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->size(), 0u);
}

TEST(NpzTest, KeysSortedHasGetSet) {
  Npz npz = SampleNpz();
  EXPECT_EQ(npz.Keys(), (std::vector<std::string>{"empty", "f32", "f64", "flags", "i32", "i64",
                                                  "n_shape"}));
  EXPECT_TRUE(npz.Has("f32"));
  EXPECT_FALSE(npz.Has("f3"));
  const double d = 2.0;
  npz.Set("f32", MakeNpy({}, &d));
  EXPECT_EQ((*npz.Get("f32"))->dtype, NpyDType::kFloat64);
  ExpectError(npz.Get("posedirs").status(), absl::StatusCode::kNotFound,
              "npz: missing key 'posedirs'");
}

// np.savez / np.savez_compressed output, read back with exact values.
TEST(NpzTest, ReadsFilesWrittenByNumpy) {
  const std::string python = GAIA_PYTHON;
  ASSERT_EQ(std::system((python + " -c 'import numpy' >/dev/null 2>&1").c_str()), 0)
      << python << " cannot import numpy (deploy/install-deps.sh installs python3-numpy)";
  const std::filesystem::path dir = ScratchDir();
  WriteFile(dir / "make.py", R"PY(
import sys
import numpy as np
out = sys.argv[1]
arrays = dict(
    f32=np.arange(12, dtype=np.float32).reshape(3, 4) * np.float32(0.25) - np.float32(1.5),
    f64=np.array([1.0 / 3.0, -2.5e-300, 1e300, 0.1], dtype=np.float64),
    i64=np.array([[-(2**62), 0, 2**62 + 1], [-1, 7, 123456789012]], dtype=np.int64),
    text=np.array(['ab', 'h\u00e9llo', ''], dtype='<U5'),
    u32=np.array([4294967295, 0, 1, 1, 1], dtype=np.uint32),
    scalar=np.float64(2.5),
)
np.savez(out + '/plain.npz', **arrays)
np.savez_compressed(out + '/compressed.npz', **arrays)

class Unseekable:  # no tell()/seek(): zipfile streams members with data descriptors
    def __init__(self, f): self.f = f
    def read(self, n=-1): raise OSError('write-only')  # numpy wants a file-like object
    def write(self, b): return self.f.write(b)
    def flush(self): self.f.flush()
with open(out + '/streamed.npz', 'wb') as f:
    np.savez_compressed(Unseekable(f), **arrays)
)PY");
  const std::string command =
      python + " '" + (dir / "make.py").string() + "' '" + dir.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  // The same archive with every local header's 32-bit sizes set to 0xFFFFFFFF, deferring to the
  // ZIP64 extra field (what zipfile writes for members over 4 GiB).
  {
    std::string bytes = ReadFile(dir / "compressed.npz");
    int patched = 0;
    for (size_t i = 0; i + 30 <= bytes.size(); ++i) {
      if (bytes.compare(i, 4, "PK\x03\x04") != 0) continue;
      std::memset(&bytes[i + 18], 0xFF, 8);
      ++patched;
    }
    EXPECT_EQ(patched, 6);
    WriteFile(dir / "ffffffff.npz", bytes);
  }

  for (const char* name : {"plain.npz", "compressed.npz", "streamed.npz", "ffffffff.npz"}) {
    SCOPED_TRACE(name);
    const std::string bytes = ReadFile(dir / name);
    // numpy opens members with force_zip64=True: the first local header carries a ZIP64 extra
    // field (header id 0x0001) after the file name.
    ASSERT_GT(bytes.size(), 34u);
    uint16_t name_len;
    std::memcpy(&name_len, bytes.data() + 26, 2);
    ASSERT_GT(bytes.size(), 34u + name_len);
    EXPECT_EQ(bytes.substr(30 + name_len, 2), std::string("\x01\x00", 2));

    absl::StatusOr<Npz> npz = ReadNpz((dir / name).string());
    ASSERT_TRUE(npz.ok()) << npz.status();
    EXPECT_EQ(npz->Keys(),
              (std::vector<std::string>{"f32", "f64", "i64", "scalar", "text", "u32"}));

    std::vector<int64_t> shape;
    absl::StatusOr<std::vector<float>> f32 = npz->ReadFloats("f32", {3, 4}, &shape);
    ASSERT_TRUE(f32.ok()) << f32.status();
    EXPECT_EQ(shape, (std::vector<int64_t>{3, 4}));
    for (int i = 0; i < 12; ++i) EXPECT_EQ((*f32)[i], static_cast<float>(i) * 0.25f - 1.5f);

    absl::StatusOr<std::vector<double>> f64 = npz->ReadDoubles("f64", {-1});
    ASSERT_TRUE(f64.ok()) << f64.status();
    EXPECT_EQ(*f64, (std::vector<double>{1.0 / 3.0, -2.5e-300, 1e300, 0.1}));

    absl::StatusOr<std::vector<int64_t>> i64 = npz->ReadInts("i64", {2, 3});
    ASSERT_TRUE(i64.ok()) << i64.status();
    EXPECT_EQ(*i64, (std::vector<int64_t>{-(int64_t{1} << 62), 0, (int64_t{1} << 62) + 1, -1, 7,
                                          123456789012}));

    absl::StatusOr<std::vector<int64_t>> u32 = npz->ReadInts("u32", {5});
    ASSERT_TRUE(u32.ok()) << u32.status();
    EXPECT_EQ(*u32, (std::vector<int64_t>{4294967295, 0, 1, 1, 1}));

    absl::StatusOr<double> scalar = npz->ReadScalar("scalar");
    ASSERT_TRUE(scalar.ok()) << scalar.status();
    EXPECT_EQ(*scalar, 2.5);
    EXPECT_TRUE((*npz->Get("scalar"))->shape.empty());

    const NpyArray* text = *npz->Get("text");
    EXPECT_EQ(text->dtype, NpyDType::kUnicode);
    EXPECT_EQ(text->item_size, 20);
    EXPECT_EQ(text->shape, std::vector<int64_t>{3});
    std::vector<uint32_t> code_points(15);
    ASSERT_EQ(text->data.size(), 60u);
    std::memcpy(code_points.data(), text->data.data(), 60);
    EXPECT_EQ(code_points, (std::vector<uint32_t>{'a', 'b', 0, 0, 0, 'h', 0xE9, 'l', 'l', 'o', 0,
                                                  0, 0, 0, 0}));
  }
}

TEST(NpzTest, MissingKeyAndFile) {
  const Npz npz = SampleNpz();
  ExpectError(npz.ReadFloats("posedirs", {4, 3, 36}).status(), absl::StatusCode::kNotFound,
              "npz: missing key 'posedirs'");
  ExpectError(npz.ReadInts("f", {-1, 3}).status(), absl::StatusCode::kNotFound,
              "npz: missing key 'f'");
  ExpectError(npz.ReadScalar("n_expr").status(), absl::StatusCode::kNotFound,
              "npz: missing key 'n_expr'");
  const std::string missing = (ScratchDir() / "nope.npz").string();
  ExpectError(ReadNpz(missing).status(), absl::StatusCode::kNotFound, "nope.npz");
  ExpectError(ReadNpz(ScratchDir().string()).status(), absl::StatusCode::kInvalidArgument,
              "is not a regular file");
  ExpectError(WriteNpz((ScratchDir() / "no_dir" / "x.npz").string(), npz),
              absl::StatusCode::kNotFound, "no_dir");
}

TEST(NpzTest, WrongShapeMessages) {
  Npz npz;
  std::vector<double> posedirs(4 * 3 * 35, 0.0);
  npz.Set("posedirs", MakeNpy({4, 3, 35}, posedirs.data()));
  ExpectError(npz.ReadFloats("posedirs", {4, 3, 36}).status(), absl::StatusCode::kInvalidArgument,
              "posedirs: expected shape (4, 3, 36) float32/float64, got (4, 3, 35) float64");
  ExpectError(npz.ReadDoubles("posedirs", {4, 3}).status(), absl::StatusCode::kInvalidArgument,
              "posedirs: expected shape (4, 3) float32/float64, got (4, 3, 35) float64");
  // Wildcards match any extent but not a different rank.
  EXPECT_TRUE(npz.ReadFloats("posedirs", {-1, 3, -1}).ok());
  ExpectError(npz.ReadFloats("posedirs", {-1, -1}).status(), absl::StatusCode::kInvalidArgument,
              "posedirs: expected shape (*, *) float32/float64, got (4, 3, 35) float64");
}

TEST(NpzTest, WrongDTypeMessages) {
  const Npz npz = SampleNpz();
  ExpectError(npz.ReadFloats("i32", {2, 2}).status(), absl::StatusCode::kInvalidArgument,
              "i32: expected shape (2, 2) float32/float64, got (2, 2) int32");
  ExpectError(npz.ReadDoubles("flags", {3}).status(), absl::StatusCode::kInvalidArgument,
              "flags: expected shape (3,) float32/float64, got (3,) bool");
  ExpectError(npz.ReadInts("f32", {2, 3}).status(), absl::StatusCode::kInvalidArgument,
              "f32: expected shape (2, 3) integer, got (2, 3) float32");
  ExpectError(npz.ReadInts("flags", {3}).status(), absl::StatusCode::kInvalidArgument,
              "flags: expected shape (3,) integer, got (3,) bool");
  // Every integer dtype converts.
  absl::StatusOr<std::vector<int64_t>> i32 = npz.ReadInts("i32", {2, 2});
  ASSERT_TRUE(i32.ok());
  EXPECT_EQ(*i32, (std::vector<int64_t>{-7, 0, 2147483647, 5}));
  // float32 -> double and float64 -> float.
  absl::StatusOr<std::vector<double>> f32 = npz.ReadDoubles("f32", {2, 3});
  ASSERT_TRUE(f32.ok());
  EXPECT_EQ((*f32)[1], -1.25);
  ExpectError(npz.ReadFloats("f64", {3}).status(), absl::StatusCode::kInvalidArgument,
              "f64: value 1e+300 at flat index 2 does not fit float32");
}

TEST(NpzTest, IntegerRangesAndNonFinite) {
  Npz npz;
  const uint64_t big[2] = {1, uint64_t{1} << 63};
  NpyArray u64;
  u64.dtype = NpyDType::kUInt64;
  u64.item_size = 8;
  u64.shape = {2};
  u64.data.resize(16);
  std::memcpy(u64.data.data(), big, 16);
  npz.Set("u64", u64);
  ExpectError(npz.ReadInts("u64", {2}).status(), absl::StatusCode::kInvalidArgument,
              "u64: value 9223372036854775808 at flat index 1 does not fit int64");
  const float bad[3] = {1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN()};
  npz.Set("v", MakeNpy({3}, bad));
  ExpectError(npz.ReadFloats("v", {3}).status(), absl::StatusCode::kInvalidArgument,
              "v: non-finite value nan at flat index 2");
  const double inf[2] = {std::numeric_limits<double>::infinity(), 0};
  npz.Set("w", MakeNpy({2}, inf));
  ExpectError(npz.ReadDoubles("w", {2}).status(), absl::StatusCode::kInvalidArgument,
              "w: non-finite value inf at flat index 0");
  // Inconsistent arrays from Set() are reported, not read out of bounds.
  NpyArray broken = MakeNpy({3}, bad);
  broken.shape = {4};
  npz.Set("broken", broken);
  ExpectError(npz.ReadFloats("broken", {4}).status(), absl::StatusCode::kInvalidArgument,
              "broken: inconsistent array");
  ExpectError(SerializeNpz(npz).status(), absl::StatusCode::kInvalidArgument,
              "broken: inconsistent array");
}

TEST(NpzTest, ReadScalar) {
  Npz npz = SampleNpz();
  EXPECT_EQ(*npz.ReadScalar("n_shape"), 300.0);
  const float one[1] = {4.5f};
  npz.Set("one", MakeNpy({1, 1}, one));
  EXPECT_EQ(*npz.ReadScalar("one"), 4.5);
  ExpectError(npz.ReadScalar("f32").status(), absl::StatusCode::kInvalidArgument,
              "f32: expected a numeric scalar (shape () or one element), got (2, 3) float32");
  NpyArray text;
  text.dtype = NpyDType::kUnicode;
  text.item_size = 4;
  text.shape = {};
  text.data = {'a', 0, 0, 0};
  npz.Set("text", text);
  ExpectError(npz.ReadScalar("text").status(), absl::StatusCode::kInvalidArgument,
              "text: expected a numeric scalar");
}

TEST(NpzTest, RejectsMalformedArchives) {
  ExpectError(ParseNpz("").status(), absl::StatusCode::kInvalidArgument, "empty input");
  ExpectError(ParseNpz("this is not a zip file at all, just text").status(),
              absl::StatusCode::kInvalidArgument, "not a valid ZIP archive");
  absl::StatusOr<std::string> bytes = SerializeNpz(SampleNpz(), true);
  ASSERT_TRUE(bytes.ok());
  ExpectError(ParseNpz(bytes->substr(0, bytes->size() / 2)).status(),
              absl::StatusCode::kInvalidArgument, "npz: ");
  ExpectError(ParseNpz(bytes->substr(0, bytes->size() - 1)).status(),
              absl::StatusCode::kInvalidArgument, "npz: ");
  const std::string path = (ScratchDir() / "truncated.npz").string();
  WriteFile(path, bytes->substr(0, 100));
  ExpectError(ReadNpz(path).status(), absl::StatusCode::kInvalidArgument, "truncated.npz: npz: ");
}

TEST(NpzTest, RejectsBadMembers) {
  const float x[2] = {1, 2};
  const std::string npy = SerializeNpy(MakeNpy({2}, x));
  // Not a .npy member.
  absl::StatusOr<std::string> zip = SerializeZip({{"a.npy", npy}, {"notes.txt", "hello"}});
  ASSERT_TRUE(zip.ok());
  ExpectError(ParseNpz(*zip).status(), absl::StatusCode::kInvalidArgument,
              "npz: member 'notes.txt' is not a '<key>.npy' file");
  // A malformed .npy member names the member.
  std::string fortran = npy;
  const size_t at = fortran.find("False");
  ASSERT_NE(at, std::string::npos);
  fortran.replace(at, 5, "True ");
  zip = SerializeZip({{"weights.npy", fortran}}, true);
  ASSERT_TRUE(zip.ok());
  ExpectError(ParseNpz(*zip).status(), absl::StatusCode::kInvalidArgument,
              "npz: member 'weights.npy': npy: fortran order is not supported");
  // Corrupted member data fails the CRC check.
  zip = SerializeZip({{"a.npy", npy}});
  ASSERT_TRUE(zip.ok());
  std::string corrupt = *zip;
  const size_t data_at = corrupt.find(npy);
  ASSERT_NE(data_at, std::string::npos);
  corrupt[data_at + npy.size() - 1] ^= 0x01;
  ExpectError(ParseNpz(corrupt).status(), absl::StatusCode::kInvalidArgument, "member 'a.npy'");
}

// Rewrites the uncompressed-size field of every local (offset 22) and central (offset 24) header.
std::string PatchUncompressedSize(std::string bytes, uint32_t size) {
  for (size_t i = 0; i + 46 <= bytes.size(); ++i) {
    if (bytes.compare(i, 4, "PK\x03\x04") == 0) std::memcpy(&bytes[i + 22], &size, 4);
    if (bytes.compare(i, 4, "PK\x01\x02") == 0) std::memcpy(&bytes[i + 24], &size, 4);
  }
  return bytes;
}

TEST(NpzTest, RejectsAbsurdDeclaredSizes) {
  const std::vector<float> x(64, 0.0f);
  const std::string npy = SerializeNpy(MakeNpy({64}, x.data()));
  for (bool compress : {false, true}) {
    SCOPED_TRACE(compress);
    absl::StatusOr<std::string> zip = SerializeZip({{"a.npy", npy}}, compress);
    ASSERT_TRUE(zip.ok());
    ASSERT_TRUE(ParseNpz(*zip).ok());
    const absl::Status status = ParseNpz(PatchUncompressedSize(*zip, 0xFFFFFFF0u)).status();
    ExpectError(status, absl::StatusCode::kInvalidArgument, "npz: ");
    EXPECT_THAT(std::string(status.message()), HasSubstr("declares")) << status;
  }
}

}  // namespace
}  // namespace gaia
