# The transport boundary: publish / subscribe / wait over Fast DDS or Cyclone
# DDS, chosen at run time. Public headers (include/) are vendor free; the
# generated types and vendor SDKs are private to src/.
find_package(Threads REQUIRED)

add_library(fdir_transport STATIC
  src/participant.cc
  src/address.cc
  src/fast_convert.cc
  src/fast_qos.cc
  src/fast_participant.cc
  src/cyclone_config.cc
  src/cyclone_domain.cc
  src/cyclone_participant.cc)
target_include_directories(fdir_transport
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(fdir_transport PUBLIC cxx_std_20)
target_link_libraries(fdir_transport
  PRIVATE fdir_idl_fast fdir_idl_cyclone
  PUBLIC fdir_messages Threads::Threads)
set_target_properties(fdir_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Cyclone DDS 0.10's security plugins (Debian ships them outside the library path).
find_path(FDIR_CYCLONE_SECURITY_DIR libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib /usr/local/lib
          NO_DEFAULT_PATH)
if(NOT FDIR_CYCLONE_SECURITY_DIR)
  message(FATAL_ERROR "Cyclone DDS security plugins (libdds_security_auth.so) not found: apt-get install libddsc0debian")
endif()
set_property(SOURCE src/cyclone_config.cc APPEND PROPERTY COMPILE_DEFINITIONS FDIR_CYCLONE_SECURITY_DIR="${FDIR_CYCLONE_SECURITY_DIR}")
