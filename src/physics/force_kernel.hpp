#pragma once
// The one force kernel. Every integrator, every verification case and every production run
// calls compute(grains, evaluation, accelerations): it finds the interacting pairs with the cell grid,
// builds each contact's geometry once, evaluates the scene's contact law on it, adds the drum
// wall through the same law, and gravity. Pairs come from a neighbour list built with the
// linked-cell grid (physics/neighbour_list.hpp). Types of the law are fixed at compile time, so an
// effect a scene does not use costs nothing here.
//
// Contact history (the springs of static friction and rolling resistance) lives here, beside
// the pairs: one law State per listed pair, indexed by the pair's slot in the neighbour list and
// carried to the same pair when the list is rebuilt, and one per grain for the wall. Only a
// committed evaluation (physics/evaluation.hpp) keeps what the law did to it; a contact found
// open by a committed evaluation has its state zeroed, so a pair that leaves the list has none
// to lose, and the result does not depend on the skin or on when the list was rebuilt.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <boost/iterator/counting_iterator.hpp>

#include "core/grain_order.hpp"
#include "core/grains.hpp"
#include "physics/block_shares.hpp"
#include "physics/cell_grid.hpp"
#include "physics/contact_fault.hpp"
#include "physics/contact_history.hpp"
#include "physics/contact_law.hpp"
#include "physics/effects/drum_wall.hpp"
#include "physics/effects/gravity.hpp"
#include "physics/evaluation.hpp"
#include "physics/neighbour_list.hpp"
#include "physics/overlap_record.hpp"
#include "physics/parallel.hpp"

namespace drumdem {

// What one pass over a block met in one evaluation: its first fault and its largest overlap.
struct ContactEvents {
  std::optional<ContactFault> fault;
  OverlapRecord largest;
  // Takes what `other`, a pass over other pairs of the same block, met, keeping what the canonical
  // walk (grain, then partner, ascending) would have met first: so two passes met in another
  // order give the walk's fault and largest overlap.
  void merge_canonically(const ContactEvents& other) {
    const auto earlier = [](int grain, int partner, int than_grain, int than_partner) {
      return grain != than_grain ? grain < than_grain : partner < than_partner;
    };
    if (other.fault && (!fault || earlier(other.fault->grain, other.fault->partner, fault->grain, fault->partner)))
      fault = other.fault;
    if (other.largest.fraction > largest.fraction ||
        (other.largest.fraction == largest.fraction && other.largest.fraction > 0 &&
         earlier(other.largest.grain, other.largest.partner, largest.grain, largest.partner)))
      largest = other.largest;
  }
  void fault_at(int i, int j, double gap, double r) {
    if (!fault) fault = ContactFault{i, j, gap, r};
  }
  // An overlap past the watch threshold: the largest is kept, one past the fault fraction is a fault.
  void overlap(int i, int j, double gap, double r, double time, double fault_fraction) {
    const double fraction = -gap / r;
    if (fraction > largest.fraction) largest = {fraction, i, j, time};
    if (fraction > fault_fraction) fault_at(i, j, gap, r);
  }
};

// One pair's force on its first grain (the second gets the opposite) and the parts its torques
// are made of.
struct PairForce {
  double x = 0, y = 0;
  double cross = 0;   // n x F_t: both grains get -R (n x F_t)
  double couple = 0;  // rolling resistance: +couple on the first grain, -couple on the second
};

struct KernelSettings {
  std::optional<DrumWall> wall;
  Gravity gravity{0.0};
  double max_radius = 0;                // m, sets the cell side
  double overlap_fault_fraction = 0.2;  // an overlap above this fraction of a radius is a fault
  // The neighbour list's skin, as a fraction of max_radius. No result depends on it (a listed pair
  // out of reach adds nothing; a test runs 5 % and 50 % to the same bits), only the cost: a wider
  // skin lists more pairs and rebuilds less often. Timed on the settled 4000-grain pile (README,
  // Throughput): 0.5 against 0.2 lists 2.6 pairs a grain instead of 2.2 and rebuilds every 48
  // steps instead of 19: 3-7 % faster on one thread and 7-12 % on two without cohesion, as fast
  // with it (0.8 is no faster without cohesion and 5-9 % slower than 0.5 with it, where the reach
  // widens the listed ring).
  double skin_fraction = 0.5;
};

template <class GrainLaw, class WallLaw>
class ForceKernel {
 public:
  using grain_law_type = GrainLaw;
  using wall_law_type = WallLaw;

