// The knobs of a two-disk point, declared once (issue 39): each key of TwoDiskParameters that a
// sweep, a preset, a job's identity or `settler scene two-disk` names is one line of one of
// these tables, with its range, its description and its tags (params::Param):
//
//   point     istar, re, theta0, d2
//   fidelity  preset, deq, u_ref, collision, precision, interpolation, mrt_magic_q, trt_magic,
//             bulk_rate, refill
//   run       steps, checkpoint_every, trajectory_every
//   release   re_control, tank_bottom, friction, perturbation, until_settled
//
// A sweep reads "fidelity" and "run" as its sections of those names and the release keys at
// its top level (orchestrator/sweep.cpp); the CLI's flags are generated from point, fidelity
// and run (cli/verb_scene.cpp); a job's identity is the written form of all four minus a
// frozen baseline (identity_of). A new sweepable knob is its member, its line here and, where
// it changes what older jobs ran, its baseline tag (docs/ARCHITECTURE.md, "Add a knob").
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/param_table.hpp"
#include "scene/presets.hpp"
#include "scene/two_disk.hpp"

namespace settler::scene {

// The longest run a point may ask for, in steps (a scene document allows 2^40).
inline constexpr std::int64_t kMaxSteps = 1'000'000'000'000;

const params::Section<TwoDiskParameters>& two_disk_point_table();
const params::Section<TwoDiskParameters>& two_disk_fidelity_table();
const params::Section<TwoDiskParameters>& two_disk_run_table();
const params::Section<TwoDiskParameters>& two_disk_release_table();

// A job's identity: the canonical JSON of every identity key of the four tables (numbers to
// ten significant digits, object keys sorted), leaving out a key whose value is its frozen
// baseline. Stored as a job's params; its hash is the job's key.
nlohmann::json identity_of(const TwoDiskParameters& p);
// The parameters an identity names: keys absent take their baselines (what a job stored before
// the key existed ran with). Throws params' FieldError for a key out of place.
TwoDiskParameters from_identity(const nlohmann::json& identity);
// Ten significant digits, the rule of identities: 0.1 + 0.2 and 0.3 are the same point, and so
// are -0 and 0.
double normalised(double v);
// The identity keys tagged as fidelity: an identity without them names the point itself.
std::vector<std::string> two_disk_fidelity_keys();

// The low-viscosity rules once a point's re and deq are known: above its rule's cell Reynolds
// number a point that did not name them gets collision rr and interpolation linear, below it
// what it has; the rules are then spent (0). Called where a point's parameters are complete: a
// sweep's jobs, `settler scene two-disk`.
void resolve_low_viscosity(TwoDiskParameters& p);

// A preset on a two-disk point: its d_eq and u_ref, and its lattice keys (presets.hpp's
// overlay). Keys given beside a preset are read after it and win.
void apply_preset(const FidelityPreset& preset, TwoDiskParameters& p);

}  // namespace settler::scene
