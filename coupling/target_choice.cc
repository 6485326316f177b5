#include "coupling/target_choice.h"

#include "coupling/damage_watch.h"
#include "coupling/model_ladder.h"
#include "coupling/plate_rungs.h"
#include "coupling/rigid_plane.h"
#include "coupling/spring_mass.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

namespace {

class BuiltRigid final : public BuiltTarget {
public:
  Target& target() override { return plane_; }
  std::string describe() const override { return "rigid plane z = 0"; }

private:
  RigidPlane plane_;
};

class BuiltSpring final : public BuiltTarget {
public:
  // plate: read when a constant comes from it (null when both are given).
  BuiltSpring(const TargetChoice& c, const PhysicalScales& u, const PlateFile* plate) {
    double k = c.spring_stiffness, m = c.spring_mass;
    std::ostringstream o;
    if (k == 0 || m == 0) {
      const PlateFigures e = plate_figures(*plate, c.impact_point);
      o << "from the plate: static stiffness at the impact point " << e.stiffness
        << " N/m, first mode " << e.frequency << " Hz; ";
      if (k == 0)
        k = e.stiffness;
      if (m == 0)
        m = k / std::pow(2 * M_PI * e.frequency, 2);
    }
    o << "spring " << k << " N/m, mass " << m << " kg, coupling rate " << c.rate;
    what_ = o.str();
    body_ = std::make_unique<SpringMass>(k, m);
    target_ = std::make_unique<ElasticTarget>(*body_, u, c.rate);
  }
  Target& target() override { return *target_; }
  ElasticTarget* elastic() override { return target_.get(); }
  std::string describe() const override { return "spring mass: " + what_; }
  unsigned long degrees_of_freedom() const override { return 1; }

private:
  std::unique_ptr<SpringMass> body_;
  std::unique_ptr<ElasticTarget> target_;
  std::string what_;
};

} // namespace

const std::vector<std::string>& target_types() {
  static const std::vector<std::string> types = [] {
    std::vector<std::string> t = ladder_rungs();
    t.push_back("auto");
    return t;
  }();
  return types;
}

std::string target_types_joined(const std::string& separator) {
  std::string out;
  for (const std::string& t : target_types())
    out += (out.empty() ? "" : separator) + t;
  return out;
}

bool is_target_type(const std::string& name) {
  const auto& t = target_types();
  return std::find(t.begin(), t.end(), name) != t.end();
}

// target_types() lists the names in the enum's order: the ladder's rungs, then auto.
TargetType target_type(const std::string& name, const std::string& entry) {
  const auto& t = target_types();
  const auto at = std::find(t.begin(), t.end(), name);
  if (at == t.end())
    throw std::invalid_argument(entry + " '" + name +
                                "' is not one of: " + target_types_joined(", "));
  return static_cast<TargetType>(at - t.begin());
}

const std::string& name_of(TargetType type) {
  return target_types().at(static_cast<std::size_t>(type));
}

bool needs_plate(TargetType type) {
  return type == TargetType::modal_plate || type == TargetType::plate ||
         type == TargetType::automatic;
}

std::string plate_file_entry(const TargetChoice& c) {
  return "Target/Plate file = " + (c.plate_file.empty() ? "the default coupon" : c.plate_file);
}

bool writes_output(const TargetChoice& c) {
  return !needs_plate(c.type) || plate_rank() == 0;
}

void check_target(const TargetChoice& c) {
  if (c.type == TargetType::rigid_plane || c.plate_file.empty())
    return;
  read_plate_file(c);
}

namespace {

// A built rung behind auto's reasons.
class BuiltAuto final : public BuiltTarget {
public:
  BuiltAuto(std::unique_ptr<BuiltTarget> rung, std::string reasons)
      : rung_(std::move(rung)), reasons_(std::move(reasons)) {}
  Target& target() override { return rung_->target(); }
  ElasticTarget* elastic() override { return rung_->elastic(); }
  std::string describe() const override { return reasons_ + "\n" + rung_->describe(); }
  unsigned long degrees_of_freedom() const override { return rung_->degrees_of_freedom(); }
  long step_parts() const override { return rung_->step_parts(); }
  std::unique_ptr<DamageWatch> watch_damage(double reach) override {
    return rung_->watch_damage(reach);
  }

private:
  std::unique_ptr<BuiltTarget> rung_;
  std::string reasons_;
};

} // namespace

LadderCriteria ladder_criteria(const TargetChoice& c, const PhysicalScales& u,
                               const BagScale& bag) {
  return ladder_criteria(c, u, bag, *read_plate_file(c));
}

