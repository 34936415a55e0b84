# A Kobuki base on a pseudo-terminal (duet_kobuki_emulator) at the chapter-4 robot's start pose; the driver opens
# the link. Encoders start at 65000 so that they wrap within the first metre.
instance: kobuki
robot_name: chapter4
link: /tmp/duet-kobuki0
initial_encoder: 65000
encoder_noise_ticks: 0.5
