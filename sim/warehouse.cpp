#include "sim/warehouse.hpp"

#include <algorithm>
#include <cmath>

namespace mbot::sim {
namespace {

struct Local {
  double x, y;
};
Local to_local(const Pose2& frame, double wx, double wy) {
  const double c = std::cos(frame.theta), s = std::sin(frame.theta);
  const double dx = wx - frame.x, dy = wy - frame.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}
Local to_world(const Pose2& frame, double lx, double ly) {
  const double c = std::cos(frame.theta), s = std::sin(frame.theta);
  return {frame.x + c * lx - s * ly, frame.y + s * lx + c * ly};
}
bool inside(const Pallet& p, const Local& l) {
  return std::abs(l.x) < p.size_x / 2 && std::abs(l.y) < p.size_y / 2;
}

}  // namespace

double footprint_overlap(const PalletState& a, const PalletState& b) {
  int in = 0;
  const int n = 10;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double lx = ((i + 0.5) / n - 0.5) * a.spec.size_x,
                   ly = ((j + 0.5) / n - 0.5) * a.spec.size_y;
      const Local w = to_world(a.spec.pose, lx, ly);
      in += inside(b.spec, to_local(b.spec.pose, w.x, w.y)) ? 1 : 0;
    }
  }
  return in / static_cast<double>(n * n);
}

Warehouse::Warehouse(const World& world, const WarehouseOptions& o) : o_(o) {
  forklift::add_servos(bus_, o_.mech, o_.servo);
  mech_ = std::make_unique<forklift::ForkMechanics>(bus_, o_.mech);
  for (const Pallet& p : world.pallets) pallets_.push_back({p, 0.0, PalletPlace::kFloor, -1, {}});
  push_episode_.assign(pallets_.size(), 0.0);
}

double Warehouse::payload_kg() const {
  double m = 0;
  for (size_t i = 0; i < pallets_.size(); ++i) {
    // A carried pallet and everything stacked on it.
    int k = static_cast<int>(i);
    while (k >= 0 && pallets_[static_cast<size_t>(k)].place == PalletPlace::kStacked)
      k = pallets_[static_cast<size_t>(k)].on;
    if (k >= 0 && pallets_[static_cast<size_t>(k)].place == PalletPlace::kCarried)
      m += pallets_[i].spec.mass_kg;
  }
  return m;
}

double Warehouse::fork_height() const { return mech_->tip_height_mm(payload_kg()) / 1000.0; }

void Warehouse::move_pallet(size_t i, double dx, double dy) {
  pallets_[i].spec.pose.x += dx;
  pallets_[i].spec.pose.y += dy;
  push_episode_[i] += std::hypot(dx, dy);
}

double Warehouse::support_under(size_t i, int* below) const {
  double top = 0.0;
  *below = -1;
  for (size_t k = 0; k < pallets_.size(); ++k) {
    if (k == i || pallets_[k].place == PalletPlace::kCarried) continue;
    if (footprint_overlap(pallets_[i], pallets_[k]) < 0.05) continue;
    const double t = pallets_[k].z + pallets_[k].spec.height;
    if (t > top && t <= pallets_[i].z + 1e-3) {
      top = t;
      *below = static_cast<int>(k);
    }
  }
  return top;
}

void Warehouse::step_carried(size_t i, const Pose2& robot) {
  PalletState& p = pallets_[i];
  p.spec.pose = compose(robot, p.in_robot);
  const double fork_top = fork_height() + o_.fork_thickness;
  const double want_z = fork_top - p.spec.slot_height;
  int below = -1;
  const double support = support_under(i, &below);
  if (std::abs(mech_->tilt_deg()) > o_.max_tilt_deg) {
    p.place = PalletPlace::kDropped;
    p.z = 0.0;
    ++drops_;
    return;
  }
  if (want_z > support) {
    p.z = want_z;
    return;
  }
  p.z = support;
  if (below < 0) {
    p.place = PalletPlace::kFloor;
  } else if (footprint_overlap(p, pallets_[static_cast<size_t>(below)]) >= o_.stack_overlap) {
    p.place = PalletPlace::kStacked;
    p.on = below;
    p.in_robot = relative(pallets_[static_cast<size_t>(below)].spec.pose, p.spec.pose);
  } else {
    // Falls off the edge: lands on the floor beside the pallet below, counted as dropped.
    const auto& b = pallets_[static_cast<size_t>(below)].spec.pose;
    const double d = std::hypot(p.spec.pose.x - b.x, p.spec.pose.y - b.y);
    const double push = p.spec.size_x * 0.5;
    if (d > 1e-6) {
      p.spec.pose.x += (p.spec.pose.x - b.x) / d * push;
      p.spec.pose.y += (p.spec.pose.y - b.y) / d * push;
    }
    p.z = 0.0;
    p.place = PalletPlace::kDropped;
    ++drops_;
  }
}

