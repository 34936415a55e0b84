// SPDX-License-Identifier: Apache-2.0
#pragma once
// The stimulated forearm of the ball-in-the-hoop subject (thesis §5.5.4, fig. 49): the elbow moves in the plane of a
// surface parallel to the floor, driven by FES of the biceps. Each mechanism the thesis names for its subjects'
// failures is a term here (docs/hrc.md, "The simulated FES subject", gives the sources and the defaults):
//   flexion only        the stimulation u ∈ [0, max_stimulation] (the tolerable level: saturation) only flexes;
//   recruitment         below recruitment_threshold no motor unit fires: activation a = (u − u₀)/(1 − u₀), 0 below;
//   dead time           the muscle answers the activation of dead_time_s ago;
//   fatigue             the flexion gain loses fatigue_per_s of itself per second of activation (within a trial;
//                       across trials the demo starts each trial from the fatigued gain);
//   passive extension   towards full extension at relaxation_rate·(θ − θ_min), opposed by the forearm's friction on
//                       the surface (extension_friction): it stops at the return limit θ_min + friction/relaxation,
//                       so a forearm flexed past the cooperation zone by more than that can never come back into it
//                       (§5.5.4: "whenever the human arm left the cooperation zone, it was impossible to return");
//                       gravity has no moment about the elbow's axis, normal to the surface;
//   involuntary motion  a random elbow rate in the plane (involuntary_std) and a tilt of the forearm out of the plane
//                       (an Ornstein-Uhlenbeck angle: out_of_plane_std, pulled back at out_of_plane_return), which the
//                       planner's one-joint model cannot see or correct.
// Friction acts as Coulomb friction on the first-order dynamics: a net drive D below it does not move the forearm,
// above it the forearm moves at D − friction·sign(D). Allocation-free; seeded.
#include <array>
#include <cstdint>
#include <random>
#include <utility>

namespace duet::components {

struct FesForearmParams {
  double min_angle{0}, max_angle{2.4};  // rad
  double flexion_gain{2};               // rad/s at full activation
  double max_stimulation{1};            // the tolerable stimulation (0..1]
  double recruitment_threshold{0};      // u₀ (0..0.9)
  double dead_time_s{0};                // 0..0.5
  double fatigue_per_s{0};              // 0..0.1
  double relaxation_rate{0.5};          // 1/s
  double extension_friction{0};         // rad/s (0..2)
  double involuntary_std{0};            // rad/s (0..2)
  double out_of_plane_std{0};           // rad/√s (0..1)
  double out_of_plane_return{1};        // 1/s
  std::uint32_t seed{0};
};

class FesForearm {
 public:
  FesForearm(const FesForearmParams& p, double theta0);
  /// Advances from the last time to `t` (s) under stimulation `u` (clamped to [0, max_stimulation]).
  void step(double t, double u) noexcept;
  double theta() const { return theta_; }
  double tilt() const { return tilt_; }        ///< rad, out of the plane of the elbow
  double gain() const { return gain_; }        ///< the flexion gain now (fatigued)
  double activation() const { return applied_; }
  /// Passive extension brings the forearm down to this angle and no lower: above it, it stays.
  double return_limit() const;
  /// Full stimulation holds the forearm up to this angle and no higher (with the gain as fatigued now).
  double reach_limit() const;
  const FesForearmParams& params() const { return p_; }
  /// Sets the gain (a later trial of the same subject starts fatigued).
  void set_gain(double g) { gain_ = g; }

 private:
  double activation_of(double u) const;
  double delayed(double t, double a) noexcept;
  FesForearmParams p_;
  double theta_, tilt_{0}, gain_, applied_{0}, last_t_{-1};
  // The dead time's FIFO of (time, activation): fixed size, the oldest dropped when full (0.5 s at up to 2 kHz).
  std::array<std::pair<double, double>, 1024> fifo_{};
  std::size_t head_{0}, size_{0};
  double delayed_{0};
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace duet::components
