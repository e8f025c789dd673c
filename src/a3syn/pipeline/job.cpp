#include "a3syn/pipeline/job.h"

#include <chrono>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/pipeline/clip_score.h"
#include "a3syn/pipeline/result_check.h"

namespace a3syn {

namespace {
JobOutcome run_in(RunDirectory& dir, const JobRequest& req, const PipelineOptions& o,
                  const ServicesFactory& make_services,
                  const std::function<void(int, const std::string&)>& log);

//! WAITING.txt in the run folder: what to make and where; returns the one-line message.
std::string write_waiting(const RunDirectory& dir, const ProposalsPending& e) {
  const std::filesystem::path file = dir.work() / "WAITING.txt";
  std::string text = "a3syn is " + std::string(e.what()) +
                     ".\nMake one image per view, the size of its render, and save it under the "
                     "name on the right:\n\n";
  for (const ProposalsPending::File& f : e.files())
    text += "  " + (dir.work() / f.view).string() + "  ->  " + f.proposal.string() +
            (std::filesystem::is_regular_file(f.proposal) ? "  (there)" : "") + "\n";
  text +=
      "\nThen run the same command again (add --resume to insist on going on with this run);\n"
      "finished stages are kept.\n";
  write_file_atomic(file, text);
  return std::string(e.what()) + "; the list is in " + file.string() +
         " (rerun the same command with --resume when they are there)";
}
}  // namespace

JobOutcome run_job(const JobRequest& req, const PipelineOptions& o,
                   const ServicesFactory& make_services,
                   const std::function<void(int, const std::string&)>& log) {
  if (!req.asset || !req.scene) throw InvalidInput("run_job needs an asset and a scene");
  const std::string key =
      stable_hash(req.key + "\n" + req.description.prompt + "\n" + options_json(o).dump() + "\n" +
                  req.description.placement.dump() + "\n" + req.description.backends.dump());
  if (req.resume && !has_resumable_run(req.out, key))
    throw InvalidInput("--resume: no interrupted run of these inputs and options beside -o " +
                       req.out.string() +
                       " (it finished, was started with other inputs, or never ran); run "
                       "without --resume to start one");
  RunDirectory dir(req.out, key);
  if (log && dir.resumable() > 0)
    log(0, "resuming: " + std::to_string(dir.resumable()) + " finished stage(s) in " +
               dir.work().string());
  try {
    return run_in(dir, req, o, make_services, log);
  } catch (const ProposalsPending& e) {
    throw ProposalsPending(write_waiting(dir, e), e.files());
  } catch (...) {
    dir.discard_if_empty();
    throw;
  }
}

namespace {

JobOutcome run_in(RunDirectory& dir, const JobRequest& req, const PipelineOptions& o,
                  const ServicesFactory& make_services,
                  const std::function<void(int, const std::string&)>& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const PreparedScene job = prepare_scene(*req.asset, *req.scene, req.placement, o);
  if (log)
    log(0, "scene SDF around the object: " + std::to_string(job.sdf.grid().dims.x()) +
               "^3 points, " + std::to_string(job.seconds).substr(0, 5) + " s");
  PipelineServices svc = make_services(job, dir.cache_dir());
  svc.store = &dir;
  if (!svc.log) svc.log = log;
  JobOutcome out;
  out.resumed_stages = dir.resumable();
  out.result = run_pipeline(job, req.description.prompt, svc, o);
  out.result.problems = result_problems(job, out.result);
  if (svc.clip) {
    out.result.clip_score = clip_score(*svc.clip, out.result, job, req.description.prompt, o);
    if (log) log(0, "CLIP score " + out.result.clip_score["mean"].dump() + " (mean over views)");
  }
  JobDescription d = req.description;
  if (!svc.description.is_null()) d.backends = svc.description;
  d.seconds["sdf"] = job.seconds;
  d.seconds["geometry_and_proposals"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  d.options = options_json(o);
  std::error_code ec;
  std::filesystem::remove(dir.work() / "WAITING.txt", ec);  // what it waited for came
  write_outputs(dir.work(), out.result, job, d, o, req.report);
  dir.commit();
  out.out = req.out;
  out.report = req.out / "report.html";
  return out;
}

}  // namespace

}  // namespace a3syn
