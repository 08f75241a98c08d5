// SPDX-License-Identifier: MIT
// Uses the installed headers (the generated version.hpp among them), the library and the installed
// data: encodes and decodes a quadlet read, loads the shipped geometry, solves one forward
// kinematics. Prints what it found; exits 1 if anything is wrong.
#include <cstdint>
#include <cstdio>
#include <string>

#include "petmoco/data_files.hpp"
#include "petmoco/kin/forward_kinematics.hpp"
#include "petmoco/kin/string_platform.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/version.hpp"

int main() {
  try {
    if (std::string(petmoco::versionString()) != petmoco::kVersionString) {
      std::fprintf(stderr, "consumer: header version %s, library %s\n", petmoco::kVersionString,
                   petmoco::versionString());
      return 1;
    }
    std::uint8_t datagram[petmoco::proto::kQuadReadSize];
    petmoco::proto::RequestHeader header;
    header.node = 3;
    header.tl = 5;
    header.address = 4;
    const auto encoded = petmoco::proto::encodeQuadRead(datagram, sizeof datagram, header);
    petmoco::proto::Request request;
    if (!encoded ||
        petmoco::proto::decodeRequest(datagram, encoded.size, request) !=
            petmoco::proto::CodecError::kOk ||
        request.header.node != 3 || request.header.tl != 5 || request.header.address != 4) {
      std::fprintf(stderr, "consumer: quadlet read did not round-trip\n");
      return 1;
    }
    const std::string geometry = petmoco::requireDataFile("geometry/proposed_6_6.cfg");
    const petmoco::kin::StringPlatform platform = petmoco::kin::StringPlatform::load(geometry);
    const petmoco::kin::Pose pose =
        petmoco::kin::Pose::fromXyzRpyDeg(2.0, -1.0, 3.0, 1.0, 0.5, -2.0);
    const petmoco::kin::FkResult result = petmoco::kin::solveForwardKinematics(
        platform, platform.lengths(pose), petmoco::kin::Pose::identity());
    const double error_mm = (result.T_ring_helmet.translation_mm - pose.translation_mm).norm();
    if (result.status != petmoco::kin::FkStatus::kConverged || error_mm > 1e-6) {
      std::fprintf(stderr, "consumer: forward kinematics did not recover the pose (%.3g mm)\n",
                   error_mm);
      return 1;
    }
    std::printf("petmoco %s: codec, %s, forward kinematics ok\n", petmoco::versionString(),
                geometry.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
