// `softimpact plate FILE.prm`: outputs of static and transient runs, and bad input rejected
// before anything is written.
#include <gtest/gtest.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dem/io.h"
#include "fem/plate_command.h"

namespace fs = std::filesystem;
using dealii::Utilities::MPI::n_mpi_processes;

namespace {
// Same directory on every rank (ctest runs in the build tree).
fs::path work_dir(const std::string& name) {
  return fs::absolute("fem_command_np" + std::to_string(n_mpi_processes(MPI_COMM_WORLD))) / name;
}

int run_plate(const fs::path& prm) {
  std::string a0 = "softimpact", a1 = "plate", a2 = prm.string();
  std::vector<char*> argv = {a0.data(), a1.data(), a2.data(), nullptr};
  return softimpact::fem::plate_command(3, argv.data(), softimpact::dem::write_text_atomically);
}

fs::path write_prm(const std::string& name, const std::string& body) {
  const fs::path dir = work_dir(name);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    fs::remove_all(dir);
    fs::create_directories(dir.parent_path());
    std::ofstream(dir.string() + ".prm")
        << body << "subsection Run\n  set Output directory = " << dir.string() << "\nend\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return dir.string() + ".prm";
}

const char* small_ss_plate =
    "subsection Geometry\n set Length x = 1\n set Length y = 1\n set Thickness = 0.02\nend\n"
    "subsection Material\n set Type = isotropic\nend\n"
    "subsection Mesh\n set Cells x = 8\n set Cells y = 8\nend\n"
    "subsection Support\n set Type = simply supported\nend\n";
} // namespace

TEST(Command, StaticRunWritesCsvAndVtuAndMatchesKirchhoff) {
  const auto prm = write_prm("static", std::string(small_ss_plate) +
                                           "subsection Run\n set Analysis = static\nend\n"
                                           "subsection Static load\n set Magnitude = 1000\nend\n");
  ASSERT_EQ(run_plate(prm), 0);
  const fs::path dir = work_dir("static");
  EXPECT_TRUE(fs::exists(dir / "plate_0000.pvtu"));
  std::ifstream csv(dir / "static.csv");
  std::string line, w_mid;
  while (std::getline(csv, line))
    if (line.rfind("centre_deflection_mid,", 0) == 0)
      w_mid = line.substr(22);
  ASSERT_FALSE(w_mid.empty());
  const double D = 71.7e9 * std::pow(0.02, 3) / (12 * (1 - 0.33 * 0.33));
  EXPECT_NEAR(-std::stod(w_mid) / (0.0040624 * 1000 / D), 1.0, 0.01);
}

TEST(Command, TransientRunSaysWhichMethodAndWritesTheSeries) {
  const auto prm =
      write_prm("transient", std::string(small_ss_plate) +
                                 "subsection Run\n set Analysis = transient\n"
                                 " set Output every = 10\nend\n"
                                 "subsection Transient\n set End time = 2e-5\n"
                                 " set Pulse centre = 1e-5\n set Pulse width = 3e-6\nend\n");
  testing::internal::CaptureStdout();
  const int rc = run_plate(prm);
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    EXPECT_NE(out.find("method: explicit -- auto: dt"), std::string::npos) << out;
  }
  const fs::path dir = work_dir("transient");
  EXPECT_TRUE(fs::exists(dir / "plate.pvd"));
  EXPECT_TRUE(fs::exists(dir / "plate_0010.pvtu"));
  std::ifstream csv(dir / "transient.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "time,force,centre_deflection_mid,kinetic_energy,strain_energy,work");
  int rows = 0;
  for (std::string line; std::getline(csv, line);)
    ++rows;
  EXPECT_GT(rows, 10);
}

TEST(Command, BadParameterFailsBeforeWritingAnything) {
  const auto prm = write_prm("bad", std::string(small_ss_plate) +
                                        "subsection Transient\n set Pulse width = -1\nend\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(run_plate(prm), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    EXPECT_NE(err.find("Pulse width"), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(work_dir("bad")));
}

TEST(Command, PrintsTheDocumentedDefaults) {
  std::string a0 = "softimpact", a1 = "plate", a2 = "--print-parameters";
  std::vector<char*> argv = {a0.data(), a1.data(), a2.data(), nullptr};
  testing::internal::CaptureStdout();
  EXPECT_EQ(softimpact::fem::plate_command(3, argv.data(), softimpact::dem::write_text_atomically),
            0);
  const std::string out = testing::internal::GetCapturedStdout();
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    EXPECT_NE(out.find("[45/0/-45/90]_2s"), std::string::npos);
  }
}
