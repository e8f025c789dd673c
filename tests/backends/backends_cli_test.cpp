// `a3syn backends` as a user runs it: every backend listed, reachability from a real probe,
// bad config files as exit 2 naming the file and key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "a3syn/core/file_io.h"
#include "loopback_server.h"
#include "support/run_cli.h"

namespace a3syn {
namespace {

nlohmann::json by_name(const nlohmann::json& list, const std::string& name) {
  for (const auto& b : list)
    if (b["name"] == name) return b;
  return nullptr;
}

TEST(BackendsCli, ListsEveryBackendWithReachability) {
  test::LoopbackServer comfy;
  comfy.get("/system_stats", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{}", "application/json");
  });
  comfy.start();
  const int dead = test::closed_port();
  const auto r =
      test::run_cli("backends --json --comfyui-url " + comfy.url() +
                    " --sdapi-url http://127.0.0.1:" + std::to_string(dead) + " --probe-timeout 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json list = nlohmann::json::parse(r.out);
  for (const char* name : {"comfyui", "sdapi", "clip", "oracle", "openai", "ask", "none", "ids"}) {
    const nlohmann::json b = by_name(list, name);
    ASSERT_FALSE(b.is_null()) << name;
    EXPECT_TRUE(b["built_in"].get<bool>()) << name;
  }
  EXPECT_EQ(by_name(list, "comfyui")["reachable"], true);
  EXPECT_EQ(by_name(list, "sdapi")["configured"], true);
  EXPECT_EQ(by_name(list, "sdapi")["reachable"], false);
  EXPECT_EQ(by_name(list, "openai")["configured"], false);
  EXPECT_TRUE(by_name(list, "openai")["reachable"].is_null());
  EXPECT_EQ(by_name(list, "ask")["reachable"], false);  // stdin is /dev/null
  EXPECT_EQ(comfy.requests_to("/system_stats").size(), 1u);

  const auto table = test::run_cli("backends");
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("comfyui"), std::string::npos);
  EXPECT_NE(table.out.find("set --comfyui-url"), std::string::npos);
}

TEST(BackendsCli, ConfigFileThenFlagsAndBadFilesExitTwo) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("a3syn_backends_cli_" + std::to_string(::getpid()));
  write_file_atomic(dir / "ok.json", std::string(R"({"sdapi": {"url": "http://127.0.0.1:1"},
                                                      "verifier": {"url": "http://127.0.0.1:2", "model": "m"}})"));
  auto r = test::run_cli(
      "backends --json --probe-timeout 0.5 --sdapi-url http://127.0.0.1:3 --config '" +
      (dir / "ok.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json list = nlohmann::json::parse(r.out);
  EXPECT_EQ(by_name(list, "sdapi")["settings"], "http://127.0.0.1:3");  // the flag wins
  EXPECT_NE(by_name(list, "openai")["settings"].get<std::string>().find("127.0.0.1:2"),
            std::string::npos);

  write_file_atomic(dir / "typo.json", std::string(R"({"verifier": {"modle": "m"}})"));
  r = test::run_cli("backends --config '" + (dir / "typo.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::line_count(r.err), 1);
  EXPECT_NE(r.err.find("a3syn: error: "), std::string::npos);
  EXPECT_NE(r.err.find("typo.json"), std::string::npos);
  EXPECT_NE(r.err.find("verifier.modle"), std::string::npos);
  EXPECT_TRUE(r.out.empty());

  r = test::run_cli("backends --backend-retries -1");
  EXPECT_EQ(r.exit_code, 2);
  const auto help = test::run_cli("backends --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--comfyui-graph-stage1"), std::string::npos);
  EXPECT_NE(help.out.find("--verifier-key-env"), std::string::npos);
  EXPECT_EQ(test::run_cli("backends -q").exit_code, 0);
  const auto verbose = test::run_cli("backends -v --comfyui-url http://127.0.0.1:" +
                                     std::to_string(test::closed_port()) + " --probe-timeout 0.5");
  EXPECT_EQ(verbose.exit_code, 0);
  EXPECT_NE(verbose.err.find("probing"), std::string::npos);
  EXPECT_NE(verbose.out.find("cannot connect"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace a3syn
