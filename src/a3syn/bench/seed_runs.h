#pragma once
// One benchmark at several base seeds (`bench cases --seeds`). A run with features matched on
// relit images moves by one or two points of mean joint error with the seed (docs/
// benchmark.md, "The features preset, and how much one run moves"), so settings are compared
// on the mean over seeds, and the spread says how far one run is to be trusted.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace a3syn {

//! seeds.json: per seed its bench.json summary and folder; over the seeds the mean, lowest
//! and highest of the mean joint error, the means of the other summary figures, and per case
//! its joint error at each seed and their mean.
//! \param benches the bench.json documents, one per seed, of the same cases
//! InvalidInput for lists of different lengths, none, a repeated seed, or runs whose cases
//! differ.
nlohmann::json seeds_document(const std::vector<std::uint64_t>& seeds,
                              const std::vector<nlohmann::json>& benches);

//! seeds.md: a row per seed and the mean row, then the cases with one column per seed.
std::string seeds_markdown(const nlohmann::json& seeds);

}  // namespace a3syn
