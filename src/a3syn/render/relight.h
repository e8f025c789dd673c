#pragma once
// Perturbed shading for one view (issue 13, docs/benchmark.md "--relight"): another light
// direction and intensity, another background colour and a colour tint of the object, drawn
// from a seed. The benchmark's oracle renders its proposals this way so that images of the
// target no longer match our renders pixel for pixel, the way a generated image would not;
// geometry (masks, vertex pixels, visibility) is untouched.
#include <cstdint>
#include <initializer_list>

#include "a3syn/render/shading.h"

namespace a3syn {

struct RelightOptions {
  //! Light azimuth (about the camera's up axis) within this many degrees either side of the
  //! base light's.
  double azimuth_spread_deg = 60.0;
  //! Light elevation above the camera's horizontal plane, uniform in [min, max] degrees.
  double elevation_min_deg = 10.0;
  double elevation_max_deg = 70.0;
  //! Factors on the base diffuse (the light's intensity) and ambient strengths, uniform in
  //! [1 - spread, 1 + spread].
  double diffuse_spread = 0.4;
  double ambient_spread = 0.4;
  //! Per colour channel, the object's linear albedo (texture, factor, vertex colours) times a
  //! factor uniform in [1 - spread, 1 + spread]: a tint, not only a brightness change.
  double tint_spread = 0.25;
  //! A background colour uniform over sRGB (each channel 0 to 255) instead of the base one.
  bool background = true;
};

//! base with the light, background and the tint of mesh 0 (the object, as render_layers
//! draws it) drawn from seed; the same seed gives the same shading. InvalidInput for ranges
//! out of order or spreads outside [0, 1).
ShadeOptions relit_shading(const ShadeOptions& base, const RelightOptions& options,
                           std::uint64_t seed);

//! A well-mixed seed from a seed and a few integers (splitmix64 steps), for per-view draws.
std::uint64_t mix_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> values);

}  // namespace a3syn
