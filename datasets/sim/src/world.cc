#include "leash/sim/world.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::sim {
namespace {

bool isStaticClass(SemanticClass c) {
  return c == SemanticClass::kWall || c == SemanticClass::kObstacle || c == SemanticClass::kFurniture;
}

void checkStaticClass(SemanticClass c) {
  if (!isStaticClass(c))
    throw ParamError("semantic_class",
                     std::string("expected a static class (wall|obstacle|furniture), got ") + semanticClassName(c));
}

}  // namespace

const params::Choices<SemanticClass>& semanticClassChoices() {
  static const params::Choices<SemanticClass> choices{
      {SemanticClass::kNone, "none"},         {SemanticClass::kGround, "ground"},
      {SemanticClass::kWall, "wall"},         {SemanticClass::kObstacle, "obstacle"},
      {SemanticClass::kFurniture, "furniture"}, {SemanticClass::kPerson, "person"}};
  return choices;
}

const char* semanticClassName(SemanticClass c) { return params::choiceName(semanticClassChoices(), c); }

void BoxParams::validate() const {
  params::checkFields(*this);
  checkStaticClass(semantic_class);
}

void CylinderParams::validate() const {
  params::checkFields(*this);
  checkStaticClass(semantic_class);
}

void SceneGeometryParams::validate() const {
  params::checkFields(*this);
  std::vector<std::pair<int, std::string>> seen;
  auto check = [&seen](int id, const std::string& where) {
    for (const auto& [other, other_where] : seen)
      if (other == id)
        throw ParamError(where + ".id", "expected an id not used by another object, got " + std::to_string(id) +
                                            " (also " + other_where + ")");
    seen.emplace_back(id, where);
  };
  for (std::size_t i = 0; i < boxes.size(); ++i) check(boxes[i].id, "boxes[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < cylinders.size(); ++i) check(cylinders[i].id, "cylinders[" + std::to_string(i) + "]");
}

World::World(const SceneGeometryParams& geometry) : ground_(geometry.ground) {
  geometry.validate();
  boxes_.reserve(geometry.boxes.size());
  for (const BoxParams& b : geometry.boxes) {
    Box box;
    box.id = b.id;
    box.semantic_class = b.semantic_class;
    box.half_size = 0.5 * Eigen::Vector3d(b.size_x_m, b.size_y_m, b.size_z_m);
    box.center_W = Eigen::Vector3d(b.x_m, b.y_m, b.z_min_m + box.half_size.z());
    box.cos_yaw = std::cos(deg2rad(b.yaw_deg));
    box.sin_yaw = std::sin(deg2rad(b.yaw_deg));
    boxes_.push_back(box);
  }
  cylinders_.reserve(geometry.cylinders.size());
  for (const CylinderParams& c : geometry.cylinders) {
    Cylinder cyl;
    cyl.id = c.id;
    cyl.semantic_class = c.semantic_class;
    cyl.p_W = Eigen::Vector2d(c.x_m, c.y_m);
    cyl.radius_m = c.radius_m;
    cyl.z_min_m = c.z_min_m;
    cyl.z_max_m = c.z_min_m + c.height_m;
    cylinders_.push_back(cyl);
  }
}

bool World::idUsed(int id) const {
  for (const Box& b : boxes_)
    if (b.id == id) return true;
  for (const Cylinder& c : cylinders_)
    if (c.id == id) return true;
  for (const Body& b : bodies_)
    if (b.id == id) return true;
  return false;
}

int World::addBody(const Body& body) {
  const std::string who = "World::addBody: body " + std::to_string(body.id);
  if (body.id < 1) throw std::invalid_argument("World::addBody: expected an id >= 1, got " + std::to_string(body.id));
  if (idUsed(body.id)) throw std::invalid_argument(who + ": id already used");
  if (!(body.radius_m > 0))
    throw std::invalid_argument(who + ": expected radius_m > 0, got " + params::formatNumber(body.radius_m));
  if (!(body.height_m > 0))
    throw std::invalid_argument(who + ": expected height_m > 0, got " + params::formatNumber(body.height_m));
  if (body.shape == BodyShape::kCapsule && body.height_m < 2.0 * body.radius_m)
    throw std::invalid_argument(who + ": expected a capsule height_m >= 2 radius_m (" +
                                params::formatNumber(2.0 * body.radius_m) + "), got " +
                                params::formatNumber(body.height_m));
  bodies_.push_back(body);
  return static_cast<int>(bodies_.size()) - 1;
}

void World::setBodyPosition(int index, const Eigen::Vector2d& p_W) {
  if (index < 0 || index >= static_cast<int>(bodies_.size()))
    throw std::out_of_range("World::setBodyPosition: no body with index " + std::to_string(index));
  bodies_[static_cast<std::size_t>(index)].p_W = p_W;
}

SemanticClass World::classOf(int id) const {
  if (id == kGroundId) return ground_ ? SemanticClass::kGround : SemanticClass::kNone;
  for (const Box& b : boxes_)
    if (b.id == id) return b.semantic_class;
  for (const Cylinder& c : cylinders_)
    if (c.id == id) return c.semantic_class;
  for (const Body& b : bodies_)
    if (b.id == id) return b.semantic_class;
  return SemanticClass::kNone;
}

}  // namespace leash::sim
