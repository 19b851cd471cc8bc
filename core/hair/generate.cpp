#include "core/hair/generate.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/math/random.h"

namespace hb {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// ---------------------------------------------------------------------------
// Calibration. Every number that shapes the curvature is here. They were tuned
// (by measuring, seed 1, default sizes) for the segments per curve Algorithm 1
// gives over the paper's θ lists; the measured table is in the README and
// generate_test.cpp guards it. Wider parameter ranges spread d_max, which is
// what keeps the count at the largest θ above one for curly hair.

/// Human head and strands.
struct HumanParams {
  float head_radius = 10.0f;
  float length_min, length_max;                ///< strand length along its path
  float lift_min = 0.05f, lift_max = 0.5f;     ///< height above the scalp the strand settles at
  float flare_min = 0.01f, flare_max = 0.06f;  ///< outward drift per unit of falling length
  float ramp = 4.0f;  ///< wave/curl amplitude grows from 0 over this length from the root
  float amplitude_min, amplitude_max;  ///< wave amplitude / curl radius
  float period_min, period_max;        ///< wave length / curl pitch along the path
  bool helix;                          ///< curls (helix) rather than a planar wave
};

// Wavy: a 0.2–0.4 wave over 8–12 units plus the scalp's own bend give curves
// (~1.2 long) a d_max of 0.01–0.045 (median 0.026): none split at θ = 0.075,
// about 2 segments per curve at θ = 0.015.
constexpr HumanParams kWavy{.length_min = 22.0f, .length_max = 32.0f,
                            .amplitude_min = 0.2f, .amplitude_max = 0.4f,
                            .period_min = 8.0f, .period_max = 12.0f, .helix = false};
// Curly: curls of radius 0.1–0.43 and pitch 3–8 (median d_max 0.053, a
// decade wide): ~3.6 segments per curve at θ = 0.015, as the paper's 100,000
// curves → ~350,000 segments (Section 4.1), ~1.3 at θ = 0.075.
constexpr HumanParams kCurly{.length_min = 18.0f, .length_max = 28.0f,
                             .amplitude_min = 0.1f, .amplitude_max = 0.43f,
                             .period_min = 3.0f, .period_max = 8.0f, .helix = true};

/// Fur body and strands.
struct FurParams {
  Vec3f body_axes{20.0f, 10.0f, 10.0f};
  Vec3f head_center{22.0f, 7.0f, 0.0f}, head_axes{7.0f, 6.5f, 6.0f};
  float length_min = 3.0f, length_max = 5.0f;  ///< 4 curves of 0.75–1.25
  float max_tilt = 75.0f * kPi / 180.0f;       ///< from the normal, uniform in solid angle
  float bend_min = 0.6f, bend_max = 1.5f;      ///< radians per unit length towards the lay direction
  float kink = 0.3f;                           ///< random turn per step (× a unit-ball vector)
};
// Fur: median d_max ~0.1, so ~1.8 segments per curve at θ = 0.075 and ~1.1 at 0.15.
constexpr FurParams kFur{};

constexpr float kHumanRootRadiusMin = 0.025f, kHumanRootRadiusMax = 0.035f, kHumanTip = 0.4f;
constexpr float kFurRootRadiusMin = 0.04f, kFurRootRadiusMax = 0.06f, kFurTip = 0.3f;

// ---------------------------------------------------------------------------

Vec3f uniform_sphere(Rng& rng) {
  const float z = rng.uniform(-1.0f, 1.0f);
  const float phi = 2.0f * kPi * rng.uniform();
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

/// One human strand. The path lies on the scalp along the great circle away
/// from the pole a = −g until its tangent is the fall direction g, then falls
/// straight along g (moving along g from a point with p·g ≥ 0 never enters the
/// sphere). Wave or curl is added in the frame (tangent, scalp normal).
void human_strand(const HumanParams& hp, Rng& rng, unsigned n, std::vector<Vec4f>& out) {
  const Vec3f g = normalize(Vec3f{0.0f, -1.0f, -0.3f});  // down and a little back
  const Vec3f a = -g;
  // Root on the scalp: upper head, down to just below the equator at the back
  // and sides, no face.
  Vec3f u;
  do {
    u = uniform_sphere(rng);
  } while (u.y < -0.15f || (u.z > 0.35f && u.y < 0.45f));

  const float R = hp.head_radius;
  const float length = rng.uniform(hp.length_min, hp.length_max);
  const float lift = rng.uniform(hp.lift_min, hp.lift_max);
  const float flare = rng.uniform(hp.flare_min, hp.flare_max);
  const float amplitude = rng.uniform(hp.amplitude_min, hp.amplitude_max);
  const float period = rng.uniform(hp.period_min, hp.period_max);
  const float phase = 2.0f * kPi * rng.uniform();
  const float root_radius = rng.uniform(kHumanRootRadiusMin, kHumanRootRadiusMax);

  // Great circle from u away from a: u(β) = cos β u + sin β t0, β ≤ β_end.
  const float ua = std::clamp(dot(u, a), -1.0f, 1.0f);
  Vec3f t0 = u * ua - a;
  t0 = dot(t0, t0) > 1e-12f ? normalize(t0) : Frame::from_z(u).vx;  // at the pole any way down will do
  const float beta_end = std::max(0.0f, 0.5f * kPi - std::acos(ua));  // 0 below a's equator
  const float s_end = R * beta_end;
  const Vec3f u_end = u * std::cos(beta_end) + t0 * std::sin(beta_end);

  for (unsigned i = 0; i < n; ++i) {
    const float s = length * float(i) / float(n - 1);
    // Distance from the head centre: settles at R + lift, the curl's axis one
    // curl radius higher so curls do not dip into the scalp, then flares.
    const float w = smoothstep(s / hp.ramp);
    const float rho = R + lift * (1.0f - std::exp(-s / 2.0f)) + (hp.helix ? amplitude * w : 0.0f) +
                      flare * std::max(0.0f, s - s_end);
    Vec3f p, tangent, normal;
    if (s < s_end) {
      const float beta = s / R;
      normal = u * std::cos(beta) + t0 * std::sin(beta);
      tangent = t0 * std::cos(beta) - u * std::sin(beta);
      p = normal * rho;
    } else {
      normal = u_end;
      tangent = g;
      p = u_end * rho + g * (s - s_end);
    }
    const Vec3f side = cross(tangent, normal);
    const float angle = 2.0f * kPi * s / period + phase;
    Vec3f d;
    if (hp.helix)
      d = (side * std::cos(angle) + normal * std::sin(angle)) * (amplitude * w);
    else
      d = side * (amplitude * w * std::sin(angle));  // sideways only: never into the head
    const float radius = root_radius * (1.0f + (kHumanTip - 1.0f) * float(i) / float(n - 1));
    out.push_back(Vec4f(p + d, radius));
  }
}

/// Point on an ellipsoid, uniform in area (a sphere direction stretched to the
/// axes, accepted with probability ∝ the stretch's area factor), and its normal.
void sample_ellipsoid(Rng& rng, Vec3f center, Vec3f axes, Vec3f& p, Vec3f& normal) {
  const float max_factor =
      std::max({axes.y * axes.z, axes.x * axes.z, axes.x * axes.y});
  for (;;) {
    const Vec3f s = uniform_sphere(rng);
    const Vec3f f{axes.y * axes.z * s.x, axes.x * axes.z * s.y, axes.x * axes.y * s.z};
    if (rng.uniform() * max_factor <= length(f)) {
      p = center + s * axes;
      normal = normalize(f);  // ∇(x²/a² + …) ∝ (s.x / a, …) ∝ (bc s.x, …)
      return;
    }
  }
}

bool inside_ellipsoid(Vec3f p, Vec3f center, Vec3f axes) {
  const Vec3f q = p - center;
  const Vec3f r{q.x / axes.x, q.y / axes.y, q.z / axes.z};
  return dot(r, r) < 1.0f;
}

/// Ellipsoid area, Knud Thomsen's approximation (error below 1.1%).
float ellipsoid_area(Vec3f e) {
  const float p = 1.6075f;
  const float ab = std::pow(e.x * e.y, p), ac = std::pow(e.x * e.z, p), bc = std::pow(e.y * e.z, p);
  return 4.0f * kPi * std::pow((ab + ac + bc) / 3.0f, 1.0f / p);
}

/// Roots go to body or head in proportion to their areas (the overlap, where
/// roots are rejected, is small and ignored).
float fur_body_share(const FurParams& fp) {
  const float body = ellipsoid_area(fp.body_axes);
  return body / (body + ellipsoid_area(fp.head_axes));
}

/// One fur strand: a tilted start, a steady bend towards the lay direction
/// (down and towards the tail) and random kinks, kept out of the skin.
/// `body_share` is the body's fraction of the total skin area (fur_body_share).
void fur_strand(const FurParams& fp, float body_share, Rng& rng, unsigned n, std::vector<Vec4f>& out) {
  Vec3f root, normal;
  for (;;) {
    const bool body = rng.uniform() < body_share;
    if (body) {
      sample_ellipsoid(rng, Vec3f(0.0f), fp.body_axes, root, normal);
      if (!inside_ellipsoid(root, fp.head_center, fp.head_axes)) break;
    } else {
      sample_ellipsoid(rng, fp.head_center, fp.head_axes, root, normal);
      if (!inside_ellipsoid(root, Vec3f(0.0f), fp.body_axes)) break;
    }
  }

  const float length = rng.uniform(fp.length_min, fp.length_max);
  const float step = length / float(n - 1);
  const float bend = rng.uniform(fp.bend_min, fp.bend_max);
  const float root_radius = rng.uniform(kFurRootRadiusMin, kFurRootRadiusMax);

  // Start direction: tilted from the normal, uniform in solid angle up to max_tilt.
  const Frame f = Frame::from_z(normal);
  const float cos_tilt = 1.0f - rng.uniform() * (1.0f - std::cos(fp.max_tilt));
  const float sin_tilt = std::sqrt(std::max(0.0f, 1.0f - cos_tilt * cos_tilt));
  const float phi = 2.0f * kPi * rng.uniform();
  Vec3f d = f.to_world({sin_tilt * std::cos(phi), sin_tilt * std::sin(phi), cos_tilt});
  // Lay direction: down and towards the tail, varied per strand.
  const Vec3f lay = normalize(Vec3f{-0.6f, -1.0f, 0.0f} + uniform_sphere(rng) * 0.8f);

  Vec3f p = root;
  for (unsigned i = 0; i < n; ++i) {
    const float radius = root_radius * (1.0f + (kFurTip - 1.0f) * float(i) / float(n - 1));
    out.push_back(Vec4f(p, radius));
    // Turn towards the lay direction by bend·step, plus a random kink.
    Vec3f towards = lay - d * dot(lay, d);
    if (dot(towards, towards) > 1e-12f) d = d + normalize(towards) * (bend * step);
    d = normalize(d + uniform_sphere(rng) * fp.kink);
    // Keep leaving the skin: at least a slight outward component.
    const float out_n = dot(d, normal);
    if (out_n < 0.1f) d = normalize(d + normal * (0.1f - out_n));
    p = p + d * step;
  }
}

}  // namespace

HairStyle parse_style(const std::string& name) {
  for (HairStyle s : {HairStyle::wavy, HairStyle::curly, HairStyle::fur})
    if (name == style_name(s)) return s;
  throw Error("unknown hair style \"" + name + "\" (known: wavy, curly, fur)");
}

const char* style_name(HairStyle style) {
  switch (style) {
    case HairStyle::wavy: return "wavy";
    case HairStyle::curly: return "curly";
    case HairStyle::fur: return "fur";
  }
  return "?";
}

unsigned default_strands(HairStyle style) {
  switch (style) {
    case HairStyle::wavy: return 34000;
    case HairStyle::curly: return 45000;
    case HairStyle::fur: return 250000;
  }
  return 0;
}

unsigned points_per_strand(HairStyle style) { return style == HairStyle::fur ? 5 : 23; }

HairModel generate_hair(HairStyle style, unsigned strands, uint64_t seed) {
  if (strands == 0) strands = default_strands(style);
  const unsigned n = points_per_strand(style);
  if (uint64_t(strands) * n > 0xffffffffull)
    throw Error("generate: " + std::to_string(strands) + " " + style_name(style) +
                " strands exceed the model's 2^32 − 1 points");
  HairModel m;
  m.points.reserve(size_t(strands) * n);
  m.strand_begin.reserve(size_t(strands) + 1);
  const float body_share = fur_body_share(kFur);
  std::vector<Vec4f> strand;
  strand.reserve(n);
  for (unsigned k = 0; k < strands; ++k) {
    // One stream per strand: strand k does not depend on the count.
    Rng rng(seed, k);
    strand.clear();
    switch (style) {
      case HairStyle::wavy: human_strand(kWavy, rng, n, strand); break;
      case HairStyle::curly: human_strand(kCurly, rng, n, strand); break;
      case HairStyle::fur: fur_strand(kFur, body_share, rng, n, strand); break;
    }
    m.add_strand(strand.data(), strand.size());
  }
  return m;
}

}  // namespace hb
