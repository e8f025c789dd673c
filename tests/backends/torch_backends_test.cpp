// The TorchScript backends (backends/torch_backends.h). With libtorch: tiny models made by
// tools/make_tiny_torch_models.py at build time (Debian python3-torch) check the input
// arithmetic (resize, ImageNet normalisation, zero padding, patch grid), both output layouts,
// matching on an image pair with a known shift, and the CLIP score against Python's torch.
// Without libtorch: every entry point says how to get it.
#include "a3syn/backends/torch_backends.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>

#include "a3syn/asset/asset_edit.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/errors.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "support/run_cli.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "no error";
}

#if !A3SYN_TEST_HAVE_TORCH

TEST(TorchBackends, WithoutLibtorchPoseSaysWhatIsMissing) {
  const auto r = test::run_cli(
      "pose --object x.glb --scene y.glb --prompt p -o out "
      "--correspondence torchscript --feature-model m.pt");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto b = test::run_cli("backends");
  EXPECT_NE(b.out.find("torchscript"), std::string::npos) << b.out;
}

TEST(TorchBackends, WithoutLibtorchEveryEntryPointSaysHowToGetIt) {
  EXPECT_FALSE(torch_built());
  EXPECT_NE(torch_build_info().find("not built"), std::string::npos);
  EXPECT_NE(error_of([] { make_torchscript_extractor("m.pt"); }).find("libtorch-dev"),
            std::string::npos);
  EXPECT_NE(error_of([] { make_clip_scorer("m.pt", "v.txt.gz"); }).find("libtorch-dev"),
            std::string::npos);
}

#else

std::filesystem::path model(const std::string& name) {
  return std::filesystem::path(A3SYN_TINY_MODELS) / name;
}

#define REQUIRE_TINY_MODELS()                                                         \
  do {                                                                                \
    if (std::string(A3SYN_TINY_MODELS).empty())                                       \
      GTEST_SKIP() << "no tiny models: /usr/bin/python3 cannot import torch (Debian " \
                      "python3-torch) when the build was configured";                 \
  } while (0)

Image pattern(int side, int phase) {
  Image im(side, side, 3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int c = 0; c < 3; ++c)
        im.at(x, y, c) = static_cast<std::uint8_t>((x * 7 + y * 13 + c * 50 + phase) % 256);
  return im;
}

//! Whether this process has libtorch mapped (/proc/self/maps).
bool libtorch_mapped() {
  std::ifstream maps("/proc/self/maps");
  const std::string text{std::istreambuf_iterator<char>(maps), std::istreambuf_iterator<char>()};
  return text.find("libtorch_cpu") != std::string::npos;
}

