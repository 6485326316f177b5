// The deal.II plate behind the exchange: the interface mesh is the plate's own top face (forces
// mapped conservatively, motion interpolated consistently, on 1 and 2 ranks), and a grain on a
// large thin plate meets the closed form of the infinite plate's point impedance (docs/oracles.md).
#include "coupling/elastic_target.h"
#include "coupling/impact_run.h"
#include "coupling/modal_damage.h"
#include "coupling/modal_plate.h"
#include "coupling/plate_body.h"
#include "coupling/plate_damage.h"
#include "coupling/reduction_cache.h"
#include "dem/impactor_builder.h"
#include "fem/plate_model.h"
#include "fem/plate_solver.h"
#include "test_bags.h"

#include <mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

using namespace softimpact;

namespace {

fem::PlateParameters small_coupon() {
  fem::PlateParameters p;
  p.material = fem::MaterialType::isotropic;
  p.thickness = 0.004;
  p.cells_x = 6;
  p.cells_y = 4;
  p.support = fem::SupportType::clamped_window;
  return p;
}

// Random points on the face, a third of them on cell edges and vertices.
std::vector<std::array<double, 2>> face_points(const coupling::InterfaceMesh& m,
                                               const std::vector<double>& xv,
                                               const std::vector<double>& yv, unsigned seed) {
  std::mt19937_64 rng(seed);
  const double x0 = 0.5 * (xv.front() + xv.back()), y0 = 0.5 * (yv.front() + yv.back());
  std::uniform_real_distribution<double> ux(xv.front() - x0, xv.back() - x0),
      uy(yv.front() - y0, yv.back() - y0);
  std::uniform_int_distribution<std::size_t> ix(0, xv.size() - 1), iy(0, yv.size() - 1);
  std::vector<std::array<double, 2>> p;
  for (int k = 0; k < 90; ++k) {
    double x = ux(rng), y = uy(rng);
    if (k % 3 == 1)
      x = xv[ix(rng)] - x0;
    if (k % 6 == 2)
      y = yv[iy(rng)] - y0;
    EXPECT_TRUE(m.contains(x, y));
    p.push_back({{x, y}});
  }
  return p;
}

// The default laminate on a coarser mesh, the modal stress tests' plate.
fem::PlateParameters coarse_laminate() {
  fem::PlateParameters p;
  p.cells_x = 6;
  p.cells_y = 4;
  return p;
}

// The modal rung of a reduction, its face centred, and the impact point in the plate's frame.
coupling::ModalPlate rung_of(const fem::TopFaceModes& r, double mass) {
  return coupling::ModalPlate(coupling::centred_face(r.x_vertices, r.y_vertices), r.omega, r.shape,
                              r.flexibility, mass);
}
std::array<double, 2> centre_of(const fem::TopFaceModes& r) {
  return coupling::impact_point_on_face(r.x_vertices, r.y_vertices, {{0.0, 0.0}});
}

} // namespace

TEST(PlateExchange, NodalForcesKeepForceAndMomentOnThePlate) {
  fem::PlateModel plate(small_coupon());
  coupling::PlateBody body(plate, 1e-7);
  const coupling::InterfaceMesh& m = body.interface();
  const auto& xv = plate.top_x_vertices();
  const auto& yv = plate.top_y_vertices();
  const double x0 = 0.5 * (xv.front() + xv.back()), y0 = 0.5 * (yv.front() + yv.back());
  std::vector<double> nodal(m.size(), 0.0);
  double f = 0, mx = 0, my = 0, scale = 0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uf(-5, 50);
  for (const auto& p : face_points(m, xv, yv, 7)) {
    const double fz = uf(rng);
    m.spread(p[0], p[1], fz, nodal);
    f += fz;
    mx += (p[1] + y0) * fz; // about the plate's origin: the solver's frame
    my += -(p[0] + x0) * fz;
    scale += std::abs(fz);
  }
  plate.set_top_face_load(nodal);
  fem::PlateSolver& s = plate.solver();
  const auto F = s.total_force(s.point_load());
  const auto M = s.total_moment(s.point_load(), fem::Point3(0, 0, 0));
  EXPECT_NEAR(F[2], f, 1e-13 * scale);
  EXPECT_NEAR(F[0], 0.0, 1e-13 * scale);
  EXPECT_NEAR(M[0], mx, 1e-13 * scale * 0.15);
  EXPECT_NEAR(M[1], my, 1e-13 * scale * 0.15);
  EXPECT_NEAR(M[2], 0.0, 1e-13 * scale * 0.15);
}

