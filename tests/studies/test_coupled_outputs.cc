// The coupled experiment's report: its warnings name every rung whose energy ledger is past
// the scene's bound, and only those.
#include "studies/coupled_outputs.h"

#include <gtest/gtest.h>

using namespace softimpact;

namespace {
studies::RungResult rung(const std::string& name, double ledger) {
  studies::RungResult r;
  r.rung = name;
  r.ledger = ledger;
  return r;
}
} // namespace

TEST(CoupledReport, ItsWarningsNameEveryRungWhoseLedgerIsPastTheBound) {
  studies::SeedRun a, b;
  a.seed = 3;
  a.rows = {rung("rigid plane", 1e-4), rung("modal plate", 0.012), rung("plate", 0.0099)};
  b.seed = 4;
  b.rows = {rung("rigid plane", 1e-4), rung("modal plate", 0.002), rung("plate", 0.05)};
  EXPECT_EQ(studies::ledger_warnings({a, b}, 0.1), "");
  const std::string one = studies::ledger_warnings({a}, 0.01);
  EXPECT_NE(one.find("## Warning: energy ledgers past 0.01 of the incident energy"),
            std::string::npos)
      << one;
  EXPECT_NE(one.find("- modal plate: the energy ledger is off by 0.012"), std::string::npos) << one;
  EXPECT_EQ(one.find("- plate:"), std::string::npos) << one; // 0.0099 is within
  const std::string both = studies::ledger_warnings({a, b}, 0.01);
  EXPECT_NE(both.find("- modal plate (seed 3)"), std::string::npos) << both;
  EXPECT_NE(both.find("- plate (seed 4): the energy ledger is off by 0.05"), std::string::npos)
      << both;
  EXPECT_EQ(both.find("(seed 4): the energy ledger is off by 0.002"), std::string::npos) << both;
}
