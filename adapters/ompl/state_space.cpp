// ConfigSpace as an OMPL state space (see agp_ompl/state_space.hpp for the layout and metric).

#include "ompl/agp_ompl/state_space.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <utility>

#include "agp/core/error.hpp"

namespace agp {
namespace {

namespace ob = ompl::base;
using RealState = ob::RealVectorStateSpace::StateType;
using SO2State = ob::SO2StateSpace::StateType;
using SO3State = ob::SO3StateSpace::StateType;
constexpr double kPi = std::numbers::pi;

// Geodesic angle between two unit quaternions, the ball-joint term of ConfigSpace::distance.
double ball_angle(const SO3State& a, const SO3State& b) {
  const double dot = std::abs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w);
  return 2.0 * std::acos(std::min(1.0, dot));
}

// Difference of two angles on the circle, in [0, pi] (SO2StateSpace's distance).
double circle_angle(double a, double b) {
  const double d = std::abs(a - b);
  return d > kPi ? 2.0 * kPi - d : d;
}

// An angle wrapped into [-pi, pi) (SO2StateSpace keeps its values there).
double wrap_angle(double v) {
  if (v >= -kPi && v < kPi) return v;
  const double w = std::remainder(v, 2.0 * kPi);  // [-pi, pi]
  return w >= kPi ? w - 2.0 * kPi : w;
}

// Bounded 1-DoF joints only: OMPL's real vector space with ConfigSpace's weighted metric.
class WeightedRealVectorSpace final : public ob::RealVectorStateSpace {
 public:
  WeightedRealVectorSpace(const std::vector<double>& lower, const std::vector<double>& upper,
                          std::vector<double> weights)
      : ob::RealVectorStateSpace(static_cast<unsigned int>(lower.size())),
        weights_(std::move(weights)) {
    ob::RealVectorBounds bounds(static_cast<unsigned int>(lower.size()));
    bounds.low = lower;
    bounds.high = upper;
    setBounds(bounds);
    setName("agp_group");
  }

  double distance(const ob::State* a, const ob::State* b) const override {
    const double* x = a->as<RealState>()->values;
    const double* y = b->as<RealState>()->values;
    double sum = 0.0;
    for (std::size_t i = 0; i < weights_.size(); ++i) {
      const double d = x[i] - y[i];
      sum += weights_[i] * d * d;
    }
    return std::sqrt(sum);
  }

  double getMaximumExtent() const override {
    double sum = 0.0;
    for (std::size_t i = 0; i < weights_.size(); ++i) {
      const double d = bounds_.high[i] - bounds_.low[i];
      sum += weights_[i] * d * d;
    }
    return std::sqrt(sum);
  }

 private:
  std::vector<double> weights_;
};

// Mixed groups: components in configuration order, ConfigSpace's metric over all of them.
class WeightedCompoundSpace final : public ob::CompoundStateSpace {
 public:
  struct Term {
    OmplStateMap::Block::Kind kind = OmplStateMap::Block::Kind::kReal;
    std::vector<double> weights;  // per coordinate of a real run; one entry otherwise
    std::vector<double> extent;   // upper - lower per coordinate of a real run
  };

  explicit WeightedCompoundSpace(std::vector<Term> terms) : terms_(std::move(terms)) {
    setName("agp_group");
  }

  double distance(const ob::State* a, const ob::State* b) const override {
    using Kind = OmplStateMap::Block::Kind;
    const auto* ca = a->as<ob::CompoundState>();
    const auto* cb = b->as<ob::CompoundState>();
    double sum = 0.0;
    for (std::size_t c = 0; c < terms_.size(); ++c) {
      const Term& t = terms_[c];
      if (t.kind == Kind::kBall) {
        const double angle =
            ball_angle(*ca->components[c]->as<SO3State>(), *cb->components[c]->as<SO3State>());
        sum += t.weights[0] * angle * angle;
      } else if (t.kind == Kind::kCircle) {
        const double angle = circle_angle(ca->components[c]->as<SO2State>()->value,
                                          cb->components[c]->as<SO2State>()->value);
        sum += t.weights[0] * angle * angle;
      } else {
        const double* x = ca->components[c]->as<RealState>()->values;
        const double* y = cb->components[c]->as<RealState>()->values;
        for (std::size_t i = 0; i < t.weights.size(); ++i) {
          const double d = x[i] - y[i];
          sum += t.weights[i] * d * d;
        }
      }
    }
    return std::sqrt(sum);
  }

  double getMaximumExtent() const override {
    double sum = 0.0;
    for (const Term& t : terms_) {
      if (t.kind == OmplStateMap::Block::Kind::kReal) {
        for (std::size_t i = 0; i < t.weights.size(); ++i) {
          sum += t.weights[i] * t.extent[i] * t.extent[i];
        }
      } else {
        sum += t.weights[0] * kPi * kPi;  // largest angle on the circle and in SO(3)
      }
    }
    return std::sqrt(sum);
  }

  // OMPL's compound count is the largest of the components' counts, each in its own metric;
  // the base-class rule (distance / longest valid segment) uses ours.
  unsigned int validSegmentCount(const ob::State* a, const ob::State* b) const override {
    return ob::StateSpace::validSegmentCount(a, b);
  }

 private:
  std::vector<Term> terms_;
};

}  // namespace

OmplStateMap::OmplStateMap(const ConfigSpace& space)
    : OmplStateMap(space.coordinates(), space.nq()) {}

