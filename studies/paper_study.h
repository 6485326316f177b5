#pragma once
// The paper study (`softimpact paper`): the tests of Table 1 on one bag, side by side, with
// their files, the paper's figures and a report that checks the paper's seven statements
// (docs/model.md section 7) against the runs; over several bags, one study per bag and the
// statements' verdicts counted over them (studies/paper_ensemble.h).
#include "coupling/checkpoints.h"
#include "coupling/resources.h"
#include "coupling/run_files.h"
#include "coupling/scene.h"
#include "studies/statements.h"

#include <map>
#include <string>
#include <vector>

namespace softimpact::studies {

// Shape measures of one force history, read off the windowed curve.
struct Shape {
  double pulse = 0; // first contact to the end of the last window above 2 % of the peak
  int maxima = 0;   // local maxima above 2 % of the peak: the oscillations
};
Shape shape_of(const coupling::ImpactResult& r);

// How a run ended, as the report and the ensemble print it.
std::string stop_label(const coupling::ImpactResult& r);

// One study's results: each test's summary row and shape.
struct PaperStudy {
  std::map<int, coupling::SummaryRow> rows;
  std::map<int, Shape> shapes;
};

// What the statements read of each test.
std::map<int, TestMeasures> measures_of(const PaperStudy& study);

// The tests on the scene's bag, `jobs` at a time, with their files, figures and report in
// `out` (a result folder: whole or not at all). Finished tests are kept in `saves` under
// `name`test<N> (and taken from there when the command resumes).
PaperStudy run_paper_study(const coupling::Scene& base, const std::vector<int>& tests, int jobs,
                           const std::string& out, const coupling::Checkpoints& saves,
                           const std::string& name);

// Every seed's cube (if not cached) and tests: what the study asks of the machine.
std::vector<coupling::RunDemand> paper_demand(const coupling::Scene& base,
                                              const std::vector<int>& tests,
                                              const std::vector<int>& seeds);

} // namespace softimpact::studies
