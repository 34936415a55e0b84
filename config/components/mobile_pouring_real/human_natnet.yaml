# The person of mobile_pouring seen by an OptiTrack system over NatNet (unicast; Motive's rigid bodies 1, 2, 3 =
# hand, wrist, elbow). On the lab's network: server = the Motive PC, local_address = this machine on that network.
# Here: duet_natnet_emulator (config/emulators/motive_person.yaml). The tracker frame is the world (identity x_T^M).
instance: human
robot_name: chapter4
driver: natnet
rate_hz: 120
natnet: {server: 127.0.0.1, local_address: 127.0.0.1, command_port: 1510, data_port: 1511, hand_id: 1, wrist_id: 2, elbow_id: 3}
