# SPDX-License-Identifier: Apache-2.0
# Type support for both vendors from the same IDL, into the build tree only:
#   duet::idl_fastdds     fastddsgen -cs (case-sensitive: `header` vs `Header`), no -typeobject (breaks interop)
#   duet::idl_cyclonedds  idlc -x final
# Both generators write duet_msgs.h, so each goes to its own folder and only the matching backend sees it.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(IDLC idlc REQUIRED)

set(DUET_IDL ${CMAKE_CURRENT_SOURCE_DIR}/duet/msg/duet_msgs.idl)
set(DUET_IDL_FILES ${DUET_IDL} PARENT_SCOPE)

set(fast_out ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
add_custom_command(
  OUTPUT ${fast_out}/duet_msgs.cxx ${fast_out}/duet_msgsPubSubTypes.cxx ${fast_out}/duet_msgs.h
         ${fast_out}/duet_msgsPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_out}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${fast_out} ${DUET_IDL} > ${fast_out}/fastddsgen.log
  DEPENDS ${DUET_IDL}
  COMMENT "fastddsgen duet_msgs.idl")
add_library(duet_idl_fastdds STATIC ${fast_out}/duet_msgs.cxx ${fast_out}/duet_msgsPubSubTypes.cxx)
target_include_directories(duet_idl_fastdds SYSTEM PUBLIC ${fast_out})
target_link_libraries(duet_idl_fastdds PUBLIC fastrtps fastcdr)
set_target_properties(duet_idl_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(duet::idl_fastdds ALIAS duet_idl_fastdds)

set(cyc_out ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds)
add_custom_command(
  OUTPUT ${cyc_out}/duet_msgs.c ${cyc_out}/duet_msgs.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cyc_out}
  COMMAND ${IDLC} -x final -o ${cyc_out} ${DUET_IDL}
  DEPENDS ${DUET_IDL}
  COMMENT "idlc duet_msgs.idl")
add_library(duet_idl_cyclonedds STATIC ${cyc_out}/duet_msgs.c)
target_include_directories(duet_idl_cyclonedds SYSTEM PUBLIC ${cyc_out})
target_link_libraries(duet_idl_cyclonedds PUBLIC CycloneDDS::ddsc)
set_target_properties(duet_idl_cyclonedds PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(duet::idl_cyclonedds ALIAS duet_idl_cyclonedds)
