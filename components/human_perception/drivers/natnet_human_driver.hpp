// SPDX-License-Identifier: Apache-2.0
#pragma once
// `natnet` human driver: the person's hand, wrist and elbow as OptiTrack rigid bodies over NatNet 3.x/4.x
// (libs/devices/natnet.hpp), in multicast or unicast. A receive thread keeps the newest frame; read() publishes
// each new frame once, with the poses taken from the tracker frame M to the robot's common frame through x_T^M
// (x^T = (x_T^M)* x^M). A frame whose hand is not tracked, or no frame at all, publishes nothing: downstream the
// person goes stale, as the planner's safety rules expect.
#include <memory>
#include <string>

#include "../human_driver.hpp"

namespace duet::components {

/// Throws ConfigError naming `origin` and the field. `rate_hz`: the component's (for the default timeout).
std::unique_ptr<HumanDriver> make_natnet_driver(const config::NatNetSettings& s, const std::string& origin, double rate_hz);

}  // namespace duet::components
