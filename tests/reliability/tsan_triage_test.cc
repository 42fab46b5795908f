// The TSan report triage of tests/reliability/run.sh tsan (tests/reliability/tsan_triage.py) on
// synthetic reports (tests/reliability/test_tsan_triage.py): a missing lock between gaia's
// threads and its callbacks fails the check, hand-offs through the uninstrumented gRPC do not.
#include <string>

#include "gtest/gtest.h"
#include "tests/test_util.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(TsanTriage, PythonUnitTestsPass) {
  const CommandResult r = RunCommand(GAIA_PYTHON, std::string(GAIA_SOURCE_DIR) + "/tests/reliability/test_tsan_triage.py");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("OK"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gaia
