# SPDX-License-Identifier: Apache-2.0
duet_add_library(NAME core INTERFACE)
