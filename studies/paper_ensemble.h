#pragma once
// The paper study over an ensemble of bags (`softimpact paper --seeds`): each seed draws its
// own radii and grid jitter, so its own cube and bags; one study per seed in DIR/seed<N>, then
// ensemble.csv and ensemble.md, each statement's verdict counted over the seeds and each test's
// spread. Under mpirun the seeds are spread over the ranks and rank 0 writes the ensemble.
#include "coupling/checkpoints.h"
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::studies {

struct RankJobs {
  int tests, cubes; // side by side on this rank: tests of a study, bags' cubes to compact
};

// The studies of several bags, each rank's share of the seeds (every ranks-th from its rank),
// then the ensemble from rank 0.
void run_paper_ensemble(const coupling::Scene& base, const std::vector<int>& tests,
                        const std::vector<int>& seeds, RankJobs rank_jobs, const std::string& dir,
                        const coupling::Checkpoints& saves);

} // namespace softimpact::studies
