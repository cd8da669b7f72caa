#include "quadmpc/sim/simulation.hpp"

#include <cmath>
#include <stdexcept>

#include "quadmpc/can/candump_log.hpp"
#include "quadmpc/can/motor_catalog.hpp"
#include "quadmpc/sim/sim_scene.hpp"

namespace quadmpc::sim {
namespace {

can::MotorEmulatorConfig emulator_config(const can::MotorConfig& motor,
                                         const MotorSettings& settings) {
  can::MotorEmulatorConfig c;
  c.can_id = motor.can_id;
  c.master_id = motor.master_id;
  c.ranges = motor.ranges;
  c.reply_format = motor.reply_format;  // a CubeMars driver answers in its own layout
  c.pd_rate_hz = settings.pd_rate_hz;
  c.can_timeout_s = settings.can_timeout_s;
  c.torque_limit = settings.torque_limit;
  c.ambient_c = settings.ambient_c;
  // The thermal model's coefficients are the DM-J8009's: a larger motor heats slower at the
  // same torque (bison's DM-J10010 knees tripped over-temperature within 30 s of trotting).
  const double heating = can::thermal_heating_scale(motor.model);
  c.rotor_heating_c_per_nm2_s *= heating;
  c.mos_heating_c_per_nm2_s *= heating;
  return c;
}

// candump's interface column: the bus's own interface name when it has one, else the bus name.
std::string log_interface_name(const can::BusConfig& bus) {
  const bool plain = bus.spec.find(':') == std::string::npos && !bus.spec.empty() &&
                     bus.spec.size() <= 15 && bus.spec.find(' ') == std::string::npos;
  return plain ? bus.spec : bus.name;
}

}  // namespace

Simulation::Simulation(const SimConfig& config, const WarningSink& warn)
    : config_(config), imu_noise_(config.simulator.imu) {
  const Terrain terrain = sim_terrain(config_);
  robot_ = load_sim_scene(config_, terrain, warn);
  mjModel& m = *robot_.model;
  mjData& d = *robot_.data;
  const std::string& source = config_.path;

  auto body = [&](const std::string& link, const std::string& key) {
    const int id = mj_name2id(&m, mjOBJ_BODY, link.c_str());
    if (id < 0) {
      throw SimConfigError(source + ": " + key + ": the URDF has no link '" + link + "'");
    }
    return id;
  };
  imu_body_ = body(config_.robot.imu_link, "robot.imu_link");
  for (const std::string& foot : config_.robot.feet)
    foot_bodies_.push_back(body(foot, "robot.feet"));
  base_mass_ = m.body_mass[robot_.base_body];

  // Motors: every moving joint must have exactly one.
  const auto& table = config_.motors;
  for (const std::string& joint : robot_.tree.moving_joints) {
    if (table.find_joint(joint) < 0) {
      throw SimConfigError(source + ": joint '" + joint + "' of the URDF has no motor in motors:");
    }
  }
  for (const can::MotorConfig& mc : table.motors) {
    int j = -1;
    try {
      j = robot_.joint_index(mc.joint);
    } catch (const std::out_of_range&) {
      throw SimConfigError(source + ": motors: joint '" + mc.joint + "' is not in the URDF");
    }
    const int actuator = mj_name2id(&m, mjOBJ_ACTUATOR, mc.joint.c_str());
    if (actuator < 0) throw SimConfigError(source + ": no actuator for joint '" + mc.joint + "'");
    motors_.push_back(Motor{mc, can::MotorEmulator(emulator_config(mc, config_.simulator.motors)),
                            actuator, robot_.joint_qpos[static_cast<std::size_t>(j)],
                            robot_.joint_dof[static_cast<std::size_t>(j)], false});
  }

  for (std::size_t b = 0; b < table.buses.size(); ++b) {
    Bus bus;
    bus.name = table.buses[b].name;
    bus.log_interface = log_interface_name(table.buses[b]);
    can::BusOptions options;
    options.udp_hub_only = config_.simulator.udp_hub_only;
    for (std::size_t i = 0; i < motors_.size(); ++i) {
      if (motors_[i].table.bus_index == b) {
        bus.motors.push_back(i);
        options.receive_ids.push_back(motors_[i].table.can_id);
      }
    }
    bus.bus = can::open_can_bus(table.buses[b].spec, options);
    buses_.push_back(std::move(bus));
  }

  // Initial state: the standing pose, raised by initial_height_offset.
  const StandingPose& pose = config_.robot.standing_pose;
  mj_resetData(&m, &d);
  double* base = d.qpos + robot_.base_qpos;
  base[0] = pose.base_position[0];
  base[1] = pose.base_position[1];
  base[2] = pose.base_position[2] + config_.simulator.initial_height_offset + terrain.start_height;
  base[3] = pose.base_orientation_xyzw[3];  // MuJoCo: (w, x, y, z)
  base[4] = pose.base_orientation_xyzw[0];
  base[5] = pose.base_orientation_xyzw[1];
  base[6] = pose.base_orientation_xyzw[2];
  for (const auto& [joint, angle] : pose.joints) {
    d.qpos[robot_.joint_qpos[static_cast<std::size_t>(robot_.joint_index(joint))]] = angle;
  }
  mj_forward(&m, &d);
  ground_truth_ = compute_ground_truth();
  imu_truth_ = compute_imu();
  imu_reading_ = imu_truth_;
}

Simulation::~Simulation() {
  flush_logs();
}

double Simulation::time() const {
  return robot_.data->time;
}
double Simulation::timestep() const {
  return robot_.model->opt.timestep;
}

can::MotorTruth Simulation::truth(const Motor& motor) const {
  const mjData& d = *robot_.data;
  const double scale = motor.table.sign * motor.table.gear_ratio;
  can::MotorTruth t;
  t.position = scale * (d.qpos[motor.qpos] - motor.table.zero_offset);
  t.velocity = scale * d.qvel[motor.dof];
  return t;  // torque NaN: the feedback reports the emulator's own output
}

bool Simulation::lose(double probability) {
  return probability > 0.0 && uniform_(loss_rng_) < probability;
}

void Simulation::log_frame(Bus& bus, const can::CanFrame& frame) {
  if (!bus.log) return;
  can::LogRecord record;
  const double stamp = log_epoch_s_ + time();
  record.seconds = static_cast<std::int64_t>(std::floor(stamp));
  record.microseconds = static_cast<std::int32_t>(std::lround((stamp - std::floor(stamp)) * 1e6));
  if (record.microseconds >= 1'000'000) {
    record.seconds += 1;
    record.microseconds -= 1'000'000;
  }
  record.interface = bus.log_interface;
  record.frame = frame;
  bus.log->write(record);
}

void Simulation::add_noise(Bus& bus, std::size_t& n_replies) {
  can::CanFrame& reply = replies_[n_replies];
  if (lose(bus.noise.corrupt)) {
    for (std::size_t b = 0; b < reply.len; ++b)
      reply.data[b] = static_cast<std::uint8_t>(loss_rng_() & 0xFF);
    ++bus.counters.corrupted;
  }
  log_frame(bus, reply);
  ++n_replies;
  if (lose(bus.noise.impostor) && n_replies < replies_.size()) {
    can::CanFrame& second = replies_[n_replies];
    second = reply;
    // Position, velocity and torque (bytes 1-5); its temperatures are a motor's like ours.
    for (std::size_t b = 1; b < std::min<std::size_t>(6, second.len); ++b)
      second.data[b] = static_cast<std::uint8_t>(loss_rng_() & 0xFF);
    log_frame(bus, replies_[n_replies++]);
    ++bus.counters.impostors;
  }
  if (lose(bus.noise.foreign) && n_replies < replies_.size()) {
    std::uint32_t id = 0;
    bool ours = true;
    while (ours) {
      id = static_cast<std::uint32_t>(loss_rng_() % (can::kStandardIdMask + 1));
      ours = false;
      for (std::size_t index : bus.motors)
        ours = ours || id == motors_[index].table.master_id || id == motors_[index].table.can_id;
    }
    std::uint8_t bytes[8];
    for (auto& b : bytes) b = static_cast<std::uint8_t>(loss_rng_() & 0xFF);
    replies_[n_replies] = can::make_classic_frame(id, bytes);
    log_frame(bus, replies_[n_replies++]);
    ++bus.counters.foreign;
  }
}

std::size_t Simulation::serve_buses() {
  std::size_t total = 0;
  const double now = time();
  for (Bus& bus : buses_) {
    for (;;) {
      const can::ReceiveResult r = bus.bus->receive(inbox_);
      if (r.received == 0) break;
      total += r.received;
      bus.counters.frames_in += r.received;
      std::size_t n_replies = 0;
      for (std::size_t i = 0; i < r.received; ++i) {
        if (lose(bus.loss)) {
          ++bus.counters.dropped_in;
          continue;
        }
        log_frame(bus, inbox_[i]);
        for (std::size_t index : bus.motors) {
          Motor& motor = motors_[index];
          if (motor.silent || n_replies >= replies_.size()) continue;
          if (!motor.emulator.handle_frame(inbox_[i], now, truth(motor), replies_[n_replies])) {
            continue;
          }
          if (lose(bus.loss)) {
            ++bus.counters.dropped_out;
            continue;
          }
          add_noise(bus, n_replies);
        }
      }
      const can::SendResult sent = bus.bus->send({replies_.data(), n_replies});
      bus.counters.replies += sent.sent;
      if (sent.sent < n_replies) bus.counters.send_failures += n_replies - sent.sent;
      if (r.received < inbox_.size()) break;
    }
  }
  return total;
}

StepOutputs Simulation::step() {
  mjModel& m = *robot_.model;
  mjData& d = *robot_.data;
  const double now = d.time;
  for (Motor& motor : motors_) {
    const double tau_motor = motor.emulator.step(now, truth(motor));
    d.ctrl[motor.actuator] = motor.table.sign * motor.table.gear_ratio * tau_motor;
  }
  for (int k = 0; k < 6; ++k) d.xfrc_applied[6 * robot_.base_body + k] = trunk_wrench_[k];

  // mj_step's Euler path, split so the sensors see the accelerations of this very state.
  mj_checkPos(&m, &d);
  mj_checkVel(&m, &d);
  mj_forward(&m, &d);
  mj_checkAcc(&m, &d);
  StepOutputs out;
  const double eps = 1e-9;
  if (now + eps >= next_ground_truth_t_) {
    compute_ground_truth(ground_truth_);
    next_ground_truth_t_ += 1.0 / config_.simulator.ground_truth_rate_hz;
    out.ground_truth = true;
  }
  if (now + eps >= next_imu_t_) {
    mj_rnePostConstraint(&m, &d);
    imu_truth_ = compute_imu();
    imu_reading_ = imu_noise_.measure(imu_truth_);
    next_imu_t_ += 1.0 / config_.simulator.imu.rate_hz;
    out.imu = true;
  }
  mj_Euler(&m, &d);
  return out;
}

ImuReading Simulation::compute_imu() const {
  const mjModel& m = *robot_.model;
  const mjData& d = *robot_.data;
  ImuReading r;
  r.t = d.time;
  const double* q = d.xquat + 4 * imu_body_;
  r.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  mjtNum velocity[6];
  // mjOBJ_XBODY: the body's own frame. mjOBJ_BODY would give the velocity and acceleration in
  // its inertial frame (the principal axes at the centre of mass): an IMU on a trunk whose
  // principal axes are turned read gravity upside down (pico) or sideways (ANYmal B's IMU link),
  // and the estimate sank 2-3 cm until the robot tipped over.
  mj_objectVelocity(&m, &d, mjOBJ_XBODY, imu_body_, velocity, 1);
  r.angular_velocity = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
  // cacc (from mj_rnePostConstraint) holds the world's acceleration as -gravity, so this is
  // the specific force an accelerometer measures.
  mjtNum acceleration[6];
  mj_objectAcceleration(&m, &d, mjOBJ_XBODY, imu_body_, acceleration, 1);
  r.linear_acceleration = Eigen::Vector3d(acceleration[3], acceleration[4], acceleration[5]);
  return r;
}

GroundTruth Simulation::compute_ground_truth() const {
  GroundTruth g;
  compute_ground_truth(g);
  return g;
}

void Simulation::compute_ground_truth(GroundTruth& g) const {
  const mjModel& m = *robot_.model;
  const mjData& d = *robot_.data;
  g.t = d.time;
  const double* q = d.qpos + robot_.base_qpos;
  g.position = Eigen::Vector3d(q[0], q[1], q[2]);
  g.orientation = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  const double* v = d.qvel + robot_.base_dof;
  g.linear_velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  g.angular_velocity = Eigen::Vector3d(v[3], v[4], v[5]);
  g.joint_positions.resize(static_cast<Eigen::Index>(motors_.size()));
  for (std::size_t i = 0; i < motors_.size(); ++i)
    g.joint_positions[static_cast<Eigen::Index>(i)] = d.qpos[motors_[i].qpos];
  g.foot_forces.resize(foot_bodies_.size());
  for (Eigen::Vector3d& f : g.foot_forces) f.setZero();
  for (int c = 0; c < d.ncon; ++c) {
    const mjContact& contact = d.contact[c];
    const int body1 = m.geom_bodyid[contact.geom1];
    const int body2 = m.geom_bodyid[contact.geom2];
    for (std::size_t f = 0; f < foot_bodies_.size(); ++f) {
      if (body1 != foot_bodies_[f] && body2 != foot_bodies_[f]) continue;
      mjtNum local[6];
      mj_contactForce(&m, &d, c, local);
      // The contact frame's rows are the normal and two tangents; the force acts on geom2 from
      // geom1 along the normal, which points from geom1 to geom2.
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(contact.frame);
      const Eigen::Vector3d on_geom2 =
          frame.transpose() * Eigen::Vector3d(local[0], local[1], local[2]);
      g.foot_forces[f] += body2 == foot_bodies_[f] ? on_geom2 : Eigen::Vector3d(-on_geom2);
    }
  }
}

Eigen::VectorXd Simulation::joint_positions() const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(motors_.size()));
  for (std::size_t i = 0; i < motors_.size(); ++i) {
    q[static_cast<Eigen::Index>(i)] = robot_.data->qpos[motors_[i].qpos];
  }
  return q;
}

