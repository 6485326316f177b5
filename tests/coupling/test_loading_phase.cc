// The ensemble's loading-phase comparison on made-up histories whose answer is known by hand.
#include "coupling/loading_phase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace softimpact::coupling;

TEST(LoadingPhase, TheWorstWindowIsTheLargestMeanPlusStandardError) {
  // Two bags whose reference rises to 10 at window 2 and then falls: windows after the mean
  // peak are not compared, however far apart. Candidate - reference per window, over the peak:
  // window 1: (+0.3, -0.1), mean 0.1, se 0.2; window 2: (+0.15, +0.15), mean 0.15, se 0;
  // window 3: (+5, +5), past the peak.
  const std::vector<std::vector<double>> reference = {{0, 5, 10, 4}, {0, 5, 10, 4}};
  const std::vector<std::vector<double>> candidate = {{0, 8, 11.5, 54}, {0, 4, 11.5, 54}};
  const LoadingPhase d = loading_phase_difference(candidate, reference);
  EXPECT_EQ(d.bags, 2u);
  EXPECT_EQ(d.peak_window, 2u);
  EXPECT_EQ(d.worst_window, 1u); // 0.1 + 0.2 against 0.15 + 0: the spread counts
  EXPECT_NEAR(d.mean, 0.1, 1e-15);
  EXPECT_NEAR(d.standard_error, 0.2, 1e-15); // sd 0.2 sqrt(2), over sqrt(2)
  EXPECT_NEAR(d.bound(), 0.3, 1e-15);
}

TEST(LoadingPhase, APeakInOneBagOnlyIsTheMeanPeak) {
  // The mean peak window is that of the mean history (a bag that ends early counts as zero),
  // not either bag's own; a uniform +2 % difference is 2 % of the mean peak wherever it is read.
  const std::vector<std::vector<double>> reference = {{1, 8, 2}, {1, 3, 9}};
  std::vector<std::vector<double>> candidate = reference;
  for (auto& bag : candidate)
    for (double& x : bag)
      x *= 1.02;
  const LoadingPhase d = loading_phase_difference(candidate, reference);
  EXPECT_EQ(d.peak_window, 1u); // means 1, 5.5, 5.5: the first of the two
  EXPECT_NEAR(d.mean, 0.02, 1e-15);
  EXPECT_NEAR(d.standard_error, 0.02 * 2.5 / 5.5, 1e-15); // bags' differences 0.16, 0.06
  EXPECT_THROW(loading_phase_difference({{1.0}}, {{1.0}}), std::invalid_argument);
  EXPECT_THROW(loading_phase_difference({{0.0}, {0.0}}, {{0.0}, {0.0}}), std::invalid_argument);
}

TEST(LoadingPhase, WindowMeansOfALinearHistoryAreItsMidpoints) {
  // x = 3 t sampled at t = 1 ... 40; windows of 10 ending at 10, 20, 30, 40 and 50: the mean of
  // t = 1 ... 10 is 5.5; the fifth window has no sample and keeps the last one, 120.
  std::vector<double> t, x;
  for (int i = 1; i <= 40; ++i) {
    t.push_back(i);
    x.push_back(3.0 * i);
  }
  const std::vector<double> w = window_means(t, x, {10, 20, 30, 40, 50}, 10);
  ASSERT_EQ(w.size(), 5u);
  for (int k = 0; k < 4; ++k)
    EXPECT_DOUBLE_EQ(w[k], 3.0 * (10 * k + 5.5));
  EXPECT_DOUBLE_EQ(w[4], 120.0);
}
