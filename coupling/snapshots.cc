#include "coupling/snapshots.h"

#include "coupling/result_folder.h"
#include "dem/io.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <ostream>

namespace softimpact::coupling {

namespace {

std::string numbered(const std::string& stem, std::size_t k) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%04zu", k);
  return stem + "_" + digits + ".vtu";
}

} // namespace

Snapshots::Snapshots(const std::string& dir, const Scene& s, coupling::ElasticTarget* target,
                     bool writer, const std::string& frames)
    : dir_(dir), frames_(frames.empty() ? dir + "/vtk.partial" : frames), target_(target),
      writer_(writer), time_unit_(1), window_(s.impact.window), owns_frames_(frames.empty()) {
  if (s.units.active()) {
    frame_.length = s.units.length;
    frame_.velocity = s.units.velocity();
    frame_.force = s.units.force();
    time_unit_ = s.units.time();
  }
  if (target_) {
    const std::array<double, 2> o = target_->body().face_origin();
    frame_.x0 = o[0];
    frame_.y0 = o[1];
  }
  if (writer_) {
    std::error_code ec;
    if (owns_frames_)
      std::filesystem::remove_all(frames_, ec); // a killed run's
    make_directory(frames_);
  }
}

Snapshots::~Snapshots() {
  std::error_code ec;
  if (writer_ && !finished_ && owns_frames_)
    std::filesystem::remove_all(frames_, ec);
}

void Snapshots::save_state(dem::StateWriter& w) const {
  w.section("snapshots");
  w.put(times_);
  w.put<std::uint64_t>(target_files_.size());
  for (const std::string& f : target_files_)
    w.put(f);
  w.put<std::uint64_t>(damage_files_.size());
  for (const auto& files : damage_files_) {
    w.put<std::uint64_t>(files.size());
    for (const std::string& f : files)
      w.put(f);
  }
}

void Snapshots::restore_state(dem::StateReader& r) {
  r.section("snapshots");
  r.get(times_);
  const auto n = r.get<std::uint64_t>();
  if (n != times_.size())
    throw dem::StateError("the state's snapshots do not hold together");
  target_files_.assign(n, "");
  for (std::string& f : target_files_)
    r.get(f);
  damage_files_.resize(r.get<std::uint64_t>());
  if (!damage_files_.empty() && damage_files_.size() != n)
    throw dem::StateError("the state's damage frames do not hold together");
  for (auto& files : damage_files_) {
    files.resize(r.get<std::uint64_t>());
    for (std::string& f : files)
      r.get(f);
  }
}

void Snapshots::take(std::size_t k, double t, const dem::DemSystem& sys) {
  times_.push_back(t * time_unit_);
  // Collective for a distributed plate: every rank writes its piece.
  target_files_.push_back(target_ ? target_->write_snapshot(frames_, k, window_) : "");
  if (!writer_)
    return;
  if (damage_)
    damage_files_.push_back(
        damage_->write_vtu(frames_, numbered("damage_plies", k), numbered("damage_interfaces", k)));
  dem::write_atomically(frames_ + "/" + numbered("grains", k), [&](std::ostream& o) {
    dem::write_vtu(o, sys.particles, sys.joints, frame_);
  });
}

void Snapshots::finish(const coupling::LoadMap& map) {
  if (!writer_)
    return;
  for (std::size_t k = 0; k < times_.size() && k < map.windows(); ++k)
    dem::write_atomically(frames_ + "/" + numbered("load", k),
                          [&](std::ostream& o) { map.write_grid_vtu(o, k, frame_); });
  namespace fs = std::filesystem;
  // A frame whose write a kill cut short left its temporary (dem::write_atomically's name)
  // beside the whole ones: the series takes whole frames only.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(frames_, ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      fs::remove(e.path(), ec);
  fs::remove(dir_ + "/impact.pvd");
  fs::remove_all(dir_ + "/vtk");
  if (owns_frames_)
    fs::rename(frames_, dir_ + "/vtk");
  else // a checkpoint's frames stay there until the command has its result
    fs::copy(frames_, dir_ + "/vtk",
             fs::copy_options::recursive | fs::copy_options::create_hard_links);
  finished_ = true;
  dem::write_atomically(dir_ + "/impact.pvd", [&](std::ostream& o) {
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
      << "<Collection>\n"
      << std::setprecision(10);
    for (std::size_t k = 0; k < times_.size(); ++k) {
      auto entry = [&](int part, const std::string& file) {
        o << "  <DataSet timestep=\"" << times_[k] << "\" part=\"" << part << "\" file=\"vtk/"
          << file << "\"/>\n";
      };
      entry(0, numbered("grains", k));
      if (k < map.windows())
        entry(1, numbered("load", k));
      if (!target_files_[k].empty())
        entry(2, target_files_[k]);
      if (k < damage_files_.size())
        for (std::size_t f = 0; f < damage_files_[k].size(); ++f)
          entry(3 + static_cast<int>(f), damage_files_[k][f]);
    }
    o << "</Collection>\n</VTKFile>\n";
  });
}

} // namespace softimpact::coupling