TEST(PlateExchange, BiquadraticTopFaceFieldIsSeenExactly) {
  fem::PlateModel plate(small_coupon());
  coupling::PlateBody body(plate, 1e-7);
  const auto& xv = plate.top_x_vertices();
  const auto& yv = plate.top_y_vertices();
  const double x0 = 0.5 * (xv.front() + xv.back()), y0 = 0.5 * (yv.front() + yv.back());
  // x, y in the solver's frame; a field of Q2's space on the top face.
  auto field = [](double x, double y) {
    return 1e-4 * (1 + 20 * x - 30 * y + 300 * x * y - 400 * x * x + 500 * y * y +
                   2000 * x * x * y - 3000 * x * y * y + 90000 * x * x * y * y);
  };
  plate.solver().interpolate_displacement([&](const fem::Point3& p) {
    fem::Tensor1 u;
    u[2] = field(p[0], p[1]);
    return u;
  });
  std::vector<double> w, w_dot;
  body.surface(w, w_dot);
  for (const auto& p : face_points(body.interface(), xv, yv, 9))
    EXPECT_NEAR(body.interface().interpolate(w, p[0], p[1]), field(p[0] + x0, p[1] + y0), 1e-17)
        << p[0] << ", " << p[1];
}

namespace {

// One grain (radius, mass and stiffness 1 in the scales' units, no contact damping) dropped at
// `speed` [m/s] on the plate at `at` [m] from its face's centre, the plate stepping every `rate`
// DEM steps of dt; force windows of `window` and at most `horizon`, in T_c. The grain must leave
// with the momentum the plate took.
// The run's ledger warnings, and how the plate stepped, go to `seen` when given.
struct Seen {
  std::vector<std::string> warnings;
  std::string stepping;
  long parts = 1; // the DEM step's parts (coupling::exchange_step_parts)
};

coupling::ImpactResult grain_on_plate(const fem::PlateParameters& pp,
                                      const coupling::PhysicalScales& scales, double speed,
                                      double dt, long rate, double window, double horizon,
                                      std::array<double, 2> at = {{0.0, 0.0}},
                                      Seen* seen = nullptr) {
  fem::PlateModel plate(pp);
  // As a coupled run cuts its DEM step for a plate on auto (coupling/scene_run.cc).
  const long parts = coupling::exchange_step_parts(plate, rate * dt * scales.time());
  dt /= parts;
  coupling::PlateBody body(plate, rate * dt * scales.time(), at); // as ElasticTarget steps it
  if (seen) {
    seen->stepping = body.stepping();
    seen->parts = parts;
  }
  coupling::ElasticTarget target(body, scales, rate);
  dem::DemSystem s;
  s.particles.add(0, 0, 0, 1.0, 1.0, 1.0);
  s.model.alpha = 0;
  coupling::ImpactParameters p;
  p.speed = speed / scales.velocity();
  p.dt = dt;
  p.gap = 0.02;
  p.window = window;
  p.stop_after_release = 0.5;
  p.max_steps = static_cast<long>(horizon / dt);
  p.check_every = 10;
  coupling::ImpactRun run(s, target, p, 1.0);
  if (seen)
    run.set_warning([seen](const std::string& w) { seen->warnings.push_back(w); });
  const auto r = run.run();
  EXPECT_EQ(r.stop, coupling::StopReason::released);
  // The impulse the plate took is the grain's momentum change.
  EXPECT_NEAR(r.target_impulse / r.momentum_change, 1.0, 1e-9);
  return r;
}

// A 1 mm aluminium plate, 0.3 m square: Z = 8 sqrt(D rho h). A mass m on a contact spring k (no
// contact damping) meets it at v0 = 1 m/s; zeta = sqrt(k m) / (2 Z) = 0.3 at w = sqrt(k/m) =
// 5000 rad/s. Checks of the set-up: flexural wavelength at w 0.11 m, 11 elements of 10 mm (10
// thicknesses); group speed 176 m/s, so the first reflection from the edges returns to the
// centre after 1.7 ms against a contact of 0.66 ms; k = 1.04e5 N/m against the solid's local
// stiffness under one element, of order E h = 7e7 N/m. The grain is one of radius 1, mass 1 and
// stiffness 1 in DEM units (r_moy = 1 mm, M = m, K = k, so T_c = 1 / w); the plate steps by
// Newmark every `rate` DEM steps of dt.
constexpr double impedance_zeta = 0.3;

coupling::ImpactResult grain_on_thin_plate(double dt, long rate) {
  fem::PlateParameters pp;
  pp.material = fem::MaterialType::isotropic;
  pp.length_x = pp.length_y = 0.3;
  pp.thickness = 0.001;
  pp.cells_x = pp.cells_y = 30;
  pp.layers_isotropic = 1;
  pp.support = fem::SupportType::simply_supported;
  pp.method = fem::TimeMethod::newmark;
  const double D = pp.young * std::pow(pp.thickness, 3) / (12 * (1 - pp.poisson * pp.poisson));
  const double Z = 8 * std::sqrt(D * pp.density_isotropic * pp.thickness);
  const double w = 5000.0;
  const double k = 2 * Z * impedance_zeta * w, m = k / (w * w);
  return grain_on_plate(pp, {1e-3, m, k}, 1.0, dt, rate, 1.0, 10.0);
}

} // namespace

