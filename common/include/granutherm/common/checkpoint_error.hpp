// SPDX-License-Identifier: MIT
// The error of the checkpoints (System::save_checkpoint / restore_checkpoint, NormalSampler, the thermal
// network of a feed run with heat).
#pragma once

#include <stdexcept>
#include <string>

namespace gt {

/// A checkpoint could not be written or read: truncated or corrupted data, a checkpoint of another format
/// version or byte order, or of a different case (materials, walls, screw, configuration). what() says which
/// and, for a different case, the field with both values.
class CheckpointError : public std::runtime_error {
 public:
  explicit CheckpointError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace gt
