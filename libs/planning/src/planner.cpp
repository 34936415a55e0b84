// SPDX-License-Identifier: Apache-2.0
#include "duet/plan/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "duet/dq/decompositional.hpp"
#include "duet/kin/robot_description.hpp"
#include "task_names.hpp"

namespace duet::plan {
namespace {

bool frame_part(const mw::HumanState& m, Planner::Part p, dq::DualQuaternion& x) {
  switch (p) {
    case Planner::Part::kHand: x = m.hand.to_dq(); return true;
    case Planner::Part::kWrist: x = m.wrist.to_dq(); return m.has_wrist;
    case Planner::Part::kElbow: x = m.elbow.to_dq(); return m.has_elbow;
  }
  return false;
}

}  // namespace

Planner::Planner(PlannerSetup setup) : setup_(std::move(setup)) {
  const config::PlannerConfig& pc = setup_.planner;
  const std::string& origin = setup_.origin;
  period_s_ = 1.0 / pc.rate_hz();
  std::map<std::string, int> index;
  slots_.resize(static_cast<std::size_t>(pc.subsystems_size()));
  for (int i = 0; i < pc.subsystems_size(); ++i) {
    Slot& s = slots_[static_cast<std::size_t>(i)];
    const auto& ref = pc.subsystems(i);
    subsystem_names_.push_back(ref.instance());
    s.parent = ref.parent().empty() ? -1 : index.at(ref.parent());
    s.mount = kin::frame_from_config(ref.mount(), origin, "mount");
    index[ref.instance()] = i;
  }
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    for (int k = static_cast<int>(i); k >= 0; k = slots_[static_cast<std::size_t>(k)].parent) slots_[i].path.push_back(k);
    std::reverse(slots_[i].path.begin(), slots_[i].path.end());
  }
  if (!pc.left_arm().empty()) left_ = index.at(pc.left_arm()), right_ = index.at(pc.right_arm());
  // Coupled subsystems: the grasp's pair, or all; a source with its own (slower) rate or a state topic of its own —
  // a person's hand — is never held to the planner's cycle.
  const CoherencePlan co = coherence_plan(pc);
  apply_delay_ns_ = co.apply_delay_ns;
  max_skew_ns_ = co.max_skew_ns;
  max_wait_ns_ = co.max_wait_ns;
  const auto own_rate = [&](int i) { return pc.subsystems(i).stale_after_s() > 0 || !pc.subsystems(i).state_topic().empty(); };
  if (co.couple == "pair" && left_ >= 0 && !own_rate(left_) && !own_rate(right_)) coupled_ = {std::min(left_, right_), std::max(left_, right_)};
  if (co.couple == "all")
    for (int i = 0; i < pc.subsystems_size(); ++i)
      if (!own_rate(i)) coupled_.push_back(i);
  // Frames of other components named by `from` references, one source per component.
  std::map<std::string, int> frame_index;
  for (const auto& ph : setup_.task.phases())
    for (const auto& l : ph.levels())
      for (const auto& p : l.primitives()) {
        if (!p.has_from() || frame_index.count(p.from().instance())) continue;
        frame_index[p.from().instance()] = static_cast<int>(frame_names_.size());
        frame_names_.push_back(p.from().instance());
      }
  // Task poses (x_task), then the FES targets of the actions.
  std::map<std::string, int> pose_index;
  for (const auto& tp : setup_.task.poses()) {
    PoseState& ps = poses_.emplace_back();
    ps.name = tp.name();
    ps.value = kin::frame_from_config(tp.value(), origin, "poses." + tp.name() + ".value");
    ps.freeze_on = tp.freeze_on();
    ps.base_p = dq::translation(ps.value).vec3();
    if (tp.has_mirror()) {
      ps.mirror_of = index.at(tp.mirror().of());
      ps.from_axis = detail::axis_of(tp.mirror().from_axis(), 0, "mirror.from_axis");
      ps.to_axis = detail::axis_of(tp.mirror().to_axis(), 2, "mirror.to_axis");
      ps.gain = tp.mirror().gain() != 0 ? tp.mirror().gain() : 2.0;
    }
    pose_index[tp.name()] = static_cast<int>(poses_.size()) - 1;
  }
  std::map<std::string, int> fes_index;
  for (const auto& ph : setup_.task.phases())
    for (const auto& a : ph.on_done())
      if (!a.fes().empty() && !fes_index.count(a.fes())) {
        fes_index[a.fes()] = static_cast<int>(fes_names_.size());
        fes_names_.push_back(a.fes());
      }
  fes_active_.assign(fes_names_.size(), false);
  fes_hand_open_.assign(fes_names_.size(), false);
  fes_seq_.assign(fes_names_.size(), 0);
  for (const std::string& f : fes_names_) fes_slot_.push_back(index.count(f) ? index.at(f) : -1);  // the arm, when in the chain
  const auto condition = [&](const config::Condition& c, PhasePlan& plan) {
    ConditionPlan cp;
    cp.present = true;
    cp.event = c.event();
    if (c.has_measure()) cp.measure = parse_primitive(c.measure(), index, frame_index, pose_index, plan);
    cp.below = c.below();
    return cp;
  };
  std::size_t most_primitives = 1;
  for (const auto& ph : setup_.task.phases()) {
    PhasePlan& plan = plans_.emplace_back();
    plan.needs_frame.assign(frame_names_.size(), false);
    for (const auto& l : ph.levels()) {
      plan.level_sizes.push_back(l.primitives_size());
      for (const auto& p : l.primitives()) plan.primitives.push_back(parse_primitive(p, index, frame_index, pose_index, plan));
      plan.level_when.push_back(l.has_when() ? condition(l.when(), plan) : ConditionPlan{});
      auto& lm = plan.level_move.emplace_back();
      for (const auto& m : l.move()) lm.push_back(index.at(m));
    }
    if (ph.has_until()) plan.until = condition(ph.until(), plan);
    for (const auto& a : ph.on_done()) {
      ActionPlan ap;
      ap.fes = a.fes().empty() ? -1 : fes_index.at(a.fes());
      ap.hand_open = a.hand_open();
      ap.event = a.event();
      plan.on_done.push_back(ap);
    }
    most_primitives = std::max(most_primitives, plan.primitives.size());
    for (const auto& m : ph.move()) plan.move.push_back(index.at(m));
    for (const auto& h : ph.hold_joints()) plan.hold.push_back(detail::held_joint(h, index, "hold_joints"));
    plan.solver.inverse.kind = ph.inverse() == "pinv" ? ctrl::InverseKind::kPseudoInverse : ctrl::InverseKind::kDampedLeastSquares;
    plan.solver.inverse.damping = ph.damping() > 0 ? ph.damping() : 0.01;
    plan.tolerance = ph.tolerance() > 0 ? ph.tolerance() : 1e-3;
    plan.dwell_s = ph.dwell_s() > 0 ? ph.dwell_s() : 0.2;
    plan.timeout_s = ph.timeout_s() > 0 ? ph.timeout_s() : 60;
    plan.duration_s = ph.duration_s();
  }
  blocks_.reserve(slots_.size());
  levels_.reserve(most_primitives);
  prims_.reserve(most_primitives);
  x0_.reserve(most_primitives);
  st_.task = setup_.task.name();
  st_.errors.reserve(most_primitives);
  reason_.reserve(512);
  last_reason_.reserve(512);
  st_.reason.reserve(512);
}

