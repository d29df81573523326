// Writing a file so that a reader (a process restarted after a crash) sees the old one or the new
// one, never half of one: the bytes go to PATH.tmp, which is then renamed over PATH.
#pragma once

#include <string>
#include <string_view>

namespace mbot {

/// Throws std::runtime_error (naming the file) when it cannot be written or renamed.
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace mbot