LadderCriteria ladder_criteria(const TargetChoice& c, const PhysicalScales& u, const BagScale& bag,
                               const PlateFile& plate) {
  const PlateFigures e = plate_figures(plate, c.impact_point);
  LadderCriteria k;
  k.impactor_mass = bag.mass * u.mass;
  k.plate_mass = e.free_mass;
  k.contact_time = expected_contact_time(bag.radius, bag.speed) * u.time();
  k.first_period = 1.0 / e.frequency;
  k.bag_stiffness = k.impactor_mass * std::pow(M_PI / k.contact_time, 2);
  k.plate_stiffness = e.stiffness;
  k.modal_cutoff = e.cutoff;
  k.rate = c.rate;
  k.impact_point = c.impact_point;
  k.contact_stiffness = u.stiffness;
  return k;
}

namespace {
// A bag wider than the plate's free span, or off its centre by more than the span leaves
// room for, would land on the clamp (or past the edge), where the plate's answer is not the
// one the scene asks about.
void check_bag_fits(const TargetChoice& c, const PhysicalScales& u, const BagScale& bag,
                    const PlateFile& plate) {
  const std::array<double, 2> span = plate_free_span(plate);
  const double radius = bag.radius * u.length;
  auto refuse = [&](const std::string& what, const std::string& allowed) {
    std::ostringstream o;
    o << what << " the plate's free span, " << span[0] * 1e3 << " x " << span[1] * 1e3 << " mm ("
      << plate_file_entry(c) << "); allowed: " << allowed;
    throw std::invalid_argument(o.str());
  };
  auto mm = [](double m) {
    std::ostringstream o;
    o << m * 1e3 << " mm";
    return o.str();
  };
  std::ostringstream bag_entry_text;
  bag_entry_text << "Impactor/Radius = " << bag.radius << " (" << mm(radius) << ")";
  const std::string bag_entry = bag_entry_text.str();
  const double half = 0.5 * std::min(span[0], span[1]);
  if (radius > half)
    refuse(bag_entry + ": the bag is wider than", "a radius up to " + mm(half));
  for (int a = 0; a < 2; ++a) {
    const double at = c.impact_point[a], room = 0.5 * span[a];
    const std::string name = std::string("Target/Impact point ") + (a == 0 ? "x" : "y");
    std::ostringstream entry;
    entry << name << " = " << at << " (" << mm(at) << ")";
    if (std::abs(at) > room)
      refuse(entry.str() + " is off", "|" + name + "| up to " + mm(room));
    if (std::abs(at) + radius > room)
      refuse(entry.str() + " with " + bag_entry + ": the bag reaches past the edge of",
             "|" + name + "| up to " + mm(room - radius) + " for this bag");
  }
}
} // namespace

namespace {

// The rung of a choice whose plate (null: none needed) was read once.
std::unique_ptr<BuiltTarget> build_rung(const TargetChoice& c, const PhysicalScales& u, double dt,
                                        const BagScale& bag, const PlateFile* plate) {
  if (plate)
    check_bag_fits(c, u, bag, *plate);
  switch (c.type) {
  case TargetType::automatic: {
    const LadderCriteria k = ladder_criteria(c, u, bag, *plate);
    const LadderChoice pick = choose_rung(k, c.tolerance);
    TargetChoice rung = c;
    rung.type = target_type(pick.rung, "auto's pick");
    return std::make_unique<BuiltAuto>(build_rung(rung, u, dt, bag, plate), describe(k, pick));
  }
  case TargetType::spring_mass:
    return std::make_unique<BuiltSpring>(c, u, plate);
  case TargetType::modal_plate:
  case TargetType::plate:
    return build_plate_rung(*plate, c, u, dt);
  case TargetType::rigid_plane:
    break;
  }
  return std::make_unique<BuiltRigid>();
}

} // namespace

std::unique_ptr<BuiltTarget> build_target(const TargetChoice& c, const PhysicalScales& u, double dt,
                                          const BagScale& bag) {
  if (c.type == TargetType::rigid_plane)
    return std::make_unique<BuiltRigid>();
  if (!u.active())
    throw std::invalid_argument("Target/Type = " + name_of(c.type) +
                                " needs the scene's physical units (Units: Length, Mass and "
                                "Stiffness > 0), which set the plate's scale");
  if (c.rate < 1)
    throw std::invalid_argument("Target/Coupling rate = " + std::to_string(c.rate) +
                                " must be >= 1");
  // The spring's constants may be given; any other target has the plate's geometry, read once
  // for everything built from it.
  const bool from_plate =
      c.type != TargetType::spring_mass || c.spring_stiffness == 0 || c.spring_mass == 0;
  const std::shared_ptr<const PlateFile> plate = from_plate ? read_plate_file(c) : nullptr;
  return build_rung(c, u, dt, bag, plate.get());
}

} // namespace softimpact::coupling
