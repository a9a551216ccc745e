#include "scene/scene_json.hpp"

namespace drumdem {

nlohmann::ordered_json scene_to_json(const Scene& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["gravity"] = s.gravity;
  if (s.drum) j["drum"] = {{"radius", s.drum->radius}, {"rpm", s.drum->rpm}, {"spin_up", s.drum->spin_up}};
  auto& c = j["contact"];
  c["stiffness"] = s.contact.stiffness;
  if (s.contact.delta_max) {
    c["delta_max"] = *s.contact.delta_max;
    c["characteristic_speed"] = *s.contact.characteristic_speed;
  }
  c["restitution"] = s.contact.restitution;
  c["friction"] = s.contact.friction;
  c["friction_model"] = friction_model_key(s.contact.friction_model);
  if (s.contact.friction_model == FrictionModel::cundall_strack) {
    c["tangential_stiffness"] = s.contact.tangential_stiffness();
    c["tangential_damping_ratio"] = s.contact.tangential_damping_ratio;
  }
  c["clip_attractive"] = s.contact.clip_attractive;
  c["overlap_fault_fraction"] = s.contact.overlap_fault_fraction;
  if (s.rolling.enabled()) j["rolling"] = {{"friction", s.rolling.friction}, {"damping", s.rolling.damping}};
  if (s.cohesion.enabled()) j["cohesion"] = {{"bond", s.cohesion.bond}, {"range", s.cohesion.range}};
  auto& i = j["integrator"];
  i["scheme"] = s.integrator.scheme;
  i["dt"] = s.integrator.dt;
  if (s.integrator.dt_factor) i["dt_factor"] = *s.integrator.dt_factor;
  j["run"] = {{"duration", s.run.duration}, {"fps", s.run.fps}, {"transient", s.run.transient}, {"seed", s.run.seed}};
  if (s.run.checkpoint_every) j["run"]["checkpoint_every"] = *s.run.checkpoint_every;
  if (s.run.threads) j["run"]["threads"] = *s.run.threads;
  if (s.run.sort_every != RunSpec::default_sort_every) j["run"]["sort_every"] = s.run.sort_every;
  if (s.run.frame_format != FrameFormat::csv) j["run"]["frame_format"] = frame_format_key(s.run.frame_format);
  if (s.fill)
    j["fill"] = {{"count", s.fill->count},  {"radius", s.fill->radius},   {"spread", s.fill->spread},
                 {"mass", s.fill->mass},    {"density", s.fill->density}, {"inertia_factor", s.fill->inertia_factor},
                 {"settle", s.fill->settle}};
  else
    j["explicit_grains"] = s.grains.size();
  return j;
}

}  // namespace drumdem
