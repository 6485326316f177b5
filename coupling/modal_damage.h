#pragma once
// The modal rung's damage watch (docs/damage.md). Its stresses are a sum over a basis recovered
// once on the plate (fem::ModalStressBasis: each kept mode's stress, and the residual
// flexibility's answer to a unit load on each face node within the watch's reach), weighted by
// the rung's modal coordinates and the load its residual flexibility answers; the criteria are
// then the full plate's. The basis is kept on disk beside the reduction, keyed by the plate's
// text, the columns and the nodes. Links fem/ (through its deal.II-free plate_model.h).
#include "coupling/damage_watch.h"
#include "coupling/modal_plate.h"
#include "fem/plate_model.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace softimpact::coupling {

// The nodes of the top face's Q2 grid (vertices xv, yv; node j * nx + i) within reach [m] of
// origin, in the plate's frame.
std::vector<std::size_t> face_nodes_within(const std::vector<double>& xv,
                                           const std::vector<double>& yv,
                                           std::array<double, 2> origin, double reach);

// The stresses of a state on the basis's columns, [column][depth] (damage_depths): q the modal
// coordinates, load the face load the residual flexibility answers (every face node's).
std::vector<std::vector<fem::PlyStress>> modal_stresses(const fem::ModalStressBasis& b,
                                                        const std::vector<double>& q,
                                                        const std::vector<double>& load);

// The basis's modes made to be the body's: a mode's sign may differ between two solves (the
// basis's plate and the reduction's). False, with why, if a mode is not the body's up to its
// sign (another frequency, shape or face); match_modes throws std::runtime_error then.
bool same_modes(fem::ModalStressBasis& b, const ModalPlate& body, std::string& why);
void match_modes(fem::ModalStressBasis& b, const ModalPlate& body);

// Where the modal rung's plate is: its file's parameters and text (the cache's key), its top
// face's cell vertices (the reduction's), the impact point in its frame [m], the cache's folder.
struct ModalDamagePlate {
  fem::PlateParameters parameters;
  std::string text;
  std::vector<double> x_vertices, y_vertices;
  std::array<double, 2> origin;
  std::string cache_directory;
};

// The basis on those columns and nodes, matched to the body's modes: read from the cache, or
// made (collective: a plate, its modes, a solve and a recovery a node) when the file is
// missing, damaged or of modes other than the body's. note: what was done.
fem::ModalStressBasis modal_stress_basis(const ModalDamagePlate& plate, const ModalPlate& body,
                                         const std::vector<std::array<double, 2>>& columns,
                                         const std::vector<std::size_t>& nodes, std::string& note);

// The watch on the columns within reach [m] of the impact point (as the full plate's) and
// their basis.
std::unique_ptr<DamageWatch> modal_damage_watch(const ModalDamagePlate& plate,
                                                const ModalPlate& body, double reach);

} // namespace softimpact::coupling
