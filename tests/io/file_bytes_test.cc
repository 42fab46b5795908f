// The file-I/O seam (core/io/file_bytes.h): whole-file reads and crash-safe writes with one
// error convention — the code from errno or the file's kind, the format and the path named.
#include "core/io/file_bytes.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

using ::testing::HasSubstr;

std::string Binary() {
  std::string bytes;
  for (int i = 0; i < 70000; ++i) bytes.push_back(static_cast<char>((i * 7919) & 0xFF));  // NULs included
  return bytes;
}

TEST(FileBytes, WriteThenReadGivesTheSameBytesAndLeavesNoTemporary) {
  const std::filesystem::path dir = ScratchDir();
  const std::string path = (dir / "x.bin").string();
  ASSERT_TRUE(WriteFileAtomically(path, Binary(), "test").ok());
  const absl::StatusOr<std::string> back = ReadFileBytes(path, "test");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, Binary());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  // A second write replaces the file whole; an empty file reads as empty.
  ASSERT_TRUE(WriteFileAtomically(path, "", "test").ok());
  const absl::StatusOr<std::string> empty = ReadFileBytes(path, "test");
  ASSERT_TRUE(empty.ok()) << empty.status();
  EXPECT_EQ(*empty, "");
  EXPECT_EQ(std::filesystem::file_size(path), 0u);
}

TEST(FileBytes, ReadErrorsNameTheFormatAndThePath) {
  const std::filesystem::path dir = ScratchDir();
  const absl::StatusOr<std::string> missing = ReadFileBytes((dir / "nope.ply").string(), "ply");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("ply: cannot open '"));
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("nope.ply"));

  const absl::StatusOr<std::string> directory = ReadFileBytes(dir.string(), "npz");
  EXPECT_EQ(directory.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(directory.status().message()), HasSubstr("npz: '" + dir.string() + "' is not a regular file"));
}

TEST(FileBytes, AWriteIntoAMissingDirectoryIsNotFound) {
  const std::string path = (ScratchDir() / "no_dir" / "x.ply").string();
  const absl::Status s = WriteFileAtomically(path, "bytes", "ply");
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(s.message()), HasSubstr("ply: cannot create '"));
  EXPECT_THAT(std::string(s.message()), HasSubstr("no_dir"));
}

TEST(FileBytes, AFailedWriteKeepsWhatWasThereAndRemovesItsTemporary) {
  // The rename onto a non-empty directory fails after the temporary file was written.
  const std::filesystem::path dir = ScratchDir();
  const std::filesystem::path target = dir / "occupied";
  std::filesystem::create_directories(target);
  std::ofstream(target / "keep.txt") << "kept";
  const absl::Status s = WriteFileAtomically(target.string(), "new bytes", "registry");
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(std::string(s.message()), HasSubstr("registry: cannot rename '" + target.string() + ".tmp' to '"));
  EXPECT_TRUE(std::filesystem::is_directory(target));
  EXPECT_EQ(*ReadFileBytes((target / "keep.txt").string(), "test"), "kept");
  EXPECT_FALSE(std::filesystem::exists(target.string() + ".tmp"));
}

TEST(FileBytes, WithPathAppendsThePathToErrorsOnly) {
  EXPECT_TRUE(WithPath(absl::OkStatus(), "a.json").ok());
  const absl::Status s = WithPath(absl::InvalidArgumentError("camera: missing key 'fx'"), "a.json");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "camera: missing key 'fx' (in 'a.json')");
}

}  // namespace
}  // namespace gaia