  ForceKernel(GrainLaw grain_law, WallLaw wall_law, KernelSettings settings)
      : grain_law_(grain_law), wall_law_(wall_law), settings_(settings) {}

  static constexpr bool has_history = GrainLaw::has_state || WallLaw::has_state;

  // What a block pass spends on its grains, in units of a listed pair out of contact: each grain
  // (its sums, the wall test, its updates) costs grain_cost, each listed pair 1, and each pair in
  // contact contact_cost (the force). Only where the blocks end depends on these, never a result.
  // Chosen by timing the settled 4000-grain pile on 2 threads with the weights (0, 1) (the blocks
  // of equal listed pairs before), (1, 2), (1, 3), (2, 3) and (1, 4), alternated (README,
  // Throughput): (2, 3) was within 1.3 % of the fastest for slip-only and the fastest for the
  // two static-friction laws.
  static constexpr std::size_t grain_cost = 2, contact_cost = 3;

  // accelerations <- forces(grains, t) / mass, torques / inertia; on a committed evaluation the
  // contacts' state advances (see the top of this file). Precondition: no grain's mass changes
  // between two builds of the neighbour list, since each listed pair's m* is kept from its build
  // (nothing in drumdem changes a mass; a re-sort, which moves them, rebuilds the list).
  //
  // A scheme's per-grain updates around the force can ride in the kernel's own passes over the
  // grains instead of parallel loops of their own (each loop starts the threads and meets a
  // barrier, which on 2 threads cost more than the updates themselves): before(i) runs on every
  // grain before any force is computed (it may read the accelerations of the evaluation before),
  // and after(i) on grain i once its acceleration is final, on the thread that computed it. Each
  // may change grain i only. after(i) is safe because, once the crossing pairs are in their slots,
  // a block's pass reads no grain outside the block, and its grains' sums are complete only after
  // its walk; on one thread the whole walk comes before the first after(i). An after(i) that
  // returns bool folds a check into the update (the run's per-step fault check): compute returns
  // how many grains it flagged, an integer summed block by block, so the same on any threads.
  //
  // [[gnu::flatten]] inlines every call inside compute into it, whatever GCC's inliner would
  // decide. compute is large (the pair force, the walks, the passes, the wall, the updates), and
  // past its growth limits the inliner had called small pieces out of line, differently for each
  // law and with each change to compute's size: a build with a few timing stamps added, and the
  // first build of the thread team, ran one thread at half speed for that alone (perf: the
  // slip-only friction called out of line, 32 % of the samples; README, Throughput).
  template <class BeforeGrain = NoGrainUpdate, class AfterGrain = NoGrainUpdate>
  [[gnu::flatten]] std::size_t compute(const Grains& g, const Evaluation& evaluation, Accelerations& acc,
                                       BeforeGrain&& before = {}, AfterGrain&& after = {}) {
    const std::size_t n = g.size();
    acc.size_to(n);
    ++evaluations_;
    fault_.reset();
    double* fx = acc.ax.data();
    double* fy = acc.ay.data();
    double* torque = acc.alpha.data();
    const double* x = g.x.data();
    const double* y = g.y.data();
    const double* vx = g.vx.data();
    const double* vy = g.vy.data();
    const double* omega = g.omega.data();
    const double* radius = g.radius.data();
    const double* mass = g.mass.data();
    const double reach = grain_law_.reach();
    const double watch_fraction = 0.5 * settings_.overlap_fault_fraction;
    const double now = evaluation.time;
    [[maybe_unused]] const double* inverse_inertia_of = g.inverse_inertia.data();
    [[maybe_unused]] const HistoryAdvance advance{evaluation.history_before(), evaluation.history_after(),
                                                  evaluation.onset_window(!committed_before_),
                                                  evaluation.velocity_lag_seconds()};
    [[maybe_unused]] const bool keep = evaluation.committed;
    committed_before_ = committed_before_ || evaluation.committed;

    const bool rebuilt = neighbours_.update(
        g, reach, settings_.max_radius, settings_.skin_fraction * settings_.max_radius, [&] { return bounds(g); },
        before);
    if constexpr (GrainLaw::has_state) {
      if (rebuilt) neighbours_.carry_over(pair_state_);
      if (restored_) place_restored_history();
    }
    if constexpr (WallLaw::has_state)
      if (settings_.wall) wall_state_.resize(n);  // a scene without a drum keeps no wall state
    const int team = team_size(n);
    pair_events_.assign(static_cast<std::size_t>(team), {});
    walk_events_.assign(static_cast<std::size_t>(team), {});
    wall_events_.assign(static_cast<std::size_t>(team), {});
    if (team > 1) {
      const std::size_t pairs = neighbours_.pairs();
      pair_force_x_.resize(pairs);
      pair_force_y_.resize(pairs);
      pair_touching_.resize(pairs);
      if constexpr (GrainLaw::has_tangential_force) pair_cross_.resize(pairs);
      if constexpr (GrainLaw::has_couple) pair_couple_.resize(pairs);
    }
    double* pair_force_x = pair_force_x_.data();
    double* pair_force_y = pair_force_y_.data();
    double* pair_cross = pair_cross_.data();
    double* pair_couple = pair_couple_.data();
    unsigned char* touching = pair_touching_.data();
    // Each listed pair's sqrt(m*), for a law with a dashpot: it depends on the two masses alone,
    // so it is computed once per list build instead of once per contact and step (the same
    // expression, and IEEE division and sqrt are correctly rounded: the same bits). Each block
    // fills its own rows' slots before it reads any of them.
    const bool masses_stale =
        GrainLaw::needs_effective_mass && (rebuilt || pair_root_mass_.size() != neighbours_.pairs());
    if (masses_stale) pair_root_mass_.resize(neighbours_.pairs());
    double* pair_root_mass = pair_root_mass_.data();
    const auto keep_pair_masses = [&](Block block) {
      if (!masses_stale) return;
      for (std::size_t row = block.begin; row < block.end; ++row) {
        const int i = static_cast<int>(row);
        neighbours_.for_each_partner(i, [&](int j, std::size_t slot) {
          pair_root_mass[slot] = std::sqrt(mass[i] * mass[j] / (mass[i] + mass[j]));
        });
      }
    };

    // The force of the listed pair (i, j) into p; false when the two do not interact.
    const auto pair_force = [&](int i, int j, std::size_t slot, ContactEvents& events, PairForce& p) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      const double d2 = dx * dx + dy * dy;
      const double radii = radius[i] + radius[j];
      const double interaction = radii + reach;
      if (d2 >= interaction * interaction) {
        if constexpr (GrainLaw::has_state)
          if (keep) pair_state_[slot] = {};
        return false;
      }
      if (d2 == 0.0) [[unlikely]] {
        events.fault_at(i, j, -radii, std::min(radius[i], radius[j]));
        return false;
      }
      const double d = std::sqrt(d2);
      const double inverse_d = 1.0 / d;
      const double nx = dx * inverse_d, ny = dy * inverse_d;
      const double gap = d - radii;
      if (gap < -watch_fraction * std::min(radius[i], radius[j])) [[unlikely]]
        events.overlap(i, j, gap, std::min(radius[i], radius[j]), now, settings_.overlap_fault_fraction);
      const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
      const double vn = dvx * nx + dvy * ny;
      // The spin part of the contact point's relative velocity, (R_i w_i + R_j w_j) t.
      const double spin_speed = radius[i] * omega[i] + radius[j] * omega[j];
      // Slip of the contact point (MODEL.md §2) minus its normal part (which is vn).
      const double ux = dvx + spin_speed * ny - vn * nx;
      const double uy = dvy - spin_speed * nx - vn * ny;
      ContactGeometry c{gap, nx, ny, vn, ux, uy};
      if constexpr (GrainLaw::needs_effective_mass) c.root_effective_mass = pair_root_mass[slot];
      if constexpr (GrainLaw::needs_rolling_kinematics) {
        c.rolling_rate = omega[i] - omega[j];
        c.rolling_radius = radius[i] * radius[j] / radii;
        c.rolling_inertia = 1.0 / (inverse_inertia_of[i] + inverse_inertia_of[j]);
      }
      if constexpr (GrainLaw::needs_frame_rate) c.frame_rate = (dvy * nx - dvx * ny) * inverse_d;
      const ContactForce f = evaluate_keeping(grain_law_, c, pair_state_, slot, advance, keep);
      p.x = f.normal * nx + f.tangential_x;
      p.y = f.normal * ny + f.tangential_y;
      // Both grains get -R (n x F_t): the contact point is at -n R_i from i and +n R_j from j.
      if constexpr (GrainLaw::has_tangential_force) p.cross = nx * f.tangential_y - ny * f.tangential_x;
      if constexpr (GrainLaw::has_couple) p.couple = f.couple;
      return true;
    };