Planner::PrimitivePlan Planner::parse_primitive(const config::Primitive& p, const std::map<std::string, int>& index,
                                                const std::map<std::string, int>& frame_index,
                                                const std::map<std::string, int>& pose_index, PhasePlan& plan) const {
  const std::string& origin = setup_.origin;
  const auto variable_of = [&](const std::string& v) { return v == "relative" ? kRelative : v == "absolute" ? kAbsolute : index.at(v); };
  PrimitivePlan pp;
  pp.kind = detail::kind_of(p.kind(), "primitive");
  pp.variable = variable_of(p.variable());
  pp.target = kin::frame_from_config(p.target(), origin, "target");
  pp.motion = kin::frame_from_config(p.motion(), origin, "motion");
  pp.ref = p.target_size()     ? PrimitivePlan::Ref::kTarget
           : p.motion_size()   ? PrimitivePlan::Ref::kMotion
           : p.has_from()      ? PrimitivePlan::Ref::kFrame
           : p.has_of()        ? PrimitivePlan::Ref::kOf
           : !p.pose().empty() ? PrimitivePlan::Ref::kPose
                               : PrimitivePlan::Ref::kHold;
  if (p.has_from()) {
    pp.offset = kin::frame_from_config(p.from().offset(), origin, "from.offset");
    pp.part = detail::part_of(p.from().part(), "from.part");
    pp.frame = frame_index.at(p.from().instance());
    pp.part_name = p.from().instance() + "." + (p.from().part().empty() ? "hand" : p.from().part());
    plan.needs_frame[static_cast<std::size_t>(pp.frame)] = true;
  }
  if (p.has_of()) {
    pp.of = variable_of(p.of().variable());
    pp.offset = kin::frame_from_config(p.of().offset(), origin, "of.offset");
    pp.pose = p.of().pose().empty() ? -1 : pose_index.at(p.of().pose());
    pp.conjugate = p.of().conjugate();
    if (p.of().has_cooperation()) {
      pp.c1 = true;
      pp.posture = p.of().cooperation().posture() == "facing" ? hrc::Posture::kFacing : hrc::Posture::kMimicking;
      const auto& r = p.of().cooperation().r_tv_m();
      if (r.size() == 4) {
        const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);  // checked unit at load
        pp.r_tv_m = dq::Quaternion{r[0] / n, r[1] / n, r[2] / n, r[3] / n};
      }
    }
  }
  if (!p.pose().empty()) pp.pose = pose_index.at(p.pose());
  pp.gain = p.gain() > 0 ? p.gain() : 1.0;
  pp.feedforward = p.feedforward();
  pp.error_name = p.variable() + ":" + (p.kind().empty() ? "dual_position" : p.kind());
  return pp;
}

