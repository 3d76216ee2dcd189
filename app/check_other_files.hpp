// SPDX-License-Identifier: MIT
// `granutherm check` on DoE plans and measured files (check_other_files.cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gt::app {

/// Validates `file` if it is a DoE plan or measured data and names the verb that reads it (exit code);
/// nothing for a case file (or a file that is neither: the case reader then says what is wrong).
std::optional<int> check_other_file(const std::string& file, const std::vector<std::string>& sets);

}  // namespace gt::app
