# SPDX-License-Identifier: Apache-2.0
# duet::launch — deployment model, local supervisor (duet launch), systemd/compose renderers (duet deploy).
duet_add_library(NAME launch SRCS src/deployment.cpp src/supervisor.cpp src/render.cpp src/security.cpp
  src/child_process.cpp src/roudi_service.cpp
  DEPS duet::config duet::proto duet::mw duet::security)
