// The loopback stand-ins of fake_servers.h as a program, so a test outside C++ (the README's
// examples, tools/readme_examples.py) can run a3syn against "model servers" on the ports a
// user would use. ComfyUI answers each request with its input image; the chat endpoint says
// every proposal is valid. Listens on 127.0.0.1 only, prints "ready" when every server
// listens, and stops when its standard input closes.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "fake_servers.h"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: a3syn_fake_model_servers [--comfyui PORT] [--openai PORT] [--sdapi PORT]\n"
               "serves until standard input closes\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace a3syn::test;
  std::unique_ptr<FakeComfyUi> comfyui;
  std::unique_ptr<FakeChat> chat;
  std::unique_ptr<FakeSdApi> sdapi;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (i + 1 >= argc) return usage();
      const int port = std::atoi(argv[++i]);
      if (port <= 0 || port > 65535) return usage();
      if (flag == "--comfyui") {
        comfyui = std::make_unique<FakeComfyUi>(port);
        comfyui->echo = true;
      } else if (flag == "--openai") {
        chat = std::make_unique<FakeChat>("/v1/chat/completions", port);
      } else if (flag == "--sdapi") {
        sdapi = std::make_unique<FakeSdApi>(port);
      } else {
        return usage();
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "a3syn_fake_model_servers: %s\n", e.what());
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  std::string line;
  while (std::getline(std::cin, line)) {
  }
  return 0;
}