Eigen::VectorXd Simulation::joint_velocities() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(motors_.size()));
  for (std::size_t i = 0; i < motors_.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = robot_.data->qvel[motors_[i].dof];
  }
  return v;
}

Eigen::VectorXd Simulation::joint_torques() const {
  Eigen::VectorXd tau(static_cast<Eigen::Index>(motors_.size()));
  for (std::size_t i = 0; i < motors_.size(); ++i) {
    tau[static_cast<Eigen::Index>(i)] = robot_.data->ctrl[motors_[i].actuator];
  }
  return tau;
}

void Simulation::set_trunk_wrench(const Eigen::Vector3d& force_world,
                                  const Eigen::Vector3d& torque_world) {
  trunk_wrench_.head<3>() = force_world;
  trunk_wrench_.tail<3>() = torque_world;
}

void Simulation::add_trunk_payload(double mass_kg) {
  double& mass = robot_.model->body_mass[robot_.base_body];
  if (mass + mass_kg <= 0.0) {
    throw std::invalid_argument("payload change would leave the trunk without mass");
  }
  // A point mass at the trunk's centre of mass: the mass grows, the inertia about the centre
  // of mass stays.
  mass += mass_kg;
}

double Simulation::trunk_mass() const {
  return robot_.model->body_mass[robot_.base_body];
}