TEST(PlateImpact, GrainOnALargeThinPlateSeesThePointImpedance) {
  const double dt = 0.005;
  const auto r = grain_on_thin_plate(dt, 5);                        // the plate steps every 5 us
  const double wd = std::sqrt(1 - impedance_zeta * impedance_zeta); // w_d / w; T_c = 1 / w
  const double contact = M_PI / wd, e = std::exp(-M_PI * impedance_zeta / wd);
  const double v0 = r.incident_energy > 0 ? std::sqrt(2 * r.incident_energy / r.total_mass) : 0;
  EXPECT_NEAR(r.contact_time / contact, 1.0, 0.03);
  EXPECT_NEAR(r.rebound_velocity / v0 / e, 1.0, 0.03);
  std::cout << "contact time " << r.contact_time << " (closed form " << contact << "), restitution "
            << r.rebound_velocity / v0 << " (" << e << ")\n";
}

TEST(PlateImpact, LedgerWithThePlateClosesAtSecondOrder) {
  // Grain kinetic + contact elastic + plate kinetic and strain against the incident energy,
  // with the DEM step and the plate's step halved together.
  const auto coarse = grain_on_thin_plate(0.01, 5), fine = grain_on_thin_plate(0.005, 5);
  std::cout << "ledger error " << coarse.ledger_max_error << " at dt = 0.01, "
            << fine.ledger_max_error << " at 0.005\n";
  EXPECT_LT(coarse.ledger_max_error, 0.01);
  EXPECT_LT(fine.ledger_max_error, coarse.ledger_max_error / 3.0);
}

namespace {

// A heavy grain (radius 1 mm, the given contact stiffness k [N/m] and mass m [kg], no contact
// damping) dropped at 0.1 m/s on the small coupon at a point of its window, (x, y) from the
// centre [m]; the plate steps by Newmark with the DEM. Returns every step's contact force.
std::vector<double> heavy_grain_at(std::array<double, 2> at, double k, double m) {
  fem::PlateParameters pp = small_coupon();
  pp.method = fem::TimeMethod::newmark;
  const auto r = grain_on_plate(pp, {1e-3, m, k}, 0.1, 0.002, 1, 0.1, 20.0, at);
  EXPECT_LT(r.ledger_max_error, 1e-3);
  return r.step_force;
}

// The heavy grain of heavy_grain_at, at the centre, on the coupon stepped by `method`, with
// the ledger's warnings and the plate's stepping in `seen`.
coupling::ImpactResult heavy_grain_stepped_by(fem::TimeMethod method, double k, double m,
                                              Seen& seen) {
  fem::PlateParameters pp = small_coupon();
  pp.method = method;
  return grain_on_plate(pp, {1e-3, m, k}, 0.1, 0.002, 1, 0.1, 20.0, {{0.0, 0.0}}, &seen);
}

double largest(const std::vector<double>& f) {
  return *std::max_element(f.begin(), f.end());
}

} // namespace

TEST(PlateImpact, OffCentreGrainMeetsThePlatesStiffnessWhereItFalls) {
  // The isotropic coupon is symmetric about both axes of its window: its static stiffness is
  // the same at (x, y), (-x, y) and (-x, -y), and higher off the centre. A grain heavy enough
  // that its contact lasts about 20 first periods meets the plate as that static spring in
  // series with its own: its peak force goes with sqrt(k k_p / (k + k_p)), k_p the plate's
  // stiffness where it falls (the plate's inertia and the face's local give, which the
  // mid-plane stiffness leaves out, are about the same at both points). If the impact point
  // were ignored, the two peaks would be the same: the series springs differ by 4.8 %.
  const fem::PlateParameters pp = small_coupon();
  const std::array<double, 2> at = {{0.03, 0.015}};
  const fem::SpringEquivalent centre = fem::spring_equivalent(pp),
                              off = fem::spring_equivalent(pp, at[0], at[1]),
                              mirrored = fem::spring_equivalent(pp, -at[0], at[1]),
                              turned = fem::spring_equivalent(pp, -at[0], -at[1]);
  EXPECT_NEAR(mirrored.stiffness / off.stiffness, 1.0, 1e-9);
  EXPECT_NEAR(turned.stiffness / off.stiffness, 1.0, 1e-9);
  EXPECT_GT(off.stiffness, 1.1 * centre.stiffness);
  // The grain's spring a quarter of the plate's: the face answers a step late, and where it
  // answers without inertia (Newmark's step is long against the face's nodal masses) that lag
  // iterates the contact force by -k / k_face each step, which diverged at k = k_plate.
  const double k = 0.25 * centre.stiffness;
  const double series_centre = k * centre.stiffness / (k + centre.stiffness);
  const double m = series_centre * std::pow(20.0 / (M_PI * centre.frequency), 2);
  const std::vector<double> f_centre = heavy_grain_at({{0.0, 0.0}}, k, m),
                            f_off = heavy_grain_at(at, k, m),
                            f_turned = heavy_grain_at({{-at[0], -at[1]}}, k, m);
  const double series_off = k * off.stiffness / (k + off.stiffness);
  const double expected = std::sqrt(series_off / series_centre);
  std::cout << "plate stiffness " << centre.stiffness << " N/m at the centre, " << off.stiffness
            << " at (30, 15) mm; peak force off the centre over at it "
            << largest(f_off) / largest(f_centre) << ", series springs " << expected << "\n";
  EXPECT_NEAR(largest(f_off) / largest(f_centre) / expected, 1.0, 0.01);
  // The turned point's history is the same, step by step.
  ASSERT_EQ(f_turned.size(), f_off.size());
  for (std::size_t n = 0; n < f_off.size(); ++n)
    ASSERT_NEAR(f_turned[n], f_off[n], 1e-9 * largest(f_off)) << "step " << n;
}

