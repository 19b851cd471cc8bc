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

/// A camera on the +z side of the bounds, looking at their centre, far enough
/// that the bounding sphere fills the field of view.
Camera frame_bounds(const Box3f& bounds, float fov_deg = 40.0f);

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
