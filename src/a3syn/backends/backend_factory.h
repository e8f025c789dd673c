#pragma once
// The one place that turns a backend name and a BackendConfig into an Inpainter or a Verifier
// (DESIGN.md 2), and wraps either in the record/replay cache. The apps hand the results to the
// pipeline; nothing here contacts a server until the first request.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "a3syn/backends/backend_config.h"
#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

//! "comfyui" or "sdapi". InvalidInput for an unknown name or a missing setting (naming the
//! flag and config key to set), or an unreadable / malformed graph template.
std::unique_ptr<Inpainter> make_inpainter(const std::string& name, const BackendConfig& config);

//! "openai", "ask" (asks y/n on the terminal; InvalidInput when standard input is not one) or
//! "none" (accepts everything).
std::unique_ptr<Verifier> make_verifier(const std::string& name, const BackendConfig& config);

//! Names make_inpainter / make_verifier accept, in listing order.
std::vector<std::string> inpainter_names();
std::vector<std::string> verifier_names();

//! Record/replay: every request is keyed by a SHA-256 of what changes its answer (the
//! backend's describe(), the images, mask, prompt, seed, denoise, count, stage); a known key
//! replays the stored answer without calling `inner`, a new one calls it and stores the
//! answer atomically under `dir`. Failures are not stored.
std::unique_ptr<Inpainter> with_cache(std::unique_ptr<Inpainter> inner,
                                      const std::filesystem::path& dir);
std::unique_ptr<Verifier> with_cache(std::unique_ptr<Verifier> inner,
                                     const std::filesystem::path& dir);

}  // namespace a3syn
