# SPDX-License-Identifier: Apache-2.0
# duet::hrc — human–robot collaboration (thesis chapter 5, appendix C): the tracker-to-robot calibrations.
duet_add_library(NAME hrc SRCS src/cooperation_frames.cpp src/ball_in_hoop_calibration.cpp src/ball_in_hoop_trial.cpp DEPS duet::dq)
if(DUET_BUILD_TESTS)
  duet_add_test(NAME hrc_test SRCS test/calibration_test.cpp test/trial_test.cpp DEPS duet::hrc)
  set_tests_properties(hrc_test PROPERTIES LABELS "unit")
endif()
