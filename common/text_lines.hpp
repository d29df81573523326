// Line-oriented text files (scenario, relations and trajectory files): open or fail with the
// file's name, then one callback per non-empty line; what is left of a file to read; and a whole
// small file, its size bounded before it is read.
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

/// The whole file; std::runtime_error "PATH: cannot read WHAT" when it cannot be read, and
/// "PATH: N bytes is more than WHAT can be (at most M MB)" beyond max_bytes, before reading.
std::string read_small_file(const std::string& path, uint64_t max_bytes, const std::string& what);

}  // namespace mbot
