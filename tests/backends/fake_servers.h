#pragma once
// Loopback stand-ins for the model servers of DESIGN.md 6, each a tiny deterministic "model":
// the answer is the input image with the masked pixels painted (seed & 255, 100 * denoise, 42),
// so a test can read back which image, mask, seed and denoise the server saw.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "a3syn/backends/backend_config.h"
#include "a3syn/core/base64.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/image.h"
#include "a3syn/core/png_io.h"
#include "a3syn/pipeline/model_backends.h"
#include "loopback_server.h"

namespace a3syn::test {

inline Image painted(const Image& image, const Image& mask, std::uint64_t seed, double denoise) {
  Image out = image;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (mask.at(x, y, 0) == 255) {
        out.at(x, y, 0) = static_cast<std::uint8_t>(seed & 255);
        out.at(x, y, 1) = static_cast<std::uint8_t>(std::lround(denoise * 100));
        out.at(x, y, 2) = 42;
      }
  return out;
}

//! An RGB gradient with a rectangular mask in its middle (255 = repaint).
inline InpaintRequest make_request(int width = 24, int height = 16, int stage = 1,
                                   double denoise = 1.0, std::uint64_t seed = 7, int count = 1) {
  InpaintRequest r;
  r.stage = stage;
  r.image = Image(width, height, 3);
  r.mask = Image(width, height, 1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      r.image.at(x, y, 0) = static_cast<std::uint8_t>(10 * x);
      r.image.at(x, y, 1) = static_cast<std::uint8_t>(10 * y);
      r.image.at(x, y, 2) = 200;
      r.mask.at(x, y) =
          (x >= width / 4 && x < 3 * width / 4 && y >= height / 4 && y < 3 * height / 4) ? 255 : 0;
    }
  r.prompt = "a shiba inu climbing the stairs";
  r.denoise = denoise;
  r.seed = seed;
  r.count = count;
  return r;
}

//! Short time-outs and no retries, so failure tests end quickly.
inline BackendConfig quick_config() {
  BackendConfig c;
  c.timeout_s = 2;
  c.connect_timeout_s = 1;
  c.retries = 0;
  return c;
}

//! The BackendError f throws (thrown false when it throws none).
struct CaughtError {
  bool thrown = false;
  int status = -1;
  std::string endpoint;
  std::string what;
  bool says(const std::string& text) const { return what.find(text) != std::string::npos; }
};
inline CaughtError backend_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const BackendError& e) {
    return {true, e.status(), e.endpoint(), e.what()};
  }
  return {};
}

inline std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

inline Image decode_base64_png(const std::string& text) {
  std::vector<std::uint8_t> png;
  if (!decode_base64(text, png)) throw std::runtime_error("not base64");
  return decode_png(png);
}

inline std::string png_text(const Image& image) {
  const std::vector<std::uint8_t> png = encode_png(image);
  return {png.begin(), png.end()};
}

//! Holds handlers of a "hung" server until release() (or 5 s), so time-out tests stay short
//! and the server stops promptly.
class Gate {
 public:
  void wait() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_for(lock, std::chrono::seconds(5), [this] { return open_; });
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(m_);
      open_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
};

//! ComfyUI: /upload/image, /prompt, /history/{id}, /view, /system_stats.
class FakeComfyUi {
 public:
  LoopbackServer http;
  int pending_polls = 1;  //!< polls that see an empty history before the result
  bool prompt_fails_500 = false;
  bool upload_malformed = false;
  bool never_finishes = false;
  bool execution_error = false;
  int answer_size_offset = 0;  //!< the "model" answers (w + offset) x h
  //! The "model" answers its input image unchanged (the README's smoke runs: a proposal that
  //! matches the render, so the pipeline has something sensible to fit).
  bool echo = false;
  std::atomic<int> prompts{0};

