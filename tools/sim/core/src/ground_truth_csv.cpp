#include "quadmpc/sim/ground_truth_csv.hpp"

#include <cstdio>
#include <stdexcept>

namespace quadmpc::sim {

GroundTruthCsv::GroundTruthCsv(const std::string& path, const std::vector<std::string>& feet,
                               const std::vector<std::string>& joints)
    : out_(path) {
  if (!out_) throw std::runtime_error("cannot write '" + path + "'");
  out_ << kGroundTruthCsvHeader;
  for (const std::string& foot : feet) {
    out_ << ',' << foot << "_fx," << foot << "_fy," << foot << "_fz";
  }
  for (const std::string& joint : joints) out_ << ",q_" << joint;
  out_ << '\n';
}

void GroundTruthCsv::write(const GroundTruth& g) {
  const Eigen::Quaterniond& q = g.orientation;
  // %.9g keeps nanometres and nano-radians without bloating the file.
  std::snprintf(line_, sizeof line_,
                "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", g.t,
                g.position.x(), g.position.y(), g.position.z(), q.x(), q.y(), q.z(), q.w(),
                g.linear_velocity.x(), g.linear_velocity.y(), g.linear_velocity.z(),
                g.angular_velocity.x(), g.angular_velocity.y(), g.angular_velocity.z());
  out_ << line_;
  for (const Eigen::Vector3d& f : g.foot_forces) {
    std::snprintf(line_, sizeof line_, ",%.6g,%.6g,%.6g", f.x(), f.y(), f.z());
    out_ << line_;
  }
  for (const double angle : g.joint_positions) {
    std::snprintf(line_, sizeof line_, ",%.7g", angle);
    out_ << line_;
  }
  out_ << '\n';
}

}  // namespace quadmpc::sim
