// Line-oriented text files (scenario, relations and trajectory files): open or fail with the
// file's name, then one callback per non-empty line.
#pragma once

#include <functional>
#include <string>

namespace mbot {

/// Calls f(line) for every non-empty line of path; std::runtime_error "PATH: cannot open WHAT"
/// when the file cannot be read.
void for_each_line(const std::string& path, const std::string& what,
                   const std::function<void(const std::string&)>& f);

}  // namespace mbot
