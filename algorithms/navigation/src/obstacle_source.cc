#include "leash/navigation/obstacle_source.h"

#include <stdexcept>
#include <string>

#include "leash/core/params.h"

namespace leash::navigation {

ObstacleSource::~ObstacleSource() = default;
PeopleSource::~PeopleSource() = default;

FixedObstacleSource::FixedObstacleSource(std::vector<Obstacle> cells, double range_m)
    : cells_(std::move(cells)), range_m_(range_m) {
  if (!(range_m_ >= 0.0))
    throw std::invalid_argument("FixedObstacleSource: range_m must be >= 0, got " + params::formatNumber(range_m_));
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (!(cells_[i].size_m > 0.0) || !cells_[i].center.allFinite())
      throw std::invalid_argument("FixedObstacleSource: cell " + std::to_string(i) +
                                  " needs a finite centre and a size > 0, got size " +
                                  params::formatNumber(cells_[i].size_m));
}

void FixedObstacleSource::cellsAround(const Eigen::Vector3d& p_O, std::vector<Obstacle>& cells) {
  cells.clear();
  const double range2 = range_m_ * range_m_;
  for (const Obstacle& c : cells_)
    if ((c.center - p_O).squaredNorm() <= range2) cells.push_back(c);
}

}  // namespace leash::navigation
