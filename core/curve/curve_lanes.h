// A curve's four control points taken into a frame at once (SSE, one lane
// per control point): what the ray-space transform of the leaf test and the
// builder's bounds in a candidate frame share. Each lane performs
// Frame::to_local(p − origin) in hb::dot's order, so the results are the
// scalar transform's bits. blend_lanes then takes a segment's points from them.
#pragma once

#if defined(__SSE2__)
#include <xmmintrin.h>

#include "core/curve/bezier.h"

namespace hb {

struct CurveLanes {
  __m128 x, y, z;  ///< the four points in the frame
  __m128 w;        ///< their radii
};

[[gnu::always_inline]] inline CurveLanes to_frame_lanes(const Curve& c, Vec3f origin, const Frame& f) {
  __m128 px = _mm_loadu_ps(&c.cp[0].x), py = _mm_loadu_ps(&c.cp[1].x);
  __m128 pz = _mm_loadu_ps(&c.cp[2].x), pw = _mm_loadu_ps(&c.cp[3].x);
  _MM_TRANSPOSE4_PS(px, py, pz, pw);  // now x, y, z and w of the four points
  const __m128 qx = _mm_sub_ps(px, _mm_set1_ps(origin.x));
  const __m128 qy = _mm_sub_ps(py, _mm_set1_ps(origin.y));
  const __m128 qz = _mm_sub_ps(pz, _mm_set1_ps(origin.z));
  auto dot = [&](Vec3f v) {  // v.x·q.x + v.y·q.y + v.z·q.z, left to right as hb::dot
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(v.x), qx), _mm_mul_ps(_mm_set1_ps(v.y), qy)),
                      _mm_mul_ps(_mm_set1_ps(v.z), qz));
  };
  return {dot(f.vx), dot(f.vy), dot(f.vz), pw};
}

/// One coordinate of a segment's four control points (a lane each) from the
/// curve's by its weights (segment.h): Q_i = ((m0i P0 + m1i P1) + m2i P2) + m3i P3.
[[gnu::always_inline]] inline __m128 blend_lanes(__m128 p, const float (&m)[4][4]) {
  __m128 q = _mm_mul_ps(_mm_load_ps(m[0]), _mm_shuffle_ps(p, p, 0x00));
  q = _mm_add_ps(q, _mm_mul_ps(_mm_load_ps(m[1]), _mm_shuffle_ps(p, p, 0x55)));
  q = _mm_add_ps(q, _mm_mul_ps(_mm_load_ps(m[2]), _mm_shuffle_ps(p, p, 0xaa)));
  return _mm_add_ps(q, _mm_mul_ps(_mm_load_ps(m[3]), _mm_shuffle_ps(p, p, 0xff)));
}

}  // namespace hb
#endif
