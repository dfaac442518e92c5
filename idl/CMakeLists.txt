# DDS types are generated here at build time by fastddsgen (never committed: its output embeds
# Java object hashes and is not reproducible). Target: gaitcast_idl.
# fastcdr/fastrtps are found by the top-level CMakeLists.txt.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# Every IDL file of the project. One fastddsgen run handles them all: each run starts a JVM
# (1-2.5 s), so one invocation per file would cost that many times over.
set(GAITCAST_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/gaitcast.idl
)
set(GAITCAST_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)

set(generated_sources "")
set(generated_headers "")
foreach(idl ${GAITCAST_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  foreach(suffix "" PubSubTypes TypeObject)
    list(APPEND generated_sources ${GAITCAST_IDL_OUT}/${stem}${suffix}.cxx)
    list(APPEND generated_headers ${GAITCAST_IDL_OUT}/${stem}${suffix}.h)
  endforeach()
endforeach()

# -replace: without it fastddsgen silently keeps existing files (and exits 0).
# -typeobject: content-filtered topics need the TypeObject ("No TypeObject found" otherwise).
# -d: must exist beforehand, fastddsgen exits 255 otherwise.
add_custom_command(
  OUTPUT ${generated_sources} ${generated_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GAITCAST_IDL_OUT}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -typeobject -d ${GAITCAST_IDL_OUT} ${GAITCAST_IDL_FILES}
  DEPENDS ${GAITCAST_IDL_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fastddsgen: generating C++ types from ${GAITCAST_IDL_FILES}"
  VERBATIM
)

add_library(gaitcast_idl STATIC ${generated_sources} ${generated_headers})
# Code includes them as <gaitcast.h>, <gaitcastPubSubTypes.h>: the generated files include
# each other that way.
target_include_directories(gaitcast_idl PUBLIC ${GAITCAST_IDL_OUT})
target_link_libraries(gaitcast_idl PUBLIC fastrtps fastcdr)
set_target_properties(gaitcast_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code is not ours to fix; keep our own warning flags from drowning the build.
target_compile_options(gaitcast_idl PRIVATE -Wno-unused-parameter -Wno-unused-variable)

# For the Cyclone interop check (tests/integration) and users of other DDS implementations.
set(GAITCAST_IDL_FILES ${GAITCAST_IDL_FILES} PARENT_SCOPE)
