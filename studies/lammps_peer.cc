#include "studies/lammps_peer.h"

#include "coupling/window_average.h"
#include "dem/contact_law.h"
#include "dem/contact_search.h"
#include "studies/child_process.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

namespace softimpact::studies {

using namespace coupling;

namespace {

namespace fs = std::filesystem;

// A joint's force is zero below its rest length L and k (r - L) pulling above: linear on each
// side of L. Its table is three nodes, L - 2.5, L, L + 2.5: LAMMPS interpolates linearly
// between nodes (and its internal table, of as many nodes, is the file's), so the force is
// exact wherever the bond is, for the rest length of its table.
constexpr int table_points = 3, rest_node = 1;
constexpr double table_step = 2.5;

// One table per distinct rest length, so that no rest length is rounded: with them rounded into
// 512 bins (by at most 7e-4 r_moy), test 4's first force window, before the chaos, stood 2.8 %
// off ours; with a table each, 2e-4 (docs/performance.md).
struct JointTypes {
  std::vector<double> rest;  // per type
  std::vector<int> of_joint; // per joint: its type, from 1
};

JointTypes joint_types(const dem::JointSet& joints) {
  JointTypes t;
  t.rest = joints.rest_length;
  std::sort(t.rest.begin(), t.rest.end());
  t.rest.erase(std::unique(t.rest.begin(), t.rest.end()), t.rest.end());
  for (double L : joints.rest_length)
    t.of_joint.push_back(
        static_cast<int>(std::lower_bound(t.rest.begin(), t.rest.end(), L) - t.rest.begin()) + 1);
  return t;
}

void write_data(const dem::Impactor& bag, const Scene& s, const JointTypes& types,
                const std::string& path) {
  const auto& p = bag.particles;
  const double h0 = s.carve.radius + s.impact.gap;
  std::ofstream d(path);
  d << std::setprecision(17) << "SoftImpact bag\n\n"
    << p.size() << " atoms\n1 atom types\n"
    << bag.joints.size() << " bonds\n"
    << types.rest.size() << " bond types\n\n"
    << "-200 200 xlo xhi\n-200 200 ylo yhi\n-10 400 zlo zhi\n\nAtoms # hybrid sphere bond\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double density = p.mass[i] / (4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3));
    d << i + 1 << " 1 " << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] + h0 << ' ' << 2 * p.radius[i]
      << ' ' << density << " 1\n";
  }
  d << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    d << i + 1 << " 0 0 " << -s.impact.speed << " 0 0 0\n";
  d << "\nBonds\n\n";
  for (std::size_t b = 0; b < bag.joints.size(); ++b)
    d << b + 1 << ' ' << types.of_joint[b] << ' ' << bag.joints.i[b] + 1 << ' '
      << bag.joints.j[b] + 1 << '\n';
}

void write_table(double k, double L, const std::string& path) {
  std::ofstream t(path);
  t << std::setprecision(17) << "J\nN " << table_points << "\n\n";
  for (int n = 0; n < table_points; ++n) {
    const double r = L + (n - rest_node) * table_step;
    const double stretch = n > rest_node ? r - L : 0.0;
    t << n + 1 << ' ' << r << ' ' << 0.5 * k * stretch * stretch << ' ' << -k * stretch << '\n';
  }
}

void write_input(const dem::Impactor& bag, const Scene& s, std::size_t types, long steps,
                 const std::string& path) {
  const double K = bag.particles.stiffness[0];
  // gran/hooke applies m_eff * gamma_n * v_n: gamma_n = 2 alpha sqrt(k / m_eff) matches eq. 6
  // for the unit grain pair (k = K/2, m_eff = 1/2); the wall uses m_eff = m_i.
  const double gamma_pair = 2 * s.contact.alpha * std::sqrt((K / 2) / 0.5);
  const double gamma_wall = 2 * s.contact.alpha * std::sqrt(K / 1.0);
  const long every = coupling::steps_per_window(s.impact.window, s.impact.dt);
  std::ofstream in(path);
  in << std::setprecision(17) << "units lj\natom_style hybrid sphere bond\n"
     << "boundary m m m\ncomm_modify vel yes\nnewton on\n"
     << "read_data bag.data\n"
     << "pair_style gran/hooke " << K / 2 << " 0 " << gamma_pair << " 0 0 0\n"
     << "pair_coeff * *\n"
     << "bond_style table linear " << table_points << "\n";
  for (std::size_t b = 0; b < types; ++b)
    in << "bond_coeff " << b + 1 << " joints/J" << b + 1 << ".table J\n";
  in << "special_bonds lj/coul 1 1 1\n"
     << "neighbor " << dem::default_skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "fix integrate all nve/sphere\n"
     << "fix plane all wall/gran hooke " << K << " 0 " << gamma_wall << " 0 0 0 zplane 0 NULL\n"
     << "timestep " << s.impact.dt << "\n"
     << "variable pz equal mass(all)*vcm(all,z)\n"
     << "thermo_style custom step v_pz\nthermo " << every
     << "\nthermo_modify format float %.17g lost ignore\n"
     << "run " << steps << "\n";
}

// The loop time and the bag's momentum every window, as window forces.
void read_log(const std::string& path, const Scene& s, LammpsRun& out) {
  std::ifstream log(path);
  std::string line;
  bool table = false;
  double last_pz = NAN;
  while (std::getline(log, line)) {
    if (line.rfind("Loop time of", 0) == 0) {
      std::sscanf(line.c_str(), "Loop time of %lf", &out.loop_seconds);
      table = false;
    }
    if (line.find("Step") != std::string::npos && line.find("v_pz") != std::string::npos) {
      table = true;
      continue;
    }
    long step;
    double pz;
    if (table && std::sscanf(line.c_str(), "%ld %lf", &step, &pz) == 2) {
      if (!std::isnan(last_pz)) {
        out.t.push_back(step * s.impact.dt);
        out.f.push_back((pz - last_pz) / s.impact.window);
      }
      last_pz = pz;
      out.steps = step;
    }
  }
}

} // namespace

LammpsRun run_lammps(const dem::Impactor& bag, const Scene& s, long steps, const std::string& dir) {
  LammpsRun out;
  if (!on_path("lmp")) {
    out.why = "lmp not installed (apt-get install lammps)";
    return out;
  }
  fs::create_directories(dir + "/joints");
  const JointTypes types = joint_types(bag.joints);
  out.joint_tables = types.rest.size();
  write_data(bag, s, types, dir + "/bag.data");
  const double k = dem::series_stiffness(bag.particles.stiffness[0], bag.particles.stiffness[0]);
  for (std::size_t b = 0; b < types.rest.size(); ++b)
    write_table(k, types.rest[b], dir + "/joints/J" + std::to_string(b + 1) + ".table");
  write_input(bag, s, types.rest.size(), steps, dir + "/in.bag");
  if (run_program({"lmp", "-in", "in.bag", "-log", "log.lammps", "-screen", "none"}, dir) != 0) {
    out.why = "lmp failed: see " + dir + "/log.lammps";
    return out;
  }
  read_log(dir + "/log.lammps", s, out);
  out.ran = out.loop_seconds > 0;
  if (!out.ran)
    out.why = "no loop time in " + dir + "/log.lammps";
  return out;
}

} // namespace softimpact::studies