dq::DualQuaternion Planner::reference(const PrimitivePlan& pp, const dq::DualQuaternion& x0, const kin::CdtsState& cdts,
                                      const hrc::CooperationFrames* c1) {
  switch (pp.ref) {
    case PrimitivePlan::Ref::kTarget: return pp.target;
    case PrimitivePlan::Ref::kMotion: return dq::dec_mul(x0, pp.motion);
    case PrimitivePlan::Ref::kHold: return x0;
    case PrimitivePlan::Ref::kPose: return poses_[static_cast<std::size_t>(pp.pose)].value;
    case PrimitivePlan::Ref::kOf: {
      dq::DualQuaternion base;
      Jacobian8 J;
      if (pp.of == kRelative) base = cdts.x_r;
      else if (pp.of == kAbsolute) base = cdts.x_a;
      else pose_of(pp.of, base, J);
      const dq::DualQuaternion off = pp.pose >= 0 ? poses_[static_cast<std::size_t>(pp.pose)].value : pp.offset;
      if (pp.c1 && c1) base = c1->hand_in_torso(base);  // (C.1): the tracker's measure as the virtual hand in F_Tv
      return base * (pp.conjugate ? dq::conj(off) : off);
    }
    case PrimitivePlan::Ref::kFrame: break;  // the caller's: it needs the frame inputs
  }
  return x0;
}

dq::DualQuaternion Planner::task_pose(const std::string& name) const {
  for (const PoseState& p : poses_)
    if (p.name == name) return p.value;
  return dq::DualQuaternion::identity();
}

bool Planner::task_pose_frozen(const std::string& name) const {
  for (const PoseState& p : poses_)
    if (p.name == name) return p.frozen;
  return false;
}

// A task event: every pose frozen on it takes the measured relative pose x_r now (the grasp keeps the pair's
// configuration as it is); a second time changes nothing.
void Planner::raise_event(const std::string& name, const kin::CdtsState& cdts, Outputs& out) {
  if (std::find(raised_.begin(), raised_.end(), name) == raised_.end()) raised_.push_back(name);
  bool any = false;
  for (PoseState& p : poses_) {
    if (p.freeze_on != name || p.frozen) continue;
    p.frozen = true;
    p.value = cdts.x_r;
    any = true;
  }
  log(out, LogLevel::kInfo, "event '" + name + "'" + (any ? ": task poses frozen at the measured relative pose" : ""));
}

// An FES target turned on by an action is commanded every cycle from then on: the hand as the action left it,
// the elbow held at its measured angle (the planner's rate commands, when it commands the arm, take precedence
// in the arm's driver).
void Planner::emit_fes(const Inputs& in, Outputs& out) {
  for (std::size_t f = 0; f < fes_names_.size(); ++f) {
    FesOutput& o = out.fes[f];
    const bool replacing = o.send;  // one command per target per step: the phase's end replaces the cycle's own
    o.send = fes_active_[f];
    if (!o.send) continue;
    o.msg.header.stamp_ns = in.stamp_ns;
    if (!replacing) o.msg.header.seq = ++fes_seq_[f];
    o.msg.hand_open = fes_hand_open_[f];
    o.msg.elbow_flexion_angle = 0;
    if (const int i = fes_slot_[f]; i >= 0 && !in.states[static_cast<std::size_t>(i)].msg.q.empty())
      o.msg.elbow_flexion_angle = in.states[static_cast<std::size_t>(i)].msg.q[0];
    o.msg.valid_until_ns = in.stamp_ns + kCommandValidityNs;
  }
}

Inputs Planner::make_inputs() const {
  Inputs in;
  in.states.resize(slots_.size());
  in.frames.resize(frame_names_.size());
  return in;
}

Outputs Planner::make_outputs() const {
  Outputs out;
  out.commands.resize(slots_.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    out.commands[i].msg.target = subsystem_names_[i];
    out.commands[i].msg.qdot.reserve(kMaxChainDof);
  }
  out.fes.resize(fes_names_.size());
  out.status = st_;
  for (LogLine& l : out.log) l.text.reserve(256);
  return out;
}

void Planner::log(Outputs& out, LogLevel level, const std::string& text) const {
  if (out.log_count == out.log.size()) return;
  out.log[out.log_count].level = level;
  out.log[out.log_count].text = text;
  ++out.log_count;
}

void Planner::zero(std::int64_t stamp_ns, Outputs& out) {
  out.status_due = false;
  out.log_count = 0;
  for (CommandOutput& c : out.commands) c.send = false;  // outside a step: nothing of this step to replace
  zero_commands(stamp_ns, out, true);
}

bool Planner::applied_everywhere(const Inputs& in) const {
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].dof > 0 && in.states[i].have && in.states[i].msg.applied_cycle != cycle_) return false;
  return true;
}

