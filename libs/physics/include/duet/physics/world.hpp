// SPDX-License-Identifier: Apache-2.0
#pragma once
// The physics world core (issue #14): one MuJoCo model of a scene — the MJCF of config/scenes/ including the robot
// that Duet generates from the deployment's robot files ("duet_robot.xml", served from memory) — stepped with
// gravity, damping and contacts. Each subsystem's joints are served to its `mujoco` driver through the WorldBus;
// each held object's grasps are welds whose constraint forces give the Wrench topic. No transport, no clock: the
// duet_mujoco_world process and `duet sim` drive it (docs/architecture.md: one core, several shells).
//
// The joint servo of every subsystem is what a robot controller does: a set-point integrated from the commanded
// rate (clamped to the joint limits and to kWindup from the measured position), a PD with the rate as velocity
// feed-forward, τ = kp (q_sp − q) + kv (q̇_cmd − q̇), saturated at max_effort, plus the controller's gravity (and
// Coriolis) compensation, as the LWR's KRC does. A planar base gets the same servo on its x, y, φ joints (no wheel
// contact: the nonholonomic constraint is the driver's — it commands no sideways rate — and the servo's stiffness
// holds it against disturbances).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "duet/config/world.pb.h"
#include "duet/mw/messages.hpp"
#include "duet/physics/world_bus.hpp"

struct mjModel_;
struct mjData_;

namespace duet::physics {

/// Loads and validates a world file (the schema, then each field: files exist, rates and gains in range). Throws
/// ConfigError naming the file and the field.
config::WorldConfig load_world_config(const std::string& path);

class World {
 public:
  /// Builds the world of `path`: component and planner files read, the robot MJCF generated, the scene compiled by
  /// MuJoCo (its message, with the scene's file, in the ModelError), subsystems at their initial configuration,
  /// held objects placed and welded. `bus_name` empty: no bus (tests step the world and read its data directly).
  World(const std::string& path, const std::string& bus_name);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// One physics step at `now_ns` (the clock the drivers read the heartbeat with): commands in, servo, step, state
  /// out. No allocation.
  void step(std::int64_t now_ns) noexcept;
  /// The held objects' poses and grasp wrenches (one per held object), stamped `stamp_ns`. Reuses `out`'s storage.
  void wrenches(std::int64_t stamp_ns, std::vector<mw::Wrench>& out) const;

  const config::WorldConfig& config() const { return cfg_; }
  const std::string& robot_mjcf() const { return robot_xml_; }
  double timestep() const;
  double time() const;
  /// Physics steps MuJoCo flagged as unstable so far (NaN or huge accelerations: it resets the state).
  std::uint64_t instabilities() const;
  /// Commands refused by the world (not finite): a driver bug, counted on the health topic.
  std::uint64_t refused() const { return refused_; }
  WorldBus* bus() { return bus_.get(); }
  mjModel_* model() { return m_; }
  mjData_* data() { return d_; }

  /// Index of a subsystem by instance, or -1; its joint positions in MuJoCo's qpos (for tests and the bench).
  int subsystem(const std::string& instance) const;
  std::vector<double> q(int subsystem) const;
  /// Simulates the given subsystem's driver for tests and the bench without a bus: a rate command valid forever.
  void command(int subsystem, const std::vector<double>& qdot);

 private:
  struct Subsystem;
  struct Held;
  void place_and_weld();
  /// MuJoCo's model and data, freed by this member's destructor: also when the constructor throws after allocating
  /// them (the members built so far are destroyed then; ~World is not run).
  struct Mujoco {
    mjModel_* model{nullptr};
    mjData_* data{nullptr};
    Mujoco() = default;
    Mujoco(const Mujoco&) = delete;
    Mujoco& operator=(const Mujoco&) = delete;
    ~Mujoco();
  };
  config::WorldConfig cfg_;
  std::string path_, robot_xml_;
  Mujoco mj_;
  mjModel_*& m_ = mj_.model;
  mjData_*& d_ = mj_.data;
  std::vector<Subsystem> subs_;
  std::vector<Held> held_;
  std::unique_ptr<WorldBus> bus_;
  std::uint64_t refused_{0};
};

}  // namespace duet::physics
