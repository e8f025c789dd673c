#pragma once
// The learned parts of DESIGN.md 2 behind small interfaces, so the pipeline never knows
// which one runs: an Inpainter (image + mask + prompt + strength + seed -> images), a
// Verifier (image + prompt -> accept / reject) and a ClipScorer (images + prompt -> CLIP
// scores; the feature extractor's interface is corr/feature_map.h). Implementations live in
// src/a3syn/backends/ (HTTP clients, offline ones) and are handed in from the command line.
// Failures of a server or model are BackendError (endpoint + status); a rejected image is a normal
// answer.
#include <cstdint>
#include <string>
#include <vector>

#include "a3syn/core/image.h"

namespace a3syn {

struct InpaintRequest {
  int stage = 1;  //!< 1: inpainting of the masked object; 2: partial denoising of a 2x2 tile
  int round = 0;  //!< stage-2 round (0, 1, 2); 0 in stage 1
  Image image;    //!< RGB, the render the model starts from
  Image mask;     //!< one channel, same size, 255 = repaint (white = repaint on the wire too)
  std::string prompt;
  double denoise = 1.0;  //!< 1 for stage 1; gamma (0.8 -> 0.6) in stage 2
  std::uint64_t seed = 0;
  int count = 1;  //!< images wanted, seeds seed, seed + 1, ...
};

class Inpainter {
 public:
  virtual ~Inpainter() = default;
  //! Backend name and its settings in one line, for result.json and progress output.
  virtual std::string describe() const = 0;
  //! `count` RGB images of the request's size. BackendError when the model fails.
  virtual std::vector<Image> inpaint(const InpaintRequest& request) = 0;
};

struct Verdict {
  bool valid = false;
  std::string reason;  //!< the model's words or the parse problem, for the log
};

class Verifier {
 public:
  virtual ~Verifier() = default;
  virtual std::string describe() const = 0;
  //! Whether the object's posture and its interaction with the scene match the prompt.
  virtual Verdict verify(const Image& image, const std::string& prompt) = 0;
};

//! The CLIP score (DESIGN.md 5): cosine of an image's and the prompt's CLIP embeddings.
class ClipScorer {
 public:
  virtual ~ClipScorer() = default;
  virtual std::string describe() const = 0;
  //! One cosine per image, in order.
  virtual std::vector<double> score(const std::vector<Image>& images,
                                    const std::string& prompt) = 0;
};

}  // namespace a3syn
