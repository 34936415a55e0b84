// SPDX-License-Identifier: Apache-2.0
#include "duet/plan/planner.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "duet/dq/decompositional.hpp"
#include "duet/error.hpp"
#include "duet/mw/jacobian_layout.hpp"
#include "constraints.hpp"
#include "hold_reason.hpp"

namespace duet::plan {
namespace {

bool frame_part(const mw::HumanState& m, Part p, dq::DualQuaternion& x) {
  switch (p) {
    case Part::kHand: x = m.hand.to_dq(); return true;
    case Part::kWrist: x = m.wrist.to_dq(); return m.has_wrist;
    case Part::kElbow: x = m.elbow.to_dq(); return m.has_elbow;
  }
  return false;
}

PlannerState initial_state(const TaskPlan& p) {
  PlannerState s;
  s.poses.resize(p.poses.size());
  for (std::size_t i = 0; i < p.poses.size(); ++i) s.poses[i].value = p.poses[i].value;
  s.dof.assign(p.slots.size(), 0);
  s.command_seq.assign(p.slots.size(), 0);
  s.fes_active.assign(p.fes_names.size(), false);
  s.fes_hand_open.assign(p.fes_names.size(), false);
  s.fes_seq.assign(p.fes_names.size(), 0);
  s.x0.reserve(p.most_primitives);
  s.c1.reserve(p.most_primitives);
  s.status.task = p.setup.task.name();
  s.status.errors.reserve(p.most_primitives);
  s.reason.reserve(512);
  s.last_reason.reserve(512);
  s.relaxed.reserve(128);
  s.status.reason.reserve(512);
  return s;
}

}  // namespace

Planner::Planner(PlannerSetup setup)
    : plan_(std::make_shared<const TaskPlan>(make_task_plan(std::move(setup)))), state_(initial_state(*plan_)) {
  ws_.slots.resize(plan_->slots.size());
  ws_.blocks.reserve(plan_->slots.size());
  ws_.levels.reserve(plan_->most_primitives);
  ws_.prims.reserve(plan_->most_primitives);
}

void Planner::restore(const PlannerState& s) {
  const TaskPlan& p = *plan_;
  DUET_THROW_UNLESS(ConfigError,
                    s.poses.size() == p.poses.size() && s.dof.size() == p.slots.size() && s.command_seq.size() == p.slots.size() &&
                        s.fes_active.size() == p.fes_names.size() && s.fes_hand_open.size() == p.fes_names.size() &&
                        s.fes_seq.size() == p.fes_names.size() && s.phase <= p.phases.size() && s.x0.size() == s.c1.size(),
                    "planner restore: the state does not belong to a planner of task '", p.setup.task.name(), "' (",
                    p.setup.origin, ")");
  state_ = s;
}

// ---- The step -----------------------------------------------------------------------------------------------

void Planner::step(const Inputs& in, Outputs& out) {
  begin_step(out);
  if (finished()) return;
  demand_sized(in);
  if (!inputs_fresh(in, out) || !coupled_in_step(in, out)) return;
  resume_after_hold(in.now_ns, out);
  if (!read_subsystems(in, out)) return;
  follow_task_poses(in, out);
  if (!state_.phase_started) start_phase(in.now_ns, out);
  if (!build_levels(in, out) || !solve_levels(in, out)) return;
  write_commands(in, out);
  emit_fes(in, out);
  complete_or_go_on(in, out);
}

void Planner::begin_step(Outputs& out) const {
  out.status_due = false;
  out.log_count = 0;
  for (CommandOutput& c : out.commands) c.send = false;
  for (FesOutput& f : out.fes) f.send = false;
  out.verdict = state_.verdict;
}

void Planner::demand_sized(const Inputs& in) const {
  DUET_DEMAND(in.states.size() == plan_->slots.size());
  DUET_DEMAND(in.frames.size() == plan_->frame_names.size());
}

// 1. Freshness. Every received sample was checked on the way in (Inputs::offer_*): a rejected one makes its source
// stale until a good one arrives; two writers of one state topic too. The first cause found is named.
bool Planner::inputs_fresh(const Inputs& in, Outputs& out) {
  const TaskPlan& p = *plan_;
  const PhasePlan& phase = p.phases[state_.phase];
  const auto n = static_cast<int>(p.slots.size());
  for (int i = 0; i < n; ++i)
    if (in.states[static_cast<std::size_t>(i)].live_writers > 1) return hold(HoldCause::kDuplicate, i, in, out);
  for (int i = 0; i < n; ++i)
    if (in.states[static_cast<std::size_t>(i)].problem) return hold(HoldCause::kRejectedState, i, in, out);
  for (std::size_t f = 0; f < p.frame_names.size(); ++f)
    if (phase.needs_frame[f] && in.frames[f].problem) return hold(HoldCause::kRejectedFrame, static_cast<int>(f), in, out);
  // A subsystem in fault is stale whatever its last state says (the driver's own verdict comes first).
  for (int i = 0; i < n; ++i)
    if (in.states[static_cast<std::size_t>(i)].fault) return hold(HoldCause::kFault, i, in, out);
  for (int i = 0; i < n; ++i) {
    const StateInput& s = in.states[static_cast<std::size_t>(i)];
    const double own = p.slots[static_cast<std::size_t>(i)].stale_after_s;
    if (!s.have || static_cast<double>(in.now_ns - s.received_ns) * 1e-9 > (own > 0 ? own : p.state_stale_s))
      return hold(HoldCause::kStaleState, i, in, out);
  }
  // Only a phase that references a frame needs it fresh (filling the glass does not need the person).
  for (std::size_t f = 0; f < p.frame_names.size(); ++f) {
    const FrameInput& fr = in.frames[f];
    if (phase.needs_frame[f] && (!fr.have || static_cast<double>(in.now_ns - fr.received_ns) * 1e-9 > p.frame_stale_s))
      return hold(HoldCause::kStaleFrame, static_cast<int>(f), in, out);
  }
  return true;
}

// 1b. Coherence: compute only from a set of states that describe one instant under one cycle. Otherwise send
// nothing: the coupled subsystems go on with their last common cycle (a straggler catches up), and a pair out of
// step for longer than max_wait stops altogether — no subsystem moves on alone.
bool Planner::coupled_in_step(const Inputs& in, Outputs& out) {
  const int behind = out_of_step(in);
  if (behind < 0) {
    state_.out_of_step_since_ns = 0;
    return true;
  }
  if (state_.out_of_step_since_ns == 0) state_.out_of_step_since_ns = in.now_ns;
  if (in.now_ns - state_.out_of_step_since_ns > plan_->max_wait_ns) return hold(HoldCause::kOutOfStep, behind, in, out);
  ++state_.waited_steps;
  return false;
}

void Planner::resume_after_hold(std::int64_t now, Outputs& out) {
  if (!state_.stale) return;
  if (state_.phase_started) state_.phase_start_ns += now - state_.stale_since_ns;  // stale time does not count
  state_.stale = false;
  state_.cause = HoldCause::kNone;
  char line[64];
  std::snprintf(line, sizeof line, "states fresh again: resuming phase %zu", state_.phase + 1);
  log(out, LogLevel::kInfo, line);
}

// 2. Subsystem blocks from the published x_i, J_i (sizes were checked against each other on the way in), and the
// cooperative variables.
bool Planner::read_subsystems(const Inputs& in, Outputs& out) {
  int total = 0;
  for (const StateInput& s : in.states) total += static_cast<int>(s.msg.qdot.size());
  if (total > kMaxBodyDof) {
    end_failed("the subsystems have " + std::to_string(total) + " joints together, more than the " +
                   std::to_string(kMaxBodyDof) + " a whole body may have", in.stamp_ns, out);
    return false;
  }
  ws_.total = 0;
  for (std::size_t i = 0; i < plan_->slots.size(); ++i) {
    Workspace::SlotView& s = ws_.slots[i];
    const mw::KinematicState& m = in.states[i].msg;
    const int dof = state_.dof[i] = static_cast<int>(m.qdot.size());
    s.column = ws_.total;
    ws_.total += dof;
    s.x = m.pose.to_dq();
    mw::unpack_jacobian(m.jacobian, dof, s.J);
    s.vmax = VectorXq::Map(m.velocity_limits.data(), dof);
  }
  ws_.cdts = kin::CdtsState{};
  if (plan_->left >= 0) {
    dq::DualQuaternion x1, x2;
    Jacobian8 J1, J2;
    pose_of(plan_->left, x1, J1);
    pose_of(plan_->right, x2, J2);
    kin::cooperative_task_space(x1, J1, x2, J2, ws_.cdts);
    state_.status.x_r = mw::DualQuaternion::from(ws_.cdts.x_r);
    state_.status.x_a = mw::DualQuaternion::from(ws_.cdts.x_a);
  }
  return true;
}

// Task poses that follow a subsystem (5.7), then the events received since the last step.
void Planner::follow_task_poses(const Inputs& in, Outputs& out) {
  for (std::size_t i = 0; i < plan_->poses.size(); ++i) {
    const PosePlan& pp = plan_->poses[i];
    PoseValue& pv = state_.poses[i];
    if (pp.mirror_of < 0 || pv.frozen) continue;
    dq::DualQuaternion x;
    Jacobian8 J;
    pose_of(pp.mirror_of, x, J);
    const Vector3d p = dq::translation(x).vec3();
    if (!pv.have_p0) pv.have_p0 = true, pv.p0 = p;
    Vector3d t = pp.base_p;
    t[pp.to_axis] += pp.gain * (p[pp.from_axis] - pv.p0[pp.from_axis]);
    pv.value = dq::from_rotation_translation(pv.value.p, dq::Quaternion::pure(t));
  }
  for (const std::string& e : in.events) raise_event(e, out);
}

// 3. Phase start: capture x_0 of every primitive, and set algorithm C.1 up (lines 1–4) the first time a phase
// uses it: the hand's first measure and the robot hand then.
void Planner::start_phase(std::int64_t now, Outputs& out) {
  const PhasePlan& phase = plan_->phases[state_.phase];
  state_.phase_started = true;
  state_.phase_start_ns = now;
  state_.within = false;
  state_.x0.clear();
  state_.c1.clear();
  state_.status.errors.resize(phase.primitives.size());
  for (std::size_t k = 0; k < phase.primitives.size(); ++k) {
    const PrimitivePlan& pp = phase.primitives[k];
    dq::DualQuaternion x;
    Jacobian8 J;
    variable(pp.variable, x, J);
    state_.x0.push_back(x);
    int link = -1;
    if (pp.c1 && pp.of >= 0) {
      for (std::size_t l = 0; l < state_.c1_links.size(); ++l)
        if (state_.c1_links[l].of == pp.of && state_.c1_links[l].variable == pp.variable) link = static_cast<int>(l);
      if (link < 0) {
        dq::DualQuaternion hand0;
        Jacobian8 Jh;
        pose_of(pp.of, hand0, Jh);
        state_.c1_links.push_back({pp.of, pp.variable, hrc::CooperationFrames(pp.r_tv_m, hand0, x, pp.posture)});
        link = static_cast<int>(state_.c1_links.size()) - 1;
      }
    }
    state_.c1.push_back(link);
    state_.status.errors[k].name = pp.error_name;
    state_.status.errors[k].error_norm = 0;
  }
  log(out, LogLevel::kInfo,
      "phase " + std::to_string(state_.phase + 1) + "/" + std::to_string(plan_->phases.size()) + " '" + phase.name + "'");
}

// 4. Tasks per level: the primitives' tasks with the columns of subsystems not allowed to move removed, stacked
// within a level (augmented), one task per enabled level (prioritized). A level acts only while its condition
// holds; its errors are reported either way.
bool Planner::build_levels(const Inputs& in, Outputs& out) {
  const PhasePlan& phase = plan_->phases[state_.phase];
  VectorXq mask = VectorXq::Ones(ws_.total);  // fixed capacity: no allocation
  if (!phase.move.empty()) {
    mask.setZero();
    for (const int m : phase.move) mask.segment(ws_.slots[static_cast<std::size_t>(m)].column, state_.dof[static_cast<std::size_t>(m)]).setOnes();
  }
  for (std::size_t h = 0; h < phase.hold.size(); ++h) {
    const auto [sub, joint] = phase.hold[h];
    const int dof = state_.dof[static_cast<std::size_t>(sub)];
    if (joint >= dof) {
      end_failed("phase '" + phase.name + "': hold_joints " + phase.hold_names[h] + " (the subsystem has " + std::to_string(dof) + " joints)",
                 in.stamp_ns, out);
      return false;
    }
    mask[ws_.slots[static_cast<std::size_t>(sub)].column + joint] = 0.0;
  }
  ws_.levels.clear();
  ws_.moving = VectorXq::Zero(ws_.total);
  ws_.worst = 0;
  int missing_part = -1;
  std::size_t k = 0;
  for (std::size_t level = 0; level < phase.level_sizes.size(); ++level) {
    double when_error = 0;
    const bool enabled = !phase.level_when[level].present || condition_holds(phase.level_when[level], when_error);
    VectorXq level_mask = mask;
    if (!phase.level_move[level].empty()) {
      level_mask.setZero();
      for (const int m : phase.level_move[level]) {
        const int c = ws_.slots[static_cast<std::size_t>(m)].column, n = state_.dof[static_cast<std::size_t>(m)];
        level_mask.segment(c, n) = mask.segment(c, n);
      }
    }
    ws_.prims.clear();
    for (int n = 0; n < phase.level_sizes[level]; ++n, ++k) {
      ws_.prims.push_back(primitive_task(k, in, missing_part));
      ws_.prims.back().J = ws_.prims.back().J * level_mask.asDiagonal();
    }
    if (!enabled || ws_.prims.empty()) continue;
    ws_.moving = ws_.moving.cwiseMax(level_mask);
    if (ws_.prims.size() == 1) {
      ws_.levels.push_back(ws_.prims[0]);
      continue;
    }
    ctrl::Task s = ws_.prims[0];
    for (std::size_t i = 1; i < ws_.prims.size(); ++i) s = ctrl::stack_tasks({&s, &ws_.prims[i]});
    ws_.levels.push_back(s);
  }
  if (missing_part >= 0) return hold(HoldCause::kMissingPart, missing_part, in, out);
  return true;
}

ctrl::Task Planner::primitive_task(std::size_t k, const Inputs& in, int& missing_part) {
  const PrimitivePlan& pp = plan_->phases[state_.phase].primitives[k];
  dq::DualQuaternion x;
  Jacobian8 J;
  variable(pp.variable, x, J);
  dq::DualQuaternion xd;
  ctrl::VectorXt feedforward;
  if (pp.ref != PrimitivePlan::Ref::kFrame) {
    const int link = state_.c1[k];
    xd = reference(pp, state_.x0[k], link >= 0 ? &state_.c1_links[static_cast<std::size_t>(link)].frames : nullptr);
  } else {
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
  }
  ctrl::Task t = ctrl::make_task(pp.kind, x, J, xd, pp.gain);
  t.feedforward = feedforward;
  const double e = t.error.norm();
  if (!(e <= ws_.worst)) ws_.worst = e;  // NaN propagates (std::max would drop it) and then never reads as done
  mw::PrimitiveError& pe = state_.status.errors[k];
  pe.error_norm = e;
  const ctrl::VectorXt u = ctrl::primitive_value(pp.kind, x), ud = ctrl::primitive_value(pp.kind, xd);
  pe.value.assign(u.data(), u.data() + u.size());
  pe.reference.assign(ud.data(), ud.data() + ud.size());
  return t;
}

// Velocity limits scale the whole solution; position limits lock a joint that would reach its limit within
// limit_horizon_s (q + q̇·h beyond the limit). The solver tests q + Δq, so q and the limits are given over h.
ctrl::StepLimits Planner::step_limits(const Inputs& in) const {
  ctrl::StepLimits lim;
  lim.max_step.resize(ws_.total);
  lim.q.resize(ws_.total);
  lim.lower.resize(ws_.total);
  lim.upper.resize(ws_.total);
  const PhasePlan& phase = plan_->phases[state_.phase];
  const double h = phase.limit_horizon_s;
  for (std::size_t i = 0; i < plan_->slots.size(); ++i) {
    const int column = ws_.slots[i].column, dof = state_.dof[i];
    const mw::KinematicState& m = in.states[i].msg;
    lim.max_step.segment(column, dof) = ws_.slots[i].vmax;
    for (const ConstraintPlan& c : phase.constraints)
      if (c.kind == ConstraintPlan::Kind::kVelocityLimit && c.subsystem == static_cast<int>(i))
        lim.max_step.segment(column, dof) = lim.max_step.segment(column, dof).cwiseMin(c.max_velocity);
    const bool limited = static_cast<int>(m.lower_limits.size()) == dof && static_cast<int>(m.upper_limits.size()) == dof &&
                         static_cast<int>(m.q.size()) == dof;
    for (int j = 0; j < dof; ++j) {
      const auto u = static_cast<std::size_t>(j);
      lim.q[column + j] = limited ? m.q[u] / h : 0.0;
      lim.lower[column + j] = limited ? m.lower_limits[u] / h : -HUGE_VAL;
      lim.upper[column + j] = limited ? m.upper_limits[u] / h : HUGE_VAL;
    }
  }
  return lim;
}

// The solution is a joint velocity: the gains are in 1/s (continuous law 3.53 with ẋ_d = 0).
bool Planner::solve_levels(const Inputs& in, Outputs& out) {
  ctrl::SolveResult& r = ws_.solution;
  if (ws_.levels.empty()) r = ctrl::SolveResult{VectorXq::Zero(ws_.total)};  // every level waits for its condition: hold still
  else if (plan_->phases[state_.phase].qp_law) {
    if (!constraint_rows(in, out)) return false;
    r = ctrl::solve_qp(ws_.levels, plan_->phases[state_.phase].solver, step_limits(in), ws_.qp, ws_.rows);
    // No step keeps every hard row: nothing moves, and the status says which constraint could not be met.
    if (r.status == ctrl::SolveStatus::kInvalid && r.infeasible_constraint >= 0)
      return hold(HoldCause::kConstraint, plan_->phases[state_.phase].distance_rows[static_cast<std::size_t>(r.infeasible_constraint)], in, out);
  } else {
    r = ctrl::solve(ws_.levels, plan_->phases[state_.phase].solver, step_limits(in));
  }
  // A joint that no acting level may move stays exactly still (the inverse of a masked Jacobian leaves ~1e-17 there):
  // the robot's law (5.2) and the person's (5.5) are independent, and a gated level moves nothing.
  r.dq.head(ws_.total) = r.dq.head(ws_.total).cwiseProduct(ws_.moving);
  // Inputs are checked, but a degenerate configuration could still give a non-finite error or solution: never
  // publish one, never count it as progress.
  if (!std::isfinite(ws_.worst)) return hold(HoldCause::kNotFinite, 0, in, out);
  if (!r.dq.head(ws_.total).allFinite()) return hold(HoldCause::kNotFinite, 1, in, out);
  return true;
}

// Each distance constraint's two sides this cycle — a point on a subsystem (its whole-body tip ⊗ the point), a
// tracked person's part (its velocity from the last two samples, the residual of the paper) or the world — and
// the row between them.
bool Planner::constraint_rows(const Inputs& in, Outputs& out) {
  const PhasePlan& phase = plan_->phases[state_.phase];
  ws_.rows.clear();
  for (std::size_t i = 0; i < phase.distance_rows.size(); ++i) {
    const int k = phase.distance_rows[i];
    // A person's constraint is listed twice (its two rows, pushed together below): once is its turn.
    if (i > 0 && phase.distance_rows[i - 1] == k) continue;
    const ConstraintPlan& c = phase.constraints[static_cast<std::size_t>(k)];
    detail::PointNow robot, other;
    dq::Quaternion robot_r, other_r;
    if (!constraint_point(c.robot, in, robot, robot_r) || !constraint_point(c.other, in, other, other_r)) {
      if (!detail::missing_state_frame(c, in.states, plan_->subsystem_names).empty()) return hold(HoldCause::kMissingStateFrame, k, in, out);
      return hold(HoldCause::kConstraint, -1 - k, in, out);
    }
    double d = 0;
    if (c.shape == ConstraintPlan::Shape::kSegment) {
      detail::PointNow robot_to, other_to;
      if (!subsystem_point(c.robot.index, c.robot.to_frame, c.robot.to_point, in, robot_to, robot_r))
        return hold(HoldCause::kMissingStateFrame, k, in, out);
      if (c.other.where == ConstraintPlan::Where::kPerson) {
        if (!person_point(c.other.index, c.other.to_part, c.other.to_point, in, other_to, other_r)) return hold(HoldCause::kConstraint, -1 - k, in, out);
        person_segment_rows(c, robot, robot_to, other, other_to, in);
        continue;
      }
      if (!subsystem_point(c.other.index, c.other.to_frame, c.other.to_point, in, other_to, other_r))
        return hold(HoldCause::kMissingStateFrame, k, in, out);
      ws_.rows.push_back(detail::segment_row(c, robot, robot_to, other, other_to, d));
      continue;
    }
    if (c.other.where != ConstraintPlan::Where::kPerson) {
      ws_.rows.push_back(detail::distance_row(c, robot, other, other_r, d, robot_r));
      continue;
    }
    // A person is seen in samples (a tracker at 10-100 Hz) and moves between them: kept off both the last sample
    // (which holds until the next, no residual) and where that sample's velocity puts her now — or reaction_s
    // later, the time the robot takes to answer — (with it as the residual): the first bounds what anyone reading
    // the samples measures, the second makes the robot yield ahead of the next sample instead of after it.
    detail::PointNow held = other;
    held.velocity.setZero();
    ws_.rows.push_back(detail::distance_row(c, robot, held, other_r, d));
    const FrameInput& f = in.frames[static_cast<std::size_t>(c.other.index)];
    const double age = std::clamp(static_cast<double>(in.stamp_ns - f.msg.header.stamp_ns) * 1e-9, 0.0, plan_->frame_stale_s);
    other.t += other.velocity * (age + c.reaction_s);
    ws_.rows.push_back(detail::distance_row(c, robot, other, other_r, d));
  }
  // Only the joints some acting level may move can keep a row (the rest are zeroed after the solve): without this,
  // a row could lean on a held joint and then not hold.
  for (ctrl::LinearConstraint& row : ws_.rows) row.a = row.a.cwiseProduct(ws_.moving.transpose());
  for (std::size_t j = 0; j < ws_.rows.size(); ++j)
    ws_.rows[j].soft_weight = phase.constraints[static_cast<std::size_t>(phase.distance_rows[j])].soft_weight;
  return true;
}

bool Planner::constraint_point(const ConstraintPlan::Side& s, const Inputs& in, detail::PointNow& p, dq::Quaternion& r) {
  p.Jt.setZero(4, ws_.total);
  p.Jr.resize(4, 0);
  p.velocity.setZero();
  switch (s.where) {
    case ConstraintPlan::Where::kWorld:
      p.t = s.point, r = dq::Quaternion::identity();
      return true;
    case ConstraintPlan::Where::kSubsystem: return subsystem_point(s.index, s.frame, s.point, in, p, r);
    case ConstraintPlan::Where::kPerson: return person_point(s.index, s.part, s.point, in, p, r);
  }
  return false;
}

// A point in a tracked person's part: her last sample, and its velocity from the two last samples. False when the
// sample lacks the part.
bool Planner::person_point(int source, Part part, const Vector3d& point, const Inputs& in, detail::PointNow& p, dq::Quaternion& r) {
  p.Jt.setZero(4, ws_.total);
  p.Jr.resize(4, 0);
  p.velocity.setZero();
  const dq::DualQuaternion at = dq::from_translation(point);
  const FrameInput& f = in.frames[static_cast<std::size_t>(source)];
  dq::DualQuaternion x, before;
  if (!frame_part(f.msg, part, x)) return false;
  p.t = dq::translation(x * at).vec3(), r = x.p;
  const double dt = static_cast<double>(f.msg.header.stamp_ns - f.prev.header.stamp_ns) * 1e-9;
  if (f.have_prev && dt > 0 && dt <= 1.0 && frame_part(f.prev, part, before))
    p.velocity = (p.t - dq::translation(before * at).vec3()) / dt;
  return true;
}

// A segment on a tracked person (her forearm, elbow to wrist): two rows, as for her point — the segment of her last
// sample (held until the next: no residual) and where its ends' velocities put it now, or reaction_s later.
void Planner::person_segment_rows(const ConstraintPlan& c, const detail::PointNow& robot, const detail::PointNow& robot_to,
                                  const detail::PointNow& other, const detail::PointNow& other_to, const Inputs& in) {
  double d = 0;
  detail::PointNow b0 = other, b1 = other_to;
  b0.velocity.setZero(), b1.velocity.setZero();
  ws_.rows.push_back(detail::segment_row(c, robot, robot_to, b0, b1, d));
  const FrameInput& f = in.frames[static_cast<std::size_t>(c.other.index)];
  const double ahead = std::clamp(static_cast<double>(in.stamp_ns - f.msg.header.stamp_ns) * 1e-9, 0.0, plan_->frame_stale_s) + c.reaction_s;
  b0 = other, b1 = other_to;
  b0.t += b0.velocity * ahead, b1.t += b1.velocity * ahead;
  ws_.rows.push_back(detail::segment_row(c, robot, robot_to, b0, b1, d));
}

// A point on a subsystem: in its whole-body tip frame, or in one of the frames its state carries (composed through
// the same chain of mounts as the tip). False when the state carries no frame of that name.
bool Planner::subsystem_point(int slot, const std::string& frame, const Vector3d& point, const Inputs& in, detail::PointNow& p,
                              dq::Quaternion& r) {
  p.Jt.setZero(4, ws_.total);
  p.velocity.setZero();
  dq::DualQuaternion x;
  Jacobian8 J;
  if (frame.empty()) {
    pose_of(slot, x, J);
  } else {
    const mw::KinematicFrame* f = detail::state_frame(in.states[static_cast<std::size_t>(slot)].msg, frame);
    if (!f) return false;
    Jacobian8 Ji;
    mw::unpack_jacobian(f->jacobian, state_.dof[static_cast<std::size_t>(slot)], Ji);
    pose_of(slot, f->pose.to_dq(), Ji, x, J);
  }
  const dq::DualQuaternion at = dq::from_translation(point);
  const dq::DualQuaternion xp = x * at;
  const Jacobian8 Jp = dq::hminus8(at) * J;
  p.t = dq::translation(xp).vec3(), r = xp.p;
  p.Jt = kin::translation_jacobian(Jp, xp);
  p.Jr = Jp.topRows<4>();  // a line or plane on this side turns with the frame
  return true;
}

// 5. Commands: one cycle number and one application time for all of them.
void Planner::write_commands(const Inputs& in, Outputs& out) {
  const std::int64_t apply_at = plan_->coupled.empty() ? 0 : in.stamp_ns + plan_->apply_delay_ns;
  ++state_.cycle;
  const VectorXq& dq = ws_.solution.dq;
  for (std::size_t i = 0; i < plan_->slots.size(); ++i) {
    CommandOutput& c = out.commands[i];
    const int dof = state_.dof[i], column = ws_.slots[i].column;
    c.send = dof > 0;  // a tracked-only person has nothing to command
    if (!c.send) continue;
    // The stamp of the state this command was computed from (the subsystem measures state → command latency
    // from it); validity is counted from now.
    c.msg.header.stamp_ns = in.states[i].msg.header.stamp_ns;
    c.msg.header.seq = ++state_.command_seq[i];
    c.msg.qdot.assign(dq.data() + column, dq.data() + column + dof);
    c.msg.valid_until_ns = in.stamp_ns + kCommandValidityNs;
    c.msg.cycle = state_.cycle;
    c.msg.apply_at_ns = apply_at;
  }
}

// 6. Completion (a condition, a duration, or every error within tolerance for dwell_s), timeout, the periodic
// "running" status.
void Planner::complete_or_go_on(const Inputs& in, Outputs& out) {
  const PhasePlan& phase = plan_->phases[state_.phase];
  const std::int64_t now = in.now_ns;
  const double t_phase = static_cast<double>(now - state_.phase_start_ns) * 1e-9;
  const bool timed = phase.duration_s > 0;
  double until_error = 0;
  const bool until = phase.until.present && condition_holds(phase.until, until_error);
  if (until || (!phase.until.present && (timed ? t_phase >= phase.duration_s : ws_.worst < phase.tolerance))) {
    if (!state_.within) state_.within = true, state_.within_since_ns = now;
    if (until || timed || static_cast<double>(now - state_.within_since_ns) * 1e-9 >= phase.dwell_s)
      return finish_phase(in, t_phase, until ? until_error : ws_.worst, out);
  } else {
    state_.within = false;
  }
  if (!timed && t_phase > phase.timeout_s)
    return end_failed("phase '" + phase.name + "' timed out after " + std::to_string(phase.timeout_s) + " s, error " +
                          std::to_string(ws_.worst), in.stamp_ns, out);
  if (!state_.have_running_status || now - state_.last_running_status_ns >= kRunningStatusPeriodNs) {
    state_.have_running_status = true;
    state_.last_running_status_ns = now;
    publish_status(RunState::kRunning, relaxed_note(), in.stamp_ns, out, state_.relaxed_detail);
  }
}

// While a soft constraint is relaxed, the running status says which (a log line when that begins) and by how much.
const std::string& Planner::relaxed_note() {
  const ctrl::SolveResult& r = ws_.solution;
  state_.relaxed_detail[0] = '\0';
  state_.relaxed.clear();
  if (!plan_->phases[state_.phase].qp_law || r.relaxed_constraint < 0) return state_.relaxed;
  const PhasePlan& phase = plan_->phases[state_.phase];
  const ConstraintPlan& c = phase.constraints[static_cast<std::size_t>(phase.distance_rows[static_cast<std::size_t>(r.relaxed_constraint)])];
  state_.relaxed.append("soft constraint '").append(c.name).append("' relaxed");
  std::snprintf(state_.relaxed_detail, sizeof state_.relaxed_detail, " by %.3g (its row's units)", r.relaxed_by);
  return state_.relaxed;
}

// The phase's actions (FES, events), then the next phase or, after the last, the stop and "done".
void Planner::finish_phase(const Inputs& in, double t_phase, double error, Outputs& out) {
  const PhasePlan& phase = plan_->phases[state_.phase];
  // The error in its shortest exact form: rounded to 6 decimals, an error just below a condition's bound printed as
  // the bound itself (0.01 for 0.0099999996), and a reader comparing it with the bound saw the phase end too early.
  char e[32];
  const auto end = std::to_chars(e, e + sizeof e, error).ptr;
  log(out, LogLevel::kInfo, "phase '" + phase.name + "' done in " + std::to_string(t_phase) + " s, error " + std::string(e, end));
  for (const ActionPlan& a : phase.on_done) {
    if (a.fes >= 0) {
      const auto f = static_cast<std::size_t>(a.fes);
      state_.fes_active[f] = true;
      state_.fes_hand_open[f] = a.hand_open;
      log(out, LogLevel::kInfo, "FES of '" + plan_->fes_names[f] + "': " + (a.hand_open ? "hand open" : "hand closed"));
    }
    if (!a.event.empty()) raise_event(a.event, out);
  }
  emit_fes(in, out);
  ++state_.phase;
  state_.phase_started = false;
  if (state_.phase < plan_->phases.size()) return;
  zero_commands(in.stamp_ns, out, true);  // the end of a motion: the pair stops together, like it moved
  publish_status(RunState::kDone, "all phases complete", in.stamp_ns, out);
  state_.verdict = out.verdict = Verdict::kDone;
}

// ---- Pieces -------------------------------------------------------------------------------------------------

bool Planner::condition_holds(const ConditionPlan& c, double& e) {
  if (!c.event.empty()) return std::find(state_.raised.begin(), state_.raised.end(), c.event) != state_.raised.end();
  dq::DualQuaternion x;
  Jacobian8 J;
  variable(c.measure.variable, x, J);
  e = ctrl::make_task(c.measure.kind, x, J, reference(c.measure, x), 1.0).error.norm();
  return e < c.below;  // NaN never holds
}

void Planner::pose_of(int i, dq::DualQuaternion& x, Jacobian8& J) {
  const Workspace::SlotView& s = ws_.slots[static_cast<std::size_t>(i)];
  pose_of(i, s.x, s.J, x, J);
}

void Planner::pose_of(int i, const dq::DualQuaternion& xi, const Jacobian8& Ji, dq::DualQuaternion& x, Jacobian8& J) {
  ws_.blocks.clear();
  for (int k : plan_->slots[static_cast<std::size_t>(i)].path) {
    const Workspace::SlotView& s = ws_.slots[static_cast<std::size_t>(k)];
    if (k == i) ws_.blocks.push_back({plan_->slots[static_cast<std::size_t>(k)].mount, xi, &Ji, s.column});
    else ws_.blocks.push_back({plan_->slots[static_cast<std::size_t>(k)].mount, s.x, &s.J, s.column});
  }
  kin::compose_chain(ws_.blocks, ws_.total, x, J);
}

void Planner::variable(int v, dq::DualQuaternion& x, Jacobian8& J) {
  if (v == kRelative) x = ws_.cdts.x_r, J = ws_.cdts.J_r;
  else if (v == kAbsolute) x = ws_.cdts.x_a, J = ws_.cdts.J_a;
  else pose_of(v, x, J);
}

dq::DualQuaternion Planner::reference(const PrimitivePlan& pp, const dq::DualQuaternion& x0, const hrc::CooperationFrames* c1) {
  switch (pp.ref) {
    case PrimitivePlan::Ref::kTarget: return pp.target;
    case PrimitivePlan::Ref::kMotion: return dq::dec_mul(x0, pp.motion);
    case PrimitivePlan::Ref::kHold: return x0;
    case PrimitivePlan::Ref::kPose: return state_.poses[static_cast<std::size_t>(pp.pose)].value;
    case PrimitivePlan::Ref::kOf: {
      dq::DualQuaternion base;
      Jacobian8 J;
      if (pp.of == kRelative) base = ws_.cdts.x_r;
      else if (pp.of == kAbsolute) base = ws_.cdts.x_a;
      else pose_of(pp.of, base, J);
      const dq::DualQuaternion off = pp.pose >= 0 ? state_.poses[static_cast<std::size_t>(pp.pose)].value : pp.offset;
      if (pp.c1 && c1) base = c1->hand_in_torso(base);  // (C.1): the tracker's measure as the virtual hand in F_Tv
      return base * (pp.conjugate ? dq::conj(off) : off);
    }
    case PrimitivePlan::Ref::kFrame: break;  // the caller's: it needs the frame inputs
  }
  return x0;
}

dq::DualQuaternion Planner::task_pose(const std::string& name) const {
  for (std::size_t i = 0; i < plan_->poses.size(); ++i)
    if (plan_->poses[i].name == name) return state_.poses[i].value;
  return dq::DualQuaternion::identity();
}

bool Planner::task_pose_frozen(const std::string& name) const {
  for (std::size_t i = 0; i < plan_->poses.size(); ++i)
    if (plan_->poses[i].name == name) return state_.poses[i].frozen;
  return false;
}

// A task event: every pose frozen on it takes the measured relative pose x_r now (the grasp keeps the pair's
// configuration as it is); a second time changes nothing.
void Planner::raise_event(const std::string& name, Outputs& out) {
  if (std::find(state_.raised.begin(), state_.raised.end(), name) == state_.raised.end()) state_.raised.push_back(name);
  bool any = false;
  for (std::size_t i = 0; i < plan_->poses.size(); ++i) {
    PoseValue& p = state_.poses[i];
    if (plan_->poses[i].freeze_on != name || p.frozen) continue;
    p.frozen = true;
    p.value = ws_.cdts.x_r;
    any = true;
  }
  log(out, LogLevel::kInfo, "event '" + name + "'" + (any ? ": task poses frozen at the measured relative pose" : ""));
}

// An FES target turned on by an action is commanded every cycle from then on: the hand as the action left it,
// the elbow held at its measured angle (the planner's rate commands, when it commands the arm, take precedence
// in the arm's driver).
void Planner::emit_fes(const Inputs& in, Outputs& out) {
  for (std::size_t f = 0; f < plan_->fes_names.size(); ++f) {
    FesOutput& o = out.fes[f];
    const bool replacing = o.send;  // one command per target per step: the phase's end replaces the cycle's own
    o.send = state_.fes_active[f];
    if (!o.send) continue;
    o.msg.header.stamp_ns = in.stamp_ns;
    if (!replacing) o.msg.header.seq = ++state_.fes_seq[f];
    o.msg.hand_open = state_.fes_hand_open[f];
    o.msg.elbow_flexion_angle = 0;
    if (const int i = plan_->fes_slot[f]; i >= 0 && !in.states[static_cast<std::size_t>(i)].msg.q.empty())
      o.msg.elbow_flexion_angle = in.states[static_cast<std::size_t>(i)].msg.q[0];
    o.msg.valid_until_ns = in.stamp_ns + kCommandValidityNs;
  }
}

Inputs Planner::make_inputs() const {
  Inputs in;
  in.states.resize(plan_->slots.size());
  in.frames.resize(plan_->frame_names.size());
  return in;
}

Outputs Planner::make_outputs() const {
  Outputs out;
  out.commands.resize(plan_->slots.size());
  for (std::size_t i = 0; i < plan_->slots.size(); ++i) {
    out.commands[i].msg.target = plan_->subsystem_names[i];
    out.commands[i].msg.qdot.reserve(kMaxChainDof);
  }
  out.fes.resize(plan_->fes_names.size());
  out.status = state_.status;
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

void Planner::fail(const std::string& reason, std::int64_t stamp_ns, Outputs& out) {
  zero(stamp_ns, out);
  publish_status(RunState::kFailed, reason, stamp_ns, out);
  state_.verdict = out.verdict = Verdict::kFailed;
}

void Planner::end_failed(const std::string& reason, std::int64_t stamp_ns, Outputs& out) {
  zero_commands(stamp_ns, out);
  publish_status(RunState::kFailed, reason, stamp_ns, out);
  state_.verdict = out.verdict = Verdict::kFailed;
}

bool Planner::applied_everywhere(const Inputs& in) const {
  for (std::size_t i = 0; i < plan_->slots.size(); ++i)
    if (state_.dof[i] > 0 && in.states[i].have && in.states[i].msg.applied_cycle != state_.cycle) return false;
  return true;
}

void Planner::zero_commands(std::int64_t stamp_ns, Outputs& out, bool together) {
  // A stop is a cycle of its own: at once for a safety stop, at one application time at the end of a motion.
  bool replacing_any = false;
  for (const CommandOutput& c : out.commands) replacing_any = replacing_any || c.send;
  if (!replacing_any) ++state_.cycle;
  for (std::size_t i = 0; i < plan_->slots.size(); ++i) {
    CommandOutput& c = out.commands[i];
    // A command already produced this step (the last moving one before "done") is replaced, not followed: one
    // command per subsystem per step, and no gap in its Header.seq.
    const bool replacing = c.send;
    c.send = state_.dof[i] > 0;
    if (!c.send) continue;
    c.msg.header.stamp_ns = stamp_ns;
    if (!replacing) c.msg.header.seq = ++state_.command_seq[i];
    c.msg.qdot.assign(static_cast<std::size_t>(state_.dof[i]), 0.0);
    c.msg.valid_until_ns = stamp_ns + kCommandValidityNs;
    c.msg.cycle = state_.cycle;
    c.msg.apply_at_ns = together && !plan_->coupled.empty() ? stamp_ns + plan_->apply_delay_ns : 0;
  }
}

int Planner::out_of_step(const Inputs& in) const {
  int first = -1;
  for (const int i : plan_->coupled) {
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
    if (skew > plan_->max_skew_ns || -skew > plan_->max_skew_ns) return skew > 0 ? i : first;
  }
  return -1;
}

// TaskStatus is numbered per published sample (a receiver counts gaps in Header.seq as losses). `detail` (a
// running count) is published but does not make a new log line.
void Planner::publish_status(RunState state, const std::string& reason, std::int64_t stamp_ns, Outputs& out, const char* detail) {
  mw::TaskStatus& st = state_.status;
  st.header.stamp_ns = stamp_ns;
  ++st.header.seq;
  const bool stale_begins = state == RunState::kStale && !state_.stale;
  st.state = run_state_name(state);
  st.reason = reason;
  st.reason += detail;
  st.phase_index = static_cast<std::uint32_t>(state_.phase);
  st.phase = state_.phase < plan_->phases.size() ? plan_->phases[state_.phase].name : "";
  if ((reason != state_.last_reason || stale_begins) && !reason.empty() && out.log_count < out.log.size()) {
    LogLine& l = out.log[out.log_count++];
    l.level = state == RunState::kFailed ? LogLevel::kError : LogLevel::kInfo;
    l.text = st.state;
    l.text += ": ";
    l.text += reason;
  }
  state_.last_reason = reason;
  out.status = st;
  out.status_due = true;
}

// All commands zero, a "stale" status naming the cause; x_0 of the phase is kept (a `motion` reference must not
// shift) and stale time does not count towards the phase's timeout.
bool Planner::hold(HoldCause cause, int which, const Inputs& in, Outputs& out) {
  const auto w = static_cast<std::size_t>(which);
  // A rejection names the sample's own problem, which may differ from one sample to the next.
  if (cause != state_.cause || which != state_.cause_which || cause == HoldCause::kRejectedState || cause == HoldCause::kRejectedFrame ||
      (cause == HoldCause::kFault && state_.reason.find(in.states[w].fault_reason) == std::string::npos)) {
    state_.cause = cause;
    state_.cause_which = which;
    state_.reason = detail::hold_reason(cause, which, *plan_, state_.phase, in);
  }
  char count[48] = "";
  if (cause == HoldCause::kRejectedState)
    std::snprintf(count, sizeof count, " (%llu rejected so far)", static_cast<unsigned long long>(in.states[w].rejected));
  else if (cause == HoldCause::kRejectedFrame)
    std::snprintf(count, sizeof count, " (%llu rejected so far)", static_cast<unsigned long long>(in.frames[w].rejected));
  zero_commands(in.stamp_ns, out);
  publish_status(RunState::kStale, state_.reason, in.stamp_ns, out, count);
  if (!state_.stale) state_.stale = true, state_.stale_since_ns = in.now_ns;
  state_.within = false;
  return false;
}

}  // namespace duet::plan