TEST(PlateImpact, NewmarkDivergesWhereAutosCutStepHoldsTheLedger) {
  // The heavy grain above with its spring at 0.6 of the plate's static stiffness: Newmark's
  // face answers it without inertia within the step, and the explicit exchange diverges (the
  // ledger passes Run/Ledger limit, 10 % of the incident energy; at 0.5 it closed to 5e-3, at
  // 0.25 below 1e-3). The same plate on auto, whose step is past the explicit critical step,
  // has the DEM step cut until the plate steps explicitly, exchanged at every step: its face
  // keeps its nodes' mass, and the ledger closes below 1e-3 with no warning.
  const fem::PlateParameters pp = small_coupon();
  const fem::SpringEquivalent centre = fem::spring_equivalent(pp);
  const double k = 0.6 * centre.stiffness;
  const double series = k * centre.stiffness / (k + centre.stiffness);
  const double m = series * std::pow(20.0 / (M_PI * centre.frequency), 2);
  Seen newmark, automatic;
  EXPECT_THROW(heavy_grain_stepped_by(fem::TimeMethod::newmark, k, m, newmark),
               coupling::BlowUpError);
  const auto closing = heavy_grain_stepped_by(fem::TimeMethod::automatic, k, m, automatic);
  std::cout << "ledger " << closing.ledger_max_error << " on " << automatic.stepping << "\n";
  EXPECT_GT(automatic.parts, 1);
  EXPECT_NE(automatic.stepping.find("explicit"), std::string::npos) << automatic.stepping;
  EXPECT_LT(closing.ledger_max_error, 1e-3);
  EXPECT_TRUE(automatic.warnings.empty());
}

namespace {

// A small bag (R = 4 r_moy of 1 mm glass beads) on a coarse aluminium coupon, explicit plate.
std::vector<double> small_bag_on_plate() {
  dem::DemSystem s = test::carved_bag(4.0, 0.01);
  const coupling::PhysicalScales units = coupling::glass_bead_scales();
  fem::PlateParameters pp = small_coupon();
  pp.thickness = 0.001; // compliant: the plate takes part
  fem::PlateModel plate(pp);
  // The 1 mm coupon is past its explicit critical step at 0.1 T_c: the step cut as a run cuts
  // it (coupling::stepped_for), so that the plate steps explicitly.
  const long parts = coupling::exchange_step_parts(plate, 0.1 * units.time());
  const double dt = 0.1 / parts;
  coupling::PlateBody body(plate, dt * units.time());
  EXPECT_NE(body.stepping().find("explicit"), std::string::npos) << body.stepping();
  coupling::ElasticTarget target(body, units, 1);
  coupling::ImpactParameters p;
  p.speed = 0.02;
  p.dt = dt;
  p.gap = 3.0; // R + e + the largest grain radius stays below R + 3: clear of the face
  p.window = 10.0;
  p.max_steps = 2500 * parts;
  coupling::ImpactRun run(s, target, p, 4.0);
  const auto r = run.run();
  EXPECT_NEAR(r.target_impulse / r.momentum_change, 1.0, 1e-9);
  EXPECT_GT(r.peak_force, 0);
  return r.step_force;
}

} // namespace

