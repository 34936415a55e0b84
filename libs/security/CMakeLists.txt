# SPDX-License-Identifier: Apache-2.0
# duet::security — DDS-Security keystores: a CA, an identity per component, governance and permissions documents
# signed as S/MIME (the DDS-Security 1.1 builtin plugins' formats), made with the OpenSSL library.
find_package(OpenSSL REQUIRED)
duet_add_library(NAME security SRCS src/pki.cpp src/documents.cpp src/keystore.cpp
  DEPS duet::core PRIVATE_DEPS OpenSSL::Crypto)
if(DUET_BUILD_TESTS)
  duet_add_test(NAME security_test SRCS test/security_test.cpp DEPS duet::security OpenSSL::Crypto)
  set_tests_properties(security_test PROPERTIES LABELS "unit")
endif()
