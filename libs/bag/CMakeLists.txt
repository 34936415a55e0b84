# SPDX-License-Identifier: Apache-2.0
# Recording: MCAP files (chunked, indexed, zstd/lz4) of DDS traffic; the recorder and the player.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)
# The IDL text goes into the binary (each recording's schema); CMake re-runs when the IDL changes.
file(READ ${DUET_IDL_FILES} DUET_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DUET_IDL_FILES})
configure_file(src/idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp @ONLY)
duet_add_library(NAME bag SRCS src/mcap_writer.cpp src/mcap_reader.cpp src/channel_info.cpp src/recorder.cpp src/player.cpp src/message_prefetch.cpp src/bag_tools.cpp ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp
  DEPS duet::core duet::mw duet::rt_base PRIVATE_DEPS PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
duet_add_test(NAME bag_mcap_test SRCS test/mcap_test.cpp DEPS duet::bag duet::mw duet::testing)
