// The assimp import's child process (assimp_child.h) and the asset's trip over the pipe
// (asset_wire.h): every field arrives; a crash, an abort, a limit or a malformed answer in the
// child is InvalidInput naming the file, and the child's own errors keep their type and text.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "a3syn/asset/asset_wire.h"
#include "a3syn/asset/assimp_child.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/temp_cleanup.h"
#include "support/sanitized.h"
#include "writer_fixtures.h"

namespace a3syn {
namespace {

//! The message of the InvalidInput that f throws ("" and a failure when it throws none).
template <typename F>
std::string invalid_input_message(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput";
  return "";
}

RiggedAsset wire_fixture() {
  RiggedAsset a = test::two_bone_fixture();
  a.source = "/some/where/rig.fbx";
  a.warnings = {"a warning", "another"};
  a.copyright = "(c) test";
  a.scene_extras = "{\"k\":1}";
  a.textures[0].mime_type = "image/png";
  a.textures[0].encoded = share_bytes({1, 2, 3, 4, 5});
  a.nodes[1].has_matrix = true;
  a.nodes[1].matrix(0, 3) = 0.125;
  a.clips[0].samplers[0].interpolation = Interpolation::CubicSpline;
  return a;
}

TEST(AssetWire, EveryFieldArrives) {
  const RiggedAsset a = wire_fixture();
  const std::vector<std::uint8_t> bytes = encode_asset(a);
  const RiggedAsset b = decode_asset(bytes.data(), bytes.size(), "x");
  // Equal encodings are equal assets (every field, doubles bit for bit) ...
  EXPECT_EQ(encode_asset(b), bytes);
  // ... and the encoding is of the fields themselves, not of something both sides agree on.
  EXPECT_EQ(b.source, a.source);
  EXPECT_EQ(b.warnings, a.warnings);
  EXPECT_EQ(b.scene_extras, a.scene_extras);
  ASSERT_EQ(b.nodes.size(), a.nodes.size());
  EXPECT_TRUE(b.nodes[1].has_matrix);
  EXPECT_EQ(b.nodes[1].matrix, a.nodes[1].matrix);
  EXPECT_EQ(b.nodes[2].rotation.coeffs(), a.nodes[2].rotation.coeffs());
  ASSERT_EQ(b.meshes.size(), a.meshes.size());
  EXPECT_EQ(b.meshes[0].primitives[0].positions, a.meshes[0].primitives[0].positions);
  EXPECT_EQ(b.meshes[0].primitives[0].weights, a.meshes[0].primitives[0].weights);
  EXPECT_EQ(b.skins[0].inverse_bind, a.skins[0].inverse_bind);
  EXPECT_EQ(*b.textures[0].rgba, *a.textures[0].rgba);
  EXPECT_EQ(*b.textures[0].encoded, *a.textures[0].encoded);
  EXPECT_EQ(b.clips[0].samplers[0].interpolation, Interpolation::CubicSpline);
  EXPECT_EQ(b.clips[0].samplers[0].output, a.clips[0].samplers[0].output);
  // One field changed changes the encoding.
  RiggedAsset c = a;
  c.meshes[0].primitives[0].positions[3].y() += 1e-12;
  EXPECT_NE(encode_asset(c), bytes);
}

TEST(AssetWire, MalformedBytesAreInvalidInputNamingTheFile) {
  const std::vector<std::uint8_t> bytes = encode_asset(wire_fixture());
  // Every truncation, and a byte too many.
  for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 64)
    EXPECT_NE(invalid_input_message([&] { decode_asset(bytes.data(), n, "f.fbx"); }).find("f.fbx"),
              std::string::npos)
        << n;
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_NE(invalid_input_message([&] {
              decode_asset(longer.data(), longer.size(), "f.fbx");
            }).find("1 bytes after the end"),
            std::string::npos);
  // A count of 2^60 nodes right after the magic and the source path: the bytes end first,
  // having allocated no more than they hold.
  std::vector<std::uint8_t> huge(bytes.begin(), bytes.begin() + 8);
  const std::uint64_t path_len = 0, nodes = std::uint64_t{1} << 60;
  huge.insert(huge.end(), reinterpret_cast<const std::uint8_t*>(&path_len),
              reinterpret_cast<const std::uint8_t*>(&path_len) + 8);
  huge.insert(huge.end(), reinterpret_cast<const std::uint8_t*>(&nodes),
              reinterpret_cast<const std::uint8_t*>(&nodes) + 8);
  huge.resize(huge.size() + 64, 0);
  EXPECT_NE(invalid_input_message([&] {
              decode_asset(huge.data(), huge.size(), "f.fbx");
            }).find("f.fbx: the imported asset came back malformed (truncated)"),
            std::string::npos);
  std::vector<std::uint8_t> not_wire = bytes;
  not_wire[0] = 'x';
  EXPECT_NE(invalid_input_message([&] {
              decode_asset(not_wire.data(), not_wire.size(), "f.fbx");
            }).find("not an encoded asset"),
            std::string::npos);
}

TEST(AssimpChild, TheAssetComesBack) {
  const RiggedAsset a = wire_fixture();
  const RiggedAsset b = import_in_child([&] { return a; }, "rig.fbx");
  EXPECT_EQ(encode_asset(b), encode_asset(a));
}

TEST(AssimpChild, ACrashIsInvalidInputNamingTheFileAndTheSignal) {
  EXPECT_EQ(invalid_input_message([] {
              import_in_child(
                  []() -> RiggedAsset {
                    std::raise(SIGSEGV);
                    return {};
                  },
                  "/data/bad.fbx");
            }),
            "assimp crashed reading /data/bad.fbx (signal 11)");
  EXPECT_EQ(invalid_input_message(
                [] { import_in_child([]() -> RiggedAsset { std::abort(); }, "/data/bad.dae"); }),
            "assimp crashed reading /data/bad.dae (signal 6)");
  EXPECT_EQ(invalid_input_message(
                [] { import_in_child([]() -> RiggedAsset { std::_Exit(7); }, "/data/bad.obj"); }),
            "assimp crashed reading /data/bad.obj (exit status 7)");
}

TEST(AssimpChild, TheChildsErrorsKeepTheirTypeAndText) {
  EXPECT_EQ(invalid_input_message([] {
              import_in_child([]() -> RiggedAsset { throw InvalidInput("f.fbx: no meshes"); },
                              "f.fbx");
            }),
            "f.fbx: no meshes");
  try {
    import_in_child([]() -> RiggedAsset { throw IoError("f.fbx: file not found"); }, "f.fbx");
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "f.fbx: file not found");
  }
  // Another library's exception is bad input naming the file, never that library's text alone.
  EXPECT_EQ(invalid_input_message([] {
              import_in_child([]() -> RiggedAsset { throw std::length_error("vector"); }, "f.ply");
            }),
            "f.ply: assimp cannot import it: vector");
}

