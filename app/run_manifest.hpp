#pragma once
// run.json, the manifest of a run: the scene as read, what it derived from it (contact times,
// Froude and Bond numbers, the restitution the scheme actually achieves at this dt), and, once
// the run ends, how it ended.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/grains.hpp"
#include "integrators/simulation.hpp"
#include "io/run_status.hpp"
#include "scene/derived.hpp"
#include "scene/scene.hpp"

namespace drumdem {

// Everything known before the first step; status "running".
nlohmann::ordered_json base_manifest(const Scene& scene, const Grains& grains, const DerivedValues& derived,
                                     const std::string& scene_file, const std::vector<std::string>& overrides);

// The restitution the scene's integrator and dt actually give on an isolated head-on
// collision of two grains of the scene's reference mass and radius with the scene's contact
// parameters (no friction, no cohesion), over four contact-onset phases within a step.
nlohmann::ordered_json achieved_restitution(const Scene& scene);

// The "resumes" list of an earlier run.json (empty when there is none or it is unreadable).
nlohmann::ordered_json previous_resumes(const std::filesystem::path& run_json);

// How a time loop's report ended: failed (a fault), interrupted, or completed.
RunStatus run_status_of(const SimulationReport& report);

// How the run ended: status, steps, frames, cost, and the fault or the resume command.
void record_outcome(nlohmann::ordered_json& manifest, const Scene& scene, const SimulationReport& report,
                    std::uint64_t last_checkpoint_step, const std::string& resume_command);

}  // namespace drumdem
