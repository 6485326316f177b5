#pragma once
// The paper's impact run (section 3): the bag starts at v0 = -|v0| z with its centre at
// h0 = R + gap, the explicit loop advances the DEM impactor against a Target, and the run
// stops once the target has felt no force for a while after contact began, or at a step cap.
#include "coupling/load_map.h"
#include "coupling/target.h"
#include "coupling/window_average.h"
#include "dem/stability.h"
#include "dem/system.h"

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace softimpact::coupling {

struct ImpactParameters {
  double speed = 0.02;               // |v0|, in r_moy / T_c
  double gap = 3.0;                  // h0 = R + gap, in r_moy
  double dt = 0.1;                   // in T_c
  double window = 100.0;             // Delta T of the force average, in T_c
  double stop_after_release = 200.0; // Delta T_arret, in T_c
  // 0: the paper's rule, stop once the target felt no force at all for Delta T_arret. f > 0:
  // also stop once every window of a span Delta T_arret carried at most f times the peak
  // window so far, in absolute value (grains that linger on the target, at a thousandth of the
  // peak, would keep a run going for tens of thousands of steps after the load is over).
  double stop_force_fraction = 0.0;
  long max_steps = 500000;
  bool allow_unstable_dt = false; // run even if dt exceeds the estimated critical step
  // Past ledger_warning of the ledger's error |total - E0| / E_incident (ledger_error) the run
  // warns (once, and in its results); past ledger_limit of |total - E0| / max(E_incident, E0)
  // it stops as diverged.
  double ledger_warning = 0.01;
  double ledger_limit = 0.1;
  long check_every = 100; // steps between blow-up checks and ledger samples
};

// Energy ledger at one instant: kinetic + elastic (contacts, joints, target contacts)
// + dissipated + the target's own kinetic and strain energy must stay equal to the initial
// total. target_work is what the target's loads did on it (its energy's source).
struct LedgerSample {
  double t, kinetic, contact_elastic, joint_elastic, target_elastic, dissipated;
  double target_kinetic = 0, target_strain = 0, target_work = 0;
  double total() const {
    return kinetic + contact_elastic + joint_elastic + target_elastic + dissipated +
           target_kinetic + target_strain;
  }
};

// The dissipated energy: the dashpots' power integrated by the trapezoid, plus the event
// corrections' work.
class DissipationIntegral {
public:
  explicit DissipationIntegral(double power) : power_(power) {}
  void add(double dt, double next_power, double event_work) {
    value_ += 0.5 * dt * (power_ + next_power) + event_work;
    power_ = next_power;
  }
  double value() const { return value_; }
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);

private:
  double power_, value_ = 0;
};

enum class StopReason { released, unloaded, max_steps };

// When a run has seen all it needs: the paper's rule (no target force for Delta T_arret after
// the last contact) and, with a stop fraction f > 0, whole windows at most f times the peak
// window for as long.
class StopRule {
public:
  StopRule(const ImpactParameters& p, long per_window, double window);
  // After step n (time t): true once the run may stop, with the reason in `why`.
  bool done(long n, double t, const WindowAverage& windows, double first_contact,
            double last_contact, StopReason& why);
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);

private:
  double stop_after_, fraction_;
  long per_window_, quiet_needed_, quiet_ = 0;
  double peak_window_ = 0;
};

struct ImpactResult {
  double total_mass = 0, incident_energy = 0;
  std::vector<double> window_time, window_force; // F(t_k), t_k from the start of the run
  double peak_force = 0;
  double peak_time = 0; // t_k of the peak window
  double t_max = 0;     // peak_time - first contact
  double first_contact = -1, last_contact = -1;
  double contact_time = 0;     // last_contact - first_contact
  double impulse = 0;          // sum of dt F_n
  double target_impulse = 0;   // what the target took by its own account (NaN: rigid, none)
  double momentum_change = 0;  // M_T (v_z,after - v_z,before) of the impactor
  double rebound_velocity = 0; // centre-of-mass v_z at the end (> 0: away from the target)
  long steps = 0;
  double wall_seconds = 0;
  double particle_steps_per_second = 0;
  double ledger_max_error = 0; // max |total - E0| / E_incident over the samples (E0 at rest)
  std::vector<LedgerSample> ledger;
  std::vector<double> step_force; // F_n of every step (n = 0..steps)
  dem::StabilityEstimate stability;
  StopReason stop = StopReason::max_steps;
  std::size_t neighbor_rebuilds = 0;
  std::size_t memory_bytes = 0;
};

// Thrown when a run diverges; says where and suggests why.
struct BlowUpError : dem::Diverged {
  using dem::Diverged::Diverged;
};

