// SPDX-License-Identifier: Apache-2.0
#include "duet/plan/io.hpp"

#include <utility>

namespace duet::plan {

void Inputs::offer_state(std::size_t i, mw::KinematicState& sample, const std::string& subsystem, std::int64_t received) {
  StateInput& s = states.at(i);
  const mw::SampleProblem problem = mw::check_sample(sample, kMaxChainDof, subsystem.c_str());
  if (problem) {
    ++s.rejected;
    s.problem = problem;
    s.have = false;
    return;
  }
  std::swap(s.msg, sample);
  s.problem = {};
  s.have = true;
  s.received_ns = received;
}

void Inputs::offer_health(std::size_t i, const mw::ComponentHealth& h) {
  StateInput& s = states.at(i);
  if (mw::check_sample(h)) return;  // a malformed report proves nothing either way
  s.fault = h.state == "fault";
  if (s.fault && s.fault_reason != h.last_error) s.fault_reason = h.last_error;
}

void Inputs::offer_frame(std::size_t i, mw::HumanState& sample, std::int64_t received) {
  FrameInput& f = frames.at(i);
  const mw::SampleProblem problem = mw::check_sample(sample);
  if (problem) {
    ++f.rejected;
    f.problem = problem;
    return;
  }
  f.problem = {};
  std::swap(f.prev, f.msg);
  std::swap(f.msg, sample);
  f.have_prev = f.have;
  f.have = true;
  f.received_ns = received;
}

}  // namespace duet::plan