void Planner::zero_commands(std::int64_t stamp_ns, Outputs& out, bool together) {
  // A stop is a cycle of its own: at once for a safety stop, at one application time at the end of a motion.
  bool replacing_any = false;
  for (const CommandOutput& c : out.commands) replacing_any = replacing_any || c.send;
  if (!replacing_any) ++cycle_;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    CommandOutput& c = out.commands[i];
    // A command already produced this step (the last moving one before "done") is replaced, not followed: one
    // command per subsystem per step, and no gap in its Header.seq.
    const bool replacing = c.send;
    c.send = slots_[i].dof > 0;
    if (!c.send) continue;
    c.msg.header.stamp_ns = stamp_ns;
    if (!replacing) c.msg.header.seq = ++slots_[i].command_seq;
    c.msg.qdot.assign(static_cast<std::size_t>(slots_[i].dof), 0.0);
    c.msg.valid_until_ns = stamp_ns + kCommandValidityNs;
    c.msg.cycle = cycle_;
    c.msg.apply_at_ns = together && !coupled_.empty() ? stamp_ns + apply_delay_ns_ : 0;
  }
}

int Planner::out_of_step(const Inputs& in) const {
  int first = -1;
  for (const int i : coupled_) {
    if (in.states[static_cast<std::size_t>(i)].msg.qdot.empty()) continue;  // nothing to command: nothing to keep in step
    if (first < 0) {
      first = i;
      continue;
    }
    const mw::KinematicState& a = in.states[static_cast<std::size_t>(first)].msg;
    const mw::KinematicState& b = in.states[static_cast<std::size_t>(i)].msg;
    // Under different cycles: the one behind is the straggler. Measured too far apart: the older one.
    if (a.applied_cycle != b.applied_cycle) return a.applied_cycle < b.applied_cycle ? first : i;
    const std::int64_t skew = a.header.stamp_ns - b.header.stamp_ns;
    if (skew > max_skew_ns_ || -skew > max_skew_ns_) return skew > 0 ? i : first;
  }
  return -1;
}

// TaskStatus is numbered per published sample (a receiver counts gaps in Header.seq as losses). `detail` (a
// running count) is published but does not make a new log line.
void Planner::publish_status(const char* state, const std::string& reason, std::int64_t stamp_ns, Outputs& out,
                             const char* detail) {
  st_.header.stamp_ns = stamp_ns;
  ++st_.header.seq;
  st_.state = state;
  st_.reason = reason;
  st_.reason += detail;
  st_.phase_index = static_cast<std::uint32_t>(phase_);
  st_.phase = phase_ < static_cast<std::size_t>(setup_.task.phases_size()) ? setup_.task.phases(static_cast<int>(phase_)).name() : "";
  const bool stale_begins = st_.state == "stale" && !stale_;
  if ((reason != last_reason_ || stale_begins) && !reason.empty()) {
    if (out.log_count < out.log.size()) {
      LogLine& l = out.log[out.log_count++];
      l.level = st_.state == "failed" ? LogLevel::kError : LogLevel::kInfo;
      l.text = state;
      l.text += ": ";
      l.text += reason;
    }
  }
  last_reason_ = reason;
  out.status = st_;
  out.status_due = true;
}

void Planner::fail(const std::string& reason, std::int64_t stamp_ns, Outputs& out) {
  zero(stamp_ns, out);
  publish_status("failed", reason, stamp_ns, out);
  verdict_ = 1;
  out.verdict = verdict_;
}

// All commands zero, a "stale" status naming the cause; x_0 of the phase is kept (a `motion` reference must not
// shift) and stale time does not count towards the phase's timeout.
void Planner::hold_stale(Cause cause, int which, const Inputs& in, Outputs& out) {
  const config::PlannerConfig& pc = setup_.planner;
  // A rejection names the sample's own problem, which may differ from one sample to the next.
  if (cause != cause_ || which != cause_which_ || cause == Cause::kRejectedState || cause == Cause::kRejectedFrame ||
      (cause == Cause::kFault && reason_.find(in.states[static_cast<std::size_t>(which)].fault_reason) == std::string::npos)) {
    cause_ = cause;
    cause_which_ = which;
    reason_.clear();
    const auto w = static_cast<std::size_t>(which);
    switch (cause) {
      case Cause::kRejectedState:
        reason_ = "state of '" + subsystem_names_[w] + "' rejected: " + in.states[w].problem.text() + ": all commands zero";
        break;
      case Cause::kRejectedFrame:
        reason_ = "frame of '" + frame_names_[w] + "' rejected: " + in.frames[w].problem.text() + ": all commands zero";
        break;
      case Cause::kOutOfStep:
        reason_ = "'" + subsystem_names_[w] + "' is out of step with the subsystems coupled to it (applied cycle " +
                  std::to_string(in.states[w].msg.applied_cycle) + ", measured at a different instant or under an older command) for more than " +
                  std::to_string(static_cast<double>(max_wait_ns_) * 1e-9) + " s: all commands zero";
        break;
      case Cause::kDuplicate:
        reason_ = std::to_string(in.states[w].live_writers) + " live writers publish the state of '" + subsystem_names_[w] +
                  "' (two processes of one instance, or a replay onto a live domain): all commands zero";
        break;
      case Cause::kFault:
        reason_ = "'" + subsystem_names_[w] + "' reports a fault (" + in.states[w].fault_reason + "): all commands zero";
        break;
      case Cause::kStaleState:
        reason_ = "state of '" + subsystem_names_[w] + "' is missing or older than " +
                  (pc.subsystems(which).stale_after_s() > 0 ? std::to_string(pc.subsystems(which).stale_after_s()) + " s"
                                                            : std::to_string(pc.stale_after_periods()) + " periods") +
                  ": all commands zero";
        break;
      case Cause::kStaleFrame:
        reason_ = "frame of '" + frame_names_[w] + "' is missing or older than " + std::to_string(pc.frame_stale_s()) +
                  " s: all commands zero";
        break;
      case Cause::kMissingPart:
        reason_ = "frame '" + plans_[phase_].primitives[w].part_name + "' is not provided by its tracker: all commands zero";
        break;
      case Cause::kNotFinite:
        reason_ = std::string("the ") + (which ? "solution" : "task error") + " is not finite this cycle: all commands zero";
        break;
      case Cause::kNone: break;
    }
  }
  char detail[48] = "";
  if (cause == Cause::kRejectedState)
    std::snprintf(detail, sizeof detail, " (%llu rejected so far)", static_cast<unsigned long long>(in.states[static_cast<std::size_t>(which)].rejected));
  else if (cause == Cause::kRejectedFrame)
    std::snprintf(detail, sizeof detail, " (%llu rejected so far)", static_cast<unsigned long long>(in.frames[static_cast<std::size_t>(which)].rejected));
  zero_commands(in.stamp_ns, out);
  publish_status("stale", reason_, in.stamp_ns, out, detail);
  if (!stale_) stale_ = true, stale_since_ = in.now_ns;
  within_ = false;
}

