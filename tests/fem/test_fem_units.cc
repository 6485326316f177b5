// Layup strings, ply stiffness and parameter-file checks.
#include <gtest/gtest.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fem/laminate.h"
#include "fem/library_messages.h"
#include "fem/material_tensors.h"
#include "fem/plate_parameters.h"

using namespace softimpact::fem;

TEST(Laminate, ParsesTheDefaultQuasiIsotropicLayup) {
  const auto a = parse_layup("[45/0/-45/90]_2s");
  const std::vector<double> expect = {45, 0,   -45, 90, 45, 0,   -45, 90,
                                      90, -45, 0,   45, 90, -45, 0,   45};
  EXPECT_EQ(a, expect);
  const auto g = group_plies(a, 0.004);
  EXPECT_EQ(g.size(), 15u); // the mid-plane 90/90 pair is one group
  EXPECT_EQ(g[7].n_plies, 2u);
  EXPECT_DOUBLE_EQ(g.front().z_top, 0.0);
  EXPECT_DOUBLE_EQ(g.back().z_bottom, -0.004);
  EXPECT_NEAR(g[7].z_top - g[7].z_bottom, 0.0005, 1e-15);
}

TEST(Laminate, ParsesShortForms) {
  EXPECT_EQ(parse_layup("[0/90/0]"), (std::vector<double>{0, 90, 0}));
  EXPECT_EQ(parse_layup("[0/90]_s"), (std::vector<double>{0, 90, 90, 0}));
  EXPECT_EQ(parse_layup("[0]_3"), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(group_plies(parse_layup("[0]_3"), 1.0).size(), 1u);
}

TEST(Laminate, RejectsMalformedLayupsNamingThem) {
  for (const char* bad : {"45/0", "[]", "[0/x]", "[0/90]_q", "[0/200]", "[0]_0"}) {
    try {
      parse_layup(bad);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(Material, IsotropicStiffnessGivesYoungsModulusInUniaxialStress) {
  // Uniaxial stress: eps = (1, -nu, -nu) / E gives sigma = (1, 0, 0).
  const double E = 71.7e9, nu = 0.33;
  const Stiffness c = isotropic_stiffness(E, nu);
  dealii::SymmetricTensor<2, 3> eps;
  eps[0][0] = 1 / E;
  eps[1][1] = eps[2][2] = -nu / E;
  const auto s = c * eps;
  EXPECT_NEAR(s[0][0], 1.0, 1e-12);
  EXPECT_NEAR(s[1][1], 0.0, 1e-12);
  EXPECT_NEAR(c[0][1][0][1], E / (2 * (1 + nu)), 1e-6 * E); // tensor shear = G
}

TEST(Material, OrthotropicPlyInvertsItsCompliance) {
  PlateParameters p; // IM7/8552 defaults
  const Stiffness c = orthotropic_ply_stiffness(p);
  // Uniaxial stress along the fibre and pure shear reproduce the engineering constants.
  dealii::SymmetricTensor<2, 3> eps;
  eps[0][0] = 1 / p.E11;
  eps[1][1] = -p.nu12 / p.E11;
  eps[2][2] = -p.nu13 / p.E11;
  auto s = c * eps;
  EXPECT_NEAR(s[0][0], 1.0, 1e-9);
  EXPECT_NEAR(s[1][1], 0.0, 1e-9);
  EXPECT_NEAR(s[2][2], 0.0, 1e-9);
  dealii::SymmetricTensor<2, 3> shear;
  shear[1][2] = 0.5 / p.G23; // engineering strain 1/G23
  s = c * shear;
  EXPECT_NEAR(s[1][2], 1.0, 1e-9);
}

TEST(Material, RotationByNinetyDegreesSwapsFibreAndTransverse) {
  PlateParameters p;
  const Stiffness c = orthotropic_ply_stiffness(p);
  const Stiffness r = rotate_about_z(c, 90.0);
  EXPECT_NEAR(r[0][0][0][0], c[1][1][1][1], 1e-9 * c[0][0][0][0]);
  EXPECT_NEAR(r[1][1][1][1], c[0][0][0][0], 1e-9 * c[0][0][0][0]);
  EXPECT_NEAR(r[0][2][0][2], c[1][2][1][2], 1e-9 * c[0][0][0][0]);
  // +45: the fibre direction (1,1,0)/sqrt2 carries E11 under uniaxial stress along it.
  const Stiffness r45 = rotate_about_z(c, 45.0);
  EXPECT_NEAR(r45[0][0][0][0], r45[1][1][1][1], 1e-9 * c[0][0][0][0]);
  EXPECT_GT(r45[0][0][0][1], 0.0);
}

TEST(Parameters, DefaultsParseAndValidate) {
  const PlateParameters p = parse_plate_parameters(default_plate_parameters_text());
  EXPECT_DOUBLE_EQ(p.length_x, 0.150);
  EXPECT_EQ(p.layup, "[45/0/-45/90]_2s");
  EXPECT_EQ(p.support, SupportType::clamped_window);
}

TEST(Parameters, BadValueNamesTheEntryValueAndRange) {
  const std::string prm = "subsection Mesh\n  set Cells x = 0\nend\n";
  try {
    parse_plate_parameters(prm);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Cells x"), std::string::npos) << m;
    EXPECT_NE(m.find("0"), std::string::npos) << m;
    EXPECT_NE(m.find("1...400"), std::string::npos) << m;
  }
  try {
    parse_plate_parameters("subsection Support\n set Window x = 0.2\nend\n");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Window x"), std::string::npos) << e.what();
  }
  try {
    parse_plate_parameters("subsection Material\n set Layup = [0/9x]\nend\n");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Layup"), std::string::npos) << e.what();
  }
}

// deal.II follows `include` lines by recursion: a plate file that includes itself overflowed
// the stack, and /dev/zero was read without end. Both are refused with their name.
TEST(Parameters, IncludesAndFilesThatAreNotFilesAreRefused) {
  const std::string self = ::testing::TempDir() + "/softimpact_self_including_plate.prm";
  std::ofstream(self) << "subsection Mesh\n  set Cells x = 4\nend\ninclude " << self << "\n";
  for (const std::string& file : {self, std::string("/dev/zero"), std::string("/tmp")}) {
    try {
      read_plate_parameters(file);
      ADD_FAILURE() << file << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
}

TEST(Messages, ADealIIBannerBecomesItsOneLine) {
  // A real deal.II exception, thrown the way its library code throws: what reaches a user is
  // the message alone, on one line, with no file, function or stack trace.
  std::string what;
  try {
    AssertThrow(1 + 1 == 3, dealii::ExcMessage("the mesh has no cell\nnear the load"));
  } catch (const std::exception& e) {
    what = e.what();
  }
  ASSERT_NE(what.find("An error occurred in line"), std::string::npos) << what;
  EXPECT_EQ(one_line(what), "the mesh has no cell near the load");
  // One of the library's own: its explanation, with no place in the code.
  try {
    AssertThrow(2 < 1, dealii::ExcInternalError());
  } catch (const std::exception& e) {
    what = e.what();
  }
  const std::string line = one_line(what);
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_EQ(line.find("Stacktrace"), std::string::npos) << line;
  EXPECT_EQ(line.find("An error occurred in line"), std::string::npos) << line;
  EXPECT_NE(line.find("not fulfilled"), std::string::npos) << line;
  // Any other message keeps its words, and its options' dashes.
  EXPECT_EQ(one_line("Parameter 'Mesh/Cells x' = 0\n  is out of range"),
            "Parameter 'Mesh/Cells x' = 0 is out of range");
  EXPECT_EQ(one_line("continue with `softimpact run --resume out-1`"),
            "continue with `softimpact run --resume out-1`");
}
