# quadmpc_mujoco_robot: loads a robot's URDF into MuJoCo (floating or fixed base) and offers a
# reference for the dynamics tests in Pinocchio's conventions. Internal, not installed.

# TinyXML (2.6, built with TIXML_USE_STL on Debian) is what urdfdom itself parses with; we use
# it to edit the URDF text before MuJoCo sees it.
find_path(QUADMPC_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(QUADMPC_TINYXML_LIBRARY NAMES tinyxml REQUIRED)

add_library(quadmpc_mujoco_robot STATIC
  src/urdf_description.cpp
  src/urdf_for_mujoco.cpp
  src/mjcf_scene.cpp
  src/mujoco_model.cpp
  src/collision_geometry.cpp
  src/mujoco_reference.cpp
  src/terrain.cpp)
target_include_directories(quadmpc_mujoco_robot
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${QUADMPC_TINYXML_INCLUDE_DIR})
target_link_libraries(quadmpc_mujoco_robot
  PUBLIC mujoco::mujoco Eigen3::Eigen
  PRIVATE ${QUADMPC_TINYXML_LIBRARY})
quadmpc_target_defaults(quadmpc_mujoco_robot)
