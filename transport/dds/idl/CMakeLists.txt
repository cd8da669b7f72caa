# The ROS 2 compatible message types, compiled by Cyclone's idlc into C. Final extensibility
# keeps the wire format plain XCDR1, which is what ROS 2's rmw_cyclonedds_cpp speaks.
set(idl_files builtin_interfaces.idl std_msgs.idl geometry_msgs.idl sensor_msgs.idl
  nav_msgs.idl tf2_msgs.idl visualization_msgs.idl quadmpc_msgs.idl)
idlc_generate(TARGET quadmpc_dds_idl FILES ${idl_files} DEFAULT_EXTENSIBILITY final)

# The generated C is compiled on its own, without the project's warning flags (it is not ours).
add_library(quadmpc_dds_idl_objects OBJECT)
target_link_libraries(quadmpc_dds_idl_objects PRIVATE quadmpc_dds_idl CycloneDDS::ddsc)

set(QUADMPC_DDS_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
foreach(idl ${idl_files})
  string(REPLACE ".idl" ".h" header ${idl})
  list(APPEND generated_headers ${CMAKE_CURRENT_BINARY_DIR}/${header})
endforeach()
install(FILES ${generated_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quadmpc/dds/idl)
