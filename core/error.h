// The one exception type the core throws for bad input: its message names the
// file or argument, what is wrong and where. The command line prints it and
// exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace hb {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace hb