TEST(AssimpChild, TheWallClockLimitEndsAHang) {
  ImportLimits limits;
  limits.wall_seconds = 1;
  EXPECT_EQ(invalid_input_message([&] {
              import_in_child(
                  []() -> RiggedAsset {
                    std::this_thread::sleep_for(std::chrono::seconds(60));
                    return {};
                  },
                  "slow.fbx", limits);
            }),
            "assimp took longer than 1 s reading slow.fbx");
}

TEST(AssimpChild, TheCpuTimeLimitEndsASpin) {
  ImportLimits limits;
  limits.cpu_seconds = 1;
  EXPECT_EQ(invalid_input_message([&] {
              import_in_child(
                  []() -> RiggedAsset {
                    volatile unsigned long spins = 0;
                    for (;;) spins = spins + 1;
                  },
                  "spin.fbx", limits);
            }),
            "assimp ran past its CPU-time limit (1 s) reading spin.fbx");
}

TEST(AssimpChild, ASignalInTheChildLeavesTheParentsTemporaryFilesAlone) {
  // The parent's SIGTERM handler removes its registered temporary files; a SIGTERM that ends
  // the child (Ctrl-C or a kill during an import) must not run it there. In a forked process
  // of its own, so this test binary keeps its default handlers.
  namespace fs = std::filesystem;
  const fs::path tmp =
      fs::temp_directory_path() / ("a3syn_child_signal_" + std::to_string(::getpid()) + ".tmp");
  { std::ofstream(tmp) << "the parent is still writing this"; }
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    remove_temp_files_on_signals();
    if (register_temp_file(tmp) < 0) ::_exit(3);
    try {
      import_in_child(
          []() -> RiggedAsset {
            std::raise(SIGTERM);
            return {};
          },
          "/data/term.fbx");
      ::_exit(4);  // the child came back with an asset: SIGTERM stayed blocked there
    } catch (const InvalidInput& e) {
      const std::string want = "assimp crashed reading /data/term.fbx (signal 15)";
      ::_exit(e.what() == want ? 0 : 5);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::exists(tmp)) << "the child's SIGTERM removed the parent's temporary file";
  fs::remove(tmp);
}

TEST(AssimpChild, TheCallersSignalMaskHoldsInTheChildAndAfter) {
  // Signals are blocked only across fork(): the child imports with the caller's mask (here
  // SIGUSR1 blocked, SIGTERM not), and the caller has its own mask back afterwards.
  sigset_t usr1, before;
  sigemptyset(&usr1);
  sigaddset(&usr1, SIGUSR1);
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, &usr1, &before), 0);
  const std::string child_mask = invalid_input_message([] {
    import_in_child(
        []() -> RiggedAsset {
          sigset_t m;
          ::pthread_sigmask(SIG_SETMASK, nullptr, &m);
          throw InvalidInput(std::string("usr1 ") +
                             (sigismember(&m, SIGUSR1) ? "blocked" : "open") + ", term " +
                             (sigismember(&m, SIGTERM) ? "blocked" : "open"));
        },
        "mask.fbx");
  });
  sigset_t after;
  ::pthread_sigmask(SIG_SETMASK, &before, &after);
  EXPECT_EQ(child_mask, "usr1 blocked, term open");
  EXPECT_TRUE(sigismember(&after, SIGUSR1));
  EXPECT_FALSE(sigismember(&after, SIGTERM));
  EXPECT_FALSE(sigismember(&after, SIGINT));
}

TEST(AssimpChild, TheAddressSpaceLimitIsOutOfMemory) {
  if (test::kSanitized)
    GTEST_SKIP() << "AddressSanitizer's shadow memory leaves no address-space limit to test";
  ImportLimits limits;
  limits.address_space_bytes = std::uint64_t{2} << 30;
  EXPECT_EQ(invalid_input_message([&] {
              import_in_child(
                  []() -> RiggedAsset {
                    std::vector<char> big(std::size_t{8} << 30, 1);
                    return {};
                  },
                  "big.ply", limits);
            }),
            "assimp ran out of memory reading big.ply (limit 2048 MiB)");
}

}  // namespace
}  // namespace a3syn
