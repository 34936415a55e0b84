// SPDX-License-Identifier: Apache-2.0
#include "duet/plan/task_plan.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "duet/dq/decompositional.hpp"
#include "duet/kin/robot_description.hpp"
#include "constraints.hpp"
#include "task_names.hpp"

namespace duet::plan {
namespace {

using Index = std::map<std::string, int>;

// Name → index tables of one plan, used while parsing it.
struct Names {
  Index slot, frame, pose, fes;
};

void add_slots(TaskPlan& tp, Names& n) {
  const config::PlannerConfig& pc = tp.setup.planner;
  tp.slots.resize(static_cast<std::size_t>(pc.subsystems_size()));
  for (int i = 0; i < pc.subsystems_size(); ++i) {
    SlotPlan& s = tp.slots[static_cast<std::size_t>(i)];
    const auto& ref = pc.subsystems(i);
    tp.subsystem_names.push_back(ref.instance());
    s.parent = ref.parent().empty() ? -1 : n.slot.at(ref.parent());
    s.mount = kin::frame_from_config(ref.mount(), tp.setup.origin, "mount");
    s.stale_after_s = ref.stale_after_s();
    n.slot[ref.instance()] = i;
  }
  for (std::size_t i = 0; i < tp.slots.size(); ++i) {
    for (int k = static_cast<int>(i); k >= 0; k = tp.slots[static_cast<std::size_t>(k)].parent) tp.slots[i].path.push_back(k);
    std::reverse(tp.slots[i].path.begin(), tp.slots[i].path.end());
  }
  if (!pc.left_arm().empty()) tp.left = n.slot.at(pc.left_arm()), tp.right = n.slot.at(pc.right_arm());
}

// Coupled subsystems: the grasp's pair, or all; a source with its own (slower) rate or a state topic of its own —
// a person's hand — is never held to the planner's cycle.
void add_coherence(TaskPlan& tp) {
  const config::PlannerConfig& pc = tp.setup.planner;
  const CoherencePlan co = coherence_plan(pc);
  tp.apply_delay_ns = co.apply_delay_ns;
  tp.max_skew_ns = co.max_skew_ns;
  tp.max_wait_ns = co.max_wait_ns;
  const auto own_rate = [&](int i) { return pc.subsystems(i).stale_after_s() > 0 || !pc.subsystems(i).state_topic().empty(); };
  if (co.couple == "pair" && tp.left >= 0 && !own_rate(tp.left) && !own_rate(tp.right))
    tp.coupled = {std::min(tp.left, tp.right), std::max(tp.left, tp.right)};
  if (co.couple == "all")
    for (int i = 0; i < pc.subsystems_size(); ++i)
      if (!own_rate(i)) tp.coupled.push_back(i);
}

// Frames of other components named by `from` references (one source per component), task poses (x_task), then
// the FES targets of the actions.
void add_sources(TaskPlan& tp, Names& n) {
  for (const auto& ph : tp.setup.task.phases())
    for (const auto& l : ph.levels())
      for (const auto& p : l.primitives()) {
        if (!p.has_from() || n.frame.count(p.from().instance())) continue;
        n.frame[p.from().instance()] = static_cast<int>(tp.frame_names.size());
        tp.frame_names.push_back(p.from().instance());
      }
  for (const auto& c : tp.setup.task.poses()) {
    PosePlan& ps = tp.poses.emplace_back();
    ps.name = c.name();
    ps.value = kin::frame_from_config(c.value(), tp.setup.origin, "poses." + c.name() + ".value");
    ps.freeze_on = c.freeze_on();
    ps.base_p = dq::translation(ps.value).vec3();
    if (c.has_mirror()) {
      ps.mirror_of = n.slot.at(c.mirror().of());
      ps.from_axis = detail::axis_of(c.mirror().from_axis(), 0, "mirror.from_axis");
      ps.to_axis = detail::axis_of(c.mirror().to_axis(), 2, "mirror.to_axis");
      ps.gain = c.mirror().gain() != 0 ? c.mirror().gain() : 2.0;
    }
    n.pose[c.name()] = static_cast<int>(tp.poses.size()) - 1;
  }
  // Tracked people a distance constraint refers to are frame sources too.
  const auto constraint_sources = [&](const auto& cs) {
    for (const auto& c : cs) {
      for (const auto* f : {&c.robot(), &c.other()})
        if (!f->person().empty() && !n.frame.count(f->person())) {
          n.frame[f->person()] = static_cast<int>(tp.frame_names.size());
          tp.frame_names.push_back(f->person());
        }
    }
  };
  constraint_sources(tp.setup.task.constraints());
  for (const auto& ph : tp.setup.task.phases()) constraint_sources(ph.constraints());
  for (const auto& ph : tp.setup.task.phases())
    for (const auto& a : ph.on_done())
      if (!a.fes().empty() && !n.fes.count(a.fes())) {
        n.fes[a.fes()] = static_cast<int>(tp.fes_names.size());
        tp.fes_names.push_back(a.fes());
      }
  for (const std::string& f : tp.fes_names) tp.fes_slot.push_back(n.slot.count(f) ? n.slot.at(f) : -1);  // the arm, when in the chain
}

void set_reference(const config::Primitive& p, const std::string& origin, const Names& n, PrimitivePlan& pp, PhasePlan& plan) {
  const auto variable_of = [&](const std::string& v) { return v == "relative" ? kRelative : v == "absolute" ? kAbsolute : n.slot.at(v); };
  if (p.has_from()) {
    pp.offset = kin::frame_from_config(p.from().offset(), origin, "from.offset");
    pp.part = detail::part_of(p.from().part(), "from.part");
    pp.frame = n.frame.at(p.from().instance());
    pp.part_name = p.from().instance() + "." + (p.from().part().empty() ? "hand" : p.from().part());
    plan.needs_frame[static_cast<std::size_t>(pp.frame)] = true;
  }
  if (p.has_of()) {
    pp.of = variable_of(p.of().variable());
    pp.offset = kin::frame_from_config(p.of().offset(), origin, "of.offset");
    pp.pose = p.of().pose().empty() ? -1 : n.pose.at(p.of().pose());
    pp.conjugate = p.of().conjugate();
    if (p.of().has_cooperation()) {
      pp.c1 = true;
      pp.posture = p.of().cooperation().posture() == "facing" ? hrc::Posture::kFacing : hrc::Posture::kMimicking;
      const auto& r = p.of().cooperation().r_tv_m();
      if (r.size() == 4) {
        const double norm = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);  // checked unit at load
        pp.r_tv_m = dq::Quaternion{r[0] / norm, r[1] / norm, r[2] / norm, r[3] / norm};
      }
    }
  }
  if (!p.pose().empty()) pp.pose = n.pose.at(p.pose());
}

PrimitivePlan parse_primitive(const config::Primitive& p, const std::string& origin, const Names& n, PhasePlan& plan) {
  PrimitivePlan pp;
  pp.kind = detail::kind_of(p.kind(), "primitive");
  pp.variable = p.variable() == "relative" ? kRelative : p.variable() == "absolute" ? kAbsolute : n.slot.at(p.variable());
  pp.target = kin::frame_from_config(p.target(), origin, "target");
  pp.motion = kin::frame_from_config(p.motion(), origin, "motion");
  pp.ref = p.target_size()     ? PrimitivePlan::Ref::kTarget
           : p.motion_size()   ? PrimitivePlan::Ref::kMotion
           : p.has_from()      ? PrimitivePlan::Ref::kFrame
           : p.has_of()        ? PrimitivePlan::Ref::kOf
           : !p.pose().empty() ? PrimitivePlan::Ref::kPose
                               : PrimitivePlan::Ref::kHold;
  set_reference(p, origin, n, pp, plan);
  pp.gain = p.gain() > 0 ? p.gain() : 1.0;
  pp.feedforward = p.feedforward();
  pp.error_name = p.variable() + ":" + (p.kind().empty() ? "dual_position" : p.kind());
  return pp;
}

ConditionPlan parse_condition(const config::Condition& c, const std::string& origin, const Names& n, PhasePlan& plan) {
  ConditionPlan cp;
  cp.present = true;
  cp.event = c.event();
  if (c.has_measure()) cp.measure = parse_primitive(c.measure(), origin, n, plan);
  cp.below = c.below();
  return cp;
}

// The task's constraints and the phase's, the frames they read marked as needed by the phase.
void add_constraints(const TaskPlan& tp, const Names& n, const config::Phase& ph, PhasePlan& plan) {
  for (const auto* cs : {&tp.setup.task.constraints(), &ph.constraints()})
    for (const auto& c : *cs) plan.constraints.push_back(detail::parse_constraint(c, n.slot, n.frame));  // sources: add_sources
  plan.limit_horizon_s = tp.limit_horizon_s;
  for (std::size_t i = 0; i < plan.constraints.size(); ++i) {
    const ConstraintPlan& c = plan.constraints[i];
    if (c.kind == ConstraintPlan::Kind::kJointLimits) plan.limit_horizon_s = 1.0 / c.eta;
    if (c.kind != ConstraintPlan::Kind::kDistance) continue;
    plan.distance_rows.push_back(static_cast<int>(i));
    if (c.other.where == ConstraintPlan::Where::kPerson) {  // two rows: her last sample and her position now
      plan.distance_rows.push_back(static_cast<int>(i));
      plan.needs_frame[static_cast<std::size_t>(c.other.index)] = true;
    }
  }
}

PhasePlan parse_phase(const config::Phase& ph, const TaskPlan& tp, const Names& n) {
  const std::string& origin = tp.setup.origin;
  PhasePlan plan;
  plan.name = ph.name();
  plan.needs_frame.assign(tp.frame_names.size(), false);
  for (const auto& l : ph.levels()) {
    plan.level_sizes.push_back(l.primitives_size());
    for (const auto& p : l.primitives()) plan.primitives.push_back(parse_primitive(p, origin, n, plan));
    plan.level_when.push_back(l.has_when() ? parse_condition(l.when(), origin, n, plan) : ConditionPlan{});
    auto& lm = plan.level_move.emplace_back();
    for (const auto& m : l.move()) lm.push_back(n.slot.at(m));
  }
  if (ph.has_until()) plan.until = parse_condition(ph.until(), origin, n, plan);
  for (const auto& a : ph.on_done()) plan.on_done.push_back({a.fes().empty() ? -1 : n.fes.at(a.fes()), a.hand_open(), a.event()});
  for (const auto& m : ph.move()) plan.move.push_back(n.slot.at(m));
  for (const auto& h : ph.hold_joints()) {
    plan.hold.push_back(detail::held_joint(h, n.slot, "hold_joints"));
    plan.hold_names.push_back(h);
  }
  plan.solver.inverse.kind = ph.inverse() == "pinv" ? ctrl::InverseKind::kPseudoInverse : ctrl::InverseKind::kDampedLeastSquares;
  plan.solver.inverse.damping = ph.damping() > 0 ? ph.damping() : 0.01;
  plan.qp_law = ph.law() == "qp";
  add_constraints(tp, n, ph, plan);
  plan.tolerance = ph.tolerance() > 0 ? ph.tolerance() : 1e-3;
  plan.dwell_s = ph.dwell_s() > 0 ? ph.dwell_s() : 0.2;
  plan.timeout_s = ph.timeout_s() > 0 ? ph.timeout_s() : 60;
  plan.duration_s = ph.duration_s();
  return plan;
}

}  // namespace

TaskPlan make_task_plan(PlannerSetup setup) {
  TaskPlan tp;
  tp.setup = std::move(setup);
  const config::PlannerConfig& pc = tp.setup.planner;
  tp.period_s = 1.0 / pc.rate_hz();
  tp.state_stale_s = pc.stale_after_periods() * tp.period_s + 0.002;
  tp.frame_stale_s = pc.frame_stale_s();
  tp.limit_horizon_s = pc.limit_horizon_s();
  Names n;
  add_slots(tp, n);
  add_coherence(tp);
  add_sources(tp, n);
  for (const auto& ph : tp.setup.task.phases()) {
    tp.phases.push_back(parse_phase(ph, tp, n));
    tp.most_primitives = std::max(tp.most_primitives, tp.phases.back().primitives.size());
  }
  return tp;
}

}  // namespace duet::plan
