# quadmpc-video: the demo's video, rendered offscreen after the session from its recordings.
add_library(quadmpc_sim_video STATIC recorded_session.cpp ffmpeg_pipe.cpp video_program.cpp)
target_include_directories(quadmpc_sim_video PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadmpc_sim_video PUBLIC quadmpc_sim_core)
quadmpc_target_defaults(quadmpc_sim_video)

quadmpc_add_tool(quadmpc-video SOURCES main.cpp LIBS quadmpc_sim_video)
