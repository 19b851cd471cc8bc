// Procedural stand-ins for the paper's three models (Martinek et al. 2018,
// Figure 1): wavy and curly human hair (Cem Yuksel's models, not
// redistributable) and a dog's fur. Sizes follow the paper: wavy 34,000 ×
// 22 curves ≈ 750k, curly 45,000 × 22 ≈ 1M, fur 250,000 × 4 = 1M curves.
// Curvature is calibrated so that Algorithm 1 cuts each model into about as
// many segments per curve over the paper's θ range as the text implies (the
// table is in the README). Model units, y up; deterministic by seed.
#pragma once

#include <cstdint>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// The generated models.
enum class HairStyle {
  wavy,   ///< head of long hair with a gentle low-frequency wave
  curly,  ///< the same head with tight helical curls
  fur,    ///< short, widely dispersed fur on a dog-like body
};

/// "wavy", "curly" or "fur"; anything else is an hb::Error listing these.
HairStyle parse_style(const std::string& name);

/// The name parse_style accepts.
const char* style_name(HairStyle style);

/// The paper's strand count for the style: wavy 34000, curly 45000, fur 250000.
unsigned default_strands(HairStyle style);

/// Points per strand: 23 for human hair (22 curves), 5 for fur (4 curves).
unsigned points_per_strand(HairStyle style);

/// Generates `strands` strands (0 → default_strands). Strand k depends only on
/// (seed, k), so a smaller count gives a prefix of a larger one.
///   wavy, curly: roots on the scalp of a head sphere of radius 10 at the
///     origin; strands lie along the scalp away from the crown, then fall
///     (down and a little back), flaring out; radius 0.025–0.035 at the root,
///     tapering to 40% at the tip.
///   fur: roots on a body ellipsoid of semi-axes 20 × 10 × 10 at the origin
///     (long axis x, head towards +x) and a head ellipsoid; strands 3–5
///     long leave along the normal tilted by up to 75° in a random direction
///     and bend, with random kinks; radius 0.04–0.06 at the root, tip 30%.
HairModel generate_hair(HairStyle style, unsigned strands, uint64_t seed);

}  // namespace hb