    // The result must not depend on the number of threads. On one thread, the canonical walk of
    // the list (i ascending, then j) adds each pair's force to i and its opposite to j. On
    // several, the grains are cut into contiguous blocks, one walk each, and only the pairs that
    // cross a block boundary are computed apart, first, into their slots. Then each block starts
    // every grain's sums from the crossing pairs where it is the second grain (the walk meets
    // those first: their first grain lies in an earlier block) and walks its own rows, computing
    // its pairs as the walk does and reading its crossing pairs' forces from their slots in their
    // place. So every grain's sums take the walk's terms in the walk's order: the same bits, and
    // in grain order the crossing pairs are few (neighbours have nearby indices).
    const auto add_pair = [&](int i, int j, const PairForce& p) {
      fx[i] += p.x;
      fy[i] += p.y;
      fx[j] -= p.x;
      fy[j] -= p.y;
      if constexpr (GrainLaw::has_tangential_force) {
        torque[i] -= radius[i] * p.cross;
        torque[j] -= radius[j] * p.cross;
      }
      if constexpr (GrainLaw::has_couple) {
        torque[i] += p.couple;
        torque[j] -= p.couple;
      }
    };
    // The block's rows; crossing: whether the partners in later blocks come from their slots.
    const auto walk = [&](Block block, ContactEvents& events, bool crossing) {
      PairForce p;
      for (std::size_t row = block.begin; row < block.end; ++row) {
        const int i = static_cast<int>(row);
        neighbours_.for_each_partner(i, [&](int j, std::size_t slot) {
          if (!crossing || static_cast<std::size_t>(j) < block.end) {
            if (pair_force(i, j, slot, events, p)) add_pair(i, j, p);
            return;
          }
          if (!touching[slot]) return;
          fx[i] += pair_force_x[slot];
          fy[i] += pair_force_y[slot];
          if constexpr (GrainLaw::has_tangential_force) torque[i] -= radius[i] * pair_cross[slot];
          if constexpr (GrainLaw::has_couple) torque[i] += pair_couple[slot];
        });
      }
    };
    // The pairs from the block's rows to later blocks, into their slots.
    const auto crossing_pairs = [&](Block block, std::size_t k, ContactEvents& events) {
      PairForce p;
      for (const int i : crossing_rows_[k]) {
        neighbours_.for_each_partner(i, [&](int j, std::size_t slot) {
          if (static_cast<std::size_t>(j) < block.end) return;
          const bool touches = pair_force(i, j, slot, events, p);
          touching[slot] = touches ? 1 : 0;
          if (!touches) return;
          pair_force_x[slot] = p.x;
          pair_force_y[slot] = p.y;
          if constexpr (GrainLaw::has_tangential_force) pair_cross[slot] = p.cross;
          if constexpr (GrainLaw::has_couple) pair_couple[slot] = p.couple;
        });
      }
    };
    const auto zero_sums = [&](Block block) {
      std::fill(fx + block.begin, fx + block.end, 0.0);
      std::fill(fy + block.begin, fy + block.end, 0.0);
      std::fill(torque + block.begin, torque + block.end, 0.0);
    };
    // Each grain's crossing pairs as the second grain: the slots before the block's own.
    const auto from_earlier_blocks = [&](Block block, std::size_t k) {
      const std::size_t own_slots = neighbours_.first_slot(static_cast<int>(block.begin));
      for (const int i : crossed_grains_[k]) {
        neighbours_.for_each_slot_as_second(i, [&](std::size_t slot) {
          if (slot >= own_slots || !touching[slot]) return;
          fx[i] -= pair_force_x[slot];
          fy[i] -= pair_force_y[slot];
          if constexpr (GrainLaw::has_tangential_force) torque[i] -= radius[i] * pair_cross[slot];
          if constexpr (GrainLaw::has_couple) torque[i] -= pair_couple[slot];
        });
      }
    };
    // The wall last, then forces to accelerations.
    const std::optional<DrumWall> wall = settings_.wall ? std::optional(settings_.wall->at(now)) : std::nullopt;
    const auto finish = [&](Block block, ContactEvents& wall_events) {
      const double g_acc = settings_.gravity.acceleration;
      const double* inverse_mass = g.inverse_mass.data();
      const double* inverse_inertia = g.inverse_inertia.data();
      for (std::size_t i = block.begin; i < block.end; ++i) {
        double sum_x = fx[i], sum_y = fy[i], sum_torque = torque[i];
        if (wall) add_wall(*wall, g, i, advance, keep, now, watch_fraction, wall_events, sum_x, sum_y, sum_torque);
        fx[i] = sum_x * inverse_mass[i];
        fy[i] = sum_y * inverse_mass[i] - g_acc;
        torque[i] = sum_torque * inverse_inertia[i];
      }
    };
    if (team > 1) {
      split_into_blocks(static_cast<std::size_t>(team), n);
      const std::size_t blocks = pair_blocks_.size();
      flagged_in_block_.assign(blocks, 0);
      block_seconds_.assign(blocks, 0.0);
      in_block_passes(
          team, pair_blocks_,
          [&](Block block, std::size_t k) {
            keep_pair_masses(block);
            crossing_pairs(block, k, pair_events_[k]);
          },
          [&](Block block, std::size_t k) {
            const auto started = std::chrono::steady_clock::now();
            zero_sums(block);
            from_earlier_blocks(block, k);
            walk(block, walk_events_[k], true);
            finish(block, wall_events_[k]);
            flagged_in_block_[k] = update_block(block, after);
            block_seconds_[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
          });
      for (std::size_t k = 0; k < blocks; ++k) pair_events_[k].merge_canonically(walk_events_[k]);
      shares_.follow_times(block_seconds_);
    } else {
      keep_pair_masses(Block{0, n});
      zero_sums(Block{0, n});
      walk(Block{0, n}, pair_events_[0], false);
      finish(Block{0, n}, wall_events_[0]);
      flagged_in_block_.assign(1, update_block(Block{0, n}, after));
    }
    // The first fault and the largest overlap, as the canonical walk would have met them: the
    // pairs block by block (each block's two passes merged above), then the wall. Both are
    // reported with the grains' ids (the grains' places in memory are not their names).
    const auto id_of = [&](int place) { return place < 0 ? place : g.id[static_cast<std::size_t>(place)]; };
    for (const auto* events : {&pair_events_, &wall_events_})
      for (const ContactEvents& e : *events) {
        if (e.largest.fraction > largest_overlap_.fraction) {
          largest_overlap_ = e.largest;
          largest_overlap_.grain = id_of(e.largest.grain);
          largest_overlap_.partner = id_of(e.largest.partner);
        }
        if (!fault_ && e.fault) {
          fault_ = e.fault;
          fault_->grain = id_of(e.fault->grain);
          fault_->partner = id_of(e.fault->partner);
        }
      }
    std::size_t flagged = 0;
    for (const std::size_t count : flagged_in_block_) flagged += count;
    return flagged;
  }