TEST(PlateRanks, SmallBagForceHistoryIsTheSameOnOneAndTwoRanks) {
  // The 1-rank run leaves its history in SOFTIMPACT_RANKS_FILE; the 2-rank run (a ctest that
  // requires the first) compares with it.
  const char* file = std::getenv("SOFTIMPACT_RANKS_FILE");
  ASSERT_NE(file, nullptr) << "set SOFTIMPACT_RANKS_FILE";
  const std::vector<double> f = small_bag_on_plate();
  int ranks = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (ranks == 1) {
    std::ofstream out(file);
    out.precision(17);
    for (double x : f)
      out << x << '\n';
    ASSERT_TRUE(out.good());
    return;
  }
  std::ifstream in(file);
  ASSERT_TRUE(in.good()) << "run the 1-rank test first: " << file;
  std::vector<double> one;
  for (double x; in >> x;)
    one.push_back(x);
  ASSERT_EQ(one.size(), f.size());
  // The loading phase, to the peak: beyond it the bag's chaos amplifies the round-off of the
  // plate's parallel sums (PETSc adds the ranks' parts in another order) by about ten every
  // 300 steps, as it does any last-bit change (docs/coupling.md).
  const std::size_t top = static_cast<std::size_t>(
      std::max_element(one.begin(), one.end(), [](double a, double b) { return a < b; }) -
      one.begin());
  double err = 0;
  for (std::size_t n = 0; n <= top; ++n)
    err = std::max(err, std::abs(one[n] - f[n]));
  const double peak = one[top];
  ASSERT_GT(peak, 0);
  if (rank == 0) {
    std::cout << "2 ranks against 1, steps 0 to " << top << " (the peak): largest force "
              << "difference " << err / peak << " of the peak; after it, up to step";
    double later = err;
    for (std::size_t n = top; n < f.size(); ++n) {
      later = std::max(later, std::abs(one[n] - f[n]));
      if ((n + 1) % 500 == 0)
        std::cout << " " << n + 1 << ": " << later / peak;
    }
    std::cout << "\n";
  }
  EXPECT_LE(err, 1e-10 * peak);
}

TEST(PlateModal, ReductionFollowsTheFullPlateUnderALoadBelowItsCutOff) {
  // The modal rung's body (modes below 50 kHz and the residual flexibility on the top face)
  // against the full plate (Newmark) under a half-sine point load at the centre lasting two
  // first periods, then free vibration. The load's spectrum lies far below the cut-off, so the
  // modes above it answer quasi-statically to within (f / f_cut)^2 of their share, and
  // Newmark's period error, (omega_1 dt)^2 / 12 = 8e-5 per period at 200 steps a period, is as
  // small: the two agree to 1 % of the largest deflection and in energy after the pulse.
  fem::PlateParameters pp = small_coupon();
  pp.method = fem::TimeMethod::newmark;
  fem::PlateModel full(pp);
  fem::TopFaceModes reduced = full.top_face_modes(pp.frequency_cutoff);
  ASSERT_GT(reduced.omega.size(), 3u);
  const double period = 2 * M_PI / reduced.omega[0], dt = period / 200, pulse = 2 * period;
  coupling::ModalPlate modal(coupling::centred_face(reduced.x_vertices, reduced.y_vertices),
                             reduced.omega, reduced.shape, reduced.flexibility, full.mass());
  coupling::PlateBody plate(full, dt);
  const coupling::InterfaceMesh& face = modal.interface();
  std::vector<double> f(face.size()), w_full, w_modal, v;
  double worst = 0, largest = 0;
  for (int step = 0; step < 600; ++step) {
    const double t = (step + 0.5) * dt,
                 amplitude = t < pulse ? 500.0 * std::sin(M_PI * t / pulse) : 0.0;
    std::fill(f.begin(), f.end(), 0.0);
    face.spread(0.0, 0.0, -amplitude, f);
    plate.advance(dt, f);
    modal.advance(dt, f);
    plate.surface(w_full, v);
    modal.surface(w_modal, v);
    const double a = face.interpolate(w_full, 0, 0), b = face.interpolate(w_modal, 0, 0);
    worst = std::max(worst, std::abs(a - b));
    largest = std::max(largest, std::abs(a));
  }
  std::cout << reduced.omega.size() << " modes; first at " << 1 / period
            << " Hz; largest centre deflection " << largest << " m, modal off by " << worst << "\n";
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 0.01 * largest);
  const double e_full = plate.kinetic_energy() + plate.strain_energy();
  const double e_modal = modal.kinetic_energy() + modal.strain_energy();
  EXPECT_NEAR(e_modal / e_full, 1.0, 0.01);
}

