#pragma once
// A run's checkpoint: everything needed to continue it bit for bit. The state of the time loop
// is the grains (positions, velocities, spins and their constant properties), the acceleration
// the integrator carries from one step to the next, the step counter and the number of frames
// written; the scene is kept as the TOML text and overrides it was read from, so a resume
// rebuilds exactly the same Scene, and the contacts' springs (static friction, rolling
// resistance) are kept as the contact history. Nothing else carries over a step: the neighbour
// list is rebuilt in canonical pair order (forces do not depend on when it was built), and the
// seeded RNG is used only for the fill, before t = 0.
//
// File format (DIR/checkpoint.bin), version 4: the line "drumdem-checkpoint 4", one line of JSON
// (the header below, with "grains", "bytes", "byte_order": "little-endian", "arrays", the names
// of the per-grain arrays in file order, and "contact_fields", "contact_pairs", "wall_contacts"),
// then the 13 arrays of IEEE 754 doubles, little-endian whatever machine wrote them (x y vx vy
// omega radius mass inertia inverse_mass inverse_inertia ax ay alpha), then the contact history:
// the pairs' first grains and second grains (unsigned 64-bit, canonical order), their state
// (contact_fields numbers per pair), each grain's wall state (contact_fields per grain, or none),
// then each grain's id (unsigned 64-bit: the grains are in the order the run kept them in memory,
// core/grain_order.hpp), then an FNV-1a 64-bit checksum of everything before it, little-endian.
// Version 3 (no ids) is read with the grains in id order; version 2 (no contact
// history) is read as a checkpoint without contact state; version 1 (no byte_order, no arrays,
// the writer's byte order) is read on a little-endian machine and refused by name on any other;
// an unknown version is refused by name. Written atomically: a crash at any instant leaves the
// previous checkpoint valid.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/grains.hpp"
#include "physics/contact_history.hpp"
#include "physics/overlap_record.hpp"

namespace drumdem {

struct Checkpoint {
  std::string scene_toml;              // the scene file's text
  std::vector<std::string> overrides;  // "section.key=value", applied to it
  std::string scene_origin;            // the scene file's name, for messages
  std::string scheme;
  std::uint64_t step = 0;  // steps completed
  double time = 0;         // s, step * dt
  int frames_written = 0;
  std::uint64_t force_evaluations = 0;
  double wall_seconds = 0;  // spent on the run so far, all sessions together
  double energy_bound = 0;  // J/kg, the runaway-energy fault bound set at t = 0
  Grains grains;
  Accelerations carried;          // the integrator's acceleration from the last step
  ContactHistory history;         // the contacts' springs (empty without static friction)
  OverlapRecord largest_overlap;  // so far (header field "largest_overlap", version 3)
  // Written when a run was stopped while its fill was settling (before t = 0): a resume
  // settles again from the start (the settling is deterministic), so nothing is shortened.
  // The grains are then the unsettled fill; step, frames and evaluations are 0.
  bool settling_pending = false;
  // The format the file was read in (written: always the current one). A run checkpointed in
  // format 3 or earlier never re-sorted its grains, and is resumed without re-sorting.
  int format_version = 4;
};

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::filesystem::path checkpoint_path(const std::filesystem::path& run_directory);
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);
std::string checkpoint_bytes(const Checkpoint& checkpoint);  // what write_checkpoint writes
// Throws CheckpointError naming the file and what is wrong (missing, foreign, of an unknown version,
// truncated, damaged).
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace drumdem
