// What every fuzz target (fuzz/*_fuzz.cpp, one reader or decoder each) shares: the input as a
// file for the readers that take a path, inputs in parts, and the one rule each target checks.
// The rule: a reader returns, or throws its documented error (std::runtime_error and what derives
// from it: MapError, WorldError, TaskError, SettingsError, MessageError, toml::parse_error). An
// exception of another kind (std::length_error, std::bad_alloc, std::out_of_range, ...), a crash, a
// hang, an allocation over libFuzzer's limit or a sanitizer report is a finding: it escapes
// LLVMFuzzerTestOneInput and libFuzzer saves the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mbot::fuzz {

/// Writes bytes to `name` in this process's scratch directory (under TMPDIR); returns its path.
std::string as_file(std::span<const uint8_t> bytes, const std::string& name);
inline std::string as_file(std::string_view text, const std::string& name) {
  return as_file({reinterpret_cast<const uint8_t*>(text.data()), text.size()}, name);
}

/// The input up to its first NUL byte, and the rest after it (empty when there is no NUL).
std::pair<std::string_view, std::span<const uint8_t>> split_at_nul(std::span<const uint8_t> in);

/// Runs f; an exception derived from std::runtime_error is a clean refusal, anything else
/// propagates (a finding).
template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const std::runtime_error&) {
  }
}

}  // namespace mbot::fuzz

/// Every target defines it (libFuzzer's entry point; replay_main.cpp calls it outside libFuzzer).
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
