// File: test_util.h — helpers shared by the test suites.
#pragma once

#include <filesystem>
#include <string>

#include "gtest/gtest.h"

namespace gaia {

// A fresh, empty scratch directory for the running test, under GAIA_TEST_TMPDIR (ctest runs
// tests in parallel processes, so each test gets its own).
inline std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(GAIA_TEST_TMPDIR) /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace gaia
