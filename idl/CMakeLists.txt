# Message types, written once in fdir_msgs.idl. Each backend's code is generated
# at build time into the build tree (never the source tree):
#   fdir_idl_fast     fastddsgen -> C++ types + TopicDataTypes for Fast DDS 2.9
#   fdir_idl_cyclone  idlc       -> C types + topic descriptors for Cyclone DDS
# Both put their headers under <build>/idl/gen/<target>/, so consumers include
# "fdir_idl_fast/fdir_msgsPubSubTypes.h" or "fdir_idl_cyclone/fdir_msgs.h" and
# the two same-named fdir_msgs.h never shadow each other.

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
find_program(IDLC_EXECUTABLE idlc REQUIRED)

set(FDIR_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/fdir_msgs.idl)
set(FDIR_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)

# --- Fast DDS ---------------------------------------------------------------
# No -typeobject: Fast DDS then matches by type name only, as Cyclone does
# with a peer that sends no type information.
set(_fast_dir ${FDIR_IDL_GEN_DIR}/fdir_idl_fast)
set(_fast_outputs
  ${_fast_dir}/fdir_msgs.h
  ${_fast_dir}/fdir_msgs.cxx
  ${_fast_dir}/fdir_msgsPubSubTypes.h
  ${_fast_dir}/fdir_msgsPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${_fast_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fast_dir} ${_fast_dir}.tmp
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${_fast_dir} -t ${_fast_dir}.tmp
          ${FDIR_IDL_FILE}
  DEPENDS ${FDIR_IDL_FILE}
  COMMENT "fastddsgen fdir_msgs.idl"
  VERBATIM)

add_library(fdir_idl_fast STATIC ${_fast_outputs})
target_include_directories(fdir_idl_fast PUBLIC ${FDIR_IDL_GEN_DIR})
target_link_libraries(fdir_idl_fast PUBLIC fastrtps fastcdr)
set_target_properties(fdir_idl_fast PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code is not ours to clean up.
target_compile_options(fdir_idl_fast PRIVATE -w)

# --- Cyclone DDS ------------------------------------------------------------
# -x final: say explicitly what idlc 0.10 defaults to (and silence its warning).
set(_cyclone_dir ${FDIR_IDL_GEN_DIR}/fdir_idl_cyclone)
set(_cyclone_outputs
  ${_cyclone_dir}/fdir_msgs.h
  ${_cyclone_dir}/fdir_msgs.c)
add_custom_command(
  OUTPUT ${_cyclone_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_cyclone_dir}
  COMMAND ${IDLC_EXECUTABLE} -x final -o ${_cyclone_dir} ${FDIR_IDL_FILE}
  DEPENDS ${FDIR_IDL_FILE}
  COMMENT "idlc fdir_msgs.idl"
  VERBATIM)

add_library(fdir_idl_cyclone STATIC ${_cyclone_outputs})
target_include_directories(fdir_idl_cyclone PUBLIC ${FDIR_IDL_GEN_DIR})
target_link_libraries(fdir_idl_cyclone PUBLIC CycloneDDS::ddsc)
set_target_properties(fdir_idl_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(fdir_idl_cyclone PRIVATE -w)

# --- The plain C++ mirror ---------------------------------------------------
# fdir/transport/messages.h (the structs processes see) and topics.h (topic
# names): header only, no DDS. Pure libraries (agent laws, monitor logic,
# switcher schedule) depend on this, never on fdir_transport.
add_library(fdir_messages INTERFACE)
target_include_directories(fdir_messages INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(fdir_messages INTERFACE cxx_std_20)
