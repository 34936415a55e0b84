// SPDX-License-Identifier: Apache-2.0
#include "status_csv.hpp"

#include <cerrno>
#include <cstring>

#include "duet/error.hpp"

namespace duet::lockstep {
namespace {

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
void field(std::FILE* f, const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) {
    std::fputs(s.c_str(), f);
    return;
  }
  std::fputc('"', f);
  for (char c : s) {
    if (c == '"') std::fputc('"', f);
    std::fputc(c, f);
  }
  std::fputc('"', f);
}

void dq(std::FILE* f, const mw::DualQuaternion& x) {
  for (double v : {x.w, x.x, x.y, x.z, x.dw, x.dx, x.dy, x.dz}) std::fprintf(f, ",%.17g", v);
}

}  // namespace

StatusCsv::StatusCsv(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "w")) {
  if (!f_) throw Error(path + ": cannot create: " + std::strerror(errno));
  std::fputs("t_s,seq,state,phase_index,phase,max_error,errors", f_);
  for (const char* v : {"x_r", "x_a"})
    for (const char* c : {"w", "x", "y", "z", "dw", "dx", "dy", "dz"}) std::fprintf(f_, ",%s_%s", v, c);
  std::fputs(",reason\n", f_);
}

StatusCsv::~StatusCsv() {
  if (f_) std::fclose(f_);
}

void StatusCsv::write(double t_s, const mw::TaskStatus& s) {
  double worst = 0;
  for (const auto& e : s.errors)
    if (!(e.error_norm <= worst)) worst = e.error_norm;
  std::fprintf(f_, "%.6f,%llu,", t_s, static_cast<unsigned long long>(s.header.seq));
  field(f_, s.state);
  std::fprintf(f_, ",%u,", s.phase_index);
  field(f_, s.phase);
  std::fprintf(f_, ",%.17g,", worst);
  std::string errors;
  char b[64];
  for (const auto& e : s.errors) {
    std::snprintf(b, sizeof b, "%.17g", e.error_norm);
    errors += (errors.empty() ? "" : ";") + e.name + "=" + b;
  }
  field(f_, errors);
  dq(f_, s.x_r);
  dq(f_, s.x_a);
  std::fputc(',', f_);
  field(f_, s.reason);
  std::fputc('\n', f_);
}

void StatusCsv::close() {
  if (!f_) return;
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) throw Error(path_ + ": writing failed: " + std::strerror(errno));
}

}  // namespace duet::lockstep
