#include "recorded_session.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace quadmpc::sim {
namespace {

constexpr double kLeadInS = 1.0;        // of the robot lying still before the first phase
constexpr double kSpeedWindowS = 0.5;   // the caption's speed: the mean over this
constexpr double kSolverWindowS = 1.0;  // the caption's solver rate: solves over this

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

std::optional<double> number(const std::string& text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// A CSV of numbers with a header; rows that do not parse (a torn last line) are left out.
struct Table {
  std::map<std::string, int> columns;
  std::vector<std::vector<double>> rows;

  int column(const std::string& name) const {
    const auto it = columns.find(name);
    return it == columns.end() ? -1 : it->second;
  }
};

std::optional<Table> read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  Table table;
  std::string line;
  if (!std::getline(in, line)) return table;
  const std::vector<std::string> header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) table.columns[header[i]] = static_cast<int>(i);
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line);
    if (fields.size() != header.size()) continue;
    std::vector<double> row;
    for (const std::string& f : fields) {
      const auto x = number(f);
      if (!x) break;
      row.push_back(*x);
    }
    if (row.size() == header.size()) table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace

RecordedSession::RecordedSession(const std::string& directory, const MujocoRobot& robot,
                                 const std::vector<std::string>& feet)
    : nq_(robot.model->nq),
      qpos0_(robot.model->qpos0, robot.model->qpos0 + robot.model->nq),
      base_qpos_(robot.base_qpos) {
  const std::string truth_path = directory + "/ground_truth.csv";
  const std::optional<Table> truth = read_table(truth_path);
  if (!truth) throw RecordingError("cannot read " + truth_path);
  for (const char* name : {"t", "x", "y", "z", "qx", "qy", "qz", "qw", "vx", "vy"}) {
    if (truth->column(name) < 0) throw RecordingError(truth_path + ": no column " + name);
  }
  // The fixed columns are read as runs: x y z, qx qy qz qw, vx vy (ground_truth_csv.hpp).
  if (truth->column("y") != truth->column("x") + 1 ||
      truth->column("z") != truth->column("x") + 2 ||
      truth->column("qw") != truth->column("qx") + 3 ||
      truth->column("vy") != truth->column("vx") + 1) {
    throw RecordingError(truth_path + ": its columns are not in quadmpc-sim's order");
  }
  if (truth->rows.size() < 2) throw RecordingError(truth_path + ": fewer than two rows");
  for (std::size_t j = 0; j < robot.tree.moving_joints.size(); ++j) {
    const std::string& joint = robot.tree.moving_joints[j];
    const int column = truth->column("q_" + joint);
    if (column < 0) {
      throw RecordingError(truth_path + ": no column q_" + joint +
                           " (a simulator older than the joint angles in the ground truth?)");
    }
    joint_columns_.emplace_back(column, robot.joint_qpos[j]);
  }
  for (const std::string& foot : feet) force_columns_.push_back(truth->column(foot + "_fx"));
  truth_ = truth->rows;

  if (const auto clock = read_table(directory + "/sim_clock.csv")) {
    const int t = clock->column("t"), mono = clock->column("monotonic_s");
    if (t >= 0 && mono >= 0) {
      for (const auto& row : clock->rows) clock_.emplace_back(row[t], row[mono]);
    }
  }
  if (const auto solves = read_table(directory + "/solves.csv")) {
    const int t = solves->column("t"), vx = solves->column("vx_cmd"), vy = solves->column("vy_cmd"),
              yaw = solves->column("yaw_rate_cmd");
    if (t >= 0 && vx >= 0 && vy >= 0 && yaw >= 0) {
      for (const auto& row : solves->rows)
        solves_.push_back({row[t], Eigen::Vector3d(row[vx], row[vy], row[yaw])});
    }
  }
  // phases.csv: t,phase,"command" (the command quoted, so only the first two fields are read).
  std::ifstream phases(directory + "/phases.csv");
  std::string line;
  std::getline(phases, line);
  while (std::getline(phases, line)) {
    const std::vector<std::string> fields = split(line);
    if (fields.size() < 2) continue;
    if (const auto t = number(fields[0])) phases_.push_back({*t, fields[1]});
  }

  time_ = truth->column("t");
  position_ = truth->column("x");
  orientation_ = truth->column("qx");
  velocity_ = truth->column("vx");
  start_ = truth_.front()[time_];
  end_ = truth_.back()[time_];
  if (!phases_.empty()) {
    if (const auto first = other_clock(phases_.front().monotonic_s, false))
      start_ = std::clamp(*first - kLeadInS, start_, end_);
  }
}

