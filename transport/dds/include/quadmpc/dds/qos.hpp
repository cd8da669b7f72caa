#pragma once
// QoS builder. The two presets are the project's policy: commands are reliable keep-last 1 (the
// newest command is the only one that matters, but it must arrive), telemetry is best effort
// (a late sample is worthless; never slow the publisher down for a slow viewer).
#include <dds/dds.h>

#include <chrono>
#include <cstdint>

namespace quadmpc::dds {

class Qos {
 public:
  Qos();
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);

  Qos& reliable(std::chrono::milliseconds max_blocking = std::chrono::milliseconds(100));
  Qos& best_effort();
  Qos& keep_last(std::int32_t depth);
  Qos& volatile_durability();
  Qos& transient_local();

  const dds_qos_t* get() const noexcept { return qos_; }
  // For the settings this builder has no method for (participant properties).
  dds_qos_t* raw() noexcept { return qos_; }

  // Reliable, keep-last 1, volatile: what `ros2 topic pub` offers by default.
  static Qos command();
  // Best effort, keep-last `depth`, volatile: ROS 2's "sensor data" profile.
  static Qos telemetry(std::int32_t depth = 1);
  // Reliable, keep-last 1, volatile: what RViz2's displays and tf2 listeners ask for by
  // default. A reliable writer also serves best-effort readers; with keep-last 1 it never waits
  // for a slow one.
  static Qos viewer();
  // Reliable, keep-last 1, transient local: the newest sample waits for readers that join later
  // (/robot_description, as robot_state_publisher offers it).
  static Qos latched();

 private:
  dds_qos_t* qos_;
};

}  // namespace quadmpc::dds
