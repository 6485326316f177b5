// A measure's converged value from a mesh sequence (studies/converged_value.h), on made-up
// sequences whose limit and order are known in closed form.
#include "studies/converged_value.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using softimpact::studies::converged_value;
using softimpact::studies::ConvergedValue;
using softimpact::studies::MeshValue;
using softimpact::studies::observed_order;

namespace {

// f(h) = limit + c h^p on the sizes given, with no noise.
std::vector<MeshValue> exact(double limit, double c, double p, std::vector<double> h) {
  std::vector<MeshValue> m;
  for (double x : h)
    m.push_back({x, limit + c * std::pow(x, p), 0.0});
  return m;
}

} // namespace

// With a constant ratio r the changes' ratio is r^p, so p = ln(ratio) / ln(r).
TEST(ConvergedValue, TheOrderOfAConstantRatioIsItsLogarithm) {
  const double r = 1.5;
  for (double p : {0.8, 1.0, 2.0, 3.7})
    EXPECT_NEAR(observed_order(1.0, 1 / r, 1 / (r * r), std::pow(r, p), 0.5, 6), p, 1e-9) << p;
  // Outside what [0.5, 6] gives: no order.
  EXPECT_TRUE(std::isnan(observed_order(1.0, 0.5, 0.25, std::pow(2.0, 7), 0.5, 6)));
  EXPECT_TRUE(std::isnan(observed_order(1.0, 0.5, 0.25, 1.1, 0.5, 6)));
}

// f = 5 + 2 h^2 on 1, 2/3, 1/2 (ratios 1.5 and 4/3, as the default meshes 12, 18, 24): the
// limit 5 and the order 2 back, and the error is the extrapolation's step, f3 - 5.
TEST(ConvergedValue, RichardsonRecoversTheLimitOfAnExactSequence) {
  const ConvergedValue c = converged_value(exact(5, 2, 2, {1.0, 2.0 / 3, 0.5}));
  EXPECT_NEAR(c.order, 2, 1e-8);
  EXPECT_NEAR(c.value, 5, 1e-9);
  EXPECT_NEAR(c.error, 2 * 0.25, 1e-8);
  EXPECT_NE(c.how.find("Richardson"), std::string::npos) << c.how;
  // First order from above, on four meshes (the last three are used).
  const ConvergedValue d = converged_value(exact(3, -1, 1, {2.0, 1.0, 0.6, 0.45}));
  EXPECT_NEAR(d.order, 1, 1e-8);
  EXPECT_NEAR(d.value, 3, 1e-9);
}

// Where a change lies within two of its standard errors, or the changes differ in sign, or
// only two meshes are given, the value is the finest mesh's and its error the last change or
// two standard errors, whichever is larger.
TEST(ConvergedValue, WithoutAnOrderTheFinestMeshAndItsLastChange) {
  std::vector<MeshValue> noisy = exact(5, 2, 2, {1.0, 2.0 / 3, 0.5});
  noisy[1].change_se = 0.2; // the last change is 2 (4/9 - 1/4) = 0.389, below 2 x 0.2
  ConvergedValue c = converged_value(noisy);
  EXPECT_EQ(c.order, 0);
  EXPECT_DOUBLE_EQ(c.value, noisy[2].mean);
  EXPECT_NEAR(c.error, 0.4, 1e-12);
  EXPECT_NE(c.how.find("does not show"), std::string::npos) << c.how;

  std::vector<MeshValue> zigzag = {{1.0, 10, 0}, {0.7, 11, 0}, {0.5, 10.5, 0}};
  c = converged_value(zigzag);
  EXPECT_DOUBLE_EQ(c.value, 10.5);
  EXPECT_DOUBLE_EQ(c.error, 0.5);
  EXPECT_NE(c.how.find("sign"), std::string::npos) << c.how;

  c = converged_value({{1.0, 10, 0.1}, {0.5, 10.3, 0}});
  EXPECT_DOUBLE_EQ(c.value, 10.3);
  EXPECT_NEAR(c.error, 0.3, 1e-12);
}

TEST(ConvergedValue, MeshesThatDoNotRefineAreRefused) {
  EXPECT_THROW(converged_value({{1.0, 1, 0}}), std::invalid_argument);
  EXPECT_THROW(converged_value({{1.0, 1, 0}, {1.0, 2, 0}}), std::invalid_argument);
  EXPECT_THROW(converged_value({{0.5, 1, 0}, {1.0, 2, 0}, {0.25, 3, 0}}), std::invalid_argument);
}
