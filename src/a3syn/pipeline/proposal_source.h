#pragma once
// Where the pipeline's proposal images come from (DESIGN.md 2): given the views' cameras, the
// current pose's renders and masks, the prompt, the denoise strength and the seeds, a source
// answers one proposal per seed, each with an image per view. Sources that render the object
// themselves (clip, oracle) also say exactly where every vertex lands in each image, which
// the exact `ids` correspondence reads; generative ones (an Inpainter) leave that empty.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "a3syn/core/camera.h"
#include "a3syn/core/image.h"

namespace a3syn {

struct ProposalView {
  Camera camera;
  Image render;  //!< RGB, the current pose in the scene
  Image mask;    //!< one channel, 255 = repaint (stage 1: the dilated object mask)
};

struct ProposalRequest {
  int stage = 1;    //!< 1 or 2
  int round = 0;    //!< stage-2 round, 0 in stage 1
  int attempt = 0;  //!< 0 first, then one more for each re-proposal of this stage or round
  std::vector<ProposalView> views;  //!< stage 1: one; stage 2: four
  std::string prompt;
  double strength = 1.0;             //!< 1 in stage 1, gamma in stage 2
  std::vector<std::uint64_t> seeds;  //!< one proposal per seed
  //! Running number of the first seed's proposal in this stage (stage 1: attempt * N + i).
  int proposal = 0;
};

//! Where the vertices of the proposed object are in one view: pixel and whether the proposal
//! shows it (not hidden by the scene or the object itself).
struct VertexPixels {
  std::vector<Vec2> pixel;            //!< #V
  std::vector<std::uint8_t> visible;  //!< #V
};

struct Proposal {
  std::uint64_t seed = 0;
  std::vector<Image> images;           //!< one RGB image per requested view
  std::vector<VertexPixels> vertices;  //!< one per view for rendering sources, else empty
  std::string note;                    //!< what the source did, for logs and the report
  nlohmann::json info;                 //!< source-specific record (saved with the stage)
};

//! Thrown by a source whose images are made outside the program (`images`) when they are not
//! there yet: the run stops with its finished stages and views kept, and resumes when rerun.
//! The command line exits with status 4.
class ProposalsPending : public std::runtime_error {
 public:
  struct File {
    std::string view;                //!< the view's render, relative to the run's folder
    std::filesystem::path proposal;  //!< the image awaited for it
  };
  ProposalsPending(const std::string& what, std::vector<File> files)
      : std::runtime_error(what), files_(std::move(files)) {}
  const std::vector<File>& files() const { return files_; }

 private:
  std::vector<File> files_;
};

class ProposalSource {
 public:
  virtual ~ProposalSource() = default;
  virtual std::string name() const = 0;
  //! Settings for result.json (no secrets).
  virtual nlohmann::json settings() const = 0;
  //! One proposal per seed. BackendError when a model fails.
  virtual std::vector<Proposal> propose(const ProposalRequest& request) = 0;
  //! The pipeline kept the proposal with this info (also called on resume); a source whose
  //! later stages depend on that choice remembers it.
  virtual void accept(const nlohmann::json& info) { (void)info; }
  //! Whether another seed gives another image without anyone's work. False for a source
  //! whose images a person makes (`images`): Stage1Config::candidates then asks for no more
  //! than the first usable one.
  virtual bool makes_more() const { return true; }
};

}  // namespace a3syn
