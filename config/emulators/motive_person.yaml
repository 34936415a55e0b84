# OptiTrack Motive streaming the person of section 4.4 (duet_natnet_emulator): the same walk as the sim human of
# mobile_pouring, as rigid bodies 1 (hand), 2 (wrist), 3 (elbow) in NatNet 4.1 at 120 Hz, unicast on loopback.
instance: motive
robot_name: chapter4
version: [4, 1]
unicast: true
bind: 127.0.0.1
command_port: 1510
data_port: 1511
rate_hz: 120
person: {start: [2.2, 0.3, pi], goal: [3.0, 0.0], walk_speed: 0.2, walk_after_s: 6, noise_std: 0.001}
