// The paper's statements as the study decides them, on measures made up so that each verdict
// can be told by hand, and the spread that an ensemble of bags reports.
#include "apps/statements.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace softimpact::app;

namespace {

// The seven tests with measures for which every statement holds (checked by hand against
// spec/model.md section 7), to be spoilt one at a time.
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

bool verdict(const std::vector<Statement>& s, int number) {
  for (const Statement& st : s)
    if (st.number == number)
      return st.holds;
  ADD_FAILURE() << "statement " << number << " not decided";
  return false;
}

} // namespace

TEST(Statements, EachHoldsOrFailsOnItsOwnMeasures) {
  const double window = 100;
  auto m = all_hold();
  const auto s = paper_statements(m, window);
  ASSERT_EQ(s.size(), 7u);
  for (const Statement& st : s) {
    EXPECT_TRUE(st.holds) << st.text;
    EXPECT_EQ(st.text.rfind(std::to_string(st.number) + ". ", 0), 0u) << st.text;
  }
  // Statement 4: 1/6 apart by |4500 - x| / 4500; just inside 20 %, then just outside.
  m[6].pulse = 3700; // 17.8 %
  EXPECT_TRUE(verdict(paper_statements(m, window), 4));
  m[6].pulse = 3550; // 21.1 %
  EXPECT_FALSE(verdict(paper_statements(m, window), 4));
  m = all_hold();
  m[7].pulse = 800; // 4/7: 150 / 800 = 18.8 %
  EXPECT_TRUE(verdict(paper_statements(m, window), 4));
  m[7].pulse = 850; // 200 / 850 = 23.5 %
  EXPECT_FALSE(verdict(paper_statements(m, window), 4));
  // Statement 6 needs both a later T_max and a higher peak for test 6.
  m = all_hold();
  m[6].t_max = 2500; // the same window as test 1: not later
  EXPECT_FALSE(verdict(paper_statements(m, window), 6));
  m = all_hold();
  m[6].peak = 0.029;
  EXPECT_FALSE(verdict(paper_statements(m, window), 6));
  // Statement 2's T_max: the same within one window.
  m = all_hold();
  m[3].t_max = 2601; // spread 101 > 100
  EXPECT_FALSE(verdict(paper_statements(m, window), 2));
  // Statement 5: higher peak with low damping.
  m = all_hold();
  m[7].peak = 0.06;
  EXPECT_FALSE(verdict(paper_statements(m, window), 5));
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
  EXPECT_EQ(relative_difference(0, 0), 0.0);
}
