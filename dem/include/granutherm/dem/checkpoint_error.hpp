// SPDX-License-Identifier: MIT
// The error of the DEM checkpoints (System::save_checkpoint / restore_checkpoint, NormalSampler): the common
// gt::CheckpointError (common/checkpoint_error.hpp).
#pragma once

#include "granutherm/common/checkpoint_error.hpp"

namespace gt::dem {

using CheckpointError = gt::CheckpointError;

}  // namespace gt::dem
