#pragma once
// Whether a finished pipeline run is a result or a failure (issue 11 item 4, as for `a3syn
// fit` in optim/fit_check.h): every stage can finish and still leave a useless pose. Caught:
// parameters that are not finite, and a global scale that collapsed or blew up against the
// placement the object was dropped with (wrong matches in every kept view pull the object
// smaller or larger, since no pose can fit them). A stage-2 round that kept no view is not a
// failure: it is a status of its own and keeps the pose it had.
#include <string>
#include <vector>

#include "a3syn/pipeline/pipeline.h"

namespace a3syn {

struct ResultCheckOptions {
  //! Final scale / placement scale beyond this factor (either way) is a collapse (the same
  //! factor as FitCheckOptions::max_scale_change).
  double max_scale_change = 10.0;
};

//! One sentence per problem (empty: the run is a result); each says what was measured.
std::vector<std::string> result_problems(const PreparedScene& job, const PipelineResult& result,
                                         const ResultCheckOptions& options = {});

}  // namespace a3syn
