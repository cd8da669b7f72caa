# quadmpc-canlog: record, replay and decode CAN logs in can-utils' candump format.
quadmpc_add_tool(quadmpc-canlog
  SOURCES main.cpp record.cpp replay.cpp decode.cpp clock.cpp
  LIBS quadmpc::can fmt::fmt)
