#pragma once
// Where the model servers are and how long to wait for them: one plain struct that the config
// file (JSON) and the command-line flags fill, read by the backend factory.
#include <filesystem>
#include <string>

namespace a3syn {

//! Every setting of the model backends. Empty URLs mean "not configured"; the factory says
//! which flag or key to set when a chosen backend needs one. CLI flags map one-to-one onto
//! these fields (apps/a3syn/backend_options.h); the config file keys are in docs/backends.md.
struct BackendConfig {
  // ComfyUI (DESIGN.md 6): server URL, e.g. http://127.0.0.1:8188; graphs empty = built-in.
  std::string comfyui_url;                     //!< --comfyui-url, comfyui.url
  std::filesystem::path comfyui_graph_stage1;  //!< --comfyui-graph-stage1, comfyui.graph_stage1
  std::filesystem::path comfyui_graph_stage2;  //!< --comfyui-graph-stage2, comfyui.graph_stage2

  // AUTOMATIC1111 / Forge / stable-diffusion.cpp server, e.g. http://127.0.0.1:7860.
  std::string sdapi_url;         //!< --sdapi-url, sdapi.url
  int sdapi_steps = 28;          //!< sdapi.steps: the paper's 28 sampling steps
  double sdapi_cfg_scale = 3.5;  //!< sdapi.cfg_scale: the paper's guidance 3.5
  std::string sdapi_model;       //!< sdapi.model: checkpoint to switch to; empty = the loaded one

  // OpenAI-compatible chat endpoint: a base URL (…/v1/chat/completions is appended) or the
  // full …/chat/completions URL. The API key is read from the named environment variable at
  // request time and never stored.
  std::string verifier_url;                         //!< --verifier-url, verifier.url
  std::string verifier_model = "gpt-4o";            //!< --verifier-model, verifier.model
  std::string verifier_key_env = "OPENAI_API_KEY";  //!< --verifier-key-env, verifier.key_env

  // TorchScript models (backends/torch_backends.h; docs/features.md says how to export them).
  std::filesystem::path feature_model;  //!< --feature-model, features.model: DINOv2 or similar
  int feature_image_size = 518;         //!< --feature-image-size, features.image_size
  int feature_patch = 14;               //!< --feature-patch, features.patch
  int feature_upsample = 1;             //!< --feature-upsample, features.upsample
  std::string torch_device = "auto";    //!< --torch-device, torch_device: auto, cpu or cuda
  std::filesystem::path clip_model;     //!< --clip-model, clip.model: encode_image + encode_text
  std::filesystem::path clip_vocab;  //!< --clip-vocab, clip.vocab: bpe_simple_vocab_16e6.txt(.gz)

  double timeout_s = 300;        //!< --backend-timeout, timeout_s: per request and per image
  double connect_timeout_s = 5;  //!< connect_timeout_s: to open a connection
  int retries = 2;               //!< --backend-retries, retries: extra tries on connection errors
  double retry_delay_s = 1;      //!< retry_delay_s: first pause between tries, doubled each time

  //! --cache, cache: record/replay directory; empty = the pipeline's default (inside -o DIR).
  std::filesystem::path cache_dir;
};

//! Reads a JSON config file over `base` (keys absent from the file keep base's values).
//! Relative paths in the file are relative to the file's directory. InvalidInput naming the
//! file and the key for an unknown key, a wrong type or an out-of-range value; IoError when
//! the file cannot be read.
BackendConfig read_backend_config(const std::filesystem::path& file, BackendConfig base = {});

}  // namespace a3syn