  explicit FakeComfyUi(int port = 0) {
    http.post("/upload/image", [this](const httplib::Request& req, httplib::Response& res) {
      if (upload_malformed) return res.set_content("{\"name\": ", "application/json");
      const auto file = req.get_file_value("image");
      {
        std::lock_guard<std::mutex> lock(m_);
        uploads_[file.filename] = decode_png(bytes_of(file.content));
      }
      res.set_content(
          nlohmann::json{{"name", file.filename}, {"subfolder", ""}, {"type", "input"}}.dump(),
          "application/json");
    });
    http.post("/prompt", [this](const httplib::Request& req, httplib::Response& res) {
      if (prompt_fails_500) {
        res.status = 500;
        return res.set_content("{\"error\": \"CUDA out of memory\"}", "application/json");
      }
      const nlohmann::json body = nlohmann::json::parse(req.body);
      const std::string id = "prompt-" + std::to_string(prompts++);
      std::lock_guard<std::mutex> lock(m_);
      graphs_[id] = body.at("prompt");
      polls_[id] = 0;
      res.set_content(nlohmann::json{{"prompt_id", id},
                                     {"number", prompts.load()},
                                     {"node_errors", nlohmann::json::object()}}
                          .dump(),
                      "application/json");
    });
    http.get(R"(/history/(.+))", [this](const httplib::Request& req, httplib::Response& res) {
      const std::string id = req.matches[1];
      std::lock_guard<std::mutex> lock(m_);
      if (never_finishes || polls_[id]++ < pending_polls)
        return res.set_content("{}", "application/json");
      nlohmann::json entry;
      if (execution_error) {
        entry = {{"outputs", nlohmann::json::object()},
                 {"status",
                  {{"status_str", "error"},
                   {"completed", false},
                   {"messages", nlohmann::json::array({nlohmann::json::array(
                                    {"execution_error",
                                     {{"node_type", "KSampler"},
                                      {"exception_message", "CUDA out of memory"}}})})}}}};
      } else {
        results_[id + ".png"] = run_graph(graphs_.at(id));
        entry = {{"outputs",
                  {{"9",
                    {{"images",
                      {{{"filename", id + ".png"}, {"subfolder", ""}, {"type", "output"}}}}}}}},
                 {"status",
                  {{"status_str", "success"},
                   {"completed", true},
                   {"messages", nlohmann::json::array()}}}};
      }
      res.set_content(nlohmann::json{{id, entry}}.dump(), "application/json");
    });
    http.get("/view", [this](const httplib::Request& req, httplib::Response& res) {
      std::lock_guard<std::mutex> lock(m_);
      const auto it = results_.find(req.get_param_value("filename"));
      if (it == results_.end() || req.get_param_value("type") != "output") {
        res.status = 404;
        return;
      }
      res.set_content(png_text(it->second), "image/png");
    });
    http.get("/system_stats", [](const httplib::Request&, httplib::Response& res) {
      res.set_content("{\"system\": {}}", "application/json");
    });
    http.start(port);
  }

  ~FakeComfyUi() { http.stop(); }
  std::string url() const { return http.url(); }
  nlohmann::json graph(int i) {
    std::lock_guard<std::mutex> lock(m_);
    return graphs_.at("prompt-" + std::to_string(i));
  }
  Image upload(const std::string& name) {
    std::lock_guard<std::mutex> lock(m_);
    return uploads_.at(name);
  }

  //! Node of the graph with this class_type (the first).
  static nlohmann::json node(const nlohmann::json& graph, const std::string& type) {
    for (const auto& [id, n] : graph.items())
      if (n.at("class_type") == type) return n;
    throw std::runtime_error("no " + type + " node");
  }