OmplStateMap::OmplStateMap(const std::vector<ConfigSpace::Coordinate>& coords, int nq) : nq_(nq) {
  using Kind = Block::Kind;
  AGP_DEMAND(!coords.empty(), "OMPL state space: the group has no joints");
  int expected_offset = 0;
  for (std::size_t j = 0; j < coords.size(); ++j) {
    const auto& c = coords[j];
    AGP_DEMAND(c.offset == expected_offset, "OMPL state space: joint " << j << " has offset "
                                                                       << c.offset << ", expected "
                                                                       << expected_offset);
    AGP_DEMAND(c.weight > 0.0 && std::isfinite(c.weight),
               "OMPL state space: joint " << j << " has weight " << c.weight);
    switch (c.type) {
      case JointType::kBall:
        has_ball_ = true;
        blocks_.push_back({Kind::kBall, c.offset, 4, 0});
        expected_offset += 4;
        break;
      case JointType::kContinuous:
        blocks_.push_back({Kind::kCircle, c.offset, 1, 0});
        expected_offset += 1;
        break;
      case JointType::kRevolute:
      case JointType::kPrismatic:
        AGP_DEMAND(std::isfinite(c.lower) && std::isfinite(c.upper) && c.lower < c.upper,
                   "OMPL state space: joint " << j << " needs finite limits lower < upper, got ["
                                              << c.lower << ", " << c.upper << "]");
        if (!blocks_.empty() && blocks_.back().kind == Kind::kReal) {
          ++blocks_.back().size;
        } else {
          blocks_.push_back({Kind::kReal, c.offset, 1, 0});
        }
        expected_offset += 1;
        break;
      default:
        AGP_THROW("OMPL state space: joint " << j << " has an unsupported type "
                                             << static_cast<int>(c.type));
    }
  }
  AGP_DEMAND(expected_offset == nq_,
             "OMPL state space: coordinates cover " << expected_offset << " of nq = " << nq_);
  compound_ = !(blocks_.size() == 1 && blocks_[0].kind == Kind::kReal);

  if (!compound_) {
    std::vector<double> lower, upper, weights;
    for (const auto& c : coords) {
      lower.push_back(c.lower);
      upper.push_back(c.upper);
      weights.push_back(c.weight);
    }
    space_ = std::make_shared<WeightedRealVectorSpace>(lower, upper, std::move(weights));
    return;
  }

  // Compound: one component per block, in configuration order.
  std::vector<WeightedCompoundSpace::Term> terms;
  std::vector<ob::StateSpacePtr> components;
  std::size_t j = 0;  // coordinate index
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    Block& block = blocks_[b];
    block.component = static_cast<int>(b);
    WeightedCompoundSpace::Term term;
    term.kind = block.kind;
    if (block.kind == Kind::kBall) {
      term.weights.push_back(coords[j++].weight);
      components.push_back(std::make_shared<ob::SO3StateSpace>());
    } else if (block.kind == Kind::kCircle) {
      term.weights.push_back(coords[j++].weight);
      components.push_back(std::make_shared<ob::SO2StateSpace>());
    } else {
      auto real = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned int>(block.size));
      ob::RealVectorBounds bounds(static_cast<unsigned int>(block.size));
      for (std::size_t i = 0; i < static_cast<std::size_t>(block.size); ++i, ++j) {
        bounds.low[i] = coords[j].lower;
        bounds.high[i] = coords[j].upper;
        term.weights.push_back(coords[j].weight);
        term.extent.push_back(coords[j].upper - coords[j].lower);
      }
      real->setBounds(bounds);
      components.push_back(real);
    }
    terms.push_back(std::move(term));
  }
  auto compound = std::make_shared<WeightedCompoundSpace>(std::move(terms));
  for (const auto& c : components) compound->addSubspace(c, 1.0);
  compound->lock();
  space_ = compound;
}

void OmplStateMap::to_ompl(ConfigView q, ompl::base::State* state) const {
  AGP_DEBUG_ASSERT(static_cast<int>(q.size()) == nq_, "to_ompl: size " << q.size());
  if (!compound_) {
    std::copy(q.begin(), q.end(), state->as<RealState>()->values);
    return;
  }
  auto* compound = state->as<ob::CompoundState>();
  for (const Block& b : blocks_) {
    ob::State* s = compound->components[b.component];
    const double* src = q.data() + b.offset;
    switch (b.kind) {
      case Block::Kind::kReal:
        std::copy(src, src + b.size, s->as<RealState>()->values);
        break;
      case Block::Kind::kCircle:
        s->as<SO2State>()->value = wrap_angle(src[0]);
        break;
      case Block::Kind::kBall: {
        auto* r = s->as<SO3State>();
        r->w = src[0];
        r->x = src[1];
        r->y = src[2];
        r->z = src[3];
        break;
      }
    }
  }
}

void OmplStateMap::from_ompl(const ompl::base::State* state, ConfigSpan q) const {
  AGP_DEBUG_ASSERT(static_cast<int>(q.size()) == nq_, "from_ompl: size " << q.size());
  if (!compound_) {
    const double* v = state->as<RealState>()->values;
    std::copy(v, v + nq_, q.data());
    return;
  }
  const auto* compound = state->as<ob::CompoundState>();
  for (const Block& b : blocks_) {
    const ob::State* s = compound->components[b.component];
    double* dst = q.data() + b.offset;
    switch (b.kind) {
      case Block::Kind::kReal: {
        const double* v = s->as<RealState>()->values;
        std::copy(v, v + b.size, dst);
        break;
      }
      case Block::Kind::kCircle:
        dst[0] = s->as<SO2State>()->value;
        break;
      case Block::Kind::kBall: {
        const auto* r = s->as<SO3State>();
        dst[0] = r->w;
        dst[1] = r->x;
        dst[2] = r->y;
        dst[3] = r->z;
        break;
      }
    }
  }
}

}  // namespace agp
