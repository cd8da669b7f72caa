#include "quadmpc/sim/mujoco/terrain.hpp"

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

namespace quadmpc::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLongWay = 20.0;  // m: platforms and plateaus run this far

using Params = std::map<std::string, double>;

Params parseParams(const std::string& text, const std::string& description) {
  Params out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("terrain '" + description + "': '" + item +
                                  "' is not NAME=VALUE");
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() - eq - 1 || !std::isfinite(value))
      throw std::invalid_argument("terrain '" + description + "': '" + item.substr(eq + 1) +
                                  "' is not a number");
    out[item.substr(0, eq)] = value;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double take(Params& p, const std::string& name, double fallback, const std::string& description,
            bool required = false) {
  const auto it = p.find(name);
  if (it == p.end()) {
    if (required) throw std::invalid_argument("terrain '" + description + "': needs " + name);
    return fallback;
  }
  const double v = it->second;
  p.erase(it);
  return v;
}

// A box whose top is at `top` over x in [x0, x1].
TerrainBox slab(double x0, double x1, double top) {
  TerrainBox b;
  const double depth = std::max(top, 0.0) + 0.5;  // reaches below the plane
  b.centre = {0.5 * (x0 + x1), 0.0, top - 0.5 * depth};
  b.half_size = {0.5 * (x1 - x0), kTerrainHalfWidth, 0.5 * depth};
  return b;
}

}  // namespace

Terrain makeTerrain(const std::string& description) {
  Terrain t;
  t.description = description.empty() ? "flat" : description;
  const std::size_t colon = t.description.find(':');
  const std::string kind = t.description.substr(0, colon);
  Params p = colon == std::string::npos
                 ? Params{}
                 : parseParams(t.description.substr(colon + 1), t.description);
  const double at = take(p, "at", 1.0, t.description);
  if (kind == "flat") {
    // nothing but the plane
  } else if (kind == "step") {
    const double h = take(p, "height", 0.0, t.description, true);
    if (h > 0.0) t.boxes.push_back(slab(at, at + kLongWay, h));
    if (h < 0.0) {
      t.boxes.push_back(slab(-kLongWay, at, -h));
      t.start_height = -h;
    }
  } else if (kind == "slope") {
    const double deg = take(p, "angle", 0.0, t.description, true);
    const double length = take(p, "length", 3.0, t.description);
    if (std::abs(deg) >= 45.0 || !(length > 0.0))
      throw std::invalid_argument("terrain '" + t.description +
                                  "': angle must be within ±45 and length positive");
    const double a = std::abs(deg) * kPi / 180.0;
    const double rise = length * std::tan(a);
    // The ramp: a thin box tilted about y, its top surface from (x0, 0) to (x0 + length, rise)
    // for the way up (mirrored for the way down).
    TerrainBox ramp;
    const double thickness = 0.2;
    const double half_len = 0.5 * length / std::cos(a);
    ramp.half_size = {half_len, kTerrainHalfWidth, 0.5 * thickness};
    const double mid_x = at + 0.5 * length;
    // The centre sits half a thickness below the surface's midpoint, along the surface normal.
    const double sign = deg > 0.0 ? 1.0 : -1.0;
    const double surface_mid_z = 0.5 * rise;
    ramp.pitch = -sign * a;  // MuJoCo: positive pitch about y lowers the +x end
    ramp.centre = {mid_x + sign * std::sin(a) * 0.5 * thickness, 0.0,
                   surface_mid_z - std::cos(a) * 0.5 * thickness};
    t.boxes.push_back(ramp);
    if (deg > 0.0) {
      t.boxes.push_back(slab(at + length, at + length + kLongWay, rise));
    } else {
      t.boxes.push_back(slab(-kLongWay, at, rise));
      t.start_height = rise;
    }
  } else if (kind == "stairs") {
    const double rise = take(p, "rise", 0.0, t.description, true);
    const double run = take(p, "run", 0.0, t.description, true);
    const int count = static_cast<int>(take(p, "count", 5, t.description));
    if (!(run > 0.0) || count < 1)
      throw std::invalid_argument("terrain '" + t.description + "': run > 0 and count >= 1");
    const double total = std::abs(rise) * count;
    if (rise > 0.0) {
      for (int i = 0; i < count; ++i) {
        const double x0 = at + i * run;
        const double x1 = i + 1 == count ? x0 + kLongWay : x0 + run;
        t.boxes.push_back(slab(x0, x1, (i + 1) * rise));
      }
    } else {
      t.boxes.push_back(slab(-kLongWay, at, total));
      for (int i = 1; i < count; ++i)
        t.boxes.push_back(slab(at + (i - 1) * run, at + i * run, total - i * std::abs(rise)));
      t.start_height = total;
    }
  } else if (kind == "rough") {
    const double amplitude = take(p, "amplitude", 0.0, t.description, true);
    const double cell = take(p, "cell", 0.15, t.description);
    const double length = take(p, "length", 6.0, t.description);
    const auto seed = static_cast<unsigned>(take(p, "seed", 1, t.description));
    if (!(amplitude >= 0.0) || !(cell > 0.01) || !(length > 0.0))
      throw std::invalid_argument("terrain '" + t.description +
                                  "': amplitude >= 0, cell > 0.01 and length > 0");
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> top(0.0, 2.0 * amplitude);
    const int nx = static_cast<int>(std::ceil(length / cell));
    const int ny = static_cast<int>(std::ceil(2.0 * 1.0 / cell));  // 1 m either side
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        TerrainBox b = slab(at + i * cell, at + (i + 1) * cell, top(rng));
        b.half_size.y() = 0.5 * cell;
        b.centre.y() = -1.0 + (j + 0.5) * cell;
        t.boxes.push_back(b);
      }
    }
  } else {
    throw std::invalid_argument("terrain '" + t.description +
                                "': not flat, step, slope, stairs or rough");
  }
  if (!p.empty())
    throw std::invalid_argument("terrain '" + t.description + "': unknown parameter '" +
                                p.begin()->first + "'");
  return t;
}

double terrainHeight(const Terrain& terrain, double x, double y) {
  double z = 0.0;
  for (const TerrainBox& b : terrain.boxes) {
    // Into the box's frame (rotation about y by pitch), then the top face's height there.
    const double dx = x - b.centre.x(), dy = y - b.centre.y();
    if (std::abs(dy) > b.half_size.y()) continue;
    const double c = std::cos(b.pitch), s = std::sin(b.pitch);
    // World x along the tilted top: local x = dx / c at the top face (small correction ignored
    // for the face's own thickness, which the along-normal offset accounts for).
    const double local_x = (dx - s * b.half_size.z()) / c;
    if (std::abs(local_x) > b.half_size.x()) continue;
    // Top face point: centre + R·(local_x, ·, half_z); R about y: x' = c·x + s·z, z' = −s·x + c·z.
    const double top = b.centre.z() - s * local_x + c * b.half_size.z();
    z = std::max(z, top);
  }
  return z;
}

}  // namespace quadmpc::sim