void Simulation::set_motor_silent(std::size_t motor, bool silent) {
  motors_.at(motor).silent = silent;
}

void Simulation::inject_motor_error(std::size_t motor, can::MotorStatus error) {
  motors_.at(motor).emulator.inject_error(error);
}

void Simulation::set_motor_temperatures(std::size_t motor, std::optional<double> rotor_c,
                                        std::optional<double> mos_c) {
  can::MotorEmulator& emulator = motors_.at(motor).emulator;
  emulator.set_temperatures(rotor_c.value_or(emulator.rotor_temperature_c()),
                            mos_c.value_or(emulator.mos_temperature_c()));
}

void Simulation::set_frame_noise(std::size_t bus, const FrameNoise& noise) {
  for (const double p : {noise.corrupt, noise.impostor, noise.foreign})
    if (!(p >= 0.0 && p <= 1.0))
      throw std::invalid_argument("frame noise probabilities must be within [0, 1]");
  buses_.at(bus).noise = noise;
}

void Simulation::set_frame_loss(std::size_t bus, double probability) {
  if (!(probability >= 0.0 && probability <= 1.0)) {
    throw std::invalid_argument("frame loss probability must be within [0, 1]");
  }
  buses_.at(bus).loss = probability;
}

void Simulation::start_candump_logs(const std::string& directory, double epoch_s) {
  log_epoch_s_ = epoch_s;
  for (Bus& bus : buses_) {
    const std::string path = directory + "/" + bus.name + ".log";
    bus.log_file = std::make_unique<std::ofstream>(path);
    if (!*bus.log_file) throw std::runtime_error("cannot write candump log '" + path + "'");
    bus.log = std::make_unique<can::CandumpWriter>(*bus.log_file);
  }
}

void Simulation::flush_logs() {
  for (Bus& bus : buses_) {
    if (bus.log_file) bus.log_file->flush();
  }
}

}  // namespace quadmpc::sim