TEST(PlateModalStress, IndicesFollowTheFullPlateUnderALoadBelowItsCutOff) {
  // The modal rung's failure indices (its modes' stresses and its residual flexibility's,
  // summed from the basis) against the full plate's own (Newmark) on the laminate coupon,
  // under a half-sine spread over a disc of 10 mm, lasting two first periods, then free
  // vibration: the columns within 20 mm. As in the test above the load's spectrum lies far
  // below the cut-off, so the two displacement fields agree to about (f / f_cut)^2 of the
  // residual's share and Newmark's period error, and the stresses, linear in them and
  // recovered the same way, as closely: the largest index of each mode over the run within
  // 3 % (docs/damage.md). The modes alone, without the residual's stresses, are printed beside.
  fem::PlateParameters pp = coarse_laminate();
  pp.method = fem::TimeMethod::newmark;
  fem::PlateModel full(pp);
  const fem::TopFaceModes reduced = full.top_face_modes(pp.frequency_cutoff);
  ASSERT_GT(reduced.omega.size(), 3u);
  const double period = 2 * M_PI / reduced.omega[0], dt = period / 200, pulse = 2 * period;
  coupling::ModalPlate modal = rung_of(reduced, full.mass());
  const std::array<double, 2> origin = centre_of(reduced);
  const double reach = 0.02;
  const auto columns =
      coupling::damage_columns(reduced.x_vertices, reduced.y_vertices, origin, reach);
  fem::ModalStressBasis basis = full.modal_stress_basis(
      pp.frequency_cutoff, columns,
      coupling::face_nodes_within(reduced.x_vertices, reduced.y_vertices, origin, reach));
  coupling::match_modes(basis, modal);
  fem::ModalStressBasis modes_only = basis;
  for (auto& r : modes_only.residual)
    std::fill(r.begin(), r.end(), fem::PlyStress{});
  coupling::PlateBody plate(full, dt);
  const coupling::InterfaceMesh& face = modal.interface();
  std::vector<double> f(face.size());
  const std::vector<fem::DamageMode> modes = fem::damage_modes(pp);
  // Per mode, the largest index and the largest 1 / load factor (matrix compression's index,
  // with its linear term, may stay negative where its load factor is finite).
  using Largest = std::vector<std::array<double, 2>>;
  Largest of_full(modes.size()), of_modal(modes.size()), of_modes(modes.size());
  const auto keep = [&](Largest& largest, const fem::DamageMap& map) {
    for (std::size_t m = 0; m < modes.size(); ++m) {
      largest[m][0] = std::max(largest[m][0], map.worst[m].index);
      largest[m][1] = std::max(largest[m][1], 1 / map.worst[m].load_factor);
    }
  };
  for (int step = 0; step < 600; ++step) {
    const double t = (step + 0.5) * dt,
                 amplitude = t < pulse ? 2000.0 * std::sin(M_PI * t / pulse) : 0.0;
    std::fill(f.begin(), f.end(), 0.0);
    for (int k = 0; k < 60; ++k) { // a disc of radius 10 mm, 60 points of equal area
      const double r = 0.01 * std::sqrt((k + 0.5) / 60), a = 2.39996 * k;
      face.spread(r * std::cos(a), r * std::sin(a), -amplitude / 60, f);
    }
    plate.advance(dt, f);
    modal.advance(dt, f);
    if (step % 10 != 9)
      continue;
    const auto modal_map = [&](const fem::ModalStressBasis& b) {
      return fem::damage_map(
          pp, columns, coupling::modal_stresses(b, modal.coordinates(), modal.relaxed_load()));
    };
    keep(of_full, full.damage_at(columns));
    keep(of_modal, modal_map(basis));
    keep(of_modes, modal_map(modes_only));
  }
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const std::string name = fem::mode_name(modes[m]);
    if (fem::process_rank() == 0)
      std::cout << name << ": full plate's largest index " << of_full[m][0]
                << " and 1 / load factor " << of_full[m][1] << ", modal " << of_modal[m][0]
                << " and " << of_modal[m][1] << ", its modes alone " << of_modes[m][0] << " and "
                << of_modes[m][1] << "\n";
    ASSERT_GT(of_full[m][1], 0.01) << name;
    EXPECT_NEAR(of_modal[m][1] / of_full[m][1], 1.0, 0.03) << name;
    if (of_full[m][0] > 1e-3) {
      EXPECT_NEAR(of_modal[m][0] / of_full[m][0], 1.0, 0.03) << name;
    }
  }
}

