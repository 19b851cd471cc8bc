// Ray sets, made once per model and shared by every variant: coherent primary
// rays of a pinhole camera in 8×8 tiles, and incoherent secondary rays leaving
// each primary hit in a uniformly random direction. Files of rays and hits.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/math/vec.h"
#include "core/ray/ray.h"

namespace hb {

struct Camera {
  Vec3f eye;
  Vec3f look_at;
  Vec3f up{0, 1, 0};
  float fov_deg = 40.0f;  ///< vertical field of view
};

/// The axis a model stands along: TressFX assets and the generated models are
/// y-up, Cem Yuksel's .hair models z-up.
enum class UpAxis { y, z };

/// "y" or "z"; anything else is an hb::Error listing these.
UpAxis parse_up_axis(const std::string& name);

/// The unit vector along the axis: (0, 1, 0) or (0, 0, 1).
Vec3f up_vector(UpAxis up_axis);

/// The unit vector of a side of the model, "+x", "-x", "+y", "-y", "+z" or
/// "-z"; anything else is an hb::Error listing these.
Vec3f parse_side(const std::string& name);

/// The side a model faces when none is given: +z for y up (the generated
/// models), +y for z up (Cem Yuksel's). TressFX's Direct3D assets face −z.
Vec3f default_front(UpAxis up_axis);

/// A camera on the `front` side of the bounds (default_front when absent),
/// looking at their centre, up along the up axis, far enough that the
/// bounding sphere fills the field of view. Throws hb::Error for a front
/// along the up axis.
Camera frame_bounds(const Box3f& bounds, float fov_deg = 40.0f, UpAxis up_axis = UpAxis::y,
                    std::optional<Vec3f> front = std::nullopt);

/// A model's camera as a config or the command line gives it: framed from
/// its front, then any field given replaces the framed one.
struct CameraSpec {
  UpAxis up_axis = UpAxis::y;
  std::optional<Vec3f> front;  ///< a unit axis vector (parse_side); default: default_front
  std::optional<Vec3f> eye, look_at, up;
  float fov_deg = 40.0f;
};

/// The camera of `spec` for a model of these bounds. Throws hb::Error for a
/// field of view outside (0°, 180°), a front along the up axis, an eye at the
/// target, or an up vector that is zero or along the view direction.
Camera camera_for(const Box3f& bounds, const CameraSpec& spec);

/// Where pixel (px, py) of a W×H image is, in the order rays are stored: 8×8
/// tiles row by row, pixels row by row inside a tile (partial tiles at the
/// right and bottom edges). Ray i of a coherent set is pixel tile_order(W,H)[i].
std::vector<uint32_t> tile_order(unsigned width, unsigned height);

/// W×H primary rays, in tile order; ray i belongs to pixel tile_order()[i].
std::vector<Ray> coherent_rays(const Camera& cam, unsigned width, unsigned height);

/// One secondary ray per primary hit: origin at the hit point, direction
/// uniform on the sphere (seeded per ray index, so any thread count gives the
/// same set), tnear as given, tfar = +inf. Misses produce no ray.
std::vector<Ray> incoherent_rays(std::span<const Ray> primary, std::span<const Hit> hits, uint64_t seed,
                                 float tnear);

/// Little-endian float32 × 8 per ray: ox oy oz dx dy dz tnear tfar.
void write_rays(const std::string& path, std::span<const Ray> rays);
std::vector<Ray> read_rays(const std::string& path);

/// Per ray: float32 t (+inf on a miss), then uint32 curve index (0xFFFFFFFF on a miss).
void write_hits(const std::string& path, std::span<const Hit> hits);
std::vector<Hit> read_hits(const std::string& path);

}  // namespace hb