 private:
  Image run_graph(const nlohmann::json& graph) {
    const Image image = uploads_.at(node(graph, "LoadImage")["inputs"]["image"].get<std::string>());
    const nlohmann::json mask_node = node(graph, "LoadImageMask");
    Image mask_rgb = uploads_.at(mask_node["inputs"]["image"].get<std::string>());
    Image mask(mask_rgb.width, mask_rgb.height, 1);
    for (int y = 0; y < mask.height; ++y)
      for (int x = 0; x < mask.width; ++x) mask.at(x, y) = mask_rgb.at(x, y, 0);  // channel red
    const nlohmann::json sampler = node(graph, "KSampler")["inputs"];
    Image out = echo ? image
                     : painted(image, mask, sampler.at("seed").get<std::uint64_t>(),
                               sampler.at("denoise").get<double>());
    if (answer_size_offset != 0) out = Image(out.width + answer_size_offset, out.height, 3, 9);
    return out;
  }

  std::mutex m_;
  std::map<std::string, Image> uploads_;
  std::map<std::string, nlohmann::json> graphs_;
  std::map<std::string, int> polls_;
  std::map<std::string, Image> results_;
};

//! /sdapi/v1/img2img; seeds of a batch are seed, seed + 1, ... as in AUTOMATIC1111.
class FakeSdApi {
 public:
  LoopbackServer http;
  int status = 200;
  bool malformed = false;
  bool hang = false;
  int extra_images = 0;  //!< appended after the batch, as ControlNet's maps are
  int missing_images = 0;
  Gate gate;

  explicit FakeSdApi(int port = 0) {
    http.post("/sdapi/v1/img2img", [this](const httplib::Request& req, httplib::Response& res) {
      if (hang) gate.wait();
      if (status != 200) {
        res.status = status;
        return res.set_content("{\"detail\": \"model failed\"}", "application/json");
      }
      if (malformed) return res.set_content("<html>not json</html>", "text/html");
      const nlohmann::json body = nlohmann::json::parse(req.body);
      const Image image = decode_base64_png(body.at("init_images").at(0).get<std::string>());
      const Image mask_rgb = decode_base64_png(body.at("mask").get<std::string>());
      Image mask(mask_rgb.width, mask_rgb.height, 1);
      for (int y = 0; y < mask.height; ++y)
        for (int x = 0; x < mask.width; ++x) mask.at(x, y) = mask_rgb.at(x, y, 0);
      nlohmann::json images = nlohmann::json::array();
      const int n = body.at("batch_size").get<int>() - missing_images + extra_images;
      for (int i = 0; i < n; ++i) {
        const Image out = painted(image, mask, body.at("seed").get<std::uint64_t>() + i,
                                  body.at("denoising_strength").get<double>());
        const std::vector<std::uint8_t> png = encode_png(out);
        images.push_back(encode_base64(png.data(), png.size()));
      }
      res.set_content(nlohmann::json{{"images", images},
                                     {"parameters", nlohmann::json::object()},
                                     {"info", "{\"all_seeds\": []}"}}
                          .dump(),
                      "application/json");
    });
    http.start(port);
  }
  ~FakeSdApi() {
    gate.release();
    http.stop();
  }
  std::string url() const { return http.url(); }
};

//! An OpenAI-compatible chat endpoint answering `content` to every request.
class FakeChat {
 public:
  LoopbackServer http;
  std::string content = "{\"is_valid\": true, \"reason\": \"the dog stands on the step\"}";
  int status = 200;

  explicit FakeChat(const std::string& path = "/v1/chat/completions", int port = 0) {
    http.post(path, [this](const httplib::Request&, httplib::Response& res) {
      if (status != 200) {
        res.status = status;
        return res.set_content(
            "{\"error\": {\"message\": \"Incorrect API key provided: " + echoed_key + "\"}}",
            "application/json");
      }
      res.set_content(
          nlohmann::json{
              {"choices",
               {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}}}}}
              .dump(),
          "application/json");
    });
    http.start(port);
  }
  ~FakeChat() { http.stop(); }
  std::string echoed_key;  //!< what a 401 answer echoes back (servers do)
  std::string url() const { return http.url(); }
};

}  // namespace a3syn::test
