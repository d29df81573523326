// Line-oriented text files (scenario, relations and trajectory files): open or fail with the
// file's name, then one callback per non-empty line; and what is left of a file to read.
#pragma once

#include <cstdint>
#include <functional>
#include <istream>
#include <string>

namespace mbot {

/// Calls f(line) for every non-empty line of path; std::runtime_error "PATH: cannot open WHAT"
/// when the file cannot be read.
void for_each_line(const std::string& path, const std::string& what,
                   const std::function<void(const std::string&)>& f);

/// The bytes from the stream's position to its end (0 when it cannot seek): a header's sizes are
/// checked against it before anything is allocated from them.
uint64_t bytes_left(std::istream& in);

}  // namespace mbot
