// AMD TressFX 2.x text assets (.tfx, before the binary format): a header of
// "key value…" lines opened by the version, then each strand as a "strand"
// line followed by one line per vertex:
//
//   version 2.0
//   scale 1.0                        header keys exporters wrote; scale,
//   rotation 0 0 0                   rotation and translation must be the
//   translation 0 0 0                identity (this reader applies none)
//   numStrands 2                     checked against the strands read, if present
//   …                                other keys are ignored
//   strand 0 numVerts 3 texcoord 0.5 0.25
//   1.0, 2.0, 3.0                    x y z, separated by commas and/or spaces
//   …
//
// Strands are numbered from 0 in file order; blank lines are allowed anywhere.
// No widths: the radius comes from the caller.
#pragma once

#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Reads a TressFX 2 text file; every point gets `radius` (positive and
/// finite). Throws hb::Error naming the file and the line for every malformed
/// input: a missing or other version, a bad strand line, a vertex count past
/// the end of the file, a vertex that is not three finite numbers, a
/// numStrands that disagrees, a transform that is not the identity.
HairModel read_tfx_text(const std::string& path, float radius);

/// True when `text` (a file's first bytes) opens with a "version 2" line, as
/// a TressFX 2 text file does; leading blank space is skipped.
bool looks_like_tfx_text(const std::string& text);

}  // namespace hb
