// The paper's statements as the study decides them, on measures made up so that each verdict
// can be told by hand, and the spread that an ensemble of bags reports.
#include "coupling/relative_error.h"
#include "coupling/spread.h"
#include "studies/statements.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace softimpact::studies;
using softimpact::coupling::relative_difference;
using softimpact::coupling::Spread;
using softimpact::coupling::spread_of;

namespace {

// The seven tests with measures for which every statement holds (checked by hand against
// docs/model.md section 7), to be spoilt one at a time.
std::map<int, TestMeasures> all_hold() {
  std::map<int, TestMeasures> m;
  //     peak   t_max  pulse  contact  E_inc  maxima
  m[1] = {0.03, 2500, 4500, 5000, 1.86, 8};
  m[2] = {0.18, 2550, 1800, 2200, 11.0, 3};
  m[3] = {0.38, 2580, 1300, 1600, 30.0, 2};
  m[4] = {0.055, 250, 650, 900, 1.5, 1};
  m[5] = {0.17, 550, 1100, 1400, 8.0, 2};
  m[6] = {0.035, 2600, 4000, 4600, 1.86, 6};
  m[7] = {0.050, 160, 560, 850, 1.5, 1};
  return m;
}

} // namespace

// The statements that do not hold.
std::vector<int> failing(const std::map<int, TestMeasures>& m) {
  std::vector<int> out;
  for (const Statement& st : paper_statements(m, 100))
    if (!st.holds)
      out.push_back(st.number);
  return out;
}

TEST(Statements, EachFailsOnItsOwnMeasuresAlone) {
  auto m = all_hold();
  const auto s = paper_statements(m, 100);
  ASSERT_EQ(s.size(), 7u);
  for (const Statement& st : s) {
    EXPECT_TRUE(st.holds) << st.text;
    EXPECT_EQ(st.text.rfind(std::to_string(st.number) + ". ", 0), 0u) << st.text;
  }
  using V = std::vector<int>;
  // 1: no curve with two maxima or more.
  for (auto& [id, t] : m)
    t.maxima = 1;
  EXPECT_EQ(failing(m), V{1});
  // 1: the maxima fall as the pulse grows (tests by pulse: 7, 4, 5, 3, 2, 6, 1).
  m = all_hold();
  m[7].maxima = 8;
  m[4].maxima = 6;
  m[5].maxima = 3;
  m[3].maxima = 2;
  m[2].maxima = 2;
  m[6].maxima = 1;
  m[1].maxima = 1;
  EXPECT_EQ(failing(m), V{1});
  // 2: T_max spread of tests 1 to 3 just above one window; then a peak out of order.
  m = all_hold();
  m[3].t_max = 2601; // spread 101 > 100
  EXPECT_EQ(failing(m), V{2});
  m = all_hold();
  m[2].peak = 0.02;
  EXPECT_EQ(failing(m), V{2});
  // 3: test 5's pulse beyond test 3's; then test 5's T_max beyond test 3's.
  m = all_hold();
  m[5].pulse = 1350;
  EXPECT_EQ(failing(m), V{3});
  m = all_hold();
  m[5].t_max = 2590;
  EXPECT_EQ(failing(m), V{3});
  // 4: 1/6 apart by |4500 - x| / 4500, just inside 20 %, then just outside; the same for 4/7.
  m = all_hold();
  m[6].pulse = 3700; // 17.8 %
  EXPECT_EQ(failing(m), V{});
  m[6].pulse = 3550; // 21.1 %
  EXPECT_EQ(failing(m), V{4});
  m = all_hold();
  m[7].pulse = 800; // 150 / 800 = 18.8 %
  EXPECT_EQ(failing(m), V{});
  m[7].pulse = 850; // 200 / 850 = 23.5 %
  EXPECT_EQ(failing(m), V{4});
  // 4: no contact at all in tests 1 and 6 is no evidence for it.
  m = all_hold();
  m[1].pulse = m[6].pulse = 0;
  EXPECT_FALSE(failing(m).empty());
  EXPECT_NE(std::find(failing(m).begin(), failing(m).end(), 4), failing(m).end());
  // 5: higher peak with high damping.
  m = all_hold();
  m[7].peak = 0.06;
  EXPECT_EQ(failing(m), V{5});
  // 6: test 6's T_max in the same window as test 1's; then a lower peak.
  m = all_hold();
  m[6].t_max = 2500;
  EXPECT_EQ(failing(m), V{6});
  m = all_hold();
  m[6].peak = 0.029;
  EXPECT_EQ(failing(m), V{6});
  // 7: incident energies 46 % apart (above 35 %); then responses within a factor 2.
  m = all_hold();
  m[4].incident_energy = 1.0;
  EXPECT_EQ(failing(m), V{7});
  m = all_hold();
  m[1].peak = 0.03;
  m[4].peak = 0.055; // factor 1.83
  m[1].pulse = 1200; // against 650: factor 1.85
  m[6].pulse = 1100; // keeps 1/6 within 20 % (8.3 %)
  m[1].maxima = 1;   // the maxima still grow with the pulse
  m[6].maxima = 1;
  const V f = failing(m);
  EXPECT_NE(std::find(f.begin(), f.end(), 7), f.end());
}

TEST(Statements, OnlyThoseWhoseTestsRan) {
  std::map<int, TestMeasures> m = all_hold();
  std::map<int, TestMeasures> two{{4, m[4]}, {7, m[7]}};
  auto s = paper_statements(two, 100);
  ASSERT_EQ(s.size(), 1u); // statement 5 alone (statement 1 needs three tests)
  EXPECT_EQ(s[0].number, 5);
  std::map<int, TestMeasures> four{{1, m[1]}, {4, m[4]}, {6, m[6]}, {7, m[7]}};
  s = paper_statements(four, 100);
  std::vector<int> numbers;
  for (const Statement& st : s)
    numbers.push_back(st.number);
  EXPECT_EQ(numbers, (std::vector<int>{1, 4, 5, 6, 7}));
}

TEST(Statements, SpreadIsTheMeanAndTheSampleDeviation) {
  const Spread s = spread_of({1, 2, 3, 4});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-15); // sum of squares 5, over n - 1 = 3
  EXPECT_EQ(spread_of({7}).sd, 0.0);
  EXPECT_EQ(spread_of({}).n, 0u);
  EXPECT_DOUBLE_EQ(relative_difference(100, 115), 15.0 / 115.0);
  EXPECT_DOUBLE_EQ(relative_difference(115, 100), 15.0 / 115.0);
  EXPECT_TRUE(std::isnan(relative_difference(0, 0)));
}