void Warehouse::step_free(size_t i, const Pose2& robot, double body_radius) {
  PalletState& p = pallets_[i];
  const Pallet& s = p.spec;
  const double fx = std::cos(robot.theta), fy = std::sin(robot.theta);
  bool contact = false, body = false;
  // The body: a disk against the footprint.
  if (p.z < o_.body_height) {
    const Local c = to_local(s.pose, robot.x, robot.y);
    const double qx = std::clamp(c.x, -s.size_x / 2, s.size_x / 2),
                 qy = std::clamp(c.y, -s.size_y / 2, s.size_y / 2);
    const double d = std::hypot(c.x - qx, c.y - qy);
    if (d < body_radius) {
      const Local q = to_world(s.pose, qx, qy);
      double nx = fx, ny = fy;
      if (d > 1e-9) nx = (q.x - robot.x) / d, ny = (q.y - robot.y) / d;
      const double pen = body_radius - d;
      move_pallet(i, nx * pen, ny * pen);
      contact = body = true;
    }
  }
  // The forks: inside the slots they may go in; anywhere else they push.
  const double tip = fork_height(), top = tip + o_.fork_thickness;
  const bool level = tip < p.z + s.height && top > p.z;
  int in_slots = 0;
  double insertion[2] = {0, 0};
  bool above_ceiling = false;
  double deepest = 0.0;
  for (int f = 0; f < 2 && level; ++f) {
    const double cy = (f == 0 ? -0.5 : 0.5) * o_.fork_spacing;
    bool any = false, all_in_slot = true;
    const int n = 13;
    for (int k = 0; k < n; ++k) {
      const double lx = o_.fork_base_x + o_.fork_length * k / (n - 1);
      bool centre_in = false;
      for (double dy : {-o_.fork_width / 2, 0.0, o_.fork_width / 2}) {
        const Local w = to_world(robot, lx, cy + dy);
        const Local l = to_local(s.pose, w.x, w.y);
        if (!inside(s, l)) continue;
        any = true;
        if (dy == 0.0) centre_in = true;
        const bool in_y = std::abs(std::abs(l.y) - s.slot_spacing / 2) <= s.slot_width / 2;
        if (!in_y) all_in_slot = false;
        deepest =
            std::max(deepest, std::min(s.size_x / 2 - std::abs(l.x), s.size_y / 2 - std::abs(l.y)));
      }
      if (centre_in) insertion[f] += o_.fork_length / (n - 1);
    }
    if (!any) continue;
    if (all_in_slot && tip >= p.z - 1e-3) {
      ++in_slots;
      // It lifts once the forks, bent under its weight, press above the slot ceiling.
      const double loaded_top =
          mech_->tip_height_mm(payload_kg() + s.mass_kg) / 1000.0 + o_.fork_thickness;
      if (loaded_top > p.z + s.slot_height + 1e-4) above_ceiling = true;
    } else {
      contact = true;
    }
  }
  if (contact && deepest > 0 && level && in_slots < 2) move_pallet(i, fx * deepest, fy * deepest);
  if (in_slots == 2 && above_ceiling && std::min(insertion[0], insertion[1]) >= o_.min_insertion) {
    p.place = PalletPlace::kCarried;
    p.in_robot = relative(robot, s.pose);
    ++lifts_;
  } else if (in_slots > 0 && above_ceiling) {
    // A fork lifting one side or barely in: the pallet is shoved, not lifted.
    move_pallet(i, fx * 0.002, fy * 0.002);
    contact = true;
  }
  if (!contact) {
    push_episode_[i] = 0.0;
  } else if (push_episode_[i] > 0.002 && push_episode_[i] < 1e8) {
    ++pushes_;
    last_pushed_ = static_cast<int>(i);
    last_push_body_ = body;
    push_episode_[i] = 1e9;  // counted once per contact
  }
}

void Warehouse::step(double dt, const Pose2& robot, double body_radius) {
  mech_->step(dt, payload_kg());
  for (size_t i = 0; i < pallets_.size(); ++i) {
    switch (pallets_[i].place) {
      case PalletPlace::kCarried:
        step_carried(i, robot);
        break;
      case PalletPlace::kFloor:
      case PalletPlace::kDropped:
        step_free(i, robot, body_radius);
        break;
      case PalletPlace::kStacked:
        break;
    }
  }
  // Stacked pallets follow the pallet below (a few passes for stacks of stacks).
  for (int pass = 0; pass < 3; ++pass) {
    for (auto& p : pallets_) {
      if (p.place != PalletPlace::kStacked) continue;
      const auto& b = pallets_[static_cast<size_t>(p.on)];
      p.spec.pose = compose(b.spec.pose, p.in_robot);
      p.z = b.z + b.spec.height;
    }
  }
}

}  // namespace mbot::sim