  // The order that puts the grains cell by cell (core/grain_order.hpp): neighbours next to each
  // other in memory. The order sets the order forces are summed in, so its cells keep the side
  // they had while the list's skin was 0.2 R_max: a run re-sorted into it keeps its bits whatever
  // the skin (any side near 2 R_max puts neighbours together as well).
  static constexpr double order_cell_skin_fraction = 0.2;
  GrainOrder cell_order(const Grains& g) const {
    // (The expression the side had then, term for term, so it rounds the same.)
    const double side =
        2.0 * settings_.max_radius + grain_law_.reach() + order_cell_skin_fraction * settings_.max_radius;
    return drumdem::cell_order(g, side, bounds(g));
  }

  // The grains have been reordered (order[k]: the place before of the grain now at k): each
  // contact's state follows its two grains, and the neighbour list is rebuilt at the next
  // evaluation. A pair whose second grain now comes first takes its state as seen from that side.
  void grains_reordered(const GrainOrder& order) {
    if constexpr (WallLaw::has_state) {
      std::vector<typename WallLaw::State> scratch;
      if (wall_state_.size() == order.size()) drumdem::reorder(wall_state_, order, scratch);
    }
    if constexpr (GrainLaw::has_state) {
      const ContactHistory before = history();
      std::vector<int> place(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) place[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
      struct Held {
        std::int64_t first, second;
        typename GrainLaw::State state;
      };
      std::vector<Held> held;
      held.reserve(before.pairs());
      const double* v = before.pair_values.data();
      for (std::size_t k = 0; k < before.pairs(); ++k) {
        Held h{place[static_cast<std::size_t>(before.first[k])], place[static_cast<std::size_t>(before.second[k])], {}};
        GrainLaw::for_each_state_field(h.state, [&](const char*, double& value) { value = *v++; });
        if (h.first > h.second) {
          std::swap(h.first, h.second);
          h.state = GrainLaw::as_seen_from_partner(h.state);
        }
        held.push_back(h);
      }
      std::sort(held.begin(), held.end(), [](const Held& a, const Held& b) {
        return a.first != b.first ? a.first < b.first : a.second < b.second;
      });
      ContactHistory after;
      after.fields = before.fields;
      for (Held& h : held) {
        after.first.push_back(h.first);
        after.second.push_back(h.second);
        GrainLaw::for_each_state_field(h.state,
                                       [&](const char*, double& value) { after.pair_values.push_back(value); });
      }
      restored_ = std::move(after);
      pair_state_.clear();
    }
    neighbours_.forget();
  }

  std::uint64_t evaluations() const { return evaluations_; }
  std::uint64_t neighbour_builds() const { return neighbours_.builds(); }
  const std::optional<ContactFault>& fault() const { return fault_; }
  const OverlapRecord& largest_overlap() const { return largest_overlap_; }
  // A resumed run goes on from the largest overlap its checkpoint recorded.
  void carry_largest_overlap(const OverlapRecord& r) { largest_overlap_ = r; }
  const GrainLaw& grain_law() const { return grain_law_; }
  const WallLaw& wall_law() const { return wall_law_; }
  const KernelSettings& settings() const { return settings_; }
  const NeighbourList& neighbours() const { return neighbours_; }
  // The blocks of grains of the last evaluation on more than one thread, one per thread.
  const std::vector<Block>& blocks() const { return pair_blocks_; }
  // The threads' shares of those blocks (a test may set them: no result depends on them).
  BlockShares& block_shares() { return shares_; }

  // The contacts' state as it stands after the last committed evaluation: the pairs with a
  // non-zero state, in canonical order, and every grain's wall state (for a checkpoint).
  ContactHistory history() const {
    ContactHistory h;
    if constexpr (has_history) {
      typename GrainLaw::State names_of{};
      GrainLaw::for_each_state_field(names_of, [&](const char* name, double&) { h.fields.emplace_back(name); });
      if constexpr (GrainLaw::has_state) {
        if (restored_) {  // not yet placed on the list (a resume, or a sort, since the last evaluation)
          h.first = restored_->first;
          h.second = restored_->second;
          h.pair_values = restored_->pair_values;
        } else {
          neighbours_.for_each_pair([&](int i, int j, std::size_t slot) {
            if (slot >= pair_state_.size()) return;
            typename GrainLaw::State s = pair_state_[slot];
            bool any = false;
            GrainLaw::for_each_state_field(s, [&](const char*, double& v) { any = any || v != 0.0; });
            if (!any) return;
            h.first.push_back(i);
            h.second.push_back(j);
            GrainLaw::for_each_state_field(s, [&](const char*, double& v) { h.pair_values.push_back(v); });
          });
        }
      }
      if constexpr (WallLaw::has_state) {
        for (typename WallLaw::State s : wall_state_)
          WallLaw::for_each_state_field(s, [&](const char*, double& v) { h.wall_values.push_back(v); });
      }
    }
    return h;
  }

  // Hands the kernel a checkpoint's contact state; it is placed on the pairs at the next
  // evaluation, once the neighbour list is built. Throws std::invalid_argument when the fields
  // are not this law's.
  // steps_done: the checkpoint's step (the first committed evaluation of a run is told so).
  void restore_history(const ContactHistory& h, std::size_t grains, std::uint64_t steps_done) {
    committed_before_ = steps_done > 0;
    std::vector<std::string> fields;
    if constexpr (has_history) {
      typename GrainLaw::State names_of{};
      GrainLaw::for_each_state_field(names_of, [&](const char* name, double&) { fields.emplace_back(name); });
    }
    if (h.empty() && h.fields.empty()) return;  // a checkpoint without contact state
    if (h.fields != fields)
      throw std::invalid_argument("the checkpoint's contact state (" + join(h.fields) +
                                  ") is not what this scene's contact law carries (" + join(fields) + ")");
    if (h.second.size() != h.first.size() || h.pair_values.size() != h.first.size() * fields.size())
      throw std::invalid_argument("the checkpoint's contact state has inconsistent sizes");
    if constexpr (WallLaw::has_state) {
      if (!h.wall_values.empty()) {
        if (h.wall_values.size() != grains * fields.size())
          throw std::invalid_argument("the checkpoint's wall contact state does not match its grain count");
        wall_state_.assign(grains, {});
        const double* v = h.wall_values.data();
        for (auto& s : wall_state_) WallLaw::for_each_state_field(s, [&](const char*, double& value) { value = *v++; });
      }
    }
    if constexpr (GrainLaw::has_state) {
      restored_ = h;
      pair_state_.clear();
    }
  }

 private:
  // The law on one contact; a law with state works on a copy of the contact's and keeps it only
  // when the evaluation is committed.
  template <class Law, class States>
  static ContactForce evaluate_keeping(const Law& law, const ContactGeometry& c, [[maybe_unused]] States& states,
                                       [[maybe_unused]] std::size_t slot,
                                       [[maybe_unused]] const HistoryAdvance& advance, [[maybe_unused]] bool keep) {
    if constexpr (Law::has_state) {
      typename Law::State state = states[slot];
      const ContactForce f = law.evaluate(c, state, advance);
      if (keep) states[slot] = state;
      return f;
    } else {
      return law.evaluate(c);
    }
  }

  static std::string join(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "none" : out;
  }

  // Puts the restored pairs' state on the slots of the freshly built list (both are in
  // canonical order, so one merge walk does it).
  void place_restored_history() {
    if constexpr (GrainLaw::has_state) {
      pair_state_.assign(neighbours_.pairs(), {});
      std::size_t k = 0;
      const std::size_t width = restored_->fields.size();
      neighbours_.for_each_pair([&](int i, int j, std::size_t slot) {
        while (k < restored_->first.size() &&
               (restored_->first[k] < i || (restored_->first[k] == i && restored_->second[k] < j)))
          ++k;  // a restored pair the list does not hold is not in contact: nothing to place
        if (k < restored_->first.size() && restored_->first[k] == i && restored_->second[k] == j) {
          const double* v = restored_->pair_values.data() + k * width;
          GrainLaw::for_each_state_field(pair_state_[slot], [&](const char*, double& value) { value = *v++; });
        }
      });
      restored_.reset();
    }
  }

  Box bounds(const Grains& g) const {
    if (settings_.wall) {
      const double r = settings_.wall->radius;
      return {-r, -r, r, r};
    }
    // No drum: the grid follows the grains. NaN compares false and is ignored here.
    Box b{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
          std::numeric_limits<double>::lowest()};
    for (std::size_t i = 0; i < g.size(); ++i) {
      b.x_min = std::min(b.x_min, g.x[i]);
      b.x_max = std::max(b.x_max, g.x[i]);
      b.y_min = std::min(b.y_min, g.y[i]);
      b.y_max = std::max(b.y_max, g.y[i]);
    }
    if (!(b.x_min <= b.x_max)) b = {0, 0, 0, 0};
    return b;
  }

  // The wall on grain i, added to its sums (the wall's state is the grain's own).
  [[gnu::always_inline]] void add_wall(const DrumWall& wall, const Grains& g, std::size_t i,
                                       [[maybe_unused]] const HistoryAdvance& advance, [[maybe_unused]] bool keep,
                                       double now, double watch_fraction, ContactEvents& events, double& sum_x,
                                       double& sum_y, double& sum_torque) {
    const double x = g.x[i], y = g.y[i], r = g.radius[i];
    if (!wall.touches(x * x + y * y, r + wall_law_.reach())) {  // reach: 0 for every production wall law
      if constexpr (WallLaw::has_state)
        if (keep) wall_state_[i] = {};
      return;
    }
    ContactGeometry c = wall.geometry(x, y, g.vx[i], g.vy[i], g.omega[i], r, g.mass[i]);
    if (c.gap < -watch_fraction * r) [[unlikely]]
      events.overlap(static_cast<int>(i), -1, c.gap, r, now, settings_.overlap_fault_fraction);
    if constexpr (WallLaw::needs_rolling_kinematics) {
      c.rolling_rate = g.omega[i] - wall.angular_velocity;
      c.rolling_radius = r;
      c.rolling_inertia = 1.0 / g.inverse_inertia[i];
    }
    if constexpr (WallLaw::needs_frame_rate) c.frame_rate = wall.frame_rate(x, y, g.vx[i], g.vy[i]);
    const ContactForce f = evaluate_keeping(wall_law_, c, wall_state_, i, advance, keep);
    sum_x += f.normal * c.nx + f.tangential_x;
    sum_y += f.normal * c.ny + f.tangential_y;
    if constexpr (WallLaw::has_tangential_force) sum_torque -= r * (c.nx * f.tangential_y - c.ny * f.tangential_x);
    if constexpr (WallLaw::has_couple) sum_torque += f.couple;
  }

  // The cost of the rows 0 .. i-1, by the contacts of the list's build.
  std::size_t cost_before(std::size_t i) const {
    return grain_cost * i + neighbours_.first_slot(static_cast<int>(i)) +
           (contact_cost - 1) * neighbours_.contacts_before(i);
  }
  // The first grain whose rows' cost before it reaches `cost`, for a cost up to cost_before(n):
  // the predicate is false at n, so the search never returns the end of 0 .. n. (Boost's
  // counting iterator, not std::views::iota: clang 14, the sanitizer build's compiler, cannot
  // compile libstdc++ 12's <ranges>.)
  std::size_t first_grain_from_cost(std::size_t cost, std::size_t n) const {
    using Grain = boost::counting_iterator<std::size_t>;
    return *std::partition_point(Grain(0), Grain(n + 1), [&](std::size_t i) { return cost_before(i) < cost; });
  }

  // The grains cut into `count` blocks, each of its thread's share of the cost (above; the shares
  // follow each thread's measured time, physics/block_shares.hpp): a pile and the grains still
  // falling onto it have very different numbers of pairs, and the pairs at the bottom of a pile
  // are in contact where those of its flowing layer are often only listed. Per block also the rows with
  // a pair reaching a later block and the grains that are the second grain of a pair from an
  // earlier one. All of it follows from the list alone, so it is redone only when the list is
  // rebuilt: each evaluation then visits the few crossing rows and grains instead of testing every
  // grain.
  void split_into_blocks(std::size_t count, std::size_t n) {
    if (blocks_of_build_ == neighbours_.builds() && pair_blocks_.size() == count) return;
    blocks_of_build_ = neighbours_.builds();
    pair_blocks_.resize(count);
    crossing_rows_.resize(count);
    crossed_grains_.resize(count);
    if (shares_.shares().size() != count) shares_.reset(count);
    const std::vector<double>& shares = shares_.cut();
    const double cost = static_cast<double>(cost_before(n));
    const auto cost_at = [&](double share) { return static_cast<std::size_t>(cost * std::min(share, 1.0)); };
    double before = 0.0;  // the shares of the blocks before block t
    for (std::size_t t = 0; t < count; ++t) {
      const double up_to = before + shares[t];
      const Block block{t == 0 ? 0 : first_grain_from_cost(cost_at(before), n),
                        t + 1 == count ? n : first_grain_from_cost(cost_at(up_to), n)};
      before = up_to;
      pair_blocks_[t] = block;
      crossing_rows_[t].clear();
      crossed_grains_[t].clear();
      const std::size_t own_slots = neighbours_.first_slot(static_cast<int>(block.begin));
      for (std::size_t i = block.begin; i < block.end; ++i) {
        if (neighbours_.last_partner(static_cast<int>(i)) >= static_cast<int>(block.end))
          crossing_rows_[t].push_back(static_cast<int>(i));
        if (neighbours_.first_slot_as_second(static_cast<int>(i)) < own_slots)
          crossed_grains_[t].push_back(static_cast<int>(i));
      }
    }
  }

  GrainLaw grain_law_;
  WallLaw wall_law_;
  KernelSettings settings_;
  NeighbourList neighbours_;
  std::vector<typename GrainLaw::State> pair_state_;  // per slot of neighbours_ (a law with state)
  std::vector<typename WallLaw::State> wall_state_;   // per grain
  std::optional<ContactHistory> restored_;            // placed at the next evaluation
  // Each listed pair's force in the last evaluation (per slot; touching = 0: no contact).
  std::vector<double> pair_force_x_, pair_force_y_, pair_cross_, pair_couple_;
  std::vector<unsigned char> pair_touching_;
  std::vector<double> pair_root_mass_;  // per slot: sqrt(m*) (a law with a dashpot)
  // Per block, in block order: the cross pairs (threads), the walk's pairs, the wall.
  std::vector<ContactEvents> pair_events_, walk_events_, wall_events_;
  std::vector<std::size_t> flagged_in_block_;                     // grains after(i) flagged, block by block
  std::vector<double> block_seconds_;                             // the time of each block's second pass
  BlockShares shares_;                                            // the threads' shares of the cost
  std::vector<Block> pair_blocks_;                                // the blocks of grains, each walked by one thread
  std::vector<std::vector<int>> crossing_rows_, crossed_grains_;  // per block (split_into_blocks)
  std::uint64_t blocks_of_build_ = std::numeric_limits<std::uint64_t>::max();  // the list build they follow
  bool committed_before_ = false;                                              // a committed evaluation has been made
  std::uint64_t evaluations_ = 0;
  std::optional<ContactFault> fault_;
  OverlapRecord largest_overlap_;
};

}  // namespace drumdem
