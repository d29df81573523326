// Kuemmerle et al. 2009 .relations files and trajectory files (./mbot eval relations). Input: the
// relations text, a NUL byte, the trajectory text; both read, then evaluated against each other.
#include "fuzz/fuzz_input.hpp"
#include "slam/carmen.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto [rel, traj] = mbot::fuzz::split_at_nul({data, size});
  const auto rel_path = mbot::fuzz::as_file(rel, "in.relations");
  const auto traj_path = mbot::fuzz::as_file(traj, "trajectory.txt");
  mbot::fuzz::expect_clean([&] {
    const auto r = mbot::slam::read_relations(rel_path);
    const auto t = mbot::slam::read_trajectory(traj_path);
    mbot::slam::evaluate_relations(t.poses, r.relations);
  });
  return 0;
}
