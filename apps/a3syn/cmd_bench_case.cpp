// a3syn bench speed case --case FILE --root DIR [--id ID ...]: times `a3syn pose --proposals
// clip` on cases (the same run_job, writing into a temporary folder) and splits each run into
// the geometric work (scene SDF, view choice, renders of our views, correspondence, fitting,
// settling, outputs) and the model calls (the proposal source: for `clip` its search over
// clip times and yaws and its renders). Issue 10's speed line is about the first. Wall and
// process CPU seconds (all threads) of both; loading the files is reported apart. The scene
// SDF is computed lazily: bricks the clip search reads first are computed inside it, and
// that time (sdf_lazy) is counted as geometric work, not as a model call. One line per case,
// then a line per column's worst case; the last line is "seconds X", the largest geometric
// wall time over the cases.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/clip_source.h"
#include "a3syn/pipeline/correspondence.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/pipeline_presets.h"
#include "a3syn/scene/scene_mesh.h"
#include "cli_util.h"
#include "commands.h"
#include "load_object.h"

namespace a3syn::cli {
namespace {

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

//! Wall and CPU seconds spent inside a span of code, accumulated.
struct Spent {
  double wall = 0, cpu = 0;
  template <class F>
  auto time(F&& f) {
    struct Guard {
      Spent& s;
      double w0 = wall_s(), c0 = process_cpu_s();
      ~Guard() {
        s.wall += wall_s() - w0;
        s.cpu += process_cpu_s() - c0;
      }
    } g{*this};
    return f();
  }
};

//! Time spent in model calls, and the part of it that computed bricks of the scene SDF.
struct ModelSpent {
  Spent spent;
  double sdf = 0;  //!< brick seconds inside the calls (serial there, so wall = CPU)
  template <class F>
  auto time(const SceneSdf& field, F&& f) {
    struct Guard {
      ModelSpent& m;
      const SceneSdf& field;
      double s0 = field.brick_seconds();
      ~Guard() { m.sdf += field.brick_seconds() - s0; }
    } g{*this, field};
    return spent.time(std::forward<F>(f));
  }
};

//! The proposal source with the time spent in it counted (the model calls).
class TimedSource : public ProposalSource {
 public:
  TimedSource(std::unique_ptr<ProposalSource> inner, const SceneSdf& sdf, ModelSpent& spent)
      : inner_(std::move(inner)), sdf_(sdf), spent_(spent) {}
  std::string name() const override { return inner_->name(); }
  nlohmann::json settings() const override { return inner_->settings(); }
  std::vector<Proposal> propose(const ProposalRequest& r) override {
    return spent_.time(sdf_, [&] { return inner_->propose(r); });
  }
  void accept(const nlohmann::json& info) override { inner_->accept(info); }
  bool makes_more() const override { return inner_->makes_more(); }

 private:
  std::unique_ptr<ProposalSource> inner_;
  const SceneSdf& sdf_;
  ModelSpent& spent_;
};

struct CaseTimes {
  Spent load, run;
  ModelSpent model;
  nlohmann::json stages;  //!< timings.json's wall seconds
};

CaseTimes time_case(const std::filesystem::path& cases, const std::filesystem::path& root,
                    const std::string& id, const std::filesystem::path& out) {
  CaseTimes t;
  const CaseInputs c = read_case(cases, root, id);
  RiggedAsset asset;
  TriangleMesh scene;
  t.load.time([&] {
    asset = load_asset_logged(c.object);
    scene = load_scene_mesh(c.scene);
    return 0;
  });
  // A finished run there would be resumed, not timed: start afresh (only over our own output).
  if (std::filesystem::exists(out / "result.json")) std::filesystem::remove_all(out);
  JobRequest req;
  req.asset = &asset;
  req.scene = &scene;
  req.placement = c.initial;
  req.out = out;
  req.key = "bench speed case " + id;
  req.description.object = c.object.string();
  req.description.scene = c.scene.string();
  req.description.prompt = c.prompt;
  req.description.case_id = id;
  req.report.three_dir = three_js_dir();
  const PipelineOptions options = pipeline_options();  // as `pose` runs it
  IdsCorrespondence ids;
  std::unique_ptr<TimedSource> source;
  t.run.time([&] {
    return run_job(req, options, [&](const PreparedScene& job, const std::filesystem::path&) {
      ClipSourceOptions o;
      o.supersample = options.supersample;
      // The clip search (times x yaws scored on the SDF) is the backend's own work.
      std::unique_ptr<ProposalSource> clip = t.model.time(job.sdf, [&] {
        return std::make_unique<ClipProposalSource>(*job.asset, *job.scene, job.sdf, job.placement,
                                                    c.prompt, o);
      });
      source = std::make_unique<TimedSource>(std::move(clip), job.sdf, t.model);
      PipelineServices s;
      s.source = source.get();
      s.correspondence = &ids;
      s.description = {{"proposals", {{"name", "clip"}, {"settings", source->settings()}}}};
      return s;
    });
  });
  t.stages = read_json_file(out / "timings.json").at("seconds");
  return t;
}

}  // namespace

void register_bench_speed_case(CLI::App& speed) {
  struct Args {
    std::string cases, root;
    std::vector<std::string> ids;
    std::string out = "bench-speed-case";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = speed.add_subcommand(
      "case", "time `a3syn pose --proposals clip` per case: geometric work and model calls");
  cmd->add_option("--case", args->cases, "cases file (a3syn-cases/1)")->required();
  cmd->add_option("--root", args->root, "folder the case paths are relative to")->required();
  cmd->add_option("--id", args->ids, "case ids (default: every case of the file)");
  cmd->add_option("-o,--out", args->out, "scratch folder for the runs' outputs")
      ->capture_default_str();
  cmd->callback([args]() {
    std::vector<std::string> ids = args->ids;
    if (ids.empty()) {
      // Held in a local: a range-for over .at() of the temporary would read a dead object.
      const nlohmann::json file = read_json_file(args->cases);
      for (const auto& c : file.at("cases")) ids.push_back(c.at("id").get<std::string>());
    }
    std::printf("%-24s %8s %8s %8s %8s %8s %8s %8s %8s\n", "case", "geo_wall", "geo_cpu", "sdf",
                "sdf_lazy", "outputs", "model_w", "model_c", "load");
    double worst = 0, worst_cpu = 0;
    for (const std::string& id : ids) {
      const CaseTimes t = time_case(args->cases, args->root, id, args->out + "/" + id);
      const Spent& m = t.model.spent;
      const double lazy = t.model.sdf;
      const double geo = t.run.wall - m.wall + lazy, geo_cpu = t.run.cpu - m.cpu + lazy;
      worst = std::max(worst, geo);
      worst_cpu = std::max(worst_cpu, geo_cpu);
      std::printf("%-24s %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f\n", id.c_str(), geo,
                  geo_cpu, t.stages.value("sdf", 0.0), lazy, t.stages.value("outputs", 0.0),
                  m.wall - lazy, m.cpu - lazy, t.load.wall);
      std::fflush(stdout);
    }
    std::printf("worst geometric cpu_seconds %.3f\n", worst_cpu);
    std::printf("seconds %.3f\n", worst);
  });
}

}  // namespace a3syn::cli
