// SPDX-License-Identifier: Apache-2.0
#include "duet/scenarios/plot.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "duet/error.hpp"

namespace duet::scen {

void make_report_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  DUET_THROW_UNLESS(Error, !ec, dir, ": cannot create directory: ", ec.message());
}

std::vector<std::string> plot_with_gnuplot(const std::string& dir, const std::string& script_name, const char* script,
                                           const std::vector<std::string>& pngs) {
  const std::filesystem::path path = std::filesystem::path(dir) / script_name;
  {
    std::ofstream out(path);
    out << script;
    DUET_THROW_UNLESS(Error, out.good(), path.string(), ": cannot write");
  }
  std::vector<std::string> files = {path.string()};
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return files;
  const std::string cmd = "gnuplot -e \"dir='" + dir + "'\" '" + path.string() + "'";
  if (std::system(cmd.c_str()) != 0) return files;
  for (const std::string& f : pngs)
    if (std::filesystem::exists(std::filesystem::path(dir) / f)) files.push_back((std::filesystem::path(dir) / f).string());
  return files;
}

}  // namespace duet::scen
