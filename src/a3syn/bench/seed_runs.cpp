#include "a3syn/bench/seed_runs.h"

#include <algorithm>
#include <map>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"

namespace a3syn {
namespace {

using json = nlohmann::json;

// The summary figures averaged over seeds (bench_summary's names).
constexpr const char* kFigures[] = {"joint_error_pct",     "joint_error_pct_median",
                                    "joint_error_pct_max", "vertex_error_pct",
                                    "non_collision",       "contact_grounded"};

}  // namespace

json seeds_document(const std::vector<std::uint64_t>& seeds, const std::vector<json>& benches) {
  if (seeds.empty() || seeds.size() != benches.size())
    throw InvalidInput("bench seeds: " + std::to_string(seeds.size()) + " seeds for " +
                       std::to_string(benches.size()) + " runs");
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw InvalidInput("bench seeds: a seed is given twice");
  const auto ids_of = [](const json& bench) {
    std::vector<std::string> ids;
    for (const json& c : bench.at("cases")) ids.push_back(c.at("id").get<std::string>());
    return ids;
  };
  const std::vector<std::string> ids = ids_of(benches[0]);
  json runs = json::array();
  std::map<std::string, std::vector<double>> per_case;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (ids_of(benches[k]) != ids)
      throw InvalidInput("bench seeds: seed " + std::to_string(seeds[k]) +
                         " ran other cases than seed " + std::to_string(seeds[0]));
    runs.push_back({{"seed", seeds[k]},
                    {"folder", "seed-" + std::to_string(seeds[k])},
                    {"summary", benches[k].at("summary")}});
    for (const json& c : benches[k].at("cases"))
      per_case[c.at("id").get<std::string>()].push_back(c.at("joint_error_pct").get<double>());
  }
  const auto n = static_cast<double>(seeds.size());
  json summary = {{"seeds", seeds.size()}, {"cases", ids.size()}};
  for (const char* f : kFigures) {
    double sum = 0;
    for (const json& b : benches) sum += b.at("summary").at(f).get<double>();
    summary[std::string(f) + "_mean"] = sum / n;
  }
  std::vector<double> means;
  means.reserve(benches.size());
  for (const json& b : benches)
    means.push_back(b.at("summary").at("joint_error_pct").get<double>());
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  summary["joint_error_pct_lowest"] = *lo;
  summary["joint_error_pct_highest"] = *hi;
  json cases = json::array();
  for (const std::string& id : ids) {
    const std::vector<double>& v = per_case[id];
    double sum = 0;
    for (const double x : v) sum += x;
    cases.push_back({{"id", id}, {"joint_error_pct", v}, {"joint_error_pct_mean", sum / n}});
  }
  return {
      {"format", "a3syn-bench-seeds/1"}, {"runs", runs}, {"summary", summary}, {"cases", cases}};
}

std::string seeds_markdown(const json& doc) {
  const json& s = doc.at("summary");
  std::string md = "# a3syn bench cases, " + std::to_string(s.at("seeds").get<int>()) +
                   " seeds\n\nMean joint error over the seeds " +
                   format("%.2f", s.at("joint_error_pct_mean").get<double>()) + "% (lowest " +
                   format("%.2f", s.at("joint_error_pct_lowest").get<double>()) + "%, highest " +
                   format("%.2f", s.at("joint_error_pct_highest").get<double>()) + "%), " +
                   std::to_string(s.at("cases").get<int>()) +
                   " cases; each seed's own bench.md is in its folder.\n\n"
                   "| seed | joint error | median | worst | vertex error | non-collision | "
                   "contact grounded |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  const auto row = [](const std::string& label, const json& v, const std::string& suffix) {
    return "| " + label + " | " + format("%.2f", v.at("joint_error_pct" + suffix).get<double>()) +
           "% | " + format("%.2f", v.at("joint_error_pct_median" + suffix).get<double>()) + "% | " +
           format("%.2f", v.at("joint_error_pct_max" + suffix).get<double>()) + "% | " +
           format("%.2f", v.at("vertex_error_pct" + suffix).get<double>()) + "% | " +
           format("%.4f", v.at("non_collision" + suffix).get<double>()) + " | " +
           format("%.2f", v.at("contact_grounded" + suffix).get<double>()) + " |\n";
  };
  for (const json& r : doc.at("runs"))
    md += row(std::to_string(r.at("seed").get<std::uint64_t>()), r.at("summary"), "");
  md += row("**mean**", s, "_mean");
  md += "\n| case |";
  std::string rule = "| --- |";
  for (const json& r : doc.at("runs")) {
    md += " seed " + std::to_string(r.at("seed").get<std::uint64_t>()) + " |";
    rule += " --- |";
  }
  md += " mean |\n" + rule + " --- |\n";
  for (const json& c : doc.at("cases")) {
    md += "| " + c.at("id").get<std::string>() + " |";
    for (const json& v : c.at("joint_error_pct"))
      md += " " + format("%.2f", v.get<double>()) + " |";
    md += " " + format("%.2f", c.at("joint_error_pct_mean").get<double>()) + " |\n";
  }
  return md;
}

}  // namespace a3syn