void Planner::pose_of(int i, dq::DualQuaternion& x, Jacobian8& J) {
  blocks_.clear();
  for (int k : slots_[static_cast<std::size_t>(i)].path) {
    const Slot& s = slots_[static_cast<std::size_t>(k)];
    blocks_.push_back({s.mount, s.x, &s.J, s.column});
  }
  kin::compose_chain(blocks_, total_, x, J);
}

void Planner::step(const Inputs& in, Outputs& out) {
  out.status_due = false;
  out.log_count = 0;
  for (CommandOutput& c : out.commands) c.send = false;
  for (FesOutput& f : out.fes) f.send = false;
  out.verdict = verdict_;
  if (verdict_ >= 0) return;
  const config::PlannerConfig& pc = setup_.planner;
  const std::int64_t now = in.now_ns;
  // 1. Freshness. Every received sample was checked on the way in (Inputs::offer_*): a rejected one makes its
  // source stale until a good one arrives; two writers of one state topic too. The first cause found is named.
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (in.states[i].live_writers > 1) return hold_stale(Cause::kDuplicate, static_cast<int>(i), in, out);
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (in.states[i].problem) return hold_stale(Cause::kRejectedState, static_cast<int>(i), in, out);
  const PhasePlan& plan = plans_[phase_];
  for (std::size_t f = 0; f < frame_names_.size(); ++f)
    if (plan.needs_frame[f] && in.frames[f].problem) return hold_stale(Cause::kRejectedFrame, static_cast<int>(f), in, out);
  // A subsystem in fault is stale whatever its last state says (the driver's own verdict comes first).
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (in.states[i].fault) return hold_stale(Cause::kFault, static_cast<int>(i), in, out);
  const double state_stale_s = pc.stale_after_periods() * period_s_ + 0.002;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const StateInput& s = in.states[i];
    const double own = pc.subsystems(static_cast<int>(i)).stale_after_s();
    if (!s.have || static_cast<double>(now - s.received_ns) * 1e-9 > (own > 0 ? own : state_stale_s))
      return hold_stale(Cause::kStaleState, static_cast<int>(i), in, out);
  }
  // Only a phase that references a frame needs it fresh (filling the glass does not need the person).
  for (std::size_t f = 0; f < frame_names_.size(); ++f) {
    const FrameInput& fr = in.frames[f];
    if (plan.needs_frame[f] && (!fr.have || static_cast<double>(now - fr.received_ns) * 1e-9 > pc.frame_stale_s()))
      return hold_stale(Cause::kStaleFrame, static_cast<int>(f), in, out);
  }
  // 1b. Coherence: compute only from a set of states that describe one instant under one cycle. Otherwise send
  // nothing: the coupled subsystems go on with their last common cycle (a straggler catches up), and a pair out of
  // step for longer than max_wait stops altogether — no subsystem moves on alone.
  if (const int behind = out_of_step(in); behind >= 0) {
    if (out_of_step_since_ == 0) out_of_step_since_ = now;
    if (now - out_of_step_since_ > max_wait_ns_) return hold_stale(Cause::kOutOfStep, behind, in, out);
    ++waited_steps_;
    return;
  }
  out_of_step_since_ = 0;
  if (stale_) {
    if (phase_started_) phase_start_ += now - stale_since_;
    stale_ = false;
    cause_ = Cause::kNone;
    char line[64];
    std::snprintf(line, sizeof line, "states fresh again: resuming phase %zu", phase_ + 1);
    log(out, LogLevel::kInfo, line);
  }
  // 2. Subsystem blocks from the published x_i, J_i (sizes were checked against each other on the way in).
  int total = 0;
  for (const StateInput& s : in.states) total += static_cast<int>(s.msg.qdot.size());
  if (total > kMaxBodyDof) {
    zero_commands(in.stamp_ns, out);
    publish_status("failed", "the subsystems have " + std::to_string(total) + " joints together, more than the " +
                                 std::to_string(kMaxBodyDof) + " a whole body may have", in.stamp_ns, out);
    verdict_ = out.verdict = 1;
    return;
  }
  total_ = 0;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    const mw::KinematicState& m = in.states[i].msg;
    s.dof = static_cast<int>(m.qdot.size());
    s.column = total_;
    total_ += s.dof;
    s.x = m.pose.to_dq();
    s.J.resize(8, s.dof);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < s.dof; ++c) s.J(r, c) = m.jacobian[static_cast<std::size_t>(r * s.dof + c)];
    s.vmax = VectorXq::Map(m.velocity_limits.data(), s.dof);
  }
  kin::CdtsState cdts;
  if (left_ >= 0) {
    dq::DualQuaternion x1, x2;
    Jacobian8 J1, J2;
    pose_of(left_, x1, J1);
    pose_of(right_, x2, J2);
    kin::cooperative_task_space(x1, J1, x2, J2, cdts);
    st_.x_r = mw::DualQuaternion::from(cdts.x_r);
    st_.x_a = mw::DualQuaternion::from(cdts.x_a);
  }
  const config::Phase& ph = setup_.task.phases(static_cast<int>(phase_));
  const auto variable = [&](int v, dq::DualQuaternion& x, Jacobian8& J) {
    if (v == kRelative) x = cdts.x_r, J = cdts.J_r;
    else if (v == kAbsolute) x = cdts.x_a, J = cdts.J_a;
    else pose_of(v, x, J);
  };
  // Task poses that follow a subsystem (5.7), then the events received since the last step.
  for (PoseState& ps : poses_) {
    if (ps.mirror_of < 0 || ps.frozen) continue;
    dq::DualQuaternion x;
    Jacobian8 J;
    pose_of(ps.mirror_of, x, J);
    const Vector3d p = dq::translation(x).vec3();
    if (!ps.have_p0) ps.have_p0 = true, ps.p0 = p;
    Vector3d t = ps.base_p;
    t[ps.to_axis] += ps.gain * (p[ps.from_axis] - ps.p0[ps.from_axis]);
    ps.value = dq::from_rotation_translation(ps.value.p, dq::Quaternion::pure(t));
  }
  for (const std::string& e : in.events) raise_event(e, cdts, out);
  const auto condition_holds = [&](const ConditionPlan& c, double& e) {
    if (!c.event.empty()) return std::find(raised_.begin(), raised_.end(), c.event) != raised_.end();
    dq::DualQuaternion x;
    Jacobian8 J;
    variable(c.measure.variable, x, J);
    e = ctrl::make_task(c.measure.kind, x, J, reference(c.measure, x, cdts), 1.0).error.norm();
    return e < c.below;  // NaN never holds
  };
  // 3. Phase start: capture x_0 of every primitive.
  if (!phase_started_) {
    phase_started_ = true;
    phase_start_ = now;
    within_ = false;
    x0_.clear();
    c1_.clear();
    st_.errors.resize(plan.primitives.size());
    for (std::size_t k = 0; k < plan.primitives.size(); ++k) {
      dq::DualQuaternion x;
      Jacobian8 J;
      variable(plan.primitives[k].variable, x, J);
      x0_.push_back(x);
      // Algorithm C.1, lines 1–4, the first time a phase uses it: the hand's first measure and the robot hand then.
      const PrimitivePlan& pp = plan.primitives[k];
      int link = -1;
      if (pp.c1 && pp.of >= 0) {
        for (std::size_t l = 0; l < c1_links_.size(); ++l)
          if (c1_links_[l].of == pp.of && c1_links_[l].variable == pp.variable) link = static_cast<int>(l);
        if (link < 0) {
          dq::DualQuaternion hand0;
          Jacobian8 Jh;
          pose_of(pp.of, hand0, Jh);
          c1_links_.push_back({pp.of, pp.variable, hrc::CooperationFrames(pp.r_tv_m, hand0, x, pp.posture)});
          link = static_cast<int>(c1_links_.size()) - 1;
        }
      }
      c1_.push_back(link);
      st_.errors[k].name = plan.primitives[k].error_name;
      st_.errors[k].error_norm = 0;
    }
    log(out, LogLevel::kInfo,
        "phase " + std::to_string(phase_ + 1) + "/" + std::to_string(setup_.task.phases_size()) + " '" + ph.name() + "'");
  }
  // 4. Tasks per level; columns of subsystems not allowed to move are removed.
  VectorXq mask = VectorXq::Ones(total_);  // fixed capacity: no allocation
  if (!plan.move.empty()) {
    mask.setZero();
    for (const int m : plan.move) {
      const Slot& s = slots_[static_cast<std::size_t>(m)];
      mask.segment(s.column, s.dof).setOnes();
    }
  }
  for (std::size_t h = 0; h < plan.hold.size(); ++h) {
    const auto [sub, joint] = plan.hold[h];
    const Slot& s = slots_[static_cast<std::size_t>(sub)];
    if (joint < s.dof) {
      mask[s.column + joint] = 0.0;
      continue;
    }
    zero_commands(in.stamp_ns, out);
    publish_status("failed", "phase '" + ph.name() + "': hold_joints " + ph.hold_joints(static_cast<int>(h)) + " (the subsystem has " +
                                 std::to_string(s.dof) + " joints)", in.stamp_ns, out);
    verdict_ = out.verdict = 1;
    return;
  }
  levels_.clear();
  VectorXq moving = VectorXq::Zero(total_);  // columns some enabled level may move
  double worst = 0;
  int missing_part = -1;
  std::size_t k = 0;
  for (std::size_t level = 0; level < plan.level_sizes.size(); ++level) {
    const int level_size = plan.level_sizes[level];
    prims_.clear();
    // A level acts only while its condition holds; its errors are reported either way.
    double when_error = 0;
    const bool enabled = !plan.level_when[level].present || condition_holds(plan.level_when[level], when_error);
    VectorXq level_mask = mask;
    if (!plan.level_move[level].empty()) {
      level_mask.setZero();
      for (const int m : plan.level_move[level]) {
        const Slot& s = slots_[static_cast<std::size_t>(m)];
        level_mask.segment(s.column, s.dof) = mask.segment(s.column, s.dof);
      }
    }
    for (int n = 0; n < level_size; ++n, ++k) {
      const PrimitivePlan& pp = plan.primitives[k];
      dq::DualQuaternion x;
      Jacobian8 J;
      variable(pp.variable, x, J);
      dq::DualQuaternion xd;
      ctrl::VectorXt feedforward;
      switch (pp.ref) {
        case PrimitivePlan::Ref::kTarget:
        case PrimitivePlan::Ref::kMotion:
        case PrimitivePlan::Ref::kHold:
        case PrimitivePlan::Ref::kOf:
        case PrimitivePlan::Ref::kPose:
          xd = reference(pp, x0_[k], cdts, c1_[k] >= 0 ? &c1_links_[static_cast<std::size_t>(c1_[k])].frames : nullptr);
          break;
        case PrimitivePlan::Ref::kFrame: {
          const FrameInput& f = in.frames[static_cast<std::size_t>(pp.frame)];
          dq::DualQuaternion frame, before;
          if (!frame_part(f.msg, pp.part, frame)) {
            if (missing_part < 0) missing_part = static_cast<int>(k);
            frame = dq::DualQuaternion::identity();
          }
          xd = frame * pp.offset;
          // u̇_d from the last two frame samples, by their source stamps (held between tracker samples).
          const double dt = static_cast<double>(f.msg.header.stamp_ns - f.prev.header.stamp_ns) * 1e-9;
          if (pp.feedforward && f.have_prev && dt > 0 && dt <= 1.0 && frame_part(f.prev, pp.part, before))
            feedforward = (ctrl::primitive_value(pp.kind, xd) - ctrl::primitive_value(pp.kind, before * pp.offset)) / dt;
          break;
        }
      }
      ctrl::Task t = ctrl::make_task(pp.kind, x, J, xd, pp.gain);
      t.J = t.J * level_mask.asDiagonal();
      t.feedforward = feedforward;
      const double e = t.error.norm();
      if (!(e <= worst)) worst = e;  // NaN propagates (std::max would drop it) and then never reads as done
      mw::PrimitiveError& pe = st_.errors[k];
      pe.error_norm = e;
      const ctrl::VectorXt u = ctrl::primitive_value(pp.kind, x), ud = ctrl::primitive_value(pp.kind, xd);
      pe.value.assign(u.data(), u.data() + u.size());
      pe.reference.assign(ud.data(), ud.data() + ud.size());
      prims_.push_back(t);
    }
    if (!enabled || prims_.empty()) continue;
    moving = moving.cwiseMax(level_mask);
    if (prims_.size() == 1) levels_.push_back(prims_[0]);
    else {
      ctrl::Task s = prims_[0];
      for (std::size_t i = 1; i < prims_.size(); ++i) s = ctrl::stack_tasks({&s, &prims_[i]});
      levels_.push_back(s);
    }
  }
  if (missing_part >= 0) return hold_stale(Cause::kMissingPart, missing_part, in, out);
  // Velocity limits scale the whole solution; position limits lock a joint that would reach its limit within
  // limit_horizon_s (q + q̇·h beyond the limit). The solver tests q + Δq, so q and the limits are given over h.
  ctrl::StepLimits lim;
  lim.max_step.resize(total_);
  lim.q.resize(total_);
  lim.lower.resize(total_);
  lim.upper.resize(total_);
  const double h = pc.limit_horizon_s();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    const mw::KinematicState& m = in.states[i].msg;
    lim.max_step.segment(s.column, s.dof) = s.vmax;
    const bool limited = static_cast<int>(m.lower_limits.size()) == s.dof && static_cast<int>(m.upper_limits.size()) == s.dof &&
                         static_cast<int>(m.q.size()) == s.dof;
    for (int j = 0; j < s.dof; ++j) {
      const auto u = static_cast<std::size_t>(j);
      lim.q[s.column + j] = limited ? m.q[u] / h : 0.0;
      lim.lower[s.column + j] = limited ? m.lower_limits[u] / h : -HUGE_VAL;
      lim.upper[s.column + j] = limited ? m.upper_limits[u] / h : HUGE_VAL;
    }
  }
  // The solution is a joint velocity: the gains are in 1/s (continuous law 3.53 with ẋ_d = 0).
  ctrl::SolveResult r;
  if (levels_.empty()) r.dq = VectorXq::Zero(total_);  // every level waits for its condition: hold still
  else r = ctrl::solve(levels_, plan.solver, lim);
  // A joint that no acting level may move stays exactly still (the inverse of a masked Jacobian leaves ~1e-17 there):
  // the robot's law (5.2) and the person's (5.5) are independent, and a gated level moves nothing.
  r.dq.head(total_) = r.dq.head(total_).cwiseProduct(moving);
  // Inputs are checked, but a degenerate configuration could still give a non-finite error or solution: never
  // publish one, never count it as progress.
  if (!std::isfinite(worst)) return hold_stale(Cause::kNotFinite, 0, in, out);
  if (!r.dq.head(total_).allFinite()) return hold_stale(Cause::kNotFinite, 1, in, out);
  // 5. Commands: one cycle number and one application time for all of them.
  const std::int64_t apply_at = coupled_.empty() ? 0 : in.stamp_ns + apply_delay_ns_;
  ++cycle_;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    CommandOutput& c = out.commands[i];
    // The stamp of the state this command was computed from (the subsystem measures state → command latency
    // from it); validity is counted from now.
    c.send = s.dof > 0;  // a tracked-only person has nothing to command
    if (!c.send) continue;
    c.msg.header.stamp_ns = in.states[i].msg.header.stamp_ns;
    c.msg.header.seq = ++s.command_seq;
    c.msg.qdot.assign(r.dq.data() + s.column, r.dq.data() + s.column + s.dof);
    c.msg.valid_until_ns = in.stamp_ns + kCommandValidityNs;
    c.msg.cycle = cycle_;
    c.msg.apply_at_ns = apply_at;
  }
  emit_fes(in, out);
  // 6. Completion (a condition, a duration, or every error within tolerance for dwell_s), timeout.
  const double t_phase = static_cast<double>(now - phase_start_) * 1e-9;
  const bool timed = plan.duration_s > 0;
  double until_error = 0;
  const bool until = plan.until.present && condition_holds(plan.until, until_error);
  if (until || (!plan.until.present && (timed ? t_phase >= plan.duration_s : worst < plan.tolerance))) {
    if (!within_) within_ = true, within_since_ = now;
    if (until || timed || static_cast<double>(now - within_since_) * 1e-9 >= plan.dwell_s) {
      log(out, LogLevel::kInfo, "phase '" + ph.name() + "' done in " + std::to_string(t_phase) + " s, error " +
                                    std::to_string(until ? until_error : worst));
      for (const ActionPlan& a : plan.on_done) {
        if (a.fes >= 0) {
          fes_active_[static_cast<std::size_t>(a.fes)] = true;
          fes_hand_open_[static_cast<std::size_t>(a.fes)] = a.hand_open;
          log(out, LogLevel::kInfo, "FES of '" + fes_names_[static_cast<std::size_t>(a.fes)] + "': " + (a.hand_open ? "hand open" : "hand closed"));
        }
        if (!a.event.empty()) raise_event(a.event, cdts, out);
      }
      emit_fes(in, out);
      ++phase_;
      phase_started_ = false;
      if (phase_ == static_cast<std::size_t>(setup_.task.phases_size())) {
        zero_commands(in.stamp_ns, out, true);  // the end of a motion: the pair stops together, like it moved
        publish_status("done", "all phases complete", in.stamp_ns, out);
        verdict_ = out.verdict = 0;
      }
      return;
    }
  } else {
    within_ = false;
  }
  if (!timed && t_phase > plan.timeout_s) {
    zero_commands(in.stamp_ns, out);
    publish_status("failed", "phase '" + ph.name() + "' timed out after " + std::to_string(plan.timeout_s) + " s, error " +
                                 std::to_string(worst), in.stamp_ns, out);
    verdict_ = out.verdict = 1;
    return;
  }
  if (!have_running_status_ || now - last_running_status_ >= kRunningStatusPeriodNs) {
    have_running_status_ = true;
    last_running_status_ = now;
    publish_status("running", "", in.stamp_ns, out);
  }
}

}  // namespace duet::plan
