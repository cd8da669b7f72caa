# quadmpc-bench: times FDDP on locomotion problems (JSON on stdout).
quadmpc_add_tool(quadmpc-bench SOURCES main.cpp options.cpp random_lq.cpp core_exchange.cpp
  LIBS quadmpc::solver quadmpc::dynamics)

