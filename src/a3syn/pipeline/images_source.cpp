#include "a3syn/pipeline/images_source.h"

#include "a3syn/core/errors.h"
#include "a3syn/core/png_io.h"

namespace a3syn {
namespace fs = std::filesystem;

namespace {

//! stage1 / stage2_r<round + 1>_v<k>: the stem the pipeline's view files share (pipeline.cpp).
std::string stem(const ProposalRequest& r, std::size_t k) {
  if (r.stage == 1) return "stage1";
  return "stage2_r" + std::to_string(r.round + 1) + "_v" + std::to_string(k);
}

}  // namespace

std::string view_render_name(const ProposalRequest& r, std::size_t k) {
  return "views/" + stem(r, k) + "_render.png";
}

std::string proposal_image_name(const ProposalRequest& r, std::size_t k) {
  std::string n = stem(r, k) + "_proposal";
  if (r.stage == 1 && r.proposal > 0) n += "_" + std::to_string(r.proposal);
  if (r.stage != 1 && r.attempt > 0) n += "_a" + std::to_string(r.attempt);
  return n + ".png";
}

ImagesProposalSource::ImagesProposalSource(fs::path dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw InvalidInput("--proposals images needs a folder: --proposals images DIR");
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InvalidInput("--proposals images " + dir_.string() + ": not a folder");
}

std::vector<Proposal> ImagesProposalSource::propose(const ProposalRequest& r) {
  std::vector<ProposalsPending::File> files;
  bool missing = false;
  for (std::size_t k = 0; k < r.views.size(); ++k) {
    const fs::path p = dir_ / proposal_image_name(r, k);
    files.push_back({view_render_name(r, k), p});
    missing = missing || !fs::is_regular_file(p);
  }
  if (missing) {
    std::string what =
        "waiting for " + std::to_string(files.size()) + " proposal image(s) in " + dir_.string() +
        " (" +
        (r.stage == 1 ? std::string("stage 1") : "stage 2 round " + std::to_string(r.round + 1)) +
        ")";
    throw ProposalsPending(what, files);
  }
  Proposal p;
  p.seed = r.seeds.empty() ? 0 : r.seeds[0];
  for (std::size_t k = 0; k < r.views.size(); ++k) {
    Image im = to_rgb(read_png(files[k].proposal));
    const Image& view = r.views[k].render;
    if (im.width != view.width || im.height != view.height)
      throw InvalidInput(files[k].proposal.string() + ": " + std::to_string(im.width) + "x" +
                         std::to_string(im.height) + ", the view " + files[k].view + " is " +
                         std::to_string(view.width) + "x" + std::to_string(view.height) +
                         " (make the image at the view's size)");
    p.images.push_back(std::move(im));
  }
  p.note = "images from " + dir_.string();
  p.info = {{"source", "images"}};
  nlohmann::json names = nlohmann::json::array();
  for (const ProposalsPending::File& f : files) names.push_back(f.proposal.filename().string());
  p.info["files"] = names;
  std::vector<Proposal> out;
  for (std::uint64_t seed : r.seeds) {
    out.push_back(p);
    out.back().seed = seed;
  }
  if (out.empty()) out.push_back(p);
  return out;
}

}  // namespace a3syn
