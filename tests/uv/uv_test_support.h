// File: uv_test_support.h — heads and file helpers shared by the UV and avatar tests.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "absl/strings/str_format.h"
#include "core/head/head_model_npz.h"
#include "core/head/procedural_head.h"
#include "gtest/gtest.h"

namespace gaia {

inline std::shared_ptr<const HeadModel> ProceduralHeadShared() {
  static const auto* head = new std::shared_ptr<const HeadModel>(std::make_shared<HeadModel>(ProceduralHead()));
  return *head;
}

// The synthetic FLAME-format model of tests/reference/make_lbs_golden.py (FLAME's shapes, random
// content, random overlapping UVs, masks face/neck/eyeballs, eyelids), generated once per build
// tree; nullptr (with a test failure) if it cannot be made.
inline std::shared_ptr<const HeadModel> SyntheticFlameHead() {
  static std::shared_ptr<const HeadModel>* head = nullptr;
  if (head != nullptr) return *head;
  const std::filesystem::path dir = std::filesystem::path(GAIA_TEST_TMPDIR) / "lbs_golden";
  const std::filesystem::path file = dir / "synthetic_flame.npz";
  if (!std::filesystem::exists(file)) {
    std::filesystem::create_directories(dir);
    const std::string cmd = absl::StrFormat(
        "\"%s\" \"%s/tests/reference/make_lbs_golden.py\" --out \"%s\" > /dev/null 2>&1", GAIA_PYTHON,
        GAIA_SOURCE_DIR, dir.string());
    if (std::system(cmd.c_str()) != 0) {
      ADD_FAILURE() << "make_lbs_golden.py failed: " << cmd;
      return nullptr;
    }
  }
  auto model = LoadHeadModelNpz(file.string());
  if (!model.ok()) {
    ADD_FAILURE() << model.status();
    return nullptr;
  }
  head = new std::shared_ptr<const HeadModel>(std::make_shared<HeadModel>(*std::move(model)));
  return *head;
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace gaia
