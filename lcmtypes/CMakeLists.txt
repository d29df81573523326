# Generates C++ and Python bindings for every .lcm file with lcm-gen at build time.
file(GLOB LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(GEN_DIR ${CMAKE_BINARY_DIR}/gen)
set(CPP_OUT)
set(PY_OUT)
foreach(f ${LCM_FILES})
  get_filename_component(name ${f} NAME_WE)
  list(APPEND CPP_OUT ${GEN_DIR}/cpp/mbot_lcm_msgs/${name}.hpp)
  list(APPEND PY_OUT ${GEN_DIR}/python/mbot_lcm_msgs/${name}.py)
endforeach()
add_custom_command(
  OUTPUT ${CPP_OUT} ${PY_OUT}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${GEN_DIR}/cpp ${LCM_FILES}
  COMMAND ${LCM_GEN} --python --ppath ${GEN_DIR}/python ${LCM_FILES}
  DEPENDS ${LCM_FILES}
  COMMENT "lcm-gen: C++ and Python bindings"
  VERBATIM)
add_custom_target(mbot_lcmtypes_gen DEPENDS ${CPP_OUT} ${PY_OUT})
add_library(mbot_lcmtypes INTERFACE)
add_dependencies(mbot_lcmtypes mbot_lcmtypes_gen)
target_include_directories(mbot_lcmtypes SYSTEM INTERFACE ${GEN_DIR}/cpp)
target_link_libraries(mbot_lcmtypes INTERFACE PkgConfig::LCM)