struct Progress {
  long step;
  double t;
  double force;
  double expected_steps; // estimate of the whole run, refined once the contact ends
};

class ImpactRun {
public:
  // bag_radius: R, to place the centre at R + gap. The system's particles are taken as
  // centred on the origin and at rest; the run places and launches them.
  ImpactRun(dem::DemSystem& system, Target& target, const ImpactParameters& p, double bag_radius);

  void set_progress(std::function<void(const Progress&)> f) { progress_ = std::move(f); }
  void set_load_map(LoadMap* map) { load_map_ = map; }
  // Called once per step after the forces (coupled targets and tests use it).
  void set_step_observer(std::function<void(long, const TargetStep&)> f) {
    observer_ = std::move(f);
  }
  // Called after every step that does not end the run, with the step: the place to save a
  // checkpoint (or stop), where the run's state is whole.
  void set_between_steps(std::function<void(long)> f) { between_steps_ = std::move(f); }
  // Called once, when the ledger's error first passes ImpactParameters::ledger_warning, with
  // the warning (ledger_drift's).
  void set_warning(std::function<void(const std::string&)> f) { warning_ = std::move(f); }

  ImpactResult run();

  // Checkpoints (coupling/run_state.cc): between steps, everything the next step reads: the
  // grains and their lists, the target's state, the windows, ledger and stop rule so far, and
  // the load map's impulses if the run has one. A run restored from it (constructed as the
  // saved one was, with the same target and map, before run()) continues from the step after
  // and gives the saved run's results bit for bit. Throws std::invalid_argument if the
  // target cannot save its state; dem::StateError if the state is not this run's.
  bool can_checkpoint() const { return target_.can_checkpoint(); }
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);

private:
  void place_and_launch();
  void start();
  void check_exchange_rate() const;
  // One step of the impactor against the target: the target's force at the step's end and
  // the event impulses of contacts that opened or closed inside it.
  struct StepLoad {
    double force = 0, event_impulse = 0;
  };
  StepLoad step(long n);
  LedgerSample sample(double t, double dissipated) const;
  // Appends a ledger sample and its error against the first sample.
  static void record(ImpactResult& r, const LedgerSample& s);
  void check(long n, double t, double e0, ImpactResult& r) const;
  void finish(ImpactResult& r, const WindowAverage& windows, double vz_before,
              double dissipated) const;
  double wall_seconds() const;
  [[noreturn]] void blow_up(long step, double t, const std::string& what) const;

  dem::DemSystem& sys_;
  Target& target_;
  ImpactParameters p_;
  double bag_radius_;
  long check_every_;
  TargetStep target_step_;
  std::function<void(const Progress&)> progress_;
  std::function<void(long, const TargetStep&)> observer_;
  std::function<void(long)> between_steps_;
  std::function<void(const std::string&)> warning_;
  LoadMap* load_map_ = nullptr;
  dem::StabilityEstimate stability_;
  // What the loop carries from step to step: the result so far, the windows, the ledger's
  // dissipation and reference, the stop rule and the last step done (a checkpoint's content).
  struct Loop {
    ImpactResult r;
    std::optional<WindowAverage> windows;
    DissipationIntegral dissipated{0};
    std::optional<StopRule> stop;
    double e0 = 0, vz_before = 0, expected = 0;
    double wall_before = 0; // seconds of the run before this process took it up
    long n = 0;
    bool started = false;
  } loop_;
  double started_at_ = 0;
};

// An ImpactResult as bits (studies keep their finished runs' results in their checkpoints).
void save_result(dem::StateWriter& w, const ImpactResult& r);
ImpactResult restore_result(dem::StateReader& r);

const char* to_string(StopReason r);

// The ledger's error of sample s: |total - E0| / E_incident, E0 the first sample's total (E0
// itself for a bag at rest, which has no incident energy).
double ledger_error(const ImpactResult& r, const LedgerSample& s);

// Empty while every ledger sample of r is within `bound` of the incident energy; otherwise a
// one-line warning: the largest error, when the first sample passed the bound, and what is
// known to make a ledger drift (docs/reliability.md).
std::string ledger_drift(const ImpactResult& r, double bound);

// Rough length of a run in steps: the approach, a contact of a few bag radii of travel, and
// the wait after release, capped by the step limit (the progress line, and the resources a
// scene asks for before it runs).
double expected_steps(const ImpactParameters& p, double bag_radius);

// Largest Delta omega of the exchange with a target that steps every n DEM steps (Delta = n dt,
// omega the fastest grain-on-target contact frequency): half the measured limit of stability.
constexpr double exchange_limit = 0.5;

} // namespace softimpact::coupling