TEST(PlateModalStress, AStaticLoadsStressesAreThePlatesOwnToRoundOff) {
  // Under a load held still the modes' static answer, sum phi phi^T f / omega^2, and the
  // residual's, (K^-1 - sum phi phi^T / omega^2) f, add up to K^-1 f: the basis's stresses
  // with q_m = phi_m . f / omega_m^2 and L = f are the static plate's own, to round-off. That
  // holds the residual's part, the face's node numbering and the basis's layout to account;
  // and making the basis leaves the model's displacement as it was, bit for bit.
  const fem::PlateParameters pp = coarse_laminate();
  fem::PlateModel plate(pp);
  const fem::TopFaceModes reduced = plate.top_face_modes(pp.frequency_cutoff);
  const coupling::ModalPlate modal = rung_of(reduced, plate.mass());
  const std::array<double, 2> origin = centre_of(reduced);
  const double reach = 0.04;
  const auto columns =
      coupling::damage_columns(reduced.x_vertices, reduced.y_vertices, origin, reach);
  const auto nodes =
      coupling::face_nodes_within(reduced.x_vertices, reduced.y_vertices, origin, reach);
  std::vector<double> f(modal.interface().size(), 0.0);
  for (int k = 0; k < 30; ++k) { // a disc of 5 mm off the centre, on the central cells' nodes
    const double r = 0.005 * std::sqrt((k + 0.5) / 30), a = 2.39996 * k;
    modal.interface().spread(0.002 + r * std::cos(a), -0.001 + r * std::sin(a), -100.0 / 30, f);
  }
  for (std::size_t j = 0; j < f.size(); ++j) {
    if (f[j] != 0.0) {
      ASSERT_NE(std::find(nodes.begin(), nodes.end(), j), nodes.end()) << "node " << j;
    }
  }
  plate.set_top_face_load(f);
  plate.solver().solve_static();
  const auto own = plate.solver().damage_stresses(columns);
  fem::ModalStressBasis basis = plate.modal_stress_basis(pp.frequency_cutoff, columns, nodes);
  coupling::match_modes(basis, modal);
  EXPECT_EQ(plate.solver().damage_stresses(columns), own);
  std::vector<double> q(modal.modes(), 0.0);
  for (std::size_t m = 0; m < q.size(); ++m) {
    for (std::size_t j = 0; j < f.size(); ++j)
      q[m] += modal.shape(m, j) * f[j];
    q[m] /= modal.omega(m) * modal.omega(m);
  }
  const auto summed = coupling::modal_stresses(basis, q, f);
  double largest = 0, worst = 0;
  ASSERT_EQ(summed.size(), own.size());
  for (std::size_t c = 0; c < own.size(); ++c)
    for (std::size_t d = 0; d < own[c].size(); ++d)
      for (int k = 0; k < 6; ++k) {
        largest = std::max(largest, std::abs(own[c][d][k]));
        worst = std::max(worst, std::abs(summed[c][d][k] - own[c][d][k]));
      }
  if (fem::process_rank() == 0)
    std::cout << nodes.size() << " nodes, " << columns.size() << " columns: largest stress "
              << largest << " Pa, the basis's sum off by " << worst << " Pa\n";
  EXPECT_GT(largest, 0.0);
  EXPECT_LE(worst, 1e-9 * largest);
}

TEST(PlateModal, ACachedStressBasisIsReadBackExactlyAndADamagedOrForeignOneIsMadeAnew) {
  // The basis's file gives back its numbers, or is made anew when damaged; one whose modes are
  // not the rung's is made anew too, and a rung whose modes no plate gives is refused.
  namespace fs = std::filesystem;
  coupling::ModalDamagePlate where;
  where.parameters = coarse_laminate();
  where.text = "the plate's text " + std::to_string(::getpid());
  where.cache_directory = "/tmp/softimpact_stress_cache_" + std::to_string(::getpid());
  fs::remove_all(where.cache_directory);
  fem::TopFaceModes reduced;
  {
    fem::PlateModel plate(where.parameters);
    reduced = plate.top_face_modes(where.parameters.frequency_cutoff);
  }
  where.x_vertices = reduced.x_vertices;
  where.y_vertices = reduced.y_vertices;
  where.origin = centre_of(reduced);
  const coupling::ModalPlate body = rung_of(reduced, 1.0);
  const auto columns =
      coupling::damage_columns(where.x_vertices, where.y_vertices, where.origin, 0.015);
  const auto nodes =
      coupling::face_nodes_within(where.x_vertices, where.y_vertices, where.origin, 0.015);
  std::string note;
  const fem::ModalStressBasis made =
      coupling::modal_stress_basis(where, body, columns, nodes, note);
  EXPECT_NE(note.find("cached"), std::string::npos) << note;
  const auto same = [&](const fem::ModalStressBasis& b) {
    return b.omega == made.omega && b.shape == made.shape && b.columns == made.columns &&
           b.nodes == made.nodes && b.depths == made.depths && b.mode == made.mode &&
           b.residual == made.residual;
  };
  EXPECT_TRUE(same(coupling::modal_stress_basis(where, body, columns, nodes, note)));
  EXPECT_NE(note.find("read"), std::string::npos) << note;
  ASSERT_EQ(std::distance(fs::directory_iterator(where.cache_directory), fs::directory_iterator()),
            1);
  const fs::path file = fs::directory_iterator(where.cache_directory)->path();
  {
    std::fstream bytes(file, std::ios::in | std::ios::out | std::ios::binary);
    bytes.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
    bytes.put('\x5a'); // one byte of the numbers changed
  }
  EXPECT_TRUE(same(coupling::modal_stress_basis(where, body, columns, nodes, note)));
  EXPECT_EQ(note.find("read"), std::string::npos) << note;
  // A rung whose first mode is another: the file is refused, and so is the basis made anew.
  fem::TopFaceModes another = reduced;
  another.omega[0] *= 1.01;
  const coupling::ModalPlate other = rung_of(another, 1.0);
  EXPECT_THROW(coupling::modal_stress_basis(where, other, columns, nodes, note),
               std::runtime_error);
  EXPECT_TRUE(same(coupling::modal_stress_basis(where, body, columns, nodes, note)));
  EXPECT_NE(note.find("read"), std::string::npos) << note;
  fs::remove_all(where.cache_directory);
}

