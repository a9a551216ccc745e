#pragma once
// Internal to verification/ (included by the catalogue's own files only): what the groups share.
// They measure the same grain against the same walls so that their numbers can be compared with
// one another, hence one definition of each constant and scene builder. run_verification
// (catalogue.cpp) calls the groups in a fixed order: the order of the ladders and checks in a
// Verification, on which the golden file and the reports depend.
#include <string>

#include "scene/scene.hpp"
#include "verification/catalogue.hpp"

namespace drumdem::catalogue {

// The grain of the one- to three-grain checks: radius (m), mass (kg), contact stiffness (N/m).
inline constexpr double grain_radius = 5e-4;
inline constexpr double grain_mass = 4e-6;
inline constexpr double stiffness = 200.0;

// A flat wall, for the closed forms with friction and cohesion: a drum of radius 1000 m (m),
// whose curvature over a contact is below 1e-6.
inline constexpr double flat = 1000.0;

inline bool is_predicted(const std::string& scheme) { return scheme.find("-predicted") != std::string::npos; }
inline bool is_leapfrog(const std::string& scheme) { return scheme.find("leapfrog") != std::string::npos; }

// An empty ladder; phase is the collision's onset phase, -1 where it does not apply.
Ladder make_ladder(const std::string& problem, const std::string& metric, const std::string& scheme, double eps,
                   double phase);

// Errors at or below this are round-off: they end a ladder's fit window.
inline constexpr double round_off_floor = 1e-12;

// Fits the ladder's order (its skip_coarse coarsest levels left out), states the expected
// order, judges it, and appends it to v.ladders.
void add_ladder(Verification& v, Ladder ladder, int skip_coarse);

// Why a fitted ladder fails, empty when it passes: a NaN, infinite, negative or missing error
// fails; a valid fit passes at the expected order minus order_margin; no valid fit (round-off
// over the window) passes only where ladder.exact states why.
std::string judge_ladder(const Ladder& ladder, int skip_coarse);

// One grain against the drum wall, the grains left to the caller: scheme, drum radius (m),
// gravity (m/s^2), restitution, friction coefficient, dt (s).
Scene wall_scene(const std::string& scheme, double drum_radius, double gravity, double eps, double mu, double dt);

// Grains in free space (no drum, no gravity), the grains left to the caller: restitution eps,
// dt = 1e-6 s.
Scene pair_scene(double eps);

// The groups, in the order run_verification calls them; each appends to v.
void collision_ladders(Verification& v, const VerificationOptions& o);            // collision_ladders.cpp
void overlay_traces(Verification& v);                                             // collision_ladders.cpp
void stability_checks(Verification& v, const VerificationOptions& o);             // stability_checks.cpp
void energy_checks(Verification& v, const VerificationOptions& o);                // energy_checks.cpp
void friction_checks(Verification& v, const VerificationOptions& o);              // closed_form_checks.cpp
void static_friction_checks(Verification& v, const VerificationOptions& o);       // static_friction_checks.cpp
void cohesion_checks(Verification& v);                                            // closed_form_checks.cpp
void reference_checks(Verification& v);                                           // reference_checks.cpp
void frictional_reference_checks(Verification& v, const VerificationOptions& o);  // frictional_reference_checks.cpp
void hard_case_checks(Verification& v, const VerificationOptions& o);             // hard_case_checks.cpp

}  // namespace drumdem::catalogue
