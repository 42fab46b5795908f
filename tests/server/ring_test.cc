// Ring (server/ring.h): first in, first out across growth and wrap-around; elements reused, not
// destroyed; Filter keeps the survivors in order.
#include "server/ring.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace gaia {
namespace GAIA_TEST_FILE {

TEST(Ring, IsFirstInFirstOutAcrossGrowthAndWrapAround) {
  Ring<int> ring;
  int next_in = 0, next_out = 0;
  for (int round = 0; round < 50; ++round) {
    for (int i = 0; i < round % 7 + 1; ++i) ring.Push() = next_in++;
    for (int i = 0; i < round % 5 + 1 && !ring.empty(); ++i) {
      EXPECT_EQ(ring.Front(), next_out++);
      ring.PopFront();
    }
  }
  while (!ring.empty()) {
    EXPECT_EQ(ring.Front(), next_out++);
    ring.PopFront();
  }
  EXPECT_EQ(next_out, next_in);
}

TEST(Ring, PushHandsBackAnElementAsItWasLeft) {
  Ring<std::string> ring;
  ring.Push().assign(1000, 'x');
  ring.PopFront();
  for (int i = 0; i < 3; ++i) {  // the ring holds 4: the fifth push is the first element again
    ring.Push();
    ring.PopFront();
  }
  std::string& again = ring.Push();
  EXPECT_EQ(again, std::string(1000, 'x'));
  EXPECT_GE(again.capacity(), 1000u);
}

TEST(Ring, FilterKeepsTheSurvivorsInOrder) {
  Ring<int> ring;
  for (int i = 0; i < 3; ++i) {
    ring.Push() = -1;
    ring.PopFront();
  }
  for (int i = 0; i < 9; ++i) ring.Push() = i;  // wraps
  ring.Filter([](int v) { return v % 3 != 1; });
  std::vector<int> left;
  while (!ring.empty()) {
    left.push_back(ring.Front());
    ring.PopFront();
  }
  EXPECT_EQ(left, (std::vector<int>{0, 2, 3, 5, 6, 8}));
}

}  // namespace
}  // namespace gaia