TEST(PlateModalStress, ABasisTakesTheRungsModesSignsAndRefusesAnotherSolvesModes) {
  // Two solves of a plate may give a mode either sign: the basis's stresses follow the rung's
  // sign; a mode of another frequency or shape is refused, never summed.
  const std::vector<double> v = {0.0, 0.5, 1.0};
  const coupling::InterfaceMesh face = coupling::centred_face(v, v); // 5 x 5 nodes
  const std::size_t n = face.size();
  std::vector<std::vector<double>> shape(2, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    shape[0][i] = 1.0 + 0.1 * static_cast<double>(i);
    shape[1][i] = std::sin(0.7 * static_cast<double>(i));
  }
  const coupling::ModalPlate body(face, {100.0, 250.0}, shape, std::vector<double>(n * n, 0.0),
                                  1.0);
  fem::ModalStressBasis b;
  b.omega = {100.0, 250.0};
  b.shape = shape;
  for (double& s : b.shape[1])
    s = -s;
  b.mode = {{fem::PlyStress{{1, 2, 3, 4, 5, 6}}}, {fem::PlyStress{{1, 2, 3, 4, 5, 6}}}};
  fem::ModalStressBasis other = b;
  coupling::match_modes(b, body);
  EXPECT_EQ(b.shape, shape);
  EXPECT_EQ(b.mode[0][0], (fem::PlyStress{{1, 2, 3, 4, 5, 6}}));
  EXPECT_EQ(b.mode[1][0], (fem::PlyStress{{-1, -2, -3, -4, -5, -6}}));
  other.omega[1] *= 1.001;
  EXPECT_THROW(coupling::match_modes(other, body), std::runtime_error);
  other.omega[1] = 250.0;
  other.shape[0][3] += 0.01;
  EXPECT_THROW(coupling::match_modes(other, body), std::runtime_error);
}

TEST(PlateModal, CachedReductionIsReadBackExactlyAndAnEditedOneIsMadeAnew) {
  // The cache must give back the very numbers it was given, and never a file that was
  // edited or cut short: those are made anew and replaced.
  namespace fs = std::filesystem;
  const fem::PlateParameters pp = small_coupon();
  const std::string text = "the plate's parameter text " + std::to_string(::getpid());
  const std::string dir = "/tmp/softimpact_reduction_cache_" + std::to_string(::getpid());
  fs::remove_all(dir);
  std::string note;
  const fem::TopFaceModes made = coupling::obtain_reduction(pp, text, dir, note);
  EXPECT_NE(note.find("cached"), std::string::npos) << note;
  auto same = [&](const fem::TopFaceModes& m) {
    return m.omega == made.omega && m.shape == made.shape && m.flexibility == made.flexibility &&
           m.x_vertices == made.x_vertices && m.y_vertices == made.y_vertices &&
           m.mass == made.mass;
  };
  EXPECT_TRUE(same(coupling::obtain_reduction(pp, text, dir, note)));
  EXPECT_NE(note.find("read"), std::string::npos) << note;
  ASSERT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  const fs::path file = fs::directory_iterator(dir)->path();
  const auto size = fs::file_size(file);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x5a'); // one byte of the numbers changed
  }
  EXPECT_TRUE(same(coupling::obtain_reduction(pp, text, dir, note)));
  EXPECT_EQ(note.find("read"), std::string::npos) << note;
  fs::resize_file(file, size / 3); // cut short
  EXPECT_TRUE(same(coupling::obtain_reduction(pp, text, dir, note)));
  EXPECT_EQ(note.find("read"), std::string::npos) << note;
  EXPECT_TRUE(same(coupling::obtain_reduction(pp, text, dir, note))); // replaced: read again
  EXPECT_NE(note.find("read"), std::string::npos) << note;
  {
    // A size in the body edited to ask for 80 GB: refused before anything is allocated.
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    std::string line;
    for (int header = 0; header < 3; ++header) // format, key, sum (dem/checked_file.h)
      std::getline(f, line);
    const std::uint64_t nodes = 99999;
    f.seekp(f.tellg() + std::streamoff(2 * sizeof nodes));
    f.write(reinterpret_cast<const char*>(&nodes), sizeof nodes);
  }
  EXPECT_TRUE(same(coupling::obtain_reduction(pp, text, dir, note)));
  EXPECT_EQ(note.find("read"), std::string::npos) << note;
  // Another plate text is another key: never the first plate's numbers.
  coupling::obtain_reduction(pp, text + " changed", dir, note);
  EXPECT_EQ(note.find("read"), std::string::npos) << note;
  fs::remove_all(dir);
}