std::size_t RecordedSession::row_at(double t) const {
  // The last row at or before t (the ground truth's 2 ms steps are finer than a video frame).
  const auto after = std::upper_bound(truth_.begin(), truth_.end(), t,
                                      [&](double x, const auto& row) { return x < row[time_]; });
  return after == truth_.begin() ? 0 : static_cast<std::size_t>(after - truth_.begin() - 1);
}

// The clock record is a shift between the clocks that changes at each pause: from the last
// row at or before x on one clock to the other.
std::optional<double> RecordedSession::other_clock(double x, bool from_sim) const {
  const auto key = [from_sim](const auto& row) { return from_sim ? row.first : row.second; };
  const auto after = std::upper_bound(clock_.begin(), clock_.end(), x,
                                      [&](double v, const auto& row) { return v < key(row); });
  if (after == clock_.begin()) return std::nullopt;
  const auto& [sim_t, mono] = *(after - 1);
  return from_sim ? mono + (x - sim_t) : sim_t + (x - mono);
}

double RecordedSession::poster_time() const {
  for (std::size_t i = 0; i + 1 < phases_.size(); ++i) {
    if (phases_[i].name != "walk") continue;
    const auto from = other_clock(phases_[i].monotonic_s, false);
    const auto to = other_clock(phases_[i + 1].monotonic_s, false);
    if (from && to) return std::clamp(0.5 * (*from + *to), start_, end_);
  }
  return 0.5 * (start_ + end_);
}

SceneState RecordedSession::state_at(double t) const {
  const std::vector<double>& row = truth_[row_at(t)];
  SceneState state;
  state.t = t;
  state.qpos = qpos0_;
  double* base = state.qpos.data() + base_qpos_;
  for (int k = 0; k < 3; ++k) base[k] = row[static_cast<std::size_t>(position_ + k)];
  base[3] = row[static_cast<std::size_t>(orientation_ + 3)];  // MuJoCo: w, x, y, z
  for (int k = 0; k < 3; ++k) base[4 + k] = row[static_cast<std::size_t>(orientation_ + k)];
  for (const auto& [column, qpos] : joint_columns_)
    state.qpos[static_cast<std::size_t>(qpos)] = row[static_cast<std::size_t>(column)];
  for (const int column : force_columns_) {
    state.foot_forces.push_back(column < 0
                                    ? Eigen::Vector3d::Zero()
                                    : Eigen::Vector3d(row[static_cast<std::size_t>(column)],
                                                      row[static_cast<std::size_t>(column + 1)],
                                                      row[static_cast<std::size_t>(column + 2)]));
  }
  state.command = caption_at(t).command;
  return state;
}

CaptionFields RecordedSession::caption_at(double t) const {
  CaptionFields fields;
  fields.t = t;
  // The speed along the heading, averaged over the last half second (a trot rocks the trunk).
  const std::size_t to = row_at(t), from = row_at(t - kSpeedWindowS);
  double sum = 0.0;
  for (std::size_t i = from; i <= to; ++i) {
    const std::vector<double>& row = truth_[i];
    const auto at = [&](int column, int k) { return row[static_cast<std::size_t>(column + k)]; };
    const Eigen::Quaterniond q(at(orientation_, 3), at(orientation_, 0), at(orientation_, 1),
                               at(orientation_, 2));
    sum += heading_speed(q.normalized(), Eigen::Vector3d(at(velocity_, 0), at(velocity_, 1), 0));
  }
  fields.speed = sum / static_cast<double>(to - from + 1);

  const std::optional<double> mono = other_clock(t, true);
  if (!mono) return fields;
  for (const Phase& phase : phases_) {
    if (phase.monotonic_s <= *mono) fields.phase = phase.name;
  }
  const auto newest = std::upper_bound(solves_.begin(), solves_.end(), *mono,
                                       [](double x, const Solve& s) { return x < s.monotonic_s; });
  if (newest != solves_.begin()) {
    fields.command = (newest - 1)->command;
    const auto oldest =
        std::upper_bound(solves_.begin(), solves_.end(), *mono - kSolverWindowS,
                         [](double x, const Solve& s) { return x < s.monotonic_s; });
    fields.solver_rate_hz = static_cast<double>(newest - oldest) / kSolverWindowS;
  }
  return fields;
}

}  // namespace quadmpc::sim
