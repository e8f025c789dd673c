#include "a3syn/render/relight.h"

#include <cmath>
#include <numbers>
#include <random>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void check_spread(double s, const char* name) {
  if (!(s >= 0 && s < 1))
    throw InvalidInput(std::string("relight: ") + name + " must be in [0, 1), got " +
                       std::to_string(s));
}

}  // namespace

std::uint64_t mix_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> values) {
  std::uint64_t h = splitmix(seed);
  for (std::uint64_t v : values) h = splitmix(h ^ splitmix(v));
  return h;
}

ShadeOptions relit_shading(const ShadeOptions& base, const RelightOptions& o, std::uint64_t seed) {
  check_spread(o.diffuse_spread, "diffuse_spread");
  check_spread(o.ambient_spread, "ambient_spread");
  check_spread(o.tint_spread, "tint_spread");
  if (!(o.azimuth_spread_deg >= 0 && o.azimuth_spread_deg <= 180) ||
      !(o.elevation_min_deg >= -90 && o.elevation_min_deg <= o.elevation_max_deg &&
        o.elevation_max_deg <= 90))
    throw InvalidInput(
        "relight: azimuth spread must be in [0, 180] and elevations ordered in "
        "[-90, 90] degrees");
  const Vec3 l = base.light_direction;
  if (!(l.norm() > 0)) throw InvalidInput("relight: the base light direction is zero");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double deg = std::numbers::pi / 180.0;
  // Camera coordinates: +Y up, +Z towards the viewer; azimuth 0 is a light behind the camera.
  const double az = std::atan2(l.x(), l.z()) + o.azimuth_spread_deg * deg * u(rng);
  const double el =
      (o.elevation_min_deg + (o.elevation_max_deg - o.elevation_min_deg) * 0.5 * (u(rng) + 1.0)) *
      deg;
  ShadeOptions s = base;
  s.light_direction = Vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  s.diffuse = base.diffuse * (1.0 + o.diffuse_spread * u(rng));
  s.ambient = base.ambient * (1.0 + o.ambient_spread * u(rng));
  Vec3 tint;
  for (int c = 0; c < 3; ++c) tint[c] = 1.0 + o.tint_spread * u(rng);
  s.mesh_tint = {tint};
  if (o.background) {
    std::uniform_int_distribution<int> byte(0, 255);
    for (std::uint8_t& c : s.background) c = static_cast<std::uint8_t>(byte(rng));
  }
  return s;
}

}  // namespace a3syn
