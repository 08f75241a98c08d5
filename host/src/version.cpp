// SPDX-License-Identifier: MIT
#include "petmoco/version.hpp"

namespace petmoco {

const char* versionString() noexcept { return kVersionString; }

}  // namespace petmoco
