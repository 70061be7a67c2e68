cmake_minimum_required(VERSION 3.10)
project(jaco_teach)

# pybind11's finder and catkin both use PYTHON_VERSION; pin pybind11 to Python 3 explicitly.
set(PYBIND11_PYTHON_VERSION 3)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs sensor_msgs geometry_msgs trajectory_msgs std_srvs)
find_package(orocos_kdl REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(pybind11 REQUIRED)

catkin_python_setup()

# Interfaces: every msg/srv file is part of the package; no list to keep in sync by hand.
file(GLOB _msg_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
file(GLOB _srv_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv)
list(SORT _msg_files)
list(SORT _srv_files)
if(_msg_files)
  add_message_files(FILES ${_msg_files})
endif()
if(_srv_files)
  add_service_files(FILES ${_srv_files})
endif()
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs trajectory_msgs std_srvs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs sensor_msgs geometry_msgs trajectory_msgs std_srvs)

# The compiled kernels: jaco_teach.kinova_kdl_ext (KDL + Eigen). It lands beside catkin's generated
# __init__.py, which merges the devel folder with src/jaco_teach, so `import jaco_teach.kinova_kdl_ext`
# works from the devel space as from an install.
# module.cpp and py_args.cpp are the bindings; the other files are the kernels. The optimisation level
# is the build type's (Release: -O3); the vector kernels pick AVX2 or AVX-512 at run time (simd.hpp),
# so the module is built for the baseline CPU and runs anywhere.
pybind11_add_module(kinova_kdl_ext
  cpp/kinova_kdl_ext/module.cpp
  cpp/kinova_kdl_ext/py_args.cpp
  cpp/kinova_kdl_ext/arm_model.cpp
  cpp/kinova_kdl_ext/fk_batch.cpp
  cpp/kinova_kdl_ext/ik.cpp
  cpp/kinova_kdl_ext/promp.cpp
  cpp/kinova_kdl_ext/promp_eval.cpp
  cpp/kinova_kdl_ext/plant.cpp
  cpp/kinova_kdl_ext/simd.cpp
  cpp/kinova_kdl_ext/vec_math.cpp
  cpp/kinova_kdl_ext/timing.cpp)
target_include_directories(kinova_kdl_ext PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_link_libraries(kinova_kdl_ext PRIVATE ${orocos_kdl_LIBRARIES})
target_compile_options(kinova_kdl_ext PRIVATE -Wall -Wextra)
set_target_properties(kinova_kdl_ext PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS kinova_kdl_ext LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

# GUI translations: every .ts source compiles to a .qm beside the package's Python code.
find_program(LRELEASE_EXECUTABLE NAMES lrelease lrelease-qt5
  PATHS /usr/lib/qt5/bin /usr/lib/x86_64-linux-gnu/qt5/bin /usr/lib/aarch64-linux-gnu/qt5/bin)
file(GLOB _ts_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/jaco_teach/gui/translations/*.ts)
set(_qm_dir ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}/gui/translations)
set(_qm_files)
if(_ts_files)
  if(NOT LRELEASE_EXECUTABLE)
    message(FATAL_ERROR "lrelease not found: install qttools5-dev-tools to build the GUI translations")
  endif()
  foreach(_ts ${_ts_files})
    get_filename_component(_name ${_ts} NAME_WE)
    set(_qm ${_qm_dir}/${_name}.qm)
    add_custom_command(OUTPUT ${_qm}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_qm_dir}
      COMMAND ${LRELEASE_EXECUTABLE} -silent ${_ts} -qm ${_qm}
      DEPENDS ${_ts} COMMENT "lrelease ${_name}.ts")
    list(APPEND _qm_files ${_qm})
  endforeach()
  add_custom_target(jaco_teach_translations ALL DEPENDS ${_qm_files})
  install(FILES ${_qm_files} DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION}/gui/translations)
endif()

# Executables: every file in scripts/ gets a devel wrapper that runs the right interpreter.
file(GLOB _scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*)
if(_scripts)
  catkin_install_python(PROGRAMS ${_scripts} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(DIRECTORY launch config urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
