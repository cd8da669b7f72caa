# Helpers shared by every part of the tree, so each CMakeLists.txt stays short.

# Warnings and tuning for code written here (not for generated or third-party code).
function(quadmpc_target_defaults target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wnon-virtual-dtor>
    $<$<COMPILE_LANG_AND_ID:CXX,GNU>:-Wshadow=local>  # GCC's; clang (the fuzz preset) has not
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>)
  if(QUADMPC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(QUADMPC_NATIVE)
    # GCC 12 reports a false -Wmaybe-uninitialized, and a false -Warray-bounds on Eigen's
    # fixed-size 3-vectors loaded as 512-bit packs, inside its AVX-512 headers through Eigen.
    target_compile_options(${target} PRIVATE -march=native -Wno-maybe-uninitialized
                                             -Wno-array-bounds)
  endif()
endfunction()

# quadmpc_add_library(<part> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# Creates quadmpc_<part>, aliased and exported as quadmpc::<part>, with its public headers
# in ${CMAKE_CURRENT_SOURCE_DIR}/include.
function(quadmpc_add_library part)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(target quadmpc_${part})
  add_library(${target} ${ARG_SOURCES})
  add_library(quadmpc::${part} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${part} OUTPUT_NAME quadmpc_${part})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  quadmpc_target_defaults(${target})
  if(QUADMPC_NATIVE)
    # Eigen's fixed-size types change layout and alignment with the vector width: a program
    # built without -march=native against a native library crashes, so its users inherit it.
    target_compile_options(${target} INTERFACE -march=native)
  endif()
  install(TARGETS ${target} EXPORT quadmpcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY QUADMPC_LIBRARIES ${target})
endfunction()

# quadmpc_add_tool(<name> SOURCES ... LIBS ...): an installed command-line program.
function(quadmpc_add_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  quadmpc_target_defaults(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
