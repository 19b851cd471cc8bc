#include "core/ray/ray_set.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include "core/error.h"
#include "core/math/random.h"

static_assert(std::endian::native == std::endian::little, "file formats are written as native little-endian");

namespace hb {

UpAxis parse_up_axis(const std::string& name) {
  if (name == "y") return UpAxis::y;
  if (name == "z") return UpAxis::z;
  throw Error("unknown up axis '" + name + "'; known: y, z");
}

Vec3f parse_side(const std::string& name) {
  const char* sides[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int i = 0; i < 6; ++i) {
    if (name != sides[i]) continue;
    Vec3f v(0.0f);
    v[i / 2] = i % 2 ? -1.0f : 1.0f;
    return v;
  }
  throw Error("unknown side '" + name + "'; known: +x, -x, +y, -y, +z, -z");
}

Vec3f up_vector(UpAxis up_axis) { return up_axis == UpAxis::y ? Vec3f(0, 1, 0) : Vec3f(0, 0, 1); }

Vec3f default_front(UpAxis up_axis) { return up_axis == UpAxis::y ? Vec3f(0, 0, 1) : Vec3f(0, 1, 0); }

Camera frame_bounds(const Box3f& bounds, float fov_deg, UpAxis up_axis, std::optional<Vec3f> front) {
  Camera cam;
  cam.up = up_vector(up_axis);
  const Vec3f side = front ? *front : default_front(up_axis);
  if (dot(side, cam.up) != 0.0f) throw Error("camera: the front side is along the up axis");
  cam.look_at = bounds.center();
  float radius = 0.5f * length(bounds.extent());
  float dist = radius / std::sin(0.5f * fov_deg * std::numbers::pi_v<float> / 180.0f);
  // For y up and the +z front this is the camera every earlier ray set was
  // made with, bit for bit (0 · dist adds nothing, 1 · dist is dist).
  cam.eye = cam.look_at + side * dist;
  cam.fov_deg = fov_deg;
  return cam;
}

Camera camera_for(const Box3f& bounds, const CameraSpec& spec) {
  if (!(spec.fov_deg > 0.0f && spec.fov_deg < 180.0f))
    throw Error("camera: the field of view must lie strictly between 0 and 180 degrees, got " +
                std::to_string(spec.fov_deg));
  Camera cam = frame_bounds(bounds, spec.fov_deg, spec.up_axis, spec.front);
  if (spec.look_at) cam.look_at = *spec.look_at;
  if (spec.eye) cam.eye = *spec.eye;
  if (spec.up) cam.up = *spec.up;
  const Vec3f view = cam.look_at - cam.eye;
  if (!(length(view) > 0.0f)) throw Error("camera: the eye is at the point it looks at");
  if (!(length(cross(normalize(view), cam.up)) > 1e-6f * length(cam.up)))
    throw Error("camera: the up vector is zero or along the view direction");
  return cam;
}

std::vector<uint32_t> tile_order(unsigned width, unsigned height) {
  std::vector<uint32_t> order;
  order.reserve(size_t(width) * height);
  for (unsigned ty = 0; ty < height; ty += 8)
    for (unsigned tx = 0; tx < width; tx += 8)
      for (unsigned y = ty; y < std::min(ty + 8, height); ++y)
        for (unsigned x = tx; x < std::min(tx + 8, width); ++x) order.push_back(y * width + x);
  return order;
}

std::vector<Ray> coherent_rays(const Camera& cam, unsigned width, unsigned height) {
  Vec3f forward = normalize(cam.look_at - cam.eye);
  Vec3f right = normalize(cross(forward, cam.up));
  Vec3f up = cross(right, forward);
  float tan_half = std::tan(0.5f * cam.fov_deg * std::numbers::pi_v<float> / 180.0f);
  float aspect = float(width) / float(height);
  std::vector<Ray> rays;
  rays.reserve(size_t(width) * height);
  for (uint32_t pixel : tile_order(width, height)) {
    unsigned x = pixel % width, y = pixel / width;
    float sx = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * tan_half * aspect;
    float sy = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * tan_half;
    Ray r;
    r.org = cam.eye;
    r.dir = normalize(forward + right * sx + up * sy);
    rays.push_back(r);
  }
  return rays;
}

std::vector<Ray> incoherent_rays(std::span<const Ray> primary, std::span<const Hit> hits, uint64_t seed,
                                 float tnear) {
  std::vector<Ray> rays;
  for (size_t i = 0; i < primary.size(); ++i) {
    if (!hits[i].valid()) continue;
    Rng rng(seed, i);
    // Uniform direction on the sphere: z uniform in [−1, 1], azimuth uniform.
    float z = rng.uniform(-1.0f, 1.0f);
    float phi = rng.uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
    float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    Ray r;
    r.org = primary[i].org + primary[i].dir * hits[i].t;
    r.dir = {s * std::cos(phi), s * std::sin(phi), z};
    r.tnear = tnear;
    rays.push_back(r);
  }
  return rays;
}

namespace {

template <class Record>
std::vector<Record> read_records(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open " + what + " file");
  auto size = static_cast<uint64_t>(in.tellg());
  if (size % sizeof(Record) != 0)
    throw Error(path + ": " + what + " file of " + std::to_string(size) + " bytes is not a whole number of " +
                std::to_string(sizeof(Record)) + "-byte records (truncated at byte offset " +
                std::to_string(size - size % sizeof(Record)) + "?)");
  std::vector<Record> out(size / sizeof(Record));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size));
  if (!in) throw Error(path + ": read error");
  return out;
}

template <class Record>
void write_records(const std::string& path, std::span<const Record> recs) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot open for writing");
  out.write(reinterpret_cast<const char*>(recs.data()), std::streamsize(recs.size_bytes()));
  if (!out) throw Error(path + ": write error");
}

struct HitRecord {
  float t;
  uint32_t curve;
};
static_assert(sizeof(HitRecord) == 8);

}  // namespace

void write_rays(const std::string& path, std::span<const Ray> rays) { write_records(path, rays); }

std::vector<Ray> read_rays(const std::string& path) { return read_records<Ray>(path, "ray"); }

void write_hits(const std::string& path, std::span<const Hit> hits) {
  std::vector<HitRecord> recs(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) recs[i] = {hits[i].t, hits[i].curve};
  write_records<HitRecord>(path, recs);
}

std::vector<Hit> read_hits(const std::string& path) {
  auto recs = read_records<HitRecord>(path, "hit");
  std::vector<Hit> hits(recs.size());
  for (size_t i = 0; i < recs.size(); ++i) hits[i] = {recs[i].t, recs[i].curve, 0.0f};
  return hits;
}

}  // namespace hb