//! Runs f in a forked child (the plugin loads once per process) and returns its exit code.
int in_child(const std::function<int()>& f) {
  const pid_t pid = fork();
  if (pid == 0) _exit(f());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

TEST(TorchBackends, LibtorchIsLoadedOnFirstUseOnly) {
  // Linked into a3syn, libtorch cost every command 0.65 s and 170 MB at start; the plugin
  // is loaded by the first TorchScript call.
  if (!std::filesystem::exists("/proc/self/maps")) GTEST_SKIP() << "no /proc on this system";
  EXPECT_EQ(in_child([] {
              if (libtorch_mapped()) return 1;
              if (torch_build_info().rfind("libtorch ", 0) != 0) return 2;
              return libtorch_mapped() ? 0 : 3;
            }),
            0)
      << "1: mapped before use, 2: the plugin did not load, 3: not mapped after";
}

TEST(TorchBackends, APluginThatDoesNotLoadIsNamed) {
  const std::filesystem::path bogus =
      std::filesystem::temp_directory_path() / ("a3syn_bogus_" + std::to_string(getpid()) + ".so");
  std::ofstream(bogus) << "not a shared object";
  EXPECT_EQ(in_child([&] {
              setenv("A3SYN_TORCH_PLUGIN", bogus.c_str(), 1);
              const std::string what = error_of([] { make_torchscript_extractor("m.pt"); });
              const bool ok =
                  what.find("cannot load the TorchScript backends") != std::string::npos &&
                  what.find(bogus.string()) != std::string::npos;
              return ok && torch_build_info().find(bogus.string()) != std::string::npos ? 0 : 1;
            }),
            0);
  std::filesystem::remove(bogus);
}

TEST(TorchBackends, BuildSaysLibtorch) {
  EXPECT_TRUE(torch_built());
  EXPECT_EQ(torch_build_info().rfind("libtorch ", 0), 0u) << torch_build_info();
}

TEST(TorchBackends, ResizeNormalisePadAndPatchGrid) {
  REQUIRE_TINY_MODELS();
  TorchFeatureOptions o;
  o.image_size = 56;
  o.patch = 14;
  auto ex = make_torchscript_extractor(model("features_pool.pt"), o);
  EXPECT_EQ(ex->name(), "torchscript");
  // 100 x 45 -> 56 x 25 (scale 0.56) -> cells 4 x 2 of 25 source pixels; the second row's
  // patches hold 11 image rows and 3 rows of padding (zero: the mean colour).
  const Image im(100, 45, 3, 0);
  Image uniform = im;
  for (int k = 0; k < 100 * 45; ++k) {
    uniform.data[3 * k] = 200;
    uniform.data[3 * k + 1] = 100;
    uniform.data[3 * k + 2] = 50;
  }
  const FeatureMap m = ex->extract(uniform, nullptr);
  ASSERT_EQ(m.width, 4);
  ASSERT_EQ(m.height, 2);
  ASSERT_EQ(m.dim, 4);
  EXPECT_DOUBLE_EQ(m.cell_x, 25.0);
  const double mean[3] = {0.485, 0.456, 0.406}, sd[3] = {0.229, 0.224, 0.225};
  const double rgb[3] = {200, 100, 50};
  for (int row = 0; row < 2; ++row) {
    const double fill = row == 0 ? 1.0 : 11.0 / 14.0;
    double v[4], n = 0;
    for (int c = 0; c < 3; ++c) v[c] = fill * (rgb[c] / 255 - mean[c]) / sd[c];
    v[3] = 1;
    for (double x : v) n += x * x;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(m.at(i, row)[c], v[c] / std::sqrt(n), 1e-5);
  }
  EXPECT_NE(error_of([&] {
              o.image_size = 50;
              make_torchscript_extractor(model("features_pool.pt"), o);
            }).find("--feature-patch"),
            std::string::npos);
}

TEST(TorchBackends, TokensWithAClassTokenGiveTheSameMapAsAFeatureMap) {
  REQUIRE_TINY_MODELS();
  TorchFeatureOptions o;
  o.image_size = 112;
  const Image im = pattern(90, 3);
  const FeatureMap a =
      make_torchscript_extractor(model("features_conv.pt"), o)->extract(im, nullptr);
  const FeatureMap b =
      make_torchscript_extractor(model("features_tokens.pt"), o)->extract(im, nullptr);
  ASSERT_EQ(a.width, 8);
  ASSERT_EQ(a.dim, 24);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (std::size_t k = 0; k < a.data.size(); ++k) EXPECT_NEAR(a.data[k], b.data[k], 1e-5);
  o.upsample = 2;
  const FeatureMap u =
      make_torchscript_extractor(model("features_conv.pt"), o)->extract(im, nullptr);
  EXPECT_EQ(u.width, 16);
  EXPECT_NEAR(u.cell_x, 90.0 / 112 * 7, 1e-12);
  // A 7 px patch where the model's is 14: its 8 x 8 output is not the 16 x 16 grid expected.
  o.upsample = 1;
  o.patch = 7;
  EXPECT_NE(error_of([&] {
              make_torchscript_extractor(model("features_conv.pt"), o)->extract(im, nullptr);
            }).find("--feature-image-size"),
            std::string::npos);
}

TEST(TorchBackends, ABatchGivesTheMapsOfOneByOne) {
  REQUIRE_TINY_MODELS();
  TorchFeatureOptions o;
  o.image_size = 112;
  for (const char* file : {"features_conv.pt", "features_tokens.pt"}) {
    auto ex = make_torchscript_extractor(model(file), o);
    // Images of different sizes: each keeps its own resize and padding inside the batch.
    const Image a = pattern(90, 3), b = pattern(112, 40), c = pattern(60, 90);
    const std::vector<FeatureMap> batch =
        ex->extract_batch({&a, &b, &c}, {nullptr, nullptr, nullptr});
    ASSERT_EQ(batch.size(), 3u);
    const Image* one[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      const FeatureMap m = ex->extract(*one[k], nullptr);
      EXPECT_EQ(batch[k].width, m.width) << file << " image " << k;
      EXPECT_EQ(batch[k].height, m.height);
      EXPECT_DOUBLE_EQ(batch[k].cell_x, m.cell_x);
      ASSERT_EQ(batch[k].data.size(), m.data.size());
      for (std::size_t i = 0; i < m.data.size(); ++i)
        EXPECT_NEAR(batch[k].data[i], m.data[i], 1e-5);
    }
    EXPECT_TRUE(ex->extract_batch({}, {}).empty());
    EXPECT_THROW(ex->extract_batch({&a}, {}), InvalidInput);
  }
}

TEST(TorchBackends, MatchingRecoversAKnownShift) {
  REQUIRE_TINY_MODELS();
  // Random texture and the same texture moved by (28, 14) px, two and one patches.
  std::mt19937 rng(5);
  Image a(112, 112, 3), b(112, 112, 3);
  for (auto& v : a.data) v = static_cast<std::uint8_t>(rng() % 256);
  for (int y = 0; y < 112; ++y)
    for (int x = 0; x < 112; ++x)
      for (int c = 0; c < 3; ++c) b.at((x + 28) % 112, (y + 14) % 112, c) = a.at(x, y, c);
  TorchFeatureOptions o;
  o.image_size = 112;
  auto ex = make_torchscript_extractor(model("features_conv.pt"), o);
  const FeatureMap fa = ex->extract(a, nullptr), fb = ex->extract(b, nullptr);
  std::vector<Vec2> points;
  for (int k = 0; k < 5; ++k) points.emplace_back(20.0 + 9 * k, 30.0 + 5 * k);
  FeatureMatchOptions mo;
  mo.window = 0;
  const std::vector<FeatureMatch> m = match_features(fa, points, fb, nullptr, mo);
  ASSERT_EQ(m.size(), points.size());
  for (std::size_t k = 0; k < m.size(); ++k) {
    EXPECT_TRUE(m[k].kept);
    EXPECT_NEAR(m[k].score, 1.0, 1e-5);
    EXPECT_NEAR(m[k].pixel.x(), points[k].x() + 28, 1e-9);
    EXPECT_NEAR(m[k].pixel.y(), points[k].y() + 14, 1e-9);
  }
}

TEST(TorchBackends, ClipScoreAgreesWithPythonsTorch) {
  REQUIRE_TINY_MODELS();
  A3SYN_REQUIRE_SHARED("models/clip_bpe_simple_vocab_16e6.txt.gz",
                       "models/clip_token_vectors.json");
  std::ifstream in(model("expected.json"));
  const nlohmann::json want = nlohmann::json::parse(in);
  ASSERT_TRUE(want.contains("clip_scores")) << "expected.json made without the token vectors";
  auto clip = make_clip_scorer(model("clip_tiny.pt"),
                               test::shared_dir() / "models/clip_bpe_simple_vocab_16e6.txt.gz");
  EXPECT_NE(clip->describe().find("clip_tiny.pt"), std::string::npos);
  // The reference vectors' first text is the prompt the script encoded.
  const std::vector<double> s =
      clip->score({pattern(224, 0), pattern(224, 90)}, "a photo of a cat");
  ASSERT_EQ(s.size(), 2u);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(s[k], want["clip_scores"][k].get<double>(), 1e-5) << k;
  EXPECT_TRUE(clip->score({}, "x").empty());
}

// `a3syn pose` with the TorchScript features matching our render to the clip source's proposals
// and a CLIP score: the services are named in result.json, the score per view and its mean.
TEST(TorchBackends, PoseWithTorchScriptFeaturesAndAClipScore) {
  REQUIRE_TINY_MODELS();
  A3SYN_REQUIRE_SHARED("models/clip_bpe_simple_vocab_16e6.txt.gz");
  const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / "a3syn_torch_pose";
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  write_gltf(make_example_quadruped(), d / "quadruped.glb");
  write_gltf(asset_from_triangle_mesh(make_example_scene("meadow"), "meadow"), d / "meadow.glb");
  const auto r = test::run_cli(
      "pose -q --object '" + (d / "quadruped.glb").string() + "' --scene '" +
      (d / "meadow.glb").string() +
      "' --prompt 'a dog grazing' --at 0,0,0 --image-size 112 --sdf-resolution 40 --rounds 1 "
      "--correspondence torchscript --feature-model '" +
      model("features_conv.pt").string() + "' --feature-image-size 112 --clip-model '" +
      model("clip_tiny.pt").string() + "' --clip-vocab '" +
      (test::shared_dir() / "models/clip_bpe_simple_vocab_16e6.txt.gz").string() + "' -o '" +
      (d / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(d / "out/result.json"));
  EXPECT_EQ(j["backends"]["correspondence"]["name"], "torchscript");
  ASSERT_TRUE(j["clip_score"].is_object()) << j["clip_score"];
  const nlohmann::json& views = j["clip_score"]["views"];
  ASSERT_EQ(views.size(), 5u);  // stage 1 and the round's four views
  double sum = 0;
  for (const nlohmann::json& v : views) {
    EXPECT_GE(v["score"].get<double>(), -1.0);
    EXPECT_LE(v["score"].get<double>(), 1.0);
    sum += v["score"].get<double>();
  }
  EXPECT_NEAR(j["metrics"]["clip_score"].get<double>(), sum / 5, 1e-12);
  EXPECT_EQ(views[0]["stage"], "stage1");
  EXPECT_EQ(views[4]["stage"], "stage2_round1");
  std::filesystem::remove_all(d);
}

TEST(TorchBackends, BadModelFilesAreNamed) {
  const std::filesystem::path dir = ::testing::TempDir();
  std::ofstream(dir / "not_a_model.pt") << "hello";
  EXPECT_NE(error_of([&] {
              make_torchscript_extractor(dir / "not_a_model.pt");
            }).find("not_a_model.pt: not a TorchScript module"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_torchscript_extractor(dir / "missing.pt"); }).find("missing.pt"),
            std::string::npos);
  if (std::string(A3SYN_TINY_MODELS).empty()) return;
  // A bad device names the flag that sets it.
  TorchFeatureOptions gpu;
  gpu.device = "gpu";
  EXPECT_NE(error_of([&] {
              make_torchscript_extractor(model("features_pool.pt"), gpu);
            }).find("--torch-device gpu: use auto, cpu or cuda"),
            std::string::npos);
  A3SYN_REQUIRE_SHARED("models/clip_bpe_simple_vocab_16e6.txt.gz");
  EXPECT_NE(error_of([&] {
              make_clip_scorer(model("features_pool.pt"),
                               test::shared_dir() / "models/clip_bpe_simple_vocab_16e6.txt.gz");
            }).find("no method encode_image"),
            std::string::npos);
}

#endif

}  // namespace
}  // namespace a3syn
