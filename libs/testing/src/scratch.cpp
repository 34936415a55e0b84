// SPDX-License-Identifier: Apache-2.0
#include "duet/testing/scratch.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>

namespace duet::testing {
namespace {

std::mutex g_mutex;
pid_t g_owner = 0;  // the process that made the directories: a forked child exiting through exit() removes nothing
std::set<std::filesystem::path>& dirs() {
  static auto* d = new std::set<std::filesystem::path>;  // never destroyed: read by the exit handler
  return *d;
}

// Runs after main has returned (registered during a test, so before gtest's own statics are destroyed).
void clean_up_at_exit() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (::getpid() != g_owner) return;
  const bool passed = ::testing::UnitTest::GetInstance()->Passed();
  for (const auto& d : dirs()) {
    if (!passed) {
      std::fprintf(stderr, "[scratch] a test failed: its files are kept in %s\n", d.c_str());
      continue;
    }
    std::error_code ec;
    std::filesystem::remove_all(d, ec);
  }
}

}  // namespace

std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("duet_" + name + "_" + std::to_string(::getpid()));
  std::lock_guard<std::mutex> lock(g_mutex);
  if (dirs().empty()) {
    g_owner = ::getpid();
    std::atexit(clean_up_at_exit);
  }
  dirs().insert(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace duet::testing
