// Spellings and validation of the people parameters (leash/sim/people.h).
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/core/params.h"
#include "leash/sim/people.h"

namespace leash::sim {
namespace {

void checkCapsule(BodyShape shape, double radius_m, double height_m) {
  if (shape == BodyShape::kCapsule && height_m < 2.0 * radius_m)
    throw ParamError("height_m", "expected a number >= 2 radius_m (" + params::formatNumber(2.0 * radius_m) +
                                     ") for a capsule, got " + params::formatNumber(height_m));
}

}  // namespace

const params::Choices<PersonBehaviour>& personBehaviourChoices() {
  static const params::Choices<PersonBehaviour> choices{
      {PersonBehaviour::kSocialForce, "social_force"},   {PersonBehaviour::kPath, "path"},
      {PersonBehaviour::kStand, "stand"},                {PersonBehaviour::kBlockRobot, "block_robot"},
      {PersonBehaviour::kCrossBetween, "cross_between"}, {PersonBehaviour::kAccompanyLeader, "accompany_leader"}};
  return choices;
}

const params::Choices<BodyShape>& personShapeChoices() {
  static const params::Choices<BodyShape> choices{{BodyShape::kCylinder, "cylinder"},
                                                  {BodyShape::kCapsule, "capsule"}};
  return choices;
}

void PersonParams::validate() const {
  params::checkFields(*this);
  if (behaviour == PersonBehaviour::kPath && waypoints.empty())
    throw ParamError("waypoints", "a path person needs at least one waypoint, got none");
  checkCapsule(shape, radius_m, height_m);
  if (behaviour == PersonBehaviour::kBlockRobot && trigger_s < start_s)
    throw ParamError("trigger_s", "expected a number >= start_s (" + params::formatNumber(start_s) + "), got " +
                                      params::formatNumber(trigger_s));
  if (vanish_at_end && loop) throw ParamError("vanish_at_end", "a looping person never reaches its end; set loop false");
  if (!vary.none() && behaviour != PersonBehaviour::kPath && behaviour != PersonBehaviour::kStand)
    throw ParamError("vary", std::string("per-seed variation is for path and stand people only, got behaviour ") +
                                 params::choiceName(personBehaviourChoices(), behaviour));
}

void SocialForceParams::validate() const {
  params::checkFields(*this);
  if (desired_speed_min_mps > desired_speed_max_mps)
    throw ParamError("desired_speed_min_mps", "expected a number <= desired_speed_max_mps (" +
                                                  params::formatNumber(desired_speed_max_mps) + "), got " +
                                                  params::formatNumber(desired_speed_min_mps));
}

void EthUcyCrowdParams::validate() const {
  if (!enabled) {
    // The file's parameters (frame_period_s has no default) matter only when a file is replayed.
    EthUcyCrowdParams unchecked = *this;
    unchecked.file = recorded::EthUcyParams{};
    unchecked.file.frame_period_s = 1.0;
    params::checkFields(unchecked);
  } else {
    params::checkFields(*this);
    if (path.empty()) throw ParamError("path", "expected the path of an ETH/UCY file when enabled, got ''");
  }
  checkCapsule(shape, radius_m, height_m);
}

void PeopleParams::validate() const {
  params::checkFields(*this);
  for (std::size_t i = 0; i < people.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (people[k].id == people[i].id)
        throw ParamError("people[" + std::to_string(i) + "].id",
                         "expected an id not used by another person, got " + std::to_string(people[i].id) +
                             " (also people[" + std::to_string(k) + "])");
  const PersonParams* leader = nullptr;
  for (const PersonParams& p : people)
    if (p.id == leader_id) leader = &p;
  if (leader_id != -1 && leader == nullptr)
    throw ParamError("leader_id", "expected -1 or the id of a person in people, got " + std::to_string(leader_id));
  for (std::size_t i = 0; i < people.size(); ++i) {
    const PersonParams& p = people[i];
    if (p.behaviour != PersonBehaviour::kCrossBetween && p.behaviour != PersonBehaviour::kAccompanyLeader) continue;
    const std::string name = params::choiceName(personBehaviourChoices(), p.behaviour);
    if (leader == nullptr)
      throw ParamError("people[" + std::to_string(i) + "].behaviour", name + " needs a leader, but leader_id is -1");
    if (leader == &p)
      throw ParamError("people[" + std::to_string(i) + "].behaviour",
                       "the leader (id " + std::to_string(p.id) + ") cannot be " + name);
  }
}

}  // namespace leash::sim
